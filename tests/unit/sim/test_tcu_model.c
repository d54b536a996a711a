/* Check suite for sim/tcu (the torquer control unit model).  Frames come from the cantools
 * golden vectors and from the firmware codec/link manager, which are separate
 * implementations of tcu.dbc: agreement is the check. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "golden_can.h"
#include "proto/tcu_e2e.h"
#include "proto/tcu_link.h"
#include "tcu/tcu_sim_dbc.h"
#include "plant/plant.h"
#include "plant/plant_config.h"
#include "tcu/tcu_model.h"
#include "tcu/tcu_plant.h"
#include "test_util.h"

static TcuModelParams P;
static TcuModel M;

static void setup(void)
{
    tcu_model_params_default(&P);
    memset(&M, 0, sizeof(M));
    tcu_model_init(&M, &P, 0.0);
}

static TcuSimFrame to_sim(const CanFrame *f)
{
    TcuSimFrame s;
    s.id = f->id;
    s.dlc = f->dlc;
    s.flags = f->flags;
    memcpy(s.data, f->data, 8u);
    return s;
}

static CanFrame to_fw(const TcuSimFrame *s)
{
    CanFrame f;
    f.id = s->id;
    f.dlc = s->dlc;
    f.flags = s->flags;
    memcpy(f.data, s->data, 8u);
    return f;
}

static TcuSimFrame coil(float dx, float dy, float dz, float on, uint8_t ctr)
{
    TcuCoilCmdMsg c = {{dx, dy, dz}, {true, true, true}, on};
    CanFrame f;
    ck_assert_int_eq(tcu_pack_coil_cmd(&c, ctr, &f), ADCS_OK);
    return to_sim(&f);
}

static const TcuModelMeas MEAS = {{0.1, -0.05, 0.2}, {21.5, 22.0, -3.4}, 28.0, {100.0, -50.5, 0.0}};

START_TEST(test_golden_coil_frames_accepted)
{
    int n = 0;
    for (int i = 0; i < GOLDEN_CAN_N; i++) {
        const GoldenCanVector *v = &golden_can[i];
        if (strcmp(v->message, "TCU_CoilCmd") != 0) continue;
        TcuSimFrame f = {v->id, 8u, 0u, {0}};
        memcpy(f.data, v->data, 8u);
        memset(&M, 0, sizeof(M));
        tcu_model_init(&M, &P, 0.0);
        ck_assert_int_eq(tcu_model_rx(&M, &f, 1.0), TCU_SIM_OK);
        for (int k = 0; k < 3; k++) {
            ck_near(M.duty[k], v->decoded[3 + k], 1e-12);
            ck_assert_int_eq(M.enable[k], v->decoded[k] > 0.5);
        }
        ck_near(M.t_off_s - 1.0, v->decoded[6], 1e-12);
        n++;
    }
    ck_assert_int_eq(n, 8);
}
END_TEST

START_TEST(test_on_time_and_command_timeout_stop)
{
    TcuSimFrame f = coil(0.5f, -0.25f, 1.0f, 0.05f, 0u);
    ck_assert_int_eq(tcu_model_rx(&M, &f, 1.0), TCU_SIM_OK);
    double d[3];
    tcu_model_coil_duty(&M, 1.02, d);
    ck_near(d[0], 0.5, 1e-12);
    ck_near(d[1], -0.25, 1e-12);
    ck_near(d[2], 1.0, 1e-12);
    tcu_model_coil_duty(&M, 1.0501, d); /* OnTime ran out */
    ck_assert(d[0] == 0.0 && d[1] == 0.0 && d[2] == 0.0);
    /* a long on-time is cut by the command timeout when commands stop */
    TcuSimFrame g = coil(0.5f, 0.5f, 0.5f, 4.0f, 1u);
    ck_assert_int_eq(tcu_model_rx(&M, &g, 2.0), TCU_SIM_OK);
    tcu_model_coil_duty(&M, 2.29, d);
    ck_near(d[0], 0.5, 1e-12);
    tcu_model_coil_duty(&M, 2.31, d);
    ck_assert(d[0] == 0.0);
    ck_assert(tcu_model_faults(&M, 2.31) & TCU_FAULT_CMD_TIMEOUT);
    /* nothing before the first command */
    setup();
    tcu_model_coil_duty(&M, 0.0, d);
    ck_assert(d[0] == 0.0);
}
END_TEST

