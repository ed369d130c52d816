/* classify.c — motion classification (spurdyn/classify.h): the TLE bands,
 * the closed-curve test on the Poincaré set (duplicates, greedy
 * nearest-neighbour tour grown at both ends, its gaps and self-crossings) and the period
 * detection for dim-strided points. */
#include "spurdyn/classify.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/solver.h"

sd_classify_options sd_classify_options_default(void)
{
    return (sd_classify_options){.k_sigma = 3.0, .tle_floor = 2e-3, .min_points = 64,
                                 .dup_tol = 1e-6, .dup_fraction = 0.01, .gap_factor = 8.0,
                                 .max_crossings = 0, .plane = {0, 1}};
}

int sd_classify_check(const sd_classify_options *o, size_t dim, char *err, size_t errlen)
{
    const char *bad = NULL;
    if (dim < 1) bad = "dim: 0 (allowed: >= 1)";
    else if (!(o->k_sigma >= 0.0) || !isfinite(o->k_sigma)) bad = "k_sigma: not a finite number >= 0";
    else if (!(o->tle_floor >= 0.0) || !isfinite(o->tle_floor)) bad = "tle_floor: not a finite number >= 0";
    else if (!(o->dup_tol >= 0.0) || !isfinite(o->dup_tol)) bad = "dup_tol: not a finite number >= 0";
    else if (!(o->dup_fraction >= 0.0 && o->dup_fraction <= 1.0)) bad = "dup_fraction: not in [0, 1]";
    else if (!(o->gap_factor >= 1.0) || !isfinite(o->gap_factor)) bad = "gap_factor: not a finite number >= 1";
    else if (o->min_points < 3) bad = "min_points: < 3 (allowed: >= 3)";
    else if (dim >= 2 && (o->plane[0] < 0 || o->plane[1] < 0 || (size_t)o->plane[0] >= dim ||
                          (size_t)o->plane[1] >= dim || o->plane[0] == o->plane[1]))
        bad = "plane: coordinates not two different indices in [0, dim)";
    if (bad) {
        if (err && errlen) snprintf(err, errlen, "classify option %s", bad);
        return SD_ERR_BADARG;
    }
    if (err && errlen) err[0] = '\0';
    return 0;
}

const char *sd_motion_name(sd_motion m)
{
    switch (m) {
    case SD_MOTION_PERIODIC: return "periodic";
    case SD_MOTION_QUASIPERIODIC: return "quasi-periodic";
    case SD_MOTION_CHAOTIC: return "chaotic";
    default: return "unresolved";
    }
}

const char *sd_motion_label(const sd_classify_result *c, char *buf, size_t n)
{
    if (c->motion == SD_MOTION_PERIODIC) snprintf(buf, n, "periodic-%d", c->period);
    else snprintf(buf, n, "%s", sd_motion_name(c->motion));
    return buf;
}

int sd_detect_period_strided(const double *pts, long n, size_t dim, int max_p, double tol)
{
    for (int p = 1; p <= max_p; ++p) {
        long need = 2L * max_p > p ? 2L * max_p : p;
        if (n < p + 1) return 0;
        long cmp = n - p < need ? n - p : need;
        if (cmp < p) continue; /* not enough points to confirm this period */
        int ok = 1;
        for (long i = n - cmp; i < n && ok; ++i) {
            const double *a = pts + dim * (size_t)i, *b = pts + dim * (size_t)(i - p);
            double s = 1.0;
            for (size_t k = 0; k < dim; ++k) s += fabs(a[k]);
            double scale = tol * s;
            for (size_t k = 0; k < dim && ok; ++k)
                if (fabs(a[k] - b[k]) > scale) ok = 0;
        }
        if (ok) return p;
    }
    return 0;
}

/* ----- closed-curve test -------------------------------------------------- */

static double dist2(const double *q, size_t dim, size_t i, size_t j)
{
    double s = 0.0;
    for (size_t k = 0; k < dim; ++k) {
        double d = q[i * dim + k] - q[j * dim + k];
        s += d * d;
    }
    return s;
}

