/* Plant side of the SIL lockstep; protocol in sil_proto.h. */
#include "sil/sil_lockstep.h"

#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "sil/sil_proto.h"
#include "bsp/host/lcm_queue.h"

double sil_wall_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void sil_lockstep_params_default(SilLockstepParams *p)
{
    p->retry_ms = 50;
    p->timeout_s = 5.0;
    p->first_timeout_s = 20.0;
    p->memq = 0;
    p->answers_published = NULL;
    p->direct = NULL;
    p->direct_ctx = NULL;
    p->stop_pending = NULL;
    p->run_id = 0;
}

/* memq: our own sample came through the queue, so everything queued before it has too. */
static void on_own_sample(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    SilLockstep *ls = user;
    (void)rbuf;
    (void)channel;
    ls->sample_delivered = 1;
}

static void on_answer(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    SilLockstep *ls = user;
    adcs_cycle_output_t msg;
    (void)channel;
    ls->answers_seen++;
    if (adcs_cycle_output_t_decode(rbuf->data, 0, (int)rbuf->data_size, &msg) < 0) {
        ls->n_bad++; /* undecodable: rejected, counted (run_stats.json) */
        return;
    }
    if (msg.run_id != ls->p.run_id) {
        ls->n_foreign++; /* another run's firmware, or forged: never flown */
        return;
    }
    if (msg.n_rejected > ls->fw_rejected) ls->fw_rejected = msg.n_rejected;
    if (msg.seq == ls->want_seq && !ls->have_answer) {
        ls->answer = msg;
        ls->have_answer = 1;
        if (rbuf->data_size <= sizeof ls->answer_raw) {
            memcpy(ls->answer_raw, rbuf->data, rbuf->data_size);
            ls->answer_len = (int)rbuf->data_size;
        } else {
            ls->answer_len = 0;
        }
    } else if (msg.seq > ls->want_seq) {
        ls->protocol_error_seq = msg.seq; /* the firmware cannot be ahead of the plant */
    } else {
        ls->n_duplicate++; /* answer to a re-published sample, or an older one */
    }
}

void sil_lockstep_answer(SilLockstep *ls, const void *data, int len)
{
    lcm_recv_buf_t rb;
    memset(&rb, 0, sizeof rb);
    rb.data = (void *)(uintptr_t)data;
    rb.data_size = (uint32_t)len;
    on_answer(&rb, SIL_CH_CYCLE, ls);
}

int sil_lockstep_init(SilLockstep *ls, lcm_t *lcm, const SilLockstepParams *p, char *err,
                      size_t errlen)
{
    memset(ls, 0, sizeof *ls);
    ls->lcm = lcm;
    ls->p = *p;
    ls->want_seq = -1;
    ls->protocol_error_seq = -1;
    if (p->retry_ms < 1 || !(p->timeout_s > 0.0) || !(p->first_timeout_s > 0.0)) {
        snprintf(err, errlen, "lockstep: retry_ms must be >= 1 and timeouts > 0");
        return -1;
    }
    if (p->direct) return 0; /* no bus: nothing to subscribe to */
    ls->sub = host_lcm_deep(lcm_subscribe(lcm, SIL_CH_CYCLE, on_answer, ls));
    if (!ls->sub) {
        snprintf(err, errlen, "lockstep: cannot subscribe to %s", SIL_CH_CYCLE);
        return -1;
    }
    if (p->memq) {
        ls->sub_self = host_lcm_deep(lcm_subscribe(lcm, SIL_CH_SENSORS, on_own_sample, ls));
        if (!ls->sub_self) {
            snprintf(err, errlen, "lockstep: cannot subscribe to %s", SIL_CH_SENSORS);
            return -1;
        }
    }
    return 0;
}

void sil_lockstep_fini(SilLockstep *ls)
{
    if (ls->sub) lcm_unsubscribe(ls->lcm, ls->sub);
    if (ls->sub_self) lcm_unsubscribe(ls->lcm, ls->sub_self);
    ls->sub = ls->sub_self = NULL;
}

void sil_lockstep_note_frame(SilLockstep *ls, int32_t seq)
{
    if (seq == ls->want_seq) ls->aux_seen++;
}

static int answer_complete(const SilLockstep *ls)
{
    return ls->have_answer && ls->aux_seen >= ls->answer.n_can_frames;
}

int sil_lockstep_publish(SilLockstep *ls, const adcs_sensor_sample_t *s_in, char *err,
                         size_t errlen)
{
    adcs_sensor_sample_t s_id = *s_in;
    const adcs_sensor_sample_t *s = &s_id;
    s_id.run_id = ls->p.run_id;
    ls->sample_len = adcs_sensor_sample_t_encode(ls->sample_raw, 0, (int)sizeof ls->sample_raw, s);
    if (ls->sample_len < 0) {
        snprintf(err, errlen, "lockstep: cannot encode sample seq %d", (int)s->seq);
        return SIL_EXIT_FAIL;
    }
    ls->want_seq = s->seq;
    ls->have_answer = 0;
    ls->aux_seen = 0;
    ls->sample_delivered = 0;
    /* direct: delivered in sil_lockstep_wait, after the caller logged the sample */
    if (!ls->p.direct)
        lcm_publish(ls->lcm, SIL_CH_SENSORS, ls->sample_raw, (unsigned)ls->sample_len);
    return SIL_EXIT_OK;
}

int sil_lockstep_exchange(SilLockstep *ls, const adcs_sensor_sample_t *s,
                          adcs_cycle_output_t *out, char *err, size_t errlen)
{
    int rc = sil_lockstep_publish(ls, s, err, errlen);
    return rc != SIL_EXIT_OK ? rc : sil_lockstep_wait(ls, s, out, err, errlen);
}

