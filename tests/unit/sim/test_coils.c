/* Check suite for sim/plant/coils inside the coupled physics step: L/R response, R(T),
 * saturation, thermal steady state, torque, bad parameters. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "plant/physics.h"
#include "test_util.h"

/* Coils only: no wheels, no gravity gradient, a body too heavy to move noticeably. */
static void coil_setup(PhysicsParams *p, PhysicsState *s, PhysicsInputs *in)
{
    physics_params_default(p);
    p->wheels_present = false;
    p->gravity_gradient = false;
    for (int i = 0; i < 3; i++) {
        p->coils[i].c_th_J_per_C = 1e15; /* thermal model frozen unless a test wants it */
    }
    memset(in, 0, sizeof *in);
    in->supply_V = 12.0;
    const double q0[4] = {1, 0, 0, 0}, zero[3] = {0, 0, 0};
    physics_state_init(s, p, q0, zero, zero);
}

START_TEST(test_defaults_are_realistic)
{
    CoilParams c;
    coil_params_default(&c);
    ck_assert_int_eq(coil_params_check(&c), PHYS_OK);
    double tau = c.l_H / c.r20_ohm;
    ck_assert(tau > 5e-3 && tau < 0.1);           /* torque-rod L/R: milliseconds */
    ck_assert(c.l_H >= 0.1 && c.l_H <= 1.0);
    ck_assert(c.r20_ohm >= 20.0 && c.r20_ohm <= 50.0);
    ck_near(c.m_max_Am2, 7.0, 0.0);               /* the paper's dipole */
    /* Full duty at 12 V reaches the paper's 7 A m^2 at room temperature. */
    ck_assert(c.k_Am2_per_A * 12.0 / c.r20_ohm >= 7.0);
}
END_TEST

START_TEST(test_current_step_63_percent_at_L_over_R)
{
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    coil_setup(&p, &s, &in);
    in.coil_duty[0] = 1.0;
    in.coil_duty[1] = -0.5;
    const CoilParams *c = &p.coils[0];
    double tau = c->l_H / c->r20_ohm, i_ss = 12.0 / c->r20_ohm;
    const int n = 1000;
    for (int k = 0; k < n; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, tau / n, NULL), PHYS_OK);
    }
    ck_near(s.coil_current[0] / i_ss, 1.0 - exp(-1.0), 1e-12);
    ck_near(s.coil_current[0] / i_ss, 0.632, 1e-3);
    ck_near(s.coil_current[1] / i_ss, -0.5 * (1.0 - exp(-1.0)), 1e-12);
    ck_near(s.coil_current[2], 0.0, 0.0);
    for (int k = 0; k < 9 * n; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, tau / n, NULL), PHYS_OK);
    }
    ck_near(s.coil_current[0] / i_ss, 1.0 - exp(-10.0), 1e-12);
    /* Duty 0 shorts the coil through the bridge: decay with the same L/R. */
    in.coil_duty[0] = 0.0;
    double i0 = s.coil_current[0];
    for (int k = 0; k < 2 * n; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, tau / n, NULL), PHYS_OK);
    }
    ck_near(s.coil_current[0], i0 * exp(-2.0), 1e-12);
}
END_TEST

START_TEST(test_current_at_plant_rate_100hz)
{
    /* At the default 100 Hz the step is about L/R/2: RK4 still tracks the exponential to
     * ~1e-4 of the steady current (its error is x^5/120 per step, x = dt R/L = 0.48). */
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    coil_setup(&p, &s, &in);
    in.coil_duty[2] = 1.0;
    const CoilParams *c = &p.coils[2];
    double i_ss = 12.0 / c->r20_ohm, worst = 0.0;
    for (int k = 1; k <= 20; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, NULL), PHYS_OK);
        double truth = i_ss * (1.0 - exp(-k * 0.01 * c->r20_ohm / c->l_H));
        worst = fmax(worst, fabs(s.coil_current[2] - truth) / i_ss);
    }
    ck_assert_msg(worst < 3e-4, "relative error %.3g", worst);
}
END_TEST

START_TEST(test_resistance_follows_temperature)
{
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    coil_setup(&p, &s, &in);
    const CoilParams *c = &p.coils[0];
    ck_near(coil_resistance(c, 20.0), 25.0, 1e-12);
    ck_near(coil_resistance(c, 80.0), 25.0 * (1.0 + 0.00393 * 60.0), 1e-12);
    ck_near(coil_resistance(c, -40.0), 25.0 * (1.0 - 0.00393 * 60.0), 1e-12);
    /* A hot coil draws less current: steady state V / R(80 degC), reached at its own L/R. */
    s.coil_temp_C[0] = 80.0;
    in.coil_duty[0] = 1.0;
    double r80 = 25.0 * 1.2358;
    double tau80 = c->l_H / r80;
    for (int k = 0; k < 1000; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, tau80 / 1000, NULL), PHYS_OK);
    }
    ck_near(s.coil_current[0], 12.0 / r80 * (1.0 - exp(-1.0)), 1e-12);
    PhysicsOutputs o;
    physics_outputs(&s, &p, &in, &o);
    ck_near(o.coil_resistance[0], r80, 1e-9);
    ck_near(o.coil_power_W[0], s.coil_current[0] * s.coil_current[0] * r80, 1e-12);
}
END_TEST

