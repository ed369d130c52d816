/* spurdyn/sweep.h — bifurcation sweeps: one configuration key stepped over
 * `points` values from A to B with state continuation, in up to four
 * independent segments (direction up/down x impact on/off) run concurrently
 * on a POSIX thread pool; per value the steady-state summary, the recorded
 * Poincaré points and, on request, the top Lyapunov exponent (TLE).
 *
 *   sd_sweep_options o = sd_sweep_options_default();
 *   o.param = "model.omega"; o.from = 0.5; o.to = 2.0; o.points = 100;
 *   o.directions = SD_SWEEP_UP | SD_SWEEP_DOWN;
 *   sd_sweep_result *r;
 *   char err[512];
 *   int rc = sd_sweep_run(config, &o, &r, err, sizeof err);
 *   // rc == SD_SWEEP_ERR_ARG: nothing ran, r == NULL, err says why.
 *   // otherwise r->rows[0 .. r->nrows) in the fixed order below; rc ==
 *   // SD_SWEEP_ERR_FAULT when a value failed (r->fault names it).
 *   sd_sweep_result_free(r);
 *
 * Values: v_0 = A and v_{points-1} = B exactly; in between
 * v_i = (A (points-1-i) + B i) / (points-1) rounded to 15 significant
 * digits (so 1 to 1.6 in 4 points gives 1.2, not 1.2000000000000002; the
 * rounding moves a value by at most 5e-16 relative). "up" visits v_0, v_1,
 * ..., "down" the same values in reverse; A > B is allowed (then "up" runs
 * towards smaller values), A == B and points < 2 are not.
 *
 * Per value (the family engine's sweep, spurdyn/family.h, over the gear
 * family of spurdyn/gear_family.h, one per impact setting): the model at
 * the value — the same model a configuration with "param=%.17g" gives:
 * model keys change the base pair's model in place, other keys rebuild
 * the pair from a copy of the configuration — and sd_simulate runs solver.transient +
 * solver.periods periods (mesh periods, or revolutions of the faulty gear
 * with fault.gear) from the start state, and the summary gives
 * the row. The start state of the first value of every segment is
 * (initial.x, initial.v); each later value starts from the previous
 * value's final state. sd_simulate always ends on a whole number of model
 * periods (mesh periods; revolutions of the faulty gear with fault.gear)
 * and the mesh phase, the faulty tooth's position and the excitation phase
 * all repeat with it, so the final state is a state at mesh phase model.mesh_phase
 * and excitation phase model.phase — exactly the phase at which the next
 * value's run starts (tau = 0), even though the period itself changes with
 * model.omega. The discrete state (contact side) is re-derived from x.
 * x_rms is taken over the uniform samples of the recorded window, so the
 * sweep uses output.samples_per_period (64 if it is 0); the samples are not
 * kept.
 *
 * TLE (tle != 0): sd_gear_top_exponent, continuing the value's run in its
 * final discrete state (an active impact interval included), transient 0,
 * periods = solver.periods, nexp 1 and the simulation's solver options;
 * exponent[0] per unit tau.
 *
 * Parallelism and why it is over segments: state continuation makes the
 * values of one segment a chain — value i+1 cannot start before value i
 * has ended — so the only independent units of work are the segments
 * (direction, impact setting): 1, 2 or 4 of them. Each runs on one worker
 * thread; threads beyond the number of segments stay idle. The speed-up is
 * therefore at most min(threads, segments), i.e. <= 4 with --direction both
 * --impact both, 2 with one of them "both", none for a single segment, and
 * is limited further by the slowest segment (impacting runs cost more than
 * impact-free ones). Note also that the down segment starts from
 * (initial.x, initial.v) at B, not from the end of the up segment: that is
 * what makes the segments independent; the up/down comparison still
 * exposes coexisting attractors along the way because each direction
 * follows its own branch by continuation.
 * Every segment writes only its own rows and each value's computation
 * depends on nothing but the configuration and the previous value of the
 * same segment, so the results are bit-identical for any thread count.
 *
 * Chunks, for more parallelism than segments (chunks = K > 1): the
 * visiting positions 0 .. points-1 of each segment are cut into K
 * consecutive chunks [c points / K, (c+1) points / K), and each chunk runs
 * as its own unit of work: the first from (initial.x, initial.v), every
 * later one from (initial.x, initial.v) carried through the `overlap`
 * values before it (run, not recorded: the warm-up lets the state settle
 * on a branch before the chunk's first recorded value). So up to segments
 * x K units run in parallel (threads or MPI ranks). The price: a chunk
 * follows the branch its warm-up reached, which is the one of the
 * unchunked sweep wherever the attractor is unique, but may be another
 * where attractors coexist (the start of every chunk is then a jump
 * point); with K = 1 nothing changes. The results depend on K and overlap
 * (they are part of a run's identity) but not on the thread count. The
 * rows of a segment are its chunks' rows in order; a fault ends the
 * segment's rows there (the later chunks' rows are dropped, as with
 * K = 1); checkpoint records name the unit (segment x K + chunk) and the
 * position within the chunk.
 *
 * Faults: if a value fails (the pair cannot be built with that value, or
 * the simulation or the TLE ends with an error), its segment stops there —
 * continuation past a failed state would be meaningless — and its rows end
 * with the last good value. The other segments still run to their end
 * (cancelling them would make the output depend on timing). r->fault
 * describes the first failure in row order.
 *
 * Nothing here has global state; one sweep may run per thread. The
 * caller's configuration is only read (it must not change during the run).
 */
