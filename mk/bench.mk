# Component benchmarks under `make bench` (tools/c/bench/*.c; the SIL's and PIL's are in sil.mk
# and pil.mk): the plant (cost per simulated second per field model, one IGRF orbit against
# the 0.5 s target, the accuracy cost of the once-per-step field), the field models alone,
# and the reaction-wheel slew (per-cycle and planning cost).  Compiled by the host variant's
# rules like everything else; each links only what it measures.
BENCH_PLANT  := $(BUILD)/host/bench/bench_plant
BENCH_GEOMAG := $(BUILD)/host/bench/bench_geomag
BENCH_SLEW   := $(BUILD)/host/bench/bench_slew
BENCH_GEOMAG_OBJS := $(addprefix $(BUILD)/host/obj/sim/plant/,orbit.o orbit_cowell.o atmosphere.o geomag.o sun.o \
                       sun_vsop87.o)

$(BENCH_PLANT): $(BUILD)/host/obj/tools/c/bench/bench_plant.o $(BUILD)/host/lib/libplant.a
$(BENCH_GEOMAG): $(BUILD)/host/obj/tools/c/bench/bench_geomag.o $(BENCH_GEOMAG_OBJS)
$(BENCH_SLEW): $(BUILD)/host/obj/tools/c/bench/bench_slew.o $(BUILD)/host/lib/libadcs_fw.a
$(BENCH_PLANT) $(BENCH_GEOMAG) $(BENCH_SLEW):
	@mkdir -p $(@D)
	$(CC) $(VLDFLAGS_host) -o $@ $^ -lm

.PHONY: bench-plant bench-geomag bench-slew
bench-plant: $(BENCH_PLANT)
	$(BENCH_PLANT)
bench-geomag: $(BENCH_GEOMAG)
	$(BENCH_GEOMAG) sim/data/igrf14coeffs.txt
bench-slew: $(BENCH_SLEW)
	$(BENCH_SLEW)

_bench: bench-plant bench-geomag bench-slew
ALL_TARGETS += $(BENCH_PLANT) $(BENCH_GEOMAG) $(BENCH_SLEW)
