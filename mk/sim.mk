# Plant model library (C99, double precision, no firmware dependency).
SIM_PLANT_SRC := $(sort $(shell find sim/plant -name '*.c'))
SIM_EXTRA_CFLAGS :=

define SIM_LIB_RULE
$(BUILD)/$(1)/lib/libplant.a: $(patsubst %.c,$(BUILD)/$(1)/obj/%.o,$(SIM_PLANT_SRC))
	@mkdir -p $$(@D)
	rm -f $$@ && ar rcs $$@ $$^
endef
$(foreach v,$(VARIANTS),$(eval $(call SIM_LIB_RULE,$(v))))
