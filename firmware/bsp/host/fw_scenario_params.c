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