static double orient(const double *a, const double *b, const double *c)
{
    return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

/* Proper intersection (interiors cross) of segments ab and cd. */
static int crosses(const double *a, const double *b, const double *c, const double *d)
{
    if (fmax(a[0], b[0]) < fmin(c[0], d[0]) || fmax(c[0], d[0]) < fmin(a[0], b[0]) ||
        fmax(a[1], b[1]) < fmin(c[1], d[1]) || fmax(c[1], d[1]) < fmin(a[1], b[1]))
        return 0;
    double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
    return ((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0));
}

int sd_curve_test(const double *pts, size_t n, size_t dim, const sd_classify_options *o, sd_curve_stats *st)
{
    *st = (sd_curve_stats){.gap_ratio = NAN, .reason = "not tested"};
    if (sd_classify_check(o, dim, NULL, 0)) return SD_ERR_BADARG;
    size_t m = n < SD_CURVE_MAX_POINTS ? n : SD_CURVE_MAX_POINTS;
    const double *p = pts + (n - m) * dim;
    st->points = m;
    if (m < o->min_points || dim < 2) {
        st->reason = dim < 2 ? "fewer than two coordinates" : "too few points";
        return 0;
    }
    /* Scale each coordinate by its range; keep those with a range. */
    size_t nk = 0, *keep = malloc(dim * sizeof *keep);
    double *lo = malloc(2 * dim * sizeof *lo), *range = lo ? lo + dim : NULL;
    double *q = NULL;
    size_t *tour = NULL;
    unsigned char *used = NULL;
    int rc = SD_ERR_NOMEM;
    if (!keep || !lo) goto done;
    rc = 0;
    for (size_t k = 0; k < dim; ++k) {
        double a = INFINITY, b = -INFINITY;
        for (size_t i = 0; i < m; ++i) {
            a = fmin(a, p[i * dim + k]);
            b = fmax(b, p[i * dim + k]);
        }
        if (!isfinite(a) || !isfinite(b)) {
            st->reason = "non-finite points";
            goto done;
        }
        if (b > a) {
            keep[nk] = k;
            lo[nk] = a;
            range[nk++] = b - a;
        }
    }
    if (nk < 2) {
        st->reason = "the points span fewer than two coordinates";
        goto done;
    }
    /* The crossing plane, scaled, or dropped when a plane coordinate has no range. */
    int pk[2] = {-1, -1};
    for (size_t j = 0; j < nk; ++j)
        for (int c = 0; c < 2; ++c)
            if (keep[j] == (size_t)o->plane[c]) pk[c] = (int)j;
    q = malloc(m * nk * sizeof *q);
    tour = malloc(2 * m * sizeof *tour);
    used = calloc(m, 1);
    if (!q || !tour || !used) {
        rc = SD_ERR_NOMEM;
        goto done;
    }
    for (size_t i = 0; i < m; ++i)
        for (size_t j = 0; j < nk; ++j) q[i * nk + j] = (p[i * dim + keep[j]] - lo[j]) / range[j];
    double total = 0.0, longest = 0.0;
    /* (b) coincident points. */
    double dup2 = o->dup_tol * o->dup_tol;
    for (size_t i = 0; i < m; ++i)
        for (size_t j = 0; j < m; ++j)
            if (j != i && dist2(q, nk, i, j) <= dup2) {
                st->duplicates++;
                break;
            }
    if ((double)st->duplicates > o->dup_fraction * (double)m) {
        st->reason = "a finite set (coincident points)";
        goto done;
    }
    /* (c) the greedy nearest-neighbour path grown at both ends, closed. */
    {
        size_t head = m, tail = m; /* tour2[head .. tail] of 2m slots, the start in the middle */
        tour[head] = 0;
        used[0] = 1;
        for (size_t s = 1; s < m; ++s) {
            size_t bh = 0, bt = 0;
            double dh = INFINITY, dt = INFINITY;
            for (size_t j = 0; j < m; ++j)
                if (!used[j]) {
                    double d = dist2(q, nk, tour[head], j);
                    if (d < dh) dh = d, bh = j;
                    d = dist2(q, nk, tour[tail], j);
                    if (d < dt) dt = d, bt = j;
                }
            size_t add = dh <= dt ? bh : bt;
            if (dh <= dt) tour[--head] = add;
            else tour[++tail] = add;
            used[add] = 1;
            double e = sqrt(dh <= dt ? dh : dt);
            total += e;
            longest = fmax(longest, e);
        }
        memmove(tour, tour + head, m * sizeof *tour);
    }
    double close = sqrt(dist2(q, nk, tour[m - 1], tour[0]));
    total += close;
    longest = fmax(longest, close);
    st->gap_ratio = total > 0.0 ? longest / (total / (double)m) : INFINITY;
    if (!(st->gap_ratio <= o->gap_factor)) {
        st->reason = "the nearest-neighbour tour has a large gap";
        goto done;
    }
    /* (d) self-crossings in the plane. */
    if (pk[0] >= 0 && pk[1] >= 0) {
        for (size_t i = 0; i < m && st->crossings <= o->max_crossings; ++i) {
            double a[2], b[2];
            size_t ia = tour[i], ib = tour[(i + 1) % m];
            a[0] = q[ia * nk + (size_t)pk[0]], a[1] = q[ia * nk + (size_t)pk[1]];
            b[0] = q[ib * nk + (size_t)pk[0]], b[1] = q[ib * nk + (size_t)pk[1]];
            for (size_t j = i + 2; j < m; ++j) {
                if (i == 0 && j == m - 1) continue; /* adjacent through the closing edge */
                double c[2], d[2];
                size_t ic = tour[j], id = tour[(j + 1) % m];
                c[0] = q[ic * nk + (size_t)pk[0]], c[1] = q[ic * nk + (size_t)pk[1]];
                d[0] = q[id * nk + (size_t)pk[0]], d[1] = q[id * nk + (size_t)pk[1]];
                st->crossings += (size_t)crosses(a, b, c, d);
            }
        }
        if (st->crossings > o->max_crossings) {
            st->reason = "the nearest-neighbour tour crosses itself";
            goto done;
        }
    }
    st->pass = 1;
    st->reason = "";
done:
    free(keep);
    free(lo);
    free(q);
    free(tour);
    free(used);
    return rc;
}

/* ----- the classification ------------------------------------------------- */

int sd_classify(int period, double tle, double tle_error, const double *pts, size_t n, size_t dim,
                const sd_classify_options *o, sd_classify_result *out)
{
    *out = (sd_classify_result){.curve = {.gap_ratio = NAN, .reason = "not tested"}, .band = NAN};
    if (sd_classify_check(o, dim, NULL, 0)) return SD_ERR_BADARG;
    if (period > 0) {
        out->motion = SD_MOTION_PERIODIC;
        out->period = period;
        return 0;
    }
    out->motion = SD_MOTION_UNRESOLVED;
    if (!isfinite(tle) || !isfinite(tle_error) || tle_error < 0.0) return 0;
    out->band = fmax(o->k_sigma * tle_error, o->tle_floor);
    if (tle > out->band) {
        out->motion = SD_MOTION_CHAOTIC;
        return 0;
    }
    if (tle < -out->band) return 0;
    int rc = sd_curve_test(pts, n, dim, o, &out->curve);
    if (rc) return rc;
    if (out->curve.pass) out->motion = SD_MOTION_QUASIPERIODIC;
    return 0;
}
