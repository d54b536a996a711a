/* Sensor validation, calibration and filtering; see sensors.h. */
#include <string.h>

#include "core/sensors/sensors.h"

AdcsStatus sens_check_vec(const SensCheckParams *p, SensCounters *c, Vec3f x, bool flag,
                          uint64_t t_us, bool have_prev, uint64_t t_prev_us, SensRepeat *rep)
{
    if (!flag) {
        c->invalid_flag++;
        return ADCS_E_INVALID;
    }
    if (have_prev && t_us <= t_prev_us) {
        c->stale++;
        return ADCS_E_STALE;
    }
    if (!v3_is_finite(x)) {
        c->nonfinite++;
        return ADCS_E_NONFINITE;
    }
    for (int i = 0; i < 3; i++) {
        if (adcs_fabsf(x.v[i]) > p->max_abs) {
            c->range++;
            return ADCS_E_RANGE;
        }
    }
    if (p->min_norm > 0.0f && v3_norm(x) < p->min_norm) {
        c->range++;
        return ADCS_E_RANGE;
    }
    if (rep != NULL && p->max_repeats > 0u) {
        /* bitwise comparison: exact repeats only (no float ==) */
        if (rep->have && memcmp(&rep->last, &x, sizeof x) == 0) {
            if (!rep->hold && ++rep->repeats > p->max_repeats) {
                c->frozen++;
                return ADCS_E_RANGE;
            }
        } else {
            rep->repeats = 0u;
        }
        rep->last = x;
        rep->have = true;
    }
    c->accepted++;
    return ADCS_OK;
}

float sens_lpf_gain(float dt_s, float tau_s)
{
    if (!(tau_s > 0.0f) || !(dt_s > 0.0f)) {
        return 1.0f;
    }
    return dt_s / (tau_s + dt_s);
}

/* First-order low-pass step; after a gap (reprime) the filter restarts at the sample. */
static void lpf_step(Vec3f *y, Vec3f x, bool reprime, float dt_s, float tau_s)
{
    *y = reprime ? x : v3_add(*y, v3_scale(v3_sub(x, *y), sens_lpf_gain(dt_s, tau_s)));
}

static bool check_params_ok(const SensCheckParams *c)
{
    return adcs_isfinitef(c->max_abs) && c->max_abs > 0.0f && adcs_isfinitef(c->min_norm) &&
           c->min_norm >= 0.0f && adcs_isfinitef(c->max_gap_s) && c->max_gap_s > 0.0f;
}

/* Shared: validate, decide prime vs blend, update the time stamp.  Returns true if the
 * sample must re-prime the filter. */
static AdcsStatus accept(const SensCheckParams *p, SensCounters *c, SensRepeat *rep, Vec3f x, bool flag,
                         uint64_t t_us, bool primed, uint64_t t_prev_us, bool *reprime,
                         float *dt_s)
{
    AdcsStatus st = sens_check_vec(p, c, x, flag, t_us, primed, t_prev_us, rep);
    if (st != ADCS_OK) {
        return st;
    }
    *dt_s = primed ? (float)(t_us - t_prev_us) * 1.0e-6f : 0.0f;
    *reprime = !primed || *dt_s > p->max_gap_s;
    if (primed && *reprime) {
        c->gaps++;
    }
    return ADCS_OK;
}

