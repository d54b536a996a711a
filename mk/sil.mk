# Host SIL (issue 5): LCM types, the plant process, the firmware host process, the
# single-process (memq://) runner, and `make sil` / `make bench` / end-to-end tests.
#
#   make BUILD=... _sil-bins      real binaries  $(BUILD)/host/sil/{adcs_plant,adcs_fw,adcs_sil1}
#   make BUILD=... _sil-standin   test-only stand-in binaries $(BUILD)/host/sil-standin/...
#   make sil [SCENARIO=name] [SIL_ARGS=...]  run a scenario end to end (tools/adcs_harness/run/sil_run.py),
#                                 outputs in out/<scenario>/
#   make bench                    bench-sil: real-time factors, LCM round trip, cycle cost
#
# LCM types: sim/lcmtypes/<package>_<name>.lcm -> lcm-gen -> $(BUILD)/gen/lcm/c (C, one
# object per type in libsil_lcmtypes.a) and $(BUILD)/gen/lcm/py (Python package "adcs").
# Sources under sim/sil, firmware/bsp/host and tests/e2e get the LCM include paths here
# (firmware/bsp/host also keeps the firmware warning set, minus -ffreestanding, and so do the
# harness's programs around the firmware: sim/ground (the ground segment), sim/pil_host (the
# host end of the PIL link) and hil/tcu_driver (the TCU link as a host process for HIL).

SCENARIO ?= default
# Extra tools/adcs_harness/run/sil_run.py options, e.g. SIL_ARGS='--can' or '--single-process' or '--host-net'
# Default: the firmware commands coils and wheels only through CAN frames to the TCU model
# (sim/tcu), as on the flight board; SIL_ARGS= applies its commands to the plant directly.
SIL_ARGS ?= --can
# The sim log of `make sil` holds the lockstep exchange (sample, CAN frames, answer) of every
# SIL_LOG_EVERY-th cycle -- the cycles of sil.csv's rows -- beside all telemetry, events and
# truth: the default run's outputs 215 MB -> 50 MB.  SIL_LOG_EVERY=1 records every cycle
# (what tools/adcs_harness/run/sil_run.py does unless told otherwise, and what a firmware replay needs).
SIL_LOG_EVERY ?= 10

