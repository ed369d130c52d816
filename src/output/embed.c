/* embed.c — the entry points of spurdyn/embed.h: the CLI's info, simulate
 * and sweep, and the Lyapunov exponents of a steady state, each filling an
 * sd_embed_result (embed_result.c) instead of writing files. The JSON
 * writers are the CLI's own (spurdyn/info.h, sd_write_summary_json), so the
 * Python module and the files cannot disagree on a field. */
#include "spurdyn/embed.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "embed_result.h"
#include "spurdyn/classify.h"
#include "spurdyn/continue_run.h"
#include "spurdyn/info.h"
#include "spurdyn/lyapunov.h"
#include "spurdyn/output.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/simulate_output.h"
#include "spurdyn/sweep.h"

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static void say(char *err, size_t errlen, const char *fmt, ...)
{
    if (!err || !errlen) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
}

sd_config *sd_embed_config(const char *ini_path, const char *const *sets, size_t nsets, char *err, size_t errlen)
{
    say(err, errlen, "%s", "");
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *c = sd_config_alloc(schema, n);
    if (!c) {
        say(err, errlen, "%s", "out of memory");
        return NULL;
    }
    int rc = ini_path && *ini_path ? sd_config_load_file(c, ini_path, err, errlen) : 0;
    for (size_t i = 0; i < nsets && !rc; ++i) rc = sd_config_set(c, sets[i], err, errlen);
    if (rc) {
        sd_config_free(c);
        return NULL;
    }
    return c;
}

/* A fresh result, or SD_EMBED_ERR_NOMEM. */
static int new_result(sd_embed_result **out, char *err, size_t errlen)
{
    say(err, errlen, "%s", "");
    *out = sd_embed_result_new();
    if (*out) return SD_EMBED_OK;
    say(err, errlen, "%s", "out of memory");
    return SD_EMBED_ERR_NOMEM;
}

/* Frees *out and reports rc with nothing returned. */
static int fail(sd_embed_result **out, int rc, char *err, size_t errlen)
{
    sd_embed_result_free(*out);
    *out = NULL;
    if (rc == SD_EMBED_ERR_NOMEM) say(err, errlen, "%s", "out of memory");
    return rc;
}

/* "a|b|c" from name(0 .. count-1) into buf. */
static const char *levels(char *buf, size_t n, const char *(*name)(int), int count)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; i < count && k < n; ++i) k += (size_t)snprintf(buf + k, n - k, "%s%s", i ? "|" : "", name(i));
    return buf;
}

static const char *motion_name(int m) { return sd_motion_name((sd_motion)m); }

/* ----- info ---------------------------------------------------------------- */

int sd_embed_info(const sd_config *c, sd_embed_result **out, char *err, size_t errlen)
{
    int rc = new_result(out, err, errlen);
    if (rc) return rc;
    sd_pair *p = sd_pair_from_config(c, err, errlen);
    if (!p) return fail(out, SD_EMBED_ERR_INPUT, err, errlen);
    FILE *f = sd_embed_json_open(*out);
    rc = !f || sd_info_write_json(c, p, f) ? SD_EMBED_ERR_NOMEM : SD_EMBED_OK;
    if (f && sd_embed_json_close(*out, f)) rc = SD_EMBED_ERR_NOMEM;
    sd_pair_free(p);
    return rc ? fail(out, rc, err, errlen) : SD_EMBED_OK;
}

/* ----- simulate ------------------------------------------------------------ */

typedef struct {
    sd_embed_result *r;
    size_t ts, pc, ev, sp; /* table indices */
    int nomem;
} sim_tables;

static int keep(sim_tables *s, size_t t, const double *row)
{
    if (sd_embed_append(s->r, t, row)) s->nomem = 1;
    return s->nomem;
}

static int on_sample(void *ctx, double tau, const double *y, double force, int state, int in_impact)
{
    const double row[6] = {tau, y[0], y[1], force, state, in_impact};
    return keep(ctx, ((sim_tables *)ctx)->ts, row);
}

static int on_poincare(void *ctx, long n, double tau, const double *y)
{
    const double row[4] = {(double)n, tau, y[0], y[1]};
    return keep(ctx, ((sim_tables *)ctx)->pc, row);
}

