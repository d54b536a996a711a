/** @file tcu_lcm.h  @brief The TCU model's end of the LCM-carried CAN channel (plant process).
 *
 *  Attaches to the plant's LCM instance; every adcs_can_frame_t from another sender on the
 *  channel goes to tcu_model_rx() at the time last given with tcu_lcm_set_time(); telemetry
 *  frames go out with sender TCU.  Per firmware cycle in the plant:
 *      tcu_lcm_set_time(&e, t);  ... lcm_handle() as the lockstep does anyway ...
 *      n = tcu_model_step(e.model, t, &meas, out, 8);  tcu_lcm_publish(&e, out, n);
 *  and tcu_plant_apply() before every plant step. */
#ifndef SIM_TCU_LCM_H
#define SIM_TCU_LCM_H

#include <lcm/lcm.h>

#include "adcs_can_frame_t.h"
#include "tcu/tcu_model.h"

typedef struct {
    lcm_t    *lcm;
    TcuModel *model;
    char      channel[64];
    double    t_s;       /**< [s] plant time stamped on frames handled now */
    int32_t   seq;
    uint32_t  rx_frames, rx_bad, tx_frames;
    int64_t   run_id;    /**< stamped on sent frames; received frames without it (another
                              run's, forged) are dropped and counted in rx_foreign */
    uint32_t  rx_foreign, rx_undecodable;
    lcm_subscription_t *sub;
} TcuLcm;

/** 0, or -1 (bad arguments / subscription failed).  run_id is 0 after it: set it next. */
int  tcu_lcm_attach(TcuLcm *e, lcm_t *lcm, const char *channel, TcuModel *model);
void tcu_lcm_set_time(TcuLcm *e, double t_s);
/** Publishes n frames; returns how many were published. */
size_t tcu_lcm_publish(TcuLcm *e, const TcuSimFrame *f, size_t n);
void tcu_lcm_detach(TcuLcm *e);

#endif
