/** @file lcm_queue.h  @brief Queue depth of every LCM subscription of the host processes.
 *
 *  LCM queues at most 30 received messages per subscription by default and drops the oldest
 *  beyond that, silently.  A receiver descheduled on a loaded machine while a burst arrives
 *  (another run's or a forger's traffic beside the run's own) then loses the run's messages
 *  -- seen: a sim log missing cycle 0's telemetry and event.  The lockstep bounds the run's
 *  own traffic to one cycle's, so a deep queue only ever holds foreign bursts. */
#ifndef HOST_LCM_QUEUE_H
#define HOST_LCM_QUEUE_H

#include <lcm/lcm.h>

#define HOST_LCM_QUEUE_DEPTH 100000

/** sub with the deep queue (NULL passes through: the caller reports the failed subscribe). */
static inline lcm_subscription_t *host_lcm_deep(lcm_subscription_t *sub)
{
    if (sub) lcm_subscription_set_queue_capacity(sub, HOST_LCM_QUEUE_DEPTH);
    return sub;
}

#endif
