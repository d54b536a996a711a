/** @file pil_serial.h  @brief The host end of the closed-loop PIL link (pil/pil_link.h) to a
 *  flight image on its board: QEMU's emulated STM32F405 (netduinoplus2), started here with
 *  its two USARTs on local unix sockets, or a real board's two serial devices.
 *
 *  USART1 carries the framed cycle exchange, USART2 the CAN frames to and from the torquer
 *  control unit as SLCAN lines.  pil_serial_exchange sends one SAMPLE (with the number of CAN
 *  frames queued by pil_serial_can_send since the previous one) and waits, bounded in wall
 *  time, for its ANSWER, its STATS and the CAN frames the ANSWER announces; those are then
 *  taken with pil_serial_can_recv.  A BOOT frame in between (a board reset) is recorded.
 *  Everything malformed is counted, nothing is fatal except silence. */
#ifndef PIL_SERIAL_H
#define PIL_SERIAL_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "hal/adcs_io.h"
#include "pil/pil_link.h"
#include "proto/can_frame.h"

#define PIL_SERIAL_CAN_QUEUE 64

typedef struct {
    const char *qemu;       /**< emulator binary ("qemu-system-arm") */
    const char *elf;        /**< flight image with the PIL link */
    const char *log_path;   /**< QEMU's own stderr/stdout (kept for the run), NULL: discard */
    double      timeout_s;  /**< [s] wall-clock bound on one exchange */
    double      boot_timeout_s; /**< [s] bound on the BOOT frame after a start */
} PilSerialParams;

typedef struct {
    uint32_t exchanges, timeouts, boots, resets_requested;
    uint32_t stale_answers;   /**< ANSWER/STATS with another seq (dropped) */
    uint32_t can_tx, can_rx;  /**< SLCAN frames to / from the board */
    uint32_t can_overflow;    /**< frames dropped because the queue was full */
    uint32_t slcan_errors;    /**< malformed lines from the board */
    uint32_t can_short;       /**< ANSWERs whose announced CAN frames did not all come */
    uint64_t link_tx_bytes, link_rx_bytes; /**< USART1, both ways */
    uint64_t can_tx_bytes, can_rx_bytes;   /**< USART2 (SLCAN text), both ways */
    PilFrameCounters frames;  /**< the host decoder's counters (bad CRC, length, junk) */
} PilSerialCounters;

typedef struct {
    PilSerialParams p;
    pid_t   pid;              /**< emulator process, 0 when none */
    int     fd_link, fd_can;  /**< USART1, USART2 */
    int     lfd_link, lfd_can;/**< listening sockets */
    char    dir[256];         /**< temporary directory of the sockets */
    PilFrameDecoder dec;
    char    line[64];
    size_t  line_len;
    CanFrame rxq[PIL_SERIAL_CAN_QUEUE];
    size_t  rxq_head, rxq_len;
    uint16_t tx_since_sample;
    PilBoot boot;             /**< the last BOOT frame */
    int     have_boot;
    PilStats stats;           /**< the last STATS frame */
    PilSerialCounters cnt;
    char    err[512];
} PilSerial;

/** Starts the emulator on p->elf and waits for its BOOT frame.  0, or -1 with a message in
 *  s->err. */
int  pil_serial_start(PilSerial *s, const PilSerialParams *p);
/** Kills the emulator and starts it again on the same image (a board reset in mid-run). */
int  pil_serial_restart(PilSerial *s);
/** Sends a PARAM frame (table index, value); the board stages it into its stored set. */
int  pil_serial_param(PilSerial *s, uint16_t index, float value);
/** Ends a PARAM burst: the board re-initialises with the stored set and answers BOOT. */
int  pil_serial_param_commit(PilSerial *s);
/** One cycle: 0 with out, insns and the STATS filled; 1 when a BOOT came instead of the
 *  ANSWER (the board reset itself, e.g. its watchdog: the sample was lost); -1 on silence
 *  (message in s->err). */
int  pil_serial_exchange(PilSerial *s, const AdcsSensorInput *in, AdcsCycleOutput *out, uint32_t *insns);
/** Queues one CAN frame to the board (written at once, announced in the next SAMPLE). */
int  pil_serial_can_send(PilSerial *s, const CanFrame *f);
/** Takes one received CAN frame: 1, or 0 when none is queued. */
int  pil_serial_can_recv(PilSerial *s, CanFrame *f);
void pil_serial_stop(PilSerial *s);

#endif
