/* Attitude determination: models + TRIAD + MEKF (see estimator.h).
 *
 * Cost per 10 Hz cycle is kept small by exploiting structure: the transition matrix is
 * [[F, -dt I], [0, I]] so the covariance is propagated by 3x3 blocks; each vector
 * measurement is processed as three sequential scalar updates (no matrix inverse at all
 * in the update; only the 3x3 innovation covariance of the gate is inverted). */
#include "core/estimation/estimator.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

#include "core/estimation/est_ff.h"
#include "core/estimation/est_sun.h"
#include "core/estimation/est_triad.h"

#define EST_P_FLOOR 1.0e-14f  /* [rad^2] keeps the diagonal positive in float */
#define EST_SUN_REFRESH_US 60000000LL /* [us] */
/* The field model (degree 8, a third of the cycle) is evaluated exactly at knots 1 s apart on
 * the on-board clock and interpolated linearly in time between them.  Along the orbit the
 * Earth-fixed field turns at ~2 w0 (plus the higher harmonics' multiples), so the chord error
 * is ~(h^2/8)|b''| ~ 1e-6 of |B|: measured over an orbit at 10 Hz, max 0.07 nT (1.3e-4 deg),
 * RMS 0.02 nT, against the model's own 56 nT RMS truncation.  Knot times depend only on the
 * input time, so the output stays a deterministic function of the input sequence. */
#define EST_FIELD_KNOT_US 1000000ULL /* [us] */
#define EST_GYRO_MAX 1.0f     /* [rad/s] above this the gyro sample is not trusted (57 deg/s) */
/* [T] a magnetometer reading above this is no geomagnetic field (Earth's surface: < 70 uT) */
#define EST_MAG_MAX_T 1.0e-3f
/* [-] a sun-sensor vector shorter than this carries no direction (the sensor reports a unit
 * vector when it sees the sun) */
#define EST_SUN_NORM_MIN 1.0e-3f
/* [rad] below this rotation per step the quaternion increment is taken to first order
 * (sinf(x)/x loses nothing there, and a near-zero |w| is not divided by) */
#define EST_DQ_SMALL_RAD 1.0e-6f
/* [-] rate-noise variance factor while no gyro sample came: the held rate is not measured */
#define EST_GYRO_HOLD_VAR_FACTOR 100.0f
/* [s] the update interval assumed for the field-model error when a cycle has none (dt = 0:
 * first cycle, or after a gap): the nominal 10 Hz cycle */
#define EST_DT_NOMINAL_S 0.1f

static bool pos_finite(float x)
{
    return adcs_isfinitef(x) && x > 0.0f;
}

AdcsStatus est_params_check(const EstParams *p)
{
    if (p == NULL) {
        return ADCS_E_PARAM;
    }
    AdcsStatus st = est_orbit_params_check(&p->orbit);
    if (st != ADCS_OK) {
        return st;
    }
    st = est_field_params_check(&p->field);
    if (st != ADCS_OK) {
        return st;
    }
    if (!pos_finite(p->sigma_mag_T) || !adcs_isfinitef(p->sigma_mag_model_T) ||
        p->sigma_mag_model_T < 0.0f || !adcs_isfinitef(p->tau_mag_model_s) ||
        p->tau_mag_model_s < 0.0f || !pos_finite(p->sigma_sun_rad) ||
        !pos_finite(p->sigma_gyro_arw) || !adcs_isfinitef(p->sigma_gyro_rrw) ||
        p->sigma_gyro_rrw < 0.0f || !pos_finite(p->sigma_att0_rad) ||
        !pos_finite(p->sigma_bias0_rad_s) || !pos_finite(p->gate_chi2) ||
        !adcs_isfinitef(p->gate_warmup_s) || p->gate_warmup_s < 0.0f ||
        !pos_finite(p->mag_min_T) || !pos_finite(p->dt_max_s) ||
        !pos_finite(p->triad_min_sin) || p->triad_min_sin >= 1.0f ||
        !pos_finite(p->valid_sigma_att_rad) ||
        !(p->diverge_sigma_att_rad > p->valid_sigma_att_rad) ||
        !adcs_isfinitef(p->diverge_sigma_att_rad) || p->diverge_rejects == 0u) {
        return ADCS_E_PARAM;
    }
    if (p->sigma_att0_rad > 1.0f || p->sigma_bias0_rad_s > 0.1f || p->dt_max_s > 60.0f) {
        return ADCS_E_RANGE;
    }
    return ADCS_OK;
}

