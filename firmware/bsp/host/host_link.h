/** @file host_link.h  @brief Firmware side of the SIL lockstep over LCM: the host
 *  implementation of the firmware's sensor, time and actuator boundary.
 *
 *  The firmware's only clock is the plant's sample (t_us); nothing here reads the host clock
 *  except the silence watchdog of the process main.  On each sample with a new seq it runs
 *  exactly one cycle (fwb_cycle) and answers on ADCS_CYCLE; a repeated seq (the plant
 *  re-published because our answer was lost or late) is answered from the cache without
 *  running the cycle again; an older seq is ignored.  All counted.
 *  Telemetry counters[] slots: fwb_health_name(i) (the firmware's own counters).
 *  Works over any LCM provider: udpm:// between processes, memq:// inside one process.
 */
#ifndef HOST_LINK_H
#define HOST_LINK_H

#include <stdint.h>

#include <lcm/lcm.h>

#include "adcs_cycle_output_t.h"
#include "adcs_sensor_sample_t.h"
#include "hal/adcs_io.h"

/* Same values as sim/sil/sil_proto.h (checked by the single-process runner). */
#define HOST_CH_SENSORS "ADCS_SENSORS"
#define HOST_CH_CYCLE   "ADCS_CYCLE"
#define HOST_CH_EVENT   "ADCS_EVENT"
#define HOST_CH_TLM     "ADCS_TLM"

#define HOST_MSG_MAX 4096
#define HOST_TIMING_EVERY 8 /* fw_wall_s: cycles with seq % 8 == 1, times 8 */

typedef struct {
    lcm_t   *lcm;
    int64_t  run_id;           /**< the run's identifier: every sample must carry it (others
                                    are rejected and counted), every message sent carries it.
                                    Set after host_link_init, before the CAN attach. */
    int32_t  tlm_every;        /**< telemetry every N cycles (by seq); 0 = never */
    int32_t  drop_every;       /**< fault injection: withhold the first answer to every Nth
                                    seq (the plant must re-publish); 0 = off */
    int32_t  dup_every;        /**< fault injection: send every Nth answer twice; 0 = off */
    int32_t  last_seq;         /**< -1 before the first sample */
    int      ended;            /**< FLAG_END received */
    int      cycles_since_poll;/**< for the process main's watchdog */
    uint8_t  last_mode;
    int      have_mode;
    uint8_t  answer_raw[HOST_MSG_MAX];
    int      answer_len;
    AdcsSensorInput in;
    AdcsCycleOutput out;
    /* Optional CAN path to the torquer control unit (fw_host_main --can): called around
     * each cycle; hook_output returns the number of frames it sent (reported to the plant
     * in n_can_frames, published before the answer). */
    void    *hook_ctx;
    void   (*hook_input)(void *ctx, AdcsSensorInput *in);
    int    (*hook_output)(void *ctx, const AdcsCycleOutput *out);
    /* counters */
    int32_t  n_cycles, n_repeat, n_stale, n_gap, n_bad, n_dropped;
    int32_t  n_foreign;   /**< samples with another run's identifier (or forged), rejected */
    int32_t  n_undecodable; /**< messages on ADCS_SENSORS that do not decode, rejected */
    const uint32_t *can_rejected[2]; /**< CAN path: the backend's foreign / undecodable
                                       frame counts (NULL without CAN) */
    int32_t  n_no_answer; /**< cycles the firmware backend could not answer (fwb_cycle -1) */
    uint32_t n_answers_published; /**< every publish on ADCS_CYCLE (the single-process
                                       lockstep reads it to know an answer is queued) */
    double   fw_wall_s;        /**< [s] wall time inside fwb_cycle (benchmark only; measured
                                    on every HOST_TIMING_EVERY-th cycle and scaled) */
    lcm_subscription_t *sub;
    /* Direct transport (adcs_sil1 --transport direct): no LCM instance; the plant hands each
     * sample to host_link_deliver and every message the link sends goes to publish, in the
     * order a bus would deliver it (event, telemetry, answer). */
    void   (*publish)(void *ctx, const char *channel, const void *data, unsigned len);
    void    *publish_ctx;
} HostLink;

/** lcm NULL: the direct transport (no subscription; set publish before the first sample). */
int  host_link_init(HostLink *hl, lcm_t *lcm, int32_t tlm_every);
/** One encoded sample, as the sensor channel's handler takes it (direct transport). */
void host_link_deliver(HostLink *hl, const void *data, int len);
/** Every message this link rejected: samples (n_foreign + n_undecodable) and CAN frames;
 *  reported to the plant in each answer (cycle_output_t.n_rejected). */
int32_t host_link_rejected(const HostLink *hl);
void host_link_fini(HostLink *hl);

#endif
