/* Sensor models with seeded noise and fault hooks.  See sensors.h. */
#include "plant/sensors.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

static void identity3(double m[3][3])
{
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            m[i][j] = (i == j) ? 1.0 : 0.0;
        }
    }
}

static void mat3_vec(const double m[3][3], const double v[3], double out[3])
{
    double r[3];
    for (int i = 0; i < 3; i++) {
        r[i] = m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2];
    }
    memcpy(out, r, sizeof r);
}

static bool all_finite(const double *v, int n)
{
    for (int k = 0; k < n; k++) {
        if (!isfinite(v[k])) {
            return false;
        }
    }
    return true;
}

static void fault_list_clear(SensorFaultList *f)
{
    memset(f, 0, sizeof *f);
}

/* Defaults.  Magnetometer: a PNI RM3100-class magneto-inductive part at cycle count 200
 * (about 13 nT/LSB, ~15 nT rms noise) with a calibration residual bias of ~0.1-0.2 uT and
 * the harness noise of a small bus, hence 50 nT; full scale clipped at 200 uT.
 * Gyro: an ADIS16488-class MEMS IMU: ARW 0.3 deg/sqrt(h), bias instability 5 deg/h
 * (Gauss-Markov, 300 s), turn-on bias residual ~0.01 deg/s, 0.0025 deg/s output step,
 * +-300 deg/s range.  Sun: six-face cosine coarse sun sensor, ~1 deg, whole sphere.
 * Tachometer: hall-sensor wheel speed, 0.05 rad/s noise, 0.01 rad/s step. */
void mag_params_defaults(MagParams *p)
{
    memset(p, 0, sizeof *p);
    p->enabled = true;
    p->noise_T = 50e-9;
    p->bias_T[0] = 150e-9;
    p->bias_T[1] = -100e-9;
    p->bias_T[2] = 80e-9;
    identity3(p->scale_misalign);
    p->lsb_T = 13e-9;
    p->full_scale_T = 200e-6;
    /* Coupling left zero here; the plant derives a default from the coil geometry when the
     * scenario does not give one (plant_config_defaults). */
    fault_list_clear(&p->faults);
}

void mag_params_ideal(MagParams *p)
{
    memset(p, 0, sizeof *p);
    p->enabled = true;
    identity3(p->scale_misalign);
    p->full_scale_T = 1.0;
}

void gyro_params_defaults(GyroParams *p)
{
    memset(p, 0, sizeof *p);
    p->enabled = true;
    p->arw_rad_sqrt_s = 0.3 * DEG / 60.0;
    p->bias_rad_s[0] = 0.010 * DEG;
    p->bias_rad_s[1] = -0.008 * DEG;
    p->bias_rad_s[2] = 0.005 * DEG;
    p->bias_rw_rad_s_sqrt_s = 0.0;
    p->bias_gm_sigma_rad_s = 5.0 * DEG / 3600.0;
    p->bias_gm_tau_s = 300.0;
    identity3(p->scale_misalign);
    p->lsb_rad_s = 0.0025 * DEG;
    p->full_scale_rad_s = 300.0 * DEG;
}

void gyro_params_ideal(GyroParams *p)
{
    memset(p, 0, sizeof *p);
    p->enabled = true;
    identity3(p->scale_misalign);
    p->full_scale_rad_s = 1e3;
}

void sun_params_defaults(SunParams *p)
{
    memset(p, 0, sizeof *p);
    p->enabled = true;
    p->noise_rad = 1.0 * DEG;
    p->boresight_B[0] = 1.0;
    p->fov_half_rad = 3.14159265358979323846;
}

void tach_params_defaults(TachParams *p)
{
    memset(p, 0, sizeof *p);
    p->enabled = true;
    p->noise_rad_s = 0.05;
    p->lsb_rad_s = 0.01;
    p->full_scale_rad_s = 1000.0;
}

void coil_sense_params_defaults(CoilSenseParams *p)
{
    p->noise_A = 0.0;
    p->lsb_A = 0.0;
}

