/* Closed-loop checks with a small double-precision plant written here (independent of sim/):
 * rigid body (Euler's equations + quaternion kinematics, RK4), an Earth-aligned dipole field
 * on a circular polar orbit (paper 000's "direct dipole" model), ideal magnetometer and
 * gyro, ideal coils held over the actuation window.
 *  1. B-dot (continuous law, Avanzini-Giulietti gain, 7 A m^2) damps 2 deg/s per axis.
 *  2. The switching B-dot variant damps too.
 *  3. Law (7) captures the paper 000 Fig. 2 initial conditions (alpha = beta = gamma =
 *     0.1 rad, omega_rel = 0.0017 1/s per axis) with truth attitude and the project's gains;
 *     the paper's printed gains and the eq. (9) sign do not (shown, not assumed).
 *  4. The full app (adcs_app_cycle) runs SAFE -> DETUMBLE -> STABILIZE on its own. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "app/adcs_app.h"
#include "core/control/bdot.h"
#include "core/control/magctrl.h"
#include "test_util.h"

#define PI 3.14159265358979323846
#define R_E 6371.0e3
#define MU 3.986004418e14
#define B0 3.12e-5 /* [T] equatorial surface field of the dipole */

typedef struct {
    double q[4]; /* q_BN, scalar first */
    double w[3]; /* omega_BN_B [rad/s] */
    double J[3]; /* principal inertia [kg m^2] */
    double t;    /* [s] */
    double r, w0;
    /* reaction wheels on the body axes (paper 001 motor, eq. 2.3): T_g dH/dt + H = mu I_M U */
    double h[3]; /* [N m s] wheel momentum relative to the body */
    double u[3]; /* [V] motor voltage, held over the cycle */
    double i_m, t_g, mu;
    double c_v, tau_c; /* bearing friction: c_v Omega + tau_c tanh(Omega / 0.5) (sim/plant defaults) */
} Plant;

