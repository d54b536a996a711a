/* Check suite for firmware/core/control/magctrl: the stabilizing sign of S, the torque
 * identity L x B = -k_S S_perp - k_w w_perp, saturation, coil.axes and the |B| guard of law (7);
 * law (6) against a double-precision rigid body integrated in the test. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "core/control/magctrl.h"
#include "golden_magctrl.h"
#include "test_util.h"

/* dcm_BO of a body rotated by +angle about unit axis e (body = O axes at zero angle),
 * in double, from Rodrigues' formula for a passive DCM: cos I + (1-cos) e e^T - sin [e x]. */
static void rodrigues_dcm(const double e[3], double ang, double d[3][3])
{
    double c = cos(ang), s = sin(ang);
    double sk[3][3] = {{0, -e[2], e[1]}, {e[2], 0, -e[0]}, {-e[1], e[0], 0}};
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            d[i][j] = (i == j ? c : 0.0) + (1.0 - c) * e[i] * e[j] - s * sk[i][j];
        }
    }
}

static Mat3f to_m3f(double d[3][3])
{
    Mat3f m;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            m.m[i][j] = (float)d[i][j];
        }
    }
    return m;
}

START_TEST(test_s_is_plus_two_theta)
{
    const double e[3] = {0.267261, 0.534522, 0.801784}; /* (1,2,3)/sqrt(14) */
    double d[3][3];
    rodrigues_dcm(e, 0.01, d);
    Vec3f S = magctrl_s_vector(to_m3f(d));
    for (int i = 0; i < 3; i++) {
        ck_near(S.v[i], 2.0 * 0.01 * e[i], 1e-6);
    }
    /* Exact for any angle: S = 2 sin(angle) e. */
    rodrigues_dcm(e, 1.2, d);
    S = magctrl_s_vector(to_m3f(d));
    for (int i = 0; i < 3; i++) {
        ck_near(S.v[i], 2.0 * sin(1.2) * e[i], 1e-6);
    }
}
END_TEST

START_TEST(test_torque_opposes_error_normal_to_b)
{
    MagCtrlParams p = {0.004f, 0.01f, 1.0e6f, 7u};
    MagCtrlState s = {0};
    magctrl_reset(&s);
    const double e[3] = {0.0, 0.6, 0.8}, th = 0.05;
    double d[3][3];
    rodrigues_dcm(e, th, d);
    Vec3f B = v3_make(1.5e-5f, -2.0e-5f, 2.5e-5f);
    Vec3f w = v3_make(1e-3f, -2e-3f, 5e-4f);
    Vec3f L;
    bool sat;
    ck_assert_int_eq(magctrl_update(&s, &p, to_m3f(d), w, B, &L, &sat), ADCS_OK);
    ck_assert(!sat);
    Vec3f T = v3_cross(L, B);
    Vec3f bu;
    v3_normalize(B, &bu);
    Vec3f theta = v3_make((float)(th * e[0]), (float)(th * e[1]), (float)(th * e[2]));
    Vec3f Sp = v3_scale(theta, 2.0f);
    Vec3f Sperp = v3_sub(Sp, v3_scale(bu, v3_dot(bu, Sp)));
    Vec3f wperp = v3_sub(w, v3_scale(bu, v3_dot(bu, w)));
    Vec3f expect = v3_add(v3_scale(Sperp, -p.k_s), v3_scale(wperp, -p.k_w));
    for (int i = 0; i < 3; i++) {
        ck_near(T.v[i], expect.v[i], 2e-3 * v3_norm(expect));
    }
    ck_near(v3_dot(T, bu), 0.0, 1e-12); /* no torque along B */
    /* Pure attitude error: the torque points against the error's normal part. */
    ck_assert_int_eq(magctrl_update(&s, &p, to_m3f(d), v3_zero(), B, &L, &sat), ADCS_OK);
    T = v3_cross(L, B);
    ck_assert(v3_dot(T, Sperp) < -0.99f * p.k_s * v3_dot(Sperp, Sperp));
}
END_TEST

