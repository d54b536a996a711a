/* Check suite for firmware/core/estimation/est_field: float IGRF n <= 4 and tilted dipole
 * against ppigrf (tools/adcs_harness/golden/gen_est_field.py), the truncation error of n = 1, 4, 8 against
 * the full degree-13 IGRF at 550 km, Earth-fixed output, and bad input. */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>

#include "core/estimation/est_field.h"
#include "golden_est_field.h"
#include "test_util.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

static Vec3f eval_at(const EstFieldParams *p, int i)
{
    Vec3f b;
    ck_assert_int_eq(est_field_eval_rtp(p, (float)golden_field_year, (float)golden_field_pos[i][0],
                                        (float)golden_field_pos[i][1],
                                        (float)golden_field_pos[i][2], &b),
                     ADCS_OK);
    return b;
}

static double diff_norm(Vec3f a, const double *b)
{
    double s = 0.0;
    for (int k = 0; k < 3; k++) {
        s += ((double)a.v[k] - b[k]) * ((double)a.v[k] - b[k]);
    }
    return sqrt(s);
}

static double angle_deg(Vec3f a, const double *b)
{
    double x[3] = {a.v[0], a.v[1], a.v[2]};
    double c[3] = {x[1] * b[2] - x[2] * b[1], x[2] * b[0] - x[0] * b[2], x[0] * b[1] - x[1] * b[0]};
    double dot = x[0] * b[0] + x[1] * b[1] + x[2] * b[2];
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), dot) * RAD2DEG;
}

START_TEST(test_igrf_matches_ppigrf)
{
    EstFieldParams p;
    est_field_params_default(&p);
    ck_assert_int_eq(p.nmax, 8);
    ck_assert_int_eq(est_field_params_check(&p), ADCS_OK);
    double worst8 = 0.0, worst4 = 0.0;
    for (int i = 0; i < GOLDEN_FIELD_N; i++) {
        double d = diff_norm(eval_at(&p, i), golden_field_n8[i]);
        worst8 = d > worst8 ? d : worst8;
    }
    p.nmax = 4;
    for (int i = 0; i < GOLDEN_FIELD_N; i++) {
        double d = diff_norm(eval_at(&p, i), golden_field_n4[i]);
        worst4 = d > worst4 ? d : worst4;
    }
    printf("float synthesis vs ppigrf at the same degree: worst |dB| n=8 %.3f nT, n=4 %.3f nT\n",
           worst8, worst4);
    fflush(stdout);
    ck_assert_double_lt(worst8, 0.1);
    ck_assert_double_lt(worst4, 0.1);
}
END_TEST

START_TEST(test_tilted_dipole_matches_ppigrf)
{
    EstFieldParams p;
    est_field_params_default(&p);
    p.nmax = 1;
    ck_assert_int_eq(est_field_params_check(&p), ADCS_OK);
    for (int i = 0; i < GOLDEN_FIELD_N; i++) {
        double d = diff_norm(eval_at(&p, i), golden_field_n1[i]);
        ck_assert_msg(d < 0.5, "point %d: %.3f nT", i, d);
    }
}
END_TEST

/* Truncation error of the on-board model vs the full IGRF, at 550 km: the figure that
 * sets EstParams.sigma_mag_model_T.  Reported, and bounded so that a regression fails. */
static void trunc_stats(int nmax, double *rms_nT, double *max_nT, double *rms_deg, double *max_deg)
{
    EstFieldParams p;
    est_field_params_default(&p);
    p.nmax = (uint8_t)nmax;
    double ss = 0.0, sa = 0.0;
    *max_nT = *max_deg = 0.0;
    const int n = GOLDEN_FIELD_N550;
    for (int i = 0; i < n; i++) {
        Vec3f b = eval_at(&p, i);
        double d = diff_norm(b, golden_field_n13[i]), a = angle_deg(b, golden_field_n13[i]);
        ss += d * d;
        sa += a * a;
        *max_nT = d > *max_nT ? d : *max_nT;
        *max_deg = a > *max_deg ? a : *max_deg;
    }
    *rms_nT = sqrt(ss / n);
    *rms_deg = sqrt(sa / n);
}

