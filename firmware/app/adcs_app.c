/* The ADCS application cycle; see adcs_app.h. */
#include <math.h>
#include <string.h>

#include "app/adcs_app.h"

/** [rad] the estimator's gyro bias is used with an external attitude only when the two
 *  attitudes agree this well. */
#define ADCS_EXT_BIAS_AGREE_RAD (5.0f * ADCS_PI_F / 180.0f)

#define DEG 0.017453292519943295f

/** [us] a refused time-tagged mode command is retried this often ... */
#define ADCS_TT_RETRY_US 10000000u
/** ... this many times in all, then given up (its refusals are counted and logged). */
#define ADCS_TT_MAX_TRIES 10u
/** [-] a wheel speed beyond this multiple of wheel.speed_max is not a measurement */
#define ADCS_WHEEL_SPEED_SANITY 1.2f
/** [-] an external attitude quaternion whose norm is off by more than this is refused */
#define ADCS_EXT_Q_NORM_TOL 0.01f

static float secs(uint64_t a, uint64_t b) { return a > b ? (float)(a - b) * 1.0e-6f : 0.0f; }

/* ------------------------------------------------------------ derive module params */
void adcs_app_derive(const AdcsParams *p, AdcsDerived *d)
{
    d->magP.check = (SensCheckParams){p->mag_range_T, p->mag_min_norm_T, p->sens_max_gap_s,
                                      adcs_param_count(p->mag_max_repeats)};
    d->magP.bias_B = v3_make(p->mag_bias_x, p->mag_bias_y, p->mag_bias_z);
    d->magP.scale_B = (Mat3f){{{p->mag_s11, p->mag_s12, p->mag_s13}, {p->mag_s21, p->mag_s22, p->mag_s23},
                               {p->mag_s31, p->mag_s32, p->mag_s33}}};
    d->magP.tau_s = p->mag_tau_s;
    d->magP.jump_T = p->mag_jump_T;
    d->magP.jump_rate = p->mag_jump_rate;
    d->magP.jump_max = adcs_param_count(p->mag_jump_max);
    d->gyroP.check = (SensCheckParams){p->gyro_range_rad_s, 0.0f, p->sens_max_gap_s,
                                       adcs_param_count(p->gyro_max_repeats)};
    d->gyroP.bias_B = v3_make(p->gyro_bias_x, p->gyro_bias_y, p->gyro_bias_z);
    d->gyroP.tau_s = p->gyro_tau_s;
    d->winP = (CoilWindowParams){p->mtq_period_s, p->mtq_settle_s, p->mtq_on_frac_max};
    d->bdotP = (BdotParams){adcs_params_bdot_gain(p), p->bdot_tau_s, p->coil_m_max, p->bdot_deadband,
                            (uint8_t)p->bdot_law, (uint8_t)p->bdot_sat_mode};
    d->mcP = (MagCtrlParams){p->magctrl_k_s, p->magctrl_k_w, p->coil_m_max, (unsigned)p->coil_axes};
    d->ilP.J_B = (Mat3f){{{p->sc_j_xx, p->sc_j_xy, p->sc_j_xz}, {p->sc_j_xy, p->sc_j_yy, p->sc_j_yz},
                          {p->sc_j_xz, p->sc_j_yz, p->sc_j_zz}}};
    d->ilP.k_s = p->point_k_s;
    d->ilP.k_w = p->point_k_w;
    d->ilP.m_max = p->point_torque_max;
    d->ulP = (UnloadParams){p->unload_k, p->coil_m_max, v3_make(p->unload_h_x, p->unload_h_y, p->unload_h_z),
                            p->unload_deadband};
    d->coilP = (CoilDrvParams){{p->coil_gain_x, p->coil_gain_y, p->coil_gain_z},
                               {p->coil_res_x, p->coil_res_y, p->coil_res_z},
                               p->coil_v_supply, p->coil_duty_max, p->coil_deadband};
    d->wheelP = (WheelDrvParams){p->wheel_i_m, p->wheel_t_g, p->wheel_mu, p->wheel_u_max};
    d->htP = (HtrackParams){p->wheel_k_h, p->wheel_h_err_max, p->cycle_period_s};
    d->modeP = (AdcsModeParams){p->mode_rate_low_deg_s * DEG, p->mode_rate_high_deg_s * DEG, p->mode_dwell_s,
                                p->mode_safe_hold_s, p->mode_est_loss_s, adcs_param_flag(p->mode_auto)};
    memset(&d->slewP, 0, sizeof d->slewP);
    d->slewP.wheel_inertia = p->wheel_i_m;
    d->slewP.speed_gain = p->wheel_mu;
    d->slewP.motor_tau_s = p->wheel_t_g;
    d->slewP.u_max_V = p->wheel_u_max;
    d->slewP.rate_max = p->slew_rate_max;
    d->slewP.wheel_speed_max = p->wheel_speed_max;
    d->slewP.hdot_max = p->slew_hdot_max;
    d->slewP.u_margin = p->slew_u_margin;
    d->slewP.brake = (uint8_t)p->slew_brake;
    d->slewP.cycle_dt_s = p->cycle_period_s;
    d->slewP.accel_min_s = p->slew_accel_min_s;
    d->slewP.k_rate = p->slew_k_rate;
    d->slewP.k_att = p->slew_k_att;
    d->slewP.rate_mean = (uint8_t)adcs_param_flag(p->slew_rate_mean);
    d->slewP.rotor_coupling = (uint8_t)adcs_param_flag(p->slew_rotor_coupling);
    d->slewP.att_err_max = p->slew_att_err_max;
    d->slewP.done_att_rad = p->slew_done_deg * DEG;
    d->slewP.done_rate = p->slew_done_rate;
    d->inertia_B = v3_make(p->sc_j_xx, p->sc_j_yy, p->sc_j_zz);
    Vec3f axis;
    if (v3_normalize(v3_make(p->slew_axis_x, p->slew_axis_y, p->slew_axis_z), &axis) != ADCS_OK) {
        axis = v3_make(1.0f, 0.0f, 0.0f);
    }
    d->q_TO = q_from_axis_angle(axis, p->slew_angle_deg * DEG);

    memset(&d->estP, 0, sizeof d->estP);
    est_field_params_default(&d->estP.field); /* the on-board IGRF coefficients: data, not tuning */
    adcs_params_est_orbit(p, &d->estP.orbit);
    d->estP.sigma_mag_T = p->est_sigma_mag_T;
    d->estP.sigma_mag_model_T = p->est_sigma_model_T;
    d->estP.sigma_sun_rad = p->est_sigma_sun_rad;
    d->estP.sigma_gyro_arw = p->est_gyro_arw;
    d->estP.sigma_gyro_rrw = p->est_gyro_rrw;
    d->estP.gate_chi2 = p->est_gate_chi2;
    d->estP.tau_mag_model_s = p->est_tau_model_s;
    d->estP.sigma_att0_rad = p->est_sigma_att0_rad;
    d->estP.sigma_bias0_rad_s = p->est_sigma_bias0;
    d->estP.gate_warmup_s = p->est_gate_warmup_s;
    d->estP.mag_min_T = p->est_mag_min_T;
    d->estP.dt_max_s = p->est_dt_max_s;
    d->estP.triad_min_sin = p->est_triad_min_sin;
    d->estP.valid_sigma_att_rad = p->est_valid_sigma_rad;
    d->estP.diverge_sigma_att_rad = p->est_diverge_sigma_rad;
    d->estP.diverge_rejects = (uint16_t)adcs_param_count(p->est_diverge_rejects);
}