START_TEST(test_measurement_window)
{
    TcuSyncMsg s = {7u, 0.08f, 0.02f};
    CanFrame sf;
    ck_assert_int_eq(tcu_pack_sync(&s, 0u, &sf), ADCS_OK);
    TcuSimFrame ss = to_sim(&sf);
    ck_assert_int_eq(tcu_model_rx(&M, &ss, 1.0), TCU_SIM_OK);
    TcuSimFrame f = coil(0.5f, 0.5f, 0.5f, 0.2f, 0u);
    ck_assert_int_eq(tcu_model_rx(&M, &f, 1.0), TCU_SIM_OK);
    double d[3];
    tcu_model_coil_duty(&M, 1.07, d);
    ck_near(d[0], 0.5, 1e-12);
    tcu_model_coil_duty(&M, 1.09, d);
    ck_assert(d[0] == 0.0 && d[2] == 0.0); /* magnetometer window */
    tcu_model_coil_duty(&M, 1.101, d);
    ck_near(d[0], 0.5, 1e-12);
}
END_TEST

START_TEST(test_bad_frames_rejected)
{
    TcuSimFrame f = coil(0.5f, 0.5f, 0.5f, 0.05f, 0u);
    TcuSimFrame bad = f;
    bad.data[3] ^= 0x01u;
    ck_assert_int_eq(tcu_model_rx(&M, &bad, 1.0), TCU_SIM_BAD_CRC);
    bad = f;
    bad.dlc = 7u;
    ck_assert_int_eq(tcu_model_rx(&M, &bad, 1.0), TCU_SIM_BAD_DLC);
    bad = f;
    bad.flags = 1u;
    ck_assert_int_eq(tcu_model_rx(&M, &bad, 1.0), TCU_SIM_BAD_FLAGS);
    bad = f;
    bad.id = 0x555u;
    ck_assert_int_eq(tcu_model_rx(&M, &bad, 1.0), TCU_SIM_BAD_ID);
    double d[3];
    tcu_model_coil_duty(&M, 1.01, d);
    ck_assert(d[0] == 0.0); /* nothing accepted */
    ck_assert_int_eq(tcu_model_rx(&M, &f, 1.0), TCU_SIM_OK);
    ck_assert_int_eq(tcu_model_rx(&M, &f, 1.01), TCU_SIM_REPEATED);
    TcuSimFrame j = coil(0.9f, 0.9f, 0.9f, 0.05f, 9u);
    ck_assert_int_eq(tcu_model_rx(&M, &j, 1.02), TCU_SIM_STALE);
    ck_near(M.duty[0], 0.5, 1e-12); /* stale command not applied */
    ck_assert_uint_eq(M.cmd_accepted, 1u);
    ck_assert_uint_eq(M.cmd_rejected, 5u);
    /* the status the firmware decodes reports the E2E error and the counts */
    TcuSimFrame out[8];
    size_t n = tcu_model_step(&M, 1.02, &MEAS, out, 8u);
    ck_assert_uint_ge(n, 2u);
    CanFrame st = to_fw(&out[1]);
    TcuStatusMsg sm;
    uint8_t c;
    ck_assert_int_eq(tcu_unpack_status(&st, &sm, &c), TCU_FRAME_OK);
    ck_assert(sm.faults & TCU_FAULT_CMD_E2E);
    ck_assert_uint_eq(sm.cmd_rejected, 5u);
    ck_assert_uint_eq(sm.ack_counter, 0u);
}
END_TEST

