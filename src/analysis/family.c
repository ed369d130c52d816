/* family.c — parametrised families of user systems (spurdyn/family.h):
 * option defaults and checks, and one steady-state run (Poincaré points,
 * extremes of a coordinate, grazing indicator, period, TLE, motion class)
 * that the sweep, the map and the basins are built from. */
#include "spurdyn/family.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "family_internal.h"
#include "spurdyn/lyapunov.h"

sd_family_run_options sd_family_run_options_default(void)
{
    return (sd_family_run_options){.solver = sd_solver_options_default(),
                                   .transient = 200, .periods = 200,
                                   .max_period = 64, .period_tol = 1e-6,
                                   .coord = 0, .guard = -1, .dense_checks = 4,
                                   .classify = sd_classify_options_default()};
}

const char *sd_family_param_name_(const sd_family *f, size_t i, char *buf, size_t n)
{
    if (f->param_names && f->param_names[i]) snprintf(buf, n, "%s", f->param_names[i]);
    else snprintf(buf, n, "p[%zu]", i);
    return buf;
}

int sd_family_check_basic_(const sd_family *f, const sd_family_run_options *o, char *err, size_t errlen)
{
    if (!f || !f->make) FAIL("family: no make function");
    if (f->dim < 1 || f->dim > SD_FAMILY_MAX_DIM)
        FAIL("family.dim = %zu (allowed: 1 .. %d)", f->dim, SD_FAMILY_MAX_DIM);
    if (f->nparams > SD_FAMILY_MAX_PARAMS)
        FAIL("family.nparams = %zu (allowed: 0 .. %d)", f->nparams, SD_FAMILY_MAX_PARAMS);
    if (o->transient < 0 || o->transient > 10000000L)
        FAIL("run.transient = %ld (allowed: integer in [0, 10000000])", o->transient);
    if (o->periods < 1 || o->periods > 10000000L)
        FAIL("run.periods = %ld (allowed: integer in [1, 10000000])", o->periods);
    if (o->max_period < 1 || o->max_period > 10000)
        FAIL("run.max_period = %d (allowed: integer in [1, 10000])", o->max_period);
    if (!(o->period_tol >= 0.0) || !isfinite(o->period_tol))
        FAIL("run.period_tol = %g (allowed: finite number >= 0)", o->period_tol);
    if (o->coord < 0 || (size_t)o->coord >= f->dim)
        FAIL("run.coord = %d (allowed: state coordinate in [0, %zu])", o->coord, f->dim - 1);
    if (o->guard < -1) FAIL("run.guard = %d (allowed: -1 for none, or a guard index >= 0)", o->guard);
    if (o->dense_checks < 0 || o->dense_checks > 1000)
        FAIL("run.dense_checks = %d (allowed: integer in [0, 1000])", o->dense_checks);
    if (o->tle < 0 || o->tle > 2) FAIL("run.tle = %d (allowed: 0 none, 1 every run, 2 runs without a period)", o->tle);
    if (o->tle_periods < 0 || o->tle_periods > 10000000L)
        FAIL("run.tle_periods = %ld (allowed: integer in [0, 10000000], 0: run.periods)", o->tle_periods);
    char why[256];
    if (sd_classify_check(&o->classify, f->dim, why, sizeof why)) FAIL("run.%s", why);
    if (f->nextra > SD_FAMILY_MAX_EXTRA) FAIL("family.nextra = %zu (allowed: 0 .. %d)", f->nextra, SD_FAMILY_MAX_EXTRA);
    return 0;
}

int sd_family_check_axis_(const sd_family_axis *a, long min_points, size_t limit, const char *what, char *err,
                          size_t errlen)
{
    if (a->index >= limit) FAIL("%s.index = %zu (allowed: 0 .. %zu)", what, a->index, limit - 1);
    if (!isfinite(a->from) || !isfinite(a->to)) FAIL("%s: from or to not finite", what);
    if (a->points < min_points || a->points > 1000000L)
        FAIL("%s.points = %ld (allowed: integer in [%ld, 1000000])", what, a->points, min_points);
    if (a->points == 1 && a->from != a->to) FAIL("%s: points = 1 with from != to (allowed: from == to)", what);
    if (a->points >= 2 && a->from == a->to)
        FAIL("%s: from == to with points = %ld (allowed: from != to for points >= 2)", what, a->points);
    return 0;
}

