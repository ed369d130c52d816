/* maps.c — the figures of the analyses beyond a single run or sweep
 * (spurdyn/plot.h): the two-parameter map as heat maps of the period class
 * and of the TLE with colour bars, the basins of attraction coloured by
 * attractor, the response curves, and the load sharing of the mesh cycle
 * (also drawn from the paper's fig4 table by paper_figs.c). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_internal.h"

/* ----- grids of values ----------------------------------------------------- */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The sorted distinct finite values of v (malloc'd; *nu of them) and the
 * nu + 1 cell edges between them (midpoints; the outer cells as wide as
 * their neighbours, a single value +-5 % or +-0.5). */
static int grid_axis(const double *v, size_t n, double **u, double **edges, size_t *nu)
{
    double *w = malloc((n ? n : 1) * sizeof *w);
    if (!w) return 1;
    size_t m = 0;
    for (size_t i = 0; i < n; ++i)
        if (isfinite(v[i])) w[m++] = v[i];
    qsort(w, m, sizeof *w, cmp_double);
    size_t k = 0;
    for (size_t i = 0; i < m; ++i)
        if (!k || w[i] != w[k - 1]) w[k++] = w[i];
    double *e = malloc((k + 1) * sizeof *e);
    if (!e || !k) {
        free(w);
        free(e);
        return 1;
    }
    if (k == 1) {
        double d = w[0] != 0.0 ? 0.05 * fabs(w[0]) : 0.5;
        e[0] = w[0] - d, e[1] = w[0] + d;
    } else {
        for (size_t i = 1; i < k; ++i) e[i] = 0.5 * (w[i - 1] + w[i]);
        e[0] = w[0] - (e[1] - w[0]);
        e[k] = w[k - 1] + (w[k - 1] - e[k - 1]);
    }
    *u = w;
    *edges = e;
    *nu = k;
    return 0;
}

/* Index of x in the sorted u (nearest), for a value that is one of them. */
static size_t grid_index(const double *u, size_t n, double x)
{
    size_t lo = 0, hi = n - 1;
    while (lo < hi) {
        size_t mid = lo + (hi - lo) / 2;
        if (u[mid] < x) lo = mid + 1;
        else hi = mid;
    }
    if (lo > 0 && fabs(u[lo - 1] - x) < fabs(u[lo] - x)) --lo;
    return lo;
}

/* The cells of a grid of points (x, y): each axis's distinct values and cell edges. */
typedef struct {
    double *ux, *ex, *uy, *ey;
    size_t nx, ny;
} grid;

static void grid_free(grid *g)
{
    free(g->ux);
    free(g->ex);
    free(g->uy);
    free(g->ey);
}

/* 0, or 1 (nothing to free) when an axis has no finite value. */
static int grid_make(grid *g, const double *x, const double *y, size_t n)
{
    memset(g, 0, sizeof *g);
    if (!grid_axis(x, n, &g->ux, &g->ex, &g->nx) && !grid_axis(y, n, &g->uy, &g->ey, &g->ny)) return 0;
    grid_free(g);
    return 1;
}

static void fill_rect(pl_fig *f, double x0, double y0, double x1, double y1, pl_rgb c)
{
    cairo_t *cr = pl_fig_cairo(f);
    double xa = fmin(x0, x1), ya = fmin(y0, y1);
    cairo_set_source_rgb(cr, c.r, c.g, c.b);
    /* a hair larger, so neighbouring cells leave no seams */
    cairo_rectangle(cr, xa - 0.3, ya - 0.3, fabs(x1 - x0) + 0.6, fabs(y1 - y0) + 0.6);
    cairo_fill(cr);
}

/* Axes a over the grid's cells, painted the grey of a cell not computed. */
static void grid_axes(pl_fig *f, pl_axes *a, const grid *g)
{
    a->xmin = g->ex[0], a->xmax = g->ex[g->nx];
    a->ymin = g->ey[0], a->ymax = g->ey[g->ny];
    pl_axes_draw(f, a);
    pl_clip(f, a);
    fill_rect(f, a->x, a->y, a->x + a->w, a->y + a->h, PL_RGB8(225, 225, 225));
}

/* The cell of the grid point (x, y) in colour c; none for a non-finite point. */
static void grid_cell(pl_fig *f, const pl_axes *a, const grid *g, double x, double y, pl_rgb c)
{
    if (!isfinite(x) || !isfinite(y)) return;
    size_t ix = grid_index(g->ux, g->nx, x), iy = grid_index(g->uy, g->ny, y);
    fill_rect(f, pl_X(a, g->ex[ix]), pl_Y(a, g->ey[iy]), pl_X(a, g->ex[ix + 1]), pl_Y(a, g->ey[iy + 1]), c);
}

static void frame_rect(pl_fig *f, double x, double y, double w, double h)
{
    cairo_t *cr = pl_fig_cairo(f);
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_set_line_width(cr, 0.8);
    cairo_rectangle(cr, x, y, w, h);
    cairo_stroke(cr);
}

/* ----- map ------------------------------------------------------------------- */

/* Period classes: 1, 2, 3, 4, 5-8, 9-64, none/chaos (index 6). */
static const pl_rgb period_colours[7] = {
    {.r = 0 / 255.0, .g = 114 / 255.0, .b = 178 / 255.0},   /* 1: blue */
    {.r = 0 / 255.0, .g = 158 / 255.0, .b = 115 / 255.0},   /* 2: bluish green */
    {.r = 240 / 255.0, .g = 228 / 255.0, .b = 66 / 255.0},  /* 3: yellow */
    {.r = 230 / 255.0, .g = 159 / 255.0, .b = 0 / 255.0},   /* 4: orange */
    {.r = 213 / 255.0, .g = 94 / 255.0, .b = 0 / 255.0},    /* 5-8: vermillion */
    {.r = 204 / 255.0, .g = 121 / 255.0, .b = 167 / 255.0}, /* 9-64: reddish purple */
    {.r = 45 / 255.0, .g = 45 / 255.0, .b = 45 / 255.0},    /* 0: none / chaos */
};
static const char *const period_labels[7] = {"1", "2", "3", "4", "5–8", "9–64", "none / chaos"};

static int period_class(double p)
{
    if (!(p >= 1.0)) return 6;
    if (p <= 4.0) return (int)p - 1;
    return p <= 8.0 ? 4 : p <= 64.0 ? 5 : 6;
}

/* Diverging colour for the TLE: blue (lo) - white (0) - red (hi). */
static pl_rgb tle_colour(double v, double lo, double hi)
{
    pl_rgb w = {.r = 1.0, .g = 1.0, .b = 1.0}, b = {.r = 0.13, .g = 0.30, .b = 0.75}, r = {.r = 0.80, .g = 0.10, .b = 0.12};
    pl_rgb e = v < 0.0 ? b : r;
    double t = v < 0.0 ? (lo < 0.0 ? fmin(1.0, v / lo) : 1.0) : (hi > 0.0 ? fmin(1.0, v / hi) : 1.0);
    if (!(t >= 0.0)) t = 0.0;
    return (pl_rgb){.r = w.r + t * (e.r - w.r), .g = w.g + t * (e.g - w.g), .b = w.b + t * (e.b - w.b)};
}

int pl_plot_map(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    return pl_plot_map_axes(f, r, 0, NULL, err, errlen);
}

int pl_plot_map_tle(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    return pl_plot_map_axes(f, r, 1, NULL, err, errlen);
}

int pl_plot_map_axes(pl_fig *f, const sd_plot_request *r, int tle, pl_axes *out, char *err, size_t errlen)
{
    static const char *const need[] = {"x_value", "y_value", "period", "tle", NULL};
    pl_csv t;
    int rc = pl_read_table(r->dir, "map.csv", 0, &t, need, err, errlen);
    if (rc) return rc;
    char xkey[128], ykey[128], xlabel[256], ylabel[256], title[256];
    pl_provenance_arg(r->dir, "map.csv", "--x ", "x", xkey, sizeof xkey);
    pl_provenance_arg(r->dir, "map.csv", "--y ", "y", ykey, sizeof ykey);
    pl_key_label(xkey, xlabel, sizeof xlabel);
    pl_key_label(ykey, ylabel, sizeof ylabel);
    if (r->physical) {
        /* the axes with the scales of the base configuration */
        pl_units u;
        if ((rc = pl_units_load(r->dir, &u, err, errlen))) return pl_csv_free(&t), rc;
        pl_csv_scale(&t, "x_value", pl_key_physical(xkey, &u, xlabel, sizeof xlabel));
        pl_csv_scale(&t, "y_value", pl_key_physical(ykey, &u, ylabel, sizeof ylabel));
    }
    const double *xv = pl_csv_col(&t, "x_value"), *yv = pl_csv_col(&t, "y_value"), *pv = pl_csv_col(&t, "period"),
                 *tv = pl_csv_col(&t, "tle");
    double tlo = 0.0, thi = 0.0;
    size_t ntle = 0;
    for (size_t i = 0; i < t.nrows; ++i)
        if (isfinite(tv[i])) ++ntle;
    if (tle && !ntle)
        return pl_fail(&t, err, errlen, "%s/map.csv: the tle column is empty (run 'spurdyn map --tle')", r->dir);
    pl_range_include(&tlo, &thi, tv, t.nrows);
    grid g;
    if (grid_make(&g, xv, yv, t.nrows)) return pl_fail(&t, err, errlen, "%s/map.csv: no grid values", r->dir);
    snprintf(title, sizeof title, "%s over %zu x %zu points%s",
             tle ? "Top Lyapunov exponent" : "Period of the steady state", g.nx, g.ny,
             t.incomplete ? " (incomplete)" : "");
    pl_axes a = pl_one_panel(f);
    a.w -= 120.0;
    a.xlabel = xlabel;
    a.ylabel = ylabel;
    a.title = r->title ? r->title : title;
    /* cells not computed (an incomplete map) stay grey */
    grid_axes(f, &a, &g);
    for (size_t i = 0; i < t.nrows; ++i)
        grid_cell(f, &a, &g, xv[i], yv[i],
                  tle ? (isfinite(tv[i]) ? tle_colour(tv[i], tlo, thi) : PL_RGB8(225, 225, 225))
                      : period_colours[period_class(pv[i])]);
    pl_unclip(f);
    frame_rect(f, a.x, a.y, a.w, a.h);
    /* colour bar */
    double bx = a.x + a.w + 18.0, bw = 18.0;
    if (!tle) {
        int counts[7] = {0};
        for (size_t i = 0; i < t.nrows; ++i) ++counts[period_class(pv[i])];
        double bh = fmin(a.h, 7 * 26.0), by = a.y + 0.5 * (a.h - bh), ch = bh / 7.0;
        pl_text(f, bx, by - 8.0, "period (bold: present)", 10.0, 0, 0.0, 1.0, 0.0);
        for (int k = 0; k < 7; ++k) {
            double y0 = by + ch * k;
            fill_rect(f, bx, y0, bx + bw, y0 + ch, period_colours[k]);
            pl_text(f, bx + bw + 5.0, y0 + 0.5 * ch, period_labels[k], 10.0, counts[k] > 0, 0.0, 0.5, 0.0);
        }
        frame_rect(f, bx, by, bw, bh);
    } else {
        double by = a.y, bh = a.h;
        const int steps = 120;
        for (int k = 0; k < steps; ++k) {
            double v1 = thi - (thi - tlo) * k / steps, v0 = thi - (thi - tlo) * (k + 1) / steps;
            fill_rect(f, bx, by + bh * k / steps, bx + bw, by + bh * (k + 1) / steps,
                      tle_colour(0.5 * (v0 + v1), tlo, thi));
        }
        frame_rect(f, bx, by, bw, bh);
        double ticks[32], step;
        char lab[64];
        int n = pl_ticks(tlo, thi, 6, ticks, 32, &step);
        cairo_t *cr = pl_fig_cairo(f);
        for (int k = 0; k < n; ++k) {
            double py = by + bh * (thi - ticks[k]) / (thi - tlo);
            cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
            cairo_set_line_width(cr, ticks[k] == 0.0 ? 1.4 : 0.8);
            cairo_move_to(cr, bx + bw, py);
            cairo_line_to(cr, bx + bw + 4.0, py);
            cairo_stroke(cr);
            pl_text(f, bx + bw + 6.0, py, pl_tick_label(ticks[k], step, lab, sizeof lab), 10.0, 0, 0.0, 0.5, 0.0);
        }
        pl_text(f, bx + bw + 58.0, by + 0.5 * bh, "TLE (per unit τ; > 0: chaos)", 11.0, 0, 0.5, 1.0, 90.0);
    }
    if (out) {
        *out = a;
        out->xlabel = out->ylabel = out->title = NULL;
    }
    grid_free(&g);
    pl_csv_free(&t);
    return 0;
}

/* ----- basins -------------------------------------------------------------------- */

static const pl_rgb basin_colours[10] = {
    {.r = 0 / 255.0, .g = 114 / 255.0, .b = 178 / 255.0},   {.r = 230 / 255.0, .g = 159 / 255.0, .b = 0 / 255.0},
    {.r = 0 / 255.0, .g = 158 / 255.0, .b = 115 / 255.0},   {.r = 204 / 255.0, .g = 121 / 255.0, .b = 167 / 255.0},
    {.r = 86 / 255.0, .g = 180 / 255.0, .b = 233 / 255.0},  {.r = 213 / 255.0, .g = 94 / 255.0, .b = 0 / 255.0},
    {.r = 240 / 255.0, .g = 228 / 255.0, .b = 66 / 255.0},  {.r = 120 / 255.0, .g = 120 / 255.0, .b = 120 / 255.0},
    {.r = 150 / 255.0, .g = 80 / 255.0, .b = 40 / 255.0},   {.r = 110 / 255.0, .g = 60 / 255.0, .b = 170 / 255.0},
};

/* An attractor's section point: a dot of its colour, ringed white on black. */
static void attractor_mark(pl_fig *f, double px, double py, pl_rgb c)
{
    pl_marker_style ring = {.shape = PL_MK_CIRCLE, .size = 11.0, .color = PL_RGB8(0, 0, 0)};
    pl_marker_style halo = {.shape = PL_MK_CIRCLE, .size = 8.6, .color = PL_RGB8(255, 255, 255)};
    pl_marker_style dot = {.shape = PL_MK_CIRCLE, .size = 5.6, .color = c};
    pl_marker_at(f, px, py, &ring);
    pl_marker_at(f, px, py, &halo);
    pl_marker_at(f, px, py, &dot);
}

int pl_plot_basins(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    static const char *const need_c[] = {"x0", "v0", "attractor", "period", NULL};
    static const char *const need_a[] = {"attractor", "period", "x", "v", NULL};
    pl_csv c, at;
    int rc = pl_read_table(r->dir, "basins.csv", 0, &c, need_c, err, errlen);
    if (rc) return rc;
    if ((rc = pl_read_table(r->dir, "attractors.csv", 0, &at, need_a, err, errlen)))
        return pl_csv_free(&c), rc;
    if (r->physical) {
        pl_units u;
        if ((rc = pl_units_load(r->dir, &u, err, errlen))) return pl_csv_free(&c), pl_csv_free(&at), rc;
        pl_csv_scale(&c, "x0", u.um);
        pl_csv_scale(&c, "v0", u.m_s);
        pl_csv_scale(&at, "x", u.um);
        pl_csv_scale(&at, "v", u.m_s);
    }
    const double *x0 = pl_csv_col(&c, "x0"), *v0 = pl_csv_col(&c, "v0"), *ca = pl_csv_col(&c, "attractor");
    const double *aa = pl_csv_col(&at, "attractor"), *ap = pl_csv_col(&at, "period"), *ax = pl_csv_col(&at, "x"),
                 *av = pl_csv_col(&at, "v");
    grid g;
    if (grid_make(&g, x0, v0, c.nrows)) {
        pl_csv_free(&at);
        return pl_fail(&c, err, errlen, "%s/basins.csv: no grid values", r->dir);
    }
    /* attractors: number, period, basin size */
    enum { MAXA = 64 };
    int period[MAXA]; /* -1: in no basin's attractor list */
    size_t cells[MAXA] = {0};
    int na = 0;
    for (int k = 0; k < MAXA; ++k) period[k] = -1;
    for (size_t i = 0; i < at.nrows; ++i) {
        int k = (int)aa[i];
        if (k >= 1 && k <= MAXA) {
            period[k - 1] = (int)ap[i];
            if (k > na) na = k;
        }
    }
    for (size_t i = 0; i < c.nrows; ++i) {
        int k = (int)ca[i];
        if (k >= 1 && k <= MAXA) {
            ++cells[k - 1];
            if (k > na) na = k;
        }
    }
    pl_axes a = pl_one_panel(f);
    a.w -= 170.0;
    a.xlabel = r->physical ? "initial x̄0 = x0 D_c (µm)" : "initial displacement x0 (dimensionless, units of D_c)";
    a.ylabel = r->physical ? "initial velocity dx̄/dt (m/s)" : "initial velocity v0 (dimensionless)";
    char title[160];
    snprintf(title, sizeof title, "Basins of attraction: %d attractor%s over %zu x %zu initial states%s", na,
             na == 1 ? "" : "s", g.nx, g.ny, c.incomplete ? " (incomplete)" : "");
    a.title = r->title ? r->title : title;
    grid_axes(f, &a, &g);
    for (size_t i = 0; i < c.nrows; ++i)
        grid_cell(f, &a, &g, x0[i], v0[i],
                  ca[i] >= 1 ? basin_colours[((int)ca[i] - 1) % 10] : PL_RGB8(255, 255, 255));
    for (size_t i = 0; i < at.nrows; ++i)
        if ((int)aa[i] >= 1 && isfinite(ax[i]) && isfinite(av[i]))
            attractor_mark(f, pl_X(&a, ax[i]), pl_Y(&a, av[i]), basin_colours[((int)aa[i] - 1) % 10]);
    pl_unclip(f);
    frame_rect(f, a.x, a.y, a.w, a.h);
    /* legend to the right */
    double lx = a.x + a.w + 16.0, ly = a.y + 4.0;
    pl_text(f, lx, ly, "attractor", 11.0, 1, 0.0, 0.0, 0.0);
    ly += 20.0;
    for (int k = 0; k < na && k < 20; ++k) {
        fill_rect(f, lx, ly, lx + 16.0, ly + 12.0, basin_colours[k % 10]);
        frame_rect(f, lx, ly, 16.0, 12.0);
        char lab[96];
        double share = c.nrows ? 100.0 * (double)cells[k] / (double)c.nrows : 0.0;
        int dec = share < 9.95 ? 1 : 0;
        if (period[k] > 0) snprintf(lab, sizeof lab, "%d: period %d, %.*f %%", k + 1, period[k], dec, share);
        else snprintf(lab, sizeof lab, "%d: non-periodic, %.*f %%", k + 1, dec, share);
        pl_text(f, lx + 21.0, ly + 6.0, lab, 10.0, 0, 0.0, 0.5, 0.0);
        ly += 18.0;
    }
    if (na > 20) {
        char lab[64];
        snprintf(lab, sizeof lab, "... %d more", na - 20);
        pl_text(f, lx, ly + 6.0, lab, 10.0, 0, 0.0, 0.5, 0.0);
        ly += 18.0;
    }
    ly += 8.0;
    attractor_mark(f, lx + 8.0, ly + 6.0, basin_colours[0]);
    pl_text(f, lx + 21.0, ly + 6.0, "section points of an", 10.0, 0, 0.0, 0.5, 0.0);
    pl_text(f, lx + 21.0, ly + 20.0, "attractor (its colour)", 10.0, 0, 0.0, 0.5, 0.0);
    grid_free(&g);
    pl_csv_free(&c);
    pl_csv_free(&at);
    return 0;
}

/* ----- response -------------------------------------------------------------------- */

int pl_plot_response(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    static const char *const need[] = {"value", "direction", "impact", "x_rms", "dte_rms", "F_peak", "dynamic_factor",
                                       NULL};
    pl_csv t;
    int rc = pl_read_table(r->dir, "response.csv", 0, &t, need, err, errlen);
    if (rc) return rc;
    const double *val = pl_csv_col(&t, "value"), *dir = pl_csv_col(&t, "direction"), *imp = pl_csv_col(&t, "impact");
    int on = pl_csv_code(&t, "impact", "on"), down = pl_csv_code(&t, "direction", "down");
    static const char *const dcols[4] = {"x_rms", "dte_rms", "F_peak", "dynamic_factor"};
    static const char *const dlab[4] = {"x_rms (dimensionless)", "DTE rms (units of D_c)", "F_peak (dimensionless)",
                                        "dyn. factor (dimensionless)"};
    /* physical: the same measures in um and N over the pinion speed, the
     * x axis of every response whatever its key (omega, or a speed) */
    static const char *const pcols[4] = {"dte_rms_um", "F_rms_N", "F_peak_N", "dynamic_factor"};
    static const char *const plab[4] = {"DTE rms (um)", "F_rms (N)", "F_peak (N)", "dyn. factor (dimensionless)"};
    const char *const *cols = r->physical ? pcols : dcols, *const *ylab = r->physical ? plab : dlab;
    if (r->physical) {
        for (int p = 0; p < 4; ++p)
            if (!pl_csv_col(&t, pcols[p]))
                return pl_fail(&t, err, errlen,
                               "%s/response.csv: no column %s (--units physical needs a response.csv of this version)",
                               r->dir, pcols[p]);
    }
    char param[128], xlabel[256];
    pl_provenance_arg(r->dir, "response.csv", "--param ", "value", param, sizeof param);
    pl_key_label(param, xlabel, sizeof xlabel);
    if (r->physical && (!strcmp(param, "model.omega") || !strcmp(param, "operating.speed"))) {
        /* a frequency response: over the pinion speed whatever the key */
        if (!(val = pl_csv_col(&t, "speed_rpm")))
            return pl_fail(&t, err, errlen, "%s/response.csv: no column speed_rpm", r->dir);
        snprintf(xlabel, sizeof xlabel, "pinion speed (rpm)");
    } else if (r->physical) {
        pl_units u;
        if ((rc = pl_units_load(r->dir, &u, err, errlen))) return pl_csv_free(&t), rc;
        pl_csv_scale(&t, "value", pl_key_physical(param, &u, xlabel, sizeof xlabel));
    }
    /* room for the title and, beneath it, the legend row above the first panel */
    double H = pl_fig_height(f), gap = 10.0, top = 24.0, total = H - 46.0 - top - 52.0 - 3 * gap;
    double vlo, vhi;
    pl_range(val, t.nrows, 0.02, &vlo, &vhi);
    int seen[2][2] = {{0, 0}, {0, 0}};
    for (size_t i = 0; i < t.nrows; ++i) seen[(int)imp[i] == on][(int)dir[i] == down] = 1;
    pl_marker_style mk[2][2];
    pl_line_style ls[2][2];
    for (int o = 0; o < 2; ++o)
        for (int d = 0; d < 2; ++d) {
            pl_rgb c = o ? C_RED : C_BLUE;
            mk[o][d] = (pl_marker_style){.shape = d ? PL_MK_CROSS : PL_MK_CIRCLE, .size = d ? 4.5 : 3.2, .color = c};
            ls[o][d] = (pl_line_style){.color = c, .width = 1.3, .dash = d ? PL_DASHED : PL_SOLID};
        }
    for (int p = 0; p < 4; ++p) {
        const double *y = pl_csv_col(&t, cols[p]);
        pl_axes a = pl_one_panel(f);
        a.h = total / 4.0;
        a.y += top + p * (a.h + gap);
        a.no_xticklabels = p < 3;
        a.xmin = vlo, a.xmax = vhi;
        a.ymin = INFINITY, a.ymax = -INFINITY;
        pl_range_include(&a.ymin, &a.ymax, y, t.nrows);
        if (a.ymin > 0.0 && a.ymin < 0.3 * a.ymax) a.ymin = 0.0;
        pl_range_pad(&a.ymin, &a.ymax, 0.08);
        a.xlabel = xlabel;
        a.ylabel = ylab[p];
        pl_axes_draw(f, &a);
        if (p == 0)
            pl_text(f, a.x, a.y - top - 8.0, r->title ? r->title : "Response curves: amplitude measures of the steady state",
                    13.0, 1, 0.0, 1.0, 0.0);
        pl_clip(f, &a);
        for (int o = 0; o < 2; ++o)
            for (int d = 0; d < 2; ++d) {
                if (!seen[o][d]) continue;
                pl_line_begin(f, &ls[o][d]);
                int first = 1;
                for (size_t i = 0; i < t.nrows; ++i) {
                    if (((int)imp[i] == on) != o || ((int)dir[i] == down) != d) continue;
                    pl_line_to(f, &a, val[i], y[i], first); /* a missing value breaks the line */
                    first = !isfinite(y[i]);
                }
                pl_line_end(f);
                for (size_t i = 0; i < t.nrows; ++i)
                    if (((int)imp[i] == on) == o && ((int)dir[i] == down) == d) pl_marker(f, &a, val[i], y[i], &mk[o][d]);
            }
        pl_unclip(f);
        if (p == 0) {
            pl_legend_entry e[4];
            size_t ne = 0;
            static const char *const names[2][2] = {{"no impact, up", "no impact, down"}, {"impact, up", "impact, down"}};
            for (int o = 1; o >= 0; --o)
                for (int d = 0; d < 2; ++d)
                    if (seen[o][d])
                        e[ne++] = (pl_legend_entry){.label = names[o][d], .has_line = 1, .line = ls[o][d],
                                                    .has_marker = 1, .marker = mk[o][d]};
            pl_legend(f, &a, e, ne, 4);
        }
    }
    pl_csv_free(&t);
    return 0;
}

/* ----- mesh cycle: load sharing (Fig. 4) and stiffness (Fig. 6) ----------------------- */

/* Shades the double-pair zones: where the leaving pair carries load. */
static void shade_double(pl_fig *f, const pl_axes *a, const double *s, const double *L2, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        if (!(L2[i] > 0.0)) continue;
        size_t j = i;
        while (j + 1 < n && L2[j + 1] > 0.0) ++j;
        pl_vspan(f, a, s[i], s[j], C_DOUBLE, 0.16);
        i = j;
    }
}

