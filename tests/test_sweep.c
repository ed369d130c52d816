/* test_sweep.c — bifurcation sweeps (spurdyn/sweep.h): argument checks,
 * bit-identical results for 1, 2 and 4 threads, state continuation (the
 * value grid, each value starting from the previous value's final state,
 * up/down agreement where the motion is unique), the known permanent-
 * contact period-1 motion at a large load without impact, the shape of the
 * result (rows, Poincaré points per value), progress on the caller's
 * thread, faults (partial rows, the value named), the TLE column and
 * points_only (the same points and rows without the sampled columns). */
#include <pthread.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "spurdyn/classify.h"
#include "spurdyn/gear_family.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/simulate.h"
#include "spurdyn/solver.h"
#include "spurdyn/sweep.h"

static sd_config *config(const char *const *sets)
{
    size_t n;
    const sd_config_key *s = sd_schema(&n);
    sd_config *c = sd_config_alloc(s, n);
    char err[512];
    for (; sets && *sets; ++sets)
        if (sd_config_set(c, *sets, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            abort();
        }
    return c;
}

static int same_double(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static int same_row(const sd_sweep_row *a, const sd_sweep_row *b)
{
    return same_double(a->value, b->value) && a->direction == b->direction && a->impact == b->impact &&
           a->period == b->period && same_double(a->tle, b->tle) && same_double(a->x_min, b->x_min) &&
           same_double(a->x_max, b->x_max) && same_double(a->x_rms, b->x_rms) && same_double(a->F_max, b->F_max) &&
           same_double(a->disengaged_fraction, b->disengaged_fraction) && a->back_contact == b->back_contact &&
           same_double(a->x_end, b->x_end) && same_double(a->v_end, b->v_end) &&
           a->poincare_first == b->poincare_first && a->poincare_count == b->poincare_count &&
           same_double(a->tle_error, b->tle_error) && a->motion == b->motion;
}

static int same_result(const sd_sweep_result *a, const sd_sweep_result *b)
{
    if (a->nrows != b->nrows || a->npoincare != b->npoincare || a->status != b->status) return 0;
    for (size_t i = 0; i < a->nrows; ++i)
        if (!same_row(&a->rows[i], &b->rows[i])) return 0;
    return memcmp(a->poincare, b->poincare, 2 * a->npoincare * sizeof(double)) == 0 && !strcmp(a->fault, b->fault);
}

static void expect_arg_error(const sd_config *c, const sd_sweep_options *o, const char *needle, const char *what)
{
    char err[512];
    int rc = sd_sweep_check(c, o, err, sizeof err);
    CHECK(rc == SD_SWEEP_ERR_ARG, what);
    CHECK(strstr(err, needle) != NULL, what);
    CHECK(strstr(err, "allowed") != NULL, "argument errors say what is allowed");
    if (!strstr(err, needle)) fprintf(stderr, "  message: %s\n", err);
    sd_sweep_result *r = (sd_sweep_result *)1;
    CHECK(sd_sweep_run(c, o, &r, err, sizeof err) == SD_SWEEP_ERR_ARG && r == NULL, "run refuses the same options");
}

static void test_arguments(void)
{
    static const char *const sets[] = {"solver.transient=2", "solver.periods=2", NULL};
    sd_config *c = config(sets);
    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = 1.0;
    o.to = 2.0;
    o.points = 3;
    char err[512];
    CHECK(sd_sweep_check(c, &o, err, sizeof err) == 0 && err[0] == '\0', "valid options pass");

    sd_sweep_options b = o;
    b.param = "model.omgea";
    expect_arg_error(c, &b, "model.omgea", "unknown key");
    b.param = "omega";
    expect_arg_error(c, &b, "--param omega", "key without a section");
    b.param = "pinion.teeth";
    expect_arg_error(c, &b, "not a real-valued key", "integer key");
    b.param = "solver.method";
    expect_arg_error(c, &b, "not a real-valued key", "enum key");
    b.param = "initial.x";
    expect_arg_error(c, &b, "initial.x", "start-state key");
    b = o;
    b.points = 1;
    expect_arg_error(c, &b, "--points", "points < 2");
    b = o;
    b.to = b.from;
    expect_arg_error(c, &b, "from != to", "from == to");
    b = o;
    b.from = NAN;
    expect_arg_error(c, &b, "--from", "NaN from");
    b = o;
    b.from = 0.0;
    expect_arg_error(c, &b, "--from 0", "value outside the key's bounds");
    b = o;
    b.to = -1.0;
    expect_arg_error(c, &b, "--to -1", "negative omega at the end");
    b = o;
    b.directions = 0;
    expect_arg_error(c, &b, "up|down|both", "no direction");
    b = o;
    b.impact = 4;
    expect_arg_error(c, &b, "on|off|both", "bad impact setting");
    b = o;
    b.threads = -1;
    expect_arg_error(c, &b, "--threads", "negative threads");

    /* A > B is fine; so is any real key, e.g. the load through 0. */
    b = o;
    b.from = 2.0;
    b.to = 1.0;
    CHECK(sd_sweep_check(c, &b, err, sizeof err) == 0, "from > to is allowed");
    b = o;
    b.param = "model.load";
    b.from = -0.1;
    b.to = 0.1;
    CHECK(sd_sweep_check(c, &b, err, sizeof err) == 0, "load sweep through 0");
    sd_config_free(c);
}

static void test_values(void)
{
    CHECK(sd_sweep_value(0.3, 1.7, 5, 0) == 0.3, "v_0 = A exactly");
    CHECK(sd_sweep_value(0.3, 1.7, 5, 4) == 1.7, "v_{n-1} = B exactly");
    CHECK_CLOSE(sd_sweep_value(0.3, 1.7, 5, 2), 1.0, 1e-15, "midpoint");
    CHECK(sd_sweep_value(2.0, 1.0, 3, 1) == 1.5, "A > B");
    CHECK(sd_sweep_value(1.0, 1.6, 4, 1) == 1.2 && sd_sweep_value(0.8, 1.6, 6, 1) == 0.96, "decimal grid values");
    char buf[40];
    CHECK(!strcmp(sd_sweep_format(0.1, buf, sizeof buf), "0.1"), "shortest round-trip form");
    CHECK(!strcmp(sd_sweep_format(0.6000000000000001, buf, sizeof buf), "0.6000000000000001"), "17 digits kept");
    CHECK(!strcmp(sd_sweep_format(0.1, NULL, 32), "") && !strcmp(sd_sweep_format(0.1, buf, 0), ""),
          "no buffer: an empty string");
    CHECK(sd_sweep_threads(3) == 3 && sd_sweep_threads(0) >= 1, "thread count");
}

typedef struct {
    pthread_t caller;
    int calls, wrong_thread, decreasing;
    double last;
} progress_log;

static void on_progress(void *ctx, double f)
{
    progress_log *p = ctx;
    p->calls++;
    if (!pthread_equal(pthread_self(), p->caller)) p->wrong_thread++;
    if (f < p->last || f < 0.0 || f > 1.0) p->decreasing++;
    p->last = f;
}

static void test_threads(void)
{
    static const char *const sets[] = {"solver.transient=20", "solver.periods=20", NULL};
    sd_config *c = config(sets);
    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = 1.0;
    o.to = 1.6;
    o.points = 4;
    o.directions = SD_SWEEP_UP | SD_SWEEP_DOWN;
    o.impact = SD_SWEEP_IMPACT_ON | SD_SWEEP_IMPACT_OFF;
    sd_sweep_result *r[3];
    static const int threads[3] = {1, 2, 4};
    char err[512];
    progress_log log[3];
    for (int k = 0; k < 3; ++k) {
        memset(&log[k], 0, sizeof log[k]);
        log[k].caller = pthread_self();
        o.threads = threads[k];
        o.on_progress = on_progress;
        o.ctx = &log[k];
        CHECK(sd_sweep_run(c, &o, &r[k], err, sizeof err) == SD_SWEEP_OK, "sweep runs");
        CHECK(log[k].calls >= 2 && log[k].last == 1.0, "progress ends at 1");
        CHECK(log[k].wrong_thread == 0, "progress only on the caller's thread");
        CHECK(log[k].decreasing == 0, "progress never decreases and stays in [0, 1]");
    }
    CHECK(same_result(r[0], r[1]), "1 and 2 threads: bit-identical rows and points");
    CHECK(same_result(r[0], r[2]), "1 and 4 threads: bit-identical rows and points");

    /* Shape: 4 segments of 4 values in the fixed order, periods + 1
     * Poincaré points per value, contiguous. */
    const sd_sweep_result *a = r[0];
    CHECK(a->segments == 4 && a->values_total == 16 && a->nrows == 16, "rows: points x segments");
    CHECK(a->npoincare == 16 * 21, "Poincare points: periods + 1 per value");
    static const int dir[4] = {SD_SWEEP_UP, SD_SWEEP_DOWN, SD_SWEEP_UP, SD_SWEEP_DOWN};
    static const int imp[4] = {1, 1, 0, 0};
    size_t next = 0;
    int order_ok = 1, shape_ok = 1;
    for (size_t i = 0; i < a->nrows; ++i) {
        const sd_sweep_row *w = &a->rows[i];
        size_t s = i / 4, k = i % 4;
        long idx = dir[s] == SD_SWEEP_UP ? (long)k : 3 - (long)k;
        if (w->direction != dir[s] || w->impact != imp[s] || w->value != sd_sweep_value(1.0, 1.6, 4, idx))
            order_ok = 0;
        if (w->poincare_first != next || w->poincare_count != 21 || !isnan(w->tle) || !isnan(w->tle_error))
            shape_ok = 0;
        /* without a TLE the class rests on the period alone (spurdyn/classify.h) */
        if (w->motion != (w->period > 0 ? SD_MOTION_PERIODIC : SD_MOTION_UNRESOLVED)) shape_ok = 0;
        next += w->poincare_count;
    }
    CHECK(order_ok, "rows: impact on before off, up before down, values in visiting order");
    CHECK(shape_ok, "rows: contiguous Poincare ranges, tle and its error NaN when not requested, motion periodic "
                    "exactly where a period was found, else unresolved");
    for (int k = 0; k < 3; ++k) sd_sweep_result_free(r[k]);
    sd_config_free(c);
}

/* Row i+1 of a segment must equal an independent sd_simulate at its value
 * started from row i's final state; row 0 one from initial.x/v. */
static void test_continuation(void)
{
    static const char *const sets[] = {"solver.transient=15", "solver.periods=15", "initial.x=1.1",
                                       "initial.v=0.05", NULL};
    sd_config *c = config(sets);
    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = 0.9;
    o.to = 1.5;
    o.points = 3;
    o.directions = SD_SWEEP_UP | SD_SWEEP_DOWN;
    o.threads = 2;
    sd_sweep_result *r;
    char err[512];
    CHECK(sd_sweep_run(c, &o, &r, err, sizeof err) == SD_SWEEP_OK, "sweep runs");
    CHECK(r->nrows == 6, "two segments of three");
    CHECK(r->rows[0].value == 0.9 && r->rows[2].value == 1.5, "up runs A..B");
    CHECK(r->rows[3].value == r->rows[2].value, "down's first value = up's last value");
    CHECK(r->rows[5].value == r->rows[0].value, "down's last value = up's first value");
    CHECK(r->rows[4].value == r->rows[1].value, "same grid both ways");
    int match = 1;
    for (size_t i = 0; i < r->nrows; ++i) {
        const sd_sweep_row *w = &r->rows[i];
        char a[80];
        snprintf(a, sizeof a, "model.omega=%.17g", w->value);
        sd_config_set(c, a, err, sizeof err);
        sd_pair *p = sd_pair_from_config(c, err, sizeof err);
        sd_sim_options so = sd_sim_options_from_config(c, sd_pair_get_model(p));
        if (i % 3 != 0) {
            so.x0 = r->rows[i - 1].x_end;
            so.v0 = r->rows[i - 1].v_end;
        }
        sd_sim_summary s;
        sd_simulate(sd_pair_get_model(p), &so, NULL, &s);
        if (!same_double(s.x_min, w->x_min) || !same_double(s.x_max, w->x_max) || !same_double(s.x_rms, w->x_rms) ||
            !same_double(s.y_end[0], w->x_end) || !same_double(s.y_end[1], w->v_end) || s.period != w->period)
            match = 0;
        sd_pair_free(p);
    }
    CHECK(match, "each value continues from the previous value's final state (first: initial.x/v)");
    sd_sweep_result_free(r);
    sd_config_free(c);
}

/* At a large load without impact the pair never leaves drive contact: the
 * model is the linear time-periodic oscillator x'' + zeta x' + k(s)(x - D)
 * = Fbar + forcing, whose steady state is the unique period-1 orbit — so
 * every value has period 1, no disengagement and no back contact, and the
 * up and down sweeps land on the same orbit. */
static void test_permanent_contact(void)
{
    static const char *const sets[] = {"solver.transient=120", "solver.periods=20", "model.load=0.5", NULL};
    sd_config *c = config(sets);
    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = 0.8;
    o.to = 1.6;
    o.points = 5;
    o.directions = SD_SWEEP_UP | SD_SWEEP_DOWN;
    o.impact = SD_SWEEP_IMPACT_OFF;
    sd_sweep_result *r;
    char err[512];
    CHECK(sd_sweep_run(c, &o, &r, err, sizeof err) == SD_SWEEP_OK, "sweep runs");
    CHECK(r->nrows == 10, "two segments of five");
    int ok = 1;
    for (size_t i = 0; i < r->nrows; ++i) {
        const sd_sweep_row *w = &r->rows[i];
        if (w->period != 1 || w->disengaged_fraction != 0.0 || w->back_contact || w->impact != 0 || !(w->x_min > 1.0))
            ok = 0;
    }
    CHECK(ok, "load 0.5, no impact: period 1, permanent contact at every value");
    double worst = 0.0;
    for (size_t k = 0; k < 5; ++k) {
        const sd_sweep_row *u = &r->rows[k], *d = &r->rows[9 - k];
        CHECK(u->value == d->value, "up/down rows pair up");
        double e = fabs(u->x_rms - d->x_rms) + fabs(u->x_max - d->x_max) + fabs(u->x_min - d->x_min);
        if (e > worst) worst = e;
        /* The orbit's Poincaré point equals the last one of the other way. */
        const double *pu = r->poincare + 2 * (u->poincare_first + u->poincare_count - 1);
        const double *pd = r->poincare + 2 * (d->poincare_first + d->poincare_count - 1);
        CHECK_CLOSE(pu[0], pd[0], 1e-7, "up/down Poincare x");
        CHECK_CLOSE(pu[1], pd[1], 1e-7, "up/down Poincare v");
    }
    CHECK_CLOSE(worst, 0.0, 1e-7, "up and down agree where the motion is unique");
    sd_sweep_result_free(r);
    sd_config_free(c);
}

static void test_faults(void)
{
    /* Start far away: the very first value fails, nothing is kept. */
    static const char *const far[] = {"solver.transient=3", "solver.periods=3", "initial.x=1e300",
                                      "initial.v=1e300", "impact.enabled=false", NULL};
    sd_config *c = config(far);
    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = 1.0;
    o.to = 1.5;
    o.points = 3;
    sd_sweep_result *r;
    char err[512];
    CHECK(sd_sweep_run(c, &o, &r, err, sizeof err) == SD_SWEEP_ERR_FAULT, "fault reported");
    CHECK(r && r->nrows == 0 && r->npoincare == 0 && r->status < 0, "no rows before the failed value");
    CHECK(r && strstr(r->fault, "model.omega = 1 (direction up") != NULL, "the fault names the value");
    CHECK(strstr(err, "model.omega = 1") != NULL, "err holds the fault too");
    sd_sweep_result_free(r);
    sd_config_free(c);

    /* Strong excitation with a tight event cap: the rattling of the larger
     * amplitudes trips the event-storm guard part-way up; the up segment
     * keeps its good rows, the down segment (which starts at the largest
     * amplitude) has none; the same for 1 and 2 threads. */
    static const char *const storm[] = {"solver.transient=30", "solver.periods=30", "solver.max_events_per_period=10",
                                        "model.omega=3", "model.load=0.02", NULL};
    c = config(storm);
    o.param = "model.ste";
    o.from = 0.0;
    o.to = 3.0;
    o.points = 6;
    o.directions = SD_SWEEP_UP | SD_SWEEP_DOWN;
    o.impact = SD_SWEEP_IMPACT_ON;
    sd_sweep_result *r2[2];
    for (int k = 0; k < 2; ++k) {
        o.threads = k + 1;
        CHECK(sd_sweep_run(c, &o, &r2[k], err, sizeof err) == SD_SWEEP_ERR_FAULT, "storm fault reported");
    }
    if (r2[0] && r2[1]) {
        CHECK(r2[0]->nrows >= 1 && r2[0]->nrows < 6, "partial rows kept");
        CHECK(r2[0]->status == SD_ERR_EVENT_STORM, "status of the first failure");
        CHECK(strstr(r2[0]->fault, "model.ste = ") != NULL && strstr(r2[0]->fault, "direction up") != NULL,
              "first failure in row order is named");
        size_t pts = 0;
        for (size_t i = 0; i < r2[0]->nrows; ++i) pts += r2[0]->rows[i].poincare_count;
        CHECK(pts == r2[0]->npoincare && r2[0]->npoincare == 31 * r2[0]->nrows, "no points of the failed value");
        CHECK(same_result(r2[0], r2[1]), "faults: same partial result for 1 and 2 threads");
    }
    sd_sweep_result_free(r2[0]);
    sd_sweep_result_free(r2[1]);
    sd_config_free(c);
}

/* The TLE of the stable period-1 motion in permanent contact: negative;
 * with the damping term zeta x' the two exponents sum to -zeta, so the top
 * one lies in [-zeta, 0) and is -zeta/2 unless a Floquet multiplier pair is
 * real. */
static void test_tle(void)
{
    static const char *const sets[] = {"solver.transient=100", "solver.periods=100", "model.load=0.5",
                                       "impact.enabled=false", NULL};
    sd_config *c = config(sets);
    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = 0.9;
    o.to = 1.3;
    o.points = 3;
    o.tle = 1;
    sd_sweep_result *r;
    char err[512];
    CHECK(sd_sweep_run(c, &o, &r, err, sizeof err) == SD_SWEEP_OK, "TLE sweep runs");
    if (r) {
        for (size_t i = 0; i < r->nrows; ++i) {
            CHECK(isfinite(r->rows[i].tle), "TLE finite");
            CHECK(r->rows[i].tle < 0.0 && r->rows[i].tle >= -0.2 - 1e-3, "TLE in [-zeta, 0)");
            CHECK_CLOSE(r->rows[i].tle, -0.1, 0.01, "TLE = -zeta/2 (complex Floquet pair)");
        }
        sd_sweep_result *r1;
        o.threads = 1;
        CHECK(sd_sweep_run(c, &o, &r1, err, sizeof err) == SD_SWEEP_OK, "TLE sweep, 1 thread");
        CHECK(r1 && same_result(r, r1), "TLE: bit-identical for any thread count");
        sd_sweep_result_free(r1);
    }
    sd_sweep_result_free(r);
    sd_config_free(c);
}

/* points_only (spurdyn/sweep.h): the samples feed nothing back, so every
 * row's period, motion, TLE, disengaged fraction, back contact and final
 * state and every Poincaré point are those of the sweep with samples, bit
 * for bit, and only x_min, x_max, x_rms, F_max become NaN; on an impacting
 * integrated sweep (both directions and impact settings, with TLE), on
 * the closed form's impact-free rectangular one and on rk4-paper's coarse
 * steps. */
static void test_points_only(void)
{
    static const char *const integrated[] = {"solver.transient=40", "solver.periods=30", NULL};
    static const char *const closed[] = {"solver.transient=40", "solver.periods=30", "stiffness.model=rectangular",
                                         "friction.model=none", "impact.enabled=false", "solver.exact_linear=true",
                                         NULL};
    /* rk4-paper decides contact at step ends only: an interpolated sample
     * below -D between two of them is no back contact (an independent
     * review's reproducer: at omega = 1.061 x_min = -1.00488, and
     * back_contact followed the samples). */
    static const char *const paper[] = {"solver.transient=60", "solver.periods=30", "model.load=0.03",
                                        "model.damping=0.1", "solver.method=rk4-paper",
                                        "solver.steps_per_period=16", "impact.enabled=false", NULL};
    const char *const *cases[3] = {integrated, closed, paper};
    for (int k = 0; k < 3; ++k) {
        sd_config *c = config(cases[k]);
        sd_sweep_options o = sd_sweep_options_default();
        o.param = "model.omega";
        o.from = k == 2 ? 0.4 : 0.8;
        o.to = k == 2 ? 3.0 : 1.6;
        o.points = k == 2 ? 60 : 5;
        o.directions = k ? SD_SWEEP_UP : SD_SWEEP_UP | SD_SWEEP_DOWN;
        o.impact = k ? 0 : SD_SWEEP_IMPACT_ON | SD_SWEEP_IMPACT_OFF;
        o.tle = !k;
        sd_sweep_result *full = NULL, *pts = NULL;
        char err[512];
        CHECK(sd_sweep_run(c, &o, &full, err, sizeof err) == SD_SWEEP_OK, err);
        o.points_only = 1;
        CHECK(sd_sweep_run(c, &o, &pts, err, sizeof err) == SD_SWEEP_OK, err);
        if (full && pts) {
            int nan_cols = 1, sampled = 1, impacts = 0;
            CHECK(full->nrows == pts->nrows && full->nrows == (k == 2 ? 60u : k ? 5u : 20u), "points_only: the same rows");
            for (size_t i = 0; i < full->nrows && i < pts->nrows; ++i) {
                sd_sweep_row a = full->rows[i], b = pts->rows[i];
                nan_cols &= isnan(b.x_min) && isnan(b.x_max) && isnan(b.x_rms) && isnan(b.F_max);
                sampled &= isfinite(a.x_min) && a.x_max > a.x_min && a.x_rms > 0.0 && isfinite(a.F_max);
                impacts += a.x_min < 1.0; /* contact lost: the impacting branch was reached */
                b.x_min = a.x_min, b.x_max = a.x_max, b.x_rms = a.x_rms, b.F_max = a.F_max;
                CHECK(same_row(&a, &b), "points_only: every other column bit-identical");
            }
            CHECK(nan_cols, "points_only: x_min, x_max, x_rms, F_max NaN");
            CHECK(sampled, "without points_only: the sampled columns are computed");
            CHECK(k || impacts > 0, "the integrated case loses contact somewhere (it exercises the events)");
            CHECK(full->npoincare == pts->npoincare &&
                      !memcmp(full->poincare, pts->poincare, 2 * full->npoincare * sizeof(double)),
                  "points_only: the Poincare points bit-identical");
        }
        sd_sweep_result_free(full);
        sd_sweep_result_free(pts);
        sd_config_free(c);
    }
}

/* Chunks (spurdyn/sweep.h): where the attractor is unique the chunked
 * sweep finds the same steady states as the unchained one (to the
 * transient's decay); its layout is the unchunked one; it is bit-identical
 * for any thread count; a chunk's first value continues from its warm-up,
 * checked against an independent chain of sd_simulate runs. */
static void test_chunks(void)
{
    static const char *const sets[] = {"solver.transient=120", "solver.periods=20", "model.load=0.5", NULL};
    sd_config *c = config(sets);
    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = 0.8;
    o.to = 1.6;
    o.points = 9;
    o.directions = SD_SWEEP_UP | SD_SWEEP_DOWN;
    o.impact = SD_SWEEP_IMPACT_OFF;
    o.threads = 1;
    sd_sweep_result *one = NULL, *ch1 = NULL, *ch2 = NULL;
    char err[512];
    CHECK(sd_sweep_run(c, &o, &one, err, sizeof err) == SD_SWEEP_OK, "unchunked sweep runs");
    o.chunks = 3;
    o.overlap = 2;
    CHECK(sd_sweep_run(c, &o, &ch1, err, sizeof err) == SD_SWEEP_OK, "3 chunks, overlap 2, 1 thread");
    o.threads = 2;
    CHECK(sd_sweep_run(c, &o, &ch2, err, sizeof err) == SD_SWEEP_OK, "3 chunks, overlap 2, 2 threads");
    if (one && ch1 && ch2) {
        CHECK(same_result(ch1, ch2), "chunked: 1 and 2 threads bit-identical");
        CHECK(ch1->nrows == one->nrows && ch1->segments == 2 && ch1->values_total == 18 && ch1->npoincare == one->npoincare,
              "chunked: the unchunked layout (2 segments of 9 values)");
        double worst = 0.0;
        int same_values = 1;
        for (size_t i = 0; i < one->nrows && i < ch1->nrows; ++i) {
            const sd_sweep_row *a = &one->rows[i], *b = &ch1->rows[i];
            same_values &= a->value == b->value && a->direction == b->direction && a->period == b->period;
            double e = fabs(a->x_min - b->x_min) + fabs(a->x_max - b->x_max) + fabs(a->x_rms - b->x_rms);
            if (e > worst) worst = e;
        }
        CHECK(same_values, "chunked: the same values, directions and periods in the same order");
        CHECK_CLOSE(worst, 0.0, 1e-7, "chunked: the same steady states where the motion is unique");
        /* The second chunk of "up" records positions 3..5; its warm-up is
         * positions 1 and 2 from initial.x/v. */
        const sd_sweep_row *first = &ch1->rows[3];
        double x = sd_config_get_double(c, "initial.x"), v = sd_config_get_double(c, "initial.v");
        sd_config *e = config(sets);
        for (long k = 1; k <= 3; ++k) {
            char a[80];
            snprintf(a, sizeof a, "model.omega=%.17g", sd_sweep_value(0.8, 1.6, 9, k));
            sd_config_set(e, a, err, sizeof err);
            sd_config_set(e, "impact.enabled=false", err, sizeof err);
            sd_pair *p = sd_pair_from_config(e, err, sizeof err);
            sd_sim_options so = sd_sim_options_from_config(e, sd_pair_get_model(p));
            so.x0 = x;
            so.v0 = v;
            so.samples_per_period = 64;
            sd_sim_summary sum;
            sd_simulate(sd_pair_get_model(p), &so, NULL, &sum);
            x = sum.y_end[0];
            v = sum.y_end[1];
            sd_pair_free(p);
        }
        sd_config_free(e);
        CHECK(first->x_end == x && first->v_end == v, "chunk 2 starts after its 2 warm-up values (bit-exact chain)");
    }
    sd_sweep_result_free(one);
    sd_sweep_result_free(ch1);
    sd_sweep_result_free(ch2);
    o.chunks = 10;
    CHECK(sd_sweep_check(c, &o, err, sizeof err) == SD_SWEEP_ERR_ARG && strstr(err, "--chunks") && strstr(err, "allowed"),
          "more chunks than points refused");
    o.chunks = 3;
    o.overlap = 9;
    CHECK(sd_sweep_check(c, &o, err, sizeof err) == SD_SWEEP_ERR_ARG && strstr(err, "--overlap"), "overlap >= points refused");
    sd_config_free(c);
}

/* sd_gear_model_at_key (the sweep check's model at --to): a key of the
 * model's parameters gives the pair's model with that value and the rest
 * unchanged, refuses an invalid value, leaves other keys alone; the sweep
 * result keeps a pair with the configuration's own scales. */
static void test_model_at_key(void)
{
    static const char *const sets[] = {"solver.transient=2", "solver.periods=2", NULL};
    sd_config *c = config(sets);
    char err[512] = "";
    sd_pair *p = sd_pair_from_config(c, err, sizeof err);
    CHECK(p != NULL, err);
    int fast = -1;
    sd_gear_model *m = sd_gear_model_at_key(c, p, "model.omega", 1.23, &fast, err, sizeof err);
    CHECK(fast == 1 && m != NULL, "model.omega: the pair's model at the value");
    if (m) {
        const sd_gear_params *a = sd_gear_model_params(m), *b = sd_gear_model_params(sd_pair_get_model(p));
        CHECK(a->omega == 1.23 && a->damping == b->damping && a->load == b->load && a->backlash == b->backlash,
              "only omega changes");
    }
    sd_gear_model_free(m);
    m = sd_gear_model_at_key(c, p, "model.omega", -1.0, &fast, err, sizeof err);
    CHECK(fast == 1 && m == NULL && strstr(err, "omega") != NULL, "model.omega = -1 refused with its reason");
    m = sd_gear_model_at_key(c, p, "pair.module", 4.0, &fast, err, sizeof err);
    CHECK(fast == 0 && m == NULL, "pair.module is not a model parameter");

    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = 1.0;
    o.to = 1.2;
    o.points = 2;
    sd_sweep_result *r = NULL;
    CHECK(sd_sweep_run(c, &o, &r, err, sizeof err) == SD_SWEEP_OK && r && r->pair, "the result keeps a pair");
    if (r && r->pair)
        CHECK(sd_pair_get_scales(r->pair)->length == sd_pair_get_scales(p)->length &&
                  sd_pair_get_scales(r->pair)->force == sd_pair_get_scales(p)->force,
              "the kept pair has the configuration's scales");
    sd_sweep_result_free(r);
    sd_pair_free(p);
    sd_config_free(c);
}

int main(void)
{
    test_model_at_key();
    test_values();
    test_chunks();
    test_arguments();
    test_threads();
    test_continuation();
    test_permanent_contact();
    test_faults();
    test_tle();
    test_points_only();
    return check_report("test_sweep");
}
