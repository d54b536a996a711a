/** @file est_ff.h  @brief Float-float ("double-float") arithmetic, ~44-bit mantissa, for the
 *  few one-time computations that need more than 24 bits (mean motion at reset).  Uses
 *  fmaf, a single instruction (VFMA.F32) on the Cortex-M4F.  Internal to estimation/. */
#ifndef EST_FF_H
#define EST_FF_H

#include <math.h>

typedef struct { float hi, lo; } EstFF;

static inline EstFF est_ff_quick_two_sum(float a, float b)
{
    EstFF r;
    r.hi = a + b;
    r.lo = b - (r.hi - a);
    return r;
}

static inline EstFF est_ff_two_sum(float a, float b)
{
    EstFF r;
    r.hi = a + b;
    float bb = r.hi - a;
    r.lo = (a - (r.hi - bb)) + (b - bb);
    return r;
}

static inline EstFF est_ff_two_prod(float a, float b)
{
    EstFF r;
    r.hi = a * b;
    r.lo = fmaf(a, b, -r.hi);
    return r;
}

static inline EstFF est_ff_mul(EstFF x, EstFF y)
{
    EstFF p = est_ff_two_prod(x.hi, y.hi);
    p.lo += x.hi * y.lo + x.lo * y.hi;
    return est_ff_quick_two_sum(p.hi, p.lo);
}

static inline EstFF est_ff_sub(EstFF x, EstFF y)
{
    EstFF s = est_ff_two_sum(x.hi, -y.hi);
    s.lo += x.lo - y.lo;
    return est_ff_quick_two_sum(s.hi, s.lo);
}

/** x / y: three float quotient digits, each from the exact remainder. */
static inline EstFF est_ff_div(EstFF x, EstFF y)
{
    float q1 = x.hi / y.hi;
    EstFF r = est_ff_sub(x, est_ff_mul((EstFF){q1, 0.0f}, y));
    float q2 = r.hi / y.hi;
    r = est_ff_sub(r, est_ff_mul((EstFF){q2, 0.0f}, y));
    float q3 = r.hi / y.hi;
    EstFF q = est_ff_quick_two_sum(q1, q2);
    q.lo += q3;
    return est_ff_quick_two_sum(q.hi, q.lo);
}

/** sqrt(x), x > 0: one Newton step on the float root with an exact residual. */
static inline EstFF est_ff_sqrt(EstFF x)
{
    float s = sqrtf(x.hi);
    EstFF s2 = est_ff_two_prod(s, s);
    EstFF res = est_ff_sub(x, s2);
    return est_ff_quick_two_sum(s, res.hi / (2.0f * s));
}

#endif
