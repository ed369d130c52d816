/* spurdyn/orbit.h — periodic orbits of a parametrised family of
 * piecewise-smooth systems (spurdyn/family.h) followed rather than
 * simulated: shooting, Floquet multipliers, pseudo-arclength continuation
 * in one parameter, and the bifurcations met on the way located on the
 * branch — folds, period doublings (with branch switching onto the doubled
 * orbit, so cascades are followed), Neimark–Sacker points, grazing and
 * changes of the event sequence.
 *
 * The map. For the family instance at parameter vector p, the stroboscopic
 * map P(u; p) is the state after one forcing period T(p) from u at t = 0
 * (make() sets the discrete state from u, so P is a function of u alone).
 * A period-n orbit is a zero of G(u, p) = P^n(u; p) - u. Its monodromy
 * matrix M = DP^n comes from sd_linearised_flow (tangent equations with the
 * saltation matrix of every event, spurdyn/lyapunov.h); dG/dp by central
 * differences of P^n in p (the period T(p) is part of the map, so a
 * parameter that changes the forcing frequency needs no special care; the
 * difference is valid while the event sequence is the same at p +- h).
 * Floquet multipliers are the eigenvalues of M; the orbit is stable when
 * all lie inside the unit circle.
 *
 * Shooting (sd_orbit_shoot): Newton on G(., p) = 0 at fixed p from u0.
 *
 * Continuation (sd_orbit_continue): Keller's pseudo-arclength method in
 * z = (u, p): predictor along the unit tangent t (the kernel of
 * [M - I, dG/dp]), corrector on {G = 0, t . (z - z_pred) = 0} by chord
 * iterations with the previous point's Jacobian (the map alone per
 * iteration), then one full evaluation and one Newton step with its exact
 * Jacobian; the step ds grows by 1.5 after fast convergence (<= 6 chord
 * iterations) up to ds_max, halves after a failure down to ds_min (then
 * the branch ends).
 * Folds need no special treatment. The branch ends when p leaves
 * [min(from, to), max(from, to)], after max_points points, or at a failure
 * (the fault is recorded). Between consecutive points the test functions
 *   fold             det(M - I)            (a multiplier crosses +1)
 *   period doubling  det(M + I)            (a multiplier crosses -1)
 *   Neimark–Sacker   |mu_c|^2 - 1          (a complex pair crosses the circle)
 *   event change     the sequence of (guard, event kind) along the orbit
 *   grazing          an event change at which a guard's closest approach
 *                    on the side where it does not fire tends to 0 (the
 *                    orbit becomes tangent to the switching surface: a new
 *                    crossing appears or an old one disappears)
 * are checked; a sign change (or a different sequence) is located by
 * Illinois / bisection in the arclength of the step, each trial point a
 * corrected orbit, until the bracket is below locate_tol in arclength
 * (hence in p). At a period doubling of a period-n orbit, when
 * pd_depth > 0, the period-2n branch is started from u* + h v (v the
 * eigenvector of mu = -1) on whichever side of p* Newton finds a genuine
 * period-2n orbit, and continued with pd_depth - 1: P1 -> P2 -> P4 ...
 *
 * Everything is deterministic and single-threaded per call; no global
 * state. The family is used as in spurdyn/family.h (make, release).
 */
#ifndef SPURDYN_ORBIT_H
#define SPURDYN_ORBIT_H

#include <stddef.h>

#include "spurdyn/family.h"
#include "spurdyn/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SD_ORBIT_MAX_DIM 8

typedef struct {
    int period;                 /* n of P^n (1) */
    sd_solver_options solver;   /* sd_solver_options_default() with rtol = atol = 1e-12 */
    double newton_tol;          /* |G|_inf <= newton_tol (1 + |u|_inf) and |dz|_inf <= newton_tol (1e-10) */
    int newton_max;             /* iterations (20) */
    double fd_step;             /* dG/dp step h = fd_step (1 + |p|) (1e-6) */
    int coord;                  /* coordinate whose extremes along the orbit are reported (0) */
    int dense_checks;           /* interior dense points per step for extremes and guard approach (8) */
} sd_orbit_options;

sd_orbit_options sd_orbit_options_default(void);

