/* continuation.c — pseudo-arclength continuation of periodic orbits in one
 * parameter with the bifurcations located on the branch and period-doubling
 * branch switching (spurdyn/orbit.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "family_internal.h"
#include "orbit_internal.h"
#include "spurdyn/orbit.h"

#define NMAX (SD_ORBIT_MAX_DIM + 1)

static const char *const bif_names[SD_BIF_TYPE_COUNT] = {"fold", "period-doubling", "neimark-sacker", "grazing",
                                                         "event-change"};

const char *sd_bifurcation_name(int type)
{
    return type >= 0 && type < SD_BIF_TYPE_COUNT ? bif_names[type] : NULL;
}

sd_continuation_options sd_continuation_options_default(void)
{
    return (sd_continuation_options){.ds = 0.01, .ds_min = 1e-7, .ds_max = 0.05,
                                     .max_points = 2000, .pd_depth = 0, .max_branches = 16,
                                     .locate_tol = 1e-10, .graze_tol = 1e-5,
                                     .orbit = sd_orbit_options_default()};
}

typedef struct {
    const sd_family *f;
    const sd_continuation_options *o;
    double param[SD_FAMILY_MAX_PARAMS];
    size_t n, ip;
    double lo, hi;
    sd_continuation_result *res;
    size_t pcap, bcap;
    char why[512];
} cont;

/* ----- the augmented system -------------------------------------------------- */

static sd_orbit_options period_options(const cont *c, int period)
{
    sd_orbit_options oo = c->o->orbit;
    oo.period = period;
    return oo;
}

/* G = P^n(u) - u and J = [M - I | dG/dp] (n x (n + 1)) at z = (u, p); orb
 * gets the orbit data of the map (extremes, events, monodromy). dG/dp by
 * central differences (a one-sided one straddles a grazing within h of the
 * point on one side only, and the tangent then turns the step back). */
static int eval(cont *c, int period, const double *z, double *G, double *J, sd_orbit *orb)
{
    size_t n = c->n;
    sd_orbit_options oo = period_options(c, period);
    double p = z[n], Pu[SD_ORBIT_MAX_DIM], Pp[SD_ORBIT_MAX_DIM], Pm[SD_ORBIT_MAX_DIM];
    c->param[c->ip] = p;
    memset(orb, 0, sizeof *orb);
    int rc = sd_orbit_map(c->f, c->param, z, &oo, Pu, orb->M, orb, c->why, sizeof c->why);
    double h = oo.fd_step * (1.0 + fabs(p));
    if (!rc) c->param[c->ip] = p + h, rc = sd_orbit_map_(c->f, c->param, z, &oo, Pp, NULL, NULL, 0, c->why, sizeof c->why);
    if (!rc) c->param[c->ip] = p - h, rc = sd_orbit_map_(c->f, c->param, z, &oo, Pm, NULL, NULL, 0, c->why, sizeof c->why);
    c->param[c->ip] = p;
    if (rc) return rc;
    for (size_t i = 0; i < n; ++i) {
        G[i] = Pu[i] - z[i];
        for (size_t j = 0; j < n; ++j) J[i * (n + 1) + j] = orb->M[i * n + j] - (i == j);
        J[i * (n + 1) + n] = (Pp[i] - Pm[i]) / (2.0 * h);
    }
    sd_orbit_set_point_(orb, p, period, n, z, Pu);
    return sd_orbit_multipliers(orb->M, n, orb);
}

/* G alone at z (one integration of the map, no tangent equations). */
static int eval_map(cont *c, int period, const double *z, double *G)
{
    size_t n = c->n;
    sd_orbit_options oo = period_options(c, period);
    double Pu[SD_ORBIT_MAX_DIM];
    c->param[c->ip] = z[n];
    int rc = sd_orbit_map_(c->f, c->param, z, &oo, Pu, NULL, NULL, 0, c->why, sizeof c->why);
    for (size_t i = 0; !rc && i < n; ++i) G[i] = Pu[i] - z[i];
    return rc;
}

/* Corrector: chord iterations on {G(z) = 0, t . (z - zp) = 0} from zp
 * with the Jacobian J0 of the previous point (one map integration each,
 * no tangent equations); J is refreshed at the iterate when the residual
 * does not halve. At convergence one full evaluation gives the orbit
 * (monodromy, multipliers, events), its Jacobian Jn and the tangent tn. */
