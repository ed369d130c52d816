/* family_basins.c — basins of attraction over two state coordinates
 * (spurdyn/family.h): one run per cell on the shared pool (threads, or MPI
 * ranks through a work source), each cell's attractor described by its
 * Poincaré set and numbered by first appearance with the shared matching
 * of src/analysis/attractor.h; resume, per-cell hooks and stopping. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "attractor.h"
#include "family_internal.h"
#include "spurdyn/grid.h"

sd_family_basins_options sd_family_basins_options_default(void)
{
    sd_family_basins_options o = {.x = {.points = 1}, .y = {.points = 1, .index = 1},
                                  .run = sd_family_run_options_default()};
    o.run.tle = 2;
    return o;
}

int sd_family_basins_check(const sd_family *f, const sd_family_basins_options *o, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (sd_family_check_basic_(f, &o->run, err, errlen) ||
        sd_family_check_axis_(&o->x, 1, f->dim, "basins.x", err, errlen) ||
        sd_family_check_axis_(&o->y, 1, f->dim, "basins.y", err, errlen) ||
        sd_family_check_vector_(o->param, f->nparams, "basins.param", err, errlen) ||
        sd_family_check_vector_(o->y0, f->dim, "basins.y0", err, errlen))
        return SD_FAMILY_ERR_ARG;
    if (o->x.index == o->y.index)
        FAIL("basins.x.index = basins.y.index = %zu (allowed: two different state coordinates)", o->x.index);
    if ((double)o->x.points * (double)o->y.points > SD_FAMILY_MAX_CELLS)
        FAIL("basins: %ld x %ld cells (allowed: at most 1e8 in all)", o->x.points, o->y.points);
    if (o->threads < 0) FAIL("basins.threads = %d (allowed: integer >= 1, 0 for all cores)", o->threads);
    double y[SD_FAMILY_MAX_DIM];
    memcpy(y, o->y0, f->dim * sizeof *y);
    y[o->x.index] = o->x.from;
    y[o->y.index] = o->y.from;
    return sd_family_probe_(f, o->param, y, &o->run, err, errlen);
}

typedef struct {
    sd_attr a;               /* first member: sd_attr_number reads the cells with a stride */
    double tle, tle_error;
    sd_motion motion;
} cell_data;

typedef struct {
    const sd_family *f;
    const sd_family_basins_options *o;
    cell_data *cells;        /* NULL with a source: cells only reported */
    sd_family_hooks hooks;
} basins_ctx;

/* The item status of a cell not run because the caller asked to stop. */
enum { CELL_STOPPED = 1 };

static int kind_of(const sd_family_basins_options *o, int period, double tle, sd_motion motion)
{
    return o->match == SD_FAMILY_MATCH_TLE_SIGN ? period == 0 && tle > 0.0 : (int)motion;
}

static int run_cell(void *ctx, sd_map_pool *pool, size_t i, int worker, char *err, size_t errlen)
{
    basins_ctx *c = ctx;
    const sd_family *f = c->f;
    const sd_family_basins_options *o = c->o;
    size_t nx = (size_t)o->x.points, dim = f->dim;
    double y[SD_FAMILY_MAX_DIM];
    memcpy(y, o->y0, dim * sizeof *y);
    y[o->x.index] = sd_sweep_value(o->x.from, o->x.to, o->x.points, (long)(i % nx));
    y[o->y.index] = sd_sweep_value(o->y.from, o->y.to, o->y.points, (long)(i / nx));
    char xb[40], yb[40], xn[64], yn[64], where[300], why[400];
    if (o->axis_names) snprintf(xn, sizeof xn, "%s", o->axis_names[0]), snprintf(yn, sizeof yn, "%s", o->axis_names[1]);
    else snprintf(xn, sizeof xn, "y[%zu]", o->x.index), snprintf(yn, sizeof yn, "y[%zu]", o->y.index);
    snprintf(where, sizeof where, "%s = %s, %s = %s", xn, sd_sweep_format(y[o->x.index], xb, sizeof xb), yn,
             sd_sweep_format(y[o->y.index], yb, sizeof yb));
    cell_data local = {0};
    cell_data *d = c->cells ? &c->cells[i] : &local;
    if (o->resume_done && o->resume_done[i]) {
        if (!c->cells) return 0; /* a work source's done cell: nothing here reads it */
        const sd_family_cell_state *q = &o->resume_cells[i];
        if (sd_attr_restore(q->period, q->box, q->pts, q->npts, dim, &d->a)) {
            snprintf(err, errlen, "%s: out of memory", where);
            return SD_ERR_NOMEM;
        }
        d->tle = q->tle;
        d->tle_error = NAN;
        d->motion = q->motion;
        d->a.kind = kind_of(o, q->period, q->tle, q->motion);
        return 0;
    }
    if (sd_family_stop_(&c->hooks, o->should_stop, o->hook_ctx, o->on_cell != NULL)) {
        snprintf(err, errlen, "stopped by the caller");
        return CELL_STOPPED;
    }
    double *poincare = malloc((size_t)(o->run.periods + 1) * dim * sizeof *poincare);
    if (!poincare) {
        snprintf(err, errlen, "%s: out of memory", where);
        return SD_ERR_NOMEM;
    }
    sd_family_steady_result r;
    sd_family_progress cp = {pool, worker, 0.0, 1.0};
    sd_family_trace t = {.poincare = poincare, .progress = sd_family_progress_, .progress_ctx = &cp};
    int rc = sd_family_run_(f, o->param, y, &o->run, &t, &r, why, sizeof why);
    if (rc == SD_OK) {
        rc = sd_attr_describe(poincare, (size_t)r.npoincare, dim, r.period, &d->a);
        if (rc) snprintf(why, sizeof why, "out of memory");
    }
    free(poincare);
    if (rc) {
        snprintf(err, errlen, "%s: %s", where, why);
        return rc;
    }
    d->tle = r.tle;
    d->tle_error = r.tle_error;
    d->motion = r.motion;
    d->a.kind = kind_of(o, r.period, r.tle, r.motion);
    if (o->on_cell) {
        sd_family_cell_state st = {d->a.period, d->motion, d->tle, d->a.box, d->a.npts, d->a.pts};
        pthread_mutex_lock(&c->hooks.lock);
        if (o->on_cell(o->hook_ctx, i, &st)) c->hooks.stop = 1;
        pthread_mutex_unlock(&c->hooks.lock);
    }
    sd_attr_clear(&local.a);
    return 0;
}

