/* SLCAN (Lawicel ASCII) backend over a serial device or pseudo-terminal.
 * Host role: on open it sends "C\r" (close), "S<n>\r" (bitrate), "O\r" (open); frames go
 * out as "t<id3><dlc><data>\r" / "T<id8><dlc><data>\r" / "r.."/"R.." (remote) and come in
 * the same way.  Acknowledges ("\r", "\a", "z", "Z") and commands from the peer are ignored;
 * malformed frame lines and over-long lines are counted in rx_errors and dropped.  The line
 * codec and decoder are the portable firmware/proto/slcan.{h,c} (the flight board's PIL link
 * speaks the same lines on its USART). */
#define _DEFAULT_SOURCE
#include "bsp/host/can_backend.h"

#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <termios.h>
#include <unistd.h>

typedef struct {
    CanBackend   base;
    int          fd;
    SlcanDecoder dec; /* the portable line decoder (proto/slcan.h) */
    char         rbuf[256];
    size_t       rpos, rlen;
} Slcan;

/* The codec's error code is the backends' (tests and callers compare with CAN_BE_EINVAL). */
typedef char slcan_einval_is_can_be_einval[(SLCAN_EINVAL == CAN_BE_EINVAL) ? 1 : -1];

static int write_all(int fd, const char *s, size_t n)
{
    size_t off = 0;
    int spins = 0;
    while (off < n) {
        ssize_t w = write(fd, s + off, n - off);
        if (w > 0) {
            off += (size_t)w;
        } else if (w < 0 && (errno == EAGAIN || errno == EINTR) && spins++ < 1000) {
            if (off == 0 && errno == EAGAIN) {
                return CAN_BE_EAGAIN; /* nothing written: the caller may retry */
            }
            usleep(100); /* a partial line must be finished or the stream desyncs */
        } else {
            return CAN_BE_EIO;
        }
    }
    return CAN_BE_OK;
}

static int sl_send(CanBackend *b, const CanFrame *f)
{
    Slcan *s = (Slcan *)b;
    char buf[SLCAN_MAX_LINE];
    int n = slcan_format(f, buf, sizeof(buf));
    if (n < 0) {
        b->tx_errors++;
        return n;
    }
    int rc = write_all(s->fd, buf, (size_t)n);
    if (rc == CAN_BE_OK) {
        b->tx_frames++;
    } else {
        b->tx_errors++;
    }
    return rc;
}

static int sl_recv(CanBackend *b, CanFrame *f)
{
    Slcan *s = (Slcan *)b;
    for (;;) {
        if (s->rpos == s->rlen) {
            ssize_t r = read(s->fd, s->rbuf, sizeof(s->rbuf));
            if (r == 0) {
                return CAN_BE_NONE; /* pty with no writer yet, or EOF */
            }
            if (r < 0) {
                return (errno == EAGAIN || errno == EINTR) ? CAN_BE_NONE : CAN_BE_EIO;
            }
            s->rpos = 0;
            s->rlen = (size_t)r;
        }
        while (s->rpos < s->rlen) {
            int rc = slcan_feed(&s->dec, s->rbuf[s->rpos++], f);
            if (rc == 1) {
                b->rx_frames++;
                return CAN_BE_FRAME;
            }
            if (rc < 0) {
                b->rx_errors++;
            }
        }
    }
}

static int sl_fd(CanBackend *b)
{
    return ((Slcan *)b)->fd;
}

static void sl_set_time(CanBackend *b, uint64_t t_us)
{
    (void)b;
    (void)t_us;
}

static void sl_close(CanBackend *b)
{
    Slcan *s = (Slcan *)b;
    (void)write_all(s->fd, "C\r", 2u);
    close(s->fd);
    free(s);
}

CanBackend *can_slcan_open(const char *device, uint32_t bitrate, char *err, size_t errlen)
{
    int code = slcan_bitrate_code(bitrate);
    if (code < 0) {
        snprintf(err, errlen, "slcan: bitrate %u has no S-code (10k,20k,50k,100k,125k,250k,"
                 "500k,800k,1M)", bitrate);
        return NULL;
    }
    int fd = open(device, O_RDWR | O_NOCTTY | O_NONBLOCK);
    if (fd < 0) {
        snprintf(err, errlen, "slcan: cannot open %s: %s", device, strerror(errno));
        return NULL;
    }
    struct termios tio;
    if (tcgetattr(fd, &tio) == 0) {
        /* raw 8N1: the SLCAN stream is ASCII but must not be cooked (no echo, no CR->NL) */
        tio.c_iflag &= (tcflag_t) ~(IGNBRK | BRKINT | PARMRK | ISTRIP | INLCR | IGNCR | ICRNL |
                                    IXON | IXOFF);
        tio.c_oflag &= (tcflag_t)~OPOST;
        tio.c_lflag &= (tcflag_t) ~(ECHO | ECHONL | ICANON | ISIG | IEXTEN);
        tio.c_cflag &= (tcflag_t) ~(CSIZE | PARENB);
        tio.c_cflag |= CS8 | CLOCAL | CREAD;
        tio.c_cc[VMIN] = 0;
        tio.c_cc[VTIME] = 0;
        (void)cfsetispeed(&tio, B115200);
        (void)cfsetospeed(&tio, B115200);
        if (tcsetattr(fd, TCSANOW, &tio) != 0) {
            snprintf(err, errlen, "slcan: cannot configure %s: %s", device, strerror(errno));
            close(fd);
            return NULL;
        }
    } /* not a tty (a FIFO or a file in tests): use as is */
    Slcan *s = calloc(1, sizeof(*s));
    if (s == NULL) {
        close(fd);
        snprintf(err, errlen, "slcan: out of memory");
        return NULL;
    }
    s->fd = fd;
    slcan_decoder_init(&s->dec);
    s->base.kind = "slcan";
    s->base.send = sl_send;
    s->base.recv = sl_recv;
    s->base.fd = sl_fd;
    s->base.set_time = sl_set_time;
    s->base.close = sl_close;
    char init[16];
    int n = snprintf(init, sizeof(init), "C\rS%d\rO\r", code);
    if (write_all(fd, init, (size_t)n) != CAN_BE_OK) {
        snprintf(err, errlen, "slcan: cannot write to %s", device);
        close(fd);
        free(s);
        return NULL;
    }
    return &s->base;
}
