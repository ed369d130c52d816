/* spurdyn/revolution.h — the mesh stiffness over one revolution of a gear
 * with one faulty tooth, assembled from single-pair stiffness functions.
 *
 * With a fault on one tooth of a gear with N teeth the mesh stiffness no
 * longer repeats every mesh cycle but after N of them. Mesh phase s in
 * [0, N) (any real s is reduced modulo N): the tooth pair that enters at
 * point A at s = j (mod N) is pair j, made by tooth j of the faulty gear
 * (counted in mesh order from the faulty one, pair 0). Pair j is in contact
 * for s in [j, j + eps): at mesh phase s, cycle c = floor(s), u = s - c,
 *   k(s) = k_c(eta_A + u)                          (the pair that entered at c)
 *        + k_{c-1}(eta_A + 1 + u)  if u < eps - 1  (the one entered before)
 * where k_j is the faulty-pair function for j = 0 and the healthy one
 * otherwise. Only cycles 0 and 1 involve the faulty tooth; every other
 * cycle is the healthy mesh cycle.
 *
 * The pair functions are callbacks so that any single-pair model plugs in:
 * the potential-energy pair of a healthy tooth (sd_revolution_pe_pair) and
 * whatever cracked or pitted pair the stiffness layer provides. Each cycle
 * is tabulated like the healthy PE stiffness (per-segment Chebyshev over
 * [0, eps-1) and [eps-1, 1), the same nodes and tolerance), so a faulty
 * pair function that returns the healthy values gives a revolution table
 * whose every cycle is bit-identical to the healthy table, and the healthy
 * cycles of a faulty revolution are the healthy table itself.
 *
 * Dimensionless values are k(s) / k_mean with k_mean the HEALTHY mesh
 * cycle's mean, so that the physical scales (omega_n, D_c) of a faulty pair
 * are those of the healthy one and the fault shows as a local dip below 1.
 * Immutable after alloc; evaluation allocates nothing and is thread-safe.
 * docs/MODEL.md (faulty tooth) documents the model.
 */
#ifndef SPURDYN_REVOLUTION_H
#define SPURDYN_REVOLUTION_H

#include <stddef.h>

#include "spurdyn/geometry.h"
#include "spurdyn/stiffness.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Stiffness [N/m] of one tooth pair in contact at eta (drive flank, base
 * pitches, geometry.h); NAN where undefined. Must be smooth in eta between
 * the contact's ends and safe to call from several threads at once. */
typedef double (*sd_pair_stiffness_fn)(double eta, void *ctx);

#define SD_REVOLUTION_MAX_JUMPS 4

typedef struct {
    int cycles;                 /* N >= 1: teeth of the faulty gear (<= SD_MESH_MAX_CYCLES) */
    double eta_A;               /* contact position at point A [base pitches] (geometry eta_A[drive]) */
    double contact_ratio;       /* 1 < eps < 2 */
    sd_pair_stiffness_fn healthy;   /* required */
    void *healthy_ctx;
    sd_pair_stiffness_fn faulty;    /* pair 0; NULL: healthy too (no fault) */
    void *faulty_ctx;
    const double *faulty_jumps; /* nfaulty_jumps roll positions eta [base pitches] where the
                                   faulty pair jumps (a pit's edges: sd_tooth_fault_jumps) */
    int nfaulty_jumps;          /* 0 .. SD_REVOLUTION_MAX_JUMPS */
    double tol;                 /* tabulation tolerance relative to max k; <= 0: 1e-12 */
} sd_revolution_spec;

typedef struct sd_revolution sd_revolution;

/* Tabulates the healthy cycle and the cycles the faulty pair touches.
 * NULL with a one-line reason in err on failure (invalid spec, a pair
 * function not finite or not positive, a fit that does not converge). */
sd_revolution *sd_revolution_alloc(const sd_revolution_spec *spec, char *err, size_t errlen);
void sd_revolution_free(sd_revolution *r);

int sd_revolution_cycles(const sd_revolution *r);
/* Dimensionless k(s) / k_mean (healthy mean); s reduced modulo N. Right
 * limit at a switching point. */
double sd_revolution_eval(const sd_revolution *r, double s);
/* The healthy mesh cycle at the same phase (s reduced modulo 1), on the
 * same scale: what plots and tests compare against. */
double sd_revolution_eval_healthy(const sd_revolution *r, double s);
/* k_mean [N/m]: mean of the healthy mesh cycle. */
double sd_revolution_healthy_mean(const sd_revolution *r);
/* Mean of k(s) / k_mean over the revolution (1 without a fault). */
double sd_revolution_mean(const sd_revolution *r);
/* Extremes of k(s) / k_mean over the revolution (sampled densely). */
void sd_revolution_range(const sd_revolution *r, double *min, double *max);

/* The healthy pair of the potential-energy model as an sd_pair_stiffness_fn:
 * ctx is an sd_revolution_pe_ctx; returns sd_stiffness_pair's k_total, the
 * values the PE mesh stiffness (sd_stiffness_mesh_direct) sums. */
typedef struct {
    const sd_geometry *g;
    const sd_pe_options *opt;   /* may be NULL: defaults */
    const sd_tooth_fault *fault;/* NULL: the healthy pair; else the faulty pair of
                                   sd_stiffness_pair_faulty (a zero fault is bitwise healthy) */
} sd_revolution_pe_ctx;
double sd_revolution_pe_pair(double eta, void *ctx);

#ifdef __cplusplus
}
#endif
#endif
