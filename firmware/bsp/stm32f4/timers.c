/** @file timers.c  @brief Time base (TIM5), fixed-rate cycle interrupt (TIM2), cycle counter
 *  (TIM4), coil PWM (TIM1) and the independent watchdog. */
#include "bsp/cortexm/cortexm.h"
#include "bsp/stm32f4/drivers.h"
#include "bsp/stm32f4/regs.h"

static uint32_t tb_last;
static uint64_t tb_high;

void timebase_init(void)
{
    RCC_APB1ENR |= (1u << 3); /* TIM5 */
    TIM_PSC(TIM5_BASE) = clock_apb1_timer_hz() / 1000000u - 1u;
    TIM_ARR(TIM5_BASE) = 0xFFFFFFFFu;
    TIM_EGR(TIM5_BASE) = 1u;
    TIM_CR1(TIM5_BASE) = 1u;
    tb_last = 0u;
    tb_high = 0u;
}

uint64_t timebase_us(void)
{
    /* Called at least once per cycle (0.1 s), far inside the 71 min wrap of 32 bits. */
    uint32_t now = TIM_CNT(TIM5_BASE);
    if (now < tb_last) {
        tb_high += 1ull << 32;
    }
    tb_last = now;
    return tb_high | now;
}

static volatile uint32_t cycle_pending;
static volatile uint32_t cycle_overruns;
static volatile uint32_t cycle_ticks;

void cycle_timer_init(uint32_t rate_hz)
{
    RCC_APB1ENR |= 1u; /* TIM2 */
    uint32_t tick_hz = 10000u;
    TIM_PSC(TIM2_BASE) = clock_apb1_timer_hz() / tick_hz - 1u;
    TIM_ARR(TIM2_BASE) = tick_hz / rate_hz - 1u;
    TIM_EGR(TIM2_BASE) = 1u;
    TIM_SR(TIM2_BASE) = 0u;
    TIM_DIER(TIM2_BASE) = 1u; /* update interrupt */
    NVIC_ISER(IRQ_TIM2 / 32u) = 1u << (IRQ_TIM2 % 32u);
    TIM_CR1(TIM2_BASE) = 1u;
}

void TIM2_IRQHandler(void)
{
    TIM_SR(TIM2_BASE) = 0u;
    if (cycle_pending != 0u) {
        cycle_overruns++;
    }
    cycle_pending = 1u;
    cycle_ticks++;
}

uint32_t cycle_timer_ticks(void) { return cycle_ticks; }

void cycle_counter_init(void)
{
    RCC_APB1ENR |= (1u << 2); /* TIM4 */
    TIM_PSC(TIM4_BASE) = 0u;
    TIM_ARR(TIM4_BASE) = 0xFFFFu; /* silicon: 16-bit wrap; the QEMU model does not wrap */
    TIM_EGR(TIM4_BASE) = 1u;
    TIM_DIER(TIM4_BASE) = 0u;
    TIM_CR1(TIM4_BASE) = 1u;
}

uint32_t cycle_counter_now(void) { return TIM_CNT(TIM4_BASE); }

bool cycle_timer_take(void)
{
    if (cycle_pending == 0u) {
        return false;
    }
    cycle_pending = 0u;
    return true;
}

uint32_t cycle_timer_overruns(void) { return cycle_overruns; }

#define PWM_HZ 20000u

void pwm_init(void)
{
    RCC_AHB1ENR |= 0x3u;      /* GPIOA, GPIOB */
    RCC_APB2ENR |= 1u;        /* TIM1 */
    /* PA8, PA9, PA10 = TIM1_CH1..3 (AF1); PB0..PB2 = polarity outputs. */
    GPIO_MODER(GPIOA_BASE) = (GPIO_MODER(GPIOA_BASE) & ~(0x3Fu << 16)) | (0x2Au << 16);
    GPIO_AFRH(GPIOA_BASE) = (GPIO_AFRH(GPIOA_BASE) & ~0xFFFu) | 0x111u;
    GPIO_MODER(GPIOB_BASE) = (GPIO_MODER(GPIOB_BASE) & ~0x3Fu) | 0x15u;
    TIM_PSC(TIM1_BASE) = 0u;
    TIM_ARR(TIM1_BASE) = clock_apb2_timer_hz() / PWM_HZ - 1u;
    TIM_CCMR1(TIM1_BASE) = (6u << 4) | (1u << 3) | (6u << 12) | (1u << 11); /* PWM1, preload */
    TIM_CCMR2(TIM1_BASE) = (6u << 4) | (1u << 3);
    TIM_CCER(TIM1_BASE) = (1u << 0) | (1u << 4) | (1u << 8);
    TIM_BDTR(TIM1_BASE) = (1u << 15); /* main output enable */
    pwm_off();
    TIM_EGR(TIM1_BASE) = 1u;
    TIM_CR1(TIM1_BASE) = (1u << 7) | 1u;
}

void pwm_set(const float duty[3])
{
    uint32_t period = TIM_ARR(TIM1_BASE) + 1u;
    for (uint32_t k = 0; k < 3u; k++) {
        float d = duty[k];
        if (!(d >= -1.0f && d <= 1.0f)) { /* NaN or out of range: that coil off */
            d = 0.0f;
        }
        uint32_t pin = 1u << k;
        GPIO_BSRR(GPIOB_BASE) = (d < 0.0f) ? pin : (pin << 16);
        float mag = (d < 0.0f) ? -d : d;
        TIM_CCR(TIM1_BASE, k + 1u) = (uint32_t)(mag * (float)period);
    }
}

void pwm_off(void)
{
    for (uint32_t k = 1; k <= 3u; k++) {
        TIM_CCR(TIM1_BASE, k) = 0u;
    }
}

/* Coils-off window: TIM5 channel 1 compares against the free-running microsecond counter
 * and switches the coil PWM off when the commanded on-time has elapsed. */
void coil_off_after_us(uint32_t us)
{
    TIM_CCR(TIM5_BASE, 1u) = TIM_CNT(TIM5_BASE) + us;
    TIM_SR(TIM5_BASE) = ~(1u << 1);
    TIM_DIER(TIM5_BASE) |= (1u << 1);
    NVIC_ISER(IRQ_TIM5 / 32u) = 1u << (IRQ_TIM5 % 32u);
}

void TIM5_IRQHandler(void)
{
    TIM_SR(TIM5_BASE) = ~(1u << 1);
    TIM_DIER(TIM5_BASE) &= ~(1u << 1);
    pwm_off();
}

void iwdg_init(uint32_t timeout_ms)
{
    IWDG_KR = 0x5555u;   /* unlock PR/RLR */
    IWDG_PR = 3u;        /* /32: 1 kHz from LSI 32 kHz */
    uint32_t reload = timeout_ms > 4095u ? 4095u : timeout_ms;
    IWDG_RLR = reload;
    IWDG_KR = 0xAAAAu;
    IWDG_KR = 0xCCCCu;   /* start: cannot be stopped until reset */
}

void iwdg_kick(void) { IWDG_KR = 0xAAAAu; }
