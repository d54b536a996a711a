# Reaction-wheel slew (firmware/core/slew): per-cycle and planning cost under `make bench`.
# Links only the slew and math objects, so it builds while other modules change.
SLEW_BENCH_OBJS := $(addprefix $(BUILD)/host/obj/firmware/core/,slew/slew.o math/adcs_math.o)
BENCH_SLEW      := $(BUILD)/host/bench/bench_slew

$(BENCH_SLEW): tools/bench/bench_slew.c $(SLEW_BENCH_OBJS)
	@mkdir -p $(@D)
	$(CC) $(CSTD) -D_POSIX_C_SOURCE=200809L -Ifirmware -O2 -o $@ $< $(SLEW_BENCH_OBJS) -lm

.PHONY: bench-slew
bench-slew: $(BENCH_SLEW)
	$(BENCH_SLEW)

_bench: bench-slew
ALL_TARGETS += $(BENCH_SLEW)
