/* Check suite for firmware/proto/tcu_link: every bad input rejected and counted, safe fallback.
 * The "unit" here is a few lines packing frames with the codec (checked against cantools in
 * test_proto); the expectations come from the protocol rules in tcu.dbc / tcu_link.h. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "proto/tcu_e2e.h"
#include "proto/tcu_link.h"
#include "test_util.h"

#define T0 1000000u /* [us] */

static TcuLinkParams P;
static TcuLinkState S;
static uint8_t sts_ctr, cur_ctr;

static void setup(void)
{
    tcu_link_params_default(&P);
    tcu_link_reset(&S);
    sts_ctr = 0u;
    cur_ctr = 0u;
}

static CanFrame status_frame(uint16_t faults, uint8_t ack)
{
    TcuStatusMsg m;
    memset(&m, 0, sizeof(m));
    m.state = faults ? TCU_STATE_FAULT : TCU_STATE_IDLE;
    m.faults = faults;
    m.ack_counter = ack;
    CanFrame f;
    ck_assert_int_eq(tcu_pack_status(&m, sts_ctr, &f), ADCS_OK);
    sts_ctr = (uint8_t)((sts_ctr + 1u) & 15u);
    return f;
}

static CanFrame current_frame(float x, float y, float z)
{
    TcuCoilCurrentMsg m = {{x, y, z}};
    CanFrame f;
    ck_assert_int_eq(tcu_pack_coil_current(&m, cur_ctr, &f), ADCS_OK);
    cur_ctr = (uint8_t)((cur_ctr + 1u) & 15u);
    return f;
}

/* Feeds a good status (acknowledging the last coil command) and runs one cycle. */
static size_t good_cycle(uint64_t t, const TcuCoilCmdMsg *cmd, CanFrame *out)
{
    CanFrame st = status_frame(0u, S.ack_hist[0]);
    ck_assert_int_eq(tcu_link_rx(&S, &P, &st, t), TCU_FRAME_OK);
    return tcu_link_cycle(&S, &P, t, cmd, NULL, 1u, out, TCU_LINK_MAX_TX);
}

static TcuCoilCmdMsg sent_coil(const CanFrame *out, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (out[i].id == TCU_ID_COIL_CMD) {
            TcuCoilCmdMsg m;
            uint8_t c;
            ck_assert_int_eq(tcu_unpack_coil_cmd(&out[i], &m, &c), TCU_FRAME_OK);
            return m;
        }
    }
    ck_abort_msg("no TCU_CoilCmd frame sent");
    TcuCoilCmdMsg z;
    memset(&z, 0, sizeof(z));
    return z;
}

static void assert_safe(const CanFrame *out, size_t n)
{
    TcuCoilCmdMsg m = sent_coil(out, n);
    for (int k = 0; k < 3; k++) {
        ck_assert(!m.enable[k]);
        ck_assert(m.duty[k] == 0.0f);
    }
    ck_assert(m.on_time_s == 0.0f);
    for (size_t i = 0; i < n; i++) {
        if (out[i].id == TCU_ID_WHL_VOLTAGE_CMD) {
            TcuWheelCmdMsg w;
            uint8_t c;
            ck_assert_int_eq(tcu_unpack_wheel_cmd(&out[i], &w, &c), TCU_FRAME_OK);
            ck_assert(!w.enable[0] && !w.enable[1] && !w.enable[2]);
        }
    }
}

static const TcuCoilCmdMsg CMD = {{0.5f, -0.25f, 1.0f}, {true, true, true}, 0.06f};

START_TEST(test_healthy_passes_command_through)
{
    CanFrame out[TCU_LINK_MAX_TX];
    CanFrame cf = current_frame(0.12f, -0.05f, 0.2f);
    ck_assert_int_eq(tcu_link_rx(&S, &P, &cf, T0), TCU_FRAME_OK);
    size_t n = good_cycle(T0, &CMD, out);
    ck_assert_uint_eq(n, 4u); /* sync, coil, wheels, heartbeat */
    ck_assert_uint_eq(out[0].id, TCU_ID_ADCS_SYNC);
    ck_assert_uint_eq(out[1].id, TCU_ID_COIL_CMD);
    TcuCoilCmdMsg m = sent_coil(out, n);
    ck_near(m.duty[0], 0.5, 1e-6);
    ck_near(m.duty[1], -0.25, 1e-6);
    ck_near(m.duty[2], 1.0, 1e-6);
    ck_near(m.on_time_s, 0.06, 1e-6);
    ck_assert(m.enable[0] && m.enable[1] && m.enable[2]);
    ck_assert_uint_eq(S.faults, 0u);
    TcuLinkTelemetry tm;
    tcu_link_telemetry(&S, &P, T0, &tm);
    ck_assert(tm.healthy && tm.current_fresh);
    ck_near(tm.coil_current_A[0], 0.12, 1e-4);
    ck_near(tm.coil_current_A[1], -0.05, 1e-4);
    /* Sync frame carries the measurement window. */
    TcuSyncMsg sy;
    uint8_t c;
    ck_assert_int_eq(tcu_unpack_sync(&out[0], &sy, &c), TCU_FRAME_OK);
    ck_near(sy.meas_win_delay_s, 0.08, 1e-6);
    ck_near(sy.meas_win_len_s, 0.02, 1e-6);
    /* Counters advance by one per frame sent. */
    n = good_cycle(T0 + 100000u, &CMD, out);
    ck_assert_uint_eq(tcu_e2e_counter(out[1].data), 1u);
}
END_TEST

