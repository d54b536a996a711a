/* On-board orbit propagation in float with fixed-point phases (see est_orbit.h). */
#include "core/estimation/est_orbit.h"

#include <math.h>
#include <stddef.h>

#include "core/estimation/est_ff.h"

/* 2^88 * 1e-6 / (2 pi) as float-float: rad/s -> turn/us * 2^88. */
static const EstFF K_RADS_TO_Q88 = {4.9256067036644114e+19f, 2089266708480.0f};
static const EstFF MU_FF = {398600446148608.0f, -4348608.0f};
/* IERS 2003: ERA = 2 pi (0.7790572732640 + 1.00273781191135448 Du), Du = days since J2000
 * (UT1).  Both constants as exact fixed point, computed with rationals at code-writing time. */
#define ERA0_Q64      0xc7704c26613b9137ull /* 0.7790572732640 turn * 2^64 */
#define ERA_RATE_Q88  0xcc2bb44149f7dull   /* 1.00273781191135448 / 86400e6 turn/us * 2^88 */
#define TWO_PI_OVER_2P64 3.4061215800865545e-19f /* 2 pi / 2^64 */
#define TWO_P62_OVER_2PI 7.3397262582e17f /* 2^62 / (2 pi) */

/* (a * b) >> 24, modulo 2^64, from a 64 x 64 -> 128 bit product in 32-bit limbs. */
static uint64_t mul_q88_to_q64(uint64_t a, uint64_t b)
{
    uint64_t a0 = a & 0xffffffffull, a1 = a >> 32;
    uint64_t b0 = b & 0xffffffffull, b1 = b >> 32;
    uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffull) + (p10 & 0xffffffffull);
    uint64_t lo = (p00 & 0xffffffffull) | (mid << 32);
    uint64_t hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    return (lo >> 24) | (hi << 40);
}

/* Phase advanced from phase0 by rate_q88 over a signed time. */
static uint64_t phase_at(uint64_t phase0, uint64_t rate_q88, bool negative, uint64_t dt_us)
{
    uint64_t d = mul_q88_to_q64(rate_q88, dt_us);
    return negative ? phase0 - d : phase0 + d;
}

/* Turn fraction * 2^64 -> angle in [-pi, pi). */
static float q64_to_rad(uint64_t ph)
{
    if (ph & (1ull << 63)) {
        return -est_u64_to_f(0u - ph) * TWO_PI_OVER_2P64;
    }
    return est_u64_to_f(ph) * TWO_PI_OVER_2P64;
}

static bool finite_all(const EstOrbitParams *p)
{
    return adcs_isfinitef(p->a_m) && adcs_isfinitef(p->e) && adcs_isfinitef(p->i_rad) &&
           adcs_isfinitef(p->raan_rad) && adcs_isfinitef(p->argp_rad) &&
           adcs_isfinitef(p->m0_rad);
}

