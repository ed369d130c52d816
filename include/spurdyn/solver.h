/* spurdyn/solver.h — event-accurate integration of piecewise-smooth systems.
 *
 * Layers, in the manner of GSL's ODE module:
 *
 *   sd_system         the user's problem: a vector field that is smooth for a
 *                     fixed discrete state, guard functions whose zero
 *                     crossings are state events, a schedule of time events
 *                     known in advance, and an event handler (reset map).
 *   sd_solver_options the method (dopri5, dop853, rk4, rk4-paper) and its
 *                     controls.
 *   sd_solver         the opaque driver: steps, never across a time event,
 *                     locates state events on its dense output, applies the
 *                     resets and reports steps and events to an observer.
 *
 * The discrete state (which vector field is active) belongs to the system:
 * it lives in *params and is changed only inside handle_event, so rejected
 * steps and event location never disturb it. One solver per trajectory; no
 * global state, so independent solvers run on any number of threads.
 */
#ifndef SPURDYN_SOLVER_H
#define SPURDYN_SOLVER_H

#include <stddef.h>

#include "spurdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ----- the problem ------------------------------------------------------ */

/* rhs return value for a state that has diverged. */
#define SD_RHS_DIVERGED 2

/* Index passed to handle_event for a scheduled time event. */
#define SD_EVENT_TIME (-1)

typedef struct {
    size_t dim;
    /* dy/dt for the current discrete state. Returns 0; SD_RHS_DIVERGED if
     * the state has left any meaningful range; other nonzero to abort. */
    int (*rhs)(double t, const double *y, double *dydt, void *params);
    /* Number of guard functions. */
    size_t nguards;
    /* Guard values g[i] and their armed directions dir[i] for the current
     * discrete state: +1 an event when g rises through 0 (from g < 0),
     * -1 when it falls through 0 (from g > 0), 0 disarmed. May be NULL when
     * nguards = 0. */
    void (*guards)(double t, const double *y, double *g, int *dir, void *params);
    /* The first scheduled time event strictly after t, or INFINITY. The
     * solver lands on it exactly. May be NULL. */
    double (*next_time_event)(double t, void *params);
    /* Called at an event: which = guard index or SD_EVENT_TIME; t and y are
     * the event time and state (y may be changed: the reset map). Returns a
     * non-negative event kind passed on to the observer, or a negative
     * sd_status to stop with that error. */
    int (*handle_event)(double t, double *y, int which, void *params);
    /* For rk4-paper only: bring the discrete state in line with (t, y) at
     * a step boundary, the way a fixed-step program re-evaluates its
     * if-branches; returns >= 0 (an event kind, or 0 if nothing changed).
     * May be NULL. */
    int (*sync)(double t, double *y, void *params);
    void *params;
} sd_system;

/* Tangent data of the problem, for variational equations (Lyapunov
 * exponents): optional beside sd_system.
 *
 * Discrete states with continuous parameters. A discrete state may carry
 * parameters p that an event set from the continuous state (the gear
 * model's switching-impact interval: its force profile and its stage and
 * end times are functions of the state at the interval's start). The flow
 * then depends on p, and p on an earlier state, so the tangent of y alone
 * is not closed. A system declares nparam > 0 and the tangent vectors
 * become dz = (dy, dp), dim + nparam long:
 *
 *     dy' = J dy + Jp dp,   dp' = 0          between events,
 *     dz+ = S dz-,  S = Rz + (fz+ - Rz fz-) grad(g)^T / (grad(g) . f- + dg/dt)
 *                                                   at a state event,
 *                   S = Rz - (fz+ - Rz fz-) dtau^T   at a time event,
 *
 * with fz = (f, 0), Rz the Jacobian of the extended reset (y, p) -> (y+, p+)
 * and dtau the gradient of the time event's time w.r.t. (y, p) (nonzero
 * when the schedule depends on p). What p means is the system's business:
 * the solver and the Lyapunov code only carry dp. docs/MODEL.md §9.6. */
