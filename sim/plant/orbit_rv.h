/** @file orbit_rv.h  @brief Osculating Keplerian elements of a position and velocity (the
 *  inverse of orbit_eval without J2), to start the element-based plant orbit from a state
 *  such as SGP4's at a TLE epoch. */
#ifndef SIM_ORBIT_RV_H
#define SIM_ORBIT_RV_H

#include "plant/orbit.h"

/** Two-body elements (gravitational parameter mu [m^3/s^2]) whose orbit_eval at t = 0 gives
 *  r_N [m], v_N [m/s] back.  Angles in [0, 2 pi).  Conventions where an angle is undefined:
 *  an equatorial orbit (i < 1e-10 rad or > pi - 1e-10) has raan = 0 (the node is the x axis),
 *  a circular one (e < 1e-12) argp = 0 (perigee at the node).  j2 = false, epoch_jd as given.
 *  Returns 0, or -1 (el untouched) for a non-finite input, r = 0, a radial trajectory (h = 0)
 *  or an unbound one (e >= 1). */
int orbit_elements_from_rv(double mu, const double r_N[3], const double v_N[3], double epoch_jd,
                           OrbitElements *el);

#endif
