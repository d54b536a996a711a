/* Check suite for sim/plant/sensors: deterministic pipeline pieces (scale, bias, coupling,
 * quantization, saturation, validity), noise statistics against the configured densities
 * (white noise, angle random walk N sqrt(t), Allan deviation slope, Gauss-Markov bias,
 * rate random walk), and every fault hook. */
#include <check.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "plant/sensors.h"
#include "test_util.h"

#define PI 3.14159265358979323846
static const double ZERO3[3] = {0.0, 0.0, 0.0};

START_TEST(test_quantize_saturate)
{
    ck_near(sensor_quantize_saturate(1.26, 0.5, 0.0), 1.5, 0.0);
    ck_near(sensor_quantize_saturate(-1.24, 0.5, 0.0), -1.0, 0.0);
    ck_near(sensor_quantize_saturate(0.123456, 0.0, 0.0), 0.123456, 0.0);
    ck_near(sensor_quantize_saturate(7.0, 0.0, 5.0), 5.0, 0.0);
    ck_near(sensor_quantize_saturate(-7.0, 0.1, 5.0), -5.0, 0.0);
    ck_assert(isnan(sensor_quantize_saturate(NAN, 0.1, 5.0)));
}
END_TEST

START_TEST(test_mag_deterministic_pipeline)
{
    MagParams p;
    mag_params_ideal(&p);
    double S[3][3] = {{1.01, 0.002, -0.003}, {0.001, 0.99, 0.004}, {-0.002, 0.003, 1.02}};
    memcpy(p.scale_misalign, S, sizeof S);
    p.bias_T[0] = 1e-7;
    p.bias_T[1] = -2e-7;
    p.bias_T[2] = 3e-7;
    double K[3][3] = {{2e-6, 1e-7, 0}, {0, 3e-6, -2e-7}, {1e-7, 0, 4e-6}};
    memcpy(p.coil_coupling_T_A, K, sizeof K);
    MagState s;
    mag_reset(&s, 1);
    double b[3] = {2e-5, -1e-5, 3e-5}, i[3] = {0.4, -0.2, 0.1}, out[3];
    bool v = false;
    mag_sample(&p, &s, 0.0, b, i, out, &v);
    ck_assert(v);
    for (int r = 0; r < 3; r++) {
        double x[3], e = p.bias_T[r];
        for (int c = 0; c < 3; c++) {
            x[c] = b[c] + K[c][0] * i[0] + K[c][1] * i[1] + K[c][2] * i[2];
        }
        for (int c = 0; c < 3; c++) {
            e += S[r][c] * x[c];
        }
        ck_near(out[r], e, 1e-18);
    }
    /* quantization to the LSB and saturation at full scale */
    p.lsb_T = 13e-9;
    p.full_scale_T = 2.5e-5;
    mag_sample(&p, &s, 0.1, b, ZERO3, out, &v);
    for (int r = 0; r < 3; r++) {
        double q = out[r] / p.lsb_T;
        if (fabs(out[r]) < p.full_scale_T) {
            ck_near(q, floor(q + 0.5), 1e-6);
        }
    }
    ck_near(out[2], 2.5e-5, 0.0); /* 3.0e-5 clipped */
    p.enabled = false;
    mag_sample(&p, &s, 0.2, b, ZERO3, out, &v);
    ck_assert(!v);
}
END_TEST

START_TEST(test_mag_white_noise_sigma)
{
    MagParams p;
    mag_params_ideal(&p);
    p.noise_T = 50e-9;
    MagState s;
    mag_reset(&s, 5);
    const int n = 40000;
    double b[3] = {1e-5, 2e-5, -3e-5}, s1[3] = {0}, s2[3] = {0}, out[3];
    bool v;
    for (int k = 0; k < n; k++) {
        mag_sample(&p, &s, 0.1 * k, b, ZERO3, out, &v);
        for (int a = 0; a < 3; a++) {
            double e = out[a] - b[a];
            s1[a] += e;
            s2[a] += e * e;
        }
    }
    for (int a = 0; a < 3; a++) {
        double m = s1[a] / n, sd = sqrt(s2[a] / n - m * m);
        ck_near(m, 0.0, 5.0 * 50e-9 / sqrt(n));
        ck_near(sd / 50e-9, 1.0, 5.0 / sqrt(2.0 * n)); /* 5 sigma of a sample sd */
    }
}
END_TEST

