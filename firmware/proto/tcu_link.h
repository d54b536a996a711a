/** @file tcu_link.h  @brief Firmware-side manager of the CAN link to the torquer control unit.
 *
 *  Each firmware cycle: feed every received frame to tcu_link_rx(), then call
 *  tcu_link_cycle() with the application's coil (and wheel) command; it returns the frames
 *  to send (ADCS_Sync, TCU_CoilCmd, WHL_VoltageCmd, ADCS_Heartbeat, a queued TCU_Control).
 *  Every bad input is rejected and counted: wrong DLC, unknown identifier, extended/remote
 *  frame, bad CRC, out-of-range signal, repeated or stale counter, telemetry silence, a
 *  NaN/out-of-range application command (|duty| > 1 or a negative on-time; an on-time above
 *  max_on_time_s is capped without counting).  While the link is not healthy (no fresh valid
 *  TCU_Status, or the unit reports a fault in fault_mask) the frames sent command zero duty,
 *  coils disabled, zero on-time and wheels disabled, and the reason is in the link faults.
 *  Time comes only from the caller (t_us).  No globals, no heap. */
#ifndef TCU_LINK_H
#define TCU_LINK_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "core/math/adcs_status.h"
#include "proto/can_frame.h"
#include "proto/tcu_proto.h"

/* Link fault bits (TcuLinkState.faults = active now, faults_latched = since reset). */
#define TCU_LINK_F_TLM_TIMEOUT (1u << 0) /**< no valid TCU_Status within tlm_timeout_us */
#define TCU_LINK_F_UNIT_FAULT  (1u << 1) /**< the TCU reports a fault in fault_mask */
#define TCU_LINK_F_BAD_CMD     (1u << 2) /**< application command NaN or out of range */
#define TCU_LINK_F_RX_ERROR    (1u << 3) /**< a bad frame arrived this cycle */
#define TCU_LINK_F_NO_ACK      (1u << 4) /**< TCU did not acknowledge recent coil commands */
#define TCU_LINK_F_HB_TIMEOUT  (1u << 5) /**< no valid TCU_Heartbeat within hb_timeout_us */
#define TCU_LINK_F_NOT_ALIVE   (1u << 6) /**< no valid TCU_Status yet since reset */

/** Any of these: the link sends the all-off command instead of the application's. */
#define TCU_LINK_F_UNHEALTHY (TCU_LINK_F_NOT_ALIVE | TCU_LINK_F_TLM_TIMEOUT | TCU_LINK_F_UNIT_FAULT)

#define TCU_LINK_MAX_TX 5u  /**< frames tcu_link_cycle() can emit per cycle */
#define TCU_LINK_ACK_DEPTH 4u

typedef struct {
    uint32_t tlm_timeout_us;    /**< [us] TCU_Status silence that forces the safe command */
    uint32_t hb_timeout_us;     /**< [us] TCU_Heartbeat silence that raises HB_TIMEOUT */
    uint8_t  max_counter_delta; /**< accepted counter advance (1 = no frame may be lost) */
    uint8_t  max_ack_misses;    /**< consecutive statuses without our counter -> NO_ACK */
    float    max_on_time_s;     /**< [s] cap on the commanded actuation duration */
    float    meas_win_delay_s;  /**< [s] ADCS_Sync: coils off from this delay ... */
    float    meas_win_len_s;    /**< [s] ... for this long (magnetometer window) */
    uint16_t fault_mask;        /**< TCU_FAULT_* bits that force the safe command */
    bool     send_wheels;       /**< emit WHL_VoltageCmd each cycle */
} TcuLinkParams;

typedef struct {
    uint32_t rx_ok;
    uint32_t rx_bad_id;     /**< unknown identifier, or one the ADCS itself sends */
    uint32_t rx_bad_flags;  /**< extended / remote / error frame */
    uint32_t rx_bad_dlc;
    uint32_t rx_bad_crc;
    uint32_t rx_bad_range;
    uint32_t rx_repeated;
    uint32_t rx_stale;
    uint32_t tlm_timeouts;  /**< transitions into TLM_TIMEOUT */
    uint32_t unit_faults;   /**< transitions into UNIT_FAULT */
    uint32_t bad_cmd;       /**< application commands rejected or saturated */
    uint32_t safe_cycles;   /**< cycles that sent the safe command */
    uint32_t tx_frames;
} TcuLinkCounters;

