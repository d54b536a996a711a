/* Check suite for firmware/core/estimation/est_orbit: float on-board propagation against a
 * numpy double oracle (tools/adcs_harness/golden/gen_est_orbit.py) after 0 .. 7 days, frame properties,
 * the paper's orbital rate, and bad input. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/estimation/est_orbit.h"
#include "golden_est_orbit.h"
#include "test_util.h"

#define PI_D 3.14159265358979323846

static EstOrbitParams case_params(int c)
{
    EstOrbitParams p;
    memset(&p, 0, sizeof p);
    p.a_m = (float)golden_orb_el[c][0];
    p.e = (float)golden_orb_el[c][1];
    p.i_rad = (float)golden_orb_el[c][2];
    p.raan_rad = (float)golden_orb_el[c][3];
    p.argp_rad = (float)golden_orb_el[c][4];
    p.m0_rad = (float)golden_orb_el[c][5];
    p.j2 = golden_orb_j2[c] != 0;
    p.epoch_j2000_us = golden_orb_epoch_j2000_us[c];
    p.epoch_t_us = golden_orb_epoch_t_us[c];
    return p;
}

static double dist3(Vec3f a, const double *b)
{
    double s = 0.0;
    for (int k = 0; k < 3; k++) {
        double d = (double)a.v[k] - b[k];
        s += d * d;
    }
    return sqrt(s);
}

static double wrap_pi(double x)
{
    return remainder(x, 2.0 * PI_D);
}

START_TEST(test_orbit_vs_double_oracle)
{
    for (int c = 0; c < GOLDEN_ORB_NCASE; c++) {
        EstOrbitParams p = case_params(c);
        EstOrbitState s;
        ck_assert_int_eq(est_orbit_reset(&s, &p), ADCS_OK);
        for (int k = 0; k < GOLDEN_ORB_NT; k++) {
            int row = c * GOLDEN_ORB_NT + k;
            uint64_t t = (uint64_t)((int64_t)p.epoch_t_us + golden_orb_dt_us[k]);
            EstOrbitOutput o;
            ck_assert_int_eq(est_orbit_update(&s, &p, t, &o), ADCS_OK);
            double dr = dist3(o.r_N, golden_orb_r_N[row]);
            double dv = dist3(o.v_N, golden_orb_v_N[row]);
            double du = fabs(wrap_pi((double)o.u_rad - golden_orb_u_m[row][0]));
            double dera = fabs(wrap_pi((double)o.era_rad - golden_orb_era[row][0]));
            if (k == 3 || k == 5) {
                printf("orbit case %d after %s: |dr| = %.2f m, |dv| = %.4f m/s, du = %.2e rad, "
                       "dERA = %.2e rad\n", c, k == 3 ? "1 day " : "7 days", dr, dv, du, dera);
                fflush(stdout);
            }
            /* Float resolution of r ~ 0.5 m; the phase bookkeeping keeps the rest below. */
            ck_assert_msg(dr < 5.0, "case %d t %d: position error %.2f m", c, k, dr);
            ck_assert_msg(dv < 0.02, "case %d t %d: velocity error %.4f m/s", c, k, dv);
            ck_assert_msg(du < 1e-6, "case %d t %d: u error %.3g rad", c, k, du);
            ck_assert_msg(dera < 5e-7, "case %d t %d: ERA error %.3g rad", c, k, dera);
            for (int i = 0; i < 9; i++) {
                ck_near(o.dcm_ON.m[i / 3][i % 3], golden_orb_dcm_ON[row][i], 3e-6);
            }
            for (int i = 0; i < 3; i++) {
                ck_near(o.omega_ON_O.v[i], golden_orb_omega_ON_O[row][i], 2e-9);
            }
            /* dcm_EN is R3(ERA): r_E = dcm_EN r_N keeps the norm and z. */
            ck_near(v3_norm(o.r_E), v3_norm(o.r_N), 2.0);
            ck_near(o.r_E.v[2], o.r_N.v[2], 1e-3);
        }
    }
}
END_TEST

/* Why the fixed-point phase: the naive float n*t after 7 days is off by far more. */
START_TEST(test_naive_float_phase_is_worse)
{
    EstOrbitParams p = case_params(0);
    EstOrbitState s;
    ck_assert_int_eq(est_orbit_reset(&s, &p), ADCS_OK);
    int row = 0 * GOLDEN_ORB_NT + 6; /* 7 days + 3.2 s */
    EstOrbitOutput o;
    ck_assert_int_eq(est_orbit_update(&s, &p, p.epoch_t_us + (uint64_t)golden_orb_dt_us[6], &o), ADCS_OK);
    double ours = fabs(wrap_pi((double)o.m_rad - golden_orb_u_m[row][1]));
    float n = sqrtf(EST_MU_M3_S2 / (p.a_m * p.a_m * p.a_m));
    float t = (float)golden_orb_dt_us[6] * 1e-6f;
    double naive = fabs(wrap_pi((double)(n * t) - golden_orb_u_m[row][1] +
                                (1.5 * 1.08262668e-3 * pow(6378.137e3 / 6921e3, 2) *
                                 (1 - 1.5)) * (double)n * (double)t));
    printf("mean anomaly after 7 days: fixed-point %.2e rad, naive float %.2e rad\n", ours, naive);
    ck_assert_double_lt(ours, 1e-6);
    ck_assert_double_gt(naive, 10.0 * ours);
}
END_TEST

