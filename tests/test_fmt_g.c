/* test_fmt_g.c — sd_fmt_g (src/util/fmt_g.h) against the C library's
 * snprintf "%.*g", byte for byte: random bit patterns (every exponent,
 * subnormals, infinities, NaN), random values over 1e-40 .. 1e40, exact
 * binary fractions i / 2^s (every rounding tie of the shorter precisions),
 * powers of ten and their neighbours, the values that round up to the next
 * power of ten, and the switching points of style e and f. */
#include "check.h"
#include "../src/util/fmt_g.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>

static long compared, differing;

static void compare(double x, int prec)
{
    char a[SD_FMT_G_MAX], b[64];
    size_t n = sd_fmt_g(a, x, prec);
    snprintf(b, sizeof b, "%.*g", prec, x);
    ++compared;
    if (strcmp(a, b) || n != strlen(b)) {
        if (differing < 10) printf("  %a at precision %d: \"%s\", snprintf \"%s\"\n", x, prec, a, b);
        ++differing;
    }
}

/* xorshift64: the same values on every run */
static uint64_t next(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

int main(void)
{
    uint64_t s = 88172645463325252ull;
    for (long i = 0; i < 600000; ++i) {
        double x;
        int prec = i % 3 == 0 ? (int[]){12, 15, 17}[next(&s) % 3] : (int)(next(&s) % 17) + 1;
        if (i % 2) {
            uint64_t u = next(&s);
            memcpy(&x, &u, sizeof x);
        } else {
            x = ldexp((double)(next(&s) >> 11) * 0x1p-53, (int)(next(&s) % 266) - 133);
            if (next(&s) & 1) x = -x;
        }
        compare(x, prec);
    }
    for (int sh = 0; sh <= 10; ++sh)
        for (long i = -3000; i <= 3000; ++i)
            for (int prec = 1; prec <= 17; prec += prec < 6 ? 1 : 5) compare(ldexp((double)i, -sh), prec);
    for (int k = -330; k <= 310; ++k) {
        double p = pow(10.0, k);
        for (int prec = 1; prec <= 17; ++prec) {
            compare(p, prec);
            compare(nextafter(p, 0.0), prec);
            compare(nextafter(p, INFINITY), prec);
        }
    }
    for (int prec = 1; prec <= 17; ++prec)
        for (int k = -8; k <= 22; ++k) {
            double b = (pow(10.0, prec) - 0.5) * pow(10.0, k - prec); /* rounds up to 10^k or just not */
            compare(b, prec);
            compare(nextafter(b, 0.0), prec);
            compare(nextafter(b, INFINITY), prec);
        }
    const double special[] = {0.0, -0.0, 1e-5, 9.9999999999999995e-06, 1e-4, 1e16, 1e17, 123456789012345678.0,
                              5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, INFINITY, -INFINITY, NAN,
                              0.1, 1.0 / 3.0, 873.5876020275482, -0.33333333333333331};
    for (size_t i = 0; i < sizeof special / sizeof special[0]; ++i)
        for (int prec = 1; prec <= 17; ++prec) compare(special[i], prec);
    printf("sd_fmt_g: %ld values compared with snprintf, %ld differ\n", compared, differing);
    CHECK(compared > 800000, "the comparison ran");
    CHECK(differing == 0, "sd_fmt_g prints every value as snprintf %.*g does");
    char t[SD_FMT_G_MAX];
    CHECK(sd_fmt_g(t, 0.125, 2) == 4 && !strcmp(t, "0.12"), "0.125 at 2 digits: the tie to even, 0.12");
    CHECK(sd_fmt_g(t, -2.5e-7, 3) == 8 && !strcmp(t, "-2.5e-07"), "-2.5e-7 at 3 digits: style e, trailing zero gone, two exponent digits");
    return check_report("test_fmt_g");
}
