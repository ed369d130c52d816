/* stiffness.c — the sd_stiffness object: one mesh-stiffness model (PE,
 * rectangular, Fourier, user table) prepared once at alloc time so that
 * evaluation is a table lookup with no allocation and no shared mutable
 * state. Also the value checks of the SD_STIFFNESS_TABLE CSV (the file is
 * read by src/util/csv_rows.c). */
#include "spurdyn/stiffness.h"

#include "spurdyn/cycle_table.h"

#include "../util/csv_rows.h"
#include "../util/err.h"
#include "../util/phase.h"

#include <math.h>
#include <stdlib.h>

#include <gsl/gsl_integration.h>

static const double SD_2PI = 6.28318530717958647692;

struct sd_stiffness {
    sd_stiffness_model model;
    double k_mean;            /* physical scale [N/m] */
    double min, max;          /* dimensionless extremes */
    /* PE */
    sd_cycle_table *pe;       /* physical PE curve [N/m] */
    double inv_pe_mean;
    /* RECTANGULAR */
    double eps1, k_single, k_double;
    /* FOURIER */
    size_t nh;
    double amp[SD_STIFFNESS_MAX_HARMONICS];
    double cph[SD_STIFFNESS_MAX_HARMONICS], sph[SD_STIFFNESS_MAX_HARMONICS];
    /* TABLE (dimensionless values) and the jump list of every model */
    size_t n;
    double *ts, *tk;
    size_t nbreaks;
    double *breaks;
};

typedef struct {
    const sd_geometry *g;
    const sd_pe_options *opt;
} pe_params;

static double pe_fn(double s, void *params)
{
    const pe_params *p = params;
    return sd_stiffness_mesh_direct(p->g, p->opt, s);
}

/* The jumps of the PE and rectangular models: where the second pair
 * enters (s = 0) and leaves (s = eps - 1). */
static int set_breaks(sd_stiffness *k, double eps1, char *err, size_t errlen)
{
    if (!(k->breaks = malloc(2 * sizeof *k->breaks))) return sd_err(err, errlen, "out of memory");
    k->breaks[0] = 0.0;
    k->breaks[1] = eps1;
    k->nbreaks = 2;
    return 0;
}

/* Probes both zone ends: an invalid option fails here with a clear message
 * instead of as a non-finite sample inside the table fit or the mean. */
static int pe_undefined(const sd_stiffness_spec *spec, const sd_geometry *g, char *err, size_t errlen)
{
    if (isfinite(sd_stiffness_mesh_direct(g, &spec->pe, 0.0)) &&
        isfinite(sd_stiffness_mesh_direct(g, &spec->pe, 0.999)))
        return 0;
    return sd_err(err, errlen, "potential-energy stiffness undefined (bore radius must be below the root radius)");
}

static int build_pe(sd_stiffness *k, const sd_stiffness_spec *spec, const sd_geometry *g, char *err,
                    size_t errlen)
{
    pe_params par = {g, &spec->pe};
    if (pe_undefined(spec, g, err, errlen)) return 1;
    double breaks[2] = {0.0, g->contact_ratio - 1.0};
    double tol = spec->tol > 0.0 ? spec->tol : 1e-12;
    char cerr[160] = "";
    k->pe = sd_cycle_table_alloc(pe_fn, &par, breaks, 2, tol, cerr, sizeof cerr);
    if (!k->pe)
        return sd_err(err, errlen, "stiffness tabulation failed: %s", cerr[0] ? cerr : "out of memory");
    double ref = sd_cycle_table_mean(k->pe), lo, hi;
    if (spec->norm == SD_STIFFNESS_NORM_MAXIMUM) {
        sd_cycle_table_range(k->pe, &lo, &ref);
    } else if (spec->norm == SD_STIFFNESS_NORM_SINGLE_PAIR) {
        /* Midpoint rule over [eps - 1, 1]: the single-pair curve is smooth,
         * 4096 nodes put the mean far below the table tolerance's effect. */
        double a = breaks[1], w = (1.0 - a) / 4096.0, sum = 0.0;
        for (int i = 0; i < 4096; ++i) sum += sd_cycle_table_eval(k->pe, a + (i + 0.5) * w);
        ref = sum / 4096.0;
    }
    k->inv_pe_mean = 1.0 / ref;
    k->k_mean = ref;
    sd_cycle_table_range(k->pe, &lo, &hi);
    k->min = lo * k->inv_pe_mean;
    k->max = hi * k->inv_pe_mean;
    return set_breaks(k, breaks[1], err, errlen);
}

