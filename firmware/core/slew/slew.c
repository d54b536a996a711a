/** @file slew.c  @brief Eigenaxis wheel slew with nonzero initial momentum (paper 001). */
#include "core/slew/slew.h"

#include <math.h>
#include <string.h>

/* Below this angle [rad] the slew is already done: no plan needed. */
#define SLEW_PHI_EPS 1.0e-7f
/* |H0 component normal to e| [N*m*s] below which the xi1 direction is arbitrary. */
#define SLEW_H0_PLANE_EPS 1.0e-6f
/* Smallest acceleration voltage fraction tried by the re-plan. */
#define SLEW_FRAC_MIN 0.01f
/* Series switch-over for the cancellation-prone helpers below. */
#define SLEW_SERIES_X 0.05f
/* Largest coast rate as a fraction of the asymptotic rate w_inf. */
#define SLEW_X_MAX 0.999f
/* Relative slack on the voltage limit for float rounding of f U_ms itself. */
#define SLEW_U_SLACK 1.0e-5f


/* x - (1 - e^-x) = x + expm1(-x), accurate for small x (angle of the first-order rise). */
static float xm1e(float x)
{
    if (x < SLEW_SERIES_X) {
        return x * x * (0.5f - x * (1.0f / 6.0f - x * (1.0f / 24.0f - x * (1.0f / 120.0f))));
    }
    return x + expm1f(-x);
}

/* -ln(1 - x) - x, 0 <= x < 1. */
static float lnm(float x)
{
    if (x < SLEW_SERIES_X) {
        return x * x * (0.5f + x * (1.0f / 3.0f + x * (0.25f + x * 0.2f)));
    }
    return -log1pf(-x) - x;
}

/* x - ln(1 + x), x >= 0. */
static float lnp(float x)
{
    if (x < SLEW_SERIES_X) {
        return x * x * (0.5f - x * (1.0f / 3.0f - x * (0.25f - x * 0.2f)));
    }
    return x - log1pf(x);
}

static Vec3f v3_hadamard(Vec3f a, Vec3f b)
{
    return v3_make(a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2]);
}

static bool pos_finite(float x) { return adcs_isfinitef(x) && x > 0.0f; }

