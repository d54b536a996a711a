/* The scenario parser bound to the real plant (sim/plant): its defaults, its configuration
 * check and the orbit's mean motion.  A separate object, so that a program which parses
 * only the firmware's lines (scenario_load_with(NULL, ...)) links no plant code. */
#include "scenario/scenario.h"

#include "plant/orbit.h"
#include "plant/plant.h"

static const ScnPlantOps k_plant = {plant_config_defaults, plant_config_check, orbit_mean_motion};

int scenario_load(const char *path, PlantConfig *pc, RunConfig *rc, char *err, int err_len)
{
    return scenario_load_with(&k_plant, path, pc, rc, err, err_len);
}

int scenario_parse_text(const char *text, const char *fname, PlantConfig *pc, RunConfig *rc,
                        char *err, int err_len)
{
    return scenario_parse_text_with(&k_plant, text, fname, pc, rc, err, err_len);
}
