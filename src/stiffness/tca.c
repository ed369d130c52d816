/* tca.c — tip-relief gaps and the loaded quasi-static tooth-contact
 * analysis on the line of action: the exact piecewise-linear load sharing
 * at one mesh position and its tabulation over the mesh cycle. The pair
 * compliances come from the potential-energy model (sd_stiffness_pair).
 * Derivation: docs/MODEL.md §3.5. */
#include "spurdyn/tca.h"
#include "spurdyn/status.h"

#include "spurdyn/cycle_table.h"
#include "spurdyn/ste.h"

#include "../util/err.h"
#include "../util/phase.h"

#include <math.h>
#include <stdlib.h>

/* The two switching points, up to four relief starts (two gears, two
 * slots) and the load-change roots (one or two per slot for tip relief);
 * further roots, which only a pathological relief could produce, would
 * still be located for the contact ratio but not tabulated as breaks. */
#define MAX_TCA_BREAKS 32
/* Scan resolution for the phases where a pair starts or stops carrying
 * load; a sign change inside one cell is then bisected to rounding. Gaps and
 * delta are monotone over the double zone for tip relief, so one root per
 * slot is the rule and the grid only has to be finer than the zone. */
enum { ROOT_SCAN = 256 };

struct sd_tca_cycle {
    sd_geometry g;
    sd_tip_relief relief;
    sd_ste_fit *kin;         /* smooth fit of the unloaded STE (NULL: none) */
    double W;
    double eps_loaded;
    double dmin, dmax;
    sd_cycle_table *ste;     /* delta(s) [m] */
    size_t nbreaks;
    double breaks[MAX_TCA_BREAKS];
};

static int relieves(const sd_tip_relief *r, int gear)
{
    return r && r->amount > 0.0 && (r->gear == SD_RELIEF_BOTH || (int)r->gear == gear);
}

int sd_tip_relief_check(const sd_geometry *g, const sd_tip_relief *r, char *err, size_t errlen)
{
    if (!r) return 0;
    double path = g->pos_Mo - g->pos_A;
    if (!(isfinite(r->amount) && r->amount >= 0.0))
        return sd_err(err, errlen, "tip relief %g m must be finite and >= 0", r->amount);
    if (r->shape != SD_RELIEF_LINEAR && r->shape != SD_RELIEF_PARABOLIC)
        return sd_err(err, errlen, "unknown relief shape %d (allowed: linear, parabolic)", (int)r->shape);
    if (r->gear != SD_RELIEF_PINION && r->gear != SD_RELIEF_GEAR && r->gear != SD_RELIEF_BOTH)
        return sd_err(err, errlen, "unknown relieved gear %d (allowed: pinion, gear, both)", (int)r->gear);
    if (r->amount > 0.0 && !(isfinite(r->length) && r->length > 0.0 && r->length <= path))
        return sd_err(err, errlen, "relief length %.6g mm outside (0, %.6g mm] (allowed: 0 < length <= the path of contact AMo)",
                      r->length * 1e3, path * 1e3);
    return 0;
}

double sd_tip_relief_gap(const sd_geometry *g, const sd_tip_relief *r, double eta)
{
    double S = eta * g->base_pitch, gap = 0.0;
    /* u: how far into the relieved zone the contact lies, 0 at its start
     * and 1 at the tip; the pinion's tip contact is Mo, the gear's A. */
    double u[2] = {0.0, 0.0};
    if (relieves(r, SD_PINION)) u[0] = (S - (g->pos_Mo - r->length)) / r->length;
    if (relieves(r, SD_GEAR)) u[1] = ((g->pos_A + r->length) - S) / r->length;
    for (int i = 0; i < 2; ++i) {
        double v = fmin(fmax(u[i], 0.0), 1.0);
        if (v > 0.0) gap += r->amount * (r->shape == SD_RELIEF_PARABOLIC ? v * v : v);
    }
    return gap;
}

