/* figures.c — the spurdyn figures (spurdyn/plot.h): phase portrait,
 * Poincaré section, mesh force, bifurcation diagram with TLE, spectra and
 * the mesh-cycle functions, read from a result directory's CSV files (or
 * computed from its configuration) and drawn on plot_internal.h's canvas. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "plot_internal.h"
#include "spurdyn/schema.h"

/* Rows read from a time series at most (the last ones): bounded memory. */
#define MAX_SERIES_ROWS 2000000

/* the comparison run of a phase portrait (dashed, over the state colours) */
static const pl_rgb C_DASHED = {.r = 0.0, .g = 0.0, .b = 0.0};

int pl_file_exists(const char *dir, const char *name)
{
    char p[4096];
    struct stat st;
    return stat(pl_path(p, sizeof p, dir, name), &st) == 0 && S_ISREG(st.st_mode);
}

/* DIR/config.ini as a configuration (NULL with err). */
static sd_config *dir_config(const char *dir, char *err, size_t errlen)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *c = sd_config_alloc(schema, n);
    char p[4096];
    if (!c) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    if (sd_config_load_file(c, pl_path(p, sizeof p, dir, "config.ini"), err, errlen)) {
        sd_config_free(c);
        return NULL;
    }
    return c;
}

/* rows: a table without rows fails; else it passes without its columns
 * (a header alone has none to look up). */
static int read_checked(const char *dir, const char *name, size_t max_rows, pl_csv *t, const char *const *need,
                        int rows, char *err, size_t errlen)
{
    char p[4096];
    int rc = pl_csv_read(pl_path(p, sizeof p, dir, name), max_rows, t, err, errlen);
    if (rc || (!rows && !t->nrows)) return rc;
    for (; need && *need; ++need) {
        if (!pl_csv_col(t, *need)) return pl_fail(t, err, errlen, "%s: no column '%s'", p, *need);
    }
    return t->nrows ? 0 : pl_fail(t, err, errlen, "%s: no data rows", p);
}

int pl_read_table(const char *dir, const char *name, size_t max_rows, pl_csv *t, const char *const *need, char *err,
                  size_t errlen)
{
    return read_checked(dir, name, max_rows, t, need, 1, err, errlen);
}

int pl_read_optional(const char *dir, const char *name, pl_csv *t, const char *const *need, char *err,
                     size_t errlen)
{
    memset(t, 0, sizeof *t);
    return pl_file_exists(dir, name) ? read_checked(dir, name, 0, t, need, 0, err, errlen) : 0;
}

/* A gear result directory written before its pair's scales and mesh cycle
 * were recorded: the one-line error naming the command to re-run. */
static int missing_pair_file(const char *dir, const char *name, char *err, size_t errlen)
{
    char p[4096];
    return pl_fail(NULL, err, errlen,
                   "%s: missing (written with the results since spurdyn records the pair's scales and mesh cycle; "
                   "re-run the command that wrote %s)",
                   pl_path(p, sizeof p, dir, name), dir);
}

int pl_units_load(const char *dir, pl_units *u, char *err, size_t errlen)
{
    static const char *const need[] = {"length_m", "force_N", "omega_n_rad_s", "backlash", "omega",
                                       "speed_rpm_per_omega", "mesh_frequency_hz", "torque_Nm_per_load",
                                       "eta_T_at_zero_load", "eta_T_per_load", "eta_T_critical", "contact_ratio",
                                       "k_mean_N_per_m", "tca_load_N", "revolution_cycles",
                                       "revolution_k_mean_N_per_m", NULL};
    memset(u, 0, sizeof *u);
    if (!pl_file_exists(dir, "scales.csv")) return missing_pair_file(dir, "scales.csv", err, errlen);
    pl_csv t;
    int rc = pl_read_table(dir, "scales.csv", 0, &t, need, err, errlen);
    if (rc) return rc;
#define COL(name) pl_csv_col(&t, name)[0]
    double length = COL("length_m"), omega_n = COL("omega_n_rad_s");
    u->D = COL("backlash");
    u->omega = COL("omega");
    u->um = length * 1e6;
    u->ms = 1e3 / omega_n;
    u->m_s = length * omega_n;
    u->newton = COL("force_N");
    u->rpm_per_omega = COL("speed_rpm_per_omega");
    u->hz_per_order = COL("mesh_frequency_hz");
    u->Nm_per_load = COL("torque_Nm_per_load");
    u->eta0 = COL("eta_T_at_zero_load");
    u->eta_per_load = COL("eta_T_per_load");
    u->eta_critical = COL("eta_T_critical");
    u->contact_ratio = COL("contact_ratio");
    u->k_mean = COL("k_mean_N_per_m");
    u->tca_load = COL("tca_load_N");
    double cycles = COL("revolution_cycles");
    u->revolution_cycles = cycles >= 1.0 && cycles <= 1e6 ? (int)cycles : 0;
    u->revolution_k_mean = COL("revolution_k_mean_N_per_m");
#undef COL
    pl_csv_free(&t);
    return 0;
}

double pl_key_physical(const char *key, const pl_units *u, char *label, size_t n)
{
    const struct {
        const char *key, *what;
        double k;
    } map[] = {{"model.omega", "pinion speed (rpm, from model.omega)", u->rpm_per_omega},
               {"model.load", "pinion torque (N m, from model.load)", u->Nm_per_load},
               {"model.backlash", "total backlash (µm, from model.backlash)", 2.0 * u->um},
               {"model.ste", "STE amplitude (µm, from model.ste)", u->um},
               {"model.damping", "damping ratio ξ (from model.damping)", 0.5},
               {"initial.x", "initial x̄ (µm)", u->um},
               {"initial.v", "initial dx̄/dt (m/s)", u->m_s}};
    for (size_t i = 0; i < sizeof map / sizeof map[0]; ++i)
        if (!strcmp(key, map[i].key)) {
            snprintf(label, n, "%s", map[i].what);
            return map[i].k;
        }
    pl_key_label(key, label, n);
    return 1.0;
}

pl_axes pl_one_panel(const pl_fig *f)
{
    double w = pl_fig_width(f), h = pl_fig_height(f);
    return (pl_axes){.x = 78.0, .y = 46.0, .w = w - 78.0 - 22.0, .h = h - 46.0 - 52.0,
                     .xmin = 0, .xmax = 1, .ymin = 0, .ymax = 1};
}


/* ----- phase portrait --------------------------------------------------------- */

/* The labels of timeseries.csv's state column (README "Output files"),
 * read as the file's vocabulary, not from the model. */
enum { ST_DRIVE_SINGLE, ST_DRIVE_DOUBLE, ST_DISENGAGED, ST_BACK_SINGLE, ST_BACK_DOUBLE, ST_COUNT };
static const char *const state_label[ST_COUNT] = {"drive_single", "drive_double", "disengaged", "back_single",
                                                  "back_double"};

