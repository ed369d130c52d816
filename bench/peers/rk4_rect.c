/* rk4_rect.c — the peer a careful C programmer would write for one case only:
 * the gear pair with rectangular stiffness, no meshing impact, no friction
 * (docs/MODEL.md §5-6; the model of bench/peers/scipy_gear.py), swept over
 * omega with state continuation. Classical RK4 with fixed steps aligned to
 * the two stiffness switches of every mesh period (n steps per zone), the
 * contact changes x = +-D found by a sign change over a step, placed by the
 * step's cubic Hermite interpolant (secant-bisection) and the step redone
 * up to them. No allocation, no configuration, no output beyond the points.
 *
 * Usage: rk4_rect N OMEGA_FROM OMEGA_TO POINTS TRANSIENT RECORD
 *   prints one line "omega x v" per recorded Poincare point (t = k T,
 *   k = TRANSIENT .. TRANSIENT + RECORD, as spurdyn's bifurcation.csv) and,
 *   on stderr, the CPU seconds of the sweep.
 * Parameters fixed as in the benchmark: load 0.14, ste 0.14, damping 0.2,
 * D = 1, contact ratio 1.59501106832 (Table 1), stiffness ratio 1.6. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static const double LOAD = 0.14, STE = 0.14, ZETA = 0.2, D = 1.0, EPS_C = 1.59501106832, RATIO = 1.6;

typedef struct {
    double w, amp, k;
    int contact; /* +1 drive, -1 back, 0 gap */
} field;

static void rhs(const field *f, double t, const double *y, double *dy)
{
    double a = LOAD + f->amp * sin(f->w * t);
    if (f->contact) a -= f->k * (y[0] - f->contact * D) + ZETA * y[1];
    dy[0] = y[1];
    dy[1] = a;
}

static void rk4(const field *f, double t, const double *y, const double *f0, double h, double *out)
{
    double k2[2], k3[2], k4[2], ys[2];
    for (int i = 0; i < 2; ++i) ys[i] = y[i] + 0.5 * h * f0[i];
    rhs(f, t + 0.5 * h, ys, k2);
    for (int i = 0; i < 2; ++i) ys[i] = y[i] + 0.5 * h * k2[i];
    rhs(f, t + 0.5 * h, ys, k3);
    for (int i = 0; i < 2; ++i) ys[i] = y[i] + h * k3[i];
    rhs(f, t + h, ys, k4);
    for (int i = 0; i < 2; ++i) out[i] = y[i] + h / 6.0 * (f0[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

/* Guard of the armed surface: > 0 once it is crossed. */
static double guard(int contact, const double *y, int *which)
{
    if (contact == 1) return *which = 1, D - y[0];
    if (contact == -1) return *which = -1, y[0] + D;
    /* gap: the nearer surface */
    if (y[0] >= 0.0) return *which = 1, y[0] - D;
    return *which = -1, -D - y[0];
}

/* x of the cubic Hermite interpolant of the step at theta. */
static double hermite_x(const double *y0, const double *y1, const double *f0, const double *f1, double h, double th)
{
    double t1 = 1.0 - th;
    return (1.0 + 2.0 * th) * t1 * t1 * y0[0] + th * t1 * t1 * h * f0[0] + th * th * (3.0 - 2.0 * th) * y1[0] -
           th * th * t1 * h * f1[0];
}

/* Advance from t to t_end (one stiffness zone) in n aligned steps. */
static void zone(field *f, double *t, double *y, double t_end, int n)
{
    double h = (t_end - *t) / n, f0[2], y1[2], f1[2];
    for (int s = 0; s < n; ++s) {
        double te = s == n - 1 ? t_end : *t + h, hs = te - *t;
        for (;;) {
            rhs(f, *t, y, f0);
            rk4(f, *t, y, f0, hs, y1);
            int w0, w1;
            double g0 = guard(f->contact, y, &w0), g1 = guard(f->contact, y1, &w1);
            if (!(g0 < 0.0 && g1 >= 0.0 && w0 == w1)) break;
            /* Contact change inside the step: place it on the interpolant. */
            rhs(f, te, y1, f1);
            double target = w0 * D, a = 0.0, b = 1.0;
            double ga = y[0] - target, gb = y1[0] - target;
            for (int it = 0; it < 60 && b - a > 1e-15; ++it) {
                double m = (ga * b - gb * a) / (ga - gb);
                if (!(m > a && m < b)) m = 0.5 * (a + b);
                if (it % 3 == 2) m = 0.5 * (a + b);
                double gm = hermite_x(y, y1, f0, f1, hs, m) - target;
                if ((gm < 0.0) == (ga < 0.0)) a = m, ga = gm;
                else b = m, gb = gm;
            }
            double hc = b * hs;
            rk4(f, *t, y, f0, hc, y1);
            *t += hc;
            y[0] = y1[0];
            y[1] = y1[1];
            f->contact = f->contact ? 0 : w0; /* gap -> that flank; contact -> gap */
            hs = te - *t;
            if (hs <= 1e-15 * fabs(te)) break;
        }
        if (hs > 1e-15 * fabs(te)) {
            y[0] = y1[0];
            y[1] = y1[1];
        }
        *t = te;
    }
}

/* The sweep itself (what the CPU timing covers); not inlined, so that
 * callgrind can count it alone (--toggle-collect=sweep). */
__attribute__((noinline)) static int sweep(int n, double w0, double w1, int points, int transient, int record,
                                           double (*out)[3], int max_out)
{
    double ks = 1.0 / ((EPS_C - 1.0) * RATIO + 2.0 - EPS_C);
    double y[2] = {0.0, 0.0};
    int nout = 0;
    for (int p = 0; p < points; ++p) {
        double w = w0 + (w1 - w0) * p / (points - 1), T = 2.0 * M_PI / w, t = 0.0;
        /* As spurdyn's continuation: the state carries over, the contact
         * side is read from it (x >= D drive, x <= -D back). */
        int contact = y[0] >= D ? 1 : y[0] <= -D ? -1 : 0;
        field f = {w, STE * w * w, 0.0, contact};
        for (int k = 0; k < transient + record; ++k) {
            f.k = RATIO * ks;
            zone(&f, &t, y, (k + EPS_C - 1.0) * T, n);
            f.k = ks;
            zone(&f, &t, y, (k + 1.0) * T, n);
            t = (k + 1.0) * T;
            if (k + 1 >= transient && nout < max_out) { /* t = transient T .. (transient + record) T, as spurdyn */
                out[nout][0] = w;
                out[nout][1] = y[0];
                out[nout][2] = y[1];
                ++nout;
            }
        }
    }
    return nout;
}

int main(int argc, char **argv)
{
    if (argc != 7) {
        fprintf(stderr, "usage: rk4_rect N OMEGA_FROM OMEGA_TO POINTS TRANSIENT RECORD\n");
        return 2;
    }
    int n = atoi(argv[1]), points = atoi(argv[4]), transient = atoi(argv[5]), record = atoi(argv[6]);
    double w0 = atof(argv[2]), w1 = atof(argv[3]);
    static double out[4096][3];
    struct timespec c0, c1;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    int nout = sweep(n, w0, w1, points, transient, record, out, 4096);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
    fprintf(stderr, "%.6f\n", (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec));
    for (int i = 0; i < nout; ++i) printf("%.17g %.17g %.17g\n", out[i][0], out[i][1], out[i][2]);
    return 0;
}
