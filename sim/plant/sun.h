/** @file sun.h  @brief Low-precision solar ephemeris and Earth-shadow test for the plant. */
#ifndef SIM_SUN_H
#define SIM_SUN_H

#include <stdbool.h>

/** Unit vector from Earth to the Sun in inertial axes N at Julian date jd (accuracy
 *  ~0.01 deg, Astronomical Almanac low-precision formulae). */
void sun_direction_N(double jd, double s_N[3]);
/** True when a spacecraft at r_N [m] is in Earth's shadow (cylindrical umbra model)
 *  for the sun direction s_N. */
bool sun_in_eclipse(const double r_N[3], const double s_N[3]);

#endif
