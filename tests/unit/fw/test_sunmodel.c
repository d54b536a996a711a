/* Check suite for firmware/core/estimation/est_sun: float low-precision ephemeris against
 * the double oracle (tools/golden/gen_est_orbit.py) over 2000-2035, known solstice and
 * equinox directions, and the cylindrical shadow by geometry. */
#include <check.h>
#include <math.h>
#include <stdio.h>

#include "core/estimation/est_orbit.h"
#include "core/estimation/est_sun.h"
#include "golden_est_orbit.h"
#include "test_util.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

START_TEST(test_sun_vs_double_oracle)
{
    double worst = 0.0;
    for (int i = 0; i < GOLDEN_SUN_N; i++) {
        Vec3f s = est_sun_dir_N(golden_sun_t_us[i]);
        ck_near(v3_norm(s), 1.0, 1e-6);
        const double *g = golden_sun_N[i];
        double a[3] = {s.v[0], s.v[1], s.v[2]};
        double c[3] = {a[1] * g[2] - a[2] * g[1], a[2] * g[0] - a[0] * g[2], a[0] * g[1] - a[1] * g[0]};
        double dot = a[0] * g[0] + a[1] * g[1] + a[2] * g[2];
        /* atan2 of |a x b| and a.b: acos near 1 would read float rounding as 0.01 deg. */
        double ang = atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), dot) * RAD2DEG;
        worst = ang > worst ? ang : worst;
    }
    printf("sun direction, float vs double oracle 2000-2035: worst %.5f deg\n", worst);
    fflush(stdout);
    /* The formula itself is good to ~0.01 deg; float must not add more than a fraction. */
    ck_assert_double_lt(worst, 0.001);
}
END_TEST

START_TEST(test_sun_seasons)
{
    /* 2026-06-21 08:25 UTC (June solstice): declination +23.44 deg.
     * 2026-03-20 14:46 UTC (March equinox): declination 0, right ascension 0. */
    int64_t jun = (9667LL * 86400LL + 20LL * 3600LL + 25LL * 60LL) * 1000000LL; /* from J2000 12:00 */
    Vec3f s = est_sun_dir_N(jun);
    ck_near(asin((double)s.v[2]) * RAD2DEG, 23.44, 0.02);
    int64_t mar = (9575LL * 86400LL + 2LL * 3600LL + 46LL * 60LL) * 1000000LL;
    s = est_sun_dir_N(mar);
    ck_near(asin((double)s.v[2]) * RAD2DEG, 0.0, 0.02);
    ck_near(atan2((double)s.v[1], (double)s.v[0]) * RAD2DEG, 0.0, 0.05);
}
END_TEST

START_TEST(test_eclipse_cylinder)
{
    Vec3f sun = v3_make(1, 0, 0);
    float r = 6921e3f;
    ck_assert(!est_sun_eclipse(v3_make(r, 0, 0), sun));          /* sub-solar */
    ck_assert(est_sun_eclipse(v3_make(-r, 0, 0), sun));          /* anti-solar */
    ck_assert(!est_sun_eclipse(v3_make(0, r, 0), sun));          /* terminator, sunlit */
    /* Behind the Earth: shadow iff the distance from the shadow axis is below R_E. */
    ck_assert(est_sun_eclipse(v3_make(-2000e3f, 6370e3f, 0), sun));
    ck_assert(!est_sun_eclipse(v3_make(-2000e3f, 6372e3f, 0), sun));
    ck_assert(!est_sun_eclipse(v3_make(-2000e3f, 0, -6372e3f), sun));
    /* Along a circular orbit in the ecliptic plane the umbra spans 2 asin(R_E / r). */
    int in = 0, n = 36000;
    for (int k = 0; k < n; k++) {
        double u = 2.0 * 3.14159265358979323846 * k / n;
        in += est_sun_eclipse(v3_make((float)(r * cos(u)), (float)(r * sin(u)), 0), sun) ? 1 : 0;
    }
    double frac = (double)in / n, expect = 2.0 * asin(6371.0 / 6921.0) / (2.0 * 3.14159265358979323846);
    ck_near(frac, expect, 2.0 / n);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sunmodel");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_sun_vs_double_oracle);
    tcase_add_test(tc, test_sun_seasons);
    tcase_add_test(tc, test_eclipse_cylinder);
    suite_add_tcase(s, tc);
    return s;
}
