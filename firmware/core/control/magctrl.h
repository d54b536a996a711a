/** @file magctrl.h
 *  @brief Three-axis attitude laws of paper 000: the magnetic law (7) and the ideal
 *  torque law (6) (for the reaction wheels).
 *
 *  Frames.  A = dcm_OB (v_O = A v_B), the transpose of the estimator's dcm_BO.  With
 *  S = (a32 - a23, a13 - a31, a21 - a12) a body rotated by a small angle theta (body
 *  axes) from the orbital frame has A = I + [theta x] and S = +2 theta: the stabilizing
 *  sign (paper's eq. (9) flips it; physics wins, tests/unit/fw/test_magctrl.c proves it).
 *
 *  Law (7):  L = [k_S (S x B) + k_w (omega_rel x B)] / |B|^2   (B = b_B, body axes)
 *  gives the torque L x B = -k_S S_perp - k_w omega_perp (the parts normal to B).
 *  The dipole is scaled as a vector so max |L_i| <= L_max (direction kept); if
 *  |B|^2 <= MAGCTRL_B2_MIN the division is not done: zero dipole, ADCS_E_ZERO.
 *
 *  Law (6), written with explicit frames (ω = absolute body rate, body axes):
 *     M_c = omega x (J omega) + J dcm_BO domega0_O - J [omega_rel x] dcm_BO omega0_O
 *           - k_S S - k_w omega_rel
 *  which makes J d(omega_rel)/dt = -k_S S - k_w omega_rel exactly.  In the paper the
 *  matrix multiplying omega0 must map orbital components into body axes (dcm_BO = A^T),
 *  and its "+ J W A omega0" carries W = -[omega_rel x] (sign checked numerically in the test).
 */
#ifndef ADCS_MAGCTRL_H
#define ADCS_MAGCTRL_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

/** [T^2] smallest |B|^2 the law divides by (~(0.3 uT)^2, far below any orbit's field). */
#define MAGCTRL_B2_MIN 1.0e-13f

typedef struct {
    float k_s;   /**< [N*m] attitude gain (paper: 0.004) */
    float k_w;   /**< [N*m*s] rate gain (paper: 0.01) */
    float m_max; /**< [A*m^2] per-axis dipole limit (paper: 7) */
    unsigned axes; /**< coils fitted, bit i = body axis i (7: all; paper 000's stand: 1, x only):
                        an axis not fitted gets 0 before the limit, so the others keep their
                        values rather than being scaled by a dipole no coil makes */
} MagCtrlParams;

typedef struct {
    Vec3f    m_B;       /**< [A*m^2] last commanded dipole */
    Vec3f    S;         /**< [-] last attitude error vector */
    uint32_t nSat;      /**< saturated cycles */
    uint32_t nSmallB;   /**< cycles refused for |B| too small */
} MagCtrlState;

/** S = (a32 - a23, a13 - a31, a21 - a12) of A = dcm_BO^T. */
Vec3f magctrl_s_vector(Mat3f dcm_BO);

AdcsStatus magctrl_params_check(const MagCtrlParams *p);
void       magctrl_reset(MagCtrlState *s);
/** Law (7).  Always writes m_B (zero on any error). */
AdcsStatus magctrl_update(MagCtrlState *s, const MagCtrlParams *p, Mat3f dcm_BO, Vec3f omega_BO_B,
                          Vec3f b_B, Vec3f *m_B, bool *saturated);

typedef struct {
    Mat3f J_B;     /**< [kg*m^2] inertia tensor, body axes */
    float k_s;     /**< [N*m] */
    float k_w;     /**< [N*m*s] */
    float m_max;   /**< [N*m] per-axis torque limit (vector scaled, direction kept) */
} IdealLawParams;

AdcsStatus ideal_law_params_check(const IdealLawParams *p);
/** Law (6).  omega0_O / domega0_O: orbital frame's inertial rate and its derivative in O
 *  axes (circular orbit in the papers' frame: (0, 0, -omega_orb) and 0).  Writes the
 *  torque on the body; zero and an error on non-finite input. */
AdcsStatus ideal_law_torque(const IdealLawParams *p, Mat3f dcm_BO, Vec3f omega_BO_B, Vec3f omega0_O,
                            Vec3f domega0_O, Vec3f *torque_B, bool *saturated);

#endif