START_TEST(test_not_alive_is_safe)
{
    CanFrame out[TCU_LINK_MAX_TX];
    size_t n = tcu_link_cycle(&S, &P, T0, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    assert_safe(out, n);
    ck_assert(S.faults & TCU_LINK_F_NOT_ALIVE);
    ck_assert_uint_eq(S.cnt.safe_cycles, 1u);
}
END_TEST

START_TEST(test_wrong_dlc_rejected_counted)
{
    CanFrame f = current_frame(0.3f, 0.3f, 0.3f);
    f.dlc = 6u;
    ck_assert_int_eq(tcu_link_rx(&S, &P, &f, T0), TCU_FRAME_BAD_DLC);
    ck_assert_uint_eq(S.cnt.rx_bad_dlc, 1u);
    ck_assert_uint_eq(S.cnt.rx_ok, 0u);
    TcuLinkTelemetry tm;
    tcu_link_telemetry(&S, &P, T0, &tm);
    ck_assert(!tm.current_fresh);
    ck_assert(tm.coil_current_A[0] == 0.0f);
    CanFrame out[TCU_LINK_MAX_TX];
    (void)good_cycle(T0, &CMD, out);
    ck_assert(S.faults & TCU_LINK_F_RX_ERROR);
}
END_TEST

START_TEST(test_unknown_id_and_flags_rejected)
{
    CanFrame f = current_frame(0.3f, 0.3f, 0.3f);
    f.id = 0x333u;
    ck_assert_int_eq(tcu_link_rx(&S, &P, &f, T0), TCU_FRAME_BAD_ID);
    f.id = TCU_ID_COIL_CMD; /* our own command coming back is not telemetry */
    ck_assert_int_eq(tcu_link_rx(&S, &P, &f, T0), TCU_FRAME_BAD_ID);
    ck_assert_uint_eq(S.cnt.rx_bad_id, 2u);
    CanFrame e = current_frame(0.3f, 0.3f, 0.3f);
    e.flags = CAN_FLAG_EXT;
    ck_assert_int_eq(tcu_link_rx(&S, &P, &e, T0), TCU_FRAME_BAD_FLAGS);
    ck_assert_int_eq(tcu_link_rx(&S, &P, NULL, T0), TCU_FRAME_BAD_ID);
    ck_assert_uint_eq(S.cnt.rx_bad_flags, 1u);
    ck_assert_uint_eq(S.cnt.rx_bad_id, 3u);
}
END_TEST

START_TEST(test_bad_crc_rejected_counted)
{
    CanFrame f = status_frame(0u, 0u);
    f.data[4] ^= 0x10u;
    ck_assert_int_eq(tcu_link_rx(&S, &P, &f, T0), TCU_FRAME_BAD_CRC);
    ck_assert_uint_eq(S.cnt.rx_bad_crc, 1u);
    /* A corrupted status does not make the link alive. */
    CanFrame out[TCU_LINK_MAX_TX];
    size_t n = tcu_link_cycle(&S, &P, T0, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    assert_safe(out, n);
}
END_TEST

START_TEST(test_repeated_and_stale_counter)
{
    CanFrame a = current_frame(0.1f, 0.0f, 0.0f); /* counter 0 */
    ck_assert_int_eq(tcu_link_rx(&S, &P, &a, T0), TCU_FRAME_OK);
    ck_assert_int_eq(tcu_link_rx(&S, &P, &a, T0 + 1u), TCU_FRAME_REPEATED);
    ck_assert_uint_eq(S.cnt.rx_repeated, 1u);
    /* counter 0 -> 5 is a jump beyond max_counter_delta = 3 */
    TcuCoilCurrentMsg m = {{0.9f, 0.9f, 0.9f}};
    CanFrame j;
    ck_assert_int_eq(tcu_pack_coil_current(&m, 5u, &j), ADCS_OK);
    ck_assert_int_eq(tcu_link_rx(&S, &P, &j, T0 + 2u), TCU_FRAME_STALE);
    ck_assert_uint_eq(S.cnt.rx_stale, 1u);
    ck_near(S.current.current_A[0], 0.1, 1e-4); /* data of the rejected frames unused */
    /* an old frame (counter went back) is stale too */
    CanFrame old;
    ck_assert_int_eq(tcu_pack_coil_current(&m, 4u, &old), ADCS_OK);
    ck_assert_int_eq(tcu_link_rx(&S, &P, &old, T0 + 3u), TCU_FRAME_STALE);
    ck_assert_uint_eq(S.cnt.rx_stale, 2u);
    /* resynchronised on 4: 5 is accepted */
    ck_assert_int_eq(tcu_link_rx(&S, &P, &j, T0 + 4u), TCU_FRAME_OK);
    ck_near(S.current.current_A[0], 0.9, 1e-4);
    /* two lost frames (5 -> 8) are within max_counter_delta */
    CanFrame k;
    ck_assert_int_eq(tcu_pack_coil_current(&m, 8u, &k), ADCS_OK);
    ck_assert_int_eq(tcu_link_rx(&S, &P, &k, T0 + 5u), TCU_FRAME_OK);
}
END_TEST

START_TEST(test_bus_silence_times_out_and_recovers)
{
    CanFrame out[TCU_LINK_MAX_TX];
    (void)good_cycle(T0, &CMD, out);
    ck_assert_uint_eq(S.faults, 0u);
    /* 0.3 s exactly is still within the timeout; 0.4 s is not */
    size_t n = tcu_link_cycle(&S, &P, T0 + 300000u, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    ck_assert(sent_coil(out, n).enable[0]);
    n = tcu_link_cycle(&S, &P, T0 + 400000u, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    assert_safe(out, n);
    ck_assert(S.faults & TCU_LINK_F_TLM_TIMEOUT);
    n = tcu_link_cycle(&S, &P, T0 + 500000u, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    assert_safe(out, n);
    ck_assert_uint_eq(S.cnt.tlm_timeouts, 1u); /* one event, not one per cycle */
    ck_assert(S.faults_latched & TCU_LINK_F_TLM_TIMEOUT);
    n = good_cycle(T0 + 600000u, &CMD, out);
    ck_assert(sent_coil(out, n).enable[0]);
    ck_assert((S.faults & TCU_LINK_F_TLM_TIMEOUT) == 0u);
    ck_assert(S.faults_latched & TCU_LINK_F_TLM_TIMEOUT);
    /* never heard from at all: timeout counted from the first cycle */
    tcu_link_reset(&S);
    (void)tcu_link_cycle(&S, &P, T0, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    ck_assert((S.faults & TCU_LINK_F_TLM_TIMEOUT) == 0u);
    (void)tcu_link_cycle(&S, &P, T0 + 400000u, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    ck_assert(S.faults & TCU_LINK_F_TLM_TIMEOUT);
    /* a clock that goes backwards is treated as silence */
    tcu_link_reset(&S);
    (void)good_cycle(T0, &CMD, out);
    n = tcu_link_cycle(&S, &P, T0 - 1u, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    assert_safe(out, n);
}
END_TEST

START_TEST(test_unit_fault_forces_safe)
{
    CanFrame out[TCU_LINK_MAX_TX];
    (void)good_cycle(T0, &CMD, out);
    CanFrame f = status_frame(TCU_FAULT_OVERCURRENT_X, S.ack_hist[0]);
    ck_assert_int_eq(tcu_link_rx(&S, &P, &f, T0 + 100000u), TCU_FRAME_OK);
    size_t n = tcu_link_cycle(&S, &P, T0 + 100000u, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    assert_safe(out, n);
    ck_assert(S.faults & TCU_LINK_F_UNIT_FAULT);
    ck_assert_uint_eq(S.cnt.unit_faults, 1u);
    TcuLinkTelemetry tm;
    tcu_link_telemetry(&S, &P, T0 + 100000u, &tm);
    ck_assert(!tm.healthy);
    ck_assert_uint_eq(tm.tcu_faults, TCU_FAULT_OVERCURRENT_X);
    ck_assert_uint_eq(tm.tcu_state, TCU_STATE_FAULT);
    /* the heartbeat to the unit carries the link faults */
    TcuAdcsHeartbeatMsg hb;
    uint8_t c;
    ck_assert_int_eq(tcu_unpack_adcs_heartbeat(&out[n - 1], &hb, &c), TCU_FRAME_OK);
    ck_assert(hb.link_faults & TCU_LINK_F_UNIT_FAULT);
    /* the unit's own command-timeout report is informational, not blocking */
    CanFrame g2 = status_frame(TCU_FAULT_CMD_TIMEOUT, S.ack_hist[0]);
    ck_assert_int_eq(tcu_link_rx(&S, &P, &g2, T0 + 200000u), TCU_FRAME_OK);
    n = tcu_link_cycle(&S, &P, T0 + 200000u, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    ck_assert(sent_coil(out, n).enable[0]);
}
END_TEST

START_TEST(test_bad_app_command)
{
    CanFrame out[TCU_LINK_MAX_TX];
    TcuCoilCmdMsg nan_cmd = {{0.5f, NAN, 0.1f}, {true, true, true}, 0.05f};
    size_t n = good_cycle(T0, &nan_cmd, out);
    assert_safe(out, n); /* whole command off, not just the NaN coil */
    ck_assert(S.faults & TCU_LINK_F_BAD_CMD);
    ck_assert_uint_eq(S.cnt.bad_cmd, 1u);
    TcuCoilCmdMsg inf_t = {{0.5f, 0.1f, 0.1f}, {true, true, true}, INFINITY};
    n = good_cycle(T0 + 100000u, &inf_t, out);
    assert_safe(out, n);
    TcuCoilCmdMsg big = {{3.0f, -7.0f, 0.1f}, {true, true, false}, 5.0f};
    TcuCoilCmdMsg neg = {{0.1f, 0.1f, 0.1f}, {true, true, true}, -1.0f};
    n = good_cycle(T0 + 200000u, &big, out);
    TcuCoilCmdMsg m = sent_coil(out, n);
    ck_near(m.duty[0], 1.0, 1e-6);
    ck_near(m.duty[1], -1.0, 1e-6);
    ck_near(m.duty[2], 0.0, 0.0); /* disabled coil sent at zero */
    ck_assert(!m.enable[2]);
    ck_near(m.on_time_s, P.max_on_time_s, 1e-6); /* capped: the unit stops by itself */
    ck_assert_uint_eq(S.cnt.bad_cmd, 3u);       /* the duties, not the capped on-time */
    TcuCoilCmdMsg longer = {{0.1f, 0.1f, 0.1f}, {true, true, true}, 5.0f};
    n = good_cycle(T0 + 250000u, &longer, out);
    ck_near(sent_coil(out, n).on_time_s, P.max_on_time_s, 1e-6);
    ck_assert_uint_eq(S.cnt.bad_cmd, 3u);
    n = good_cycle(T0 + 270000u, &neg, out);
    ck_assert(sent_coil(out, n).on_time_s == 0.0f);
    ck_assert_uint_eq(S.cnt.bad_cmd, 4u);
    /* NULL command = safe */
    n = good_cycle(T0 + 300000u, NULL, out);
    assert_safe(out, n);
}
END_TEST

START_TEST(test_no_ack_flag)
{
    CanFrame out[TCU_LINK_MAX_TX];
    (void)good_cycle(T0, &CMD, out);
    for (int i = 1; i <= 3; i++) {
        /* ack counter 9 was never sent (we sent 0..i) */
        CanFrame f = status_frame(0u, 9u);
        ck_assert_int_eq(tcu_link_rx(&S, &P, &f, T0 + (uint64_t)i * 100000u), TCU_FRAME_OK);
        (void)tcu_link_cycle(&S, &P, T0 + (uint64_t)i * 100000u, &CMD, NULL, 1u, out,
                             TCU_LINK_MAX_TX);
    }
    ck_assert(S.faults & TCU_LINK_F_NO_ACK);
    (void)good_cycle(T0 + 400000u, &CMD, out);
    (void)good_cycle(T0 + 500000u, &CMD, out);
    ck_assert((S.faults & TCU_LINK_F_NO_ACK) == 0u);
}
END_TEST

START_TEST(test_control_request_and_small_buffer)
{
    CanFrame out[TCU_LINK_MAX_TX];
    ck_assert_int_eq(tcu_link_request(&S, 7u), ADCS_E_RANGE);
    ck_assert_int_eq(tcu_link_request(&S, TCU_CTL_RESET), ADCS_OK);
    size_t n = good_cycle(T0, &CMD, out);
    ck_assert_uint_eq(n, 5u);
    TcuControlMsg c;
    uint8_t k;
    ck_assert_uint_eq(out[2].id, TCU_ID_CONTROL);
    ck_assert_int_eq(tcu_unpack_control(&out[2], &c, &k), TCU_FRAME_OK);
    ck_assert_uint_eq(c.command, TCU_CTL_RESET);
    ck_assert_uint_eq(c.key, TCU_CTL_RESET_KEY);
    n = good_cycle(T0 + 100000u, &CMD, out);
    ck_assert_uint_eq(n, 4u); /* sent once */
    CanFrame two[2];
    n = tcu_link_cycle(&S, &P, T0 + 100000u, &CMD, NULL, 1u, two, 2u);
    ck_assert_uint_eq(n, 2u);
    ck_assert_uint_eq(two[1].id, TCU_ID_COIL_CMD);
    ck_assert_uint_eq(tcu_link_cycle(&S, &P, T0, &CMD, NULL, 1u, NULL, 4u), 0u);
}
END_TEST

START_TEST(test_params_check)
{
    ck_assert_int_eq(tcu_link_params_check(&P), ADCS_OK);
    TcuLinkParams q = P;
    q.max_on_time_s = NAN;
    ck_assert_int_eq(tcu_link_params_check(&q), ADCS_E_NONFINITE);
    q = P;
    q.tlm_timeout_us = 0u;
    ck_assert_int_eq(tcu_link_params_check(&q), ADCS_E_RANGE);
    q = P;
    q.max_counter_delta = 8u;
    ck_assert_int_eq(tcu_link_params_check(&q), ADCS_E_RANGE);
    q = P;
    q.meas_win_len_s = 0.3f;
    ck_assert_int_eq(tcu_link_params_check(&q), ADCS_E_RANGE);
    ck_assert_int_eq(tcu_link_params_check(NULL), ADCS_E_PARAM);
}
END_TEST

START_TEST(test_random_frames_never_crash_and_all_counted)
{
    /* Deterministic garbage: every frame is either accepted or lands in one counter, and the
     * command stays safe unless a valid status was accepted. */
    uint32_t x = 12345u;
    CanFrame out[TCU_LINK_MAX_TX];
    const uint32_t N = 20000u;
    for (uint32_t i = 0; i < N; i++) {
        CanFrame f;
        x = x * 1664525u + 1013904223u;
        f.id = (x >> 8) % 3u == 0u ? 0x200u + ((x >> 4) & 0x1Fu) : (x >> 12) & 0x7FFu;
        f.dlc = (uint8_t)((x >> 20) % 10u);
        f.flags = (uint8_t)(((x >> 28) == 0u) ? CAN_FLAG_RTR : 0u);
        for (int b = 0; b < 8; b++) {
            x = x * 1664525u + 1013904223u;
            f.data[b] = (uint8_t)(x >> 24);
        }
        (void)tcu_link_rx(&S, &P, &f, T0 + i);
    }
    const TcuLinkCounters *c = &S.cnt;
    uint32_t sum = c->rx_ok + c->rx_bad_id + c->rx_bad_flags + c->rx_bad_dlc + c->rx_bad_crc +
                   c->rx_bad_range + c->rx_repeated + c->rx_stale;
    ck_assert_uint_eq(sum, N);
    ck_assert_uint_gt(c->rx_bad_crc, 0u);
    ck_assert_uint_gt(c->rx_bad_dlc, 0u);
    size_t n = tcu_link_cycle(&S, &P, T0 + N + 1000000u, &CMD, NULL, 1u, out, TCU_LINK_MAX_TX);
    assert_safe(out, n); /* long after the last (if any) valid status */
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("tcu_link");
    TCase *tc = tcase_create("link");
    tcase_add_checked_fixture(tc, setup, NULL);
    tcase_add_test(tc, test_healthy_passes_command_through);
    tcase_add_test(tc, test_not_alive_is_safe);
    tcase_add_test(tc, test_wrong_dlc_rejected_counted);
    tcase_add_test(tc, test_unknown_id_and_flags_rejected);
    tcase_add_test(tc, test_bad_crc_rejected_counted);
    tcase_add_test(tc, test_repeated_and_stale_counter);
    tcase_add_test(tc, test_bus_silence_times_out_and_recovers);
    tcase_add_test(tc, test_unit_fault_forces_safe);
    tcase_add_test(tc, test_bad_app_command);
    tcase_add_test(tc, test_no_ack_flag);
    tcase_add_test(tc, test_control_request_and_small_buffer);
    tcase_add_test(tc, test_params_check);
    tcase_add_test(tc, test_random_frames_never_crash_and_all_counted);
    suite_add_tcase(s, tc);
    return s;
}
