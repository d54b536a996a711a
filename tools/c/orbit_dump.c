/* orbit_dump: the plant's truth orbit (orbit_prepare + orbit_propagate) sampled at fixed
 * times, for the Python oracle test (tests/py/test_orbit_cowell.py) and the step study.
 *
 *   orbit_dump key=value ...   keys (SI units, radians): a e i raan argp m0 epoch
 *                              model (0 kepler, 1 mean_j2, 2 cowell) zonal drag third (sun and
 *                              moon) cd area mass
 *                              step (Cowell RK4 step) tend dt (output spacing) time (1: only
 *                              print the wall time per orbit_propagate call)
 *                              scenario (a .scn file: its truth orbit and epoch, as the plant
 *                              sees them; keys after it override)
 * Prints "t x y z vx vy vz" per line (%.17g), t = 0, dt, ... <= tend; with scenario=, a first
 * line "# epoch_jd JD" (the Julian date of t = 0). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "plant/orbit.h"
#include "scenario/scenario.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    OrbitElements el;
    orbit_elements_default(&el);
    el.model = ORBIT_MODEL_COWELL;
    double tend = 86400.0, dt = 60.0;
    int timing = 0, scn_epoch = 0;
    for (int i = 1; i < argc; i++) {
        const char *eq = strchr(argv[i], '=');
        if (eq == NULL) {
            fprintf(stderr, "orbit_dump: expected key=value, got '%s'\n", argv[i]);
            return 2;
        }
        size_t n = (size_t)(eq - argv[i]);
        double v = strtod(eq + 1, NULL);
#define K(name) (n == strlen(name) && strncmp(argv[i], name, n) == 0)
        if (K("scenario")) {
            static PlantConfig pc;
            static RunConfig rc;
            char err[SCN_ERR_MAX];
            if (scenario_load(eq + 1, &pc, &rc, err, (int)sizeof err) != 0) {
                fprintf(stderr, "orbit_dump: %s\n", err);
                return 2;
            }
            el = pc.orbit;
            scn_epoch = 1;
        } else if (K("a")) el.a_m = v;
        else if (K("e")) el.e = v;
        else if (K("i")) el.i_rad = v;
        else if (K("raan")) el.raan_rad = v;
        else if (K("argp")) el.argp_rad = v;
        else if (K("m0")) el.m0_rad = v;
        else if (K("epoch")) el.epoch_jd = v;
        else if (K("model")) el.model = (OrbitModel)(int)v;
        else if (K("zonal")) el.cowell.zonal_degree = (int)v;
        else if (K("drag")) el.cowell.drag = v != 0.0;
        else if (K("third")) el.cowell.third_body = v != 0.0;
        else if (K("cd")) el.cowell.drag_cd = v;
        else if (K("area")) el.cowell.drag_area_m2 = v;
        else if (K("mass")) el.cowell.mass_kg = v;
        else if (K("step")) el.cowell.step_s = v;
        else if (K("tend")) tend = v;
        else if (K("dt")) dt = v;
        else if (K("time")) timing = v != 0.0;
        else {
            fprintf(stderr, "orbit_dump: unknown key '%.*s'\n", (int)n, argv[i]);
            return 2;
        }
#undef K
    }
    static OrbitPropagator p;
    if (orbit_prepare(&el, &p) != 0 || !(dt > 0.0)) {
        fprintf(stderr, "orbit_dump: invalid elements or model parameters\n");
        return 2;
    }
    long n_out = (long)(tend / dt + 1e-9);
    OrbitSample s;
    if (timing) {
        double t0 = now_s();
        for (long k = 0; k <= n_out; k++) {
            orbit_propagate(&p, (double)k * dt, &s);
        }
        double w = now_s() - t0;
        printf("calls %ld wall_s %.6f per_call_ns %.1f rk4_steps %lu restarts %lu\n",
               n_out + 1, w, 1e9 * w / (double)(n_out + 1), p.steps, p.restarts);
        return 0;
    }
    if (scn_epoch) {
        printf("# epoch_jd %.17g\n", el.epoch_jd); /* t = 0 of the samples (UTC ~ UT1) */
    }
    for (long k = 0; k <= n_out; k++) {
        double t = (double)k * dt;
        orbit_propagate(&p, t, &s);
        printf("%.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", t, s.r_N[0], s.r_N[1], s.r_N[2],
               s.v_N[0], s.v_N[1], s.v_N[2]);
    }
    return 0;
}
