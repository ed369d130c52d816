/* continuation2.c — two-parameter continuation of fold, period-doubling
 * and grazing curves of periodic orbits, with the codimension-two points
 * on them located (spurdyn/orbit.h, sd_orbit_continue2). The grazing
 * curves run on the family with the touched guard disarmed
 * (guard_mask.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "family_internal.h"
#include "guard_mask.h"
#include "orbit_internal.h"
#include "spurdyn/orbit.h"

#define ZMAX (SD_ORBIT_MAX_DIM + 3)
#define NG_MAX 32

static const char *const codim2_names[SD_CODIM2_TYPE_COUNT] = {
    "cusp",         "fold-flip",          "resonance-1:1",  "resonance-1:2", "fold-grazing",
    "flip-grazing", "degenerate-grazing", "double-grazing", "event-change"};

const char *sd_codim2_name(int type)
{
    return type >= 0 && type < SD_CODIM2_TYPE_COUNT ? codim2_names[type] : NULL;
}

sd_curve_options sd_curve_options_default(void)
{
    return (sd_curve_options){.param = 0, .param2 = 1,
                              .ds = 0.01, .ds_min = 1e-6, .ds_max = 0.05,
                              .max_points = 1000, .locate_tol = 1e-9, .graze_tol = 1e-5,
                              .orbit = sd_orbit_options_default()};
}

/* A point with what the codim-2 tests need beside the public record. */
typedef struct {
    sd_curve_point p;
    double curv;                /* grazing: d^2/dt^2 (a g_k) at the tangency */
    double other;               /* grazing: max of a g_k away from the tangency */
} cpt;

typedef struct {
    const sd_family *f;
    sd_family mf;               /* grazing: f with the touched guard disarmed */
    sd_guard_mask mctx;
    const sd_curve_options *o;
    int type, period, curve, guard;
    size_t n, N;                /* state dimension; unknowns (n + 2, grazing n + 3) */
    double param[SD_FAMILY_MAX_PARAMS];
    char why[512];
    sd_curve_result *res;
    size_t pcap, scap;
} c2;

/* ----- small linear algebra ---------------------------------------------------- */

/* tr adj(M + s I) = sum of the principal (n-1)-minors: zero when a second
 * multiplier sits at -s beside the one det(M + s I) = 0 puts there. */
static double adj_trace_shift(const double *M, size_t n, double s)
{
    if (n == 1) return 1.0;
    double sum = 0.0, a[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM];
    for (size_t k = 0; k < n; ++k) {
        size_t m = 0;
        for (size_t i = 0; i < n; ++i)
            for (size_t j = 0; i != k && j < n; ++j)
                if (j != k) a[m++] = M[i * n + j] + (i == j ? s : 0.0);
        sum += sd_orbit_det_(a, n - 1);
    }
    return sum;
}

static double norm2(const double *v, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; ++i) s += v[i] * v[i];
    return sqrt(s);
}

/* ----- the grazing guard along the disarmed flow -------------------------------- */

typedef struct {
    const sd_guard_masked *m;
    size_t k, dim;
    double tg, T, window;       /* samples within `window` of tg (mod T) are skipped */
    double best, t_best;
    double y[SD_ORBIT_MAX_DIM], g[NG_MAX];
    int dir[NG_MAX];
} sampler;

static double armed_guard(const sd_guard_masked *m, size_t k, double t, const double *y, double *g, int *dir,
                          int *armed)
{
    m->sys.guards(t, y, g, dir, m->sys.params);
    *armed = dir[k];
    return dir[k] ? dir[k] * g[k] : -INFINITY;
}

static int sample_step(void *ctx, const sd_solver *s, double t0, double t1)
{
    sampler *sp = ctx;
    const int m = 16;
    for (int j = 0; j <= m; ++j) {
        double t = t0 + (t1 - t0) * (double)j / m, d = fabs(t - sp->tg);
        if (sp->window > 0 && fmin(d, sp->T - d) < sp->window) continue;
        sd_solver_dense(s, t, sp->y);
        int armed;
        double a = armed_guard(sp->m, sp->k, t, sp->y, sp->g, sp->dir, &armed);
        if (a > sp->best) sp->best = a, sp->t_best = t;
    }
    return 0;
}

/* Max of a g_k over samples of the disarmed orbit from u, away from tg;
 * *t_at where. */
static int guard_max(c2 *c, const double *u, double tg, double window, double *best, double *t_at)
{
    sd_family_run_options ro = sd_family_run_options_default();
    sd_family_held it;
    int rc = sd_family_instance_make_(&c->mf, c->param, u, &ro, &it, c->why, sizeof c->why);
    if (rc) return rc;
    double T = (double)c->period * it.in.period;
    sampler sp = {.m = it.storage, .k = (size_t)c->guard, .tg = tg, .T = T, .window = window * T,
                  .best = -INFINITY, .t_best = NAN};
    sd_observer obs = {sample_step, NULL, &sp};
    sd_solver *s = it.in.sys.nguards <= NG_MAX ? sd_solver_alloc(&it.in.sys, &c->o->orbit.solver) : NULL;
    rc = s ? sd_solver_reset(s, 0.0, u) : SD_ERR_NOMEM;
    if (!rc) rc = sd_solver_advance(s, sp.T, &obs);
    if (rc) snprintf(c->why, sizeof c->why, "%s integrating the disarmed orbit", sd_status_string(rc));
    sd_solver_free(s);
    sd_family_instance_free_(&c->mf, &it);
    *best = sp.best, *t_at = sp.t_best;
    return rc;
}

