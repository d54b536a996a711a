/* TRIAD (see est_triad.h). */
#include "core/estimation/est_triad.h"

#include <stddef.h>

/* Orthonormal triad [t1 t2 t3] as matrix columns; false if degenerate. */
static AdcsStatus triad_frame(Vec3f v1, Vec3f v2, float min_sin, Mat3f *t)
{
    Vec3f t1, t2;
    AdcsStatus st = v3_normalize(v1, &t1);
    if (st != ADCS_OK) {
        return st;
    }
    Vec3f u2;
    st = v3_normalize(v2, &u2);
    if (st != ADCS_OK) {
        return st;
    }
    Vec3f c = v3_cross(t1, u2);
    if (v3_norm(c) < min_sin) {
        return ADCS_E_SINGULAR;
    }
    (void)v3_normalize(c, &t2);
    Vec3f t3 = v3_cross(t1, t2);
    for (int r = 0; r < 3; r++) {
        t->m[r][0] = t1.v[r];
        t->m[r][1] = t2.v[r];
        t->m[r][2] = t3.v[r];
    }
    return ADCS_OK;
}

AdcsStatus est_triad(Vec3f v1_B, Vec3f v2_B, Vec3f v1_R, Vec3f v2_R, float min_sin,
                     Mat3f *dcm_BR)
{
    if (dcm_BR == NULL) {
        return ADCS_E_PARAM;
    }
    *dcm_BR = m3_identity();
    if (!v3_is_finite(v1_B) || !v3_is_finite(v2_B) || !v3_is_finite(v1_R) ||
        !v3_is_finite(v2_R) || !adcs_isfinitef(min_sin)) {
        return ADCS_E_NONFINITE;
    }
    Mat3f tb, tr;
    AdcsStatus st = triad_frame(v1_B, v2_B, min_sin, &tb);
    if (st == ADCS_OK) {
        st = triad_frame(v1_R, v2_R, min_sin, &tr);
    }
    if (st != ADCS_OK) {
        return st;
    }
    *dcm_BR = m3_mul(tb, m3_transpose(tr));
    return ADCS_OK;
}
