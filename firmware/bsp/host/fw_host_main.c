/* adcs_fw: the firmware as a host process in the SIL.  It runs one cycle per sensor sample
 * from the plant (lockstep, see host_link.h) until the plant's end-of-run sample, and exits
 * with an error if the plant falls silent (so an orphaned firmware never lingers). */
#include <signal.h>
#include <stdio.h>
#include <time.h>

#include "bsp/host/fw_backend.h"
#include "bsp/host/fw_host_opts.h"
#include "bsp/host/host_can.h"
#include "bsp/host/host_link.h"
#include "bsp/host/host_signal.h"

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { g_stop = sig; }

static double wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void usage(FILE *f)
{
    fprintf(f,
            "usage: adcs_fw [--lcm-url URL] [--scenario FILE] [--tlm-every N] [--silence-s S]\n"
            "               [--can] [--check] [--print-param NAME]\n"
            "  Firmware host process of the SIL: answers each sensor sample on " HOST_CH_SENSORS
            "\n  with one cycle's output on " HOST_CH_CYCLE ".\n"
            "  --lcm-url URL    LCM provider (default: LCM's default udpm)\n"
            "  --scenario FILE  apply the scenario's fw.* parameters\n"
            "  --tlm-every N    telemetry every N cycles (default 10, 0 = off)\n"
            "  --silence-s S    exit with an error after S s without a sample (default 10)\n"
            "  --run-id N       the run's identifier (default 0): samples and CAN frames of\n"
            "                   another run (or forged) are rejected and counted\n"
            "  --can            command the coils only through CAN frames to the TCU model\n"
            "                   (channel " HOST_CH_CAN " on the same LCM, lockstep-ordered)\n"
            "  --check          load and validate the parameters (after --scenario), exit\n"
            "  --print-param P  print parameter P's effective value (after --scenario), exit\n"
            "  --drop-every N   fault injection: withhold the first answer to every Nth sample\n"
            "  --dup-every N    fault injection: send every Nth answer twice\n");
}

/* The runs that end before the lockstep: --check and --print-param.  Returns the exit code,
 * or -1 to go on with the backend open. */
static int open_backend(const FwHostOpts *o)
{
    char err[512];
    if (fwb_open(o->scenario, err, sizeof err) != 0) {
        fprintf(stderr, "adcs_fw: %s\n", err);
        return 2;
    }
    if (o->check) {
        fwb_close();
        return 0;
    }
    if (o->print_param) {
        float value = 0.0f;
        int known = fwb_param(o->print_param, &value) == 0;
        if (known) printf("%.9g\n", (double)value);
        else fprintf(stderr, "adcs_fw: unknown parameter '%s'\n", o->print_param);
        fwb_close();
        return known ? 0 : 2;
    }
    return -1;
}

/* LCM, the lockstep link, the CAN path if asked for, fault injection, signals.  A failure
 * exits 1 (as it always did, without tearing down what was set up before it). */
static int link_setup(const FwHostOpts *o, HostLink *hl, lcm_t **lcm_out)
{
    char err[512];
    lcm_t *lcm = lcm_create(o->lcm_url);
    if (!lcm) {
        fprintf(stderr, "adcs_fw: cannot create LCM (url %s); is multicast routed on lo?\n",
                o->lcm_url ? o->lcm_url : "default");
        return -1;
    }
    if (host_link_init(hl, lcm, (int32_t)o->tlm_every) != 0) {
        fprintf(stderr, "adcs_fw: cannot subscribe to %s\n", HOST_CH_SENSORS);
        return -1;
    }
    hl->run_id = (int64_t)o->run_id; /* before the CAN attach, which copies it */
    if (o->can && host_can_attach(hl, err, sizeof err) != 0) {
        fprintf(stderr, "adcs_fw: CAN: %s\n", err);
        return -1;
    }
    hl->drop_every = (int32_t)o->drop_every;
    hl->dup_every = (int32_t)o->dup_every;
    host_signal_install(on_signal);
    *lcm_out = lcm;
    return 0;
}

/* An idle 200 ms: a cycle since the last look restarts the silence clock, else a silence
 * longer than silence_s means the plant is gone (1). */
static int plant_gone(HostLink *hl, double *t_last, double silence_s)
{
    double now = wall_s();
    if (hl->cycles_since_poll > 0) {
        hl->cycles_since_poll = 0;
        *t_last = now;
    } else if (now - *t_last > silence_s) {
        fprintf(stderr,
                "adcs_fw: no sensor sample from the plant for %.1f s (last seq %d); "
                "the plant stopped, exiting\n",
                silence_s, (int)hl->last_seq);
        return 1;
    }
    return 0;
}

/* One cycle per sample until the plant's end-of-run sample; the exit code. */
static int serve_lockstep(lcm_t *lcm, HostLink *hl, double silence_s)
{
    double t_last = wall_s();
    while (!hl->ended && !g_stop) {
        int r = lcm_handle_timeout(lcm, 200);
        if (r < 0 && g_stop) break; /* EINTR: the signal's own exit */
        if (r < 0) {
            fprintf(stderr, "adcs_fw: LCM receive failed\n");
            return 1;
        }
        if (r > 0) {
            /* Reading the clock only every few hundred messages keeps it off the hot path. */
            if (hl->cycles_since_poll < 256) continue;
            hl->cycles_since_poll = 0;
            t_last = wall_s();
            continue;
        }
        if (plant_gone(hl, &t_last, silence_s)) return 3;
    }
    return 0;
}

static void print_report(const HostLink *hl)
{
    fprintf(stderr,
            "adcs_fw[%s]: %d cycles, %d repeated samples, %d stale, %d gaps, %d bad, "
            "%d answers withheld, %d messages rejected (another run's or undecodable)\n",
            fwb_name(), (int)hl->n_cycles, (int)hl->n_repeat, (int)hl->n_stale, (int)hl->n_gap,
            (int)hl->n_bad, (int)hl->n_dropped, (int)host_link_rejected(hl));
}

int main(int argc, char **argv)
{
    FwHostOpts o;
    char err[512];
    FwHostOptsStatus st = fw_host_opts_parse(&o, argc, argv, err, sizeof err);
    if (st == FW_HOST_OPTS_HELP) {
        usage(stdout);
        return 0;
    }
    if (st != FW_HOST_OPTS_RUN) {
        fprintf(stderr, "%s\n", err);
        if (st == FW_HOST_OPTS_BAD_USAGE) usage(stderr);
        return 2;
    }
    int rc = open_backend(&o);
    if (rc >= 0) return rc;
    static HostLink hl;
    lcm_t *lcm = NULL;
    if (link_setup(&o, &hl, &lcm) != 0) return 1;
    rc = serve_lockstep(lcm, &hl, o.silence_s);
    if (g_stop) rc = host_signal_exit_status((int)g_stop);
    print_report(&hl);
    host_can_detach(&hl);
    host_link_fini(&hl);
    lcm_destroy(lcm);
    fwb_close();
    return rc;
}