void pl_draw_load_sharing(pl_fig *f, const double *s, const double *L1d, const double *L2d, const double *L1b,
                          const double *L2b, size_t n, const char *title)
{
    pl_axes a = pl_one_panel(f);
    a.xmin = 0.0, a.xmax = 1.0, a.ymin = 0.0, a.ymax = 1.12;
    a.xlabel = "mesh phase s (dimensionless; s = 0 at mesh-in point A)";
    a.ylabel = "load share L (dimensionless)";
    a.title = title ? title : "Load sharing of the two tooth pairs over one mesh cycle";
    pl_axes_draw(f, &a);
    pl_clip(f, &a);
    shade_double(f, &a, s, L2d, n);
    /* out of contact is no line (0 in the paper's table: shown as a gap) */
    double *y = malloc(4 * n * sizeof *y);
    const double *src[4] = {L1d, L2d, L1b, L2b};
    pl_line_style st[4] = {{.color = C_SINGLE, .width = 2.2}, {.color = C_GREEN, .width = 2.2},
                           {.color = C_DARK, .width = 1.4, .dash = PL_DASHED},
                           {.color = PL_RGB8(230, 120, 0), .width = 1.4, .dash = PL_DASHED}};
    int have[4] = {1, 1, L1b != NULL, L2b != NULL};
    for (int k = 0; k < 4 && y; ++k) {
        if (!have[k]) continue;
        double *yk = y + k * n;
        for (size_t i = 0; i < n; ++i) yk[i] = src[k][i] > 0.0 ? src[k][i] : NAN;
        pl_polyline(f, &a, s, yk, n, &st[k]);
    }
    free(y);
    pl_unclip(f);
    pl_legend_entry e[5] = {{.label = "L1 entering pair, drive flank", .has_line = 1, .line = st[0]},
                            {.label = "L2 leaving pair, drive flank", .has_line = 1, .line = st[1]},
                            {.label = "L1 entering pair, back flank", .has_line = 1, .line = st[2]},
                            {.label = "L2 leaving pair, back flank", .has_line = 1, .line = st[3]},
                            {.label = "double-pair zone", .has_patch = 1, .patch = C_DOUBLE, .patch_alpha = 0.3}};
    if (!(L1b && L2b)) e[2] = e[4]; /* no back flank: the zone's entry third */
    pl_legend(f, &a, e, L1b && L2b ? 5 : 3, 2);
}

