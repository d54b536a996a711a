/* Check suite for firmware/app/adcs_app: the cycle's data flow, determinism, safe outputs
 * on bad time and lost sensors, ground commands, the actuator-fault latch, and
 * adcs_app_step_hal through a fake HAL; the stand options frame.lab and coil.axes. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "app/adcs_app.h"
#include "test_util.h"

static AdcsApp app, app2; /* large: static storage, as on the board */

static AdcsSensorInput sample(uint32_t k)
{
    AdcsSensorInput in;
    memset(&in, 0, sizeof in);
    in.seq = k;
    in.t_us = 1000000u + (uint64_t)k * 100000u; /* 10 Hz */
    double t = k * 0.1, w = 0.035;              /* inertially fixed field seen from a body spinning at +2 deg/s about z */
    in.mag_B = v3_make((float)(3e-5 * cos(w * t)), (float)(-3e-5 * sin(w * t)), 1e-5f);
    in.gyro_B = v3_make(0.0f, 0.0f, (float)w);
    in.sun_B = v3_make(1.0f, 0.0f, 0.0f);
    in.valid = ADCS_IN_MAG | ADCS_IN_GYRO;
    return in;
}

static void init(AdcsApp *a)
{
    AdcsParams p;
    adcs_params_default(&p);
    /* sample()'s gyro is exactly constant: the default stuck check (gyro.max_repeats) would
     * call it frozen after 30 s; test_fdir.c and tests/py/test_fdir.py fly that check. */
    p.gyro_max_repeats = 0.0f;
    ck_assert_int_eq(adcs_app_init(a, &p), ADCS_OK);
}

START_TEST(test_boot_safe_then_detumble_commands)
{
    init(&app);
    AdcsCycleOutput out;
    AdcsSensorInput in = sample(0);
    adcs_app_cycle(&app, &in, &out);
    ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    ck_assert_uint_eq(out.coil_enable, 0);
    ck_assert_uint_eq(out.wheel_enable, 0);
    ck_assert_uint_eq(out.seq, 0);
    for (uint32_t k = 1; k <= 105; k++) {
        in = sample(k);
        adcs_app_cycle(&app, &in, &out);
        ck_assert_uint_eq(out.seq, k);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_DETUMBLE);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_SAFE_HOLD_DONE);
    ck_assert_uint_eq(out.coil_enable, 1);
    ck_near(out.coil_on_time_s, 0.1, 1e-6); /* a whole 0.1 s cycle inside the 0.9 s window */
    ck_assert(v3_norm(out.dipole_B) > 0.1f);
    /* Mean torque over the cycle (on 80 %) brakes the spin about z. */
    Vec3f T = v3_cross(out.dipole_B, in.mag_B);
    ck_assert(T.v[2] < 0.0f);
    ck_assert_uint_eq(out.coil_seq, out.cmd_counter);
    ck_assert(out.valid);
}
END_TEST

START_TEST(test_deterministic_bit_for_bit)
{
    init(&app);
    init(&app2);
    for (uint32_t k = 0; k < 400; k++) {
        AdcsSensorInput in = sample(k);
        in.valid |= ADCS_IN_SUN; /* the MEKF (TRIAD init, updates, gating) runs too */
        in.sun_B = v3_make((float)cos(0.01 * k), (float)sin(0.01 * k), 0.3f);
        if (k % 37 == 5) {
            in.mag_B.v[1] = NAN; /* a few rejections on the way */
        }
        AdcsCycleOutput o1, o2;
        adcs_app_cycle(&app, &in, &o1);
        adcs_app_cycle(&app2, &in, &o2);
        ck_assert_msg(memcmp(&o1, &o2, sizeof o1) == 0, "outputs differ at cycle %u", k);
    }
    ck_assert(app.mag.cnt.nonfinite >= 1);
    ck_assert(app.cnt.mag_polluted > 200); /* DETUMBLE: read once per magnetic period */
    int32_t h[ADCS_HEALTH_N];
    adcs_app_health(&app, h);
    ck_assert_int_eq(h[0], 400);
    ck_assert_int_eq(h[2], (int32_t)app.mag.cnt.nonfinite);
    ck_assert_str_eq(adcs_app_health_name(2), "mag_rejects");
    ck_assert_ptr_null(adcs_app_health_name(ADCS_HEALTH_N));
    for (int i = 0; i < ADCS_HEALTH_N; i++) {
        ck_assert_ptr_nonnull(adcs_app_health_name(i));
    }
}
END_TEST

