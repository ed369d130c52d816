/* spurdyn/gear.h — the dimensionless five-state gear-pair model with meshing
 * impacts (the paper's Eq 36), as a piecewise-smooth system for the solver.
 *
 *   x'' + h(x, tau) F(x, tau) = Fbar + eps omega^2 sin(omega tau + phi)
 *
 * Two objects:
 *   sd_gear_model  immutable: parameters and the mesh-cycle tables
 *                  (stiffness k(s), friction factors h_d(s), h_k(s)), built
 *                  once and shared read-only by any number of trajectories.
 *   sd_gear_sim    one trajectory's discrete state (contact side, mesh
 *                  segment, active impact interval) and the sd_system that
 *                  the solver integrates. Cheap; one per thread.
 *
 * Mesh phase s = omega tau / (2 pi) + s0 (mod 1): s = 0 at point A (a new
 * pair enters; single -> double), s = eps - 1 at point B (double -> single).
 * With N > 1 mesh cycles per period (sd_mesh_cycle.cycles: a fault on one
 * tooth of a gear with N teeth) the cycle functions are periodic over
 * s in [0, N) (mod N) instead; the switching points still repeat every
 * mesh cycle, and the model's own period is N mesh periods.
 * docs/MODEL.md derives every rule implemented here.
 */
#ifndef SPURDYN_GEAR_H
#define SPURDYN_GEAR_H

#include <stddef.h>

#include "spurdyn/cycle_table.h"
#include "spurdyn/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The five meshing states of the paper (MSds, MSdd, disengaged, MSks, MSkd). */
typedef enum {
    SD_STATE_DRIVE_SINGLE = 0,
    SD_STATE_DRIVE_DOUBLE = 1,
    SD_STATE_DISENGAGED = 2,
    SD_STATE_BACK_SINGLE = 3,
    SD_STATE_BACK_DOUBLE = 4,
    SD_STATE_COUNT = 5
} sd_mesh_state;

typedef enum { SD_CONTACT_BACK = -1, SD_CONTACT_NONE = 0, SD_CONTACT_DRIVE = 1 } sd_contact;

/* Event kinds reported to the solver's observer (handle_event's result). */
typedef enum {
    SD_EV_NONE = 0,
    SD_EV_DRIVE_MESH_IN,          /* x = +D from disengagement, F_i <= [F_N]_m: enters contact (Eq 31) */
    SD_EV_DRIVE_SEPARATION,       /* x = +D, F_i > [F_N]_m: rebounds (Eq 30) */
    SD_EV_BACK_CONTACT_IN,        /* x = -D, |F_i| <= |[F_N]_c| (Eq 33) */
    SD_EV_BACK_SEPARATION,        /* x = -D, |F_i| > |[F_N]_c| (Eq 32) */
    SD_EV_DRIVE_CONTACT_LOSS,     /* leaves drive contact (x falls through +D) */
    SD_EV_BACK_CONTACT_LOSS,      /* leaves back contact (x rises through -D) */
    SD_EV_SWITCH_SINGLE_TO_DOUBLE,/* point A/C passed in contact (a new pair meshes in) */
    SD_EV_SWITCH_DOUBLE_TO_SINGLE,/* point B/Mo passed in contact (a pair meshes out) */
    SD_EV_SWITCH_FREE,            /* a switching point passed while disengaged */
    SD_EV_IMPACT_PEAK,            /* end of the compression stage of an impact interval */
    SD_EV_IMPACT_END,             /* end of an impact interval */
    SD_EV_SEGMENT,                /* another mesh-cycle breakpoint (pitch point) */
    /* Compliant boundary impacts only (impact.boundary = compliant): */
    SD_EV_BOUNDARY_PEAK,          /* deepest penetration of a boundary impact (its velocity crosses 0) */
    SD_EV_BOUNDARY_RELEASE,       /* a boundary impact ends at x = +-D: the pair flies apart */
    SD_EV_BOUNDARY_CAPTURE,       /* a boundary impact ends inside the flank: the pair stays meshed */
    SD_EV_KIND_COUNT
} sd_gear_event;

const char *sd_gear_event_name(int kind);
const char *sd_mesh_state_name(int state);

