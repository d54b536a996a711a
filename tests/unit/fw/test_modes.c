/* Check suite for firmware/app/adcs_modes: every rule of the header's table, hysteresis
 * and dwell, ground commands with preconditions, fallbacks, and the event ring. */
#include <check.h>
#include <string.h>

#include "app/adcs_modes.h"
#include "test_util.h"

#define DEG 0.017453292519943295f

static AdcsModeParams params(void)
{
    AdcsModeParams p = {0.3f * DEG, 0.6f * DEG, 60.0f, 10.0f, 30.0f, true};
    return p;
}

static AdcsModeInputs healthy(uint64_t t_s, float rate_deg_s)
{
    AdcsModeInputs in;
    memset(&in, 0, sizeof in);
    in.t_us = t_s * 1000000u;
    in.rate = rate_deg_s * DEG;
    in.mag_ok = in.gyro_ok = in.wheels_ok = in.att_valid = true;
    in.cmd_mode = ADCS_MODE_NONE;
    return in;
}

static uint8_t run(AdcsModeState *s, const AdcsModeParams *p, uint64_t t0, uint64_t t1, float rate)
{
    uint8_t m = s->mode;
    for (uint64_t t = t0; t <= t1; t++) {
        AdcsModeInputs in = healthy(t, rate);
        m = adcs_modes_update(s, p, &in);
    }
    return m;
}

START_TEST(test_boot_safe_hold_then_detumble)
{
    AdcsModeParams p = params();
    AdcsModeState s;
    adcs_modes_reset(&s);
    ck_assert_uint_eq(s.mode, ADCS_MODE_SAFE);
    ck_assert_uint_eq(run(&s, &p, 100, 109, 2.0f), ADCS_MODE_SAFE);
    ck_assert_uint_eq(run(&s, &p, 110, 110, 2.0f), ADCS_MODE_DETUMBLE);
    AdcsModeEvent e;
    ck_assert(adcs_modes_event(&s, 0, &e));
    ck_assert_uint_eq(e.reason, ADCS_REASON_SAFE_HOLD_DONE);
    ck_assert_uint_eq(e.from, ADCS_MODE_SAFE);
    ck_assert_uint_eq(e.to, ADCS_MODE_DETUMBLE);
    ck_assert(adcs_modes_event(&s, 1, &e));
    ck_assert_uint_eq(e.reason, ADCS_REASON_BOOT);
}
END_TEST

START_TEST(test_hysteresis_and_dwell)
{
    AdcsModeParams p = params();
    AdcsModeState s;
    adcs_modes_reset(&s);
    run(&s, &p, 0, 10, 2.0f);
    ck_assert_uint_eq(s.mode, ADCS_MODE_DETUMBLE);
    /* Below the low threshold, but interrupted before the dwell: stays. */
    ck_assert_uint_eq(run(&s, &p, 11, 60, 0.2f), ADCS_MODE_DETUMBLE);
    ck_assert_uint_eq(run(&s, &p, 61, 61, 0.35f), ADCS_MODE_DETUMBLE);
    ck_assert_uint_eq(run(&s, &p, 62, 121, 0.2f), ADCS_MODE_DETUMBLE);
    ck_assert_uint_eq(run(&s, &p, 122, 122, 0.2f), ADCS_MODE_STABILIZE);
    AdcsModeEvent e;
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_RATE_LOW);
    /* Between the thresholds: no chatter back to DETUMBLE. */
    ck_assert_uint_eq(run(&s, &p, 123, 500, 0.5f), ADCS_MODE_STABILIZE);
    /* Above the high threshold for the dwell: back to DETUMBLE. */
    ck_assert_uint_eq(run(&s, &p, 501, 560, 0.7f), ADCS_MODE_STABILIZE);
    ck_assert_uint_eq(run(&s, &p, 561, 561, 0.7f), ADCS_MODE_DETUMBLE);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_RATE_HIGH);
}
END_TEST

