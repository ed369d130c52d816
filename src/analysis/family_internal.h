/* family_internal.h — internal: the checks and names shared by the family
 * analyses (family.c, family_sweep.c, family_map.c, family_basins.c, orbit.c). */
#ifndef SPURDYN_ANALYSIS_FAMILY_INTERNAL_H
#define SPURDYN_ANALYSIS_FAMILY_INTERNAL_H

#include <pthread.h>
#include <stddef.h>
#include <stdio.h>

#include "spurdyn/family.h"
#include "spurdyn/pool.h"

/* One line into err (when there is room for it) and SD_FAMILY_ERR_ARG. */
#define FAIL(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); return SD_FAMILY_ERR_ARG; } while (0)

/* The family itself and the run options (make not called). */
int sd_family_check_basic_(const sd_family *f, const sd_family_run_options *o, char *err, size_t errlen);

/* An axis: finite ends, points in [min_points, 1000000], from == to
 * exactly when points == 1, index < limit. what: "sweep.param", ... */
int sd_family_check_axis_(const sd_family_axis *a, long min_points, size_t limit, const char *what, char *err,
                          size_t errlen);

/* n finite doubles (v non-NULL). */
int sd_family_check_vector_(const double *v, size_t n, const char *what, char *err, size_t errlen);

/* "name = value" of parameter i (param_names or "p[i]") into buf. */
const char *sd_family_param_name_(const sd_family *f, size_t i, char *buf, size_t n);

/* Calls make at (param, y0) and checks what it returns (dim, period,
 * guard index, Jacobian when run.tle); SD_FAMILY_ERR_ARG with
 * "p[0] = ..., p[1] = ...: why" in err. */
int sd_family_probe_(const sd_family *f, const double *param, const double *y0, const sd_family_run_options *o,
                     char *err, size_t errlen);

/* sd_family_steady without the checks: the model's run or the engine's,
 * then the one period detector, the TLE and the classifier. t: the
 * caller's buffers (poincare required, y_end NULL: not kept) and
 * progress. Returns SD_OK or the negative sd_status of the failure (err:
 * what, without the place). */
int sd_family_run_(const sd_family *f, const double *param, const double *y0, const sd_family_run_options *o,
                   sd_family_trace *t, sd_family_steady_result *out, char *err, size_t errlen);

/* One made instance with the storage it lives in. */
typedef struct {
    sd_family_instance in;
    void *storage;
} sd_family_held;

/* make at (param, y0) into *it and check what it returned (dim, rhs,
 * guards, period; o->guard and o->tle against the system); on failure a
 * negative sd_status and one line in err (without the place). */
int sd_family_instance_make_(const sd_family *f, const double *param, const double *y0,
                             const sd_family_run_options *o, sd_family_held *it, char *err, size_t errlen);
void sd_family_instance_free_(const sd_family *f, sd_family_held *it);

/* The caller's per-item hook and stop poll, serialised across workers
 * (neither need be thread-safe); stop is set once either asks to stop. */
typedef struct {
    pthread_mutex_t lock;
    int stop;
} sd_family_hooks;

/* Polls should_stop (if any) unless a stop is already asked; hooked: the
 * driver has a per-item hook that may have asked. */
int sd_family_stop_(sd_family_hooks *h, int (*should_stop)(void *), void *hook_ctx, int hooked);

/* Progress of a pool item made of n runs of which done are complete: the
 * running one's fraction f reported as (done + f) / n. */
typedef struct {
    sd_map_pool *pool;
    int worker;
    double done, n;
} sd_family_progress;
void sd_family_progress_(void *ctx, double f);

/* The drivers' return: stopped, out of memory, a fault (err: fault) or OK. */
int sd_family_end_(int stopped, int nomem, const char *fault, char *err, size_t errlen);

/* Most points of a map or cells of a basins grid. */
#define SD_FAMILY_MAX_CELLS 100000000.0

#endif
