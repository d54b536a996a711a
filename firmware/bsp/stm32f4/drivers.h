/** @file drivers.h  @brief STM32F405 peripheral drivers of the flight board layer: clocks,
 *  time base, cycle timer, coil PWM, watchdog and its supervisor, reset cause, cycle counter,
 *  bxCAN, sensor SPI, USART1/USART2.  Every wait is bounded: a peripheral that does not answer
 *  sets a fault and the cycle goes on.
 *
 *  Under QEMU (`-M netduinoplus2`, QEMU 7.2) RCC, GPIO, TIM1, bxCAN, IWDG and the flash
 *  interface are not emulated (reads 0, writes ignored): clock_init falls back to HSI,
 *  can_hw_init times out, the IWDG never fires.  TIM2..TIM5 are emulated but clocked at a fixed
 *  1 GHz of virtual time whatever RCC says (see cycle_counter_init), USART1..6 are emulated
 *  (baud rate ignored, transmit synchronous). */
#ifndef STM32F4_DRIVERS_H
#define STM32F4_DRIVERS_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/** HSE 8 MHz -> PLL 168 MHz (APB1 42 MHz, APB2 84 MHz).  Returns the core clock [Hz];
 *  stays on HSI 16 MHz if the crystal or PLL does not start. */
uint32_t clock_init(void);
uint32_t clock_apb1_timer_hz(void);
uint32_t clock_apb2_timer_hz(void);
uint32_t clock_apb1_hz(void);   /**< [Hz] APB1 peripheral clock (USART2): 42 MHz, HSI 16 MHz */
uint32_t clock_apb2_hz(void);   /**< [Hz] APB2 peripheral clock (USART1): 84 MHz, HSI 16 MHz */
bool     clock_pll_locked(void); /**< false: clock_init stayed on HSI */

/** TIM5 as a free-running 1 MHz counter, extended to 64 bits in software. */
void     timebase_init(void);
uint64_t timebase_us(void);

/** TIM2 update interrupt at rate_hz: sets a flag the main loop waits on.  Under QEMU 7.2 the
 *  timer model ignores RCC (1 GHz of virtual time, PSC + 1 divides it) and arms each next
 *  update at "now + absolute time of the hit" (hw/timer/stm32f2xx_timer.c), so its period
 *  there is about (virtual time when armed) + ARR (PSC + 1) ns: ~2.6 ms for TIM2 and ~1 ms
 *  for TIM3 in this image (`-d int` counts 11387 TIM2 and 26941 TIM3 interrupts in the
 *  same run), not the 100 ms / 1 ms they are set up for on silicon. */
void cycle_timer_init(uint32_t rate_hz);
bool cycle_timer_take(void);  /**< true once per elapsed period (and clears it) */
uint32_t cycle_timer_overruns(void); /**< periods that elapsed while the cycle still ran */
uint32_t cycle_timer_ticks(void);    /**< periods elapsed since cycle_timer_init */
void TIM2_IRQHandler(void);

/** Free-running counter for cycle measurements: TIM4 at prescaler 1 (PSC = 0), read raw.
 *  On QEMU's netduinoplus2 the stm32f2xx timer model counts virtual nanoseconds at its fixed
 *  clock-frequency of 1 GHz (RCC is not modelled and PSC + 1 divides it), and the counter is
 *  read as 32 bits, free-running (the model does not wrap it at ARR): with `-icount shift=0`
 *  one instruction is one virtual nanosecond, so a difference of two readings is the number
 *  of instructions executed in between, resolution 1 instruction, wrap 2^32 (4.29 s).  On
 *  silicon TIM4 is a 16-bit timer at the APB1 timer clock: differences are timer ticks modulo
 *  2^16 (use DWT CYCCNT there).  Checked under QEMU 7.2: a 1000-iteration subs/bne loop
 *  (2001 instructions) reads 2006 ticks, the 5 extra being the counter reads themselves. */
void     cycle_counter_init(void);
uint32_t cycle_counter_now(void);

/** Software watchdog supervisor on TIM3 (1 kHz tick from the APB1 timer clock): when
 *  supervisor_kick has not been called for timeout_ms ticks, it marks the reset in a RAM word
 *  that survives a system reset (.noinit) and requests a system reset through SCB AIRCR
 *  SYSRESETREQ.  On silicon it backs up the IWDG; under QEMU, where the IWDG is not emulated
 *  but SYSRESETREQ is, it is the watchdog path that can be exercised (the covering test of the
 *  IWDG gap).  Its tick is 1 ms on silicon; under QEMU its period follows the timer model
 *  (1 GHz of virtual time, whatever RCC says), so timeout_ms is a count of ticks there. */
void supervisor_init(uint32_t timeout_ms);
void supervisor_kick(void);
void TIM3_IRQHandler(void);

/** Why the board started, read once at reset (RCC_CSR flags, then cleared; the supervisor's
 *  RAM marker).  QEMU does not emulate RCC_CSR (reads 0): there only the supervisor's marker
 *  is seen, and a start without it is reported as power-on. */
typedef enum { BOARD_RESET_POWER = 0, BOARD_RESET_WATCHDOG = 1, BOARD_RESET_SOFTWARE = 2, BOARD_RESET_OTHER = 3 } BoardResetCause;
BoardResetCause reset_cause_read(void);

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

/** USART1 (PB6 TX / PB7 RX, AF7, APB2) and USART2 (PA2 TX / PA3 RX, AF7, APB1), 8N1.  Receive:
 *  RXNE interrupt into a 256-byte ring per port (single producer = the ISR, single consumer =
 *  the main loop, no lock needed).  When a ring is full the ISR stops taking bytes (RXNEIE
 *  off) until the main loop has read one: QEMU then holds the rest in its character device
 *  (lossless); on silicon the USART's overrun flag counts the loss.  Transmit: polled, each
 *  byte waits at most USART_TX_WAIT loops for TXE. */
typedef enum { USART_PORT1 = 0, USART_PORT2 = 1, USART_NPORTS = 2 } UsartPort;
void   usart_init(UsartPort port, uint32_t baud);
size_t usart_write(UsartPort port, const uint8_t *p, size_t n); /**< bytes written (n unless TXE timed out) */
bool   usart_getc(UsartPort port, uint8_t *c);                  /**< false: ring empty */
bool   usart_rx_pending(UsartPort port);
uint32_t usart_rx_overruns(UsartPort port);  /**< bytes lost (ORE seen) */
uint32_t usart_tx_timeouts(UsartPort port);
void USART1_IRQHandler(void);
void USART2_IRQHandler(void);

/** SPI1 sensor bus: RM3100 magnetometer (CS PA4) and a 3-axis MEMS gyro (CS PA3). */
void spi_init(void);
bool mag_read_T(float b_T[3]);       /**< false on a bus timeout or data-not-ready */
bool gyro_read_rad_s(float w[3]);    /**< false on a bus timeout */

#endif
