/* Check suite for sim/plant/orbit: Kepler orbit vs a scipy solve_ivp oracle, conservation
 * laws, the orbital frame O, J2 node drift vs a numerically integrated J2 orbit, Earth
 * rotation and time conversions, the papers' numbers, and invalid elements. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "golden_orbit.h"
#include "plant/orbit.h"
#include "test_util.h"

#define TEST_PI 3.14159265358979323846
#define DEG (TEST_PI / 180.0)

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cross3(const double a[3], const double b[3], double c[3])
{
    c[0] = a[1] * b[2] - a[2] * b[1];
    c[1] = a[2] * b[0] - a[0] * b[2];
    c[2] = a[0] * b[1] - a[1] * b[0];
}

static double norm3(const double a[3])
{
    return sqrt(dot3(a, a));
}

static OrbitElements golden_elements(int c)
{
    OrbitElements el;
    memset(&el, 0, sizeof el);
    el.a_m = golden_orbit_el[c][0];
    el.e = golden_orbit_el[c][1];
    el.i_rad = golden_orbit_el[c][2];
    el.raan_rad = golden_orbit_el[c][3];
    el.argp_rad = golden_orbit_el[c][4];
    el.m0_rad = golden_orbit_el[c][5];
    el.epoch_jd = ORBIT_DEFAULT_EPOCH_JD;
    return el;
}

/* Paper 000: 550 km above R_E = 6371 km -> omega0 ~ 1.0965e-3 rad/s, period ~ 95.5 min. */
START_TEST(test_paper_numbers)
{
    OrbitElements el;
    orbit_elements_default(&el);
    ck_assert_int_eq(orbit_elements_check(&el), 0);
    ck_near(el.a_m, 6921e3, 1e-6);
    ck_near(el.i_rad, 90.0 * DEG, 1e-15);
    double w0 = orbit_mean_motion(el.a_m);
    ck_near(w0, 1.0965e-3, 0.00005e-3);
    ck_near(2.0 * TEST_PI / w0 / 60.0, 95.5, 0.05);
    /* O rotates about -z_O at omega0 on the circular orbit (z_O = minus the orbit normal). */
    OrbitSample s;
    orbit_eval(&el, 1234.5, &s);
    ck_near(s.omega_ON_O[0], 0.0, 1e-18);
    ck_near(s.omega_ON_O[1], 0.0, 1e-18);
    ck_near(s.omega_ON_O[2], -w0, 1e-15);
    ck_near(s.domega_ON_O[2], 0.0, 1e-18);
    ck_near(s.u_rad, fmod(w0 * 1234.5, 2.0 * TEST_PI), 1e-12);
    /* Polar orbit: over the north pole a quarter period after the ascending node. */
    orbit_eval(&el, 0.25 * 2.0 * TEST_PI / w0, &s);
    ck_near(s.r_N[2], el.a_m, 1e-6);
}
END_TEST

START_TEST(test_two_body_vs_solve_ivp)
{
    for (int k = 0; k < GOLDEN_ORBIT_NTB; k++) {
        const double *g = golden_orbit_tb[k];
        OrbitElements el = golden_elements((int)g[0]);
        OrbitSample s;
        orbit_eval(&el, g[1], &s);
        /* DOP853 at rtol 1e-13 over two periods: ~1e-10 relative. */
        double tol_r = 1e-9 * el.a_m, tol_v = 1e-9 * norm3(&g[5]);
        for (int i = 0; i < 3; i++) {
            ck_assert_msg(fabs(s.r_N[i] - g[2 + i]) <= tol_r, "case %d t %.1f r[%d]: %.6f vs %.6f",
                          (int)g[0], g[1], i, s.r_N[i], g[2 + i]);
            ck_assert_msg(fabs(s.v_N[i] - g[5 + i]) <= tol_v, "case %d t %.1f v[%d]: %.9f vs %.9f",
                          (int)g[0], g[1], i, s.v_N[i], g[5 + i]);
        }
    }
}
END_TEST

/* Energy and angular momentum of the closed form are constant (without J2). */
START_TEST(test_conservation)
{
    for (int c = 0; c < GOLDEN_ORBIT_NCASE; c++) {
        OrbitElements el = golden_elements(c);
        double e0 = 0.0, h0[3] = {0, 0, 0};
        for (int k = 0; k < 200; k++) {
            OrbitSample s;
            orbit_eval(&el, 97.3 * k * sqrt(el.a_m / 6921e3), &s);
            double en = 0.5 * dot3(s.v_N, s.v_N) - EARTH_MU_M3_S2 / norm3(s.r_N);
            double h[3];
            cross3(s.r_N, s.v_N, h);
            if (k == 0) {
                e0 = en;
                memcpy(h0, h, sizeof h);
                ck_near(en, -EARTH_MU_M3_S2 / (2.0 * el.a_m), 1e-12 * fabs(en)); /* vis-viva */
            }
            ck_near(en, e0, 1e-12 * fabs(e0));
            for (int i = 0; i < 3; i++) {
                ck_near(h[i], h0[i], 1e-12 * norm3(h0));
            }
        }
        ck_near(norm3(h0), sqrt(EARTH_MU_M3_S2 * el.a_m * (1.0 - el.e * el.e)), 1e-12 * norm3(h0));
    }
}
END_TEST

