/* solver.c — the event-accurate driver for piecewise-smooth systems.
 *
 * One loop serves the four methods. A step never crosses a scheduled time
 * event (dopri5, dop853 and rk4 shorten or align their steps to land on
 * it). After each accepted step the armed guards are checked at the step
 * ends and at a few interior points of the dense output; the earliest
 * crossing is located on the dense output to rounding level, the step is
 * redone exactly up to it (dop853 reads the state there off its 7th-order
 * dense output instead), and the system's handler applies the reset.
 * rk4-paper instead takes plain fixed steps and lets the system re-classify
 * its state at step ends, the way a hand-written fixed-step program does.
 *
 * dop853's 7th-order dense output costs 3 evaluations beyond the step. The
 * guard checks first run on the step's free cubic Hermite interpolant; only
 * a step where that shows a crossing, or whose interior an observer reads,
 * pays for the full dense output, and the crossing is then found again and
 * located on it.
 */
#include "spurdyn/solver.h"

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "stepper.h"

struct sd_solver {
    sd_system sys;
    sd_solver_options opt;
    size_t n;
    double t;
    double *y;
    double *f0;          /* f(t, y); valid when f0_valid */
    int f0_valid;
    double h;            /* adaptive methods: step to try next (0: choose) */
    double h_last;       /* the last accepted step of the adaptive control */
    int dense_status;    /* a failed rhs while sd_solver_dense built dop853's dense output */
    sd_linear_fn linear; /* the system's linear-field declaration (may be NULL) */
    int naffine;         /* its affine guards for the current discrete state; -1: not asked yet */
    double gc[SD_LINEAR_MAX_GUARDS][2], ge[SD_LINEAR_MAX_GUARDS];
    sd_stepper st;       /* stage storage and dense output of the last step */
    double *ynew, *ytry, *yev, *ybefore; /* y, these, f0 and g0, g1, gq share y's allocation */
    double *g0, *g1, *gq;
    int *dir;
    double *ring;        /* times of the last max_events events */
    size_t ring_pos, ring_count;
    sd_solver_stats stats;
};

sd_solver_options sd_solver_options_default(void)
{
    return (sd_solver_options){.method = SD_METHOD_DOPRI5, .rtol = 1e-10, .atol = 1e-10, .crossing_checks = 4};
}

int sd_method_is_adaptive(sd_method m)
{
    return m == SD_METHOD_DOPRI5 || m == SD_METHOD_DOP853 || m == SD_METHOD_AUTO;
}

sd_method sd_method_resolve(sd_method m, double rtol)
{
    if (m != SD_METHOD_AUTO) return m;
    return rtol < SD_METHOD_AUTO_CROSSOVER ? SD_METHOD_DOP853 : SD_METHOD_DOPRI5;
}

void sd_solver_free(sd_solver *s)
{
    if (!s) return;
    sd_stepper_free(&s->st);
    free(s->y);
    free(s->dir);
    free(s->ring);
    free(s);
}

sd_solver *sd_solver_alloc(const sd_system *sys, const sd_solver_options *opt)
{
    if (!sys || !sys->rhs || sys->dim == 0 || !opt) return NULL;
    if (opt->method < SD_METHOD_DOPRI5 || opt->method > SD_METHOD_AUTO) return NULL;
    int adaptive = sd_method_is_adaptive(opt->method);
    if (!adaptive && !(opt->h_fixed > 0.0)) return NULL;
    if (adaptive && !(opt->rtol > 0.0 && opt->atol > 0.0)) return NULL;
    if (opt->max_events > SIZE_MAX / sizeof(double)) return NULL;
    sd_solver *s = calloc(1, sizeof *s);
    if (!s) return NULL;
    s->sys = *sys;
    s->opt = *opt;
    s->opt.method = sd_method_resolve(opt->method, opt->rtol);
    size_t n = s->n = sys->dim, ng = sys->nguards ? sys->nguards : 1;
    s->y = calloc(6 * n + 3 * ng, sizeof(double));
    s->dir = calloc(ng, sizeof(int));
    s->ring = opt->max_events ? malloc(opt->max_events * sizeof(double)) : NULL; /* read only once full */
    if (!s->y || !s->dir || (opt->max_events && !s->ring) || sd_stepper_init(&s->st, n) != 0) {
        sd_solver_free(s);
        return NULL;
    }
    s->f0 = s->y + n;
    s->ynew = s->f0 + n;
    s->ytry = s->ynew + n;
    s->yev = s->ytry + n;
    s->ybefore = s->yev + n;
    s->g0 = s->ybefore + n;
    s->g1 = s->g0 + ng;
    s->gq = s->g1 + ng;
    if (opt->error_dim > 0 && opt->error_dim < n) s->st.nerr = opt->error_dim;
    return s;
}

int sd_solver_reset(sd_solver *s, double t0, const double *y0)
{
    s->t = t0;
    memcpy(s->y, y0, s->n * sizeof(double));
    s->f0_valid = 0;
    s->naffine = -1;
    s->h = s->h_last = 0.0;
    s->dense_status = SD_OK;
    s->ring_pos = s->ring_count = 0;
    memset(&s->stats, 0, sizeof s->stats);
    s->st.dense_evals = 0;
    for (size_t i = 0; i < s->n; ++i)
        if (!isfinite(y0[i])) return SD_ERR_NONFINITE;
    return SD_OK;
}

void sd_solver_set_linear(sd_solver *s, sd_linear_fn fn)
{
    s->linear = fn;
    s->naffine = -1;
}

double sd_solver_time(const sd_solver *s) { return s->t; }
const double *sd_solver_state(const sd_solver *s) { return s->y; }
sd_solver_stats sd_solver_get_stats(const sd_solver *s)
{
    sd_solver_stats st = s->stats;
    st.evals_dense = s->st.dense_evals;
    st.rhs_evals += st.evals_dense;
    return st;
}

static int map_rc(int rc) { return rc == 0 ? SD_OK : rc == SD_RHS_DIVERGED ? SD_ERR_DIVERGED : SD_ERR_RHS; }

/* dop853's full dense output for the last step (no-op for other methods). */
static int prepare_dense(sd_solver *s) { return map_rc(sd_stepper_dop853_dense_prepare(&s->st, &s->sys)); }

void sd_solver_dense(const sd_solver *s, double t, double *y)
{
    /* dop853 builds its 7th-order terms on the first read inside the step.
     * The object is never const itself (sd_solver_alloc made it), so the
     * cast is defined; a failure is kept and ends the advance that called
     * the observer, and this read falls back to the Hermite part. */
    if (s->st.kind == SD_DENSE_DOP853 && !s->st.dense_ready && t > s->st.t0 && t < s->st.t1) {
        sd_solver *m = (sd_solver *)s;
        int rc = prepare_dense(m);
        if (rc != SD_OK && m->dense_status == SD_OK) m->dense_status = rc;
    }
    sd_stepper_dense(&s->st, t, y);
}

