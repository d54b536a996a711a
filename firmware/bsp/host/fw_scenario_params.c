/* The fw.* lines of a scenario applied to a firmware parameter set (see the header). */
#include "bsp/host/fw_scenario_params.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int fw_scenario_apply_params(AdcsParams *p, const RunConfig *rc, char *err, size_t errlen)
{
    for (int i = 0; i < rc->n_fw; i++) {
        const ScnFwParam *fp = &rc->fw[i];
        const AdcsParamInfo *info = adcs_params_find(fp->name);
        AdcsParamError pe;
        char unit[64] = "";
        char *end = NULL;
        if (!info) {
            snprintf(err, errlen, "%s:%d: fw.%s: no such firmware parameter", fp->file, fp->line,
                     fp->name);
            return -1;
        }
        double v = strtod(fp->value, &end);
        if (end == fp->value) {
            snprintf(err, errlen, "%s:%d: fw.%s: '%s' is not a number", fp->file, fp->line,
                     fp->name, fp->value);
            return -1;
        }
        if (sscanf(end, " %63s", unit) != 1) unit[0] = '\0';
        if (strcmp(unit, info->units) != 0) {
            snprintf(err, errlen, "%s:%d: fw.%s: unit '%s' expected, got '%s'", fp->file,
                     fp->line, fp->name, info->units, unit);
            return -1;
        }
        if (adcs_params_set(p, fp->name, (float)v, &pe) != ADCS_OK) {
            snprintf(err, errlen, "%s:%d: fw.%s = %s: refused by the firmware: %s (range %g .. %g %s)",
                     fp->file, fp->line, fp->name, fp->value, pe.why ? pe.why : "invalid",
                     (double)info->min, (double)info->max, info->units);
            return -1;
        }
    }
    return 0;
}

int fw_scenario_load_params(AdcsParams *p, const char *scenario_path, char *err, size_t errlen)
{
    adcs_params_default(p);
    if (scenario_path) {
        static RunConfig rc;
        int n = errlen > 0x7fffffff ? 0x7fffffff : (int)errlen;
        run_config_defaults(&rc);
        /* no plant: the firmware reads its fw.* lines, the plant process checks the rest */
        if (scenario_load_with(NULL, scenario_path, NULL, &rc, err, n) != 0) return -1;
        if (fw_scenario_apply_params(p, &rc, err, errlen) != 0) return -1;
    }
    AdcsParamError pe;
    if (adcs_params_validate(p, &pe) != ADCS_OK) {
        snprintf(err, errlen, "%s: firmware parameter set refused: %s = %g: %s",
                 scenario_path ? scenario_path : "defaults", pe.name ? pe.name : "?", (double)pe.value,
                 pe.why ? pe.why : "invalid");
        return -1;
    }
    return 0;
}
