/* The real SIL plant backend: sim/plant (Plant API) configured by a scenario file. */
#include "sil/sil_plant_backend.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bsp/host/adcs_io_lcm.h"
#include "hal/adcs_io.h"
#include "plant/plant.h"
#include "plant/plant_config.h"
#include "scenario/scenario.h"
#include "sil/sil_field_ahead.h"
#include "sil/sil_proto.h"
#include "tcu/tcu_lcm.h"
#include "tcu/tcu_model.h"
#include "tcu/tcu_plant.h"

static Plant g_plant;
/* CAN path (silp_can_attach): the torquer control unit model between firmware and coils. */
static int g_can;
static TcuModel g_tcu;
static TcuLcm g_tcu_lcm;
static PlantSensors g_last_ps; /* what the TCU measures and reports */
static PlantConfig g_pc;
static RunConfig g_rc;

int silp_open(const char *path, const SilRunOverrides *ov, SilRunParams *run, char *err,
              size_t errlen)
{
    int n = errlen > 0x7fffffff ? 0x7fffffff : (int)errlen;
    plant_config_defaults(&g_pc);
    run_config_defaults(&g_rc);
    if (scenario_load(path, &g_pc, &g_rc, err, n) != 0) return -1;
    if (ov->duration_s > 0) g_rc.duration_s = ov->duration_s;
    if (ov->has_seed) g_rc.seed = g_pc.seed = ov->seed;
    if (plant_init(&g_plant, &g_pc, err, n) != 0) return -1;
    run->duration_s = g_rc.duration_s;
    run->fw_period_s = g_rc.fw_cycle_s;
    run->plant_dt_s = g_rc.plant_dt_s;
    run->seed = g_pc.seed;
    run->detumble_threshold_rad_s = 0.0; /* the firmware's parameter: the runner asks it */
    return 0;
}

static void f3(float *dst, const double *src)
{
    for (int i = 0; i < 3; i++) dst[i] = (float)src[i];
}

void silp_sample(adcs_sensor_sample_t *s)
{
    PlantSensors ps;
    plant_sample_sensors(&g_plant, &ps);
    g_last_ps = ps;
    /* The firmware's record first (hal/adcs_io.h), then its LCM message; seq, t_us and the
     * external attitude are the run loop's. */
    AdcsSensorInput in;
    memset(&in, 0, sizeof in);
    f3(in.mag_B.v, ps.mag_B);
    f3(in.gyro_B.v, ps.gyro_B);
    f3(in.sun_B.v, ps.sun_B);
    f3(in.wheel_speed.v, ps.wheel_speed);
    f3(in.coil_current.v, ps.coil_current); /* replaced by the run loop's on-time mean */
    /* Coil current comes straight from the plant until the CAN path carries TCU telemetry. */
    in.valid = (ps.mag_valid ? ADCS_IN_MAG : 0u) | (ps.gyro_valid ? ADCS_IN_GYRO : 0u) |
               (ps.sun_valid ? ADCS_IN_SUN : 0u) | (ps.wheel_valid ? ADCS_IN_WHEELS : 0u) |
               ADCS_IN_TCU | (ps.att_valid ? ADCS_IN_ATT_EXT : 0u);
    if (ps.att_valid)
        for (int j = 0; j < 4; j++) in.att_q_BO.q[j] = (float)ps.att_q_BO[j];
    memset(s, 0, sizeof *s);
    adcs_io_input_to_lcm(&in, s);
    f3(s->coil_temp_C, ps.coil_temp_C); /* the transport's own fields */
    s->supply_V = (float)ps.supply_V;
}

void silp_apply(const adcs_cycle_output_t *o)
{
    double duty[3], v[3];
    bool off[3];
    if (g_can) return; /* the TCU model drives coils and wheels from the frames */
    for (int i = 0; i < 3; i++) {
        duty[i] = o->coil_enable ? (double)o->pwm_duty[i] : 0.0;
        v[i] = o->wheel_enable ? (double)o->wheel_voltage[i] : 0.0;
        off[i] = !o->wheel_enable; /* drive disabled: open bridge, the wheel coasts */
    }
    plant_set_coil_duty(&g_plant, duty);
    plant_set_wheel_voltage(&g_plant, v);
    plant_set_wheel_drive_off(&g_plant, off);
}

