/* orbit.c — one periodic orbit of a family (spurdyn/orbit.h): the map
 * P^n with its monodromy matrix and what the orbit does on the way
 * (extremes, event sequence, closest approach of the guards that do not
 * fire), the Floquet multipliers, and shooting at a fixed parameter. */
#include "spurdyn/orbit.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "family_internal.h"
#include "orbit_internal.h"
#include "spurdyn/lyapunov.h"

sd_orbit_options sd_orbit_options_default(void)
{
    sd_orbit_options o = {.period = 1, .solver = sd_solver_options_default(),
                          .newton_tol = 1e-10, .newton_max = 20, .fd_step = 1e-6,
                          .coord = 0, .dense_checks = 8};
    o.solver.rtol = o.solver.atol = 1e-12;
    return o;
}

static int make_instance(const sd_family *f, const double *param, const double *u, int need_jacobian,
                         sd_family_held *it, char *err, size_t errlen);

/* ----- what the orbit does between section points ------------------------ */

#define MAX_GUARDS 32

typedef struct {
    const sd_system *sys;       /* the instance's own system (its discrete state) */
    size_t dim, ng;
    int coord, checks;
    double *buf;                /* dense output of the extended state */
    double g[MAX_GUARDS], f[SD_ORBIT_MAX_DIM], yt[SD_ORBIT_MAX_DIM];
    int dir[MAX_GUARDS];
    double approach[MAX_GUARDS];/* max of dir g over samples while armed */
    double t_approach[MAX_GUARDS]; /* where */
    int fired[MAX_GUARDS];
    double cmin, cmax, min_speed;
    size_t events;
    unsigned long long code;
    double t_end;                /* the map's end: its events belong to the next period */
} trace;

static void trace_init(trace *tr, const sd_system *sys, const sd_orbit_options *o, double *buf, double t_end)
{
    *tr = (trace){.sys = sys, .dim = sys->dim, .ng = sys->nguards < MAX_GUARDS ? sys->nguards : MAX_GUARDS,
                  .coord = o->coord, .checks = o->dense_checks, .buf = buf,
                  .cmin = INFINITY, .cmax = -INFINITY, .min_speed = INFINITY,
                  .code = 1469598103934665603ULL, .t_end = t_end}; /* FNV-1a offset basis */
    for (size_t i = 0; i < MAX_GUARDS; ++i) tr->approach[i] = -INFINITY;
}

static void see_state(trace *tr, const double *y)
{
    double x = y[tr->coord];
    if (x < tr->cmin) tr->cmin = x;
    if (x > tr->cmax) tr->cmax = x;
}

/* Armed guard values dir g at y (the discrete state of the step). */
static void armed_values(trace *tr, double t, const double *y, double *a)
{
    if (tr->sys->nguards > MAX_GUARDS) return;
    tr->sys->guards(t, y, tr->g, tr->dir, tr->sys->params);
    for (size_t i = 0; i < tr->ng; ++i) a[i] = tr->dir[i] ? tr->dir[i] * tr->g[i] : -INFINITY;
}

static double armed_at(trace *tr, const sd_solver *s, double t, size_t i)
{
    double a[MAX_GUARDS];
    sd_solver_dense(s, t, tr->buf);
    armed_values(tr, t, tr->buf, a);
    return a[i];
}

