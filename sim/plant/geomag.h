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
    /* Added (plantenv): recurrence factors precomputed once by geomag_prepare() (called by
     * the init/load functions) so that an evaluation needs no sqrt/pow per term.  A model
     * whose g/h were filled by hand still evaluates correctly, only slower, until prepared. */
    int    prepared;                         /**< GEOMAG_PREPARED when the tables are valid */
    double f_a[GEOMAG_NMAX + 1][GEOMAG_NMAX + 1]; /**< (2n-1)/sqrt(n^2-m^2) */
    double f_b[GEOMAG_NMAX + 1][GEOMAG_NMAX + 1]; /**< sqrt((n-1)^2-m^2)/sqrt(n^2-m^2) */
    double f_s[GEOMAG_NMAX + 1][GEOMAG_NMAX + 1]; /**< sqrt(n^2-m^2) */
    double f_mm[GEOMAG_NMAX + 1];                 /**< sqrt((2m-1)/(2m)), sectoral step */
    double f_d0[GEOMAG_NMAX + 1];                 /**< sqrt(n(n+1)/2): dP_n0 = -f_d0 P_n1 */
} GeomagModel;

#define GEOMAG_PREPARED 0x1A6F14   /**< value of GeomagModel.prepared once tables are set */
#define GEOMAG_IGRF_A_KM 6371.2    /**< [km] IGRF reference radius */
/** [T] Equatorial dipole field at R_E = 6371 km from the IGRF-14 2025.0 dipole
 *  (sqrt(g10^2 + g11^2 + h11^2) = 29733 nT at 6371.2 km): a physical default for b0_T. */
#define GEOMAG_B0_IGRF2025_T 2.9736e-5
#define GEOMAG_WGS84_A_KM 6378.137
#define GEOMAG_WGS84_E2 0.00669437999014

/** Loads IGRF coefficients from the shipped file and interpolates (or extrapolates with the
 *  secular variation) to decimal_year.  Returns 0, or -1 with a message in err.
 *  Linear in decimal year between the 5-year models, then the SV up to the file's sv_until
 *  (IGRF-14: 1900.0..2030.0; outside -> error).  Errors name the file, and the line for a
 *  malformed one ("path:LINE: ..."); format documented in sim/data/igrf14coeffs.txt.
 *  The coefficients stay fixed at decimal_year for the run (SV ~ 0.1 nT/day). */
int geomag_load_igrf(GeomagModel *m, const char *path, double decimal_year, int nmax,
                     char *err, int err_len);
/** Paper model with equatorial field b0_T at R_E.  */
void geomag_init_paper_dipole(GeomagModel *m, double b0_T);
/** The paper's direct dipole in the orbital frame O (x transverse, y radial, z = -normal)
 *  at radius r_m, argument of latitude u and inclination i (circular-orbit geometry):
 *  b_O = b0 (R_E/r)^3 (cos u sin i, -2 sin u sin i, -cos i) [T]. */
void geomag_paper_dipole_O(double b0_T, double r_m, double u_rad, double i_rad, double b_O[3]);
/** Fills the recurrence tables (idempotent; the load/init functions call it). */
void geomag_prepare(GeomagModel *m);
/** Field [nT] in geocentric spherical components at radius r_km, from cos/sin of the
 *  colatitude and longitude (IGRF: the full sum to m->nmax; other kinds: as IGRF to n = 1).
 *  The form without trigonometric calls the plant's hot path uses; pole-safe. */
void geomag_field_sph(const GeomagModel *m, double r_km, double cos_colat, double sin_colat,
                      double cos_lon, double sin_lon, double *b_r, double *b_theta,
                      double *b_phi);

/** Field in inertial axes [T] at the orbit sample (uses r_E and dcm_EN for IGRF/tilted).
 *  Paper dipole: B = -b0 (R_E/r)^3 [3 (z.r^) r^ - z] with z = spin axis, whose magnitude is
 *  b0 (R_E/r)^3 sqrt(1 + 3 sin^2 u sin^2 i) on a circular orbit (eq. 4). */
void geomag_field_N(const GeomagModel *m, const OrbitElements *el, const OrbitSample *s,
                    double b_N[3]);
/** Field in Earth-fixed axes [T] at r_E [m].  Tilted dipole: closed form
 *  (a/r)^3 [3 (G.r^) r^ - G], G = (g11, h11, g10); paper dipole: its axial dipole. */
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
