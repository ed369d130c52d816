/* family_sweep.c — one-parameter sweep of a user family with state
 * continuation (spurdyn/family.h): the up and down segments run on
 * sd_map_parallel, each into its own slot, then joined in fixed order. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "family_internal.h"
#include "spurdyn/family.h"
#include "spurdyn/map.h"
#include "spurdyn/sweep.h"

sd_family_sweep_options sd_family_sweep_options_default(void)
{
    sd_family_sweep_options o;
    memset(&o, 0, sizeof o);
    o.directions = SD_FAMILY_UP;
    o.run = sd_family_run_options_default();
    return o;
}

#define FAIL(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); return SD_FAMILY_ERR_ARG; } while (0)

static int nseg(int d) { return (d & SD_FAMILY_UP ? 1 : 0) + (d & SD_FAMILY_DOWN ? 1 : 0); }

int sd_family_sweep_check(const sd_family *f, const sd_family_sweep_options *o, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (sd_family_check_basic_(f, &o->run, err, errlen) ||
        sd_family_check_axis_(&o->param, 2, f->nparams, "sweep.param", err, errlen) ||
        sd_family_check_vector_(o->base, f->nparams, "sweep.base", err, errlen) ||
        sd_family_check_vector_(o->y0, f->dim, "sweep.y0", err, errlen))
        return SD_FAMILY_ERR_ARG;
    if (o->directions < 1 || o->directions > 3)
        FAIL("sweep.directions = %d (allowed: SD_FAMILY_UP, SD_FAMILY_DOWN or both)", o->directions);
    if (o->threads < 0) FAIL("sweep.threads = %d (allowed: integer >= 1, 0 for all cores)", o->threads);
    if ((double)nseg(o->directions) * (double)o->param.points * (double)o->run.periods * (double)f->dim > 2e8)
        FAIL("sweep: %ld values x %ld periods x dim %zu: more than 2e8 Poincaré coordinates to keep",
             o->param.points, o->run.periods, f->dim);
    double p[SD_FAMILY_MAX_PARAMS];
    memcpy(p, o->base, f->nparams * sizeof *p);
    for (int end = 0; end < 2; ++end) {
        p[o->param.index] = end ? o->param.to : o->param.from;
        if (sd_family_probe_(f, p, o->y0, &o->run, err, errlen)) return SD_FAMILY_ERR_ARG;
    }
    return 0;
}

typedef struct {
    int direction;
    sd_family_row *rows;
    double *pts, *ends;
    size_t done;
    int status;
    char fault[512];
} segment;

typedef struct {
    const sd_family *f;
    const sd_family_sweep_options *o;
    segment *seg;
} sweep_ctx;

static int run_segment(void *ctx, sd_map_pool *pool, size_t si, int worker, char *err, size_t errlen)
{
    (void)err, (void)errlen;
    sweep_ctx *c = ctx;
    const sd_family *f = c->f;
    const sd_family_sweep_options *o = c->o;
    segment *sg = &c->seg[si];
    size_t dim = f->dim, npts = (size_t)o->run.periods * dim, n = (size_t)o->param.points;
    double p[SD_FAMILY_MAX_PARAMS];
    memcpy(p, o->base, f->nparams * sizeof *p);
    const double *y = o->y0;
    for (size_t k = 0; k < n; ++k) {
        long i = sg->direction == SD_FAMILY_UP ? (long)k : (long)(n - 1 - k);
        double v = sd_sweep_value(o->param.from, o->param.to, o->param.points, i);
        p[o->param.index] = v;
        sd_family_row *row = &sg->rows[k];
        row->value = v;
        row->direction = sg->direction;
        char why[400];
        int rc = sd_family_run_(f, p, y, &o->run, sg->pts + k * npts, sg->ends + k * dim, &row->r, why, sizeof why);
        if (rc) {
            char nb[64], vb[40];
            snprintf(sg->fault, sizeof sg->fault, "%s = %s (direction %s): %s",
                     sd_family_param_name_(f, o->param.index, nb, sizeof nb), sd_sweep_format(v, vb, sizeof vb),
                     sg->direction == SD_FAMILY_UP ? "up" : "down", why);
            sg->status = rc;
            return 0; /* the segment ends here; the other one runs on */
        }
        y = sg->ends + k * dim;
        sg->done = k + 1;
        sd_map_partial(pool, worker, (double)(k + 1) / (double)n);
    }
    return 0;
}

void sd_family_sweep_result_free(sd_family_sweep_result *r)
{
    if (!r) return;
    free(r->rows);
    free(r->poincare);
    free(r->end);
    free(r);
}

int sd_family_sweep_run(const sd_family *f, const sd_family_sweep_options *o, sd_family_sweep_result **out,
                        char *err, size_t errlen)
{
    *out = NULL;
    int rc = sd_family_sweep_check(f, o, err, errlen);
    if (rc) return rc;
    size_t ns = (size_t)nseg(o->directions), n = (size_t)o->param.points, dim = f->dim;
    size_t npts = (size_t)o->run.periods * dim;
    segment seg[2];
    memset(seg, 0, sizeof seg);
    sd_family_sweep_result *r = calloc(1, sizeof *r);
    int nomem = !r;
    for (size_t s = 0, d = 0; s < ns; ++s) {
        while (!(o->directions & (1 << d))) ++d;
        seg[s].direction = 1 << d++;
        seg[s].rows = calloc(n, sizeof *seg[s].rows);
        seg[s].pts = malloc(n * npts * sizeof *seg[s].pts);
        seg[s].ends = malloc(n * dim * sizeof *seg[s].ends);
        nomem |= !seg[s].rows || !seg[s].pts || !seg[s].ends;
    }
    if (!nomem) {
        r->rows = calloc(ns * n, sizeof *r->rows);
        r->poincare = malloc(ns * n * npts * sizeof *r->poincare);
        r->end = malloc(ns * n * dim * sizeof *r->end);
        nomem = !r->rows || !r->poincare || !r->end;
    }
    if (!nomem) {
        sweep_ctx c = {f, o, seg};
        int status = 0;
        char ferr[512] = "";
        sd_map_parallel(ns, o->threads, run_segment, &c, o->on_progress, o->ctx, &status, ferr, sizeof ferr);
        r->dim = dim;
        r->segments = ns;
        r->values_total = ns * n;
        for (size_t s = 0; s < ns; ++s) {
            for (size_t k = 0; k < seg[s].done; ++k) {
                sd_family_row *row = &r->rows[r->nrows];
                *row = seg[s].rows[k];
                row->poincare_first = r->nrows * (size_t)o->run.periods;
                row->poincare_count = (size_t)o->run.periods;
                memcpy(r->poincare + r->nrows * npts, seg[s].pts + k * npts, npts * sizeof(double));
                memcpy(r->end + r->nrows * dim, seg[s].ends + k * dim, dim * sizeof(double));
                r->nrows++;
            }
            if (seg[s].status && !r->status) {
                r->status = seg[s].status;
                snprintf(r->fault, sizeof r->fault, "%s", seg[s].fault);
            }
        }
    }
    for (size_t s = 0; s < ns; ++s) {
        free(seg[s].rows);
        free(seg[s].pts);
        free(seg[s].ends);
    }
    if (nomem) {
        sd_family_sweep_result_free(r);
        snprintf(err, errlen, "out of memory");
        return SD_FAMILY_ERR_NOMEM;
    }
    *out = r;
    if (r->status) {
        snprintf(err, errlen, "%s", r->fault);
        return SD_FAMILY_ERR_FAULT;
    }
    return SD_FAMILY_OK;
}
