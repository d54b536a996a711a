/** @file slcan.h  @brief SLCAN (Lawicel ASCII) line codec: one CAN frame as a text line, and a
 *  byte-at-a-time line decoder.  Portable (no heap, no floats, no I/O): the host's SLCAN
 *  backend (bsp/host/can_slcan.c) and the flight board's PIL link (CAN frames to and from the
 *  torquer control unit on USART2, bsp/stm32f4/board.c) both use it.
 *
 *  Lines: "t<id3><dlc><data>\r" (11-bit), "T<id8><dlc><data>\r" (29-bit), "r<id3><dlc>\r" /
 *  "R<id8><dlc>\r" (remote); id and data in upper-case hex on output, either case on input;
 *  dlc one digit 0..8; an adapter's trailing 4-hex-digit timestamp is accepted and ignored.
 *  Any other line (a command such as "O" / "S6", a version reply, an acknowledge "z" / "Z",
 *  an empty line = bare acknowledge) is not a frame and is ignored; a frame line that breaks
 *  the grammar is an error.  Terminators: '\r', '\n' and BEL ('\a', the adapter's NACK). */
#ifndef SLCAN_H
#define SLCAN_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "proto/can_frame.h"

#define SLCAN_MAX_LINE 32   /**< "T" + 8 id + 1 dlc + 16 data + "\r" + NUL fits */
#define SLCAN_LINE_BUF 64   /**< decoder line buffer: longer lines are dropped whole */
#define SLCAN_EINVAL   (-3) /**< same value as the host backends' CAN_BE_EINVAL */

/** Writes the frame as an SLCAN line with its '\r' and a NUL; returns the length without
 *  the NUL, or SLCAN_EINVAL (dlc > 8, id too wide, buflen < SLCAN_MAX_LINE). */
int slcan_format(const CanFrame *f, char *buf, size_t buflen);
/** Parses one line without its terminator: 1 = frame (written to *f), 0 = not a frame (a
 *  command or an acknowledge: ignored), SLCAN_EINVAL = malformed frame line. */
int slcan_parse(const char *line, size_t len, CanFrame *f);
/** SLCAN "Sn" code of a bitrate (10k..1M), -1 if it has none. */
int slcan_bitrate_code(uint32_t bitrate);

typedef struct {
    uint32_t frames;   /**< frame lines delivered */
    uint32_t ignored;  /**< non-frame lines (commands, acknowledges) */
    uint32_t errors;   /**< malformed frame lines and over-long lines, dropped */
} SlcanCounters;

typedef struct {
    char     line[SLCAN_LINE_BUF];
    size_t   len;
    bool     overflow; /**< current line too long: dropped whole at its terminator */
    SlcanCounters cnt;
} SlcanDecoder;

void slcan_decoder_init(SlcanDecoder *d);
/** Feeds one byte: 1 when it completed a frame line (written to *f), SLCAN_EINVAL when it
 *  completed a malformed or over-long line (counted, dropped), 0 otherwise. */
int slcan_feed(SlcanDecoder *d, char c, CanFrame *f);

#endif
