/* Ground test stand of paper 000 (see stand.h). */
#include "plant/stand.h"

#include <math.h>
#include <stddef.h>

#define DEG (3.14159265358979323846 / 180.0)

void stand_params_default(StandParams *p)
{
    p->j_x = p->j_y = p->j_z = STAND_J_KGM2;
    p->j_xy = p->j_xz = 0.0;
    p->n_B[0] = 0.0;
    p->n_B[1] = 1.0;
    p->n_B[2] = 0.0;
    p->l_max_Am2 = STAND_L_AM2;
    double incl = 72.0 * DEG, decl = STAND_DECLINATION_DEG * DEG;
    p->b_L_T[0] = STAND_FIELD_T * cos(incl) * cos(decl);
    p->b_L_T[1] = STAND_FIELD_T * cos(incl) * sin(decl);
    p->b_L_T[2] = STAND_FIELD_T * sin(incl);
    /* Similarity (paper 000): K_omega0 = (K_L K_B / K_J)^(1/2) = 0.33 with K_J = 35,
     * K_B = 0.9, K_L = 4.22, and model = full scale / factor: the full-scale omega0 at 550 km
     * over 0.33, the model's time running 3x faster (Table 3: 2 h -> 0.67 h). */
    double r = 6371.0e3 + 550.0e3;
    p->omega0_rad_s = sqrt(3.986004418e14 / (r * r * r)) / sqrt(4.22 * 0.9 / 35.0);
    p->c_damp_Nms = 0.0;
    p->heading_rad = 0.0;
    p->model = STAND_EXACT;
    p->coil_dynamics = false;
    coil_params_default(&p->coil);
    p->coil.k_Am2_per_A = 4.0;
    p->coil.m_max_Am2 = STAND_L_AM2;
}

void stand_state_init(StandState *s, const StandParams *p, double phi, double phidot)
{
    s->phi_rad = phi;
    s->phidot_rad_s = phidot;
    s->coil_current_A = 0.0;
    s->coil_temp_C = p->coil.t_amb_C;
}

static void tensor(const StandParams *p, double j[3][3])
{
    j[0][0] = p->j_x;
    j[1][1] = p->j_y;
    j[2][2] = p->j_z;
    j[0][1] = j[1][0] = -p->j_xy;
    j[0][2] = j[2][0] = -p->j_xz;
    j[1][2] = j[2][1] = 0.0;
}

PhysStatus stand_params_check(const StandParams *p)
{
    const double v[] = {p->j_x, p->j_y, p->j_z, p->j_xy, p->j_xz, p->n_B[0], p->n_B[1], p->n_B[2],
                        p->l_max_Am2, p->b_L_T[0], p->b_L_T[1], p->b_L_T[2], p->omega0_rad_s,
                        p->c_damp_Nms, p->heading_rad};
    for (unsigned k = 0; k < sizeof v / sizeof v[0]; k++) {
        if (!isfinite(v[k])) {
            return PHYS_E_NONFINITE;
        }
    }
    double j[3][3];
    tensor(p, j);
    PhysStatus st = dyn_inertia_check(DM3_C(j));
    if (st != PHYS_OK) {
        return st;
    }
    if (fabs(dv3_norm(p->n_B) - 1.0) > 1e-9 || p->l_max_Am2 < 0.0 || !(p->omega0_rad_s > 0.0) ||
        p->c_damp_Nms < 0.0 || fabs(p->heading_rad) > 6.3 ||
        (p->model != STAND_EXACT && p->model != STAND_PAPER)) {
        return PHYS_E_STAND;
    }
    if (p->coil_dynamics && (st = coil_params_check(&p->coil)) != PHYS_OK) {
        return st;
    }
    if (p->model == STAND_PAPER) {
        double a1, a2;
        stand_paper_coeffs(p, &a1, &a2);
        if (!(fabs(a1) > 1e-6)) {
            return PHYS_E_STAND; /* axis too far from y for the paper's reduction */
        }
    }
    return PHYS_OK;
}

void stand_paper_coeffs(const StandParams *p, double *a1, double *a2)
{
    const double *n = p->n_B;
    *a1 = n[1] - p->j_xy / p->j_y * n[0];
    *a2 = (p->j_x - p->j_z) / p->j_y * n[0] * n[2] - p->j_xy / p->j_y * n[1] * n[2];
}

double stand_axis_inertia(const StandParams *p)
{
    double j[3][3], jn[3];
    tensor(p, j);
    dm3_mulv(DM3_C(j), p->n_B, jn);
    return dv3_dot(p->n_B, jn);
}