static void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static double dot(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm(const double a[3]) { return sqrt(dot(a, a)); }

static void q2dcm(const double q[4], double d[3][3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    d[0][0] = w * w + x * x - y * y - z * z;
    d[0][1] = 2 * (x * y + w * z);
    d[0][2] = 2 * (x * z - w * y);
    d[1][0] = 2 * (x * y - w * z);
    d[1][1] = w * w - x * x + y * y - z * z;
    d[1][2] = 2 * (y * z + w * x);
    d[2][0] = 2 * (x * z + w * y);
    d[2][1] = 2 * (y * z - w * x);
    d[2][2] = w * w - x * x - y * y + z * z;
}

static void dcm2q(double d[3][3], double q[4])
{
    double tr = d[0][0] + d[1][1] + d[2][2];
    double w2 = (1 + tr) / 4, x2 = (1 + 2 * d[0][0] - tr) / 4, y2 = (1 + 2 * d[1][1] - tr) / 4,
           z2 = (1 + 2 * d[2][2] - tr) / 4;
    if (w2 >= x2 && w2 >= y2 && w2 >= z2) {
        q[0] = sqrt(w2);
        q[1] = (d[1][2] - d[2][1]) / (4 * q[0]);
        q[2] = (d[2][0] - d[0][2]) / (4 * q[0]);
        q[3] = (d[0][1] - d[1][0]) / (4 * q[0]);
    } else if (x2 >= y2 && x2 >= z2) {
        q[1] = sqrt(x2);
        q[0] = (d[1][2] - d[2][1]) / (4 * q[1]);
        q[2] = (d[0][1] + d[1][0]) / (4 * q[1]);
        q[3] = (d[2][0] + d[0][2]) / (4 * q[1]);
    } else if (y2 >= z2) {
        q[2] = sqrt(y2);
        q[0] = (d[2][0] - d[0][2]) / (4 * q[2]);
        q[1] = (d[0][1] + d[1][0]) / (4 * q[2]);
        q[3] = (d[1][2] + d[2][1]) / (4 * q[2]);
    } else {
        q[3] = sqrt(z2);
        q[0] = (d[0][1] - d[1][0]) / (4 * q[3]);
        q[1] = (d[2][0] + d[0][2]) / (4 * q[3]);
        q[2] = (d[1][2] + d[2][1]) / (4 * q[3]);
    }
    if (q[0] < 0) {
        for (int i = 0; i < 4; i++) q[i] = -q[i];
    }
}

static void mv(double m[3][3], const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) o[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
}

/* Orbit: polar circular, RAAN 0; r_N = r (cos u, 0, sin u), u = w0 t.  O frame: x along v,
 * y along r, z = x cross y.  dcm_ON rows are those axes in N. */
static void orbit(const Plant *p, double t, double rN[3], double ON[3][3])
{
    double u = p->w0 * t, c = cos(u), s = sin(u);
    rN[0] = p->r * c;
    rN[1] = 0;
    rN[2] = p->r * s;
    double x[3] = {-s, 0, c}, y[3] = {c, 0, s}, z[3];
    cross(x, y, z);
    for (int j = 0; j < 3; j++) {
        ON[0][j] = x[j];
        ON[1][j] = y[j];
        ON[2][j] = z[j];
    }
}

/* Earth-aligned dipole, moment along -z_N. */
static void field_N(const double rN[3], double bN[3])
{
    double r = norm(rN), rh[3] = {rN[0] / r, rN[1] / r, rN[2] / r}, mh[3] = {0, 0, -1};
    double k = B0 * pow(R_E / r, 3), md = dot(mh, rh);
    for (int i = 0; i < 3; i++) bN[i] = k * (3 * md * rh[i] - mh[i]);
}

static void field_B(const Plant *p, const double q[4], double t, double bB[3])
{
    double rN[3], ON[3][3], bN[3], BN[3][3];
    orbit(p, t, rN, ON);
    field_N(rN, bN);
    q2dcm(q, BN);
    mv(BN, bN, bB);
}

static void deriv(const Plant *p, const double q[4], const double w[3], const double h[3], double t,
                  const double m[3], double dq[4], double dw[3], double dh[3])
{
    double bB[3], T[3], K[3], wk[3];
    field_B(p, q, t, bB);
    cross(m, bB, T);
    for (int i = 0; i < 3; i++) {
        double om = p->i_m > 0 ? h[i] / p->i_m : 0.0;
        double fr = p->c_v * om + p->tau_c * tanh(om / 0.5);
        dh[i] = p->t_g > 0 ? (p->mu * p->i_m * p->u[i] - h[i]) / p->t_g - fr : 0.0;
        K[i] = p->J[i] * w[i] + h[i]; /* total momentum; J with the wheels locked */
    }
    cross(w, K, wk);
    for (int i = 0; i < 3; i++) dw[i] = (T[i] - dh[i] - wk[i]) / p->J[i];
    /* dq = 1/2 q (x) [0, w] */
    dq[0] = -0.5 * (q[1] * w[0] + q[2] * w[1] + q[3] * w[2]);
    dq[1] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
    dq[2] = 0.5 * (q[0] * w[1] + q[3] * w[0] - q[1] * w[2]);
    dq[3] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
}

/* Advance by h with the dipole m held (RK4). */
static void step(Plant *p, double h, const double m[3])
{
    double q1[4], w1[3], h1[3], k1q[4], k1w[3], k2q[4], k2w[3], k3q[4], k3w[3], k4q[4], k4w[3];
    double k1h[3], k2h[3], k3h[3], k4h[3];
    deriv(p, p->q, p->w, p->h, p->t, m, k1q, k1w, k1h);
    for (int i = 0; i < 4; i++) q1[i] = p->q[i] + h / 2 * k1q[i];
    for (int i = 0; i < 3; i++) w1[i] = p->w[i] + h / 2 * k1w[i], h1[i] = p->h[i] + h / 2 * k1h[i];
    deriv(p, q1, w1, h1, p->t + h / 2, m, k2q, k2w, k2h);
    for (int i = 0; i < 4; i++) q1[i] = p->q[i] + h / 2 * k2q[i];
    for (int i = 0; i < 3; i++) w1[i] = p->w[i] + h / 2 * k2w[i], h1[i] = p->h[i] + h / 2 * k2h[i];
    deriv(p, q1, w1, h1, p->t + h / 2, m, k3q, k3w, k3h);
    for (int i = 0; i < 4; i++) q1[i] = p->q[i] + h * k3q[i];
    for (int i = 0; i < 3; i++) w1[i] = p->w[i] + h * k3w[i], h1[i] = p->h[i] + h * k3h[i];
    deriv(p, q1, w1, h1, p->t + h, m, k4q, k4w, k4h);
    for (int i = 0; i < 3; i++) p->h[i] += h / 6 * (k1h[i] + 2 * k2h[i] + 2 * k3h[i] + k4h[i]);
    double n = 0;
    for (int i = 0; i < 4; i++) {
        p->q[i] += h / 6 * (k1q[i] + 2 * k2q[i] + 2 * k3q[i] + k4q[i]);
        n += p->q[i] * p->q[i];
    }
    for (int i = 0; i < 4; i++) p->q[i] /= sqrt(n);
    for (int i = 0; i < 3; i++) p->w[i] += h / 6 * (k1w[i] + 2 * k2w[i] + 2 * k3w[i] + k4w[i]);
    p->t += h;
}

static void plant_init(Plant *p, double jx, double jy, double jz)
{
    memset(p, 0, sizeof *p);
    p->q[0] = 1;
    p->J[0] = jx;
    p->J[1] = jy;
    p->J[2] = jz;
    p->r = R_E + 550e3;
    p->w0 = sqrt(MU / (p->r * p->r * p->r));
}

/* Truth dcm_BO and omega_BO_B. */
static void truth_BO(const Plant *p, double BO[3][3], double wrel[3])
{
    double rN[3], ON[3][3], BN[3][3], w0O[3] = {0, 0, -p->w0}, w0B[3];
    orbit(p, p->t, rN, ON);
    q2dcm(p->q, BN);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) BO[i][j] = BN[i][0] * ON[j][0] + BN[i][1] * ON[j][1] + BN[i][2] * ON[j][2];
    mv(BO, w0O, w0B);
    for (int i = 0; i < 3; i++) wrel[i] = p->w[i] - w0B[i];
}

static double angle_of(double d[3][3])
{
    double c = (d[0][0] + d[1][1] + d[2][2] - 1) / 2;
    return acos(c > 1 ? 1 : (c < -1 ? -1 : c));
}

static Vec3f v3f(const double a[3]) { return v3_make((float)a[0], (float)a[1], (float)a[2]); }

static double run_bdot(uint8_t law, double t_end, double *w_start)
{
    Plant p;
    plant_init(&p, 16.0, 20.0, 24.0);
    const double w = 2.0 * PI / 180.0;
    p.w[0] = p.w[1] = p.w[2] = w;
    *w_start = norm(p.w);
    BdotParams bp = {bdot_gain_avanzini((float)p.w0, 80.0f * (float)PI / 180.0f, 16.0f), 0.0f, 7.0f, 1e-4f, law,
                     BDOT_SAT_SCALE};
    BdotState s;
    bdot_reset(&s);
    const double dt = 1.0;
    for (int k = 0; p.t < t_end; k++) {
        double bB[3];
        field_B(&p, p.q, p.t, bB);
        Vec3f m;
        bool sat;
        (void)bdot_update(&s, &bp, v3f(bB), (uint64_t)k * 1000000u + 1u, false, &m, &sat);
        double md[3] = {m.v[0], m.v[1], m.v[2]};
        step(&p, dt / 2, md);
        step(&p, dt / 2, md);
    }
    return norm(p.w);
}

START_TEST(test_bdot_detumbles_2deg_per_axis)
{
    Plant tmp;
    plant_init(&tmp, 1, 1, 1);
    double T = 2 * PI / tmp.w0, w_start;
    double w_end = run_bdot(BDOT_LAW_CONTINUOUS, 1.5 * T, &w_start);
    printf("closed_loop: B-dot continuous: |w| %.3f -> %.4f deg/s in 1.5 orbits (factor %.1f)\n",
           w_start * 180 / PI, w_end * 180 / PI, w_start / w_end);
    fflush(stdout);
    ck_assert_msg(w_start / w_end > 10.0, "rate only fell by %.2f", w_start / w_end);
}
END_TEST

START_TEST(test_bdot_switching_detumbles)
{
    Plant tmp;
    plant_init(&tmp, 1, 1, 1);
    double T = 2 * PI / tmp.w0, w_start;
    double w_end = run_bdot(BDOT_LAW_SWITCHING, 1.5 * T, &w_start);
    printf("closed_loop: B-dot switching:  |w| %.3f -> %.4f deg/s in 1.5 orbits (factor %.1f)\n",
           w_start * 180 / PI, w_end * 180 / PI, w_start / w_end);
    fflush(stdout);
    ck_assert_msg(w_start / w_end > 5.0, "rate only fell by %.2f", w_start / w_end);
}
END_TEST

/* Law (7) from the paper 000 Fig. 2 initial conditions with truth attitude; returns the
 * worst error [rad] during orbit n_orbits (the last one) and the final |omega_rel|. */
static double run_law7(float k_s, float k_w, bool flip_s, int n_orbits, double *a0, double *w_end)
{
    Plant p;
    plant_init(&p, 20.0, 20.0, 20.0);
    /* alpha = beta = gamma = 0.1 rad; omega (relative to O) = 0.0017 1/s per axis. */
    EulerYzxf e0 = {0.1f, 0.1f, 0.1f};
    Mat3f BOf = euler_yzx_to_dcm(e0);
    double BO[3][3], rN[3], ON[3][3], BN[3][3], w0O[3] = {0, 0, -p.w0}, w0B[3], wrel[3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) BO[i][j] = BOf.m[i][j];
    *a0 = angle_of(BO);
    orbit(&p, 0.0, rN, ON);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) BN[i][j] = BO[i][0] * ON[0][j] + BO[i][1] * ON[1][j] + BO[i][2] * ON[2][j];
    dcm2q(BN, p.q);
    mv(BO, w0O, w0B);
    for (int i = 0; i < 3; i++) p.w[i] = 0.0017 + w0B[i];
    MagCtrlParams mp = {k_s, k_w, 7.0f, 7u};
    MagCtrlState s;
    magctrl_reset(&s);
    double T = 2 * PI / p.w0, worst = 0.0;
    while (p.t < n_orbits * T) {
        truth_BO(&p, BO, wrel);
        Mat3f d;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) d.m[i][j] = (float)(flip_s ? BO[j][i] : BO[i][j]);
        double bB[3];
        field_B(&p, p.q, p.t, bB);
        Vec3f m;
        bool sat;
        ck_assert_int_eq(magctrl_update(&s, &mp, d, v3f(wrel), v3f(bB), &m, &sat), ADCS_OK);
        double md[3] = {m.v[0], m.v[1], m.v[2]};
        step(&p, 1.0, md);
        if (p.t > (n_orbits - 1) * T) {
            double a = angle_of(BO);
            worst = a > worst ? a : worst;
        }
    }
    truth_BO(&p, BO, wrel);
    *w_end = norm(wrel);
    return worst;
}

