/** @file fw_ground.h  @brief Ground segment of a host run (adcs_sil1 --command-mode,
 *  --command-params, --plan, --fw-stats): ground mode commands and parameter-set commands
 *  (adcs_app_set_params: validated, all or nothing, refusals counted) at given times, the
 *  slew plan the firmware made as JSON, and the firmware's own accounting of the run as JSON.
 *
 *  It runs inside fwb_cycle around each firmware cycle (fwb_set_ground), so it sees the
 *  cycle's input time and the app state; the lockstep, the plant and the outputs of the run
 *  are the SIL's.  Without a ground segment nothing here runs.
 */
#ifndef FW_GROUND_H
#define FW_GROUND_H

#include <stddef.h>
#include <stdint.h>

#include "app/adcs_app.h"

#define FW_GROUND_MAX_CMDS   8
#define FW_GROUND_MAX_EVENTS 64
#define FW_GROUND_MAX_PCMDS  8
#define FW_GROUND_MAX_PSET   16  /**< parameters in one set command */
#define FW_GROUND_NAME_MAX   48

typedef struct {
    uint64_t t_us;  /**< [us] first cycle with input time >= t_us sends it */
    uint8_t  mode;  /**< AdcsMode */
    uint8_t  tries; /**< sent so far (a refused command is sent once more, next cycle) */
} FwGroundCmd;

/** One parameter-set command: n (name, value) pairs sent together at t_us. */
typedef struct {
    uint64_t t_us;
    int      n;
    char     name[FW_GROUND_MAX_PSET][FW_GROUND_NAME_MAX];
    float    value[FW_GROUND_MAX_PSET];
    int      sent;
    int      status;  /**< AdcsStatus of the firmware's answer (after sent) */
    char     refused[FW_GROUND_NAME_MAX]; /**< the parameter the firmware named, if refused */
} FwGroundParamCmd;

typedef struct {
    double  t_s;
    uint8_t from, to, reason;
    uint32_t faults;
} FwGroundEvent;

typedef struct FwGround {
    FwGroundCmd cmd[FW_GROUND_MAX_CMDS];
    int         n_cmd;
    FwGroundParamCmd pcmd[FW_GROUND_MAX_PCMDS];
    int         n_pcmd;
    const char *plan_path;   /**< slew plan JSON, written on the first cycle in SLEW with a
                                  plan; NULL = none */
    int         plan_written;
    int         plan_failed; /**< the plan file could not be written */
    /* accounting, over every cycle run */
    uint64_t cycles;
    uint64_t mode_cycles[ADCS_MODE_COUNT]; /**< cycles whose output mode is AdcsMode i */
    uint64_t saturated_cycles;      /**< STABILIZE cycles with the law's dipole at the
                                         coil limit on an axis (>= 0.999 coil.m_max) */
    int           n_events;         /**< mode changes (all counted; the first ones kept) */
    FwGroundEvent ev[FW_GROUND_MAX_EVENTS];
} FwGround;

void fw_ground_init(FwGround *g);
/** Adds "T:MODE" (T [s] >= 0; MODE a number 0..4 or SAFE, DETUMBLE, STABILIZE, SLEW,
 *  POINT).  0, or -1 with the reason in err. */
int  fw_ground_add_command(FwGround *g, const char *spec, char *err, size_t errlen);
/** Adds "T:NAME=VALUE[,NAME=VALUE...]" (T [s] >= 0; names as adcs_params.h, values decimal;
 *  the firmware checks them when the command is sent).  0, or -1 with the reason in err. */
int  fw_ground_add_params(FwGround *g, const char *spec, char *err, size_t errlen);
/** Before the cycle: the commands that are due. */
void fw_ground_before(FwGround *g, AdcsApp *app, const AdcsSensorInput *in);
/** After the cycle: accounting, events, the plan when it exists. */
void fw_ground_after(FwGround *g, const AdcsApp *app, const AdcsSensorInput *in,
                     uint8_t mode_before, const AdcsCycleOutput *out);
/** Writes the accounting as JSON (cycles, mode_cycles, stabilize_cycles, saturated_cycles,
 *  the app's law_errors, att_ext_used, slew_done, cmd_rejects, the final mode, plan_written,
 *  mode_events, param_swaps, param_rejects, each parameter command's answer and the active
 *  orbit.* parameters at the end).  0, or -1 with the reason in err. */
int  fw_ground_write_stats(const FwGround *g, const AdcsApp *app, const char *path, char *err,
                           size_t errlen);

#endif
