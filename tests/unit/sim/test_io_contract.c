/* The cycle's I/O contract (firmware/hal/adcs_io.h) round-trips through every transport the
 * harness has: LCM (the generated conversions, then LCM's own marshalling) and the PIL byte
 * records.  Every field gets a distinct value (the known pattern of bsp/host/adcs_io_pattern.h,
 * filled by the table, so a new field is in), and the record that comes back must equal the
 * one that went out byte for byte. */
#include <check.h>
#include <string.h>

#include "bsp/host/adcs_io_lcm.h"
#include "bsp/host/adcs_io_pattern.h"
#include "pil/pil_record.h"

START_TEST(test_input_through_lcm)
{
    AdcsSensorInput in, back;
    adcs_sensor_sample_t s, d;
    uint8_t buf[1024];
    adcs_io_pattern_input(&in);
    memset(&s, 0, sizeof s);
    adcs_io_input_to_lcm(&in, &s);
    ck_assert_int_eq(s.seq, (int32_t)in.seq); /* spot checks against the LCM type's own fields */
    ck_assert_float_eq(s.mag_B[2], in.mag_B.v[2]);
    ck_assert_float_eq(s.att_q_BO[3], in.att_q_BO.q[3]);
    int n = adcs_sensor_sample_t_encode(buf, 0, (int)sizeof buf, &s);
    ck_assert_int_gt(n, 0);
    ck_assert_int_eq(adcs_sensor_sample_t_decode(buf, 0, n, &d), n);
    memset(&back, 0, sizeof back);
    adcs_io_input_from_lcm(&back, &d);
    ck_assert_msg(memcmp(&in, &back, sizeof in) == 0, "AdcsSensorInput changed through LCM");
}
END_TEST

START_TEST(test_output_through_lcm)
{
    AdcsCycleOutput out, back;
    adcs_cycle_output_t m, d;
    uint8_t buf[1024];
    adcs_io_pattern_output(&out, NULL);
    memset(&m, 0, sizeof m);
    adcs_io_output_to_lcm(&out, &m);
    ck_assert_int_eq((uint8_t)m.mode, out.mode);
    ck_assert_int_eq((uint32_t)m.mode_events, out.mode_events);
    ck_assert_float_eq(m.wheel_voltage[1], out.wheel_voltage[1]);
    int n = adcs_cycle_output_t_encode(buf, 0, (int)sizeof buf, &m);
    ck_assert_int_gt(n, 0);
    ck_assert_int_eq(adcs_cycle_output_t_decode(buf, 0, n, &d), n);
    memset(&back, 0, sizeof back);
    adcs_io_output_from_lcm(&back, &d);
    ck_assert_msg(memcmp(&out, &back, sizeof out) == 0, "AdcsCycleOutput changed through LCM");
}
END_TEST

START_TEST(test_through_pil_records)
{
    AdcsSensorInput in, inb;
    AdcsCycleOutput out, outb;
    uint8_t rin[PIL_IN_RECORD_BYTES], rout[PIL_OUT_RECORD_BYTES];
    uint32_t insns = 0;
    adcs_io_pattern_input(&in);
    adcs_io_pattern_output(&out, NULL);
    pil_pack_input(&in, rin);
    pil_unpack_input(rin, &inb);
    ck_assert_msg(memcmp(&in, &inb, sizeof in) == 0, "AdcsSensorInput changed through its record");
    pil_pack_output(&out, 0xA1B2C3D4u, rout);
    pil_unpack_output(rout, &outb, &insns);
    ck_assert_msg(memcmp(&out, &outb, sizeof out) == 0, "AdcsCycleOutput changed through its record");
    ck_assert_uint_eq(insns, 0xA1B2C3D4u);
    /* Little-endian on the wire, whatever the host: seq first, t_us next, insns last. */
    ck_assert_uint_eq(rin[0], in.seq & 0xffu);
    ck_assert_uint_eq(rin[3], in.seq >> 24);
    ck_assert_uint_eq(rin[4], (unsigned)(in.t_us & 0xffu));
    ck_assert_uint_eq(rin[11], (unsigned)(in.t_us >> 56));
    ck_assert_uint_eq(rout[PIL_OUT_RECORD_BYTES - 4], 0xD4u);
    ck_assert_uint_eq(rout[PIL_OUT_RECORD_BYTES - 1], 0xA1u);
    /* A record is the fields packed without padding. */
    ck_assert_uint_eq(PIL_IN_RECORD_BYTES, 4u + 8u + 5u * 12u + 4u + 16u);
}
END_TEST

START_TEST(test_mode_names_follow_the_table)
{
    ck_assert_str_eq(adcs_io_mode_name(ADCS_MODE_SAFE), "SAFE");
    ck_assert_str_eq(adcs_io_mode_name(ADCS_MODE_POINT), "POINT");
    ck_assert_str_eq(adcs_io_mode_name(ADCS_MODE_COUNT), "?");
    ck_assert_int_eq(ADCS_MODE_COUNT, ADCS_MODE_POINT + 1);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("io_contract");
    TCase *tc = tcase_create("round_trips");
    tcase_add_test(tc, test_input_through_lcm);
    tcase_add_test(tc, test_output_through_lcm);
    tcase_add_test(tc, test_through_pil_records);
    tcase_add_test(tc, test_mode_names_follow_the_table);
    suite_add_tcase(s, tc);
    return s;
}
