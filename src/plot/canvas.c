/* canvas.c — the drawing layer of the figures (plot_internal.h): cairo
 * surfaces for PNG, SVG and PDF, axes with nice ticks (linear and log),
 * lines, markers, shaded spans and legends. All state is in pl_fig. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include "plot_internal.h"

#define PL_FONT "DejaVu Sans"
#define PL_PNG_SCALE 2.0

struct pl_fig {
    sd_plot_format fmt;
    double w, h;
    cairo_surface_t *surface;
    cairo_t *cr;
    char *path;
    double saved[4][2]; /* sizes of the enclosing regions (pl_fig_region) */
    int depth;
};

static void set_err(char *err, size_t n, const char *fmt, const char *a, const char *b)
{
    if (err && n) snprintf(err, n, fmt, a, b);
}

pl_fig *pl_fig_new(sd_plot_format fmt, double w, double h, const char *path, char *err, size_t errlen)
{
    pl_fig *f = calloc(1, sizeof *f);
    if (!f) return NULL;
    f->fmt = fmt;
    f->w = w;
    f->h = h;
    if (path && !(f->path = strdup(path))) {
        free(f);
        return NULL;
    }
    if (fmt == SD_PLOT_SVG) f->surface = path ? cairo_svg_surface_create(path, w, h) : NULL;
    else if (fmt == SD_PLOT_PDF) f->surface = path ? cairo_pdf_surface_create(path, w, h) : NULL;
    else f->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, (int)ceil(w * PL_PNG_SCALE),
                                                 (int)ceil(h * PL_PNG_SCALE));
    if (!f->surface || cairo_surface_status(f->surface) != CAIRO_STATUS_SUCCESS) {
        set_err(err, errlen, "%s: cannot create the figure: %s", path ? path : "(memory)",
                f->surface ? cairo_status_to_string(cairo_surface_status(f->surface)) : "no path for a vector format");
        if (f->surface) cairo_surface_destroy(f->surface);
        free(f->path);
        free(f);
        return NULL;
    }
    f->cr = cairo_create(f->surface);
    if (fmt == SD_PLOT_PNG) cairo_scale(f->cr, PL_PNG_SCALE, PL_PNG_SCALE);
    cairo_set_source_rgb(f->cr, 1, 1, 1);
    cairo_paint(f->cr);
    cairo_select_font_face(f->cr, PL_FONT, CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    return f;
}

cairo_t *pl_fig_cairo(pl_fig *f) { return f->cr; }

void pl_fig_region(pl_fig *f, double x, double y, double w, double h)
{
    if (f->depth >= 4) return;
    f->saved[f->depth][0] = f->w;
    f->saved[f->depth][1] = f->h;
    ++f->depth;
    cairo_save(f->cr);
    cairo_translate(f->cr, x, y);
    f->w = w;
    f->h = h;
}

void pl_fig_region_end(pl_fig *f)
{
    if (f->depth <= 0) return;
    --f->depth;
    cairo_restore(f->cr);
    f->w = f->saved[f->depth][0];
    f->h = f->saved[f->depth][1];
}
double pl_fig_width(const pl_fig *f) { return f->w; }
double pl_fig_height(const pl_fig *f) { return f->h; }

typedef struct {
    unsigned char *buf;
    size_t len, cap;
} membuf;

static cairo_status_t mem_write(void *closure, const unsigned char *data, unsigned int length)
{
    membuf *m = closure;
    if (m->len + length > m->cap) {
        size_t cap = m->cap ? m->cap : 65536;
        while (cap < m->len + length) cap *= 2;
        unsigned char *nb = realloc(m->buf, cap);
        if (!nb) return CAIRO_STATUS_NO_MEMORY;
        m->buf = nb;
        m->cap = cap;
    }
    memcpy(m->buf + m->len, data, length);
    m->len += length;
    return CAIRO_STATUS_SUCCESS;
}

void pl_fig_free(pl_fig *f)
{
    if (!f) return;
    if (f->cr) cairo_destroy(f->cr);
    if (f->surface) cairo_surface_destroy(f->surface);
    free(f->path);
    free(f);
}

