/** @file est_sun.h  @brief Low-precision solar ephemeris (Astronomical Almanac, ~0.01 deg)
 *  and cylindrical Earth-shadow test, in float, for the sun reference vector. */
#ifndef EST_SUN_H
#define EST_SUN_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

/** Unit vector Earth -> Sun in N (mean equator and equinox of date ~ J2000 axes). */
Vec3f est_sun_dir_N(int64_t t_j2000_us);
/** True when r_N [m] is inside the cylindrical umbra of radius R_E behind the Earth. */
bool  est_sun_eclipse(Vec3f r_N_m, Vec3f s_N_unit);

#endif
