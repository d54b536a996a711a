/* Check suite for firmware/core/control/unload: the torque L x B = -k dh_perp, and a
 * momentum-exchange integration (wheels absorb the magnetic torque while attitude is held)
 * against the analytic decay of dh_perp in a fixed field and |dh| decrease in a turning one. */
#include <check.h>
#include <math.h>

#include "core/control/unload.h"
#include "test_util.h"

static UnloadParams params(void)
{
    UnloadParams p = {0.01f, 1.0e6f, v3_make(0.0f, 0.0f, 0.5f), 0.0f};
    return p;
}

START_TEST(test_torque_is_minus_k_dh_perp)
{
    UnloadParams p = params();
    UnloadState s = {0};
    unload_reset(&s);
    Vec3f h = v3_make(0.3f, -0.2f, 0.9f), B = v3_make(2e-5f, 1e-5f, -3e-5f), m;
    bool sat;
    ck_assert_int_eq(unload_update(&s, &p, h, B, &m, &sat), ADCS_OK);
    Vec3f dh = v3_sub(h, p.h_target_B), bu;
    v3_normalize(B, &bu);
    Vec3f perp = v3_sub(dh, v3_scale(bu, v3_dot(bu, dh)));
    Vec3f T = v3_cross(m, B);
    for (int i = 0; i < 3; i++) {
        ck_near(T.v[i], -p.k * perp.v[i], 1e-4 * p.k * v3_norm(perp));
    }
    ck_assert(v3_dot(T, dh) < 0.0f);
}
END_TEST

START_TEST(test_fixed_field_exponential_decay)
{
    UnloadParams p = params();
    UnloadState s = {0};
    unload_reset(&s);
    const double B[3] = {0.0, 0.0, 3e-5}, dt = 0.5;
    double h[3] = {1.0, -0.5, 0.8}; /* dh = (1, -0.5, 0.3); the z part is along B */
    for (int k = 0; k < 400; k++) {
        Vec3f m;
        bool sat;
        Vec3f hb = v3_make((float)h[0], (float)h[1], (float)h[2]);
        ck_assert_int_eq(unload_update(&s, &p, hb, v3_make(0, 0, (float)B[2]), &m, &sat), ADCS_OK);
        /* torque m x B on the body; attitude held => wheels take it: dh/dt = m x B */
        double T[3] = {m.v[1] * B[2] - m.v[2] * B[1], m.v[2] * B[0] - m.v[0] * B[2], m.v[0] * B[1] - m.v[1] * B[0]};
        for (int i = 0; i < 3; i++) {
            h[i] += dt * T[i];
        }
    }
    double f = pow(1.0 - 0.01 * dt, 400); /* explicit Euler of exp(-k t), t = 200 s */
    ck_near(h[0], 1.0 * f, 1e-5);
    ck_near(h[1], -0.5 * f, 1e-5);
    ck_near(h[2], 0.8, 1e-7); /* along B: cannot be unloaded now */
    ck_near(f, exp(-2.0), 0.01);
}
END_TEST

START_TEST(test_turning_field_unloads_all_axes)
{
    UnloadParams p = params();
    p.m_max = 7.0f;
    UnloadState s = {0};
    unload_reset(&s);
    double h[3] = {2.0, -1.0, 1.5}, prev = 1e9;
    for (int k = 0; k < 30000; k++) {
        double u = 2.0 * 1.0965e-3 * k; /* field turning at twice the orbit rate */
        double B[3] = {3e-5 * cos(u), 1.5e-5 * sin(u), 1e-5};
        Vec3f m;
        bool sat;
        unload_update(&s, &p, v3_make((float)h[0], (float)h[1], (float)h[2]),
                      v3_make((float)B[0], (float)B[1], (float)B[2]), &m, &sat);
        double T[3] = {m.v[1] * B[2] - m.v[2] * B[1], m.v[2] * B[0] - m.v[0] * B[2], m.v[0] * B[1] - m.v[1] * B[0]};
        for (int i = 0; i < 3; i++) {
            h[i] += T[i];
        }
        double dh = sqrt(h[0] * h[0] + h[1] * h[1] + (h[2] - 0.5) * (h[2] - 0.5));
        ck_assert_msg(dh <= prev + 1e-6, "|dh| grew at step %d: %g > %g", k, dh, prev);
        prev = dh;
    }
    ck_assert_msg(prev < 0.05 * sqrt(4.0 + 1.0 + 1.0), "|dh| = %g", prev);
}
END_TEST

START_TEST(test_guards)
{
    UnloadParams p = params();
    UnloadState s = {0};
    Vec3f m;
    bool sat;
    ck_assert_int_eq(unload_update(&s, &p, v3_make(1, 0, 0), v3_make(1e-9f, 0, 0), &m, &sat), ADCS_E_ZERO);
    ck_near(v3_norm(m), 0.0, 0.0);
    ck_assert_int_eq(unload_update(&s, &p, v3_make(NAN, 0, 0), v3_make(3e-5f, 0, 0), &m, &sat), ADCS_E_NONFINITE);
    p.m_max = 1.0f;
    ck_assert_int_eq(unload_update(&s, &p, v3_make(0, 100.0f, 0), v3_make(3e-5f, 0, 0), &m, &sat), ADCS_OK);
    ck_assert(sat);
    ck_near(fabs(m.v[2]), 1.0, 1e-6);
    p.h_deadband = 1000.0f;
    ck_assert_int_eq(unload_update(&s, &p, v3_make(0, 100.0f, 0), v3_make(3e-5f, 0, 0), &m, &sat), ADCS_OK);
    ck_near(v3_norm(m), 0.0, 0.0);
    p.k = -1.0f;
    ck_assert_int_eq(unload_params_check(&p), ADCS_E_PARAM);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("unload");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_torque_is_minus_k_dh_perp);
    tcase_add_test(tc, test_fixed_field_exponential_decay);
    tcase_add_test(tc, test_turning_field_unloads_all_axes);
    tcase_add_test(tc, test_guards);
    suite_add_tcase(s, tc);
    return s;
}
