/* test_solver.c — the event-accurate driver against closed-form solutions:
 * smooth accuracy, event location, time events, convergence orders of the
 * three methods on an impact oscillator with many impacts, and the
 * event-storm cap on a Zeno bouncing ball. */
#include "check.h"
#include "spurdyn/solver.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- impact oscillator: x'' = -x for x < b, rebound v+ = -e v- at x = b -- */
typedef struct {
    double b, e;
    int impacts;
    double last_impact;
} impact_osc;

static int osc_rhs(double t, const double *y, double *f, void *p)
{
    (void)t;
    (void)p;
    f[0] = y[1];
    f[1] = -y[0];
    return 0;
}
static void osc_guards(double t, const double *y, double *g, int *dir, void *p)
{
    (void)t;
    g[0] = y[0] - ((impact_osc *)p)->b;
    dir[0] = +1;
}
static int osc_event(double t, double *y, int which, void *p)
{
    impact_osc *o = p;
    if (which != 0) return 0;
    y[0] = o->b;
    y[1] = -o->e * y[1];
    ++o->impacts;
    o->last_impact = t;
    return 1;
}
/* rk4-paper: detect x >= b at a step end and reflect there. */
static int osc_sync(double t, double *y, void *p)
{
    impact_osc *o = p;
    if (y[0] >= o->b && y[1] > 0.0) {
        y[1] = -o->e * y[1];
        ++o->impacts;
        o->last_impact = t;
        return 1;
    }
    return 0;
}

/* Exact solution: piecewise harmonic, impacts where R cos(t - t0 - phi) = b. */
static void osc_exact(double b, double e, double x0, double v0, double t_end, double *x, double *v,
                      int *impacts)
{
    double t0 = 0.0;
    *impacts = 0;
    for (;;) {
        double R = hypot(x0, v0), phi = atan2(v0, x0);
        double tn = INFINITY;
        if (R > b) {
            /* x(t) = R cos(t - t0 - phi); first t > t0 (not at t0) with x = b rising. */
            double a = acos(b / R);  /* crossings at t0 + phi +- a + 2 pi k; rising at -a */
            double base = t0 + phi - a;
            double k = ceil((t0 - base) / (2.0 * M_PI) + 1e-12);
            tn = base + 2.0 * M_PI * k;
            if (tn - t0 < 1e-9) tn += 2.0 * M_PI;
        }
        if (tn > t_end) {
            double dt = t_end - t0;
            *x = x0 * cos(dt) + v0 * sin(dt);
            *v = -x0 * sin(dt) + v0 * cos(dt);
            return;
        }
        double dt = tn - t0;
        double vb = -x0 * sin(dt) + v0 * cos(dt);
        x0 = b;
        v0 = -e * vb;
        t0 = tn;
        ++*impacts;
    }
}

static double run_osc(sd_method m, double h, double tol, double t_end, int *impacts, double *xv)
{
    impact_osc o = {0.5, 0.95, 0, 0.0};
    sd_system sys = {2, osc_rhs, 1, osc_guards, NULL, osc_event, osc_sync, &o};
    sd_solver_options opt = sd_solver_options_default();
    opt.method = m;
    opt.h_fixed = h;
    opt.rtol = opt.atol = tol;
    sd_solver *s = sd_solver_alloc(&sys, &opt);
    double y0[2] = {0.0, 1.0};
    sd_solver_reset(s, 0.0, y0);
    int rc = sd_solver_advance(s, t_end, NULL);
    CHECK(rc == SD_OK, "impact oscillator integrates");
    xv[0] = sd_solver_state(s)[0];
    xv[1] = sd_solver_state(s)[1];
    *impacts = o.impacts;
    sd_solver_free(s);
    double xe, ve;
    int ni;
    osc_exact(0.5, 0.95, 0.0, 1.0, t_end, &xe, &ve, &ni);
    return hypot(xv[0] - xe, xv[1] - ve);
}

/* ---- time events: x' = slope that switches at t = 0.3 k (exact: linear) -- */
typedef struct {
    int k;
} switching;
static int sw_rhs(double t, const double *y, double *f, void *p)
{
    (void)t;
    (void)y;
    f[0] = (((switching *)p)->k % 2) ? -1.0 : 2.0;
    return 0;
}
static double sw_next(double t, void *p)
{
    (void)p;
    double n = floor(t / 0.3 + 1e-12) + 1.0;
    return 0.3 * n;
}
static int sw_event(double t, double *y, int which, void *p)
{
    (void)t;
    (void)y;
    if (which == SD_EVENT_TIME) ((switching *)p)->k++;
    return 0;
}

