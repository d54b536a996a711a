/** @file orbit_cowell.h  @brief Truth orbit by numerical integration (Cowell) of r and v:
 *  central body + zonal harmonics J2..J6 + drag in an exponential atmosphere co-rotating with
 *  the Earth.  Selected by OrbitElements.model = ORBIT_MODEL_COWELL (scenario
 *  `orbit.model = cowell`); orbit_prepare/orbit_propagate (orbit.h) dispatch here.
 *
 *  Gravity: zonal coefficients of EGM-96 (Lemoine et al., NASA/TP-1998-206861; the
 *  normalised C(n,0) of the EGM96 coefficient file), J_n = -sqrt(2n+1) C(n,0), with the
 *  model's own GM and reference radius.  J2 is EARTH_J2 (orbit.h, the same EGM-96 value).
 *  Tesseral terms (the largest, C22/S22, ~1e-6) are not modelled.  Sun and moon (~5e-7 and
 *  1e-6 m/s^2 in LEO, against J2's 1e-2) optionally (orbit.third_body): the sun from sun.c,
 *  the moon from Montenbruck & Gill's low-precision series.
 *
 *  Drag: a = -1/2 rho (Cd A / m) |v_rel| v_rel with v_rel = v - omega_E x r (the atmosphere
 *  turns with the Earth).  rho: the exponential atmosphere of Vallado, Fundamentals of
 *  Astrodynamics and Applications (4th ed.), table 8-4, 0..1000 km, above the table the last
 *  band's scale height; the altitude is above the WGS-84 ellipsoid to first order in the
 *  flattening, h = |r| - R_eq (1 - f sin^2(lat_gc)).  That table is a static mean
 *  atmosphere: the density at 550 km varies ~10x over the solar cycle.  For solar activity a
 *  user would replace orbit_cowell_density() by NRLMSISE-00 (or Jacchia-Bowman 2008) driven
 *  by F10.7 (daily and 81-day mean) and Ap, and the sun's position for the diurnal bulge.
 *
 *  Integrator: classical RK4 at a fixed step (default ORBIT_COWELL_STEP_DEFAULT_S) on the
 *  grid t_k = k h from the epoch, and a quintic Hermite interpolant (r, v, a at both nodes)
 *  between nodes, so that any t is a function of t alone (deterministic whatever the order
 *  of the queries, and the same in the SIL's forked field-ahead helper).  Measured against
 *  scipy DOP853 (rtol 1e-12, itself good to 1e-4 m/day) with an independent J2..J6 + drag
 *  acceleration, 550 km, e = 0.001, i = 97.6 deg, B = 0.022 m^2/kg, outputs between nodes
 *  (tests/py/test_orbit_cowell.py prints this table and asserts the default's row):
 *      h [s]   position error after 1 orbit [m]   after 1 day [m]
 *        2          4.4e-4                        6.6e-3   (rounding: 43200 steps)
 *        5          1.3e-3                        2.6e-2   <- default
 *       10          1.5e-2                        4.2e-1
 *       20          2.5e-1                        9.8
 *       30          1.35                          66
 *  RK4's h^4 from 5 s up; below, rounding grows with the step count.  The same test runs
 *  brahe's (test-only) J2..J6 and drag forces: the oracle with EGM2008's J_n matches brahe
 *  to 4e-6 m/day; the plant (EGM-96) is 0.9 m/day from brahe, the coefficients' difference.
 *  Cost (tools/orbit_dump time=1): the grid's 4 accelerations per 5 s are ~0.1 us per
 *  simulated second; a sample (interpolation + frame) ~0.4 us against ~0.15 us for the Kepler
 *  model, and the plant takes one per 0.1 s field knot: ~40 ns per 0.01 s plant step, ~2.5 s
 *  of a 7-day run.  The interpolant's own error (h^6 |r^(6)| / 46080) is < 1e-9 m at 5 s.
 */
#ifndef SIM_ORBIT_COWELL_H
#define SIM_ORBIT_COWELL_H

#include "plant/orbit.h"

#define ORBIT_ZONAL_MAX 6                  /**< highest zonal degree modelled */
#define EGM96_GM_M3_S2  EARTH_MU_M3_S2     /**< [m^3/s^2] EGM-96 GM (3.986004418e14) */
#define EGM96_R_M       6378136.3          /**< [m] EGM-96 reference radius */
/* EGM-96 normalised C(n,0), n = 3..6 (C(2,0) = -0.484165371736e-3 gives EARTH_J2). */
#define EGM96_C30 0.957254173792e-6
#define EGM96_C40 0.539873863789e-6
#define EGM96_C50 0.685323207893e-7
#define EGM96_C60 -0.149957994714e-6
#define WGS84_FLATTENING (1.0 / 298.257223563) /**< [-] for the altitude above the ellipsoid */
#define ORBIT_GM_SUN_M3_S2  1.32712440018e20 /**< [m^3/s^2] DE405 (Montenbruck & Gill table 3.1) */
#define ORBIT_GM_MOON_M3_S2 4.902801e12      /**< [m^3/s^2] DE405 */
#define ORBIT_OBLIQUITY_J2000_RAD (23.43929111 * 3.14159265358979323846 / 180.0) /**< [rad] */

#define ORBIT_COWELL_STEP_DEFAULT_S 5.0    /**< [s] RK4 step (measured, see above) */
#define ORBIT_COWELL_STEP_MIN_S     0.1
#define ORBIT_COWELL_STEP_MAX_S     60.0

/** Unnormalised J_n of EGM-96 (index n; 0 for n < 2 or n > ORBIT_ZONAL_MAX). */
double orbit_zonal_j(int n);
/** Gravity acceleration [m/s^2] of the central body + zonal terms J2..J_nmax (nmax 0 or 1:
 *  point mass only) at r_N [m] in an Earth-centred frame whose z is the spin axis. */
void orbit_zonal_accel(const double r_N[3], int nmax, double a_N[3]);
/** The zonal potential U [m^2/s^2] (a = grad U), for the tests' gradient and energy checks. */
double orbit_zonal_potential(const double r_N[3], int nmax);
/** Altitude [m] above the ellipsoid (first order in the flattening) of r_N: the height the
 *  density (atmosphere.h, the one table) is looked up at, for the orbit's drag and the
 *  aerodynamic torque alike. */
double orbit_cowell_altitude(const double r_N[3]);
/** Moon position [m] from the Earth's centre in N at Julian date jd (low precision, see
 *  orbit_cowell.c). */
void orbit_moon_position_N(double jd, double m_N[3]);
/** Total acceleration [m/s^2] of the model configured in el at t_s after the epoch (zonal,
 *  sun and moon if enabled, drag if enabled). */
void orbit_cowell_accel(const OrbitElements *el, double t_s, const double r_N[3],
                        const double v_N[3], double a_N[3]);
/** Position and velocity from osculating elements (two-body conversion; the Cowell model's
 *  initial state). */
void orbit_elements_to_rv(const OrbitElements *el, double r_N[3], double v_N[3]);

/* Shared by orbit.c and orbit_cowell.c (not for other callers). */
int  orbit_cowell_prepare(OrbitPropagator *p);
void orbit_cowell_propagate(OrbitPropagator *p, double t_s, OrbitSample *out);
void orbit_fill_nan(OrbitSample *out, double t_s);
/** dcm_EN and r_E of out (out->t_s and r_N set). */
void orbit_fill_earth(const OrbitPropagator *p, OrbitSample *out);

#endif
