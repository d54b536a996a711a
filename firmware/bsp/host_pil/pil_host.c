/** @file pil_host.c  @brief Host build of the PIL runner: the same records through stdio, so
 *  the host and target outputs of one input sequence can be compared.
 *  Usage: pil_host <input.bin> <output.bin> */
#include <stdio.h>

#include "pil/pil_io.h"

static const char *path_in, *path_out;
static FILE *f_in, *f_out;

int pil_io_open(void)
{
    f_in = fopen(path_in, "rb");
    f_out = fopen(path_out, "wb");
    return (f_in == NULL || f_out == NULL) ? -1 : 0;
}

int pil_io_read(uint8_t *buf, size_t len)
{
    size_t n = fread(buf, 1, len, f_in);
    if (n == 0 && feof(f_in)) {
        return 0;
    }
    return n == len ? 1 : -1;
}

int pil_io_write(const uint8_t *buf, size_t len) { return fwrite(buf, 1, len, f_out) == len ? 0 : -1; }

void pil_io_close(void)
{
    if (f_in != NULL) {
        fclose(f_in);
    }
    if (f_out != NULL && fclose(f_out) != 0) {
        fprintf(stderr, "pil_host: error closing %s\n", path_out);
    }
}

void pil_io_log(const char *msg) { fputs(msg, stderr); }

uint32_t pil_io_insns(void) { return 0u; }

int main(int argc, char **argv)
{
    if (argc != 3) {
        fprintf(stderr, "usage: %s <input.bin> <output.bin>\n", argv[0]);
        return 2;
    }
    path_in = argv[1];
    path_out = argv[2];
    return pil_run();
}
