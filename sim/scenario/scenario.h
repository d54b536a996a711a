/** @file scenario.h  @brief Scenario files: a plain text format that sets PlantConfig and
 *  RunConfig, with units on every number.
 *
 *  Format (one setting per line, '#' starts a comment):
 *      key = value [value ...] unit
 *      orbit.altitude   = 550 km
 *      body.omega0      = 2 2 2 deg/s
 *      field.model      = igrf
 *      run.duration     = 4 orbit
 *      include          = common.scn        # path relative to this file
 *      fw.bdot_gain     = 2e5 A*m^2*s/T     # passed through to the firmware
 *  - Numbers are decimal (no hex, nan or inf); vectors are space-separated numbers; the unit
 *    is the last token and is required on every numeric key (dimensionless: '-').  Words
 *    (enumerations, booleans true/false, paths) take no unit.
 *  - Every key is in a table (scenario.c: name, type, unit class, min, max, count); a unit
 *    not in the key's class, a value out of range, a wrong count of numbers, an unknown key
 *    or a key given twice in one file is an error naming file, line and key.  A file may
 *    override (once) a key that one of its includes set.
 *  - `orbit.tle = <line 1> | <line 2>` (or `orbit.tle_file = path`, two lines or a name line
 *    and two) sets the whole orbit and its epoch from SGP4 at the TLE epoch (plant/sgp4.h):
 *    the checksums and fields are checked, an orbit.* element key beside it is an error
 *    (one in an included file is overridden), orbit.j2 stays its own key.
 *  - `fw.<name> = <text>` lines are not interpreted: they are kept, with file and line, for
 *    the SIL harness to hand to the firmware's parameter table, which validates them.
 *  Parsing fills temporaries and copies to the caller only when everything (including
 *  plant_config_check) succeeded: on error the outputs are untouched.
 *
 *  The parser knows the plant only through ScnPlantOps: scenario_load/scenario_parse_text
 *  (scenario_plant.c) bind the real plant; the firmware process, which needs the fw.* and
 *  run.* lines only, calls scenario_load_with(NULL, ...) and links no plant code.
 */
#ifndef SIM_SCENARIO_H
#define SIM_SCENARIO_H

#include <stdint.h>
#include <stdio.h>

#include "plant/plant_config.h"

#define SCN_MAX_FW     64
#define SCN_NAME_MAX   64
#define SCN_VALUE_MAX  192
#define SCN_ERR_MAX    512

/** A firmware parameter override, kept verbatim. */
typedef struct {
    char name[SCN_NAME_MAX];          /**< without the "fw." prefix */
    char value[SCN_VALUE_MAX];        /**< the text after '=', trimmed, comment removed */
    char file[PLANT_PATH_MAX];
    int  line;
} ScnFwParam;

typedef struct {
    char     name[SCN_NAME_MAX];      /**< scenario name (file name without .scn) */
    double   duration_s;              /**< [s] run length (from run.duration; 'orbit' unit
                                           converted with the orbit's period) */
    double   plant_dt_s;              /**< [s] plant step, default 0.01 (100 Hz) */
    double   fw_cycle_s;              /**< [s] firmware cycle, default 0.1; an integer
                                           multiple of plant_dt_s */
    uint64_t seed;                    /**< noise seed (copied into PlantConfig.seed) */
    int      n_fw;
    ScnFwParam fw[SCN_MAX_FW];
} RunConfig;

void run_config_defaults(RunConfig *rc);

/** What the parser needs from the plant. */
typedef struct {
    void (*defaults)(PlantConfig *pc);                          /**< values before the file */
    int (*check)(const PlantConfig *pc, char *err, int err_len); /**< cross-key check, 0 = ok */
    double (*mean_motion)(double a_m); /**< [rad/s] of semi-major axis a_m [m]: `orbit` durations */
    /** The orbit from a TLE's two lines: pc's orbit elements (all but j2), epoch and
     *  orbit_r0_N/orbit_v0_N; 0, or -1 with the reason in err. */
    int (*orbit_from_tle)(const char *line1, const char *line2, PlantConfig *pc, char *err,
                          int err_len);
} ScnPlantOps;

/** The parser over `plant`.  plant = NULL: every line is still checked against the key
 *  table (unknown key, unit, range, count, repeats), but the plant keys start from zeros and
 *  are not cross-checked (the plant process does that), and a duration in orbits or left to
 *  its default stays 0 (no orbit period without the plant).  pc may be NULL (not wanted). */
int scenario_load_with(const ScnPlantOps *plant, const char *path, PlantConfig *pc, RunConfig *rc,
                       char *err, int err_len);
int scenario_parse_text_with(const ScnPlantOps *plant, const char *text, const char *fname,
                             PlantConfig *pc, RunConfig *rc, char *err, int err_len);

/** Loads a scenario file over plant_config_defaults()/run_config_defaults(). Returns 0, or -1
 *  with "file:line: key: reason" in err (pc and rc untouched on error). */
int scenario_load(const char *path, PlantConfig *pc, RunConfig *rc, char *err, int err_len);
/** Same, from text in memory; `fname` names it in messages and resolves includes. */
int scenario_parse_text(const char *text, const char *fname, PlantConfig *pc, RunConfig *rc,
                        char *err, int err_len);
/** Looks up a firmware override by name (without "fw."); NULL if absent. */
const ScnFwParam *scenario_fw_find(const RunConfig *rc, const char *name);

/** Prints the key table (name, count, units with the SI one first, range in SI) to f: the
 *  reference of the format, e.g. for a runner's --list-keys. */
void scenario_list_keys(FILE *f);

/** Writes a scenario file that reproduces pc/rc (every table key, SI units): used by the
 *  round-trip test and to record what a run really used.  Returns 0 or -1. */
int scenario_write(const char *path, const PlantConfig *pc, const RunConfig *rc);

#endif
