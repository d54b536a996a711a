/** @file sensors.h  @brief Sensor models of the plant, each with its own seeded noise stream
 *  and fault hooks: three-axis magnetometer, three-axis gyro, coarse sun sensor, wheel
 *  tachometers, coil current sense.
 *
 *  Pipeline of every sensor (per sample):
 *      truth -> scale/misalignment -> + bias (+ active bias jumps) -> + noise
 *            -> quantization (round to LSB) -> saturation (+-full scale)
 *            -> output faults (spike, stuck, NaN, dropout) -> value + validity flag.
 *  Noise is drawn only when a sample is taken, from the sensor's own Rng stream
 *  (rng_seed(scenario seed, SENSOR_STREAM_*)), so the stream of one sensor does not depend
 *  on how often any other is sampled.
 *
 *  Fault hooks (SensorFault, active for t_start <= t < t_start + duration):
 *    STUCK     output frozen at the last value delivered before the fault (validity too);
 *    DROPOUT   valid = false, output zeros (the device did not answer);
 *    NAN       output NaN with valid = true (a device that returns garbage: the firmware
 *              must catch it, not the driver);
 *    SPIKE     one sample only (the first at or after t_start): value[] added to the output,
 *              after saturation (a bus glitch, not a physical reading); duration ignored;
 *    BIAS_JUMP value[] added to the bias for the duration (physical: quantized, saturated);
 *    DRIFT     value[] (output unit per second) times the time since t_start added to the
 *              bias for the duration (a slowly growing bias: ageing, a magnetized part).
 *  Actuator faults (PlantConfig.coil_faults / wheel_faults / tcu_faults, same struct; value[k]
 *  != 0 selects axis k):
 *    OPEN      coil k open circuit: no current, no dipole (coil_faults);
 *    DEAD      wheel k motor stops responding: its drive is open, the wheel coasts
 *              (wheel_faults);
 *    SILENT    the torquer control unit sends nothing and drops every command (tcu_faults,
 *              value ignored; the SIL's CAN path);
 *    RESET     the unit reboots at t_start and is silent for the duration (tcu_faults).
 *  Several faults may overlap; precedence: dropout > NaN > stuck > spike.
 */
#ifndef SIM_SENSORS_H
#define SIM_SENSORS_H

#include <stdbool.h>
#include <stdint.h>

#include "plant/rng.h"

#define SENSOR_MAX_FAULTS 4

/** Rng stream ids (second argument of rng_seed). */
enum { SENSOR_STREAM_MAG = 1, SENSOR_STREAM_GYRO = 2, SENSOR_STREAM_SUN = 3,
       SENSOR_STREAM_WHEEL = 4, SENSOR_STREAM_COIL = 5 };

typedef enum {
    SENSOR_FAULT_NONE = 0,
    SENSOR_FAULT_STUCK = 1,
    SENSOR_FAULT_DROPOUT = 2,
    SENSOR_FAULT_NAN = 3,
    SENSOR_FAULT_SPIKE = 4,
    SENSOR_FAULT_BIAS_JUMP = 5,
    SENSOR_FAULT_DRIFT = 6,
    SENSOR_FAULT_OPEN = 7,
    SENSOR_FAULT_DEAD = 8,
    SENSOR_FAULT_SILENT = 9,
    SENSOR_FAULT_RESET = 10
} SensorFaultKind;

typedef struct {
    SensorFaultKind kind;
    double t_start_s;   /**< [s] plant time the fault starts */
    double duration_s;  /**< [s] how long it lasts (INFINITY = to the end) */
    double value[3];    /**< spike / bias-jump magnitude, in the sensor's output unit */
} SensorFault;

typedef struct {
    int         n;                         /**< number of configured faults */
    SensorFault f[SENSOR_MAX_FAULTS];
} SensorFaultList;

/** Per-sensor fault bookkeeping (what a stuck sensor holds, which spikes have fired). */
typedef struct {
    double held[3];                        /**< last delivered output */
    bool   held_valid;
    bool   have_held;
    bool   stuck_latched[SENSOR_MAX_FAULTS];
    double stuck_value[SENSOR_MAX_FAULTS][3];
    bool   stuck_valid[SENSOR_MAX_FAULTS];
    bool   spike_fired[SENSOR_MAX_FAULTS];
} SensorFaultState;

/* ---------------------------------------------------------------- magnetometer */
typedef struct {
    bool   enabled;
    double noise_T;                /**< [T] white noise, 1-sigma per axis per sample */
    double bias_T[3];              /**< [T] constant bias */
    double scale_misalign[3][3];   /**< [-] m = S (b + b_coil) + bias + noise; identity = ideal */
    double lsb_T;                  /**< [T] quantization step (0 = none) */
    double full_scale_T;           /**< [T] saturation (|output| per axis) */
    double coil_coupling_T_A[3][3];/**< [T/A] field the coils add at the sensor: b_coil = K i */
    SensorFaultList faults;
} MagParams;

typedef struct { Rng rng; SensorFaultState fs; } MagState;