typedef struct {
    pl_csv ts;
    size_t first;         /* first row shown */
    const double *tau, *x, *v, *F, *state, *impact;
    int code[ST_COUNT];
    double D, omega;          /* in the plot's units: physical, D in um and omega per ms */
    int impact_on, physical;
    pl_units u;
} series;

/* physical: tau in ms, x in um, v in m/s, F in N (the run's own scales). */
static int series_load(const char *dir, double periods, int force_default, int physical, series *s, char *err,
                       size_t errlen)
{
    static const char *const need[] = {"tau", "x", "v", "F", "state", "impact", NULL};
    memset(s, 0, sizeof *s);
    sd_config *c = dir_config(dir, err, errlen);
    if (!c) return SD_PLOT_ERR_INPUT;
    s->impact_on = sd_config_get_bool(c, "impact.enabled");
    sd_config_free(c);
    /* the effective D and omega: [operating] keys may have set them */
    if (pl_units_load(dir, &s->u, err, errlen)) return SD_PLOT_ERR_INPUT;
    s->D = s->u.D;
    s->omega = s->u.omega;
    int rc = pl_read_table(dir, "timeseries.csv", MAX_SERIES_ROWS, &s->ts, need, err, errlen);
    if (rc) return rc;
    s->physical = physical;
    if (physical) {
        pl_csv_scale(&s->ts, "tau", s->u.ms);
        pl_csv_scale(&s->ts, "x", s->u.um);
        pl_csv_scale(&s->ts, "v", s->u.m_s);
        pl_csv_scale(&s->ts, "F", s->u.newton);
        s->D *= s->u.um;
        s->omega /= s->u.ms;
    }
    s->tau = pl_csv_col(&s->ts, "tau");
    s->x = pl_csv_col(&s->ts, "x");
    s->v = pl_csv_col(&s->ts, "v");
    s->F = pl_csv_col(&s->ts, "F");
    s->state = pl_csv_col(&s->ts, "state");
    s->impact = pl_csv_col(&s->ts, "impact");
    for (int k = 0; k < ST_COUNT; ++k) s->code[k] = pl_csv_code(&s->ts, "state", state_label[k]);
    double T = 2.0 * M_PI / s->omega, tau_end = s->tau[s->ts.nrows - 1], tau0 = s->tau[0];
    double recorded = (tau_end - tau0) / T;
    if (periods <= 0.0 && force_default) periods = fmin(5.0, recorded);
    if (periods > 0.0) {
        double from = tau_end - periods * T - 1e-9 * T;
        while (s->first + 1 < s->ts.nrows && s->tau[s->first] < from) ++s->first;
    }
    return 0;
}

/* Colour class of a state code: 0 double, 1 single, 2 disengaged. */
static int state_class(const series *s, double code)
{
    int c = (int)code;
    if (c == s->code[ST_DRIVE_DOUBLE] || c == s->code[ST_BACK_DOUBLE]) return 0;
    if (c == s->code[ST_DRIVE_SINGLE] || c == s->code[ST_BACK_SINGLE]) return 1;
    return 2;
}

/* Events of a run (for the trajectory's jumps and the markers). */
typedef struct {
    pl_csv t;
    int ok;
    const double *tau, *kind, *xb, *vb, *xa, *va;
} eventlist;

/* u: in the physical units of series_load (NULL: dimensionless). */
static void events_load(const char *dir, eventlist *e, const pl_units *u)
{
    char p[4096], err[256];
    memset(e, 0, sizeof *e);
    if (!pl_file_exists(dir, "events.csv") || pl_csv_read(pl_path(p, sizeof p, dir, "events.csv"), 0, &e->t, err, sizeof err))
        return;
    if (u) {
        pl_csv_scale(&e->t, "tau", u->ms);
        pl_csv_scale(&e->t, "x_before", u->um);
        pl_csv_scale(&e->t, "x_after", u->um);
        pl_csv_scale(&e->t, "v_before", u->m_s);
        pl_csv_scale(&e->t, "v_after", u->m_s);
    }
    e->tau = pl_csv_col(&e->t, "tau");
    e->kind = pl_csv_col(&e->t, "kind");
    e->xb = pl_csv_col(&e->t, "x_before");
    e->vb = pl_csv_col(&e->t, "v_before");
    e->xa = pl_csv_col(&e->t, "x_after");
    e->va = pl_csv_col(&e->t, "v_after");
    e->ok = e->tau && e->kind && e->xb && e->vb && e->xa && e->va;
    if (!e->ok) pl_csv_free(&e->t);
}

/* The sampled trajectory with the events' exact states inserted between
 * samples, coloured by state class; a jump (an impact changes v) breaks
 * the line instead of drawing a chord across it. */
static void draw_trajectory(pl_fig *f, const pl_axes *a, const series *s, const eventlist *ev, int dashed,
                            double width, const pl_rgb *mono)
{
    pl_rgb cls[3] = {C_DOUBLE, C_SINGLE, C_FREE};
    if (mono) cls[0] = cls[1] = cls[2] = *mono;
    size_t n = s->ts.nrows, k = 0;
    if (ev && ev->ok)
        while (k < ev->t.nrows && ev->tau[k] <= s->tau[s->first]) ++k;
    int cur = -1;
    double px = NAN, pv = NAN;
    for (size_t i = s->first; i < n; ++i) {
        int c = state_class(s, s->state[i]);
        if (c != cur) {
            if (cur >= 0) {
                pl_line_to(f, a, s->x[i], s->v[i], 0);
                pl_line_end(f);
            }
            pl_line_style ls = {.color = cls[c], .width = width, .dash = dashed ? PL_DASHED : PL_SOLID, .alpha = 0};
            pl_line_begin(f, &ls);
            if (isfinite(px)) pl_line_to(f, a, px, pv, 1);
            cur = c;
        }
        pl_line_to(f, a, s->x[i], s->v[i], 0);
        px = s->x[i], pv = s->v[i];
        /* events before the next sample */
        double tn = i + 1 < n ? s->tau[i + 1] : INFINITY;
        for (; ev && ev->ok && k < ev->t.nrows && ev->tau[k] < tn; ++k) {
            pl_line_to(f, a, ev->xb[k], ev->vb[k], 0);
            if (ev->xa[k] != ev->xb[k] || ev->va[k] != ev->vb[k]) pl_line_to(f, a, ev->xa[k], ev->va[k], 1);
            px = ev->xa[k], pv = ev->va[k];
        }
    }
    if (cur >= 0) pl_line_end(f);
}

/* Sample index with the largest tau <= t (binary search; first if none). */
static size_t sample_at(const series *s, double t)
{
    size_t lo = s->first, hi = s->ts.nrows - 1;
    if (s->tau[lo] > t) return lo;
    while (lo < hi) {
        size_t mid = lo + (hi - lo + 1) / 2;
        if (s->tau[mid] <= t) lo = mid;
        else hi = mid - 1;
    }
    return lo;
}

