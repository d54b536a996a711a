/* Check suite for sim/plant/geomag: IGRF-14 against ppigrf (independent implementation),
 * dipole physics, the paper's eq. 4, and the coefficient file loader's errors. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "golden_igrf.h"
#include "plant/geomag.h"
#include "plant/orbit.h"
#include "test_util.h"

#define IGRF_PATH "sim/data/igrf14coeffs.txt"
#define TEST_PI 3.14159265358979323846
#define DEG (TEST_PI / 180.0)

static GeomagModel model; /* large: keep off the stack */

static void load(GeomagModel *m, double year, int nmax)
{
    char err[256];
    int rc = geomag_load_igrf(m, IGRF_PATH, year, nmax, err, sizeof err);
    ck_assert_msg(rc == 0, "load failed: %s", err);
}

static void sph_to_cart(double r, double colat, double lon, double out[3])
{
    out[0] = r * sin(colat) * cos(lon);
    out[1] = r * sin(colat) * sin(lon);
    out[2] = r * cos(colat);
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

/* ppigrf's geocentric (Br, Btheta, Bphi) -> NED, compared with both C paths: the spherical
 * helper and the Cartesian Earth-fixed field projected on the local axes.  Pass 0 uses the
 * calendar decimal year (what the plant uses: <= 1 nT, the bound); pass 1 the decimal
 * year matching ppigrf's time interpolation, isolating the spatial sum (1e-6 nT). */
START_TEST(test_igrf_vs_ppigrf_geocentric)
{
    for (int pass = 0; pass < 2; pass++) {
        double year = -1.0, max_err = 0.0, max_err_e = 0.0;
        double tol = pass == 0 ? 1.0 : 1e-6;
        for (int i = 0; i < GOLDEN_IGRF_N; i++) {
            const double *g = golden_igrf_gc[i];
            double y = pass == 0 ? g[0] : g[7];
            if (y != year) {
                year = y;
                load(&model, year, 13);
            }
            double ned[3];
            geomag_field_ned_geocentric(&model, g[1], g[2], g[3], ned);
            double ref[3] = {-g[5], g[6], -g[4]};
            double r_E[3], b_E[3];
            sph_to_cart(g[1] * 1e3, g[2], g[3], r_E);
            geomag_field_E(&model, r_E, b_E);
            double ct = cos(g[2]), st = sin(g[2]), cp = cos(g[3]), sp = sin(g[3]);
            double nE[3] = {-ct * cp, -ct * sp, st}, eE[3] = {-sp, cp, 0.0},
                   dE[3] = {-st * cp, -st * sp, -ct};
            double ned_e[3] = {0, 0, 0};
            for (int k = 0; k < 3; k++) {
                ned_e[0] += 1e9 * nE[k] * b_E[k];
                ned_e[1] += 1e9 * eE[k] * b_E[k];
                ned_e[2] += 1e9 * dE[k] * b_E[k];
            }
            for (int k = 0; k < 3; k++) {
                max_err = fmax(max_err, fabs(ned[k] - ref[k]));
                max_err_e = fmax(max_err_e, fabs(ned_e[k] - ref[k]));
                ck_assert_msg(fabs(ned[k] - ref[k]) <= tol && fabs(ned_e[k] - ref[k]) <= tol,
                              "pass %d point %d comp %d: C %.9f / %.9f, ppigrf %.9f nT", pass,
                              i, k, ned[k], ned_e[k], ref[k]);
            }
        }
        fprintf(stderr, "IGRF vs ppigrf at %d points (%s): max |dB| %.3g nT (spherical), "
                        "%.3g nT (Earth-fixed)\n", GOLDEN_IGRF_N,
                pass == 0 ? "calendar decimal year" : "ppigrf-equivalent year", max_err,
                max_err_e);
    }
}
END_TEST

START_TEST(test_igrf_geodetic_vs_ppigrf)
{
    for (int pass = 0; pass < 2; pass++) {
        double max_err = 0.0;
        double tol = pass == 0 ? 1.0 : 1e-3;
        for (int i = 0; i < GOLDEN_IGRF_GEOD_N; i++) {
            const double *g = golden_igrf_geod[i];
            load(&model, pass == 0 ? g[0] : g[7], 13);
            double ned[3];
            geomag_field_ned_geodetic(&model, g[1], g[2], g[3], ned);
            for (int k = 0; k < 3; k++) {
                max_err = fmax(max_err, fabs(ned[k] - g[4 + k]));
                ck_assert_msg(fabs(ned[k] - g[4 + k]) <= tol, "pass %d site %d comp %d: %.6f vs %.6f nT",
                              pass, i, k, ned[k], g[4 + k]);
            }
            if (i == 0 && pass == 0) {
                double h = hypot(ned[0], ned[1]);
                fprintf(stderr, "Moscow %.4f: |B| %.1f nT, declination %.2f deg, inclination %.2f deg\n",
                        g[0], norm3(ned), atan2(ned[1], ned[0]) / DEG, atan2(ned[2], h) / DEG);
            }
        }
        fprintf(stderr, "IGRF geodetic vs ppigrf at %d sites (pass %d): max |dB| %.3g nT\n",
                GOLDEN_IGRF_GEOD_N, pass, max_err);
    }
}
END_TEST

/* The shipped table itself: at an epoch the model is the table's column; after 2025 it is the
 * 2025 model plus the IAGA secular variation (g10: -29350.0 nT, SV +12.6 nT/yr). */
START_TEST(test_igrf_time_interpolation)
{
    load(&model, 2020.0, 13);
    ck_near(model.g[1][0], -29403.41, 1e-9);
    ck_near(model.h[1][1], 4653.35, 1e-9);
    load(&model, 2022.5, 13);
    ck_near(model.g[1][0], 0.5 * (-29403.41 - 29350.0), 1e-9);
    load(&model, 2027.5, 13);
    ck_near(model.g[1][0], -29350.0 + 2.5 * 12.6, 1e-9);
    ck_near(model.h[1][1], 4545.5 + 2.5 * (4438.0 - 4545.5) / 5.0, 1e-9);
    ck_near(model.h[1][0], 0.0, 0.0);
    ck_near(model.decimal_year, 2027.5, 0.0);
    load(&model, 2027.5, 8);
    ck_assert_int_eq(model.nmax, 8);
    ck_near(model.g[9][0], 0.0, 0.0); /* truncated */
}
END_TEST

START_TEST(test_tilted_equals_igrf_degree1)
{
    static GeomagModel m1;
    load(&model, 2026.3, 13);
    model.kind = GEOMAG_TILTED_DIPOLE;
    load(&m1, 2026.3, 1);
    double rng = 0.37;
    for (int i = 0; i < 200; i++) {
        rng = fmod(rng * 97.31 + 0.123, 1.0);
        double r = 6371e3 + 3000e3 * rng;
        double colat = acos(1.0 - 2.0 * fmod(rng * 7.77, 1.0));
        double lon = 2.0 * TEST_PI * fmod(rng * 13.13, 1.0);
        double r_E[3], b_t[3], b_1[3];
        sph_to_cart(r, colat, lon, r_E);
        geomag_field_E(&model, r_E, b_t);
        geomag_field_E(&m1, r_E, b_1);
        for (int k = 0; k < 3; k++) {
            ck_near(b_t[k], b_1[k], 1e-12 * norm3(b_1) + 1e-18);
        }
    }
    /* And against ppigrf truncated at degree 1. */
    for (int i = 0; i < GOLDEN_IGRF_DIP_N; i++) {
        const double *g = golden_igrf_dip[i];
        load(&model, g[0], 13);
        model.kind = GEOMAG_TILTED_DIPOLE;
        double r_E[3], b_E[3];
        sph_to_cart(g[1] * 1e3, g[2], g[3], r_E);
        geomag_field_E(&model, r_E, b_E);
        double ct = cos(g[2]), st = sin(g[2]), cp = cos(g[3]), sp = sin(g[3]);
        double br = 1e9 * (st * cp * b_E[0] + st * sp * b_E[1] + ct * b_E[2]);
        double bt = 1e9 * (ct * cp * b_E[0] + ct * sp * b_E[1] - st * b_E[2]);
        double bp = 1e9 * (-sp * b_E[0] + cp * b_E[1]);
        ck_near(br, g[4], 0.5);
        ck_near(bt, g[5], 0.5);
        ck_near(bp, g[6], 0.5);
    }
}
END_TEST

/* A centred dipole's field on its axis is twice the field on its equator at the same radius:
 * for the tilted dipole (axis along -G) and for the paper's axial dipole. */
START_TEST(test_dipole_pole_twice_equator)
{
    load(&model, 2025.0, 13);
    model.kind = GEOMAG_TILTED_DIPOLE;
    double gv[3] = {model.g[1][1], model.h[1][1], model.g[1][0]};
    double gn = norm3(gv);
    double ax[3] = {-gv[0] / gn, -gv[1] / gn, -gv[2] / gn};
    /* A unit vector normal to the axis. */
    double eq[3] = {ax[1], -ax[0], 0.0};
    double en = norm3(eq);
    for (int k = 0; k < 3; k++) {
        eq[k] /= en;
    }
    for (double r = 6371e3; r < 2e7; r *= 1.7) {
        double rp[3] = {r * ax[0], r * ax[1], r * ax[2]}, re[3] = {r * eq[0], r * eq[1], r * eq[2]};
        double bp[3], be[3];
        geomag_field_E(&model, rp, bp);
        geomag_field_E(&model, re, be);
        ck_near(norm3(bp) / norm3(be), 2.0, 1e-12);
        /* 1/r^3 law against the analytic equatorial value |G| (a/r)^3. */
        double a = GEOMAG_IGRF_A_KM * 1e3;
        ck_near(norm3(be), 1e-9 * gn * pow(a / r, 3), 1e-12 * norm3(be));
    }
    geomag_init_paper_dipole(&model, 3.0e-5);
    double rp[3] = {0, 0, 7000e3}, re[3] = {7000e3 / sqrt(2.0), -7000e3 / sqrt(2.0), 0};
    double bp[3], be[3];
    geomag_field_E(&model, rp, bp);
    geomag_field_E(&model, re, be);
    ck_near(norm3(bp) / norm3(be), 2.0, 1e-12);
    /* North pole: field points down (into the Earth); equator: points north (+z). */
    ck_assert(bp[2] < 0.0);
    ck_assert(be[2] > 0.0);
}
END_TEST

/* Eq. 4: |B| = B0 (R_E/R)^3 sqrt(1 + 3 sin^2 u sin^2 i) along the orbit, from u and i. */
START_TEST(test_paper_dipole_magnitude)
{
    const double b0 = GEOMAG_B0_IGRF2025_T;
    geomag_init_paper_dipole(&model, b0);
    double incs[3] = {90.0 * DEG, 51.6 * DEG, 97.5 * DEG};
    for (int c = 0; c < 3; c++) {
        OrbitElements el;
        orbit_elements_default(&el);
        el.i_rad = incs[c];
        el.raan_rad = 0.7 * c;
        el.argp_rad = 0.3;
        for (double t = 0.0; t < 6000.0; t += 137.0) {
            OrbitSample s;
            orbit_eval(&el, t, &s);
            double b_N[3];
            geomag_field_N(&model, &el, &s, b_N);
            double rr = norm3(s.r_N);
            double su = sin(s.u_rad), si = sin(el.i_rad);
            double expect = b0 * pow(EARTH_R_MEAN_M / rr, 3) * sqrt(1.0 + 3.0 * su * su * si * si);
            ck_near(norm3(b_N), expect, 1e-12 * expect);
            /* The closed form in O equals the N-frame field rotated by dcm_ON. */
            double b_O[3];
            geomag_paper_dipole_O(b0, rr, s.u_rad, el.i_rad, b_O);
            for (int k = 0; k < 3; k++) {
                double bo = s.dcm_ON[k][0] * b_N[0] + s.dcm_ON[k][1] * b_N[1] +
                            s.dcm_ON[k][2] * b_N[2];
                ck_near(b_O[k], bo, 1e-12 * expect);
            }
        }
    }
    /* The paper's full-scale induction 4.5e-5 T is the polar value at 550 km. */
    OrbitElements el;
    orbit_elements_default(&el);
    OrbitSample s;
    orbit_eval(&el, 0.25 * 2.0 * TEST_PI / orbit_mean_motion(el.a_m), &s);
    double b_N[3];
    geomag_field_N(&model, &el, &s, b_N);
    ck_near(norm3(b_N), 4.5e-5, 0.15e-5);
}
END_TEST

/* Exactly over a geographic pole the spherical form has sin(theta) = 0: the field must be
 * finite and continuous with its neighbours (the default polar orbit passes there). */
START_TEST(test_igrf_pole_regular)
{
    load(&model, 2026.0, 13);
    double r = 6921e3;
    for (int pole = 0; pole < 2; pole++) {
        double zs = pole ? -1.0 : 1.0;
        double rp[3] = {0.0, 0.0, zs * r}, bp[3];
        geomag_field_E(&model, rp, bp);
        for (int j = 0; j < 4; j++) {
            double lon = j * 1.7, d = 1e-9; /* 7 mm off the axis */
            double rn[3] = {r * sin(d) * cos(lon), r * sin(d) * sin(lon), zs * r * cos(d)}, bn[3];
            geomag_field_E(&model, rn, bn);
            for (int k = 0; k < 3; k++) {
                ck_assert(isfinite(bp[k]));
                ck_near(bp[k], bn[k], 1e-13);
            }
        }
    }
}
END_TEST

/* A model whose coefficients were set by hand (no prepared tables) gives the same field. */
START_TEST(test_unprepared_model)
{
    static GeomagModel hand;
    load(&model, 2026.0, 13);
    memset(&hand, 0, sizeof hand);
    hand.kind = GEOMAG_IGRF;
    hand.nmax = 13;
    memcpy(hand.g, model.g, sizeof hand.g);
    memcpy(hand.h, model.h, sizeof hand.h);
    double ned1[3], ned2[3];
    geomag_field_ned_geocentric(&model, 6900.0, 1.1, -2.0, ned1);
    geomag_field_ned_geocentric(&hand, 6900.0, 1.1, -2.0, ned2);
    for (int k = 0; k < 3; k++) {
        ck_near(ned1[k], ned2[k], 1e-9);
    }
}
END_TEST

/* IGRF in N at an orbit sample equals the Earth-fixed field rotated by dcm_EN^T. */
START_TEST(test_field_N_rotation)
{
    load(&model, 2026.0, 13);
    OrbitElements el;
    orbit_elements_default(&el);
    el.i_rad = 1.2;
    for (double t = 0.0; t < 20000.0; t += 3001.0) {
        OrbitSample s;
        orbit_eval(&el, t, &s);
        double b_N[3], b_E[3];
        geomag_field_N(&model, &el, &s, b_N);
        geomag_field_E(&model, s.r_E, b_E);
        double era = earth_rotation_angle(el.epoch_jd + t / 86400.0);
        double c = cos(era), sn = sin(era);
        /* b_N = R3(-era) b_E, written out independently of dcm_EN. */
        ck_near(b_N[0], c * b_E[0] - sn * b_E[1], 1e-13);
        ck_near(b_N[1], sn * b_E[0] + c * b_E[1], 1e-13);
        ck_near(b_N[2], b_E[2], 1e-15);
        ck_assert(norm3(b_N) > 1.5e-5 && norm3(b_N) < 6e-5);
    }
}
END_TEST

/* ---- bad inputs ---- */

/* NaN positions and an unknown model kind give NaN fields (visible), never a crash or a
 * plausible-looking number. */
START_TEST(test_field_bad_inputs)
{
    load(&model, 2026.0, 13);
    double r_nan[3] = {NAN, 0.0, 7e6}, b[3];
    geomag_field_E(&model, r_nan, b);
    ck_assert(isnan(b[0]) && isnan(b[1]) && isnan(b[2]));
    double r_ok[3] = {7e6, 0.0, 0.0};
    model.kind = (GeomagModelKind)7;
    geomag_field_E(&model, r_ok, b);
    ck_assert(isnan(b[0]) && isnan(b[2]));
    double ned[3];
    geomag_field_ned_geocentric(&model, 7000.0, 1.0, 1.0, ned);
    ck_assert(isnan(ned[0]));
    model.kind = GEOMAG_IGRF;
    model.nmax = 99;
    geomag_field_ned_geocentric(&model, 7000.0, 1.0, 1.0, ned);
    ck_assert(isnan(ned[1]));
}
END_TEST

static char tmp_path[64];

static void write_tmp(const char *text)
{
    strcpy(tmp_path, "/tmp/plantenv_igrf_XXXXXX");
    int fd = mkstemp(tmp_path);
    ck_assert_int_ge(fd, 0);
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
}

/* Loads tmp_path, expects failure with a message containing the path and `needle`. */
static void expect_error(const char *text, const char *needle)
{
    char err[256];
    write_tmp(text);
    int rc = geomag_load_igrf(&model, tmp_path, 2026.0, 1, err, sizeof err);
    unlink(tmp_path);
    ck_assert_int_eq(rc, -1);
    ck_assert_msg(strstr(err, tmp_path) != NULL, "no file name in '%s'", err);
    ck_assert_msg(strstr(err, needle) != NULL, "'%s' not in '%s'", needle, err);
}

#define GOOD_HEAD "# test\nnmax 1\nepochs 2020.0 2025.0\nsv_until 2030.0\n"

START_TEST(test_loader_errors)
{
    char err[256];
    ck_assert_int_eq(geomag_load_igrf(&model, "/nonexistent/igrf.txt", 2026.0, 13, err,
                                      sizeof err), -1);
    ck_assert_msg(strstr(err, "/nonexistent/igrf.txt") != NULL, "%s", err);
    ck_assert_msg(strstr(err, "cannot open") != NULL, "%s", err);

    /* A minimal good file loads (so the failures below are each due to their one defect). */
    write_tmp(GOOD_HEAD "g 1 0 -29000 -29350 12.6\ng 1 1 -1400 -1410.3 10\nh 1 1 4600 4545.5 -21.5\n");
    ck_assert_int_eq(geomag_load_igrf(&model, tmp_path, 2026.0, 1, err, sizeof err), 0);
    ck_near(model.g[1][0], -29350 + 12.6, 1e-9);
    unlink(tmp_path);

    expect_error(GOOD_HEAD "g 1 0 -29000 -29350 12.6\ng 1 1 -1400 x1410.3 10\n", ":6:");
    expect_error(GOOD_HEAD "g 1 0 -29000 -29350 12.6\ng 1 1 -1400 nan 10\n", "not a finite");
    expect_error(GOOD_HEAD "g 1 0 -29000 -29350\n", ":5:");
    expect_error(GOOD_HEAD "g 1 0 -29000 -29350 12.6\ng 1 1 -1400 -1410.3 10\n", "h 1 1 missing");
    expect_error(GOOD_HEAD "g 1 0 1 2 3\ng 1 0 1 2 3\n", "duplicate");
    expect_error(GOOD_HEAD "g 2 0 1 2 3\n", "bad degree");
    expect_error(GOOD_HEAD "h 1 0 1 2 3\n", "bad degree");
    expect_error(GOOD_HEAD "g 1e300 0 1 2 3\n", "bad degree");
    expect_error(GOOD_HEAD "g 1.5 0 1 2 3\n", "bad degree");
    expect_error(GOOD_HEAD "q 1 0 1 2 3\n", "unknown keyword 'q'");
    expect_error("nmax 1\ng 1 0 1 2 3\n", "before the");
    expect_error("nmax 1\nepochs 2020 2025\ng 1 0 1 2 3\ng 1 1 1 2 3\nh 1 1 1 2 3\n", "sv_until");
    expect_error("nmax 1\nepochs 2025 2020\n", "increase");
    expect_error("nmax 99\n", "nmax");
    expect_error("", "missing 'nmax'");

    /* Out-of-range requests against the shipped file. */
    ck_assert_int_eq(geomag_load_igrf(&model, IGRF_PATH, 2031.0, 13, err, sizeof err), -1);
    ck_assert_msg(strstr(err, "outside") != NULL, "%s", err);
    ck_assert_int_eq(geomag_load_igrf(&model, IGRF_PATH, 1899.0, 13, err, sizeof err), -1);
    ck_assert_int_eq(geomag_load_igrf(&model, IGRF_PATH, NAN, 13, err, sizeof err), -1);
    ck_assert_int_eq(geomag_load_igrf(&model, IGRF_PATH, 2026.0, 14, err, sizeof err), -1);
    ck_assert_int_eq(geomag_load_igrf(&model, IGRF_PATH, 2026.0, 0, err, sizeof err), -1);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("geomag");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_igrf_vs_ppigrf_geocentric);
    tcase_add_test(tc, test_igrf_geodetic_vs_ppigrf);
    tcase_add_test(tc, test_igrf_time_interpolation);
    tcase_add_test(tc, test_tilted_equals_igrf_degree1);
    tcase_add_test(tc, test_dipole_pole_twice_equator);
    tcase_add_test(tc, test_paper_dipole_magnitude);
    tcase_add_test(tc, test_igrf_pole_regular);
    tcase_add_test(tc, test_unprepared_model);
    tcase_add_test(tc, test_field_N_rotation);
    tcase_add_test(tc, test_loader_errors);
    tcase_add_test(tc, test_field_bad_inputs);
    suite_add_tcase(s, tc);
    return s;
}
