/** @file pil_io.h  @brief Where the PIL runner reads input records and writes output records:
 *  semihosted files under QEMU, stdio on the host.  Each target provides one implementation. */
#ifndef PIL_IO_H
#define PIL_IO_H

#include <stddef.h>
#include <stdint.h>

int      pil_io_open(void);                       /**< 0 on success */
int      pil_io_read(uint8_t *buf, size_t len);   /**< 1 = a full record, 0 = end, -1 = error */
int      pil_io_write(const uint8_t *buf, size_t len); /**< 0 on success */
void     pil_io_close(void);
void     pil_io_log(const char *msg);
uint32_t pil_io_insns(void);   /**< instruction counter (target) or 0 where none */

/** Replays every input record through the firmware cycle; returns the process status. */
int pil_run(void);

#endif
