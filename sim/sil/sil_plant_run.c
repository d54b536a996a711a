/* The plant's lockstep run loop; see sil_plant_run.h. */
#include "sil/sil_plant_run.h"

#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "adcs_can_frame_t.h"
#include "adcs_event_t.h"
#include "adcs_telemetry_t.h"
#include "hal/adcs_io.h"
#include "sil/sil_cycle.h"
#include "sil/sil_proto.h"
#include "sil/sil_record.h"
#include "bsp/host/lcm_queue.h"

/* The exchange / plant wall-time split is measured on every SIL_TIMING_EVERY-th cycle and
 * scaled: four clock reads per cycle were 3 % of a single-process run.  Cycle 0 (which in a
 * two-process run includes the firmware process start-up) is never one of them. */
#define SIL_TIMING_EVERY 8

/* SIGINT/SIGTERM are blocked while the cycles run and looked for (sigpending) at every
 * SIL_SIGNAL_EVERY-th cycle boundary: a signal never interrupts a lockstep wait or a write
 * (the run stops between two whole cycles, its outputs complete), and the look costs one
 * system call per SIL_SIGNAL_EVERY cycles.  The handler of the caller runs once the run has
 * finished and the mask is restored. */
#define SIL_SIGNAL_EVERY 64

static int pending_stop_signal(void)
{
    sigset_t p;
    if (sigpending(&p) != 0) return 0;
    if (sigismember(&p, SIGINT) == 1) return SIGINT;
    if (sigismember(&p, SIGTERM) == 1) return SIGTERM;
    return 0;
}

/* The channels of SilRunStats' rejection counts, by SIL_REJ_* index. */
static const char *const rej_ch[4] = SIL_REJ_CHANNELS;

typedef struct {
    SilLog  *log;
    int64_t *t_us;
    int64_t  run_id;
    SilRunStats *st;
    const int *exchange; /* this cycle's exchange is recorded (--sim-log-every) */
} RecordCtx;

/* The run identifier of a message on a recorded channel: 0 and *id, or -1 (undecodable). */
static int record_run_id(int ch, const lcm_recv_buf_t *rbuf, int64_t *id)
{
    const int n = (int)rbuf->data_size;
    if (ch == SIL_REJ_EVENT) {
        adcs_event_t m;
        if (adcs_event_t_decode(rbuf->data, 0, n, &m) < 0) return -1;
        *id = m.run_id;
        adcs_event_t_decode_cleanup(&m);
    } else if (ch == SIL_REJ_TLM) {
        adcs_telemetry_t m;
        if (adcs_telemetry_t_decode(rbuf->data, 0, n, &m) < 0) return -1;
        *id = m.run_id;
    } else {
        adcs_can_frame_t m;
        if (adcs_can_frame_t_decode(rbuf->data, 0, n, &m) < 0) return -1;
        *id = m.run_id;
    }
    return 0;
}

/* Firmware events, telemetry and CAN frames: into the sim-time log, stamped with the
 * simulated time of the cycle they belong to (CAN frames only in a recorded exchange).
 * Only this run's: a message that does not decode, or carries another run identifier, is
 * counted and left out. */
static void on_record(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    RecordCtx *rc = user;
    const int ch = !strcmp(channel, SIL_CH_EVENT) ? SIL_REJ_EVENT
                 : !strcmp(channel, SIL_CH_TLM)   ? SIL_REJ_TLM
                                                  : SIL_REJ_CAN;
    int64_t id = 0;
    if (record_run_id(ch, rbuf, &id) != 0) {
        rc->st->undecodable[ch]++;
        return;
    }
    if (id != rc->run_id) {
        rc->st->foreign[ch]++;
        return;
    }
    if (!*rc->exchange && ch == SIL_REJ_CAN) return;
    sil_log_write(rc->log, *rc->t_us, channel, rbuf->data, (int)rbuf->data_size);
}