static int on_event(void *ctx, double tau, int kind, const double *yb, const double *ya, double impact_force)
{
    if (kind == SD_EV_SEGMENT) return 0; /* a breakpoint, not an event of the motion (as events.csv) */
    const double row[7] = {tau, kind, yb[0], yb[1], ya[0], ya[1], impact_force};
    return keep(ctx, ((sim_tables *)ctx)->ev, row);
}

static int on_spectrum(void *ctx, size_t nbins, double order_step, const double *amp_x, const double *amp_F)
{
    sim_tables *s = ctx;
    for (size_t k = 0; k < nbins; ++k) {
        const double row[3] = {(double)k * order_step, amp_x[k], amp_F[k]};
        if (keep(s, s->sp, row)) return 1;
    }
    return 0;
}

static int add_sim_tables(sim_tables *s, int want_ts, int want_spectrum)
{
    char st[256], ev[512];
    levels(st, sizeof st, sd_mesh_state_name, SD_STATE_COUNT);
    levels(ev, sizeof ev, sd_gear_event_name, SD_EV_KIND_COUNT);
    static const char *pc_cols[] = {"n", "tau", "x", "v"};
    static const char *ts_cols[] = {"tau", "x", "v", "F", "state", "impact"};
    static const char *ev_cols[] = {"tau", "kind", "x_before", "v_before", "x_after", "v_after", "F_impact"};
    static const char *sp_cols[] = {"order", "amp_x", "amp_F"};
    const char *ts_levels[] = {NULL, NULL, NULL, NULL, st, NULL};
    const char *ev_levels[] = {NULL, ev, NULL, NULL, NULL, NULL, NULL};
    s->pc = sd_embed_add_table(s->r, "poincare", 4, pc_cols, NULL);
    s->ts = want_ts ? sd_embed_add_table(s->r, "timeseries", 6, ts_cols, ts_levels) : 0;
    s->ev = sd_embed_add_table(s->r, "events", 7, ev_cols, ev_levels);
    s->sp = want_spectrum ? sd_embed_add_table(s->r, "spectrum", 3, sp_cols, NULL) : 0;
    return s->pc == SD_EMBED_NONE || s->ts == SD_EMBED_NONE || s->ev == SD_EMBED_NONE || s->sp == SD_EMBED_NONE;
}

int sd_embed_simulate(const sd_config *c, sd_embed_result **out, char *err, size_t errlen)
{
    int rc = new_result(out, err, errlen);
    if (rc) return rc;
    sd_pair *p = sd_pair_from_config(c, err, errlen);
    if (!p) return fail(out, SD_EMBED_ERR_INPUT, err, errlen);
    const sd_gear_model *m = sd_pair_get_model(p);
    sd_sim_options so = sd_sim_options_from_config(c, m);
    sim_tables s = {.r = *out};
    int want_ts = so.samples_per_period > 0;
    char *cfg = sd_config_text(c, 0);
    if (!cfg || add_sim_tables(&s, want_ts, so.spectrum_periods > 0)) {
        free(cfg);
        sd_pair_free(p);
        return fail(out, SD_EMBED_ERR_NOMEM, err, errlen);
    }
    sd_sim_sink sink = {.on_sample = want_ts ? on_sample : NULL,
                        .on_poincare = on_poincare,
                        .on_event = on_event,
                        .on_spectrum = on_spectrum,
                        .ctx = &s};
    sd_sim_summary sum;
    double t0 = sd_monotonic_seconds();
    int status = sd_simulate(m, &so, &sink, &sum);
    double wall = sd_monotonic_seconds() - t0;
    FILE *f = s.nomem ? NULL : sd_embed_json_open(*out);
    if (f) {
        sd_write_summary_json(f, &sum, p, c, cfg, wall);
        if (sd_embed_json_close(*out, f)) s.nomem = 1;
    } else {
        s.nomem = 1;
    }
    free(cfg);
    sd_pair_free(p);
    if (s.nomem) return fail(out, SD_EMBED_ERR_NOMEM, err, errlen);
    if (status != SD_OK) {
        say(err, errlen, "numerical fault at tau = %.10g (x = %.10g, v = %.10g): %s", sum.tau_end, sum.y_end[0],
            sum.y_end[1], sd_status_string(status));
        return SD_EMBED_ERR_NUMERICAL;
    }
    return SD_EMBED_OK;
}

