/* The parameter table; see adcs_params.h. */
#include <math.h>
#include <string.h>

#include "app/adcs_params.h"
#include "core/control/bdot.h"
#include "core/math/adcs_math.h"

#define ADCS_MU_EARTH 3.986004418e14f /* [m^3/s^2] */

static const AdcsParamInfo k_table[] = {
#ifdef ADCS_PARAMS_NO_DOC /* target images: the descriptions stay on the ground (~4 KiB) */
#define ADCS_PARAM_DOC(doc) ""
#else
#define ADCS_PARAM_DOC(doc) doc
#endif
#define ADCS_PARAM_ROW(f, n, u, k, lo, hi, d, doc) {n, u, ADCS_PARAM_##k, lo, hi, d, offsetof(AdcsParams, f), ADCS_PARAM_DOC(doc)},
    ADCS_PARAM_TABLE(ADCS_PARAM_ROW)
#undef ADCS_PARAM_ROW
};
#define N_PARAMS ((int)(sizeof k_table / sizeof k_table[0]))

static float *slot(AdcsParams *p, size_t off) { return (float *)(void *)((unsigned char *)p + off); }
static float get(const AdcsParams *p, size_t off)
{
    float v;
    memcpy(&v, (const unsigned char *)p + off, sizeof v);
    return v;
}

int adcs_params_count(void) { return N_PARAMS; }

const AdcsParamInfo *adcs_params_info(int index)
{
    return (index >= 0 && index < N_PARAMS) ? &k_table[index] : NULL;
}

int adcs_params_index(const char *name)
{
    if (name == NULL) {
        return -1;
    }
    for (int i = 0; i < N_PARAMS; i++) {
        if (strcmp(k_table[i].name, name) == 0) {
            return i;
        }
    }
    return -1;
}

const AdcsParamInfo *adcs_params_find(const char *name)
{
    return adcs_params_info(adcs_params_index(name));
}

void adcs_params_default(AdcsParams *p)
{
    for (int i = 0; i < N_PARAMS; i++) {
        *slot(p, k_table[i].offset) = k_table[i].def;
    }
}

static AdcsStatus fail(AdcsParamError *err, AdcsStatus code, const char *name, float value, const char *why)
{
    if (err != NULL) {
        err->code = code;
        err->name = name;
        err->value = value;
        err->why = why;
    }
    return code;
}

static bool is_whole(float v) { return floorf(v) <= v && floorf(v) >= v; }

static AdcsStatus check_one(const AdcsParamInfo *in, float v, AdcsParamError *err)
{
    if (!adcs_isfinitef(v)) {
        return fail(err, ADCS_E_NONFINITE, in->name, v, "not finite");
    }
    if (v < in->min || v > in->max) {
        return fail(err, ADCS_E_RANGE, in->name, v, "outside [min, max]");
    }
    if (in->kind != ADCS_PARAM_REAL && !is_whole(v)) {
        return fail(err, ADCS_E_PARAM, in->name, v, "must be a whole number");
    }
    if (in->kind == ADCS_PARAM_BOOL && (v < 0.0f || v > 1.0f)) {
        return fail(err, ADCS_E_PARAM, in->name, v, "must be 0 or 1");
    }
    return ADCS_OK;
}

float adcs_params_orbit_rate(const AdcsParams *p)
{
    float a = p->orbit_sma_m;
    return sqrtf(ADCS_MU_EARTH / a) / a;
}

void adcs_params_est_orbit(const AdcsParams *p, EstOrbitParams *o)
{
    const float deg = 0.017453292519943295f; /* as adcs_app.c DEG: the same float */
    o->a_m = p->orbit_sma_m;
    o->e = p->orbit_ecc;
    o->i_rad = p->orbit_inc_deg * deg;
    o->raan_rad = p->orbit_raan_deg * deg;
    o->argp_rad = p->orbit_argp_deg * deg;
    o->m0_rad = p->orbit_ma0_deg * deg;
    o->j2 = adcs_param_flag(p->orbit_j2);
    /* JD -> microseconds since J2000.0 (JD 2451545.0), whole days and fraction kept apart.
     * Conversions go through 32-bit integers: float -> 64-bit casts pull libgcc's
     * double-precision helpers into the flight image (the values fit: validated ranges). */
    int64_t days = (int64_t)(int32_t)p->orbit_epoch_jd_day - 2451545;
    o->epoch_j2000_us = days * 86400000000LL + (int64_t)(int32_t)(p->orbit_epoch_jd_frac * 86400.0f) * 1000000LL;
    o->epoch_t_us = (uint64_t)(uint32_t)p->orbit_epoch_t_s * 1000000u;
}

float adcs_params_bdot_gain(const AdcsParams *p)
{
    if (p->bdot_gain > 0.0f) {
        return p->bdot_gain;
    }
    float jmin = fminf(p->sc_j_xx, fminf(p->sc_j_yy, p->sc_j_zz));
    return bdot_gain_avanzini(adcs_params_orbit_rate(p), p->bdot_xi_m_deg * (ADCS_PI_F / 180.0f), jmin);
}