int sd_family_check_vector_(const double *v, size_t n, const char *what, char *err, size_t errlen)
{
    if (!v) FAIL("%s: NULL (allowed: %zu finite values)", what, n);
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(v[i])) FAIL("%s[%zu] not finite", what, i);
    return 0;
}

int sd_family_stop_(sd_family_hooks *h, int (*should_stop)(void *), void *hook_ctx, int hooked)
{
    if (!should_stop && !hooked) return 0;
    pthread_mutex_lock(&h->lock);
    if (!h->stop && should_stop && should_stop(hook_ctx)) h->stop = 1;
    int stop = h->stop;
    pthread_mutex_unlock(&h->lock);
    return stop;
}

void sd_family_progress_(void *ctx, double f)
{
    sd_family_progress *p = ctx;
    sd_map_partial(p->pool, p->worker, (p->done + f) / p->n);
}

int sd_family_end_(int stopped, int nomem, const char *fault, char *err, size_t errlen)
{
    if (stopped) return snprintf(err, errlen, "stopped by the caller"), SD_FAMILY_STOPPED;
    if (nomem) return snprintf(err, errlen, "out of memory"), SD_FAMILY_ERR_NOMEM;
    if (fault) return snprintf(err, errlen, "%s", fault), SD_FAMILY_ERR_FAULT;
    return SD_FAMILY_OK;
}

/* ----- instances ------------------------------------------------------------ */

int sd_family_instance_make_(const sd_family *f, const double *param, const double *y0,
                             const sd_family_run_options *o, sd_family_held *it, char *err, size_t errlen)
{
    memset(it, 0, sizeof *it);
    it->storage = calloc(1, f->storage_size ? f->storage_size : 1);
    if (!it->storage) return snprintf(err, errlen, "out of memory"), SD_ERR_NOMEM;
    char why[400] = "";
    int rc = f->make(f->ctx, param, y0, it->storage, &it->in, why, sizeof why);
    const sd_system *s = &it->in.sys;
    const char *bad = NULL;
    if (rc) bad = why[0] ? why : "make failed";
    else if (s->dim != f->dim) bad = "make: sys.dim differs from family.dim";
    else if (!s->rhs) bad = "make: sys.rhs is NULL";
    else if (s->nguards && !s->guards) bad = "make: sys.nguards > 0 without sys.guards";
    else if (!(it->in.period > 0.0) || !isfinite(it->in.period)) bad = "make: period not a finite number > 0";
    else if (o->guard >= 0 && (size_t)o->guard >= s->nguards) bad = "run.guard: not below the system's nguards";
    else if (o->tle && !it->in.tan.jacobian) bad = "run.tle: the system has no Jacobian (tan.jacobian NULL)";
    if (bad) {
        snprintf(err, errlen, "%s", bad);
        sd_family_instance_free_(f, it);
        return SD_ERR_BADARG;
    }
    return 0;
}

void sd_family_instance_free_(const sd_family *f, sd_family_held *it)
{
    if (!it->storage) return;
    if (f->release) f->release(f->ctx, it->storage);
    free(it->storage);
    it->storage = NULL;
}

int sd_family_probe_(const sd_family *f, const double *param, const double *y0, const sd_family_run_options *o,
                     char *err, size_t errlen)
{
    sd_family_held it;
    char why[450];
    if (sd_family_instance_make_(f, param, y0, o, &it, why, sizeof why)) {
        char pb[64], tail[200] = "";
        size_t used = 0;
        for (size_t i = 0; i < f->nparams && used + 40 < sizeof tail; ++i)
            used += (size_t)snprintf(tail + used, sizeof tail - used, "%s%s = %.10g", i ? ", " : "",
                                     sd_family_param_name_(f, i, pb, sizeof pb), param[i]);
        FAIL("%s: %s", tail, why);
    }
    sd_family_instance_free_(f, &it);
    return 0;
}