static int is_boundary_impact(const pl_csv *ev, double code)
{
    static const char *const kinds[] = {"drive_mesh_in", "drive_separation", "back_contact_in", "back_separation"};
    for (size_t k = 0; k < 4; ++k)
        if ((int)code == pl_csv_code(ev, "kind", kinds[k])) return 1;
    return 0;
}

/* "period" of DIR/summary.json (simulate), 0 if none or unreadable. */
static int summary_period(const char *dir)
{
    char p[4096], buf[2048];
    FILE *f = fopen(pl_path(p, sizeof p, dir, "summary.json"), "r");
    if (!f) return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    const char *q = strstr(buf, "\"period\":");
    return q ? atoi(q + 9) : 0;
}

int pl_plot_phase(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    series s, s2 = {.first = 0}; /* s2, ev2 empty without a comparison run */
    int rc = series_load(r->dir, r->periods, 0, r->physical, &s, err, errlen);
    if (rc) return rc;
    int have2 = 0;
    if (r->dir2) {
        /* A periodic comparison run: one pass of its orbit, since dashes of
         * repeated passes fall on each other's gaps and read as solid. */
        int p2 = summary_period(r->dir2);
        double per2 = r->periods;
        if (p2 > 0 && (per2 <= 0.0 || per2 > p2)) per2 = p2 + 0.01;
        if ((rc = series_load(r->dir2, per2, 0, r->physical, &s2, err, errlen)))
            return pl_csv_free(&s.ts), rc;
        have2 = 1;
    }
    eventlist ev, ev2 = {.ok = 0};
    events_load(r->dir, &ev, r->physical ? &s.u : NULL);
    if (have2) events_load(r->dir2, &ev2, r->physical ? &s2.u : NULL);
    err[0] = '\0';

    pl_axes a = pl_one_panel(f);
    double xlo = INFINITY, xhi = -INFINITY, vlo = INFINITY, vhi = -INFINITY;
    size_t n = s.ts.nrows - s.first;
    pl_range_include(&xlo, &xhi, s.x + s.first, n);
    pl_range_include(&vlo, &vhi, s.v + s.first, n);
    if (have2) {
        pl_range_include(&xlo, &xhi, s2.x + s2.first, s2.ts.nrows - s2.first);
        pl_range_include(&vlo, &vhi, s2.v + s2.first, s2.ts.nrows - s2.first);
    }
    /* show +-D when the motion comes near it */
    double span = xhi - xlo;
    if (s.D > xhi && s.D - xhi < 0.3 * span) xhi = s.D;
    if (-s.D < xlo && xlo + s.D < 0.3 * span) xlo = -s.D;
    pl_range_pad(&xlo, &xhi, 0.06);
    pl_range_pad(&vlo, &vhi, 0.08);
    a.xmin = xlo, a.xmax = xhi, a.ymin = vlo, a.ymax = vhi;
    a.xlabel = r->physical ? "dynamic transmission error x̄ = x D_c (µm)"
                           : "relative displacement x (dimensionless, units of D_c)";
    a.ylabel = r->physical ? "relative velocity dx̄/dt (m/s)" : "relative velocity v = dx/dτ (dimensionless)";
    a.title = r->title ? r->title
            : have2    ? "Phase portrait: with impact (solid) and without (dashed)"
                       : "Phase portrait (x, v)";
    pl_axes_draw(f, &a);
    pl_clip(f, &a);
    pl_line_style dl = {.color = C_BLACK, .width = 1.0, .dash = PL_DASHED, .alpha = 0};
    pl_vline(f, &a, s.D, &dl);
    pl_vline(f, &a, -s.D, &dl);
    /* the comparison run dashed over the solid one, so both stay visible */
    draw_trajectory(f, &a, &s, &ev, 0, have2 ? 2.6 : 1.8, NULL);
    if (have2) draw_trajectory(f, &a, &s2, &ev2, 1, 1.0, &C_DASHED);
    /* boundary impacts at the state before the impact; switching impacts
     * at the switch event that opens an impact interval (the sample after
     * it is inside one, the sample before it is not) */
    pl_marker_style sw = {.shape = PL_MK_TRI_UP, .size = 7.5, .color = C_BLACK, .open = 1, .alpha = 0};
    pl_marker_style bd = {.shape = PL_MK_CIRCLE, .size = 5.5, .color = C_BLACK, .open = 0, .alpha = 0};
    unsigned long nsw = 0, nbd = 0;
    if (ev.ok) {
        int s2d = pl_csv_code(&ev.t, "kind", "switch_single_to_double"),
            d2s = pl_csv_code(&ev.t, "kind", "switch_double_to_single");
        double t0 = s.tau[s.first];
        for (size_t i = 0; i < ev.t.nrows; ++i) {
            if (ev.tau[i] < t0) continue;
            int kc = (int)ev.kind[i];
            if (is_boundary_impact(&ev.t, ev.kind[i])) {
                pl_marker(f, &a, ev.xb[i], ev.vb[i], &bd);
                ++nbd;
            } else if (kc == s2d || kc == d2s) {
                size_t j = sample_at(&s, ev.tau[i]);
                if (j + 1 < s.ts.nrows && s.impact[j + 1] > 0.5 && s.impact[j] < 0.5) {
                    pl_marker(f, &a, ev.xa[i], ev.va[i], &sw);
                    ++nsw;
                }
            }
        }
    }
    /* the section points of the recorded window */
    pl_marker_style pm = {.shape = PL_MK_CIRCLE, .size = 6.0, .color = C_RED, .open = 0, .alpha = 0};
    size_t npc = 0;
    if (r->poincare && pl_file_exists(r->dir, "poincare.csv")) {
        static const char *const need[] = {"x", "v", NULL};
        pl_csv pc;
        char perr[256];
        if (!pl_read_table(r->dir, "poincare.csv", 0, &pc, need, perr, sizeof perr)) {
            if (r->physical) {
                pl_csv_scale(&pc, "x", s.u.um);
                pl_csv_scale(&pc, "v", s.u.m_s);
            }
            const double *px = pl_csv_col(&pc, "x"), *pv = pl_csv_col(&pc, "v");
            pl_marker_style ring = {.shape = PL_MK_CIRCLE, .size = 8.0, .color = C_BLACK, .open = 0, .alpha = 0};
            if (pc.nrows > 2000) pm.size = 3.0, ring.size = 4.2;
            for (size_t i = 0; i < pc.nrows; ++i) pl_marker(f, &a, px[i], pv[i], &ring);
            for (size_t i = 0; i < pc.nrows; ++i) pl_marker(f, &a, px[i], pv[i], &pm);
            npc = pc.nrows;
            pl_csv_free(&pc);
        }
    }
    pl_unclip(f);
    pl_text(f, pl_X(&a, s.D), a.y + a.h - 4.0, "x = D", 9.5, 0, 1.1, 1.0, 0.0);
    if (-s.D >= a.xmin) pl_text(f, pl_X(&a, -s.D), a.y + a.h - 4.0, "x = -D", 9.5, 0, -0.1, 1.0, 0.0);
    pl_legend_entry e[8];
    size_t ne = 0;
    e[ne++] = (pl_legend_entry){.label = "double-pair contact", .has_line = 1, .line = {.color = C_DOUBLE, .width = 2.5}};
    e[ne++] = (pl_legend_entry){.label = "single-pair contact", .has_line = 1, .line = {.color = C_SINGLE, .width = 2.5}};
    e[ne++] = (pl_legend_entry){.label = "disengaged", .has_line = 1, .line = {.color = C_FREE, .width = 2.5}};
    if (nbd) e[ne++] = (pl_legend_entry){.label = "boundary impact", .has_marker = 1, .marker = bd};
    if (nsw) e[ne++] = (pl_legend_entry){.label = "switching impact starts", .has_marker = 1, .marker = sw};
    if (have2)
        e[ne++] = (pl_legend_entry){.label = s2.impact_on ? "second run (dashed)" : "without impact (dashed)",
                                    .has_line = 1, .line = {.color = C_DASHED, .width = 1.0, .dash = PL_DASHED}};
    if (npc) e[ne++] = (pl_legend_entry){.label = "Poincaré points", .has_marker = 1, .marker = pm};
    const double *lx[2] = {s.x + s.first, have2 ? s2.x + s2.first : NULL},
                 *lv[2] = {s.v + s.first, have2 ? s2.v + s2.first : NULL};
    size_t ln[2] = {s.ts.nrows - s.first, have2 ? s2.ts.nrows - s2.first : 0};
    if (!r->no_legend) pl_legend(f, &a, e, ne, pl_legend_best_corner(f, &a, e, ne, lx, lv, ln, have2 ? 2 : 1));
    pl_csv_free(&s.ts);
    pl_csv_free(&ev.t);
    pl_csv_free(&s2.ts);
    pl_csv_free(&ev2.t);
    return 0;
}