START_TEST(test_no_stabilize_without_attitude)
{
    AdcsModeParams p = params();
    AdcsModeState s;
    adcs_modes_reset(&s);
    run(&s, &p, 0, 10, 2.0f);
    for (uint64_t t = 11; t < 300; t++) {
        AdcsModeInputs in = healthy(t, 0.1f);
        in.att_valid = false;
        ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_DETUMBLE);
    }
}
END_TEST

START_TEST(test_fallbacks)
{
    AdcsModeParams p = params();
    AdcsModeState s;
    AdcsModeInputs in;
    AdcsModeEvent e;
    /* gyro loss in STABILIZE -> DETUMBLE */
    adcs_modes_reset(&s);
    in = healthy(1, 0.1f);
    in.cmd_mode = ADCS_MODE_STABILIZE;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_STABILIZE);
    in = healthy(2, 0.1f);
    in.gyro_ok = false;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_DETUMBLE);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_GYRO_LOST);
    /* mag loss -> SAFE */
    in = healthy(3, 0.1f);
    in.mag_ok = false;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SAFE);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_MAG_LOST);
    /* attitude invalid for est_loss_s in POINT -> DETUMBLE; estimator divergence at once */
    in = healthy(4, 0.1f);
    in.cmd_mode = ADCS_MODE_POINT;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_POINT);
    for (uint64_t t = 5; t < 35; t++) {
        in = healthy(t, 0.1f);
        in.att_valid = false;
        ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_POINT);
    }
    in = healthy(35, 0.1f);
    in.att_valid = false;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_DETUMBLE);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_EST_INVALID);
    in = healthy(36, 0.1f);
    in.cmd_mode = ADCS_MODE_STABILIZE;
    adcs_modes_update(&s, &p, &in);
    in = healthy(37, 0.1f);
    in.est_diverged = true;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_DETUMBLE);
    /* wheels lost in POINT -> STABILIZE */
    in = healthy(38, 0.1f);
    in.cmd_mode = ADCS_MODE_POINT;
    adcs_modes_update(&s, &p, &in);
    in = healthy(39, 0.1f);
    in.wheels_ok = false;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_STABILIZE);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_WHEELS_LOST);
    /* actuator fault -> SAFE, and SAFE does not auto-leave while it persists */
    in = healthy(40, 0.1f);
    in.act_fault = true;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SAFE);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_ACT_FAULT);
    for (uint64_t t = 41; t < 100; t++) {
        in = healthy(t, 0.1f);
        in.act_fault = true;
        ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SAFE);
    }
}
END_TEST

START_TEST(test_ground_commands_and_refusal)
{
    AdcsModeParams p = params();
    p.autonomous = false;
    AdcsModeState s;
    adcs_modes_reset(&s);
    AdcsModeInputs in = healthy(1, 0.1f);
    in.att_valid = false;
    in.cmd_mode = ADCS_MODE_STABILIZE; /* no attitude: refused */
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SAFE);
    AdcsModeEvent e;
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_CMD_REFUSED);
    in = healthy(2, 0.1f);
    in.cmd_mode = 9; /* not a mode */
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SAFE);
    in = healthy(3, 0.1f);
    in.cmd_mode = ADCS_MODE_SLEW;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SLEW);
    in = healthy(4, 0.1f);
    in.slew_done = true;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_POINT);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_SLEW_DONE);
    /* autonomous off: no SAFE hold exit, no rate transitions */
    in = healthy(5, 0.1f);
    in.cmd_mode = ADCS_MODE_SAFE;
    adcs_modes_update(&s, &p, &in);
    ck_assert_uint_eq(run(&s, &p, 6, 1000, 0.1f), ADCS_MODE_SAFE);
}
END_TEST

