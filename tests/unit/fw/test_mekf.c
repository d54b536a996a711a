/* Check suite for firmware/core/estimation/estimator (TRIAD init + MEKF) against a truth
 * made outside the code under test: the orbit, the full degree-13 IGRF (ppigrf) and the
 * sun come from tools/adcs_harness/golden/gen_est_mekf.py; the attitude truth, gyro and sensor noise
 * are generated here in double.
 *
 * Sensor figures (1 sigma): magnetometer 100 nT per axis; sun sensor 0.5 deg per axis;
 * MEMS gyro ARW 0.15 deg/sqrt(h) (4.4e-5 rad/sqrt(s)), bias random walk 3e-7 rad/s^1.5,
 * constant bias (0.1, -0.07, 0.05) deg/s.  The estimator field model is IGRF n <= 8, so the
 * truth differs from it by ~60 nT (truncation).  10 Hz. */
#include <check.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/estimation/estimator.h"
#include "fw_flown.h"
#include "golden_est_mekf.h"
#include "test_util.h"

#define PI_D 3.14159265358979323846
#define DEG (PI_D / 180.0)
#define DT_US 100000ULL
#define STEPS_PER_GOLDEN 100

/* ---- small double helpers (truth side) ---- */
typedef struct { double q[4]; } qd;

static qd qd_mul(qd a, qd b)
{
    qd r = {{a.q[0] * b.q[0] - a.q[1] * b.q[1] - a.q[2] * b.q[2] - a.q[3] * b.q[3],
             a.q[0] * b.q[1] + a.q[1] * b.q[0] + a.q[2] * b.q[3] - a.q[3] * b.q[2],
             a.q[0] * b.q[2] - a.q[1] * b.q[3] + a.q[2] * b.q[0] + a.q[3] * b.q[1],
             a.q[0] * b.q[3] + a.q[1] * b.q[2] - a.q[2] * b.q[1] + a.q[3] * b.q[0]}};
    return r;
}

static qd qd_rotvec(const double v[3])
{
    double a = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    double k = a > 1e-15 ? sin(0.5 * a) / a : 0.5;
    qd r = {{cos(0.5 * a), k * v[0], k * v[1], k * v[2]}};
    return r;
}

/* Passive DCM of q (same convention as adcs_math.h). */
static void qd_dcm(qd q, double m[3][3])
{
    double w = q.q[0], x = q.q[1], y = q.q[2], z = q.q[3];
    m[0][0] = w * w + x * x - y * y - z * z;
    m[0][1] = 2 * (x * y + w * z);
    m[0][2] = 2 * (x * z - w * y);
    m[1][0] = 2 * (x * y - w * z);
    m[1][1] = w * w - x * x + y * y - z * z;
    m[1][2] = 2 * (y * z + w * x);
    m[2][0] = 2 * (x * z + w * y);
    m[2][1] = 2 * (y * z - w * x);
    m[2][2] = w * w - x * x - y * y + z * z;
}