START_TEST(test_law7_captures_paper_fig2)
{
    /* Default gains (adcs_params: magctrl.k_s = 1.5e-5 N m, magctrl.k_w = 0.1 N m s). */
    double a0, w_end;
    double worst = run_law7(1.5e-5f, 0.1f, false, 4, &a0, &w_end);
    printf("closed_loop: law (7) k_S 1.5e-5 k_w 0.1, paper Fig.2 ICs: error %.2f deg -> worst %.3f deg in "
           "orbit 4, |w_rel| %.2e 1/s\n", a0 * 180 / PI, worst * 180 / PI, w_end);
    fflush(stdout);
    ck_assert_msg(worst < 1.0 * PI / 180.0, "not captured: %.3f deg", worst * 180 / PI);
    ck_assert(w_end < 1e-5);
}
END_TEST

/* Physics over the paper: with the printed gains (k_S = 0.004 N m, k_w = 0.01 N m s) the
 * closed loop's attitude frequency sqrt(2 k_S / J) = 0.02 rad/s is ~18x the orbit rate, so
 * the field does not turn enough within one oscillation to average the uncontrollable axis
 * (along B) out, and this plant tumbles instead of capturing. */
START_TEST(test_law7_paper_gains_do_not_capture_here)
{
    double a0, w_end;
    double worst = run_law7(0.004f, 0.01f, false, 3, &a0, &w_end);
    printf("closed_loop: law (7) with the paper's k_S 0.004 k_w 0.01: worst %.1f deg in orbit 3\n",
           worst * 180 / PI);
    fflush(stdout);
    ck_assert(worst > 30.0 * PI / 180.0);
}
END_TEST

