/** @file est_triad.h  @brief TRIAD attitude from two vector pairs (Black 1964; Shuster &
 *  Oh 1981): body measurements vs the same directions in a reference frame R. */
#ifndef EST_TRIAD_H
#define EST_TRIAD_H

#include "core/math/adcs_math.h"

/** dcm_BR such that v_B ~ dcm_BR v_R.  v1 is the primary (more accurate) pair: it is
 *  matched exactly, v2 only fixes the rotation about v1.  Any norms.
 *  Returns ADCS_E_NONFINITE, ADCS_E_ZERO (zero vector) or ADCS_E_SINGULAR when in either
 *  frame sin(angle(v1, v2)) < min_sin; dcm_BR is then the identity. */
AdcsStatus est_triad(Vec3f v1_B, Vec3f v2_B, Vec3f v1_R, Vec3f v2_R, float min_sin,
                     Mat3f *dcm_BR);

#endif
