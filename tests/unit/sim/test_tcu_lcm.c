/* SIL wiring in one process over LCM memq://: firmware port (app cycle I/O -> link manager ->
 * LCM CAN backend) <-> adcs_can_frame_t on CAN_TCU <-> TCU model endpoint.  This is the
 * single-process SIL mode's CAN path; the two-process udpm path is in test_can_lcm_sil.py. */
#include <check.h>
#include <lcm/lcm.h>
#include <math.h>
#include <string.h>

#include "bsp/host/can_tcu_port.h"
#include "tcu/tcu_lcm.h"
#include "test_util.h"

static void pump(lcm_t *lcm)
{
    for (int i = 0; i < 1000 && lcm_handle_timeout(lcm, 0) > 0; i++) {
    }
}

START_TEST(test_memq_round_trip)
{
    lcm_t *lcm = lcm_create("memq://");
    ck_assert_ptr_nonnull(lcm);
    char err[128];
    CanBackend *be = can_lcm_attach(lcm, "CAN_TCU", 0, err, sizeof(err));
    ck_assert_msg(be != NULL, "%s", err);
    CanTcuPort port;
    can_tcu_port_init(&port, be);
    TcuModelParams mp;
    tcu_model_params_default(&mp);
    static TcuModel model;
    tcu_model_init(&model, &mp, 0.0);
    TcuLcm ep;
    ck_assert_int_eq(tcu_lcm_attach(&ep, lcm, "CAN_TCU", &model), 0);

    const TcuModelMeas meas = {{0.075, -0.05, 0.025}, {30, 31, 32}, 28.0, {12.5, -3.0, 0.0}};
    AdcsSensorInput in;
    AdcsCycleOutput out;
    double d[3] = {0}, v[3] = {0};
    for (int k = 0; k < 20; k++) {
        double t = 0.1 * k;
        tcu_lcm_set_time(&ep, t);
        TcuSimFrame tx[8];
        size_t n = tcu_model_step(&model, t, &meas, tx, 8u);
        ck_assert_uint_eq(tcu_lcm_publish(&ep, tx, n), n);
        pump(lcm);
        memset(&in, 0, sizeof(in));
        in.t_us = (uint64_t)k * 100000u;
        can_tcu_port_input(&port, &in);
        memset(&out, 0, sizeof(out));
        out.mode = k < 15 ? (uint8_t)ADCS_MODE_DETUMBLE : (uint8_t)ADCS_MODE_SAFE;
        out.valid = 1u;
        out.coil_enable = 1u;
        out.wheel_enable = k != 12; /* one cycle with wheels unpowered */
        out.pwm_duty[0] = 0.3f;
        out.pwm_duty[1] = -0.2f;
        out.pwm_duty[2] = 0.1f;
        out.coil_on_time_s = 0.08f;
        out.wheel_voltage[0] = 1.0f;
        out.wheel_voltage[1] = -2.0f;
        out.wheel_voltage[2] = 3.0f;
        can_tcu_port_output(&port, &out);
        pump(lcm);
        tcu_model_coil_duty(&model, t + 0.01, d);
        tcu_model_wheel_voltage(&model, t + 0.01, v);
        if (k == 12) {
            ck_assert(v[0] == 0.0 && v[1] == 0.0);
            ck_near(d[0], 0.3, 2.5e-4);
        }
        if (k == 10) {
            ck_assert(in.valid & ADCS_IN_TCU);
            ck_assert(in.valid & ADCS_IN_WHEELS);
            ck_near(in.coil_current.v[0], 0.075, 1e-4);
            ck_near(in.coil_current.v[1], -0.05, 1e-4);
            ck_near(in.wheel_speed.v[0], 12.5, 0.03);
            ck_near(d[0], 0.3, 2.5e-4);
            ck_near(d[1], -0.2, 2.5e-4);
            ck_near(d[2], 0.1, 2.5e-4);
            ck_near(v[1], -2.0, 1e-3);
        }
    }
    /* SAFE mode from cycle 15 on: everything off at the unit */
    ck_assert(d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0);
    ck_assert(v[0] == 0.0 && v[2] == 0.0);
    ck_assert_uint_eq(ep.rx_bad, 0u);
    ck_assert_uint_eq(ep.rx_frames, 20u * 4u);       /* sync, coil, wheel, heartbeat */
    ck_assert_uint_eq(port.tcu.s.cnt.rx_bad_id, 0u);     /* own frames filtered */
    ck_assert_uint_eq(port.tcu.s.cnt.rx_bad_crc + port.tcu.s.cnt.rx_repeated + port.tcu.s.cnt.rx_stale, 0u);
    ck_assert_uint_eq(port.tcu.cnt.send_errors, 0u);
    tcu_lcm_detach(&ep);
    can_tcu_port_close(&port);
    lcm_destroy(lcm);
}
END_TEST

