/* test_linprop.c — the solver's closed-form propagator (exact_linear)
 * against separately written closed forms: a forced underdamped and an
 * overdamped oscillator x'' + c x' + k x = F0 + a sin(w t) (complex and real
 * eigenvalues, transient plus steady-state response), free flight
 * x'' = F0 + a sin(w t) (the nilpotent case), the time of a crossing in free
 * flight, the gear model (rectangular stiffness, no impact) against
 * dop853 at tight tolerance, and the derivative bounds of the bounded
 * crossing search against sampled maxima. */
#include "check.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/solver.h"
#include "../src/solver/stepper.h"
#include "../src/util/sine.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    double c, k, F0, a, w, wall;
    double t_hit;
    int hits;
    int affine; /* declare the guard affine (the solver's bounded search) */
    int flip;   /* the guard as wall - x, armed the other way (dir -1) */
} forced;

static int f_rhs(double t, const double *y, double *f, void *p)
{
    const forced *o = p;
    f[0] = y[1];
    f[1] = o->F0 + o->a * sin(o->w * t) - o->c * y[1] - o->k * y[0];
    return 0;
}
static int f_linear(double t, sd_linear_field *L, void *p)
{
    const forced *o = p;
    (void)t;
    sd_linear_field l = {.A = {0.0, 1.0, -o->k, -o->c}, .b = {0.0, o->F0}, .d = {0.0, o->a}, .omega = o->w, .phase = 0.0};
    if (o->affine) {
        l.naffine = 1;
        l.gc[0][0] = o->flip ? -1.0 : 1.0;
        l.ge[0] = o->flip ? o->wall : -o->wall;
    }
    *L = l;
    return 1;
}
static void f_guards(double t, const double *y, double *g, int *dir, void *p)
{
    (void)t;
    const forced *o = p;
    g[0] = o->flip ? o->wall - y[0] : y[0] - o->wall;
    dir[0] = o->flip ? -1 : +1;
}
static int f_event(double t, double *y, int which, void *p)
{
    forced *o = p;
    (void)y;
    (void)which;
    if (!o->hits++) o->t_hit = t;
    o->wall = INFINITY; /* one crossing only */
    return 1;
}

/* Closed form, written independently of the solver: x = xp + transient,
 * xp = F0/k + Re(a/(k - w^2 + i c w) (-i) e^{i w t}) for k > 0; transient
 * from the characteristic roots r1, r2 (complex or real) fitted to x(0),
 * x'(0). For k = c = 0: x = x0 + v0 t + F0 t^2/2 + a (t/w - sin(w t)/w^2). */
static void f_exact(const forced *o, double x0, double v0, double t, double *x, double *v)
{
    if (o->k == 0.0 && o->c == 0.0) {
        *x = x0 + v0 * t + 0.5 * o->F0 * t * t + o->a * (t / o->w - sin(o->w * t) / (o->w * o->w));
        *v = v0 + o->F0 * t + o->a * (1.0 - cos(o->w * t)) / o->w;
        return;
    }
    double complex H = o->a / (o->k - o->w * o->w + I * o->c * o->w);
    /* a sin(wt) = Re(-i a e^{iwt}) */
    double complex P = -I * H;
    double xp0 = o->F0 / o->k + creal(P), vp0 = creal(P * I * o->w);
    double xpt = o->F0 / o->k + creal(P * cexp(I * o->w * t)), vpt = creal(P * I * o->w * cexp(I * o->w * t));
    double complex disc = csqrt((double complex)(o->c * o->c - 4.0 * o->k));
    double complex r1 = (-o->c + disc) / 2.0, r2 = (-o->c - disc) / 2.0;
    /* A + B = x0 - xp0, r1 A + r2 B = v0 - vp0 */
    double complex B = ((x0 - xp0) * r1 - (v0 - vp0)) / (r1 - r2), A = (x0 - xp0) - B;
    *x = xpt + creal(A * cexp(r1 * t) + B * cexp(r2 * t));
    *v = vpt + creal(A * r1 * cexp(r1 * t) + B * r2 * cexp(r2 * t));
}

/* x'' + c x' + k x = F0 + a sin(w t + phi) with the guard x0 - x armed
 * downwards from x = x0 (a reset onto the surface), leaving it to the
 * clear side: an independent review's reproducer of a spurious event at the
 * closed form's rounding noise just after the start. */
