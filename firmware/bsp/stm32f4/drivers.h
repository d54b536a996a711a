/** @file drivers.h  @brief STM32F405 peripheral drivers of the flight board layer: clocks,
 *  time base, cycle timer, coil PWM, watchdog, bxCAN, sensor SPI.  Every wait is bounded:
 *  a peripheral that does not answer sets a fault and the cycle goes on. */
#ifndef STM32F4_DRIVERS_H
#define STM32F4_DRIVERS_H

#include <stdbool.h>
#include <stdint.h>

/** HSE 8 MHz -> PLL 168 MHz (APB1 42 MHz, APB2 84 MHz).  Returns the core clock [Hz];
 *  stays on HSI 16 MHz if the crystal or PLL does not start. */
uint32_t clock_init(void);
uint32_t clock_apb1_timer_hz(void);
uint32_t clock_apb2_timer_hz(void);

/** TIM5 as a free-running 1 MHz counter, extended to 64 bits in software. */
void     timebase_init(void);
uint64_t timebase_us(void);

/** TIM2 update interrupt at rate_hz: sets a flag the main loop waits on. */
void cycle_timer_init(uint32_t rate_hz);
bool cycle_timer_take(void);  /**< true once per elapsed period (and clears it) */
uint32_t cycle_timer_overruns(void); /**< periods that elapsed while the cycle still ran */
void TIM2_IRQHandler(void);

/** TIM1 CH1..CH3 at 20 kHz drive the three coil H-bridges; PB0..PB2 select the polarity. */
void pwm_init(void);
void pwm_set(const float duty[3]);  /**< signed duty in [-1, 1] per coil */
void pwm_off(void);
/** Switch the coil PWM off after us microseconds (the magnetometer window follows). */
void coil_off_after_us(uint32_t us);
void TIM5_IRQHandler(void);

/** Independent watchdog, LSI 32 kHz: reset if not kicked within timeout_ms. */
void iwdg_init(uint32_t timeout_ms);
void iwdg_kick(void);

/** bxCAN1 on PB8/PB9.  bitrate in bit/s (125k..1M).  Returns false if the controller does
 *  not leave init mode (no transceiver/clock). */
bool can_hw_init(uint32_t bitrate);
bool can_hw_send(uint32_t id, uint8_t dlc, const uint8_t data[8]); /**< false: no free mailbox */
bool can_hw_recv(uint32_t *id, uint8_t *dlc, uint8_t data[8]);     /**< false: FIFO empty */
uint32_t can_hw_error_status(void);

/** SPI1 sensor bus: RM3100 magnetometer (CS PA4) and a 3-axis MEMS gyro (CS PA3). */
void spi_init(void);
bool mag_read_T(float b_T[3]);       /**< false on a bus timeout or data-not-ready */
bool gyro_read_rad_s(float w[3]);    /**< false on a bus timeout */

#endif
