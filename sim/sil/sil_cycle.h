/** @file sil_cycle.h  @brief The arithmetic of one lockstep cycle of the plant's run loop
 *  (sil_plant_run.c), kept apart from its LCM and file I/O: the cycle plan, the coils' on
 *  steps, the TCU's mean coil current, and the CSV row's means over its cycles.
 */
#ifndef SIL_CYCLE_H
#define SIL_CYCLE_H

#include <stdint.h>

/** The run in whole firmware cycles and plant steps. */
typedef struct {
    long    n_sub;     /**< plant steps per firmware cycle */
    long    n_cycles;  /**< firmware cycles in the run */
    int64_t period_us; /**< [us] firmware cycle */
} SilCyclePlan;

/** 0, or -1 when fw_period_s is not a whole number (>= 1) of plant_dt_s or the run is
 *  shorter than one firmware period (plan untouched). */
int sil_cycle_plan(double fw_period_s, double plant_dt_s, double duration_s, SilCyclePlan *plan);

/** Whether plant step i (from the cycle start, steps of dt_s) lies inside the coils'
 *  commanded on-time on_s: the TCU stops them at on_s (1e-9 s: the float on-time's rounding
 *  does not add a step). */
int sil_coil_step_on(long i, double dt_s, double on_s);

/** Mean coil current over the on-time: trapezoid over the plant steps, as the TCU's
 *  telemetry reports it. */
typedef struct {
    double i_prev_A[3]; /**< [A] current at the end of the last step counted */
    double sum_A[3];    /**< [A] sum of the steps' trapezoid means */
    long   n;           /**< steps counted */
} SilCoilMean;

/** Starts a cycle's mean with the current at its start. */
void sil_coil_mean_start(SilCoilMean *cm, const double i0_A[3]);
/** Adds one on-step ending with current i_A. */
void sil_coil_mean_add(SilCoilMean *cm, const double i_A[3]);
/** [A] the mean of axis j, 0 when the coils stayed off. */
double sil_coil_mean_A(const SilCoilMean *cm, int j);

/** A CSV row's firmware columns: means over the cycles since the previous row. */
typedef struct {
    double m[3], pwm[3], u[3], i[3];
    int    n;
} SilRowMeans;

/** Adds one cycle's commands (dipole [A*m^2], PWM duty, wheel voltage [V]) and its mean
 *  coil current [A]. */
void sil_row_add(SilRowMeans *r, const float m[3], const float pwm[3], const float u[3],
                 const double i_A[3]);
/** The means (into m, pwm, u as float like the commands, i as double), then starts over.
 *  Needs at least one cycle added. */
void sil_row_take(SilRowMeans *r, float m[3], float pwm[3], float u[3], double i_A[3]);

#endif
