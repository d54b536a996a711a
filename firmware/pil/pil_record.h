/** @file pil_record.h  @brief Fixed little-endian byte records of the firmware cycle's inputs and
 *  outputs, so a sequence recorded from a SIL run can be replayed bit-exactly on the host
 *  and on the target (no struct layout or endianness assumptions).  Both records are the
 *  tables of hal/adcs_io.h packed field by field in table order (integers little-endian,
 *  floats as their IEEE-754 binary32 bit pattern); the output record ends with the
 *  cycle's instruction count.  tools/adcs_harness/run/adcs_io.py reads them from the same tables. */
#ifndef PIL_RECORD_H
#define PIL_RECORD_H

#include <stddef.h>
#include <stdint.h>

#include "hal/adcs_io.h"

#define PIL_IN_RECORD_BYTES  ((size_t)ADCS_SENSOR_INPUT_PACKED_BYTES)
#define PIL_OUT_RECORD_BYTES ((size_t)ADCS_CYCLE_OUTPUT_PACKED_BYTES + 4u) /* + cycle_insns */

void pil_pack_input(const AdcsSensorInput *in, uint8_t rec[PIL_IN_RECORD_BYTES]);
void pil_unpack_input(const uint8_t rec[PIL_IN_RECORD_BYTES], AdcsSensorInput *in);
void pil_pack_output(const AdcsCycleOutput *out, uint32_t cycle_insns,
                     uint8_t rec[PIL_OUT_RECORD_BYTES]);
void pil_unpack_output(const uint8_t rec[PIL_OUT_RECORD_BYTES], AdcsCycleOutput *out,
                       uint32_t *cycle_insns);

#endif
