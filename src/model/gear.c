/* gear.c — the five-state gear-pair system: vector field, guards, time
 * events and the reset rules of boundary and switching impacts (Eq 36-40).
 *
 * The discrete state of a trajectory is (contact side, mesh segment, active
 * impact interval). Within one discrete state the vector field is smooth;
 * every change of it happens in handle_event at a located state event
 * (x = +-D) or at a scheduled time event (a mesh-cycle breakpoint, the peak
 * or end of an impact interval). docs/MODEL.md §5–§7 derive the rules.
 */
#include "spurdyn/gear.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../util/sine.h"

#define MAX_BREAKS 64

struct sd_gear_model {
    sd_gear_params p;
    double eps;                  /* contact ratio */
    /* Breakpoints over the model's period [0, N): the nb_cycle breakpoints
     * of one mesh cycle (breaks[0] = 0) repeated at c + b for every cycle
     * c < N; the first nb_cycle entries are the exact in-cycle phases. */
    double *breaks;
    int *switching;              /* +1: single->double (A), -1: double->single (B), 0: other */
    int *seg_const;              /* stiffness and friction factors constant on the segment */
    double *seg_val;             /* their values there, 3 a segment in MEMO_* order */
    size_t nbreaks;              /* N nb_cycle */
    size_t nb_cycle;
    size_t ncycles;              /* N: mesh cycles per period of the cycle functions */
    double span;                 /* N as a double: the phase length of the model's period */
    sd_mesh_cycle cycle;         /* the caller's cycle functions (thread-safe, read-only) */
    double period;               /* 2 pi / omega */
    double ste_amp;              /* eps omega^2; -(omega / 2 pi)^2 for a cycle's STE */
    double x_diverged;           /* |x| from which gear_rhs calls the run diverged: 1e6 (1 + D) */
    double hertz_c;              /* compression-time constant */
    double chi;                  /* damping coefficient of compliant boundary impacts */
};

typedef enum { STAGE_COMPRESSION, STAGE_RECOVERY } impact_stage;

typedef struct {
    int active;
    impact_stage stage;
    int sign;                    /* +1 drive flank, -1 back flank */
    double t0, ts, tr, t_peak, t_end;
    double f_start, f_peak;      /* magnitudes */
    double k_end;                /* stiffness at the interval's end (left limit) */
    /* Gradients of the parameters w.r.t. the state (x, v) at the start, for
     * the tangent dynamics (MODEL.md §9.6): the interval's force and its
     * stage and end times move with that state. */
    double d_fs[2], d_fp[2], d_ts[2], d_tr[2], d_ke[2];
} impact_interval;

/* The last value of one cycle function at (segment, in-segment phase): a
 * pure-function memo, so a hit returns exactly what the call would. Within
 * one DOPRI5 step the last two stages share their time, and the tangent
 * system of the TLE evaluates the Jacobian at the (t, y) of every
 * right-hand-side call, so about a third of the table lookups repeat. */
typedef struct {
    size_t seg;
    double s;                    /* NaN: empty */
    double v;
} cycle_memo;

enum { MEMO_STIFFNESS, MEMO_FRICTION_DRIVE, MEMO_FRICTION_BACK, MEMO_COUNT };
/* A compliant boundary impact in progress (MODEL.md §7.8): the Hertz
 * contact with hysteretic damping acts while the teeth overlap past +-D. */
typedef struct {
    int active;
    int sign;                    /* +1 drive flank, -1 back flank */
    int recovering;              /* past the deepest penetration */
    double v0;                   /* approach speed at arrival (> 0) */
} boundary_contact;

/* What the last event did to the parameter tangents (the tangent of the
 * state at the interval's start). */
typedef enum { TANGENT_CLEAR, TANGENT_KEEP, TANGENT_START } tangent_param;

struct sd_gear_sim {
    const sd_gear_model *m;
    sd_system sys;
    int paper;                   /* rk4-paper semantics */
    sd_contact contact;
    size_t seg;                  /* current mesh segment */
    double seg_cycle;            /* integer cycle number of the current segment */
    double t_seg_end;            /* time of the segment's end */
    impact_interval imp;
    boundary_contact bc;
    double ev_peak, ev_impulse;  /* force carried by the last event (sd_gear_sim_event_impact) */
    unsigned long counts[SD_EV_KIND_COUNT];
    unsigned long impacts_started, impacts_truncated;
    double reset_jac[4];         /* Jacobian of the last reset map (row-major) */
    /* Memos of the hot path (gear_rhs, gear_jacobian): per trajectory, so
     * no state is shared between threads. exc_t is NaN when empty. */
    cycle_memo memo[MEMO_COUNT];
    double exc_t, exc_v;         /* tau and sin(omega tau + phase), or d2e/ds2 of the cycle's STE */
    tangent_param ev_param;      /* the last event's effect on the parameter tangents */
    int ev_started;              /* the last event started an impact interval */
    double ev_dtau[2];           /* gradient of the last time event's time w.r.t. the interval's start state */
};

/* ----- names --------------------------------------------------------------- */

const char *sd_gear_event_name(int kind)
{
    static const char *names[SD_EV_KIND_COUNT] = {
        "none", "drive_mesh_in", "drive_separation", "back_contact_in", "back_separation",
        "drive_contact_loss", "back_contact_loss", "switch_single_to_double",
        "switch_double_to_single", "switch_free", "impact_peak", "impact_end", "segment",
        "boundary_peak", "boundary_release", "boundary_capture"};
    return (kind >= 0 && kind < SD_EV_KIND_COUNT) ? names[kind] : "unknown";
}

const char *sd_mesh_state_name(int state)
{
    static const char *names[SD_STATE_COUNT] = {"drive_single", "drive_double", "disengaged",
                                                "back_single", "back_double"};
    return (state >= 0 && state < SD_STATE_COUNT) ? names[state] : "unknown";
}

/* ----- impact formulas ------------------------------------------------------ */

double sd_hertz_beta_constant(void)
{
    double beta = tgamma(0.4) * tgamma(0.5) / tgamma(0.9);
    return 0.4 * beta * pow(1.25, 0.4);
}

double sd_hertz_compression_time(double kappa, double v0, sd_hertz_constant c)
{
    double cc = c == SD_HERTZ_PAPER ? 1.88 : sd_hertz_beta_constant();
    return cc * pow(kappa, -0.4) * pow(v0, -0.2);
}

double sd_hertz_peak_force(double kappa, double v0)
{
    return pow(1.25, 0.6) * pow(kappa, 0.4) * pow(v0, 1.2);
}

double sd_boundary_impact_force(double kappa, double restitution, double v)
{
    double e2 = restitution * restitution;
    return pow(1.25 * (1.0 - e2), 0.6) * pow(kappa, 0.4) * pow(fabs(v), 1.2);
}

/* Phi(chi, e) = ln((1 + chi) / (1 - chi e)) - chi (1 + e): zero where a free
 * Hunt-Crossley impact with coefficient chi rebounds with restitution e
 * (the first integral, MODEL.md §7.8). Increasing in e on (0, 1/chi). */
static double crossley_phi(double chi, double e)
{
    return log1p(chi) - log1p(-chi * e) - chi * (1.0 + e);
}

/* Bisection on (0, hi) for the sign change of Phi in e (of_chi 0, chi
 * fixed at p) or in chi (of_chi 1, e fixed at p), to width tol (relative to
 * hi with rel). */
static double crossley_root(double p, int of_chi, double hi, double tol, int rel)
{
    double lo = 0.0;
    for (int i = 0; i < 200 && hi - lo > (rel ? tol * hi : tol); ++i) {
        double mid = 0.5 * (lo + hi);
        if ((of_chi ? crossley_phi(mid, p) : crossley_phi(p, mid)) > 0.0) hi = mid;
        else lo = mid;
    }
    return 0.5 * (lo + hi);
}

