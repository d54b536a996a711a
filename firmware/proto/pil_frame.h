/** @file pil_frame.h  @brief Framing of the PIL serial link between the host (plant side) and
 *  the flight image on its board (a real USART, or QEMU's emulated one).
 *
 *  One frame, little-endian:
 *      0xA5 0x5A | type (1) | seq (4) | len (2) | payload (len) | crc (2)
 *  crc is CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no reflection; check value 0x29B1
 *  over "123456789") over type, seq, len and the payload.  The payload of a SAMPLE is the
 *  packed sensor input record, of an ANSWER the packed cycle output record (pil_record.h):
 *  both follow hal/adcs_io.h's tables, so the link carries every field of the contract.
 *
 *  The decoder is a byte-at-a-time state machine: bytes before a start marker, a length the
 *  frame type does not allow, and a CRC mismatch are counted and dropped, and the decoder
 *  resynchronises on the next marker.  A garbled or lost frame is therefore never fatal:
 *  the receiver sees the next good one and the sequence number tells it what was missed.
 *  No heap, no floats: the same code runs on the board and on the host. */
#ifndef PIL_FRAME_H
#define PIL_FRAME_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define PIL_FRAME_SOF0 0xA5u
#define PIL_FRAME_SOF1 0x5Au
#define PIL_FRAME_HEADER 9u   /**< SOF(2) type(1) seq(4) len(2) */
#define PIL_FRAME_TRAILER 2u  /**< crc */
#define PIL_FRAME_MAX_PAYLOAD 192u
#define PIL_FRAME_MAX (PIL_FRAME_HEADER + PIL_FRAME_MAX_PAYLOAD + PIL_FRAME_TRAILER)

/** Frame types.  Host -> board: SAMPLE, PARAM (the stored parameter set, before the first
 *  SAMPLE).  Board -> host: ANSWER (one per SAMPLE, same seq), BOOT (after every reset and
 *  after a PARAM commit, before the first answer), STATS (with every ANSWER). */
typedef enum {
    PIL_FRAME_SAMPLE = 1,
    PIL_FRAME_ANSWER = 2,
    PIL_FRAME_BOOT = 3,
    PIL_FRAME_STATS = 4,
    PIL_FRAME_PARAM = 5,
} PilFrameType;

/** CRC-16/CCITT-FALSE, continued from crc (start with 0xFFFF). */
uint16_t pil_crc16(uint16_t crc, const uint8_t *p, size_t n);

/** Writes one frame into out (room for PIL_FRAME_HEADER + len + PIL_FRAME_TRAILER bytes);
 *  returns its length, 0 if len > PIL_FRAME_MAX_PAYLOAD. */
size_t pil_frame_encode(uint8_t type, uint32_t seq, const uint8_t *payload, uint16_t len,
                        uint8_t *out, size_t out_size);

typedef struct {
    uint32_t frames;      /**< good frames delivered */
    uint32_t bad_crc;     /**< CRC mismatch: frame dropped */
    uint32_t bad_len;     /**< length not allowed for the type (or unknown type) */
    uint32_t junk_bytes;  /**< bytes outside any frame (noise, a cut frame's rest) */
} PilFrameCounters;

/** Which payload length each type may carry (0: the type is not accepted here). */
typedef uint16_t (*PilFrameLenFn)(uint8_t type);

typedef struct {
    uint8_t  buf[PIL_FRAME_MAX];
    size_t   pos;      /**< bytes of the current frame so far */
    uint16_t need;     /**< length of the frame delivered last (dropped at the next byte) */
    PilFrameLenFn len_for;
    PilFrameCounters cnt;
} PilFrameDecoder;

/** A decoded frame (payload points into the decoder's buffer until the next byte). */
typedef struct {
    uint8_t        type;
    uint32_t       seq;
    uint16_t       len;
    const uint8_t *payload;
} PilFrame;

void pil_frame_decoder_init(PilFrameDecoder *d, PilFrameLenFn len_for);
/** Feeds one byte; true when it completed a good frame (written to *f). */
bool pil_frame_feed(PilFrameDecoder *d, uint8_t byte, PilFrame *f);

#endif
