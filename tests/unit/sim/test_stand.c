/* Check suite for sim/plant/stand: the paper's reduced stand equation integrated by RK4 against
 * its quadrature (12) computed by scipy (golden_stand.h) and by the C quadrature; the exact
 * fixed-axis equation and why it is the default; the coil as a compass needle; the site field
 * against ppigrf; parameter checks. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "golden_stand.h"
#include "plant/stand.h"
#include "test_util.h"

#define PI 3.14159265358979323846
#define DEG (PI / 180.0)
#define IGRF_PATH "sim/data/igrf14coeffs.txt"

/* The golden case: products of inertia and a tilted suspension axis. */
static void golden_params(StandParams *p, StandModel model)
{
    stand_params_default(p);
    p->j_x = GS_JX;
    p->j_y = GS_JY;
    p->j_z = GS_JZ;
    p->j_xy = GS_JXY;
    p->j_xz = GS_JXZ;
    double nn = sqrt(gs_n_raw[0] * gs_n_raw[0] + gs_n_raw[1] * gs_n_raw[1] + gs_n_raw[2] * gs_n_raw[2]);
    for (int i = 0; i < 3; i++) {
        p->n_B[i] = gs_n_raw[i] / nn;
    }
    p->model = model;
    ck_assert_int_eq(stand_params_check(p), PHYS_OK);
}

/* Integrate to t_end with steps of at most dt (last one shortened). */
static void run_to(StandState *s, const StandParams *p, const StandInputs *in, double *t,
                   double t_end, double dt)
{
    while (*t < t_end) {
        double h = fmin(dt, t_end - *t);
        ck_assert_int_eq(stand_step(s, p, in, h), PHYS_OK);
        *t += h;
        if (t_end - *t < 1e-12) {
            *t = t_end;
        }
    }
}

START_TEST(test_paper_model_matches_quadrature_12)
{
    StandParams p;
    golden_params(&p, STAND_PAPER);
    /* The C default omega0 is the python's (same formula, written twice). */
    ck_near(p.omega0_rad_s / GS_W0, 1.0, 1e-14);
    double a1, a2;
    stand_paper_coeffs(&p, &a1, &a2);
    ck_near(a1, GS_A1, 1e-15);
    ck_near(a2, GS_A2, 1e-16);
    ck_assert(fabs(a2) > 1e-3); /* the phi'^2 term is really there */
    StandInputs in;
    memset(&in, 0, sizeof in);
    in.torque_ext_B[1] = GS_M_Y;
    StandState s;
    stand_state_init(&s, &p, GS_PHI0, GS_PHIDOT0);
    double t = 0.0, worst = 0.0, worst_q = 0.0;
    for (int k = 0; k < GS_NPTS; k++) {
        run_to(&s, &p, &in, &t, gs_tau[k] / GS_W0, 0.01);
        worst = fmax(worst, fabs(s.phi_rad - gs_phi[k]));
        double tau_c = stand_paper_quadrature(a1, a2, GS_MBAR, GS_PHI0, GS_PHIDOT0 / GS_W0,
                                              gs_phi[k], 200);
        worst_q = fmax(worst_q, fabs(tau_c - gs_tau[k]) / gs_tau[k]);
    }
    ck_assert_msg(worst < 1e-9, "RK4 vs scipy quadrature: %.3g rad", worst);
    ck_assert_msg(worst_q < 1e-12, "C vs scipy quadrature: %.3g relative", worst_q);
    /* Without the a2 phi'^2 term the same torque gives a visibly different motion. */
    double tau_lin = stand_paper_quadrature(a1, 0.0, GS_MBAR, GS_PHI0, GS_PHIDOT0 / GS_W0,
                                            gs_phi[GS_NPTS - 1], 200);
    ck_assert(fabs(tau_lin - gs_tau[GS_NPTS - 1]) > 1e-3 * gs_tau[GS_NPTS - 1]);
}
END_TEST

