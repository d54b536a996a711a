/* Disturbance torques (see disturb.h). */
#include "plant/disturb.h"

#include <math.h>
#include <stddef.h>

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

/* Sum of r_cp x F over the plates, and of F. */
static void add_plate(const DisturbPlate *pl, const double f[3], double force[3], double tau[3])
{
    double t[3];
    dv3_cross(pl->cp_B, f, t);
    for (int k = 0; k < 3; k++) {
        force[k] += f[k];
        tau[k] += t[k];
    }
}

void disturb_srp(const DisturbPlate *plates, int n, const double s_B[3], double p_N_m2,
                 double force_B[3], double tau_B[3])
{
    double force[3] = {0.0, 0.0, 0.0};
    tau_B[0] = tau_B[1] = tau_B[2] = 0.0;
    for (int i = 0; i < n && p_N_m2 > 0.0; i++) {
        const DisturbPlate *pl = &plates[i];
        double c = dv3_dot(pl->normal_B, s_B);
        if (!(c > 0.0)) {
            continue; /* edge-on or facing away: no light on the front */
        }
        double k = -p_N_m2 * pl->area_m2 * c;
        double ks = k * (1.0 - pl->c_spec), kn = k * 2.0 * (pl->c_spec * c + pl->c_diff / 3.0);
        double f[3];
        for (int j = 0; j < 3; j++) {
            f[j] = ks * s_B[j] + kn * pl->normal_B[j];
        }
        add_plate(pl, f, force, tau_B);
    }
    if (force_B != NULL) {
        for (int k = 0; k < 3; k++) {
            force_B[k] = force[k];
        }
    }
}

void disturb_aero(const DisturbPlate *plates, int n, double rho_kg_m3, double cd,
                  const double v_rel_B[3], double force_B[3], double tau_B[3])
{
    double force[3] = {0.0, 0.0, 0.0};
    double v = dv3_norm(v_rel_B);
    tau_B[0] = tau_B[1] = tau_B[2] = 0.0;
    for (int i = 0; i < n && v > 0.0 && rho_kg_m3 > 0.0; i++) {
        const DisturbPlate *pl = &plates[i];
        double c = dv3_dot(pl->normal_B, v_rel_B) / v;
        if (!(c > 0.0)) {
            continue; /* in the wake or edge-on */
        }
        double k = -0.5 * rho_kg_m3 * cd * pl->area_m2 * c * v;
        double f[3] = {k * v_rel_B[0], k * v_rel_B[1], k * v_rel_B[2]};
        add_plate(pl, f, force, tau_B);
    }
    if (force_B != NULL) {
        for (int k = 0; k < 3; k++) {
            force_B[k] = force[k];
        }
    }
}

void disturb_box_plates(const double size_B[3], const double centre_B[3], double c_spec,
                        double c_diff, DisturbPlate plates[6])
{
    for (int ax = 0; ax < 3; ax++) {
        for (int side = 0; side < 2; side++) {
            DisturbPlate *pl = &plates[2 * ax + side];
            double sg = side == 0 ? 1.0 : -1.0;
            pl->area_m2 = size_B[(ax + 1) % 3] * size_B[(ax + 2) % 3];
            for (int k = 0; k < 3; k++) {
                pl->normal_B[k] = k == ax ? sg : 0.0;
                pl->cp_B[k] = centre_B[k] + (k == ax ? 0.5 * sg * size_B[ax] : 0.0);
            }
            pl->c_spec = c_spec;
            pl->c_diff = c_diff;
        }
    }
}
