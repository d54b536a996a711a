/* Check suite for firmware/core/slew: the paper 001 worked example, the plan's physics
 * (momentum conservation, exact inverse of (2.3)), re-planning under the voltage limit, bad
 * input, and a closed loop with a small double-precision plant inside the test.
 * The scipy oracle is tests/py/test_slew_oracle.py. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "core/slew/slew.h"
#include "fw_flown.h"
#include "test_util.h"

#define DEG (3.14159265358979323846 / 180.0)

static const float E_PAPER[3] = {-0.8f, 0.33f, 0.47f};

static SlewPlan plan_example(const SlewParams *p, Vec3f h0)
{
    SlewPlan pl;
    slew_plan(p, (float)(100.0 * DEG), v3_make(E_PAPER[0], E_PAPER[1], E_PAPER[2]), h0,
              v3_make(50.0f, 70.0f, 90.0f), &pl);
    return pl;
}

static SlewParams params(void)
{
    SlewParams p = fw_flown_slew_params();
    /* The paper's time-optimal t1: the flown slew.accel_min_s (0.4 s) lengthens a short
     * acceleration segment, which test_slew_accel checks on its own. */
    p.accel_min_s = 0.0f;
    return p;
}

START_TEST(test_defaults_valid_and_speed_gain_within_wheel_limit)
{
    SlewParams p = params();
    ck_assert_int_eq(slew_params_check(&p), ADCS_OK);
    /* mu U_ms is the no-load speed at full voltage: a 6000 rpm-class wheel. */
    ck_near(p.speed_gain * p.u_max_V, 6000.0 * 2.0 * 3.14159265358979 / 60.0, 0.01);
    ck_assert(p.speed_gain * p.u_max_V <= p.wheel_speed_max * 1.000001f);
    /* The example's H0 = 20 N m s is 133 rad/s (1273 rpm) and 5.1 V to hold. */
    ck_assert(20.0f / p.wheel_inertia < p.wheel_speed_max);
    ck_near(20.0 / (p.speed_gain * p.wheel_inertia), 5.093, 0.01);
}
END_TEST

START_TEST(test_paper_example_geometry)
{
    SlewParams p = params();
    SlewPlan pl = plan_example(&p, v3_make(20.0f, 0.0f, 0.0f));
    ck_assert_int_eq(pl.status, ADCS_OK);
    const double beta[3] = {-0.64, 0.37, 0.68}, gam[3] = {0.58, 0.47, 0.66};
    const double mu[3] = {0.0, -0.80, 0.57};
    const double R[3][3] = {{0.58, -0.8, 0.0}, {0.47, 0.33, -0.8}, {0.66, 0.47, 0.57}};
    for (int i = 0; i < 3; i++) {
        ck_near(pl.beta_B.v[i], beta[i], 0.006);
        ck_near(pl.r_xi.m[i][0], gam[i], 0.006);
        /* mu_2 = -0.818 with the unit axis; the paper's -0.80 used the unnormalized
         * (-0.8, 0.33, 0.47) (|v| = 0.985): physics (a unit axis) wins. */
        ck_near(pl.r_xi.m[i][2], mu[i], i == 1 ? 0.02 : 0.006);
        for (int j = 0; j < 3; j++) {
            /* nu column = the normalized axis: 0.812 vs the paper's 0.8 */
            ck_near(pl.r_xi.m[i][j], R[i][j], 0.02);
        }
    }
    ck_assert_int_eq(pl.major_axis, 2);
    /* R orthonormal, so R^-1 = R^T (not the paper's inverse of the rounded R). */
    Mat3f rtr = m3_mul(m3_transpose(pl.r_xi), pl.r_xi);
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            ck_near(rtr.m[i][j], i == j ? 1.0 : 0.0, 2e-6);
        }
    }
    /* H0_xi = (11.6, -16, 0): 11.66 and -16.25 with the unit axis (the paper: 20 * -0.8). */
    ck_near(pl.h0_xi.v[0], 11.6, 0.07);
    ck_near(pl.h0_xi.v[1], -16.0, 0.3);
    ck_near(pl.h0_xi.v[2], 0.0, 1e-6);
    ck_near(pl.h0_xi.v[1], 20.0 * (-0.8 / sqrt(0.64 + 0.33 * 0.33 + 0.47 * 0.47)), 1e-4);
    /* The xi1 axis lies in the plane of e and H0, (2.10): (xi1 x xi2) . e_H0 = 0. */
    ck_near(pl.r_xi.m[0][2], 0.0, 1e-6);
}
END_TEST

/* Group I sign: the paper's (2.4) pairs U = +U_ms with H = -mu I_M U_ms (1 - e^-t/Tg), which
 * (2.3) contradicts.  Physics: the body gains +I e phi', so the wheels must take -I e phi'
 * and the major-axis voltage is -sign((I e)_s) f U_ms. */
