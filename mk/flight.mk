# Flight image (STM32F405, Cortex-M4F), PIL image (QEMU mps2-an386) and the Cortex-M0
# portability build.
ARM_LIBC      := --specs=nano.specs -nostartfiles -Wl,--gc-sections
ARM_APP_SRC    = $(FW_CORE_SRC) $(FW_PROTO_SRC) $(FW_APP_SRC)
ARM_APP_OBJS   = $(patsubst %.c,$(BUILD)/arm-m4f/obj/%.o,$(ARM_APP_SRC))
FLIGHT_BSP_SRC := $(wildcard firmware/bsp/cortexm/*.c firmware/bsp/stm32f4/*.c)
PIL_BSP_SRC    := $(wildcard firmware/bsp/cortexm/*.c firmware/bsp/mps2_an386/*.c firmware/pil/*.c)
FLIGHT_ELF := $(BUILD)/arm-m4f/adcs_flight_stm32f4.elf
PIL_ELF    := $(BUILD)/arm-m4f/adcs_pil_mps2.elf
PIL_HOST   := $(BUILD)/host/pil_host

# The STM32F405 board in two link configurations from the same objects except board.c
# (firmware/bsp/stm32f4/board.h): the flight image, and the closed-loop PIL image (board.c
# with -DADCS_BOARD_LINK_PIL, plus the PIL link's payload packing) that QEMU's netduinoplus2
# runs against a host plant over USART1/USART2.
FLIGHT_PIL_ELF  := $(BUILD)/arm-m4f/adcs_flight_stm32f4_pil.elf
FLIGHT_OBJ      := $(BUILD)/arm-m4f/obj
FLIGHT_COMMON_SRC := $(filter-out firmware/bsp/stm32f4/board.c,$(FLIGHT_BSP_SRC))
FLIGHT_PIL_SRC  := firmware/pil/pil_link.c firmware/pil/pil_record.c
FLIGHT_COMMON_OBJS = $(ARM_APP_OBJS) $(patsubst %.c,$(FLIGHT_OBJ)/%.o,$(FLIGHT_COMMON_SRC))
FLIGHT_BOARD_PIL_OBJ := $(FLIGHT_OBJ)/firmware/bsp/stm32f4/board_pil.o
FLIGHT_LDS := firmware/bsp/stm32f4/stm32f405rg.ld firmware/bsp/cortexm/sections.ld

# The HAL operations each board configuration registers (reached through the AdcsHal
# function pointers), and the entry points of the stack bound (main and every used IRQ).
FLIGHT_HAL_OPS := $(addprefix firmware/bsp/stm32f4/board.c:,board_time_us board_read_sensors \
    board_write_coils board_can_send board_can_recv board_watchdog_kick)
FLIGHT_PIL_HAL_OPS := $(addprefix firmware/bsp/stm32f4/board.c:,board_time_us pil_read_sensors \
    pil_can_send pil_can_recv pil_watchdog_kick pil_write_output)
FLIGHT_ROOTS := $(addprefix --root ,main TIM2_IRQHandler TIM3_IRQHandler TIM5_IRQHandler \
    USART1_IRQHandler USART2_IRQHandler)
EXTERNAL_PROGS += $(ARM_CC) $(ARM_SIZE) arm-none-eabi-nm

$(FLIGHT_BOARD_PIL_OBJ): firmware/bsp/stm32f4/board.c
	@mkdir -p $(@D)
	$(ARM_CC) $(FW_CFLAGS) $(ARM_M4F_FLAGS) -DADCS_PARAMS_NO_DOC -DADCS_BOARD_LINK_PIL -Os -g -ffunction-sections -fdata-sections -fstack-usage -fcallgraph-info=su -MMD -MP -c $< -o $@

$(FLIGHT_ELF): $(FLIGHT_COMMON_OBJS) $(FLIGHT_OBJ)/firmware/bsp/stm32f4/board.o $(FLIGHT_LDS)
	$(ARM_CC) $(ARM_M4F_FLAGS) $(ARM_LIBC) -Tfirmware/bsp/stm32f4/stm32f405rg.ld \
	    -Lfirmware/bsp/cortexm -Wl,-Map=$(@:.elf=.map) -o $@ $(filter %.o,$^) -lm

$(FLIGHT_PIL_ELF): $(FLIGHT_COMMON_OBJS) $(FLIGHT_BOARD_PIL_OBJ) $(patsubst %.c,$(FLIGHT_OBJ)/%.o,$(FLIGHT_PIL_SRC)) $(FLIGHT_LDS)
	$(ARM_CC) $(ARM_M4F_FLAGS) $(ARM_LIBC) -Tfirmware/bsp/stm32f4/stm32f405rg.ld \
	    -Lfirmware/bsp/cortexm -Wl,-Map=$(@:.elf=.map) -o $@ $(filter %.o,$^) -lm

$(PIL_ELF): $(ARM_APP_OBJS) $(patsubst %.c,$(BUILD)/arm-m4f/obj/%.o,$(PIL_BSP_SRC)) \
        firmware/bsp/mps2_an386/mps2_an386.ld firmware/bsp/cortexm/sections.ld
	$(ARM_CC) $(ARM_M4F_FLAGS) $(ARM_LIBC) -Tfirmware/bsp/mps2_an386/mps2_an386.ld \
	    -Lfirmware/bsp/cortexm -Wl,-Map=$(@:.elf=.map) -o $@ $(filter %.o,$^) -lm

$(PIL_HOST): $(BUILD)/host/lib/libadcs_fw.a $(patsubst %.c,$(BUILD)/host/obj/%.o,$(wildcard firmware/pil/*.c firmware/bsp/host_pil/*.c))
	$(CC) -fno-lto -o $@ $(filter %.o,$^) $(BUILD)/host/lib/libadcs_fw.a -lm

# Portability: the pure core (math, filters, estimation, control, protocol) for a Cortex-M0
# without FPU (soft float).
ARM_M0_FLAGS := -mcpu=cortex-m0 -mthumb -mfloat-abi=soft
$(BUILD)/arm-m0/obj/firmware/%.o: firmware/%.c
	@mkdir -p $(@D)
	$(ARM_CC) $(FW_CFLAGS) $(ARM_M0_FLAGS) -DADCS_PARAMS_NO_DOC -Os -ffunction-sections -fdata-sections -MMD -MP -c $< -o $@
$(BUILD)/arm-m0/adcs_core_m0.elf: $(patsubst %.c,$(BUILD)/arm-m0/obj/%.o,$(ARM_CORE_SRC))
	$(ARM_CC) $(ARM_M0_FLAGS) -r -nostdlib -o $@ $^

.PHONY: _flight-m0 _flight-board
_flight-m0: $(BUILD)/arm-m0/adcs_core_m0.elf
	@echo "portability: core for Cortex-M0 (soft float):"
	@$(ARM_SIZE) $<

_flight-board: $(FLIGHT_ELF) $(FLIGHT_PIL_ELF)
	@$(VENV_PY) tools/adcs_harness/dev/flight_budget.py --name "flight STM32F405" $(FLIGHT_ELF)
	@$(VENV_PY) tools/adcs_harness/dev/stack_usage.py $(patsubst %.c,$(FLIGHT_OBJ)/%.ci,$(ARM_APP_SRC) $(FLIGHT_BSP_SRC)) $(FLIGHT_ROOTS) \
	    --limit 8192 $(foreach f,$(FLIGHT_HAL_OPS),--indirect $(f))
	@echo "map file: $(FLIGHT_ELF:.elf=.map)"
	@$(VENV_PY) tools/adcs_harness/dev/flight_budget.py --name "flight STM32F405 PIL link" $(FLIGHT_PIL_ELF)
	@$(VENV_PY) tools/adcs_harness/dev/stack_usage.py $(patsubst %.c,$(FLIGHT_OBJ)/%.ci,$(ARM_APP_SRC) $(FLIGHT_COMMON_SRC) $(FLIGHT_PIL_SRC)) \
	    $(FLIGHT_BOARD_PIL_OBJ:.o=.ci) $(FLIGHT_ROOTS) --limit 8192 $(foreach f,$(FLIGHT_PIL_HAL_OPS),--indirect $(f))
	@echo "map file: $(FLIGHT_PIL_ELF:.elf=.map)"

_flight: _flight-core _flight-board _flight-m0

# make test: the PIL flight image on QEMU's netduinoplus2 (BOOT, 50 SAMPLE/ANSWER/STATS
# cycles, a garbled frame, announced CAN frames, a supervisor reset); ~2 s, bounded waits.
EXTRA_TEST_DEPS += $(FLIGHT_PIL_ELF) $(IO_JSON)
EXTRA_TESTS += pil_stm32_smoke=$(VENV_PY)~tests/e2e/pil_stm32_smoke.py~--build~$(BUILD)
ALL_TARGETS += $(FLIGHT_ELF) $(FLIGHT_PIL_ELF) $(PIL_ELF) $(PIL_HOST)
