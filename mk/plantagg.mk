# Plant aggregate (sim/plant/plant.c, sensors, rng, scenarios): `make bench` runs the plant
# benchmark (cost per simulated second per field model, one orbit with IGRF against the
# 0.5 s target, the accuracy cost of the once-per-step field).
BENCH_PLANT := $(BUILD)/host/bench/bench_plant

$(BENCH_PLANT): tools/bench/bench_plant.c $(BUILD)/host/lib/libplant.a
	@mkdir -p $(@D)
	$(CC) $(SIM_CFLAGS) -O2 -o $@ $< $(BUILD)/host/lib/libplant.a -lm

.PHONY: bench-plant
bench-plant: $(BENCH_PLANT)
	$(BENCH_PLANT)

_bench: bench-plant
ALL_TARGETS += $(BENCH_PLANT)
