/* Check suite for the whole coupled physics step (sim/plant/physics.c): body + wheels + coils +
 * residual dipole + gravity gradient against an independent scipy DOP853 integration
 * (golden_physics.h), the momentum theorem dH_N/dt = tau_N, and the output bookkeeping. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "golden_physics.h"
#include "plant/physics.h"
#include "test_util.h"

/* The case of tools/adcs_harness/golden/gen_physics.py. */
static void golden_case(PhysicsParams *p, PhysicsState *s, PhysicsInputs *in)
{
    physics_params_default(p);
    const double inertia[3][3] = {{22.0, -1.2, 0.8}, {-1.2, 18.0, -0.6}, {0.8, -0.6, 25.0}};
    memcpy(p->inertia_B, inertia, sizeof inertia);
    p->residual_dipole_B[0] = 0.1;
    p->residual_dipole_B[1] = -0.05;
    p->residual_dipole_B[2] = 0.2;
    for (int i = 0; i < 3; i++) {
        p->coils[i].c_th_J_per_C = 1e15; /* the oracle holds the coils at 20 degC */
    }
    ck_assert_int_eq(physics_params_check(p), PHYS_OK);
    memset(in, 0, sizeof *in);
    const double u[3] = {2.0, -1.5, 0.5}, duty[3] = {0.6, -0.3, 0.8};
    const double b[3] = {2e-5, -1e-5, 3e-5}, r[3] = {1.0e6, 6.5e6, 2.0e6};
    for (int i = 0; i < 3; i++) {
        in->wheel_voltage[i] = u[i];
        in->coil_duty[i] = duty[i];
        in->b_N[i] = b[i];
        in->r_N[i] = r[i];
    }
    in->wheel_coast[2] = true;
    in->supply_V = 12.0;
    const double q0[4] = {0.9, 0.1, -0.3, 0.2}, w0[3] = {0.01, -0.02, 0.015};
    const double ws0[3] = {100.0, -50.0, 20.0};
    physics_state_init(s, p, q0, w0, ws0);
}

START_TEST(test_coupled_step_matches_scipy)
{
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    golden_case(&p, &s, &in);
    int step = 0;
    for (int k = 0; k < GP_NOUT; k++) {
        int n_end = (int)lround(gp_t[k] / 0.01);
        for (; step < n_end; step++) {
            ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, NULL), PHYS_OK);
        }
        const double *x = gp_x[k];
        double dot = 0.0;
        for (int j = 0; j < 4; j++) {
            dot += s.q_BN[j] * x[j];
        }
        double ang = 2.0 * acos(fmin(1.0, fabs(dot)));
        ck_assert_msg(ang < 1e-9, "t=%g attitude error %.3g rad", gp_t[k], ang);
        double ws[3];
        physics_wheel_speed(&s, &p, ws);
        for (int j = 0; j < 3; j++) {
            ck_near(s.omega_BN_B[j], x[4 + j], 1e-10);
            ck_near(ws[j], x[7 + j], 1e-8);
            /* The oracle's currents carry its own ~1e-8 A tolerance noise. */
            ck_near(s.coil_current[j], x[10 + j], 5e-8);
        }
    }
    /* After 20 s the coils are at their steady currents duty V / R. */
    ck_near(s.coil_current[0], 0.6 * 12.0 / 25.0, 1e-12);
    ck_near(s.coil_current[1], -0.3 * 12.0 / 25.0, 1e-12);
    ck_near(s.coil_current[2], 0.8 * 12.0 / 25.0, 1e-12);
}
END_TEST

