/* B-dot rate damping; see bdot.h. */
#include <math.h>

#include "core/control/bdot.h"

float bdot_gain_avanzini(float omega_orb_rad_s, float xi_m_rad, float j_min_kgm2)
{
    return 2.0f * omega_orb_rad_s * (1.0f + sinf(xi_m_rad)) * j_min_kgm2;
}

AdcsStatus bdot_params_check(const BdotParams *p)
{
    if (!adcs_isfinitef(p->gain) || p->gain < 0.0f || !adcs_isfinitef(p->tau_s) || p->tau_s < 0.0f ||
        !adcs_isfinitef(p->m_max) || !(p->m_max > 0.0f) || !adcs_isfinitef(p->deadband) ||
        p->deadband < 0.0f || p->law > BDOT_LAW_SWITCHING || p->sat_mode > BDOT_SAT_CLIP) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void bdot_reset(BdotState *s)
{
    uint32_t nSat = s->nSat, nSkip = s->nSkip;
    *s = (BdotState){0};
    s->nSat = nSat;
    s->nSkip = nSkip;
}

Vec3f dipole_fitted(Vec3f m_B, unsigned axes)
{
    for (unsigned i = 0u; i < 3u; i++) {
        if ((axes & (1u << i)) == 0u) {
            m_B.v[i] = 0.0f;
        }
    }
    return m_B;
}

bool dipole_saturate(Vec3f *m_B, float m_max, uint8_t sat_mode)
{
    float big = 0.0f;
    for (int i = 0; i < 3; i++) {
        float a = adcs_fabsf(m_B->v[i]);
        big = a > big ? a : big;
    }
    if (!(big > m_max)) {
        return false;
    }
    if (sat_mode == BDOT_SAT_CLIP) {
        for (int i = 0; i < 3; i++) {
            m_B->v[i] = adcs_clampf(m_B->v[i], -m_max, m_max);
        }
    } else {
        *m_B = v3_scale(*m_B, m_max / big);
    }
    return true;
}

AdcsStatus bdot_update(BdotState *s, const BdotParams *p, Vec3f b_B, uint64_t t_us, bool reprime,
                       Vec3f *m_B, bool *saturated)
{
    *m_B = v3_zero();
    *saturated = false;
    if (!v3_is_finite(b_B)) {
        return ADCS_E_NONFINITE;
    }
    float bn = v3_norm(b_B);
    if (!(bn > BDOT_B_MIN_T)) {
        s->primed = false; /* no direction: the next good sample only primes */
        return ADCS_E_ZERO;
    }
    if (s->primed && t_us <= s->tPrev_us) {
        return ADCS_E_STALE;
    }
    Vec3f b = v3_scale(b_B, 1.0f / bn);
    if (!s->primed || reprime) {
        s->bPrev_B = b;
        s->tPrev_us = t_us;
        s->primed = true;
        s->dotValid = false;
        s->nSkip++;
        return ADCS_E_STATE;
    }
    float dt = (float)(t_us - s->tPrev_us) * 1.0e-6f;
    Vec3f raw = v3_scale(v3_sub(b, s->bPrev_B), 1.0f / dt);
    if (!s->dotValid) {
        s->bDot_B = raw;
        s->dotValid = true;
    } else {
        float a = p->tau_s > 0.0f ? dt / (p->tau_s + dt) : 1.0f;
        s->bDot_B = v3_add(s->bDot_B, v3_scale(v3_sub(raw, s->bDot_B), a));
    }
    s->bPrev_B = b;
    s->tPrev_us = t_us;

    Vec3f m;
    if (p->law == BDOT_LAW_SWITCHING) {
        for (int i = 0; i < 3; i++) {
            float d = s->bDot_B.v[i];
            m.v[i] = adcs_fabsf(d) <= p->deadband ? 0.0f : (d > 0.0f ? -p->m_max : p->m_max);
        }
    } else {
        m = v3_scale(s->bDot_B, -p->gain / bn);
        if (dipole_saturate(&m, p->m_max, p->sat_mode)) {
            *saturated = true;
            s->nSat++;
        }
    }
    *m_B = m;
    return ADCS_OK;
}
