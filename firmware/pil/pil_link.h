/** @file pil_link.h  @brief The closed-loop PIL link's payloads (framed by proto/pil_frame.h):
 *  what the host and the flight image exchange each cycle, defined once for both sides.
 *
 *  USART1 carries these frames; USART2 carries the CAN frames to and from the torquer
 *  control unit as SLCAN text.  So that the two streams cannot race, each side says how many
 *  CAN frames it wrote before its cycle frame:
 *    SAMPLE  host -> board  sensor input record (pil_record.h) + u16 CAN frames the host wrote
 *                           to USART2 since the previous SAMPLE (the board waits for them,
 *                           bounded, before it runs the cycle)
 *    ANSWER  board -> host  cycle output record (+ its instruction count) + u16 CAN frames the
 *                           board wrote to USART2 during this cycle, all before the ANSWER
 *    STATS   board -> host  right after each ANSWER, same seq: PilStats
 *    BOOT    board -> host  once after every reset, seq 0: PilBoot
 *    PARAM   host -> board  u16 table index + f32 value: staged into the board's stored set
 *                           (what flash holds on a real board); index PIL_LINK_PARAM_COMMIT
 *                           re-initialises the application with the stored set, as at a
 *                           boot with it, and is answered by a BOOT frame
 *  All little-endian, fixed sizes (the decoders refuse any other length). */
#ifndef PIL_LINK_H
#define PIL_LINK_H

#include <stdint.h>

#include "pil/pil_record.h"
#include "proto/pil_frame.h"

#define PIL_LINK_SAMPLE_BYTES ((uint16_t)(PIL_IN_RECORD_BYTES + 2u))
#define PIL_LINK_ANSWER_BYTES ((uint16_t)(PIL_OUT_RECORD_BYTES + 2u))
#define PIL_LINK_STATS_BYTES  ((uint16_t)(4u * 8u))
#define PIL_LINK_BOOT_BYTES   ((uint16_t)16u)
#define PIL_LINK_BOOT_MAGIC   0x53434441u /* "ADCS" */
#define PIL_LINK_PARAM_BYTES  ((uint16_t)6u)
#define PIL_LINK_PARAM_COMMIT 0xFFFFu

/** Measured on the target, cumulative since boot unless said otherwise. */
typedef struct {
    uint32_t cycle_insns;     /**< instructions of this cycle (emulated instruction count) */
    uint32_t stack_used;      /**< [B] stack high-water mark (painted at reset) */
    uint32_t overruns;        /**< cycles that ran past their period */
    uint32_t frames_bad;      /**< PIL frames refused: CRC or length */
    uint32_t junk_bytes;      /**< bytes outside any PIL frame */
    uint32_t seq_gaps;        /**< SAMPLEs whose seq was not the previous + 1 */
    uint32_t slcan_errors;    /**< malformed SLCAN lines on USART2 */
    uint32_t can_wait_short;  /**< cycles run before all announced CAN frames had arrived */
} PilStats;

/** What the board says after a reset. */
typedef struct {
    uint32_t magic;           /**< PIL_LINK_BOOT_MAGIC */
    uint32_t core_hz;         /**< [Hz] the core clock it runs on (HSI fallback: 16 MHz) */
    uint8_t  pll_locked;      /**< 0: clock_init fell back to HSI */
    uint8_t  can_hw;          /**< 0: bxCAN did not leave init (the SLCAN link is used) */
    uint8_t  init_status;     /**< adcs_app_init's AdcsStatus as a two's-complement byte (0 = ADCS_OK, 0xFC = ADCS_E_PARAM) */
    uint8_t  reset_cause;     /**< PilResetCause */
    uint16_t param_index;     /**< refused parameter's table index, 0xFFFF if none */
    uint16_t reserved;
} PilBoot;

typedef enum { PIL_RESET_POWER = 0, PIL_RESET_WATCHDOG = 1, PIL_RESET_SOFTWARE = 2, PIL_RESET_OTHER = 3 } PilResetCause;

/** Test hook in a SAMPLE's valid bits (no ADCS_IN_* bit uses it; the board clears it before
 *  the cycle): after answering this sample the board stops kicking its watchdogs, so the
 *  supervisor must reset it and a new BOOT (reset_cause PIL_RESET_WATCHDOG) follows. */
#define PIL_LINK_VALID_HANG 0x80000000u

/** The length each frame type may carry, for the board's and the host's decoder. */
uint16_t pil_link_len_board_rx(uint8_t type); /**< SAMPLE, PARAM */
uint16_t pil_link_len_host_rx(uint8_t type);  /**< ANSWER, STATS, BOOT */

void pil_link_pack_sample(const AdcsSensorInput *in, uint16_t can_before, uint8_t out[PIL_LINK_SAMPLE_BYTES]);
void pil_link_unpack_sample(const uint8_t p[PIL_LINK_SAMPLE_BYTES], AdcsSensorInput *in, uint16_t *can_before);
void pil_link_pack_answer(const AdcsCycleOutput *o, uint32_t insns, uint16_t can_sent,
                          uint8_t out[PIL_LINK_ANSWER_BYTES]);
void pil_link_unpack_answer(const uint8_t p[PIL_LINK_ANSWER_BYTES], AdcsCycleOutput *o, uint32_t *insns,
                            uint16_t *can_sent);
void pil_link_pack_stats(const PilStats *s, uint8_t out[PIL_LINK_STATS_BYTES]);
void pil_link_unpack_stats(const uint8_t p[PIL_LINK_STATS_BYTES], PilStats *s);
void pil_link_pack_param(uint16_t index, float value, uint8_t out[PIL_LINK_PARAM_BYTES]);
void pil_link_unpack_param(const uint8_t p[PIL_LINK_PARAM_BYTES], uint16_t *index, float *value);
void pil_link_pack_boot(const PilBoot *b, uint8_t out[PIL_LINK_BOOT_BYTES]);
void pil_link_unpack_boot(const uint8_t p[PIL_LINK_BOOT_BYTES], PilBoot *b);

#endif