/* A frame with one signal's raw value just outside its tcu.dbc range and a valid CRC and
 * counter (the values written out from the DBC by hand: duty [-1, 1] at 0.0005 -> raw 2000,
 * voltage [-30, 30] at 0.001 -> raw 30000, Ctl_Command [0, 3], AHb_Mode [0, 4]); the other
 * signals of these messages fill their bits exactly, so they cannot leave their ranges. */
static TcuSimFrame sealed(uint32_t id, const uint8_t d[8], uint8_t ctr)
{
    TcuSimFrame f;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.dlc = 8u;
    memcpy(f.data, d, 8u);
    uint16_t did = 0;
    ck_assert(tcu_data_id(id, &did));
    tcu_e2e_protect(did, ctr, f.data);
    return f;
}

START_TEST(test_every_out_of_range_field_refused)
{
    struct { const char *what; uint32_t id; int field; int32_t raw; } cases[] = {
        {"Coil_DutyX", TCU_SIM_DBC_TCU_COIL_CMD_FRAME_ID, 0, 2001},
        {"Coil_DutyY", TCU_SIM_DBC_TCU_COIL_CMD_FRAME_ID, 1, -2001},
        {"Coil_DutyZ", TCU_SIM_DBC_TCU_COIL_CMD_FRAME_ID, 2, 2047},
        {"Whl_VoltX", TCU_SIM_DBC_WHL_VOLTAGE_CMD_FRAME_ID, 0, 30001},
        {"Whl_VoltY", TCU_SIM_DBC_WHL_VOLTAGE_CMD_FRAME_ID, 1, -30001},
        {"Whl_VoltZ", TCU_SIM_DBC_WHL_VOLTAGE_CMD_FRAME_ID, 2, 32767},
        {"Ctl_Command", TCU_SIM_DBC_TCU_CONTROL_FRAME_ID, 0, 4},
        {"AHb_Mode", TCU_SIM_DBC_ADCS_HEARTBEAT_FRAME_ID, 0, 5},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        memset(&M, 0, sizeof M);
        tcu_model_init(&M, &P, 0.0);
        uint8_t d[8] = {0};
        if (cases[i].id == TCU_SIM_DBC_TCU_COIL_CMD_FRAME_ID) {
            struct tcu_sim_dbc_tcu_coil_cmd_t c;
            memset(&c, 0, sizeof c);
            c.coil_enable_x = c.coil_enable_y = c.coil_enable_z = 1u;
            c.coil_on_time = 50u;
            int16_t *duty[3] = {&c.coil_duty_x, &c.coil_duty_y, &c.coil_duty_z};
            *duty[cases[i].field] = (int16_t)cases[i].raw;
            tcu_sim_dbc_tcu_coil_cmd_pack(d, &c, 8u);
        } else if (cases[i].id == TCU_SIM_DBC_WHL_VOLTAGE_CMD_FRAME_ID) {
            struct tcu_sim_dbc_whl_voltage_cmd_t w;
            memset(&w, 0, sizeof w);
            w.whl_enable_x = w.whl_enable_y = w.whl_enable_z = 1u;
            int16_t *v[3] = {&w.whl_volt_x, &w.whl_volt_y, &w.whl_volt_z};
            *v[cases[i].field] = (int16_t)cases[i].raw;
            tcu_sim_dbc_whl_voltage_cmd_pack(d, &w, 8u);
        } else if (cases[i].id == TCU_SIM_DBC_TCU_CONTROL_FRAME_ID) {
            struct tcu_sim_dbc_tcu_control_t c;
            memset(&c, 0, sizeof c);
            c.ctl_command = (uint8_t)cases[i].raw;
            tcu_sim_dbc_tcu_control_pack(d, &c, 8u);
        } else {
            struct tcu_sim_dbc_adcs_heartbeat_t h;
            memset(&h, 0, sizeof h);
            h.a_hb_mode = (uint8_t)cases[i].raw;
            tcu_sim_dbc_adcs_heartbeat_pack(d, &h, 8u);
        }
        TcuSimFrame f = sealed(cases[i].id, d, 1u);
        ck_assert_msg(tcu_model_rx(&M, &f, 1.0) == TCU_SIM_BAD_RANGE, "%s raw %d accepted", cases[i].what,
                      (int)cases[i].raw);
        ck_assert_uint_eq(M.rx_errors[TCU_SIM_BAD_RANGE], 1u);
        ck_assert_uint_eq(M.rx_ok, 0u);
        /* nothing of it reaches the plant: no coil duty, no wheel voltage */
        double duty[3], volt[3];
        tcu_model_coil_duty(&M, 1.01, duty);
        tcu_model_wheel_voltage(&M, 1.01, volt);
        for (int k = 0; k < 3; k++) {
            ck_assert(duty[k] == 0.0 && volt[k] == 0.0);
        }
        /* a refused frame does not move the counter (as hil/tcu_emulator.py): the same
         * counter with in-range values is taken next */
        uint8_t ok[8] = {0};
        memcpy(ok, d, 8u);
        if (cases[i].id == TCU_SIM_DBC_WHL_VOLTAGE_CMD_FRAME_ID) {
            struct tcu_sim_dbc_whl_voltage_cmd_t w;
            memset(&w, 0, sizeof w);
            w.whl_enable_x = 1u;
            w.whl_volt_x = 12000; /* 12 V */
            tcu_sim_dbc_whl_voltage_cmd_pack(ok, &w, 8u);
            TcuSimFrame g = sealed(cases[i].id, ok, 1u);
            ck_assert_int_eq(tcu_model_rx(&M, &g, 1.02), TCU_SIM_OK);
            tcu_model_wheel_voltage(&M, 1.03, volt);
            ck_near(volt[0], 12.0, 1e-9);
        }
    }
    /* the 24 V limit of the drive stays the model's, beyond the DBC's 30 V frame range */
    ck_near(P.wheel_v_max, 24.0, 1e-12);
}
END_TEST