SIL_LCM_SRC   := $(sort $(wildcard sim/lcmtypes/*.lcm))
SIL_GEN       := $(BUILD)/gen/lcm
SIL_GEN_STAMP := $(SIL_GEN)/.stamp
SIL_LCM_INC   := -isystem $(LCM_SITE)/include -I$(SIL_GEN)/c
SIL_CFLAGS     = $(CSTD) -D_POSIX_C_SOURCE=200809L -Ifirmware -Isim $(SIL_LCM_INC)
SIL_BSP_CFLAGS = $(CSTD) $(FW_WARN) -D_POSIX_C_SOURCE=200809L -Ifirmware -Isim -Ihil $(SIL_LCM_INC)

$(SIL_GEN_STAMP): $(SIL_LCM_SRC)
	@rm -rf $(SIL_GEN).tmp && mkdir -p $(SIL_GEN).tmp/c $(SIL_GEN).tmp/py
	$(LCM_GEN) -c --c-cpath $(SIL_GEN).tmp/c --c-hpath $(SIL_GEN).tmp/c \
	    -p --ppath $(SIL_GEN).tmp/py $(SIL_LCM_SRC)
	@rm -rf $(SIL_GEN) && mv $(SIL_GEN).tmp $(SIL_GEN) && touch $@

SIL_SIM_COMMON := sil_lockstep sil_record sil_fmt sil_helper sil_cycle sil_plant_run sil_args
SIL_FW_COMMON  := host_link host_can

# The firmware's host port and the harness programs around it, compiled alike.
SIL_BSP_DIRS := firmware/bsp/host sim/ground sim/pil_host hil
define SIL_BSP_RULE
$(BUILD)/$(1)/obj/$(2)/%.o: $(2)/%.c $(SIL_GEN_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $$(SIL_BSP_CFLAGS) $$(VFLAGS_$(1)) -MMD -MP -c $$< -o $$@
endef

define SIL_RULES
# $(1) = variant
$(BUILD)/$(1)/obj/sim/sil/%.o: sim/sil/%.c $(SIL_GEN_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $$(SIL_CFLAGS) $$(VFLAGS_$(1)) -MMD -MP -c $$< -o $$@
$(BUILD)/$(1)/obj/tests/e2e/%.o: tests/e2e/%.c $(SIL_GEN_STAMP)
	@mkdir -p $$(@D)
	$$(CC) $$(SIL_CFLAGS) $$(VFLAGS_$(1)) -MMD -MP -c $$< -o $$@

$(BUILD)/$(1)/lib/libsil_lcmtypes.a: $(SIL_GEN_STAMP)
	@mkdir -p $$(@D) $(BUILD)/$(1)/obj/gen/lcm
	rm -f $$@; set -e; for f in $(SIL_GEN)/c/*.c; do \
	    $$(CC) $$(CSTD) $$(VFLAGS_$(1)) $(SIL_LCM_INC) -c $$$$f \
	        -o $(BUILD)/$(1)/obj/gen/lcm/$$$$(basename $$$$f .c).o; done; \
	ar rcs $$@ $(BUILD)/$(1)/obj/gen/lcm/*.o

SIL_SIM_OBJS_$(1) := $(patsubst %,$(BUILD)/$(1)/obj/sim/sil/%.o,$(SIL_SIM_COMMON))
SIL_FW_OBJS_$(1)  := $(patsubst %,$(BUILD)/$(1)/obj/firmware/bsp/host/%.o,$(SIL_FW_COMMON)) \
                     $(BUILD)/$(1)/obj/sim/ground/fw_ground.o
SIL_LIBS_$(1)     := $(BUILD)/$(1)/lib/libsil_lcmtypes.a
# CAN path (mk/can.mk): host backends + TCU port for the firmware, TCU model for the plant.
SIL_CANFW_$(1)    := $(BUILD)/$(1)/lib/libcan_host.a
SIL_TCU_$(1)      := $(BUILD)/$(1)/lib/libtcu_model.a

# Test-only stand-ins (tests/e2e/standin_*.c) behind the same mains.
$(BUILD)/$(1)/sil-standin/adcs_plant: $(BUILD)/$(1)/obj/sim/sil/sil_plant_main.o \
        $$(SIL_SIM_OBJS_$(1)) $(BUILD)/$(1)/obj/tests/e2e/standin_plant.o $$(SIL_LIBS_$(1))
	@mkdir -p $$(@D)
	$$(CC) $$(VLDFLAGS_$(1)) -o $$@ $$^ $$(LCM_LIBS) -lm
$(BUILD)/$(1)/sil-standin/adcs_fw: $(BUILD)/$(1)/obj/firmware/bsp/host/fw_host_main.o \
        $(BUILD)/$(1)/obj/firmware/bsp/host/fw_host_opts.o \
        $$(SIL_FW_OBJS_$(1)) $(BUILD)/$(1)/obj/tests/e2e/standin_fw.o \
        $$(SIL_CANFW_$(1)) $(BUILD)/$(1)/lib/libadcs_fw.a $$(SIL_LIBS_$(1))
	@mkdir -p $$(@D)
	$$(CC) $$(VLDFLAGS_$(1)) -o $$@ $$^ $$(LCM_LIBS) -lm
$(BUILD)/$(1)/sil-standin/adcs_sil1: $(BUILD)/$(1)/obj/sim/sil/sil_single_main.o \
        $$(SIL_SIM_OBJS_$(1)) $$(SIL_FW_OBJS_$(1)) $(BUILD)/$(1)/obj/tests/e2e/standin_plant.o \
        $(BUILD)/$(1)/obj/tests/e2e/standin_fw.o $$(SIL_CANFW_$(1)) $(BUILD)/$(1)/lib/libadcs_fw.a \
        $$(SIL_LIBS_$(1))
	@mkdir -p $$(@D)
	$$(CC) $$(VLDFLAGS_$(1)) -o $$@ $$^ $$(LCM_LIBS) -lm

# The real thing: sim/plant + firmware/app.
$(BUILD)/$(1)/sil/adcs_plant: $(BUILD)/$(1)/obj/sim/sil/sil_plant_main.o \
        $$(SIL_SIM_OBJS_$(1)) $(BUILD)/$(1)/obj/sim/sil/sil_plant_backend.o \
        $(BUILD)/$(1)/obj/sim/sil/sil_field_ahead.o \
        $$(SIL_TCU_$(1)) $(BUILD)/$(1)/lib/libscenario.a $(BUILD)/$(1)/lib/libplant.a $$(SIL_LIBS_$(1))
	@mkdir -p $$(@D)
	$$(CC) $$(VLDFLAGS_$(1)) -o $$@ $$^ $$(LCM_LIBS) -lm
$(BUILD)/$(1)/sil/adcs_fw: $(BUILD)/$(1)/obj/firmware/bsp/host/fw_host_main.o \
        $(BUILD)/$(1)/obj/firmware/bsp/host/fw_host_opts.o \
        $$(SIL_FW_OBJS_$(1)) $(BUILD)/$(1)/obj/firmware/bsp/host/fw_backend_app.o $(BUILD)/$(1)/obj/firmware/bsp/host/fw_scenario_params.o \
        $$(SIL_CANFW_$(1)) $(BUILD)/$(1)/lib/libadcs_fw.a $(BUILD)/$(1)/lib/libscenario.a $$(SIL_LIBS_$(1))
	@mkdir -p $$(@D)
	$$(CC) $$(VLDFLAGS_$(1)) -o $$@ $$^ $$(LCM_LIBS) -lm
$(BUILD)/$(1)/sil/adcs_sil1: $(BUILD)/$(1)/obj/sim/sil/sil_single_main.o \
        $$(SIL_SIM_OBJS_$(1)) $$(SIL_FW_OBJS_$(1)) $(BUILD)/$(1)/obj/sim/sil/sil_plant_backend.o \
        $(BUILD)/$(1)/obj/sim/sil/sil_field_ahead.o \
        $(BUILD)/$(1)/obj/firmware/bsp/host/fw_backend_app.o $(BUILD)/$(1)/obj/firmware/bsp/host/fw_scenario_params.o $$(SIL_TCU_$(1)) \
        $$(SIL_CANFW_$(1)) $(BUILD)/$(1)/lib/libadcs_fw.a $(BUILD)/$(1)/lib/libscenario.a $(BUILD)/$(1)/lib/libplant.a $$(SIL_LIBS_$(1))
	@mkdir -p $$(@D)
	$$(CC) $$(VLDFLAGS_$(1)) -o $$@ $$^ $$(LCM_LIBS) -lm
endef
$(foreach v,$(VARIANTS),$(eval $(call SIL_RULES,$(v))))
$(foreach v,$(VARIANTS),$(foreach d,$(SIL_BSP_DIRS),$(eval $(call SIL_BSP_RULE,$(v),$(d)))))

SIL_STANDIN_BINS := $(addprefix $(BUILD)/host/sil-standin/,adcs_plant adcs_fw adcs_sil1)
SIL_REAL_BINS    := $(addprefix $(BUILD)/host/sil/,adcs_plant adcs_fw adcs_sil1)
SIL_BINS         := $(SIL_STANDIN_BINS) $(SIL_REAL_BINS)

# Java classes of the same types, so lcm-spy decodes them in a --host-net run:
#   CLASSPATH=$(BUILD)/gen/lcm-java/adcs_lcmtypes.jar .venv/bin/lcm-spy
SIL_JAR     := $(BUILD)/gen/lcm-java/adcs_lcmtypes.jar
SIL_LCM_JAR  = $(LCM_SITE)/share/java/lcm.jar
$(SIL_JAR): $(SIL_LCM_SRC)
	@rm -rf $(@D) && mkdir -p $(@D)/src $(@D)/classes
	$(LCM_GEN) -j --jpath $(@D)/src $(SIL_LCM_SRC)
	javac -nowarn -d $(@D)/classes -cp $(SIL_LCM_JAR) $$(find $(@D)/src -name "*.java")
	jar cf $@ -C $(@D)/classes .
EXTERNAL_PROGS += javac jar $(LCM_GEN) unshare ip pgrep git

.PHONY: _sil-bins _sil-standin _sil-java bench-sil
_sil-java: $(SIL_JAR)
_sil-standin: $(SIL_STANDIN_BINS) $(SIL_GEN_STAMP)
_sil-bins: $(SIL_BINS) $(SIL_GEN_STAMP)

ALL_TARGETS     += $(SIL_BINS)
EXTRA_TEST_DEPS += $(SIL_BINS) $(SIL_GEN_STAMP) $(SIL_JAR)

_sil: $(SIL_REAL_BINS) $(SIL_GEN_STAMP) $(SIL_JAR) $(IO_JSON)
	@$(VENV_PY) tools/adcs_harness/run/sil_run.py --build $(BUILD) --sim-log-every $(SIL_LOG_EVERY) $(SIL_ARGS) $(SCENARIO)

bench-sil: $(SIL_BINS) $(SIL_GEN_STAMP) $(IO_JSON)
	@$(VENV_PY) tools/adcs_harness/bench/bench_sil.py --build $(BUILD)
_bench: bench-sil

# The CSV number formatter's and the cycle arithmetic's unit tests link the one sim/sil
# object each tests.
$(foreach v,$(VARIANTS),$(eval $(BUILD)/$(v)/tests/sim/test_sil_fmt: $(BUILD)/$(v)/obj/sim/sil/sil_fmt.o))
$(foreach v,$(VARIANTS),$(eval $(BUILD)/$(v)/tests/sim/test_sil_cycle: $(BUILD)/$(v)/obj/sim/sil/sil_cycle.o))
# The plant's and the single-process runner's command line (sil_args.o; sil_lockstep.o for
# the lockstep defaults, which brings LCM and the generated types).
define SIL_ARGS_TEST_RULES
$(BUILD)/$(1)/tests/sim/test_sil_args: $(BUILD)/$(1)/obj/sim/sil/sil_args.o \
        $(BUILD)/$(1)/obj/sim/sil/sil_lockstep.o $(BUILD)/$(1)/lib/libsil_lcmtypes.a
$(BUILD)/$(1)/tests/sim/test_sil_args: CHECK_LIBS += $$(LCM_LIBS)
$(BUILD)/$(1)/obj/tests/unit/sim/test_sil_args.o: $(SIL_GEN_STAMP)
$(BUILD)/$(1)/obj/tests/unit/sim/test_sil_args.o: TEST_CFLAGS += $$(SIL_LCM_INC)
endef
$(foreach v,$(VARIANTS),$(eval $(call SIL_ARGS_TEST_RULES,$(v))))
# adcs_fw's option parser (its main, and LCM, stay out of the suite).
$(foreach v,$(VARIANTS),$(eval $(BUILD)/$(v)/tests/fw/test_fw_host_opts: $(BUILD)/$(v)/obj/firmware/bsp/host/fw_host_opts.o))
