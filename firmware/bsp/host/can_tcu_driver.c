/* can_tcu_driver: the firmware side of the TCU link as a host process, for HIL and interop
 * tests.  Runs the link manager (firmware/proto/tcu_link) at a fixed wall-clock cycle over
 * any host CAN backend and prints a JSON summary (counters, telemetry, what was sent last).
 *
 *   can_tcu_driver --can slcan:/dev/pts/7@500000 --cycles 100 --period-ms 20 \
 *                  --duty 0.5,-0.25,0.75 --on-time 0.015
 */
#define _DEFAULT_SOURCE
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bsp/host/can_backend.h"
#include "proto/tcu_link.h"

static volatile sig_atomic_t g_stop = 0;

static void on_signal(int sig)
{
    (void)sig;
    g_stop = 1;
}

static uint64_t now_us(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}

static void usage(FILE *o)
{
    fprintf(o,
            "usage: can_tcu_driver --can SPEC [options]\n"
            "  --can SPEC         slcan:<dev>[@bitrate] | socketcan:<if> | lcm:<chan>[@url]\n"
            "  --cycles N         firmware cycles to run (default 50)\n"
            "  --min-healthy H    after N cycles, go on until H cycles had a healthy link ...\n"
            "  --max-cycles M     ... but at most M cycles in all (a peer still starting, or a\n"
            "                     slow one, is waited for with a bound; default M = N)\n"
            "  --period-ms P      cycle period in wall-clock ms (default 20)\n"
            "  --duty X,Y,Z       commanded signed PWM duty per coil, [-1,1] (default 0,0,0)\n"
            "  --on-time S        commanded actuation time per cycle [s] (default 0.01)\n"
            "  --tlm-timeout-ms T telemetry silence that forces the safe command (default 100)\n"
            "  --wheel-volt X,Y,Z wheel voltage command [V] (default 0,0,0)\n"
            "  --request CMD@K    send TCU_Control CMD (self-test|reset|clear) at cycle K\n"
            "  -h, --help         this help\n"
            "Prints one JSON object on stdout at the end; exit 0 unless the backend failed.\n");
}

static int parse3(const char *s, float v[3])
{
    char *end;
    for (int k = 0; k < 3; k++) {
        v[k] = strtof(s, &end);
        if (end == s) return -1;
        if (k < 2) {
            if (*end != ',') return -1;
            s = end + 1;
        } else if (*end != '\0') {
            return -1;
        }
    }
    return 0;
}

