/* Torquer control unit model (see tcu_model.h).  Uses the cantools-generated tcu_sim_dbc
 * codec (double encode/decode) and a table-driven CRC: an implementation independent of the
 * firmware's, so SIL runs cross-check the two. */
#include "tcu/tcu_model.h"

#include <math.h>
#include <string.h>

#include "tcu/tcu_sim_dbc.h"

/* Fault bits, message ids and data ids from tcu.dbc. */
enum {
    F_OC_X = 1 << 0, F_OC_Y = 1 << 1, F_OC_Z = 1 << 2, F_OVERTEMP = 1 << 3,
    F_UNDERV = 1 << 4, F_OVERV = 1 << 5, F_CMD_TIMEOUT = 1 << 6, F_CMD_E2E = 1 << 7,
    F_SELFTEST = 1 << 8
};
#define BLOCKING_LATCHED (F_OC_X | F_OC_Y | F_OC_Z | F_OVERTEMP | F_SELFTEST)
enum { RX_SYNC = 0, RX_COIL, RX_CTL, RX_WHEEL, RX_HB };
enum { TX_CUR = 0, TX_STS, TX_THM, TX_SPD, TX_HB };

static const struct {
    uint32_t id;
    uint16_t did;
} IDS[] = {{TCU_SIM_DBC_ADCS_SYNC_FRAME_ID, 0xA080u},
           {TCU_SIM_DBC_TCU_COIL_CMD_FRAME_ID, 0xA100u},
           {TCU_SIM_DBC_TCU_CONTROL_FRAME_ID, 0xA101u},
           {TCU_SIM_DBC_WHL_VOLTAGE_CMD_FRAME_ID, 0xA102u},
           {TCU_SIM_DBC_ADCS_HEARTBEAT_FRAME_ID, 0xA110u},
           {TCU_SIM_DBC_TCU_COIL_CURRENT_FRAME_ID, 0xB600u},
           {TCU_SIM_DBC_TCU_STATUS_FRAME_ID, 0xB601u},
           {TCU_SIM_DBC_TCU_THERMAL_FRAME_ID, 0xB602u},
           {TCU_SIM_DBC_WHL_SPEED_FRAME_ID, 0xB603u},
           {TCU_SIM_DBC_TCU_HEARTBEAT_FRAME_ID, 0xB610u}};

/* CRC-8/SAE-J1850 table (poly 0x1D), built on first use per call: cheap, no globals. */
static uint8_t crc_byte(uint8_t crc, uint8_t b)
{
    uint8_t x = (uint8_t)(crc ^ b);
    /* table-free nibble form: two 4-bit steps, independent from the firmware's bit loop */
    static const uint8_t nib[16] = {0x00, 0x1D, 0x3A, 0x27, 0x74, 0x69, 0x4E, 0x53,
                                    0xE8, 0xF5, 0xD2, 0xCF, 0x9C, 0x81, 0xA6, 0xBB};
    x = (uint8_t)((uint8_t)(x << 4) ^ nib[x >> 4]);
    x = (uint8_t)((uint8_t)(x << 4) ^ nib[x >> 4]);
    return x;
}

static uint8_t e2e_crc(uint16_t did, const uint8_t d[8])
{
    uint8_t c = 0xFFu;
    c = crc_byte(c, (uint8_t)(did & 0xFFu));
    c = crc_byte(c, (uint8_t)(did >> 8));
    for (int i = 1; i < 8; i++) {
        c = crc_byte(c, d[i]);
    }
    return (uint8_t)(c ^ 0xFFu);
}

static uint16_t did_of(uint32_t id)
{
    for (size_t i = 0; i < sizeof(IDS) / sizeof(IDS[0]); i++) {
        if (IDS[i].id == id) return IDS[i].did;
    }
    return 0u;
}

