/** @file semihost.c  @brief ARM semihosting (BKPT 0xAB on M-profile) for PIL I/O under QEMU. */
#include "bsp/mps2_an386/semihost.h"

#include <string.h>

static int32_t semihost_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm("r0") = op;
    register const void *r1 __asm("r1") = arg;
    __asm volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return (int32_t)r0;
}

int32_t semihost_open(const char *path, uint32_t mode)
{
    uint32_t args[3] = {(uint32_t)(uintptr_t)path, mode, (uint32_t)strlen(path)};
    return semihost_call(0x01u, args);
}

int32_t semihost_close(int32_t fd)
{
    uint32_t args[1] = {(uint32_t)fd};
    return semihost_call(0x02u, args);
}

int32_t semihost_read(int32_t fd, void *buf, size_t len)
{
    uint32_t args[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)buf, (uint32_t)len};
    return semihost_call(0x06u, args);
}

int32_t semihost_write(int32_t fd, const void *buf, size_t len)
{
    uint32_t args[3] = {(uint32_t)fd, (uint32_t)(uintptr_t)buf, (uint32_t)len};
    return semihost_call(0x05u, args);
}

void semihost_write0(const char *s) { (void)semihost_call(0x04u, s); }

void semihost_exit(uint32_t status)
{
    /* SYS_EXIT with ADP_Stopped_ApplicationExit; QEMU exits with the status in the
     * extended form (SYS_EXIT_EXTENDED, 0x20) so a failing PIL run fails make. */
    uint32_t args[2] = {0x20026u, status};
    (void)semihost_call(0x20u, args);
    for (;;) {
    }
}
