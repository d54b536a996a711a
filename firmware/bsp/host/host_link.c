/* Firmware side of the SIL lockstep; see host_link.h. */
#include "bsp/host/host_link.h"

#include <stdio.h>
#include <string.h>
#include <time.h>

#include "adcs_event_t.h"
#include "adcs_telemetry_t.h"
#include "bsp/host/adcs_io_lcm.h"
#include "bsp/host/fw_backend.h"
#include "bsp/host/lcm_queue.h"

/* Over the link's LCM instance, or to the direct transport's receiver (adcs_sil1
 * --transport direct: the plant's, called in the order the bus would have delivered). */
static void link_publish(HostLink *hl, const char *channel, const void *data, unsigned len)
{
    if (hl->publish) hl->publish(hl->publish_ctx, channel, data, len);
    else lcm_publish(hl->lcm, channel, data, len);
}

static void publish_event(HostLink *hl, const AdcsSensorInput *in, uint8_t from, uint8_t to)
{
    static uint8_t buf[HOST_MSG_MAX];
    char text[96];
    int32_t counters[FW_HEALTH_N], reason = 0;
    adcs_event_t ev;
    fwb_health(counters, &reason);
    reason = hl->out.mode_reason;
    snprintf(text, sizeof text, "mode %s -> %s (reason %d)", adcs_io_mode_name(from), adcs_io_mode_name(to),
             (int)reason);
    memset(&ev, 0, sizeof ev);
    ev.run_id = hl->run_id;
    ev.t_us = (int64_t)in->t_us;
    ev.seq = (int32_t)in->seq;
    ev.source = ADCS_EVENT_T_SOURCE_FIRMWARE;
    ev.code = ADCS_EVENT_T_CODE_MODE;
    ev.arg0 = from;
    ev.arg1 = to;
    ev.arg2 = reason;
    ev.text = text;
    int n = adcs_event_t_encode(buf, 0, (int)sizeof buf, &ev);
    if (n > 0) link_publish(hl, HOST_CH_EVENT, buf, (unsigned)n);
}

static void publish_tlm(HostLink *hl, const AdcsSensorInput *in, const AdcsCycleOutput *out)
{
    static uint8_t buf[HOST_MSG_MAX];
    adcs_telemetry_t t;
    int32_t reason = 0;
    memset(&t, 0, sizeof t);
    t.run_id = hl->run_id;
    t.t_us = (int64_t)in->t_us;
    t.seq = (int32_t)in->seq;
    t.mode = (int8_t)out->mode;
    t.faults = (int32_t)out->faults;
    t.n_cycles = hl->n_cycles;
    t.n_repeat = hl->n_repeat;
    t.n_stale = hl->n_stale;
    t.n_gap = hl->n_gap;
    fwb_health(t.counters, &reason);
    int n = adcs_telemetry_t_encode(buf, 0, (int)sizeof buf, &t);
    if (n > 0) link_publish(hl, HOST_CH_TLM, buf, (unsigned)n);
}

