/* spurdyn/map.h — two-parameter maps: a grid of values of two real
 * configuration keys (e.g. model.omega x model.load), one independent
 * steady-state simulation per grid point, run on a POSIX thread pool with
 * dynamic scheduling; per point the detected period, optionally the top
 * Lyapunov exponent, the extremes of x, the disengaged time fraction and
 * whether back contact occurred. The gear front end over the engine
 * (src/pair/map.c); the parallel loop it runs on is spurdyn/pool.h.
 *
 *   sd_map_options o = sd_map_options_default();
 *   o.x = (sd_map_axis){"model.omega", 0.5, 2.0, 31};
 *   o.y = (sd_map_axis){"model.load", 0.05, 0.5, 10};
 *   sd_map_result *r;
 *   char err[512];
 *   int rc = sd_map_run(config, &o, &r, err, sizeof err);
 *   // rc == SD_MAP_ERR_ARG: nothing ran, r == NULL, err says why.
 *   // otherwise r->points[0 .. r->npoints) row-major (y outer, x inner);
 *   // rc == SD_MAP_ERR_FAULT: the point at index r->npoints failed
 *   // (r->fault names it) and the points before it are all there.
 *   sd_map_result_free(r);
 *
 * Axis values: v_i = sd_sweep_value(from, to, points, i) (spurdyn/sweep.h:
 * v_0 = from, v_{points-1} = to exactly, rounded to 15 significant digits
 * in between). points == 1 (then from == to) gives the single value from.
 * Point (ix, iy) has index iy * x.points + ix.
 *
 * Per point (the family engine's map, spurdyn/family.h, over the gear
 * family of both keys, spurdyn/gear_family.h): the model a configuration
 * with x.key = v_ix and y.key = v_iy ("%.17g") and, when impact >= 0,
 * impact.enabled gives (model keys change the base pair's model in place,
 * other keys rebuild the pair), and sd_simulate runs
 * solver.transient + solver.periods periods (mesh periods, or revolutions
 * of the faulty gear with fault.gear) from (initial.x,
 * initial.v) at tau = 0 — every point starts from the same configured
 * state, there is no continuation from a neighbouring point (so where
 * attractors coexist the map shows the one whose basin holds the initial
 * state; spurdyn/basins.h maps the basins, spurdyn/sweep.h follows
 * branches). x_min and x_max are taken over the uniform samples
 * (output.samples_per_period, 64 if 0) and the events of the recorded
 * window. TLE (tle != 0): sd_gear_top_exponent continuing the point's run
 * in its final discrete state, transient 0, periods = solver.periods,
 * nexp 1 and the simulation's solver options (as the sweep).
 *
 * Determinism: a point's result depends only on the configuration and its
 * two values, and is stored at its own index; workers take the next index
 * from an atomic counter (dynamic scheduling), so the result is
 * bit-identical for any thread count.
 *
 * Faults: when a point fails (the pair cannot be built there, status
 * SD_ERR_BADARG, or the simulation or the TLE ends with an error), points
 * with a larger index that have not started yet are skipped, the others
 * run to their end; every point with a smaller index still runs. The
 * result then holds exactly the points before the first failing index in
 * row-major order — the same points whatever the thread count.
 *
 * Nothing here has global state; the caller's configuration is only read.
 */
#ifndef SPURDYN_MAP_H
#define SPURDYN_MAP_H

#include <stddef.h>

#include "spurdyn/config.h"
#include "spurdyn/pool.h"
#include "spurdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ----- the map ----------------------------------------------------------- */

typedef struct {
    const char *key;     /* "section.key" of a real-valued (SD_CFG_DOUBLE) key */
    double from, to;     /* A and B */
    long points;         /* >= 1 (1: from == to) */
} sd_map_axis;

struct sd_map_point_; /* sd_map_point, below */

