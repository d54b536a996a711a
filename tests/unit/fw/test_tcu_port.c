/* Check suite for firmware/app/adcs_tcu (the portable TCU port) and its use by
 * adcs_app_step_hal, through a fake HAL whose can_send/can_recv are a fake bus with a small
 * TCU behind it.
 *
 * Truth from outside the port: the commands sent are decoded twice -- by the firmware's own
 * tcu_proto unpack and by reading the bits as tcu.dbc lays them out (Intel order, scale per
 * signal) -- and compared with the cycle output within half a DBC step; telemetry frames
 * come from the cantools-encoded golden vectors (build/gen/golden_can.h) and must arrive in
 * the sample as cantools decoded them; the silent-unit timeout is counted in cycles from
 * the link parameter. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "app/adcs_app.h"
#include "app/adcs_tcu.h"
#include "golden_can.h"
#include "proto/tcu_proto.h"
#include "test_util.h"

#define T0_US 1000000u
#define DT_US 100000u /* 10 Hz */

/* DBC scales (tcu.dbc) */
#define DUTY_LSB 0.0005
#define ONTIME_LSB 0.001
#define VOLT_LSB 0.001

/* ---------------------------------------------------------------- the fake bus and TCU */
typedef struct {
    CanFrame rx[400]; /* frames waiting for the firmware */
    size_t   rx_n, rx_i;
    CanFrame tx[16];  /* frames sent in the current cycle */
    size_t   tx_n;
    uint32_t sends, recvs;
    bool     send_fail;
    bool     recv_fail; /* a receive error (not "none waiting") on the next call */
    /* the unit */
    uint8_t  ctr_sts, ctr_cur, ctr_spd, ctr_hb;
    uint8_t  last_coil_ctr;
    TcuCoilCmdMsg last_coil;   /* last coil command received */
    float    speed_rad_s;      /* reported wheel speed, all three */
    /* the rest of the fake HAL */
    uint32_t k;                /* sample number */
    float    spin_rad_s;       /* gyro about z */
    bool     att_ext;          /* external attitude (identity) in the sample */
    AdcsCycleOutput out;
    uint32_t kicks, coil_writes;
} Bench;

static Bench B;
static AdcsApp app;

static AdcsStatus bus_send(void *ctx, const CanFrame *f)
{
    Bench *b = ctx;
    b->sends++;
    if (b->send_fail) {
        return ADCS_E_STATE;
    }
    ck_assert_uint_lt(b->tx_n, sizeof b->tx / sizeof b->tx[0]);
    b->tx[b->tx_n++] = *f;
    if (f->id == TCU_ID_COIL_CMD) {
        ck_assert_int_eq(tcu_unpack_coil_cmd(f, &b->last_coil, &b->last_coil_ctr), TCU_FRAME_OK);
    }
    return ADCS_OK;
}

static AdcsStatus bus_recv(void *ctx, CanFrame *f)
{
    Bench *b = ctx;
    b->recvs++;
    if (b->recv_fail) {
        b->recv_fail = false;
        return ADCS_E_FRAME;
    }
    if (b->rx_i >= b->rx_n) {
        b->rx_i = b->rx_n = 0u;
        return ADCS_E_STATE;
    }
    *f = b->rx[b->rx_i++];
    return ADCS_OK;
}

static void queue(Bench *b, const CanFrame *f)
{
    ck_assert_uint_lt(b->rx_n, sizeof b->rx / sizeof b->rx[0]);
    b->rx[b->rx_n++] = *f;
}

static uint8_t next(uint8_t *c)
{
    uint8_t v = *c;
    *c = (uint8_t)((v + 1u) & 15u);
    return v;
}

/* One period of a healthy unit: status (acknowledging the last coil command), heartbeat,
 * the coil currents a coil of resistance R at supply V draws for the duty last commanded
 * (what the app's actuator check expects), the wheel speeds. */
