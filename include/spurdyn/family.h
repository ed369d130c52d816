/* spurdyn/family.h — analyses on a user's own system: a parametrised
 * family of piecewise-smooth systems (spurdyn/solver.h) defined in C, and
 * on it the steady state at one parameter vector, a one-parameter
 * bifurcation sweep with state continuation, a two-parameter map and the
 * basins of attraction over two state coordinates. This is the one
 * analysis engine: spurdyn/sweep.h, map.h, basins.h and response.h are
 * adapters that run the gear configuration on it (spurdyn/gear_family.h:
 * its own runs through sd_family.run, its columns in extra[]), and
 * spurdyn/family_output.h adds checkpointed, resumable runs writing the
 * files `spurdyn plot` draws.
 *
 * The family. For a parameter vector p (nparams doubles) and a start
 * state y0 (dim doubles, at t = 0) the user's make() fills an sd_system
 * (its params pointing into `storage`, storage_size zeroed bytes the
 * library allocates for this one trajectory — so no user allocation, and
 * every worker thread has its own discrete state), optionally the
 * sd_tangent_system (it comes zeroed; leave jacobian NULL when there is
 * none: then no TLE can be asked for) and the forcing period T. make must
 * set the discrete state in storage to agree with y0, must not keep
 * pointers to p or y0, and is called concurrently from worker threads
 * with the same ctx (read it only). The vector field must be T-periodic in
 * t: every run starts at t = 0 and lasts a whole number of periods, so a
 * run's final state is a state at forcing phase 0, the phase the next
 * run of a continuation starts from. release (optional) is called before
 * the storage is freed.
 *
 *   static int make(void *ctx, const double *p, const double *y0, void *storage,
 *                   sd_family_instance *in, char *err, size_t errlen)
 *   {   duffing *q = storage;  q->F = p[0]; ...
 *       in->sys = (sd_system){2, rhs, 0, NULL, NULL, NULL, NULL, q};
 *       in->tan.jacobian = jacobian;
 *       in->period = 2 * M_PI;
 *       return 0; }  // nonzero (with err) when p is not admissible
 *   sd_family fam = {.dim = 2, .nparams = 1, .storage_size = sizeof(duffing), .make = make};
 *
 * One run (sd_family_steady) at p from y0: `transient` periods
 * discarded, then `periods` periods recorded: the Poincaré points
 * y(t_rec + i T), i = 1 .. periods (t_rec = transient T), the minimum and
 * maximum of coordinate `coord` and, when guard >= 0, the grazing
 * indicator min |g_guard| (the user guard's value) — both over the step
 * ends, dense_checks interior dense-output points of every step, the
 * window's start and the states before and after every event of the
 * window (so a guard that fires gives 0: contact; a value that tends to 0
 * along a sweep announces grazing). Period: sd_detect_period_strided
 * (spurdyn/classify.h) with max_period and period_tol. TLE (tle 1, or
 * tle 2 and no period detected — the class of a periodic run does not
 * need it):
 * sd_lyapunov_variational from the final state at t_end with
 * sd_lyap_options_default(), transient 0, tle_periods periods (0: as
 * `periods`), nexp 1, the run's solver options; its top_error is the
 * block-mean standard error. Motion: sd_classify (spurdyn/classify.h)
 * with the period, the TLE and its error, and the Poincaré points.
 *
 * Model hooks (sd_family.run, .tle, .summary, below): a model may
 * integrate a run itself (then it gives at most periods + 1 Poincaré
 * points) and add up to SD_FAMILY_MAX_EXTRA columns to every row; the
 * period detector, the TLE policy and the classifier stay the engine's.
 *
 * The sweep (sd_family_sweep_run): parameter `param` stepped over the
 * values sd_sweep_value(from, to, points, i) (spurdyn/grid.h) with the
 * other parameters at base[]; "up" visits i = 0, 1, ..., "down" the
 * reverse; each direction is one segment starting from y0 and continuing
 * from the previous value's final state (so up and down follow different
 * branches where attractors coexist: hysteresis, jumps). The segments are
 * independent, run on sd_map_parallel (spurdyn/pool.h), each writing only
 * its own rows; the result is bit-identical for any thread count. Rows:
 * up before down, each in visiting order. A failing value ends its
 * segment (continuation past a failed state is meaningless) with the rows
 * before it; the other segment runs to its end; result->fault names the
 * first failure in row order and the return is SD_FAMILY_ERR_FAULT.
 *
 * The map (sd_family_map_run): parameters x.index and y.index over two
 * grids (y outer), the others at base[], every point one run from the
 * same y0 (no continuation). Points are dynamically scheduled on
 * sd_map_parallel and stored at their own index (bit-identical for any
 * thread count); on a failure the result holds exactly the points before
 * the first failing index (as spurdyn/pool.h).
 *
 * The basins (sd_family_basins_run): at fixed param[], state coordinates
 * x.index and y.index over two grids (y outer), the other coordinates
 * from y0; one run per cell (sd_family_basins_options_default sets
 * run.tle = 2: a TLE only for cells without a period), the
 * attractor described by its Poincaré set and matched in row-major cell
 * order with the gear basins' rule (src/analysis/attractor.h; tolerance
 * run.period_tol): periodic cells by period and points, the others by
 * motion class (chaotic, quasi-periodic, unresolved) and overlapping
 * bounding boxes. Numbering by first appearance, independent of the
 * thread count. Faults as for the map.
 *
 * Errors. Every function checks its options first (sd_family_*_check,
 * which also calls make at the end values to verify what it returns: dim,
 * a positive period, a guard index < nguards, a Jacobian when tle is
 * asked for) and returns SD_FAMILY_ERR_ARG with one line in err naming
 * the field (e.g. "sweep.points = 1 (allowed: integer in [2, 1000000])")
 * without running anything. No global state; the family, base and y0 are
 * only read and must stay valid during the call.
 */