void sd_solver_dense_grid(const sd_solver *s, double t_base, double dt, long i0, size_t n, double *y)
{
    if (s->st.kind == SD_DENSE_EXACT && n > 1) {
        sd_linprop_eval_grid(s->st.lin, t_base + (double)i0 * dt, dt, n, y);
        return;
    }
    for (size_t k = 0; k < n; ++k) sd_solver_dense(s, t_base + (double)(i0 + (long)k) * dt, y + k * s->n);
}

static int eval_rhs(sd_solver *s, double t, const double *y, double *f)
{
    ++s->stats.rhs_evals;
    ++s->stats.evals_restart;
    return map_rc(s->sys.rhs(t, y, f, s->sys.params));
}

static int ensure_f0(sd_solver *s)
{
    if (s->f0_valid) return SD_OK;
    int rc = eval_rhs(s, s->t, s->y, s->f0);
    if (rc == SD_OK) s->f0_valid = 1;
    return rc;
}

/* Hairer's starting-step heuristic, bounded by the distance to the next
 * time event so that the first step is never wasted. */
static int initial_step(sd_solver *s, double span, double *h_out)
{
    size_t n = s->st.nerr;
    double d0 = 0.0, d1 = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double sc = s->opt.atol + s->opt.rtol * fabs(s->y[i]);
        d0 += (s->y[i] / sc) * (s->y[i] / sc);
        d1 += (s->f0[i] / sc) * (s->f0[i] / sc);
    }
    d0 = sqrt(d0 / n);
    d1 = sqrt(d1 / n);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    if (h0 > span) h0 = span;
    for (size_t i = 0; i < s->n; ++i) s->ytry[i] = s->y[i] + h0 * s->f0[i];
    int rc = eval_rhs(s, s->t + h0, s->ytry, s->ynew);
    if (rc) return rc;
    double d2 = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double sc = s->opt.atol + s->opt.rtol * fabs(s->y[i]);
        double di = (s->ynew[i] - s->f0[i]) / sc;
        d2 += di * di;
    }
    d2 = sqrt(d2 / n) / h0;
    double dm = fmax(d1, d2);
    int d8 = s->opt.method == SD_METHOD_DOP853;
    double h1 = dm <= 1e-15 ? fmax(1e-6, h0 * 1e-3) : d8 ? sd_root8(0.01 / dm) : pow(0.01 / dm, 0.2);
    double h = fmin(100.0 * h0, h1);
    if (s->opt.h_max > 0.0 && h > s->opt.h_max) h = s->opt.h_max;
    *h_out = h;
    return SD_OK;
}

/* The step's end state ynew at t1 becomes the current state. */
static void accept(sd_solver *s, double t1)
{
    s->t = t1;
    memcpy(s->y, s->ynew, s->n * sizeof(double));
}

static int finite_state(const double *y, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(y[i])) return 0;
    return 1;
}

/* Crossing test for an armed guard between two values (see solver.h). */
static int crosses(int dir, double ga, double gb)
{
    if (dir > 0) return ga < 0.0 && gb >= 0.0;
    if (dir < 0) return ga > 0.0 && gb <= 0.0;
    return 0;
}

/* The guards at t on the dense output, into gq (the state into yev). */
static inline __attribute__((always_inline)) void guards_at(sd_solver *s, double t)
{
    sd_stepper_dense(&s->st, t, s->yev);
    s->sys.guards(t, s->yev, s->gq, s->dir, s->sys.params);
}

/* Root of guard i on [ta, tb] (crossing bracketed) by the Illinois method
 * on the dense output, to rounding level of t. */
static double locate(sd_solver *s, size_t i, double ta, double ga, double tb, double gb)
{
    int side = 0;
    for (int it = 0; it < 200; ++it) {
        double tol = 4.0 * DBL_EPSILON * fmax(fabs(ta), fabs(tb));
        if (tb - ta <= tol) break;
        double tm = (ga * tb - gb * ta) / (ga - gb);
        if (!(tm > ta && tm < tb)) tm = 0.5 * (ta + tb);
        guards_at(s, tm);
        double gm = s->gq[i];
        if (gm == 0.0) return tm;
        if ((gm < 0.0) == (ga < 0.0)) {
            ta = tm;
            ga = gm;
            if (side == -1) gb *= 0.5;
            side = -1;
        } else {
            tb = tm;
            gb = gm;
            if (side == 1) ga *= 0.5;
            side = 1;
        }
    }
    return tb; /* the crossing side: guard has reached zero */
}

/* Earliest armed crossing inside the step [t0, t1] just taken; returns the
 * guard index or -1. g0 holds guard values at t0 (current discrete state).
 * With detect_only the first sub-interval that shows a crossing answers,
 * unlocated (*t_cross is not set). */
static int find_crossing(sd_solver *s, double t0, double t1, double *t_cross, int detect_only)
{
    size_t ng = s->sys.nguards;
    if (!ng || !s->sys.guards) return -1;
    int m = s->opt.crossing_checks > 0 ? s->opt.crossing_checks : 0;
    double ta = t0;
    memcpy(s->g1, s->g0, ng * sizeof(double));
    /* A guard exactly zero at the start (the state was just put on that
     * surface by a reset) takes the sign of the departing motion, so a
     * bounce that leaves and re-crosses the surface within one sub-interval
     * is still seen. */
    int zero = 0;
    for (size_t i = 0; i < ng; ++i) zero |= s->g1[i] == 0.0;
    if (zero) {
        /* The first point, moving away from t0, where those guards are
         * resolvably nonzero; the bracket then starts there. */
        double tz = t0;
        for (double frac = 1e-9; frac < 2e-3; frac *= 100.0) {
            tz = t0 + frac * (t1 - t0);
            guards_at(s, tz);
            int still = 0;
            for (size_t i = 0; i < ng; ++i) still |= s->g1[i] == 0.0 && s->gq[i] == 0.0;
            if (!still) break;
        }
        for (size_t i = 0; i < ng; ++i)
            if (s->g1[i] == 0.0) s->g1[i] = s->gq[i];
        ta = tz;
    }
    for (int j = 1; j <= m + 1; ++j) {
        double tb = j == m + 1 ? t1 : t0 + (t1 - t0) * (double)j / (double)(m + 1);
        guards_at(s, tb); /* at t1 the dense output equals the step's end */
        if (detect_only) {
            /* No location: swap the buffers instead of copying. */
            for (size_t i = 0; i < ng; ++i)
                if (crosses(s->dir[i], s->g1[i], s->gq[i])) return (int)i;
            double *g = s->g1;
            s->g1 = s->gq;
            s->gq = g;
            continue;
        }
        int best = -1;
        double best_t = tb;
        for (size_t i = 0; i < ng; ++i) {
            if (!crosses(s->dir[i], s->g1[i], s->gq[i])) continue;
            double gb = s->gq[i];
            double tc = locate(s, i, ta, s->g1[i], tb, gb);
            if (best < 0 || tc < best_t) {
                best = (int)i;
                best_t = tc;
            }
            guards_at(s, tb); /* locate() overwrote gq */
        }
        if (best >= 0) {
            *t_cross = best_t;
            return best;
        }
        memcpy(s->g1, s->gq, ng * sizeof(double));
        ta = tb;
    }
    return -1;
}