/* Integrated gyro angle error over windows of T seconds: its sd is N sqrt(T). */
static double arw_window_sd(double N, double dt, double T, int windows, uint64_t seed)
{
    GyroParams p;
    gyro_params_ideal(&p);
    p.arw_rad_sqrt_s = N;
    GyroState s;
    gyro_reset(&s, seed);
    int per = (int)(T / dt + 0.5);
    double s2 = 0.0, out[3];
    bool v;
    for (int w = 0; w < windows; w++) {
        double ang[3] = {0, 0, 0};
        for (int k = 0; k < per; k++) {
            gyro_sample(&p, &s, dt * k, dt, ZERO3, out, &v);
            for (int a = 0; a < 3; a++) {
                ang[a] += out[a] * dt;
            }
        }
        s2 += ang[0] * ang[0] + ang[1] * ang[1] + ang[2] * ang[2];
    }
    return sqrt(s2 / (3.0 * windows));
}

START_TEST(test_gyro_angle_random_walk)
{
    const double N = 0.3 * (PI / 180.0) / 60.0; /* 0.3 deg/sqrt(h) */
    double sd10 = arw_window_sd(N, 0.1, 10.0, 2000, 11);
    double sd40 = arw_window_sd(N, 0.1, 40.0, 500, 12);
    /* 3 axes x windows samples: sd of a sample sd ~ 1/sqrt(2 * 3 * windows) */
    ck_near(sd10 / (N * sqrt(10.0)), 1.0, 5.0 / sqrt(2.0 * 3 * 2000));
    ck_near(sd40 / (N * sqrt(40.0)), 1.0, 5.0 / sqrt(2.0 * 3 * 500));
    /* sampling faster does not change the density */
    double sd10f = arw_window_sd(N, 0.01, 10.0, 300, 13);
    ck_near(sd10f / (N * sqrt(10.0)), 1.0, 5.0 / sqrt(2.0 * 3 * 300));
}
END_TEST

/* Overlapping-free Allan deviation of rate samples y at averaging m samples. */
static double adev(const double *y, int n, int m)
{
    int nb = n / m;
    double s = 0.0, prev = 0.0;
    int cnt = 0;
    for (int b = 0; b < nb; b++) {
        double mean = 0.0;
        for (int k = 0; k < m; k++) {
            mean += y[b * m + k];
        }
        mean /= m;
        if (b > 0) {
            s += (mean - prev) * (mean - prev);
            cnt++;
        }
        prev = mean;
    }
    return sqrt(0.5 * s / cnt);
}

START_TEST(test_gyro_allan_slope)
{
    GyroParams p;
    gyro_params_ideal(&p);
    const double N = 1e-4, dt = 0.1;
    p.arw_rad_sqrt_s = N;
    GyroState s;
    gyro_reset(&s, 21);
    const int n = 200000;
    double *y = malloc(sizeof(double) * n), out[3];
    ck_assert_ptr_nonnull(y);
    bool v;
    for (int k = 0; k < n; k++) {
        gyro_sample(&p, &s, k * dt, dt, ZERO3, out, &v);
        y[k] = out[0];
    }
    double a1 = adev(y, n, 10), a16 = adev(y, n, 160); /* tau = 1 s and 16 s */
    free(y);
    /* White rate noise: ADEV(tau) = N / sqrt(tau): slope -1/2, and ADEV(1 s) = N. */
    ck_near(a1 / N, 1.0, 0.03);
    ck_near(log(a16 / a1) / log(16.0), -0.5, 0.05);
}
END_TEST

