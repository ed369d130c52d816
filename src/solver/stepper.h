/* stepper.h — the single-step methods behind the driver (internal).
 * Each step writes the new state and builds the dense output of the step;
 * f_end is f(t1, y1), which the driver reuses as the next step's first
 * stage (FSAL) when the discrete state does not change. */
#ifndef SPURDYN_SOLVER_STEPPER_H
#define SPURDYN_SOLVER_STEPPER_H

#include <math.h>
#include <stddef.h>

#include "spurdyn/solver.h"

typedef enum { SD_DENSE_DOPRI5, SD_DENSE_HERMITE, SD_DENSE_DOP853, SD_DENSE_EXACT } sd_dense_kind;

enum { SD_LINPROP_MAX_ORDER = 7 };

/* Closed-form solution of a 2-d linear field (linprop.c). */
typedef struct {
    double A[4], Am[4];  /* A and A - mu I */
    double mu, q, r;     /* tr A / 2, mu^2 - det A, sqrt |q| */
    double p0[2], ps[2], pc[2], b[2], Ab[2];
    double bf[2], d[2];  /* the field's constant and harmonic forcing (for y', y'') */
    double omega, phase, rate;
    int nilpotent;
    double t0, z0[2];
    double sn0, cs0; /* sin, cos(omega t0 + phase) (omega = 0: of the phase) */
    /* For sd_linprop_deriv_bound of order k = j + 1: Ak[j] = A^k, Akb[j] =
     * A^j bf, and the harmonic part of y^(k) as Hs[j] sin(theta) + Hc[j]
     * cos(theta) (omega = 0: Hs[j] = A^j d, the constant forcing's). */
    double Ak[SD_LINPROP_MAX_ORDER][4], Akb[SD_LINPROP_MAX_ORDER][2];
    double Hs[SD_LINPROP_MAX_ORDER][2], Hc[SD_LINPROP_MAX_ORDER][2];
    double Hy[2]; /* the harmonic part's amplitude in y_0, y_1 */
    /* sd_linprop_guard_bound's table for the field's affine guards i <
     * naffine (their c = F->gc[i]), order k = j + 1: |(c A^k)_0|,
     * |(c A^k)_1|, and the forcing's part (omega != 0: its bound; omega = 0:
     * c A^(k-1) b, with c A^(k-1) d in [3]). */
    int naffine;
    double gc[SD_LINEAR_MAX_GUARDS][2];
    double gbound[SD_LINEAR_MAX_GUARDS][SD_LINPROP_MAX_ORDER][4];
    /* The same signed, for the guards' derivatives themselves
     * (sd_linprop_guard_deriv): (c A^k)_0, (c A^k)_1, c A^(k-1) b, c Hs[j],
     * c Hc[j]. gbound could be had from it, but the bound is read about
     * twice a span and the absolute values taken there cost 0.4 % of a
     * closed-form sweep (bench/RESULTS.md §2b). */
    double gderiv[SD_LINEAR_MAX_GUARDS][SD_LINPROP_MAX_ORDER][5];
} sd_linprop;

/* 1 and P set up from (t0, y0); 0 if the field is outside the cases solved
 * in closed form. */
int sd_linprop_init(sd_linprop *P, const sd_linear_field *F, double t0, const double *y0);
/* The same through the set-ups of the last fields seen (a piecewise linear
 * system cycles through a few: the stiffness zones, free flight): all of
 * a set-up but its start depends on the field alone, so the cache's entry
 * for F is started at (t0, y0) in place and returned (valid until the next
 * call), or NULL as sd_linprop_init's 0. A cache is made ready (or
 * emptied) by sd_linprop_cache_clear. */
typedef struct {
    sd_linprop p[4];
    double key[4][10]; /* A, b, d, omega, phase (the guards' table is checked apart) */
    int n, next;
    /* The forcing's sine and cosine at the end of the last closed-form
     * step (sd_linprop_cache_forcing), for the next set-up's start there:
     * a pure function of (t, omega, phase), reused only for the same bits. */
    double at[5]; /* t, omega, phase, sin, cos; t NaN: none */
} sd_linprop_cache;
void sd_linprop_cache_clear(sd_linprop_cache *C);
sd_linprop *sd_linprop_init_cached(sd_linprop_cache *C, const sd_linear_field *F, double t0, const double *y0);
/* Note sin and cos of P's forcing phase at t (as sd_linprop_eval returned
 * them), for a set-up started at t by sd_linprop_init_cached: the next
 * field's start costs no sine. */
