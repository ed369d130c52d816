/* points.h — internal: the growing array of section points (x, v pairs)
 * that the sweep, the map and the basins collect from sd_simulate's
 * on_poincare (points.c). Not installed; no global state. */
#ifndef SPURDYN_ANALYSIS_POINTS_H
#define SPURDYN_ANALYSIS_POINTS_H

#include <stddef.h>

typedef struct {
    double *pts;      /* x, v interleaved; free() it */
    size_t n, cap;    /* points held, room */
    int nomem;        /* a push ran out of memory */
} sd_points;

/* Appends (y[0], y[1]). 0, or 1 when memory runs out (then nomem is set and
 * the points held stay as they were). */
int sd_points_push(sd_points *b, const double *y);

#endif