#ifndef SPURDYN_FAMILY_H
#define SPURDYN_FAMILY_H

#include <stddef.h>

#include "spurdyn/classify.h"
#include "spurdyn/solver.h"
#include "spurdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SD_FAMILY_MAX_DIM 64
#define SD_FAMILY_MAX_PARAMS 64
/* Section points kept of a non-periodic attractor in basins (the first ones). */
#define SD_FAMILY_FREE_POINTS 64

/* ----- the family --------------------------------------------------------- */

typedef struct {
    sd_system sys;           /* dim must equal the family's */
    sd_tangent_system tan;   /* zeroed on entry; jacobian NULL: no TLE */
    double period;           /* forcing period T > 0 */
} sd_family_instance;

typedef int (*sd_family_make_fn)(void *ctx, const double *param, const double *y0, void *storage,
                                 sd_family_instance *inst, char *err, size_t errlen);

struct sd_family_run_options_;
struct sd_family_trace_;

/* Optional model hooks (all NULL: the engine integrates the system itself).
 * run: the model's own integration of one run from y0 at t = 0 over
 *   o->transient + o->periods periods (the gear pair: sd_simulate, with its
 *   exact linear segments, uniform samples and impact peaks); it stores
 *   its Poincaré points (at most o->periods + 1, oldest first) and the
 *   final state in *t, the extremes of o->coord and its extra columns, and
 *   may report its progress through t->progress. Returns SD_OK or a
 *   negative sd_status with one line in err.
 * tle: the top Lyapunov exponent from the final state (the engine's:
 *   sd_lyapunov_variational over the instance's tangent system).
 * summary: after the engine's own run, the model's columns from its
 *   discrete state in storage (e.g. impact counts its event map kept) and
 *   the run's trace; extra[0 .. nextra) are then in every row. */
typedef int (*sd_family_run_fn)(void *ctx, void *storage, const sd_family_instance *inst, const double *y0,
                                const struct sd_family_run_options_ *o, struct sd_family_trace_ *t, char *err,
                                size_t errlen);
typedef int (*sd_family_tle_fn)(void *ctx, void *storage, const sd_family_instance *inst, const double *y_end,
                                const struct sd_family_run_options_ *o, double *tle, double *tle_error, char *err,
                                size_t errlen);
typedef void (*sd_family_summary_fn)(void *ctx, const void *storage, const struct sd_family_trace_ *t,
                                     double *extra);

#define SD_FAMILY_MAX_EXTRA 24