int pl_fig_finish(pl_fig *f, unsigned char **png, size_t *len, char *err, size_t errlen)
{
    membuf m = {NULL, 0, 0};
    cairo_status_t st = cairo_status(f->cr);
    if (st == CAIRO_STATUS_SUCCESS) {
        cairo_destroy(f->cr);
        f->cr = NULL;
        if (f->fmt == SD_PLOT_PNG) {
            cairo_surface_flush(f->surface);
            st = f->path ? cairo_surface_write_to_png(f->surface, f->path)
                         : cairo_surface_write_to_png_stream(f->surface, mem_write, &m);
        } else {
            cairo_surface_finish(f->surface);
            st = cairo_surface_status(f->surface);
        }
    }
    int rc = 0;
    if (st != CAIRO_STATUS_SUCCESS) {
        free(m.buf);
        set_err(err, errlen, "%s: cannot write the figure: %s", f->path ? f->path : "(memory)",
                cairo_status_to_string(st));
        rc = SD_PLOT_ERR_OUTPUT;
    } else if (f->fmt == SD_PLOT_PNG && !f->path) {
        *png = m.buf;
        *len = m.len;
    }
    pl_fig_free(f);
    return rc;
}

/* ----- text ----------------------------------------------------------------- */

static void font(pl_fig *f, double size, int bold)
{
    cairo_select_font_face(f->cr, PL_FONT, CAIRO_FONT_SLANT_NORMAL,
                           bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(f->cr, size);
}

static double text_width(pl_fig *f, const char *s, double size, int bold)
{
    cairo_text_extents_t e;
    font(f, size, bold);
    cairo_text_extents(f->cr, s, &e);
    return e.x_advance;
}

void pl_text(pl_fig *f, double x, double y, const char *s, double size, int bold, double ax, double ay, double angle)
{
    cairo_t *cr = f->cr;
    font(f, size, bold);
    cairo_text_extents_t e;
    cairo_font_extents_t fe;
    cairo_text_extents(cr, s, &e);
    cairo_font_extents(cr, &fe);
    cairo_save(cr);
    cairo_translate(cr, x, y);
    if (angle != 0.0) cairo_rotate(cr, -angle * M_PI / 180.0);
    /* Vertical anchor on the font's ascent (not the glyphs'), so labels
     * of one row line up whatever letters they contain. */
    double asc = fe.ascent * 0.78, desc = fe.descent * 0.5;
    cairo_move_to(cr, -ax * e.x_advance, asc - ay * (asc + desc));
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    cairo_show_text(cr, s);
    cairo_restore(cr);
}

/* ----- ranges and ticks ------------------------------------------------------- */

void pl_range_pad(double *lo, double *hi, double frac)
{
    if (!isfinite(*lo) || !isfinite(*hi)) {
        *lo = 0.0;
        *hi = 1.0;
        return;
    }
    double span = *hi - *lo;
    double mag = fmax(fabs(*lo), fabs(*hi));
    if (span <= 1e-9 * mag || span == 0.0) {
        double d = mag > 0.0 ? 0.05 * mag : 0.5;
        if (span < 1e-12 * mag) d = fmax(d, 1e-3);
        *lo -= d;
        *hi += d;
        return;
    }
    *lo -= frac * span;
    *hi += frac * span;
}

void pl_range_include(double *lo, double *hi, const double *v, size_t n)
{
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(v[i])) continue;
        if (v[i] < *lo) *lo = v[i];
        if (v[i] > *hi) *hi = v[i];
    }
}

void pl_range(const double *v, size_t n, double frac, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    pl_range_include(lo, hi, v, n);
    pl_range_pad(lo, hi, frac);
}

int pl_ticks(double lo, double hi, int target, double *ticks, int max, double *step)
{
    double span = hi - lo;
    if (!(span > 0.0) || target < 1) {
        *step = 1.0;
        return 0;
    }
    double raw = span / target, p = pow(10.0, floor(log10(raw))), m = raw / p;
    double s = m < 1.5 ? 1.0 : m < 3.0 ? 2.0 : m < 7.0 ? 5.0 : 10.0;
    s *= p;
    *step = s;
    int n = 0;
    for (double k = ceil(lo / s - 1e-9); n < max; k += 1.0) {
        double t = k * s;
        if (t > hi + 1e-9 * s) break;
        if (fabs(t) < 1e-12 * s) t = 0.0;
        ticks[n++] = t;
    }
    return n;
}

