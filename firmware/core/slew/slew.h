/** @file slew.h
 *  @brief Time-optimal reaction-wheel eigenaxis slew with nonzero initial wheel momentum
 *         (paper 001, Alekseev & Zlodyreva 1985), with a closed tracking loop.
 *
 *  Physics (body frame B = principal axes, wheels along them, I = diag with wheels locked):
 *    I w' + w x (I w + H) = -H',  motor (2.3): T_g H' + H = mu I_M U  per wheel.
 *  The slew turns the body by phi0 about the body-fixed Euler axis e (w = phi' e).
 *  The wheel momentum is the sum of the paper's three virtual groups:
 *    group I    H_I   = -(I e) phi'            (eigenaxis slew as if H0 = 0: I w + H_I = 0)
 *    groups II+III in the xi frame (xi2 = e, xi1 in the plane of e and H0, xi3 = xi1 x xi2):
 *               H_xi = (H0_xi1 cos phi, H0_xi2, H0_xi1 sin phi)        (2.12)
 *  i.e. H0 held fixed in inertial space while the body turns (momentum conservation).
 *  R = [gamma nu mu] (columns, body components of xi1 xi2 xi3); R^-1 = R^T.
 *  Voltages are the exact inverse of (2.3) on every segment: U = (T_g H' + H)/(mu I_M);
 *  the coast and the initial voltages are NOT zero (they hold H).  (2.3) holds for a body at
 *  rest; the motor torque really drives the rotor's absolute rate, so with rotor_coupling
 *  (default) H' is replaced by the motor torque H' + I_M w' (0.4 % in the example).
 *
 *  Sign notes where physics overrides the paper (tests/unit/fw/test_slew.c shows each):
 *  - (2.4) writes H_I = -mu I_M U_ms (1 - e^-t/Tg) with U = +U_ms, which contradicts (2.3);
 *    here the major-axis voltage is -sign((I e)_s) f U_ms, so that H_I = -(I e) phi'.
 *  - (2.11) as printed has the wrong signs; its solution (2.12) is the physical one, used here.
 *  - The paper's R^-1 is the inverse of the rounded R (up to 0.06 off R^T); R^T is used.
 *
 *  Group I profile (scalar phi(t), w_inf = mu I_M f U_ms / D, D = max_s |(I e)_s|):
 *    accel  [0, t1):   phi' = w_inf (1 - exp(-t/T_g))         (major wheel at f U_ms)
 *    coast  [t1, t2):  phi' = w_c (rate limit)                (only if reached)
 *    brake  [t2, T]:   MIRRORED (paper 2.5): phi' = w_inf (1 - exp(-(T - t)/T_g))
 *                      BANG (time-optimal for the first-order motor): major wheel at
 *                      -f U_ms until phi' = 0.
 *  If the summed voltages would exceed U_ms (1 - u_margin) (margin kept for feedback) the
 *  planner lowers the acceleration fraction f by bisection (then the coast rate), bounded:
 *  at most SLEW_PLAN_MAX_EVALS reference evaluations, once per slew.
 *
 *  Per cycle (slew_update): two reference evaluations (now, and one cycle ahead for the
 *  feedforward; each one expf and one sinf/cosf pair), the angle one cycle back for the
 *  mean-rate comparison (one expf), a quaternion product, no iteration.
 *
 *  How the firmware app (SLEW mode) calls this module:
 *    on entering SLEW:
 *      slew_plan_from_attitude(&p, q_BR_est, q_BR_target, wheel_speed, inertia_B, &plan);
 *      if (plan.status == ADCS_OK) slew_start(&st, &p, &plan, q_BR_est, t_us);
 *    every 10 Hz cycle:
 *      SlewInput in = {t_us, q_BR_est, omega_BR_B_est, wheel_speed, valid bits};
 *      slew_update(&st, &p, &in, &out);  -> out.wheel_voltage_V[3] (always within +-U_ms),
 *                                           out.done, out.status
 *  R is the frame the target is given in (N inertial preferred; O orbital is fine for a slew
 *  much faster than the orbit rate); q and omega must be relative to the same R.
 */
#ifndef SLEW_H
#define SLEW_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

/** Braking profile of group I. */
typedef enum {
    SLEW_BRAKE_MIRRORED = 0, /**< paper (2.5): mirror image of the acceleration */
    SLEW_BRAKE_BANG = 1      /**< voltage bang-bang: time-optimal for the first-order motor */
} SlewBrake;

