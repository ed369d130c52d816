/* lyapunov.c — Lyapunov exponents of piecewise-smooth systems: tangent
 * equations with saltation matrices at events and QR renormalisation
 * (Benettin), plus the two-trajectory estimate for the gear model.
 *
 * The variational estimate wraps the user's system into an extended one,
 * [y, Q] with Q the dim x k tangent vectors (column-major), so the same
 * event-accurate driver integrates both and every event reaches the
 * wrapper's handler, which maps Q through the saltation matrix.
 */
#include "spurdyn/lyapunov.h"
#include "spurdyn/gear.h"

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

sd_lyap_options sd_lyap_options_default(void)
{
    return (sd_lyap_options){.transient_periods = 200, .periods = 1000,
                             .nexp = 1, .saltation = 1, .d0 = 1e-8,
                             .solver = sd_solver_options_default()};
}

/* The parameter tangents dp (tan->nparam per vector) are constant between
 * events, so they are not integrated: they live here, beside the ODE state,
 * and change only in ext_event and at renormalisation. This also keeps the
 * ODE (and so the step-size control) exactly that of the plain tangent
 * equations. */
typedef struct {
    const sd_system *inner;
    const sd_tangent_system *tan;
    size_t n, k, np, nz;         /* state, vectors, parameter tangents, nz = n + np */
    int saltation;
    double *J, *Jp, *Rz, *Sz, *dtau, *fm, *fp, *grad, *tmp, *gv;
    double *P;                   /* k x np: the dp part of each tangent vector */
    int *dir;
    double eps_fd;
} extended;

static int ext_rhs(double t, const double *y, double *f, void *params)
{
    extended *e = params;
    size_t n = e->n, np = e->np;
    if (e->inner->rhs(t, y, f, e->inner->params)) return 1;
    if (e->tan->jacobian(t, y, e->J, e->inner->params)) return 1;
    int with_p = np && e->tan->param_jacobian;
    if (with_p && e->tan->param_jacobian(t, y, e->Jp, e->inner->params)) return 1;
    for (size_t c = 0; c < e->k; ++c) {
        const double *q = y + n * (1 + c), *pc = e->P + np * c;
        double *dq = f + n * (1 + c);
        for (size_t i = 0; i < n; ++i) {
            double s = 0.0;
            for (size_t j = 0; j < n; ++j) s += e->J[i * n + j] * q[j];
            if (with_p)
                for (size_t j = 0; j < np; ++j) s += e->Jp[i * np + j] * pc[j];
            dq[i] = s;
        }
    }
    return 0;
}

static void ext_guards(double t, const double *y, double *g, int *dir, void *params)
{
    extended *e = params;
    e->inner->guards(t, y, g, dir, e->inner->params);
}

static double ext_next(double t, void *params)
{
    extended *e = params;
    return e->inner->next_time_event ? e->inner->next_time_event(t, e->inner->params) : INFINITY;
}

static void guard_gradient(extended *e, double t, const double *y, size_t which, double *grad, double *dgdt)
{
    if (e->tan->guard_gradient) {
        e->tan->guard_gradient(t, y, which, grad, dgdt, e->inner->params);
        return;
    }
    size_t n = e->n;
    memcpy(e->tmp, y, n * sizeof(double));
    for (size_t j = 0; j < n; ++j) {
        double h = e->eps_fd * fmax(1.0, fabs(y[j]));
        e->tmp[j] = y[j] + h;
        e->inner->guards(t, e->tmp, e->gv, e->dir, e->inner->params);
        double gp = e->gv[which];
        e->tmp[j] = y[j] - h;
        e->inner->guards(t, e->tmp, e->gv, e->dir, e->inner->params);
        grad[j] = (gp - e->gv[which]) / (2.0 * h);
        e->tmp[j] = y[j];
    }
    double h = e->eps_fd * fmax(1.0, fabs(t));
    e->inner->guards(t + h, y, e->gv, e->dir, e->inner->params);
    double gp = e->gv[which];
    e->inner->guards(t - h, y, e->gv, e->dir, e->inner->params);
    *dgdt = (gp - e->gv[which]) / (2.0 * h);
}

/* Rz of an event or step-end re-classification: the system's event
 * Jacobian, else its reset Jacobian in the top-left block, else I. */