/* One periodic orbit: the section point u of the period-n orbit at p. */
typedef struct {
    double p;                               /* value of the continued parameter */
    int period;
    size_t dim;
    double u[SD_ORBIT_MAX_DIM];             /* section point (t = 0) */
    double M[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM]; /* monodromy, row-major */
    double mu_re[SD_ORBIT_MAX_DIM], mu_im[SD_ORBIT_MAX_DIM]; /* multipliers, |mu| descending */
    double mu_max_abs;
    int stable;                             /* all |mu| < 1 */
    double coord_min, coord_max;            /* extremes of coordinate `coord` along the orbit */
    double approach;                        /* max over guards that never fire on the orbit of
                                               (armed direction) x (guard value): < 0, -> 0 at grazing;
                                               -INFINITY if every guard fires or none is armed */
    int approach_guard;                     /* the guard of `approach` (-1: none) */
    double min_crossing_speed;              /* min |dg/dt| over the orbit's state events (INFINITY: none) */
    size_t nevents;                         /* events along the orbit */
    unsigned long long event_code;          /* hash of the ordered (guard, kind) sequence */
    double residual;                        /* |G|_inf at the solution */
    int iterations;                         /* Newton iterations used */
} sd_orbit;

/* The map and its monodromy at (u, param): Pu = P^n(u), M = DP^n, and the
 * orbit data (extremes, events, guard approach). Any of Pu, M, orb may be
 * NULL. SD_OK or a negative sd_status; err names the failure. */
int sd_orbit_map(const sd_family *f, const double *param, const double *u, const sd_orbit_options *o, double *Pu,
                 double *M, sd_orbit *orb, char *err, size_t errlen);

/* Newton at fixed param from u0 (dim values); out->p = param[ip]. Returns
 * SD_OK or a negative sd_status (SD_ERR_BADARG: bad options, or Newton did
 * not converge in newton_max iterations), err saying why. */
int sd_orbit_shoot(const sd_family *f, const double *param, size_t ip, const double *u0, const sd_orbit_options *o,
                   sd_orbit *out, char *err, size_t errlen);

/* Multipliers of the dim x dim matrix M into orb (mu_re, mu_im, sorted by
 * modulus descending, mu_max_abs, stable). */
int sd_orbit_multipliers(const double *M, size_t dim, sd_orbit *orb);

/* ----- continuation ------------------------------------------------------- */

typedef enum {
    SD_BIF_FOLD = 0,
    SD_BIF_PERIOD_DOUBLING,
    SD_BIF_NEIMARK_SACKER,
    SD_BIF_GRAZING,
    SD_BIF_EVENT_CHANGE,
    SD_BIF_TYPE_COUNT
} sd_bifurcation_type;

/* "fold", "period-doubling", "neimark-sacker", "grazing", "event-change". */
const char *sd_bifurcation_name(int type);

typedef struct {
    size_t param;               /* index of the continued parameter */
    double from, to;            /* the branch starts at p = from and heads for to */
    double lo, hi;              /* branches stay in [lo, hi]; lo == hi (0, 0): [min, max] of from, to */
    double ds, ds_min, ds_max;  /* arclength steps in (u, p) (0.01, 1e-7, 0.05) */
    long max_points;            /* per branch (2000) */
    int pd_depth;               /* period-doubling branch switches followed (0: none) */
    int max_branches;           /* (16) */
    double locate_tol;          /* bracket width in arclength at which a bifurcation is located (1e-10) */
    double graze_tol;           /* |approach| below which an event change counts as grazing (1e-5) */
    sd_orbit_options orbit;
    void (*on_progress)(void *ctx, double fraction); /* fraction of [from, to] covered by branch 0 */
    void *ctx;
    /* Called at every accepted point after the first of a branch (NULL:
     * never); nonzero ends that branch there, without a fault (e.g. it has
     * run onto a branch followed before). */
    int (*stop)(void *stop_ctx, const sd_orbit *o);
    void *stop_ctx;
} sd_continuation_options;

sd_continuation_options sd_continuation_options_default(void);

typedef struct {
    int branch;                 /* 0: the starting branch; k > 0: switched onto at bifurcation `parent` */
    sd_orbit orbit;
} sd_branch_point;

