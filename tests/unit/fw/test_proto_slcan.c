/* Check suite for the portable SLCAN line codec and line decoder (firmware/proto/slcan.c; the
 * host backend bsp/host/can_slcan.c and the flight board's PIL link use it).  Lines as
 * python-can's slcan interface writes them ("t%03X%d%s", "T%08X%d%s", "r%03X%d"), and broken
 * ones; byte streams as a serial line delivers them. */
#include <check.h>
#include <string.h>

#include "proto/slcan.h"

START_TEST(test_parse_standard_extended_remote)
{
    CanFrame f;
    ck_assert_int_eq(slcan_parse("t2018A1B2C3D4E5F60718", 21u, &f), 1);
    ck_assert_uint_eq(f.id, 0x201u);
    ck_assert_uint_eq(f.dlc, 8u);
    ck_assert_uint_eq(f.flags, 0u);
    const uint8_t want[8] = {0xA1, 0xB2, 0xC3, 0xD4, 0xE5, 0xF6, 0x07, 0x18};
    ck_assert_mem_eq(f.data, want, 8u);
    ck_assert_int_eq(slcan_parse("T01ABCDEF2beef", 14u, &f), 1); /* lower-case hex too */
    ck_assert_uint_eq(f.id, 0x1ABCDEFu);
    ck_assert_uint_eq(f.flags, CAN_FLAG_EXT);
    ck_assert_uint_eq(f.data[0], 0xBEu);
    ck_assert_int_eq(slcan_parse("r1003", 5u, &f), 1);
    ck_assert_uint_eq(f.flags, CAN_FLAG_RTR);
    ck_assert_uint_eq(f.dlc, 3u);
    ck_assert_int_eq(slcan_parse("t10000", 5u, &f), 1); /* dlc 0 */
    ck_assert_uint_eq(f.dlc, 0u);
    ck_assert_int_eq(slcan_parse("t1001AA1234", 11u, &f), 1); /* adapter timestamp */
    ck_assert_uint_eq(f.data[0], 0xAAu);
}
END_TEST

START_TEST(test_non_frames_ignored)
{
    CanFrame f;
    ck_assert_int_eq(slcan_parse("", 0u, &f), 0);     /* bare acknowledge */
    ck_assert_int_eq(slcan_parse("O", 1u, &f), 0);
    ck_assert_int_eq(slcan_parse("S6", 2u, &f), 0);
    ck_assert_int_eq(slcan_parse("z", 1u, &f), 0);
    ck_assert_int_eq(slcan_parse("V1013", 5u, &f), 0);
}
END_TEST

START_TEST(test_malformed_rejected)
{
    CanFrame f;
    const char *bad[] = {"t20", "t2019", "t201800", "t2018A1B2C3D4E5F607", "tG018A1B2C3D4E5F60718",
                         "t8001AA", "t2011ZZ", "T1ABCDEF", "T3FFFFFFF0", "t2011AAB", "r100"};
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
        ck_assert_msg(slcan_parse(bad[i], strlen(bad[i]), &f) == SLCAN_EINVAL, "%s", bad[i]);
    }
}
END_TEST

START_TEST(test_format_roundtrip)
{
    CanFrame f = {0x100u, 8u, 0u, {0x01, 0x23, 0x45, 0x67, 0x89, 0xAB, 0xCD, 0xEF}};
    char buf[SLCAN_MAX_LINE];
    int n = slcan_format(&f, buf, sizeof(buf));
    ck_assert_int_eq(n, 22);
    ck_assert_str_eq(buf, "t10080123456789ABCDEF\r");
    CanFrame e = {0x12345u, 2u, CAN_FLAG_EXT, {0xDE, 0xAD}};
    n = slcan_format(&e, buf, sizeof(buf));
    ck_assert_str_eq(buf, "T000123452DEAD\r");
    CanFrame g;
    ck_assert_int_eq(slcan_parse(buf, (size_t)n - 1u, &g), 1);
    ck_assert_uint_eq(g.id, 0x12345u);
    CanFrame w = {0x800u, 8u, 0u, {0}};
    ck_assert_int_eq(slcan_format(&w, buf, sizeof(buf)), SLCAN_EINVAL); /* 11-bit overflow */
    CanFrame d = {0x100u, 9u, 0u, {0}};
    ck_assert_int_eq(slcan_format(&d, buf, sizeof(buf)), SLCAN_EINVAL);
    ck_assert_int_eq(slcan_format(&f, buf, 8u), SLCAN_EINVAL);
    ck_assert_int_eq(slcan_bitrate_code(500000u), 6);
    ck_assert_int_eq(slcan_bitrate_code(10000u), 0);
    ck_assert_int_eq(slcan_bitrate_code(1000000u), 8);
    ck_assert_int_eq(slcan_bitrate_code(123u), -1);
}
END_TEST