static void tcu_answer(Bench *b, const AdcsParams *p)
{
    CanFrame f;
    TcuStatusMsg sts;
    memset(&sts, 0, sizeof sts);
    sts.state = TCU_STATE_IDLE;
    sts.self_test_pass = true;
    sts.ack_counter = b->last_coil_ctr;
    ck_assert_int_eq(tcu_pack_status(&sts, next(&b->ctr_sts), &f), ADCS_OK);
    queue(b, &f);
    TcuHeartbeatMsg hb;
    memset(&hb, 0, sizeof hb);
    ck_assert_int_eq(tcu_pack_tcu_heartbeat(&hb, next(&b->ctr_hb), &f), ADCS_OK);
    queue(b, &f);
    const float res[3] = {p->coil_res_x, p->coil_res_y, p->coil_res_z};
    TcuCoilCurrentMsg cur;
    for (int i = 0; i < 3; i++) {
        cur.current_A[i] = b->last_coil.enable[i] ? b->last_coil.duty[i] * p->coil_v_supply / res[i] : 0.0f;
    }
    ck_assert_int_eq(tcu_pack_coil_current(&cur, next(&b->ctr_cur), &f), ADCS_OK);
    queue(b, &f);
    TcuWheelSpeedMsg spd = {{b->speed_rad_s, b->speed_rad_s, b->speed_rad_s}};
    ck_assert_int_eq(tcu_pack_wheel_speed(&spd, next(&b->ctr_spd), &f), ADCS_OK);
    queue(b, &f);
}

/* ---------------------------------------------------------------- the rest of the HAL */
static uint64_t fake_time(void *ctx)
{
    const Bench *b = ctx;
    return T0_US + (uint64_t)b->k * DT_US;
}

/* An inertially fixed field seen from a body spinning about z (as test_app's sample). */
static AdcsStatus fake_read(void *ctx, AdcsSensorInput *in)
{
    Bench *b = ctx;
    memset(in, 0, sizeof *in);
    in->seq = b->k;
    in->t_us = fake_time(ctx);
    double t = b->k * 0.1, w = b->spin_rad_s;
    in->mag_B = v3_make((float)(3e-5 * cos(w * t)), (float)(-3e-5 * sin(w * t)), 1e-5f);
    in->gyro_B = v3_make(0.0f, 0.0f, (float)w);
    in->valid = ADCS_IN_MAG | ADCS_IN_GYRO;
    if (b->att_ext) {
        in->att_q_BO = q_identity();
        in->valid |= ADCS_IN_ATT_EXT;
    }
    b->k++;
    return ADCS_OK;
}

static AdcsStatus fake_coils(void *ctx, const CoilCommand *cmd)
{
    (void)cmd;
    ((Bench *)ctx)->coil_writes++;
    return ADCS_OK;
}

static void fake_kick(void *ctx) { ((Bench *)ctx)->kicks++; }

static AdcsStatus fake_out(void *ctx, const AdcsCycleOutput *out)
{
    ((Bench *)ctx)->out = *out;
    return ADCS_OK;
}

static const AdcsHal k_hal = {&B, fake_time, fake_read, fake_coils, NULL, bus_send, bus_recv, fake_kick, fake_out};

static void setup(void)
{
    memset(&B, 0, sizeof B);
    B.spin_rad_s = 0.035f;
}

/* ---------------------------------------------------------------- independent decoding */
/* Intel (little-endian) signal of len bits from start bit, as tcu.dbc lays it out. */
static int32_t dbc_raw(const CanFrame *f, unsigned start, unsigned len, bool is_signed)
{
    uint64_t v = 0u;
    for (int i = 7; i >= 0; i--) {
        v = (v << 8) | f->data[i];
    }
    uint64_t raw = (v >> start) & ((1ull << len) - 1u);
    if (is_signed && (raw & (1ull << (len - 1u))) != 0u) {
        return (int32_t)((int64_t)raw - (int64_t)(1ull << len));
    }
    return (int32_t)raw;
}

static const CanFrame *find(const Bench *b, uint32_t id)
{
    for (size_t i = 0; i < b->tx_n; i++) {
        if (b->tx[i].id == id) {
            return &b->tx[i];
        }
    }
    return NULL;
}

