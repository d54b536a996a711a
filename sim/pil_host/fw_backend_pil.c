/* The firmware in the loop on its flight image: each cycle's sample goes to the board over
 * its PIL link (pil_serial.h; QEMU's netduinoplus2 by default) and its answer comes back;
 * the SIL's plant loop, lockstep, records and outputs are the same as with the host build.
 *
 * Parameters: the same set as the host build's (defaults, then the scenario's fw.* lines,
 * validated), uploaded before the first cycle as the board's stored set (PARAM frames, then
 * a commit the board confirms with BOOT).  The emulator has no writable flash, so after a
 * board reset the host sends the stored set again, as the flash would hold it.
 * Environment (set by tools/adcs_harness/run/sil_run.py --pil):
 *   ADCS_PIL_ELF        flight image with the PIL link (required)
 *   ADCS_PIL_QEMU       emulator (default qemu-system-arm)
 *   ADCS_PIL_LOG        the emulator's output (default: discarded)
 *   ADCS_PIL_STATS      per-cycle target measurements as CSV (default: none)
 *   ADCS_PIL_TIMEOUT_S  wall-clock bound on one exchange (default 10)
 *   ADCS_PIL_RESET_AT_S kill and restart the emulator once at this simulated time
 * Fault injection for the tests:
 *   ADCS_PIL_HANG_AT_S  mark the sample at this time PIL_LINK_VALID_HANG: the board's main
 *                       loop stops kicking after the cycle and its watchdog resets it
 *   ADCS_PIL_STOP_AT_S  SIGSTOP the emulator at this time: a board that stops answering
 * A board that resets by itself (a BOOT instead of an ANSWER) gets its stored set again and
 * the lost sample once more; every reset is reported on stderr and counted in telemetry. */
#include "bsp/host/fw_backend.h"
#include "pil_host/fw_backend_pil.h"

#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app/adcs_params.h"
#include "bsp/host/fw_scenario_params.h"

static PilSerial g_link;
static int g_open, g_failed;
static AdcsParams g_params;
static FILE *g_stats;
static double g_reset_at_s = -1.0, g_hang_at_s = -1.0, g_stop_at_s = -1.0;
static uint32_t g_resets, g_self_resets;

PilSerial *fwb_pil_serial(void) { return g_open ? &g_link : NULL; }

static double env_num(const char *name, double def)
{
    const char *v = getenv(name);
    return v && *v ? strtod(v, NULL) : def;
}

/* Sends every parameter that differs from the image's own default, then the commit. */
static int upload_params(char *err, size_t errlen)
{
    for (int i = 0; i < adcs_params_count(); i++) {
        const AdcsParamInfo *in = adcs_params_info(i);
        float v = 0.0f;
        (void)adcs_params_get(&g_params, in->name, &v);
        if (!(v < in->def || v > in->def)) continue;
        if (pil_serial_param(&g_link, (uint16_t)i, v) != 0) {
            snprintf(err, errlen, "%s", g_link.err);
            return -1;
        }
    }
    if (pil_serial_param_commit(&g_link) != 0) {
        snprintf(err, errlen, "%s", g_link.err);
        return -1;
    }
    if (g_link.boot.init_status != 0u) {
        const AdcsParamInfo *bad = g_link.boot.param_index != 0xFFFFu ? adcs_params_info(g_link.boot.param_index) : NULL;
        snprintf(err, errlen, "the board refused the parameter set (status %u%s%s)", g_link.boot.init_status,
                 bad ? ", parameter " : "", bad ? bad->name : "");
        return -1;
    }
    return 0;
}