static void reset_matrix(extended *e, double t, const double *y)
{
    size_t n = e->n, nz = e->nz;
    for (size_t i = 0; i < nz * nz; ++i) e->Rz[i] = (i % (nz + 1)) == 0 ? 1.0 : 0.0;
    memset(e->dtau, 0, nz * sizeof(double));
    if (e->tan->event_jacobian) {
        e->tan->event_jacobian(t, y, e->Rz, e->dtau, e->inner->params);
    } else if (e->tan->reset_jacobian) {
        e->tan->reset_jacobian(e->J, e->inner->params);
        for (size_t i = 0; i < n; ++i)
            for (size_t j = 0; j < n; ++j) e->Rz[i * nz + j] = e->J[i * n + j];
    }
}

/* Maps every extended tangent vector (q in y, p in P) by S (nz x nz). */
static void map_tangents(extended *e, const double *S, double *y)
{
    size_t n = e->n, np = e->np, nz = e->nz;
    for (size_t c = 0; c < e->k; ++c) {
        double *q = y + n * (1 + c), *pc = e->P + np * c;
        for (size_t i = 0; i < nz; ++i) {
            double s = 0.0;
            for (size_t j = 0; j < n; ++j) s += S[i * nz + j] * q[j];
            for (size_t j = 0; j < np; ++j) s += S[i * nz + n + j] * pc[j];
            e->tmp[i] = s;
        }
        memcpy(q, e->tmp, n * sizeof(double));
        if (np) memcpy(pc, e->tmp + n, np * sizeof(double));
    }
}

/* At an event the extended tangent vectors dz = (dy, dp) are mapped by the
 * saltation matrix (solver.h): with fz = (f, 0),
 *   state event  S = Rz + (fz+ - Rz fz-) grad^T / (grad . f- + dg/dt),
 *   time event   S = Rz - (fz+ - Rz fz-) dtau^T,
 * the latter reducing to Rz when the event's time does not move with the
 * state (dtau = 0). */
static int ext_event(double t, double *y, int which, void *params)
{
    extended *e = params;
    size_t n = e->n, nz = e->nz;
    double dgdt = 0.0;
    /* f- must be taken before the handler changes the discrete state; a
     * time event needs it only if the system may report a moving time. */
    int need_fm = which >= 0 || e->tan->event_jacobian;
    if (need_fm && e->inner->rhs(t, y, e->fm, e->inner->params)) return SD_ERR_RHS;
    if (which >= 0) guard_gradient(e, t, y, (size_t)which, e->grad, &dgdt);
    int kind = e->inner->handle_event ? e->inner->handle_event(t, y, which, e->inner->params) : 0;
    if (kind < 0) return kind;
    reset_matrix(e, t, y);
    memcpy(e->Sz, e->Rz, nz * nz * sizeof(double));
    int moves = 0;
    for (size_t j = 0; j < nz && which < 0; ++j) moves |= e->dtau[j] != 0.0;
    if (e->saltation && (which >= 0 || moves)) {
        if (e->inner->rhs(t, y, e->fp, e->inner->params)) return SD_ERR_RHS;
        double den = dgdt;
        for (size_t j = 0; j < n; ++j) den += e->grad[j] * e->fm[j];
        if (which < 0 || fabs(den) > 0.0) {
            for (size_t i = 0; i < nz; ++i) {
                double rf = 0.0;
                for (size_t j = 0; j < n; ++j) rf += e->Rz[i * nz + j] * e->fm[j];
                double jump = (i < n ? e->fp[i] : 0.0) - rf;
                if (which >= 0) {
                    double w = jump / den;
                    for (size_t j = 0; j < n; ++j) e->Sz[i * nz + j] += w * e->grad[j];
                } else {
                    for (size_t j = 0; j < nz; ++j) e->Sz[i * nz + j] -= jump * e->dtau[j];
                }
            }
        }
    }
    map_tangents(e, e->Sz, y);
    return kind;
}

/* rk4-paper: the system re-classifies at a step end (sd_system.sync). The
 * discrete system is then the map "RK4 step, then the reset", so its
 * derivative is the step's own (the tangent columns integrated with the
 * same stages) followed by the reset's Jacobian: no saltation term, since
 * no event is located and a small perturbation does not move the step end
 * at which a decision is taken. */