/* Firmware frames on the CAN channel: the lockstep waits for as many as the answer says. */
static void on_can(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    SilLockstep *ls = user;
    adcs_can_frame_t f;
    (void)channel;
    if (adcs_can_frame_t_decode(rbuf->data, 0, (int)rbuf->data_size, &f) < 0) return;
    if (f.run_id != ls->p.run_id) return; /* counted by on_record */
    if (f.sender == ADCS_CAN_FRAME_T_SENDER_ADCS) sil_lockstep_note_frame(ls, ls->want_seq);
}

/* One "key": value line; a value that is not finite is written as null (JSON has no NaN). */
static void json_num(FILE *f, const char *key, const char *fmt, double v)
{
    fprintf(f, "  \"%s\": ", key);
    if (isfinite(v)) fprintf(f, fmt, v);
    else fputs("null", f);
    fputs(",\n", f);
}

static int write_stats(const char *dir, const SilRunOptions *o, const SilRunParams *run,
                       const SilRunStats *st, int64_t run_id, int status, const char *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/run_stats.json", dir);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f,
            "{\n  \"scenario\": \"%s\",\n  \"backend\": \"%s\",\n  \"transport\": \"%s\",\n"
            "  \"seed\": %llu,\n  \"status\": %d,\n  \"error\": \"",
            o->scenario ? o->scenario : "", silp_name(), o->transport ? o->transport : "",
            (unsigned long long)run->seed, status);
    for (const char *p = err; p && *p; p++) {
        if (*p == '"' || *p == '\\') fputc('\\', f);
        fputc(*p >= 0x20 ? *p : ' ', f);
    }
    fputs("\",\n", f);
    json_num(f, "fw_period_s", "%.9g", run->fw_period_s);
    json_num(f, "plant_dt_s", "%.9g", run->plant_dt_s);
    json_num(f, "duration_s", "%.9g", run->duration_s);
    json_num(f, "detumble_threshold_rad_s", "%.9g", run->detumble_threshold_rad_s);
    json_num(f, "sim_time_s", "%.6f", st->sim_time_s);
    json_num(f, "wall_time_s", "%.6f", st->wall_time_s);
    json_num(f, "real_time_factor", "%.3f", st->real_time_factor);
    fprintf(f,
            "  \"cycles\": %llu,\n  \"plant_steps\": %llu,\n  \"republish\": %llu,\n"
            "  \"duplicate_answers\": %llu,\n",
            (unsigned long long)st->cycles, (unsigned long long)st->plant_steps,
            (unsigned long long)st->republish, (unsigned long long)st->duplicate);
    json_num(f, "wall_exchange_s", "%.6f", st->wall_exchange_s);
    json_num(f, "wall_plant_s", "%.6f", st->wall_plant_s);
    json_num(f, "wall_sensors_s", "%.6f", st->wall_sensors_s);
    if (o->fw_wall_s) json_num(f, "wall_fw_s", "%.6f", *o->fw_wall_s);
    fprintf(f, "  \"run_id\": %lld,\n  \"rejected_foreign\": {", (long long)run_id);
    for (int i = 0; i < 4; i++)
        fprintf(f, "%s\"%s\": %llu", i ? ", " : "", rej_ch[i],
                (unsigned long long)st->foreign[i]);
    fprintf(f, "},\n  \"rejected_undecodable\": {");
    for (int i = 0; i < 4; i++)
        fprintf(f, "%s\"%s\": %llu", i ? ", " : "", rej_ch[i],
                (unsigned long long)st->undecodable[i]);
    fprintf(f, "},\n  \"rejected_by_firmware\": %d,\n", (int)st->fw_rejected);
    json_num(f, "max_abs_pwm", "%.9g", st->max_abs_pwm);
    json_num(f, "max_abs_voltage_V", "%.9g", st->max_abs_voltage_V);
    /* Written only when a scenario turns SRP or drag on (the default stats keep their keys). */
    int env_on = 0;
    double max_srp = 0.0, max_aero = 0.0, min_lit = 1.0;
    silp_env_stats(&env_on, &max_srp, &max_aero, &min_lit);
    if (env_on & 1) {
        json_num(f, "max_abs_torque_srp_Nm", "%.6g", max_srp);
        json_num(f, "min_lit_fraction", "%.6g", min_lit);
    }
    if (env_on & 2) json_num(f, "max_abs_torque_aero_Nm", "%.6g", max_aero);
    char stand[1024];
    if (silp_stand_json(stand, sizeof stand)) fprintf(f, "  \"stand\": {%s},\n", stand);
    fprintf(f, "  \"n_mode_transitions\": %d,\n  \"mode_transitions\": [", st->n_mode_transitions);
    for (int i = 0; i < st->n_mode_transitions && i < SIL_MAX_TRANSITIONS; i++)
        fprintf(f, "%s\n    {\"t_s\": %.3f, \"from\": %d, \"to\": %d}", i ? "," : "",
                st->mode_tr[i].t_s, st->mode_tr[i].from, st->mode_tr[i].to);
    fprintf(f, "%s]\n}\n", st->n_mode_transitions ? "\n  " : "");
    return fclose(f) == 0 ? 0 : -1;
}