typedef struct {
    sd_map_axis x, y;    /* y is the outer (slow) index; x.key != y.key */
    int impact;          /* -1: impact.enabled as configured, 0: off, 1: on */
    int tle;             /* compute the top Lyapunov exponent per point */
    int points_only;     /* no uniform samples: x_min, x_max NaN, every other column the same bit for
                            bit (as sd_sweep_options.points_only) */
    int threads;         /* worker threads; 0: number of online cores */
    void (*on_progress)(void *ctx, double fraction); /* caller's thread only; NULL: none */
    void *ctx;
    /* Resuming (spurdyn/checkpoint.h), all optional (NULL: none).
     * resume_done / resume_points: arrays of x.points * y.points entries;
     * resume_done[i] != 0 marks point i as finished by an earlier run of
     * the same map, and resume_points[i] is taken instead of computed (its
     * x_value, y_value must be the grid values, else the point fails with
     * SD_ERR_BADARG). Only read.
     * on_point: called after each computed point (not for resumed ones)
     * with its index; from worker threads but never concurrently. Nonzero
     * stops the map (as should_stop).
     * should_stop: polled before each point; once it returns nonzero no
     * point starts (those running finish and are passed to on_point) and
     * sd_map_run returns SD_MAP_STOPPED — unless a point before every
     * stopped one failed, which is the ordinary SD_MAP_ERR_FAULT result.
     * Must be safe to call from any thread. */
    const unsigned char *resume_done;
    const struct sd_map_point_ *resume_points;
    int (*on_point)(void *hook_ctx, size_t index, const struct sd_map_point_ *p);
    int (*should_stop)(void *hook_ctx);
    void *hook_ctx;
    /* Points taken from another process's sequence (see sd_work_source
     * above; NULL: all points run here). With a source the points are
     * only passed to on_point, not kept: the result has npoints 0 (so
     * that no rank of a distributed run holds the whole grid). */
    const sd_work_source *source;
} sd_map_options;

/* No axes, impact -1, tle 0, threads 0, no progress, no resume or hooks. */
sd_map_options sd_map_options_default(void);

typedef struct sd_map_point_ {
    double x_value, y_value;
    int period;                  /* detected period (model periods: mesh periods or, with fault.gear,
                                    revolutions), 0: none up to output.max_period */
    double tle;                  /* NaN when not requested */
    double tle_error;            /* its standard error; NaN without TLE */
    int motion;                  /* sd_motion (spurdyn/classify.h) from period, TLE and Poincaré points */
    double x_min, x_max;         /* over the recorded window; NaN with points_only */
    double disengaged_fraction;  /* time fraction in the disengaged state */
    int back_contact;            /* 1: the back flank reached (sd_sim_summary.reaches_back) */
    int impact;                  /* impact.enabled of the run */
} sd_map_point;

typedef struct {
    sd_map_point *points;        /* row-major, y outer */
    size_t npoints;              /* points completed: all with index < npoints */
    size_t nx, ny, total;        /* total = nx * ny */
    int status;                  /* SD_OK or the failed point's status (SD_ERR_BADARG: pair not buildable) */
    char fault[512];             /* "" or "model.omega = 1.25, model.load = 0.1 (impact on): ..." */
} sd_map_result;

enum {
    /* the map's names of sd_status codes (spurdyn/status.h) */
    SD_MAP_OK = SD_OK,
    SD_MAP_ERR_ARG = SD_ERR_INPUT,   /* bad options or configuration; nothing ran */
    SD_MAP_ERR_FAULT = SD_ERR_FAULT, /* a point failed; partial result */
    SD_MAP_ERR_NOMEM = SD_ERR_NOMEM,
    SD_MAP_STOPPED = SD_STOPPED      /* should_stop or on_point asked to stop; *out is NULL */
};

/* Checks without running: both keys exist, are real-valued and differ;
 * from/to finite; points in [1, 100000] with from != to for points >= 2
 * and from == to for points == 1; at most 10^8 points in all; impact in
 * {-1, 0, 1}; threads >= 0; the four corner values within the keys'
 * bounds and the pair buildable there. Returns 0 or SD_MAP_ERR_ARG with
 * one line naming the option (--x, --y, --impact, --threads) and what is
 * allowed. */
int sd_map_check(const sd_config *c, const sd_map_options *o, char *err, size_t errlen);

/* Runs the map (after sd_map_check). On SD_MAP_OK and SD_MAP_ERR_FAULT *out
 * holds the result; on other codes *out is NULL and err says why. */
int sd_map_run(const sd_config *c, const sd_map_options *o, sd_map_result **out, char *err, size_t errlen);
void sd_map_result_free(sd_map_result *r);

#ifdef __cplusplus
}
#endif
#endif
