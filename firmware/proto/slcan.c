/* SLCAN line codec; see slcan.h. */
#include "proto/slcan.h"

#include <string.h>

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
    if (f->dlc > CAN_MAX_DLC || (!ext && f->id > CAN_SFF_MASK) || (ext && f->id > 0x1FFFFFFFu) ||
        buflen < SLCAN_MAX_LINE) {
        return SLCAN_EINVAL;
    }
    size_t n = 0;
    buf[n++] = ext ? (rtr ? 'R' : 'T') : (rtr ? 'r' : 't');
    unsigned idw = ext ? 8u : 3u;
    for (unsigned k = idw; k > 0u; k--) {
        buf[n++] = HEX[(f->id >> (4u * (k - 1u))) & 0xFu];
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
    if (c >= '0' && c <= '9') {
        return c - '0';
    }
    if (c >= 'A' && c <= 'F') {
        return c - 'A' + 10;
    }
    if (c >= 'a' && c <= 'f') {
        return c - 'a' + 10;
    }
    return -1;
}

int slcan_parse(const char *line, size_t len, CanFrame *f)
{
    memset(f, 0, sizeof(*f));
    if (len == 0u) {
        return 0; /* bare acknowledge */
    }
    char c = line[0];
    if (c != 't' && c != 'T' && c != 'r' && c != 'R') {
        return 0; /* command, version reply, 'z'/'Z' transmit acknowledge, ... */
    }
    bool ext = (c == 'T' || c == 'R');
    bool rtr = (c == 'r' || c == 'R');
    size_t idw = ext ? 8u : 3u;
    if (len < 1u + idw + 1u) {
        return SLCAN_EINVAL;
    }
    uint32_t id = 0;
    for (size_t k = 0; k < idw; k++) {
        int h = hexval(line[1u + k]);
        if (h < 0) {
            return SLCAN_EINVAL;
        }
        id = (id << 4) | (uint32_t)h;
    }
    if ((!ext && id > CAN_SFF_MASK) || (ext && id > 0x1FFFFFFFu)) {
        return SLCAN_EINVAL;
    }
    char d = line[1u + idw];
    if (d < '0' || d > '8') {
        return SLCAN_EINVAL;
    }
    uint8_t dlc = (uint8_t)(d - '0');
    size_t need = 1u + idw + 1u + (rtr ? 0u : 2u * (size_t)dlc);
    /* Trailing 4-hex-digit timestamp (adapter "Z1" mode) is allowed and ignored. */
    if (len != need && len != need + 4u) {
        return SLCAN_EINVAL;
    }
    for (size_t i = need; i < len; i++) {
        if (hexval(line[i]) < 0) {
            return SLCAN_EINVAL;
        }
    }
    if (!rtr) {
        for (size_t i = 0; i < dlc; i++) {
            int hi = hexval(line[2u + idw + 2u * i]);
            int lo = hexval(line[3u + idw + 2u * i]);
            if (hi < 0 || lo < 0) {
                return SLCAN_EINVAL;
            }
            f->data[i] = (uint8_t)((unsigned)hi << 4 | (unsigned)lo);
        }
    }
    f->id = id;
    f->dlc = dlc;
    f->flags = (uint8_t)((ext ? CAN_FLAG_EXT : 0u) | (rtr ? CAN_FLAG_RTR : 0u));
    return 1;
}

void slcan_decoder_init(SlcanDecoder *d) { memset(d, 0, sizeof *d); }

int slcan_feed(SlcanDecoder *d, char c, CanFrame *f)
{
    if (c != '\r' && c != '\n' && c != '\a') {
        if (d->len < sizeof d->line) {
            d->line[d->len++] = c;
        } else {
            d->overflow = true;
        }
        return 0;
    }
    bool over = d->overflow;
    size_t n = d->len;
    d->len = 0u;
    d->overflow = false;
    if (over) {
        d->cnt.errors++;
        return SLCAN_EINVAL;
    }
    int rc = slcan_parse(d->line, n, f);
    if (rc == 1) {
        d->cnt.frames++;
    } else if (rc == 0) {
        d->cnt.ignored++;
    } else {
        d->cnt.errors++;
    }
    return rc;
}