typedef struct {
    bool     seen;
    uint8_t  last_ctr;
    uint64_t t_us;     /**< [us] time of the last accepted frame */
} TcuRxTrack;

enum { TCU_RX_CURRENT = 0, TCU_RX_STATUS, TCU_RX_THERMAL, TCU_RX_SPEED, TCU_RX_HEARTBEAT,
       TCU_RX_COUNT };
enum { TCU_TX_SYNC = 0, TCU_TX_COIL, TCU_TX_CONTROL, TCU_TX_WHEEL, TCU_TX_HEARTBEAT,
       TCU_TX_COUNT };

typedef struct {
    TcuRxTrack        rx[TCU_RX_COUNT];
    uint8_t           tx_ctr[TCU_TX_COUNT]; /**< next counter per transmitted message */
    uint8_t           ack_hist[TCU_LINK_ACK_DEPTH]; /**< counters of the last coil commands */
    uint8_t           ack_n;        /**< valid entries in ack_hist */
    uint8_t           ack_misses;
    bool              started;
    uint64_t          t_start_us;   /**< [us] first cycle after reset */
    uint64_t          t_last_us;    /**< [us] last cycle */
    uint16_t          sync_seq;
    uint16_t          faults;       /**< TCU_LINK_F_* active */
    uint16_t          faults_latched;
    uint8_t           control_pending; /**< TCU_CTL_* to send next cycle (0 = none) */
    bool              rx_error_cycle;
    TcuCoilCurrentMsg current;
    TcuStatusMsg      status;
    TcuThermalMsg     thermal;
    TcuWheelSpeedMsg  speed;
    TcuHeartbeatMsg   heartbeat;
    TcuCoilCmdMsg     last_sent;    /**< coil command actually sent last cycle */
    TcuLinkCounters   cnt;
} TcuLinkState;

/** What the application reads back each cycle. */
typedef struct {
    float    coil_current_A[3]; /**< [A] */
    float    coil_temp_C[3];    /**< [degC] */
    float    supply_V;          /**< [V] */
    float    wheel_speed_rad_s[3]; /**< [rad/s] */
    uint16_t tcu_faults;        /**< TCU_FAULT_* from the last valid status */
    uint8_t  tcu_state;         /**< TCU_STATE_* */
    uint16_t link_faults;       /**< TCU_LINK_F_* active */
    bool     healthy;           /**< coil commands are being passed through */
    bool     current_fresh;     /**< TCU_CoilCurrent within tlm_timeout_us */
    bool     thermal_fresh;
    bool     speed_fresh;
} TcuLinkTelemetry;

void       tcu_link_params_default(TcuLinkParams *p);
AdcsStatus tcu_link_params_check(const TcuLinkParams *p);
void       tcu_link_reset(TcuLinkState *s);

/** Consumes one received frame; returns what was wrong with it (TCU_FRAME_OK if accepted). */
TcuFrameCheck tcu_link_rx(TcuLinkState *s, const TcuLinkParams *p, const CanFrame *f,
                          uint64_t t_us);

/** Queues a TCU_Control command (self-test, reset, clear faults) for the next cycle. */
AdcsStatus tcu_link_request(TcuLinkState *s, uint8_t command);

/** One cycle: evaluates timeouts and faults, writes up to max_out frames to out (needs
 *  TCU_LINK_MAX_TX for all) and returns how many.  coil may be NULL (= safe command);
 *  wheel may be NULL (wheels disabled).  The command sent is in s->last_sent. */
size_t tcu_link_cycle(TcuLinkState *s, const TcuLinkParams *p, uint64_t t_us,
                      const TcuCoilCmdMsg *coil, const TcuWheelCmdMsg *wheel, uint8_t mode,
                      CanFrame *out, size_t max_out);

void tcu_link_telemetry(const TcuLinkState *s, const TcuLinkParams *p, uint64_t t_us,
                        TcuLinkTelemetry *out);

#endif
