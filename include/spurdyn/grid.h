/* spurdyn/grid.h — the value grids of every sweep and map (one rule, so
 * that a resumed or distributed run meets the same values), their
 * shortest round-trip formatting, and the worker-thread count
 * (src/analysis/grid.c).
 */
#ifndef SPURDYN_GRID_H
#define SPURDYN_GRID_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The i-th of n values from a to b: v_0 = a, v_{n-1} = b exactly, and
 * (a (n-1-i) + b i) / (n-1) rounded to 15 significant digits in between
 * (n == 1, a == b: the single value a). */
double sd_sweep_value(double a, double b, long n, long i);

/* v as the shortest of %.15g, %.16g, %.17g that reads back as v, in buf
 * (32 bytes suffice); returns buf ("" for a NULL or empty buf). */
const char *sd_sweep_format(double v, char *buf, size_t n);

/* Number of worker threads a request of `threads` gives (0: online cores,
 * at least 1). */
int sd_sweep_threads(int threads);

#ifdef __cplusplus
}
#endif
#endif
