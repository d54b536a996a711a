/** @file orbit.h  @brief Truth orbit: two-body Keplerian (optional mean J2 secular drift) in
 *  closed form, or integrated numerically (Cowell, orbit_cowell.h); Earth rotation, and the
 *  papers' orbital frame O.
 *
 *  Frames: N = Earth-centred inertial (J2000-like, z = Earth's spin axis), E = Earth-fixed
 *  (rotates about z by the Earth rotation angle), O = the papers' orbital frame:
 *  x_O along the velocity (for a circular orbit; in general the transverse direction),
 *  y_O along the radius vector (up), z_O = x_O x y_O (minus the orbit normal).
 *  Passive DCMs: v_O = dcm_ON v_N.
 */
#ifndef SIM_ORBIT_H
#define SIM_ORBIT_H

#include <stdbool.h>

#define EARTH_MU_M3_S2   3.986004418e14  /**< [m^3/s^2] WGS-84 / EGM-96 */
#define EARTH_R_MEAN_M   6371.0e3        /**< [m] mean radius (the paper's R_E) */
#define EARTH_R_EQ_M     6378.137e3      /**< [m] WGS-84 equatorial radius (J2 reference) */
#define EARTH_J2         1.08262668e-3   /**< [-] */
#define EARTH_OMEGA_RAD_S 7.2921150e-5   /**< [rad/s] sidereal rotation rate */

/** Truth orbit model.  KEPLER and MEAN_J2 are closed forms of the elements (MEAN_J2: first
 *  order secular J2 drift of RAAN, argp and M, the firmware propagator's model, whose r and v
 *  are not a solution of the J2 equations of motion); COWELL integrates r'' = a(r, v)
 *  (orbit_cowell.h) from the elements taken as osculating at the epoch. */
typedef enum { ORBIT_MODEL_KEPLER = 0, ORBIT_MODEL_MEAN_J2 = 1, ORBIT_MODEL_COWELL = 2 } OrbitModel;

/** Force model and step of ORBIT_MODEL_COWELL. */
typedef struct {
    int    zonal_degree;   /**< highest zonal J_n, 2..6 */
    bool   drag;           /**< atmospheric drag */
    bool   third_body;     /**< sun and moon point masses */
    double drag_cd;        /**< [-] drag coefficient */
    double drag_area_m2;   /**< [m^2] cross-section (fixed: attitude-independent) */
    double mass_kg;        /**< [kg] spacecraft mass */
    double step_s;         /**< [s] integration step */
} OrbitCowellParams;

typedef struct {
    double a_m;        /**< [m] semi-major axis */
    double e;          /**< [-] eccentricity, 0 <= e < 1 */
    double i_rad;      /**< [rad] inclination */
    double raan_rad;   /**< [rad] right ascension of the ascending node at epoch */
    double argp_rad;   /**< [rad] argument of perigee at epoch */
    double m0_rad;     /**< [rad] mean anomaly at epoch */
    OrbitModel model;  /**< KEPLER (default), MEAN_J2 (scenario `orbit.j2 = true`), COWELL */
    OrbitCowellParams cowell; /**< used by ORBIT_MODEL_COWELL only */
    double epoch_jd;   /**< [day] Julian date (UTC ~ UT1) at t = 0; sets Earth rotation angle,
                            IGRF epoch and sun position */
} OrbitElements;

typedef struct {
    double t_s;            /**< [s] time since epoch */
    double r_N[3];         /**< [m] position */
    double v_N[3];         /**< [m/s] velocity */
    double u_rad;          /**< [rad] argument of latitude (argp + true anomaly) */
    double dcm_ON[3][3];   /**< orbital frame from inertial */
    double omega_ON_O[3];  /**< [rad/s] rate of O relative to N, in O */
    double domega_ON_O[3]; /**< [rad/s^2] its derivative (nonzero for e > 0) */
    double dcm_EN[3][3];   /**< Earth-fixed from inertial */
    double r_E[3];         /**< [m] position in Earth-fixed axes */
} OrbitSample;

/** Mean motion sqrt(mu/a^3) [rad/s] (the papers' omega_0 for a circular orbit). */
double orbit_mean_motion(double a_m);
/** Returns 0 on success, -1 on invalid elements (a <= R_E, e outside [0,1), non-finite). */
int  orbit_elements_check(const OrbitElements *el);
/** Evaluates the orbit at t (closed form: Kepler's equation, no integration drift).
 *  v_N is the exact time derivative of r_N (including the J2 node drift).  Invalid elements
 *  or a non-finite t give an all-NaN sample (check orbit_elements_check first). */
