/* Coupled RK4 physics step of the plant (see physics.h). */
#include "plant/physics.h"

#include <math.h>
#include <string.h>

#define NX 13 /* q(4) omega(3) wheel_h(3) coil_current(3) */
#define NXP (NX + 1)

/* fmax(-lim, fmin(lim, v)) for lim > 0 without the libm calls (the same result for every v,
 * NaN included: NaN -> lim). */
static inline double clamp_sym(double v, double lim)
{
    double t = v <= lim ? v : lim;
    return t >= -lim ? t : -lim;
}

/* Everything held over one step, computed once at its start. */
typedef struct {
    const PhysicsParams *p;
    const PhysicsInputs *in;
    double ib[3][3];      /* body inertia without the rotors' axial spin inertia */
    double ib_inv[3][3];
    double u_wheel[3];    /* [V] applied wheel voltages (limits sampled at step start) */
    double v_coil[3];     /* [V] average bridge voltages */
    double temp_C[3];     /* coil temperatures */
    /* Constants of the step, hoisted out of the four stage evaluations. */
    double r_coil[3];     /* [ohm] R(T) at the step's temperature */
    double inv_l[3];      /* [1/H] */
    double k_dip[3];      /* [A m^2/A] */
    double m_max[3];      /* [A m^2] */
    double inv_im[3];     /* [1/(kg m^2)] rotor 1/I_M (0 without wheels) */
    double k_motor[3];    /* [N m s] I_M/T_g, 0 when coasting or without wheels */
    double w_target[3];   /* [rad/s] mu U: the no-load speed of the applied voltage */
    double c_visc[3], tau_c[3], inv_wc[3];
    double gg_k;          /* [1/s^2] 3 mu / |r|^3 (|r| is frame-independent), 0 if off */
} StepCtx;

void physics_params_default(PhysicsParams *p)
{
    memset(p, 0, sizeof *p);
    for (int i = 0; i < 3; i++) {
        p->inertia_B[i][i] = 20.0; /* paper 000: J = 20 kg m^2 */
        coil_params_default(&p->coils[i]);
        wheel_params_default(&p->wheels[i]);
    }
    p->wheels_present = true;
    p->gravity_gradient = true;
    p->mu_m3_s2 = 3.986004418e14;
}

/* I_b = I_locked - diag(I_M). */
static void body_inertia(const PhysicsParams *p, double ib[3][3])
{
    memcpy(ib, p->inertia_B, sizeof(double[3][3]));
    if (p->wheels_present) {
        for (int i = 0; i < 3; i++) {
            ib[i][i] -= p->wheels[i].i_m_kgm2;
        }
    }
}

PhysStatus physics_params_check(const PhysicsParams *p)
{
    PhysStatus st = dyn_inertia_check(p->inertia_B);
    if (st != PHYS_OK) {
        return st;
    }
    for (int i = 0; i < 3; i++) {
        if ((st = coil_params_check(&p->coils[i])) != PHYS_OK) {
            return st;
        }
        if (p->wheels_present && (st = wheel_params_check(&p->wheels[i])) != PHYS_OK) {
            return st;
        }
        if (!isfinite(p->residual_dipole_B[i])) {
            return PHYS_E_NONFINITE;
        }
    }
    if (!isfinite(p->mu_m3_s2)) {
        return PHYS_E_NONFINITE;
    }
    if (p->gravity_gradient && !(p->mu_m3_s2 > 0.0)) {
        return PHYS_E_INPUT;
    }
    /* The rotors' axial inertia must leave a positive-definite rest of the body. */
    double ib[3][3];
    body_inertia(p, ib);
    for (int i = 0; i < 3; i++) {
        if (!(ib[i][i] > 0.0)) {
            return PHYS_E_WHEEL;
        }
    }
    double m2 = ib[0][0] * ib[1][1] - ib[0][1] * ib[1][0];
    double inv[3][3];
    if (!(m2 > 0.0) || dm3_inverse(DM3_C(ib), inv) != PHYS_OK ||
        !(ib[0][0] * (ib[1][1] * ib[2][2] - ib[1][2] * ib[2][1]) -
              ib[0][1] * (ib[1][0] * ib[2][2] - ib[1][2] * ib[2][0]) +
              ib[0][2] * (ib[1][0] * ib[2][1] - ib[1][1] * ib[2][0]) >
          0.0)) {
        return PHYS_E_WHEEL;
    }
    return PHYS_OK;
}

