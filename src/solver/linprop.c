/* linprop.c — the closed-form solution of a 2-d linear field with constant
 * coefficients and harmonic forcing, y' = A y + b + d sin(w t + phi)
 * (spurdyn/solver.h, sd_linear_field), used as an exact "step" and dense
 * output by the driver.
 *
 * y(t) = p0 + yh(t) + E(t - t0) (y0 - p0 - yh(t0)), with
 *   E(tau) = e^{A tau} = e^{mu tau} [C(tau) I + S(tau) (A - mu I)]
 *            (mu = tr A / 2, q = mu^2 - det A; C, S = cosh, sinh(sqrt q tau)/sqrt q
 *            for q > 0, cos, sin(sqrt -q tau)/sqrt -q for q < 0, 1, tau for q = 0:
 *            Putzer's formula, exact for 2 x 2),
 *   p0 = -A^{-1} b                  (the constant forcing's equilibrium),
 *   yh = ps sin(w t + phi) + pc cos(w t + phi),
 *        (A^2 + w^2 I) pc = -w d,  ps = A pc / w  (the harmonic response).
 * A nilpotent A (the free flight x'' = forcing: A = [[0,1],[0,0]]) has no
 * p0; there the constant part is b tau + A b tau^2 / 2 instead.
 * Fields outside these cases (singular but not nilpotent A, forcing at an
 * undamped resonance) are refused, and the driver integrates as usual.
 */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "stepper.h"
#include "../util/sine.h"

static void mat2_vec(const double *M, const double *v, double *out)
{
    double a = M[0] * v[0] + M[1] * v[1], b = M[2] * v[0] + M[3] * v[1];
    out[0] = a;
    out[1] = b;
}

/* Solve the 2 x 2 system M x = r; 0 if M is singular to rounding. */
static int mat2_solve(const double *M, const double *r, double *x)
{
    double det = M[0] * M[3] - M[1] * M[2];
    double scale = fabs(M[0] * M[3]) + fabs(M[1] * M[2]);
    if (!(fabs(det) > 1e-13 * scale) || !isfinite(det)) return 0;
    x[0] = (M[3] * r[0] - M[1] * r[1]) / det;
    x[1] = (M[0] * r[1] - M[2] * r[0]) / det;
    return 1;
}

/* sin and cos of the forcing's phase w t + phase (w = 0: of the phase,
 * set up once): the sine returned, the cosine in *cs. The guards' slopes
 * and curvatures at the same point reuse both (a sine costs more than the
 * rest). */
static double forcing_phase(const sd_linprop *L, double t, double *cs)
{
    if (L->omega == 0.0) {
        *cs = L->cs0;
        return L->sn0;
    }
    double sn;
    sd_sincos(L->omega * t + L->phase, &sn, cs);
    return sn;
}

/* Entry i of a and b the same bits. */
static inline int same_bits(const double *a, const double *b, int i)
{
    uint64_t u, v;
    memcpy(&u, a + i, sizeof u);
    memcpy(&v, b + i, sizeof v);
    return u == v;
}

/* The part of sd_linprop_init that depends on the start (t0, y0); the
 * forcing's sine and cosine there from `known` when it holds them for the
 * same t0, omega and phase (bit for bit what forcing_phase would give). */
static void start_at(sd_linprop *P, double t0, const double *y0, const double *known)
{
    P->t0 = t0;
    if (known && P->omega != 0.0 && same_bits(known, &t0, 0) && same_bits(known + 1, &P->omega, 0) &&
        same_bits(known + 2, &P->phase, 0)) {
        P->sn0 = known[3];
        P->cs0 = known[4];
    } else {
        P->sn0 = forcing_phase(P, t0, &P->cs0);
    }
    P->z0[0] = y0[0] - P->p0[0] - (P->ps[0] * P->sn0 + P->pc[0] * P->cs0);
    P->z0[1] = y0[1] - P->p0[1] - (P->ps[1] * P->sn0 + P->pc[1] * P->cs0);
}

/* The cache's key of F: A, b, d, omega, phase. */
static void key_of(const sd_linear_field *F, double *key)
{
    memcpy(key, F->A, 4 * sizeof *key);
    memcpy(key + 4, F->b, 2 * sizeof *key);
    memcpy(key + 6, F->d, 2 * sizeof *key);
    key[8] = F->omega;
    key[9] = F->phase;
}