START_TEST(test_momentum_theorem_with_external_torques)
{
    /* dH_N/dt = dcm_NB (tau_mag + tau_res + tau_gg): the change of total momentum equals the
     * time integral of the external torques (trapezoid on a 1 ms grid, error ~1e-7 relative). */
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    golden_case(&p, &s, &in);
    double h0[3], h[3], integral[3] = {0, 0, 0}, tau_prev[3] = {0, 0, 0};
    physics_angular_momentum_N(&s, &p, h0);
    PhysicsOutputs o;
    physics_outputs(&s, &p, &in, &o);
    const double dt = 1e-3;
    for (int k = 0; k <= 20000; k++) {
        double d[3][3], tau_B[3], tau_N[3];
        dq_to_dcm(s.q_BN, d);
        for (int i = 0; i < 3; i++) {
            tau_B[i] = o.torque_mag_B[i] + o.torque_dist_B[i];
        }
        dm3_tmulv(DM3_C(d), tau_B, tau_N);
        if (k > 0) {
            for (int i = 0; i < 3; i++) {
                integral[i] += 0.5 * dt * (tau_prev[i] + tau_N[i]);
            }
        }
        memcpy(tau_prev, tau_N, sizeof tau_N);
        if (k < 20000) {
            ck_assert_int_eq(physics_step(&s, &p, &in, dt, &o), PHYS_OK);
        }
    }
    physics_angular_momentum_N(&s, &p, h);
    double dh[3] = {h[0] - h0[0], h[1] - h0[1], h[2] - h0[2]};
    double err[3] = {dh[0] - integral[0], dh[1] - integral[1], dh[2] - integral[2]};
    ck_assert(dv3_norm(dh) > 1e-4); /* the torques did change the momentum */
    ck_assert_msg(dv3_norm(err) < 1e-6 * dv3_norm(dh), "theorem error %.3g of %.3g",
                  dv3_norm(err), dv3_norm(dh));
}
END_TEST

START_TEST(test_outputs_bookkeeping)
{
    PhysicsParams p;
    PhysicsState s;
    PhysicsInputs in;
    golden_case(&p, &s, &in);
    double ws[3];
    physics_wheel_speed(&s, &p, ws);
    ck_near(ws[0], 100.0, 1e-12);
    ck_near(ws[1], -50.0, 1e-12);
    ck_near(ws[2], 20.0, 1e-12);
    ck_near(s.coil_temp_C[1], 20.0, 0.0);
    PhysicsOutputs o;
    ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, &o), PHYS_OK);
    double h[3];
    physics_angular_momentum_N(&s, &p, h);
    for (int i = 0; i < 3; i++) {
        ck_near(o.h_total_N[i], h[i], 1e-13);
        ck_near(o.wheel_h_rel[i], 0.15 * o.wheel_speed[i], 1e-13);
        ck_near(o.torque_dist_B[i], o.torque_res_B[i] + o.torque_gg_B[i], 1e-20);
        ck_near(o.coil_voltage[i], in.coil_duty[i] * 12.0, 1e-15);
    }
    ck_near(o.energy_J, physics_energy(&s, &p), 1e-13);
    ck_near(o.wheel_voltage[2], 0.0, 0.0);  /* coasting */
    ck_near(o.wheel_voltage[0], 2.0, 0.0);
    /* Energy: body 1/2 w.I_b w plus rotors 1/2 h^2/I_M, by hand. */
    double e = 0.0, iw[3];
    double ib[3][3];
    memcpy(ib, p.inertia_B, sizeof ib);
    for (int i = 0; i < 3; i++) {
        ib[i][i] -= 0.15;
    }
    dm3_mulv(DM3_C(ib), s.omega_BN_B, iw);
    e = 0.5 * dv3_dot(s.omega_BN_B, iw);
    for (int i = 0; i < 3; i++) {
        e += 0.5 * s.wheel_h[i] * s.wheel_h[i] / 0.15;
    }
    ck_near(o.energy_J, e, 1e-12);
    /* A state with all inputs finite but the step's quaternion normalized: unit length. */
    ck_near(s.q_BN[0] * s.q_BN[0] + s.q_BN[1] * s.q_BN[1] + s.q_BN[2] * s.q_BN[2] +
                s.q_BN[3] * s.q_BN[3], 1.0, 1e-15);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_physics");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_coupled_step_matches_scipy);
    tcase_add_test(tc, test_momentum_theorem_with_external_torques);
    tcase_add_test(tc, test_outputs_bookkeeping);
    suite_add_tcase(s, tc);
    return s;
}