static int trace_step(void *ctx, const sd_solver *s, double t0, double t1)
{
    trace *tr = ctx;
    int m = tr->checks + 2;
    double a[MAX_GUARDS], best[MAX_GUARDS], tbest[MAX_GUARDS];
    for (size_t i = 0; i < tr->ng; ++i) best[i] = -INFINITY, tbest[i] = t0;
    for (int j = 0; j < m; ++j) {
        double t = j == m - 1 ? t1 : t0 + (t1 - t0) * (double)j / (double)(m - 1);
        sd_solver_dense(s, t, tr->buf);
        see_state(tr, tr->buf);
        if (!tr->ng) continue;
        armed_values(tr, t, tr->buf, a);
        for (size_t i = 0; i < tr->ng; ++i)
            if (a[i] > best[i]) best[i] = a[i], tbest[i] = t;
    }
    /* The closest approach of a guard inside this step, refined by golden
     * section on the dense output when it beats the orbit's so far (the
     * grazing test needs the extremum, not the nearest sample). */
    double h = (t1 - t0) / (double)(m - 1);
    for (size_t i = 0; i < tr->ng; ++i) {
        if (!(best[i] > tr->approach[i]) || !isfinite(best[i])) continue;
        double lo = fmax(t0, tbest[i] - h), hi = fmin(t1, tbest[i] + h);
        const double r = 0.6180339887498949;
        double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
        double f1 = armed_at(tr, s, x1, i), f2 = armed_at(tr, s, x2, i);
        for (int it = 0; it < 60 && hi - lo > 1e-15 * (1.0 + fabs(hi)); ++it) {
            if (f1 > f2) hi = x2, x2 = x1, f2 = f1, x1 = hi - r * (hi - lo), f1 = armed_at(tr, s, x1, i);
            else lo = x1, x1 = x2, f1 = f2, x2 = lo + r * (hi - lo), f2 = armed_at(tr, s, x2, i);
        }
        double v = best[i], tv = tbest[i];
        if (f1 > v) v = f1, tv = x1;
        if (f2 > v) v = f2, tv = x2;
        if (v > tr->approach[i]) tr->approach[i] = v, tr->t_approach[i] = tv;
    }
    return 0;
}

static int trace_event(void *ctx, double t, int which, int kind, const double *yb, const double *ya)
{
    trace *tr = ctx;
    see_state(tr, yb);
    see_state(tr, ya);
    /* A time event at the map's end (a switching point on the section)
     * starts the next period, which counts it at its start. */
    if (which < 0 && t >= tr->t_end) return 0;
    ++tr->events;
    unsigned long long c = tr->code;
    c = (c ^ (unsigned long long)(which + 2)) * 1099511628211ULL;
    c = (c ^ (unsigned long long)(kind + 1)) * 1099511628211ULL;
    tr->code = c;
    if (which >= 0 && (size_t)which < tr->ng) {
        tr->fired[which] = 1;
        /* Crossing speed grad(g) . f at the state before the event, by a
         * central difference of the guard along f (f of the discrete state
         * after the event: exact for guards on coordinates whose rate does
         * not switch, e.g. a position whose derivative is the velocity). */
        size_t n = tr->dim;
        if (tr->sys->rhs(t, yb, tr->f, tr->sys->params) == 0) {
            double fn = 0.0, gpm[2];
            for (size_t k = 0; k < n; ++k) fn = fmax(fn, fabs(tr->f[k]));
            double e = 1e-7 / (fn > 0 ? fn : 1.0);
            for (int side = 0; side < 2; ++side) {
                for (size_t k = 0; k < n; ++k) tr->yt[k] = yb[k] + (side ? -e : e) * tr->f[k];
                tr->sys->guards(t, tr->yt, tr->g, tr->dir, tr->sys->params);
                gpm[side] = tr->g[which];
            }
            double speed = fabs(gpm[0] - gpm[1]) / (2.0 * e);
            if (speed < tr->min_speed) tr->min_speed = speed;
        }
    }
    return 0;
}

/* Returns the time of the closest approach (NaN: none). */
static double trace_finish(const trace *tr, sd_orbit *orb)
{
    orb->coord_min = tr->cmin;
    orb->coord_max = tr->cmax;
    orb->nevents = tr->events;
    orb->event_code = tr->code;
    orb->min_crossing_speed = tr->min_speed;
    orb->approach = -INFINITY;
    orb->approach_guard = -1;
    double t = NAN;
    for (size_t i = 0; i < tr->ng; ++i)
        if (!tr->fired[i] && tr->approach[i] > orb->approach)
            orb->approach = tr->approach[i], orb->approach_guard = (int)i, t = tr->t_approach[i];
    return isfinite(orb->approach) ? t : NAN;
}

