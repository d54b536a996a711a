/* Check suite for sim/sil/sil_cycle: the run loop's cycle arithmetic against hand-counted
 * plans and steps, the trapezoid mean against the analytic mean of a linear current, and the
 * CSV row means against hand sums. */
#include <check.h>
#include <math.h>

#include "sil/sil_cycle.h"
#include "test_util.h"

START_TEST(test_cycle_plan)
{
    SilCyclePlan p = {-7, -7, -7};
    /* default.scn: 0.1 s cycles of 10 steps of 0.01 s, 22920.5 s */
    ck_assert_int_eq(sil_cycle_plan(0.1, 0.01, 22920.5, &p), 0);
    ck_assert_int_eq(p.n_sub, 10);
    ck_assert_int_eq(p.n_cycles, 229205);
    ck_assert_int_eq(p.period_us, 100000);
    ck_assert_int_eq(sil_cycle_plan(0.25, 0.25, 0.25, &p), 0); /* one step, one cycle */
    ck_assert_int_eq(p.n_sub, 1);
    ck_assert_int_eq(p.n_cycles, 1);
    ck_assert_int_eq(p.period_us, 250000);
    SilCyclePlan q = {-7, -7, -7};
    ck_assert_int_eq(sil_cycle_plan(0.1, 0.03, 100.0, &q), -1); /* 3.33 steps */
    ck_assert_int_eq(sil_cycle_plan(0.01, 0.1, 100.0, &q), -1); /* a tenth of a step */
    ck_assert_int_eq(sil_cycle_plan(0.1, 0.01, 0.04, &q), -1);  /* under one cycle */
    ck_assert_int_eq(q.n_sub, -7);                              /* untouched */
}
END_TEST

START_TEST(test_coil_steps_on)
{
    /* on-time 0.05 s in 0.01 s steps: steps 0..4 start before it ends */
    int n = 0;
    for (long i = 0; i < 10; i++) n += sil_coil_step_on(i, 0.01, 0.05);
    ck_assert_int_eq(n, 5);
    ck_assert(sil_coil_step_on(4, 0.01, 0.05));
    ck_assert(!sil_coil_step_on(5, 0.01, 0.05));
    /* a float on-time a rounding short of 0.05 s still gives 5 steps, not 6 or 4 */
    n = 0;
    for (long i = 0; i < 10; i++) n += sil_coil_step_on(i, 0.01, (double)0.05f);
    ck_assert_int_eq(n, 5);
    ck_assert(!sil_coil_step_on(0, 0.01, 0.0)); /* off: no step */
    n = 0;
    for (long i = 0; i < 10; i++) n += sil_coil_step_on(i, 0.01, 0.1);
    ck_assert_int_eq(n, 10);
}
END_TEST

START_TEST(test_coil_mean_trapezoid)
{
    /* i(t) = a + b t over 8 steps: the trapezoid is exact for a line, the mean is
     * a + b T / 2; a square law i = t^2 over [0, 1] in 4 steps: 11/32 (exact 1/3). */
    SilCoilMean cm;
    const double i0[3] = {0.1, -0.2, 0.0};
    const double b[3] = {0.8, 0.4, -1.0};
    sil_coil_mean_start(&cm, i0);
    for (int k = 1; k <= 8; k++) {
        double i[3];
        for (int j = 0; j < 3; j++) i[j] = i0[j] + b[j] * 0.125 * k;
        sil_coil_mean_add(&cm, i);
    }
    for (int j = 0; j < 3; j++) ck_near(sil_coil_mean_A(&cm, j), i0[j] + 0.5 * b[j], 1e-15);
    const double zero[3] = {0.0, 0.0, 0.0};
    sil_coil_mean_start(&cm, zero);
    for (int k = 1; k <= 4; k++) {
        double t = 0.25 * k, i[3] = {t * t, 0.0, 0.0};
        sil_coil_mean_add(&cm, i);
    }
    ck_near(sil_coil_mean_A(&cm, 0), 11.0 / 32.0, 1e-15);
    /* coils off all cycle: 0, not a division by zero */
    sil_coil_mean_start(&cm, i0);
    ck_near(sil_coil_mean_A(&cm, 1), 0.0, 0.0);
}
END_TEST

START_TEST(test_row_means)
{
    SilRowMeans r = {{0}, {0}, {0}, {0}, 0};
    for (int k = 1; k <= 4; k++) { /* 1 2 3 4: mean 2.5 */
        float m[3] = {(float)k, -(float)k, 0.5f}, pwm[3] = {0.25f * (float)k, 0.0f, 1.0f},
              u[3] = {24.0f, -(float)(2 * k), 0.0f};
        double i[3] = {0.1 * k, 0.0, -0.3};
        sil_row_add(&r, m, pwm, u, i);
    }
    float m[3], pwm[3], u[3];
    double i[3];
    sil_row_take(&r, m, pwm, u, i);
    ck_near(m[0], 2.5, 0.0);
    ck_near(m[1], -2.5, 0.0);
    ck_near(m[2], 0.5, 0.0);
    ck_near(pwm[0], 0.625, 0.0);
    ck_near(pwm[2], 1.0, 0.0);
    ck_near(u[0], 24.0, 0.0);
    ck_near(u[1], -5.0, 0.0);
    ck_near(i[0], 0.25, 1e-15);
    ck_near(i[2], -0.3, 1e-15);
    ck_assert_int_eq(r.n, 0); /* started over */
    const float one[3] = {1.0f, 1.0f, 1.0f};
    const double two[3] = {2.0, 2.0, 2.0};
    sil_row_add(&r, one, one, one, two);
    sil_row_take(&r, m, pwm, u, i);
    ck_near(m[0], 1.0, 0.0);
    ck_near(i[1], 2.0, 0.0);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sil_cycle");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_cycle_plan);
    tcase_add_test(tc, test_coil_steps_on);
    tcase_add_test(tc, test_coil_mean_trapezoid);
    tcase_add_test(tc, test_row_means);
    suite_add_tcase(s, tc);
    return s;
}
