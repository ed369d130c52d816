/* family_sweep.c — one-parameter sweeps with state continuation
 * (spurdyn/family.h): the units of work (family x direction x chunk) run
 * on the shared pool (sd_map_parallel_from, so threads and MPI ranks take
 * them alike), each writing only its own rows, then joined in fixed order;
 * resume, per-value hooks and stopping for checkpointed runs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "family_internal.h"
#include "spurdyn/grid.h"

sd_family_sweep_options sd_family_sweep_options_default(void)
{
    return (sd_family_sweep_options){.directions = SD_FAMILY_UP, .run = sd_family_run_options_default()};
}

static int ndir(int d) { return (d & SD_FAMILY_UP ? 1 : 0) + (d & SD_FAMILY_DOWN ? 1 : 0); }

static const sd_family *family_at(const sd_family *f, const sd_family_sweep_options *o, size_t i)
{
    return i ? o->variants[i - 1] : f;
}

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
    if (o->nvariants > 7) FAIL("sweep.nvariants = %zu (allowed: 0 .. 7)", o->nvariants);
    if (o->chunks < 0 || o->chunks > o->param.points)
        FAIL("sweep.chunks = %ld (allowed: integer in [0, sweep.param.points = %ld])", o->chunks, o->param.points);
    if (o->overlap < 0 || o->overlap >= o->param.points)
        FAIL("sweep.overlap = %ld (allowed: integer in [0, %ld])", o->overlap, o->param.points - 1);
    size_t nfam = 1 + o->nvariants;
    if ((double)nfam * ndir(o->directions) * (double)o->param.points * (double)(o->run.periods + 1) * (double)f->dim >
        2e8)
        FAIL("sweep: %ld values x %ld periods x dim %zu: more than 2e8 Poincaré coordinates to keep",
             o->param.points, o->run.periods, f->dim);
    for (size_t v = 0; v < nfam; ++v) {
        const sd_family *g = family_at(f, o, v);
        if (v && (!g || sd_family_check_basic_(g, &o->run, err, errlen))) {
            if (!g) FAIL("sweep.variants[%zu]: NULL", v - 1);
            return SD_FAMILY_ERR_ARG;
        }
        if (g->dim != f->dim || g->nparams != f->nparams)
            FAIL("sweep.variants[%zu]: dim %zu, nparams %zu (allowed: as the first family's, %zu and %zu)", v - 1,
                 g->dim, g->nparams, f->dim, f->nparams);
        double p[SD_FAMILY_MAX_PARAMS];
        memcpy(p, o->base, f->nparams * sizeof *p);
        for (int end = 0; end < 2; ++end) {
            p[o->param.index] = end ? o->param.to : o->param.from;
            if (sd_family_probe_(g, p, o->y0, &o->run, err, errlen)) return SD_FAMILY_ERR_ARG;
        }
    }
    return 0;
}

/* One unit of work: the visiting positions [k0, k1) of a (family,
 * direction) segment. */
typedef struct {
    size_t fam, seg;
    int direction;
    long k0, k1;
    sd_family_row *rows;
    size_t nrows;
    double *pts, *ends;          /* (k1 - k0) (periods + 1) dim and (k1 - k0) dim */
    size_t npts;                 /* points stored */
    int status, stopped;
    char fault[512];
} unit;

typedef struct {
    const sd_family *f;
    const sd_family_sweep_options *o;
    unit *u;
    sd_family_hooks hooks;
} sweep_ctx;

static double value_at(const sd_family_sweep_options *o, int direction, long k)
{
    long i = direction == SD_FAMILY_UP ? k : o->param.points - 1 - k;
    return sd_sweep_value(o->param.from, o->param.to, o->param.points, i);
}

