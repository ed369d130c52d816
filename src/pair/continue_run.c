/* continue_run.c — the driver of `spurdyn continue` (spurdyn/continue_run.h):
 * the starts (a state, the end of a simulation, or a coarse sweep's
 * attractors, deduplicated) and one continuation toward each end per start,
 * merged into one result. */
#include "spurdyn/continue_run.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/family.h"
#include "spurdyn/gear_family.h"
#include "spurdyn/solver.h"

sd_continue_run_options sd_continue_run_options_default(void)
{
    return (sd_continue_run_options){.period = 1, .sweep_points = 41, .pd_depth = 3,
                                     .ds = 0.01, .max_points = 2000, .tol = 1e-11};
}

int sd_continue_run_check(const sd_config *c, const sd_continue_run_options *o, char *err, size_t errlen)
{
#define BAD(...) return snprintf(err, errlen, __VA_ARGS__), SD_CONTINUE_RUN_ERR_ARG
    if (!o->param || !*o->param) BAD("continue: param: missing (allowed: a real-valued section.key)");
    if (o->param2 && (!strcmp(o->param, o->param2) || !isfinite(o->value2)))
        BAD("continue: param2 %s = %g (allowed: a key other than param, a finite value)", o->param2, o->value2);
    if (!isfinite(o->from) || !isfinite(o->to) || o->from == o->to)
        BAD("continue: from = %g, to = %g (allowed: finite, different)", o->from, o->to);
    if (o->period < 1 || o->period > 64) BAD("continue: period %d (allowed: integer in [1, 64])", o->period);
    if (o->start < 0 || o->start > 2) BAD("continue: start %d (allowed: 0 simulation, 1 state, 2 sweep)", o->start);
    if (o->start == 1 && (!isfinite(o->x) || !isfinite(o->v))) BAD("continue: start state (%g, %g) (allowed: finite)", o->x, o->v);
    if (o->sweep_points < 2 || o->sweep_points > 100000)
        BAD("continue: sweep points %ld (allowed: integer in [2, 100000])", o->sweep_points);
    if (o->pd_depth < 0 || o->pd_depth > 8) BAD("continue: pd depth %d (allowed: integer in [0, 8])", o->pd_depth);
    if (!(o->ds > 0 && o->ds <= 1)) BAD("continue: ds %g (allowed: real in (0, 1])", o->ds);
    if (o->max_points < 2 || o->max_points > 1000000)
        BAD("continue: max points %ld (allowed: integer in [2, 1000000])", o->max_points);
    if (!(o->tol >= 1e-14 && o->tol <= 1e-8)) BAD("continue: tol %g (allowed: real in [1e-14, 1e-8])", o->tol);
    /* The family integrates with dopri5 itself (src/analysis/family.c);
     * auto, the default, stands for it here. */
    int meth = sd_config_get_enum(c, "solver.method");
    if (meth != SD_METHOD_DOPRI5 && meth != SD_METHOD_AUTO) {
        char org[256];
        BAD("continue: %s: solver.method: continuation needs the event-accurate integrator (allowed: dopri5|auto)",
            sd_config_origin(c, "solver.method", org, sizeof org));
    }
#undef BAD
    return SD_CONTINUE_RUN_OK;
}

/* Does (p, u) lie within frac of the chord between two consecutive points
 * of one branch of r that bracket p, the later of the given period (with
 * both, the earlier too)? */
static int near_branch(const sd_continuation_result *r, double p, const double *u, int period, int both,
                       double frac)
{
    for (size_t i = 1; i < r->npoints; ++i) {
        const sd_orbit *q0 = &r->points[i - 1].orbit, *q1 = &r->points[i].orbit;
        if (r->points[i - 1].branch != r->points[i].branch || q1->period != period || (both && q0->period != period))
            continue;
        if ((p - q0->p) * (p - q1->p) > 0 || q0->p == q1->p) continue;
        double w = (p - q0->p) / (q1->p - q0->p);
        double x = q0->u[0] + w * (q1->u[0] - q0->u[0]), v = q0->u[1] + w * (q1->u[1] - q0->u[1]);
        if (hypot(x - u[0], v - u[1]) <= frac * (1.0 + fabs(u[0]))) return 1;
    }
    return 0;
}

