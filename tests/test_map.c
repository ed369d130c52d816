/* test_map.c — two-parameter maps (spurdyn/map.h) and the shared pool:
 * the pool runs every index before the first failure exactly once and
 * reports that failure for any thread count; argument checks name the
 * option; the grid is row-major with exact end values; bit-identical maps
 * for 1, 2 and 3 threads (with and without TLE); the known permanent-
 * contact period-1 region at large load without impact (x_min > D, no
 * disengagement, no back contact, negative TLE); faults keep exactly the
 * points before the first failing index; progress on the caller's thread. */
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "spurdyn/classify.h"
#include "spurdyn/lyapunov.h"
#include "spurdyn/map.h"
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

static int same_map(const sd_map_result *a, const sd_map_result *b)
{
    if (a->npoints != b->npoints || a->total != b->total || a->status != b->status || strcmp(a->fault, b->fault))
        return 0;
    for (size_t i = 0; i < a->npoints; ++i) {
        const sd_map_point *p = &a->points[i], *q = &b->points[i];
        if (!same_double(p->x_value, q->x_value) || !same_double(p->y_value, q->y_value) || p->period != q->period ||
            !same_double(p->tle, q->tle) || !same_double(p->x_min, q->x_min) || !same_double(p->x_max, q->x_max) ||
            !same_double(p->disengaged_fraction, q->disengaged_fraction) || p->back_contact != q->back_contact ||
            p->impact != q->impact || !same_double(p->tle_error, q->tle_error) || p->motion != q->motion)
            return 0;
    }
    return 1;
}

/* ----- the pool ----------------------------------------------------------- */

typedef struct {
    atomic_int runs[40];
} pool_ctx;

static int item(void *ctx, sd_map_pool *pool, size_t i, int worker, char *err, size_t errlen)
{
    pool_ctx *pc = ctx;
    atomic_fetch_add(&pc->runs[i], 1);
    sd_map_partial(pool, worker, 0.5);
    if (i == 9 || i == 23) {
        snprintf(err, errlen, "item %zu failed", i);
        return -7;
    }
    return 0;
}

static void test_pool(void)
{
    for (int t = 1; t <= 4; ++t) {
        pool_ctx pc;
        for (int i = 0; i < 40; ++i) atomic_init(&pc.runs[i], 0);
        int status = 0;
        char err[64];
        size_t first = sd_map_parallel(40, t, item, &pc, NULL, NULL, &status, err, sizeof err);
        CHECK(first == 9, "pool: the first failing index");
        CHECK(status == -7 && !strcmp(err, "item 9 failed"), "pool: that item's status and message");
        int once = 1, over = 0;
        for (int i = 0; i <= 9; ++i) once &= atomic_load(&pc.runs[i]) == 1;
        for (int i = 10; i < 40; ++i) over |= atomic_load(&pc.runs[i]) > 1;
        CHECK(once, "pool: every index up to the first failure ran exactly once");
        CHECK(!over, "pool: no index ran twice");
    }
    int status = 1;
    char err[8] = "x";
    pool_ctx pc;
    for (int i = 0; i < 40; ++i) atomic_init(&pc.runs[i], 0);
    CHECK(sd_map_parallel(9, 3, item, &pc, NULL, NULL, &status, err, sizeof err) == 9 && status == 0 && !err[0],
          "pool: no failure returns n, status 0, empty message");
}

/* A source handing out every third index, as another process's share
 * would look (spurdyn/map.h: sd_work_source); stops after a failure. */
typedef struct {
    size_t next, n;
    int failures;
    size_t failed_index;
} third_source;

static int third_claim(void *ctx, size_t *i)
{
    third_source *s = ctx;
    if (s->failures || s->next >= s->n) return 0;
    *i = s->next;
    s->next += 3;
    return 1;
}

static void third_failed(void *ctx, size_t i)
{
    third_source *s = ctx;
    s->failures++;
    s->failed_index = i;
}

