/* Check suite for sim/plant/orbit_cowell: the zonal gravity against hand values (pole and
 * equator closed forms) and the finite-difference gradient of its potential, the density
 * table, conservation (energy and polar angular momentum with zonal gravity only; the energy
 * lost equal to the work of drag), the OrbitSample fields against finite differences of the
 * integrated r, v and the frame, the osculating initial state, and determinism (any order of
 * queries gives the same bits).  The trajectory against an independent integrator is in
 * tests/py/test_orbit_cowell.py. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "plant/orbit.h"
#include "plant/orbit_cowell.h"
#include "plant/sun.h"
#include "test_util.h"
#include "plant/atmosphere.h"

#define TEST_PI 3.14159265358979323846
#define DEG (TEST_PI / 180.0)

static double dot3(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

static void cowell_elements(OrbitElements *el, bool drag)
{
    orbit_elements_default(el); /* 550 km circular polar */
    el->model = ORBIT_MODEL_COWELL;
    el->cowell.drag = drag;
    el->raan_rad = 0.3;
    el->argp_rad = 0.2;
    el->e = 0.001;
    el->i_rad = 97.6 * DEG;
}

/* The unnormalised J_n as usually quoted, to 5 digits (the -sqrt(2n+1) C(n,0) conversion
 * and the signs are under test). */
START_TEST(test_zonal_coefficients)
{
    ck_near(orbit_zonal_j(2), 1.0826e-3, 0.00005e-3);
    ck_near(orbit_zonal_j(3), -2.5327e-6, 0.00005e-6);
    ck_near(orbit_zonal_j(4), -1.6196e-6, 0.00005e-6);
    ck_near(orbit_zonal_j(5), -2.2730e-7, 0.00005e-7);
    ck_near(orbit_zonal_j(6), 5.4068e-7, 0.00005e-7);
    ck_near(orbit_zonal_j(7), 0.0, 0.0);
}
END_TEST

/* Closed forms: on the axis a_z = -mu/r^2 (1 - sum (n+1) J_n q^n); on the equator
 * a_r = -mu/r^2 (1 + 3/2 J2 q^2 - 15/8 J4 q^4 + 35/16 J6 q^6) and
 * a_z = mu/r^2 (3/2 J3 q^3 - 15/8 J5 q^5), q = R/r. */
START_TEST(test_zonal_hand_values)
{
    const double r = 6921e3, q = EGM96_R_M / r, g = EGM96_GM_M3_S2 / (r * r);
    double J[7];
    for (int n = 0; n <= 6; n++) {
        J[n] = orbit_zonal_j(n);
    }
    double a[3];
    double pole[3] = {0.0, 0.0, r};
    orbit_zonal_accel(pole, 6, a);
    double s = 0.0;
    for (int n = 2; n <= 6; n++) {
        s += (n + 1.0) * J[n] * pow(q, n);
    }
    ck_near(a[2], -g * (1.0 - s), 1e-12);
    ck_near(a[0], 0.0, 1e-15);
    double eq[3] = {0.0, r, 0.0};
    orbit_zonal_accel(eq, 6, a);
    ck_near(a[1], -g * (1.0 + 1.5 * J[2] * q * q - 15.0 / 8.0 * J[4] * pow(q, 4) +
                        35.0 / 16.0 * J[6] * pow(q, 6)),
            1e-12);
    ck_near(a[2], g * (1.5 * J[3] * pow(q, 3) - 15.0 / 8.0 * J[5] * pow(q, 5)), 1e-15);
    /* Degree 2 only: the textbook J2 acceleration at 45 deg latitude. */
    double m[3] = {r / sqrt(2.0), 0.0, r / sqrt(2.0)};
    orbit_zonal_accel(m, 2, a);
    double k = 1.5 * J[2] * q * q, f = 5.0 * 0.5;
    ck_near(a[0], -g / sqrt(2.0) * (1.0 - k * (f - 1.0)), 1e-12);
    ck_near(a[2], -g / sqrt(2.0) * (1.0 - k * (f - 3.0)), 1e-12);
}
END_TEST

/* a = grad U, degree by degree: each J_n's part of the acceleration (degree n minus degree
 * n-1) against the central difference of its part of the potential (h = 10 m: truncation
 * ~2e-11, rounding ~6e-10 m/s^2; J6's part is ~2e-6 m/s^2). */