/* The physical scale of the rectangular and Fourier models: the given
 * mean (spec->mean), else the PE mesh stiffness's mean over the cycle,
 * without tabulating the whole cycle. The mesh stiffness is the sum of the
 * pairs in contact, and a pair meshes for contact_ratio base pitches of
 * which the cycle is one, so its mean is the integral of one pair's
 * stiffness over its whole engagement, eta_A to eta_A + contact_ratio:
 * Gauss-Legendre there, on a function smooth along the engagement (the
 * mesh stiffness jumps; a pair's does not). 20 pair energies; the two
 * zones of the mesh stiffness with 12 nodes each took 36. On the Table 1
 * pair and three variants (base-circle beam, profile shift 0.4, 40 / 90
 * teeth): within 1.6e-16 relative of 64 nodes on the engagement and 6e-16
 * of 64 on each zone (tests/test_stiffness.c), where the zones with 12
 * were within 7.3e-16 of the first; 16 nodes give up to 5e-14, 8 give
 * 3e-9. The worst case seen: a 12-tooth pinion with profile shift 0.5
 * (nearly pointed tip), 4.2e-12 against 128 nodes (the zones: 2.1e-13). */
#define PE_MEAN_NODES 20
static int pe_mean_only(sd_stiffness *k, const sd_stiffness_spec *spec, const sd_geometry *g, char *err,
                        size_t errlen)
{
    if (spec->mean != 0.0) {
        /* Given (stiffness.mean): no PE integral. */
        if (!(isfinite(spec->mean) && spec->mean > 0.0))
            return sd_err(err, errlen, "mean stiffness %g N/m must be positive and finite", spec->mean);
        k->inv_pe_mean = 1.0 / spec->mean;
        k->k_mean = spec->mean;
        return 0;
    }
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(PE_MEAN_NODES);
    if (!t) return sd_err(err, errlen, "out of memory");
    double from = g->eta_A[SD_FLANK_DRIVE], mean = 0.0;
    for (size_t i = 0; i < PE_MEAN_NODES; ++i) {
        double eta, w;
        sd_pair_stiffness p;
        gsl_integration_glfixed_point(from, from + g->contact_ratio, i, &eta, &w, t);
        mean += sd_stiffness_pair(g, &spec->pe, eta, &p) ? NAN : w * p.k_total;
    }
    gsl_integration_glfixed_table_free(t);
    /* A pair without PE stiffness: pe_undefined's message says why (its
     * check first would cost three pair energies every time). */
    if (!isfinite(mean) && pe_undefined(spec, g, err, errlen)) return 1;
    if (!(isfinite(mean) && mean > 0.0))
        return sd_err(err, errlen, "potential-energy stiffness: mean %g is not positive", mean);
    k->inv_pe_mean = 1.0 / mean;
    k->k_mean = mean;
    return 0;
}

/* ---- CSV table ---------------------------------------------------------- */

/* The value checks of the table's rows, in file order. */
static int table_check(const sd_csv_rows *r, char *err, size_t errlen)
{
    const double *ts = r->a, *tk = r->b;
    size_t n = r->n;
    for (size_t i = 0; i < n; ++i) {
        double s = ts[i], v = tk[i];
        if (sd_csv_rows_phase(r, i, err, errlen)) return 1;
        if (!isfinite(v) || v <= 0.0)
            return sd_err(err, errlen, "%s:%zu: stiffness k = %g must be positive and finite", r->path, r->line[i], v);
        if (i && s < ts[i - 1])
            return sd_err(err, errlen, "%s:%zu: phase s = %g below the previous row's %g (rows must be sorted)",
                          r->path, r->line[i], s, ts[i - 1]);
        if (i >= 2 && s == ts[i - 1] && s == ts[i - 2])
            return sd_err(err, errlen, "%s:%zu: third row at s = %g (a jump takes exactly two rows)", r->path,
                          r->line[i], s);
    }
    if (sd_csv_rows_enough(r, "k", err, errlen) || sd_csv_rows_ends(r, err, errlen)) return 1;
    if (ts[n - 2] == 1.0)
        return sd_err(err, errlen, "%s:%zu: jump at s = 1; write it at s = 0 (the cycle is periodic)", r->path,
                      r->line[n - 1]);
    if (fabs(tk[0] - tk[n - 1]) > 1e-9 * fmax(fabs(tk[0]), fabs(tk[n - 1])))
        return sd_err(err, errlen, "%s:%zu: k(1) = %.10g differs from k(0) = %.10g (line %zu); the cycle must close",
                      r->path, r->line[n - 1], tk[n - 1], tk[0], r->line[0]);
    return 0;
}

