/* Check suite for firmware/proto codec + E2E against cantools golden vectors
 * (tests/golden/can_vectors.json -> golden_can.h) and the published CRC check value. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "golden_can.h"
#include "proto/tcu_e2e.h"
#include "proto/tcu_proto.h"
#include "test_util.h"

static CanFrame frame_of(const GoldenCanVector *v)
{
    CanFrame f;
    memset(&f, 0, sizeof(f));
    f.id = v->id;
    f.dlc = 8u;
    memcpy(f.data, v->data, 8u);
    return f;
}

static float g(const GoldenCanVector *v, int i)
{
    return (float)v->signals[i];
}

/* Packs the vector's physical values with the firmware codec (signals in DBC order). */
static AdcsStatus pack_vec(const GoldenCanVector *v, CanFrame *f)
{
    const char *m = v->message;
    uint8_t c = v->counter;
    if (strcmp(m, "ADCS_Sync") == 0) {
        TcuSyncMsg x = {(uint16_t)v->signals[0], g(v, 1), g(v, 2)};
        return tcu_pack_sync(&x, c, f);
    }
    if (strcmp(m, "TCU_CoilCmd") == 0) {
        TcuCoilCmdMsg x = {{g(v, 3), g(v, 4), g(v, 5)},
                           {v->signals[0] > 0.5, v->signals[1] > 0.5, v->signals[2] > 0.5},
                           g(v, 6)};
        return tcu_pack_coil_cmd(&x, c, f);
    }
    if (strcmp(m, "TCU_Control") == 0) {
        TcuControlMsg x = {(uint8_t)v->signals[0], (uint8_t)v->signals[1]};
        return tcu_pack_control(&x, c, f);
    }
    if (strcmp(m, "WHL_VoltageCmd") == 0) {
        TcuWheelCmdMsg x = {{g(v, 3), g(v, 4), g(v, 5)},
                            {v->signals[0] > 0.5, v->signals[1] > 0.5, v->signals[2] > 0.5}};
        return tcu_pack_wheel_cmd(&x, c, f);
    }
    if (strcmp(m, "ADCS_Heartbeat") == 0) {
        TcuAdcsHeartbeatMsg x = {(uint8_t)v->signals[0], (uint16_t)v->signals[1], g(v, 2)};
        return tcu_pack_adcs_heartbeat(&x, c, f);
    }
    if (strcmp(m, "TCU_CoilCurrent") == 0) {
        TcuCoilCurrentMsg x = {{g(v, 0), g(v, 1), g(v, 2)}};
        return tcu_pack_coil_current(&x, c, f);
    }
    if (strcmp(m, "TCU_Status") == 0) {
        TcuStatusMsg x = {(uint8_t)v->signals[0], (uint8_t)v->signals[1],
                          {v->signals[2] > 0.5, v->signals[3] > 0.5, v->signals[4] > 0.5},
                          v->signals[5] > 0.5, (uint16_t)v->signals[6], (uint8_t)v->signals[7],
                          (uint8_t)v->signals[8], g(v, 9)};
        return tcu_pack_status(&x, c, f);
    }
    if (strcmp(m, "TCU_Thermal") == 0) {
        TcuThermalMsg x = {{g(v, 0), g(v, 1), g(v, 2)}, g(v, 3)};
        return tcu_pack_thermal(&x, c, f);
    }
    if (strcmp(m, "WHL_Speed") == 0) {
        TcuWheelSpeedMsg x = {{g(v, 0), g(v, 1), g(v, 2)}};
        return tcu_pack_wheel_speed(&x, c, f);
    }
    if (strcmp(m, "TCU_Heartbeat") == 0) {
        TcuHeartbeatMsg x = {(uint8_t)v->signals[0], (uint8_t)v->signals[1],
                             (uint8_t)v->signals[2], g(v, 3)};
        return tcu_pack_tcu_heartbeat(&x, c, f);
    }
    return ADCS_E_PARAM;
}

