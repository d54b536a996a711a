/* report_loop: the project's plant (sim/plant) and firmware application (firmware/app) in one
 * process, in lockstep, for the paper reproductions of tools/report.py.
 *
 * Same loop as the SIL (sim/sil/sil_plant_run.c + sil_plant_backend.c: sample at the cycle
 * start, firmware cycle, coils on for the commanded on-time then off, a disabled wheel drive
 * opens its bridge, plant steps to the next cycle), plus what the
 * SIL does not offer:
 *   --att-ext      the plant's true q_BO is handed to the firmware as ADCS_IN_ATT_EXT
 *                  (controller-only runs: the law and the dynamics, not the estimator)
 *   --mode N       ground-command firmware mode N (AdcsMode) at cycle 1 (and again at cycle 2
 *                  if refused), e.g. 2 = STABILIZE, 3 = SLEW
 *   --plan FILE    JSON dump of the slew plan the firmware made on entering SLEW
 * Parameters: firmware defaults, then the scenario's fw.* lines (unit checked), as the SIL.
 * Output: CSV, one row every --every cycles (columns in the header). Exit 0, or 2 on bad
 * input (message on stderr).
 */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/adcs_app.h"
#include "app/adcs_params.h"
#include "bsp/host/fw_scenario_params.h"
#include "plant/plant.h"
#include "plant/plant_config.h"
#include "scenario/scenario.h"

static Plant g_plant;
static PlantConfig g_pc;
static RunConfig g_rc;
static AdcsApp g_app;
static AdcsParams g_params;


static void v3j(FILE *f, const char *name, const float *v, const char *sep)
{
    fprintf(f, "\"%s\": [%.9g, %.9g, %.9g]%s", name, (double)v[0], (double)v[1], (double)v[2],
            sep);
}

static void write_plan(const char *path, const SlewPlan *pl)
{
    FILE *f = fopen(path, "w");
    if (!f) {
        fprintf(stderr, "report_loop: cannot write %s\n", path);
        return;
    }
    fprintf(f, "{\"status\": %d, \"flags\": %u, \"phi0\": %.9g, ", (int)pl->status,
            (unsigned)pl->flags, (double)pl->phi0);
    v3j(f, "e_B", pl->e_B.v, ", ");
    v3j(f, "h0_B", pl->h0_B.v, ", ");
    v3j(f, "beta_B", pl->beta_B.v, ", ");
    v3j(f, "ie_B", pl->ie_B.v, ", ");
    v3j(f, "h0_xi", pl->h0_xi.v, ", ");
    fprintf(f, "\"r_xi\": [");
    for (int i = 0; i < 3; i++)
        fprintf(f, "[%.9g, %.9g, %.9g]%s", (double)pl->r_xi.m[i][0], (double)pl->r_xi.m[i][1],
                (double)pl->r_xi.m[i][2], i < 2 ? ", " : "], ");
    fprintf(f,
            "\"major_axis\": %d, \"d_major\": %.9g, \"brake\": %d, \"rotor_coupling\": %d, "
            "\"frac\": %.9g, \"w_inf\": %.9g, \"w_c\": %.9g, \"t1\": %.9g, \"t2\": %.9g, "
            "\"T\": %.9g, \"phi_a\": %.9g, \"tau\": %.9g, \"mu_im\": %.9g, \"u_max_full\": %.9g, "
            "\"u_lim_V\": %.9g, \"u_peak_V\": %.9g, \"speed_peak\": %.9g, \"evals\": %u}\n",
            pl->major_axis, (double)pl->d_major, pl->brake, pl->rotor_coupling,
            (double)pl->frac, (double)pl->w_inf, (double)pl->w_c, (double)pl->t1,
            (double)pl->t2, (double)pl->T, (double)pl->phi_a, (double)pl->tau,
            (double)pl->mu_im, (double)pl->u_max_full, (double)pl->u_lim_V,
            (double)pl->u_peak_V, (double)pl->speed_peak, (unsigned)pl->evals);
    fclose(f);
}

/* Whole-string numbers only: "3x", "" or "nan" are refused. */
static int parse_long(const char *s, long *out)
{
    char *end = NULL;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0') return -1;
    *out = v;
    return 0;
}

static int parse_pos_double(const char *s, double *out)
{
    char *end = NULL;
    double v = strtod(s, &end);
    if (end == s || *end != '\0' || !(v > 0.0) || !isfinite(v)) return -1;
    *out = v;
    return 0;
}

static void usage(void)
{
    fprintf(stderr,
            "usage: report_loop --scenario FILE.scn --csv OUT.csv [--att-ext] [--mode N]\n"
            "                   [--duration-s S] [--every N] [--plan PLAN.json]\n");
}

