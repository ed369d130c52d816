/* spurdyn/simulate.h — one steady-state simulation of the gear model:
 * transient, recorded window, streamed samples, Poincaré points, events and
 * a summary (extremes, time fractions per meshing state, event counts,
 * detected period). Memory does not grow with the number of periods: every
 * sample goes straight to the caller's sink.
 */
#ifndef SPURDYN_SIMULATE_H
#define SPURDYN_SIMULATE_H

#include "spurdyn/gear.h"
#include "spurdyn/solver.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SD_MAX_PERIOD 64

/* "Period" below is the model's period (sd_gear_model_period): a mesh
 * period, or with a faulty tooth (N > 1 mesh cycles per period) one
 * revolution of the faulty gear. Time resolution is per mesh period. */
typedef struct {
    sd_solver_options solver;
    long transient_periods;   /* model periods discarded */
    long record_periods;      /* model periods recorded */
    int samples_per_period;   /* time-series samples per MESH period (0: no time series) */
    double x0, v0;            /* initial state at tau = 0 */
    int max_period;           /* largest period searched (model periods), <= SD_MAX_PERIOD */
    double period_tol;        /* Poincaré points equal within tol (1 + |x| + |v|) */
    long max_events_per_period; /* event-storm cap per mesh period (0: none) */
    long spectrum_periods;    /* spectrum of x and F over the last this many recorded
                                 model periods (0: none; needs samples_per_period > 0) */
    /* NULL, or a trajectory of the same model that receives the run's
     * discrete state at tau_end (sd_gear_sim_copy_state: contact side, mesh
     * segment, an active impact interval): what continuing the run needs
     * (sd_gear_top_exponent). Filled whenever the run ends, also on error. */
    sd_gear_sim *end_state;
} sd_sim_options;

sd_sim_options sd_sim_options_default(void);

/* Where the recorded window goes. Any callback may be NULL; a nonzero
 * return stops the run (sd_simulate returns SD_ERR_EVENT with status text
 * "stopped by the caller"). */
typedef struct {
    int (*on_sample)(void *ctx, double tau, const double *y, double force, int state, int in_impact);
    int (*on_poincare)(void *ctx, long n, double tau, const double *y);
    /* impact_force: the force the event carried (sd_gear_sim_event_impact's
     * peak; 0 for events that are not boundary impacts). */
    int (*on_event)(void *ctx, double tau, int kind, const double *y_before, const double *y_after,
                    double impact_force);
    /* At the end: one-sided amplitude spectra of x and F over the last
     * spectrum_periods model periods; bin k is k / (spectrum_periods N)
     * mesh orders (order_step). */
    int (*on_spectrum)(void *ctx, size_t nbins, double order_step, const double *amp_x, const double *amp_F);
    /* Progress: fraction of all periods done, in [0, 1]. */
    void (*on_progress)(void *ctx, double fraction);
    void *ctx;
} sd_sim_sink;

typedef struct {
    int status;                  /* SD_OK or a negative sd_status */
    double tau_end, y_end[2];    /* where the run ended */
    int period;                  /* detected period in model periods (cycles mesh periods each), 0 if none */
    int cycles;                  /* mesh periods per model period: 1, or the faulty gear's teeth */
    double x_min, x_max, v_min, v_max;
    double x_rms;                /* RMS of x over the window's samples, the last left out (it
                                    repeats the first's phase), as F_mean */
    double F_min, F_max;         /* dynamic force extremes at samples and events, boundary-impact
                                    peaks included (sd_gear_sim_event_impact) */
    int F_min_impact, F_max_impact; /* that extreme is a boundary impact's peak */
    double F_impact_max;         /* largest |F| of a boundary impact (0: none in the window) */
    unsigned long impact_peaks;  /* boundary-impact peaks in the window */
    double F_impulse;            /* sum of the impulses of F of instantaneous resets */
    double F_mean;               /* time mean of F over the window, impulses included: the
                                    samples' rectangle rule (last sample excluded) plus
                                    F_impulse / window; NaN without samples */
    double time_fraction[SD_STATE_COUNT];
    unsigned long events[SD_EV_KIND_COUNT];
    unsigned long impacts, impacts_truncated;
    int reaches_back;            /* the back flank reached in the window: time in back contact, or an
                                    event's state at x <= -D (a back impact); from the model's states
                                    and events, not from the uniform samples */
    int disengages;              /* time in disengagement > 0 */
    double min_gap_drive;        /* min over the window of |x - D| (grazing indicator) */
    sd_solver_stats stats;
} sd_sim_summary;

int sd_simulate(const sd_gear_model *m, const sd_sim_options *opt, const sd_sim_sink *sink,
                sd_sim_summary *out);

/* Smallest p <= max_p with |P_n - P_{n-p}| <= tol (1 + |P_n|) for the last
 * comparisons available (up to 2 max_p of them); 0 if none. pts holds n
 * points (x, v) interleaved, oldest first. */
int sd_detect_period(const double *pts, long n, int max_p, double tol);

#ifdef __cplusplus
}
#endif
#endif