START_TEST(test_telemetry_decoded_by_firmware_codec)
{
    TcuSimFrame out[8];
    size_t n = tcu_model_step(&M, 0.0, &MEAS, out, 8u);
    ck_assert_uint_eq(n, 5u); /* current, status, speed, thermal, heartbeat */
    uint8_t c;
    CanFrame f = to_fw(&out[0]);
    TcuCoilCurrentMsg cur;
    ck_assert_int_eq(tcu_unpack_coil_current(&f, &cur, &c), TCU_FRAME_OK);
    for (int k = 0; k < 3; k++) ck_near(cur.current_A[k], MEAS.coil_current_A[k], 0.5e-4 + 1e-6);
    f = to_fw(&out[2]);
    TcuWheelSpeedMsg sp;
    ck_assert_int_eq(tcu_unpack_wheel_speed(&f, &sp, &c), TCU_FRAME_OK);
    for (int k = 0; k < 3; k++) ck_near(sp.speed_rad_s[k], MEAS.wheel_speed_rad_s[k], 0.025 + 1e-4);
    f = to_fw(&out[3]);
    TcuThermalMsg th;
    ck_assert_int_eq(tcu_unpack_thermal(&f, &th, &c), TCU_FRAME_OK);
    for (int k = 0; k < 3; k++) ck_near(th.temp_C[k], MEAS.coil_temp_C[k], 0.05 + 1e-4);
    ck_near(th.supply_V, 28.0, 0.005 + 1e-4);
    f = to_fw(&out[4]);
    TcuHeartbeatMsg hb;
    ck_assert_int_eq(tcu_unpack_tcu_heartbeat(&f, &hb, &c), TCU_FRAME_OK);
    ck_assert_uint_eq(hb.fw_version, 1u);
    /* rates: 10 Hz fast group, 2 Hz slow group */
    int fast = 0, slow = 0;
    for (int i = 1; i <= 100; i++) { /* 1 s in 10 ms steps */
        n = tcu_model_step(&M, 0.01 * i, &MEAS, out, 8u);
        for (size_t k = 0; k < n; k++) {
            fast += out[k].id == 0x200u;
            slow += out[k].id == 0x202u;
        }
    }
    ck_assert_int_eq(fast, 10);
    ck_assert_int_eq(slow, 2);
}
END_TEST