/* a g_k and its rate d/dt along the flow (a central difference along
 * (1, f): the tangency condition needs it, not the trajectory's curvature). */
static int guard_and_rate(c2 *c, const sd_guard_masked *m, double t, const double *y, double T, double *a, double *rate)
{
    double g[NG_MAX], f[SD_ORBIT_MAX_DIM], yp[SD_ORBIT_MAX_DIM];
    int dir[NG_MAX], armed;
    size_t n = c->n, k = (size_t)c->guard;
    *a = armed_guard(m, k, t, y, g, dir, &armed);
    if (!armed) {
        snprintf(c->why, sizeof c->why, "guard %zu is not armed at the tangency (t = %.10g)", k, t);
        return SD_ERR_BADARG;
    }
    if (m->sys.rhs(t, y, f, m->sys.params))
        return snprintf(c->why, sizeof c->why, "rhs failed at the tangency"), SD_ERR_BADARG;
    double e = 1e-5 * T, gpm[2];
    for (int side = 0; side < 2; ++side) {
        double h = side ? -e : e;
        for (size_t i = 0; i < n; ++i) yp[i] = y[i] + h * f[i];
        m->sys.guards(t + h, yp, g, dir, m->sys.params);
        gpm[side] = g[k];
    }
    *rate = armed * (gpm[0] - gpm[1]) / (2.0 * e);
    return 0;
}

/* ----- the extended systems ------------------------------------------------------ */

static void set_params(c2 *c, const double *z)
{
    c->param[c->o->param] = z[c->N - 2];
    c->param[c->o->param2] = z[c->N - 1];
}

static void orbit_point(c2 *c, const double *z, const double *Pu, double test, cpt *pt)
{
    size_t n = c->n;
    sd_orbit *o = &pt->p.orbit;
    sd_orbit_set_point_(o, z[c->N - 2], c->period, n, z, Pu);
    sd_orbit_multipliers(o->M, n, o);
    pt->p.curve = c->curve;
    pt->p.type = c->type;
    pt->p.p = z[c->N - 2], pt->p.p2 = z[c->N - 1];
    pt->p.test = test;
    pt->p.mu_re = pt->p.mu_im = NAN;
    pt->p.guard = -1;
    pt->p.t_graze = NAN;
    double best = INFINITY;
    for (size_t i = 0; c->type != SD_BIF_GRAZING && i < n; ++i) {
        double d = sd_orbit_critical_distance_(c->type, o->mu_re[i], o->mu_im[i]);
        if (d < best) best = d, pt->p.mu_re = o->mu_re[i], pt->p.mu_im = fabs(o->mu_im[i]);
    }
}

static int graze_resid(c2 *c, const double *z, double *H, cpt *pt)
{
    size_t n = c->n;
    sd_family_run_options ro = sd_family_run_options_default();
    sd_family_held it;
    int rc = sd_family_instance_make_(&c->mf, c->param, z, &ro, &it, c->why, sizeof c->why);
    if (rc) return rc;
    const sd_guard_masked *m = it.storage;
    double T = (double)c->period * it.in.period, th = z[n] - floor(z[n]), tg = th * T;
    double d = 1e-3 * T, gl = NAN, gr = NAN, a = 0.0, rate = 0.0, g[NG_MAX];
    int dir[NG_MAX], armed;
    sd_solver *s = sd_solver_alloc(&it.in.sys, &c->o->orbit.solver);
    rc = s ? sd_solver_reset(s, 0.0, z) : SD_ERR_NOMEM;
    /* With pt: the guard d before and after the tangency too (its
     * curvature: a second difference along the trajectory). */
    int central = tg - d > 0.0;
    if (!rc && pt && central) {
        rc = sd_solver_advance(s, tg - d, NULL);
        if (!rc) gl = armed_guard(m, (size_t)c->guard, tg - d, sd_solver_state(s), g, dir, &armed);
    }
    if (!rc && tg > sd_solver_time(s)) rc = sd_solver_advance(s, tg, NULL);
    int told = 0; /* guard_and_rate wrote its own reason */
    if (!rc) told = (rc = guard_and_rate(c, m, tg, sd_solver_state(s), T, &a, &rate)) != 0;
    double g2 = NAN;
    for (int k = 1; !rc && pt && k <= (central ? 1 : 2); ++k) {
        rc = sd_solver_advance(s, tg + k * d, NULL);
        double v = rc ? NAN : armed_guard(m, (size_t)c->guard, tg + k * d, sd_solver_state(s), g, dir, &armed);
        if (k == 1) gr = v;
        else g2 = v;
    }
    if (!rc) rc = sd_solver_advance(s, T, NULL);
    if (!rc) {
        const double *y = sd_solver_state(s);
        for (size_t i = 0; i < n; ++i) H[i] = y[i] - z[i];
        H[n] = a, H[n + 1] = rate;
    } else if (rc < 0 && !told) {
        snprintf(c->why, sizeof c->why, "%s integrating the disarmed orbit", sd_status_string(rc));
    }
    sd_solver_free(s);
    sd_family_instance_free_(&c->mf, &it);
    if (rc || !pt) return rc;
    pt->curv = central ? (gl - 2.0 * a + gr) / (d * d) : (a - 2.0 * gr + g2) / (d * d);
    sd_orbit_options oo = c->o->orbit;
    oo.period = c->period;
    double Pu[SD_ORBIT_MAX_DIM];
    memset(&pt->p.orbit, 0, sizeof pt->p.orbit);
    if ((rc = sd_orbit_map(&c->mf, c->param, z, &oo, Pu, pt->p.orbit.M, &pt->p.orbit, c->why, sizeof c->why)))
        return rc;
    orbit_point(c, z, Pu, a, pt);
    pt->p.guard = c->guard;
    pt->p.t_graze = tg;
    double t_other;
    return guard_max(c, z, tg, 0.05, &pt->other, &t_other);
}

