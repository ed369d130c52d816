/* grid.c — the value grid every sweep, map and basins shares
 * (spurdyn/grid.h: sd_sweep_value, sd_sweep_format) and the worker count
 * of a thread request. */
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "spurdyn/grid.h"

double sd_sweep_value(double a, double b, long n, long i)
{
    if (n < 2 || i <= 0) return a;
    if (i >= n - 1) return b;
    double v = (a * (double)(n - 1 - i) + b * (double)i) / (double)(n - 1);
    /* Snap to 15 significant digits: 1 to 1.6 in 4 points gives 1.2, not
     * 1.2000000000000002 (a change of at most 5e-16 relative). */
    char buf[32];
    snprintf(buf, sizeof buf, "%.15g", v);
    return strtod(buf, NULL);
}

int sd_sweep_threads(int threads)
{
    if (threads > 0) return threads;
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (int)(n > 1024 ? 1024 : n) : 1;
}

const char *sd_sweep_format(double v, char *buf, size_t n)
{
    /* Also tells gcc -O3 with the sanitizers that buf is not null in the
     * loop (it saw a null destination on the path of UBSan's check of
     * strtod's argument: -Wformat-truncation). */
    if (!buf || !n) return "";
    for (int prec = 15; prec <= 17; ++prec) {
        snprintf(buf, n, "%.*g", prec, v);
        if (strtod(buf, NULL) == v) break;
    }
    return buf;
}