static void test_pool_source(void)
{
    for (int t = 1; t <= 3; ++t) {
        pool_ctx pc;
        for (int i = 0; i < 40; ++i) atomic_init(&pc.runs[i], 0);
        third_source ts = {0, 40, 0, 0};
        sd_work_source src = {third_claim, third_failed, &ts};
        int status = 0;
        char err[64];
        sd_map_parallel_from(&src, 40, t, item, &pc, NULL, NULL, &status, err, sizeof err);
        /* Indices 0, 3, 6, 9 (fails: -7) are handed out and run once; other
         * workers may have claimed and run a few later multiples of 3
         * before the failure reached the source (at most once each, and
         * then a leading run 12, 15, ...); nothing else runs. */
        int ok = 1, gap = 0;
        for (int i = 0; i < 40; ++i) {
            int r = atomic_load(&pc.runs[i]);
            int good = i % 3 ? r == 0 : i <= 9 ? r == 1 : r <= 1 && !(gap && r);
            if (i % 3 == 0 && i > 9 && r == 0) gap = 1;
            if (!good) {
                fprintf(stderr, "  threads %d: index %d ran %d times\n", t, i, r);
                ok = 0;
            }
        }
        CHECK(ok, "pool with a source: only the source's indices run, each once, in order up to the failure");
        CHECK(ts.failures == 1 && ts.failed_index == 9 && status == -7, "pool with a source: failed() told of item 9");
    }
}

/* ----- arguments ---------------------------------------------------------- */

static sd_map_options base_options(void)
{
    sd_map_options o = sd_map_options_default();
    o.x = (sd_map_axis){"model.omega", 1.3, 1.7, 3};
    o.y = (sd_map_axis){"model.load", 0.5, 0.8, 2};
    return o;
}

static void expect_arg(const sd_config *c, const sd_map_options *o, const char *needle, const char *what)
{
    char err[512];
    CHECK(sd_map_check(c, o, err, sizeof err) == SD_MAP_ERR_ARG, what);
    CHECK(strstr(err, needle) != NULL && strstr(err, "allowed") != NULL, what);
    if (!strstr(err, needle)) fprintf(stderr, "  message: %s\n", err);
    sd_map_result *r = (sd_map_result *)1;
    CHECK(sd_map_run(c, o, &r, err, sizeof err) == SD_MAP_ERR_ARG && r == NULL, "run refuses the same options");
}

static void test_arguments(void)
{
    sd_config *c = config(NULL);
    sd_map_options o = base_options();
    char err[512];
    CHECK(sd_map_check(c, &o, err, sizeof err) == 0 && !err[0], "valid options pass");
    sd_map_options b = o;
    b.x.key = "model.omgea";
    expect_arg(c, &b, "--x model.omgea", "unknown key");
    b = o;
    b.y.key = "solver.transient";
    expect_arg(c, &b, "--y solver.transient", "integer key");
    b = o;
    b.y.key = "model.omega";
    expect_arg(c, &b, "--y model.omega", "same key twice");
    b = o;
    b.x.points = 0;
    expect_arg(c, &b, "--x model.omega", "N = 0");
    b = o;
    b.x.points = 1;
    expect_arg(c, &b, "--x model.omega", "N = 1 with A != B");
    b = o;
    b.y.to = b.y.from;
    expect_arg(c, &b, "--y model.load", "A == B with N > 1");
    b = o;
    b.x.from = 0.0;
    expect_arg(c, &b, "--x model.omega 0", "a corner out of the key's range");
    b = o;
    b.impact = 2;
    expect_arg(c, &b, "--impact", "impact setting");
    b = o;
    b.threads = -1;
    expect_arg(c, &b, "--threads", "negative threads");
    b = o;
    b.x = (sd_map_axis){"model.omega", 1.5, 1.5, 1};
    CHECK(sd_map_check(c, &b, err, sizeof err) == 0, "N = 1 with A == B is one value");
    sd_config_free(c);
}

/* ----- runs --------------------------------------------------------------- */

static pthread_t main_thread;
typedef struct {
    int calls, off_thread, decreasing;
    double last;
} progress_log;

static void on_progress(void *ctx, double f)
{
    progress_log *l = ctx;
    if (!pthread_equal(pthread_self(), main_thread)) l->off_thread = 1;
    if (f < l->last) l->decreasing = 1;
    l->last = f;
    l->calls++;
}

/* The default (impacting) configuration on a 5 x 3 grid of omega and
 * load: varied motions, cheap runs. */
