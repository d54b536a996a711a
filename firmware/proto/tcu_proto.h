/** @file tcu_proto.h  @brief TCU CAN protocol in physical units: pack/unpack of every frame of
 *  tcu.dbc with E2E protection.  Raw bit packing is the cantools-generated tcu_dbc.c (byte
 *  arithmetic, endian-independent); this layer scales float <-> raw with saturation and
 *  rounding, checks identifier, flags, DLC, CRC and the DBC ranges, and never trusts input.
 *
 *  Pack functions always produce a valid frame: a NaN is replaced by the safe value (0 duty,
 *  coil disabled, 0 V) and reported as ADCS_E_NONFINITE; out-of-range values are saturated
 *  and reported as ADCS_E_RANGE. */
#ifndef TCU_PROTO_H
#define TCU_PROTO_H

#include <stdbool.h>
#include <stdint.h>

#include "core/math/adcs_status.h"
#include "proto/can_frame.h"

/* Identifiers (11-bit) and E2E data IDs; the DBC is the source, tests pin these to it. */
#define TCU_ID_ADCS_SYNC       0x080u
#define TCU_ID_COIL_CMD        0x100u
#define TCU_ID_CONTROL         0x101u
#define TCU_ID_WHL_VOLTAGE_CMD 0x102u
#define TCU_ID_ADCS_HEARTBEAT  0x110u
#define TCU_ID_COIL_CURRENT    0x200u
#define TCU_ID_STATUS          0x201u
#define TCU_ID_THERMAL         0x202u
#define TCU_ID_WHL_SPEED       0x203u
#define TCU_ID_TCU_HEARTBEAT   0x210u

#define TCU_DID_ADCS_SYNC       0xA080u
#define TCU_DID_COIL_CMD        0xA100u
#define TCU_DID_CONTROL         0xA101u
#define TCU_DID_WHL_VOLTAGE_CMD 0xA102u
#define TCU_DID_ADCS_HEARTBEAT  0xA110u
#define TCU_DID_COIL_CURRENT    0xB600u
#define TCU_DID_STATUS          0xB601u
#define TCU_DID_THERMAL         0xB602u
#define TCU_DID_WHL_SPEED       0xB603u
#define TCU_DID_TCU_HEARTBEAT   0xB610u

/* TCU_Control.Ctl_Command */
#define TCU_CTL_NOP          0u
#define TCU_CTL_SELF_TEST    1u
#define TCU_CTL_RESET        2u
#define TCU_CTL_CLEAR_FAULTS 3u
#define TCU_CTL_RESET_KEY    0xA5u

/* TCU_Status.Sts_State */
#define TCU_STATE_IDLE        0u
#define TCU_STATE_ACTUATING   1u
#define TCU_STATE_MEAS_WINDOW 2u
#define TCU_STATE_SELF_TEST   3u
#define TCU_STATE_FAULT       4u

/* TCU_Status.Sts_Faults bits */
#define TCU_FAULT_OVERCURRENT_X (1u << 0)
#define TCU_FAULT_OVERCURRENT_Y (1u << 1)
#define TCU_FAULT_OVERCURRENT_Z (1u << 2)
#define TCU_FAULT_OVERTEMP      (1u << 3)
#define TCU_FAULT_UNDERVOLTAGE  (1u << 4)
#define TCU_FAULT_OVERVOLTAGE   (1u << 5)
#define TCU_FAULT_CMD_TIMEOUT   (1u << 6)
#define TCU_FAULT_CMD_E2E       (1u << 7)
#define TCU_FAULT_SELF_TEST     (1u << 8)
#define TCU_FAULT_BRIDGE        (1u << 9)
#define TCU_FAULT_WATCHDOG      (1u << 10)
#define TCU_FAULT_WHEEL_DRIVER  (1u << 11)

#define TCU_DUTY_MAX        1.0f    /**< [-] |duty| limit (DBC range) */
#define TCU_ON_TIME_MAX_S   4.095f  /**< [s] */
#define TCU_MEAS_WIN_MAX_S  0.255f  /**< [s] */
#define TCU_WHEEL_V_MAX     30.0f   /**< [V] DBC range of WHL_VoltageCmd */

typedef enum {
    TCU_FRAME_OK = 0,
    TCU_FRAME_BAD_ID = 1,    /**< not the identifier asked for (or not in tcu.dbc) */
    TCU_FRAME_BAD_FLAGS = 2, /**< extended, remote or error frame */
    TCU_FRAME_BAD_DLC = 3,   /**< every frame of tcu.dbc has DLC 8 */
    TCU_FRAME_BAD_CRC = 4,   /**< E2E CRC mismatch (corruption or masquerade) */
    TCU_FRAME_BAD_RANGE = 5, /**< a signal outside its DBC range */
    TCU_FRAME_REPEATED = 6,  /**< (link manager) same counter as the last accepted frame */
    TCU_FRAME_STALE = 7      /**< (link manager) counter went back or jumped too far */
} TcuFrameCheck;

typedef struct {
    uint16_t seq;              /**< ADCS cycle sequence number (mod 65536) */
    float    meas_win_delay_s; /**< [s] coils off from delay ... */
    float    meas_win_len_s;   /**< [s] ... to delay + len after reception */
} TcuSyncMsg;