static int correct(cont *c, int period, const double *zp, const double *t, const double *J0, double *z, double *tn,
                   double *Jn, sd_orbit *orb, int *iters)
{
    size_t n = c->n;
    double G[SD_ORBIT_MAX_DIM], J[SD_ORBIT_MAX_DIM * NMAX], b[NMAX], prev = INFINITY;
    memcpy(z, zp, (n + 1) * sizeof(double));
    memcpy(J, J0, n * (n + 1) * sizeof(double));
    const sd_orbit_options *oo = &c->o->orbit;
    int refreshed = 0;
    for (int it = 1; it <= 2 * oo->newton_max; ++it) {
        int rc = eval_map(c, period, z, G);
        if (rc) return rc;
        double s = 0.0;
        for (size_t j = 0; j <= n; ++j) s += t[j] * (z[j] - zp[j]);
        double res = fmax(sd_orbit_inf_norm_(G, n), fabs(s));
        if (!(res < 0.5 * prev) && it > 1) {
            /* Stalled: a Newton step from here. */
            if (refreshed >= 3) break;
            sd_orbit tmp;
            if ((rc = eval(c, period, z, G, J, &tmp))) return rc;
            ++refreshed;
        }
        prev = res;
        if ((rc = sd_orbit_bordered_solve_(J, t, G, s, n + 1, b)))
            return snprintf(c->why, sizeof c->why, "continuation: singular augmented Jacobian"), rc;
        for (size_t j = 0; j <= n; ++j) z[j] += b[j];
        if (!isfinite(sd_orbit_inf_norm_(z, n + 1))) break;
        double scale = 1.0 + sd_orbit_inf_norm_(z, n + 1);
        if (res <= oo->newton_tol * scale && sd_orbit_inf_norm_(b, n + 1) <= oo->newton_tol * scale) {
            *iters = it;
            if ((rc = eval(c, period, z, G, Jn, orb))) return rc;
            /* One Newton step with the exact Jacobian of this evaluation
             * (no integration more): the chord's linear convergence leaves
             * an error ~ |(M - I)^-1| newton_tol, large near a fold. The
             * orbit data stay those of the evaluation, 1e-10 away. */
            s = 0.0;
            for (size_t j = 0; j <= n; ++j) s += t[j] * (z[j] - zp[j]);
            if (!sd_orbit_bordered_solve_(Jn, t, G, s, n + 1, b) && sd_orbit_inf_norm_(b, n + 1) <= 10.0 * oo->newton_tol * scale) {
                for (size_t j = 0; j <= n; ++j) z[j] += b[j];
                memcpy(orb->u, z, n * sizeof(double));
                orb->p = z[n];
            }
            orb->iterations = it;
            return sd_orbit_tangent_(Jn, t, n + 1, tn);
        }
    }
    snprintf(c->why, sizeof c->why, "continuation: corrector did not converge in %d iterations", 2 * oo->newton_max);
    return SD_ERR_BADARG;
}

/* ----- test functions -------------------------------------------------------- */

/* The test function of a fold, a period doubling or (the complex pair of
 * largest modulus, |mu|^2 - 1; NaN without one) a Neimark-Sacker point. */
static double test_value(int type, const sd_orbit *o)
{
    if (type != SD_BIF_NEIMARK_SACKER)
        return sd_orbit_det_shift_(o->M, o->dim, type == SD_BIF_FOLD ? -1.0 : +1.0);
    for (size_t i = 0; i < o->dim; ++i)
        if (o->mu_im[i] != 0.0) return o->mu_re[i] * o->mu_re[i] + o->mu_im[i] * o->mu_im[i] - 1.0;
    return NAN;
}

/* ----- results ------------------------------------------------------------------ */

static int push_point(cont *c, int branch, const sd_orbit *o)
{
    sd_continuation_result *r = c->res;
    sd_branch_point *np = sd_orbit_grow_(r->points, &c->pcap, r->npoints, sizeof *np, 256);
    if (!np) return SD_ERR_NOMEM;
    r->points = np;
    r->points[r->npoints].branch = branch;
    r->points[r->npoints++].orbit = *o;
    return 0;
}

static int push_bif(cont *c, const sd_bifurcation *b)
{
    sd_continuation_result *r = c->res;
    sd_bifurcation *nb = sd_orbit_grow_(r->bifs, &c->bcap, r->nbifs, sizeof *nb, 32);
    if (!nb) return SD_ERR_NOMEM;
    r->bifs = nb;
    r->bifs[r->nbifs++] = *b;
    return 0;
}

static void fault(cont *c, int branch, double p, int rc)
{
    if (c->res->status == SD_OK) {
        c->res->status = rc;
        snprintf(c->res->fault, sizeof c->res->fault, "branch %d ended at p = %.10g: %.400s", branch, p, c->why);
    }
}