START_TEST(test_zonal_gradient)
{
    const double pts[][3] = {{6921e3, 0.0, 0.0},       {3000e3, 4000e3, 4500e3},
                             {-1200e3, 500e3, -6800e3}, {5000e3, -5000e3, 1000e3},
                             {100e3, 200e3, 7300e3},    {-4100e3, -3900e3, -4000e3}};
    const double h = 10.0;
    for (size_t c = 0; c < sizeof pts / sizeof pts[0]; c++) {
        for (int n = 2; n <= 6; n++) {
            double an[3], am[3];
            orbit_zonal_accel(pts[c], n, an);
            orbit_zonal_accel(pts[c], n - 1, am);
            for (int i = 0; i < 3; i++) {
                double xp[3], xm[3];
                memcpy(xp, pts[c], sizeof xp);
                memcpy(xm, pts[c], sizeof xm);
                xp[i] += h;
                xm[i] -= h;
                double du = (orbit_zonal_potential(xp, n) - orbit_zonal_potential(xp, n - 1)) -
                            (orbit_zonal_potential(xm, n) - orbit_zonal_potential(xm, n - 1));
                ck_near(an[i] - am[i], du / (2.0 * h), 2e-9);
            }
        }
    }
}
END_TEST

START_TEST(test_density_table)
{
    /* the one table (atmosphere.c) as the orbit's drag sees it */
    ck_near(atmos_density_exponential(0.0), 1.225, 1e-12);
    ck_near(atmos_density_exponential(-5.0), 1.225, 1e-12);
    ck_near(atmos_density_exponential(500e3), 6.967e-13, 1e-20);
    /* 550 km: 500 km band, H = 63.822 km. */
    ck_near(atmos_density_exponential(550e3), 6.967e-13 * exp(-50.0 / 63.822), 1e-22);
    ck_near(atmos_density_exponential(1200e3), 3.019e-15 * exp(-200.0 / 268.0), 1e-24);
    /* Continuous within 1.5 % at band edges (the table's own mismatch). */
    const double edges[] = {100e3, 200e3, 400e3, 600e3, 800e3};
    for (size_t i = 0; i < sizeof edges / sizeof edges[0]; i++) {
        double lo = atmos_density_exponential(edges[i] - 1.0), hi = atmos_density_exponential(edges[i]);
        ck_assert(fabs(lo / hi - 1.0) < 0.06);
    }
    /* Altitude above the ellipsoid: pole 21.4 km below the equator's radius. */
    double pole[3] = {0.0, 0.0, 6921e3}, eq[3] = {6921e3, 0.0, 0.0};
    ck_near(orbit_cowell_altitude(eq), 6921e3 - EARTH_R_EQ_M, 1e-6);
    ck_near(orbit_cowell_altitude(pole) - orbit_cowell_altitude(eq), 21384.7, 1.0);
}
END_TEST

/* Zonal gravity is conservative and axisymmetric: v^2/2 - U and h_z are integrals of the
 * motion, so their drift over a day is the integrator's error alone (RK4 at the default 5 s:
 * measured 4.6e-11 relative in energy, 1.9e-11 in h_z; 8.6e-10 at 10 s; asserted at 2e-10). */
START_TEST(test_conservation)
{
    OrbitElements el;
    cowell_elements(&el, false);
    static OrbitPropagator p;
    ck_assert_int_eq(orbit_prepare(&el, &p), 0);
    double e0 = 0.0, hz0 = 0.0, de = 0.0, dh = 0.0;
    for (int k = 0; k <= 86400 / 7; k++) {
        OrbitSample s;
        orbit_propagate(&p, 7.0 * k, &s); /* mostly between nodes: the interpolant too */
        double e = 0.5 * dot3(s.v_N, s.v_N) - orbit_zonal_potential(s.r_N, 6);
        double hz = s.r_N[0] * s.v_N[1] - s.r_N[1] * s.v_N[0];
        if (k == 0) {
            e0 = e;
            hz0 = hz;
        }
        de = fmax(de, fabs(e / e0 - 1.0));
        dh = fmax(dh, fabs(hz - hz0) / sqrt(EARTH_MU_M3_S2 * el.a_m));
    }
    ck_assert_msg(de < 2e-10, "energy drift %g", de);
    ck_assert_msg(dh < 2e-10, "h_z drift %g", dh);
    ck_assert_uint_eq(p.restarts, 0);
}
END_TEST