AdcsStatus slew_params_check(const SlewParams *p)
{
    if (p == NULL) {
        return ADCS_E_PARAM;
    }
    if (!pos_finite(p->wheel_inertia) || !pos_finite(p->speed_gain) ||
        !pos_finite(p->motor_tau_s) || !pos_finite(p->u_max_V) || !pos_finite(p->rate_max) ||
        !pos_finite(p->wheel_speed_max) || !pos_finite(p->cycle_dt_s) ||
        !adcs_isfinitef(p->accel_min_s) || p->accel_min_s < 0.0f ||
        !pos_finite(p->att_err_max) || !pos_finite(p->done_att_rad) ||
        !pos_finite(p->done_rate)) {
        return ADCS_E_PARAM;
    }
    if (!adcs_isfinitef(p->hdot_max) || p->hdot_max < 0.0f) {
        return ADCS_E_PARAM;
    }
    if (!adcs_isfinitef(p->u_margin) || p->u_margin < 0.0f || p->u_margin >= 0.9f) {
        return ADCS_E_PARAM;
    }
    if ((p->brake != (uint8_t)SLEW_BRAKE_MIRRORED && p->brake != (uint8_t)SLEW_BRAKE_BANG) ||
        p->rotor_coupling > 1u || p->rate_mean > 1u) {
        return ADCS_E_PARAM;
    }
    if (!pos_finite(p->k_rate) || p->k_rate > 1.0f || !adcs_isfinitef(p->k_att) ||
        p->k_att < 0.0f) {
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

/* ---- group I profile ---------------------------------------------------------------- */

/* Scalar profile on segment seg (0 accel, 1 coast, 2 brake, 3 after) at absolute time t. */
static void profile_seg(const SlewPlan *pl, int seg, float t, float *phi, float *phid,
                        float *phidd)
{
    const float tg = pl->tau, wi = pl->w_inf;
    if (seg == 0) {
        float x = t / tg;
        float em1 = -expm1f(-x); /* 1 - e^-x */
        *phid = wi * em1;
        *phidd = wi * (1.0f - em1) / tg;
        *phi = wi * tg * xm1e(x);
    } else if (seg == 1) {
        *phid = pl->w_c;
        *phidd = 0.0f;
        *phi = pl->phi_a + pl->w_c * (t - pl->t1);
    } else if (seg == 2) {
        if (pl->brake == (uint8_t)SLEW_BRAKE_MIRRORED) {
            float r = pl->T - t;
            if (r < 0.0f) {
                r = 0.0f;
            }
            float x = r / tg;
            float em1 = -expm1f(-x);
            *phid = wi * em1;
            *phidd = -wi * (1.0f - em1) / tg;
            *phi = pl->phi0 - wi * tg * xm1e(x);
        } else {
            float s = t - pl->t2;
            float e = expf(-s / tg);
            float tb = pl->T - pl->t2;
            *phid = -wi + (pl->w_c + wi) * e;
            *phidd = -(pl->w_c + wi) * e / tg;
            *phi = pl->phi0 - (tg * (*phid) - wi * (tb - s));
        }
    } else {
        *phi = pl->phi0;
        *phid = 0.0f;
        *phidd = 0.0f;
    }
}

/* Full reference (all groups, voltages) on a given segment. */
static void eval_seg(const SlewPlan *pl, int seg, float t, SlewRef *r)
{
    float phi, phid, phidd;
    profile_seg(pl, seg, t, &phi, &phid, &phidd);
    r->phi = phi;
    r->phi_dot = phid;
    r->phi_ddot = phidd;
    r->segment = seg;
    r->omega_B = v3_scale(pl->e_B, phid);

    /* Group I: I w + H_I = 0. */
    Vec3f h1 = v3_scale(pl->ie_B, -phid);
    Vec3f h1d = v3_scale(pl->ie_B, -phidd);
    /* Groups II and III, (2.12)-(2.13), in xi then back with R (R^-1 = R^T). */
    float c = cosf(phi), sn = sinf(phi), a = pl->h0_xi.v[0];
    Vec3f gam = v3_make(pl->r_xi.m[0][0], pl->r_xi.m[1][0], pl->r_xi.m[2][0]);
    Vec3f mu = v3_make(pl->r_xi.m[0][2], pl->r_xi.m[1][2], pl->r_xi.m[2][2]);
    Vec3f h2 = v3_scale(mu, a * sn);
    Vec3f h3 = v3_scale(gam, a * (c - 1.0f));
    Vec3f h2d = v3_scale(mu, a * c * phid);
    Vec3f h3d = v3_scale(gam, -a * sn * phid);

    r->h_grp_B[0] = h1;
    r->h_grp_B[1] = h2;
    r->h_grp_B[2] = h3;
    r->h_B = v3_add(v3_add(pl->h0_B, h1), v3_add(h2, h3));
    r->hdot_B = v3_add(h1d, v3_add(h2d, h3d));
    /* The motor also accelerates the rotor with the body: I_M (Omega' + w'_s). */
    r->tau_motor_B = r->hdot_B;
    if (pl->rotor_coupling != 0u) {
        r->tau_motor_B = v3_add(r->hdot_B, v3_scale(pl->e_B, pl->wheel_inertia * phidd));
    }
    /* Exact inverse of (2.3). */
    r->u_ff_V = v3_scale(v3_add(v3_scale(r->tau_motor_B, pl->tau), r->h_B), 1.0f / pl->mu_im);
}

static int seg_of(const SlewPlan *pl, float t)
{
    if (t >= pl->T) {
        return 3;
    }
    if (t < pl->t1) {
        return 0;
    }
    if (t < pl->t2) {
        return 1;
    }
    return 2;
}

/* Before the start (or a non-finite t): the start state. */
static float ref_time(float t) { return (!adcs_isfinitef(t) || t < 0.0f) ? 0.0f : t; }

void slew_reference(const SlewPlan *plan, float t, SlewRef *ref)
{
    t = ref_time(t);
    eval_seg(plan, seg_of(plan, t), t, ref);
}

/* phi(t) alone: the group I profile, without the other groups and the voltages. */
static float reference_phi(const SlewPlan *pl, float t)
{
    float phi, phid, phidd;
    t = ref_time(t);
    profile_seg(pl, seg_of(pl, t), t, &phi, &phid, &phidd);
    return phi;
}

Quatf slew_reference_attitude(const SlewPlan *plan, Quatf q_start_BR, float t)
{
    /* The body turns about its own fixed axis: q_B'R = q_BR (x) q_B'B. */
    return q_mul(q_start_BR, q_from_axis_angle(plan->e_B, reference_phi(plan, t)));
}

/* ---- planning ----------------------------------------------------------------------- */

/* Mirrored brake, no coast: w_inf tg xm1e(t1/tg) = phi0/2, monotone in t1 -> bisection. */
static float mirrored_half_time(float wi, float tg, float phi0)
{
    float lo = 0.0f, hi = 0.5f * phi0 / wi + tg;
    for (int k = 0; k < 40; k++) {
        float mid = 0.5f * (lo + hi);
        if (wi * tg * xm1e(mid / tg) < 0.5f * phi0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    return 0.5f * (lo + hi);
}

/* MIRRORED (paper 2.5) timing: x = w_m / w_inf, coast if reaching and leaving w_m takes at
 * most phi0. */
static void profile_mirrored(SlewPlan *pl, float x, float w_m)
{
    const float tg = pl->tau, phi0 = pl->phi0, wi = pl->w_inf;
    float phi_a_cap = (x < 1.0f) ? wi * tg * lnm(x) : phi0; /* angle to reach w_m */
    if (x < 1.0f && 2.0f * phi_a_cap <= phi0) {
        pl->t1 = -tg * log1pf(-x);
        pl->w_c = w_m;
        pl->phi_a = phi_a_cap;
        pl->t2 = pl->t1 + (phi0 - 2.0f * phi_a_cap) / w_m;
        pl->T = pl->t2 + pl->t1;
        pl->flags |= SLEW_PLAN_COAST;
    } else {
        pl->t1 = mirrored_half_time(wi, tg, phi0);
        pl->t2 = pl->t1;
        pl->T = 2.0f * pl->t1;
        pl->w_c = -wi * expm1f(-pl->t1 / tg);
        pl->phi_a = 0.5f * phi0;
    }
}

/* BANG timing: accelerate at +f U_ms to x w_inf, coast, brake at -f U_ms to rest. */
static void profile_bang(SlewPlan *pl, float x, float w_m)
{
    const float tg = pl->tau, phi0 = pl->phi0, wi = pl->w_inf;
    float phi_ab = (x < 1.0f) ? wi * tg * (lnm(x) + lnp(x)) : phi0;
    if (x < 1.0f && phi_ab <= phi0) {
        pl->w_c = w_m;
        pl->flags |= SLEW_PLAN_COAST;
    } else {
        /* -tg w_inf ln(1 - x^2) = phi0 in closed form. */
        x = sqrtf(-expm1f(-phi0 / (tg * wi)));
        pl->w_c = x * wi;
        phi_ab = phi0;
    }
    pl->t1 = -tg * log1pf(-x);
    pl->phi_a = wi * tg * lnm(x);
    pl->t2 = pl->t1 + (phi0 - phi_ab) / pl->w_c;
    pl->T = pl->t2 + tg * log1pf(x);
}

/* Group I timing for acceleration fraction f and rate cap w_m. */
static void build_profile(SlewPlan *pl, float f, float w_m)
{
    float wi = pl->mu_im * f * pl->u_max_full / pl->d_major;
    pl->frac = f;
    pl->w_inf = wi;
    pl->flags &= ~SLEW_PLAN_COAST;
    /* Coast rate as a fraction of the asymptote, capped below 1: a weak motor then coasts
     * at 0.999 w_inf (6.9 T_g into the rise) instead of chasing the asymptote forever. */
    float x = w_m / wi;
    if (x > SLEW_X_MAX) {
        x = SLEW_X_MAX;
        w_m = x * wi;
    }
    if (pl->brake == (uint8_t)SLEW_BRAKE_MIRRORED) {
        profile_mirrored(pl, x, w_m);
    } else {
        profile_bang(pl, x, w_m);
    }
}

/* One sampled reference against the voltage, wheel-speed and torque limits; raises the
 * peaks.  Every axis is looked at (the peaks are reported even when a limit is broken). */
static bool sample_within_limits(const SlewParams *p, const SlewPlan *pl, const SlewRef *r,
                                 float *u_pk, float *w_pk)
{
    bool ok = true;
    for (int i = 0; i < 3; i++) {
        float u = adcs_fabsf(r->u_ff_V.v[i]);
        float w = adcs_fabsf(r->h_B.v[i]) / p->wheel_inertia;
        *u_pk = (u > *u_pk) ? u : *u_pk;
        *w_pk = (w > *w_pk) ? w : *w_pk;
        if (!(u <= pl->u_lim_V * (1.0f + SLEW_U_SLACK)) || !(w <= p->wheel_speed_max) ||
            (p->hdot_max > 0.0f && !(adcs_fabsf(r->tau_motor_B.v[i]) <= p->hdot_max))) {
            ok = false;
        }
    }
    return ok;
}

/* Sample every segment (both ends included); true if within all limits. */
static bool plan_feasible(const SlewParams *p, SlewPlan *pl)
{
    float starts[3] = {0.0f, pl->t1, pl->t2};
    float ends[3] = {pl->t1, pl->t2, pl->T};
    float u_pk = 0.0f, w_pk = 0.0f;
    bool ok = true;
    for (int seg = 0; seg < 3; seg++) {
        float len = ends[seg] - starts[seg];
        if (!(len > 0.0f)) {
            continue;
        }
        for (int k = 0; k < SLEW_PLAN_SAMPLES_PER_SEG; k++) {
            float t = starts[seg] + len * (float)k / (float)(SLEW_PLAN_SAMPLES_PER_SEG - 1);
            SlewRef r;
            eval_seg(pl, seg, t, &r);
            pl->evals++;
            if (!sample_within_limits(p, pl, &r, &u_pk, &w_pk)) {
                ok = false;
            }
        }
    }
    pl->u_peak_V = u_pk;
    pl->speed_peak = w_pk;
    if (pl->t1 < p->accel_min_s) {
        ok = false; /* re-planned with a gentler acceleration (smaller f) */
    }
    return ok;
}

static void plan_hold(SlewPlan *pl, AdcsStatus st)
{
    pl->status = st;
    pl->phi0 = 0.0f;
    pl->frac = 0.0f;
    pl->w_inf = 0.0f;
    pl->w_c = 0.0f;
    pl->t1 = pl->t2 = pl->T = 0.0f;
    pl->phi_a = 0.0f;
}

/* Before any check: a hold about y whose reference evaluates finitely. */
static void plan_init(SlewPlan *pl)
{
    memset(pl, 0, sizeof *pl);
    pl->r_xi = m3_identity();
    pl->e_B = v3_make(0.0f, 1.0f, 0.0f);
    pl->tau = 1.0f;
    pl->mu_im = 1.0f;
}

/* The motor's constants, cached for the reference; u_lim_V keeps the feedback margin. */
static void plan_motor(SlewPlan *pl, const SlewParams *p)
{
    pl->tau = p->motor_tau_s;
    pl->mu_im = p->speed_gain * p->wheel_inertia;
    pl->brake = p->brake;
    pl->rotor_coupling = p->rotor_coupling;
    pl->wheel_inertia = p->wheel_inertia;
    pl->u_max_full = p->u_max_V;
    pl->u_lim_V = p->u_max_V * (1.0f - p->u_margin);
}

/* Finite inputs, then a positive inertia (H0 and the inertia are kept in the plan from the
 * moment they are finite, also when the inertia is refused). */
static AdcsStatus plan_body(SlewPlan *pl, float phi0, Vec3f e_B, Vec3f h0_B, Vec3f inertia_B)
{
    if (!adcs_isfinitef(phi0) || !v3_is_finite(e_B) || !v3_is_finite(h0_B) ||
        !v3_is_finite(inertia_B)) {
        return ADCS_E_NONFINITE;
    }
    pl->h0_B = h0_B;
    pl->inertia_B = inertia_B;
    for (int i = 0; i < 3; i++) {
        if (!(inertia_B.v[i] > 0.0f)) {
            return ADCS_E_RANGE;
        }
    }
    return ADCS_OK;
}

/* Angle (made >= 0: a negative turn is a positive one about -e, at most a full turn) and
 * unit axis (any axis for a turn below SLEW_PHI_EPS). */
static AdcsStatus plan_axis_angle(float *phi0, Vec3f e_B, Vec3f *e)
{
    if (*phi0 < 0.0f) {
        *phi0 = -*phi0;
        e_B = v3_scale(e_B, -1.0f);
    }
    if (*phi0 > 2.0f * ADCS_PI_F) {
        return ADCS_E_RANGE;
    }
    if (v3_normalize(e_B, e) != ADCS_OK) {
        if (*phi0 < SLEW_PHI_EPS) { /* nothing to do, any axis */
            *e = v3_make(0.0f, 0.0f, 1.0f);
        } else {
            return ADCS_E_ZERO;
        }
    }
    return ADCS_OK;
}

/* Torque direction of group I, I e / |I e|, and the major axis s of (2.2) with D. */
static void plan_major_axis(SlewPlan *pl)
{
    pl->ie_B = v3_hadamard(pl->inertia_B, pl->e_B);
    float ie_n = v3_norm(pl->ie_B);
    pl->beta_B = v3_scale(pl->ie_B, 1.0f / ie_n);
    pl->major_axis = 0;
    for (int i = 1; i < 3; i++) {
        if (adcs_fabsf(pl->ie_B.v[i]) > adcs_fabsf(pl->ie_B.v[pl->major_axis])) {
            pl->major_axis = i;
        }
    }
    pl->d_major = adcs_fabsf(pl->ie_B.v[pl->major_axis]);
}

/* xi1 when H0 has no part normal to e: any unit vector normal to e (from the basis axis
 * least aligned with e). */
static Vec3f any_normal(Vec3f e)
{
    int k = 0;
    for (int i = 1; i < 3; i++) {
        if (adcs_fabsf(e.v[i]) < adcs_fabsf(e.v[k])) {
            k = i;
        }
    }
    Vec3f ax = v3_zero();
    ax.v[k] = 1.0f;
    Vec3f n;
    (void)v3_normalize(v3_cross(e, ax), &n);
    return n;
}

/* xi frame: xi2 = e, xi1 = the part of H0 normal to e (so H0_xi1 >= 0, H0_xi3 = 0),
 * xi3 = xi1 x xi2.  Solves (2.10) without the paper's division by v1. */
static void plan_xi_frame(SlewPlan *pl)
{
    const Vec3f e = pl->e_B, h0_B = pl->h0_B;
    Vec3f h_perp = v3_sub(h0_B, v3_scale(e, v3_dot(h0_B, e)));
    Vec3f gam;
    if (v3_norm(h_perp) > SLEW_H0_PLANE_EPS) {
        (void)v3_normalize(h_perp, &gam);
    } else {
        /* H0 along e (or zero): no gyroscopic torque; any xi1 normal to e. */
        gam = any_normal(e);
        pl->flags |= SLEW_PLAN_NO_H0_PLANE;
    }
    Vec3f mu = v3_cross(gam, e);
    for (int i = 0; i < 3; i++) {
        pl->r_xi.m[i][0] = gam.v[i];
        pl->r_xi.m[i][1] = e.v[i];
        pl->r_xi.m[i][2] = mu.v[i];
    }
    pl->h0_xi = m3_tmulv(pl->r_xi, h0_B);
    if ((pl->flags & SLEW_PLAN_NO_H0_PLANE) != 0u) {
        pl->h0_xi.v[0] = 0.0f; /* no normal part by construction */
    }
    pl->h0_xi.v[2] = 0.0f;
}

/* Holding H0 at all must be within the limits: |H0_s| / (mu I_M) <= U_ms (1 - margin) and
 * |H0_s| / I_M <= the wheel speed limit, per wheel (raises u_peak_V). */
static bool plan_h0_holdable(const SlewParams *p, SlewPlan *pl)
{
    for (int i = 0; i < 3; i++) {
        float u = adcs_fabsf(pl->h0_B.v[i]) / pl->mu_im;
        pl->u_peak_V = (u > pl->u_peak_V) ? u : pl->u_peak_V;
        if (!(u <= pl->u_lim_V) ||
            !(adcs_fabsf(pl->h0_B.v[i]) / p->wheel_inertia <= p->wheel_speed_max)) {
            return false;
        }
    }
    return true;
}

/* At rate cap w_m: the full acceleration if feasible, else the largest feasible fraction
 * in [SLEW_FRAC_MIN, 1) by bisection; false if even SLEW_FRAC_MIN breaks a limit. */
static bool plan_at_rate(const SlewParams *p, SlewPlan *pl, float w_m)
{
    build_profile(pl, 1.0f, w_m);
    if (plan_feasible(p, pl)) {
        return true;
    }
    build_profile(pl, SLEW_FRAC_MIN, w_m);
    if (!plan_feasible(p, pl)) {
        return false;
    }
    float lo = SLEW_FRAC_MIN, hi = 1.0f;
    for (int k = 0; k < SLEW_PLAN_BISECT_STEPS; k++) {
        float mid = 0.5f * (lo + hi);
        build_profile(pl, mid, w_m);
        if (plan_feasible(p, pl)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    build_profile(pl, lo, w_m);
    (void)plan_feasible(p, pl); /* refresh the peaks for the chosen f */
    pl->flags |= SLEW_PLAN_REDUCED_ACC;
    return true;
}

/* Re-plan: keep the rate limit, lower f by bisection; if even f_min fails, halve the
 * coast rate and repeat.  Bounded by SLEW_PLAN_MAX_EVALS. */
static bool plan_search(const SlewParams *p, SlewPlan *pl)
{
    float w_m = p->rate_max;
    for (int r = 0; r < SLEW_PLAN_RATE_STEPS; r++) {
        if (r > 0) {
            pl->flags |= SLEW_PLAN_REDUCED_RATE;
        }
        if (plan_at_rate(p, pl, w_m)) {
            return true;
        }
        w_m *= 0.5f;
    }
    return false;
}

/* Checks and geometry, in order: parameters, finite inputs and inertia, angle and axis,
 * major axis and xi frame, holding H0. */
static AdcsStatus plan_geometry(const SlewParams *p, float *phi0, Vec3f e_B, Vec3f h0_B,
                                Vec3f inertia_B, SlewPlan *pl)
{
    AdcsStatus st = slew_params_check(p);
    if (st != ADCS_OK) {
        return st;
    }
    plan_motor(pl, p);
    st = plan_body(pl, *phi0, e_B, h0_B, inertia_B);
    if (st != ADCS_OK) {
        return st;
    }
    Vec3f e;
    st = plan_axis_angle(phi0, e_B, &e);
    if (st != ADCS_OK) {
        return st;
    }
    pl->e_B = e;
    plan_major_axis(pl);
    plan_xi_frame(pl);
    return plan_h0_holdable(p, pl) ? ADCS_OK : ADCS_E_RANGE;
}

AdcsStatus slew_plan(const SlewParams *p, float phi0, Vec3f e_B, Vec3f h0_B, Vec3f inertia_B,
                     SlewPlan *plan)
{
    plan_init(plan);
    AdcsStatus st = plan_geometry(p, &phi0, e_B, h0_B, inertia_B, plan);
    if (st != ADCS_OK || phi0 < SLEW_PHI_EPS) { /* refused, or already there */
        plan_hold(plan, st);
        return st;
    }
    plan->phi0 = phi0;
    if (!plan_search(p, plan)) {
        plan_hold(plan, ADCS_E_RANGE);
        return ADCS_E_RANGE;
    }
    plan->status = ADCS_OK;
    return ADCS_OK;
}

AdcsStatus slew_plan_from_attitude(const SlewParams *p, Quatf q_BR_now, Quatf q_BR_target,
                                   Vec3f wheel_speed, Vec3f inertia_B, SlewPlan *plan)
{
    Quatf qn, qt;
    if (q_normalize(q_BR_now, &qn) != ADCS_OK || q_normalize(q_BR_target, &qt) != ADCS_OK) {
        (void)slew_plan(p, 0.0f, v3_zero(), v3_zero(), inertia_B, plan);
        plan_hold(plan, ADCS_E_NONFINITE);
        return ADCS_E_NONFINITE;
    }
    /* Rotation taking the current body to the target, in current body axes:
     * q_TR = q_BR (x) q_TB  ->  q_TB = conj(q_BR) (x) q_TR. */
    Quatf d = q_mul(q_conj(qn), qt);
    if (d.q[0] < 0.0f) { /* shortest way round */
        for (int k = 0; k < 4; k++) {
            d.q[k] = -d.q[k];
        }
    }
    float vn = adcs_sqrtf(d.q[1] * d.q[1] + d.q[2] * d.q[2] + d.q[3] * d.q[3]);
    float ang = 2.0f * atan2f(vn, d.q[0]);
    Vec3f axis = (vn > 0.0f) ? v3_make(d.q[1] / vn, d.q[2] / vn, d.q[3] / vn) : v3_zero();
    float im = (p != NULL) ? p->wheel_inertia : 0.0f;
    return slew_plan(p, ang, axis, v3_scale(wheel_speed, im), inertia_B, plan);
}

/* ---- tracking ----------------------------------------------------------------------- */

void slew_reset(SlewState *s)
{
    memset(s, 0, sizeof *s);
    s->q_start_BR = q_identity();
}

AdcsStatus slew_start(SlewState *s, const SlewParams *p, const SlewPlan *plan, Quatf q_start_BR,
                      uint64_t t0_us)
{
    slew_reset(s);
    AdcsStatus st = slew_params_check(p);
    if (st != ADCS_OK) {
        return st;
    }
    if (plan == NULL || plan->status != ADCS_OK) {
        return ADCS_E_STATE;
    }
    Quatf q;
    if (q_normalize(q_start_BR, &q) != ADCS_OK) {
        return ADCS_E_NONFINITE;
    }
    s->plan = *plan;
    s->q_start_BR = q;
    s->t0_us = t0_us;
    s->t_prev_us = t0_us;
    s->started = true;
    return ADCS_OK;
}

static float clamp_sat(float u, float umax, bool *sat)
{
    if (u > umax || u < -umax) {
        *sat = true;
    }
    return adcs_clampf(u, -umax, umax);
}

/* Not slewing: hold the wheels where they are (0 V would spin them down and dump their
 * momentum into the body). */
static AdcsStatus update_idle(const SlewParams *p, const SlewInput *in, bool wheels_ok,
                              SlewOutput *out)
{
    const float umax = p->u_max_V;
    for (int i = 0; i < 3; i++) {
        float u = wheels_ok ? in->wheel_speed.v[i] / p->speed_gain : 0.0f;
        out->wheel_voltage_V[i] = adcs_clampf(u, -umax, umax);
    }
    out->status = ADCS_E_STATE;
    return out->status;
}

/* Time went back or did not advance: repeat the last command. */
static bool sample_stale(const SlewState *s, const SlewInput *in)
{
    return in->t_us < s->t_prev_us || (in->t_us == s->t_prev_us && s->n_cycles > 0u);
}

static AdcsStatus update_stale(SlewState *s, SlewOutput *out)
{
    s->n_rejected++;
    s->faults |= SLEW_FAULT_STALE;
    for (int i = 0; i < 3; i++) {
        out->wheel_voltage_V[i] = s->u_prev_V[i];
    }
    out->done = s->done;
    out->faults = s->faults;
    out->status = ADCS_E_STALE;
    return out->status;
}

/* Wheel momentum I_M Omega from the tachometers; without them the plan's momentum
 * (feedforward only), counted, with the cycle's status in *st. */
static Vec3f measured_momentum(SlewState *s, const SlewParams *p, const SlewInput *in,
                               bool wheels_ok, const SlewRef *r0, AdcsStatus *st)
{
    if (wheels_ok) {
        return v3_scale(in->wheel_speed, p->wheel_inertia);
    }
    s->n_degraded++;
    s->faults |= SLEW_FAULT_WHEEL_INV;
    *st = in->wheel_valid ? ADCS_E_NONFINITE : ADCS_E_INVALID;
    if (in->wheel_valid) { /* flagged valid but not finite: a rejected sample */
        s->n_rejected++;
        s->faults |= SLEW_FAULT_NONFINITE;
    }
    return r0->h_B;
}

/* Small rotation of the body relative to the reference attitude at phi (out->att_err_B),
 * returned clamped to att_err_max. */
static Vec3f attitude_error(const SlewState *s, const SlewParams *p, Quatf q_est, float phi,
                            SlewOutput *out)
{
    Quatf q_ref = q_mul(s->q_start_BR, q_from_axis_angle(s->plan.e_B, phi));
    /* q_BR = q_B'R (x) q_BB'  ->  q_BB' = conj(q_B'R) (x) q_BR (body relative to ref). */
    Quatf qe = q_mul(q_conj(q_ref), q_est);
    float sg = (qe.q[0] < 0.0f) ? -2.0f : 2.0f;
    Vec3f th = v3_make(sg * qe.q[1], sg * qe.q[2], sg * qe.q[3]);
    float thn = v3_norm(th);
    out->att_err_B = th;
    if (thn > p->att_err_max) {
        th = v3_scale(th, p->att_err_max / thn);
    }
    return th;
}

/* The reference rate the gyro is compared with.  An integrating gyro's rate is the mean
 * over the last cycle.  Against the instantaneous reference the loop saw the body half a
 * cycle of acceleration late, drove it on and overshot phi'_m by 10 % after the
 * acceleration; compared with the reference's mean over the same cycle, both lag alike. */
static Vec3f reference_rate(const SlewPlan *pl, const SlewParams *p, const SlewRef *r0, float t)
{
    Vec3f w_ref = r0->omega_B;
    if (p->rate_mean != 0u) { /* before the start the reference is at rest */
        float phi_prev = reference_phi(pl, t - p->cycle_dt_s);
        w_ref = v3_scale(pl->e_B, (r0->phi - phi_prev) / p->cycle_dt_s);
    }
    return w_ref;
}

/* The loop tracks the rate command w_c = w_ref - k_att th, held within the slew rate limit
 * so that catching up an attitude lag never drives the body past phi'_m.  Body momentum is
 * K - H: raising H by I (w - w_c) removes that much body rate; k_rate < 1 spreads it over
 * cycles (gyro noise, model error).  Returns that momentum step. */
static Vec3f feedback_momentum(const SlewPlan *pl, const SlewParams *p, Vec3f omega, Vec3f w_ref,
                               Vec3f th)
{
    Vec3f w_c = v3_sub(w_ref, v3_scale(th, p->k_att));
    float wcn = v3_norm(w_c);
    if (wcn > p->rate_max) {
        w_c = v3_scale(w_c, p->rate_max / wcn);
    }
    return v3_scale(v3_hadamard(pl->inertia_B, v3_sub(omega, w_c)), p->k_rate);
}

/* Done: past T with the attitude and rate errors within done_att_rad / done_rate. */
static bool slew_settled(const SlewPlan *pl, const SlewParams *p, float t, const SlewOutput *out)
{
    return t >= pl->T && v3_norm(out->att_err_B) <= p->done_att_rad &&
           v3_norm(out->rate_err_B) <= p->done_rate;
}

/* Attitude and rate feedback with the done test; false (and *dh_fb untouched) if the
 * attitude or the rate is unusable. */
static bool attitude_feedback(SlewState *s, const SlewParams *p, const SlewInput *in,
                              const SlewRef *r0, float t, SlewOutput *out, Vec3f *dh_fb)
{
    const SlewPlan *pl = &s->plan;
    Quatf q_est;
    bool att_ok = in->att_valid && v3_is_finite(in->omega_BR_B) &&
                  q_normalize(in->q_BR, &q_est) == ADCS_OK;
    if (!att_ok) {
        return false;
    }
    Vec3f th = attitude_error(s, p, q_est, r0->phi, out);
    Vec3f w_ref = reference_rate(pl, p, r0, t);
    out->rate_err_B = v3_sub(in->omega_BR_B, w_ref);
    *dh_fb = feedback_momentum(pl, p, in->omega_BR_B, w_ref, th);
    out->feedback = true;
    if (slew_settled(pl, p, t, out)) {
        s->done = true;
    }
    return true;
}

/* Feedforward only this cycle: counted, and the status if the wheels left it OK. */
static void attitude_lost(SlewState *s, const SlewInput *in, AdcsStatus *st)
{
    s->n_degraded++;
    s->faults |= SLEW_FAULT_ATT_INV;
    if (in->att_valid) {
        s->n_rejected++;
        s->faults |= SLEW_FAULT_NONFINITE;
        if (*st == ADCS_OK) {
            *st = ADCS_E_NONFINITE;
        }
    } else if (*st == ADCS_OK) {
        *st = ADCS_E_INVALID;
    }
}

/* Zero-order-hold exact inverse of (2.3): constant U over dt takes H to
 * a H + (1 - a) mu I_M U, a = exp(-dt/T_g); aim at H_meas + dH_ref + dH_fb.  Clamped to
 * +-U_ms (counted), kept for a stale sample. */
static void motor_voltages(SlewState *s, const SlewParams *p, Vec3f h_meas, const SlewRef *r0,
                           const SlewRef *r1, Vec3f dh_fb, SlewOutput *out)
{
    const SlewPlan *pl = &s->plan;
    float g = -pl->mu_im * expm1f(-p->cycle_dt_s / pl->tau);
    /* With rotor coupling the motor must also carry the rotor along with the body. */
    float kc = (pl->rotor_coupling != 0u) ? pl->wheel_inertia : 0.0f;
    bool sat = false;
    for (int i = 0; i < 3; i++) {
        float u = h_meas.v[i] / pl->mu_im +
                  (r1->h_B.v[i] - r0->h_B.v[i] + kc * (r1->omega_B.v[i] - r0->omega_B.v[i]) +
                   dh_fb.v[i]) / g;
        out->wheel_voltage_V[i] = clamp_sat(u, p->u_max_V, &sat);
        s->u_prev_V[i] = out->wheel_voltage_V[i];
    }
    if (sat) {
        s->n_saturated++;
        s->faults |= SLEW_FAULT_SATURATED;
    }
}

AdcsStatus slew_update(SlewState *s, const SlewParams *p, const SlewInput *in, SlewOutput *out)
{
    memset(out, 0, sizeof *out);
    out->status = ADCS_OK;
    if (slew_params_check(p) != ADCS_OK) {
        out->status = ADCS_E_PARAM;
        return out->status;
    }
    bool wheels_ok = in->wheel_valid && v3_is_finite(in->wheel_speed);
    if (!s->started) {
        return update_idle(p, in, wheels_ok, out);
    }
    out->faults = s->faults;
    if (sample_stale(s, in)) {
        return update_stale(s, out);
    }
    s->t_prev_us = in->t_us;
    s->n_cycles++;
    float t = (float)(in->t_us - s->t0_us) * 1.0e-6f;
    out->t_s = t;

    /* The reference now and one cycle ahead (the feedforward's target). */
    SlewRef r0, r1;
    slew_reference(&s->plan, t, &r0);
    slew_reference(&s->plan, t + p->cycle_dt_s, &r1);
    out->phi_ref = r0.phi;

    AdcsStatus st = ADCS_OK;
    Vec3f h_meas = measured_momentum(s, p, in, wheels_ok, &r0, &st);
    Vec3f dh_fb = v3_zero();
    if (!attitude_feedback(s, p, in, &r0, t, out, &dh_fb)) {
        attitude_lost(s, in, &st);
    }
    motor_voltages(s, p, h_meas, &r0, &r1, dh_fb, out);
    out->done = s->done;
    out->faults = s->faults;
    out->status = st;
    return st;
}