/* H(z) (N - 1 values); with pt, the orbit and test data at z. */
static int resid(c2 *c, const double *z, double *H, cpt *pt)
{
    size_t n = c->n;
    set_params(c, z);
    if (pt) memset(pt, 0, sizeof *pt);
    if (c->type == SD_BIF_GRAZING) return graze_resid(c, z, H, pt);
    sd_orbit_options oo = c->o->orbit;
    oo.period = c->period;
    double Pu[SD_ORBIT_MAX_DIM], Mloc[SD_ORBIT_MAX_DIM * SD_ORBIT_MAX_DIM];
    double *M = pt ? pt->p.orbit.M : Mloc;
    int rc = sd_orbit_map(c->f, c->param, z, &oo, Pu, M, pt ? &pt->p.orbit : NULL, c->why, sizeof c->why);
    if (rc) return rc;
    for (size_t i = 0; i < n; ++i) H[i] = Pu[i] - z[i];
    H[n] = sd_orbit_det_shift_(M, n, c->type == SD_BIF_FOLD ? -1.0 : 1.0);
    if (!isfinite(H[n])) return snprintf(c->why, sizeof c->why, "det(M -+ I) not finite"), SD_ERR_BADARG;
    if (pt) orbit_point(c, z, Pu, H[n], pt);
    return 0;
}

/* DH by central differences, (N - 1) x N row-major. */
static int jacobian(c2 *c, const double *z, double *J)
{
    size_t N = c->N;
    double zz[ZMAX], Hp[ZMAX], Hm[ZMAX];
    for (size_t j = 0; j < N; ++j) {
        double h = c->o->orbit.fd_step * (c->type == SD_BIF_GRAZING && j == c->n ? 1.0 : 1.0 + fabs(z[j]));
        memcpy(zz, z, N * sizeof(double));
        zz[j] = z[j] + h;
        int rc = resid(c, zz, Hp, NULL);
        zz[j] = z[j] - h;
        if (!rc) rc = resid(c, zz, Hm, NULL);
        if (rc) return rc;
        for (size_t i = 0; i + 1 < N; ++i) J[i * N + j] = (Hp[i] - Hm[i]) / (2.0 * h);
    }
    return 0;
}

/* Chord Newton on {H = 0, crow . (z - zp) = 0} from zp with the matrix J0
 * (refreshed once, half-way through the iteration budget). z, with J1 = DH(z) when J1 != NULL, and the
 * point data. */