/* Bitwise equality of a key and F's (as memcmp, whose call made most of
 * a span's look-up; read from F in place, not copied into a key first),
 * first the entries that tell a gear's fields apart: A[2] (the stiffness,
 * 0 in flight), b[1], A[3]. */
static int same_key(const double *key, const sd_linear_field *F)
{
    return same_bits(key, F->A, 2) && same_bits(key + 4, F->b, 1) && same_bits(key, F->A, 3) &&
           same_bits(key, F->A, 0) && same_bits(key, F->A, 1) && same_bits(key + 4, F->b, 0) &&
           same_bits(key + 6, F->d, 0) && same_bits(key + 6, F->d, 1) && same_bits(key + 8, &F->omega, 0) &&
           same_bits(key + 9, &F->phase, 0);
}

/* sd_linprop_deriv_bound's parts for the field's affine guards
 * (sd_linprop_guard_bound), and their c to tell whether a later field
 * with the same coefficients has the same guards. */
static void guard_table(sd_linprop *P, const sd_linear_field *F)
{
    P->naffine = F->naffine > 0 && F->naffine <= SD_LINEAR_MAX_GUARDS ? F->naffine : 0;
    memcpy(P->gc, F->gc, sizeof P->gc);
    for (int i = 0; i < P->naffine; ++i)
        for (int j = 0; j < SD_LINPROP_MAX_ORDER; ++j) {
            const double *c = F->gc[i], *Ak = P->Ak[j], *bk = P->Akb[j], *hs = P->Hs[j], *hc = P->Hc[j];
            double *t = P->gbound[i][j], S = c[0] * hs[0] + c[1] * hs[1], C = c[0] * hc[0] + c[1] * hc[1];
            double *u = P->gderiv[i][j];
            u[0] = c[0] * Ak[0] + c[1] * Ak[2];
            u[1] = c[0] * Ak[1] + c[1] * Ak[3];
            u[2] = c[0] * bk[0] + c[1] * bk[1];
            u[3] = S;
            u[4] = C;
            t[0] = fabs(u[0]);
            t[1] = fabs(u[1]);
            t[2] = u[2];
            t[3] = S;
            if (F->omega != 0.0) t[2] = fabs(t[2]) + sqrt(S * S + C * C);
        }
}

static int same_guards(const sd_linprop *P, const sd_linear_field *F)
{
    int n = F->naffine > 0 && F->naffine <= SD_LINEAR_MAX_GUARDS ? F->naffine : 0;
    if (n != P->naffine) return 0;
    for (int i = 0; i < n; ++i)
        if (!same_bits(P->gc[i], F->gc[i], 0) || !same_bits(P->gc[i], F->gc[i], 1)) return 0;
    return 1;
}

sd_linprop *sd_linprop_init_cached(sd_linprop_cache *C, const sd_linear_field *F, double t0, const double *y0)
{
    for (int i = 0; i < C->n; ++i)
        if (same_key(C->key[i], F)) {
            if (!same_guards(&C->p[i], F)) guard_table(&C->p[i], F);
            start_at(&C->p[i], t0, y0, C->at);
            return &C->p[i];
        }
    sd_linprop P;
    if (!sd_linprop_init(&P, F, t0, y0)) return NULL;
    int j = C->next;
    C->next = (j + 1) % 4;
    if (C->n < 4) ++C->n;
    key_of(F, C->key[j]);
    C->p[j] = P;
    return &C->p[j];
}

void sd_linprop_cache_clear(sd_linprop_cache *C)
{
    C->n = C->next = 0;
    C->at[0] = NAN; /* no forcing noted */
}

void sd_linprop_cache_forcing(sd_linprop_cache *C, const sd_linprop *P, double t, double sn, double cs)
{
    C->at[0] = t;
    C->at[1] = P->omega;
    C->at[2] = P->phase;
    C->at[3] = sn;
    C->at[4] = cs;
}

