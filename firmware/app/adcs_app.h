/** @file adcs_app.h  @brief The ADCS application: one deterministic cycle from sensor
 *  sample to actuator commands.
 *
 *  Per cycle (adcs_app_cycle, pure: no HAL, no clock other than in->t_us):
 *   0. parameter swap at the boundary (a staged set validated by adcs_app_set_param)
 *   1. sensors: validate / calibrate / filter magnetometer and gyro; wheel and TCU checks;
 *      the magnetometer is used only when the coils have been off for mtq.settle_s, which
 *      starts a magnetic period (mtq.period_s): the magnetic laws run on that sample and
 *      their dipole is held, coils on for the window's cycles, then off until the next one
 *   2. attitude: the MEKF of firmware/core/estimation (q_BO, omega_BO_B, bias, validity);
 *      an external attitude (ADCS_IN_ATT_EXT: star tracker, or SIL truth) takes precedence
 *      when present and finite
 *   3. mode manager (firmware/app/adcs_modes.h)
 *   4. control law of the mode: SAFE off; DETUMBLE B-dot; STABILIZE law (7);
 *      SLEW: paper 001 eigenaxis slew (firmware/core/slew) planned on entry from the
 *      estimate to the slew.axis_x/y/z, slew.angle_deg target (frame R = O), coils off so the plan's momentum
 *      bookkeeping holds; POINT: law (6) on the wheels about the same target + magnetic
 *      unloading
 *   5. actuator commands (coil duty within the coils-off window, wheel voltage by the exact
 *      inverse of the motor model), outputs and telemetry counters
 *  Same inputs in the same order -> same outputs, bit for bit.
 */
#ifndef ADCS_APP_H
#define ADCS_APP_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/adcs_io.h"
#include "app/adcs_modes.h"
#include "app/adcs_params.h"
#include "app/adcs_tcu.h"
#include "core/control/actuators.h"
#include "core/control/bdot.h"
#include "core/control/htrack.h"
#include "core/control/magctrl.h"
#include "core/control/unload.h"
#include "core/estimation/estimator.h"
#include "core/sensors/sensors.h"
#include "core/slew/slew.h"
#include "hal/adcs_hal.h"

/* AdcsCycleOutput.faults bits */
#define ADCS_FAULT_MAG_LOST    (1u << 0)
#define ADCS_FAULT_GYRO_LOST   (1u << 1)
#define ADCS_FAULT_WHEELS_LOST (1u << 2)
#define ADCS_FAULT_ACTUATOR    (1u << 3) /**< latched: coil current mismatch; cleared by ground */
#define ADCS_FAULT_EST         (1u << 4) /**< estimator diverged or not valid */
#define ADCS_FAULT_TIME        (1u << 5) /**< this cycle's time stamp did not advance */
#define ADCS_FAULT_LAW         (1u << 6) /**< the control law refused (|B| ~ 0, bad input) */
#define ADCS_FAULT_PARAMS      (1u << 7) /**< the boot set was refused: flying the defaults, held in
                                              SAFE (see adcs_app_init); cleared by a valid set */
#define ADCS_FAULT_TCU         (1u << 8) /**< TCU link not healthy: the all-off command went out
                                              (only when the HAL runs the TCU port) */
#define ADCS_FAULT_WHEEL_RESP  (1u << 9)  /**< a wheel does not follow its command (wheel.fault_*) */
#define ADCS_FAULT_MAG_NORM    (1u << 10) /**< |B| off the on-board field model (mag.norm_*) */
#define ADCS_FAULT_TCU_LOST    (1u << 11) /**< no TCU telemetry in the sample for tcu.loss_s */

typedef struct {
    uint32_t cycles;
    uint32_t time_stale;      /**< cycles refused: t_us did not advance */
    uint32_t param_swaps;     /**< staged sets swapped in */
    uint32_t param_rejects;   /**< set-by-name refused */
    uint32_t cmd_rejects;     /**< mode commands refused (also in the event ring) */
    uint32_t law_errors;      /**< control law returned an error */
    uint32_t wheel_bad;       /**< wheel samples rejected */
    uint32_t att_ext_used;    /**< cycles on the external attitude */
    uint32_t est_valid;       /**< cycles with a valid MEKF estimate */
    uint32_t slew_done;
    uint32_t mag_polluted;    /**< magnetometer samples not used: coils on or not settled */
} AdcsAppCounters;

