/* Check suite for sim/plant/wheels inside the coupled physics step: paper 001's first-order
 * motor (time constant T_g, steady state mu I_M U), the speed gain against the speed limit,
 * voltage and speed limits, analytic friction run-down, momentum bookkeeping. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "plant/physics.h"
#include "test_util.h"

/* One wheel (z) on a body with diagonal inertia; the rate stays along z, so the motion is
 * exactly one-dimensional: I_M (Omega' + w') = tau_m - tau_f, I_b w' = -(tau_m - tau_f). */
static void wheel_setup(PhysicsParams *p, PhysicsState *s, PhysicsInputs *in, double body_izz,
                        bool friction)
{
    physics_params_default(p);
    p->gravity_gradient = false;
    p->inertia_B[2][2] = body_izz;
    if (!friction) {
        for (int i = 0; i < 3; i++) {
            p->wheels[i].c_visc_Nms = 0.0;
            p->wheels[i].tau_coulomb_Nm = 0.0;
        }
    }
    memset(in, 0, sizeof *in);
    const double q0[4] = {1, 0, 0, 0}, zero[3] = {0, 0, 0};
    physics_state_init(s, p, q0, zero, zero);
}

START_TEST(test_speed_gain_consistent_with_speed_limit)
{
    WheelParams w;
    wheel_params_default(&w);
    ck_assert_int_eq(wheel_params_check(&w), PHYS_OK);
    /* Paper 001's numbers. */
    ck_near(w.i_m_kgm2, 0.15, 0.0);
    ck_near(w.t_g_s, 3.33, 0.0);
    ck_near(w.u_max_V, 24.0, 0.0);
    double rpm_max = w.omega_max_rad_s * 60.0 / (2.0 * 3.14159265358979323846);
    ck_near(rpm_max, 6000.0, 1e-9);
    /* mu is chosen so that the no-load speed at full voltage is the 6000 rpm limit. */
    double no_load = w.mu_rad_s_per_V * w.u_max_V;
    ck_near(no_load, w.omega_max_rad_s, 1e-9);
    ck_near(w.mu_rad_s_per_V, 26.18, 0.01);
    /* The paper's worked example: H0 = 20 N m s is within the wheel's capacity and is held
     * by a voltage well inside the limit. */
    ck_assert(20.0 < w.i_m_kgm2 * w.omega_max_rad_s);
    ck_assert(20.0 / (w.mu_rad_s_per_V * w.i_m_kgm2) < 0.25 * w.u_max_V);
}
END_TEST

START_TEST(test_step_response_time_constant_tg)
{
    /* Body so heavy it stays at rest: exactly paper 001's T_g H' = mu I_M U - H. */
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    wheel_setup(&p, &s, &in, 1e12, false);
    in.wheel_voltage[2] = 10.0;
    const WheelParams *w = &p.wheels[2];
    double h_ss = w->mu_rad_s_per_V * w->i_m_kgm2 * 10.0;
    PhysicsOutputs o;
    const int n = 333; /* dt = 10 ms, T_g = 3.33 s */
    for (int k = 0; k < n; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, w->t_g_s / n, &o), PHYS_OK);
    }
    ck_near(o.wheel_h_rel[2] / h_ss, 1.0 - exp(-1.0), 1e-9);
    for (int k = 0; k < 9 * n; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, w->t_g_s / n, &o), PHYS_OK);
    }
    ck_near(o.wheel_h_rel[2] / h_ss, 1.0 - exp(-10.0), 1e-9);
    /* Inverse (2.3): the applied voltage equals (T_g H' + H)/(mu I_M). */
    double hdot = o.wheel_motor_torque[2];
    ck_near((w->t_g_s * hdot + o.wheel_h_rel[2]) / (w->mu_rad_s_per_V * w->i_m_kgm2), 10.0, 1e-9);
    ck_near(o.wheel_voltage[2], 10.0, 0.0);
}
END_TEST

START_TEST(test_step_response_on_a_free_body)
{
    /* On a free body the rotor's relative speed responds faster: the body recoils, so the
     * time constant is T_g I_b / (I_b + I_M) and the body takes -H_abs. */
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    const double izz = 2.0; /* locked; I_b = 1.85 */
    wheel_setup(&p, &s, &in, izz, false);
    in.wheel_voltage[2] = -6.0;
    const WheelParams *w = &p.wheels[2];
    double ib = izz - w->i_m_kgm2;
    double tau = w->t_g_s * ib / (ib + w->i_m_kgm2);
    PhysicsOutputs o;
    const int n = 1000;
    for (int k = 0; k < n; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, tau / n, &o), PHYS_OK);
    }
    double w_ss = w->mu_rad_s_per_V * -6.0;
    ck_near(o.wheel_speed[2] / w_ss, 1.0 - exp(-1.0), 1e-10);
    ck_near(ib * s.omega_BN_B[2] + s.wheel_h[2], 0.0, 1e-12);
    ck_assert(s.omega_BN_B[2] > 1.0); /* the body really spun the other way */
}
END_TEST