static int correct(c2 *c, const double *zp, const double *crow, const double *J0, double *z, double *J1, cpt *pt,
                   int *iters)
{
    size_t N = c->N;
    double J[ZMAX * ZMAX], b[ZMAX], H[ZMAX];
    memcpy(J, J0, (N - 1) * N * sizeof(double));
    memcpy(z, zp, N * sizeof(double));
    const double tol = c->o->orbit.newton_tol;
    const int imax = 2 * c->o->orbit.newton_max;
    int it, refreshed = 0, rc = 0;
    for (it = 1; it <= imax; ++it) {
        if ((rc = resid(c, z, H, NULL))) return rc;
        double s = 0.0;
        for (size_t j = 0; j < N; ++j) s += crow[j] * (z[j] - zp[j]);
        if (sd_orbit_bordered_solve_(J, crow, H, s, N, b))
            return snprintf(c->why, sizeof c->why, "singular extended Jacobian"), SD_ERR_BADARG;
        for (size_t j = 0; j < N; ++j) z[j] += b[j];
        if (!isfinite(sd_orbit_inf_norm_(z, N))) break;
        double scale = 1.0 + sd_orbit_inf_norm_(z, N);
        if (sd_orbit_inf_norm_(b, N) <= tol * scale) break;
        if (it == imax / 2 && !refreshed) {
            if ((rc = jacobian(c, z, J))) return rc;
            refreshed = 1;
        }
    }
    if (it > imax || !isfinite(sd_orbit_inf_norm_(z, N))) {
        snprintf(c->why, sizeof c->why, "corrector did not converge in %d iterations", imax);
        return SD_ERR_BADARG;
    }
    *iters = it;
    if ((rc = resid(c, z, H, pt))) return rc;
    /* The chord steps converged; the residual itself must be small too (a
     * stalled iteration against noise is no point of the curve). */
    if (sd_orbit_inf_norm_(H, N - 1) > sqrt(tol) * (1.0 + sd_orbit_inf_norm_(z, N))) {
        snprintf(c->why, sizeof c->why, "corrector stalled at |H| = %.3g", sd_orbit_inf_norm_(H, N - 1));
        return SD_ERR_BADARG;
    }
    return J1 ? jacobian(c, z, J1) : 0;
}

/* ----- results -------------------------------------------------------------------- */

/* The points of one direction of a curve. */
typedef struct {
    sd_curve_point *v;
    size_t n, cap;
    int closed;
} run;

static int push_point(run *out, const sd_curve_point *p)
{
    sd_curve_point *np = sd_orbit_grow_(out->v, &out->cap, out->n, sizeof *np, 128);
    if (!np) return SD_ERR_NOMEM;
    out->v = np;
    out->v[out->n++] = *p;
    return 0;
}

static int push_special(c2 *c, int type, double bracket, const cpt *at)
{
    sd_curve_result *r = c->res;
    sd_codim2_point *ns = sd_orbit_grow_(r->special, &c->scap, r->nspecial, sizeof *ns, 16);
    if (!ns) return SD_ERR_NOMEM;
    r->special = ns;
    r->special[r->nspecial].type = type;
    r->special[r->nspecial].bracket = bracket;
    r->special[r->nspecial++].at = at->p;
    return 0;
}

static void fault(c2 *c, int rc, const char *what)
{
    if (c->res->status == SD_OK) {
        c->res->status = rc ? rc : SD_ERR_BADARG;
        snprintf(c->res->fault, sizeof c->res->fault, "%.200s: %.280s", what, c->why);
    }
}

/* ----- codimension-two tests -------------------------------------------------------- */

enum { TF_COUNT_MAX = 4 };

/* The smooth test functions of the curve type at a point (tan, tref: its
 * tangent and the step's start tangent, for the cusp); types[] their
 * codim-2 kinds. */
static int tests_of(const c2 *c, const cpt *pt, const double *tan, const double *tref, double *v, int *types)
{
    const sd_orbit *o = &pt->p.orbit;
    size_t n = c->n, N = c->N;
    int k = 0;
    switch (c->type) {
    case SD_BIF_FOLD:
        types[k] = SD_CODIM2_CUSP, v[k++] = tan[N - 2] * tref[N - 2] + tan[N - 1] * tref[N - 1];
        types[k] = SD_CODIM2_FOLD_FLIP, v[k++] = sd_orbit_det_shift_(o->M, n, 1.0);
        types[k] = SD_CODIM2_RESONANCE_1_1, v[k++] = adj_trace_shift(o->M, n, -1.0);
        break;
    case SD_BIF_PERIOD_DOUBLING:
        types[k] = SD_CODIM2_FOLD_FLIP, v[k++] = sd_orbit_det_shift_(o->M, n, -1.0);
        types[k] = SD_CODIM2_RESONANCE_1_2, v[k++] = adj_trace_shift(o->M, n, 1.0);
        break;
    default:
        types[k] = SD_CODIM2_FOLD_GRAZING, v[k++] = sd_orbit_det_shift_(o->M, n, -1.0);
        types[k] = SD_CODIM2_FLIP_GRAZING, v[k++] = sd_orbit_det_shift_(o->M, n, 1.0);
        types[k] = SD_CODIM2_DEGENERATE_GRAZING, v[k++] = pt->curv;
        types[k] = SD_CODIM2_DOUBLE_GRAZING, v[k++] = pt->other;
        break;
    }
    return k;
}

/* The corrected point at arclength sigma along t from z (J: the chord
 * matrix); with tan, its tangent. */
static int at_sigma(c2 *c, const double *z, const double *t, const double *J, double sigma, double *zs, cpt *ps,
                    double *tan)
{
    double zp[ZMAX], J1[ZMAX * ZMAX];
    for (size_t j = 0; j < c->N; ++j) zp[j] = z[j] + sigma * t[j];
    int iters, rc = correct(c, zp, t, J, zs, tan ? J1 : NULL, ps, &iters);
    if (!rc && tan) rc = sd_orbit_tangent_(J1, t, c->N, tan);
    return rc;
}

