/* Sim-time LCM log and CSV writers; see sil_record.h. */
#include "sil/sil_record.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "sil/sil_fmt.h"
#include "sil/sil_helper.h"

#define SIL_REC_BUF (1u << 20)
#define SIL_DEG_PER_RAD 57.295779513082320876798

static int open_buffered(FILE **f, char **buf, const char *path)
{
    *f = fopen(path, "wb");
    if (!*f) return -1;
    *buf = malloc(SIL_REC_BUF); /* once per run */
    if (*buf) setvbuf(*f, *buf, _IOFBF, SIL_REC_BUF);
    return 0;
}

static int close_buffered(FILE **f, char **buf, int failed)
{
    int rc = failed ? -1 : 0;
    if (*f) {
        if (fflush(*f) != 0) rc = -1;
        if (fclose(*f) != 0) rc = -1;
    }
    *f = NULL;
    free(*buf);
    *buf = NULL;
    return rc;
}

static void be32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v >> 24);
    p[1] = (uint8_t)(v >> 16);
    p[2] = (uint8_t)(v >> 8);
    p[3] = (uint8_t)v;
}

static void be64(uint8_t *p, uint64_t v)
{
    be32(p, (uint32_t)(v >> 32));
    be32(p + 4, (uint32_t)v);
}

int sil_log_open(SilLog *lg, const char *path)
{
    memset(lg, 0, sizeof *lg);
    return open_buffered(&lg->f, &lg->buf, path);
}

/* The writer offload (end of this file): while it is active the two writers hand their
 * calls to it. */
#define OFF_MAX_DATA 65536 /* [bytes] largest log event handed to the writer */
static int  offload_active(void);
static void offload_log(const char *channel, size_t clen, int64_t t_us, const void *data,
                        int len);
static void offload_csv(const adcs_truth_t *t, const adcs_cycle_output_t *o,
                        const double i_on_A[3]);

/* LCM log event: magic, event number, timestamp [us], channel length, data length (all
 * big-endian), channel (no NUL), data with its run_id bytes as zeros (sil_record.h).  The
 * writer offload calls this again in its process: the one place a log event is written. */
void sil_log_write(SilLog *lg, int64_t t_us, const char *channel, const void *data, int len)
{
    static const uint8_t zero_id[SIL_RUN_ID_SIZE];
    const uint8_t *d = data;
    uint8_t hdr[28];
    size_t clen = strlen(channel);
    if (!lg->f || len < 0) return;
    if (len < SIL_RUN_ID_OFFSET + SIL_RUN_ID_SIZE) {
        lg->failed = 1; /* not one of the run's messages (each carries a run_id) */
        return;
    }
    if (offload_active()) {
        if (clen > SIL_MSG_CHANNEL_MAX || len > OFF_MAX_DATA) {
            lg->failed = 1; /* cannot be handed over: reported as a write error */
            return;
        }
        offload_log(channel, clen, t_us, data, len);
        return;
    }
    be32(hdr, 0xEDA1DA01u);
    be64(hdr + 4, (uint64_t)lg->eventnum++);
    be64(hdr + 12, (uint64_t)t_us);
    be32(hdr + 20, (uint32_t)clen);
    be32(hdr + 24, (uint32_t)len);
    if (fwrite(hdr, 1, sizeof hdr, lg->f) != sizeof hdr ||
        fwrite(channel, 1, clen, lg->f) != clen)
        lg->failed = 1;
    const size_t tail = (size_t)len - (SIL_RUN_ID_OFFSET + SIL_RUN_ID_SIZE);
    if (fwrite(d, 1, SIL_RUN_ID_OFFSET, lg->f) != SIL_RUN_ID_OFFSET ||
        fwrite(zero_id, 1, SIL_RUN_ID_SIZE, lg->f) != SIL_RUN_ID_SIZE ||
        fwrite(d + SIL_RUN_ID_OFFSET + SIL_RUN_ID_SIZE, 1, tail, lg->f) != tail)
        lg->failed = 1;
}

int sil_log_close(SilLog *lg) { return close_buffered(&lg->f, &lg->buf, lg->failed); }

