/** @file sensors.h
 *  @brief Sensor handling: input validation with per-reason counters, magnetometer
 *  calibration + low-pass, gyro filtering, and the coils-off magnetometer window.
 *
 *  Validation order (the first failing reason is counted, the sample is rejected):
 *  validity flag from the driver -> time stamp (must advance) -> NaN/Inf -> range ->
 *  frozen (bit-identical to the previous reading more than max_repeats times in a row:
 *  a stuck device or a driver re-serving an old register; a real sensor's noise moves
 *  the last bits).
 *  A rejected sample leaves the filter state untouched; a time gap longer than
 *  max_gap_s (or the first sample after reset) re-primes the filter with the sample
 *  instead of blending it, and raises `gap` so derivative users (B-dot) re-prime too.
 *
 *  Magnetometer model inverted here: raw = S^-1 b_true + bias, so
 *  b_cal_B = S (raw - bias); S is the scale/misalignment matrix from ground calibration.
 *  Low-pass: y += a (x - y), a = dt / (tau + dt) (first-order, backward Euler; tau = 0
 *  passes the sample through).
 *
 *  Coils-off window: a magnetic period (period_s, one or several firmware cycles) starts
 *  with a clean magnetometer sample; the coils are then driven for
 *  on = min(on_frac_max * period, period - settle) and are off for the rest, so the next
 *  sample is taken at least settle_s after switch-off (coil current decay, ~5 L/R, plus
 *  the sensor's own sampling time) and the coils' own field does not reach the reading.
 *  With period = cycle the window lies inside every cycle; with period = N cycles the
 *  coils are on for whole cycles 0..k and off for the last ones (10 Hz wheels, 1 Hz coils).
 */
#ifndef ADCS_SENSORS_H
#define ADCS_SENSORS_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

/** Rejection counters, one per reason; `accepted` counts the good samples. */
typedef struct {
    uint32_t accepted;
    uint32_t invalid_flag; /**< driver did not set the validity bit */
    uint32_t stale;        /**< time stamp did not advance */
    uint32_t nonfinite;    /**< NaN or Inf in a component */
    uint32_t range;        /**< component or norm outside the physical range */
    uint32_t frozen;       /**< reading repeated bit for bit beyond max_repeats */
    uint32_t gaps;         /**< accepted after a gap (filter re-primed) */
    uint32_t jump;         /**< magnetometer: a change the body rate cannot explain (spike) */
} SensCounters;

/** Validation limits of one vector sensor. */
typedef struct {
    float max_abs;   /**< [unit] largest accepted |component| */
    float min_norm;  /**< [unit] smallest accepted norm (0 = no check) */
    float max_gap_s; /**< [s] time between accepted samples beyond which the filter re-primes */
    uint32_t max_repeats; /**< identical consecutive readings tolerated (0 = no check) */
} SensCheckParams;

/** Frozen-reading tracker, one per sensor. */
typedef struct {
    Vec3f    last;
    uint32_t repeats;
    bool     have;
    bool     hold;   /**< the caller's word that nothing could change the next reading (a
                          rate with no torque acting): a repeat then neither counts nor
                          resets -- it is no evidence of a frozen sensor */
} SensRepeat;

/** Validate one vector sample; counts the reason and returns ADCS_OK / ADCS_E_INVALID /
 *  ADCS_E_STALE / ADCS_E_NONFINITE / ADCS_E_RANGE (also for a frozen reading).
 *  `have_prev` and `t_prev_us` give the time of the last accepted sample; rep (may be
 *  NULL) tracks repeated readings. */
AdcsStatus sens_check_vec(const SensCheckParams *p, SensCounters *c, Vec3f x, bool flag,
                          uint64_t t_us, bool have_prev, uint64_t t_prev_us, SensRepeat *rep);

/** First-order low-pass gain a = dt / (tau + dt), in [0, 1]. */
float sens_lpf_gain(float dt_s, float tau_s);

/* ---------------------------------------------------------------- magnetometer */
typedef struct {
    SensCheckParams check; /**< on the raw reading [T] */
    Vec3f bias_B;          /**< [T] hard-iron / offset */
    Mat3f scale_B;         /**< [-] scale and misalignment S: b = S (raw - bias) */
    float tau_s;           /**< [s] low-pass time constant */
    float jump_T;          /**< [T] spike check: largest change from the last accepted sample,
                                after rotating it by the gyro rate (0 = no check) */
    float jump_rate;       /**< [rad/s] ... plus |b| dt times this (field rotation along the
                                orbit, gyro error) */
    uint32_t jump_max;     /**< consecutive spikes after which the new level is accepted (a
                                real step, e.g. a new residual dipole, must not blind the sensor) */
} MagProcParams;