double sd_hertz_crossley_restitution(double chi)
{
    if (!(chi > 0.0)) return 1.0;
    return crossley_root(chi, 0, chi > 1.0 ? 1.0 / chi : 1.0, 1e-17, 0);
}

/* The chi whose free impact rebounds with e: the root of Phi(., e) in
 * (0, 1/e); Phi < 0 below it (Phi ~ chi^2 (e^2 - 1) / 2 near 0). */
static double crossley_matched(double e) { return crossley_root(e, 1, 1.0 / e, 1e-17, 1); }

double sd_hertz_dissipation(sd_dissipation_law law, double restitution)
{
    double e = restitution;
    if (!(e < 1.0)) return 0.0;
    switch (law) {
    case SD_DISSIPATION_LANKARANI_NIKRAVESH: return 0.75 * (1.0 - e * e);
    case SD_DISSIPATION_FLORES: return 1.6 * (1.0 - e) / e;
    default: return crossley_matched(e);
    }
}

/* ----- the model ------------------------------------------------------------ */

static double unit_fn(double s, void *ctx)
{
    (void)s, (void)ctx;
    return 1.0;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void sd_gear_model_free(sd_gear_model *m)
{
    if (!m) return;
    free(m->breaks);
    free(m->switching);
    free(m->seg_const);
    free(m->seg_val);
    free(m);
}

/* The per-segment tables for nb segments; 0 when out of memory. */
static int alloc_tables(sd_gear_model *m, size_t nb)
{
    m->breaks = malloc(nb * sizeof *m->breaks);
    m->switching = malloc(nb * sizeof *m->switching);
    m->seg_const = malloc(nb * sizeof *m->seg_const);
    m->seg_val = malloc(3 * nb * sizeof *m->seg_val);
    return m->breaks && m->switching && m->seg_const && m->seg_val;
}

#define FAIL(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); sd_gear_model_free(m); return NULL; } while (0)
#define FAIL_QUIET() do { sd_gear_model_free(m); return NULL; } while (0)

/* Validates the parameters and stores them. */
static int set_params(sd_gear_model *m, const sd_gear_params *p, char *err, size_t errlen)
{
#define BAD(...) do { if (err && errlen) snprintf(err, errlen, __VA_ARGS__); return 1; } while (0)
    if (!(p->omega > 0.0) || !isfinite(p->omega)) BAD("omega must be > 0");
    if (!(p->backlash > 0.0) || !isfinite(p->backlash)) BAD("backlash must be > 0");
    if (!(p->damping >= 0.0) || !isfinite(p->damping)) BAD("damping must be >= 0");
    if (!isfinite(p->load) || !isfinite(p->ste) || !isfinite(p->ste_phase) || !isfinite(p->mesh_phase))
        BAD("load, ste and phases must be finite");
    if (!(p->restitution > 0.0 && p->restitution <= 1.0)) BAD("restitution must be in (0, 1]");
    if (!(p->hertz_ratio > 0.0) || !isfinite(p->hertz_ratio)) BAD("Hertz ratio must be > 0");
    if (!(p->stick_velocity >= 0.0)) BAD("stick velocity must be >= 0");
    if (p->boundary != SD_BOUNDARY_INSTANTANEOUS && p->boundary != SD_BOUNDARY_COMPLIANT) BAD("unknown boundary-impact model");
    if (p->switching_start != SD_SWITCHING_START_ANY && p->switching_start != SD_SWITCHING_START_APPROACH)
        BAD("unknown switching-impact start rule");
#undef BAD
    m->p = *p;
    return 0;
}

/* What follows from the parameters and the cycle's excitation form; chi
 * (a root of Crossley's relation, about 30 k instructions) only when
 * `from` (the model m was copied from) has another dissipation law or
 * restitution, as a sweep over the speed has not. */
static void derive(sd_gear_model *m, const sd_gear_model *from)
{
    const sd_gear_params *p = &m->p;
    m->period = 2.0 * M_PI / p->omega;
    m->ste_amp = m->cycle.ste_curvature ? -(p->omega / (2.0 * M_PI)) * (p->omega / (2.0 * M_PI))
                                        : p->ste * p->omega * p->omega;
    m->x_diverged = 1e6 * (1.0 + p->backlash);
    m->hertz_c = p->hertz_constant == SD_HERTZ_PAPER ? 1.88 : sd_hertz_beta_constant();
    if (!from || from->p.dissipation != p->dissipation || from->p.restitution != p->restitution)
        m->chi = sd_hertz_dissipation(p->dissipation, p->restitution);
}

sd_gear_model *sd_gear_model_alloc(const sd_gear_params *p, const sd_mesh_cycle *cycle, char *err,
                                   size_t errlen)
{
    sd_gear_model *m = calloc(1, sizeof *m);
    if (!m) FAIL("out of memory");
    if (set_params(m, p, err, errlen)) FAIL_QUIET();
    if (!cycle || !cycle->stiffness) FAIL("no mesh stiffness given");
    m->eps = cycle->contact_ratio;
    if (!(m->eps > 1.0 && m->eps < 2.0)) FAIL("contact ratio %.6g outside (1, 2)", m->eps);

    double b[MAX_BREAKS];
    size_t nb = 0;
    b[nb++] = 0.0;
    b[nb++] = m->eps - 1.0;
    for (size_t i = 0; i < cycle->nextra && nb < MAX_BREAKS; ++i)
        b[nb++] = cycle->extra_breaks[i] - floor(cycle->extra_breaks[i]);
    qsort(b, nb, sizeof(double), cmp_double);
    if (cycle->cycles < 0 || cycle->cycles > SD_MESH_MAX_CYCLES)
        FAIL("%d mesh cycles per period outside 1 .. %d", cycle->cycles, SD_MESH_MAX_CYCLES);
    m->ncycles = cycle->cycles > 1 ? (size_t)cycle->cycles : 1;
    m->span = (double)m->ncycles;
    double one[MAX_BREAKS];
    int sw_one[MAX_BREAKS];
    size_t n1 = 0;
    for (size_t i = 0; i < nb; ++i) {
        if (n1 && b[i] - one[n1 - 1] < 1e-12) continue;
        if (b[i] > 1.0 - 1e-12) continue;
        one[n1] = b[i];
        sw_one[n1] = b[i] == 0.0 ? +1 : (fabs(b[i] - (m->eps - 1.0)) < 1e-12 ? -1 : 0);
        if (sw_one[n1] == -1) one[n1] = m->eps - 1.0;
        n1++;
    }
    m->nb_cycle = n1;
    m->nbreaks = n1 * m->ncycles;
    if (!alloc_tables(m, m->nbreaks)) FAIL("out of memory");
    /* Every mesh cycle has the same switching points (A, B) and pitch
     * crossings; only the stiffness between them differs from cycle to
     * cycle (a faulty tooth). c + b is exact for c = 0. */
    for (size_t c = 0; c < m->ncycles; ++c)
        for (size_t i = 0; i < n1; ++i) {
            m->breaks[c * n1 + i] = c ? (double)c + one[i] : one[i];
            m->switching[c * n1 + i] = sw_one[i];
        }

    m->cycle = *cycle;
    m->cycle.extra_breaks = NULL;
    m->cycle.nextra = 0;
    if (!m->cycle.friction_drive) m->cycle.friction_drive = unit_fn;
    if (!m->cycle.friction_back) m->cycle.friction_back = unit_fn;
    /* The cycle must stay physical: positive stiffness and friction factor. */
    for (size_t c = 0; c < m->ncycles; ++c)
    for (int j = 0; j < 4000; ++j) {
        double s = (double)c + (j + 0.5) / 4000.0;
        double k = m->cycle.stiffness(s, m->cycle.ctx);
        double hd = m->cycle.friction_drive(s, m->cycle.ctx), hk = m->cycle.friction_back(s, m->cycle.ctx);
        if (!(k > 0.0) || !isfinite(k)) FAIL("mesh stiffness must stay positive and finite over the cycle (k(%.4f) = %.6g)", s, k);
        if (!(hd > 0.0 && hk > 0.0) || !isfinite(hd) || !isfinite(hk))
            FAIL("friction factor 1 + sum(lambda mu g L) must stay positive (friction too large at s = %.4f)", s);
    }

    /* Segments where the cycle functions are constant (a rectangular or
     * constant stiffness, no or constant friction): there the field is
     * linear with constant coefficients (sd_gear_sim_linear). Decided by
     * exact equality at 33 points across the segment, which a smooth
     * non-constant function of the phase does not pass. */
    for (size_t i = 0; i < m->nbreaks; ++i) {
        double lo = m->breaks[i], hi = i + 1 < m->nbreaks ? m->breaks[i + 1] : m->span, v[3] = {0, 0, 0};
        int same = 1;
        for (int j = 0; j <= 32 && same; ++j) {
            double s = lo + (hi - lo) * (0.001 + 0.998 * j / 32.0);
            double w[3] = {m->cycle.stiffness(s, m->cycle.ctx), m->cycle.friction_drive(s, m->cycle.ctx),
                           m->cycle.friction_back(s, m->cycle.ctx)};
            for (int q = 0; q < 3; ++q) {
                if (j == 0) v[q] = w[q];
                else if (w[q] != v[q]) same = 0;
            }
        }
        m->seg_const[i] = same;
        memcpy(m->seg_val + 3 * i, v, sizeof v);
    }

    derive(m, NULL);
    return m;
}

sd_gear_model *sd_gear_model_with_params(const sd_gear_model *base, const sd_gear_params *p, char *err,
                                         size_t errlen)
{
    sd_gear_model *m = malloc(sizeof *m);
    if (!m) FAIL("out of memory");
    *m = *base;
    /* Own copies of the breakpoint arrays: the two models are freed apart. */
    size_t nb = base->nbreaks;
    if (!alloc_tables(m, nb)) FAIL("out of memory");
    memcpy(m->breaks, base->breaks, nb * sizeof *m->breaks);
    memcpy(m->switching, base->switching, nb * sizeof *m->switching);
    memcpy(m->seg_const, base->seg_const, nb * sizeof *m->seg_const);
    memcpy(m->seg_val, base->seg_val, 3 * nb * sizeof *m->seg_val);
    if (set_params(m, p, err, errlen)) FAIL_QUIET();
    derive(m, base);
    return m;
}

/* Phase reduced into the model's period [0, N); plain s - floor(s) for N = 1. */
static double reduce_span(const sd_gear_model *m, double s)
{
    if (m->ncycles == 1) return s - floor(s);
    double r = s - m->span * floor(s / m->span);
    return r >= m->span ? 0.0 : r;
}

const sd_gear_params *sd_gear_model_params(const sd_gear_model *m) { return &m->p; }
double sd_gear_model_stiffness(const sd_gear_model *m, double s)
{
    return m->cycle.stiffness(reduce_span(m, s), m->cycle.ctx);
}
double sd_gear_model_friction(const sd_gear_model *m, int contact, double s)
{
    return (contact < 0 ? m->cycle.friction_back : m->cycle.friction_drive)(reduce_span(m, s), m->cycle.ctx);
}
double sd_gear_model_mesh_period(const sd_gear_model *m) { return m->period; }
int sd_gear_model_cycles(const sd_gear_model *m) { return (int)m->ncycles; }
double sd_gear_model_period(const sd_gear_model *m) { return m->ncycles == 1 ? m->period : m->span * m->period; }

static double phase_of(const sd_gear_model *m, double t)
{
    return m->p.omega * t / (2.0 * M_PI) + m->p.mesh_phase;
}

static double time_of(const sd_gear_model *m, double phase)
{
    return (phase - m->p.mesh_phase) * m->period;
}

static double seg_hi(const sd_gear_model *m, size_t i)
{
    return i + 1 < m->nbreaks ? m->breaks[i + 1] : m->span;
}

/* Segment of the phase frac in [0, N): its mesh cycle first, then the
 * breakpoints of that cycle only. */
static size_t locate_segment(const sd_gear_model *m, double frac)
{
    size_t c = 0;
    if (m->ncycles > 1) {
        double fc = floor(frac);
        c = fc <= 0.0 ? 0 : (fc >= m->span ? m->ncycles - 1 : (size_t)fc);
    }
    size_t i = c * m->nb_cycle, end = (c + 1) * m->nb_cycle;
    while (i + 1 < end && frac >= m->breaks[i + 1]) ++i;
    return i;
}

/* The integer part of phase ph in whole model periods (multiples of N). */
static double period_start(const sd_gear_model *m, double ph)
{
    return m->ncycles == 1 ? floor(ph) : m->span * floor(ph / m->span);
}

/* Cycle function f in segment seg at in-segment phase s. The phase is kept
 * a hair inside the segment so that a stage exactly on a breakpoint sees
 * this segment's side of a jump (the left limit at the segment's end). */
static double eval_seg(const sd_gear_model *m, double (*f)(double, void *), size_t seg, double s)
{
    double lo = m->breaks[seg], hi = seg_hi(m, seg), margin = 1e-13;
    if (s < lo + margin) s = lo + margin;
    if (s > hi - margin) s = hi - margin;
    return f(s, m->cycle.ctx);
}

/* eval_seg through the trajectory's memo (which = MEMO_*); a constant
 * segment (rectangular stiffness, friction none) needs no call at all. */
static inline double eval_seg_memo(sd_gear_sim *g, int which, size_t seg, double s)
{
    const sd_gear_model *m = g->m;
    if (m->seg_const[seg]) return m->seg_val[3 * seg + (size_t)which];
    cycle_memo *c = &g->memo[which];
    if (c->s == s && c->seg == seg) return c->v;
    double (*f)(double, void *) = which == MEMO_STIFFNESS        ? m->cycle.stiffness
                                  : which == MEMO_FRICTION_DRIVE ? m->cycle.friction_drive
                                                                 : m->cycle.friction_back;
    c->seg = seg;
    c->s = s;
    c->v = eval_seg(m, f, seg, s);
    return c->v;
}

int sd_gear_model_double_zone(const sd_gear_model *m, double tau)
{
    double ph = phase_of(m, tau);
    return ph - floor(ph) < m->eps - 1.0; /* the zones repeat every mesh cycle */
}

/* ----- one trajectory -------------------------------------------------------- */

/* Mesh segment and in-segment phase at time t. Event-accurate runs use the
 * stored segment (left limits at a breakpoint the step lands on); rk4-paper
 * looks the phase up, as a program evaluating k(t) directly would. */
static inline size_t segment_at(const sd_gear_sim *g, double t, double *s)
{
    double ph = phase_of(g->m, t);
    if (!g->paper) {
        *s = ph - g->seg_cycle;
        return g->seg;
    }
    double frac = ph - period_start(g->m, ph);
    *s = frac;
    return locate_segment(g->m, frac);
}

/* The contact side the position x alone says: in mesh past +-D. */
static sd_contact contact_at(const sd_gear_model *m, double x)
{
    double D = m->p.backlash;
    return x >= D ? SD_CONTACT_DRIVE : (x <= -D ? SD_CONTACT_BACK : SD_CONTACT_NONE);
}

static double backlash_fn(const sd_gear_model *m, sd_contact c, double x)
{
    return c == SD_CONTACT_DRIVE ? x - m->p.backlash : x + m->p.backlash;
}

/* The interval's stage at t: rk4-paper decides it at every evaluation,
 * event-accurate runs switch it at the located peak. */
static int in_compression(const sd_gear_sim *g, double t)
{
    return g->paper ? t - g->imp.t0 <= g->imp.ts : g->imp.stage == STAGE_COMPRESSION;
}

/* c = F_me / F_pk (unclamped) of the recovery stage: the meshing force the
 * current state would have at the interval's end over the peak. */
static double recovery_ratio(const sd_gear_sim *g, const double *y)
{
    const impact_interval *im = &g->imp;
    double f_end = im->sign * (im->k_end * backlash_fn(g->m, g->contact, y[0]) + g->m->p.damping * y[1]);
    return f_end / im->f_peak;
}

/* Magnitude of the impact-interval force at t (Eq 21-23). */
static double impact_force(const sd_gear_sim *g, double t, const double *y)
{
    const impact_interval *im = &g->imp;
    const sd_gear_model *m = g->m;
    double u = t - im->t0;
    if (in_compression(g, t)) {
        double phi_s = asin(im->f_start / im->f_peak);
        double span = m->p.profile == SD_PROFILE_PAPER ? M_PI - 2.0 * phi_s : 0.5 * M_PI - phi_s;
        return im->f_peak * sin(phi_s + span * u / im->ts);
    }
    /* Recovery towards the meshing force the current state would have at the
     * interval's end, so F is continuous when the interval closes. */
    double c = recovery_ratio(g, y);
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    return im->f_peak * cos(acos(c) * (u - im->ts) / im->tr);
}

/* Magnitude of the compliant contact force at the penetration
 * delta = sign x - D: Hertz with Hunt-Crossley damping, never pulling. */
static double boundary_force(const sd_gear_sim *g, const double *y)
{
    const sd_gear_model *m = g->m;
    const boundary_contact *b = &g->bc;
    double d = b->sign * y[0] - m->p.backlash, dd = b->sign * y[1];
    if (!(d > 0.0)) return 0.0;
    double f = m->p.hertz_ratio * d * sqrt(d) * (1.0 + m->chi * dd / b->v0);
    return f > 0.0 ? f : 0.0;
}

static int impact_on(const sd_gear_sim *g, double t)
{
    if (!g->imp.active) return 0;
    return g->paper ? t <= g->imp.t_end : 1;
}

/* h F in mesh in general: the cycle functions at the phase, impacts. */
static __attribute__((noinline)) double contact_term(sd_gear_sim *g, double t, const double *y)
{
    const sd_gear_model *m = g->m;
    double s;
    size_t seg = segment_at(g, t, &s);
    double h = eval_seg_memo(g, g->contact == SD_CONTACT_DRIVE ? MEMO_FRICTION_DRIVE : MEMO_FRICTION_BACK, seg, s);
    double F;
    if (g->bc.active) {
        F = g->bc.sign * boundary_force(g, y);
    } else if (impact_on(g, t)) {
        F = g->imp.sign * impact_force(g, t, y);
    } else {
        double k = eval_seg_memo(g, MEMO_STIFFNESS, seg, s);
        F = k * backlash_fn(m, g->contact, y[0]) + m->p.damping * y[1];
    }
    return h * F;
}

/* In mesh on a constant segment (rectangular stiffness, friction none or
 * constant) outside impacts: the contact term from the values stored per
 * segment, no phase (the same operations as contact_term there). */
static inline int on_constant_segment(const sd_gear_sim *g)
{
    return !g->paper && g->m->seg_const[g->seg] && !g->bc.active && !g->imp.active;
}

static inline double constant_contact_term(const sd_gear_sim *g, const double *y)
{
    const sd_gear_model *m = g->m;
    const double *c = m->seg_val + 3 * g->seg;
    double h = c[g->contact == SD_CONTACT_DRIVE ? MEMO_FRICTION_DRIVE : MEMO_FRICTION_BACK];
    return h * (c[MEMO_STIFFNESS] * backlash_fn(m, g->contact, y[0]) + m->p.damping * y[1]);
}

static __attribute__((noinline)) int gear_rhs_general(double t, const double *y, double *f, void *params)
{
    sd_gear_sim *g = params;
    const sd_gear_model *m = g->m;
    /* Far outside the backlash the model means nothing: a diverging run
     * (an unstable fixed step, say) stops here with a clear status. */
    if (!(fabs(y[0]) < m->x_diverged) || !(fabs(y[1]) < 1e12)) return SD_RHS_DIVERGED;
    f[0] = y[1];
    if (!(g->exc_t == t)) {
        g->exc_t = t;
        if (m->cycle.ste_curvature) {
            double ph = phase_of(m, t);
            g->exc_v = m->cycle.ste_curvature(reduce_span(m, ph), m->cycle.ctx);
        } else {
            g->exc_v = sd_sin(m->p.omega * t + m->p.ste_phase);
        }
    }
    double a = m->p.load + m->ste_amp * g->exc_v;
    if (g->contact != SD_CONTACT_NONE) a -= on_constant_segment(g) ? constant_contact_term(g, y) : contact_term(g, t, y);
    f[1] = a;
    return 0;
}

/* gear_rhs_general's harmonic, free-flight and constant-segment path (the same
 * operations, bits) without a stack frame; the rest a tail call into it. */
static int gear_rhs(double t, const double *y, double *f, void *params)
{
    sd_gear_sim *g = params;
    const sd_gear_model *m = g->m;
    double x = m->p.omega * t + m->p.ste_phase;
    if (m->cycle.ste_curvature || !(fabs(x) < SD_SIN_INLINE_MAX) ||
        (g->contact != SD_CONTACT_NONE && !on_constant_segment(g)))
        return gear_rhs_general(t, y, f, params);
    if (!(fabs(y[0]) < m->x_diverged) || !(fabs(y[1]) < 1e12)) return SD_RHS_DIVERGED;
    f[0] = y[1];
    if (!(g->exc_t == t)) {
        g->exc_t = t;
        g->exc_v = sd_sin_inline(x);
    }
    double a = m->p.load + m->ste_amp * g->exc_v;
    if (g->contact != SD_CONTACT_NONE) a -= constant_contact_term(g, y);
    f[1] = a;
    return 0;
}

static void gear_guards(double t, const double *y, double *gv, int *dir, void *params)
{
    const sd_gear_sim *g = params;
    double D = g->m->p.backlash;
    (void)t;
    gv[0] = y[0] - D;
    gv[1] = y[0] + D;
    /* Armed directions by contact + 1 (back, none, drive): in free flight
     * both flanks, in contact the separation from it. */
    static const int arm[3][2] = {{0, +1}, {+1, -1}, {-1, 0}};
    dir[0] = arm[g->contact + 1][0];
    dir[1] = arm[g->contact + 1][1];
    if (g->sys.nguards > 2) {
        /* Compliant boundary impact: the penetration rate sign * v falls
         * through 0 at the deepest point; rising again after it, the pair
         * turned back inside the flank (capture). */
        gv[2] = y[1];
        dir[2] = g->bc.active ? g->bc.sign * (g->bc.recovering ? +1 : -1) : 0;
    }
}

static double gear_next_time(double t, void *params)
{
    const sd_gear_sim *g = params;
    double next = g->t_seg_end;
    if (g->imp.active) {
        double ti = g->imp.stage == STAGE_COMPRESSION ? g->imp.t_peak : g->imp.t_end;
        if (ti < next) next = ti;
    }
    return next > t ? next : nextafter(t, INFINITY);
}

static void set_segment(sd_gear_sim *g, size_t seg, double cycle)
{
    g->seg = seg;
    g->seg_cycle = cycle;
    g->t_seg_end = time_of(g->m, cycle + seg_hi(g->m, seg));
}

/* Into the segment after the current one (after the last, the first of the
 * next model period). */
static void next_segment(sd_gear_sim *g)
{
    if (g->seg + 1 == g->m->nbreaks) set_segment(g, 0, g->seg_cycle + g->m->span);
    else set_segment(g, g->seg + 1, g->seg_cycle);
}


/* The next switching breakpoint strictly after segment `seg` of `cycle`:
 * its time. Used to bound an impact interval. */
static double next_switch_time(const sd_gear_model *m, size_t seg, double cycle)
{
    for (size_t k = 1; k <= m->nbreaks; ++k) {
        size_t j = (seg + k) % m->nbreaks;
        double cyc = cycle + m->span * (double)((seg + k) / m->nbreaks);
        if (m->switching[j]) return time_of(m, cyc + m->breaks[j]);
    }
    return INFINITY;
}

/* The segment that holds the left limit at time t, and the in-segment
 * phase there: at (or rounding-close to) a breakpoint, the previous
 * segment. */
static size_t left_segment(const sd_gear_model *m, double t, double *frac)
{
    double ph = phase_of(m, t);
    *frac = ph - period_start(m, ph);
    size_t i = locate_segment(m, *frac);
    if (*frac - m->breaks[i] < 1e-12) {
        if (i == 0) {
            i = m->nbreaks - 1;
            *frac += m->span;
        } else {
            --i;
        }
    }
    return i;
}

/* Stiffness at time t as a left limit (t may be a breakpoint). */
static double stiffness_left(const sd_gear_model *m, double t)
{
    double frac;
    size_t i = left_segment(m, t, &frac);
    return eval_seg(m, m->cycle.stiffness, i, frac);
}

/* dk/dtau at time t as a left limit: a difference quotient inside the
 * segment that holds the left limit, since the cycle may jump at its ends. */
static double stiffness_rate_left(const sd_gear_model *m, double t)
{
    double frac;
    size_t i = left_segment(m, t, &frac);
    double lo = m->breaks[i], hi = seg_hi(m, i), hs = 1e-6;
    double a = fmax(lo, frac - hs), b = fmin(hi, frac + hs);
    if (!(b > a)) return 0.0;
    double ka = eval_seg(m, m->cycle.stiffness, i, a), kb = eval_seg(m, m->cycle.stiffness, i, b);
    return (kb - ka) / (b - a) / m->period;
}

/* A switching point is passed at time t while in contact: start the Hertz
 * impact interval if the impact force exceeds the meshing force (Eq 17-23).
 * seg_before: the segment that ended at t (its stiffness's left limit
 * there is the impact's start). */
static void start_switching_impact(sd_gear_sim *g, double t, const double *y, size_t seg_before)
{
    const sd_gear_model *m = g->m;
    const sd_gear_params *p = &m->p;
    g->imp.active = 0;
    double v0 = fabs(y[1]);
    if (!p->impact || !(v0 > 0.0)) return;
    int sign = g->contact == SD_CONTACT_DRIVE ? 1 : -1;
    /* The paper's v0 = |x'| ignores the direction; `approach` asks that
     * the teeth close in on each other (the deflection sign x - D grows). */
    if (p->switching_start == SD_SWITCHING_START_APPROACH && !(sign * y[1] > 0.0)) return;
    double fx = backlash_fn(m, g->contact, y[0]);
    double k_before = eval_seg(m, m->cycle.stiffness, seg_before, seg_hi(m, seg_before));
    double f_start = sign * (k_before * fx + p->damping * y[1]);
    double f_peak = sd_hertz_peak_force(p->hertz_ratio, v0);
    double ts = m->hertz_c * pow(p->hertz_ratio, -0.4) * pow(v0, -0.2);
    double tr = m->hertz_c * pow(p->hertz_ratio, -0.4) * pow(p->restitution * v0, -0.2);
    double avail = next_switch_time(m, g->seg, g->seg_cycle) - t;
    int truncated = 0;
    if (ts + tr > avail) {
        double scale = avail / (ts + tr);
        ts *= scale;
        tr *= scale;
        truncated = 1;
    }
    double k_end = stiffness_left(m, t + ts + tr);
    double f_end = sign * (k_end * fx + p->damping * y[1]);
    if (!(f_peak > f_start && f_peak > f_end) || !(ts > 0.0 && tr > 0.0)) return;
    g->imp = (impact_interval){.active = 1, .stage = STAGE_COMPRESSION, .sign = sign, .t0 = t, .ts = ts,
                               .tr = tr, .t_peak = t + ts, .t_end = t + ts + tr,
                               .f_start = f_start > 0.0 ? f_start : 0.0, .f_peak = f_peak, .k_end = k_end};
    impact_interval *im = &g->imp;
    /* Sensitivities to (x, v) at the start (those to x of F_max and the
     * times are 0). A shortened interval ends at the next switching point
     * whatever v0: its tau_s and tau_r keep the ratio 1 : e_r^(-1/5), so
     * they and k_end are then fixed. */
    double sv = y[1] > 0.0 ? 1.0 : -1.0; /* dv0/dv */
    im->d_fs[0] = f_start > 0.0 ? sign * k_before : 0.0;
    im->d_fs[1] = f_start > 0.0 ? sign * p->damping : 0.0;
    im->d_fp[1] = 1.2 * f_peak / v0 * sv;
    im->d_ts[1] = truncated ? 0.0 : -0.2 * ts / v0 * sv;
    im->d_tr[1] = truncated ? 0.0 : -0.2 * tr / v0 * sv;
    im->d_ke[1] = truncated ? 0.0 : stiffness_rate_left(m, t + ts + tr) * (im->d_ts[1] + im->d_tr[1]);
    g->ev_started = 1;
    g->impacts_started++;
    if (truncated) g->impacts_truncated++;
}

/* Into the next segment across the breakpoint reached at t: at a switching
 * point the switch's kind, and the switching impact it may start (none
 * while not meshing: disengaged or in a boundary impact); SD_EV_NONE at
 * another breakpoint. */
static int pass_breakpoint(sd_gear_sim *g, double t, const double *y)
{
    size_t before = g->seg;
    next_segment(g);
    int sw = g->m->switching[g->seg];
    if (!sw) return SD_EV_NONE;
    if (g->contact == SD_CONTACT_NONE || g->bc.active) return SD_EV_SWITCH_FREE;
    start_switching_impact(g, t, y, before);
    return sw > 0 ? SD_EV_SWITCH_SINGLE_TO_DOUBLE : SD_EV_SWITCH_DOUBLE_TO_SINGLE;
}

/* Put x exactly on the boundary it was located at (a located event lies
 * within the solver's tolerance of it, and solver.tol is at most 1e-4); a
 * state found far past it (an event taken late, at the start of a step,
 * after an unstable fixed step) keeps its x so that a diverging run is
 * seen as one. */
static void snap_to_boundary(const sd_gear_model *m, double *y, int side)
{
    double b = side * m->p.backlash;
    if (fabs(y[0] - b) <= 1e-3 * (1.0 + m->p.backlash)) y[0] = b;
}

/* Boundary impact arriving at x = +D (side +1) or x = -D (side -1) from
 * disengagement (Eq 26, 29-33). Returns the event kind. */
static int boundary_impact(sd_gear_sim *g, double t, double *y, int side)
{
    const sd_gear_model *m = g->m;
    const sd_gear_params *p = &m->p;
    snap_to_boundary(m, y, side);
    sd_contact enter = side > 0 ? SD_CONTACT_DRIVE : SD_CONTACT_BACK;
    int kind_in = side > 0 ? SD_EV_DRIVE_MESH_IN : SD_EV_BACK_CONTACT_IN;
    int kind_out = side > 0 ? SD_EV_DRIVE_SEPARATION : SD_EV_BACK_SEPARATION;
    if (!p->impact) {
        g->contact = enter;
        return kind_in;
    }
    double v = y[1];
    double s;
    size_t seg = segment_at(g, t, &s);
    double h = eval_seg(m, side > 0 ? m->cycle.friction_drive : m->cycle.friction_back, seg, s);
    /* Quasi-static normal force that the impact must exceed to rebound:
     * |[F_N]_m| = |[F_N]_c| = Fbar / h (Eq 26 in dimensionless form). */
    double critical = p->load > 0.0 ? p->load / h : 0.0;
    double peak = sd_hertz_peak_force(p->hertz_ratio, fabs(v));
    if (p->boundary == SD_BOUNDARY_COMPLIANT) {
        /* The contact's own force decides (its elastic peak, not Eq 29's
         * energy-loss force, which vanishes for e_r = 1), and the contact
         * law, not a reset, makes the rebound (MODEL.md §7.8). */
        g->contact = enter;
        if (peak > critical && fabs(v) > p->stick_velocity) {
            g->bc = (boundary_contact){1, side, 0, fabs(v)};
            return kind_out;
        }
        return kind_in;
    }
    g->ev_peak = side * peak;
    double fi = sd_boundary_impact_force(p->hertz_ratio, p->restitution, v);
    if (fi > critical && fabs(v) > p->stick_velocity) {
        y[1] = -p->restitution * v;
        g->reset_jac[3] = -p->restitution;
    } else {
        y[1] = p->restitution * v;
        g->reset_jac[3] = p->restitution;
        g->contact = enter;
    }
    g->ev_impulse = (v - y[1]) / h;
    return g->contact == enter ? kind_in : kind_out;
}

/* An event of a compliant boundary impact: guard 2 (the penetration rate
 * crosses 0) or guard 0/1 (the pair reaches +-D again). */
static int boundary_contact_event(sd_gear_sim *g, double *y, int which)
{
    boundary_contact *b = &g->bc;
    if (which == 2 && !b->recovering) {
        b->recovering = 1;
        y[1] = 0.0; /* located to rounding: the deepest point itself */
        g->ev_peak = b->sign * boundary_force(g, y);
        return SD_EV_BOUNDARY_PEAK;
    }
    b->active = 0;
    if (which == 2) return SD_EV_BOUNDARY_CAPTURE; /* stays in mesh contact */
    snap_to_boundary(g->m, y, b->sign);
    g->contact = SD_CONTACT_NONE;
    return SD_EV_BOUNDARY_RELEASE;
}

static int count(sd_gear_sim *g, int kind)
{
    g->counts[kind]++;
    return kind;
}

/* Record for the tangent dynamics what the event just handled did to the
 * interval's parameters. */
static int tangent_mark(sd_gear_sim *g, int kind)
{
    g->ev_param = !g->imp.active ? TANGENT_CLEAR : (g->ev_started ? TANGENT_START : TANGENT_KEEP);
    return kind;
}

/* What an event records, cleared before it is handled: an identity reset,
 * no interval started, no force carried. */
static sd_gear_sim *event_begin(void *params)
{
    sd_gear_sim *g = params;
    g->reset_jac[0] = 1.0;
    g->reset_jac[1] = g->reset_jac[2] = 0.0;
    g->reset_jac[3] = 1.0;
    g->ev_started = 0;
    g->ev_dtau[0] = g->ev_dtau[1] = 0.0;
    g->ev_peak = g->ev_impulse = 0.0;
    return g;
}

static int gear_event_apply(sd_gear_sim *g, double t, double *y, int which);

static int gear_event(double t, double *y, int which, void *params)
{
    sd_gear_sim *g = event_begin(params);
    return tangent_mark(g, gear_event_apply(g, t, y, which));
}

static int gear_event_apply(sd_gear_sim *g, double t, double *y, int which)
{
    const sd_gear_model *m = g->m;
    if (g->bc.active && which >= 0 && which <= 2) return count(g, boundary_contact_event(g, y, which));
    if (which == 0 || which == 1) {
        int side = which == 0 ? +1 : -1;
        if (g->contact == SD_CONTACT_NONE) return count(g, boundary_impact(g, t, y, side));
        /* Leaving contact: the tooth pair separates, no velocity change. */
        snap_to_boundary(m, y, side);
        g->contact = SD_CONTACT_NONE;
        g->imp.active = 0;
        return count(g, side > 0 ? SD_EV_DRIVE_CONTACT_LOSS : SD_EV_BACK_CONTACT_LOSS);
    }
    int kind = SD_EV_NONE;
    if (g->imp.active) {
        /* The peak and the end are scheduled at t0 + tau_s and
         * t0 + tau_s + tau_r: their times move with the start state. */
        if (g->imp.stage == STAGE_COMPRESSION && t >= g->imp.t_peak) {
            g->imp.stage = STAGE_RECOVERY;
            kind = SD_EV_IMPACT_PEAK;
            g->ev_dtau[0] = g->imp.d_ts[0];
            g->ev_dtau[1] = g->imp.d_ts[1];
        }
        if (g->imp.stage == STAGE_RECOVERY && t >= g->imp.t_end) {
            g->imp.active = 0;
            kind = SD_EV_IMPACT_END;
            g->ev_dtau[0] = g->imp.d_ts[0] + g->imp.d_tr[0];
            g->ev_dtau[1] = g->imp.d_ts[1] + g->imp.d_tr[1];
        }
    }
    if (t >= g->t_seg_end) {
        int sw = pass_breakpoint(g, t, y);
        if (sw != SD_EV_NONE) kind = sw;
        else if (kind == SD_EV_NONE) kind = SD_EV_SEGMENT;
    }
    return count(g, kind);
}

static int gear_sync_apply(sd_gear_sim *g, double t, double *y);

/* rk4-paper: re-classify at a step end, as a fixed-step program would. The
 * tangent data describe the whole re-classification as one reset of the
 * discrete map (its times are step ends: they do not move with the state). */
static int gear_sync(double t, double *y, void *params)
{
    sd_gear_sim *g = event_begin(params);
    return tangent_mark(g, gear_sync_apply(g, t, y));
}

static int gear_sync_apply(sd_gear_sim *g, double t, double *y)
{
    const sd_gear_model *m = g->m;
    int kind = SD_EV_NONE;
    /* Breakpoints passed during the step, in order. */
    while (t >= g->t_seg_end) {
        int sw = pass_breakpoint(g, g->t_seg_end, y);
        if (sw != SD_EV_NONE) kind = count(g, sw);
    }
    if (g->imp.active && t > g->imp.t_end) g->imp.active = 0;
    sd_contact now = contact_at(m, y[0]);
    if (now == g->contact) return kind;
    if (g->contact != SD_CONTACT_NONE) {
        int was_drive = g->contact == SD_CONTACT_DRIVE;
        g->contact = SD_CONTACT_NONE;
        g->imp.active = 0;
        kind = count(g, was_drive ? SD_EV_DRIVE_CONTACT_LOSS : SD_EV_BACK_CONTACT_LOSS);
        if (now == SD_CONTACT_NONE) return kind;
        /* Else jumped across the whole gap in one step. */
    }
    /* Arriving at a boundary: apply the impact rule to the velocity at the
     * step end (no location, no projection). A state past the boundary but
     * moving away is a rebound still on its way out. */
    int side = now == SD_CONTACT_DRIVE ? 1 : -1;
    if (side * y[1] <= 0.0) return kind;
    double xsave = y[0];
    kind = count(g, boundary_impact(g, t, y, side));
    y[0] = xsave;
    return kind;
}

sd_gear_sim *sd_gear_sim_alloc(const sd_gear_model *m, int rk4_paper)
{
    if (rk4_paper && m->p.boundary == SD_BOUNDARY_COMPLIANT) return NULL;
    sd_gear_sim *g = calloc(1, sizeof *g);
    if (!g) return NULL;
    g->m = m;
    g->paper = rk4_paper;
    for (int i = 0; i < MEMO_COUNT; ++i) g->memo[i] = (cycle_memo){0, NAN, 0.0};
    g->exc_t = NAN;
    /* A third guard (the penetration rate) only for compliant boundary
     * impacts, so that the instantaneous model's runs are unchanged. */
    size_t nguards = m->p.boundary == SD_BOUNDARY_COMPLIANT ? 3 : 2;
    sd_system sys = {2, gear_rhs, nguards, gear_guards, gear_next_time, gear_event,
                     rk4_paper ? gear_sync : NULL, g};
    g->sys = sys;
    double y0[2] = {0.0, 0.0};
    sd_gear_sim_start(g, 0.0, y0);
    return g;
}

void sd_gear_sim_free(sd_gear_sim *g) { free(g); }

void sd_gear_sim_start(sd_gear_sim *g, double tau, const double *y)
{
    const sd_gear_model *m = g->m;
    double D = m->p.backlash;
    g->contact = contact_at(m, y[0]);
    /* Exactly on a boundary and moving into the gap: disengaged. */
    if ((y[0] == D && y[1] < 0.0) || (y[0] == -D && y[1] > 0.0)) g->contact = SD_CONTACT_NONE;
    double ph = phase_of(m, tau);
    double cycle = period_start(m, ph);
    set_segment(g, locate_segment(m, ph - cycle), cycle);
    /* Guard against a segment end at (rounding-close to) tau itself. */
    while (g->t_seg_end <= tau) next_segment(g);
    memset(&g->imp, 0, sizeof g->imp);
    memset(&g->bc, 0, sizeof g->bc);
    g->ev_peak = g->ev_impulse = 0.0;
    sd_gear_sim_clear_counts(g);
}

void sd_gear_sim_start_arriving(sd_gear_sim *g, double tau, const double *y)
{
    sd_gear_sim_start(g, tau, y);
    const sd_gear_model *m = g->m;
    double t_start = time_of(m, g->seg_cycle + m->breaks[g->seg]);
    if (!(fabs(t_start - tau) <= 16.0 * DBL_EPSILON * fmax(1.0, fabs(tau)))) return;
    if (g->seg == 0) set_segment(g, m->nbreaks - 1, g->seg_cycle - m->span);
    else set_segment(g, g->seg - 1, g->seg_cycle);
}

const sd_system *sd_gear_sim_system(const sd_gear_sim *g) { return &g->sys; }

int sd_gear_sim_linear(double tau, sd_linear_field *L, void *sim)
{
    const sd_gear_sim *g = sim;
    const sd_gear_model *m = g->m;
    (void)tau;
    if (g->paper || g->imp.active) return 0;
    /* Free flight; the guards of gear_guards, all affine: x - D, x + D
     * and, with compliant boundaries, v. L comes zeroed (solver.h): only
     * the nonzero entries. */
    L->naffine = (int)g->sys.nguards;
    L->gc[0][0] = L->gc[1][0] = L->gc[2][1] = 1.0;
    L->ge[0] = -m->p.backlash;
    L->ge[1] = m->p.backlash;
    L->omega = m->p.omega;
    L->phase = m->p.ste_phase;
    L->d[1] = m->ste_amp;
    L->A[1] = 1.0;
    L->b[1] = m->p.load;
    /* In a compliant boundary impact the Hertz force d^1.5 acts: the guards
     * stay affine (hermite_clear reads them), the field is not linear. */
    if (g->bc.active) return 0;
    if (g->contact == SD_CONTACT_NONE) return 1;
    if (!m->seg_const[g->seg]) return 0;
    const double *c = m->seg_val + 3 * g->seg; /* the constant segment's values */
    double k = c[MEMO_STIFFNESS], h = c[g->contact == SD_CONTACT_DRIVE ? MEMO_FRICTION_DRIVE : MEMO_FRICTION_BACK];
    L->A[2] = -h * k;
    L->A[3] = -h * m->p.damping;
    L->b[1] = m->p.load + h * k * (g->contact == SD_CONTACT_DRIVE ? m->p.backlash : -m->p.backlash);
    return 1;
}
sd_contact sd_gear_sim_contact(const sd_gear_sim *g) { return g->contact; }
int sd_gear_sim_in_impact(const sd_gear_sim *g) { return g->imp.active; }
int sd_gear_sim_in_boundary_impact(const sd_gear_sim *g) { return g->bc.active; }

void sd_gear_sim_event_impact(const sd_gear_sim *g, double *peak, double *impulse)
{
    if (peak) *peak = g->ev_peak;
    if (impulse) *impulse = g->ev_impulse;
}

sd_mesh_state sd_gear_sim_state(const sd_gear_sim *g, double tau)
{
    const sd_gear_model *m = g->m;
    int dbl = g->paper ? sd_gear_model_double_zone(m, tau) : m->breaks[g->seg % m->nb_cycle] < m->eps - 1.0;
    switch (g->contact) {
    case SD_CONTACT_DRIVE: return dbl ? SD_STATE_DRIVE_DOUBLE : SD_STATE_DRIVE_SINGLE;
    case SD_CONTACT_BACK: return dbl ? SD_STATE_BACK_DOUBLE : SD_STATE_BACK_SINGLE;
    default: return SD_STATE_DISENGAGED;
    }
}

double sd_gear_sim_force(const sd_gear_sim *g, double tau, const double *y)
{
    if (g->contact == SD_CONTACT_NONE) return 0.0;
    if (g->bc.active) return g->bc.sign * boundary_force(g, y);
    if (impact_on(g, tau)) return g->imp.sign * impact_force(g, tau, y);
    double s;
    size_t seg = segment_at(g, tau, &s);
    const sd_gear_model *m = g->m;
    double k = m->seg_const[seg] ? m->seg_val[3 * seg + MEMO_STIFFNESS] : eval_seg(m, m->cycle.stiffness, seg, s);
    return k * backlash_fn(m, g->contact, y[0]) + m->p.damping * y[1];
}

int sd_gear_sim_forces(const sd_gear_sim *g, double tau_base, double dtau, long i0, size_t n, const double *ys,
                       double *F)
{
    const sd_gear_model *m = g->m;
    /* Outside the paper's mode the segment and the impact flags are the
     * step's (segment_at, impact_on): a constant segment's force is
     * linear in the state. */
    int steady = !g->paper && !g->bc.active && !g->imp.active;
    if (steady && g->contact == SD_CONTACT_NONE) {
        for (size_t q = 0; q < n; ++q) F[q] = 0.0;
    } else if (steady && m->seg_const[g->seg]) {
        double k = m->seg_val[3 * g->seg + MEMO_STIFFNESS];
        for (size_t q = 0; q < n; ++q)
            F[q] = k * backlash_fn(m, g->contact, ys[2 * q]) + m->p.damping * ys[2 * q + 1];
    } else {
        for (size_t q = 0; q < n; ++q) F[q] = sd_gear_sim_force(g, tau_base + (double)(i0 + (long)q) * dtau, ys + 2 * q);
    }
    return g->paper ? -1 : (int)sd_gear_sim_state(g, tau_base);
}

void sd_gear_sim_counts(const sd_gear_sim *g, unsigned long *counts, unsigned long *impacts,
                        unsigned long *truncated)
{
    if (counts) memcpy(counts, g->counts, sizeof g->counts);
    if (impacts) *impacts = g->impacts_started;
    if (truncated) *truncated = g->impacts_truncated;
}

void sd_gear_sim_clear_counts(sd_gear_sim *g)
{
    memset(g->counts, 0, sizeof g->counts);
    g->impacts_started = g->impacts_truncated = 0;
}

/* ----- tangent data ------------------------------------------------------------ */

static int gear_jacobian(double t, const double *y, double *J, void *params)
{
    sd_gear_sim *g = params;
    const sd_gear_model *m = g->m;
    J[0] = 0.0;
    J[1] = 1.0;
    J[2] = J[3] = 0.0;
    if (g->contact == SD_CONTACT_NONE) return 0;
    double s;
    size_t seg = segment_at(g, t, &s);
    double h = eval_seg_memo(g, g->contact == SD_CONTACT_DRIVE ? MEMO_FRICTION_DRIVE : MEMO_FRICTION_BACK, seg, s);
    if (!impact_on(g, t)) {
        J[2] = -h * eval_seg_memo(g, MEMO_STIFFNESS, seg, s);
        J[3] = -h * m->p.damping;
        return 0;
    }
    const impact_interval *im = &g->imp;
    if (in_compression(g, t)) return 0; /* the profile depends on time only */
    /* Recovery: F = F_pk cos(w acos c), c = F_me / F_pk with F_me linear in
     * (x, v); dF/dc = F_pk w sin(w theta) / sin(theta). */
    double c = recovery_ratio(g, y);
    if (c >= 1.0 || c <= -1.0) return 0;
    double w = (t - im->t0 - im->ts) / im->tr, theta = acos(c);
    double ratio = sin(theta) > 1e-12 ? sin(w * theta) / sin(theta) : w;
    double dFdc = im->f_peak * ratio * w;
    /* F enters with the sign of the flank, c with it too: the signs cancel. */
    J[2] = -h * dFdc * im->k_end / im->f_peak;
    J[3] = -h * dFdc * m->p.damping / im->f_peak;
    return 0;
}

/* Partial derivatives of the profile magnitude F (Eq 21-23, §7.5) w.r.t.
 * the interval's parameters P = (F_ms, F_max, tau_s, tau_r, k_end) at
 * (t, y), the same stage decision as impact_force. */
static void impact_force_params(const sd_gear_sim *g, double t, const double *y, double dF[5])
{
    const impact_interval *im = &g->imp;
    const sd_gear_model *m = g->m;
    double u = t - im->t0;
    for (int j = 0; j < 5; ++j) dF[j] = 0.0;
    if (in_compression(g, t)) {
        /* F = F_max sin(theta), theta = phi + span u/tau_s, phi = asin(F_ms/F_max),
         * span = pi/2 - phi (peak) or pi - 2 phi (paper). */
        double phi = asin(im->f_start / im->f_peak);
        int paper = m->p.profile == SD_PROFILE_PAPER;
        double span = paper ? M_PI - 2.0 * phi : 0.5 * M_PI - phi;
        double theta = phi + span * u / im->ts;
        double dtheta_dphi = 1.0 - (paper ? 2.0 : 1.0) * u / im->ts;
        double c = cos(theta), cphi = cos(phi);
        dF[0] = c * dtheta_dphi / cphi;
        dF[1] = sin(theta) - c * dtheta_dphi * tan(phi);
        dF[2] = -im->f_peak * c * span * u / (im->ts * im->ts);
        return;
    }
    /* F = F_max cos(A w), A = acos(c), c = F_me/F_max (clamped), w = (u - tau_s)/tau_r. */
    double c = recovery_ratio(g, y);
    int clamped = c >= 1.0 || c <= -1.0;
    c = c > 1.0 ? 1.0 : (c < -1.0 ? -1.0 : c);
    double w = (u - im->ts) / im->tr, A = acos(c), sw = sin(A * w);
    double dFdc = 0.0;
    if (!clamped) {
        double ratio = sin(A) > 1e-12 ? sw / sin(A) : w;
        dFdc = im->f_peak * ratio * w;
    }
    dF[1] = cos(A * w) - dFdc * c / im->f_peak;
    dF[2] = im->f_peak * sw * A / im->tr;
    dF[3] = im->f_peak * sw * A * w / im->tr;
    dF[4] = dFdc * im->sign * backlash_fn(m, g->contact, y[0]) / im->f_peak;
}

/* df/dp with p = the state (x, v) at the active interval's start: the
 * chain dF/dP dP/dp through the parameters it set (zero outside one). */
static int gear_param_jacobian(double t, const double *y, double *Jp, void *params)
{
    const sd_gear_sim *g = params;
    const sd_gear_model *m = g->m;
    Jp[0] = Jp[1] = Jp[2] = Jp[3] = 0.0;
    if (g->contact == SD_CONTACT_NONE || !impact_on(g, t)) return 0;
    const impact_interval *im = &g->imp;
    double s;
    size_t seg = segment_at(g, t, &s);
    double h = eval_seg(m, g->contact == SD_CONTACT_DRIVE ? m->cycle.friction_drive : m->cycle.friction_back, seg, s);
    double dF[5];
    impact_force_params(g, t, y, dF);
    for (int j = 0; j < 2; ++j) {
        double d = dF[0] * im->d_fs[j] + dF[1] * im->d_fp[j] + dF[2] * im->d_ts[j] + dF[3] * im->d_tr[j] +
                   dF[4] * im->d_ke[j];
        Jp[2 + j] = -h * im->sign * d;
    }
    return 0;
}

/* The last event's extended reset on z = (x, v, p): p is set to the state
 * when an interval starts, kept while it lasts and dropped when it ends
 * (it no longer acts); its stage and end times move with p. */
static void gear_event_jacobian(double t, const double *y, double *Rz, double *dtau, void *params)
{
    const sd_gear_sim *g = params;
    (void)t, (void)y;
    for (int i = 0; i < 16; ++i) Rz[i] = 0.0;
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
            Rz[i * 4 + j] = g->reset_jac[i * 2 + j];
            if (g->ev_param == TANGENT_START) Rz[(2 + i) * 4 + j] = g->reset_jac[i * 2 + j];
        }
    if (g->ev_param == TANGENT_KEEP) Rz[2 * 4 + 2] = Rz[3 * 4 + 3] = 1.0;
    dtau[0] = dtau[1] = 0.0;
    dtau[2] = g->ev_dtau[0];
    dtau[3] = g->ev_dtau[1];
}