typedef struct {
    /* Jacobian df/dy (row-major dim x dim) for the current discrete state. */
    int (*jacobian)(double t, const double *y, double *J, void *params);
    /* Jacobian of the reset map of the last event that handle_event
     * applied (row-major dim x dim); NULL means identity. Not used when
     * event_jacobian is given. */
    void (*reset_jacobian)(double *R, void *params);
    /* Gradient of guard i w.r.t. y and its partial dt at (t, y); NULL:
     * central differences of sd_system.guards. */
    void (*guard_gradient)(double t, const double *y, size_t i, double *grad, double *dgdt, void *params);
    /* Number of parameter tangent components (0: none; then the two
     * callbacks below may still be used for state-dependent event times). */
    size_t nparam;
    /* df/dp (row-major dim x nparam) for the current discrete state; NULL
     * means zero. */
    int (*param_jacobian)(double t, const double *y, double *Jp, void *params);
    /* For the last event that handle_event applied, at its time t and the
     * state y after it: Rz, row-major (dim + nparam)^2, the Jacobian of the
     * extended reset (p rows: how the event sets or keeps p), and dtau,
     * dim + nparam, the gradient of a time event's time w.r.t. the state
     * before it (zeros for a fixed schedule; ignored at state events, whose
     * time the guard gives). NULL: Rz = [[reset_jacobian, 0], [0, I]],
     * dtau = 0. */
    void (*event_jacobian)(double t, const double *y, double *Rz, double *dtau, void *params);
} sd_tangent_system;

/* Linear vector fields with constant coefficients (2-d systems only):
 *     y' = A y + b + d sin(omega t + phase),   A row-major 2 x 2,
 * valid for the current discrete state up to the next time event. A system
 * whose field is of this form in some discrete states (the gear model with
 * rectangular or constant stiffness, no friction, outside impact
 * intervals) may give the solver a function filling L and returning 1
 * there, 0 elsewhere; with sd_solver_options.exact_linear the solver then
 * propagates the closed-form solution (matrix exponential and particular
 * solution) instead of integrating, and locates events on it. */
#define SD_LINEAR_MAX_GUARDS 4
typedef struct {
    double A[4], b[2], d[2], omega, phase;
    /* Optional (the solver zeroes the struct before the call): the system
     * may declare that its guards are affine in the state there, guard i =
     * gc[i][0] y[0] + gc[i][1] y[1] + ge[i] for i < naffine. When naffine
     * equals the number of guards, the solver bounds each armed guard over
     * the whole span to the next time event on the closed form
     * (sd_linprop_bound); where no crossing is possible it takes the span
     * in one step without sampling it. dop853 reads it even where the
     * function returns 0 (guards may be affine where the field is not):
     * a step whose cubic Hermite part keeps every armed guard clear skips
     * the sampled crossing checks (they could find nothing there). */
    int naffine;
    double gc[SD_LINEAR_MAX_GUARDS][2], ge[SD_LINEAR_MAX_GUARDS];
} sd_linear_field;
typedef int (*sd_linear_fn)(double t, sd_linear_field *L, void *params);

/* ----- the method -------------------------------------------------------- */

typedef enum {
    SD_METHOD_DOPRI5 = 0,   /* adaptive Dormand–Prince 5(4), dense output, events located */
    SD_METHOD_RK4 = 1,      /* classical RK4, fixed steps aligned to time events, events located */
    SD_METHOD_RK4_PAPER = 2, /* classical RK4, fixed steps, no alignment, events at step ends */
    SD_METHOD_DOP853 = 3,   /* adaptive Dormand–Prince 8(5,3), 7th-order dense output, events located */
    SD_METHOD_AUTO = 4      /* dop853 below SD_METHOD_AUTO_CROSSOVER in rtol, dopri5 from it up */
} sd_method;

/* The tolerance where dop853 starts to be faster than dopri5 at the same
 * tol: measured on three gear cases by `bench/workprec --crossover`
 * (bench/RESULTS.md §1b, docs/MODEL.md §9.2b). */
#define SD_METHOD_AUTO_CROSSOVER 1e-3

/* The concrete method for m at tolerance rtol: SD_METHOD_AUTO becomes
 * dop853 for rtol < SD_METHOD_AUTO_CROSSOVER and dopri5 otherwise; every
 * other method is returned as it is. */
sd_method sd_method_resolve(sd_method m, double rtol);

/* Nonzero for the methods with error control (dopri5, dop853, auto): they
 * take rtol/atol; the others need h_fixed. */
int sd_method_is_adaptive(sd_method m);

