/** @file adcs_io.h  @brief The HAL boundary: the firmware cycle's inputs and outputs, what
 *  the HAL hands to the application each cycle and what it sends back, with the input
 *  validity bits and the mode list.  Shared by every build (SIL, PIL, flight).
 *
 *  This file is the one definition of the cycle's I/O contract.  Each record is an X-macro
 *  table; everything else is derived from it:
 *    - the C structs below (field order = table order);
 *    - the LCM <-> struct conversions (firmware/bsp/host/adcs_io_lcm.h): one memcpy per
 *      field by name, so a field missing from the .lcm types (sim/lcmtypes), or of another
 *      size, does not compile;
 *    - the PIL byte records (firmware/pil/pil_record.c), packed field by field in table
 *      order, little-endian;
 *    - the Python view (record layouts, struct formats, bit and mode names): the host tool
 *      tools/c/adcs_io_dump.c prints the tables as JSON (build/gen/adcs_io.json), which
 *      tools/adcs_harness/run/adcs_io.py reads for tools/adcs_harness/pil/pil.py, tools/adcs_harness/run/sil_run.py and the plots.
 *    - the CAN transport (the TCU port firmware/app/adcs_tcu.c over tcu.dbc: the SIL's
 *      --can path through firmware/bsp/host/can_tcu_port.c, a board through its HAL's
 *      can_send/can_recv in adcs_app_step_hal):
 *      tools/c/adcs_io_can.c measures which fields change the frames or are filled from TCU
 *      telemetry, and tests/py/test_io_contract_can.py, which classifies every field (on
 *      which signals, or why not on CAN), fails on a field it does not know.
 *  Why X-macros and not a description file with a generator: the flight build needs no
 *  generator and no Python, and the C compiler checks every derived use (a missing field is
 *  a compile error, not a stale generated file).
 *
 *  X(name, kind, "units", "what it is"), kind one of the ADCS_IO_K_* shapes below.  Plain
 *  fixed-size structs, float, no pointers, so they can be logged and replayed. */
#ifndef ADCS_IO_H
#define ADCS_IO_H

#include <stddef.h>
#include <stdint.h>

#include "core/math/adcs_math.h"

/* ---- the shapes a field can have: C member type, element type and count, and the element
 *      as a Python struct format character (for the JSON view) ---- */
#define ADCS_IO_CTYPE_U8  uint8_t
#define ADCS_IO_CTYPE_U16 uint16_t
#define ADCS_IO_CTYPE_U32 uint32_t
#define ADCS_IO_CTYPE_U64 uint64_t
#define ADCS_IO_CTYPE_F32 float
#define ADCS_IO_CTYPE_F3  float
#define ADCS_IO_CTYPE_V3  Vec3f
#define ADCS_IO_CTYPE_Q4  Quatf
/* array suffix of the member declaration */
#define ADCS_IO_DIM_U8
#define ADCS_IO_DIM_U16
#define ADCS_IO_DIM_U32
#define ADCS_IO_DIM_U64
#define ADCS_IO_DIM_F32
#define ADCS_IO_DIM_F3 [3]
#define ADCS_IO_DIM_V3
#define ADCS_IO_DIM_Q4
#define ADCS_IO_N_U8  1
#define ADCS_IO_N_U16 1
#define ADCS_IO_N_U32 1
#define ADCS_IO_N_U64 1
#define ADCS_IO_N_F32 1
#define ADCS_IO_N_F3  3
#define ADCS_IO_N_V3  3
#define ADCS_IO_N_Q4  4
#define ADCS_IO_ESIZE_U8  1
#define ADCS_IO_ESIZE_U16 2
#define ADCS_IO_ESIZE_U32 4
#define ADCS_IO_ESIZE_U64 8
#define ADCS_IO_ESIZE_F32 4
#define ADCS_IO_ESIZE_F3  4
#define ADCS_IO_ESIZE_V3  4
#define ADCS_IO_ESIZE_Q4  4
#define ADCS_IO_PYFMT_U8  "B"
#define ADCS_IO_PYFMT_U16 "H"
#define ADCS_IO_PYFMT_U32 "I"
#define ADCS_IO_PYFMT_U64 "Q"
#define ADCS_IO_PYFMT_F32 "f"
#define ADCS_IO_PYFMT_F3  "f"
#define ADCS_IO_PYFMT_V3  "f"
#define ADCS_IO_PYFMT_Q4  "f"
/* 1 = the elements are floats (bit pattern through uint32_t), 0 = unsigned integers */
#define ADCS_IO_ISF_U8  0
#define ADCS_IO_ISF_U16 0
#define ADCS_IO_ISF_U32 0
#define ADCS_IO_ISF_U64 0
#define ADCS_IO_ISF_F32 1
#define ADCS_IO_ISF_F3  1
#define ADCS_IO_ISF_V3  1
#define ADCS_IO_ISF_Q4  1

