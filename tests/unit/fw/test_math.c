/* Check suite for firmware/core/math against numpy/scipy golden vectors and analytic cases. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "core/math/adcs_math.h"
#include "golden_math.h"
#include "test_util.h"

static Quatf quat_at(const double (*a)[4], int i)
{
    Quatf q = {{(float)a[i][0], (float)a[i][1], (float)a[i][2], (float)a[i][3]}};
    return q;
}

static Mat3f mat_at(const double (*a)[9], int i)
{
    Mat3f m;
    for (int r = 0; r < 9; r++) {
        m.m[r / 3][r % 3] = (float)a[i][r];
    }
    return m;
}

static void assert_mat_near(Mat3f m, const double *ref, double tol)
{
    for (int r = 0; r < 9; r++) {
        ck_near(m.m[r / 3][r % 3], ref[r], tol);
    }
}

/* q and -q are the same rotation. */
static void assert_quat_near_sign(Quatf q, const double *ref, double tol)
{
    double dot = 0.0;
    for (int k = 0; k < 4; k++) {
        dot += q.q[k] * ref[k];
    }
    double s = dot < 0 ? -1.0 : 1.0;
    for (int k = 0; k < 4; k++) {
        ck_near(s * q.q[k], ref[k], tol);
    }
}

START_TEST(test_dcm_convention_90deg_yaw)
{
    /* Body rotated +90 deg about z of O: x_B = y_O, so O's x axis has components (0,-1,0) in B. */
    Quatf q = q_from_axis_angle(v3_make(0, 0, 1), 0.5f * ADCS_PI_F);
    Mat3f d = q_to_dcm(q);
    Vec3f xo_in_b = m3_mulv(d, v3_make(1, 0, 0));
    ck_near(xo_in_b.v[0], 0.0, 1e-6);
    ck_near(xo_in_b.v[1], -1.0, 1e-6);
    ck_near(xo_in_b.v[2], 0.0, 1e-6);
    Vec3f yo_in_b = m3_mulv(d, v3_make(0, 1, 0));
    ck_near(yo_in_b.v[0], 1.0, 1e-6);
    /* Same 90 deg case through the papers' Euler angle beta (about z). */
    EulerYzxf e = {0.0f, 0.5f * ADCS_PI_F, 0.0f};
    Mat3f de = euler_yzx_to_dcm(e);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            ck_near(de.m[i][j], d.m[i][j], 1e-6);
        }
    }
}
END_TEST

START_TEST(test_quat_to_dcm_golden)
{
    for (int i = 0; i < GOLDEN_N; i++) {
        assert_mat_near(q_to_dcm(quat_at(golden_quat, i)), golden_quat_dcm_bo[i], 2e-6);
    }
}
END_TEST

START_TEST(test_dcm_to_quat_golden)
{
    for (int i = 0; i < GOLDEN_N; i++) {
        Quatf q;
        ck_assert_int_eq(q_from_dcm(mat_at(golden_quat_dcm_bo, i), &q), ADCS_OK);
        assert_quat_near_sign(q, golden_quat[i], 3e-6);
        ck_assert(q.q[0] >= 0.0f);
    }
}
END_TEST

START_TEST(test_quat_product_golden)
{
    for (int i = 0; i < GOLDEN_N; i++) {
        Quatf p = q_mul(quat_at(golden_quat, i), quat_at(golden_quat_b, i));
        assert_quat_near_sign(p, golden_quat_prod[i], 2e-6);
    }
}
END_TEST

START_TEST(test_quat_composition_matches_dcm)
{
    /* q_CA = q_BA (x) q_CB  <=>  dcm_CA = dcm_CB dcm_BA */
    for (int i = 0; i < GOLDEN_N; i++) {
        Quatf q_ba = quat_at(golden_quat, i), q_cb = quat_at(golden_quat_b, i);
        Mat3f want = m3_mul(q_to_dcm(q_cb), q_to_dcm(q_ba));
        Mat3f got = q_to_dcm(q_mul(q_ba, q_cb));
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 3; c++) {
                ck_near(got.m[r][c], want.m[r][c], 3e-6);
            }
        }
    }
}
END_TEST

