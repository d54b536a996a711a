# Monte Carlo campaigns (issue 17): dispersed single-process SIL runs on Dask.
#
#   make mc [CAMPAIGN=name] [MC_ARGS=...]   run sim/campaigns/<name>.mc (tools/mc.py), outputs
#                                 in out/mc/<name>/ (runs.parquet, report.md); the same
#                                 command again resumes an interrupted campaign
#   MC_ARGS='--runs 100 --workers 2'  or  MC_ARGS='--scheduler tcp://127.0.0.1:8786'

CAMPAIGN ?= default_mc
MC_ARGS ?=

.PHONY: _mc
_mc: $(SIL_REAL_BINS) $(IO_JSON)
	@$(VENV_PY) tools/mc.py --build $(BUILD) $(MC_ARGS) $(CAMPAIGN)
