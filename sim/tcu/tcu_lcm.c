/* TCU model on the LCM CAN channel (see tcu_lcm.h). */
#include "tcu/tcu_lcm.h"

#include <string.h>

static void on_frame(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    (void)channel;
    TcuLcm *e = user;
    adcs_can_frame_t msg;
    const adcs_can_frame_t *m = &msg;
    if (adcs_can_frame_t_decode(rbuf->data, 0, (int)rbuf->data_size, &msg) < 0) {
        e->rx_undecodable++;
        return;
    }
    if (m->run_id != e->run_id) {
        e->rx_foreign++; /* never reaches the model (nor the plant's coils and wheels) */
        return;
    }
    if (m->sender == ADCS_CAN_FRAME_T_SENDER_TCU) {
        return; /* our own telemetry */
    }
    if (m->dlc < 0 || m->dlc > 8 || m->id < 0) {
        e->rx_bad++;
        return;
    }
    TcuSimFrame f;
    memset(&f, 0, sizeof(f));
    f.id = (uint32_t)m->id;
    f.dlc = (uint8_t)m->dlc;
    f.flags = (uint8_t)((m->extended ? 1u : 0u) | (m->rtr ? 2u : 0u) | (m->error ? 4u : 0u));
    memcpy(f.data, m->data, (size_t)m->dlc);
    e->rx_frames++;
    if (tcu_model_rx(e->model, &f, e->t_s) != TCU_SIM_OK) {
        e->rx_bad++;
    }
}

int tcu_lcm_attach(TcuLcm *e, lcm_t *lcm, const char *channel, TcuModel *model)
{
    memset(e, 0, sizeof(*e));
    if (lcm == NULL || model == NULL || channel == NULL || strlen(channel) >= sizeof(e->channel)) {
        return -1;
    }
    e->lcm = lcm;
    e->model = model;
    strcpy(e->channel, channel);
    e->sub = lcm_subscribe(lcm, e->channel, on_frame, e);
    return e->sub != NULL ? 0 : -1;
}

void tcu_lcm_set_time(TcuLcm *e, double t_s)
{
    e->t_s = t_s;
}

size_t tcu_lcm_publish(TcuLcm *e, const TcuSimFrame *f, size_t n)
{
    size_t ok = 0;
    for (size_t i = 0; i < n; i++) {
        adcs_can_frame_t m;
        memset(&m, 0, sizeof(m));
        m.run_id = e->run_id;
        m.t_us = (int64_t)(e->t_s * 1e6 + 0.5);
        m.seq = e->seq++;
        m.sender = ADCS_CAN_FRAME_T_SENDER_TCU;
        m.id = (int32_t)f[i].id;
        m.extended = (f[i].flags & 1u) != 0u;
        m.rtr = (f[i].flags & 2u) != 0u;
        m.error = (f[i].flags & 4u) != 0u;
        m.dlc = (int8_t)(f[i].dlc > 8u ? 8u : f[i].dlc);
        memcpy(m.data, f[i].data, 8u);
        if (adcs_can_frame_t_publish(e->lcm, e->channel, &m) == 0) {
            ok++;
        }
    }
    e->tx_frames += (uint32_t)ok;
    return ok;
}

void tcu_lcm_detach(TcuLcm *e)
{
    if (e->sub != NULL) {
        lcm_unsubscribe(e->lcm, e->sub);
        e->sub = NULL;
    }
}
