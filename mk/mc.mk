# Monte Carlo campaigns (issue 17): dispersed single-process SIL runs on Dask.
#
#   make mc [CAMPAIGN=name] [MC_ARGS=...]   run sim/campaigns/<name>.mc (tools/adcs_harness/campaign/mc.py), outputs
#                                 in out/mc/<name>/ (runs.parquet, report.md); the same
#                                 command again resumes an interrupted campaign
#   MC_ARGS='--runs 100 --workers 2'  or  MC_ARGS='--scheduler tcp://127.0.0.1:8786'
#   make bench-mc                 (part of make bench) runs/min serial vs 1 and 2 workers

CAMPAIGN ?= default_mc
MC_ARGS ?=

.PHONY: _mc
_mc: $(SIL_REAL_BINS) $(IO_JSON)
	@$(VENV_PY) tools/adcs_harness/campaign/mc.py --build $(BUILD) $(MC_ARGS) $(CAMPAIGN)

# make bench: campaign throughput (tools/adcs_harness/bench/bench_mc.py): runs/min of a serial loop and of 1 and
# 2 Dask workers on the same short runs, the scheduler's task rate and the batch size a
# 100 x 32-core cluster needs not to saturate it (printed, not asserted)
.PHONY: bench-mc
bench-mc: $(SIL_REAL_BINS) $(IO_JSON)
	@$(VENV_PY) tools/adcs_harness/bench/bench_mc.py --build $(BUILD)
_bench: bench-mc