static const char k_header[] =
    "t_s,seq,u_rad,alpha_rad,beta_rad,gamma_rad,"
    "omega_BO_x_rad_s,omega_BO_y_rad_s,omega_BO_z_rad_s,"
    "omega_BN_x_rad_s,omega_BN_y_rad_s,omega_BN_z_rad_s,"
    "q_BO_w,q_BO_x,q_BO_y,q_BO_z,att_err_deg,rate_BO_deg_s,"
    "h_wheel_x_Nms,h_wheel_y_Nms,h_wheel_z_Nms,"
    "wheel_speed_x_rad_s,wheel_speed_y_rad_s,wheel_speed_z_rad_s,"
    "wheel_voltage_x_V,wheel_voltage_y_V,wheel_voltage_z_V,"
    "b_x_T,b_y_T,b_z_T,dipole_x_Am2,dipole_y_Am2,dipole_z_Am2,"
    "coil_current_x_A,coil_current_y_A,coil_current_z_A,"
    "torque_mag_x_Nm,torque_mag_y_Nm,torque_mag_z_Nm,"
    "h_total_x_Nms,h_total_y_Nms,h_total_z_Nms,energy_J,eclipse,"
    "fw_mode,fw_valid,fw_att_valid,fw_faults,"
    "fw_dipole_x_Am2,fw_dipole_y_Am2,fw_dipole_z_Am2,fw_pwm_x,fw_pwm_y,fw_pwm_z,"
    "fw_wheel_voltage_x_V,fw_wheel_voltage_y_V,fw_wheel_voltage_z_V,"
    "fw_q_BO_w,fw_q_BO_x,fw_q_BO_y,fw_q_BO_z,"
    "fw_omega_BO_x_rad_s,fw_omega_BO_y_rad_s,fw_omega_BO_z_rad_s,"
    "coil_current_on_x_A,coil_current_on_y_A,coil_current_on_z_A\n";

const char *sil_csv_header(void) { return k_header; }

int sil_csv_open(SilCsv *c, const char *path)
{
    memset(c, 0, sizeof *c);
    if (open_buffered(&c->f, &c->buf, path) != 0) return -1;
    if (fputs(k_header, c->f) < 0) c->failed = 1;
    return 0;
}

/* One row is built in a line buffer with sil_fmt (printf's exact decimal expansion was a
 * tenth of a single-process run) and written with one fwrite. */
typedef struct {
    char b[4096];
    int  n;
} Line;

static void put_g(Line *l, double v, int sig)
{
    l->b[l->n++] = ',';
    l->n += sil_fmt_g(l->b + l->n, v, sig);
}
static void put_i(Line *l, long v)
{
    l->b[l->n++] = ',';
    l->n += sil_fmt_int(l->b + l->n, v);
}
static void put3(Line *l, const double *v)
{
    for (int i = 0; i < 3; i++) put_g(l, v[i], 9);
}
static void put3f(Line *l, const float *v)
{
    for (int i = 0; i < 3; i++) put_g(l, (double)v[i], 7);
}

void sil_csv_row(SilCsv *c, const adcs_truth_t *t, const adcs_cycle_output_t *o,
                 const double i_on_A[3])
{
    static Line l;
    if (!c->f) return;
    if (offload_active()) {
        offload_csv(t, o, i_on_A);
        return;
    }
    double qw = fabs(t->q_BO[0]) > 1.0 ? 1.0 : fabs(t->q_BO[0]);
    double att_err_deg = 2.0 * acos(qw) * SIL_DEG_PER_RAD;
    double rate = sqrt(t->omega_BO_B[0] * t->omega_BO_B[0] + t->omega_BO_B[1] * t->omega_BO_B[1] +
                       t->omega_BO_B[2] * t->omega_BO_B[2]) * SIL_DEG_PER_RAD;
    l.n = sil_fmt_us_as_s(l.b, t->t_us);
    put_i(&l, (long)t->seq);
    put_g(&l, t->u_rad, 9);
    put3(&l, t->euler_yzx);
    put3(&l, t->omega_BO_B);
    put3(&l, t->omega_BN_B);
    for (int i = 0; i < 4; i++) put_g(&l, t->q_BO[i], 9);
    put_g(&l, att_err_deg, 9);
    put_g(&l, rate, 9);
    put3(&l, t->h_wheel_B);
    put3(&l, t->wheel_speed);
    put3(&l, t->wheel_voltage);
    put3(&l, t->b_B);
    put3(&l, t->dipole_B);
    put3(&l, t->coil_current);
    put3(&l, t->torque_mag_B);
    put3(&l, t->h_total_N);
    put_g(&l, t->energy_J, 12);
    put_i(&l, (long)t->eclipse);
    put_i(&l, (long)o->mode);
    put_i(&l, (long)o->valid);
    put_i(&l, (long)o->att_valid);
    put_i(&l, (long)o->faults);
    put3f(&l, o->dipole_B);
    put3f(&l, o->pwm_duty);
    put3f(&l, o->wheel_voltage);
    for (int i = 0; i < 4; i++) put_g(&l, (double)o->q_BO_est[i], 7);
    put3f(&l, o->omega_BO_est);
    put3(&l, i_on_A);
    l.b[l.n++] = '\n';
    if (fwrite(l.b, 1, (size_t)l.n, c->f) != (size_t)l.n) c->failed = 1;
}