/* ----- Poincaré section --------------------------------------------------------- */

int pl_plot_poincare(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    static const char *const need[] = {"x", "v", NULL};
    pl_csv t;
    int rc = pl_read_table(r->dir, "poincare.csv", 0, &t, need, err, errlen);
    if (rc) return rc;
    if (r->physical) {
        pl_units u;
        if ((rc = pl_units_load(r->dir, &u, err, errlen))) return pl_csv_free(&t), rc;
        pl_csv_scale(&t, "x", u.um);
        pl_csv_scale(&t, "v", u.m_s);
    }
    const double *x = pl_csv_col(&t, "x"), *v = pl_csv_col(&t, "v");
    series s;
    int have_ts = pl_file_exists(r->dir, "timeseries.csv") &&
                  series_load(r->dir, 0.0, 1, r->physical, &s, err, errlen) == 0;
    err[0] = '\0';
    pl_axes a = pl_one_panel(f);
    a.xmin = a.ymin = INFINITY, a.xmax = a.ymax = -INFINITY;
    pl_range_include(&a.xmin, &a.xmax, x, t.nrows);
    pl_range_include(&a.ymin, &a.ymax, v, t.nrows);
    if (have_ts) {
        pl_range_include(&a.xmin, &a.xmax, s.x + s.first, s.ts.nrows - s.first);
        pl_range_include(&a.ymin, &a.ymax, s.v + s.first, s.ts.nrows - s.first);
    }
    pl_range_pad(&a.xmin, &a.xmax, 0.06);
    pl_range_pad(&a.ymin, &a.ymax, 0.08);
    a.xlabel = r->physical ? "x̄ = x D_c at the section (µm)" : "x at the section (dimensionless)";
    a.ylabel = r->physical ? "dx̄/dt at the section (m/s)" : "v at the section (dimensionless)";
    char title[128];
    snprintf(title, sizeof title, "Poincaré section Γn: %zu points, one per mesh period", t.nrows);
    a.title = r->title ? r->title : title;
    pl_axes_draw(f, &a);
    pl_clip(f, &a);
    if (have_ts) {
        eventlist ev;
        events_load(r->dir, &ev, r->physical ? &s.u : NULL);
        const pl_rgb light = PL_RGB8(170, 170, 170);
        draw_trajectory(f, &a, &s, &ev, 0, 1.0, &light);
        pl_csv_free(&ev.t);
    }
    pl_marker_style m = {.shape = PL_MK_CIRCLE, .size = t.nrows > 2000 ? 2.5 : 5.0, .color = C_RED};
    for (size_t i = 0; i < t.nrows; ++i) pl_marker(f, &a, x[i], v[i], &m);
    pl_unclip(f);
    pl_legend_entry e[2] = {{.label = "section points", .has_marker = 1, .marker = m},
                            {.label = "trajectory, last periods", .has_line = 1,
                             .line = {.color = PL_RGB8(170, 170, 170), .width = 1.5}}};
    pl_legend(f, &a, e, have_ts ? 2 : 1, 0);
    pl_csv_free(&t);
    if (have_ts) pl_csv_free(&s.ts);
    return 0;
}

/* ----- mesh force ----------------------------------------------------------------- */

int pl_plot_force(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    series s;
    int rc = series_load(r->dir, r->periods, 1, r->physical, &s, err, errlen);
    if (rc) return rc;
    size_t n = s.ts.nrows - s.first;
    pl_axes a = pl_one_panel(f);
    a.ymin = a.ymax = 0.0; /* the range includes F = 0 */
    pl_range_include(&a.ymin, &a.ymax, s.F + s.first, n);
    pl_range_pad(&a.ymin, &a.ymax, 0.06);
    a.xmin = s.tau[s.first], a.xmax = s.tau[s.ts.nrows - 1];
    if (!(a.xmax > a.xmin)) a.xmax = a.xmin + 1.0;
    a.xlabel = r->physical ? "time t (ms)" : "time τ = ω_n t (dimensionless)";
    a.ylabel = r->physical ? "dynamic mesh force (N)" : "dynamic mesh force F (dimensionless)";
    char title[128];
    snprintf(title, sizeof title, "Mesh force over the last %.3g mesh periods",
             (a.xmax - a.xmin) / (2.0 * M_PI / s.omega));
    a.title = r->title ? r->title : title;
    pl_axes_draw(f, &a);
    pl_clip(f, &a);
    size_t nimp = 0;
    for (size_t i = s.first; i < s.ts.nrows; ++i) {
        if (s.impact[i] < 0.5) continue;
        size_t j = i;
        while (j + 1 < s.ts.nrows && s.impact[j + 1] > 0.5) ++j;
        double t1 = j + 1 < s.ts.nrows ? s.tau[j + 1] : s.tau[j];
        pl_vspan(f, &a, s.tau[i], t1, C_ORANGE, 0.35);
        ++nimp;
        i = j;
    }
    pl_line_style zl = {.color = PL_RGB8(90, 90, 90), .width = 0.8, .dash = PL_DOTTED};
    pl_hline(f, &a, 0.0, &zl);
    pl_line_style ls = {.color = C_DARK, .width = 1.5};
    pl_polyline(f, &a, s.tau + s.first, s.F + s.first, n, &ls);
    pl_unclip(f);
    pl_legend_entry e[2] = {{.label = "F(x, τ)", .has_line = 1, .line = ls},
                            {.label = "switching-impact interval", .has_patch = 1, .patch = C_ORANGE, .patch_alpha = 0.35}};
    pl_legend_auto(f, &a, e, nimp ? 2 : 1, s.tau + s.first, s.F + s.first, n);
    pl_csv_free(&s.ts);
    return 0;
}