/* sil.csv and (with opt->sim_log) sil_sim.lcmlog in opt->out_dir; none without it. */
static int open_outputs(const SilRunOptions *opt, SilCsv *csv, SilLog *log, char *err, size_t errlen)
{
    char path[4096];
    if (!opt->out_dir) return SIL_EXIT_OK;
    snprintf(path, sizeof path, "%s/sil.csv", opt->out_dir);
    if (sil_csv_open(csv, path) != 0) {
        snprintf(err, errlen, "cannot write %s", path);
        return SIL_EXIT_IO;
    }
    if (opt->sim_log) {
        snprintf(path, sizeof path, "%s/sil_sim.lcmlog", opt->out_dir);
        if (sil_log_open(log, path) != 0) {
            sil_csv_close(csv);
            snprintf(err, errlen, "cannot write %s", path);
            return SIL_EXIT_IO;
        }
    }
    return SIL_EXIT_OK;
}

/* Cycle k's sensor sample, stamped with its exact time. */
static void make_sample(const SilRunOptions *opt, long k, int64_t period_us, const SilCoilMean *coil,
                        adcs_sensor_sample_t *s)
{
    silp_sample(s);
    /* TCU telemetry as the firmware expects it: the mean coil current over the previous
     * cycle's on-time (0 when the coils stayed off).  Stands in for the TCU model of the
     * CAN path until that one reports it in frames. */
    for (int j = 0; j < 3; j++) s->coil_current[j] = (float)sil_coil_mean_A(coil, j);
    s->seq = (int32_t)k;
    s->flags = 0;
    s->t_us = k * period_us; /* exact: the firmware's clock has no float drift */
    /* The TCU's telemetry starts with cycle 1: frames are never re-sent, and at cycle 0
     * a firmware process started alongside the plant may not be listening yet (its
     * sample is re-published until answered; the frames would be lost or not, by the
     * race, and the two-process run would no longer match the single-process one). */
    if (opt->can) silp_can_cycle(1e-6 * (double)s->t_us, k > 0);
    if (opt->truth_att) { /* controller-only run: the estimator is bypassed */
        adcs_truth_t tr;
        silp_truth(&tr);
        for (int j = 0; j < 4; j++) s->att_q_BO[j] = (float)tr.q_BO[j];
        s->valid |= (int32_t)ADCS_IN_ATT_EXT;
    }
}

/* The run's largest commands and its mode transitions, over every cycle. */
static void note_output(SilRunStats *st, long k, int64_t t_us, const adcs_cycle_output_t *out,
                        int *last_mode)
{
    for (int i = 0; i < 3; i++) {
        double pwm = fabs((double)out->pwm_duty[i]), u = fabs((double)out->wheel_voltage[i]);
        if (pwm > st->max_abs_pwm || pwm != pwm) st->max_abs_pwm = pwm;
        if (u > st->max_abs_voltage_V || u != u) st->max_abs_voltage_V = u;
    }
    if (k > 0 && out->mode != *last_mode) {
        if (st->n_mode_transitions < SIL_MAX_TRANSITIONS) {
            st->mode_tr[st->n_mode_transitions].t_s = 1e-6 * (double)t_us;
            st->mode_tr[st->n_mode_transitions].from = *last_mode;
            st->mode_tr[st->n_mode_transitions].to = out->mode;
        }
        st->n_mode_transitions++;
    }
    *last_mode = out->mode;
}