/* ----- location on a step -------------------------------------------------------- */

/* Illinois on a smooth test function over sigma in [0, ds]: fa at 0, fb
 * at ds, opposite signs. The located orbit into *out. */
static int locate_smooth(cont *c, int period, int which, const double *z, const double *t, const double *J, double ds,
                         double fa, double fb, sd_orbit *out, double *bracket)
{
    double a = 0.0, b = ds, zs[NMAX], zp[NMAX], tn[NMAX], Jn[SD_ORBIT_MAX_DIM * NMAX], pa = z[c->n], pb = NAN;
    int side = 0;
    sd_orbit os;
    *out = (sd_orbit){0};
    for (int it = 0; it < 200 && b - a > c->o->locate_tol; ++it) {
        double s = (a * fb - b * fa) / (fb - fa);
        if (!(s > a && s < b)) s = 0.5 * (a + b);
        /* The corrected point at arclength s along t from z. */
        for (size_t j = 0; j <= c->n; ++j) zp[j] = z[j] + s * t[j];
        int iters = 0, rc = correct(c, period, zp, t, J, zs, tn, Jn, &os, &iters);
        if (rc) return rc;
        double fs = test_value(which, &os);
        *out = os;
        if (!isfinite(fs)) return SD_ERR_BADARG;
        if (fs == 0.0) {
            a = b = s;
            break;
        }
        if ((fs > 0) == (fa > 0)) {
            a = s, fa = fs, pa = zs[c->n];
            if (side == -1) fb *= 0.5;
            side = -1;
        } else {
            b = s, fb = fs, pb = zs[c->n];
            if (side == 1) fa *= 0.5;
            side = 1;
        }
        /* The p bracket, once both ends are corrected points (not at a fold,
         * where p is stationary along the branch). */
        if (which != SD_BIF_FOLD && isfinite(pb) && fabs(pb - pa) <= c->o->locate_tol) break;
    }
    *bracket = isfinite(pb) ? fabs(pb - pa) : b - a;
    return 0;
}

/* Bisection on the event sequence between the orbits oa (code code_a) and
 * ob: trial orbits shot at fixed p between them (no difference quotient in
 * p, which would straddle the change), started from the linear
 * interpolation of the two section points. out_lo: the last orbit with
 * the start's sequence, out_hi the first with the other (or ob). */
static int locate_events(cont *c, int period, unsigned long long code_a, const sd_orbit *oa, const sd_orbit *ob,
                         sd_orbit *out_lo, sd_orbit *out_hi, double *bracket)
{
    size_t n = c->n;
    sd_orbit_options oo = period_options(c, period);
    double u[SD_ORBIT_MAX_DIM];
    char why[512];
    sd_orbit os;
    *out_lo = *oa, *out_hi = *ob;
    int moved[2] = {0, 0};
    double pa = oa->p, pb = ob->p;
    for (int it = 0; it < 200 && fabs(pb - pa) > c->o->locate_tol; ++it) {
        double pm = 0.5 * (pa + pb), w = (pm - oa->p) / (ob->p - oa->p);
        for (size_t j = 0; j < n; ++j) u[j] = (1.0 - w) * out_lo->u[j] + w * out_hi->u[j];
        c->param[c->ip] = pm;
        /* An orbit far from the interpolated guess is another (coexisting)
         * orbit, not the branch: it counts as the far side. */
        double gap = 0.0, span = 0.0;
        int ok = !sd_orbit_shoot_chord_(c->f, c->param, c->ip, u, w < 0.5 ? out_lo->M : out_hi->M, &oo, 1, &os, why,
                                        sizeof why);
        for (size_t j = 0; ok && j < n; ++j)
            gap = fmax(gap, fabs(os.u[j] - u[j])), span = fmax(span, fabs(out_hi->u[j] - out_lo->u[j]));
        ok = ok && gap <= span + 1e3 * oo.newton_tol;
        if (ok && os.event_code == code_a) pa = pm, *out_lo = os, moved[0] = 1;
        else {
            pb = pm;
            if (ok) *out_hi = os, moved[1] = 1;
        }
    }
    /* The bisection's orbits carry a neighbour's monodromy: the two kept
     * are completed (their own M, multipliers, exact guard approach). */
    sd_orbit *ends[2] = {out_lo, out_hi};
    for (int e = 0; e < 2; ++e) {
        if (!moved[e]) continue;
        c->param[c->ip] = ends[e]->p;
        os = *ends[e];
        double ue[SD_ORBIT_MAX_DIM];
        memcpy(ue, ends[e]->u, n * sizeof(double));
        if (!sd_orbit_complete_(c->f, c->param, c->ip, ue, &oo, &os, why, sizeof why)) *ends[e] = os;
    }
    c->param[c->ip] = out_lo->p;
    *bracket = fabs(pb - pa);
    return 0;
}