/** Module parameters derived from one AdcsParams set. */
typedef struct {
    MagProcParams    magP;
    GyroProcParams   gyroP;
    CoilWindowParams winP;
    BdotParams       bdotP;
    MagCtrlParams    mcP;
    IdealLawParams   ilP;
    UnloadParams     ulP;
    HtrackParams     htP;
    CoilDrvParams    coilP;
    WheelDrvParams   wheelP;
    AdcsModeParams   modeP;
    EstParams        estP;
    SlewParams       slewP;
    Vec3f            inertia_B; /**< [kg*m^2] principal moments (the slew planner's model) */
    Quatf            q_TO;     /**< POINT/SLEW target: body-to-be from orbital */
} AdcsDerived;

/** Build the module parameters from a set (no validation). */
void adcs_app_derive(const AdcsParams *p, AdcsDerived *d);

typedef struct {
    AdcsParams active;        /**< in use this cycle */
    AdcsParams staged;        /**< validated, waiting for the next cycle boundary */
    bool       staged_ready;
    AdcsParamError last_param_error;
    AdcsParamError boot_param_error; /**< why the set given to adcs_app_init was refused
                                          (code ADCS_OK: it was accepted) */
    bool       params_hold;   /**< boot set refused: no autonomous transition (nor stored
                                   command) until a valid set is swapped in or the ground
                                   commands a mode other than SAFE */

    AdcsDerived d;            /**< module parameters derived from `active` */

    /* module states */
    MagProcState  mag;
    GyroProcState gyro;
    BdotState     bdot;
    MagCtrlState  mc;
    UnloadState   ul;
    ActuatorState act;
    AdcsModeState modes;
    EstState      est;
    EstOutput     estOut;
    SlewState     slew;
    SlewOutput    slewOut;
    bool          slew_failed;  /**< planner refused the commanded slew (reported next cycle) */

    /* health */
    uint64_t t_prev_us;
    bool     have_time;
    uint64_t t_boot_us;
    uint64_t t_mag_ok_us, t_gyro_ok_us, t_wheel_ok_us;
    bool     mag_seen, gyro_seen, wheel_seen;
    bool     act_fault;
    bool     mismatch_active;
    uint64_t t_mismatch_us;
    Vec3f    i_cmd_prev;       /**< [A] coil currents commanded last cycle */
    bool     torqued;          /**< our actuators torqued the body within the last magnetic
                                    period (the gyro's frozen check counts only then) */
    bool     torque_seen;
    uint64_t t_torque_us;      /**< last cycle with coils driven or a wheel voltage */
    bool     coils_were_on;
    /* magnetic period (coils-off window): see firmware/core/sensors/sensors.h */
    uint32_t mtq_phase;        /**< firmware cycles since the period's clean sample */
    uint64_t t_coils_off_us;   /**< [us] when the coils last switched off */
    bool     coils_ever_on;
    bool     mag_fresh;        /**< this cycle's magnetometer sample was clean and accepted */
    Vec3f    m_hold_B;         /**< [A*m^2] the period's dipole (law output), held over its cycles */
    /* FDIR (adcs_app.c: wheel_check, mag_norm_check, tcu_check) */
    bool     wchk_active;      /**< a wheel response window is running */
    uint64_t wchk_t0_us;       /**< [us] its start */
    uint64_t wchk_t_prev_us;   /**< [us] the model's time */
    Vec3f    wchk_model;       /**< [rad/s] model wheel speed, from the window's first reading */
    Vec3f    wchk_change;      /**< [rad/s] sum of the model's |speed change| over the window */
    bool     wheel_fault;      /**< last window failed (cleared by a good one / ground) */
    bool     mnorm_bad;        /**< magnetometer norm residual out of tolerance (debounced) */
    bool     mnorm_run;        /**< the residual's state differs from mnorm_bad since t_mnorm_us */
    uint64_t t_mnorm_us;
    bool     tcu_seen;         /**< ADCS_IN_TCU was present once */
    uint64_t t_tcu_ok_us;      /**< [us] last sample with ADCS_IN_TCU */
    uint8_t  cmd_mode;         /**< pending ground mode command, ADCS_MODE_NONE if none */
    uint8_t  tt_tries;         /**< time-tagged command attempts made (mode.tt_*) */
    bool     tt_done;          /**< time-tagged command accepted or given up */
    uint64_t tt_next_us;       /**< [us] next attempt */
    uint32_t faults;           /**< ADCS_FAULT_* of the last cycle */

    CoilCommand  coil;         /**< last commands (what the HAL writes) */
    WheelCommand wheel;
    Vec3f        m_law_B;      /**< [A*m^2] dipole from the law, before window compensation */
    Vec3f        torque_wheel_B; /**< [N*m] law (6) torque (POINT/SLEW) */
    HtrackState  ht;             /**< wheel momentum the POINT loop integrates and tracks */
    AdcsAppCounters cnt;

    /* the TCU port: run by adcs_app_step_hal when the HAL has can_send and can_recv */
    AdcsTcu      tcu;
} AdcsApp;