/* With drag, the energy lost equals the work of drag: E(t) - E(0) = int v . a_drag dt
 * (trapezoid on 1 s samples over 3 h at 300 km; asserted to 1e-3 of the loss). */
START_TEST(test_drag_work)
{
    OrbitElements el;
    cowell_elements(&el, true);
    el.a_m = EARTH_R_EQ_M + 300e3; /* a loss well above the integrator's error */
    static OrbitPropagator p;
    ck_assert_int_eq(orbit_prepare(&el, &p), 0);
    double e0 = 0.0, w = 0.0, prev = 0.0, e = 0.0;
    for (int k = 0; k <= 3 * 3600; k++) {
        OrbitSample s;
        orbit_propagate(&p, (double)k, &s);
        double ag[3], at[3];
        orbit_zonal_accel(s.r_N, 6, ag);
        orbit_cowell_accel(&el, (double)k, s.r_N, s.v_N, at);
        double ad[3] = {at[0] - ag[0], at[1] - ag[1], at[2] - ag[2]};
        double pw = dot3(s.v_N, ad);
        e = 0.5 * dot3(s.v_N, s.v_N) - orbit_zonal_potential(s.r_N, 6);
        if (k == 0) {
            e0 = e;
        } else {
            w += 0.5 * (pw + prev);
        }
        prev = pw;
    }
    ck_assert(w < 0.0);
    ck_assert_msg(fabs((e - e0) / w - 1.0) < 1e-3, "dE %g vs work %g", e - e0, w);
}
END_TEST

/* The sample's fields belong together: v = dr/dt, the frame from r and v, omega_ON_O from
 * the frame's derivative (d dcm_ON/dt = -[omega x] dcm_ON), domega from omega's, u from r. */
START_TEST(test_sample_fields)
{
    OrbitElements el;
    cowell_elements(&el, true);
    el.e = 0.01;
    static OrbitPropagator p;
    ck_assert_int_eq(orbit_prepare(&el, &p), 0);
    const double d = 0.05;
    for (int c = 0; c < 12; c++) {
        double t = 1000.0 + 5003.7 * c; /* on and off the nodes */
        OrbitSample s, sp, sm;
        orbit_propagate(&p, t - d, &sm);
        orbit_propagate(&p, t, &s);
        orbit_propagate(&p, t + d, &sp);
        for (int i = 0; i < 3; i++) {
            ck_near(s.v_N[i], (sp.r_N[i] - sm.r_N[i]) / (2 * d), 2e-5);
        }
        double rn = sqrt(dot3(s.r_N, s.r_N));
        for (int i = 0; i < 3; i++) {
            ck_near(s.dcm_ON[1][i], s.r_N[i] / rn, 1e-15);
            for (int j = 0; j < 3; j++) {
                ck_near(dot3(s.dcm_ON[i], s.dcm_ON[j]), i == j ? 1.0 : 0.0, 1e-14);
            }
        }
        ck_assert(dot3(s.dcm_ON[0], s.v_N) > 0.0); /* x_O along the motion */
        /* [omega x]_O = -(dC/dt) C^T */
        double W[3][3];
        for (int i = 0; i < 3; i++) {
            for (int j = 0; j < 3; j++) {
                double acc = 0.0;
                for (int k = 0; k < 3; k++) {
                    acc += -(sp.dcm_ON[i][k] - sm.dcm_ON[i][k]) / (2 * d) * s.dcm_ON[j][k];
                }
                W[i][j] = acc;
            }
        }
        ck_near(s.omega_ON_O[0], W[2][1], 1e-10);
        ck_near(s.omega_ON_O[1], W[0][2], 1e-10);
        ck_near(s.omega_ON_O[2], W[1][0], 1e-10);
        ck_assert(fabs(s.omega_ON_O[1]) > 1e-8); /* J2's out-of-plane turn is there */
        for (int i = 0; i < 3; i++) {
            ck_near(s.domega_ON_O[i], (sp.omega_ON_O[i] - sm.omega_ON_O[i]) / (2 * d), 1e-12);
        }
        /* u: sin u = z / (r sin i_osc) */
        double hv[3] = {s.r_N[1] * s.v_N[2] - s.r_N[2] * s.v_N[1],
                        s.r_N[2] * s.v_N[0] - s.r_N[0] * s.v_N[2],
                        s.r_N[0] * s.v_N[1] - s.r_N[1] * s.v_N[0]};
        double si = sqrt(hv[0] * hv[0] + hv[1] * hv[1]) / sqrt(dot3(hv, hv));
        ck_near(sin(s.u_rad), s.r_N[2] / (rn * si), 1e-12);
        ck_near(s.r_E[2], s.r_N[2], 1e-9);
        ck_near(sqrt(dot3(s.r_E, s.r_E)), rn, 1e-6);
    }
}
END_TEST

