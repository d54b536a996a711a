/* The module parameters the firmware flies: derived from adcs_params.h's table exactly as
 * the application does (adcs_app_derive), so that a suite tests the tuning that is flown and
 * a module has no defaults of its own to drift from the table. */
#ifndef FW_FLOWN_H
#define FW_FLOWN_H
#include "app/adcs_app.h"

static inline const AdcsDerived *fw_flown(void)
{
    static AdcsDerived d;
    AdcsParams p;
    adcs_params_default(&p);
    adcs_app_derive(&p, &d);
    return &d;
}

static inline EstParams fw_flown_est_params(void) { return fw_flown()->estP; }
static inline SlewParams fw_flown_slew_params(void) { return fw_flown()->slewP; }

#endif
