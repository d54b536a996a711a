/* Mode manager; see adcs_modes.h. */
#include "app/adcs_modes.h"

static const char *const k_reason_names[] = {
    "none", "boot", "ground_cmd", "cmd_refused", "safe_hold_done", "rate_low", "rate_high",
    "mag_lost", "gyro_lost", "est_invalid", "act_fault", "wheels_lost", "slew_done", "slew_failed", "params",
    "mag_norm", "wheel_fault", "tcu_lost"};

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

/* What each mode needs and drives, and how it leaves by itself: the preconditions, the
 * fallbacks, the autonomous rules and the app's actuator choice all read this row instead
 * of comparing mode numbers.
 *                        mag   gyro  att   wheels | coils wheels | rule                  next */
static const AdcsModeSpec k_mode_spec[] = {
    [ADCS_MODE_SAFE]      = {false, false, false, false, false, false,
                             ADCS_MODE_RULE_SAFE_HOLD, ADCS_MODE_DETUMBLE},
    [ADCS_MODE_DETUMBLE]  = {true,  false, false, false, true,  false,
                             ADCS_MODE_RULE_RATE_LOW,  ADCS_MODE_STABILIZE},
    [ADCS_MODE_STABILIZE] = {true,  true,  true,  false, true,  false,
                             ADCS_MODE_RULE_RATE_HIGH, ADCS_MODE_DETUMBLE},
    [ADCS_MODE_SLEW]      = {true,  true,  true,  true,  true,  true,
                             ADCS_MODE_RULE_SLEW_END,  ADCS_MODE_POINT},
    [ADCS_MODE_POINT]     = {true,  true,  true,  true,  true,  true,
                             ADCS_MODE_RULE_RATE_HIGH, ADCS_MODE_DETUMBLE},
};
ADCS_MODE_ROWS_CHECK(spec, k_mode_spec);
/* Not a mode (never entered: a command for it is refused): SAFE's needs, no way out. */
static const AdcsModeSpec k_unknown_spec = {false, false, false, false, false, false,
                                            ADCS_MODE_RULE_NONE, ADCS_MODE_SAFE};

const AdcsModeSpec *adcs_mode_spec(uint8_t mode)
{
    return mode < (uint8_t)ADCS_MODE_COUNT ? &k_mode_spec[mode] : &k_unknown_spec;
}

static bool drives_actuators(const AdcsModeSpec *sp) { return sp->coils || sp->wheels; }

static bool preconditions(uint8_t mode, const AdcsModeInputs *in)
{
    if (mode >= (uint8_t)ADCS_MODE_COUNT) {
        return false;
    }
    const AdcsModeSpec *sp = &k_mode_spec[mode];
    return (!sp->needs_mag || in->mag_ok) && (!sp->needs_gyro || in->gyro_ok) &&
           (!sp->needs_att || (in->att_valid && !in->mag_norm_bad)) &&
           (!sp->needs_wheels || (in->wheels_ok && !in->wheel_fault)) &&
           (!drives_actuators(sp) || (!in->act_fault && !in->tcu_lost));
}

/* Start of a cycle: nothing entered yet; the first call's time is the boot mode's entry. */
static void begin_cycle(AdcsModeState *s, uint64_t t)
{
    s->entered = false;
    if (!s->primed) {
        s->primed = true;
        s->t_enter_us = t;
    }
}

/* Attitude-invalid run length (for the estimator-loss fallback). */
static void track_attitude_loss(AdcsModeState *s, const AdcsModeInputs *in, uint64_t t)
{
    if (in->att_valid && !in->est_diverged) {
        s->att_bad_active = false;
    } else if (!s->att_bad_active) {
        s->att_bad_active = true;
        s->t_att_bad_us = t;
    }
}

/* The estimate is lost: diverged, or the attitude invalid for est_loss_s. */
static bool estimate_lost(const AdcsModeState *s, const AdcsModeParams *p,
                          const AdcsModeInputs *in, uint64_t t)
{
    return in->est_diverged || (s->att_bad_active && secs(t, s->t_att_bad_us) >= p->est_loss_s);
}

/* 1. Faults first, always: the first of the mode's needs that is lost picks the fallback.
 * True if one was taken. */