typedef struct {
    float wheel_inertia;   /**< [kg*m^2] I_M, axial inertia of each wheel */
    float speed_gain;      /**< [rad/s/V] mu, no-load wheel speed per volt */
    float motor_tau_s;     /**< [s] T_g, motor-wheel time constant */
    float u_max_V;         /**< [V] U_ms, voltage limit per wheel */
    float rate_max;        /**< [rad/s] phi'_m, slew rate limit */
    float wheel_speed_max; /**< [rad/s] wheel speed limit (relative to the body) */
    float hdot_max;        /**< [N*m] wheel torque limit; 0 = not limited (the paper's model) */
    float u_margin;        /**< [-] fraction of U_ms kept free for feedback when planning */
    uint8_t brake;         /**< SlewBrake */
    uint8_t rotor_coupling; /**< 1: the motor torque drives the rotor's absolute rate,
                                 tau_m = H' + I_M w'_s (physics, the plant's gyrostat);
                                 0: (2.3) literally, T_g H' + H = mu I_M U (body at rest) */
    float cycle_dt_s;      /**< [s] control period (zero-order hold of the voltage) */
    float accel_min_s;     /**< [s] shortest acceleration segment t1 (0: the paper's optimum).
                                The voltage is held a whole cycle, so a t1 of one or two cycles
                                overshoots the rate limit: the planner lowers f until t1 >= this */
    float k_rate;          /**< [-] fraction of the body-rate error removed per cycle, (0, 1] */
    float k_att;           /**< [1/s] attitude-error to rate-command gain */
    uint8_t rate_mean;     /**< 1: SlewInput.omega_BR_B is the mean rate over the last cycle
                                (integrating gyro): compared with the reference's mean over
                                that cycle; 0: an instantaneous rate */
    float att_err_max;     /**< [rad] attitude error used by feedback is clamped to this */
    float done_att_rad;    /**< [rad] done when |attitude error| below this after T ... */
    float done_rate;       /**< [rad/s] ... and |rate error| below this */
} SlewParams;

/** SlewPlan.flags */
#define SLEW_PLAN_COAST        (1u << 0) /**< rate limit reached: there is a coast segment */
#define SLEW_PLAN_REDUCED_ACC  (1u << 1) /**< acceleration fraction f < 1 (voltage re-plan) */
#define SLEW_PLAN_REDUCED_RATE (1u << 2) /**< coast rate below rate_max (voltage re-plan) */
#define SLEW_PLAN_NO_H0_PLANE  (1u << 3) /**< H0 parallel to e (or 0): groups II/III are idle */

/** Upper bound of reference evaluations spent by one slew_plan() (Cortex-M4F: < 30 ms). */
#define SLEW_PLAN_SAMPLES_PER_SEG 32
#define SLEW_PLAN_BISECT_STEPS    14
#define SLEW_PLAN_RATE_STEPS      8
#define SLEW_PLAN_MAX_EVALS \
    (SLEW_PLAN_RATE_STEPS * (SLEW_PLAN_BISECT_STEPS + 2) * 3 * SLEW_PLAN_SAMPLES_PER_SEG)

typedef struct {
    AdcsStatus status;  /**< ADCS_OK, or why no feasible plan exists (then T = 0: hold) */
    uint32_t flags;     /**< SLEW_PLAN_* */
    /* geometry */
    float phi0;         /**< [rad] slew angle (> 0) */
    Vec3f e_B;          /**< [-] unit Euler axis (body) = xi2 = nu */
    Vec3f h0_B;         /**< [N*m*s] initial wheel momentum */
    Vec3f inertia_B;    /**< [kg*m^2] principal inertia (wheels locked) */
    Vec3f ie_B;         /**< [kg*m^2] I e */
    Vec3f beta_B;       /**< [-] control-torque direction cosines, I e / |I e| */
    int   major_axis;   /**< s of (2.2): the largest |beta_s| */
    float d_major;      /**< [kg*m^2] D = |(I e)_s| on the major axis */
    Mat3f r_xi;         /**< columns gamma, nu, mu: v_B = r_xi v_xi */
    Vec3f h0_xi;        /**< [N*m*s] H0 in the xi frame (H0_xi3 = 0) */
    /* group I profile */
    uint8_t brake;      /**< SlewBrake used */
    uint8_t rotor_coupling; /**< SlewParams.rotor_coupling used */
    float wheel_inertia; /**< [kg*m^2] I_M */
    float frac;         /**< [-] acceleration voltage fraction f of U_ms */
    float w_inf;        /**< [rad/s] asymptotic rate at f U_ms: mu I_M f U_ms / D */
    float w_c;          /**< [rad/s] peak (= coast) rate */
    float t1;           /**< [s] end of acceleration */
    float t2;           /**< [s] end of coast (start of braking) */
    float T;            /**< [s] end of slew */
    float phi_a;        /**< [rad] angle turned at t1 */
    /* cached constants and checks */
    float tau;          /**< [s] T_g */
    float mu_im;        /**< [N*m*s/V] mu I_M */
    float u_max_full;   /**< [V] U_ms */
    float u_lim_V;      /**< [V] the voltage the plan was held under, U_ms (1 - margin) */
    float u_peak_V;     /**< [V] largest sampled |U_s| of the plan */
    float speed_peak;   /**< [rad/s] largest sampled wheel speed */
    uint32_t evals;     /**< reference evaluations spent planning */
} SlewPlan;

