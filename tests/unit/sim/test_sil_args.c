/* Check suite for sim/sil/sil_args: the command line of adcs_plant (plant) and adcs_sil1
 * (single process).  The expected values are the defaults and ranges the --help text
 * documents, and the messages both programs printed before the parser became a table. */
#include <check.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "sil/sil_args.h"
#include "sil/sil_proto.h"

#define ARGC(v) ((int)(sizeof(v) / sizeof((v)[0])))

static char g_msg[4096]; /* what the parser wrote to stderr */
static char g_out[4096]; /* ... and to stdout */

/* Points the stream's descriptor at a temporary file; returns the saved descriptor. */
static int capture_begin(FILE *stream, FILE **tmp)
{
    fflush(stream);
    int saved = dup(fileno(stream));
    *tmp = tmpfile();
    ck_assert_ptr_nonnull(*tmp);
    dup2(fileno(*tmp), fileno(stream));
    return saved;
}

static void capture_end(FILE *stream, FILE *tmp, int saved, char *buf, size_t n)
{
    fflush(stream);
    dup2(saved, fileno(stream));
    close(saved);
    rewind(tmp);
    size_t got = fread(buf, 1, n - 1, tmp);
    buf[got] = '\0';
    fclose(tmp);
}

/* Runs the parser with stdout and stderr going to temporary files, and reads them back. */
static int parse(SilArgs *a, int argc, const char **argv, int single)
{
    FILE *terr, *tout;
    int serr = capture_begin(stderr, &terr);
    int sout = capture_begin(stdout, &tout);
    int rc = sil_args_parse(a, argc, (char **)argv, single ? "adcs_sil1" : "adcs_plant", single);
    capture_end(stdout, tout, sout, g_out, sizeof g_out);
    capture_end(stderr, terr, serr, g_msg, sizeof g_msg);
    return rc;
}

/* The first line of what went to stderr. */
static const char *first_line(void)
{
    static char line[512];
    size_t n = strcspn(g_msg, "\n");
    if (n >= sizeof line) n = sizeof line - 1;
    memcpy(line, g_msg, n);
    line[n] = '\0';
    return line;
}

START_TEST(test_defaults)
{
    const char *argv[] = {"x", "--scenario", "a.scn"};
    for (int single = 0; single <= 1; single++) {
        SilArgs a;
        ck_assert_int_eq(parse(&a, ARGC(argv), argv, single), -1);
        ck_assert_str_eq(g_msg, "");
        ck_assert_str_eq(a.scenario_path, "a.scn");
        ck_assert_ptr_null(a.lcm_url);
        ck_assert_int_eq(a.tlm_every, 10);
        ck_assert_int_eq(a.check, 0);
        ck_assert_int_eq(a.helpers, single);
        ck_assert_int_eq(a.n_ground_cmd, 0);
        ck_assert_int_eq(a.through_end, 0);
        ck_assert_int_eq(a.ov.has_seed, 0);
        ck_assert(a.ov.duration_s == -1.0); /* the scenario's */
        ck_assert_int_eq(a.lp.retry_ms, 50);
        ck_assert(a.lp.timeout_s == 5.0);
        ck_assert(a.lp.first_timeout_s == 20.0);
        ck_assert_int_eq(a.lp.memq, single);
        ck_assert_int_eq(a.opt.csv_every, 10);
        ck_assert_int_eq(a.opt.sim_log, 1);
        ck_assert_int_eq(a.opt.progress, 0);
        ck_assert_int_eq(a.opt.can, 0);
        ck_assert_int_eq(a.opt.truth_att, 0);
        ck_assert_int_eq(a.opt.offload_records, single);
        ck_assert_str_eq(a.opt.transport, single ? "memq" : "udpm");
        ck_assert_ptr_null(a.opt.out_dir);
    }
}
END_TEST