START_TEST(test_euler_yzx_golden)
{
    for (int i = 0; i < GOLDEN_N; i++) {
        EulerYzxf e = {(float)golden_euler[i][0], (float)golden_euler[i][1], (float)golden_euler[i][2]};
        assert_mat_near(euler_yzx_to_dcm(e), golden_euler_dcm_bo[i], 2e-6);
        EulerYzxf back;
        ck_assert_int_eq(dcm_to_euler_yzx(mat_at(golden_euler_dcm_bo, i), &back), ADCS_OK);
        ck_near(back.alpha, golden_euler[i][0], 2e-5);
        ck_near(back.beta, golden_euler[i][1], 2e-5);
        ck_near(back.gamma, golden_euler[i][2], 2e-5);
    }
}
END_TEST

START_TEST(test_euler_kinematics_vs_numeric_dcm)
{
    /* Kinematics (5): for Euler rates from (5), the DCM's numerical derivative must satisfy
     * d(dcm_BO)/dt = -[omega x] dcm_BO, i.e. omega = vee(-D' D^T). */
    for (int i = 0; i < 16; i++) {
        EulerYzxf e = {(float)golden_euler[i][0], 0.8f * (float)golden_euler[i][1],
                       (float)golden_euler[i][2]};
        Vec3f w = v3_make((float)golden_va[i][0] * 0.01f, (float)golden_va[i][1] * 0.01f,
                          (float)golden_va[i][2] * 0.01f);
        EulerYzxf r;
        ck_assert_int_eq(euler_yzx_rates(e, w, &r), ADCS_OK);
        const float h = 1e-3f;
        EulerYzxf ep = {e.alpha + h * r.alpha, e.beta + h * r.beta, e.gamma + h * r.gamma};
        EulerYzxf em = {e.alpha - h * r.alpha, e.beta - h * r.beta, e.gamma - h * r.gamma};
        Mat3f dp = euler_yzx_to_dcm(ep), dm = euler_yzx_to_dcm(em), d0 = euler_yzx_to_dcm(e);
        Mat3f ddot = m3_scale(m3_add(dp, m3_scale(dm, -1.0f)), 1.0f / (2.0f * h));
        Vec3f w_num = m3_vee(m3_scale(m3_mul(ddot, m3_transpose(d0)), -1.0f));
        double tol = 2e-3 * (1.0 + v3_norm(w));
        for (int k = 0; k < 3; k++) {
            ck_near(w_num.v[k], w.v[k], tol);
        }
    }
}
END_TEST

START_TEST(test_euler_rates_singular)
{
    EulerYzxf e = {0.1f, 0.5f * ADCS_PI_F, 0.2f}, r;
    ck_assert_int_eq(euler_yzx_rates(e, v3_make(0.1f, 0.2f, 0.3f), &r), ADCS_E_SINGULAR);
    ck_assert(r.alpha == 0.0f && r.beta == 0.0f && r.gamma == 0.0f);
}
END_TEST

START_TEST(test_cross_det_inverse_golden)
{
    for (int i = 0; i < GOLDEN_N; i++) {
        Vec3f a = v3_make((float)golden_va[i][0], (float)golden_va[i][1], (float)golden_va[i][2]);
        Vec3f b = v3_make((float)golden_vb[i][0], (float)golden_vb[i][1], (float)golden_vb[i][2]);
        Vec3f c = v3_cross(a, b);
        Vec3f cs = m3_mulv(m3_skew(a), b);
        for (int k = 0; k < 3; k++) {
            ck_near(c.v[k], golden_cross[i][k], 1e-4 * (1 + fabs(golden_cross[i][k])));
            ck_near(cs.v[k], golden_cross[i][k], 1e-4 * (1 + fabs(golden_cross[i][k])));
        }
        Vec3f back = m3_vee(m3_skew(a));
        for (int k = 0; k < 3; k++) {
            ck_near(back.v[k], a.v[k], 1e-6);
        }
        Mat3f m = mat_at(golden_mat, i);
        ck_near(m3_det(m), golden_det[i][0], 1e-4 * (1 + fabs(golden_det[i][0])));
        Mat3f inv;
        ck_assert_int_eq(m3_inverse(m, &inv), ADCS_OK);
        for (int r = 0; r < 9; r++) {
            ck_near(inv.m[r / 3][r % 3], golden_inv[i][r], 1e-3 * (1 + fabs(golden_inv[i][r])));
        }
    }
}
END_TEST

