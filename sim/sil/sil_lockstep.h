/** @file sil_lockstep.h  @brief Plant side of the lockstep (see sil_proto.h): publish one
 *  sensor sample, wait for the firmware's answer with the same sequence number, re-publish
 *  on silence, fail after a bounded wall-clock wait.  No allocation per message: the sample
 *  is encoded once into a fixed buffer; answers are decoded into the struct.
 */
#ifndef SIL_LOCKSTEP_H
#define SIL_LOCKSTEP_H

#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "adcs_cycle_output_t.h"
#include "adcs_sensor_sample_t.h"

#define SIL_MSG_MAX 4096

typedef struct {
    int    retry_ms;        /**< [ms] re-publish the sample after this long without answer */
    double timeout_s;       /**< [s] wall-clock bound on waiting for one answer */
    double first_timeout_s; /**< [s] the same for seq 0 (firmware process start-up) */
    int    memq;            /**< 1: LCM memq:// in one process.  The lockstep subscribes to
                                 its own sample, so the sample is always queued and the
                                 handle calls until it is delivered need no select(). */
    int64_t run_id;         /**< the run's identifier: in every sample; an answer without it
                                 (another run's, forged) is rejected and counted */
    const uint32_t *answers_published; /**< memq, optional: the in-process firmware's
                                 count of answers it published; while it is ahead of the
                                 answers dispatched to us, one is queued: no poll() either */
    void (*direct)(void *ctx, const void *data, int len); /**< direct transport (no LCM):
                                 hands the encoded sample to the in-process firmware, whose
                                 answer comes back through sil_lockstep_answer() */
    void  *direct_ctx;
    int  (*stop_pending)(void); /**< optional: the stop signal pending (0 = none), asked
                                 while an answer is late -- a hung firmware must not keep a
                                 Ctrl-C waiting for the timeout (the caller blocks SIGINT) */
} SilLockstepParams;

typedef struct {
    lcm_t *lcm;
    SilLockstepParams p;
    int32_t want_seq;                 /**< seq of the sample in flight */
    int     have_answer;              /**< answer for want_seq received */
    int32_t aux_seen;                 /**< CAN frames seen for want_seq */
    adcs_cycle_output_t answer;
    uint8_t answer_raw[SIL_MSG_MAX];  /**< answer's encoded bytes (for the sim-time log) */
    int     answer_len;
    uint8_t sample_raw[SIL_MSG_MAX];
    int     sample_len;
    /* statistics */
    uint64_t n_exchanges, n_republish, n_duplicate, n_bad;
    uint64_t n_foreign;               /**< answers with another run's identifier: rejected */
    int32_t  fw_rejected;             /**< the firmware's own count (last answer's n_rejected) */
    int32_t  protocol_error_seq;      /**< >= 0: an answer from the future arrived */
    int      stop_signal;             /**< the signal that ended a wait (SIL_EXIT_SIGNAL) */
    int      sample_delivered;        /**< memq: the sample in flight was dispatched */
    uint32_t answers_seen;            /**< every message dispatched on the answer channel */
    lcm_subscription_t *sub, *sub_self;
} SilLockstep;

void sil_lockstep_params_default(SilLockstepParams *p);
/** Subscribes to the answer channel.  Returns 0, or -1 with a message in err. */
int  sil_lockstep_init(SilLockstep *ls, lcm_t *lcm, const SilLockstepParams *p,
                       char *err, size_t errlen);
void sil_lockstep_fini(SilLockstep *ls);
/** One exchange: publish s (its seq must be the next one), wait for the answer.
 *  Returns SIL_EXIT_OK and the answer in *out, or SIL_EXIT_TIMEOUT / SIL_EXIT_PROTOCOL /
 *  SIL_EXIT_FAIL with a message in err that names the seq, the simulated time and the wait. */
int  sil_lockstep_exchange(SilLockstep *ls, const adcs_sensor_sample_t *s,
                           adcs_cycle_output_t *out, char *err, size_t errlen);
/** The same in two halves: publish (the encoded sample is then in ls->sample_raw) ... */
int  sil_lockstep_publish(SilLockstep *ls, const adcs_sensor_sample_t *s, char *err,
                          size_t errlen);
/** ... and wait for the answer (re-publishing, bounded). */
int  sil_lockstep_wait(SilLockstep *ls, const adcs_sensor_sample_t *s,
                       adcs_cycle_output_t *out, char *err, size_t errlen);
/** Publish the end-of-run sample (FLAG_END) a few times; no answer expected. */
void sil_lockstep_send_end(SilLockstep *ls, int64_t t_us, int32_t seq);
/** For the CAN frame path: call once per frame received for the cycle in flight. */
void sil_lockstep_note_frame(SilLockstep *ls, int32_t seq);
/** Direct transport: an encoded answer from the in-process firmware. */
void sil_lockstep_answer(SilLockstep *ls, const void *data, int len);
/** Wall clock [s], monotonic. */
double sil_wall_s(void);

#endif
