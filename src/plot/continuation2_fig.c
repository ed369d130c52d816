/* continuation2_fig.c — the `continuation2` figure: the fold (solid),
 * period-doubling (dashed) and grazing (dotted) curves of curves.csv in
 * the plane of the two keys, with the codimension-two points of codim2.csv
 * marked and labelled; with dir2 a `spurdyn map` directory of the same two
 * keys (either order) is drawn beneath: its period map, and its TLE map
 * in a second panel when the map has one. Both unit systems: --units
 * physical scales the keys as the map does (pl_key_physical). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_internal.h"

/* The codimension-two types of codim2.csv: the mark's label and the legend's words. */
static const char *const codim2_types[][3] = {
    {"cusp", "C", "cusp"},           {"fold-flip", "FF", "fold-flip"},
    {"resonance-1:1", "R1", "1:1"},  {"resonance-1:2", "R2", "1:2"},
    {"fold-grazing", "FG", "fold-grazing"},        {"flip-grazing", "PG", "flip-grazing"},
    {"degenerate-grazing", "DG", "degenerate grazing"}, {"double-grazing", "2G", "double grazing"},
    {"event-change", "E", "event change"}};
#define N_CODIM2 (sizeof codim2_types / sizeof codim2_types[0])

static const char *short_label(const char *type)
{
    for (size_t i = 0; i < N_CODIM2; ++i)
        if (!strcmp(type, codim2_types[i][0])) return codim2_types[i][1];
    return "E";
}

typedef struct {
    pl_csv cv, c2;
    int have_c2;
    double *x, *y;              /* the plotted coordinates (columns of cv, maybe swapped) */
    double *sx, *sy;            /* of c2 */
    char key[128], key2[128];
} curves;

/* The curves into the axes a (clipped): a white halo under each line so
 * it reads over any map colour. */
static void draw_curves(pl_fig *f, const pl_axes *a, const curves *c)
{
    const double *cid = pl_csv_col(&c->cv, "curve"), *ty = pl_csv_col(&c->cv, "type");
    pl_clip(f, a);
    for (int pass = 0; pass < 2; ++pass)
        for (size_t i = 0; i < c->cv.nrows;) {
            size_t e = i;
            while (e + 1 < c->cv.nrows && cid[e + 1] == cid[i]) ++e;
            const char *type = pl_csv_label(&c->cv, "type", ty[i]);
            int dash = !strcmp(type, "fold") ? PL_SOLID : !strcmp(type, "period-doubling") ? PL_DASHED : PL_DOTTED;
            pl_rgb col = !strcmp(type, "fold") ? PL_RGB8(0, 0, 0)
                         : !strcmp(type, "period-doubling") ? PL_RGB8(200, 0, 120) : PL_RGB8(0, 90, 30);
            pl_line_style ls = pass ? (pl_line_style){.color = col, .width = 2.0, .dash = dash}
                                    : (pl_line_style){.color = PL_RGB8(255, 255, 255), .width = 4.2};
            if (e > i) pl_polyline(f, a, c->x + i, c->y + i, e - i + 1, &ls);
            else pl_marker(f, a, c->x[i], c->y[i], &(pl_marker_style){.shape = PL_MK_CIRCLE, .size = 3, .color = col});
            i = e + 1;
        }
    pl_unclip(f);
    if (!c->have_c2) return;
    const double *st = pl_csv_col(&c->c2, "type");
    pl_marker_style mk = {.shape = PL_MK_SQUARE, .size = 5.5, .color = PL_RGB8(255, 160, 40)};
    for (size_t i = 0; i < c->c2.nrows; ++i) {
        if (!(c->sx[i] >= a->xmin && c->sx[i] <= a->xmax && c->sy[i] >= a->ymin && c->sy[i] <= a->ymax)) continue;
        pl_marker(f, a, c->sx[i], c->sy[i], &mk);
        const char *lab = short_label(pl_csv_label(&c->c2, "type", st[i]));
        pl_text(f, pl_X(a, c->sx[i]) + 5.0, pl_Y(a, c->sy[i]) - 5.0, lab, 10.0, 1, 0.0, 1.0, 0.0);
    }
}

static void legend(pl_fig *f, const pl_axes *a, const curves *c)
{
    pl_legend_entry e[4];
    size_t n = 0;
    const double *ty = pl_csv_col(&c->cv, "type");
    int seen[3] = {0};
    for (size_t i = 0; i < c->cv.nrows; ++i) {
        const char *t = pl_csv_label(&c->cv, "type", ty[i]);
        seen[!strcmp(t, "fold") ? 0 : !strcmp(t, "period-doubling") ? 1 : 2] = 1;
    }
    if (seen[0]) e[n++] = (pl_legend_entry){.label = "fold (mu = +1)", .has_line = 1, .line = {.color = PL_RGB8(0, 0, 0), .width = 2.0}};
    if (seen[1])
        e[n++] = (pl_legend_entry){.label = "period doubling (mu = -1)", .has_line = 1,
                                   .line = {.color = PL_RGB8(200, 0, 120), .width = 2.0, .dash = PL_DASHED}};
    if (seen[2])
        e[n++] = (pl_legend_entry){.label = "grazing (x touches +-D)", .has_line = 1,
                                   .line = {.color = PL_RGB8(0, 90, 30), .width = 2.0, .dash = PL_DOTTED}};
    /* The codimension-two kinds present, by their labels. */
    char lab[400] = "codim 2:";
    if (c->have_c2 && c->c2.nrows) {
        const double *st = pl_csv_col(&c->c2, "type");
        int first = 1;
        for (size_t k = 0; k < N_CODIM2; ++k) {
            int present = 0;
            for (size_t i = 0; i < c->c2.nrows && !present; ++i)
                present = !strcmp(pl_csv_label(&c->c2, "type", st[i]), codim2_types[k][0]);
            if (!present) continue;
            size_t l = strlen(lab);
            const char *const *kind = codim2_types[k];
            snprintf(lab + l, sizeof lab - l, "%s %s %s", first ? "" : ",", kind[1], kind[2]);
            first = 0;
        }
        e[n++] = (pl_legend_entry){.label = lab, .has_marker = 1,
                                   .marker = {.shape = PL_MK_SQUARE, .size = 6, .color = PL_RGB8(255, 160, 40)}};
    }
    pl_legend_auto(f, a, e, n, c->x, c->y, c->cv.nrows);
}