void tcu_model_params_default(TcuModelParams *p)
{
    p->cmd_timeout_s = 0.3;
    p->tlm_period_s = 0.1;
    p->slow_period_s = 0.5;
    p->overcurrent_A = 1.0;
    p->overtemp_C = 85.0;
    p->undervoltage_V = 9.0;
    p->overvoltage_V = 36.0;
    p->wheel_v_max = 24.0;
    p->max_counter_delta = 3u;
    p->fw_version = 1u;
}

int tcu_model_params_check(const TcuModelParams *p)
{
    if (!(p->cmd_timeout_s > 0.0) || !(p->tlm_period_s > 0.0) || !(p->slow_period_s > 0.0) ||
        !(p->overcurrent_A > 0.0) || !isfinite(p->overtemp_C) ||
        !(p->undervoltage_V < p->overvoltage_V) || !(p->wheel_v_max > 0.0) ||
        !isfinite(p->cmd_timeout_s + p->tlm_period_s + p->slow_period_s + p->overvoltage_V) ||
        p->max_counter_delta == 0u || p->max_counter_delta > 7u) {
        return -1;
    }
    return 0;
}

void tcu_model_init(TcuModel *m, const TcuModelParams *p, double t_s)
{
    uint8_t boots = m->boot_count; /* survives a commanded reset */
    memset(m, 0, sizeof(*m));
    m->p = *p;
    m->boot_count = boots;
    m->t_boot_s = t_s;
    m->win_start_s = m->win_end_s = -1.0;
}

static void cmd_rejected(TcuModel *m)
{
    m->e2e_error_pending = true;
    m->cmd_rejected++;
}

/* Every signal of a received frame inside its DBC range (the generated is_in_range of each
 * signal), checked before the counter is tracked, as hil/tcu_emulator.py does: a frame out
 * of range is refused whole and does not move the counter. */
#define IN_RANGE(msg, v, sig) tcu_sim_dbc_##msg##_##sig##_is_in_range((v).sig)
static bool frame_in_range(int idx, const uint8_t d[8])
{
    switch (idx) {
    case RX_SYNC: {
        struct tcu_sim_dbc_adcs_sync_t v;
        tcu_sim_dbc_adcs_sync_unpack(&v, d, 8u);
        return IN_RANGE(adcs_sync, v, sync_seq) && IN_RANGE(adcs_sync, v, sync_meas_win_delay) &&
               IN_RANGE(adcs_sync, v, sync_meas_win_len);
    }
    case RX_COIL: {
        struct tcu_sim_dbc_tcu_coil_cmd_t v;
        tcu_sim_dbc_tcu_coil_cmd_unpack(&v, d, 8u);
        return IN_RANGE(tcu_coil_cmd, v, coil_enable_x) && IN_RANGE(tcu_coil_cmd, v, coil_enable_y) &&
               IN_RANGE(tcu_coil_cmd, v, coil_enable_z) && IN_RANGE(tcu_coil_cmd, v, coil_duty_x) &&
               IN_RANGE(tcu_coil_cmd, v, coil_duty_y) && IN_RANGE(tcu_coil_cmd, v, coil_duty_z) &&
               IN_RANGE(tcu_coil_cmd, v, coil_on_time);
    }
    case RX_CTL: {
        struct tcu_sim_dbc_tcu_control_t v;
        tcu_sim_dbc_tcu_control_unpack(&v, d, 8u);
        return IN_RANGE(tcu_control, v, ctl_command) && IN_RANGE(tcu_control, v, ctl_key);
    }
    case RX_WHEEL: {
        struct tcu_sim_dbc_whl_voltage_cmd_t v;
        tcu_sim_dbc_whl_voltage_cmd_unpack(&v, d, 8u);
        return IN_RANGE(whl_voltage_cmd, v, whl_enable_x) && IN_RANGE(whl_voltage_cmd, v, whl_enable_y) &&
               IN_RANGE(whl_voltage_cmd, v, whl_enable_z) && IN_RANGE(whl_voltage_cmd, v, whl_volt_x) &&
               IN_RANGE(whl_voltage_cmd, v, whl_volt_y) && IN_RANGE(whl_voltage_cmd, v, whl_volt_z);
    }
    case RX_HB: {
        struct tcu_sim_dbc_adcs_heartbeat_t v;
        tcu_sim_dbc_adcs_heartbeat_unpack(&v, d, 8u);
        return IN_RANGE(adcs_heartbeat, v, a_hb_mode) && IN_RANGE(adcs_heartbeat, v, a_hb_link_faults) &&
               IN_RANGE(adcs_heartbeat, v, a_hb_uptime);
    }
    default:
        return false;
    }
}
#undef IN_RANGE