typedef struct {
    sd_method method;         /* SD_METHOD_AUTO is resolved by sd_solver_alloc */
    double rtol, atol;        /* dopri5 / dop853 tolerances */
    double h_fixed;           /* rk4 / rk4-paper nominal step; dopri5 / dop853: if > 0, fixed steps (no control) */
    double h_max;             /* dopri5 / dop853 maximum step (0: unlimited) */
    /* Event-storm cap: more than max_events events within any time window
     * of length event_window stops with SD_ERR_EVENT_STORM (0: no cap). */
    size_t max_events;
    double event_window;
    /* Interior points of each step checked for an even number of crossings
     * (a guard that dips through zero and back within one step). */
    int crossing_checks;
    /* Use the system's closed-form propagator (sd_solver_set_linear) where it
     * declares the field linear (0: always integrate). Not for rk4-paper. */
    int exact_linear;
    /* dopri5 / dop853: the leading components the error norm and the
     * starting-step heuristic look at (0: all). A variational system
     * [y, tangents] sets dim(y), so that its state takes exactly the steps
     * of the plain system and the tangents ride on them. */
    size_t error_dim;
} sd_solver_options;

/* Defaults: dopri5, rtol = atol = 1e-10, crossing_checks = 4, no cap. */
sd_solver_options sd_solver_options_default(void);

/* ----- status codes ------------------------------------------------------ */

/* sd_status and sd_status_string: spurdyn/status.h (SD_OK and the
 * integration errors SD_ERR_NOMEM .. SD_ERR_DIVERGED). */

/* ----- the driver -------------------------------------------------------- */

typedef struct sd_solver sd_solver;

/* What the solver reports while it advances. Any callback may be NULL. */
typedef struct {
    /* After every accepted step [t0, t1]; sd_solver_dense() is valid on it.
     * Return nonzero to stop the integration (sd_solver_advance then
     * returns SD_OK with the time reached). */
    int (*on_step)(void *ctx, const sd_solver *s, double t0, double t1);
    /* At every event, with the state just before and just after it. */
    int (*on_event)(void *ctx, double t, int which, int kind, const double *y_before,
                    const double *y_after);
    void *ctx;
} sd_observer;

sd_solver *sd_solver_alloc(const sd_system *sys, const sd_solver_options *opt);
void sd_solver_free(sd_solver *s);

/* The system's linear-field declaration (see sd_linear_field); NULL: none.
 * Used only with opt.exact_linear and dim = 2. */
void sd_solver_set_linear(sd_solver *s, sd_linear_fn fn);

/* Start (or restart) at (t0, y0). The system's discrete state must already
 * agree with y0. */
int sd_solver_reset(sd_solver *s, double t0, const double *y0);

/* Integrate up to t_end exactly (landing on it). Returns SD_OK or a
 * negative sd_status; on error the solver keeps the last good state. */
int sd_solver_advance(sd_solver *s, double t_end, const sd_observer *obs);

double sd_solver_time(const sd_solver *s);
const double *sd_solver_state(const sd_solver *s);

/* Dense output inside the last accepted step (valid in on_step). */
void sd_solver_dense(const sd_solver *s, double t, double *y);
/* The dense output at the n times t_base + (i0 + k) dt, k < n, all inside
 * the last accepted step, into y + k dim: a run of uniform samples. The
 * same as sd_solver_dense at each time, except on a closed-form step
 * (exact_linear), which goes from the first point to the next by its own
 * recurrence (E(dt) and the rotation of the forcing's phase by omega dt:
 * a few flops a point instead of two sines and an exponential), within a
 * few ulp per point of evaluating each. */
void sd_solver_dense_grid(const sd_solver *s, double t_base, double dt, long i0, size_t n, double *y);

/* Work counters since the last reset. rhs_evals is the total; the by_*
 * counters split off where evaluations go beside the accepted steps:
 * rejected steps, the step redone up to a located state event, the restart
 * after a reset or an event (f at the new state and the starting-step
 * heuristic), and dop853's extra dense-output stages. */
typedef struct {
    unsigned long steps, rejected, rhs_evals, events;
    unsigned long evals_rejected, evals_redo, evals_restart, evals_dense;
    unsigned long exact_steps; /* steps taken by the closed-form propagator (no rhs evaluations) */
} sd_solver_stats;
sd_solver_stats sd_solver_get_stats(const sd_solver *s);

#ifdef __cplusplus
}
#endif
#endif
