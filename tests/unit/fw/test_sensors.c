/* Check suite for firmware/core/sensors: validation reasons and counters, calibration
 * against numpy truth, low-pass against the analytic first-order response, coils-off window. */
#include <check.h>
#include <math.h>

#include "core/sensors/sensors.h"
#include "golden_sensors.h"
#include "test_util.h"

static MagProcParams mag_params(void)
{
    MagProcParams p = {{1.0e-4f, 1.0e-6f, 3.0f, 0u}, v3_zero(), m3_identity(), 0.0f, 0.0f, 0.0f, 0u};
    return p;
}

START_TEST(test_validation_reasons_counted)
{
    MagProcParams p = mag_params();
    MagProcState s = {0};
    mag_proc_reset(&s);
    Vec3f good = v3_make(2e-5f, -1e-5f, 3e-5f);
    ck_assert_int_eq(mag_proc_update(&s, &p, good, false, 1000000u), ADCS_E_INVALID);
    ck_assert_int_eq(mag_proc_update(&s, &p, good, true, 1000000u), ADCS_OK);
    ck_assert_int_eq(mag_proc_update(&s, &p, good, true, 1000000u), ADCS_E_STALE);
    ck_assert_int_eq(mag_proc_update(&s, &p, good, true, 900000u), ADCS_E_STALE);
    ck_assert_int_eq(mag_proc_update(&s, &p, v3_make(NAN, 0, 0), true, 2000000u), ADCS_E_NONFINITE);
    ck_assert_int_eq(mag_proc_update(&s, &p, v3_make(0, INFINITY, 0), true, 2000000u), ADCS_E_NONFINITE);
    ck_assert_int_eq(mag_proc_update(&s, &p, v3_make(0, 0, 2e-4f), true, 2000000u), ADCS_E_RANGE);
    ck_assert_int_eq(mag_proc_update(&s, &p, v3_make(1e-9f, 0, 0), true, 2000000u), ADCS_E_RANGE);
    ck_assert_uint_eq(s.cnt.invalid_flag, 1);
    ck_assert_uint_eq(s.cnt.stale, 2);
    ck_assert_uint_eq(s.cnt.nonfinite, 2);
    ck_assert_uint_eq(s.cnt.range, 2);
    ck_assert_uint_eq(s.cnt.accepted, 1);
    /* Rejections left the output at the last good sample. */
    ck_near(s.b_B.v[2], 3e-5, 1e-12);
    ck_assert(!s.valid);
    ck_assert_int_eq(mag_proc_update(&s, &p, good, true, 2000000u), ADCS_OK);
    ck_assert(s.valid);
}
END_TEST

START_TEST(test_mag_calibration_golden)
{
    MagProcParams p = mag_params();
    for (int i = 0; i < 3; i++) {
        p.bias_B.v[i] = (float)golden_mag_bias[i];
        for (int j = 0; j < 3; j++) {
            p.scale_B.m[i][j] = (float)golden_mag_scale[3 * i + j];
        }
    }
    ck_assert_int_eq(mag_proc_params_check(&p), ADCS_OK);
    MagProcState s = {0};
    mag_proc_reset(&s);
    for (int k = 0; k < GOLDEN_SENS_N; k++) {
        Vec3f raw = v3_make((float)golden_mag_raw[3 * k], (float)golden_mag_raw[3 * k + 1],
                            (float)golden_mag_raw[3 * k + 2]);
        /* Large gaps: every sample re-primes, so the output is the calibrated sample. */
        ck_assert_int_eq(mag_proc_update(&s, &p, raw, true, (uint64_t)(k + 1) * 10000000u), ADCS_OK);
        for (int i = 0; i < 3; i++) {
            ck_near(s.b_B.v[i], golden_mag_true[3 * k + i], 1e-10);
        }
    }
    ck_assert_uint_eq(s.cnt.gaps, GOLDEN_SENS_N - 1);
}
END_TEST