/* ----- one branch ------------------------------------------------------------------ */

static int run_branch(cont *c, int branch, int period, const double *z0, const double *t0, const double *J0,
                      const sd_orbit *o0, int depth);

/* The eigenvector of M for the real multiplier closest to -1. */
static void pd_vector(const sd_orbit *o, double *v)
{
    size_t n = o->dim;
    double A[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM], x[SD_ORBIT_MAX_DIM];
    for (size_t i = 0; i < n; ++i) v[i] = 1.0 / sqrt((double)n) * (i % 2 ? -1.0 : 1.0) + 0.1 * (double)i;
    /* Inverse iteration on M + (1 + 1e-8) I. */
    for (int it = 0; it < 4; ++it) {
        for (size_t i = 0; i < n * n; ++i) A[i] = o->M[i] + ((i % (n + 1)) == 0 ? 1.0 + 1e-8 : 0.0);
        memcpy(x, v, n * sizeof(double));
        if (sd_orbit_solve_(A, x, n)) break;
        double norm = 0.0;
        for (size_t i = 0; i < n; ++i) norm += x[i] * x[i];
        norm = sqrt(norm);
        for (size_t i = 0; i < n; ++i) v[i] = x[i] / norm;
    }
}

/* Starts the period-2n branch at a located period doubling. */
static int switch_branch(cont *c, int period, const sd_orbit *pd, int depth, int *child)
{
    *child = -1;
    if (c->res->nbranches >= c->o->max_branches) return 0;
    size_t n = c->n;
    double v[SD_ORBIT_MAX_DIM];
    pd_vector(pd, v);
    sd_orbit_options oo = period_options(c, 2 * period);
    for (int attempt = 0; attempt < 8; ++attempt) {
        /* Both sides of p*, growing offsets: the doubled orbit lives on one
         * side, with an amplitude ~ sqrt(|p - p*|). */
        double dp = (attempt % 2 ? -1.0 : 1.0) * 1e-4 * pow(4.0, attempt / 2) * (1.0 + fabs(pd->p));
        double h = sqrt(fabs(dp)) * (1.0 + sd_orbit_inf_norm_(pd->u, n));
        double u[SD_ORBIT_MAX_DIM];
        for (size_t i = 0; i < n; ++i) u[i] = pd->u[i] + h * v[i];
        c->param[c->ip] = pd->p + dp;
        if (c->param[c->ip] < c->lo || c->param[c->ip] > c->hi) continue;
        sd_orbit o2;
        char why[512];
        if (sd_orbit_shoot(c->f, c->param, c->ip, u, &oo, &o2, why, sizeof why)) continue;
        /* A genuine period-2n orbit: not a fixed point of P^n. */
        sd_orbit_options o1 = period_options(c, period);
        double Pu[SD_ORBIT_MAX_DIM], d[SD_ORBIT_MAX_DIM];
        if (sd_orbit_map(c->f, c->param, o2.u, &o1, Pu, NULL, NULL, why, sizeof why)) continue;
        for (size_t i = 0; i < n; ++i) d[i] = Pu[i] - o2.u[i];
        if (sd_orbit_inf_norm_(d, n) < 1e3 * o1.newton_tol * (1.0 + sd_orbit_inf_norm_(o2.u, n))) continue;
        /* Tangent away from p*. */
        double z[NMAX], t[NMAX], G[SD_ORBIT_MAX_DIM], J[SD_ORBIT_MAX_DIM * NMAX], tp[NMAX] = {0};
        memcpy(z, o2.u, n * sizeof(double));
        z[n] = o2.p;
        tp[n] = dp > 0 ? 1.0 : -1.0;
        sd_orbit oe;
        if (eval(c, 2 * period, z, G, J, &oe) || sd_orbit_tangent_(J, tp, n + 1, t)) continue;
        *child = c->res->nbranches++;
        return run_branch(c, *child, 2 * period, z, t, J, &oe, depth - 1);
    }
    return 0;
}

