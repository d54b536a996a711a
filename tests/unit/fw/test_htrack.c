/* Wheel momentum tracking (core/control/htrack.h) against hand-worked cases: with the wheels
 * following the command exactly, the loop adds nothing; a constant friction torque is
 * rejected (the tracking error settles where k_h e balances it); the clamp bounds the
 * correction of a wheel that cannot follow. */
#include <check.h>
#include <math.h>

#include "core/control/htrack.h"

static const HtrackParams P = {0.5f, 0.5f, 0.1f};

START_TEST(test_perfect_wheels_get_the_law_command)
{
    HtrackState s;
    Vec3f h = v3_make(1.0f, -2.0f, 0.5f), hdot = v3_make(0.01f, 0.02f, -0.03f);
    htrack_reset(&s, h);
    for (int k = 0; k < 100; k++) {
        Vec3f cmd = htrack_update(&s, &P, h, hdot);
        for (int i = 0; i < 3; i++) ck_assert_float_eq_tol(cmd.v[i], hdot.v[i], 1e-6f);
        h = v3_add(h, v3_scale(cmd, P.dt_s)); /* the wheels do what they are told */
    }
}
END_TEST

START_TEST(test_friction_is_rejected)
{
    /* Wheels lose f of momentum rate to friction: h' = cmd - f.  In steady state the
     * tracking error e satisfies k_h e = f (the command must exceed the law's by f). */
    const float f = 0.004f;
    HtrackState s;
    Vec3f h = v3_zero(), hdot = v3_zero(), cmd = v3_zero();
    htrack_reset(&s, h);
    for (int k = 0; k < 2000; k++) {
        cmd = htrack_update(&s, &P, h, hdot);
        h.v[0] += (cmd.v[0] - f) * P.dt_s;
    }
    ck_assert_float_eq_tol(cmd.v[0], f, 1e-5f);      /* friction compensated */
    ck_assert_float_eq_tol(s.h_ref_B.v[0] - h.v[0], f / P.k_h, 1e-5f); /* e = f / k_h */
}
END_TEST

START_TEST(test_clamp_bounds_the_correction)
{
    HtrackState s;
    Vec3f stuck = v3_zero(), hdot = v3_make(0.1f, 0.0f, 0.0f), cmd = v3_zero();
    htrack_reset(&s, stuck);
    for (int k = 0; k < 500; k++) {
        cmd = htrack_update(&s, &P, stuck, hdot); /* a wheel that does not move */
    }
    ck_assert_float_eq_tol(cmd.v[0], hdot.v[0] + P.k_h * P.e_max, 1e-6f);
    ck_assert_float_le(s.h_ref_B.v[0], P.e_max + hdot.v[0] * P.dt_s + 1e-6f);
}
END_TEST

START_TEST(test_params_check)
{
    HtrackParams p = P;
    ck_assert_int_eq(htrack_params_check(&p), ADCS_OK);
    p.e_max = 0.0f;
    ck_assert_int_eq(htrack_params_check(&p), ADCS_E_PARAM);
    p = P;
    p.k_h = NAN;
    ck_assert_int_eq(htrack_params_check(&p), ADCS_E_PARAM);
    ck_assert_int_eq(htrack_params_check(NULL), ADCS_E_PARAM);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("htrack");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_perfect_wheels_get_the_law_command);
    tcase_add_test(tc, test_friction_is_rejected);
    tcase_add_test(tc, test_clamp_bounds_the_correction);
    tcase_add_test(tc, test_params_check);
    suite_add_tcase(s, tc);
    return s;
}