/* The closest approach of the guard orb->approach_guard near time t_a of
 * the orbit from u, from integrations landing on t_a - d, t_a, t_a + d and
 * the vertex of the parabola through the three values (twice, re-centred):
 * the dense output's interpolation error (~1e-7 for long steps) would
 * otherwise limit where grazing is located. */
static int exact_approach(const sd_family *f, const double *param, const double *u, const sd_orbit_options *o,
                          double t_a, double period, sd_orbit *orb)
{
    double d = 1e-3 * period, best = orb->approach;
    int rc = 0, i = orb->approach_guard;
    for (int pass = 0; pass < 2 && rc == 0; ++pass) {
        sd_family_held it;
        char why[450];
        if ((rc = make_instance(f, param, u, 0, &it, why, sizeof why))) break;
        const sd_system *sys = &it.in.sys;
        sd_solver *s = sd_solver_alloc(sys, &o->solver);
        double v[3];
        rc = s ? sd_solver_reset(s, 0.0, u) : SD_ERR_NOMEM;
        for (int k = 0; k < 3 && rc == SD_OK; ++k) {
            double t = t_a + (k - 1) * d, g[MAX_GUARDS];
            int dir[MAX_GUARDS];
            if (t > sd_solver_time(s)) rc = sd_solver_advance(s, t, NULL);
            if (rc == SD_OK) {
                sys->guards(t, sd_solver_state(s), g, dir, sys->params);
                v[k] = dir[i] ? dir[i] * g[i] : -INFINITY;
            }
        }
        sd_solver_free(s);
        sd_family_instance_free_(f, &it);
        double curv = v[0] - 2.0 * v[1] + v[2];
        if (rc != SD_OK || t_a - d < 0.0 || !(curv < 0.0) || !isfinite(v[0] + v[2])) break;
        double off = 0.5 * d * (v[0] - v[2]) / curv;
        if (fabs(off) > d) break;
        best = fmax(best, v[1] - (v[0] - v[2]) * (v[0] - v[2]) / (8.0 * curv));
        t_a += off;
        d *= 0.1;
    }
    orb->approach = best;
    return rc;
}

/* ----- the map --------------------------------------------------------------- */

static int make_instance(const sd_family *f, const double *param, const double *u, int need_jacobian,
                         sd_family_held *it, char *err, size_t errlen)
{
    sd_family_run_options ro = sd_family_run_options_default();
    char why[450] = "";
    int rc = sd_family_instance_make_(f, param, u, &ro, it, why, sizeof why);
    if (rc) return snprintf(err, errlen, "%s", why), rc;
    if (need_jacobian && !it->in.tan.jacobian) {
        sd_family_instance_free_(f, it);
        snprintf(err, errlen, "the system has no Jacobian (tan.jacobian NULL): no monodromy matrix");
        return SD_ERR_BADARG;
    }
    return 0;
}

int sd_orbit_map(const sd_family *f, const double *param, const double *u, const sd_orbit_options *o, double *Pu,
                 double *M, sd_orbit *orb, char *err, size_t errlen)
{
    return sd_orbit_map_(f, param, u, o, Pu, M, orb, 1, err, errlen);
}