/* 1 when no armed guard can cross on the cubic Hermite part of the dop853
 * step just taken, or on the cubic Hermite dense output of an rk4 step, so
 * that find_crossing's samples of the same cubic would find nothing: the
 * guards declared affine (sd_linear_field, asked once per discrete state),
 * each armed one's Bernstein control values on the clear side by a margin
 * far above the rounding of the samples (the cubic lies in their hull).
 * 0: sample as before. */
static int hermite_clear(sd_solver *s)
{
    size_t ng = s->sys.nguards;
    if (s->naffine < 0) {
        sd_linear_field L;
        memset(&L, 0, sizeof L);
        (void)s->linear(s->t, &L, s->sys.params); /* the guards may be affine where the field is not */
        s->naffine = L.naffine >= 0 && L.naffine <= SD_LINEAR_MAX_GUARDS ? L.naffine : 0;
        memcpy(s->gc, L.gc, sizeof s->gc);
        memcpy(s->ge, L.ge, sizeof s->ge);
    }
    if ((size_t)s->naffine != ng || s->n != 2) return 0;
    double *const *r = s->st.r;
    int rk4 = s->st.kind == SD_DENSE_HERMITE; /* r: y0, y1, h f0, h f1 */
    for (size_t i = 0; i < ng; ++i) {
        if (!s->dir[i]) continue;
        if (s->g0[i] == 0.0) return 0; /* find_crossing's start on the surface */
        double q0 = s->ge[i], q1 = q0, q2 = q0, q3 = q0, sc = fabs(q0);
        for (int j = 0; j < 2; ++j) {
            double c = s->gc[i][j], a = r[0][j], b = r[1][j], d = r[2][j], e = r[3][j];
            if (c == 0.0) continue;
            if (rk4) {
                q0 += c * a;
                q1 += c * (a + d / 3.0);
                q2 += c * (b - e / 3.0);
                q3 += c * b;
            } else {
                q0 += c * a;
                q1 += c * (a + (b + d) / 3.0);
                q2 += c * ((a + b) - (b - d - e) / 3.0);
                q3 += c * (a + b);
            }
            sc += fabs(c) * (fabs(a) + fabs(b) + fabs(d) + fabs(e));
        }
        double margin = 1e-12 * sc;
        if (s->dir[i] > 0 ? sd_max2(sd_max2(q0, q1), sd_max2(q2, q3)) >= -margin
                          : sd_min2(sd_min2(q0, q1), sd_min2(q2, q3)) <= margin)
            return 0;
    }
    return 1;
}

/* One step of the chosen method from (s->t, s->y) with size h into ynew,
 * building the dense output. For dopri5 with control, *err_norm is the
 * scaled error estimate. Requires f0. */
static int take_step(sd_solver *s, double h, double *err_norm)
{
    int rc;
    if (s->opt.method == SD_METHOD_DOPRI5)
        rc = sd_stepper_dopri5(&s->st, &s->sys, s->t, s->y, s->f0, h, s->ynew, s->opt.rtol,
                               s->opt.atol, err_norm);
    else if (s->opt.method == SD_METHOD_DOP853)
        rc = sd_stepper_dop853(&s->st, &s->sys, s->t, s->y, s->f0, h, s->ynew, s->opt.rtol,
                               s->opt.atol, err_norm);
    else
        rc = sd_stepper_rk4(&s->st, &s->sys, s->t, s->y, s->f0, h, s->ynew);
    s->stats.rhs_evals += s->st.last_evals;
    return map_rc(rc);
}

static int record_event(sd_solver *s, double t)
{
    ++s->stats.events;
    size_t cap = s->opt.max_events;
    if (!cap) return SD_OK;
    if (s->ring_count == cap && t - s->ring[s->ring_pos] < s->opt.event_window)
        return SD_ERR_EVENT_STORM;
    s->ring[s->ring_pos] = t;
    s->ring_pos = (s->ring_pos + 1) % cap;
    if (s->ring_count < cap) ++s->ring_count;
    return SD_OK;
}

static int fire_event(sd_solver *s, double t, int which, const sd_observer *obs)
{
    int rc = record_event(s, t);
    if (rc) return rc;
    memcpy(s->ybefore, s->y, s->n * sizeof(double));
    int kind = s->sys.handle_event ? s->sys.handle_event(t, s->y, which, s->sys.params) : 0;
    if (kind < 0) return kind;
    if (!finite_state(s->y, s->n)) return SD_ERR_NONFINITE;
    s->f0_valid = 0;
    s->naffine = -1;
    /* dop853: a scheduled event (a stiffness switch) keeps the step-size
     * proposal: the vector field jumps but its time scale stays, and
     * restarting from the starting-step heuristic at every switch costs an
     * evaluation and a ramp of short steps. A state event (contact change,
     * impact, a bounce of a Zeno sequence) may change the time scale by
     * orders of magnitude: a fresh step there. dopri5 and rk4 always restart
     * fresh, so that their results (the regression references, the
     * reproduction record) stay bit-identical; bench/RESULTS.md measures
     * what keeping the step would save them. */
    if (which != SD_EVENT_TIME || s->opt.method != SD_METHOD_DOP853) s->h = 0.0;
    if (obs && obs->on_event && obs->on_event(obs->ctx, t, which, kind, s->ybefore, s->y))
        return 1;
    return SD_OK;
}

/* err^(-1/(q+1)), q the order of the error estimate: 7 for dop853 (by
 * sd_root8, the bits pow would give within 2 ulp), 4 for dopri5. */
static double err_factor(int d8, double err) { return d8 ? 1.0 / sd_root8(err) : pow(err, -0.2); }

/* Fixed step that lands on `target`: equal sub-steps no longer than h. */
static double aligned_step(double h_nominal, double span)
{
    double k = ceil(span / h_nominal * (1.0 - 1e-12));
    return k <= 1.0 ? span : span / k;
}

static int advance_paper(sd_solver *s, double t_end, const sd_observer *obs)
{
    while (s->t < t_end) {
        double h = s->opt.h_fixed;
        if (s->t + h > t_end || t_end - (s->t + h) < 1e-9 * h) h = t_end - s->t;
        double dummy;
        int rc = ensure_f0(s);
        if (!rc) rc = take_step(s, h, &dummy);
        if (rc) return rc;
        if (!finite_state(s->ynew, s->n)) return SD_ERR_NONFINITE;
        double t1 = (h == t_end - s->t) ? t_end : s->t + h;
        ++s->stats.steps;
        int stop = obs && obs->on_step && obs->on_step(obs->ctx, s, s->t, t1);
        accept(s, t1);
        s->f0_valid = 0;
        if (stop) return SD_OK;
        if (s->sys.sync) {
            memcpy(s->ybefore, s->y, s->n * sizeof(double));
            int kind = s->sys.sync(s->t, s->y, s->sys.params);
            if (kind < 0) return kind;
            if (kind > 0) {
                rc = record_event(s, s->t);
                if (rc) return rc;
                if (obs && obs->on_event && obs->on_event(obs->ctx, s->t, SD_EVENT_TIME, kind, s->ybefore, s->y))
                    return SD_OK;
            }
        }
    }
    return SD_OK;
}

