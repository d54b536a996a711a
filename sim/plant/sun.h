/** @file sun.h  @brief Low-precision solar ephemeris and Earth-shadow test for the plant. */
#ifndef SIM_SUN_H
#define SIM_SUN_H

#include <stdbool.h>

/** Unit vector from Earth to the Sun in inertial axes N at Julian date jd (accuracy
 *  ~0.01 deg, Astronomical Almanac low-precision formulae).
 *  N here is the equator of date with x toward the origin earth_rotation_angle() is measured
 *  from (the CIO), so the Sun and the Earth-fixed frame E = R3(ERA) N are mutually right
 *  (local solar time, the field at the sub-solar point); it differs from the J2000 axes by
 *  the precession since 2000 (~0.36 deg in 2026), which the plant ignores. */
void sun_direction_N(double jd, double s_N[3]);
/** Same direction in mean equator and equinox of date (the Almanac's own axes). */
void sun_direction_equinox_of_date(double jd, double s[3]);
/** GMST - ERA [rad]: the equinox's offset from the CIO (IERS 2003 polynomial). */
double sun_gmst_minus_era(double jd);
/** Earth-to-Sun vector [m] in N (distance from the Almanac's R in AU). */
void sun_position_N(double jd, double r_N[3]);
/** True when a spacecraft at r_N [m] is in Earth's shadow (cylindrical umbra model of
 *  radius EARTH_R_MEAN_M, the plant's spherical Earth) for the unit sun direction s_N.
 *  NaN input gives false. */
bool sun_in_eclipse(const double r_N[3], const double s_N[3]);

#endif