START_TEST(test_stale_time_gives_safe_output)
{
    init(&app);
    AdcsCycleOutput out;
    uint32_t k = 0;
    for (; k < 125; k++) {
        AdcsSensorInput in = sample(k);
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.coil_enable, 1); /* phase 3 of the 10-cycle magnetic period */
    AdcsSensorInput in = sample(k - 1); /* repeated */
    adcs_app_cycle(&app, &in, &out);
    ck_assert(out.faults & ADCS_FAULT_TIME);
    ck_assert_uint_eq(out.coil_enable, 0);
    ck_near(out.pwm_duty[0], 0.0, 0.0);
    ck_assert_uint_eq(app.cnt.time_stale, 1);
    in = sample(k);
    adcs_app_cycle(&app, &in, &out);
    ck_assert(!(out.faults & ADCS_FAULT_TIME));
    ck_assert_uint_eq(out.coil_enable, 1);
}
END_TEST

START_TEST(test_mag_loss_falls_back_to_safe)
{
    init(&app);
    AdcsCycleOutput out;
    uint32_t k = 0;
    for (; k < 120; k++) {
        AdcsSensorInput in = sample(k);
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_DETUMBLE);
    for (; k < 120 + 49; k++) { /* 4.9 s of NaN: not yet lost (sens.loss_s = 5) */
        AdcsSensorInput in = sample(k);
        in.mag_B.v[0] = NAN;
        adcs_app_cycle(&app, &in, &out);
        if (k >= 130) {
            ck_near(out.pwm_duty[0], 0.0, 0.0); /* no clean field since: zero dipole */
            ck_assert_uint_eq(out.coil_enable, 0);
        }
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_DETUMBLE);
    for (; k < 120 + 52; k++) {
        AdcsSensorInput in = sample(k);
        in.valid &= ~ADCS_IN_MAG;
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_MAG_LOST);
    ck_assert(out.faults & ADCS_FAULT_MAG_LOST);
    ck_assert_uint_eq(app.mag.cnt.nonfinite, 48); /* k = 120 in the coils-on part; clean from 121 on */
    ck_assert(app.mag.cnt.invalid_flag >= 2);
}
END_TEST