/* Each module's own check on the derived parameters, with the parameter named when no
 * single culprit can be found. */
typedef struct {
    AdcsStatus (*check)(const AdcsDerived *d);
    const char *fallback;
} ModuleCheck;

static AdcsStatus chk_mag(const AdcsDerived *d) { return mag_proc_params_check(&d->magP); }
static AdcsStatus chk_gyro(const AdcsDerived *d) { return gyro_proc_params_check(&d->gyroP); }
static AdcsStatus chk_win(const AdcsDerived *d) { return coil_window_params_check(&d->winP); }
static AdcsStatus chk_bdot(const AdcsDerived *d) { return bdot_params_check(&d->bdotP); }
static AdcsStatus chk_mc(const AdcsDerived *d) { return magctrl_params_check(&d->mcP); }
static AdcsStatus chk_il(const AdcsDerived *d) { return ideal_law_params_check(&d->ilP); }
static AdcsStatus chk_ul(const AdcsDerived *d) { return unload_params_check(&d->ulP); }
static AdcsStatus chk_coil(const AdcsDerived *d) { return coil_drv_params_check(&d->coilP); }
static AdcsStatus chk_wheel(const AdcsDerived *d) { return wheel_drv_params_check(&d->wheelP); }
static AdcsStatus chk_ht(const AdcsDerived *d) { return htrack_params_check(&d->htP); }
static AdcsStatus chk_est(const AdcsDerived *d) { return est_params_check(&d->estP); }
static AdcsStatus chk_slew(const AdcsDerived *d) { return slew_params_check(&d->slewP); }

static const ModuleCheck k_module_checks[] = {
    {chk_mag, "mag.s11"},     {chk_gyro, "gyro.range_rad_s"}, {chk_win, "mtq.settle_s"},
    {chk_bdot, "bdot.gain"},  {chk_mc, "magctrl.k_s"},        {chk_il, "sc.j_xx"},
    {chk_ul, "unload.k"},     {chk_coil, "coil.v_supply"},    {chk_wheel, "wheel.mu"},
    {chk_ht, "wheel.h_err_max"}, {chk_est, "orbit.sma_m"},    {chk_slew, "slew.rate_max"},
};

/* The parameter whose return to its default makes the module's check pass: the one to name.
 * Only on a refused set (the loop derives the set once per differing parameter). */
static const char *find_culprit(const AdcsParams *p, const ModuleCheck *mc, AdcsDerived *scratch)
{
    for (int i = 0; i < adcs_params_count(); i++) {
        const AdcsParamInfo *in = adcs_params_info(i);
        float v = 0.0f;
        (void)adcs_params_get(p, in->name, &v);
        if (!(v < in->def || v > in->def)) {
            continue; /* at its default: not the one that changed */
        }
        AdcsParams cand = *p;
        (void)adcs_params_set(&cand, in->name, in->def, NULL);
        adcs_app_derive(&cand, scratch);
        if (mc->check(scratch) == ADCS_OK) {
            return in->name;
        }
    }
    return mc->fallback;
}

/* Whole-set check: the table's limits and cross-checks, then each module's own check on
 * the derived parameters (built in a local: the active set is not touched). */
static AdcsStatus validate_set(const AdcsParams *p, AdcsParamError *err)
{
    AdcsStatus st = adcs_params_validate(p, err);
    if (st != ADCS_OK) {
        return st;
    }
    AdcsDerived d;
    adcs_app_derive(p, &d);
    for (size_t k = 0; k < sizeof k_module_checks / sizeof k_module_checks[0]; k++) {
        if (k_module_checks[k].check(&d) == ADCS_OK) {
            continue;
        }
        if (err != NULL) {
            err->code = ADCS_E_PARAM;
            err->name = find_culprit(p, &k_module_checks[k], &d);
            (void)adcs_params_get(p, err->name, &err->value);
            err->why = "refused by the module's own parameter check";
        }
        return ADCS_E_PARAM;
    }
    return ADCS_OK;
}

AdcsStatus adcs_app_validate_params(const AdcsParams *params, AdcsParamError *err)
{
    return validate_set(params, err);
}

AdcsStatus adcs_app_init(AdcsApp *app, const AdcsParams *params)
{
    memset(app, 0, sizeof *app);
    AdcsStatus st = ADCS_OK;
    if (params == NULL || (st = validate_set(params, &app->boot_param_error)) != ADCS_OK) {
        if (params == NULL) {
            st = ADCS_E_PARAM;
            app->boot_param_error = (AdcsParamError){ADCS_E_PARAM, NULL, 0.0f, "no parameter set"};
        }
        app->last_param_error = app->boot_param_error;
        adcs_params_default(&app->active);
        app->faults |= ADCS_FAULT_PARAMS;
        app->params_hold = true; /* the defaults are no one's choice: wait for the ground */
    } else {
        app->active = *params;
    }
    adcs_app_derive(&app->active, &app->d);
    mag_proc_reset(&app->mag);
    gyro_proc_reset(&app->gyro);
    bdot_reset(&app->bdot);
    magctrl_reset(&app->mc);
    unload_reset(&app->ul);
    actuators_reset(&app->act);
    adcs_modes_reset(&app->modes);
    (void)estimator_reset(&app->est, &app->d.estP);
    slew_reset(&app->slew);
    adcs_tcu_init(&app->tcu);
    app->cmd_mode = ADCS_MODE_NONE;
    return st;
}