START_TEST(test_gyro_bias_markov_and_rw)
{
    /* First-order Gauss-Markov: stationary sd sigma, autocorrelation exp(-lag/tau). */
    GyroParams p;
    gyro_params_ideal(&p);
    p.bias_gm_sigma_rad_s = 1e-4;
    p.bias_gm_tau_s = 5.0;
    GyroState s;
    gyro_reset(&s, 31);
    const int n = 100000, lag = 50; /* dt 0.1 s: lag = tau */
    double *y = malloc(sizeof(double) * n), out[3];
    ck_assert_ptr_nonnull(y);
    bool v;
    for (int k = 0; k < n; k++) {
        gyro_sample(&p, &s, k * 0.1, 0.1, ZERO3, out, &v);
        y[k] = out[1];
    }
    double s2 = 0, sl = 0;
    for (int k = 0; k < n; k++) {
        s2 += y[k] * y[k];
        if (k >= lag) {
            sl += y[k] * y[k - lag];
        }
    }
    free(y);
    double var = s2 / n, rho = sl / (n - lag) / var;
    /* ~n dt / (2 tau) = 1000 independent stretches: 10 % on the variance is > 4 sigma */
    ck_near(sqrt(var) / 1e-4, 1.0, 0.07);
    ck_near(rho, exp(-1.0), 0.06);

    /* Rate random walk: var(bias(t)) = K^2 t over independent runs (seeds). */
    gyro_params_ideal(&p);
    p.bias_rw_rad_s_sqrt_s = 2e-6;
    const int runs = 2000, steps = 100;
    double acc = 0.0;
    for (int r = 0; r < runs; r++) {
        gyro_reset(&s, 1000 + (uint64_t)r);
        for (int k = 0; k < steps; k++) {
            gyro_sample(&p, &s, k * 1.0, 1.0, ZERO3, out, &v);
        }
        acc += out[0] * out[0] + out[1] * out[1] + out[2] * out[2];
    }
    double var_rw = acc / (3.0 * runs);
    ck_near(var_rw / (4e-12 * steps), 1.0, 5.0 * sqrt(2.0 / (3.0 * runs)));
}
END_TEST

START_TEST(test_gyro_scale_bias_quant)
{
    GyroParams p;
    gyro_params_ideal(&p);
    p.bias_rad_s[0] = 1e-3;
    p.scale_misalign[0][0] = 1.01;
    p.scale_misalign[0][1] = 0.002;
    p.lsb_rad_s = 1e-4;
    p.full_scale_rad_s = 0.5;
    GyroState s;
    gyro_reset(&s, 1);
    double w[3] = {0.1, 0.2, 0.7}, out[3];
    bool v;
    gyro_sample(&p, &s, 0.0, 0.1, w, out, &v);
    ck_assert(v);
    ck_near(out[0], floor((1.01 * 0.1 + 0.002 * 0.2 + 1e-3) / 1e-4 + 0.5) * 1e-4, 1e-15);
    ck_near(out[1], 0.2, 1e-15);
    ck_near(out[2], 0.5, 0.0); /* saturated */
}
END_TEST

START_TEST(test_sun_eclipse_fov_noise)
{
    SunParams p;
    sun_params_defaults(&p);
    p.noise_rad = 0.0;
    SunState s;
    sun_reset(&s, 2);
    double sb[3] = {0.0, 0.6, 0.8}, out[3];
    bool v;
    sun_sample(&p, &s, 0.0, sb, false, out, &v);
    ck_assert(v);
    ck_near(out[1], 0.6, 1e-15);
    sun_sample(&p, &s, 0.1, sb, true, out, &v);
    ck_assert(!v);
    ck_near(out[0] * out[0] + out[1] * out[1] + out[2] * out[2], 0.0, 0.0);
    /* field of view: 60 deg half-angle about +x; sun at 90 deg from x is outside */
    p.fov_half_rad = PI / 3.0;
    sun_sample(&p, &s, 0.2, sb, false, out, &v);
    ck_assert(!v);
    double in_fov[3] = {0.8, 0.6, 0.0};
    sun_sample(&p, &s, 0.3, in_fov, false, out, &v);
    ck_assert(v);
    /* angular noise: each of the two perpendicular axes ~ sigma, so E[angle^2] = 2 sigma^2 */
    sun_params_defaults(&p);
    p.noise_rad = 0.01;
    const int n = 50000;
    double a2 = 0.0;
    for (int k = 0; k < n; k++) {
        sun_sample(&p, &s, k * 0.1, sb, false, out, &v);
        ck_near(out[0] * out[0] + out[1] * out[1] + out[2] * out[2], 1.0, 1e-12);
        double c = out[0] * sb[0] + out[1] * sb[1] + out[2] * sb[2];
        double ang = acos(fmin(1.0, c));
        a2 += ang * ang;
    }
    ck_near(sqrt(a2 / n) / (sqrt(2.0) * 0.01), 1.0, 0.02);
}
END_TEST