START_TEST(test_overcurrent_latches_until_clear)
{
    TcuSimFrame f = coil(0.5f, 0.5f, 0.5f, 0.2f, 0u);
    ck_assert_int_eq(tcu_model_rx(&M, &f, 1.0), TCU_SIM_OK);
    TcuModelMeas hot = MEAS;
    hot.coil_current_A[0] = 1.5;
    TcuSimFrame out[8];
    (void)tcu_model_step(&M, 1.0, &hot, out, 8u);
    double d[3];
    tcu_model_coil_duty(&M, 1.01, d);
    ck_assert(d[0] == 0.0);
    ck_near(d[1], 0.5, 1e-12); /* only the faulty coil */
    (void)tcu_model_step(&M, 1.05, &MEAS, out, 8u);
    ck_assert(tcu_model_faults(&M, 1.05) & TCU_FAULT_OVERCURRENT_X); /* latched */
    TcuControlMsg ctl = {TCU_CTL_CLEAR_FAULTS, 0u};
    CanFrame cf;
    ck_assert_int_eq(tcu_pack_control(&ctl, 0u, &cf), ADCS_OK);
    TcuSimFrame cs = to_sim(&cf);
    ck_assert_int_eq(tcu_model_rx(&M, &cs, 1.06), TCU_SIM_OK);
    ck_assert((tcu_model_faults(&M, 1.06) & TCU_FAULT_OVERCURRENT_X) == 0u);
    /* reset needs the key */
    TcuControlMsg rst = {TCU_CTL_RESET, 0x00u};
    ck_assert_int_eq(tcu_pack_control(&rst, 1u, &cf), ADCS_OK);
    cs = to_sim(&cf);
    ck_assert_int_eq(tcu_model_rx(&M, &cs, 1.07), TCU_SIM_OK);
    ck_assert_uint_eq(M.resets, 0u);
    rst.key = TCU_CTL_RESET_KEY;
    ck_assert_int_eq(tcu_pack_control(&rst, 2u, &cf), ADCS_OK);
    cs = to_sim(&cf);
    ck_assert_int_eq(tcu_model_rx(&M, &cs, 1.08), TCU_SIM_OK);
    ck_assert_uint_eq(M.boot_count, 1u);
    ck_assert(!M.have_cmd); /* a reset unit has no command */
    /* low supply: coils off while it lasts */
    TcuSimFrame g = coil(0.5f, 0.5f, 0.5f, 0.2f, 0u);
    ck_assert_int_eq(tcu_model_rx(&M, &g, 2.0), TCU_SIM_OK);
    TcuModelMeas low = MEAS;
    low.supply_V = 5.0;
    (void)tcu_model_step(&M, 2.0, &low, out, 8u);
    tcu_model_coil_duty(&M, 2.01, d);
    ck_assert(d[1] == 0.0);
    (void)tcu_model_step(&M, 2.02, &MEAS, out, 8u);
    tcu_model_coil_duty(&M, 2.03, d);
    ck_near(d[1], 0.5, 1e-12);
}
END_TEST

