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
/* The small helpers are static inline: they sit in the RK4 stage loop, where a call costs as
 * much as the arithmetic (measured with callgrind in tools/c/bench/bench_plant.c). */
static inline void dv3_cross(const double a[3], const double b[3], double out[3])
{
    double x = a[1] * b[2] - a[2] * b[1];
    double y = a[2] * b[0] - a[0] * b[2];
    double z = a[0] * b[1] - a[1] * b[0];
    out[0] = x;
    out[1] = y;
    out[2] = z;
}

static inline double dv3_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

double dv3_norm(const double a[3]);

static inline void dm3_mulv(const double m[3][3], const double v[3], double out[3])
{
    double r0 = m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2];
    double r1 = m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2];
    double r2 = m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2];
    out[0] = r0;
    out[1] = r1;
    out[2] = r2;
}

/** m^T v */
static inline void dm3_tmulv(const double m[3][3], const double v[3], double out[3])
{
    double r0 = m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2];
    double r1 = m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2];
    double r2 = m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2];
    out[0] = r0;
    out[1] = r1;
    out[2] = r2;
}
/** Inverse of a 3x3 matrix; returns PHYS_E_INERTIA_NOT_PD if singular (|det| tiny). */
PhysStatus dm3_inverse(const double m[3][3], double out[3][3]);

/** Hamilton a (x) b */
static inline void dq_mul(const double a[4], const double b[4], double out[4])
{
    double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
    double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
    double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
    double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
    out[0] = w;
    out[1] = x;
    out[2] = y;
    out[3] = z;
}

/** Normalizes in place; a zero or non-finite quaternion becomes identity and returns error. */
PhysStatus dq_normalize(double q[4]);
/** passive dcm_BN */
static inline void dq_to_dcm(const double q[4], double d[3][3])
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    d[0][0] = w * w + x * x - y * y - z * z;
    d[0][1] = 2.0 * (x * y + w * z);
    d[0][2] = 2.0 * (x * z - w * y);
    d[1][0] = 2.0 * (x * y - w * z);
    d[1][1] = w * w - x * x + y * y - z * z;
    d[1][2] = 2.0 * (y * z + w * x);
    d[2][0] = 2.0 * (x * z + w * y);
    d[2][1] = 2.0 * (y * z - w * x);
    d[2][2] = w * w - x * x - y * y + z * z;
}

/** dq/dt = 1/2 q (x) [0, omega]. */
static inline void dq_derivative(const double q[4], const double w[3], double qdot[4])
{
    double p[4] = {0.0, w[0], w[1], w[2]};
    dq_mul(q, p, qdot);
    for (int k = 0; k < 4; k++) {
        qdot[k] *= 0.5;
    }
}

/** Quaternion of a frame rotated by angle [rad] about a unit axis (q = [cos a/2, sin a/2 e]). */
void dq_from_axis_angle(const double axis_unit[3], double angle_rad, double q[4]);

/** Checks an inertia tensor [kg m^2]: finite, symmetric (1e-9 relative), diagonal > 0,
 *  positive definite, principal moments satisfy the triangle inequality. */
PhysStatus dyn_inertia_check(const double inertia[3][3]);

/** Body angular acceleration of the gyrostat above.
 *  inertia_b, inertia_b_inv: I_b and its inverse; h_w: rotor absolute axial momenta (body axes
 *  x,y,z); hdot_w: their rates (motor minus friction); tau_ext_B: external torque.
 *  (static inline: evaluated four times per RK4 step.) */
static inline void dyn_omega_dot(const double ib[3][3], const double ib_inv[3][3],
                                 const double w[3], const double h_w[3], const double hdot_w[3],
                                 const double tau_ext[3], double omega_dot[3])
{
    double k[3];
    dm3_mulv(ib, w, k);
    for (int i = 0; i < 3; i++) {
        k[i] += h_w[i];
    }
    double gyro[3];
    dv3_cross(w, k, gyro);
    double rhs[3];
    for (int i = 0; i < 3; i++) {
        rhs[i] = tau_ext[i] - hdot_w[i] - gyro[i];
    }
    dm3_mulv(ib_inv, rhs, omega_dot);
}

#endif