/* The coil command on the bus is the output's (or all off when expect_off). */
static void check_coil_frame(const Bench *b, const AdcsCycleOutput *out, bool expect_off)
{
    const CanFrame *f = find(b, TCU_ID_COIL_CMD);
    ck_assert_ptr_nonnull(f);
    ck_assert_uint_eq(f->dlc, 8);
    TcuCoilCmdMsg m;
    uint8_t c;
    ck_assert_int_eq(tcu_unpack_coil_cmd(f, &m, &c), TCU_FRAME_OK);
    for (int i = 0; i < 3; i++) {
        double duty = DUTY_LSB * dbc_raw(f, 16u + 12u * (unsigned)i, 12u, true);
        bool en = dbc_raw(f, 12u + (unsigned)i, 1u, false) != 0;
        ck_near(m.duty[i], duty, 1e-6); /* the codec reads the bits as the DBC says */
        ck_assert(m.enable[i] == en);
        if (expect_off) {
            ck_assert(!en);
            ck_near(duty, 0.0, 0.0);
        } else {
            ck_assert(en == (out->coil_enable != 0u));
            ck_near(duty, en ? out->pwm_duty[i] : 0.0, DUTY_LSB / 2 + 1e-6);
        }
    }
    double on = ONTIME_LSB * dbc_raw(f, 52u, 12u, false);
    ck_near(m.on_time_s, on, 1e-6);
    ck_near(on, expect_off || out->coil_enable == 0u ? 0.0 : out->coil_on_time_s, ONTIME_LSB / 2 + 1e-6);
}

static void check_wheel_frame(const Bench *b, const AdcsCycleOutput *out, bool expect_off)
{
    const CanFrame *f = find(b, TCU_ID_WHL_VOLTAGE_CMD);
    ck_assert_ptr_nonnull(f);
    TcuWheelCmdMsg m;
    uint8_t c;
    ck_assert_int_eq(tcu_unpack_wheel_cmd(f, &m, &c), TCU_FRAME_OK);
    for (int i = 0; i < 3; i++) {
        double v = VOLT_LSB * dbc_raw(f, 16u + 16u * (unsigned)i, 16u, true);
        bool en = dbc_raw(f, 12u + (unsigned)i, 1u, false) != 0;
        ck_near(m.voltage_V[i], v, 1e-5);
        ck_assert(m.enable[i] == en);
        if (expect_off) {
            ck_assert(!en);
            ck_near(v, 0.0, 0.0);
        } else {
            ck_assert(en == (out->wheel_enable != 0u));
            ck_near(v, out->wheel_voltage[i], VOLT_LSB / 2 + 1e-6);
        }
    }
}

static const GoldenCanVector *golden(const char *message, const char *label)
{
    for (int i = 0; i < GOLDEN_CAN_N; i++) {
        if (strcmp(golden_can[i].message, message) == 0 && strcmp(golden_can[i].label, label) == 0) {
            return &golden_can[i];
        }
    }
    ck_abort_msg("no golden vector %s/%s", message, label);
    return NULL;
}

static CanFrame golden_frame(const GoldenCanVector *g)
{
    CanFrame f;
    memset(&f, 0, sizeof f);
    f.id = g->id;
    f.dlc = 8u;
    memcpy(f.data, g->data, 8);
    return f;
}