static void run_cycle(HostLink *hl, const adcs_sensor_sample_t *s)
{
    AdcsSensorInput *in = &hl->in;
    AdcsCycleOutput *out = &hl->out;
    adcs_cycle_output_t msg;

    adcs_io_input_from_lcm(in, s);

    if (hl->hook_input) hl->hook_input(hl->hook_ctx, in);
    memset(out, 0, sizeof *out);
    /* Timed on every HOST_TIMING_EVERY-th cycle and scaled, as the plant's split: the clock
     * reads would otherwise cost a fifth of the cycle they measure. */
    const int timed = s->seq % HOST_TIMING_EVERY == 1;
    struct timespec w0, w1;
    if (timed) clock_gettime(CLOCK_MONOTONIC, &w0);
    if (fwb_cycle(in, out) != 0) {
        /* no answer from the firmware: none goes to the plant, whose lockstep reports it */
        hl->answer_len = 0;
        hl->n_no_answer++;
        return;
    }
    if (timed) {
        clock_gettime(CLOCK_MONOTONIC, &w1);
        hl->fw_wall_s += HOST_TIMING_EVERY * ((double)(w1.tv_sec - w0.tv_sec) +
                                              1e-9 * (double)(w1.tv_nsec - w0.tv_nsec));
    }
    out->seq = in->seq; /* the answer always names the sample it belongs to */
    int n_frames = hl->hook_output ? hl->hook_output(hl->hook_ctx, out) : 0;
    hl->n_cycles++;

    if (!hl->have_mode || out->mode != hl->last_mode) {
        publish_event(hl, in, hl->have_mode ? hl->last_mode : out->mode, out->mode);
        hl->last_mode = out->mode;
        hl->have_mode = 1;
    }
    if (hl->tlm_every > 0 && s->seq % hl->tlm_every == 0) publish_tlm(hl, in, out);

    memset(&msg, 0, sizeof msg);
    adcs_io_output_to_lcm(out, &msg);
    msg.n_can_frames = (int16_t)n_frames; /* the transport's own fields */
    msg.run_id = hl->run_id;
    msg.n_rejected = host_link_rejected(hl);
    hl->answer_len = adcs_cycle_output_t_encode(hl->answer_raw, 0, (int)sizeof hl->answer_raw, &msg);
}

static void publish_answer(HostLink *hl)
{
    link_publish(hl, HOST_CH_CYCLE, hl->answer_raw, (unsigned)hl->answer_len);
    hl->n_answers_published++;
}

int32_t host_link_rejected(const HostLink *hl)
{
    uint32_t n = (uint32_t)hl->n_foreign + (uint32_t)hl->n_undecodable;
    for (int i = 0; i < 2; i++)
        if (hl->can_rejected[i]) n += *hl->can_rejected[i];
    return (int32_t)n;
}

void host_link_deliver(HostLink *hl, const void *data, int len)
{
    adcs_sensor_sample_t msg;
    const adcs_sensor_sample_t *s = &msg;
    hl->cycles_since_poll++;
    if (adcs_sensor_sample_t_decode(data, 0, len, &msg) < 0) {
        hl->n_undecodable++;
        return;
    }
    if (s->run_id != hl->run_id) {
        hl->n_foreign++; /* another run's plant, or a forged sample: never flown */
        return;
    }
    if (s->flags & ADCS_SENSOR_SAMPLE_T_FLAG_END) {
        hl->ended = 1;
        return;
    }
    if (s->seq < 0) {
        hl->n_bad++;
        return;
    }
    if (hl->last_seq >= 0 && s->seq == hl->last_seq) {
        hl->n_repeat++; /* our answer was lost or late: send the same bytes again */
    } else if (hl->last_seq >= 0 && s->seq < hl->last_seq) {
        hl->n_stale++;
        return;
    } else {
        if (s->seq != hl->last_seq + 1) hl->n_gap++;
        hl->last_seq = s->seq;
        run_cycle(hl, s);
        if (hl->drop_every > 0 && s->seq % hl->drop_every == 0) {
            hl->n_dropped++; /* as if lost on the way: the plant re-publishes */
            return;
        }
        if (hl->dup_every > 0 && s->seq % hl->dup_every == 0 && hl->answer_len > 0)
            publish_answer(hl);
    }
    if (hl->answer_len > 0) publish_answer(hl);
}

static void on_sample(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    host_link_deliver(user, rbuf->data, (int)rbuf->data_size);
}

int host_link_init(HostLink *hl, lcm_t *lcm, int32_t tlm_every)
{
    memset(hl, 0, sizeof *hl);
    hl->lcm = lcm;
    hl->tlm_every = tlm_every;
    hl->last_seq = -1;
    if (lcm == NULL) return 0; /* direct transport: host_link_deliver, publish */
    hl->sub = host_lcm_deep(lcm_subscribe(lcm, HOST_CH_SENSORS, on_sample, hl));
    return hl->sub ? 0 : -1;
}

void host_link_fini(HostLink *hl)
{
    if (hl->sub)
        lcm_unsubscribe(hl->lcm, hl->sub);
    hl->sub = NULL;
}