/* A sweep's start that lies on a branch already followed: its orbit, shot
 * at its value with its least period (a period-10 attractor of the sweep
 * may be the period-1 orbit seen through a slow transient), within 2 % of
 * the chord between two consecutive points of a branch of that period that
 * bracket the value. A start whose shooting fails is kept (the
 * continuation reports it). p: the family's parameters, p[0] the value.
 * *period and u become the shot orbit's. */
static int start_covered(const sd_family *fam, const sd_continuation_result *r, const sd_orbit_options *oo,
                         const double *p, double *u, int *period)
{
    sd_orbit_options o = *oo;
    o.period = *period;
    sd_orbit orb;
    char why[512];
    if (sd_orbit_shoot(fam, p, 0, u, &o, &orb, why, sizeof why)) return 0;
    for (int d = 1; d < *period; ++d) {
        if (*period % d) continue;
        double Pu[2];
        o.period = d;
        if (!sd_orbit_map(fam, p, orb.u, &o, Pu, NULL, NULL, why, sizeof why) &&
            hypot(Pu[0] - orb.u[0], Pu[1] - orb.u[1]) <= 1e-7 * (1.0 + fabs(orb.u[0]))) {
            *period = d;
            break;
        }
    }
    u[0] = orb.u[0], u[1] = orb.u[1];
    return near_branch(r, *p, u, *period, 0, 0.02);
}

typedef struct {
    double p, u[2];
    int period;
} start_point;

/* The point of a new branch lies on a branch of an earlier start (within
 * 1 % of the chord between two of its points of the same period that
 * bracket p): the rest would be followed twice. */
static int on_earlier_branch(void *ctx, const sd_orbit *o)
{
    return near_branch(ctx, o->p, o->u, o->period, 1, 0.01);
}

#define MAX_STARTS 256

/* An unfiltered sweep's start of period q (the windows of a chaotic band
 * included): its doublings stop at the period cap, the larger of the
 * sweep's largest detected period and 2^pd_depth (a period-1 start keeps
 * every doubling asked for), and its branches get max_points / q points,
 * about the mesh periods of integration a period-1 branch gets. Without
 * the bound the chord corrector follows period-10 .. 128 branches through
 * the band point by point, each point q mesh periods (bench/analysis.md). */
static void bound_start(sd_continuation_options *ck, int pmax)
{
    int q = ck->orbit.period, cap = 1 << ck->pd_depth;
    if (pmax > cap) cap = pmax;
    int depth = 0;
    while (depth < ck->pd_depth && (q << (depth + 1)) <= cap) ++depth;
    ck->pd_depth = depth;
    if (ck->max_points / q >= 2) ck->max_points /= q;
    else ck->max_points = 2;
}

/* The starts into s (n of them); *pmax: the largest period the start
 * sweep detected (0 without one). SD_CONTINUE_RUN_* with err. */