static bool fault_fallback(AdcsModeState *s, const AdcsModeParams *p, const AdcsModeInputs *in,
                           const AdcsModeSpec *sp, uint64_t t)
{
    uint8_t to, reason;
    if (drives_actuators(sp) && in->act_fault) {
        to = ADCS_MODE_SAFE;
        reason = ADCS_REASON_ACT_FAULT;
    } else if (drives_actuators(sp) && in->tcu_lost) {
        to = ADCS_MODE_SAFE;
        reason = ADCS_REASON_TCU_LOST;
    } else if (sp->needs_mag && !in->mag_ok) {
        to = ADCS_MODE_SAFE;
        reason = ADCS_REASON_MAG_LOST;
    } else if (sp->needs_gyro && !in->gyro_ok) {
        to = ADCS_MODE_DETUMBLE;
        reason = ADCS_REASON_GYRO_LOST;
    } else if (sp->needs_att && in->mag_norm_bad) {
        to = ADCS_MODE_DETUMBLE;
        reason = ADCS_REASON_MAG_NORM;
    } else if (sp->needs_att && estimate_lost(s, p, in, t)) {
        to = ADCS_MODE_DETUMBLE;
        reason = ADCS_REASON_EST_INVALID;
    } else if (sp->needs_wheels && in->wheel_fault) {
        to = in->att_valid ? ADCS_MODE_STABILIZE : ADCS_MODE_DETUMBLE;
        reason = ADCS_REASON_WHEEL_FAULT;
    } else if (sp->needs_wheels && !in->wheels_ok) {
        to = in->att_valid ? ADCS_MODE_STABILIZE : ADCS_MODE_DETUMBLE;
        reason = ADCS_REASON_WHEELS_LOST;
    } else {
        return false;
    }
    go(s, t, to, reason);
    return true;
}

/* 2. Ground command: accepted if the commanded mode's preconditions hold, else refused and
 * logged (mode unchanged).  True if there was one. */
static bool ground_command(AdcsModeState *s, const AdcsModeInputs *in, uint64_t t)
{
    if (in->cmd_mode == ADCS_MODE_NONE) {
        return false;
    }
    if (preconditions(in->cmd_mode, in)) {
        go(s, t, in->cmd_mode, ADCS_REASON_GROUND_CMD);
    } else {
        push(s, t, s->mode, s->mode, ADCS_REASON_CMD_REFUSED);
    }
    return true;
}

/* 3. Slew outcome (not gated by auto: it is the end of a commanded manoeuvre). */
static bool slew_outcome(AdcsModeState *s, const AdcsModeInputs *in, const AdcsModeSpec *sp,
                         uint64_t t)
{
    if (sp->rule != (uint8_t)ADCS_MODE_RULE_SLEW_END || !(in->slew_done || in->slew_failed)) {
        return false;
    }
    go(s, t, sp->next, in->slew_done ? ADCS_REASON_SLEW_DONE : ADCS_REASON_SLEW_FAILED);
    return true;
}

/* 4. Autonomous rate-driven transitions with hysteresis (two thresholds) and dwell. */
static void auto_transition(AdcsModeState *s, const AdcsModeParams *p, const AdcsModeInputs *in,
                            const AdcsModeSpec *sp, uint64_t t)
{
    switch (sp->rule) {
    case ADCS_MODE_RULE_SAFE_HOLD:
        if (secs(t, s->t_enter_us) >= p->safe_hold_s && preconditions(sp->next, in)) {
            go(s, t, sp->next, ADCS_REASON_SAFE_HOLD_DONE);
        }
        break;
    case ADCS_MODE_RULE_RATE_LOW: {
        bool low = in->gyro_ok && in->rate >= 0.0f && in->rate < p->rate_low;
        if (dwell(s, low, t, p->dwell_s) && preconditions(sp->next, in)) {
            go(s, t, sp->next, ADCS_REASON_RATE_LOW);
        }
        break;
    }
    case ADCS_MODE_RULE_RATE_HIGH: {
        bool high = in->rate > p->rate_high;
        if (dwell(s, high, t, p->dwell_s)) {
            go(s, t, sp->next, ADCS_REASON_RATE_HIGH);
        }
        break;
    }
    default:
        break;
    }
}

uint8_t adcs_modes_update(AdcsModeState *s, const AdcsModeParams *p, const AdcsModeInputs *in)
{
    uint64_t t = in->t_us;
    begin_cycle(s, t);
    const AdcsModeSpec *sp = adcs_mode_spec(s->mode);
    track_attitude_loss(s, in, t);
    if (!fault_fallback(s, p, in, sp, t) && !ground_command(s, in, t) &&
        !slew_outcome(s, in, sp, t) && p->autonomous) {
        auto_transition(s, p, in, sp, t);
    }
    return s->mode;
}
