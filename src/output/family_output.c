/* family_output.c — checkpointed, resumable sweeps and maps of a user's
 * family written as the CSV files `spurdyn plot` reads
 * (spurdyn/family_output.h): the identity text, the checkpoint records of
 * rows and points and their reading back, the writers. */
#include "spurdyn/family_output.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/checkpoint.h"
#include "spurdyn/output.h"
#include "spurdyn/sweep.h"

sd_family_output_options sd_family_output_options_default(void)
{
    sd_family_output_options w;
    memset(&w, 0, sizeof w);
    w.sync_interval = 1.0;
    return w;
}

/* ----- text ------------------------------------------------------------------- */

static void put_vector(FILE *t, const char *what, const double *v, size_t n)
{
    fprintf(t, "%s =", what);
    for (size_t i = 0; i < n; ++i) fprintf(t, " %.17g", v[i]);
    fprintf(t, "\n");
}

/* Everything that shapes a run's result, as text: the checkpoint identity
 * and the files' configuration header. */
static void put_run(FILE *t, const sd_family *f, const sd_family_run_options *r, const sd_family_output_options *w)
{
    const sd_solver_options *s = &r->solver;
    fprintf(t, "family: dim %zu, nparams %zu, extra columns %zu\n", f->dim, f->nparams, f->nextra);
    fprintf(t, "run: transient %ld, periods %ld, max_period %d, period_tol %.17g, coord %d, guard %d, dense_checks %d, "
           "tle %d, tle_periods %ld\n",
        r->transient, r->periods, r->max_period, r->period_tol, r->coord, r->guard, r->dense_checks, r->tle,
        r->tle_periods);
    fprintf(t, "solver: method %d, rtol %.17g, atol %.17g, h_fixed %.17g, h_max %.17g, max_events %zu, event_window %.17g, "
           "crossing_checks %d, exact_linear %d\n",
        (int)s->method, s->rtol, s->atol, s->h_fixed, s->h_max, s->max_events, s->event_window, s->crossing_checks,
        s->exact_linear);
    const sd_classify_options *c = &r->classify;
    fprintf(t, "classify: k_sigma %.17g, tle_floor %.17g, min_points %zu, dup_tol %.17g, dup_fraction %.17g, "
           "gap_factor %.17g, max_crossings %zu, plane %d %d\n",
        c->k_sigma, c->tle_floor, c->min_points, c->dup_tol, c->dup_fraction, c->gap_factor, c->max_crossings,
        c->plane[0], c->plane[1]);
    if (w->identity) fprintf(t, "%s\n", w->identity);
}

static void put_stat_header(FILE *s, const sd_family *f, const sd_family_run_options *r,
                            const sd_family_output_options *w)
{
    char c[64];
    sd_family_output_state_name(f, w, (size_t)r->coord, c, sizeof c);
    fprintf(s, "period,tle,tle_error,motion,%s_min,%s_max,guard_min", c, c);
    for (size_t j = 0; j < f->nextra; ++j) {
        if (f->extra_names && f->extra_names[j]) fprintf(s, ",%s", f->extra_names[j]);
        else fprintf(s, ",extra%zu", j);
    }
}

static void put_stats(FILE *s, const sd_family *f, const sd_family_steady_result *q)
{
    fprintf(s, "%d,%.12g,%.12g,%s,%.12g,%.12g,%.12g", q->period, q->tle, q->tle_error, sd_motion_name(q->motion),
            q->coord_min, q->coord_max, q->guard_min);
    for (size_t j = 0; j < f->nextra; ++j) fprintf(s, ",%.12g", q->extra[j]);
}

