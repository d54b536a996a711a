/** @file coils.h  @brief Magnetorquer coil (torque rod) with its H-bridge: signed PWM duty ->
 *  average bridge voltage -> L/R current with copper resistance R(T) -> saturating dipole,
 *  plus a first-order thermal model.
 *
 *  Electrical: L di/dt = duty * V_supply - R(T) i,  R(T) = R20 (1 + alpha (T - 20 degC)),
 *  alpha = 0.00393 /degC (annealed copper).  The PWM period (tens of kHz) is far below the
 *  plant step, so the bridge is modelled by its average voltage; duty 0 shorts the coil
 *  (slow decay), and the current then decays through R with time constant L/R.
 *  Magnetic: m = k i, clamped to +-m_max (core saturation, the paper's 7 A m^2 per axis).
 *  Thermal: C dT/dt = i^2 R(T) - G (T - T_amb).
 *
 *  Defaults (coil_params_default), a 150 kg spacecraft's ferromagnetic-core torque rod of the
 *  7-10 A m^2 class: L = 0.5 H, R20 = 25 ohm (the firmware's coil.res default; tau = L/R = 20 ms),
 *  for a 12 V bridge supply (set by the plant: 0.48 A, 5.8 W per rod at full duty),
 *  k = 16 A m^2/A (7.7 A m^2 at 20 degC; the paper's m_max = 7 A m^2 is reached at 0.44 A, i.e.
 *  at full duty up to ~45 degC, above which the hot winding's resistance caps the dipole),
 *  C = 150 J/degC (0.4 kg of copper), G = 0.1 W/degC to the structure (thermal time constant
 *  25 min, ~50 degC rise at continuous full duty), T_amb = 20 degC.
 */
#ifndef SIM_COILS_H
#define SIM_COILS_H

#include <math.h>

#include "plant/dynamics.h"

#define COIL_ALPHA_CU_PER_C 0.00393 /**< [1/degC] copper resistance temperature coefficient */

typedef struct {
    double l_H;            /**< [H] inductance */
    double r20_ohm;        /**< [ohm] resistance at 20 degC */
    double alpha_per_C;    /**< [1/degC] resistance temperature coefficient */
    double k_Am2_per_A;    /**< [A m^2/A] dipole per ampere (linear range) */
    double m_max_Am2;      /**< [A m^2] saturation dipole */
    double c_th_J_per_C;   /**< [J/degC] heat capacity of the winding */
    double g_th_W_per_C;   /**< [W/degC] thermal conductance to the structure */
    double t_amb_C;        /**< [degC] structure temperature */
} CoilParams;

void       coil_params_default(CoilParams *p);
PhysStatus coil_params_check(const CoilParams *p);

/** R(T) [ohm]. */
static inline double coil_resistance(const CoilParams *p, double temp_C)
{
    double r = p->r20_ohm * (1.0 + p->alpha_per_C * (temp_C - 20.0));
    /* The linear law goes through zero near -234 degC; never reached in orbit, but keep the
     * resistance positive so the L/R model stays stable for any temperature fed in. */
    double r_min = 1e-3 * p->r20_ohm;
    return r > r_min ? r : r_min; /* fmax without the libm call (NaN -> r_min as fmax) */
}

/** Average H-bridge voltage [V]: duty clamped to [-1, 1] times the supply. */
static inline double coil_bridge_voltage(double duty, double supply_V)
{
    if (!isfinite(duty)) {
        return 0.0;
    }
    duty = duty <= 1.0 ? duty : 1.0; /* fmax(-1, fmin(1, duty)) without libm calls */
    duty = duty >= -1.0 ? duty : -1.0;
    return duty * supply_V;
}

/** di/dt [A/s] at current i, temperature T and applied voltage v. */
double coil_current_rate(const CoilParams *p, double i_A, double temp_C, double v_V);
/** Dipole [A m^2] of current i, saturating at +-m_max. */
double coil_dipole(const CoilParams *p, double i_A);
/** Temperature after dt with the current held (exact solution of the linear first-order model
 *  with R evaluated at the start temperature). */
double coil_temp_step(const CoilParams *p, double temp_C, double i_A, double dt_s);
/** coil_temp_step with its decay factor exp(-g_th dt / c_th) supplied by the caller (physics.c
 *  caches it: it only changes with the parameters or dt); the same result. */
double coil_temp_step_decay(const CoilParams *p, double temp_C, double i_A, double dt_s,
                            double decay);

#endif
