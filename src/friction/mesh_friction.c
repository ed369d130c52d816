/* mesh_friction.c — the friction factor h_c(s) of the equation of motion
 * over one mesh cycle (Eqs 35, 37-39): which pairs are in contact at a
 * phase, their load share, friction direction, coefficient and moment,
 * and a per-flank cycle table so the solver pays one lookup per step. */
#include "spurdyn/friction.h"
#include "spurdyn/cycle_table.h"

#include "../util/err.h"
#include "../util/phase.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Graded breakpoints on each side of the pitch crossing for the EHL model:
 * mu ~ |SR|^1.036 there, whose endpoint singularity a single Chebyshev
 * segment cannot resolve to 1e-12; halving segments towards the crossing
 * keeps every segment a few widths away from the singular point. */
#define PITCH_GRADING 40
#define TABLE_TOL 1e-12

struct sd_mesh_friction {
    sd_geometry geo;
    sd_friction *fric;
    sd_cycle_table *tab[2];
    size_t nbreaks[2];
    double breaks[2][3];
};

static int flank_ok(int flank) { return flank == SD_FLANK_DRIVE || flank == SD_FLANK_BACK; }

int sd_mesh_friction_pairs(const sd_mesh_friction *mf, int flank, double s, sd_pair_friction out[2])
{
    const sd_geometry *g = &mf->geo;
    memset(out, 0, 2 * sizeof *out);
    out[0].eta = out[1].eta = NAN;
    if (!flank_ok(flank)) return 0;
    double r = sd_phase(s);
    double dz = g->eta_D[flank] - g->eta_A[flank] - 1.0;
    double sp = g->eta_P[flank] - g->eta_A[flank]; /* pair 1 crosses the pitch point at r = sp */
    int n = r < dz ? 2 : 1;
    for (int j = 0; j < n; ++j) {
        sd_pair_friction *p = &out[j];
        p->in_contact = 1;
        p->eta = g->eta_A[flank] + r + j;
        /* L from the phase rather than from eta, so that L1 + L2 = 1 and the
         * zone edges agree exactly with r < dz above. */
        if (n == 1) p->L = 1.0;
        else p->L = j == 0 ? (1.0 + r / dz) / 3.0 : (2.0 - r / dz) / 3.0;
        /* Distance past the pitch point in phase units, again exact w.r.t.
         * the breakpoint sp. Along the phase the contact moves from A to D
         * on both flanks, so d > 0 means past P on either flank. */
        double d = r + j - sp;
        int past = (d > 0.0) - (d < 0.0);
        int vsign = flank == SD_FLANK_DRIVE ? past : -past; /* sgn(v), Eq 9 */
        int back_flip = flank == SD_FLANK_BACK && !sd_friction_paper_back_sign(mf->fric);
        p->lambda = back_flip ? -vsign : vsign;
        p->g = sd_friction_moment(g, flank, p->eta);
        p->mu = sd_friction_mu(mf->fric, g, flank, p->eta, p->L);
    }
    return n;
}

double sd_mesh_friction_factor_direct(const sd_mesh_friction *mf, int flank, double s)
{
    sd_pair_friction p[2];
    int n = sd_mesh_friction_pairs(mf, flank, s, p);
    double h = 1.0;
    for (int j = 0; j < n; ++j) h += p[j].lambda * p[j].mu * p[j].g * p[j].L;
    return h;
}

typedef struct {
    const sd_mesh_friction *mf;
    int flank;
    int bad;  /* set when h is not finite or not positive at a sample */
    int unit; /* friction none: h = 1 + sum lambda 0 g L = 1 exactly */
} table_ctx;

static double table_fn(double s, void *params)
{
    table_ctx *c = params;
    if (c->unit) return 1.0;
    double h = sd_mesh_friction_factor_direct(c->mf, c->flank, s);
    if (!(isfinite(h) && h > 0.0)) c->bad = 1;
    return h;
}

/* Sorted distinct values of v[0..n), dropping ones closer than 1e-13. */
static size_t sort_unique(double *v, size_t n)
{
    qsort(v, n, sizeof *v, sd_cmp_double);
    size_t m = 0;
    for (size_t i = 0; i < n; ++i)
        if (m == 0 || v[i] - v[m - 1] > 1e-13) v[m++] = v[i];
    /* 1 - tiny and 0 are the same phase. */
    if (m > 1 && 1.0 - v[m - 1] <= 1e-13 && v[0] == 0.0) --m;
    return m;
}