/* Illinois on test `w` over sigma in [0, ds] (values fa, fb at the ends). */
static int locate_smooth(c2 *c, const double *z, const double *t, const double *J, double ds, int w, double fa,
                         double fb, cpt *out, double *bracket)
{
    double a = 0.0, b = ds, zs[ZMAX], tan[ZMAX], v[TF_COUNT_MAX];
    int types[TF_COUNT_MAX], side = 0;
    /* Only the cusp test (test 0 of a fold curve) reads the tangent, which
     * costs a Jacobian: the others take the step's tangent in its place. */
    int cusp = c->type == SD_BIF_FOLD && w == 0;
    cpt ps;
    for (int it = 0; it < 100 && b - a > c->o->locate_tol; ++it) {
        double s = (a * fb - b * fa) / (fb - fa);
        if (!(s > a && s < b)) s = 0.5 * (a + b);
        int rc = at_sigma(c, z, t, J, s, zs, &ps, cusp ? tan : NULL);
        if (rc) return rc;
        tests_of(c, &ps, cusp ? tan : t, t, v, types);
        double fs = v[w];
        *out = ps;
        if (!isfinite(fs)) return SD_ERR_BADARG;
        if (fs == 0.0) {
            a = b = s;
            break;
        }
        if ((fs > 0) == (fa > 0)) {
            a = s, fa = fs;
            if (side == -1) fb *= 0.5;
            side = -1;
        } else {
            b = s, fb = fs;
            if (side == 1) fa *= 0.5;
            side = 1;
        }
    }
    *bracket = b - a;
    return 0;
}

/* Bisection over sigma in [0, b] for the last corrected point out with
 * the event sequence of pa (with clear, also with its unfired guards clear,
 * approach < 0: where the curve runs into a tangency and cannot be
 * continued); far (if not NULL, from pb) the first corrected one without. */
static void bisect(c2 *c, const double *z, const double *t, const double *J, double b, int clear,
                   const cpt *pa, const cpt *pb, cpt *out, cpt *far, double *bracket)
{
    double a = 0.0, zs[ZMAX];
    cpt ps;
    *out = *pa;
    if (far) *far = *pb;
    for (int it = 0; it < 100 && b - a > c->o->locate_tol; ++it) {
        double s = 0.5 * (a + b);
        int rc = at_sigma(c, z, t, J, s, zs, &ps, NULL);
        if (!rc && ps.p.orbit.event_code == pa->p.orbit.event_code && (!clear || ps.p.orbit.approach < 0.0))
            a = s, *out = ps;
        else {
            b = s;
            if (!rc && far) *far = ps;
        }
    }
    *bracket = b - a;
}

/* ----- one curve -------------------------------------------------------------------------- */

static int in_box(const c2 *c, const double *z)
{
    const sd_curve_options *o = c->o;
    double p = z[c->N - 2], q = z[c->N - 1];
    return p >= o->lo && p <= o->hi && q >= o->lo2 && q <= o->hi2;
}

/* The point where the step z -> z1 leaves the box, corrected onto the edge. */
static int edge_point(c2 *c, const double *z, const double *z1, const double *J, cpt *out)
{
    size_t N = c->N;
    const double lim[4] = {c->o->lo, c->o->hi, c->o->lo2, c->o->hi2};
    double s = 1.0;
    size_t which = 0;
    for (size_t k = 0; k < 4; ++k) {
        size_t j = N - 2 + k / 2;
        int beyond = k % 2 ? z1[j] > lim[k] : z1[j] < lim[k];
        if (!beyond || z1[j] == z[j]) continue;
        double f = (lim[k] - z[j]) / (z1[j] - z[j]);
        if (f < s) s = f, which = k;
    }
    double zp[ZMAX], crow[ZMAX] = {0}, zs[ZMAX];
    for (size_t j = 0; j < N; ++j) zp[j] = z[j] + s * (z1[j] - z[j]);
    size_t j = N - 2 + which / 2;
    zp[j] = lim[which];
    crow[j] = 1.0;
    int iters;
    return correct(c, zp, crow, J, zs, NULL, out, &iters);
}

