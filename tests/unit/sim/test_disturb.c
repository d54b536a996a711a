/* Check suite for sim/plant/disturb through the physics step: gravity-gradient torque against
 * the analytic small-tilt expressions 3 w0^2 (J_i - J_j) sin cos, residual-dipole torque;
 * flat-plate SRP and drag against hand-computed forces and torques. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "plant/atmosphere.h"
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


/* ---------------------------------------------------------------- SRP and drag plates */
static DisturbPlate plate(double area, double nx, double ny, double nz, double cx, double cy,
                          double cz, double spec, double diff)
{
    DisturbPlate p = {area, {nx, ny, nz}, {cx, cy, cz}, spec, diff};
    return p;
}

START_TEST(test_srp_plate_normal_to_sun)
{
    /* A = 2 m^2 facing the Sun, c_spec 0.3, c_diff 0.2: F = -P A (1 - 0.3 + 2 (0.3 + 0.2/3)) s
     * = -P A 1.4333.. s = -1.30720e-5 N along x; cp 0.5 m along y: tau = r x F = (0, 0, -0.5 F)
     * = +6.5360e-6 N m about z. */
    DisturbPlate pl = plate(2.0, 1, 0, 0, 0, 0.5, 0, 0.3, 0.2);
    const double s[3] = {1, 0, 0};
    double f[3], t[3];
    disturb_srp(&pl, 1, s, 4.56e-6, f, t);
    ck_near(f[0], -1.30720e-5, 1e-10);
    ck_near(f[1], 0.0, 1e-20);
    ck_near(f[2], 0.0, 1e-20);
    ck_near(t[0], 0.0, 1e-20);
    ck_near(t[1], 0.0, 1e-20);
    ck_near(t[2], 6.5360e-6, 1e-11);
}
END_TEST

START_TEST(test_srp_plate_oblique_mirror_and_absorber)
{
    /* 60 deg incidence.  A mirror (c_spec 1): F = -2 P A cos^2 n = -0.5 P A n (along the
     * normal only).  A black plate: F = -P A cos s = -0.5 P A s (along the light). */
    const double s[3] = {0.5, sqrt(3.0) / 2.0, 0.0};
    const double P = 4.56e-6;
    DisturbPlate m = plate(2.0, 1, 0, 0, 0, 0, 0, 1.0, 0.0);
    DisturbPlate b = plate(2.0, 1, 0, 0, 0, 0, 0, 0.0, 0.0);
    double f[3], t[3];
    disturb_srp(&m, 1, s, P, f, t);
    ck_near(f[0], -0.5 * P * 2.0, 1e-20);
    ck_near(f[1], 0.0, 1e-20);
    disturb_srp(&b, 1, s, P, f, t);
    ck_near(f[0], -0.5 * P * 2.0 * 0.5, 1e-20);
    ck_near(f[1], -0.5 * P * 2.0 * sqrt(3.0) / 2.0, 1e-20);
}
END_TEST

START_TEST(test_srp_edge_on_away_and_dark)
{
    DisturbPlate pl = plate(1.0, 1, 0, 0, 0.3, 0.4, 0.5, 0.1, 0.2);
    const double edge[3] = {0, 1, 0}, away[3] = {-1, 0, 0}, front[3] = {1, 0, 0};
    double f[3], t[3];
    disturb_srp(&pl, 1, edge, 4.56e-6, f, t);
    ck_assert(f[0] == 0.0 && f[1] == 0.0 && f[2] == 0.0 && t[0] == 0.0 && t[1] == 0.0 && t[2] == 0.0);
    disturb_srp(&pl, 1, away, 4.56e-6, f, t);
    ck_assert(f[0] == 0.0 && t[0] == 0.0 && t[1] == 0.0 && t[2] == 0.0);
    disturb_srp(&pl, 1, front, 0.0, f, t); /* eclipse: the pressure times a lit fraction of 0 */
    ck_assert(f[0] == 0.0 && t[0] == 0.0 && t[1] == 0.0 && t[2] == 0.0);
}
END_TEST

/* A box centred on the centre of mass: every lit face's normal force acts through the CoM
 * (cp along n), and the parts along s add to (sum of s_i e_i) x s = s x s = 0, so neither SRP
 * nor drag has a torque in any direction, while the force does not vanish. */
START_TEST(test_centred_box_no_torque)
{
    DisturbPlate b[6];
    const double size[3] = {1.0, 0.6, 0.3}, c0[3] = {0, 0, 0};
    disturb_box_plates(size, c0, 0.1, 0.2, b);
    double d[3] = {0.3, -0.7, 0.5};
    for (int k = 0; k < 50; k++) {
        /* a deterministic spread of directions */
        d[0] = sin(1.3 * k + 0.2);
        d[1] = cos(2.1 * k);
        d[2] = sin(0.7 * k - 1.0);
        double n = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        double s[3] = {d[0] / n, d[1] / n, d[2] / n}, v[3] = {7500 * s[0], 7500 * s[1], 7500 * s[2]};
        double f[3], t[3];
        disturb_srp(b, 6, s, 4.56e-6, f, t);
        ck_assert(sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) > 1e-7);
        ck_assert(sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) < 1e-20);
        disturb_aero(b, 6, 1e-12, 2.2, v, f, t);
        ck_assert(sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]) > 1e-6);
        ck_assert(sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]) < 1e-19);
    }
}
END_TEST

