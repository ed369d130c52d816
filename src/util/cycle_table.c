/* cycle_table.c — piecewise Chebyshev tabulation of mesh-cycle functions.
 *
 * Each segment between breakpoints gets its own Chebyshev interpolant on
 * first-kind nodes (which never touch the segment ends, so a function with
 * jumps at the breakpoints is sampled on the correct side). The degree is
 * doubled until the trailing coefficients and a check at off-node points
 * both fall below the tolerance.
 */
#include "spurdyn/cycle_table.h"

#include "phase.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MIN_DEGREE 8
#define MAX_DEGREE 512

typedef struct {
    double lo, hi;      /* segment [lo, hi), hi may exceed 1 for the wrap segment */
    size_t n;           /* number of coefficients */
    double *c;          /* Chebyshev coefficients of f */
    double *dc;         /* coefficients of df/dt (t in [-1, 1]) */
} segment;

struct sd_cycle_table {
    size_t nseg;
    segment *seg;
    double first_break;  /* lo of segment 0 */
    double *storage;
};

static double clenshaw(const double *c, size_t n, double t)
{
    double b1 = 0.0, b2 = 0.0, t2 = 2.0 * t;
    for (size_t k = n; k-- > 1;) {
        double b0 = c[k] + t2 * b1 - b2;
        b2 = b1;
        b1 = b0;
    }
    return c[0] + t * b1 - b2;
}

/* Coefficients of the degree-(n-1) interpolant at the n first-kind nodes. */
static void chebyshev_fit(sd_cycle_fn f, void *params, double lo, double hi, size_t n,
                          double *c, double *fx)
{
    double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    for (size_t j = 0; j < n; ++j) {
        double t = cos(M_PI * (j + 0.5) / (double)n);
        fx[j] = f(sd_phase(mid + half * t), params);
    }
    for (size_t k = 0; k < n; ++k) {
        double sum = 0.0;
        for (size_t j = 0; j < n; ++j)
            sum += fx[j] * cos(M_PI * (double)k * (j + 0.5) / (double)n);
        c[k] = sum * 2.0 / (double)n;
    }
    c[0] *= 0.5;
}

/* d/dt of sum c_k T_k: the standard backward recurrence. */
static void chebyshev_derivative(const double *c, size_t n, double *dc)
{
    dc[n - 1] = 0.0;
    if (n == 1) return;
    dc[n - 2] = 2.0 * (double)(n - 1) * c[n - 1];
    for (size_t k = n - 2; k-- > 0;) dc[k] = dc[k + 2] + 2.0 * (double)(k + 1) * c[k + 1];
    dc[0] *= 0.5;
}

static void set_err(char *err, size_t errlen, const char *msg, double lo, double hi)
{
    if (err && errlen) snprintf(err, errlen, "%s on mesh-phase segment [%.6g, %.6g)", msg, lo, hi);
}