START_TEST(test_event_ring_wraps)
{
    AdcsModeState s;
    adcs_modes_reset(&s);
    for (uint32_t k = 0; k < 40; k++) {
        adcs_modes_log(&s, (uint64_t)k, ADCS_REASON_PARAMS);
    }
    ck_assert_uint_eq(s.n_events, 41);
    AdcsModeEvent e;
    ck_assert(adcs_modes_event(&s, 0, &e));
    ck_assert_uint_eq(e.t_us, 39);
    ck_assert(adcs_modes_event(&s, ADCS_MODE_EVENTS - 1, &e));
    ck_assert_uint_eq(e.t_us, 39 - (ADCS_MODE_EVENTS - 1));
    ck_assert(!adcs_modes_event(&s, ADCS_MODE_EVENTS, &e));
    ck_assert_str_eq(adcs_mode_name(ADCS_MODE_STABILIZE), "STABILIZE");
    ck_assert_str_eq(adcs_mode_reason_name(ADCS_REASON_RATE_LOW), "rate_low");
    ck_assert_str_eq(adcs_mode_name(77), "?");
}
END_TEST

/* The table's rows, written out from the header's rule list by hand. */
START_TEST(test_spec_rows_follow_the_header_rules)
{
    static const struct {
        uint8_t mode;
        bool mag, gyro, att, wheels;
        uint8_t rule, next;
    } want[] = {
        {ADCS_MODE_SAFE, false, false, false, false, ADCS_MODE_RULE_SAFE_HOLD, ADCS_MODE_DETUMBLE},
        {ADCS_MODE_DETUMBLE, true, false, false, false, ADCS_MODE_RULE_RATE_LOW,
         ADCS_MODE_STABILIZE},
        {ADCS_MODE_STABILIZE, true, true, true, false, ADCS_MODE_RULE_RATE_HIGH,
         ADCS_MODE_DETUMBLE},
        {ADCS_MODE_SLEW, true, true, true, true, ADCS_MODE_RULE_SLEW_END, ADCS_MODE_POINT},
        {ADCS_MODE_POINT, true, true, true, true, ADCS_MODE_RULE_RATE_HIGH, ADCS_MODE_DETUMBLE},
    };
    ck_assert_uint_eq(sizeof want / sizeof want[0], ADCS_MODE_COUNT);
    for (unsigned k = 0; k < sizeof want / sizeof want[0]; k++) {
        const AdcsModeSpec *sp = adcs_mode_spec(want[k].mode);
        ck_assert(sp->needs_mag == want[k].mag && sp->needs_gyro == want[k].gyro);
        ck_assert(sp->needs_att == want[k].att && sp->needs_wheels == want[k].wheels);
        ck_assert_uint_eq(sp->rule, want[k].rule);
        ck_assert_uint_eq(sp->next, want[k].next);
    }
    /* not a mode: needs nothing, drives nothing, never leaves by itself */
    const AdcsModeSpec *u = adcs_mode_spec(77);
    ck_assert(!u->needs_mag && !u->coils && !u->wheels);
    ck_assert_uint_eq(u->rule, ADCS_MODE_RULE_NONE);
}
END_TEST