int sd_linprop_init(sd_linprop *P, const sd_linear_field *F, double t0, const double *y0)
{
    memset(P, 0, sizeof *P);
    const double *A = F->A;
    double tr = A[0] + A[3], det = A[0] * A[3] - A[1] * A[2];
    double norm = fabs(A[0]) + fabs(A[1]) + fabs(A[2]) + fabs(A[3]);
    if (!isfinite(norm)) return 0;
    memcpy(P->A, A, sizeof P->A);
    P->mu = 0.5 * tr;
    P->q = P->mu * P->mu - det;
    P->Am[0] = A[0] - P->mu;
    P->Am[1] = A[1];
    P->Am[2] = A[2];
    P->Am[3] = A[3] - P->mu;
    P->omega = F->omega;
    P->phase = F->phase;
    memcpy(P->bf, F->b, sizeof P->bf);
    memcpy(P->d, F->d, sizeof P->d);
    double b[2] = {F->b[0], F->b[1]};
    double A2[4] = {A[0] * A[0] + A[1] * A[2], A[0] * A[1] + A[1] * A[3], A[2] * A[0] + A[3] * A[2],
                    A[2] * A[1] + A[3] * A[3]};
    if (F->omega == 0.0) {
        /* Constant forcing: fold d sin(phase) into b. */
        sd_sincos(F->phase, &P->sn0, &P->cs0);
        b[0] += F->d[0] * P->sn0;
        b[1] += F->d[1] * P->sn0;
    } else {
        double w2 = F->omega * F->omega, M[4] = {A2[0] + w2, A2[1], A2[2], A2[3] + w2};
        double r[2] = {-F->omega * F->d[0], -F->omega * F->d[1]};
        if (!mat2_solve(M, r, P->pc)) return 0; /* undamped resonance */
        mat2_vec(A, P->pc, P->ps);
        P->ps[0] /= F->omega;
        P->ps[1] /= F->omega;
    }
    if (A2[0] == 0.0 && A2[1] == 0.0 && A2[2] == 0.0 && A2[3] == 0.0) {
        P->nilpotent = 1;
        P->b[0] = b[0];
        P->b[1] = b[1];
        mat2_vec(A, b, P->Ab);
    } else {
        double nb[2] = {-b[0], -b[1]};
        if (!mat2_solve(A, nb, P->p0)) return 0;
    }
    /* The powers of A and its products with the forcing that bound the
     * derivatives of any c . y (sd_linprop_deriv_bound). */
    double Ad[SD_LINPROP_MAX_ORDER][2]; /* A^j d */
    memcpy(P->Ak[0], A, sizeof P->Ak[0]);
    memcpy(P->Akb[0], F->b, sizeof P->Akb[0]);
    memcpy(Ad[0], F->d, sizeof Ad[0]);
    for (int j = 1; j < SD_LINPROP_MAX_ORDER; ++j) {
        const double *B = P->Ak[j - 1];
        double *C = P->Ak[j];
        C[0] = B[0] * A[0] + B[1] * A[2];
        C[1] = B[0] * A[1] + B[1] * A[3];
        C[2] = B[2] * A[0] + B[3] * A[2];
        C[3] = B[2] * A[1] + B[3] * A[3];
        mat2_vec(A, P->Akb[j - 1], P->Akb[j]);
        mat2_vec(A, Ad[j - 1], Ad[j]);
    }
    /* d/dt of w^i A^(k-1-i) d sin(theta + i pi / 2), summed over i < k:
     * the terms of even i on sin(theta) (signs + - ...), odd on cos. */
    for (int j = 0; j < SD_LINPROP_MAX_ORDER; ++j) {
        double wi = 1.0;
        for (int i = 0; i <= j && (i == 0 || F->omega != 0.0); ++i, wi *= F->omega) {
            double sign = (i % 4) < 2 ? 1.0 : -1.0, *h = i % 2 ? P->Hc[j] : P->Hs[j];
            h[0] += sign * wi * Ad[j - i][0];
            h[1] += sign * wi * Ad[j - i][1];
        }
    }
    guard_table(P, F);
    P->Hy[0] = sqrt(P->ps[0] * P->ps[0] + P->pc[0] * P->pc[0]);
    P->Hy[1] = sqrt(P->ps[1] * P->ps[1] + P->pc[1] * P->pc[1]);
    /* Rate scale: the fastest of the free motion and the forcing. */
    P->r = sqrt(fabs(P->q));
    P->rate = fmax(fmax(sqrt(fabs(det)), fabs(P->mu)), fmax(fabs(F->omega), P->r));
    start_at(P, t0, y0, NULL);
    return 1;
}

