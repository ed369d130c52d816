/* tooth.c — beam energies of one tooth for the potential-energy stiffness.
 *
 * The tooth is a cantilever loaded by the normal force F at the contact.
 * With T the total section thickness, m the bending moment per unit force
 * and w the length element, the compliances per unit width times E are
 *   bending  ∫ 12 m² / T³,  shear  ∫ 2.4 (1 + nu) cos² a1 / T,
 *   axial    ∫ sin² a1 / T
 * (shear: 1.2 F_b² / (G A) with G = E / (2 (1 + nu))). On the involute
 * (Tian's parameter alpha) T = h_x + h_e, h_x = r_b D(alpha),
 * D = sin(alpha) + (a2 - alpha) cos(alpha), w = r_b (a2 - alpha) cos(alpha)
 * d alpha and m = r_b {1 + cos a1 [(a2 - alpha) sin(alpha) - cos(alpha)]};
 * healthy h_e = h_x gives Tian's integrands. Below the base chord the
 * segment tapers linearly to the root chord; there m = r_b (1 - cos a1
 * cos a2) + cos(a1) y at depth y below the base chord (docs/MODEL.md 3.1).
 * Faults cut the loaded-side half thickness h_e (docs/MODEL.md 3.5); the
 * quadrature is split where the cut switches on or off so that each piece
 * stays analytic and the 64-point rule exact to rounding. */
#include "tooth.h"

#include "../util/phase.h"

#include <math.h>
#include <stdlib.h>

enum { MAX_PIECES = 12 };

double sd_tooth_half_thickness(double a2, double alpha)
{
    return sin(alpha) + (a2 - alpha) * cos(alpha);
}

/* Loaded-side half thickness of a section of healthy half thickness h. */
static double cut_half(const sd_tooth_cut *c, double h, double pit)
{
    return fmin(h - pit, c->hq);
}

static double pit_at(const sd_tooth_cut *c, double rb, double a2, double alpha)
{
    if (!c || !(c->pit_depth > 0.0) || !(c->pit_lo < c->pit_hi)) return 0.0;
    double d = a2 - alpha, s = 0.5 * rb * d * d; /* involute arc length from the base circle */
    return s > c->pit_lo && s < c->pit_hi ? c->pit_depth : 0.0;
}

/* alpha in [l, r] with D(alpha) = target on a branch where D is monotone;
 * NAN when there is none strictly inside. */
static double crossing(double a2, double l, double r, double target)
{
    if (!(r > l)) return NAN;
    double fl = sd_tooth_half_thickness(a2, l) - target, fr = sd_tooth_half_thickness(a2, r) - target;
    if (!(fl * fr < 0.0)) return NAN;
    for (int i = 0; i < 200 && r - l > 1e-17; ++i) {
        double m = 0.5 * (l + r), fm = sd_tooth_half_thickness(a2, m) - target;
        if ((fm < 0.0) == (fl < 0.0)) {
            l = m;
            fl = fm;
        } else {
            r = m;
        }
    }
    return 0.5 * (l + r);
}

static void add_point(double *p, int *n, double x, double lo, double hi)
{
    if (isfinite(x) && x > lo && x < hi && *n < MAX_PIECES - 1) p[(*n)++] = x;
}

/* Involute part over [-a1, alpha_hi], split at the cut's switching points. */
static void involute(const sd_tooth_beam *b, const sd_tooth_cut *c, const gsl_integration_glfixed_table *t,
                     double out[3])
{
    const double a1 = b->a1, a2 = b->a2, rb = b->rb, lo = -a1, hi = b->alpha_hi;
    double pts[MAX_PIECES + 1];
    int n = 0;
    pts[n++] = lo;
    if (c) {
        /* D rises on alpha < 0 and falls on alpha > 0 (dD/dalpha = -(a2 - alpha) sin alpha) */
        double targets[2] = {c->hq / rb, (c->hq + c->pit_depth) / rb};
        for (int k = 0; k < 2; ++k) {
            add_point(pts, &n, crossing(a2, lo, fmin(0.0, hi), targets[k]), lo, hi);
            add_point(pts, &n, crossing(a2, fmax(0.0, lo), hi, targets[k]), lo, hi);
        }
        if (c->pit_depth > 0.0 && c->pit_lo < c->pit_hi) {
            add_point(pts, &n, a2 - sqrt(2.0 * fmax(c->pit_lo, 0.0) / rb), lo, hi);
            add_point(pts, &n, a2 - sqrt(2.0 * c->pit_hi / rb), lo, hi);
        }
        add_point(pts, &n, 0.0, lo, hi);
        qsort(pts + 1, (size_t)(n - 1), sizeof *pts, sd_cmp_double);
    }
    pts[n++] = hi;
    const double c1 = cos(a1), s1 = sin(a1), sh = 2.4 * (1.0 + b->nu) * c1 * c1, ax = s1 * s1;
    out[0] = out[1] = out[2] = 0.0;
    for (int j = 0; j + 1 < n; ++j) {
        if (!(pts[j + 1] > pts[j])) continue;
        for (size_t i = 0; i < t->n; ++i) {
            double a, wq;
            gsl_integration_glfixed_point(pts[j], pts[j + 1], i, &a, &wq, t);
            double ca = cos(a), d = a2 - a, D = sin(a) + d * ca;
            double T = c ? D + cut_half(c, rb * D, pit_at(c, rb, a2, a)) / rb : 2.0 * D;
            double lever = 1.0 + c1 * (d * sin(a) - ca), w = wq * d * ca;
            out[0] += w * 12.0 * lever * lever / (T * T * T);
            out[1] += w * sh / T;
            out[2] += w * ax / T;
        }
    }
}

/* Root-to-base segment, y from the base chord (0) to the root chord. */
static void segment(const sd_tooth_beam *b, const sd_tooth_cut *c, const gsl_integration_glfixed_table *t,
                    double out[3])
{
    out[0] = out[1] = out[2] = 0.0;
    const double L = b->seg_len;
    if (!(L > 0.0)) return;
    const double slope = (b->h_root - b->h_base) / L;
    double pts[3] = {0.0, L, L};
    int n = 2;
    if (c && slope != 0.0) {
        double y = (c->hq - b->h_base) / slope;
        if (y > 0.0 && y < L) {
            pts[1] = y;
            n = 3;
        }
    }
    const double c1 = cos(b->a1), s1 = sin(b->a1), m0 = b->rb * (1.0 - c1 * cos(b->a2));
    const double sh = 2.4 * (1.0 + b->nu) * c1 * c1, ax = s1 * s1;
    for (int j = 0; j + 1 < n; ++j) {
        for (size_t i = 0; i < t->n; ++i) {
            double y, w;
            gsl_integration_glfixed_point(pts[j], pts[j + 1], i, &y, &w, t);
            double h = b->h_base + slope * y, T = c ? h + cut_half(c, h, 0.0) : 2.0 * h, m = m0 + c1 * y;
            out[0] += w * 12.0 * m * m / (T * T * T);
            out[1] += w * sh / T;
            out[2] += w * ax / T;
        }
    }
}

void sd_tooth_energy(const sd_tooth_beam *b, const sd_tooth_cut *cut, const gsl_integration_glfixed_table *t,
                     double inv[3], double seg[3])
{
    double s[3];
    involute(b, cut, t, inv);
    segment(b, cut, t, s);
    for (int k = 0; k < 3; ++k) {
        inv[k] += s[k];
        if (seg) seg[k] = s[k];
    }
}
