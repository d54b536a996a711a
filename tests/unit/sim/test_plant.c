/* Check suite for sim/plant/plant (the aggregate), end to end through the Plant API:
 * initial state, torque-free conservation, momentum change = integral of m x B, gravity-
 * gradient pitch libration at its analytic frequency, eclipse fraction of a noon-midnight
 * polar orbit, determinism by seed, the accuracy cost of holding/interpolating the field, and
 * bad inputs. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plant/plant_config.h"
#include "plant/sun.h"
#include "test_util.h"

#define PI 3.14159265358979323846

static Plant plant, plant2;

static void base_config(PlantConfig *c)
{
    plant_config_defaults(c);
    c->field_model = GEOMAG_PAPER_DIPOLE;
    mag_params_ideal(&c->mag);
    gyro_params_ideal(&c->gyro);
    c->sun.noise_rad = 0.0;
    c->tach.noise_rad_s = 0.0;
    c->tach.lsb_rad_s = 0.0;
}

static void init_ok(Plant *p, const PlantConfig *c)
{
    char err[256];
    int r = plant_init(p, c, err, (int)sizeof err);
    ck_assert_msg(r == 0, "plant_init: %s", err);
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static void cross3(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

/* v_N = dcm_BN^T v_B from q_BN (scalar-first, passive), written out independently. */
static void body_to_inertial(const double q[4], const double v_B[3], double v_N[3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double d[3][3] = {{w * w + x * x - y * y - z * z, 2 * (x * y + w * z), 2 * (x * z - w * y)},
                      {2 * (x * y - w * z), w * w - x * x + y * y - z * z, 2 * (y * z + w * x)},
                      {2 * (x * z + w * y), 2 * (y * z - w * x), w * w - x * x - y * y + z * z}};
    for (int i = 0; i < 3; i++) {
        v_N[i] = d[0][i] * v_B[0] + d[1][i] * v_B[1] + d[2][i] * v_B[2];
    }
}

START_TEST(test_initial_state)
{
    PlantConfig c;
    base_config(&c);
    c.euler_yzx0[0] = 0.1;
    c.euler_yzx0[1] = -0.2;
    c.euler_yzx0[2] = 0.3;
    c.omega0_B[0] = 0.0017;
    c.omega0_B[1] = -0.002;
    c.omega0_B[2] = 0.003;
    init_ok(&plant, &c);
    PlantTruth t;
    plant_truth(&plant, &t);
    ck_near(plant_time(&plant), 0.0, 0.0);
    for (int k = 0; k < 3; k++) {
        ck_near(t.euler_yzx[k], c.euler_yzx0[k], 1e-12);
        ck_near(t.omega_BO_B[k], c.omega0_B[k], 1e-15);
    }
    /* the orbital frame turns about -z_O at omega0: omega_BN = omega_BO + dcm_BO (0,0,-w0) */
    double w0 = sqrt(EARTH_MU_M3_S2 / pow(c.orbit.a_m, 3));
    double wn = norm3(t.omega_BN_B), wr_expected[3];
    for (int k = 0; k < 3; k++) {
        wr_expected[k] = t.omega_BN_B[k] - t.omega_BO_B[k];
    }
    ck_near(norm3(wr_expected), w0, 1e-15);
    ck_assert(wn > 0);
    /* quaternion form and inertial rate form */
    c.att_init = PLANT_ATT_QUAT_BO;
    double q[4] = {cos(0.25), 0.0, sin(0.25), 0.0}; /* 0.5 rad about y: alpha = 0.5 */
    memcpy(c.q_BO0, q, sizeof q);
    c.rate_frame = PLANT_RATE_INERTIAL;
    init_ok(&plant, &c);
    plant_truth(&plant, &t);
    ck_near(t.euler_yzx[0], 0.5, 1e-12);
    ck_near(t.euler_yzx[1], 0.0, 1e-12);
    for (int k = 0; k < 4; k++) {
        ck_near(t.q_BO[k], q[k], 1e-12);
    }
    for (int k = 0; k < 3; k++) {
        ck_near(t.omega_BN_B[k], c.omega0_B[k], 0.0);
    }
}
END_TEST

static void conservation_run(bool wheels, double *dh_max, double *de_max)
{
    PlantConfig c;
    base_config(&c);
    c.physics.gravity_gradient = false;
    memset(c.physics.residual_dipole_B, 0, sizeof c.physics.residual_dipole_B);
    double J[3][3] = {{20.0, 0.8, -0.5}, {0.8, 25.0, 0.3}, {-0.5, 0.3, 30.0}};
    memcpy(c.physics.inertia_B, J, sizeof J);
    c.physics.wheels_present = wheels;
    if (wheels) {
        c.wheel_h0[0] = 2.0;
        c.wheel_h0[1] = -1.0;
        c.wheel_h0[2] = 0.5;
    }
    c.rate_frame = PLANT_RATE_INERTIAL;
    c.omega0_B[0] = 0.05;
    c.omega0_B[1] = -0.03;
    c.omega0_B[2] = 0.02;
    init_ok(&plant, &c);
    double v[3] = {5.0, -3.0, 2.0}; /* internal torques: the wheels spin up/down */
    if (wheels) {
        plant_set_wheel_voltage(&plant, v);
    }
    PlantTruth t0, t;
    plant_truth(&plant, &t0);
    *dh_max = *de_max = 0.0;
    for (int k = 0; k < 100000; k++) { /* 1000 s */
        ck_assert_int_eq(plant_step(&plant), 0);
        if (k % 100 == 99) {
            plant_truth(&plant, &t);
            double d[3] = {t.h_total_N[0] - t0.h_total_N[0], t.h_total_N[1] - t0.h_total_N[1],
                           t.h_total_N[2] - t0.h_total_N[2]};
            *dh_max = fmax(*dh_max, norm3(d) / norm3(t0.h_total_N));
            *de_max = fmax(*de_max, fabs(t.energy_J - t0.energy_J) / t0.energy_J);
        }
    }
}

START_TEST(test_torque_free_conservation)
{
    double dh, de;
    conservation_run(false, &dh, &de);
    ck_assert_msg(dh <= 1e-9, "rigid body: |dH|/|H| = %g", dh);
    ck_assert_msg(de <= 1e-9, "rigid body: |dE|/E = %g", de);
    conservation_run(true, &dh, &de);
    ck_assert_msg(dh <= 1e-9, "with wheels driven (internal torques): |dH|/|H| = %g", dh);
    ck_assert_msg(de > 1e-6, "wheels driven must change the energy (%g)", de);
}
END_TEST

START_TEST(test_momentum_change_equals_dipole_impulse)
{
    PlantConfig c;
    base_config(&c);
    c.field_model = GEOMAG_IGRF;
    c.physics.gravity_gradient = false;
    c.physics.wheels_present = false;
    memset(c.physics.residual_dipole_B, 0, sizeof c.physics.residual_dipole_B);
    c.rate_frame = PLANT_RATE_INERTIAL;
    c.omega0_B[0] = 0.02;
    c.omega0_B[1] = -0.01;
    c.omega0_B[2] = 0.015;
    init_ok(&plant, &c);
    double duty[3] = {1.0, -1.0, 0.6};
    plant_set_coil_duty(&plant, duty);
    PlantTruth t;
    plant_truth(&plant, &t);
    double h0[3], imp[3] = {0, 0, 0}, tau_prev[3], tau_B[3], tau_N[3];
    memcpy(h0, t.h_total_N, sizeof h0);
    cross3(t.dipole_B, t.b_B, tau_B);
    body_to_inertial(t.q_BN, tau_B, tau_prev);
    const int n = 30000; /* 300 s */
    for (int k = 0; k < n; k++) {
        ck_assert_int_eq(plant_step(&plant), 0);
        plant_truth(&plant, &t);
        cross3(t.dipole_B, t.b_B, tau_B);
        body_to_inertial(t.q_BN, tau_B, tau_N);
        for (int i = 0; i < 3; i++) {
            imp[i] += 0.5 * (tau_prev[i] + tau_N[i]) * c.dt_s;
        }
        memcpy(tau_prev, tau_N, sizeof tau_N);
    }
    double d[3], e[3];
    for (int i = 0; i < 3; i++) {
        d[i] = t.h_total_N[i] - h0[i];
        e[i] = d[i] - imp[i];
    }
    /* |m| ~ 7 A m^2, |B| ~ 30 uT: ~0.05 N m s over 300 s; the trapezoid of the truth torque
     * and the in-step coupling differ at O(dt^2). */
    ck_assert_msg(norm3(d) > 0.01, "impulse too small to test: %g", norm3(d));
    ck_assert_msg(norm3(e) <= 1e-5 * norm3(d), "|dH - int m x B dt| = %g of |dH| = %g",
                  norm3(e), norm3(d));
}
END_TEST

/* Pitch libration: O has x along the velocity, y radial, z = -orbit normal, so pitch is the
 * rotation about z_O (the papers' beta), and linearized gravity gradient gives
 * beta'' = -3 w0^2 (J_x - J_y)/J_z beta: stable when the along-track moment J_x exceeds the
 * radial J_y. */
static double pitch_run(const double J[3], double dt, double t_end, double *period,
                        double *amp_max, double *offaxis_max)
{
    PlantConfig c;
    base_config(&c);
    c.physics.wheels_present = false;
    memset(c.physics.residual_dipole_B, 0, sizeof c.physics.residual_dipole_B);
    memset(c.physics.inertia_B, 0, sizeof c.physics.inertia_B);
    for (int k = 0; k < 3; k++) {
        c.physics.inertia_B[k][k] = J[k];
    }
    c.euler_yzx0[1] = 0.01;
    c.dt_s = dt;
    init_ok(&plant, &c);
    double prev = 0.01, t_prev = 0.0, first = -1.0, last = -1.0;
    int crossings = 0;
    *amp_max = *offaxis_max = 0.0;
    PlantTruth t;
    long n = (long)(t_end / dt + 0.5);
    for (long k = 0; k < n; k++) {
        ck_assert_int_eq(plant_step(&plant), 0);
        plant_truth(&plant, &t);
        double b = t.euler_yzx[1];
        *amp_max = fmax(*amp_max, fabs(b));
        *offaxis_max = fmax(*offaxis_max, fmax(fabs(t.euler_yzx[0]), fabs(t.euler_yzx[2])));
        if (prev > 0.0 && b <= 0.0) { /* downward zero crossing, interpolated */
            double tc = t_prev + dt * prev / (prev - b);
            if (first < 0) {
                first = tc;
            }
            last = tc;
            crossings++;
        }
        prev = b;
        t_prev = t.t_s;
    }
    *period = crossings >= 2 ? (last - first) / (crossings - 1) : -1.0;
    return sqrt(EARTH_MU_M3_S2 / pow(c.orbit.a_m, 3));
}

START_TEST(test_gravity_gradient_pitch_libration)
{
    const double J[3] = {80.0, 40.0, 100.0};
    double T, amp, off;
    double w0 = pitch_run(J, 0.05, 12000.0, &T, &amp, &off);
    double T_expected = 2.0 * PI / (w0 * sqrt(3.0 * (J[0] - J[1]) / J[2]));
    ck_assert_msg(T > 0, "no libration");
    ck_near(T / T_expected, 1.0, 1e-3);
    ck_near(amp, 0.01, 2e-4);     /* conservative: the amplitude neither grows nor decays */
    ck_assert_msg(off < 1e-9, "roll/yaw excited: %g", off);
    /* radial moment larger than the along-track one: the same offset diverges */
    const double Ju[3] = {40.0, 80.0, 100.0};
    pitch_run(Ju, 0.05, 3000.0, &T, &amp, &off);
    ck_assert_msg(amp > 0.1, "unstable pitch did not diverge (max %g)", amp);
}
END_TEST

START_TEST(test_eclipse_and_sun_validity)
{
    /* Polar orbit with its node on the Sun's right ascension (~281 deg at 2026-01-01): the Sun
     * lies in the orbit plane (beta = 0), so the cylindrical shadow covers the fraction
     * asin(R_E / r) / pi of the orbit. */
    PlantConfig c;
    base_config(&c);
    c.orbit.raan_rad = 281.0 * PI / 180.0;
    init_ok(&plant, &c);
    double r = c.orbit.a_m, period = 2.0 * PI / sqrt(EARTH_MU_M3_S2 / (r * r * r));
    int n_ecl = 0, n = 0;
    long steps = (long)(period / c.dt_s);
    PlantSensors s;
    PlantTruth t;
    for (long k = 0; k < steps; k++) {
        if (k % 500 == 0) {
            plant_sample_sensors(&plant, &s);
            plant_truth(&plant, &t);
            ck_assert(s.sun_valid == !t.eclipse);
            if (s.sun_valid) {
                ck_near(norm3(s.sun_B), 1.0, 1e-12);
            } else {
                ck_near(norm3(s.sun_B), 0.0, 0.0);
            }
            n_ecl += t.eclipse;
            n++;
        }
        plant_step(&plant);
    }
    double frac = (double)n_ecl / n, expected = asin(EARTH_R_MEAN_M / r) / PI;
    ck_near(frac, expected, 0.02);
}
END_TEST


/* Dark time [s] of the sun sensor over one orbit of the beta ~ 0 orbit above, sampled every
 * 0.1 s; the truth's lit fraction must stay in [0, 1] and take partial values in the
 * penumbra when the shadow is conical. */
static double sensor_dark_s(bool conical, double min_lit, int *n_partial)
{
    PlantConfig c;
    base_config(&c);
    c.orbit.raan_rad = 281.0 * PI / 180.0;
    c.dt_s = 0.1;
    c.shadow_conical = conical;
    c.sun_min_lit = min_lit;
    init_ok(&plant, &c);
    double r = c.orbit.a_m, period = 2.0 * PI / sqrt(EARTH_MU_M3_S2 / (r * r * r));
    long steps = (long)(period / c.dt_s);
    PlantSensors s;
    PlantTruth t;
    int dark = 0;
    *n_partial = 0;
    for (long k = 0; k < steps; k++) {
        plant_sample_sensors(&plant, &s);
        plant_truth(&plant, &t);
        ck_assert(t.lit_fraction >= 0.0 && t.lit_fraction <= 1.0);
        *n_partial += t.lit_fraction > 0.0 && t.lit_fraction < 1.0;
        ck_assert(s.sun_valid == !(conical ? t.lit_fraction < min_lit : t.eclipse));
        dark += !s.sun_valid;
        plant_step(&plant);
    }
    return dark * c.dt_s;
}

START_TEST(test_conical_shadow_sun_sensor)
{
    /* Tangent-cone geometry at 550 km, beta = 0 (test_sun.c): each penumbra boundary lies
     * 0.269 deg of orbit (4.3 s) outside the cylinder's edge, the umbra's 0.264 deg (4.2 s)
     * inside: a sensor that needs the whole disk is dark ~8.5 s longer per orbit than the
     * cylinder, one that needs any light ~8.4 s shorter, one at half the disk within ~1 s. */
    int np_cyl, np_all, np_any, np_half;
    double t_cyl = sensor_dark_s(false, 0.5, &np_cyl);
    double t_all = sensor_dark_s(true, 1.0, &np_all);
    double t_any = sensor_dark_s(true, 1e-6, &np_any);
    double t_half = sensor_dark_s(true, 0.5, &np_half);
    printf("sun sensor dark per orbit: cylinder %.1f s, cone needing the whole disk %.1f s, "
           "any light %.1f s, half %.1f s; %d penumbra samples\n",
           t_cyl, t_all, t_any, t_half, np_all);
    ck_assert_int_eq(np_cyl, 0);
    ck_assert(np_all > 100 && np_all < 240); /* ~17 s of penumbra at 10 Hz */
    ck_assert_msg(t_all - t_cyl > 7.0 && t_all - t_cyl < 10.0, "%g", t_all - t_cyl);
    ck_assert_msg(t_cyl - t_any > 7.0 && t_cyl - t_any < 10.0, "%g", t_cyl - t_any);
    ck_assert_msg(fabs(t_half - t_cyl) < 1.0, "%g", t_half - t_cyl);
}
END_TEST


/* SRP and drag reach the dynamics: with every other external torque off and the body at
 * rest in N, the total angular momentum changes by the truth's disturbance torque (now the
 * SRP and drag ones alone) integrated over 10 s (trapezoid; the flow turns 0.011 rad). */
START_TEST(test_env_torques_drive_the_body)
{
    PlantConfig c;
    base_config(&c);
    c.physics.gravity_gradient = false;
    c.rate_frame = PLANT_RATE_INERTIAL;
    c.omega0_B[0] = c.omega0_B[1] = c.omega0_B[2] = 0.0;
    c.orbit.raan_rad = 281.0 * PI / 180.0; /* the Sun in the orbit plane, t = 0 on the day side */
    c.disturb_srp = c.disturb_aero = true;
    c.body_box_centre_m[0] = 0.1;
    c.body_box_centre_m[1] = 0.05;
    init_ok(&plant, &c);
    PlantTruth t0, t1;
    plant_truth(&plant, &t0);
    for (int k = 0; k < 1000; k++) {
        plant_step(&plant);
    }
    plant_truth(&plant, &t1);
    double a0[3], a1[3];
    body_to_inertial(t0.q_BN, t0.torque_dist_B, a0);
    body_to_inertial(t1.q_BN, t1.torque_dist_B, a1);
    ck_assert(t0.lit_fraction == 1.0 && norm3(t0.torque_srp_B) > 1e-7 &&
              norm3(t0.torque_aero_B) > 1e-7);
    for (int i = 0; i < 3; i++) {
        ck_near(t0.torque_dist_B[i], t0.torque_srp_B[i] + t0.torque_aero_B[i], 1e-20);
        double dh = t1.h_total_N[i] - t0.h_total_N[i], want = 0.5 * (a0[i] + a1[i]) * 10.0;
        ck_near(dh, want, 0.01 * norm3(a0) * 10.0);
    }
}
END_TEST


/* The precise Sun through the (noise-free) sun sensor: the direction from the spacecraft to
 * sun_position_precise_N at the sample time, rotated into the body, within 1e-9 rad (the
 * plant interpolates the Sun between 60 s knots: 2e-11 rad). */
START_TEST(test_precise_sun_sensor)
{
    PlantConfig c;
    base_config(&c);
    c.orbit.raan_rad = 281.0 * PI / 180.0 + 0.5 * PI; /* Sun near the orbit normal: lit */
    c.sun.fov_half_rad = PI;
    c.sun_precise = true;
    init_ok(&plant, &c);
    for (int k = 0; k < 3000; k++) {
        if (k % 97 == 0) {
            PlantSensors s;
            PlantTruth t;
            plant_sample_sensors(&plant, &s);
            plant_truth(&plant, &t);
            double b_N[3], r_N[3], rs[3], sb_N[3];
            plant_field_at(&plant, s.t_s, b_N, r_N);
            sun_position_precise_N(c.orbit.epoch_jd + s.t_s / 86400.0, rs);
            double d[3] = {rs[0] - r_N[0], rs[1] - r_N[1], rs[2] - r_N[2]};
            ck_assert(s.sun_valid);
            body_to_inertial(t.q_BN, s.sun_B, sb_N);
            double cr[3];
            cross3(sb_N, d, cr);
            ck_assert_msg(norm3(cr) / norm3(d) < 1e-9, "t = %g s: %g rad", s.t_s,
                          norm3(cr) / norm3(d));
        }
        plant_step(&plant);
    }
}
END_TEST

START_TEST(test_ideal_sensors_match_truth)
{
    PlantConfig c;
    base_config(&c);
    memset(c.mag.coil_coupling_T_A, 0, sizeof c.mag.coil_coupling_T_A);
    c.rate_frame = PLANT_RATE_INERTIAL;
    c.omega0_B[0] = 0.01;
    c.omega0_B[2] = -0.02;
    c.wheel_h0[1] = 1.5;
    init_ok(&plant, &c);
    PlantSensors s;
    PlantTruth t;
    double mean_w[3] = {0, 0, 0}, w_prev[3];
    plant_truth(&plant, &t);
    memcpy(w_prev, t.omega_BN_B, sizeof w_prev);
    for (int cyc = 0; cyc < 50; cyc++) {
        plant_sample_sensors(&plant, &s);
        plant_truth(&plant, &t);
        ck_assert(s.mag_valid && s.gyro_valid && s.wheel_valid);
        ck_near(s.t_s, t.t_s, 0.0);
        for (int k = 0; k < 3; k++) {
            ck_near(s.mag_B[k], t.b_B[k], 1e-15);
            /* an integrating gyro: the mean rate over the last cycle (first sample: now) */
            ck_near(s.gyro_B[k], cyc == 0 ? t.omega_BN_B[k] : mean_w[k], 1e-12);
            ck_near(s.wheel_speed[k], t.wheel_speed[k], 1e-12);
        }
        if (cyc == 0) { /* the initial wheel momentum H = I_M Omega */
            ck_near(s.wheel_speed[1], 1.5 / c.physics.wheels[1].i_m_kgm2, 1e-12);
        }
        memset(mean_w, 0, sizeof mean_w);
        for (int k = 0; k < 10; k++) {
            plant_step(&plant);
            plant_truth(&plant, &t);
            for (int i = 0; i < 3; i++) {
                mean_w[i] += 0.5 * (w_prev[i] + t.omega_BN_B[i]) / 10.0;
            }
            memcpy(w_prev, t.omega_BN_B, sizeof w_prev);
        }
    }
    /* the coils' field at the magnetometer: K i */
    plant_config_defaults(&c); /* the coupling the defaults derive from the coil geometry */
    double K[3][3];
    memcpy(K, c.mag.coil_coupling_T_A, sizeof K);
    c.field_model = GEOMAG_PAPER_DIPOLE;
    mag_params_ideal(&c.mag);
    memcpy(c.mag.coil_coupling_T_A, K, sizeof K);
    init_ok(&plant, &c);
    double duty[3] = {1, 0, 0};
    plant_set_coil_duty(&plant, duty);
    for (int k = 0; k < 100; k++) {
        plant_step(&plant);
    }
    plant_sample_sensors(&plant, &s);
    plant_truth(&plant, &t);
    for (int k = 0; k < 3; k++) {
        ck_near(s.mag_B[k] - t.b_B[k], K[k][0] * t.coil_current[0], 1e-15);
    }
    double dm[3] = {s.mag_B[0] - t.b_B[0], s.mag_B[1] - t.b_B[1], s.mag_B[2] - t.b_B[2]};
    ck_assert(norm3(dm) > 1e-6); /* micro-tesla at full duty: must be modelled */
}
END_TEST

static void sensor_stream(Plant *p, uint64_t seed, PlantSensors out[], int n)
{
    PlantConfig c;
    plant_config_defaults(&c);
    c.field_model = GEOMAG_PAPER_DIPOLE;
    c.seed = seed;
    c.rate_frame = PLANT_RATE_INERTIAL;
    c.omega0_B[0] = c.omega0_B[1] = c.omega0_B[2] = 0.035;
    init_ok(p, &c);
    for (int i = 0; i < n; i++) {
        plant_sample_sensors(p, &out[i]);
        double duty[3] = {out[i].mag_B[0] > 0 ? 0.5 : -0.5, 0.2, -0.3};
        plant_set_coil_duty(p, duty);
        for (int k = 0; k < 10; k++) {
            plant_step(p);
        }
    }
}

START_TEST(test_determinism_by_seed)
{
    enum { N = 300 };
    static PlantSensors a[N], b[N], c[N];
    sensor_stream(&plant, 42, a, N);
    sensor_stream(&plant2, 42, b, N);
    ck_assert(memcmp(a, b, sizeof a) == 0);
    sensor_stream(&plant, 43, c, N);
    int differ = 0;
    for (int i = 0; i < N; i++) {
        differ += memcmp(a[i].mag_B, c[i].mag_B, sizeof a[i].mag_B) != 0;
    }
    ck_assert_int_gt(differ, N - 5);
}
END_TEST

/* Attitude and momentum after 600 s of full dipole on a tumbling body, IGRF field. */
static void hold_run(PlantFieldHold hold, double knot, double dt, double q[4], double h[3])
{
    PlantConfig c;
    base_config(&c);
    c.field_model = GEOMAG_IGRF;
    c.field_hold = hold;
    c.field_knot_s = knot;
    c.dt_s = dt;
    c.physics.gravity_gradient = false;
    c.physics.wheels_present = false;
    c.rate_frame = PLANT_RATE_INERTIAL;
    c.omega0_B[0] = 0.02;
    c.omega0_B[1] = -0.01;
    c.omega0_B[2] = 0.015;
    init_ok(&plant, &c);
    double duty[3] = {1.0, -1.0, 1.0};
    plant_set_coil_duty(&plant, duty);
    long n = (long)(600.0 / dt + 0.5);
    for (long k = 0; k < n; k++) {
        plant_step(&plant);
    }
    PlantTruth t;
    plant_truth(&plant, &t);
    memcpy(q, t.q_BN, sizeof t.q_BN);
    memcpy(h, t.h_total_N, sizeof t.h_total_N);
}

static double q_angle(const double a[4], const double b[4])
{
    /* |vector part of a^-1 b|, precise for small angles */
    double v[3] = {a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2],
                   a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1],
                   a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0]};
    return 2.0 * asin(fmin(1.0, norm3(v)));
}