START_TEST(test_bad_lcm_frames_counted)
{
    lcm_t *lcm = lcm_create("memq://");
    char err[128];
    CanBackend *be = can_lcm_attach(lcm, "CAN_TCU", 0, err, sizeof(err));
    ck_assert_ptr_nonnull(be);
    be->run_id = 42;
    adcs_can_frame_t m;
    memset(&m, 0, sizeof(m));
    m.run_id = 42;
    m.sender = ADCS_CAN_FRAME_T_SENDER_TCU;
    m.id = 0x201;
    m.dlc = 9; /* not classic CAN */
    adcs_can_frame_t_publish(lcm, "CAN_TCU", &m);
    m.dlc = 8;
    m.id = 0x900; /* 12 bits without the extended flag */
    adcs_can_frame_t_publish(lcm, "CAN_TCU", &m);
    m.id = 0x201;
    m.sender = ADCS_CAN_FRAME_T_SENDER_ADCS; /* own sender: dropped silently */
    adcs_can_frame_t_publish(lcm, "CAN_TCU", &m);
    m.sender = ADCS_CAN_FRAME_T_SENDER_TCU;
    m.run_id = 41; /* a well-formed frame of another run (or forged) */
    adcs_can_frame_t_publish(lcm, "CAN_TCU", &m);
    lcm_publish(lcm, "CAN_TCU", "garbage", 7); /* undecodable */
    m.run_id = 42;
    m.id = 0x202; /* the run's own: delivered */
    adcs_can_frame_t_publish(lcm, "CAN_TCU", &m);
    pump(lcm);
    CanFrame f;
    ck_assert_int_eq(be->recv(be, &f), CAN_BE_FRAME);
    ck_assert_uint_eq(f.id, 0x202u);
    ck_assert_int_eq(be->recv(be, &f), CAN_BE_NONE);
    ck_assert_uint_eq(be->rx_foreign, 1u);
    ck_assert_uint_eq(be->rx_undecodable, 1u);
    ck_assert_uint_eq(be->rx_errors, 4u); /* two malformed, the foreign, the undecodable */
    ck_assert_ptr_null(can_lcm_attach(NULL, "CAN_TCU", 0, err, sizeof(err)));
    be->close(be);
    lcm_destroy(lcm);
}
END_TEST

/* The plant's TCU endpoint: a frame of another run (or forged) never reaches the model, nor
 * does an undecodable one; both are counted; the run's own is handled. */
START_TEST(test_tcu_lcm_rejects_another_run)
{
    lcm_t *lcm = lcm_create("memq://");
    TcuModelParams mp;
    tcu_model_params_default(&mp);
    static TcuModel model;
    tcu_model_init(&model, &mp, 0.0);
    TcuLcm ep;
    ck_assert_int_eq(tcu_lcm_attach(&ep, lcm, "CAN_TCU", &model), 0);
    ep.run_id = 7;
    adcs_can_frame_t m;
    memset(&m, 0, sizeof(m));
    m.sender = ADCS_CAN_FRAME_T_SENDER_ADCS;
    m.id = 0x201;
    m.dlc = 8;
    m.run_id = 8;
    adcs_can_frame_t_publish(lcm, "CAN_TCU", &m);
    lcm_publish(lcm, "CAN_TCU", "garbage", 7);
    pump(lcm);
    ck_assert_uint_eq(ep.rx_foreign, 1u);
    ck_assert_uint_eq(ep.rx_undecodable, 1u);
    ck_assert_uint_eq(ep.rx_frames, 0u);
    m.run_id = 7;
    adcs_can_frame_t_publish(lcm, "CAN_TCU", &m);
    pump(lcm);
    ck_assert_uint_eq(ep.rx_frames, 1u);
    ck_assert_uint_eq(ep.rx_foreign, 1u);
    tcu_lcm_detach(&ep);
    lcm_destroy(lcm);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("tcu_lcm");
    TCase *tc = tcase_create("memq");
    tcase_add_test(tc, test_memq_round_trip);
    tcase_add_test(tc, test_tcu_lcm_rejects_another_run);
    tcase_add_test(tc, test_bad_lcm_frames_counted);
    suite_add_tcase(s, tc);
    return s;
}