size_t sd_tca_solve(size_t n, const double *k, const double *gap, double W, double *delta, double *share)
{
    if (n == 0 || n > 16 || !(W > 0.0) || !isfinite(W)) return 0;
    size_t idx[16];
    for (size_t j = 0; j < n; ++j) {
        if (!(k[j] > 0.0) || !isfinite(k[j]) || !(gap[j] >= 0.0) || !isfinite(gap[j])) return 0;
        /* insertion sort by gap: n is 1 or 2 in the model */
        size_t i = j;
        while (i > 0 && gap[idx[i - 1]] > gap[j]) {
            idx[i] = idx[i - 1];
            --i;
        }
        idx[i] = j;
    }
    /* The load W(d) = sum_j k_j max(0, d - g_j) is increasing and linear
     * between sorted gaps: take pairs in gap order until the next gap lies
     * beyond the approach the loaded ones need. */
    double K = 0.0, KG = 0.0, d = 0.0;
    size_t m = 0;
    while (m < n) {
        K += k[idx[m]];
        KG += k[idx[m]] * gap[idx[m]];
        d = (W + KG) / K;
        ++m;
        if (m == n || d <= gap[idx[m]]) break;
    }
    *delta = d;
    if (share)
        for (size_t j = 0; j < n; ++j) share[j] = k[j] * fmax(0.0, d - gap[j]) / W;
    return m;
}

int sd_tca_at(const sd_geometry *g, const sd_pe_options *pe, const sd_tip_relief *r, double W, double s,
              sd_tca_point *out)
{
    if (!g || !out || !(W > 0.0) || !isfinite(s)) return SD_ERR_INPUT;
    sd_tca_point p = {0};
    p.s = sd_phase(s);
    p.npairs = p.s < g->contact_ratio - 1.0 ? 2 : 1;
    for (size_t j = 0; j < p.npairs; ++j) {
        sd_pair_stiffness ps;
        p.eta[j] = g->eta_A[SD_FLANK_DRIVE] + p.s + (double)j;
        if (sd_stiffness_pair(g, pe, p.eta[j], &ps)) return SD_ERR_INPUT;
        p.k_pair[j] = ps.k_total;
        p.gap[j] = sd_tip_relief_gap(g, r, p.eta[j]);
    }
    p.nloaded = sd_tca_solve(p.npairs, p.k_pair, p.gap, W, &p.delta, p.share);
    if (!p.nloaded) return SD_ERR_INPUT;
    p.k_secant = W / p.delta;
    for (size_t j = 0; j < p.npairs; ++j)
        if (p.delta > p.gap[j]) p.k_tangent += p.k_pair[j];
    *out = p;
    return 0;
}

/* ---- over the mesh cycle ---------------------------------------------- */

typedef struct {
    const sd_geometry *g;
    const sd_pe_options *pe;
    const sd_tip_relief *r;
    double W;
    int failed;
} tca_ctx;

static double delta_fn(double s, void *params)
{
    tca_ctx *c = params;
    sd_tca_point p;
    if (!sd_tca_at(c->g, c->pe, c->r, c->W, s, &p)) return p.delta;
    c->failed = 1;
    return NAN;
}

/* delta - gap of slot j in the double zone: > 0 while that pair is loaded. */
static double load_margin(tca_ctx *c, size_t j, double s, int *ok)
{
    sd_tca_point p;
    if (!sd_tca_at(c->g, c->pe, c->r, c->W, s, &p) && p.npairs >= 2) return p.delta - p.gap[j];
    *ok = 0;
    return NAN;
}

static void add_break(sd_tca_cycle *c, double s)
{
    if (!(s > 0.0 && s < 1.0) || c->nbreaks >= MAX_TCA_BREAKS) return;
    for (size_t i = 0; i < c->nbreaks; ++i)
        if (fabs(c->breaks[i] - s) < 1e-12) return;
    c->breaks[c->nbreaks++] = s;
}

/* Load-change roots of slot j over the double zone [0, z): adds them as
 * breaks and returns the loaded measure of the slot there. */