static int open_checkpoint(const sd_family_output_options *w, const char *kind, const char *identity,
                           sd_checkpoint **ck, char *err, size_t errlen)
{
    if (!w->dir || !w->dir[0]) {
        snprintf(err, errlen, "output.dir: missing (allowed: a directory path)");
        return SD_FAMILY_ERR_ARG;
    }
    if (sd_make_dir(w->dir, err, errlen)) return SD_FAMILY_ERR_IO;
    int rc = sd_checkpoint_open(w->dir, kind, identity, w->resume, w->sync_interval, ck, err, errlen);
    return rc == SD_CKPT_OK ? 0 : rc == SD_CKPT_MISMATCH ? SD_FAMILY_ERR_ARG : rc == SD_CKPT_ERR_NOMEM
                                                                                   ? SD_FAMILY_ERR_NOMEM
                                                                                   : SD_FAMILY_ERR_IO;
}

typedef struct {
    sd_checkpoint *ck;
    const sd_family *f;
    const sd_family_output_options *w;
    int failed;
    char err[512];
    double *buf;
    size_t cap;
} hooks;

static int stop_hook(void *ctx)
{
    hooks *h = ctx;
    return h->failed || (h->w->should_stop && h->w->should_stop(h->w->stop_ctx));
}

static double *room(hooks *h, size_t n)
{
    if (n > h->cap) {
        double *q = realloc(h->buf, n * sizeof *q);
        if (!q) return NULL;
        h->buf = q;
        h->cap = n;
    }
    return h->buf;
}

/* The result's reals of a row or point: tle, tle_error, extremes,
 * guard_min, extras. */
static size_t pack_result(const sd_family_steady_result *q, size_t nextra, double *d)
{
    d[0] = q->tle, d[1] = q->tle_error, d[2] = q->coord_min, d[3] = q->coord_max, d[4] = q->guard_min;
    memcpy(d + 5, q->extra, nextra * sizeof *d);
    return 5 + nextra;
}

static void unpack_result(const double *d, size_t nextra, sd_family_steady_result *q)
{
    q->tle = d[0], q->tle_error = d[1], q->coord_min = d[2], q->coord_max = d[3], q->guard_min = d[4];
    memcpy(q->extra, d + 5, nextra * sizeof *d);
}

/* The checkpoint identity of a run: the command's head line, its base
 * parameters and start (variants >= 0: their number), then put_run. NULL
 * when memory runs out. */
static char *identity_text(const char *head, const double *base, const double *y0, long variants,
                           const sd_family *f, const sd_family_run_options *run, const sd_family_output_options *w)
{
    char *id = NULL;
    size_t n;
    FILE *t = open_memstream(&id, &n);
    if (!t) return NULL;
    fprintf(t, "%s\n", head);
    put_vector(t, "base", base, f->nparams);
    put_vector(t, "y0", y0, f->dim);
    if (variants >= 0) fprintf(t, "variants: %ld\n", variants);
    put_run(t, f, run, w);
    if (!fclose(t)) return id;
    free(id);
    return NULL;
}

/* rc of a finished sweep_run / map_run through the hooks, with err for a
 * failed checkpoint write or a stop (what: "values" or "points"). */
static int run_outcome(const hooks *h, int rc, const char *what, const char *dir, char *err, size_t errlen)
{
    if (h->failed) {
        snprintf(err, errlen, "%s", h->err);
        return SD_FAMILY_ERR_IO;
    }
    if (rc == SD_FAMILY_STOPPED)
        snprintf(err, errlen, "stopped: the finished %s are in %s/%s (resume to complete the run)", what, dir,
                 SD_CHECKPOINT_NAME);
    return rc;
}

/* Closes the checkpoint; once the files are committed (rc OK or FAULT) it
 * goes, else it stays for a resume. */
static int finish(hooks *h, const sd_family_output_options *w, int rc, char *err, size_t errlen)
{
    char cerr[256];
    if (h->ck && sd_checkpoint_close(h->ck, cerr, sizeof cerr) && !rc) rc = SD_FAMILY_ERR_IO, snprintf(err, errlen, "%s", cerr);
    if ((rc == SD_FAMILY_OK || rc == SD_FAMILY_ERR_FAULT) && sd_checkpoint_remove(w->dir, cerr, sizeof cerr))
        rc = SD_FAMILY_ERR_IO, snprintf(err, errlen, "%s", cerr);
    free(h->buf);
    return rc;
}

