/** @file sil_args.h  @brief Command line shared by adcs_plant and adcs_sil1. */
#ifndef SIL_ARGS_H
#define SIL_ARGS_H

#include "sil/sil_lockstep.h"
#include "sil/sil_plant_backend.h"
#include "sil/sil_plant_run.h"

#define SIL_MAX_GROUND_CMDS 8

typedef struct {
    const char *scenario_path;
    const char *lcm_url;
    int         tlm_every;
    int         check;      /**< --check: validate the scenario, run nothing */
    int         helpers;    /**< single process: knot and writer helper processes (1) */
    /* single process, ground segment (sim/ground/fw_ground.h): checked there */
    const char *ground_cmd[SIL_MAX_GROUND_CMDS]; /**< --command-mode T:MODE */
    int         n_ground_cmd;
    const char *ground_params[SIL_MAX_GROUND_CMDS]; /**< --command-params T:NAME=V,... */
    int         n_ground_params;
    const char *plan_path;     /**< --plan FILE */
    const char *fw_stats_path; /**< --fw-stats FILE */
    int         through_end;   /**< --through-end: also the cycle at t = duration */
    SilRunOverrides ov;
    SilLockstepParams lp;
    SilRunOptions opt;
} SilArgs;

/** Returns -1 to continue, else the exit code (0 after --help). */
int sil_args_parse(SilArgs *a, int argc, char **argv, const char *prog, int single_process);

#endif