START_TEST(test_law7_wrong_sign_is_unstable)
{
    /* The paper's eq. (9) sign (S -> -S, as if A were dcm_BO) must not capture. */
    double a0, w_end;
    double worst = run_law7(1.5e-5f, 0.1f, true, 4, &a0, &w_end);
    printf("closed_loop: law (7) with the eq. (9) sign: worst %.1f deg in orbit 4\n", worst * 180 / PI);
    fflush(stdout);
    ck_assert(worst > 30.0 * PI / 180.0);
}
END_TEST

/* ---- 4: the whole app in the loop ---- */
static AdcsApp app;

START_TEST(test_app_detumble_then_stabilize)
{
    Plant p;
    plant_init(&p, 20.0, 20.0, 20.0);
    const double w = 1.0 * PI / 180.0;
    p.w[0] = w;
    p.w[1] = -w;
    p.w[2] = w;
    AdcsParams prm;
    adcs_params_default(&prm);
    AdcsParamError err;
    ck_assert_int_eq(adcs_params_set(&prm, "cycle.period_s", 1.0f, &err), ADCS_OK);
    ck_assert_int_eq(adcs_params_set(&prm, "sens.max_gap_s", 3.0f, &err), ADCS_OK);
    ck_assert_int_eq(adcs_app_init(&app, &prm), ADCS_OK);
    double T = 2 * PI / p.w0, t_detumble = -1, t_stab = -1, on = 0;
    AdcsCycleOutput out;
    memset(&out, 0, sizeof out);
    double BO[3][3], wrel[3], err_at_stab = 0;
    for (uint32_t k = 0; p.t < 7 * T; k++) {
        /* sample at the end of the previous period's coils-off part (ideal sensors) */
        AdcsSensorInput in;
        memset(&in, 0, sizeof in);
        in.seq = k;
        in.t_us = (uint64_t)llround(p.t * 1e6) + 1000000u;
        double bB[3];
        field_B(&p, p.q, p.t, bB);
        in.mag_B = v3f(bB);
        in.gyro_B = v3f(p.w);
        truth_BO(&p, BO, wrel);
        double q[4];
        dcm2q(BO, q);
        in.att_q_BO = (Quatf){{(float)q[0], (float)q[1], (float)q[2], (float)q[3]}};
        in.valid = ADCS_IN_MAG | ADCS_IN_GYRO | ADCS_IN_ATT_EXT;
        adcs_app_cycle(&app, &in, &out);
        if (out.mode == ADCS_MODE_DETUMBLE && t_detumble < 0) t_detumble = p.t;
        if (out.mode == ADCS_MODE_STABILIZE && t_stab < 0) {
            t_stab = p.t;
            err_at_stab = angle_of(BO);
        }
        ck_assert_msg(!(t_stab >= 0 && out.mode != ADCS_MODE_STABILIZE), "left STABILIZE at t = %.0f (reason %u)",
                      p.t, out.mode_reason);
        /* ideal coils: duty -> current -> dipole during on-time, then off */
        double m[3] = {0, 0, 0};
        if (out.coil_enable) {
            double g[3] = {prm.coil_gain_x, prm.coil_gain_y, prm.coil_gain_z};
            double r[3] = {prm.coil_res_x, prm.coil_res_y, prm.coil_res_z};
            for (int i = 0; i < 3; i++) m[i] = out.pwm_duty[i] * prm.coil_v_supply / r[i] * g[i];
        }
        on = out.coil_enable ? out.coil_on_time_s : 0.0;
        double zero[3] = {0, 0, 0};
        if (on > 0) step(&p, on, m);
        step(&p, 1.0 - on, zero);
    }
    truth_BO(&p, BO, wrel);
    printf("closed_loop: app: DETUMBLE at %.0f s, STABILIZE at %.0f s (%.2f orbits, error %.1f deg), "
           "final error %.2f deg, |w_rel| %.2e 1/s, %u mode events\n",
           t_detumble, t_stab, t_stab / T, err_at_stab * 180 / PI, angle_of(BO) * 180 / PI, norm(wrel),
           out.mode_events);
    fflush(stdout);
    ck_assert(t_detumble >= 10.0 && t_detumble < 12.0); /* mode.safe_hold_s */
    ck_assert_msg(t_stab > 0, "never reached STABILIZE");
    ck_assert_uint_eq(out.mode, ADCS_MODE_STABILIZE);
    ck_assert_msg(angle_of(BO) < 5.0 * PI / 180.0, "final error %.2f deg", angle_of(BO) * 180 / PI);
    AdcsModeEvent ev;
    ck_assert(adcs_modes_event(&app.modes, 0, &ev));
    ck_assert_uint_eq(ev.reason, ADCS_REASON_RATE_LOW);
    ck_assert_uint_eq(ev.from, ADCS_MODE_DETUMBLE);
}
END_TEST

