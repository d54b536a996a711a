/** @file sil_fmt.h  @brief Number formatting for the SIL's CSV, without printf.
 *
 *  glibc's printf("%.9g") computes the exact decimal expansion with multi-precision
 *  arithmetic; at 65 numbers per CSV row it was a tenth of a single-process SIL run.  These
 *  give the same text as "%.<sig>g" for every finite value, except that in about one value
 *  in 10^5 (a decimal tie within 1e-16 relative) the last significant digit may be rounded
 *  the other way: the value read back is still within one unit of that digit.  That is far
 *  below every signal's noise, and the text stays a deterministic function of the value.
 */
#ifndef SIL_FMT_H
#define SIL_FMT_H

#include <stdint.h>

/** Longest text sil_fmt_g() writes, NUL included ("-1.23456789012345e-308"). */
#define SIL_FMT_G_MAX 32

/** v as printf("%.<sig>g") would print it (1 <= sig <= 15; "nan", "inf", "-inf" as glibc).
 *  Writes the NUL; returns the length without it. */
int sil_fmt_g(char *out, double v, int sig);

/** A microsecond count as seconds with 6 decimals, exactly as printf("%.6f", us * 1e-6) for
 *  |us| < 2^53 (no rounding at all: the digits come from the integer). */
int sil_fmt_us_as_s(char *out, int64_t us);

/** A signed integer, as printf("%d"). */
int sil_fmt_int(char *out, long v);

#endif
