/** @file estimator.h
 *  @brief On-board attitude determination: orbit + field + sun models, TRIAD
 *  initialization and a multiplicative EKF (attitude + gyro bias, 6 error states).
 *
 *  Use (one call per firmware cycle, time only from the input):
 *      EstParams p from the application's parameter table (app/adcs_app.c: adcs_app_derive;
 *      the module has no defaults of its own: one source, firmware/app/adcs_params.h);
 *      if (est_params_check(&p) != ADCS_OK) reject the set;
 *      EstState s; estimator_reset(&s, &p);
 *      each cycle: estimator_update(&s, &p, &in, &out);  use out.q_BO, out.omega_BO_B
 *      only while out.valid; on out.faults & EST_FAULT_DIVERGED fall back (DETUMBLE) and
 *      call estimator_reset() to re-initialize from TRIAD.
 *
 *  The filter estimates q_BN (body from inertial), not q_BO: the gyro measures omega_BN,
 *  so the propagation is pure gyro kinematics and the error-state Jacobian stays the
 *  classic one (Lefferts, Markley, Shuster 1982); the orbit model then enters only
 *  through the reference vectors and the output q_BO = q_NO (x) q_BN, so an orbit error
 *  never feeds back into the covariance propagation.
 *  Error state: dx = [dtheta_B (rad), dbias_B (rad/s)], q_true = q_est (x) [1, dtheta/2].
 */
#ifndef ESTIMATOR_H
#define ESTIMATOR_H

#include <stdbool.h>
#include <stdint.h>

#include "core/estimation/est_field.h"
#include "core/estimation/est_orbit.h"
#include "core/math/adcs_math.h"

/* EstInput.valid bits; numerically equal to ADCS_IN_MAG/GYRO/SUN of firmware/hal/adcs_io.h. */
#define EST_IN_MAG  (1u << 0)
#define EST_IN_GYRO (1u << 1)
#define EST_IN_SUN  (1u << 2)

/* EstOutput.faults / EstState.faults bits (latched until estimator_reset). */
#define EST_FAULT_DIVERGED   (1u << 0) /**< covariance or innovation runaway */
#define EST_FAULT_ORBIT      (1u << 1) /**< orbit elements invalid / propagation failed */
#define EST_FAULT_NUMERIC    (1u << 2) /**< non-finite state caught and rolled back */
#define EST_FAULT_TIME_GAP   (1u << 3) /**< time went backwards or jumped > dt_max */

#define EST_NX 6

typedef struct {
    EstOrbitParams orbit;
    EstFieldParams field;
    float sigma_mag_T;          /**< [T] magnetometer noise per axis, 1 sigma (after cal.) */
    float sigma_mag_model_T;    /**< [T] field model error per axis (truncation, crust) */
    float tau_mag_model_s;      /**< [s] correlation time of that error along the orbit */
    float sigma_sun_rad;        /**< [rad] sun sensor direction noise per axis */
    float sigma_gyro_arw;       /**< [rad/sqrt(s)] gyro angle random walk */
    float sigma_gyro_rrw;       /**< [rad/s^1.5] gyro bias (rate) random walk */
    float sigma_att0_rad;       /**< [rad] initial attitude sigma per axis (after TRIAD) */
    float sigma_bias0_rad_s;    /**< [rad/s] initial bias sigma per axis */
    float gate_chi2;            /**< [-] Mahalanobis^2 gate per vector measurement (3 dof) */
    float gate_warmup_s;        /**< [s] after an initialization the gate is not enforced */
    float mag_min_T;            /**< [T] |B| below which the magnetometer is not used */
    float dt_max_s;             /**< [s] longer gaps re-initialize the filter */
    float triad_min_sin;        /**< [-] TRIAD refuses near-parallel sun and field */
    float valid_sigma_att_rad;  /**< [rad] output valid while every attitude sigma is below */
    float diverge_sigma_att_rad; /**< [rad] an attitude sigma above this = divergence */
    uint16_t diverge_rejects;   /**< consecutive gated-out measurements = divergence */
} EstParams;

typedef struct {
    uint32_t cycles;           /**< estimator_update calls */
    uint32_t mag_used;         /**< magnetometer updates applied */
    uint32_t sun_used;         /**< sun updates applied */
    uint32_t mag_gated;        /**< magnetometer rejected by the innovation gate */
    uint32_t sun_gated;        /**< sun rejected by the innovation gate */
    uint32_t input_bad;        /**< non-finite or zero-norm inputs rejected */
    uint32_t gyro_missing;     /**< cycles propagated with the last good gyro sample */
    uint32_t time_bad;         /**< time stamp did not advance or jumped */
    uint32_t eclipse_cycles;   /**< cycles in the model's eclipse (mag-only) */
    uint32_t triad_fail;       /**< initialization attempts refused by TRIAD */
    uint32_t inits;            /**< (re-)initializations */
    uint16_t consec_rejects;   /**< current run of gated-out measurements */
} EstCounters;

