/** @file sun.h  @brief Solar ephemerides (the Almanac's low-precision one and a VSOP87-based
 *  apparent Sun) and the Earth's shadow (cylinder, or the cone with its penumbra) for the
 *  plant. */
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

/** [s] TT - UTC = (TAI - UTC = 37 s since 2017-01-01) + 32.184 s: the plant's Julian dates are
 *  UTC (~ UT1); the precise ephemeris takes TT (the Sun moves 2.8" in 69 s). */
#define SUN_TT_MINUS_UTC_S 69.184
#define SUN_AU_M           1.495978707e11 /**< [m] astronomical unit (IAU 2012) */
#define SUN_RADIUS_M       6.957e8        /**< [m] nominal solar radius (IAU 2015 B3) */

/** Earth's heliocentric ecliptic longitude, latitude [rad] and distance [AU] (VSOP87D,
 *  ecliptic and mean equinox of date, truncated: sun_vsop87.c), tau = TT Julian millennia
 *  since J2000. */
void sun_vsop87_earth(double tau, double *l_rad, double *b_rad, double *r_au);
/** Apparent geocentric Earth-to-Sun vector [m] in N (equator of date, x at the CIO) at the
 *  UTC Julian date jd: VSOP87D, the FK5 correction, nutation (the four largest IAU 1980
 *  terms), annual aberration (Meeus, Astronomical Algorithms 2nd ed., ch. 25 "higher
 *  accuracy", ch. 22), then from the true equinox to the CIO by GAST - ERA.  Error against
 *  DE421 0.3" at most over 2000-2050 (tests/py/test_sun_oracle.py; the Almanac: 36"). */
void sun_position_precise_N(double jd, double r_N[3]);
/** Unit vector of sun_position_precise_N. */
void sun_direction_precise_N(double jd, double s_N[3]);

/** Fraction 0..1 of the solar disk seen from r_N [m] that the Earth (a sphere of radius
 *  EARTH_R_MEAN_M, the plant's spherical Earth) leaves uncovered, for the Earth-to-Sun vector
 *  r_sun_N [m]: the conical shadow, umbra (0) and penumbra (between), as the occultation of
 *  two disks of angular radii asin(R_sun/|r_sun - r|) and asin(R_E/|r|) (Montenbruck & Gill,
 *  Satellite Orbits, 3.4.2; uniform solar disk, no atmosphere).  NaN input gives 1. */
double sun_lit_fraction(const double r_N[3], const double r_sun_N[3]);

#endif