int adcs_app_refused_param(const AdcsApp *app)
{
    if (app->boot_param_error.code == ADCS_OK) {
        return -1;
    }
    int k = adcs_params_index(app->boot_param_error.name);
    return k >= 0 ? k : -2;
}

AdcsStatus adcs_app_load_params(AdcsApp *app, const AdcsParams *params, AdcsParamError *err)
{
    AdcsStatus st = validate_set(params, err);
    if (st != ADCS_OK) {
        app->cnt.param_rejects++;
        if (err != NULL) {
            app->last_param_error = *err;
        }
        return st;
    }
    app->staged = *params;
    app->staged_ready = true;
    return ADCS_OK;
}

AdcsStatus adcs_app_set_param(AdcsApp *app, const char *name, float value, AdcsParamError *err)
{
    AdcsParamError local;
    if (err == NULL) {
        err = &local;
    }
    AdcsParams cand = app->staged_ready ? app->staged : app->active;
    AdcsStatus st = adcs_params_set(&cand, name, value, err);
    if (st == ADCS_OK) {
        return adcs_app_load_params(app, &cand, err);
    }
    app->cnt.param_rejects++;
    app->last_param_error = *err;
    return st;
}

AdcsStatus adcs_app_set_params(AdcsApp *app, const char *const names[], const float values[],
                               int n, AdcsParamError *err)
{
    AdcsParamError local;
    if (err == NULL) {
        err = &local;
    }
    AdcsParams cand = app->staged_ready ? app->staged : app->active;
    AdcsStatus st = (names != NULL && values != NULL && n > 0) ? ADCS_OK : ADCS_E_PARAM;
    if (st != ADCS_OK) {
        err->code = st;
        err->name = "";
        err->value = 0.0f;
        err->why = "empty command";
    }
    for (int i = 0; st == ADCS_OK && i < n; i++) {
        st = adcs_params_set(&cand, names[i], values[i], err);
    }
    if (st == ADCS_OK) {
        return adcs_app_load_params(app, &cand, err);
    }
    app->cnt.param_rejects++;
    app->last_param_error = *err;
    return st;
}

void adcs_app_command_mode(AdcsApp *app, uint8_t mode) { app->cmd_mode = mode; }

void adcs_app_clear_faults(AdcsApp *app)
{
    app->act_fault = false;
    app->mismatch_active = false;
    app->wheel_fault = false;
    app->wchk_active = false;
}

/* Every control-law module's refusal lands here: one counter, one fault bit. */
static void count_law_error(AdcsApp *a)
{
    a->cnt.law_errors++;
    a->faults |= ADCS_FAULT_LAW;
}

static void swap_params(AdcsApp *a, uint64_t t_us)
{
    EstParams old = a->d.estP;
    a->active = a->staged;
    a->staged_ready = false;
    adcs_app_derive(&a->active, &a->d);
    if (memcmp(&old, &a->d.estP, sizeof old) != 0) {
        (void)estimator_reset(&a->est, &a->d.estP);
    }
    a->cnt.param_swaps++;
    a->params_hold = false; /* a validated set is flying: the boot refusal is over */
    a->faults &= ~(uint32_t)ADCS_FAULT_PARAMS;
    a->tt_done = false; /* a new set may carry a new time-tagged command */
    a->tt_tries = 0u;
    a->tt_next_us = 0u;
    adcs_modes_log(&a->modes, t_us, ADCS_REASON_PARAMS);
}

/* ------------------------------------------------------------ the cycle */
static void safe_output(AdcsApp *a, const AdcsSensorInput *in, AdcsCycleOutput *out)
{
    (void)coil_command(&a->act, &a->d.coilP, v3_zero(), 0.0f, false, &a->coil);
    (void)wheel_command(&a->act, &a->d.wheelP, v3_zero(), v3_zero(), false, &a->wheel);
    memset(out, 0, sizeof *out);
    out->seq = in->seq;
    out->mode = a->modes.mode;
    out->q_BO_est = q_identity();
}

/* The magnetometer, read only on the clean (coils-off, settled) sample of a period. */
static void mag_step(AdcsApp *a, const AdcsSensorInput *in, uint64_t t)
{
    uint64_t settle_us = (uint64_t)(uint32_t)(a->active.mtq_settle_s * 1.0e6f + 0.5f);
    bool clean = !a->coils_ever_on || (t >= a->t_coils_off_us && t - a->t_coils_off_us >= settle_us);
    a->mag_fresh = false;
    if (clean) {
        a->mtq_phase = 0u; /* a new magnetic period starts with this sample */
        a->mag_fresh = mag_proc_update_rate(&a->mag, &a->d.magP, in->mag_B, (in->valid & ADCS_IN_MAG) != 0u, t,
                                            a->gyro.omega_B, a->gyro.valid) == ADCS_OK;
    } else {
        a->mtq_phase++;
        if ((in->valid & ADCS_IN_MAG) != 0u) {
            a->cnt.mag_polluted++;
        }
    }
}

static void wheel_check(AdcsApp *a, const AdcsSensorInput *in, uint64_t t, bool wok);

/* The tachometers: wheel momentum h_B, zero when the sample is absent or not physical. */
static void wheel_step(AdcsApp *a, const AdcsSensorInput *in, uint64_t t, Vec3f *h_B, bool *wheels_ok)
{
    bool wok = (in->valid & ADCS_IN_WHEELS) != 0u && v3_is_finite(in->wheel_speed);
    for (int i = 0; wok && i < 3; i++) {
        wok = adcs_fabsf(in->wheel_speed.v[i]) <= ADCS_WHEEL_SPEED_SANITY * a->active.wheel_speed_max;
    }
    if (wok) {
        a->t_wheel_ok_us = t;
        a->wheel_seen = true;
        *h_B = v3_scale(in->wheel_speed, a->active.wheel_i_m);
    } else {
        if ((in->valid & ADCS_IN_WHEELS) != 0u) {
            a->cnt.wheel_bad++;
        }
        *h_B = v3_zero();
    }
    *wheels_ok = a->wheel_seen && secs(t, a->t_wheel_ok_us) < a->active.sens_loss_s;
    wheel_check(a, in, t, wok);
}