START_TEST(test_group1_sign_and_major_axis_voltage)
{
    SlewParams p = params();
    p.rotor_coupling = 0; /* the paper's (2.2)-(2.4) literally */
    SlewPlan pl = plan_example(&p, v3_zero()); /* H0 = 0: group I alone */
    ck_assert_int_eq(pl.status, ADCS_OK);
    ck_near(pl.frac, 1.0 - p.u_margin, 1e-3); /* only the feedback margin is kept */
    SlewRef r;
    slew_reference(&pl, 0.5f * pl.t1, &r);
    ck_assert(r.phi_dot > 0.0f);
    for (int i = 0; i < 3; i++) {
        ck_near(r.h_B.v[i], -pl.ie_B.v[i] * r.phi_dot, 1e-5);
        /* Acceleration: constant voltages in the ratio beta_k / beta*, (2.2). */
        ck_near(r.u_ff_V.v[i], -pl.frac * p.u_max_V * pl.beta_B.v[i] / pl.beta_B.v[2], 2e-4);
    }
    ck_near(r.u_ff_V.v[2], -pl.frac * p.u_max_V, 2e-4);
    /* With rotor coupling the motor also accelerates the rotor with the body: + T_g w' / mu. */
    p.rotor_coupling = 1;
    SlewPlan pc = plan_example(&p, v3_zero());
    SlewRef rc;
    slew_reference(&pc, 0.5f * pc.t1, &rc);
    float mu_im = p.speed_gain * p.wheel_inertia;
    for (int i = 0; i < 3; i++) {
        float u_literal = (p.motor_tau_s * rc.hdot_B.v[i] + rc.h_B.v[i]) / mu_im;
        ck_near(rc.u_ff_V.v[i] - u_literal,
                p.motor_tau_s * rc.phi_ddot * pc.e_B.v[i] / p.speed_gain, 2e-4);
    }
    ck_assert(p.motor_tau_s * rc.phi_ddot * fabsf(pc.e_B.v[2]) / p.speed_gain > 0.01f);
    /* Body momentum I w = I e phi' equals minus the wheels': total momentum stays zero. */
    Vec3f k = v3_add(v3_make(50.0f * r.omega_B.v[0], 70.0f * r.omega_B.v[1],
                             90.0f * r.omega_B.v[2]), r.h_B);
    ck_near(v3_norm(k), 0.0, 1e-5);
}
END_TEST

START_TEST(test_coast_voltage_is_not_zero)
{
    SlewParams p = params();
    SlewPlan pl = plan_example(&p, v3_make(20.0f, 0.0f, 0.0f));
    ck_assert(pl.flags & SLEW_PLAN_COAST);
    SlewRef r;
    slew_reference(&pl, 0.5f * (pl.t1 + pl.t2), &r);
    ck_assert_int_eq(r.segment, 1);
    ck_near(r.phi_dot, p.rate_max, 1e-6);
    float mu_im = p.speed_gain * p.wheel_inertia;
    for (int i = 0; i < 3; i++) {
        /* exact inverse of (2.3) */
        ck_near(r.u_ff_V.v[i], (p.motor_tau_s * r.hdot_B.v[i] + r.h_B.v[i]) / mu_im, 1e-4);
    }
    /* Group I alone needs -I e phi'_m / (mu I_M) to hold its momentum: 0.87 V on z. */
    float u1z = -pl.ie_B.v[2] * p.rate_max / mu_im;
    ck_assert(fabsf(u1z) > 0.8f);
    ck_assert(fabsf(r.u_ff_V.v[0]) > 1.0f); /* and the held H0 */
}
END_TEST

START_TEST(test_voltage_and_speed_within_limits_dense)
{
    for (int brake = 0; brake < 2; brake++) {
        SlewParams p = params();
        p.brake = (uint8_t)brake;
        SlewPlan pl = plan_example(&p, v3_make(20.0f, 0.0f, 0.0f));
        ck_assert_int_eq(pl.status, ADCS_OK);
        ck_assert(pl.flags & SLEW_PLAN_REDUCED_ACC); /* 22.7 V + 5.1 V hold > 22.8 V */
        float peak = 0.0f;
        for (int k = 0; k <= 6000; k++) {
            SlewRef r;
            slew_reference(&pl, pl.T * 1.1f * (float)k / 6000.0f, &r);
            for (int i = 0; i < 3; i++) {
                peak = fmaxf(peak, fabsf(r.u_ff_V.v[i]));
                ck_assert(fabsf(r.h_B.v[i]) / p.wheel_inertia <= p.wheel_speed_max);
            }
        }
        ck_assert(peak <= pl.u_lim_V + 0.01f);
        ck_assert(peak > 0.98f * pl.u_lim_V); /* and the limit is used: not over-reduced */
        ck_near(pl.u_lim_V, 22.8, 1e-4);
    }
}
END_TEST

START_TEST(test_replan_and_infeasible)
{
    SlewParams p = params();
    p.speed_gain = 8.73f; /* a 2000 rpm wheel: holding H0 takes 64 % of the voltage */
    p.u_margin = 0.0f;
    SlewPlan pl = plan_example(&p, v3_make(20.0f, 0.0f, 0.0f));
    ck_assert_int_eq(pl.status, ADCS_OK);
    ck_assert(pl.flags & SLEW_PLAN_REDUCED_ACC);
    ck_assert(pl.frac < 0.5f && pl.frac > 0.05f);
    ck_assert(pl.evals <= (uint32_t)SLEW_PLAN_MAX_EVALS);
    SlewPlan p0 = plan_example(&p, v3_zero());
    ck_near(p0.frac, 1.0, 1e-6);
    ck_assert(!(p0.flags & SLEW_PLAN_REDUCED_ACC));
    ck_assert(p0.T < pl.T);
    /* 40 N m s cannot be held under 24 V with this motor: refused, hold plan. */
    SlewPlan bad = plan_example(&p, v3_make(40.0f, 0.0f, 0.0f));
    ck_assert_int_eq(bad.status, ADCS_E_RANGE);
    ck_near(bad.T, 0.0, 0.0);
    SlewRef r;
    slew_reference(&bad, 5.0f, &r);
    ck_near(r.phi, 0.0, 0.0);
    ck_near(r.h_B.v[0], 40.0, 1e-5);
    /* A torque limit forces the rate down too. */
    p = params();
    p.hdot_max = 1.0f;
    pl = plan_example(&p, v3_make(20.0f, 0.0f, 0.0f));
    ck_assert_int_eq(pl.status, ADCS_OK);
    for (int k = 0; k <= 2000; k++) {
        SlewRef rr;
        slew_reference(&pl, pl.T * (float)k / 2000.0f, &rr);
        for (int i = 0; i < 3; i++) {
            ck_assert(fabsf(rr.hdot_B.v[i]) <= 1.0f + 0.05f);
        }
    }
}
END_TEST

/* Independent solve (double Newton) of the no-coast mirrored profile, and the BANG closed
 * form against the analytic single-axis bound. */
