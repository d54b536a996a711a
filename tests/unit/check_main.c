/* Common main for every Check suite: runs the suite the test file defines and writes
 * "<run> <failed>" to $ADCS_TEST_COUNTS so tools/run_tests.py can total every suite. */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>

Suite *adcs_test_suite(void);

int main(void)
{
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