START_TEST(test_common_options)
{
    const char *argv[] = {"x", "--progress", "--truth-attitude", "--can", "--check",
                          "--no-sim-log", "--scenario", "b.scn", "--out", "/tmp/o", "--name",
                          "nm", "--seed", "18446744073709551615", "--duration-s", "12.5",
                          "--csv-every", "3.9", "--retry-ms", "60000", "--timeout-s", "0.001",
                          "--first-timeout-s", "3600"};
    for (int single = 0; single <= 1; single++) {
        SilArgs a;
        ck_assert_int_eq(parse(&a, ARGC(argv), argv, single), -1);
        ck_assert_int_eq(a.opt.progress, 1);
        ck_assert_int_eq(a.opt.truth_att, 1);
        ck_assert_int_eq(a.opt.can, 1);
        ck_assert_int_eq(a.check, 1);
        ck_assert_int_eq(a.opt.sim_log, 0);
        ck_assert_str_eq(a.scenario_path, "b.scn");
        ck_assert_str_eq(a.opt.out_dir, "/tmp/o");
        ck_assert_str_eq(a.opt.scenario, "nm");
        ck_assert_int_eq(a.ov.has_seed, 1);
        ck_assert(a.ov.seed == 18446744073709551615ull);
        ck_assert(a.ov.duration_s == 12.5);
        ck_assert_int_eq(a.opt.csv_every, 3); /* a count: the fraction is dropped */
        ck_assert_int_eq(a.lp.retry_ms, 60000);
        ck_assert(a.lp.timeout_s == 0.001);
        ck_assert(a.lp.first_timeout_s == 3600.0);
    }
}
END_TEST

START_TEST(test_single_process_options)
{
    const char *argv[] = {"adcs_sil1", "--scenario", "c.scn", "--through-end", "--no-helpers",
                          "--tlm-every", "0", "--plan", "p.json", "--fw-stats", "s.json",
                          "--command-mode", "10:SLEW", "--command-mode", "20:2"};
    SilArgs a;
    ck_assert_int_eq(parse(&a, ARGC(argv), argv, 1), -1);
    ck_assert_int_eq(a.through_end, 1);
    ck_assert_int_eq(a.helpers, 0);
    ck_assert_int_eq(a.opt.offload_records, 0);
    ck_assert_int_eq(a.tlm_every, 0);
    ck_assert_str_eq(a.plan_path, "p.json");
    ck_assert_str_eq(a.fw_stats_path, "s.json");
    ck_assert_int_eq(a.n_ground_cmd, 2);
    ck_assert_str_eq(a.ground_cmd[0], "10:SLEW");
    ck_assert_str_eq(a.ground_cmd[1], "20:2");
    ck_assert_ptr_null(a.lcm_url);
}
END_TEST

START_TEST(test_plant_options)
{
    const char *argv[] = {"adcs_plant", "--lcm-url", "udpm://239.255.76.67:7667", "--scenario",
                          "d.scn"};
    SilArgs a;
    ck_assert_int_eq(parse(&a, ARGC(argv), argv, 0), -1);
    ck_assert_str_eq(a.lcm_url, "udpm://239.255.76.67:7667");
}
END_TEST

START_TEST(test_help)
{
    const char *argv[] = {"x", "--scenario", "a.scn", "--help", "--bogus"};
    SilArgs a;
    ck_assert_int_eq(parse(&a, ARGC(argv), argv, 0), 0);
    ck_assert_str_eq(g_msg, ""); /* the usage goes to stdout */
    ck_assert(strncmp(g_out, "usage: adcs_plant --scenario FILE [options]\n", 44) == 0);
    ck_assert_ptr_nonnull(strstr(g_out, "--lcm-url URL"));
    ck_assert_ptr_null(strstr(g_out, "--plan FILE"));
    ck_assert_int_eq(parse(&a, ARGC(argv), argv, 1), 0);
    ck_assert_str_eq(g_msg, "");
    ck_assert(strncmp(g_out, "usage: adcs_sil1 --scenario FILE [options]\n", 43) == 0);
    ck_assert_ptr_null(strstr(g_out, "--lcm-url URL"));
    ck_assert_ptr_nonnull(strstr(g_out, "--plan FILE"));
}
END_TEST

/* One bad command line: exit code 2, the exact first line on stderr, and whether the
 * usage follows it. */
static void expect_bad(int argc, const char **argv, int single, const char *msg, int usage)
{
    SilArgs a;
    ck_assert_int_eq(parse(&a, argc, argv, single), SIL_EXIT_USAGE);
    ck_assert_str_eq(first_line(), msg);
    ck_assert_int_eq(strstr(g_msg, "\nusage: ") != NULL, usage);
}

