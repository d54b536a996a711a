/* Plant benchmark: cost per simulated second at 100 Hz for each field model (and IGRF with the
 * Cowell truth orbit), the wall time of one orbit (5,730 s) with IGRF against the 0.5 s
 * target, and what holding the field over the RK4 step costs in accuracy.  Prints measured vs target side by side; asserts nothing. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "plant/plant_config.h"

#define ORBIT_S 5730.0
#define TARGET_ORBIT_WALL_S 0.5

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The machine is shared: report the best of a few repetitions, wall and CPU time. */
#define REPS 3

static Plant plant;
static OrbitModel g_orbit = ORBIT_MODEL_KEPLER; /* the truth orbit of run() */

/* A tumbling spacecraft with coils driven (a B-dot-like duty pattern that changes each
 * 10 Hz cycle) and sensors sampled at 10 Hz, as in the SIL. */
static double run(GeomagModelKind kind, double knot_s, double sim_s, double *wall, double *cpu)
{
    PlantConfig c;
    char err[256];
    plant_config_defaults(&c);
    c.field_model = kind;
    c.field_knot_s = knot_s;
    c.orbit.model = g_orbit;
    c.rate_frame = PLANT_RATE_INERTIAL;
    c.omega0_B[0] = c.omega0_B[1] = c.omega0_B[2] = 0.035;
    if (plant_init(&plant, &c, err, (int)sizeof err) != 0) {
        fprintf(stderr, "bench_plant: %s\n", err);
        return -1.0;
    }
    long steps = (long)(sim_s / c.dt_s + 0.5);
    PlantSensors s;
    double t0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    for (long k = 0; k < steps; k++) {
        if (k % 10 == 0) {
            plant_sample_sensors(&plant, &s);
            double duty[3] = {s.mag_B[1] > 0 ? 0.8 : -0.8, s.mag_B[2] > 0 ? 0.5 : -0.5, 0.0};
            plant_set_coil_duty(&plant, duty);
        }
        if (plant_step(&plant) != 0) {
            fprintf(stderr, "bench_plant: step refused\n");
            return -1.0;
        }
    }
    *wall = clock_s(CLOCK_MONOTONIC) - t0;
    *cpu = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    return *cpu / sim_s;
}

static double best(GeomagModelKind kind, double knot_s, double sim_s, double *wall, double *cpu)
{
    double bw = 1e30, bc = 1e30;
    for (int r = 0; r < REPS; r++) {
        double w, c;
        if (run(kind, knot_s, sim_s, &w, &c) < 0) {
            return -1.0;
        }
        bw = w < bw ? w : bw;
        bc = c < bc ? c : bc;
    }
    *wall = bw;
    *cpu = bc;
    return bc / sim_s;
}

/* Attitude after sim_s with a constant duty, for a hold and a step. */
static void attitude_after(PlantFieldHold hold, double knot_s, double dt, double sim_s, double q[4],
                           double h[3])
{
    PlantConfig c;
    char err[256];
    plant_config_defaults(&c);
    c.field_model = GEOMAG_IGRF;
    c.field_hold = hold;
    c.field_knot_s = knot_s;
    c.dt_s = dt;
    c.rate_frame = PLANT_RATE_INERTIAL;
    c.omega0_B[0] = 0.02;
    c.omega0_B[1] = -0.01;
    c.omega0_B[2] = 0.015;
    c.physics.gravity_gradient = false;
    if (plant_init(&plant, &c, err, (int)sizeof err) != 0) {
        fprintf(stderr, "bench_plant: %s\n", err);
        return;
    }
    double duty[3] = {1.0, -1.0, 1.0};
    plant_set_coil_duty(&plant, duty);
    long steps = (long)(sim_s / dt + 0.5);
    for (long k = 0; k < steps; k++) {
        plant_step(&plant);
    }
    PlantTruth t;
    plant_truth(&plant, &t);
    memcpy(q, t.q_BN, sizeof t.q_BN);
    memcpy(h, t.h_total_N, sizeof t.h_total_N);
}

/* Rotation angle between two attitudes [rad], precise for small angles. */
static double q_angle(const double a[4], const double b[4])
{
    double v[3] = {a[0] * b[1] - a[1] * b[0] - a[2] * b[3] + a[3] * b[2],
                   a[0] * b[2] + a[1] * b[3] - a[2] * b[0] - a[3] * b[1],
                   a[0] * b[3] - a[1] * b[2] + a[2] * b[1] - a[3] * b[0]};
    double n = sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return 2.0 * asin(n > 1.0 ? 1.0 : n);
}