START_TEST(test_tach_noise_quant)
{
    TachParams p;
    tach_params_defaults(&p);
    p.noise_rad_s = 0.0;
    p.lsb_rad_s = 0.25;
    TachState s;
    tach_reset(&s, 4);
    double w[3] = {100.1, -3.3, 2000.0}, out[3];
    bool v;
    tach_sample(&p, &s, 0.0, w, out, &v);
    ck_assert(v);
    ck_near(out[0], 100.0, 0.0);
    ck_near(out[1], -3.25, 0.0);
    ck_near(out[2], 1000.0, 0.0); /* full scale */
    p.lsb_rad_s = 0.0;
    p.noise_rad_s = 0.05;
    double s2 = 0.0;
    for (int k = 0; k < 30000; k++) {
        tach_sample(&p, &s, 0.1 * k, ZERO3, out, &v);
        s2 += out[0] * out[0] + out[1] * out[1] + out[2] * out[2];
    }
    ck_near(sqrt(s2 / 90000.0) / 0.05, 1.0, 5.0 / sqrt(2.0 * 90000));
}
END_TEST

/* ---------------------------------------------------------------- faults */
static void mag_run(const MagParams *p, int n, double out[][3], bool valid[])
{
    MagState s;
    mag_reset(&s, 77);
    for (int k = 0; k < n; k++) {
        double b[3] = {1e-5 + 1e-8 * k, -2e-5, 3e-5}; /* changing, so "stuck" is visible */
        mag_sample(p, &s, 0.1 * k, b, ZERO3, out[k], &valid[k]);
    }
}

#define NF 100
static void fault_case(SensorFaultKind kind, double t0, double dur, const double val[3],
                       double out[NF][3], bool valid[NF], double ref[NF][3], bool rvalid[NF])
{
    MagParams p;
    mag_params_defaults(&p); /* with noise: faults must not shift the noise stream */
    mag_run(&p, NF, ref, rvalid);
    p.faults.n = 1;
    p.faults.f[0].kind = kind;
    p.faults.f[0].t_start_s = t0;
    p.faults.f[0].duration_s = dur;
    memcpy(p.faults.f[0].value, val, sizeof(double) * 3);
    mag_run(&p, NF, out, valid);
}

static bool in_win(int k, double t0, double dur)
{
    double t = 0.1 * k;
    return t >= t0 - 1e-9 && t < t0 + dur - 1e-9;
}

START_TEST(test_fault_stuck)
{
    double out[NF][3], ref[NF][3], z[3] = {0, 0, 0};
    bool v[NF], rv[NF];
    fault_case(SENSOR_FAULT_STUCK, 3.0, 2.0, z, out, v, ref, rv);
    for (int k = 0; k < NF; k++) {
        if (in_win(k, 3.0, 2.0)) {
            ck_assert(memcmp(out[k], ref[29], sizeof out[k]) == 0); /* last value before t0 */
            ck_assert(v[k]);
        } else {
            ck_assert(memcmp(out[k], ref[k], sizeof out[k]) == 0);
        }
    }
    ck_assert(memcmp(out[35], ref[35], sizeof out[35]) != 0);
}
END_TEST