static double rel_diff(const double a[3], const double b[3])
{
    double d[3] = {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
    return norm3(d) / norm3(b);
}

START_TEST(test_field_hold_accuracy)
{
    /* Reference: field evaluated exactly at every 1 ms step (10 evaluations per 10 ms). */
    double qr[4], hr[3], qm[4], hm[3], qs[4], hs[3], qk[4], hk[3];
    hold_run(PLANT_HOLD_MIDPOINT, 0.0, 0.001, qr, hr);
    hold_run(PLANT_HOLD_MIDPOINT, 0.0, 0.01, qm, hm);  /* once per step, midpoint */
    hold_run(PLANT_HOLD_START, 0.0, 0.01, qs, hs);     /* once per step, start */
    hold_run(PLANT_HOLD_MIDPOINT, 0.1, 0.01, qk, hk);  /* midpoint, 0.1 s knots (default) */
    double em = rel_diff(hm, hr), es = rel_diff(hs, hr), ek = rel_diff(hk, hm);
    double am = q_angle(qm, qr), as = q_angle(qs, qr), ak = q_angle(qk, qm);
    printf("field hold after 600 s full dipole: midpoint dH %.3g att %.3g rad; start dH %.3g "
           "att %.3g rad; 0.1 s knots vs exact dH %.3g att %.3g rad\n", em, am, es, as, ek, ak);
    ck_assert_msg(em < 1e-8 && am < 1e-8, "midpoint hold error %g / %g rad", em, am);
    ck_assert_msg(es > 10.0 * em, "start hold should be first order (%g vs %g)", es, em);
    /* linear knots: chord error (h^2/8)(2 w0)^2 ~ 6e-9 of |B|, one-signed, so it adds up */
    ck_assert_msg(ek < 1e-8 && ak < 1e-8, "knot interpolation error %g / %g rad", ek, ak);
}
END_TEST

/* The Cowell truth orbit under the plant's query pattern (knots ahead, samples, truth at the
 * current time): never re-run from the epoch, the plant's position is the propagator's at t,
 * and the body rate relative to O stays that of a body at rest in O when started so (the
 * frame's rate from the integrated orbit is the one the plant uses). */
START_TEST(test_cowell_orbit_in_plant)
{
    PlantConfig c;
    base_config(&c);
    c.orbit.model = ORBIT_MODEL_COWELL;
    c.physics.gravity_gradient = false;
    memset(c.physics.residual_dipole_B, 0, sizeof c.physics.residual_dipole_B);
    init_ok(&plant, &c);
    PlantSensors s;
    PlantTruth tr;
    for (int k = 0; k < 3000; k++) {
        ck_assert_int_eq(plant_step(&plant), 0);
        if (k % 10 == 9) {
            plant_sample_sensors(&plant, &s);
            plant_truth(&plant, &tr);
        }
    }
    ck_assert_uint_eq(plant.orb.restarts, 0);
    OrbitSample o;
    orbit_eval(&c.orbit, plant_time(&plant), &o);
    double b[3], r[3];
    plant_field_at(&plant, plant_time(&plant), b, r);
    for (int i = 0; i < 3; i++) {
        ck_near(r[i], o.r_N[i], 0.0);
        /* At rest in O at t = 0, no torque: omega_BO grows only with the frame's own
         * acceleration (tiny: |domega_ON| ~ 1e-9 rad/s^2 over 30 s) */
        ck_near(tr.omega_BO_B[i], 0.0, 1e-7);
    }
    ck_near(tr.u_rad, o.u_rad, 1e-12);
}
END_TEST

START_TEST(test_bad_inputs)
{
    PlantConfig c;
    char err[256];
    base_config(&c);
    c.dt_s = -0.01;
    ck_assert_int_eq(plant_init(&plant, &c, err, (int)sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "plant step"));
    base_config(&c);
    c.field_model = GEOMAG_IGRF;
    snprintf(c.igrf_path, sizeof c.igrf_path, "/nonexistent/igrf.txt");
    ck_assert_int_eq(plant_init(&plant, &c, err, (int)sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "field:"));
    base_config(&c);
    c.physics.inertia_B[0][0] = NAN;
    ck_assert_int_eq(plant_init(&plant, &c, err, (int)sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "physics"));
    base_config(&c);
    c.att_init = PLANT_ATT_QUAT_BO;
    c.q_BO0[0] = 2.0;
    ck_assert_int_eq(plant_init(&plant, &c, err, (int)sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "q_BO"));
    base_config(&c);
    c.stand_enabled = true;
    c.physics.inertia_B[1][2] = c.physics.inertia_B[2][1] = 0.1;
    ck_assert_int_eq(plant_init(&plant, &c, err, (int)sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "J_yz"));
}
END_TEST

START_TEST(test_nan_commands_rejected)
{
    PlantConfig c;
    base_config(&c);
    init_ok(&plant, &c);
    double duty[3] = {NAN, INFINITY, 0.5}, v[3] = {NAN, 1.0, 2.0};
    plant_set_coil_duty(&plant, duty);
    plant_set_wheel_voltage(&plant, v);
    ck_assert_uint_eq(plant.input_rejects, 3);
    for (int k = 0; k < 50; k++) {
        ck_assert_int_eq(plant_step(&plant), 0);
    }
    PlantTruth t;
    plant_truth(&plant, &t);
    ck_near(t.coil_current[0], 0.0, 0.0);
    ck_near(t.coil_current[1], 0.0, 0.0);
    ck_assert(t.coil_current[2] > 0.0);
    ck_assert(isfinite(t.omega_BN_B[0]) && isfinite(t.q_BN[0]));
}
END_TEST

START_TEST(test_stand_mode)
{
    PlantConfig c;
    base_config(&c);
    c.stand_enabled = true;
    c.physics.wheels_present = false;
    memset(c.physics.inertia_B, 0, sizeof c.physics.inertia_B);
    for (int k = 0; k < 3; k++) {
        c.physics.inertia_B[k][k] = 0.59;
    }
    c.physics.coils[0].m_max_Am2 = 1.66;
    c.stand.n_B[0] = 0.1; /* an axis a little off body y, as a real suspension */
    c.stand.n_B[1] = sqrt(1.0 - 0.01 - 0.0025);
    c.stand.n_B[2] = 0.05;
    c.stand_phi0_rad = 0.1;
    c.stand_phidot0_rad_s = 0.0051;
    c.stand.heading_rad = 1.2; /* reference heading off North: field and attitude agree */
    c.stand_encoder_lsb_rad = 1e-4;
    init_ok(&plant, &c);
    PlantSensors s;
    PlantTruth t0, t;
    plant_truth(&plant, &t0);
    double e_L[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int cyc = 0; cyc < 200; cyc++) {
        plant_sample_sensors(&plant, &s);
        plant_truth(&plant, &t);
        /* field: the constant lab field seen through the body attitude the truth reports */
        double b_L[3] = {0, 0, 0}, up_N[3];
        for (int i = 0; i < 3; i++) {
            double col[3];
            body_to_inertial(t.q_BN, e_L[i], col); /* row i of dcm_BL as a lab vector */
            for (int j = 0; j < 3; j++) {
                b_L[j] += col[j] * t.b_B[i];
            }
        }
        for (int j = 0; j < 3; j++) {
            ck_near(b_L[j], plant.cfg.stand.b_L_T[j], 1e-15);
            ck_near(s.mag_B[j], t.b_B[j], 1e-15); /* coil off, ideal magnetometer */
        }
        body_to_inertial(t.q_BN, c.stand.n_B, up_N);
        ck_near(up_N[2], -1.0, 1e-12); /* the suspension axis points up (-D) */
        /* the reference's body x heads heading_rad East of North: body x at phi = 0 in the
         * lab is the lab image of body x turned back by phi about n */
        {
            double x_B[3] = {1, 0, 0}, x_N[3], x_R[3], phi = plant.stand_st.phi_rad;
            body_to_inertial(t.q_BN, x_B, x_N);
            /* rotate x_N by -phi about Up (-D): Rodrigues with axis u = (0, 0, -1) */
            double cph = cos(-phi), sph = sin(-phi);
            x_R[0] = x_N[0] * cph - (-1.0) * x_N[1] * sph;
            x_R[1] = x_N[1] * cph + (-1.0) * x_N[0] * sph;
            ck_near(atan2(x_R[1], x_R[0]), 1.2, 1e-9);
        }
        /* the encoder: the turn from the reference, to its resolution */
        ck_assert(s.att_valid);
        ck_near(2.0 * atan2(s.att_q_BO[2] / c.stand.n_B[1], s.att_q_BO[0]),
                1e-4 * floor(plant.stand_st.phi_rad / 1e-4 + 0.5), 1e-9);
        ck_near(fabs(2.0 * atan2(s.att_q_BO[2] / c.stand.n_B[1], s.att_q_BO[0]) -
                     plant.stand_st.phi_rad), 0.0, 0.5e-4 + 1e-12);
        ck_near(2.0 * acos(fmin(1.0, fabs(t.q_BO[0]))), fabs(plant.stand_st.phi_rad), 1e-9);
        /* gyro: the turn plus the Earth's rotation, 7.29e-5 rad/s */
        double d[3];
        for (int k = 0; k < 3; k++) {
            d[k] = s.gyro_B[k] - t.omega_BN_B[k];
        }
        ck_near(norm3(d), EARTH_OMEGA_RAD_S, 1e-9);
        ck_assert(!s.sun_valid);
        for (int k = 0; k < 10; k++) {
            ck_assert_int_eq(plant_step(&plant), 0);
        }
    }
    /* coil off, no damping: the exact stand model keeps phi' and the energy */
    plant_truth(&plant, &t);
    ck_near(t.energy_J, t0.energy_J, 1e-12 * t0.energy_J);
    ck_near(norm3(t.omega_BN_B), 0.0051, 1e-12);
    /* coil on: the torque about n changes the rate */
    double duty[3] = {1.0, 0.0, 0.0};
    plant_set_coil_duty(&plant, duty);
    for (int k = 0; k < 1000; k++) {
        plant_step(&plant);
    }
    plant_truth(&plant, &t);
    ck_assert(fabs(t.dipole_B[0]) > 1.0 && fabs(t.dipole_B[0]) <= 1.66);
    ck_assert(fabs(norm3(t.omega_BN_B) - 0.0051) > 1e-4);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_plant");
    TCase *tc = tcase_create("plant");
    tcase_set_timeout(tc, 300);
    tcase_add_test(tc, test_initial_state);
    tcase_add_test(tc, test_torque_free_conservation);
    tcase_add_test(tc, test_momentum_change_equals_dipole_impulse);
    tcase_add_test(tc, test_gravity_gradient_pitch_libration);
    tcase_add_test(tc, test_eclipse_and_sun_validity);
    tcase_add_test(tc, test_conical_shadow_sun_sensor);
    tcase_add_test(tc, test_env_torques_drive_the_body);
    tcase_add_test(tc, test_precise_sun_sensor);
    tcase_add_test(tc, test_ideal_sensors_match_truth);
    tcase_add_test(tc, test_determinism_by_seed);
    tcase_add_test(tc, test_field_hold_accuracy);
    tcase_add_test(tc, test_bad_inputs);
    tcase_add_test(tc, test_cowell_orbit_in_plant);
    tcase_add_test(tc, test_nan_commands_rejected);
    tcase_add_test(tc, test_stand_mode);
    suite_add_tcase(s, tc);
    return s;
}