void sd_linprop_cache_forcing(sd_linprop_cache *C, const sd_linprop *P, double t, double sn, double cs);
/* y(t) into y; returns the forcing's sine at t (sd_linprop_forcing) and,
 * unless cs is NULL, its cosine in *cs. */
double sd_linprop_eval(const sd_linprop *P, double t, double *y, double *cs);
/* y(t_first + k dt) into y + 2 k for k < n: the first by sd_linprop_eval,
 * the others by the recurrence E(tau + dt) = E(dt) E(tau) and the rotation
 * of the harmonic phase by w dt (about 30 flops a point instead of two
 * sines and an exponential; within a few ulp per step of sd_linprop_eval). */
void sd_linprop_eval_grid(const sd_linprop *P, double t_first, double dt, size_t n, double *y);
/* sin(w t + phase), the forcing's sine at t (sin(phase) for w = 0). */
double sd_linprop_forcing(const sd_linprop *P, double t);

/* g^(k)(t) = c . y^(k)(t) of affine guard i < naffine, 1 <= k <=
 * SD_LINPROP_MAX_ORDER, at a point y with the forcing's sine sn and cosine
 * cs there (sd_linprop_eval): (c A^k) y + c A^(k-1) b + the harmonic part. */
static inline double sd_linprop_guard_deriv(const sd_linprop *P, int i, int k, const double *y, double sn, double cs)
{
    const double *t = P->gderiv[i][k - 1];
    return t[0] * y[0] + t[1] * y[1] + t[2] + t[3] * sn + t[4] * cs;
}

/* c . y'(t) at t, from the field itself: c . (A y + b + d sn), sn the
 * forcing's sine at t (from sd_linprop_eval or sd_linprop_forcing). */
double sd_linprop_slope(const sd_linprop *P, const double *c, double sn, const double *y);

/* yb[j] >= |y_j(t)| for every t in [t0, t0 + tau_max] (t0 that of
 * sd_linprop_init): the equilibrium part exactly, the harmonic part by its
 * amplitude and the decaying part by |e^{mu tau}| |C|, |S| bounded on the
 * interval (free flight: its quadratic's range). A rigorous enclosure,
 * slack for rounding included: the bounded crossing search rests on it. */
void sd_linprop_abs_bounds(const sd_linprop *P, double tau_max, double *yb);

/* A bound M >= |c . y^(k)(t)|, 1 <= k <= SD_LINPROP_MAX_ORDER, wherever
 * |y_j| <= yb[j] (sd_linprop_abs_bounds): y^(k) = A^k y + A^(k-1) b +
 * sum_i w^i A^(k-1-i) d sin(w t + phase + i pi / 2), the harmonic terms
 * by their combined amplitude. */
double sd_linprop_deriv_bound(const sd_linprop *P, const double *c, int k, const double *yb);
/* The same for c = the field's affine guard i (i < F->naffine of
 * sd_linprop_init), bit for bit, from the table the set-up made: the
 * bounded crossing search takes these every span. */
double sd_linprop_guard_bound(const sd_linprop *P, int i, int k, const double *yb);

typedef struct {
    size_t n;
    size_t nerr;         /* leading components in the error norm (n unless set) */
    double *k[16];       /* stages (dop853 uses all 16, dopri5 7, rk4 4 + f_end) */
    double *f_end;       /* f(t1, y1): k[6] for dopri5 and rk4, k[12] for dop853 */
    double *ystage;
    double *r[8];        /* dense-output coefficients */
    double t0, t1, h;    /* the step's ends and its size as taken */
    sd_dense_kind kind;
    int dense_ready;     /* dop853: the extra stages of the dense output are in r[4..7] */
    unsigned last_evals; /* rhs evaluations made by the last step */
    unsigned long dense_evals; /* dop853: evaluations for dense output, cumulative */
    const sd_linprop *lin; /* SD_DENSE_EXACT: the step is the closed-form solution (in lin_cache) */
    /* Apart and not zeroed (sd_linprop_cache_clear): its set-ups are several kB,
     * which zeroing cost every run of a sweep. */
    sd_linprop_cache *lin_cache;
} sd_stepper;

int sd_stepper_init(sd_stepper *st, size_t n);
void sd_stepper_free(sd_stepper *st);

/* Dormand–Prince 5(4) step with Hairer's 4th-order continuous extension.
 * *err_norm is the RMS error scaled by atol + rtol max(|y0|, |y1|). */