START_TEST(test_magnetometer_spike_refused_before_estimator)
{
    /* The flown parameters (mag.jump_T): a 20 uT spike on the clean sample of one magnetic
     * period is refused by the sensor layer, counted in the health's mag_rejects, and the
     * estimator never sees it; the clean samples around it are taken. */
    init(&app);
    AdcsCycleOutput out;
    AdcsSensorInput in;
    for (uint32_t k = 0; k < 300; k++) {
        in = sample(k);
        adcs_app_cycle(&app, &in, &out);
    }
    int32_t h0[ADCS_HEALTH_N], h1[ADCS_HEALTH_N];
    adcs_app_health(&app, h0);
    uint32_t used0 = app.estOut.cnt.mag_used + app.estOut.cnt.mag_gated;
    /* A spike on successive cycles until one lands on a sample the app reads (within one
     * magnetic period); a spike while the coils pollute the reading is never read. */
    uint32_t k = 300;
    for (; k < 310 && app.mag.cnt.jump == 0u; k++) {
        in = sample(k);
        in.mag_B.v[0] += 20e-6f;
        adcs_app_cycle(&app, &in, &out);
    }
    adcs_app_health(&app, h1);
    ck_assert_uint_eq(app.mag.cnt.jump, 1);
    ck_assert_int_eq(h1[2], h0[2] + 1); /* mag_rejects */
    ck_assert_uint_eq(app.estOut.cnt.mag_used + app.estOut.cnt.mag_gated, used0);
    for (uint32_t end = k + 20u; k < end; k++) {
        in = sample(k);
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(app.mag.cnt.jump, 1);
    ck_assert(app.mag.valid || app.mag.cnt.accepted > 0u);
    ck_assert_uint_eq(out.mode, ADCS_MODE_DETUMBLE);
}
END_TEST

START_TEST(test_frozen_magnetometer_is_lost)
{
    init(&app);
    AdcsCycleOutput out;
    uint32_t k = 0;
    for (; k < 120; k++) {
        AdcsSensorInput in = sample(k);
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_DETUMBLE);
    AdcsSensorInput stuck = sample(k);
    for (; k < 120 + 300 && out.mode == ADCS_MODE_DETUMBLE; k++) { /* the register never updates */
        AdcsSensorInput in = sample(k);
        in.mag_B = stuck.mag_B;
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_MAG_LOST);
    ck_assert(app.mag.cnt.frozen > 0);
    /* 20 accepted repeats (mag.max_repeats) at ~1 s, then sens.loss_s = 5 s */
    ck_assert(k - 120 > 200 && k - 120 < 300);
}
END_TEST

START_TEST(test_ground_command_needs_attitude)
{
    init(&app);
    AdcsCycleOutput out;
    AdcsSensorInput in = sample(0);
    adcs_app_cycle(&app, &in, &out);
    adcs_app_command_mode(&app, ADCS_MODE_STABILIZE); /* no sun, no external attitude */
    in = sample(1);
    adcs_app_cycle(&app, &in, &out);
    ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_CMD_REFUSED);
    ck_assert_uint_eq(app.cnt.cmd_rejects, 1);
    adcs_app_command_mode(&app, ADCS_MODE_STABILIZE);
    in = sample(2);
    in.valid |= ADCS_IN_ATT_EXT;
    in.att_q_BO = q_identity();
    adcs_app_cycle(&app, &in, &out);
    ck_assert_uint_eq(out.mode, ADCS_MODE_STABILIZE);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_GROUND_CMD);
    ck_assert_uint_eq(out.att_valid, 1);
    /* omega_rel = gyro - dcm_BO (0, 0, -w0) for the identity attitude */
    ck_near(out.omega_BO_est.v[2], 0.035 + adcs_params_orbit_rate(&app.active), 1e-6);
    /* A non-unit external quaternion is refused. */
    in = sample(3);
    in.valid |= ADCS_IN_ATT_EXT;
    in.att_q_BO = (Quatf){{2.0f, 0.0f, 0.0f, 0.0f}};
    adcs_app_cycle(&app, &in, &out);
    ck_assert_uint_eq(out.att_valid, 0);
}
END_TEST

