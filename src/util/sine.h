/* sine.h — sin x (and sin x, cos x together) inline for the hot path: the
 * gear's excitation sin(omega t + phase) is needed at nearly every
 * right-hand-side call, where libm's sin (a call, its rounding-mode guard)
 * was a fifth of the instructions, and the closed-form propagator needs
 * both at every evaluation.
 * x = n pi/2 + r with pi/2 in three parts (33, 33, 53 bits): for |n| < 2^20
 * n P1 and n P2 are exact and x - n P1 is exact (Sterbenz), so r carries
 * two roundings and the 1e-37 the split drops. sin r and cos r on |r| <=
 * pi/4 by their Taylor series through r^17 and r^16 (next terms < 1e-19,
 * < 3e-18). Bound (tests/test_sine.c): 2 ulp plus 1e-30 absolute; sin(-0)
 * is +0. Needs round-to-nearest double arithmetic without reassociation
 * (C17 without -ffast-math). */
#ifndef SPURDYN_UTIL_SINE_H
#define SPURDYN_UTIL_SINE_H

#include <math.h>

#define SD_SIN_INLINE_MAX 1e6 /* |n| < 2^20 below it */

/* x = n pi/2 + r, |r| <= pi/4 (|x| < SD_SIN_INLINE_MAX); the quadrant n mod 4. */
static inline double sd_sin_reduce(double x, int *quadrant)
{
    double n = (x * 0.63661977236758134308 + 0x1.8p52) - 0x1.8p52; /* nearest integer to 2 x / pi */
    *quadrant = (int)n & 3; /* two's complement: right for n < 0 too */
    return ((x - n * 0x1.921fb544p+0) - n * 0x1.0b4611a6p-34) - n * 0x1.3198a2e037073p-69;
}

/* sin r and cos r on |r| <= pi/4, w = r^2. */
static inline double sd_sin_poly(double r, double w)
{
    return r + r * w * (-1.0 / 6 + w * (1.0 / 120 + w * (-1.0 / 5040 + w * (1.0 / 362880 + w * (-1.0 / 39916800 +
           w * (1.0 / 6227020800 + w * (-1.0 / 1307674368000 + w * (1.0 / 355687428096000))))))));
}

static inline double sd_cos_poly(double w)
{
    return 1.0 + w * (-1.0 / 2 + w * (1.0 / 24 + w * (-1.0 / 720 + w * (1.0 / 40320 + w * (-1.0 / 3628800 +
           w * (1.0 / 479001600 + w * (-1.0 / 87178291200 + w * (1.0 / 20922789888000))))))));
}

/* sin x for |x| < SD_SIN_INLINE_MAX only (a caller that has checked). */
static inline double sd_sin_inline(double x)
{
    int q;
    double r = sd_sin_reduce(x, &q), w = r * r, v = q & 1 ? sd_cos_poly(w) : sd_sin_poly(r, w);
    return q & 2 ? -v : v;
}

/* sin x; libm's beyond SD_SIN_INLINE_MAX and for non-finite x. */
static inline double sd_sin(double x) { return fabs(x) < SD_SIN_INLINE_MAX ? sd_sin_inline(x) : sin(x); }

/* sin x and cos x from one reduction (the closed-form propagator needs
 * both at every evaluation); *s is sd_sin(x) bit for bit, *c within the
 * same bound; libm's beyond SD_SIN_INLINE_MAX and for non-finite x. */
static inline void sd_sincos(double x, double *s, double *c)
{
    if (!(fabs(x) < SD_SIN_INLINE_MAX)) {
        *s = sin(x);
        *c = cos(x);
        return;
    }
    int q;
    double r = sd_sin_reduce(x, &q), w = r * r, sr = sd_sin_poly(r, w), cr = sd_cos_poly(w);
    /* sin(r + q pi/2), cos(r + q pi/2) */
    double sv = q & 1 ? cr : sr, cv = q & 1 ? -sr : cr;
    *s = q & 2 ? -sv : sv;
    *c = q & 2 ? -cv : cv;
}

#endif