static void gear_reset_jacobian(double *R, void *params)
{
    memcpy(R, ((const sd_gear_sim *)params)->reset_jac, 4 * sizeof(double));
}

static void gear_guard_gradient(double t, const double *y, size_t i, double *grad, double *dgdt, void *params)
{
    (void)t, (void)y, (void)i, (void)params;
    grad[0] = 1.0; /* both guards are x -+ D */
    grad[1] = 0.0;
    *dgdt = 0.0;
}

sd_tangent_system sd_gear_sim_tangent(void)
{
    sd_tangent_system t = {gear_jacobian, gear_reset_jacobian, gear_guard_gradient, 2, gear_param_jacobian,
                           gear_event_jacobian};
    return t;
}

void sd_gear_sim_copy_state(sd_gear_sim *dst, const sd_gear_sim *src)
{
    dst->contact = src->contact;
    dst->seg = src->seg;
    dst->seg_cycle = src->seg_cycle;
    dst->t_seg_end = src->t_seg_end;
    dst->imp = src->imp;
    dst->bc = src->bc;
}

void sd_gear_sim_pull_back(sd_gear_sim *dst, const sd_gear_sim *ref, double scale)
{
    impact_interval own = dst->imp;
    sd_gear_sim_copy_state(dst, ref);
    const impact_interval *r = &ref->imp;
    if (!(own.active && r->active && own.t0 == r->t0 && own.sign == r->sign)) return;
    /* The same interval in both: its parameters are functions of the state
     * at the start, so to first order they move with the state. */
    impact_interval *im = &dst->imp;
    im->ts = r->ts + scale * (own.ts - r->ts);
    im->tr = r->tr + scale * (own.tr - r->tr);
    im->t_peak = r->t_peak + scale * (own.t_peak - r->t_peak);
    im->t_end = r->t_end + scale * (own.t_end - r->t_end);
    im->f_start = r->f_start + scale * (own.f_start - r->f_start);
    im->f_peak = r->f_peak + scale * (own.f_peak - r->f_peak);
    im->k_end = r->k_end + scale * (own.k_end - r->k_end);
}
