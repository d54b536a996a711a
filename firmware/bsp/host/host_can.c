/* CAN path of the SIL firmware link; see host_can.h. */
#include "bsp/host/host_can.h"

#include <stdio.h>

#include "adcs_can_frame_t.h"
#include "bsp/host/can_backend.h"
#include "bsp/host/can_tcu_port.h"

static CanTcuPort g_port;

static void port_input(void *ctx, AdcsSensorInput *in)
{
    can_tcu_port_input(ctx, in);
}

static int port_output(void *ctx, const AdcsCycleOutput *out)
{
    CanTcuPort *port = ctx;
    uint32_t before = port->be->tx_frames;
    can_tcu_port_output(port, out);
    return (int)(port->be->tx_frames - before);
}

int host_can_attach(HostLink *hl, char *err, size_t errlen)
{
    CanBackend *be = can_lcm_attach(hl->lcm, HOST_CH_CAN, ADCS_CAN_FRAME_T_SENDER_ADCS, err,
                                    errlen);
    if (!be) return -1;
    be->run_id = hl->run_id; /* set hl->run_id before attaching */
    hl->can_rejected[0] = &be->rx_foreign;
    hl->can_rejected[1] = &be->rx_undecodable;
    can_tcu_port_init(&g_port, be);
    hl->hook_ctx = &g_port;
    hl->hook_input = port_input;
    hl->hook_output = port_output;
    return 0;
}

void host_can_detach(HostLink *hl)
{
    if (hl->hook_ctx) can_tcu_port_close(&g_port);
    hl->can_rejected[0] = hl->can_rejected[1] = NULL;
    hl->hook_ctx = NULL;
    hl->hook_input = NULL;
    hl->hook_output = NULL;
}
