/* Check suite for sim/plant/sgp4 and orbit_rv: SGP4 against Vallado's published verification
 * output for TLE 00005 (AIAA 2006-6753, tcppver.out), refused TLEs by reason, GMST (IAU-82)
 * against Vallado's worked example, the TEME -> N rotation keeping the Earth-fixed position,
 * the r,v -> elements conversion against orbit_eval both ways, and the scenario keys
 * orbit.tle / orbit.tle_file.  The agreement with the python sgp4 package over a day for
 * several TLEs is tests/py/test_sgp4_oracle.py. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "plant/orbit.h"
#include "plant/orbit_rv.h"
#include "plant/sgp4.h"
#include "scenario/scenario.h"
#include "test_util.h"

#define TEST_PI 3.14159265358979323846
#define DEG (TEST_PI / 180.0)

static const char *const L1_5 =
    "1 00005U 58002B   00179.78495062  .00000023  00000-0  28098-4 0  4753";
static const char *const L2_5 =
    "2 00005  34.2682 348.7242 1859667 331.7664  19.3264 10.82419157413667";
static const char *const L1_SSO =
    "1 99001U 26001A   26001.50000000  .00000500  00000-0  25000-4 0  9998";
static const char *const L2_SSO =
    "2 99001  97.6000  45.0000 0012000  90.0000 270.1000 15.05000000    16";

/* Vallado et al. 2006, verification output for 00005: t [min], r [km], v [km/s] (TEME). */
static const double VER_00005[4][7] = {
    {0.0, 7022.46529266, -1400.08296755, 0.03995155, 1.893841015, 6.405893759, 4.534807250},
    {360.0, -7154.03120202, -3783.17682504, -3536.19412294, 4.741887409, -4.151817765,
     -2.093935425},
    {720.0, -7134.59340119, 6531.68641334, 3260.27186483, -4.113793027, -2.911922039,
     -2.557327851},
    {1080.0, 5568.53901181, 4492.06992591, 3863.87641983, -4.209106476, 5.159719888,
     2.744852980},
};

START_TEST(test_vallado_00005)
{
    TleFields t;
    Sgp4Sat s;
    ck_assert_int_eq(tle_parse(L1_5, L2_5, &t, NULL), SGP4_OK);
    ck_assert_int_eq(t.satnum, 5);
    ck_assert_int_eq(t.epoch_year, 2000);
    ck_near(t.epoch_day, 179.78495062, 1e-12);
    ck_near(t.ecc, 0.1859667, 1e-15);
    ck_near(t.bstar, 0.28098e-4, 1e-18);
    /* 2000 June 27 (day 179) 18:50:19.733568 UTC */
    ck_near(t.epoch_jd, 2451723.28495062, 1e-8);
    ck_assert_int_eq(sgp4_init(&t, &s), SGP4_OK);
    for (int k = 0; k < 4; k++) {
        double r[3], v[3];
        ck_assert_int_eq(sgp4_propagate(&s, VER_00005[k][0], r, v), SGP4_OK);
        for (int j = 0; j < 3; j++) {
            /* published to 1e-8 km and 1e-9 km/s */
            ck_near(r[j], 1e3 * VER_00005[k][1 + j], 1e-4);
            ck_near(v[j], 1e3 * VER_00005[k][4 + j], 1e-5);
        }
    }
}
END_TEST

static char *with(const char *line, int col, char ch, int fix_checksum)
{
    static char buf[2][80];
    static int which = 0;
    char *b = buf[which ^= 1];
    snprintf(b, 80, "%s", line);
    b[col - 1] = ch;
    if (fix_checksum) {
        int sum = 0;
        for (int i = 0; i < 68; i++) {
            sum += (b[i] >= '0' && b[i] <= '9') ? b[i] - '0' : (b[i] == '-');
        }
        b[68] = (char)('0' + sum % 10);
    }
    return b;
}

