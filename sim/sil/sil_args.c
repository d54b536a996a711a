/* Command line of the plant process and the single-process runner. */
#include "sil/sil_args.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sil/sil_proto.h"

static void usage(FILE *f, const char *prog, int single)
{
    fprintf(f,
            "usage: %s --scenario FILE [options]\n"
            "  %s\n"
            "  --scenario FILE    scenario file (sim/scenarios/*.scn)\n"
            "  --out DIR          write sil.csv, sil_sim.lcmlog, run_stats.json into DIR\n"
            "  --name NAME        scenario name for run_stats.json\n"
            "  --seed N           override the scenario's noise seed\n"
            "  --duration-s S     override the scenario's run length\n"
            "  --csv-every N      CSV row and truth message every N firmware cycles (10)\n"
            "  --no-sim-log       do not write the sim-time LCM log\n"
            "  --truth-attitude   give the firmware the true q_BO (controller-only run)\n"
            "  --can              coils and wheels only through CAN frames (TCU model)\n"
            "  --check            load and validate the scenario, then exit (0 = valid)\n"
            "  --progress         progress lines on stderr (simulated time, real-time factor)\n"
            "  --retry-ms MS      re-publish an unanswered sample after MS ms (50)\n"
            "  --timeout-s S      fail when the firmware does not answer within S s (5)\n"
            "  --first-timeout-s S  the same for the first sample (20: process start-up)\n",
            prog,
            single ? "Plant and firmware in one process, lockstep over LCM memq://."
                   : "SIL plant process: the time authority of the lockstep over LCM.");
    if (!single) fprintf(f, "  --lcm-url URL      LCM provider (default: LCM's default udpm)\n");
    else
        fprintf(f, "  --tlm-every N      firmware telemetry every N cycles (10)\n"
                   "  --no-helpers       no helper processes on the second core (knots ahead,\n"
                   "                     file writer): for many runs in parallel; same outputs\n"
                   "  --command-mode T:MODE  ground-command firmware mode MODE (0..4 or SAFE,\n"
                   "                     DETUMBLE, STABILIZE, SLEW, POINT) at the first cycle\n"
                   "                     at or after T s, once more next cycle if refused\n"
                   "                     (repeatable, up to 8)\n"
                   "  --plan FILE        the slew plan the firmware made on entering SLEW (JSON)\n"
                   "  --through-end      also fly and record the cycle at t = duration (a run of\n"
                   "                     D s otherwise ends with the cycle at D - one cycle)\n"
                   "  --fw-stats FILE    the firmware's accounting of the run (JSON: cycles per\n"
                   "                     mode, law saturation in STABILIZE, counters, mode events)\n");
}

static int num(const char *prog, const char *opt, const char *v, double lo, double hi,
               double *out)
{
    char *end = NULL;
    double x = v ? strtod(v, &end) : 0.0;
    if (!v || *end || !(x >= lo && x <= hi)) {
        fprintf(stderr, "%s: %s wants a number in [%g, %g], got '%s'\n", prog, opt, lo, hi,
                v ? v : "(nothing)");
        return -1;
    }
    *out = x;
    return 0;
}

int sil_args_parse(SilArgs *a, int argc, char **argv, const char *prog, int single)
{
    memset(a, 0, sizeof *a);
    a->ov.duration_s = -1.0;
    a->tlm_every = 10;
    sil_lockstep_params_default(&a->lp);
    a->opt.csv_every = 10;
    a->opt.sim_log = 1;
    a->opt.transport = single ? "memq" : "udpm";
    a->lp.memq = single;
    a->opt.offload_records = single;
    a->helpers = single;
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x = 0.0;
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            usage(stdout, prog, single);
            return 0;
        } else if (!strcmp(o, "--progress")) {
            a->opt.progress = 1;
            continue;
        } else if (!strcmp(o, "--truth-attitude")) {
            a->opt.truth_att = 1;
            continue;
        } else if (!strcmp(o, "--can")) {
            a->opt.can = 1;
            continue;
        } else if (!strcmp(o, "--check")) {
            a->check = 1;
            continue;
        } else if (!strcmp(o, "--no-sim-log")) {
            a->opt.sim_log = 0;
            continue;
        } else if (single && !strcmp(o, "--through-end")) {
            a->through_end = 1;
            continue;
        } else if (single && !strcmp(o, "--no-helpers")) {
            a->helpers = 0;
            a->opt.offload_records = 0;
            continue;
        }
        if (!v) {
            fprintf(stderr, "%s: unknown option or missing value: '%s'\n", prog, o);
            usage(stderr, prog, single);
            return SIL_EXIT_USAGE;
        }
        i++;
        if (!strcmp(o, "--scenario")) a->scenario_path = v;
        else if (!strcmp(o, "--out")) a->opt.out_dir = v;
        else if (!strcmp(o, "--name")) a->opt.scenario = v;
        else if (!single && !strcmp(o, "--lcm-url")) a->lcm_url = v;
        else if (single && !strcmp(o, "--plan")) a->plan_path = v;
        else if (single && !strcmp(o, "--fw-stats")) a->fw_stats_path = v;
        else if (single && !strcmp(o, "--command-mode")) {
            if (a->n_ground_cmd >= SIL_MAX_GROUND_CMDS) {
                fprintf(stderr, "%s: --command-mode: at most %d commands\n", prog,
                        SIL_MAX_GROUND_CMDS);
                return SIL_EXIT_USAGE;
            }
            a->ground_cmd[a->n_ground_cmd++] = v;
        }
        else if (!strcmp(o, "--seed")) {
            char *end = NULL;
            unsigned long long s = strtoull(v, &end, 10);
            if (*end || v[0] == '-' || !v[0]) {
                fprintf(stderr, "%s: --seed wants a non-negative integer, got '%s'\n", prog, v);
                return SIL_EXIT_USAGE;
            }
            a->ov.has_seed = 1;
            a->ov.seed = s;
        } else if (!strcmp(o, "--duration-s")) {
            if (num(prog, o, v, 1e-3, 1e9, &a->ov.duration_s)) return SIL_EXIT_USAGE;
        } else if (!strcmp(o, "--csv-every")) {
            if (num(prog, o, v, 1, 1e9, &x)) return SIL_EXIT_USAGE;
            a->opt.csv_every = (int)x;
        } else if (single && !strcmp(o, "--tlm-every")) {
            if (num(prog, o, v, 0, 1e9, &x)) return SIL_EXIT_USAGE;
            a->tlm_every = (int)x;
        } else if (!strcmp(o, "--retry-ms")) {
            if (num(prog, o, v, 1, 60000, &x)) return SIL_EXIT_USAGE;
            a->lp.retry_ms = (int)x;
        } else if (!strcmp(o, "--timeout-s")) {
            if (num(prog, o, v, 1e-3, 3600, &a->lp.timeout_s)) return SIL_EXIT_USAGE;
        } else if (!strcmp(o, "--first-timeout-s")) {
            if (num(prog, o, v, 1e-3, 3600, &a->lp.first_timeout_s)) return SIL_EXIT_USAGE;
        } else {
            fprintf(stderr, "%s: unknown option '%s'\n", prog, o);
            usage(stderr, prog, single);
            return SIL_EXIT_USAGE;
        }
    }
    if (!a->scenario_path) {
        fprintf(stderr, "%s: --scenario FILE is required\n", prog);
        return SIL_EXIT_USAGE;
    }
    return -1;
}