#ifndef SPURDYN_SWEEP_H
#define SPURDYN_SWEEP_H

#include <stddef.h>

#include "spurdyn/config.h"
#include "spurdyn/grid.h"
#include "spurdyn/pair.h"
#include "spurdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Directions (bit mask). */
enum { SD_SWEEP_UP = 1, SD_SWEEP_DOWN = 2 };
/* Impact settings (bit mask); 0 keeps impact.enabled as configured. */
enum { SD_SWEEP_IMPACT_ON = 1, SD_SWEEP_IMPACT_OFF = 2 };

struct sd_sweep_row_;     /* sd_sweep_row and sd_sweep_result, below */
struct sd_sweep_result_;

typedef struct {
    const char *param;   /* "section.key" of a real-valued (SD_CFG_DOUBLE) key */
    double from, to;     /* A and B */
    long points;         /* >= 2 */
    int directions;      /* SD_SWEEP_UP | SD_SWEEP_DOWN (nonzero) */
    int impact;          /* SD_SWEEP_IMPACT_ON | SD_SWEEP_IMPACT_OFF, or 0 */
    int tle;             /* compute the top Lyapunov exponent per value */
    /* The bifurcation diagram alone: no uniform samples of the recorded
     * window, so the rows' x_min, x_max, x_rms and F_max are NaN (not
     * computed); the Poincaré points, the period, the motion, the TLE,
     * disengaged_fraction and back_contact (from the events and the time in
     * each state) are the same as without it, bit for bit. The samples are
     * about a sixth of an impact-free closed-form sweep's work
     * (bench/RESULTS.md section 2b). */
    int points_only;
    int threads;         /* worker threads; 0: number of online cores */
    /* Chunks (see "Parallelism" above): 0 or 1: none, each segment one
     * chain; K > 1: each segment's values in K consecutive chunks run
     * independently, each after `overlap` warm-up values (0 <= overlap <
     * points). */
    long chunks, overlap;
    /* Progress over all values of all segments, in [0, 1]; called on the
     * caller's thread only (never concurrently), at most about once per
     * percent. NULL: none. */
    void (*on_progress)(void *ctx, double fraction);
    void *ctx;
    /* Resuming (spurdyn/checkpoint.h), all optional (NULL: none).
     * resume: values finished by an earlier run of the same sweep, taken
     * instead of computed: for each segment, the rows of `resume` with the
     * segment's direction (and impact, when the sweep sets it) must be its
     * first values in visiting order (else SD_SWEEP_ERR_ARG, nothing ran);
     * the segment continues from the last one's (x_end, v_end), so the
     * result is bit-identical to an uninterrupted run. Only read.
     * on_value: called after each computed value (not for resumed ones)
     * with the unit index (the segment in the fixed order of
     * sd_sweep_result, times chunks, plus the chunk), the value's position
     * k within the unit's recorded values, its row and its
     * row->poincare_count Poincaré points; from worker threads but never
     * concurrently. Nonzero stops the sweep (as should_stop).
     * should_stop: polled before each value; once it returns nonzero, no
     * segment starts another value (those running finish, and are passed
     * to on_value) and sd_sweep_run returns SD_SWEEP_STOPPED. Must be
     * safe to call from any thread. */
    const struct sd_sweep_result_ *resume;
    int (*on_value)(void *hook_ctx, size_t segment, size_t k, const struct sd_sweep_row_ *row,
                    const double *poincare);
    int (*should_stop)(void *hook_ctx);
    void *hook_ctx;
    /* Segments taken from another process's sequence (spurdyn/map.h:
     * sd_work_source; NULL: all segments run here). The result then holds
     * the rows of the segments run here only. */
    const struct sd_work_source_ *source;
} sd_sweep_options;

