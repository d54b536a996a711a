/* PIL serial link framing; see pil_frame.h. */
#include "proto/pil_frame.h"

#include <string.h>

uint16_t pil_crc16(uint16_t crc, const uint8_t *p, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        uint32_t c = (uint32_t)crc ^ ((uint32_t)p[i] << 8);
        for (int b = 0; b < 8; b++) {
            c = (c & 0x8000u) != 0u ? ((c << 1) ^ 0x1021u) : (c << 1);
        }
        crc = (uint16_t)(c & 0xFFFFu);
    }
    return crc;
}

static void put_u16(uint8_t *p, uint16_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)(v >> 8);
}

static uint16_t get_u16(const uint8_t *p) { return (uint16_t)(p[0] | (uint16_t)((uint16_t)p[1] << 8)); }

size_t pil_frame_encode(uint8_t type, uint32_t seq, const uint8_t *payload, uint16_t len,
                        uint8_t *out, size_t out_size)
{
    size_t n = PIL_FRAME_HEADER + (size_t)len + PIL_FRAME_TRAILER;
    if (len > PIL_FRAME_MAX_PAYLOAD || n > out_size) {
        return 0u;
    }
    out[0] = PIL_FRAME_SOF0;
    out[1] = PIL_FRAME_SOF1;
    out[2] = type;
    for (int k = 0; k < 4; k++) {
        out[3 + k] = (uint8_t)(seq >> (8 * k));
    }
    put_u16(out + 7, len);
    if (len > 0u) {
        memcpy(out + PIL_FRAME_HEADER, payload, len);
    }
    put_u16(out + PIL_FRAME_HEADER + len, pil_crc16(0xFFFFu, out + 2, PIL_FRAME_HEADER - 2u + (size_t)len));
    return n;
}

void pil_frame_decoder_init(PilFrameDecoder *d, PilFrameLenFn len_for)
{
    memset(d, 0, sizeof *d);
    d->len_for = len_for;
}

/* Drops the first n buffered bytes. */
static void drop(PilFrameDecoder *d, size_t n)
{
    memmove(d->buf, d->buf + n, d->pos - n);
    d->pos -= n;
}

/* Drops bytes until the buffer starts with a (possible) start marker. */
static void align(PilFrameDecoder *d)
{
    size_t k = 0;
    while (k < d->pos && !(d->buf[k] == PIL_FRAME_SOF0 && (k + 1u >= d->pos || d->buf[k + 1u] == PIL_FRAME_SOF1))) {
        k++;
    }
    d->cnt.junk_bytes += (uint32_t)k;
    drop(d, k);
}

bool pil_frame_feed(PilFrameDecoder *d, uint8_t byte, PilFrame *f)
{
    if (d->need > 0u) { /* the frame delivered last time */
        drop(d, d->need);
        d->need = 0u;
    }
    d->buf[d->pos++] = byte; /* room: every frame kept is at most PIL_FRAME_MAX */
    for (;;) {
        align(d);
        if (d->pos < PIL_FRAME_HEADER) {
            return false;
        }
        uint8_t type = d->buf[2];
        uint16_t len = get_u16(d->buf + 7);
        uint16_t allowed = d->len_for != NULL ? d->len_for(type) : 0u;
        if (allowed == 0u || len != allowed || len > PIL_FRAME_MAX_PAYLOAD) {
            d->cnt.bad_len++;
            drop(d, 1u); /* resynchronise on the next marker */
            continue;
        }
        size_t n = PIL_FRAME_HEADER + (size_t)len + PIL_FRAME_TRAILER;
        if (d->pos < n) {
            return false;
        }
        uint16_t crc = pil_crc16(0xFFFFu, d->buf + 2, PIL_FRAME_HEADER - 2u + (size_t)len);
        if (crc != get_u16(d->buf + PIL_FRAME_HEADER + len)) {
            d->cnt.bad_crc++;
            drop(d, 1u);
            continue;
        }
        f->type = type;
        f->seq = (uint32_t)d->buf[3] | ((uint32_t)d->buf[4] << 8) | ((uint32_t)d->buf[5] << 16) |
                 ((uint32_t)d->buf[6] << 24);
        f->len = len;
        f->payload = d->buf + PIL_FRAME_HEADER;
        d->cnt.frames++;
        d->need = (uint16_t)n; /* dropped at the next byte: the payload stays valid till then */
        return true;
    }
}