/* Wheel response check (wheel.fault_*): over each window of wheel.fault_s, every tachometer
 * reading against a model started from the window's first reading and driven by the commands
 * of the cycles since -- the first-order motor Omega' = (mu U - Omega) / T_g when the drive is
 * on, the speed held when it coasts.  A stuck or dead tachometer, or a motor that does not
 * respond, leaves the reading where the model does not go; the window then raises
 * wheel_fault, a good window clears it.  A missing sample restarts the window. */
static void wheel_check(AdcsApp *a, const AdcsSensorInput *in, uint64_t t, bool wok)
{
    const AdcsParams *p = &a->active;
    if (!(p->wheel_fault_s > 0.0f) || !wok) {
        a->wchk_active = false;
        return;
    }
    if (!a->wchk_active) {
        a->wchk_active = true;
        a->wchk_t0_us = a->wchk_t_prev_us = t;
        a->wchk_model = in->wheel_speed;
        a->wchk_change = v3_zero();
        return;
    }
    /* this cycle's interval ran on the previous cycle's command (a->wheel, not yet updated) */
    float dt = secs(t, a->wchk_t_prev_us);
    a->wchk_t_prev_us = t;
    if (a->wheel.enable != 0u && a->wheel.valid != 0u) {
        float e = expf(-dt / p->wheel_t_g);
        for (int i = 0; i < 3; i++) {
            float target = p->wheel_mu * a->wheel.voltage[i];
            float next = target + (a->wchk_model.v[i] - target) * e;
            a->wchk_change.v[i] += adcs_fabsf(next - a->wchk_model.v[i]);
            a->wchk_model.v[i] = next;
        }
    }
    if (secs(t, a->wchk_t0_us) < p->wheel_fault_s) {
        return;
    }
    bool bad = false;
    for (int i = 0; i < 3; i++) {
        float tol = p->wheel_fault_tol + p->wheel_fault_frac * a->wchk_change.v[i];
        bad = bad || adcs_fabsf(in->wheel_speed.v[i] - a->wchk_model.v[i]) > tol;
    }
    a->wheel_fault = bad;
    a->wchk_t0_us = t; /* the next window starts from this reading */
    a->wchk_model = in->wheel_speed;
    a->wchk_change = v3_zero();
}

/* Magnetometer norm check (mag.norm_*): the calibrated field's norm against the on-board
 * model's (attitude-free, so it works in every mode and does not trust the estimator the
 * bias corrupts); the state changes after the residual has been on the other side of
 * mag.norm_tol_T for mag.norm_s. */
static void mag_norm_check(AdcsApp *a, uint64_t t)
{
    const AdcsParams *p = &a->active;
    if (!(p->mag_norm_tol_T > 0.0f)) {
        a->mnorm_bad = false;
        return;
    }
    /* On a stand the field is the site's, known from the lab, not the orbit model's. */
    float model = adcs_param_flag(p->frame_lab) ? p->frame_lab_field_T : v3_norm(a->estOut.b_N_T);
    if (!a->mag_fresh || !adcs_isfinitef(model) || model < p->est_mag_min_T) {
        return;
    }
    bool bad = adcs_fabsf(v3_norm(a->mag.b_B) - model) > p->mag_norm_tol_T;
    if (bad == a->mnorm_bad) {
        a->mnorm_run = false;
    } else if (!a->mnorm_run) {
        a->mnorm_run = true;
        a->t_mnorm_us = t;
    } else if (secs(t, a->t_mnorm_us) >= p->mag_norm_s) {
        a->mnorm_bad = bad;
        a->mnorm_run = false;
    }
}

/* TCU check: the sample's ADCS_IN_TCU bit (the unit's telemetry, fresh) absent for
 * tcu.loss_s after it was once present. */
static bool tcu_lost(AdcsApp *a, const AdcsSensorInput *in, uint64_t t)
{
    if ((in->valid & ADCS_IN_TCU) != 0u) {
        a->tcu_seen = true;
        a->t_tcu_ok_us = t;
        return false;
    }
    return a->tcu_seen && secs(t, a->t_tcu_ok_us) >= a->active.tcu_loss_s;
}

/* Actuator check: the TCU-measured mean current of the last on-time against the command;
 * a mismatch held for coil.fault_s latches the actuator fault. */
static void actuator_check(AdcsApp *a, const AdcsSensorInput *in, uint64_t t)
{
    if ((in->valid & ADCS_IN_TCU) == 0u || !a->coils_were_on) {
        return;
    }
    bool bad = !v3_is_finite(in->coil_current);
    for (int i = 0; !bad && i < 3; i++) {
        bad = adcs_fabsf(in->coil_current.v[i] - a->i_cmd_prev.v[i]) > a->active.coil_fault_tol_A;
    }
    if (!bad) {
        a->mismatch_active = false;
    } else if (!a->mismatch_active) {
        a->mismatch_active = true;
        a->t_mismatch_us = t;
    } else if (secs(t, a->t_mismatch_us) >= a->active.coil_fault_s) {
        a->act_fault = true; /* latched */
    }
}

static void sensors_step(AdcsApp *a, const AdcsSensorInput *in, Vec3f *h_B, bool *wheels_ok)
{
    uint64_t t = in->t_us;
    /* The gyro first: the magnetometer's spike check carries its last reading by this rate. */
    gyro_proc_torqued(&a->gyro, a->torqued);
    (void)gyro_proc_update(&a->gyro, &a->d.gyroP, in->gyro_B, (in->valid & ADCS_IN_GYRO) != 0u, t);
    mag_step(a, in, t);
    if (a->mag.valid) {
        a->t_mag_ok_us = t;
        a->mag_seen = true;
    }
    if (a->gyro.valid) {
        a->t_gyro_ok_us = t;
        a->gyro_seen = true;
    }
    wheel_step(a, in, t, h_B, wheels_ok);
    actuator_check(a, in, t);
}