TcuSimRx tcu_model_rx(TcuModel *m, const TcuSimFrame *f, double t_s)
{
    int idx;
    switch (f->id) {
    case TCU_SIM_DBC_ADCS_SYNC_FRAME_ID: idx = RX_SYNC; break;
    case TCU_SIM_DBC_TCU_COIL_CMD_FRAME_ID: idx = RX_COIL; break;
    case TCU_SIM_DBC_TCU_CONTROL_FRAME_ID: idx = RX_CTL; break;
    case TCU_SIM_DBC_WHL_VOLTAGE_CMD_FRAME_ID: idx = RX_WHEEL; break;
    case TCU_SIM_DBC_ADCS_HEARTBEAT_FRAME_ID: idx = RX_HB; break;
    default: idx = -1; break;
    }
    TcuSimRx r = TCU_SIM_OK;
    if ((f->flags & 0x07u) != 0u) {
        r = TCU_SIM_BAD_FLAGS;
    } else if (idx < 0) {
        r = TCU_SIM_BAD_ID;
    } else if (f->dlc != 8u) {
        r = TCU_SIM_BAD_DLC;
    } else if (f->data[0] != e2e_crc(did_of(f->id), f->data)) {
        r = TCU_SIM_BAD_CRC;
    } else if (!frame_in_range(idx, f->data)) {
        r = TCU_SIM_BAD_RANGE;
    } else {
        uint8_t ctr = (uint8_t)(f->data[1] & 0x0Fu);
        if (m->seen[idx]) {
            uint8_t delta = (uint8_t)((ctr - m->last_ctr[idx]) & 0x0Fu);
            if (delta == 0u) {
                r = TCU_SIM_REPEATED;
            } else if (delta > m->p.max_counter_delta) {
                r = TCU_SIM_STALE;
                m->last_ctr[idx] = ctr; /* resynchronise */
            }
        }
        if (r == TCU_SIM_OK) {
            m->seen[idx] = true;
            m->last_ctr[idx] = ctr;
        }
    }
    if (r != TCU_SIM_OK) {
        m->rx_bad++;
        m->rx_errors[r]++;
        if (idx == RX_COIL || r == TCU_SIM_BAD_CRC) {
            cmd_rejected(m);
        }
        return r;
    }
    if (idx == RX_SYNC) {
        struct tcu_sim_dbc_adcs_sync_t s;
        tcu_sim_dbc_adcs_sync_unpack(&s, f->data, 8u);
        double d = tcu_sim_dbc_adcs_sync_sync_meas_win_delay_decode(s.sync_meas_win_delay);
        double l = tcu_sim_dbc_adcs_sync_sync_meas_win_len_decode(s.sync_meas_win_len);
        m->win_start_s = t_s + d;
        m->win_end_s = t_s + d + l;
    } else if (idx == RX_COIL) {
        struct tcu_sim_dbc_tcu_coil_cmd_t c;
        tcu_sim_dbc_tcu_coil_cmd_unpack(&c, f->data, 8u);
        double dx = tcu_sim_dbc_tcu_coil_cmd_coil_duty_x_decode(c.coil_duty_x);
        double dy = tcu_sim_dbc_tcu_coil_cmd_coil_duty_y_decode(c.coil_duty_y);
        double dz = tcu_sim_dbc_tcu_coil_cmd_coil_duty_z_decode(c.coil_duty_z);
        m->have_cmd = true;
        m->t_cmd_s = t_s;
        m->duty[0] = dx;
        m->duty[1] = dy;
        m->duty[2] = dz;
        m->enable[0] = c.coil_enable_x != 0u;
        m->enable[1] = c.coil_enable_y != 0u;
        m->enable[2] = c.coil_enable_z != 0u;
        m->t_off_s = t_s + tcu_sim_dbc_tcu_coil_cmd_coil_on_time_decode(c.coil_on_time);
        m->ack_counter = (uint8_t)(f->data[1] & 0x0Fu);
        m->cmd_accepted++;
    } else if (idx == RX_CTL) {
        struct tcu_sim_dbc_tcu_control_t c;
        tcu_sim_dbc_tcu_control_unpack(&c, f->data, 8u);
        if (c.ctl_command == 1u) { /* self-test: bridges and sensors answer in this model */
            m->self_test_pass = true;
            m->latched &= (uint16_t)~F_SELFTEST;
        } else if (c.ctl_command == 2u && c.ctl_key == 0xA5u) {
            TcuModelParams p = m->p;
            m->boot_count++;
            m->resets++;
            tcu_model_init(m, &p, t_s);
        } else if (c.ctl_command == 3u) {
            m->latched = 0u;
        }
    } else if (idx == RX_WHEEL) {
        struct tcu_sim_dbc_whl_voltage_cmd_t w;
        tcu_sim_dbc_whl_voltage_cmd_unpack(&w, f->data, 8u);
        m->have_wcmd = true;
        m->t_wcmd_s = t_s;
        m->wheel_v[0] = tcu_sim_dbc_whl_voltage_cmd_whl_volt_x_decode(w.whl_volt_x);
        m->wheel_v[1] = tcu_sim_dbc_whl_voltage_cmd_whl_volt_y_decode(w.whl_volt_y);
        m->wheel_v[2] = tcu_sim_dbc_whl_voltage_cmd_whl_volt_z_decode(w.whl_volt_z);
        m->wheel_en[0] = w.whl_enable_x != 0u;
        m->wheel_en[1] = w.whl_enable_y != 0u;
        m->wheel_en[2] = w.whl_enable_z != 0u;
    }
    m->rx_ok++;
    return TCU_SIM_OK;
}