/* E(tau) v = e^{mu tau} (C v + S (A - mu I) v) into out. */
static void propagate(const sd_linprop *P, double tau, const double *v, double *out)
{
    double C, S;
    if (P->q > 0.0) {
        double r = P->r;
        C = cosh(r * tau);
        S = sinh(r * tau) / r;
    } else if (P->q < 0.0) {
        double r = P->r, sr;
        sd_sincos(r * tau, &sr, &C);
        S = sr / r;
    } else {
        C = 1.0;
        S = tau;
    }
    double e = P->mu == 0.0 ? 1.0 : exp(P->mu * tau), Av[2];
    mat2_vec(P->Am, v, Av);
    out[0] = e * (C * v[0] + S * Av[0]);
    out[1] = e * (C * v[1] + S * Av[1]);
}

/* y from the parts: equilibrium, harmonic response (sine sn, cosine c of
 * the phase), homogeneous part Ez, and free flight's polynomial in tau. */
static void assemble(const sd_linprop *P, double tau, double sn, double c, const double *Ez, double *y)
{
    y[0] = P->p0[0] + (P->ps[0] * sn + P->pc[0] * c) + Ez[0];
    y[1] = P->p0[1] + (P->ps[1] * sn + P->pc[1] * c) + Ez[1];
    if (P->nilpotent) {
        y[0] += P->b[0] * tau + 0.5 * P->Ab[0] * tau * tau;
        y[1] += P->b[1] * tau + 0.5 * P->Ab[1] * tau * tau;
    }
}

double sd_linprop_eval(const sd_linprop *P, double t, double *y, double *cs)
{
    double tau = t - P->t0, Ez[2], c, sn = forcing_phase(P, t, &c);
    propagate(P, tau, P->z0, Ez);
    assemble(P, tau, sn, c, Ez, y);
    if (cs) *cs = c;
    return sn;
}

void sd_linprop_eval_grid(const sd_linprop *P, double t_first, double dt, size_t n, double *y)
{
    if (!n) return;
    double tau = t_first - P->t0, Ez[2], c, sn = forcing_phase(P, t_first, &c);
    propagate(P, tau, P->z0, Ez);
    assemble(P, tau, sn, c, Ez, y);
    /* One step dt of the homogeneous part (the columns E(dt) e_j) and of
     * the harmonic phase. */
    double E[4], e0[2] = {1.0, 0.0}, e1[2] = {0.0, 1.0}, col[2], sd = 0.0, cd = 1.0;
    propagate(P, dt, e0, col);
    E[0] = col[0];
    E[2] = col[1];
    propagate(P, dt, e1, col);
    E[1] = col[0];
    E[3] = col[1];
    if (P->omega != 0.0) sd_sincos(P->omega * dt, &sd, &cd);
    for (size_t k = 1; k < n; ++k) {
        double w[2];
        mat2_vec(E, Ez, w);
        Ez[0] = w[0];
        Ez[1] = w[1];
        double s1 = sn * cd + c * sd;
        c = c * cd - sn * sd;
        sn = s1;
        assemble(P, tau + (double)k * dt, sn, c, Ez, y + 2 * k);
    }
}

/* Range of a + b tau + c tau^2 over [0, T]. */
static void quad_range(double a, double b, double c, double T, double *lo, double *hi)
{
    double v0 = a, v1 = a + T * (b + c * T);
    *lo = sd_min2(v0, v1);
    *hi = sd_max2(v0, v1);
    if (c != 0.0) {
        double tv = -b / (2.0 * c);
        if (tv > 0.0 && tv < T) {
            double vv = a + tv * (b + c * tv);
            *lo = sd_min2(*lo, vv);
            *hi = sd_max2(*hi, vv);
        }
    }
}

/* The factors bounding |e^{mu tau} C| and |e^{mu tau} S| on [0, T] (not
 * for the nilpotent case): for q < 0 |C| <= 1, |S| <= min(tau, 1/r); for
 * q > 0 cosh(r tau) <= e^{r tau} and sinh(r tau)/r <= tau e^{r tau}; for
 * q = 0 C = 1, S = tau. */