/* ----- sweep --------------------------------------------------------------- */

/* up|down|both and on|off|both as the CLI's --direction and --impact. */
static int parse_choice(const char *what, const char *text, const char *const *names, const int *codes, int def,
                        int *out, char *err, size_t errlen)
{
    if (!text) {
        *out = def;
        return 0;
    }
    for (int i = 0; names[i]; ++i)
        if (!strcmp(text, names[i])) {
            *out = codes[i];
            return 0;
        }
    say(err, errlen, "%s '%s': invalid (allowed: %s|%s|%s)", what, text, names[0], names[1], names[2]);
    return SD_EMBED_ERR_INPUT;
}

/* The values must be the CLI's grid: the continuation runs along it. */
static int check_grid(const double *values, size_t n, char *err, size_t errlen)
{
    if (n < 2) {
        say(err, errlen, "values: %zu given (allowed: at least 2 evenly spaced values, e.g. numpy.linspace(A, B, N))",
            n);
        return SD_EMBED_ERR_INPUT;
    }
    double a = values[0], b = values[n - 1], tol = 1e-12 * fabs(b - a) / (double)(n - 1);
    for (size_t i = 1; i + 1 < n; ++i) {
        double v = sd_sweep_value(a, b, (long)n, (long)i);
        if (!(fabs(values[i] - v) <= tol)) {
            say(err, errlen,
                "values[%zu] = %.17g: not on the sweep's grid from %.17g to %.17g in %zu values (expected %.17g; "
                "allowed: evenly spaced values, e.g. numpy.linspace(A, B, N))",
                i, values[i], a, b, n, v);
            return SD_EMBED_ERR_INPUT;
        }
    }
    return 0;
}

static int add_sweep_tables(sd_embed_result *r, const sd_sweep_result *s)
{
    char mo[128];
    levels(mo, sizeof mo, motion_name, SD_MOTION_CHAOTIC + 1);
    static const char *row_cols[] = {"value", "direction", "impact", "period", "tle", "x_min", "x_max", "x_rms",
                                     "F_max", "disengaged_fraction", "back_contact", "tle_error", "motion",
                                     "x_end", "v_end"};
    const char *row_levels[] = {NULL, "up|down", "off|on", NULL, NULL, NULL, NULL, NULL,
                                NULL, NULL,      NULL,     NULL, mo,   NULL, NULL};
    static const char *bif_cols[] = {"value", "direction", "impact", "x", "v"};
    static const char *bif_levels[] = {NULL, "up|down", "off|on", NULL, NULL};
    size_t tr = sd_embed_add_table(r, "rows", 15, row_cols, row_levels);
    size_t tb = sd_embed_add_table(r, "bifurcation", 5, bif_cols, bif_levels);
    if (tr == SD_EMBED_NONE || tb == SD_EMBED_NONE) return SD_EMBED_ERR_NOMEM;
    for (size_t i = 0; i < s->nrows; ++i) {
        const sd_sweep_row *w = &s->rows[i];
        double dir = w->direction == SD_SWEEP_DOWN;
        const double row[15] = {w->value, dir,      w->impact, w->period, w->tle,
                                w->x_min, w->x_max, w->x_rms,  w->F_max,  w->disengaged_fraction,
                                w->back_contact, w->tle_error, w->motion, w->x_end, w->v_end};
        if (sd_embed_append(r, tr, row)) return SD_EMBED_ERR_NOMEM;
        const double *pt = s->poincare + 2 * w->poincare_first;
        for (size_t j = 0; j < w->poincare_count; ++j) {
            const double b[5] = {w->value, dir, w->impact, pt[2 * j], pt[2 * j + 1]};
            if (sd_embed_append(r, tb, b)) return SD_EMBED_ERR_NOMEM;
        }
    }
    return SD_EMBED_OK;
}

