/* Benchmark of firmware/core/slew: ns per call of the per-cycle tracking update, the
 * reference alone, and the one-off planner, measured side by side with a q_mul (the unit a
 * flight engineer can scale to the target) on the host.  Usage: bench_slew [repetitions]
 * Prints ratios; the per-cycle work has no iteration, the planner is bounded
 * (SLEW_PLAN_MAX_EVALS reference evaluations). */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "app/adcs_app.h"
#include "core/slew/slew.h"

static volatile float sink;

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef enum { K_QMUL, K_REF, K_UPDATE, K_PLAN } Kind;

static double time_calls(Kind k, const SlewParams *p, const SlewPlan *pl, long n, int reps)
{
    double best = 1e30;
    SlewState st;
    SlewInput in = {0};
    SlewOutput out;
    SlewRef r;
    SlewPlan tmp;
    Quatf q = {{0.9f, 0.1f, -0.3f, 0.2f}};
    for (int rep = 0; rep < reps; rep++) {
        slew_start(&st, p, pl, q_identity(), 0u);
        in.q_BR = q_identity();
        in.wheel_speed = v3_make(20.0f / p->wheel_inertia, 0.0f, 0.0f);
        in.att_valid = in.wheel_valid = true;
        double t0 = now_s();
        for (long i = 0; i < n; i++) {
            float t = (float)(i % 300) * 0.1f;
            switch (k) {
            case K_QMUL:
                q = q_mul(q, q_conj(q));
                sink = q.q[0];
                break;
            case K_REF:
                slew_reference(pl, t, &r);
                sink = r.u_ff_V.v[0];
                break;
            case K_UPDATE:
                in.t_us = (uint64_t)(i + 1) * 100000u;
                slew_update(&st, p, &in, &out);
                sink = out.wheel_voltage_V[0];
                break;
            case K_PLAN:
                slew_plan(p, 1.745f, v3_make(-0.8f, 0.33f, 0.47f), v3_make(20, 0, 0),
                          v3_make(50, 70, 90), &tmp);
                sink = tmp.T;
                break;
            }
        }
        double dt = (now_s() - t0) / (double)n;
        best = dt < best ? dt : best;
    }
    return best * 1e9;
}

int main(int argc, char **argv)
{
    int reps = argc > 1 ? atoi(argv[1]) : 5;
    if (reps < 1) {
        fprintf(stderr, "bench_slew: repetitions must be >= 1\n");
        return 2;
    }
    /* The flown slew parameters (the table, derived as the application does). */
    static AdcsDerived d;
    AdcsParams ap;
    adcs_params_default(&ap);
    adcs_app_derive(&ap, &d);
    SlewParams p = d.slewP;
    SlewPlan pl;
    if (slew_plan(&p, 1.745f, v3_make(-0.8f, 0.33f, 0.47f), v3_make(20, 0, 0),
                  v3_make(50, 70, 90), &pl) != ADCS_OK) {
        fprintf(stderr, "bench_slew: plan failed\n");
        return 1;
    }
    double qm = time_calls(K_QMUL, &p, &pl, 2000000, reps);
    double rf = time_calls(K_REF, &p, &pl, 500000, reps);
    double up = time_calls(K_UPDATE, &p, &pl, 300000, reps);
    double pn = time_calls(K_PLAN, &p, &pl, 300, reps);
    printf("slew bench (host, best of %d)      ns/call   x q_mul\n", reps);
    printf("  q_mul (unit)                     %8.1f   %7.1f\n", qm, 1.0);
    printf("  slew_reference                   %8.1f   %7.1f\n", rf, rf / qm);
    printf("  slew_update (one 10 Hz cycle)    %8.1f   %7.1f\n", up, up / qm);
    printf("  slew_plan (paper example)        %8.1f   %7.1f  (%u evals = %.0f updates)\n",
           pn, pn / qm, (unsigned)pl.evals, pn / up);
    return 0;
}
