# Firmware libraries (portable C99, float).  core/ and proto/ are pure (-ffreestanding,
# no HAL); app/ adds the cycle, modes and parameters on top of them.
FW_CORE_SRC  := $(sort $(shell find firmware/core -name '*.c'))
FW_PROTO_SRC := $(sort $(wildcard firmware/proto/*.c))
FW_APP_SRC   := $(sort $(wildcard firmware/app/*.c))
FW_LIB_SRC   := $(FW_CORE_SRC) $(FW_PROTO_SRC) $(FW_APP_SRC)

fw_objs = $(patsubst %.c,$(BUILD)/$(1)/obj/%.o,$(FW_LIB_SRC))

define FW_LIB_RULE
$(BUILD)/$(1)/lib/libadcs_fw.a: $(call fw_objs,$(1))
	@mkdir -p $$(@D)
	rm -f $$@ && ar rcs $$@ $$^
endef
$(foreach v,$(VARIANTS),$(eval $(call FW_LIB_RULE,$(v))))

# Flight build of the portable core (the full board image is in mk/flight.mk when present).
ARM_M4F_FLAGS := -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16
ARM_CORE_SRC   = $(FW_CORE_SRC) $(FW_PROTO_SRC)
ARM_CORE_OBJS  = $(patsubst %.c,$(BUILD)/arm-m4f/obj/%.o,$(ARM_CORE_SRC))

$(BUILD)/arm-m4f/obj/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(FW_CFLAGS) $(ARM_M4F_FLAGS) -DADCS_PARAMS_NO_DOC -Os -g -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su -MMD -MP -c $< -o $@

$(BUILD)/arm-m4f/adcs_core.elf: $(ARM_CORE_OBJS)
	@mkdir -p $(@D)
	$(ARM_CC) $(ARM_M4F_FLAGS) -r -nostdlib -o $@ $^

.PHONY: _flight-core
_flight-core: $(BUILD)/arm-m4f/adcs_core.elf
	@echo "flight core (Cortex-M4F, hard float, relocatable ELF): $<"
	@$(ARM_SIZE) $<
	@if arm-none-eabi-nm $< | grep -qwE 'malloc|free|calloc|realloc'; then \
	    echo "flight core: heap use found in the ELF" >&2; exit 1; fi
