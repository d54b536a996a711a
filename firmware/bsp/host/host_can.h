/** @file host_can.h  @brief Wires the CAN path to the torquer control unit into the SIL
 *  firmware link: frames on the link's own LCM instance (channel HOST_CH_CAN), so they keep
 *  their order with the lockstep messages; the coils are then commanded only by frames. */
#ifndef HOST_CAN_H
#define HOST_CAN_H

#include <stddef.h>

#include "bsp/host/host_link.h"

#define HOST_CH_CAN "CAN_TCU"

/** Attaches the TCU port to hl (and hl's LCM).  0, or -1 with a message in err. */
int  host_can_attach(HostLink *hl, char *err, size_t errlen);
void host_can_detach(HostLink *hl);

#endif