START_TEST(test_refused_tles)
{
    TleFields t;
    int bad = -1;
    memset(&t, 0x5A, sizeof t);
    TleFields untouched = t;
    ck_assert_int_eq(tle_parse(with(L1_5, 69, '4', 0), L2_5, &t, &bad), SGP4_E_CHECKSUM);
    ck_assert_int_eq(bad, 1);
    ck_assert_int_eq(tle_parse(L1_5, with(L2_5, 69, '8', 0), &t, &bad), SGP4_E_CHECKSUM);
    ck_assert_int_eq(bad, 2);
    /* a digit changed: the checksum catches it */
    ck_assert_int_eq(tle_parse(L1_5, with(L2_5, 10, '5', 0), &t, &bad), SGP4_E_CHECKSUM);
    char shortl[80];
    snprintf(shortl, sizeof shortl, "%.50s", L1_5);
    ck_assert_int_eq(tle_parse(shortl, L2_5, &t, &bad), SGP4_E_LENGTH);
    ck_assert_int_eq(bad, 1);
    ck_assert_int_eq(tle_parse(L1_5, "", &t, &bad), SGP4_E_LENGTH);
    ck_assert_int_eq(bad, 2);
    ck_assert_int_eq(tle_parse(L1_5, NULL, &t, &bad), SGP4_E_LENGTH);
    ck_assert_int_eq(tle_parse(L2_5, L1_5, &t, &bad), SGP4_E_LINE_NUMBER);
    /* letters in numeric fields (checksum made right: the field check refuses them) */
    ck_assert_int_eq(tle_parse(with(L1_5, 22, 'O', 1), L2_5, &t, &bad), SGP4_E_FIELD); /* epoch */
    ck_assert_int_eq(bad, 1);
    ck_assert_int_eq(tle_parse(with(L1_5, 60, 'E', 1), L2_5, &t, &bad), SGP4_E_FIELD); /* bstar */
    ck_assert_int_eq(tle_parse(L1_5, with(L2_5, 11, 'x', 1), &t, &bad), SGP4_E_FIELD); /* incl. */
    ck_assert_int_eq(bad, 2);
    ck_assert_int_eq(tle_parse(L1_5, with(L2_5, 28, 'l', 1), &t, &bad), SGP4_E_FIELD); /* ecc */
    ck_assert_int_eq(tle_parse(L1_5, with(L2_5, 29, ' ', 1), &t, &bad), SGP4_E_FIELD); /* ecc */
    ck_assert_int_eq(tle_parse(L1_5, with(L2_5, 56, '-', 1), &t, &bad), SGP4_E_FIELD); /* n */
    ck_assert_int_eq(tle_parse(L1_5, with(L2_5, 7, '6', 1), &t, &bad), SGP4_E_SATNUM);
    /* inclination 234 deg: a number, but not an inclination */
    ck_assert_int_eq(tle_parse(L1_5, with(L2_5, 9, '2', 1), &t, &bad), SGP4_E_RANGE);
    ck_assert_mem_eq(&t, &untouched, sizeof t);
    for (int s = 0; s <= SGP4_E_DECAYED; s++) {
        ck_assert(strlen(sgp4_strerror((Sgp4Status)s)) > 1);
    }
    ck_assert_str_eq(sgp4_strerror(SGP4_E_CHECKSUM), "bad checksum (column 69)");
}
END_TEST

START_TEST(test_deep_space_refused)
{
    /* 2 rev/day (a Molniya-type period of 12 h) needs SDP4 */
    const char *l2 = with("2 99002  63.4000  45.0000 7000000 270.0000  10.0000  2.00000000    10",
                          69, '0', 1);
    TleFields t;
    Sgp4Sat s;
    ck_assert_int_eq(tle_parse(with(L1_SSO, 7, '2', 1), l2, &t, NULL), SGP4_OK);
    ck_assert_int_eq(sgp4_init(&t, &s), SGP4_E_DEEP_SPACE);
    /* the limit is on the un-Kozai'd period: 6.39 rev/day (225.4 min) refused, 6.5 accepted */
    t.n_rev_day = 6.39;
    t.ecc = 0.01;
    ck_assert_int_eq(sgp4_init(&t, &s), SGP4_E_DEEP_SPACE);
    t.n_rev_day = 6.5;
    ck_assert_int_eq(sgp4_init(&t, &s), SGP4_OK);
}
END_TEST

/* Vallado, Fundamentals of Astrodynamics, Example 3-5: 1992 Aug 20 12:14 UT1 (the book's
 * JD_UT1 2448855.009722 is this rounded), GMST = 152.578787810 deg. */
START_TEST(test_gmst82)
{
    ck_near(sgp4_gmst82(jd_from_calendar(1992, 8, 20, 12.0 + 14.0 / 60.0)) / DEG, 152.578787810,
            1e-6);
    /* GMST - ERA: the accumulated precession in right ascension, ~0 at J2000 and 0.33 deg a
     * quarter-century later (4612.16 arcsec per century, IERS 2003 equation of the origins) */
    ck_near(sgp4_teme_n_angle(2451545.0) / DEG, 0.0, 1e-5);
    ck_near(sgp4_teme_n_angle(ORBIT_DEFAULT_EPOCH_JD) / DEG,
            4612.16 / 3600.0 * (ORBIT_DEFAULT_EPOCH_JD - 2451545.0) / 36525.0, 2e-3);
}
END_TEST

