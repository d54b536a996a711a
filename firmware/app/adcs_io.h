/** @file adcs_io.h  @brief The firmware cycle's inputs and outputs: what the HAL hands to the
 *  application each cycle and what it sends back.  Shared by every build (SIL, PIL, flight).
 *  Plain fixed-size structs, float, no pointers, so they can be logged and replayed. */
#ifndef ADCS_IO_H
#define ADCS_IO_H

#include <stdint.h>

#include "core/math/adcs_math.h"

/* AdcsSensorInput.valid bits: set by the sensor driver when its device reported success. */
#define ADCS_IN_MAG    (1u << 0)
#define ADCS_IN_GYRO   (1u << 1)
#define ADCS_IN_SUN    (1u << 2)
#define ADCS_IN_WHEELS (1u << 3)
#define ADCS_IN_TCU    (1u << 4) /**< torquer control unit telemetry fresh */
#define ADCS_IN_ATT_EXT (1u << 5) /**< att_q_BO from an external attitude source (star tracker
                                       solution, or the SIL's truth for controller-only runs) */

typedef struct {
    uint32_t seq;            /**< cycle sequence number from the time authority */
    uint64_t t_us;           /**< [us] sample time; the firmware's only clock */
    Vec3f    mag_B;          /**< [T] magnetometer, raw (sampled in the coils-off window) */
    Vec3f    gyro_B;         /**< [rad/s] gyro, raw */
    Vec3f    sun_B;          /**< [-] coarse sun sensor direction (any norm; 0 in eclipse) */
    Vec3f    wheel_speed;    /**< [rad/s] wheel tachometers */
    Vec3f    coil_current;   /**< [A] from TCU telemetry: mean current over the previous
                                  cycle's on-time (checked against the command) */
    uint32_t valid;          /**< ADCS_IN_* bits */
    Quatf    att_q_BO;       /**< external attitude, body from orbital (ADCS_IN_ATT_EXT) */
} AdcsSensorInput;

typedef enum {
    ADCS_MODE_SAFE = 0,      /**< actuators off */
    ADCS_MODE_DETUMBLE = 1,  /**< B-dot rate damping */
    ADCS_MODE_STABILIZE = 2, /**< three-axis magnetic stabilization, law (7) */
    ADCS_MODE_SLEW = 3,      /**< reaction-wheel eigenaxis slew (paper 001) */
    ADCS_MODE_POINT = 4      /**< wheels hold attitude, magnetorquers unload */
} AdcsMode;

typedef struct {
    uint32_t seq;            /**< echoes AdcsSensorInput.seq */
    uint8_t  mode;           /**< AdcsMode */
    uint8_t  valid;          /**< 1 = commands computed from valid data; 0 = safe output */
    uint16_t cmd_counter;    /**< increments every cycle a command is issued */
    Vec3f    dipole_B;       /**< [A m^2] commanded coil dipole */
    float    pwm_duty[3];    /**< [-1, 1] signed PWM duty per coil */
    float    coil_on_time_s; /**< [s] actuation duration this cycle (then coils off) */
    float    wheel_voltage[3]; /**< [V] within +-limit */
    Quatf    q_BO_est;       /**< estimated attitude, body from orbital */
    Vec3f    omega_BO_est;   /**< [rad/s] estimated body rate relative to the orbital frame */
    Vec3f    gyro_bias_est;  /**< [rad/s] */
    uint32_t faults;         /**< ADCS_FAULT_* bits (firmware/app) */
    uint8_t  att_valid;      /**< attitude estimate valid */
    uint8_t  coil_enable;    /**< 1 = drive the coils with pwm_duty for coil_on_time_s */
    uint16_t coil_seq;       /**< coil command sequence counter */
    uint8_t  wheel_enable;   /**< 1 = apply wheel_voltage; 0 = wheels unpowered (0 V) */
    uint16_t wheel_seq;      /**< wheel command sequence counter */
    uint8_t  mode_reason;    /**< AdcsModeReason of the last mode event (firmware/app/adcs_modes.h) */
    uint32_t mode_events;    /**< mode events logged since boot */
} AdcsCycleOutput;

#endif
