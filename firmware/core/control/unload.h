/** @file unload.h  @brief Wheel momentum management with the magnetorquers.
 *
 *  L = k (dh x B) / |B|^2,  dh = h_wheels - h_target  (body axes).
 *  Torque on the body: L x B = -k dh_perp (the part of dh normal to B).  While the
 *  wheels hold attitude they absorb that external torque, dh/dt = -k dh_perp, so |dh|
 *  never grows and its normal part decays at rate k; the part along B waits for the
 *  field to turn.  Saturation scales the vector (direction kept); |B|^2 <= UNLOAD_B2_MIN
 *  gives zero dipole and ADCS_E_ZERO.  The wheel controller must add -L x B to its
 *  momentum-rate command (the app does) so attitude is held while unloading.
 */
#ifndef ADCS_UNLOAD_H
#define ADCS_UNLOAD_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

#define UNLOAD_B2_MIN 1.0e-13f /**< [T^2] */

typedef struct {
    float k;           /**< [1/s] unloading gain */
    float m_max;       /**< [A*m^2] per-axis dipole limit */
    Vec3f h_target_B;  /**< [N*m*s] wanted wheel momentum, body axes */
    float h_deadband;  /**< [N*m*s] |dh| below this: no unloading (saves power) */
} UnloadParams;

typedef struct {
    Vec3f    m_B;     /**< [A*m^2] last dipole */
    Vec3f    dh_B;    /**< [N*m*s] last momentum error */
    uint32_t nSat;
    uint32_t nSmallB;
} UnloadState;

AdcsStatus unload_params_check(const UnloadParams *p);
void       unload_reset(UnloadState *s);
/** h_wheels_B: wheel momentum in body axes [N*m*s]; b_B: field [T]. Always writes m_B. */
AdcsStatus unload_update(UnloadState *s, const UnloadParams *p, Vec3f h_wheels_B, Vec3f b_B, Vec3f *m_B,
                         bool *saturated);

#endif