PhysStatus physics_inputs_check(const PhysicsParams *p, const PhysicsInputs *in)
{
    for (int i = 0; i < 3; i++) {
        if (!isfinite(in->coil_duty[i]) || !isfinite(in->wheel_voltage[i]) ||
            !isfinite(in->b_N[i]) || !isfinite(in->r_N[i]) || !isfinite(in->tau_ext_B[i])) {
            return PHYS_E_NONFINITE;
        }
    }
    if (!isfinite(in->supply_V)) {
        return PHYS_E_NONFINITE;
    }
    if (in->supply_V < 0.0) {
        return PHYS_E_INPUT;
    }
    if (p->gravity_gradient && !(dv3_norm(in->r_N) > 0.0)) {
        return PHYS_E_INPUT;
    }
    return PHYS_OK;
}

void physics_state_init(PhysicsState *s, const PhysicsParams *p, const double q_BN[4],
                        const double omega_BN_B[3], const double wheel_speed_rel[3])
{
    memset(s, 0, sizeof *s);
    memcpy(s->q_BN, q_BN, sizeof s->q_BN);
    (void)dq_normalize(s->q_BN);
    for (int i = 0; i < 3; i++) {
        s->omega_BN_B[i] = omega_BN_B[i];
        s->wheel_h[i] = p->wheels_present
                            ? p->wheels[i].i_m_kgm2 * (wheel_speed_rel[i] + omega_BN_B[i])
                            : 0.0;
        s->coil_current[i] = 0.0;
        s->coil_temp_C[i] = p->coils[i].t_amb_C;
    }
}

static double wheel_rel_speed(const PhysicsParams *p, int i, double h, double w_axis)
{
    return p->wheels_present ? h / p->wheels[i].i_m_kgm2 - w_axis : 0.0;
}

/* Stage evaluation: everything the right-hand side and the outputs need at state x. */
typedef struct {
    double b_B[3], m_coil[3], t_mag[3], t_res[3], t_gg[3], t_ext[3];
    double omega_rel[3], t_m[3], t_f[3];
} StageEval;

static void eval_stage(const StepCtx *c, const double *x, StageEval *e)
{
    const PhysicsParams *p = c->p;
    /* One DCM per stage; q is not exactly unit inside a step, so scale by 1/|q|^2. */
    double d[3][3];
    dq_to_dcm(x, d);
    double inv_n2 = 1.0 / (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3]);
    const double *b_N = c->in->b_N;
    /* Built in locals and stored once: reading e->b_B back as packed pairs right after its
     * scalar stores stalls on store forwarding (a quarter of the stage's time). */
    double b_B[3], m_coil[3];
    for (int i = 0; i < 3; i++) {
        b_B[i] = inv_n2 * (d[i][0] * b_N[0] + d[i][1] * b_N[1] + d[i][2] * b_N[2]);
        m_coil[i] = clamp_sym(c->k_dip[i] * x[10 + i], c->m_max[i]);
    }
    dv3_cross(m_coil, b_B, e->t_mag);
    dv3_cross(p->residual_dipole_B, b_B, e->t_res);
    memcpy(e->b_B, b_B, sizeof b_B);
    memcpy(e->m_coil, m_coil, sizeof m_coil);
    if (c->gg_k != 0.0) {
        /* 3 mu / R^5 (r_B x I r_B) = (3 mu / R^3) (u x I u) with u = r_B / R, i.e. computed on
         * the unscaled r_B with the step's constant 3 mu / R^5. */
        const double *r_N = c->in->r_N;
        double r_B[3], ir[3];
        for (int i = 0; i < 3; i++) {
            r_B[i] = inv_n2 * (d[i][0] * r_N[0] + d[i][1] * r_N[1] + d[i][2] * r_N[2]);
        }
        dm3_mulv(p->inertia_B, r_B, ir);
        dv3_cross(r_B, ir, e->t_gg);
        for (int i = 0; i < 3; i++) {
            e->t_gg[i] *= c->gg_k;
        }
    } else {
        e->t_gg[0] = e->t_gg[1] = e->t_gg[2] = 0.0;
    }
    for (int i = 0; i < 3; i++) {
        e->t_ext[i] = e->t_mag[i] + e->t_res[i] + e->t_gg[i] + c->in->tau_ext_B[i];
        double w = c->inv_im[i] * x[7 + i] - (p->wheels_present ? x[4 + i] : 0.0);
        e->omega_rel[i] = w;
        e->t_m[i] = c->k_motor[i] * (c->w_target[i] - w);
        e->t_f[i] = c->c_visc[i] * w + c->tau_c[i] * wheel_tanh(w * c->inv_wc[i]);
    }
}