/* A finished run's HDF5 copy goes first, so an earlier run's file never
 * stands beside this run's CSV files (when no_h5 is set, or the new copy
 * cannot be written). */
static int remove_stale(const sd_family_output_options *w, const char *name, char *err, size_t errlen)
{
    char path[4200];
    size_t l = strlen(w->dir);
    snprintf(path, sizeof path, "%s%s%s", w->dir, l && w->dir[l - 1] == '/' ? "" : "/", name);
    if (remove(path) == 0 || errno == ENOENT) return 0;
    snprintf(err, errlen, "%s: cannot remove the previous run's file: %s", path, strerror(errno));
    return SD_FAMILY_ERR_IO;
}

/* ----- sweeps ------------------------------------------------------------------- */

static int put_row(void *ctx, size_t unit, size_t k, const sd_family_row *row, const double *poincare,
                   const double *end)
{
    hooks *h = ctx;
    size_t dim = h->f->dim, n = row->poincare_count;
    long ints[7] = {(long)unit, (long)k, row->direction, (long)row->family, row->r.period, (long)row->r.motion,
                    (long)n};
    double *d = room(h, 6 + SD_FAMILY_MAX_EXTRA + dim * (n + 1));
    if (!d) return h->failed = 1, snprintf(h->err, sizeof h->err, "out of memory"), 1;
    d[0] = row->value;
    size_t m = 1 + pack_result(&row->r, h->f->nextra, d + 1);
    memcpy(d + m, end, dim * sizeof *d);
    memcpy(d + m + dim, poincare, n * dim * sizeof *d);
    if (sd_checkpoint_append(h->ck, ints, 7, d, m + dim * (n + 1), h->err, sizeof h->err)) return h->failed = 1, 1;
    return 0;
}

typedef struct {
    long unit, k;
    size_t rec;
} rec_key;

static int by_unit(const void *a, const void *b)
{
    const rec_key *p = a, *q = b;
    if (p->unit != q->unit) return p->unit < q->unit ? -1 : 1;
    return p->k < q->k ? -1 : p->k > q->k;
}

/* The checkpoint's rows as a resume result, ordered by unit and position. */
static int load_rows(const sd_checkpoint *ck, const sd_family *f, sd_family_sweep_result **out)
{
    size_t n = sd_checkpoint_nrecords(ck), dim = f->dim, npts = 0;
    *out = NULL;
    if (!n) return 0;
    rec_key *key = malloc(n * sizeof *key);
    sd_family_sweep_result *r = calloc(1, sizeof *r);
    if (!key || !r) return free(key), free(r), SD_FAMILY_ERR_NOMEM;
    for (size_t i = 0; i < n; ++i) {
        const long *iv;
        const double *dv;
        size_t ni, nd;
        sd_checkpoint_record(ck, i, &iv, &ni, &dv, &nd);
        key[i] = (rec_key){ni == 7 ? iv[0] : -1, ni == 7 ? iv[1] : -1, i};
        if (ni == 7 && iv[6] >= 0) npts += (size_t)iv[6];
    }
    qsort(key, n, sizeof *key, by_unit);
    r->dim = dim;
    r->rows = calloc(n, sizeof *r->rows);
    r->end = malloc(n * dim * sizeof *r->end);
    r->poincare = malloc((npts ? npts : 1) * dim * sizeof *r->poincare);
    if (!r->rows || !r->end || !r->poincare) return free(key), sd_family_sweep_result_free(r), SD_FAMILY_ERR_NOMEM;
    size_t m0 = 6 + f->nextra;
    for (size_t j = 0; j < n; ++j) {
        const long *iv;
        const double *dv;
        size_t ni, nd;
        sd_checkpoint_record(ck, key[j].rec, &iv, &ni, &dv, &nd);
        if (ni != 7 || iv[6] < 0 || nd != m0 + dim * (size_t)(iv[6] + 1)) continue; /* not a row of this run */
        sd_family_row *w = &r->rows[r->nrows];
        *w = (sd_family_row){.value = dv[0], .direction = (int)iv[2], .family = (size_t)iv[3],
                             .r = {.period = (int)iv[4], .motion = (sd_motion)iv[5], .npoincare = iv[6]},
                             .poincare_first = r->npoincare, .poincare_count = (size_t)iv[6]};
        unpack_result(dv + 1, f->nextra, &w->r);
        memcpy(r->end + r->nrows * dim, dv + m0, dim * sizeof(double));
        memcpy(r->poincare + r->npoincare * dim, dv + m0 + dim, w->poincare_count * dim * sizeof(double));
        r->npoincare += w->poincare_count;
        r->nrows++;
    }
    free(key);
    *out = r;
    return 0;
}