static void set_cov(EstState *s, float sig_att, float sig_bias)
{
    memset(s->P, 0, sizeof s->P);
    for (int k = 0; k < 3; k++) {
        s->P[k][k] = sig_att * sig_att;
        s->P[k + 3][k + 3] = sig_bias * sig_bias;
    }
}

AdcsStatus estimator_reset(EstState *s, const EstParams *p)
{
    if (s == NULL) {
        return ADCS_E_PARAM;
    }
    memset(s, 0, sizeof *s);
    s->q_BN = q_identity();
    if (p == NULL) {
        s->faults |= EST_FAULT_ORBIT;
        return ADCS_E_PARAM;
    }
    set_cov(s, p->sigma_att0_rad, p->sigma_bias0_rad_s);
    AdcsStatus st = est_orbit_reset(&s->orbit, &p->orbit);
    if (st != ADCS_OK) {
        s->faults |= EST_FAULT_ORBIT;
    }
    return st;
}

AdcsStatus estimator_set_attitude(EstState *s, const EstParams *p, Quatf q_BN, float sigma_att_rad)
{
    if (s == NULL || p == NULL) {
        return ADCS_E_PARAM;
    }
    if (!pos_finite(sigma_att_rad) || sigma_att_rad > 1.0f) {
        return ADCS_E_RANGE;
    }
    Quatf qn;
    if (q_normalize(q_BN, &qn) != ADCS_OK) {
        return ADCS_E_NONFINITE;
    }
    s->q_BN = qn;
    memset(s->P, 0, sizeof s->P);
    for (int k = 0; k < 3; k++) {
        s->P[k][k] = sigma_att_rad * sigma_att_rad;
        s->P[k + 3][k + 3] = p->sigma_bias0_rad_s * p->sigma_bias0_rad_s;
    }
    s->initialized = true;
    s->t_since_init_s = 0.0f;
    s->cnt.inits++;
    s->cnt.consec_rejects = 0u;
    return ADCS_OK;
}

/* Covariance propagation with Phi = [[F, -dt I], [0, I]] by 3x3 blocks:
 * A' = F A F^T - dt (F C + (F C)^T) + dt^2 D + Q11, C' = F C - dt D + Q12, D' = D + Q22. */
static void propagate_cov(float P[EST_NX][EST_NX], Mat3f F, float dt, float q11, float q12,
                          float q22)
{
    Mat3f A, C, D;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            A.m[i][j] = P[i][j];
            C.m[i][j] = P[i][j + 3];
            D.m[i][j] = P[i + 3][j + 3];
        }
    }
    Mat3f FC = m3_mul(F, C);
    Mat3f FAFt = m3_mul(m3_mul(F, A), m3_transpose(F));
    for (int i = 0; i < 3; i++) {
        for (int j = i; j < 3; j++) {
            float a = FAFt.m[i][j] - dt * (FC.m[i][j] + FC.m[j][i]) + dt * dt * D.m[i][j];
            float d = D.m[i][j];
            if (i == j) {
                a += q11;
                d += q22;
            }
            P[i][j] = P[j][i] = a;
            P[i + 3][j + 3] = P[j + 3][i + 3] = d;
        }
    }
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            float c = FC.m[i][j] - dt * D.m[i][j] + ((i == j) ? q12 : 0.0f);
            P[i][j + 3] = c;
            P[j + 3][i] = c;
        }
    }
}

/* One vector measurement: unit m_B of unit reference ref_N, isotropic sigma [rad]. */
typedef struct {
    Vec3f m_B;
    Vec3f ref_N;
    float sigma;
} VecMeas;

/* Mahalanobis^2 of the innovation with the prior state and covariance of this cycle:
 * d^2 = r^T (H A H^T + var I)^-1 r, A = attitude block, H = [pred x].  Both vectors are
 * gated against the same prior, so the first update cannot make the second look wrong. */
