/* Check suite for hil/tcu_driver/can_tcu_opts: can_tcu_driver's command line.  The
 * expected values are the documented defaults of its --help, the command codes of the DBC
 * (tcu.dbc: VAL_ 257 Ctl_Command 1 SELF_TEST, 2 RESET, 3 CLEAR_FAULTS), and the messages
 * the program printed before its option parsing became a module of its own. */
#include <check.h>
#include <string.h>

#include "tcu_driver/can_tcu_opts.h"

#define ARGC(v) ((int)(sizeof(v) / sizeof((v)[0])))

static char g_err[256];

static CanTcuOptsStatus parse(CanTcuOpts *o, int argc, const char **argv)
{
    memset(g_err, 'x', sizeof g_err);
    return can_tcu_opts_parse(o, argc, (char **)argv, g_err, sizeof g_err);
}

START_TEST(test_defaults)
{
    const char *argv[] = {"can_tcu_driver", "--can", "lcm:CH"};
    CanTcuOpts o;
    ck_assert_int_eq(parse(&o, ARGC(argv), argv), CAN_TCU_OPTS_RUN);
    ck_assert_str_eq(o.spec, "lcm:CH");
    ck_assert_int_eq(o.cycles, 50);
    ck_assert_int_eq(o.min_healthy, 0);
    ck_assert_int_eq(o.max_cycles, 0);
    ck_assert_int_eq(o.period_ms, 20);
    ck_assert_int_eq(o.tlm_timeout_ms, 100);
    ck_assert(o.on_time_s == 0.01f);
    for (int i = 0; i < 3; i++) {
        ck_assert(o.duty[i] == 0.0f);
        ck_assert(o.wheel_volt[i] == 0.0f);
    }
    ck_assert_int_eq(o.req_cmd, 0);
    ck_assert_int_eq(o.req_at, -1);
    ck_assert_str_eq(g_err, "");
}
END_TEST

START_TEST(test_every_option)
{
    const char *argv[] = {"can_tcu_driver", "--cycles", "7", "--min-healthy", "3",
                          "--max-cycles", "40", "--period-ms", "5", "--tlm-timeout-ms", "250",
                          "--duty", "0.5,-0.25,0.75", "--on-time", "0.015", "--wheel-volt",
                          "1,-2,3.5", "--request", "self-test@12", "--can", "slcan:/dev/x@500000"};
    CanTcuOpts o;
    ck_assert_int_eq(parse(&o, ARGC(argv), argv), CAN_TCU_OPTS_RUN);
    ck_assert_str_eq(o.spec, "slcan:/dev/x@500000");
    ck_assert_int_eq(o.cycles, 7);
    ck_assert_int_eq(o.min_healthy, 3);
    ck_assert_int_eq(o.max_cycles, 40);
    ck_assert_int_eq(o.period_ms, 5);
    ck_assert_int_eq(o.tlm_timeout_ms, 250);
    ck_assert(o.duty[0] == 0.5f && o.duty[1] == -0.25f && o.duty[2] == 0.75f);
    ck_assert(o.on_time_s == 0.015f);
    ck_assert(o.wheel_volt[0] == 1.0f && o.wheel_volt[1] == -2.0f && o.wheel_volt[2] == 3.5f);
    ck_assert_int_eq(o.req_cmd, 1); /* SELF_TEST */
    ck_assert_int_eq(o.req_at, 12);
}
END_TEST

START_TEST(test_requests)
{
    static const struct {
        const char *arg;
        int cmd;
        long at;
    } cases[] = {{"self-test@0", 1, 0}, {"reset@3", 2, 3}, {"clear@250", 3, 250}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const char *argv[] = {"d", "--can", "x", "--request", cases[i].arg};
        CanTcuOpts o;
        ck_assert_int_eq(parse(&o, ARGC(argv), argv), CAN_TCU_OPTS_RUN);
        ck_assert_int_eq(o.req_cmd, cases[i].cmd);
        ck_assert_int_eq(o.req_at, cases[i].at);
    }
}
END_TEST

START_TEST(test_help)
{
    /* -h / --help wins wherever it is, unless an earlier option was already wrong */
    const char *a1[] = {"d", "-h"};
    const char *a2[] = {"d", "--cycles", "3", "--help"};
    const char *a3[] = {"d", "--bogus", "1", "--help"};
    CanTcuOpts o;
    ck_assert_int_eq(parse(&o, ARGC(a1), a1), CAN_TCU_OPTS_HELP);
    ck_assert_int_eq(parse(&o, ARGC(a2), a2), CAN_TCU_OPTS_HELP);
    ck_assert_int_eq(parse(&o, ARGC(a3), a3), CAN_TCU_OPTS_BAD_USAGE);
    ck_assert_str_eq(g_err, "can_tcu_driver: unknown option --bogus");
}
END_TEST

/* One bad command line: the status and the exact message. */
static void expect_bad(int argc, const char **argv, CanTcuOptsStatus st, const char *msg)
{
    CanTcuOpts o;
    ck_assert_int_eq(parse(&o, argc, argv), st);
    ck_assert_str_eq(g_err, msg);
}

