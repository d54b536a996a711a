/* Reaction-wheel DC-motor drive with limits and friction (see wheels.h). */
#include "plant/wheels.h"

#include <math.h>

void wheel_params_default(WheelParams *p)
{
    p->i_m_kgm2 = 0.15;
    p->t_g_s = 3.33;
    p->u_max_V = 24.0;
    p->omega_max_rad_s = 6000.0 * 2.0 * 3.14159265358979323846 / 60.0;
    p->mu_rad_s_per_V = p->omega_max_rad_s / p->u_max_V; /* no-load speed = limit */
    p->c_visc_Nms = 2e-5;
    p->tau_coulomb_Nm = 2e-3;
    p->omega_coulomb_rad_s = 0.5;
}

PhysStatus wheel_params_check(const WheelParams *p)
{
    const double v[] = {p->i_m_kgm2, p->t_g_s, p->mu_rad_s_per_V, p->u_max_V,
                        p->omega_max_rad_s, p->c_visc_Nms, p->tau_coulomb_Nm,
                        p->omega_coulomb_rad_s};
    for (unsigned k = 0; k < sizeof v / sizeof v[0]; k++) {
        if (!isfinite(v[k])) {
            return PHYS_E_NONFINITE;
        }
    }
    if (!(p->i_m_kgm2 > 0.0) || !(p->t_g_s > 0.0) || !(p->mu_rad_s_per_V > 0.0) ||
        !(p->u_max_V > 0.0) || !(p->omega_max_rad_s > 0.0) || p->c_visc_Nms < 0.0 ||
        p->tau_coulomb_Nm < 0.0 || !(p->omega_coulomb_rad_s > 0.0)) {
        return PHYS_E_WHEEL;
    }
    return PHYS_OK;
}

double wheel_limit_voltage(const WheelParams *p, double u_cmd_V, double omega_rel)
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

double wheel_motor_torque(const WheelParams *p, double u_V, double omega_rel)
{
    return p->i_m_kgm2 / p->t_g_s * (p->mu_rad_s_per_V * u_V - omega_rel);
}

double wheel_friction_torque(const WheelParams *p, double omega_rel)
{
    return p->c_visc_Nms * omega_rel +
           p->tau_coulomb_Nm * wheel_tanh(omega_rel / p->omega_coulomb_rad_s);
}

double wheel_tanh(double x)
{
    double a = fabs(x);
    if (a < 0.5) {
        /* tanh(x) = x + x^3 P(x^2); coefficients from a weighted least-squares fit of
         * (tanh(x) - x) / x^3 at 200 Chebyshev nodes (50-digit arithmetic). */
        double u = x * x;
        double p = 0.000056801393819045292941;
        p = p * u - 0.00021783079014437703156;
        p = p * u + 0.00058329968724095129008;
        p = p * u - 0.0014544883916415392507;
        p = p * u + 0.003591953638215406202;
        p = p * u - 0.0088632209905529803645;
        p = p * u + 0.021869487783081136244;
        p = p * u - 0.053968253945757270579;
        p = p * u + 0.13333333333299916441;
        p = p * u - 0.33333333333333160265;
        return x + x * u * p;
    }
    if (a > 19.1) {
        /* 2 / (exp(2a) + 1) < 2^-54, half an ulp below 1: the formula gives 1 exactly. */
        return x > 0.0 ? 1.0 : -1.0;
    }
    double t = 1.0 - 2.0 / (exp(2.0 * a) + 1.0);
    return x < 0.0 ? -t : (x > 0.0 ? t : x); /* x is NaN here only: NaN */
}
