/* revolution.c — mesh stiffness over a revolution of a gear with one faulty
 * tooth (spurdyn/revolution.h): one cycle table per kind of mesh cycle
 * (which of its two pairs is the faulty one), shared by every cycle of that
 * kind, so a revolution of N cycles costs at most four tables. */
#include "spurdyn/revolution.h"

#include "spurdyn/cycle_table.h"

#include "../util/phase.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

/* Kind of a mesh cycle: bit 0 set when the pair that enters at its start is
 * the faulty one, bit 1 when the pair that entered one cycle earlier is. */
enum { KIND_HEALTHY = 0, KIND_NEW_FAULTY = 1, KIND_OLD_FAULTY = 2, KIND_COUNT = 4 };

struct sd_revolution {
    int cycles;
    double span;                  /* N as a double */
    sd_cycle_table *tab[KIND_COUNT];  /* NULL for kinds that do not occur */
    int kind0, kind1;             /* kinds of cycles 0 and 1 (every other cycle is healthy) */
    double k_mean, inv_mean;      /* healthy mean [N/m] and its inverse */
    double mean;                  /* revolution mean / k_mean */
    double min, max;
};

typedef struct {
    const sd_revolution_spec *spec;
    int kind;
    int bad;                      /* a pair value was not finite or not positive */
} cycle_fn_ctx;

/* A pair's stiffness; the cycle is bad where one is not positive and finite. */
static double pair_value(cycle_fn_ctx *c, int faulty, double eta)
{
    const sd_revolution_spec *sp = c->spec;
    double k = faulty && sp->faulty ? sp->faulty(eta, sp->faulty_ctx) : sp->healthy(eta, sp->healthy_ctx);
    if (!(k > 0.0) || !isfinite(k)) c->bad = 1;
    return k;
}

/* The mesh stiffness of one cycle at in-cycle phase u, summed in the order
 * of sd_stiffness_mesh_direct (new pair, then the older one at eta + 1) so
 * that healthy pairs reproduce the healthy PE table bit for bit. */
static double cycle_fn(double u, void *params)
{
    cycle_fn_ctx *c = params;
    double ph = sd_phase(u), eta = c->spec->eta_A + ph;
    double k = pair_value(c, c->kind & KIND_NEW_FAULTY, eta);
    if (ph < c->spec->contact_ratio - 1.0) k += pair_value(c, c->kind & KIND_OLD_FAULTY, eta + 1.0);
    return k;
}

void sd_revolution_free(sd_revolution *r)
{
    if (!r) return;
    for (int i = 0; i < KIND_COUNT; ++i) sd_cycle_table_free(r->tab[i]);
    free(r);
}

/* Kind of cycle c of N: pair c enters at its start, pair c - 1 (mod N)
 * entered one cycle before; pair 0 is the faulty one. */
static int kind_of(int c, int n, int faulty)
{
    if (!faulty) return KIND_HEALTHY;
    int kind = c == 0 ? KIND_NEW_FAULTY : 0;
    if ((c + n - 1) % n == 0) kind |= KIND_OLD_FAULTY;
    return kind;
}

/* The breakpoints of a cycle of kind `kind` in [0, 1), ascending: the
 * switching points 0 and eps - 1, and the phases where a faulty pair in it
 * jumps (the new pair at eta_A + u, the older one at eta_A + u + 1 while
 * u < eps - 1); jumps within 1e-12 of another breakpoint merge with it. */
static size_t cycle_breaks(const sd_revolution_spec *sp, int kind, double *breaks)
{
    size_t n = 0;
    double e1 = sp->contact_ratio - 1.0, cand[2 + 2 * SD_REVOLUTION_MAX_JUMPS] = {0.0, e1};
    size_t nc = 2;
    for (int j = 0; sp->faulty && j < sp->nfaulty_jumps; ++j) {
        double u = sp->faulty_jumps[j] - sp->eta_A;
        if ((kind & KIND_NEW_FAULTY) && u > 0.0 && u < 1.0) cand[nc++] = u;
        if ((kind & KIND_OLD_FAULTY) && u - 1.0 > 0.0 && u - 1.0 < e1) cand[nc++] = u - 1.0;
    }
    qsort(cand, nc, sizeof *cand, sd_cmp_double);
    for (size_t i = 0; i < nc; ++i)
        if (n == 0 || cand[i] - breaks[n - 1] > 1e-12) breaks[n++] = cand[i];
    return n;
}

#define FAIL(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); sd_revolution_free(r); return NULL; } while (0)

