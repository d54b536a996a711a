/** @file insn_counter.c  @brief CMSDK APB TIMER0 (0x40000000) as a free-running down-counter. */
#include "bsp/mps2_an386/insn_counter.h"

#define TIMER0_CTRL   (*(volatile uint32_t *)0x40000000u)
#define TIMER0_VALUE  (*(volatile uint32_t *)0x40000004u)
#define TIMER0_RELOAD (*(volatile uint32_t *)0x40000008u)

void insn_counter_init(void)
{
    TIMER0_CTRL = 0u;
    TIMER0_RELOAD = 0xFFFFFFFFu;
    TIMER0_VALUE = 0xFFFFFFFFu;
    TIMER0_CTRL = 1u; /* enable, system clock, no interrupt */
}

uint32_t insn_counter_ticks(void) { return 0xFFFFFFFFu - TIMER0_VALUE; }