START_TEST(test_actuator_fault_latches_safe)
{
    init(&app);
    AdcsCycleOutput out;
    uint32_t k = 0;
    for (; k < 120; k++) {
        AdcsSensorInput in = sample(k);
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_DETUMBLE);
    for (; k < 160; k++) { /* TCU reports no current while coils are driven: 4 s > 3 s */
        AdcsSensorInput in = sample(k);
        in.valid |= ADCS_IN_TCU;
        in.coil_current = v3_zero();
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_ACT_FAULT);
    ck_assert(out.faults & ADCS_FAULT_ACTUATOR);
    /* From here the unit keeps reporting (its telemetry absent for tcu.loss_s would be a TCU
     * loss, ADCS_REASON_TCU_LOST), with the currents the coils were commanded. */
    for (; k < 400; k++) { /* latched: SAFE hold does not leave */
        AdcsSensorInput in = sample(k);
        in.valid |= ADCS_IN_TCU;
        in.coil_current = app.i_cmd_prev;
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    adcs_app_clear_faults(&app);
    for (; k < 520; k++) {
        AdcsSensorInput in = sample(k);
        in.valid |= ADCS_IN_TCU;
        in.coil_current = app.i_cmd_prev;
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_DETUMBLE);
}
END_TEST

static AdcsSensorInput wheel_sample(uint32_t k)
{
    AdcsSensorInput in = sample(k);
    in.gyro_B = v3_zero();
    in.mag_B = v3_make(2e-5f + 1e-9f * (float)(k % 7u), -1e-5f, 3e-5f); /* LSB-level noise: not frozen */
    in.wheel_speed = v3_make(10.0f, 0.0f, 0.0f);
    in.att_q_BO = q_identity();
    in.valid = ADCS_IN_MAG | ADCS_IN_GYRO | ADCS_IN_WHEELS | ADCS_IN_ATT_EXT;
    return in;
}

START_TEST(test_slew_and_point_commands)
{
    AdcsParams p;
    adcs_params_default(&p);
    p.slew_angle_deg = 30.0f;
    ck_assert_int_eq(adcs_app_init(&app, &p), ADCS_OK);
    AdcsCycleOutput out;
    AdcsSensorInput in = wheel_sample(0);
    adcs_app_cycle(&app, &in, &out);
    adcs_app_command_mode(&app, ADCS_MODE_SLEW);
    in = wheel_sample(1);
    adcs_app_cycle(&app, &in, &out);
    ck_assert_uint_eq(out.mode, ADCS_MODE_SLEW);
    ck_assert(app.slew.started);
    ck_assert_uint_eq(out.wheel_enable, 1);
    ck_assert_uint_eq(out.coil_enable, 0); /* no magnetic torque inside the planned slew */
    for (int i = 0; i < 3; i++) {
        ck_assert(fabsf(out.wheel_voltage[i]) <= 24.0f);
    }
    /* major axis x (e = x): the first cycle accelerates hard */
    ck_assert(fabsf(out.wheel_voltage[0]) > 1.0f);
    ck_assert_uint_eq(app.cnt.law_errors, 0);
    ck_assert_uint_eq(out.faults & ADCS_FAULT_LAW, 0);
    /* One tachometer sample flagged valid but not finite: the wheels are not lost yet, the
     * slew rejects the sample and runs on feedforward -- a refusal, counted as such. */
    in = wheel_sample(2);
    in.wheel_speed.v[1] = NAN;
    adcs_app_cycle(&app, &in, &out);
    ck_assert_uint_eq(out.mode, ADCS_MODE_SLEW);
    ck_assert_uint_eq(app.cnt.law_errors, 1);
    ck_assert_uint_ne(out.faults & ADCS_FAULT_LAW, 0);
    /* Wheels lost: SLEW falls back to STABILIZE (attitude still valid), wheels unpowered. */
    for (uint32_t k = 3; k < 3 + 60; k++) { /* > sens.loss_s */
        in = wheel_sample(k);
        in.valid &= ~ADCS_IN_WHEELS;
        adcs_app_cycle(&app, &in, &out);
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_STABILIZE);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_WHEELS_LOST);
    ck_assert_uint_eq(out.wheel_enable, 0);
    ck_near(out.wheel_voltage[0], 0.0, 0.0);
    /* POINT holds with law (6): the wheel voltage holds H (coast voltage is not zero). */
    adcs_app_command_mode(&app, ADCS_MODE_POINT);
    in = wheel_sample(100);
    adcs_app_cycle(&app, &in, &out);
    ck_assert_uint_eq(out.mode, ADCS_MODE_POINT);
    ck_assert_uint_eq(out.wheel_enable, 1);
    ck_assert(out.wheel_voltage[0] > 0.2f); /* ~ H / (mu I_M) = 1.5 / 3.93 V plus the law's part */
}
END_TEST

START_TEST(test_time_tagged_mode_command)
{
    AdcsParams p;
    adcs_params_default(&p);
    p.mode_tt_mode = (float)ADCS_MODE_STABILIZE;
    p.mode_tt_t_s = 3.0f; /* on-board clock: sample(k) is at 1 + 0.1 k s */
    p.mode_auto = 0.0f;
    ck_assert_int_eq(adcs_app_init(&app, &p), ADCS_OK);
    AdcsCycleOutput out;
    uint32_t k = 0;
    for (; k < 20; k++) { /* t < 3 s: nothing */
        AdcsSensorInput in = sample(k);
        adcs_app_cycle(&app, &in, &out);
        ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    }
    /* at 3 s: refused (no attitude), retried 10 s later with an attitude: accepted */
    AdcsSensorInput in = sample(k++);
    adcs_app_cycle(&app, &in, &out);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_CMD_REFUSED);
    for (; k < 200; k++) {
        in = sample(k);
        in.valid |= ADCS_IN_ATT_EXT;
        in.att_q_BO = q_identity();
        adcs_app_cycle(&app, &in, &out);
        if (k < 120) {
            ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
        }
    }
    ck_assert_uint_eq(out.mode, ADCS_MODE_STABILIZE);
    ck_assert_uint_eq(app.tt_tries, 2);
    ck_assert(app.tt_done);
}
END_TEST

/* ---- fake HAL ---- */
typedef struct {
    uint32_t k, reads, coil_writes, wheel_writes, out_writes, kicks;
    bool fail_read;
    CoilCommand coil;
    AdcsCycleOutput out;
} FakeHal;

