/** @file sil_plant_backend.h  @brief What the SIL plant process integrates.  One
 *  implementation is linked per executable: sil_plant_backend.c (the real plant, sim/plant)
 *  or a test-only stand-in (tests/e2e/standin_plant.c, never used by `make sil`).
 */
#ifndef SIL_PLANT_BACKEND_H
#define SIL_PLANT_BACKEND_H

#include <stddef.h>
#include <stdint.h>

#include <lcm/lcm.h>

#include "adcs_cycle_output_t.h"
#include "adcs_sensor_sample_t.h"
#include "adcs_truth_t.h"

typedef struct {
    double   duration_s;   /**< [s] simulated run length */
    double   fw_period_s;  /**< [s] firmware cycle (lockstep exchange) period, default 0.1 */
    double   plant_dt_s;   /**< [s] plant integration step, default 0.01 */
    uint64_t seed;         /**< noise seed */
    double   detumble_threshold_rad_s; /**< [rad/s] |omega_BO| switch threshold, for summaries */
} SilRunParams;

/** Overrides from the command line; a negative value (or has_seed = 0) keeps the scenario's. */
typedef struct {
    double   duration_s;
    int      has_seed;
    uint64_t seed;
} SilRunOverrides;

/** Parse the scenario, apply the overrides, initialise the plant at t = 0.  Returns 0, or -1
 *  with a message naming file, line and key in err.  Nothing is left half-configured. */
int  silp_open(const char *scenario_path, const SilRunOverrides *ov, SilRunParams *run,
               char *err, size_t errlen);
/** Sensor sample at the current plant time (fills everything except seq and flags). */
void silp_sample(adcs_sensor_sample_t *s);
/** Apply one firmware cycle's commands (coil duties, wheel voltages). */
void silp_apply(const adcs_cycle_output_t *o);
/** Switch the coils off until the next silp_apply (the end of the commanded on-time:
 *  the TCU's automatic stop, which gives the firmware its coils-off measurement window). */
void silp_coils_off(void);
/** Integrate one plant step (plant_dt_s).  Returns 0, or -1 with a message in err. */
int  silp_step(char *err, size_t errlen);
/** [A] true coil currents now (the stand-in TCU averages them over the on-time). */
void silp_coil_current(double i_A[3]);
/** Ground truth at the current plant time. */
void silp_truth(adcs_truth_t *t);
/** CAN path: the TCU model on channel SIL_CH_CAN of lcm decodes the firmware's frames and
 *  drives coils and wheels (silp_apply/silp_coils_off then leave them alone).  0, or -1
 *  with a message (the stand-in plant has no TCU). */
int  silp_can_attach(lcm_t *lcm, int64_t run_id, char *err, size_t errlen);
/** Per firmware cycle at t_s, after silp_sample and before the sample goes out: frames the
 *  firmware sends this cycle are stamped t_s, and with telemetry != 0 the TCU model steps and
 *  sends its telemetry frames for this cycle (stamped t_s). */
void silp_can_cycle(double t_s, int telemetry);
/** Single-process runs: compute the orbit/field knots ahead in a helper process on the
 *  second core (sil_field_ahead.h; same results).  0, or -1 with a message.  Stopped by
 *  silp_close. */
int  silp_field_ahead(char *err, size_t errlen);
/** Knots taken from the helper, and computed by the plant itself (0, 0 if not started). */
void silp_field_ahead_stats(unsigned long *ahead, unsigned long *own);
/** Environment torques over the run: *on gets bit 0 for SRP, bit 1 for drag (0: neither on,
 *  the rest untouched); the largest |torque| of each [N m] and the smallest lit fraction. */
void silp_env_stats(int *on, double *max_srp_Nm, double *max_aero_Nm, double *min_lit);
/** A ground-stand run (stand.enabled): what its figures need, as the members of a JSON
 *  object written into buf (the run's stats) -> 1; 0 (buf untouched) when not a stand. */
int  silp_stand_json(char *buf, size_t n);
const char *silp_name(void);  /**< "plant" or "standin" */
void silp_close(void);

#endif