int sd_embed_sweep(const sd_config *c, const char *param, const double *values, size_t n, const char *direction,
                   const char *impact, int flags, int threads, sd_embed_result **out, char *err, size_t errlen)
{
    *out = NULL;
    say(err, errlen, "%s", "");
    static const char *dir_names[] = {"up", "down", "both", NULL}, *imp_names[] = {"on", "off", "both", NULL};
    static const int dir_codes[] = {SD_SWEEP_UP, SD_SWEEP_DOWN, SD_SWEEP_UP | SD_SWEEP_DOWN},
                     imp_codes[] = {SD_SWEEP_IMPACT_ON, SD_SWEEP_IMPACT_OFF,
                                    SD_SWEEP_IMPACT_ON | SD_SWEEP_IMPACT_OFF};
    sd_sweep_options o = sd_sweep_options_default();
    if (parse_choice("direction", direction, dir_names, dir_codes, SD_SWEEP_UP, &o.directions, err, errlen) ||
        parse_choice("impact", impact, imp_names, imp_codes, 0, &o.impact, err, errlen) ||
        check_grid(values, n, err, errlen))
        return SD_EMBED_ERR_INPUT;
    o.param = param ? param : "";
    o.from = values[0];
    o.to = values[n - 1];
    o.points = (long)n;
    if (flags & ~(SD_EMBED_SWEEP_TLE | SD_EMBED_SWEEP_POINTS_ONLY)) {
        say(err, errlen, "flags = %d: unknown bits (allowed: SD_EMBED_SWEEP_TLE | SD_EMBED_SWEEP_POINTS_ONLY)", flags);
        return SD_EMBED_ERR_INPUT;
    }
    o.tle = (flags & SD_EMBED_SWEEP_TLE) != 0;
    o.points_only = (flags & SD_EMBED_SWEEP_POINTS_ONLY) != 0;
    o.threads = threads;
    if (sd_sweep_check(c, &o, err, errlen)) return SD_EMBED_ERR_INPUT;
    sd_sweep_result *s = NULL;
    int src = sd_sweep_run(c, &o, &s, err, errlen);
    if (!s) return src == SD_SWEEP_ERR_ARG ? SD_EMBED_ERR_INPUT : SD_EMBED_ERR_NOMEM;
    int rc = new_result(out, err, errlen);
    char *cfg = rc ? NULL : sd_config_text(c, 0);
    FILE *f = cfg ? sd_embed_json_open(*out) : NULL;
    if (!f || add_sweep_tables(*out, s)) rc = SD_EMBED_ERR_NOMEM;
    if (f) {
        fputs("{\"param\": ", f);
        sd_json_string(f, o.param);
        fprintf(f, ", \"segments\": %zu, \"values_total\": %zu, \"complete\": %s, \"fault\": ", s->segments,
                s->values_total, src == SD_SWEEP_OK ? "true" : "false");
        sd_json_string(f, s->fault);
        fputs(", \"config\": ", f);
        sd_json_string(f, cfg);
        fputs("}\n", f);
        if (sd_embed_json_close(*out, f)) rc = SD_EMBED_ERR_NOMEM;
    }
    free(cfg);
    int status = s->status;
    if (src == SD_SWEEP_ERR_FAULT)
        say(err, errlen, "%s at %s", status == SD_ERR_BADARG ? "invalid configuration" : "numerical fault", s->fault);
    sd_sweep_result_free(s);
    if (rc) return fail(out, rc, err, errlen);
    /* A value that cannot be built is bad input, as for the CLI (exit 2):
     * no partial result, the message names the value. */
    if (src == SD_SWEEP_ERR_FAULT && status == SD_ERR_BADARG) return fail(out, SD_EMBED_ERR_INPUT, err, errlen);
    return src == SD_SWEEP_ERR_FAULT ? SD_EMBED_ERR_NUMERICAL : SD_EMBED_OK;
}

/* ----- continuation ---------------------------------------------------------- */

static const char *bif_name(int t) { return sd_bifurcation_name(t); }