int fwb_open(const char *scenario_path, char *err, size_t errlen)
{
    if (fw_scenario_load_params(&g_params, scenario_path, err, errlen) != 0) return -1;
    PilSerialParams p;
    p.elf = getenv("ADCS_PIL_ELF");
    p.qemu = getenv("ADCS_PIL_QEMU") ? getenv("ADCS_PIL_QEMU") : "qemu-system-arm";
    p.log_path = getenv("ADCS_PIL_LOG");
    p.timeout_s = env_num("ADCS_PIL_TIMEOUT_S", 10.0);
    p.boot_timeout_s = 30.0;
    g_reset_at_s = env_num("ADCS_PIL_RESET_AT_S", -1.0);
    g_hang_at_s = env_num("ADCS_PIL_HANG_AT_S", -1.0);
    g_stop_at_s = env_num("ADCS_PIL_STOP_AT_S", -1.0);
    if (p.elf == NULL || *p.elf == '\0') {
        snprintf(err, errlen, "the PIL backend needs ADCS_PIL_ELF (the flight image with the PIL link)");
        return -1;
    }
    if (pil_serial_start(&g_link, &p) != 0) {
        snprintf(err, errlen, "%s", g_link.err);
        return -1;
    }
    g_open = 1;
    if (upload_params(err, errlen) != 0) {
        fwb_close();
        return -1;
    }
    const char *sp = getenv("ADCS_PIL_STATS");
    if (sp && *sp) {
        g_stats = fopen(sp, "w");
        if (g_stats)
            fputs("seq,t_s,insns,stack_used,overruns,frames_bad,junk_bytes,seq_gaps,slcan_errors,"
                  "can_wait_short,boots\n", g_stats);
    }
    return 0;
}

static void board_reset(const AdcsSensorInput *in)
{
    fprintf(stderr, "[pil] board reset at t = %.1f s (cycle %u): emulator killed and restarted\n",
            1e-6 * (double)in->t_us, (unsigned)in->seq);
    char err[256];
    if (pil_serial_restart(&g_link) != 0 || upload_params(err, sizeof err) != 0) {
        fprintf(stderr, "[pil] %s\n", g_link.err);
        g_failed = 1;
    }
    g_resets++;
}

int fwb_cycle(const AdcsSensorInput *in, AdcsCycleOutput *out)
{
    if (!g_open || g_failed) return -1;
    if (g_reset_at_s >= 0.0 && 1e-6 * (double)in->t_us >= g_reset_at_s) {
        g_reset_at_s = -1.0;
        board_reset(in);
        if (g_failed) return -1;
    }
    AdcsSensorInput sample = *in;
    double t_s = 1e-6 * (double)in->t_us;
    if (g_hang_at_s >= 0.0 && t_s >= g_hang_at_s) {
        g_hang_at_s = -1.0;
        sample.valid |= PIL_LINK_VALID_HANG;
    }
    if (g_stop_at_s >= 0.0 && t_s >= g_stop_at_s && g_link.pid > 0) {
        g_stop_at_s = -1.0;
        kill(g_link.pid, SIGSTOP);
    }
    uint32_t insns = 0;
    int r = pil_serial_exchange(&g_link, &sample, out, &insns);
    if (r == 1) {
        fprintf(stderr, "[pil] the board reset itself at t = %.1f s (cycle %u, reset cause %u): stored set sent "
                        "again, the sample repeated\n", t_s, (unsigned)in->seq, (unsigned)g_link.boot.reset_cause);
        char err[256];
        g_self_resets++;
        if (upload_params(err, sizeof err) != 0) {
            fprintf(stderr, "[pil] %s\n", err);
            g_failed = 1;
            return -1;
        }
        r = pil_serial_exchange(&g_link, in, out, &insns);
    }
    if (r != 0) {
        fprintf(stderr, "[pil] %s\n", r < 0 ? g_link.err : "the board reset again at once");
        g_failed = 1;
        return -1;
    }
    if (g_stats) {
        const PilStats *st = &g_link.stats;
        fprintf(g_stats, "%u,%.3f,%u,%u,%u,%u,%u,%u,%u,%u,%u\n", (unsigned)in->seq, 1e-6 * (double)in->t_us,
                (unsigned)st->cycle_insns, (unsigned)st->stack_used, (unsigned)st->overruns,
                (unsigned)st->frames_bad, (unsigned)st->junk_bytes, (unsigned)st->seq_gaps,
                (unsigned)st->slcan_errors, (unsigned)st->can_wait_short, (unsigned)g_link.cnt.boots);
    }
    return 0;
}

static const char *const k_health[FW_HEALTH_N] = {
    "cycles", "cycle_insns", "stack_used", "overruns", "frames_bad", "junk_bytes", "seq_gaps",
    "slcan_errors", "can_wait_short", "boots", "host_frames_bad", "host_can_short", "resets", "self_resets", NULL, NULL,
};