START_TEST(test_exact_model_conserves_energy_paper_does_not)
{
    /* Torque-free turn about a fixed axis: the suspension's reaction is normal to n and to the
     * rate, does no work, so phi' is constant.  The paper's reduced equation instead gives
     * phi' = phi'0 exp(-a2 (phi - phi0)/a1): kinetic energy from nowhere.  Physics wins: the
     * default model is the exact one. */
    StandParams pe, pp;
    stand_params_default(&pe);
    ck_assert_int_eq(pe.model, STAND_EXACT);
    golden_params(&pe, STAND_EXACT);
    golden_params(&pp, STAND_PAPER);
    StandInputs in;
    memset(&in, 0, sizeof in);
    StandState se, sp;
    stand_state_init(&se, &pe, GS_PHI0, GS_PHIDOT0);
    sp = se;
    double te = 0.0, tp = 0.0;
    run_to(&se, &pe, &in, &te, 300.0, 0.01);
    run_to(&sp, &pp, &in, &tp, 300.0, 0.01);
    ck_near(se.phidot_rad_s, GS_PHIDOT0, 1e-16);
    ck_near(se.phi_rad, GS_PHI0 + GS_PHIDOT0 * 300.0, 1e-11); /* sum of 30000 steps */
    double a1, a2;
    stand_paper_coeffs(&pp, &a1, &a2);
    ck_near(sp.phidot_rad_s, GS_PHIDOT0 * exp(-a2 * (sp.phi_rad - GS_PHI0) / a1), 1e-14);
    double de = sp.phidot_rad_s * sp.phidot_rad_s / (GS_PHIDOT0 * GS_PHIDOT0) - 1.0;
    ck_assert_msg(de > 5e-3, "paper model energy change %.3g", de);
}
END_TEST

START_TEST(test_exact_model_constant_torque_parabola)
{
    StandParams p;
    golden_params(&p, STAND_EXACT);
    const double *n = p.n_B;
    /* n^T J n written out from the tensor elements -J_xy, -J_xz. */
    double jn = GS_JX * n[0] * n[0] + GS_JY * n[1] * n[1] + GS_JZ * n[2] * n[2] -
                2.0 * GS_JXY * n[0] * n[1] - 2.0 * GS_JXZ * n[0] * n[2];
    ck_near(stand_axis_inertia(&p), jn, 1e-15);
    StandInputs in;
    memset(&in, 0, sizeof in);
    in.torque_ext_B[0] = 1e-5;
    in.torque_ext_B[1] = 3e-5;
    in.torque_ext_B[2] = -2e-5;
    double alpha = (1e-5 * n[0] + 3e-5 * n[1] - 2e-5 * n[2]) / jn;
    StandState s;
    stand_state_init(&s, &p, 0.2, -0.004);
    double t = 0.0;
    run_to(&s, &p, &in, &t, 200.0, 0.01);
    ck_near(s.phi_rad, 0.2 - 0.004 * 200.0 + 0.5 * alpha * 200.0 * 200.0, 1e-11);
    ck_near(s.phidot_rad_s, -0.004 + alpha * 200.0, 1e-14);
}
END_TEST