START_TEST(test_errors)
{
    const char *a1[] = {"x"};
    const char *a2[] = {"x", "--bogus"};
    const char *a3[] = {"x", "--bogus", "3"};
    const char *a4[] = {"x", "--scenario"};
    const char *a5[] = {"x", "--scenario", "a", "--seed", "-1"};
    const char *a6[] = {"x", "--scenario", "a", "--seed", "1x"};
    const char *a7[] = {"x", "--scenario", "a", "--seed", ""};
    const char *a8[] = {"x", "--scenario", "a", "--duration-s", "0"};
    const char *a9[] = {"x", "--scenario", "a", "--csv-every", "0.5x"};
    const char *a10[] = {"x", "--scenario", "a", "--retry-ms", "70000"};
    const char *a11[] = {"x", "--scenario", "a", "--timeout-s", "0"};
    const char *a12[] = {"x", "--scenario", "a", "--first-timeout-s", "4000"};
    for (int single = 0; single <= 1; single++) {
        char m[256];
        const char *p = single ? "adcs_sil1" : "adcs_plant";
#define BAD(av, text, usage)                              \
    do {                                                  \
        snprintf(m, sizeof m, "%s: %s", p, text);         \
        expect_bad(ARGC(av), av, single, m, usage);       \
    } while (0)
        BAD(a1, "--scenario FILE is required", 0);
        BAD(a2, "unknown option or missing value: '--bogus'", 1);
        BAD(a3, "unknown option '--bogus'", 1);
        BAD(a4, "unknown option or missing value: '--scenario'", 1);
        BAD(a5, "--seed wants a non-negative integer, got '-1'", 0);
        BAD(a6, "--seed wants a non-negative integer, got '1x'", 0);
        BAD(a7, "--seed wants a non-negative integer, got ''", 0);
        BAD(a8, "--duration-s wants a number in [0.001, 1e+09], got '0'", 0);
        BAD(a9, "--csv-every wants a number in [1, 1e+09], got '0.5x'", 0);
        BAD(a10, "--retry-ms wants a number in [1, 60000], got '70000'", 0);
        BAD(a11, "--timeout-s wants a number in [0.001, 3600], got '0'", 0);
        BAD(a12, "--first-timeout-s wants a number in [0.001, 3600], got '4000'", 0);
#undef BAD
    }
}
END_TEST

START_TEST(test_options_of_the_other_program)
{
    /* the plant's options are unknown to the single-process runner and back; a flag of the
     * other program is taken as an option with a value */
    const char *a1[] = {"x", "--scenario", "a", "--lcm-url", "memq://"};
    const char *a2[] = {"x", "--scenario", "a", "--plan", "p"};
    const char *a3[] = {"x", "--scenario", "a", "--through-end", "--check"};
    const char *a4[] = {"x", "--scenario", "a", "--no-helpers"};
    const char *a5[] = {"x", "--scenario", "a", "--tlm-every", "-1"};
    expect_bad(ARGC(a1), a1, 1, "adcs_sil1: unknown option '--lcm-url'", 1);
    expect_bad(ARGC(a2), a2, 0, "adcs_plant: unknown option '--plan'", 1);
    expect_bad(ARGC(a3), a3, 0, "adcs_plant: unknown option '--through-end'", 1);
    expect_bad(ARGC(a4), a4, 0, "adcs_plant: unknown option or missing value: '--no-helpers'", 1);
    expect_bad(ARGC(a5), a5, 0, "adcs_plant: unknown option '--tlm-every'", 1);
    expect_bad(ARGC(a5), a5, 1, "adcs_sil1: --tlm-every wants a number in [0, 1e+09], got '-1'",
               0);
}
END_TEST

START_TEST(test_ground_command_limit)
{
    const char *argv[2 + 2 * 9 + 1] = {"adcs_sil1", "--scenario", "a"};
    int n = 3;
    for (int k = 0; k < 9; k++) {
        argv[n++] = "--command-mode";
        argv[n++] = "1:SAFE";
    }
    SilArgs a;
    ck_assert_int_eq(parse(&a, n - 2, argv, 1), -1); /* 8: the limit */
    ck_assert_int_eq(a.n_ground_cmd, SIL_MAX_GROUND_CMDS);
    ck_assert_int_eq(SIL_MAX_GROUND_CMDS, 8);
    expect_bad(n, argv, 1, "adcs_sil1: --command-mode: at most 8 commands", 0);
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("sil_args");
    TCase *tc = tcase_create("core");
    tcase_add_test(tc, test_defaults);
    tcase_add_test(tc, test_common_options);
    tcase_add_test(tc, test_single_process_options);
    tcase_add_test(tc, test_plant_options);
    tcase_add_test(tc, test_help);
    tcase_add_test(tc, test_errors);
    tcase_add_test(tc, test_options_of_the_other_program);
    tcase_add_test(tc, test_ground_command_limit);
    suite_add_tcase(s, tc);
    return s;
}