typedef struct {
    int type;                   /* sd_bifurcation_type */
    int branch;                 /* the branch it was found on */
    sd_orbit orbit;             /* the located orbit (for grazing: the last one before the change) */
    double mu_re, mu_im;        /* the critical multiplier (NaN for grazing / event change) */
    double bracket;             /* width in p of the final bracket */
    int child;                  /* branch started here (period doubling), -1: none */
} sd_bifurcation;

typedef struct {
    sd_branch_point *points;
    size_t npoints;
    sd_bifurcation *bifs;
    size_t nbifs;
    int nbranches;
    int status;                 /* SD_OK or the first failure's sd_status */
    char fault[512];            /* where a branch ended on a failure ("" if none) */
} sd_continuation_result;

/* Continues the period-o->orbit.period orbit through u0 at p = from (the
 * other parameters at base[]), with every bifurcation located and, with
 * pd_depth > 0, the doubled branches followed. Returns SD_FAMILY_OK,
 * SD_FAMILY_ERR_ARG (bad options or no orbit at the start: nothing
 * continued, err says why) or SD_FAMILY_ERR_NOMEM. A branch that ends on a
 * failure keeps its points; result->fault says where. */
int sd_orbit_continue(const sd_family *f, const double *base, const double *u0, const sd_continuation_options *o,
                      sd_continuation_result **out, char *err, size_t errlen);
void sd_continuation_result_free(sd_continuation_result *r);
/* Appends src's branches to dst (branch numbers and children shifted past
 * dst's; the first fault kept). 0 or SD_ERR_NOMEM. */
int sd_continuation_result_append(sd_continuation_result *dst, const sd_continuation_result *src);

/* ----- two-parameter continuation of bifurcation curves ------------------------
 *
 * sd_orbit_continue2 follows, in two parameters (param, param2), the curve
 * on which a bifurcation found by sd_orbit_continue persists. The unknowns
 * are z = (u, p, p2) and the extended system H(z) = 0 is
 *   fold             P^n(u) - u = 0,  det(M - I) = 0
 *   period doubling  P^n(u) - u = 0,  det(M + I) = 0
 * and for grazing, with the touched guard k disarmed (the flow continued
 * through the surface as if it were not there, so that H is smooth on
 * both sides of the tangency) and theta the phase of the tangency in the
 * period, z = (u, theta, p, p2):
 *   grazing          P^n(u) - u = 0,  a g_k(x(theta nT)) = 0,
 *                    d/dt [a g_k](x(theta nT)) = 0
 * (a the armed direction of guard k, so a g_k < 0 on the side where it
 * does not fire). One equation fewer than unknowns: a curve, followed by
 * pseudo-arclength (tangent = kernel of DH, corrector on {H = 0,
 * t . (z - z_pred) = 0}); DH by central differences with steps
 * orbit.fd_step (1 + |z_j|); the corrector is a chord Newton with the
 * previous point's DH. Step control as sd_orbit_continue. Each start is
 * followed both ways until the curve leaves the box [lo, hi] x [lo2, hi2]
 * (its last point corrected onto the box edge), closes on itself, reaches
 * max_points, ends at a codimension-two point, or fails.
 *
 * Codimension-two points, located by Illinois / bisection in arclength
 * between consecutive points (to locate_tol), on the curves where they are
 * meaningful:
 *   cusp                fold curve: its direction in the parameter plane
 *                       reverses (both parameters stationary);
 *   fold-flip           fold curve: det(M + I) changes sign; period-doubling
 *                       curve: det(M - I) changes sign;
 *   resonance-1:1       fold curve: a second multiplier at +1
 *                       (tr adj(M - I) changes sign);
 *   resonance-1:2       period-doubling curve: a second multiplier at -1
 *                       (tr adj(M + I) changes sign);
 *   fold-grazing        fold curve: the orbit's event sequence changes with
 *                       a tangency (|approach| or a crossing speed below
 *                       graze_tol); grazing curve: det(M - I) changes sign;
 *   flip-grazing        the same with period doubling / det(M + I);
 *   degenerate-grazing  grazing curve: the curvature d^2/dt^2 [a g_k] at the
 *                       tangency changes sign (the touch becomes cubic);
 *   double-grazing      grazing curve: the disarmed guard reaches zero
 *                       elsewhere along the orbit too;
 *   event-change        the event sequence of the orbit changes without a
 *                       tangency (fold / PD curves) or that of the other
 *                       guards changes (grazing curve).
 * The curve ends at the last four (beyond them H is another system or the
 * orbit no longer exists); the others are reported and passed. */

