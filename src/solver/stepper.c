/* stepper.c — Dormand–Prince 5(4) and classical RK4 single steps with dense
 * output, and the dense-output evaluation of all methods (DOP853's step is
 * in dop853.c). Coefficients of DOPRI5 and its continuous extension follow
 * Hairer, Nørsett & Wanner, Solving ODEs I, and the authors' dopri5 code. */
#include "stepper.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The 16 stages, 8 dense-output rows and the stage state in one block. */
int sd_stepper_init(sd_stepper *st, size_t n)
{
    memset(st, 0, sizeof *st);
    st->n = st->nerr = n;
    double *block = calloc(25 * n, sizeof(double));
    st->lin_cache = malloc(sizeof *st->lin_cache);
    if (!block || !st->lin_cache) {
        free(block);
        free(st->lin_cache);
        st->lin_cache = NULL;
        return -1;
    }
    sd_linprop_cache_clear(st->lin_cache);
    for (int i = 0; i < 16; ++i) st->k[i] = block + (size_t)i * n;
    for (int i = 0; i < 8; ++i) st->r[i] = block + (size_t)(16 + i) * n;
    st->ystage = block + 24 * n;
    st->f_end = st->k[6];
    return 0;
}

void sd_stepper_free(sd_stepper *st)
{
    free(st->k[0]);
    free(st->lin_cache);
    memset(st, 0, sizeof *st);
}

static const double
    c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9,
    a21 = 1.0 / 5,
    a31 = 3.0 / 40, a32 = 9.0 / 40,
    a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9,
    a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729,
    a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
    a65 = -5103.0 / 18656,
    a71 = 35.0 / 384, a73 = 500.0 / 1113, a74 = 125.0 / 192, a75 = -2187.0 / 6784,
    a76 = 11.0 / 84,
    e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
    e6 = 22.0 / 525, e7 = -1.0 / 40,
    d1 = -12715105075.0 / 11282082432.0, d3 = 87487479700.0 / 32700410799.0,
    d4 = -10690763975.0 / 1880347072.0, d5 = 701980252875.0 / 199316789632.0,
    d6 = -1453857185.0 / 822651844.0, d7 = 69997945.0 / 29380423.0;

int sd_stepper_dopri5(sd_stepper *st, const sd_system *sys, double t, const double *y,
                      const double *f0, double h, double *ynew, double rtol, double atol,
                      double *err_norm)
{
    size_t n = st->n;
    double *k1 = st->k[0], *k2 = st->k[1], *k3 = st->k[2], *k4 = st->k[3], *k5 = st->k[4],
           *k6 = st->k[5], *k7 = st->k[6], *ys = st->ystage;
    void *p = sys->params;
    int rc;
    memcpy(k1, f0, n * sizeof(double));
    st->last_evals = 0;
    for (size_t i = 0; i < n; ++i) ys[i] = y[i] + h * a21 * k1[i];
    if ((rc = sys->rhs(t + c2 * h, ys, k2, p)) != 0) return rc;
    for (size_t i = 0; i < n; ++i) ys[i] = y[i] + h * (a31 * k1[i] + a32 * k2[i]);
    if ((rc = sys->rhs(t + c3 * h, ys, k3, p)) != 0) return rc;
    for (size_t i = 0; i < n; ++i) ys[i] = y[i] + h * (a41 * k1[i] + a42 * k2[i] + a43 * k3[i]);
    if ((rc = sys->rhs(t + c4 * h, ys, k4, p)) != 0) return rc;
    for (size_t i = 0; i < n; ++i)
        ys[i] = y[i] + h * (a51 * k1[i] + a52 * k2[i] + a53 * k3[i] + a54 * k4[i]);
    if ((rc = sys->rhs(t + c5 * h, ys, k5, p)) != 0) return rc;
    for (size_t i = 0; i < n; ++i)
        ys[i] = y[i] + h * (a61 * k1[i] + a62 * k2[i] + a63 * k3[i] + a64 * k4[i] + a65 * k5[i]);
    if ((rc = sys->rhs(t + h, ys, k6, p)) != 0) return rc;
    for (size_t i = 0; i < n; ++i)
        ynew[i] = y[i] + h * (a71 * k1[i] + a73 * k3[i] + a74 * k4[i] + a75 * k5[i] + a76 * k6[i]);
    if ((rc = sys->rhs(t + h, ynew, k7, p)) != 0) return rc;
    st->last_evals = 6;
    double err = 0.0;
    for (size_t i = 0; i < st->nerr; ++i) {
        double e = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i]);
        double sc = atol + rtol * fmax(fabs(y[i]), fabs(ynew[i]));
        err += (e / sc) * (e / sc);
    }
    *err_norm = sqrt(err / (double)st->nerr);
    sd_stepper_taken(st, t, h, y, ynew, k7, SD_DENSE_DOPRI5, n);
    for (size_t i = 0; i < n; ++i)
        st->r[4][i] = h * (d1 * k1[i] + d3 * k3[i] + d4 * k4[i] + d5 * k5[i] + d6 * k6[i] + d7 * k7[i]);
    st->f_end = k7;
    return 0;
}

int sd_stepper_rk4(sd_stepper *st, const sd_system *sys, double t, const double *y,
                   const double *f0, double h, double *ynew)
{
    size_t n = st->n;
    double *k1 = st->k[0], *k2 = st->k[1], *k3 = st->k[2], *k4 = st->k[3], *ys = st->ystage;
    void *p = sys->params;
    int rc;
    memcpy(k1, f0, n * sizeof(double));
    st->last_evals = 0;
    for (size_t i = 0; i < n; ++i) ys[i] = y[i] + 0.5 * h * k1[i];
    if ((rc = sys->rhs(t + 0.5 * h, ys, k2, p)) != 0) return rc;
    for (size_t i = 0; i < n; ++i) ys[i] = y[i] + 0.5 * h * k2[i];
    if ((rc = sys->rhs(t + 0.5 * h, ys, k3, p)) != 0) return rc;
    for (size_t i = 0; i < n; ++i) ys[i] = y[i] + h * k3[i];
    if ((rc = sys->rhs(t + h, ys, k4, p)) != 0) return rc;
    for (size_t i = 0; i < n; ++i)
        ynew[i] = y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    /* f(t1, y1) for the Hermite interpolant; reused as the next first stage. */
    st->f_end = st->k[6];
    if ((rc = sys->rhs(t + h, ynew, st->f_end, p)) != 0) return rc;
    st->last_evals = 4;
    for (size_t i = 0; i < n; ++i) {
        st->r[0][i] = y[i];
        st->r[1][i] = ynew[i];
        st->r[2][i] = h * k1[i];
        st->r[3][i] = h * st->f_end[i];
    }
    st->t0 = t;
    st->t1 = t + h;
    st->h = h;
    st->kind = SD_DENSE_HERMITE;
    return 0;
}