/* Compression-time constant of the Hertz impact (Eq 18-20). */
typedef enum { SD_HERTZ_BETA = 0, SD_HERTZ_PAPER = 1 } sd_hertz_constant;
/* Compression-stage frequency of the force profile (Eq 23). */
typedef enum { SD_PROFILE_PEAK_AT_TS = 0, SD_PROFILE_PAPER = 1 } sd_impact_profile;
/* When a switching impact may start (docs/MODEL.md §7.3): at any speed
 * v0 = |x'| whatever its sign (the paper's Eq 19 with v0 = |x'|, so also
 * while the teeth move apart), or only while they approach (sign x' > 0
 * on the flank in contact: the deflection grows). */
typedef enum { SD_SWITCHING_START_ANY = 0, SD_SWITCHING_START_APPROACH = 1 } sd_switching_start;
/* Boundary impacts: a velocity reset (the paper's Eqs 30-33), or a Hertz
 * contact of finite duration with hysteretic damping (docs/MODEL.md §7.8). */
typedef enum { SD_BOUNDARY_INSTANTANEOUS = 0, SD_BOUNDARY_COMPLIANT = 1 } sd_boundary_model;
/* How the compliant contact's damping coefficient follows from e_r:
 * F = kappa delta^3/2 (1 + chi delta' / v0) with chi the exact Hunt-Crossley
 * root (matched), 3 (1 - e^2) / 4 (Lankarani-Nikravesh 1990) or
 * 8 (1 - e) / (5 e) (Flores et al. 2011). */
typedef enum { SD_DISSIPATION_MATCHED = 0, SD_DISSIPATION_LANKARANI_NIKRAVESH = 1, SD_DISSIPATION_FLORES = 2 } sd_dissipation_law;

typedef struct {
    double omega;        /* mesh frequency / natural frequency */
    double load;         /* Fbar */
    double damping;      /* zeta: the damping term is zeta x' (paper's Eq 36) */
    double ste;          /* eps: STE amplitude / D_c */
    double ste_phase;    /* phi [rad] of the excitation */
    double mesh_phase;   /* s0: mesh phase at tau = 0 */
    double backlash;     /* D: half backlash / D_c, > 0 */
    int impact;          /* 0: no meshing impact (the comparison model) */
    double restitution;  /* e_r in (0, 1] */
    double hertz_ratio;  /* kappa = K sqrt(D_c) / k_mean (dimensionless Hertz coefficient) */
    sd_hertz_constant hertz_constant;
    sd_impact_profile profile;
    sd_switching_start switching_start; /* any (default) or approach only */
    double stick_velocity;  /* |x'| below which a boundary impact always meshes in (no rebound) */
    sd_boundary_model boundary;     /* instantaneous (default) or compliant boundary impacts */
    sd_dissipation_law dissipation; /* damping law of compliant boundary impacts */
} sd_gear_params;

/* The mesh cycle as the model needs it: callbacks over the phase s, in
 * [0, N) with N = cycles (in [0, 1) for the usual N = 1). */
typedef struct {
    double contact_ratio;                    /* 1 < eps < 2 */
    double (*stiffness)(double s, void *ctx);/* dimensionless k(s) (mean 1 over a healthy cycle) */
    double (*friction_drive)(double s, void *ctx); /* h_d(s) (1 without friction) */
    double (*friction_back)(double s, void *ctx);  /* h_k(s) */
    void *ctx;
    const double *extra_breaks;              /* further breakpoints in (0, 1), e.g. pitch crossings;
                                                repeated in every mesh cycle */
    size_t nextra;
    /* N: mesh cycles after which the callbacks repeat (0 or 1: every mesh
     * cycle, the unchanged model; z of the faulty gear: one revolution of
     * it). At most SD_MESH_MAX_CYCLES. */
    int cycles;
    /* d^2 e / ds^2 of a transmission error e(s) over the model's period
     * (s in [0, N), N = cycles; over the mesh cycle for N = 1), in units of
     * D_c (smooth: continuous in s, also across s = N). NULL: the paper's harmonic
     * eps omega^2 sin(omega tau + phi). Set: the excitation is
     * F_h = -e''(tau) = -(omega / 2 pi)^2 d^2e/ds^2 at s(tau), and the
     * parameters ste and ste_phase are unused (docs/MODEL.md §5.5). */
    double (*ste_curvature)(double s, void *ctx);
} sd_mesh_cycle;