static sd_config *impacting_grid(sd_map_options *o)
{
    static const char *const sets[] = {"solver.transient=60", "solver.periods=30", NULL};
    *o = sd_map_options_default();
    o->x = (sd_map_axis){"model.omega", 0.6, 2.2, 5};
    o->y = (sd_map_axis){"model.load", 0.05, 0.3, 3};
    return config(sets);
}

static void test_threads_and_grid(void)
{
    sd_map_options o;
    sd_config *c = impacting_grid(&o);
    sd_map_result *r[3] = {NULL, NULL, NULL};
    char err[512];
    progress_log log = {0, 0, 0, -1.0};
    for (int t = 0; t < 3; ++t) {
        o.threads = t + 1;
        o.on_progress = t == 1 ? on_progress : NULL;
        o.ctx = &log;
        CHECK(sd_map_run(c, &o, &r[t], err, sizeof err) == SD_MAP_OK, "map runs");
    }
    if (r[0] && r[1] && r[2]) {
        CHECK(r[0]->npoints == 15 && r[0]->nx == 5 && r[0]->ny == 3 && r[0]->total == 15, "15 points");
        CHECK(same_map(r[0], r[1]) && same_map(r[0], r[2]), "bit-identical for 1, 2 and 3 threads");
        int order = 1;
        for (size_t i = 0; i < 15; ++i) {
            order &= r[0]->points[i].x_value == sd_sweep_value(0.6, 2.2, 5, (long)(i % 5));
            order &= r[0]->points[i].y_value == sd_sweep_value(0.05, 0.3, 3, (long)(i / 5));
        }
        CHECK(order, "row-major order, y outer");
        CHECK(r[0]->points[0].x_value == 0.6 && r[0]->points[14].x_value == 2.2 && r[0]->points[14].y_value == 0.3,
              "exact end values");
        CHECK(isnan(r[0]->points[3].tle), "no TLE unless asked");
        int impact = 1;
        for (size_t i = 0; i < 15; ++i) impact &= r[0]->points[i].impact == 1;
        CHECK(impact, "impact as configured (on)");
    }
    CHECK(log.calls >= 2 && !log.off_thread && !log.decreasing && log.last == 1.0,
          "progress on the caller's thread, non-decreasing, ending at 1");
    for (int t = 0; t < 3; ++t) sd_map_result_free(r[t]);

    /* With TLE: still identical. */
    o.x = (sd_map_axis){"model.omega", 0.8, 1.6, 3};
    o.y = (sd_map_axis){"model.ste", 0.1, 0.2, 2};
    o.tle = 1;
    o.on_progress = NULL;
    for (int t = 0; t < 2; ++t) {
        o.threads = t + 1;
        r[t] = NULL;
        CHECK(sd_map_run(c, &o, &r[t], err, sizeof err) == SD_MAP_OK, "map with TLE runs");
    }
    if (r[0] && r[1]) {
        CHECK(same_map(r[0], r[1]), "TLE map bit-identical for 1 and 2 threads");
        int finite = 1;
        for (size_t i = 0; i < r[0]->npoints; ++i) finite &= isfinite(r[0]->points[i].tle);
        CHECK(finite, "TLE finite everywhere");
    }
    sd_map_result_free(r[0]);
    sd_map_result_free(r[1]);
    sd_config_free(c);
}

static void test_linear_region(void)
{
    /* Large load without impact: the mean deflection 0.5 exceeds the
     * response amplitude (<= 0.3 here), so the teeth never separate and the
     * motion is the unique period-1 response of the parametrically excited
     * linear oscillator (omega well below the parametric resonance at 2). */
    static const char *const sets[] = {"solver.transient=200", "solver.periods=40", NULL};
    sd_config *c = config(sets);
    sd_map_options o = sd_map_options_default();
    o.x = (sd_map_axis){"model.omega", 1.3, 1.7, 5};
    o.y = (sd_map_axis){"model.load", 0.5, 0.8, 4};
    o.impact = 0;
    o.tle = 1;
    o.threads = 2;
    sd_map_result *r = NULL;
    char err[512];
    CHECK(sd_map_run(c, &o, &r, err, sizeof err) == SD_MAP_OK, "linear-region map runs");
    if (r) {
        int ok = 1;
        for (size_t i = 0; i < r->npoints; ++i) {
            const sd_map_point *p = &r->points[i];
            int good = p->period == 1 && p->disengaged_fraction == 0.0 && !p->back_contact && p->x_min > 1.0 &&
                       p->tle < 0.0 && p->impact == 0 && p->motion == SD_MOTION_PERIODIC && p->tle_error > 0.0 &&
                       p->tle_error < 0.1 * -p->tle;
            if (!good)
                fprintf(stderr, "  omega %g load %g: period %d disengaged %g back %d x_min %g tle %g\n", p->x_value,
                        p->y_value, p->period, p->disengaged_fraction, p->back_contact, p->x_min, p->tle);
            ok &= good;
        }
        CHECK(r->npoints == 20 && ok,
              "period 1, permanent contact, negative TLE (error < 10 %) everywhere, classified periodic");
    }
    sd_map_result_free(r);
    sd_config_free(c);
}