void orbit_eval(const OrbitElements *el, double t_s, OrbitSample *out);
/** Earth rotation angle [rad] (IERS 2003 ERA, from UT1 Julian date). */
double earth_rotation_angle(double jd_ut1);
/** Decimal year of a Julian date (for IGRF time interpolation): year + days elapsed since
 *  1 January 0h / days in that year (the IGRF tables' and ppigrf's convention). */
double jd_to_decimal_year(double jd);

/* ---- Additions (plantenv) ---- */
#define ORBIT_DEFAULT_ALT_M    550.0e3     /**< [m] papers' altitude above R_E (mean radius) */
#define ORBIT_DEFAULT_EPOCH_JD 2461041.5   /**< [day] 2026-01-01 00:00 UTC */

/** Papers' default scenario: circular, i = 90 deg, 550 km above R_E = 6371 km, RAAN = argp =
 *  M0 = 0, Kepler model, epoch ORBIT_DEFAULT_EPOCH_JD; Cowell parameters per
 *  orbit_cowell_params_default(). */
void orbit_elements_default(OrbitElements *el);
/** Cowell defaults: J2..J6, drag on, Cd 2.2, 1 m^2, 100 kg (B = 0.022 m^2/kg: placeholders
 *  of a ~100 kg microsatellite, set them per mission), step ORBIT_COWELL_STEP_DEFAULT_S. */
void orbit_cowell_params_default(OrbitCowellParams *c);
/** Secular rates [rad/s] the model applies (J2 first order for MEAN_J2; else 0, 0, n).
 *  Any output pointer may be NULL. */
void orbit_secular_rates(const OrbitElements *el, double *raan_dot, double *argp_dot,
                         double *m_dot);
/** Eccentric anomaly [rad] in [0, 2 pi) for mean anomaly m_rad (Newton, <= 30 iterations). */
double orbit_solve_kepler(double m_rad, double e);
/** Earth-fixed from inertial for Earth rotation angle era_rad: rotation about z. */
void earth_dcm_EN(double era_rad, double dcm_EN[3][3]);
/** Julian date of a Gregorian calendar date, hour_utc in [0, 24). */
double jd_from_calendar(int year, int month, int day, double hour_utc);

#define ORBIT_COWELL_RING 32 /**< Cowell nodes kept: queries up to 31 steps back are
                                  interpolated, older ones re-run from the epoch */
/** A node of the Cowell grid: time, state and acceleration. */
typedef struct {
    double t_s, r[3], v[3], a[3];
} OrbitNode;

/** Elements with their per-orbit constants precomputed (trigonometry of i and RAAN, rates,
 *  ERA at epoch): the plant's per-step path.  orbit_eval() == orbit_prepare() +
 *  orbit_propagate(), same numbers.  For COWELL it also holds the last ORBIT_COWELL_RING
 *  grid nodes: a cache (the sample at t depends on t only), which orbit_propagate extends. */
typedef struct {
    OrbitElements el;
    int    valid;                       /**< 1 after a successful orbit_prepare() */
    double raan_dot, argp_dot, m_dot;   /**< [rad/s] secular rates applied */
    double ci, si, co0, so0;            /**< cos/sin of i and of RAAN at epoch */
    double sq;                          /**< sqrt(1 - e^2) */
    double era0_rad;                    /**< [rad] Earth rotation angle at epoch */
    OrbitNode node[ORBIT_COWELL_RING];  /**< COWELL: node k in slot k % ORBIT_COWELL_RING */
    long   k_first, k_last;             /**< COWELL: grid indices held, k_first..k_last */
    unsigned long restarts;             /**< COWELL: queries older than the ring (re-run from
                                             the epoch; 0 in a plant run) */
    unsigned long steps;                /**< COWELL: RK4 steps taken */
} OrbitPropagator;
/** Returns 0, or -1 for invalid elements (then orbit_propagate() gives NaN samples). */
int  orbit_prepare(const OrbitElements *el, OrbitPropagator *p);
/** The sample at t.  Not const: a COWELL propagator integrates forward to t (its cache). */
void orbit_propagate(OrbitPropagator *p, double t_s, OrbitSample *out);

#endif
