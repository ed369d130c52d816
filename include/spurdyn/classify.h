/* spurdyn/classify.h — motion classification of a steady state from its
 * detected period, its top Lyapunov exponent (TLE) with the exponent's
 * error estimate, and its Poincaré set: periodic-n, quasi-periodic,
 * chaotic or unresolved. Works for any system (dim-strided section
 * points); for the gear model dim = 2 and the points are (x, v)
 * interleaved, as spurdyn/simulate.h and spurdyn/sweep.h record them.
 *
 *   sd_classify_options o = sd_classify_options_default();
 *   sd_classify_result c;
 *   sd_classify(row->period, row->tle, tle_error, pts, npts, 2, &o, &c);
 *   printf("%s\n", sd_motion_label(&c, buf, sizeof buf));  // "periodic-2"
 *
 * The rule, in this order (band = max(k_sigma * tle_error, tle_floor)):
 *   1. period n > 0 (sd_detect_period: the section points repeat within
 *      period_tol)                                       -> periodic-n;
 *      the TLE is not consulted (it may be NaN): a repetition to 1e-6 over
 *      2 max_period comparisons is a stronger statement than a finite-time
 *      exponent, and a chaotic orbit does not repeat.
 *   2. TLE or its error not finite (not computed)        -> unresolved.
 *   3. TLE > band                                        -> chaotic.
 *   4. |TLE| <= band and the closed-curve test below passes on the
 *      Poincaré set                                      -> quasi-periodic.
 *   5. otherwise                                         -> unresolved:
 *      TLE < -band without a detected period (a periodic orbit of a
 *      period above max_period, or a transient not yet settled), or a TLE
 *      indistinguishable from 0 on a set that is not a closed curve (a
 *      finite set, a near-resonant torus whose points cluster, a weakly
 *      chaotic set that the exponent does not resolve).
 * The floor tle_floor (default 2e-3 per unit of the system's time) stands
 * for the bias of a finite-time estimate of a zero exponent, O(1/T) for an
 * averaging time T (1000 periods of 2 pi give ~1e-4 to 1e-3), and for
 * exponents too small to matter on the time scales simulated; k_sigma
 * (default 3) makes a positive verdict a 3-sigma one against the
 * block-mean standard error of spurdyn/lyapunov.h.
 *
 * Closed-curve test (sd_curve_test). An invariant circle of the Poincaré
 * map carries points that fill it densely and evenly (for an irrational
 * rotation the gaps take at most three lengths: the three-gap theorem).
 * On the last min(n, SD_CURVE_MAX_POINTS) points, each coordinate scaled
 * by its range over them (coordinates with zero range are dropped):
 *   a. at least min_points points and at least two coordinates with a
 *      range;
 *   b. not a finite set: at most a fraction dup_fraction (default 1 %) of
 *      the points have a neighbour closer than dup_tol (default 1e-6, in
 *      scaled units);
 *   c. the greedy nearest-neighbour tour has no large gap: a path grown
 *      from the first point at both ends (each step adds the unvisited
 *      point nearest to either end, at that end), closed by joining its
 *      ends; its longest edge <= gap_factor (default 8) times its mean
 *      edge. On a densely sampled curve the path follows the curve in both
 *      directions and closes with a short edge; on a finite set of
 *      clusters or a two-dimensional cloud it has to jump. (Growing one
 *      end only zig-zags around the start point, whose two curve
 *      neighbours are equally near, and then the closing edge crosses the
 *      tour.)
 *   d. the tour does not cross itself: at most max_crossings (default 0)
 *      proper intersections of non-adjacent edges in the plane of
 *      coordinates plane[0], plane[1] (default 0, 1; a curve through a
 *      plane projection is only checked there).
 * Why this and not a correlation dimension: the tour test is
 * deterministic, needs a few hundred points rather than the 10^4 or more a
 * dimension estimate needs for a scaling range, and tests the property
 * itself (one connected closed curve, no gaps, no crossings) instead of a
 * number near 1 that a lamellar chaotic set or a long periodic orbit can
 * also produce at the scales available. It is O(n^2) in time (n <=
 * SD_CURVE_MAX_POINTS) and O(n) in memory. A curve that folds back closer
 * to itself than the point spacing can fail (d) — more points resolve it;
 * that gives "unresolved", never a wrong "chaotic".
 *
 * No global state; all functions are thread-safe.
 */
