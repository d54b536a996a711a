/** @file est_ff.h  @brief Float-float ("double-float") arithmetic, ~44-bit mantissa, for the
 *  few one-time computations that need more than 24 bits (mean motion at reset).  Uses
 *  fmaf, a single instruction (VFMA.F32) on the Cortex-M4F.  Internal to estimation/. */
#ifndef EST_FF_H
#define EST_FF_H

#include <math.h>

#include <stdint.h>

typedef struct { float hi, lo; } EstFF;

/* 64-bit integer <-> float conversions through two 32-bit halves.  The compiler's own
 * (__aeabi_ul2f / __aeabi_f2lz) go through soft double in libgcc on the M4F, which would
 * pull double arithmetic into the image; these use only single-precision VCVT. */
static inline float est_u64_to_f(uint64_t x)
{
    return (float)(uint32_t)(x >> 32) * 4294967296.0f + (float)(uint32_t)x;
}

static inline float est_i64_to_f(int64_t x)
{
    return (x < 0) ? -est_u64_to_f((uint64_t)0 - (uint64_t)x) : est_u64_to_f((uint64_t)x);
}

/** Truncation of a float, |x| < 2^63, to int64 (exact for integer-valued x). */
static inline int64_t est_f_to_i64(float x)
{
    float ax = x < 0.0f ? -x : x;
    float hi = __builtin_floorf(ax * (1.0f / 4294967296.0f));
    float lo = ax - hi * 4294967296.0f; /* exact: a multiple of ulp(ax), below 2^32 */
    uint64_t u = ((uint64_t)(uint32_t)hi << 32) + (uint64_t)(uint32_t)lo;
    return x < 0.0f ? -(int64_t)u : (int64_t)u;
}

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
    r.lo = __builtin_fmaf(a, b, -r.hi); /* VFMA.F32 on the M4F */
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
    float s = __builtin_sqrtf(x.hi);
    EstFF s2 = est_ff_two_prod(s, s);
    EstFF res = est_ff_sub(x, s2);
    return est_ff_quick_two_sum(s, res.hi / (2.0f * s));
}

#endif
