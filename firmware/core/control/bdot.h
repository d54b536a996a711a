/** @file bdot.h  @brief B-dot rate damping: field direction rate -> magnetorquer dipole.
 *
 *  Continuous law (Avanzini & Giulietti, "Magnetic Detumbling of a Rigid Spacecraft",
 *  J. Guidance, Control, and Dynamics 35(4), 2012, pp. 1326-1334):
 *      m_B = -(k / |B|) db/dt,   b = B/|B|  (the unit field direction in body axes),
 *      k   = 2 omega_orb (1 + sin xi_m) J_min          [N*m*s]
 *  with omega_orb the orbit rate, xi_m the inclination of the orbit relative to the
 *  geomagnetic equator and J_min the smallest principal moment of inertia.  For a fast
 *  tumble db/dt ~ -omega x b, so the torque m x B ~ -k (I - b b^T) omega: damping with a
 *  rate gain k independent of |B|.  db/dt is a finite difference of successive unit
 *  vectors, low-passed (tau_s); the derivative is skipped on the first sample after a
 *  reset or a data gap (the caller passes `reprime`).
 *
 *  Switching law (paper 000, two-stage operation): m_i = -m_max sign(db_i/dt), zero when
 *  |db_i/dt| <= deadband (chatter and noise rejection).
 *
 *  Saturation: BDOT_SAT_SCALE (default) scales the whole vector so max |m_i| = m_max,
 *  keeping the dipole's direction and therefore the torque's direction; BDOT_SAT_CLIP
 *  clips each axis independently (more dipole, torque direction distorted).
 */
#ifndef ADCS_BDOT_H
#define ADCS_BDOT_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

#define BDOT_LAW_CONTINUOUS 0
#define BDOT_LAW_SWITCHING  1
#define BDOT_SAT_SCALE 0
#define BDOT_SAT_CLIP  1
/** [T] below this field norm the direction b is meaningless: zero dipole, status ZERO. */
#define BDOT_B_MIN_T 1.0e-7f

typedef struct {
    float   gain;      /**< [N*m*s] k in m = -(k/|B|) db/dt */
    float   tau_s;     /**< [s] low-pass time constant on db/dt (0 = none) */
    float   m_max;     /**< [A*m^2] per-axis dipole limit */
    float   deadband;  /**< [1/s] switching law: |db_i/dt| below this gives m_i = 0 */
    uint8_t law;       /**< BDOT_LAW_* */
    uint8_t sat_mode;  /**< BDOT_SAT_* */
} BdotParams;

typedef struct {
    Vec3f    bPrev_B;   /**< [-] last unit field direction */
    Vec3f    bDot_B;    /**< [1/s] filtered derivative of the direction */
    uint64_t tPrev_us;  /**< [us] time of bPrev_B */
    bool     primed;    /**< false: next sample only primes (no derivative) */
    bool     dotValid;  /**< bDot_B holds at least one derivative */
    uint32_t nSat;      /**< cycles the output was saturated */
    uint32_t nSkip;     /**< samples used only to (re)prime the derivative */
} BdotState;

/** k = 2 omega_orb (1 + sin xi_m) J_min  [N*m*s] (Avanzini & Giulietti 2012). */
float bdot_gain_avanzini(float omega_orb_rad_s, float xi_m_rad, float j_min_kgm2);

AdcsStatus bdot_params_check(const BdotParams *p);
void       bdot_reset(BdotState *s);
/** One cycle.  b_B: calibrated field [T] at t_us; reprime: the sensor chain saw a gap.
 *  Always writes m_B (zero until a derivative exists or on bad input); returns ADCS_OK
 *  when m_B is a real command, ADCS_E_STATE while priming, ADCS_E_ZERO for |B| too small,
 *  ADCS_E_NONFINITE / ADCS_E_STALE on bad input. *saturated is set when limited. */
AdcsStatus bdot_update(BdotState *s, const BdotParams *p, Vec3f b_B, uint64_t t_us, bool reprime,
                       Vec3f *m_B, bool *saturated);

/** Limit a dipole to |m_i| <= m_max: scale the vector (keeps direction) or clip per axis.
 *  Returns true if it limited anything. */
bool dipole_saturate(Vec3f *m_B, float m_max, uint8_t sat_mode);

/** m_B with 0 on every axis whose coil is not fitted (axes: bit i = body axis i). */
Vec3f dipole_fitted(Vec3f m_B, unsigned axes);

#endif
