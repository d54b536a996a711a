/** @file sil_field_ahead.h  @brief The plant's orbit and field knots computed ahead by a
 *  helper process on the second core (single-process SIL).
 *
 *  The knots (exact position and IGRF field every field_knot_s) depend on time only, not on
 *  the attitude, so a helper can evaluate them while the lockstep runs the firmware
 *  and integrates the body: an eighth of a single-process run moved off the critical path.
 *  The plant asks through plant_set_field_source(); a knot that is not ready yet (or was
 *  overwritten) is computed by the plant itself, so results never depend on thread timing:
 *  both paths call plant_field_at() on the same t, and the outputs stay byte-identical.
 *  Lock-free single-producer ring in shared memory: the helper stays at most
 *  SIL_FIELD_AHEAD_RING knots ahead; it dies with the process (PR_SET_PDEATHSIG).
 */
#ifndef SIL_FIELD_AHEAD_H
#define SIL_FIELD_AHEAD_H

#include <stddef.h>

#include "plant/plant.h"

#define SIL_FIELD_AHEAD_RING 1024

/** Fork the helper for p (knots h apart; it works on its copy of p's orbit and field models)
 *  and attach it as p's field source.  Call before opening LCM or threads.  Returns 0, or -1
 *  with a message (the plant then computes every knot itself). */
int  sil_field_ahead_start(Plant *p, double h, char *err, size_t errlen);
/** Detach from the plant, stop and reap the helper (no-op if it was not started). */
void sil_field_ahead_stop(void);
/** Knots the plant took from the helper, and knots it computed itself. */
void sil_field_ahead_stats(unsigned long *ahead, unsigned long *own);

#endif