/* Unpacks with the firmware codec into physical values in DBC order. */
static TcuFrameCheck unpack_vec(const GoldenCanVector *v, const CanFrame *f, double *o,
                                uint8_t *ctr)
{
    const char *m = v->message;
    TcuFrameCheck r;
    if (strcmp(m, "ADCS_Sync") == 0) {
        TcuSyncMsg x;
        r = tcu_unpack_sync(f, &x, ctr);
        o[0] = x.seq; o[1] = x.meas_win_delay_s; o[2] = x.meas_win_len_s;
    } else if (strcmp(m, "TCU_CoilCmd") == 0) {
        TcuCoilCmdMsg x;
        r = tcu_unpack_coil_cmd(f, &x, ctr);
        for (int k = 0; k < 3; k++) {
            o[k] = x.enable[k];
            o[3 + k] = x.duty[k];
        }
        o[6] = x.on_time_s;
    } else if (strcmp(m, "TCU_Control") == 0) {
        TcuControlMsg x;
        r = tcu_unpack_control(f, &x, ctr);
        o[0] = x.command; o[1] = x.key;
    } else if (strcmp(m, "WHL_VoltageCmd") == 0) {
        TcuWheelCmdMsg x;
        r = tcu_unpack_wheel_cmd(f, &x, ctr);
        for (int k = 0; k < 3; k++) {
            o[k] = x.enable[k];
            o[3 + k] = x.voltage_V[k];
        }
    } else if (strcmp(m, "ADCS_Heartbeat") == 0) {
        TcuAdcsHeartbeatMsg x;
        r = tcu_unpack_adcs_heartbeat(f, &x, ctr);
        o[0] = x.mode; o[1] = x.link_faults; o[2] = x.uptime_s;
    } else if (strcmp(m, "TCU_CoilCurrent") == 0) {
        TcuCoilCurrentMsg x;
        r = tcu_unpack_coil_current(f, &x, ctr);
        for (int k = 0; k < 3; k++) o[k] = x.current_A[k];
    } else if (strcmp(m, "TCU_Status") == 0) {
        TcuStatusMsg x;
        r = tcu_unpack_status(f, &x, ctr);
        o[0] = x.ack_counter; o[1] = x.state;
        for (int k = 0; k < 3; k++) o[2 + k] = x.coil_active[k];
        o[5] = x.self_test_pass; o[6] = x.faults; o[7] = x.cmd_accepted;
        o[8] = x.cmd_rejected; o[9] = x.remain_on_time_s;
    } else if (strcmp(m, "TCU_Thermal") == 0) {
        TcuThermalMsg x;
        r = tcu_unpack_thermal(f, &x, ctr);
        for (int k = 0; k < 3; k++) o[k] = x.temp_C[k];
        o[3] = x.supply_V;
    } else if (strcmp(m, "WHL_Speed") == 0) {
        TcuWheelSpeedMsg x;
        r = tcu_unpack_wheel_speed(f, &x, ctr);
        for (int k = 0; k < 3; k++) o[k] = x.speed_rad_s[k];
    } else {
        TcuHeartbeatMsg x;
        r = tcu_unpack_tcu_heartbeat(f, &x, ctr);
        o[0] = x.state; o[1] = x.boot_count; o[2] = x.fw_version; o[3] = x.uptime_s;
    }
    return r;
}

START_TEST(test_crc8_check_value)
{
    /* Published check value of CRC-8/SAE-J1850 over ASCII "123456789". */
    const uint8_t s[9] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};
    ck_assert_uint_eq(tcu_crc8(s, 9u), 0x4Bu);
    ck_assert_uint_eq(GOLDEN_CAN_CRC_CHECK, 0x4Bu);
}
END_TEST

START_TEST(test_golden_pack_bytes)
{
    const GoldenCanVector *v = &golden_can[_i];
    CanFrame f;
    AdcsStatus st = pack_vec(v, &f);
    ck_assert_msg(st == ADCS_OK, "%s/%s: status %d", v->message, v->label, st);
    ck_assert_uint_eq(f.id, v->id);
    ck_assert_uint_eq(f.dlc, 8u);
    for (int b = 0; b < 8; b++) {
        ck_assert_msg(f.data[b] == v->data[b], "%s/%s byte %d: 0x%02X, cantools 0x%02X",
                      v->message, v->label, b, f.data[b], v->data[b]);
    }
}
END_TEST

START_TEST(test_golden_unpack_values)
{
    const GoldenCanVector *v = &golden_can[_i];
    CanFrame f = frame_of(v);
    double o[GOLDEN_CAN_MAXSIG] = {0};
    uint8_t ctr = 99u;
    ck_assert_int_eq(unpack_vec(v, &f, o, &ctr), TCU_FRAME_OK);
    ck_assert_uint_eq(ctr, v->counter);
    for (int i = 0; i < v->nsig; i++) {
        /* float firmware vs cantools' double decode: relative float precision */
        ck_near(o[i], v->decoded[i], 1e-6 * (1.0 + fabs(v->decoded[i])));
    }
}
END_TEST