/* ----- bifurcation ------------------------------------------------------------------ */

void pl_provenance_arg(const char *dir, const char *file, const char *flag, const char *dflt, char *name, size_t n)
{
    char p[4096], line[1024];
    snprintf(name, n, "%s", dflt);
    FILE *f = fopen(pl_path(p, sizeof p, dir, file), "r");
    if (!f) return;
    if (fgets(line, sizeof line, f)) {
        const char *q = strstr(line, flag);
        if (q) {
            q += strlen(flag);
            size_t l = strcspn(q, " :\n");
            if (l && l < n) {
                memcpy(name, q, l);
                name[l] = '\0';
            }
        }
    }
    fclose(f);
}

/* Axis label for a configuration key: "model.omega (dimensionless)". */
void pl_key_label(const char *key, char *buf, size_t n)
{
    if (!sd_schema_find(key)) {
        snprintf(buf, n, "%s", key);
        return;
    }
    /* the paper's symbols for the two keys its figures sweep */
    static const char *const sym[][2] = {{"model.omega", "frequency ratio ω"}, {"model.load", "mean load F"}};
    const char *unit = sd_schema_unit(key);
    for (size_t k = 0; k < sizeof sym / sizeof sym[0]; ++k)
        if (!strcmp(key, sym[k][0])) {
            snprintf(buf, n, "%s (%s, %s)", sym[k][1], key, unit);
            return;
        }
    snprintf(buf, n, "%s (%s)", key, unit);
}

/* The eta_T top axis of a model.load bifurcation diagram: eta_T is affine
 * in the load (scales.csv's eta_T columns in e). *have = 1 with the axis; 0
 * for a pair without one (not the paper's and no scales.output_torque,
 * MODEL.md 8) or a directory without config.ini (a user family's sweep).
 * Returns 0, or the error of a gear directory without scales.csv. */
static int eta_axis_init(const char *dir, pl_units *e, int *have, char *err, size_t errlen)
{
    *have = 0;
    if (!pl_file_exists(dir, "config.ini")) return 0;
    int rc = pl_units_load(dir, e, err, errlen);
    *have = !rc && isfinite(e->eta_per_load) && e->eta_per_load != 0.0;
    return rc;
}

static double eta_of(const pl_units *e, double load) { return e->eta0 + e->eta_per_load * load; }
static double load_of(const pl_units *e, double eta) { return (eta - e->eta0) / e->eta_per_load; }

/* Ticks and labels of eta_T along the top edge of a (whose x is the load),
 * the axis title above them. */
static void eta_axis_draw(pl_fig *f, const pl_axes *a, const pl_units *e)
{
    double e0 = eta_of(e, a->xmin), e1 = eta_of(e, a->xmax), lo = fmin(e0, e1), hi = fmax(e0, e1);
    double ticks[64], step;
    char lab[64];
    int n = pl_ticks(lo, hi, (int)fmax(3.0, a->w / 85.0), ticks, 64, &step);
    cairo_t *cr = pl_fig_cairo(f);
    cairo_save(cr);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_set_line_width(cr, 0.9);
    for (int i = 0; i < n; ++i) {
        double px = pl_X(a, load_of(e, ticks[i]));
        if (px < a->x - 0.5 || px > a->x + a->w + 0.5) continue;
        cairo_move_to(cr, px, a->y);
        cairo_line_to(cr, px, a->y - 5.0);
    }
    cairo_stroke(cr);
    cairo_restore(cr);
    for (int i = 0; i < n; ++i) {
        double px = pl_X(a, load_of(e, ticks[i]));
        if (px < a->x - 0.5 || px > a->x + a->w + 0.5) continue;
        pl_text(f, px, a->y - 7.0, pl_tick_label(ticks[i], step, lab, sizeof lab), 10.5, 0, 0.5, 1.0, 0.0);
    }
    pl_text(f, a->x + 0.5 * a->w, a->y - 24.0, "torque ratio η_T = T_p / T_g (dimensionless)", 12.0, 0, 0.5, 1.0,
            0.0);
}

/* [eta_T] as a dotted vertical line in a, labelled when label is set. */
static void eta_axis_mark(pl_fig *f, const pl_axes *a, const pl_units *e, int label)
{
    double load = load_of(e, e->eta_critical);
    if (!(load >= a->xmin && load <= a->xmax)) return;
    pl_line_style ls = {.color = PL_RGB8(60, 60, 60), .width = 1.3, .dash = PL_DOTTED};
    pl_clip(f, a);
    pl_vline(f, a, load, &ls);
    pl_unclip(f);
    if (label) {
        char lab[64];
        snprintf(lab, sizeof lab, "[η_T] = %.4g", e->eta_critical);
        pl_text(f, pl_X(a, load) + 3.0, a->y + 4.0, lab, 9.5, 0, 0.0, 0.0, 0.0);
    }
}

/* The bifurcation data in physical units: the swept values by
 * pl_key_physical, the section points x in um with the D_c of their own
 * value (sweep.csv's length_um: a swept operating.backlash or scales.length
 * changes D_c). */
static int bifurcation_physical(const char *dir, const char *param, pl_csv *b, pl_csv *s, char *xlabel, size_t n,
                                char *err, size_t errlen)
{
    pl_units u;
    int rc = pl_units_load(dir, &u, err, errlen);
    if (rc) return rc;
    const double *sv = pl_csv_col(s, "value"), *sl = pl_csv_col(s, "length_um");
    char p[4096];
    if (!sl)
        return pl_fail(NULL, err, errlen,
                       "%s: no column 'length_um' (written since spurdyn records D_c per row; re-run the sweep)",
                       pl_path(p, sizeof p, dir, "sweep.csv"));
    double *bv = pl_csv_col_rw(b, "value"), *bx = pl_csv_col_rw(b, "x");
    size_t j = 0;
    for (size_t i = 0; i < b->nrows; ++i) {
        /* the rows of both files come in the same order: look from the last match */
        size_t k = 0;
        while (k < s->nrows && sv[(j + k) % s->nrows] != bv[i]) ++k;
        if (k < s->nrows) j = (j + k) % s->nrows;
        bx[i] *= k < s->nrows ? sl[j] : NAN;
    }
    double kf = pl_key_physical(param, &u, xlabel, n);
    pl_csv_scale(b, "value", kf);
    pl_csv_scale(s, "value", kf);
    return 0;
}

