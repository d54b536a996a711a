/** @file sgp4.h  @brief Two-line element sets: parsing (with checksums) and SGP4 near-Earth
 *  propagation, written from the published algorithm (Vallado, Crawford, Hujsak, Kelso,
 *  "Revisiting Spacetrack Report #3", AIAA 2006-6753), WGS-72 constants as the standard
 *  asks.  Deep-space SDP4 is not implemented: a TLE with a period of 225 min or more is
 *  refused (SGP4_E_DEEP_SPACE).  Output in TEME (true equator, mean equinox of the epoch),
 *  SI units.
 *
 *  The plant's inertial frame N (orbit.h) has Earth-fixed E = R3(ERA) N.  sgp4_teme_to_N maps
 *  TEME into N so that E is the TLE's own Earth-fixed frame (TEME -> PEF is R3(GMST82),
 *  Vallado's definition of TEME): N = R3(GMST82 - ERA) TEME (passive R3), the angle taken at
 *  the epoch (it drifts 50 arcsec a year).  So the ground track and the magnetic field are
 *  the TLE's.  N is then, in effect, the celestial intermediate frame: its x axis is ERA's
 *  origin, within arcseconds of J2000's x axis, and its pole is the true pole of date (the
 *  plant's "z = Earth's spin axis"), 0.15 deg from J2000's in 2026 (precession 0.145 deg,
 *  nutation <= 0.003 deg; not modelled): a J2000 vector (the sun model's) is off by at most
 *  that.  Taking TEME as N instead would turn the Earth by GMST82 - ERA = 0.33 deg in 2026
 *  (40 km along the track at 550 km).  UT1 = UTC and no polar motion, as everywhere in the
 *  plant.
 */
#ifndef SIM_SGP4_H
#define SIM_SGP4_H

#include <stdbool.h>

/** Why a TLE was refused or a propagation failed. */
typedef enum {
    SGP4_OK = 0,
    SGP4_E_LENGTH,      /**< a line shorter than 69 characters (or longer than 80) */
    SGP4_E_LINE_NUMBER, /**< line 1 does not start with '1 ', line 2 with '2 ' */
    SGP4_E_CHECKSUM,    /**< column 69 is not the modulo-10 checksum of columns 1-68 */
    SGP4_E_FIELD,       /**< a field is not a number of its format (letters, blanks...) */
    SGP4_E_SATNUM,      /**< the two lines name different satellites */
    SGP4_E_RANGE,       /**< a value outside its physical range (e >= 1, n <= 0, i > 180) */
    SGP4_E_DEEP_SPACE,  /**< period >= 225 min: needs SDP4, not implemented */
    SGP4_E_ECC,         /**< propagated eccentricity outside [0, 1) (SGP4 error 1) */
    SGP4_E_MEAN_MOTION, /**< propagated mean motion <= 0 (error 2) */
    SGP4_E_SEMILATUS,   /**< semi-latus rectum < 0 (error 4) */
    SGP4_E_DECAYED      /**< the satellite is below the Earth's surface (error 6) */
} Sgp4Status;

/** WGS-72 (the constants SGP4 element sets are fitted with). */
#define SGP4_MU_KM3_S2 398600.8
#define SGP4_RE_KM     6378.135
#define SGP4_J2        0.001082616
#define SGP4_J3        (-0.00000253881)
#define SGP4_J4        (-0.00000165597)

/** The fields of a TLE, in the TLE's own units (angles in degrees). */
typedef struct {
    int    satnum;
    int    epoch_year;       /**< four digits (57..99 -> 19xx, 00..56 -> 20xx) */
    double epoch_day;        /**< day of the year, 1.0 = 1 January 0h UTC */
    double ndot_2;           /**< [rev/day^2] first derivative of n over 2 (not used by SGP4) */
    double nddot_6;          /**< [rev/day^3] second derivative over 6 (not used) */
    double bstar;            /**< [1/earth radii] drag term */
    double inc_deg, raan_deg, ecc, argp_deg, ma_deg;
    double n_rev_day;        /**< Kozai mean motion [rev/day] */
    double epoch_jd;         /**< [day] Julian date (UTC) of the epoch */
} TleFields;

/** The initialized propagator (sgp4init's constants). */
typedef struct {
    TleFields tle;
    double epoch_jd;
    double ecco, inclo, nodeo, argpo, mo, bstar;
    double no_unkozai;       /**< [rad/min] Brouwer mean motion (Kozai's n recovered) */
    double a_er;             /**< [earth radii] Brouwer mean semi-major axis */
    bool   isimp;            /**< perigee below 220 km: the simplified drag terms */
    double con41, x1mth2, x7thm1, cc1, cc4, cc5, d2, d3, d4, delmo, eta, sinmao;
    double argpdot, omgcof, xmcof, nodedot, nodecf, mdot, t2cof, t3cof, t4cof, t5cof;
    double xlcof, aycof;
} Sgp4Sat;

/** Static message for a status ("bad checksum", ...). */
const char *sgp4_strerror(Sgp4Status s);
/** Parses the two lines (trailing CR/LF/blanks allowed; at most 80 characters each).  On
 *  error *bad_line (if not NULL) is 1 or 2, the line at fault (0 when not one line's). */
Sgp4Status tle_parse(const char *line1, const char *line2, TleFields *out, int *bad_line);
/** Checks and initializes the propagator from parsed fields. */
Sgp4Status sgp4_init(const TleFields *tle, Sgp4Sat *sat);
/** Position [m] and velocity [m/s] in TEME at t_min minutes after the epoch. */
Sgp4Status sgp4_propagate(const Sgp4Sat *sat, double t_min, double r_m[3], double v_m_s[3]);
/** Greenwich mean sidereal time (IAU 1982) [rad] in [0, 2 pi) of a UT1 Julian date. */
double sgp4_gmst82(double jd_ut1);
/** The angle GMST82 - ERA [rad, in (-pi, pi]] of the rotation N = R3(angle) TEME. */
double sgp4_teme_n_angle(double jd_ut1);
/** TEME vectors at epoch jd into the plant's N (see the file comment); in may equal out. */
void sgp4_teme_to_N(double jd_ut1, const double r_teme[3], const double v_teme[3],
                    double r_N[3], double v_N[3]);
/** Parse, initialize, propagate to the epoch and rotate into N: the plant's initial state
 *  from a TLE.  *bad_line as tle_parse's. */
Sgp4Status sgp4_epoch_state_N(const char *line1, const char *line2, double *epoch_jd,
                              double r_N[3], double v_N[3], int *bad_line);

#endif