static void sweep_args(const sd_family *f, const sd_family_sweep_options *o, char *a, size_t n)
{
    char name[64], fb[40], tb[40];
    int k = snprintf(a, n, "--param %s --from %s --to %s --points %ld --direction %s", sd_family_output_param_name(f, o->param.index, name, sizeof name),
                     sd_sweep_format(o->param.from, fb, sizeof fb), sd_sweep_format(o->param.to, tb, sizeof tb),
                     o->param.points, o->directions == 3 ? "both" : o->directions == SD_FAMILY_DOWN ? "down" : "up");
    if (k > 0 && (size_t)k < n && o->run.tle) k += snprintf(a + k, n - (size_t)k, " --tle");
    if (k > 0 && (size_t)k < n && o->chunks > 1)
        snprintf(a + k, n - (size_t)k, " --chunks %ld --overlap %ld", o->chunks, o->overlap);
}

static int write_sweep(const sd_family *f, const sd_family_sweep_options *o, const sd_family_output_options *w,
                       const sd_family_sweep_result *r, const char *args, const char *identity, char *err,
                       size_t errlen)
{
    const char *cmd = w->command ? w->command : "family";
    char line[800], sb[64];
    size_t dim = f->dim;
    for (int file = 0; file < 2; ++file) {
        sd_outfile *of = sd_outfile_open(w->dir, file ? "bifurcation.csv" : "sweep.csv", err, errlen);
        if (!of) return SD_FAMILY_ERR_IO;
        FILE *s = sd_outfile_stream(of);
        snprintf(line, sizeof line, "%s %s: %s", cmd, file ? "bifurcation" : "rows", args);
        sd_write_provenance(s, line, identity);
        fprintf(s, "value,direction,impact,variant,");
        if (file) {
            for (size_t i = 0; i < dim; ++i) fprintf(s, "%s%s", i ? "," : "", sd_family_output_state_name(f, w, i, sb, sizeof sb));
        } else {
            put_stat_header(s, f, &o->run, w);
        }
        fprintf(s, "\n");
        for (size_t j = 0; j < r->nrows; ++j) {
            const sd_family_row *q = &r->rows[j];
            char vb[40], head[120];
            snprintf(head, sizeof head, "%s,%s,none,%zu,", sd_sweep_format(q->value, vb, sizeof vb),
                     q->direction == SD_FAMILY_DOWN ? "down" : "up", q->family);
            if (!file) {
                fputs(head, s);
                put_stats(s, f, &q->r);
                fputc('\n', s);
                continue;
            }
            for (size_t p = 0; p < q->poincare_count; ++p) {
                fputs(head, s);
                const double *y = r->poincare + (q->poincare_first + p) * dim;
                for (size_t i = 0; i < dim; ++i) fprintf(s, "%s%.15g", i ? "," : "", y[i]);
                fputc('\n', s);
            }
        }
        if (r->status) fprintf(s, "# INCOMPLETE: %s\n", r->fault);
        if (sd_outfile_commit(of, err, errlen)) return SD_FAMILY_ERR_IO;
    }
    return 0;
}