uint16_t tcu_model_faults(const TcuModel *m, double t_s)
{
    uint16_t f = (uint16_t)(m->latched | m->live);
    if (!m->have_cmd || t_s - m->t_cmd_s > m->p.cmd_timeout_s) {
        f |= F_CMD_TIMEOUT;
    }
    if (m->e2e_error_pending) {
        f |= F_CMD_E2E;
    }
    return f;
}

void tcu_model_coil_duty(const TcuModel *m, double t_s, double duty[3])
{
    uint16_t f = tcu_model_faults(m, t_s);
    bool all_off = !m->have_cmd || (f & (F_CMD_TIMEOUT | F_OVERTEMP | F_UNDERV | F_OVERV |
                                         F_SELFTEST)) != 0u ||
                   t_s >= m->t_off_s || t_s < m->t_cmd_s ||
                   (t_s >= m->win_start_s && t_s < m->win_end_s);
    for (int k = 0; k < 3; k++) {
        bool off = all_off || !m->enable[k] || (f & (1u << k)) != 0u;
        duty[k] = off ? 0.0 : m->duty[k];
    }
}

void tcu_model_wheel_voltage(const TcuModel *m, double t_s, double volt[3])
{
    bool off = !m->have_wcmd || t_s - m->t_wcmd_s > m->p.cmd_timeout_s || t_s < m->t_wcmd_s;
    for (int k = 0; k < 3; k++) {
        double v = (off || !m->wheel_en[k]) ? 0.0 : m->wheel_v[k];
        volt[k] = v > m->p.wheel_v_max ? m->p.wheel_v_max
                                       : (v < -m->p.wheel_v_max ? -m->p.wheel_v_max : v);
    }
}