static int ext_sync(double t, double *y, void *params)
{
    extended *e = params;
    int kind = e->inner->sync(t, y, e->inner->params);
    if (kind < 0) return kind;
    reset_matrix(e, t, y);
    map_tangents(e, e->Rz, y);
    return kind;
}

/* Modified Gram–Schmidt on the k columns at q (each n long); returns the
 * logs of the diagonal of R in logr. The parameter tangents p (np per
 * column) undergo the same column operations, so each extended vector
 * (q, p) stays the image of a combination of the initial ones; only the
 * state part is measured, since the exponents are those of the flow of y. */
static void orthonormalise(double *q, double *p, size_t n, size_t np, size_t k, double *logr)
{
    for (size_t c = 0; c < k; ++c) {
        double *v = q + n * c, *pv = p + np * c;
        for (size_t b = 0; b < c; ++b) {
            const double *u = q + n * b, *pu = p + np * b;
            double d = 0.0;
            for (size_t i = 0; i < n; ++i) d += u[i] * v[i];
            for (size_t i = 0; i < n; ++i) v[i] -= d * u[i];
            for (size_t i = 0; i < np; ++i) pv[i] -= d * pu[i];
        }
        double norm = 0.0;
        for (size_t i = 0; i < n; ++i) norm += v[i] * v[i];
        norm = sqrt(norm);
        logr[c] = log(norm);
        for (size_t i = 0; i < n; ++i) v[i] /= norm;
        for (size_t i = 0; i < np; ++i) pv[i] /= norm;
    }
}

/* The extended system [y, Q] around sys with k tangent vectors; Q = the
 * first k unit vectors, dp = 0 (parameters of a discrete state active at
 * t0 are taken as given). Returns the allocated state (n (1 + k) long) or
 * NULL; ext_free releases both. */
static double *ext_init(extended *e, sd_system *ext, const sd_system *sys, const sd_tangent_system *tan, size_t k,
                        int saltation, const double *y0)
{
    size_t n = sys->dim, np = tan->nparam, nz = n + np;
    *e = (extended){.inner = sys, .tan = tan, .n = n, .k = k, .np = np, .nz = nz, .saltation = saltation,
                    .eps_fd = 1e-7};
    size_t ng = sys->nguards ? sys->nguards : 1;
    double *work = calloc(n * n + n * np + 2 * nz * nz + 2 * nz + 3 * n + ng + k * np + 1, sizeof(double));
    int *dir = calloc(ng, sizeof(int));
    double *y = calloc(n * (1 + k), sizeof(double));
    if (!work || !dir || !y) {
        free(work);
        free(dir);
        free(y);
        return NULL;
    }
    e->J = work;
    e->Jp = e->J + n * n;
    e->Rz = e->Jp + n * np;
    e->Sz = e->Rz + nz * nz;
    e->dtau = e->Sz + nz * nz;
    e->tmp = e->dtau + nz;
    e->fm = e->tmp + nz;
    e->fp = e->fm + n;
    e->grad = e->fp + n;
    e->gv = e->grad + n;
    e->P = e->gv + ng;
    e->dir = dir;
    sd_system x = {n * (1 + k), ext_rhs, sys->nguards, sys->guards ? ext_guards : NULL, ext_next, ext_event,
                   sys->sync ? ext_sync : NULL, e};
    *ext = x;
    memcpy(y, y0, n * sizeof(double));
    for (size_t c = 0; c < k; ++c) y[n * (1 + c) + c] = 1.0;
    return y;
}

static void ext_free(extended *e, double *y)
{
    free(e->J);
    free(e->dir);
    free(y);
}

/* The standard error of the exponent from the 8 block sums of log
 * growth over the total time T. */
static double block_error(const double *block, double T)
{
    double bt = T / 8.0, mean = 0.0, var = 0.0;
    for (int b = 0; b < 8; ++b) mean += block[b] / bt / 8.0;
    for (int b = 0; b < 8; ++b) var += (block[b] / bt - mean) * (block[b] / bt - mean) / 7.0;
    return sqrt(var / 8.0);
}

int sd_linearised_flow(const sd_system *sys, const sd_tangent_system *tan, const sd_solver_options *opt, double t0,
                       const double *y0, double t1, double *y1, double *phi)
{
    return sd_linearised_flow_observed(sys, tan, opt, t0, y0, t1, y1, phi, NULL);
}