typedef struct {
    double c, k, F0, a, w, phi, x0, t_hit;
    int hits;
} phased;
static int p_rhs(double t, const double *y, double *f, void *pp)
{
    const phased *p = pp;
    f[0] = y[1];
    f[1] = p->F0 + p->a * sin(p->w * t + p->phi) - p->c * y[1] - p->k * y[0];
    return 0;
}
static int p_linear(double t, sd_linear_field *L, void *pp)
{
    const phased *p = pp;
    (void)t;
    sd_linear_field l = {.A = {0.0, 1.0, -p->k, -p->c}, .b = {0.0, p->F0}, .d = {0.0, p->a}, .omega = p->w,
                         .phase = p->phi, .naffine = 1};
    l.gc[0][0] = -1.0;
    l.ge[0] = p->x0;
    *L = l;
    return 1;
}
static void p_guards(double t, const double *y, double *g, int *dir, void *pp)
{
    (void)t;
    g[0] = ((const phased *)pp)->x0 - y[0];
    dir[0] = -1;
}
static int p_event(double t, double *y, int which, void *pp)
{
    phased *p = pp;
    (void)y, (void)which;
    if (!p->hits++) p->t_hit = t;
    return 1;
}
static int stop_at_event(void *ctx, double t, int which, int kind, const double *yb, const double *ya)
{
    (void)ctx, (void)t, (void)which, (void)kind, (void)yb, (void)ya;
    return 1;
}
static double phased_first(int exact)
{
    phased p = {3.6182318872757704, 0.96421358440215688, 0.17735125447558642, 1.0289734907774521,
                2.6843331312623731, 0.11405962929518713, 0.049241566067182219, NAN, 0};
    double t0 = 83.908499705189271, y0[2] = {0.049241566067182219, -0.046126402489247487};
    sd_system sys = {2, p_rhs, 1, p_guards, NULL, p_event, NULL, &p};
    sd_solver_options o = sd_solver_options_default();
    o.exact_linear = exact;
    if (!exact) {
        o.method = SD_METHOD_DOP853;
        o.rtol = o.atol = 1e-13;
    }
    sd_solver *s = sd_solver_alloc(&sys, &o);
    sd_solver_set_linear(s, p_linear);
    sd_solver_reset(s, t0, y0);
    sd_observer stop = {NULL, stop_at_event, NULL}; /* the guard stays armed: stop at its first event */
    CHECK(sd_solver_advance(s, t0 + 233.16181283591106, &stop) == SD_OK, "reset start: the run completes");
    sd_solver_free(s);
    return p.t_hit - t0;
}

static double run(forced o, double t_end, int exact, unsigned long *evals, double *t_hit)
{
    sd_system sys = {2, f_rhs, 1, f_guards, NULL, f_event, NULL, &o};
    sd_solver_options opt = sd_solver_options_default();
    opt.method = SD_METHOD_DOP853;
    opt.exact_linear = exact;
    sd_solver *s = sd_solver_alloc(&sys, &opt);
    sd_solver_set_linear(s, f_linear);
    double y0[2] = {0.3, -0.2};
    sd_solver_reset(s, 0.0, y0);
    CHECK(sd_solver_advance(s, t_end, NULL) == SD_OK, "forced oscillator runs");
    double x, v;
    f_exact(&o, 0.3, -0.2, t_end, &x, &v);
    double e = fmax(fabs(sd_solver_state(s)[0] - x), fabs(sd_solver_state(s)[1] - v));
    if (evals) *evals = sd_solver_get_stats(s).rhs_evals;
    if (t_hit) *t_hit = o.t_hit;
    sd_solver_free(s);
    return e;
}

/* Observer comparing sd_solver_dense_grid with sd_solver_dense and with
 * the independent closed form f_exact over each accepted step. */
typedef struct {
    const forced *o;
    double worst_dense, worst_exact; /* relative to 1 + |x| + |v| */
    long points;
} grid_check;

static int grid_step(void *ctx, const sd_solver *s, double t0, double t1)
{
    grid_check *g = ctx;
    enum { N = 40 };
    double dt = (t1 - t0) / N, y[2 * N];
    sd_solver_dense_grid(s, t0, dt, 1, N - 1, y); /* t0 + dt .. t1 - dt */
    for (int k = 0; k < N - 1; ++k) {
        double t = t0 + (k + 1) * dt, yd[2], x, v;
        sd_solver_dense(s, t, yd);
        f_exact(g->o, 0.3, -0.2, t, &x, &v);
        double e = fmax(fabs(y[2 * k] - yd[0]), fabs(y[2 * k + 1] - yd[1]));
        double scale = 1.0 + fabs(x) + fabs(v);
        g->worst_dense = fmax(g->worst_dense, e / scale);
        g->worst_exact = fmax(g->worst_exact, fmax(fabs(y[2 * k] - x), fabs(y[2 * k + 1] - v)) / scale);
        g->points++;
    }
    return 0;
}

/* Five stiffness zones in turn, switched by time events every 0.7: more
 * fields than the closed form's set-up cache holds (4), so its hits and its
 * replacements both run; the reference is dop853 at tol 1e-13. */
