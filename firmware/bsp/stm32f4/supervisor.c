/** @file supervisor.c  @brief TIM3 software watchdog supervisor and the reset cause
 *  (drivers.h).
 *
 *  Why a second watchdog: the IWDG (timers.c) is the flight watchdog, but QEMU 7.2 does not
 *  emulate it (hw/arm/stm32f405_soc.c maps "IWDG" as an unimplemented device), so the path
 *  "main loop stops kicking -> reset -> boot again" could never run under emulation.  TIM3
 *  is emulated and so is SCB AIRCR SYSRESETREQ (the NVIC model requests a system reset): the
 *  supervisor exercises that path under QEMU, and backs up the IWDG on silicon. */
#include "bsp/cortexm/cortexm.h"
#include "bsp/stm32f4/drivers.h"
#include "bsp/stm32f4/regs.h"

#define SUPERVISOR_MARK 0x5D06B17Eu
#define AIRCR_VECTKEY (0x05FAu << 16)
#define AIRCR_SYSRESETREQ (1u << 2)

/* Survives a system reset: .noinit is neither loaded nor zeroed by the start-up code. */
__attribute__((section(".noinit"))) static volatile uint32_t reset_mark;

static volatile uint32_t ticks_since_kick;
static uint32_t limit_ticks;

void supervisor_init(uint32_t timeout_ms)
{
    limit_ticks = timeout_ms > 0u ? timeout_ms : 1u;
    ticks_since_kick = 0u;
    RCC_APB1ENR |= (1u << 1); /* TIM3 */
    TIM_PSC(TIM3_BASE) = clock_apb1_timer_hz() / 1000000u - 1u; /* 1 MHz */
    TIM_ARR(TIM3_BASE) = 1000u - 1u;                            /* 1 kHz update */
    TIM_EGR(TIM3_BASE) = 1u;
    TIM_SR(TIM3_BASE) = 0u;
    TIM_DIER(TIM3_BASE) = 1u;
    NVIC_ISER(IRQ_TIM3 / 32u) = 1u << (IRQ_TIM3 % 32u);
    TIM_CR1(TIM3_BASE) = 1u;
}

void supervisor_kick(void) { ticks_since_kick = 0u; }

void TIM3_IRQHandler(void)
{
    TIM_SR(TIM3_BASE) = 0u;
    uint32_t n = ticks_since_kick + 1u;
    ticks_since_kick = n;
    if (n >= limit_ticks) {
        reset_mark = SUPERVISOR_MARK;
        __asm volatile("dsb" ::: "memory");
        SCB_AIRCR = AIRCR_VECTKEY | AIRCR_SYSRESETREQ;
        __asm volatile("dsb" ::: "memory");
        for (;;) { /* the reset takes effect within a few cycles */
            __asm volatile("nop");
        }
    }
}

BoardResetCause reset_cause_read(void)
{
    uint32_t csr = RCC_CSR;
    RCC_CSR |= RCC_CSR_RMVF; /* clear the flags for the next reset */
    bool marked = reset_mark == SUPERVISOR_MARK;
    reset_mark = 0u;
    if (marked) {
        return BOARD_RESET_WATCHDOG; /* the supervisor (SFTRSTF is set too on silicon) */
    }
    if ((csr & (RCC_CSR_IWDGRSTF | RCC_CSR_WWDGRSTF)) != 0u) {
        return BOARD_RESET_WATCHDOG;
    }
    if ((csr & RCC_CSR_SFTRSTF) != 0u) {
        return BOARD_RESET_SOFTWARE;
    }
    if ((csr & RCC_CSR_PORRSTF) != 0u || csr == 0u) {
        /* csr == 0: no flag at all, which silicon never shows -- RCC_CSR is not emulated
         * (QEMU): without the supervisor's mark this is the first start. */
        return BOARD_RESET_POWER;
    }
    return BOARD_RESET_OTHER; /* pin reset, low-power reset */
}