START_TEST(test_saturation_keeps_direction_and_small_b)
{
    MagCtrlParams p = {0.004f, 0.01f, 7.0f, 7u};
    MagCtrlState s = {0};
    magctrl_reset(&s);
    const double e[3] = {1.0, 0.0, 0.0};
    double d[3][3];
    rodrigues_dcm(e, 0.5, d);
    Vec3f B = v3_make(1e-6f, 2e-6f, -2e-6f); /* weak field: large unsaturated dipole */
    Vec3f w = v3_make(0.0f, 0.01f, 0.0f);
    Vec3f L, Lfree;
    bool sat;
    MagCtrlParams pf = p;
    pf.m_max = 1.0e9f;
    ck_assert_int_eq(magctrl_update(&s, &pf, to_m3f(d), w, B, &Lfree, &sat), ADCS_OK);
    ck_assert(!sat);
    ck_assert_int_eq(magctrl_update(&s, &p, to_m3f(d), w, B, &L, &sat), ADCS_OK);
    ck_assert(sat);
    float big = fmaxf(fabsf(L.v[0]), fmaxf(fabsf(L.v[1]), fabsf(L.v[2])));
    ck_near(big, 7.0, 1e-5);
    Vec3f c = v3_cross(L, Lfree);
    ck_near(v3_norm(c) / (v3_norm(L) * v3_norm(Lfree)), 0.0, 1e-6);
    ck_assert(v3_dot(L, Lfree) > 0.0f);
    ck_assert_uint_eq(s.nSat, 1);
    /* |B| below the guard: zero dipole and a status, never Inf. */
    ck_assert_int_eq(magctrl_update(&s, &p, to_m3f(d), w, v3_make(1e-8f, 0, 0), &L, &sat), ADCS_E_ZERO);
    ck_near(v3_norm(L), 0.0, 0.0);
    ck_assert_uint_eq(s.nSmallB, 1);
    ck_assert_int_eq(magctrl_update(&s, &p, to_m3f(d), v3_make(NAN, 0, 0), B, &L, &sat), ADCS_E_NONFINITE);
    ck_near(v3_norm(L), 0.0, 0.0);
    p.k_s = -1.0f;
    ck_assert_int_eq(magctrl_params_check(&p), ADCS_E_PARAM);
}
END_TEST

/* ---- law (6) against a rigid body: state = dcm_BN, dcm_ON, omega_B (double) ---------- */
typedef struct {
    double BN[3][3], ON[3][3], w[3];
} Rb;

static double J6[3][3] = {{20.0, 0.5, -0.3}, {0.5, 25.0, 0.2}, {-0.3, 0.2, 30.0}};
static const double W0 = 0.01, A0 = 2e-4, C0 = -3e-4; /* omega0_O(t) = (A0 t, 0, -W0 + C0 t) */

static void omega0_at(double t, double w0[3])
{
    w0[0] = A0 * t;
    w0[1] = 0.0;
    w0[2] = -W0 + C0 * t;
}

static void mv(double m[3][3], const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) {
        o[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    }
}

static void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* Inverse of J6 by cofactors. */
static void jinv_mv(const double v[3], double o[3])
{
    double (*a)[3] = J6;
    double c[3][3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
            c[j][i] = a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1];
        }
    }
    double det = a[0][0] * c[0][0] + a[0][1] * c[1][0] + a[0][2] * c[2][0];
    mv(c, v, o);
    for (int i = 0; i < 3; i++) {
        o[i] /= det;
    }
}

static void deriv(const Rb *x, double t, const double M[3], Rb *dx)
{
    double w0[3];
    omega0_at(t, w0);
    /* d/dt dcm_XN = -[w x] dcm_XN */
    for (int j = 0; j < 3; j++) {
        double col[3] = {x->BN[0][j], x->BN[1][j], x->BN[2][j]}, o[3];
        cross(x->w, col, o);
        double colo[3] = {x->ON[0][j], x->ON[1][j], x->ON[2][j]}, oo[3];
        cross(w0, colo, oo);
        for (int i = 0; i < 3; i++) {
            dx->BN[i][j] = -o[i];
            dx->ON[i][j] = -oo[i];
        }
    }
    double K[3], wk[3], r[3];
    mv(J6, x->w, K);
    cross(x->w, K, wk);
    for (int i = 0; i < 3; i++) {
        r[i] = M[i] - wk[i];
    }
    jinv_mv(r, dx->w);
}