/* ---------------------------------------------------------------- checks */
#define CHECK(cond, ...)                                  \
    do {                                                  \
        if (!(cond)) {                                    \
            snprintf(err, (size_t)err_len, __VA_ARGS__);  \
            return -1;                                    \
        }                                                 \
    } while (0)

int fault_list_check(const SensorFaultList *f, const char *who, char *err, int err_len)
{
    return fault_list_check_kinds(f, who, SENSOR_FAULT_STUCK, SENSOR_FAULT_DRIFT, err, err_len);
}

int fault_list_check_kinds(const SensorFaultList *f, const char *who, int kind_lo, int kind_hi,
                           char *err, int err_len)
{
    CHECK(f->n >= 0 && f->n <= SENSOR_MAX_FAULTS, "%s: %d faults (max %d)", who, f->n,
          SENSOR_MAX_FAULTS);
    for (int k = 0; k < f->n; k++) {
        const SensorFault *x = &f->f[k];
        CHECK((int)x->kind >= kind_lo && (int)x->kind <= kind_hi,
              "%s fault %d: kind %d not allowed here", who, k, (int)x->kind);
        CHECK(isfinite(x->t_start_s) && x->t_start_s >= 0.0, "%s fault %d: bad start time", who,
              k);
        CHECK(x->duration_s > 0.0 && !isnan(x->duration_s), "%s fault %d: duration must be > 0",
              who, k);
        CHECK(all_finite(x->value, 3), "%s fault %d: non-finite value", who, k);
    }
    return 0;
}

static int mat_check(const double m[3][3])
{
    return all_finite(&m[0][0], 9) ? 0 : -1;
}

int mag_params_check(const MagParams *p, char *err, int err_len)
{
    CHECK(isfinite(p->noise_T) && p->noise_T >= 0.0, "mag: noise must be >= 0");
    CHECK(all_finite(p->bias_T, 3), "mag: non-finite bias");
    CHECK(mat_check(p->scale_misalign) == 0, "mag: non-finite scale/misalignment");
    CHECK(mat_check(p->coil_coupling_T_A) == 0, "mag: non-finite coil coupling");
    CHECK(isfinite(p->lsb_T) && p->lsb_T >= 0.0, "mag: lsb must be >= 0");
    CHECK(isfinite(p->full_scale_T) && p->full_scale_T > 0.0, "mag: full scale must be > 0");
    return fault_list_check(&p->faults, "mag", err, err_len);
}

int gyro_params_check(const GyroParams *p, char *err, int err_len)
{
    CHECK(isfinite(p->arw_rad_sqrt_s) && p->arw_rad_sqrt_s >= 0.0, "gyro: ARW must be >= 0");
    CHECK(all_finite(p->bias_rad_s, 3), "gyro: non-finite bias");
    CHECK(isfinite(p->bias_rw_rad_s_sqrt_s) && p->bias_rw_rad_s_sqrt_s >= 0.0,
          "gyro: bias random walk must be >= 0");
    CHECK(isfinite(p->bias_gm_sigma_rad_s) && p->bias_gm_sigma_rad_s >= 0.0,
          "gyro: bias instability sigma must be >= 0");
    CHECK(p->bias_gm_sigma_rad_s == 0.0 || (isfinite(p->bias_gm_tau_s) && p->bias_gm_tau_s > 0.0),
          "gyro: bias instability needs a correlation time > 0");
    CHECK(mat_check(p->scale_misalign) == 0, "gyro: non-finite scale/misalignment");
    CHECK(isfinite(p->lsb_rad_s) && p->lsb_rad_s >= 0.0, "gyro: lsb must be >= 0");
    CHECK(isfinite(p->full_scale_rad_s) && p->full_scale_rad_s > 0.0,
          "gyro: full scale must be > 0");
    return fault_list_check(&p->faults, "gyro", err, err_len);
}