START_TEST(test_wheel_voltage_saturates_and_times_out)
{
    TcuWheelCmdMsg w = {{30.0f, -12.5f, 3.0f}, {true, true, false}};
    CanFrame f;
    ck_assert_int_eq(tcu_pack_wheel_cmd(&w, 0u, &f), ADCS_OK);
    TcuSimFrame s = to_sim(&f);
    ck_assert_int_eq(tcu_model_rx(&M, &s, 1.0), TCU_SIM_OK);
    double v[3];
    tcu_model_wheel_voltage(&M, 1.1, v);
    ck_near(v[0], 24.0, 1e-12);
    ck_near(v[1], -12.5, 1e-9);
    ck_near(v[2], 0.0, 0.0);
    tcu_model_wheel_voltage(&M, 1.31, v);
    ck_assert(v[0] == 0.0 && v[1] == 0.0);
}
END_TEST

START_TEST(test_closed_loop_with_firmware_link)
{
    /* The SIL pattern in one process: link manager <-> frames <-> unit model. */
    TcuLinkParams lp;
    tcu_link_params_default(&lp);
    TcuLinkState ls;
    tcu_link_reset(&ls);
    TcuCoilCmdMsg cmd = {{0.4f, -0.6f, 0.2f}, {true, true, true}, 0.08f};
    int healthy = 0;
    double on_sum = 0.0;
    for (int k = 0; k < 30; k++) {
        double t = 0.1 * k;
        uint64_t t_us = (uint64_t)(k * 100000);
        CanFrame tx[TCU_LINK_MAX_TX];
        size_t n = tcu_link_cycle(&ls, &lp, t_us, &cmd, NULL, 1u, tx, TCU_LINK_MAX_TX);
        for (size_t i = 0; i < n; i++) {
            TcuSimFrame s = to_sim(&tx[i]);
            ck_assert_int_eq(tcu_model_rx(&M, &s, t), TCU_SIM_OK);
        }
        double d[3];
        for (int j = 0; j < 10; j++) { /* plant steps of 10 ms */
            tcu_model_coil_duty(&M, t + 0.01 * j + 0.005, d);
            on_sum += fabs(d[0]) * 0.01;
        }
        TcuModelMeas meas = MEAS;
        for (int c = 0; c < 3; c++) meas.coil_current_A[c] = 0.25 * ls.last_sent.duty[c];
        TcuSimFrame rx[8];
        size_t m = tcu_model_step(&M, t + 0.05, &meas, rx, 8u);
        for (size_t i = 0; i < m; i++) {
            CanFrame f = to_fw(&rx[i]);
            ck_assert_int_eq(tcu_link_rx(&ls, &lp, &f, t_us + 50000u), TCU_FRAME_OK);
        }
        healthy += (ls.faults & (TCU_LINK_F_NOT_ALIVE | TCU_LINK_F_TLM_TIMEOUT |
                                 TCU_LINK_F_UNIT_FAULT)) == 0u;
    }
    ck_assert_int_eq(healthy, 29); /* all but the very first cycle */
    ck_assert_uint_eq(ls.cnt.rx_bad_crc + ls.cnt.rx_repeated + ls.cnt.rx_stale, 0u);
    ck_assert((ls.faults & TCU_LINK_F_NO_ACK) == 0u);
    ck_near(ls.current.current_A[1], 0.25 * -0.6, 1e-4);
    /* 29 cycles actuated for 80 ms at |duty| 0.4 (the window masks the last 20 ms) */
    ck_near(on_sum, 29 * 0.08 * 0.4, 1e-6);
}
END_TEST

