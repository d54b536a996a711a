/* Check suite for firmware/core/control/actuators: duty from Ohm's law, clamps, deadband,
 * sequencing; wheel voltage checked by integrating the motor model (2.3) forward. */
#include <check.h>
#include <math.h>

#include "core/control/actuators.h"
#include "test_util.h"

static CoilDrvParams coil(void)
{
    CoilDrvParams p = {{50.0f, 50.0f, 40.0f}, {25.0f, 25.0f, 20.0f}, 5.0f, 1.0f, 0.01f};
    return p;
}

static WheelDrvParams wheel(void)
{
    WheelDrvParams p = {0.15f, 3.33f, 26.2f, 24.0f};
    return p;
}

START_TEST(test_coil_duty_ohms_law)
{
    CoilDrvParams p = coil();
    ck_assert_int_eq(coil_drv_params_check(&p), ADCS_OK);
    ActuatorState s;
    actuators_reset(&s);
    CoilCommand c;
    ck_assert_int_eq(coil_command(&s, &p, v3_make(7.0f, -3.5f, 0.2f), 0.8f, true, &c), ADCS_OK);
    /* 7 A m^2 / 50 = 0.14 A; 0.14 A * 25 ohm = 3.5 V of 5 V */
    ck_near(c.duty[0], 0.7, 1e-6);
    ck_near(c.duty[1], -0.35, 1e-6);
    ck_near(c.duty[2], 0.2 / 40.0 * 20.0 / 5.0, 1e-7);
    ck_assert_uint_eq(c.enable, 1);
    ck_assert_uint_eq(c.valid, 1);
    ck_near(c.on_time_s, 0.8, 1e-7);
    Vec3f m = coil_dipole_from_duty(&p, c.duty);
    ck_near(m.v[0], 7.0, 1e-5);
    ck_near(m.v[1], -3.5, 1e-5);
    ck_assert_uint_eq(c.seq, 1);
}
END_TEST

START_TEST(test_coil_clamp_deadband_disable_invalid)
{
    CoilDrvParams p = coil();
    ActuatorState s;
    actuators_reset(&s);
    CoilCommand c;
    coil_command(&s, &p, v3_make(100.0f, -100.0f, 0.03f), 0.8f, true, &c);
    ck_near(c.duty[0], 1.0, 0.0);
    ck_near(c.duty[1], -1.0, 0.0);
    ck_near(c.duty[2], 0.0, 0.0); /* 0.0075 < deadband */
    ck_assert_uint_eq(s.nCoilSat, 1);
    coil_command(&s, &p, v3_make(1.0f, 1.0f, 1.0f), 0.8f, false, &c);
    ck_assert_uint_eq(c.enable, 0);
    ck_near(c.duty[0], 0.0, 0.0);
    ck_assert_int_eq(coil_command(&s, &p, v3_make(NAN, 1.0f, 1.0f), 0.8f, true, &c), ADCS_E_NONFINITE);
    ck_assert_uint_eq(c.valid, 0);
    ck_assert_uint_eq(c.enable, 0);
    ck_near(c.duty[1], 0.0, 0.0);
    ck_assert_uint_eq(c.seq, 3);
    p.duty_max = 1.5f;
    ck_assert_int_eq(coil_drv_params_check(&p), ADCS_E_PARAM);
}
END_TEST

/* Integrate T_g dH/dt + H = mu I_M U (double) from H0 with the commanded voltage held:
 * the initial slope must be the commanded dH/dt (the inverse is exact). */
START_TEST(test_wheel_voltage_exact_inverse)
{
    WheelDrvParams p = wheel();
    ck_assert_int_eq(wheel_drv_params_check(&p), ADCS_OK);
    ActuatorState s;
    actuators_reset(&s);
    WheelCommand w;
    Vec3f h = v3_make(2.0f, -1.0f, 0.5f), hdot = v3_make(-0.1f, 0.05f, 0.0f);
    ck_assert_int_eq(wheel_command(&s, &p, h, hdot, true, &w), ADCS_OK);
    for (int i = 0; i < 3; i++) {
        /* Analytic solution of the motor model with U held: H(t) = Hss + (H0 - Hss) e^(-t/T_g). */
        double H0 = h.v[i], U = w.voltage[i], Hss = (double)p.mu * p.i_m * U, hh = 1e-3;
        double Hp = Hss + (H0 - Hss) * exp(-hh / p.t_g), Hm = Hss + (H0 - Hss) * exp(hh / p.t_g);
        ck_near((Hp - Hm) / (2 * hh), hdot.v[i], 1e-5);
    }
    /* Coast at nonzero momentum is not zero volts (paper 001's remark). */
    ck_near(w.voltage[2], 0.5 / (26.2 * 0.15), 1e-5);
    ck_assert(fabsf(w.voltage[2]) > 0.1f);
    ck_assert_uint_eq(w.saturated, 0);
}
END_TEST

START_TEST(test_wheel_clamp_and_invalid)
{
    WheelDrvParams p = wheel();
    ActuatorState s;
    actuators_reset(&s);
    WheelCommand w;
    wheel_command(&s, &p, v3_make(0, 0, 0), v3_make(50.0f, -50.0f, 0.1f), true, &w);
    ck_near(w.voltage[0], 24.0, 0.0);
    ck_near(w.voltage[1], -24.0, 0.0);
    ck_assert_uint_eq(w.saturated, 3u);
    ck_assert_int_eq(wheel_command(&s, &p, v3_make(INFINITY, 0, 0), v3_zero(), true, &w), ADCS_E_NONFINITE);
    ck_assert_uint_eq(w.valid, 0);
    ck_assert_uint_eq(w.enable, 0);
    ck_near(w.voltage[0], 0.0, 0.0);
    ck_assert_uint_eq(w.seq, 2);
    p.mu = 0.0f;
    ck_assert_int_eq(wheel_drv_params_check(&p), ADCS_E_PARAM);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("actuators");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_coil_duty_ohms_law);
    tcase_add_test(tc, test_coil_clamp_deadband_disable_invalid);
    tcase_add_test(tc, test_wheel_voltage_exact_inverse);
    tcase_add_test(tc, test_wheel_clamp_and_invalid);
    suite_add_tcase(s, tc);
    return s;
}