START_TEST(test_golden_every_bit_flip_is_caught)
{
    const GoldenCanVector *v = &golden_can[_i];
    for (int bitn = 0; bitn < 64; bitn++) {
        CanFrame f = frame_of(v);
        f.data[bitn / 8] = (uint8_t)(f.data[bitn / 8] ^ (1u << (bitn % 8)));
        double o[GOLDEN_CAN_MAXSIG];
        uint8_t ctr;
        /* CRC-8 detects every single-bit error. */
        ck_assert_int_eq(unpack_vec(v, &f, o, &ctr), TCU_FRAME_BAD_CRC);
        ck_assert_uint_eq(ctr, 0u);
    }
}
END_TEST

START_TEST(test_masquerade_other_id_fails_crc)
{
    /* A TCU_CoilCurrent payload re-sent under the WHL_Speed identifier (same layout). */
    for (int i = 0; i < GOLDEN_CAN_N; i++) {
        if (strcmp(golden_can[i].message, "TCU_CoilCurrent") != 0) continue;
        CanFrame f = frame_of(&golden_can[i]);
        f.id = TCU_ID_WHL_SPEED;
        TcuWheelSpeedMsg w;
        uint8_t c;
        ck_assert_int_eq(tcu_unpack_wheel_speed(&f, &w, &c), TCU_FRAME_BAD_CRC);
        ck_assert(w.speed_rad_s[0] == 0.0f && w.speed_rad_s[1] == 0.0f);
    }
}
END_TEST

START_TEST(test_bad_dlc_flags_id)
{
    TcuCoilCurrentMsg m = {{0.1f, -0.2f, 0.3f}};
    CanFrame f;
    ck_assert_int_eq(tcu_pack_coil_current(&m, 5u, &f), ADCS_OK);
    TcuCoilCurrentMsg o;
    uint8_t c;
    for (uint8_t dlc = 0; dlc <= 15u; dlc++) {
        CanFrame g2 = f;
        g2.dlc = dlc;
        ck_assert_int_eq(tcu_unpack_coil_current(&g2, &o, &c), dlc == 8u ? TCU_FRAME_OK
                                                                         : TCU_FRAME_BAD_DLC);
    }
    CanFrame e = f;
    e.flags = CAN_FLAG_EXT;
    ck_assert_int_eq(tcu_unpack_coil_current(&e, &o, &c), TCU_FRAME_BAD_FLAGS);
    e.flags = CAN_FLAG_RTR;
    ck_assert_int_eq(tcu_unpack_coil_current(&e, &o, &c), TCU_FRAME_BAD_FLAGS);
    CanFrame w = f;
    w.id = 0x201u;
    ck_assert_int_eq(tcu_unpack_coil_current(&w, &o, &c), TCU_FRAME_BAD_ID);
    uint16_t did;
    ck_assert(!tcu_data_id(0x7FFu, &did));
    ck_assert(tcu_data_id(TCU_ID_STATUS, &did) && did == TCU_DID_STATUS);
}
END_TEST

START_TEST(test_pack_nan_and_saturation)
{
    TcuCoilCmdMsg m = {{NAN, 2.0f, -0.25f}, {true, true, true}, 0.05f};
    CanFrame f;
    ck_assert_int_eq(tcu_pack_coil_cmd(&m, 1u, &f), ADCS_E_NONFINITE);
    TcuCoilCmdMsg o;
    uint8_t c;
    ck_assert_int_eq(tcu_unpack_coil_cmd(&f, &o, &c), TCU_FRAME_OK);
    ck_assert(!o.enable[0]);          /* NaN coil disabled ... */
    ck_near(o.duty[0], 0.0, 0.0);     /* ... at zero duty */
    ck_near(o.duty[1], 1.0, 1e-6);    /* saturated at the DBC limit */
    ck_near(o.duty[2], -0.25, 1e-6);
    TcuCoilCmdMsg r = {{0.5f, 0.0f, 0.0f}, {true, false, false}, 9.0f};
    ck_assert_int_eq(tcu_pack_coil_cmd(&r, 1u, &f), ADCS_E_RANGE);
    ck_assert_int_eq(tcu_unpack_coil_cmd(&f, &o, &c), TCU_FRAME_OK);
    ck_near(o.on_time_s, 4.095, 1e-6);
    /* Rounding to nearest, both signs (0.3 LSB off the grid). */
    TcuCoilCmdMsg q = {{0.00065f, -0.00065f, 0.00035f}, {true, true, true}, 0.0f};
    ck_assert_int_eq(tcu_pack_coil_cmd(&q, 1u, &f), ADCS_OK);
    ck_assert_int_eq(tcu_unpack_coil_cmd(&f, &o, &c), TCU_FRAME_OK);
    ck_near(o.duty[0], 0.0005, 1e-7);
    ck_near(o.duty[1], -0.0005, 1e-7);
    ck_near(o.duty[2], 0.0005, 1e-7);
}
END_TEST