/* Guard values, slopes and curvatures at one time of the closed form
 * (affine guards). */
typedef struct {
    double t, y[2], sn, cs, g[SD_LINEAR_MAX_GUARDS], dg[SD_LINEAR_MAX_GUARDS], ddg[SD_LINEAR_MAX_GUARDS];
} guard_pt;

/* sn, cs: the forcing's sine and cosine at t (sd_linprop_eval). */
static inline __attribute__((always_inline)) void guard_point(const sd_solver *s, const sd_linear_field *L,
                                                              double t, const double *y, double sn, double cs,
                                                              guard_pt *p)
{
    const sd_linprop *P = s->st.lin;
    /* y' = A y + b + d sn, y'' = A y' + w d cs */
    double f[2] = {P->A[0] * y[0] + P->A[1] * y[1] + P->bf[0] + P->d[0] * sn,
                   P->A[2] * y[0] + P->A[3] * y[1] + P->bf[1] + P->d[1] * sn};
    double f2[2] = {P->A[0] * f[0] + P->A[1] * f[1] + P->omega * P->d[0] * cs,
                    P->A[2] * f[0] + P->A[3] * f[1] + P->omega * P->d[1] * cs};
    p->t = t;
    p->y[0] = y[0];
    p->y[1] = y[1];
    p->sn = sn;
    p->cs = cs;
    for (int i = 0; i < L->naffine; ++i) {
        const double *c = L->gc[i];
        p->g[i] = c[0] * y[0] + c[1] * y[1] + L->ge[i];
        p->dg[i] = c[0] * f[0] + c[1] * f[1];
        p->ddg[i] = c[0] * f2[0] + c[1] * f2[1];
    }
}

/* The proofs with the quintic Hermite interpolant p of guard i on [a, b]
 * (its value, slope and curvature at both ends) and the bounds M6, M7 on
 * |g^(6)|, |g^(7)| over the span: g - p = g[a,a,a,b,b,b,t] w(t) with
 * w = (t-a)^3 (t-b)^3, so |g - p| <= M6 (d/2)^6 / 6! and |g' - p'| <=
 * M7 (d/2)^6 / 7! + M6 (3 d^5 / 16) / 6!; p and p' lie within the ranges
 * of their Bernstein coefficients B_j (p' of 5 (B_j+1 - B_j) / d). The
 * guard stays off its crossing side (clear), or its slope keeps the
 * crossing's sign (monotone: one root), when those ranges with the errors
 * prove it; slack for the rounding of the end values. O(d^6) where cubic
 * Taylor bounds are O(d^3): most spans need no split. sg: +1 when the
 * guard must stay (clear) or rise (monotone) positive, -1 for negative. */
typedef struct {
    double B[6], d, slack;
} hermite5;

static inline void hermite5_at(const guard_pt *a, const guard_pt *b, int i, double sg, hermite5 *h)
{
    double d = b->t - a->t, g0 = sg * a->g[i], g1 = sg * b->g[i], s0 = sg * a->dg[i] * d, s1 = sg * b->dg[i] * d;
    double c0 = sg * a->ddg[i] * d * d, c1 = sg * b->ddg[i] * d * d;
    h->B[0] = g0;
    h->B[1] = g0 + 0.2 * s0;
    h->B[2] = g0 + 0.4 * s0 + 0.05 * c0;
    h->B[3] = g1 - 0.4 * s1 + 0.05 * c1;
    h->B[4] = g1 - 0.2 * s1;
    h->B[5] = g1;
    h->d = d;
    h->slack = 1e-12 * (fabs(g0) + fabs(g1) + fabs(s0) + fabs(s1) + fabs(c0) + fabs(c1));
}

/* Clear: p - |g - p| > 0 on [a, b]. Or, with the guard at or beyond its
 * surface on the clear side at a (B_0 >= 0: just reset onto it) and beyond
 * it at b (B_5 > 0: a located crossing's last clear point; an exact touch
 * g(b) = 0 is not clear), from the inner
 * coefficients m = min B_1..B_4: p >= m (1 - (1-theta)^5 - theta^5) =
 * 5 m u (1 - u) with u = theta (1-theta), and |g - p| <= u^3 M6 d^6 / 6!,
 * so g > 0 on (a, b) when m > M6 d^6 max u^2 / (5 (1 - u)) / 6! =
 * M6 d^6 / (60 * 6!) (u <= 1/4), however close either end is to the
 * surface. */
static int hermite5_clear(const guard_pt *a, const guard_pt *b, int i, double sg, double M6, double err)
{
    hermite5 h;
    hermite5_at(a, b, i, sg, &h);
    h.slack += err;
    double m = h.B[1];
    for (int j = 2; j < 5; ++j) m = sd_min2(m, h.B[j]);
    double d2 = h.d * h.d, d6 = d2 * d2 * d2;
    if (sd_min2(m, sd_min2(h.B[0], h.B[5])) - M6 * d6 / (64.0 * 720.0) > h.slack) return 1;
    return h.B[0] >= 0.0 && h.B[5] > 0.0 && m - M6 * d6 / (60.0 * 720.0) > h.slack;
}

/* Monotone: p' - |g' - p'| > 0 on [a, b], scaled by d / 5. */
static int hermite5_monotone(const guard_pt *a, const guard_pt *b, int i, double sg, double M6, double M7)
{
    hermite5 h;
    hermite5_at(a, b, i, sg, &h);
    double lo = h.B[1] - h.B[0];
    for (int j = 2; j < 6; ++j) lo = sd_min2(lo, h.B[j] - h.B[j - 1]);
    double d = h.d, d2 = d * d, d6 = d2 * d2 * d2;
    double derr = M7 * d6 / (64.0 * 5040.0) + M6 * (3.0 / 16.0) * d6 / (d * 720.0);
    return lo - 0.2 * d * derr > 0.2 * h.slack;
}

/* Affine guards declared for every guard, and each one exactly on its
 * surface at the start (just put there by a reset) moving off it to the
 * clear side: its slope proves it clear for a while (hermite5_clear's
 * bound for a guard on its surface). A guard on its surface without that
 * keeps the sampled search, which takes the sign of the departing motion. */
static int bounded_search_applies(const sd_solver *s, const sd_linear_field *L)
{
    size_t ng = s->sys.nguards;
    if (!ng || !s->sys.guards) return 0;
    if (L->naffine <= 0 || (size_t)L->naffine != ng || ng > SD_LINEAR_MAX_GUARDS) return 0;
    for (size_t i = 0; i < ng; ++i) {
        if (s->dir[i] == 0 || s->g0[i] != 0.0) continue;
        double dg = sd_linprop_slope(s->st.lin, L->gc[i], sd_linprop_forcing(s->st.lin, s->t), s->y);
        if (!(s->dir[i] < 0 ? dg > 0.0 : dg < 0.0)) return 0;
    }
    return 1;
}