START_TEST(test_coil_is_a_compass_needle)
{
    /* Default stand (n = y, J = 0.59, coil 1.66 A m^2): the coil's x axis swings about the
     * horizontal field direction, declination D east of North, i.e. phi_eq = -D, with
     * small-oscillation period 2 pi sqrt(J / (m B_h)). */
    StandParams p;
    stand_params_default(&p);
    ck_assert_int_eq(stand_params_check(&p), PHYS_OK);
    double bh = hypot(p.b_L_T[0], p.b_L_T[1]);
    ck_near(bh, STAND_FIELD_T * cos(72.0 * DEG), 1e-15);
    StandInputs in;
    memset(&in, 0, sizeof in);
    in.coil_dipole_Am2 = 5.0; /* above the limit: clamped to 1.66 */
    double m[3];
    stand_torque_B(&p, &in, 0.0, m);
    ck_near(m[1], -STAND_L_AM2 * p.b_L_T[1], 1e-18); /* -m B cos I sin D about the axis */
    double b[3];
    stand_field_B(&p, 0.0, b);
    ck_near(b[0], p.b_L_T[0], 1e-18); /* body x = North, y = Up, z = East at phi = 0 */
    ck_near(b[1], -p.b_L_T[2], 1e-18);
    ck_near(b[2], p.b_L_T[1], 1e-18);
    double phi_eq = -STAND_DECLINATION_DEG * DEG;
    double period = 2.0 * PI * sqrt(STAND_J_KGM2 / (STAND_L_AM2 * bh));
    StandState s;
    stand_state_init(&s, &p, phi_eq + 0.01, 0.0);
    double t = 0.0;
    run_to(&s, &p, &in, &t, 0.5 * period, 0.01);
    ck_near(s.phi_rad, phi_eq - 0.01, 2e-6); /* amplitude-dependent period: ~1e-5 relative */
    run_to(&s, &p, &in, &t, period, 0.01);
    ck_near(s.phi_rad, phi_eq + 0.01, 2e-6);
    ck_near(s.phidot_rad_s, 0.0, 1e-7);
    ck_assert(period > 900.0 && period < 1000.0); /* a slow needle: ~16 min */
}
END_TEST

START_TEST(test_coil_driven_by_duty)
{
    /* The same needle driven through the coil model: full duty at 12 V gives 0.48 A, 1.9 A m^2
     * unsaturated, so the core holds it at 1.66 A m^2 and the swing matches the ideal dipole's
     * but for the 20 ms L/R lag; the winding warms meanwhile. */
    StandParams pi, pc;
    stand_params_default(&pi);
    stand_params_default(&pc);
    pc.coil_dynamics = true;
    ck_assert_int_eq(stand_params_check(&pc), PHYS_OK);
    double phi0 = -STAND_DECLINATION_DEG * DEG + 0.01;
    StandState si, sc;
    stand_state_init(&si, &pi, phi0, 0.0);
    stand_state_init(&sc, &pc, phi0, 0.0);
    ck_near(sc.coil_temp_C, 20.0, 0.0);
    StandInputs in;
    memset(&in, 0, sizeof in);
    in.coil_dipole_Am2 = STAND_L_AM2; /* used by the ideal one */
    in.coil_duty = 1.0;               /* used by the coil model */
    in.supply_V = 12.0;
    double ti = 0.0, tc = 0.0;
    run_to(&si, &pi, &in, &ti, 200.0, 0.01);
    run_to(&sc, &pc, &in, &tc, 200.0, 0.01);
    ck_near(stand_coil_dipole(&pc, &in, &sc), STAND_L_AM2, 0.0);
    /* Quasi-steady: the current trails the warming winding by ~L/R (a few uA). */
    ck_near(sc.coil_current_A, 12.0 / coil_resistance(&pc.coil, sc.coil_temp_C), 5e-6);
    ck_assert(sc.coil_current_A * pc.coil.k_Am2_per_A > STAND_L_AM2); /* really saturated */
    /* Thermal: P/G (1 - exp(-t G/C)) with P ~ 5.6 W: ~7 degC after 200 s. */
    double rise = 12.0 * 12.0 / 25.0 / 0.1 * (1.0 - exp(-200.0 * 0.1 / 150.0));
    ck_near(sc.coil_temp_C - 20.0, rise, 0.05 * rise);
    /* A 20 ms lag against a 943 s period: phase ~1.3e-4 rad of a 0.01 rad swing. */
    ck_near(sc.phi_rad, si.phi_rad, 3e-6);
    ck_assert(fabs(sc.phi_rad - phi0) > 1e-3); /* and both did swing */
    ck_near(stand_energy(&pc, &sc), 0.5 * STAND_J_KGM2 * sc.phidot_rad_s * sc.phidot_rad_s, 1e-20);
    /* Duty 0: the current decays, the needle is free. */
    in.coil_duty = 0.0;
    run_to(&sc, &pc, &in, &tc, 201.0, 0.001);
    ck_near(sc.coil_current_A, 0.0, 1e-6);
    in.supply_V = -1.0;
    ck_assert_int_eq(stand_step(&sc, &pc, &in, 0.01), PHYS_E_INPUT);
}
END_TEST