/* Fallbacks in the header's order, and before a ground command of the same cycle. */
START_TEST(test_fallback_priority)
{
    AdcsModeParams p = params();
    AdcsModeState s;
    AdcsModeEvent e;
    static const struct {
        bool act, mag, gyro, wheels;
        uint8_t to, reason;
    } cases[] = {
        {true, false, false, false, ADCS_MODE_SAFE, ADCS_REASON_ACT_FAULT},
        {false, false, false, false, ADCS_MODE_SAFE, ADCS_REASON_MAG_LOST},
        {false, true, false, false, ADCS_MODE_DETUMBLE, ADCS_REASON_GYRO_LOST},
        {false, true, true, false, ADCS_MODE_STABILIZE, ADCS_REASON_WHEELS_LOST},
    };
    for (unsigned k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        adcs_modes_reset(&s);
        AdcsModeInputs in = healthy(1, 0.1f);
        in.cmd_mode = ADCS_MODE_POINT;
        ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_POINT);
        in = healthy(2, 0.1f);
        in.act_fault = cases[k].act;
        in.mag_ok = cases[k].mag;   /* each case keeps the earlier rules' inputs healthy */
        in.gyro_ok = cases[k].gyro; /* and loses everything after */
        in.wheels_ok = cases[k].wheels;
        in.cmd_mode = ADCS_MODE_SLEW;
        ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), cases[k].to);
        ck_assert(adcs_modes_event(&s, 0, &e));
        ck_assert_uint_eq(e.reason, cases[k].reason);
        ck_assert_uint_eq(e.from, ADCS_MODE_POINT);
    }
    /* wheels lost without an attitude (not yet est_loss_s long): DETUMBLE */
    adcs_modes_reset(&s);
    AdcsModeInputs in = healthy(1, 0.1f);
    in.cmd_mode = ADCS_MODE_SLEW;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SLEW);
    in = healthy(2, 0.1f);
    in.wheels_ok = false;
    in.att_valid = false;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_DETUMBLE);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_WHEELS_LOST);
    /* SAFE needs and drives nothing: a fault there is no transition */
    adcs_modes_reset(&s);
    in = healthy(1, 0.1f);
    in.act_fault = true;
    in.mag_ok = false;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SAFE);
    ck_assert_uint_eq(s.n_events, 1); /* boot only */
}
END_TEST

/* SLEW's own way out (done, or a refused plan: hold with wheels in POINT) belongs to SLEW
 * alone; the rate rule is STABILIZE's and POINT's, not SLEW's; the SAFE hold waits for the
 * magnetometer. */
START_TEST(test_rules_belong_to_their_modes)
{
    AdcsModeParams p = params();
    AdcsModeState s;
    AdcsModeEvent e;
    adcs_modes_reset(&s);
    AdcsModeInputs in = healthy(1, 0.1f);
    in.cmd_mode = ADCS_MODE_SLEW;
    adcs_modes_update(&s, &p, &in);
    /* 2 deg/s, above rate_high, far longer than dwell_s: SLEW stays */
    for (uint64_t t = 2; t < 200; t++) {
        in = healthy(t, 2.0f);
        ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SLEW);
    }
    in = healthy(200, 0.1f);
    in.slew_failed = true;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_POINT);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_SLEW_FAILED);
    /* done and failed at once: done */
    in = healthy(201, 0.1f);
    in.cmd_mode = ADCS_MODE_SLEW;
    adcs_modes_update(&s, &p, &in);
    in = healthy(202, 0.1f);
    in.slew_done = in.slew_failed = true;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_POINT);
    adcs_modes_event(&s, 0, &e);
    ck_assert_uint_eq(e.reason, ADCS_REASON_SLEW_DONE);
    /* a slew report in POINT is not a transition */
    uint32_t n = s.n_events;
    in = healthy(203, 0.1f);
    in.slew_done = true;
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_POINT);
    ck_assert_uint_eq(s.n_events, n);
    /* SAFE hold over (10 s) but no magnetometer: DETUMBLE's precondition holds SAFE */
    adcs_modes_reset(&s);
    for (uint64_t t = 0; t < 100; t++) {
        in = healthy(t, 2.0f);
        in.mag_ok = false;
        ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_SAFE);
    }
    in = healthy(100, 2.0f);
    ck_assert_uint_eq(adcs_modes_update(&s, &p, &in), ADCS_MODE_DETUMBLE);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("modes");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_boot_safe_hold_then_detumble);
    tcase_add_test(tc, test_hysteresis_and_dwell);
    tcase_add_test(tc, test_no_stabilize_without_attitude);
    tcase_add_test(tc, test_fallbacks);
    tcase_add_test(tc, test_ground_commands_and_refusal);
    tcase_add_test(tc, test_event_ring_wraps);
    tcase_add_test(tc, test_spec_rows_follow_the_header_rules);
    tcase_add_test(tc, test_fallback_priority);
    tcase_add_test(tc, test_rules_belong_to_their_modes);
    suite_add_tcase(s, tc);
    return s;
}