START_TEST(test_normalize_rejects_bad_input)
{
    Vec3f out;
    ck_assert_int_eq(v3_normalize(v3_zero(), &out), ADCS_E_ZERO);
    ck_assert(out.v[0] == 0.0f && out.v[1] == 0.0f && out.v[2] == 0.0f);
    ck_assert_int_eq(v3_normalize(v3_make(NAN, 1, 0), &out), ADCS_E_NONFINITE);
    ck_assert_int_eq(v3_normalize(v3_make(INFINITY, 1, 0), &out), ADCS_E_NONFINITE);
    ck_assert_int_eq(v3_normalize(v3_make(3, 0, 4), &out), ADCS_OK);
    ck_near(out.v[0], 0.6, 1e-7);
    ck_near(out.v[2], 0.8, 1e-7);
    Quatf q, zero = {{0, 0, 0, 0}}, nan = {{NAN, 0, 0, 0}}, big = {{0, 3, 0, 4}};
    ck_assert_int_eq(q_normalize(zero, &q), ADCS_E_ZERO);
    ck_assert(q.q[0] == 1.0f);
    ck_assert_int_eq(q_normalize(nan, &q), ADCS_E_NONFINITE);
    ck_assert(q.q[0] == 1.0f);
    ck_assert_int_eq(q_normalize(big, &q), ADCS_OK);
    ck_near(q.q[1], 0.6, 1e-7);
    Mat3f inv, sing = {{{1, 2, 3}, {2, 4, 6}, {0, 0, 1}}};
    ck_assert_int_eq(m3_inverse(sing, &inv), ADCS_E_SINGULAR);
    Mat3f bad = m3_identity();
    bad.m[1][1] = NAN;
    ck_assert_int_eq(m3_inverse(bad, &inv), ADCS_E_NONFINITE);
    ck_assert(adcs_clampf(NAN, -1.0f, 1.0f) == -1.0f);
    ck_assert(adcs_clampf(5.0f, -1.0f, 1.0f) == 1.0f);
}
END_TEST

START_TEST(test_quat_kinematics_constant_rate)
{
    /* Constant body rate about a fixed axis: q(t) = q0 (x) [cos(wt/2), e sin(wt/2)]. */
    Vec3f e = v3_make(0.6f, 0.0f, 0.8f);
    float w = 0.3f, dt = 0.01f;
    Quatf q = q_identity();
    for (int i = 0; i < 1000; i++) { /* RK4 */
        Vec3f om = v3_scale(e, w);
        Quatf k1 = q_derivative(q, om), t;
        for (int j = 0; j < 4; j++) t.q[j] = q.q[j] + 0.5f * dt * k1.q[j];
        Quatf k2 = q_derivative(t, om);
        for (int j = 0; j < 4; j++) t.q[j] = q.q[j] + 0.5f * dt * k2.q[j];
        Quatf k3 = q_derivative(t, om);
        for (int j = 0; j < 4; j++) t.q[j] = q.q[j] + dt * k3.q[j];
        Quatf k4 = q_derivative(t, om);
        for (int j = 0; j < 4; j++) q.q[j] += dt / 6.0f * (k1.q[j] + 2 * k2.q[j] + 2 * k3.q[j] + k4.q[j]);
    }
    Quatf want = q_from_axis_angle(e, w * 10.0f);
    for (int j = 0; j < 4; j++) {
        ck_near(q.q[j], want.q[j], 1e-4);
    }
    ck_near(q_angle(want), 3.0, 1e-5);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("math");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_dcm_convention_90deg_yaw);
    tcase_add_test(tc, test_quat_to_dcm_golden);
    tcase_add_test(tc, test_dcm_to_quat_golden);
    tcase_add_test(tc, test_quat_product_golden);
    tcase_add_test(tc, test_quat_composition_matches_dcm);
    tcase_add_test(tc, test_euler_yzx_golden);
    tcase_add_test(tc, test_euler_kinematics_vs_numeric_dcm);
    tcase_add_test(tc, test_euler_rates_singular);
    tcase_add_test(tc, test_cross_det_inverse_golden);
    tcase_add_test(tc, test_normalize_rejects_bad_input);
    tcase_add_test(tc, test_quat_kinematics_constant_rate);
    suite_add_tcase(s, tc);
    return s;
}