int sd_stepper_dopri5(sd_stepper *st, const sd_system *sys, double t, const double *y,
                      const double *f0, double h, double *ynew, double rtol, double atol,
                      double *err_norm);

/* Dormand–Prince 8(5,3) step (Hairer's DOP853). The dense output is the
 * cubic Hermite interpolant of the step until
 * sd_stepper_dop853_dense_prepare adds the 7th-order terms (3 more
 * evaluations); sd_stepper_dense of a dop853 step reads whichever is there. */
int sd_stepper_dop853(sd_stepper *st, const sd_system *sys, double t, const double *y,
                      const double *f0, double h, double *ynew, double rtol, double atol,
                      double *err_norm);
int sd_stepper_dop853_dense_prepare(sd_stepper *st, const sd_system *sys);

/* Classical RK4 step; dense output is the cubic Hermite interpolant. */
int sd_stepper_rk4(sd_stepper *st, const sd_system *sys, double t, const double *y,
                   const double *f0, double h, double *ynew);

/* x^(1/8) for x >= 0, dop853's step-size control (order 8): three correctly
 * rounded square roots, within 2 ulp of pow (tests/test_dop853.c) at a
 * tenth of its instructions. */
static inline double sd_root8(double x) { return sqrt(sqrt(sqrt(x))); }

/* fmin/fmax for the finite values of the guard tests and bounds: libm's
 * calls (kept for their NaN rules) cost more than the tests themselves. */
static inline double sd_min2(double a, double b) { return a < b ? a : b; }
static inline double sd_max2(double a, double b) { return a > b ? a : b; }

/* The step's span and dense-output kind, and the cubic Hermite part of
 * the Dormand–Prince dense outputs (r[0..3]) from y, y1 and k[0] = f(t, y),
 * f1 = f(t + h, y1); n = st->n, a constant where the caller's loops unroll. */
static inline void sd_stepper_taken(sd_stepper *st, double t, double h, const double *y, const double *ynew,
                                    const double *f1, sd_dense_kind kind, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        double dy = ynew[i] - y[i], bspl = h * st->k[0][i] - dy;
        st->r[0][i] = y[i];
        st->r[1][i] = dy;
        st->r[2][i] = bspl;
        st->r[3][i] = dy - h * f1[i] - bspl;
    }
    st->t0 = t;
    st->t1 = t + h;
    st->h = h;
    st->kind = kind;
}

/* Inline: the driver's guard checks read it several times a step; n as in
 * sd_stepper_taken. */
static inline __attribute__((always_inline)) void sd_stepper_dense_n(const sd_stepper *st, double t, double *y,
                                                                     size_t n)
{
    double th = (t - st->t0) / (st->t1 - st->t0), th1 = 1.0 - th;
    if (st->kind == SD_DENSE_EXACT) {
        sd_linprop_eval(st->lin, t, y, NULL);
    } else if (st->kind == SD_DENSE_DOP853) {
        /* Without the extra stages r[4..7] are not built: the cubic Hermite part. */
        int full = st->dense_ready;
        for (size_t i = 0; i < n; ++i) {
            double tail = full ? st->r[4][i] + th * (st->r[5][i] + th1 * (st->r[6][i] + th * st->r[7][i])) : 0.0;
            y[i] = st->r[0][i] + th * (st->r[1][i] + th1 * (st->r[2][i] + th * (st->r[3][i] + th1 * tail)));
        }
    } else if (st->kind == SD_DENSE_DOPRI5) {
        for (size_t i = 0; i < n; ++i)
            y[i] = st->r[0][i] +
                   th * (st->r[1][i] + th1 * (st->r[2][i] + th * (st->r[3][i] + th1 * st->r[4][i])));
    } else {
        double h00 = (1.0 + 2.0 * th) * th1 * th1, h10 = th * th1 * th1, h01 = th * th * (3.0 - 2.0 * th),
               h11 = -th * th * th1;
        for (size_t i = 0; i < n; ++i)
            y[i] = h00 * st->r[0][i] + h10 * st->r[2][i] + h01 * st->r[1][i] + h11 * st->r[3][i];
    }
}

/* With the gear's n = 2 the loops unroll. */
static inline __attribute__((always_inline)) void sd_stepper_dense(const sd_stepper *st, double t, double *y)
{
    if (st->n == 2) sd_stepper_dense_n(st, t, y, 2);
    else sd_stepper_dense_n(st, t, y, st->n);
}

#endif