int sd_linearised_flow_observed(const sd_system *sys, const sd_tangent_system *tan, const sd_solver_options *opt,
                                double t0, const double *y0, double t1, double *y1, double *phi,
                                const sd_observer *obs)
{
    if (!sys || !tan || !tan->jacobian || !opt || !(t1 >= t0)) return SD_ERR_BADARG;
    size_t n = sys->dim;
    extended e;
    sd_system ext;
    double *y = ext_init(&e, &ext, sys, tan, n, 1, y0);
    if (!y) return SD_ERR_NOMEM;
    sd_solver_options so = *opt;
    /* rk4-paper needs the system's step-end re-classification; without
     * one its events are located, with aligned rk4. */
    if (so.method == SD_METHOD_RK4_PAPER && !sys->sync) so.method = SD_METHOD_RK4;
    sd_solver *s = sd_solver_alloc(&ext, &so);
    int rc = s ? sd_solver_reset(s, t0, y) : SD_ERR_NOMEM;
    if (rc == SD_OK) rc = sd_solver_advance(s, t1, obs);
    if (rc == SD_OK) {
        const double *z = sd_solver_state(s);
        if (y1) memcpy(y1, z, n * sizeof(double));
        for (size_t i = 0; i < n; ++i)
            for (size_t c = 0; c < n; ++c) phi[i * n + c] = z[n * (1 + c) + i];
    }
    sd_solver_free(s);
    ext_free(&e, y);
    return rc;
}

static int cmp_desc(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x < y) - (x > y);
}

int sd_lyapunov_variational(const sd_system *sys, const sd_tangent_system *tan, double t0, const double *y0,
                            double period, const sd_lyap_options *opt, sd_lyap_result *out)
{
    memset(out, 0, sizeof *out);
    size_t n = sys->dim, k = (size_t)opt->nexp;
    if (!tan || !tan->jacobian || k < 1 || k > n || k > SD_LYAP_MAX || !(period > 0.0))
        return out->status = SD_ERR_BADARG;
    extended e;
    sd_system ext;
    double *y = ext_init(&e, &ext, sys, tan, k, opt->saltation, y0);
    if (!y) return out->status = SD_ERR_NOMEM;
    size_t N = ext.dim;
    sd_solver_options so = opt->solver;
    if (so.method == SD_METHOD_RK4_PAPER && !sys->sync) so.method = SD_METHOD_RK4;
    /* The step-size control sees the state only: the state then takes
     * exactly the steps of the plain run of sys from (t0, y0), so the
     * exponent belongs to that trajectory, and the tangents ride on them. */
    so.error_dim = n;
    sd_solver *s = sd_solver_alloc(&ext, &so);
    int rc = s ? sd_solver_reset(s, t0, y) : SD_ERR_NOMEM;
    double sums[SD_LYAP_MAX] = {0}, logr[SD_LYAP_MAX], block[8] = {0};
    long total = opt->transient_periods + opt->periods;
    unsigned long events = 0;
    for (long p = 1; rc == SD_OK && p <= total; ++p) {
        rc = sd_solver_advance(s, t0 + p * period, NULL);
        if (rc != SD_OK) break;
        if (p > opt->transient_periods) events += sd_solver_get_stats(s).events;
        memcpy(y, sd_solver_state(s), N * sizeof(double));
        if (p == 1 && opt->first_period_state) memcpy(opt->first_period_state, y, n * sizeof(double));
        orthonormalise(y + n, e.P, n, e.np, k, logr);
        if (p > opt->transient_periods) {
            for (size_t c = 0; c < k; ++c) sums[c] += logr[c];
            long idx = (p - opt->transient_periods - 1) * 8 / (opt->periods > 0 ? opt->periods : 1);
            if (idx > 7) idx = 7;
            block[idx] += logr[0];
        }
        /* Continue from the renormalised tangent vectors; the discrete state
         * of the system is unchanged, so restarting is exact. */
        rc = sd_solver_reset(s, sd_solver_time(s), y);
    }
    out->status = rc;
    if (rc == SD_OK && opt->periods > 0) {
        double T = opt->periods * period;
        out->n = (int)k;
        out->time = T;
        for (size_t c = 0; c < k; ++c) out->exponent[c] = sums[c] / T;
        double sum = 0.0;
        for (size_t c = 0; c < k; ++c) sum += out->exponent[c];
        out->exponent_sum = sum;
        qsort(out->exponent, k, sizeof(double), cmp_desc);
        out->top_error = block_error(block, T);
        out->events = events;
    }
    sd_solver_free(s);
    ext_free(&e, y);
    return out->status;
}

