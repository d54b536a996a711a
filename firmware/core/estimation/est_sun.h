/** @file est_sun.h  @brief Low-precision solar ephemeris (Astronomical Almanac, ~0.01 deg)
 *  and cylindrical Earth-shadow test, in float, for the sun reference vector. */
#ifndef EST_SUN_H
#define EST_SUN_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

/** Unit vector Earth -> Sun in the estimator's N: equator of date with x at the origin
 *  est_earth_rotation_angle() is measured from (the CIO), so that the field rotated into N
 *  by the ERA and the sun reference agree (the equinox is GMST - ERA east of it, 0.33 deg in
 *  2026).  The Almanac's direction rotated by est_sun_gmst_minus_era(). */
Vec3f est_sun_dir_N(int64_t t_j2000_us);
/** The same in the Almanac's own axes, mean equator and equinox of date. */
Vec3f est_sun_dir_equinox_of_date(int64_t t_j2000_us);
/** GMST - ERA [rad] (the equinox's offset east of the CIO, IERS 2003 polynomial), with t
 *  standing for TT and UT1 alike (their 69 s move it by 1e-5"). */
float est_sun_gmst_minus_era(int64_t t_j2000_us);
/** True when r_N [m] is inside the cylindrical umbra of radius R_E behind the Earth. */
bool  est_sun_eclipse(Vec3f r_N_m, Vec3f s_N_unit);

#endif