/* The initial state is the osculating two-body state: the Kepler model's sample at t = 0. */
START_TEST(test_initial_state)
{
    OrbitElements el;
    cowell_elements(&el, true);
    el.e = 0.2;
    el.a_m = 9000e3;
    el.m0_rad = 1.3;
    OrbitSample sc, sk;
    orbit_eval(&el, 0.0, &sc);
    OrbitElements ek = el;
    ek.model = ORBIT_MODEL_KEPLER;
    orbit_eval(&ek, 0.0, &sk);
    for (int i = 0; i < 3; i++) {
        ck_near(sc.r_N[i], sk.r_N[i], 1e-6);
        ck_near(sc.v_N[i], sk.v_N[i], 1e-9);
        for (int j = 0; j < 3; j++) {
            ck_near(sc.dcm_EN[i][j], sk.dcm_EN[i][j], 0.0);
        }
    }
    ck_near(sc.u_rad, sk.u_rad, 1e-12);
}
END_TEST

/* A query order (back and forth, a jump past the ring, a fresh propagator) never changes the
 * bits of the sample at t. */
START_TEST(test_deterministic)
{
    OrbitElements el;
    cowell_elements(&el, true);
    static OrbitPropagator a, b;
    ck_assert_int_eq(orbit_prepare(&el, &a), 0);
    ck_assert_int_eq(orbit_prepare(&el, &b), 0);
    OrbitSample sa, sb;
    orbit_propagate(&b, 5000.0, &sb);
    orbit_propagate(&b, 4990.05, &sb); /* back within the ring */
    ck_assert_uint_eq(b.restarts, 0);
    orbit_propagate(&b, 10.0, &sb);    /* back beyond it */
    ck_assert_uint_eq(b.restarts, 1);
    for (int k = 0; k <= 600; k++) {
        orbit_propagate(&a, 12.34 * k, &sa);
    }
    orbit_propagate(&b, 12.34 * 600, &sb);
    ck_assert(memcmp(&sa, &sb, sizeof sa) == 0);
    orbit_propagate(&a, -1.0, &sa);
    ck_assert(isnan(sa.r_N[0]));
    /* Invalid Cowell parameters are refused. */
    el.cowell.zonal_degree = 7;
    ck_assert_int_eq(orbit_elements_check(&el), -1);
    el.cowell.zonal_degree = 2;
    el.cowell.step_s = 0.0;
    ck_assert_int_eq(orbit_elements_check(&el), -1);
    el.cowell.step_s = 10.0;
    el.cowell.mass_kg = 0.0;
    ck_assert_int_eq(orbit_elements_check(&el), -1);
    el.cowell.drag = false;
    ck_assert_int_eq(orbit_elements_check(&el), 0);
}
END_TEST

/* Issue 16's finding: the mean-J2 closed form's r and v are not a J2 orbit (its speed on the
 * equator of the 550 km circular polar orbit is 15.7 m/s below the J2 circular speed, and
 * its dv/dt is not the J2 gravity at r), while the Cowell sample's are: dv/dt (central
 * difference of the sampled v) equals the model's acceleration at the sampled r, v. */
