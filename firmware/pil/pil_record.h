/** @file pil_record.h  @brief Fixed little-endian byte records of the firmware cycle's inputs and
 *  outputs, so a sequence recorded from a SIL run can be replayed bit-exactly on the host
 *  and on the target (no struct layout or endianness assumptions). */
#ifndef PIL_RECORD_H
#define PIL_RECORD_H

#include <stddef.h>
#include <stdint.h>

#include "app/adcs_io.h"

#define PIL_IN_RECORD_BYTES  92u
#define PIL_OUT_RECORD_BYTES 108u

void pil_pack_input(const AdcsSensorInput *in, uint8_t rec[PIL_IN_RECORD_BYTES]);
void pil_unpack_input(const uint8_t rec[PIL_IN_RECORD_BYTES], AdcsSensorInput *in);
void pil_pack_output(const AdcsCycleOutput *out, uint32_t cycle_insns,
                     uint8_t rec[PIL_OUT_RECORD_BYTES]);

#endif
