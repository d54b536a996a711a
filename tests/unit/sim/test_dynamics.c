/* Check suite for sim/plant/dynamics + physics: conservation laws of the gyrostat, the analytic
 * axisymmetric precession (and RK4's fourth order on it), parameter checks. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "plant/physics.h"
#include "test_util.h"

#define PI 3.14159265358979323846

/* A tumbling body with products of inertia, everything else switched off. */
static void bare_params(PhysicsParams *p)
{
    physics_params_default(p);
    const double inertia[3][3] = {{22.0, -1.2, 0.8}, {-1.2, 18.0, -0.6}, {0.8, -0.6, 25.0}};
    memcpy(p->inertia_B, inertia, sizeof inertia);
    p->gravity_gradient = false;
    p->wheels_present = false;
}

static double rel_err3(const double a[3], const double b[3])
{
    double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return dv3_norm(d) / dv3_norm(b);
}

START_TEST(test_torque_free_conserves_h_and_energy_one_orbit)
{
    PhysicsParams p;
    bare_params(&p);
    ck_assert_int_eq(physics_params_check(&p), PHYS_OK);
    PhysicsInputs in;
    memset(&in, 0, sizeof in);
    PhysicsState s;
    const double q0[4] = {0.9, 0.1, -0.3, 0.2};
    const double w0[3] = {0.1, -0.2, 0.15}; /* off any principal axis, a fast tumble */
    const double zero[3] = {0, 0, 0};
    physics_state_init(&s, &p, q0, w0, zero);
    double h0[3];
    physics_angular_momentum_N(&s, &p, h0);
    double e0 = physics_energy(&s, &p);
    double worst_h = 0.0, worst_e = 0.0;
    const int n = 573000; /* one orbit, 5730 s at 100 Hz */
    for (int k = 0; k < n; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, NULL), PHYS_OK);
        if (k % 1000 == 999) {
            double h[3];
            physics_angular_momentum_N(&s, &p, h);
            worst_h = fmax(worst_h, rel_err3(h, h0));
            worst_e = fmax(worst_e, fabs(physics_energy(&s, &p) - e0) / e0);
        }
    }
    /* RK4's truncation error here is ~(omega dt)^5 ~ 1e-17 per step: what is left is round-off. */
    ck_assert_msg(worst_h <= 1e-11, "momentum drift %.3g", worst_h);
    ck_assert_msg(worst_e <= 1e-11, "energy drift %.3g", worst_e);
    /* The body really tumbled (the test is not vacuous): the rate vector moved in body axes. */
    ck_assert(fabs(s.omega_BN_B[0] - w0[0]) > 1e-3 || fabs(s.omega_BN_B[1] - w0[1]) > 1e-3);
}
END_TEST

START_TEST(test_wheels_internal_torques_conserve_h)
{
    PhysicsParams p;
    bare_params(&p);
    p.wheels_present = true; /* default wheels with friction */
    ck_assert_int_eq(physics_params_check(&p), PHYS_OK);
    PhysicsInputs in;
    memset(&in, 0, sizeof in);
    in.wheel_voltage[0] = 3.0;
    in.wheel_voltage[1] = -2.0;
    in.wheel_voltage[2] = 1.0;
    PhysicsState s;
    const double q0[4] = {1, 0, 0, 0};
    const double w0[3] = {0.02, 0.01, -0.03};
    const double ws0[3] = {50.0, -20.0, 100.0};
    physics_state_init(&s, &p, q0, w0, ws0);
    double h0[3];
    physics_angular_momentum_N(&s, &p, h0);
    double worst = 0.0;
    PhysicsOutputs o;
    for (int k = 0; k < 60000; k++) { /* 600 s */
        if (k == 30000) {
            in.wheel_coast[1] = true; /* friction only on y from here */
            in.wheel_voltage[2] = -4.0;
        }
        ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, &o), PHYS_OK);
        if (k % 500 == 0) {
            worst = fmax(worst, rel_err3(o.h_total_N, h0));
        }
    }
    ck_assert_msg(worst <= 1e-10, "momentum drift %.3g", worst);
    /* The wheels really exchanged momentum with the body. */
    ck_assert(fabs(o.wheel_speed[0] - ws0[0]) > 10.0);
    ck_assert(fabs(s.omega_BN_B[2] - w0[2]) > 1e-2);
}
END_TEST

/* Axisymmetric torque-free body: omega_B precesses at lambda = (I3 - I1)/I1 w3 about z and the
 * attitude is q(t) = q_A(h_N, |h| t / I1) (x) q0 (x) q_B(z, -lambda t). */
