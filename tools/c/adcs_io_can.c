/* The cycle's I/O contract (firmware/hal/adcs_io.h) through the SIL's CAN transport: the
 * firmware host process's TCU port (firmware/bsp/host/can_tcu_port.c: link manager
 * firmware/proto/tcu_link.c, codec tcu_proto.c from tcu.dbc) over an in-memory CanBackend, so
 * a test can decode the frames with an independent codec (cantools on tcu.dbc) and feed it
 * frames that codec encoded (tests/py/test_io_contract_can.py).  JSON on stdout.
 *
 *   adcs_io_can --output
 *       Fills an AdcsCycleOutput with the known pattern (bsp/host/adcs_io_pattern.h) and puts
 *       in-range values into the fields the port reads (duties, on-time, wheel voltages,
 *       enables, a non-SAFE mode, valid = 1); after one TCU_Status and TCU_Heartbeat (packed
 *       here, faults 0: the link passes commands only while the unit is healthy) runs
 *       can_tcu_port_output once and prints the record ("output"), the frames ("frames":
 *       id, dlc, flags, data hex) and the link after the cycle.  Then, for every field of
 *       the table in turn, the same from a fresh port with that field perturbed (each float
 *       element x -> x/2, or 1/4 if 0; each integer element x -> x ^ 1): "perturbed" lists
 *       the value, whether the frames changed and the frames, so which fields ride on CAN is
 *       measured, not listed.
 *   adcs_io_can --input FILE.json   ("-" = stdin)
 *       {"valid_before": N (optional), "cycles": [{"t_us": T, "frames": [{"id": I,
 *        "data": "hex", "flags": F (optional)}, ...]}, ...]}
 *       One port for the whole run; each cycle: the frames are queued, an AdcsSensorInput
 *       filled with the pattern (valid = valid_before if given) at t_us goes through
 *       can_tcu_port_input, then a SAFE can_tcu_port_output (as the firmware loop does, so
 *       the link judges its health).  Prints per cycle the record handed to the port
 *       ("before"), the record after can_tcu_port_input ("input") and the link (counters,
 *       freshness, health). */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bsp/host/adcs_io_pattern.h"
#include "bsp/host/can_tcu_port.h"
#include "hal/adcs_io.h"
#include "proto/tcu_proto.h"

#define MEM_MAX_FRAMES 64u
#define MAX_CYCLES     64u
#define T0_US          1000000u /**< [us] time of the --output cycle */

/* ---- an in-memory CanBackend: recv() pops what was queued, send() captures ---- */
typedef struct {
    CanBackend base;
    CanFrame   rx[MEM_MAX_FRAMES];
    size_t     rx_n, rx_pos;
    CanFrame   tx[MEM_MAX_FRAMES];
    size_t     tx_n;
    uint64_t   t_us;
} MemBackend;

static int mem_send(CanBackend *self, const CanFrame *f)
{
    MemBackend *m = (MemBackend *)self;
    if (m->tx_n >= MEM_MAX_FRAMES) {
        self->tx_errors++;
        return CAN_BE_EAGAIN;
    }
    m->tx[m->tx_n++] = *f;
    self->tx_frames++;
    return CAN_BE_OK;
}

static int mem_recv(CanBackend *self, CanFrame *f)
{
    MemBackend *m = (MemBackend *)self;
    if (m->rx_pos >= m->rx_n) {
        return CAN_BE_NONE;
    }
    *f = m->rx[m->rx_pos++];
    self->rx_frames++;
    return CAN_BE_FRAME;
}

static int mem_fd(CanBackend *self)
{
    (void)self;
    return -1;
}

static void mem_set_time(CanBackend *self, uint64_t t_us)
{
    ((MemBackend *)self)->t_us = t_us;
}

static void mem_close(CanBackend *self)
{
    (void)self; /* caller-owned storage */
}

static void mem_init(MemBackend *m)
{
    memset(m, 0, sizeof *m);
    m->base.kind = "mem";
    m->base.send = mem_send;
    m->base.recv = mem_recv;
    m->base.fd = mem_fd;
    m->base.set_time = mem_set_time;
    m->base.close = mem_close;
}

static int mem_queue(MemBackend *m, const CanFrame *f)
{
    if (m->rx_n >= MEM_MAX_FRAMES) {
        return -1;
    }
    m->rx[m->rx_n++] = *f;
    return 0;
}

static void mem_rx_rewind(MemBackend *m)
{
    m->rx_n = 0u;
    m->rx_pos = 0u;
}

