/* Firmware-side TCU link manager (see tcu_link.h). */
#include "proto/tcu_link.h"

#include <math.h>
#include <string.h>

#include "proto/tcu_e2e.h"

void tcu_link_params_default(TcuLinkParams *p)
{
    p->tlm_timeout_us = 300000u;  /* 3 missed 10 Hz statuses */
    p->hb_timeout_us = 1500000u;  /* 3 missed 2 Hz heartbeats */
    p->max_counter_delta = 3u;
    p->max_ack_misses = 3u;
    p->max_on_time_s = 0.08f;     /* 10 Hz cycle: 80 ms actuation ... */
    p->meas_win_delay_s = 0.08f;  /* ... then coils off for the next magnetometer sample */
    p->meas_win_len_s = 0.02f;
    /* Command timeout and E2E errors seen by the unit are reported, not blocking: the unit has
     * already switched its coils off for them. */
    p->fault_mask = (uint16_t)(0xFFFFu & ~(TCU_FAULT_CMD_TIMEOUT | TCU_FAULT_CMD_E2E));
    p->send_wheels = true;
}

static bool in_range(float x, float lo, float hi)
{
    return isfinite(x) && x >= lo && x <= hi;
}

AdcsStatus tcu_link_params_check(const TcuLinkParams *p)
{
    if (p == NULL) {
        return ADCS_E_PARAM;
    }
    if (!isfinite(p->max_on_time_s) || !isfinite(p->meas_win_delay_s) ||
        !isfinite(p->meas_win_len_s)) {
        return ADCS_E_NONFINITE;
    }
    if (p->tlm_timeout_us == 0u || p->hb_timeout_us == 0u || p->max_counter_delta == 0u ||
        p->max_counter_delta > 7u || p->max_ack_misses == 0u ||
        !in_range(p->max_on_time_s, 0.0f, TCU_ON_TIME_MAX_S) ||
        !in_range(p->meas_win_delay_s, 0.0f, TCU_MEAS_WIN_MAX_S) ||
        !in_range(p->meas_win_len_s, 0.0f, TCU_MEAS_WIN_MAX_S)) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

void tcu_link_reset(TcuLinkState *s)
{
    memset(s, 0, sizeof(*s));
    s->faults = TCU_LINK_F_NOT_ALIVE;
    s->faults_latched = TCU_LINK_F_NOT_ALIVE;
}

static void count(TcuLinkCounters *c, TcuFrameCheck r)
{
    switch (r) {
    case TCU_FRAME_OK: c->rx_ok++; break;
    case TCU_FRAME_BAD_ID: c->rx_bad_id++; break;
    case TCU_FRAME_BAD_FLAGS: c->rx_bad_flags++; break;
    case TCU_FRAME_BAD_DLC: c->rx_bad_dlc++; break;
    case TCU_FRAME_BAD_CRC: c->rx_bad_crc++; break;
    case TCU_FRAME_BAD_RANGE: c->rx_bad_range++; break;
    case TCU_FRAME_REPEATED: c->rx_repeated++; break;
    case TCU_FRAME_STALE: c->rx_stale++; break;
    default: c->rx_bad_id++; break;
    }
}

static void note_ack(TcuLinkState *s)
{
    if (s->ack_n == 0u) {
        return; /* nothing sent yet: nothing to acknowledge */
    }
    for (uint8_t i = 0; i < s->ack_n; i++) {
        if (s->ack_hist[i] == s->status.ack_counter) {
            s->ack_misses = 0u;
            return;
        }
    }
    if (s->ack_misses < 255u) {
        s->ack_misses++;
    }
}

TcuFrameCheck tcu_link_rx(TcuLinkState *s, const TcuLinkParams *p, const CanFrame *f,
                          uint64_t t_us)
{
    if (s == NULL || p == NULL) {
        return TCU_FRAME_BAD_ID;
    }
    if (f == NULL) {
        s->cnt.rx_bad_id++;
        s->rx_error_cycle = true;
        return TCU_FRAME_BAD_ID;
    }
    TcuFrameCheck r;
    int idx = -1;
    uint8_t ctr = 0u;
    TcuCoilCurrentMsg cur;
    TcuStatusMsg sts;
    TcuThermalMsg thm;
    TcuWheelSpeedMsg spd;
    TcuHeartbeatMsg hb;
    if ((f->flags & (CAN_FLAG_EXT | CAN_FLAG_RTR | CAN_FLAG_ERR)) != 0u) {
        r = TCU_FRAME_BAD_FLAGS; /* before the id: an extended 0x200 is not our frame */
    } else {
        switch (f->id) {
        case TCU_ID_COIL_CURRENT:
            idx = TCU_RX_CURRENT;
            r = tcu_unpack_coil_current(f, &cur, &ctr);
            break;
        case TCU_ID_STATUS:
            idx = TCU_RX_STATUS;
            r = tcu_unpack_status(f, &sts, &ctr);
            break;
        case TCU_ID_THERMAL:
            idx = TCU_RX_THERMAL;
            r = tcu_unpack_thermal(f, &thm, &ctr);
            break;
        case TCU_ID_WHL_SPEED:
            idx = TCU_RX_SPEED;
            r = tcu_unpack_wheel_speed(f, &spd, &ctr);
            break;
        case TCU_ID_TCU_HEARTBEAT:
            idx = TCU_RX_HEARTBEAT;
            r = tcu_unpack_tcu_heartbeat(f, &hb, &ctr);
            break;
        default:
            r = TCU_FRAME_BAD_ID;
            break;
        }
    }
    if (r == TCU_FRAME_OK && idx >= 0) {
        TcuRxTrack *tr = &s->rx[idx];
        if (tr->seen) {
            TcuCounterCheck cc = tcu_e2e_counter_check(tr->last_ctr, ctr, p->max_counter_delta);
            if (cc == TCU_CTR_REPEATED) {
                r = TCU_FRAME_REPEATED;
            } else if (cc == TCU_CTR_STALE) {
                /* Re-synchronise on this counter (a rebooted unit), but do not use the data. */
                tr->last_ctr = ctr;
                r = TCU_FRAME_STALE;
            }
        }
    }
    count(&s->cnt, r);
    if (r != TCU_FRAME_OK) {
        s->rx_error_cycle = true;
        return r;
    }
    TcuRxTrack *tr = &s->rx[idx];
    tr->seen = true;
    tr->last_ctr = ctr;
    tr->t_us = t_us;
    switch (idx) {
    case TCU_RX_CURRENT: s->current = cur; break;
    case TCU_RX_STATUS:
        s->status = sts;
        note_ack(s);
        break;
    case TCU_RX_THERMAL: s->thermal = thm; break;
    case TCU_RX_SPEED: s->speed = spd; break;
    default: s->heartbeat = hb; break;
    }
    return TCU_FRAME_OK;
}

AdcsStatus tcu_link_request(TcuLinkState *s, uint8_t command)
{
    if (s == NULL) {
        return ADCS_E_PARAM;
    }
    if (command == TCU_CTL_NOP || command > TCU_CTL_CLEAR_FAULTS) {
        return ADCS_E_RANGE;
    }
    s->control_pending = command;
    return ADCS_OK;
}

/* Age of an event; a clock that went backwards counts as infinitely old (safe side). */
static uint64_t age_us(uint64_t now, uint64_t then)
{
    return now >= then ? now - then : UINT64_MAX;
}

static uint8_t next_ctr(TcuLinkState *s, int tx)
{
    uint8_t c = s->tx_ctr[tx];
    s->tx_ctr[tx] = (uint8_t)((c + 1u) & 0x0Fu);
    return c;
}

/* Validates the application command; a NaN anywhere gives the safe (all-off) command. */
static bool coil_cmd_sane(const TcuCoilCmdMsg *c, const TcuLinkParams *p, TcuCoilCmdMsg *out,
                          bool *saturated)
{
    memset(out, 0, sizeof(*out));
    *saturated = false;
    for (int k = 0; k < 3; k++) {
        if (!isfinite(c->duty[k])) {
            return false;
        }
    }
    if (!isfinite(c->on_time_s)) {
        return false;
    }
    for (int k = 0; k < 3; k++) {
        float d = c->duty[k];
        if (d > TCU_DUTY_MAX || d < -TCU_DUTY_MAX) {
            *saturated = true;
            d = d > 0.0f ? TCU_DUTY_MAX : -TCU_DUTY_MAX;
        }
        out->duty[k] = c->enable[k] ? d : 0.0f;
        out->enable[k] = c->enable[k];
    }
    float on = c->on_time_s;
    if (on < 0.0f) {
        *saturated = true; /* a negative duration is a bad command */
        on = 0.0f;
    } else if (on > p->max_on_time_s) {
        on = p->max_on_time_s; /* policy cap, not an error: the unit stops by itself */
    }
    out->on_time_s = on;
    return true;
}

/* The link's health flags at t_us (the receive-error flag is this cycle's and is consumed). */
static uint16_t link_health(TcuLinkState *s, const TcuLinkParams *p, uint64_t t_us)
{
    uint16_t f = 0u;
    const TcuRxTrack *st = &s->rx[TCU_RX_STATUS];
    if (!st->seen) {
        f |= TCU_LINK_F_NOT_ALIVE;
    }
    if (age_us(t_us, st->seen ? st->t_us : s->t_start_us) > p->tlm_timeout_us) {
        f |= TCU_LINK_F_TLM_TIMEOUT;
    }
    if (st->seen && (f & TCU_LINK_F_TLM_TIMEOUT) == 0u &&
        (s->status.faults & p->fault_mask) != 0u) {
        f |= TCU_LINK_F_UNIT_FAULT;
    }
    const TcuRxTrack *hb = &s->rx[TCU_RX_HEARTBEAT];
    if (age_us(t_us, hb->seen ? hb->t_us : s->t_start_us) > p->hb_timeout_us) {
        f |= TCU_LINK_F_HB_TIMEOUT;
    }
    if (s->ack_misses >= p->max_ack_misses) {
        f |= TCU_LINK_F_NO_ACK;
    }
    if (s->rx_error_cycle) {
        f |= TCU_LINK_F_RX_ERROR;
        s->rx_error_cycle = false;
    }
    return f;
}

/* The coil command sent this cycle: the application's, cleaned, while the unit is healthy;
 * otherwise all off.  A bad application command sets TCU_LINK_F_BAD_CMD in *f. */
static TcuCoilCmdMsg coil_command(TcuLinkState *s, const TcuLinkParams *p, const TcuCoilCmdMsg *coil,
                                  bool healthy, uint16_t *f)
{
    TcuCoilCmdMsg cmd;
    memset(&cmd, 0, sizeof(cmd));
    if (coil != NULL) {
        bool sat = false;
        TcuCoilCmdMsg clean;
        bool sane = coil_cmd_sane(coil, p, &clean, &sat);
        if (!sane || sat) {
            *f = (uint16_t)(*f | TCU_LINK_F_BAD_CMD);
            s->cnt.bad_cmd++;
        }
        if (sane && healthy) {
            cmd = clean;
        }
    }
    bool safe = true;
    for (int k = 0; k < 3; k++) {
        if (cmd.enable[k] && cmd.on_time_s > 0.0f) {
            safe = false;
        }
    }
    if (safe) {
        s->cnt.safe_cycles++;
    }
    return cmd;
}

/* This cycle's flags become the link's; rising timeouts and unit faults are counted. */
static void set_faults(TcuLinkState *s, uint16_t f)
{
    if ((f & TCU_LINK_F_TLM_TIMEOUT) != 0u && (s->faults & TCU_LINK_F_TLM_TIMEOUT) == 0u) {
        s->cnt.tlm_timeouts++;
    }
    if ((f & TCU_LINK_F_UNIT_FAULT) != 0u && (s->faults & TCU_LINK_F_UNIT_FAULT) == 0u) {
        s->cnt.unit_faults++;
    }
    s->faults = f;
    s->faults_latched = (uint16_t)(s->faults_latched | f);
}

static void send_coil_cmd(TcuLinkState *s, const TcuCoilCmdMsg *cmd, CanFrame *frame)
{
    uint8_t c = next_ctr(s, TCU_TX_COIL);
    (void)tcu_pack_coil_cmd(cmd, c, frame);
    /* Remember the counter so the unit's acknowledge can be matched. */
    memmove(&s->ack_hist[1], &s->ack_hist[0], TCU_LINK_ACK_DEPTH - 1u);
    s->ack_hist[0] = c;
    if (s->ack_n < TCU_LINK_ACK_DEPTH) {
        s->ack_n++;
    }
}

/* The wheel command (zero while the unit is not healthy); one that does not pack is a bad
 * command. */
static void send_wheel_cmd(TcuLinkState *s, const TcuWheelCmdMsg *wheel, bool healthy, CanFrame *frame)
{
    TcuWheelCmdMsg w;
    memset(&w, 0, sizeof(w));
    if (wheel != NULL && healthy) {
        w = *wheel;
    }
    AdcsStatus ws = tcu_pack_wheel_cmd(&w, next_ctr(s, TCU_TX_WHEEL), frame);
    if (ws != ADCS_OK) {
        s->faults |= TCU_LINK_F_BAD_CMD;
        s->faults_latched |= TCU_LINK_F_BAD_CMD;
        s->cnt.bad_cmd++;
    }
}

size_t tcu_link_cycle(TcuLinkState *s, const TcuLinkParams *p, uint64_t t_us,
                      const TcuCoilCmdMsg *coil, const TcuWheelCmdMsg *wheel, uint8_t mode,
                      CanFrame *out, size_t max_out)
{
    if (s == NULL || p == NULL || out == NULL) {
        return 0u;
    }
    if (!s->started) {
        s->started = true;
        s->t_start_us = t_us;
    }
    s->t_last_us = t_us;

    uint16_t f = link_health(s, p, t_us);
    bool healthy = (f & TCU_LINK_F_UNHEALTHY) == 0u;
    TcuCoilCmdMsg cmd = coil_command(s, p, coil, healthy, &f);
    set_faults(s, f);

    /* Frames in a fixed order, as many as fit: sync, coils, control, wheels, heartbeat. */
    size_t n = 0u;
    if (n < max_out) {
        TcuSyncMsg sy = {s->sync_seq, p->meas_win_delay_s, p->meas_win_len_s};
        (void)tcu_pack_sync(&sy, next_ctr(s, TCU_TX_SYNC), &out[n++]);
        s->sync_seq++;
    }
    if (n < max_out) {
        send_coil_cmd(s, &cmd, &out[n++]);
    }
    s->last_sent = cmd;
    if (s->control_pending != TCU_CTL_NOP && n < max_out) {
        TcuControlMsg ctl = {s->control_pending,
                             s->control_pending == TCU_CTL_RESET ? TCU_CTL_RESET_KEY : 0u};
        (void)tcu_pack_control(&ctl, next_ctr(s, TCU_TX_CONTROL), &out[n++]);
        s->control_pending = TCU_CTL_NOP;
    }
    if (p->send_wheels && n < max_out) {
        send_wheel_cmd(s, wheel, healthy, &out[n++]);
    }
    if (n < max_out) {
        TcuAdcsHeartbeatMsg ah;
        ah.mode = mode;
        ah.link_faults = s->faults;
        ah.uptime_s = (float)(age_us(t_us, s->t_start_us) / 100000u) * 0.1f;
        (void)tcu_pack_adcs_heartbeat(&ah, next_ctr(s, TCU_TX_HEARTBEAT), &out[n++]);
    }
    s->cnt.tx_frames += (uint32_t)n;
    return n;
}

void tcu_link_telemetry(const TcuLinkState *s, const TcuLinkParams *p, uint64_t t_us,
                        TcuLinkTelemetry *out)
{
    memset(out, 0, sizeof(*out));
    if (s == NULL || p == NULL) {
        return;
    }
    out->current_fresh = s->rx[TCU_RX_CURRENT].seen &&
                         age_us(t_us, s->rx[TCU_RX_CURRENT].t_us) <= p->tlm_timeout_us;
    out->thermal_fresh = s->rx[TCU_RX_THERMAL].seen &&
                         age_us(t_us, s->rx[TCU_RX_THERMAL].t_us) <= 5u * p->tlm_timeout_us;
    out->speed_fresh = s->rx[TCU_RX_SPEED].seen &&
                       age_us(t_us, s->rx[TCU_RX_SPEED].t_us) <= p->tlm_timeout_us;
    for (int k = 0; k < 3; k++) {
        /* Stale values read as zero so nothing downstream trusts them by accident. */
        out->coil_current_A[k] = out->current_fresh ? s->current.current_A[k] : 0.0f;
        out->coil_temp_C[k] = out->thermal_fresh ? s->thermal.temp_C[k] : 0.0f;
        out->wheel_speed_rad_s[k] = out->speed_fresh ? s->speed.speed_rad_s[k] : 0.0f;
    }
    out->supply_V = out->thermal_fresh ? s->thermal.supply_V : 0.0f;
    out->tcu_faults = s->status.faults;
    out->tcu_state = s->status.state;
    out->link_faults = s->faults;
    out->healthy = (s->faults & TCU_LINK_F_UNHEALTHY) == 0u;
}