typedef struct {
    size_t dim;                       /* state dimension, 1 .. SD_FAMILY_MAX_DIM */
    size_t nparams;                   /* parameter vector length, 0 .. SD_FAMILY_MAX_PARAMS */
    size_t storage_size;              /* zeroed bytes per trajectory for the system's params */
    sd_family_make_fn make;
    void (*release)(void *ctx, void *storage); /* optional */
    void *ctx;                        /* shared, read-only */
    const char *const *param_names;   /* optional: nparams names for messages */
    sd_family_run_fn run;             /* optional model hooks, above */
    sd_family_tle_fn tle;
    sd_family_summary_fn summary;
    size_t nextra;                    /* model columns per row, 0 .. SD_FAMILY_MAX_EXTRA */
    const char *const *extra_names;   /* optional: their names */
} sd_family;

/* ----- one steady-state run ----------------------------------------------- */

typedef struct sd_family_run_options_ {
    sd_solver_options solver;   /* sd_solver_options_default() */
    long transient;             /* periods discarded (200) */
    long periods;               /* periods recorded = Poincaré points (200), 1 .. 10^7 */
    int max_period;             /* largest period searched (64), 1 .. 10000 */
    double period_tol;          /* (1e-6) */
    int coord;                  /* coordinate of coord_min/max (0) */
    int guard;                  /* guard index of the grazing indicator, -1: none (-1) */
    int dense_checks;           /* interior dense points per step for the extremes (4), 0 .. 1000 */
    int tle;                    /* top Lyapunov exponent: 0 none, 1 every run, 2 only runs
                                   without a detected period (0) */
    long tle_periods;           /* its averaging periods, 0: = periods (0) */
    sd_classify_options classify; /* sd_classify_options_default() */
} sd_family_run_options;

sd_family_run_options sd_family_run_options_default(void);

typedef struct {
    int status;                 /* SD_OK or a negative sd_status */
    int period;                 /* 0: none up to max_period */
    double tle, tle_error;      /* NaN when not requested */
    sd_motion motion;
    double coord_min, coord_max;
    double guard_min;           /* min |g_guard| over the window; NaN when guard < 0 */
    long npoincare;             /* Poincaré points recorded (periods; a model's run may give periods + 1) */
    double extra[SD_FAMILY_MAX_EXTRA]; /* the model's columns (sd_family.nextra) */
} sd_family_steady_result;

/* What one run leaves behind (filled by the engine or the model's run). */
typedef struct sd_family_trace_ {
    double *poincare;           /* room for (periods + 1) dim doubles */
    long npoincare;
    double *y_end;              /* dim doubles */
    double t_end;
    double coord_min, coord_max, guard_min;
    double extra[SD_FAMILY_MAX_EXTRA];
    double period_tol;          /* > 0: the model's own tolerance for this run's period (its
                                   configuration may vary it); 0: run.period_tol */
    void (*progress)(void *ctx, double fraction); /* of this run; NULL: none */
    void *progress_ctx;
} sd_family_trace;

enum {
    /* the family engine's names of sd_status codes (spurdyn/status.h) */
    SD_FAMILY_OK = SD_OK,
    SD_FAMILY_ERR_ARG = SD_ERR_INPUT,   /* bad options; nothing ran */
    SD_FAMILY_ERR_FAULT = SD_ERR_FAULT, /* a run failed; partial result */
    SD_FAMILY_ERR_NOMEM = SD_ERR_NOMEM,
    SD_FAMILY_ERR_IO = SD_ERR_IO,       /* spurdyn/family_output.h: a file cannot be written */
    SD_FAMILY_STOPPED = SD_STOPPED      /* should_stop or a hook asked to stop; *out is NULL */
};

/* Checks the family and run options (make is called once at param, y0).
 * 0 or SD_FAMILY_ERR_ARG with one line in err. */
int sd_family_steady_check(const sd_family *f, const double *param, const double *y0,
                           const sd_family_run_options *o, char *err, size_t errlen);

/* One run. poincare: room for (o->periods + 1) * dim doubles (required), y_end:
 * dim doubles or NULL. Returns SD_FAMILY_OK, SD_FAMILY_ERR_ARG (nothing ran) or
 * SD_FAMILY_ERR_FAULT (out->status says why, err names the place). */
int sd_family_steady(const sd_family *f, const double *param, const double *y0, const sd_family_run_options *o,
                     double *poincare, double *y_end, sd_family_steady_result *out, char *err, size_t errlen);

/* ----- grids ---------------------------------------------------------------- */

typedef struct {
    size_t index;        /* parameter index (sweep, map) or state coordinate (basins) */
    double from, to;     /* values sd_sweep_value(from, to, points, i) */
    long points;         /* sweep: >= 2; map, basins: >= 1 (1: from == to) */
} sd_family_axis;