START_TEST(test_thermal_steady_state)
{
    /* G (T - Ta) = V^2 / R(T): a quadratic in T, solved here independently of the code. */
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    coil_setup(&p, &s, &in);
    CoilParams *c = &p.coils[1];
    c->c_th_J_per_C = 1.5; /* thermal time constant 15 s so the test is short */
    in.coil_duty[1] = 1.0;
    for (int k = 0; k < 200000; k++) { /* 200 s = 13 thermal time constants */
        ck_assert_int_eq(physics_step(&s, &p, &in, 1e-3, NULL), PHYS_OK);
    }
    double g = c->g_th_W_per_C, ta = c->t_amb_C, r20 = c->r20_ohm, al = c->alpha_per_C;
    /* g (T - ta) r20 (1 + al (T - 20)) = V^2  ->  A T^2 + B T + C = 0 */
    double A = g * r20 * al, B = g * r20 * (1.0 - 20.0 * al) - g * r20 * al * ta;
    double C = -g * r20 * ta * (1.0 - 20.0 * al) - 144.0;
    double t_ss = (-B + sqrt(B * B - 4 * A * C)) / (2 * A);
    ck_assert(t_ss > 60.0); /* 6 W into 0.1 W/degC: a real rise */
    ck_near(s.coil_temp_C[1], t_ss, 0.02);
    ck_near(s.coil_current[1], 12.0 / coil_resistance(c, t_ss), 1e-5);
    ck_near(s.coil_temp_C[0], ta, 1e-9); /* the idle coil stays at the structure */
}
END_TEST

START_TEST(test_dipole_saturates_and_torque_is_m_cross_b)
{
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    coil_setup(&p, &s, &in);
    in.coil_duty[0] = 1.0;  /* 0.48 A * 16 = 7.7 A m^2 -> saturates at 7 */
    in.coil_duty[1] = -0.25; /* linear: -2 A m^2 */
    in.b_N[2] = 4e-5;
    for (int k = 0; k < 2000; k++) { /* 20 L/R */
        ck_assert_int_eq(physics_step(&s, &p, &in, 2e-4, NULL), PHYS_OK);
    }
    PhysicsOutputs o;
    physics_outputs(&s, &p, &in, &o);
    ck_near(o.dipole_coil_B[0], 7.0, 0.0);
    ck_near(o.dipole_coil_B[1], -16.0 * 0.25 * 12.0 / 25.0, 1e-7);
    ck_near(coil_dipole(&p.coils[0], -10.0), -7.0, 0.0);
    /* m x b_B (the body turned a little under the torque, so use its own b_B). */
    const double *m = o.dipole_coil_B, *b = o.b_B;
    ck_near(b[2], 4e-5, 1e-10);
    ck_near(o.torque_mag_B[0], m[1] * b[2] - m[2] * b[1], 1e-18);
    ck_near(o.torque_mag_B[1], m[2] * b[0] - m[0] * b[2], 1e-18);
    ck_near(o.torque_mag_B[2], m[0] * b[1] - m[1] * b[0], 1e-18);
    ck_near(o.torque_mag_B[1], -7.0 * 4e-5, 1e-12);
    /* Duty beyond 100 % is clipped by the bridge. */
    ck_near(coil_bridge_voltage(1.7, 12.0), 12.0, 0.0);
    ck_near(coil_bridge_voltage(-3.0, 12.0), -12.0, 0.0);
    ck_near(coil_bridge_voltage(NAN, 12.0), 0.0, 0.0);
}
END_TEST

START_TEST(test_bad_coil_params_rejected)
{
    PhysicsParams p;
    physics_params_default(&p);
    ck_assert_int_eq(physics_params_check(&p), PHYS_OK);
    p.coils[1].l_H = 0.0;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_COIL);
    physics_params_default(&p);
    p.coils[2].r20_ohm = NAN;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_NONFINITE);
    physics_params_default(&p);
    p.coils[0].m_max_Am2 = -1.0;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_COIL);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_coils");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_defaults_are_realistic);
    tcase_add_test(tc, test_current_step_63_percent_at_L_over_R);
    tcase_add_test(tc, test_current_at_plant_rate_100hz);
    tcase_add_test(tc, test_resistance_follows_temperature);
    tcase_add_test(tc, test_thermal_steady_state);
    tcase_add_test(tc, test_dipole_saturates_and_torque_is_m_cross_b);
    tcase_add_test(tc, test_bad_coil_params_rejected);
    suite_add_tcase(s, tc);
    return s;
}
