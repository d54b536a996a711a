# Plant environment (orbit, geomagnetic field, sun): field-model benchmark under `make bench`.
# Links only the environment objects so that it builds even while other plant modules change.
PLANTENV_OBJS := $(addprefix $(BUILD)/host/obj/sim/plant/,orbit.o geomag.o sun.o)
BENCH_GEOMAG  := $(BUILD)/host/bench/bench_geomag

$(BENCH_GEOMAG): tools/bench/bench_geomag.c $(PLANTENV_OBJS)
	@mkdir -p $(@D)
	$(CC) $(SIM_CFLAGS) -O2 -o $@ $< $(PLANTENV_OBJS) -lm

.PHONY: bench-geomag
bench-geomag: $(BENCH_GEOMAG)
	$(BENCH_GEOMAG) sim/data/igrf14coeffs.txt

_bench: bench-geomag
ALL_TARGETS += $(BENCH_GEOMAG)