/* ---- 5: wheels: ground-commanded paper 001 slew, then POINT with magnetic unloading ---- */
static double run_slew_point(float k_h)
{
    Plant p;
    plant_init(&p, 50.0, 70.0, 90.0); /* paper 001's I */
    p.i_m = 0.15;
    p.t_g = 3.33;
    p.mu = 26.17994;
    p.c_v = 2e-5;
    p.tau_c = 2e-3;
    p.h[0] = 20.0; /* paper 001's H0 = 20 N m s: the slew starts with H0 != 0 */
    AdcsParams prm;
    adcs_params_default(&prm);
    AdcsParamError err;
    ck_assert_int_eq(adcs_params_set(&prm, "sc.j_xx", 50.0f, &err), ADCS_OK);
    ck_assert_int_eq(adcs_params_set(&prm, "sc.j_yy", 70.0f, &err), ADCS_OK);
    ck_assert_int_eq(adcs_params_set(&prm, "sc.j_zz", 90.0f, &err), ADCS_OK);
    /* target: 60 deg about the paper's Euler axis (-0.8, 0.33, 0.47), normalized */
    double e[3] = {-0.8, 0.33, 0.47}, en = norm(e), th = 60.0 * PI / 180.0;
    double qt[4] = {cos(th / 2), sin(th / 2) * e[0] / en, sin(th / 2) * e[1] / en, sin(th / 2) * e[2] / en};
    ck_assert_int_eq(adcs_params_set(&prm, "slew.axis_x", -0.8f, &err), ADCS_OK);
    ck_assert_int_eq(adcs_params_set(&prm, "slew.axis_y", 0.33f, &err), ADCS_OK);
    ck_assert_int_eq(adcs_params_set(&prm, "slew.axis_z", 0.47f, &err), ADCS_OK);
    ck_assert_int_eq(adcs_params_set(&prm, "slew.angle_deg", 60.0f, &err), ADCS_OK);
    prm.wheel_k_h = k_h;
    ck_assert_int_eq(adcs_params_validate(&prm, &err), ADCS_OK);
    ck_assert_int_eq(adcs_app_init(&app, &prm), ADCS_OK);
    /* body aligned with O, at rest in O */
    double BO[3][3], rN[3], ON[3][3], wrel[3], w0O[3] = {0, 0, -p.w0}, w0B[3];
    orbit(&p, 0.0, rN, ON);
    dcm2q(ON, p.q);
    truth_BO(&p, BO, wrel);
    mv(BO, w0O, w0B);
    for (int i = 0; i < 3; i++) p.w[i] = w0B[i];
    double T_slew = -1, umax = 0, h_point0 = -1;
    AdcsCycleOutput out;
    const double dt = 0.1;
    for (uint32_t k = 0; p.t < 1500.0; k++) {
        AdcsSensorInput in;
        memset(&in, 0, sizeof in);
        in.seq = k;
        in.t_us = (uint64_t)llround(p.t * 1e6) + 1000000u;
        double bB[3], q[4];
        field_B(&p, p.q, p.t, bB);
        in.mag_B = v3f(bB);
        in.gyro_B = v3f(p.w);
        in.wheel_speed = v3_make((float)(p.h[0] / p.i_m), (float)(p.h[1] / p.i_m), (float)(p.h[2] / p.i_m));
        truth_BO(&p, BO, wrel);
        dcm2q(BO, q);
        in.att_q_BO = (Quatf){{(float)q[0], (float)q[1], (float)q[2], (float)q[3]}};
        in.valid = ADCS_IN_MAG | ADCS_IN_GYRO | ADCS_IN_ATT_EXT | ADCS_IN_WHEELS;
        if (k == 1) adcs_app_command_mode(&app, ADCS_MODE_SLEW);
        adcs_app_cycle(&app, &in, &out);
        if (k == 1) ck_assert_uint_eq(out.mode, ADCS_MODE_SLEW);
        if (out.mode == ADCS_MODE_SLEW)
            for (int i = 0; i < 3; i++) umax = fmax(umax, fabs(out.wheel_voltage[i]));
        if (out.mode == ADCS_MODE_POINT && T_slew < 0) {
            T_slew = p.t;
            ck_assert_uint_eq(out.mode_reason, ADCS_REASON_SLEW_DONE);
            h_point0 = norm(p.h);
        }
        for (int i = 0; i < 3; i++) p.u[i] = out.wheel_enable ? out.wheel_voltage[i] : 0.0;
        double m[3] = {0, 0, 0};
        if (out.coil_enable)
            for (int i = 0; i < 3; i++) m[i] = out.pwm_duty[i] * prm.coil_v_supply / prm.coil_res_x * prm.coil_gain_x;
        double on = out.coil_enable ? out.coil_on_time_s : 0.0, zero[3] = {0, 0, 0};
        if (on > 0) step(&p, on, m);
        step(&p, dt - on, zero);
    }
    /* error relative to the target: dcm_BT = dcm_BO dcm_TO^T */
    truth_BO(&p, BO, wrel);
    double TO[3][3], BT[3][3];
    q2dcm(qt, TO);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) BT[i][j] = BO[i][0] * TO[j][0] + BO[i][1] * TO[j][1] + BO[i][2] * TO[j][2];
    printf("closed_loop: slew 60 deg (H0 = 20 N m s, bearing friction), wheel.k_h %.1f: done at %.1f s, peak |U| "
           "%.2f V; POINT at 1500 s: error %.3f deg, |w_rel| %.1e, |h| %.3f -> %.3f N m s\n",
           (double)k_h, T_slew, umax, angle_of(BT) * 180 / PI, norm(wrel), h_point0, norm(p.h));
    fflush(stdout);
    ck_assert_msg(T_slew > 0 && T_slew < 120.0, "slew not done (%.1f)", T_slew);
    ck_assert(umax <= 24.0);
    ck_assert_uint_eq(out.mode, ADCS_MODE_POINT);
    ck_assert_msg(norm(p.h) < h_point0 - 0.05, "no unloading: %.3f -> %.3f", h_point0, norm(p.h));
    ck_assert_uint_eq(app.cnt.slew_done, 1);
    return angle_of(BT);
}

