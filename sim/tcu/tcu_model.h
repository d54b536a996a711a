/** @file tcu_model.h  @brief C model of the torquer control unit (TCU) for SIL.
 *
 *  The unit on the other end of firmware/proto/tcu.dbc: it decodes the ADCS command frames
 *  (its own cantools-generated codec and its own CRC, no firmware code), drives the three
 *  coil H-bridges and the three wheel drivers, and sends telemetry frames with the currents,
 *  temperatures, supply voltage and wheel speeds the plant gives it.
 *
 *  Coils are on only while: a valid TCU_CoilCmd arrived less than cmd_timeout_s ago, its
 *  OnTime has not run out, the coil is enabled, no blocking fault is latched, and the time
 *  is outside the measurement window announced by ADCS_Sync.  Use per plant step:
 *    tcu_model_rx() for each frame from the firmware;
 *    tcu_model_coil_duty() / tcu_model_wheel_voltage() -> plant_set_coil_duty() ...;
 *    tcu_model_step() with the plant's measurements -> frames to send to the firmware.
 *  Double precision, time in plant seconds, no globals. */
#ifndef SIM_TCU_MODEL_H
#define SIM_TCU_MODEL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

/** A classic CAN frame (same layout as the firmware's CanFrame, declared here so the
 *  simulator does not depend on firmware headers). */
typedef struct {
    uint32_t id;
    uint8_t  dlc;
    uint8_t  flags; /**< bit0 extended, bit1 remote, bit2 error */
    uint8_t  data[8];
} TcuSimFrame;

typedef enum {
    TCU_SIM_OK = 0, TCU_SIM_BAD_ID, TCU_SIM_BAD_FLAGS, TCU_SIM_BAD_DLC, TCU_SIM_BAD_CRC,
    TCU_SIM_BAD_RANGE, TCU_SIM_REPEATED, TCU_SIM_STALE
} TcuSimRx;

typedef struct {
    double  cmd_timeout_s;    /**< [s] no valid coil command -> coils off, CMD_TIMEOUT */
    double  tlm_period_s;     /**< [s] current, status, wheel speed */
    double  slow_period_s;    /**< [s] thermal, heartbeat */
    double  overcurrent_A;    /**< [A] |I| above -> latched OVERCURRENT_k, coil k off */
    double  overtemp_C;       /**< [degC] above -> latched OVERTEMP, all coils off */
    double  undervoltage_V;   /**< [V] supply below -> UNDERVOLTAGE (live), coils off */
    double  overvoltage_V;    /**< [V] supply above -> OVERVOLTAGE (live), coils off */
    double  wheel_v_max;      /**< [V] wheel driver saturation */
    uint8_t max_counter_delta;
    uint8_t fw_version;
} TcuModelParams;

/** What the plant measures and the unit reports. */
typedef struct {
    double coil_current_A[3];
    double coil_temp_C[3];
    double supply_V;
    double wheel_speed_rad_s[3];
} TcuModelMeas;

typedef struct {
    TcuModelParams p;
    /* last accepted coil command */
    bool     have_cmd;
    double   t_cmd_s;
    double   duty[3];
    bool     enable[3];
    double   t_off_s;          /**< [s] OnTime runs out */
    uint8_t  ack_counter;
    /* measurement window */
    double   win_start_s, win_end_s;
    /* wheels */
    bool     have_wcmd;
    double   t_wcmd_s;
    double   wheel_v[3];
    bool     wheel_en[3];
    /* E2E receive tracking per command message: sync, coil, control, wheel, heartbeat */
    bool     seen[5];
    uint8_t  last_ctr[5];
    uint8_t  tx_ctr[5];        /**< current, status, thermal, speed, heartbeat */
    /* faults */
    uint16_t latched;          /**< faults kept until CLEAR_FAULTS / reset */
    uint16_t live;             /**< faults of the last step */
    bool     e2e_error_pending;
    bool     self_test_pass;
    uint8_t  cmd_accepted, cmd_rejected;
    uint8_t  boot_count;
    double   t_boot_s;
    double   next_tlm_s, next_slow_s;
    bool     started;
    uint32_t rx_ok, rx_bad;    /**< frame totals (all kinds) */
    uint32_t rx_errors[TCU_SIM_STALE + 1]; /**< refused frames by TcuSimRx reason (hil/tcu_emulator.py's rx_errors) */
    uint32_t resets;
} TcuModel;

void   tcu_model_params_default(TcuModelParams *p);
/** 0 if the parameters are usable, -1 otherwise. */
int    tcu_model_params_check(const TcuModelParams *p);
void   tcu_model_init(TcuModel *m, const TcuModelParams *p, double t_s);
/** Consumes one frame from the ADCS.  Frames it does not handle (telemetry IDs, unknown)
 *  give TCU_SIM_BAD_ID and are otherwise ignored. */
TcuSimRx tcu_model_rx(TcuModel *m, const TcuSimFrame *f, double t_s);
/** Duty per coil the H-bridges apply at time t_s (0 when off for any reason). */
void   tcu_model_coil_duty(const TcuModel *m, double t_s, double duty[3]);
/** Wheel voltage applied at time t_s (0 after cmd_timeout_s without a command). */
void   tcu_model_wheel_voltage(const TcuModel *m, double t_s, double volt[3]);
/** Wheel channels whose drive is off at t_s (disabled, or the command timed out): the
 *  bridge is open and the wheel coasts rather than braking at 0 V. */
void   tcu_model_wheel_drive_off(const TcuModel *m, double t_s, bool off[3]);
/** Updates faults from the measurements and writes the telemetry frames due at t_s
 *  (up to max); returns how many. */
size_t tcu_model_step(TcuModel *m, double t_s, const TcuModelMeas *meas, TcuSimFrame *out,
                      size_t max);
/** Faults as TCU_Status reports them now. */
uint16_t tcu_model_faults(const TcuModel *m, double t_s);

#endif