static void axpy(Rb *o, const Rb *x, const Rb *d, double h)
{
    const double *px = (const double *)x, *pd = (const double *)d;
    double *po = (double *)o;
    for (size_t k = 0; k < sizeof(Rb) / sizeof(double); k++) {
        po[k] = px[k] + h * pd[k];
    }
}

static void rk4(Rb *x, double t, double h, const double M[3])
{
    Rb k1, k2, k3, k4, tmp;
    deriv(x, t, M, &k1);
    axpy(&tmp, x, &k1, h / 2);
    deriv(&tmp, t + h / 2, M, &k2);
    axpy(&tmp, x, &k2, h / 2);
    deriv(&tmp, t + h / 2, M, &k3);
    axpy(&tmp, x, &k3, h);
    deriv(&tmp, t + h, M, &k4);
    double *px = (double *)x;
    const double *a = (double *)&k1, *b = (double *)&k2, *c = (double *)&k3, *d = (double *)&k4;
    for (size_t k = 0; k < sizeof(Rb) / sizeof(double); k++) {
        px[k] += h / 6 * (a[k] + 2 * b[k] + 2 * c[k] + d[k]);
    }
}

static void omega_rel(const Rb *x, double t, double wr[3])
{
    double BO[3][3], w0[3], w0b[3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            BO[i][j] = x->BN[i][0] * x->ON[j][0] + x->BN[i][1] * x->ON[j][1] + x->BN[i][2] * x->ON[j][2];
        }
    }
    omega0_at(t, w0);
    mv(BO, w0, w0b);
    for (int i = 0; i < 3; i++) {
        wr[i] = x->w[i] - w0b[i];
    }
}

START_TEST(test_law6_gives_commanded_error_dynamics)
{
    /* Start: O = N at t = 0, body rotated 0.4 rad about (1,2,3)/sqrt(14), large rates so
     * that every feed-forward term matters (J (w_rel x w0) ~ 1e-2 N m > k terms). */
    const double e[3] = {0.267261, 0.534522, 0.801784}, t0 = 1.0;
    Rb x;
    memset(&x, 0, sizeof x);
    rodrigues_dcm(e, 0.4, x.BN);
    for (int i = 0; i < 3; i++) {
        x.ON[i][i] = 1.0;
    }
    const double wrel0[3] = {0.05, -0.03, 0.02};
    double w0[3], w0b[3];
    omega0_at(t0, w0);
    mv(x.BN, w0, w0b); /* dcm_BO = dcm_BN at this instant */
    for (int i = 0; i < 3; i++) {
        x.w[i] = wrel0[i] + w0b[i];
    }
    IdealLawParams p;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            p.J_B.m[i][j] = (float)J6[i][j];
        }
    }
    p.k_s = 0.004f;
    p.k_w = 0.01f;
    p.m_max = 10.0f;
    ck_assert_int_eq(ideal_law_params_check(&p), ADCS_OK);
    Vec3f M;
    bool sat;
    Mat3f dBO = to_m3f(x.BN);
    Vec3f wr = v3_make((float)wrel0[0], (float)wrel0[1], (float)wrel0[2]);
    ck_assert_int_eq(ideal_law_torque(&p, dBO, wr, v3_make((float)w0[0], (float)w0[1], (float)w0[2]),
                                      v3_make((float)A0, 0.0f, (float)C0), &M, &sat), ADCS_OK);
    ck_assert(!sat);
    double Md[3] = {M.v[0], M.v[1], M.v[2]};
    /* Central difference of omega_rel from the integrated body. */
    const double h = 1e-3;
    Rb xp = x, xm = x;
    for (int k = 0; k < 10; k++) {
        rk4(&xp, t0 + k * h / 10, h / 10, Md);
        rk4(&xm, t0 - k * h / 10, -h / 10, Md);
    }
    double wp[3], wm[3], dw[3], Jdw[3];
    omega_rel(&xp, t0 + h, wp);
    omega_rel(&xm, t0 - h, wm);
    for (int i = 0; i < 3; i++) {
        dw[i] = (wp[i] - wm[i]) / (2 * h);
    }
    mv(J6, dw, Jdw);
    Vec3f S = magctrl_s_vector(dBO);
    double expn = 0.0;
    for (int i = 0; i < 3; i++) {
        double expect = -p.k_s * S.v[i] - p.k_w * wrel0[i];
        expn += expect * expect;
        ck_near(Jdw[i], expect, 2e-6);
    }
    /* The paper's printed "+ J W A w0" with W = [w_rel x] would miss by 2 J (w_rel x w0_B). */
    double c2[3], Jc2[3];
    cross(wrel0, w0b, c2);
    mv(J6, c2, Jc2);
    ck_assert(2.0 * sqrt(Jc2[0] * Jc2[0] + Jc2[1] * Jc2[1] + Jc2[2] * Jc2[2]) > 100 * 2e-6);
    ck_assert(sqrt(expn) > 100 * 2e-6); /* the check above is not vacuous */
}
END_TEST