static void mv(double m[3][3], const double v[3], double o[3])
{
    for (int i = 0; i < 3; i++) {
        o[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    }
}

/* Deterministic Gaussian noise (xorshift64* + Box-Muller). */
static uint64_t rng_s = 0x9E3779B97F4A7C15ull;
static double urand(void)
{
    rng_s ^= rng_s >> 12;
    rng_s ^= rng_s << 25;
    rng_s ^= rng_s >> 27;
    return ((double)((rng_s * 2685821657736338717ull) >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}
static double grand(void)
{
    return sqrt(-2.0 * log(urand())) * cos(2.0 * PI_D * urand());
}

/* ---- the simulation ---- */
typedef struct {
    qd q_BN;           /* truth */
    double bias[3];    /* truth gyro bias [rad/s] */
    double w[3];       /* truth omega_BN_B over the coming step [t_k, t_k+1] */
    double w_prev[3];  /* ... over the step just ended: what the gyro at t_k reports */
    uint64_t t_us;
    int k;             /* 0.1 s step index */
} Truth;

typedef struct {
    EstParams p;
    EstState s;
    EstOutput o;
    Truth tr;
} Sim;

static void truth_rate(double t, double w[3])
{
    w[0] = 0.010 * sin(2 * PI_D * t / 300.0);
    w[1] = 0.005 * cos(2 * PI_D * t / 500.0);
    w[2] = -0.0011 + 0.003 * sin(2 * PI_D * t / 700.0 + 1.0);
}

static void sim_init(Sim *sm, uint64_t seed)
{
    rng_s = seed;
    sm->p = fw_flown_est_params();
    sm->p.orbit.a_m = (float)golden_mekf_el[0];
    sm->p.orbit.e = (float)golden_mekf_el[1];
    sm->p.orbit.i_rad = (float)golden_mekf_el[2];
    sm->p.orbit.raan_rad = (float)golden_mekf_el[3];
    sm->p.orbit.argp_rad = (float)golden_mekf_el[4];
    sm->p.orbit.m0_rad = (float)golden_mekf_el[5];
    sm->p.orbit.j2 = true;
    sm->p.orbit.epoch_j2000_us = golden_mekf_epoch_j2000_us;
    sm->p.orbit.epoch_t_us = golden_mekf_epoch_t_us;
    ck_assert_int_eq(est_params_check(&sm->p), ADCS_OK);
    ck_assert_int_eq(estimator_reset(&sm->s, &sm->p), ADCS_OK);
    double r0[3] = {0.3, -1.0, 0.5};
    sm->tr.q_BN = qd_rotvec(r0);
    sm->tr.bias[0] = 0.1 * DEG;
    sm->tr.bias[1] = -0.07 * DEG;
    sm->tr.bias[2] = 0.05 * DEG;
    sm->tr.t_us = golden_mekf_epoch_t_us;
    sm->tr.k = 0;
    truth_rate(0.0, sm->tr.w);
    memcpy(sm->tr.w_prev, sm->tr.w, sizeof sm->tr.w);
}

/* Linear interpolation of a golden 3-vector table at the current step. */
static void gold_at(const double (*tab)[3], int k, double v[3])
{
    int i = k / STEPS_PER_GOLDEN;
    double f = (double)(k % STEPS_PER_GOLDEN) / STEPS_PER_GOLDEN;
    if (i >= GOLDEN_MEKF_N - 1) {
        i = GOLDEN_MEKF_N - 2;
        f = 1.0;
    }
    for (int j = 0; j < 3; j++) {
        v[j] = (1 - f) * tab[i][j] + f * tab[i + 1][j];
    }
}

/* Sensor sample of the truth at the current step; extra rotation rot_meas (rad) applied to
 * what the vector sensors see, to model an outlier or an unmodelled motion. */
static EstInput make_input(Sim *sm, const double rot_meas[3])
{
    EstInput in;
    memset(&in, 0, sizeof in);
    in.t_us = sm->tr.t_us;
    qd q = sm->tr.q_BN;
    if (rot_meas != NULL) {
        q = qd_mul(q, qd_rotvec(rot_meas));
    }
    double d[3][3], bN[3], sN[3], bB[3], sB[3];
    qd_dcm(q, d);
    gold_at(golden_mekf_b_N, sm->tr.k, bN);
    gold_at(golden_mekf_s_N, sm->tr.k, sN);
    mv(d, bN, bB);
    mv(d, sN, sB);
    const double sig_mag = 100e-9, sig_sun = 0.5 * DEG;
    const double arw = 4.4e-5, dt = 0.1;
    for (int j = 0; j < 3; j++) {
        in.mag_B.v[j] = (float)(bB[j] + sig_mag * grand());
        in.sun_B.v[j] = (float)(sB[j] + sig_sun * grand());
        in.gyro_B.v[j] = (float)(sm->tr.w_prev[j] + sm->tr.bias[j] + arw / sqrt(dt) * grand());
    }
    int gi = sm->tr.k / STEPS_PER_GOLDEN;
    bool ecl = golden_mekf_eclipse[gi < GOLDEN_MEKF_N ? gi : GOLDEN_MEKF_N - 1][0] > 0.5;
    in.valid = EST_IN_MAG | EST_IN_GYRO | (ecl ? 0u : EST_IN_SUN);
    if (ecl) {
        in.sun_B = v3_zero();
    }
    return in;
}

/* Truth advances one 0.1 s step: the gyro sample at t_k is the rate held over [t_k, t_k+1]
 * (what the estimator integrates), plus bias random walk. */
static void truth_step(Sim *sm)
{
    double rv[3] = {sm->tr.w[0] * 0.1, sm->tr.w[1] * 0.1, sm->tr.w[2] * 0.1};
    sm->tr.q_BN = qd_mul(sm->tr.q_BN, qd_rotvec(rv));
    for (int j = 0; j < 3; j++) {
        sm->tr.bias[j] += 3e-7 * sqrt(0.1) * grand();
    }
    sm->tr.k++;
    sm->tr.t_us += DT_US;
    memcpy(sm->tr.w_prev, sm->tr.w, sizeof sm->tr.w);
    truth_rate(sm->tr.k * 0.1, sm->tr.w);
}

/* Attitude error dtheta (body, rad): q_true = q_est (x) dq. */
static void att_error(const Sim *sm, double e[3])
{
    qd qe = {{sm->s.q_BN.q[0], -sm->s.q_BN.q[1], -sm->s.q_BN.q[2], -sm->s.q_BN.q[3]}};
    qd dq = qd_mul(qe, sm->tr.q_BN);
    double sgn = dq.q[0] < 0 ? -1.0 : 1.0;
    for (int j = 0; j < 3; j++) {
        e[j] = 2.0 * sgn * dq.q[j + 1];
    }
}

static double norm3(const double v[3])
{
    return sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

static int golden_index(const Sim *sm)
{
    return sm->tr.k % STEPS_PER_GOLDEN == 0 ? sm->tr.k / STEPS_PER_GOLDEN : -1;
}

static AdcsStatus sim_cycle(Sim *sm, const double rot_meas[3])
{
    EstInput in = make_input(sm, rot_meas);
    AdcsStatus st = estimator_update(&sm->s, &sm->p, &in, &sm->o);
    return st;
}

/* Prime, then set a 20 deg wrong attitude with a matching sigma. */
static void start_with_error(Sim *sm, double err_deg)
{
    double ax[3] = {0.6 * err_deg * DEG, -0.48 * err_deg * DEG, 0.64 * err_deg * DEG};
    qd q0 = qd_mul(sm->tr.q_BN, qd_rotvec(ax));
    Quatf qf = {{(float)q0.q[0], (float)q0.q[1], (float)q0.q[2], (float)q0.q[3]}};
    ck_assert_int_eq(estimator_set_attitude(&sm->s, &sm->p, qf, (float)(err_deg * DEG)), ADCS_OK);
}

static void run_to(Sim *sm, int k_end)
{
    while (sm->tr.k < k_end) {
        (void)sim_cycle(sm, NULL);
        truth_step(sm);
    }
}

START_TEST(test_converges_from_20deg_with_consistent_covariance)
{
    static Sim sm;
    sim_init(&sm, 12345u);
    start_with_error(&sm, 20.0);
    double e[3];
    att_error(&sm, e);
    ck_assert_double_gt(norm3(e) / DEG, 19.0);
    int n_ok = 0, n_in3 = 0, n_sun = 0, n_ecl = 0;
    double nees_sum = 0.0, ss_sun = 0.0, max_ecl = 0.0, max_sun = 0.0, max_wbo = 0.0;
    int k_conv = -1;
    const int k_end = (GOLDEN_MEKF_N - 1) * STEPS_PER_GOLDEN;
    while (sm.tr.k < k_end) {
        ck_assert_int_ne(sim_cycle(&sm, NULL), ADCS_E_NONFINITE);
        int gi = golden_index(&sm);
        att_error(&sm, e);
        double en = norm3(e) / DEG;
        if (getenv("MEKF_TRACE") && sm.tr.k % 500 == 0) {
            printf("t %6.0f err %7.3f sig %.3f %.3f %.3f b %.5f %.5f %.5f ecl %d sunu %u sung %u\n", sm.tr.k * 0.1, en, sqrt(sm.s.P[0][0]) / DEG, sqrt(sm.s.P[1][1]) / DEG, sqrt(sm.s.P[2][2]) / DEG, sm.o.bias_B.v[0] / DEG, sm.o.bias_B.v[1] / DEG, sm.o.bias_B.v[2] / DEG, sm.o.eclipse, sm.o.cnt.sun_used, sm.o.cnt.sun_gated);
        }
        if (k_conv < 0 && en < 0.5) {
            k_conv = sm.tr.k;
        }
        if (gi >= 0 && sm.tr.k >= 3000) { /* after 300 s */
            bool ecl = golden_mekf_eclipse[gi][0] > 0.5;
            /* q_BO / dcm_BO against the truth in the oracle's orbital frame. */
            double d_BN[3][3], d_BO[3][3];
            qd_dcm(sm.tr.q_BN, d_BN);
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    d_BO[i][j] = 0.0;
                    for (int l = 0; l < 3; l++) {
                        d_BO[i][j] += d_BN[i][l] * golden_mekf_dcm_ON[gi][3 * j + l];
                    }
                }
            }
            double tr = 0.0;
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    tr += (double)sm.o.dcm_BO.m[i][j] * d_BO[i][j];
                }
            }
            double c = 0.5 * (tr - 1.0);
            double e_bo = acos(c > 1 ? 1 : c) / DEG;
            ck_assert_msg(e_bo < en + 0.05, "q_BO error %.3f deg vs q_BN %.3f", e_bo, en);
            /* omega_BO_B = omega_BN_B - dcm_BO omega_ON_O, against the truth */
            double wo[3];
            mv(d_BO, golden_mekf_omega_ON_O[gi], wo);
            double dw[3];
            for (int j = 0; j < 3; j++) {
                dw[j] = (double)sm.o.omega_BO_B.v[j] - (sm.tr.w_prev[j] - wo[j]);
            }
            max_wbo = norm3(dw) > max_wbo ? norm3(dw) : max_wbo;
            ck_assert(sm.o.valid);
            ck_assert_int_eq(sm.o.eclipse, ecl);
            if (ecl) {
                n_ecl++;
                max_ecl = en > max_ecl ? en : max_ecl;
            } else {
                n_sun++;
                ss_sun += en * en;
                max_sun = en > max_sun ? en : max_sun;
            }
            /* NEES with the filter's own attitude covariance. */
            Mat3f A;
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    A.m[i][j] = sm.s.P[i][j];
                }
            }
            Mat3f Ai;
            ck_assert_int_eq(m3_inverse(A, &Ai), ADCS_OK);
            double nees = 0.0;
            for (int i = 0; i < 3; i++) {
                for (int j = 0; j < 3; j++) {
                    nees += e[i] * (double)Ai.m[i][j] * e[j];
                }
            }
            nees_sum += nees;
            bool in3 = true;
            for (int j = 0; j < 3; j++) {
                in3 = in3 && fabs(e[j]) < 3.0 * sqrt((double)sm.s.P[j][j]);
            }
            n_in3 += in3 ? 1 : 0;
            n_ok++;
        }
        truth_step(&sm);
    }
    double bias_err = 0.0;
    for (int j = 0; j < 3; j++) {
        double d = (double)sm.o.bias_B.v[j] - sm.tr.bias[j];
        bias_err += d * d;
    }
    bias_err = sqrt(bias_err) / DEG;
    double rms_sun = sqrt(ss_sun / n_sun), nees_mean = nees_sum / n_ok;
    double frac3 = (double)n_in3 / n_ok;
    printf("MEKF 2 orbits from 20 deg: < 0.5 deg after %.1f s; sunlit RMS %.3f max %.3f deg; "
           "eclipse (mag only) max %.3f deg\n  bias error %.5f deg/s (truth 0.1 deg/s class); "
           "mean NEES %.2f (3 dof); all axes within 3 sigma %.1f %%; |omega_BO err| max %.2e "
           "rad/s\n  mag used %u gated %u, sun used %u gated %u\n",
           k_conv * 0.1, rms_sun, max_sun, max_ecl, bias_err, nees_mean, 100.0 * frac3,
           max_wbo, sm.o.cnt.mag_used, sm.o.cnt.mag_gated, sm.o.cnt.sun_used,
           sm.o.cnt.sun_gated);
    fflush(stdout);
    ck_assert(n_ecl > 100 && n_sun > 100);
    ck_assert_int_ge(k_conv, 0);
    ck_assert_double_lt(k_conv * 0.1, 300.0);
    ck_assert_double_lt(max_sun, 0.5);
    ck_assert_double_lt(max_ecl, 2.0);
    ck_assert_double_lt(bias_err, 0.005);
    ck_assert_double_lt(frac3, 1.01);
    ck_assert_double_gt(frac3, 0.90);
    ck_assert_double_gt(nees_mean, 0.3);
    ck_assert_double_lt(nees_mean, 9.0);
    ck_assert_double_lt(max_wbo, 1e-3);
    ck_assert_int_eq(sm.o.faults, 0);
}
END_TEST

