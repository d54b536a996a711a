/* orbit_error: the on-board orbit's error against the truth after one uplink (issue 16,
 * item 3).  The truth is the scenario's plant (its orbit, Cowell or closed form, its IGRF at
 * the true position, its apparent Sun: sun_direction_precise_N); the on-board side is the
 * flown float code: the firmware's
 * parameter set from the scenario's fw.* lines (fw_scenario_load_params), est_orbit from
 * those elements (one uplink at the epoch, never refreshed), est_field at the firmware's own
 * position and time, est_sun at its time.
 *
 *   orbit_error SCENARIO [DAYS [STEP_H]]     (defaults 7 days, a row each 6 h)
 *
 * A row per STEP_H from t = 0: t_h, position error |r_fw - r| [km] and its along-track /
 * cross-track / radial parts (truth's frame: along = h x r^, cross = h^, radial = r^), the
 * angle between the firmware's and the truth's field direction [deg] at t and its maximum
 * over the orbit ending at t (sampled each 30 s: the instantaneous angle varies with where
 * on the orbit the position error falls; it includes the on-board field's degree-8
 * truncation, ~0.1 deg, the row at t = 0), the sun direction angle [deg], then the firmware's
 * r_N [m] (for the double-precision check of the float propagator). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/adcs_params.h"
#include "bsp/host/fw_scenario_params.h"
#include "core/estimation/est_field.h"
#include "core/estimation/est_orbit.h"
#include "core/estimation/est_sun.h"
#include "plant/orbit.h"
#include "plant/plant.h"
#include "plant/plant_config.h"
#include "plant/sun.h"
#include "scenario/scenario.h"

#define PI 3.14159265358979323846

typedef struct {
    EstOrbitParams op;
    EstOrbitState st;
    EstFieldParams fp;
} OnBoard;

static double angle_deg(const double a[3], const double b[3])
{
    double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    double s = sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    return atan2(s, d) * 180.0 / PI;
}

/* The firmware's position, field [T] and sun in N at on-board time t_s. */
static int on_board(const OnBoard *ob, double t_s, double r[3], double b[3], double s[3])
{
    EstOrbitOutput o;
    if (est_orbit_update(&ob->st, &ob->op, (uint64_t)llround(t_s * 1e6), &o) != ADCS_OK) {
        return -1;
    }
    Vec3f bE, bN, sN = est_sun_dir_N(o.t_j2000_us);
    if (est_field_eval_E(&ob->fp, est_decimal_year(o.t_j2000_us), o.r_E, &bE) != ADCS_OK) {
        return -1;
    }
    bN = m3_tmulv(o.dcm_EN, bE);
    for (int k = 0; k < 3; k++) {
        r[k] = o.r_N.v[k];
        b[k] = bN.v[k];
        s[k] = sN.v[k];
    }
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 2 && (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0)) {
        printf("usage: orbit_error SCENARIO [DAYS [STEP_H]]\n"
               "The on-board orbit (the scenario's fw.orbit.* uplink, float est_orbit /\n"
               "est_field / est_sun) against the plant's truth, a row each STEP_H hours\n"
               "(default 6) up to DAYS (default 7).\n");
        return 0;
    }
    if (argc < 2 || argc > 4 || argv[1][0] == '-') {
        fprintf(stderr, "usage: orbit_error SCENARIO [DAYS [STEP_H]]\n");
        return 2;
    }
    double days = argc > 2 ? strtod(argv[2], NULL) : 7.0;
    double step_h = argc > 3 ? strtod(argv[3], NULL) : 6.0;
    if (!(days > 0.0 && days <= 60.0 && step_h > 0.0)) {
        fprintf(stderr, "orbit_error: DAYS in (0, 60] and STEP_H > 0 wanted\n");
        return 2;
    }
    static PlantConfig pc;
    static RunConfig rc;
    static Plant pl;
    char err[SCN_ERR_MAX];
    if (scenario_load(argv[1], &pc, &rc, err, (int)sizeof err) != 0) {
        fprintf(stderr, "orbit_error: %s\n", err);
        return 2;
    }
    if (pc.stand_enabled || pc.field_model == GEOMAG_PAPER_DIPOLE) {
        fprintf(stderr, "orbit_error: %s: needs an orbiting scenario with an IGRF field\n",
                argv[1]);
        return 2;
    }
    if (plant_init(&pl, &pc, err, (int)sizeof err) != 0) {
        fprintf(stderr, "orbit_error: %s\n", err);
        return 2;
    }
    static AdcsParams ap;
    static OnBoard ob;
    if (fw_scenario_load_params(&ap, argv[1], err, sizeof err) != 0) {
        fprintf(stderr, "orbit_error: %s\n", err);
        return 2;
    }
    adcs_params_est_orbit(&ap, &ob.op);
    est_field_params_default(&ob.fp);
    if (est_orbit_reset(&ob.st, &ob.op) != ADCS_OK) {
        fprintf(stderr, "orbit_error: the firmware refuses the orbit.* elements\n");
        return 2;
    }
    static OrbitPropagator tp;
    if (orbit_prepare(&pc.orbit, &tp) != 0) {
        fprintf(stderr, "orbit_error: invalid truth orbit\n");
        return 2;
    }
    const double period = 2.0 * PI / orbit_mean_motion(pc.orbit.a_m);
    const double dt = 30.0; /* field sampling: the angle turns at ~2 omega0 */
    const long per_row = lround(step_h * 3600.0 / dt);
    const long n = lround(days * 86400.0 / dt), win = lround(period / dt);
    double *ang = malloc(sizeof *ang * (size_t)(n + 1));
    if (ang == NULL || per_row < 1) {
        fprintf(stderr, "orbit_error: out of memory or STEP_H below 30 s\n");
        return 1;
    }
    printf("t_h pos_km along_km cross_km radial_km field_deg field_max_orbit_deg sun_deg "
           "fw_x_m fw_y_m fw_z_m\n");
    /* one forward pass: the Cowell truth extends its cache, queries never go back */
    for (long j = 0; j <= n; j++) {
        double t = (double)j * dt;
        double rf[3], bf[3], sf[3], bt[3], rt[3];
        plant_field_at(&pl, t, bt, rt);
        if (on_board(&ob, t, rf, bf, sf) != 0) {
            fprintf(stderr, "orbit_error: on-board evaluation failed at t = %g s\n", t);
            return 1;
        }
        ang[j] = angle_deg(bt, bf);
        if (j % per_row != 0) {
            continue;
        }
        OrbitSample s;
        orbit_propagate(&tp, t, &s);
        double st[3];
        sun_direction_precise_N(pc.orbit.epoch_jd + t / 86400.0, st); /* the best truth */
        double h[3] = {s.r_N[1] * s.v_N[2] - s.r_N[2] * s.v_N[1],
                       s.r_N[2] * s.v_N[0] - s.r_N[0] * s.v_N[2],
                       s.r_N[0] * s.v_N[1] - s.r_N[1] * s.v_N[0]};
        double rn = sqrt(s.r_N[0] * s.r_N[0] + s.r_N[1] * s.r_N[1] + s.r_N[2] * s.r_N[2]);
        double hn = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
        double rh[3], hh[3], at[3], d[3];
        for (int k = 0; k < 3; k++) {
            rh[k] = s.r_N[k] / rn;
            hh[k] = h[k] / hn;
            d[k] = rf[k] - s.r_N[k];
        }
        at[0] = hh[1] * rh[2] - hh[2] * rh[1];
        at[1] = hh[2] * rh[0] - hh[0] * rh[2];
        at[2] = hh[0] * rh[1] - hh[1] * rh[0];
        double dal = 0.0, dcr = 0.0, dra = 0.0, worst = 0.0;
        for (int k = 0; k < 3; k++) {
            dal += d[k] * at[k];
            dcr += d[k] * hh[k];
            dra += d[k] * rh[k];
        }
        for (long q = j - win < 0 ? 0 : j - win; q <= j; q++) {
            worst = fmax(worst, ang[q]);
        }
        printf("%.2f %.4f %.4f %.4f %.4f %.4f %.4f %.5f %.3f %.3f %.3f\n", t / 3600.0,
               sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) / 1e3, dal / 1e3, dcr / 1e3,
               dra / 1e3, ang[j], worst, angle_deg(st, sf), rf[0], rf[1], rf[2]);
    }
    free(ang);
    return 0;
}