typedef struct {
    EstOrbitState orbit;
    Quatf    q_BN;              /**< estimated attitude, body from inertial */
    Vec3f    bias_B;            /**< [rad/s] estimated gyro bias */
    float    P[EST_NX][EST_NX]; /**< error covariance [rad^2, rad^2/s, rad^2/s^2] */
    Vec3f    gyro_last_B;       /**< [rad/s] last good gyro sample */
    uint64_t t_prev_us;         /**< [us] time of the previous update */
    bool     primed;            /**< t_prev_us valid */
    bool     have_gyro;         /**< gyro_last_B valid */
    bool     initialized;       /**< attitude initialized (TRIAD or command) */
    float    t_since_init_s;    /**< [s] filter time since the last initialization */
    uint32_t faults;            /**< EST_FAULT_* latched */
    Vec3f    sun_N;             /**< cached sun direction (refreshed every minute) */
    int64_t  sun_t_j2000_us;    /**< [us] time of sun_N */
    bool     sun_ready;         /**< sun_N valid */
    /* Field model at two knots EST_FIELD_KNOT_US apart on the on-board clock, interpolated
     * linearly in between (see estimator.c). */
    uint64_t field_knot_t_us[2]; /**< [us] knot times (on-board clock) */
    Vec3f    field_knot_b_E[2]; /**< [T] model field at the knots, Earth-fixed axes */
    bool     field_ready;       /**< knots valid */
    EstCounters cnt;
} EstState;

typedef struct {
    uint64_t t_us;   /**< [us] sample time (on-board clock) */
    Vec3f    mag_B;  /**< [T] calibrated, filtered magnetometer (coils-off window) */
    Vec3f    gyro_B; /**< [rad/s] gyro, calibrated for scale, bias is estimated here */
    Vec3f    sun_B;  /**< [-] sun direction, any norm (0 or invalid bit in eclipse) */
    uint32_t valid;  /**< EST_IN_* bits */
} EstInput;

typedef struct {
    Quatf    q_BO;          /**< body from orbital */
    Mat3f    dcm_BO;        /**< v_B = dcm_BO v_O; the papers' A = dcm_BO^T */
    Vec3f    omega_BO_B;    /**< [rad/s] body rate relative to O (gyro - bias - dcm_BO w_ON) */
    Vec3f    omega_BN_B;    /**< [rad/s] inertial body rate (gyro - bias) */
    Vec3f    bias_B;        /**< [rad/s] estimated gyro bias */
    float    sigma[EST_NX]; /**< [rad, rad/s] sqrt of the covariance diagonal */
    Quatf    q_BN;          /**< body from inertial */
    Vec3f    b_O_T;         /**< [T] model field in O (for the control laws / checks) */
    Vec3f    b_N_T;         /**< [T] model field in N */
    Vec3f    sun_O;         /**< [-] model sun unit vector in O */
    Vec3f    omega_ON_O;    /**< [rad/s] orbital frame rate */
    float    u_rad;         /**< [rad] argument of latitude */
    bool     eclipse;       /**< model says umbra: magnetometer-only */
    bool     valid;         /**< attitude usable (initialized, converged, not diverged) */
    uint32_t faults;        /**< EST_FAULT_* */
    EstCounters cnt;
} EstOutput;

/** Defaults: 550 km polar circular orbit, IGRF-14 n<=4, realistic sensor noise. */
AdcsStatus est_params_check(const EstParams *p);
/** Clears the filter; the next cycle with sun and field initializes it by TRIAD. */
AdcsStatus estimator_reset(EstState *s, const EstParams *p);
/** Initializes the attitude from outside (ground command, test): P = sigma^2 I, bias kept. */
AdcsStatus estimator_set_attitude(EstState *s, const EstParams *p, Quatf q_BN, float sigma_att_rad);
/** One cycle: propagate with the gyro to in->t_us, update with magnetometer and sun
 *  (sequential scalar updates, gated), write every output field.  Returns ADCS_OK, or a
 *  status naming why the output is not valid (it is always written, valid = false). */
AdcsStatus estimator_update(EstState *s, const EstParams *p, const EstInput *in, EstOutput *out);

#endif