const char *pl_tick_label(double v, double step, char *buf, size_t n)
{
    double mag = fmax(fabs(v), step);
    if (mag >= 1e5 || (step < 1e-4 && mag < 1e-3)) {
        snprintf(buf, n, "%.3g", v);
        return buf;
    }
    int dec = 0;
    double e = -floor(log10(step) + 1e-9);
    if (e > 0) dec = (int)e;
    /* a step of 2.5 10^k needs one more digit */
    double mant = step / pow(10.0, floor(log10(step) + 1e-9));
    if (fabs(mant - round(mant)) > 1e-6) ++dec;
    if (dec > 10) dec = 10;
    snprintf(buf, n, "%.*f", dec, v);
    /* not "-0.00" for a rounded zero */
    if (buf[0] == '-' && strtod(buf, NULL) == 0.0) memmove(buf, buf + 1, strlen(buf));
    return buf;
}

/* ----- axes ------------------------------------------------------------------- */

double pl_X(const pl_axes *a, double x) { return a->x + (x - a->xmin) / (a->xmax - a->xmin) * a->w; }

double pl_Y(const pl_axes *a, double y)
{
    if (a->ylog) {
        double ly = y > 0.0 ? log10(y) : -400.0;
        return a->y + a->h - (ly - log10(a->ymin)) / (log10(a->ymax) - log10(a->ymin)) * a->h;
    }
    return a->y + a->h - (y - a->ymin) / (a->ymax - a->ymin) * a->h;
}

static void segment(cairo_t *cr, double x0, double y0, double x1, double y1)
{
    cairo_move_to(cr, x0, y0);
    cairo_line_to(cr, x1, y1);
}

#define FS_TICK 10.5
#define FS_LABEL 12.0
#define FS_TITLE 13.0

void pl_axes_draw(pl_fig *f, const pl_axes *a)
{
    cairo_t *cr = f->cr;
    char lab[64];
    double ticks[64], step;
    /* plotting-area background and grid */
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_rectangle(cr, a->x, a->y, a->w, a->h);
    cairo_fill(cr);
    cairo_set_line_width(cr, 0.5);
    cairo_set_source_rgb(cr, 0.86, 0.86, 0.86);
    int nx = pl_ticks(a->xmin, a->xmax, (int)fmax(3.0, a->w / 85.0), ticks, 64, &step);
    for (int i = 0; i < nx; ++i) segment(cr, pl_X(a, ticks[i]), a->y, pl_X(a, ticks[i]), a->y + a->h);
    double yt[64], ystep = 1.0;
    int ny;
    if (a->ylog) {
        int k0 = (int)ceil(log10(a->ymin) - 1e-9), k1 = (int)floor(log10(a->ymax) + 1e-9);
        int every = (k1 - k0) / 8 + 1;
        ny = 0;
        for (int k = k0; k <= k1 && ny < 64; k += every) yt[ny++] = pow(10.0, k);
    } else {
        ny = pl_ticks(a->ymin, a->ymax, (int)fmax(3.0, a->h / 55.0), yt, 64, &ystep);
    }
    for (int i = 0; i < ny; ++i) segment(cr, a->x, pl_Y(a, yt[i]), a->x + a->w, pl_Y(a, yt[i]));
    cairo_stroke(cr);
    /* frame and ticks */
    cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);
    cairo_set_line_width(cr, 0.9);
    cairo_rectangle(cr, a->x, a->y, a->w, a->h);
    cairo_stroke(cr);
    for (int i = 0; i < nx; ++i) {
        double px = pl_X(a, ticks[i]);
        segment(cr, px, a->y + a->h, px, a->y + a->h - 4.0);
        segment(cr, px, a->y, px, a->y + 4.0);
    }
    for (int i = 0; i < ny; ++i) {
        double py = pl_Y(a, yt[i]);
        segment(cr, a->x, py, a->x + 4.0, py);
        segment(cr, a->x + a->w, py, a->x + a->w - 4.0, py);
    }
    cairo_stroke(cr);
    if (!a->no_xticklabels) {
        for (int i = 0; i < nx; ++i)
            pl_text(f, pl_X(a, ticks[i]), a->y + a->h + 4.0, pl_tick_label(ticks[i], step, lab, sizeof lab), FS_TICK,
                    0, 0.5, 0.0, 0.0);
        if (a->xlabel) pl_text(f, a->x + 0.5 * a->w, a->y + a->h + 21.0, a->xlabel, FS_LABEL, 0, 0.5, 0.0, 0.0);
    }
    double maxw = 0.0;
    for (int i = 0; i < ny; ++i) {
        if (a->ylog) snprintf(lab, sizeof lab, "1e%d", (int)lround(log10(yt[i])));
        const char *s = a->ylog ? lab : pl_tick_label(yt[i], ystep, lab, sizeof lab);
        double tw = text_width(f, s, FS_TICK, 0);
        if (tw > maxw) maxw = tw;
        pl_text(f, a->x - 5.0, pl_Y(a, yt[i]), s, FS_TICK, 0, 1.0, 0.5, 0.0);
    }
    if (a->ylabel) pl_text(f, a->x - 12.0 - maxw, a->y + 0.5 * a->h, a->ylabel, FS_LABEL, 0, 0.5, 1.0, 90.0);
    if (a->title) pl_text(f, a->x, a->y - 8.0, a->title, FS_TITLE, 1, 0.0, 1.0, 0.0);
}

