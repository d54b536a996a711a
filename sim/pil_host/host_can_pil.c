/* CAN path of the SIL firmware link when the firmware runs on its flight image: the board
 * runs the TCU link itself, so the frames are only carried -- the plant's TCU telemetry (on
 * the link's LCM, channel HOST_CH_CAN) to the board's USART2 before the sample, the board's
 * commands back to LCM before the answer.  Same interface as host_can.c (one of the two is
 * linked per executable). */
#include "bsp/host/host_can.h"

#include "adcs_can_frame_t.h"
#include "bsp/host/can_backend.h"
#include "pil_host/fw_backend_pil.h"

static CanBackend *g_be;
static uint64_t g_t_us; /* the cycle's time: the board's frames are stamped with it */

static void to_board(void *ctx, AdcsSensorInput *in)
{
    CanBackend *be = ctx;
    PilSerial *s = fwb_pil_serial();
    CanFrame f;
    int guard = 0;
    g_t_us = in->t_us;
    while (guard++ < 256 && be->recv(be, &f) == CAN_BE_FRAME) {
        if (s != NULL) (void)pil_serial_can_send(s, &f);
    }
}

static int from_board(void *ctx, const AdcsCycleOutput *out)
{
    (void)out;
    CanBackend *be = ctx;
    PilSerial *s = fwb_pil_serial();
    CanFrame f;
    int n = 0;
    be->set_time(be, g_t_us);
    while (s != NULL && pil_serial_can_recv(s, &f) == 1) {
        if (be->send(be, &f) == CAN_BE_OK) n++;
    }
    return n;
}

int host_can_attach(HostLink *hl, char *err, size_t errlen)
{
    g_be = can_lcm_attach(hl->lcm, HOST_CH_CAN, ADCS_CAN_FRAME_T_SENDER_ADCS, err, errlen);
    if (g_be) {
        g_be->run_id = hl->run_id;
        hl->can_rejected[0] = &g_be->rx_foreign;
        hl->can_rejected[1] = &g_be->rx_undecodable;
    }
    if (!g_be) return -1;
    hl->hook_ctx = g_be;
    hl->hook_input = to_board;
    hl->hook_output = from_board;
    return 0;
}

void host_can_detach(HostLink *hl)
{
    if (g_be) g_be->close(g_be);
    g_be = NULL;
    hl->can_rejected[0] = hl->can_rejected[1] = NULL;
    hl->hook_ctx = NULL;
    hl->hook_input = NULL;
    hl->hook_output = NULL;
}