START_TEST(test_errors_with_usage)
{
    const char *a1[] = {"d"};
    const char *a2[] = {"d", "--can", "x", "--cycles"};
    const char *a3[] = {"d", "--bogus", "1"};
    const char *a4[] = {"d", "--cycles", "3"};
    const char *a5[] = {"d", "--can", "x", "--cycles", "0"};
    const char *a6[] = {"d", "--can", "x", "--period-ms", "-20"};
    const char *a7[] = {"d", "--can", "x", "--tlm-timeout-ms", "0"};
    const char *a8[] = {"d", "--can", "x", "--min-healthy", "-1"};
    const char *a9[] = {"d", "--can", "x", "--max-cycles", "-1"};
    /* a value is taken as it comes: "--cycles" is the spec, "5" has no value */
    const char *a10[] = {"d", "--can", "--cycles", "5"};
    const char *need = "can_tcu_driver: need --can SPEC and positive --cycles/--period-ms";
    expect_bad(ARGC(a1), a1, CAN_TCU_OPTS_BAD_USAGE, need);
    expect_bad(ARGC(a2), a2, CAN_TCU_OPTS_BAD_USAGE,
               "can_tcu_driver: --cycles needs a value (or unknown option)");
    expect_bad(ARGC(a3), a3, CAN_TCU_OPTS_BAD_USAGE, "can_tcu_driver: unknown option --bogus");
    expect_bad(ARGC(a4), a4, CAN_TCU_OPTS_BAD_USAGE, need);
    expect_bad(ARGC(a5), a5, CAN_TCU_OPTS_BAD_USAGE, need);
    expect_bad(ARGC(a6), a6, CAN_TCU_OPTS_BAD_USAGE, need);
    expect_bad(ARGC(a7), a7, CAN_TCU_OPTS_BAD_USAGE, need);
    expect_bad(ARGC(a8), a8, CAN_TCU_OPTS_BAD_USAGE, need);
    expect_bad(ARGC(a9), a9, CAN_TCU_OPTS_BAD_USAGE, need);
    expect_bad(ARGC(a10), a10, CAN_TCU_OPTS_BAD_USAGE,
               "can_tcu_driver: 5 needs a value (or unknown option)");
}
END_TEST

START_TEST(test_errors_without_usage)
{
    const char *a1[] = {"d", "--can", "x", "--cycles", "5x"};
    const char *a2[] = {"d", "--can", "x", "--on-time", "abc"};
    const char *a3[] = {"d", "--can", "x", "--duty", "1,2"};
    const char *a4[] = {"d", "--can", "x", "--duty", "1,2,3,4"};
    const char *a5[] = {"d", "--can", "x", "--wheel-volt", "a,b,c"};
    const char *a6[] = {"d", "--can", "x", "--request", "self-test"};
    const char *a7[] = {"d", "--can", "x", "--request", "bogus@3"};
    const char *a8[] = {"d", "--can", "x", "--request", "reset@3x"};
    /* the command is checked before the cycle number */
    const char *a9[] = {"d", "--can", "x", "--request", "resets@3x"};
    expect_bad(ARGC(a1), a1, CAN_TCU_OPTS_BAD, "can_tcu_driver: bad number '5x' for --cycles");
    expect_bad(ARGC(a2), a2, CAN_TCU_OPTS_BAD, "can_tcu_driver: bad number 'abc' for --on-time");
    expect_bad(ARGC(a3), a3, CAN_TCU_OPTS_BAD, "can_tcu_driver: --duty wants X,Y,Z, got '1,2'");
    expect_bad(ARGC(a4), a4, CAN_TCU_OPTS_BAD,
               "can_tcu_driver: --duty wants X,Y,Z, got '1,2,3,4'");
    expect_bad(ARGC(a5), a5, CAN_TCU_OPTS_BAD,
               "can_tcu_driver: --wheel-volt wants X,Y,Z, got 'a,b,c'");
    expect_bad(ARGC(a6), a6, CAN_TCU_OPTS_BAD, "can_tcu_driver: --request wants CMD@CYCLE");
    expect_bad(ARGC(a7), a7, CAN_TCU_OPTS_BAD, "can_tcu_driver: unknown request 'bogus'");
    expect_bad(ARGC(a8), a8, CAN_TCU_OPTS_BAD,
               "can_tcu_driver: bad number 'reset@3x' for --request");
    expect_bad(ARGC(a9), a9, CAN_TCU_OPTS_BAD, "can_tcu_driver: unknown request 'resets'");
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("can_tcu_opts");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_defaults);
    tcase_add_test(tc, test_every_option);
    tcase_add_test(tc, test_requests);
    tcase_add_test(tc, test_help);
    tcase_add_test(tc, test_errors_with_usage);
    tcase_add_test(tc, test_errors_without_usage);
    suite_add_tcase(s, tc);
    return s;
}
