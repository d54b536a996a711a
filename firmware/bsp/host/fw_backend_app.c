/* The real firmware in the SIL: firmware/app driven through its HAL (adcs_app_step_hal), the
 * same path as on the boards.  The host HAL here serves the sample the lockstep link just
 * received and hands the cycle output back to it; the plant's simulated time is the only
 * clock.  Parameters: firmware defaults, then the scenario's fw.* lines (value and unit, the
 * unit must be the table's), then the whole set validated before the first cycle. */
#include "bsp/host/fw_backend.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/adcs_app.h"
#include "hal/adcs_hal.h"
#include "ground/fw_ground.h"
#include "bsp/host/fw_scenario_params.h"

static AdcsApp g_app;
static const AdcsSensorInput *g_in; /* the sample of the cycle in progress */
static AdcsCycleOutput *g_out;
static FwGround *g_ground; /* adcs_sil1 --command-mode/--plan/--fw-stats; NULL: none */

static uint64_t host_time_us(void *ctx)
{
    (void)ctx;
    return g_in ? g_in->t_us : 0u;
}

static AdcsStatus host_read_sensors(void *ctx, AdcsSensorInput *in)
{
    (void)ctx;
    *in = *g_in;
    return ADCS_OK;
}

/* Coil and wheel commands travel in the cycle output (pwm_duty, coil_on_time_s,
 * coil_enable, wheel_voltage, wheel_enable); the CAN backend encodes them into frames. */
static AdcsStatus host_write_coils(void *ctx, const CoilCommand *cmd)
{
    (void)ctx;
    (void)cmd;
    return ADCS_OK;
}

static AdcsStatus host_write_wheels(void *ctx, const WheelCommand *cmd)
{
    (void)ctx;
    (void)cmd;
    return ADCS_OK;
}

static AdcsStatus host_write_output(void *ctx, const AdcsCycleOutput *out)
{
    (void)ctx;
    *g_out = *out;
    return ADCS_OK;
}

static const AdcsHal k_host_hal = {
    NULL, host_time_us, host_read_sensors, host_write_coils, host_write_wheels,
    NULL, NULL, NULL, host_write_output,
};

int fwb_open(const char *scenario_path, char *err, size_t errlen)
{
    static AdcsParams params;
    if (fw_scenario_load_params(&params, scenario_path, err, errlen) != 0) return -1;
    if (adcs_app_init(&g_app, &params) != ADCS_OK) {
        snprintf(err, errlen, "firmware init refused the parameter set");
        return -1;
    }
    return 0;
}

int fwb_cycle(const AdcsSensorInput *in, AdcsCycleOutput *out)
{
    g_in = in;
    g_out = out;
    const uint8_t mode_before = g_app.modes.mode;
    if (g_ground) fw_ground_before(g_ground, &g_app, in);
    (void)adcs_app_step_hal(&g_app, &k_host_hal); /* its errors are counted by the app */
    if (g_ground) fw_ground_after(g_ground, &g_app, in, mode_before, out);
    g_in = NULL;
    g_out = NULL;
    return 0;
}

static const char *const k_health[FW_HEALTH_N] = {
    "cycles", "time_stale", "param_swaps", "param_rejects", "cmd_rejects", "law_errors",
    "wheel_bad", "att_ext_used", "est_valid", "slew_done", NULL, NULL, NULL, NULL, NULL, NULL,
};

void fwb_health(int32_t c[FW_HEALTH_N], int32_t *reason)
{
    const AdcsAppCounters *k = &g_app.cnt;
    memset(c, 0, sizeof(int32_t) * FW_HEALTH_N);
    c[0] = (int32_t)k->cycles;
    c[1] = (int32_t)k->time_stale;
    c[2] = (int32_t)k->param_swaps;
    c[3] = (int32_t)k->param_rejects;
    c[4] = (int32_t)k->cmd_rejects;
    c[5] = (int32_t)k->law_errors;
    c[6] = (int32_t)k->wheel_bad;
    c[7] = (int32_t)k->att_ext_used;
    c[8] = (int32_t)k->est_valid;
    c[9] = (int32_t)k->slew_done;
    *reason = 0;
}

const char *fwb_health_name(int slot)
{
    return slot >= 0 && slot < FW_HEALTH_N ? k_health[slot] : NULL;
}

int fwb_param(const char *name, float *value)
{
    return adcs_params_get(&g_app.active, name, value) == ADCS_OK ? 0 : -1;
}

int fwb_set_ground(struct FwGround *g)
{
    g_ground = g;
    return 0;
}

int fwb_ground_stats(const char *path, char *err, size_t errlen)
{
    if (!g_ground) return 0;
    return fw_ground_write_stats(g_ground, &g_app, path, err, errlen);
}

const char *fwb_name(void) { return "app"; }
void fwb_close(void) {}