int main(int argc, char **argv)
{
    const char *scn = NULL, *csv_path = NULL, *plan_path = NULL;
    int att_ext = 0;
    long cmd_mode = -1;
    long every = 10;
    double duration = -1.0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (strcmp(a, "--att-ext") == 0) {
            att_ext = 1;
        } else if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage();
            return 0;
        } else if (strcmp(a, "--scenario") != 0 && strcmp(a, "--csv") != 0 &&
                   strcmp(a, "--plan") != 0 && strcmp(a, "--mode") != 0 &&
                   strcmp(a, "--every") != 0 && strcmp(a, "--duration-s") != 0) {
            fprintf(stderr, "report_loop: unknown option %s\n", a);
            usage();
            return 2;
        } else if (v == NULL) {
            fprintf(stderr, "report_loop: %s needs a value\n", a);
            usage();
            return 2;
        } else if (strcmp(a, "--scenario") == 0) {
            scn = v, i++;
        } else if (strcmp(a, "--csv") == 0) {
            csv_path = v, i++;
        } else if (strcmp(a, "--plan") == 0) {
            plan_path = v, i++;
        } else if (strcmp(a, "--mode") == 0) {
            if (parse_long(v, &cmd_mode) != 0 || cmd_mode < 0 || cmd_mode > 4) {
                fprintf(stderr, "report_loop: --mode needs an AdcsMode 0..4, got '%s'\n", v);
                return 2;
            }
            i++;
        } else if (strcmp(a, "--every") == 0) {
            if (parse_long(v, &every) != 0 || every < 1) {
                fprintf(stderr, "report_loop: --every needs an integer >= 1, got '%s'\n", v);
                return 2;
            }
            i++;
        } else if (strcmp(a, "--duration-s") == 0) {
            if (parse_pos_double(v, &duration) != 0) {
                fprintf(stderr, "report_loop: --duration-s needs a number > 0, got '%s'\n", v);
                return 2;
            }
            i++;
        } else {
            fprintf(stderr, "report_loop: unknown option %s\n", a);
            usage();
            return 2;
        }
    }
    if (!scn || !csv_path) {
        fprintf(stderr, "report_loop: --scenario and --csv are required\n");
        usage();
        return 2;
    }
    char err[512];
    plant_config_defaults(&g_pc);
    run_config_defaults(&g_rc);
    if (scenario_load(scn, &g_pc, &g_rc, err, (int)sizeof err) != 0) {
        fprintf(stderr, "report_loop: %s\n", err);
        return 2;
    }
    if (duration > 0) g_rc.duration_s = duration;
    if (plant_init(&g_plant, &g_pc, err, (int)sizeof err) != 0) {
        fprintf(stderr, "report_loop: plant: %s\n", err);
        return 2;
    }
    adcs_params_default(&g_params);
    if (fw_scenario_apply_params(&g_params, &g_rc, err, sizeof err) != 0) {
        fprintf(stderr, "report_loop: %s\n", err);
        return 2;
    }
    AdcsParamError pe;
    if (adcs_params_validate(&g_params, &pe) != ADCS_OK) {
        fprintf(stderr, "report_loop: firmware parameter set refused: %s = %g: %s\n",
                pe.name ? pe.name : "?", (double)pe.value, pe.why ? pe.why : "invalid");
        return 2;
    }
    if (adcs_app_init(&g_app, &g_params) != ADCS_OK) {
        fprintf(stderr, "report_loop: firmware init refused the parameter set\n");
        return 2;
    }
    FILE *csv = fopen(csv_path, "w");
    if (!csv) {
        fprintf(stderr, "report_loop: cannot write %s\n", csv_path);
        return 2;
    }
    fprintf(csv, "t_s,u_rad,alpha,beta,gamma,w_bo_x,w_bo_y,w_bo_z,w_bn_x,w_bn_y,w_bn_z,"
                 "q0,q1,q2,q3,att_err_deg,mode,m_x,m_y,m_z,b_x,b_y,b_z,tq_x,tq_y,tq_z,"
                 "h_x,h_y,h_z,u_x,u_y,u_z,sat,m_law_x,m_law_y,m_law_z\n");

    const double period = g_rc.fw_cycle_s, dt = g_rc.plant_dt_s;
    const long n_sub = lround(period / dt);
    const long n_cycles = lround(g_rc.duration_s / period);
    const uint64_t period_us = (uint64_t)llround(period * 1e6);
    const float m_max = g_params.coil_m_max;
    int plan_written = 0;
    long sat_cycles = 0, stab_cycles = 0;
    for (long k = 0; k <= n_cycles; k++) {
        PlantSensors ps;
        PlantTruth tr;
        plant_sample_sensors(&g_plant, &ps);
        plant_truth(&g_plant, &tr);
        AdcsSensorInput in;
        memset(&in, 0, sizeof in);
        in.seq = (uint32_t)k;
        in.t_us = (uint64_t)k * period_us + 1000000u;
        for (int i = 0; i < 3; i++) {
            in.mag_B.v[i] = (float)ps.mag_B[i];
            in.gyro_B.v[i] = (float)ps.gyro_B[i];
            in.sun_B.v[i] = (float)ps.sun_B[i];
            in.wheel_speed.v[i] = (float)ps.wheel_speed[i];
            in.coil_current.v[i] = (float)ps.coil_current[i];
        }
        in.valid = (ps.mag_valid ? ADCS_IN_MAG : 0u) | (ps.gyro_valid ? ADCS_IN_GYRO : 0u) |
                   (ps.sun_valid ? ADCS_IN_SUN : 0u) | (ps.wheel_valid ? ADCS_IN_WHEELS : 0u) |
                   ADCS_IN_TCU;
        if (att_ext) {
            for (int i = 0; i < 4; i++) in.att_q_BO.q[i] = (float)tr.q_BO[i];
            in.valid |= ADCS_IN_ATT_EXT;
        }
        if (cmd_mode >= 0 && (k == 1 || (k == 2 && g_app.modes.mode != (uint8_t)cmd_mode)))
            adcs_app_command_mode(&g_app, (uint8_t)cmd_mode);
        AdcsCycleOutput out;
        uint8_t mode_before = g_app.modes.mode;
        adcs_app_cycle(&g_app, &in, &out);
        if (out.mode != mode_before)
            fprintf(stderr, "report_loop: t = %.1f s: mode %u -> %u (reason %u, faults 0x%x)\n",
                    tr.t_s, (unsigned)mode_before, (unsigned)out.mode, (unsigned)out.mode_reason,
                    (unsigned)out.faults);
        if (plan_path && !plan_written && out.mode == ADCS_MODE_SLEW && g_app.slew.started) {
            write_plan(plan_path, &g_app.slew.plan);
            plan_written = 1;
        }
        int sat = 0;
        if (out.mode == ADCS_MODE_STABILIZE) {
            stab_cycles++;
            for (int i = 0; i < 3; i++)
                if (fabsf(g_app.m_law_B.v[i]) >= 0.999f * m_max) sat = 1;
            sat_cycles += sat;
        }
        if (k % every == 0) {
            double ang = 2.0 * acos(fmin(1.0, fabs(tr.q_BO[0]))) * 180.0 / 3.14159265358979323846;
            fprintf(csv, "%.3f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                         "%.9g,%.9g,%.9g,%.9g,%.9g,%d",
                    tr.t_s, tr.u_rad, tr.euler_yzx[0], tr.euler_yzx[1], tr.euler_yzx[2],
                    tr.omega_BO_B[0], tr.omega_BO_B[1], tr.omega_BO_B[2], tr.omega_BN_B[0],
                    tr.omega_BN_B[1], tr.omega_BN_B[2], tr.q_BO[0], tr.q_BO[1], tr.q_BO[2],
                    tr.q_BO[3], ang, (int)out.mode);
            for (int i = 0; i < 3; i++) fprintf(csv, ",%.9g", tr.dipole_B[i]);
            for (int i = 0; i < 3; i++) fprintf(csv, ",%.9g", tr.b_B[i]);
            for (int i = 0; i < 3; i++) fprintf(csv, ",%.9g", tr.torque_mag_B[i]);
            for (int i = 0; i < 3; i++) fprintf(csv, ",%.9g", tr.h_wheel_B[i]);
            for (int i = 0; i < 3; i++)
                fprintf(csv, ",%.9g", out.wheel_enable ? (double)out.wheel_voltage[i] : 0.0);
            fprintf(csv, ",%d", sat);
            for (int i = 0; i < 3; i++) fprintf(csv, ",%.9g", (double)g_app.m_law_B.v[i]);
            fputc('\n', csv);
        }
        if (k == n_cycles) break;
        double duty[3], volt[3];
        bool drive_off[3];
        for (int i = 0; i < 3; i++) {
            duty[i] = out.coil_enable ? (double)out.pwm_duty[i] : 0.0;
            volt[i] = out.wheel_enable ? (double)out.wheel_voltage[i] : 0.0;
            drive_off[i] = !out.wheel_enable; /* as the SIL: a disabled drive opens the bridge */
        }
        plant_set_coil_duty(&g_plant, duty);
        plant_set_wheel_voltage(&g_plant, volt);
        plant_set_wheel_drive_off(&g_plant, drive_off);
        const double on_s = (double)out.coil_on_time_s;
        static const double off[3] = {0.0, 0.0, 0.0};
        for (long i = 0; i < n_sub; i++) {
            if ((double)i * dt >= on_s - 1e-9) plant_set_coil_duty(&g_plant, off);
            if (plant_step(&g_plant) != 0) {
                fprintf(stderr, "report_loop: the plant refused the step at t = %.3f s\n",
                        plant_time(&g_plant));
                fclose(csv);
                return 1;
            }
        }
    }
    fclose(csv);
    /* one summary line on stdout (JSON) for the caller */
    printf("{\"cycles\": %ld, \"stabilize_cycles\": %ld, \"saturated_cycles\": %ld, "
           "\"law_errors\": %u, \"att_ext_used\": %u, \"slew_done\": %u, \"mode\": %u, "
           "\"plan_written\": %d}\n",
           n_cycles, stab_cycles, sat_cycles, (unsigned)g_app.cnt.law_errors,
           (unsigned)g_app.cnt.att_ext_used, (unsigned)g_app.cnt.slew_done,
           (unsigned)g_app.modes.mode, plan_written);
    return 0;
}
