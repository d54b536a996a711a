/* Command line of the plant process and the single-process runner. */
#include "sil/sil_args.h"

#include <stddef.h>
#include <limits.h>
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
            "  --run-id N         the run's identifier, in every lockstep message (default 0;\n"
            "                     tools/adcs_harness/run/sil_run.py draws a random one per two-process run):\n"
            "                     messages of another run, forged or undecodable ones are\n"
            "                     rejected, counted in run_stats.json, and the run fails\n"
            "  --duration-s S     override the scenario's run length\n"
            "  --csv-every N      CSV row and truth message every N firmware cycles (10)\n"
            "  --no-sim-log       do not write the sim-time LCM log\n"
            "  --sim-log-every N  the sample, CAN frames and answer of every N-th cycle\n"
            "                     in the sim log (1: all; telemetry, events, truth as ever)\n"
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
                   "  --transport T      memq (LCM memq://, default) or direct (no message bus:\n"
                   "                     the plant calls the firmware's cycle; same outputs;\n"
                   "                     not with --can)\n"
                   "  --no-helpers       no helper processes on the second core (knots ahead,\n"
                   "                     file writer): for many runs in parallel; same outputs\n"
                   "  --command-mode T:MODE  ground-command firmware mode MODE (0..4 or SAFE,\n"
                   "                     DETUMBLE, STABILIZE, SLEW, POINT) at the first cycle\n"
                   "                     at or after T s, once more next cycle if refused\n"
                   "                     (repeatable, up to 8)\n"
                   "  --command-params T:NAME=V[,NAME=V...]  ground-command a parameter set\n"
                   "                     (names as firmware/app/adcs_params.h) at the first cycle\n"
                   "                     at or after T s, all or nothing (repeatable, up to 8;\n"
                   "                     tools/adcs_harness/uplink/tle_uplink.py writes the orbit's)\n"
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

/* ---- option table: who takes the option, what it does, where it goes ---- */
typedef enum { FOR_ALL, FOR_SINGLE, FOR_PLANT } OptFor;

typedef enum {
    A_SET1,       /* flag: int field = 1 */
    A_SET0,       /* flag: int field = 0 */
    A_NO_HELPERS, /* flag: no helper processes, so no offloaded records either */
    A_STR,        /* the value itself */
    A_GROUND_CMD, /* appended to ground_cmd[] */
    A_GROUND_PARAMS, /* appended to ground_params[] */
    A_SEED,       /* non-negative integer: the seed override */
    A_RUN_ID,     /* integer 0..2^63-2: the run's identifier */
    A_DOUBLE,     /* number in [lo, hi] into a double field */
    A_INT         /* number in [lo, hi] into an int field (truncated) */
} OptAction;

typedef struct {
    const char *name;
    OptFor who;
    OptAction act;
    size_t off; /* of the field in SilArgs */
    double lo, hi;
} OptDef;

#define F(field) offsetof(SilArgs, field)
static const OptDef OPTS[] = {
    /* flags */
    {"--progress", FOR_ALL, A_SET1, F(opt.progress), 0, 0},
    {"--truth-attitude", FOR_ALL, A_SET1, F(opt.truth_att), 0, 0},
    {"--can", FOR_ALL, A_SET1, F(opt.can), 0, 0},
    {"--check", FOR_ALL, A_SET1, F(check), 0, 0},
    {"--no-sim-log", FOR_ALL, A_SET0, F(opt.sim_log), 0, 0},
    {"--through-end", FOR_SINGLE, A_SET1, F(through_end), 0, 0},
    {"--no-helpers", FOR_SINGLE, A_NO_HELPERS, 0, 0, 0},
    /* options with a value */
    {"--scenario", FOR_ALL, A_STR, F(scenario_path), 0, 0},
    {"--out", FOR_ALL, A_STR, F(opt.out_dir), 0, 0},
    {"--name", FOR_ALL, A_STR, F(opt.scenario), 0, 0},
    {"--lcm-url", FOR_PLANT, A_STR, F(lcm_url), 0, 0},
    {"--plan", FOR_SINGLE, A_STR, F(plan_path), 0, 0},
    {"--transport", FOR_SINGLE, A_STR, F(opt.transport), 0, 0},
    {"--fw-stats", FOR_SINGLE, A_STR, F(fw_stats_path), 0, 0},
    {"--command-mode", FOR_SINGLE, A_GROUND_CMD, 0, 0, 0},
    {"--command-params", FOR_SINGLE, A_GROUND_PARAMS, 0, 0, 0},
    {"--seed", FOR_ALL, A_SEED, 0, 0, 0},
    {"--run-id", FOR_ALL, A_RUN_ID, 0, 0, 0},
    {"--duration-s", FOR_ALL, A_DOUBLE, F(ov.duration_s), 1e-3, 1e9},
    {"--csv-every", FOR_ALL, A_INT, F(opt.csv_every), 1, 1e9},
    {"--sim-log-every", FOR_ALL, A_INT, F(opt.sim_log_every), 1, 1e9},
    {"--tlm-every", FOR_SINGLE, A_INT, F(tlm_every), 0, 1e9},
    {"--retry-ms", FOR_ALL, A_INT, F(lp.retry_ms), 1, 60000},
    {"--timeout-s", FOR_ALL, A_DOUBLE, F(lp.timeout_s), 1e-3, 3600},
    {"--first-timeout-s", FOR_ALL, A_DOUBLE, F(lp.first_timeout_s), 1e-3, 3600},
};
#undef F
#define N_OPTS (sizeof OPTS / sizeof OPTS[0])

