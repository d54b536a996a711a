# Unit tests: one Check suite per tests/unit/{fw,sim}/test_*.c, each built plain and under
# ASan+UBSan; pytest suites in tests/py.  tools/adcs_harness/dev/run_tests.py runs them all and prints the
# closing "N passed, N failed" line.
UNIT_SRC   := $(sort $(wildcard tests/unit/fw/test_*.c tests/unit/sim/test_*.c))
UNIT_NAMES := $(patsubst tests/unit/%.c,%,$(UNIT_SRC))

$(BUILD)/gen/golden_%.h: tools/adcs_harness/golden/gen_%.py
	@mkdir -p $(@D)
	$(VENV_PY) $< > $@.tmp && mv $@.tmp $@
# gen_est_mekf.py takes its orbit and sun from gen_est_orbit.py
$(BUILD)/gen/golden_est_mekf.h: tools/adcs_harness/golden/gen_est_orbit.py

define UNIT_RULE
$(BUILD)/$(1)/tests/$(2): $(BUILD)/$(1)/obj/tests/unit/$(2).o $(BUILD)/$(1)/obj/tests/unit/check_main.o \
        $(BUILD)/$(1)/lib/libadcs_fw.a $(BUILD)/$(1)/lib/libscenario.a $(BUILD)/$(1)/lib/libplant.a
	@mkdir -p $$(@D)
	$$(CC) $$(VLDFLAGS_$(1)) -o $$@ $$^ $$(CHECK_LIBS) -lm
endef
$(foreach v,$(VARIANTS),$(foreach t,$(UNIT_NAMES),$(eval $(call UNIT_RULE,$(v),$(t)))))

UNIT_BINS := $(foreach v,$(VARIANTS),$(addprefix $(BUILD)/$(v)/tests/,$(UNIT_NAMES)))

# Other fragments append runnable test commands (one shell command per entry, named
# NAME=command, with '~' standing for a space since make splits lists on spaces) to EXTRA_TESTS and their prerequisites to EXTRA_TEST_DEPS.
EXTRA_TESTS ?=
EXTRA_TEST_DEPS ?=

# Everything used comes from tools/deps.sh (a package installed by hand fails here, not on
# a new user's machine).  Expanded in _test's recipe, after every fragment has added to it.
EMPTY :=
SPACE := $(EMPTY) $(EMPTY)
EXTRA_TESTS += deps_check=$(VENV_PY)~tools/adcs_harness/dev/check_deps.py~--build~$(BUILD)~--cc~$(CC)~--fuzz-cc~$(FUZZ_CC)~--arm-cc~$(ARM_CC)~--arm-flags~"$(subst $(SPACE),~,$(ARM_M4F_FLAGS))"~--programs~"$(subst $(SPACE),~,$(strip $(EXTERNAL_PROGS)))"

.PHONY: _all _test _unit

_unit: $(UNIT_BINS)

.PHONY: _sil _bench _pil _report _fuzz