AdcsStatus adcs_params_validate(const AdcsParams *p, AdcsParamError *err)
{
    fail(err, ADCS_OK, "", 0.0f, "ok");
    for (int i = 0; i < N_PARAMS; i++) {
        AdcsStatus st = check_one(&k_table[i], get(p, k_table[i].offset), err);
        if (st != ADCS_OK) {
            return st;
        }
    }
    /* Cross-checks. */
    if (!(p->mtq_period_s >= p->cycle_period_s)) {
        return fail(err, ADCS_E_PARAM, "mtq.period_s", p->mtq_period_s, "must be at least cycle.period_s");
    }
    if (!(p->mtq_settle_s < p->mtq_period_s)) {
        return fail(err, ADCS_E_PARAM, "mtq.settle_s", p->mtq_settle_s, "must be shorter than mtq.period_s");
    }
    if (!(p->mode_rate_high_deg_s > p->mode_rate_low_deg_s)) {
        return fail(err, ADCS_E_PARAM, "mode.rate_high_deg_s", p->mode_rate_high_deg_s,
                    "must exceed mode.rate_low_deg_s (hysteresis)");
    }
    if (!(p->coil_deadband < p->coil_duty_max)) {
        return fail(err, ADCS_E_PARAM, "coil.deadband", p->coil_deadband, "must be below coil.duty_max");
    }
    if (!(p->sens_max_gap_s > 1.5f * p->mtq_period_s)) {
        return fail(err, ADCS_E_PARAM, "sens.max_gap_s", p->sens_max_gap_s,
                    "must exceed 1.5 mtq.period_s (the magnetometer is read once per magnetic period)");
    }
    Mat3f S = {{{p->mag_s11, p->mag_s12, p->mag_s13}, {p->mag_s21, p->mag_s22, p->mag_s23},
                {p->mag_s31, p->mag_s32, p->mag_s33}}};
    if (!(m3_det(S) > 1.0e-3f)) {
        return fail(err, ADCS_E_PARAM, "mag.s11", p->mag_s11, "scale matrix singular or a reflection");
    }
    /* Inertia tensor positive definite (leading principal minors). */
    float m1 = p->sc_j_xx, m2 = p->sc_j_xx * p->sc_j_yy - p->sc_j_xy * p->sc_j_xy;
    Mat3f J = {{{p->sc_j_xx, p->sc_j_xy, p->sc_j_xz}, {p->sc_j_xy, p->sc_j_yy, p->sc_j_yz},
                {p->sc_j_xz, p->sc_j_yz, p->sc_j_zz}}};
    if (!(m1 > 0.0f) || !(m2 > 0.0f) || !(m3_det(J) > 0.0f)) {
        return fail(err, ADCS_E_PARAM, "sc.j_xy", p->sc_j_xy, "inertia tensor not positive definite");
    }
    float an = sqrtf(p->slew_axis_x * p->slew_axis_x + p->slew_axis_y * p->slew_axis_y +
                     p->slew_axis_z * p->slew_axis_z);
    if (!(an > 0.1f)) {
        return fail(err, ADCS_E_PARAM, "slew.axis_x", p->slew_axis_x, "target axis has no direction (norm < 0.1)");
    }
    if (p->wheel_mu * p->wheel_u_max > 1.5f * p->wheel_speed_max) {
        /* a full-voltage steady state far beyond the speed limit means mu or a limit is wrong */
        return fail(err, ADCS_E_PARAM, "wheel.mu", p->wheel_mu, "mu * u_max exceeds 1.5 wheel.speed_max");
    }
    if (!(p->orbit_sma_m * (1.0f - p->orbit_ecc) > 6.5e6f)) {
        return fail(err, ADCS_E_PARAM, "orbit.ecc", p->orbit_ecc, "perigee below 6500 km");
    }
    return ADCS_OK;
}

AdcsStatus adcs_params_set(AdcsParams *p, const char *name, float value, AdcsParamError *err)
{
    const AdcsParamInfo *in = adcs_params_find(name);
    if (in == NULL) {
        return fail(err, ADCS_E_PARAM, name != NULL ? name : "", value, "unknown parameter");
    }
    AdcsStatus st = check_one(in, value, err);
    if (st != ADCS_OK) {
        return st;
    }
    *slot(p, in->offset) = value;
    return fail(err, ADCS_OK, in->name, value, "ok");
}

AdcsStatus adcs_params_get(const AdcsParams *p, const char *name, float *value)
{
    const AdcsParamInfo *in = adcs_params_find(name);
    if (in == NULL) {
        return ADCS_E_PARAM;
    }
    *value = get(p, in->offset);
    return ADCS_OK;
}