START_TEST(test_triad_initialization)
{
    static Sim sm;
    sim_init(&sm, 777u);
    ck_assert_int_eq(sim_cycle(&sm, NULL), ADCS_E_INVALID); /* TRIAD, sigma 5 deg: not yet valid */
    ck_assert(sm.s.initialized);
    ck_assert_int_eq(sm.o.cnt.inits, 1);
    double e[3];
    att_error(&sm, e);
    ck_assert_double_lt(norm3(e) / DEG, 3.0); /* TRIAD with 0.5 deg sun, field model */
    truth_step(&sm);
    run_to(&sm, 3000);
    att_error(&sm, e);
    ck_assert_double_lt(norm3(e) / DEG, 0.5);
    ck_assert(sm.o.valid);
}
END_TEST

START_TEST(test_gate_rejects_outliers)
{
    static Sim sm;
    sim_init(&sm, 99u);
    (void)sim_cycle(&sm, NULL);
    truth_step(&sm);
    run_to(&sm, 1500);
    double e[3];
    att_error(&sm, e);
    double before = norm3(e) / DEG;
    ck_assert_double_lt(before, 0.5);
    uint32_t sg = sm.o.cnt.sun_gated, mg = sm.o.cnt.mag_gated;
    /* One cycle whose vector sensors see a 30 deg different attitude. */
    double rot[3] = {0.0, 30.0 * DEG, 0.0};
    (void)sim_cycle(&sm, rot);
    ck_assert_uint_eq(sm.o.cnt.sun_gated, sg + 1);
    ck_assert_uint_eq(sm.o.cnt.mag_gated, mg + 1);
    att_error(&sm, e);
    ck_assert_double_lt(norm3(e) / DEG, before + 0.05);
    /* A magnetometer spike alone (20 uT on one axis).  With the flown field-model error
     * (150 nT, correlated over 60 s: weighted as ~5 uT white at 10 Hz) the gate cannot tell a
     * spike from the model error; the firmware refuses it before the estimator
     * (mag.jump_T: test_sensors, test_app).  What the filter must guarantee on its own is that
     * one such sample cannot move it: the gain is ~ (sigma_att / sigma_meas)^2. */
    truth_step(&sm);
    EstInput in = make_input(&sm, NULL);
    in.mag_B.v[0] += 20e-6f;
    (void)estimator_update(&sm.s, &sm.p, &in, &sm.o);
    ck_assert_uint_eq(sm.o.cnt.sun_gated, sg + 1);
    double after[3];
    att_error(&sm, after);
    ck_assert_double_lt(norm3(after) / DEG, norm3(e) / DEG + 0.05);
    ck_assert_double_lt(norm3(after) / DEG, 0.5);
    ck_assert(sm.o.valid);
    ck_assert_int_eq(sm.o.faults, 0);
}
END_TEST

