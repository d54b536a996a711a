/** @file physics.h  @brief The plant's coupled physics step: rigid body + three reaction wheels
 *  + three magnetorquer coils + disturbance torques, integrated together by fixed-step RK4.
 *
 *  Integrated state (one RK4 over all of it): q_BN, omega_BN_B, the rotors' absolute axial
 *  momenta wheel_h, the coil currents.  Coil temperatures follow a slow first-order model updated
 *  once per step (thermal time constant ~25 min against a 10 ms step).  Inputs (duties, supply,
 *  wheel voltages, field, position) are held over the step, as a zero-order hold; the field is
 *  rotated into body axes at every RK4 stage with the stage attitude, so the magnetic torque is
 *  coupled to the attitude inside the step.  The quaternion is renormalized after each step.
 *
 *  Torques on the body: coil dipole x b_B, residual dipole x b_B, gravity gradient
 *  3 mu / R^5 (r_B x I r_B), tau_ext_B from the caller, and minus the rotors' momentum rates.
 *
 *  Use: physics_params_default() -> edit -> physics_params_check() -> physics_state_init() ->
 *  per plant step { fill PhysicsInputs ; physics_step() }.
 */
#ifndef SIM_PHYSICS_H
#define SIM_PHYSICS_H

#include <stdbool.h>

#include "plant/coils.h"
#include "plant/disturb.h"
#include "plant/dynamics.h"
#include "plant/wheels.h"

typedef struct {
    double inertia_B[3][3];       /**< [kg m^2] whole spacecraft, wheels locked, about the centre
                                       of mass in body axes: the tensor itself (off-diagonal =
                                       minus the products of inertia, -J_xy etc.) */
    CoilParams  coils[3];         /**< coils along body x, y, z */
    WheelParams wheels[3];        /**< wheels spinning about body x, y, z */
    bool   wheels_present;        /**< false: no rotors (wheel states held at 0) */
    double residual_dipole_B[3];  /**< [A m^2] spacecraft residual magnetic dipole */
    bool   gravity_gradient;      /**< apply the gravity-gradient torque (needs r_N) */
    double mu_m3_s2;              /**< [m^3/s^2] gravitational parameter for gravity gradient */
} PhysicsParams;

/** Constants derived from the parameters and the step, cached by physics_step so that it does
 *  not recompute them (I_b, its inverse, reciprocals, the coils' thermal decay factor) every
 *  step.  Internal: the cache holds a copy of the parameters and dt it came from, compared at
 *  every step (memcmp) and recomputed on any difference, so parameters may still be edited
 *  between steps; a zeroed state is fine. */
typedef struct {
    bool   valid;
    PhysicsParams params;    /**< the parameters the values below come from */
    double dt_s;             /**< [s] the step they come from */
    double ib[3][3];         /**< [kg m^2] I_b = I_locked - diag(I_M) */
    double ib_inv[3][3];     /**< [1/(kg m^2)] */
    double decay[3];         /**< exp(-g_th dt / c_th) per coil (unused when g_th <= 0) */
    double inv_l[3];         /**< [1/H] coil 1/L */
    double inv_im[3];        /**< [1/(kg m^2)] rotor 1/I_M (0 without wheels) */
    double k_motor[3];       /**< [N m s] I_M/T_g (0 without wheels) */
    double inv_wc[3];        /**< [s/rad] 1/omega_coulomb (0 without wheels) */
} PhysicsDerived;

typedef struct {
    double q_BN[4];          /**< scalar-first, body from inertial */
    double omega_BN_B[3];    /**< [rad/s] body rate relative to inertial, body axes */
    double wheel_h[3];       /**< [N m s] rotor ABSOLUTE axial momentum I_M (Omega + omega_s) */
    double coil_current[3];  /**< [A] */
    double coil_temp_C[3];   /**< [degC] */
    PhysicsDerived derived;  /**< cache of physics_step (internal, see PhysicsDerived) */
} PhysicsState;