/* ----- the sweep ------------------------------------------------------------ */

enum { SD_FAMILY_UP = 1, SD_FAMILY_DOWN = 2 };

struct sd_family_row_;
struct sd_family_sweep_result_;
struct sd_work_source_;

typedef struct {
    sd_family_axis param;       /* the swept parameter */
    int directions;             /* SD_FAMILY_UP | SD_FAMILY_DOWN (UP) */
    const double *base;         /* nparams values; base[param.index] is ignored */
    const double *y0;           /* dim: start state of each segment */
    sd_family_run_options run;
    int threads;                /* 0: online cores */
    void (*on_progress)(void *ctx, double fraction); /* caller's thread only; NULL: none */
    void *ctx;
    /* Variants: further families (same dim and nparams) swept alongside
     * the first, each with its own segments after the previous family's
     * (the gear pair: impact on and off). labels: one per family (the
     * first included) for fault messages, e.g. "impact on"; NULL: none. */
    const sd_family *const *variants;
    size_t nvariants;
    const char *const *labels;
    /* Chunks: 0 or 1 none; K > 1 cuts each segment's visiting positions
     * into K consecutive chunks [c n / K, (c+1) n / K), each its own unit
     * of work, started from y0 carried through the `overlap` values before
     * it (run, not recorded). Units: segment x K + chunk. */
    long chunks, overlap;
    /* Resuming: rows of an earlier run of the same sweep (each unit's
     * first values in visiting order, matched by family and direction);
     * the unit continues from the last one's final state, so the result is
     * bit-identical to an uninterrupted run. on_value: after each computed
     * row (unit, its position k among the unit's recorded rows, the row,
     * its Poincaré points and final state), from workers but never
     * concurrently; nonzero stops. should_stop: polled before each value.
     * source: the units taken from another process's sequence
     * (spurdyn/pool.h); the result then holds the units run here only. */
    const struct sd_family_sweep_result_ *resume;
    int (*on_value)(void *hook_ctx, size_t unit, size_t k, const struct sd_family_row_ *row, const double *poincare,
                    const double *end);
    int (*should_stop)(void *hook_ctx);
    void *hook_ctx;
    const struct sd_work_source_ *source;
} sd_family_sweep_options;

sd_family_sweep_options sd_family_sweep_options_default(void);

typedef struct sd_family_row_ {
    double value;
    int direction;               /* SD_FAMILY_UP or SD_FAMILY_DOWN */
    size_t family;               /* 0: the first family, i: variants[i - 1] */
    sd_family_steady_result r;
    size_t poincare_first;       /* points poincare[dim first .. dim (first + count)) */
    size_t poincare_count;       /* = r.npoincare */
} sd_family_row;

typedef struct sd_family_sweep_result_ {
    size_t dim;
    sd_family_row *rows;         /* family by family, up before down, chunks in order, visiting order */
    size_t nrows;
    double *poincare;            /* dim-strided */
    size_t npoincare;
    double *end;                 /* final state of each row: end[dim i ..) */
    size_t segments, values_total;
    int status;                  /* SD_OK or the first failure's sd_status */
    char fault[512];             /* "name = value (direction up[, label]): why" */
} sd_family_sweep_result;

int sd_family_sweep_check(const sd_family *f, const sd_family_sweep_options *o, char *err, size_t errlen);
int sd_family_sweep_run(const sd_family *f, const sd_family_sweep_options *o, sd_family_sweep_result **out,
                        char *err, size_t errlen);
void sd_family_sweep_result_free(sd_family_sweep_result *r);

/* ----- the map ---------------------------------------------------------------- */

struct sd_family_map_point_;

typedef struct {
    sd_family_axis x, y;         /* parameter indices (different); y outer */
    const double *base;          /* nparams values */
    const double *y0;            /* dim: start state of every point */
    sd_family_run_options run;
    int threads;
    void (*on_progress)(void *ctx, double fraction);
    void *ctx;
    const char *label;           /* for fault messages, e.g. "impact on"; NULL: none */
    /* Resuming and hooks as spurdyn/map.h: resume_done[i] != 0 takes
     * resume_points[i] (its values must be the grid's) instead of running
     * point i; on_point after each computed point (never concurrently,
     * nonzero stops); should_stop polled before each point; source: the
     * points from another process's sequence, then only passed to
     * on_point, not kept (npoints 0). */
    const unsigned char *resume_done;
    const struct sd_family_map_point_ *resume_points;
    int (*on_point)(void *hook_ctx, size_t index, const struct sd_family_map_point_ *p);
    int (*should_stop)(void *hook_ctx);
    void *hook_ctx;
    const struct sd_work_source_ *source;
} sd_family_map_options;

