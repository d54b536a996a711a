/* Check suite for sim/plant/sun: the Almanac ephemeris against Meeus ch. 25 (independent
 * formula), published equinox/solstice instants, the Sun's Greenwich hour angle through
 * the Earth rotation angle, and the cylindrical shadow. */
#include <check.h>
#include <math.h>
#include <stdio.h>

#include "golden_sun.h"
#include "plant/orbit.h"
#include "plant/sun.h"
#include "test_util.h"

#define TEST_PI 3.14159265358979323846
#define DEG (TEST_PI / 180.0)

static double angle_between(const double a[3], const double b[3])
{
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return atan2(sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]),
                 a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
}

static double wrap_pi(double x)
{
    return atan2(sin(x), cos(x));
}

/* Direction in equinox-of-date axes within 0.015 deg of Meeus's apparent Sun. */
START_TEST(test_sun_vs_meeus)
{
    double worst = 0.0;
    for (int k = 0; k < GOLDEN_SUN_N; k++) {
        const double *g = golden_sun[k];
        double s[3], ref[3] = {cos(g[2]) * cos(g[1]), cos(g[2]) * sin(g[1]), sin(g[2])};
        sun_direction_equinox_of_date(g[0], s);
        ck_near(s[0] * s[0] + s[1] * s[1] + s[2] * s[2], 1.0, 1e-14);
        double a = angle_between(s, ref);
        worst = fmax(worst, a);
        ck_assert_msg(a < 0.015 * DEG, "JD %.5f: %.4f deg from Meeus", g[0], a / DEG);
    }
    fprintf(stderr, "sun vs Meeus ch. 25 at %d instants: worst %.4f deg\n", GOLDEN_SUN_N,
            worst / DEG);
}
END_TEST

/* Greenwich hour angle of the Sun from the plant's own chain (sun_direction_N in the CIO-based
 * N, rotated into E by the ERA) against Meeus: GMST - RA.  This fixes the frame of N. */
START_TEST(test_sun_hour_angle)
{
    for (int k = 0; k < GOLDEN_SUN_N; k++) {
        const double *g = golden_sun[k];
        double s_N[3], dcm[3][3], s_E[3];
        sun_direction_N(g[0], s_N);
        earth_dcm_EN(earth_rotation_angle(g[0]), dcm);
        for (int i = 0; i < 3; i++) {
            s_E[i] = dcm[i][0] * s_N[0] + dcm[i][1] * s_N[1] + dcm[i][2] * s_N[2];
        }
        double h = -atan2(s_E[1], s_E[0]);
        ck_near(wrap_pi(h - (g[3] - g[1])) / DEG, 0.0, 0.02);
        ck_near(asin(s_E[2]), g[2], 0.015 * DEG);
    }
    /* Published: on 2025-11-03 the equation of time is +16 min 26 s, so at 12:00 UT the Sun
     * is 4.11 deg west of Greenwich's meridian (hour angle +4.11 deg). */
    double jd = jd_from_calendar(2025, 11, 3, 12.0);
    double s_N[3], dcm[3][3], s_E[3];
    sun_direction_N(jd, s_N);
    earth_dcm_EN(earth_rotation_angle(jd), dcm);
    for (int i = 0; i < 3; i++) {
        s_E[i] = dcm[i][0] * s_N[0] + dcm[i][1] * s_N[1] + dcm[i][2] * s_N[2];
    }
    ck_near(-atan2(s_E[1], s_E[0]) / DEG, 16.43 * 0.25, 0.02);
}
END_TEST

/* Published instants (UTC) of 2025: March equinox 03-20 09:01, June solstice 06-21 02:42,
 * September equinox 09-22 18:19, December solstice 12-21 15:03.  Obliquity 23.436 deg. */