/* O frame: orthonormal, right-handed, y along r, x along v (circular), z = -orbit normal;
 * omega_ON_O and its derivative agree with finite differences of dcm_ON (d/dt C = -[w x] C). */
START_TEST(test_orbital_frame)
{
    for (int c = 0; c < GOLDEN_ORBIT_NCASE; c++) {
        for (int j2 = 0; j2 < 2; j2++) {
            OrbitElements el = golden_elements(c);
            el.model = j2 ? ORBIT_MODEL_MEAN_J2 : ORBIT_MODEL_KEPLER;
            double per = 2.0 * TEST_PI / orbit_mean_motion(el.a_m);
            for (int k = 0; k < 7; k++) {
                double t = per * (0.13 + 0.29 * k);
                OrbitSample s, sp, sm;
                orbit_eval(&el, t, &s);
                double (*d)[3] = s.dcm_ON;
                for (int a = 0; a < 3; a++) {
                    for (int b = 0; b < 3; b++) {
                        ck_near(dot3(d[a], d[b]), a == b ? 1.0 : 0.0, 1e-14);
                    }
                }
                double z[3];
                cross3(d[0], d[1], z);
                for (int i = 0; i < 3; i++) {
                    ck_near(z[i], d[2][i], 1e-14);
                    ck_near(d[1][i], s.r_N[i] / norm3(s.r_N), 1e-14);
                }
                double h[3];
                cross3(s.r_N, s.v_N, h);
                if (!j2) {
                    ck_near(dot3(d[2], h) / norm3(h), -1.0, 1e-14);
                    if (el.e == 0.0) {
                        ck_near(dot3(d[0], s.v_N) / norm3(s.v_N), 1.0, 1e-14);
                    }
                }
                /* Finite differences (central, step small against the period). */
                double dt = per * 2e-6;
                orbit_eval(&el, t + dt, &sp);
                orbit_eval(&el, t - dt, &sm);
                double w[3] = {0, 0, 0};
                /* w from Cdot C^T = -[w x]: w_x = (Cdot C^T)[1][2] etc. */
                double cdct[3][3];
                for (int a = 0; a < 3; a++) {
                    for (int b = 0; b < 3; b++) {
                        double sum = 0.0;
                        for (int q = 0; q < 3; q++) {
                            sum += (sp.dcm_ON[a][q] - sm.dcm_ON[a][q]) / (2.0 * dt) * d[b][q];
                        }
                        cdct[a][b] = sum;
                    }
                }
                w[0] = cdct[1][2];
                w[1] = cdct[2][0];
                w[2] = cdct[0][1];
                double wn = norm3(s.omega_ON_O);
                for (int i = 0; i < 3; i++) {
                    ck_near(w[i], s.omega_ON_O[i], 1e-7 * wn);
                    double dw = (sp.omega_ON_O[i] - sm.omega_ON_O[i]) / (2.0 * dt);
                    ck_near(s.domega_ON_O[i], dw, 1e-6 * wn * wn + 1e-18);
                    /* Velocity is the derivative of position. */
                    ck_near(s.v_N[i], (sp.r_N[i] - sm.r_N[i]) / (2.0 * dt), 1e-7 * norm3(s.v_N));
                }
            }
        }
    }
}
END_TEST

/* J2 node drift: the analytic secular rate vs a numerically integrated J2 orbit (scipy), and
 * the sun-synchronous condition: 700 km, i = 98.19 deg -> +0.9856 deg/day. */
