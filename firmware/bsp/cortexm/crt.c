/** @file crt.c  @brief C runtime start for Cortex-M boards: paint the stack, copy .data, zero
 *  .bss, enable the FPU (M4F), then main().  Symbols come from the board's linker script. */
#include <stdint.h>

#include "bsp/cortexm/cortexm.h"

extern uint32_t _sidata, _sdata, _edata, _sbss, _ebss, _sstack, _estack;
int main(void);

#define STACK_PAINT 0xA5C3A5C3u
#define STACK_PAINT_MARGIN 16u /* words below the start-up code's own stack pointer left alone */

void cortexm_reset(void)
{
    /* Paint the stack below this function's frame, so that cortexm_stack_used can find the
     * deepest word ever written (the high-water mark). */
    uintptr_t sp;
    __asm volatile("mov %0, sp" : "=r"(sp));
    for (uint32_t *p = &_sstack; (uintptr_t)(p + STACK_PAINT_MARGIN) < sp;) {
        *p++ = STACK_PAINT;
    }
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

uint32_t cortexm_stack_used(void)
{
    const volatile uint32_t *p = &_sstack;
    while (p < &_estack && *p == STACK_PAINT) {
        p++;
    }
    return (uint32_t)((uintptr_t)&_estack - (uintptr_t)p);
}

void cortexm_default_handler(void)
{
    /* Unexpected exception: stop kicking the watchdog and let it reset the board. */
    for (;;) {
        __asm volatile("nop");
    }
}
