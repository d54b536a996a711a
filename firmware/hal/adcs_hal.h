/** @file adcs_hal.h  @brief The hardware boundary, declared once for every build.
 *
 *  The application never calls hardware: adcs_app_cycle() is pure.  adcs_app_step_hal()
 *  (firmware/app/adcs_app.h) drives one cycle through this table of operations, which each
 *  target fills in (Paparazzi-style split, chosen at link time by the board layer):
 *    - host / SIL  (firmware/bsp/host):   LCM sensor samples and outputs, CAN over LCM/SLCAN
 *    - QEMU / PIL  (firmware/bsp/mps2_an386): recorded inputs over semihosting
 *    - STM32F4     (firmware/bsp/stm32f4): SPI sensors, timer PWM or CAN to the TCU, IWDG;
 *                  or (-DADCS_BOARD_LINK_PIL) closed-loop PIL frames on USART1, SLCAN on USART2
 *  A table of function pointers rather than extern functions: the portable library links
 *  on every target without stubs, and tests substitute a fake HAL.
 *  Every operation returns AdcsStatus (ADCS_OK or a failure the app counts); a NULL entry
 *  means "not present on this target" and is skipped.
 */
#ifndef ADCS_HAL_H
#define ADCS_HAL_H

#include <stdint.h>

#include "hal/adcs_io.h"
#include "core/control/actuators.h"
#include "core/math/adcs_status.h"
#include "proto/can_frame.h"

/** CAN: send one frame / receive one frame (ADCS_E_STATE when none is waiting).  The pair
 *  is also what the TCU port (firmware/app/adcs_tcu.h) works on, so a host backend can
 *  serve it without a whole HAL. */
typedef AdcsStatus (*AdcsCanSendFn)(void *ctx, const CanFrame *frame);
typedef AdcsStatus (*AdcsCanRecvFn)(void *ctx, CanFrame *frame);

typedef struct AdcsHal {
    void *ctx; /**< passed back to every operation (board or simulation state) */

    /** Time: monotonic microseconds of the time authority (board timer, or the plant's
     *  simulated time in SIL).  The app itself only uses AdcsSensorInput.t_us. */
    uint64_t (*time_us)(void *ctx);

    /** Sensors: one complete sample for this cycle (seq, t_us, magnetometer sampled in the
     *  coils-off window, gyro, sun, wheel tachometers, TCU telemetry, validity bits).
     *  Missing devices: leave their ADCS_IN_* bit clear, never block. */
    AdcsStatus (*read_sensors)(void *ctx, AdcsSensorInput *in);

    /** Magnetorquers: signed PWM duty per coil, on for on_time_s from the period start,
     *  then off (the magnetometer window).  enable = 0 or valid = 0: all coils off.
     *  On a TCU target (can_send/can_recv present) the same command also leaves as CAN
     *  frames through the TCU port; write_coils is then the board's own driver, or NULL. */
    AdcsStatus (*write_coils)(void *ctx, const CoilCommand *cmd);

    /** Reaction wheels: motor voltages [V], already within +-wheel.u_max.  enable = 0 or
     *  valid = 0: 0 V on every motor. */
    AdcsStatus (*write_wheels)(void *ctx, const WheelCommand *cmd);

    /** CAN to the torquer control unit (coils and wheels), see AdcsCanSendFn.  When both
     *  are present adcs_app_step_hal runs the TCU link every cycle (firmware/app/adcs_tcu.h):
     *  its telemetry goes into the sample, the cycle's commands go out as frames. */
    AdcsCanSendFn can_send;
    AdcsCanRecvFn can_recv;

    /** Watchdog: kicked once per completed cycle. */
    void (*watchdog_kick)(void *ctx);

    /** Full cycle output (telemetry / SIL answer), after the actuators were written. */
    AdcsStatus (*write_output)(void *ctx, const AdcsCycleOutput *out);
} AdcsHal;

#endif