START_TEST(test_j2_node_rate)
{
    for (int k = 0; k < GOLDEN_ORBIT_NJ2; k++) {
        OrbitElements el;
        orbit_elements_default(&el);
        el.a_m = golden_orbit_j2[k][0];
        el.e = golden_orbit_j2[k][1];
        el.i_rad = golden_orbit_j2[k][2];
        el.model = ORBIT_MODEL_MEAN_J2;
        double rd;
        orbit_secular_rates(&el, &rd, NULL, NULL);
        /* Mean vs osculating initial elements: agreement to ~1 %. */
        ck_near(rd, golden_orbit_j2[k][3], 0.01 * fabs(golden_orbit_j2[k][3]));
    }
    OrbitElements sso;
    orbit_elements_default(&sso);
    sso.a_m = EARTH_R_EQ_M + 700e3;
    sso.e = 0.0;
    sso.i_rad = 98.19 * DEG;
    sso.model = ORBIT_MODEL_MEAN_J2;
    double rd, wd, md;
    orbit_secular_rates(&sso, &rd, &wd, &md);
    ck_near(rd / DEG * 86400.0, 360.0 / 365.2422, 0.003);
    /* Textbook nodal period of a circular orbit (e.g. Vallado 9-43):
     * M-dot + argp-dot = n [1 + 1.5 J2 (Re/a)^2 (3 - 4 sin^2 i)]. */
    for (double inc = 0.0; inc < 3.1; inc += 0.37) {
        sso.i_rad = inc;
        orbit_secular_rates(&sso, &rd, &wd, &md);
        double n = orbit_mean_motion(sso.a_m), q = EARTH_R_EQ_M / sso.a_m;
        ck_near(md + wd, n * (1.0 + 1.5 * EARTH_J2 * q * q * (3.0 - 4.0 * sin(inc) * sin(inc))),
                1e-12 * n);
    }
    /* Critical inclination 63.43 deg: no apsidal drift. */
    sso.i_rad = acos(sqrt(0.2));
    orbit_secular_rates(&sso, &rd, &wd, &md);
    ck_near(wd, 0.0, 1e-20);
    /* Without J2 the rates are 0, 0, n. */
    sso.model = ORBIT_MODEL_KEPLER;
    orbit_secular_rates(&sso, &rd, &wd, &md);
    ck_near(rd, 0.0, 0.0);
    ck_near(md, orbit_mean_motion(sso.a_m), 0.0);
    /* With J2 on, the node of the evaluated orbit (from r x v direction) regresses at rd. */
    OrbitElements el;
    orbit_elements_default(&el);
    el.i_rad = 51.6 * DEG;
    el.model = ORBIT_MODEL_MEAN_J2;
    orbit_secular_rates(&el, &rd, NULL, NULL);
    OrbitSample s;
    orbit_eval(&el, 86400.0, &s);
    double nrm[3] = {-s.dcm_ON[2][0], -s.dcm_ON[2][1], -s.dcm_ON[2][2]};
    double raan = atan2(nrm[0], -nrm[1]);
    ck_near(raan, rd * 86400.0, 1e-12);
}
END_TEST

START_TEST(test_kepler_solver)
{
    double es[6] = {0.0, 0.01, 0.3, 0.7, 0.95, 0.999};
    for (int i = 0; i < 6; i++) {
        for (int k = -20; k <= 20; k++) {
            double m = 0.3 * k + 0.01;
            double e_an = orbit_solve_kepler(m, es[i]);
            double mw = fmod(m, 2.0 * TEST_PI);
            if (mw < 0) {
                mw += 2.0 * TEST_PI;
            }
            ck_near(e_an - es[i] * sin(e_an), mw, 1e-12);
        }
    }
}
END_TEST

/* ERA at J2000.0 = 280.46061837504 deg (IERS); one UT1 day adds 360 x 1.00273781191135448 deg. */
START_TEST(test_earth_rotation)
{
    ck_near(earth_rotation_angle(2451545.0) / DEG, 280.46061837504, 1e-9);
    double d1 = earth_rotation_angle(2451546.0) / DEG;
    ck_near(fmod(d1 - 280.46061837504 + 720.0, 360.0), 0.9856122880876, 1e-9);
    /* GMST (Meeus polynomial, independent) = ERA + accumulated precession in RA. */
    for (int k = 0; k < GOLDEN_ORBIT_NTIME; k++) {
        double jd = golden_orbit_time[k][0];
        double gmst = fmod(earth_rotation_angle(jd) / DEG + 0.014506 / 3600.0 +
                               4612.156534 / 3600.0 * (jd - 2451545.0) / 36525.0 + 360.0,
                           360.0);
        double dd = fmod(gmst - golden_orbit_time[k][2] + 540.0, 360.0) - 180.0;
        ck_near(dd, 0.0, 1e-4); /* deg: IAU 1982 vs 2000 GMST and the T^2 term, < 0.4 arcsec */
    }
    /* dcm_EN of the sample: Earth-fixed x axis is at ERA from N's x, Greenwich rotates east. */
    OrbitElements el;
    orbit_elements_default(&el);
    OrbitSample s;
    orbit_eval(&el, 3600.0, &s);
    /* (the sample advances ERA in seconds from epoch; a JD near 2.46e6 resolves only ~50 us,
     * i.e. ~4e-9 rad of Earth rotation) */
    double era = earth_rotation_angle(el.epoch_jd + 3600.0 / 86400.0);
    ck_near(s.dcm_EN[0][0], cos(era), 1e-8);
    ck_near(s.dcm_EN[0][1], sin(era), 1e-8);
    ck_near(s.dcm_EN[2][2], 1.0, 0.0);
    double rE = norm3(s.r_E);
    ck_near(rE, norm3(s.r_N), 1e-6);
    ck_near(s.r_E[0], cos(era) * s.r_N[0] + sin(era) * s.r_N[1], 0.05);
    /* Over a day the seconds-based ERA agrees with the JD-based one. */
    orbit_eval(&el, 86400.0 * 3.3, &s);
    era = earth_rotation_angle(el.epoch_jd + 3.3);
    ck_near(s.dcm_EN[0][1], sin(era), 1e-8);
    /* orbit_eval == orbit_prepare + orbit_propagate, bit for bit. */
    OrbitPropagator p;
    ck_assert_int_eq(orbit_prepare(&el, &p), 0);
    OrbitSample s2;
    orbit_propagate(&p, 86400.0 * 3.3, &s2);
    ck_assert(memcmp(&s, &s2, sizeof s) == 0);
    el.e = 2.0;
    ck_assert_int_eq(orbit_prepare(&el, &p), -1);
    orbit_propagate(&p, 1.0, &s2);
    ck_assert(isnan(s2.r_N[0]));
}
END_TEST

