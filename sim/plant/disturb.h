/** @file disturb.h  @brief Disturbance torques on the spacecraft body.
 *
 *  Gravity gradient (point-mass Earth, body small against the orbit radius):
 *      tau = 3 mu / R^5 (r_B x I r_B),  r_B = position in body axes, I = locked inertia tensor.
 *  Residual magnetic dipole: tau = m_res x b_B.
 *
 *  Solar radiation pressure and aerodynamic drag on flat plates (each: area A, outward unit
 *  normal n, centre of pressure r_cp from the centre of mass, all in body axes); a plate acts
 *  only when its front faces the Sun (the flow), no plate shades another; torque = sum of
 *  r_cp x F.
 *    SRP (Montenbruck & Gill, Satellite Orbits, eq. 3.75 extended by a diffuse part, as in
 *    Wertz, Spacecraft Attitude Determination and Control, sec. 17.2), s = unit vector to the
 *    Sun, cos th = n.s > 0, c_spec + c_diff <= 1 (the rest absorbed):
 *      F = -P A cos th [ (1 - c_spec) s + 2 (c_spec cos th + c_diff / 3) n ],
 *      P = DISTURB_SRP_P_1AU (1 AU / r_sun)^2 times the lit fraction.
 *    Drag (free-molecular flat plate, the momentum of the oncoming flow taken up along it),
 *    v = velocity relative to the atmosphere, cos th = n.v / |v| > 0:
 *      F = -1/2 rho C_d A cos th |v| v.
 */
#ifndef SIM_DISTURB_H
#define SIM_DISTURB_H

/** Gravity-gradient torque [N m]; zero if |r_B| is zero or non-finite. */
void disturb_gravity_gradient(const double inertia_B[3][3], double mu_m3_s2,
                              const double r_B[3], double tau_B[3]);
/** Torque of a magnetic dipole m_B [A m^2] in the field b_B [T]: m x b [N m]. */
void disturb_dipole_torque(const double m_B[3], const double b_B[3], double tau_B[3]);

#define DISTURB_SRP_P_1AU 4.56e-6 /**< [N/m^2] solar radiation pressure at 1 AU (absorbed) */
#define DISTURB_MAX_PLATES 6       /**< plates of the plant's body (the box's faces) */

/** One flat plate of the body surface. */
typedef struct {
    double area_m2;     /**< [m^2] */
    double normal_B[3]; /**< outward unit normal, body axes */
    double cp_B[3];     /**< [m] centre of pressure from the centre of mass, body axes */
    double c_spec;      /**< [-] specular reflectivity */
    double c_diff;      /**< [-] diffuse reflectivity (absorbed: 1 - c_spec - c_diff) */
} DisturbPlate;

/** SRP force and torque on n plates [N, N m] for the unit sun direction s_B and the pressure
 *  p_N_m2 (already scaled by distance and lit fraction); force_B may be NULL. */
void disturb_srp(const DisturbPlate *plates, int n, const double s_B[3], double p_N_m2,
                 double force_B[3], double tau_B[3]);
/** Aerodynamic force and torque on n plates [N, N m] for the density rho [kg/m^3], the drag
 *  coefficient cd and the spacecraft's velocity relative to the atmosphere v_rel_B [m/s];
 *  force_B may be NULL. */
void disturb_aero(const DisturbPlate *plates, int n, double rho_kg_m3, double cd,
                  const double v_rel_B[3], double force_B[3], double tau_B[3]);
/** The six faces of a box of edge lengths size_B [m] whose geometric centre lies at
 *  centre_B [m] from the centre of mass, each face's centre its centre of pressure, all with
 *  the reflectivities c_spec, c_diff.  Fills plates[0..5] (+x, -x, +y, -y, +z, -z). */
void disturb_box_plates(const double size_B[3], const double centre_B[3], double c_spec,
                        double c_diff, DisturbPlate plates[6]);

#endif