static float gate_d2(const EstState *s, const VecMeas *z)
{
    Vec3f pred = m3_mulv(q_to_dcm(s->q_BN), z->ref_N);
    Vec3f r = v3_sub(z->m_B, pred);
    Mat3f H = m3_skew(pred), A;
    for (int i = 0; i < 3; i++) {
        for (int j = 0; j < 3; j++) {
            A.m[i][j] = s->P[i][j];
        }
    }
    Mat3f S = m3_mul(m3_mul(H, A), m3_transpose(H));
    for (int k = 0; k < 3; k++) {
        S.m[k][k] += z->sigma * z->sigma;
    }
    Mat3f Si;
    if (m3_inverse(S, &Si) != ADCS_OK) {
        return 1.0e30f;
    }
    float d2 = v3_dot(r, m3_mulv(Si, r));
    return adcs_isfinitef(d2) ? d2 : 1.0e30f;
}

static void apply_correction(EstState *s, const float dx[EST_NX])
{
    Quatf dq = {{1.0f, 0.5f * dx[0], 0.5f * dx[1], 0.5f * dx[2]}};
    Quatf q = q_mul(s->q_BN, dq);
    (void)q_normalize(q, &s->q_BN);
    s->bias_B = v3_add(s->bias_B, v3_make(dx[3], dx[4], dx[5]));
}

/* Three sequential scalar updates (the components of m_B), no matrix inverse; P downdated
 * by the symmetric rank-1 form P -= (P h)(P h)^T / s written to both triangles, so P stays
 * exactly symmetric.  The correction is applied at the end (the next vector is then
 * linearized about the corrected attitude). */
static void vector_update(EstState *s, const VecMeas *z)
{
    Vec3f pred = m3_mulv(q_to_dcm(s->q_BN), z->ref_N);
    Mat3f H = m3_skew(pred); /* d m_B / d dtheta */
    float var = z->sigma * z->sigma;
    float dx[EST_NX] = {0};
    for (int k = 0; k < 3; k++) {
        float h[3] = {H.m[k][0], H.m[k][1], H.m[k][2]};
        float ph[EST_NX];
        for (int i = 0; i < EST_NX; i++) {
            ph[i] = s->P[i][0] * h[0] + s->P[i][1] * h[1] + s->P[i][2] * h[2];
        }
        float sk = h[0] * ph[0] + h[1] * ph[1] + h[2] * ph[2] + var;
        float innov = z->m_B.v[k] - pred.v[k] - (h[0] * dx[0] + h[1] * dx[1] + h[2] * dx[2]);
        float inv_s = 1.0f / sk;
        for (int i = 0; i < EST_NX; i++) {
            dx[i] += ph[i] * inv_s * innov;
        }
        for (int i = 0; i < EST_NX; i++) {
            for (int j = i; j < EST_NX; j++) {
                float v = s->P[i][j] - ph[i] * ph[j] * inv_s;
                s->P[i][j] = v;
                s->P[j][i] = v;
            }
        }
    }
    apply_correction(s, dx);
}

static bool state_finite(const EstState *s)
{
    for (int k = 0; k < 4; k++) {
        if (!adcs_isfinitef(s->q_BN.q[k])) {
            return false;
        }
    }
    if (!v3_is_finite(s->bias_B)) {
        return false;
    }
    for (int i = 0; i < EST_NX; i++) {
        for (int j = 0; j < EST_NX; j++) {
            if (!adcs_isfinitef(s->P[i][j])) {
                return false;
            }
        }
    }
    return true;
}

static float max_att_var(const EstState *s)
{
    float v = s->P[0][0];
    v = (s->P[1][1] > v) ? s->P[1][1] : v;
    return (s->P[2][2] > v) ? s->P[2][2] : v;
}

/* Exact model field [T], Earth-fixed, at on-board time t_us. */
static AdcsStatus field_exact_E(const EstState *s, const EstParams *p, uint64_t t_us, Vec3f *b_E)
{
    EstOrbitOutput o;
    AdcsStatus st = est_orbit_update(&s->orbit, &p->orbit, t_us, &o);
    if (st != ADCS_OK) {
        *b_E = v3_zero();
        return st;
    }
    return est_field_eval_E(&p->field, est_decimal_year(o.t_j2000_us), o.r_E, b_E);
}

