# Processor-in-the-loop.
#   make pil          closed loop: the flight image (adcs_flight_stm32f4_pil.elf) on QEMU's
#                     netduinoplus2 flies PIL_LOOP_SCENARIOS against the plant, each beside
#                     the SIL run of the same scenario (tools/adcs_harness/pil/pil_loop.py; out/pil-<name>/)
#   make pil-replay   open loop: a SIL-recorded sensor sequence through the QEMU mps2-an386
#                     image and the host build, compared cycle by cycle (tools/adcs_harness/pil/pil.py).  Kept
#                     because it proves what the closed loop cannot: on identical inputs the
#                     target's arithmetic equals the host's, cycle after cycle, with no loop
#                     divergence in between.
# Closed loop (issue 14): the SIL's single-process runner with the firmware on its flight
# image (sim/pil_host/fw_backend_pil.c: QEMU netduinoplus2 over the PIL link; host_can_pil.c carries the
# TCU's CAN frames to the board's USART2).  Same plant loop, lockstep, records and outputs.
PIL1 := $(BUILD)/host/sil/adcs_pil1
PIL1_FW_OBJS := $(addprefix $(BUILD)/host/obj/,firmware/bsp/host/host_link.o sim/ground/fw_ground.o \
    sim/pil_host/host_can_pil.o sim/pil_host/fw_backend_pil.o sim/pil_host/pil_serial.o \
    firmware/bsp/host/fw_scenario_params.o firmware/pil/pil_link.o firmware/pil/pil_record.o)
$(PIL1): $(BUILD)/host/obj/sim/sil/sil_single_main.o $(SIL_SIM_OBJS_host) $(PIL1_FW_OBJS) \
        $(BUILD)/host/obj/sim/sil/sil_plant_backend.o $(BUILD)/host/obj/sim/sil/sil_field_ahead.o \
        $(SIL_TCU_host) $(SIL_CANFW_host) $(BUILD)/host/lib/libadcs_fw.a $(BUILD)/host/lib/libscenario.a \
        $(BUILD)/host/lib/libplant.a $(SIL_LIBS_host)
	@mkdir -p $(@D)
	$(CC) $(VLDFLAGS_host) -o $@ $^ $(LCM_LIBS) -lm
ALL_TARGETS += $(PIL1)

PIL_SCENARIO ?= default
PIL_SECONDS  ?= 7200  # past the DETUMBLE -> STABILIZE switch (~6000 s) of default
# default: its first 2 orbits (2 x 5740 s); paper001_slew: whole
PIL_LOOP_SCENARIOS ?= default:11480 paper001_slew:
EXTERNAL_PROGS += qemu-system-arm valgrind callgrind_annotate
PIL_DEPS = $(PIL_ELF) $(PIL_HOST) $(SIL_REAL_BINS) $(SIL_GEN_STAMP) $(IO_JSON)
PIL_LOOP_DEPS = $(PIL1) $(FLIGHT_PIL_ELF) $(SIL_REAL_BINS) $(SIL_GEN_STAMP) $(IO_JSON)

.PHONY: _pil _pil-replay
_pil: $(PIL_LOOP_DEPS)
	@set -e; for sd in $(PIL_LOOP_SCENARIOS); do s=$${sd%%:*}; d=$${sd#*:}; \
	    $(VENV_PY) tools/adcs_harness/pil/pil_loop.py $$s --build $(BUILD) $${d:+--duration-s $$d}; done
_pil-replay: $(PIL_DEPS)
	$(VENV_PY) tools/adcs_harness/pil/pil.py --build $(BUILD) --scenario $(PIL_SCENARIO) --duration-s $(PIL_SECONDS)

# make test: a short replay (10 simulated minutes of the default scenario); the closed loop's
# short runs are tests/py/test_pil_closed_loop.py.
EXTRA_TEST_DEPS += $(PIL_DEPS) $(PIL_LOOP_DEPS)
EXTRA_TESTS += pil_short=$(VENV_PY)~tools/adcs_harness/pil/pil.py~--build~$(BUILD)~--work~$(BUILD)/pil-short~--duration-s~600

.PHONY: bench-pil bench-pil-loop
bench-pil: $(PIL_DEPS)
	@$(VENV_PY) tools/adcs_harness/bench/bench_pil.py --build $(BUILD)
bench-pil-loop: $(PIL_LOOP_DEPS)
	@$(VENV_PY) tools/adcs_harness/bench/bench_pil_loop.py --build $(BUILD)
_bench: bench-pil bench-pil-loop
