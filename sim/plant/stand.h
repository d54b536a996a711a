/** @file stand.h  @brief Ground test stand of paper 000 (eqs. 10-12): the model spacecraft hangs
 *  on a weight-relief suspension and turns by phi about the vertical suspension axis, whose unit
 *  vector in body axes is n; one coil along body x; a constant local field (Moscow).
 *
 *  Inertia: moments J_x, J_y, J_z and products J_xy, J_xz (the tensor's off-diagonal elements
 *  are -J_xy, -J_xz, as in eq. 10: (J n)_x = J_x n_x - J_xy n_y - J_xz n_z).
 *
 *  Two equations of motion (StandModel):
 *  - STAND_EXACT (default): the suspension reacts every torque normal to n and does no work,
 *    so the motion about the fixed axis is (n^T J n) phi'' = n . M - c phi'.  The gyroscopic
 *    term phi'^2 n x (J n) is normal to n and is carried by the suspension.
 *  - STAND_PAPER: the paper's reduction to the body y component (eq. 11),
 *        a1 phi'' + a2 phi'^2 = M_y / J_y,
 *        a1 = n_y - (J_xy/J_y) n_x,  a2 = ((J_x - J_z)/J_y) n_x n_z - (J_xy/J_y) n_y n_z,
 *    which keeps the y component of the gyroscopic term but drops the suspension's reaction;
 *    its torque-free solution phi' ~ exp(-a2 phi / a1) changes the kinetic energy with no
 *    work done.  Kept to reproduce the paper's quadrature (12); test_stand shows the choice.
 *  Paper's dimensionless form: tau = omega0 t, M_bar = M_y / (J_y omega0^2), solution (12)
 *      tau = C1 + integral dphi / [C2 exp(-2 a2 phi / a1) + M_bar / a2]^(1/2).
 *
 *  Geometry: lab frame L = local North-East-Down.  At phi = 0 the body axis n points Up and the
 *  projection of body x on the horizontal points North (turned by heading_rad towards East);
 *  phi turns the body right-handedly about n (Up), i.e. from North towards West.  The torque
 *  about n of the one coil is m_x (B . (x x n))-ish: proportional to the horizontal field
 *  across body x, so the reference heading decides the coil's authority there (none when
 *  body x lies along the horizontal field, as a compass needle).
 */
#ifndef SIM_STAND_H
#define SIM_STAND_H

#include <stdbool.h>

#include "plant/coils.h"
#include "plant/dynamics.h"
#include "plant/geomag.h"

/* Paper 000's site and model spacecraft. */
#define STAND_MOSCOW_LAT_DEG 55.75222
#define STAND_MOSCOW_LON_DEG 37.61556
#define STAND_FIELD_T 51e-6         /**< [T] |B| at the site (paper) */
#define STAND_DECLINATION_DEG 7.0   /**< [deg] magnetic declination (paper) */
#define STAND_J_KGM2 0.59           /**< [kg m^2] model spacecraft moment of inertia */
#define STAND_L_AM2 1.66            /**< [A m^2] model coil dipole */

typedef enum { STAND_EXACT = 0, STAND_PAPER = 1 } StandModel;

typedef struct {
    double j_x, j_y, j_z;   /**< [kg m^2] moments of inertia */
    double j_xy, j_xz;      /**< [kg m^2] products of inertia (tensor elements -j_xy, -j_xz) */
    double n_B[3];          /**< [-] suspension axis in body axes, unit */
    double l_max_Am2;       /**< [A m^2] coil (body x) dipole limit */
    double b_L_T[3];        /**< [T] local field in lab NED axes, constant */
    double omega0_rad_s;    /**< [rad/s] time scale of the paper's dimensionless form */
    double c_damp_Nms;      /**< [N m s/rad] suspension viscous damping (>= 0) */
    double heading_rad;     /**< [rad] heading of the reference attitude (phi = 0): body x's
                                 horizontal projection this far from North towards East
                                 (0: North, as in the geometry below) */
    StandModel model;
    bool   coil_dynamics;   /**< true: coil driven by duty through its L/R model (coil below);
                                 false: ideal dipole coil_dipole_Am2 (the paper's view) */
    CoilParams coil;        /**< the model's coil along body x (m_max = l_max_Am2) */
} StandParams;

typedef struct {
    double phi_rad;         /**< [rad] rotation about n from the reference heading */
    double phidot_rad_s;    /**< [rad/s] */
    double coil_current_A;  /**< [A] (coil_dynamics) */
    double coil_temp_C;     /**< [degC] (coil_dynamics) */
} StandState;