START_TEST(test_fault_dropout)
{
    double out[NF][3], ref[NF][3], z[3] = {0, 0, 0};
    bool v[NF], rv[NF];
    fault_case(SENSOR_FAULT_DROPOUT, 2.0, 1.0, z, out, v, ref, rv);
    int n_invalid = 0;
    for (int k = 0; k < NF; k++) {
        ck_assert(v[k] == !in_win(k, 2.0, 1.0));
        n_invalid += !v[k];
        if (v[k]) {
            ck_assert(memcmp(out[k], ref[k], sizeof out[k]) == 0);
        }
    }
    ck_assert_int_eq(n_invalid, 10);
}
END_TEST

START_TEST(test_fault_nan)
{
    double out[NF][3], ref[NF][3], z[3] = {0, 0, 0};
    bool v[NF], rv[NF];
    fault_case(SENSOR_FAULT_NAN, 5.0, 0.5, z, out, v, ref, rv);
    for (int k = 0; k < NF; k++) {
        bool w = in_win(k, 5.0, 0.5);
        ck_assert(isnan(out[k][0]) == w && isnan(out[k][2]) == w);
        ck_assert(v[k]); /* the device claims success: the firmware must catch it */
    }
}
END_TEST

START_TEST(test_fault_spike)
{
    double out[NF][3], ref[NF][3], val[3] = {1e-3, 0, -2e-3};
    bool v[NF], rv[NF];
    fault_case(SENSOR_FAULT_SPIKE, 4.05, 100.0, val, out, v, ref, rv);
    int n_diff = 0;
    for (int k = 0; k < NF; k++) {
        if (memcmp(out[k], ref[k], sizeof out[k]) != 0) {
            n_diff++;
            ck_assert_int_eq(k, 41); /* first sample at or after t0 */
            ck_near(out[k][0] - ref[k][0], 1e-3, 1e-15);
            ck_near(out[k][2] - ref[k][2], -2e-3, 1e-15); /* beyond full scale: a glitch */
        }
    }
    ck_assert_int_eq(n_diff, 1);
}
END_TEST

START_TEST(test_fault_bias_jump)
{
    double out[NF][3], ref[NF][3], val[3] = {0, 2e-6, 0};
    bool v[NF], rv[NF];
    fault_case(SENSOR_FAULT_BIAS_JUMP, 6.0, 2.0, val, out, v, ref, rv);
    for (int k = 0; k < NF; k++) {
        double d = out[k][1] - ref[k][1];
        ck_near(d, in_win(k, 6.0, 2.0) ? 2e-6 : 0.0, 13e-9); /* within one LSB */
        ck_assert(v[k]);
    }
}
END_TEST

START_TEST(test_faults_other_sensors)
{
    /* The hooks are shared; check they are wired into gyro, sun and tach too. */
    SensorFault f = {SENSOR_FAULT_DROPOUT, 1.0, 1.0, {0, 0, 0}};
    GyroParams gp;
    gyro_params_defaults(&gp);
    gp.faults.n = 1;
    gp.faults.f[0] = f;
    SunParams sp;
    sun_params_defaults(&sp);
    sp.faults.n = 1;
    sp.faults.f[0] = f;
    sp.faults.f[0].kind = SENSOR_FAULT_NAN;
    TachParams tp;
    tach_params_defaults(&tp);
    tp.faults.n = 1;
    tp.faults.f[0] = f;
    tp.faults.f[0].kind = SENSOR_FAULT_BIAS_JUMP;
    tp.faults.f[0].value[2] = 50.0;
    GyroState gs;
    SunState ss;
    TachState ts;
    gyro_reset(&gs, 1);
    sun_reset(&ss, 1);
    tach_reset(&ts, 1);
    double sb[3] = {1, 0, 0}, o[3];
    bool v;
    for (int k = 0; k < 30; k++) {
        double t = 0.1 * k;
        bool w = t >= 1.0 - 1e-9 && t < 2.0 - 1e-9;
        gyro_sample(&gp, &gs, t, 0.1, ZERO3, o, &v);
        ck_assert(v == !w);
        sun_sample(&sp, &ss, t, sb, false, o, &v);
        ck_assert(isnan(o[0]) == w);
        tach_sample(&tp, &ts, t, ZERO3, o, &v);
        ck_assert(w ? fabs(o[2] - 50.0) < 0.5 : fabs(o[2]) < 0.5);
    }
}
END_TEST