int sun_params_check(const SunParams *p, char *err, int err_len)
{
    CHECK(isfinite(p->noise_rad) && p->noise_rad >= 0.0, "sun: noise must be >= 0");
    CHECK(all_finite(p->boresight_B, 3), "sun: non-finite boresight");
    double n = sqrt(p->boresight_B[0] * p->boresight_B[0] + p->boresight_B[1] * p->boresight_B[1] +
                    p->boresight_B[2] * p->boresight_B[2]);
    CHECK(n > 1e-9, "sun: boresight must be a nonzero vector");
    CHECK(isfinite(p->fov_half_rad) && p->fov_half_rad > 0.0, "sun: field of view must be > 0");
    return fault_list_check(&p->faults, "sun", err, err_len);
}

int tach_params_check(const TachParams *p, char *err, int err_len)
{
    CHECK(isfinite(p->noise_rad_s) && p->noise_rad_s >= 0.0, "tach: noise must be >= 0");
    CHECK(isfinite(p->lsb_rad_s) && p->lsb_rad_s >= 0.0, "tach: lsb must be >= 0");
    CHECK(isfinite(p->full_scale_rad_s) && p->full_scale_rad_s > 0.0,
          "tach: full scale must be > 0");
    return fault_list_check(&p->faults, "tach", err, err_len);
}

/* ---------------------------------------------------------------- resets */
static void fault_state_reset(SensorFaultState *fs)
{
    memset(fs, 0, sizeof *fs);
}

void mag_reset(MagState *s, uint64_t seed)
{
    rng_seed(&s->rng, seed, SENSOR_STREAM_MAG);
    fault_state_reset(&s->fs);
}

void gyro_reset(GyroState *s, uint64_t seed)
{
    rng_seed(&s->rng, seed, SENSOR_STREAM_GYRO);
    memset(s->bias_rw, 0, sizeof s->bias_rw);
    memset(s->bias_gm, 0, sizeof s->bias_gm);
    s->primed = false;
    fault_state_reset(&s->fs);
}

void sun_reset(SunState *s, uint64_t seed)
{
    rng_seed(&s->rng, seed, SENSOR_STREAM_SUN);
    fault_state_reset(&s->fs);
}

void tach_reset(TachState *s, uint64_t seed)
{
    rng_seed(&s->rng, seed, SENSOR_STREAM_WHEEL);
    fault_state_reset(&s->fs);
}

void coil_sense_reset(CoilSenseState *s, uint64_t seed)
{
    rng_seed(&s->rng, seed, SENSOR_STREAM_COIL);
}

/* ---------------------------------------------------------------- common pipeline */
double sensor_quantize_saturate(double x, double lsb, double full_scale)
{
    if (lsb > 0.0) {
        x = floor(x / lsb + 0.5) * lsb;
    }
    if (full_scale > 0.0) {
        /* Written with compares so that NaN passes through (a fault must stay visible). */
        if (x > full_scale) {
            x = full_scale;
        } else if (x < -full_scale) {
            x = -full_scale;
        }
    }
    return x;
}

static bool fault_active(const SensorFault *f, double t)
{
    return t >= f->t_start_s && t < f->t_start_s + f->duration_s;
}

bool sensor_fault_active(const SensorFault *f, double t) { return fault_active(f, t); }

bool actuator_fault_on(const SensorFaultList *fl, int kind, int k, double t)
{
    for (int j = 0; j < fl->n; j++) {
        if ((int)fl->f[j].kind == kind && fl->f[j].value[k] != 0.0 && fault_active(&fl->f[j], t)) {
            return true;
        }
    }
    return false;
}

static void faults_bias(const SensorFaultList *fl, double t, double add[3])
{
    add[0] = add[1] = add[2] = 0.0;
    for (int k = 0; k < fl->n; k++) {
        if (fl->f[k].kind == SENSOR_FAULT_BIAS_JUMP && fault_active(&fl->f[k], t)) {
            for (int i = 0; i < 3; i++) {
                add[i] += fl->f[k].value[i];
            }
        } else if (fl->f[k].kind == SENSOR_FAULT_DRIFT && fault_active(&fl->f[k], t)) {
            for (int i = 0; i < 3; i++) {
                add[i] += fl->f[k].value[i] * (t - fl->f[k].t_start_s);
            }
        }
    }
}