static void attitude_step(AdcsApp *a, const AdcsSensorInput *in, Mat3f *dcm_BO, Vec3f *w_BO, Quatf *q_BO,
                          Vec3f *w0_O, bool *att_valid, bool *diverged)
{
    EstInput ei;
    ei.t_us = in->t_us;
    ei.mag_B = a->mag.b_B;
    ei.gyro_B = v3_sub(in->gyro_B, a->d.gyroP.bias_B);
    ei.sun_B = in->sun_B;
    ei.valid = (a->mag_fresh ? EST_IN_MAG : 0u) | (a->gyro.valid ? EST_IN_GYRO : 0u) |
               ((in->valid & ADCS_IN_SUN) != 0u && v3_is_finite(in->sun_B) ? EST_IN_SUN : 0u);
    (void)estimator_update(&a->est, &a->d.estP, &ei, &a->estOut);
    *diverged = (a->estOut.faults & EST_FAULT_DIVERGED) != 0u;
    if (*diverged) {
        (void)estimator_reset(&a->est, &a->d.estP); /* re-initialize from TRIAD */
    }
    const bool lab = adcs_param_flag(a->active.frame_lab);
    float w0 = adcs_params_orbit_rate(&a->active);
    *w0_O = v3_is_finite(a->estOut.omega_ON_O) && a->estOut.valid ? a->estOut.omega_ON_O : v3_make(0.0f, 0.0f, -w0);
    if (lab) {
        /* A stand: the reference frame stands still in the lab, and the estimator's orbit
         * and field model describe no lab, so only the external attitude (the encoder) is. */
        *w0_O = v3_zero();
        *diverged = false;
    }
    *att_valid = a->estOut.valid && !lab;
    *q_BO = a->estOut.q_BO;
    *dcm_BO = a->estOut.dcm_BO;
    *w_BO = a->estOut.omega_BO_B;
    if (a->estOut.valid) {
        a->cnt.est_valid++;
    }
    /* External attitude (star tracker / SIL truth) overrides when present and sane. */
    Quatf qe;
    const float *qx = in->att_q_BO.q;
    float qn = adcs_sqrtf(qx[0] * qx[0] + qx[1] * qx[1] + qx[2] * qx[2] + qx[3] * qx[3]);
    if ((in->valid & ADCS_IN_ATT_EXT) != 0u && adcs_isfinitef(qn) && adcs_fabsf(qn - 1.0f) < ADCS_EXT_Q_NORM_TOL &&
        q_normalize(in->att_q_BO, &qe) == ADCS_OK && a->gyro.valid) {
        *q_BO = qe;
        *dcm_BO = q_to_dcm(qe);
        /* The gyro bias comes from the estimator when it agrees with the external attitude
         * (law (7)'s k_w/k_S ~ 1e4 s turns an uncorrected 0.01 deg/s bias into tens of degrees
         * of standing error); an estimator that disagrees (e.g. its field model is not the
         * one flown) has no trustworthy bias either. */
        bool agree = adcs_param_flag(a->active.att_ext_bias) && !lab && a->estOut.valid &&
                     q_angle(q_mul(q_conj(a->estOut.q_BO), qe)) < ADCS_EXT_BIAS_AGREE_RAD;
        Vec3f bias = agree ? a->estOut.bias_B : v3_zero();
        *w_BO = v3_sub(v3_sub(a->gyro.omega_B, bias), m3_mulv(*dcm_BO, *w0_O));
        *att_valid = true;
        *diverged = false;
        a->cnt.att_ext_used++;
    }
}

/* A refused time stamp: the safe output with the bookkeeping fields filled in. */
static void stale_time_output(AdcsApp *a, const AdcsSensorInput *in, AdcsCycleOutput *out)
{
    a->cnt.time_stale++;
    a->faults |= ADCS_FAULT_TIME;
    safe_output(a, in, out);
    out->faults = a->faults;
    out->coil_seq = a->coil.seq;
    out->wheel_seq = a->wheel.seq;
    out->mode_reason = a->modes.last_reason;
    out->mode_events = a->modes.n_events;
}

/* Which sensors count as present this cycle (a sensor is lost after sens.loss_s without an
 * accepted sample; the magnetometer is given loss_s from boot to deliver its first). */
typedef struct {
    bool mag_ok, gyro_ok, wheels_ok;
    bool mag_norm_bad, wheel_fault, tcu_lost;
} SensorHealth;

static SensorHealth sensor_health(AdcsApp *a, const AdcsSensorInput *in, uint64_t t, bool wheels_ok)
{
    float loss = a->active.sens_loss_s;
    SensorHealth h;
    h.mag_ok = a->mag.valid || (a->mag_seen && secs(t, a->t_mag_ok_us) < loss) ||
               (!a->mag_seen && secs(t, a->t_boot_us) < loss);
    h.gyro_ok = a->gyro_seen && secs(t, a->t_gyro_ok_us) < loss;
    h.wheels_ok = wheels_ok;
    if (!h.mag_ok) a->faults |= ADCS_FAULT_MAG_LOST;
    if (!h.gyro_ok) a->faults |= ADCS_FAULT_GYRO_LOST;
    if (!h.wheels_ok) a->faults |= ADCS_FAULT_WHEELS_LOST;
    if (a->act_fault) a->faults |= ADCS_FAULT_ACTUATOR;
    h.wheel_fault = a->wheel_fault;
    h.tcu_lost = tcu_lost(a, in, t);
    h.mag_norm_bad = false; /* filled after the attitude step (needs the model field) */
    if (h.wheel_fault) a->faults |= ADCS_FAULT_WHEEL_RESP;
    if (h.tcu_lost) a->faults |= ADCS_FAULT_TCU_LOST;
    return h;
}

/* The time-tagged (stored) mode command: issued at mode.tt_t_s, retried while refused.
 * Returns true when it was issued this cycle. */
static bool time_tagged_command(AdcsApp *a, uint64_t t)
{
    float tt_s = a->active.mode_tt_t_s;
    uint64_t tt_us = (uint64_t)(uint32_t)tt_s * 1000000u + (uint64_t)(uint32_t)((tt_s - floorf(tt_s)) * 1.0e6f);
    if (a->params_hold || a->tt_done || a->active.mode_tt_mode < 0.0f || a->cmd_mode != ADCS_MODE_NONE || t < tt_us ||
        t < a->tt_next_us) {
        return false;
    }
    a->cmd_mode = (uint8_t)a->active.mode_tt_mode;
    a->tt_tries++;
    a->tt_next_us = t + ADCS_TT_RETRY_US;
    return true;
}