static void test_faults(void)
{
    /* Every point starts far away: the very first point fails. */
    static const char *const far[] = {"solver.transient=3", "solver.periods=3", "initial.x=1e300", "initial.v=1e300",
                                      NULL};
    sd_config *c = config(far);
    sd_map_options o = base_options();
    o.impact = 0;
    sd_map_result *r = NULL;
    char err[512];
    CHECK(sd_map_run(c, &o, &r, err, sizeof err) == SD_MAP_ERR_FAULT, "fault reported");
    CHECK(r && r->npoints == 0 && r->status < 0, "no points before the failed one");
    CHECK(r && strstr(r->fault, "model.omega = 1.3, model.load = 0.5 (impact off)") != NULL, "the fault names the point");
    CHECK(strstr(err, "model.omega = 1.3") != NULL, "err holds the fault too");
    sd_map_result_free(r);
    sd_config_free(c);

    /* Rattling under strong excitation trips the event cap part-way
     * through the grid (larger ste, the outer index). */
    static const char *const storm[] = {"solver.transient=30", "solver.periods=30", "solver.max_events_per_period=10",
                                        "model.load=0.02", NULL};
    c = config(storm);
    o.x = (sd_map_axis){"model.omega", 2.5, 3.0, 2};
    o.y = (sd_map_axis){"model.ste", 0.0, 3.0, 6};
    o.impact = 1;
    sd_map_result *r2[2] = {NULL, NULL};
    for (int t = 0; t < 2; ++t) {
        o.threads = t + 1;
        CHECK(sd_map_run(c, &o, &r2[t], err, sizeof err) == SD_MAP_ERR_FAULT, "storm fault reported");
    }
    if (r2[0] && r2[1]) {
        CHECK(r2[0]->npoints >= 2 && r2[0]->npoints < 12, "partial points kept");
        CHECK(r2[0]->status == SD_ERR_EVENT_STORM, "status of the first failure");
        CHECK(strstr(r2[0]->fault, "model.ste = ") != NULL, "the failed point is named");
        CHECK(same_map(r2[0], r2[1]), "the same partial map for 1 and 2 threads");
        printf("storm: %zu of %zu points before the fault: %s\n", r2[0]->npoints, r2[0]->total, r2[0]->fault);
    }
    sd_map_result_free(r2[0]);
    sd_map_result_free(r2[1]);
    sd_config_free(c);
}

