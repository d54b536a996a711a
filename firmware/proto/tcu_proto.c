/* TCU protocol in physical units over the cantools-generated raw codec (see tcu_proto.h). */
#include "proto/tcu_proto.h"

#include <math.h>
#include <string.h>

#include "hal/adcs_io.h"
#include "proto/tcu_dbc.h"
#include "proto/tcu_e2e.h"

/* The heartbeat carries an AdcsMode: every mode of hal/adcs_io.h must be the DBC's choice of
 * the same name and value (a mode missing from tcu.dbc's VAL_ table does not compile). */
#define TCU_MODE_CHECK(name, value, doc) \
    typedef char tcu_mode_is_dbc_choice_##name[(TCU_DBC_ADCS_HEARTBEAT_A_HB_MODE_##name##_CHOICE == (unsigned)(value)) ? 1 : -1];
ADCS_MODE_TABLE(TCU_MODE_CHECK)
#undef TCU_MODE_CHECK
#define TCU_MODE_MAX ((unsigned)ADCS_MODE_COUNT - 1u)

/* Scales from tcu.dbc (tests check them against cantools). */
#define S_DUTY    0.0005f
#define S_MS      0.001f
#define S_VOLT    0.001f
#define S_CURRENT 0.0001f
#define S_TEMP    0.1f
#define S_SUPPLY  0.01f
#define S_SPEED   0.05f
#define S_REMAIN  0.01f
#define S_UPTIME  0.1f

/* Worst status wins: NONFINITE over RANGE over OK. */
static AdcsStatus merge(AdcsStatus a, AdcsStatus b)
{
    if (a == ADCS_E_NONFINITE || b == ADCS_E_NONFINITE) {
        return ADCS_E_NONFINITE;
    }
    return a != ADCS_OK ? a : b;
}

/* physical -> raw: NaN/Inf gives `safe`, out of [lo, hi] saturates; rounds to nearest. */
static int32_t to_raw(float x, float scale, int32_t lo, int32_t hi, int32_t safe, AdcsStatus *st)
{
    if (!isfinite(x)) {
        *st = ADCS_E_NONFINITE;
        return safe;
    }
    float q = x / scale;
    /* Values that round onto the limit are in range (3.2767 A / 0.0001 is 32767.0002f). */
    if (q >= (float)hi + 0.5f || q <= (float)lo - 0.5f) {
        *st = merge(*st, ADCS_E_RANGE);
        return q > 0.0f ? hi : lo;
    }
    q = q > (float)hi ? (float)hi : (q < (float)lo ? (float)lo : q);
    return q >= 0.0f ? (int32_t)(q + 0.5f) : -(int32_t)(-q + 0.5f);
}

static uint8_t bit(bool b)
{
    return b ? 1u : 0u;
}

static void frame_init(CanFrame *f, uint32_t id)
{
    memset(f, 0, sizeof(*f));
    f->id = id;
    f->dlc = 8u;
}

static AdcsStatus finish(CanFrame *f, uint16_t did, uint8_t counter, int rc, AdcsStatus st)
{
    if (rc < 0) { /* cannot happen with an 8-byte buffer; keep the frame all-zero (invalid) */
        memset(f->data, 0, sizeof(f->data));
        return ADCS_E_FRAME;
    }
    tcu_e2e_protect(did, counter, f->data);
    return st;
}

bool tcu_data_id(uint32_t id, uint16_t *data_id)
{
    static const uint32_t ids[] = {TCU_ID_ADCS_SYNC, TCU_ID_COIL_CMD, TCU_ID_CONTROL,
                                   TCU_ID_WHL_VOLTAGE_CMD, TCU_ID_ADCS_HEARTBEAT,
                                   TCU_ID_COIL_CURRENT, TCU_ID_STATUS, TCU_ID_THERMAL,
                                   TCU_ID_WHL_SPEED, TCU_ID_TCU_HEARTBEAT};
    static const uint16_t dids[] = {TCU_DID_ADCS_SYNC, TCU_DID_COIL_CMD, TCU_DID_CONTROL,
                                    TCU_DID_WHL_VOLTAGE_CMD, TCU_DID_ADCS_HEARTBEAT,
                                    TCU_DID_COIL_CURRENT, TCU_DID_STATUS, TCU_DID_THERMAL,
                                    TCU_DID_WHL_SPEED, TCU_DID_TCU_HEARTBEAT};
    for (size_t i = 0; i < sizeof(ids) / sizeof(ids[0]); i++) {
        if (ids[i] == id) {
            *data_id = dids[i];
            return true;
        }
    }
    *data_id = 0u;
    return false;
}