int sd_orbit_map_(const sd_family *f, const double *param, const double *u, const sd_orbit_options *o, double *Pu,
                  double *M, sd_orbit *orb, int exact, char *err, size_t errlen)
{
    size_t n = f->dim;
    if (n > SD_ORBIT_MAX_DIM || o->period < 1) {
        snprintf(err, errlen, "orbit: dim %zu (allowed 1 .. %d), period %d (allowed >= 1)", n, SD_ORBIT_MAX_DIM,
                 o->period);
        return SD_ERR_BADARG;
    }
    sd_family_held it;
    int rc = make_instance(f, param, u, M != NULL, &it, err, errlen);
    if (rc) return rc;
    const sd_system *sys = &it.in.sys;
    double t1 = (double)o->period * it.in.period, y1[SD_ORBIT_MAX_DIM];
    double *buf = malloc(n * (1 + n) * sizeof *buf);
    trace tr;
    trace_init(&tr, sys, o, buf, t1);
    sd_observer obs = {trace_step, trace_event, &tr};
    if (!buf) rc = SD_ERR_NOMEM;
    else if (M) {
        rc = sd_linearised_flow_observed(sys, &it.in.tan, &o->solver, 0.0, u, t1, y1, M, orb ? &obs : NULL);
    } else {
        sd_solver *s = sd_solver_alloc(sys, &o->solver);
        rc = s ? sd_solver_reset(s, 0.0, u) : SD_ERR_NOMEM;
        if (rc == SD_OK) rc = sd_solver_advance(s, t1, orb ? &obs : NULL);
        if (rc == SD_OK) memcpy(y1, sd_solver_state(s), n * sizeof(double));
        sd_solver_free(s);
    }
    if (rc == SD_OK) {
        if (Pu) memcpy(Pu, y1, n * sizeof(double));
        if (orb) {
            see_state(&tr, u);
            double t_a = trace_finish(&tr, orb);
            if (exact && isfinite(t_a)) rc = exact_approach(f, param, u, o, t_a, it.in.period, orb);
        }
    } else {
        snprintf(err, errlen, "%s integrating the period-%d map", sd_status_string(rc), o->period);
    }
    free(buf);
    sd_family_instance_free_(f, &it);
    return rc;
}

/* ----- multipliers ------------------------------------------------------------ */

static int by_modulus(const void *a, const void *b)
{
    const double *x = a, *y = b;
    double mx = hypot(x[0], x[1]), my = hypot(y[0], y[1]);
    if (mx != my) return (mx < my) - (mx > my);
    if (x[0] != y[0]) return (x[0] < y[0]) - (x[0] > y[0]);
    return (x[1] < y[1]) - (x[1] > y[1]);
}

int sd_orbit_multipliers(const double *M, size_t dim, sd_orbit *orb)
{
    if (dim < 1 || dim > SD_ORBIT_MAX_DIM) return SD_ERR_BADARG;
    double mu[2 * SD_ORBIT_MAX_DIM];
    if (dim == 1) {
        mu[0] = M[0], mu[1] = 0.0;
    } else if (dim == 2) {
        /* Closed form: the trace and determinant give both roots. */
        double tr = M[0] + M[3], det = M[0] * M[3] - M[1] * M[2], disc = 0.25 * tr * tr - det;
        if (disc >= 0) {
            double r = sqrt(disc), a = 0.5 * tr + (tr >= 0 ? r : -r);
            mu[0] = a, mu[1] = 0.0;
            mu[2] = a != 0.0 ? det / a : 0.5 * tr - (tr >= 0 ? r : -r), mu[3] = 0.0;
        } else {
            mu[0] = 0.5 * tr, mu[1] = sqrt(-disc), mu[2] = 0.5 * tr, mu[3] = -sqrt(-disc);
        }
    } else {
        double a[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM];
        memcpy(a, M, dim * dim * sizeof(double));
        gsl_matrix_view A = gsl_matrix_view_array(a, dim, dim);
        gsl_vector_complex *ev = gsl_vector_complex_alloc(dim);
        gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc(dim);
        int rc = ev && w ? gsl_eigen_nonsymm(&A.matrix, ev, w) : GSL_ENOMEM;
        for (size_t i = 0; rc == 0 && i < dim; ++i) {
            gsl_complex z = gsl_vector_complex_get(ev, i);
            mu[2 * i] = GSL_REAL(z), mu[2 * i + 1] = GSL_IMAG(z);
        }
        gsl_eigen_nonsymm_free(w);
        gsl_vector_complex_free(ev);
        if (rc) return SD_ERR_BADARG;
    }
    qsort(mu, dim, 2 * sizeof(double), by_modulus);
    orb->mu_max_abs = 0.0;
    for (size_t i = 0; i < dim; ++i) {
        orb->mu_re[i] = mu[2 * i], orb->mu_im[i] = mu[2 * i + 1];
        orb->mu_max_abs = fmax(orb->mu_max_abs, hypot(mu[2 * i], mu[2 * i + 1]));
    }
    orb->stable = orb->mu_max_abs < 1.0;
    return SD_OK;
}

