/* attractor.c — Poincaré-set descriptions of attractors and their matching
 * by first appearance (src/analysis/attractor.h), shared by the gear
 * basins and the family basins. */
#include "attractor.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/solver.h"

int sd_attr_describe(const double *pts, size_t n, size_t dim, int period, sd_attr *a)
{
    memset(a, 0, sizeof *a);
    size_t keep = period > 0 && (size_t)period <= n ? (size_t)period
                  : n < SD_ATTR_FREE_POINTS         ? n
                                                    : SD_ATTR_FREE_POINTS;
    a->box = malloc((2 + keep) * dim * sizeof *a->box);
    if (!a->box) return SD_ERR_NOMEM;
    a->pts = a->box + 2 * dim;
    a->npts = keep;
    a->period = period;
    for (size_t k = 0; k < dim; ++k) {
        a->box[2 * k] = INFINITY;
        a->box[2 * k + 1] = -INFINITY;
    }
    for (size_t i = 0; i < n; ++i)
        for (size_t k = 0; k < dim; ++k) {
            double x = pts[i * dim + k];
            if (x < a->box[2 * k]) a->box[2 * k] = x;
            if (x > a->box[2 * k + 1]) a->box[2 * k + 1] = x;
        }
    if (period > 0 && (size_t)period <= n) {
        /* The last p points, rotated to start at the smallest first coordinate. */
        size_t base = n - keep, best = 0;
        for (size_t k = 1; k < keep; ++k)
            if (pts[dim * (base + k)] < pts[dim * (base + best)]) best = k;
        for (size_t k = 0; k < keep; ++k)
            memcpy(a->pts + dim * k, pts + dim * (base + (best + k) % keep), dim * sizeof *a->pts);
    } else {
        a->period = 0;
        if (keep) memcpy(a->pts, pts, dim * keep * sizeof *a->pts);
    }
    return 0;
}

static int near(const double *a, const double *b, size_t dim, double tol)
{
    double s = 1.0;
    for (size_t k = 0; k < dim; ++k) s += fabs(a[k]);
    double scale = tol * s;
    for (size_t k = 0; k < dim; ++k)
        if (!(fabs(a[k] - b[k]) <= scale)) return 0;
    return 1;
}

static double box_width(const double *box, size_t dim, double tol)
{
    double s = 1.0;
    for (size_t k = 0; k < dim; ++k) s += fmax(fabs(box[2 * k]), fabs(box[2 * k + 1]));
    return tol * s;
}

int sd_attr_same(const sd_attr *a, const sd_attr *rep, size_t dim, double tol)
{
    if (a->period != rep->period) return 0;
    if (a->period > 0) {
        for (size_t k = 0; k < a->npts; ++k) {
            int found = 0;
            for (size_t j = 0; j < rep->npts && !found; ++j)
                found = near(a->pts + dim * k, rep->pts + dim * j, dim, tol);
            if (!found) return 0;
        }
        return 1;
    }
    if (a->kind != rep->kind) return 0;
    double w = box_width(a->box, dim, tol) + box_width(rep->box, dim, tol);
    for (size_t k = 0; k < dim; ++k)
        if (!(a->box[2 * k] <= rep->box[2 * k + 1] + w && rep->box[2 * k] <= a->box[2 * k + 1] + w)) return 0;
    return 1;
}

#define AT(i) ((const sd_attr *)((const char *)base + (i) * stride))

void sd_attr_number(const void *base, size_t stride, size_t n, size_t dim, double tol, int *number, size_t *rep,
                    size_t *nrep)
{
    size_t m = 0;
    for (size_t i = 0; i < n; ++i) {
        size_t k = 0;
        while (k < m && !sd_attr_same(AT(i), AT(rep[k]), dim, tol)) ++k;
        if (k == m) rep[m++] = i;
        number[i] = (int)k + 1;
    }
    *nrep = m;
}

int sd_attr_restore(int period, const double *box, const double *pts, size_t npts, size_t dim, sd_attr *a)
{
    memset(a, 0, sizeof *a);
    a->box = malloc((2 + npts) * dim * sizeof *a->box);
    if (!a->box) return SD_ERR_NOMEM;
    a->pts = a->box + 2 * dim;
    a->npts = npts;
    a->period = period;
    memcpy(a->box, box, 2 * dim * sizeof *box);
    if (npts) memcpy(a->pts, pts, npts * dim * sizeof *pts);
    return 0;
}

void sd_attr_clear(sd_attr *a)
{
    free(a->box);
    a->box = a->pts = NULL;
    a->npts = 0;
}