void silp_coils_off(void)
{
    static const double off[3] = {0.0, 0.0, 0.0};
    if (g_can) return; /* the TCU ends the on-time itself */
    plant_set_coil_duty(&g_plant, off);
}

/* The unit's own faults (PlantConfig.tcu_faults): SILENT sends nothing and drops every
 * command (its state is cleared at each step: coils off, wheel drives open); RESET reboots
 * it once at the fault's start (boot counter + 1) and keeps it silent for the duration. */
static bool g_tcu_reset_done[SENSOR_MAX_FAULTS];
static bool tcu_silent(double t_s)
{
    bool silent = false;
    const SensorFaultList *fl = &g_pc.tcu_faults;
    for (int k = 0; k < fl->n; k++) {
        if (!sensor_fault_active(&fl->f[k], t_s)) {
            continue;
        }
        if (fl->f[k].kind == SENSOR_FAULT_RESET && !g_tcu_reset_done[k]) {
            g_tcu_reset_done[k] = true;
            g_tcu.boot_count++;
        }
        silent = true;
    }
    if (silent) {
        TcuModelParams mp = g_tcu.p;
        tcu_model_init(&g_tcu, &mp, t_s); /* nothing it received counts */
    }
    return silent;
}

int silp_step(char *err, size_t errlen)
{
    if (g_can) {
        (void)tcu_silent(plant_time(&g_plant));
        tcu_plant_apply(&g_tcu, &g_plant); /* duty and on-time at plant resolution */
    }
    if (plant_step(&g_plant) == 0) return 0;
    snprintf(err, errlen, "plant: the physics refused the step at t = %.3f s (state non-finite?)",
             plant_time(&g_plant));
    return -1;
}

void silp_coil_current(double i_A[3])
{
    if (g_pc.stand_enabled) {
        i_A[0] = g_plant.stand_st.coil_current_A;
        i_A[1] = i_A[2] = 0.0;
    } else {
        memcpy(i_A, g_plant.st.coil_current, 3 * sizeof(double));
    }
}

void silp_truth(adcs_truth_t *t)
{
    PlantTruth pt;
    plant_truth(&g_plant, &pt);
    memset(t, 0, sizeof *t);
    memcpy(t->q_BN, pt.q_BN, sizeof t->q_BN);
    memcpy(t->q_BO, pt.q_BO, sizeof t->q_BO);
    memcpy(t->omega_BN_B, pt.omega_BN_B, sizeof t->omega_BN_B);
    memcpy(t->omega_BO_B, pt.omega_BO_B, sizeof t->omega_BO_B);
    memcpy(t->euler_yzx, pt.euler_yzx, sizeof t->euler_yzx);
    memcpy(t->h_wheel_B, pt.h_wheel_B, sizeof t->h_wheel_B);
    memcpy(t->wheel_speed, pt.wheel_speed, sizeof t->wheel_speed);
    memcpy(t->wheel_voltage, pt.wheel_voltage, sizeof t->wheel_voltage);
    memcpy(t->b_B, pt.b_B, sizeof t->b_B);
    memcpy(t->dipole_B, pt.dipole_B, sizeof t->dipole_B);
    memcpy(t->coil_current, pt.coil_current, sizeof t->coil_current);
    memcpy(t->torque_mag_B, pt.torque_mag_B, sizeof t->torque_mag_B);
    memcpy(t->torque_dist_B, pt.torque_dist_B, sizeof t->torque_dist_B);
    memcpy(t->h_total_N, pt.h_total_N, sizeof t->h_total_N);
    t->u_rad = pt.u_rad;
    t->energy_J = pt.energy_J;
    t->eclipse = (int8_t)pt.eclipse;
}

