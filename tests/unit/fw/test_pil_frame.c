/* Check suite for firmware/proto/pil_frame: the CRC against its catalogue check value, a
 * frame's bytes against the layout written out by hand, and the decoder under garbling,
 * truncation, junk and random noise (every good frame after a bad one is recovered; nothing
 * with a bad CRC is ever delivered). */
#include <check.h>
#include <string.h>

#include "proto/pil_frame.h"
#include "test_util.h"

static uint16_t lens(uint8_t type)
{
    return type == PIL_FRAME_SAMPLE ? 12u : type == PIL_FRAME_ANSWER ? 5u : 0u;
}

START_TEST(test_crc_check_value)
{
    /* CRC-16/CCITT-FALSE catalogue check value over "123456789" */
    ck_assert_uint_eq(pil_crc16(0xFFFFu, (const uint8_t *)"123456789", 9), 0x29B1u);
}
END_TEST

START_TEST(test_layout_by_hand)
{
    uint8_t p[5] = {1, 2, 3, 4, 5}, out[64];
    size_t n = pil_frame_encode(PIL_FRAME_ANSWER, 0x11223344u, p, 5, out, sizeof out);
    ck_assert_uint_eq(n, 9 + 5 + 2);
    const uint8_t head[9] = {0xA5, 0x5A, 2, 0x44, 0x33, 0x22, 0x11, 5, 0};
    ck_assert_int_eq(memcmp(out, head, 9), 0);
    ck_assert_int_eq(memcmp(out + 9, p, 5), 0);
    uint16_t crc = pil_crc16(0xFFFFu, out + 2, 7 + 5);
    ck_assert_uint_eq(out[14], crc & 0xFFu);
    ck_assert_uint_eq(out[15], crc >> 8);
    ck_assert_uint_eq(pil_frame_encode(PIL_FRAME_ANSWER, 0, p, 5, out, 15), 0); /* no room */
    ck_assert_uint_eq(pil_frame_encode(PIL_FRAME_ANSWER, 0, p, PIL_FRAME_MAX_PAYLOAD + 1u, out, sizeof out), 0);
}
END_TEST

/* Feeds n bytes; returns how many frames came out (their seqs in seqs). */
static int feed_all(PilFrameDecoder *d, const uint8_t *b, size_t n, uint32_t *seqs)
{
    int k = 0;
    PilFrame f;
    for (size_t i = 0; i < n; i++) {
        if (pil_frame_feed(d, b[i], &f)) {
            ck_assert_uint_eq(f.len, lens(f.type));
            seqs[k++] = f.seq;
        }
    }
    return k;
}

START_TEST(test_garbled_truncated_and_junk_recovered)
{
    uint8_t s[12] = {0}, stream[512];
    size_t n = 0;
    for (int i = 0; i < 12; i++) s[i] = (uint8_t)(0xA5 ^ i); /* payload full of near-markers */
    stream[n++] = 0x00; stream[n++] = 0xA5; stream[n++] = 0x13; /* junk, a lone marker byte */
    n += pil_frame_encode(PIL_FRAME_SAMPLE, 1u, s, 12, stream + n, sizeof stream - n);
    size_t f2 = n;
    n += pil_frame_encode(PIL_FRAME_SAMPLE, 2u, s, 12, stream + n, sizeof stream - n);
    stream[f2 + 12] ^= 0x40u; /* frame 2 garbled in its payload */
    size_t f3 = n;
    n += pil_frame_encode(PIL_FRAME_SAMPLE, 3u, s, 12, stream + n, sizeof stream - n);
    n = f3 + 10; /* frame 3 cut after 10 bytes ... */
    n += pil_frame_encode(PIL_FRAME_SAMPLE, 4u, s, 12, stream + n, sizeof stream - n); /* ... then 4 */
    n += pil_frame_encode(9u, 5u, s, 12, stream + n, sizeof stream - n); /* unknown type */
    n += pil_frame_encode(PIL_FRAME_ANSWER, 6u, s, 5, stream + n, sizeof stream - n);
    PilFrameDecoder d;
    pil_frame_decoder_init(&d, lens);
    uint32_t seqs[8];
    int k = feed_all(&d, stream, n, seqs);
    ck_assert_int_eq(k, 3);
    ck_assert_uint_eq(seqs[0], 1u);
    ck_assert_uint_eq(seqs[1], 4u);
    ck_assert_uint_eq(seqs[2], 6u);
    ck_assert_uint_eq(d.cnt.frames, 3u);
    ck_assert_uint_ge(d.cnt.bad_crc, 1u);      /* frame 2 (frame 3's cut bytes may add one) */
    ck_assert_uint_ge(d.cnt.bad_len, 1u);      /* the unknown type */
    ck_assert_uint_ge(d.cnt.junk_bytes, 3u);
}
END_TEST

START_TEST(test_noise_never_delivers_a_bad_frame)
{
    /* 200 kB of pseudo-random bytes with good frames spliced in every ~1 kB: every good frame
     * comes out in order, and the noise delivers nothing (a random 16-bit CRC match in a valid
     * header is possible in principle: ~4e-5 per header, none for this fixed seed). */
    static uint8_t stream[210000];
    uint32_t r = 0xC0FFEEu;
    size_t n = 0;
    uint32_t next = 100u, want = 0u;
    uint8_t s[12];
    while (n < 200000u) {
        r = r * 1664525u + 1013904223u;
        stream[n++] = (uint8_t)(r >> 24);
        if (n % 1000u == 0u) {
            for (int i = 0; i < 12; i++) s[i] = (uint8_t)(r >> i);
            n += pil_frame_encode(PIL_FRAME_SAMPLE, next++, s, 12, stream + n, sizeof stream - n);
            want++;
        }
    }
    PilFrameDecoder d;
    pil_frame_decoder_init(&d, lens);
    PilFrame f;
    uint32_t got = 0u, expect = 100u;
    for (size_t i = 0; i < n; i++) {
        if (pil_frame_feed(&d, stream[i], &f)) {
            ck_assert_uint_eq(f.seq, expect);
            expect++;
            got++;
        }
    }
    ck_assert_uint_eq(got, want);
    ck_assert_uint_gt(d.cnt.junk_bytes, 150000u);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("pil_frame");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_crc_check_value);
    tcase_add_test(tc, test_layout_by_hand);
    tcase_add_test(tc, test_garbled_truncated_and_junk_recovered);
    tcase_add_test(tc, test_noise_never_delivers_a_bad_frame);
    suite_add_tcase(s, tc);
    return s;
}