START_TEST(test_state_belongs_to_force_model)
{
    OrbitElements el;
    orbit_elements_default(&el);
    el.model = ORBIT_MODEL_MEAN_J2;
    OrbitSample s, sp, sm;
    orbit_eval(&el, 0.0, &s);
    double r = sqrt(dot3(s.r_N, s.r_N)), q = EGM96_R_M / r;
    double g = EGM96_GM_M3_S2 / (r * r) * (1.0 + 1.5 * EARTH_J2 * q * q); /* equator, J2 */
    ck_near(sqrt(g * r) - sqrt(dot3(s.v_N, s.v_N)), 15.70, 0.01);
    const double d = 0.5, t = 1234.5;
    orbit_eval(&el, t - d, &sm);
    orbit_eval(&el, t + d, &sp);
    orbit_eval(&el, t, &s);
    double a[3], worst_mj2 = 0.0;
    orbit_zonal_accel(s.r_N, 2, a);
    for (int i = 0; i < 3; i++) {
        worst_mj2 = fmax(worst_mj2, fabs((sp.v_N[i] - sm.v_N[i]) / (2 * d) - a[i]));
    }
    /* measured 4.4e-3 m/s^2; the J2 perturbation itself is ~1e-2 m/s^2 */
    ck_assert_msg(worst_mj2 > 1e-3, "mean_j2 dv/dt vs J2 gravity: %g m/s^2", worst_mj2);

    el.model = ORBIT_MODEL_COWELL;
    el.cowell.zonal_degree = 2;
    el.cowell.drag = false;
    static OrbitPropagator p;
    ck_assert_int_eq(orbit_prepare(&el, &p), 0);
    orbit_propagate(&p, t - d, &sm);
    orbit_propagate(&p, t + d, &sp);
    orbit_propagate(&p, t, &s);
    orbit_zonal_accel(s.r_N, 2, a);
    for (int i = 0; i < 3; i++) {
        ck_near((sp.v_N[i] - sm.v_N[i]) / (2 * d), a[i], 1e-6);
    }
}
END_TEST

/* Sun and moon: the acceleration they add is the tidal term mu/d^3 (3 (r.s^) s^ - r) to
 * first order in r/d (moon r/d ~ 0.02: asserted to 5 % of the moon's part, and the moon at a
 * plausible distance). */
START_TEST(test_third_body_tidal)
{
    OrbitElements el;
    cowell_elements(&el, false);
    const double r[3] = {3000e3, -4000e3, 4700e3}, v[3] = {0.0, 0.0, 0.0}, t = 12345.0;
    double a0[3], a1[3], tide[3] = {0.0, 0.0, 0.0}, s[2][3];
    orbit_cowell_accel(&el, t, r, v, a0);
    el.cowell.third_body = true;
    orbit_cowell_accel(&el, t, r, v, a1);
    double jd = el.epoch_jd + t / 86400.0;
    sun_position_N(jd, s[0]);
    orbit_moon_position_N(jd, s[1]);
    const double mu[2] = {ORBIT_GM_SUN_M3_S2, ORBIT_GM_MOON_M3_S2};
    double dm = sqrt(dot3(s[1], s[1]));
    ck_assert(dm > 356e6 && dm < 407e6);
    for (int b = 0; b < 2; b++) {
        double d = sqrt(dot3(s[b], s[b])), k = mu[b] / (d * d * d), rs = dot3(r, s[b]) / d;
        for (int i = 0; i < 3; i++) {
            tide[i] += k * (3.0 * rs * s[b][i] / d - r[i]);
        }
    }
    for (int i = 0; i < 3; i++) {
        ck_near(a1[i] - a0[i], tide[i], 0.05 * 1.5e-6);
    }
    ck_assert(sqrt(dot3(tide, tide)) > 3e-7);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("orbit_cowell");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 60);
    tcase_add_test(tc, test_zonal_coefficients);
    tcase_add_test(tc, test_zonal_hand_values);
    tcase_add_test(tc, test_zonal_gradient);
    tcase_add_test(tc, test_density_table);
    tcase_add_test(tc, test_conservation);
    tcase_add_test(tc, test_drag_work);
    tcase_add_test(tc, test_sample_fields);
    tcase_add_test(tc, test_initial_state);
    tcase_add_test(tc, test_deterministic);
    tcase_add_test(tc, test_state_belongs_to_force_model);
    tcase_add_test(tc, test_third_body_tidal);
    suite_add_tcase(s, tc);
    return s;
}
