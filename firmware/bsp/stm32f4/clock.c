/** @file clock.c  @brief System clock tree of the flight board. */
#include "bsp/stm32f4/drivers.h"
#include "bsp/stm32f4/regs.h"

#define WAIT_LOOPS 100000u

static uint32_t core_hz = 16000000u;
static uint32_t apb1_tim_hz = 16000000u;
static uint32_t apb2_tim_hz = 16000000u;
static uint32_t apb1_hz = 16000000u;
static uint32_t apb2_hz = 16000000u;
static bool pll_locked;

static bool wait_set(volatile uint32_t *reg, uint32_t mask)
{
    for (uint32_t i = 0; i < WAIT_LOOPS; i++) {
        if ((*reg & mask) != 0u) {
            return true;
        }
    }
    return false;
}

uint32_t clock_init(void)
{
    RCC_CR |= (1u << 16); /* HSEON */
    if (!wait_set(&RCC_CR, 1u << 17)) {
        return core_hz; /* no crystal: stay on HSI */
    }
    /* PLL: M = 8, N = 336, P = 2 -> 168 MHz; Q = 7 -> 48 MHz. */
    RCC_PLLCFGR = 8u | (336u << 6) | (0u << 16) | (1u << 22) | (7u << 24);
    RCC_CR |= (1u << 24); /* PLLON */
    if (!wait_set(&RCC_CR, 1u << 25)) {
        return core_hz;
    }
    pll_locked = true; /* locked; core_hz says whether the switch to it took */
    FLASH_ACR = (1u << 8) | (1u << 9) | (1u << 10) | 5u; /* prefetch, caches, 5 wait states */
    /* AHB /1, APB1 /4, APB2 /2, then switch to PLL. */
    RCC_CFGR = (RCC_CFGR & ~0xFCF3u) | (5u << 10) | (4u << 13) | 2u;
    for (uint32_t i = 0; i < WAIT_LOOPS; i++) {
        if (((RCC_CFGR >> 2) & 3u) == 2u) {
            core_hz = 168000000u;
            apb1_tim_hz = 84000000u;
            apb2_tim_hz = 168000000u;
            apb1_hz = 42000000u;
            apb2_hz = 84000000u;
            break;
        }
    }
    return core_hz;
}

uint32_t clock_apb1_timer_hz(void) { return apb1_tim_hz; }
uint32_t clock_apb2_timer_hz(void) { return apb2_tim_hz; }
uint32_t clock_apb1_hz(void) { return apb1_hz; }
uint32_t clock_apb2_hz(void) { return apb2_hz; }
bool clock_pll_locked(void) { return pll_locked; }