START_TEST(test_unpack_out_of_dbc_range_rejected)
{
    /* Raw duty 2047 (= 1.0235) fits the 12 bits but is outside [-1, 1]. */
    CanFrame f;
    memset(&f, 0, sizeof(f));
    f.id = TCU_ID_COIL_CMD;
    f.dlc = 8u;
    f.data[2] = 0xFFu;
    f.data[3] = 0x07u;
    tcu_e2e_protect(TCU_DID_COIL_CMD, 4u, f.data);
    TcuCoilCmdMsg o;
    uint8_t c;
    ck_assert_int_eq(tcu_unpack_coil_cmd(&f, &o, &c), TCU_FRAME_BAD_RANGE);
    ck_assert(!o.enable[0] && !o.enable[1] && !o.enable[2]);
    /* Status state 9 is not a TCU state. */
    memset(f.data, 0, 8u);
    f.id = TCU_ID_STATUS;
    f.data[2] = 0x09u;
    tcu_e2e_protect(TCU_DID_STATUS, 4u, f.data);
    TcuStatusMsg s;
    ck_assert_int_eq(tcu_unpack_status(&f, &s, &c), TCU_FRAME_BAD_RANGE);
}
END_TEST

START_TEST(test_counter_classes)
{
    ck_assert_int_eq(tcu_e2e_counter_check(5u, 5u, 3u), TCU_CTR_REPEATED);
    ck_assert_int_eq(tcu_e2e_counter_check(5u, 6u, 3u), TCU_CTR_OK);
    ck_assert_int_eq(tcu_e2e_counter_check(5u, 8u, 3u), TCU_CTR_OK);
    ck_assert_int_eq(tcu_e2e_counter_check(5u, 9u, 3u), TCU_CTR_STALE);
    ck_assert_int_eq(tcu_e2e_counter_check(5u, 4u, 3u), TCU_CTR_STALE);
    ck_assert_int_eq(tcu_e2e_counter_check(15u, 0u, 1u), TCU_CTR_OK); /* wraps */
    ck_assert_int_eq(tcu_e2e_counter_check(15u, 1u, 1u), TCU_CTR_STALE);
}
END_TEST

START_TEST(test_ids_match_golden)
{
    /* Pins the #defines to the DBC (through cantools' view of it). */
    for (int i = 0; i < GOLDEN_CAN_N; i++) {
        uint16_t did = 0;
        ck_assert_msg(tcu_data_id(golden_can[i].id, &did), "id 0x%X unknown", golden_can[i].id);
        ck_assert_uint_eq(did, golden_can[i].data_id);
    }
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("proto");
    TCase *tc = tcase_create("codec");
    tcase_add_test(tc, test_crc8_check_value);
    tcase_add_loop_test(tc, test_golden_pack_bytes, 0, GOLDEN_CAN_N);
    tcase_add_loop_test(tc, test_golden_unpack_values, 0, GOLDEN_CAN_N);
    tcase_add_loop_test(tc, test_golden_every_bit_flip_is_caught, 0, GOLDEN_CAN_N);
    tcase_add_test(tc, test_masquerade_other_id_fails_crc);
    tcase_add_test(tc, test_bad_dlc_flags_id);
    tcase_add_test(tc, test_pack_nan_and_saturation);
    tcase_add_test(tc, test_unpack_out_of_dbc_range_rejected);
    tcase_add_test(tc, test_counter_classes);
    tcase_add_test(tc, test_ids_match_golden);
    suite_add_tcase(s, tc);
    return s;
}