/* ----- the gear model ---------------------------------------------------------- */

/* The run's solver options, as sd_simulate completes them: the exponent's
 * trajectory is then integrated exactly as the run's, rk4-paper included. */
static sd_solver_options gear_solver_options(const sd_gear_model *m, const sd_lyap_options *opt)
{
    sd_solver_options so = opt->solver;
    if (!sd_method_is_adaptive(so.method) && !(so.h_fixed > 0.0)) so.h_fixed = sd_gear_model_mesh_period(m) / 256.0;
    if (!so.max_events) {
        so.max_events = 1000;
        so.event_window = sd_gear_model_mesh_period(m);
    }
    return so;
}

/* The trajectory's discrete state at its start: a fresh one at tau = 0,
 * or the one a run handed over (start_state, at start_tau). Returns the
 * start time. */
static double start_discrete(sd_gear_sim *g, const sd_lyap_options *opt, const double *y0)
{
    if (!opt->start_state) {
        sd_gear_sim_start(g, 0.0, y0);
        return 0.0;
    }
    sd_gear_sim_copy_state(g, opt->start_state);
    return opt->start_tau;
}

int sd_gear_lyapunov(const sd_gear_model *m, const double *y0, const sd_lyap_options *opt, sd_lyap_result *out)
{
    memset(out, 0, sizeof *out);
    /* The compliant boundary impact's damping depends on the arrival
     * speed, a parameter the tangent data do not carry: unsupported. */
    if (sd_gear_model_params(m)->boundary == SD_BOUNDARY_COMPLIANT) return out->status = SD_ERR_BADARG;
    sd_lyap_options o = *opt;
    o.solver = gear_solver_options(m, opt);
    sd_gear_sim *g = sd_gear_sim_alloc(m, o.solver.method == SD_METHOD_RK4_PAPER);
    if (!g) return out->status = SD_ERR_NOMEM;
    double t0 = start_discrete(g, opt, y0);
    sd_tangent_system tan = sd_gear_sim_tangent();
    if (o.nexp > 2) o.nexp = 2;
    /* Periods count model periods (N mesh periods with a faulty tooth);
     * the tangents are still renormalised every mesh period. */
    long ncyc = sd_gear_model_cycles(m);
    o.transient_periods *= ncyc;
    o.periods *= ncyc;
    int rc = sd_lyapunov_variational(sd_gear_sim_system(g), &tan, t0, y0, sd_gear_model_mesh_period(m), &o, out);
    sd_gear_sim_free(g);
    return rc;
}

/* The contact side x implies, keeping `now` where x sits on a boundary. */
static sd_contact contact_of(const sd_gear_model *m, double x, sd_contact now)
{
    double D = sd_gear_model_params(m)->backlash;
    if (x > D) return SD_CONTACT_DRIVE;
    if (x < -D) return SD_CONTACT_BACK;
    if (x == D || x == -D) return now;
    return SD_CONTACT_NONE;
}

/* Two-trajectory estimate: a neighbour at distance d0, pulled back along
 * the separation after every mesh period (Wolf et al.'s scheme). */
