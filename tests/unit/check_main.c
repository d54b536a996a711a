/* Common main for every Check suite: runs the suite the test file defines and writes
 * "<run> <failed>" to $ADCS_TEST_COUNTS so tools/adcs_harness/dev/run_tests.py can total every suite. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>

Suite *adcs_test_suite(void);

/* Check's own default is 4 s per test, which a loaded 2-core machine (or ASan) exceeds with
 * no fault in the code.  Every test case gets this unless its suite sets a longer one with
 * tcase_set_timeout; it bounds a hang, it does not measure speed.  The environment may still
 * override it (CK_DEFAULT_TIMEOUT, CK_TIMEOUT_MULTIPLIER). */
#define ADCS_CHECK_TIMEOUT_S "120"

int main(void)
{
    (void)setenv("CK_DEFAULT_TIMEOUT", ADCS_CHECK_TIMEOUT_S, 0); /* read by tcase_create */
    SRunner *sr = srunner_create(adcs_test_suite());
    srunner_run_all(sr, CK_NORMAL);
    int run = srunner_ntests_run(sr);
    int failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    const char *path = getenv("ADCS_TEST_COUNTS");
    if (path != NULL) {
        FILE *f = fopen(path, "w");
        if (f != NULL) {
            fprintf(f, "%d %d\n", run, failed);
            fclose(f);
        }
    }
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