START_TEST(test_short_slew_analytic_times)
{
    SlewParams p = params();
    p.u_margin = 0.0f;
    SlewPlan pl;
    double phi0 = 0.5 * DEG; /* below the 0.57 deg it takes to reach and leave 0.08 1/s */
    slew_plan(&p, (float)phi0, v3_make(E_PAPER[0], E_PAPER[1], E_PAPER[2]), v3_zero(),
              v3_make(50.0f, 70.0f, 90.0f), &pl);
    ck_assert_int_eq(pl.status, ADCS_OK);
    ck_assert(!(pl.flags & SLEW_PLAN_COAST));
    double n = sqrt(0.64 + 0.33 * 0.33 + 0.47 * 0.47);
    double d = 90.0 * 0.47 / n, tg = 3.33;
    double winf = 6000.0 * 2.0 * 3.14159265358979 / 60.0 / 24.0 * 0.15 * 24.0 / d;
    double t1 = 0.1;
    for (int k = 0; k < 50; k++) { /* w tg (x - 1 + e^-x) = phi0/2 */
        double f = winf * (t1 - tg * (1.0 - exp(-t1 / tg))) - 0.5 * phi0;
        t1 -= f / (winf * (1.0 - exp(-t1 / tg)));
    }
    ck_near(pl.T, 2.0 * t1, 1e-4 * t1);
    SlewRef a, b;
    slew_reference(&pl, pl.t1 * 0.9999f, &a);
    slew_reference(&pl, pl.t1 * 1.0001f, &b);
    ck_near(a.phi_dot, b.phi_dot, 1e-4 * a.phi_dot); /* rate continuous at the switch */
    slew_reference(&pl, pl.T, &a);
    ck_near(a.phi, phi0, 1e-7);
    /* BANG: -tg w ln(1 - x^2) = phi0, T = tg ln((1 + x)/(1 - x)). */
    p.brake = (uint8_t)SLEW_BRAKE_BANG;
    slew_plan(&p, (float)phi0, v3_make(E_PAPER[0], E_PAPER[1], E_PAPER[2]), v3_zero(),
              v3_make(50.0f, 70.0f, 90.0f), &pl);
    double x = sqrt(1.0 - exp(-phi0 / (tg * winf)));
    ck_near(pl.T, tg * log((1.0 + x) / (1.0 - x)), 1e-3 * pl.T);
    ck_assert(pl.T < 2.0 * t1); /* time-optimal braking beats the paper's mirrored one */
    slew_reference(&pl, pl.T, &a);
    ck_near(a.phi, phi0, 1e-6);
    slew_reference(&pl, pl.T * 0.99999f, &a);
    ck_near(a.phi_dot, 0.0, 1e-5);
}
END_TEST

START_TEST(test_bad_plan_input)
{
    SlewParams p = params();
    SlewPlan pl;
    Vec3f e = v3_make(1, 0, 0), h0 = v3_zero(), I = v3_make(50, 70, 90);
    ck_assert_int_eq(slew_plan(&p, NAN, e, h0, I, &pl), ADCS_E_NONFINITE);
    ck_assert_int_eq(pl.status, ADCS_E_NONFINITE);
    ck_near(pl.T, 0.0, 0.0);
    ck_assert_int_eq(slew_plan(&p, 1.0f, v3_zero(), h0, I, &pl), ADCS_E_ZERO);
    ck_assert_int_eq(slew_plan(&p, 1.0f, e, v3_make(0, INFINITY, 0), I, &pl), ADCS_E_NONFINITE);
    ck_assert_int_eq(slew_plan(&p, 1.0f, e, h0, v3_make(50, 0, 90), &pl), ADCS_E_RANGE);
    ck_assert_int_eq(slew_plan(&p, 7.0f, e, h0, I, &pl), ADCS_E_RANGE);
    /* a negative angle is a positive one about -e */
    ck_assert_int_eq(slew_plan(&p, -1.0f, e, h0, I, &pl), ADCS_OK);
    ck_near(pl.e_B.v[0], -1.0, 0.0);
    ck_near(pl.phi0, 1.0, 1e-7);
    /* zero angle: done at once */
    ck_assert_int_eq(slew_plan(&p, 0.0f, v3_zero(), h0, I, &pl), ADCS_OK);
    ck_near(pl.T, 0.0, 0.0);
    /* every parameter is checked */
    float *fields[] = {&p.wheel_inertia, &p.speed_gain, &p.motor_tau_s, &p.u_max_V,
                       &p.rate_max, &p.wheel_speed_max, &p.cycle_dt_s, &p.k_rate,
                       &p.att_err_max, &p.done_att_rad, &p.done_rate};
    for (unsigned k = 0; k < sizeof fields / sizeof fields[0]; k++) {
        SlewParams q = params();
        float *f = (float *)((char *)&q + ((char *)fields[k] - (char *)&p));
        *f = 0.0f;
        ck_assert_int_eq(slew_params_check(&q), ADCS_E_PARAM);
        *f = NAN;
        ck_assert_int_eq(slew_plan(&q, 1.0f, e, h0, I, &pl), ADCS_E_PARAM);
    }
    SlewParams q = params();
    q.brake = 7;
    ck_assert_int_eq(slew_params_check(&q), ADCS_E_PARAM);
    q = params();
    q.u_margin = 0.95f;
    ck_assert_int_eq(slew_params_check(&q), ADCS_E_PARAM);
    q = params();
    q.hdot_max = -1.0f;
    ck_assert_int_eq(slew_params_check(&q), ADCS_E_PARAM);
    ck_assert_int_eq(slew_params_check(NULL), ADCS_E_PARAM);
}
END_TEST