/* The mode manager's cycle, with the command bookkeeping around it. */
static uint8_t mode_step(AdcsApp *a, uint64_t t, const SensorHealth *h, bool att_valid, bool diverged)
{
    bool tt_now = time_tagged_command(a, t);
    /* The slew outcome of the previous cycle. */
    bool slew_done = a->modes.mode == ADCS_MODE_SLEW && a->slew.started && a->slewOut.done;
    AdcsModeInputs mi = {t,         a->gyro.valid ? v3_norm(a->gyro.omega_B) : -1.0f,
                         h->mag_ok, h->gyro_ok, h->wheels_ok, att_valid, diverged, a->act_fault, slew_done,
                         a->slew_failed, a->cmd_mode, h->mag_norm_bad, h->wheel_fault, h->tcu_lost};
    uint32_t nev = a->modes.n_events;
    const AdcsModeParams *mp = &a->d.modeP;
    AdcsModeParams held;
    if (a->params_hold) {
        held = a->d.modeP; /* refused boot set: no autonomous transition */
        held.autonomous = false;
        mp = &held;
    }
    uint8_t mode = adcs_modes_update(&a->modes, mp, &mi);
    if (a->params_hold && a->modes.entered && a->modes.last_reason == ADCS_REASON_GROUND_CMD &&
        mode != (uint8_t)ADCS_MODE_SAFE) {
        a->params_hold = false; /* the ground chose to fly the defaults */
    }
    if (a->cmd_mode != ADCS_MODE_NONE && a->modes.n_events > nev && a->modes.last_reason == ADCS_REASON_CMD_REFUSED) {
        a->cnt.cmd_rejects++;
    }
    if (tt_now && (a->modes.last_reason == ADCS_REASON_GROUND_CMD || a->tt_tries >= ADCS_TT_MAX_TRIES)) {
        a->tt_done = true;
    }
    a->cmd_mode = ADCS_MODE_NONE;
    a->slew_failed = false;
    if (a->modes.entered && mode == ADCS_MODE_POINT && a->modes.last_reason == ADCS_REASON_SLEW_DONE) {
        a->cnt.slew_done++;
    }
    return mode;
}

/* What this cycle's law works from. */
typedef struct {
    uint64_t t;
    Mat3f    dcm_BO;
    Vec3f    w_BO, w0_O, h_B, wheel_speed;
    Quatf    q_BO;
    bool     att_valid, wheels_ok;
    bool     fresh; /**< this magnetic period's clean magnetometer sample came this cycle */
} LawInput;

/* What it commands: the dipole (held over the period), the wheel-momentum rate, or the
 * slew's own wheel voltages. */
typedef struct {
    Vec3f m, hdot;
    bool  sat, wheels_by_slew;
} LawOutput;

/* ---- entry actions, one per mode (NULL: none besides the common resets) */
static void enter_slew(AdcsApp *a, const LawInput *li)
{
    SlewPlan plan;
    (void)slew_plan_from_attitude(&a->d.slewP, li->q_BO, a->d.q_TO, li->wheel_speed, a->d.inertia_B, &plan);
    if (plan.status != ADCS_OK || slew_start(&a->slew, &a->d.slewP, &plan, li->q_BO, li->t) != ADCS_OK) {
        a->slew_failed = true; /* the mode manager moves to POINT (hold) next cycle */
    }
    htrack_reset(&a->ht, li->h_B); /* a refused plan holds with law (6): track from here */
}

static void enter_point(AdcsApp *a, const LawInput *li) { htrack_reset(&a->ht, li->h_B); }

/* ---- laws, one per mode.  The magnetic laws run once per magnetic period, on its clean
 * sample; their dipole is held over the period. */
static AdcsStatus law_detumble(AdcsApp *a, const LawInput *li, LawOutput *lo)
{
    if (!li->fresh) {
        return ADCS_OK;
    }
    AdcsStatus st = bdot_update(&a->bdot, &a->d.bdotP, a->mag.b_B, li->t, a->mag.gap, &lo->m, &lo->sat);
    return st == ADCS_E_STATE ? ADCS_OK : st; /* priming the derivative: zero dipole this period */
}

static AdcsStatus law_stabilize(AdcsApp *a, const LawInput *li, LawOutput *lo)
{
    return li->fresh ? magctrl_update(&a->mc, &a->d.mcP, li->dcm_BO, li->w_BO, a->mag.b_B, &lo->m, &lo->sat)
                     : ADCS_OK;
}

/* Law (6) in the target frame T (fixed in O) on the wheels, the coils unloading them. */
static AdcsStatus law_point(AdcsApp *a, const LawInput *li, LawOutput *lo)
{
    /* dcm_BT = dcm_BO dcm_OT */
    Mat3f dcm_BT = m3_mul(li->dcm_BO, m3_transpose(q_to_dcm(a->d.q_TO)));
    Vec3f w0_T = m3_mulv(q_to_dcm(a->d.q_TO), li->w0_O);
    Vec3f M;
    AdcsStatus st = ideal_law_torque(&a->d.ilP, dcm_BT, li->w_BO, w0_T, v3_zero(), &M, &lo->sat);
    a->torque_wheel_B = M;
    if (li->fresh) {
        /* refused: no unloading dipole this period (the module zeroed it), law (6) goes on */
        if (unload_update(&a->ul, &a->d.ulP, li->h_B, a->mag.b_B, &lo->m, &lo->sat) != ADCS_OK) {
            count_law_error(a);
        }
    }
    /* Wheels make M and absorb the unloading torque while the coils are on:
     * dH/dt = -M - w x H + m x B. */
    Vec3f w_BN = v3_add(li->w_BO, m3_mulv(li->dcm_BO, li->w0_O));
    float on_c = coil_window_cycle_on_time(&a->d.winP, a->active.cycle_period_s, a->mtq_phase);
    Vec3f tau_m = v3_scale(v3_cross(lo->m, a->mag.b_B), on_c / a->active.cycle_period_s);
    Vec3f hdot = v3_add(v3_sub(v3_scale(M, -1.0f), v3_cross(w_BN, li->h_B)), tau_m);
    /* Momentum tracking (core/control/htrack.h), from the momentum at mode entry. */
    lo->hdot = htrack_update(&a->ht, &a->d.htP, li->h_B, hdot);
    return st;
}

static AdcsStatus law_slew(AdcsApp *a, const LawInput *li, LawOutput *lo)
{
    if (!a->slew.started) {
        return law_point(a, li, lo); /* no plan (refused): hold until the mode manager moves to POINT */
    }
    SlewInput si = {li->t, li->q_BO, li->w_BO, li->wheel_speed, li->att_valid, li->wheels_ok};
    /* A degraded cycle still commands the slew's own fallback (feedforward, or the last
     * voltages); it is counted like any refusing law. */
    if (slew_update(&a->slew, &a->d.slewP, &si, &a->slewOut) != ADCS_OK) {
        count_law_error(a);
    }
    lo->wheels_by_slew = true;
    lo->m = v3_zero(); /* no magnetic torque inside the planned slew */
    return ADCS_OK;
}