/* Follows the curve from (z0, J0, p0) along dir t0 until it ends. */
static int trace_dir(c2 *c, const double *z0, const double *J0, const double *t0, const cpt *p0, run *out)
{
    size_t N = c->N;
    double z[ZMAX], t[ZMAX], J[ZMAX * ZMAX], z1[ZMAX], t1[ZMAX], J1[ZMAX * ZMAX];
    memcpy(z, z0, N * sizeof(double));
    memcpy(t, t0, N * sizeof(double));
    memcpy(J, J0, (N - 1) * N * sizeof(double));
    cpt pz = *p0, p1;
    double ds = c->o->ds, first_fail = NAN;
    char what[200];
    for (long k = 0; k < c->o->max_points;) {
        double zp[ZMAX];
        for (size_t j = 0; j < N; ++j) zp[j] = z[j] + ds * t[j];
        int iters = 0, rc = correct(c, zp, t, J, z1, J1, &p1, &iters);
        double dot = 0.0;
        if (!rc) rc = sd_orbit_tangent_(J1, t, c->N, t1);
        for (size_t j = 0; !rc && j < N; ++j) dot += t[j] * t1[j];
        if (rc || dot < 0.9) {
            if (!isfinite(first_fail)) first_fail = ds;
            ds *= 0.5;
            if (ds >= c->o->ds_min) continue;
            /* A fold or doubling curve that cannot be continued next to a
             * tangency of an unfired guard: it ends there (beyond, the orbit
             * hits the surface and H is another system). */
            if (c->type != SD_BIF_GRAZING && isfinite(pz.p.orbit.approach) &&
                fabs(pz.p.orbit.approach) < sqrt(c->o->graze_tol)) {
                cpt lo;
                double bracket;
                bisect(c, z, t, J, first_fail, 1, &pz, NULL, &lo, NULL, &bracket);
                if (fabs(lo.p.orbit.approach) < c->o->graze_tol) {
                    int type = c->type == SD_BIF_FOLD ? SD_CODIM2_FOLD_GRAZING : SD_CODIM2_FLIP_GRAZING;
                    if ((rc = push_special(c, type, bracket, &lo))) return rc;
                    return push_point(out, &lo.p);
                }
            }
            if (!rc) snprintf(c->why, sizeof c->why, "the curve turns too sharply (step below ds_min)");
            snprintf(what, sizeof what, "curve %d (%s) ended at (%.10g, %.10g)", c->curve, sd_bifurcation_name(c->type),
                     z[N - 2], z[N - 1]);
            fault(c, rc, what);
            return 0;
        }
        if (!in_box(c, z1)) {
            /* The last point on the edge, unless the step starts there (a
             * start on the edge, heading out). */
            cpt pe;
            int leaving = 0;
            for (size_t j = N - 2; j < N; ++j) {
                double lo = j == N - 2 ? c->o->lo : c->o->lo2, hi = j == N - 2 ? c->o->hi : c->o->hi2;
                double gap = z1[j] - z[j];
                leaving |= (z[j] == lo && gap < 0) || (z[j] == hi && gap > 0);
            }
            if (!leaving && !edge_point(c, z, z1, J, &pe)) return push_point(out, &pe.p);
            return 0;
        }
        /* Codimension-two points between pz and p1. */
        double va[TF_COUNT_MAX], vb[TF_COUNT_MAX];
        int types[TF_COUNT_MAX];
        int nt = tests_of(c, &pz, t, t, va, types);
        tests_of(c, &p1, t1, t, vb, types);
        for (int w = 0; w < nt; ++w) {
            if (!isfinite(va[w]) || !isfinite(vb[w]) || va[w] == 0.0 || (va[w] > 0) == (vb[w] > 0)) continue;
            cpt loc;
            double bracket;
            if (locate_smooth(c, z, t, J, ds, w, va[w], vb[w], &loc, &bracket)) continue;
            if ((rc = push_special(c, types[w], bracket, &loc))) return rc;
            if (types[w] == SD_CODIM2_DOUBLE_GRAZING) return push_point(out, &loc.p);
        }
        if (p1.p.orbit.event_code != pz.p.orbit.event_code) {
            cpt lo, hi;
            double bracket, tol = c->o->graze_tol;
            bisect(c, z, t, J, ds, 0, &pz, &p1, &lo, &hi, &bracket);
            int type = SD_CODIM2_EVENT_CHANGE;
            if (c->type != SD_BIF_GRAZING) {
                int graze = (isfinite(lo.p.orbit.approach) && fabs(lo.p.orbit.approach) < tol) ||
                            (isfinite(hi.p.orbit.approach) && fabs(hi.p.orbit.approach) < tol) ||
                            lo.p.orbit.min_crossing_speed < tol || hi.p.orbit.min_crossing_speed < tol;
                if (graze) type = c->type == SD_BIF_FOLD ? SD_CODIM2_FOLD_GRAZING : SD_CODIM2_FLIP_GRAZING;
            }
            if ((rc = push_special(c, type, bracket, &lo))) return rc;
            return push_point(out, &lo.p);
        }
        if ((rc = push_point(out, &p1.p))) return rc;
        ++k;
        /* Closed: back at the start, heading the same way. */
        double back[ZMAX], dt = 0.0;
        for (size_t j = 0; j < N; ++j) back[j] = z1[j] - z0[j], dt += t1[j] * t0[j];
        if (k > 3 && norm2(back, N) < ds && dt > 0) {
            out->closed = 1;
            return push_point(out, &p0->p);
        }
        memcpy(z, z1, N * sizeof(double));
        memcpy(t, t1, N * sizeof(double));
        memcpy(J, J1, (N - 1) * N * sizeof(double));
        pz = p1;
        first_fail = NAN;
        if (iters <= 3) ds = fmin(1.5 * ds, c->o->ds_max);
        else if (iters >= 8) ds /= 1.5;
    }
    return 0;
}