/* The plant's truth at the sample instant: into the sim log (and, off memq, onto the bus
 * for a live view). */
static void record_truth(lcm_t *lcm, const SilRunOptions *opt, SilLog *log, long k, int64_t t_us,
                         int64_t run_id, adcs_truth_t *truth)
{
    static uint8_t truth_raw[SIL_MSG_MAX];
    silp_truth(truth);
    truth->run_id = run_id;
    truth->seq = (int32_t)k;
    truth->t_us = t_us;
    int n = adcs_truth_t_encode(truth_raw, 0, (int)sizeof truth_raw, truth);
    if (n > 0) {
        if (lcm && opt->transport && strcmp(opt->transport, "memq") != 0)
            lcm_publish(lcm, SIL_CH_TRUTH, truth_raw, (unsigned)n); /* live view */
        sil_log_write(log, t_us, SIL_CH_TRUTH, truth_raw, n);
    }
}

/* One firmware cycle of plant steps: coils on for the commanded on-time, then off (TCU
 * automatic stop), their mean current over the on-time into coil.  Returns the steps done
 * (fewer than n_sub: a step failed, err says why). */
static long integrate_cycle(long n_sub, double plant_dt_s, double on_s, SilCoilMean *coil, char *err,
                            size_t errlen)
{
    double i_A[3];
    silp_coil_current(i_A);
    sil_coil_mean_start(coil, i_A);
    long i;
    for (i = 0; i < n_sub; i++) {
        const int on = sil_coil_step_on(i, plant_dt_s, on_s);
        if (!on) silp_coils_off();
        if (silp_step(err, errlen) != 0) break;
        if (on) {
            silp_coil_current(i_A);
            sil_coil_mean_add(coil, i_A);
        }
    }
    return i;
}

static void progress_line(const SilRunParams *run, int64_t t_end_us, double t0, double *t_next)
{
    double now = sil_wall_s();
    if (now >= *t_next) {
        double sim = 1e-6 * (double)t_end_us;
        fprintf(stderr, "[sil] t = %9.1f / %.1f s  (%5.1f %%)  %8.0fx real time\n", sim,
                run->duration_s, 100.0 * sim / run->duration_s, sim / (now - t0));
        *t_next = now + 1.0;
    }
}

/* Everything one run carries from cycle to cycle. */
typedef struct {
    lcm_t              *lcm;
    const SilRunParams *run;
    const SilRunOptions *opt;
    SilRunStats        *st;
    SilLockstep        *ls;
    SilLog              log;
    SilCsv              csv;
    int64_t             t_now_us;
    RecordCtx           rctx;
    lcm_subscription_t *rsub, *csub;
    long                n_sub, n_cycles_run;
    int64_t             period_us;
    int                 csv_every;
    int                 sim_log_every;
    int                 log_exchange; /* the current cycle's exchange goes into the log */
    int                 ready;     /**< outputs open and lockstep up: run_finish must close them */
    int                 last_mode;
    SilCoilMean         coil;
    SilRowMeans         row_means;
    adcs_truth_t        truth;
} RunCtx;

/* The plan, the outputs, the lockstep and the subscriptions.  SIL_EXIT_OK, or a status with
 * err set; c->ready says whether run_finish must still close what was opened (a refused CAN
 * attach: the run goes on with no cycles and writes its outputs). */
