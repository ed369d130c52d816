/* points.c — the growing array of section points (points.h). */
#include "points.h"

#include <stdlib.h>

int sd_points_push(sd_points *b, const double *y)
{
    if (b->n == b->cap) {
        size_t cap = b->cap ? 2 * b->cap : 256;
        double *p = realloc(b->pts, 2 * cap * sizeof *p);
        if (!p) {
            b->nomem = 1;
            return 1;
        }
        b->pts = p;
        b->cap = cap;
    }
    b->pts[2 * b->n] = y[0];
    b->pts[2 * b->n + 1] = y[1];
    b->n++;
    return 0;
}
