/* TEST-ONLY stand-in firmware for the SIL harness tests (never linked into `make sil`):
 * B-dot m = -k dB/dt saturated at 7 A m^2, DETUMBLE -> STABILIZE (outputs zero) once the
 * gyro rate is below 0.5 deg/s.  The real firmware is firmware/app (fw_backend_app.c).
 * ADCS_STANDIN_FW_HANG_AT=<seq> makes it stop answering at that seq (lockstep failure test). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "bsp/host/fw_backend.h"

typedef struct {
    Vec3f    b_prev;
    uint64_t t_prev_us;
    int      primed;
    uint8_t  mode;
    int32_t  n_rejected;
    long     hang_at;
} StandinFw;
static StandinFw g;

int fwb_open(const char *scenario_path, char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    (void)scenario_path;
    memset(&g, 0, sizeof g);
    g.mode = 1;
    const char *h = getenv("ADCS_STANDIN_FW_HANG_AT");
    g.hang_at = h ? strtol(h, NULL, 10) : -1;
    return 0;
}

int fwb_cycle(const AdcsSensorInput *in, AdcsCycleOutput *out)
{
    if (g.hang_at >= 0 && (long)in->seq >= g.hang_at) {
        fprintf(stderr, "standin_fw: hung at seq %ld\n", (long)in->seq); /* tests wait for it */
        fflush(stderr);
        for (;;) pause(); /* a hung firmware: never answers */
    }
    const float kgain = 1.0e5f; /* [A m^2 s / T] */
    Vec3f b = in->mag_B;
    float rate = v3_norm(in->gyro_B);
    out->mode = g.mode;
    out->valid = 1;
    if (g.mode == 1 && rate < 0.5f * 0.017453293f) g.mode = 2;
    out->mode = g.mode;
    if (g.primed && g.mode == 1 && in->t_us > g.t_prev_us) {
        float dt = (float)(in->t_us - g.t_prev_us) * 1e-6f;
        Vec3f db = v3_scale(v3_sub(b, g.b_prev), 1.0f / dt);
        for (int i = 0; i < 3; i++) {
            float m = adcs_clampf(-kgain * db.v[i], -7.0f, 7.0f);
            out->dipole_B.v[i] = m;
            out->pwm_duty[i] = m / 7.0f;
        }
        out->coil_on_time_s = 0.08f;
        out->coil_enable = 1;
    }
    out->q_BO_est = q_identity();
    out->omega_BO_est = in->gyro_B;
    g.b_prev = b;
    g.t_prev_us = in->t_us;
    g.primed = 1;
    out->cmd_counter = (uint16_t)in->seq;
    return 0;
}

void fwb_health(int32_t counters[FW_HEALTH_N], int32_t *reason)
{
    memset(counters, 0, sizeof(int32_t) * FW_HEALTH_N);
    counters[0] = g.n_rejected;
    *reason = 0;
}

const char *fwb_health_name(int slot) { return slot == 0 ? "rejected" : NULL; }
const char *fwb_name(void) { return "standin"; }
int fwb_param(const char *name, float *value)
{
    if (strcmp(name, "mode.rate_low_deg_s") != 0) return -1;
    *value = 0.5f;
    return 0;
}
/* no firmware app: nothing for a ground segment to command */
int fwb_set_ground(struct FwGround *g)
{
    (void)g;
    return -1;
}
int fwb_ground_stats(const char *path, char *err, size_t errlen)
{
    (void)path;
    (void)err;
    (void)errlen;
    return 0;
}
void fwb_close(void) {}