START_TEST(test_offset_box_srp)
{
    /* Box 1 x 0.6 x 0.3 m whose centre is 0.1 m along +x from the CoM, the Sun along +y: only
     * the +y face (1 x 0.3 = 0.3 m^2, cp = (0.1, 0.3, 0)) is lit.  c_spec 0.1, c_diff 0.2:
     * F = -P 0.3 (1 + 0.1 + 0.4/3) y = -1.68720e-6 N y, tau = (0.1, 0.3, 0) x (0, F, 0)
     * = (0, 0, 0.1 F) = -1.68720e-7 N m about z. */
    DisturbPlate b[6];
    const double size[3] = {1.0, 0.6, 0.3}, c0[3] = {0.1, 0, 0}, s[3] = {0, 1, 0};
    disturb_box_plates(size, c0, 0.1, 0.2, b);
    ck_near(b[2].area_m2, 0.3, 1e-15);
    ck_near(b[2].cp_B[1], 0.3, 1e-15);
    double f[3], t[3];
    disturb_srp(b, 6, s, 4.56e-6, f, t);
    ck_near(f[1], -1.68720e-6, 1e-12);
    ck_near(t[2], -1.68720e-7, 1e-13);
    ck_near(t[0], 0.0, 1e-20);
    ck_near(t[1], 0.0, 1e-20);
}
END_TEST

START_TEST(test_aero_plate)
{
    /* A = 1 m^2 facing the flow v = 7500 m/s along +x, rho = 1e-12 kg/m^3, C_d = 2.2:
     * F = -1/2 rho C_d A |v| v = -6.1875e-5 N x; cp 0.2 m along y: tau = (0, 0, -0.2 F)
     * = +1.2375e-5 N m.  At 60 deg from the normal: half the projected area, F along -v. */
    DisturbPlate pl = plate(1.0, 1, 0, 0, 0, 0.2, 0, 0.5, 0.5);
    const double v[3] = {7500, 0, 0};
    double f[3], t[3];
    disturb_aero(&pl, 1, 1e-12, 2.2, v, f, t);
    ck_near(f[0], -6.1875e-5, 1e-12);
    ck_near(f[1], 0.0, 1e-20);
    ck_near(t[2], 1.2375e-5, 1e-12);
    const double v60[3] = {3750, 7500 * sqrt(3.0) / 2.0, 0};
    disturb_aero(&pl, 1, 1e-12, 2.2, v60, f, t);
    ck_near(f[0], -0.5 * 6.1875e-5 * 0.5, 1e-12);
    ck_near(f[1], -0.5 * 6.1875e-5 * sqrt(3.0) / 2.0, 1e-12);
    const double side[3] = {0, 7500, 0}, wake[3] = {-7500, 0, 0};
    disturb_aero(&pl, 1, 1e-12, 2.2, side, f, t);
    ck_assert(f[0] == 0.0 && f[1] == 0.0 && t[2] == 0.0);
    disturb_aero(&pl, 1, 1e-12, 2.2, wake, f, t);
    ck_assert(f[0] == 0.0 && f[1] == 0.0 && t[2] == 0.0);
}
END_TEST

START_TEST(test_atmosphere_table)
{
    /* band edges give the table's rho0; 550 km: 6.967e-13 exp(-50/63.822) = 6.967e-13 0.45684 = 3.1828e-13 */
    ck_near(atmos_density_exponential(0.0), 1.225, 1e-12);
    ck_near(atmos_density_exponential(500e3), 6.967e-13, 1e-24);
    ck_near(atmos_density_exponential(550e3), 6.967e-13 * exp(-50.0 / 63.822), 1e-24);
    ck_near(atmos_density_exponential(550e3), 3.1828e-13, 1e-17);
    ck_near(atmos_density_exponential(1000e3), 3.019e-15, 1e-26);
    /* the bands meet within 12 % (the table is a fit per band, not continuous) */
    for (int h = 25; h <= 900; h += 5) {
        double lo = atmos_density_exponential(h * 1e3 - 1e-3), hi = atmos_density_exponential(h * 1e3);
        ck_assert_msg(fabs(lo / hi - 1.0) < 0.12, "%d km: %g vs %g", h, lo, hi);
    }
    ck_assert(isnan(atmos_density_exponential(NAN)));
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
    tcase_add_test(tc, test_srp_plate_normal_to_sun);
    tcase_add_test(tc, test_srp_plate_oblique_mirror_and_absorber);
    tcase_add_test(tc, test_srp_edge_on_away_and_dark);
    tcase_add_test(tc, test_centred_box_no_torque);
    tcase_add_test(tc, test_offset_box_srp);
    tcase_add_test(tc, test_aero_plate);
    tcase_add_test(tc, test_atmosphere_table);
    suite_add_tcase(s, tc);
    return s;
}