static int run_setup(RunCtx *c, const SilLockstepParams *lp, char *err, size_t errlen)
{
    SilCyclePlan plan;
    if (sil_cycle_plan(c->run->fw_period_s, c->run->plant_dt_s, c->run->duration_s, &plan) != 0) {
        snprintf(err, errlen,
                 "run: fw_period_s (%g) must be a whole number (>= 1) of plant_dt_s (%g), and "
                 "duration_s (%g) at least one firmware period",
                 c->run->fw_period_s, c->run->plant_dt_s, c->run->duration_s);
        return SIL_EXIT_USAGE;
    }
    c->n_sub = plan.n_sub;
    c->period_us = plan.period_us;
    c->csv_every = c->opt->csv_every > 0 ? c->opt->csv_every : 10;
    c->sim_log_every = c->opt->sim_log_every > 0 ? c->opt->sim_log_every : 1;
    c->log_exchange = 1;
    c->n_cycles_run = plan.n_cycles;
    int status = open_outputs(c->opt, &c->csv, &c->log, err, errlen);
    if (status != SIL_EXIT_OK) return status;
    if (sil_lockstep_init(c->ls, c->lcm, lp, err, errlen) != 0) {
        sil_csv_close(&c->csv);
        sil_log_close(&c->log);
        return SIL_EXIT_FAIL;
    }
    c->ready = 1;
    c->rctx = (RecordCtx){&c->log, &c->t_now_us, lp->run_id, c->st, &c->log_exchange};
    /* Also without a log: every message on the run's channels is checked and counted (the
     * direct transport: sil_plant_run_receive). */
    if (c->lcm)
        c->rsub = host_lcm_deep(lcm_subscribe(c->lcm, SIL_CH_RECORD_RE, on_record, &c->rctx));
    if (c->opt->can && !c->lcm) {
        snprintf(err, errlen, "--can needs a message bus (the TCU model's frames): not with "
                              "the direct transport");
        status = SIL_EXIT_USAGE;
        c->n_cycles_run = 0;
    } else if (c->opt->can) {
        if (silp_can_attach(c->lcm, lp->run_id, err, errlen) != 0) {
            status = SIL_EXIT_USAGE;
            c->n_cycles_run = 0;
        } else {
            c->csub = host_lcm_deep(lcm_subscribe(c->lcm, SIL_CH_CAN, on_can, c->ls));
        }
    }
    if (c->opt->offload_records && (c->csv.f || c->log.f) && c->n_cycles_run > 0) {
        char werr[256];
        if (sil_record_offload_start(&c->log, &c->csv, werr, sizeof werr) != 0)
            fprintf(stderr, "warning: %s; writing the outputs directly\n", werr);
    }
    return status;
}

/* The CSV row: the commands' means over the cycles since the previous row. */
static void record_row(RunCtx *c, long k, const adcs_cycle_output_t *out)
{
    double i_mean[3];
    for (int j = 0; j < 3; j++) i_mean[j] = sil_coil_mean_A(&c->coil, j);
    sil_row_add(&c->row_means, out->dipole_B, out->pwm_duty, out->wheel_voltage, i_mean);
    if (k % c->csv_every == 0) {
        adcs_cycle_output_t row = *out;
        sil_row_take(&c->row_means, row.dipole_B, row.pwm_duty, row.wheel_voltage, i_mean);
        sil_csv_row(&c->csv, &c->truth, &row, i_mean);
    }
}

/* One lockstep cycle k: sample out, answer in, commands applied, plant integrated.
 * SIL_EXIT_OK, or the status that ends the run (*done_cycle: whether cycle k counts). */
static int run_cycle(RunCtx *c, long k, int *done_cycle, char *err, size_t errlen)
{
    adcs_sensor_sample_t s;
    adcs_cycle_output_t out;
    *done_cycle = 0;
    const int timed = k % SIL_TIMING_EVERY == 1;
    const double ws = timed ? sil_wall_s() : 0.0;
    make_sample(c->opt, k, c->period_us, &c->coil, &s);
    const double w0 = timed ? sil_wall_s() : 0.0;
    if (timed) c->st->wall_sensors_s += SIL_TIMING_EVERY * (w0 - ws);
    c->t_now_us = s.t_us;
    c->log_exchange = k % c->sim_log_every == 0;

    /* Log order = lockstep order: sample, the cycle's frames/events, answer. */
    int status = sil_lockstep_publish(c->ls, &s, err, errlen);
    if (status != SIL_EXIT_OK) return status;
    if (c->log_exchange)
        sil_log_write(&c->log, s.t_us, SIL_CH_SENSORS, c->ls->sample_raw, c->ls->sample_len);
    status = sil_lockstep_wait(c->ls, &s, &out, err, errlen);
    if (timed) c->st->wall_exchange_s += SIL_TIMING_EVERY * (sil_wall_s() - w0);
    if (status != SIL_EXIT_OK) return status;
    if (c->log_exchange)
        sil_log_write(&c->log, s.t_us, SIL_CH_CYCLE, c->ls->answer_raw, c->ls->answer_len);
    silp_apply(&out);
    note_output(c->st, k, s.t_us, &out, &c->last_mode);
    if (k % c->csv_every == 0)
        record_truth(c->lcm, c->opt, &c->log, k, s.t_us, c->ls->p.run_id, &c->truth);

    const double w2 = timed ? sil_wall_s() : 0.0;
    long steps = integrate_cycle(c->n_sub, c->run->plant_dt_s, (double)out.coil_on_time_s, &c->coil, err, errlen);
    if (timed) c->st->wall_plant_s += SIL_TIMING_EVERY * (sil_wall_s() - w2);
    record_row(c, k, &out);
    *done_cycle = 1;
    if (steps < c->n_sub) return SIL_EXIT_FAIL;
    c->st->plant_steps += (uint64_t)c->n_sub;
    return SIL_EXIT_OK;
}

