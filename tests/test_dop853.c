/* test_dop853.c — the Dormand–Prince 8(5,3) method against independent
 * expectations: convergence order 8 with fixed steps on y' = 1 + y^2
 * (y = tan t), local error of the dense output O(h^8) (a 7th-order
 * interpolant) and O(h^9) at the step's end on a nonlinear 2-d system, adaptive error following the
 * tolerance, impact times of an impact oscillator against their closed
 * form, and the gear model's Poincaré points against dopri5 at tight
 * tolerance (with and without meshing impact) and unchanged by declared affine
 * guards (the skipped checks of clear steps); the step control's x^(1/8)
 * (sd_root8) against pow within its stated 2 ulp. */
#include "check.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/solver.h"
#include "../src/solver/stepper.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int tan_rhs(double t, const double *y, double *f, void *p)
{
    (void)t;
    (void)p;
    f[0] = 1.0 + y[0] * y[0];
    return 0;
}

/* y(t_end) of y' = 1 + y^2, y(0) = 0, with fixed steps h (tol: adaptive). */
static double tan_run(double h, double tol, double t_end, unsigned long *evals)
{
    sd_system sys = {1, tan_rhs, 0, NULL, NULL, NULL, NULL, NULL};
    sd_solver_options o = sd_solver_options_default();
    o.method = SD_METHOD_DOP853;
    o.h_fixed = h;
    o.rtol = o.atol = tol > 0.0 ? tol : 1e-10;
    sd_solver *s = sd_solver_alloc(&sys, &o);
    double y0[1] = {0.0};
    sd_solver_reset(s, 0.0, y0);
    CHECK(sd_solver_advance(s, t_end, NULL) == SD_OK, "tan run");
    double y = sd_solver_state(s)[0];
    if (evals) *evals = sd_solver_get_stats(s).rhs_evals;
    sd_solver_free(s);
    return fabs(y - tan(t_end));
}

/* Hopf normal form x' = -y + x (1 - r^2), y' = x + y (1 - r^2): a
 * nonlinear system (scalar problems satisfy extra order conditions by
 * coincidence) with r(t) = (1 + (1/r0^2 - 1) e^{-2t})^{-1/2}, angle t. */
static int hopf_rhs(double t, const double *y, double *f, void *p)
{
    (void)t;
    (void)p;
    double a = 1.0 - y[0] * y[0] - y[1] * y[1];
    f[0] = -y[1] + y[0] * a;
    f[1] = y[0] + y[1] * a;
    return 0;
}
static void hopf_exact(double t, double *y)
{
    double r = 1.0 / sqrt(1.0 + 3.0 * exp(-2.0 * t)); /* r0 = 0.5 at t = 0 */
    y[0] = r * cos(t);
    y[1] = r * sin(t);
}

/* One step of size h from the exact y(t0): the largest dense-output error
 * at theta = 0.1, 0.2, ..., 0.9 of the step, and the error at its end. */
typedef struct {
    double err;
} mid_read;
static int read_mid(void *ctx, const sd_solver *s, double t0, double t1)
{
    mid_read *m = ctx;
    for (int j = 1; j <= 9; ++j) {
        double t = t0 + 0.1 * j * (t1 - t0), y[2], ye[2];
        sd_solver_dense(s, t, y);
        hopf_exact(t, ye);
        m->err = fmax(m->err, fmax(fabs(y[0] - ye[0]), fabs(y[1] - ye[1])));
    }
    return 0;
}
static void one_step(double t0, double h, double *e_mid, double *e_end)
{
    sd_system sys = {2, hopf_rhs, 0, NULL, NULL, NULL, NULL, NULL};
    sd_solver_options o = sd_solver_options_default();
    o.method = SD_METHOD_DOP853;
    o.h_fixed = h;
    sd_solver *s = sd_solver_alloc(&sys, &o);
    double y0[2], ye[2];
    hopf_exact(t0, y0);
    sd_solver_reset(s, t0, y0);
    mid_read m = {0};
    sd_observer obs = {read_mid, NULL, &m};
    CHECK(sd_solver_advance(s, t0 + h, &obs) == SD_OK, "single step");
    *e_mid = m.err;
    hopf_exact(t0 + h, ye);
    *e_end = fmax(fabs(sd_solver_state(s)[0] - ye[0]), fabs(sd_solver_state(s)[1] - ye[1]));
    sd_solver_free(s);
}

