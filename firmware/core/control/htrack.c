/* Wheel momentum tracking; see htrack.h. */
#include "core/control/htrack.h"

#include <stddef.h>

AdcsStatus htrack_params_check(const HtrackParams *p)
{
    if (p == NULL || !adcs_isfinitef(p->k_h) || p->k_h < 0.0f || !adcs_isfinitef(p->e_max) ||
        !(p->e_max > 0.0f) || !adcs_isfinitef(p->dt_s) || !(p->dt_s > 0.0f)) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

void htrack_reset(HtrackState *s, Vec3f h_B) { s->h_ref_B = h_B; }

Vec3f htrack_update(HtrackState *s, const HtrackParams *p, Vec3f h_B, Vec3f hdot_B)
{
    Vec3f eh = v3_sub(s->h_ref_B, h_B);
    for (int i = 0; i < 3; i++) {
        eh.v[i] = adcs_clampf(eh.v[i], -p->e_max, p->e_max);
    }
    s->h_ref_B = v3_add(v3_add(h_B, eh), v3_scale(hdot_B, p->dt_s));
    return v3_add(hdot_B, v3_scale(eh, p->k_h));
}
