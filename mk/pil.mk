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
