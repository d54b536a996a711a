/** @file sil_args.h  @brief Command line shared by adcs_plant and adcs_sil1. */
#ifndef SIL_ARGS_H
#define SIL_ARGS_H

#include "sil/sil_lockstep.h"
#include "sil/sil_plant_backend.h"
#include "sil/sil_plant_run.h"

typedef struct {
    const char *scenario_path;
    const char *lcm_url;
    int         tlm_every;
    int         check;      /**< --check: validate the scenario, run nothing */
    int         helpers;    /**< single process: knot and writer helper processes (1) */
    SilRunOverrides ov;
    SilLockstepParams lp;
    SilRunOptions opt;
} SilArgs;

/** Returns -1 to continue, else the exit code (0 after --help). */
int sil_args_parse(SilArgs *a, int argc, char **argv, const char *prog, int single_process);

#endif