int pl_plot_bifurcation(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    static const char *const need_b[] = {"value", "direction", "impact", "x", NULL};
    static const char *const need_s[] = {"value", "direction", "impact", "tle", NULL};
    static const char *const names[2][2] = {{"no impact, up", "no impact, down"}, {"impact, up", "impact, down"}};
    pl_csv b, s;
    int rc = pl_read_table(r->dir, "bifurcation.csv", 0, &b, need_b, err, errlen);
    if (rc) return rc;
    if ((rc = pl_read_table(r->dir, "sweep.csv", 0, &s, need_s, err, errlen))) goto done;
    const double *bv = pl_csv_col(&b, "value"), *bd = pl_csv_col(&b, "direction"), *bi = pl_csv_col(&b, "impact"),
                 *bx = pl_csv_col(&b, "x");
    const double *sv = pl_csv_col(&s, "value"), *sd = pl_csv_col(&s, "direction"), *si = pl_csv_col(&s, "impact"),
                 *st = pl_csv_col(&s, "tle");
    int b_on = pl_csv_code(&b, "impact", "on"), b_down = pl_csv_code(&b, "direction", "down");
    int s_on = pl_csv_code(&s, "impact", "on"), s_down = pl_csv_code(&s, "direction", "down");
    int have_tle = 0;
    for (size_t i = 0; i < s.nrows && !r->no_tle; ++i)
        if (isfinite(st[i])) have_tle = 1;
    int seen[2][2] = {{0, 0}, {0, 0}}; /* [impact on][down] */
    for (size_t i = 0; i < b.nrows; ++i) seen[(int)bi[i] == b_on][(int)bd[i] == b_down] = 1;
    char param[128], xlabel[256];
    pl_provenance_arg(r->dir, "sweep.csv", "--param ", "swept value", param, sizeof param);
    pl_key_label(param, xlabel, sizeof xlabel);
    if (r->physical && (rc = bifurcation_physical(r->dir, param, &b, &s, xlabel, sizeof xlabel, err, errlen)))
        goto done;

    double H = pl_fig_height(f);
    /* model.load: the torque ratio eta_T on a top axis (needs room above);
     * with physical units the axis is the torque itself */
    pl_units eta;
    int have_eta = 0;
    if (!r->physical && !strcmp(param, "model.load") && (rc = eta_axis_init(r->dir, &eta, &have_eta, err, errlen)))
        goto done;
    double top = have_eta ? 42.0 : 0.0;
    pl_axes a = pl_one_panel(f), t = a;
    a.y += top;
    a.h -= top;
    if (have_tle) {
        double total = H - 46.0 - top - 52.0 - 14.0;
        a.h = 0.66 * total;
        t.y = a.y + a.h + 14.0;
        t.h = total - a.h;
        a.no_xticklabels = 1;
    }
    pl_range(sv, s.nrows, 0.02, &a.xmin, &a.xmax);
    pl_range(bx, b.nrows, 0.05, &a.ymin, &a.ymax);
    t.xmin = a.xmin, t.xmax = a.xmax;
    a.xlabel = t.xlabel = xlabel;
    a.ylabel = r->physical ? "Poincaré x̄ = x D_c (µm)" : "Poincaré x (dimensionless)";
    a.title = have_eta ? NULL : r->title ? r->title : "Bifurcation diagram";
    pl_axes_draw(f, &a);
    if (have_eta) {
        eta_axis_draw(f, &a, &eta);
        pl_text(f, a.x, a.y - top - 8.0, r->title ? r->title : "Bifurcation diagram", 13.0, 1, 0.0, 1.0, 0.0);
    }
    pl_clip(f, &a);
    /* red impact, blue none; dots up, crosses down */
    pl_marker_style mk[2][2];
    for (int o = 0; o < 2; ++o)
        for (int d = 0; d < 2; ++d)
            mk[o][d] = (pl_marker_style){.shape = d ? PL_MK_CROSS : PL_MK_CIRCLE, .size = d ? 4.2 : 2.4,
                                         .color = o ? C_RED : C_BLUE};
    /* impact-free points first, so the impacting ones (the model's) stay on top */
    for (int pass = 0; pass < 2; ++pass)
        for (size_t i = 0; i < b.nrows; ++i)
            if (((int)bi[i] == b_on) == pass) pl_marker(f, &a, bv[i], bx[i], &mk[pass][(int)bd[i] == b_down]);
    pl_unclip(f);
    if (have_eta) eta_axis_mark(f, &a, &eta, 1);
    pl_legend_entry e[4];
    size_t ne = 0;
    for (int o = 1; o >= 0; --o)
        for (int d = 0; d < 2; ++d)
            if (seen[o][d])
                e[ne++] = (pl_legend_entry){.label = names[o][d], .has_marker = 1, .marker = mk[o][d]};
    for (size_t k = 0; k < ne; ++k) e[k].marker.size *= 1.8;
    pl_legend_auto(f, &a, e, ne, bv, bx, b.nrows);
    if (have_tle) {
        t.ymin = t.ymax = 0.0; /* the range includes TLE = 0 */
        pl_range_include(&t.ymin, &t.ymax, st, s.nrows);
        pl_range_pad(&t.ymin, &t.ymax, 0.08);
        t.ylabel = "TLE (per unit τ)";
        pl_axes_draw(f, &t);
        if (have_eta) eta_axis_mark(f, &t, &eta, 0);
        pl_clip(f, &t);
        pl_line_style zl = {.color = C_BLACK, .width = 0.8, .dash = PL_DASHED};
        pl_hline(f, &t, 0.0, &zl);
        for (int seg = 0; seg < 4; ++seg) {
            int on = seg < 2, down = seg & 1;
            pl_line_style ls = {.color = on ? C_RED : C_BLUE, .width = 1.1, .dash = down ? PL_DASHED : PL_SOLID};
            pl_line_begin(f, &ls);
            int first = 1;
            for (size_t i = 0; i < s.nrows; ++i) {
                if (((int)si[i] == s_on) != on || ((int)sd[i] == s_down) != down) continue;
                pl_line_to(f, &t, sv[i], st[i], first);
                first = 0;
            }
            pl_line_end(f);
            for (size_t i = 0; i < s.nrows; ++i)
                if (((int)si[i] == s_on) == on && ((int)sd[i] == s_down) == down)
                    pl_marker(f, &t, sv[i], st[i], &mk[on][down]);
        }
        pl_unclip(f);
    }
done:
    pl_csv_free(&b);
    pl_csv_free(&s);
    return rc;
}

/* ----- spectrum ------------------------------------------------------------------------ */

