/* ste.c — a static transmission error over the mesh cycle as a
 * least-squares truncated Fourier series (smooth second derivative for
 * Eq 36's -e'' excitation), from samples or from a CSV table. */
#include "spurdyn/ste.h"

#include "../util/csv_rows.h"
#include "../util/err.h"

#include <gsl/gsl_multifit.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static const double SD_2PI = 6.28318530717958647692;

struct sd_ste_fit {
    size_t nh;
    double a0;
    double a[SD_STE_MAX_FIT_HARMONICS], b[SD_STE_MAX_FIT_HARMONICS];
    double residual;
    double lo, hi;
};

double sd_ste_fit_eval(const sd_ste_fit *f, double s, double *d1, double *d2)
{
    /* cos/sin of j theta by rotation, as the Fourier stiffness does */
    double th = SD_2PI * (s - floor(s)), c1 = cos(th), s1 = sin(th);
    double cj = c1, sj = s1, v = f->a0, dv = 0.0, ddv = 0.0;
    for (size_t j = 0; j < f->nh; ++j) {
        double w = SD_2PI * (double)(j + 1);
        double t = f->a[j] * cj + f->b[j] * sj;
        v += t;
        dv += w * (f->b[j] * cj - f->a[j] * sj);
        ddv -= w * w * t;
        double cn = cj * c1 - sj * s1;
        sj = sj * c1 + cj * s1;
        cj = cn;
    }
    if (d1) *d1 = dv;
    if (d2) *d2 = ddv;
    return v;
}

sd_ste_fit *sd_ste_fit_samples(const double *s, const double *e, size_t n, size_t harmonics, char *err,
                               size_t errlen)
{
    if (harmonics < 1 || harmonics > SD_STE_MAX_FIT_HARMONICS)
        return sd_err_null(err, errlen, "%zu STE harmonics (allowed: 1 to %d)", harmonics,
                           SD_STE_MAX_FIT_HARMONICS);
    size_t p = 2 * harmonics + 1;
    if (n < p)
        return sd_err_null(err, errlen, "%zu STE harmonics need at least %zu distinct phases, found %zu (allowed: harmonics <= %zu)",
                           harmonics, p, n, n >= 3 ? (n - 1) / 2 : 0);
    sd_ste_fit *f = calloc(1, sizeof *f);
    gsl_matrix *X = gsl_matrix_alloc(n, p), *cov = gsl_matrix_alloc(p, p);
    gsl_vector *y = gsl_vector_alloc(n), *c = gsl_vector_alloc(p);
    gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(n, p);
    double chisq;
    size_t rank;
    int ok = 0;
    if (!(f && X && cov && y && c && w)) {
        sd_err(err, errlen, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < n; ++i) {
        gsl_matrix_set(X, i, 0, 1.0);
        for (size_t j = 1; j <= harmonics; ++j) {
            double th = SD_2PI * (double)j * s[i];
            gsl_matrix_set(X, i, 2 * j - 1, cos(th));
            gsl_matrix_set(X, i, 2 * j, sin(th));
        }
        gsl_vector_set(y, i, e[i]);
    }
    /* SVD-based: a phase set that cannot resolve N harmonics shows up
     * as a rank deficiency instead of a silently huge coefficient. */
    if (gsl_multifit_linear_tsvd(X, y, 1e-12, c, cov, &chisq, &rank, w) != 0) {
        sd_err(err, errlen, "STE Fourier fit failed");
        goto done;
    }
    if (rank < p) {
        sd_err(err, errlen, "the table's phases cannot resolve %zu STE harmonics (rank %zu of %zu; allowed: fewer harmonics)",
               harmonics, rank, p);
        goto done;
    }
    f->nh = harmonics;
    f->a0 = gsl_vector_get(c, 0);
    for (size_t j = 0; j < harmonics; ++j) {
        f->a[j] = gsl_vector_get(c, 2 * j + 1);
        f->b[j] = gsl_vector_get(c, 2 * j + 2);
    }
    double ss = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double d = sd_ste_fit_eval(f, s[i], NULL, NULL) - e[i];
        ss += d * d;
    }
    f->residual = sqrt(ss / (double)n);
    f->lo = INFINITY;
    f->hi = -INFINITY;
    size_t m = 64 * harmonics;
    for (size_t i = 0; i < m; ++i) {
        double v = sd_ste_fit_eval(f, (double)i / (double)m, NULL, NULL);
        f->lo = fmin(f->lo, v);
        f->hi = fmax(f->hi, v);
    }
    ok = 1;
done:
    gsl_multifit_linear_free(w);
    gsl_vector_free(c);
    gsl_vector_free(y);
    gsl_matrix_free(cov);
    gsl_matrix_free(X);
    if (ok) return f;
    free(f);
    return NULL;
}

/* The value checks of the table's rows, in file order; e is converted to m. */
static int table_check(sd_csv_rows *r, char *err, size_t errlen)
{
    if (sd_csv_rows_enough(r, "e", err, errlen)) return 1;
    size_t n = r->n;
    double emax = 0.0;
    for (size_t i = 0; i < n; ++i) {
        double s = r->a[i], e = r->b[i];
        if (sd_csv_rows_phase(r, i, err, errlen)) return 1;
        if (!isfinite(e))
            return sd_err(err, errlen, "%s:%zu: STE e = %g must be finite (allowed: a number in um)", r->path,
                          r->line[i], e);
        if (i && !(s > r->a[i - 1]))
            return sd_err(err, errlen, "%s:%zu: phase s = %g not above the previous row's %g (allowed: strictly increasing s; an STE has no jumps)",
                          r->path, r->line[i], s, r->a[i - 1]);
        emax = fmax(emax, fabs(e));
        r->b[i] = e * 1e-6; /* um -> m */
    }
    if (sd_csv_rows_ends(r, err, errlen)) return 1;
    if (fabs(r->b[0] - r->b[n - 1]) > 1e-9 * emax * 1e-6)
        return sd_err(err, errlen, "%s:%zu: e(1) = %.10g um differs from e(0) = %.10g um (line %zu); the cycle must close",
                      r->path, r->line[n - 1], r->b[n - 1] * 1e6, r->b[0] * 1e6, r->line[0]);
    return 0;
}

sd_ste_fit *sd_ste_fit_read(const char *path, size_t harmonics, char *err, size_t errlen)
{
    if (!path || !path[0]) return sd_err_null(err, errlen, "STE table: no file given");
    sd_csv_rows r;
    if (sd_csv_rows_read(path, "s, e", &r, err, errlen)) return NULL;
    sd_ste_fit *f = NULL;
    if (!table_check(&r, err, errlen)) {
        char why[200] = "";
        f = sd_ste_fit_samples(r.a, r.b, r.n - 1, harmonics, why, sizeof why);
        if (!f) sd_err(err, errlen, "%s:%zu: %s", path, r.line[r.n - 1], why);
    }
    sd_csv_rows_free(&r);
    return f;
}

void sd_ste_fit_free(sd_ste_fit *f) { free(f); }
size_t sd_ste_fit_harmonics(const sd_ste_fit *f) { return f->nh; }
double sd_ste_fit_residual(const sd_ste_fit *f) { return f->residual; }

void sd_ste_fit_range(const sd_ste_fit *f, double *min, double *max)
{
    if (min) *min = f->lo;
    if (max) *max = f->hi;
}