/* memq: one message without select() when one is known to be queued (our sample not yet
 * delivered, or an answer the firmware published not yet dispatched) or a zero-timeout poll
 * says so.  Returns 1 (handled) or -1 (LCM failed), or -2 when nothing is queued (the
 * caller then waits with the bounded lcm_handle_timeout()). */
static int memq_handle(SilLockstep *ls)
{
    if (!ls->p.memq) return -2;
    int queued = !ls->sample_delivered ||
                 (ls->p.answers_published &&
                  (int32_t)(*ls->p.answers_published - ls->answers_seen) > 0);
    if (!queued) {
        struct pollfd pfd = {lcm_get_fileno(ls->lcm), POLLIN, 0};
        if (pfd.fd < 0 || poll(&pfd, 1, 0) != 1 || !(pfd.revents & POLLIN)) return -2;
    }
    return lcm_handle(ls->lcm) == 0 ? 1 : -1;
}

int sil_lockstep_wait(SilLockstep *ls, const adcs_sensor_sample_t *s,
                      adcs_cycle_output_t *out, char *err, size_t errlen)
{
    const double bound_s = s->seq == 0 ? ls->p.first_timeout_s : ls->p.timeout_s;
    const double retry_s = 1e-3 * ls->p.retry_ms;
    double t_start = -1.0, t_pub = 0.0; /* wall clock read only when an answer is late */
    unsigned tries = 0;

    if (ls->p.direct) {
        /* The firmware's cycle runs in this call; its messages reach the plant within it. */
        ls->p.direct(ls->p.direct_ctx, ls->sample_raw, ls->sample_len);
        if (ls->protocol_error_seq >= 0 || !answer_complete(ls)) {
            snprintf(err, errlen, "lockstep: the in-process firmware gave no answer to seq %d "
                     "(t = %.3f s)", (int)s->seq, 1e-6 * (double)s->t_us);
            return SIL_EXIT_PROTOCOL;
        }
        ls->n_exchanges++;
        *out = ls->answer;
        return SIL_EXIT_OK;
    }
    for (;;) {
        /* Fast path: the answer usually arrives within one handle call, and no clock is read. */
        int rc = memq_handle(ls);
        if (rc == -2) rc = lcm_handle_timeout(ls->lcm, ls->p.retry_ms);
        if (rc < 0) {
            snprintf(err, errlen, "lockstep: LCM receive failed waiting for seq %d",
                     (int)s->seq);
            return SIL_EXIT_FAIL;
        }
        if (ls->protocol_error_seq >= 0) {
            snprintf(err, errlen,
                     "lockstep: answer for seq %d arrived while the plant is at seq %d "
                     "(is a second firmware or plant on this LCM network?)",
                     (int)ls->protocol_error_seq, (int)s->seq);
            return SIL_EXIT_PROTOCOL;
        }
        if (answer_complete(ls)) break;
        if (ls->p.stop_pending && (ls->stop_signal = ls->p.stop_pending()) != 0) {
            snprintf(err, errlen, "while waiting for the firmware's answer to seq %d",
                     (int)s->seq);
            return SIL_EXIT_SIGNAL;
        }
        double now = sil_wall_s();
        if (t_start < 0.0) {
            t_start = now;
            t_pub = now;
            if (rc == 0) t_start -= retry_s; /* that call already waited retry_ms */
        }
        if (now - t_start >= bound_s) {
            snprintf(err, errlen,
                     "lockstep: no answer from the firmware for seq %d (t = %.3f s) within "
                     "%.1f s (%u re-publishes%s); the firmware process stopped or hangs",
                     (int)s->seq, 1e-6 * (double)s->t_us, bound_s, tries,
                     ls->have_answer ? ", answer came without all its CAN frames" : "");
            return SIL_EXIT_TIMEOUT;
        }
        /* Re-publish when retry_ms passed with nothing arriving, or (udpm: other traffic keeps
         * arriving) retry_ms after the last publish.  In memq a handled message is progress
         * on our own in-process queue, never a lost sample: re-publishing on the clock there
         * only made a loaded machine's logs differ (telemetry n_repeat). */
        if (rc == 0 || (!ls->p.memq && now - t_pub >= retry_s)) {
            lcm_publish(ls->lcm, SIL_CH_SENSORS, ls->sample_raw, (unsigned)ls->sample_len);
            t_pub = now;
            tries++;
            ls->n_republish++;
        }
    }
    ls->n_exchanges++;
    *out = ls->answer;
    return SIL_EXIT_OK;
}

void sil_lockstep_send_end(SilLockstep *ls, int64_t t_us, int32_t seq)
{
    adcs_sensor_sample_t s;
    memset(&s, 0, sizeof s);
    s.t_us = t_us;
    s.seq = seq;
    s.flags = ADCS_SENSOR_SAMPLE_T_FLAG_END;
    s.run_id = ls->p.run_id;
    int n = adcs_sensor_sample_t_encode(ls->sample_raw, 0, (int)sizeof ls->sample_raw, &s);
    if (ls->p.direct) {
        if (n > 0) ls->p.direct(ls->p.direct_ctx, ls->sample_raw, n);
        return;
    }
    /* UDP may drop one; the firmware also has its own silence watchdog. */
    for (int i = 0; i < 3 && n > 0; i++)
        lcm_publish(ls->lcm, SIL_CH_SENSORS, ls->sample_raw, (unsigned)n);
}