static AdcsStatus fake_read(void *ctx, AdcsSensorInput *in)
{
    FakeHal *f = ctx;
    f->reads++;
    *in = sample(f->k++);
    return f->fail_read ? ADCS_E_INVALID : ADCS_OK;
}
static uint64_t fake_time(void *ctx) { return 1000000u + (uint64_t)((FakeHal *)ctx)->k * 100000u; }
static AdcsStatus fake_coils(void *ctx, const CoilCommand *c)
{
    ((FakeHal *)ctx)->coil_writes++;
    ((FakeHal *)ctx)->coil = *c;
    return ADCS_OK;
}
static AdcsStatus fake_wheels(void *ctx, const WheelCommand *c)
{
    (void)c;
    ((FakeHal *)ctx)->wheel_writes++;
    return ADCS_OK;
}
static AdcsStatus fake_out(void *ctx, const AdcsCycleOutput *o)
{
    ((FakeHal *)ctx)->out_writes++;
    ((FakeHal *)ctx)->out = *o;
    return ADCS_OK;
}
static void fake_kick(void *ctx) { ((FakeHal *)ctx)->kicks++; }

START_TEST(test_step_hal)
{
    init(&app);
    FakeHal f;
    memset(&f, 0, sizeof f);
    AdcsHal hal = {&f, fake_time, fake_read, fake_coils, fake_wheels, NULL, NULL, fake_kick, fake_out};
    for (int i = 0; i < 120; i++) {
        ck_assert_int_eq(adcs_app_step_hal(&app, &hal), ADCS_OK);
    }
    ck_assert_uint_eq(f.reads, 120);
    ck_assert_uint_eq(f.coil_writes, 120);
    ck_assert_uint_eq(f.wheel_writes, 120);
    ck_assert_uint_eq(f.kicks, 120);
    ck_assert_uint_eq(f.out.mode, ADCS_MODE_DETUMBLE);
    ck_assert_uint_eq(f.coil.enable, 1);
    ck_assert_uint_eq(f.coil.seq, f.out.coil_seq);
    f.fail_read = true; /* failed reads: nothing trusted, still cycles and kicks */
    for (int i = 0; i < 11; i++) {
        ck_assert_int_eq(adcs_app_step_hal(&app, &hal), ADCS_E_INVALID);
    }
    ck_assert_uint_eq(f.kicks, 131);
    /* the period's dipole may finish; the next period has no clean field: coils off */
    ck_assert_uint_eq(f.coil.enable, 0);
    ck_near(f.coil.duty[0], 0.0, 0.0);
}
END_TEST

/* Cycles of the spinning-body sample from sample number k0; returns the last output. */
static AdcsCycleOutput run_cycles(AdcsApp *a, uint32_t k0, uint32_t n)
{
    AdcsCycleOutput out;
    memset(&out, 0, sizeof out);
    for (uint32_t k = k0; k < k0 + n; k++) {
        AdcsSensorInput in = sample(k);
        adcs_app_cycle(a, &in, &out);
    }
    return out;
}