int sil_csv_close(SilCsv *c) { return close_buffered(&c->f, &c->buf, c->failed); }

/* ------------------------------------------------------------------ offload to a helper
 * A byte ring in memory shared with the forked writer (sil_helper.h), one producer (the run
 * loop) and one consumer (the writer).  head and tail count bytes ever read / written; each
 * is written by one side only.  Records: OffHdr, then the payload (log: channel without NUL,
 * then data; CSV: the row's inputs). */
#define OFF_RING (8u << 20)

typedef struct {
    SilSharedWord head, tail, done, result; /* result: 1 + 2 (log failed) + 4 (CSV failed) */
    uint8_t       ring[OFF_RING];
} OffShared;

typedef struct {
    uint32_t type, len; /* payload bytes */
    int64_t  t_us;
    uint32_t clen, pad;
} OffHdr;

enum { OFF_LOG = 1, OFF_CSV = 2 };

typedef struct {
    adcs_truth_t        t;
    adcs_cycle_output_t o;
    double              i_on_A[3];
} OffCsv;

static struct {
    OffShared *sh;
    SilLog    *log;
    SilCsv    *csv;
    pid_t      pid;
    int        active;
} g_off;

static int offload_active(void) { return g_off.active; }

static void ring_copy_in(OffShared *sh, int64_t pos, const void *src, size_t n)
{
    size_t at = (size_t)(pos % OFF_RING), first = n < OFF_RING - at ? n : OFF_RING - at;
    memcpy(sh->ring + at, src, first);
    memcpy(sh->ring, (const uint8_t *)src + first, n - first);
}

static void ring_copy_out(const OffShared *sh, int64_t pos, void *dst, size_t n)
{
    size_t at = (size_t)(pos % OFF_RING), first = n < OFF_RING - at ? n : OFF_RING - at;
    memcpy(dst, sh->ring + at, first);
    memcpy((uint8_t *)dst + first, sh->ring, n - first);
}

/* Blocks while the ring is full (the writer is behind): nothing is dropped. */
static void offload_put(const OffHdr *h, const void *a, size_t na, const void *b, size_t nb)
{
    OffShared *sh = g_off.sh;
    const int64_t need = (int64_t)(sizeof *h + na + nb);
    int64_t tail = sh->tail.v; /* only we write it */
    while (tail + need - sil_word_get(&sh->head) > (int64_t)OFF_RING) {
        if (sil_helper_gone(g_off.pid)) { /* the writer died: say so */
            g_off.active = 0;
            g_off.pid = -1;
            g_off.log->failed = g_off.csv->failed = 1;
            return;
        }
        sil_pause_us(50);
    }
    ring_copy_in(sh, tail, h, sizeof *h);
    ring_copy_in(sh, tail + (int64_t)sizeof *h, a, na);
    if (nb) ring_copy_in(sh, tail + (int64_t)(sizeof *h + na), b, nb);
    sil_word_set(&sh->tail, tail + need);
}

static void offload_log(const char *channel, size_t clen, int64_t t_us, const void *data,
                        int len)
{
    OffHdr h = {OFF_LOG, (uint32_t)(clen + (size_t)len), t_us, (uint32_t)clen, 0};
    offload_put(&h, channel, clen, data, (size_t)len);
}

