/* Magnetorquer coil with H-bridge and thermal model (see coils.h). */
#include "plant/coils.h"

#include <math.h>

void coil_params_default(CoilParams *p)
{
    p->l_H = 0.5;
    p->r20_ohm = 25.0;
    p->alpha_per_C = COIL_ALPHA_CU_PER_C;
    p->k_Am2_per_A = 16.0;
    p->m_max_Am2 = 7.0;
    p->c_th_J_per_C = 150.0;
    p->g_th_W_per_C = 0.1;
    p->t_amb_C = 20.0;
}

PhysStatus coil_params_check(const CoilParams *p)
{
    const double v[] = {p->l_H, p->r20_ohm, p->alpha_per_C, p->k_Am2_per_A, p->m_max_Am2,
                        p->c_th_J_per_C, p->g_th_W_per_C, p->t_amb_C};
    for (unsigned k = 0; k < sizeof v / sizeof v[0]; k++) {
        if (!isfinite(v[k])) {
            return PHYS_E_NONFINITE;
        }
    }
    if (!(p->l_H > 0.0) || !(p->r20_ohm > 0.0) || p->alpha_per_C < 0.0 ||
        !(p->k_Am2_per_A > 0.0) || !(p->m_max_Am2 > 0.0) || !(p->c_th_J_per_C > 0.0) ||
        p->g_th_W_per_C < 0.0 || p->t_amb_C < -150.0 || p->t_amb_C > 200.0) {
        return PHYS_E_COIL;
    }
    return PHYS_OK;
}

double coil_current_rate(const CoilParams *p, double i_A, double temp_C, double v_V)
{
    return (v_V - coil_resistance(p, temp_C) * i_A) / p->l_H;
}

double coil_dipole(const CoilParams *p, double i_A)
{
    double m = p->k_Am2_per_A * i_A;
    double t = m <= p->m_max_Am2 ? m : p->m_max_Am2; /* fmax(-max, fmin(max, m)), NaN -> max */
    return t >= -p->m_max_Am2 ? t : -p->m_max_Am2;
}

double coil_temp_step_decay(const CoilParams *p, double temp_C, double i_A, double dt_s,
                            double decay)
{
    double q_W = i_A * i_A * coil_resistance(p, temp_C);
    if (p->g_th_W_per_C <= 0.0) {
        return temp_C + q_W * dt_s / p->c_th_J_per_C;
    }
    double t_inf = p->t_amb_C + q_W / p->g_th_W_per_C;
    return t_inf + (temp_C - t_inf) * decay;
}

double coil_temp_step(const CoilParams *p, double temp_C, double i_A, double dt_s)
{
    double decay = exp(-p->g_th_W_per_C * dt_s / p->c_th_J_per_C);
    return coil_temp_step_decay(p, temp_C, i_A, dt_s, decay);
}