/* The root in (0, 1) of the quintic Hermite interpolant of guard i on
 * [a, b] (the interpolant of hermite5_at, here in powers of theta), as a
 * time: Halley steps on the polynomial kept in its bracket by bisection,
 * until the cube of a step (what Halley's cubic convergence leaves after
 * it) is below the interpolant's own accuracy in theta, its error
 * M6 (d/2)^6 / 6! (M6 >= |g^(6)| on the span) over the rise |g(a)| +
 * |g(b)|, kept within [1e-18, 1e-3] (a step of 1e-6 to 0.1): digits
 * beyond that are not the guard's. The guard is on the side of sign neg0
 * (1: negative) just after a, possibly on its surface at a (just reset),
 * and across it at b. Only the first probe: the Taylor aim from it
 * (taylor_root) finishes. */
static double hermite5_root(const guard_pt *a, const guard_pt *b, int i, int neg0, double M6)
{
    double d = b->t - a->t, g0 = a->g[i], g1 = a->dg[i] * d, g2 = 0.5 * a->ddg[i] * d * d, d2 = d * d;
    double accuracy = M6 * d2 * d2 * d2 / (64.0 * 720.0 * (fabs(g0) + fabs(b->g[i])));
    if (!(accuracy > 1e-18)) accuracy = 1e-18; /* also NaN */
    if (accuracy > 1e-3) accuracy = 1e-3;
    double r0 = b->g[i] - (g0 + g1 + g2), r1 = b->dg[i] * d - (g1 + 2.0 * g2), r2 = (b->ddg[i] - a->ddg[i]) * d * d;
    double c3 = 10.0 * r0 - 4.0 * r1 + 0.5 * r2, c4 = -15.0 * r0 + 7.0 * r1 - r2, c5 = 6.0 * r0 - 3.0 * r1 + 0.5 * r2;
    double lo = 0.0, hi = 1.0, th = g0 != 0.0 ? g0 / (g0 - b->g[i]) : 0.5;
    for (int it = 0; it < 8; ++it) {
        double p = g0 + th * (g1 + th * (g2 + th * (c3 + th * (c4 + th * c5))));
        double dp = g1 + th * (2.0 * g2 + th * (3.0 * c3 + th * (4.0 * c4 + th * 5.0 * c5)));
        double ddp = 2.0 * g2 + th * (6.0 * c3 + th * (12.0 * c4 + th * 20.0 * c5));
        if ((p < 0.0) == neg0) lo = th;
        else hi = th;
        double step = NAN;
        if (dp != 0.0) {
            double newton = p / dp, c = 0.5 * newton * ddp / dp;
            step = fabs(c) < 0.5 ? newton / (1.0 - c) : newton;
        }
        double next = th - step;
        int halley = next > lo && next < hi;
        th = halley ? next : 0.5 * (lo + hi);
        if (halley && step * step * fabs(step) < accuracy) break;
    }
    return a->t + th * d;
}

/* The root near dl of guard i's Taylor polynomial at p through the 6th
 * derivative (Newton from dl, the Halley estimate from g, g', g''): a
 * probe's estimate to ~(r dl)^7 / 7! where Halley's is to ~dl^3, so that
 * the next probe mostly lands within the location's tolerance. Only aims
 * the probe (the bracket decides); dl when Newton leaves dl's scale. */
static double taylor_root(const sd_linprop *P, size_t i, const guard_pt *p, double dl)
{
    double c[7] = {p->g[i], p->dg[i], 0.5 * p->ddg[i]};
    static const double inv_fact[7] = {1.0, 1.0, 0.5, 1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0, 1.0 / 720.0};
    for (int k = 3; k < 7; ++k) c[k] = inv_fact[k] * sd_linprop_guard_deriv(P, (int)i, k, p->y, p->sn, p->cs);
    double x = dl;
    for (int it = 0; it < 2; ++it) {
        double v = c[6], dv = 0.0;
        for (int k = 5; k >= 0; --k) {
            dv = dv * x + v;
            v = v * x + c[k];
        }
        if (!(dv != 0.0)) return dl;
        x -= v / dv;
    }
    return isfinite(x) && fabs(x - dl) <= fabs(dl) ? x : dl;
}

/* Root of affine guard i on [a, b] (a on the clear side or on the surface
 * leaving it to the clear side, b on the crossed side) on the closed form,
 * into *out and the last point found on the clear side into *before (a
 * itself when none is later; before may be NULL): the first probe at hermite5_root,
 * then Halley steps with the exact slope and curvature (Newton where the
 * curvature term would dominate; about two evaluations in all), kept inside
 * the bracket (a step outside it takes the regula falsi point instead);
 * once a step is below the resolution of t the next probe goes just past
 * the estimate, to close the bracket. Ends like locate(): the crossed side
 * returned within 4 ulp of the root. */
static void locate_affine(sd_solver *s, const sd_linear_field *L, size_t i, const guard_pt *a,
                          const guard_pt *b, double M6, guard_pt *out, guard_pt *before)
{
    /* The bracket's ends and the last probe point into a, b or buf (the
     * probes are written into a buffer neither end holds: no copies). */
    guard_pt buf[3];
    const guard_pt *lo = a, *hi = b, *cur = fabs(a->g[i]) < fabs(b->g[i]) ? a : b;
    int side = s->dir[i] > 0; /* the clear side is negative */
    for (int it = 0; it < 200; ++it) {
        double tol = 4.0 * DBL_EPSILON * sd_max2(fabs(lo->t), fabs(hi->t));
        /* Done when the crossed end is within 4 ulp of the root, by the
         * bracket or by its own Newton step (|g / g'|: the monotone guard's
         * root is that close; without this test a root an ulp from hi left
         * the iteration bisecting towards it from lo). */
        if (hi->t - lo->t <= tol || fabs(hi->g[i]) <= 0.5 * tol * fabs(hi->dg[i])) break;
        double tm = NAN, ta = sd_min2(lo->t, hi->t), tb = sd_max2(lo->t, hi->t);
        if (it == 0) {
            tm = hermite5_root(a, b, (int)i, side, M6) + 0.25 * tol;
        } else if (cur->dg[i] != 0.0) {
            /* A quarter of tol past the estimate, towards the crossed end
             * (later times): a converged estimate then lands on the crossed
             * side within tol and ends the iteration, instead of needing a
             * probe across the root after it. */
            double newton = -cur->g[i] / cur->dg[i], c = 0.5 * newton * cur->ddg[i] / cur->dg[i];
            tm = cur->t + taylor_root(s->st.lin, i, cur, fabs(c) < 0.5 ? newton / (1.0 + c) : newton) + 0.25 * tol;
        }
        if (!(tm > ta && tm < tb)) tm = (lo->g[i] * hi->t - hi->g[i] * lo->t) / (lo->g[i] - hi->g[i]);
        if (!(tm > ta && tm < tb)) tm = 0.5 * (ta + tb);
        if (fabs(tm - cur->t) < 0.5 * tol) {
            /* Converged to rounding: probe just across, towards the root. */
            double dir = tm >= cur->t ? 1.0 : -1.0;
            tm = cur->t + dir * 0.5 * tol;
            if (!(tm > ta && tm < tb)) tm = 0.5 * (ta + tb);
        }
        guard_pt *next = &buf[0];
        while (next == lo || next == hi) ++next;
        double y[2], cs, sn = sd_linprop_eval(s->st.lin, tm, y, &cs);
        guard_point(s, L, tm, y, sn, cs, next);
        cur = next;
        if (cur->g[i] == 0.0) break;
        if ((cur->g[i] < 0.0) == side) lo = cur;
        else hi = cur;
    }
    *out = cur != a && cur->g[i] == 0.0 ? *cur : *hi;
    if (before) *before = *lo;
}