START_TEST(test_time_conversions)
{
    for (int k = 0; k < GOLDEN_ORBIT_NTIME; k++) {
        const double *g = golden_orbit_time[k];
        ck_near(jd_to_decimal_year(g[0]), g[1], 1e-9);
        ck_near(jd_from_calendar((int)g[3], (int)g[4], (int)g[5], g[6]), g[0], 1e-8);
    }
    ck_near(jd_from_calendar(2000, 1, 1, 12.0), 2451545.0, 0.0);
    ck_near(jd_from_calendar(2026, 1, 1, 0.0), ORBIT_DEFAULT_EPOCH_JD, 0.0);
    ck_near(jd_to_decimal_year(ORBIT_DEFAULT_EPOCH_JD), 2026.0, 1e-12);
    ck_near(jd_to_decimal_year(jd_from_calendar(2024, 7, 2, 0.0)), 2024.5, 1e-12); /* leap */
    ck_assert(isnan(jd_to_decimal_year(NAN)));
    ck_assert(isnan(jd_to_decimal_year(-5.0)));
}
END_TEST

static void expect_invalid(OrbitElements el)
{
    ck_assert_int_eq(orbit_elements_check(&el), -1);
    OrbitSample s;
    orbit_eval(&el, 10.0, &s);
    ck_assert(isnan(s.r_N[0]) && isnan(s.dcm_ON[0][0]) && isnan(s.r_E[2]));
}

START_TEST(test_invalid_elements)
{
    OrbitElements good;
    orbit_elements_default(&good);
    OrbitElements el = good;
    el.a_m = EARTH_R_MEAN_M;
    expect_invalid(el);
    el = good;
    el.a_m = -7e6;
    expect_invalid(el);
    el = good;
    el.e = -0.1;
    expect_invalid(el);
    el = good;
    el.e = 1.0;
    expect_invalid(el);
    el = good;
    el.e = 0.2; /* perigee 5537 km: inside the Earth */
    expect_invalid(el);
    el = good;
    el.i_rad = -0.1;
    expect_invalid(el);
    el = good;
    el.i_rad = 3.2;
    expect_invalid(el);
    el = good;
    el.raan_rad = NAN;
    expect_invalid(el);
    el = good;
    el.m0_rad = INFINITY;
    expect_invalid(el);
    el = good;
    el.epoch_jd = 2026.0; /* a year, not a Julian date */
    expect_invalid(el);
    ck_assert_int_eq(orbit_elements_check(NULL), -1);
    OrbitSample s;
    orbit_eval(&good, NAN, &s);
    ck_assert(isnan(s.r_N[1]));
    orbit_eval(&good, 0.0, &s);
    ck_assert(!isnan(s.r_N[0]));
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("orbit");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_paper_numbers);
    tcase_add_test(tc, test_two_body_vs_solve_ivp);
    tcase_add_test(tc, test_conservation);
    tcase_add_test(tc, test_orbital_frame);
    tcase_add_test(tc, test_j2_node_rate);
    tcase_add_test(tc, test_kepler_solver);
    tcase_add_test(tc, test_earth_rotation);
    tcase_add_test(tc, test_time_conversions);
    tcase_add_test(tc, test_invalid_elements);
    suite_add_tcase(s, tc);
    return s;
}
