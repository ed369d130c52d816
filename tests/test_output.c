/* test_output.c — the small writers of spurdyn/output.h that the JSON files
 * share: sd_json_number against hand-written texts (digits, and null for
 * what JSON cannot hold) and sd_json_string's escapes, and the monotonic
 * clock sd_monotonic_seconds against a measured sleep. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "spurdyn/output.h"

/* The text a writer puts on a stream, malloc'd. */
static char *text_of(double v, int digits, const char *s)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return NULL;
    if (s) sd_json_string(f, s);
    else sd_json_number(f, v, digits);
    fclose(f);
    return buf;
}

static void expect(double v, int digits, const char *s, const char *want, const char *what)
{
    char *got = text_of(v, digits, s);
    CHECK(got && !strcmp(got, want), what);
    if (got && strcmp(got, want)) fprintf(stderr, "  got '%s', want '%s'\n", got, want);
    free(got);
}

int main(void)
{
    expect(0.1, 12, NULL, "0.1", "0.1 with 12 digits");
    expect(0.1, 17, NULL, "0.10000000000000001", "0.1 with 17 digits: the double's own value");
    expect(1.0 / 3.0, 5, NULL, "0.33333", "1/3 with 5 digits");
    expect(-2.5e-300, 12, NULL, "-2.5e-300", "a tiny negative number in exponent form");
    expect(NAN, 12, NULL, "null", "NaN: null");
    expect(INFINITY, 17, NULL, "null", "infinity: null");
    expect(-INFINITY, 17, NULL, "null", "-infinity: null");
    expect(0, 0, "a\"b\\c\nd\te\x01", "\"a\\\"b\\\\c\\nd\\te\\u0001\"", "a JSON string's escapes");
    double t0 = sd_monotonic_seconds();
    struct timespec pause = {0, 20000000}; /* 20 ms */
    nanosleep(&pause, NULL);
    double dt = sd_monotonic_seconds() - t0;
    CHECK(dt >= 0.02 && dt < 5.0, "the monotonic clock advances by at least a 20 ms sleep (and not absurdly more)");
    return check_report("test_output");
}