/* A refused boot set: the defaults fly only in SAFE until the ground decides. */
START_TEST(test_refused_params_hold_safe)
{
    AdcsParams bad;
    adcs_params_default(&bad);
    bad.coil_deadband = 2.0f; /* above the table's limit */
    ck_assert_int_eq(adcs_app_init(&app, &bad), ADCS_E_RANGE);
    ck_assert(app.params_hold);
    int k = adcs_app_refused_param(&app);
    ck_assert_int_eq(k, adcs_params_index("coil.deadband"));
    ck_assert_int_ge(k, 0);
    ck_assert_str_eq(adcs_params_info(k)->name, "coil.deadband");
    ck_assert_ptr_eq(adcs_params_find("coil.deadband"), adcs_params_info(k));
    ck_near(app.boot_param_error.value, 2.0, 0.0);
    ck_assert_str_eq(app.last_param_error.name, "coil.deadband");
    /* Three SAFE hold times with healthy sensors: still SAFE, nothing logged after boot. */
    uint32_t n_hold = (uint32_t)(3.0f * app.active.mode_safe_hold_s / app.active.cycle_period_s);
    AdcsCycleOutput out = run_cycles(&app, 0, n_hold);
    ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    ck_assert_uint_eq(out.mode_events, 1);
    AdcsModeEvent ev;
    ck_assert(adcs_modes_event(&app.modes, 0, &ev));
    ck_assert_uint_eq(ev.reason, ADCS_REASON_BOOT);
    ck_assert(out.faults & ADCS_FAULT_PARAMS);
    ck_assert_uint_eq(out.coil_enable, 0);
    /* A later refused set-by-name does not lose the boot reason. */
    AdcsParamError e;
    ck_assert_int_ne(adcs_app_set_param(&app, "no.such", 1.0f, &e), ADCS_OK);
    ck_assert_int_eq(adcs_app_refused_param(&app), k);
    /* The ground confirming SAFE keeps the hold. */
    adcs_app_command_mode(&app, ADCS_MODE_SAFE);
    out = run_cycles(&app, n_hold, n_hold);
    ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    ck_assert(app.params_hold);
    /* A valid set swapped in: the fault clears, the SAFE hold (long over) lets it go. */
    AdcsParams good;
    adcs_params_default(&good);
    ck_assert_int_eq(adcs_app_load_params(&app, &good, &e), ADCS_OK);
    out = run_cycles(&app, 2u * n_hold, 1);
    ck_assert(!app.params_hold);
    ck_assert_uint_eq(out.faults & ADCS_FAULT_PARAMS, 0);
    ck_assert_uint_eq(out.mode, ADCS_MODE_DETUMBLE);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_SAFE_HOLD_DONE);
    ck_assert_int_eq(adcs_app_refused_param(&app), k); /* the boot record stays */

    /* Or the ground commands a mode: accepted, the defaults fly (the fault stays). */
    ck_assert_int_ne(adcs_app_init(&app, &bad), ADCS_OK);
    out = run_cycles(&app, 0, n_hold);
    ck_assert_uint_eq(out.mode, ADCS_MODE_SAFE);
    adcs_app_command_mode(&app, ADCS_MODE_DETUMBLE);
    out = run_cycles(&app, n_hold, 1);
    ck_assert_uint_eq(out.mode, ADCS_MODE_DETUMBLE);
    ck_assert_uint_eq(out.mode_reason, ADCS_REASON_GROUND_CMD);
    ck_assert(!app.params_hold);
    ck_assert(out.faults & ADCS_FAULT_PARAMS);

    /* No set at all: refused without a parameter to name. */
    ck_assert_int_eq(adcs_app_init(&app, NULL), ADCS_E_PARAM);
    ck_assert_int_eq(adcs_app_refused_param(&app), -2);
    ck_assert(app.params_hold);
}
END_TEST

/* Negative control: the same run with the set accepted leaves SAFE after the hold time. */
START_TEST(test_accepted_params_leave_safe)
{
    init(&app);
    ck_assert_int_eq(adcs_app_refused_param(&app), -1);
    ck_assert(!app.params_hold);
    uint32_t n_hold = (uint32_t)(3.0f * app.active.mode_safe_hold_s / app.active.cycle_period_s);
    AdcsCycleOutput out = run_cycles(&app, 0, n_hold);
    ck_assert_uint_ne(out.mode, ADCS_MODE_SAFE);
    ck_assert_uint_eq(out.faults & ADCS_FAULT_PARAMS, 0);
    ck_assert_int_eq(adcs_params_index("no.such"), -1);
    ck_assert_int_eq(adcs_params_index(NULL), -1);
}
END_TEST

/* ---- frame.lab (a ground stand) and coil.axes ---- */

/* Defaults plus name = value pairs, each set by name as the ground would; then init. */
static void init_named(AdcsApp *a, const char *const *names, const float *vals, int n)
{
    AdcsParams p;
    adcs_params_default(&p);
    AdcsParamError e;
    ck_assert_int_eq(adcs_params_set(&p, "gyro.max_repeats", 0.0f, &e), ADCS_OK); /* see init() */
    for (int i = 0; i < n; i++) {
        ck_assert_msg(adcs_params_set(&p, names[i], vals[i], &e) == ADCS_OK, "set %s", names[i]);
    }
    ck_assert_int_eq(adcs_app_init(a, &p), ADCS_OK);
}

/* q_BO = (cos(a/2), 0, sin(a/2), 0): a rotation by a about body y. */
static Quatf q_about_y(float ang) { return (Quatf){{cosf(0.5f * ang), 0.0f, sinf(0.5f * ang), 0.0f}}; }