/* ---- AdcsSensorInput.valid bits: set by the sensor driver when its device reported
 *      success.  X(NAME, bit, "what it is") -> ADCS_IN_<NAME> ---- */
#define ADCS_IN_BITS(X) \
    X(MAG,     0, "magnetometer") \
    X(GYRO,    1, "gyro") \
    X(SUN,     2, "sun sensor") \
    X(WHEELS,  3, "wheel tachometers") \
    X(TCU,     4, "torquer control unit telemetry fresh") \
    X(ATT_EXT, 5, "att_q_BO from an external attitude source (star tracker solution, or the SIL's truth for controller-only runs)")

enum {
#define ADCS_IN_BIT_ENUM(name, bit, doc) ADCS_IN_##name = 1u << (bit),
    ADCS_IN_BITS(ADCS_IN_BIT_ENUM)
#undef ADCS_IN_BIT_ENUM
};

/* ---- modes: X(NAME, value, "what it does") -> ADCS_MODE_<NAME>; values 0..N-1 in order ---- */
#define ADCS_MODE_TABLE(X) \
    X(SAFE,      0, "actuators off") \
    X(DETUMBLE,  1, "B-dot rate damping") \
    X(STABILIZE, 2, "three-axis magnetic stabilization, law (7)") \
    X(SLEW,      3, "reaction-wheel eigenaxis slew (paper 001)") \
    X(POINT,     4, "wheels hold attitude, magnetorquers unload")

typedef enum {
#define ADCS_MODE_ENUM(name, value, doc) ADCS_MODE_##name = value,
    ADCS_MODE_TABLE(ADCS_MODE_ENUM)
#undef ADCS_MODE_ENUM
} AdcsMode;

enum {
#define ADCS_MODE_ONE(name, value, doc) +1
    ADCS_MODE_COUNT = 0 ADCS_MODE_TABLE(ADCS_MODE_ONE) /**< number of modes */
#undef ADCS_MODE_ONE
};
/** A per-mode table (declared unsized, rows designated) must have a row for the last mode:
 *  a mode added to ADCS_MODE_TABLE without its row in such a table does not compile. */
#define ADCS_MODE_ROWS_CHECK(tag, array) \
    typedef char adcs_mode_rows_check_##tag[(sizeof(array) / sizeof((array)[0]) == (size_t)ADCS_MODE_COUNT) ? 1 : -1]

/* The values must be 0..ADCS_MODE_COUNT-1 in table order (they index name tables). */
enum {
#define ADCS_MODE_IDX(name, value, doc) ADCS_MODE_IDX_##name,
    ADCS_MODE_TABLE(ADCS_MODE_IDX)
#undef ADCS_MODE_IDX
};
#define ADCS_MODE_ORDER_CHECK(name, value, doc) \
    typedef char adcs_mode_order_check_##name[(ADCS_MODE_IDX_##name == (value)) ? 1 : -1];
ADCS_MODE_TABLE(ADCS_MODE_ORDER_CHECK)
#undef ADCS_MODE_ORDER_CHECK

/** "SAFE", "DETUMBLE", ... ("?" out of range). */
static inline const char *adcs_io_mode_name(unsigned mode)
{
    static const char *const names[] = {
#define ADCS_MODE_NAME(name, value, doc) #name,
        ADCS_MODE_TABLE(ADCS_MODE_NAME)
#undef ADCS_MODE_NAME
    };
    return mode < (unsigned)ADCS_MODE_COUNT ? names[mode] : "?";
}

