/* fmt_g.h — printf's "%.Ng" of a double, byte for byte as the C library
 * prints it, without its cost. Every CSV value spurdyn writes goes through
 * %.12g, %.15g or %.17g, and glibc's exact conversion (multi-precision
 * arithmetic for every value) was 40 % of a default `spurdyn simulate`
 * (timeseries.csv) and a tenth of a sweep (stiffness.csv).
 *
 * The digits are the value times a power of ten, rounded half to even,
 * computed exactly in 128-bit integers where the value allows it (a
 * magnitude within about 1e-20 .. 1e38: every value these files hold);
 * elsewhere, for infinities and NaN the C library's snprintf prints it.
 * tests/test_fmt_g.c compares the two on random doubles of every exponent
 * and on ties, powers of ten and the format's switching points. */
#ifndef SPURDYN_UTIL_FMT_G_H
#define SPURDYN_UTIL_FMT_G_H

#include <stddef.h>

enum { SD_FMT_G_MAX = 32 }; /* buffer size enough for any "%.Ng" of a double with N <= 17 */

/* "%.Ng" of x into buf (at least SD_FMT_G_MAX bytes, NUL-terminated);
 * 1 <= prec <= 17. Returns the length. */
size_t sd_fmt_g(char *buf, double x, int prec);

#endif
