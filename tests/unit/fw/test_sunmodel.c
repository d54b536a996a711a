/* Check suite for firmware/core/estimation/est_sun: float low-precision ephemeris against
 * the double oracle (tools/adcs_harness/golden/gen_est_orbit.py) over 2000-2035 in its equinox of date
 * axes and in N, the rotation between them (GMST - ERA) against the oracle, the plant's
 * double sun_gmst_minus_era / sun_direction_N and a hand value, known solstice and equinox
 * directions, and the cylindrical shadow by geometry. */
#include <check.h>
#include <math.h>
#include <stdio.h>

#include "core/estimation/est_orbit.h"
#include "core/estimation/est_sun.h"
#include "golden_est_orbit.h"
#include "plant/sun.h"
#include "test_util.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

/* Angle [deg] between a float and a double vector: atan2 of |a x b| and a.b (acos near 1
 * would read float rounding as 0.01 deg). */
static double angle_deg(Vec3f s, const double *g)
{
    double a[3] = {s.v[0], s.v[1], s.v[2]};
    double c[3] = {a[1] * g[2] - a[2] * g[1], a[2] * g[0] - a[0] * g[2], a[0] * g[1] - a[1] * g[0]};
    double dot = a[0] * g[0] + a[1] * g[1] + a[2] * g[2];
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), dot) * RAD2DEG;
}

START_TEST(test_sun_vs_double_oracle)
{
    double worst_eqx = 0.0, worst_n = 0.0;
    for (int i = 0; i < GOLDEN_SUN_N; i++) {
        Vec3f e = est_sun_dir_equinox_of_date(golden_sun_t_us[i]);
        Vec3f s = est_sun_dir_N(golden_sun_t_us[i]);
        ck_near(v3_norm(e), 1.0, 1e-6);
        ck_near(v3_norm(s), 1.0, 1e-6);
        double ae = angle_deg(e, golden_sun_eqx[i]), an = angle_deg(s, golden_sun_N[i]);
        worst_eqx = ae > worst_eqx ? ae : worst_eqx;
        worst_n = an > worst_n ? an : worst_n;
    }
    printf("sun direction, float vs double oracle 2000-2035: worst %.5f deg (equinox of date), "
           "%.5f deg (N)\n", worst_eqx, worst_n);
    fflush(stdout);
    /* The formula itself is good to ~0.01 deg; float must not add more than a fraction. */
    ck_assert_double_lt(worst_eqx, 0.001);
    ck_assert_double_lt(worst_n, 0.001);
}
END_TEST

START_TEST(test_gmst_minus_era)
{
    /* Hand value: 2026-01-01 00:00 UTC is 9496.5 days after J2000, T = 0.26 century:
     * 0.014506 + 4612.156534 T + 1.3915817 T^2 - 4.4e-7 T^3 - 2.9956e-5 T^4
     * = 1199.26928" = 0.0058142215 rad (IERS Conventions 2003 eq. 5.32). */
    int64_t t26 = 9496LL * 86400000000LL + 43200000000LL;
    ck_near(est_sun_gmst_minus_era(t26), 0.0058142215, 2e-9);
    double worst = 0.0, worst_plant = 0.0, worst_dir = 0.0;
    for (int i = 0; i < GOLDEN_SUN_N; i++) {
        int64_t t = golden_sun_t_us[i];
        double d = est_sun_gmst_minus_era(t);
        double jd = 2451545.0 + (double)t / 86400.0e6;
        double e1 = fabs(d - golden_sun_gmst_minus_era[i][0]);
        double e2 = fabs(d - sun_gmst_minus_era(jd));
        worst = e1 > worst ? e1 : worst;
        worst_plant = e2 > worst_plant ? e2 : worst_plant;
        /* the plant's own N (its double almanac rotated by its GMST - ERA) */
        double p[3];
        sun_direction_N(jd, p);
        double a = angle_deg(est_sun_dir_N(t), p);
        worst_dir = a > worst_dir ? a : worst_dir;
    }
    printf("GMST - ERA, float vs oracle %.2e rad, vs the plant %.2e rad; sun in N vs the "
           "plant's sun_direction_N %.5f deg\n", worst, worst_plant, worst_dir);
    fflush(stdout);
    /* 1e-8 rad = 0.002": float rounding of the ~1e-2 rad angle and of the time */
    ck_assert_double_lt(worst, 1e-8);
    ck_assert_double_lt(worst_plant, 1e-8);
    ck_assert_double_lt(worst_dir, 0.001);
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
    s = est_sun_dir_equinox_of_date(mar);
    ck_near(asin((double)s.v[2]) * RAD2DEG, 0.0, 0.02);
    ck_near(atan2((double)s.v[1], (double)s.v[0]) * RAD2DEG, 0.0, 0.05);
    /* in N the equinox lies GMST - ERA = 1209.2" (T = 0.26215) east of x: RA -0.3359 deg */
    s = est_sun_dir_N(mar);
    ck_near(asin((double)s.v[2]) * RAD2DEG, 0.0, 0.02);
    ck_near(atan2((double)s.v[1], (double)s.v[0]) * RAD2DEG, -0.3359, 0.05);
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
    tcase_add_test(tc, test_gmst_minus_era);
    tcase_add_test(tc, test_sun_seasons);
    tcase_add_test(tc, test_eclipse_cylinder);
    suite_add_tcase(s, tc);
    return s;
}