START_TEST(test_mag_params_rejected)
{
    MagProcParams p = mag_params();
    p.scale_B.m[0][0] = -1.0f; /* reflection */
    ck_assert_int_eq(mag_proc_params_check(&p), ADCS_E_PARAM);
    p = mag_params();
    p.tau_s = NAN;
    ck_assert_int_eq(mag_proc_params_check(&p), ADCS_E_PARAM);
    p = mag_params();
    p.check.max_gap_s = 0.0f;
    ck_assert_int_eq(mag_proc_params_check(&p), ADCS_E_PARAM);
}
END_TEST

/* A first-order low-pass passes a sinusoid of angular frequency w with amplitude gain
 * 1/sqrt(1 + (w tau)^2) when the step is much smaller than tau (analytic truth). */
START_TEST(test_gyro_lpf_frequency_response)
{
    GyroProcParams p = {{1.0f, 0.0f, 1.0f, 0u}, v3_make(1e-3f, 0, 0), 5.0f};
    ck_assert_int_eq(gyro_proc_params_check(&p), ADCS_OK);
    GyroProcState s = {0};
    gyro_proc_reset(&s);
    const double w = 0.2, dt = 0.01, tau = 5.0;
    double peak = 0.0;
    for (int k = 0; k <= 40000; k++) {
        double t = k * dt;
        Vec3f raw = v3_make((float)(1e-3 + 0.01 * sin(w * t)), 0, 0);
        ck_assert_int_eq(gyro_proc_update(&s, &p, raw, true, (uint64_t)k * 10000u + 1u), ADCS_OK);
        if (t > 300.0 && fabs(s.omega_B.v[0]) > peak) {
            peak = fabs(s.omega_B.v[0]);
        }
    }
    ck_near(peak, 0.01 / sqrt(1.0 + (w * tau) * (w * tau)), 2e-4);
}
END_TEST

START_TEST(test_gap_reprimes)
{
    GyroProcParams p = {{1.0f, 0.0f, 2.0f, 0u}, v3_zero(), 100.0f};
    GyroProcState s = {0};
    gyro_proc_reset(&s);
    ck_assert_int_eq(gyro_proc_update(&s, &p, v3_make(0.1f, 0, 0), true, 1000000u), ADCS_OK);
    ck_assert(s.gap);
    ck_assert_int_eq(gyro_proc_update(&s, &p, v3_make(0.2f, 0, 0), true, 2000000u), ADCS_OK);
    ck_assert(!s.gap);
    ck_assert(s.omega_B.v[0] < 0.11f); /* heavily filtered */
    ck_assert_int_eq(gyro_proc_update(&s, &p, v3_make(0.3f, 0, 0), true, 5000000u), ADCS_OK);
    ck_assert(s.gap); /* 3 s > 2 s: re-primed to the sample */
    ck_near(s.omega_B.v[0], 0.3, 1e-7);
    ck_assert_uint_eq(s.cnt.gaps, 1);
}
END_TEST

START_TEST(test_frozen_reading_rejected)
{
    MagProcParams p = mag_params();
    p.check.max_repeats = 3u;
    MagProcState s = {0};
    mag_proc_reset(&s);
    Vec3f b = v3_make(2e-5f, -1e-5f, 3e-5f);
    for (uint32_t k = 0; k < 4; k++) { /* first + 3 repeats: accepted */
        ck_assert_int_eq(mag_proc_update(&s, &p, b, true, 1000000u * (k + 1)), ADCS_OK);
    }
    ck_assert_int_eq(mag_proc_update(&s, &p, b, true, 5000000u), ADCS_E_RANGE);
    ck_assert_uint_eq(s.cnt.frozen, 1);
    b.v[0] += 1e-9f; /* one LSB of movement: alive again */
    ck_assert_int_eq(mag_proc_update(&s, &p, b, true, 6000000u), ADCS_OK);
    p.check.max_repeats = 0u; /* check off */
    for (uint32_t k = 0; k < 10; k++) {
        ck_assert_int_eq(mag_proc_update(&s, &p, b, true, 7000000u + k), ADCS_OK);
    }
}
END_TEST

/* A torque-free body may hold its rate bit for bit: while the caller says no torque acted,
 * repeats neither count nor reset; once torqued, the count goes on from where it was. */