START_TEST(test_law6_bad_input)
{
    IdealLawParams p = {m3_identity(), 0.004f, 0.01f, 1.0f};
    Vec3f M;
    bool sat;
    ck_assert_int_eq(ideal_law_torque(&p, m3_identity(), v3_make(NAN, 0, 0), v3_zero(), v3_zero(), &M, &sat),
                     ADCS_E_NONFINITE);
    ck_near(v3_norm(M), 0.0, 0.0);
    p.J_B.m[1][1] = -1.0f;
    ck_assert_int_eq(ideal_law_params_check(&p), ADCS_E_PARAM);
}
END_TEST

/* scipy oracle: S from scipy's rotation vector, law (7) in double. */
START_TEST(test_law7_golden_scipy)
{
    MagCtrlParams p = {(float)GOLDEN_MC_KS, (float)GOLDEN_MC_KW, 1.0e9f, 7u};
    MagCtrlState s = {0};
    for (int k = 0; k < GOLDEN_MC_N; k++) {
        Mat3f d;
        for (int r = 0; r < 9; r++) {
            d.m[r / 3][r % 3] = (float)golden_mc_dcm_bo[9 * k + r];
        }
        Vec3f S = magctrl_s_vector(d);
        for (int i = 0; i < 3; i++) {
            ck_near(S.v[i], golden_mc_s[3 * k + i], 2e-6);
        }
        Vec3f B = v3_make((float)golden_mc_b[3 * k], (float)golden_mc_b[3 * k + 1], (float)golden_mc_b[3 * k + 2]);
        Vec3f w = v3_make((float)golden_mc_w[3 * k], (float)golden_mc_w[3 * k + 1], (float)golden_mc_w[3 * k + 2]);
        Vec3f L;
        bool sat;
        ck_assert_int_eq(magctrl_update(&s, &p, d, w, B, &L, &sat), ADCS_OK);
        double ln = sqrt(golden_mc_l[3 * k] * golden_mc_l[3 * k] + golden_mc_l[3 * k + 1] * golden_mc_l[3 * k + 1] +
                         golden_mc_l[3 * k + 2] * golden_mc_l[3 * k + 2]);
        for (int i = 0; i < 3; i++) {
            ck_near(L.v[i], golden_mc_l[3 * k + i], 1e-5 * ln + 1e-9);
        }
    }
}
END_TEST

/* coil.axes = 1 (the stand's one x coil).  Every number below is a power of two or a short
 * binary fraction, so float arithmetic is exact and the expected dipole is hand-derived:
 *   dcm_BO = 90 deg about z  ->  S = (0, 0, 2);  B = (0, b, b), b = 2^-16 T (15 uT)
 *   k_S = 2^-12, k_w = 2^-7, w = (2^-5, 3*2^-6, 0)
 *   u = k_S S + k_w w = (2^-12, 3*2^-13, 2^-11),  |B|^2 = 2 b^2 = 2^-31
 *   u x B = b (u_y - u_z, -u_x, u_x) = b (-2^-13, -2^-12, 2^-12)
 *   L = (u x B) / |B|^2 = (-4, -8, +8) A m^2.
 * With m_max = 7 the 3-axis dipole saturates (scaled as a vector to (-3.5, -7, 7)); with
 * only x fitted the law must give (-4, 0, 0), not the scaled -3.5. */
static Mat3f dcm_z90(void)
{
    Mat3f d = {{{0.0f, 1.0f, 0.0f}, {-1.0f, 0.0f, 0.0f}, {0.0f, 0.0f, 1.0f}}};
    return d;
}

