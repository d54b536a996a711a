/** @file actuators.h  @brief Actuator commands: coil dipole -> signed PWM duty, wheel
 *  momentum rate -> motor voltage.  Every command carries a sequence counter and a
 *  validity flag; invalid commands are all-zero with enable = 0.
 *
 *  Coil i: dipole m_i = n_i A_i * current = gain_i * current  [A*m^2/A], so
 *  i_cmd = m_i / gain_i and duty = i_cmd R_i / V_supply (the H-bridge's mean voltage over
 *  the coil's resistance), clamped to +-duty_max; |duty| < deadband -> 0.
 *
 *  Wheel s (paper 001, DC motor with independent excitation, eq. (2.3)):
 *      U_s = (T_g dH_s/dt + H_s) / (mu I_M)
 *  the exact inverse of T_g dH/dt + H = mu I_M U, H = I_M Omega.  Clamped to +-u_max.
 *  The torque the wheel puts on the body is -dH/dt.
 */
#ifndef ADCS_ACTUATORS_H
#define ADCS_ACTUATORS_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

typedef struct {
    float gain_Am2_per_A[3]; /**< [A*m^2/A] effective turns x area per coil */
    float res_ohm[3];        /**< [ohm] coil resistance */
    float v_supply;          /**< [V] H-bridge supply */
    float duty_max;          /**< [-] in (0, 1] */
    float deadband;          /**< [-] |duty| below this is commanded as 0 */
} CoilDrvParams;

/** The coil command the CAN layer encodes: one per cycle. */
typedef struct {
    float    duty[3];    /**< [-1, 1] signed PWM duty per coil */
    float    on_time_s;  /**< [s] drive duration from the period start (then coils off) */
    uint16_t seq;        /**< increments on every command issued */
    uint8_t  enable;     /**< 1 = drive the coils; 0 = all off */
    uint8_t  valid;      /**< 1 = computed from valid data */
} CoilCommand;

typedef struct {
    float i_m;    /**< [kg*m^2] wheel axial inertia I_M */
    float t_g;    /**< [s] motor time constant T_g */
    float mu;     /**< [rad/s/V] speed gain */
    float u_max;  /**< [V] voltage limit (24) */
} WheelDrvParams;

typedef struct {
    float    voltage[3]; /**< [V] */
    uint16_t seq;
    uint8_t  enable;
    uint8_t  valid;
    uint8_t  saturated;  /**< bit i: wheel i clamped */
} WheelCommand;

typedef struct {
    uint16_t coilSeq, wheelSeq;
    uint32_t nCoilSat, nWheelSat, nInvalid;
} ActuatorState;

AdcsStatus coil_drv_params_check(const CoilDrvParams *p);
AdcsStatus wheel_drv_params_check(const WheelDrvParams *p);
void       actuators_reset(ActuatorState *s);

/** Dipole -> duty. enable = 0 gives the all-off command (still sequenced). */
AdcsStatus coil_command(ActuatorState *s, const CoilDrvParams *p, Vec3f m_B, float on_time_s, bool enable,
                        CoilCommand *out);
/** Dipole actually produced by a duty (forward model, for telemetry and tests). */
Vec3f coil_dipole_from_duty(const CoilDrvParams *p, const float duty[3]);

/** Momentum rate dH/dt [N*m] and present momentum H = I_M Omega [N*m*s] -> voltages. */
AdcsStatus wheel_command(ActuatorState *s, const WheelDrvParams *p, Vec3f h_B, Vec3f hdot_B, bool enable,
                         WheelCommand *out);

/** Voltages computed elsewhere (e.g. the slew planner) -> a sequenced, clamped command. */
AdcsStatus wheel_command_voltage(ActuatorState *s, const WheelDrvParams *p, const float u_V[3], bool enable,
                                 WheelCommand *out);

#endif
