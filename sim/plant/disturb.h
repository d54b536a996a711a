/** @file disturb.h  @brief Disturbance torques on the spacecraft body.
 *
 *  Gravity gradient (point-mass Earth, body small against the orbit radius):
 *      tau = 3 mu / R^5 (r_B x I r_B),  r_B = position in body axes, I = locked inertia tensor.
 *  Residual magnetic dipole: tau = m_res x b_B.
 */
#ifndef SIM_DISTURB_H
#define SIM_DISTURB_H

/** Gravity-gradient torque [N m]; zero if |r_B| is zero or non-finite. */
void disturb_gravity_gradient(const double inertia_B[3][3], double mu_m3_s2,
                              const double r_B[3], double tau_B[3]);
/** Torque of a magnetic dipole m_B [A m^2] in the field b_B [T]: m x b [N m]. */
void disturb_dipole_torque(const double m_B[3], const double b_B[3], double tau_B[3]);

#endif
