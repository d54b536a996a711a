# Paper reproductions (issue 8): `make report` runs every case fresh with the project's own
# plant and firmware and writes out/report/REPORT.md, its PNGs and results.json.
#   make BUILD=... _report   run tools/adcs_harness/report/report.py (~2-3 min, 1 core) on the SIL's single-process
#                            runner (controller-only cases: --truth-attitude, --command-mode,
#                            --through-end, --slew-plan, --fw-stats) and adcs_fw --print-param;
#                            + <= ~3 min (164 s measured, 2 shared cores) for section 7, 60 runs of default_mc on Dask
REPORT_OUT  ?= out/report

# (sil.mk and io.mk are read before this fragment: their outputs are known here)
_report: $(BUILD)/host/sil/adcs_sil1 $(BUILD)/host/sil/adcs_fw $(IO_JSON)
	$(VENV_PY) tools/adcs_harness/report/report.py --build $(BUILD) --out $(REPORT_OUT)