typedef enum {
    SD_CODIM2_CUSP = 0,
    SD_CODIM2_FOLD_FLIP,
    SD_CODIM2_RESONANCE_1_1,
    SD_CODIM2_RESONANCE_1_2,
    SD_CODIM2_FOLD_GRAZING,
    SD_CODIM2_FLIP_GRAZING,
    SD_CODIM2_DEGENERATE_GRAZING,
    SD_CODIM2_DOUBLE_GRAZING,
    SD_CODIM2_EVENT_CHANGE,
    SD_CODIM2_TYPE_COUNT
} sd_codim2_type;

/* "cusp", "fold-flip", "resonance-1:1", "resonance-1:2", "fold-grazing",
 * "flip-grazing", "degenerate-grazing", "double-grazing", "event-change". */
const char *sd_codim2_name(int type);

typedef struct {
    size_t param, param2;       /* indices of the two parameters (different) */
    double lo, hi, lo2, hi2;    /* the box (lo < hi, lo2 < hi2) */
    double ds, ds_min, ds_max;  /* arclength steps in z (0.01, 1e-6, 0.05) */
    long max_points;            /* per curve and direction (1000) */
    double locate_tol;          /* bracket in arclength of a codim-2 point (1e-9) */
    double graze_tol;           /* a grazing start's |closest approach|, and the tangency
                                   test of an event change on fold / PD curves (1e-5) */
    sd_orbit_options orbit;     /* its period is ignored: each start has its own */
    void (*on_progress)(void *ctx, double fraction); /* fraction of the starts done */
    void *ctx;
} sd_curve_options;

sd_curve_options sd_curve_options_default(void);

typedef struct {
    int curve;                  /* 0-based, in the order of the starts followed */
    int type;                   /* SD_BIF_FOLD, SD_BIF_PERIOD_DOUBLING or SD_BIF_GRAZING */
    double p, p2;               /* the two parameters */
    sd_orbit orbit;             /* the orbit (orbit.p = p); grazing: with guard k disarmed,
                                   which is the orbit itself (it only touches the surface) */
    double test;                /* the defining test function (det(M -+ I), or a g_k): ~ 0 */
    double mu_re, mu_im;        /* the critical multiplier (NaN for grazing) */
    int guard;                  /* grazing: the touched guard k (-1 otherwise) */
    double t_graze;             /* grazing: time of the tangency in [0, nT) (NaN otherwise) */
} sd_curve_point;

typedef struct {
    int type;                   /* sd_codim2_type */
    double bracket;             /* final bracket in arclength */
    sd_curve_point at;
} sd_codim2_point;

typedef struct {
    sd_curve_point *points;     /* curve by curve, each in arclength order */
    size_t npoints;
    sd_codim2_point *special;
    size_t nspecial;
    int ncurves;
    int skipped;                /* starts lying on a curve already followed */
    int status;                 /* SD_OK or the first failure's sd_status */
    char fault[512];            /* where a curve ended on a failure ("" if none) */
} sd_curve_result;

/* Follows the curve through each of the nstarts bifurcations (fold,
 * period-doubling or grazing; other types are skipped and counted in
 * `skipped`) found by sd_orbit_continue in parameter o->param with the
 * other parameters at base[] (base[param2] is the start's second
 * parameter). A start lying on a curve of its type and period already
 * followed (p within 1e-4 (1 + |p|) and u within 1e-3 (1 + |u|) of one of
 * its segments, interpolated at the start's second parameter) is
 * skipped. Returns SD_FAMILY_OK, SD_FAMILY_ERR_ARG (bad options; err says
 * which) or SD_FAMILY_ERR_NOMEM. A start at which the extended system has
 * no solution, and a curve that ends on a failure, set status and fault
 * (the first one) and keep what was found. */
int sd_orbit_continue2(const sd_family *f, const double *base, const sd_bifurcation *starts, size_t nstarts,
                       const sd_curve_options *o, sd_curve_result **out, char *err, size_t errlen);
void sd_curve_result_free(sd_curve_result *r);

#ifdef __cplusplus
}
#endif
#endif