static void faults_output(const SensorFaultList *fl, SensorFaultState *fs, double t, double y[3],
                          bool *valid)
{
    bool drop = false, nan_out = false;
    int stuck = -1;
    for (int k = 0; k < fl->n; k++) {
        const SensorFault *f = &fl->f[k];
        bool act = fault_active(f, t);
        switch (f->kind) {
        case SENSOR_FAULT_SPIKE:
            if (!fs->spike_fired[k] && t >= f->t_start_s) {
                fs->spike_fired[k] = true;
                for (int i = 0; i < 3; i++) {
                    y[i] += f->value[i];
                }
            }
            break;
        case SENSOR_FAULT_STUCK:
            if (act) {
                if (!fs->stuck_latched[k]) {
                    fs->stuck_latched[k] = true;
                    /* Frozen at the last delivered value; with none yet, at this one. */
                    memcpy(fs->stuck_value[k], fs->have_held ? fs->held : y, sizeof(double) * 3);
                    fs->stuck_valid[k] = fs->have_held ? fs->held_valid : *valid;
                }
                if (stuck < 0) {
                    stuck = k;
                }
            } else {
                fs->stuck_latched[k] = false;
            }
            break;
        case SENSOR_FAULT_DROPOUT:
            drop = drop || act;
            break;
        case SENSOR_FAULT_NAN:
            nan_out = nan_out || act;
            break;
        default:
            break;
        }
    }
    if (stuck >= 0) {
        memcpy(y, fs->stuck_value[stuck], sizeof(double) * 3);
        *valid = fs->stuck_valid[stuck];
    }
    if (nan_out) {
        y[0] = y[1] = y[2] = NAN;
        *valid = true;
    }
    if (drop) {
        y[0] = y[1] = y[2] = 0.0;
        *valid = false;
    }
    memcpy(fs->held, y, sizeof(double) * 3);
    fs->held_valid = *valid;
    fs->have_held = true;
}

/* ---------------------------------------------------------------- samples */
void mag_sample(const MagParams *p, MagState *s, double t_s, const double b_B[3],
                const double i_A[3], double out_T[3], bool *valid)
{
    if (!p->enabled) {
        out_T[0] = out_T[1] = out_T[2] = 0.0;
        *valid = false;
        return;
    }
    double noise[3], bj[3], x[3], b_coil[3];
    /* Noise is drawn first and always, so a fault never shifts the stream. */
    rng_gauss3(&s->rng, p->noise_T, noise);
    mat3_vec(p->coil_coupling_T_A, i_A, b_coil);
    for (int k = 0; k < 3; k++) {
        x[k] = b_B[k] + b_coil[k];
    }
    mat3_vec(p->scale_misalign, x, x);
    faults_bias(&p->faults, t_s, bj);
    for (int k = 0; k < 3; k++) {
        out_T[k] = sensor_quantize_saturate(x[k] + p->bias_T[k] + bj[k] + noise[k], p->lsb_T,
                                            p->full_scale_T);
    }
    *valid = true;
    faults_output(&p->faults, &s->fs, t_s, out_T, valid);
}