int pl_plot_spectrum(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    static const char *const need[] = {"order", "amp_x", "amp_F", NULL};
    pl_csv t;
    int rc = pl_read_table(r->dir, "spectrum.csv", 0, &t, need, err, errlen);
    if (rc) return rc;
    double hz = 1.0;
    if (r->physical) {
        pl_units u;
        if ((rc = pl_units_load(r->dir, &u, err, errlen))) return pl_csv_free(&t), rc;
        pl_csv_scale(&t, "amp_x", u.um);
        pl_csv_scale(&t, "amp_F", u.newton);
        hz = u.hz_per_order;
    }
    const double *o = pl_csv_col(&t, "order");
    const double *amp[2] = {pl_csv_col(&t, "amp_x"), pl_csv_col(&t, "amp_F")};
    double H = pl_fig_height(f);
    pl_axes a[2];
    a[0] = pl_one_panel(f);
    double total = H - 46.0 - 52.0 - 14.0;
    a[0].h = 0.5 * total;
    a[1] = a[0];
    a[1].y = a[0].y + a[0].h + 14.0;
    a[0].no_xticklabels = 1;
    /* orders shown: up to the last bin above 1e-6 of the largest (no mean) */
    double top = 0.0, omax = 4.0;
    for (int c = 0; c < 2; ++c)
        for (size_t i = 1; i < t.nrows; ++i) top = fmax(top, amp[c][i]);
    for (int c = 0; c < 2; ++c)
        for (size_t i = 1; i < t.nrows; ++i)
            if (amp[c][i] > 1e-4 * top && o[i] > omax) omax = o[i];
    omax = fmin(fmin(ceil(omax + 0.5), 20.0), o[t.nrows - 1]);
    if (!(omax > 0.0)) omax = 1.0;
    static const char *const dylab[2] = {"amplitude of x", "amplitude of F"};
    static const char *const pylab[2] = {"amplitude of x̄ (µm)", "amplitude of the force (N)"};
    const char *const *ylab = r->physical ? pylab : dylab;
    for (int c = 0; c < 2; ++c) {
        double m = 0.0;
        for (size_t i = 1; i < t.nrows; ++i)
            if (o[i] <= omax) m = fmax(m, amp[c][i]);
        if (!(m > 0.0)) m = 1.0;
        a[c].xmin = 0.0, a[c].xmax = omax * hz;
        a[c].ylog = 1;
        a[c].ymax = pow(10.0, ceil(log10(m) + 0.05));
        a[c].ymin = a[c].ymax * 1e-8;
        a[c].ylabel = ylab[c];
        a[c].xlabel = r->physical ? "frequency (Hz)" : "frequency order (multiples of the mesh frequency, dimensionless)";
        a[c].title = c == 0 ? (r->title ? r->title : "One-sided amplitude spectra (mean, order 0, not shown)") : NULL;
        pl_axes_draw(f, &a[c]);
        pl_clip(f, &a[c]);
        pl_line_style ls = {.color = c == 0 ? C_DARK : C_RED, .width = 1.2};
        pl_line_begin(f, &ls);
        for (size_t i = 1; i < t.nrows && o[i] <= omax; ++i)
            pl_line_to(f, &a[c], o[i] * hz, fmax(amp[c][i], a[c].ymin * 1e-3), i == 1);
        pl_line_end(f);
        pl_unclip(f);
    }
    pl_csv_free(&t);
    return 0;
}

/* ----- mesh-cycle functions ------------------------------------------------------------- */

/* A faulty tooth: the stiffness over a revolution of its gear against the
 * healthy mesh cycle repeated, and below a close-up of the cycles the
 * faulty pair is in contact (s in [0, eps), pair 0) with one cycle either
 * side. */
static int plot_revolution(pl_fig *f, const sd_plot_request *r, const pl_units *u, char *err, size_t errlen)
{
    static const char *const need[] = {"part", "s", "k_faulty_N_per_um", "k_healthy_N_per_um", NULL};
    pl_csv t;
    int rc = pl_read_table(r->dir, "revolution.csv", 0, &t, need, err, errlen);
    if (rc) return rc;
    int N = u->revolution_cycles;
    double kmean = u->revolution_k_mean, eps = u->contact_ratio;
    int closeup = pl_csv_code(&t, "part", "closeup");
    const double *part = pl_csv_col(&t, "part"), *ts = pl_csv_col(&t, "s"), *tf = pl_csv_col(&t, "k_faulty_N_per_um"),
                 *th = pl_csv_col(&t, "k_healthy_N_per_um");
    /* the revolution's rows first, then the close-up's (pair_output.h) */
    size_t n = 0;
    while (n < t.nrows && (int)part[n] != closeup) ++n;
    size_t nz = t.nrows - n;
    char p[4096];
    if (!n || !nz)
        return pl_fail(&t, err, errlen, "%s: needs the parts revolution and closeup",
                       pl_path(p, sizeof p, r->dir, "revolution.csv"));
    const double *s = ts, *kf = tf, *kh = th, *sz = ts + n, *kfz = tf + n, *khz = th + n;
    double H = pl_fig_height(f), total = H - 46.0 - 52.0 - 76.0;
    pl_axes a[2];
    a[0] = pl_one_panel(f);
    a[0].h = 0.5 * total;
    a[1] = a[0];
    a[1].y = a[0].y + a[0].h + 76.0;
    a[0].xmin = 0.0, a[0].xmax = N;
    a[1].xmin = -1.0, a[1].xmax = 3.0;
    double lo = INFINITY, hi = -INFINITY;
    pl_range_include(&lo, &hi, kf, n);
    pl_range_include(&lo, &hi, kh, n);
    pl_range_pad(&lo, &hi, 0.08);
    a[0].ymin = a[1].ymin = lo;
    a[0].ymax = a[1].ymax = hi;
    a[0].ymin -= 0.3 * (hi - lo); /* room for the legend below the curves */
    char title[200];
    snprintf(title, sizeof title, "Faulty tooth: a revolution = %d mesh cycles, k_mean = %.4g N/µm", N, kmean / 1e6);
    a[0].title = r->title ? r->title : title;
    a[1].title = "close-up: the faulty pair (pair 0) meshes for s in [0, eps) (shaded)";
    a[0].ylabel = a[1].ylabel = "mesh stiffness k (N/µm)";
    a[0].xlabel = a[1].xlabel = "mesh phase s (mesh cycles; s = 0: the faulty pair enters at A)";
    pl_line_style lf = {.color = C_RED, .width = 2.4}, lh = {.color = C_DARK, .width = 1.2, .dash = PL_DASHED};
    for (int j = 0; j < 2; ++j) {
        pl_axes_draw(f, &a[j]);
        pl_clip(f, &a[j]);
        if (j == 1) pl_vspan(f, &a[j], 0.0, eps, C_DOUBLE, 0.16);
        /* healthy last and dashed: it stays visible where the two agree */
        pl_polyline(f, &a[j], j ? sz : s, j ? kfz : kf, j ? nz : n, &lf);
        pl_polyline(f, &a[j], j ? sz : s, j ? khz : kh, j ? nz : n, &lh);
        pl_unclip(f);
    }
    pl_legend_entry e[2] = {{.label = "faulty", .has_line = 1, .line = lf},
                            {.label = "healthy", .has_line = 1, .line = lh}};
    pl_legend(f, &a[0], e, 2, 3);
    pl_csv_free(&t);
    return 0;
}