START_TEST(test_steady_state_with_friction)
{
    /* (I_M/T_g)(mu U - W) = c W + tau_c tanh(W/w_c): with W >> w_c, W = (k mu U - tau_c)/(k + c). */
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    wheel_setup(&p, &s, &in, 1e12, true);
    in.wheel_voltage[2] = 12.0;
    const WheelParams *w = &p.wheels[2];
    PhysicsOutputs o;
    for (int k = 0; k < 5000; k++) { /* 50 s = 15 T_g */
        ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, &o), PHYS_OK);
    }
    double k_e = w->i_m_kgm2 / w->t_g_s;
    double w_ss = (k_e * w->mu_rad_s_per_V * 12.0 - w->tau_coulomb_Nm) / (k_e + w->c_visc_Nms);
    ck_near(o.wheel_speed[2], w_ss, 1e-4);
    ck_assert(w->mu_rad_s_per_V * 12.0 - w_ss > 0.05); /* friction costs a visible bit */
}
END_TEST

START_TEST(test_voltage_limit)
{
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    wheel_setup(&p, &s, &in, 1e12, false);
    in.wheel_voltage[0] = 100.0;
    in.wheel_voltage[1] = -1e6;
    PhysicsOutputs o;
    ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, &o), PHYS_OK);
    ck_near(o.wheel_voltage[0], 24.0, 0.0);
    ck_near(o.wheel_voltage[1], -24.0, 0.0);
    /* The torque is the one of 24 V, not of the command. */
    const WheelParams *w = &p.wheels[0];
    ck_near(o.wheel_motor_torque[0], w->i_m_kgm2 / w->t_g_s * (w->mu_rad_s_per_V * 24.0 - o.wheel_speed[0]),
            1e-12);
    ck_assert(o.wheel_speed[0] < 1.01 * 0.01 / w->t_g_s * w->mu_rad_s_per_V * 24.0);
}
END_TEST

START_TEST(test_speed_limit)
{
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    wheel_setup(&p, &s, &in, 1e12, false);
    p.wheels[1].omega_max_rad_s = 400.0; /* a drive set below the no-load speed: the clamp acts */
    in.wheel_voltage[1] = 24.0;
    in.wheel_voltage[2] = -24.0;
    const WheelParams *w = &p.wheels[1];
    PhysicsOutputs o;
    double peak = 0.0, peak_z = 0.0;
    for (int k = 0; k < 8000; k++) { /* 80 s = 24 T_g */
        ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, &o), PHYS_OK);
        peak = fmax(peak, fabs(o.wheel_speed[1]));
        peak_z = fmax(peak_z, fabs(o.wheel_speed[2]));
    }
    /* The limit is sampled once per step: at most one step of full-voltage acceleration past
     * it, (mu U_max - omega_max) dt / T_g, then the held voltage brings it back. */
    double one_step = (w->mu_rad_s_per_V * 24.0 - 400.0) * 0.01 / w->t_g_s;
    ck_assert_msg(peak <= 400.0 + 1.01 * one_step, "peak %.6f", peak);
    ck_assert(peak > 400.0); /* it did reach the limit */
    ck_near(o.wheel_speed[1], 400.0, 1e-3);
    ck_near(o.wheel_voltage[1], 400.0 / w->mu_rad_s_per_V, 1e-12);
    /* Default wheel: full voltage gives the limit speed as its no-load speed, never more. */
    ck_assert(peak_z <= p.wheels[2].omega_max_rad_s);
    ck_near(o.wheel_speed[2], -p.wheels[2].omega_max_rad_s, 1e-3);
    /* Braking from the limit is never blocked. */
    in.wheel_voltage[1] = -24.0;
    ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, &o), PHYS_OK);
    ck_near(o.wheel_voltage[1], -24.0, 0.0);
    ck_assert(o.wheel_speed[1] < 400.0 - 1.0);
}
END_TEST

/* Coasting rotor (drive off) on a body of inertia I_b: relative speed obeys
 * I_eff W' = -(c W + tau_c sign W), I_eff = I_M I_b / (I_M + I_b), so
 * W(t) = (W0 + tau_c/c) exp(-c t / I_eff) - tau_c/c (viscous + Coulomb), W0 - tau_c t / I_eff
 * (Coulomb only), W0 exp(-c t/I_eff) (viscous only), while W >> omega_c. */
