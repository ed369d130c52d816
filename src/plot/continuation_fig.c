/* continuation_fig.c — the `continuation` figure: the branches of
 * branch.csv (section x against the continued key; stable solid, unstable
 * dashed, one colour per period) with every bifurcation of
 * bifurcations.csv marked and labelled (event changes only marked), over the Poincaré points of a
 * brute-force sweep (bifurcation.csv of DIR itself, or of the sweep
 * directory given as dir2) in grey. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_internal.h"

static pl_rgb period_colour(int period)
{
    static const unsigned char c[][4] = {{1, 0, 0, 0},       {2, 31, 90, 200}, {4, 20, 140, 60},
                                         {8, 214, 39, 40},   {16, 150, 60, 170}, {3, 255, 140, 0}};
    for (size_t i = 0; i < sizeof c / sizeof c[0]; ++i)
        if (c[i][0] == period) return PL_RGB8(c[i][1], c[i][2], c[i][3]);
    return PL_RGB8(140, 90, 40);
}

static const char *short_label(const char *type)
{
    if (!strcmp(type, "fold")) return "F";
    if (!strcmp(type, "period-doubling")) return "PD";
    if (!strcmp(type, "neimark-sacker")) return "NS";
    if (!strcmp(type, "grazing")) return "G";
    return "E";
}

int pl_plot_continuation(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    static const char *const need[] = {"branch", "value", "period", "x", "stable", NULL};
    static const char *const need_b[] = {"type", "value", "period", "x", NULL};
    pl_csv br, bi, sw;
    int rc = pl_read_table(r->dir, "branch.csv", 0, &br, need, err, errlen);
    if (rc) return rc;
    memset(&sw, 0, sizeof sw);
    if ((rc = pl_read_optional(r->dir, "bifurcations.csv", &bi, need_b, err, errlen)))
        return pl_csv_free(&br), rc;
    const char *sweep_dir = r->dir2 ? r->dir2 : r->dir;
    int have_sweep = pl_file_exists(sweep_dir, "bifurcation.csv");
    if (have_sweep) {
        static const char *const need_s[] = {"value", "x", NULL};
        if ((rc = pl_read_table(sweep_dir, "bifurcation.csv", 0, &sw, need_s, err, errlen)))
            return pl_csv_free(&br), pl_csv_free(&bi), rc;
    }
    const double *bb = pl_csv_col(&br, "branch"), *bv = pl_csv_col(&br, "value"), *bp = pl_csv_col(&br, "period"),
                 *bx = pl_csv_col(&br, "x"), *bs = pl_csv_col(&br, "stable");
    char key[128], xlabel[256];
    pl_provenance_arg(r->dir, "branch.csv", "--param ", "value", key, sizeof key);
    pl_key_label(key, xlabel, sizeof xlabel);
    pl_axes a = pl_one_panel(f);
    a.xmin = a.ymin = INFINITY, a.xmax = a.ymax = -INFINITY;
    pl_range_include(&a.xmin, &a.xmax, bv, br.nrows);
    pl_range_include(&a.ymin, &a.ymax, bx, br.nrows);
    if (have_sweep) {
        pl_range_include(&a.xmin, &a.xmax, pl_csv_col(&sw, "value"), sw.nrows);
        pl_range_include(&a.ymin, &a.ymax, pl_csv_col(&sw, "x"), sw.nrows);
    }
    pl_range_pad(&a.xmin, &a.xmax, 0.02);
    pl_range_pad(&a.ymin, &a.ymax, 0.06);
    a.xlabel = xlabel;
    a.ylabel = "section x of the orbit (dimensionless)";
    a.title = r->title ? r->title : "Continuation: periodic orbits and their bifurcations";
    pl_axes_draw(f, &a);
    pl_clip(f, &a);
    /* A sweep with impact on and off (`--impact both`, `spurdyn paper`):
     * only its impact-on points, the model `spurdyn paper` continues. */
    /* (a label has a code once it occurs) */
    const double *simp = have_sweep ? pl_csv_col(&sw, "impact") : NULL;
    int on_code = pl_csv_code(&sw, "impact", "on");
    int sweep_both = simp && on_code >= 0 && pl_csv_code(&sw, "impact", "off") >= 0;
    if (have_sweep) {
        pl_marker_style ms = {.shape = PL_MK_CIRCLE, .size = 1.6, .color = PL_RGB8(170, 170, 170)};
        const double *sv = pl_csv_col(&sw, "value"), *sx = pl_csv_col(&sw, "x");
        for (size_t i = 0; i < sw.nrows; ++i)
            if (!sweep_both || (int)simp[i] == on_code) pl_marker(f, &a, sv[i], sx[i], &ms);
    }
    /* One polyline per run of equal branch and stability; a period-n
     * orbit's n section points are the same curve n times, drawn from its
     * first point (the x column). */
    int periods_seen[8] = {0}, nseen = 0, unstable_seen = 0;
    for (size_t i = 0; i < br.nrows;) {
        size_t e = i;
        while (e + 1 < br.nrows && bb[e + 1] == bb[i] && bs[e + 1] == bs[i]) ++e;
        /* join with the next run's first point so stable and unstable parts meet */
        size_t end = (e + 1 < br.nrows && bb[e + 1] == bb[i]) ? e + 1 : e;
        pl_line_style ls = {.color = period_colour((int)bp[i]), .width = 1.6, .dash = bs[i] > 0 ? PL_SOLID : PL_DASHED};
        pl_polyline(f, &a, bv + i, bx + i, end - i + 1, &ls);
        int k = 0;
        while (k < nseen && periods_seen[k] != (int)bp[i]) ++k;
        if (k == nseen && nseen < 8) periods_seen[nseen++] = (int)bp[i];
        unstable_seen |= bs[i] <= 0;
        i = e + 1;
    }
    pl_unclip(f);
    /* Bifurcations: a marker and a short label (F, PD, NS, G, E). */
    if (bi.nrows) {
        const double *tv = pl_csv_col(&bi, "value"), *tx = pl_csv_col(&bi, "x"), *tt = pl_csv_col(&bi, "type");
        pl_marker_style mk = {.shape = PL_MK_SQUARE, .size = 4.5, .color = PL_RGB8(255, 160, 40)};
        for (size_t i = 0; i < bi.nrows; ++i) {
            if (!(tv[i] >= a.xmin && tv[i] <= a.xmax && tx[i] >= a.ymin && tx[i] <= a.ymax)) continue;
            const char *type = pl_csv_label(&bi, "type", tt[i]);
            /* Event changes (and unknown types) are many on a gear branch: a small
             * mark without a label, so the smooth and grazing bifurcations stay legible. */
            if (!*type || !strcmp(type, "event-change")) {
                pl_marker_style small = {.shape = PL_MK_SQUARE, .size = 2.4, .color = PL_RGB8(255, 160, 40)};
                pl_marker(f, &a, tv[i], tx[i], &small);
                continue;
            }
            pl_marker(f, &a, tv[i], tx[i], &mk);
            pl_text(f, pl_X(&a, tv[i]) + 4.0, pl_Y(&a, tx[i]) - 4.0, short_label(type), 9.0, 1, 0.0, 1.0, 0.0);
        }
    }
    pl_legend_entry e[12];
    size_t ne = 0;
    char labels[8][32];
    for (int k = 0; k < nseen; ++k) {
        snprintf(labels[k], sizeof labels[k], "period %d, stable", periods_seen[k]);
        e[ne++] = (pl_legend_entry){.label = labels[k], .has_line = 1,
                                    .line = {.color = period_colour(periods_seen[k]), .width = 1.6}};
    }
    if (unstable_seen)
        e[ne++] = (pl_legend_entry){.label = "unstable (dashed)", .has_line = 1,
                                    .line = {.color = PL_RGB8(0, 0, 0), .width = 1.2, .dash = PL_DASHED}};
    if (bi.nrows)
        e[ne++] = (pl_legend_entry){.label = "F fold, PD doubling, NS Neimark-Sacker, G grazing (small: event change)",
                                    .has_marker = 1,
                                    .marker = {.shape = PL_MK_SQUARE, .size = 6, .color = PL_RGB8(255, 160, 40)}};
    if (have_sweep)
        e[ne++] = (pl_legend_entry){.label = sweep_both ? "brute-force sweep (impact on)" : "brute-force sweep", .has_marker = 1,
                                    .marker = {.shape = PL_MK_CIRCLE, .size = 4, .color = PL_RGB8(170, 170, 170)}};
    pl_legend_auto(f, &a, e, ne, bv, bx, br.nrows);
    pl_csv_free(&br);
    pl_csv_free(&bi);
    pl_csv_free(&sw);
    return 0;
}
