# Plant hot path (sim/plant) at -O3 in the host variant: the RK4 stage evaluation, the IGRF
# synthesis and the sensors vectorize and unroll further than at -O2.  Without -ffast-math GCC
# neither reassociates nor contracts floating point, so the numbers are the same bit for bit
# (checked: SIL default sil.csv/sil_sim.lcmlog identical); 15 % less plant CPU time
# (callgrind 5873 -> 5576 Ir per step).  The asan variant keeps its own flags.
PERF_O3_PLANT := coils dynamics geomag orbit physics plant sensors wheels
$(foreach f,$(PERF_O3_PLANT),$(BUILD)/host/obj/sim/plant/$(f).o): VFLAGS_host := -O3 -g
