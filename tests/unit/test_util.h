/* Small helpers shared by the Check suites. */
#ifndef TEST_UTIL_H
#define TEST_UTIL_H
#include <check.h>
#include <math.h>

/* Assert |a-b| <= tol with both values in the message. */
#define ck_near(a, b, tol)                                                               \
    do {                                                                                 \
        double ck_a_ = (double)(a), ck_b_ = (double)(b), ck_t_ = (double)(tol);          \
        ck_assert_msg(fabs(ck_a_ - ck_b_) <= ck_t_, "%s = %.9g, expected %.9g (tol %.3g)", \
                      #a, ck_a_, ck_b_, ck_t_);                                          \
    } while (0)

#endif