static void deriv(const StepCtx *c, const double *x, double *dx)
{
    StageEval e;
    eval_stage(c, x, &e);
    double hdot[3];
    for (int i = 0; i < 3; i++) {
        hdot[i] = e.t_m[i] - e.t_f[i];
    }
    dq_derivative(x, x + 4, dx);
    dyn_omega_dot(c->ib, c->ib_inv, x + 4, x + 7, hdot, e.t_ext, dx + 4);
    for (int i = 0; i < 3; i++) {
        dx[7 + i] = hdot[i];
        dx[10 + i] = (c->v_coil[i] - c->r_coil[i] * x[10 + i]) * c->inv_l[i];
    }
}

static void pack(const PhysicsState *s, double *x)
{
    memcpy(x, s->q_BN, 4 * sizeof(double));
    memcpy(x + 4, s->omega_BN_B, 3 * sizeof(double));
    memcpy(x + 7, s->wheel_h, 3 * sizeof(double));
    memcpy(x + 10, s->coil_current, 3 * sizeof(double));
}

static void unpack(const double *x, PhysicsState *s)
{
    memcpy(s->q_BN, x, 4 * sizeof(double));
    memcpy(s->omega_BN_B, x + 4, 3 * sizeof(double));
    memcpy(s->wheel_h, x + 7, 3 * sizeof(double));
    memcpy(s->coil_current, x + 10, 3 * sizeof(double));
}

/* Fills d for (p, dt); the cache stays untouched when the inertia cannot be inverted.  Every
 * value is computed by the same expression ctx_init() uses. */
static PhysStatus derived_compute(const PhysicsParams *p, double dt, PhysicsDerived *d)
{
    PhysicsDerived n;
    memset(&n, 0, sizeof n);
    body_inertia(p, n.ib);
    PhysStatus st = dm3_inverse(DM3_C(n.ib), n.ib_inv);
    if (st != PHYS_OK) {
        return st;
    }
    for (int i = 0; i < 3; i++) {
        const CoilParams *cp = &p->coils[i];
        n.decay[i] = exp(-cp->g_th_W_per_C * dt / cp->c_th_J_per_C); /* as coil_temp_step */
        n.inv_l[i] = 1.0 / cp->l_H;
        if (p->wheels_present) {
            const WheelParams *w = &p->wheels[i];
            n.inv_im[i] = 1.0 / w->i_m_kgm2;
            n.k_motor[i] = w->i_m_kgm2 / w->t_g_s;
            n.inv_wc[i] = 1.0 / w->omega_coulomb_rad_s;
        }
    }
    memcpy(&n.params, p, sizeof n.params);
    n.dt_s = dt;
    n.valid = true;
    *d = n;
    return PHYS_OK;
}

static bool derived_current(const PhysicsParams *p, double dt, const PhysicsDerived *d)
{
    return d->valid && d->dt_s == dt && memcmp(&d->params, p, sizeof *p) == 0;
}

static void ctx_fill(StepCtx *c, const PhysicsState *s, const PhysicsParams *p,
                     const PhysicsInputs *in, const double inv_l[3], const double inv_im[3],
                     const double k_motor[3], const double inv_wc[3]);

/* Context for a step of dt: the cached derived constants, refreshed when stale. */
static PhysStatus ctx_init_step(StepCtx *c, PhysicsState *s, const PhysicsParams *p,
                                const PhysicsInputs *in, double dt)
{
    if (!derived_current(p, dt, &s->derived)) {
        PhysStatus st = derived_compute(p, dt, &s->derived);
        if (st != PHYS_OK) {
            return st;
        }
    }
    const PhysicsDerived *d = &s->derived;
    c->p = p;
    c->in = in;
    memcpy(c->ib, d->ib, sizeof c->ib);
    memcpy(c->ib_inv, d->ib_inv, sizeof c->ib_inv);
    ctx_fill(c, s, p, in, d->inv_l, d->inv_im, d->k_motor, d->inv_wc);
    return PHYS_OK;
}