START_TEST(test_app_slew_then_point_with_unloading)
{
    double e = run_slew_point(0.5f); /* default wheel.k_h */
    ck_assert_msg(e < 0.1 * PI / 180.0, "pointing error %.3f deg", e * 180 / PI);
}
END_TEST

/* Without momentum tracking the bearing friction (~5 mN m at 133 rad/s) is a body torque that
 * the PD law (6) balances only with a standing attitude error. */
START_TEST(test_point_without_momentum_tracking_has_standing_error)
{
    double e = run_slew_point(0.0f), e_tracked = run_slew_point(0.5f);
    ck_assert_msg(e > 1.0 * PI / 180.0 && e > 100.0 * e_tracked, "expected a standing error, got %.3f deg (tracked %.4f)",
                  e * 180 / PI, e_tracked * 180 / PI);
}
END_TEST

/* ---- 6: 10 Hz firmware, 1 Hz magnetic period, coil pollution of the magnetometer ----
 * The in-test magnetometer reads B + C m_coil(t): the rods' own field at the sensor,
 * C = 1.5 uT per A m^2 (10 uT at 7 A m^2, a rod ~0.5 m away), with the coil current
 * decaying with L/R = 20 ms after switch-off.  Returns |w| after t_end. */
static double run_app_detumble_polluted(float period_s, float settle_s, double t_end, double *w0)
{
    Plant p;
    plant_init(&p, 16.0, 20.0, 24.0);
    const double w = 2.0 * PI / 180.0, tau_coil = 0.020, c_poll = 1.5e-6, dt = 0.1;
    p.w[0] = p.w[1] = p.w[2] = w;
    *w0 = norm(p.w);
    AdcsParams prm;
    adcs_params_default(&prm);
    prm.sc_j_xx = 16.0f;
    prm.sc_j_yy = 20.0f;
    prm.sc_j_zz = 24.0f;
    prm.mtq_period_s = period_s;
    prm.mtq_settle_s = settle_s;
    AdcsParamError err;
    ck_assert_int_eq(adcs_params_validate(&prm, &err), ADCS_OK);
    ck_assert_int_eq(adcs_app_init(&app, &prm), ADCS_OK);
    double m_last[3] = {0, 0, 0}, t_off = -1e9;
    for (uint32_t k = 0; p.t < t_end; k++) {
        AdcsSensorInput in;
        memset(&in, 0, sizeof in);
        in.seq = k;
        in.t_us = (uint64_t)llround(p.t * 1e6) + 1000000u;
        double bB[3], decay = exp(-(p.t - t_off) / tau_coil);
        field_B(&p, p.q, p.t, bB);
        for (int i = 0; i < 3; i++) bB[i] += c_poll * m_last[i] * decay;
        in.mag_B = v3f(bB);
        in.gyro_B = v3f(p.w);
        in.valid = ADCS_IN_MAG | ADCS_IN_GYRO;
        AdcsCycleOutput out;
        adcs_app_cycle(&app, &in, &out);
        double m[3] = {0, 0, 0}, zero[3] = {0, 0, 0};
        double on = out.coil_enable ? out.coil_on_time_s : 0.0;
        if (out.coil_enable) {
            for (int i = 0; i < 3; i++) m[i] = out.pwm_duty[i] * prm.coil_v_supply / prm.coil_res_x * prm.coil_gain_x;
        }
        if (on > 0) {
            step(&p, on, m);
            for (int i = 0; i < 3; i++) m_last[i] = m[i];
            t_off = p.t;
        }
        if (dt - on > 1e-9) step(&p, dt - on, zero);
    }
    return norm(p.w);
}