typedef struct {
    Vec3f    b_B;       /**< [T] calibrated, filtered field (output) */
    Vec3f    b_cal_B;   /**< [T] calibrated, unfiltered (last accepted) */
    uint64_t t_us;      /**< [us] time of the last accepted sample */
    bool     primed;    /**< false until the first accepted sample after reset */
    bool     valid;     /**< the last sample was accepted */
    bool     gap;       /**< the last accepted sample re-primed the filter */
    uint32_t jump_run;  /**< consecutive samples refused by the spike check */
    SensRepeat rep;
    SensCounters cnt;
} MagProcState;

AdcsStatus mag_proc_params_check(const MagProcParams *p);
void       mag_proc_reset(MagProcState *s);
/** Process one raw reading.  On rejection `valid` is false and b_B keeps the last value.
 *  No body rate is known here: the spike check is skipped (mag_proc_update_rate has it). */
AdcsStatus mag_proc_update(MagProcState *s, const MagProcParams *p, Vec3f raw_B, bool flag,
                           uint64_t t_us);
/** The same with the body rate omega_B [rad/s] (omega_ok: it is this cycle's accepted gyro
 *  rate): a reading that differs from the last accepted one, carried forward by the body's
 *  rotation, by more than jump_T + |b| jump_rate dt is a spike (counted in cnt.jump) --
 *  attitude-independent, so it needs neither the field model nor the estimator.  Without a
 *  rate, after a gap, or when jump_T = 0 the check is skipped. */
AdcsStatus mag_proc_update_rate(MagProcState *s, const MagProcParams *p, Vec3f raw_B, bool flag,
                                uint64_t t_us, Vec3f omega_B, bool omega_ok);

/* ---------------------------------------------------------------- gyro */
typedef struct {
    SensCheckParams check; /**< on the raw rate [rad/s] */
    Vec3f bias_B;          /**< [rad/s] ground-calibrated bias (the estimator tracks drift) */
    float tau_s;           /**< [s] low-pass time constant */
} GyroProcParams;

typedef struct {
    Vec3f    omega_B;  /**< [rad/s] bias-corrected, filtered body rate (output) */
    uint64_t t_us;
    bool     primed;
    bool     valid;
    bool     gap;
    SensRepeat rep;
    SensCounters cnt;
} GyroProcState;

AdcsStatus gyro_proc_params_check(const GyroProcParams *p);
void       gyro_proc_reset(GyroProcState *s);
AdcsStatus gyro_proc_update(GyroProcState *s, const GyroProcParams *p, Vec3f raw_B, bool flag,
                            uint64_t t_us);
/** Whether a torque acted on the body since the last reading (the caller's actuators): without
 *  one a torque-free spin's rate may stay bit-identical, so repeats do not count as frozen
 *  (a noise-free gyro in SAFE would otherwise be declared lost). */
void       gyro_proc_torqued(GyroProcState *s, bool torqued);

/* ---------------------------------------------------------------- coils-off window */
typedef struct {
    float period_s;    /**< [s] magnetic period (>= the firmware cycle) */
    float settle_s;    /**< [s] coils-off time needed before the magnetometer sample */
    float on_frac_max; /**< [-] largest fraction of the period the coils may be on */
} CoilWindowParams;

AdcsStatus coil_window_params_check(const CoilWindowParams *p);
/** Coil on-time [s] for one period: min(on_frac_max * period, period - settle), >= 0. */
float coil_window_on_time(const CoilWindowParams *p);
/** True when a sample taken dt_s after the period start is in the clean (coils-off,
 *  settled) part of the period, given the on-time used in that period. */
bool coil_window_sample_clean(const CoilWindowParams *p, float on_time_s, float dt_s);
/** On-time [s] inside firmware cycle `phase` (0 = the cycle that starts the magnetic
 *  period) of length cycle_s: the part of [0, on) that falls in [phase, phase+1) cycle_s. */
float coil_window_cycle_on_time(const CoilWindowParams *p, float cycle_s, uint32_t phase);

#endif