START_TEST(test_paper_orbital_rate_and_frame)
{
    EstOrbitParams p;
    memset(&p, 0, sizeof p);
    p.a_m = EST_R_E_M + 550.0e3f;
    p.i_rad = 0.5f * ADCS_PI_F;
    p.epoch_j2000_us = 820497600000000LL;
    EstOrbitState s;
    ck_assert_int_eq(est_orbit_reset(&s, &p), ADCS_OK);
    for (uint64_t t = 0; t < 6000000000ull; t += 700000000ull) {
        EstOrbitOutput o;
        ck_assert_int_eq(est_orbit_update(&s, &p, t, &o), ADCS_OK);
        /* Paper 000: omega0 = sqrt(mu/R^3) ~ 1.0965e-3 rad/s at 550 km; O turns about -z_O. */
        ck_near(o.omega_ON_O.v[2], -1.0965e-3, 1e-7);
        ck_near(o.omega_ON_O.v[0], 0.0, 1e-12);
        ck_near(o.omega_ON_O.v[1], 0.0, 1e-12);
        /* Orthonormal, right-handed, y_O radial, x_O along the velocity. */
        Mat3f d = o.dcm_ON;
        Mat3f dd = m3_mul(d, m3_transpose(d));
        for (int i = 0; i < 9; i++) {
            ck_near(dd.m[i / 3][i % 3], (i % 4 == 0) ? 1.0 : 0.0, 1e-6);
        }
        ck_near(m3_det(d), 1.0, 1e-6);
        Vec3f r_O = m3_mulv(d, o.r_N), v_O = m3_mulv(d, o.v_N);
        ck_near(r_O.v[1], v3_norm(o.r_N), 1.0);
        ck_near(v_O.v[0], v3_norm(o.v_N), 1e-3);
        ck_near(v3_norm(o.v_N), sqrt(3.986004418e14 / 6921e3), 0.01);
    }
}
END_TEST

START_TEST(test_orbit_bad_elements)
{
    EstOrbitParams good = case_params(1), p;
    ck_assert_int_eq(est_orbit_params_check(&good), ADCS_OK);
    p = good; p.a_m = NAN;
    ck_assert_int_eq(est_orbit_params_check(&p), ADCS_E_NONFINITE);
    p = good; p.e = 0.95f;
    ck_assert_int_eq(est_orbit_params_check(&p), ADCS_E_RANGE);
    p = good; p.a_m = 6000e3f;
    ck_assert_int_eq(est_orbit_params_check(&p), ADCS_E_RANGE);
    p = good; p.i_rad = -0.1f;
    ck_assert_int_eq(est_orbit_params_check(&p), ADCS_E_RANGE);
    ck_assert_int_eq(est_orbit_params_check(NULL), ADCS_E_PARAM);
    EstOrbitState s;
    p = good; p.m0_rad = INFINITY;
    ck_assert_int_ne(est_orbit_reset(&s, &p), ADCS_OK);
    ck_assert(!s.ready);
    EstOrbitOutput o;
    ck_assert_int_eq(est_orbit_update(&s, &p, 1000u, &o), ADCS_E_STATE);
    ck_assert(v3_is_finite(o.r_N));
    ck_assert_float_eq(o.dcm_ON.m[0][0], 1.0f);
    ck_assert_int_eq(est_orbit_update(&s, &p, 1000u, NULL), ADCS_E_PARAM);
}
END_TEST

START_TEST(test_era_and_year)
{
    /* IERS: ERA(J2000.0) = 2 pi * 0.7790572732640; one sidereal day later the same. */
    double era0 = wrap_pi(2.0 * PI_D * 0.7790572732640);
    ck_near(est_earth_rotation_angle(0), era0, 1e-6);
    int64_t sidereal_us = (int64_t)(86400e6 / 1.00273781191135448);
    ck_near(est_earth_rotation_angle(10 * sidereal_us), era0, 1e-5);
    ck_near(est_earth_rotation_angle(-sidereal_us), era0, 1e-5);
    ck_near(est_decimal_year(0), 2000.0 + 0.5 / 365.25, 1e-4);
    ck_near(est_decimal_year(820497600000000LL), 2026.0, 0.002);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("orbitprop");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_orbit_vs_double_oracle);
    tcase_add_test(tc, test_naive_float_phase_is_worse);
    tcase_add_test(tc, test_paper_orbital_rate_and_frame);
    tcase_add_test(tc, test_orbit_bad_elements);
    tcase_add_test(tc, test_era_and_year);
    suite_add_tcase(s, tc);
    return s;
}
