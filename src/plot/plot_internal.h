/* plot_internal.h — the private drawing layer under spurdyn/plot.h: a figure
 * (one cairo surface: PNG image, SVG or PDF), rectangular axes with linear
 * or logarithmic scales, nice ticks, lines, markers, shaded spans and
 * legends; and a small CSV table reader for the result files. Everything
 * lives in the objects passed around (cairo keeps no current stream), so
 * figures may be drawn from several threads at once, one figure each.
 */
#ifndef SPURDYN_PLOT_INTERNAL_H
#define SPURDYN_PLOT_INTERNAL_H

#include <stddef.h>

#include <cairo.h>

#include "spurdyn/config.h"
#include "spurdyn/plot.h"

/* ----- colours and styles -------------------------------------------------- */

typedef struct {
    double r, g, b;
} pl_rgb;

#define PL_RGB8(R, G, B) ((pl_rgb){.r = (R) / 255.0, .g = (G) / 255.0, .b = (B) / 255.0})

/* The figures' colours: meshing states, impact on (red) and off (blue), curves. */
#define C_DOUBLE PL_RGB8(0, 204, 255)
#define C_SINGLE PL_RGB8(255, 0, 255)
#define C_FREE PL_RGB8(150, 150, 150)
#define C_BLACK PL_RGB8(0, 0, 0)
#define C_RED PL_RGB8(214, 39, 40)
#define C_BLUE PL_RGB8(31, 90, 200)
#define C_DARK PL_RGB8(30, 50, 110)
#define C_ORANGE PL_RGB8(255, 160, 40)
#define C_GREEN PL_RGB8(20, 140, 60)

enum { PL_SOLID = 0, PL_DASHED = 1, PL_DOTTED = 2 };
enum { PL_MK_NONE = 0, PL_MK_CIRCLE, PL_MK_TRI_UP, PL_MK_TRI_DOWN, PL_MK_SQUARE, PL_MK_CROSS, PL_MK_PLUS };

typedef struct {
    pl_rgb color;
    double width;  /* line width in points (0: 1.2) */
    int dash;      /* PL_SOLID, PL_DASHED, PL_DOTTED */
    double alpha;  /* 0: opaque */
} pl_line_style;

typedef struct {
    int shape;     /* PL_MK_* */
    double size;   /* points (0: 4) */
    pl_rgb color;
    int open;      /* outline only */
    double alpha;  /* 0: opaque */
} pl_marker_style;

/* ----- figure ------------------------------------------------------------- */

typedef struct pl_fig pl_fig;

/* A figure of w x h points. PNG is rendered at 2 pixels per point; SVG and
 * PDF are vector. path NULL (PNG only): kept in memory for pl_fig_finish's
 * buffer. */
pl_fig *pl_fig_new(sd_plot_format fmt, double w, double h, const char *path, char *err, size_t errlen);
cairo_t *pl_fig_cairo(pl_fig *f);
double pl_fig_width(const pl_fig *f);
double pl_fig_height(const pl_fig *f);
/* Draws into the sub-rectangle (x, y, w, h) of the current region until
 * pl_fig_region_end: the origin moves there and pl_fig_width/height return
 * w and h, so a whole-figure drawing becomes one panel of a larger figure.
 * Nests up to 4 deep. */
void pl_fig_region(pl_fig *f, double x, double y, double w, double h);
void pl_fig_region_end(pl_fig *f);
/* Finishes the figure: writes the file, or (path NULL) the PNG into a
 * malloc'd *png of *len bytes. Frees f. Returns 0 or SD_PLOT_ERR_OUTPUT. */
int pl_fig_finish(pl_fig *f, unsigned char **png, size_t *len, char *err, size_t errlen);
void pl_fig_free(pl_fig *f);

/* Text: size in points; anchor x: 0 left, 0.5 centre, 1 right; y: 0 top,
 * 0.5 middle, 1 baseline-ish bottom; angle in degrees (90: reads upwards). */
void pl_text(pl_fig *f, double x, double y, const char *s, double size, int bold, double ax, double ay, double angle);

/* ----- axes ----------------------------------------------------------------- */

typedef struct {
    double x, y, w, h;             /* the plotting area in figure points */
    double xmin, xmax, ymin, ymax; /* data range (log axes: positive) */
    int ylog;
    const char *xlabel, *ylabel, *title;
    int no_xticklabels;            /* shared x axis with the panel below */
} pl_axes;

/* Range of finite values (NaN-safe) padded by frac of the span; a
 * degenerate range is widened around its value. */
void pl_range(const double *v, size_t n, double frac, double *lo, double *hi);
void pl_range_pad(double *lo, double *hi, double frac);
/* Nice tick positions covering [lo, hi]; returns the count (<= max) and the step. */
int pl_ticks(double lo, double hi, int target, double *ticks, int max, double *step);
/* Tick label for v with the given step, in buf. */
const char *pl_tick_label(double v, double step, char *buf, size_t n);

