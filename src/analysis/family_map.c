/* family_map.c — two-parameter maps (spurdyn/family.h): one run per grid
 * point from the same start state, dynamically scheduled on the shared
 * pool (threads, or MPI ranks through a work source) and stored by index;
 * resume, per-point hooks and stopping for checkpointed runs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "family_internal.h"
#include "spurdyn/grid.h"

sd_family_map_options sd_family_map_options_default(void)
{
    return (sd_family_map_options){.x = {.points = 1}, .y = {.points = 1, .index = 1},
                                   .run = sd_family_run_options_default()};
}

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
    sd_family_map_point *pts;     /* NULL with a source: points only reported */
    sd_family_hooks hooks;
} map_ctx;

/* The item status of a point not run because the map was stopped (the
 * pool's statuses are otherwise 0 or negative sd_status codes). */
enum { POINT_STOPPED = 1 };

static int run_point(void *ctx, sd_map_pool *pool, size_t i, int worker, char *err, size_t errlen)
{
    map_ctx *c = ctx;
    const sd_family *f = c->f;
    const sd_family_map_options *o = c->o;
    size_t nx = (size_t)o->x.points;
    double p[SD_FAMILY_MAX_PARAMS];
    memcpy(p, o->base, f->nparams * sizeof *p);
    sd_family_map_point local, *q = c->pts ? &c->pts[i] : &local;
    double xv = p[o->x.index] = sd_sweep_value(o->x.from, o->x.to, o->x.points, (long)(i % nx));
    double yv = p[o->y.index] = sd_sweep_value(o->y.from, o->y.to, o->y.points, (long)(i / nx));
    char xn[64], yn[64], xb[40], yb[40], where[300], why[400];
    snprintf(where, sizeof where, "%s = %s, %s = %s%s%s%s", sd_family_param_name_(f, o->x.index, xn, sizeof xn),
             sd_sweep_format(xv, xb, sizeof xb), sd_family_param_name_(f, o->y.index, yn, sizeof yn),
             sd_sweep_format(yv, yb, sizeof yb), o->label ? " (" : "", o->label ? o->label : "", o->label ? ")" : "");
    if (o->resume_done && o->resume_done[i]) {
        const sd_family_map_point *r = &o->resume_points[i];
        if (r->x_value != xv || r->y_value != yv) {
            snprintf(err, errlen, "%s: resume: the stored point is not this grid point", where);
            return SD_ERR_BADARG;
        }
        *q = *r;
        return 0;
    }
    if (sd_family_stop_(&c->hooks, o->should_stop, o->hook_ctx, o->on_point != NULL)) {
        snprintf(err, errlen, "stopped by the caller");
        return POINT_STOPPED;
    }
    q->x_value = xv;
    q->y_value = yv;
    double *poincare = malloc((size_t)(o->run.periods + 1) * f->dim * sizeof *poincare);
    if (!poincare) {
        snprintf(err, errlen, "%s: out of memory", where);
        return SD_ERR_NOMEM;
    }
    sd_family_progress pp = {pool, worker, 0.0, 1.0};
    sd_family_trace t = {.poincare = poincare, .progress = sd_family_progress_, .progress_ctx = &pp};
    int rc = sd_family_run_(f, p, o->y0, &o->run, &t, &q->r, why, sizeof why);
    free(poincare);
    if (rc) {
        snprintf(err, errlen, "%s: %s", where, why);
        return rc;
    }
    if (o->on_point) {
        pthread_mutex_lock(&c->hooks.lock);
        if (o->on_point(o->hook_ctx, i, q)) c->hooks.stop = 1;
        pthread_mutex_unlock(&c->hooks.lock);
    }
    return 0;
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
        r->points = calloc(o->source ? 1 : r->total, sizeof *r->points);
    }
    if (!r || !r->points) {
        sd_family_map_result_free(r);
        return sd_family_end_(0, 1, NULL, err, errlen);
    }
    map_ctx c = {f, o, o->source ? NULL : r->points, {PTHREAD_MUTEX_INITIALIZER, 0}};
    r->npoints = sd_map_parallel_from(o->source, r->total, o->threads, run_point, &c, o->on_progress, o->ctx,
                                      &r->status, r->fault, sizeof r->fault);
    int faulted = r->npoints < r->total;
    rc = sd_family_end_(faulted && r->status == POINT_STOPPED, 0, faulted ? r->fault : NULL, err, errlen);
    if (o->source) r->npoints = 0;
    if (rc == SD_FAMILY_STOPPED) sd_family_map_result_free(r);
    else *out = r;
    return rc;
}