/* Feeds a whole string; returns the frames delivered (up to max), counting error returns. */
static int feed_all(SlcanDecoder *d, const char *s, CanFrame *out, int max, int *errors)
{
    int n = 0;
    for (size_t i = 0; s[i] != '\0'; i++) {
        CanFrame f;
        int rc = slcan_feed(d, s[i], &f);
        if (rc == 1 && n < max) {
            out[n++] = f;
        } else if (rc < 0) {
            (*errors)++;
        }
    }
    return n;
}

START_TEST(test_decoder_stream)
{
    SlcanDecoder d;
    slcan_decoder_init(&d);
    CanFrame f[8];
    int errors = 0;
    /* python-can's open sequence, two frames, CR LF, a BEL, a malformed frame, a frame. */
    const char *s = "C\rS6\rO\rt1008" "0123456789ABCDEF\rT000123452DEAD\r\n\at2011ZZ\rr1003\r";
    int n = feed_all(&d, s, f, 8, &errors);
    ck_assert_int_eq(n, 3);
    ck_assert_int_eq(errors, 1);
    ck_assert_uint_eq(f[0].id, 0x100u);
    ck_assert_uint_eq(f[0].data[7], 0xEFu);
    ck_assert_uint_eq(f[1].id, 0x12345u);
    ck_assert_uint_eq(f[1].flags, CAN_FLAG_EXT);
    ck_assert_uint_eq(f[2].flags, CAN_FLAG_RTR);
    ck_assert_uint_eq(d.cnt.frames, 3u);
    ck_assert_uint_eq(d.cnt.errors, 1u);
    ck_assert_uint_eq(d.cnt.ignored, 5u); /* C, S6, O, the empty line after CR, the BEL */
}
END_TEST

START_TEST(test_decoder_overlong_and_split)
{
    SlcanDecoder d;
    slcan_decoder_init(&d);
    CanFrame f[4];
    int errors = 0;
    char big[200];
    memset(big, 'A', sizeof big - 2u);
    big[0] = 't';
    big[sizeof big - 2u] = '\r';
    big[sizeof big - 1u] = '\0';
    ck_assert_int_eq(feed_all(&d, big, f, 4, &errors), 0); /* dropped whole */
    ck_assert_int_eq(errors, 1);
    /* The next line is clean: the overflow does not leak into it. */
    ck_assert_int_eq(feed_all(&d, "t10", f, 4, &errors), 0);
    ck_assert_int_eq(feed_all(&d, "01AA\r", f, 4, &errors), 1); /* a line split over reads */
    ck_assert_uint_eq(f[0].id, 0x100u);
    ck_assert_uint_eq(f[0].dlc, 1u);
    ck_assert_uint_eq(f[0].data[0], 0xAAu);
    ck_assert_uint_eq(d.cnt.errors, 1u);
}
END_TEST

/* Every frame shape round-trips through format and the stream decoder. */
START_TEST(test_decoder_roundtrip_all_dlc)
{
    SlcanDecoder d;
    slcan_decoder_init(&d);
    for (uint8_t dlc = 0; dlc <= 8u; dlc++) {
        for (int kind = 0; kind < 4; kind++) {
            CanFrame in = {kind & 1 ? 0x1ABCDEF0u + dlc : 0x7F0u + dlc, dlc,
                           (uint8_t)((kind & 1 ? CAN_FLAG_EXT : 0u) | (kind & 2 ? CAN_FLAG_RTR : 0u)),
                           {0}};
            for (unsigned i = 0; i < dlc; i++) { /* bytes past the dlc stay 0 */
                in.data[i] = (uint8_t)(kind & 2 ? 0u : 0x11u * (i + 1u) + dlc);
            }
            char buf[SLCAN_MAX_LINE];
            int n = slcan_format(&in, buf, sizeof buf);
            ck_assert_int_gt(n, 0);
            CanFrame out;
            int got = 0;
            for (int i = 0; i < n; i++) {
                if (slcan_feed(&d, buf[i], &out) == 1) {
                    got++;
                }
            }
            ck_assert_int_eq(got, 1);
            ck_assert_uint_eq(out.id, in.id);
            ck_assert_uint_eq(out.dlc, in.dlc);
            ck_assert_uint_eq(out.flags, in.flags);
            ck_assert_mem_eq(out.data, in.data, 8u);
        }
    }
    ck_assert_uint_eq(d.cnt.frames, 36u);
    ck_assert_uint_eq(d.cnt.errors, 0u);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("slcan");
    TCase *tc = tcase_create("codec");
    tcase_add_test(tc, test_parse_standard_extended_remote);
    tcase_add_test(tc, test_non_frames_ignored);
    tcase_add_test(tc, test_malformed_rejected);
    tcase_add_test(tc, test_format_roundtrip);
    tcase_add_test(tc, test_decoder_stream);
    tcase_add_test(tc, test_decoder_overlong_and_split);
    tcase_add_test(tc, test_decoder_roundtrip_all_dlc);
    suite_add_tcase(s, tc);
    return s;
}