static void test_chaotic_point(void)
{
    /* Fig. 8(a)'s pair (zeta 0.2, epsilon 0.15, D 1, impact with the
     * paper's Hertz variant) at omega = 1.55, Fbar = 0.1: no period up to
     * 64 and a TLE far above its error; omega = 1.6 next to it is period 2
     * with a negative TLE. The classification must follow both. */
    static const char *const sets[] = {"model.damping=0.2", "model.ste=0.15", "model.backlash=1",
                                       "impact.hertz=paper", "solver.transient=500", "solver.periods=200", NULL};
    sd_config *c = config(sets);
    sd_map_options o = sd_map_options_default();
    o.x = (sd_map_axis){"model.omega", 1.55, 1.6, 2};
    o.y = (sd_map_axis){"model.load", 0.1, 0.1, 1};
    o.tle = 1;
    sd_map_result *r = NULL;
    char err[512];
    CHECK(sd_map_run(c, &o, &r, err, sizeof err) == SD_MAP_OK && r && r->npoints == 2, "fig. 8a neighbourhood map runs");
    if (r && r->npoints == 2) {
        const sd_map_point *a = &r->points[0], *b = &r->points[1];
        fprintf(stderr, "  omega 1.55: period %d TLE %.4f +- %.4f %s; 1.6: period %d TLE %.4f %s\n", a->period, a->tle,
                a->tle_error, sd_motion_name((sd_motion)a->motion), b->period, b->tle,
                sd_motion_name((sd_motion)b->motion));
        CHECK(a->period == 0 && a->tle > 3.0 * a->tle_error && a->tle > 0.01 && a->motion == SD_MOTION_CHAOTIC,
              "omega 1.55: no period, TLE > 3 sigma and > 0.01, classified chaotic");
        CHECK(b->period == 2 && b->tle < 0.0 && b->motion == SD_MOTION_PERIODIC, "omega 1.6: period 2, periodic");
        /* Independently of the variational estimate: the two-trajectory
         * (definition-based) exponent from the same steady state. */
        sd_config *e = config(sets);
        sd_config_set(e, "model.omega=1.55", err, sizeof err);
        sd_config_set(e, "model.load=0.1", err, sizeof err);
        sd_pair *p = sd_pair_from_config(e, err, sizeof err);
        if (p) {
            const sd_gear_model *m = sd_pair_get_model(p);
            sd_sim_options so = sd_sim_options_from_config(e, m);
            sd_sim_summary sum;
            sd_simulate(m, &so, NULL, &sum);
            sd_lyap_options lo = sd_lyap_options_default();
            lo.transient_periods = 0;
            lo.periods = so.record_periods;
            lo.nexp = 1;
            lo.solver = so.solver;
            sd_lyap_result two;
            int trc = sd_gear_lyapunov_two_trajectory(m, sum.y_end, &lo, &two);
            fprintf(stderr, "  omega 1.55: two-trajectory TLE %.4f +- %.4f\n", two.exponent[0], two.top_error);
            CHECK(trc == SD_OK && two.exponent[0] > 0.01 &&
                      fabs(two.exponent[0] - a->tle) < 4.0 * (two.top_error + a->tle_error),
                  "omega 1.55: the two-trajectory estimate is positive too and agrees within 4 (sigma_1 + sigma_2)");
            sd_pair_free(p);
        }
        sd_config_free(e);
    }
    sd_map_result_free(r);
    sd_config_free(c);
}

/* points_only (spurdyn/map.h): x_min, x_max NaN, every other column of
 * every point that of the map with samples, bit for bit (the samples feed
 * nothing back), with the TLE, on an impacting grid with varied motions. */
static void test_points_only(void)
{
    sd_map_options o;
    sd_config *c = impacting_grid(&o);
    o.tle = 1;
    sd_map_result *full = NULL, *pts = NULL;
    char err[512];
    CHECK(sd_map_run(c, &o, &full, err, sizeof err) == SD_MAP_OK, err);
    o.points_only = 1;
    CHECK(sd_map_run(c, &o, &pts, err, sizeof err) == SD_MAP_OK, err);
    if (full && pts && full->npoints == pts->npoints) {
        int nan_x = 1, finite_x = 1, lost = 0;
        for (size_t i = 0; i < pts->npoints; ++i) {
            nan_x &= isnan(pts->points[i].x_min) && isnan(pts->points[i].x_max);
            finite_x &= full->points[i].x_min < full->points[i].x_max;
            lost += full->points[i].x_min < 1.0; /* contact lost somewhere: events exercised */
            pts->points[i].x_min = full->points[i].x_min;
            pts->points[i].x_max = full->points[i].x_max;
        }
        CHECK(nan_x && finite_x && lost > 0, "points_only: x_min, x_max NaN (computed without it)");
        CHECK(same_map(full, pts), "points_only: every other column bit-identical");
    } else {
        CHECK(0, "points_only: both maps ran with the same points");
    }
    sd_map_result_free(full);
    sd_map_result_free(pts);
    sd_config_free(c);
}

int main(void)
{
    main_thread = pthread_self();
    test_points_only();
    test_pool();
    test_pool_source();
    test_chaotic_point();
    test_arguments();
    test_threads_and_grid();
    test_linear_region();
    test_faults();
    return check_report("test_map");
}