START_TEST(test_sil_pattern_with_real_plant)
{
    /* Firmware link -> frames -> TCU model -> plant coils, and plant sensors -> TCU telemetry
     * -> firmware; then the firmware goes silent and the coils must die out by themselves. */
    static PlantConfig pc;
    static Plant plant;
    char err[256];
    plant_config_defaults(&pc);
    ck_assert_msg(plant_init(&plant, &pc, err, (int)sizeof(err)) == 0, "%s", err);
    TcuLinkParams lp;
    tcu_link_params_default(&lp);
    TcuLinkState ls;
    tcu_link_reset(&ls);
    TcuCoilCmdMsg cmd = {{1.0f, 0.0f, 0.0f}, {true, false, false}, 0.08f};
    double m_on = 0.0, m_end = 1.0;
    double cur_err = 0.0;
    int cycles = 0;
    while (plant_time(&plant) < 3.0 - 1e-9) {
        double t = plant_time(&plant);
        uint64_t t_us = (uint64_t)(t * 1e6 + 0.5);
        bool cycle = fmod(t + 1e-9, 0.1) < 0.005;
        bool firmware_alive = t < 1.5;
        if (cycle) {
            PlantSensors s;
            plant_sample_sensors(&plant, &s);
            TcuModelMeas meas;
            tcu_plant_meas(&s, &meas);
            TcuSimFrame rx[8];
            size_t m = tcu_model_step(&M, t, &meas, rx, 8u);
            for (size_t i = 0; i < m; i++) {
                CanFrame f = to_fw(&rx[i]);
                (void)tcu_link_rx(&ls, &lp, &f, t_us);
                if (rx[i].id == 0x200u && firmware_alive && t > 0.25) {
                    cur_err = fmax(cur_err, fabs(ls.current.current_A[0] - s.coil_current[0]));
                }
            }
            if (firmware_alive) {
                CanFrame tx[TCU_LINK_MAX_TX];
                size_t n = tcu_link_cycle(&ls, &lp, t_us, &cmd, NULL, 1u, tx, TCU_LINK_MAX_TX);
                for (size_t i = 0; i < n; i++) {
                    TcuSimFrame sf = to_sim(&tx[i]);
                    ck_assert_int_eq(tcu_model_rx(&M, &sf, t), TCU_SIM_OK);
                }
                cycles++;
            }
        }
        tcu_plant_apply(&M, &plant);
        ck_assert_int_eq(plant_step(&plant), 0);
        PlantTruth tr;
        plant_truth(&plant, &tr);
        if (t > 1.0 && t < 1.5) m_on = fmax(m_on, fabs(tr.dipole_B[0]));
        if (t > 2.9) m_end = fabs(tr.dipole_B[0]);
    }
    ck_assert_int_ge(cycles, 14);
    ck_assert_msg(m_on > 1.0, "coil X dipole while commanded: %g A m^2", m_on);
    ck_assert_msg(m_end < 1e-3 * m_on, "coil X still at %g A m^2 after the firmware stopped", m_end);
    ck_assert_msg(cur_err < 1.0e-4, "telemetry current differs from the plant's by %g A", cur_err);
}
END_TEST

START_TEST(test_params_check)
{
    ck_assert_int_eq(tcu_model_params_check(&P), 0);
    TcuModelParams q = P;
    q.cmd_timeout_s = NAN;
    ck_assert_int_eq(tcu_model_params_check(&q), -1);
    q = P;
    q.undervoltage_V = 40.0;
    ck_assert_int_eq(tcu_model_params_check(&q), -1);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("tcu_model");
    TCase *tc = tcase_create("model");
    tcase_add_checked_fixture(tc, setup, NULL);
    tcase_add_test(tc, test_golden_coil_frames_accepted);
    tcase_add_test(tc, test_on_time_and_command_timeout_stop);
    tcase_add_test(tc, test_measurement_window);
    tcase_add_test(tc, test_bad_frames_rejected);
    tcase_add_test(tc, test_every_out_of_range_field_refused);
    tcase_add_test(tc, test_telemetry_decoded_by_firmware_codec);
    tcase_add_test(tc, test_overcurrent_latches_until_clear);
    tcase_add_test(tc, test_wheel_voltage_saturates_and_times_out);
    tcase_add_test(tc, test_closed_loop_with_firmware_link);
    tcase_add_test(tc, test_sil_pattern_with_real_plant);
    tcase_add_test(tc, test_params_check);
    suite_add_tcase(s, tc);
    return s;
}