TcuFrameCheck tcu_frame_check(const CanFrame *f, uint32_t id, uint16_t data_id)
{
    if ((f->flags & (CAN_FLAG_EXT | CAN_FLAG_RTR | CAN_FLAG_ERR)) != 0u) {
        return TCU_FRAME_BAD_FLAGS;
    }
    if (f->id != id) {
        return TCU_FRAME_BAD_ID;
    }
    if (f->dlc != 8u) {
        return TCU_FRAME_BAD_DLC;
    }
    if (!tcu_e2e_crc_ok(data_id, f->data)) {
        return TCU_FRAME_BAD_CRC;
    }
    return TCU_FRAME_OK;
}

/* ---- pack ---------------------------------------------------------------------------- */

AdcsStatus tcu_pack_sync(const TcuSyncMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    struct tcu_dbc_adcs_sync_t r;
    tcu_dbc_adcs_sync_init(&r);
    frame_init(f, TCU_ID_ADCS_SYNC);
    r.sync_seq = m->seq;
    r.sync_meas_win_delay = (uint8_t)to_raw(m->meas_win_delay_s, S_MS, 0, 255, 0, &st);
    r.sync_meas_win_len = (uint8_t)to_raw(m->meas_win_len_s, S_MS, 0, 255, 0, &st);
    return finish(f, TCU_DID_ADCS_SYNC, counter, tcu_dbc_adcs_sync_pack(f->data, &r, 8u), st);
}

AdcsStatus tcu_pack_coil_cmd(const TcuCoilCmdMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    int32_t d[3];
    bool en[3];
    for (int k = 0; k < 3; k++) {
        AdcsStatus sk = ADCS_OK;
        d[k] = to_raw(m->duty[k], S_DUTY, -2000, 2000, 0, &sk);
        en[k] = m->enable[k] && sk != ADCS_E_NONFINITE; /* a NaN duty disables its coil */
        st = merge(st, sk);
    }
    AdcsStatus sot = ADCS_OK;
    int32_t on = to_raw(m->on_time_s, S_MS, 0, 4095, 0, &sot);
    st = merge(st, sot);
    struct tcu_dbc_tcu_coil_cmd_t r;
    tcu_dbc_tcu_coil_cmd_init(&r);
    frame_init(f, TCU_ID_COIL_CMD);
    r.coil_enable_x = bit(en[0]);
    r.coil_enable_y = bit(en[1]);
    r.coil_enable_z = bit(en[2]);
    r.coil_duty_x = (int16_t)d[0];
    r.coil_duty_y = (int16_t)d[1];
    r.coil_duty_z = (int16_t)d[2];
    r.coil_on_time = (uint16_t)on;
    return finish(f, TCU_DID_COIL_CMD, counter, tcu_dbc_tcu_coil_cmd_pack(f->data, &r, 8u), st);
}

AdcsStatus tcu_pack_control(const TcuControlMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    struct tcu_dbc_tcu_control_t r;
    tcu_dbc_tcu_control_init(&r);
    frame_init(f, TCU_ID_CONTROL);
    r.ctl_command = m->command;
    if (m->command > TCU_CTL_CLEAR_FAULTS) {
        r.ctl_command = TCU_CTL_NOP;
        st = ADCS_E_RANGE;
    }
    r.ctl_key = m->key;
    return finish(f, TCU_DID_CONTROL, counter, tcu_dbc_tcu_control_pack(f->data, &r, 8u), st);
}