static int run_unit(void *ctx, sd_map_pool *pool, size_t ui, int worker, char *err, size_t errlen)
{
    (void)err, (void)errlen;
    sweep_ctx *c = ctx;
    const sd_family_sweep_options *o = c->o;
    unit *u = &c->u[ui];
    const sd_family *f = family_at(c->f, o, u->fam);
    size_t dim = f->dim, room = (size_t)(o->run.periods + 1) * dim;
    double p[SD_FAMILY_MAX_PARAMS], y[SD_FAMILY_MAX_DIM], scratch_end[SD_FAMILY_MAX_DIM];
    memcpy(p, o->base, f->nparams * sizeof *p);
    memcpy(y, o->y0, dim * sizeof *y);
    double *warm = NULL;
    long k = u->k0 + (long)u->nrows, from = u->k0;
    if (u->nrows) memcpy(y, u->ends + (u->nrows - 1) * dim, dim * sizeof *y);
    else from = u->k0 > o->overlap ? u->k0 - o->overlap : 0;
    if (from < u->k0 && !(warm = malloc(room * sizeof *warm))) {
        u->status = SD_ERR_NOMEM;
        snprintf(u->fault, sizeof u->fault, "out of memory");
        return 0;
    }
    sd_family_progress up = {pool, worker, (double)u->nrows, (double)(u->k1 - u->k0)};
    for (long q = u->nrows ? k : from; q < u->k1; ++q) {
        if (sd_family_stop_(&c->hooks, o->should_stop, o->hook_ctx, o->on_value != NULL)) {
            u->stopped = 1;
            break;
        }
        int record = q >= u->k0;
        double v = value_at(o, u->direction, q);
        p[o->param.index] = v;
        sd_family_row row = {.value = v, .direction = u->direction, .family = u->fam};
        sd_family_trace t = {.poincare = record ? u->pts + u->npts * dim : warm,
                             .y_end = record ? u->ends + u->nrows * dim : scratch_end,
                             .progress = record ? sd_family_progress_ : NULL,
                             .progress_ctx = &up};
        char why[400];
        int rc = sd_family_run_(f, p, y, &o->run, &t, &row.r, why, sizeof why);
        if (rc) {
            char name[64], vb[40];
            const char *label = o->labels ? o->labels[u->fam] : NULL;
            u->status = rc;
            snprintf(u->fault, sizeof u->fault, "%s = %s (direction %s%s%s): %s",
                     sd_family_param_name_(f, o->param.index, name, sizeof name), sd_sweep_format(v, vb, sizeof vb),
                     u->direction == SD_FAMILY_UP ? "up" : "down", label ? ", " : "", label ? label : "", why);
            break; /* continuation past a failed state is meaningless; the other units run on */
        }
        memcpy(y, t.y_end, dim * sizeof *y);
        if (!record) continue;
        row.poincare_first = u->npts;
        row.poincare_count = (size_t)row.r.npoincare;
        u->rows[u->nrows] = row;
        u->npts += row.poincare_count;
        u->nrows++;
        up.done = (double)u->nrows;
        sd_map_partial(pool, worker, up.done / up.n);
        if (o->on_value) {
            pthread_mutex_lock(&c->hooks.lock);
            if (o->on_value(o->hook_ctx, ui, u->nrows - 1, &row, u->pts + row.poincare_first * dim,
                            u->ends + (u->nrows - 1) * dim))
                c->hooks.stop = 1;
            pthread_mutex_unlock(&c->hooks.lock);
        }
    }
    free(warm);
    return 0;
}

/* The resumed rows of unit u: its leading values in visiting order, with
 * their points and final states. */
