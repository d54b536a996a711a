/** @file fw_scenario_params.h  @brief A scenario's `fw.<name> = <value> <unit>` lines applied to
 *  a firmware parameter set, for every host program that runs the firmware against a
 *  scenario (SIL firmware process, single-process SIL, the report's loop). */
#ifndef FW_SCENARIO_PARAMS_H
#define FW_SCENARIO_PARAMS_H

#include <stddef.h>

#include "app/adcs_params.h"
#include "scenario/scenario.h"

/** Applies rc's fw.* entries to p one by one (name known, value numeric, unit exactly the
 *  table's, value accepted by the table).  Returns 0, or -1 with a message naming file, line
 *  and parameter in err.  The whole set still has to be validated by the caller. */
int fw_scenario_apply_params(AdcsParams *p, const RunConfig *rc, char *err, size_t errlen);
/** The set a host firmware backend flies: the defaults, then scenario_path's fw.* lines
 *  (NULL: defaults only), validated as a whole.  0, or -1 with a message naming the file,
 *  line or parameter in err. */
int fw_scenario_load_params(AdcsParams *p, const char *scenario_path, char *err, size_t errlen);

#endif
