/* SLCAN (Lawicel ASCII) backend over a serial device or pseudo-terminal.
 * Host role: on open it sends "C\r" (close), "S<n>\r" (bitrate), "O\r" (open); frames go
 * out as "t<id3><dlc><data>\r" / "T<id8><dlc><data>\r" / "r.."/"R.." (remote) and come in
 * the same way.  Acknowledges ("\r", "\a", "z", "Z") and commands from the peer are ignored;
 * malformed frame lines and over-long lines are counted in rx_errors and dropped. */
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
    CanBackend base;
    int        fd;
    char       line[64];
    size_t     len;
    bool       overflow; /* current line too long: drop it whole */
    char       rbuf[256];
    size_t     rpos, rlen;
} Slcan;

static const char HEX[] = "0123456789ABCDEF";

int slcan_bitrate_code(uint32_t bitrate)
{
    static const uint32_t rates[] = {10000u, 20000u, 50000u, 100000u, 125000u,
                                     250000u, 500000u, 800000u, 1000000u};
    for (int i = 0; i < 9; i++) {
        if (rates[i] == bitrate) {
            return i;
        }
    }
    return -1;
}

int slcan_format(const CanFrame *f, char *buf, size_t buflen)
{
    bool ext = (f->flags & CAN_FLAG_EXT) != 0u;
    bool rtr = (f->flags & CAN_FLAG_RTR) != 0u;
    if (f->dlc > 8u || (!ext && f->id > 0x7FFu) || (ext && f->id > 0x1FFFFFFFu) ||
        buflen < SLCAN_MAX_LINE) {
        return CAN_BE_EINVAL;
    }
    size_t n = 0;
    buf[n++] = ext ? (rtr ? 'R' : 'T') : (rtr ? 'r' : 't');
    int idw = ext ? 8 : 3;
    for (int k = idw - 1; k >= 0; k--) {
        buf[n++] = HEX[(f->id >> (4 * k)) & 0xFu];
    }
    buf[n++] = (char)('0' + f->dlc);
    if (!rtr) {
        for (unsigned i = 0; i < f->dlc; i++) {
            buf[n++] = HEX[f->data[i] >> 4];
            buf[n++] = HEX[f->data[i] & 0xFu];
        }
    }
    buf[n++] = '\r';
    buf[n] = '\0';
    return (int)n;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

int slcan_parse(const char *line, size_t len, CanFrame *f)
{
    memset(f, 0, sizeof(*f));
    if (len == 0) {
        return 0; /* bare acknowledge */
    }
    char c = line[0];
    bool ext = (c == 'T' || c == 'R');
    bool rtr = (c == 'r' || c == 'R');
    if (c != 't' && c != 'T' && c != 'r' && c != 'R') {
        return 0; /* command, version reply, 'z'/'Z' transmit acknowledge, ... */
    }
    size_t idw = ext ? 8u : 3u;
    if (len < 1u + idw + 1u) {
        return CAN_BE_EINVAL;
    }
    uint32_t id = 0;
    for (size_t k = 0; k < idw; k++) {
        int h = hexval(line[1 + k]);
        if (h < 0) return CAN_BE_EINVAL;
        id = (id << 4) | (uint32_t)h;
    }
    if ((!ext && id > 0x7FFu) || (ext && id > 0x1FFFFFFFu)) {
        return CAN_BE_EINVAL;
    }
    char d = line[1 + idw];
    if (d < '0' || d > '8') {
        return CAN_BE_EINVAL;
    }
    uint8_t dlc = (uint8_t)(d - '0');
    size_t need = 1u + idw + 1u + (rtr ? 0u : 2u * dlc);
    /* Trailing 4-hex-digit timestamp (adapter "Z1" mode) is allowed and ignored. */
    if (len != need && len != need + 4u) {
        return CAN_BE_EINVAL;
    }
    for (size_t i = need; i < len; i++) {
        if (hexval(line[i]) < 0) return CAN_BE_EINVAL;
    }
    if (!rtr) {
        for (unsigned i = 0; i < dlc; i++) {
            int hi = hexval(line[2 + idw + 2 * i]);
            int lo = hexval(line[3 + idw + 2 * i]);
            if (hi < 0 || lo < 0) return CAN_BE_EINVAL;
            f->data[i] = (uint8_t)(hi << 4 | lo);
        }
    }
    f->id = id;
    f->dlc = dlc;
    f->flags = (uint8_t)((ext ? CAN_FLAG_EXT : 0u) | (rtr ? CAN_FLAG_RTR : 0u));
    return 1;
}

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
            char c = s->rbuf[s->rpos++];
            if (c == '\r' || c == '\n' || c == '\a') {
                bool over = s->overflow;
                size_t n = s->len;
                s->len = 0;
                s->overflow = false;
                if (over) {
                    b->rx_errors++;
                    continue;
                }
                int rc = slcan_parse(s->line, n, f);
                if (rc == 1) {
                    b->rx_frames++;
                    return CAN_BE_FRAME;
                }
                if (rc < 0) {
                    b->rx_errors++;
                }
                continue;
            }
            if (s->len < sizeof(s->line)) {
                s->line[s->len++] = c;
            } else {
                s->overflow = true;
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
