# The firmware cycle's I/O contract (firmware/hal/adcs_io.h: sample, cycle output, valid
# bits, modes) as JSON for the Python tools (tools/adcs_harness/run/adcs_io.py): printed by a host program
# compiled from the same X-macro tables, so the tools cannot drift from the C structs.
IO_DUMP := $(BUILD)/host/tools/adcs_io_dump
IO_JSON := $(BUILD)/gen/adcs_io.json

$(IO_DUMP): $(BUILD)/host/obj/tools/c/adcs_io_dump.o $(BUILD)/host/obj/firmware/pil/pil_record.o
	@mkdir -p $(@D)
	$(CC) $(VLDFLAGS_host) -o $@ $^

$(IO_JSON): $(IO_DUMP)
	@mkdir -p $(@D)
	$< $@.tmp && mv $@.tmp $@

ALL_TARGETS     += $(IO_JSON)
EXTRA_TEST_DEPS += $(IO_JSON)

# The round-trip suite (tests/unit/sim/test_io_contract.c) speaks LCM and packs PIL records.
define IO_TEST_RULES
$(BUILD)/$(1)/obj/tests/unit/sim/test_io_contract.o: $(BUILD)/gen/lcm/.stamp
$(BUILD)/$(1)/obj/tests/unit/sim/test_io_contract.o: TEST_CFLAGS += $$(SIL_LCM_INC)
$(BUILD)/$(1)/tests/sim/test_io_contract: $(BUILD)/$(1)/obj/firmware/pil/pil_record.o \
        $(BUILD)/$(1)/lib/libsil_lcmtypes.a
$(BUILD)/$(1)/tests/sim/test_io_contract: CHECK_LIBS += $$(LCM_LIBS)
endef
$(foreach v,$(VARIANTS),$(eval $(call IO_TEST_RULES,$(v))))

# The CAN-carried round trip (tests/py/test_io_contract_can.py): the firmware host process's
# TCU port over an in-memory CAN backend, frames and records as JSON (tools/c/adcs_io_can.c).
# libcan_host.a's backend table brings the LCM backend along, hence the LCM libraries.
IO_CAN := $(BUILD)/host/tools/adcs_io_can
define IO_CAN_RULES
$(BUILD)/$(1)/tools/adcs_io_can: $(BUILD)/$(1)/obj/tools/c/adcs_io_can.o $(BUILD)/$(1)/lib/libcan_host.a \
        $(BUILD)/$(1)/lib/libadcs_fw.a $(BUILD)/$(1)/lib/libsil_lcmtypes.a
	@mkdir -p $$(@D)
	$$(CC) $$(VLDFLAGS_$(1)) -o $$@ $$^ $$(LCM_LIBS) -lm
endef
$(foreach v,$(VARIANTS),$(eval $(call IO_CAN_RULES,$(v))))

ALL_TARGETS     += $(IO_CAN)
EXTRA_TEST_DEPS += $(IO_CAN)
