/* Check suite for the FDIR responses of issue 15 item 6 in the mode manager: the TCU lost,
 * the magnetometer norm off the model and a wheel fault each take their fallback with its
 * named reason, block the mode they protect, and release it when the fault is gone. */
#include <check.h>
#include <string.h>

#include "app/adcs_modes.h"
#include "test_util.h"

#define DEG 0.017453292519943295f

static AdcsModeInputs in_at(uint64_t t_s)
{
    AdcsModeInputs in;
    memset(&in, 0, sizeof in);
    in.t_us = t_s * 1000000u;
    in.rate = 0.01f * DEG;
    in.mag_ok = in.gyro_ok = in.wheels_ok = in.att_valid = true;
    in.cmd_mode = ADCS_MODE_NONE;
    return in;
}

static void to_mode(AdcsModeState *s, const AdcsModeParams *p, uint8_t mode)
{
    adcs_modes_reset(s);
    AdcsModeInputs in = in_at(1);
    in.cmd_mode = mode;
    ck_assert_uint_eq(adcs_modes_update(s, p, &in), mode);
}

static const AdcsModeParams P = {0.3f * DEG, 0.6f * DEG, 60.0f, 10.0f, 30.0f, true};

START_TEST(test_tcu_lost_safe_and_back)
{
    AdcsModeState s;
    to_mode(&s, &P, ADCS_MODE_DETUMBLE);
    AdcsModeInputs in = in_at(2);
    in.tcu_lost = true;
    ck_assert_uint_eq(adcs_modes_update(&s, &P, &in), ADCS_MODE_SAFE);
    ck_assert_uint_eq(s.last_reason, ADCS_REASON_TCU_LOST);
    ck_assert_str_eq(adcs_mode_reason_name(ADCS_REASON_TCU_LOST), "tcu_lost");
    for (uint64_t t = 3; t <= 30; t++) { /* held in SAFE past safe_hold_s while lost */
        in = in_at(t);
        in.tcu_lost = true;
        ck_assert_uint_eq(adcs_modes_update(&s, &P, &in), ADCS_MODE_SAFE);
    }
    in = in_at(31); /* back: the hold is over, DETUMBLE at once */
    ck_assert_uint_eq(adcs_modes_update(&s, &P, &in), ADCS_MODE_DETUMBLE);
}
END_TEST

START_TEST(test_mag_norm_detumble_and_blocks_stabilize)
{
    AdcsModeState s;
    to_mode(&s, &P, ADCS_MODE_POINT);
    AdcsModeInputs in = in_at(2);
    in.mag_norm_bad = true;
    ck_assert_uint_eq(adcs_modes_update(&s, &P, &in), ADCS_MODE_DETUMBLE);
    ck_assert_uint_eq(s.last_reason, ADCS_REASON_MAG_NORM);
    for (uint64_t t = 3; t <= 100; t++) { /* rate low, but no STABILIZE while flagged */
        in = in_at(t);
        in.mag_norm_bad = true;
        ck_assert_uint_eq(adcs_modes_update(&s, &P, &in), ADCS_MODE_DETUMBLE);
    }
    uint8_t m = ADCS_MODE_DETUMBLE;
    for (uint64_t t = 101; t <= 162; t++) {
        in = in_at(t);
        m = adcs_modes_update(&s, &P, &in);
    }
    ck_assert_uint_eq(m, ADCS_MODE_STABILIZE); /* cleared: the rate-low dwell runs again */
}
END_TEST

START_TEST(test_wheel_fault_stabilize_and_refuses_slew)
{
    AdcsModeState s;
    to_mode(&s, &P, ADCS_MODE_SLEW);
    AdcsModeInputs in = in_at(2);
    in.wheel_fault = true;
    ck_assert_uint_eq(adcs_modes_update(&s, &P, &in), ADCS_MODE_STABILIZE);
    ck_assert_uint_eq(s.last_reason, ADCS_REASON_WHEEL_FAULT);
    in = in_at(3);
    in.wheel_fault = true;
    in.cmd_mode = ADCS_MODE_SLEW;
    ck_assert_uint_eq(adcs_modes_update(&s, &P, &in), ADCS_MODE_STABILIZE);
    ck_assert_uint_eq(s.last_reason, ADCS_REASON_CMD_REFUSED);
    in = in_at(4);
    in.cmd_mode = ADCS_MODE_SLEW;
    ck_assert_uint_eq(adcs_modes_update(&s, &P, &in), ADCS_MODE_SLEW);
    /* attitude invalid too: DETUMBLE */
    in = in_at(5);
    in.wheel_fault = true;
    in.att_valid = false;
    ck_assert_uint_eq(adcs_modes_update(&s, &P, &in), ADCS_MODE_DETUMBLE);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("fdir");
    TCase *tc = tcase_create("modes");
    tcase_add_test(tc, test_tcu_lost_safe_and_back);
    tcase_add_test(tc, test_mag_norm_detumble_and_blocks_stabilize);
    tcase_add_test(tc, test_wheel_fault_stabilize_and_refuses_slew);
    suite_add_tcase(s, tc);
    return s;
}