static int is_flag(const OptDef *d)
{
    return d->act == A_SET1 || d->act == A_SET0 || d->act == A_NO_HELPERS;
}

/* The option of that name this program takes (the other program's are unknown here). */
static const OptDef *find_opt(const char *name, int single)
{
    for (size_t i = 0; i < N_OPTS; i++) {
        const OptDef *d = &OPTS[i];
        int taken = d->who == FOR_ALL || (d->who == FOR_SINGLE) == (single != 0);
        if (taken && strcmp(d->name, name) == 0) return d;
    }
    return NULL;
}

static void set_defaults(SilArgs *a, int single)
{
    memset(a, 0, sizeof *a);
    a->ov.duration_s = -1.0;
    a->tlm_every = 10;
    sil_lockstep_params_default(&a->lp);
    a->opt.csv_every = 10;
    a->opt.sim_log = 1;
    a->opt.sim_log_every = 1;
    a->opt.transport = single ? "memq" : "udpm";
    a->lp.memq = single;
    a->opt.offload_records = single;
    a->helpers = single;
}

static void set_int(SilArgs *a, size_t off, int x)
{
    memcpy((char *)a + off, &x, sizeof x);
}

static int parse_seed(SilArgs *a, const char *prog, const char *v)
{
    char *end = NULL;
    unsigned long long s = strtoull(v, &end, 10);
    if (*end || v[0] == '-' || !v[0]) {
        fprintf(stderr, "%s: --seed wants a non-negative integer, got '%s'\n", prog, v);
        return -1;
    }
    a->ov.has_seed = 1;
    a->ov.seed = s;
    return 0;
}

static int parse_run_id(SilArgs *a, const char *prog, const char *v)
{
    char *end = NULL;
    long long id = strtoll(v, &end, 10);
    if (!v[0] || *end || id < 0 || id == LLONG_MAX) {
        fprintf(stderr, "%s: --run-id wants an integer 0..2^63-2, got '%s'\n", prog, v);
        return -1;
    }
    a->lp.run_id = (int64_t)id;
    return 0;
}

static int add_ground_cmd(SilArgs *a, const char *prog, const char *v)
{
    if (a->n_ground_cmd >= SIL_MAX_GROUND_CMDS) {
        fprintf(stderr, "%s: --command-mode: at most %d commands\n", prog, SIL_MAX_GROUND_CMDS);
        return -1;
    }
    a->ground_cmd[a->n_ground_cmd++] = v;
    return 0;
}

/* What one option does to the arguments (v: its value; NULL for a flag).  -1 after a
 * message on stderr. */
static int apply_opt(SilArgs *a, const OptDef *d, const char *v, const char *prog)
{
    double x = 0.0;
    switch (d->act) {
    case A_SET1:
        set_int(a, d->off, 1);
        return 0;
    case A_SET0:
        set_int(a, d->off, 0);
        return 0;
    case A_NO_HELPERS:
        a->helpers = 0;
        a->opt.offload_records = 0;
        return 0;
    case A_STR:
        memcpy((char *)a + d->off, &v, sizeof v);
        return 0;
    case A_GROUND_CMD:
        return add_ground_cmd(a, prog, v);
    case A_GROUND_PARAMS:
        if (a->n_ground_params >= SIL_MAX_GROUND_CMDS) {
            fprintf(stderr, "%s: --command-params: at most %d commands\n", prog,
                    SIL_MAX_GROUND_CMDS);
            return -1;
        }
        a->ground_params[a->n_ground_params++] = v;
        return 0;
    case A_SEED:
        return parse_seed(a, prog, v);
    case A_RUN_ID:
        return parse_run_id(a, prog, v);
    case A_DOUBLE:
        if (num(prog, d->name, v, d->lo, d->hi, &x)) return -1;
        memcpy((char *)a + d->off, &x, sizeof x);
        return 0;
    case A_INT:
        if (num(prog, d->name, v, d->lo, d->hi, &x)) return -1;
        set_int(a, d->off, (int)x);
        return 0;
    }
    return -1;
}

int sil_args_parse(SilArgs *a, int argc, char **argv, const char *prog, int single)
{
    set_defaults(a, single);
    for (int i = 1; i < argc; i++) {
        const char *o = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(o, "-h") || !strcmp(o, "--help")) {
            usage(stdout, prog, single);
            return 0;
        }
        const OptDef *d = find_opt(o, single);
        if (d != NULL && is_flag(d)) {
            (void)apply_opt(a, d, NULL, prog);
            continue;
        }
        /* anything else takes a value, even an option unknown here */
        if (!v) {
            fprintf(stderr, "%s: unknown option or missing value: '%s'\n", prog, o);
            usage(stderr, prog, single);
            return SIL_EXIT_USAGE;
        }
        i++;
        if (d == NULL) {
            fprintf(stderr, "%s: unknown option '%s'\n", prog, o);
            usage(stderr, prog, single);
            return SIL_EXIT_USAGE;
        }
        if (apply_opt(a, d, v, prog) != 0) return SIL_EXIT_USAGE;
    }
    if (!a->scenario_path) {
        fprintf(stderr, "%s: --scenario FILE is required\n", prog);
        return SIL_EXIT_USAGE;
    }
    if (single && strcmp(a->opt.transport, "memq") != 0 &&
        strcmp(a->opt.transport, "direct") != 0) {
        fprintf(stderr, "%s: --transport wants memq or direct, got '%s'\n", prog,
                a->opt.transport);
        return SIL_EXIT_USAGE;
    }
    a->lp.memq = single && strcmp(a->opt.transport, "memq") == 0;
    return -1;
}