START_TEST(test_equinox_solstice)
{
    double s[3];
    sun_direction_N(jd_from_calendar(2025, 3, 20, 9.0 + 1.0 / 60.0), s);
    ck_near(asin(s[2]) / DEG, 0.0, 0.01);
    sun_direction_equinox_of_date(jd_from_calendar(2025, 3, 20, 9.0 + 1.0 / 60.0), s);
    ck_near(atan2(s[1], s[0]) / DEG, 0.0, 0.01); /* at the equinox, RA = 0 */
    sun_direction_N(jd_from_calendar(2025, 6, 21, 2.7), s);
    ck_near(asin(s[2]) / DEG, 23.436, 0.01);
    sun_direction_N(jd_from_calendar(2025, 9, 22, 18.0 + 19.0 / 60.0), s);
    ck_near(asin(s[2]) / DEG, 0.0, 0.01);
    sun_direction_N(jd_from_calendar(2025, 12, 21, 15.05), s);
    ck_near(asin(s[2]) / DEG, -23.436, 0.01);
    /* N's x axis is the CIO: the Sun's RA in N is the equinox RA minus GMST - ERA (0.36 deg
     * in 2026). */
    double jd = jd_from_calendar(2026, 5, 1, 0.0), sn[3], se[3];
    sun_direction_N(jd, sn);
    sun_direction_equinox_of_date(jd, se);
    ck_near(wrap_pi(atan2(se[1], se[0]) - atan2(sn[1], sn[0])) / DEG,
            4612.156534 / 3600.0 * (jd - 2451545.0) / 36525.0, 0.001);
    /* Distance: 1 au within the eccentricity; perihelion early January. */
    double r[3];
    sun_position_N(jd_from_calendar(2026, 1, 3, 0.0), r);
    ck_near(sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]) / 1.495978707e11, 0.98330, 0.0002);
}
END_TEST

START_TEST(test_eclipse_geometry)
{
    double s[3] = {0.6, 0.8, 0.0};
    double behind[3] = {-7000e3 * 0.6, -7000e3 * 0.8, 0.0};
    double front[3] = {7000e3 * 0.6, 7000e3 * 0.8, 0.0};
    double side[3] = {-0.8 * 7000e3, 0.6 * 7000e3, 0.0};
    double far_behind_inside[3] = {-1e9 * 0.6, -1e9 * 0.8, 6000e3}; /* cylinder, no cone */
    double far_behind_outside[3] = {-1e9 * 0.6, -1e9 * 0.8, 6400e3};
    double nan_r[3] = {NAN, 0.0, 0.0};
    ck_assert(sun_in_eclipse(behind, s));
    ck_assert(!sun_in_eclipse(front, s));
    ck_assert(!sun_in_eclipse(side, s));
    ck_assert(sun_in_eclipse(far_behind_inside, s));
    ck_assert(!sun_in_eclipse(far_behind_outside, s));
    ck_assert(!sun_in_eclipse(nan_r, s));
}
END_TEST

/* Sun in the orbit plane (beta = 0): the shadow fraction of a circular orbit is
 * asin(R_E / a) / pi (0.372 at 550 km); with the Sun along the orbit normal, never. */
START_TEST(test_eclipse_fraction)
{
    OrbitElements el;
    orbit_elements_default(&el);
    double s_inplane[3] = {1.0, 0.0, 0.0}; /* polar orbit, RAAN 0: plane is x-z */
    double s_normal[3] = {0.0, 1.0, 0.0};
    double per = 2.0 * TEST_PI / orbit_mean_motion(el.a_m);
    int n = 20000, dark = 0, dark_normal = 0;
    for (int k = 0; k < n; k++) {
        OrbitSample o;
        orbit_eval(&el, per * (k + 0.5) / n, &o);
        dark += sun_in_eclipse(o.r_N, s_inplane);
        dark_normal += sun_in_eclipse(o.r_N, s_normal);
    }
    ck_near((double)dark / n, asin(EARTH_R_MEAN_M / el.a_m) / TEST_PI, 2.0 / n);
    ck_assert_int_eq(dark_normal, 0);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sun");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_sun_vs_meeus);
    tcase_add_test(tc, test_sun_hour_angle);
    tcase_add_test(tc, test_equinox_solstice);
    tcase_add_test(tc, test_eclipse_geometry);
    tcase_add_test(tc, test_eclipse_fraction);
    suite_add_tcase(s, tc);
    return s;
}