START_TEST(test_truncation_error_at_550km)
{
    double r[9][4];
    const int deg[3] = {1, 4, 8};
    printf("truncation vs IGRF-14 degree 13 at 550 km (%d points):\n", GOLDEN_FIELD_N550);
    for (int k = 0; k < 3; k++) {
        trunc_stats(deg[k], &r[k][0], &r[k][1], &r[k][2], &r[k][3]);
        printf("  n<=%d: RMS |dB| %5.0f nT (max %5.0f), RMS angle %.3f deg (max %.3f)\n", deg[k],
               r[k][0], r[k][1], r[k][2], r[k][3]);
    }
    fflush(stdout);
    /* Each added degree helps; the default n = 8 is within what sigma_mag_model_T assumes. */
    ck_assert_double_lt(r[1][0], 0.2 * r[0][0]);
    ck_assert_double_lt(r[2][0], 0.2 * r[1][0]);
    ck_assert_double_lt(r[1][3], 6.0);
    ck_assert_double_lt(r[2][0], 100.0);
    ck_assert_double_lt(r[2][3], 0.5);
}
END_TEST

START_TEST(test_earth_fixed_output)
{
    EstFieldParams p;
    est_field_params_default(&p);
    for (int i = 0; i < GOLDEN_FIELD_N; i++) {
        double r = golden_field_pos[i][0] * 1e3, th = golden_field_pos[i][1],
               ph = golden_field_pos[i][2];
        Vec3f rE = v3_make((float)(r * sin(th) * cos(ph)), (float)(r * sin(th) * sin(ph)),
                           (float)(r * cos(th)));
        Vec3f bE;
        ck_assert_int_eq(est_field_eval_E(&p, (float)golden_field_year, rE, &bE), ADCS_OK);
        const double *g = golden_field_n8[i]; /* (r, theta, phi) components, nT */
        double ref[3];
        for (int k = 0; k < 3; k++) {
            double rh[3] = {sin(th) * cos(ph), sin(th) * sin(ph), cos(th)};
            double thh[3] = {cos(th) * cos(ph), cos(th) * sin(ph), -sin(th)};
            double phh[3] = {-sin(ph), cos(ph), 0.0};
            ref[k] = (g[0] * rh[k] + g[1] * thh[k] + g[2] * phh[k]) * 1e-9;
        }
        for (int k = 0; k < 3; k++) {
            ck_near(bE.v[k], ref[k], 2e-9);
        }
    }
}
END_TEST

START_TEST(test_field_bad_input)
{
    EstFieldParams p;
    est_field_params_default(&p);
    Vec3f b;
    ck_assert_int_eq(est_field_eval_E(&p, 2026.0f, v3_make(NAN, 0, 7e6f), &b), ADCS_E_NONFINITE);
    ck_assert_float_eq(b.v[0], 0.0f);
    ck_assert_int_eq(est_field_eval_E(&p, 2026.0f, v3_make(10.0f, 0, 0), &b), ADCS_E_RANGE);
    ck_assert_int_eq(est_field_eval_rtp(&p, NAN, 7000.0f, 1.0f, 1.0f, &b), ADCS_E_NONFINITE);
    ck_assert_int_eq(est_field_eval_E(&p, 2026.0f, v3_make(7e6f, 0, 0), NULL), ADCS_E_PARAM);
    EstFieldParams q = p;
    q.nmax = 0;
    ck_assert_int_eq(est_field_params_check(&q), ADCS_E_PARAM);
    ck_assert_int_eq(est_field_eval_E(&q, 2026.0f, v3_make(7e6f, 0, 0), &b), ADCS_E_PARAM);
    q = p;
    q.nmax = EST_FIELD_NMAX + 1;
    ck_assert_int_eq(est_field_params_check(&q), ADCS_E_PARAM);
    q = p;
    q.h[3][2] = NAN;
    ck_assert_int_eq(est_field_params_check(&q), ADCS_E_NONFINITE);
    q = p;
    q.g[1][0] = 0.0f;
    ck_assert_int_eq(est_field_params_check(&q), ADCS_E_RANGE);
    /* Exactly at the pole the guarded synthesis stays finite. */
    ck_assert_int_eq(est_field_eval_E(&p, 2026.0f, v3_make(0, 0, 6.921e6f), &b), ADCS_OK);
    ck_assert(v3_is_finite(b));
    ck_assert_double_gt(v3_norm(b), 3e-5);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("fieldmodel");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_igrf_matches_ppigrf);
    tcase_add_test(tc, test_tilted_dipole_matches_ppigrf);
    tcase_add_test(tc, test_truncation_error_at_550km);
    tcase_add_test(tc, test_earth_fixed_output);
    tcase_add_test(tc, test_field_bad_input);
    suite_add_tcase(s, tc);
    return s;
}
