/* TEST-ONLY stand-in plant for the SIL harness tests (tests/e2e, build/<v>/sil-standin/).
 * Not the project's plant (that is sim/plant, used by `make sil`): a rigid body J = 20 kg m^2
 * (sphere), orbital frame = inertial, a body-axes field vector that rotates once per orbit,
 * torque = m x B, coil dipole = 7 A m^2 * duty.  It exists so the lockstep, logging, runner
 * and failure handling can be tested without the real plant; its physics is only what the
 * harness tests assert: B-dot must reduce the rate, and noise follows the seed. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sil/sil_plant_backend.h"

typedef struct {
    double t_s, dt_s, q[4], w[3], m[3], b0_T;
    uint64_t rng;
} Standin;
static Standin g;

static double rnd(void) /* xorshift64*, uniform (-1, 1) */
{
    g.rng ^= g.rng >> 12;
    g.rng ^= g.rng << 25;
    g.rng ^= g.rng >> 27;
    return (double)((g.rng * 2685821657736338717ull) >> 11) * (2.0 / 9007199254740992.0) - 1.0;
}

static void field_O(double t, double b[3])
{
    double u = 1.0965e-3 * t;
    b[0] = g.b0_T * cos(u);
    b[1] = -2.0 * g.b0_T * sin(u);
    b[2] = 0.3 * g.b0_T;
}

static void rot_OB(const double q[4], const double v[3], double out[3]) /* v_B = dcm_BO v_O */
{
    double w = q[0], x = q[1], y = q[2], z = q[3];
    double m[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)},
                      {2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x)},
                      {2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)}};
    for (int i = 0; i < 3; i++) out[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
}

int silp_open(const char *path, const SilRunOverrides *ov, SilRunParams *run, char *err,
              size_t errlen)
{
    FILE *f = fopen(path, "r");
    if (!f) {
        snprintf(err, errlen, "%s: cannot open scenario file", path);
        return -1;
    }
    fclose(f);
    memset(&g, 0, sizeof g);
    run->duration_s = ov->duration_s > 0 ? ov->duration_s : 600.0;
    run->fw_period_s = 0.1;
    run->plant_dt_s = 0.01;
    run->seed = ov->has_seed ? ov->seed : 1;
    run->detumble_threshold_rad_s = 0.5 * 0.017453292519943295;
    g.dt_s = run->plant_dt_s;
    g.q[0] = 1.0;
    g.w[0] = g.w[1] = g.w[2] = 2.0 * 0.017453292519943295;
    g.b0_T = 3e-5;
    g.rng = run->seed * 0x9E3779B97F4A7C15ull + 1u;
    return 0;
}

void silp_sample(adcs_sensor_sample_t *s)
{
    double bo[3], bb[3];
    memset(s, 0, sizeof *s);
    field_O(g.t_s, bo);
    rot_OB(g.q, bo, bb);
    for (int i = 0; i < 3; i++) {
        s->mag_B[i] = (float)(bb[i] + 1e-7 * rnd());
        s->gyro_B[i] = (float)(g.w[i] + 1e-5 * rnd());
    }
    s->supply_V = 12.0f;
    s->valid = 0x3; /* mag, gyro */
}

void silp_apply(const adcs_cycle_output_t *o)
{
    for (int i = 0; i < 3; i++) {
        double d = o->coil_enable ? o->pwm_duty[i] : 0.0;
        d = d > 1.0 ? 1.0 : d < -1.0 ? -1.0 : d;
        g.m[i] = 7.0 * d;
    }
}

void silp_coils_off(void) { g.m[0] = g.m[1] = g.m[2] = 0.0; }

int silp_step(char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    double bo[3], b[3], tq[3];
    field_O(g.t_s, bo);
    rot_OB(g.q, bo, b);
    tq[0] = g.m[1] * b[2] - g.m[2] * b[1];
    tq[1] = g.m[2] * b[0] - g.m[0] * b[2];
    tq[2] = g.m[0] * b[1] - g.m[1] * b[0];
    for (int i = 0; i < 3; i++) g.w[i] += g.dt_s * tq[i] / 20.0; /* sphere: no gyroscopic term */
    double w = g.q[0], x = g.q[1], y = g.q[2], z = g.q[3];
    double p = g.w[0], q = g.w[1], r = g.w[2], h = 0.5 * g.dt_s;
    g.q[0] = w + h * (-x * p - y * q - z * r);
    g.q[1] = x + h * (w * p + y * r - z * q);
    g.q[2] = y + h * (w * q - x * r + z * p);
    g.q[3] = z + h * (w * r + x * q - y * p);
    double n = sqrt(g.q[0] * g.q[0] + g.q[1] * g.q[1] + g.q[2] * g.q[2] + g.q[3] * g.q[3]);
    for (int i = 0; i < 4; i++) g.q[i] /= n;
    g.t_s += g.dt_s;
    return 0;
}

void silp_coil_current(double i_A[3])
{
    for (int i = 0; i < 3; i++) i_A[i] = g.m[i] / 7.0 * 0.48;
}

void silp_truth(adcs_truth_t *t)
{
    double bo[3];
    memset(t, 0, sizeof *t);
    memcpy(t->q_BN, g.q, sizeof g.q);
    memcpy(t->q_BO, g.q, sizeof g.q);
    memcpy(t->omega_BN_B, g.w, sizeof g.w);
    memcpy(t->omega_BO_B, g.w, sizeof g.w);
    memcpy(t->dipole_B, g.m, sizeof g.m);
    field_O(g.t_s, bo);
    rot_OB(g.q, bo, t->b_B);
    t->u_rad = fmod(1.0965e-3 * g.t_s, 6.283185307179586);
    t->energy_J = 10.0 * (g.w[0] * g.w[0] + g.w[1] * g.w[1] + g.w[2] * g.w[2]);
}

int silp_can_attach(lcm_t *lcm, int64_t run_id, char *err, size_t errlen)
{
    (void)lcm;
    (void)run_id;
    snprintf(err, errlen, "the stand-in plant has no TCU model (--can needs the real plant)");
    return -1;
}

void silp_can_cycle(double t_s, int telemetry)
{
    (void)t_s;
    (void)telemetry;
}

int silp_stand_json(char *buf, size_t n)
{
    (void)buf;
    (void)n;
    return 0; /* the stand-in is no stand */
}

void silp_env_stats(int *on, double *max_srp_Nm, double *max_aero_Nm, double *min_lit)
{
    (void)max_srp_Nm;
    (void)max_aero_Nm;
    (void)min_lit;
    *on = 0; /* no environment torques in the stand-in */
}

const char *silp_name(void) { return "standin"; }
void silp_close(void) {}

int silp_field_ahead(char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    return 0; /* the stand-in's field is one cosine: nothing to compute ahead */
}

void silp_field_ahead_stats(unsigned long *ahead, unsigned long *own)
{
    *ahead = *own = 0;
}