START_TEST(test_site_field_against_ppigrf)
{
    static GeomagModel model;
    char err[256];
    ck_assert_msg(geomag_load_igrf(&model, IGRF_PATH, GS_SITE_YEAR, 13, err, sizeof err) == 0,
                  "%s", err);
    double b[3], incl;
    stand_site_field(&model, STAND_MOSCOW_LAT_DEG * DEG, STAND_MOSCOW_LON_DEG * DEG, 0.0,
                     STAND_FIELD_T, STAND_DECLINATION_DEG * DEG, b, &incl);
    /* 1 nT in 53 uT is 2e-5 rad. */
    ck_near(incl, GS_SITE_INCL_RAD, 2e-5);
    ck_near(sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]), STAND_FIELD_T, 1e-18);
    ck_near(atan2(b[1], b[0]), STAND_DECLINATION_DEG * DEG, 1e-12);
    ck_near(atan2(b[2], hypot(b[0], b[1])), GS_SITE_INCL_RAD, 2e-5);
    StandParams p;
    stand_params_default(&p);
    memcpy(p.b_L_T, b, sizeof b);
    ck_assert_int_eq(stand_params_check(&p), PHYS_OK);
}
END_TEST

START_TEST(test_bad_params_and_inputs_rejected)
{
    StandParams p;
    stand_params_default(&p);
    p.n_B[1] = 0.9;
    ck_assert_int_eq(stand_params_check(&p), PHYS_E_STAND);
    stand_params_default(&p);
    p.j_y = -0.59;
    ck_assert_int_eq(stand_params_check(&p), PHYS_E_INERTIA_NONPOS);
    stand_params_default(&p);
    p.j_xy = 0.7; /* not positive definite */
    ck_assert_int_eq(stand_params_check(&p), PHYS_E_INERTIA_NOT_PD);
    stand_params_default(&p);
    p.b_L_T[2] = NAN;
    ck_assert_int_eq(stand_params_check(&p), PHYS_E_NONFINITE);
    stand_params_default(&p);
    p.n_B[0] = 1.0; /* axis along x: the paper's reduction to y has a1 = 0 */
    p.n_B[1] = 0.0;
    ck_assert_int_eq(stand_params_check(&p), PHYS_OK);
    p.model = STAND_PAPER;
    ck_assert_int_eq(stand_params_check(&p), PHYS_E_STAND);
    stand_params_default(&p);
    StandInputs in;
    memset(&in, 0, sizeof in);
    StandState s, s0;
    stand_state_init(&s, &p, 0.1, 0.01);
    s0 = s;
    in.coil_dipole_Am2 = NAN;
    ck_assert_int_eq(stand_step(&s, &p, &in, 0.01), PHYS_E_NONFINITE);
    in.coil_dipole_Am2 = 0.0;
    ck_assert_int_eq(stand_step(&s, &p, &in, -0.01), PHYS_E_INPUT);
    ck_assert(s.phi_rad == s0.phi_rad && s.phidot_rad_s == s0.phidot_rad_s);
    ck_assert(isnan(stand_paper_quadrature(1.0, 0.0, -1.0, 0.0, 1.0, 2.0, 100))); /* stops */
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_stand");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_paper_model_matches_quadrature_12);
    tcase_add_test(tc, test_exact_model_conserves_energy_paper_does_not);
    tcase_add_test(tc, test_exact_model_constant_torque_parabola);
    tcase_add_test(tc, test_coil_is_a_compass_needle);
    tcase_add_test(tc, test_coil_driven_by_duty);
    tcase_add_test(tc, test_site_field_against_ppigrf);
    tcase_add_test(tc, test_bad_params_and_inputs_rejected);
    suite_add_tcase(s, tc);
    return s;
}
