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

double wheel_motor_torque(const WheelParams *p, double u_V, double omega_rel)
{
    return p->i_m_kgm2 / p->t_g_s * (p->mu_rad_s_per_V * u_V - omega_rel);
}

double wheel_friction_torque(const WheelParams *p, double omega_rel)
{
    return p->c_visc_Nms * omega_rel +
           p->tau_coulomb_Nm * wheel_tanh(omega_rel / p->omega_coulomb_rad_s);
}