void fwb_health(int32_t c[FW_HEALTH_N], int32_t *reason)
{
    const PilStats *st = &g_link.stats;
    memset(c, 0, sizeof(int32_t) * FW_HEALTH_N);
    c[0] = (int32_t)g_link.cnt.exchanges;
    c[1] = (int32_t)st->cycle_insns;
    c[2] = (int32_t)st->stack_used;
    c[3] = (int32_t)st->overruns;
    c[4] = (int32_t)st->frames_bad;
    c[5] = (int32_t)st->junk_bytes;
    c[6] = (int32_t)st->seq_gaps;
    c[7] = (int32_t)st->slcan_errors;
    c[8] = (int32_t)st->can_wait_short;
    c[9] = (int32_t)g_link.cnt.boots;
    c[10] = (int32_t)(g_link.cnt.frames.bad_crc + g_link.cnt.frames.bad_len);
    c[11] = (int32_t)g_link.cnt.can_short;
    c[12] = (int32_t)g_resets;
    c[13] = (int32_t)g_self_resets;
    *reason = 0;
}

const char *fwb_health_name(int slot) { return slot >= 0 && slot < FW_HEALTH_N ? k_health[slot] : NULL; }

int fwb_param(const char *name, float *value)
{
    return adcs_params_get(&g_params, name, value) == ADCS_OK ? 0 : -1;
}

const char *fwb_name(void) { return "pil"; }

int fwb_set_ground(struct FwGround *g)
{
    (void)g;
    return -1; /* the ground segment commands the host build's app in memory */
}

int fwb_ground_stats(const char *path, char *err, size_t errlen)
{
    if (path == NULL) return 0;
    snprintf(err, errlen, "no ground segment with the PIL backend");
    return -1;
}

/* The link's traffic: each frame's size on the wire (fixed by pil_link.h) and the bytes that
 * went each way, per cycle, beside the stats CSV (pil_link.json). */
static void write_link_json(void)
{
    const char *sp = getenv("ADCS_PIL_STATS");
    if (!sp || !*sp || !g_open) return;
    char path[1024];
    snprintf(path, sizeof path, "%s", sp);
    char *slash = strrchr(path, '/');
    snprintf(slash ? slash + 1 : path, sizeof path - (size_t)(slash ? slash + 1 - path : 0), "pil_link.json");
    FILE *f = fopen(path, "w");
    if (!f) return;
    const PilSerialCounters *c = &g_link.cnt;
    double n = c->exchanges > 0 ? (double)c->exchanges : 1.0;
    const unsigned over = PIL_FRAME_HEADER + PIL_FRAME_TRAILER;
    fprintf(f, "{\n  \"frame_bytes\": {\"SAMPLE\": %u, \"ANSWER\": %u, \"STATS\": %u, \"BOOT\": %u, \"PARAM\": %u},\n",
            over + PIL_LINK_SAMPLE_BYTES, over + PIL_LINK_ANSWER_BYTES, over + PIL_LINK_STATS_BYTES,
            over + PIL_LINK_BOOT_BYTES, over + PIL_LINK_PARAM_BYTES);
    fprintf(f, "  \"exchanges\": %u,\n  \"per_cycle_bytes\": {\"usart1_to_board\": %.1f, \"usart1_from_board\": %.1f, "
               "\"usart2_to_board\": %.1f, \"usart2_from_board\": %.1f},\n",
            (unsigned)c->exchanges, (double)c->link_tx_bytes / n, (double)c->link_rx_bytes / n,
            (double)c->can_tx_bytes / n, (double)c->can_rx_bytes / n);
    fprintf(f, "  \"can_frames\": {\"to_board\": %u, \"from_board\": %u},\n  \"host_decoder\": {\"bad_crc\": %u, "
               "\"bad_len\": %u, \"junk_bytes\": %u},\n  \"slcan_errors\": %u, \"can_short\": %u, \"stale_answers\": %u\n}\n",
            (unsigned)c->can_tx, (unsigned)c->can_rx, (unsigned)c->frames.bad_crc, (unsigned)c->frames.bad_len,
            (unsigned)c->frames.junk_bytes, (unsigned)c->slcan_errors, (unsigned)c->can_short,
            (unsigned)c->stale_answers);
    fclose(f);
}

void fwb_close(void)
{
    write_link_json();
    if (g_stats) fclose(g_stats);
    g_stats = NULL;
    if (g_open) pil_serial_stop(&g_link);
    g_open = 0;
}
