/* printf-free number formatting for the SIL CSV; see sil_fmt.h. */
#include "sil/sil_fmt.h"

#include <math.h>
#include <string.h>

static const double k_pow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                   1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                   1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

/* a * 10^p, one correctly rounded operation whenever |p| <= 22 (10^p is then exact). */
static double scale10(double a, int p)
{
    while (p > 22) {
        a *= 1e22;
        p -= 22;
    }
    while (p < -22) {
        a /= 1e22;
        p += 22;
    }
    return p >= 0 ? a * k_pow10[p] : a / k_pow10[-p];
}

static int put_uint(char *out, unsigned long long v)
{
    char tmp[24];
    int n = 0;
    do {
        tmp[n++] = (char)('0' + (int)(v % 10u));
        v /= 10u;
    } while (v);
    for (int i = 0; i < n; i++) out[i] = tmp[n - 1 - i];
    out[n] = '\0';
    return n;
}

int sil_fmt_int(char *out, long v)
{
    if (v < 0) {
        out[0] = '-';
        return 1 + put_uint(out + 1, 0ull - (unsigned long long)v);
    }
    return put_uint(out, (unsigned long long)v);
}

int sil_fmt_us_as_s(char *out, int64_t us)
{
    int n = 0;
    unsigned long long a = us < 0 ? 0ull - (unsigned long long)us : (unsigned long long)us;
    if (us < 0) out[n++] = '-';
    n += put_uint(out + n, a / 1000000u);
    out[n++] = '.';
    unsigned long long f = a % 1000000u;
    for (unsigned long long d = 100000u; d; d /= 10u) out[n++] = (char)('0' + (int)(f / d % 10u));
    out[n] = '\0';
    return n;
}

int sil_fmt_g(char *out, double v, int sig)
{
    int n = 0;
    if (sig < 1) sig = 1;
    if (sig > 15) sig = 15;
    if (signbit(v)) out[n++] = '-';
    if (isnan(v) || isinf(v)) {
        memcpy(out + n, isnan(v) ? "nan" : "inf", 4);
        return n + 3;
    }
    double a = fabs(v);
    if (a == 0.0) {
        out[n++] = '0';
        out[n] = '\0';
        return n;
    }
    /* Decimal exponent from the binary one (within one), then fixed up on the mantissa. */
    int e2;
    (void)frexp(a, &e2);
    int e = (int)floor((double)(e2 - 1) * 0.30102999566398120);
    const unsigned long long lo = (unsigned long long)k_pow10[sig - 1];
    const unsigned long long hi = (unsigned long long)k_pow10[sig];
    unsigned long long m = 0;
    for (int tries = 0; tries < 4; tries++) {
        m = (unsigned long long)rint(scale10(a, sig - 1 - e)); /* ties to even, as glibc */
        if (m >= hi) e++;
        else if (m < lo) e--;
        else break;
    }
    if (m >= hi) { /* rounded up to the next power of ten */
        m /= 10u;
        e++;
    }
    char dig[16];
    for (int i = sig - 1; i >= 0; i--) {
        dig[i] = (char)('0' + (int)(m % 10u));
        m /= 10u;
    }
    int nd = sig; /* significant digits left after dropping trailing zeros (%g) */
    while (nd > 1 && dig[nd - 1] == '0') nd--;

    if (e < -4 || e >= sig) { /* d.ddde+XX */
        out[n++] = dig[0];
        if (nd > 1) {
            out[n++] = '.';
            memcpy(out + n, dig + 1, (size_t)(nd - 1));
            n += nd - 1;
        }
        out[n++] = 'e';
        out[n++] = e < 0 ? '-' : '+';
        int ae = e < 0 ? -e : e;
        if (ae < 10) out[n++] = '0';
        n += put_uint(out + n, (unsigned long long)ae);
        return n;
    }
    if (e >= 0) { /* ddd.ddd */
        int ni = e + 1;
        for (int i = 0; i < ni; i++) out[n++] = i < nd ? dig[i] : '0';
        if (nd > ni) {
            out[n++] = '.';
            memcpy(out + n, dig + ni, (size_t)(nd - ni));
            n += nd - ni;
        }
    } else { /* 0.000ddd */
        out[n++] = '0';
        out[n++] = '.';
        for (int i = 0; i < -e - 1; i++) out[n++] = '0';
        memcpy(out + n, dig, (size_t)nd);
        n += nd;
    }
    out[n] = '\0';
    return n;
}