sd_cycle_table *sd_cycle_table_alloc(sd_cycle_fn f, void *params, const double *breaks,
                                     size_t nbreaks, double tol, char *err, size_t errlen)
{
    size_t nseg = nbreaks ? nbreaks : 1;
    for (size_t i = 0; i < nbreaks; ++i)
        if (!(breaks[i] >= 0.0 && breaks[i] < 1.0) || (i && !(breaks[i] > breaks[i - 1]))) {
            set_err(err, errlen, "breakpoints must be sorted, distinct and in [0, 1)", 0, 1);
            return NULL;
        }
    sd_cycle_table *t = calloc(1, sizeof *t);
    if (!t) return NULL;
    segment *seg = t->seg = calloc(nseg, sizeof *seg);
    double *fx = malloc(MAX_DEGREE * sizeof *fx);
    double *c = malloc(MAX_DEGREE * sizeof *c);
    int ok = seg && fx && c;
    t->nseg = nseg;
    for (size_t i = 0; ok && i < nseg; ++i) {
        seg[i].lo = nbreaks ? breaks[i] : 0.0;
        seg[i].hi = nbreaks ? (i + 1 < nbreaks ? breaks[i + 1] : breaks[0] + 1.0) : 1.0;
    }
    t->first_break = ok ? seg[0].lo : 0.0;

    /* Scale of the tolerance: the largest |f| at a coarse sampling. */
    double scale = 0.0;
    for (int j = 0; ok && j < 257; ++j) {
        double s = (j + 0.37) / 257.0;
        double v = fabs(f(s, params));
        if (!isfinite(v)) {
            set_err(err, errlen, "function is not finite", s, s);
            ok = 0;
        }
        if (v > scale) scale = v;
    }
    if (scale == 0.0) scale = 1.0;
    double abstol = tol * scale;

    /* Fit each segment, appending the coefficients of f and of df/dt to
     * storage; the segments point into it once it has stopped moving. */
    size_t total = 0;
    for (size_t i = 0; i < nseg && ok; ++i) {
        for (size_t n = MIN_DEGREE;; n *= 2) {
            chebyshev_fit(f, params, seg[i].lo, seg[i].hi, n, c, fx);
            double tail = fabs(c[n - 1]) + fabs(c[n - 2]) + fabs(c[n - 3]);
            double check = 0.0;
            if (tail <= abstol) {
                double mid = 0.5 * (seg[i].lo + seg[i].hi), half = 0.5 * (seg[i].hi - seg[i].lo);
                for (int j = 0; j < 7; ++j) {
                    double tt = -0.97 + 1.94 * (j + 0.29) / 7.0;
                    double e = fabs(clenshaw(c, n, tt) - f(sd_phase(mid + half * tt), params));
                    if (e > check) check = e;
                }
            }
            if (tail <= abstol && check <= 10.0 * abstol) {
                /* Trim trailing coefficients that are negligible. */
                size_t m = n;
                while (m > 1 && fabs(c[m - 1]) <= 0.01 * abstol) --m;
                double *grown = realloc(t->storage, (total + 2 * m) * sizeof *grown);
                ok = grown != NULL;
                if (ok) {
                    t->storage = grown;
                    memcpy(grown + total, c, m * sizeof *c);
                    chebyshev_derivative(grown + total, m, grown + total + m);
                    seg[i].n = m;
                    total += 2 * m;
                }
                break;
            }
            if (n * 2 > MAX_DEGREE) {
                set_err(err, errlen, "Chebyshev fit did not converge (function not smooth between breakpoints?)",
                        seg[i].lo, seg[i].hi);
                ok = 0;
                break;
            }
        }
    }
    double *p = t->storage;
    for (size_t i = 0; ok && i < nseg; ++i) {
        seg[i].c = p;
        seg[i].dc = p + seg[i].n;
        p += 2 * seg[i].n;
    }
    free(fx);
    free(c);
    if (ok) return t;
    sd_cycle_table_free(t);
    return NULL;
}

void sd_cycle_table_free(sd_cycle_table *t)
{
    if (!t) return;
    free(t->storage);
    free(t->seg);
    free(t);
}

/* Segment index and the phase shifted into that segment's [lo, hi). */
static size_t locate(const sd_cycle_table *t, double s, double *shifted)
{
    double r = sd_phase(s);
    if (r < t->first_break) r += 1.0;
    size_t i = 0;
    while (i + 1 < t->nseg && r >= t->seg[i + 1].lo) ++i;
    *shifted = r;
    return i;
}

double sd_cycle_table_eval_in(const sd_cycle_table *t, size_t seg, double s)
{
    const segment *g = &t->seg[seg];
    return clenshaw(g->c, g->n, (2.0 * s - g->lo - g->hi) / (g->hi - g->lo));
}

double sd_cycle_table_eval(const sd_cycle_table *t, double s)
{
    double r;
    size_t i = locate(t, s, &r);
    return sd_cycle_table_eval_in(t, i, r);
}

double sd_cycle_table_eval_deriv(const sd_cycle_table *t, double s, double *dfds)
{
    double r;
    const segment *g = &t->seg[locate(t, s, &r)];
    double u = (2.0 * r - g->lo - g->hi) / (g->hi - g->lo);
    *dfds = clenshaw(g->dc, g->n, u) * 2.0 / (g->hi - g->lo);
    return clenshaw(g->c, g->n, u);
}

size_t sd_cycle_table_nsegments(const sd_cycle_table *t) { return t->nseg; }

double sd_cycle_table_mean(const sd_cycle_table *t)
{
    double total = 0.0;
    for (size_t i = 0; i < t->nseg; ++i) {
        const segment *g = &t->seg[i];
        double integral = 0.0;
        for (size_t k = 0; k < g->n; k += 2)
            integral += g->c[k] * 2.0 / (1.0 - (double)(k * k));
        total += integral * 0.5 * (g->hi - g->lo);
    }
    return total;
}

void sd_cycle_table_range(const sd_cycle_table *t, double *fmin, double *fmax)
{
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < t->nseg; ++i) {
        const segment *g = &t->seg[i];
        for (int j = 0; j <= 400; ++j) {
            double v = clenshaw(g->c, g->n, -1.0 + 2.0 * j / 400.0);
            if (v < lo) lo = v;
            if (v > hi) hi = v;
        }
    }
    if (fmin) *fmin = lo;
    if (fmax) *fmax = hi;
}

size_t sd_cycle_table_segment(const sd_cycle_table *t, double s, double *lo, double *hi)
{
    double r;
    size_t i = locate(t, s, &r);
    if (lo) *lo = t->seg[i].lo;
    if (hi) *hi = t->seg[i].hi;
    return i;
}