/* ----- a start ------------------------------------------------------------------------------ */

/* The guard a grazing start touches (the unfired one closest to zero on
 * its disarmed orbit) and the phase of the touch. */
static int graze_start(c2 *c, const sd_bifurcation *b, double *theta)
{
    const sd_orbit *o = &b->orbit;
    sd_family_run_options ro = sd_family_run_options_default();
    sd_family_held it;
    int rc = sd_family_instance_make_(c->f, c->param, o->u, &ro, &it, c->why, sizeof c->why);
    if (rc) return rc;
    size_t ng = it.in.sys.nguards;
    double T = (double)c->period * it.in.period;
    sd_family_instance_free_(c->f, &it);
    double best = INFINITY, scale = 1.0 + sd_orbit_inf_norm_(o->u, c->n);
    int k_best = -1;
    /* The unfired guard whose approach located the grazing, if it is
     * close; else (a grazing found from the side where the guard fires
     * slowly) every guard. */
    int known = o->approach_guard >= 0 && isfinite(o->approach) && fabs(o->approach) < 1e-3 * scale;
    for (size_t k = 0; k < ng && k < NG_MAX; ++k) {
        if (known && (size_t)o->approach_guard != k) continue;
        c->guard = (int)k;
        sd_guard_mask_family(c->f, k, &c->mctx, &c->mf);
        double g, tg;
        if (guard_max(c, o->u, -INFINITY, 0.0, &g, &tg) || !isfinite(g)) continue;
        if (fabs(g) < best) best = fabs(g), k_best = (int)k, *theta = tg / T;
    }
    if (k_best < 0 || best > 1e-3 * scale) {
        snprintf(c->why, sizeof c->why, "no guard within 1e-3 of a tangency on the orbit (closest %.3g)", best);
        return SD_ERR_BADARG;
    }
    c->guard = k_best;
    sd_guard_mask_family(c->f, (size_t)k_best, &c->mctx, &c->mf);
    return 0;
}

/* Lies the start (p, p2, u) on a curve already followed? */
static int covered(const c2 *c, const sd_bifurcation *b, double p2)
{
    const sd_curve_result *r = c->res;
    for (size_t i = 1; i < r->npoints; ++i) {
        const sd_curve_point *a = &r->points[i - 1], *q = &r->points[i];
        if (a->curve != q->curve || q->type != b->type || q->orbit.period != b->orbit.period) continue;
        if ((a->p2 - p2) * (q->p2 - p2) > 0 || a->p2 == q->p2) continue;
        double w = (p2 - a->p2) / (q->p2 - a->p2), pp = a->p + w * (q->p - a->p), du = 0.0;
        for (size_t j = 0; j < c->n; ++j) du = fmax(du, fabs(a->orbit.u[j] + w * (q->orbit.u[j] - a->orbit.u[j]) - b->orbit.u[j]));
        if (fabs(pp - b->orbit.p) <= 1e-4 * (1.0 + fabs(b->orbit.p)) && du <= 1e-3 * (1.0 + sd_orbit_inf_norm_(b->orbit.u, c->n)))
            return 1;
    }
    return 0;
}

static int follow(c2 *c, const sd_bifurcation *b, const double *base)
{
    size_t n = c->n, N = c->N;
    double z[ZMAX], z0[ZMAX], J[ZMAX * ZMAX], crow[ZMAX] = {0}, t[ZMAX], tm[ZMAX], e2[ZMAX] = {0};
    memcpy(z0, b->orbit.u, n * sizeof(double));
    c->param[c->o->param] = b->orbit.p;
    if (c->type == SD_BIF_GRAZING) {
        double theta = 0.0;
        int rc = graze_start(c, b, &theta);
        if (rc) return rc;
        z0[n] = theta;
    }
    z0[N - 2] = b->orbit.p;
    z0[N - 1] = base[c->o->param2];
    if (!in_box(c, z0))
        return snprintf(c->why, sizeof c->why, "the start lies outside the box"), SD_ERR_BADARG;
    /* The start: corrected at fixed p2. */
    cpt p0;
    crow[N - 1] = 1.0;
    int iters, rc = jacobian(c, z0, J);
    if (!rc) rc = correct(c, z0, crow, J, z, J, &p0, &iters);
    e2[N - 1] = 1.0;
    if (!rc && sd_orbit_tangent_(J, e2, c->N, t)) {
        e2[N - 1] = 0.0, e2[N - 2] = 1.0;
        rc = sd_orbit_tangent_(J, e2, c->N, t);
    }
    if (rc) return rc;
    run fw = {0}, bw = {0};
    rc = trace_dir(c, z, J, t, &p0, &fw);
    for (size_t j = 0; j < N; ++j) tm[j] = -t[j];
    if (!rc && !fw.closed) rc = trace_dir(c, z, J, tm, &p0, &bw);
    sd_curve_result *r = c->res;
    size_t cap = r->npoints + bw.n + 1 + fw.n;
    sd_curve_point *np = rc ? NULL : realloc(r->points, cap * sizeof *np);
    if (!rc && !np) rc = SD_ERR_NOMEM;
    if (!rc) {
        r->points = np, c->pcap = cap;
        for (size_t i = bw.n; i-- > 0;) r->points[r->npoints++] = bw.v[i];
        r->points[r->npoints++] = p0.p;
        for (size_t i = 0; i < fw.n; ++i) r->points[r->npoints++] = fw.v[i];
    }
    free(fw.v);
    free(bw.v);
    return rc;
}