static void precession_truth(double t, const double q0[4], const double w0[3], double i1,
                             double i3, double q[4], double w[3])
{
    double lam = (i3 - i1) / i1 * w0[2];
    double wp = hypot(w0[0], w0[1]);
    double ph0 = atan2(w0[1], w0[0]);
    w[0] = wp * cos(ph0 + lam * t);
    w[1] = wp * sin(ph0 + lam * t);
    w[2] = w0[2];
    double h_B[3] = {i1 * w0[0], i1 * w0[1], i3 * w0[2]};
    double d[3][3], h_N[3];
    dq_to_dcm(q0, d);
    dm3_tmulv(DM3_C(d), h_B, h_N);
    double hn = dv3_norm(h_N);
    double e_h[3] = {h_N[0] / hn, h_N[1] / hn, h_N[2] / hn};
    const double z[3] = {0, 0, 1};
    double qa[4], qb[4], tmp[4];
    dq_from_axis_angle(e_h, hn / i1 * t, qa);
    dq_from_axis_angle(z, -lam * t, qb);
    dq_mul(qa, q0, tmp);
    dq_mul(tmp, qb, q);
}

static double quat_angle_err(const double a[4], const double b[4])
{
    double dot = fabs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);
    return 2.0 * acos(fmin(1.0, dot));
}

static void run_precession(double dt, double t_end, double *err_w, double *err_q)
{
    PhysicsParams p;
    physics_params_default(&p);
    memset(p.inertia_B, 0, sizeof p.inertia_B);
    p.inertia_B[0][0] = p.inertia_B[1][1] = 10.0;
    p.inertia_B[2][2] = 16.0;
    p.gravity_gradient = false;
    p.wheels_present = false;
    PhysicsInputs in;
    memset(&in, 0, sizeof in);
    const double q0[4] = {0.8, 0.2, -0.4, 0.4};
    const double w0[3] = {0.3, 0.1, 0.8};
    const double zero[3] = {0, 0, 0};
    PhysicsState s;
    physics_state_init(&s, &p, q0, w0, zero);
    int n = (int)lround(t_end / dt);
    for (int k = 0; k < n; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, dt, NULL), PHYS_OK);
    }
    double q[4], w[3];
    double qn[4];
    memcpy(qn, q0, sizeof qn);
    (void)dq_normalize(qn);
    precession_truth(n * dt, qn, w0, 10.0, 16.0, q, w);
    double dw[3] = {s.omega_BN_B[0] - w[0], s.omega_BN_B[1] - w[1], s.omega_BN_B[2] - w[2]};
    *err_w = dv3_norm(dw);
    *err_q = quat_angle_err(s.q_BN, q);
}

START_TEST(test_axisymmetric_precession_analytic)
{
    double ew, eq;
    run_precession(0.01, 100.0, &ew, &eq);
    ck_assert_msg(ew < 2e-10, "omega error %.3g", ew);
    ck_assert_msg(eq < 1e-9, "attitude error %.3g rad", eq);
}
END_TEST

START_TEST(test_rk4_fourth_order)
{
    double ew1, eq1, ew2, eq2, ew3, eq3;
    run_precession(0.2, 40.0, &ew1, &eq1);
    run_precession(0.1, 40.0, &ew2, &eq2);
    run_precession(0.05, 40.0, &ew3, &eq3);
    double rw1 = ew1 / ew2, rw2 = ew2 / ew3, rq1 = eq1 / eq2, rq2 = eq2 / eq3;
    ck_assert_msg(rw1 > 14.0 && rw1 < 18.0 && rw2 > 14.0 && rw2 < 18.0, "omega ratios %.3g %.3g",
                  rw1, rw2);
    ck_assert_msg(rq1 > 13.0 && rq1 < 19.0 && rq2 > 13.0 && rq2 < 19.0, "attitude ratios %.3g %.3g",
                  rq1, rq2);
}
END_TEST