static int find_starts(const sd_config *c, const sd_family *fam, const sd_continue_run_options *o,
                       const sd_continuation_options *co, start_point *s, size_t *n, int *pmax, double *u0, char *err,
                       size_t errlen)
{
    double a = o->from, b = o->to, base[2] = {a, o->value2};
    sd_family_run_options ro = sd_family_run_options_default();
    ro.solver = co->orbit.solver;
    ro.transient = sd_config_get_int(c, "solver.transient");
    double y0[2] = {sd_config_get_double(c, "initial.x"), sd_config_get_double(c, "initial.v")};
    *n = 0;
    *pmax = 0;
    if (o->start == 1) {
        u0[0] = o->x, u0[1] = o->v;
        s[(*n)++] = (start_point){a, {o->x, o->v}, o->period};
        return SD_CONTINUE_RUN_OK;
    }
    if (o->start == 0) {
        /* The end of a simulation at A: the attractor the sweep would see. */
        ro.periods = o->period;
        double pts[2 * 64];
        sd_family_steady_result sr;
        char why[900];
        if (sd_family_steady(fam, base, y0, &ro, pts, u0, &sr, why, sizeof why)) {
            snprintf(err, errlen, "continue: the start simulation at %s = %g failed: %s", o->param, a, why);
            return SD_CONTINUE_RUN_ERR_NUMERICAL;
        }
        s[(*n)++] = (start_point){a, {u0[0], u0[1]}, o->period};
        return SD_CONTINUE_RUN_OK;
    }
    sd_family_sweep_options so = sd_family_sweep_options_default();
    so.param = (sd_family_axis){0, a, b, o->sweep_points};
    so.directions = SD_FAMILY_UP;
    so.base = base, so.y0 = y0;
    so.run = ro;
    /* 64 recorded periods find periods up to 16 four times over; the rest
     * of solver.periods would only average. */
    so.run.periods = sd_config_get_int(c, "solver.periods");
    if (so.run.periods > 64) so.run.periods = 64;
    so.run.max_period = 16;
    so.run.period_tol = sd_config_get_double(c, "output.period_tol");
    sd_family_sweep_result *sw = NULL;
    char why[900];
    if (sd_family_sweep_run(fam, &so, &sw, why, sizeof why) && !sw) {
        snprintf(err, errlen, "continue: start sweep: %s", why);
        return SD_CONTINUE_RUN_ERR_ARG;
    }
    for (size_t i = 0; i < sw->nrows && *n < MAX_STARTS; ++i) {
        int per = sw->rows[i].r.period;
        const double *e = sw->end + 2 * i;
        /* A new run: another period, or the same period after a jump of the
         * attractor (the section point moved by more than 2 %). */
        if (per > *pmax) *pmax = per;
        if (per < 1 || (o->period_filter && per != o->period)) continue;
        if (i > 0 && sw->rows[i - 1].r.period == per && hypot(e[0] - e[-2], e[1] - e[-1]) <= 0.02 * (1.0 + fabs(e[0])))
            continue;
        s[(*n)++] = (start_point){sw->rows[i].value, {e[0], e[1]}, per};
    }
    sd_family_sweep_result_free(sw);
    if (!*n) {
        snprintf(err, errlen, "continue: start sweep: no periodic attractor (period %s) in %ld values over [%g, %g]",
                 o->period_filter ? "as asked" : "1 .. 16", o->sweep_points, a, b);
        return SD_CONTINUE_RUN_ERR_ARG;
    }
    return SD_CONTINUE_RUN_OK;
}

