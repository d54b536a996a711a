/** @file tcu_e2e.h  @brief End-to-end protection of the TCU frames (AUTOSAR E2E profile-1 style).
 *
 *  Byte 0 of every frame is a CRC-8/SAE-J1850 (poly 0x1D, init 0xFF, xorout 0xFF, not
 *  reflected; check("123456789") = 0x4B) over the message's 16-bit data ID (low byte, then
 *  high byte) followed by bytes 1..7.  The data ID is not sent: a frame copied onto another
 *  identifier, or a frame from another message, fails the CRC.  The low nibble of byte 1 is a
 *  4-bit rolling counter, +1 per frame sent, mod 16.  Data IDs live in tcu.dbc (E2E_DataID). */
#ifndef TCU_E2E_H
#define TCU_E2E_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#define TCU_E2E_CRC_INIT   0xFFu
#define TCU_E2E_CRC_POLY   0x1Du
#define TCU_E2E_CRC_XOROUT 0xFFu

typedef enum {
    TCU_CTR_OK = 0,       /**< advanced by 1..max_delta (max_delta-1 frames lost at most) */
    TCU_CTR_REPEATED = 1, /**< same counter as the last accepted frame */
    TCU_CTR_STALE = 2     /**< went back or jumped further than max_delta */
} TcuCounterCheck;

/** CRC-8/SAE-J1850 over len bytes, continuing from crc (start with TCU_E2E_CRC_INIT);
 *  the final xor is not applied (see tcu_e2e_crc). */
uint8_t tcu_crc8_update(uint8_t crc, const uint8_t *data, size_t len);
/** Complete CRC-8/SAE-J1850 of a plain buffer (init, poly, xorout as documented). */
uint8_t tcu_crc8(const uint8_t *data, size_t len);
/** The E2E CRC of an 8-byte frame payload: over data ID (LE) then data[1..7]. */
uint8_t tcu_e2e_crc(uint16_t data_id, const uint8_t data[8]);
/** Writes counter (low nibble of byte 1, other bits kept) and the CRC into byte 0. */
void tcu_e2e_protect(uint16_t data_id, uint8_t counter, uint8_t data[8]);
/** True if byte 0 matches the CRC of the rest. */
bool tcu_e2e_crc_ok(uint16_t data_id, const uint8_t data[8]);
/** Counter of a frame (low nibble of byte 1). */
uint8_t tcu_e2e_counter(const uint8_t data[8]);
/** Classifies a received counter against the last accepted one. */
TcuCounterCheck tcu_e2e_counter_check(uint8_t last, uint8_t now, uint8_t max_delta);

#endif