static const double zone_k[5] = {1.7, 0.9, 2.4, 1.2, 3.1};
static int zone_of(double t) { return (int)floor(t / 0.7 + 1e-9) % 5; }
static int z_rhs(double t, const double *y, double *f, void *p)
{
    (void)p;
    f[0] = y[1];
    f[1] = 0.14 + 0.3 * sin(1.2 * t) - 0.2 * y[1] - zone_k[zone_of(t)] * y[0];
    return 0;
}
static int z_linear(double t, sd_linear_field *L, void *p)
{
    (void)p;
    *L = (sd_linear_field){.A = {0.0, 1.0, -zone_k[zone_of(t)], -0.2}, .b = {0.0, 0.14}, .d = {0.0, 0.3}, .omega = 1.2};
    return 1;
}
static double z_next(double t, void *p)
{
    (void)p;
    return 0.7 * (floor(t / 0.7 + 1e-9) + 1.0);
}
static int z_event(double t, double *y, int which, void *p)
{
    (void)t, (void)y, (void)which, (void)p;
    return 0;
}
static void zones_run(int exact, double tol, double *y)
{
    sd_system sys = {2, z_rhs, 0, NULL, z_next, z_event, NULL, NULL};
    sd_solver_options opt = sd_solver_options_default();
    opt.method = SD_METHOD_DOP853;
    opt.rtol = opt.atol = tol;
    opt.exact_linear = exact;
    sd_solver *s = sd_solver_alloc(&sys, &opt);
    sd_solver_set_linear(s, z_linear);
    double y0[2] = {0.3, -0.2};
    sd_solver_reset(s, 0.0, y0);
    CHECK(sd_solver_advance(s, 70.0, NULL) == SD_OK, "five zones run");
    CHECK(!exact || sd_solver_get_stats(s).rhs_evals == 0, "five zones: closed form throughout");
    memcpy(y, sd_solver_state(s), 2 * sizeof *y);
    sd_solver_free(s);
}

/* The forcing noted at a step's end (sd_linprop_cache_forcing) starts the
 * next set-up at that time as sd_linprop_init would, bit for bit; a field
 * with another omega or phase, or a start at another time, computes its
 * own. A deliberately wrong note shows which starts read it. */
static void test_cache_forcing(void)
{
    sd_linear_field F;
    memset(&F, 0, sizeof F);
    F.A[1] = 1.0, F.A[2] = -1.7, F.A[3] = -0.2, F.b[1] = 0.14, F.d[1] = 0.3, F.omega = 1.2, F.phase = 0.4;
    sd_linear_field Fw = F, Fp = F;
    Fw.omega = 1.3;
    Fp.phase = 0.5;
    double y0[2] = {0.3, -0.2}, t = 2.7, y[2], cs;
    sd_linprop_cache *C = malloc(sizeof *C);
    if (!C) return;
    sd_linprop_cache_clear(C);
    const sd_linprop *P = sd_linprop_init_cached(C, &F, 1.0, y0);
    CHECK(P && sd_linprop_init_cached(C, &Fw, 1.0, y0) && sd_linprop_init_cached(C, &Fp, 1.0, y0), "three set-ups");
    P = sd_linprop_init_cached(C, &F, 1.0, y0);
    double sn = sd_linprop_eval(P, t, y, &cs);
    sd_linprop_cache_forcing(C, P, t, sn, cs);
    sd_linprop fresh;
    CHECK(sd_linprop_init(&fresh, &F, t, y0), "fresh set-up");
    P = sd_linprop_init_cached(C, &F, t, y0);
    CHECK(P->sn0 == fresh.sn0 && P->cs0 == fresh.cs0 && P->z0[0] == fresh.z0[0] && P->z0[1] == fresh.z0[1],
          "a start at the noted time: the fresh set-up's sine, cosine and z0, bit for bit");
    sd_linprop_cache_forcing(C, P, t, 0.125, 0.5);
    CHECK(sd_linprop_init_cached(C, &F, t, y0)->sn0 == 0.125, "the same field at the noted time reads the note");
    CHECK(sd_linprop_init_cached(C, &F, nextafter(t, 3.0), y0)->sn0 == sd_sin(F.omega * nextafter(t, 3.0) + F.phase),
          "a start an ulp later computes its own");
    sd_linprop_cache_forcing(C, P, t, 0.125, 0.5);
    CHECK(sd_linprop_init_cached(C, &Fw, t, y0)->sn0 == sd_sin(Fw.omega * t + Fw.phase), "another omega computes its own");
    CHECK(sd_linprop_init_cached(C, &Fp, t, y0)->sn0 == sd_sin(Fp.omega * t + Fp.phase), "another phase computes its own");
    free(C);
}