/* ---------------------------------------------------------------- the port alone */
START_TEST(test_port_telemetry_in)
{
    AdcsTcu t;
    adcs_tcu_init(&t);
    const GoldenCanVector *gc = golden("TCU_CoilCurrent", "grid0");
    const GoldenCanVector *gs = golden("WHL_Speed", "grid1");
    CanFrame f = golden_frame(gc);
    queue(&B, &f);
    f = golden_frame(gs);
    queue(&B, &f);
    AdcsSensorInput in;
    memset(&in, 0, sizeof in);
    in.t_us = T0_US;
    in.valid = ADCS_IN_MAG;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    ck_assert_uint_eq(t.cnt.rx_frames, 2);
    ck_assert_uint_eq(t.s.cnt.rx_ok, 2);
    ck_assert(in.valid & ADCS_IN_TCU);
    ck_assert(in.valid & ADCS_IN_WHEELS);
    ck_assert(in.valid & ADCS_IN_MAG); /* other bits untouched */
    for (int i = 0; i < 3; i++) {
        ck_near(in.coil_current.v[i], gc->decoded[i], 1e-6);  /* as cantools decoded it */
        ck_near(in.wheel_speed.v[i], gs->decoded[i], 1e-3);
    }
    /* Tachometers of the sample's own win over the unit's speeds. */
    in.valid = ADCS_IN_WHEELS;
    in.wheel_speed = v3_make(1.0f, 2.0f, 3.0f);
    in.t_us += DT_US;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    ck_near(in.wheel_speed.v[2], 3.0, 0.0);
    ck_assert(in.valid & ADCS_IN_TCU); /* 100 ms old: still fresh */
    /* Past the telemetry timeout: zero and clear. */
    in.valid = 0u;
    in.t_us += t.p.tlm_timeout_us + 1u;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    ck_assert_uint_eq(in.valid & (ADCS_IN_TCU | ADCS_IN_WHEELS), 0);
    ck_near(in.coil_current.v[0], 0.0, 0.0);
    /* A bad frame is rejected by the link and not used. */
    f = golden_frame(gc);
    f.data[3] ^= 0x10u;
    queue(&B, &f);
    in.t_us += DT_US;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    ck_assert_uint_eq(t.s.cnt.rx_bad_crc, 1);
    ck_assert_uint_eq(in.valid & ADCS_IN_TCU, 0);
    /* A receive error ends the drain and is counted; the rest comes next cycle. */
    f = golden_frame(golden("TCU_CoilCurrent", "grid1"));
    queue(&B, &f);
    B.recv_fail = true;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    ck_assert_uint_eq(t.cnt.recv_errors, 1);
    ck_assert_uint_eq(in.valid & ADCS_IN_TCU, 0);
    in.t_us += DT_US;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    ck_assert(in.valid & ADCS_IN_TCU);
    /* A babbling bus: ADCS_TCU_RX_MAX frames per cycle, then the cycle goes on. */
    CanFrame junk;
    memset(&junk, 0, sizeof junk);
    junk.id = 0x555u;
    junk.dlc = 8u;
    for (int i = 0; i < 300; i++) {
        queue(&B, &junk);
    }
    uint32_t before = t.cnt.rx_frames;
    in.t_us += DT_US;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    ck_assert_uint_eq(t.cnt.rx_frames - before, ADCS_TCU_RX_MAX);
    ck_assert_uint_eq(t.cnt.rx_capped, 1);
    in.t_us += DT_US;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    ck_assert_uint_eq(t.cnt.rx_frames - before, 300);
    ck_assert_uint_eq(t.s.cnt.rx_bad_id, 300);
}
END_TEST

static void live_output(AdcsCycleOutput *out)
{
    static const float duty[3] = {0.123456f, -0.654321f, -1.0f};
    static const float volt[3] = {12.3456f, -0.0004f, -30.0f};
    memset(out, 0, sizeof *out);
    out->mode = (uint8_t)ADCS_MODE_STABILIZE;
    out->valid = 1u;
    out->coil_enable = 1u;
    out->wheel_enable = 1u;
    out->coil_on_time_s = 0.0567f;
    for (int k = 0; k < 3; k++) {
        out->pwm_duty[k] = duty[k];
        out->wheel_voltage[k] = volt[k];
    }
}

START_TEST(test_port_commands_out)
{
    AdcsTcu t;
    adcs_tcu_init(&t);
    AdcsParams p;
    adcs_params_default(&p);
    tcu_answer(&B, &p);
    AdcsSensorInput in;
    memset(&in, 0, sizeof in);
    in.t_us = T0_US;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    AdcsCycleOutput out;
    live_output(&out);
    ck_assert_int_eq(adcs_tcu_output(&t, k_hal.can_send, k_hal.ctx, &out), ADCS_OK);
    ck_assert(adcs_tcu_healthy(&t));
    /* sync, coils, wheels, heartbeat, in that order */
    ck_assert_uint_eq(B.tx_n, 4);
    ck_assert_uint_eq(B.tx[0].id, TCU_ID_ADCS_SYNC);
    ck_assert_uint_eq(B.tx[1].id, TCU_ID_COIL_CMD);
    ck_assert_uint_eq(B.tx[2].id, TCU_ID_WHL_VOLTAGE_CMD);
    ck_assert_uint_eq(B.tx[3].id, TCU_ID_ADCS_HEARTBEAT);
    check_coil_frame(&B, &out, false);
    check_wheel_frame(&B, &out, false);
    ck_assert_int_eq(dbc_raw(&B.tx[2], 48u, 16u, true), -30000); /* -30 V: the DBC's end */
    ck_assert_int_eq(dbc_raw(&B.tx[3], 16u, 8u, false), ADCS_MODE_STABILIZE);
    ck_assert_uint_eq(t.cnt.cycles, 1);
    /* SAFE, or an invalid output: the all-off command. */
    const uint8_t modes[2] = {(uint8_t)ADCS_MODE_SAFE, (uint8_t)ADCS_MODE_STABILIZE};
    for (int k = 0; k < 2; k++) {
        live_output(&out);
        out.mode = modes[k];
        out.valid = (uint8_t)(k == 0);
        B.tx_n = 0u;
        tcu_answer(&B, &p);
        in.t_us += DT_US;
        adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
        ck_assert_int_eq(adcs_tcu_output(&t, k_hal.can_send, k_hal.ctx, &out), ADCS_OK);
        check_coil_frame(&B, &out, true);
        check_wheel_frame(&B, &out, true);
    }
    /* Refused frames: each counted, the first refusal returned. */
    B.send_fail = true;
    B.tx_n = 0u;
    in.t_us += DT_US;
    adcs_tcu_input(&t, k_hal.can_recv, k_hal.ctx, &in);
    ck_assert_int_eq(adcs_tcu_output(&t, k_hal.can_send, k_hal.ctx, &out), ADCS_E_STATE);
    ck_assert_uint_eq(t.cnt.send_errors, 4);
}
END_TEST

