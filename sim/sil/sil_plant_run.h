/** @file sil_plant_run.h  @brief The plant's run loop (the time authority): shared by the
 *  plant process (udpm, firmware in another process) and the single-process runner (memq,
 *  firmware's host link on the same LCM instance).
 */
#ifndef SIL_PLANT_RUN_H
#define SIL_PLANT_RUN_H

#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "sil/sil_lockstep.h"
#include "sil/sil_plant_backend.h"

typedef struct {
    const char *out_dir;     /**< sil_sim.lcmlog, sil.csv, run_stats.json go here; NULL = none */
    const char *scenario;    /**< name for the stats file */
    const char *transport;   /**< "udpm", "memq" or "direct" (adcs_sil1: no bus, lcm NULL) */
    int         csv_every;   /**< CSV row (and truth message) every N cycles */
    int         progress;    /**< progress lines on stderr */
    int         sim_log;     /**< write the sim-time LCM log */
    int         sim_log_every; /**< the lockstep exchange (sample, CAN frames, answer) of
                                    every N-th cycle in the sim log; telemetry, events and
                                    truth at their own rates; 1 = every cycle */
    int         can;         /**< coils and wheels through CAN frames and the TCU model */
    int         truth_att;   /**< give the firmware the true q_BO (ADCS_IN_ATT_EXT) */
    const double *fw_wall_s; /**< single process: the firmware's wall time, for the stats */
    int         offload_records; /**< single process: CSV and log written by a helper
                                      process (sil_record_offload_start) */
} SilRunOptions;

#define SIL_MAX_TRANSITIONS 64

typedef struct {
    double   sim_time_s, wall_time_s, real_time_factor;
    uint64_t cycles, plant_steps, republish, duplicate;
    double   wall_exchange_s;  /**< wall time inside lockstep exchanges (publish .. answer) */
    double   wall_plant_s;     /**< wall time integrating the plant */
    double   wall_sensors_s;   /**< wall time in the plant's sensor models (the sample) */
    /* over every cycle (the CSV only holds every csv_every-th) */
    double   max_abs_pwm;        /**< [-] largest |PWM duty| commanded */
    double   max_abs_voltage_V;  /**< [V] largest |wheel voltage| commanded */
    /* Rejected messages, by channel SIL_REJ_*: another run's identifier (or forged), and
     * undecodable; none is flown or written into the sim log.  Any of them (or any the
     * firmware reports rejecting) makes the run fail with SIL_EXIT_PROTOCOL. */
    uint64_t foreign[4], undecodable[4];
    int32_t  fw_rejected;  /**< the firmware's own count (ADCS_SENSORS, CAN_TCU) */
    int      n_mode_transitions;
    struct { double t_s; int from, to; } mode_tr[SIL_MAX_TRANSITIONS]; /**< the first ones */
} SilRunStats;

enum { SIL_REJ_CYCLE, SIL_REJ_EVENT, SIL_REJ_TLM, SIL_REJ_CAN };
#define SIL_REJ_CHANNELS {"ADCS_CYCLE", "ADCS_EVENT", "ADCS_TLM", "CAN_TCU"}

/** Runs the whole scenario.  Returns SIL_EXIT_* with a message in err on failure; what was
 *  recorded until then is flushed and kept.  stop (the caller's SIGINT/SIGTERM flag): the
 *  run blocks both signals while it runs and looks for a pending one every 64 cycles (no
 *  wait or write is ever interrupted); one pending, or *stop set, stops it at that cycle
 *  boundary with SIL_EXIT_SIGNAL, *stop = the signal and the outputs complete up to the last
 *  whole cycle.  The caller's handler runs when the mask is restored, before the return. */
/** Direct transport (lcm NULL in sil_plant_run): a message of the in-process firmware (its
 *  answer, events, telemetry), in the order a bus would deliver them. */
void sil_plant_run_receive(const char *channel, const void *data, unsigned len);

int sil_plant_run(lcm_t *lcm, const SilRunParams *run, const SilLockstepParams *lp,
                  const SilRunOptions *opt, volatile int *stop, SilRunStats *st, char *err,
                  size_t errlen);

#endif