AdcsStatus tcu_pack_wheel_cmd(const TcuWheelCmdMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    int32_t v[3];
    bool en[3];
    for (int k = 0; k < 3; k++) {
        AdcsStatus sk = ADCS_OK;
        v[k] = to_raw(m->voltage_V[k], S_VOLT, -30000, 30000, 0, &sk);
        en[k] = m->enable[k] && sk != ADCS_E_NONFINITE;
        st = merge(st, sk);
    }
    struct tcu_dbc_whl_voltage_cmd_t r;
    tcu_dbc_whl_voltage_cmd_init(&r);
    frame_init(f, TCU_ID_WHL_VOLTAGE_CMD);
    r.whl_enable_x = bit(en[0]);
    r.whl_enable_y = bit(en[1]);
    r.whl_enable_z = bit(en[2]);
    r.whl_volt_x = (int16_t)v[0];
    r.whl_volt_y = (int16_t)v[1];
    r.whl_volt_z = (int16_t)v[2];
    return finish(f, TCU_DID_WHL_VOLTAGE_CMD, counter,
                  tcu_dbc_whl_voltage_cmd_pack(f->data, &r, 8u), st);
}

AdcsStatus tcu_pack_adcs_heartbeat(const TcuAdcsHeartbeatMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    struct tcu_dbc_adcs_heartbeat_t r;
    tcu_dbc_adcs_heartbeat_init(&r);
    frame_init(f, TCU_ID_ADCS_HEARTBEAT);
    r.a_hb_mode = m->mode <= TCU_MODE_MAX ? m->mode : TCU_DBC_ADCS_HEARTBEAT_A_HB_MODE_SAFE_CHOICE;
    if (m->mode > TCU_MODE_MAX) {
        st = ADCS_E_RANGE;
    }
    r.a_hb_link_faults = m->link_faults;
    r.a_hb_uptime = (uint32_t)to_raw(m->uptime_s, S_UPTIME, 0, 16777215, 0, &st);
    return finish(f, TCU_DID_ADCS_HEARTBEAT, counter,
                  tcu_dbc_adcs_heartbeat_pack(f->data, &r, 8u), st);
}

AdcsStatus tcu_pack_coil_current(const TcuCoilCurrentMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    struct tcu_dbc_tcu_coil_current_t r;
    tcu_dbc_tcu_coil_current_init(&r);
    frame_init(f, TCU_ID_COIL_CURRENT);
    r.cur_x = (int16_t)to_raw(m->current_A[0], S_CURRENT, -32768, 32767, 0, &st);
    r.cur_y = (int16_t)to_raw(m->current_A[1], S_CURRENT, -32768, 32767, 0, &st);
    r.cur_z = (int16_t)to_raw(m->current_A[2], S_CURRENT, -32768, 32767, 0, &st);
    return finish(f, TCU_DID_COIL_CURRENT, counter,
                  tcu_dbc_tcu_coil_current_pack(f->data, &r, 8u), st);
}

AdcsStatus tcu_pack_status(const TcuStatusMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    struct tcu_dbc_tcu_status_t r;
    tcu_dbc_tcu_status_init(&r);
    frame_init(f, TCU_ID_STATUS);
    r.sts_ack_counter = (uint8_t)(m->ack_counter & 0x0Fu);
    r.sts_state = m->state <= TCU_STATE_FAULT ? m->state : TCU_STATE_FAULT;
    if (m->state > TCU_STATE_FAULT) {
        st = ADCS_E_RANGE;
    }
    r.sts_coil_active_x = bit(m->coil_active[0]);
    r.sts_coil_active_y = bit(m->coil_active[1]);
    r.sts_coil_active_z = bit(m->coil_active[2]);
    r.sts_self_test_pass = bit(m->self_test_pass);
    r.sts_faults = m->faults;
    r.sts_cmd_accepted = m->cmd_accepted;
    r.sts_cmd_rejected = m->cmd_rejected;
    r.sts_remain_on_time = (uint8_t)to_raw(m->remain_on_time_s, S_REMAIN, 0, 255, 0, &st);
    return finish(f, TCU_DID_STATUS, counter, tcu_dbc_tcu_status_pack(f->data, &r, 8u), st);
}

