/** @file sil_record.h  @brief The plant's own records of a run, written with large buffers:
 *  - a sim-time LCM log (standard LCM log file format, replayable with lcm-logplayer), with
 *    event timestamps = simulated time [us] and exactly one copy of every exchanged message
 *    in lockstep order, run_id written as 0, so the same scenario and seed give the same
 *    bytes (whatever the transport and run identifier);
 *  - a CSV of the main signals, one row every csv_every firmware cycles.
 */
#ifndef SIL_RECORD_H
#define SIL_RECORD_H

#include <stdint.h>
#include <stdio.h>

#include "adcs_cycle_output_t.h"
#include "adcs_truth_t.h"

typedef struct {
    FILE    *f;
    int64_t  eventnum;
    int      failed;
    char    *buf;
} SilLog;

/** Every message in the sim log is one of sim/lcmtypes' adcs types, and each has run_id as
 *  its first field: in LCM's encoding the 8 bytes after the 8-byte type fingerprint
 *  (tests/py/test_lockstep_auth.py checks every type). */
#define SIL_RUN_ID_OFFSET 8
#define SIL_RUN_ID_SIZE   8

int  sil_log_open(SilLog *lg, const char *path);
/** Appends one event.  The message's run_id is written as 0: a two-process run draws a
 *  random one, and the log must stay a function of the scenario and seed alone (the run's
 *  id is in run_stats.json; a live lcm-logger capture keeps the wire bytes).  A message
 *  shorter than a run_id's end is not written and counts as a write failure. */
void sil_log_write(SilLog *lg, int64_t t_us, const char *channel, const void *data, int len);
int  sil_log_close(SilLog *lg);   /**< 0, or -1 if any write failed */

typedef struct {
    FILE *f;
    int   failed;
    char *buf;
} SilCsv;

int  sil_csv_open(SilCsv *c, const char *path);
/** t: truth at the row's sample instant.  o: that cycle's answer, except dipole_B, pwm_duty
 *  and wheel_voltage, which the caller sets to the mean over the cycles since the previous
 *  row (the firmware's magnetic period is a multiple of the cycle and would alias with the
 *  row rate).  i_on_A: mean TCU coil current over the on-times of those cycles. */
void sil_csv_row(SilCsv *c, const adcs_truth_t *t, const adcs_cycle_output_t *o,
                 const double i_on_A[3]);
int  sil_csv_close(SilCsv *c);
/** The header line (column names, SI units in the name). */
const char *sil_csv_header(void);

/** Longest channel name a record carries (LCM's own limit is 63). */
#define SIL_MSG_CHANNEL_MAX 255

/** From now on lg's and c's writes (either may be unopened) are handed to a forked writer
 *  process through a shared 8 MiB ring, so the run loop only copies bytes: formatting the
 *  CSV and the write() calls move to the second core.  Same code, same order: the files
 *  are byte-identical to writing directly.  A full ring makes the loop wait (nothing is
 *  dropped); if this process dies, the writer still writes all it was handed.  Call once,
 *  after opening; 0, or -1 with a message (then writes stay direct). */
int sil_record_offload_start(SilLog *lg, SilCsv *c, char *err, size_t errlen);
/** Hand over the rest, wait for the writer to flush and close the files, and fold its write
 *  errors into lg/c's failed flags (then close them as usual).  0, or -1 if anything failed.
 *  No-op when not started. */
int sil_record_offload_finish(void);

#endif
