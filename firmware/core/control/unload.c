/* Magnetic wheel unloading; see unload.h. */
#include "core/control/unload.h"
#include "core/control/bdot.h"

AdcsStatus unload_params_check(const UnloadParams *p)
{
    if (!adcs_isfinitef(p->k) || p->k < 0.0f || !adcs_isfinitef(p->m_max) || !(p->m_max > 0.0f) ||
        !v3_is_finite(p->h_target_B) || !adcs_isfinitef(p->h_deadband) || p->h_deadband < 0.0f) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void unload_reset(UnloadState *s)
{
    uint32_t a = s->nSat, b = s->nSmallB;
    *s = (UnloadState){0};
    s->nSat = a;
    s->nSmallB = b;
}

AdcsStatus unload_update(UnloadState *s, const UnloadParams *p, Vec3f h_wheels_B, Vec3f b_B, Vec3f *m_B,
                         bool *saturated)
{
    *m_B = v3_zero();
    *saturated = false;
    s->m_B = v3_zero();
    if (!v3_is_finite(h_wheels_B) || !v3_is_finite(b_B)) {
        return ADCS_E_NONFINITE;
    }
    Vec3f dh = v3_sub(h_wheels_B, p->h_target_B);
    s->dh_B = dh;
    float b2 = v3_dot(b_B, b_B);
    if (!(b2 > UNLOAD_B2_MIN)) {
        s->nSmallB++;
        return ADCS_E_ZERO;
    }
    if (v3_norm(dh) <= p->h_deadband) {
        return ADCS_OK;
    }
    Vec3f m = v3_scale(v3_cross(dh, b_B), p->k / b2);
    if (dipole_saturate(&m, p->m_max, BDOT_SAT_SCALE)) {
        *saturated = true;
        s->nSat++;
    }
    s->m_B = m;
    *m_B = m;
    return ADCS_OK;
}