void pl_clip(pl_fig *f, const pl_axes *a)
{
    cairo_save(f->cr);
    cairo_rectangle(f->cr, a->x, a->y, a->w, a->h);
    cairo_clip(f->cr);
}

void pl_unclip(pl_fig *f) { cairo_restore(f->cr); }

/* ----- marks -------------------------------------------------------------------- */

/* alpha 0: opaque (the styles' default). */
static void set_colour(cairo_t *cr, pl_rgb c, double alpha)
{
    if (alpha > 0.0) cairo_set_source_rgba(cr, c.r, c.g, c.b, alpha);
    else cairo_set_source_rgb(cr, c.r, c.g, c.b);
}

static void apply_line(cairo_t *cr, const pl_line_style *s)
{
    double w = s->width > 0.0 ? s->width : 1.2;
    cairo_set_line_width(cr, w);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, s->dash == PL_DOTTED ? CAIRO_LINE_CAP_ROUND : CAIRO_LINE_CAP_BUTT);
    if (s->dash == PL_DASHED) {
        double d[2] = {5.0, 3.5};
        cairo_set_dash(cr, d, 2, 0.0);
    } else if (s->dash == PL_DOTTED) {
        double d[2] = {0.1, 2.5 * w};
        cairo_set_dash(cr, d, 2, 0.0);
    } else {
        cairo_set_dash(cr, NULL, 0, 0.0);
    }
    set_colour(cr, s->color, s->alpha);
}

void pl_line_begin(pl_fig *f, const pl_line_style *s)
{
    cairo_save(f->cr);
    apply_line(f->cr, s);
    cairo_new_path(f->cr);
}

void pl_line_to(pl_fig *f, const pl_axes *a, double x, double y, int move)
{
    if (!isfinite(x) || !isfinite(y)) return;
    double px = pl_X(a, x), py = pl_Y(a, y);
    /* keep far-out points finite for the rasteriser */
    if (py < a->y - 1e4) py = a->y - 1e4;
    if (py > a->y + a->h + 1e4) py = a->y + a->h + 1e4;
    if (move || !cairo_has_current_point(f->cr)) cairo_move_to(f->cr, px, py);
    else cairo_line_to(f->cr, px, py);
}

void pl_line_end(pl_fig *f)
{
    cairo_stroke(f->cr);
    cairo_restore(f->cr);
}

void pl_polyline(pl_fig *f, const pl_axes *a, const double *x, const double *y, size_t n, const pl_line_style *s)
{
    pl_line_begin(f, s);
    int gap = 1; /* a non-finite point breaks the line (pl_line_to skips it) */
    for (size_t i = 0; i < n; ++i) {
        pl_line_to(f, a, x[i], y[i], gap);
        gap = !isfinite(x[i]) || !isfinite(y[i]);
    }
    pl_line_end(f);
}