void sd_family_basins_result_free(sd_family_basins_result *r)
{
    if (!r) return;
    free(r->cells);
    free(r->attractors);
    free(r->points);
    free(r->boxes);
    free(r);
}

/* Numbers the attractors of the completed cells and fills the result. */
static int collect(const sd_family_basins_options *o, size_t dim, cell_data *cells, sd_family_basins_result *r)
{
    size_t n = r->ncells ? r->ncells : 1, nrep = 0, npts = 0;
    size_t *rep = malloc(n * sizeof *rep);
    int *number = malloc(n * sizeof *number);
    if (rep && number) {
        sd_attr_number(cells, sizeof *cells, r->ncells, dim, o->run.period_tol, number, rep, &nrep);
        for (size_t a = 0; a < nrep; ++a) npts += cells[rep[a]].a.npts;
        r->attractors = calloc(nrep ? nrep : 1, sizeof *r->attractors);
        r->points = malloc(dim * (npts ? npts : 1) * sizeof *r->points);
        r->boxes = malloc(2 * dim * (nrep ? nrep : 1) * sizeof *r->boxes);
    }
    if (!rep || !number || !r->attractors || !r->points || !r->boxes) {
        free(rep);
        free(number);
        return SD_ERR_NOMEM;
    }
    size_t nx = (size_t)o->x.points;
    for (size_t i = 0; i < r->ncells; ++i)
        r->cells[i] = (sd_family_cell){.x0 = sd_sweep_value(o->x.from, o->x.to, o->x.points, (long)(i % nx)),
                                       .y0 = sd_sweep_value(o->y.from, o->y.to, o->y.points, (long)(i / nx)),
                                       .attractor = number[i], .period = cells[i].a.period,
                                       .motion = cells[i].motion};
    for (size_t a = 0; a < nrep; ++a) {
        const cell_data *d = &cells[rep[a]];
        r->attractors[a] = (sd_family_attractor){.period = d->a.period, .motion = d->motion, .tle = d->tle,
                                                 .tle_error = d->tle_error, .first_cell = rep[a],
                                                 .point_first = r->npoints, .point_count = d->a.npts};
        memcpy(r->points + dim * r->npoints, d->a.pts, dim * d->a.npts * sizeof(double));
        memcpy(r->boxes + 2 * dim * a, d->a.box, 2 * dim * sizeof(double));
        r->npoints += d->a.npts;
    }
    r->nattractors = nrep;
    for (size_t i = 0; i < r->ncells; ++i) r->attractors[r->cells[i].attractor - 1].cells++;
    free(rep);
    free(number);
    return 0;
}

int sd_family_basins_run(const sd_family *f, const sd_family_basins_options *o, sd_family_basins_result **out,
                         char *err, size_t errlen)
{
    *out = NULL;
    int rc = sd_family_basins_check(f, o, err, errlen);
    if (rc) return rc;
    sd_family_basins_result *r = calloc(1, sizeof *r);
    cell_data *cells = NULL;
    if (r) {
        r->dim = f->dim;
        r->nx = (size_t)o->x.points;
        r->ny = (size_t)o->y.points;
        r->total = r->nx * r->ny;
        r->cells = calloc(o->source ? 1 : r->total, sizeof *r->cells);
        cells = calloc(o->source ? 1 : r->total, sizeof *cells);
    }
    int nomem = !r || !r->cells || !cells, stopped = 0;
    if (!nomem) {
        basins_ctx c = {f, o, o->source ? NULL : cells, {PTHREAD_MUTEX_INITIALIZER, 0}};
        r->ncells = sd_map_parallel_from(o->source, r->total, o->threads, run_cell, &c, o->on_progress, o->ctx,
                                         &r->status, r->fault, sizeof r->fault);
        stopped = r->ncells < r->total && r->status == CELL_STOPPED;
        /* With a source this process ran only some cells: numbering needs
         * all of them, so it is left to whoever collects them. */
        if (o->source) r->ncells = 0;
        if (!stopped) nomem = collect(o, f->dim, cells, r) != 0;
    }
    if (cells)
        for (size_t i = 0; i < (o->source ? 1 : r->total); ++i) sd_attr_clear(&cells[i].a);
    free(cells);
    rc = sd_family_end_(stopped, nomem, r && r->status ? r->fault : NULL, err, errlen);
    if (stopped || nomem) sd_family_basins_result_free(r);
    else *out = r;
    return rc;
}
