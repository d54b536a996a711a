/* adcs_fw: the firmware as a host process in the SIL.  It runs one cycle per sensor sample
 * from the plant (lockstep, see host_link.h) until the plant's end-of-run sample, and exits
 * with an error if the plant falls silent (so an orphaned firmware never lingers). */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bsp/host/fw_backend.h"
#include "bsp/host/host_can.h"
#include "bsp/host/host_link.h"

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
            "  --can            command the coils only through CAN frames to the TCU model\n"
            "                   (channel " HOST_CH_CAN " on the same LCM, lockstep-ordered)\n"
            "  --check          load and validate the parameters (after --scenario), exit\n"
            "  --print-param P  print parameter P's effective value (after --scenario), exit\n"
            "  --drop-every N   fault injection: withhold the first answer to every Nth sample\n"
            "  --dup-every N    fault injection: send every Nth answer twice\n");
}

int main(int argc, char **argv)
{
    const char *url = NULL, *scenario = NULL, *print_param = NULL;
    int check = 0, can = 0;
    long tlm_every = 10, drop_every = 0, dup_every = 0;
    double silence_s = 10.0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end = NULL;
        if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            usage(stdout);
            return 0;
        } else if (!strcmp(a, "--lcm-url") && v) {
            url = v;
            i++;
        } else if (!strcmp(a, "--can")) {
            can = 1;
        } else if (!strcmp(a, "--check")) {
            check = 1;
        } else if (!strcmp(a, "--print-param") && v) {
            print_param = v;
            i++;
        } else if (!strcmp(a, "--scenario") && v) {
            scenario = v;
            i++;
        } else if (!strcmp(a, "--tlm-every") && v) {
            tlm_every = strtol(v, &end, 10);
            if (*end || tlm_every < 0 || tlm_every > 1000000) {
                fprintf(stderr, "adcs_fw: --tlm-every wants an integer 0..1000000, got '%s'\n", v);
                return 2;
            }
            i++;
        } else if ((!strcmp(a, "--drop-every") || !strcmp(a, "--dup-every")) && v) {
            long n = strtol(v, &end, 10);
            if (*end || n < 0 || n > 1000000000L) {
                fprintf(stderr, "adcs_fw: %s wants an integer >= 0, got '%s'\n", a, v);
                return 2;
            }
            if (a[2] == 'd' && a[3] == 'r') drop_every = n;
            else dup_every = n;
            i++;
        } else if (!strcmp(a, "--silence-s") && v) {
            silence_s = strtod(v, &end);
            if (*end || !(silence_s > 0.0)) {
                fprintf(stderr, "adcs_fw: --silence-s wants a positive number, got '%s'\n", v);
                return 2;
            }
            i++;
        } else {
            fprintf(stderr, "adcs_fw: unknown or incomplete option '%s'\n", a);
            usage(stderr);
            return 2;
        }
    }

    char err[512];
    if (fwb_open(scenario, err, sizeof err) != 0) {
        fprintf(stderr, "adcs_fw: %s\n", err);
        return 2;
    }
    if (check) {
        fwb_close();
        return 0;
    }
    if (print_param) {
        float value = 0.0f;
        int known = fwb_param(print_param, &value) == 0;
        if (known) printf("%.9g\n", (double)value);
        else fprintf(stderr, "adcs_fw: unknown parameter '%s'\n", print_param);
        fwb_close();
        return known ? 0 : 2;
    }
    lcm_t *lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "adcs_fw: cannot create LCM (url %s); is multicast routed on lo?\n",
                url ? url : "default");
        return 1;
    }
    static HostLink hl;
    if (host_link_init(&hl, lcm, (int32_t)tlm_every) != 0) {
        fprintf(stderr, "adcs_fw: cannot subscribe to %s\n", HOST_CH_SENSORS);
        return 1;
    }
    if (can && host_can_attach(&hl, err, sizeof err) != 0) {
        fprintf(stderr, "adcs_fw: CAN: %s\n", err);
        return 1;
    }
    hl.drop_every = (int32_t)drop_every;
    hl.dup_every = (int32_t)dup_every;
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);

    int rc = 0;
    double t_last = wall_s();
    while (!hl.ended && !g_stop) {
        int r = lcm_handle_timeout(lcm, 200);
        if (r < 0) {
            fprintf(stderr, "adcs_fw: LCM receive failed\n");
            rc = 1;
            break;
        }
        if (r > 0) {
            /* Reading the clock only every few hundred messages keeps it off the hot path. */
            if (hl.cycles_since_poll < 256) continue;
            hl.cycles_since_poll = 0;
            t_last = wall_s();
            continue;
        }
        double now = wall_s();
        if (hl.cycles_since_poll > 0) {
            hl.cycles_since_poll = 0;
            t_last = now;
        } else if (now - t_last > silence_s) {
            fprintf(stderr,
                    "adcs_fw: no sensor sample from the plant for %.1f s (last seq %d); "
                    "the plant stopped, exiting\n",
                    silence_s, (int)hl.last_seq);
            rc = 3;
            break;
        }
    }
    if (g_stop) rc = 5;
    fprintf(stderr,
            "adcs_fw[%s]: %d cycles, %d repeated samples, %d stale, %d gaps, %d bad, "
            "%d answers withheld\n",
            fwb_name(), (int)hl.n_cycles, (int)hl.n_repeat, (int)hl.n_stale, (int)hl.n_gap,
            (int)hl.n_bad, (int)hl.n_dropped);
    host_can_detach(&hl);
    host_link_fini(&hl);
    lcm_destroy(lcm);
    fwb_close();
    return rc;
}
