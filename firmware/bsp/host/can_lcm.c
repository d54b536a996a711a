/* LCM backend: each CAN frame is one adcs_can_frame_t message on a channel (default
 * "CAN_TCU"), so SIL runs log every frame.  recv() polls LCM without blocking; frames this
 * node sent itself (same sender) are dropped; malformed messages are counted. */
#define _DEFAULT_SOURCE
#include "bsp/host/can_backend.h"

#include <lcm/lcm.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adcs_can_frame_t.h"

#define LCM_RXQ 256u

typedef struct {
    CanBackend base;
    lcm_t     *lcm;
    int        owns_lcm;   /* 0 when attached to the caller's instance (memq single process) */
    char       channel[64];
    int8_t     sender;
    int32_t    seq;
    uint64_t   t_us;
    lcm_subscription_t *sub;
    CanFrame   q[LCM_RXQ];
    unsigned   head, count;
    uint32_t   rx_dropped; /* queue overflow */
} LcmCan;

static void on_frame(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    LcmCan *s = user;
    adcs_can_frame_t msg;
    const adcs_can_frame_t *m = &msg;
    if (adcs_can_frame_t_decode(rbuf->data, 0, (int)rbuf->data_size, &msg) < 0) {
        s->base.rx_undecodable++;
        s->base.rx_errors++;
        return;
    }
    if (m->run_id != s->base.run_id) {
        s->base.rx_foreign++; /* another run's frame, or a forged one */
        s->base.rx_errors++;
        return;
    }
    if (m->sender == s->sender) {
        return; /* our own frame, looped back by multicast */
    }
    if (m->dlc < 0 || m->dlc > 8 || m->id < 0 ||
        (!m->extended && m->id > 0x7FF) || (m->extended && m->id > 0x1FFFFFFF)) {
        s->base.rx_errors++;
        return;
    }
    if (s->count == LCM_RXQ) {
        s->rx_dropped++;
        s->base.rx_errors++;
        return;
    }
    CanFrame *f = &s->q[(s->head + s->count) % LCM_RXQ];
    memset(f, 0, sizeof(*f));
    f->id = (uint32_t)m->id;
    f->dlc = (uint8_t)m->dlc;
    f->flags = (uint8_t)((m->extended ? CAN_FLAG_EXT : 0u) | (m->rtr ? CAN_FLAG_RTR : 0u) |
                         (m->error ? CAN_FLAG_ERR : 0u));
    memcpy(f->data, m->data, (size_t)m->dlc);
    s->count++;
}

static int lc_send(CanBackend *b, const CanFrame *f)
{
    LcmCan *s = (LcmCan *)b;
    if (f->dlc > 8u) {
        b->tx_errors++;
        return CAN_BE_EINVAL;
    }
    adcs_can_frame_t m;
    memset(&m, 0, sizeof(m));
    m.run_id = b->run_id;
    m.t_us = (int64_t)s->t_us;
    m.seq = s->seq++;
    m.sender = s->sender;
    m.id = (int32_t)f->id;
    m.extended = (f->flags & CAN_FLAG_EXT) != 0u;
    m.rtr = (f->flags & CAN_FLAG_RTR) != 0u;
    m.error = (f->flags & CAN_FLAG_ERR) != 0u;
    m.dlc = (int8_t)f->dlc;
    memcpy(m.data, f->data, 8u);
    if (adcs_can_frame_t_publish(s->lcm, s->channel, &m) != 0) {
        b->tx_errors++;
        return CAN_BE_EIO;
    }
    b->tx_frames++;
    return CAN_BE_OK;
}

static int lc_recv(CanBackend *b, CanFrame *f)
{
    LcmCan *s = (LcmCan *)b;
    if (s->count == 0u && s->owns_lcm) { /* an attached instance is pumped by its owner */
        /* drain what is already there, never wait */
        for (int i = 0; i < 64 && lcm_handle_timeout(s->lcm, 0) > 0; i++) {
        }
    }
    if (s->count == 0u) {
        return CAN_BE_NONE;
    }
    *f = s->q[s->head];
    s->head = (s->head + 1u) % LCM_RXQ;
    s->count--;
    b->rx_frames++;
    return CAN_BE_FRAME;
}

static int lc_fd(CanBackend *b)
{
    return lcm_get_fileno(((LcmCan *)b)->lcm);
}

static void lc_set_time(CanBackend *b, uint64_t t_us)
{
    ((LcmCan *)b)->t_us = t_us;
}

static void lc_close(CanBackend *b)
{
    LcmCan *s = (LcmCan *)b;
    lcm_unsubscribe(s->lcm, s->sub);
    if (s->owns_lcm) {
        lcm_destroy(s->lcm);
    }
    free(s);
}

static CanBackend *lcm_setup(LcmCan *s, const char *channel, int sender)
{
    strcpy(s->channel, channel);
    s->sender = (int8_t)sender;
    s->sub = lcm_subscribe(s->lcm, s->channel, on_frame, s);
    s->base.kind = "lcm";
    s->base.send = lc_send;
    s->base.recv = lc_recv;
    s->base.fd = lc_fd;
    s->base.set_time = lc_set_time;
    s->base.close = lc_close;
    return &s->base;
}

CanBackend *can_lcm_open(const char *channel, const char *url, int sender, char *err,
                         size_t errlen)
{
    if (channel == NULL || channel[0] == '\0' || strlen(channel) >= 64u) {
        snprintf(err, errlen, "lcm: bad channel name");
        return NULL;
    }
    LcmCan *s = calloc(1, sizeof(*s));
    if (s == NULL) {
        snprintf(err, errlen, "lcm: out of memory");
        return NULL;
    }
    s->lcm = lcm_create(url);
    if (s->lcm == NULL) {
        snprintf(err, errlen, "lcm: cannot create LCM instance for '%s'",
                 url ? url : "(default)");
        free(s);
        return NULL;
    }
    s->owns_lcm = 1;
    return lcm_setup(s, channel, sender);
}

CanBackend *can_lcm_attach(void *lcm, const char *channel, int sender, char *err,
                           size_t errlen)
{
    if (lcm == NULL || channel == NULL || channel[0] == '\0' || strlen(channel) >= 64u) {
        snprintf(err, errlen, "lcm: attach needs an LCM instance and a channel name");
        return NULL;
    }
    LcmCan *s = calloc(1, sizeof(*s));
    if (s == NULL) {
        snprintf(err, errlen, "lcm: out of memory");
        return NULL;
    }
    s->lcm = lcm;
    return lcm_setup(s, channel, sender);
}
