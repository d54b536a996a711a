/* Check suite for the SLCAN line codec (firmware/bsp/host/can_slcan.c).  Lines as python-can's
 * slcan interface writes them ("t%03X%d%s", "T%08X%d%s", "r%03X%d"), and broken ones. */
#include <check.h>
#include <string.h>

#include "bsp/host/can_backend.h"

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
        ck_assert_msg(slcan_parse(bad[i], strlen(bad[i]), &f) == CAN_BE_EINVAL, "%s", bad[i]);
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
    ck_assert_int_eq(slcan_format(&w, buf, sizeof(buf)), CAN_BE_EINVAL); /* 11-bit overflow */
    CanFrame d = {0x100u, 9u, 0u, {0}};
    ck_assert_int_eq(slcan_format(&d, buf, sizeof(buf)), CAN_BE_EINVAL);
    ck_assert_int_eq(slcan_format(&f, buf, 8u), CAN_BE_EINVAL);
    ck_assert_int_eq(slcan_bitrate_code(500000u), 6);
    ck_assert_int_eq(slcan_bitrate_code(10000u), 0);
    ck_assert_int_eq(slcan_bitrate_code(1000000u), 8);
    ck_assert_int_eq(slcan_bitrate_code(123u), -1);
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
    suite_add_tcase(s, tc);
    return s;
}
