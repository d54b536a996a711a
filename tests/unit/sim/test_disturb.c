/* Check suite for sim/plant/disturb through the physics step: gravity-gradient torque against
 * the analytic small-tilt expressions 3 w0^2 (J_i - J_j) sin cos, residual-dipole torque. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "plant/physics.h"
#include "test_util.h"

#define MU 3.986004418e14
#define R_ORB (6371.0e3 + 550.0e3)

/* Body frame rotated by theta from the orbital frame O about O's axis `axis`; N = O here
 * (x_O along velocity, y_O along the radius: the spacecraft sits at r_N = (0, R, 0)). */
static void gg_torque(int axis, double theta, const double inertia[3][3], double tau[3])
{
    PhysicsParams p;
    physics_params_default(&p);
    memcpy(p.inertia_B, inertia, sizeof p.inertia_B);
    p.wheels_present = false;
    p.gravity_gradient = true;
    ck_assert_int_eq(physics_params_check(&p), PHYS_OK);
    double e[3] = {0, 0, 0}, q[4];
    e[axis] = 1.0;
    dq_from_axis_angle(e, theta, q);
    PhysicsState s;
    const double zero[3] = {0, 0, 0};
    physics_state_init(&s, &p, q, zero, zero);
    PhysicsInputs in;
    memset(&in, 0, sizeof in);
    in.r_N[1] = R_ORB;
    PhysicsOutputs o;
    physics_outputs(&s, &p, &in, &o);
    memcpy(tau, o.torque_gg_B, sizeof o.torque_gg_B);
    for (int i = 0; i < 3; i++) {
        ck_near(o.torque_dist_B[i], tau[i], 0.0); /* no residual dipole */
    }
}

START_TEST(test_gravity_gradient_small_tilts)
{
    const double J[3][3] = {{20.0, 0, 0}, {0, 14.0, 0}, {0, 0, 26.0}};
    double w0sq = MU / (R_ORB * R_ORB * R_ORB);
    double th = 0.05, sc = sin(th) * cos(th), tau[3];
    /* Tilt about z_O (pitch in the orbit plane): tau_z = 3 w0^2 (Jy - Jx) sin cos. */
    gg_torque(2, th, J, tau);
    ck_near(tau[2], 3.0 * w0sq * (14.0 - 20.0) * sc, 1e-18);
    ck_near(tau[0], 0.0, 1e-20);
    ck_near(tau[1], 0.0, 1e-20);
    /* Tilt about x_O: tau_x = 3 w0^2 (Jy - Jz) sin cos. */
    gg_torque(0, th, J, tau);
    ck_near(tau[0], 3.0 * w0sq * (14.0 - 26.0) * sc, 1e-18);
    ck_near(tau[1], 0.0, 1e-20);
    ck_near(tau[2], 0.0, 1e-20);
    /* Small-angle form 3 w0^2 dJ theta within O(theta^2). */
    ck_near(tau[0] / (3.0 * w0sq * (14.0 - 26.0) * th), 1.0, th * th);
    /* Tilt about the radius (y_O): no torque, the radius stays along a principal axis. */
    gg_torque(1, th, J, tau);
    ck_near(dv3_norm(tau), 0.0, 1e-20);
    /* Stable sign for the pitch: with Jy (along the radius) the smallest, the torque
     * restores the tilt (opposes theta about z). */
    gg_torque(2, th, J, tau);
    ck_assert(tau[2] < 0.0);
    /* Magnitude at the paper's orbit: ~1e-6 N m for 6 kg m^2 difference and 0.05 rad. */
    ck_assert(fabs(tau[2]) > 1e-7 && fabs(tau[2]) < 2e-6);
}
END_TEST

START_TEST(test_gravity_gradient_products_of_inertia)
{
    /* Aligned attitude, radius along y_B: tau = 3 w0^2 (y x J y) = 3 w0^2 (J[2][1], 0, -J[0][1]):
     * products of inertia make a torque even at zero tilt. */
    const double J[3][3] = {{20.0, -0.7, 0.3}, {-0.7, 14.0, 0.4}, {0.3, 0.4, 26.0}};
    double w0sq = MU / (R_ORB * R_ORB * R_ORB), tau[3];
    gg_torque(2, 0.0, J, tau);
    ck_near(tau[0], 3.0 * w0sq * J[2][1], 1e-19);
    ck_near(tau[1], 0.0, 1e-20);
    ck_near(tau[2], -3.0 * w0sq * J[0][1], 1e-19);
}
END_TEST

START_TEST(test_gravity_gradient_off_and_zero_radius)
{
    const double J[3][3] = {{20.0, 0, 0}, {0, 14.0, 0}, {0, 0, 26.0}};
    double tau[3], r0[3] = {0, 0, 0};
    disturb_gravity_gradient(J, MU, r0, tau);
    ck_near(dv3_norm(tau), 0.0, 0.0);
}
END_TEST

START_TEST(test_residual_dipole_torque)
{
    /* Body yawed +90 deg: inertial x field reads (0, -B, 0) in body axes; m_res along z_B
     * gives z x (-y) B = +x B. */
    PhysicsParams p;
    physics_params_default(&p);
    p.wheels_present = false;
    p.gravity_gradient = false;
    p.residual_dipole_B[2] = 0.5;
    const double z[3] = {0, 0, 1}, zero[3] = {0, 0, 0};
    double q[4];
    dq_from_axis_angle(z, 0.5 * 3.14159265358979323846, q);
    PhysicsState s;
    physics_state_init(&s, &p, q, zero, zero);
    PhysicsInputs in;
    memset(&in, 0, sizeof in);
    in.b_N[0] = 3e-5;
    PhysicsOutputs o;
    physics_outputs(&s, &p, &in, &o);
    ck_near(o.b_B[1], -3e-5, 1e-20);
    ck_near(o.torque_res_B[0], 0.5 * 3e-5, 1e-20);
    ck_near(o.torque_res_B[1], 0.0, 1e-20);
    ck_near(o.torque_dist_B[0], 0.5 * 3e-5, 1e-20);
    /* And it acts: 100 s later the body has picked up tau t / J of rate. */
    for (int k = 0; k < 10000; k++) {
        ck_assert_int_eq(physics_step(&s, &p, &in, 0.01, NULL), PHYS_OK);
    }
    ck_near(s.omega_BN_B[0], 0.5 * 3e-5 * 100.0 / 20.0, 1e-9);
    p.residual_dipole_B[0] = NAN;
    ck_assert_int_eq(physics_params_check(&p), PHYS_E_NONFINITE);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_disturb");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_gravity_gradient_small_tilts);
    tcase_add_test(tc, test_gravity_gradient_products_of_inertia);
    tcase_add_test(tc, test_gravity_gradient_off_and_zero_radius);
    tcase_add_test(tc, test_residual_dipole_torque);
    suite_add_tcase(s, tc);
    return s;
}