/* ----- the driver ------------------------------------------------------------------------------ */

static int check(const sd_family *f, const double *base, const sd_curve_options *o, char *err, size_t errlen)
{
    if (sd_orbit_check_(f, &o->orbit, err, errlen)) return 1;
    if (f->nparams < 2 || f->nparams > SD_FAMILY_MAX_PARAMS || o->param >= f->nparams || o->param2 >= f->nparams ||
        o->param == o->param2)
        FAIL("curve: param = %zu, param2 = %zu (allowed: different, < %zu)", o->param, o->param2, f->nparams);
    if (!(o->lo < o->hi) || !(o->lo2 < o->hi2) || !isfinite(o->hi - o->lo) || !isfinite(o->hi2 - o->lo2))
        FAIL("curve: box [%g, %g] x [%g, %g] (allowed: finite, lo < hi)", o->lo, o->hi, o->lo2, o->hi2);
    if (!base || !(base[o->param2] >= o->lo2 && base[o->param2] <= o->hi2))
        FAIL("curve: base[param2] = %g outside [lo2, hi2] = [%g, %g]", base ? base[o->param2] : NAN, o->lo2,
             o->hi2);
    if (!(o->ds_min > 0) || !(o->ds >= o->ds_min) || !(o->ds_max >= o->ds) || !isfinite(o->ds_max))
        FAIL("curve: ds_min = %g, ds = %g, ds_max = %g (allowed: 0 < ds_min <= ds <= ds_max)", o->ds_min,
             o->ds, o->ds_max);
    if (o->max_points < 1 || o->max_points > 10000000L)
        FAIL("curve.max_points = %ld (allowed: integer in [1, 10000000])", o->max_points);
    if (!(o->locate_tol > 0) || !(o->graze_tol > 0))
        FAIL("curve: locate_tol = %g, graze_tol = %g (allowed: > 0)", o->locate_tol, o->graze_tol);
    return 0;
}

int sd_orbit_continue2(const sd_family *f, const double *base, const sd_bifurcation *starts, size_t nstarts,
                       const sd_curve_options *o, sd_curve_result **out, char *err, size_t errlen)
{
    *out = NULL;
    if (check(f, base, o, err, errlen)) return SD_FAMILY_ERR_ARG;
    c2 c = {.f = f, .o = o, .n = f->dim};
    if (!(c.res = calloc(1, sizeof *c.res))) return snprintf(err, errlen, "out of memory"), SD_FAMILY_ERR_NOMEM;
    int rc = 0;
    for (size_t i = 0; i < nstarts && rc != SD_ERR_NOMEM; ++i) {
        const sd_bifurcation *b = &starts[i];
        int ok = b->type == SD_BIF_FOLD || b->type == SD_BIF_PERIOD_DOUBLING || b->type == SD_BIF_GRAZING;
        memcpy(c.param, base, f->nparams * sizeof(double));
        if (!ok || b->orbit.dim != c.n || b->orbit.period < 1 || covered(&c, b, base[o->param2])) {
            c.res->skipped++;
        } else {
            c.type = b->type;
            c.period = b->orbit.period;
            c.curve = c.res->ncurves;
            c.guard = -1;
            c.N = c.n + (b->type == SD_BIF_GRAZING ? 3 : 2);
            rc = follow(&c, b, base);
            if (rc == SD_ERR_NOMEM) break;
            if (rc) {
                char what[200];
                snprintf(what, sizeof what, "start %zu (%s at p = %.10g, p2 = %.10g)", i, sd_bifurcation_name(b->type),
                         b->orbit.p, base[o->param2]);
                fault(&c, rc, what);
                rc = 0;
            } else {
                c.res->ncurves++;
            }
        }
        if (o->on_progress) o->on_progress(o->ctx, (double)(i + 1) / (double)nstarts);
    }
    *out = c.res;
    if (rc == SD_ERR_NOMEM) return snprintf(err, errlen, "out of memory"), SD_FAMILY_ERR_NOMEM;
    return SD_FAMILY_OK;
}

void sd_curve_result_free(sd_curve_result *r)
{
    if (!r) return;
    free(r->points);
    free(r->special);
    free(r);
}
