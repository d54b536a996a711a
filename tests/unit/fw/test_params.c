/* Check suite for firmware/app/adcs_params: the table, whole-set validation with the
 * offending parameter named, set-by-name, derived values against double-precision truth,
 * and the app's staged swap at a cycle boundary. */
#include <check.h>
#include <math.h>
#include <string.h>

#include "app/adcs_app.h"
#include "app/adcs_params.h"
#include "test_util.h"

START_TEST(test_defaults_valid_and_table_sane)
{
    AdcsParams p;
    adcs_params_default(&p);
    AdcsParamError e;
    ck_assert_int_eq(adcs_params_validate(&p, &e), ADCS_OK);
    int n = adcs_params_count();
    ck_assert_int_eq((size_t)n * sizeof(float), sizeof(AdcsParams)); /* every field is in the table */
    for (int i = 0; i < n; i++) {
        const AdcsParamInfo *a = adcs_params_info(i);
        ck_assert_ptr_nonnull(a);
        ck_assert_msg(a->min < a->max, "%s: min >= max", a->name);
        ck_assert_msg(a->def >= a->min && a->def <= a->max, "%s default out of range", a->name);
        ck_assert_msg(strlen(a->units) > 0 && strlen(a->doc) > 0, "%s undocumented", a->name);
        ck_assert_ptr_eq(adcs_params_find(a->name), a);
        for (int j = 0; j < i; j++) {
            ck_assert_msg(strcmp(adcs_params_info(j)->name, a->name) != 0, "duplicate %s", a->name);
        }
    }
    ck_assert_ptr_null(adcs_params_info(n));
    ck_assert_ptr_null(adcs_params_info(-1));
    /* Paper 000 numbers where physics allows (law (7) gains: see test_closed_loop). */
    ck_near(p.coil_m_max, 7.0, 1e-9);
    ck_near(p.sc_j_xx, 20.0, 1e-9);
}
END_TEST

