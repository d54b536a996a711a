/* Check suite for firmware/core/control/bdot: gain formula, damping torque against the
 * analytic -k (I - b b^T) omega of a body spinning in a fixed field, priming, switching
 * law, saturation, guards. */
#include <check.h>
#include <math.h>

#include "core/control/bdot.h"
#include "test_util.h"

/* Field direction in body axes for a body spinning at constant rate w about unit axis e
 * (double, Rodrigues): b_B(t) = R(-w t) b_N. */
static Vec3f field_body(const double e[3], double w, double t, const double bN[3])
{
    double th = -w * t, c = cos(th), s = sin(th), d = e[0] * bN[0] + e[1] * bN[1] + e[2] * bN[2];
    double x[3] = {e[1] * bN[2] - e[2] * bN[1], e[2] * bN[0] - e[0] * bN[2], e[0] * bN[1] - e[1] * bN[0]};
    Vec3f out;
    for (int i = 0; i < 3; i++) {
        out.v[i] = (float)(bN[i] * c + x[i] * s + e[i] * d * (1.0 - c));
    }
    return out;
}

static BdotParams params(void)
{
    BdotParams p = {0.0877f, 0.0f, 1.0e6f, 0.0f, BDOT_LAW_CONTINUOUS, BDOT_SAT_SCALE};
    return p;
}

START_TEST(test_gain_formula)
{
    /* Paper 000 spacecraft: J = 20 kg m^2, 550 km, polar orbit in the dipole frame. */
    double w0 = sqrt(3.986004418e14 / pow(6371e3 + 550e3, 3));
    ck_near(bdot_gain_avanzini((float)w0, 0.5f * ADCS_PI_F, 20.0f), 2.0 * w0 * 2.0 * 20.0, 1e-7);
    ck_near(bdot_gain_avanzini((float)w0, 0.0f, 20.0f), 2.0 * w0 * 20.0, 1e-7);
    ck_near(bdot_gain_avanzini(1e-3f, 80.0f * ADCS_PI_F / 180.0f, 5.0f),
            2e-3 * (1.0 + sin(80.0 * 3.14159265358979323846 / 180.0)) * 5.0, 1e-8);
}
END_TEST

START_TEST(test_damping_torque_matches_analytic)
{
    const double e[3] = {0.6, 0.0, 0.8}, w = 0.035, bN[3] = {2e-5, -1e-5, 3e-5};
    const double dt = 0.1;
    BdotParams p = params();
    BdotState s = {0};
    bdot_reset(&s);
    Vec3f m;
    bool sat;
    ck_assert_int_eq(bdot_update(&s, &p, field_body(e, w, 0.0, bN), 1000000u, false, &m, &sat), ADCS_E_STATE);
    ck_near(v3_norm(m), 0.0, 0.0);
    for (int k = 1; k <= 20; k++) {
        Vec3f b = field_body(e, w, k * dt, bN);
        ck_assert_int_eq(bdot_update(&s, &p, b, 1000000u + (uint64_t)k * 100000u, false, &m, &sat), ADCS_OK);
        Vec3f omega = v3_make((float)(w * e[0]), (float)(w * e[1]), (float)(w * e[2]));
        Vec3f torque = v3_cross(m, b);
        /* Analytic: -k (I - b b^T) omega at the midpoint direction (finite difference). */
        Vec3f bu;
        v3_normalize(b, &bu);
        Vec3f expect = v3_scale(v3_sub(omega, v3_scale(bu, v3_dot(bu, omega))), -p.gain);
        for (int i = 0; i < 3; i++) {
            ck_near(torque.v[i], expect.v[i], 0.03 * v3_norm(expect));
        }
        ck_assert(v3_dot(torque, omega) < 0.0f); /* dissipates kinetic energy */
    }
}
END_TEST