/* Model field [T], Earth-fixed, at the cycle's time: linear between the exact knots around it
 * (one new knot per EST_FIELD_KNOT_US; the other slides over).  A knot that cannot be
 * evaluated falls back to the exact value at the cycle's own orbit sample. */
static AdcsStatus field_model_E(EstState *s, const EstParams *p, uint64_t t_us,
                                const EstOrbitOutput *orb, Vec3f *b_E)
{
    uint64_t ka = (t_us / EST_FIELD_KNOT_US) * EST_FIELD_KNOT_US;
    bool ok = true;
    if (!s->field_ready || s->field_knot_t_us[0] != ka) {
        if (s->field_ready && s->field_knot_t_us[1] == ka) {
            s->field_knot_t_us[0] = ka;
            s->field_knot_b_E[0] = s->field_knot_b_E[1];
        } else {
            s->field_knot_t_us[0] = ka;
            ok = field_exact_E(s, p, ka, &s->field_knot_b_E[0]) == ADCS_OK;
        }
        s->field_knot_t_us[1] = ka + EST_FIELD_KNOT_US;
        ok = ok && field_exact_E(s, p, ka + EST_FIELD_KNOT_US, &s->field_knot_b_E[1]) == ADCS_OK;
        s->field_ready = ok;
    }
    if (!s->field_ready) {
        return est_field_eval_E(&p->field, est_decimal_year(orb->t_j2000_us), orb->r_E, b_E);
    }
    float w = (float)(t_us - ka) / (float)EST_FIELD_KNOT_US;
    *b_E = v3_add(s->field_knot_b_E[0],
                  v3_scale(v3_sub(s->field_knot_b_E[1], s->field_knot_b_E[0]), w));
    return ADCS_OK;
}

/* Models: orbit -> field and sun in N.  Returns whether the orbit and the field model could
 * be evaluated. */
static bool models_step(EstState *s, const EstParams *p, uint64_t t_us, EstOrbitOutput *orb, Vec3f *b_N,
                        Vec3f *s_N, bool *eclipse)
{
    bool orbit_ok = est_orbit_update(&s->orbit, &p->orbit, t_us, orb) == ADCS_OK;
    *b_N = v3_zero();
    *s_N = v3_zero();
    *eclipse = false;
    if (orbit_ok) {
        Vec3f b_E;
        orbit_ok = field_model_E(s, p, t_us, orb, &b_E) == ADCS_OK;
        *b_N = m3_tmulv(orb->dcm_EN, b_E);
        /* The sun moves ~1 deg/day: re-evaluated once a minute (0.0007 deg), not each cycle. */
        int64_t since = orb->t_j2000_us - s->sun_t_j2000_us;
        if (!s->sun_ready || since > EST_SUN_REFRESH_US || since < -EST_SUN_REFRESH_US) {
            s->sun_N = est_sun_dir_N(orb->t_j2000_us);
            s->sun_t_j2000_us = orb->t_j2000_us;
            s->sun_ready = true;
        }
        *s_N = s->sun_N;
        *eclipse = est_sun_eclipse(orb->r_N, *s_N);
    }
    return orbit_ok;
}

/* The cycle's usable measurements: unit vectors in B and which inputs passed. */
typedef struct {
    Vec3f m_B, su_B;
    bool mag_ok, sun_ok, gyro_ok;
} EstMeas;

/* Inputs: validity bit, finiteness, usable norm.  A good gyro sample is kept for the next
 * cycles (the rate is held when one is missing). */