static void curves_free(curves *c)
{
    pl_csv_free(&c->cv);
    pl_csv_free(&c->c2);
}

int pl_plot_continuation2(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    static const char *const need[] = {"curve", "type", "value", "value2", NULL};
    static const char *const need2[] = {"type", "value", "value2", NULL};
    curves c;
    memset(&c, 0, sizeof c);
    int rc = pl_read_table(r->dir, "curves.csv", 0, &c.cv, need, err, errlen);
    if (rc) return rc;
    if ((rc = pl_read_optional(r->dir, "codim2.csv", &c.c2, need2, err, errlen))) return curves_free(&c), rc;
    c.have_c2 = c.c2.nrows > 0;
    pl_provenance_arg(r->dir, "curves.csv", "--param ", "value", c.key, sizeof c.key);
    pl_provenance_arg(r->dir, "curves.csv", "--param2 ", "value2", c.key2, sizeof c.key2);
    char xlabel[256], ylabel[256];
    pl_key_label(c.key, xlabel, sizeof xlabel);
    pl_key_label(c.key2, ylabel, sizeof ylabel);
    /* The map's axes decide which key is horizontal. */
    int swap = 0;
    if (r->dir2) {
        char mx[128], my[128];
        pl_provenance_arg(r->dir2, "map.csv", "--x ", "", mx, sizeof mx);
        pl_provenance_arg(r->dir2, "map.csv", "--y ", "", my, sizeof my);
        if (!pl_file_exists(r->dir2, "map.csv"))
            return curves_free(&c), pl_fail(NULL, err, errlen, "%s/map.csv: cannot read (continuation2 draws the "
                                            "curves over a 'spurdyn map')", r->dir2);
        if (!strcmp(mx, c.key2) && !strcmp(my, c.key)) swap = 1;
        else if (strcmp(mx, c.key) || strcmp(my, c.key2))
            return curves_free(&c), pl_fail(NULL, err, errlen, "%s/map.csv: keys (--x %s, --y %s) are not the "
                                            "curves' (%s, %s)", r->dir2, mx, my, c.key, c.key2);
    }
    if (r->physical) {
        pl_units u;
        if ((rc = pl_units_load(r->dir, &u, err, errlen))) return curves_free(&c), rc;
        double k1 = pl_key_physical(c.key, &u, xlabel, sizeof xlabel), k2 = pl_key_physical(c.key2, &u, ylabel, sizeof ylabel);
        pl_csv_scale(&c.cv, "value", k1);
        pl_csv_scale(&c.cv, "value2", k2);
        pl_csv_scale(&c.c2, "value", k1);
        pl_csv_scale(&c.c2, "value2", k2);
    }
    c.x = pl_csv_col_rw(&c.cv, swap ? "value2" : "value");
    c.y = pl_csv_col_rw(&c.cv, swap ? "value" : "value2");
    if (c.have_c2) {
        c.sx = pl_csv_col_rw(&c.c2, swap ? "value2" : "value");
        c.sy = pl_csv_col_rw(&c.c2, swap ? "value" : "value2");
    }
    const char *title = r->title ? r->title : "Bifurcation curves in two parameters";
    if (!r->dir2) {
        pl_axes a = pl_one_panel(f);
        pl_range(c.x, c.cv.nrows, 0.04, &a.xmin, &a.xmax);
        pl_range(c.y, c.cv.nrows, 0.06, &a.ymin, &a.ymax);
        a.xlabel = swap ? ylabel : xlabel;
        a.ylabel = swap ? xlabel : ylabel;
        a.title = title;
        pl_axes_draw(f, &a);
        draw_curves(f, &a, &c);
        legend(f, &a, &c);
        return curves_free(&c), 0;
    }
    /* Over the map: the period panel, and the TLE panel beside it when the
     * map has one. */
    sd_plot_request m = *r;
    m.dir = r->dir2;
    m.dir2 = NULL;
    m.title = NULL;
    int tle = pl_map_has_tle(r->dir2);
    double w = pl_fig_width(f), h = pl_fig_height(f), pw = tle ? 0.5 * w : w;
    for (int k = 0; k <= tle && !rc; ++k) {
        pl_fig_region(f, k * pw, 22.0, pw, h - 22.0);
        pl_axes a;
        rc = pl_plot_map_axes(f, &m, k, &a, err, errlen);
        if (!rc) {
            draw_curves(f, &a, &c);
            legend(f, &a, &c);
        }
        pl_fig_region_end(f);
    }
    if (!rc) pl_text(f, 0.5 * w, 14.0, title, 14.0, 1, 0.5, 0.5, 0.0);
    curves_free(&c);
    return rc;
}
