/* The scenario parser bound to the real plant (sim/plant): its defaults, its configuration
 * check and the orbit's mean motion.  A separate object, so that a program which parses
 * only the firmware's lines (scenario_load_with(NULL, ...)) links no plant code. */
#include "scenario/scenario.h"

#include <stdio.h>
#include <string.h>

#include "plant/orbit.h"
#include "plant/orbit_rv.h"
#include "plant/plant.h"
#include "plant/sgp4.h"

/* SGP4 at the TLE epoch, then the osculating elements of that state (with the plant's mu:
 * the plant's two-body orbit reproduces the state). */
static int orbit_from_tle(const char *l1, const char *l2, PlantConfig *pc, char *err, int err_len)
{
    double jd = 0.0, r[3], v[3];
    int bad = 0;
    Sgp4Status s = sgp4_epoch_state_N(l1, l2, &jd, r, v, &bad);
    if (s != SGP4_OK) {
        if (bad != 0) {
            snprintf(err, (size_t)err_len, "TLE line %d: %s", bad, sgp4_strerror(s));
        } else {
            snprintf(err, (size_t)err_len, "TLE: %s", sgp4_strerror(s));
        }
        return -1;
    }
    OrbitElements el;
    memset(&el, 0, sizeof el); /* its padding is copied into pc: compared bytewise */
    if (orbit_elements_from_rv(EARTH_MU_M3_S2, r, v, jd, &el) != 0) {
        snprintf(err, (size_t)err_len, "TLE: the state at the epoch is not a bound orbit");
        return -1;
    }
    /* the truth model (orbit.model / orbit.j2) is its own setting, before or after orbit.tle */
    el.model = pc->orbit.model;
    el.cowell = pc->orbit.cowell;
    pc->orbit = el;
    for (int k = 0; k < 3; k++) {
        pc->orbit_r0_N[k] = r[k];
        pc->orbit_v0_N[k] = v[k];
    }
    return 0;
}

static const ScnPlantOps k_plant = {plant_config_defaults, plant_config_check, orbit_mean_motion,
                                    orbit_from_tle};

int scenario_load(const char *path, PlantConfig *pc, RunConfig *rc, char *err, int err_len)
{
    return scenario_load_with(&k_plant, path, pc, rc, err, err_len);
}

int scenario_parse_text(const char *text, const char *fname, PlantConfig *pc, RunConfig *rc,
                        char *err, int err_len)
{
    return scenario_parse_text_with(&k_plant, text, fname, pc, rc, err, err_len);
}