/* ---------------------------------------------------------------- through adcs_app_step_hal */
static AdcsStatus step(const AdcsParams *p, bool unit_alive)
{
    B.tx_n = 0u;
    if (unit_alive) {
        tcu_answer(&B, p);
    }
    return adcs_app_step_hal(&app, &k_hal);
}

START_TEST(test_step_hal_flies_through_the_tcu)
{
    AdcsParams p;
    adcs_params_default(&p);
    ck_assert_int_eq(adcs_app_init(&app, &p), ADCS_OK);
    uint32_t on_cycles = 0;
    for (int i = 0; i < 130; i++) {
        ck_assert_int_eq(step(&p, true), ADCS_OK);
        ck_assert_uint_eq(B.tx_n, 4);
        check_coil_frame(&B, &B.out, B.out.mode == ADCS_MODE_SAFE);
        check_wheel_frame(&B, &B.out, B.out.mode == ADCS_MODE_SAFE);
        ck_assert_uint_eq(B.out.faults & ADCS_FAULT_TCU, 0); /* the unit answered from the start */
        on_cycles += B.out.coil_enable;
    }
    ck_assert_uint_eq(B.out.mode, ADCS_MODE_DETUMBLE);
    ck_assert_uint_gt(on_cycles, 10);
    ck_assert_uint_eq(B.kicks, 130);
    ck_assert_uint_eq(B.coil_writes, 130); /* the board's own coil driver still written */
    /* Telemetry went into the sample: the currents matched, no actuator fault. */
    ck_assert(app.tcu.tm.current_fresh);
    ck_assert(!app.act_fault);
    ck_assert_uint_eq(app.tcu.s.cnt.rx_ok, 4u * 130u);
    int32_t h[ADCS_HEALTH_N];
    adcs_app_health(&app, h);
    ck_assert_str_eq(adcs_app_health_name(16), "tcu_cycles");
    ck_assert_int_eq(h[16], 130);
    ck_assert_int_eq(h[17], 0);

    /* The unit goes silent: its commands pass while the last status is at most
     * tlm_timeout_us old, then the all-off command, counted once as a timeout. */
    uint32_t limit = app.tcu.p.tlm_timeout_us / DT_US; /* silent cycles still within it */
    uint32_t safe0 = app.tcu.s.cnt.safe_cycles;
    uint32_t wanted_on = 0;
    for (uint32_t j = 1; j <= limit + 10u; j++) {
        ck_assert_int_eq(step(&p, false), ADCS_OK);
        bool off = j > limit;
        ck_assert_msg(((app.tcu.s.faults & TCU_LINK_F_TLM_TIMEOUT) != 0u) == off, "silent cycle %u", j);
        check_coil_frame(&B, &B.out, off);
        check_wheel_frame(&B, &B.out, off);
        ck_assert(((B.out.faults & ADCS_FAULT_TCU) != 0u) == off);
        if (off && B.out.coil_enable) {
            wanted_on++; /* the app wanted the coils on; the link refused */
        }
    }
    ck_assert_uint_gt(wanted_on, 0);
    ck_assert_uint_eq(app.tcu.s.cnt.tlm_timeouts, 1);
    ck_assert_uint_ge(app.tcu.s.cnt.safe_cycles - safe0, 10);
    adcs_app_health(&app, h);
    ck_assert_int_eq(h[19], 1);
    ck_assert(h[17] & TCU_LINK_F_TLM_TIMEOUT);
    /* It comes back: commands pass again. */
    for (int i = 0; i < 3; i++) {
        ck_assert_int_eq(step(&p, true), ADCS_OK);
    }
    ck_assert(adcs_tcu_healthy(&app.tcu));
    check_coil_frame(&B, &B.out, false);
    ck_assert_uint_eq(B.out.faults & ADCS_FAULT_TCU, 0);
    ck_assert_uint_eq(app.tcu.s.cnt.tlm_timeouts, 1);
}
END_TEST