static int build_table(sd_stiffness *k, const char *path, char *err, size_t errlen)
{
    if (!path) return sd_err(err, errlen, "stiffness table: no file given");
    sd_csv_rows r;
    if (sd_csv_rows_read(path, "s, k", &r, err, errlen)) return 1;
    size_t n = r.n;
    double *ts = r.a, *tk = r.b;
    int rc = 1;
    if (table_check(&r, err, errlen)) goto done;
    /* Exact mean of the piecewise-linear curve; jumps have zero width. */
    double area = 0.0, lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i + 1 < n; ++i) area += 0.5 * (ts[i + 1] - ts[i]) * (tk[i] + tk[i + 1]);
    if (!(k->breaks = malloc(n * sizeof *k->breaks))) { /* fewer than n jumps */
        sd_err(err, errlen, "%s: out of memory", path);
        goto done;
    }
    for (size_t i = 0; i < n; ++i) {
        lo = fmin(lo, tk[i]);
        hi = fmax(hi, tk[i]);
        if (i + 1 < n && ts[i + 1] == ts[i]) k->breaks[k->nbreaks++] = ts[i];
    }
    k->k_mean = area;
    for (size_t i = 0; i < n; ++i) tk[i] /= area;
    k->min = lo / area;
    k->max = hi / area;
    k->n = n;
    k->ts = ts;
    k->tk = tk;
    r.a = r.b = NULL; /* now owned by k */
    rc = 0;
done:
    sd_csv_rows_free(&r);
    return rc;
}

/* ---- construction ------------------------------------------------------- */

static void fourier_eval(const sd_stiffness *k, double s, double *v, double *dv)
{
    /* cos/sin of j*theta by rotation: one sincos pair instead of 2n */
    double th = SD_2PI * s, c1 = cos(th), s1 = sin(th);
    double cj = c1, sj = s1, val = 1.0, der = 0.0;
    for (size_t j = 0; j < k->nh; ++j) {
        double cosj = cj * k->cph[j] - sj * k->sph[j]; /* cos(j th + phi_j) */
        double sinj = sj * k->cph[j] + cj * k->sph[j];
        val -= k->amp[j] * cosj;
        der += k->amp[j] * SD_2PI * (double)(j + 1) * sinj;
        double cn = cj * c1 - sj * s1;
        sj = sj * c1 + cj * s1;
        cj = cn;
    }
    *v = val;
    if (dv) *dv = der;
}

static int build_rectangular(sd_stiffness *k, const sd_stiffness_spec *spec, const sd_geometry *g, char *err,
                             size_t errlen)
{
    double r = spec->ratio;
    if (!(isfinite(r) && r >= 1.0))
        return sd_err(err, errlen, "rectangular stiffness: ratio k_double/k_single = %g must be >= 1", r);
    if (pe_mean_only(k, spec, g, err, errlen)) return 1;
    k->eps1 = g->contact_ratio - 1.0;
    /* mean = (eps-1) r k_s + (2-eps) k_s = 1 */
    k->k_single = 1.0 / (k->eps1 * r + 2.0 - g->contact_ratio);
    k->k_double = r * k->k_single;
    k->min = k->k_single;
    k->max = k->k_double;
    return set_breaks(k, k->eps1, err, errlen);
}

static int build_fourier(sd_stiffness *k, const sd_stiffness_spec *spec, const sd_geometry *g, char *err,
                         size_t errlen)
{
    if (spec->nharmonics < 1 || spec->nharmonics > SD_STIFFNESS_MAX_HARMONICS)
        return sd_err(err, errlen, "Fourier stiffness: %zu harmonics, need 1..%d", spec->nharmonics,
                      SD_STIFFNESS_MAX_HARMONICS);
    double sum = 0.0;
    for (size_t j = 0; j < spec->nharmonics; ++j) {
        if (!isfinite(spec->amplitude[j]) || !isfinite(spec->phase[j]))
            return sd_err(err, errlen, "Fourier stiffness: harmonic %zu is not finite", j + 1);
        sum += fabs(spec->amplitude[j]);
        k->amp[j] = spec->amplitude[j];
        k->cph[j] = cos(spec->phase[j]);
        k->sph[j] = sin(spec->phase[j]);
    }
    if (!(sum < 1.0))
        return sd_err(err, errlen, "Fourier stiffness: sum |k_j| = %g must be < 1 so that k stays positive (allowed: sum of |amplitudes| < 1)", sum);
    k->nh = spec->nharmonics;
    if (pe_mean_only(k, spec, g, err, errlen)) return 1;
    k->min = INFINITY;
    k->max = -INFINITY;
    for (int i = 0; i < 16384; ++i) {
        double v;
        fourier_eval(k, i / 16384.0, &v, NULL);
        k->min = fmin(k->min, v);
        k->max = fmax(k->max, v);
    }
    return 0;
}