static int add_branch_tables(sd_embed_result *r, const sd_continuation_result *cr)
{
    static const char *bcols[] = {"branch", "value",  "period", "x",      "v",      "stable", "mu_max_abs", "x_min",
                                  "x_max",  "mu1_re", "mu1_im", "mu2_re", "mu2_im", "events", "approach",   "residual"};
    const char *blev[16] = {NULL};
    char types[128];
    levels(types, sizeof types, bif_name, SD_BIF_TYPE_COUNT);
    static const char *fcols[] = {"type", "value", "period", "x", "v", "mu_re", "mu_im", "branch", "bracket", "child"};
    const char *flev[10] = {types, NULL};
    size_t tb = sd_embed_add_table(r, "branch", 16, bcols, blev);
    size_t tf = sd_embed_add_table(r, "bifurcations", 10, fcols, flev);
    if (tb == SD_EMBED_NONE || tf == SD_EMBED_NONE) return SD_EMBED_ERR_NOMEM;
    for (size_t i = 0; i < cr->npoints; ++i) {
        const sd_orbit *o = &cr->points[i].orbit;
        const double row[16] = {cr->points[i].branch, o->p, o->period, o->u[0], o->u[1], o->stable, o->mu_max_abs,
                                o->coord_min, o->coord_max, o->mu_re[0], o->mu_im[0], o->mu_re[1], o->mu_im[1],
                                (double)o->nevents, isfinite(o->approach) ? o->approach : NAN, o->residual};
        if (sd_embed_append(r, tb, row)) return SD_EMBED_ERR_NOMEM;
    }
    for (size_t i = 0; i < cr->nbifs; ++i) {
        const sd_bifurcation *b = &cr->bifs[i];
        const double row[10] = {b->type, b->orbit.p, b->orbit.period, b->orbit.u[0], b->orbit.u[1], b->mu_re,
                                b->mu_im, b->branch, b->bracket, b->child};
        if (sd_embed_append(r, tf, row)) return SD_EMBED_ERR_NOMEM;
    }
    return SD_EMBED_OK;
}

int sd_embed_continue(const sd_config *c, const char *param, double from, double to, int period, const char *start,
                      double x, double v, long sweep_points, int period_filter, int pd_depth, double ds,
                      long max_points, double tol, sd_embed_result **out, char *err, size_t errlen)
{
    *out = NULL;
    say(err, errlen, "%s", "");
    static const char *start_names[] = {"simulation", "state", "sweep", NULL};
    static const int start_codes[] = {0, 1, 2};
    sd_continue_run_options o = sd_continue_run_options_default();
    if (parse_choice("start", start, start_names, start_codes, 0, &o.start, err, errlen)) return SD_EMBED_ERR_INPUT;
    o.param = param;
    o.from = from, o.to = to;
    o.period = period;
    o.x = x, o.v = v;
    if (sweep_points > 0) o.sweep_points = sweep_points;
    o.period_filter = period_filter != 0;
    if (pd_depth >= 0) o.pd_depth = pd_depth;
    if (ds > 0) o.ds = ds;
    if (max_points > 0) o.max_points = max_points;
    if (tol > 0) o.tol = tol;
    char args[700] = "";
    sd_continuation_result *cr = NULL;
    int crc = sd_continue_run(c, &o, &cr, args, sizeof args, err, errlen);
    if (crc) return crc == SD_CONTINUE_RUN_ERR_NOMEM ? SD_EMBED_ERR_NOMEM
                    : crc == SD_CONTINUE_RUN_ERR_NUMERICAL ? SD_EMBED_ERR_NUMERICAL
                                                           : SD_EMBED_ERR_INPUT;
    int rc = new_result(out, err, errlen);
    char *cfg = rc ? NULL : sd_config_text(c, 0);
    FILE *f = cfg ? sd_embed_json_open(*out) : NULL;
    if (!f || add_branch_tables(*out, cr)) rc = SD_EMBED_ERR_NOMEM;
    if (f) {
        fputs("{\"param\": ", f);
        sd_json_string(f, param);
        fputs(", \"args\": ", f);
        sd_json_string(f, args);
        fprintf(f, ", \"branches\": %d, \"complete\": %s, \"fault\": ", cr->nbranches, cr->status ? "false" : "true");
        sd_json_string(f, cr->fault);
        fputs(", \"config\": ", f);
        sd_json_string(f, cfg);
        fputs("}\n", f);
        if (sd_embed_json_close(*out, f)) rc = SD_EMBED_ERR_NOMEM;
    }
    free(cfg);
    int status = cr->status;
    if (status) say(err, errlen, "%s", cr->fault);
    sd_continuation_result_free(cr);
    if (rc) return fail(out, rc, err, errlen);
    return status ? SD_EMBED_ERR_NUMERICAL : SD_EMBED_OK;
}