/** Full check of a set: the table (adcs_params_validate) and every module's own parameter
 *  check on the derived values; *err names the offending parameter. */
AdcsStatus adcs_app_validate_params(const AdcsParams *params, AdcsParamError *err);
/** Validates `params` and starts in SAFE.  An invalid set (or NULL) is refused and the
 *  status returned: the defaults are used instead, ADCS_FAULT_PARAMS is raised, the reason
 *  is kept (boot_param_error, last_param_error, adcs_app_refused_param) and the app holds
 *  in SAFE -- no autonomous transition, no stored command -- until a valid set is swapped
 *  in (adcs_app_load_params / adcs_app_set_param; clears ADCS_FAULT_PARAMS) or the ground
 *  commands a mode other than SAFE (the defaults then fly; the fault bit stays). */
AdcsStatus adcs_app_init(AdcsApp *app, const AdcsParams *params);
/** The refused boot set's parameter as its table index (adcs_params_info), for the BOOT
 *  telemetry: -1 when the boot set was accepted, -2 when it was refused without naming a
 *  table parameter (no set given). */
int adcs_app_refused_param(const AdcsApp *app);
/** One cycle (pure).  Always writes every field of *out. */
void adcs_app_cycle(AdcsApp *app, const AdcsSensorInput *in, AdcsCycleOutput *out);
/** One cycle through the HAL: read sensors, [TCU input: drain CAN, its telemetry into the
 *  sample], adcs_app_cycle, [TCU output: the commands as frames, ADCS_FAULT_TCU while the
 *  link is not healthy], write coils, wheels and the output, kick the watchdog.  The TCU
 *  steps (app->tcu, adcs_tcu.h) run when the HAL has both can_send and can_recv; the CAN
 *  frames are drained even when reading the sensors failed (the cycle then runs with the
 *  sensor bits clear, the TCU's own telemetry still judged by the link).  Returns the
 *  first HAL error. */
AdcsStatus adcs_app_step_hal(AdcsApp *app, const AdcsHal *hal);

/** Ground / scenario: set one parameter by name.  The change is applied to a copy of the
 *  (staged or active) set, validated whole, and staged for the next cycle boundary; on
 *  failure nothing changes and *err names the offending parameter. */
AdcsStatus adcs_app_set_param(AdcsApp *app, const char *name, float value, AdcsParamError *err);
/** Ground: stage a complete set (validated whole). */
AdcsStatus adcs_app_load_params(AdcsApp *app, const AdcsParams *params, AdcsParamError *err);
/** Ground: set n parameters by name as one command, all or nothing (e.g. an orbit's elements,
 *  whose cross-checks hold only together).  Each value is range-checked, then the whole set;
 *  a refusal changes nothing, counts one cnt.param_rejects and names the offending parameter
 *  in *err; an accepted command is staged and swapped in at the next cycle boundary. */
AdcsStatus adcs_app_set_params(AdcsApp *app, const char *const names[], const float values[],
                               int n, AdcsParamError *err);
/** Ground: request a mode (AdcsMode); evaluated next cycle, refused if its preconditions fail. */
void adcs_app_command_mode(AdcsApp *app, uint8_t mode);
/** Ground: clear the latched actuator fault. */
void adcs_app_clear_faults(AdcsApp *app);

/** Housekeeping telemetry: ADCS_HEALTH_N counters in a fixed layout (slot names from
 *  adcs_app_health_name; values saturate at INT32_MAX).  The mode-event ring is read with
 *  adcs_modes_event(&app->modes, k, &ev). */
#define ADCS_HEALTH_N 22
void        adcs_app_health(const AdcsApp *app, int32_t out[ADCS_HEALTH_N]);
const char *adcs_app_health_name(int slot); /**< NULL outside 0..ADCS_HEALTH_N-1 */

#endif