int sd_family_sweep_files(const sd_family *f, const sd_family_sweep_options *o, const sd_family_output_options *w,
                          sd_family_sweep_result **out, char *err, size_t errlen)
{
    *out = NULL;
    int rc = sd_family_sweep_check(f, o, err, errlen);
    if (rc) return rc;
    char args[400], head[420];
    sweep_args(f, o, args, sizeof args);
    snprintf(head, sizeof head, "sweep: %s", args);
    char *id = identity_text(head, o->base, o->y0, (long)o->nvariants, f, &o->run, w);
    if (!id) return snprintf(err, errlen, "out of memory"), SD_FAMILY_ERR_NOMEM;
    hooks h = {.f = f, .w = w};
    sd_family_sweep_result *resume = NULL;
    if ((rc = open_checkpoint(w, "family-sweep", id, &h.ck, err, errlen)) == 0 &&
        (rc = load_rows(h.ck, f, &resume)) != 0)
        snprintf(err, errlen, "out of memory");
    sd_family_sweep_result *r = NULL;
    if (!rc) {
        sd_family_sweep_options so = *o;
        so.resume = resume;
        so.on_value = put_row;
        so.should_stop = stop_hook;
        so.hook_ctx = &h;
        rc = run_outcome(&h, sd_family_sweep_run(f, &so, &r, err, errlen), "values", w->dir, err, errlen);
    }
    if (r && (rc == SD_FAMILY_OK || rc == SD_FAMILY_ERR_FAULT)) {
        char werr[512];
        int wrc = remove_stale(w, "sweep.h5", werr, sizeof werr);
        if (!wrc) wrc = write_sweep(f, o, w, r, args, id, werr, sizeof werr);
        if (!wrc && !w->no_h5 && sd_h5_write_family_sweep(f, o, w, r, args, id, werr, sizeof werr))
            wrc = SD_FAMILY_ERR_IO;
        if (wrc) rc = wrc, snprintf(err, errlen, "%s", werr);
    }
    rc = finish(&h, w, rc, err, errlen);
    sd_family_sweep_result_free(resume);
    free(id);
    if (rc == SD_FAMILY_OK || rc == SD_FAMILY_ERR_FAULT) *out = r;
    else sd_family_sweep_result_free(r);
    return rc;
}

/* ----- maps ---------------------------------------------------------------------- */

static int put_point(void *ctx, size_t index, const sd_family_map_point *p)
{
    hooks *h = ctx;
    long ints[3] = {(long)index, p->r.period, (long)p->r.motion};
    double d[7 + SD_FAMILY_MAX_EXTRA];
    d[0] = p->x_value, d[1] = p->y_value;
    size_t m = 2 + pack_result(&p->r, h->f->nextra, d + 2);
    if (sd_checkpoint_append(h->ck, ints, 3, d, m, h->err, sizeof h->err)) return h->failed = 1, 1;
    return 0;
}

