/* Paper 000 laws (6) and (7); see magctrl.h. */
#include "core/control/magctrl.h"
#include "core/control/bdot.h"

Vec3f magctrl_s_vector(Mat3f dcm_BO)
{
    /* a_ij = A[i][j] = dcm_BO[j][i] */
    const float (*d)[3] = (const float (*)[3])dcm_BO.m;
    return v3_make(d[1][2] - d[2][1], d[2][0] - d[0][2], d[0][1] - d[1][0]);
}

AdcsStatus magctrl_params_check(const MagCtrlParams *p)
{
    if (!adcs_isfinitef(p->k_s) || p->k_s < 0.0f || !adcs_isfinitef(p->k_w) || p->k_w < 0.0f ||
        !adcs_isfinitef(p->m_max) || !(p->m_max > 0.0f) || p->axes == 0u || p->axes > 7u) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void magctrl_reset(MagCtrlState *s)
{
    uint32_t a = s->nSat, b = s->nSmallB;
    *s = (MagCtrlState){0};
    s->nSat = a;
    s->nSmallB = b;
}

AdcsStatus magctrl_update(MagCtrlState *s, const MagCtrlParams *p, Mat3f dcm_BO, Vec3f omega_BO_B,
                          Vec3f b_B, Vec3f *m_B, bool *saturated)
{
    *m_B = v3_zero();
    *saturated = false;
    s->m_B = v3_zero();
    if (!m3_is_finite(dcm_BO) || !v3_is_finite(omega_BO_B) || !v3_is_finite(b_B)) {
        return ADCS_E_NONFINITE;
    }
    float b2 = v3_dot(b_B, b_B);
    if (!(b2 > MAGCTRL_B2_MIN)) {
        s->nSmallB++;
        return ADCS_E_ZERO;
    }
    Vec3f S = magctrl_s_vector(dcm_BO);
    s->S = S;
    Vec3f u = v3_add(v3_scale(S, p->k_s), v3_scale(omega_BO_B, p->k_w));
    Vec3f m = dipole_fitted(v3_scale(v3_cross(u, b_B), 1.0f / b2), p->axes);
    if (dipole_saturate(&m, p->m_max, BDOT_SAT_SCALE)) {
        *saturated = true;
        s->nSat++;
    }
    s->m_B = m;
    *m_B = m;
    return ADCS_OK;
}

AdcsStatus ideal_law_params_check(const IdealLawParams *p)
{
    if (!m3_is_finite(p->J_B) || !(m3_det(p->J_B) > 0.0f) || !adcs_isfinitef(p->k_s) || p->k_s < 0.0f ||
        !adcs_isfinitef(p->k_w) || p->k_w < 0.0f || !adcs_isfinitef(p->m_max) || !(p->m_max > 0.0f)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

AdcsStatus ideal_law_torque(const IdealLawParams *p, Mat3f dcm_BO, Vec3f omega_BO_B, Vec3f omega0_O,
                            Vec3f domega0_O, Vec3f *torque_B, bool *saturated)
{
    *torque_B = v3_zero();
    *saturated = false;
    if (!m3_is_finite(dcm_BO) || !v3_is_finite(omega_BO_B) || !v3_is_finite(omega0_O) ||
        !v3_is_finite(domega0_O)) {
        return ADCS_E_NONFINITE;
    }
    Vec3f w0_B = m3_mulv(dcm_BO, omega0_O);
    Vec3f w = v3_add(omega_BO_B, w0_B); /* absolute body rate */
    Vec3f K = m3_mulv(p->J_B, w);
    Vec3f S = magctrl_s_vector(dcm_BO);
    Vec3f feed = v3_sub(m3_mulv(dcm_BO, domega0_O), v3_cross(omega_BO_B, w0_B));
    Vec3f M = v3_add(v3_cross(w, K), m3_mulv(p->J_B, feed));
    M = v3_sub(M, v3_add(v3_scale(S, p->k_s), v3_scale(omega_BO_B, p->k_w)));
    *saturated = dipole_saturate(&M, p->m_max, BDOT_SAT_SCALE);
    *torque_B = M;
    return ADCS_OK;
}
