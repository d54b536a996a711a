/** @file wheels.h  @brief Reaction-wheel drive: DC motor with independent excitation (paper 001,
 *  eq. 2.3), voltage and speed limits, viscous and Coulomb bearing friction.
 *
 *  Paper 001: U = (T_g dH/dt + H) / (mu I_M), i.e. T_g dH/dt = mu I_M U - H, with H = I_M Omega
 *  (rotor speed relative to the body).  As a DC motor with winding resistance R, torque constant
 *  k_t and back-EMF constant k_e (inductance neglected): torque = (k_t/R)(U - k_e Omega), so
 *  mu = 1/k_e (no-load speed per volt) and T_g = I_M R / (k_t k_e) (mechanical time constant).
 *  Here the motor torque is  tau_m = (I_M / T_g) (mu U - Omega), which reduces to (2.3) for a
 *  body at rest; the rotor also carries bearing friction
 *      tau_f = c_v Omega + tau_c tanh(Omega / omega_c)
 *  (Coulomb friction smoothed over omega_c so RK4 sees a smooth right-hand side).
 *  Both act between rotor and body: internal torques.
 *
 *  Defaults (wheel_params_default): the paper's I_M = 0.15 kg m^2, T_g = 3.33 s, U_max = 24 V.
 *  0.15 kg m^2 is the rotor of a 100 N m s, 6000 rpm wheel (HR16 class: 100/628 = 0.16), so the
 *  speed limit is 6000 rpm = 628.3 rad/s and mu = 628.3 / 24 = 26.18 rad/s/V (k_e = 38 mV s/rad):
 *  the no-load speed at U_max is the speed limit, mu I_M U_max = 94 N m s, and the paper's
 *  H0 = 20 N m s is held by 20/(mu I_M) = 5.1 V.  The same mu is the firmware's default
 *  (firmware/core/slew, adcs_params "wheel.mu"), so the exact inverse of (2.3) the firmware
 *  applies matches the plant unless a scenario detunes one of them.  Friction: c_v = 2e-5 N m s/rad
 *  (12.6 mN m of drag at the limit), tau_c = 2 mN m, omega_c = 0.5 rad/s.
 *  Drive limits: |U| <= U_max; at or beyond +-omega_max the drive holds the voltage to the
 *  back-EMF of the limit speed (omega_max/mu) in the accelerating direction, sampled at the start
 *  of each step (as a drive's speed loop does at its own rate); braking is always allowed.
 */
#ifndef SIM_WHEELS_H
#define SIM_WHEELS_H

#include <math.h>

#include "plant/dynamics.h"

typedef struct {
    double i_m_kgm2;          /**< [kg m^2] rotor axial inertia (paper I_M) */
    double t_g_s;             /**< [s] motor mechanical time constant (paper T_g) */
    double mu_rad_s_per_V;    /**< [rad/s/V] speed gain = 1/k_e (paper mu) */
    double u_max_V;           /**< [V] drive voltage limit (paper U_ms) */
    double omega_max_rad_s;   /**< [rad/s] speed limit enforced by the drive */
    double c_visc_Nms;        /**< [N m s/rad] viscous friction */
    double tau_coulomb_Nm;    /**< [N m] Coulomb friction */
    double omega_coulomb_rad_s; /**< [rad/s] smoothing width of the Coulomb term */
} WheelParams;

void       wheel_params_default(WheelParams *p);
PhysStatus wheel_params_check(const WheelParams *p);

/** Voltage the drive applies [V] for command u_cmd at relative speed omega_rel (voltage and
 *  speed limits). A non-finite command gives 0 V. */
static inline double wheel_limit_voltage(const WheelParams *p, double u_cmd_V, double omega_rel)
{
    if (!isfinite(u_cmd_V)) {
        return 0.0;
    }
    double u = u_cmd_V <= p->u_max_V ? u_cmd_V : p->u_max_V; /* fmax/fmin without libm */
    u = u >= -p->u_max_V ? u : -p->u_max_V;
    /* At the speed limit the drive holds the voltage to the limit speed's back-EMF in the
     * accelerating direction: the rotor then settles at omega_max, and braking stays free. */
    double u_hold = p->omega_max_rad_s / p->mu_rad_s_per_V;
    if (omega_rel >= p->omega_max_rad_s && u > u_hold) {
        u = u_hold;
    } else if (omega_rel <= -p->omega_max_rad_s && u < -u_hold) {
        u = -u_hold;
    }
    return u;
}

/** Motor torque on the rotor [N m]: (I_M/T_g)(mu U - Omega). */
double wheel_motor_torque(const WheelParams *p, double u_V, double omega_rel_rad_s);
/** Bearing friction torque on the rotor [N m] (opposes Omega; sign as Omega). */
double wheel_friction_torque(const WheelParams *p, double omega_rel_rad_s);
/** tanh(x) for the Coulomb friction term, cheaper than libm's (no expm1): an odd polynomial
 *  (10 terms, least-squares fit on [0, 0.5], approximation error < 3e-18 relative) below
 *  |x| = 0.5 and 1 - 2 / (exp(2|x|) + 1) above.  Agrees with libm tanh within 3 ulp (measured
 *  at 2e6 points, uniform in [-30, 30] and log-spread down to 1e-16); NaN gives NaN. */
static inline double wheel_tanh(double x)
{
    double a = fabs(x);
    if (a < 0.5) {
        /* tanh(x) = x + x^3 P(x^2); coefficients from a weighted least-squares fit of
         * (tanh(x) - x) / x^3 at 200 Chebyshev nodes (50-digit arithmetic). */
        double u = x * x;
        /* Estrin's scheme: four dependent multiply-adds instead of Horner's ten (this sits
         * in every RK4 stage for three wheels); same coefficients, error still < 0.1 ulp of
         * the result since x u p is at most an eighth of x. */
        double u2 = u * u, u4 = u2 * u2;
        double a0 = -0.33333333333333160265 + 0.13333333333299916441 * u;
        double a1 = -0.053968253945757270579 + 0.021869487783081136244 * u;
        double a2 = -0.0088632209905529803645 + 0.003591953638215406202 * u;
        double a3 = -0.0014544883916415392507 + 0.00058329968724095129008 * u;
        double a4 = -0.00021783079014437703156 + 0.000056801393819045292941 * u;
        double p = (a0 + a1 * u2) + u4 * ((a2 + a3 * u2) + u4 * a4);
        return x + x * u * p;
    }
    if (a > 19.1) {
        /* 2 / (exp(2a) + 1) < 2^-54, half an ulp below 1: the formula gives 1 exactly. */
        return x > 0.0 ? 1.0 : -1.0;
    }
    double t = 1.0 - 2.0 / (exp(2.0 * a) + 1.0);
    return x < 0.0 ? -t : (x > 0.0 ? t : x); /* x is NaN here only: NaN */
}

#endif