void tcu_model_wheel_drive_off(const TcuModel *m, double t_s, bool off[3])
{
    /* A disabled or timed-out wheel channel opens its bridge: the wheel coasts rather than
     * being short-circuited (0 V would brake it and dump its momentum into the body). */
    bool stale = !m->have_wcmd || t_s - m->t_wcmd_s > m->p.cmd_timeout_s || t_s < m->t_wcmd_s;
    for (int k = 0; k < 3; k++) {
        off[k] = stale || !m->wheel_en[k];
    }
}

static double clampd(double x, double lo, double hi)
{
    if (!isfinite(x)) return 0.0;
    return x < lo ? lo : (x > hi ? hi : x);
}

static void seal(TcuModel *m, TcuSimFrame *f, uint32_t id, int tx)
{
    f->id = id;
    f->dlc = 8u;
    f->flags = 0u;
    f->data[1] = (uint8_t)((f->data[1] & 0xF0u) | m->tx_ctr[tx]);
    f->data[0] = e2e_crc(did_of(id), f->data);
    m->tx_ctr[tx] = (uint8_t)((m->tx_ctr[tx] + 1u) & 0x0Fu);
}

size_t tcu_model_step(TcuModel *m, double t_s, const TcuModelMeas *in, TcuSimFrame *out,
                      size_t max)
{
    if (!m->started) {
        m->started = true;
        m->next_tlm_s = t_s;
        m->next_slow_s = t_s;
    }
    /* Protection: overcurrent and overtemperature latch; supply faults are live. */
    m->live = 0u;
    for (int k = 0; k < 3; k++) {
        if (fabs(in->coil_current_A[k]) > m->p.overcurrent_A) m->latched |= (uint16_t)(1u << k);
        if (in->coil_temp_C[k] > m->p.overtemp_C) m->latched |= F_OVERTEMP;
    }
    if (in->supply_V < m->p.undervoltage_V) m->live |= F_UNDERV;
    if (in->supply_V > m->p.overvoltage_V) m->live |= F_OVERV;

    size_t n = 0;
    if (t_s + 1e-9 >= m->next_tlm_s) {
        m->next_tlm_s += m->p.tlm_period_s;
        if (m->next_tlm_s <= t_s) m->next_tlm_s = t_s + m->p.tlm_period_s; /* fell behind */
        double duty[3];
        tcu_model_coil_duty(m, t_s, duty);
        if (n < max) {
            struct tcu_sim_dbc_tcu_coil_current_t c;
            tcu_sim_dbc_tcu_coil_current_init(&c);
            c.cur_x = tcu_sim_dbc_tcu_coil_current_cur_x_encode(clampd(in->coil_current_A[0], -3.2768, 3.2767));
            c.cur_y = tcu_sim_dbc_tcu_coil_current_cur_y_encode(clampd(in->coil_current_A[1], -3.2768, 3.2767));
            c.cur_z = tcu_sim_dbc_tcu_coil_current_cur_z_encode(clampd(in->coil_current_A[2], -3.2768, 3.2767));
            memset(out[n].data, 0, 8u);
            tcu_sim_dbc_tcu_coil_current_pack(out[n].data, &c, 8u);
            seal(m, &out[n++], TCU_SIM_DBC_TCU_COIL_CURRENT_FRAME_ID, TX_CUR);
        }
        if (n < max) {
            uint16_t f = tcu_model_faults(m, t_s);
            struct tcu_sim_dbc_tcu_status_t s;
            tcu_sim_dbc_tcu_status_init(&s);
            s.sts_ack_counter = m->ack_counter;
            bool active = duty[0] != 0.0 || duty[1] != 0.0 || duty[2] != 0.0;
            bool in_win = t_s >= m->win_start_s && t_s < m->win_end_s;
            s.sts_state = (f & (BLOCKING_LATCHED | F_UNDERV | F_OVERV)) ? 4u
                          : in_win                                       ? 2u
                          : active                                       ? 1u
                                                                         : 0u;
            s.sts_coil_active_x = duty[0] != 0.0;
            s.sts_coil_active_y = duty[1] != 0.0;
            s.sts_coil_active_z = duty[2] != 0.0;
            s.sts_self_test_pass = m->self_test_pass;
            s.sts_faults = f;
            s.sts_cmd_accepted = m->cmd_accepted;
            s.sts_cmd_rejected = m->cmd_rejected;
            double remain = m->have_cmd ? clampd(m->t_off_s - t_s, 0.0, 2.55) : 0.0;
            s.sts_remain_on_time = tcu_sim_dbc_tcu_status_sts_remain_on_time_encode(remain);
            memset(out[n].data, 0, 8u);
            tcu_sim_dbc_tcu_status_pack(out[n].data, &s, 8u);
            seal(m, &out[n++], TCU_SIM_DBC_TCU_STATUS_FRAME_ID, TX_STS);
            m->e2e_error_pending = false; /* reported once */
        }
        if (n < max) {
            struct tcu_sim_dbc_whl_speed_t w;
            tcu_sim_dbc_whl_speed_init(&w);
            w.spd_x = tcu_sim_dbc_whl_speed_spd_x_encode(clampd(in->wheel_speed_rad_s[0], -1638.4, 1638.35));
            w.spd_y = tcu_sim_dbc_whl_speed_spd_y_encode(clampd(in->wheel_speed_rad_s[1], -1638.4, 1638.35));
            w.spd_z = tcu_sim_dbc_whl_speed_spd_z_encode(clampd(in->wheel_speed_rad_s[2], -1638.4, 1638.35));
            memset(out[n].data, 0, 8u);
            tcu_sim_dbc_whl_speed_pack(out[n].data, &w, 8u);
            seal(m, &out[n++], TCU_SIM_DBC_WHL_SPEED_FRAME_ID, TX_SPD);
        }
    }
    if (t_s + 1e-9 >= m->next_slow_s) {
        m->next_slow_s += m->p.slow_period_s;
        if (m->next_slow_s <= t_s) m->next_slow_s = t_s + m->p.slow_period_s;
        if (n < max) {
            struct tcu_sim_dbc_tcu_thermal_t th;
            tcu_sim_dbc_tcu_thermal_init(&th);
            th.thm_temp_x = tcu_sim_dbc_tcu_thermal_thm_temp_x_encode(clampd(in->coil_temp_C[0], -204.8, 204.7));
            th.thm_temp_y = tcu_sim_dbc_tcu_thermal_thm_temp_y_encode(clampd(in->coil_temp_C[1], -204.8, 204.7));
            th.thm_temp_z = tcu_sim_dbc_tcu_thermal_thm_temp_z_encode(clampd(in->coil_temp_C[2], -204.8, 204.7));
            th.thm_supply = tcu_sim_dbc_tcu_thermal_thm_supply_encode(clampd(in->supply_V, 0.0, 40.95));
            memset(out[n].data, 0, 8u);
            tcu_sim_dbc_tcu_thermal_pack(out[n].data, &th, 8u);
            seal(m, &out[n++], TCU_SIM_DBC_TCU_THERMAL_FRAME_ID, TX_THM);
        }
        if (n < max) {
            struct tcu_sim_dbc_tcu_heartbeat_t hb;
            tcu_sim_dbc_tcu_heartbeat_init(&hb);
            uint16_t f = tcu_model_faults(m, t_s);
            hb.t_hb_state = (f & (BLOCKING_LATCHED | F_UNDERV | F_OVERV)) ? 4u : 0u;
            hb.t_hb_boot_count = m->boot_count;
            hb.t_hb_fw_version = m->p.fw_version;
            hb.t_hb_uptime = tcu_sim_dbc_tcu_heartbeat_t_hb_uptime_encode(clampd(t_s - m->t_boot_s, 0.0, 1677721.5));
            memset(out[n].data, 0, 8u);
            tcu_sim_dbc_tcu_heartbeat_pack(out[n].data, &hb, 8u);
            seal(m, &out[n++], TCU_SIM_DBC_TCU_HEARTBEAT_FRAME_ID, TX_HB);
        }
    }
    return n;
}