START_TEST(test_reprime_skips_derivative)
{
    BdotParams p = params();
    BdotState s = {0};
    bdot_reset(&s);
    Vec3f m;
    bool sat;
    bdot_update(&s, &p, v3_make(3e-5f, 0, 0), 1000000u, false, &m, &sat);
    ck_assert_int_eq(bdot_update(&s, &p, v3_make(0, 3e-5f, 0), 2000000u, false, &m, &sat), ADCS_OK);
    ck_assert(v3_norm(m) > 0.0f);
    /* A data gap: a 90 deg jump must not produce a derivative spike. */
    ck_assert_int_eq(bdot_update(&s, &p, v3_make(0, 0, 3e-5f), 9000000u, true, &m, &sat), ADCS_E_STATE);
    ck_near(v3_norm(m), 0.0, 0.0);
    ck_assert_uint_eq(s.nSkip, 2);
    /* Stale time and non-finite input: zero dipole. */
    ck_assert_int_eq(bdot_update(&s, &p, v3_make(0, 0, 3e-5f), 9000000u, false, &m, &sat), ADCS_E_STALE);
    ck_assert_int_eq(bdot_update(&s, &p, v3_make(NAN, 0, 3e-5f), 9500000u, false, &m, &sat), ADCS_E_NONFINITE);
    ck_assert_int_eq(bdot_update(&s, &p, v3_make(1e-9f, 0, 0), 9600000u, false, &m, &sat), ADCS_E_ZERO);
    ck_near(v3_norm(m), 0.0, 0.0);
}
END_TEST

START_TEST(test_switching_law_and_deadband)
{
    BdotParams p = params();
    p.law = BDOT_LAW_SWITCHING;
    p.m_max = 7.0f;
    p.deadband = 1e-3f;
    BdotState s = {0};
    bdot_reset(&s);
    Vec3f m;
    bool sat;
    /* db/dt = (+0.2, -0.2, 0) per second over one second. */
    Vec3f b0 = v3_make(0.6f, 0.8f, 0.0f);
    Vec3f b1 = v3_make(0.8f, 0.6f, 0.0f);
    bdot_update(&s, &p, v3_scale(b0, 3e-5f), 1000000u, false, &m, &sat);
    ck_assert_int_eq(bdot_update(&s, &p, v3_scale(b1, 3e-5f), 2000000u, false, &m, &sat), ADCS_OK);
    ck_assert(s.bDot_B.v[0] > 1e-3f && s.bDot_B.v[1] < -1e-3f && fabsf(s.bDot_B.v[2]) < 1e-3f);
    ck_near(m.v[0], -7.0, 0.0);
    ck_near(m.v[1], 7.0, 0.0);
    ck_near(m.v[2], 0.0, 0.0);
}
END_TEST

START_TEST(test_saturation_modes)
{
    Vec3f m = v3_make(14.0f, -3.5f, 7.0f);
    ck_assert(dipole_saturate(&m, 7.0f, BDOT_SAT_SCALE));
    ck_near(m.v[0], 7.0, 1e-6);
    ck_near(m.v[1], -1.75, 1e-6); /* direction kept */
    ck_near(m.v[2], 3.5, 1e-6);
    m = v3_make(14.0f, -3.5f, 7.0f);
    ck_assert(dipole_saturate(&m, 7.0f, BDOT_SAT_CLIP));
    ck_near(m.v[0], 7.0, 1e-6);
    ck_near(m.v[1], -3.5, 1e-6);
    m = v3_make(1.0f, 2.0f, 3.0f);
    ck_assert(!dipole_saturate(&m, 7.0f, BDOT_SAT_SCALE));
    BdotParams p = params();
    ck_assert_int_eq(bdot_params_check(&p), ADCS_OK);
    p.m_max = 0.0f;
    ck_assert_int_eq(bdot_params_check(&p), ADCS_E_PARAM);
    p = params();
    p.law = 7;
    ck_assert_int_eq(bdot_params_check(&p), ADCS_E_PARAM);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("bdot");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_gain_formula);
    tcase_add_test(tc, test_damping_torque_matches_analytic);
    tcase_add_test(tc, test_reprime_skips_derivative);
    tcase_add_test(tc, test_switching_law_and_deadband);
    tcase_add_test(tc, test_saturation_modes);
    suite_add_tcase(s, tc);
    return s;
}