/** Reference at one instant. Segment: 0 accel, 1 coast, 2 brake, 3 done (t >= T). */
typedef struct {
    float phi;          /**< [rad] */
    float phi_dot;      /**< [rad/s] */
    float phi_ddot;     /**< [rad/s^2] */
    Vec3f omega_B;      /**< [rad/s] phi_dot e */
    Vec3f h_B;          /**< [N*m*s] total wheel momentum (groups I+II+III incl. H0) */
    Vec3f hdot_B;       /**< [N*m] its rate */
    Vec3f h_grp_B[3];   /**< [N*m*s] groups I, II, III (II and III relative to H0) */
    Vec3f tau_motor_B;  /**< [N*m] motor torque on the rotors: H' (+ I_M w' with coupling) */
    Vec3f u_ff_V;       /**< [V] exact inverse of (2.3): (T_g tau_motor + H) / (mu I_M) */
    int   segment;
} SlewRef;

typedef struct {
    uint64_t t_us;        /**< [us] sample time (the only clock) */
    Quatf    q_BR;        /**< estimated attitude, body from the reference frame R */
    Vec3f    omega_BR_B;  /**< [rad/s] estimated body rate relative to R */
    Vec3f    wheel_speed; /**< [rad/s] wheel tachometers (relative to the body) */
    bool     att_valid;   /**< q_BR and omega_BR_B usable */
    bool     wheel_valid; /**< wheel_speed usable */
} SlewInput;

/** SlewState.faults / SlewOutput.faults bits (latched until slew_reset/slew_start). */
#define SLEW_FAULT_NONFINITE (1u << 0)
#define SLEW_FAULT_STALE     (1u << 1)
#define SLEW_FAULT_ATT_INV   (1u << 2)
#define SLEW_FAULT_WHEEL_INV (1u << 3)
#define SLEW_FAULT_SATURATED (1u << 4)

typedef struct {
    SlewPlan plan;
    Quatf    q_start_BR;   /**< attitude at slew start */
    uint64_t t0_us;        /**< [us] slew start time */
    uint64_t t_prev_us;    /**< [us] last accepted sample */
    bool     started;
    bool     done;
    uint32_t n_cycles;     /**< accepted samples since slew_start */
    float    u_prev_V[3];  /**< [V] last command (repeated on a stale sample) */
    uint32_t n_rejected;   /**< samples rejected (stale time, non-finite values) */
    uint32_t n_degraded;   /**< cycles run feedforward-only (invalid attitude or wheels) */
    uint32_t n_saturated;  /**< cycles with a voltage clamped to +-U_ms */
    uint32_t faults;       /**< SLEW_FAULT_* latched */
} SlewState;

typedef struct {
    float      wheel_voltage_V[3]; /**< [V] always written, always within +-U_ms */
    bool       done;               /**< t >= T and errors within done_att_rad / done_rate */
    bool       feedback;           /**< attitude/rate feedback was applied this cycle */
    AdcsStatus status;             /**< ADCS_OK, or the reason of a degraded cycle */
    float      t_s;                /**< [s] time since slew start */
    float      phi_ref;            /**< [rad] reference angle */
    Vec3f      att_err_B;          /**< [rad] small rotation of body relative to reference */
    Vec3f      rate_err_B;         /**< [rad/s] omega_est - omega_ref */
    uint32_t   faults;             /**< SLEW_FAULT_* latched */
} SlewOutput;

/** Defaults: the paper's example motor, plus the speed gain it omits (see slew.c). */
AdcsStatus slew_params_check(const SlewParams *p);

/** Plan a rest-to-rest slew by phi0 [rad] about e_B (normalized here; phi0 < 0 flips it),
 *  from wheel momentum h0_B, body inertia inertia_B.  Always writes *plan; plan->status
 *  says whether it is usable (on failure T = 0 and the reference holds H0). */
AdcsStatus slew_plan(const SlewParams *p, float phi0, Vec3f e_B, Vec3f h0_B, Vec3f inertia_B,
                     SlewPlan *plan);

/** Axis and angle from the current to the target attitude (both relative to R), then
 *  slew_plan() with H0 = I_M * wheel_speed. */
AdcsStatus slew_plan_from_attitude(const SlewParams *p, Quatf q_BR_now, Quatf q_BR_target,
                                   Vec3f wheel_speed, Vec3f inertia_B, SlewPlan *plan);

/** Reference at t [s] since slew start (t < 0: start state, t >= T: end state). */
void slew_reference(const SlewPlan *plan, float t, SlewRef *ref);

/** Reference attitude at t: q_start_BR (x) q(e, phi(t)). */
Quatf slew_reference_attitude(const SlewPlan *plan, Quatf q_start_BR, float t);

void       slew_reset(SlewState *s);
AdcsStatus slew_start(SlewState *s, const SlewParams *p, const SlewPlan *plan, Quatf q_start_BR,
                      uint64_t t0_us);
/** One control cycle: feedforward (zero-order-hold exact inverse of (2.3) from the measured
 *  wheel momentum to the reference momentum one cycle ahead) plus momentum-level PD
 *  feedback on the attitude and rate errors, clamped to +-U_ms.  Always writes *out. */
AdcsStatus slew_update(SlewState *s, const SlewParams *p, const SlewInput *in, SlewOutput *out);

#endif
