/** @file board.h  @brief The STM32F405 board's implementation of the HAL (firmware/hal/adcs_hal.h)
 *  and its cycle trigger, in one of two link configurations chosen when board.c is compiled:
 *
 *    default              SPI magnetometer and gyro, TIM1 PWM coils, bxCAN to the TCU; the
 *                         cycle runs on the TIM2 period (the flight image).
 *    ADCS_BOARD_LINK_PIL  closed-loop processor-in-the-loop: sensor samples arrive as SAMPLE
 *                         frames on USART1 and the cycle runs when one has arrived; the
 *                         output goes back as ANSWER + STATS frames; CAN frames to and from
 *                         the TCU travel as SLCAN lines on USART2; no coil drive (the TCU
 *                         drives the coils).  Link: proto/pil_frame.h, pil/pil_link.h.
 *
 *  main.c is the same for both: board_init, board_started once the app is initialized, then
 *  `for (;;) { while (!board_cycle_due()) board_idle(); adcs_app_step_hal(...); }`. */
#ifndef STM32F4_BOARD_H
#define STM32F4_BOARD_H

#include <stdbool.h>
#include <stdint.h>

#include "bsp/stm32f4/drivers.h"
#include "app/adcs_params.h"
#include "hal/adcs_hal.h"

/** What the board reports once after a reset (the PIL configuration sends it as BOOT). */
typedef struct {
    uint32_t        core_hz;      /**< [Hz] core clock in use (HSI fallback: 16 MHz) */
    bool            pll_locked;
    AdcsStatus      init_status;  /**< adcs_app_init's */
    uint16_t        param_index;  /**< refused parameter's table index, 0xFFFF if none */
    BoardResetCause reset_cause;
} BoardBootInfo;

/** Initializes the devices and fills *hal with this board's operations. */
void board_init(AdcsHal *hal);
/** Once, after the application was initialized and the interrupts enabled. */
void board_started(const BoardBootInfo *boot);
/** true when the next cycle is due: TIM2 period elapsed (default) / a SAMPLE arrived (PIL). */
bool board_cycle_due(void);
/** Between cycles: sleep until an interrupt (default) / service the links, then sleep (PIL). */
void board_idle(void);
/** true once after a new stored parameter set was committed (PIL: PARAM frames from the host,
 *  what flash holds on silicon), copied into *params; the application is then initialised
 *  with it as at a boot (validated as a whole there) and board_started announces it again.
 *  The default configuration has no uplink of a stored set yet: always false. */
bool board_take_stored_params(AdcsParams *params);

#endif
