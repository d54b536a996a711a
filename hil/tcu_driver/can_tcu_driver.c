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
#include <time.h>

#include "bsp/host/can_backend.h"
#include "tcu_driver/can_tcu_opts.h"
#include "bsp/host/host_signal.h"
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

/* The link manager's parameters from the command line: the heartbeat timeout follows the
 * telemetry timeout, and the on-time limit is raised to what is commanded. */
static int link_setup(const CanTcuOpts *o, TcuLinkParams *p)
{
    tcu_link_params_default(p);
    p->tlm_timeout_us = (uint32_t)o->tlm_timeout_ms * 1000u;
    p->hb_timeout_us = 5u * p->tlm_timeout_us;
    p->max_on_time_s = o->on_time_s > p->max_on_time_s ? o->on_time_s : p->max_on_time_s;
    if (tcu_link_params_check(p) != ADCS_OK) {
        fprintf(stderr, "can_tcu_driver: link parameters out of range\n");
        return -1;
    }
    return 0;
}

/* What the cycle loop counted, for the final report. */
typedef struct {
    long cycles;
    long healthy_cycles;
    long first_healthy;
    long rx_io_errors;
    int rc;
} DriverRun;

/* After N cycles, go on (up to M) until H cycles had a healthy link; a signal stops it. */
static int keep_cycling(const CanTcuOpts *o, const DriverRun *run, long k)
{
    return (k < o->cycles || (run->healthy_cycles < o->min_healthy && k < o->max_cycles)) &&
           !g_stop;
}

static void send_frames(CanBackend *be, const CanFrame *out, size_t n, DriverRun *run)
{
    for (size_t i = 0; i < n; i++) {
        int src = be->send(be, &out[i]);
        if (src == CAN_BE_EIO) {
            fprintf(stderr, "can_tcu_driver: send failed (device gone)\n");
            run->rc = 4;
            g_stop = 1;
        }
    }
}

static void count_health(const TcuLinkState *s, long k, DriverRun *run)
{
    if ((s->faults & (TCU_LINK_F_NOT_ALIVE | TCU_LINK_F_TLM_TIMEOUT | TCU_LINK_F_UNIT_FAULT)) ==
        0u) {
        run->healthy_cycles++;
        if (run->first_healthy < 0) run->first_healthy = k;
    }
}