START_TEST(test_plan_from_attitude)
{
    SlewParams p = params();
    Vec3f e;
    v3_normalize(v3_make(E_PAPER[0], E_PAPER[1], E_PAPER[2]), &e);
    Quatf q0 = {{0.3f, -0.5f, 0.7f, 0.4f}};
    q_normalize(q0, &q0);
    Quatf qt = q_mul(q0, q_from_axis_angle(e, (float)(100.0 * DEG)));
    SlewPlan pl;
    Vec3f wheel = v3_make(20.0f / p.wheel_inertia, 0.0f, 0.0f);
    ck_assert_int_eq(slew_plan_from_attitude(&p, q0, qt, wheel, v3_make(50, 70, 90), &pl),
                     ADCS_OK);
    ck_near(pl.phi0, 100.0 * DEG, 2e-6);
    for (int i = 0; i < 3; i++) {
        ck_near(pl.e_B.v[i], e.v[i], 2e-6);
    }
    ck_near(pl.h0_B.v[0], 20.0, 1e-4);
    /* The reference attitude at T is the target. */
    Quatf qe = q_mul(q_conj(slew_reference_attitude(&pl, q0, pl.T + 1.0f)), qt);
    ck_near(q_angle(qe), 0.0, 1e-5);
    Quatf bad = {{NAN, 0, 0, 0}};
    ck_assert_int_eq(slew_plan_from_attitude(&p, bad, qt, wheel, v3_make(50, 70, 90), &pl),
                     ADCS_E_NONFINITE);
    ck_assert_int_eq(pl.status, ADCS_E_NONFINITE);
}
END_TEST

/* ---- a small plant: rigid body + three first-order wheel motors, double, RK4 ---------- */
typedef struct {
    double q[4], w[3], h[3];
} Plant;
typedef struct {
    double I[3], mu_im, tg, i_m;
    double u[3];
} PlantPar;