/* E = R3(ERA) N must equal PEF = R3(GMST) TEME: the TLE's ground track is the plant's. */
START_TEST(test_teme_to_N_keeps_earth_fixed)
{
    const double jd = 2461041.5 + 0.37;
    const double r_t[3] = {4900.3e3, 4903.9e3, -19.2e3}, v_t[3] = {711.6, -705.9, 7517.8};
    double r_n[3], v_n[3];
    sgp4_teme_to_N(jd, r_t, v_t, r_n, v_n);
    double g = sgp4_gmst82(jd), e = earth_rotation_angle(jd);
    /* passive rotations about z, written out here */
    double pef[2] = {cos(g) * r_t[0] + sin(g) * r_t[1], -sin(g) * r_t[0] + cos(g) * r_t[1]};
    double ef[2] = {cos(e) * r_n[0] + sin(e) * r_n[1], -sin(e) * r_n[0] + cos(e) * r_n[1]};
    ck_near(ef[0], pef[0], 1e-6);
    ck_near(ef[1], pef[1], 1e-6);
    ck_near(r_n[2], r_t[2], 0.0);
    double nv_t = sqrt(v_t[0] * v_t[0] + v_t[1] * v_t[1] + v_t[2] * v_t[2]);
    double nv_n = sqrt(v_n[0] * v_n[0] + v_n[1] * v_n[1] + v_n[2] * v_n[2]);
    ck_near(nv_n, nv_t, 1e-9);
}
END_TEST

static void rv_of(const OrbitElements *el, double r[3], double v[3])
{
    OrbitSample s;
    orbit_eval(el, 0.0, &s);
    memcpy(r, s.r_N, sizeof s.r_N);
    memcpy(v, s.v_N, sizeof s.v_N);
}

static double angdiff(double a, double b)
{
    double d = fmod(a - b, 2.0 * TEST_PI);
    if (d > TEST_PI) {
        d -= 2.0 * TEST_PI;
    } else if (d < -TEST_PI) {
        d += 2.0 * TEST_PI;
    }
    return fabs(d);
}

START_TEST(test_rv_round_trip)
{
    /* a, e, i, raan, argp, M: eccentric, near circular SSO, retrograde, polar, low e */
    static const double cases[5][6] = {
        {8.6e6, 0.186, 34.27, 348.7, 331.8, 19.3},
        {6.92e6, 0.0012, 97.6, 45.0, 90.0, 270.1},
        {1.0e7, 0.3, 150.0, 200.0, 10.0, 180.0},
        {6.921e6, 0.01, 90.0, 0.0, 300.0, 5.0},
        {42.164e6, 1e-4, 0.5, 75.0, 120.0, 359.0},
    };
    for (int c = 0; c < 5; c++) {
        OrbitElements el, back;
        memset(&el, 0, sizeof el);
        el.a_m = cases[c][0];
        el.e = cases[c][1];
        el.i_rad = cases[c][2] * DEG;
        el.raan_rad = cases[c][3] * DEG;
        el.argp_rad = cases[c][4] * DEG;
        el.m0_rad = cases[c][5] * DEG;
        el.epoch_jd = ORBIT_DEFAULT_EPOCH_JD;
        double r[3], v[3], r2[3], v2[3];
        rv_of(&el, r, v);
        ck_assert_msg(orbit_elements_from_rv(EARTH_MU_M3_S2, r, v, el.epoch_jd, &back) == 0,
                      "case %d", c);
        ck_near(back.a_m, el.a_m, 1e-6 * 1e-3 * el.a_m);
        ck_near(back.e, el.e, 1e-11);
        ck_near(back.i_rad, el.i_rad, 1e-12);
        ck_near(angdiff(back.raan_rad, el.raan_rad), 0.0, 1e-11);
        /* argp and M separately are ill-conditioned as e -> 0, their sum is not */
        ck_near(angdiff(back.argp_rad + back.m0_rad, el.argp_rad + el.m0_rad), 0.0, 1e-9);
        if (el.e > 1e-3) {
            ck_near(angdiff(back.argp_rad, el.argp_rad), 0.0, 1e-9);
        }
        ck_assert(back.raan_rad >= 0.0 && back.raan_rad < 2.0 * TEST_PI);
        ck_near(back.epoch_jd, el.epoch_jd, 0.0);
        ck_assert(back.model == ORBIT_MODEL_KEPLER);
        rv_of(&back, r2, v2);
        for (int j = 0; j < 3; j++) {
            ck_near(r2[j], r[j], 1e-6);
            ck_near(v2[j], v[j], 1e-9);
        }
    }
}
END_TEST

