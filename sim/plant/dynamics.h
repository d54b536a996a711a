/** @file dynamics.h  @brief Rigid body with three reaction wheels (a gyrostat), double precision.
 *
 *  Conventions (the same as firmware/core/math/adcs_math.h, reimplemented here in double so the
 *  plant never links firmware code): quaternions scalar-first q = [w x y z], Hamilton product;
 *  q_BN takes inertial (N) components to body (B) components through the passive DCM
 *  v_B = dcm_BN v_N; kinematics dq_BN/dt = 1/2 q_BN (x) [0, omega_BN_B].
 *
 *  Gyrostat with one symmetric rotor per body axis (wheel s spins about body axis s):
 *      I_b omega_dot + omega x (I_b omega + h_w) = tau_ext - h_w_dot
 *  where I_b = I_locked - diag(I_M) is the inertia of everything except the rotors' axial
 *  spin inertia, and h_w[s] = I_M (Omega_s + omega_s) is rotor s's ABSOLUTE axial angular
 *  momentum (Omega_s = rotor speed relative to the body).  h_w_dot is the motor torque minus
 *  the bearing friction: an internal torque, so total angular momentum I_b omega + h_w is
 *  conserved exactly by the equations (the tests check the integration does too).
 */
#ifndef SIM_DYNAMICS_H
#define SIM_DYNAMICS_H

/** Status of the plant's physics modules (0 = OK, negative = rejected). */
typedef enum {
    PHYS_OK = 0,
    PHYS_E_NONFINITE = -1,      /**< a NaN or infinite number */
    PHYS_E_INERTIA_NONPOS = -2, /**< a principal moment (diagonal element) <= 0 */
    PHYS_E_INERTIA_ASYM = -3,   /**< tensor not symmetric */
    PHYS_E_INERTIA_NOT_PD = -4, /**< tensor not positive definite */
    PHYS_E_INERTIA_TRIANGLE = -5, /**< principal moments violate I1 <= I2 + I3 (no real body) */
    PHYS_E_COIL = -6,           /**< coil parameter out of range */
    PHYS_E_WHEEL = -7,          /**< wheel parameter out of range */
    PHYS_E_INPUT = -8,          /**< step input out of range (dt <= 0, supply < 0, ...) */
    PHYS_E_STAND = -9           /**< test-stand parameter out of range */
} PhysStatus;

/** Human-readable text for a status (never NULL). */
const char *phys_status_str(PhysStatus s);

/* Small double-precision helpers (row-major 3x3).  ISO C99 does not convert double (*)[3] to
 * const double (*)[3] implicitly: wrap a non-const matrix argument in DM3_C(). */
#define DM3_C(m) ((const double(*)[3])(m))
void   dv3_cross(const double a[3], const double b[3], double out[3]);
double dv3_dot(const double a[3], const double b[3]);
double dv3_norm(const double a[3]);
void   dm3_mulv(const double m[3][3], const double v[3], double out[3]);
void   dm3_tmulv(const double m[3][3], const double v[3], double out[3]); /**< m^T v */
/** Inverse of a 3x3 matrix; returns PHYS_E_INERTIA_NOT_PD if singular (|det| tiny). */
PhysStatus dm3_inverse(const double m[3][3], double out[3][3]);

void dq_mul(const double a[4], const double b[4], double out[4]);  /**< Hamilton a (x) b */
/** Normalizes in place; a zero or non-finite quaternion becomes identity and returns error. */
PhysStatus dq_normalize(double q[4]);
void dq_to_dcm(const double q_BN[4], double dcm_BN[3][3]);          /**< passive dcm_BN */
/** dq/dt = 1/2 q (x) [0, omega]. */
void dq_derivative(const double q[4], const double omega[3], double qdot[4]);
/** Quaternion of a frame rotated by angle [rad] about a unit axis (q = [cos a/2, sin a/2 e]). */
void dq_from_axis_angle(const double axis_unit[3], double angle_rad, double q[4]);

/** Checks an inertia tensor [kg m^2]: finite, symmetric (1e-9 relative), diagonal > 0,
 *  positive definite, principal moments satisfy the triangle inequality. */
PhysStatus dyn_inertia_check(const double inertia[3][3]);

/** Body angular acceleration of the gyrostat above.
 *  inertia_b, inertia_b_inv: I_b and its inverse; h_w: rotor absolute axial momenta (body axes
 *  x,y,z); hdot_w: their rates (motor minus friction); tau_ext_B: external torque. */
void dyn_omega_dot(const double inertia_b[3][3], const double inertia_b_inv[3][3],
                   const double omega_BN_B[3], const double h_w[3], const double hdot_w[3],
                   const double tau_ext_B[3], double omega_dot[3]);

#endif
