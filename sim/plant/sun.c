/* Low-precision solar ephemeris (Astronomical Almanac, section C "Sun, low precision") and a
 * cylindrical Earth-shadow test. */
#include "plant/sun.h"

#include <math.h>
#include <stddef.h>

#include "plant/orbit.h"

#define SUN_DEG (3.14159265358979323846 / 180.0)
#define SUN_ARCSEC (SUN_DEG / 3600.0)
#define SUN_AU_M 1.495978707e11

/* Equinox-of-date direction and distance [AU]; mean equator and equinox of date. */
static void sun_equinox(double jd, double s[3], double *r_au)
{
    double n = jd - 2451545.0;
    double l = fmod(280.460 + 0.9856474 * n, 360.0) * SUN_DEG;
    double g = fmod(357.528 + 0.9856003 * n, 360.0) * SUN_DEG;
    double lam = l + (1.915 * sin(g) + 0.020 * sin(2.0 * g)) * SUN_DEG;
    double eps = (23.439 - 0.0000004 * n) * SUN_DEG;
    s[0] = cos(lam);
    s[1] = cos(eps) * sin(lam);
    s[2] = sin(eps) * sin(lam);
    if (r_au != NULL) {
        *r_au = 1.00014 - 0.01671 * cos(g) - 0.00014 * cos(2.0 * g);
    }
}

void sun_direction_equinox_of_date(double jd, double s[3])
{
    sun_equinox(jd, s, NULL);
}

double sun_gmst_minus_era(double jd)
{
    /* IERS Conventions 2003 eq. 5.32 polynomial (the accumulated precession in right
     * ascension), T in Julian centuries since J2000 (TT ~ UT1 here). */
    double t = (jd - 2451545.0) / 36525.0;
    return (0.014506 + t * (4612.156534 + t * (1.3915817 + t * (-0.00000044 - t * 0.000029956)))) *
           SUN_ARCSEC;
}

void sun_direction_N(double jd, double s_N[3])
{
    double s[3];
    sun_equinox(jd, s, NULL);
    /* N's x axis is the origin earth_rotation_angle() is measured from (the CIO), which lies
     * GMST - ERA east of the equinox: right ascensions shift by -(GMST - ERA). */
    double d = sun_gmst_minus_era(jd);
    double c = cos(d), sn = sin(d);
    s_N[0] = c * s[0] + sn * s[1];
    s_N[1] = -sn * s[0] + c * s[1];
    s_N[2] = s[2];
}

void sun_position_N(double jd, double r_N[3])
{
    double s[3], r_au;
    sun_direction_N(jd, s);
    sun_equinox(jd, r_N, &r_au);
    for (int k = 0; k < 3; k++) {
        r_N[k] = s[k] * r_au * SUN_AU_M;
    }
}

bool sun_in_eclipse(const double r_N[3], const double s_N[3])
{
    double along = r_N[0] * s_N[0] + r_N[1] * s_N[1] + r_N[2] * s_N[2];
    if (!(along < 0.0)) {
        return false; /* sunward half-space (NaN too: no shadow claimed) */
    }
    double p[3] = {r_N[0] - along * s_N[0], r_N[1] - along * s_N[1], r_N[2] - along * s_N[2]};
    return p[0] * p[0] + p[1] * p[1] + p[2] * p[2] < EARTH_R_MEAN_M * EARTH_R_MEAN_M;
}
