# Plant model library (C99, double precision, no firmware dependency) and the scenario
# language (sim/scenario: the harness's configuration files).  libscenario.a's
# scenario_plant.o binds the parser to the plant: a program calling scenario_load links
# libscenario.a before libplant.a; one parsing only the firmware's lines
# (scenario_load_with(NULL, ...)) links libscenario.a alone.
SIM_PLANT_SRC    := $(sort $(shell find sim/plant -name '*.c'))
SIM_SCENARIO_SRC := $(sort $(wildcard sim/scenario/*.c))
SIM_EXTRA_CFLAGS :=

define SIM_LIB_RULE
$(BUILD)/$(1)/lib/libplant.a: $(patsubst %.c,$(BUILD)/$(1)/obj/%.o,$(SIM_PLANT_SRC))
	@mkdir -p $$(@D)
	rm -f $$@ && ar rcs $$@ $$^
$(BUILD)/$(1)/lib/libscenario.a: $(patsubst %.c,$(BUILD)/$(1)/obj/%.o,$(SIM_SCENARIO_SRC))
	@mkdir -p $$(@D)
	rm -f $$@ && ar rcs $$@ $$^
endef
$(foreach v,$(VARIANTS),$(eval $(call SIM_LIB_RULE,$(v))))

# The plant's SGP4 as a command-line printer, for the test against the python sgp4 oracle
# (tests/py/test_sgp4_oracle.py).
SGP4_PRINT := $(BUILD)/host/tools/sgp4_print
$(SGP4_PRINT): $(BUILD)/host/obj/tools/c/sgp4_print.o $(BUILD)/host/lib/libplant.a
	@mkdir -p $(@D)
	$(CC) $(VLDFLAGS_host) -o $@ $^ -lm
ALL_TARGETS     += $(SGP4_PRINT)
EXTRA_TEST_DEPS += $(SGP4_PRINT)

# The truth orbit sampled at fixed times (tools/c/orbit_dump.c), for the Cowell oracle test
# (tests/py/test_orbit_cowell.py) and its step study.
ORBIT_DUMP := $(BUILD)/host/tools/orbit_dump
$(ORBIT_DUMP): $(BUILD)/host/obj/tools/c/orbit_dump.o $(BUILD)/host/lib/libscenario.a \
               $(BUILD)/host/lib/libplant.a
	@mkdir -p $(@D)
	$(CC) $(VLDFLAGS_host) -o $@ $^ -lm
ALL_TARGETS     += $(ORBIT_DUMP)
EXTRA_TEST_DEPS += $(ORBIT_DUMP)
# The plant's ephemerides and the firmware's almanac as a command-line printer, for the test
# against an independent ephemeris (tests/py/test_sun_oracle.py).
SUN_PRINT := $(BUILD)/host/tools/sun_print
$(SUN_PRINT): $(BUILD)/host/obj/tools/c/sun_print.o $(BUILD)/host/lib/libplant.a \
              $(BUILD)/host/lib/libadcs_fw.a
	@mkdir -p $(@D)
	$(CC) $(VLDFLAGS_host) -o $@ $^ -lm
ALL_TARGETS     += $(SUN_PRINT)
EXTRA_TEST_DEPS += $(SUN_PRINT)

# The on-board orbit's error against the truth after one uplink (tools/c/orbit_error.c): the
# plant's truth beside the firmware's float est_orbit / est_field / est_sun (issue 16 item 3).
ORBIT_ERROR := $(BUILD)/host/tools/orbit_error
$(ORBIT_ERROR): $(BUILD)/host/obj/tools/c/orbit_error.o \
                $(BUILD)/host/obj/firmware/bsp/host/fw_scenario_params.o \
                $(BUILD)/host/lib/libadcs_fw.a $(BUILD)/host/lib/libscenario.a \
                $(BUILD)/host/lib/libplant.a
	@mkdir -p $(@D)
	$(CC) $(VLDFLAGS_host) -o $@ $^ -lm
ALL_TARGETS     += $(ORBIT_ERROR)
EXTRA_TEST_DEPS += $(ORBIT_ERROR)
