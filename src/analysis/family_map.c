/* family_map.c — two-parameter map of a user family (spurdyn/family.h):
 * one run per grid point from the same start state, dynamically scheduled
 * on sd_map_parallel and stored by index. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "family_internal.h"
#include "spurdyn/family.h"
#include "spurdyn/map.h"
#include "spurdyn/sweep.h"

sd_family_map_options sd_family_map_options_default(void)
{
    sd_family_map_options o;
    memset(&o, 0, sizeof o);
    o.x.points = o.y.points = 1;
    o.y.index = 1;
    o.run = sd_family_run_options_default();
    return o;
}

#define FAIL(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); return SD_FAMILY_ERR_ARG; } while (0)

int sd_family_map_check(const sd_family *f, const sd_family_map_options *o, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (sd_family_check_basic_(f, &o->run, err, errlen) ||
        sd_family_check_axis_(&o->x, 1, f->nparams, "map.x", err, errlen) ||
        sd_family_check_axis_(&o->y, 1, f->nparams, "map.y", err, errlen) ||
        sd_family_check_vector_(o->base, f->nparams, "map.base", err, errlen) ||
        sd_family_check_vector_(o->y0, f->dim, "map.y0", err, errlen))
        return SD_FAMILY_ERR_ARG;
    if (o->x.index == o->y.index) FAIL("map.x.index = map.y.index = %zu (allowed: two different parameters)", o->x.index);
    if ((double)o->x.points * (double)o->y.points > SD_FAMILY_MAX_CELLS)
        FAIL("map: %ld x %ld points (allowed: at most 1e8 in all)", o->x.points, o->y.points);
    if (o->threads < 0) FAIL("map.threads = %d (allowed: integer >= 1, 0 for all cores)", o->threads);
    double p[SD_FAMILY_MAX_PARAMS];
    memcpy(p, o->base, f->nparams * sizeof *p);
    for (int corner = 0; corner < 4; ++corner) {
        p[o->x.index] = corner & 1 ? o->x.to : o->x.from;
        p[o->y.index] = corner & 2 ? o->y.to : o->y.from;
        if (sd_family_probe_(f, p, o->y0, &o->run, err, errlen)) return SD_FAMILY_ERR_ARG;
    }
    return 0;
}

typedef struct {
    const sd_family *f;
    const sd_family_map_options *o;
    sd_family_map_point *pts;
} map_ctx;

static int run_point(void *ctx, sd_map_pool *pool, size_t i, int worker, char *err, size_t errlen)
{
    (void)pool, (void)worker;
    map_ctx *c = ctx;
    const sd_family *f = c->f;
    const sd_family_map_options *o = c->o;
    size_t nx = (size_t)o->x.points;
    double p[SD_FAMILY_MAX_PARAMS];
    memcpy(p, o->base, f->nparams * sizeof *p);
    sd_family_map_point *q = &c->pts[i];
    q->x_value = p[o->x.index] = sd_sweep_value(o->x.from, o->x.to, o->x.points, (long)(i % nx));
    q->y_value = p[o->y.index] = sd_sweep_value(o->y.from, o->y.to, o->y.points, (long)(i / nx));
    double *poincare = malloc((size_t)o->run.periods * f->dim * sizeof *poincare);
    if (!poincare) {
        snprintf(err, errlen, "out of memory");
        return SD_ERR_NOMEM;
    }
    char why[400];
    int rc = sd_family_run_(f, p, o->y0, &o->run, poincare, NULL, &q->r, why, sizeof why);
    free(poincare);
    if (rc) {
        char xn[64], yn[64], xb[40], yb[40];
        snprintf(err, errlen, "%s = %s, %s = %s: %s", sd_family_param_name_(f, o->x.index, xn, sizeof xn),
                 sd_sweep_format(q->x_value, xb, sizeof xb), sd_family_param_name_(f, o->y.index, yn, sizeof yn),
                 sd_sweep_format(q->y_value, yb, sizeof yb), why);
    }
    return rc;
}

void sd_family_map_result_free(sd_family_map_result *r)
{
    if (!r) return;
    free(r->points);
    free(r);
}

int sd_family_map_run(const sd_family *f, const sd_family_map_options *o, sd_family_map_result **out, char *err,
                      size_t errlen)
{
    *out = NULL;
    int rc = sd_family_map_check(f, o, err, errlen);
    if (rc) return rc;
    sd_family_map_result *r = calloc(1, sizeof *r);
    if (r) {
        r->nx = (size_t)o->x.points;
        r->ny = (size_t)o->y.points;
        r->total = r->nx * r->ny;
        r->points = calloc(r->total, sizeof *r->points);
    }
    if (!r || !r->points) {
        sd_family_map_result_free(r);
        snprintf(err, errlen, "out of memory");
        return SD_FAMILY_ERR_NOMEM;
    }
    map_ctx c = {f, o, r->points};
    r->npoints = sd_map_parallel(r->total, o->threads, run_point, &c, o->on_progress, o->ctx, &r->status, r->fault,
                                 sizeof r->fault);
    *out = r;
    if (r->npoints < r->total) {
        snprintf(err, errlen, "%s", r->fault);
        return SD_FAMILY_ERR_FAULT;
    }
    return SD_FAMILY_OK;
}