START_TEST(test_lab_frame_estimator_attitude_never_valid)
{
    /* Mag + gyro + sun all valid: in orbit the TRIAD/MEKF would give an attitude within a
     * few cycles; on a stand its orbit and field model describe no lab, so none is. */
    const char *const n[] = {"frame.lab"};
    const float v[] = {1.0f};
    init_named(&app, n, v, 1);
    AdcsCycleOutput out;
    for (uint32_t k = 0; k < 400; k++) {
        AdcsSensorInput in = sample(k);
        in.valid |= ADCS_IN_SUN;
        in.sun_B = v3_make((float)cos(0.01 * k), (float)sin(0.01 * k), 0.3f);
        adcs_app_cycle(&app, &in, &out);
        ck_assert_msg(out.att_valid == 0, "attitude valid at cycle %u", k);
        ck_assert(out.faults & ADCS_FAULT_EST);
    }
    /* Negative control: the same run in orbit gives the estimator's attitude. */
    init(&app2);
    bool seen = false;
    for (uint32_t k = 0; k < 400; k++) {
        AdcsSensorInput in = sample(k);
        in.valid |= ADCS_IN_SUN;
        in.sun_B = v3_make((float)cos(0.01 * k), (float)sin(0.01 * k), 0.3f);
        adcs_app_cycle(&app2, &in, &out);
        seen = seen || out.att_valid != 0;
    }
    ck_assert(seen);
}
END_TEST

START_TEST(test_lab_frame_rate_is_gyro_minus_bias)
{
    /* omega_BO = gyro - bias - dcm_BO omega0_O with omega0 = 0 in the lab: the calibrated
     * gyro itself.  In orbit dcm_BO (0, 0, -w0) of the rotated attitude would add
     * w0 (sin a, 0, -cos a) ~ 1e-3 rad/s, far above the tolerance. */
    const char *const n[] = {"frame.lab", "gyro.bias_x", "gyro.bias_y", "gyro.bias_z"};
    const float bias[3] = {1.0e-3f, -2.0e-3f, 5.0e-4f};
    const float v[] = {1.0f, bias[0], bias[1], bias[2]};
    init_named(&app, n, v, 4);
    const float ang = 0.7f;
    AdcsCycleOutput out;
    for (uint32_t k = 0; k < 50; k++) {
        AdcsSensorInput in = sample(k);
        in.gyro_B = v3_make(0.01f, -0.02f, 0.035f);
        in.valid |= ADCS_IN_ATT_EXT;
        in.att_q_BO = q_about_y(ang);
        adcs_app_cycle(&app, &in, &out);
        ck_assert_uint_eq(out.att_valid, 1);
        for (int i = 0; i < 3; i++) {
            ck_near(out.omega_BO_est.v[i], in.gyro_B.v[i] - bias[i], 1e-7);
        }
        ck_near(out.q_BO_est.q[0], cos(0.5 * ang), 1e-6);
        ck_near(out.q_BO_est.q[2], sin(0.5 * ang), 1e-6);
    }
    ck_assert(adcs_params_orbit_rate(&app.active) > 1e3 * 1e-7); /* the omega0 term dwarfs the tolerance */
}
END_TEST

START_TEST(test_coil_axes_x_only_in_stabilize)
{
    /* One coil along x (coil.axes = 1): whatever law (7) asks of y and z, the commanded
     * dipole and PWM duty there are exactly 0 on every cycle, while x does work. */
    const char *const n[] = {"frame.lab", "coil.axes", "mode.auto"};
    const float v[] = {1.0f, 1.0f, 0.0f};
    for (int pass = 0; pass < 2; pass++) {
        float vv[3] = {v[0], pass == 0 ? 1.0f : 7.0f, v[2]}; /* pass 1: all coils, the control */
        init_named(&app, n, vv, 3);
        AdcsCycleOutput out;
        AdcsSensorInput in = sample(0);
        in.valid |= ADCS_IN_ATT_EXT;
        in.att_q_BO = q_about_y(0.4f);
        adcs_app_cycle(&app, &in, &out);
        adcs_app_command_mode(&app, ADCS_MODE_STABILIZE);
        float max_x = 0.0f, max_yz = 0.0f;
        for (uint32_t k = 1; k < 200; k++) {
            in = sample(k);
            in.valid |= ADCS_IN_ATT_EXT;
            in.att_q_BO = q_about_y(0.4f);
            adcs_app_cycle(&app, &in, &out);
            ck_assert_uint_eq(out.mode, ADCS_MODE_STABILIZE);
            if (pass == 0) {
                ck_assert_msg(out.dipole_B.v[1] == 0.0f && out.dipole_B.v[2] == 0.0f, "dipole y/z at %u", k);
                ck_assert_msg(out.pwm_duty[1] == 0.0f && out.pwm_duty[2] == 0.0f, "pwm y/z at %u", k);
            }
            max_x = fmaxf(max_x, fabsf(out.dipole_B.v[0]));
            max_yz = fmaxf(max_yz, fmaxf(fabsf(out.dipole_B.v[1]), fabsf(out.dipole_B.v[2])));
        }
        ck_assert(max_x > 0.01f); /* x is driven */
        if (pass == 1) {
            ck_assert(max_yz > 0.01f); /* the law does ask for y/z: pass 0 is not vacuous */
        }
    }
}
END_TEST