sd_stiffness *sd_stiffness_alloc(const sd_stiffness_spec *spec, const sd_geometry *g, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (!spec) return sd_err_null(err, errlen, "no stiffness spec");
    sd_stiffness *k = calloc(1, sizeof *k);
    if (!k) return sd_err_null(err, errlen, "out of memory");
    k->model = spec->model;
    int rc;
    if (spec->model != SD_STIFFNESS_TABLE && !g)
        rc = sd_err(err, errlen, "stiffness model needs the gear geometry");
    else if (spec->model == SD_STIFFNESS_PE)
        rc = build_pe(k, spec, g, err, errlen);
    else if (spec->model == SD_STIFFNESS_RECTANGULAR)
        rc = build_rectangular(k, spec, g, err, errlen);
    else if (spec->model == SD_STIFFNESS_FOURIER)
        rc = build_fourier(k, spec, g, err, errlen);
    else if (spec->model == SD_STIFFNESS_TABLE)
        rc = build_table(k, spec->table_path, err, errlen);
    else
        rc = sd_err(err, errlen, "unknown stiffness model %d", (int)spec->model);
    if (!rc) return k;
    sd_stiffness_free(k);
    return NULL;
}

void sd_stiffness_free(sd_stiffness *k)
{
    if (!k) return;
    sd_cycle_table_free(k->pe);
    free(k->ts);
    free(k->tk);
    free(k->breaks);
    free(k);
}

sd_stiffness_model sd_stiffness_get_model(const sd_stiffness *k) { return k->model; }

/* ---- evaluation (hot path) ---------------------------------------------- */

/* Last node index i <= n-2 with ts[i] <= r: the right limit at a jump. */
static size_t table_find(const sd_stiffness *k, double r)
{
    size_t lo = 0, hi = k->n - 1; /* invariant: ts[lo] <= r < ts[hi] */
    while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (k->ts[mid] <= r)
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

double sd_stiffness_eval_deriv(const sd_stiffness *k, double s, double *dkds)
{
    double v, d = 0.0;
    if (k->model == SD_STIFFNESS_PE) {
        v = sd_cycle_table_eval_deriv(k->pe, s, &d) * k->inv_pe_mean;
        d *= k->inv_pe_mean;
    } else if (k->model == SD_STIFFNESS_RECTANGULAR) {
        v = sd_phase(s) < k->eps1 ? k->k_double : k->k_single;
    } else if (k->model == SD_STIFFNESS_FOURIER) {
        fourier_eval(k, s, &v, &d);
    } else {
        double r = sd_phase(s);
        size_t i = table_find(k, r);
        d = (k->tk[i + 1] - k->tk[i]) / (k->ts[i + 1] - k->ts[i]);
        v = k->tk[i] + d * (r - k->ts[i]);
    }
    if (dkds) *dkds = d;
    return v;
}

double sd_stiffness_eval(const sd_stiffness *k, double s)
{
    if (k->model == SD_STIFFNESS_PE) return sd_cycle_table_eval(k->pe, s) * k->inv_pe_mean;
    if (k->model == SD_STIFFNESS_RECTANGULAR) return sd_phase(s) < k->eps1 ? k->k_double : k->k_single;
    return sd_stiffness_eval_deriv(k, s, NULL);
}

double sd_stiffness_mean(const sd_stiffness *k) { return k->k_mean; }

void sd_stiffness_range(const sd_stiffness *k, double *min, double *max, double *min_phys, double *max_phys)
{
    if (min) *min = k->min;
    if (max) *max = k->max;
    if (min_phys) *min_phys = k->min * k->k_mean;
    if (max_phys) *max_phys = k->max * k->k_mean;
}

size_t sd_stiffness_breaks(const sd_stiffness *k, double *out, size_t max)
{
    for (size_t i = 0; i < k->nbreaks && i < max; ++i) out[i] = k->breaks[i];
    return k->nbreaks;
}