typedef struct {
    double coil_dipole_Am2; /**< [A m^2] ideal coil dipole along body x (clamped to l_max), used
                                 when coil_dynamics is false */
    double coil_duty;       /**< [-] signed PWM duty, used when coil_dynamics is true */
    double supply_V;        /**< [V] H-bridge supply, used when coil_dynamics is true */
    double torque_ext_B[3]; /**< [N m] further torque in body axes (tests, disturbances) */
} StandInputs;

/** Model spacecraft of paper 000 (J = 0.59 kg m^2 on all axes, no products, n = y, L = 1.66),
 *  field |B| = 51 uT with the paper's 7 deg declination and a nominal 72 deg inclination (use
 *  stand_site_field() for the IGRF inclination), omega0 = the full-scale orbital rate at 550 km
 *  over K_omega0 = (K_L K_B / K_J)^(1/2) = 0.33 (the model's time runs 3x faster), exact model, no damping, ideal coil; the coil model
 *  (used with coil_dynamics) is the flight rod's coils.h default scaled to the model's dipole:
 *  k = 4 A m^2/A, m_max = 1.66 A m^2 (1.9 A m^2 unsaturated at 12 V). */
void       stand_params_default(StandParams *p);
PhysStatus stand_params_check(const StandParams *p);

/** State at angle phi and rate phidot, coil at rest at its ambient temperature. */
void   stand_state_init(StandState *s, const StandParams *p, double phi_rad, double phidot_rad_s);
/** Coil dipole along body x [A m^2] for the state and inputs (ideal or from the current). */
double stand_coil_dipole(const StandParams *p, const StandInputs *in, const StandState *s);
/** Kinetic energy of the turn about n, 1/2 (n^T J n) phi'^2 [J]. */
double stand_energy(const StandParams *p, const StandState *s);
/** The paper's coefficients a1, a2 of eq. (11). */
void   stand_paper_coeffs(const StandParams *p, double *a1, double *a2);
/** n^T J n [kg m^2]: the inertia about the suspension axis. */
double stand_axis_inertia(const StandParams *p);
/** dcm_BR(phi): body from the reference attitude (the body at phi = 0), the body turned by
 *  +phi about n (the attitude error of a stand; its encoder's reading). */
void   stand_dcm_br(const StandParams *p, double phi, double r[3][3]);
/** dcm_BL(phi): body from the lab (NED), the reference heading included. */
void   stand_dcm_bl(const StandParams *p, double phi, double d[3][3]);
/** Field in body axes [T] at angle phi. */
void   stand_field_B(const StandParams *p, double phi_rad, double b_B[3]);
/** Total torque on the body [N m] (coil dipole m_x along body x, times b_B, + external) at phi. */
void   stand_torque_B(const StandParams *p, const StandInputs *in, double phi_rad, double m_B[3]);
/** The same for an explicit coil dipole m_x [A m^2] (not clamped). */
void   stand_torque_dipole_B(const StandParams *p, const StandInputs *in, double m_x_Am2,
                             double phi_rad, double m_B[3]);
/** phi'' [rad/s^2] of the selected model. */
double stand_accel(const StandParams *p, const StandInputs *in, const StandState *s);
/** One RK4 step (inputs held) of phi, phi' and, with coil_dynamics, the coil current; the coil
 *  temperature follows once per step.  Rejects non-finite inputs, supply < 0 or dt <= 0,
 *  leaving the state. */
PhysStatus stand_step(StandState *s, const StandParams *p, const StandInputs *in, double dt_s);

/** The paper's quadrature (12), dimensionless: tau(phi) - tau(phi0) for a1 phi'' + a2 phi'^2 =
 *  m_bar from phi0 with phi'(phi0) = dphi0 > 0 (phi' = dphi/dtau), by composite 5-point
 *  Gauss-Legendre on n_panels panels.  Returns NAN if the bracket goes non-positive on the way
 *  (the motion stops before reaching phi). */
double stand_paper_quadrature(double a1, double a2, double m_bar, double phi0, double dphi0,
                              double phi, int n_panels);

/** Site field for the stand [T, NED]: magnitude b_mag_T and declination decl_rad as given (the
 *  paper's), inclination from the geomagnetic model at the geodetic site; the inclination
 *  [rad] is returned in *incl_rad if not NULL. */
void stand_site_field(const GeomagModel *m, double lat_rad, double lon_rad, double alt_m,
                      double b_mag_T, double decl_rad, double b_L_T[3], double *incl_rad);

#endif