/* points 0, directions UP, impact 0, tle 0, points_only 0, threads 0, no chunks, no
 * progress, no resume or hooks. */
sd_sweep_options sd_sweep_options_default(void);

typedef struct sd_sweep_row_ {
    double value;                /* the parameter value */
    int direction;               /* SD_SWEEP_UP or SD_SWEEP_DOWN */
    int impact;                  /* impact.enabled of the run: 0 or 1 */
    int period;                  /* detected period (model periods: mesh periods or, with fault.gear,
                                    revolutions), 0: none up to output.max_period */
    double tle;                  /* top Lyapunov exponent; NaN when not requested */
    double tle_error;            /* its standard error (spurdyn/lyapunov.h top_error); NaN without TLE */
    int motion;                  /* sd_motion (spurdyn/classify.h, default options) from period, TLE and the
                                  * row's Poincaré points: without TLE periodic or unresolved */
    double x_min, x_max, x_rms;  /* over the recorded window; NaN with points_only */
    double F_max;                /* largest dynamic mesh force, boundary-impact peaks included; NaN with
                                    points_only */
    double disengaged_fraction;  /* time fraction in the disengaged state */
    int back_contact;            /* 1: the back flank reached (sd_sim_summary.reaches_back) */
    double x_end, v_end;         /* final state (the next value's start) */
    size_t poincare_first;       /* this value's Poincaré points: */
    size_t poincare_count;       /*   poincare[2 first .. 2 (first + count)) */
} sd_sweep_row;

typedef struct sd_sweep_result_ {
    /* Rows of the completed values, segment by segment in the fixed order
     * impact on, impact off (those selected; one segment per direction if
     * impact == 0), and within each setting up before down; within a
     * segment in the order the values were visited. */
    sd_sweep_row *rows;
    size_t nrows;
    /* Poincaré points (x, v interleaved) of every row, in row order:
     * solver.periods + 1 per value (the section at the start of the
     * recorded window and at each of its model periods). */
    double *poincare;
    size_t npoincare;
    size_t segments;             /* segments run */
    size_t values_total;         /* points x segments */
    int status;                  /* SD_OK or the first failure's status (sd_status; SD_ERR_BADARG
                                    when the pair could not be built at that value) */
    char fault[512];             /* "" or e.g. "model.omega = 1.25 (direction up, impact on): ..." */
    /* The first segment's base pair (the configuration's own, its impact
     * setting aside), kept so the output's scales and tables need not build
     * it again; NULL when the sweep did not run. Freed with the result. */
    sd_pair *pair;
} sd_sweep_result;

enum {
    /* the sweep's names of sd_status codes (spurdyn/status.h) */
    SD_SWEEP_OK = SD_OK,
    SD_SWEEP_ERR_ARG = SD_ERR_INPUT,   /* bad options or configuration; nothing ran */
    SD_SWEEP_ERR_FAULT = SD_ERR_FAULT, /* a value failed; partial result (see above) */
    SD_SWEEP_ERR_NOMEM = SD_ERR_NOMEM,
    SD_SWEEP_STOPPED = SD_STOPPED      /* should_stop or on_value asked to stop; *out is NULL */
};

/* Checks the options against the configuration without running anything:
 * the key exists, is real-valued and not in [initial] (continuation sets
 * the start state), points >= 2, from != to (both finite), directions and
 * impact valid, threads >= 0, both end values within the key's bounds (so
 * every value is) and the pair buildable at both ends for each impact
 * setting (a value in between that cannot be built is a fault of the run,
 * status SD_ERR_BADARG). Returns 0 or SD_SWEEP_ERR_ARG with one line
 * in err naming the option (--param, --from, --to, --points, --direction,
 * --impact, --threads) or the key, and what is allowed. */
int sd_sweep_check(const sd_config *c, const sd_sweep_options *o, char *err, size_t errlen);

/* Runs the sweep (after sd_sweep_check). On SD_SWEEP_OK and
 * SD_SWEEP_ERR_FAULT *out holds the result (free it with
 * sd_sweep_result_free); on other codes *out is NULL and err says why. */
int sd_sweep_run(const sd_config *c, const sd_sweep_options *o, sd_sweep_result **out, char *err,
                 size_t errlen);
void sd_sweep_result_free(sd_sweep_result *r);

#ifdef __cplusplus
}
#endif
#endif