/* ----- Lyapunov exponents -------------------------------------------------- */

int sd_embed_lyapunov(const sd_config *c, const char *method, int nexp, sd_embed_result **out, char *err,
                      size_t errlen)
{
    *out = NULL;
    say(err, errlen, "%s", "");
    int two = method && !strcmp(method, "two-trajectory");
    if (method && !two && strcmp(method, "variational")) {
        say(err, errlen, "method '%s': invalid (allowed: variational|two-trajectory)", method);
        return SD_EMBED_ERR_INPUT;
    }
    if (nexp < 1 || nexp > (two ? 1 : 2)) {
        say(err, errlen, "nexp %d: invalid (allowed: %s)", nexp,
            two ? "1: the two-trajectory estimate gives the top exponent only" : "1 or 2");
        return SD_EMBED_ERR_INPUT;
    }
    sd_pair *p = sd_pair_from_config(c, err, errlen);
    if (!p) return SD_EMBED_ERR_INPUT;
    const sd_gear_model *m = sd_pair_get_model(p);
    sd_sim_options so = sd_sim_options_from_config(c, m);
    sd_sim_sink none = {0};
    sd_sim_summary sum;
    /* The exponents continue the run in its own discrete state. */
    sd_gear_sim *end = sd_gear_sim_alloc(m, 0);
    so.end_state = end;
    int status = end ? sd_simulate(m, &so, &none, &sum) : SD_ERR_NOMEM;
    if (!end) sum.tau_end = sum.y_end[0] = sum.y_end[1] = 0.0;
    sd_lyap_result lr;
    memset(&lr, 0, sizeof lr);
    if (status == SD_OK) {
        sd_lyap_options lo = sd_lyap_options_default();
        lo.start_state = end;
        lo.start_tau = sum.tau_end;
        lo.transient_periods = 0;
        lo.periods = so.record_periods;
        lo.nexp = nexp;
        lo.solver = so.solver;
        status = two ? sd_gear_lyapunov_two_trajectory(m, sum.y_end, &lo, &lr) : sd_gear_lyapunov(m, sum.y_end, &lo, &lr);
        if (status == SD_OK && lr.n < 1) status = SD_ERR_BADARG;
    } else {
        say(err, errlen, "numerical fault at tau = %.10g (x = %.10g, v = %.10g): %s", sum.tau_end, sum.y_end[0],
            sum.y_end[1], sd_status_string(status));
    }
    sd_gear_sim_free(end);
    sd_pair_free(p);
    if (status != SD_OK) {
        if (!err || !errlen || !*err)
            say(err, errlen, "Lyapunov exponents: %s",
                status == SD_ERR_BADARG ? "no exponent" : sd_status_string(status));
        return SD_EMBED_ERR_NUMERICAL;
    }
    int rc = new_result(out, err, errlen);
    if (rc) return rc;
    char *cfg = sd_config_text(c, 0);
    FILE *f = cfg ? sd_embed_json_open(*out) : NULL;
    if (f) {
        fprintf(f, "{\"method\": \"%s\", \"exponents\": [", two ? "two-trajectory" : "variational");
        for (int i = 0; i < lr.n; ++i) {
            if (i) fputs(", ", f);
            sd_json_number(f, lr.exponent[i], 17);
        }
        fputs("], \"top_error\": ", f);
        sd_json_number(f, lr.top_error, 17);
        fputs(", \"exponent_sum\": ", f);
        sd_json_number(f, !two && lr.n == 2 ? lr.exponent_sum : NAN, 17);
        fprintf(f, ", \"events\": %lu, \"time\": ", lr.events);
        sd_json_number(f, lr.time, 17);
        fputs(", \"start\": [", f);
        sd_json_number(f, sum.y_end[0], 17);
        fputs(", ", f);
        sd_json_number(f, sum.y_end[1], 17);
        fputs("], \"config\": ", f);
        sd_json_string(f, cfg);
        fputs("}\n", f);
        rc = sd_embed_json_close(*out, f);
    } else {
        rc = SD_EMBED_ERR_NOMEM;
    }
    free(cfg);
    return rc ? fail(out, rc, err, errlen) : SD_EMBED_OK;
}