int main(void)
{
    test_cache_forcing();
    /* 0. A field cycling through more zones than the set-up cache holds,
     *    against the zones' closed forms composed here (complex roots). */
    {
        double ye[2], yi[2], x = 0.3, v = -0.2;
        zones_run(1, 1e-13, ye);
        zones_run(0, 1e-13, yi);
        for (int n = 0; n < 100; ++n) {
            double t0 = 0.7 * n, t1 = 0.7 * (n + 1), k = zone_k[n % 5], c = 0.2, w = 1.2;
            double complex P = -I * 0.3 / (k - w * w + I * c * w), e0 = cexp(I * w * t0), e1 = cexp(I * w * t1);
            double xp0 = 0.14 / k + creal(P * e0), vp0 = creal(P * I * w * e0);
            double complex disc = csqrt((double complex)(c * c - 4.0 * k)), r1 = (-c + disc) / 2.0, r2 = (-c - disc) / 2.0;
            double complex B = ((x - xp0) * r1 - (v - vp0)) / (r1 - r2), A = (x - xp0) - B;
            double complex q1 = cexp(r1 * (t1 - t0)), q2 = cexp(r2 * (t1 - t0));
            x = 0.14 / k + creal(P * e1) + creal(A * q1 + B * q2);
            v = creal(P * I * w * e1) + creal(A * r1 * q1 + B * r2 * q2);
        }
        double e = fmax(fabs(ye[0] - x), fabs(ye[1] - v)), ei = fmax(fabs(yi[0] - x), fabs(yi[1] - v));
        printf("five zones at t = 70: closed form %.3g, dop853 tol 1e-13 %.3g from the composed exact solution\n", e, ei);
        CHECK(e < 1e-12, "five zones: closed form = the zones' composed solution to 1e-12");
        CHECK(ei < 1e-9, "five zones: dop853 agrees to 1e-9");
    }
    /* 1. Underdamped, overdamped, free flight: closed form to 1e-12 (relative
     *    to the size of the solution), with no rhs evaluation at all. */
    {
        forced cases[3] = {{0.2, 1.7, 0.14, 0.3, 1.2, INFINITY, 0, 0, 0, 0},
                           {3.0, 1.0, -0.5, 0.8, 0.7, INFINITY, 0, 0, 0, 0},
                           {0.0, 0.0, 0.1, 0.2, 1.3, INFINITY, 0, 0, 0, 0}};
        const char *names[3] = {"underdamped", "overdamped", "free flight"};
        for (int i = 0; i < 3; ++i) {
            unsigned long ev;
            double e = run(cases[i], 37.0, 1, &ev, NULL);
            double x, v;
            f_exact(&cases[i], 0.3, -0.2, 37.0, &x, &v);
            double scale = fmax(1.0, fmax(fabs(x), fabs(v)));
            printf("exact propagator, %s: error %.3g (scale %.3g), %lu rhs evaluations\n", names[i], e, scale, ev);
            CHECK(e < 1e-12 * scale, names[i]);
            CHECK(ev == 0, "no rhs evaluations with the closed form");
            /* The integrator agrees with the same closed form: the test's
             * formula is not tuned to the propagator. */
            double ei = run(cases[i], 37.0, 0, NULL, NULL);
            CHECK(ei < 1e-8 * scale, "dop853 agrees with the closed form");
        }
    }
    /* 2. Event time on the closed form: free flight x'' = F0 from rest at
     *    x0 = 0.3 reaches x = 2.3 at t = sqrt(2 * 2 / F0) = 2 sqrt 10; with
     *    the sampled search and with the bounded search (affine guard). */
    for (int aff = 0; aff < 2; ++aff) {
        forced o = {0.0, 0.0, 0.1, 0.0, 1.0, 2.3, 0, 0, aff, 0};
        sd_system sys = {2, f_rhs, 1, f_guards, NULL, f_event, NULL, &o};
        sd_solver_options opt = sd_solver_options_default();
        opt.exact_linear = 1;
        sd_solver *s = sd_solver_alloc(&sys, &opt);
        sd_solver_set_linear(s, f_linear);
        double y0[2] = {0.3, 0.0};
        sd_solver_reset(s, 0.0, y0);
        CHECK(sd_solver_advance(s, 10.0, NULL) == SD_OK, "free flight to the wall");
        CHECK(o.hits == 1, "one crossing");
        CHECK_CLOSE(o.t_hit, 2.0 * sqrt(10.0), 1e-13, "crossing time on the closed form");
        sd_solver_free(s);
    }
    /* 2b. A brief excursion through the surface in one long span: x'' = -1
     *     from x = 0, v = 1 rises to 0.5 at t = 1; a wall at 0.5 - 1e-7 is
     *     crossed at t = 1 - sqrt(2e-7) and recrossed 9e-4 later. The
     *     bounded search (one span of length 40, no time events) finds it;
     *     then an undamped oscillator x = sin t that enters x > 1 - 1e-9
     *     for 9e-5 around t = pi/2. */
    {
        forced o = {0.0, 0.0, -1.0, 0.0, 1.0, 0.5 - 1e-7, 0, 0, 1, 0};
        sd_system sys = {2, f_rhs, 1, f_guards, NULL, f_event, NULL, &o};
        sd_solver_options opt = sd_solver_options_default();
        opt.exact_linear = 1;
        sd_solver *s = sd_solver_alloc(&sys, &opt);
        sd_solver_set_linear(s, f_linear);
        double y0[2] = {0.0, 1.0};
        sd_solver_reset(s, 0.0, y0);
        CHECK(sd_solver_advance(s, 40.0, NULL) == SD_OK, "free flight through the wall and back");
        CHECK(o.hits == 1, "the brief excursion is found");
        CHECK_CLOSE(o.t_hit, 1.0 - sqrt(2e-7), 1e-12, "its first crossing time");
        sd_solver_free(s);
        /* x'' = -x from x = 0, v = 1: x = sin t (the forcing frequency 3 is
         * only there to keep the particular solution away from resonance). */
        forced u = {0.0, 1.0, 0.0, 0.0, 3.0, 1.0 - 1e-9, 0, 0, 1, 0};
        sys.params = &u;
        s = sd_solver_alloc(&sys, &opt);
        sd_solver_set_linear(s, f_linear);
        double u0[2] = {0.0, 1.0};
        sd_solver_reset(s, 0.0, u0);
        CHECK(sd_solver_advance(s, 40.0, NULL) == SD_OK, "undamped oscillator");
        CHECK(u.hits == 1, "the grazing crossing is found");
        CHECK_CLOSE(u.t_hit, asin(1.0 - 1e-9), 1e-9, "its time");
        sd_solver_free(s);
        /* x = sin t against a wall at 0.5 over one span to t = 7: below it
         * at t = 0 and above at t = 7, with three crossings between (pi/6 up, 5 pi/6 down, 13 pi/6 up): the first
         * upward one, pi/6, is the event, not whichever root the bracket
         * over the whole span converges to. */
        forced w = {0.0, 1.0, 0.0, 0.0, 3.0, 0.5, 0, 0, 1, 0};
        sys.params = &w;
        s = sd_solver_alloc(&sys, &opt);
        sd_solver_set_linear(s, f_linear);
        sd_solver_reset(s, 0.0, u0);
        CHECK(sd_solver_advance(s, 7.0, NULL) == SD_OK, "oscillator against a wall it crosses three times");
        CHECK(w.hits == 1, "one event (the wall is removed at the first)");
        CHECK_CLOSE(w.t_hit, M_PI / 6.0, 1e-12, "the first crossing, pi/6, not a later root of the span");
        sd_solver_free(s);
    }
    /* 2d. From a guard reset onto its surface over a long span (233): the
     *     first event is the real crossing (dop853 at 1e-13), not a root at
     *     the closed form's rounding noise one ulp after the start, which
     *     the search located first and took as a crossing within the
     *     resolution of the start. */
    {
        double te = phased_first(1), td = phased_first(0);
        printf("reset start: first crossing %.15g after the start, dop853 %.15g\n", te, td);
        CHECK_CLOSE(te, td, 1e-9, "reset start: the first crossing, not the start's rounding noise");
    }
    /* 2c. The bounded search against an independent scan, 400 random
     *     oscillators (under-, over- and undamped, free flight; the guard
     *     x - wall armed upwards or wall - x armed downwards) over one
     *     span of 12 with a wall just below (a brief excursion, 1e-3 ..
     *     1e-9 deep) or just above the maximum of x over the span or over
     *     a random part of it (then x may stay past the wall later): the
     *     first crossing of a 2e5-point scan of f_exact, refined by
     *     bisection, is the event's time to 1e-8; no crossing where the
     *     scan and the maximum say there is none. */
    {
        unsigned long long seed = 88172645463325252ULL;
        int cases = 0, found = 0, missed = 0, spurious = 0, late = 0;
        double worst = 0.0;
        for (int trial = 0; trial < 400; ++trial) {
            double u[7];
            for (int j = 0; j < 7; ++j) {
                seed ^= seed << 13, seed ^= seed >> 7, seed ^= seed << 17; /* xorshift64 */
                u[j] = (double)(seed >> 11) / 9007199254740992.0;
            }
            int kind = trial % 4; /* underdamped, overdamped (c^2 > 4k), undamped, free flight */
            forced o = {kind == 0 ? 0.05 + 0.5 * u[0] : kind == 1 ? 3.0 + u[0] : 0.0,
                        kind == 3 ? 0.0 : 0.5 + 1.5 * u[1], -0.3 + 0.6 * u[2], 0.2 + 0.8 * u[3],
                        0.4 + 2.0 * u[4], 0.0, 0, 0, 1, (trial / 4) % 2};
            enum { N = 200000 };
            const double T = 12.0;
            /* The maximum over [0, t_cut]: with t_cut < T the span may end
             * past the wall after a brief excursion through it (a bracket
             * over the span holding three roots). */
            double xmax = -INFINITY, tmax = 0.0, t_cut = trial % 2 ? T : T * (0.3 + 0.7 * u[6]);
            for (int j = 0; j <= N && T * j / N <= t_cut; ++j) {
                double t = T * j / N, x, v;
                f_exact(&o, 0.3, -0.2, t, &x, &v);
                if (x > xmax) xmax = x, tmax = t;
            }
            if (!(xmax > 0.35) || tmax >= t_cut) continue; /* the start must be clear of the wall */
            double depth[4] = {1e-3, 1e-6, 1e-9, -1e-6}; /* -: the wall above the maximum */
            o.wall = xmax - depth[(int)(u[5] * 4.0)];
            double t_ref = NAN, g_prev = 0.3 - o.wall;
            for (int j = 1; j <= N && isnan(t_ref); ++j) {
                double t = T * j / N, x, v;
                f_exact(&o, 0.3, -0.2, t, &x, &v);
                if (x - o.wall >= 0.0 && g_prev < 0.0) {
                    double lo = T * (j - 1) / N, hi = t;
                    for (int it = 0; it < 80; ++it) {
                        double m = 0.5 * (lo + hi);
                        f_exact(&o, 0.3, -0.2, m, &x, &v);
                        if (x - o.wall >= 0.0) hi = m;
                        else lo = m;
                    }
                    t_ref = hi;
                }
                g_prev = x - o.wall;
            }
            sd_system sys = {2, f_rhs, 1, f_guards, NULL, f_event, NULL, &o};
            sd_solver_options opt = sd_solver_options_default();
            opt.exact_linear = 1;
            sd_solver *s = sd_solver_alloc(&sys, &opt);
            sd_solver_set_linear(s, f_linear);
            double y0[2] = {0.3, -0.2}, wall = o.wall; /* f_event removes the wall */
            sd_solver_reset(s, 0.0, y0);
            CHECK(sd_solver_advance(s, T, NULL) == SD_OK, "random oscillator against a wall");
            sd_solver_free(s);
            ++cases;
            if (!isnan(t_ref)) {
                ++found;
                if (o.hits != 1) ++missed;
                else if (o.t_hit > t_ref + 1e-8) ++late;
                else worst = fmax(worst, fabs(o.t_hit - t_ref));
            } else if (o.hits) {
                /* Only a real crossing the scan stepped over would be fine. */
                double x, v;
                f_exact(&o, 0.3, -0.2, o.t_hit, &x, &v);
                if (!(x - wall >= -1e-12)) ++spurious;
            }
        }
        printf("bounded search, random walls: %d cases, %d with a crossing; missed %d, late %d, spurious %d; "
               "worst time error %.2g\n", cases, found, missed, late, spurious, worst);
        CHECK(cases >= 200 && found >= 100, "the random cases cover crossings");
        CHECK(missed == 0, "no crossing missed");
        CHECK(late == 0, "no later root taken for the first");
        CHECK(spurious == 0, "no crossing reported where there is none");
        CHECK(worst < 1e-8, "crossing times to 1e-8 of the scan's");
    }
    /* 3. Gear model, rectangular stiffness: Poincaré points of the closed
     *    form and of dop853 at tol 1e-12 agree, without impact (to 1e-10,
     *    no evaluation at all) and with compliant boundary impacts, whose
     *    Hertz phases the closed form must leave to the integrator (to
     *    1e-8: the seventh session found it had run them as linear mesh
     *    contact, 6.4 apart from the fourth period on at this point). */
    for (int c = 0; c < 2; ++c) {
        size_t n;
        const sd_config_key *schema = sd_schema(&n);
        sd_config *cfg = sd_config_alloc(schema, n);
        char err[512];
        const char *sets[2][8] = {{"stiffness.model=rectangular", "stiffness.ratio=1.6", "friction.model=none",
                                   "impact.enabled=false", "model.omega=1.2", "model.load=0.14", NULL},
                                  {"stiffness.model=rectangular", "stiffness.ratio=1.6", "impact.enabled=true",
                                   "impact.boundary=compliant", "model.omega=1.0", NULL}};
        const char *name = c ? "compliant impacts" : "no impact";
        for (int k = 0; sets[c][k]; ++k) CHECK(sd_config_set(cfg, sets[c][k], err, sizeof err) == 0, err);
        sd_pair *p = sd_pair_from_config(cfg, err, sizeof err);
        CHECK(p != NULL, err);
        if (p) {
            const sd_gear_model *m = sd_pair_get_model(p);
            double T = sd_gear_model_mesh_period(m), pts[2][80];
            unsigned long exact_steps = 0, evals[2] = {0, 0};
            for (int ex = 0; ex < 2; ++ex) {
                sd_gear_sim *g = sd_gear_sim_alloc(m, 0);
                sd_solver_options o = sd_solver_options_default();
                o.method = SD_METHOD_DOP853;
                o.rtol = o.atol = 1e-12;
                o.exact_linear = ex;
                sd_solver *s = sd_solver_alloc(sd_gear_sim_system(g), &o);
                sd_solver_set_linear(s, sd_gear_sim_linear);
                double y0[2] = {0.0, 0.0};
                sd_gear_sim_start(g, 0.0, y0);
                sd_solver_reset(s, 0.0, y0);
                for (int q = 1; q <= 40; ++q) {
                    CHECK(sd_solver_advance(s, q * T, NULL) == SD_OK, "gear run");
                    memcpy(pts[ex] + 2 * (q - 1), sd_solver_state(s), 2 * sizeof(double));
                }
                if (ex) exact_steps = sd_solver_get_stats(s).exact_steps;
                evals[ex] = sd_solver_get_stats(s).rhs_evals;
                sd_solver_free(s);
                sd_gear_sim_free(g);
            }
            double d = 0.0;
            for (int i = 0; i < 80; ++i) d = fmax(d, fabs(pts[0][i] - pts[1][i]));
            printf("gear, rectangular, %s: closed form vs dop853 1e-12: max |diff| %.3g (%lu exact steps, %lu and "
                   "%lu evaluations)\n", name, d, exact_steps, evals[1], evals[0]);
            CHECK(d < (c ? 1e-8 : 1e-10), "gear Poincaré points: closed form = dop853");
            CHECK(exact_steps > 40, "the gear run used the closed form");
            CHECK(evals[0] > 1000 && (c ? evals[1] > 0 && evals[1] < evals[0] : evals[1] == 0),
                  "rhs evaluations only without the closed form or in the Hertz phases");
            sd_pair_free(p);
        }
        sd_config_free(cfg);
    }
    /* 3b. sd_solver_dense_grid: on the closed form (its recurrence over
     *     39 points a step) within 1e-13 of sd_solver_dense and of f_exact;
     *     on dop853 steps the same values as sd_solver_dense. Underdamped,
     *     overdamped and free flight, as in 1. */
    {
        forced cases[3] = {{0.2, 1.7, 0.14, 0.3, 1.2, INFINITY, 0, 0, 0, 0},
                           {3.0, 1.0, -0.5, 0.8, 0.7, INFINITY, 0, 0, 0, 0},
                           {0.0, 0.0, 0.1, 0.2, 1.3, INFINITY, 0, 0, 0, 0}};
        for (int i = 0; i < 3; ++i)
            for (int exact = 1; exact >= 0; --exact) {
                grid_check g = {&cases[i], 0.0, 0.0, 0};
                sd_system sys = {2, f_rhs, 1, f_guards, NULL, f_event, NULL, &cases[i]};
                sd_solver_options opt = sd_solver_options_default();
                opt.method = SD_METHOD_DOP853;
                opt.rtol = opt.atol = 1e-12;
                opt.exact_linear = exact;
                opt.h_max = 0.5; /* several steps */
                sd_solver *s = sd_solver_alloc(&sys, &opt);
                sd_solver_set_linear(s, f_linear);
                double y0[2] = {0.3, -0.2};
                sd_solver_reset(s, 0.0, y0);
                sd_observer obs = {grid_step, NULL, &g};
                CHECK(sd_solver_advance(s, 12.0, &obs) == SD_OK, "grid run");
                printf("dense grid, case %d, %s: %ld points, vs sd_solver_dense %.3g (relative), vs the exact "
                       "solution %.3g\n", i, exact ? "closed form" : "dop853", g.points,
                       g.worst_dense, g.worst_exact);
                CHECK(g.points > 100, "the grid was read");
                if (exact) {
                    CHECK(g.worst_dense < 1e-13, "closed-form grid = sd_solver_dense to 1e-13");
                    CHECK(g.worst_exact < 1e-13, "closed-form grid = the exact solution to 1e-13");
                } else {
                    CHECK(g.worst_dense == 0.0, "integrated steps: the grid is sd_solver_dense");
                    CHECK(g.worst_exact < 1e-8, "dop853's dense output near the exact solution");
                }
                sd_solver_free(s);
            }
    }
    /* 4. The bounds the bounded search rests on (src/solver/linprop.c):
     *    |y_j| <= yb[j] and |c . y^(k)| <= sd_linprop_deriv_bound over the
     *    span, for k = 1 .. 4, against the maxima sampled at 4001 points of
     *    the closed form, its derivatives by y^(k) = A y^(k-1) + (d/dt)^(k-1)
     *    of the forcing (checked for k = 1, 2 against central differences
     *    of the closed form itself). Underdamped, overdamped, free flight,
     *    and constant forcing (w = 0). */
    {
        const double fields[4][9] = {/* k, c, F0, a, w, x0, v0, c0, c1 */
                                     {1.7, 0.2, 0.14, 0.3, 1.2, 0.3, -0.2, 1.0, 0.0},
                                     {1.0, 3.0, -0.5, 0.8, 0.7, -0.4, 0.9, -1.0, 0.3},
                                     {0.0, 0.0, 0.1, 0.2, 1.3, 0.3, -0.2, 0.0, 1.0},
                                     {2.5, 0.1, 0.3, 0.4, 0.0, 1.0, 0.5, 1.0, -0.5}};
        for (int f = 0; f < 4; ++f) {
            const double *q = fields[f];
            sd_linear_field F;
            memset(&F, 0, sizeof F);
            F.A[1] = 1.0;
            F.A[2] = -q[0];
            F.A[3] = -q[1];
            F.b[1] = q[2];
            F.d[1] = q[3];
            F.omega = q[4];
            F.phase = 0.4;
            double y0[2] = {q[5], q[6]}, c[2] = {q[7], q[8]}, T = 5.0, t0 = 0.3;
            /* The field's guards: c and, as a second, c turned by 90 degrees. */
            F.naffine = 2;
            F.gc[0][0] = c[0], F.gc[0][1] = c[1], F.gc[1][0] = -c[1], F.gc[1][1] = c[0];
            sd_linprop P;
            CHECK(sd_linprop_init(&P, &F, t0, y0), "field solved in closed form");
            double yb[2], Mk[SD_LINPROP_MAX_ORDER + 1] = {0}, seen[SD_LINPROP_MAX_ORDER + 1] = {0}, ybs[2] = {0, 0};
            double fd_err = 0.0;
            sd_linprop_abs_bounds(&P, T, yb);
            for (int k = 1; k <= SD_LINPROP_MAX_ORDER; ++k) Mk[k] = sd_linprop_deriv_bound(&P, c, k, yb);
            /* The tabulated bound of a field's guard is sd_linprop_deriv_bound
             * bit for bit, also from a cache entry whose guards changed
             * since it was made (the same coefficients, other guards). */
            sd_linprop_cache *cache = malloc(sizeof *cache);
            if (cache) sd_linprop_cache_clear(cache);
            sd_linear_field F2 = F;
            F2.naffine = 1;
            F2.gc[0][0] = 0.5, F2.gc[0][1] = -2.0;
            const sd_linprop *P1 = cache ? sd_linprop_init_cached(cache, &F, t0, y0) : NULL;
            int tab_same = P1 != NULL;
            for (int k = 1; P1 && k <= SD_LINPROP_MAX_ORDER; ++k)
                for (int i = 0; i < 2; ++i) {
                    double want = sd_linprop_deriv_bound(&P, F.gc[i], k, yb);
                    tab_same &= sd_linprop_guard_bound(&P, i, k, yb) == want && sd_linprop_guard_bound(P1, i, k, yb) == want;
                }
            const sd_linprop *P2 = cache ? sd_linprop_init_cached(cache, &F2, t0, y0) : NULL;
            CHECK(P2 == P1, "the same coefficients: the same cache entry");
            for (int k = 1; P2 && k <= SD_LINPROP_MAX_ORDER; ++k)
                tab_same &= sd_linprop_guard_bound(P2, 0, k, yb) == sd_linprop_deriv_bound(&P, F2.gc[0], k, yb);
            CHECK(tab_same, "sd_linprop_guard_bound = sd_linprop_deriv_bound of the guard, bit for bit (also cached)");
            /* The derivative table of the entry whose guards changed is the
             * one a fresh set-up of those guards makes. */
            sd_linprop P2fresh;
            int deriv_same = P2 && sd_linprop_init(&P2fresh, &F2, t0, y0);
            for (int k = 1; deriv_same && k <= SD_LINPROP_MAX_ORDER; ++k)
                deriv_same &= sd_linprop_guard_deriv(P2, 0, k, y0, 0.3, -0.7) ==
                              sd_linprop_guard_deriv(&P2fresh, 0, k, y0, 0.3, -0.7);
            CHECK(deriv_same, "sd_linprop_guard_deriv of a cache entry whose guards changed = a fresh set-up's");
            free(cache);
            double deriv_err = 0.0;
            for (int j = 0; j <= 4000; ++j) {
                double t = t0 + T * j / 4000.0, y[SD_LINPROP_MAX_ORDER + 1][2], th = F.omega * t + F.phase, cs;
                double sn = sd_linprop_eval(&P, t, y[0], &cs);
                for (int k = 1; k <= SD_LINPROP_MAX_ORDER; ++k) {
                    /* (d/dt)^(k-1) sin(th) = w^(k-1) sin(th + (k-1) pi / 2) */
                    double h = pow(F.omega, k - 1) * sin(th + (k - 1) * M_PI / 2.0);
                    if (F.omega == 0.0) h = k == 1 ? sin(F.phase) : 0.0;
                    for (int i = 0; i < 2; ++i)
                        y[k][i] = F.A[2 * i] * y[k - 1][0] + F.A[2 * i + 1] * y[k - 1][1] +
                                  (k == 1 ? F.b[i] : 0.0) + F.d[i] * h;
                    seen[k] = fmax(seen[k], fabs(c[0] * y[k][0] + c[1] * y[k][1]));
                    /* The guards' derivatives from the set-up's table
                     * (sd_linprop_guard_deriv) against the recursion,
                     * relative to the bound's scale. */
                    for (int i = 0; i < 2; ++i) {
                        double want = F.gc[i][0] * y[k][0] + F.gc[i][1] * y[k][1];
                        deriv_err = fmax(deriv_err, fabs(sd_linprop_guard_deriv(&P, i, k, y[0], sn, cs) - want) /
                                                        sd_linprop_deriv_bound(&P, F.gc[i], k, yb));
                    }
                }
                for (int i = 0; i < 2; ++i) ybs[i] = fmax(ybs[i], fabs(y[0][i]));
                if (j > 0 && j < 4000) {
                    double e = 1e-4, ym[2], yp[2];
                    sd_linprop_eval(&P, t - e, ym, NULL);
                    sd_linprop_eval(&P, t + e, yp, NULL);
                    for (int i = 0; i < 2; ++i) {
                        fd_err = fmax(fd_err, fabs((yp[i] - ym[i]) / (2 * e) - y[1][i]));
                        fd_err = fmax(fd_err, fabs((yp[i] - 2 * y[0][i] + ym[i]) / (e * e) - y[2][i]));
                    }
                }
            }
            printf("bounds, field %d: |y| %.3g, %.3g <= %.3g, %.3g; |c.y^(k)| <= bound, k = 1..%d:", f, ybs[0], ybs[1],
                   yb[0], yb[1], SD_LINPROP_MAX_ORDER);
            for (int k = 1; k <= SD_LINPROP_MAX_ORDER; ++k) printf(" %.3g <= %.3g", seen[k], Mk[k]);
            printf("; finite differences %.2g; guard derivatives %.2g\n", fd_err, deriv_err);
            CHECK(deriv_err < 1e-13, "sd_linprop_guard_deriv = c . y^(k) by the recursion, k = 1..7");
            CHECK(fd_err < 1e-5, "the derivatives of the closed form agree with its finite differences");
            for (int i = 0; i < 2; ++i) CHECK(ybs[i] <= yb[i], "|y_j| within sd_linprop_abs_bounds");
            for (int k = 1; k <= SD_LINPROP_MAX_ORDER; ++k) {
                CHECK(seen[k] <= Mk[k], "|c . y^(k)| within sd_linprop_deriv_bound");
                /* not vacuous: within a factor 20 of the sampled maximum */
                CHECK(Mk[k] <= 20.0 * seen[k] + 1e-12, "the bound is not vacuous");
            }
        }
    }
    return check_report("test_linprop");
}
