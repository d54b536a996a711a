/** @file can_tcu_port.h  @brief The firmware host process's TCU port: the app's cycle I/O
 *  (hal/adcs_io.h) over the TCU link manager and a host CAN backend.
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
#include "bsp/host/can_backend.h"
#include "proto/tcu_link.h"

typedef struct {
    CanBackend     *be;
    TcuLinkParams   p;
    TcuLinkState    s;
    TcuLinkTelemetry tm;    /**< after the last can_tcu_port_input */
    uint64_t        t_us;   /**< [us] time of the current cycle (from the sensor input) */
    uint32_t        send_errors;
} CanTcuPort;

/** Opens the backend (spec as can_backend_open) with default link parameters; 0 or -1. */
int  can_tcu_port_open(CanTcuPort *port, const char *spec, char *err, size_t errlen);
/** Uses an already opened backend (e.g. can_lcm_attach); takes ownership. */
void can_tcu_port_init(CanTcuPort *port, CanBackend *be);
/** Consumes every pending frame stamped in->t_us; writes coil_current (and wheel_speed if
 *  the wheel tachometers are not otherwise valid) and the ADCS_IN_TCU bit into in. */
void can_tcu_port_input(CanTcuPort *port, AdcsSensorInput *in);
/** Sends this cycle's frames: pwm_duty for coil_on_time_s when coil_enable, wheel_voltage
 *  when wheel_enable.  SAFE mode or out->valid == 0 sends the all-off command.  Link
 *  parameters (port->p) default to: on-time cap 1 s, no measurement-window blanking (the
 *  app keeps its own coils-off window), 300 ms telemetry timeout. */
void can_tcu_port_output(CanTcuPort *port, const AdcsCycleOutput *out);
void can_tcu_port_close(CanTcuPort *port);

#endif