#ifndef SPURDYN_CLASSIFY_H
#define SPURDYN_CLASSIFY_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SD_CURVE_MAX_POINTS 4096

typedef enum {
    SD_MOTION_UNRESOLVED = 0,
    SD_MOTION_PERIODIC = 1,
    SD_MOTION_QUASIPERIODIC = 2,
    SD_MOTION_CHAOTIC = 3
} sd_motion;

typedef struct {
    double k_sigma;       /* chaotic: TLE > k_sigma * error (3) ... */
    double tle_floor;     /* ... and TLE > tle_floor; zero: |TLE| <= max of both (2e-3) */
    size_t min_points;    /* curve test: fewest section points (64) */
    double dup_tol;       /* coincident points: closer than this, scaled (1e-6) */
    double dup_fraction;  /* largest fraction of coincident points (0.01) */
    double gap_factor;    /* longest tour edge <= gap_factor x mean edge (8) */
    size_t max_crossings; /* self-crossings of the tour allowed (0) */
    int plane[2];         /* coordinates of the crossing test (0, 1) */
} sd_classify_options;

sd_classify_options sd_classify_options_default(void);

/* What the closed-curve test measured. */
typedef struct {
    int pass;             /* 1: a closed invariant curve */
    size_t points;        /* points tested */
    size_t duplicates;    /* points with a neighbour within dup_tol */
    double gap_ratio;     /* longest / mean tour edge (NaN if not reached) */
    size_t crossings;     /* proper self-intersections of the tour */
    const char *reason;   /* "" on pass, else which criterion failed (static text) */
} sd_curve_stats;

typedef struct {
    sd_motion motion;
    int period;           /* n for periodic, else 0 */
    double band;          /* max(k_sigma * error, tle_floor) (NaN when the TLE is not finite) */
    sd_curve_stats curve; /* points = 0, reason "not tested" unless step 4 ran it */
} sd_classify_result;

/* Classifies (the rule above). pts: n points, dim coordinates each,
 * oldest first (may be NULL when n = 0). Returns 0, SD_ERR_BADARG (bad
 * options: negative or NaN tolerances, plane outside [0, dim) or both
 * equal, dim 0) or SD_ERR_NOMEM; out is filled on 0. */
int sd_classify(int period, double tle, double tle_error, const double *pts, size_t n, size_t dim,
                const sd_classify_options *o, sd_classify_result *out);

/* The closed-curve test alone (criteria a-d). Returns 0 (stats filled),
 * SD_ERR_BADARG or SD_ERR_NOMEM. */
int sd_curve_test(const double *pts, size_t n, size_t dim, const sd_classify_options *o, sd_curve_stats *stats);

/* Checks the options: 0, or SD_ERR_BADARG with one line in err naming the
 * field and what is allowed. */
int sd_classify_check(const sd_classify_options *o, size_t dim, char *err, size_t errlen);

/* "periodic", "quasi-periodic", "chaotic", "unresolved". */
const char *sd_motion_name(sd_motion m);

/* "periodic-3", "quasi-periodic", ... into buf; returns buf. */
const char *sd_motion_label(const sd_classify_result *c, char *buf, size_t n);

/* sd_detect_period (spurdyn/simulate.h) for dim-strided points: smallest
 * p <= max_p with |P_i - P_{i-p}|_k <= tol (1 + sum_k |P_i,k|) in every
 * coordinate k for the last comparisons available (up to 2 max_p); 0 if
 * none. For dim = 2 it equals sd_detect_period. */
int sd_detect_period_strided(const double *pts, long n, size_t dim, int max_p, double tol);

#ifdef __cplusplus
}
#endif
#endif