void pl_marker_at(pl_fig *f, double px, double py, const pl_marker_style *m)
{
    cairo_t *cr = f->cr;
    double r = (m->size > 0.0 ? m->size : 4.0) * 0.5;
    cairo_save(cr);
    cairo_set_dash(cr, NULL, 0, 0.0);
    set_colour(cr, m->color, m->alpha);
    cairo_set_line_width(cr, fmax(0.7, 0.3 * r));
    cairo_new_path(cr);
    int fill = !m->open;
    /* the two strokes of a cross and a plus: x0, y0, x1, y1 in units of r */
    static const double strokes[2][2][4] = {{{-1, -1, 1, 1}, {-1, 1, 1, -1}}, {{-1, 0, 1, 0}, {0, -1, 0, 1}}};
    switch (m->shape) {
    case PL_MK_TRI_UP:
    case PL_MK_TRI_DOWN: {
        double up = m->shape == PL_MK_TRI_UP ? 1.0 : -1.0;
        cairo_move_to(cr, px, py - up * 1.2 * r);
        cairo_line_to(cr, px + 1.05 * r, py + up * 0.65 * r);
        cairo_line_to(cr, px - 1.05 * r, py + up * 0.65 * r);
        cairo_close_path(cr);
        break;
    }
    case PL_MK_SQUARE:
        cairo_rectangle(cr, px - 0.85 * r, py - 0.85 * r, 1.7 * r, 1.7 * r);
        break;
    case PL_MK_CROSS:
    case PL_MK_PLUS:
        for (int k = 0; k < 2; ++k) {
            const double *q = strokes[m->shape == PL_MK_PLUS][k];
            cairo_move_to(cr, px + q[0] * r, py + q[1] * r);
            cairo_line_to(cr, px + q[2] * r, py + q[3] * r);
        }
        fill = 0;
        break;
    default:
        cairo_arc(cr, px, py, r, 0.0, 2.0 * M_PI);
        break;
    }
    if (fill) cairo_fill(cr);
    else cairo_stroke(cr);
    cairo_restore(cr);
}

void pl_marker(pl_fig *f, const pl_axes *a, double x, double y, const pl_marker_style *m)
{
    if (!isfinite(x) || !isfinite(y)) return;
    pl_marker_at(f, pl_X(a, x), pl_Y(a, y), m);
}

void pl_vspan(pl_fig *f, const pl_axes *a, double x0, double x1, pl_rgb c, double alpha)
{
    double p0 = pl_X(a, x0), p1 = pl_X(a, x1);
    if (p1 < p0) {
        double t = p0;
        p0 = p1;
        p1 = t;
    }
    if (p1 - p0 < 0.6) p1 = p0 + 0.6; /* visible even when thinner than a pixel */
    cairo_set_source_rgba(f->cr, c.r, c.g, c.b, alpha > 0.0 ? alpha : 1.0);
    cairo_rectangle(f->cr, p0, a->y, p1 - p0, a->h);
    cairo_fill(f->cr);
}

void pl_hline(pl_fig *f, const pl_axes *a, double y, const pl_line_style *s)
{
    pl_line_begin(f, s);
    segment(f->cr, a->x, pl_Y(a, y), a->x + a->w, pl_Y(a, y));
    pl_line_end(f);
}

void pl_vline(pl_fig *f, const pl_axes *a, double x, const pl_line_style *s)
{
    pl_line_begin(f, s);
    segment(f->cr, pl_X(a, x), a->y, pl_X(a, x), a->y + a->h);
    pl_line_end(f);
}

/* ----- legend --------------------------------------------------------------------- */

#define FS_LEGEND 10.0

/* The box of a legend in corner 0..3 (figure points). */
static void legend_box(pl_fig *f, const pl_axes *a, const pl_legend_entry *e, size_t n, int corner, double *x0,
                       double *y0, double *bw, double *bh)
{
    double row = 15.0, sw = 24.0, pad = 6.0, tw = 0.0;
    for (size_t i = 0; i < n; ++i) tw = fmax(tw, text_width(f, e[i].label, FS_LEGEND, 0));
    *bw = pad + sw + 5.0 + tw + pad;
    *bh = pad + row * (double)n + pad - 3.0;
    *x0 = (corner == 1 || corner == 3) ? a->x + 8.0 : a->x + a->w - 8.0 - *bw;
    *y0 = (corner == 2 || corner == 3) ? a->y + a->h - 8.0 - *bh : a->y + 8.0;
}