static int take_resumed(const sd_family *f, const sd_family_sweep_options *o, unit *u, char *err, size_t errlen)
{
    const sd_family_sweep_result *res = o->resume;
    size_t dim = f->dim;
    double a = value_at(o, u->direction, u->k0), b = value_at(o, u->direction, u->k1 - 1);
    for (size_t j = 0; j < res->nrows; ++j) {
        const sd_family_row *w = &res->rows[j];
        /* rows of the other chunks of this segment lie outside the chunk's
         * values (the grid is monotonic) */
        if (w->family != u->fam || w->direction != u->direction || !(w->value >= fmin(a, b) && w->value <= fmax(a, b)))
            continue;
        long k = u->k0 + (long)u->nrows;
        if (k >= u->k1 || w->value != value_at(o, u->direction, k) || w->poincare_count > (size_t)(o->run.periods + 1) ||
            w->poincare_first + w->poincare_count > res->npoincare || w->poincare_first + w->poincare_count < w->poincare_first) {
            char name[64], vb[40];
            snprintf(err, errlen, "resume: the row %s = %s (direction %s) is not value %ld of this sweep",
                     sd_family_param_name_(f, o->param.index, name, sizeof name), sd_sweep_format(w->value, vb, sizeof vb),
                     w->direction == SD_FAMILY_UP ? "up" : "down", k + 1);
            return SD_FAMILY_ERR_ARG;
        }
        sd_family_row *r = &u->rows[u->nrows];
        *r = *w;
        r->poincare_first = u->npts;
        memcpy(u->pts + u->npts * dim, res->poincare + w->poincare_first * dim, w->poincare_count * dim * sizeof(double));
        memcpy(u->ends + u->nrows * dim, res->end + j * dim, dim * sizeof(double));
        u->npts += w->poincare_count;
        u->nrows++;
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

static void free_units(unit *u, size_t n)
{
    for (size_t i = 0; u && i < n; ++i) {
        free(u[i].rows);
        free(u[i].pts);
        free(u[i].ends);
    }
    free(u);
}

/* Joins the units in order; a fault ends its segment's rows (later chunks
 * dropped). */
static sd_family_sweep_result *join(const sd_family_sweep_options *o, size_t dim, unit *u, size_t nu, size_t nseg)
{
    sd_family_sweep_result *r = calloc(1, sizeof *r);
    size_t nrows = 0, npts = 0;
    for (size_t i = 0; i < nu; ++i) nrows += u[i].nrows, npts += u[i].npts;
    if (r) {
        r->rows = malloc((nrows ? nrows : 1) * sizeof *r->rows);
        r->poincare = malloc(dim * (npts ? npts : 1) * sizeof *r->poincare);
        r->end = malloc(dim * (nrows ? nrows : 1) * sizeof *r->end);
    }
    if (!r || !r->rows || !r->poincare || !r->end) {
        sd_family_sweep_result_free(r);
        return NULL;
    }
    r->dim = dim;
    r->segments = nseg;
    r->values_total = nseg * (size_t)o->param.points;
    size_t faulted = nseg;
    for (size_t i = 0; i < nu; ++i) {
        if (u[i].seg == faulted) continue;
        for (size_t j = 0; j < u[i].nrows; ++j) {
            sd_family_row row = u[i].rows[j];
            row.poincare_first += r->npoincare;
            memcpy(r->end + r->nrows * dim, u[i].ends + j * dim, dim * sizeof(double));
            r->rows[r->nrows++] = row;
        }
        memcpy(r->poincare + r->npoincare * dim, u[i].pts, u[i].npts * dim * sizeof(double));
        r->npoincare += u[i].npts;
        if (u[i].status) {
            faulted = u[i].seg;
            if (!r->status) {
                r->status = u[i].status;
                snprintf(r->fault, sizeof r->fault, "%s", u[i].fault);
            }
        }
    }
    return r;
}

int sd_family_sweep_run(const sd_family *f, const sd_family_sweep_options *o, sd_family_sweep_result **out,
                        char *err, size_t errlen)
{
    *out = NULL;
    int rc = sd_family_sweep_check(f, o, err, errlen);
    if (rc) return rc;
    int dirs[2], nd = 0;
    if (o->directions & SD_FAMILY_UP) dirs[nd++] = SD_FAMILY_UP;
    if (o->directions & SD_FAMILY_DOWN) dirs[nd++] = SD_FAMILY_DOWN;
    size_t nseg = (1 + o->nvariants) * (size_t)nd, nchunk = o->chunks > 1 ? (size_t)o->chunks : 1;
    size_t nu = nseg * nchunk, dim = f->dim, n = (size_t)o->param.points, room = (size_t)(o->run.periods + 1) * dim;
    unit *u = calloc(nu, sizeof *u);
    int nomem = !u;
    for (size_t i = 0; !nomem && i < nu; ++i) {
        size_t seg = i / nchunk, ch = i % nchunk;
        u[i] = (unit){.seg = seg, .fam = seg / (size_t)nd, .direction = dirs[seg % (size_t)nd],
                      .k0 = (long)(ch * n / nchunk), .k1 = (long)((ch + 1) * n / nchunk)};
        size_t len = (size_t)(u[i].k1 - u[i].k0);
        u[i].rows = calloc(len, sizeof *u[i].rows);
        u[i].pts = malloc(len * room * sizeof *u[i].pts);
        u[i].ends = malloc(len * dim * sizeof *u[i].ends);
        nomem = !u[i].rows || !u[i].pts || !u[i].ends;
        if (!nomem && o->resume && (rc = take_resumed(family_at(f, o, u[i].fam), o, &u[i], err, errlen))) {
            free_units(u, nu);
            return rc;
        }
    }
    sweep_ctx c = {f, o, u, {PTHREAD_MUTEX_INITIALIZER, 0}};
    int stopped = 0;
    if (!nomem) {
        int status = 0;
        char ferr[512] = "";
        sd_map_parallel_from(o->source, nu, o->threads, run_unit, &c, o->on_progress, o->ctx, &status, ferr,
                             sizeof ferr);
        for (size_t i = 0; i < nu; ++i) stopped |= u[i].stopped;
        if (!stopped) nomem = !(*out = join(o, dim, u, nu, nseg));
    }
    free_units(u, nu);
    const char *fault = !stopped && !nomem && (*out)->status ? (*out)->fault : NULL;
    return sd_family_end_(stopped, nomem, fault, err, errlen);
}
