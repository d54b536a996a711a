/* Firmware host process TCU port (see can_tcu_port.h). */
#include "bsp/host/can_tcu_port.h"

#include <string.h>

void can_tcu_port_init(CanTcuPort *port, CanBackend *be)
{
    memset(port, 0, sizeof(*port));
    port->be = be;
    tcu_link_params_default(&port->p);
    /* The app sets the on-time and keeps its own coils-off window for the magnetometer
     * (adcs_app coil window): no second blanking by the unit, and the cap only catches a
     * runaway value (the unit's 0.3 s command timeout covers a silent firmware). */
    port->p.max_on_time_s = 1.0f;
    port->p.meas_win_delay_s = 0.0f;
    port->p.meas_win_len_s = 0.0f;
    tcu_link_reset(&port->s);
}

int can_tcu_port_open(CanTcuPort *port, const char *spec, char *err, size_t errlen)
{
    CanBackend *be = can_backend_open(spec, err, errlen);
    if (be == NULL) {
        return -1;
    }
    can_tcu_port_init(port, be);
    return 0;
}

void can_tcu_port_input(CanTcuPort *port, AdcsSensorInput *in)
{
    port->t_us = in->t_us;
    CanFrame f;
    int guard = 0;
    /* bounded: a babbling bus cannot stall the cycle */
    while (guard++ < 256 && port->be->recv(port->be, &f) == CAN_BE_FRAME) {
        (void)tcu_link_rx(&port->s, &port->p, &f, in->t_us);
    }
    tcu_link_telemetry(&port->s, &port->p, in->t_us, &port->tm);
    if (port->tm.current_fresh) {
        in->coil_current = v3_make(port->tm.coil_current_A[0], port->tm.coil_current_A[1],
                                   port->tm.coil_current_A[2]);
        in->valid |= ADCS_IN_TCU;
    } else {
        in->coil_current = v3_make(0.0f, 0.0f, 0.0f);
        in->valid &= ~(uint32_t)ADCS_IN_TCU;
    }
    if ((in->valid & ADCS_IN_WHEELS) == 0u && port->tm.speed_fresh) {
        in->wheel_speed = v3_make(port->tm.wheel_speed_rad_s[0], port->tm.wheel_speed_rad_s[1],
                                  port->tm.wheel_speed_rad_s[2]);
        in->valid |= ADCS_IN_WHEELS;
    }
}

void can_tcu_port_output(CanTcuPort *port, const AdcsCycleOutput *out)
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
    port->be->set_time(port->be, port->t_us);
    size_t n = tcu_link_cycle(&port->s, &port->p, port->t_us, pc, pw, out->mode, tx,
                              TCU_LINK_MAX_TX);
    for (size_t i = 0; i < n; i++) {
        if (port->be->send(port->be, &tx[i]) != CAN_BE_OK) {
            port->send_errors++;
        }
    }
}

void can_tcu_port_close(CanTcuPort *port)
{
    if (port->be != NULL) {
        port->be->close(port->be);
        port->be = NULL;
    }
}