/* A run that saw messages not its own (another run's, forged, undecodable) on any of its
 * channels, or whose firmware did, is not "ok": none was flown or logged, but the network
 * was not the run's alone.  Sets SIL_EXIT_PROTOCOL and says what was seen. */
static void rejected_status(const SilRunStats *st, char *err, size_t errlen, int *status)
{
    unsigned long long nf = 0, nu = 0;
    char by[160] = "";
    size_t len = 0;
    for (int i = 0; i < 4; i++) {
        nf += st->foreign[i];
        nu += st->undecodable[i];
        if ((st->foreign[i] || st->undecodable[i]) && len < sizeof by)
            len += (size_t)snprintf(by + len, sizeof by - len, "%s%s %llu", len ? ", " : "",
                                    rej_ch[i],
                                    (unsigned long long)(st->foreign[i] + st->undecodable[i]));
    }
    if (nf == 0 && nu == 0 && st->fw_rejected == 0) return;
    snprintf(err, errlen,
             "messages not from this run were rejected: %llu with another run identifier "
             "(another run on this LCM network, or forged) and %llu undecodable by the plant "
             "(by channel: %s), %d by the firmware (samples / CAN frames); none was flown or "
             "logged, but the run was not alone on its network",
             nf, nu, len ? by : "none", (int)st->fw_rejected);
    *status = SIL_EXIT_PROTOCOL;
}

/* Statistics, the end message, the outputs closed and run_stats.json written. */
static int run_finish(RunCtx *c, long k, int status, double t0, char *err, size_t errlen)
{
    SilRunStats *st = c->st;
    /* The writer catching up counts in the run's wall time, as writing directly would. */
    int io = sil_record_offload_finish() != 0;
    st->cycles = (uint64_t)k;
    st->sim_time_s = 1e-6 * (double)(k * c->period_us);
    st->wall_time_s = sil_wall_s() - t0;
    st->real_time_factor = st->wall_time_s > 0 ? st->sim_time_s / st->wall_time_s : 0.0;
    st->republish = c->ls->n_republish;
    st->duplicate = c->ls->n_duplicate;
    st->foreign[SIL_REJ_CYCLE] = c->ls->n_foreign;
    st->undecodable[SIL_REJ_CYCLE] = c->ls->n_bad;
    st->fw_rejected = c->ls->fw_rejected;
    /* The end sample before the rejection verdict: a run that flew all its cycles ends its
     * firmware, whatever else was seen on the network (else the firmware would wait for its
     * silence watchdog). */
    if (status == SIL_EXIT_OK || status == SIL_EXIT_SIGNAL)
        sil_lockstep_send_end(c->ls, k * c->period_us, (int32_t)k);
    if (status == SIL_EXIT_OK) rejected_status(st, err, errlen, &status);
    if (c->rsub) lcm_unsubscribe(c->lcm, c->rsub);
    if (c->csub) lcm_unsubscribe(c->lcm, c->csub);
    sil_lockstep_fini(c->ls);

    if (c->csv.f && sil_csv_close(&c->csv) != 0) io = 1;
    if (c->log.f && sil_log_close(&c->log) != 0) io = 1;
    if (io && status == SIL_EXIT_OK) {
        snprintf(err, errlen, "writing the outputs in %s failed (disk full?)", c->opt->out_dir);
        status = SIL_EXIT_IO;
    }
    if (c->opt->out_dir &&
        write_stats(c->opt->out_dir, c->opt, c->run, st, c->ls->p.run_id, status, err) != 0 &&
        status == SIL_EXIT_OK) {
        snprintf(err, errlen, "cannot write %s/run_stats.json", c->opt->out_dir);
        status = SIL_EXIT_IO;
    }
    return status;
}

