/* Check suite for sim/sil/sil_fmt: the CSV's printf-free formatting against glibc's printf
 * (the oracle) over special values, decimal boundaries, ties and a million random doubles of
 * every magnitude. */
#include <check.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sil/sil_fmt.h"

static uint64_t g_s = 0x9E3779B97F4A7C15ull;
static uint64_t next_u64(void) /* splitmix64: the test's own stream */
{
    uint64_t z = (g_s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

/* Same text as printf, or (a decimal near-tie, the other neighbour) still a rounding of v:
 * within half a unit of the last digit, plus the scaling's 1e-16 relative. */
static int check_one(double v, int sig, int *mismatch)
{
    char ours[SIL_FMT_G_MAX], ref[64];
    int n = sil_fmt_g(ours, v, sig);
    snprintf(ref, sizeof ref, "%.*g", sig, v);
    ck_assert_int_eq(n, (int)strlen(ours));
    ck_assert_int_lt(n, SIL_FMT_G_MAX);
    if (strcmp(ours, ref) == 0) return 1;
    (*mismatch)++;
    double a = strtod(ours, NULL), b = strtod(ref, NULL);
    double unit = pow(10.0, floor(log10(fabs(b))) - (sig - 1));
    if (!(fabs(a - v) <= 0.5 * unit + 1e-15 * fabs(v)) || !(fabs(a - b) <= 1.001 * unit)) {
        fprintf(stderr, "sil_fmt_g(%.17g, %d) = %s, printf: %s\n", v, sig, ours, ref);
        return 0;
    }
    return 1;
}

START_TEST(test_special_values)
{
    static const double v[] = {0.0, 1.0, -1.0, 0.5, 2.5, 3.5, 1e-4, 9.99999999e-5, 1e-5,
                               123456789.0, 1234567890.0, 999999999.5, 9.9999999996,
                               0.00012345678949, 1e22, 1e23, 1e-22, 1e-300, 1.7976931348623157e308,
                               4.9406564584124654e-324, 2.2250738585072014e-308, 100.0,
                               0.1, 0.2, 0.3, 1.0 / 3.0, 6.123233995736766e-17, 299792458.0};
    static const int sig[] = {1, 3, 6, 7, 9, 12, 15};
    int mis = 0;
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        for (size_t j = 0; j < sizeof sig / sizeof sig[0]; j++) {
            ck_assert(check_one(v[i], sig[j], &mis));
            ck_assert(check_one(-v[i], sig[j], &mis));
        }
    ck_assert_int_eq(mis, 0); /* none of these is a near-tie: exact agreement */
    char b[SIL_FMT_G_MAX];
    sil_fmt_g(b, -0.0, 9);
    ck_assert_str_eq(b, "-0");
    sil_fmt_g(b, NAN, 9);
    ck_assert_str_eq(b, "nan");
    sil_fmt_g(b, -NAN, 9);
    ck_assert_str_eq(b, "-nan");
    sil_fmt_g(b, INFINITY, 7);
    ck_assert_str_eq(b, "inf");
    sil_fmt_g(b, -INFINITY, 7);
    ck_assert_str_eq(b, "-inf");
    sil_fmt_g(b, 2.5, 1); /* exact tie: to even, as printf */
    ck_assert_str_eq(b, "2");
}
END_TEST

START_TEST(test_random_doubles_every_magnitude)
{
    int mis = 0, n = 0;
    for (int i = 0; i < 300000; i++) {
        uint64_t bits = next_u64();
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isnan(v) || isinf(v)) continue;
        for (int sig = 7; sig <= 12; sig += (sig == 7 ? 2 : 3)) {
            ck_assert(check_one(v, sig, &mis));
            n++;
        }
    }
    fprintf(stderr, "sil_fmt: %d of %d random doubles differ from printf in the last digit\n",
            mis, n);
    ck_assert_int_le(mis, n / 10000); /* near-ties only */
}
END_TEST

START_TEST(test_random_signal_range)
{
    /* What the CSV holds: 1e-12 .. 1e6 in magnitude, and floats widened to double. */
    int mis = 0, n = 0;
    for (int i = 0; i < 300000; i++) {
        double u = (double)(next_u64() >> 11) * 0x1.0p-53;
        double v = pow(10.0, -12.0 + 18.0 * u) * ((next_u64() & 1) ? -1.0 : 1.0);
        ck_assert(check_one(v, 9, &mis));
        ck_assert(check_one((double)(float)v, 7, &mis));
        ck_assert(check_one(v, 12, &mis));
        n += 3;
    }
    fprintf(stderr, "sil_fmt: %d of %d signal-range values differ from printf in the last "
            "digit\n", mis, n);
    ck_assert_int_le(mis, n / 10000);
}
END_TEST

START_TEST(test_seconds_and_ints)
{
    char ours[40], ref[64];
    static const int64_t us[] = {0, 1, 999999, 1000000, 22920500000, -1, -1500000,
                                 4503599627370495};
    for (size_t i = 0; i < sizeof us / sizeof us[0]; i++) {
        sil_fmt_us_as_s(ours, us[i]);
        snprintf(ref, sizeof ref, "%.6f", 1e-6 * (double)us[i]);
        ck_assert_str_eq(ours, ref);
    }
    for (int i = 0; i < 100000; i++) {
        int64_t t = (int64_t)(next_u64() >> 24) - ((int64_t)1 << 39);
        sil_fmt_us_as_s(ours, t);
        snprintf(ref, sizeof ref, "%.6f", 1e-6 * (double)t);
        ck_assert_str_eq(ours, ref);
        long k = (long)(int32_t)next_u64();
        sil_fmt_int(ours, k);
        snprintf(ref, sizeof ref, "%ld", k);
        ck_assert_str_eq(ours, ref);
    }
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sil_fmt");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_special_values);
    tcase_add_test(tc, test_random_doubles_every_magnitude);
    tcase_add_test(tc, test_random_signal_range);
    tcase_add_test(tc, test_seconds_and_ints);
    suite_add_tcase(s, tc);
    return s;
}