/* ---- Zeno bouncing ball: x'' = -1, x >= 0, v+ = -e v- ------------------- */
static int ball_rhs(double t, const double *y, double *f, void *p)
{
    (void)t;
    (void)p;
    f[0] = y[1];
    f[1] = -1.0;
    return 0;
}
static void ball_guards(double t, const double *y, double *g, int *dir, void *p)
{
    (void)t;
    (void)p;
    g[0] = y[0];
    dir[0] = -1;
}
static int ball_event(double t, double *y, int which, void *p)
{
    (void)t;
    (void)which;
    y[0] = 0.0;
    y[1] = -*(double *)p * y[1];
    return 1;
}
typedef struct {
    double times[64];
    int n;
} event_log;
static int log_event(void *ctx, double t, int which, int kind, const double *yb, const double *ya)
{
    (void)which;
    (void)kind;
    (void)yb;
    (void)ya;
    event_log *l = ctx;
    if (l->n < 64) l->times[l->n++] = t;
    return 0;
}

/* An observer that asks the driver to stop after every step. */
static int stop_each_step(void *ctx, const sd_solver *s, double t0, double t1)
{
    (void)s;
    (void)t0;
    (void)t1;
    ++*(int *)ctx;
    return 1;
}

int main(void)
{
    /* 1. Smooth accuracy of dopri5 on the harmonic oscillator. */
    {
        impact_osc o = {10.0, 1.0, 0, 0.0}; /* barrier never reached */
        sd_system sys = {2, osc_rhs, 1, osc_guards, NULL, osc_event, NULL, &o};
        sd_solver_options opt = sd_solver_options_default();
        opt.rtol = opt.atol = 1e-12;
        sd_solver *s = sd_solver_alloc(&sys, &opt);
        double y0[2] = {1.0, 0.0};
        sd_solver_reset(s, 0.0, y0);
        CHECK(sd_solver_advance(s, 50.0, NULL) == SD_OK, "harmonic oscillator");
        CHECK_CLOSE(sd_solver_state(s)[0], cos(50.0), 1e-9, "x(50) = cos 50");
        CHECK_CLOSE(sd_solver_state(s)[1], -sin(50.0), 1e-9, "v(50) = -sin 50");
        sd_solver_free(s);
    }
    /* 2. Event times of the impact oscillator: all impacts over [0, 60]
     *    against the closed form, relative error <= 1e-12. */
    {
        impact_osc o = {0.5, 0.95, 0, 0.0};
        sd_system sys = {2, osc_rhs, 1, osc_guards, NULL, osc_event, NULL, &o};
        sd_solver_options opt = sd_solver_options_default();
        opt.rtol = opt.atol = 1e-13;
        sd_solver *s = sd_solver_alloc(&sys, &opt);
        double y0[2] = {0.0, 1.0};
        sd_solver_reset(s, 0.0, y0);
        event_log log = {{0}, 0};
        sd_observer obs = {NULL, log_event, &log};
        CHECK(sd_solver_advance(s, 60.0, &obs) == SD_OK, "impact oscillator, tight tolerance");
        /* Closed-form impact times. */
        double x0 = 0.0, v0 = 1.0, t0 = 0.0, worst = 0.0;
        for (int i = 0; i < log.n; ++i) {
            double R = hypot(x0, v0), phi = atan2(v0, x0), a = acos(0.5 / R);
            double base = t0 + phi - a;
            double tn = base + 2.0 * M_PI * ceil((t0 - base) / (2.0 * M_PI) + 1e-12);
            if (tn - t0 < 1e-9) tn += 2.0 * M_PI;
            double rel = fabs(log.times[i] - tn) / tn;
            if (rel > worst) worst = rel;
            double vb = -x0 * sin(tn - t0) + v0 * cos(tn - t0);
            x0 = 0.5;
            v0 = -0.95 * vb;
            t0 = tn;
        }
        CHECK(log.n >= 9, "at least 9 impacts in [0, 60]");
        CHECK_CLOSE(worst, 0.0, 1e-12, "impact times, worst relative error");
        sd_solver_free(s);
    }
    /* 3. Time events are landed on exactly: piecewise-linear exact solution. */
    {
        for (int m = 0; m < 2; ++m) {
            switching sw = {0};
            sd_system sys = {1, sw_rhs, 0, NULL, sw_next, sw_event, NULL, &sw};
            sd_solver_options opt = sd_solver_options_default();
            opt.method = m ? SD_METHOD_RK4 : SD_METHOD_DOPRI5;
            opt.h_fixed = m ? 0.07 : 0.0;
            sd_solver *s = sd_solver_alloc(&sys, &opt);
            double y0[1] = {0.0};
            sd_solver_reset(s, 0.0, y0);
            CHECK(sd_solver_advance(s, 3.0, NULL) == SD_OK, "switching slopes");
            /* 10 intervals of 0.3: 5 at slope 2, 5 at slope -1 -> 0.3*(10 - 5) = 1.5 */
            CHECK_CLOSE(sd_solver_state(s)[0], 1.5, 1e-12, m ? "rk4: exact through time events" : "dopri5: exact through time events");
            CHECK(sw.k == 10, "ten time events handled (the one at t_end included)");
            sd_solver_free(s);
        }
    }
    /* 4. Convergence orders on the impact oscillator over [0, 40] (6 impacts). */
    {
        int ni;
        double xv[2];
        double hs[3] = {0.02, 0.01, 0.005};
        double err_rk4[3], err_dp[3], err_paper[3];
        for (int i = 0; i < 3; ++i) {
            err_rk4[i] = run_osc(SD_METHOD_RK4, hs[i], 0, 40.0, &ni, xv);
            err_dp[i] = run_osc(SD_METHOD_DOPRI5, hs[i] * 10, 1, 40.0, &ni, xv);
            err_paper[i] = run_osc(SD_METHOD_RK4_PAPER, hs[i], 0, 40.0, &ni, xv);
        }
        double p_rk4 = log2(err_rk4[1] / err_rk4[2]);
        double p_dp = log2(err_dp[1] / err_dp[2]);
        double p_paper = log2(err_paper[0] / err_paper[2]) / 2.0;
        printf("orders: rk4 %.2f (err %.2e), dopri5 fixed %.2f (err %.2e), rk4-paper %.2f (err %.2e)\n",
               p_rk4, err_rk4[2], p_dp, err_dp[2], p_paper, err_paper[2]);
        CHECK_CLOSE(p_rk4, 4.0, 0.3, "event-aligned rk4 is 4th order with impacts");
        CHECK_CLOSE(p_dp, 5.0, 0.5, "fixed-step dopri5 is 5th order with impacts");
        CHECK(p_paper < 1.5, "rk4-paper (events at step ends) is at most 1st order");
        /* Adaptive: error tracks the tolerance. */
        double e8 = run_osc(SD_METHOD_DOPRI5, 0, 1e-8, 40.0, &ni, xv);
        double e11 = run_osc(SD_METHOD_DOPRI5, 0, 1e-11, 40.0, &ni, xv);
        CHECK(e8 < 1e-6 && e11 < 1e-9 && e11 < e8 / 50.0, "adaptive dopri5 error follows the tolerance");
    }
    /* 5. Zeno bouncing ball: the event cap stops it with a clear status. */
    {
        double e = 0.5;
        sd_system sys = {2, ball_rhs, 1, ball_guards, NULL, ball_event, NULL, &e};
        sd_solver_options opt = sd_solver_options_default();
        opt.max_events = 50;
        opt.event_window = 1.0;
        sd_solver *s = sd_solver_alloc(&sys, &opt);
        double y0[2] = {1.0, 0.0};
        sd_solver_reset(s, 0.0, y0);
        int rc = sd_solver_advance(s, 10.0, NULL);
        CHECK(rc == SD_ERR_EVENT_STORM || rc == SD_ERR_STEP_UNDERFLOW, "Zeno ball ends with a storm/underflow status");
        /* Accumulation point: t_inf = sqrt(2)(1 + 2e/(1-e)) = 3 sqrt(2). */
        CHECK(sd_solver_time(s) < 3.0 * sqrt(2.0) + 1e-6, "stopped before the accumulation point");
        CHECK(strlen(sd_status_string(rc)) > 10, "status has a message");
        sd_solver_free(s);
    }
    /* 6. A run stopped by its observer after every step and resumed gives
     *    the uninterrupted run's state (the derivative kept for the next
     *    step must be the one at the state the step starts from). */
    for (int m = 0; m < 2; ++m) {
        sd_method meth = m ? SD_METHOD_RK4 : SD_METHOD_RK4_PAPER;
        impact_osc o = {10.0, 1.0, 0, 0.0}; /* barrier never reached */
        sd_system sys = {2, osc_rhs, 1, osc_guards, NULL, osc_event, NULL, &o};
        sd_solver_options opt = sd_solver_options_default();
        opt.method = meth;
        opt.h_fixed = 0.01;
        double y0[2] = {1.0, 0.0}, whole[2], pieces[2];
        sd_solver *s = sd_solver_alloc(&sys, &opt);
        sd_solver_reset(s, 0.0, y0);
        CHECK(sd_solver_advance(s, 5.0, NULL) == SD_OK, "uninterrupted run");
        memcpy(whole, sd_solver_state(s), sizeof whole);
        sd_solver_reset(s, 0.0, y0);
        int stops = 0, rc = SD_OK;
        sd_observer obs = {stop_each_step, NULL, &stops};
        while (rc == SD_OK && sd_solver_time(s) < 5.0 && stops < 1000) rc = sd_solver_advance(s, 5.0, &obs);
        memcpy(pieces, sd_solver_state(s), sizeof pieces);
        CHECK(rc == SD_OK && stops == 500, "stopped after each of the 500 steps");
        CHECK_CLOSE(pieces[0], whole[0], 1e-14, m ? "rk4: resumed x(5) = uninterrupted x(5)"
                                                  : "rk4-paper: resumed x(5) = uninterrupted x(5)");
        CHECK_CLOSE(pieces[1], whole[1], 1e-14, m ? "rk4: resumed v(5) = uninterrupted v(5)"
                                                  : "rk4-paper: resumed v(5) = uninterrupted v(5)");
        CHECK_CLOSE(whole[0], cos(5.0), 1e-8, "the uninterrupted run is x = cos t");
        sd_solver_free(s);
    }
    return check_report("test_solver");
}
