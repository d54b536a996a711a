/** @file can_tcu_port.h  @brief The firmware host process's TCU port: the portable TCU port
 *  (firmware/app/adcs_tcu.h: the app's cycle I/O over the TCU link manager) on a host CAN
 *  backend.  This file only adapts the CanBackend to the port's send/receive callbacks.
 *
 *  In the firmware process, each cycle:
 *      can_tcu_port_input(&port, &in);    // drain CAN, fill coil_current, ADCS_IN_TCU
 *      fwb_cycle(&in, &out);              // the application
 *      can_tcu_port_output(&port, &out);  // coil duties/on-time, wheel voltages -> frames
 *  so the coils are commanded only through CAN frames.  With the LCM backend in lockstep,
 *  publish the frames before the cycle answer: the plant then has them before it
 *  integrates (LCM keeps one sender's order). */
#ifndef CAN_TCU_PORT_H
#define CAN_TCU_PORT_H

#include <stddef.h>

#include "hal/adcs_io.h"
#include "app/adcs_tcu.h"
#include "bsp/host/can_backend.h"

typedef struct {
    CanBackend *be;
    AdcsTcu     tcu;  /**< link parameters (tcu.p), state (tcu.s), telemetry (tcu.tm), counters */
} CanTcuPort;

/** Opens the backend (spec as can_backend_open) with default link parameters; 0 or -1. */
int  can_tcu_port_open(CanTcuPort *port, const char *spec, char *err, size_t errlen);
/** Uses an already opened backend (e.g. can_lcm_attach); takes ownership. */
void can_tcu_port_init(CanTcuPort *port, CanBackend *be);
/** adcs_tcu_input from the backend: consumes every pending frame stamped in->t_us. */
void can_tcu_port_input(CanTcuPort *port, AdcsSensorInput *in);
/** adcs_tcu_output to the backend, its frames stamped with the input's time. */
void can_tcu_port_output(CanTcuPort *port, const AdcsCycleOutput *out);
void can_tcu_port_close(CanTcuPort *port);

#endif