/* Passive dcm_BL at phi = 0: lab North -> e1 (body x made horizontal), Up -> n, East -> e1 x n. */
static void dcm_bl0(const double n[3], double d[3][3])
{
    const double x[3] = {1.0, 0.0, 0.0};
    double e1[3];
    double c = dv3_dot(x, n);
    for (int i = 0; i < 3; i++) {
        e1[i] = x[i] - c * n[i];
    }
    double en = dv3_norm(e1);
    if (en < 1e-9) { /* n along x: use body y as the reference instead */
        const double y[3] = {0.0, 1.0, 0.0};
        c = dv3_dot(y, n);
        for (int i = 0; i < 3; i++) {
            e1[i] = y[i] - c * n[i];
        }
        en = dv3_norm(e1);
    }
    for (int i = 0; i < 3; i++) {
        e1[i] /= en;
    }
    double e3[3];
    dv3_cross(e1, n, e3);
    /* Columns are the images of the lab N, E, D unit vectors. */
    for (int i = 0; i < 3; i++) {
        d[i][0] = e1[i];
        d[i][1] = e3[i];
        d[i][2] = -n[i];
    }
}

/* v as seen from a body turned by +a about n: turned by -a (Rodrigues). */
static void turn(const double n[3], double a, const double v[3], double out[3])
{
    double c = cos(a), s = -sin(a), nv = dv3_dot(n, v), nxv[3];
    dv3_cross(n, v, nxv);
    for (int i = 0; i < 3; i++) {
        out[i] = v[i] * c + nxv[i] * s + n[i] * nv * (1.0 - c);
    }
}

void stand_dcm_br(const StandParams *p, double phi, double r[3][3])
{
    for (int j = 0; j < 3; j++) {
        double e[3] = {0.0, 0.0, 0.0}, col[3];
        e[j] = 1.0;
        turn(p->n_B, phi, e, col);
        for (int i = 0; i < 3; i++) {
            r[i][j] = col[i];
        }
    }
}

/* The body turned by +phi about n from its reference, itself turned by -heading from the
 * north-pointing one (dcm_bl0): lab vectors turn by -(phi - heading) in body axes. */
void stand_dcm_bl(const StandParams *p, double phi, double d[3][3])
{
    double d0[3][3];
    dcm_bl0(p->n_B, d0);
    for (int j = 0; j < 3; j++) {
        const double col0[3] = {d0[0][j], d0[1][j], d0[2][j]};
        double col[3];
        turn(p->n_B, phi - p->heading_rad, col0, col);
        for (int i = 0; i < 3; i++) {
            d[i][j] = col[i];
        }
    }
}

void stand_field_B(const StandParams *p, double phi, double b_B[3])
{
    double d[3][3], b0[3];
    dcm_bl0(p->n_B, d);
    dm3_mulv(DM3_C(d), p->b_L_T, b0);
    turn(p->n_B, phi - p->heading_rad, b0, b_B); /* one vector: cheaper than stand_dcm_bl */
}

void stand_torque_dipole_B(const StandParams *p, const StandInputs *in, double m_x, double phi,
                           double m_B[3])
{
    double b[3];
    stand_field_B(p, phi, b);
    const double dip[3] = {m_x, 0.0, 0.0};
    dv3_cross(dip, b, m_B);
    for (int i = 0; i < 3; i++) {
        m_B[i] += in->torque_ext_B[i];
    }
}

static double ideal_dipole(const StandParams *p, const StandInputs *in)
{
    return fmax(-p->l_max_Am2, fmin(p->l_max_Am2, in->coil_dipole_Am2));
}

void stand_torque_B(const StandParams *p, const StandInputs *in, double phi, double m_B[3])
{
    stand_torque_dipole_B(p, in, ideal_dipole(p, in), phi, m_B);
}

double stand_coil_dipole(const StandParams *p, const StandInputs *in, const StandState *s)
{
    return p->coil_dynamics ? coil_dipole(&p->coil, s->coil_current_A) : ideal_dipole(p, in);
}

double stand_energy(const StandParams *p, const StandState *s)
{
    return 0.5 * stand_axis_inertia(p) * s->phidot_rad_s * s->phidot_rad_s;
}

static double accel(const StandParams *p, const StandInputs *in, double m_x, double phi,
                    double phidot)
{
    double m[3];
    stand_torque_dipole_B(p, in, m_x, phi, m);
    if (p->model == STAND_PAPER) {
        double a1, a2;
        stand_paper_coeffs(p, &a1, &a2);
        return (m[1] / p->j_y - p->c_damp_Nms / p->j_y * phidot - a2 * phidot * phidot) / a1;
    }
    return (dv3_dot(p->n_B, m) - p->c_damp_Nms * phidot) / stand_axis_inertia(p);
}

double stand_accel(const StandParams *p, const StandInputs *in, const StandState *s)
{
    return accel(p, in, stand_coil_dipole(p, in, s), s->phi_rad, s->phidot_rad_s);
}

/* Right-hand side of (phi, phi', i); the coil current is frozen without coil dynamics. */
static void stand_deriv(const StandParams *p, const StandInputs *in, double v_coil, double r_coil,
                        const double x[3], double dx[3])
{
    double m_x = p->coil_dynamics ? coil_dipole(&p->coil, x[2]) : ideal_dipole(p, in);
    dx[0] = x[1];
    dx[1] = accel(p, in, m_x, x[0], x[1]);
    dx[2] = p->coil_dynamics ? (v_coil - r_coil * x[2]) / p->coil.l_H : 0.0;
}