AdcsStatus tcu_pack_thermal(const TcuThermalMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    struct tcu_dbc_tcu_thermal_t r;
    tcu_dbc_tcu_thermal_init(&r);
    frame_init(f, TCU_ID_THERMAL);
    r.thm_temp_x = (int16_t)to_raw(m->temp_C[0], S_TEMP, -2048, 2047, 0, &st);
    r.thm_temp_y = (int16_t)to_raw(m->temp_C[1], S_TEMP, -2048, 2047, 0, &st);
    r.thm_temp_z = (int16_t)to_raw(m->temp_C[2], S_TEMP, -2048, 2047, 0, &st);
    r.thm_supply = (uint16_t)to_raw(m->supply_V, S_SUPPLY, 0, 4095, 0, &st);
    return finish(f, TCU_DID_THERMAL, counter, tcu_dbc_tcu_thermal_pack(f->data, &r, 8u), st);
}

AdcsStatus tcu_pack_wheel_speed(const TcuWheelSpeedMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    struct tcu_dbc_whl_speed_t r;
    tcu_dbc_whl_speed_init(&r);
    frame_init(f, TCU_ID_WHL_SPEED);
    r.spd_x = (int16_t)to_raw(m->speed_rad_s[0], S_SPEED, -32768, 32767, 0, &st);
    r.spd_y = (int16_t)to_raw(m->speed_rad_s[1], S_SPEED, -32768, 32767, 0, &st);
    r.spd_z = (int16_t)to_raw(m->speed_rad_s[2], S_SPEED, -32768, 32767, 0, &st);
    return finish(f, TCU_DID_WHL_SPEED, counter, tcu_dbc_whl_speed_pack(f->data, &r, 8u), st);
}

AdcsStatus tcu_pack_tcu_heartbeat(const TcuHeartbeatMsg *m, uint8_t counter, CanFrame *f)
{
    AdcsStatus st = ADCS_OK;
    struct tcu_dbc_tcu_heartbeat_t r;
    tcu_dbc_tcu_heartbeat_init(&r);
    frame_init(f, TCU_ID_TCU_HEARTBEAT);
    r.t_hb_state = m->state <= TCU_STATE_FAULT ? m->state : TCU_STATE_FAULT;
    if (m->state > TCU_STATE_FAULT) {
        st = ADCS_E_RANGE;
    }
    r.t_hb_boot_count = m->boot_count;
    r.t_hb_fw_version = m->fw_version;
    r.t_hb_uptime = (uint32_t)to_raw(m->uptime_s, S_UPTIME, 0, 16777215, 0, &st);
    return finish(f, TCU_DID_TCU_HEARTBEAT, counter,
                  tcu_dbc_tcu_heartbeat_pack(f->data, &r, 8u), st);
}

/* ---- unpack -------------------------------------------------------------------------- */

/* Common prologue: zero the outputs, run the structural checks. */
static TcuFrameCheck begin(const CanFrame *f, uint32_t id, uint16_t did, void *m, size_t n,
                           uint8_t *counter)
{
    memset(m, 0, n);
    *counter = 0u;
    TcuFrameCheck c = tcu_frame_check(f, id, did);
    if (c == TCU_FRAME_OK) {
        *counter = tcu_e2e_counter(f->data);
    }
    return c;
}

static TcuFrameCheck reject(void *m, size_t n, uint8_t *counter)
{
    memset(m, 0, n);
    *counter = 0u;
    return TCU_FRAME_BAD_RANGE;
}