/* Receive until the next cycle starts, stamping each frame with its arrival time. */
static void receive_until(CanBackend *be, TcuLinkState *s, const TcuLinkParams *p, uint64_t t0,
                          uint64_t deadline, DriverRun *run)
{
    for (;;) {
        CanFrame f;
        int r;
        while ((r = be->recv(be, &f)) == CAN_BE_FRAME) {
            (void)tcu_link_rx(s, p, &f, now_us() - t0);
        }
        if (r < 0) {
            run->rx_io_errors++;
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

/* The fixed wall-clock cycle: request (at its cycle), link cycle, send, receive. */
static void run_cycles(CanBackend *be, const CanTcuOpts *o, const TcuLinkParams *p,
                       TcuLinkState *s, uint64_t t0, DriverRun *run)
{
    TcuCoilCmdMsg cmd = {{o->duty[0], o->duty[1], o->duty[2]}, {true, true, true}, o->on_time_s};
    TcuWheelCmdMsg wcmd = {{o->wheel_volt[0], o->wheel_volt[1], o->wheel_volt[2]},
                           {true, true, true}};
    long k;
    for (k = 0; keep_cycling(o, run, k); k++) {
        uint64_t deadline = t0 + (uint64_t)(k + 1) * (uint64_t)o->period_ms * 1000u;
        uint64_t t = now_us();
        if (k == o->req_at) {
            (void)tcu_link_request(s, (uint8_t)o->req_cmd);
        }
        CanFrame out[TCU_LINK_MAX_TX];
        be->set_time(be, t - t0);
        size_t n = tcu_link_cycle(s, p, t - t0, &cmd, &wcmd, 1u, out, TCU_LINK_MAX_TX);
        send_frames(be, out, n, run);
        count_health(s, k, run);
        receive_until(be, s, p, t0, deadline, run);
    }
    run->cycles = k;
}

/* The JSON summary on stdout. */
static void print_report(const CanBackend *be, const TcuLinkState *s, const TcuLinkTelemetry *tm,
                         const DriverRun *run)
{
    const TcuLinkCounters *c = &s->cnt;
    printf("{\"cycles\": %ld, \"healthy_cycles\": %ld, \"first_healthy_cycle\": %ld,\n",
           run->cycles, run->healthy_cycles, run->first_healthy);
    printf(" \"counters\": {\"rx_ok\": %u, \"rx_bad_id\": %u, \"rx_bad_flags\": %u, "
           "\"rx_bad_dlc\": %u, \"rx_bad_crc\": %u, \"rx_bad_range\": %u, \"rx_repeated\": %u, "
           "\"rx_stale\": %u, \"tlm_timeouts\": %u, \"unit_faults\": %u, \"bad_cmd\": %u, "
           "\"safe_cycles\": %u, \"tx_frames\": %u},\n",
           c->rx_ok, c->rx_bad_id, c->rx_bad_flags, c->rx_bad_dlc, c->rx_bad_crc,
           c->rx_bad_range, c->rx_repeated, c->rx_stale, c->tlm_timeouts, c->unit_faults,
           c->bad_cmd, c->safe_cycles, c->tx_frames);
    printf(" \"backend\": {\"kind\": \"%s\", \"rx_frames\": %u, \"tx_frames\": %u, "
           "\"rx_errors\": %u, \"tx_errors\": %u, \"io_errors\": %ld},\n",
           be->kind, be->rx_frames, be->tx_frames, be->rx_errors, be->tx_errors,
           run->rx_io_errors);
    printf(" \"link_faults\": %u, \"link_faults_latched\": %u, \"healthy\": %s,\n", s->faults,
           s->faults_latched, tm->healthy ? "true" : "false");
    printf(" \"telemetry\": {\"current_A\": [%.5f, %.5f, %.5f], \"temp_C\": [%.2f, %.2f, %.2f], "
           "\"supply_V\": %.3f, \"wheel_speed\": [%.3f, %.3f, %.3f], \"tcu_faults\": %u, "
           "\"tcu_state\": %u, \"current_fresh\": %s},\n",
           (double)s->current.current_A[0], (double)s->current.current_A[1],
           (double)s->current.current_A[2], (double)s->thermal.temp_C[0],
           (double)s->thermal.temp_C[1], (double)s->thermal.temp_C[2],
           (double)s->thermal.supply_V, (double)s->speed.speed_rad_s[0],
           (double)s->speed.speed_rad_s[1], (double)s->speed.speed_rad_s[2], tm->tcu_faults,
           tm->tcu_state, tm->current_fresh ? "true" : "false");
    printf(" \"last_sent\": {\"duty\": [%.5f, %.5f, %.5f], \"enable\": [%d, %d, %d], "
           "\"on_time_s\": %.4f}}\n",
           (double)s->last_sent.duty[0], (double)s->last_sent.duty[1],
           (double)s->last_sent.duty[2], s->last_sent.enable[0], s->last_sent.enable[1],
           s->last_sent.enable[2], (double)s->last_sent.on_time_s);
    fflush(stdout);
}

int main(int argc, char **argv)
{
    CanTcuOpts o;
    char err[256];
    CanTcuOptsStatus st = can_tcu_opts_parse(&o, argc, argv, err, sizeof err);
    if (st == CAN_TCU_OPTS_HELP) {
        usage(stdout);
        return 0;
    }
    if (st != CAN_TCU_OPTS_RUN) {
        fprintf(stderr, "%s\n", err);
        if (st == CAN_TCU_OPTS_BAD_USAGE) usage(stderr);
        return 2;
    }
    CanBackend *be = can_backend_open(o.spec, err, sizeof(err));
    if (be == NULL) {
        fprintf(stderr, "can_tcu_driver: %s\n", err);
        return 3;
    }
    host_signal_install(on_signal);

    TcuLinkParams p;
    if (link_setup(&o, &p) != 0) {
        be->close(be);
        return 2;
    }
    TcuLinkState s;
    tcu_link_reset(&s);
    DriverRun run = {0, 0, -1, 0, 0};
    uint64_t t0 = now_us();
    run_cycles(be, &o, &p, &s, t0, &run);
    TcuLinkTelemetry tm;
    tcu_link_telemetry(&s, &p, now_us() - t0, &tm);
    print_report(be, &s, &tm, &run);
    be->close(be);
    return run.rc;
}