double pl_X(const pl_axes *a, double x);
double pl_Y(const pl_axes *a, double y);
/* Background, grid, frame, ticks, tick labels, axis labels and title. */
void pl_axes_draw(pl_fig *f, const pl_axes *a);
void pl_clip(pl_fig *f, const pl_axes *a);
void pl_unclip(pl_fig *f);

/* ----- data marks (inside pl_clip) ------------------------------------------ */

void pl_line_begin(pl_fig *f, const pl_line_style *s);
void pl_line_to(pl_fig *f, const pl_axes *a, double x, double y, int move);
void pl_line_end(pl_fig *f);
void pl_polyline(pl_fig *f, const pl_axes *a, const double *x, const double *y, size_t n, const pl_line_style *s);
void pl_marker(pl_fig *f, const pl_axes *a, double x, double y, const pl_marker_style *m);
void pl_marker_at(pl_fig *f, double px, double py, const pl_marker_style *m);
void pl_vspan(pl_fig *f, const pl_axes *a, double x0, double x1, pl_rgb c, double alpha);
void pl_hline(pl_fig *f, const pl_axes *a, double y, const pl_line_style *s);
void pl_vline(pl_fig *f, const pl_axes *a, double x, const pl_line_style *s);

/* ----- legend ----------------------------------------------------------------- */

typedef struct {
    const char *label;
    int has_line, has_marker, has_patch;
    pl_line_style line;
    pl_marker_style marker;
    pl_rgb patch;
    double patch_alpha;
} pl_legend_entry;

/* corner: 0 top-right, 1 top-left, 2 bottom-right, 3 bottom-left, 4 above the axes. */
void pl_legend(pl_fig *f, const pl_axes *a, const pl_legend_entry *e, size_t n, int corner);
/* The corner 0..3 whose legend box covers the fewest points of the series
 * (x[j][0 .. len[j]), y[j]...); ties go to the earlier of 0, 1, 2, 3. */
int pl_legend_best_corner(pl_fig *f, const pl_axes *a, const pl_legend_entry *e, size_t n, const double *const *x,
                          const double *const *y, const size_t *len, size_t nseries);
/* The legend in the best corner for one series x[0 .. len), y[...]. */
void pl_legend_auto(pl_fig *f, const pl_axes *a, const pl_legend_entry *e, size_t n, const double *x,
                    const double *y, size_t len);

/* ----- CSV tables --------------------------------------------------------------- */

/* A CSV result file: '#' lines skipped, the first other line names the
 * columns, every later line is a row. Cells that parse as numbers are
 * stored as such; other cells (e.g. "drive_double") get a per-column code
 * 0, 1, ... in order of first appearance (pl_csv_code finds it); an empty
 * cell is NaN. max_rows > 0 keeps only the last max_rows rows. */
typedef struct {
    size_t ncols, nrows;
    char **names;
    double **cols;             /* cols[j][i] */
    char ***labels;            /* labels[j][code] */
    size_t *nlabels;
    int incomplete;            /* a "# INCOMPLETE" line was seen */
} pl_csv;