START_TEST(test_params_check)
{
    char err[128];
    MagParams m;
    mag_params_defaults(&m);
    ck_assert_int_eq(mag_params_check(&m, err, sizeof err), 0);
    m.noise_T = -1.0;
    ck_assert_int_eq(mag_params_check(&m, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "noise"));
    mag_params_defaults(&m);
    m.bias_T[1] = NAN;
    ck_assert_int_eq(mag_params_check(&m, err, sizeof err), -1);
    mag_params_defaults(&m);
    m.faults.n = 1;
    m.faults.f[0].kind = (SensorFaultKind)9;
    m.faults.f[0].duration_s = 1.0;
    ck_assert_int_eq(mag_params_check(&m, err, sizeof err), -1);
    m.faults.f[0].kind = SENSOR_FAULT_STUCK;
    ck_assert_int_eq(mag_params_check(&m, err, sizeof err), 0);
    m.faults.f[0].duration_s = 0.0;
    ck_assert_int_eq(mag_params_check(&m, err, sizeof err), -1);
    GyroParams g;
    gyro_params_defaults(&g);
    ck_assert_int_eq(gyro_params_check(&g, err, sizeof err), 0);
    g.bias_gm_tau_s = 0.0;
    ck_assert_int_eq(gyro_params_check(&g, err, sizeof err), -1);
    SunParams s;
    sun_params_defaults(&s);
    s.boresight_B[0] = 0.0;
    ck_assert_int_eq(sun_params_check(&s, err, sizeof err), -1);
    TachParams t;
    tach_params_defaults(&t);
    t.full_scale_rad_s = 0.0;
    ck_assert_int_eq(tach_params_check(&t, err, sizeof err), -1);
}
END_TEST

START_TEST(test_seed_determinism)
{
    MagParams p;
    mag_params_defaults(&p);
    MagState a, b, c;
    mag_reset(&a, 9);
    mag_reset(&b, 9);
    mag_reset(&c, 10);
    double bb[3] = {1e-5, 1e-5, 1e-5}, oa[3], ob[3], oc[3];
    bool v;
    int diff = 0;
    for (int k = 0; k < 100; k++) {
        mag_sample(&p, &a, k * 0.1, bb, ZERO3, oa, &v);
        mag_sample(&p, &b, k * 0.1, bb, ZERO3, ob, &v);
        mag_sample(&p, &c, k * 0.1, bb, ZERO3, oc, &v);
        ck_assert(memcmp(oa, ob, sizeof oa) == 0);
        diff += memcmp(oa, oc, sizeof oa) != 0;
    }
    ck_assert_int_gt(diff, 90);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sim_sensors");
    TCase *tc = tcase_create("sensors");
    tcase_set_timeout(tc, 120);
    tcase_add_test(tc, test_quantize_saturate);
    tcase_add_test(tc, test_mag_deterministic_pipeline);
    tcase_add_test(tc, test_mag_white_noise_sigma);
    tcase_add_test(tc, test_gyro_angle_random_walk);
    tcase_add_test(tc, test_gyro_allan_slope);
    tcase_add_test(tc, test_gyro_bias_markov_and_rw);
    tcase_add_test(tc, test_gyro_scale_bias_quant);
    tcase_add_test(tc, test_sun_eclipse_fov_noise);
    tcase_add_test(tc, test_tach_noise_quant);
    tcase_add_test(tc, test_fault_stuck);
    tcase_add_test(tc, test_fault_dropout);
    tcase_add_test(tc, test_fault_nan);
    tcase_add_test(tc, test_fault_spike);
    tcase_add_test(tc, test_fault_bias_jump);
    tcase_add_test(tc, test_faults_other_sensors);
    tcase_add_test(tc, test_params_check);
    tcase_add_test(tc, test_seed_determinism);
    suite_add_tcase(s, tc);
    return s;
}