static void run_down(double c_v, double tau_c, double t_end, double *w_end, double *w_truth,
                     double *h_err)
{
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    wheel_setup(&p, &s, &in, 2.0, false);
    p.wheels[2].c_visc_Nms = c_v;
    p.wheels[2].tau_coulomb_Nm = tau_c;
    const double q0[4] = {1, 0, 0, 0}, zero[3] = {0, 0, 0}, ws0[3] = {0, 0, 400.0};
    physics_state_init(&s, &p, q0, zero, ws0);
    in.wheel_coast[2] = true;
    in.wheel_voltage[2] = 24.0; /* ignored while coasting */
    double h0[3];
    physics_angular_momentum_N(&s, &p, h0);
    int n = (int)lround(t_end / 0.01);
    PhysicsOutputs o;
    for (int k = 0; k < n; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, &o), PHYS_OK);
    }
    double ib = 2.0 - 0.15, im = 0.15, ieff = im * ib / (im + ib), t = n * 0.01;
    if (c_v > 0.0 && tau_c > 0.0) {
        *w_truth = (400.0 + tau_c / c_v) * exp(-c_v * t / ieff) - tau_c / c_v;
    } else if (c_v > 0.0) {
        *w_truth = 400.0 * exp(-c_v * t / ieff);
    } else {
        *w_truth = 400.0 - tau_c * t / ieff;
    }
    *w_end = o.wheel_speed[2];
    *h_err = fabs(o.h_total_N[2] - h0[2]) / fabs(h0[2]);
    ck_near(o.wheel_voltage[2], 0.0, 0.0);
    ck_near(o.wheel_motor_torque[2], 0.0, 0.0);
}

START_TEST(test_friction_run_down_analytic)
{
    double w, truth, herr;
    run_down(1e-3, 0.0, 200.0, &w, &truth, &herr);
    ck_assert(truth < 0.5 * 400.0);
    ck_near(w, truth, 1e-8 * 400.0);
    ck_assert(herr < 1e-12);
    run_down(0.0, 0.5, 60.0, &w, &truth, &herr);
    ck_assert(truth < 0.5 * 400.0 && truth > 20.0);
    ck_near(w, truth, 1e-8 * 400.0);
    ck_assert(herr < 1e-12);
    run_down(1e-3, 0.2, 60.0, &w, &truth, &herr);
    ck_assert(truth < 0.5 * 400.0 && truth > 20.0);
    ck_near(w, truth, 1e-8 * 400.0);
    ck_assert(herr < 1e-12);
}
END_TEST

START_TEST(test_coulomb_friction_stops_the_rotor)
{
    /* Past zero speed the smoothed Coulomb term holds the rotor near rest instead of
     * reversing it: the speed ends inside the smoothing band and stays there. */
    double w, truth, herr;
    run_down(0.0, 1.0, 100.0, &w, &truth, &herr); /* stops at ~55 s */
    ck_assert(truth < 0.0);
    ck_assert_msg(fabs(w) < 0.05, "residual speed %.3g", w);
    ck_assert(herr < 1e-12);
}
END_TEST

START_TEST(test_bad_wheel_params_rejected)
{
    PhysicsParams p;
    physics_params_default(&p);
    p.wheels[0].mu_rad_s_per_V = 0.0;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_WHEEL);
    physics_params_default(&p);
    p.wheels[1].t_g_s = NAN;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_NONFINITE);
    physics_params_default(&p);
    p.wheels[2].tau_coulomb_Nm = -1.0;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_WHEEL);
    p.wheels_present = false; /* no wheels: their parameters do not matter */
    ck_assert_int_eq(physics_params_check(&p), PHYS_OK);
    WheelParams w;
    wheel_params_default(&w);
    ck_near(wheel_limit_voltage(&w, NAN, 0.0), 0.0, 0.0);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_wheels");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_speed_gain_consistent_with_speed_limit);
    tcase_add_test(tc, test_step_response_time_constant_tg);
    tcase_add_test(tc, test_step_response_on_a_free_body);
    tcase_add_test(tc, test_steady_state_with_friction);
    tcase_add_test(tc, test_voltage_limit);
    tcase_add_test(tc, test_speed_limit);
    tcase_add_test(tc, test_friction_run_down_analytic);
    tcase_add_test(tc, test_coulomb_friction_stops_the_rotor);
    tcase_add_test(tc, test_bad_wheel_params_rejected);
    suite_add_tcase(s, tc);
    return s;
}