int main(void)
{
    const char *names[3] = {"paper dipole", "tilted dipole", "IGRF-14 (n=13)"};
    const GeomagModelKind kinds[3] = {GEOMAG_PAPER_DIPOLE, GEOMAG_TILTED_DIPOLE, GEOMAG_IGRF};
    printf("plant benchmark: 100 Hz plant (RK4 body + wheels + coils + disturbances), sensors\n"
           "sampled and coils commanded at 10 Hz; best of %d, CPU time\n", REPS);
    printf("%-16s %-14s %12s %10s %12s\n", "field model", "field eval", "us/sim-s", "us/step",
           "x real time");
    for (int i = 0; i < 3; i++) {
        for (int e = 0; e < 2; e++) {
            double knot = e == 0 ? 0.1 : 0.0, wall, cpu;
            double per = best(kinds[i], knot, 300.0, &wall, &cpu);
            if (per < 0) {
                return 1;
            }
            printf("%-16s %-14s %12.1f %10.3f %12.0f\n", names[i],
                   e == 0 ? "0.1 s knots" : "every step", per * 1e6, per * 1e6 / 100.0, 1.0 / per);
        }
    }
    /* The Cowell truth orbit (RK4 grid at 5 s, interpolated at the 0.1 s knots). */
    for (int e = 0; e < 2; e++) {
        double knot = e == 0 ? 0.1 : 0.0, w, cp;
        g_orbit = ORBIT_MODEL_COWELL;
        double per = best(GEOMAG_IGRF, knot, 300.0, &w, &cp);
        g_orbit = ORBIT_MODEL_KEPLER;
        if (per < 0) {
            return 1;
        }
        printf("%-16s %-14s %12.1f %10.3f %12.0f\n", "IGRF, Cowell", e == 0 ? "0.1 s knots" : "every step",
               per * 1e6, per * 1e6 / 100.0, 1.0 / per);
    }
    double wall = 0.0, cpu = 0.0;
    if (best(GEOMAG_IGRF, 0.1, ORBIT_S, &wall, &cpu) < 0) {
        return 1;
    }
    printf("one orbit (%.0f s) with IGRF, default plant: %.3f s CPU, %.3f s wall; target < %.1f s;\n"
           "  ratio measured/target = %.2f CPU, %.2f wall (%s)\n", ORBIT_S, cpu, wall,
           TARGET_ORBIT_WALL_S, cpu / TARGET_ORBIT_WALL_S, wall / TARGET_ORBIT_WALL_S,
           wall < TARGET_ORBIT_WALL_S ? "met" : "MISSED on wall time");

    /* Accuracy of evaluating the field once per step (held over the RK4 stages) against a
     * reference whose field is evaluated at every 1 ms step (10 evaluations per 10 ms):
     * 600 s of full coil dipole on a tumbling body. */
    double qr[4], hr[3], q[3][4], h[3][3];
    const double T = 600.0;
    attitude_after(PLANT_HOLD_MIDPOINT, 0.0, 0.001, T, qr, hr);
    attitude_after(PLANT_HOLD_MIDPOINT, 0.0, 0.01, T, q[0], h[0]);
    attitude_after(PLANT_HOLD_START, 0.0, 0.01, T, q[1], h[1]);
    attitude_after(PLANT_HOLD_MIDPOINT, 0.1, 0.01, T, q[2], h[2]);
    const char *lab[3] = {"midpoint, exact each step", "start, exact each step",
                          "midpoint, 0.1 s knots (default)"};
    printf("field held over the 10 ms RK4 step vs evaluated every 1 ms, after %.0f s of full "
           "dipole:\n", T);
    for (int j = 0; j < 3; j++) {
        double dh = 0, hn = 0;
        for (int k = 0; k < 3; k++) {
            dh += (h[j][k] - hr[k]) * (h[j][k] - hr[k]);
            hn += hr[k] * hr[k];
        }
        printf("  %-32s attitude %.3g rad, |dH|/|H| %.3g\n", lab[j], q_angle(q[j], qr),
               sqrt(dh / hn));
    }
    return 0;
}