int silp_can_attach(lcm_t *lcm, int64_t run_id, char *err, size_t errlen)
{
    TcuModelParams mp;
    tcu_model_params_default(&mp);
    tcu_model_init(&g_tcu, &mp, plant_time(&g_plant));
    memset(g_tcu_reset_done, 0, sizeof g_tcu_reset_done);
    if (tcu_lcm_attach(&g_tcu_lcm, lcm, SIL_CH_CAN, &g_tcu) != 0) {
        snprintf(err, errlen, "TCU model: cannot attach to LCM channel %s", SIL_CH_CAN);
        return -1;
    }
    g_tcu_lcm.run_id = run_id;
    g_can = 1;
    return 0;
}

void silp_can_cycle(double t_s, int telemetry)
{
    TcuModelMeas meas;
    TcuSimFrame out[8];
    tcu_lcm_set_time(&g_tcu_lcm, t_s); /* frames the firmware sends this cycle get t_s */
    if (!telemetry || tcu_silent(t_s)) return;
    tcu_plant_meas(&g_last_ps, &meas);
    size_t n = tcu_model_step(&g_tcu, t_s, &meas, out, sizeof out / sizeof out[0]);
    tcu_lcm_publish(&g_tcu_lcm, out, n);
}

int silp_field_ahead(char *err, size_t errlen)
{
    /* The ground stand has no orbit, and field_knot_s = 0 means exact field every step. */
    if (g_pc.stand_enabled || !(g_pc.field_knot_s > 0.0)) return 0;
    return sil_field_ahead_start(&g_plant, g_pc.field_knot_s, err, errlen);
}

void silp_field_ahead_stats(unsigned long *ahead, unsigned long *own)
{
    sil_field_ahead_stats(ahead, own);
}

void silp_env_stats(int *on, double *max_srp_Nm, double *max_aero_Nm, double *min_lit)
{
    PlantEnvStats e;
    plant_env_stats(&g_plant, &e);
    *on = (e.srp_on ? 1 : 0) | (e.aero_on ? 2 : 0);
    *max_srp_Nm = e.max_srp_Nm;
    *max_aero_Nm = e.max_aero_Nm;
    *min_lit = e.min_lit;
}

int silp_stand_json(char *buf, size_t n)
{
    const PlantConfig *c = &g_plant.cfg;
    if (!c->stand_enabled) return 0;
    const StandParams *sp = &c->stand;
    double a1, a2, b_h = hypot(sp->b_L_T[0], sp->b_L_T[1]);
    stand_paper_coeffs(sp, &a1, &a2);
    snprintf(buf, n,
             "\"model\": \"%s\", \"axis\": [%.9g, %.9g, %.9g], \"heading_deg\": %.9g, "
             "\"inertia_axis_kgm2\": %.9g, \"j_y_kgm2\": %.9g, \"a1\": %.9g, \"a2\": %.9g, "
             "\"omega0_rad_s\": %.9g, \"field_lab_T\": [%.9g, %.9g, %.9g], "
             "\"field_horizontal_T\": %.9g, \"coil_max_Am2\": %.9g, \"damping_Nms\": %.9g, "
             "\"phi0_rad\": %.9g, \"phidot0_rad_s\": %.9g, \"encoder_lsb_rad\": %.9g, "
             "\"coil_gain_Am2_per_A\": %.9g",
             sp->model == STAND_PAPER ? "paper" : "exact", sp->n_B[0], sp->n_B[1], sp->n_B[2],
             sp->heading_rad * 180.0 / 3.14159265358979323846, stand_axis_inertia(sp), sp->j_y,
             a1, a2, sp->omega0_rad_s, sp->b_L_T[0], sp->b_L_T[1], sp->b_L_T[2], b_h,
             sp->l_max_Am2, sp->c_damp_Nms, c->stand_phi0_rad, c->stand_phidot0_rad_s,
             c->stand_encoder_lsb_rad, sp->coil.k_Am2_per_A);
    return 1;
}

const char *silp_name(void) { return g_can ? "plant+tcu" : "plant"; }
void silp_close(void)
{
    sil_field_ahead_stop();
    if (g_can) tcu_lcm_detach(&g_tcu_lcm);
    g_can = 0;
}
