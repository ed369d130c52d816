/* phase.h — the mesh phase reduced to one cycle, and the order in which
 * the mesh-cycle code sorts its phases and widths. */
#ifndef SPURDYN_UTIL_PHASE_H
#define SPURDYN_UTIL_PHASE_H

#include <math.h>

/* s - floor(s) in [0, 1): a tiny negative s would round up to 1, the
 * same phase as 0. */
static inline double sd_phase(double s)
{
    double r = s - floor(s);
    return r >= 1.0 ? 0.0 : r;
}

/* qsort order of doubles, ascending. */
static inline int sd_cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

#endif
