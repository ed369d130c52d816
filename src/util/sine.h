/* sine.h — sin(x) inline for the hot path: the gear's excitation
 * sin(omega t + phase) is evaluated at nearly every right-hand-side call,
 * and libm's sin (a call, its rounding-mode guard, tables for the last
 * half ulp) was a fifth of an integrating run's instructions.
 *
 * Reduction x = n pi/2 + r with pi/2 split into three parts (33, 33 and 53
 * bits): for |n| < 2^20 the products n P1, n P2 are exact and x - n P1 is
 * exact (Sterbenz), so r carries one rounding of the subtraction of n P2,
 * one of n P3 and the 1e-37 of pi/2 the split drops. sin r, cos r on
 * |r| <= pi/4 + eps by their Taylor series through r^17 and r^16 (the next
 * terms are below 1e-19 and 3e-18, against a half ulp of 1.1e-16 there).
 * Error bound (tests/test_sine.c measures it against libm): at most 2 ulp of
 * the result plus 1e-30 absolute (the reduction's absolute error, relevant
 * only where sin x itself is that small); sin(-0) is +0. Outside |x| < 1e6
 * (and for non-finite x) it is libm's sin.
 *
 * Round-to-nearest arithmetic in double (FLT_EVAL_METHOD 0) without
 * reassociation, which C17 guarantees unless -ffast-math is given.
 */
#ifndef SPURDYN_UTIL_SINE_H
#define SPURDYN_UTIL_SINE_H

#include <math.h>

/* Where the reduction is valid: |n| < 2^20. */
#define SD_SIN_INLINE_MAX 1e6

/* sin x for |x| < SD_SIN_INLINE_MAX only (a caller that has checked). */
static inline double sd_sin_inline(double x)
{
    /* n = nearest integer to x 2/pi: adding 1.5 2^52 rounds away the fraction. */
    double n = (x * 0.63661977236758134308 + 0x1.8p52) - 0x1.8p52;
    double r = ((x - n * 0x1.921fb544p+0) - n * 0x1.0b4611a6p-34) - n * 0x1.3198a2e037073p-69;
    double w = r * r, v;
    int q = (int)n & 3; /* quadrant; two's complement keeps it right for n < 0 */
    if (q & 1) {
        v = 1.0 + w * (-1.0 / 2.0 +
                       w * (1.0 / 24.0 +
                            w * (-1.0 / 720.0 +
                                 w * (1.0 / 40320.0 +
                                      w * (-1.0 / 3628800.0 +
                                           w * (1.0 / 479001600.0 +
                                                w * (-1.0 / 87178291200.0 + w * (1.0 / 20922789888000.0))))))));
    } else {
        v = r + r * w *
                    (-1.0 / 6.0 +
                     w * (1.0 / 120.0 +
                          w * (-1.0 / 5040.0 +
                               w * (1.0 / 362880.0 +
                                    w * (-1.0 / 39916800.0 +
                                         w * (1.0 / 6227020800.0 +
                                              w * (-1.0 / 1307674368000.0 + w * (1.0 / 355687428096000.0))))))));
    }
    return q & 2 ? -v : v;
}

static inline double sd_sin(double x) { return fabs(x) < SD_SIN_INLINE_MAX ? sd_sin_inline(x) : sin(x); }

#endif
