/** @file htrack.h  @brief Wheel momentum tracking for the wheel attitude laws (POINT).
 *
 *  The law asks for a wheel momentum rate hdot.  Integrating it gives the momentum the
 *  wheels should have, h_ref; steering the measured momentum onto h_ref,
 *      hdot_cmd = hdot + k_h e,   e = clamp(h_ref - h, +-e_max) per axis,
 *      h_ref   <- h + e + hdot dt,
 *  keeps bearing friction and motor-model error from becoming a body torque that the PD law
 *  would balance only with a standing attitude error.  The clamp bounds the correction
 *  (anti wind-up: a wheel that cannot follow does not accumulate an ever larger demand).
 *  k_h = 0 is the open loop (hdot_cmd = hdot).
 */
#ifndef ADCS_HTRACK_H
#define ADCS_HTRACK_H

#include "core/math/adcs_math.h"

typedef struct {
    float k_h;     /**< [1/s] tracking gain */
    float e_max;   /**< [N*m*s] per-axis clamp of the tracking error */
    float dt_s;    /**< [s] cycle period */
} HtrackParams;

typedef struct {
    Vec3f h_ref_B; /**< [N*m*s] momentum the wheels should have now, body axes */
} HtrackState;

AdcsStatus htrack_params_check(const HtrackParams *p);
/** Starts tracking from the measured momentum (mode entry): no error at first. */
void htrack_reset(HtrackState *s, Vec3f h_B);
/** One cycle: h_B measured wheel momentum, hdot_B the law's momentum rate; returns the
 *  momentum rate to command. */
Vec3f htrack_update(HtrackState *s, const HtrackParams *p, Vec3f h_B, Vec3f hdot_B);

#endif
