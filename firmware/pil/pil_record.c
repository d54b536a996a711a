/** @file pil_record.c  @brief PIL record packing (little-endian, IEEE-754 binary32), field by
 *  field from the tables of hal/adcs_io.h. */
#include "pil/pil_record.h"

#include <string.h>

/* n elements of esize bytes (1, 2, 4 or 8; a float is its 4-byte pattern) from host memory
 * to little-endian bytes and back.  Returns the bytes written/read. */
static size_t put_elems(uint8_t *p, const void *src, size_t n, size_t esize)
{
    const unsigned char *s = src;
    for (size_t k = 0; k < n; k++) {
        uint64_t v = 0;
        if (esize == 1u) {
            uint8_t x;
            memcpy(&x, s + k, 1u);
            v = x;
        } else if (esize == 2u) {
            uint16_t x;
            memcpy(&x, s + 2u * k, 2u);
            v = x;
        } else if (esize == 4u) {
            uint32_t x;
            memcpy(&x, s + 4u * k, 4u);
            v = x;
        } else {
            memcpy(&v, s + 8u * k, 8u);
        }
        for (size_t b = 0; b < esize; b++) {
            p[k * esize + b] = (uint8_t)(v >> (8u * b));
        }
    }
    return n * esize;
}

static size_t get_elems(const uint8_t *p, void *dst, size_t n, size_t esize)
{
    unsigned char *d = dst;
    for (size_t k = 0; k < n; k++) {
        uint64_t v = 0;
        for (size_t b = 0; b < esize; b++) {
            v |= (uint64_t)p[k * esize + b] << (8u * b);
        }
        if (esize == 1u) {
            uint8_t x = (uint8_t)v;
            memcpy(d + k, &x, 1u);
        } else if (esize == 2u) {
            uint16_t x = (uint16_t)v;
            memcpy(d + 2u * k, &x, 2u);
        } else if (esize == 4u) {
            uint32_t x = (uint32_t)v;
            memcpy(d + 4u * k, &x, 4u);
        } else {
            memcpy(d + 8u * k, &v, 8u);
        }
    }
    return n * esize;
}

/* A member's size must be its table shape's (no padding inside Vec3f/Quatf). */
#define PIL_SHAPE_CHECK(rec, name, kind) \
    ((void)sizeof(char[(sizeof((rec)->name) == ADCS_IO_N_##kind * ADCS_IO_ESIZE_##kind) ? 1 : -1]))

void pil_pack_input(const AdcsSensorInput *in, uint8_t rec[PIL_IN_RECORD_BYTES])
{
    size_t o = 0;
#define PIL_PUT(name, kind, units, doc) \
    PIL_SHAPE_CHECK(in, name, kind); \
    o += put_elems(rec + o, &in->name, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind);
    ADCS_SENSOR_INPUT_FIELDS(PIL_PUT)
#undef PIL_PUT
}

void pil_unpack_input(const uint8_t rec[PIL_IN_RECORD_BYTES], AdcsSensorInput *in)
{
    size_t o = 0;
    memset(in, 0, sizeof *in);
#define PIL_GET(name, kind, units, doc) \
    o += get_elems(rec + o, &in->name, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind);
    ADCS_SENSOR_INPUT_FIELDS(PIL_GET)
#undef PIL_GET
}

void pil_pack_output(const AdcsCycleOutput *out, uint32_t cycle_insns,
                     uint8_t rec[PIL_OUT_RECORD_BYTES])
{
    size_t o = 0;
#define PIL_PUT(name, kind, units, doc) \
    PIL_SHAPE_CHECK(out, name, kind); \
    o += put_elems(rec + o, &out->name, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind);
    ADCS_CYCLE_OUTPUT_FIELDS(PIL_PUT)
#undef PIL_PUT
    (void)put_elems(rec + o, &cycle_insns, 1u, 4u);
}

void pil_unpack_output(const uint8_t rec[PIL_OUT_RECORD_BYTES], AdcsCycleOutput *out,
                       uint32_t *cycle_insns)
{
    size_t o = 0;
    memset(out, 0, sizeof *out);
#define PIL_GET(name, kind, units, doc) \
    o += get_elems(rec + o, &out->name, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind);
    ADCS_CYCLE_OUTPUT_FIELDS(PIL_GET)
#undef PIL_GET
    if (cycle_insns != NULL) {
        (void)get_elems(rec + o, cycle_insns, 1u, 4u);
    }
}