START_TEST(test_quaternion_convention_90deg_yaw)
{
    /* Body rotated +90 deg about z of N: inertial x has components (0, -1, 0) in B. */
    const double z[3] = {0, 0, 1}, x_N[3] = {1, 0, 0};
    double q[4], d[3][3], x_B[3];
    dq_from_axis_angle(z, 0.5 * PI, q);
    dq_to_dcm(q, d);
    dm3_mulv(DM3_C(d), x_N, x_B);
    ck_near(x_B[0], 0.0, 1e-15);
    ck_near(x_B[1], -1.0, 1e-15);
    ck_near(x_B[2], 0.0, 1e-15);
    /* And the kinematics: spinning at +1 rad/s about body z for pi/2 s gives the same q. */
    PhysicsParams p;
    physics_params_default(&p);
    p.gravity_gradient = false;
    p.wheels_present = false;
    PhysicsInputs in;
    memset(&in, 0, sizeof in);
    PhysicsState s;
    const double q0[4] = {1, 0, 0, 0}, w0[3] = {0, 0, 1}, zero[3] = {0, 0, 0};
    physics_state_init(&s, &p, q0, w0, zero);
    for (int k = 0; k < 1000; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, 0.5 * PI / 1000.0, NULL), PHYS_OK);
    }
    ck_assert(quat_angle_err(s.q_BN, q) < 1e-12);
}
END_TEST

START_TEST(test_inertia_check_rejects_bad_tensors)
{
    PhysicsParams p;
    bare_params(&p);
    ck_assert_int_eq(physics_params_check(&p), PHYS_OK);
    p.inertia_B[1][1] = 0.0;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_INERTIA_NONPOS);
    p.inertia_B[1][1] = -5.0;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_INERTIA_NONPOS);
    bare_params(&p);
    p.inertia_B[0][1] = -3.0; /* [1][0] stays -1.2 */
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_INERTIA_ASYM);
    bare_params(&p);
    p.inertia_B[0][1] = p.inertia_B[1][0] = 21.0; /* det of the 2x2 block < 0 */
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_INERTIA_NOT_PD);
    bare_params(&p);
    memset(p.inertia_B, 0, sizeof p.inertia_B);
    p.inertia_B[0][0] = 30.0; /* positive definite but 30 > 10 + 15: no real body */
    p.inertia_B[1][1] = 10.0;
    p.inertia_B[2][2] = 15.0;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_INERTIA_TRIANGLE);
    p.inertia_B[0][0] = 25.0; /* a thin plate: I1 = I2 + I3 exactly is allowed */
    ck_assert_int_eq(physics_params_check(&p), PHYS_OK);
    bare_params(&p);
    p.inertia_B[2][0] = p.inertia_B[0][2] = NAN;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_NONFINITE);
    /* Rotors heavier than the body axis they sit on. */
    bare_params(&p);
    p.wheels_present = true;
    p.wheels[2].i_m_kgm2 = 25.0;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_WHEEL);
    ck_assert_str_ne(phys_status_str(PHYS_E_INERTIA_NOT_PD), "unknown status");
}
END_TEST

START_TEST(test_step_rejects_bad_inputs_and_keeps_state)
{
    PhysicsParams p;
    bare_params(&p);
    PhysicsInputs in;
    memset(&in, 0, sizeof in);
    PhysicsState s, s0;
    const double q0[4] = {1, 0, 0, 0}, w0[3] = {0.1, 0, 0}, zero[3] = {0, 0, 0};
    physics_state_init(&s, &p, q0, w0, zero);
    s0 = s;
    in.coil_duty[1] = NAN;
    ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, NULL), PHYS_E_NONFINITE);
    ck_assert(memcmp(&s, &s0, sizeof s) == 0);
    in.coil_duty[1] = 0.0;
    in.b_N[2] = INFINITY;
    ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, NULL), PHYS_E_NONFINITE);
    in.b_N[2] = 0.0;
    in.supply_V = -1.0;
    ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, NULL), PHYS_E_INPUT);
    in.supply_V = 12.0;
    ck_assert_int_eq(physics_step(&s, &p, &in, 0.0, NULL), PHYS_E_INPUT);
    ck_assert_int_eq(physics_step(&s, &p, &in, NAN, NULL), PHYS_E_NONFINITE);
    p.gravity_gradient = true; /* r_N = 0 then makes no sense */
    ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, NULL), PHYS_E_INPUT);
    ck_assert(memcmp(&s, &s0, sizeof s) == 0);
    p.gravity_gradient = false;
    ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, NULL), PHYS_OK);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_dynamics");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_torque_free_conserves_h_and_energy_one_orbit);
    tcase_add_test(tc, test_wheels_internal_torques_conserve_h);
    tcase_add_test(tc, test_axisymmetric_precession_analytic);
    tcase_add_test(tc, test_rk4_fourth_order);
    tcase_add_test(tc, test_quaternion_convention_90deg_yaw);
    tcase_add_test(tc, test_inertia_check_rejects_bad_tensors);
    tcase_add_test(tc, test_step_rejects_bad_inputs_and_keeps_state);
    suite_add_tcase(s, tc);
    return s;
}
