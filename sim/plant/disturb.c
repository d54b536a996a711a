/* Disturbance torques (see disturb.h). */
#include "plant/disturb.h"

#include <math.h>

#include "plant/dynamics.h"

void disturb_gravity_gradient(const double inertia_B[3][3], double mu_m3_s2, const double r_B[3],
                              double tau_B[3])
{
    double r = dv3_norm(r_B);
    if (!isfinite(r) || r <= 0.0) {
        tau_B[0] = tau_B[1] = tau_B[2] = 0.0;
        return;
    }
    double ir[3];
    dm3_mulv(inertia_B, r_B, ir);
    dv3_cross(r_B, ir, tau_B);
    double k = 3.0 * mu_m3_s2 / (r * r * r * r * r);
    for (int i = 0; i < 3; i++) {
        tau_B[i] *= k;
    }
}

void disturb_dipole_torque(const double m_B[3], const double b_B[3], double tau_B[3])
{
    dv3_cross(m_B, b_B, tau_B);
}