/* Per mode: what entering it does and which law it flies (its actuators and preconditions
 * are adcs_mode_spec's). */
typedef struct {
    void (*enter)(AdcsApp *a, const LawInput *li);
    AdcsStatus (*law)(AdcsApp *a, const LawInput *li, LawOutput *lo);
} ModeActions;

static const ModeActions k_mode_actions[] = {
    [ADCS_MODE_SAFE] = {NULL, NULL},
    [ADCS_MODE_DETUMBLE] = {NULL, law_detumble},
    [ADCS_MODE_STABILIZE] = {NULL, law_stabilize},
    [ADCS_MODE_SLEW] = {enter_slew, law_slew},
    [ADCS_MODE_POINT] = {enter_point, law_point},
};
ADCS_MODE_ROWS_CHECK(actions, k_mode_actions);

/* Entering a mode: a fresh derivative and no slew left over, then the mode's own action. */
static void enter_mode(AdcsApp *a, uint8_t mode, const LawInput *li)
{
    bdot_reset(&a->bdot);
    slew_reset(&a->slew);
    memset(&a->slewOut, 0, sizeof a->slewOut);
    if (mode < (uint8_t)ADCS_MODE_COUNT && k_mode_actions[mode].enter != NULL) {
        k_mode_actions[mode].enter(a, li);
    }
}

/* The mode's law; a refusal is counted and commands nothing. */
static AdcsStatus run_law(AdcsApp *a, uint8_t mode, const LawInput *li, LawOutput *lo)
{
    if (a->modes.entered || a->mtq_phase == 0u) {
        a->m_hold_B = v3_zero(); /* new mode or new period: nothing held until the law runs */
    }
    lo->m = a->m_hold_B;
    lo->hdot = v3_zero();
    lo->sat = false;
    lo->wheels_by_slew = false;
    AdcsStatus st = ADCS_OK;
    if (mode < (uint8_t)ADCS_MODE_COUNT && k_mode_actions[mode].law != NULL) {
        st = k_mode_actions[mode].law(a, li, lo);
    } else {
        lo->m = v3_zero();
    }
    if (st != ADCS_OK) {
        count_law_error(a);
        lo->m = v3_zero();
        lo->hdot = v3_zero();
    }
    lo->m = dipole_fitted(lo->m, (unsigned)a->active.coil_axes); /* for every law */
    a->m_hold_B = lo->m;
    a->m_law_B = lo->m;
    return st;
}

/* Coils inside the window with mean-torque compensation and the limit; wheels by momentum
 * rate or by the slew's voltages; the actuator check's expected currents for next cycle. */
static void command_actuators(AdcsApp *a, uint8_t mode, const LawInput *li, const LawOutput *lo)
{
    const AdcsModeSpec *spec = adcs_mode_spec(mode);
    Vec3f m = lo->m;
    float on_total = coil_window_on_time(&a->d.winP);
    float on = coil_window_cycle_on_time(&a->d.winP, a->active.cycle_period_s, a->mtq_phase);
    if (adcs_param_flag(a->active.mtq_avg_comp) && on_total > 0.0f) {
        m = v3_scale(m, a->d.winP.period_s / on_total);
        (void)dipole_saturate(&m, a->active.coil_m_max, BDOT_SAT_SCALE);
    }
    bool drive = spec->coils && on > 0.0f && v3_norm(m) > 0.0f;
    (void)coil_command(&a->act, &a->d.coilP, m, on, drive, &a->coil);
    if (a->coil.enable != 0u) {
        a->coils_ever_on = true;
        a->t_coils_off_us = li->t + (uint64_t)(uint32_t)(on * 1.0e6f + 0.5f);
    }
    bool wheels = spec->wheels && li->wheels_ok;
    if (lo->wheels_by_slew) {
        (void)wheel_command_voltage(&a->act, &a->d.wheelP, a->slewOut.wheel_voltage_V, wheels, &a->wheel);
    } else {
        (void)wheel_command(&a->act, &a->d.wheelP, li->h_B, lo->hdot, wheels, &a->wheel);
    }
    a->coils_were_on = a->coil.enable != 0u;
    /* Our own torques: coils driven or a wheel voltage within the last magnetic period (the
     * coils-off window included).  Without them the gyro's repeats are no frozen evidence. */
    if (a->coil.enable != 0u ||
        (a->wheel.enable != 0u &&
         v3_norm(v3_make(a->wheel.voltage[0], a->wheel.voltage[1], a->wheel.voltage[2])) > 0.0f)) {
        a->t_torque_us = li->t;
        a->torque_seen = true;
    }
    a->torqued = a->torque_seen &&
                 secs(li->t, a->t_torque_us) <= a->d.winP.period_s + a->active.cycle_period_s;
    for (int i = 0; i < 3; i++) {
        a->i_cmd_prev.v[i] = a->coil.enable ? a->coil.duty[i] * a->d.coilP.v_supply / a->d.coilP.res_ohm[i] : 0.0f;
    }
}

static void fill_output(const AdcsApp *a, const AdcsSensorInput *in, uint8_t mode, const LawInput *li,
                        AdcsStatus lst, AdcsCycleOutput *out)
{
    memset(out, 0, sizeof *out);
    out->seq = in->seq;
    out->mode = mode;
    /* Valid: the law ran, and a coils-only mode had this period's magnetometer sample (a
     * wheel mode's command does not wait for it; SAFE commands nothing). */
    const AdcsModeSpec *spec = adcs_mode_spec(mode);
    out->valid = (uint8_t)(lst == ADCS_OK && (!spec->coils || spec->wheels || a->mag.valid));
    out->cmd_counter = a->coil.seq;
    out->dipole_B = coil_dipole_from_duty(&a->d.coilP, a->coil.duty);
    for (int i = 0; i < 3; i++) {
        out->pwm_duty[i] = a->coil.duty[i];
        out->wheel_voltage[i] = a->wheel.voltage[i];
    }
    out->coil_on_time_s = a->coil.on_time_s;
    out->q_BO_est = li->q_BO;
    out->omega_BO_est = li->w_BO;
    out->gyro_bias_est = a->estOut.bias_B;
    out->faults = a->faults;
    out->att_valid = (uint8_t)li->att_valid;
    out->coil_enable = a->coil.enable;
    out->coil_seq = a->coil.seq;
    out->wheel_enable = a->wheel.enable;
    out->wheel_seq = a->wheel.seq;
    out->mode_reason = a->modes.last_reason;
    out->mode_events = a->modes.n_events;
}