int main(int argc, char **argv)
{
    const char *spec = NULL;
    long cycles = 50, period_ms = 20, tlm_timeout_ms = 100, min_healthy = 0, max_cycles = 0;
    float duty[3] = {0, 0, 0}, wv[3] = {0, 0, 0}, on_time = 0.01f;
    int req_cmd = 0;
    long req_at = -1;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            return 0;
        }
        if (v == NULL) {
            fprintf(stderr, "can_tcu_driver: %s needs a value (or unknown option)\n", a);
            usage(stderr);
            return 2;
        }
        char *end = NULL;
        if (strcmp(a, "--can") == 0) {
            spec = v;
        } else if (strcmp(a, "--cycles") == 0) {
            cycles = strtol(v, &end, 10);
        } else if (strcmp(a, "--min-healthy") == 0) {
            min_healthy = strtol(v, &end, 10);
        } else if (strcmp(a, "--max-cycles") == 0) {
            max_cycles = strtol(v, &end, 10);
        } else if (strcmp(a, "--period-ms") == 0) {
            period_ms = strtol(v, &end, 10);
        } else if (strcmp(a, "--tlm-timeout-ms") == 0) {
            tlm_timeout_ms = strtol(v, &end, 10);
        } else if (strcmp(a, "--on-time") == 0) {
            on_time = strtof(v, &end);
        } else if (strcmp(a, "--duty") == 0) {
            if (parse3(v, duty) != 0) {
                fprintf(stderr, "can_tcu_driver: --duty wants X,Y,Z, got '%s'\n", v);
                return 2;
            }
        } else if (strcmp(a, "--wheel-volt") == 0) {
            if (parse3(v, wv) != 0) {
                fprintf(stderr, "can_tcu_driver: --wheel-volt wants X,Y,Z, got '%s'\n", v);
                return 2;
            }
        } else if (strcmp(a, "--request") == 0) {
            const char *at = strchr(v, '@');
            if (at == NULL) {
                fprintf(stderr, "can_tcu_driver: --request wants CMD@CYCLE\n");
                return 2;
            }
            size_t n = (size_t)(at - v);
            req_cmd = (n == 9 && strncmp(v, "self-test", 9) == 0) ? TCU_CTL_SELF_TEST
                      : (n == 5 && strncmp(v, "reset", 5) == 0)   ? TCU_CTL_RESET
                      : (n == 5 && strncmp(v, "clear", 5) == 0)   ? TCU_CTL_CLEAR_FAULTS
                                                                  : 0;
            req_at = strtol(at + 1, &end, 10);
            if (req_cmd == 0) {
                fprintf(stderr, "can_tcu_driver: unknown request '%.*s'\n", (int)n, v);
                return 2;
            }
        } else {
            fprintf(stderr, "can_tcu_driver: unknown option %s\n", a);
            usage(stderr);
            return 2;
        }
        if (end != NULL && *end != '\0') {
            fprintf(stderr, "can_tcu_driver: bad number '%s' for %s\n", v, a);
            return 2;
        }
        i++;
    }
    if (spec == NULL || cycles <= 0 || period_ms <= 0 || tlm_timeout_ms <= 0 || min_healthy < 0 ||
        max_cycles < 0) {
        fprintf(stderr, "can_tcu_driver: need --can SPEC and positive --cycles/--period-ms\n");
        usage(stderr);
        return 2;
    }
    char err[256];
    CanBackend *be = can_backend_open(spec, err, sizeof(err));
    if (be == NULL) {
        fprintf(stderr, "can_tcu_driver: %s\n", err);
        return 3;
    }
    signal(SIGTERM, on_signal);
    signal(SIGINT, on_signal);

    TcuLinkParams p;
    tcu_link_params_default(&p);
    p.tlm_timeout_us = (uint32_t)tlm_timeout_ms * 1000u;
    p.hb_timeout_us = 5u * p.tlm_timeout_us;
    p.max_on_time_s = on_time > p.max_on_time_s ? on_time : p.max_on_time_s;
    if (tcu_link_params_check(&p) != ADCS_OK) {
        fprintf(stderr, "can_tcu_driver: link parameters out of range\n");
        be->close(be);
        return 2;
    }
    TcuLinkState s;
    tcu_link_reset(&s);
    TcuCoilCmdMsg cmd = {{duty[0], duty[1], duty[2]}, {true, true, true}, on_time};
    TcuWheelCmdMsg wcmd = {{wv[0], wv[1], wv[2]}, {true, true, true}};
    long healthy_cycles = 0, first_healthy = -1, rx_io_errors = 0;
    int rc = 0;
    uint64_t t0 = now_us();
    long k;
    for (k = 0; (k < cycles || (healthy_cycles < min_healthy && k < max_cycles)) && !g_stop; k++) {
        uint64_t deadline = t0 + (uint64_t)(k + 1) * (uint64_t)period_ms * 1000u;
        uint64_t t = now_us();
        if (k == req_at) {
            (void)tcu_link_request(&s, (uint8_t)req_cmd);
        }
        CanFrame out[TCU_LINK_MAX_TX];
        be->set_time(be, t - t0);
        size_t n = tcu_link_cycle(&s, &p, t - t0, &cmd, &wcmd, 1u, out, TCU_LINK_MAX_TX);
        for (size_t i = 0; i < n; i++) {
            int src = be->send(be, &out[i]);
            if (src == CAN_BE_EIO) {
                fprintf(stderr, "can_tcu_driver: send failed (device gone)\n");
                rc = 4;
                g_stop = 1;
            }
        }
        if ((s.faults & (TCU_LINK_F_NOT_ALIVE | TCU_LINK_F_TLM_TIMEOUT | TCU_LINK_F_UNIT_FAULT)) ==
            0u) {
            healthy_cycles++;
            if (first_healthy < 0) first_healthy = k;
        }
        /* Receive until the next cycle starts, stamping each frame with its arrival time. */
        for (;;) {
            CanFrame f;
            int r;
            while ((r = be->recv(be, &f)) == CAN_BE_FRAME) {
                (void)tcu_link_rx(&s, &p, &f, now_us() - t0);
            }
            if (r < 0) {
                rx_io_errors++;
            }
            uint64_t tn = now_us();
            if (tn >= deadline || g_stop) break;
            struct pollfd pfd = {be->fd(be), POLLIN, 0};
            int wait_ms = (int)((deadline - tn + 999u) / 1000u);
            if (pfd.fd >= 0) {
                (void)poll(&pfd, 1, wait_ms);
            } else {
                struct timespec ts = {0, 1000000};
                nanosleep(&ts, NULL);
            }
        }
    }
    TcuLinkTelemetry tm;
    tcu_link_telemetry(&s, &p, now_us() - t0, &tm);
    const TcuLinkCounters *c = &s.cnt;
    printf("{\"cycles\": %ld, \"healthy_cycles\": %ld, \"first_healthy_cycle\": %ld,\n", k,
           healthy_cycles, first_healthy);
    printf(" \"counters\": {\"rx_ok\": %u, \"rx_bad_id\": %u, \"rx_bad_flags\": %u, "
           "\"rx_bad_dlc\": %u, \"rx_bad_crc\": %u, \"rx_bad_range\": %u, \"rx_repeated\": %u, "
           "\"rx_stale\": %u, \"tlm_timeouts\": %u, \"unit_faults\": %u, \"bad_cmd\": %u, "
           "\"safe_cycles\": %u, \"tx_frames\": %u},\n",
           c->rx_ok, c->rx_bad_id, c->rx_bad_flags, c->rx_bad_dlc, c->rx_bad_crc,
           c->rx_bad_range, c->rx_repeated, c->rx_stale, c->tlm_timeouts, c->unit_faults,
           c->bad_cmd, c->safe_cycles, c->tx_frames);
    printf(" \"backend\": {\"kind\": \"%s\", \"rx_frames\": %u, \"tx_frames\": %u, "
           "\"rx_errors\": %u, \"tx_errors\": %u, \"io_errors\": %ld},\n",
           be->kind, be->rx_frames, be->tx_frames, be->rx_errors, be->tx_errors, rx_io_errors);
    printf(" \"link_faults\": %u, \"link_faults_latched\": %u, \"healthy\": %s,\n", s.faults,
           s.faults_latched, tm.healthy ? "true" : "false");
    printf(" \"telemetry\": {\"current_A\": [%.5f, %.5f, %.5f], \"temp_C\": [%.2f, %.2f, %.2f], "
           "\"supply_V\": %.3f, \"wheel_speed\": [%.3f, %.3f, %.3f], \"tcu_faults\": %u, "
           "\"tcu_state\": %u, \"current_fresh\": %s},\n",
           (double)s.current.current_A[0], (double)s.current.current_A[1],
           (double)s.current.current_A[2], (double)s.thermal.temp_C[0],
           (double)s.thermal.temp_C[1], (double)s.thermal.temp_C[2], (double)s.thermal.supply_V,
           (double)s.speed.speed_rad_s[0], (double)s.speed.speed_rad_s[1],
           (double)s.speed.speed_rad_s[2], tm.tcu_faults, tm.tcu_state,
           tm.current_fresh ? "true" : "false");
    printf(" \"last_sent\": {\"duty\": [%.5f, %.5f, %.5f], \"enable\": [%d, %d, %d], "
           "\"on_time_s\": %.4f}}\n",
           (double)s.last_sent.duty[0], (double)s.last_sent.duty[1], (double)s.last_sent.duty[2],
           s.last_sent.enable[0], s.last_sent.enable[1], s.last_sent.enable[2],
           (double)s.last_sent.on_time_s);
    fflush(stdout);
    be->close(be);
    return rc;
}