int sd_family_map_files(const sd_family *f, const sd_family_map_options *o, const sd_family_output_options *w,
                        sd_family_map_result **out, char *err, size_t errlen)
{
    *out = NULL;
    int rc = sd_family_map_check(f, o, err, errlen);
    if (rc) return rc;
    char args[400], xn[64], yn[64], b[4][40], head[420];
    snprintf(args, sizeof args, "--x %s:%s:%s:%ld --y %s:%s:%s:%ld%s", sd_family_output_param_name(f, o->x.index, xn, sizeof xn),
             sd_sweep_format(o->x.from, b[0], 40), sd_sweep_format(o->x.to, b[1], 40), o->x.points,
             sd_family_output_param_name(f, o->y.index, yn, sizeof yn), sd_sweep_format(o->y.from, b[2], 40),
             sd_sweep_format(o->y.to, b[3], 40), o->y.points, o->run.tle ? " --tle" : "");
    snprintf(head, sizeof head, "map: %s", args);
    char *id = identity_text(head, o->base, o->y0, -1, f, &o->run, w);
    if (!id) return snprintf(err, errlen, "out of memory"), SD_FAMILY_ERR_NOMEM;
    size_t total = (size_t)o->x.points * (size_t)o->y.points;
    hooks h = {.f = f, .w = w};
    unsigned char *done = NULL;
    sd_family_map_point *pts = NULL;
    if ((rc = open_checkpoint(w, "family-map", id, &h.ck, err, errlen)) == 0) {
        done = calloc(total, 1);
        pts = calloc(total, sizeof *pts);
        if (!done || !pts) rc = SD_FAMILY_ERR_NOMEM, snprintf(err, errlen, "out of memory");
        for (size_t i = 0; !rc && i < sd_checkpoint_nrecords(h.ck); ++i) {
            const long *iv;
            const double *dv;
            size_t ni, nd;
            sd_checkpoint_record(h.ck, i, &iv, &ni, &dv, &nd);
            if (ni != 3 || nd != 7 + f->nextra || iv[0] < 0 || (size_t)iv[0] >= total) continue;
            sd_family_map_point *q = &pts[iv[0]];
            q->x_value = dv[0], q->y_value = dv[1];
            q->r.period = (int)iv[1];
            q->r.motion = (sd_motion)iv[2];
            unpack_result(dv + 2, f->nextra, &q->r);
            done[iv[0]] = 1;
        }
    }
    sd_family_map_result *r = NULL;
    if (!rc) {
        sd_family_map_options mo = *o;
        mo.resume_done = done;
        mo.resume_points = pts;
        mo.on_point = put_point;
        mo.should_stop = stop_hook;
        mo.hook_ctx = &h;
        rc = run_outcome(&h, sd_family_map_run(f, &mo, &r, err, errlen), "points", w->dir, err, errlen);
    }
    if (r && (rc == SD_FAMILY_OK || rc == SD_FAMILY_ERR_FAULT)) {
        char line[600];
        int src = remove_stale(w, "map.h5", err, errlen);
        sd_outfile *of = src ? NULL : sd_outfile_open(w->dir, "map.csv", err, errlen);
        if (!of) {
            rc = SD_FAMILY_ERR_IO;
        } else {
            FILE *s = sd_outfile_stream(of);
            snprintf(line, sizeof line, "%s map: %s", w->command ? w->command : "family", args);
            sd_write_provenance(s, line, id);
            fprintf(s, "x_value,y_value,");
            put_stat_header(s, f, &o->run, w);
            fprintf(s, "\n");
            for (size_t i = 0; i < r->npoints; ++i) {
                fprintf(s, "%s,%s,", sd_sweep_format(r->points[i].x_value, b[0], 40),
                        sd_sweep_format(r->points[i].y_value, b[1], 40));
                put_stats(s, f, &r->points[i].r);
                fputc('\n', s);
            }
            if (r->npoints < r->total) fprintf(s, "# INCOMPLETE: %s\n", r->fault);
            char werr[512];
            int wrc = sd_outfile_commit(of, werr, sizeof werr) ? SD_FAMILY_ERR_IO : 0;
            if (!wrc && !w->no_h5 && sd_h5_write_family_map(f, o, w, r, args, id, werr, sizeof werr))
                wrc = SD_FAMILY_ERR_IO;
            if (wrc) rc = wrc, snprintf(err, errlen, "%s", werr);
        }
    }
    rc = finish(&h, w, rc, err, errlen);
    free(done);
    free(pts);
    free(id);
    if (rc == SD_FAMILY_OK || rc == SD_FAMILY_ERR_FAULT) *out = r;
    else sd_family_map_result_free(r);
    return rc;
}
