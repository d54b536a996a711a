/* Check suite for sim/plant/rng: known answers (independent Python reference), reproducibility,
 * distribution tests with analytic thresholds, independence of streams. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "golden_rng.h"
#include "plant/rng.h"
#include "test_util.h"

#define N_DRAWS 200000

START_TEST(test_known_answers)
{
    Rng r;
    memset(&r, 0, sizeof r);
    r.s[0] = 1;
    r.s[1] = 2;
    r.s[2] = 3;
    r.s[3] = 4;
    for (int i = 0; i < 8; i++) {
        ck_assert_uint_eq(rng_next_u64(&r), golden_xoshiro_1234[i]);
    }
    rng_seed(&r, 42, 1);
    for (int i = 0; i < 8; i++) {
        ck_assert_uint_eq(rng_next_u64(&r), golden_rng_42_1[i]);
    }
    rng_seed(&r, 0, 0);
    for (int i = 0; i < 8; i++) {
        ck_assert_uint_eq(rng_next_u64(&r), golden_rng_0_0[i]);
    }
}
END_TEST

START_TEST(test_reproducible_and_distinct)
{
    Rng a, b, c, d;
    rng_seed(&a, 7, 3);
    rng_seed(&b, 7, 3);
    rng_seed(&c, 8, 3);
    rng_seed(&d, 7, 4);
    int same_c = 0, same_d = 0;
    for (int i = 0; i < 1000; i++) {
        double ga = rng_gauss(&a), gb = rng_gauss(&b);
        ck_assert(memcmp(&ga, &gb, sizeof ga) == 0);
        same_c += rng_gauss(&c) == ga;
        same_d += rng_gauss(&d) == ga;
    }
    ck_assert_int_eq(same_c, 0);
    ck_assert_int_eq(same_d, 0);
}
END_TEST

START_TEST(test_uniform_moments_and_chi2)
{
    Rng r;
    rng_seed(&r, 12345, 1);
    enum { BINS = 100 };
    long hist[BINS] = {0};
    double s1 = 0.0, s2 = 0.0;
    for (int i = 0; i < N_DRAWS; i++) {
        double u = rng_uniform(&r);
        ck_assert(u >= 0.0 && u < 1.0);
        s1 += u;
        s2 += u * u;
        hist[(int)(u * BINS)]++;
    }
    double mean = s1 / N_DRAWS, var = s2 / N_DRAWS - mean * mean;
    /* 5 sigma of the sample mean / variance of U(0,1): sd(mean) = sqrt(1/12/N),
     * sd(var) = sqrt((1/80 - 1/144)/N). */
    ck_near(mean, 0.5, 5.0 * sqrt(1.0 / 12.0 / N_DRAWS));
    ck_near(var, 1.0 / 12.0, 5.0 * sqrt((1.0 / 80.0 - 1.0 / 144.0) / N_DRAWS));
    double e = (double)N_DRAWS / BINS, chi2 = 0.0;
    for (int k = 0; k < BINS; k++) {
        chi2 += (hist[k] - e) * (hist[k] - e) / e;
    }
    /* chi2 with 99 dof: mean 99, sd 14.07; 99 + 5 sd = 169 (p ~ 1e-4 upper tail ~ 150). */
    ck_assert_msg(chi2 < 169.0, "chi2 = %g", chi2);
    ck_assert_msg(chi2 > 50.0, "chi2 = %g suspiciously small (too regular)", chi2);
}
END_TEST

static int cmp_d(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

START_TEST(test_gauss_moments_and_ks)
{
    Rng r;
    rng_seed(&r, 99, 2);
    double *x = malloc(sizeof(double) * N_DRAWS);
    ck_assert_ptr_nonnull(x);
    double s1 = 0, s2 = 0, s4 = 0;
    for (int i = 0; i < N_DRAWS; i++) {
        x[i] = rng_gauss(&r);
        s1 += x[i];
        s2 += x[i] * x[i];
        s4 += x[i] * x[i] * x[i] * x[i];
    }
    double n = N_DRAWS;
    ck_near(s1 / n, 0.0, 5.0 / sqrt(n));
    ck_near(s2 / n, 1.0, 5.0 * sqrt(2.0 / n));
    ck_near(s4 / n, 3.0, 5.0 * sqrt(96.0 / n)); /* var(x^4) = 105 - 9 = 96 */
    qsort(x, N_DRAWS, sizeof(double), cmp_d);
    double dmax = 0.0;
    for (int i = 0; i < N_DRAWS; i++) {
        double f = 0.5 * erfc(-x[i] / sqrt(2.0));
        double d1 = fabs(f - (double)i / n), d2 = fabs((double)(i + 1) / n - f);
        dmax = fmax(dmax, fmax(d1, d2));
    }
    free(x);
    /* Kolmogorov: P(sqrt(n) D > 1.95) = 0.001. */
    ck_assert_msg(sqrt(n) * dmax < 1.95, "KS sqrt(n) D = %g", sqrt(n) * dmax);
}
END_TEST

START_TEST(test_stream_independence)
{
    /* Neighbouring seeds and neighbouring stream ids must not be correlated. */
    const uint64_t pairs[3][4] = {{1, 1, 1, 2}, {1, 1, 2, 1}, {0, 5, 0, 6}};
    for (int p = 0; p < 3; p++) {
        Rng a, b;
        rng_seed(&a, pairs[p][0], pairs[p][1]);
        rng_seed(&b, pairs[p][2], pairs[p][3]);
        double sab = 0, saa = 0, sbb = 0, slag = 0, prev = 0;
        for (int i = 0; i < N_DRAWS; i++) {
            double x = rng_gauss(&a), y = rng_gauss(&b);
            sab += x * y;
            saa += x * x;
            sbb += y * y;
            slag += x * prev; /* lag-1 autocorrelation of one stream */
            prev = x;
        }
        double r = sab / sqrt(saa * sbb), rl = slag / saa;
        ck_assert_msg(fabs(r) < 5.0 / sqrt((double)N_DRAWS), "pair %d: corr %g", p, r);
        ck_assert_msg(fabs(rl) < 5.0 / sqrt((double)N_DRAWS), "pair %d: lag-1 %g", p, rl);
    }
}
END_TEST

START_TEST(test_gauss3_scales)
{
    Rng r;
    rng_seed(&r, 3, 3);
    double s2 = 0.0;
    for (int i = 0; i < N_DRAWS / 3; i++) {
        double v[3];
        rng_gauss3(&r, 2.5e-7, v);
        s2 += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    }
    double sd = sqrt(s2 / (3.0 * (N_DRAWS / 3)));
    ck_near(sd / 2.5e-7, 1.0, 0.01);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_rng");
    TCase *tc = tcase_create("rng");
    tcase_add_test(tc, test_known_answers);
    tcase_add_test(tc, test_reproducible_and_distinct);
    tcase_add_test(tc, test_uniform_moments_and_chi2);
    tcase_add_test(tc, test_gauss_moments_and_ks);
    tcase_add_test(tc, test_stream_independence);
    tcase_add_test(tc, test_gauss3_scales);
    suite_add_tcase(s, tc);
    return s;
}
