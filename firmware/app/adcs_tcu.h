/** @file adcs_tcu.h  @brief The TCU port: the cycle's I/O (hal/adcs_io.h) through the torquer
 *  control unit (coils and wheels) over CAN, on a frame send/receive pair of the AdcsHal
 *  kind (AdcsCanSendFn / AdcsCanRecvFn with their ctx).
 *
 *  Each cycle, around the application:
 *      adcs_tcu_input(&tcu, recv, ctx, &in);    // drain frames, coil_current, ADCS_IN_TCU
 *      adcs_app_cycle(&app, &in, &out);
 *      adcs_tcu_output(&tcu, send, ctx, &out);  // coil duty/on-time, wheel volts -> frames
 *  adcs_app_step_hal does exactly this when the HAL has can_send and can_recv (the state is
 *  then AdcsApp.tcu); the SIL firmware process does it through the host adapter
 *  firmware/bsp/host/can_tcu_port.c over a CanBackend.  One definition for both.
 *
 *  Frames: the link manager (firmware/proto/tcu_link.h) over the tcu.dbc codec; every bad
 *  frame is rejected and counted there, a silent or faulty unit gets the all-off command
 *  after tlm_timeout_us.  Gate of the commands: out->valid != 0 and mode != SAFE passes the
 *  application's coil and wheel command, anything else sends the all-off command.
 *  No heap, no globals, float only; time only from the sample (in->t_us). */
#ifndef ADCS_TCU_H
#define ADCS_TCU_H

#include <stdbool.h>
#include <stdint.h>

#include "hal/adcs_hal.h"
#include "hal/adcs_io.h"
#include "proto/tcu_link.h"

/** Frames drained per cycle at most: a babbling bus cannot stall the cycle. */
#define ADCS_TCU_RX_MAX 256u

typedef struct {
    uint32_t cycles;       /**< adcs_tcu_output calls (0: the port never ran) */
    uint32_t rx_frames;    /**< frames the receive callback handed over */
    uint32_t rx_capped;    /**< cycles that stopped draining at ADCS_TCU_RX_MAX */
    uint32_t recv_errors;  /**< receive callback failures other than "none waiting" */
    uint32_t send_errors;  /**< frames the send callback refused */
} AdcsTcuCounters;

typedef struct {
    TcuLinkParams    p;    /**< link policy (adcs_tcu_init's defaults) */
    TcuLinkState     s;    /**< link state and its counters (s.cnt) */
    TcuLinkTelemetry tm;   /**< after the last adcs_tcu_input */
    uint64_t         t_us; /**< [us] time of the current cycle (from the sample) */
    AdcsTcuCounters  cnt;
} AdcsTcu;

/** Link defaults with this port's policy: on-time cap 1 s (the app sets the on-time; the
 *  cap only catches a runaway value, the unit's own command timeout covers a silent
 *  firmware), no measurement-window blanking by the unit (the app keeps its own coils-off
 *  window), 300 ms telemetry timeout. */
void adcs_tcu_init(AdcsTcu *t);

/** Consumes every pending frame (at most ADCS_TCU_RX_MAX) stamped in->t_us; writes
 *  coil_current and the ADCS_IN_TCU bit (zero and clear when the unit's current is not
 *  fresh), and wheel_speed with ADCS_IN_WHEELS when the sample has no valid tachometers of
 *  its own and the unit's speeds are fresh. */
void adcs_tcu_input(AdcsTcu *t, AdcsCanRecvFn recv, void *ctx, AdcsSensorInput *in);

/** Sends this cycle's frames (sync, coil command, a queued control, wheel voltages,
 *  heartbeat) at the time of the last adcs_tcu_input.  Returns ADCS_OK, or the first status
 *  the send callback refused a frame with (every refusal counted in cnt.send_errors). */
AdcsStatus adcs_tcu_output(AdcsTcu *t, AdcsCanSendFn send, void *ctx, const AdcsCycleOutput *out);

/** The link passes the application's commands (unit alive, telemetry fresh, no unit fault
 *  in the mask) as of the last adcs_tcu_output. */
bool adcs_tcu_healthy(const AdcsTcu *t);

#endif