static void decay_bounds(const sd_linprop *P, double T, double *em, double *es)
{
    if (P->q < 0.0) {
        *em = P->mu > 0.0 ? exp(P->mu * T) : 1.0;
        *es = *em * sd_min2(T, 1.0 / P->r);
    } else {
        double g = P->q > 0.0 ? P->mu + P->r : P->mu;
        *em = g > 0.0 ? exp(g * T) : 1.0;
        *es = *em * T;
    }
}

/* The range of a component of y from its parts: cz of z0, caz of
 * (A - mu I) z0, cb of b, cab of A b (nilpotent), H the harmonic amplitude
 * and the equilibrium `center`. */
static void range_of(const sd_linprop *P, double T, double em, double es, double cz, double caz, double cb,
                     double cab, double H, double center, double *lo, double *hi)
{
    double plo, phi;
    if (P->nilpotent) {
        /* E(tau) = I + tau A exactly (mu = q = 0, Am = A): with the constant
         * part the non-harmonic motion is a quadratic in tau. */
        quad_range(cz, caz + cb, 0.5 * cab, T, &plo, &phi);
    } else {
        double R = em * fabs(cz) + es * fabs(caz);
        plo = -R;
        phi = R;
    }
    double slack = 1e-12 * (fabs(center) + H + sd_max2(fabs(plo), fabs(phi)));
    *lo = center + plo - H - slack;
    *hi = center + phi + H + slack;
}

double sd_linprop_forcing(const sd_linprop *P, double t)
{
    return P->omega == 0.0 || t == P->t0 ? P->sn0 : sd_sin(P->omega * t + P->phase);
}

double sd_linprop_slope(const sd_linprop *P, const double *c, double sn, const double *y)
{
    double f0 = P->A[0] * y[0] + P->A[1] * y[1] + P->bf[0] + P->d[0] * sn;
    double f1 = P->A[2] * y[0] + P->A[3] * y[1] + P->bf[1] + P->d[1] * sn;
    return c[0] * f0 + c[1] * f1;
}

void sd_linprop_abs_bounds(const sd_linprop *P, double tau_max, double *yb)
{
    /* Both components share the decay factors and (A - mu I) z0; the
     * harmonic amplitudes are the field's (P->Hy). */
    double T = tau_max > 0.0 ? tau_max : 0.0, em = 1.0, es = 0.0, az[2];
    if (!P->nilpotent) decay_bounds(P, T, &em, &es);
    mat2_vec(P->Am, P->z0, az);
    for (int j = 0; j < 2; ++j) {
        double lo, hi;
        range_of(P, T, em, es, P->z0[j], az[j], P->b[j], P->Ab[j], P->Hy[j], P->p0[j], &lo, &hi);
        yb[j] = sd_max2(fabs(lo), fabs(hi));
    }
}

double sd_linprop_deriv_bound(const sd_linprop *P, const double *c, int k, const double *yb)
{
    /* c . y^(k) = (c A^k) y + c A^(k-1) b + the harmonic part, the last by
     * its amplitude (omega = 0: constant, folded into the others). */
    const double *Ak = P->Ak[k - 1], *bk = P->Akb[k - 1], *hs = P->Hs[k - 1], *hc = P->Hc[k - 1];
    double M = fabs(c[0] * Ak[0] + c[1] * Ak[2]) * yb[0] + fabs(c[0] * Ak[1] + c[1] * Ak[3]) * yb[1];
    double rb = c[0] * bk[0] + c[1] * bk[1], S = c[0] * hs[0] + c[1] * hs[1];
    if (P->omega == 0.0) {
        M += fabs(rb + S * P->sn0);
    } else {
        double C = c[0] * hc[0] + c[1] * hc[1];
        M += fabs(rb) + sqrt(S * S + C * C);
    }
    return M * (1.0 + 1e-12);
}

double sd_linprop_guard_bound(const sd_linprop *P, int i, int k, const double *yb)
{
    const double *t = P->gbound[i][k - 1];
    double M = t[0] * yb[0] + t[1] * yb[1];
    M += P->omega == 0.0 ? fabs(t[2] + t[3] * P->sn0) : t[2];
    return M * (1.0 + 1e-12);
}