int sd_gear_lyapunov_two_trajectory(const sd_gear_model *m, const double *y0, const sd_lyap_options *opt,
                                    sd_lyap_result *out)
{
    memset(out, 0, sizeof *out);
    if (sd_gear_model_params(m)->boundary == SD_BOUNDARY_COMPLIANT) return out->status = SD_ERR_BADARG;
    /* Renormalised every mesh period; transient and periods count model
     * periods (N mesh periods each with a faulty tooth). */
    double T = sd_gear_model_mesh_period(m), d0 = opt->d0 > 0.0 ? opt->d0 : 1e-8;
    long ncyc = sd_gear_model_cycles(m), transient = opt->transient_periods * ncyc, periods = opt->periods * ncyc;
    sd_solver_options so = gear_solver_options(m, opt);
    int paper = so.method == SD_METHOD_RK4_PAPER;
    sd_gear_sim *a = sd_gear_sim_alloc(m, paper), *b = sd_gear_sim_alloc(m, paper);
    sd_solver *sa = a ? sd_solver_alloc(sd_gear_sim_system(a), &so) : NULL;
    sd_solver *sb = b ? sd_solver_alloc(sd_gear_sim_system(b), &so) : NULL;
    int rc = (a && b && sa && sb) ? SD_OK : SD_ERR_NOMEM;
    double ya[2] = {y0[0], y0[1]}, yb[2];
    double t = 0.0;
    if (rc == SD_OK) {
        t = start_discrete(a, opt, ya);
        rc = sd_solver_reset(sa, t, ya);
        /* Let the reference settle first, then place the neighbour. */
        if (rc == SD_OK && transient > 0)
            rc = sd_solver_advance(sa, t + transient * T, NULL);
        t += transient * T;
    }
    double sum = 0.0, block[8] = {0};
    if (rc == SD_OK) {
        ya[0] = sd_solver_state(sa)[0];
        ya[1] = sd_solver_state(sa)[1];
        yb[0] = ya[0] + d0 / sqrt(2.0);
        yb[1] = ya[1] + d0 / sqrt(2.0);
        sd_gear_sim_copy_state(b, a);
        if (sd_gear_sim_contact(b) != contact_of(m, yb[0], sd_gear_sim_contact(b))) sd_gear_sim_start(b, t, yb);
        rc = sd_solver_reset(sb, t, yb);
    }
    unsigned long events = 0;
    for (long p = 1; rc == SD_OK && p <= periods; ++p) {
        double tn = t + p * T;
        rc = sd_solver_advance(sa, tn, NULL);
        if (rc == SD_OK) rc = sd_solver_advance(sb, tn, NULL);
        if (rc != SD_OK) break;
        const double *pa = sd_solver_state(sa), *pb = sd_solver_state(sb);
        double dx = pb[0] - pa[0], dv = pb[1] - pa[1], d = hypot(dx, dv);
        if (!(d > 0.0)) {
            dx = dv = d0 / sqrt(2.0);
            d = d0;
        }
        double l = log(d / d0);
        sum += l;
        long idx = (p - 1) * 8 / periods;
        block[idx > 7 ? 7 : idx] += l;
        events += sd_solver_get_stats(sa).events;
        yb[0] = pa[0] + d0 * dx / d;
        yb[1] = pa[1] + d0 * dv / d;
        /* The neighbour continues in the reference's discrete state; at
         * d0 ~ 1e-8 they differ only within d0 of a boundary. The
         * parameters of an impact interval the two share depend on the
         * state at its start, so they are pulled back with the state. */
        sd_gear_sim_pull_back(b, a, d0 / d);
        if (sd_gear_sim_contact(b) != contact_of(m, yb[0], sd_gear_sim_contact(b))) sd_gear_sim_start(b, tn, yb);
        rc = sd_solver_reset(sb, tn, yb);
        if (rc == SD_OK) {
            double yy[2] = {pa[0], pa[1]};
            rc = sd_solver_reset(sa, tn, yy);
        }
    }
    out->status = rc;
    if (rc == SD_OK && periods > 0) {
        double Tw = periods * T;
        out->n = 1;
        out->exponent[0] = sum / Tw;
        out->time = Tw;
        out->events = events;
        out->top_error = block_error(block, Tw);
    }
    sd_solver_free(sa);
    sd_solver_free(sb);
    sd_gear_sim_free(a);
    sd_gear_sim_free(b);
    return out->status;
}

int sd_gear_top_exponent(const sd_gear_model *m, const sd_gear_sim *end, double tau, const double *y0, long periods,
                         const sd_solver_options *solver, double *tle, double *tle_error)
{
    sd_lyap_options lo = sd_lyap_options_default();
    lo.transient_periods = 0;
    lo.periods = periods;
    lo.nexp = 1;
    lo.solver = *solver;
    lo.start_state = end;
    lo.start_tau = end ? tau : 0.0;
    sd_lyap_result lr;
    int rc = sd_gear_lyapunov(m, y0, &lo, &lr);
    if (rc != SD_OK) return rc;
    if (lr.n < 1) return SD_ERR_BADARG;
    *tle = lr.exponent[0];
    *tle_error = lr.top_error;
    return SD_OK;
}