static int record_bif(cont *c, int type, int branch, const sd_orbit *o, double bracket, int period, int depth)
{
    sd_bifurcation b = {.type = type, .branch = branch, .orbit = *o, .bracket = bracket, .child = -1,
                        .mu_re = NAN, .mu_im = NAN};
    /* The critical multiplier: the one nearest +1, -1 or the circle. */
    double best = INFINITY;
    for (size_t i = 0; type <= SD_BIF_NEIMARK_SACKER && i < o->dim; ++i) {
        double d = sd_orbit_critical_distance_(type, o->mu_re[i], o->mu_im[i]);
        if (d < best) best = d, b.mu_re = o->mu_re[i], b.mu_im = fabs(o->mu_im[i]);
    }
    size_t k = c->res->nbifs;
    int rc = push_bif(c, &b);
    if (!rc && type == SD_BIF_PERIOD_DOUBLING && depth > 0) {
        int child;
        rc = switch_branch(c, period, o, depth, &child);
        c->res->bifs[k].child = child;
    }
    return rc;
}

/* Bifurcations between the points (z, oz) and (z1, o1) of a step ds. */
static void locate_graze_end(cont *c, int period, const double *z, const double *t, const sd_orbit *oz,
                             double sigma_fail, double slope, sd_orbit *lo, double *bracket);

static int detect(cont *c, int branch, int period, const double *z, const double *t, const double *J, double ds,
                  const sd_orbit *oz, const sd_orbit *o1, int depth, double slope)
{
    for (int w = SD_BIF_FOLD; w <= SD_BIF_NEIMARK_SACKER; ++w) {
        double fa = test_value(w, oz), fb = test_value(w, o1);
        if (!isfinite(fa) || !isfinite(fb) || (fa > 0) == (fb > 0) || fa == 0.0) continue;
        sd_orbit loc;
        double bracket;
        if (locate_smooth(c, period, w, z, t, J, ds, fa, fb, &loc, &bracket)) continue;
        /* The sign may change by a jump of M (a nonsmooth point between the
         * two orbits: a kink of the branch, not a multiplier through +-1 or
         * the circle); then the located orbit has no critical multiplier,
         * and the jump is an event change (recorded below if the sequence
         * changed, else here). */
        double crit = INFINITY;
        for (size_t i = 0; i < loc.dim; ++i)
            crit = fmin(crit, sd_orbit_critical_distance_(w, loc.mu_re[i], loc.mu_im[i]));
        int rc;
        if (crit <= 1e-6) rc = record_bif(c, w, branch, &loc, bracket, period, depth);
        else if (oz->event_code == o1->event_code) rc = record_bif(c, SD_BIF_EVENT_CHANGE, branch, &loc, bracket, period, 0);
        else rc = 0;
        if (rc) return rc;
    }
    if (oz->event_code != o1->event_code) {
        sd_orbit lo, hi;
        double bracket;
        /* An unfired guard closing in on zero (its approach rising along the
         * branch toward 0 within the step): the change is a grazing, located
         * on the smooth approach. */
        if (isfinite(oz->approach) && slope > 0 && -oz->approach / slope < 2.0 * ds) {
            locate_graze_end(c, period, z, t, oz, ds, slope, &lo, &bracket);
            if (fabs(lo.approach) < c->o->graze_tol)
                return record_bif(c, SD_BIF_GRAZING, branch, &lo, bracket, period, 0);
        }
        locate_events(c, period, oz->event_code, oz, o1, &lo, &hi, &bracket);
        /* Grazing: a guard that does not fire on one side comes within
         * graze_tol of firing, or a crossing's speed tends to zero. */
        double tol = c->o->graze_tol;
        int graze = (isfinite(lo.approach) && fabs(lo.approach) < tol) || (isfinite(hi.approach) && fabs(hi.approach) < tol) ||
                    lo.min_crossing_speed < tol || hi.min_crossing_speed < tol;
        int rc = record_bif(c, graze ? SD_BIF_GRAZING : SD_BIF_EVENT_CHANGE, branch, &lo, bracket, period, 0);
        if (rc) return rc;
    }
    return 0;
}

/* The branch cannot be corrected past sigma_fail while the guard approach
 * of the last point oz tends to zero: a grazing. The approach is smooth on
 * the near side (an orbit without the new crossing), so a secant on it,
 * safeguarded by bisection against values where no such orbit exists,
 * locates the tangency. The trial orbits are shot at fixed p (the branch
 * is no fold there): the corrector's dG/dp would straddle the grazing
 * within its difference step. slope: d(approach)/d(sigma) at oz. */
