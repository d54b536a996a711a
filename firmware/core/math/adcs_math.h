/** @file adcs_math.h
 *  @brief Float 3-vectors, 3x3 matrices, quaternions and the papers' y-z-x Euler angles.
 *
 *  Conventions (pinned by tests/unit/fw/test_math.c):
 *  - Quaternions are scalar-first q = [w x y z] with the Hamilton product.
 *    q_BO is the attitude of frame B relative to frame O.
 *  - DCMs are passive: dcm_BO maps O-frame components to B-frame components,
 *    v_B = dcm_BO * v_O.  dcm_BO(q_BO) = (w^2 - |q_v|^2) I + 2 q_v q_v^T - 2 w [q_v x].
 *    Composition: dcm_CA = dcm_CB dcm_BA, and q_CA = q_BA (x) q_CB.
 *    Kinematics: d/dt q_BO = 1/2 q_BO (x) [0, omega_BO_B].
 *  - The paper's A is dcm_OB (v_O = A v_B).
 *  - Euler angles of the papers, sequence y-z-x: alpha about y, then beta about the new z,
 *    then gamma about the new x: dcm_BO = R1(gamma) R3(beta) R2(alpha).
 *  All functions are pure; those that can fail return AdcsStatus and leave a safe output.
 */
#ifndef ADCS_MATH_H
#define ADCS_MATH_H

#include <stdbool.h>
#include "core/math/adcs_status.h"

typedef struct { float v[3]; } Vec3f;
typedef struct { float m[3][3]; } Mat3f;   /**< row-major, m[row][col] */
typedef struct { float q[4]; } Quatf;      /**< [w x y z] */
typedef struct { float alpha, beta, gamma; } EulerYzxf; /**< [rad] about y, z, x */

#define ADCS_PI_F 3.14159265358979323846f
/** Norm below which a vector is treated as zero (no direction). */
#define ADCS_NORM_EPS_F 1.0e-30f

static inline float adcs_sqrtf(float x) { return __builtin_sqrtf(x); }
static inline float adcs_fabsf(float x) { return __builtin_fabsf(x); }
bool  adcs_isfinitef(float x);
float adcs_clampf(float x, float lo, float hi);

/* 3-vectors */
Vec3f v3_make(float x, float y, float z);
Vec3f v3_zero(void);
Vec3f v3_add(Vec3f a, Vec3f b);
Vec3f v3_sub(Vec3f a, Vec3f b);
Vec3f v3_scale(Vec3f a, float s);
float v3_dot(Vec3f a, Vec3f b);
Vec3f v3_cross(Vec3f a, Vec3f b);
float v3_norm(Vec3f a);
bool  v3_is_finite(Vec3f a);
/** out = a/|a|; on zero or non-finite input out = 0 and an error is returned. */
AdcsStatus v3_normalize(Vec3f a, Vec3f *out);

/* 3x3 matrices */
Mat3f m3_identity(void);
Mat3f m3_mul(Mat3f a, Mat3f b);
Vec3f m3_mulv(Mat3f a, Vec3f v);
Vec3f m3_tmulv(Mat3f a, Vec3f v);  /**< a^T v */
Mat3f m3_transpose(Mat3f a);
Mat3f m3_add(Mat3f a, Mat3f b);
Mat3f m3_scale(Mat3f a, float s);
Mat3f m3_skew(Vec3f v);            /**< [v x]: skew(v) w = v x w */
Vec3f m3_vee(Mat3f a);             /**< inverse of skew on the antisymmetric part */
float m3_det(Mat3f a);
bool  m3_is_finite(Mat3f a);
AdcsStatus m3_inverse(Mat3f a, Mat3f *out);

/* Quaternions */
Quatf q_identity(void);
Quatf q_mul(Quatf a, Quatf b);     /**< Hamilton product a (x) b */
Quatf q_conj(Quatf a);
AdcsStatus q_normalize(Quatf a, Quatf *out);  /**< out = identity on failure */
/** Quaternion for a rotation of the frame by angle [rad] about a unit axis. */
Quatf q_from_axis_angle(Vec3f axis_unit, float angle);
/** Principal rotation angle [rad] in [0, pi] of a unit quaternion. */
float q_angle(Quatf q);
Mat3f q_to_dcm(Quatf q);           /**< dcm_BO from q_BO */
AdcsStatus q_from_dcm(Mat3f dcm, Quatf *out);  /**< Shepperd; w >= 0 */
/** d/dt q = 1/2 q (x) [0, omega]. */
Quatf q_derivative(Quatf q, Vec3f omega);

/* Euler angles, y-z-x (the papers' alpha, beta, gamma) */
Mat3f euler_yzx_to_dcm(EulerYzxf e);           /**< dcm_BO */
AdcsStatus dcm_to_euler_yzx(Mat3f dcm_BO, EulerYzxf *out);
/** Kinematics (5) of the papers: Euler rates from body rates relative to the reference
 *  frame.  Returns ADCS_E_SINGULAR near cos(beta) = 0 (rates then set to 0). */
AdcsStatus euler_yzx_rates(EulerYzxf e, Vec3f omega, EulerYzxf *rates);

#endif