/* Where to split [a, b] when guard i could not be proved clear there: at
 * the sample theta = j/8 where its quintic interpolant is deepest across
 * the surface, if it is across there (the guard then most likely is too,
 * and the first part brackets its first crossing for sole_crossing:
 * halving would take several splits to reach a brief dip near an end),
 * else at the midpoint. */
static double split_point(const guard_pt *a, const guard_pt *b, int i, double sg)
{
    hermite5 h;
    hermite5_at(a, b, i, sg, &h);
    double deepest = 0.0, at = 0.5;
    for (int j = 1; j < 8; ++j) {
        double th = j / 8.0, u = 1.0 - th, th2 = th * th, u2 = u * u;
        double p = u2 * u2 * u * h.B[0] + 5.0 * th * u2 * u2 * h.B[1] + 10.0 * th2 * u2 * u * h.B[2] +
                   10.0 * th2 * th * u2 * h.B[3] + 5.0 * th2 * th2 * u * h.B[4] + th2 * th2 * th * h.B[5];
        if (p < deepest) {
            deepest = p;
            at = th;
        }
    }
    return a->t + at * h.d;
}

/* The one armed guard that crosses on [a, b] by its ends: on its clear
 * side at a (or on its surface at the span's start, leaving it to the
 * clear side: bounded_search_applies) and on the crossed side at b; -1 for
 * none or more than one. */
static int sole_crossing(const sd_solver *s, const guard_pt *a, const guard_pt *b)
{
    int k = -1;
    for (size_t i = 0; i < s->sys.nguards; ++i) {
        double dir = s->dir[i], ga = dir * a->g[i], gb = dir * b->g[i]; /* crossed side: >= 0 */
        if (!s->dir[i] || isinf(ga) || !(gb >= 0.0 && (ga < 0.0 || (ga == 0.0 && a->t == s->t)))) continue;
        if (k >= 0) return -1;
        k = (int)i;
    }
    return k;
}

/* sole_crossing's guard k located on [a, b] first, into *cross, and the
 * interval before the crossing proved clear afterwards with the points
 * the location evaluated: k from a to its last point on the clear side,
 * every other armed guard up to the crossing (hermite5_clear, whose test
 * from both ends holds however close the last clear point is to the
 * surface). This needs no evaluation beyond the location's, where proving
 * the guard monotone first needs a split wherever it turns (the crossing
 * spans of the gear: a contact loss after the peak of x, a mesh-in after
 * the flight's lowest point). A location that ended on the crossed side
 * by its Newton step (within half the resolution tol of the root) leaves
 * no clear point near it: the point tol before the crossing then serves,
 * its guard values by Taylor from the crossing with the span's bound M3
 * on |g'''| for the remainders (hermite5_clear's err). 0 when a proof
 * fails: the caller then splits as before. */
static int locate_then_clear(sd_solver *s, const sd_linear_field *L, int k, const guard_pt *a, const guard_pt *b,
                             const double *M6, const double *yb, guard_pt *cross)
{
    guard_pt before;
    locate_affine(s, L, (size_t)k, a, b, M6[k], cross, &before);
    double tol = 4.0 * DBL_EPSILON * fabs(cross->t), err = 0.0, sg = s->dir[k] < 0 ? 1.0 : -1.0;
    /* From a guard just reset onto its surface the closed form's rounding
     * noise can make a "root" within a few ulps of the start: the surface
     * point itself, not a crossing (the split search below decides). */
    if (a->g[k] == 0.0 && cross->t - a->t <= 64.0 * tol) return 0;
    if (cross->t - before.t > tol) {
        before.t = cross->t - tol;
        double dl = cross->t - before.t, d = before.t - a->t; /* dl exact: the Taylor step is the points' */
        if (!(d > 0.0)) return 0;
        double M3 = sd_linprop_guard_bound(s->st.lin, k, 3, yb);
        double g = cross->g[k], g1 = cross->dg[k], g2 = cross->ddg[k];
        before.g[k] = g - dl * (g1 - 0.5 * dl * g2);
        before.dg[k] = g1 - dl * g2;
        before.ddg[k] = g2;
        double eg = M3 * dl * dl * dl / 6.0;
        /* On the clear side for certain, and the remainders in the
         * Bernstein coefficients (B_2, B_3 carry 0.4 d g' + 0.05 d^2 g''). */
        if (!(sg * before.g[k] > eg)) return 0;
        err = eg + 0.4 * d * M3 * dl * dl / 2.0 + 0.05 * d * d * M3 * dl;
    }
    for (size_t i = 0; i < s->sys.nguards; ++i) {
        const guard_pt *end = (int)i == k ? &before : cross;
        if (!s->dir[i] || end->t == a->t || (isinf(a->g[i]) && a->g[i] == end->g[i])) continue;
        if (!hermite5_clear(a, end, (int)i, s->dir[i] < 0 ? 1.0 : -1.0, M6[i], (int)i == k ? err : 0.0)) return 0;
    }
    return 1;
}

/* Earliest crossing of an armed affine guard on the closed form over
 * [s->t, t1] (y1 the state at t1), -1 for none, or -2 when SPLITS
 * halvings did not resolve the span: a crossing evident from the ends is
 * located first and the stretch before it proved clear afterwards
 * (locate_then_clear, once a span); intervals are split only where
 * the quintic Hermite bounds cannot rule a crossing out, so a span far
 * from every surface costs one evaluation, and no crossing, however brief,
 * is missed (down to an interval of 1e-12 of the span: a tangency within
 * rounding). */
