# Line and branch coverage of firmware/ (gcov, lcov): every Check suite and the SIL end to
# end (the single-process `default` run over the CAN path), in a build variant of its own
# (build/cov, -O0 --coverage) so the plain and sanitizer builds are untouched.
#   make coverage      prints the firmware's line/branch summary; HTML in build/cov/html
VFLAGS_cov   := -O0 -g --coverage
VLDFLAGS_cov := --coverage
COV_DIR      := $(BUILD)/cov
COV_INFO     := $(COV_DIR)/firmware.info
COV_RC       := --rc lcov_branch_coverage=1
EXTERNAL_PROGS += lcov genhtml gcov

.PHONY: _coverage _coverage-run
_coverage:
	@$(MAKE) --no-print-directory VARIANTS=cov _coverage-run

# Only meaningful with VARIANTS=cov (UNIT_BINS and the SIL binary are then the cov ones).
_coverage-run: $(UNIT_BINS) $(COV_DIR)/sil/adcs_sil1 $(SIL_GEN_STAMP)
	@find $(COV_DIR) -name '*.gcda' -delete
	@set -e; for t in $(UNIT_BINS); do CK_FORK=no $$t > /dev/null || { echo "coverage: $$t failed"; exit 1; }; done
	@mkdir -p $(COV_DIR)/sil-default
	$(COV_DIR)/sil/adcs_sil1 --scenario sim/scenarios/default.scn --can --out $(COV_DIR)/sil-default > /dev/null
	@lcov -q $(COV_RC) --capture --directory $(COV_DIR)/obj/firmware --base-directory . \
	    --output-file $(COV_INFO).all 2>/dev/null
	@lcov -q $(COV_RC) --extract $(COV_INFO).all '$(CURDIR)/firmware/*' --output-file $(COV_INFO)
	@genhtml -q $(COV_RC) --output-directory $(COV_DIR)/html $(COV_INFO) > /dev/null
	@echo "coverage of firmware/ (unit tests + SIL default, --can):"
	@lcov $(COV_RC) --summary $(COV_INFO) 2>&1 | grep -E "lines|functions|branches"
	@echo "per file: lcov --list $(COV_INFO); HTML: $(COV_DIR)/html/index.html"