/* ---- JSON out ---- */
static void print_elems(const void *p, int n, int esize, int is_float)
{
    const unsigned char *d = p;
    if (n > 1) {
        putchar('[');
    }
    for (int k = 0; k < n; k++) {
        if (k > 0) {
            fputs(", ", stdout);
        }
        if (is_float) {
            float x;
            memcpy(&x, d + 4 * k, 4);
            printf("%.9g", (double)x);
            continue;
        }
        unsigned long long v = 0u;
        if (esize == 1) { uint8_t x; memcpy(&x, d + k, 1); v = x; }
        else if (esize == 2) { uint16_t x; memcpy(&x, d + 2 * k, 2); v = x; }
        else if (esize == 4) { uint32_t x; memcpy(&x, d + 4 * k, 4); v = x; }
        else { uint64_t x; memcpy(&x, d + 8 * k, 8); v = x; }
        printf("%llu", v);
    }
    if (n > 1) {
        putchar(']');
    }
}

static void print_input(const AdcsSensorInput *in)
{
    const char *sep = "";
    putchar('{');
#define PR(name, kind, units, doc) \
    printf("%s\"%s\": ", sep, #name); sep = ", "; \
    print_elems(&in->name, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind, ADCS_IO_ISF_##kind);
    ADCS_SENSOR_INPUT_FIELDS(PR)
#undef PR
    putchar('}');
}

static void print_output(const AdcsCycleOutput *out)
{
    const char *sep = "";
    putchar('{');
#define PR(name, kind, units, doc) \
    printf("%s\"%s\": ", sep, #name); sep = ", "; \
    print_elems(&out->name, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind, ADCS_IO_ISF_##kind);
    ADCS_CYCLE_OUTPUT_FIELDS(PR)
#undef PR
    putchar('}');
}

static void print_frames(const CanFrame *f, size_t n)
{
    putchar('[');
    for (size_t i = 0; i < n; i++) {
        printf("%s{\"id\": %lu, \"dlc\": %u, \"flags\": %u, \"data\": \"", i > 0 ? ", " : "",
               (unsigned long)f[i].id, (unsigned)f[i].dlc, (unsigned)f[i].flags);
        for (unsigned b = 0; b < f[i].dlc && b < CAN_MAX_DLC; b++) {
            printf("%02x", (unsigned)f[i].data[b]);
        }
        fputs("\"}", stdout);
    }
    putchar(']');
}

/* TcuLinkCounters and the telemetry flags, after the cycle. */
#define LINK_COUNTERS(X) \
    X(rx_ok) X(rx_bad_id) X(rx_bad_flags) X(rx_bad_dlc) X(rx_bad_crc) X(rx_bad_range) \
    X(rx_repeated) X(rx_stale) X(tlm_timeouts) X(unit_faults) X(bad_cmd) X(safe_cycles) \
    X(tx_frames)

static void print_link(const CanTcuPort *port)
{
    TcuLinkTelemetry tm;
    tcu_link_telemetry(&port->tcu.s, &port->tcu.p, port->tcu.t_us, &tm);
    fputs("{", stdout);
#define PC(name) printf("\"%s\": %lu, ", #name, (unsigned long)port->tcu.s.cnt.name);
    LINK_COUNTERS(PC)
#undef PC
    printf("\"link_faults\": %u, \"tcu_faults\": %u, \"healthy\": %s, \"current_fresh\": %s, "
           "\"speed_fresh\": %s, \"send_errors\": %lu}",
           (unsigned)tm.link_faults, (unsigned)tm.tcu_faults, tm.healthy ? "true" : "false",
           tm.current_fresh ? "true" : "false", tm.speed_fresh ? "true" : "false",
           (unsigned long)port->tcu.cnt.send_errors);
}

/* ---- --output ---- */

/* The pattern, with in-range values in what the port reads (the rest keeps the pattern). */
static void output_fill(AdcsCycleOutput *out)
{
    static const float duty[3] = {0.123456f, -0.654321f, -1.0f};
    static const float volt[3] = {12.3456f, -0.0004f, -30.0f};
    adcs_io_pattern_output(out, NULL);
    out->mode = (uint8_t)ADCS_MODE_STABILIZE;
    out->valid = 1u;
    out->coil_enable = 1u;
    out->wheel_enable = 1u;
    out->coil_on_time_s = 0.0567f;
    for (int k = 0; k < 3; k++) {
        out->pwm_duty[k] = duty[k];
        out->wheel_voltage[k] = volt[k];
    }
}

/* Each float element x -> x/2 (1/4 if 0), each integer element x -> x ^ 1. */
static void perturb(void *p, int n, int esize, int is_float)
{
    unsigned char *d = p;
    for (int k = 0; k < n; k++) {
        if (is_float) {
            float x;
            memcpy(&x, d + 4 * k, 4);
            x = (x < 0.0f || x > 0.0f) ? 0.5f * x : 0.25f;
            memcpy(d + 4 * k, &x, 4);
        } else if (esize == 1) {
            d[k] ^= 1u;
        } else if (esize == 2) {
            uint16_t x;
            memcpy(&x, d + 2 * k, 2);
            x ^= 1u;
            memcpy(d + 2 * k, &x, 2);
        } else if (esize == 4) {
            uint32_t x;
            memcpy(&x, d + 4 * k, 4);
            x ^= 1u;
            memcpy(d + 4 * k, &x, 4);
        } else {
            uint64_t x;
            memcpy(&x, d + 8 * k, 8);
            x ^= 1u;
            memcpy(d + 8 * k, &x, 8);
        }
    }
}

/* One cycle from a fresh port: a healthy unit's status and heartbeat in, out's frames out. */
static void output_cycle(const AdcsCycleOutput *out, MemBackend *mb, CanTcuPort *port)
{
    CanFrame f;
    TcuStatusMsg sts;
    TcuHeartbeatMsg hb;
    AdcsSensorInput in;
    mem_init(mb);
    can_tcu_port_init(port, &mb->base);
    memset(&sts, 0, sizeof sts);
    sts.state = TCU_STATE_IDLE;
    sts.self_test_pass = true;
    (void)tcu_pack_status(&sts, 0u, &f);
    (void)mem_queue(mb, &f);
    memset(&hb, 0, sizeof hb);
    hb.state = TCU_STATE_IDLE;
    (void)tcu_pack_tcu_heartbeat(&hb, 0u, &f);
    (void)mem_queue(mb, &f);
    adcs_io_pattern_input(&in);
    in.t_us = T0_US;
    can_tcu_port_input(port, &in);
    can_tcu_port_output(port, out);
}

static int frames_equal(const MemBackend *a, const MemBackend *b)
{
    if (a->tx_n != b->tx_n) {
        return 0;
    }
    for (size_t i = 0; i < a->tx_n; i++) {
        const CanFrame *x = &a->tx[i], *y = &b->tx[i];
        if (x->id != y->id || x->dlc != y->dlc || x->flags != y->flags ||
            memcmp(x->data, y->data, sizeof x->data) != 0) {
            return 0;
        }
    }
    return 1;
}

static int run_output(void)
{
    static MemBackend mb, mp;
    CanTcuPort port, pp;
    AdcsCycleOutput out, o;
    output_fill(&out);
    output_cycle(&out, &mb, &port);
    printf("{\"t_us\": %lu,\n \"setup\": ", (unsigned long)T0_US);
    print_frames(mb.rx, mb.rx_n);
    fputs(",\n \"output\": ", stdout);
    print_output(&out);
    fputs(",\n \"frames\": ", stdout);
    print_frames(mb.tx, mb.tx_n);
    fputs(",\n \"link\": ", stdout);
    print_link(&port);
    fputs(",\n \"perturbed\": [", stdout);
    const char *sep = "";
#define PT(name, kind, units, doc) \
    o = out; \
    perturb(&o.name, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind, ADCS_IO_ISF_##kind); \
    output_cycle(&o, &mp, &pp); \
    printf("%s\n  {\"field\": \"%s\", \"value\": ", sep, #name); sep = ","; \
    print_elems(&o.name, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind, ADCS_IO_ISF_##kind); \
    printf(", \"changed\": %s, \"frames\": ", frames_equal(&mb, &mp) ? "false" : "true"); \
    print_frames(mp.tx, mp.tx_n); \
    putchar('}');
    ADCS_CYCLE_OUTPUT_FIELDS(PT)
#undef PT
    fputs("]}\n", stdout);
    return 0;
}

/* ---- --input: a small JSON reader for the one schema above ---- */
typedef struct {
    const char *p;
    const char *err;
} Json;

typedef struct {
    uint64_t t_us;
    CanFrame frames[MEM_MAX_FRAMES];
    size_t   n;
} InCycle;

static void ws(Json *j)
{
    while (isspace((unsigned char)*j->p)) {
        j->p++;
    }
}

static int eat(Json *j, char c)
{
    ws(j);
    if (*j->p != c) {
        return 0;
    }
    j->p++;
    return 1;
}

static int fail(Json *j, const char *what)
{
    if (j->err == NULL) {
        j->err = what;
    }
    return -1;
}

static int str(Json *j, char *buf, size_t len)
{
    size_t n = 0u;
    if (!eat(j, '"')) {
        return fail(j, "string expected");
    }
    while (*j->p != '"') {
        if (*j->p == '\0') {
            return fail(j, "unterminated string");
        }
        if (*j->p == '\\' && j->p[1] != '\0') {
            j->p++;
        }
        if (n + 1u >= len) {
            return fail(j, "string too long");
        }
        buf[n++] = *j->p++;
    }
    j->p++;
    buf[n] = '\0';
    return 0;
}

static int uint_val(Json *j, uint64_t *v)
{
    ws(j);
    if (!isdigit((unsigned char)*j->p)) {
        return fail(j, "unsigned integer expected");
    }
    char *end;
    unsigned long long x = strtoull(j->p, &end, 10);
    if (*end == '.' || *end == 'e' || *end == 'E') {
        return fail(j, "unsigned integer expected");
    }
    j->p = end;
    *v = (uint64_t)x;
    return 0;
}

static int skip(Json *j)
{
    char tmp[256];
    ws(j);
    if (*j->p == '"') {
        return str(j, tmp, sizeof tmp);
    }
    if (*j->p == '{' || *j->p == '[') {
        char close = *j->p == '{' ? '}' : ']';
        j->p++;
        if (eat(j, close)) {
            return 0;
        }
        do {
            if (close == '}' && (str(j, tmp, sizeof tmp) < 0 || !eat(j, ':'))) {
                return fail(j, "object member expected");
            }
            if (skip(j) < 0) {
                return -1;
            }
        } while (eat(j, ','));
        return eat(j, close) ? 0 : fail(j, "unclosed object or array");
    }
    const char *s = j->p;
    while (*j->p != '\0' && strchr(",]} \t\r\n", *j->p) == NULL) {
        j->p++;
    }
    return j->p > s ? 0 : fail(j, "value expected");
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

static int frame(Json *j, CanFrame *f)
{
    char key[32], hex[2 * CAN_MAX_DLC + 2];
    uint64_t v;
    int have_id = 0, have_data = 0;
    memset(f, 0, sizeof *f);
    if (!eat(j, '{')) {
        return fail(j, "frame object expected");
    }
    if (eat(j, '}')) {
        return fail(j, "frame needs id and data");
    }
    do {
        if (str(j, key, sizeof key) < 0 || !eat(j, ':')) {
            return fail(j, "frame member expected");
        }
        if (strcmp(key, "id") == 0) {
            if (uint_val(j, &v) < 0) return -1;
            f->id = (uint32_t)v;
            have_id = 1;
        } else if (strcmp(key, "flags") == 0) {
            if (uint_val(j, &v) < 0) return -1;
            f->flags = (uint8_t)v;
        } else if (strcmp(key, "data") == 0) {
            if (str(j, hex, sizeof hex) < 0) return -1;
            size_t n = strlen(hex);
            if (n % 2u != 0u) {
                return fail(j, "data: even number of hex digits expected");
            }
            for (size_t b = 0; b < n / 2u; b++) {
                int hi = hexval(hex[2u * b]), lo = hexval(hex[2u * b + 1u]);
                if (hi < 0 || lo < 0) {
                    return fail(j, "data: hex digits expected");
                }
                f->data[b] = (uint8_t)(hi * 16 + lo);
            }
            f->dlc = (uint8_t)(n / 2u);
            have_data = 1;
        } else if (skip(j) < 0) {
            return -1;
        }
    } while (eat(j, ','));
    if (!eat(j, '}')) {
        return fail(j, "unclosed frame object");
    }
    return have_id && have_data ? 0 : fail(j, "frame needs id and data");
}

static int cycle(Json *j, InCycle *c)
{
    char key[32];
    memset(c, 0, sizeof *c);
    if (!eat(j, '{')) {
        return fail(j, "cycle object expected");
    }
    if (eat(j, '}')) {
        return 0;
    }
    do {
        if (str(j, key, sizeof key) < 0 || !eat(j, ':')) {
            return fail(j, "cycle member expected");
        }
        if (strcmp(key, "t_us") == 0) {
            if (uint_val(j, &c->t_us) < 0) return -1;
        } else if (strcmp(key, "frames") == 0) {
            if (!eat(j, '[')) return fail(j, "frames: array expected");
            if (!eat(j, ']')) {
                do {
                    if (c->n >= MEM_MAX_FRAMES) return fail(j, "too many frames in a cycle");
                    if (frame(j, &c->frames[c->n++]) < 0) return -1;
                } while (eat(j, ','));
                if (!eat(j, ']')) return fail(j, "unclosed frames array");
            }
        } else if (skip(j) < 0) {
            return -1;
        }
    } while (eat(j, ','));
    return eat(j, '}') ? 0 : fail(j, "unclosed cycle object");
}

static int parse_input(Json *j, InCycle *cycles, size_t *n, int *have_valid, uint64_t *valid)
{
    char key[32];
    *n = 0u;
    *have_valid = 0;
    if (!eat(j, '{')) {
        return fail(j, "top-level object expected");
    }
    if (eat(j, '}')) {
        return 0;
    }
    do {
        if (str(j, key, sizeof key) < 0 || !eat(j, ':')) {
            return fail(j, "member expected");
        }
        if (strcmp(key, "valid_before") == 0) {
            if (uint_val(j, valid) < 0) return -1;
            *have_valid = 1;
        } else if (strcmp(key, "cycles") == 0) {
            if (!eat(j, '[')) return fail(j, "cycles: array expected");
            if (!eat(j, ']')) {
                do {
                    if (*n >= MAX_CYCLES) return fail(j, "too many cycles");
                    if (cycle(j, &cycles[(*n)++]) < 0) return -1;
                } while (eat(j, ','));
                if (!eat(j, ']')) return fail(j, "unclosed cycles array");
            }
        } else if (skip(j) < 0) {
            return -1;
        }
    } while (eat(j, ','));
    if (!eat(j, '}')) {
        return fail(j, "unclosed top-level object");
    }
    ws(j);
    return *j->p == '\0' ? 0 : fail(j, "trailing characters");
}

static char *read_all(const char *path)
{
    FILE *f = strcmp(path, "-") == 0 ? stdin : fopen(path, "rb");
    if (f == NULL) {
        perror(path);
        return NULL;
    }
    size_t cap = 4096u, n = 0u;
    char *buf = malloc(cap);
    while (buf != NULL) {
        if (n + 1u >= cap) {
            char *nb = realloc(buf, cap *= 2u);
            if (nb == NULL) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = nb;
        }
        size_t got = fread(buf + n, 1, cap - n - 1u, f);
        n += got;
        if (got == 0u) {
            buf[n] = '\0';
            break;
        }
    }
    if (f != stdin) {
        fclose(f);
    }
    if (buf == NULL) {
        fprintf(stderr, "%s: out of memory\n", path);
    }
    return buf;
}

static int run_input(const char *path)
{
    static InCycle cycles[MAX_CYCLES];
    static MemBackend mb;
    size_t n;
    int have_valid;
    uint64_t valid = 0u;
    char *text = read_all(path);
    if (text == NULL) {
        return 1;
    }
    Json j = {text, NULL};
    if (parse_input(&j, cycles, &n, &have_valid, &valid) < 0) {
        fprintf(stderr, "%s: %s at offset %ld\n", path, j.err, (long)(j.p - text));
        free(text);
        return 2;
    }
    free(text);
    CanTcuPort port;
    AdcsSensorInput before, in;
    AdcsCycleOutput safe;
    memset(&safe, 0, sizeof safe); /* mode SAFE, valid 0: the all-off command */
    adcs_io_pattern_input(&before);
    if (have_valid) {
        before.valid = (uint32_t)valid;
    }
    mem_init(&mb);
    can_tcu_port_init(&port, &mb.base);
    fputs("{\"cycles\": [", stdout);
    for (size_t c = 0; c < n; c++) {
        mem_rx_rewind(&mb);
        for (size_t i = 0; i < cycles[c].n; i++) {
            (void)mem_queue(&mb, &cycles[c].frames[i]);
        }
        in = before;
        in.t_us = cycles[c].t_us;
        printf("%s\n  {\"t_us\": %llu, \"before\": ", c > 0 ? "," : "",
               (unsigned long long)cycles[c].t_us);
        print_input(&in);
        can_tcu_port_input(&port, &in);
        mb.tx_n = 0u;
        can_tcu_port_output(&port, &safe);
        fputs(", \"input\": ", stdout);
        print_input(&in);
        fputs(", \"link\": ", stdout);
        print_link(&port);
        putchar('}');
    }
    fputs("]}\n", stdout);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--output") == 0) {
        return run_output();
    }
    if (argc == 3 && strcmp(argv[1], "--input") == 0) {
        return run_input(argv[2]);
    }
    fprintf(stderr, "usage: adcs_io_can --output | --input FILE.json (- = stdin)\n");
    return 2;
}
