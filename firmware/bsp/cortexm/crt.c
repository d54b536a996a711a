/** @file crt.c  @brief C runtime start for Cortex-M boards: copy .data, zero .bss, enable the
 *  FPU (M4F), then main().  Symbols come from the board's linker script. */
#include <stdint.h>

#include "bsp/cortexm/cortexm.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss;
int main(void);

void cortexm_reset(void)
{
    const uint32_t *src = &_sidata;
    for (uint32_t *dst = &_sdata; dst < &_edata;) {
        *dst++ = *src++;
    }
    for (uint32_t *dst = &_sbss; dst < &_ebss;) {
        *dst++ = 0u;
    }
#if defined(__ARM_FP)
    /* Full access to CP10/CP11 before the first float instruction. */
    SCB_CPACR |= (0xFu << 20);
    __asm volatile("dsb\n\tisb" ::: "memory");
#endif
    (void)main();
    for (;;) {
        /* main never returns on flight; the watchdog resets us if it does. */
        __asm volatile("wfi");
    }
}

void cortexm_default_handler(void)
{
    /* Unexpected exception: stop kicking the watchdog and let it reset the board. */
    for (;;) {
        __asm volatile("nop");
    }
}