static PhysStatus ctx_init(StepCtx *c, const PhysicsState *s, const PhysicsParams *p,
                           const PhysicsInputs *in)
{
    c->p = p;
    c->in = in;
    body_inertia(p, c->ib);
    PhysStatus st = dm3_inverse(DM3_C(c->ib), c->ib_inv);
    if (st != PHYS_OK) {
        return st;
    }
    double inv_l[3], inv_im[3] = {0.0, 0.0, 0.0}, k_motor[3] = {0.0, 0.0, 0.0};
    double inv_wc[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < 3; i++) {
        inv_l[i] = 1.0 / p->coils[i].l_H;
        if (p->wheels_present) {
            const WheelParams *w = &p->wheels[i];
            inv_im[i] = 1.0 / w->i_m_kgm2;
            k_motor[i] = w->i_m_kgm2 / w->t_g_s;
            inv_wc[i] = 1.0 / w->omega_coulomb_rad_s;
        }
    }
    ctx_fill(c, s, p, in, inv_l, inv_im, k_motor, inv_wc);
    return PHYS_OK;
}

/* Everything of the context but the inertia; the reciprocals come from the caller (cached or
 * computed by the same expressions). */
static void ctx_fill(StepCtx *c, const PhysicsState *s, const PhysicsParams *p,
                     const PhysicsInputs *in, const double inv_l[3], const double inv_im[3],
                     const double k_motor[3], const double inv_wc[3])
{
    for (int i = 0; i < 3; i++) {
        const CoilParams *cp = &p->coils[i];
        double w_rel = wheel_rel_speed(p, i, s->wheel_h[i], s->omega_BN_B[i]);
        c->u_wheel[i] = (p->wheels_present && !in->wheel_coast[i])
                            ? wheel_limit_voltage(&p->wheels[i], in->wheel_voltage[i], w_rel)
                            : 0.0;
        c->v_coil[i] = coil_bridge_voltage(in->coil_duty[i], in->supply_V);
        c->temp_C[i] = s->coil_temp_C[i];
        c->r_coil[i] = coil_resistance(cp, s->coil_temp_C[i]);
        c->inv_l[i] = inv_l[i];
        c->k_dip[i] = cp->k_Am2_per_A;
        c->m_max[i] = cp->m_max_Am2;
        if (p->wheels_present) {
            const WheelParams *w = &p->wheels[i];
            c->inv_im[i] = inv_im[i];
            c->k_motor[i] = in->wheel_coast[i] ? 0.0 : k_motor[i];
            c->w_target[i] = w->mu_rad_s_per_V * c->u_wheel[i];
            c->c_visc[i] = w->c_visc_Nms;
            c->tau_c[i] = w->tau_coulomb_Nm;
            c->inv_wc[i] = inv_wc[i];
        } else {
            c->inv_im[i] = c->k_motor[i] = c->w_target[i] = 0.0;
            c->c_visc[i] = c->tau_c[i] = c->inv_wc[i] = 0.0;
        }
    }
    c->gg_k = 0.0;
    double r = dv3_norm(in->r_N);
    if (p->gravity_gradient && r > 0.0) {
        c->gg_k = 3.0 * p->mu_m3_s2 / (r * r * r * r * r);
    }
}

static void outputs_from_ctx(const StepCtx *c, const PhysicsState *s, PhysicsOutputs *o)
{
    const PhysicsParams *p = c->p;
    double x[NX];
    pack(s, x);
    StageEval e;
    eval_stage(c, x, &e);
    double d[3][3];
    dq_to_dcm(s->q_BN, d);
    double iw[3];
    dm3_mulv(c->ib, s->omega_BN_B, iw);
    double energy = 0.5 * dv3_dot(s->omega_BN_B, iw);
    for (int i = 0; i < 3; i++) {
        o->b_B[i] = e.b_B[i];
        o->dipole_coil_B[i] = e.m_coil[i];
        o->torque_mag_B[i] = e.t_mag[i];
        o->torque_res_B[i] = e.t_res[i];
        o->torque_gg_B[i] = e.t_gg[i];
        o->torque_dist_B[i] = e.t_res[i] + e.t_gg[i];
        o->coil_voltage[i] = c->v_coil[i];
        o->coil_resistance[i] = coil_resistance(&p->coils[i], s->coil_temp_C[i]);
        o->coil_power_W[i] = s->coil_current[i] * s->coil_current[i] * o->coil_resistance[i];
        o->wheel_voltage[i] = c->u_wheel[i];
        o->wheel_speed[i] = e.omega_rel[i];
        o->wheel_motor_torque[i] = e.t_m[i];
        o->wheel_friction_torque[i] = e.t_f[i];
        o->wheel_h_rel[i] = p->wheels_present ? p->wheels[i].i_m_kgm2 * e.omega_rel[i] : 0.0;
        o->h_total_B[i] = iw[i] + s->wheel_h[i];
        energy += 0.5 * s->wheel_h[i] * s->wheel_h[i] * c->inv_im[i];
    }
    dm3_tmulv(DM3_C(d), o->h_total_B, o->h_total_N);
    o->energy_J = energy;
}

