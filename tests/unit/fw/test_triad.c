/* Check suite for firmware/core/estimation/est_triad against scipy align_vectors with an
 * infinite primary weight (tools/adcs_harness/golden/gen_est_triad.py), the exact noise-free case, and
 * the near-parallel and bad-input statuses. */
#include <check.h>
#include <math.h>

#include "core/estimation/est_triad.h"
#include "golden_est_triad.h"
#include "test_util.h"

static Vec3f vec_at(const double (*a)[3], int i)
{
    return v3_make((float)a[i][0], (float)a[i][1], (float)a[i][2]);
}

/* Rotation angle [rad] between a float DCM and a double reference, from E = m^T ref:
 * atan2(|vee(E - E^T)| / 2, (trace E - 1) / 2), accurate also for tiny angles. */
static double dcm_angle(Mat3f m, const double *ref)
{
    double e[3][3];
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            e[i][j] = 0.0;
            for (int k = 0; k < 3; k++) {
                e[i][j] += (double)m.m[k][i] * ref[3 * k + j];
            }
        }
    }
    double sx = e[2][1] - e[1][2], sy = e[0][2] - e[2][0], sz = e[1][0] - e[0][1];
    double tr = e[0][0] + e[1][1] + e[2][2];
    return atan2(0.5 * sqrt(sx * sx + sy * sy + sz * sz), 0.5 * (tr - 1.0));
}

START_TEST(test_triad_exact_case)
{
    for (int i = 0; i < GOLDEN_TRIAD_N; i++) {
        Mat3f d;
        ck_assert_int_eq(est_triad(vec_at(golden_triad_v1_B_exact, i),
                                   vec_at(golden_triad_v2_B_exact, i),
                                   vec_at(golden_triad_v1_R, i), vec_at(golden_triad_v2_R, i),
                                   0.01f, &d),
                         ADCS_OK);
        for (int k = 0; k < 9; k++) {
            ck_near(d.m[k / 3][k % 3], golden_triad_dcm_true[i][k], 2e-5);
        }
    }
}
END_TEST

START_TEST(test_triad_noisy_vs_scipy)
{
    for (int i = 0; i < GOLDEN_TRIAD_N; i++) {
        Mat3f d;
        Vec3f v1b = vec_at(golden_triad_v1_B_noisy, i), v1r = vec_at(golden_triad_v1_R, i);
        ck_assert_int_eq(est_triad(v1b, vec_at(golden_triad_v2_B_noisy, i), v1r,
                                   vec_at(golden_triad_v2_R, i), 0.01f, &d),
                         ADCS_OK);
        /* Same solution as the oracle (float accuracy), and different from the truth by
         * the noise only (0.5 deg sun, 1.5 deg field, amplified by 1/sin of their angle). */
        double a = dcm_angle(d, golden_triad_dcm_scipy[i]);
        ck_assert_msg(a < 1e-5, "case %d: %.3g rad from scipy", i, a);
        double sin12 = v3_norm(v3_cross(v1r, vec_at(golden_triad_v2_R, i)));
        double bound = 4.0 * (0.0087 + 0.026 / sin12); /* 4 sigma, about-v1 error ~ s2/sin */
        ck_assert_double_lt(dcm_angle(d, golden_triad_dcm_true[i]), bound);
        /* The primary is matched exactly: d v1_R is parallel to v1_B. */
        Vec3f p = m3_mulv(d, v1r), u;
        ck_assert_int_eq(v3_normalize(v1b, &u), ADCS_OK);
        ck_assert_double_lt(v3_norm(v3_cross(p, u)), 2e-6);
    }
}
END_TEST

START_TEST(test_triad_near_parallel)
{
    Vec3f a = v3_make(1, 0, 0), b = v3_make(1, 0.05f, 0); /* 2.9 deg apart */
    Mat3f d;
    ck_assert_int_eq(est_triad(a, b, a, v3_make(0, 1, 0), 0.17f, &d), ADCS_E_SINGULAR);
    ck_assert_float_eq(d.m[0][0], 1.0f);
    ck_assert_float_eq(d.m[0][1], 0.0f);
    ck_assert_int_eq(est_triad(a, v3_make(0, 1, 0), a, b, 0.17f, &d), ADCS_E_SINGULAR);
    ck_assert_int_eq(est_triad(a, b, a, b, 0.01f, &d), ADCS_OK);
    ck_assert_int_eq(est_triad(a, v3_scale(a, -3.0f), a, v3_make(0, 1, 0), 0.01f, &d),
                     ADCS_E_SINGULAR);
}
END_TEST

START_TEST(test_triad_bad_input)
{
    Vec3f a = v3_make(1, 0, 0), b = v3_make(0, 1, 0);
    Mat3f d;
    ck_assert_int_eq(est_triad(v3_make(NAN, 0, 0), b, a, b, 0.1f, &d), ADCS_E_NONFINITE);
    ck_assert_float_eq(d.m[2][2], 1.0f);
    ck_assert_int_eq(est_triad(a, b, a, v3_make(0, INFINITY, 0), 0.1f, &d), ADCS_E_NONFINITE);
    ck_assert_int_eq(est_triad(v3_zero(), b, a, b, 0.1f, &d), ADCS_E_ZERO);
    ck_assert_int_eq(est_triad(a, b, a, b, 0.1f, NULL), ADCS_E_PARAM);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("triad");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_triad_exact_case);
    tcase_add_test(tc, test_triad_noisy_vs_scipy);
    tcase_add_test(tc, test_triad_near_parallel);
    tcase_add_test(tc, test_triad_bad_input);
    suite_add_tcase(s, tc);
    return s;
}
