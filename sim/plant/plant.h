/** @file plant.h  @brief The whole plant the firmware flies against: orbit, field,
 *  rigid body with three wheels, three magnetorquer coils, sensors, disturbances, or the
 *  ground test stand.  Double precision; no dependency on firmware code.
 *
 *  Use: plant_config_defaults() -> (scenario file overrides) -> plant_init() -> loop of
 *  { plant_set_coil_duty()/plant_set_wheel_voltage() ; plant_step() } with
 *  plant_sample_sensors() at each firmware cycle.  Time is owned by the plant.
 *
 *  Module headers (orbit.h, geomag.h, dynamics.h, coils.h, wheels.h, sensors.h, stand.h,
 *  scenario.h) hold the per-model parameters; PlantConfig aggregates them.
 */
#ifndef SIM_PLANT_H
#define SIM_PLANT_H

#include <stdbool.h>
#include <stdint.h>

#include "plant/geomag.h"
#include "plant/orbit.h"

typedef struct PlantConfig PlantConfig; /* defined in plant/plant_config.h */
typedef struct Plant Plant;             /* defined in plant/plant_config.h */

/** What the sensors report at one sampling instant (as the flight hardware would). */
typedef struct {
    double  t_s;              /**< [s] sample time (plant time) */
    double  mag_B[3];         /**< [T] magnetometer (includes coil pollution, noise, faults) */
    double  gyro_B[3];        /**< [rad/s] gyro: inertial body rate averaged since the previous
                                   sample (an integrating gyro) + errors */
    double  sun_B[3];         /**< [-] coarse sun sensor unit vector */
    double  wheel_speed[3];   /**< [rad/s] tachometers */
    double  coil_current[3];  /**< [A] coil current sense (reported by the TCU) */
    double  coil_temp_C[3];   /**< [degC] coil temperature (reported by the TCU) */
    double  supply_V;         /**< [V] coil H-bridge supply */
    bool    mag_valid, gyro_valid, sun_valid, wheel_valid;
    bool    att_valid;        /**< an attitude sensor reported (the stand's angle encoder) */
    double  att_q_BO[4];      /**< its attitude, body from reference, scalar first */
} PlantSensors;

/** Ground truth, for logs, plots and tests (never given to the firmware). */
typedef struct {
    double t_s;
    double q_BN[4];          /**< scalar-first, body from inertial */
    double q_BO[4];          /**< body from orbital */
    double omega_BN_B[3];    /**< [rad/s] */
    double omega_BO_B[3];    /**< [rad/s] body rate relative to the orbital frame */
    double euler_yzx[3];     /**< [rad] alpha, beta, gamma of dcm_BO (papers' angles) */
    double h_wheel_B[3];     /**< [N m s] wheel momenta */
    double wheel_speed[3];   /**< [rad/s] */
    double wheel_voltage[3]; /**< [V] applied (after limiting) */
    double b_B[3];           /**< [T] true geomagnetic field in body axes */
    double dipole_B[3];      /**< [A m^2] coil dipole */
    double coil_current[3];  /**< [A] */
    double torque_mag_B[3];  /**< [N m] magnetic torque of the coils */
    double torque_dist_B[3]; /**< [N m] disturbance torques (gravity gradient + residual, and
                                  SRP and drag when on) */
    double torque_srp_B[3];  /**< [N m] solar radiation pressure (0 when off) */
    double torque_aero_B[3]; /**< [N m] aerodynamic drag (0 when off) */
    double lit_fraction;     /**< [-] of the solar disk (the cylinder: 0 or 1) */
    double u_rad;            /**< [rad] argument of latitude */
    double h_total_N[3];     /**< [N m s] total angular momentum, inertial axes */
    double energy_J;         /**< [J] rotational kinetic energy (body + wheels) */
    bool   eclipse;
} PlantTruth;

/** The environment torques over the steps taken (plant_step), for the run's accounting. */
typedef struct {
    bool     srp_on, aero_on;
    double   max_srp_Nm;    /**< [N m] largest |SRP torque| */
    double   max_aero_Nm;   /**< [N m] largest |drag torque| */
    double   min_lit;       /**< [-] smallest lit fraction seen (SRP on) */
    uint64_t steps;         /**< steps accounted */
} PlantEnvStats;

/* ---- Plant API (types in plant/plant_config.h) ---- */

/** Defaults: 550 km circular polar orbit, IGRF, paper-000 body (J = 20 kg m^2, 7 A m^2 coils),
 *  default wheels, realistic sensors, identity attitude at rest relative to O, dt = 0.01 s. */
void plant_config_defaults(PlantConfig *c);
/** Checks every field; returns 0, or -1 with a message naming the field in err. */
int  plant_config_check(const PlantConfig *c, char *err, int err_len);
/** Validates c, loads the field model, sets the initial state and seeds the sensors.
 *  Returns 0, or -1 with a message in err (p is then not usable). */
int  plant_init(Plant *p, const PlantConfig *c, char *err, int err_len);
/** Signed PWM duty per coil, clamped to [-1, 1]; a non-finite value counts as a reject and
 *  gives 0 (coil off).  Held until changed. */
void plant_set_coil_duty(Plant *p, const double duty[3]);
/** Wheel motor voltages [V] (limited by the drive model); non-finite -> 0 and counted. */
void plant_set_wheel_voltage(Plant *p, const double v[3]);
/** Wheel drive electronics off (H-bridge open): no motor torque, the wheel coasts on its
 *  bearings' friction and keeps its momentum.  0 V with the drive on is a short circuit that
 *  brakes the wheel with time constant T_g.  The next plant_set_wheel_voltage() turns the
 *  drive back on. */
void plant_set_wheel_drive_off(Plant *p, const bool off[3]);
/** Advances one fixed step dt: orbit and field evaluated once (at the step midpoint by
 *  default), SRP and drag (when on) at that time with the start-of-step attitude as the
 *  physics' external torque, then one coupled RK4 physics step.  Returns 0, or -1 if the physics refused
 *  the step (state unchanged, counted in step_errors). */
int  plant_step(Plant *p);
/** Samples every sensor at the current time (draws noise: call once per firmware cycle). */
void plant_sample_sensors(Plant *p, PlantSensors *out);
/** Ground truth at the current time (no side effects). */
void plant_truth(const Plant *p, PlantTruth *out);
/** The SRP and drag accounting since plant_init. */
void plant_env_stats(const Plant *p, PlantEnvStats *out);
/** [s] current plant time. */
double plant_time(const Plant *p);

/** The exact orbit position [m] and field [T] (inertial) at t: what the field knots hold
 *  (cfg.field_knot_s apart, at t = k * field_knot_s).  Depends on t and the models only; a
 *  Cowell orbit (orbit.model = cowell) extends its integration cache in p, so it may run in
 *  another process (a forked knot cache computed ahead), not on another thread. */
void plant_field_at(const Plant *p, double t_s, double b_N[3], double r_N[3]);
/** Where the plant takes its knots from: src(ctx, t, b_N, r_N) returns 1 with
 *  plant_field_at(p, t)'s exact values, or 0 to have the plant compute them itself.
 *  NULL restores the default.  The results do not depend on the source. */
typedef int (*PlantFieldSource)(void *ctx, double t_s, double b_N[3], double r_N[3]);
void plant_set_field_source(Plant *p, PlantFieldSource src, void *ctx);

#endif