typedef struct {
    float duty[3];    /**< [-1, 1] signed PWM duty, coils X, Y, Z */
    bool  enable[3];  /**< coil enable */
    float on_time_s;  /**< [s] actuation duration from reception, then off */
} TcuCoilCmdMsg;

typedef struct {
    uint8_t command;  /**< TCU_CTL_* */
    uint8_t key;      /**< TCU_CTL_RESET_KEY for a reset */
} TcuControlMsg;

typedef struct {
    float voltage_V[3]; /**< [V] wheel motor voltage */
    bool  enable[3];
} TcuWheelCmdMsg;

typedef struct {
    uint8_t  mode;        /**< AdcsMode */
    uint16_t link_faults; /**< TCU_LINK_F_* summary */
    float    uptime_s;    /**< [s] resolution 0.1 s, wraps at 1677721.5 s */
} TcuAdcsHeartbeatMsg;

typedef struct {
    float current_A[3]; /**< [A] measured coil current */
} TcuCoilCurrentMsg;

typedef struct {
    uint8_t  ack_counter;     /**< counter of the last accepted TCU_CoilCmd */
    uint8_t  state;           /**< TCU_STATE_* */
    bool     coil_active[3];
    bool     self_test_pass;
    uint16_t faults;          /**< TCU_FAULT_* */
    uint8_t  cmd_accepted;    /**< mod 256 */
    uint8_t  cmd_rejected;    /**< mod 256 */
    float    remain_on_time_s; /**< [s] 0..2.55 */
} TcuStatusMsg;

typedef struct {
    float temp_C[3]; /**< [degC] coil temperature */
    float supply_V;  /**< [V] H-bridge supply */
} TcuThermalMsg;

typedef struct {
    float speed_rad_s[3]; /**< [rad/s] wheel speed */
} TcuWheelSpeedMsg;

typedef struct {
    uint8_t state;
    uint8_t boot_count;
    uint8_t fw_version;
    float   uptime_s; /**< [s] */
} TcuHeartbeatMsg;

/** Structural checks shared by every unpack: identifier, flags, DLC, then CRC. */
TcuFrameCheck tcu_frame_check(const CanFrame *f, uint32_t id, uint16_t data_id);
/** Data ID of a known identifier, false for an unknown one. */
bool tcu_data_id(uint32_t id, uint16_t *data_id);

AdcsStatus tcu_pack_sync(const TcuSyncMsg *m, uint8_t counter, CanFrame *f);
AdcsStatus tcu_pack_coil_cmd(const TcuCoilCmdMsg *m, uint8_t counter, CanFrame *f);
AdcsStatus tcu_pack_control(const TcuControlMsg *m, uint8_t counter, CanFrame *f);
AdcsStatus tcu_pack_wheel_cmd(const TcuWheelCmdMsg *m, uint8_t counter, CanFrame *f);
AdcsStatus tcu_pack_adcs_heartbeat(const TcuAdcsHeartbeatMsg *m, uint8_t counter, CanFrame *f);
AdcsStatus tcu_pack_coil_current(const TcuCoilCurrentMsg *m, uint8_t counter, CanFrame *f);
AdcsStatus tcu_pack_status(const TcuStatusMsg *m, uint8_t counter, CanFrame *f);
AdcsStatus tcu_pack_thermal(const TcuThermalMsg *m, uint8_t counter, CanFrame *f);
AdcsStatus tcu_pack_wheel_speed(const TcuWheelSpeedMsg *m, uint8_t counter, CanFrame *f);
AdcsStatus tcu_pack_tcu_heartbeat(const TcuHeartbeatMsg *m, uint8_t counter, CanFrame *f);

/* Unpack: on anything but TCU_FRAME_OK the output is left zeroed (safe) and counter 0. */
TcuFrameCheck tcu_unpack_sync(const CanFrame *f, TcuSyncMsg *m, uint8_t *counter);
TcuFrameCheck tcu_unpack_coil_cmd(const CanFrame *f, TcuCoilCmdMsg *m, uint8_t *counter);
TcuFrameCheck tcu_unpack_control(const CanFrame *f, TcuControlMsg *m, uint8_t *counter);
TcuFrameCheck tcu_unpack_wheel_cmd(const CanFrame *f, TcuWheelCmdMsg *m, uint8_t *counter);
TcuFrameCheck tcu_unpack_adcs_heartbeat(const CanFrame *f, TcuAdcsHeartbeatMsg *m, uint8_t *counter);
TcuFrameCheck tcu_unpack_coil_current(const CanFrame *f, TcuCoilCurrentMsg *m, uint8_t *counter);
TcuFrameCheck tcu_unpack_status(const CanFrame *f, TcuStatusMsg *m, uint8_t *counter);
TcuFrameCheck tcu_unpack_thermal(const CanFrame *f, TcuThermalMsg *m, uint8_t *counter);
TcuFrameCheck tcu_unpack_wheel_speed(const CanFrame *f, TcuWheelSpeedMsg *m, uint8_t *counter);
TcuFrameCheck tcu_unpack_tcu_heartbeat(const CanFrame *f, TcuHeartbeatMsg *m, uint8_t *counter);

#endif
