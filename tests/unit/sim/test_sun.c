/* Check suite for sim/plant/sun: the Almanac ephemeris against Meeus ch. 25 (independent
 * formula), published equinox/solstice instants, the Sun's Greenwich hour angle through
 * the Earth rotation angle, and the cylindrical shadow; the precise Sun against Meeus's worked
 * example 25.b, the conical shadow against the tangent-cone geometry (its penumbra fraction
 * against a direct integration: tests/py/test_sun_oracle.py). */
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


/* Meeus example 25.b, 1992 Oct 13.0 TD (full VSOP87): R = 0.99760853 AU, apparent
 * declination -7 deg 47' 01.74" (true equator: the same in the CIO axes), right ascension
 * 13h13m30.749s from the true equinox.  The function takes UTC and adds 69.184 s. */
START_TEST(test_precise_sun_meeus_25b)
{
    double jd = 2448908.5 - SUN_TT_MINUS_UTC_S / 86400.0, r[3];
    sun_position_precise_N(jd, r);
    double n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    ck_near(n / SUN_AU_M, 0.99760853, 2e-7);
    double dec = asin(r[2] / n) / DEG;
    ck_near(dec, -(7.0 + 47.0 / 60.0 + 1.74 / 3600.0), 0.5 / 3600.0);
    /* RA from the CIO = RA from the equinox - (GAST - ERA); the equation of the equinoxes
     * that day is -0.86 s of time (Meeus example 12.a's method; dpsi = +15.9", eps 23.44) */
    double ra_eq = (13.0 + 13.0 / 60.0 + 30.749 / 3600.0) * 15.0;
    double ee = 15.908 * cos(23.4402 * DEG) / 3600.0;
    double ra_cio = ra_eq - (sun_gmst_minus_era(2448908.5) / DEG + ee);
    ck_near(wrap_pi((atan2(r[1], r[0]) / DEG - ra_cio) * DEG) / DEG, 0.0, 1.0 / 3600.0);
}
END_TEST

/* The precise and the Almanac Sun agree to the Almanac's 0.01 deg. */
START_TEST(test_precise_vs_almanac)
{
    for (int k = 0; k < 40; k++) {
        double jd = 2461041.5 + 45.7 * k, a[3], p[3];
        sun_direction_N(jd, a);
        sun_direction_precise_N(jd, p);
        ck_assert_msg(angle_between(a, p) < 0.012 * DEG, "jd %.1f: %g deg", jd,
                      angle_between(a, p) / DEG);
    }
}
END_TEST

START_TEST(test_lit_fraction_limits)
{
    const double rs[3] = {SUN_AU_M, 0.0, 0.0};
    const double R = EARTH_R_MEAN_M + 550e3;
    double day[3] = {R, 0, 0}, side[3] = {0, R, 0}, night[3] = {-R, 0, 0}, nan_r[3] = {NAN, 0, 0};
    ck_near(sun_lit_fraction(day, rs), 1.0, 0.0);
    ck_near(sun_lit_fraction(side, rs), 1.0, 0.0); /* terminator: 1 - cos 66 deg of Earth away */
    ck_near(sun_lit_fraction(night, rs), 0.0, 0.0);
    ck_near(sun_lit_fraction(nan_r, rs), 1.0, 0.0);
    /* far beyond the umbra's apex (1.38e9 m): the Earth inside the solar disk, annular */
    double far[3] = {-2.0e9, 0, 0};
    double a = asin(SUN_RADIUS_M / (SUN_AU_M + 2.0e9)), b = asin(EARTH_R_MEAN_M / 2.0e9);
    ck_near(sun_lit_fraction(far, rs), 1.0 - b * b / (a * a), 1e-12);
}
END_TEST

/* Shadow boundaries of a circular 550 km orbit with the Sun in its plane, against the
 * tangent cones of two circles (Earth R_E at 0, Sun R_S at D along +x): the penumbra is inside
 * the internal tangents, sin(alpha_p) = (R_S + R_E) / D, apex L_p = R_E / sin(alpha_p) toward
 * the Sun; the umbra inside the external ones, sin(alpha_u) = (R_S - R_E) / D, apex
 * L_u = R_E / sin(alpha_u) behind the Earth.  A point at angle psi from the anti-sun axis is in
 * the penumbra when R sin psi < (L_p + R cos psi) tan alpha_p, in the umbra when
 * R sin psi < (L_u - R cos psi) tan alpha_u: solved by bisection, then compared with the first
 * step (1e-7 rad, 0.7 m) at which the lit fraction leaves 1 and reaches 0. */
static double bisect_psi(int umbra, double R, double D)
{
    double sp = (SUN_RADIUS_M + EARTH_R_MEAN_M) / D, su = (SUN_RADIUS_M - EARTH_R_MEAN_M) / D;
    double lp = EARTH_R_MEAN_M / sp, lu = EARTH_R_MEAN_M / su;
    double lo = 0.0, hi = 0.5 * TEST_PI;
    for (int k = 0; k < 200; k++) {
        double m = 0.5 * (lo + hi);
        double g = umbra ? R * sin(m) - (lu - R * cos(m)) * tan(asin(su))
                         : R * sin(m) - (lp + R * cos(m)) * tan(asin(sp));
        if (g < 0.0) lo = m; /* inside */
        else hi = m;
    }
    return 0.5 * (lo + hi);
}

START_TEST(test_conical_shadow_entry)
{
    const double R = EARTH_R_MEAN_M + 550e3, D = SUN_AU_M;
    const double rs[3] = {D, 0.0, 0.0};
    double psi_p = bisect_psi(0, R, D), psi_u = bisect_psi(1, R, D);
    /* walk the orbit u = pi - psi from the day side into the night */
    double h = 1e-7, first_partial = -1.0, first_umbra = -1.0;
    for (double psi = psi_p + 2e-4; psi > psi_u - 2e-4; psi -= h) {
        double r[3] = {-R * cos(psi), R * sin(psi), 0.0};
        double f = sun_lit_fraction(r, rs);
        if (first_partial < 0.0 && f < 1.0) first_partial = psi;
        if (first_umbra < 0.0 && f <= 0.0) first_umbra = psi;
    }
    ck_near(first_partial, psi_p, 2.0 * h);
    ck_near(first_umbra, psi_u, 2.0 * h);
    /* the penumbra is crossed in (psi_p - psi_u) / n: 8 s at 550 km (the Sun's 0.53 deg over
     * the Earth limb's angular rate, stretched by the grazing geometry) */
    double n = sqrt(EARTH_MU_M3_S2 / (R * R * R));
    double t_pen = (psi_p - psi_u) / n;
    ck_assert_msg(t_pen > 6.0 && t_pen < 12.0, "penumbra %g s", t_pen);
    /* the cylinder's edge, R sin psi = R_E, lies between the cones */
    double psi_c = asin(EARTH_R_MEAN_M / R);
    ck_assert(psi_c < psi_p && psi_c > psi_u);
    printf("conical shadow at 550 km: penumbra from psi = %.6f deg, umbra from %.6f deg "
           "(cylinder %.6f deg), penumbra crossing %.2f s\n",
           psi_p / DEG, psi_u / DEG, psi_c / DEG, t_pen);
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
    tcase_add_test(tc, test_precise_sun_meeus_25b);
    tcase_add_test(tc, test_precise_vs_almanac);
    tcase_add_test(tc, test_lit_fraction_limits);
    tcase_add_test(tc, test_conical_shadow_entry);
    suite_add_tcase(s, tc);
    return s;
}