int sd_continue_run(const sd_config *c, const sd_continue_run_options *o, sd_continuation_result **out, char *args,
                    size_t argslen, char *err, size_t errlen)
{
    *out = NULL;
    int rc = sd_continue_run_check(c, o, err, errlen);
    if (rc) return rc;
    const char *keys[2] = {o->param, o->param2};
    char why[900];
    sd_gear_family *gf = sd_gear_family_alloc(c, keys, o->param2 ? 2 : 1, why, sizeof why);
    if (!gf) return snprintf(err, errlen, "continue: param %s", why), SD_CONTINUE_RUN_ERR_ARG;
    const sd_family *fam = sd_gear_family_get(gf);
    double a = o->from, b = o->to;
    sd_continuation_options co = sd_continuation_options_default();
    co.pd_depth = o->pd_depth;
    co.max_points = o->max_points;
    co.ds = o->ds, co.ds_max = 5 * o->ds;
    co.orbit.period = o->period;
    co.orbit.solver.rtol = co.orbit.solver.atol = o->tol;
    co.param = 0;
    co.lo = fmin(a, b), co.hi = fmax(a, b);
    start_point *starts = malloc(MAX_STARTS * sizeof *starts);
    size_t nstarts = 0;
    double u0[2] = {NAN, NAN};
    int pmax = 0;
    rc = starts ? find_starts(c, fam, o, &co, starts, &nstarts, &pmax, u0, err, errlen) : SD_CONTINUE_RUN_ERR_NOMEM;
    if (rc) {
        if (rc == SD_CONTINUE_RUN_ERR_NOMEM) snprintf(err, errlen, "out of memory");
        free(starts);
        sd_gear_family_free(gf);
        return rc;
    }
    if (args) {
        if (o->start == 2)
            snprintf(args, argslen, "--param %s --from %.17g --to %.17g --start-sweep --sweep-points %ld %s%.0d%s--pd-depth %d "
                     "--ds %g --max-points %ld --tol %g", o->param, a, b, o->sweep_points,
                     o->period_filter ? "--period " : "", o->period_filter ? o->period : 0, o->period_filter ? " " : "",
                     o->pd_depth, o->ds, o->max_points, o->tol);
        else
            snprintf(args, argslen, "--param %s --from %.17g --to %.17g --period %d --start %.17g,%.17g --pd-depth %d "
                     "--ds %g --max-points %ld --tol %g", o->param, a, b, o->period, u0[0], u0[1], o->pd_depth, o->ds,
                     o->max_points, o->tol);
    }
    sd_continuation_result *r = calloc(1, sizeof *r);
    int crc = r ? SD_FAMILY_OK : SD_FAMILY_ERR_NOMEM, started = 0;
    for (size_t k = 0; k < nstarts && crc != SD_FAMILY_ERR_NOMEM; ++k) {
        double at[2] = {starts[k].p, o->value2}; /* the family's parameter vector at the start */
        if (nstarts > 1 && start_covered(fam, r, &co.orbit, at, starts[k].u, &starts[k].period)) continue;
        for (int toward_a = 0; toward_a < 2; ++toward_a) {
            double target = toward_a ? a : b;
            if (starts[k].p == target) continue;
            sd_continuation_options ck = co;
            ck.from = starts[k].p, ck.to = target;
            ck.orbit.period = starts[k].period;
            if (o->start == 2 && !o->period_filter) bound_start(&ck, pmax);
            ck.on_progress = nstarts == 1 && !toward_a ? o->on_progress : NULL;
            ck.ctx = o->ctx;
            /* A later start's branch ends where it runs onto an earlier one
             * (the branches of this start's first direction included). */
            if (nstarts > 1 && r && r->npoints) ck.stop = on_earlier_branch, ck.stop_ctx = r;
            sd_continuation_result *part = NULL;
            char perr[1024];
            int prc = sd_orbit_continue(fam, at, starts[k].u, &ck, &part, perr, sizeof perr);
            if (prc == SD_FAMILY_OK) {
                if (sd_continuation_result_append(r, part)) crc = SD_FAMILY_ERR_NOMEM;
                ++started;
            } else if (prc == SD_FAMILY_ERR_NOMEM) {
                crc = prc;
            } else if (nstarts == 1) {
                crc = prc;
                snprintf(err, errlen, "continue: %s", perr);
            } else if (o->on_skip) {
                char msg[1400];
                snprintf(msg, sizeof msg, "start at %s = %g (period %d) skipped: %s", o->param, starts[k].p,
                         starts[k].period, perr);
                o->on_skip(o->ctx, msg);
            }
            sd_continuation_result_free(part);
        }
        if (o->on_progress && nstarts > 1) o->on_progress(o->ctx, (double)(k + 1) / (double)nstarts);
    }
    free(starts);
    sd_gear_family_free(gf);
    if (crc == SD_FAMILY_OK && !started) {
        crc = SD_FAMILY_ERR_ARG;
        snprintf(err, errlen, "continue: no start converged to a periodic orbit");
    }
    if (crc) {
        sd_continuation_result_free(r);
        if (crc == SD_FAMILY_ERR_NOMEM) return snprintf(err, errlen, "out of memory"), SD_CONTINUE_RUN_ERR_NOMEM;
        return SD_CONTINUE_RUN_ERR_ARG;
    }
    *out = r;
    return SD_CONTINUE_RUN_OK;
}