void gyro_sample(const GyroParams *p, GyroState *s, double t_s, double dt_s,
                 const double omega_B[3], double out_rad_s[3], bool *valid)
{
    if (!p->enabled) {
        out_rad_s[0] = out_rad_s[1] = out_rad_s[2] = 0.0;
        *valid = false;
        return;
    }
    double w_gm[3], w_rw[3], w_arw[3], bj[3], x[3];
    rng_gauss3(&s->rng, 1.0, w_gm);
    rng_gauss3(&s->rng, 1.0, w_rw);
    rng_gauss3(&s->rng, 1.0, w_arw);
    if (!(dt_s > 0.0)) {
        dt_s = 1.0; /* guarded by the caller; keeps the noise finite */
    }
    double phi = 0.0, q = 1.0;
    if (p->bias_gm_sigma_rad_s > 0.0) {
        phi = exp(-dt_s / p->bias_gm_tau_s);
        q = sqrt(1.0 - phi * phi);
    }
    for (int k = 0; k < 3; k++) {
        if (!s->primed) {
            s->bias_gm[k] = p->bias_gm_sigma_rad_s * w_gm[k]; /* stationary start */
        } else {
            s->bias_gm[k] = phi * s->bias_gm[k] + p->bias_gm_sigma_rad_s * q * w_gm[k];
        }
        s->bias_rw[k] += p->bias_rw_rad_s_sqrt_s * sqrt(dt_s) * w_rw[k];
    }
    s->primed = true;
    mat3_vec(p->scale_misalign, omega_B, x);
    faults_bias(&p->faults, t_s, bj);
    /* White rate noise of density N averaged over dt has sigma N / sqrt(dt), so the
     * integrated angle error grows as N sqrt(t): the angle random walk. */
    double sig_arw = p->arw_rad_sqrt_s / sqrt(dt_s);
    for (int k = 0; k < 3; k++) {
        double y = x[k] + p->bias_rad_s[k] + s->bias_rw[k] + s->bias_gm[k] + bj[k] +
                   sig_arw * w_arw[k];
        out_rad_s[k] = sensor_quantize_saturate(y, p->lsb_rad_s, p->full_scale_rad_s);
    }
    *valid = true;
    faults_output(&p->faults, &s->fs, t_s, out_rad_s, valid);
}

void sun_sample(const SunParams *p, SunState *s, double t_s, const double sun_B[3],
                bool eclipse, double out[3], bool *valid)
{
    if (!p->enabled) {
        out[0] = out[1] = out[2] = 0.0;
        *valid = false;
        return;
    }
    double noise[3], bj[3];
    rng_gauss3(&s->rng, p->noise_rad, noise);
    faults_bias(&p->faults, t_s, bj);
    double n2 = 0.0, bs2 = 0.0, c = 0.0;
    for (int k = 0; k < 3; k++) {
        /* Adding sigma-noise to every component of a unit vector and renormalizing turns
         * the radial part into nothing and each perpendicular part into ~sigma rad. */
        out[k] = sun_B[k] + noise[k] + bj[k];
        n2 += out[k] * out[k];
        bs2 += p->boresight_B[k] * p->boresight_B[k];
        c += p->boresight_B[k] * sun_B[k];
    }
    double sn = sqrt(sun_B[0] * sun_B[0] + sun_B[1] * sun_B[1] + sun_B[2] * sun_B[2]);
    double cos_off = (sn > 0.0 && bs2 > 0.0) ? c / (sn * sqrt(bs2)) : -1.0;
    bool in_fov = p->fov_half_rad >= 3.14159265358979323846 || cos_off >= cos(p->fov_half_rad);
    *valid = !eclipse && in_fov && n2 > 0.0 && sn > 0.0;
    if (*valid) {
        double inv = 1.0 / sqrt(n2);
        for (int k = 0; k < 3; k++) {
            out[k] *= inv;
        }
    } else {
        out[0] = out[1] = out[2] = 0.0;
    }
    faults_output(&p->faults, &s->fs, t_s, out, valid);
}

void tach_sample(const TachParams *p, TachState *s, double t_s, const double w_rad_s[3],
                 double out[3], bool *valid)
{
    if (!p->enabled) {
        out[0] = out[1] = out[2] = 0.0;
        *valid = false;
        return;
    }
    double noise[3], bj[3];
    rng_gauss3(&s->rng, p->noise_rad_s, noise);
    faults_bias(&p->faults, t_s, bj);
    for (int k = 0; k < 3; k++) {
        out[k] = sensor_quantize_saturate(w_rad_s[k] + noise[k] + bj[k], p->lsb_rad_s,
                                          p->full_scale_rad_s);
    }
    *valid = true;
    faults_output(&p->faults, &s->fs, t_s, out, valid);
}

void coil_sense_sample(const CoilSenseParams *p, CoilSenseState *s, const double i_A[3],
                       double out_A[3])
{
    double noise[3];
    rng_gauss3(&s->rng, p->noise_A, noise);
    for (int k = 0; k < 3; k++) {
        out_A[k] = sensor_quantize_saturate(i_A[k] + noise[k], p->lsb_A, 0.0);
    }
}