START_TEST(test_app_detumble_10hz_coils_off_window)
{
    Plant tmp;
    plant_init(&tmp, 1, 1, 1);
    double T = 2 * PI / tmp.w0, w0;
    double w_win = run_app_detumble_polluted(1.0f, 0.1f, 1.5 * T, &w0);
    double w_none = run_app_detumble_polluted(0.1f, 0.0f, 1.5 * T, &w0);
    printf("closed_loop: app 10 Hz, polluted magnetometer: |w| %.3f -> %.4f deg/s with the 1 s period / "
           "0.1 s coils-off window (factor %.1f); %.4f deg/s sampling 10 ms after switch-off\n",
           w0 * 180 / PI, w_win * 180 / PI, w0 / w_win, w_none * 180 / PI);
    fflush(stdout);
    ck_assert_msg(w0 / w_win > 10.0, "window: rate only fell by %.2f", w0 / w_win);
    ck_assert_msg(w_none > 2.0 * w_win, "no-window run not worse: %.4f vs %.4f deg/s", w_none * 180 / PI,
                  w_win * 180 / PI);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("closed_loop");
    TCase *tc = tcase_create("plant");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_bdot_detumbles_2deg_per_axis);
    tcase_add_test(tc, test_bdot_switching_detumbles);
    tcase_add_test(tc, test_law7_captures_paper_fig2);
    tcase_add_test(tc, test_law7_paper_gains_do_not_capture_here);
    tcase_add_test(tc, test_law7_wrong_sign_is_unstable);
    tcase_add_test(tc, test_app_detumble_then_stabilize);
    tcase_add_test(tc, test_app_slew_then_point_with_unloading);
    tcase_add_test(tc, test_point_without_momentum_tracking_has_standing_error);
    tcase_add_test(tc, test_app_detumble_10hz_coils_off_window);
    suite_add_tcase(s, tc);
    return s;
}