START_TEST(test_rv_degenerate)
{
    OrbitElements el, back;
    double r[3], v[3];
    /* circular equatorial: raan = argp = 0 by convention, M = the true longitude */
    memset(&el, 0, sizeof el);
    el.a_m = 7.0e6;
    el.m0_rad = 1.0;
    el.epoch_jd = ORBIT_DEFAULT_EPOCH_JD;
    rv_of(&el, r, v);
    ck_assert_int_eq(orbit_elements_from_rv(EARTH_MU_M3_S2, r, v, 0.0, &back), 0);
    ck_near(back.raan_rad, 0.0, 0.0);
    ck_near(back.argp_rad, 0.0, 0.0);
    ck_near(back.m0_rad, 1.0, 1e-12);
    memset(&back, 0x3C, sizeof back);
    OrbitElements untouched = back;
    const double r0[3] = {7.0e6, 0.0, 0.0}, zero[3] = {0.0, 0.0, 0.0};
    const double radial[3] = {100.0, 0.0, 0.0}, escape[3] = {0.0, 11.0e3, 0.0};
    const double nan3[3] = {NAN, 0.0, 0.0};
    ck_assert_int_eq(orbit_elements_from_rv(EARTH_MU_M3_S2, zero, escape, 0.0, &back), -1);
    ck_assert_int_eq(orbit_elements_from_rv(EARTH_MU_M3_S2, r0, radial, 0.0, &back), -1);
    ck_assert_int_eq(orbit_elements_from_rv(EARTH_MU_M3_S2, r0, escape, 0.0, &back), -1);
    ck_assert_int_eq(orbit_elements_from_rv(EARTH_MU_M3_S2, r0, nan3, 0.0, &back), -1);
    ck_assert_mem_eq(&back, &untouched, sizeof back);
}
END_TEST

/* ---------------------------------------------------------------- scenario keys */
static PlantConfig pc;
static RunConfig rc;
static char err[SCN_ERR_MAX];

static int parse(const char *text)
{
    err[0] = '\0';
    return scenario_parse_text(text, "t.scn", &pc, &rc, err, sizeof err);
}

START_TEST(test_scenario_tle)
{
    char text[512];
    snprintf(text, sizeof text, "orbit.tle = %s | %s\norbit.j2 = true\n", L1_SSO, L2_SSO);
    ck_assert_msg(parse(text) == 0, "%s", err);
    ck_assert(pc.tle_given);
    ck_assert(pc.orbit.model == ORBIT_MODEL_MEAN_J2);
    ck_assert_str_eq(pc.tle_line[0], L1_SSO);
    ck_assert_str_eq(pc.tle_line[1], L2_SSO);
    /* epoch 2026 day 1.5 = 2026-01-01 12:00 UTC */
    ck_near(pc.orbit.epoch_jd, 2461042.0, 1e-9);
    /* the state is SGP4's at the epoch, rotated into N */
    TleFields t;
    Sgp4Sat s;
    double r[3], v[3], rn[3], vn[3];
    ck_assert_int_eq(tle_parse(L1_SSO, L2_SSO, &t, NULL), SGP4_OK);
    ck_assert_int_eq(sgp4_init(&t, &s), SGP4_OK);
    ck_assert_int_eq(sgp4_propagate(&s, 0.0, r, v), SGP4_OK);
    sgp4_teme_to_N(t.epoch_jd, r, v, rn, vn);
    OrbitElements el = pc.orbit;
    el.model = ORBIT_MODEL_KEPLER;
    OrbitSample os;
    orbit_eval(&el, 0.0, &os);
    for (int j = 0; j < 3; j++) {
        ck_near(pc.orbit_r0_N[j], rn[j], 0.0);
        ck_near(pc.orbit_v0_N[j], vn[j], 0.0);
        ck_near(os.r_N[j], rn[j], 1e-6);
        ck_near(os.v_N[j], vn[j], 1e-9);
    }
    /* 550 km sun-synchronous: the osculating elements are near the TLE's */
    ck_near(pc.orbit.i_rad / DEG, 97.6, 0.05);
    ck_assert(pc.orbit.e < 0.003);
    ck_near(pc.orbit.a_m - SGP4_RE_KM * 1e3, 550e3, 15e3);
    /* one orbit of duration: the period of those elements */
    ck_near(rc.duration_s, 2.0 * TEST_PI / orbit_mean_motion(pc.orbit.a_m), 1e-9);
}
END_TEST