static void locate_graze_end(cont *c, int period, const double *z, const double *t, const sd_orbit *oz,
                             double sigma_fail, double slope, sd_orbit *lo, double *bracket)
{
    size_t n = c->n;
    /* b is where the step failed, not a verified far end: the failure may
     * come from the difference quotient straddling the grazing, so the
     * secant may step beyond b until a trial fails there. */
    double a = 0.0, fa = oz->approach, b = sigma_fail, u[SD_ORBIT_MAX_DIM];
    int b_known = 0;
    sd_orbit_options oo = period_options(c, period);
    sd_orbit os;
    char why[512];
    *lo = *oz;
    /* Done also when the approach is zero to rounding: beyond, the secant
     * only meets orbits that cross by less than the approach's own error. */
    for (int it = 0; it < 200 && fa < -0.01 * c->o->locate_tol && (!b_known || fabs(t[n]) * (b - a) > 0.1 * c->o->locate_tol); ++it) {
        double s = slope > 0 ? a - fa / slope : 0.5 * (a + b);
        if (!(s > a) || (b_known && !(s < b)) || !isfinite(s)) s = 0.5 * (a + b);
        /* From the last orbit short of the tangency, not the tangent line
         * from z: the branch bends away from the line, and a guess across
         * the switching surface converges slowly or not at all. */
        for (size_t j = 0; j < n; ++j) u[j] = lo->u[j] + (s - a) * t[j];
        c->param[c->ip] = z[n] + s * t[n];
        /* Full Newton: chord iterations may land on the coexisting orbit
         * with the new crossing, which exists within ~1e-6 of the tangency. */
        if (!sd_orbit_shoot(c->f, c->param, c->ip, u, &oo, &os, why, sizeof why) && os.event_code == oz->event_code &&
            os.approach < 0.0) {
            slope = (os.approach - fa) / (s - a);
            a = s, fa = os.approach, *lo = os;
            if (!b_known && b <= a) b = 2.0 * a;
        } else {
            b = s, b_known = 1;
        }
    }
    c->param[c->ip] = lo->p;
    *bracket = fabs(t[n]) * (b - a);
    /* Stopped on a zero approach: the secant's distance to the tangency. */
    if (!(fa < -0.01 * c->o->locate_tol)) *bracket = slope > 0 ? fabs(t[n]) * fabs(fa / slope) : 0.0;
}

/* After a grazing at orbit g: the orbit with the new event sequence just
 * beyond it, by shooting at p + delta; its tangent heads the same way. */
static int jump_across(cont *c, int period, const sd_orbit *g, const double *t, double *z1, double *t1, double *J1,
                       sd_orbit *o1)
{
    /* At a grazing the orbit beyond has the new sequence; at a kink without
     * one it may keep the old one, but then it must lie beyond in p. */
    size_t n = c->n;
    sd_orbit_options oo = period_options(c, period);
    double dir = t[n] >= 0 ? 1.0 : -1.0;
    for (double d = 1e-7; d <= 1.1e-3; d *= 10.0) {
        c->param[c->ip] = g->p + dir * d * (1.0 + fabs(g->p));
        if (c->param[c->ip] < c->lo || c->param[c->ip] > c->hi) break;
        sd_orbit os;
        char why[512];
        if (sd_orbit_shoot_chord_(c->f, c->param, c->ip, g->u, g->M, &oo, 1, &os, why, sizeof why)) continue;
        if (os.event_code == g->event_code && d < 1e-5) continue;
        double G[SD_ORBIT_MAX_DIM];
        memcpy(z1, os.u, n * sizeof(double));
        z1[n] = os.p;
        if (eval(c, period, z1, G, J1, o1) || sd_orbit_tangent_(J1, t, n + 1, t1)) continue;
        if ((t1[n] >= 0) != (dir > 0)) {
            for (size_t j = 0; j <= n; ++j) t1[j] = -t1[j];
        }
        o1->iterations = os.iterations;
        return 0;
    }
    return SD_ERR_BADARG;
}