START_TEST(test_nan_input_rejected)
{
    static Sim sm;
    sim_init(&sm, 4242u);
    (void)sim_cycle(&sm, NULL);
    truth_step(&sm);
    run_to(&sm, 1500);
    EstState before = sm.s;
    EstInput in = make_input(&sm, NULL);
    in.mag_B.v[1] = NAN;
    in.gyro_B.v[2] = NAN;
    in.sun_B.v[0] = INFINITY;
    in.valid = EST_IN_MAG | EST_IN_GYRO | EST_IN_SUN;
    ck_assert_int_eq(estimator_update(&sm.s, &sm.p, &in, &sm.o), ADCS_OK);
    ck_assert_uint_eq(sm.o.cnt.input_bad, before.cnt.input_bad + 3);
    ck_assert_uint_eq(sm.o.cnt.gyro_missing, before.cnt.gyro_missing + 1);
    ck_assert_uint_eq(sm.o.cnt.mag_used, before.cnt.mag_used);
    for (int k = 0; k < 4; k++) {
        ck_assert(isfinite(sm.s.q_BN.q[k]) && isfinite(sm.o.q_BO.q[k]));
    }
    for (int i = 0; i < EST_NX; i++) {
        ck_assert(isfinite(sm.o.sigma[i]));
    }
    ck_assert(v3_is_finite(sm.o.omega_BO_B));
    truth_step(&sm);
    run_to(&sm, 1600);
    double e[3];
    att_error(&sm, e);
    ck_assert_double_lt(norm3(e) / DEG, 0.5);
    ck_assert(sm.o.valid);
    ck_assert_int_eq(sm.o.faults, 0);
}
END_TEST

