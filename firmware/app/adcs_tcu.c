/* The TCU port (see adcs_tcu.h). */
#include "app/adcs_tcu.h"

#include <string.h>

void adcs_tcu_init(AdcsTcu *t)
{
    memset(t, 0, sizeof(*t));
    tcu_link_params_default(&t->p);
    t->p.max_on_time_s = 1.0f;
    t->p.meas_win_delay_s = 0.0f;
    t->p.meas_win_len_s = 0.0f;
    tcu_link_reset(&t->s);
}

void adcs_tcu_input(AdcsTcu *t, AdcsCanRecvFn recv, void *ctx, AdcsSensorInput *in)
{
    t->t_us = in->t_us;
    CanFrame f;
    uint32_t n = 0u;
    for (;;) {
        if (n >= ADCS_TCU_RX_MAX) {
            t->cnt.rx_capped++;
            break;
        }
        AdcsStatus st = recv(ctx, &f);
        if (st != ADCS_OK) {
            if (st != ADCS_E_STATE) {
                t->cnt.recv_errors++;
            }
            break;
        }
        n++;
        (void)tcu_link_rx(&t->s, &t->p, &f, in->t_us); /* judged and counted by the link */
    }
    t->cnt.rx_frames += n;
    tcu_link_telemetry(&t->s, &t->p, in->t_us, &t->tm);
    if (t->tm.current_fresh) {
        in->coil_current = v3_make(t->tm.coil_current_A[0], t->tm.coil_current_A[1], t->tm.coil_current_A[2]);
        in->valid |= ADCS_IN_TCU;
    } else {
        in->coil_current = v3_make(0.0f, 0.0f, 0.0f);
        in->valid &= ~(uint32_t)ADCS_IN_TCU;
    }
    if ((in->valid & ADCS_IN_WHEELS) == 0u && t->tm.speed_fresh) {
        in->wheel_speed =
            v3_make(t->tm.wheel_speed_rad_s[0], t->tm.wheel_speed_rad_s[1], t->tm.wheel_speed_rad_s[2]);
        in->valid |= ADCS_IN_WHEELS;
    }
}

AdcsStatus adcs_tcu_output(AdcsTcu *t, AdcsCanSendFn send, void *ctx, const AdcsCycleOutput *out)
{
    TcuCoilCmdMsg coil;
    TcuWheelCmdMsg wheel;
    const TcuCoilCmdMsg *pc = NULL;
    const TcuWheelCmdMsg *pw = NULL;
    if (out->valid != 0u && out->mode != (uint8_t)ADCS_MODE_SAFE) {
        for (int k = 0; k < 3; k++) {
            coil.duty[k] = out->pwm_duty[k];
            coil.enable[k] = out->coil_enable != 0u;
            wheel.voltage_V[k] = out->wheel_voltage[k];
            wheel.enable[k] = out->wheel_enable != 0u;
        }
        coil.on_time_s = out->coil_enable != 0u ? out->coil_on_time_s : 0.0f;
        pc = &coil;
        pw = &wheel;
    }
    CanFrame tx[TCU_LINK_MAX_TX];
    size_t n = tcu_link_cycle(&t->s, &t->p, t->t_us, pc, pw, out->mode, tx, TCU_LINK_MAX_TX);
    t->cnt.cycles++;
    AdcsStatus first = ADCS_OK;
    for (size_t i = 0; i < n; i++) {
        AdcsStatus st = send(ctx, &tx[i]);
        if (st != ADCS_OK) {
            t->cnt.send_errors++;
            if (first == ADCS_OK) {
                first = st;
            }
        }
    }
    return first;
}

bool adcs_tcu_healthy(const AdcsTcu *t)
{
    return (t->s.faults & TCU_LINK_F_UNHEALTHY) == 0u;
}