/* A field of norm bn turning like sample()'s (the gyro's rate, so the spike check agrees). */
static AdcsSensorInput lab_field_sample(uint32_t k, double bn)
{
    AdcsSensorInput in = sample(k);
    double t = k * 0.1, w = 0.035;
    in.mag_B = v3_make((float)(bn * cos(w * t)), (float)(-bn * sin(w * t)), 0.0f);
    return in;
}

START_TEST(test_lab_frame_mag_norm_against_lab_field)
{
    /* Check against frame.lab_field_T = 51 uT, tol 5 uT, persistence 1 s (10 cycles): a
     * 51 uT reading never raises; a 30 uT one (21 uT off) raises after 1 s and not before.
     * SAFE with mode.auto = 0: coils off, every sample clean. */
    const char *const n[] = {"frame.lab", "frame.lab_field_T", "mag.norm_tol_T", "mag.norm_s", "mode.auto"};
    const float v[] = {1.0f, 51e-6f, 5e-6f, 1.0f, 0.0f};
    AdcsCycleOutput out;
    init_named(&app, n, v, 5);
    for (uint32_t k = 0; k < 100; k++) {
        AdcsSensorInput in = lab_field_sample(k, 51e-6);
        adcs_app_cycle(&app, &in, &out);
        ck_assert_msg((out.faults & ADCS_FAULT_MAG_NORM) == 0u, "norm fault at 51 uT, cycle %u", k);
    }
    init_named(&app, n, v, 5);
    uint32_t k_raise = 0;
    for (uint32_t k = 0; k < 100 && k_raise == 0u; k++) {
        AdcsSensorInput in = lab_field_sample(k, 30e-6);
        adcs_app_cycle(&app, &in, &out);
        if (out.faults & ADCS_FAULT_MAG_NORM) {
            k_raise = k;
        }
    }
    /* first bad sample at cycle 0 starts the clock; 1 s later is cycle 10 (+-1 for the
     * float seconds) */
    ck_assert_msg(k_raise >= 9u && k_raise <= 11u, "raised at cycle %u", k_raise);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("app");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_boot_safe_then_detumble_commands);
    tcase_add_test(tc, test_deterministic_bit_for_bit);
    tcase_add_test(tc, test_stale_time_gives_safe_output);
    tcase_add_test(tc, test_mag_loss_falls_back_to_safe);
    tcase_add_test(tc, test_frozen_magnetometer_is_lost);
    tcase_add_test(tc, test_magnetometer_spike_refused_before_estimator);
    tcase_add_test(tc, test_ground_command_needs_attitude);
    tcase_add_test(tc, test_actuator_fault_latches_safe);
    tcase_add_test(tc, test_slew_and_point_commands);
    tcase_add_test(tc, test_time_tagged_mode_command);
    tcase_add_test(tc, test_step_hal);
    tcase_add_test(tc, test_refused_params_hold_safe);
    tcase_add_test(tc, test_accepted_params_leave_safe);
    tcase_add_test(tc, test_lab_frame_estimator_attitude_never_valid);
    tcase_add_test(tc, test_lab_frame_rate_is_gyro_minus_bias);
    tcase_add_test(tc, test_coil_axes_x_only_in_stabilize);
    tcase_add_test(tc, test_lab_frame_mag_norm_against_lab_field);
    suite_add_tcase(s, tc);
    return s;
}
