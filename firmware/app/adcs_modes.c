/* Mode manager; see adcs_modes.h. */
#include "app/adcs_modes.h"

static const char *const k_reason_names[] = {
    "none", "boot", "ground_cmd", "cmd_refused", "safe_hold_done", "rate_low", "rate_high",
    "mag_lost", "gyro_lost", "est_invalid", "act_fault", "wheels_lost", "slew_done", "slew_failed", "params"};

const char *adcs_mode_name(uint8_t mode)
{
    return adcs_io_mode_name(mode);
}

const char *adcs_mode_reason_name(uint8_t reason)
{
    return reason < sizeof k_reason_names / sizeof k_reason_names[0] ? k_reason_names[reason] : "?";
}

static void push(AdcsModeState *s, uint64_t t_us, uint8_t from, uint8_t to, uint8_t reason)
{
    AdcsModeEvent *e = &s->ring[s->n_events % ADCS_MODE_EVENTS];
    e->t_us = t_us;
    e->from = from;
    e->to = to;
    e->reason = reason;
    e->spare = 0u;
    s->n_events++;
    s->last_reason = reason;
}

void adcs_modes_reset(AdcsModeState *s)
{
    *s = (AdcsModeState){0};
    s->mode = ADCS_MODE_SAFE;
    push(s, 0u, ADCS_MODE_SAFE, ADCS_MODE_SAFE, ADCS_REASON_BOOT);
}

void adcs_modes_log(AdcsModeState *s, uint64_t t_us, uint8_t reason)
{
    push(s, t_us, s->mode, s->mode, reason);
}

bool adcs_modes_event(const AdcsModeState *s, uint32_t k, AdcsModeEvent *ev)
{
    if (k >= s->n_events || k >= ADCS_MODE_EVENTS) {
        return false;
    }
    *ev = s->ring[(s->n_events - 1u - k) % ADCS_MODE_EVENTS];
    return true;
}

static void go(AdcsModeState *s, uint64_t t_us, uint8_t to, uint8_t reason)
{
    push(s, t_us, s->mode, to, reason);
    s->mode = to;
    s->t_enter_us = t_us;
    s->cond_active = false;
    s->entered = true;
}

static float secs(uint64_t a, uint64_t b) { return a > b ? (float)(a - b) * 1.0e-6f : 0.0f; }

/* True once `cond` has held continuously for dwell_s. */
static bool dwell(AdcsModeState *s, bool cond, uint64_t t_us, float dwell_s)
{
    if (!cond) {
        s->cond_active = false;
        return false;
    }
    if (!s->cond_active) {
        s->cond_active = true;
        s->t_cond_us = t_us;
    }
    return secs(t_us, s->t_cond_us) >= dwell_s;
}

/* What each mode needs and drives: the preconditions, the fallbacks and the app's actuator
 * choice all read this row instead of comparing mode numbers.
 *                        mag   gyro  att   wheels | coils wheels */
static const AdcsModeSpec k_mode_spec[ADCS_MODE_COUNT] = {
    [ADCS_MODE_SAFE]      = {false, false, false, false, false, false},
    [ADCS_MODE_DETUMBLE]  = {true,  false, false, false, true,  false},
    [ADCS_MODE_STABILIZE] = {true,  true,  true,  false, true,  false},
    [ADCS_MODE_SLEW]      = {true,  true,  true,  true,  true,  true},
    [ADCS_MODE_POINT]     = {true,  true,  true,  true,  true,  true},
};

const AdcsModeSpec *adcs_mode_spec(uint8_t mode)
{
    return mode < (uint8_t)ADCS_MODE_COUNT ? &k_mode_spec[mode] : &k_mode_spec[ADCS_MODE_SAFE];
}

static bool drives_actuators(const AdcsModeSpec *sp) { return sp->coils || sp->wheels; }

static bool preconditions(uint8_t mode, const AdcsModeInputs *in)
{
    if (mode >= (uint8_t)ADCS_MODE_COUNT) {
        return false;
    }
    const AdcsModeSpec *sp = &k_mode_spec[mode];
    return (!sp->needs_mag || in->mag_ok) && (!sp->needs_gyro || in->gyro_ok) &&
           (!sp->needs_att || in->att_valid) && (!sp->needs_wheels || in->wheels_ok) &&
           (!drives_actuators(sp) || !in->act_fault);
}