AdcsStatus mag_proc_params_check(const MagProcParams *p)
{
    if (!check_params_ok(&p->check) || !v3_is_finite(p->bias_B) || !m3_is_finite(p->scale_B) ||
        !adcs_isfinitef(p->tau_s) || p->tau_s < 0.0f || !adcs_isfinitef(p->jump_T) || p->jump_T < 0.0f ||
        !adcs_isfinitef(p->jump_rate) || p->jump_rate < 0.0f) {
        return ADCS_E_PARAM;
    }
    /* A calibration matrix must keep handedness and be well away from singular. */
    if (!(m3_det(p->scale_B) > 1.0e-3f)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void mag_proc_reset(MagProcState *s)
{
    SensCounters keep = s->cnt; /* counters are telemetry: they survive a filter reset */
    *s = (MagProcState){0};
    s->cnt = keep;
}

/* The last accepted field carried forward over dt by the body rate w: b' = b - dt w x b +
 * dt^2/2 w x (w x b) (second order: at 10 deg/s and dt = 1 s the rest is ~1e-3 |b|). */
static Vec3f field_carried(Vec3f b, Vec3f w, float dt)
{
    Vec3f wb = v3_cross(w, b);
    return v3_add(v3_sub(b, v3_scale(wb, dt)), v3_scale(v3_cross(w, wb), 0.5f * dt * dt));
}

/* True when cal is a spike against the last accepted sample (see mag_proc_update_rate). */
static bool mag_jump(const MagProcState *s, const MagProcParams *p, Vec3f cal, float dt, Vec3f w)
{
    Vec3f pred = field_carried(s->b_cal_B, w, dt);
    float tol = p->jump_T + v3_norm(s->b_cal_B) * p->jump_rate * dt;
    return v3_norm(v3_sub(cal, pred)) > tol;
}

AdcsStatus mag_proc_update_rate(MagProcState *s, const MagProcParams *p, Vec3f raw_B, bool flag,
                                uint64_t t_us, Vec3f omega_B, bool omega_ok)
{
    bool reprime = false;
    float dt = 0.0f;
    AdcsStatus st = accept(&p->check, &s->cnt, &s->rep, raw_B, flag, t_us, s->primed, s->t_us, &reprime, &dt);
    s->gap = false;
    if (st != ADCS_OK) {
        s->valid = false;
        return st;
    }
    Vec3f cal = m3_mulv(p->scale_B, v3_sub(raw_B, p->bias_B));
    bool checked = p->jump_T > 0.0f && omega_ok && !reprime && v3_is_finite(omega_B);
    if (checked && mag_jump(s, p, cal, dt, omega_B) && s->jump_run < p->jump_max) {
        s->jump_run++;
        s->cnt.accepted--; /* counted as accepted by the generic checks, refused here */
        s->cnt.jump++;
        s->valid = false;
        return ADCS_E_RANGE;
    }
    s->jump_run = 0u;
    s->b_cal_B = cal;
    lpf_step(&s->b_B, cal, reprime, dt, p->tau_s);
    s->gap = reprime;
    s->t_us = t_us;
    s->primed = true;
    s->valid = true;
    return ADCS_OK;
}

AdcsStatus mag_proc_update(MagProcState *s, const MagProcParams *p, Vec3f raw_B, bool flag,
                           uint64_t t_us)
{
    return mag_proc_update_rate(s, p, raw_B, flag, t_us, v3_zero(), false);
}

AdcsStatus gyro_proc_params_check(const GyroProcParams *p)
{
    if (!check_params_ok(&p->check) || !v3_is_finite(p->bias_B) || !adcs_isfinitef(p->tau_s) ||
        p->tau_s < 0.0f) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void gyro_proc_reset(GyroProcState *s)
{
    SensCounters keep = s->cnt;
    *s = (GyroProcState){0};
    s->cnt = keep;
}

void gyro_proc_torqued(GyroProcState *s, bool torqued)
{
    s->rep.hold = !torqued;
}

AdcsStatus gyro_proc_update(GyroProcState *s, const GyroProcParams *p, Vec3f raw_B, bool flag,
                            uint64_t t_us)
{
    bool reprime = false;
    float dt = 0.0f;
    AdcsStatus st = accept(&p->check, &s->cnt, &s->rep, raw_B, flag, t_us, s->primed, s->t_us, &reprime, &dt);
    s->gap = false;
    if (st != ADCS_OK) {
        s->valid = false;
        return st;
    }
    Vec3f w = v3_sub(raw_B, p->bias_B);
    lpf_step(&s->omega_B, w, reprime, dt, p->tau_s);
    s->gap = reprime;
    s->t_us = t_us;
    s->primed = true;
    s->valid = true;
    return ADCS_OK;
}

AdcsStatus coil_window_params_check(const CoilWindowParams *p)
{
    if (!adcs_isfinitef(p->period_s) || !(p->period_s > 0.0f) || !adcs_isfinitef(p->settle_s) ||
        p->settle_s < 0.0f || !(p->settle_s < p->period_s) || !adcs_isfinitef(p->on_frac_max) ||
        p->on_frac_max < 0.0f || p->on_frac_max > 1.0f) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

float coil_window_on_time(const CoilWindowParams *p)
{
    float t = p->on_frac_max * p->period_s;
    float lim = p->period_s - p->settle_s;
    if (t > lim) {
        t = lim;
    }
    return t > 0.0f ? t : 0.0f;
}

bool coil_window_sample_clean(const CoilWindowParams *p, float on_time_s, float dt_s)
{
    return dt_s >= on_time_s + p->settle_s && dt_s <= p->period_s;
}

float coil_window_cycle_on_time(const CoilWindowParams *p, float cycle_s, uint32_t phase)
{
    float left = coil_window_on_time(p) - (float)phase * cycle_s;
    if (!(left > 0.0f)) {
        return 0.0f;
    }
    return left < cycle_s ? left : cycle_s;
}