/* ----- small dense linear algebra ----------------------------------------------- */

int sd_orbit_solve_(double *A, double *b, size_t n)
{
    gsl_matrix_view Av = gsl_matrix_view_array(A, n, n);
    gsl_vector_view bv = gsl_vector_view_array(b, n);
    gsl_permutation *perm = gsl_permutation_alloc(n);
    gsl_vector *x = gsl_vector_alloc(n);
    int sign = 0, rc = perm && x ? 0 : SD_ERR_NOMEM;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    if (!rc && (gsl_linalg_LU_decomp(&Av.matrix, perm, &sign) || gsl_linalg_LU_solve(&Av.matrix, perm, &bv.vector, x)))
        rc = SD_ERR_BADARG;
    gsl_set_error_handler(old);
    for (size_t i = 0; !rc && i < n; ++i) {
        b[i] = gsl_vector_get(x, i);
        if (!isfinite(b[i])) rc = SD_ERR_BADARG;
    }
    gsl_vector_free(x);
    gsl_permutation_free(perm);
    return rc;
}

double sd_orbit_det_(const double *A, size_t n)
{
    double a[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM];
    memcpy(a, A, n * n * sizeof(double));
    gsl_matrix_view m = gsl_matrix_view_array(a, n, n);
    gsl_permutation *perm = gsl_permutation_alloc(n);
    int sign = 0;
    double d = NAN;
    gsl_error_handler_t *old = gsl_set_error_handler_off();
    if (perm && !gsl_linalg_LU_decomp(&m.matrix, perm, &sign)) d = gsl_linalg_LU_det(&m.matrix, sign);
    gsl_set_error_handler(old);
    gsl_permutation_free(perm);
    return d;
}

double sd_orbit_det_shift_(const double *M, size_t n, double s)
{
    double a[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM];
    for (size_t i = 0; i < n * n; ++i) a[i] = M[i] + (i % (n + 1) == 0 ? s : 0.0);
    return sd_orbit_det_(a, n);
}

double sd_orbit_inf_norm_(const double *v, size_t n)
{
    double m = 0.0;
    for (size_t i = 0; i < n; ++i) m = fmax(m, fabs(v[i]));
    return m;
}

#define BMAX (SD_ORBIT_MAX_DIM + 3)

int sd_orbit_bordered_solve_(const double *J, const double *row, const double *G, double s, size_t N,
                             double *b)
{
    double A[BMAX * BMAX];
    memcpy(A, J, (N - 1) * N * sizeof(double));
    memcpy(A + (N - 1) * N, row, N * sizeof(double));
    for (size_t i = 0; i + 1 < N; ++i) b[i] = -G[i];
    b[N - 1] = -s;
    return sd_orbit_solve_(A, b, N);
}

int sd_orbit_tangent_(const double *J, const double *tprev, size_t N, double *t)
{
    double A[BMAX * BMAX], dot = 0.0, norm = 0.0;
    memcpy(A, J, (N - 1) * N * sizeof(double));
    for (size_t j = 0; j < N; ++j) A[(N - 1) * N + j] = tprev[j], t[j] = 0.0;
    t[N - 1] = 1.0;
    if (sd_orbit_solve_(A, t, N)) return SD_ERR_BADARG;
    for (size_t j = 0; j < N; ++j) norm += t[j] * t[j], dot += t[j] * tprev[j];
    norm = sqrt(norm) * (dot < 0 ? -1.0 : 1.0);
    for (size_t j = 0; j < N; ++j) t[j] /= norm;
    return 0;
}