START_TEST(test_set_by_name_and_rejections_named)
{
    AdcsParams p;
    adcs_params_default(&p);
    AdcsParamError e;
    ck_assert_int_eq(adcs_params_set(&p, "magctrl.k_s", 0.002f, &e), ADCS_OK);
    ck_near(p.magctrl_k_s, 0.002, 1e-9);
    float v;
    ck_assert_int_eq(adcs_params_get(&p, "magctrl.k_s", &v), ADCS_OK);
    ck_near(v, 0.002, 1e-9);
    ck_assert_int_eq(adcs_params_set(&p, "magctrl.no_such", 1.0f, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "magctrl.no_such");
    ck_assert_int_eq(adcs_params_set(&p, "coil.m_max", 5000.0f, &e), ADCS_E_RANGE);
    ck_assert_str_eq(e.name, "coil.m_max");
    ck_near(p.coil_m_max, 7.0, 1e-9); /* unchanged */
    ck_assert_int_eq(adcs_params_set(&p, "bdot.tau_s", NAN, &e), ADCS_E_NONFINITE);
    ck_assert_str_eq(e.name, "bdot.tau_s");
    ck_assert_int_eq(adcs_params_set(&p, NULL, 1.0f, &e), ADCS_E_PARAM);
    ck_assert_int_eq(adcs_params_get(&p, "nope", &v), ADCS_E_PARAM);
}
END_TEST

START_TEST(test_cross_checks_named)
{
    AdcsParams p;
    AdcsParamError e;
    adcs_params_default(&p);
    p.mode_rate_high_deg_s = 0.2f; /* below rate_low 0.3: no hysteresis */
    ck_assert_int_eq(adcs_params_validate(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "mode.rate_high_deg_s");
    adcs_params_default(&p);
    p.mtq_settle_s = 1.5f; /* longer than the 1 s magnetic period */
    ck_assert_int_eq(adcs_params_validate(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "mtq.settle_s");
    adcs_params_default(&p);
    p.sc_j_xy = 25.0f; /* |J_xy| > sqrt(J_xx J_yy): not positive definite */
    ck_assert_int_eq(adcs_params_validate(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "sc.j_xy");
    adcs_params_default(&p);
    p.mag_s11 = -1.0f;
    ck_assert_int_eq(adcs_params_validate(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "mag.s11");
    adcs_params_default(&p);
    p.bdot_law = 0.5f;
    ck_assert_int_eq(adcs_params_validate(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "bdot.law");
    adcs_params_default(&p);
    p.slew_axis_x = 0.0f; /* zero axis */
    ck_assert_int_eq(adcs_params_validate(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "slew.axis_x");
    adcs_params_default(&p);
    p.orbit_ecc = 0.5f;
    ck_assert_int_eq(adcs_params_validate(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "orbit.ecc");
}
END_TEST

START_TEST(test_derived_orbit_rate_and_bdot_gain)
{
    AdcsParams p;
    adcs_params_default(&p);
    double a = 6371e3 + 550e3, w0 = sqrt(3.986004418e14 / (a * a * a));
    ck_near(adcs_params_orbit_rate(&p), w0, 1e-9);
    ck_near(w0, 1.0965e-3, 1e-6); /* the number paper 000 quotes */
    double k = 2.0 * w0 * (1.0 + sin(80.0 * 3.14159265358979323846 / 180.0)) * 20.0;
    ck_near(adcs_params_bdot_gain(&p), k, 1e-6 * k);
    p.sc_j_yy = 5.0f; /* J_min is the smallest principal moment */
    ck_near(adcs_params_bdot_gain(&p), k / 4.0, 1e-6 * k);
    p.bdot_gain = 0.5f; /* overridden */
    ck_near(adcs_params_bdot_gain(&p), 0.5, 1e-9);
}
END_TEST

static AdcsSensorInput sample(uint64_t t_us)
{
    AdcsSensorInput in;
    memset(&in, 0, sizeof in);
    in.t_us = t_us;
    in.mag_B = v3_make(2e-5f, -1e-5f, 3e-5f);
    in.gyro_B = v3_make(0.01f, 0.0f, 0.0f);
    in.valid = ADCS_IN_MAG | ADCS_IN_GYRO;
    return in;
}

/* A ground set of several parameters is one command: all taken or none, one count. */
START_TEST(test_app_set_params_all_or_nothing)
{
    static AdcsApp app;
    AdcsParams p;
    adcs_params_default(&p);
    ck_assert_int_eq(adcs_app_init(&app, &p), ADCS_OK);
    AdcsParamError e;
    /* the second value out of range: the first (valid alone) is not taken either */
    const char *const n1[] = {"orbit.inc_deg", "orbit.ecc"};
    const float v1[] = {45.0f, 0.95f};
    ck_assert_int_eq(adcs_app_set_params(&app, n1, v1, 2, &e), ADCS_E_RANGE);
    ck_assert_str_eq(e.name, "orbit.ecc");
    ck_assert(!app.staged_ready);
    ck_assert_uint_eq(app.cnt.param_rejects, 1);
    /* each in range, together a perigee at 3500 km: the cross-check refuses the set */
    const char *const n2[] = {"orbit.sma_m", "orbit.ecc"};
    const float v2[] = {7.0e6f, 0.5f};
    ck_assert_int_ne(adcs_app_set_params(&app, n2, v2, 2, &e), ADCS_OK);
    ck_assert_str_eq(e.name, "orbit.ecc");
    ck_assert_uint_eq(app.cnt.param_rejects, 2);
    /* unknown name, empty command */
    const char *const n3[] = {"orbit.sma_m", "orbit.nope"};
    ck_assert_int_eq(adcs_app_set_params(&app, n3, v2, 2, &e), ADCS_E_PARAM);
    ck_assert_int_eq(adcs_app_set_params(&app, n3, v2, 0, &e), ADCS_E_PARAM);
    ck_assert_uint_eq(app.cnt.param_rejects, 4);
    ck_assert(!app.staged_ready);
    /* a set valid only together (a higher orbit first makes room for e): taken whole */
    const float v4[] = {8.0e6f, 0.15f};
    ck_assert_int_eq(adcs_app_set_params(&app, n2, v4, 2, &e), ADCS_OK);
    ck_assert(app.staged_ready);
    AdcsSensorInput in = sample(1000000u);
    AdcsCycleOutput out;
    adcs_app_cycle(&app, &in, &out);
    ck_near(app.active.orbit_sma_m, 8.0e6, 0.0);
    ck_near(app.active.orbit_ecc, 0.15f, 0.0);
    ck_near(app.active.orbit_inc_deg, 90.0, 0.0);
    ck_assert_uint_eq(app.cnt.param_swaps, 1);
    ck_assert_uint_eq(app.cnt.param_rejects, 4);
}
END_TEST

START_TEST(test_app_staged_swap_and_rejection_keeps_old)
{
    static AdcsApp app;
    AdcsParams p;
    adcs_params_default(&p);
    ck_assert_int_eq(adcs_app_init(&app, &p), ADCS_OK);
    AdcsParamError e;
    /* Individually in range, but breaks the hysteresis cross-check: refused whole. */
    ck_assert_int_eq(adcs_app_set_param(&app, "mode.rate_low_deg_s", 0.7f, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "mode.rate_high_deg_s");
    ck_assert(!app.staged_ready);
    ck_assert_uint_eq(app.cnt.param_rejects, 1);
    ck_assert_int_eq(adcs_app_set_param(&app, "magctrl.k_w", 0.02f, &e), ADCS_OK);
    ck_assert_int_eq(adcs_app_set_param(&app, "magctrl.k_s", 0.003f, &e), ADCS_OK);
    ck_near(app.active.magctrl_k_w, 0.1, 1e-8); /* not yet: swapped at the boundary */
    AdcsSensorInput in = sample(1000000u);
    AdcsCycleOutput out;
    adcs_app_cycle(&app, &in, &out);
    ck_near(app.active.magctrl_k_w, 0.02, 1e-9);
    ck_near(app.active.magctrl_k_s, 0.003, 1e-9); /* both staged changes */
    ck_near(app.d.mcP.k_w, 0.02, 1e-9);
    ck_assert_uint_eq(app.cnt.param_swaps, 1);
    AdcsModeEvent ev;
    ck_assert(adcs_modes_event(&app.modes, 0, &ev));
    ck_assert_uint_eq(ev.reason, ADCS_REASON_PARAMS);
    /* Init with an invalid set: defaults used, fault raised. */
    p.coil_deadband = 2.0f;
    ck_assert_int_ne(adcs_app_init(&app, &p), ADCS_OK);
    ck_near(app.active.coil_deadband, 0.0005, 1e-9); /* the default, not the refused 2.0 */
    adcs_app_cycle(&app, &in, &out);
    ck_assert(out.faults & ADCS_FAULT_PARAMS);
    /* Module-level check through the app: a table-valid set the slew module refuses. */
    adcs_params_default(&p);
    ck_assert_int_eq(adcs_app_validate_params(&p, &e), ADCS_OK);
    p.wheel_t_g = 0.0f; /* the slew planner needs T_g > 0: the table says so by name */
    ck_assert_int_eq(adcs_app_validate_params(&p, &e), ADCS_E_RANGE);
    ck_assert_str_eq(e.name, "wheel.t_g");
}
END_TEST

START_TEST(test_kinds_enforced)
{
    /* The values the firmware reads as switches are BOOL, counts and enumerations INT. */
    const char *const flags[] = {"mtq.avg_comp", "mode.auto", "orbit.j2", "slew.rate_mean", "att.ext_bias",
                                 "slew.rotor_coupling"};
    for (size_t i = 0; i < sizeof flags / sizeof flags[0]; i++) {
        ck_assert_ptr_nonnull(adcs_params_find(flags[i]));
        ck_assert_msg(adcs_params_find(flags[i])->kind == ADCS_PARAM_BOOL, "%s is not BOOL", flags[i]);
    }
    const char *const counts[] = {"mag.max_repeats", "gyro.max_repeats", "bdot.law", "bdot.sat_mode", "slew.brake",
                                  "mode.tt_mode", "est.diverge_rejects", "mag.jump_max"};
    for (size_t i = 0; i < sizeof counts / sizeof counts[0]; i++) {
        ck_assert_ptr_nonnull(adcs_params_find(counts[i]));
        ck_assert_msg(adcs_params_find(counts[i])->kind == ADCS_PARAM_INT, "%s is not INT", counts[i]);
    }
    /* Every INT or BOOL row refuses a fraction inside its limits, by name; a REAL row takes it. */
    int n_whole = 0;
    for (int i = 0; i < adcs_params_count(); i++) {
        const AdcsParamInfo *in = adcs_params_info(i);
        float v = 0.5f * (in->min + in->max);
        v = (floorf(v) + 0.5f <= in->max && floorf(v) + 0.5f >= in->min) ? floorf(v) + 0.5f : v;
        if (in->kind == ADCS_PARAM_REAL || !(floorf(v) < v)) {
            continue;
        }
        AdcsParams p;
        adcs_params_default(&p);
        AdcsParamError e;
        ck_assert_msg(adcs_params_set(&p, in->name, v, &e) == ADCS_E_PARAM, "%s took %g", in->name, (double)v);
        ck_assert_str_eq(e.name, in->name);
        ck_assert_str_eq(e.why, "must be a whole number");
        n_whole++;
    }
    ck_assert_int_ge(n_whole, 14);
    AdcsParams p;
    adcs_params_default(&p);
    ck_assert_int_eq(adcs_params_set(&p, "magctrl.k_w", 0.25f, NULL), ADCS_OK);
}
END_TEST

START_TEST(test_module_refusal_names_the_changed_parameter)
{
    /* Table-valid values the estimator's own check refuses (attitude valid below 1 rad but a
     * divergence only above 0.785 rad): the set is refused and the parameter named is the one
     * that was changed, not a module's representative. */
    AdcsParams p;
    AdcsParamError e;
    adcs_params_default(&p);
    p.est_valid_sigma_rad = 1.0f;
    ck_assert_int_eq(adcs_params_validate(&p, &e), ADCS_OK);
    ck_assert_int_eq(adcs_app_validate_params(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "est.valid_sigma_rad");
    ck_near(e.value, 1.0, 0.0);
    adcs_params_default(&p);
    p.est_diverge_sigma_rad = 0.01f;
    ck_assert_int_eq(adcs_app_validate_params(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "est.diverge_sigma_rad");
    /* Another changed parameter alongside does not take the blame. */
    p.magctrl_k_w = 0.3f;
    ck_assert_int_eq(adcs_app_validate_params(&p, &e), ADCS_E_PARAM);
    ck_assert_str_eq(e.name, "est.diverge_sigma_rad");
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("params");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_defaults_valid_and_table_sane);
    tcase_add_test(tc, test_set_by_name_and_rejections_named);
    tcase_add_test(tc, test_cross_checks_named);
    tcase_add_test(tc, test_derived_orbit_rate_and_bdot_gain);
    tcase_add_test(tc, test_app_staged_swap_and_rejection_keeps_old);
    tcase_add_test(tc, test_app_set_params_all_or_nothing);
    tcase_add_test(tc, test_kinds_enforced);
    tcase_add_test(tc, test_module_refusal_names_the_changed_parameter);
    suite_add_tcase(s, tc);
    return s;
}
