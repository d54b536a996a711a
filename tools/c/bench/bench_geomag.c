/* Benchmark of the plant's field models (and the orbit/sun calls the plant makes per step):
 * ns per call, measured side by side on the same precomputed positions along the default
 * 550 km polar orbit.  Usage: bench_geomag [igrf_coeff_file] [repetitions]
 * Prints a table with ratios to the paper dipole and the cost of one orbit at 100 Hz. */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "plant/geomag.h"
#include "plant/orbit.h"
#include "plant/sun.h"

#define NPOS 4096
#define CALLS_PER_ORBIT_100HZ 573000.0

static OrbitSample samples[NPOS];
static GeomagModel models[4];
static volatile double sink;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef enum { K_FIELD_N, K_FIELD_E, K_ORBIT, K_PROP, K_SUN } Kind;

static OrbitPropagator prop;

/* Best (minimum) ns per call over `reps` runs of `n` calls: the least disturbed run on a
 * shared machine. */
static double time_calls(Kind kind, const GeomagModel *m, const OrbitElements *el, long n,
                         int reps)
{
    double best = 1e30;
    for (int r = 0; r < reps; r++) {
        double acc = 0.0;
        double t0 = now_s();
        for (long i = 0; i < n; i++) {
            const OrbitSample *s = &samples[i & (NPOS - 1)];
            double b[3];
            switch (kind) {
            case K_FIELD_N:
                geomag_field_N(m, el, s, b);
                break;
            case K_FIELD_E:
                geomag_field_E(m, s->r_E, b);
                break;
            case K_ORBIT: {
                OrbitSample o;
                orbit_eval(el, 0.01 * (double)i, &o);
                b[0] = o.r_N[0];
                b[1] = o.dcm_ON[1][1];
                b[2] = o.r_E[2];
                break;
            }
            case K_PROP: {
                OrbitSample o;
                orbit_propagate(&prop, 0.01 * (double)i, &o);
                b[0] = o.r_N[0];
                b[1] = o.dcm_ON[1][1];
                b[2] = o.r_E[2];
                break;
            }
            case K_SUN:
                sun_direction_N(el->epoch_jd + 1e-7 * (double)i, b);
                break;
            }
            acc += b[0] + b[1] + b[2];
        }
        double dt = now_s() - t0;
        sink += acc;
        if (dt / (double)n < best) {
            best = dt / (double)n;
        }
    }
    return best * 1e9;
}

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : "sim/data/igrf14coeffs.txt";
    int reps = argc > 2 ? atoi(argv[2]) : 9;
    if (reps < 1) {
        fprintf(stderr, "bench_geomag: repetitions must be >= 1\n");
        return 2;
    }
    OrbitElements el;
    orbit_elements_default(&el);
    double period = 2.0 * 3.14159265358979323846 / orbit_mean_motion(el.a_m);
    for (int i = 0; i < NPOS; i++) {
        orbit_eval(&el, period * i / NPOS, &samples[i]);
    }
    if (orbit_prepare(&el, &prop) != 0) {
        fprintf(stderr, "bench_geomag: invalid default orbit\n");
        return 1;
    }
    char err[256];
    double year = jd_to_decimal_year(el.epoch_jd);
    geomag_init_paper_dipole(&models[0], GEOMAG_B0_IGRF2025_T);
    if (geomag_load_igrf(&models[1], path, year, 13, err, sizeof err) != 0 ||
        geomag_load_igrf(&models[2], path, year, 13, err, sizeof err) != 0 ||
        geomag_load_igrf(&models[3], path, year, 8, err, sizeof err) != 0) {
        fprintf(stderr, "bench_geomag: %s\n", err);
        return 1;
    }
    models[1].kind = GEOMAG_TILTED_DIPOLE;

    const long n = 2000000;
    struct {
        const char *name;
        Kind kind;
        int model;
    } rows[] = {
        {"paper dipole (eq. 4), field_N", K_FIELD_N, 0},
        {"tilted dipole, field_N", K_FIELD_N, 1},
        {"IGRF n=8, field_N", K_FIELD_N, 3},
        {"IGRF n=13, field_N", K_FIELD_N, 2},
        {"IGRF n=13, field_E only", K_FIELD_E, 2},
        {"orbit_eval (Kepler + O + ERA)", K_ORBIT, 0},
        {"orbit_propagate (prepared)", K_PROP, 0},
        {"sun_direction_N", K_SUN, 0},
    };
    int nrows = (int)(sizeof rows / sizeof rows[0]);
    /* Rounds interleave the rows so that every row sees the same machine load; each row keeps
     * its best round. */
    double ns[16];
    for (int k = 0; k < nrows; k++) {
        ns[k] = 1e30;
    }
    for (int r = 0; r < reps; r++) {
        for (int k = 0; k < nrows; k++) {
            double t = time_calls(rows[k].kind, &models[rows[k].model], &el, n / 4, 1);
            if (t < ns[k]) {
                ns[k] = t;
            }
        }
    }
    printf("bench_geomag: %ld calls x best of %d interleaved rounds, 550 km polar orbit, "
           "epoch %.3f\n", n / 4, reps,
           year);
    printf("%-34s %10s %12s %22s\n", "call", "ns/call", "x dipole", "ms per orbit @100 Hz");
    for (int k = 0; k < nrows; k++) {
        printf("%-34s %10.1f %12.2f %22.1f\n", rows[k].name, ns[k], ns[k] / ns[0],
               ns[k] * CALLS_PER_ORBIT_100HZ * 1e-6);
    }
    printf("budget: whole plant, one orbit at 100 Hz with IGRF < 500 ms -> IGRF uses %.1f %%\n",
           100.0 * ns[3] * CALLS_PER_ORBIT_100HZ * 1e-6 / 500.0);
    return 0;
}