static RunCtx *g_direct_run; /* the run the direct transport's messages belong to */

void sil_plant_run_receive(const char *channel, const void *data, unsigned len)
{
    RunCtx *c = g_direct_run;
    if (!c || !c->ready) return;
    if (strcmp(channel, SIL_CH_CYCLE) == 0) {
        sil_lockstep_answer(c->ls, data, (int)len);
        return;
    }
    lcm_recv_buf_t rb;
    memset(&rb, 0, sizeof rb);
    rb.data = (void *)(uintptr_t)data;
    rb.data_size = len;
    on_record(&rb, channel, &c->rctx);
}

int sil_plant_run(lcm_t *lcm, const SilRunParams *run, const SilLockstepParams *lp,
                  const SilRunOptions *opt, volatile int *stop, SilRunStats *st, char *err,
                  size_t errlen)
{
    static SilLockstep ls;
    static RunCtx c;
    memset(&c, 0, sizeof c);
    memset(st, 0, sizeof *st);
    c.lcm = lcm;
    c.run = run;
    c.opt = opt;
    c.st = st;
    c.ls = &ls;
    c.last_mode = -1;
    err[0] = '\0';

    int status = run_setup(&c, lp, err, errlen);
    if (!c.ready) return status;
    g_direct_run = lcm ? NULL : &c;
    sigset_t stop_sigs, old_mask;
    sigemptyset(&stop_sigs);
    sigaddset(&stop_sigs, SIGINT);
    sigaddset(&stop_sigs, SIGTERM);
    const int masked = stop && sigprocmask(SIG_BLOCK, &stop_sigs, &old_mask) == 0;
    if (masked) ls.p.stop_pending = pending_stop_signal;
    const double t0 = sil_wall_s();
    double t_next_progress = t0 + 1.0;
    long k;
    for (k = 0; k < c.n_cycles_run && status == SIL_EXIT_OK; k++) {
        if (masked && !*stop && k % SIL_SIGNAL_EVERY == 0) *stop = pending_stop_signal();
        if (stop && *stop) {
            snprintf(err, errlen, "stopped by %s at t = %.1f s (after %ld whole cycles)",
                     *stop == SIGINT ? "SIGINT" : *stop == SIGTERM ? "SIGTERM" : "a signal",
                     1e-6 * (double)(k * c.period_us), k);
            status = SIL_EXIT_SIGNAL;
            break;
        }
        int done;
        status = run_cycle(&c, k, &done, err, errlen);
        if (status == SIL_EXIT_SIGNAL) { /* during a late answer: cycle k is not whole */
            *stop = ls.stop_signal;
            char during[128];
            snprintf(during, sizeof during, "%s", err);
            snprintf(err, errlen, "stopped by %s at t = %.1f s (after %ld whole cycles), %s",
                     *stop == SIGINT ? "SIGINT" : "SIGTERM", 1e-6 * (double)(k * c.period_us),
                     k, during);
            break;
        }
        if (status != SIL_EXIT_OK) {
            k += done; /* a failed integration still counts its cycle */
            break;
        }
        if (opt->progress && (k & 1023) == 0) progress_line(run, c.t_now_us + c.period_us, t0, &t_next_progress);
    }
    status = run_finish(&c, k, status, t0, err, errlen);
    g_direct_run = NULL;
    if (masked) sigprocmask(SIG_SETMASK, &old_mask, NULL); /* a pending signal runs its handler */
    return status;
}
