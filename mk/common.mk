# Toolchains, flags and the two host variants (plain, asan) every C target is built in.
BUILD    := build
VENV_PY  := .venv/bin/python
CC       := gcc
ARM_CC   := arm-none-eabi-gcc
ARM_SIZE := arm-none-eabi-size

# External programs the build and the tests run, each fragment adding its own: the test
# tools/adcs_harness/dev/check_deps.py resolves every one to the Debian package that tools/deps.sh must
# install (compiler internals, runtimes, headers and built binaries' libraries it finds
# by itself).
EXTERNAL_PROGS := $(CC) ar make bash pkg-config ldd

CSTD     := -std=c99 -Wall -Wextra -Werror -pedantic
# Firmware: float only (no silent double), no implicit narrowing, no shadowing.
FW_WARN  := -Wdouble-promotion -Wconversion -Wshadow -Wfloat-equal -Wcast-qual -Wstrict-prototypes
FW_CFLAGS   = $(CSTD) $(FW_WARN) -ffreestanding -fno-math-errno -Ifirmware
SIM_CFLAGS  = $(CSTD) -D_POSIX_C_SOURCE=200809L -Isim
TOOL_CFLAGS = $(CSTD) -D_POSIX_C_SOURCE=200809L -Ifirmware -Isim
TEST_CFLAGS = $(CSTD) -D_POSIX_C_SOURCE=200809L -Wno-overlength-strings -Ifirmware -Isim -Itests/unit -I$(BUILD)/gen $(CHECK_CFLAGS)

CHECK_CFLAGS = $(shell pkg-config --cflags check 2>/dev/null)
CHECK_LIBS   = $(shell pkg-config --libs check 2>/dev/null)

# LCM comes from the PyPI wheel inside .venv (headers, liblcm, lcm-gen).
LCM_SITE    = $(firstword $(wildcard $(CURDIR)/.venv/lib/python3*/site-packages))
LCM_CFLAGS  = -I$(LCM_SITE)/include $(shell pkg-config --cflags glib-2.0 2>/dev/null)
LCM_LIBS    = -L$(LCM_SITE)/lib -Wl,-rpath,$(LCM_SITE)/lib -llcm $(shell pkg-config --libs glib-2.0 2>/dev/null)
LCM_GEN     = $(CURDIR)/.venv/bin/lcm-gen

VARIANTS     := host asan
# Host builds (SIL, unit tests, tools) at -O3 with link-time optimization: the plant's RK4
# stages, the IGRF synthesis and the firmware cycle inline across files.  Without -ffast-math
# GCC neither reassociates nor contracts floating point (ISO C mode: -ffp-contract=off), so
# the numbers are the same bit for bit as at -O2 (checked: SIL default sil.csv and
# sil_sim.lcmlog identical); the single-process SIL runs ~8 % faster, the build ~9 s longer.
# Fat objects: a binary linked with -fno-lto still gets ordinary -O3 code (mk/flight.mk's
# PIL host replay, where callgrind must find adcs_app_cycle as a function of its own).
VFLAGS_host  := -O3 -g -flto=auto -ffat-lto-objects
VFLAGS_asan  := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all
VLDFLAGS_host := -flto=auto
VLDFLAGS_asan := -fsanitize=address,undefined

# Golden vectors: tools/adcs_harness/golden/gen_<name>.py writes build/gen/golden_<name>.h (numpy/scipy
# truth); every test object waits for them.
GOLDEN_GEN  := $(sort $(wildcard tools/adcs_harness/golden/gen_*.py))
GOLDEN_HDRS := $(patsubst tools/adcs_harness/golden/gen_%.py,$(BUILD)/gen/golden_%.h,$(GOLDEN_GEN))

# One compile rule per (variant, source tree); flags follow the tree the source is in.
define VARIANT_RULES
$(BUILD)/$(1)/obj/firmware/%.o: firmware/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(FW_CFLAGS) $$(VFLAGS_$(1)) -MMD -MP -c $$< -o $$@
$(BUILD)/$(1)/obj/sim/%.o: sim/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(SIM_CFLAGS) $$(SIM_EXTRA_CFLAGS) $$(VFLAGS_$(1)) -MMD -MP -c $$< -o $$@
$(BUILD)/$(1)/obj/tools/%.o: tools/%.c
	@mkdir -p $$(@D)
	$$(CC) $$(TOOL_CFLAGS) $$(VFLAGS_$(1)) -MMD -MP -c $$< -o $$@
$(BUILD)/$(1)/obj/tests/%.o: tests/%.c | $$(GOLDEN_HDRS)
	@mkdir -p $$(@D)
	$$(CC) $$(TEST_CFLAGS) $$(VFLAGS_$(1)) -MMD -MP -c $$< -o $$@
endef
$(foreach v,$(VARIANTS),$(eval $(call VARIANT_RULES,$(v))))

-include $(shell find $(BUILD) -name '*.d' 2>/dev/null)
.SECONDARY: $(GOLDEN_HDRS)
