/** @file adcs_modes.h  @brief Mode manager: SAFE -> DETUMBLE -> STABILIZE, SLEW -> POINT,
 *  with rate thresholds + hysteresis + dwell time, ground commands, fault fallbacks and an
 *  event ring buffer of every transition (and refused command) with its reason.
 *
 *  Autonomous rules (when auto = 1; faults apply always):
 *   SAFE      -> DETUMBLE   after safe_hold_s in SAFE with the magnetometer healthy
 *   DETUMBLE  -> STABILIZE  |omega| < rate_low for dwell_s, gyro healthy, attitude valid
 *   STABILIZE -> DETUMBLE   |omega| > rate_high for dwell_s
 *   POINT     -> DETUMBLE   |omega| > rate_high for dwell_s
 *   SLEW      -> POINT      when the slew reports done
 *  Fallbacks (always):
 *   actuator fault, or TCU lost (modes that drive actuators) -> SAFE
 *   magnetometer lost (any active mode)      -> SAFE (nothing works without B)
 *   gyro lost in STABILIZE/SLEW/POINT        -> DETUMBLE (B-dot needs only the field)
 *   magnetometer norm off the field model in STABILIZE/SLEW/POINT -> DETUMBLE (B-dot only
 *                                            uses dB/dt, which a slowly growing bias leaves alone)
 *   attitude invalid > est_loss_s, or estimator diverged, in STABILIZE/SLEW/POINT -> DETUMBLE
 *   wheel fault (no response to its command) or wheels lost in SLEW/POINT
 *                                            -> STABILIZE if attitude valid, else DETUMBLE
 *  A precondition of a mode is the absence of its fallbacks' faults (so SAFE stays SAFE while
 *  the TCU is lost, DETUMBLE does not go on to STABILIZE while the norm check fails).
 *  Ground commands: any mode; refused (and logged) when its preconditions do not hold.
 */
#ifndef ADCS_MODES_H
#define ADCS_MODES_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/adcs_io.h"

typedef enum {
    ADCS_REASON_NONE = 0,
    ADCS_REASON_BOOT = 1,          /**< initial SAFE */
    ADCS_REASON_GROUND_CMD = 2,    /**< commanded transition accepted */
    ADCS_REASON_CMD_REFUSED = 3,   /**< commanded transition refused (mode unchanged) */
    ADCS_REASON_SAFE_HOLD_DONE = 4,
    ADCS_REASON_RATE_LOW = 5,      /**< detumbled */
    ADCS_REASON_RATE_HIGH = 6,     /**< lost capture: rate above the upper threshold */
    ADCS_REASON_MAG_LOST = 7,
    ADCS_REASON_GYRO_LOST = 8,
    ADCS_REASON_EST_INVALID = 9,   /**< attitude invalid too long / estimator diverged */
    ADCS_REASON_ACT_FAULT = 10,
    ADCS_REASON_WHEELS_LOST = 11,
    ADCS_REASON_SLEW_DONE = 12,
    ADCS_REASON_SLEW_FAILED = 13,  /**< planner refused: hold with wheels */
    ADCS_REASON_PARAMS = 14,       /**< new parameter set swapped in (not a transition) */
    ADCS_REASON_MAG_NORM = 15,     /**< magnetometer norm off the on-board field model */
    ADCS_REASON_WHEEL_FAULT = 16,  /**< a wheel does not follow its command (tachometer stuck
                                        or dead, motor not responding) */
    ADCS_REASON_TCU_LOST = 17      /**< no TCU telemetry for tcu.loss_s (silent or rebooting unit) */
} AdcsModeReason;

#define ADCS_MODE_EVENTS 16 /**< ring size (fixed) */
#define ADCS_MODE_NONE 0xFFu /**< AdcsModeInputs.cmd_mode: no command this cycle */

