/** @file pil_target.c  @brief PIL I/O on QEMU mps2-an386: semihosted files in QEMU's working
 *  directory, instruction counts from the icount-driven timer, exit status to QEMU. */
#include "bsp/mps2_an386/insn_counter.h"
#include "bsp/mps2_an386/semihost.h"
#include "pil/pil_io.h"

static int32_t fd_in = -1, fd_out = -1;

int pil_io_open(void)
{
    insn_counter_init();
    fd_in = semihost_open("pil_in.bin", 1u);   /* "rb" */
    fd_out = semihost_open("pil_out.bin", 5u); /* "wb" */
    return (fd_in < 0 || fd_out < 0) ? -1 : 0;
}

int pil_io_read(uint8_t *buf, size_t len)
{
    int32_t left = semihost_read(fd_in, buf, len);
    if (left == (int32_t)len) {
        return 0;
    }
    return left == 0 ? 1 : -1;
}

int pil_io_write(const uint8_t *buf, size_t len) { return semihost_write(fd_out, buf, len) == 0 ? 0 : -1; }

void pil_io_close(void)
{
    if (fd_in >= 0) {
        (void)semihost_close(fd_in);
    }
    if (fd_out >= 0) {
        (void)semihost_close(fd_out);
    }
}

void pil_io_log(const char *msg) { semihost_write0(msg); }

uint32_t pil_io_insns(void) { return insn_counter_ticks() * INSN_PER_TICK; }

int main(void);
int main(void) { semihost_exit((uint32_t)pil_run()); }