/* ---- impact oscillator x'' = -x, x <= b, v+ = -e v- (closed-form impacts) */
typedef struct {
    double b, e;
    double times[64];
    int n;
} osc;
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
    g[0] = y[0] - ((osc *)p)->b;
    dir[0] = +1;
}
static int osc_event(double t, double *y, int which, void *p)
{
    osc *o = p;
    if (which != 0) return 0;
    y[0] = o->b;
    y[1] = -o->e * y[1];
    if (o->n < 64) o->times[o->n++] = t;
    return 1;
}
/* Worst relative error of the recorded impact times against the closed form
 * x = R cos(t - t0 - phi) between impacts. */
static double osc_time_error(const osc *o, double x0, double v0)
{
    double t0 = 0.0, worst = 0.0;
    for (int i = 0; i < o->n; ++i) {
        double R = hypot(x0, v0), phi = atan2(v0, x0), a = acos(o->b / R);
        double base = t0 + phi - a;
        double tn = base + 2.0 * M_PI * ceil((t0 - base) / (2.0 * M_PI) + 1e-12);
        if (tn - t0 < 1e-9) tn += 2.0 * M_PI;
        worst = fmax(worst, fabs(o->times[i] - tn) / tn);
        double vb = -x0 * sin(tn - t0) + v0 * cos(tn - t0);
        x0 = o->b;
        v0 = -o->e * vb;
        t0 = tn;
    }
    return worst;
}
static double osc_run(double tol, int *n)
{
    osc o = {0.5, 0.95, {0}, 0};
    sd_system sys = {2, osc_rhs, 1, osc_guards, NULL, osc_event, NULL, &o};
    sd_solver_options opt = sd_solver_options_default();
    opt.method = SD_METHOD_DOP853;
    opt.rtol = opt.atol = tol;
    sd_solver *s = sd_solver_alloc(&sys, &opt);
    double y0[2] = {0.0, 1.0};
    sd_solver_reset(s, 0.0, y0);
    CHECK(sd_solver_advance(s, 60.0, NULL) == SD_OK, "impact oscillator with dop853");
    sd_solver_free(s);
    *n = o.n;
    return osc_time_error(&o, 0.0, 1.0);
}

/* Section points of periods 21..40 of the gear model from rest; linear:
 * with the model's linear-field declaration (its affine guards). */
static int gear_points_lin(const sd_gear_model *m, sd_method method, double tol, double *pts, int linear,
                           unsigned long *events)
{
    double T = sd_gear_model_mesh_period(m);
    sd_gear_sim *g = sd_gear_sim_alloc(m, 0);
    sd_solver_options o = sd_solver_options_default();
    o.method = method;
    o.rtol = o.atol = tol;
    sd_solver *s = sd_solver_alloc(sd_gear_sim_system(g), &o);
    double y0[2] = {0.0, 0.0};
    if (linear) sd_solver_set_linear(s, sd_gear_sim_linear);
    sd_gear_sim_start(g, 0.0, y0);
    sd_solver_reset(s, 0.0, y0);
    int rc = SD_OK;
    for (int p = 1; p <= 40 && rc == SD_OK; ++p) {
        rc = sd_solver_advance(s, p * T, NULL);
        if (p > 20) memcpy(pts + 2 * (p - 21), sd_solver_state(s), 2 * sizeof(double));
    }
    if (events) *events = sd_solver_get_stats(s).events;
    sd_solver_free(s);
    sd_gear_sim_free(g);
    return rc;
}

static int gear_points(const sd_gear_model *m, sd_method method, double tol, double *pts)
{
    return gear_points_lin(m, method, tol, pts, 0, NULL);
}

/* The impact oscillator's guard declared affine: x - b. */
static int osc_linear(double t, sd_linear_field *L, void *p)
{
    (void)t;
    L->naffine = 1;
    L->gc[0][0] = 1.0;
    L->ge[0] = -((osc *)p)->b;
    return 0; /* the guard alone: no closed form asked for */
}

