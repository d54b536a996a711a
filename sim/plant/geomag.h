/** @file geomag.h  @brief Geomagnetic field models of the plant, chosen per scenario.
 *
 *  GEOMAG_PAPER_DIPOLE: the paper's "direct dipole" (eq. 4): magnitude
 *      B0 (R_E/R)^3 sqrt(1 + 3 sin^2 u sin^2 i), direction of a dipole aligned with Earth's
 *      spin axis, evaluated from u and i (orbital elements in the geomagnetic frame).
 *  GEOMAG_TILTED_DIPOLE: centred dipole from the first three IGRF coefficients (g10, g11, h11).
 *  GEOMAG_IGRF: full IGRF spherical-harmonic model to degree 13 (sim/data/igrf14coeffs.txt).
 */
#ifndef SIM_GEOMAG_H
#define SIM_GEOMAG_H

#include "plant/orbit.h"

typedef enum { GEOMAG_PAPER_DIPOLE = 0, GEOMAG_TILTED_DIPOLE = 1, GEOMAG_IGRF = 2 } GeomagModelKind;

#define GEOMAG_NMAX 13

typedef struct {
    GeomagModelKind kind;
    double decimal_year;                 /**< [yr] epoch at which the coefficients are taken */
    double b0_T;                         /**< [T] equatorial dipole field at R_E (paper model) */
    int    nmax;                         /**< degree used (<= GEOMAG_NMAX) */
    double g[GEOMAG_NMAX + 1][GEOMAG_NMAX + 1]; /**< [nT] Schmidt semi-normalized, at decimal_year */
    double h[GEOMAG_NMAX + 1][GEOMAG_NMAX + 1]; /**< [nT] */
} GeomagModel;

/** Loads IGRF coefficients from the shipped file and interpolates (or extrapolates with the
 *  secular variation) to decimal_year.  Returns 0, or -1 with a message in err. */
int geomag_load_igrf(GeomagModel *m, const char *path, double decimal_year, int nmax,
                     char *err, int err_len);
/** Paper model with equatorial field b0_T at R_E.  */
void geomag_init_paper_dipole(GeomagModel *m, double b0_T);

/** Field in inertial axes [T] at the orbit sample (uses r_E and dcm_EN for IGRF/tilted). */
void geomag_field_N(const GeomagModel *m, const OrbitElements *el, const OrbitSample *s,
                    double b_N[3]);
/** Field in Earth-fixed axes [T] at r_E [m] (IGRF and tilted dipole only). */
void geomag_field_E(const GeomagModel *m, const double r_E[3], double b_E[3]);
/** IGRF geodetic-free helper: field in local North-East-Down [nT] at geocentric radius [km],
 *  colatitude and east longitude [rad]: the quantity the ppigrf oracle returns. */
void geomag_field_ned_geocentric(const GeomagModel *m, double r_km, double colat_rad,
                                 double lon_rad, double b_ned_nT[3]);

/** Field in local North-East-Down [nT] at a geodetic site (WGS-84 latitude, longitude [rad],
 *  height [m]), rotated from geocentric to geodetic NED: used by the ground test stand. */
void geomag_field_ned_geodetic(const GeomagModel *m, double lat_rad, double lon_rad,
                               double alt_m, double b_ned_nT[3]);

#endif