typedef struct {
    double coil_duty[3];     /**< [-] signed PWM duty per coil, clamped to [-1, 1] */
    double supply_V;         /**< [V] H-bridge supply (>= 0) */
    double wheel_voltage[3]; /**< [V] commanded motor voltage (limited inside) */
    bool   wheel_coast[3];   /**< true: drive off (bridge open), no motor torque, friction only */
    double b_N[3];           /**< [T] geomagnetic field in inertial axes, held over the step */
    double r_N[3];           /**< [m] position, inertial axes (gravity gradient); may be 0 when
                                  gravity_gradient is false */
    double tau_ext_B[3];     /**< [N m] any further external torque (tests, other models) */
} PhysicsInputs;

/** Everything observable after a step (evaluated at the end-of-step state, inputs held). */
typedef struct {
    double b_B[3];                /**< [T] field in body axes */
    double dipole_coil_B[3];      /**< [A m^2] coil dipole (saturated) */
    double torque_mag_B[3];       /**< [N m] coil dipole x b_B */
    double torque_res_B[3];       /**< [N m] residual dipole x b_B */
    double torque_gg_B[3];        /**< [N m] gravity gradient */
    double torque_dist_B[3];      /**< [N m] residual + gravity gradient */
    double coil_voltage[3];       /**< [V] average bridge voltage applied */
    double coil_resistance[3];    /**< [ohm] at the coil temperature */
    double coil_power_W[3];       /**< [W] i^2 R */
    double wheel_voltage[3];      /**< [V] applied after the voltage/speed limits (0 if coasting) */
    double wheel_speed[3];        /**< [rad/s] rotor speed relative to the body (tachometer) */
    double wheel_h_rel[3];        /**< [N m s] I_M Omega: the paper's wheel momentum H */
    double wheel_motor_torque[3]; /**< [N m] on the rotor */
    double wheel_friction_torque[3]; /**< [N m] bearing friction on the rotor (opposes Omega) */
    double h_total_B[3];          /**< [N m s] total angular momentum, body axes */
    double h_total_N[3];          /**< [N m s] total angular momentum, inertial axes */
    double energy_J;              /**< [J] rotational kinetic energy, body + rotors */
} PhysicsOutputs;

/** Defaults: I = diag(20, 20, 20) kg m^2 (paper 000), default coils and wheels, no residual
 *  dipole, gravity gradient on. */
void       physics_params_default(PhysicsParams *p);
/** Checks every parameter: inertia (see dyn_inertia_check; also with the rotors' axial inertia
 *  removed), coils, wheels, residual dipole. */
PhysStatus physics_params_check(const PhysicsParams *p);
/** Checks the step inputs: all finite, supply >= 0, r_N nonzero when gravity gradient is on. */
PhysStatus physics_inputs_check(const PhysicsParams *p, const PhysicsInputs *in);

/** Initial state from attitude, body rate and rotor speeds relative to the body [rad/s];
 *  coil currents 0, coil temperatures at the coils' t_amb_C.  q is normalized. */
void physics_state_init(PhysicsState *s, const PhysicsParams *p, const double q_BN[4],
                        const double omega_BN_B[3], const double wheel_speed_rel[3]);

/** One RK4 step of dt [s].  Inputs or dt that fail the checks leave the state untouched and
 *  return the error (out, if not NULL, is then filled from the unchanged state).  out may be
 *  NULL. */
PhysStatus physics_step(PhysicsState *s, const PhysicsParams *p, const PhysicsInputs *in,
                        double dt_s, PhysicsOutputs *out);

/** Observables of a state under inputs held (no integration). */
void physics_outputs(const PhysicsState *s, const PhysicsParams *p, const PhysicsInputs *in,
                     PhysicsOutputs *out);

/** Total angular momentum (body + rotors) in inertial axes [N m s]. */
void   physics_angular_momentum_N(const PhysicsState *s, const PhysicsParams *p, double h_N[3]);
/** Rotational kinetic energy (body + rotors) [J]. */
double physics_energy(const PhysicsState *s, const PhysicsParams *p);
/** Rotor speeds relative to the body [rad/s]. */
void   physics_wheel_speed(const PhysicsState *s, const PhysicsParams *p, double omega_rel[3]);

#endif