START_TEST(test_step_hal_wheel_voltages_and_speeds)
{
    AdcsParams p;
    adcs_params_default(&p);
    ck_assert_int_eq(adcs_app_init(&app, &p), ADCS_OK);
    B.spin_rad_s = 0.002f;
    B.att_ext = true;
    B.speed_rad_s = 100.0f; /* the wheels' only tachometer is the unit */
    for (int i = 0; i < 3; i++) {
        ck_assert_int_eq(step(&p, true), ADCS_OK);
    }
    adcs_app_command_mode(&app, ADCS_MODE_POINT);
    uint32_t live = 0;
    for (int i = 0; i < 20; i++) {
        ck_assert_int_eq(step(&p, true), ADCS_OK);
        ck_assert_uint_eq(B.out.mode, ADCS_MODE_POINT);
        check_wheel_frame(&B, &B.out, false);
        check_coil_frame(&B, &B.out, false);
        live += B.out.wheel_enable != 0u && fabsf(B.out.wheel_voltage[0]) > 0.01f;
    }
    ck_assert_uint_eq(live, 20);
    /* The unit's speed stops: wheels lost after sens.loss_s, POINT falls back. */
    /* status and heartbeat only from here */
    for (int i = 0; i < 70; i++) {
        B.tx_n = 0u;
        CanFrame f;
        TcuStatusMsg sts;
        memset(&sts, 0, sizeof sts);
        sts.ack_counter = B.last_coil_ctr;
        ck_assert_int_eq(tcu_pack_status(&sts, next(&B.ctr_sts), &f), ADCS_OK);
        queue(&B, &f);
        TcuHeartbeatMsg hb;
        memset(&hb, 0, sizeof hb);
        ck_assert_int_eq(tcu_pack_tcu_heartbeat(&hb, next(&B.ctr_hb), &f), ADCS_OK);
        queue(&B, &f);
        ck_assert_int_eq(adcs_app_step_hal(&app, &k_hal), ADCS_OK);
    }
    ck_assert_uint_ne(B.out.mode, ADCS_MODE_POINT);
    /* The unit's current telemetry stopped too (status and heartbeat only): after tcu.loss_s
     * (1 s) that is a TCU loss, which falls back before the wheels' sens.loss_s (5 s). */
    ck_assert_uint_eq(B.out.mode, ADCS_MODE_SAFE);
    ck_assert_uint_eq(B.out.mode_reason, ADCS_REASON_TCU_LOST);
    ck_assert(B.out.faults & ADCS_FAULT_TCU_LOST);
}
END_TEST

/* A HAL with only one of the pair does not run the port. */
START_TEST(test_step_hal_without_can_pair)
{
    AdcsParams p;
    adcs_params_default(&p);
    ck_assert_int_eq(adcs_app_init(&app, &p), ADCS_OK);
    AdcsHal hal = k_hal;
    hal.can_recv = NULL;
    for (int i = 0; i < 5; i++) {
        ck_assert_int_eq(adcs_app_step_hal(&app, &hal), ADCS_OK);
    }
    ck_assert_uint_eq(B.sends, 0);
    ck_assert_uint_eq(app.tcu.cnt.cycles, 0);
    ck_assert_uint_eq(B.out.faults & ADCS_FAULT_TCU, 0);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("tcu_port");
    TCase *tc = tcase_create("core");
    tcase_add_checked_fixture(tc, setup, NULL);
    tcase_add_test(tc, test_port_telemetry_in);
    tcase_add_test(tc, test_port_commands_out);
    tcase_add_test(tc, test_step_hal_flies_through_the_tcu);
    tcase_add_test(tc, test_step_hal_wheel_voltages_and_speeds);
    tcase_add_test(tc, test_step_hal_without_can_pair);
    suite_add_tcase(s, tc);
    return s;
}