START_TEST(test_divergence_detected)
{
    static Sim sm;
    sim_init(&sm, 31337u);
    (void)sim_cycle(&sm, NULL);
    truth_step(&sm);
    run_to(&sm, 1500);
    ck_assert(sm.o.valid);
    /* The vector sensors now see an attitude 40 deg away (e.g. an unmodelled slew that
     * the gyro missed): every update is gated; the run of rejections = divergence. */
    double rot[3] = {40.0 * DEG, 0.0, 0.0};
    int k;
    for (k = 0; k < 200 && !(sm.o.faults & EST_FAULT_DIVERGED); k++) {
        (void)sim_cycle(&sm, rot);
        truth_step(&sm);
    }
    ck_assert(sm.o.faults & EST_FAULT_DIVERGED);
    ck_assert(!sm.o.valid);
    ck_assert_int_le(k, 60);
    ck_assert_uint_ge(sm.o.cnt.consec_rejects, sm.p.diverge_rejects);
    /* The mode manager resets; TRIAD re-initializes on the (now consistent) sensors. */
    ck_assert_int_eq(estimator_reset(&sm.s, &sm.p), ADCS_OK);
    run_to(&sm, sm.tr.k + 1500);
    double e[3];
    att_error(&sm, e);
    ck_assert_double_lt(norm3(e) / DEG, 0.5);
    ck_assert(sm.o.valid);
}
END_TEST