static int run_branch(cont *c, int branch, int period, const double *z0, const double *t0, const double *J0,
                      const sd_orbit *o0, int depth)
{
    size_t n = c->n;
    double z[NMAX], t[NMAX], z1[NMAX], t1[NMAX], J[SD_ORBIT_MAX_DIM * NMAX], J1[SD_ORBIT_MAX_DIM * NMAX];
    memcpy(z, z0, (n + 1) * sizeof(double));
    memcpy(t, t0, (n + 1) * sizeof(double));
    memcpy(J, J0, n * (n + 1) * sizeof(double));
    sd_orbit oz = *o0, o1;
    int rc = push_point(c, branch, &oz);
    double ds = c->o->ds, slope = NAN, first_fail = NAN;
    const double p_start = c->o->from, span = fabs(c->o->to - c->o->from);
    for (long k = 1; !rc && k < c->o->max_points;) {
        double zp[NMAX];
        for (size_t j = 0; j <= n; ++j) zp[j] = z[j] + ds * t[j];
        int iters = 0;
        int crc = correct(c, period, zp, t, J, z1, t1, J1, &o1, &iters);
        double dot = 0.0;
        for (size_t j = 0; !crc && j <= n; ++j) dot += t[j] * t1[j];
        /* A changed event sequence may come with a kink of the branch: the
         * step is accepted and the change located in detect(). */
        int kink = !crc && o1.event_code != oz.event_code;
        if (crc || (dot < 0.9 && !kink)) {
            /* Failed, or the branch turned by more than ~25 degrees in one
             * smooth step: a smaller step. */
            if (!isfinite(first_fail)) first_fail = ds;
            ds *= 0.5;
            if (ds >= c->o->ds_min) continue;
            /* No step succeeds. Near a tangency of a guard that does not
             * fire (the map is singular there), this is a grazing: locate
             * it and go on with the orbit beyond, if there is one. */
            /* Else a kink without a tangency: the map is not differentiable
             * here (e.g. an impact whose velocity passes zero). The orbit
             * beyond, if any, continues the branch; the point is kept as an
             * event change. */
            int graze = isfinite(oz.approach) && fabs(oz.approach) < c->o->graze_tol;
            sd_orbit g = oz;
            double bracket;
            if (graze) {
                locate_graze_end(c, period, z, t, &oz, first_fail, slope, &g, &bracket);
                if ((rc = record_bif(c, SD_BIF_GRAZING, branch, &g, bracket, period, 0))) break;
            }
            if (jump_across(c, period, &g, t, z1, t1, J1, &o1)) {
                snprintf(c->why, sizeof c->why, "%s",
                         graze ? "no orbit beyond the grazing"
                         : crc ? "no orbit beyond this point"
                               : "the branch turns too sharply (step below ds_min)");
                fault(c, branch, z[n], crc ? crc : SD_ERR_BADARG);
                return 0;
            }
            if (!graze && (rc = record_bif(c, SD_BIF_EVENT_CHANGE, branch, &g, fabs(o1.p - g.p), period, 0)))
                break;
            if ((rc = push_point(c, branch, &o1))) break;
            memcpy(z, z1, sizeof z), memcpy(t, t1, sizeof t), memcpy(J, J1, sizeof J);
            oz = o1, ds = c->o->ds, slope = NAN, first_fail = NAN;
            ++k;
            continue;
        }
        if (z1[n] < c->lo || z1[n] > c->hi) break;
        if ((rc = detect(c, branch, period, z, t, J, ds, &oz, &o1, depth, slope))) break;
        if ((rc = push_point(c, branch, &o1))) break;
        if (c->o->stop && c->o->stop(c->o->stop_ctx, &o1)) break;
        slope = (o1.event_code == oz.event_code && isfinite(o1.approach) && isfinite(oz.approach))
                    ? (o1.approach - oz.approach) / ds
                    : NAN;
        memcpy(z, z1, sizeof z);
        memcpy(t, t1, sizeof t);
        memcpy(J, J1, sizeof J);
        oz = o1;
        ++k;
        first_fail = NAN;
        /* Chord iterations (one map each; Newton's 3 and 8 were full
         * evaluations with the tangent equations). */
        if (iters <= 6) ds = fmin(1.5 * ds, c->o->ds_max);
        else if (iters >= 12) ds /= 1.5;
        if (branch == 0 && c->o->on_progress && span > 0)
            c->o->on_progress(c->o->ctx, fmin(1.0, fabs(z[n] - p_start) / span));
    }
    return rc;
}

