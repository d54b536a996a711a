/** @file est_orbit.h
 *  @brief On-board orbit propagation from uploaded mean elements, in float: Kepler's
 *  equation (bounded Newton), optional J2 secular rates, Earth rotation angle, and the
 *  papers' orbital frame O.
 *
 *  Frames (same as sim/plant/orbit.h): N = Earth-centred inertial (z = spin axis),
 *  E = Earth-fixed (N rotated about z by the Earth rotation angle), O = orbital frame:
 *  x_O transverse (along the velocity for a circular orbit), y_O radial (up),
 *  z_O = x_O x y_O (minus the orbit normal).  Passive DCMs: v_O = dcm_ON v_N.
 *
 *  Precision: float has 24 bits, and n t reaches ~660 rad after 7 days.  Phases are
 *  therefore carried in fixed point: mean anomaly and Earth rotation angle as uint64
 *  fractions of a revolution (2^64 = one turn, wrap-around = reduction mod 2 pi for free),
 *  advanced by a rate in turns/us scaled by 2^88 times the elapsed microseconds (a 64x64
 *  bit product).  The rate is computed once, at reset, in float-float arithmetic
 *  (~44-bit mantissa).  Only the final angle in [-pi, pi) is converted to float.
 */
#ifndef EST_ORBIT_H
#define EST_ORBIT_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

#define EST_MU_M3_S2      3.986004418e14f /**< [m^3/s^2] */
#define EST_R_E_M         6371.0e3f       /**< [m] mean Earth radius (papers' R_E) */
#define EST_R_EQ_M        6378.137e3f     /**< [m] WGS-84 equatorial radius (J2 reference) */
#define EST_J2            1.08262668e-3f  /**< [-] */
#define EST_US_PER_DAY    86400000000LL   /**< [us] */
#define EST_KEPLER_MAX_IT 8               /**< Newton iterations, upper bound */

/** Uploaded mean elements.  Times: the on-board clock (t_us of the inputs) and UT1~UTC
 *  microseconds since J2000.0 (JD 2451545.0, 2000-01-01 12:00) are tied by one pair. */
typedef struct {
    float    a_m;            /**< [m] semi-major axis (> R_E) */
    float    e;              /**< [-] eccentricity, 0 <= e < 0.9 */
    float    i_rad;          /**< [rad] inclination, [0, pi] */
    float    raan_rad;       /**< [rad] RAAN at epoch */
    float    argp_rad;       /**< [rad] argument of perigee at epoch */
    float    m0_rad;         /**< [rad] mean anomaly at epoch, |m0| < 2 pi */
    bool     j2;             /**< apply J2 secular rates to RAAN, argp and mean anomaly */
    int64_t  epoch_j2000_us; /**< [us] epoch of the elements since J2000.0 (UT1 ~ UTC) */
    uint64_t epoch_t_us;     /**< [us] on-board clock at the epoch */
} EstOrbitParams;

typedef struct {
    uint64_t n_q88;        /**< [turn/us * 2^88] mean motion (with J2 secular term) */
    uint64_t m0_q64;       /**< [turn * 2^64] mean anomaly at epoch */
    float    raan_dot;     /**< [rad/s] J2 nodal regression (0 without J2) */
    float    argp_dot;     /**< [rad/s] J2 apsidal rotation (0 without J2) */
    float    p_m;          /**< [m] semi-latus rectum */
    float    sqrt_mu_p;    /**< [m^2/s] specific angular momentum sqrt(mu p) */
    float    cos_i, sin_i; /**< of the inclination (constant) */
    bool     ready;        /**< reset succeeded with valid elements */
} EstOrbitState;

typedef struct {
    int64_t t_j2000_us;    /**< [us] sample time since J2000.0 */
    Vec3f   r_N;           /**< [m] position */
    Vec3f   v_N;           /**< [m/s] velocity */
    float   u_rad;         /**< [rad] argument of latitude, [-pi, pi) */
    float   m_rad;         /**< [rad] mean anomaly, [-pi, pi) */
    Mat3f   dcm_ON;        /**< orbital frame from inertial */
    Vec3f   omega_ON_O;    /**< [rad/s] rate of O relative to N, in O (~(0,0,-w0)) */
    float   era_rad;       /**< [rad] Earth rotation angle, [-pi, pi) */
    Mat3f   dcm_EN;        /**< Earth-fixed from inertial */
    Vec3f   r_E;           /**< [m] position in Earth-fixed axes */
} EstOrbitOutput;

/** ADCS_OK or ADCS_E_PARAM / ADCS_E_NONFINITE naming nothing: elements out of range. */
AdcsStatus est_orbit_params_check(const EstOrbitParams *p);
/** Precomputes the rates; on invalid elements the state is not ready (update then fails). */
AdcsStatus est_orbit_reset(EstOrbitState *s, const EstOrbitParams *p);
/** Evaluates the orbit at on-board time t_us (closed form, no drift with call rate). */
AdcsStatus est_orbit_update(const EstOrbitState *s, const EstOrbitParams *p, uint64_t t_us,
                            EstOrbitOutput *out);
/** Earth rotation angle [rad] in [-pi, pi) at t_j2000_us (IERS 2003 ERA, UT1 ~ UTC). */
float est_earth_rotation_angle(int64_t t_j2000_us);
/** Decimal year (for the field's secular variation), ~1e-3 day accurate. */
float est_decimal_year(int64_t t_j2000_us);

#endif