void physics_outputs(const PhysicsState *s, const PhysicsParams *p, const PhysicsInputs *in,
                     PhysicsOutputs *out)
{
    StepCtx c;
    if (ctx_init(&c, s, p, in) != PHYS_OK) {
        memset(out, 0, sizeof *out);
        return;
    }
    outputs_from_ctx(&c, s, out);
}

PhysStatus physics_step(PhysicsState *s, const PhysicsParams *p, const PhysicsInputs *in,
                        double dt, PhysicsOutputs *out)
{
    PhysStatus st = physics_inputs_check(p, in);
    if (st == PHYS_OK && !(isfinite(dt) && dt > 0.0)) {
        st = isfinite(dt) ? PHYS_E_INPUT : PHYS_E_NONFINITE;
    }
    StepCtx c;
    if (st == PHYS_OK) {
        st = ctx_init_step(&c, s, p, in, dt);
    }
    if (st != PHYS_OK) {
        if (out != NULL) {
            memset(out, 0, sizeof *out);
        }
        return st;
    }

    /* The stage combinations run over NXP = NX + 1 elements (a zero pad): an even count lets
     * -O2's cheap vectorizer do them two at a time; element by element they are unchanged. */
    double x0[NXP], k1[NXP], k2[NXP], k3[NXP], k4[NXP], xt[NXP];
    pack(s, x0);
    x0[NX] = k1[NX] = k2[NX] = k3[NX] = k4[NX] = 0.0;
    deriv(&c, x0, k1);
    for (int k = 0; k < NXP; k++) {
        xt[k] = x0[k] + 0.5 * dt * k1[k];
    }
    deriv(&c, xt, k2);
    for (int k = 0; k < NXP; k++) {
        xt[k] = x0[k] + 0.5 * dt * k2[k];
    }
    deriv(&c, xt, k3);
    for (int k = 0; k < NXP; k++) {
        xt[k] = x0[k] + dt * k3[k];
    }
    deriv(&c, xt, k4);
    for (int k = 0; k < NXP; k++) {
        xt[k] = x0[k] + dt / 6.0 * (k1[k] + 2.0 * k2[k] + 2.0 * k3[k] + k4[k]);
    }

    double i0[3];
    memcpy(i0, s->coil_current, sizeof i0);
    unpack(xt, s);
    (void)dq_normalize(s->q_BN);
    /* Thermal model: once per step with the step's rms current (trapezoid of i^2). */
    for (int i = 0; i < 3; i++) {
        double i_rms = sqrt(0.5 * (i0[i] * i0[i] + s->coil_current[i] * s->coil_current[i]));
        s->coil_temp_C[i] = coil_temp_step_decay(&p->coils[i], s->coil_temp_C[i], i_rms, dt,
                                                 s->derived.decay[i]);
    }
    if (out != NULL) {
        outputs_from_ctx(&c, s, out);
    }
    return PHYS_OK;
}

void physics_angular_momentum_N(const PhysicsState *s, const PhysicsParams *p, double h_N[3])
{
    double ib[3][3], h_B[3], d[3][3];
    body_inertia(p, ib);
    dm3_mulv(DM3_C(ib), s->omega_BN_B, h_B);
    for (int i = 0; i < 3; i++) {
        h_B[i] += s->wheel_h[i];
    }
    dq_to_dcm(s->q_BN, d);
    dm3_tmulv(DM3_C(d), h_B, h_N);
}

double physics_energy(const PhysicsState *s, const PhysicsParams *p)
{
    double ib[3][3], iw[3];
    body_inertia(p, ib);
    dm3_mulv(DM3_C(ib), s->omega_BN_B, iw);
    double e = 0.5 * dv3_dot(s->omega_BN_B, iw);
    if (p->wheels_present) {
        for (int i = 0; i < 3; i++) {
            e += 0.5 * s->wheel_h[i] * s->wheel_h[i] / p->wheels[i].i_m_kgm2;
        }
    }
    return e;
}

void physics_wheel_speed(const PhysicsState *s, const PhysicsParams *p, double omega_rel[3])
{
    for (int i = 0; i < 3; i++) {
        omega_rel[i] = wheel_rel_speed(p, i, s->wheel_h[i], s->omega_BN_B[i]);
    }
}