int pl_legend_best_corner(pl_fig *f, const pl_axes *a, const pl_legend_entry *e, size_t n, const double *const *x,
                          const double *const *y, const size_t *len, size_t nseries)
{
    int best = 0;
    size_t best_count = (size_t)-1;
    for (int k = 0; k < 4; ++k) {
        double x0, y0, bw, bh;
        legend_box(f, a, e, n, k, &x0, &y0, &bw, &bh);
        size_t count = 0;
        for (size_t j = 0; j < nseries; ++j) {
            /* every sample of a long series is not needed for a count */
            size_t step = len[j] > 20000 ? len[j] / 20000 : 1;
            for (size_t i = 0; i < len[j]; i += step) {
                double px = pl_X(a, x[j][i]), py = pl_Y(a, y[j][i]);
                if (px >= x0 - 4.0 && px <= x0 + bw + 4.0 && py >= y0 - 4.0 && py <= y0 + bh + 4.0) count += step;
            }
        }
        if (count < best_count) {
            best_count = count;
            best = k;
        }
    }
    return best;
}

void pl_legend_auto(pl_fig *f, const pl_axes *a, const pl_legend_entry *e, size_t n, const double *x,
                    const double *y, size_t len)
{
    pl_legend(f, a, e, n, pl_legend_best_corner(f, a, e, n, &x, &y, &len, 1));
}

/* An entry's sample (patch, line, marker) sw wide from x, centred on cy. */
static void legend_sample(pl_fig *f, const pl_legend_entry *e, double x, double cy, double sw)
{
    cairo_t *cr = f->cr;
    if (e->has_patch) {
        cairo_set_source_rgba(cr, e->patch.r, e->patch.g, e->patch.b, e->patch_alpha > 0 ? e->patch_alpha : 1.0);
        cairo_rectangle(cr, x, cy - 5.0, sw, 10.0);
        cairo_fill(cr);
    }
    if (e->has_line) {
        cairo_save(cr);
        apply_line(cr, &e->line);
        segment(cr, x, cy, x + sw, cy);
        cairo_stroke(cr);
        cairo_restore(cr);
    }
    if (e->has_marker) pl_marker_at(f, x + 0.5 * sw, cy, &e->marker);
}

void pl_legend(pl_fig *f, const pl_axes *a, const pl_legend_entry *e, size_t n, int corner)
{
    if (!n) return;
    cairo_t *cr = f->cr;
    double row = 15.0, sw = 24.0, pad = 6.0;
    double bw, bh, x0, y0;
    if (corner == 4) {
        /* one row above the axes, entries side by side */
        double total = 0.0;
        for (size_t i = 0; i < n; ++i) total += sw + 4.0 + text_width(f, e[i].label, FS_LEGEND, 0) + 14.0;
        x0 = a->x + a->w - total;
        if (x0 < a->x) x0 = a->x;
        y0 = a->y - row - 2.0;
        double x = x0, cy = y0 + 0.5 * row;
        for (size_t i = 0; i < n; ++i) {
            legend_sample(f, &e[i], x, cy, sw);
            pl_text(f, x + sw + 4.0, cy, e[i].label, FS_LEGEND, 0, 0.0, 0.5, 0.0);
            x += sw + 4.0 + text_width(f, e[i].label, FS_LEGEND, 0) + 14.0;
        }
        return;
    }
    legend_box(f, a, e, n, corner, &x0, &y0, &bw, &bh);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
    cairo_rectangle(cr, x0, y0, bw, bh);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.6, 0.6, 0.6);
    cairo_set_line_width(cr, 0.6);
    cairo_stroke(cr);
    for (size_t i = 0; i < n; ++i) {
        double cy = y0 + pad + row * ((double)i + 0.5) - 1.5;
        legend_sample(f, &e[i], x0 + pad, cy, sw);
        pl_text(f, x0 + pad + sw + 5.0, cy, e[i].label, FS_LEGEND, 0, 0.0, 0.5, 0.0);
    }
}