START_TEST(test_gyro_repeats_count_only_when_torqued)
{
    GyroProcParams p = {{1.0f, 0.0f, 2.0f, 5u}, v3_zero(), 1.0f};
    GyroProcState s = {0};
    gyro_proc_reset(&s);
    Vec3f w = v3_make(0.01f, -0.02f, 0.03f);
    uint64_t t = 1000000u;
    gyro_proc_torqued(&s, true);
    for (uint32_t k = 0; k < 3; k++, t += 100000u) { /* first + 2 repeats */
        ck_assert_int_eq(gyro_proc_update(&s, &p, w, true, t), ADCS_OK);
    }
    gyro_proc_torqued(&s, false);
    for (uint32_t k = 0; k < 1000; k++, t += 100000u) { /* a torque-free spin: never frozen */
        ck_assert_int_eq(gyro_proc_update(&s, &p, w, true, t), ADCS_OK);
    }
    ck_assert_uint_eq(s.cnt.frozen, 0);
    gyro_proc_torqued(&s, true);
    for (uint32_t k = 0; k < 3; k++, t += 100000u) { /* repeats 3, 4, 5: still tolerated */
        ck_assert_int_eq(gyro_proc_update(&s, &p, w, true, t), ADCS_OK);
    }
    ck_assert_int_eq(gyro_proc_update(&s, &p, w, true, t), ADCS_E_RANGE); /* the 6th */
    ck_assert_uint_eq(s.cnt.frozen, 1);
}
END_TEST

/* The field seen by a body turning at constant rate w about a fixed axis, exactly (Rodrigues,
 * double): b_B(t) = R(-|w| t) b0, the truth the spike check's second-order carry is held to. */
static Vec3f rotating_field(const double b0[3], const double axis[3], double rate, double t)
{
    double th = -rate * t, c = cos(th), s = sin(th), kb = 0.0, kxb[3];
    kxb[0] = axis[1] * b0[2] - axis[2] * b0[1];
    kxb[1] = axis[2] * b0[0] - axis[0] * b0[2];
    kxb[2] = axis[0] * b0[1] - axis[1] * b0[0];
    for (int i = 0; i < 3; i++) {
        kb += axis[i] * b0[i];
    }
    Vec3f out;
    for (int i = 0; i < 3; i++) {
        out.v[i] = (float)(b0[i] * c + kxb[i] * s + axis[i] * kb * (1.0 - c));
    }
    return out;
}