static void offload_csv(const adcs_truth_t *t, const adcs_cycle_output_t *o,
                        const double i_on_A[3])
{
    static OffCsv r; /* static: no padding garbage differs between runs */
    OffHdr h = {OFF_CSV, (uint32_t)sizeof r, 0, 0, 0};
    r.t = *t;
    r.o = *o;
    memcpy(r.i_on_A, i_on_A, sizeof r.i_on_A);
    offload_put(&h, &r, sizeof r, NULL, 0);
}

/* The writer: the real sil_log_write / sil_csv_row on its copies of the two writers (the
 * same code and order as writing directly, so the same bytes). */
static int writer_main(void *shared, pid_t parent)
{
    OffShared *sh = shared;
    static uint8_t payload[sizeof(OffCsv) + SIL_MSG_CHANNEL_MAX + OFF_MAX_DATA];
    static char channel[SIL_MSG_CHANNEL_MAX + 1];
    int64_t head = 0;
    g_off.active = 0; /* from here on the writers write */
    for (;;) {
        int64_t tail = sil_word_get(&sh->tail);
        if (head == tail) {
            /* Done, or the run loop's process died (then what it handed over is kept). */
            if (sil_word_get(&sh->done) || getppid() != parent) {
                if (head == sil_word_get(&sh->tail)) break;
                continue;
            }
            sil_pause_us(200);
            continue;
        }
        OffHdr h;
        ring_copy_out(sh, head, &h, sizeof h);
        if (h.len <= sizeof payload) ring_copy_out(sh, head + (int64_t)sizeof h, payload, h.len);
        if (h.type == OFF_LOG && h.len <= sizeof payload && h.clen <= SIL_MSG_CHANNEL_MAX) {
            memcpy(channel, payload, h.clen);
            channel[h.clen] = '\0';
            sil_log_write(g_off.log, h.t_us, channel, payload + h.clen, (int)(h.len - h.clen));
        } else if (h.type == OFF_CSV && h.len == sizeof(OffCsv)) {
            const OffCsv *r = (const OffCsv *)(const void *)payload;
            sil_csv_row(g_off.csv, &r->t, &r->o, r->i_on_A);
        }
        head += (int64_t)(sizeof h + h.len);
        sil_word_set(&sh->head, head);
    }
    int lf = g_off.log->f ? sil_log_close(g_off.log) : 0;
    int cf = g_off.csv->f ? sil_csv_close(g_off.csv) : 0;
    sil_word_set(&sh->result, 1 + (lf ? 2 : 0) + (cf ? 4 : 0));
    return 0;
}

int sil_record_offload_start(SilLog *lg, SilCsv *c, char *err, size_t errlen)
{
    if (g_off.active) {
        snprintf(err, errlen, "record writer: already running");
        return -1;
    }
    OffShared *sh = sil_helper_map(sizeof(OffShared), "record writer", err, errlen);
    if (!sh) return -1;
    memset(&g_off, 0, sizeof g_off);
    g_off.log = lg;
    g_off.csv = c;
    /* Everything written so far (the CSV header) goes out before the writer owns the files
     * (sil_helper_fork flushes every stream); afterwards this process never touches their
     * buffers. */
    if (sil_helper_fork(sh, sizeof(OffShared), SIL_HELPER_OUTLIVES_PARENT, writer_main,
                        &g_off.pid, "record writer", err, errlen) != 0)
        return -1;
    g_off.sh = sh;
    g_off.active = 1;
    return 0;
}

int sil_record_offload_finish(void)
{
    if (!g_off.sh) return 0;
    g_off.active = 0;
    OffShared *sh = g_off.sh;
    sil_word_set(&sh->done, 1);
    int ok = g_off.pid > 0 && sil_helper_wait(g_off.pid);
    int64_t result = sil_word_get(&sh->result);
    ok = ok && result != 0;
    if (!ok || (result & 2)) g_off.log->failed = 1;
    if (!ok || (result & 4)) g_off.csv->failed = 1;
    /* The writer flushed and closed the files; our FILEs hold nothing unwritten and are
     * closed by sil_*_close as usual (closing only this process's descriptors). */
    sil_helper_unmap(sh, sizeof(OffShared));
    g_off.sh = NULL;
    return ok && !(result & 6) ? 0 : -1;
}