/* ---- the sample the HAL hands to the application each cycle ---- */
#define ADCS_SENSOR_INPUT_FIELDS(X) \
    X(seq,          U32, "-",     "cycle sequence number from the time authority") \
    X(t_us,         U64, "us",    "sample time; the firmware's only clock") \
    X(mag_B,        V3,  "T",     "magnetometer, raw (sampled in the coils-off window)") \
    X(gyro_B,       V3,  "rad/s", "gyro, raw") \
    X(sun_B,        V3,  "-",     "coarse sun sensor direction (any norm; 0 in eclipse)") \
    X(wheel_speed,  V3,  "rad/s", "wheel tachometers") \
    X(coil_current, V3,  "A",     "from TCU telemetry: mean current over the previous cycle's on-time (checked against the command)") \
    X(valid,        U32, "-",     "ADCS_IN_* bits") \
    X(att_q_BO,     Q4,  "-",     "external attitude, body from orbital, scalar first (ADCS_IN_ATT_EXT)")

/* ---- what the application sends back ---- */
#define ADCS_CYCLE_OUTPUT_FIELDS(X) \
    X(seq,            U32, "-",     "echoes AdcsSensorInput.seq") \
    X(mode,           U8,  "-",     "AdcsMode") \
    X(valid,          U8,  "-",     "1 = commands computed from valid data; 0 = safe output") \
    X(cmd_counter,    U16, "-",     "increments every cycle a command is issued") \
    X(dipole_B,       V3,  "A*m^2", "commanded coil dipole") \
    X(pwm_duty,       F3,  "-",     "signed PWM duty per coil, [-1, 1]") \
    X(coil_on_time_s, F32, "s",     "actuation duration this cycle (then coils off)") \
    X(wheel_voltage,  F3,  "V",     "wheel voltage, within +-limit") \
    X(q_BO_est,       Q4,  "-",     "estimated attitude, body from orbital, scalar first") \
    X(omega_BO_est,   V3,  "rad/s", "estimated body rate relative to the orbital frame") \
    X(gyro_bias_est,  V3,  "rad/s", "estimated gyro bias") \
    X(faults,         U32, "-",     "ADCS_FAULT_* bits (firmware/app/adcs_app.h)") \
    X(att_valid,      U8,  "-",     "attitude estimate valid") \
    X(coil_enable,    U8,  "-",     "1 = drive the coils with pwm_duty for coil_on_time_s") \
    X(coil_seq,       U16, "-",     "coil command sequence counter") \
    X(wheel_enable,   U8,  "-",     "1 = apply wheel_voltage; 0 = wheels unpowered (0 V)") \
    X(wheel_seq,      U16, "-",     "wheel command sequence counter") \
    X(mode_reason,    U8,  "-",     "AdcsModeReason of the last mode event (firmware/app/adcs_modes.h)") \
    X(mode_events,    U32, "-",     "mode events logged since boot")

#define ADCS_IO_MEMBER(name, kind, units, doc) ADCS_IO_CTYPE_##kind name ADCS_IO_DIM_##kind;
typedef struct {
    ADCS_SENSOR_INPUT_FIELDS(ADCS_IO_MEMBER)
} AdcsSensorInput;

typedef struct {
    ADCS_CYCLE_OUTPUT_FIELDS(ADCS_IO_MEMBER)
} AdcsCycleOutput;
#undef ADCS_IO_MEMBER

/** Bytes of a record packed field by field (no padding): the PIL records' sizes. */
#define ADCS_IO_PACKED(name, kind, units, doc) + ADCS_IO_N_##kind * ADCS_IO_ESIZE_##kind
enum {
    ADCS_SENSOR_INPUT_PACKED_BYTES = 0 ADCS_SENSOR_INPUT_FIELDS(ADCS_IO_PACKED),
    ADCS_CYCLE_OUTPUT_PACKED_BYTES = 0 ADCS_CYCLE_OUTPUT_FIELDS(ADCS_IO_PACKED)
};
#undef ADCS_IO_PACKED

#endif