double sd_orbit_critical_distance_(int type, double re, double im)
{
    if (type == SD_BIF_FOLD) return hypot(re - 1.0, im);
    if (type == SD_BIF_PERIOD_DOUBLING) return hypot(re + 1.0, im);
    return im != 0.0 ? fabs(hypot(re, im) - 1.0) : INFINITY;
}

void *sd_orbit_grow_(void *v, size_t *cap, size_t n, size_t size, size_t first)
{
    if (n < *cap) return v;
    size_t nc = *cap ? 2 * *cap : first;
    void *nv = realloc(v, nc * size);
    if (nv) *cap = nc;
    return nv;
}

void sd_orbit_set_point_(sd_orbit *orb, double p, int period, size_t n, const double *u, const double *Pu)
{
    double r[SD_ORBIT_MAX_DIM];
    for (size_t i = 0; i < n; ++i) r[i] = Pu[i] - u[i];
    orb->p = p;
    orb->period = period;
    orb->dim = n;
    memcpy(orb->u, u, n * sizeof(double));
    orb->residual = sd_orbit_inf_norm_(r, n);
}

/* ----- shooting -------------------------------------------------------------- */

int sd_orbit_check_(const sd_family *f, const sd_orbit_options *o, char *err, size_t errlen)
{
    if (!f || !f->make) FAIL("family: no make function");
    if (f->dim < 1 || f->dim > SD_ORBIT_MAX_DIM)
        FAIL("family.dim = %zu (allowed for orbits: 1 .. %d)", f->dim, SD_ORBIT_MAX_DIM);
    if (o->period < 1 || o->period > 100000)
        FAIL("orbit.period = %d (allowed: integer in [1, 100000])", o->period);
    if (!(o->newton_tol > 0) || !(o->newton_tol < 1e-2))
        FAIL("orbit.newton_tol = %g (allowed: (0, 0.01))", o->newton_tol);
    if (o->newton_max < 1 || o->newton_max > 1000)
        FAIL("orbit.newton_max = %d (allowed: integer in [1, 1000])", o->newton_max);
    if (!(o->fd_step > 0) || !(o->fd_step < 1e-1)) FAIL("orbit.fd_step = %g (allowed: (0, 0.1))", o->fd_step);
    if (o->coord < 0 || (size_t)o->coord >= f->dim)
        FAIL("orbit.coord = %d (allowed: 0 .. %zu)", o->coord, f->dim - 1);
    if (o->dense_checks < 0 || o->dense_checks > 1000)
        FAIL("orbit.dense_checks = %d (allowed: integer in [0, 1000])", o->dense_checks);
    return 0;
}

int sd_orbit_shoot(const sd_family *f, const double *param, size_t ip, const double *u0, const sd_orbit_options *o,
                   sd_orbit *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    if (sd_orbit_check_(f, o, err, errlen)) return SD_ERR_BADARG;
    if (ip >= f->nparams) return snprintf(err, errlen, "param index %zu (allowed: < %zu)", ip, f->nparams), SD_ERR_BADARG;
    size_t n = f->dim;
    double u[SD_ORBIT_MAX_DIM], Pu[SD_ORBIT_MAX_DIM], M[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM];
    double A[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM], r[SD_ORBIT_MAX_DIM];
    memcpy(u, u0, n * sizeof(double));
    for (int it = 1; it <= o->newton_max; ++it) {
        int rc = sd_orbit_map(f, param, u, o, Pu, M, NULL, err, errlen);
        if (rc) return rc;
        for (size_t i = 0; i < n; ++i) {
            r[i] = -(Pu[i] - u[i]);
            for (size_t j = 0; j < n; ++j) A[i * n + j] = M[i * n + j] - (i == j);
        }
        double res = sd_orbit_inf_norm_(r, n);
        if ((rc = sd_orbit_solve_(A, r, n))) {
            snprintf(err, errlen, "shooting: DP^n - I singular at iteration %d (a multiplier at +1)", it);
            return SD_ERR_BADARG;
        }
        for (size_t i = 0; i < n; ++i) u[i] += r[i];
        double step = sd_orbit_inf_norm_(r, n), scale = 1.0 + sd_orbit_inf_norm_(u, n);
        if (res <= o->newton_tol * scale && step <= o->newton_tol * scale) {
            out->iterations = it;
            break;
        }
        if (it == o->newton_max) {
            snprintf(err, errlen, "shooting: no convergence in %d Newton iterations (|G| = %.3g)", it, res);
            return SD_ERR_BADARG;
        }
    }
    return sd_orbit_complete_(f, param, ip, u, o, out, err, errlen);
}

