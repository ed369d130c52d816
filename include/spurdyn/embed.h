/* spurdyn/embed.h — the library for callers through a foreign-function
 * interface (the Python module python/spurdyn, over ctypes): a
 * configuration from an INI file plus "section.key=value" assignments, and
 * every result as one JSON text plus named tables of doubles, read through
 * a handful of accessors. A caller never mirrors a C structure; it passes
 * strings and arrays, gets a status and a one-line message, and copies the
 * columns out.
 *
 *   char err[1024];
 *   const char *sets[] = {"model.omega=1.1", "solver.periods=50"};
 *   sd_config *c = sd_embed_config(NULL, sets, 2, err, sizeof err);
 *   sd_embed_result *r = NULL;
 *   if (!c || sd_embed_simulate(c, &r, err, sizeof err) == SD_EMBED_ERR_INPUT) ...
 *   size_t t = sd_embed_table_find(r, "poincare");
 *   const double *x = sd_embed_column(r, t, sd_embed_column_find(r, t, "x"));
 *   ... sd_embed_table_rows(r, t) values ...
 *   sd_embed_result_free(r);
 *   sd_config_free(c);
 *
 * Results. Each entry point fills *out with
 *   - a JSON text (sd_embed_json): an object, e.g. simulate's is summary.json;
 *   - tables (sd_embed_table_*): a name, columns of equal length, each a
 *     name and nrows doubles. A categorical column (mesh state, event kind,
 *     direction, ...) holds 0-based indices into its levels, the
 *     '|'-separated names of sd_embed_column_levels (the words the CLI's
 *     CSV files write); a numeric column has levels NULL.
 * Which JSON members and tables each entry point gives is said there; the
 * column names are those of the CLI's CSV files.
 *
 * Status: every entry point returns SD_EMBED_OK, SD_EMBED_ERR_INPUT (bad
 * configuration or arguments: nothing ran, *out is NULL, err holds the line
 * the CLI would print for the same input, naming the key or argument and
 * what is allowed), SD_EMBED_ERR_NUMERICAL (the run failed part way: *out
 * holds what was computed up to there, err says where and why) or
 * SD_EMBED_ERR_NOMEM (*out NULL). err, if errlen > 0, is "" on success.
 *
 * Nothing here has global state: configurations and results are
 * independent objects, and any number of calls may run concurrently on
 * distinct configurations (or on one, which is only read).
 */
#ifndef SPURDYN_EMBED_H
#define SPURDYN_EMBED_H

#include <stddef.h>

#include "spurdyn/config.h"
#include "spurdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The embedding's names of sd_status codes (spurdyn/status.h). */
enum {
    SD_EMBED_OK = SD_OK,
    SD_EMBED_ERR_NOMEM = SD_ERR_NOMEM,
    SD_EMBED_ERR_INPUT = SD_ERR_INPUT,
    SD_EMBED_ERR_NUMERICAL = SD_ERR_FAULT
};

/* sd_embed_table_find / sd_embed_column_find: not there. */
#define SD_EMBED_NONE ((size_t)-1)

typedef struct sd_embed_result_ sd_embed_result;

/* ----- configuration ----------------------------------------------------- */

/* The full schema (spurdyn/schema.h) at its defaults, then the INI file
 * ini_path (NULL or "": none), then the nsets "section.key=value"
 * assignments in order — what `spurdyn CMD -c FILE --set ...` loads. NULL
 * with the message in err (e.g. "--set model.omega=-1: out of range '-1'
 * (allowed: real > 0)"). Free with sd_config_free. */
sd_config *sd_embed_config(const char *ini_path, const char *const *sets, size_t nsets, char *err, size_t errlen);

/* ----- entry points ------------------------------------------------------ */

/* `spurdyn info --json`: JSON as that command prints it (spurdyn/info.h);
 * no tables. */
int sd_embed_info(const sd_config *c, sd_embed_result **out, char *err, size_t errlen);

/* `spurdyn simulate` in memory. JSON: summary.json. Tables, with the
 * columns of the CSV files of the same names:
 *   "poincare"   n, tau, x, v                      (every mesh period)
 *   "timeseries" tau, x, v, F, state*, impact      (none when
 *                                                   output.samples_per_period = 0)
 *   "events"     tau, kind*, x_before, v_before, x_after, v_after
 *   "spectrum"   order, amp_x, amp_F               (when output.spectrum_periods > 0)
 * (* categorical). On SD_EMBED_ERR_NUMERICAL the tables end where the run
 * did and the JSON says "complete": false. */
int sd_embed_simulate(const sd_config *c, sd_embed_result **out, char *err, size_t errlen);