static double slot_loaded_measure(sd_tca_cycle *c, tca_ctx *ctx, size_t j, double z, int *ok)
{
    double loaded = 0.0, a = 0.0;
    /* the ends are sampled a hair inside: at s = eps - 1 the pair leaves */
    double h = z / ROOT_SCAN, lo = 1e-13 * z;
    double fa = load_margin(ctx, j, lo, ok);
    for (int i = 1; i <= ROOT_SCAN && *ok; ++i) {
        double b = i == ROOT_SCAN ? z - lo : i * h;
        double fb = load_margin(ctx, j, b, ok);
        if (!*ok) break;
        double cut = b;
        if ((fa > 0.0) != (fb > 0.0)) {
            double x0 = a, x1 = b, f0 = fa;
            for (int it = 0; it < 200 && x1 - x0 > 4e-16; ++it) {
                double xm = 0.5 * (x0 + x1), fm = load_margin(ctx, j, xm, ok);
                if (!*ok) return 0.0;
                if ((fm > 0.0) == (f0 > 0.0)) {
                    x0 = xm;
                    f0 = fm;
                } else {
                    x1 = xm;
                }
            }
            cut = 0.5 * (x0 + x1);
            add_break(c, cut);
            if (fa > 0.0) loaded += cut - a;
            else loaded += b - cut;
        } else if (fa > 0.0) {
            loaded += b - a;
        }
        a = b;
        fa = fb;
    }
    return loaded;
}

/* Unloaded STE: with no load the pair of smallest gap touches first. */
static double unloaded(const sd_geometry *g, const sd_tip_relief *r, double s)
{
    double ph = sd_phase(s), eta = g->eta_A[SD_FLANK_DRIVE] + ph;
    double e = sd_tip_relief_gap(g, r, eta);
    if (ph < g->contact_ratio - 1.0) e = fmin(e, sd_tip_relief_gap(g, r, eta + 1.0));
    return e;
}

/* The kinematic part of the split: the unloaded STE fitted by N mesh
 * harmonics on a fine uniform grid (midpoints, so that no sample sits on a
 * jump), and the check that the elastic remainder stays positive. */
enum { KIN_SAMPLES = 2048 };
static int fit_kinematic(sd_tca_cycle *c, size_t harmonics, char *err, size_t errlen)
{
    double *buf = malloc(2 * KIN_SAMPLES * sizeof *buf);
    if (!buf) return sd_err(err, errlen, "out of memory");
    double *s = buf, *e = buf + KIN_SAMPLES;
    for (int i = 0; i < KIN_SAMPLES; ++i) {
        s[i] = (i + 0.5) / KIN_SAMPLES;
        e[i] = unloaded(&c->g, &c->relief, s[i]);
    }
    c->kin = sd_ste_fit_samples(s, e, KIN_SAMPLES, harmonics, err, errlen);
    free(buf);
    if (!c->kin) return 1;
    for (int i = 0; i < 4 * KIN_SAMPLES; ++i) {
        double x = (i + 0.25) / (4.0 * KIN_SAMPLES);
        if (!(sd_cycle_table_eval(c->ste, x) - sd_ste_fit_eval(c->kin, x, NULL, NULL) > 0.0))
            return sd_err(err, errlen, "the %zu-harmonic fit of the unloaded STE reaches the loaded STE at s = %.4f "
                          "(allowed: more harmonics)", harmonics, x);
    }
    return 0;
}