int sd_orbit_complete_(const sd_family *f, const double *param, size_t ip, const double *u, const sd_orbit_options *o,
                       sd_orbit *out, char *err, size_t errlen)
{
    size_t n = f->dim;
    int iterations = out->iterations;
    memset(out, 0, sizeof *out);
    out->iterations = iterations;
    double Pu[SD_ORBIT_MAX_DIM];
    int rc = sd_orbit_map(f, param, u, o, Pu, out->M, out, err, errlen);
    if (rc) return rc;
    sd_orbit_set_point_(out, param[ip], o->period, n, u, Pu);
    return sd_orbit_multipliers(out->M, n, out);
}

/* Chord shooting: the iteration matrix M0 - I of a nearby orbit is kept,
 * so every iteration costs one integration of the map alone (no tangent
 * equations). Linear convergence at the rate of |(M0 - I)^-1 (M - M0)|;
 * when an iteration does not halve the residual (M0 too far from the
 * orbit's M), or M0 is NULL, the rest is full Newton (sd_orbit_shoot). */
int sd_orbit_shoot_chord_(const sd_family *f, const double *param, size_t ip, const double *u0, const double *M0,
                          const sd_orbit_options *o, int level, sd_orbit *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    if (sd_orbit_check_(f, o, err, errlen)) return SD_ERR_BADARG;
    size_t n = f->dim;
    double u[SD_ORBIT_MAX_DIM], Pu[SD_ORBIT_MAX_DIM], A0[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM];
    double A[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM], r[SD_ORBIT_MAX_DIM], prev = INFINITY;
    memcpy(u, u0, n * sizeof(double));
    int it = 0, converged = 0;
    if (M0) {
        for (size_t i = 0; i < n * n; ++i) A0[i] = M0[i] - ((i % (n + 1)) == 0);
        for (it = 1; it <= o->newton_max; ++it) {
            /* level 1 traces every iterate: the last one's events are the
             * orbit's (the final correction is below newton_tol). */
            int rc = sd_orbit_map_(f, param, u, o, Pu, NULL, level == 1 ? out : NULL, 0, err, errlen);
            if (rc) return rc;
            for (size_t i = 0; i < n; ++i) r[i] = -(Pu[i] - u[i]);
            double res = sd_orbit_inf_norm_(r, n);
            if (level == 1) out->residual = res;
            if (!(res < 0.5 * prev)) break;
            prev = res;
            memcpy(A, A0, n * n * sizeof(double));
            if (sd_orbit_solve_(A, r, n)) break;
            for (size_t i = 0; i < n; ++i) u[i] += r[i];
            double step = sd_orbit_inf_norm_(r, n), scale = 1.0 + sd_orbit_inf_norm_(u, n);
            if (res <= o->newton_tol * scale && step <= o->newton_tol * scale) {
                converged = 1;
                break;
            }
        }
    }
    if (!converged) {
        int rc = sd_orbit_shoot(f, param, ip, u, o, out, err, errlen);
        if (rc || level == 2) return rc;
        out->iterations += it;
        return 0;
    }
    out->iterations = it;
    if (level == 2) return sd_orbit_complete_(f, param, ip, u, o, out, err, errlen);
    /* level 1: the orbit's events and guard approach (traced above), no
     * monodromy. */
    out->p = param[ip];
    out->period = o->period;
    out->dim = n;
    memcpy(out->u, u, n * sizeof(double));
    memcpy(out->M, M0, n * n * sizeof(double));
    return 0;
}