sd_revolution *sd_revolution_alloc(const sd_revolution_spec *spec, char *err, size_t errlen)
{
    sd_revolution *r = calloc(1, sizeof *r);
    if (!r) FAIL("out of memory");
    if (!spec || !spec->healthy) FAIL("revolution stiffness: no healthy pair function");
    if (spec->cycles < 1 || spec->cycles > SD_MESH_MAX_CYCLES)
        FAIL("revolution stiffness: %d mesh cycles per revolution (allowed: 1 .. %d)", spec->cycles, SD_MESH_MAX_CYCLES);
    if (!(spec->contact_ratio > 1.0 && spec->contact_ratio < 2.0))
        FAIL("revolution stiffness: contact ratio %.6g outside (1, 2)", spec->contact_ratio);
    if (!isfinite(spec->eta_A)) FAIL("revolution stiffness: eta_A not finite");
    r->cycles = spec->cycles;
    r->span = (double)spec->cycles;
    int faulty = spec->faulty != NULL;
    r->kind0 = kind_of(0, r->cycles, faulty);
    r->kind1 = kind_of(r->cycles > 1 ? 1 : 0, r->cycles, faulty);
    if (spec->nfaulty_jumps < 0 || spec->nfaulty_jumps > SD_REVOLUTION_MAX_JUMPS)
        FAIL("revolution stiffness: %d jumps of the faulty pair (allowed: 0 .. %d)", spec->nfaulty_jumps,
             SD_REVOLUTION_MAX_JUMPS);
    double tol = spec->tol > 0.0 ? spec->tol : 1e-12;
    /* The healthy table always: it fixes k_mean, and cycles 2 .. N-1 use it. */
    int need[KIND_COUNT] = {1, 0, 0, 0};
    need[r->kind0] = need[r->kind1] = 1;
    for (int k = 0; k < KIND_COUNT; ++k) {
        if (!need[k]) continue;
        cycle_fn_ctx c = {spec, k, 0};
        double breaks[2 + 2 * SD_REVOLUTION_MAX_JUMPS];
        size_t nb = cycle_breaks(spec, k, breaks);
        char cerr[160] = "";
        r->tab[k] = sd_cycle_table_alloc(cycle_fn, &c, breaks, nb, tol, cerr, sizeof cerr);
        /* The cracked or pitted pair comes from adaptive quadratures split
         * where the cut begins: smooth, but only to about 1e-10, which a
         * 1e-12 fit cannot pass. Its cycles take the first of 1e-10, 1e-9
         * that converges (the healthy table keeps tol). */
        for (double t2 = 1e-10; !r->tab[k] && k != KIND_HEALTHY && !c.bad && t2 <= 1.1e-9; t2 *= 10.0) {
            cerr[0] = '\0';
            r->tab[k] = sd_cycle_table_alloc(cycle_fn, &c, breaks, nb, fmax(tol, t2), cerr, sizeof cerr);
        }
        const char *which = k == KIND_HEALTHY ? "healthy" : "faulty";
        if (c.bad) FAIL("revolution stiffness: the %s pair stiffness is not positive and finite over the contact", which);
        if (!r->tab[k]) FAIL("revolution stiffness: tabulating a %s mesh cycle failed: %s", which, cerr[0] ? cerr : "out of memory");
    }
    r->k_mean = sd_cycle_table_mean(r->tab[KIND_HEALTHY]);
    if (!(r->k_mean > 0.0)) FAIL("revolution stiffness: healthy mean stiffness not positive");
    r->inv_mean = 1.0 / r->k_mean;
    /* Revolution mean: N - (cycles 0 and 1) healthy cycles plus those two. */
    double k0 = sd_cycle_table_mean(r->tab[r->kind0]);
    double sum = r->cycles == 1 ? k0 : k0 + sd_cycle_table_mean(r->tab[r->kind1]) + (r->span - 2.0) * r->k_mean;
    r->mean = sum * r->inv_mean / r->span;
    r->min = INFINITY;
    r->max = -INFINITY;
    for (int k = 0; k < KIND_COUNT; ++k) {
        if (!r->tab[k]) continue;
        double lo, hi;
        sd_cycle_table_range(r->tab[k], &lo, &hi);
        if (lo * r->inv_mean < r->min) r->min = lo * r->inv_mean;
        if (hi * r->inv_mean > r->max) r->max = hi * r->inv_mean;
    }
    return r;
}

int sd_revolution_cycles(const sd_revolution *r) { return r->cycles; }

double sd_revolution_eval(const sd_revolution *r, double s)
{
    /* The cycle from the integer part of s (exact integer arithmetic in
     * doubles), so that it always agrees with the in-cycle phase s - floor(s)
     * that the healthy table computes too. */
    double cf = floor(s);
    double c = cf - r->span * floor(cf / r->span);
    const sd_cycle_table *t = c == 0.0 ? r->tab[r->kind0] : c == 1.0 ? r->tab[r->kind1] : r->tab[KIND_HEALTHY];
    return sd_cycle_table_eval(t, s - cf) * r->inv_mean;
}

double sd_revolution_eval_healthy(const sd_revolution *r, double s)
{
    return sd_cycle_table_eval(r->tab[KIND_HEALTHY], s - floor(s)) * r->inv_mean;
}

double sd_revolution_healthy_mean(const sd_revolution *r) { return r->k_mean; }
double sd_revolution_mean(const sd_revolution *r) { return r->mean; }

void sd_revolution_range(const sd_revolution *r, double *min, double *max)
{
    if (min) *min = r->min;
    if (max) *max = r->max;
}

double sd_revolution_pe_pair(double eta, void *ctx)
{
    const sd_revolution_pe_ctx *c = ctx;
    sd_pair_stiffness p;
    if (sd_stiffness_pair_faulty(c->g, c->opt, c->fault, eta, &p)) return NAN;
    return p.k_total;
}