static int bounded_crossing(sd_solver *s, const sd_linear_field *L, double t1, const double *y1, double sn1,
                            double cs1, guard_pt *cross)
{
    size_t ng = s->sys.nguards;
    const sd_linprop *P = s->st.lin;
    /* The span's bounds on |g^(6)|, |g^(7)| per guard (hermite5_clear,
     * hermite5_monotone). */
    double span = t1 - s->t, M6[SD_LINEAR_MAX_GUARDS], M7[SD_LINEAR_MAX_GUARDS], yb[2];
    sd_linprop_abs_bounds(P, span, yb);
    for (size_t i = 0; i < ng; ++i) {
        M6[i] = M7[i] = 0.0;
        if (!s->dir[i]) continue;
        M6[i] = sd_linprop_guard_bound(P, (int)i, 6, yb);
        M7[i] = -1.0; /* only a crossing interval needs it: on first use */
    }
    /* SPLITS: a span the proofs cannot clear over a long stretch (a guard
     * value NaN, a guard along its surface within rounding) would be
     * halved down to 1e-12 of its length everywhere there: an error
     * instead of an endless search (the gear's spans need ~1 split). */
    enum { DEPTH = 64, SPLITS = 100000, SMART = 8 };
    guard_pt stack[DEPTH + 1], a;
    guard_point(s, L, s->t, s->y, P->sn0, P->cs0, &a); /* s->t is the t0 of P */
    guard_point(s, L, t1, y1, sn1, cs1, &stack[0]);
    int top = 1, located = 0;
    long splits = 0;
    while (top > 0) {
        guard_pt *b = &stack[top - 1];
        /* Once per span: a crossing evident from the ends located first. */
        int k = located ? -1 : sole_crossing(s, &a, b);
        if (k >= 0) {
            located = 1;
            if (locate_then_clear(s, L, k, &a, b, M6, yb, cross)) return k;
        }
        /* A crossing is located only where it is the first: its guard
         * provably monotone on [a, b] (one root) and every other armed
         * guard provably clear (hermite5_*); otherwise the interval is split. */
        int crossing = 0, clear = 1, unclear = -1;
        double d = b->t - a.t;
        for (size_t i = 0; i < ng; ++i) {
            if (!s->dir[i]) continue;
            int cr = crosses(s->dir[i], a.g[i], b->g[i]);
            crossing |= cr;
            /* A surface at infinity (a disarmed wall): no crossing. */
            if ((!cr && !clear) || (isinf(a.g[i]) && a.g[i] == b->g[i])) continue;
            if (cr) {
                if (M7[i] < 0.0) M7[i] = sd_linprop_guard_bound(P, (int)i, 7, yb);
                if (hermite5_monotone(&a, b, (int)i, s->dir[i] > 0 ? 1.0 : -1.0, M6[i], M7[i])) continue;
            } else if (hermite5_clear(&a, b, (int)i, s->dir[i] < 0 ? 1.0 : -1.0, M6[i], 0.0)) {
                continue;
            } else if (unclear < 0) {
                unclear = (int)i;
            }
            clear = 0;
        }
        /* split_point's split may shrink the interval to only 7/8: at most
         * SMART levels of it, then halving, so that 1e-12 of the span is
         * reached well before DEPTH (which would take an unresolved
         * interval as clear). */
        double tm = unclear >= 0 && !crossing && top <= SMART
                        ? split_point(&a, b, unclear, s->dir[unclear] < 0 ? 1.0 : -1.0)
                        : 0.5 * (a.t + b->t),
               ym[2];
        int resolved = clear || d <= 1e-12 * span || top == DEPTH || !(tm > a.t && tm < b->t);
        if (crossing && resolved) {
            int best = -1;
            for (size_t i = 0; i < ng; ++i) {
                if (!s->dir[i] || !crosses(s->dir[i], a.g[i], b->g[i])) continue;
                guard_pt c;
                locate_affine(s, L, i, &a, b, M6[i], &c, NULL);
                if (best < 0 || c.t < cross->t) {
                    best = (int)i;
                    *cross = c;
                }
            }
            return best;
        }
        if (resolved) {
            a = *b; /* [a, b] is clear: move on to the next interval */
            --top;
            continue;
        }
        if (++splits > SPLITS) return -2;
        double cs, sn = sd_linprop_eval(P, tm, ym, &cs);
        guard_point(s, L, tm, ym, sn, cs, &stack[top++]);
    }
    return -1;
}

/* One step of the closed-form propagator set up in s->st.lin: towards
 * target, at most 1.5 / rate long (rate: the fastest time scale of the
 * field) so that the interior guard checks sample each oscillation finely;
 * a crossing is located on the exact solution and needs no redone step.
 * Returns SD_OK, a negative status, or 1 when the observer stopped. */
static int exact_step(sd_solver *s, const sd_linear_field *L, double target, double span, int is_time_event,
                      const sd_observer *obs)
{
    sd_stepper *st = &s->st;
    int bounded = bounded_search_applies(s, L);
    double hx = bounded || !(st->lin->rate > 0.0) ? span : 1.5 / st->lin->rate;
    int lands = hx >= span * (1.0 - 1e-9);
    double t1 = lands ? target : s->t + hx;
    st->kind = SD_DENSE_EXACT;
    st->t0 = s->t;
    st->t1 = t1;
    st->h = t1 - s->t;
    double cs1, sn1 = sd_linprop_eval(st->lin, t1, s->ynew, &cs1);
    if (!finite_state(s->ynew, s->n)) return SD_ERR_NONFINITE;
    ++s->stats.steps;
    ++s->stats.exact_steps;
    double tc;
    guard_pt cross;
    int which = bounded ? bounded_crossing(s, L, t1, s->ynew, sn1, cs1, &cross) : find_crossing(s, s->t, t1, &tc, 0);
    if (which == -2) return SD_ERR_STEP_UNDERFLOW; /* the search could not resolve the span */
    if (which >= 0) {
        if (bounded) {
            tc = cross.t;
            memcpy(s->ynew, cross.y, sizeof cross.y); /* the closed form at tc, as evaluated there */
            sn1 = cross.sn;
            cs1 = cross.cs;
        } else {
            sn1 = sd_linprop_eval(st->lin, tc, s->ynew, &cs1);
        }
        t1 = st->t1 = tc;
    }
    sd_linprop_cache_forcing(st->lin_cache, st->lin, t1, sn1, cs1);
    int stop = t1 > s->t && obs && obs->on_step && obs->on_step(obs->ctx, s, s->t, t1);
    if (t1 > s->t) accept(s, t1);
    s->f0_valid = 0;
    if (stop) return 1;
    if (which >= 0 || (lands && is_time_event)) {
        int rc = fire_event(s, s->t, which >= 0 ? which : SD_EVENT_TIME, obs);
        if (rc) return rc;
    }
    return SD_OK;
}

/* What the advance returns for a nonzero status of a step or an event: a
 * negative status as it is, 1 (the observer stopped it) as SD_OK. */
static int ended(int rc) { return rc < 0 ? rc : SD_OK; }

