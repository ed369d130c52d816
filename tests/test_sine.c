/* test_sine.c — sd_sin and sd_sincos (src/util/sine.h) against libm's sin, cos: the stated
 * bound of 2 ulp (plus 1e-30 absolute) on random arguments over the range
 * it serves, on the doubles next to multiples of pi/2 (where the reduction
 * cancels), at the ends of its range and for the values it hands to libm. */
#include "check.h"
#include "../src/util/sine.h"

#include <stdint.h>

/* |a - b| in units of the last place of b (the spacing above |b|). */
static double ulps(double a, double b)
{
    double u = nextafter(fabs(b), INFINITY) - fabs(b);
    return fabs(a - b) / u;
}

/* A fixed 64-bit LCG (Knuth's MMIX constants): the same points on every run. */
static double uniform(uint64_t *s)
{
    *s = *s * 6364136223846793005u + 1442695040888963407u;
    return (double)(*s >> 11) * 0x1p-53;
}

int main(void)
{
    uint64_t s = 42;
    const double ranges[] = {1e-6, 1.0, 10.0, 1e3, 1e5, 999999.0};
    for (size_t k = 0; k < sizeof ranges / sizeof ranges[0]; ++k) {
        double worst = 0.0;
        for (int i = 0; i < 400000; ++i) {
            double x = (2.0 * uniform(&s) - 1.0) * ranges[k];
            double e = ulps(sd_sin(x), sin(x));
            if (e > worst) worst = e;
        }
        char what[64];
        snprintf(what, sizeof what, "max ulp error on |x| < %g", ranges[k]);
        CHECK_CLOSE(worst, 0.0, 2.0, what);
    }
    /* Next to k pi/2 the reduced argument is tiny: sin x ~ +-r there, or
     * cos r ~ 1. */
    double worst = 0.0, worst_abs = 0.0;
    for (long k = 1; k < 600000; k += 7) {
        double x = (double)k * (M_PI / 2.0);
        for (int d = -2; d <= 2; ++d) {
            double y = x;
            for (int j = 0; j < (d < 0 ? -d : d); ++j) y = nextafter(y, d > 0 ? INFINITY : -INFINITY);
            double a = sd_sin(y), b = sin(y), e = fabs(a - b);
            if (e > 1e-30 && ulps(a, b) > worst) worst = ulps(a, b);
            if (e > worst_abs) worst_abs = e;
        }
    }
    CHECK_CLOSE(worst, 0.0, 2.0, "max ulp error next to k pi/2 (beyond 1e-30 absolute)");
    CHECK_CLOSE(worst_abs, 0.0, 1e-15, "max absolute error next to k pi/2");
    /* Exact values, odd symmetry, the hand-over to libm at 1e6. */
    CHECK(sd_sin(0.0) == 0.0 && sd_sin(-0.0) == 0.0, "sin(+-0) = 0 (the sign of -0 is not kept)");
    CHECK_CLOSE(sd_sin(1e-300), 1e-300, 0.0, "sin x = x for tiny x");
    CHECK_CLOSE(sd_sin(M_PI / 6.0), 0.5, 1e-16, "sin(pi/6)");
    CHECK_CLOSE(sd_sin(-2.5) + sd_sin(2.5), 0.0, 0.0, "odd");
    CHECK_CLOSE(ulps(sd_sin(nextafter(1e6, 0.0)), sin(nextafter(1e6, 0.0))), 0.0, 2.0, "just below 1e6");
    CHECK(sd_sin(1e6) == sin(1e6) && sd_sin(-3e7) == sin(-3e7), "libm from |x| = 1e6");
    CHECK(isnan(sd_sin(NAN)) && isnan(sd_sin(INFINITY)), "NaN for NaN and inf");
    /* sd_sincos: its sine is sd_sin's bit for bit, its cosine within the
     * same 2 ulp of libm's (and 1e-30 absolute next to odd multiples of
     * pi/2, where cos x ~ r), over the same ranges, and libm's from 1e6. */
    for (size_t k = 0; k < sizeof ranges / sizeof ranges[0]; ++k) {
        double wc = 0.0;
        int same = 1;
        for (int i = 0; i < 400000; ++i) {
            double x = (2.0 * uniform(&s) - 1.0) * ranges[k], sv, cv;
            sd_sincos(x, &sv, &cv);
            same &= sv == sd_sin(x);
            double e = fabs(cv - cos(x)) > 1e-30 ? ulps(cv, cos(x)) : 0.0;
            if (e > wc) wc = e;
        }
        char what[80];
        snprintf(what, sizeof what, "sd_sincos: max ulp error of cos on |x| < %g", ranges[k]);
        CHECK_CLOSE(wc, 0.0, 2.0, what);
        CHECK(same, "sd_sincos: the sine is sd_sin's");
    }
    double wc = 0.0, wca = 0.0;
    for (long k = 1; k < 600000; k += 7) {
        double x = (double)k * (M_PI / 2.0);
        for (int d = -2; d <= 2; ++d) {
            double y = x, sv, cv;
            for (int j = 0; j < (d < 0 ? -d : d); ++j) y = nextafter(y, d > 0 ? INFINITY : -INFINITY);
            sd_sincos(y, &sv, &cv);
            double e = fabs(cv - cos(y));
            if (e > 1e-30 && ulps(cv, cos(y)) > wc) wc = ulps(cv, cos(y));
            if (e > wca) wca = e;
        }
    }
    CHECK_CLOSE(wc, 0.0, 2.0, "sd_sincos: max ulp error of cos next to k pi/2 (beyond 1e-30 absolute)");
    CHECK_CLOSE(wca, 0.0, 1e-15, "sd_sincos: max absolute error of cos next to k pi/2");
    {
        double sv, cv;
        sd_sincos(0.0, &sv, &cv);
        CHECK(sv == 0.0 && cv == 1.0, "sincos(0) = (0, 1)");
        sd_sincos(M_PI / 3.0, &sv, &cv);
        CHECK_CLOSE(cv, 0.5, 2.3e-16, "cos(pi/3), M_PI / 3 within an ulp of pi/3");
        sd_sincos(-3e7, &sv, &cv);
        CHECK(sv == sin(-3e7) && cv == cos(-3e7), "sd_sincos: libm from |x| = 1e6");
        sd_sincos(NAN, &sv, &cv);
        CHECK(isnan(sv) && isnan(cv), "sd_sincos: NaN for NaN");
    }
    return check_report("test_sine");
}
