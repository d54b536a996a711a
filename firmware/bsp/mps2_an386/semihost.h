/** @file semihost.h  @brief ARM semihosting calls used by the QEMU PIL target (mps2-an386). */
#ifndef BSP_SEMIHOST_H
#define BSP_SEMIHOST_H

#include <stddef.h>
#include <stdint.h>

int32_t semihost_open(const char *path, uint32_t mode); /**< ISO mode index: 1 = "rb", 5 = "wb"; -1 on error */
int32_t semihost_close(int32_t fd);
/** Returns the number of bytes NOT read (0 = all read), as the semihosting ABI does. */
int32_t semihost_read(int32_t fd, void *buf, size_t len);
int32_t semihost_write(int32_t fd, const void *buf, size_t len);
void    semihost_write0(const char *s);   /**< to the debug console (stderr of QEMU) */
void    semihost_exit(uint32_t status) __attribute__((noreturn));

#endif