void adcs_app_cycle(AdcsApp *a, const AdcsSensorInput *in, AdcsCycleOutput *out)
{
    uint64_t t = in->t_us;
    a->cnt.cycles++;
    a->faults &= ADCS_FAULT_PARAMS;
    if (a->have_time && t <= a->t_prev_us) {
        stale_time_output(a, in, out); /* repeated or backwards time: refused, safe output */
        return;
    }
    if (!a->have_time) {
        a->t_boot_us = t;
    }
    a->have_time = true;
    a->t_prev_us = t;
    if (a->staged_ready) {
        swap_params(a, t);
    }

    LawInput li;
    li.t = t;
    li.wheel_speed = in->wheel_speed;
    bool wheels_ok, diverged;
    sensors_step(a, in, &li.h_B, &wheels_ok);
    SensorHealth h = sensor_health(a, in, t, wheels_ok);
    li.wheels_ok = h.wheels_ok;
    attitude_step(a, in, &li.dcm_BO, &li.w_BO, &li.q_BO, &li.w0_O, &li.att_valid, &diverged);
    if (!li.att_valid || diverged) a->faults |= ADCS_FAULT_EST;
    mag_norm_check(a, t);
    h.mag_norm_bad = a->mnorm_bad;
    if (h.mag_norm_bad) a->faults |= ADCS_FAULT_MAG_NORM;
    li.fresh = a->mag_fresh;

    uint8_t mode = mode_step(a, t, &h, li.att_valid, diverged);
    if (a->modes.entered) {
        enter_mode(a, mode, &li);
    }
    LawOutput lo;
    AdcsStatus lst = run_law(a, mode, &li, &lo);
    command_actuators(a, mode, &li, &lo);
    fill_output(a, in, mode, &li, lst, out);
}

AdcsStatus adcs_app_step_hal(AdcsApp *app, const AdcsHal *hal)
{
    AdcsStatus first = ADCS_OK;
    AdcsSensorInput in;
    memset(&in, 0, sizeof in);
    if (hal->read_sensors != NULL) {
        AdcsStatus st = hal->read_sensors(hal->ctx, &in);
        if (st != ADCS_OK) {
            first = st;
            in.valid = 0u; /* nothing from a failed read is trusted */
            if (hal->time_us != NULL) {
                in.t_us = hal->time_us(hal->ctx);
            }
        }
    }
    const bool tcu = hal->can_send != NULL && hal->can_recv != NULL;
    if (tcu) {
        adcs_tcu_input(&app->tcu, hal->can_recv, hal->ctx, &in);
    }
    AdcsCycleOutput out;
    adcs_app_cycle(app, &in, &out);
    AdcsStatus st = ADCS_OK;
    if (tcu) {
        if ((st = adcs_tcu_output(&app->tcu, hal->can_send, hal->ctx, &out)) != ADCS_OK && first == ADCS_OK) {
            first = st;
        }
        if (!adcs_tcu_healthy(&app->tcu)) {
            app->faults |= ADCS_FAULT_TCU; /* this cycle's commands did not reach the unit */
            out.faults |= ADCS_FAULT_TCU;
        }
    }
    if (hal->write_coils != NULL && (st = hal->write_coils(hal->ctx, &app->coil)) != ADCS_OK && first == ADCS_OK) {
        first = st;
    }
    if (hal->write_wheels != NULL && (st = hal->write_wheels(hal->ctx, &app->wheel)) != ADCS_OK && first == ADCS_OK) {
        first = st;
    }
    if (hal->write_output != NULL && (st = hal->write_output(hal->ctx, &out)) != ADCS_OK && first == ADCS_OK) {
        first = st;
    }
    if (hal->watchdog_kick != NULL) {
        hal->watchdog_kick(hal->ctx);
    }
    return first;
}

static const char *const k_health_names[ADCS_HEALTH_N] = {
    "cycles", "time_stale", "mag_rejects", "gyro_rejects", "sensor_gaps", "param_swaps", "param_rejects",
    "cmd_rejects", "law_errors", "bdot_saturated", "magctrl_saturated", "coil_saturated", "wheel_saturated",
    "mode_events", "est_valid_cycles", "faults", "tcu_cycles", "tcu_link_faults", "tcu_safe_cycles",
    "tcu_tlm_timeouts", "tcu_rx_rejects", "tcu_send_errors"};

static int32_t sat32(uint32_t v) { return v > 0x7FFFFFFFu ? 0x7FFFFFFF : (int32_t)v; }

static uint32_t rejects(const SensCounters *c)
{
    return c->invalid_flag + c->stale + c->nonfinite + c->range + c->frozen + c->jump;
}

void adcs_app_health(const AdcsApp *a, int32_t out[ADCS_HEALTH_N])
{
    out[0] = sat32(a->cnt.cycles);
    out[1] = sat32(a->cnt.time_stale);
    out[2] = sat32(rejects(&a->mag.cnt));
    out[3] = sat32(rejects(&a->gyro.cnt));
    out[4] = sat32(a->mag.cnt.gaps + a->gyro.cnt.gaps);
    out[5] = sat32(a->cnt.param_swaps);
    out[6] = sat32(a->cnt.param_rejects);
    out[7] = sat32(a->cnt.cmd_rejects);
    out[8] = sat32(a->cnt.law_errors);
    out[9] = sat32(a->bdot.nSat);
    out[10] = sat32(a->mc.nSat);
    out[11] = sat32(a->act.nCoilSat);
    out[12] = sat32(a->act.nWheelSat);
    out[13] = sat32(a->modes.n_events);
    out[14] = sat32(a->cnt.est_valid);
    out[15] = sat32(a->faults);
    const TcuLinkCounters *lc = &a->tcu.s.cnt;
    out[16] = sat32(a->tcu.cnt.cycles);
    out[17] = sat32(a->tcu.s.faults);
    out[18] = sat32(lc->safe_cycles);
    out[19] = sat32(lc->tlm_timeouts);
    out[20] = sat32(lc->rx_bad_id + lc->rx_bad_flags + lc->rx_bad_dlc + lc->rx_bad_crc + lc->rx_bad_range +
                    lc->rx_repeated + lc->rx_stale);
    out[21] = sat32(a->tcu.cnt.send_errors);
}

const char *adcs_app_health_name(int slot)
{
    return (slot >= 0 && slot < ADCS_HEALTH_N) ? k_health_names[slot] : NULL;
}
