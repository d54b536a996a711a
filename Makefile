# ADCS firmware + SIL harness. One entry point; see README.md.
#
# User goals first install what is missing (tools/deps.sh), then re-enter make so that
# flags from pkg-config and the venv are read after the install.  Each subsystem's rules
# live in mk/<subsystem>.mk; internal goals are the user goal with a leading '_'.

SHELL := /bin/bash
.DEFAULT_GOAL := all

USER_GOALS := all sil mc test flight pil pil-replay bench report fuzz coverage
.PHONY: $(USER_GOALS) deps clean help

$(USER_GOALS): deps
	@$(MAKE) --no-print-directory _$@

deps:
	@tools/deps.sh

clean:
	rm -rf build out

help:
	@echo "make sil [SCENARIO=name]   build everything, run a SIL scenario (default: default)"
	@echo "make mc [CAMPAIGN=name]    a Monte Carlo campaign of sim/campaigns (default: default_mc)"
	@echo "make test                  build and run every test suite"
	@echo "make flight                cross-compile the firmware for the Cortex-M4F board"
	@echo "make pil                   fly the flight image closed loop on QEMU netduinoplus2 (vs the SIL)"
	@echo "make pil-replay | bench | report | fuzz | coverage"

# In dependency order: a fragment may use in its prerequisite lists (expanded when a rule
# is read) what the fragments before it define -- pil.mk needs sil.mk's binaries and
# flight.mk's images, so it comes after both.
MK_FRAGMENTS := common firmware sim tests io sil mc can flight pil report bench coverage
include $(patsubst %,mk/%.mk,$(MK_FRAGMENTS))
ifneq ($(sort $(MK_FRAGMENTS)),$(sort $(patsubst mk/%.mk,%,$(wildcard mk/*.mk))))
$(error mk/ holds fragments not in MK_FRAGMENTS (or the list names missing ones): $(sort $(patsubst mk/%.mk,%,$(wildcard mk/*.mk))))
endif

# After every fragment, so that what they appended to ALL_TARGETS, EXTRA_TESTS and
# EXTRA_TEST_DEPS is in (prerequisites are expanded when a rule is read).
_all: $(UNIT_BINS) $(ALL_TARGETS)

_test: $(UNIT_BINS) $(EXTRA_TEST_DEPS)
	@ADCS_BUILD=$(abspath $(BUILD)) $(VENV_PY) tools/adcs_harness/dev/run_tests.py --build $(BUILD) --variants $(VARIANTS) \
	    --unit $(UNIT_NAMES) --pytest tests/py $(foreach e,$(EXTRA_TESTS),--extra '$(subst ~, ,$(e))')