PhysStatus stand_step(StandState *s, const StandParams *p, const StandInputs *in, double dt)
{
    if (!isfinite(in->coil_dipole_Am2) || !isfinite(in->coil_duty) || !isfinite(in->supply_V) ||
        !isfinite(in->torque_ext_B[0]) || !isfinite(in->torque_ext_B[1]) ||
        !isfinite(in->torque_ext_B[2]) || !isfinite(s->phi_rad) || !isfinite(s->phidot_rad_s) ||
        !isfinite(s->coil_current_A) || !isfinite(s->coil_temp_C) || !isfinite(dt)) {
        return PHYS_E_NONFINITE;
    }
    if (!(dt > 0.0) || in->supply_V < 0.0) {
        return PHYS_E_INPUT;
    }
    double v_coil = coil_bridge_voltage(in->coil_duty, in->supply_V);
    double r_coil = coil_resistance(&p->coil, s->coil_temp_C);
    double x0[3] = {s->phi_rad, s->phidot_rad_s, s->coil_current_A}, k[4][3], xt[3];
    stand_deriv(p, in, v_coil, r_coil, x0, k[0]);
    for (int j = 0; j < 3; j++) {
        xt[j] = x0[j] + 0.5 * dt * k[0][j];
    }
    stand_deriv(p, in, v_coil, r_coil, xt, k[1]);
    for (int j = 0; j < 3; j++) {
        xt[j] = x0[j] + 0.5 * dt * k[1][j];
    }
    stand_deriv(p, in, v_coil, r_coil, xt, k[2]);
    for (int j = 0; j < 3; j++) {
        xt[j] = x0[j] + dt * k[2][j];
    }
    stand_deriv(p, in, v_coil, r_coil, xt, k[3]);
    for (int j = 0; j < 3; j++) {
        xt[j] = x0[j] + dt / 6.0 * (k[0][j] + 2.0 * k[1][j] + 2.0 * k[2][j] + k[3][j]);
    }
    s->phi_rad = xt[0];
    s->phidot_rad_s = xt[1];
    if (p->coil_dynamics) {
        double i_rms = sqrt(0.5 * (x0[2] * x0[2] + xt[2] * xt[2]));
        s->coil_current_A = xt[2];
        s->coil_temp_C = coil_temp_step(&p->coil, s->coil_temp_C, i_rms, dt);
    }
    return PHYS_OK;
}

/* phi'^2 as a function of phi on the paper's trajectory, written with expm1 so that a2 -> 0
 * (the bracket's M_bar / a2 alone blows up) stays exact:
 * p = dphi0^2 e^{-k s} - (m_bar / a2) expm1(-k s),  k = 2 a2 / a1,  s = phi - phi0. */
static double rate_sq(double a1, double a2, double m_bar, double dphi0, double s)
{
    if (a2 == 0.0) {
        return dphi0 * dphi0 + 2.0 * m_bar * s / a1;
    }
    double k = 2.0 * a2 / a1;
    return dphi0 * dphi0 * exp(-k * s) - m_bar / a2 * expm1(-k * s);
}

double stand_paper_quadrature(double a1, double a2, double m_bar, double phi0, double dphi0,
                              double phi, int n_panels)
{
    static const double xg[5] = {0.0, -0.5384693101056831, 0.5384693101056831,
                                 -0.9061798459386640, 0.9061798459386640};
    static const double wg[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                 0.2369268850561891, 0.2369268850561891};
    if (n_panels < 1 || !(dphi0 > 0.0) || !(fabs(a1) > 0.0)) {
        return NAN;
    }
    double h = (phi - phi0) / n_panels, sum = 0.0;
    for (int k = 0; k < n_panels; k++) {
        double mid = (k + 0.5) * h;
        for (int g = 0; g < 5; g++) {
            double r2 = rate_sq(a1, a2, m_bar, dphi0, mid + 0.5 * h * xg[g]);
            if (!(r2 > 0.0)) {
                return NAN;
            }
            sum += wg[g] / sqrt(r2);
        }
    }
    /* C2 exp(-2 a2 phi/a1) + M_bar/a2 with C2 = (dphi0^2 - M_bar/a2) exp(2 a2 phi0 / a1) is
     * the bracket of (12); rate_sq is the same expression, rearranged. */
    return 0.5 * h * sum;
}

void stand_site_field(const GeomagModel *m, double lat_rad, double lon_rad, double alt_m,
                      double b_mag_T, double decl_rad, double b_L_T[3], double *incl_rad)
{
    double ned[3];
    geomag_field_ned_geodetic(m, lat_rad, lon_rad, alt_m, ned);
    double incl = atan2(ned[2], hypot(ned[0], ned[1]));
    b_L_T[0] = b_mag_T * cos(incl) * cos(decl_rad);
    b_L_T[1] = b_mag_T * cos(incl) * sin(decl_rad);
    b_L_T[2] = b_mag_T * sin(incl);
    if (incl_rad != NULL) {
        *incl_rad = incl;
    }
}