int sd_family_steady_check(const sd_family *f, const double *param, const double *y0,
                           const sd_family_run_options *o, char *err, size_t errlen)
{
    if (sd_family_check_basic_(f, o, err, errlen)) return SD_FAMILY_ERR_ARG;
    if (sd_family_check_vector_(param, f->nparams, "param", err, errlen) ||
        sd_family_check_vector_(y0, f->dim, "y0", err, errlen))
        return SD_FAMILY_ERR_ARG;
    if (err && errlen) err[0] = '\0';
    return sd_family_probe_(f, param, y0, o, err, errlen);
}

/* ----- one run ------------------------------------------------------------- */

typedef struct {
    const sd_system *sys;
    int coord, guard, checks;
    double *y, *g;
    int *dir;
    double cmin, cmax, gmin;
} track;

static void see(track *c, double t, const double *y)
{
    double x = y[c->coord];
    if (x < c->cmin) c->cmin = x;
    if (x > c->cmax) c->cmax = x;
    if (c->guard >= 0) {
        c->sys->guards(t, y, c->g, c->dir, c->sys->params);
        double a = fabs(c->g[c->guard]);
        if (a < c->gmin) c->gmin = a;
    }
}

static int on_step(void *ctx, const sd_solver *s, double t0, double t1)
{
    track *c = ctx;
    for (int j = 1; j <= c->checks + 1; ++j) {
        double t = j == c->checks + 1 ? t1 : t0 + (t1 - t0) * (double)j / (double)(c->checks + 1);
        sd_solver_dense(s, t, c->y);
        see(c, t, c->y);
    }
    return 0;
}

static int on_event(void *ctx, double t, int which, int kind, const double *yb, const double *ya)
{
    (void)which, (void)kind;
    see(ctx, t, yb);
    see(ctx, t, ya);
    return 0;
}

/* The engine's own integration: transient, then one advance per period
 * (the Poincaré points are the period ends), the extremes observed on
 * the way. */
static int integrate(const sd_family *f, const sd_family_held *it, const double *y0, const sd_family_run_options *o,
                     sd_family_trace *t, char *err, size_t errlen)
{
    const sd_system *sys = &it->in.sys;
    size_t dim = f->dim, ng = sys->nguards ? sys->nguards : 1;
    double T = it->in.period;
    double *work = malloc((dim + ng) * sizeof *work);
    int *dir = malloc(ng * sizeof *dir);
    sd_solver *s = sd_solver_alloc(sys, &o->solver);
    track tr = {sys, o->coord, o->guard, o->dense_checks, work, work ? work + dim : NULL, dir,
                INFINITY, -INFINITY, INFINITY};
    sd_observer obs = {on_step, on_event, &tr};
    int rc = work && dir && s ? SD_OK : SD_ERR_NOMEM;
    if (rc == SD_OK) rc = sd_solver_reset(s, 0.0, y0);
    if (rc == SD_OK) rc = sd_solver_advance(s, (double)o->transient * T, NULL);
    if (rc == SD_OK) see(&tr, sd_solver_time(s), sd_solver_state(s));
    for (long i = 1; rc == SD_OK && i <= o->periods; ++i) {
        rc = sd_solver_advance(s, (double)(o->transient + i) * T, &obs);
        if (rc == SD_OK) memcpy(t->poincare + (size_t)(i - 1) * dim, sd_solver_state(s), dim * sizeof(double)),
                         t->npoincare = i;
        if (t->progress) t->progress(t->progress_ctx, (double)i / (double)o->periods);
    }
    t->t_end = s ? sd_solver_time(s) : 0.0;
    if (s) memcpy(t->y_end, sd_solver_state(s), dim * sizeof(double));
    if (rc != SD_OK) snprintf(err, errlen, "%s at t = %.10g", sd_status_string(rc), t->t_end);
    t->coord_min = tr.cmin;
    t->coord_max = tr.cmax;
    t->guard_min = o->guard >= 0 ? tr.gmin : NAN;
    if (rc == SD_OK && f->summary) f->summary(f->ctx, it->storage, t, t->extra);
    sd_solver_free(s);
    free(work);
    free(dir);
    return rc;
}