static void inputs_step(EstState *s, const EstParams *p, const EstInput *in, bool eclipse, EstMeas *z)
{
    z->mag_ok = z->sun_ok = z->gyro_ok = false;
    z->m_B = z->su_B = v3_zero();
    if (in->valid & EST_IN_MAG) {
        float n = v3_norm(in->mag_B);
        if (v3_is_finite(in->mag_B) && n >= p->mag_min_T && n < EST_MAG_MAX_T) {
            z->mag_ok = v3_normalize(in->mag_B, &z->m_B) == ADCS_OK;
        } else {
            s->cnt.input_bad++;
        }
    }
    if (in->valid & EST_IN_SUN) {
        if (v3_is_finite(in->sun_B) && v3_norm(in->sun_B) > EST_SUN_NORM_MIN) {
            z->sun_ok = !eclipse && v3_normalize(in->sun_B, &z->su_B) == ADCS_OK;
        } else {
            s->cnt.input_bad++;
        }
    }
    if (in->valid & EST_IN_GYRO) {
        if (v3_is_finite(in->gyro_B) && v3_norm(in->gyro_B) < EST_GYRO_MAX) {
            z->gyro_ok = true;
            s->gyro_last_B = in->gyro_B;
            s->have_gyro = true;
        } else {
            s->cnt.input_bad++;
        }
    }
}

/* Time: only from the input.  The step dt [s] since the previous cycle (0 on the first one,
 * a repeated or earlier time, or a gap too long to propagate over, which also drops the
 * filter back to TRIAD).  ADCS_E_STALE when time did not advance. */
static AdcsStatus time_step(EstState *s, const EstParams *p, uint64_t t_us, float *dt)
{
    *dt = 0.0f;
    if (!s->primed) {
        s->primed = true;
        s->t_prev_us = t_us;
    } else if (t_us <= s->t_prev_us) {
        s->cnt.time_bad++;
        return ADCS_E_STALE;
    } else {
        uint64_t dt_us = t_us - s->t_prev_us;
        s->t_prev_us = t_us;
        *dt = est_u64_to_f(dt_us) * 1.0e-6f;
        if (*dt > p->dt_max_s) {
            /* Too long to trust the propagation: start again from TRIAD. */
            s->cnt.time_bad++;
            s->faults |= EST_FAULT_TIME_GAP;
            s->initialized = false;
            *dt = 0.0f;
        }
    }
    return ADCS_OK;
}

/* Initialization from TRIAD (sun and field both seen, the orbit known); q_BN kept when it
 * fails. */
static void triad_init(EstState *s, const EstParams *p, const EstMeas *z, Vec3f s_N, Vec3f b_N)
{
    Quatf q_save = s->q_BN;
    /* Sun first: it is the more accurate direction (0.5 deg vs field model). */
    Mat3f dcm_BN;
    Vec3f bN_u;
    (void)v3_normalize(b_N, &bN_u);
    if (est_triad(z->su_B, z->m_B, s_N, bN_u, p->triad_min_sin, &dcm_BN) == ADCS_OK &&
        q_from_dcm(dcm_BN, &s->q_BN) == ADCS_OK) {
        set_cov(s, p->sigma_att0_rad, p->sigma_bias0_rad_s);
        s->initialized = true;
        s->t_since_init_s = 0.0f;
        s->cnt.inits++;
        s->cnt.consec_rejects = 0u;
    } else {
        s->q_BN = q_save;
        s->cnt.triad_fail++;
    }
}

/* The attitude increment of a constant body rate w [rad/s] over dt [s]: a rotation by
 * |w| dt about w (first order below EST_DQ_SMALL_RAD). */
static Quatf rate_increment(Vec3f w, float dt)
{
    float wn = v3_norm(w);
    float half = 0.5f * wn * dt;
    if (wn * dt > EST_DQ_SMALL_RAD) {
        float k = sinf(half) / wn;
        return (Quatf){{cosf(half), k * w.v[0], k * w.v[1], k * w.v[2]}};
    }
    return (Quatf){{1.0f, 0.5f * dt * w.v[0], 0.5f * dt * w.v[1], 0.5f * dt * w.v[2]}};
}