int sd_orbit_continue(const sd_family *f, const double *base, const double *u0, const sd_continuation_options *o,
                      sd_continuation_result **out, char *err, size_t errlen)
{
    *out = NULL;
    if (sd_orbit_check_(f, &o->orbit, err, errlen)) return SD_FAMILY_ERR_ARG;
    if (o->param >= f->nparams || f->nparams > SD_FAMILY_MAX_PARAMS)
        FAIL("continuation.param = %zu (allowed: 0 .. %zu)", o->param, f->nparams - 1);
    if (!isfinite(o->from) || !isfinite(o->to) || o->from == o->to)
        FAIL("continuation: from = %g, to = %g (allowed: finite, different)", o->from, o->to);
    if (!(o->ds_min > 0) || !(o->ds >= o->ds_min) || !(o->ds_max >= o->ds) || !isfinite(o->ds_max))
        FAIL("continuation: ds_min = %g, ds = %g, ds_max = %g (allowed: 0 < ds_min <= ds <= ds_max)",
             o->ds_min, o->ds, o->ds_max);
    if (o->max_points < 2 || o->max_points > 10000000L)
        FAIL("continuation.max_points = %ld (allowed: integer in [2, 10000000])", o->max_points);
    if (o->pd_depth < 0 || o->pd_depth > 12 || o->max_branches < 1)
        FAIL("continuation: pd_depth = %d (allowed 0 .. 12), max_branches = %d (allowed >= 1)", o->pd_depth,
             o->max_branches);
    if (!(o->locate_tol > 0) || !(o->graze_tol > 0))
        FAIL("continuation: locate_tol and graze_tol must be > 0");
    cont c = {.f = f, .o = o, .n = f->dim, .ip = o->param,
              .lo = fmin(o->from, o->to), .hi = fmax(o->from, o->to)};
    if (o->lo != o->hi) {
        if (!(o->lo < o->hi) || o->from < o->lo || o->from > o->hi)
            FAIL("continuation: [lo, hi] = [%g, %g] must contain from = %g", o->lo, o->hi, o->from);
        c.lo = o->lo, c.hi = o->hi;
    }
    memcpy(c.param, base, f->nparams * sizeof(double));
    c.param[c.ip] = o->from;
    sd_orbit o0;
    if (sd_orbit_shoot(f, c.param, c.ip, u0, &o->orbit, &o0, c.why, sizeof c.why))
        FAIL("no period-%d orbit found from the start state at p = %.10g: %s", o->orbit.period, o->from,
             c.why);
    if (!(c.res = calloc(1, sizeof *c.res))) return snprintf(err, errlen, "out of memory"), SD_FAMILY_ERR_NOMEM;
    size_t n = c.n;
    double z[NMAX], t[NMAX], tp[NMAX] = {0}, G[SD_ORBIT_MAX_DIM], J[SD_ORBIT_MAX_DIM * NMAX];
    memcpy(z, o0.u, n * sizeof(double));
    z[n] = o->from;
    tp[n] = o->to > o->from ? 1.0 : -1.0;
    sd_orbit oe;
    int rc = eval(&c, o->orbit.period, z, G, J, &oe);
    if (!rc) rc = sd_orbit_tangent_(J, tp, n + 1, t);
    if (rc) {
        snprintf(err, errlen, "no tangent at the start (p = %.10g): %s", o->from, c.why);
        sd_continuation_result_free(c.res);
        return SD_FAMILY_ERR_ARG;
    }
    oe.iterations = o0.iterations;
    c.res->nbranches = 1;
    rc = run_branch(&c, 0, o->orbit.period, z, t, J, &oe, o->pd_depth);
    if (o->on_progress) o->on_progress(o->ctx, 1.0);
    *out = c.res;
    if (rc == SD_ERR_NOMEM) return snprintf(err, errlen, "out of memory"), SD_FAMILY_ERR_NOMEM;
    return SD_FAMILY_OK;
}

void sd_continuation_result_free(sd_continuation_result *r)
{
    if (!r) return;
    free(r->points);
    free(r->bifs);
    free(r);
}

int sd_continuation_result_append(sd_continuation_result *dst, const sd_continuation_result *src)
{
    sd_branch_point *np = realloc(dst->points, (dst->npoints + src->npoints + 1) * sizeof *np);
    if (!np) return SD_ERR_NOMEM;
    dst->points = np;
    sd_bifurcation *nb = realloc(dst->bifs, (dst->nbifs + src->nbifs + 1) * sizeof *nb);
    if (!nb) return SD_ERR_NOMEM;
    dst->bifs = nb;
    int off = dst->nbranches;
    for (size_t i = 0; i < src->npoints; ++i) {
        dst->points[dst->npoints] = src->points[i];
        dst->points[dst->npoints++].branch += off;
    }
    for (size_t i = 0; i < src->nbifs; ++i) {
        sd_bifurcation b = src->bifs[i];
        b.branch += off;
        if (b.child >= 0) b.child += off;
        dst->bifs[dst->nbifs++] = b;
    }
    dst->nbranches += src->nbranches;
    if (dst->status == SD_OK && src->status != SD_OK) {
        dst->status = src->status;
        if (off) snprintf(dst->fault, sizeof dst->fault, "%.400s (branch numbers +%d in the merged result)", src->fault, off);
        else snprintf(dst->fault, sizeof dst->fault, "%s", src->fault);
    }
    return 0;
}