START_TEST(test_mag_spike_refused_by_rate_carry)
{
    MagProcParams p = mag_params();
    p.jump_T = 2e-6f;
    p.jump_rate = 0.01f;
    p.jump_max = 3u;
    const double b0[3] = {2.1e-5, -1.3e-5, 3.4e-5}, axis[3] = {0.6, 0.0, 0.8};
    const double rate = 10.0 * 3.14159265358979 / 180.0; /* 10 deg/s tumble, 1 Hz samples */
    Vec3f w = v3_make((float)(rate * axis[0]), (float)(rate * axis[1]), (float)(rate * axis[2]));
    MagProcState s = {0};
    mag_proc_reset(&s);
    /* 600 clean samples with 100 nT noise (a fixed pseudo-random sequence): none refused. */
    uint32_t r = 12345u;
    for (int k = 0; k < 600; k++) {
        Vec3f b = rotating_field(b0, axis, rate, (double)k);
        for (int i = 0; i < 3; i++) {
            r = r * 1664525u + 1013904223u;
            b.v[i] += 1e-7f * ((float)(r >> 8) / 8388608.0f - 1.0f) * 1.732f;
        }
        ck_assert_int_eq(mag_proc_update_rate(&s, &p, b, true, 1000000u * (uint64_t)(k + 1), w, true), ADCS_OK);
    }
    ck_assert_uint_eq(s.cnt.jump, 0);
    /* A 20 uT spike on one axis: refused and counted, the output keeps the last good field. */
    Vec3f last = s.b_B, spike = rotating_field(b0, axis, rate, 600.0);
    spike.v[0] += 20e-6f;
    ck_assert_int_eq(mag_proc_update_rate(&s, &p, spike, true, 601000000u, w, true), ADCS_E_RANGE);
    ck_assert_uint_eq(s.cnt.jump, 1);
    ck_assert(!s.valid);
    ck_near(s.b_B.v[0], last.v[0], 0.0);
    /* The next clean sample (2 s after the last accepted one) is taken. */
    ck_assert_int_eq(mag_proc_update_rate(&s, &p, rotating_field(b0, axis, rate, 601.0), true, 602000000u, w, true),
                     ADCS_OK);
    /* Without a body rate the check cannot carry the reading forward: skipped. */
    Vec3f spike2 = rotating_field(b0, axis, rate, 602.0);
    spike2.v[1] -= 20e-6f;
    ck_assert_int_eq(mag_proc_update_rate(&s, &p, spike2, true, 603000000u, w, false), ADCS_OK);
    ck_assert_int_eq(mag_proc_update_rate(&s, &p, rotating_field(b0, axis, rate, 603.0), true, 604000000u, w, false),
                     ADCS_OK);
    /* A real step (a new 5 uT body-fixed residual field from now on) is refused jump_max
     * times, then taken as the new level; carrying a body-fixed part by the rate leaves
     * |w| dt 5 uT = 0.9 uT, inside the tolerance. */
    int refused = 0;
    for (int k = 604; k < 614; k++) {
        Vec3f b = rotating_field(b0, axis, rate, (double)k);
        b.v[1] += 5e-6f;
        if (mag_proc_update_rate(&s, &p, b, true, 1000000u * (uint64_t)(k + 1), w, true) != ADCS_OK) {
            refused++;
        }
    }
    ck_assert_int_eq(refused, 3);
    ck_assert_uint_eq(s.cnt.jump, 4);
    /* The spike check is a parameter like the others: negative tolerances are refused. */
    p.jump_T = -1e-6f;
    ck_assert_int_eq(mag_proc_params_check(&p), ADCS_E_PARAM);
}
END_TEST

START_TEST(test_coil_window)
{
    CoilWindowParams p = {1.0f, 0.2f, 0.9f};
    ck_assert_int_eq(coil_window_params_check(&p), ADCS_OK);
    float on = coil_window_on_time(&p);
    ck_near(on, 0.8, 1e-6); /* limited by settle, not by on_frac_max */
    ck_assert(coil_window_sample_clean(&p, on, 1.0f));
    ck_assert(!coil_window_sample_clean(&p, on, 0.9f));
    p.on_frac_max = 0.5f;
    ck_near(coil_window_on_time(&p), 0.5, 1e-6);
    p.settle_s = 1.5f;
    ck_assert_int_eq(coil_window_params_check(&p), ADCS_E_PARAM);
    /* 1 s magnetic period over 0.1 s cycles, 0.1 s settle: on in cycles 0..8, off in 9 */
    CoilWindowParams q = {1.0f, 0.1f, 0.9f};
    float total = 0.0f;
    for (uint32_t k = 0; k < 12; k++) {
        float c = coil_window_cycle_on_time(&q, 0.1f, k);
        ck_near(c, k < 9 ? 0.1 : 0.0, 1e-6);
        total += c;
    }
    ck_near(total, 0.9, 1e-5);
    q.on_frac_max = 0.45f; /* partial last cycle */
    ck_near(coil_window_cycle_on_time(&q, 0.1f, 4), 0.05, 1e-6);
    ck_near(coil_window_cycle_on_time(&q, 0.1f, 5), 0.0, 0.0);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sensors");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_validation_reasons_counted);
    tcase_add_test(tc, test_mag_calibration_golden);
    tcase_add_test(tc, test_mag_params_rejected);
    tcase_add_test(tc, test_gyro_lpf_frequency_response);
    tcase_add_test(tc, test_gap_reprimes);
    tcase_add_test(tc, test_frozen_reading_rejected);
    tcase_add_test(tc, test_gyro_repeats_count_only_when_torqued);
    tcase_add_test(tc, test_coil_window);
    tcase_add_test(tc, test_mag_spike_refused_by_rate_carry);
    suite_add_tcase(s, tc);
    return s;
}
