/** @file fw_backend.h  @brief What the host firmware process runs each cycle.  One
 *  implementation is linked per executable: fw_backend_app.c (the real firmware/app),
 *  fw_backend_pil.c (the flight image on its board, over the PIL link) or a test-only
 *  stand-in (tests/e2e/standin_fw.c, never used by `make sil`).
 */
#ifndef FW_BACKEND_H
#define FW_BACKEND_H

#include <stddef.h>
#include <stdint.h>

#include "hal/adcs_io.h"

#define FW_HEALTH_N 16

/** Loads the firmware defaults, then the scenario's fw.* parameters (validated as a set).
 *  scenario_path may be NULL (defaults only).  Returns 0, or -1 with a message naming the
 *  file, line and parameter in err. */
int  fwb_open(const char *scenario_path, char *err, size_t errlen);
/** Runs exactly one firmware cycle.  Time comes only from in->t_us.  0, or -1 when the
 *  firmware gave no answer (a board that stopped answering; the backend said why on stderr):
 *  the link then answers nothing and the plant's lockstep reports the cycle. */
int  fwb_cycle(const AdcsSensorInput *in, AdcsCycleOutput *out);
/** Health counters for telemetry (slot meaning: fwb_health_name) and the reason code of the
 *  last mode transition. */
void fwb_health(int32_t counters[FW_HEALTH_N], int32_t *last_mode_reason);
const char *fwb_health_name(int slot);  /**< NULL for a spare slot */
/** Effective value of a parameter by table name (after fwb_open).  0, or -1 if unknown. */
int  fwb_param(const char *name, float *value);
const char *fwb_name(void);              /**< "app" or "standin" */
struct FwGround;
/** Runs a ground segment (fw_ground.h) around every cycle from now on; NULL: none.  Returns
 *  0, or -1 when the backend has no firmware app to command (the stand-in). */
int  fwb_set_ground(struct FwGround *g);
/** Writes the ground segment's accounting (fw_ground_write_stats) to path. 0, or -1. */
int  fwb_ground_stats(const char *path, char *err, size_t errlen);
void fwb_close(void);

#endif
