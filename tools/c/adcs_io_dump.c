/* Prints the cycle's I/O contract (firmware/hal/adcs_io.h) as JSON for the Python tools:
 * the input-valid bits, the modes, and each record's fields with their shape, units, the
 * C struct's offset and size, and the packed PIL record's layout (tools/adcs_harness/run/adcs_io.py reads it;
 * the build writes it to build/gen/adcs_io.json).  Generated from the same X-macro tables
 * as the structs, so it cannot disagree with them.
 *   adcs_io_dump [OUT.json]        (stdout without an argument)
 *   adcs_io_dump --pattern DIR     writes DIR/sensor_input.bin and DIR/cycle_output.bin: one
 *                                  PIL record each of the known pattern (bsp/host/adcs_io_pattern.h:
 *                                  element k of field i: float i + 1 + (k + 1)/8; integer byte
 *                                  b = 8i + 2k + b + 1), for the test that the Python reader
 *                                  decodes every field */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "bsp/host/adcs_io_pattern.h"
#include "hal/adcs_io.h"
#include "pil/pil_record.h"

static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s != '\0'; s++) {
        if (*s == '"' || *s == '\\') fputc('\\', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

static void field(FILE *f, int *first, const char *name, const char *kind, int n, int esize,
                  const char *fmt, int is_float, const char *units, const char *doc,
                  size_t offset, size_t size)
{
    fprintf(f, "%s\n      {\"name\": ", *first ? "" : ",");
    *first = 0;
    json_str(f, name);
    fprintf(f, ", \"kind\": \"%s\", \"n\": %d, \"esize\": %d, \"fmt\": \"%s\", \"float\": %s, "
            "\"offset\": %zu, \"size\": %zu, \"units\": ",
            kind, n, esize, fmt, is_float ? "true" : "false", offset, size);
    json_str(f, units);
    fputs(", \"doc\": ", f);
    json_str(f, doc);
    fputc('}', f);
}

static int write_file(const char *dir, const char *name, const uint8_t *rec, size_t n)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "wb");
    if (f == NULL || fwrite(rec, 1, n, f) != n || fclose(f) != 0) {
        perror(path);
        return 1;
    }
    return 0;
}

static int write_patterns(const char *dir)
{
    AdcsSensorInput in;
    AdcsCycleOutput out;
    uint8_t rin[PIL_IN_RECORD_BYTES], rout[PIL_OUT_RECORD_BYTES];
    uint32_t insns; /* the trailer is the field after the last */
    adcs_io_pattern_input(&in);
    adcs_io_pattern_output(&out, &insns);
    pil_pack_input(&in, rin);
    pil_pack_output(&out, insns, rout);
    return write_file(dir, "sensor_input.bin", rin, sizeof rin) ||
           write_file(dir, "cycle_output.bin", rout, sizeof rout);
}

int main(int argc, char **argv)
{
    FILE *f = stdout;
    if (argc == 3 && strcmp(argv[1], "--pattern") == 0) {
        return write_patterns(argv[2]);
    }
    if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
        fprintf(stderr, "usage: adcs_io_dump [OUT.json] | --pattern DIR\n");
        return 2;
    }
    if (argc == 2 && (f = fopen(argv[1], "w")) == NULL) {
        perror(argv[1]);
        return 1;
    }
    int first = 1;
    fputs("{\n  \"in_bits\": {", f);
#define BIT(name, bit, doc) fprintf(f, "%s\"%s\": %u", first ? "" : ", ", #name, (unsigned)ADCS_IN_##name); first = 0;
    ADCS_IN_BITS(BIT)
#undef BIT
    fputs("},\n  \"modes\": [", f);
    first = 1;
#define MODE(name, value, doc) \
    fprintf(f, "%s\n    {\"name\": \"%s\", \"value\": %d, \"doc\": ", first ? "" : ",", #name, (int)(value)); \
    json_str(f, doc); fputc('}', f); first = 0;
    ADCS_MODE_TABLE(MODE)
#undef MODE
    fputs("\n  ],\n  \"records\": {\n    \"sensor_input\": {\"c_type\": \"AdcsSensorInput\", ", f);
    fprintf(f, "\"c_size\": %zu, \"packed_bytes\": %zu, \"trailer\": [], \"fields\": [",
            sizeof(AdcsSensorInput), PIL_IN_RECORD_BYTES);
    first = 1;
#define FIELD_IN(name, kind, units, doc) \
    field(f, &first, #name, #kind, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind, ADCS_IO_PYFMT_##kind, \
          ADCS_IO_ISF_##kind, units, doc, offsetof(AdcsSensorInput, name), sizeof(((AdcsSensorInput *)0)->name));
    ADCS_SENSOR_INPUT_FIELDS(FIELD_IN)
#undef FIELD_IN
    fputs("]},\n    \"cycle_output\": {\"c_type\": \"AdcsCycleOutput\", ", f);
    fprintf(f, "\"c_size\": %zu, \"packed_bytes\": %zu, ", sizeof(AdcsCycleOutput),
            PIL_OUT_RECORD_BYTES);
    fputs("\"trailer\": [{\"name\": \"insns\", \"fmt\": \"I\", \"doc\": \"instructions the cycle took "
          "(PIL)\"}], \"fields\": [", f);
    first = 1;
#define FIELD_OUT(name, kind, units, doc) \
    field(f, &first, #name, #kind, ADCS_IO_N_##kind, ADCS_IO_ESIZE_##kind, ADCS_IO_PYFMT_##kind, \
          ADCS_IO_ISF_##kind, units, doc, offsetof(AdcsCycleOutput, name), sizeof(((AdcsCycleOutput *)0)->name));
    ADCS_CYCLE_OUTPUT_FIELDS(FIELD_OUT)
#undef FIELD_OUT
    fputs("]}\n  }\n}\n", f);
    if (f != stdout && fclose(f) != 0) {
        perror(argv[1]);
        return 1;
    }
    return 0;
}