/* `spurdyn sweep --param PARAM --from values[0] --to values[n-1] --points n
 * --direction DIRECTION --impact IMPACT [--tle] --threads THREADS`
 * (spurdyn/sweep.h). values must be that command's grid
 * (sd_sweep_value(values[0], values[n-1], n, i), e.g. numpy.linspace): the
 * sweep continues the state along it, so any other list would be a
 * different computation; a value off the grid by more than 1e-12 of the
 * step is an input error naming it. direction: "up", "down" or "both"
 * (NULL: up); impact: "on", "off" or "both" (NULL: as configured); flags:
 * SD_EMBED_SWEEP_TLE (--tle) and SD_EMBED_SWEEP_POINTS_ONLY (--points-only:
 * x_min, x_max, x_rms, F_max NaN); threads
 * 0: all cores (the result does not depend on it). JSON: {"param",
 * "segments", "values_total", "complete", "fault", "config"}. Tables:
 *   "rows"        value, direction*, impact*, period, tle, x_min, x_max,
 *                 x_rms, F_max, disengaged_fraction, back_contact,
 *                 tle_error, motion*, x_end, v_end   (sweep.csv and the
 *                 final states; tle, tle_error NaN without tle)
 *   "bifurcation" value, direction*, impact*, x, v    (bifurcation.csv)
 * On SD_EMBED_ERR_NUMERICAL the rows up to the failed value (sweep.h:
 * "Faults"); err as the CLI prints it. */
enum { SD_EMBED_SWEEP_TLE = 1, SD_EMBED_SWEEP_POINTS_ONLY = 2 };
int sd_embed_sweep(const sd_config *c, const char *param, const double *values, size_t n, const char *direction,
                   const char *impact, int flags, int threads, sd_embed_result **out, char *err,
                   size_t errlen);

/* `spurdyn continue --param PARAM --from from --to to --period PERIOD
 * [--start X,V | --start-sweep [--sweep-points N]] --pd-depth K --ds S
 * --max-points M --tol T` (spurdyn/continue_run.h) in memory: start
 * "simulation" (the end of a simulation at from; NULL: this), "state"
 * (Newton from (x, v) at from) or "sweep" (every attractor of a coarse up
 * sweep of sweep_points values; period_filter: only period-PERIOD ones, as
 * --period with --start-sweep). pd_depth < 0 and ds, max_points, tol <= 0: the
 * CLI's defaults (3, 0.01, 2000, 1e-11). JSON: {"param", "args" (the
 * equivalent CLI arguments), "complete", "fault", "config"}. Tables:
 *   "branch"       branch, value, period, x, v, stable, mu_max_abs, x_min,
 *                  x_max, mu1_re, mu1_im, mu2_re, mu2_im, events, approach,
 *                  residual   (branch.csv)
 *   "bifurcations" type*, value, period, x, v, mu_re, mu_im, branch,
 *                  bracket, child   (bifurcations.csv; mu NaN for grazing
 *                  and event changes)
 * A branch that ended on a failure keeps its points: SD_EMBED_ERR_NUMERICAL
 * with the result (as the CLI's exit 3), err the fault. */
int sd_embed_continue(const sd_config *c, const char *param, double from, double to, int period, const char *start,
                      double x, double v, long sweep_points, int period_filter, int pd_depth, double ds,
                      long max_points, double tol, sd_embed_result **out, char *err, size_t errlen);

/* Lyapunov exponents of the steady state the simulation of c reaches: the
 * run of sd_embed_simulate (solver.transient + solver.periods mesh periods
 * from initial.x, initial.v), then from its final state (at tau = 0)
 * solver.periods more mesh periods of method "variational" (NULL: this;
 * tangent equations with saltation matrices) or "two-trajectory"
 * (spurdyn/lyapunov.h), nexp exponents (1 or 2; variational only, the
 * two-trajectory estimate gives the top one). With nexp 1 and the
 * variational method the top exponent is the TLE that `spurdyn sweep --tle`
 * reports for the same configuration at its first value. JSON: {"method",
 * "exponents": [...] (descending, per unit tau), "top_error",
 * "exponent_sum" (null unless nexp = 2), "events", "time", "start": [x, v],
 * "config"}; numbers as %.17g. No tables. */
int sd_embed_lyapunov(const sd_config *c, const char *method, int nexp, sd_embed_result **out, char *err,
                      size_t errlen);

/* ----- results ----------------------------------------------------------- */

void sd_embed_result_free(sd_embed_result *r);
/* The JSON text ("{}" when the entry point gives none). Owned by r. */
const char *sd_embed_json(const sd_embed_result *r);
size_t sd_embed_ntables(const sd_embed_result *r);
/* Index of the table called name, or SD_EMBED_NONE. */
size_t sd_embed_table_find(const sd_embed_result *r, const char *name);
const char *sd_embed_table_name(const sd_embed_result *r, size_t t);
size_t sd_embed_table_rows(const sd_embed_result *r, size_t t);
size_t sd_embed_table_ncols(const sd_embed_result *r, size_t t);
/* Index of column name in table t, or SD_EMBED_NONE. */
size_t sd_embed_column_find(const sd_embed_result *r, size_t t, const char *name);
const char *sd_embed_column_name(const sd_embed_result *r, size_t t, size_t j);
/* '|'-separated level names of a categorical column, NULL for a numeric one. */
const char *sd_embed_column_levels(const sd_embed_result *r, size_t t, size_t j);
/* The nrows values of column j (NULL when nrows is 0). Owned by r. */
const double *sd_embed_column(const sd_embed_result *r, size_t t, size_t j);

#ifdef __cplusplus
}
#endif
#endif