START_TEST(test_scenario_tle_file)
{
    char path[] = "/tmp/tle_XXXXXX";
    int fd = mkstemp(path);
    ck_assert(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fprintf(f, "SSO-TEST\r\n%s\r\n%s\r\n", L1_SSO, L2_SSO);
    fclose(f);
    char text[512];
    snprintf(text, sizeof text, "orbit.tle_file = %s\n", path);
    ck_assert_msg(parse(text) == 0, "%s", err);
    ck_assert(pc.tle_given);
    ck_near(pc.orbit.epoch_jd, 2461042.0, 1e-9);
    ck_assert_str_eq(pc.tle_line[1], L2_SSO);
    /* a file with one line only */
    f = fopen(path, "w");
    fprintf(f, "%s\n", L1_SSO);
    fclose(f);
    ck_assert_int_eq(parse(text), -1);
    ck_assert_msg(strstr(err, "t.scn:1: orbit.tle_file:") && strstr(err, "fewer than two"), "%s",
                  err);
    unlink(path);
    ck_assert_int_eq(parse(text), -1);
    ck_assert_msg(strstr(err, "cannot open"), "%s", err);
}
END_TEST

START_TEST(test_scenario_tle_errors)
{
    char text[1024];
    /* the reason, with the file, line and key */
    snprintf(text, sizeof text, "\norbit.tle = %s | %s\n", with(L1_SSO, 69, '0', 0), L2_SSO);
    ck_assert_int_eq(parse(text), -1);
    ck_assert_msg(strstr(err, "t.scn:2: orbit.tle: TLE line 1: bad checksum"), "%s", err);
    snprintf(text, sizeof text, "orbit.tle = %s | %.40s\n", L1_SSO, L2_SSO);
    ck_assert_int_eq(parse(text), -1);
    ck_assert_msg(strstr(err, "t.scn:1: orbit.tle: TLE line 2: bad length"), "%s", err);
    snprintf(text, sizeof text, "orbit.tle = %s | %s\n", L1_SSO, with(L2_SSO, 12, 'Z', 1));
    ck_assert_int_eq(parse(text), -1);
    ck_assert_msg(strstr(err, "orbit.tle: TLE line 2: bad field"), "%s", err);
    snprintf(text, sizeof text, "orbit.tle = %s %s\n", L1_SSO, L2_SSO);
    ck_assert_int_eq(parse(text), -1);
    ck_assert_msg(strstr(err, "t.scn:1: orbit.tle: expected '<line 1> | <line 2>'"), "%s", err);
    /* an element key beside the TLE contradicts it; the TLE and its file form are one setting */
    snprintf(text, sizeof text, "orbit.tle = %s | %s\norbit.inclination = 98 deg\n", L1_SSO, L2_SSO);
    ck_assert_int_eq(parse(text), -1);
    ck_assert_msg(strstr(err, "t.scn:2: orbit.inclination: conflicts with the TLE at t.scn:1"),
                  "%s", err);
    snprintf(text, sizeof text, "orbit.epoch = 2461041.5 jd\norbit.tle = %s | %s\n", L1_SSO, L2_SSO);
    ck_assert_int_eq(parse(text), -1);
    ck_assert_msg(strstr(err, "t.scn:1: orbit.epoch: conflicts"), "%s", err);
    snprintf(text, sizeof text, "orbit.tle = %s | %s\norbit.tle_file = x.tle\n", L1_SSO, L2_SSO);
    ck_assert_int_eq(parse(text), -1);
    ck_assert_msg(strstr(err, "t.scn:2: orbit.tle_file: orbit.tle set twice"), "%s", err);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sgp4");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_vallado_00005);
    tcase_add_test(tc, test_refused_tles);
    tcase_add_test(tc, test_deep_space_refused);
    tcase_add_test(tc, test_gmst82);
    tcase_add_test(tc, test_teme_to_N_keeps_earth_fixed);
    tcase_add_test(tc, test_rv_round_trip);
    tcase_add_test(tc, test_rv_degenerate);
    tcase_add_test(tc, test_scenario_tle);
    tcase_add_test(tc, test_scenario_tle_file);
    tcase_add_test(tc, test_scenario_tle_errors);
    suite_add_tcase(s, tc);
    return s;
}