AdcsStatus est_orbit_params_check(const EstOrbitParams *p)
{
    if (p == NULL) {
        return ADCS_E_PARAM;
    }
    if (!finite_all(p)) {
        return ADCS_E_NONFINITE;
    }
    const float two_pi = 2.0f * ADCS_PI_F;
    if (p->e < 0.0f || p->e >= 0.9f || p->i_rad < 0.0f || p->i_rad > ADCS_PI_F ||
        adcs_fabsf(p->raan_rad) > two_pi || adcs_fabsf(p->argp_rad) > two_pi ||
        adcs_fabsf(p->m0_rad) >= two_pi) {
        return ADCS_E_RANGE;
    }
    /* Perigee above the surface, apogee below ~GEO x 2 (float-safe a^3). */
    if (p->a_m * (1.0f - p->e) <= EST_R_E_M || p->a_m > 1.0e8f) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

AdcsStatus est_orbit_reset(EstOrbitState *s, const EstOrbitParams *p)
{
    if (s == NULL) {
        return ADCS_E_PARAM;
    }
    s->ready = false;
    s->n_q88 = 0u;
    s->m0_q64 = 0u;
    s->raan_dot = s->argp_dot = 0.0f;
    s->p_m = s->sqrt_mu_p = 0.0f;
    s->cos_i = 1.0f;
    s->sin_i = 0.0f;
    AdcsStatus st = est_orbit_params_check(p);
    if (st != ADCS_OK) {
        return st;
    }
    /* n0 = sqrt(mu / a^3) in float-float: a float n would cost ~1e-7 relative, i.e.
     * ~70 urad (~0.5 km along track) after 7 days. */
    EstFF a3 = est_ff_mul(est_ff_two_prod(p->a_m, p->a_m), (EstFF){p->a_m, 0.0f});
    EstFF n0 = est_ff_sqrt(est_ff_div(MU_FF, a3));
    float one_m_e2 = 1.0f - p->e * p->e;
    s->p_m = p->a_m * one_m_e2;
    s->cos_i = cosf(p->i_rad);
    s->sin_i = sinf(p->i_rad);
    s->sqrt_mu_p = adcs_sqrtf(EST_MU_M3_S2 * s->p_m);
    EstFF ndot = n0;
    if (p->j2) {
        float ci = cosf(p->i_rad), si = sinf(p->i_rad);
        float req_p = EST_R_EQ_M / s->p_m;
        float k = 1.5f * EST_J2 * req_p * req_p;
        s->raan_dot = -k * n0.hi * ci;
        s->argp_dot = k * n0.hi * (2.0f - 2.5f * si * si);
        float dn = k * adcs_sqrtf(one_m_e2) * (1.0f - 1.5f * si * si);
        ndot = est_ff_mul(n0, est_ff_two_sum(1.0f, dn));
    }
    EstFF nq = est_ff_mul(ndot, K_RADS_TO_Q88);
    /* hi is an integer-valued float (~5e16); lo is within +-ulp(hi)/2. */
    s->n_q88 = (uint64_t)est_f_to_i64(nq.hi) + (uint64_t)est_f_to_i64(nq.lo);
    s->m0_q64 = (uint64_t)est_f_to_i64(p->m0_rad * TWO_P62_OVER_2PI) << 2;
    s->ready = true;
    return ADCS_OK;
}

float est_earth_rotation_angle(int64_t t_j2000_us)
{
    bool neg = t_j2000_us < 0;
    uint64_t mag = neg ? (uint64_t)0 - (uint64_t)t_j2000_us : (uint64_t)t_j2000_us;
    return q64_to_rad(phase_at(ERA0_Q64, ERA_RATE_Q88, neg, mag));
}

float est_decimal_year(int64_t t_j2000_us)
{
    /* Split whole days off in integers so the float sum keeps its resolution. */
    int64_t days = t_j2000_us / EST_US_PER_DAY;
    float frac = est_i64_to_f(t_j2000_us - days * EST_US_PER_DAY) * (1.0f / 8.64e10f);
    return 2000.0f + ((float)(int32_t)days + frac + 0.5f) * (1.0f / 365.25f);
}

AdcsStatus est_orbit_update(const EstOrbitState *s, const EstOrbitParams *p, uint64_t t_us,
                            EstOrbitOutput *out)
{
    if (out == NULL) {
        return ADCS_E_PARAM;
    }
    out->t_j2000_us = 0;
    out->r_N = out->v_N = out->omega_ON_O = out->r_E = v3_zero();
    out->u_rad = out->m_rad = out->era_rad = 0.0f;
    out->dcm_ON = out->dcm_EN = m3_identity();
    if (s == NULL || p == NULL || !s->ready) {
        return ADCS_E_STATE;
    }
    bool neg = t_us < p->epoch_t_us;
    uint64_t dt_us = neg ? p->epoch_t_us - t_us : t_us - p->epoch_t_us;
    float dt_s = (neg ? -1.0f : 1.0f) * est_u64_to_f(dt_us) * 1.0e-6f;
    out->t_j2000_us = neg ? p->epoch_j2000_us - (int64_t)dt_us : p->epoch_j2000_us + (int64_t)dt_us;

    float m = q64_to_rad(phase_at(s->m0_q64, s->n_q88, neg, dt_us));
    out->m_rad = m;
    float e = p->e;
    /* Kepler's equation M = E - e sin E by Newton, bounded; float resolution ~1e-7 rad. */
    float ecc_an = (e > 0.0f) ? m + e * sinf(m) : m;
    if (e > 0.8f) {
        ecc_an = (m < 0.0f) ? -ADCS_PI_F : ADCS_PI_F;
    }
    for (int it = 0; it < EST_KEPLER_MAX_IT && e > 0.0f; it++) {
        float f = ecc_an - e * sinf(ecc_an) - m;
        float d = f / (1.0f - e * cosf(ecc_an));
        ecc_an -= d;
        if (adcs_fabsf(d) < 2.0e-7f) {
            break;
        }
    }
    float cE = cosf(ecc_an), sE = sinf(ecc_an);
    float one_m_ecE = 1.0f - e * cE;
    float sq = adcs_sqrtf(1.0f - e * e);
    float cnu = (cE - e) / one_m_ecE, snu = sq * sE / one_m_ecE;
    float r = p->a_m * one_m_ecE;

    float raan = p->raan_rad + s->raan_dot * dt_s;
    float argp = p->argp_rad + s->argp_dot * dt_s;
    float cw = cosf(argp), sw = sinf(argp);
    float cu = cw * cnu - sw * snu, su = sw * cnu + cw * snu;
    float cO = cosf(raan), sO = sinf(raan), ci = s->cos_i, si = s->sin_i;
    out->u_rad = atan2f(su, cu);

    Vec3f rhat = v3_make(cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * si);
    Vec3f that = v3_make(-cO * su - sO * cu * ci, -sO * su + cO * cu * ci, cu * si);
    Vec3f hhat = v3_make(sO * si, -cO * si, ci);
    float vr = EST_MU_M3_S2 / s->sqrt_mu_p * e * snu; /* sqrt(mu/p) e sin(nu) */
    float vt = s->sqrt_mu_p / r;
    out->r_N = v3_scale(rhat, r);
    out->v_N = v3_add(v3_scale(rhat, vr), v3_scale(that, vt));

    for (int k = 0; k < 3; k++) {
        out->dcm_ON.m[0][k] = that.v[k];
        out->dcm_ON.m[1][k] = rhat.v[k];
        out->dcm_ON.m[2][k] = -hhat.v[k];
    }
    /* omega_ON = du/dt h + dRAAN/dt z_N (inclination constant). */
    float udot = vt / r + s->argp_dot;
    out->omega_ON_O = v3_make(s->raan_dot * that.v[2], s->raan_dot * rhat.v[2],
                              -udot - s->raan_dot * hhat.v[2]);

    out->era_rad = est_earth_rotation_angle(out->t_j2000_us);
    float ct = cosf(out->era_rad), st = sinf(out->era_rad);
    out->dcm_EN = m3_identity();
    out->dcm_EN.m[0][0] = ct;
    out->dcm_EN.m[0][1] = st;
    out->dcm_EN.m[1][0] = -st;
    out->dcm_EN.m[1][1] = ct;
    out->r_E = m3_mulv(out->dcm_EN, out->r_N);
    return ADCS_OK;
}