typedef struct sd_gear_model sd_gear_model;

/* Validates the parameters and tabulates the cycle. NULL with a reason in
 * err on failure. */
sd_gear_model *sd_gear_model_alloc(const sd_gear_params *p, const sd_mesh_cycle *cycle, char *err,
                                   size_t errlen);
void sd_gear_model_free(sd_gear_model *m);
/* A model with other parameters over the same tabulated cycle (no
 * re-tabulation): what a parameter sweep over model keys needs. The cycle's
 * ctx (the caller's stiffness and friction) must outlive both models. NULL
 * with a reason in err for invalid parameters. */
sd_gear_model *sd_gear_model_with_params(const sd_gear_model *base, const sd_gear_params *p, char *err,
                                         size_t errlen);
const sd_gear_params *sd_gear_model_params(const sd_gear_model *m);
/* Tabulated cycle functions (for plots and tests); s reduced modulo N. */
double sd_gear_model_stiffness(const sd_gear_model *m, double s);
double sd_gear_model_friction(const sd_gear_model *m, int contact, double s);
double sd_gear_model_mesh_period(const sd_gear_model *m); /* 2 pi / omega */
/* N, the mesh cycles per period of the cycle functions (1 unless a fault). */
int sd_gear_model_cycles(const sd_gear_model *m);
/* The model's own period, N 2 pi / omega: the Poincare section's spacing and
 * the unit in which run lengths and detected periods are counted (a mesh
 * period for N = 1, a revolution of the faulty gear otherwise). */
double sd_gear_model_period(const sd_gear_model *m);

/* ----- one trajectory ----------------------------------------------------- */

typedef struct sd_gear_sim sd_gear_sim;

/* rk4_paper: evaluate the cycle by phase lookup at every stage and apply
 * transitions at step ends (see sd_system.sync); otherwise event-accurate.
 * Compliant boundary impacts need located events: NULL with rk4_paper. */
sd_gear_sim *sd_gear_sim_alloc(const sd_gear_model *m, int rk4_paper);
void sd_gear_sim_free(sd_gear_sim *g);

/* Put the discrete state in line with (tau, x, v): contact side from x
 * (x >= D drive, x <= -D back), mesh segment from the phase, no impact. */
void sd_gear_sim_start(sd_gear_sim *g, double tau, const double *y);
/* The same, but with tau on (within rounding of) a mesh breakpoint the
 * discrete state is the one arriving there: the segment ending at tau, so
 * that the solver's first step fires the breakpoint's event (a switching
 * impact starting with the state y, as in a run that reaches tau). The
 * stroboscopic map of a section on a switching point is then the one a
 * simulation's Poincaré points follow (sd_gear_family's make()). */
void sd_gear_sim_start_arriving(sd_gear_sim *g, double tau, const double *y);

/* The system to hand to sd_solver_alloc (valid while g lives). */
const sd_system *sd_gear_sim_system(const sd_gear_sim *g);
/* sd_linear_fn for the gear system (params: the sd_gear_sim): 1 with the
 * field x'' = load + ste w^2 sin(w tau + phase) - h (k f(x) + zeta x') in
 * closed-form coefficients when stiffness k and friction factor h are
 * constant on the current mesh segment (rectangular or constant stiffness,
 * friction none or constant) and no impact interval is on, or in free
 * flight; 0 otherwise. Give it to sd_solver_set_linear. */
int sd_gear_sim_linear(double tau, sd_linear_field *L, void *sim);

/* Current discrete state and derived quantities at (tau, y). */
sd_contact sd_gear_sim_contact(const sd_gear_sim *g);
int sd_gear_sim_in_impact(const sd_gear_sim *g);
sd_mesh_state sd_gear_sim_state(const sd_gear_sim *g, double tau);
/* Dynamic force F(x, tau) of Eq 40 (0 when disengaged). */
double sd_gear_sim_force(const sd_gear_sim *g, double tau, const double *y);
/* The forces F[q] = sd_gear_sim_force(g, tau_q, ys + 2 q) of n samples at
 * tau_q = tau_base + (i0 + q) dtau, all inside the step just taken (the
 * discrete state of that step holds at each), with what is constant over
 * the step read once. Returns their meshing state, the same for all, or
 * -1 when it may differ between them (the paper's fixed steps, which do
 * not end at the switching points: sd_gear_sim_state for each then). */
