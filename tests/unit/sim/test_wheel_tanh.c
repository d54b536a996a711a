/* The plant's fast tanh (Coulomb-friction smoothing) against libm's tanh: within a few ulp
 * over the whole range, odd, saturating to exactly +-1, and NaN in gives NaN out. */
#include <check.h>
#include <float.h>
#include <math.h>

#include "plant/wheels.h"
#include "test_util.h"

START_TEST(test_matches_libm_within_4_ulp)
{
    double worst = 0.0;
    for (int k = -200000; k <= 200000; k++) {
        double x = (double)k * 1.3e-4; /* [-26, 26]: both branches and saturation */
        double ref = tanh(x), got = wheel_tanh(x);
        double ulp = nextafter(fabs(ref), INFINITY) - fabs(ref);
        double err = fabs(got - ref) / ulp;
        worst = err > worst ? err : worst;
        ck_assert_msg(wheel_tanh(-x) == -got, "not odd at x = %g", x);
    }
    ck_assert_msg(worst <= 4.0, "worst error %g ulp", worst);
    ck_assert(wheel_tanh(40.0) == 1.0 && wheel_tanh(-40.0) == -1.0);
    ck_assert(wheel_tanh(0.0) == 0.0);
    ck_assert(isnan(wheel_tanh(NAN)));
}
END_TEST

Suite *adcs_test_suite(void)
{
    Suite *s = suite_create("wheel_tanh");
    TCase *tc = tcase_create("tanh");
    tcase_add_test(tc, test_matches_libm_within_4_ulp);
    suite_add_tcase(s, tc);
    return s;
}