static void plant_deriv(const PlantPar *pp, const Plant *x, Plant *d)
{
    /* h = I_M Omega (relative); the motor torque drives the rotor's absolute rate:
     * (I - I_M) w' = -w x (I w + h) - tau,  h' = tau - I_M w'  (as sim/plant's gyrostat). */
    double k[3], tau[3];
    for (int i = 0; i < 3; i++) {
        k[i] = pp->I[i] * x->w[i] + x->h[i];
        tau[i] = (pp->mu_im * pp->u[i] - x->h[i]) / pp->tg;
    }
    double wxk[3] = {x->w[1] * k[2] - x->w[2] * k[1], x->w[2] * k[0] - x->w[0] * k[2],
                     x->w[0] * k[1] - x->w[1] * k[0]};
    for (int i = 0; i < 3; i++) {
        d->w[i] = (-wxk[i] - tau[i]) / (pp->I[i] - pp->i_m);
        d->h[i] = tau[i] - pp->i_m * d->w[i];
    }
    /* d/dt q = 1/2 q (x) [0, w] (the firmware's convention, pinned in test_math.c) */
    const double *q = x->q, *w = x->w;
    d->q[0] = 0.5 * (-q[1] * w[0] - q[2] * w[1] - q[3] * w[2]);
    d->q[1] = 0.5 * (q[0] * w[0] + q[2] * w[2] - q[3] * w[1]);
    d->q[2] = 0.5 * (q[0] * w[1] - q[1] * w[2] + q[3] * w[0]);
    d->q[3] = 0.5 * (q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
}

static void plant_axpy(Plant *o, const Plant *x, const Plant *d, double s)
{
    const double *xs = (const double *)x, *ds = (const double *)d;
    double *os = (double *)o;
    for (int i = 0; i < 10; i++) {
        os[i] = xs[i] + s * ds[i];
    }
}

static void plant_step(const PlantPar *pp, Plant *x, double dt)
{
    Plant k1, k2, k3, k4, t;
    plant_deriv(pp, x, &k1);
    plant_axpy(&t, x, &k1, 0.5 * dt);
    plant_deriv(pp, &t, &k2);
    plant_axpy(&t, x, &k2, 0.5 * dt);
    plant_deriv(pp, &t, &k3);
    plant_axpy(&t, x, &k3, dt);
    plant_deriv(pp, &t, &k4);
    double *xs = (double *)x;
    const double *a = (double *)&k1, *b = (double *)&k2, *c = (double *)&k3, *d = (double *)&k4;
    for (int i = 0; i < 10; i++) {
        xs[i] += dt / 6.0 * (a[i] + 2.0 * b[i] + 2.0 * c[i] + d[i]);
    }
    double n = sqrt(x->q[0] * x->q[0] + x->q[1] * x->q[1] + x->q[2] * x->q[2] + x->q[3] * x->q[3]);
    for (int i = 0; i < 4; i++) {
        x->q[i] /= n;
    }
}

typedef struct {
    double err_deg, w_end, u_peak, t_done;
    double phidot_peak; /* [rad/s] largest body rate along e, sampled every 1 ms */
    uint32_t saturated;
} LoopResult;

/* How the loop is flown: the gyro either reports the instantaneous rate or (gyro_mean) the
 * mean over the last cycle, as the plant's integrating gyro; rate_mean and accel_min_s go to
 * SlewParams. */
typedef struct {
    bool  gyro_mean;
    uint8_t rate_mean;
    float accel_min_s;
} LoopGyro;

static const LoopGyro GYRO_INSTANT = {false, 0u, 0.0f};
static const LoopGyro GYRO_MEAN = {true, 1u, 0.0f};

/* Run SLEW from q0 for T + 15 s at 10 Hz.  inertia_scale perturbs the true plant, w0 is an
 * initial body rate, use_att = false runs the feedforward alone. */
static LoopResult run_loop_g(double inertia_scale, const double w0[3], bool use_att, LoopGyro g)
{
    SlewParams p = params();
    p.rate_mean = g.rate_mean;
    p.accel_min_s = g.accel_min_s;
    Vec3f I = v3_make(50, 70, 90);
    Quatf q0 = {{0.9f, 0.1f, -0.3f, 0.2f}};
    q_normalize(q0, &q0);
    Vec3f e;
    v3_normalize(v3_make(E_PAPER[0], E_PAPER[1], E_PAPER[2]), &e);
    Quatf qt = q_mul(q0, q_from_axis_angle(e, (float)(100.0 * DEG)));
    Vec3f wheel = v3_make(20.0f / p.wheel_inertia, 0, 0);
    SlewPlan pl;
    ck_assert_int_eq(slew_plan_from_attitude(&p, q0, qt, wheel, I, &pl), ADCS_OK);
    SlewState st;
    ck_assert_int_eq(slew_start(&st, &p, &pl, q0, 1000000u), ADCS_OK);

    PlantPar pp = {{50 * inertia_scale, 70 * inertia_scale, 90 * inertia_scale},
                   (double)p.speed_gain * (double)p.wheel_inertia, (double)p.motor_tau_s,
                   (double)p.wheel_inertia, {0, 0, 0}};
    Plant x = {{q0.q[0], q0.q[1], q0.q[2], q0.q[3]}, {w0[0], w0[1], w0[2]}, {20.0, 0, 0}};
    LoopResult res = {0, 0, 0, -1, 0, 0};
    double w_sum[3] = {w0[0], w0[1], w0[2]}; /* mean rate over the last cycle */
    int n_cycles = (int)((pl.T + 15.0f) / p.cycle_dt_s);
    for (int k = 0; k <= n_cycles; k++) {
        SlewInput in;
        in.t_us = 1000000u + (uint64_t)k * 100000u;
        for (int i = 0; i < 4; i++) {
            in.q_BR.q[i] = (float)x.q[i];
        }
        for (int i = 0; i < 3; i++) {
            in.omega_BR_B.v[i] = (float)(g.gyro_mean ? w_sum[i] : x.w[i]);
            in.wheel_speed.v[i] = (float)(x.h[i] / (double)p.wheel_inertia);
        }
        in.att_valid = use_att;
        in.wheel_valid = true;
        SlewOutput out;
        slew_update(&st, &p, &in, &out);
        for (int i = 0; i < 3; i++) {
            ck_assert(fabsf(out.wheel_voltage_V[i]) <= p.u_max_V);
            pp.u[i] = out.wheel_voltage_V[i];
            res.u_peak = fmax(res.u_peak, fabs(pp.u[i]));
        }
        if (out.done && res.t_done < 0) {
            res.t_done = out.t_s;
        }
        for (int i = 0; i < 3; i++) {
            w_sum[i] = 0.0;
        }
        for (int j = 0; j < 100; j++) {
            double wa[3] = {x.w[0], x.w[1], x.w[2]};
            plant_step(&pp, &x, 1e-3);
            double pd = 0.0;
            for (int i = 0; i < 3; i++) {
                w_sum[i] += 0.5 * (wa[i] + x.w[i]) / 100.0; /* trapezoid, as sim/plant */
                pd += x.w[i] * (double)pl.e_B.v[i];
            }
            res.phidot_peak = fmax(res.phidot_peak, pd);
        }
    }
    Quatf qf = {{(float)x.q[0], (float)x.q[1], (float)x.q[2], (float)x.q[3]}};
    res.err_deg = q_angle(q_mul(q_conj(qt), qf)) / DEG;
    res.w_end = sqrt(x.w[0] * x.w[0] + x.w[1] * x.w[1] + x.w[2] * x.w[2]);
    res.saturated = st.n_saturated;
    return res;
}

static LoopResult run_loop(double inertia_scale, const double w0[3], bool use_att)
{
    return run_loop_g(inertia_scale, w0, use_att, GYRO_MEAN);
}

/* Momentum conservation, computed here in double: H0 stays fixed inertially, so in body
 * axes H(t) = Rot(e, -phi) H0 - (I e) phi' (Rodrigues). */
START_TEST(test_reference_conserves_momentum)
{
    SlewParams p = params();
    for (int brake = 0; brake < 2; brake++) {
        p.brake = (uint8_t)brake;
        SlewPlan pl = plan_example(&p, v3_make(20.0f, 0.0f, 0.0f));
        double n = sqrt(0.64 + 0.33 * 0.33 + 0.47 * 0.47);
        double e[3] = {-0.8 / n, 0.33 / n, 0.47 / n}, h0[3] = {20.0, 0.0, 0.0};
        double I[3] = {50, 70, 90};
        for (int k = 0; k <= 400; k++) {
            SlewRef r;
            slew_reference(&pl, (pl.T + 1.0f) * (float)k / 400.0f, &r);
            double c = cos(-(double)r.phi), s = sin(-(double)r.phi);
            double ed = e[0] * h0[0] + e[1] * h0[1] + e[2] * h0[2];
            double exh[3] = {e[1] * h0[2] - e[2] * h0[1], e[2] * h0[0] - e[0] * h0[2],
                             e[0] * h0[1] - e[1] * h0[0]};
            for (int i = 0; i < 3; i++) {
                double hr = h0[i] * c + exh[i] * s + e[i] * ed * (1.0 - c);
                ck_near(r.h_B.v[i], hr - I[i] * e[i] * (double)r.phi_dot, 2e-4);
            }
        }
    }
}
END_TEST

START_TEST(test_closed_loop_nominal)
{
    const double w0[3] = {0, 0, 0};
    LoopResult ff = run_loop(1.0, w0, false);
    /* the zero-order-hold feedforward alone already lands the nominal slew */
    ck_assert_msg(ff.err_deg < 0.05, "feedforward only %g deg", ff.err_deg);
    LoopResult r = run_loop(1.0, w0, true);
    printf("slew closed loop nominal: final error %.2e deg, |w| %.2e rad/s, done at %.1f s, "
           "peak |U| %.2f V\n", r.err_deg, r.w_end, r.t_done, r.u_peak);
    ck_assert_msg(r.err_deg < 0.05, "final error %g deg", r.err_deg);
    ck_assert(r.w_end < 1e-4);
    ck_assert(r.t_done > 0.0);
    ck_assert(r.u_peak <= 24.0);
}
END_TEST

START_TEST(test_closed_loop_perturbed_needs_feedback)
{
    /* 8 % inertia error and an initial tumble of 0.1 deg/s per axis */
    const double w0[3] = {1.7e-3, -1.7e-3, 1.7e-3};
    LoopResult fb = run_loop(1.08, w0, true);
    LoopResult ff = run_loop(1.08, w0, false);
    printf("slew closed loop, inertia +8%%, 0.1 deg/s tumble: %.2e deg with feedback "
           "(done at %.1f s, %u saturated cycles), %.3f deg feedforward only\n",
           fb.err_deg, fb.t_done, (unsigned)fb.saturated, ff.err_deg);
    ck_assert_msg(fb.err_deg < 0.1, "with feedback %g deg", fb.err_deg);
    ck_assert(fb.w_end < 2e-4);
    ck_assert(fb.t_done > 0.0);
    ck_assert_msg(ff.err_deg > 10.0 * fb.err_deg && ff.err_deg > 1.0,
                  "feedforward alone %g deg vs %g", ff.err_deg, fb.err_deg);
}
END_TEST

START_TEST(test_closed_loop_instantaneous_gyro_lands_too)
{
    const double w0[3] = {0, 0, 0};
    LoopResult r = run_loop_g(1.0, w0, true, GYRO_INSTANT);
    ck_assert_msg(r.err_deg < 0.05, "final error %g deg", r.err_deg);
    ck_assert(r.w_end < 1e-4 && r.t_done > 0.0);
}
END_TEST

START_TEST(test_closed_loop_keeps_the_rate_limit)
{
    /* The app's shortest acceleration (0.4 s), an integrating gyro (the mean rate over the
     * last cycle, as sim/plant's) and a start off rest (0.2 deg/s per axis, as a SLEW entered
     * from STABILIZE): the body stays within phi'_m.  Compared with the instantaneous
     * reference (rate_mean = 0) the same gyro makes the loop overshoot it. */
    const double w0[3] = {3.5e-3, -3.5e-3, 3.5e-3};
    const float lim = params().rate_max;
    LoopGyro g = {true, 1u, 0.4f}, g_inst_ref = {true, 0u, 0.4f};
    LoopResult r = run_loop_g(1.0, w0, true, g);
    LoopResult bad = run_loop_g(1.0, w0, true, g_inst_ref);
    printf("slew peak rate along e (limit %.3f): %.4f 1/s with the mean-rate comparison, %.4f "
           "against the instantaneous reference\n", (double)lim, r.phidot_peak, bad.phidot_peak);
    ck_assert_msg(r.phidot_peak <= 1.01 * lim, "peak %g", r.phidot_peak);
    ck_assert_msg(bad.phidot_peak > 1.05 * lim, "peak %g", bad.phidot_peak);
    ck_assert_msg(r.err_deg < 0.05 && r.t_done > 0.0, "final error %g deg", r.err_deg);
}
END_TEST

START_TEST(test_update_bad_input)
{
    SlewParams p = params();
    SlewState st;
    SlewOutput out;
    SlewInput in;
    memset(&in, 0, sizeof in);
    in.q_BR = q_identity();
    in.wheel_speed = v3_make(100.0f, 0, 0);
    in.att_valid = in.wheel_valid = true;
    slew_reset(&st);
    /* not started: hold the wheels (not 0 V, which would spin them down) */
    ck_assert_int_eq(slew_update(&st, &p, &in, &out), ADCS_E_STATE);
    ck_near(out.wheel_voltage_V[0], 100.0 / p.speed_gain, 1e-5);
    SlewPlan pl = plan_example(&p, v3_make(20.0f, 0, 0));
    ck_assert_int_eq(slew_start(&st, &p, &pl, q_identity(), 500u), ADCS_OK);
    in.wheel_speed = v3_make(20.0f / p.wheel_inertia, 0, 0);
    in.t_us = 500u;
    ck_assert_int_eq(slew_update(&st, &p, &in, &out), ADCS_OK);
    float u0 = out.wheel_voltage_V[2];
    /* same time again: stale, last command repeated */
    ck_assert_int_eq(slew_update(&st, &p, &in, &out), ADCS_E_STALE);
    ck_near(out.wheel_voltage_V[2], u0, 0.0);
    in.t_us = 400u;
    ck_assert_int_eq(slew_update(&st, &p, &in, &out), ADCS_E_STALE);
    ck_assert_uint_eq(st.n_rejected, 2);
    /* NaN rate: feedforward only, counted */
    in.t_us = 100500u;
    in.omega_BR_B = v3_make(NAN, 0, 0);
    ck_assert_int_eq(slew_update(&st, &p, &in, &out), ADCS_E_NONFINITE);
    ck_assert(!out.feedback);
    for (int i = 0; i < 3; i++) {
        ck_assert(isfinite(out.wheel_voltage_V[i]) && fabsf(out.wheel_voltage_V[i]) <= 24.0f);
    }
    ck_assert(out.faults & SLEW_FAULT_NONFINITE);
    /* wheels invalid: plan momentum assumed */
    in.omega_BR_B = v3_zero();
    in.wheel_valid = false;
    in.t_us = 200500u;
    ck_assert_int_eq(slew_update(&st, &p, &in, &out), ADCS_E_INVALID);
    ck_assert(out.faults & SLEW_FAULT_WHEEL_INV);
    ck_assert_uint_eq(st.n_degraded, 2);
    /* a huge attitude error saturates, never beyond the limit */
    in.wheel_valid = true;
    in.q_BR = q_from_axis_angle(v3_make(0, 0, 1), 3.0f);
    in.omega_BR_B = v3_make(0.0f, 0.0f, 2.0f);
    in.t_us = 300500u;
    slew_update(&st, &p, &in, &out);
    for (int i = 0; i < 3; i++) {
        ck_assert(fabsf(out.wheel_voltage_V[i]) <= 24.0f);
    }
    ck_assert(out.faults & SLEW_FAULT_SATURATED);
    /* a failed plan cannot be started */
    SlewPlan bad;
    slew_plan(&p, NAN, v3_zero(), v3_zero(), v3_make(50, 70, 90), &bad);
    ck_assert_int_eq(slew_start(&st, &p, &bad, q_identity(), 0u), ADCS_E_STATE);
}
END_TEST

/* A slew about the z principal axis with H0 = 0 is single-axis: D = I_z, w_inf = mu I_M U /
 * I_z, and both profiles' times follow by hand from phi' = w_inf (1 - e^-t/Tg) (accel) and
 * the brake's own first-order solution; the planner gets them from its float helpers. */
START_TEST(test_single_axis_profile_times_by_hand)
{
    for (int brake = 0; brake < 2; brake++) {
        SlewParams p = params();
        p.brake = (uint8_t)brake;
        p.rotor_coupling = 0; /* (2.3) literally: the accel voltage is exactly U_ms */
        p.u_margin = 0.0f;
        const double phi0 = 100.0 * DEG, tg = 3.33, wm = 0.08;
        SlewPlan pl;
        ck_assert_int_eq(slew_plan(&p, (float)phi0, v3_make(0, 0, 1), v3_zero(),
                                   v3_make(50.0f, 70.0f, 90.0f), &pl), ADCS_OK);
        ck_assert(pl.flags & SLEW_PLAN_COAST);
        ck_assert(!(pl.flags & (SLEW_PLAN_REDUCED_ACC | SLEW_PLAN_REDUCED_RATE)));
        ck_assert_int_eq(pl.major_axis, 2);
        double mu = 6000.0 * 2.0 * 3.14159265358979 / 60.0 / 24.0;
        double winf = mu * 0.15 * 24.0 / 90.0; /* 1.047 rad/s */
        double x = wm / winf;
        double t1 = -tg * log(1.0 - x);                    /* w_inf (1 - e^-t1/Tg) = w_m */
        double phi_acc = winf * (t1 - tg * x);             /* integral of the rise */
        double t_brake, phi_brake;
        if (brake == SLEW_BRAKE_MIRRORED) {
            t_brake = t1;
            phi_brake = phi_acc;
        } else { /* phi' = -w_inf + (w_m + w_inf) e^-s/Tg reaches 0 at s = Tg ln(1 + x) */
            t_brake = tg * log(1.0 + x);
            phi_brake = -winf * t_brake + (wm + winf) * tg * (1.0 - exp(-t_brake / tg));
        }
        double t2 = t1 + (phi0 - phi_acc - phi_brake) / wm;
        ck_near(pl.w_inf, winf, 1e-5 * winf);
        ck_near(pl.t1, t1, 1e-4 * t1);
        ck_near(pl.t2, t2, 1e-4 * t2);
        ck_near(pl.T, t2 + t_brake, 1e-4 * t2);
        /* The reference on each segment: rise, coast line, end at phi0 at rest. */
        SlewRef r;
        slew_reference(&pl, (float)(0.5 * t1), &r);
        ck_assert_int_eq(r.segment, 0);
        ck_near(r.phi_dot, winf * (1.0 - exp(-0.5 * t1 / tg)), 1e-5 * wm);
        ck_near(r.u_ff_V.v[2], -24.0, 1e-4); /* (2.2): the major wheel at -sign(I e) U_ms */
        double tc = 0.5 * (t1 + t2);
        slew_reference(&pl, (float)tc, &r);
        ck_assert_int_eq(r.segment, 1);
        ck_near(r.phi, phi_acc + wm * (tc - t1), 1e-5 * phi0);
        ck_near(r.phi_dot, wm, 1e-6);
        slew_reference(&pl, (float)(t2 + t_brake), &r);
        ck_near(r.phi, phi0, 1e-5 * phi0);
        ck_near(r.phi_dot, 0.0, 1e-6);
    }
}
END_TEST

/* Holding H0 before any turn: per wheel |H0_s| / (mu I_M) <= U_ms (1 - margin) and
 * |H0_s| / I_M <= wheel_speed_max, limits worked out by hand from the parameters.  A zero
 * angle isolates the check: the plan is the hold itself. */
START_TEST(test_plan_h0_hold_limits)
{
    SlewParams p = params();
    Vec3f I = v3_make(50.0f, 70.0f, 90.0f), e = v3_make(1, 0, 0);
    double mu_im = 6000.0 * 2.0 * 3.14159265358979 / 60.0 / 24.0 * 0.15; /* 3.927 N m s/V */
    double h_u = 24.0 * (1.0 - 0.05) * mu_im;                             /* 89.5 N m s */
    SlewPlan pl;
    ck_assert_int_eq(slew_plan(&p, 0.0f, e, v3_make(0, (float)(0.99 * h_u), 0), I, &pl),
                     ADCS_OK);
    ck_near(pl.T, 0.0, 0.0);
    ck_near(pl.u_peak_V, 0.99 * h_u / mu_im, 1e-4); /* 22.57 V */
    ck_assert_int_eq(slew_plan(&p, 0.0f, e, v3_make(0, 0, (float)(-1.01 * h_u)), I, &pl),
                     ADCS_E_RANGE);
    ck_assert_int_eq(pl.status, ADCS_E_RANGE);
    /* A slower wheel: 100 rad/s * 0.15 kg m^2 = 15 N m s, below the voltage's 89.5. */
    p.wheel_speed_max = 100.0f;
    ck_assert_int_eq(slew_plan(&p, 0.0f, e, v3_make(14.9f, 0, 0), I, &pl), ADCS_OK);
    ck_assert_int_eq(slew_plan(&p, 0.0f, e, v3_make(15.1f, 0, 0), I, &pl), ADCS_E_RANGE);
}
END_TEST

/* Feedforward only (attitude invalid): the voltage held over one cycle must take the
 * measured wheel momentum to the reference's one cycle ahead under the exact solution of
 * (2.3), H(t + dt) = a H(t) + (1 - a) mu I_M U, a = exp(-dt/Tg), computed here in double. */
START_TEST(test_update_zoh_voltage_lands_on_reference)
{
    SlewParams p = params();
    p.rotor_coupling = 0;
    SlewPlan pl = plan_example(&p, v3_make(20.0f, 0.0f, 0.0f));
    ck_assert_int_eq(pl.status, ADCS_OK);
    SlewState st;
    ck_assert_int_eq(slew_start(&st, &p, &pl, q_identity(), 0u), ADCS_OK);
    const double mu_im = (double)p.speed_gain * 0.15, a = exp(-0.1 / 3.33);
    const float ts[3] = {0.5f * pl.t1, 0.5f * (pl.t1 + pl.t2), pl.t2 + 0.3f * (pl.T - pl.t2)};
    for (int k = 0; k < 3; k++) {
        float t = (float)(int)(ts[k] * 10.0f) * 0.1f; /* on the 10 Hz grid */
        SlewRef r0, r1;
        slew_reference(&pl, t, &r0);
        slew_reference(&pl, t + 0.1f, &r1);
        SlewInput in;
        memset(&in, 0, sizeof in);
        in.t_us = (uint64_t)(t * 10.0f + 0.5f) * 100000u;
        in.q_BR = q_identity();
        in.wheel_valid = true; /* att_valid false: no feedback */
        in.wheel_speed = v3_scale(r0.h_B, 1.0f / p.wheel_inertia);
        SlewOutput out;
        ck_assert_int_eq(slew_update(&st, &p, &in, &out), ADCS_E_INVALID);
        ck_assert(!out.feedback);
        for (int i = 0; i < 3; i++) {
            double u = out.wheel_voltage_V[i];
            ck_assert(fabs(u) < 24.0);
            double h_next = a * (double)r0.h_B.v[i] + (1.0 - a) * mu_im * u;
            ck_near(h_next, r1.h_B.v[i], 2e-4);
        }
    }
}
END_TEST

/* After T the reference rests at phi0: with the body turned by theta about z from it, at
 * rest, and the wheels at rest (H0 = 0), the command is only the momentum-level PD step
 * dH = k_rate I (0 - (0 - k_att th)) over the ZOH gain g = mu I_M (1 - e^-dt/Tg), with
 * th = 2 sin(theta/2) z; done only within done_att_rad and done_rate. */
START_TEST(test_update_feedback_and_done_by_hand)
{
    SlewParams p = params();
    SlewPlan pl = plan_example(&p, v3_zero());
    ck_assert_int_eq(pl.status, ADCS_OK);
    Quatf q0 = q_identity();
    const double g = (double)p.speed_gain * 0.15 * (1.0 - exp(-0.1 / 3.33));
    const double theta[3] = {0.01, 0.001, 0.0};     /* 0.57 deg, 0.057 deg, 0 */
    const double rate[3] = {0.0, 0.0, 1.0e-3};      /* 0.057 deg/s on the third */
    const bool done[3] = {false, true, false};
    for (int k = 0; k < 3; k++) {
        SlewState st;
        ck_assert_int_eq(slew_start(&st, &p, &pl, q0, 0u), ADCS_OK);
        float t = (float)(int)(pl.T + 5.0f);
        Quatf q_ref = slew_reference_attitude(&pl, q0, t);
        SlewInput in;
        memset(&in, 0, sizeof in);
        in.t_us = (uint64_t)t * 1000000u;
        in.q_BR = q_mul(q_ref, q_from_axis_angle(v3_make(0, 0, 1), (float)theta[k]));
        in.omega_BR_B = v3_make(0.0f, 0.0f, (float)rate[k]);
        in.att_valid = in.wheel_valid = true;
        SlewRef rt;
        slew_reference(&pl, t, &rt);
        in.wheel_speed = v3_scale(rt.h_B, 1.0f / p.wheel_inertia); /* 0: H0 = 0, at rest */
        SlewOutput out;
        ck_assert_int_eq(slew_update(&st, &p, &in, &out), ADCS_OK);
        ck_assert(out.feedback);
        double th = 2.0 * sin(0.5 * theta[k]);
        ck_near(out.att_err_B.v[2], th, 1e-6);
        ck_near(out.rate_err_B.v[2], rate[k], 1e-7);
        ck_near(out.wheel_voltage_V[0], 0.0, 1e-4);
        ck_near(out.wheel_voltage_V[1], 0.0, 1e-4);
        double u_z = 0.5 * 90.0 * (rate[k] + 1.0 * th) / g;
        ck_near(out.wheel_voltage_V[2], u_z, 1e-4 + 1e-4 * fabs(u_z));
        ck_assert(out.done == done[k]);
    }
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("slew");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_defaults_valid_and_speed_gain_within_wheel_limit);
    tcase_add_test(tc, test_paper_example_geometry);
    tcase_add_test(tc, test_group1_sign_and_major_axis_voltage);
    tcase_add_test(tc, test_coast_voltage_is_not_zero);
    tcase_add_test(tc, test_voltage_and_speed_within_limits_dense);
    tcase_add_test(tc, test_replan_and_infeasible);
    tcase_add_test(tc, test_short_slew_analytic_times);
    tcase_add_test(tc, test_bad_plan_input);
    tcase_add_test(tc, test_plan_from_attitude);
    tcase_add_test(tc, test_reference_conserves_momentum);
    tcase_add_test(tc, test_closed_loop_nominal);
    tcase_add_test(tc, test_closed_loop_perturbed_needs_feedback);
    tcase_add_test(tc, test_closed_loop_instantaneous_gyro_lands_too);
    tcase_add_test(tc, test_closed_loop_keeps_the_rate_limit);
    tcase_add_test(tc, test_update_bad_input);
    tcase_add_test(tc, test_single_axis_profile_times_by_hand);
    tcase_add_test(tc, test_plan_h0_hold_limits);
    tcase_add_test(tc, test_update_zoh_voltage_lands_on_reference);
    tcase_add_test(tc, test_update_feedback_and_done_by_hand);
    suite_add_tcase(s, tc);
    return s;
}