static int build_flank(sd_mesh_friction *mf, int flank, char *err, size_t errlen)
{
    const sd_geometry *g = &mf->geo;
    double eps = g->eta_D[flank] - g->eta_A[flank];
    if (!(eps > 1.0 && eps < 2.0)) return sd_err(err, errlen, "mesh friction: contact ratio not in (1, 2)");
    double sp = sd_mesh_pitch_phase(g, flank);
    double *phys = mf->breaks[flank], tb[3 + 2 * PITCH_GRADING];
    phys[0] = 0.0;
    phys[1] = eps - 1.0;
    phys[2] = sp;
    size_t nb = mf->nbreaks[flank] = sort_unique(phys, 3);
    memcpy(tb, phys, nb * sizeof *tb);
    if (sd_friction_get_model(mf->fric) == SD_FRICTION_EHL) {
        /* Neighbouring physical breaks of sp on the circle. */
        double left = 1.0, right = 1.0;
        for (size_t i = 0; i < mf->nbreaks[flank]; ++i) {
            if (phys[i] == sp) continue;
            double dl = sd_phase(sp - phys[i]), dr = sd_phase(phys[i] - sp);
            if (dl < left) left = dl;
            if (dr < right) right = dr;
        }
        for (int k = 1; k <= PITCH_GRADING; ++k) {
            double w = ldexp(1.0, -k);
            tb[nb++] = sd_phase(sp - left * w);
            tb[nb++] = sd_phase(sp + right * w);
        }
        nb = sort_unique(tb, nb);
    }
    /* Without friction the factor is 1 exactly: the load-sharing terms it
     * would weigh by mu = 0 are not computed (a setup cost of every pair
     * build, e.g. eight times in one sweep command). */
    table_ctx ctx = {mf, flank, 0, sd_friction_get_model(mf->fric) == SD_FRICTION_NONE};
    char terr[200];
    mf->tab[flank] = sd_cycle_table_alloc(table_fn, &ctx, tb, nb, TABLE_TOL, terr, sizeof terr);
    /* The fit samples only interior points; check a dense grid too. */
    for (int i = 0; i < 4096 && !ctx.bad && !ctx.unit; ++i) table_fn((i + 0.5) / 4096.0, &ctx);
    for (size_t i = 0; i < nb && !ctx.bad; ++i) table_fn(tb[i], &ctx);
    if (ctx.bad)
        return sd_err(err, errlen, "mesh friction: %s-flank friction factor not finite or not positive",
                      flank == SD_FLANK_DRIVE ? "drive" : "back");
    return mf->tab[flank] ? 0 : sd_err(err, errlen, "mesh friction: table: %s", terr);
}

sd_mesh_friction *sd_mesh_friction_alloc(const sd_geometry *g, const sd_friction_spec *spec,
                                         char *err, size_t errlen)
{
    if (!g || !spec) return sd_err_null(err, errlen, "mesh friction: NULL geometry or spec");
    sd_mesh_friction *mf = calloc(1, sizeof *mf);
    if (!mf) return sd_err_null(err, errlen, "mesh friction: out of memory");
    mf->geo = *g;
    mf->fric = sd_friction_alloc(spec, err, errlen);
    if (!mf->fric || build_flank(mf, SD_FLANK_DRIVE, err, errlen) ||
        build_flank(mf, SD_FLANK_BACK, err, errlen)) {
        sd_mesh_friction_free(mf);
        return NULL;
    }
    return mf;
}

void sd_mesh_friction_free(sd_mesh_friction *mf)
{
    if (!mf) return;
    sd_cycle_table_free(mf->tab[0]);
    sd_cycle_table_free(mf->tab[1]);
    sd_friction_free(mf->fric);
    free(mf);
}

const sd_geometry *sd_mesh_friction_geometry(const sd_mesh_friction *mf) { return &mf->geo; }
const sd_friction *sd_mesh_friction_model(const sd_mesh_friction *mf) { return mf->fric; }

double sd_mesh_friction_factor(const sd_mesh_friction *mf, int flank, double s)
{
    if (!flank_ok(flank)) return NAN;
    return sd_cycle_table_eval(mf->tab[flank], s);
}

double sd_mesh_friction_factor_deriv(const sd_mesh_friction *mf, int flank, double s, double *dhds)
{
    double d = NAN, h = flank_ok(flank) ? sd_cycle_table_eval_deriv(mf->tab[flank], s, &d) : NAN;
    if (dhds) *dhds = d;
    return h;
}

void sd_mesh_friction_range(const sd_mesh_friction *mf, int flank, double *hmin, double *hmax)
{
    double lo = NAN, hi = NAN;
    if (flank_ok(flank)) sd_cycle_table_range(mf->tab[flank], &lo, &hi);
    if (hmin) *hmin = lo;
    if (hmax) *hmax = hi;
}

double sd_mesh_friction_critical_force(const sd_mesh_friction *mf, int flank, double s, double Fbar)
{
    double h = sd_mesh_friction_factor(mf, flank, s);
    return flank == SD_FLANK_DRIVE ? Fbar / h : -Fbar / h;
}

size_t sd_mesh_friction_breaks(const sd_mesh_friction *mf, int flank, double *out, size_t max)
{
    if (!flank_ok(flank)) return 0;
    size_t n = mf->nbreaks[flank];
    for (size_t i = 0; i < n && i < max; ++i) out[i] = mf->breaks[flank][i];
    return n;
}
