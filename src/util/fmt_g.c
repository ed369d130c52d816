/* fmt_g.c — "%.Ng" exactly (fmt_g.h). For |x| = m 2^e (m < 2^53) and the
 * decimal exponent E of x, the N significant digits are
 * D = round(m 2^e 10^(N-1-E)), half to even as glibc rounds; with 128-bit
 * integers that product (or quotient) is exact when 10^|N-1-E| and the
 * power of two fit beside m, and the remainder decides the rounding. The
 * layout then follows C17 7.21.6.1 for %g without '#': style e when
 * E < -4 or E >= N, else style f, trailing zeros (and a bare point) removed.
 */
#include "fmt_g.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

__extension__ typedef unsigned __int128 u128;

static const uint64_t POW10[20] = {1ull,
                                   10ull,
                                   100ull,
                                   1000ull,
                                   10000ull,
                                   100000ull,
                                   1000000ull,
                                   10000000ull,
                                   100000000ull,
                                   1000000000ull,
                                   10000000000ull,
                                   100000000000ull,
                                   1000000000000ull,
                                   10000000000000ull,
                                   100000000000000ull,
                                   1000000000000000ull,
                                   10000000000000000ull,
                                   100000000000000000ull,
                                   1000000000000000000ull,
                                   10000000000000000000ull};

/* 10^k for 0 <= k <= 38 (below 2^128). */
static u128 pow10_128(int k) { return k <= 19 ? POW10[k] : (u128)POW10[19] * POW10[k - 19]; }

/* Bits of v (0 for v = 0). */
static int bit_length(u128 v)
{
    uint64_t hi = (uint64_t)(v >> 64), lo = (uint64_t)v;
    return hi ? 128 - __builtin_clzll(hi) : lo ? 64 - __builtin_clzll(lo) : 0;
}

/* round(m 2^e 10^k), half to even, into *D; 0 when it cannot be done
 * exactly in 128 bits or exceeds 2^64. */
static int scaled(uint64_t m, int e, int k, uint64_t *D)
{
    u128 q;
    if (k >= 0) {
        if (k > 22) return 0; /* m 10^k < 2^53 2^74 */
        u128 p = (u128)m * pow10_128(k);
        if (e >= 0) {
            if (bit_length(p) + e > 64) return 0;
            q = p << e;
        } else {
            int s = -e;
            if (s >= 128) return 0;
            q = p >> s;
            u128 r = p - (q << s), half = (u128)1 << (s - 1);
            if (r > half || (r == half && (q & 1))) ++q;
        }
    } else {
        int j = -k;
        if (j > 38) return 0;
        u128 num = m, den = pow10_128(j);
        if (e >= 0) {
            if (bit_length(num) + e > 127) return 0;
            num <<= e;
        } else {
            if (bit_length(den) - e > 127) return 0;
            den <<= -e;
        }
        q = num / den;
        u128 r = num - q * den;
        if (r > den - r || (r == den - r && (q & 1))) ++q;
    }
    if (q >> 64) return 0;
    *D = (uint64_t)q;
    return 1;
}

/* The N digits of D into out (D < 10^N), two at a time. */
static void digits(uint64_t D, int N, char *out)
{
    static const char pairs[] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                "8081828384858687888990919293949596979899";
    int i = N;
    for (; i >= 2; i -= 2) {
        memcpy(out + i - 2, pairs + 2 * (D % 100), 2);
        D /= 100;
    }
    if (i) out[0] = (char)('0' + D);
}

size_t sd_fmt_g(char *buf, double x, int prec)
{
    int N = prec < 1 ? 1 : prec > 17 ? 17 : prec;
    if (x == 0.0) { /* "0" or "-0" at any precision */
        size_t n = 0;
        if (signbit(x)) buf[n++] = '-';
        buf[n++] = '0';
        buf[n] = '\0';
        return n;
    }
    if (!isfinite(x)) return (size_t)snprintf(buf, SD_FMT_G_MAX, "%.*g", N, x);
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    int be = (int)(u >> 52 & 0x7ff);
    if (be == 0) return (size_t)snprintf(buf, SD_FMT_G_MAX, "%.*g", N, x); /* subnormal */
    uint64_t m = (u & ((1ull << 52) - 1)) | 1ull << 52;
    int e = be - 1075; /* |x| = m 2^e, 2^52 <= m < 2^53 */
    /* E = floor(log10 |x|) from 2^(e + 52) <= |x|: floor((e + 52) log10 2)
     * (78913 / 2^18 = log10 2 to 1e-6, exact for these exponents) is at
     * most one too small; the digits say so. */
    int t = (e + 52) * 78913, E = t >= 0 ? t / 262144 : -((-t + 262143) / 262144);
    uint64_t D = 0, lo = POW10[N - 1], hi = POW10[N];
    for (int tries = 0;; ++tries) {
        if (tries == 3 || !scaled(m, e, N - 1 - E, &D)) return (size_t)snprintf(buf, SD_FMT_G_MAX, "%.*g", N, x);
        if (D < lo) {
            --E;
        } else if (D > hi) {
            ++E;
        } else {
            if (D == hi) { /* rounded up to 10^N: one more digit before the point */
                D = lo;
                ++E;
            }
            break;
        }
    }
    char d[17], *p = buf;
    digits(D, N, d);
    int last = N - 1; /* the last significant digit kept: trailing zeros go */
    while (last > 0 && d[last] == '0') --last;
    if (x < 0.0) *p++ = '-';
    if (E < -4 || E >= N) {
        *p++ = d[0];
        if (last > 0) {
            *p++ = '.';
            memcpy(p, d + 1, (size_t)last);
            p += last;
        }
        *p++ = 'e';
        *p++ = E < 0 ? '-' : '+';
        int a = E < 0 ? -E : E;
        if (a >= 100) *p++ = (char)('0' + a / 100);
        *p++ = (char)('0' + a / 10 % 10);
        *p++ = (char)('0' + a % 10);
    } else if (E >= 0) {
        memcpy(p, d, (size_t)E + 1);
        p += E + 1;
        if (last > E) {
            *p++ = '.';
            memcpy(p, d + E + 1, (size_t)(last - E));
            p += last - E;
        }
    } else {
        *p++ = '0';
        *p++ = '.';
        for (int i = 0; i < -E - 1; ++i) *p++ = '0';
        memcpy(p, d, (size_t)last + 1);
        p += last + 1;
    }
    *p = '\0';
    return (size_t)(p - buf);
}
