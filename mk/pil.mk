# Processor-in-the-loop (issue 7): a SIL-recorded sensor sequence through the QEMU
# mps2-an386 image and through the host build, compared (tools/pil.py).
PIL_SCENARIO ?= default
PIL_SECONDS  ?= 7200  # past the DETUMBLE -> STABILIZE switch (~6000 s) of default
EXTERNAL_PROGS += qemu-system-arm valgrind callgrind_annotate
PIL_DEPS = $(PIL_ELF) $(PIL_HOST) $(SIL_REAL_BINS) $(SIL_GEN_STAMP) $(IO_JSON)

.PHONY: _pil
_pil: $(PIL_DEPS)
	$(VENV_PY) tools/pil.py --build $(BUILD) --scenario $(PIL_SCENARIO) --duration-s $(PIL_SECONDS)

# make test: a short replay (10 simulated minutes of the default scenario).
EXTRA_TEST_DEPS += $(PIL_DEPS)
EXTRA_TESTS += pil_short=$(VENV_PY)~tools/pil.py~--build~$(BUILD)~--work~$(BUILD)/pil-short~--duration-s~600

.PHONY: bench-pil
bench-pil: $(PIL_DEPS)
	@$(VENV_PY) tools/bench_pil.py --build $(BUILD)
_bench: bench-pil

# Closed loop (issue 14): the SIL's single-process runner with the firmware on its flight
# image (fw_backend_pil.c: QEMU netduinoplus2 over the PIL link; host_can_pil.c carries the
# TCU's CAN frames to the board's USART2).  Same plant loop, lockstep, records and outputs.
PIL1 := $(BUILD)/host/sil/adcs_pil1
PIL1_FW_OBJS := $(addprefix $(BUILD)/host/obj/firmware/,bsp/host/host_link.o bsp/host/fw_ground.o \
    bsp/host/host_can_pil.o bsp/host/fw_backend_pil.o bsp/host/pil_serial.o bsp/host/fw_scenario_params.o \
    pil/pil_link.o pil/pil_record.o)
$(PIL1): $(BUILD)/host/obj/sim/sil/sil_single_main.o $(SIL_SIM_OBJS_host) $(PIL1_FW_OBJS) \
        $(BUILD)/host/obj/sim/sil/sil_plant_backend.o $(BUILD)/host/obj/sim/sil/sil_field_ahead.o \
        $(SIL_TCU_host) $(SIL_CANFW_host) $(BUILD)/host/lib/libadcs_fw.a $(BUILD)/host/lib/libscenario.a \
        $(BUILD)/host/lib/libplant.a $(SIL_LIBS_host)
	@mkdir -p $(@D)
	$(CC) $(VLDFLAGS_host) -o $@ $^ $(LCM_LIBS) -lm
ALL_TARGETS += $(PIL1)