/* MEKF propagation over dt with the (held) gyro rate less the bias. */
static void propagate(EstState *s, const EstParams *p, float dt, bool gyro_ok)
{
    Vec3f w = s->have_gyro ? v3_sub(s->gyro_last_B, s->bias_B) : v3_zero();
    Quatf dq = rate_increment(w, dt);
    (void)q_normalize(q_mul(s->q_BN, dq), &s->q_BN);
    Mat3f F = q_to_dcm(dq); /* exact error-state rotation over the step */
    float v2 = p->sigma_gyro_arw * p->sigma_gyro_arw;
    float u2 = p->sigma_gyro_rrw * p->sigma_gyro_rrw;
    /* Without a gyro sample the rate is held: treat the hold as extra rate noise. */
    if (!gyro_ok) {
        v2 *= EST_GYRO_HOLD_VAR_FACTOR;
    }
    propagate_cov(s->P, F, dt, v2 * dt + u2 * dt * dt * dt / 3.0f, -0.5f * u2 * dt * dt, u2 * dt);
}

/* [rad] The magnetometer's direction sigma for a model field of norm bn [T] at update
 * interval dt [s] (0: the nominal cycle). */
static float mag_sigma_rad(const EstParams *p, float bn, float dt)
{
    /* The field-model error is not white: it is correlated over tau along the orbit,
     * so at 10 Hz it must not average down like sensor noise.  Its equivalent white
     * variance at the update interval dt is sigma_c^2 * 2 tau / dt (first-order
     * Gauss-Markov), which keeps the covariance consistent (see test_mekf NEES). */
    float dtu = (dt > 0.0f) ? dt : EST_DT_NOMINAL_S;
    float kc = 2.0f * p->tau_mag_model_s / dtu;
    kc = (kc < 1.0f) ? 1.0f : kc;
    return adcs_sqrtf(p->sigma_mag_T * p->sigma_mag_T + kc * p->sigma_mag_model_T * p->sigma_mag_model_T) / bn;
}

/* One gated vector update; the counters say whether it was used. */
static void use_or_gate(EstState *s, const VecMeas *z, bool gated, uint32_t *n_used, uint32_t *n_gated)
{
    if (gated) {
        (*n_gated)++;
        s->cnt.consec_rejects++;
    } else {
        vector_update(s, z);
        (*n_used)++;
        s->cnt.consec_rejects = 0u;
    }
}

/* The field and sun updates, both gated against this cycle's prior. */
static void measurement_updates(EstState *s, const EstParams *p, float dt, const EstMeas *z, bool orbit_ok,
                                Vec3f s_N, Vec3f b_N)
{
    VecMeas zm = {z->m_B, v3_zero(), 0.0f}, zs = {z->su_B, s_N, p->sigma_sun_rad};
    bool use_m = z->mag_ok && orbit_ok, use_s = z->sun_ok && orbit_ok;
    if (use_m) {
        float bn = v3_norm(b_N);
        (void)v3_normalize(b_N, &zm.ref_N);
        zm.sigma = mag_sigma_rad(p, bn, dt);
    }
    /* After an initialization the linearization error of a large initial error would
     * make the gate reject good data: the gate is enforced only after a warm-up. */
    bool enforce = s->t_since_init_s >= p->gate_warmup_s;
    bool gated_m = use_m && enforce && gate_d2(s, &zm) > p->gate_chi2;
    bool gated_s = use_s && enforce && gate_d2(s, &zs) > p->gate_chi2;
    if (use_m) {
        use_or_gate(s, &zm, gated_m, &s->cnt.mag_used, &s->cnt.mag_gated);
    }
    if (use_s) {
        use_or_gate(s, &zs, gated_s, &s->cnt.sun_used, &s->cnt.sun_gated);
    }
}

/* One cycle of the initialized filter: propagate, update, floor the variances. */
static void filter_step(EstState *s, const EstParams *p, float dt, const EstMeas *z, bool orbit_ok,
                        Vec3f s_N, Vec3f b_N)
{
    if (!z->gyro_ok) {
        s->cnt.gyro_missing++;
    }
    if (dt > 0.0f) {
        propagate(s, p, dt, z->gyro_ok);
    }
    measurement_updates(s, p, dt, z, orbit_ok, s_N, b_N);
    s->t_since_init_s += dt;
    for (int k = 0; k < EST_NX; k++) {
        if (s->P[k][k] < EST_P_FLOOR) {
            s->P[k][k] = EST_P_FLOOR;
        }
    }
}