typedef struct {
    uint64_t t_us;
    uint8_t  from, to;    /**< AdcsMode (equal for non-transition events) */
    uint8_t  reason;      /**< AdcsModeReason */
    uint8_t  spare;
} AdcsModeEvent;

typedef struct {
    float rate_low;     /**< [rad/s] */
    float rate_high;    /**< [rad/s] */
    float dwell_s;
    float safe_hold_s;
    float est_loss_s;
    bool  autonomous;
} AdcsModeParams;

typedef struct {
    uint64_t t_us;
    float    rate;        /**< [rad/s] |omega| from the gyro (or < 0 if unknown) */
    bool     mag_ok, gyro_ok, wheels_ok, att_valid, est_diverged, act_fault, slew_done, slew_failed;
    uint8_t  cmd_mode;    /**< AdcsMode requested by ground, or ADCS_MODE_NONE */
    bool     mag_norm_bad; /**< magnetometer norm check failed (FDIR; false = healthy) */
    bool     wheel_fault;  /**< wheel response check failed */
    bool     tcu_lost;     /**< TCU telemetry lost */
} AdcsModeInputs;

typedef struct {
    uint8_t  mode;            /**< AdcsMode */
    uint64_t t_enter_us;      /**< [us] time the mode was entered */
    uint64_t t_cond_us;       /**< [us] start of the current rate condition (dwell) */
    bool     cond_active;
    uint64_t t_att_bad_us;    /**< [us] start of the attitude-invalid run */
    bool     att_bad_active;
    bool     primed;          /**< t_enter_us set from a real time stamp */
    bool     entered;         /**< set for the one cycle a mode was (re)entered */
    AdcsModeEvent ring[ADCS_MODE_EVENTS];
    uint32_t n_events;        /**< total ever logged; ring index = n_events % size */
    uint8_t  last_reason;
} AdcsModeState;

/** AdcsModeSpec.rule: how a mode leaves by itself (the rules at the top, SAFE..SLEW). */
typedef enum {
    ADCS_MODE_RULE_NONE = 0,
    ADCS_MODE_RULE_SAFE_HOLD = 1, /**< after safe_hold_s in the mode, if next's preconditions
                                       hold (auto) */
    ADCS_MODE_RULE_RATE_LOW = 2,  /**< gyro healthy and 0 <= |omega| < rate_low for dwell_s,
                                       if next's preconditions hold (auto) */
    ADCS_MODE_RULE_RATE_HIGH = 3, /**< |omega| > rate_high for dwell_s (auto) */
    ADCS_MODE_RULE_SLEW_END = 4   /**< the slew reports done or failed (not gated by auto:
                                       it ends a commanded manoeuvre) */
} AdcsModeRule;

/** One row per AdcsMode: what it needs (preconditions; losing one is a fallback), which
 *  actuators it drives, and its own way out. */
typedef struct {
    bool needs_mag, needs_gyro, needs_att, needs_wheels;
    bool coils, wheels;
    uint8_t rule;  /**< AdcsModeRule */
    uint8_t next;  /**< AdcsMode the rule leads to */
} AdcsModeSpec;

/** The row of mode (for an unknown mode SAFE's needs and actuators, and no rule). */
const AdcsModeSpec *adcs_mode_spec(uint8_t mode);

void adcs_modes_reset(AdcsModeState *s);
/** One cycle; returns the mode to run this cycle. */
uint8_t adcs_modes_update(AdcsModeState *s, const AdcsModeParams *p, const AdcsModeInputs *in);
/** Log a non-transition event (e.g. parameter swap). */
void adcs_modes_log(AdcsModeState *s, uint64_t t_us, uint8_t reason);
/** k-th most recent event (0 = newest); false if fewer were logged. */
bool adcs_modes_event(const AdcsModeState *s, uint32_t k, AdcsModeEvent *ev);
const char *adcs_mode_name(uint8_t mode);
const char *adcs_mode_reason_name(uint8_t reason);

#endif