sd_family_map_options sd_family_map_options_default(void);

typedef struct sd_family_map_point_ {
    double x_value, y_value;
    sd_family_steady_result r;
} sd_family_map_point;

typedef struct {
    sd_family_map_point *points; /* row-major, y outer: index iy nx + ix */
    size_t npoints, nx, ny, total;
    int status;
    char fault[512];
} sd_family_map_result;

int sd_family_map_check(const sd_family *f, const sd_family_map_options *o, char *err, size_t errlen);
int sd_family_map_run(const sd_family *f, const sd_family_map_options *o, sd_family_map_result **out, char *err,
                      size_t errlen);
void sd_family_map_result_free(sd_family_map_result *r);

/* ----- the basins ----------------------------------------------------------- */

/* A cell's attractor as a checkpoint keeps it: period, TLE (NaN when
 * periodic), motion, the bounding box of its section points (2 dim: min,
 * max per coordinate) and its description's npts points. */
typedef struct {
    int period;
    sd_motion motion;
    double tle;
    const double *box;
    size_t npts;
    const double *pts;
} sd_family_cell_state;

enum { SD_FAMILY_MATCH_MOTION = 0, SD_FAMILY_MATCH_TLE_SIGN = 1 };

typedef struct {
    sd_family_axis x, y;         /* state coordinates (different); y outer */
    const double *param;         /* nparams values */
    const double *y0;            /* dim: the other coordinates of every start state */
    sd_family_run_options run;   /* tle = 2 by default here */
    int threads;
    void (*on_progress)(void *ctx, double fraction);
    void *ctx;
    /* Non-periodic attractors match by motion class (SD_FAMILY_MATCH_MOTION)
     * or by the sign of the TLE (SD_FAMILY_MATCH_TLE_SIGN: chaotic = TLE > 0,
     * the gear basins' rule). */
    int match;
    const char *const *axis_names; /* 2 names for messages ("x0", "v0"); NULL: y[i] */
    /* Resuming and hooks as for the map: resume_done[i] takes
     * resume_cells[i]; on_cell after each computed cell (never
     * concurrently, nonzero stops); should_stop before each cell; source:
     * cells from another process's sequence, only reported: the result has
     * no cells and no attractors (numbering needs them all). */
    const unsigned char *resume_done;
    const sd_family_cell_state *resume_cells;
    int (*on_cell)(void *hook_ctx, size_t index, const sd_family_cell_state *cell);
    int (*should_stop)(void *hook_ctx);
    void *hook_ctx;
    const struct sd_work_source_ *source;
} sd_family_basins_options;

sd_family_basins_options sd_family_basins_options_default(void);

typedef struct {
    double x0, y0;               /* the cell's two start coordinates */
    int attractor;               /* 1-based */
    int period;
    sd_motion motion;
} sd_family_cell;

typedef struct {
    int period;                  /* 0: non-periodic */
    sd_motion motion;
    double tle, tle_error;       /* of the representative (NaN for periodic ones) */
    size_t first_cell, cells;
    size_t point_first, point_count; /* points[dim first ..): p points, or the first <= 64 */
} sd_family_attractor;

typedef struct {
    size_t dim;
    sd_family_cell *cells;       /* row-major, y outer */
    size_t ncells, nx, ny, total;
    sd_family_attractor *attractors;
    size_t nattractors;
    double *points;              /* dim-strided */
    size_t npoints;
    double *boxes;               /* 2 dim per attractor: min, max of each coordinate */
    int status;
    char fault[512];
} sd_family_basins_result;

int sd_family_basins_check(const sd_family *f, const sd_family_basins_options *o, char *err, size_t errlen);
int sd_family_basins_run(const sd_family *f, const sd_family_basins_options *o, sd_family_basins_result **out,
                         char *err, size_t errlen);
void sd_family_basins_result_free(sd_family_basins_result *r);

#ifdef __cplusplus
}
#endif
#endif
