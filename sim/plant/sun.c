/* Solar ephemerides: the Astronomical Almanac's low precision one (section C "Sun, low
 * precision") and Meeus' higher-accuracy apparent Sun on VSOP87D; Earth's shadow as a cylinder
 * or as the cone of two occulting disks. */
#include "plant/sun.h"

#include <math.h>
#include <stddef.h>

#include "plant/orbit.h"

#define SUN_DEG (3.14159265358979323846 / 180.0)
#define SUN_ARCSEC (SUN_DEG / 3600.0)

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

/* ---------------------------------------------------------------- precise Sun */
void sun_position_precise_N(double jd, double r_N[3])
{
    double jde = jd + SUN_TT_MINUS_UTC_S / 86400.0;
    double t = (jde - 2451545.0) / 36525.0;
    double l, b, r;
    sun_vsop87_earth(t / 10.0, &l, &b, &r);
    /* geocentric: the Sun seen from the Earth, then VSOP87 -> FK5 (Meeus 25.9) */
    double th = l + 3.14159265358979323846, be = -b;
    double lp = th - (1.397 + 0.00031 * t) * t * SUN_DEG;
    th += -0.09033 * SUN_ARCSEC;
    be += 0.03916 * (cos(lp) - sin(lp)) * SUN_ARCSEC;
    /* nutation: the four largest terms (Meeus ch. 22, 0.5" in longitude, 0.1" in obliquity) */
    double om = (125.04452 - 1934.136261 * t) * SUN_DEG;
    double ls = (280.4665 + 36000.7698 * t) * SUN_DEG, lm = (218.3165 + 481267.8813 * t) * SUN_DEG;
    double dpsi = (-17.20 * sin(om) - 1.32 * sin(2.0 * ls) - 0.23 * sin(2.0 * lm) +
                   0.21 * sin(2.0 * om)) * SUN_ARCSEC;
    double deps = (9.20 * cos(om) + 0.57 * cos(2.0 * ls) + 0.10 * cos(2.0 * lm) -
                   0.09 * cos(2.0 * om)) * SUN_ARCSEC;
    double eps0 = (84381.448 + t * (-46.8150 + t * (-0.00059 + t * 0.001813))) * SUN_ARCSEC;
    double eps = eps0 + deps;
    /* apparent longitude: nutation and the annual aberration (the light time included) */
    double lam = th + dpsi - 20.4898 / r * SUN_ARCSEC;
    double cb = cos(be), sb = sin(be), cl = cos(lam), sl = sin(lam);
    double ce = cos(eps), se = sin(eps);
    double s[3] = {cb * cl, cb * sl * ce - sb * se, cb * sl * se + sb * ce};
    /* true equinox -> CIO: right ascensions less GAST - ERA = (GMST - ERA) + dpsi cos(eps) */
    double d = sun_gmst_minus_era(jde) + dpsi * ce;
    double c = cos(d), sn = sin(d), rm = r * SUN_AU_M;
    r_N[0] = (c * s[0] + sn * s[1]) * rm;
    r_N[1] = (-sn * s[0] + c * s[1]) * rm;
    r_N[2] = s[2] * rm;
}

void sun_direction_precise_N(double jd, double s_N[3])
{
    double r[3];
    sun_position_precise_N(jd, r);
    double n = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    for (int k = 0; k < 3; k++) {
        s_N[k] = r[k] / n;
    }
}

/* ---------------------------------------------------------------- conical shadow */
double sun_lit_fraction(const double r_N[3], const double r_sun_N[3])
{
    double d[3] = {r_sun_N[0] - r_N[0], r_sun_N[1] - r_N[1], r_sun_N[2] - r_N[2]};
    double rn = sqrt(r_N[0] * r_N[0] + r_N[1] * r_N[1] + r_N[2] * r_N[2]);
    double dn = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (!(rn > EARTH_R_MEAN_M) || !(dn > SUN_RADIUS_M) || !isfinite(rn) || !isfinite(dn)) {
        return 1.0; /* inside the Earth or the Sun, or NaN: no shadow claimed */
    }
    double a = asin(SUN_RADIUS_M / dn);   /* apparent radius of the Sun */
    double bb = asin(EARTH_R_MEAN_M / rn); /* apparent radius of the Earth */
    double cc = -(r_N[0] * d[0] + r_N[1] * d[1] + r_N[2] * d[2]) / (rn * dn);
    double c = acos(cc > 1.0 ? 1.0 : (cc < -1.0 ? -1.0 : cc)); /* their separation */
    if (c >= a + bb) {
        return 1.0; /* disks apart */
    }
    if (c <= bb - a) {
        return 0.0; /* umbra: the Earth covers the whole Sun */
    }
    if (c <= a - bb) {
        return 1.0 - (bb * bb) / (a * a); /* annular: the Earth inside the solar disk */
    }
    /* partial: the area of the lens of the two overlapping disks (M&G eq. 3.92-3.94) */
    double x = (c * c + a * a - bb * bb) / (2.0 * c);
    double y = sqrt(fmax(a * a - x * x, 0.0));
    double xa = x / a, xb = (c - x) / bb;
    double area = a * a * acos(xa > 1.0 ? 1.0 : (xa < -1.0 ? -1.0 : xa)) +
                  bb * bb * acos(xb > 1.0 ? 1.0 : (xb < -1.0 ? -1.0 : xb)) - c * y;
    double f = 1.0 - area / (3.14159265358979323846 * a * a);
    return f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
}
