/** @file adcs_io_pattern.h  @brief The known test pattern of the cycle's I/O records
 *  (hal/adcs_io.h), one definition for every host program that fills a record with it:
 *  tools/c/adcs_io_dump.c (--pattern: PIL records for the Python reader's test),
 *  tests/unit/sim/test_io_contract.c (LCM and PIL round trips) and tools/c/adcs_io_can.c (the
 *  fields the CAN transport does not carry).  Filled by the tables, so a new field is in.
 *
 *  Element k of field i (table order, 0-based): a float i + 1 + (k + 1)/8, or an unsigned
 *  integer whose byte b (least significant first) is (8i + 2k + b + 1) mod 256.
 *  tests/py/test_io_contract.py restates the formula on the Python side. */
#ifndef ADCS_IO_PATTERN_H
#define ADCS_IO_PATTERN_H

#include <stdint.h>
#include <string.h>

#include "hal/adcs_io.h"

/** Writes the pattern of field `field` (n elements of esize bytes, floats if is_float). */
static inline void adcs_io_pattern_elems(void *dst, int field, int n, int esize, int is_float)
{
    unsigned char *d = dst;
    for (int k = 0; k < n; k++) {
        if (is_float) {
            float x = (float)(field + 1) + (float)(k + 1) * 0.125f;
            memcpy(d + 4 * k, &x, 4);
            continue;
        }
        uint64_t v = 0u; /* the value is what matters, not how the host lays out bytes */
        for (int b = 0; b < esize; b++) {
            v |= (uint64_t)((unsigned)(8 * field + 2 * k + b + 1) & 0xffu) << (8 * b);
        }
        if (esize == 1) {
            uint8_t x = (uint8_t)v;
            memcpy(d + k, &x, 1);
        } else if (esize == 2) {
            uint16_t x = (uint16_t)v;
            memcpy(d + 2 * k, &x, 2);
        } else if (esize == 4) {
            uint32_t x = (uint32_t)v;
            memcpy(d + 4 * k, &x, 4);
        } else {
            memcpy(d + 8 * k, &v, 8);
        }
    }
}

static inline void adcs_io_pattern_input(AdcsSensorInput *in)
{
    int i = 0;
    memset(in, 0, sizeof *in);
#define ADCS_IO_PAT(name, kind, units, doc) \
    adcs_io_pattern_elems(&in->name, i++, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind, ADCS_IO_ISF_##kind);
    ADCS_SENSOR_INPUT_FIELDS(ADCS_IO_PAT)
#undef ADCS_IO_PAT
}

/** The output record; *trailer (if not NULL) gets the U32 pattern of the field after the last
 *  (the PIL output record's instruction count). */
static inline void adcs_io_pattern_output(AdcsCycleOutput *out, uint32_t *trailer)
{
    int i = 0;
    memset(out, 0, sizeof *out);
#define ADCS_IO_PAT(name, kind, units, doc) \
    adcs_io_pattern_elems(&out->name, i++, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind, ADCS_IO_ISF_##kind);
    ADCS_CYCLE_OUTPUT_FIELDS(ADCS_IO_PAT)
#undef ADCS_IO_PAT
    if (trailer != NULL) {
        adcs_io_pattern_elems(trailer, i, 1, 4, 0);
    }
}

#endif
