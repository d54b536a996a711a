# Paper reproductions (issue 8): `make report` runs every case fresh with the project's own
# plant and firmware and writes out/report/REPORT.md, its PNGs and results.json.
#   $(BUILD)/host/tools/report_loop   plant + firmware app in one process (tools/report_loop.c):
#                                     truth attitude (ADCS_IN_ATT_EXT), ground mode commands,
#                                     the firmware's slew plan as JSON
#   make BUILD=... _report            build it and run tools/report.py (~1-2 min, 1 core)
REPORT_LOOP := $(BUILD)/host/tools/report_loop
REPORT_OUT  ?= out/report

$(REPORT_LOOP): tools/report_loop.c firmware/bsp/host/fw_scenario_params.c \
        $(BUILD)/host/lib/libadcs_fw.a $(BUILD)/host/lib/libscenario.a $(BUILD)/host/lib/libplant.a
	@mkdir -p $(@D)
	$(CC) $(CSTD) -D_POSIX_C_SOURCE=200809L -O2 -Ifirmware -Isim -o $@ $< firmware/bsp/host/fw_scenario_params.c \
	    $(BUILD)/host/lib/libadcs_fw.a $(BUILD)/host/lib/libscenario.a $(BUILD)/host/lib/libplant.a -lm

.PHONY: report-loop
report-loop: $(REPORT_LOOP)

# (sil.mk is read after this fragment: name its single-process runner directly)
_report: $(REPORT_LOOP) $(BUILD)/host/sil/adcs_sil1 $(BUILD)/host/sil/adcs_fw
	$(VENV_PY) tools/report.py --build $(BUILD) --out $(REPORT_OUT)

ALL_TARGETS     += $(REPORT_LOOP)
EXTRA_TEST_DEPS += $(REPORT_LOOP)
