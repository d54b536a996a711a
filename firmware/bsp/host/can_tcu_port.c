/* Firmware host process TCU port (see can_tcu_port.h): a CanBackend behind the portable
 * port's frame callbacks. */
#include "bsp/host/can_tcu_port.h"

#include <string.h>

static AdcsStatus be_send(void *ctx, const CanFrame *f)
{
    CanBackend *be = ctx;
    return be->send(be, f) == CAN_BE_OK ? ADCS_OK : ADCS_E_STATE;
}

static AdcsStatus be_recv(void *ctx, CanFrame *f)
{
    CanBackend *be = ctx;
    int r = be->recv(be, f);
    return r == CAN_BE_FRAME ? ADCS_OK : r == CAN_BE_NONE ? ADCS_E_STATE : ADCS_E_FRAME;
}

void can_tcu_port_init(CanTcuPort *port, CanBackend *be)
{
    memset(port, 0, sizeof(*port));
    port->be = be;
    adcs_tcu_init(&port->tcu);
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
    adcs_tcu_input(&port->tcu, be_recv, port->be, in);
}

void can_tcu_port_output(CanTcuPort *port, const AdcsCycleOutput *out)
{
    port->be->set_time(port->be, port->tcu.t_us);
    (void)adcs_tcu_output(&port->tcu, be_send, port->be, out); /* refusals: tcu.cnt.send_errors */
}

void can_tcu_port_close(CanTcuPort *port)
{
    if (port->be != NULL) {
        port->be->close(port->be);
        port->be = NULL;
    }
}
