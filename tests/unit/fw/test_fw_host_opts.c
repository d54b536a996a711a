/* Check suite for firmware/bsp/host/fw_host_opts: adcs_fw's command line.  The expected
 * values are the defaults and ranges its --help documents, and the messages the program
 * printed before its option parsing became a module of its own. */
#include <check.h>
#include <string.h>

#include "bsp/host/fw_host_opts.h"

#define ARGC(v) ((int)(sizeof(v) / sizeof((v)[0])))

static char g_err[512];

static FwHostOptsStatus parse(FwHostOpts *o, int argc, const char **argv)
{
    memset(g_err, 'x', sizeof g_err);
    return fw_host_opts_parse(o, argc, (char **)argv, g_err, sizeof g_err);
}

START_TEST(test_defaults)
{
    const char *argv[] = {"adcs_fw"};
    FwHostOpts o;
    ck_assert_int_eq(parse(&o, ARGC(argv), argv), FW_HOST_OPTS_RUN);
    ck_assert_ptr_null(o.lcm_url);
    ck_assert_ptr_null(o.scenario);
    ck_assert_ptr_null(o.print_param);
    ck_assert_int_eq(o.check, 0);
    ck_assert_int_eq(o.can, 0);
    ck_assert_int_eq(o.tlm_every, 10);
    ck_assert_int_eq(o.drop_every, 0);
    ck_assert_int_eq(o.dup_every, 0);
    ck_assert(o.silence_s == 10.0);
    ck_assert_str_eq(g_err, "");
}
END_TEST

START_TEST(test_every_option)
{
    const char *argv[] = {"adcs_fw", "--lcm-url", "memq://", "--scenario", "a.scn", "--can",
                          "--check", "--print-param", "mtq_k_s", "--tlm-every", "1000000",
                          "--drop-every", "7", "--dup-every", "1000000000", "--silence-s",
                          "0.25"};
    FwHostOpts o;
    ck_assert_int_eq(parse(&o, ARGC(argv), argv), FW_HOST_OPTS_RUN);
    ck_assert_str_eq(o.lcm_url, "memq://");
    ck_assert_str_eq(o.scenario, "a.scn");
    ck_assert_str_eq(o.print_param, "mtq_k_s");
    ck_assert_int_eq(o.check, 1);
    ck_assert_int_eq(o.can, 1);
    ck_assert_int_eq(o.tlm_every, 1000000);
    ck_assert_int_eq(o.drop_every, 7);
    ck_assert_int_eq(o.dup_every, 1000000000L);
    ck_assert(o.silence_s == 0.25);
}
END_TEST

START_TEST(test_flags_take_no_value)
{
    /* a flag last on the line is complete; after a flag the next word is an option again */
    const char *a1[] = {"adcs_fw", "--can"};
    const char *a2[] = {"adcs_fw", "--check", "--tlm-every", "0"};
    FwHostOpts o;
    ck_assert_int_eq(parse(&o, ARGC(a1), a1), FW_HOST_OPTS_RUN);
    ck_assert_int_eq(o.can, 1);
    ck_assert_int_eq(o.check, 0);
    ck_assert_int_eq(parse(&o, ARGC(a2), a2), FW_HOST_OPTS_RUN);
    ck_assert_int_eq(o.check, 1);
    ck_assert_int_eq(o.tlm_every, 0);
}
END_TEST

START_TEST(test_help)
{
    const char *a1[] = {"adcs_fw", "-h"};
    const char *a2[] = {"adcs_fw", "--can", "--help", "--bogus"};
    const char *a3[] = {"adcs_fw", "--tlm-every", "x", "--help"};
    FwHostOpts o;
    ck_assert_int_eq(parse(&o, ARGC(a1), a1), FW_HOST_OPTS_HELP);
    ck_assert_int_eq(parse(&o, ARGC(a2), a2), FW_HOST_OPTS_HELP);
    ck_assert_int_eq(parse(&o, ARGC(a3), a3), FW_HOST_OPTS_BAD);
}
END_TEST

static void expect_bad(int argc, const char **argv, FwHostOptsStatus st, const char *msg)
{
    FwHostOpts o;
    ck_assert_int_eq(parse(&o, argc, argv), st);
    ck_assert_str_eq(g_err, msg);
}

START_TEST(test_errors)
{
    const char *a1[] = {"adcs_fw", "--bogus"};
    const char *a2[] = {"adcs_fw", "--scenario"};
    const char *a3[] = {"adcs_fw", "--check", "--print-param"};
    const char *a4[] = {"adcs_fw", "--tlm-every", "2000000"};
    const char *a5[] = {"adcs_fw", "--tlm-every", "x"};
    const char *a6[] = {"adcs_fw", "--tlm-every", "-1"};
    const char *a7[] = {"adcs_fw", "--drop-every", "-1"};
    const char *a8[] = {"adcs_fw", "--dup-every", "1x"};
    const char *a9[] = {"adcs_fw", "--dup-every", "1000000001"};
    const char *a10[] = {"adcs_fw", "--silence-s", "0"};
    const char *a11[] = {"adcs_fw", "--silence-s", "abc"};
    const char *a12[] = {"adcs_fw", "--silence-s", "nan"};
    expect_bad(ARGC(a1), a1, FW_HOST_OPTS_BAD_USAGE, "adcs_fw: unknown or incomplete option '--bogus'");
    expect_bad(ARGC(a2), a2, FW_HOST_OPTS_BAD_USAGE,
               "adcs_fw: unknown or incomplete option '--scenario'");
    expect_bad(ARGC(a3), a3, FW_HOST_OPTS_BAD_USAGE,
               "adcs_fw: unknown or incomplete option '--print-param'");
    expect_bad(ARGC(a4), a4, FW_HOST_OPTS_BAD,
               "adcs_fw: --tlm-every wants an integer 0..1000000, got '2000000'");
    expect_bad(ARGC(a5), a5, FW_HOST_OPTS_BAD,
               "adcs_fw: --tlm-every wants an integer 0..1000000, got 'x'");
    expect_bad(ARGC(a6), a6, FW_HOST_OPTS_BAD,
               "adcs_fw: --tlm-every wants an integer 0..1000000, got '-1'");
    expect_bad(ARGC(a7), a7, FW_HOST_OPTS_BAD, "adcs_fw: --drop-every wants an integer >= 0, got '-1'");
    expect_bad(ARGC(a8), a8, FW_HOST_OPTS_BAD, "adcs_fw: --dup-every wants an integer >= 0, got '1x'");
    expect_bad(ARGC(a9), a9, FW_HOST_OPTS_BAD,
               "adcs_fw: --dup-every wants an integer >= 0, got '1000000001'");
    expect_bad(ARGC(a10), a10, FW_HOST_OPTS_BAD,
               "adcs_fw: --silence-s wants a positive number, got '0'");
    expect_bad(ARGC(a11), a11, FW_HOST_OPTS_BAD,
               "adcs_fw: --silence-s wants a positive number, got 'abc'");
    expect_bad(ARGC(a12), a12, FW_HOST_OPTS_BAD,
               "adcs_fw: --silence-s wants a positive number, got 'nan'");
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("fw_host_opts");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_defaults);
    tcase_add_test(tc, test_every_option);
    tcase_add_test(tc, test_flags_take_no_value);
    tcase_add_test(tc, test_help);
    tcase_add_test(tc, test_errors);
    suite_add_tcase(s, tc);
    return s;
}