TcuFrameCheck tcu_unpack_sync(const CanFrame *f, TcuSyncMsg *m, uint8_t *counter)
{
    TcuFrameCheck c = begin(f, TCU_ID_ADCS_SYNC, TCU_DID_ADCS_SYNC, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_adcs_sync_t r;
    (void)tcu_dbc_adcs_sync_unpack(&r, f->data, 8u);
    m->seq = r.sync_seq;
    m->meas_win_delay_s = (float)r.sync_meas_win_delay * S_MS;
    m->meas_win_len_s = (float)r.sync_meas_win_len * S_MS;
    return TCU_FRAME_OK;
}

static bool duty_ok(int16_t raw)
{
    return raw >= -2000 && raw <= 2000;
}

TcuFrameCheck tcu_unpack_coil_cmd(const CanFrame *f, TcuCoilCmdMsg *m, uint8_t *counter)
{
    TcuFrameCheck c = begin(f, TCU_ID_COIL_CMD, TCU_DID_COIL_CMD, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_tcu_coil_cmd_t r;
    (void)tcu_dbc_tcu_coil_cmd_unpack(&r, f->data, 8u);
    if (!duty_ok(r.coil_duty_x) || !duty_ok(r.coil_duty_y) || !duty_ok(r.coil_duty_z)) {
        return reject(m, sizeof(*m), counter);
    }
    m->duty[0] = (float)r.coil_duty_x * S_DUTY;
    m->duty[1] = (float)r.coil_duty_y * S_DUTY;
    m->duty[2] = (float)r.coil_duty_z * S_DUTY;
    m->enable[0] = r.coil_enable_x != 0u;
    m->enable[1] = r.coil_enable_y != 0u;
    m->enable[2] = r.coil_enable_z != 0u;
    m->on_time_s = (float)r.coil_on_time * S_MS;
    return TCU_FRAME_OK;
}

TcuFrameCheck tcu_unpack_control(const CanFrame *f, TcuControlMsg *m, uint8_t *counter)
{
    TcuFrameCheck c = begin(f, TCU_ID_CONTROL, TCU_DID_CONTROL, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_tcu_control_t r;
    (void)tcu_dbc_tcu_control_unpack(&r, f->data, 8u);
    if (r.ctl_command > TCU_CTL_CLEAR_FAULTS) {
        return reject(m, sizeof(*m), counter);
    }
    m->command = r.ctl_command;
    m->key = r.ctl_key;
    return TCU_FRAME_OK;
}

static bool volt_ok(int16_t raw)
{
    return raw >= -30000 && raw <= 30000;
}

TcuFrameCheck tcu_unpack_wheel_cmd(const CanFrame *f, TcuWheelCmdMsg *m, uint8_t *counter)
{
    TcuFrameCheck c =
        begin(f, TCU_ID_WHL_VOLTAGE_CMD, TCU_DID_WHL_VOLTAGE_CMD, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_whl_voltage_cmd_t r;
    (void)tcu_dbc_whl_voltage_cmd_unpack(&r, f->data, 8u);
    if (!volt_ok(r.whl_volt_x) || !volt_ok(r.whl_volt_y) || !volt_ok(r.whl_volt_z)) {
        return reject(m, sizeof(*m), counter);
    }
    m->voltage_V[0] = (float)r.whl_volt_x * S_VOLT;
    m->voltage_V[1] = (float)r.whl_volt_y * S_VOLT;
    m->voltage_V[2] = (float)r.whl_volt_z * S_VOLT;
    m->enable[0] = r.whl_enable_x != 0u;
    m->enable[1] = r.whl_enable_y != 0u;
    m->enable[2] = r.whl_enable_z != 0u;
    return TCU_FRAME_OK;
}

TcuFrameCheck tcu_unpack_adcs_heartbeat(const CanFrame *f, TcuAdcsHeartbeatMsg *m, uint8_t *counter)
{
    TcuFrameCheck c =
        begin(f, TCU_ID_ADCS_HEARTBEAT, TCU_DID_ADCS_HEARTBEAT, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_adcs_heartbeat_t r;
    (void)tcu_dbc_adcs_heartbeat_unpack(&r, f->data, 8u);
    if (r.a_hb_mode > TCU_MODE_MAX) {
        return reject(m, sizeof(*m), counter);
    }
    m->mode = r.a_hb_mode;
    m->link_faults = r.a_hb_link_faults;
    m->uptime_s = (float)r.a_hb_uptime * S_UPTIME;
    return TCU_FRAME_OK;
}

TcuFrameCheck tcu_unpack_coil_current(const CanFrame *f, TcuCoilCurrentMsg *m, uint8_t *counter)
{
    TcuFrameCheck c = begin(f, TCU_ID_COIL_CURRENT, TCU_DID_COIL_CURRENT, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_tcu_coil_current_t r;
    (void)tcu_dbc_tcu_coil_current_unpack(&r, f->data, 8u);
    m->current_A[0] = (float)r.cur_x * S_CURRENT;
    m->current_A[1] = (float)r.cur_y * S_CURRENT;
    m->current_A[2] = (float)r.cur_z * S_CURRENT;
    return TCU_FRAME_OK;
}

TcuFrameCheck tcu_unpack_status(const CanFrame *f, TcuStatusMsg *m, uint8_t *counter)
{
    TcuFrameCheck c = begin(f, TCU_ID_STATUS, TCU_DID_STATUS, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_tcu_status_t r;
    (void)tcu_dbc_tcu_status_unpack(&r, f->data, 8u);
    if (r.sts_state > TCU_STATE_FAULT) {
        return reject(m, sizeof(*m), counter);
    }
    m->ack_counter = r.sts_ack_counter;
    m->state = r.sts_state;
    m->coil_active[0] = r.sts_coil_active_x != 0u;
    m->coil_active[1] = r.sts_coil_active_y != 0u;
    m->coil_active[2] = r.sts_coil_active_z != 0u;
    m->self_test_pass = r.sts_self_test_pass != 0u;
    m->faults = r.sts_faults;
    m->cmd_accepted = r.sts_cmd_accepted;
    m->cmd_rejected = r.sts_cmd_rejected;
    m->remain_on_time_s = (float)r.sts_remain_on_time * S_REMAIN;
    return TCU_FRAME_OK;
}

TcuFrameCheck tcu_unpack_thermal(const CanFrame *f, TcuThermalMsg *m, uint8_t *counter)
{
    TcuFrameCheck c = begin(f, TCU_ID_THERMAL, TCU_DID_THERMAL, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_tcu_thermal_t r;
    (void)tcu_dbc_tcu_thermal_unpack(&r, f->data, 8u);
    m->temp_C[0] = (float)r.thm_temp_x * S_TEMP;
    m->temp_C[1] = (float)r.thm_temp_y * S_TEMP;
    m->temp_C[2] = (float)r.thm_temp_z * S_TEMP;
    m->supply_V = (float)r.thm_supply * S_SUPPLY;
    return TCU_FRAME_OK;
}

TcuFrameCheck tcu_unpack_wheel_speed(const CanFrame *f, TcuWheelSpeedMsg *m, uint8_t *counter)
{
    TcuFrameCheck c = begin(f, TCU_ID_WHL_SPEED, TCU_DID_WHL_SPEED, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_whl_speed_t r;
    (void)tcu_dbc_whl_speed_unpack(&r, f->data, 8u);
    m->speed_rad_s[0] = (float)r.spd_x * S_SPEED;
    m->speed_rad_s[1] = (float)r.spd_y * S_SPEED;
    m->speed_rad_s[2] = (float)r.spd_z * S_SPEED;
    return TCU_FRAME_OK;
}

TcuFrameCheck tcu_unpack_tcu_heartbeat(const CanFrame *f, TcuHeartbeatMsg *m, uint8_t *counter)
{
    TcuFrameCheck c =
        begin(f, TCU_ID_TCU_HEARTBEAT, TCU_DID_TCU_HEARTBEAT, m, sizeof(*m), counter);
    if (c != TCU_FRAME_OK) {
        return c;
    }
    struct tcu_dbc_tcu_heartbeat_t r;
    (void)tcu_dbc_tcu_heartbeat_unpack(&r, f->data, 8u);
    if (r.t_hb_state > TCU_STATE_FAULT) {
        return reject(m, sizeof(*m), counter);
    }
    m->state = r.t_hb_state;
    m->boot_count = r.t_hb_boot_count;
    m->fw_version = r.t_hb_fw_version;
    m->uptime_s = (float)r.t_hb_uptime * S_UPTIME;
    return TCU_FRAME_OK;
}