int sd_solver_advance(sd_solver *s, double t_end, const sd_observer *obs)
{
    if (!(t_end >= s->t)) return SD_ERR_BADARG;
    if (s->opt.method == SD_METHOD_RK4_PAPER) return advance_paper(s, t_end, obs);
    s->naffine = -1; /* the caller may have changed the discrete state */
    int adaptive = sd_method_is_adaptive(s->opt.method) && !(s->opt.h_fixed > 0.0);
    /* Step-size control: exponent 1/(q+1) for the order q of the error
     * estimate, and the bounds on the change per step (Hairer's codes:
     * dopri5 [0.2, 10] -> here [0.2, 5]; dop853 [1/3, 6]). */
    int d8 = s->opt.method == SD_METHOD_DOP853;
    double fac_min = d8 ? 0.333 : 0.2, fac_max = d8 ? 6.0 : 5.0;
    size_t ng = s->sys.nguards;

    while (s->t < t_end) {
        double t_time = s->sys.next_time_event ? s->sys.next_time_event(s->t, s->sys.params) : INFINITY;
        int is_time_event = t_time <= t_end;
        double target = is_time_event ? t_time : t_end;
        double span = target - s->t;
        if (!(span > 0.0)) return SD_ERR_BADARG; /* next_time_event must be strictly after t */
        /* A target within rounding of t (a time event computed one way, t_end
         * another): no step can resolve it; take it as reached. */
        if (span <= 16.0 * DBL_EPSILON * sd_max2(1.0, fabs(s->t))) {
            s->t = target;
            if (is_time_event) {
                int rc = fire_event(s, s->t, SD_EVENT_TIME, obs);
                if (rc) return ended(rc);
            }
            continue;
        }

        int rc;
        if (ng && s->sys.guards) {
            s->sys.guards(s->t, s->y, s->g0, s->dir, s->sys.params);
            /* Already past an armed surface at the start of a step: a
             * crossing too small to resolve (the tail of a Zeno sequence)
             * went unseen. Take the event now rather than carry on in a
             * discrete state that no longer fits the state. */
            int late = -1;
            for (size_t i = 0; i < ng && late < 0; ++i)
                if (s->dir[i] * s->g0[i] > 0.0) late = (int)i; /* armed and past it (0 * inf: NaN, not past) */
            if (late >= 0) {
                rc = fire_event(s, s->t, late, obs);
                if (rc) return ended(rc);
                continue;
            }
        }

        if (s->linear && s->opt.exact_linear && s->n == 2) {
            sd_linear_field L;
            memset(&L, 0, sizeof L);
            const sd_linprop *P = s->linear(s->t, &L, s->sys.params)
                                      ? sd_linprop_init_cached(s->st.lin_cache, &L, s->t, s->y)
                                      : NULL;
            if (P) {
                s->st.lin = P;
                rc = exact_step(s, &L, target, span, is_time_event, obs);
                if (rc) return ended(rc);
                continue;
            }
        }

        rc = ensure_f0(s);
        if (rc) return rc;

        double h;
        int lands;
        if (adaptive) {
            if (s->h <= 0.0 && (rc = initial_step(s, span, &s->h)) != SD_OK) return rc;
            h = s->h;
            /* Take the event exactly; stretch slightly rather than leave a sliver. */
            lands = h >= span * (1.0 - 1e-9) || span - h < 1e-3 * h;
            if (lands) h = span;
        } else {
            h = aligned_step(s->opt.h_fixed, span);
            lands = h == span;
        }

        double err = 0.0;
        for (;;) {
            if (!(h >= 8.0 * DBL_EPSILON * fmax(fabs(s->t), 1.0))) return SD_ERR_STEP_UNDERFLOW;
            rc = take_step(s, h, &err);
            if (rc) return rc;
            int finite = finite_state(s->ynew, s->n);
            if (!adaptive) {
                if (!finite) return SD_ERR_NONFINITE;
                break;
            }
            if (finite && err <= 1.0) break;
            ++s->stats.rejected;
            s->stats.evals_rejected += s->st.last_evals;
            double fac = finite ? fmax(fac_min, 0.9 * err_factor(d8, err)) : 0.25;
            h *= fac;
            lands = 0;
        }
        double t1 = lands ? target : s->t + h;
        if (t1 >= target) {
            t1 = target;
            lands = 1;
        }
        s->st.t1 = t1; /* exactly: t0 + h may round */
        ++s->stats.steps;
        if (adaptive) {
            /* 0 < err <= 1 here: the plain min/max suffice. */
            double fac = err > 0.0 ? sd_min2(fac_max, sd_max2(fac_min, 0.9 * err_factor(d8, err))) : fac_max;
            double hn = h * fac;
            if (s->opt.h_max > 0.0 && hn > s->opt.h_max) hn = s->opt.h_max;
            s->h = lands ? fmax(s->h, hn) : hn;
        }

        /* State events inside the step? */
        double tc = t1;
        int which;
        if (s->st.kind == SD_DENSE_DOP853 && !s->st.dense_ready) {
            /* Detect on the Hermite part; locate on the full dense output. */
            which = s->linear && hermite_clear(s) ? -1 : find_crossing(s, s->t, t1, &tc, 1);
            if (which >= 0) {
                if ((rc = prepare_dense(s)) != SD_OK) return rc;
                which = find_crossing(s, s->t, t1, &tc, 0);
            }
        } else {
            which = s->st.kind == SD_DENSE_HERMITE && s->linear && hermite_clear(s)
                        ? -1
                        : find_crossing(s, s->t, t1, &tc, 0);
        }
        if (which >= 0) {
            if (tc > s->t) {
                /* dop853's dense output is accurate enough to take the
                 * state from (as Hairer's and SciPy's codes do; ~8 % of its
                 * evaluations on the gear); the lower-order ones are not. */
                if (s->st.kind == SD_DENSE_DOP853 && s->st.dense_ready) {
                    sd_stepper_dense(&s->st, tc, s->ynew);
                } else {
                    rc = take_step(s, tc - s->t, &err);
                    s->stats.evals_redo += s->st.last_evals;
                    if (rc) return rc;
                    s->st.t1 = tc;
                    ++s->stats.steps;
                }
                if (!finite_state(s->ynew, s->n)) return SD_ERR_NONFINITE;
                int stop = obs && obs->on_step && obs->on_step(obs->ctx, s, s->t, tc);
                if (s->dense_status != SD_OK) return s->dense_status;
                accept(s, tc);
                s->f0_valid = 0;
                if (stop) return SD_OK;
            }
            rc = fire_event(s, s->t, which, obs);
            if (rc) return ended(rc);
            continue;
        }

        int stop = obs && obs->on_step && obs->on_step(obs->ctx, s, s->t, t1);
        if (s->dense_status != SD_OK) return s->dense_status;
        accept(s, t1);
        /* FSAL: the last stage is f(t1, y1) for dopri5; rk4 computed it for
         * its dense output. */
        memcpy(s->f0, s->st.f_end, s->n * sizeof(double));
        s->f0_valid = 1;
        if (stop) return SD_OK;
        if (lands && is_time_event) {
            rc = fire_event(s, s->t, SD_EVENT_TIME, obs);
            if (rc) return ended(rc);
        }
    }
    return SD_OK;
}