sd_tca_cycle *sd_tca_cycle_alloc(const sd_geometry *g, const sd_pe_options *pe, const sd_tip_relief *r,
                                 double W, size_t harmonics, double tol, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (!g || !(W > 0.0) || !isfinite(W))
        return sd_err_null(err, errlen, "tooth-contact analysis needs a positive load (W = %g N)", W);
    if (sd_tip_relief_check(g, r, err, errlen)) return NULL;
    sd_tca_cycle *c = calloc(1, sizeof *c);
    if (!c) return sd_err_null(err, errlen, "out of memory");
    c->W = W;
    c->g = *g;
    if (r) c->relief = *r;
    tca_ctx ctx = {g, pe, r, W, 0};
    double z = g->contact_ratio - 1.0;
    /* Relief starts: kinks of the gap (linear) or of its curvature
     * (parabolic), seen by slot 0 at s and slot 1 at s + 1. */
    double starts[2] = {-1.0, -1.0};
    if (relieves(r, SD_PINION)) starts[0] = (g->pos_Mo - r->length) / g->base_pitch - g->eta_A[SD_FLANK_DRIVE];
    if (relieves(r, SD_GEAR)) starts[1] = (g->pos_A + r->length) / g->base_pitch - g->eta_A[SD_FLANK_DRIVE];
    for (int i = 0; i < 2; ++i) {
        if (starts[i] < 0.0) continue;
        add_break(c, starts[i]);
        if (starts[i] - 1.0 < z) add_break(c, starts[i] - 1.0);
    }
    int ok = 1;
    double loaded = 1.0 - z; /* the single pair always carries the whole load */
    for (size_t j = 0; j < 2 && ok; ++j) loaded += slot_loaded_measure(c, &ctx, j, z, &ok);
    if (!ok) {
        sd_err(err, errlen, "tooth-contact analysis failed (pair stiffness undefined on the path of contact)");
        goto fail;
    }
    c->eps_loaded = loaded;
    add_break(c, z);
    if (c->nbreaks == MAX_TCA_BREAKS) --c->nbreaks; /* room for s = 0, which every table needs */
    c->breaks[c->nbreaks++] = 0.0;
    qsort(c->breaks, c->nbreaks, sizeof(double), sd_cmp_double);
    char cerr[160] = "";
    c->ste = sd_cycle_table_alloc(delta_fn, &ctx, c->breaks, c->nbreaks, tol > 0.0 ? tol : 1e-12, cerr, sizeof cerr);
    if (!c->ste || ctx.failed) {
        sd_err(err, errlen, "loaded STE tabulation failed: %s", cerr[0] ? cerr : "pair stiffness undefined");
        goto fail;
    }
    /* Extremes from both one-sided limits of every segment (the table's
     * segments are the breaks') plus its interior, so that the jumps of an
     * unrelieved mesh count. */
    c->dmin = INFINITY;
    c->dmax = -INFINITY;
    size_t nseg = sd_cycle_table_nsegments(c->ste);
    for (size_t i = 0; i < nseg; ++i) {
        double lo = c->breaks[i], hi = i + 1 < nseg ? c->breaks[i + 1] : c->breaks[0] + 1.0;
        for (int k = 0; k <= 256; ++k) {
            double v = sd_cycle_table_eval_in(c->ste, i, lo + (hi - lo) * k / 256.0);
            c->dmin = fmin(c->dmin, v);
            c->dmax = fmax(c->dmax, v);
        }
    }
    if (!harmonics || !fit_kinematic(c, harmonics, err, errlen)) return c;
fail:
    sd_tca_cycle_free(c);
    return NULL;
}

void sd_tca_cycle_free(sd_tca_cycle *c)
{
    if (!c) return;
    sd_cycle_table_free(c->ste);
    sd_ste_fit_free(c->kin);
    free(c);
}

double sd_tca_cycle_load(const sd_tca_cycle *c) { return c->W; }
double sd_tca_cycle_ste(const sd_tca_cycle *c, double s) { return sd_cycle_table_eval(c->ste, s); }
double sd_tca_cycle_unloaded_ste(const sd_tca_cycle *c, double s) { return unloaded(&c->g, &c->relief, s); }

double sd_tca_cycle_kinematic(const sd_tca_cycle *c, double s, double *d2)
{
    if (c->kin) return sd_ste_fit_eval(c->kin, s, NULL, d2);
    if (d2) *d2 = 0.0;
    return 0.0;
}

double sd_tca_cycle_stiffness(const sd_tca_cycle *c, double s)
{
    double e = c->kin ? sd_ste_fit_eval(c->kin, s, NULL, NULL) : 0.0;
    return c->W / (sd_cycle_table_eval(c->ste, s) - e);
}
double sd_tca_cycle_contact_ratio(const sd_tca_cycle *c) { return c->eps_loaded; }

void sd_tca_cycle_ste_range(const sd_tca_cycle *c, double *min, double *max)
{
    if (min) *min = c->dmin;
    if (max) *max = c->dmax;
}

size_t sd_tca_cycle_breaks(const sd_tca_cycle *c, double *out, size_t max)
{
    for (size_t i = 0; i < c->nbreaks && i < max; ++i) out[i] = c->breaks[i];
    return c->nbreaks;
}