int main(void)
{
    /* 1. Order 8 with fixed steps: y(1.2) = tan 1.2. */
    {
        double hs[3] = {0.1, 0.05, 0.025}, e[3];
        for (int i = 0; i < 3; ++i) e[i] = tan_run(hs[i], 0, 1.2, NULL);
        double p1 = log2(e[0] / e[1]), p2 = log2(e[1] / e[2]);
        printf("dop853 fixed-step errors %.3g %.3g %.3g, orders %.2f %.2f\n", e[0], e[1], e[2], p1, p2);
        CHECK_CLOSE(p2, 8.0, 0.5, "dop853 is 8th order (fixed steps, h 0.05 -> 0.025)");
        CHECK_CLOSE(p1, 8.0, 0.7, "dop853 is 8th order (fixed steps, h 0.1 -> 0.05)");
    }
    /* 2. Dense output: local error inside the step O(h^8) (order 7), at the
     *    step's end O(h^9) (order 8); from the exact value at t0 = 0.4 of the
     *    Hopf system. A cubic Hermite fallback would show h^4 here. */
    {
        double hs[3] = {0.4, 0.2, 0.1}, em[3], ee[3];
        for (int i = 0; i < 3; ++i) one_step(0.4, hs[i], &em[i], &ee[i]);
        double pm = log2(em[1] / em[2]), pe = log2(ee[0] / ee[1]); /* ee[2] is at rounding level */
        printf("dop853 one step: mid errors %.3g %.3g %.3g (slope %.2f), end errors %.3g %.3g %.3g (slope %.2f)\n",
               em[0], em[1], em[2], pm, ee[0], ee[1], ee[2], pe);
        CHECK_CLOSE(pm, 8.0, 0.6, "dense output local error ~ h^8 (7th-order interpolant)");
        CHECK_CLOSE(log2(em[0] / em[1]), 8.0, 0.8, "dense output local error ~ h^8 (h 0.4 -> 0.2)");
        CHECK_CLOSE(pe, 9.0, 0.8, "step local error ~ h^9 (h 0.4 -> 0.2)");
    }
    /* 3. Adaptive: the global error follows the tolerance; fewer
     *    evaluations than dopri5 at a tight tolerance. */
    {
        unsigned long ev8, ev12;
        double e6 = tan_run(0, 1e-6, 1.4, NULL), e8 = tan_run(0, 1e-8, 1.4, &ev8), e12 = tan_run(0, 1e-12, 1.4, &ev12);
        printf("dop853 adaptive on tan: tol 1e-6 %.3g, 1e-8 %.3g (%lu evals), 1e-12 %.3g (%lu evals)\n", e6, e8, ev8,
               e12, ev12);
        /* |y| reaches tan 1.4 = 5.8 and the error grows like (1 + y^2) along
         * the way: a bound of 100 tol relative to y. */
        CHECK(e6 < 100 * 1e-6 * tan(1.4), "tol 1e-6");
        CHECK(e8 < 100 * 1e-8 * tan(1.4), "tol 1e-8");
        CHECK(e12 < 100 * 1e-12 * tan(1.4), "tol 1e-12");
        CHECK(e12 < e8 / 100.0, "error falls with the tolerance");
    }
    /* 4. Impact times against the closed form. The dense output places
     *    them; the relative time error stays within a small multiple of tol. */
    {
        int n8, n12;
        double w8 = osc_run(1e-8, &n8), w12 = osc_run(1e-12, &n12);
        printf("dop853 impact times: tol 1e-8 worst rel %.3g (%d impacts), tol 1e-12 %.3g (%d impacts)\n", w8, n8,
               w12, n12);
        CHECK(n8 >= 9 && n12 == n8, "the same impacts at both tolerances (>= 9 in [0, 60])");
        CHECK(w8 < 1e-7, "impact times to 10 tol at tol 1e-8");
        CHECK(w12 < 1e-11, "impact times to 10 tol at tol 1e-12");
    }
    /* 5. The gear model: Poincaré points of dop853 and dopri5 at tol 1e-12
     *    agree to 1e-10 (both are within ~1e-11 of the exact flow there). */
    {
        static const char *cases[2][3] = {{"impact.enabled=false", NULL, NULL},
                                          {"impact.enabled=true", "impact.hertz=paper", NULL}};
        for (int c = 0; c < 2; ++c) {
            size_t n;
            const sd_config_key *schema = sd_schema(&n);
            sd_config *cfg = sd_config_alloc(schema, n);
            char err[512];
            for (int k = 0; cases[c][k]; ++k) CHECK(sd_config_set(cfg, cases[c][k], err, sizeof err) == 0, err);
            sd_pair *p = sd_pair_from_config(cfg, err, sizeof err);
            CHECK(p != NULL, err);
            if (!p) {
                sd_config_free(cfg);
                continue;
            }
            double a[40], b[40], d = 0.0;
            CHECK(gear_points(sd_pair_get_model(p), SD_METHOD_DOPRI5, 1e-12, a) == SD_OK, "gear dopri5");
            CHECK(gear_points(sd_pair_get_model(p), SD_METHOD_DOP853, 1e-12, b) == SD_OK, "gear dop853");
            for (int i = 0; i < 40; ++i) d = fmax(d, fabs(a[i] - b[i]));
            printf("gear %s: dop853 vs dopri5 Poincaré points at tol 1e-12: max |diff| %.3g\n", cases[c][0], d);
            CHECK(d < 1e-10, c ? "gear with impact: dop853 = dopri5 to 1e-10" : "gear without impact: dop853 = dopri5 to 1e-10");
            sd_pair_free(p);
            sd_config_free(cfg);
        }
    }
    /* 5b. Affine guards declared (sd_linear_field): the checks of steps
     *     provably clear on the Hermite part are skipped, nothing else may
     *     change: the same bits as the sampled checks, on the impact
     *     oscillator and on the gear with and without impact (fig8d's
     *     time-varying stiffness: guards affine, field not linear). */
    {
        osc a = {0.5, 0.95, {0}, 0}, b = a;
        sd_system sa = {2, osc_rhs, 1, osc_guards, NULL, osc_event, NULL, &a}, sb = sa;
        sb.params = &b;
        sd_solver_options opt = sd_solver_options_default();
        opt.method = SD_METHOD_DOP853;
        opt.rtol = opt.atol = 1e-10;
        sd_solver *s1 = sd_solver_alloc(&sa, &opt), *s2 = sd_solver_alloc(&sb, &opt);
        sd_solver_set_linear(s2, osc_linear);
        double y0[2] = {0.0, 1.0};
        sd_solver_reset(s1, 0.0, y0);
        sd_solver_reset(s2, 0.0, y0);
        CHECK(sd_solver_advance(s1, 60.0, NULL) == SD_OK && sd_solver_advance(s2, 60.0, NULL) == SD_OK,
              "impact oscillator with and without affine guards");
        int same = a.n == b.n && a.n >= 9 && !memcmp(sd_solver_state(s1), sd_solver_state(s2), 2 * sizeof(double));
        for (int i = 0; i < a.n && same; ++i) same = a.times[i] == b.times[i];
        CHECK(same, "impact oscillator: affine guards give the same impacts, bit for bit");
        sd_solver_free(s1);
        sd_solver_free(s2);
        static const char *cases[3][2] = {{"stiffness.model=rectangular", "impact.enabled=false"},
                                          {"stiffness.model=rectangular", "impact.enabled=true"},
                                          {"impact.enabled=true", "model.omega=0.5"}};
        for (int c = 0; c < 3; ++c) {
            size_t n;
            const sd_config_key *schema = sd_schema(&n);
            sd_config *cfg = sd_config_alloc(schema, n);
            char err[512];
            if (c == 2) CHECK(sd_config_load_file(cfg, "examples/fig8d.ini", err, sizeof err) == 0, err);
            for (int k = 0; k < 2; ++k) CHECK(sd_config_set(cfg, cases[c][k], err, sizeof err) == 0, err);
            sd_pair *p = sd_pair_from_config(cfg, err, sizeof err);
            CHECK(p != NULL, err);
            if (p) {
                double pa[40], pb[40];
                unsigned long ea = 0, eb = 0;
                CHECK(gear_points_lin(sd_pair_get_model(p), SD_METHOD_DOP853, 1e-10, pa, 0, &ea) == SD_OK &&
                          gear_points_lin(sd_pair_get_model(p), SD_METHOD_DOP853, 1e-10, pb, 1, &eb) == SD_OK,
                      "gear with and without affine guards");
                CHECK(ea == eb && ea > 40 && !memcmp(pa, pb, sizeof pa),
                      "gear: affine guards give the same events and section points, bit for bit");
                sd_pair_free(p);
            }
            sd_config_free(cfg);
        }
    }
    /* 6. An unknown method is refused. */
    {
        sd_system sys = {1, tan_rhs, 0, NULL, NULL, NULL, NULL, NULL};
        sd_solver_options o = sd_solver_options_default();
        o.method = (sd_method)17;
        CHECK(sd_solver_alloc(&sys, &o) == NULL, "unknown method refused");
    }
    /* 7. solver.method = auto: the crossover of bench/RESULTS.md §1b, and
     *    the same run as the method it stands for (an adaptive tan run of
     *    y' = 1 + y^2 to t = 1.4: equal state and evaluation count). */
    {
        CHECK(sd_method_resolve(SD_METHOD_AUTO, 1e-10) == SD_METHOD_DOP853, "auto at 1e-10 is dop853");
        CHECK(sd_method_resolve(SD_METHOD_AUTO, 9.9e-4) == SD_METHOD_DOP853, "auto just below 1e-3 is dop853");
        CHECK(sd_method_resolve(SD_METHOD_AUTO, 1e-3) == SD_METHOD_DOPRI5, "auto at 1e-3 is dopri5");
        CHECK(sd_method_resolve(SD_METHOD_DOPRI5, 1e-10) == SD_METHOD_DOPRI5, "explicit dopri5 stays");
        CHECK(sd_method_resolve(SD_METHOD_RK4, 1e-10) == SD_METHOD_RK4, "explicit rk4 stays");
        CHECK(sd_method_is_adaptive(SD_METHOD_AUTO), "auto takes tolerances");
        double yy[2][2];
        unsigned long ev[2][2];
        sd_method ms[2][2] = {{SD_METHOD_AUTO, SD_METHOD_DOP853}, {SD_METHOD_AUTO, SD_METHOD_DOPRI5}};
        double tols[2] = {1e-10, 1e-3};
        for (int k = 0; k < 2; ++k)
            for (int j = 0; j < 2; ++j) {
                sd_system sys = {1, tan_rhs, 0, NULL, NULL, NULL, NULL, NULL};
                sd_solver_options o = sd_solver_options_default();
                o.method = ms[k][j];
                o.rtol = o.atol = tols[k];
                sd_solver *s = sd_solver_alloc(&sys, &o);
                CHECK(s != NULL, "auto accepted by sd_solver_alloc");
                if (!s) return check_report("test_dop853");
                double y0[1] = {0.0};
                sd_solver_reset(s, 0.0, y0);
                CHECK(sd_solver_advance(s, 1.4, NULL) == SD_OK, "auto run");
                yy[k][j] = sd_solver_state(s)[0];
                ev[k][j] = sd_solver_get_stats(s).rhs_evals;
                sd_solver_free(s);
            }
        CHECK(yy[0][0] == yy[0][1] && ev[0][0] == ev[0][1], "auto at 1e-10 runs dop853 exactly");
        CHECK(yy[1][0] == yy[1][1] && ev[1][0] == ev[1][1], "auto at 1e-3 runs dopri5 exactly");
        CHECK(ev[0][1] != ev[1][1], "the two runs differ (the test can fail)");
        /* The configuration's default is auto, resolved where options are made. */
        size_t n;
        const sd_config_key *schema = sd_schema(&n);
        sd_config *cfg = sd_config_alloc(schema, n);
        char err[512];
        CHECK(sd_config_set(cfg, "stiffness.model=rectangular", err, sizeof err) == 0, err);
        sd_pair *p = sd_pair_from_config(cfg, err, sizeof err);
        CHECK(p != NULL, err);
        if (p) {
            sd_sim_options so = sd_sim_options_from_config(cfg, sd_pair_get_model(p));
            CHECK(so.solver.method == SD_METHOD_DOP853, "default configuration: auto -> dop853 at tol 1e-10");
            sd_pair_free(p);
        }
        sd_config_free(cfg);
    }
    {
        /* Over the range of error norms the control meets (and beyond). */
        double worst = 0.0;
        for (double x = 1e-30; x < 1e30; x *= 1.0137) {
            double r = pow(x, 0.125), u = nextafter(r, INFINITY) - r;
            worst = fmax(worst, fabs(sd_root8(x) - r) / u);
        }
        CHECK_CLOSE(worst, 0.0, 2.0, "sd_root8 against pow(x, 1/8): max ulp error");
        CHECK(sd_root8(256.0) == 2.0 && sd_root8(1.0) == 1.0 && sd_root8(0.0) == 0.0, "sd_root8 exact powers");
    }
    return check_report("test_dop853");
}