static void fill_outputs(const EstState *s, const EstParams *p, const EstOrbitOutput *orb, bool orbit_ok,
                         Vec3f b_N, Vec3f s_N, bool eclipse, EstOutput *out)
{
    Mat3f dcm_BN = q_to_dcm(s->q_BN);
    Mat3f dcm_BO = m3_mul(dcm_BN, m3_transpose(orb->dcm_ON));
    out->q_BN = s->q_BN;
    out->dcm_BO = dcm_BO;
    if (q_from_dcm(dcm_BO, &out->q_BO) != ADCS_OK) {
        out->q_BO = q_identity();
    }
    Vec3f w_BN = s->have_gyro ? v3_sub(s->gyro_last_B, s->bias_B) : v3_zero();
    out->omega_BN_B = w_BN;
    out->omega_BO_B = v3_sub(w_BN, m3_mulv(dcm_BO, orb->omega_ON_O));
    out->bias_B = s->bias_B;
    for (int k = 0; k < EST_NX; k++) {
        out->sigma[k] = adcs_sqrtf(s->P[k][k]);
    }
    out->b_N_T = b_N;
    out->b_O_T = m3_mulv(orb->dcm_ON, b_N);
    out->sun_O = m3_mulv(orb->dcm_ON, s_N);
    out->omega_ON_O = orb->omega_ON_O;
    out->u_rad = orb->u_rad;
    out->eclipse = eclipse;
    out->faults = s->faults;
    out->cnt = s->cnt;
    out->valid = s->initialized && orbit_ok && s->have_gyro &&
                 (s->faults & (EST_FAULT_DIVERGED | EST_FAULT_ORBIT | EST_FAULT_NUMERIC)) == 0u &&
                 max_att_var(s) < p->valid_sigma_att_rad * p->valid_sigma_att_rad;
}

AdcsStatus estimator_update(EstState *s, const EstParams *p, const EstInput *in, EstOutput *out)
{
    if (out == NULL) {
        return ADCS_E_PARAM;
    }
    memset(out, 0, sizeof *out);
    out->q_BO = out->q_BN = q_identity();
    out->dcm_BO = m3_identity();
    if (s == NULL || p == NULL || in == NULL) {
        return ADCS_E_PARAM;
    }
    s->cnt.cycles++;
    AdcsStatus result = ADCS_OK;

    EstOrbitOutput orb;
    Vec3f b_N, s_N;
    bool eclipse;
    bool orbit_ok = models_step(s, p, in->t_us, &orb, &b_N, &s_N, &eclipse);
    if (!orbit_ok) {
        s->faults |= EST_FAULT_ORBIT;
        result = ADCS_E_STATE;
    }
    if (eclipse) {
        s->cnt.eclipse_cycles++;
    }
    EstMeas z;
    inputs_step(s, p, in, eclipse, &z);
    float dt;
    if (time_step(s, p, in->t_us, &dt) != ADCS_OK) {
        result = ADCS_E_STALE;
    }

    /* Roll-back copy: a numerical accident must not corrupt the state. */
    Quatf q_save = s->q_BN;
    Vec3f b_save = s->bias_B;
    float P_save[EST_NX][EST_NX];
    memcpy(P_save, s->P, sizeof P_save);

    if (!s->initialized) {
        if (z.mag_ok && z.sun_ok && orbit_ok) {
            triad_init(s, p, &z, s_N, b_N);
        }
    } else {
        filter_step(s, p, dt, &z, orbit_ok, s_N, b_N);
    }

    if (!state_finite(s)) {
        s->q_BN = q_save;
        s->bias_B = b_save;
        memcpy(s->P, P_save, sizeof P_save);
        s->faults |= EST_FAULT_NUMERIC;
        result = ADCS_E_NONFINITE;
    }
    if (s->initialized &&
        (max_att_var(s) > p->diverge_sigma_att_rad * p->diverge_sigma_att_rad ||
         s->cnt.consec_rejects >= p->diverge_rejects)) {
        s->faults |= EST_FAULT_DIVERGED;
    }

    fill_outputs(s, p, &orb, orbit_ok, b_N, s_N, eclipse, out);
    if (result == ADCS_OK && !out->valid) {
        result = s->initialized ? ADCS_E_INVALID : ADCS_E_STATE;
    }
    return result;
}
