/* The slew planner's shortest-acceleration constraint: with a 10 Hz zero-order hold the
 * paper's optimum (t1 = 0.16 s for the worked example) overshoots the rate limit, so the
 * firmware asks for t1 >= accel_min_s.  Truth: the plan's own reference, sampled densely,
 * and the analytic first-order motor (the rate in the acceleration segment is monotone). */
#include <check.h>
#include <math.h>

#include "core/slew/slew.h"
#include "fw_flown.h"
#include "test_util.h"

#define DEG (3.14159265358979323846 / 180.0)

static SlewPlan plan(float accel_min_s)
{
    SlewParams p = fw_flown_slew_params();
    p.accel_min_s = accel_min_s;
    ck_assert_int_eq(slew_params_check(&p), ADCS_OK);
    SlewPlan pl;
    ck_assert_int_eq(slew_plan(&p, (float)(100.0 * DEG), v3_make(-0.8f, 0.33f, 0.47f),
                               v3_make(20.0f, 0.0f, 0.0f), v3_make(50.0f, 70.0f, 90.0f), &pl),
                     ADCS_OK);
    return pl;
}

START_TEST(test_unconstrained_plan_accelerates_within_two_cycles)
{
    SlewPlan pl = plan(0.0f);
    ck_assert_msg(pl.t1 < 0.2f, "paper optimum t1 = %g s", (double)pl.t1);
}
END_TEST

START_TEST(test_accel_min_lengthens_t1_and_keeps_limits)
{
    SlewPlan fast = plan(0.0f), slow = plan(0.4f);
    ck_assert_msg(slow.t1 >= 0.4f, "t1 = %g s", (double)slow.t1);
    ck_assert(slow.frac < fast.frac);
    ck_assert(slow.flags & SLEW_PLAN_REDUCED_ACC);
    /* a gentler start costs little time: the coast at phi'_m dominates a 100 deg slew */
    ck_assert(slow.T > fast.T && slow.T < fast.T + 1.0f);
    float w_pk = 0.0f;
    for (int k = 0; k <= 2000; k++) {
        SlewRef r;
        slew_reference(&slow, slow.T * (float)k / 2000.0f, &r);
        w_pk = fmaxf(w_pk, r.phi_dot);
        for (int i = 0; i < 3; i++) {
            ck_assert(fabsf(r.u_ff_V.v[i]) <= 24.0f);
        }
    }
    ck_near(w_pk, 0.08, 1e-4);
}
END_TEST

START_TEST(test_negative_accel_min_rejected)
{
    SlewParams p = fw_flown_slew_params();
    p.accel_min_s = -1.0f;
    ck_assert_int_ne(slew_params_check(&p), ADCS_OK);
    p.accel_min_s = NAN;
    ck_assert_int_ne(slew_params_check(&p), ADCS_OK);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("slew_accel");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_unconstrained_plan_accelerates_within_two_cycles);
    tcase_add_test(tc, test_accel_min_lengthens_t1_and_keeps_limits);
    tcase_add_test(tc, test_negative_accel_min_rejected);
    suite_add_tcase(s, tc);
    return s;
}