int sd_family_run_(const sd_family *f, const double *param, const double *y0, const sd_family_run_options *o,
                   sd_family_trace *t, sd_family_steady_result *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    out->tle = out->tle_error = out->guard_min = NAN;
    out->coord_min = out->coord_max = NAN;
    t->npoincare = 0;
    t->period_tol = 0.0;
    sd_family_held it;
    int rc = sd_family_instance_make_(f, param, y0, o, &it, err, errlen);
    if (rc) return out->status = rc;
    double yend[SD_FAMILY_MAX_DIM]; /* the caller's trace points here only until the end */
    if (!t->y_end) t->y_end = yend;
    rc = f->run ? f->run(f->ctx, it.storage, &it.in, y0, o, t, err, errlen) : integrate(f, &it, y0, o, t, err, errlen);
    out->npoincare = t->npoincare;
    if (rc == SD_OK) {
        size_t dim = f->dim;
        long rec = t->npoincare;
        out->coord_min = t->coord_min;
        out->coord_max = t->coord_max;
        out->guard_min = t->guard_min;
        memcpy(out->extra, t->extra, sizeof out->extra);
        out->period = sd_detect_period_strided(t->poincare, rec, dim, o->max_period,
                                               t->period_tol > 0.0 ? t->period_tol : o->period_tol);
        if (o->tle == 1 || (o->tle == 2 && out->period == 0)) {
            if (f->tle) {
                rc = f->tle(f->ctx, it.storage, &it.in, t->y_end, o, &out->tle, &out->tle_error, err, errlen);
            } else {
                sd_lyap_options lo = sd_lyap_options_default();
                lo.transient_periods = 0;
                lo.periods = o->tle_periods ? o->tle_periods : o->periods;
                lo.nexp = 1;
                lo.solver = o->solver;
                sd_lyap_result lr;
                rc = sd_lyapunov_variational(&it.in.sys, &it.in.tan, t->t_end, t->y_end, it.in.period, &lo, &lr);
                if (rc == SD_OK && lr.n >= 1) {
                    out->tle = lr.exponent[0];
                    out->tle_error = lr.top_error;
                } else {
                    if (rc == SD_OK) rc = SD_ERR_BADARG;
                    snprintf(err, errlen, "TLE: %s", sd_status_string(rc));
                }
            }
        }
        if (rc == SD_OK) {
            sd_classify_result c;
            rc = sd_classify(out->period, out->tle, out->tle_error, t->poincare, (size_t)rec, dim, &o->classify, &c);
            if (rc) snprintf(err, errlen, "classify: %s", sd_status_string(rc));
            out->motion = c.motion;
        }
    }
    if (t->y_end == yend) t->y_end = NULL;
    sd_family_instance_free_(f, &it);
    return out->status = rc;
}

int sd_family_steady(const sd_family *f, const double *param, const double *y0, const sd_family_run_options *o,
                     double *poincare, double *y_end, sd_family_steady_result *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    int rc = sd_family_steady_check(f, param, y0, o, err, errlen);
    if (rc) return rc;
    if (!poincare) FAIL("poincare: NULL (allowed: room for (run.periods + 1) x dim doubles)");
    sd_family_trace t = {.poincare = poincare, .y_end = y_end};
    return sd_family_run_(f, param, y0, o, &t, out, err, errlen) ? SD_FAMILY_ERR_FAULT : SD_FAMILY_OK;
}