/* ---------------------------------------------------------------- gyro */
typedef struct {
    bool   enabled;
    double arw_rad_sqrt_s;         /**< [rad/sqrt(s)] angle random walk N (= rad/s/sqrt(Hz)) */
    double bias_rad_s[3];          /**< [rad/s] constant (turn-on) bias */
    double bias_rw_rad_s_sqrt_s;   /**< [rad/s/sqrt(s)] rate random walk K of the bias */
    double bias_gm_sigma_rad_s;    /**< [rad/s] bias instability: first-order Gauss-Markov
                                        steady-state sigma (0 = off) */
    double bias_gm_tau_s;          /**< [s] its correlation time */
    double scale_misalign[3][3];   /**< [-] */
    double lsb_rad_s;              /**< [rad/s] quantization step (0 = none) */
    double full_scale_rad_s;       /**< [rad/s] saturation */
    SensorFaultList faults;
} GyroParams;

typedef struct {
    Rng    rng;
    double bias_rw[3];             /**< [rad/s] random-walk part of the bias */
    double bias_gm[3];             /**< [rad/s] Gauss-Markov part */
    bool   primed;                 /**< Gauss-Markov state drawn from its stationary law */
    SensorFaultState fs;
} GyroState;

/* ---------------------------------------------------------------- coarse sun sensor */
typedef struct {
    bool   enabled;
    double noise_rad;              /**< [rad] 1-sigma angular noise per perpendicular axis */
    double boresight_B[3];         /**< [-] centre of the field of view (body axes) */
    double fov_half_rad;           /**< [rad] half-angle; >= pi means the whole sphere */
    SensorFaultList faults;
} SunParams;

typedef struct { Rng rng; SensorFaultState fs; } SunState;

/* ---------------------------------------------------------------- wheel tachometers */
typedef struct {
    bool   enabled;
    double noise_rad_s;            /**< [rad/s] white noise 1-sigma */
    double lsb_rad_s;              /**< [rad/s] quantization (encoder count rate) */
    double full_scale_rad_s;       /**< [rad/s] */
    SensorFaultList faults;
} TachParams;

typedef struct { Rng rng; SensorFaultState fs; } TachState;

/* ---------------------------------------------------------------- coil current sense (TCU) */
typedef struct {
    double noise_A;                /**< [A] */
    double lsb_A;                  /**< [A] ADC step (0 = none) */
} CoilSenseParams;

typedef struct { Rng rng; } CoilSenseState;

/** Defaults: realistic small-satellite parts (see sensors.c for the sources of the numbers). */
void mag_params_defaults(MagParams *p);
void gyro_params_defaults(GyroParams *p);
void sun_params_defaults(SunParams *p);
void tach_params_defaults(TachParams *p);
void coil_sense_params_defaults(CoilSenseParams *p);
/** Ideal sensors (no noise, bias, quantization; identity scale; huge full scale). */
void mag_params_ideal(MagParams *p);
void gyro_params_ideal(GyroParams *p);

/** Returns 0, or -1 with a message naming the bad field. */
int mag_params_check(const MagParams *p, char *err, int err_len);
int gyro_params_check(const GyroParams *p, char *err, int err_len);
int sun_params_check(const SunParams *p, char *err, int err_len);
int tach_params_check(const TachParams *p, char *err, int err_len);
int fault_list_check(const SensorFaultList *f, const char *who, char *err, int err_len);
/** The same for a list whose kinds must lie in [kind_lo, kind_hi] (actuator lists). */
int fault_list_check_kinds(const SensorFaultList *f, const char *who, int kind_lo, int kind_hi,
                           char *err, int err_len);
/** True if fault f is active at t (t_start <= t < t_start + duration). */
bool sensor_fault_active(const SensorFault *f, double t);
/** Axis k of an actuator fault list: is a fault of `kind` active on it at t? */
bool actuator_fault_on(const SensorFaultList *fl, int kind, int k, double t);

void mag_reset(MagState *s, uint64_t seed);
void gyro_reset(GyroState *s, uint64_t seed);
void sun_reset(SunState *s, uint64_t seed);
void tach_reset(TachState *s, uint64_t seed);
void coil_sense_reset(CoilSenseState *s, uint64_t seed);

/** Magnetometer sample at time t of the true field b_B [T] with coil currents i_A [A]. */
void mag_sample(const MagParams *p, MagState *s, double t_s, const double b_B[3],
                const double i_A[3], double out_T[3], bool *valid);
/** Gyro sample: omega_B is the true inertial body rate averaged over the last dt_s
 *  (an integrating gyro); dt_s > 0 is the time since the previous sample. */
void gyro_sample(const GyroParams *p, GyroState *s, double t_s, double dt_s,
                 const double omega_B[3], double out_rad_s[3], bool *valid);
/** Sun sensor sample: sun_B = true unit sun vector in body axes; eclipse = in Earth shadow. */
void sun_sample(const SunParams *p, SunState *s, double t_s, const double sun_B[3],
                bool eclipse, double out[3], bool *valid);
/** Tachometers of the three wheels. */
void tach_sample(const TachParams *p, TachState *s, double t_s, const double w_rad_s[3],
                 double out[3], bool *valid);
void coil_sense_sample(const CoilSenseParams *p, CoilSenseState *s, const double i_A[3],
                       double out_A[3]);

/** Exposed for tests: round to the nearest multiple of lsb (lsb <= 0: unchanged), then clip
 *  to +-full_scale (full_scale <= 0: unclipped). */
double sensor_quantize_saturate(double x, double lsb, double full_scale);

#endif