int sd_gear_sim_forces(const sd_gear_sim *g, double tau_base, double dtau, long i0, size_t n, const double *ys,
                       double *F);
/* Event counters since start (indexed by sd_gear_event), the number of
 * switching-impact intervals started and how many of them had to be
 * shortened to end before the next switching point. */
void sd_gear_sim_counts(const sd_gear_sim *g, unsigned long *counts, unsigned long *impacts,
                        unsigned long *truncated);
void sd_gear_sim_clear_counts(sd_gear_sim *g);
/* What the event just handled carried as a force (signed like F: + drive
 * flank, - back flank; both 0 after any other event):
 *   peak     instantaneous boundary impact: the Hertz peak force of the
 *            arrival, sd_hertz_peak_force(kappa, |v-|); compliant: at a
 *            boundary_peak event, the contact force at deepest penetration
 *   impulse  the integral of F the instantaneous reset stands for,
 *            (v- - v+) / h (0 in compliant mode: its force is resolved) */
void sd_gear_sim_event_impact(const sd_gear_sim *g, double *peak, double *impulse);
/* Inside a compliant boundary impact? */
int sd_gear_sim_in_boundary_impact(const sd_gear_sim *g);
/* Tangent data of a trajectory (Jacobian, reset Jacobians, guard
 * gradients) for the variational Lyapunov estimate. The parameter tangent
 * (nparam = 2) is the tangent of the state (x, v) at the start of the
 * active switching-impact interval: the interval's force and its stage and
 * end times depend on that state, and the event Jacobian maps tangents
 * across its start, peak and end exactly (docs/MODEL.md §9.6). */
sd_tangent_system sd_gear_sim_tangent(void);
/* Copy the discrete state (contact, segment, impact interval) of src. */
void sd_gear_sim_copy_state(sd_gear_sim *dst, const sd_gear_sim *src);
/* Two-trajectory renormalisation: dst takes ref's discrete state, and if
 * both are in the same impact interval, dst's interval parameters become
 * ref's + scale (dst's - ref's), as its state is pulled back to ref's +
 * scale (dst's - ref's). */
void sd_gear_sim_pull_back(sd_gear_sim *dst, const sd_gear_sim *ref, double scale);
/* Is the phase at tau in the double-pair zone? */
int sd_gear_model_double_zone(const sd_gear_model *m, double tau);

/* ----- impact formulas (dimensionless; exposed for tests) ----------------- */

/* Compression time tau_s, Eq 19 with the Hertz coefficient: c kappa^-2/5 v^-1/5,
 * c = (2/5) B(2/5, 1/2) (5/4)^(2/5) = 1.60903 (SD_HERTZ_BETA) or 1.88. */
double sd_hertz_compression_time(double kappa, double v0, sd_hertz_constant c);
/* Peak force of a Hertz impact at approach speed v0 (Eq 17 with K):
 * (5/4)^(3/5) kappa^(2/5) v0^(6/5). */
double sd_hertz_peak_force(double kappa, double v0);
/* Boundary-impact force of Eq 29: (5/4 (1 - e^2))^(3/5) kappa^(2/5) v^(6/5). */
double sd_boundary_impact_force(double kappa, double restitution, double v);
/* The Beta-function constant (2/5) B(2/5, 1/2) (5/4)^(2/5). */
double sd_hertz_beta_constant(void);
/* Damping coefficient chi of a compliant boundary impact for restitution e
 * under the given law (0 for e = 1). */
double sd_hertz_dissipation(sd_dissipation_law law, double restitution);
/* Restitution coefficient a free Hunt-Crossley impact with coefficient chi
 * produces, from the exact first integral (MODEL.md §7.8):
 * ln((1 + chi) / (1 - chi e)) = chi (1 + e); 1 for chi = 0. */
double sd_hertz_crossley_restitution(double chi);

#ifdef __cplusplus
}
#endif
#endif