uint8_t adcs_modes_update(AdcsModeState *s, const AdcsModeParams *p, const AdcsModeInputs *in)
{
    uint64_t t = in->t_us;
    s->entered = false;
    if (!s->primed) {
        s->primed = true;
        s->t_enter_us = t;
    }
    uint8_t m = s->mode;
    const AdcsModeSpec *sp = adcs_mode_spec(m);

    /* Attitude-invalid run length (for the estimator-loss fallback). */
    if (in->att_valid && !in->est_diverged) {
        s->att_bad_active = false;
    } else if (!s->att_bad_active) {
        s->att_bad_active = true;
        s->t_att_bad_us = t;
    }

    /* 1. Faults first, always. */
    if (drives_actuators(sp) && in->act_fault) {
        go(s, t, ADCS_MODE_SAFE, ADCS_REASON_ACT_FAULT);
        return s->mode;
    }
    if (sp->needs_mag && !in->mag_ok) {
        go(s, t, ADCS_MODE_SAFE, ADCS_REASON_MAG_LOST);
        return s->mode;
    }
    if (sp->needs_gyro && !in->gyro_ok) {
        go(s, t, ADCS_MODE_DETUMBLE, ADCS_REASON_GYRO_LOST);
        return s->mode;
    }
    if (sp->needs_att && (in->est_diverged || (s->att_bad_active && secs(t, s->t_att_bad_us) >= p->est_loss_s))) {
        go(s, t, ADCS_MODE_DETUMBLE, ADCS_REASON_EST_INVALID);
        return s->mode;
    }
    if (sp->needs_wheels && !in->wheels_ok) {
        go(s, t, in->att_valid ? ADCS_MODE_STABILIZE : ADCS_MODE_DETUMBLE, ADCS_REASON_WHEELS_LOST);
        return s->mode;
    }

    /* 2. Ground command. */
    if (in->cmd_mode != ADCS_MODE_NONE) {
        if (preconditions(in->cmd_mode, in)) {
            go(s, t, in->cmd_mode, ADCS_REASON_GROUND_CMD);
        } else {
            push(s, t, m, m, ADCS_REASON_CMD_REFUSED);
        }
        return s->mode;
    }

    /* 3. Slew outcome (not gated by auto: it is the end of a commanded manoeuvre). */
    if (m == ADCS_MODE_SLEW && in->slew_done) {
        go(s, t, ADCS_MODE_POINT, ADCS_REASON_SLEW_DONE);
        return s->mode;
    }
    if (m == ADCS_MODE_SLEW && in->slew_failed) {
        go(s, t, ADCS_MODE_POINT, ADCS_REASON_SLEW_FAILED);
        return s->mode;
    }

    if (!p->autonomous) {
        return s->mode;
    }
    /* 4. Autonomous rate-driven transitions with hysteresis (two thresholds) and dwell. */
    switch (m) {
    case ADCS_MODE_SAFE:
        if (secs(t, s->t_enter_us) >= p->safe_hold_s && preconditions(ADCS_MODE_DETUMBLE, in)) {
            go(s, t, ADCS_MODE_DETUMBLE, ADCS_REASON_SAFE_HOLD_DONE);
        }
        break;
    case ADCS_MODE_DETUMBLE: {
        bool low = in->gyro_ok && in->rate >= 0.0f && in->rate < p->rate_low;
        if (dwell(s, low, t, p->dwell_s) && preconditions(ADCS_MODE_STABILIZE, in)) {
            go(s, t, ADCS_MODE_STABILIZE, ADCS_REASON_RATE_LOW);
        }
        break;
    }
    case ADCS_MODE_STABILIZE:
    case ADCS_MODE_POINT: {
        bool high = in->rate > p->rate_high;
        if (dwell(s, high, t, p->dwell_s)) {
            go(s, t, ADCS_MODE_DETUMBLE, ADCS_REASON_RATE_HIGH);
        }
        break;
    }
    default:
        break;
    }
    return s->mode;
}