int pl_csv_read(const char *path, size_t max_rows, pl_csv *t, char *err, size_t errlen);
void pl_csv_free(pl_csv *t);
/* Bad input: the message in err, t (if not NULL) freed; returns SD_PLOT_ERR_INPUT. */
int pl_fail(pl_csv *t, char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;
/* Column by name, NULL if absent. */
const double *pl_csv_col(const pl_csv *t, const char *name);
double *pl_csv_col_rw(pl_csv *t, const char *name);
/* Multiplies the named column by k (no-op if absent): a unit change. */
void pl_csv_scale(pl_csv *t, const char *name, double k);
/* Code of label in the named column; -1 if the label never occurs. */
int pl_csv_code(const pl_csv *t, const char *name, const char *label);
/* The label of code in the named column; "" if there is none. */
const char *pl_csv_label(const pl_csv *t, const char *name, double code);

/* "DIR/NAME" in buf. */
const char *pl_path(char *buf, size_t n, const char *dir, const char *name);

/* ----- shared by the figure files (figures.c, maps.c, paper_figs.c) ---------- */

/* Is DIR/NAME a regular file? */
int pl_file_exists(const char *dir, const char *name);
/* Does DIR/map.csv have a filled tle column (map --tle)? */
int pl_map_has_tle(const char *dir);
/* DIR/NAME with the columns need (NULL-terminated) and at least one row. */
int pl_read_table(const char *dir, const char *name, size_t max_rows, pl_csv *t, const char *const *need, char *err,
                  size_t errlen);
/* The same for a table that may be absent (t empty) or have no rows. */
int pl_read_optional(const char *dir, const char *name, pl_csv *t, const char *const *need, char *err,
                     size_t errlen);
/* The run's effective operating point and the factors from its
 * dimensionless quantities to the units the physical plots use, with the
 * pair's mesh-cycle scalars: DIR/scales.csv (spurdyn/pair_output.h). */
typedef struct {
    double D, omega;          /* effective model.backlash, model.omega */
    double um;                /* x -> um: D_c 1e6 */
    double ms;                /* tau -> ms: 1e3 / omega_n */
    double m_s;               /* v = dx/dtau -> m/s: D_c omega_n */
    double newton;            /* F -> N: k_mean D_c */
    double rpm_per_omega;     /* model.omega -> pinion speed [rpm] */
    double hz_per_order;      /* spectrum order (of the mesh frequency) -> Hz */
    double Nm_per_load;       /* model.load -> pinion torque [N m]: R_bp k_mean D_c */
    double eta0, eta_per_load, eta_critical; /* eta_T = eta0 + eta_per_load load; NaN: no eta_T axis */
    double contact_ratio, k_mean;            /* k_mean in N/m */
    double tca_load;                         /* N; NaN unless ste.model = loaded */
    int revolution_cycles;                   /* a faulty tooth's revolution, 0: none */
    double revolution_k_mean;                /* N/m */
} pl_units;
/* The physical axis of a swept key: the factor to its physical value and
 * the label ("pinion speed (rpm, from model.omega)"); a key that is
 * physical already, or has no physical counterpart, keeps factor 1 and its
 * pl_key_label. */
double pl_key_physical(const char *key, const pl_units *u, char *label, size_t n);
/* From DIR/scales.csv; SD_PLOT_ERR_INPUT with err (naming the command to
 * re-run when the directory predates the file). */
int pl_units_load(const char *dir, pl_units *u, char *err, size_t errlen);
/* The standard axes box of a whole figure (or region). */
pl_axes pl_one_panel(const pl_fig *f);
/* Widens [lo, hi] to the finite values of v. */
void pl_range_include(double *lo, double *hi, const double *v, size_t n);
/* "model.omega (dimensionless)", "pinion.face_width (mm)" from the schema. */
void pl_key_label(const char *key, char *buf, size_t n);
/* The word after flag (up to a space or ':') in the first line of DIR/FILE
 * (the provenance line, e.g. flag "--param "); dflt if absent. */
void pl_provenance_arg(const char *dir, const char *file, const char *flag, const char *dflt, char *name, size_t n);
/* The time-series and mesh-cycle figures (figures.c). */
int pl_plot_phase(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
int pl_plot_poincare(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
int pl_plot_force(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
int pl_plot_bifurcation(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
int pl_plot_spectrum(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
int pl_plot_stiffness(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
/* DIR/stiffness.csv (spurdyn/pair_output.h) with all its columns. */
int pl_read_mesh_cycle(const char *dir, pl_csv *t, char *err, size_t errlen);

/* plot.c: draws the request's figure into f (the whole figure or a region). */
int pl_draw_kind(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);

/* maps.c */
int pl_plot_map(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
int pl_plot_map_tle(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
/* Either (tle), with the axes it drew into *out (labels NULL), for overlays. */
int pl_plot_map_axes(pl_fig *f, const sd_plot_request *r, int tle, pl_axes *out, char *err, size_t errlen);
int pl_plot_basins(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
int pl_plot_response(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
/* Load sharing over the mesh cycle: s[0 .. n), L1/L2 of the drive and back
 * flanks (NaN or 0 where a pair is out of contact; back may be NULL). */
void pl_draw_load_sharing(pl_fig *f, const double *s, const double *L1d, const double *L2d, const double *L1b,
                          const double *L2b, size_t n, const char *title);
/* Mesh stiffness k(s) in N/um over the cycle with the double-pair zones shaded. */
void pl_draw_stiffness_cycle(pl_fig *f, const double *s, const double *k, size_t n, double eps, const char *title);
int pl_plot_loadsharing(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
/* continuation_fig.c */
int pl_plot_continuation(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
/* continuation2_fig.c */
int pl_plot_continuation2(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);

/* report.c: the pieces of a report page an application's kind uses
 * (sd_report_kind). s HTML-escaped onto f. */
void pl_html(FILE *f, const char *s);
/* The whole file at path, malloc'd and NUL-terminated (len: its size); NULL
 * if unreadable or out of memory. */
char *pl_slurp(const char *path, size_t *len);
/* The keys of the configuration file at path that differ from the
 * defaults, as the report's parameter cells. */
int pl_report_changed_keys(FILE *f, const char *path, char *err, size_t errlen);
/* A PNG as a <figure> with id and caption. */
int pl_report_embed_png(FILE *f, const char *id, const unsigned char *png, size_t len, const char *caption, char *err,
                        size_t errlen);

#endif