void pl_draw_stiffness_cycle(pl_fig *f, const double *s, const double *k, size_t n, double eps, const char *title)
{
    pl_axes a = pl_one_panel(f);
    a.xmin = 0.0, a.xmax = 1.0;
    pl_range(k, n, 0.08, &a.ymin, &a.ymax);
    if (a.ymin > 0.0 && a.ymin < 0.25 * a.ymax) a.ymin = 0.0;
    a.xlabel = "mesh phase s (dimensionless; s = 0 at mesh-in point A)";
    a.ylabel = "mesh stiffness k (N/µm)";
    a.title = title ? title : "Mesh stiffness over one mesh cycle";
    pl_axes_draw(f, &a);
    pl_clip(f, &a);
    if (eps > 1.0) pl_vspan(f, &a, 0.0, eps - 1.0, C_DOUBLE, 0.16);
    pl_line_style lk = {.color = C_DARK, .width = 2.0};
    pl_polyline(f, &a, s, k, n, &lk);
    pl_unclip(f);
    pl_legend_entry e[2] = {{.label = "k(s)", .has_line = 1, .line = lk},
                            {.label = "double-pair zone", .has_patch = 1, .patch = C_DOUBLE, .patch_alpha = 0.3}};
    pl_legend(f, &a, e, eps > 1.0 ? 2 : 1, 0);
}

int pl_plot_loadsharing(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    pl_units u;
    int rc = pl_units_load(r->dir, &u, err, errlen);
    if (rc) return rc;
    pl_csv t;
    if ((rc = pl_read_mesh_cycle(r->dir, &t, err, errlen))) return rc;
    /* out of contact (empty in stiffness.csv) the pair carries nothing */
    static const char *const cols[4] = {"L1_drive", "L2_drive", "L1_back", "L2_back"};
    double *L[4];
    for (int k = 0; k < 4; ++k) {
        L[k] = pl_csv_col_rw(&t, cols[k]);
        for (size_t i = 0; i < t.nrows; ++i)
            if (!isfinite(L[k][i])) L[k][i] = 0.0;
    }
    char title[160];
    snprintf(title, sizeof title, "Load sharing over one mesh cycle (contact ratio %.4g)", u.contact_ratio);
    pl_draw_load_sharing(f, pl_csv_col(&t, "s"), L[0], L[1], L[2], L[3], t.nrows, r->title ? r->title : title);
    pl_csv_free(&t);
    return 0;
}