START_TEST(test_covariance_growth_without_measurements)
{
    static Sim sm;
    sim_init(&sm, 5u);
    (void)sim_cycle(&sm, NULL);
    truth_step(&sm);
    run_to(&sm, 1500);
    /* Gyro only for 10 min: the attitude uncertainty (trace of the attitude block; single
     * axes exchange variance as the body turns) grows every minute, the state stays usable. */
    double tr0 = sm.s.P[0][0] + sm.s.P[1][1] + sm.s.P[2][2], prev = tr0;
    for (int k = 1; k <= 6000; k++) {
        EstInput in = make_input(&sm, NULL);
        in.valid = EST_IN_GYRO;
        (void)estimator_update(&sm.s, &sm.p, &in, &sm.o);
        if (k % 600 == 0) {
            double tr = sm.s.P[0][0] + sm.s.P[1][1] + sm.s.P[2][2];
            ck_assert_double_gt(tr, prev);
            prev = tr;
        }
        truth_step(&sm);
    }
    ck_assert_double_gt(prev, 2.0 * tr0);
    double e[3];
    att_error(&sm, e);
    ck_assert_double_lt(norm3(e), 4.0 * sqrt(prev));
}
END_TEST

START_TEST(test_time_and_params)
{
    static Sim sm;
    sim_init(&sm, 8u);
    (void)sim_cycle(&sm, NULL);
    truth_step(&sm);
    run_to(&sm, 100);
    /* Repeated time stamp: stale, no propagation. */
    EstInput in = make_input(&sm, NULL);
    in.t_us -= DT_US;
    uint32_t tb = sm.o.cnt.time_bad;
    ck_assert_int_eq(estimator_update(&sm.s, &sm.p, &in, &sm.o), ADCS_E_STALE);
    ck_assert_uint_eq(sm.o.cnt.time_bad, tb + 1);
    /* A 10 s gap (> dt_max): flagged, re-initialized by TRIAD. */
    for (int k = 0; k < 100; k++) {
        truth_step(&sm);
    }
    uint32_t inits = sm.o.cnt.inits;
    (void)sim_cycle(&sm, NULL);
    ck_assert(sm.o.faults & EST_FAULT_TIME_GAP);
    (void)sim_cycle(&sm, NULL);
    ck_assert_uint_eq(sm.o.cnt.inits, inits + 1);
    /* Parameter set validation. */
    EstParams p = fw_flown_est_params();
    ck_assert_int_eq(est_params_check(&p), ADCS_OK);
    EstParams q = p;
    q.sigma_sun_rad = NAN;
    ck_assert_int_eq(est_params_check(&q), ADCS_E_PARAM);
    q = p;
    q.orbit.e = 2.0f;
    ck_assert_int_eq(est_params_check(&q), ADCS_E_RANGE);
    q = p;
    q.field.nmax = 0;
    ck_assert_int_eq(est_params_check(&q), ADCS_E_PARAM);
    q = p;
    q.diverge_sigma_att_rad = q.valid_sigma_att_rad;
    ck_assert_int_eq(est_params_check(&q), ADCS_E_PARAM);
    ck_assert_int_eq(est_params_check(NULL), ADCS_E_PARAM);
    /* Null pointers: safe output, no crash. */
    EstOutput o;
    ck_assert_int_eq(estimator_update(NULL, &p, &in, &o), ADCS_E_PARAM);
    ck_assert_float_eq(o.q_BO.q[0], 1.0f);
    ck_assert(!o.valid);
    ck_assert_int_eq(estimator_update(&sm.s, &p, &in, NULL), ADCS_E_PARAM);
    /* Invalid orbit elements: fault, never valid. */
    EstState s;
    q = p;
    q.orbit.a_m = NAN;
    ck_assert_int_ne(estimator_reset(&s, &q), ADCS_OK);
    ck_assert_int_eq(estimator_update(&s, &q, &in, &o), ADCS_E_STATE);
    ck_assert(o.faults & EST_FAULT_ORBIT);
    ck_assert(!o.valid);
    /* Valid bits match the application's ADCS_IN_* (firmware/hal/adcs_io.h). */
    ck_assert_uint_eq(EST_IN_MAG, 1u);
    ck_assert_uint_eq(EST_IN_GYRO, 2u);
    ck_assert_uint_eq(EST_IN_SUN, 4u);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("mekf");
    TCase *tc = tcase_create("core");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_converges_from_20deg_with_consistent_covariance);
    tcase_add_test(tc, test_triad_initialization);
    tcase_add_test(tc, test_gate_rejects_outliers);
    tcase_add_test(tc, test_nan_input_rejected);
    tcase_add_test(tc, test_divergence_detected);
    tcase_add_test(tc, test_covariance_growth_without_measurements);
    tcase_add_test(tc, test_time_and_params);
    suite_add_tcase(s, tc);
    return s;
}