START_TEST(test_axes_x_only_keeps_unsaturated_x)
{
    const double b = ldexp(1.0, -16), ks = ldexp(1.0, -12), kw = ldexp(1.0, -7);
    const double S[3] = {0.0, 0.0, 2.0}, w[3] = {ldexp(1.0, -5), 3.0 * ldexp(1.0, -6), 0.0};
    const double Bd[3] = {0.0, b, b};
    /* L_x = [k_S (S x B)_x + k_w (w x B)_x] / |B|^2, by hand */
    double b2 = Bd[0] * Bd[0] + Bd[1] * Bd[1] + Bd[2] * Bd[2];
    double mx = (ks * (S[1] * Bd[2] - S[2] * Bd[1]) + kw * (w[1] * Bd[2] - w[2] * Bd[1])) / b2;
    ck_near(mx, -4.0, 0.0); /* the hand arithmetic above */
    MagCtrlParams p = {(float)ks, (float)kw, 7.0f, 7u};
    MagCtrlState s = {0};
    Vec3f B = v3_make(0.0f, (float)b, (float)b), wf = v3_make((float)w[0], (float)w[1], (float)w[2]);
    Vec3f L;
    bool sat;
    /* Precondition: all three coils fitted, the law saturates (|L_y| = |L_z| = 8 > 7). */
    ck_assert_int_eq(magctrl_update(&s, &p, dcm_z90(), wf, B, &L, &sat), ADCS_OK);
    ck_assert(sat);
    ck_near(L.v[0], -3.5, 1e-6);
    ck_near(L.v[1], -7.0, 1e-6);
    ck_near(L.v[2], 7.0, 1e-6);
    /* x only: y and z zeroed before the limit, x within m_max and so untouched. */
    p.axes = 1u;
    ck_assert_int_eq(magctrl_update(&s, &p, dcm_z90(), wf, B, &L, &sat), ADCS_OK);
    ck_near(L.v[0], mx, 1e-6 * fabs(mx)); /* -4, not the vector-scaled -3.5 */
    ck_assert(!sat);
    ck_assert(L.v[1] == 0.0f);
    ck_assert(L.v[2] == 0.0f);
    /* x alone above the limit: clipped to -m_max, y and z still 0. */
    p.m_max = 3.0f;
    ck_assert_int_eq(magctrl_update(&s, &p, dcm_z90(), wf, B, &L, &sat), ADCS_OK);
    ck_assert(sat);
    ck_near(L.v[0], -3.0, 1e-6);
    ck_assert(L.v[1] == 0.0f);
    ck_assert(L.v[2] == 0.0f);
    /* S -> -S (the inverse rotation) and w -> -w flip u and so L = (4, 8, -8): x clipped to
     * +m_max, the sign kept. */
    Mat3f dn = m3_transpose(dcm_z90());
    ck_assert_int_eq(magctrl_update(&s, &p, dn, v3_scale(wf, -1.0f), B, &L, &sat), ADCS_OK);
    ck_assert(sat);
    ck_near(L.v[0], 3.0, 1e-6);
    ck_assert(L.v[1] == 0.0f);
    ck_assert(L.v[2] == 0.0f);
}
END_TEST

START_TEST(test_axes_params_check)
{
    MagCtrlParams p = {0.004f, 0.01f, 7.0f, 7u};
    ck_assert_int_eq(magctrl_params_check(&p), ADCS_OK);
    p.axes = 1u;
    ck_assert_int_eq(magctrl_params_check(&p), ADCS_OK);
    p.axes = 0u; /* no coil at all: nothing to command */
    ck_assert_int_eq(magctrl_params_check(&p), ADCS_E_PARAM);
    p.axes = 8u; /* a fourth axis that does not exist */
    ck_assert_int_eq(magctrl_params_check(&p), ADCS_E_PARAM);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("magctrl");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_s_is_plus_two_theta);
    tcase_add_test(tc, test_law7_golden_scipy);
    tcase_add_test(tc, test_torque_opposes_error_normal_to_b);
    tcase_add_test(tc, test_saturation_keeps_direction_and_small_b);
    tcase_add_test(tc, test_law6_gives_commanded_error_dynamics);
    tcase_add_test(tc, test_law6_bad_input);
    tcase_add_test(tc, test_axes_x_only_keeps_unsaturated_x);
    tcase_add_test(tc, test_axes_params_check);
    suite_add_tcase(s, tc);
    return s;
}