/* DIR/stiffness.csv with its columns (an error naming the command to re-run
 * when a gear directory predates it). */
int pl_read_mesh_cycle(const char *dir, pl_csv *t, char *err, size_t errlen)
{
    static const char *const need[] = {"s", "k_N_per_um", "k_loaded_N_per_um", "share1_loaded", "share2_loaded",
                                       "L1_drive", "L2_drive", "L1_back", "L2_back", "h_drive", "h_back", NULL};
    if (!pl_file_exists(dir, "stiffness.csv")) return missing_pair_file(dir, "stiffness.csv", err, errlen);
    return pl_read_table(dir, "stiffness.csv", 0, t, need, err, errlen);
}

int pl_plot_stiffness(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    pl_units u;
    int rc = pl_units_load(r->dir, &u, err, errlen);
    if (rc) return rc;
    if (u.revolution_cycles > 0) return plot_revolution(f, r, &u, err, errlen);
    pl_csv t;
    if ((rc = pl_read_mesh_cycle(r->dir, &t, err, errlen))) return rc;
    /* ste.model = loaded: the loaded (tip-relieved) secant stiffness the
     * model uses, drawn against the unmodified curve */
    int tca = isfinite(u.tca_load);
    size_t N = t.nrows;
    const double *s = pl_csv_col(&t, "s"), *kv = pl_csv_col(&t, "k_N_per_um"), *kl = pl_csv_col(&t, "k_loaded_N_per_um"),
                 *T1 = pl_csv_col(&t, "share1_loaded"), *T2 = pl_csv_col(&t, "share2_loaded"),
                 *L1 = pl_csv_col(&t, "L1_drive"), *L2 = pl_csv_col(&t, "L2_drive"), *hd = pl_csv_col(&t, "h_drive"),
                 *hk = pl_csv_col(&t, "h_back");
    double H = pl_fig_height(f), eps = u.contact_ratio;
    double total = H - 46.0 - 52.0 - 2 * 14.0;
    pl_axes a[3];
    a[0] = pl_one_panel(f);
    a[0].h = 0.4 * total;
    a[1] = a[0];
    a[1].y = a[0].y + a[0].h + 14.0;
    a[1].h = 0.3 * total;
    a[2] = a[1];
    a[2].y = a[1].y + a[1].h + 14.0;
    a[0].no_xticklabels = a[1].no_xticklabels = 1;
    for (int j = 0; j < 3; ++j) a[j].xmin = 0.0, a[j].xmax = 1.0;
    pl_range(kv, N, 0.08, &a[0].ymin, &a[0].ymax);
    if (tca) {
        double lo = a[0].ymin, hi = a[0].ymax;
        pl_range(kl, N, 0.08, &a[0].ymin, &a[0].ymax);
        a[0].ymin = fmin(a[0].ymin, lo);
        a[0].ymax = fmax(a[0].ymax, hi);
    }
    if (a[0].ymin > 0.0 && a[0].ymin < 0.25 * a[0].ymax) a[0].ymin = 0.0;
    a[1].ymin = 0.0, a[1].ymax = 1.1;
    a[2].ymin = INFINITY, a[2].ymax = -INFINITY;
    pl_range_include(&a[2].ymin, &a[2].ymax, hd, N);
    pl_range_include(&a[2].ymin, &a[2].ymax, hk, N);
    pl_range_pad(&a[2].ymin, &a[2].ymax, 0.12);
    char title[160];
    snprintf(title, sizeof title, "Mesh cycle: contact ratio %.4g, k_mean = %.4g N/µm", eps, u.k_mean / 1e6);
    a[0].title = r->title ? r->title : title;
    a[0].ylabel = "mesh stiffness k (N/µm)";
    a[1].ylabel = "load share L";
    a[2].ylabel = "friction factor h";
    a[2].xlabel = "mesh phase s (dimensionless; s = 0 at mesh-in point A)";
    for (int j = 0; j < 3; ++j) {
        pl_axes_draw(f, &a[j]);
        pl_clip(f, &a[j]);
        pl_vspan(f, &a[j], 0.0, eps - 1.0, C_DOUBLE, 0.16);
        pl_unclip(f);
    }
    /* the curves by panel; the loaded ones only with ste.model = loaded */
    const struct {
        int panel, loaded;
        const double *y;
        pl_line_style ls;
    } c[] = {{0, 0, kv, {.color = C_DARK, .width = 1.8}},
             {0, 1, kl, {.color = C_RED, .width = 1.8, .dash = PL_DASHED}},
             {1, 0, L1, {.color = C_SINGLE, .width = 1.8}},
             {1, 0, L2, {.color = C_GREEN, .width = 1.8, .dash = PL_DASHED}},
             {1, 1, T1, {.color = C_SINGLE, .width = 1.2, .dash = PL_DOTTED}},
             {1, 1, T2, {.color = C_GREEN, .width = 1.2, .dash = PL_DOTTED}},
             {2, 0, hd, {.color = C_RED, .width = 1.6}},
             {2, 0, hk, {.color = C_BLUE, .width = 1.6, .dash = PL_DASHED}}};
    for (int j = 0; j < 3; ++j) {
        pl_clip(f, &a[j]);
        for (size_t k = 0; k < sizeof c / sizeof c[0]; ++k)
            if (c[k].panel == j && (tca || !c[k].loaded)) pl_polyline(f, &a[j], s, c[k].y, N, &c[k].ls);
        pl_unclip(f);
    }
    char lml[96];
    if (tca) snprintf(lml, sizeof lml, "loaded, modified: k_L = W / (delta - e) at W = %.4g N", u.tca_load);
    pl_legend_entry e0[3] = {{.label = tca ? "unmodified k(s)" : "k(s)", .has_line = 1, .line = c[0].ls},
                             {.label = "double-pair zone", .has_patch = 1, .patch = C_DOUBLE, .patch_alpha = 0.3},
                             {.label = lml, .has_line = 1, .line = c[1].ls}};
    pl_legend(f, &a[0], e0, tca ? 3 : 2, 0);
    pl_legend_entry e1[3] = {{.label = "entering pair (pair 1)", .has_line = 1, .line = c[2].ls},
                             {.label = "leaving pair (pair 2)", .has_line = 1, .line = c[3].ls},
                             {.label = "loaded contact analysis (dotted)", .has_line = 1, .line = c[4].ls}};
    pl_legend(f, &a[1], e1, tca ? 3 : 2, 3);
    pl_legend_entry e2[2] = {{.label = "drive flank h_d", .has_line = 1, .line = c[6].ls},
                             {.label = "back flank h_k", .has_line = 1, .line = c[7].ls}};
    pl_legend(f, &a[2], e2, 2, 3);
    pl_csv_free(&t);
    return 0;
}
