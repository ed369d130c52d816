/* report.c — `spurdyn report DIR`: one self-contained DIR/report.html for
 * any result directory (simulate, sweep, response, map, basins, or a kind
 * an application adds, such as the paper's): the figures as base64 PNG
 * data URIs, the kind's summary tables and the parameter table of
 * DIR/config.ini. One entry of `kinds` per result kind (spurdyn/plot.h).
 * No external files, scripts or fonts are referenced. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/output.h"
#include "spurdyn/plot.h"
#include "spurdyn/schema.h"
#include "spurdyn/version.h"
#include "plot_internal.h"

/* ----- base64 --------------------------------------------------------------- */

char *sd_base64_encode(const unsigned char *data, size_t n)
{
    static const char tab[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    char *out = malloc(4 * ((n + 2) / 3) + 1);
    if (!out) return NULL;
    size_t o = 0, i = 0;
    for (; i + 2 < n; i += 3) {
        unsigned v = (unsigned)data[i] << 16 | (unsigned)data[i + 1] << 8 | data[i + 2];
        out[o++] = tab[v >> 18 & 63];
        out[o++] = tab[v >> 12 & 63];
        out[o++] = tab[v >> 6 & 63];
        out[o++] = tab[v & 63];
    }
    if (i < n) {
        unsigned v = (unsigned)data[i] << 16 | (i + 1 < n ? (unsigned)data[i + 1] << 8 : 0u);
        out[o++] = tab[v >> 18 & 63];
        out[o++] = tab[v >> 12 & 63];
        out[o++] = i + 1 < n ? tab[v >> 6 & 63] : '=';
        out[o++] = '=';
    }
    out[o] = '\0';
    return out;
}

/* ----- small helpers ------------------------------------------------------------ */

void pl_html(FILE *f, const char *s)
{
    for (; s && *s; ++s) {
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        default: fputc(*s, f); break;
        }
    }
}

/* The whole file at path in a malloc'd buffer, NUL-terminated (len: its size
 * without the NUL, if not NULL); NULL if unreadable or out of memory. */
char *pl_slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t n = 0, cap = 16384, k;
    char *b = malloc(cap);
    while (b && (k = fread(b + n, 1, cap - 1 - n, f)) > 0) {
        n += k;
        if (cap - 1 - n == 0) {
            char *nb = realloc(b, cap * 2);
            if (!nb) free(b);
            b = nb;
            cap *= 2;
        }
    }
    fclose(f);
    if (b) b[n] = '\0';
    if (len) *len = n;
    return b;
}

/* ----- a flat reader for summary.json ---------------------------------------------- */

#define JMAX 160

typedef struct {
    size_t n;
    char key[JMAX][64];
    char val[JMAX][96];
} jflat;

static const char *jskip(const char *p)
{
    while (*p == ' ' || *p == '\n' || *p == '\r' || *p == '\t') ++p;
    return p;
}

/* A JSON string at p (the opening quote) into out (truncated); returns the
 * position after the closing quote. */
static const char *jstring(const char *p, char *out, size_t n)
{
    size_t o = 0;
    for (++p; *p && *p != '"'; ++p) {
        char c = *p;
        if (c == '\\' && p[1]) {
            c = *++p;
            if (c == 'n') c = ' ';
            else if (c == 'u') {
                c = '?';
                for (int k = 0; k < 4 && p[1]; ++k) ++p;
            }
        }
        if (o + 1 < n) out[o++] = c;
    }
    if (n) out[o < n ? o : n - 1] = '\0';
    return *p ? p + 1 : p;
}

static const char *jvalue(jflat *j, const char *p, const char *path, int depth);

static const char *jobject(jflat *j, const char *p, const char *path, int depth)
{
    p = jskip(p + 1);
    while (*p && *p != '}') {
        char k[64], sub[64];
        if (*p != '"') return p + strlen(p);
        p = jskip(jstring(p, k, sizeof k));
        if (*p != ':') return p + strlen(p);
        snprintf(sub, sizeof sub, "%.30s%s%.30s", path, *path ? "." : "", k);
        p = jskip(jvalue(j, jskip(p + 1), sub, depth + 1));
        if (*p == ',') p = jskip(p + 1);
    }
    return *p ? p + 1 : p;
}

static const char *jvalue(jflat *j, const char *p, const char *path, int depth)
{
    if (depth > 8) return p + strlen(p);
    if (*p == '{') return jobject(j, p, path, depth);
    char val[96];
    if (*p == '"') {
        p = jstring(p, val, sizeof val);
    } else if (*p == '[') {
        int d = 0;
        do {
            d += *p == '[';
            d -= *p == ']';
            ++p;
        } while (*p && d > 0);
        snprintf(val, sizeof val, "[...]");
    } else {
        size_t l = strcspn(p, ",}] \n");
        snprintf(val, sizeof val, "%.*s", (int)(l < 95 ? l : 95), p);
        p += l;
    }
    if (j->n < JMAX) {
        snprintf(j->key[j->n], sizeof j->key[0], "%s", path);
        snprintf(j->val[j->n], sizeof j->val[0], "%s", val);
        ++j->n;
    }
    return p;
}

static const char *jget(const jflat *j, const char *key)
{
    for (size_t i = 0; i < j->n; ++i)
        if (!strcmp(j->key[i], key)) return j->val[i];
    return NULL;
}

/* ----- tables ------------------------------------------------------------------------ */

/* before, s HTML-escaped, after. */
static void html_in(FILE *f, const char *before, const char *s, const char *after)
{
    fputs(before, f);
    pl_html(f, s);
    fputs(after, f);
}

static void row2(FILE *f, const char *a, const char *b, const char *c)
{
    html_in(f, "<tr><th>", a, "</th>");
    html_in(f, "<td>", b, "</td>");
    if (c) html_in(f, "<td>", c, "</td>");
    fputs("</tr>\n", f);
}

static void simulate_tables(FILE *f, const jflat *j)
{
    const char *period = jget(j, "period");
    char cls[160];
    int p = period ? atoi(period) : -1;
    /* A faulty tooth counts periods in revolutions (summary.json period_unit). */
    const char *unit = jget(j, "period_unit");
    int revs = unit && strncmp(unit, "mesh periods", 12) != 0;
    if (p > 0 && revs) snprintf(cls, sizeof cls, "period-%d motion (unit: %.100s)", p, unit);
    else if (p > 0) snprintf(cls, sizeof cls, "period-%d motion (%d mesh period%s)", p, p, p == 1 ? "" : "s");
    else if (p == 0) snprintf(cls, sizeof cls, "no period up to output.max_period (quasi-periodic or chaotic)");
    else snprintf(cls, sizeof cls, "unknown");
    fputs("<h2>Summary</h2>\n<table id=\"summary\">\n<tr><th>quantity</th><th>value</th><th>meaning</th></tr>\n", f);
    row2(f, "classification", cls, "from the Poincaré points (output.period_tol)");
    static const struct {
        const char *key, *meaning;
    } rows[] = {
        {"complete", "the run finished (false: numerical fault, partial results)"},
        {"status", "ok, or why the run stopped"},
        {"period", "detected period in period_unit (mesh periods, or revolutions of a faulty gear; 0: none)"},
        {"x_min", "minimum relative displacement (units of D_c)"},
        {"x_max", "maximum relative displacement (units of D_c)"},
        {"x_rms", "RMS displacement"},
        {"v_min", "minimum velocity dx/dτ"},
        {"v_max", "maximum velocity dx/dτ"},
        {"F_min", "minimum dynamic mesh force"},
        {"F_max", "maximum dynamic mesh force (boundary-impact peaks included)"},
        {"F_max_source", "where F_max comes from: boundary_impact or mesh"},
        {"F_impact_max", "largest boundary-impact peak force"},
        {"F_mean", "mean mesh force, impact impulses included"},
        {"dynamic_factor", "F_max / F_mean"},
        {"reaches_back", "x ≤ −D at some time (back-side contact)"},
        {"disengages", "time in the disengaged state"},
        {"min_gap_drive", "min |x − D| (grazing indicator)"},
        {"time_fraction.drive_single", "time fraction, drive side single pair"},
        {"time_fraction.drive_double", "time fraction, drive side double pair"},
        {"time_fraction.disengaged", "time fraction, disengaged"},
        {"time_fraction.back_single", "time fraction, back side single pair"},
        {"time_fraction.back_double", "time fraction, back side double pair"},
        {"tau_end", "dimensionless time at the end of the run"},
        {"scales.omega_n", "natural frequency ω_n (rad/s)"},
        {"scales.k_mean", "mean mesh stiffness (N/m)"},
        {"scales.eta_T", "torque ratio η_T at model.load"},
        {"solver.steps", "integrator steps"},
        {"solver.wall_seconds", "wall-clock time (s)"},
    };
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
        const char *v = jget(j, rows[i].key);
        if (v) row2(f, rows[i].key, v, rows[i].meaning);
    }
    fputs("</table>\n<h2>Event counts</h2>\n<table id=\"events\">\n<tr><th>event</th><th>count</th></tr>\n", f);
    for (size_t i = 0; i < j->n; ++i)
        if (!strncmp(j->key[i], "events.", 7)) row2(f, j->key[i] + 7, j->val[i], NULL);
    fputs("</table>\n", f);
}

static int simulate_report_tables(FILE *f, const char *dir, char *err, size_t errlen)
{
    char p[4096];
    char *text = pl_slurp(pl_path(p, sizeof p, dir, "summary.json"), NULL);
    const char *q = text ? jskip(text) : NULL;
    if (!q || *q != '{') {
        free(text);
        return pl_fail(NULL, err, errlen, "%s: not a JSON object", p);
    }
    jflat j = {.n = 0};
    jobject(&j, q, "", 0);
    free(text);
    simulate_tables(f, &j);
    return 0;
}

/* ----- shared table helpers ----------------------------------------------------------- */

static void cell_num(FILE *f, double v)
{
    if (isfinite(v)) fprintf(f, "<td>%.6g</td>", v);
    else fputs("<td></td>", f);
}

/* "up, impact on" of row i of a sweep.csv or response.csv. */
static void segment_label(const pl_csv *t, size_t i, char *buf, size_t n)
{
    const char *d = pl_csv_label(t, "direction", pl_csv_col(t, "direction")[i]);
    const char *m = pl_csv_label(t, "impact", pl_csv_col(t, "impact")[i]);
    if (!*d) d = "?";
    if (!*m) m = "?";
    snprintf(buf, n, "%.8s, impact %.4s", d, m);
}

/* The "# period: UNIT" comment of DIR/FILE ("mesh periods" if none). */
static void period_unit(const char *dir, const char *file, char *unit, size_t n)
{
    char p[4200], line[512];
    snprintf(unit, n, "mesh periods");
    FILE *f = fopen(pl_path(p, sizeof p, dir, file), "r");
    while (f && fgets(line, sizeof line, f) && line[0] == '#')
        if (!strncmp(line, "# period: ", 10)) {
            line[strcspn(line, "\r\n")] = '\0';
            snprintf(unit, n, "%.120s", line + 10);
            break;
        }
    if (f) fclose(f);
}

#define MAX_SEGMENTS 8

/* ----- sweep: sweep.csv ------------------------------------------------------------------ */

static int sweep_tables(FILE *f, const char *dir, char *err, size_t errlen)
{
    static const char *const need[] = {"value", "direction", "impact", "period", "tle", "disengaged_fraction",
                                       "back_contact", "motion", NULL};
    pl_csv t;
    int rc = pl_read_table(dir, "sweep.csv", 0, &t, need, err, errlen);
    if (rc) return rc;
    const double *val = pl_csv_col(&t, "value"), *per = pl_csv_col(&t, "period"), *tle = pl_csv_col(&t, "tle"),
                 *dis = pl_csv_col(&t, "disengaged_fraction"), *back = pl_csv_col(&t, "back_contact"),
                 *mot = pl_csv_col(&t, "motion");
    char key[128], unit[128];
    pl_provenance_arg(dir, "sweep.csv", "--param ", "value", key, sizeof key);
    period_unit(dir, "sweep.csv", unit, sizeof unit);
    fputs("<h2>Classification</h2>\n<p>Consecutive values of one segment with the same period and motion class "
          "are one row.</p>\n<table id=\"summary\" class=\"classification\">\n<tr><th>direction, impact</th><th>", f);
    html_in(f, "", key, " from</th><th>to</th><th>values</th><th>period (");
    html_in(f, "", unit, "; 0: none found)</th><th>motion</th><th>TLE range</th></tr>\n");
    struct {
        char name[32];
        int values, periodic, disengaged, back;
    } seg[MAX_SEGMENTS];
    int nseg = 0;
    for (size_t i = 0; i < t.nrows;) {
        char name[32], next[32];
        segment_label(&t, i, name, sizeof name);
        size_t e = i;
        double tmin = INFINITY, tmax = -INFINITY;
        for (;; ++e) {
            if (isfinite(tle[e])) tmin = fmin(tmin, tle[e]), tmax = fmax(tmax, tle[e]);
            if (e + 1 == t.nrows) break;
            segment_label(&t, e + 1, next, sizeof next);
            if (strcmp(next, name) || per[e + 1] != per[i] || mot[e + 1] != mot[i]) break;
        }
        html_in(f, "<tr><td>", name, "</td>");
        cell_num(f, val[i]);
        cell_num(f, val[e]);
        fprintf(f, "<td>%zu</td><td>%d</td><td>", e - i + 1, (int)per[i]);
        html_in(f, "", pl_csv_label(&t, "motion", mot[i]), "</td><td>");
        if (isfinite(tmin)) fprintf(f, "%.3g … %.3g", tmin, tmax);
        fputs("</td></tr>\n", f);
        int s = 0;
        while (s < nseg && strcmp(seg[s].name, name)) ++s;
        if (s == nseg && nseg < MAX_SEGMENTS) {
            snprintf(seg[s].name, sizeof seg[s].name, "%s", name);
            seg[s].values = seg[s].periodic = seg[s].disengaged = seg[s].back = 0;
            ++nseg;
        }
        for (size_t k = i; s < nseg && k <= e; ++k) {
            seg[s].values++;
            seg[s].periodic += per[k] > 0;
            seg[s].disengaged += dis[k] > 0.0;
            seg[s].back += back[k] != 0.0;
        }
        i = e + 1;
    }
    fputs("</table>\n<h2>Event counts</h2>\n<table id=\"events\">\n<tr><th>segment</th><th>values</th>"
          "<th>periodic</th><th>with disengagement</th><th>with back-side contact</th></tr>\n", f);
    for (int s = 0; s < nseg; ++s)
        fprintf(f, "<tr><td>%s</td><td>%d</td><td>%d</td><td>%d</td><td>%d</td></tr>\n", seg[s].name, seg[s].values,
                seg[s].periodic, seg[s].disengaged, seg[s].back);
    fputs("</table>\n", f);
    pl_csv_free(&t);
    return 0;
}

/* ----- response: response.csv ---------------------------------------------------------- */

/* The largest finite v[i .. e] and the value it occurs at (empty if none is finite). */
static void cell_max_at(FILE *f, const double *v, const double *val, size_t i, size_t e)
{
    size_t best = e + 1;
    for (size_t k = i; k <= e; ++k)
        if (isfinite(v[k]) && (best > e || v[k] > v[best])) best = k;
    if (best > e) fputs("<td></td>", f);
    else fprintf(f, "<td>%.6g at %.6g</td>", v[best], val[best]);
}

static int response_tables(FILE *f, const char *dir, char *err, size_t errlen)
{
    static const char *const need[] = {"value",  "direction", "impact",         "x_rms",   "F_peak",
                                       "F_mean", "dynamic_factor", "dte_rms", NULL};
    pl_csv t;
    int rc = pl_read_table(dir, "response.csv", 0, &t, need, err, errlen);
    if (rc) return rc;
    const double *val = pl_csv_col(&t, "value"), *xr = pl_csv_col(&t, "x_rms"), *fp = pl_csv_col(&t, "F_peak"),
                 *fm = pl_csv_col(&t, "F_mean"), *df = pl_csv_col(&t, "dynamic_factor"),
                 *dte = pl_csv_col(&t, "dte_rms");
    char key[128];
    pl_provenance_arg(dir, "response.csv", "--param ", "value", key, sizeof key);
    fputs("<h2>Response</h2>\n<p>One row per segment: the peaks of the curves and where they occur (values of ", f);
    pl_html(f, key);
    fputs("; x in units of D<sub>c</sub>, F dimensionless). The dynamic factor F_peak / F_mean is left empty "
          "where F_mean &le; 0.</p>\n<table id=\"summary\">\n<tr><th>direction, impact</th><th>from</th><th>to</th>"
          "<th>values</th><th>max x_rms</th><th>max dte_rms</th><th>max F_peak</th><th>max dynamic factor</th>"
          "<th>values without a dynamic factor</th></tr>\n", f);
    struct {
        char name[32];
        size_t i, e;
    } seg[MAX_SEGMENTS];
    int nseg = 0;
    for (size_t i = 0; i < t.nrows && nseg < MAX_SEGMENTS;) {
        char name[32], next[32];
        segment_label(&t, i, name, sizeof name);
        size_t e = i;
        while (e + 1 < t.nrows && (segment_label(&t, e + 1, next, sizeof next), !strcmp(next, name))) ++e;
        int blank = 0;
        for (size_t k = i; k <= e; ++k) blank += !isfinite(df[k]) || !(fm[k] > 0);
        html_in(f, "<tr><td>", name, "</td>");
        cell_num(f, val[i]);
        cell_num(f, val[e]);
        fprintf(f, "<td>%zu</td>", e - i + 1);
        cell_max_at(f, xr, val, i, e);
        cell_max_at(f, dte, val, i, e);
        cell_max_at(f, fp, val, i, e);
        cell_max_at(f, df, val, i, e);
        fprintf(f, "<td>%d</td></tr>\n", blank);
        snprintf(seg[nseg].name, sizeof seg[nseg].name, "%s", name);
        seg[nseg].i = i, seg[nseg].e = e, ++nseg;
        i = e + 1;
    }
    fputs("</table>\n", f);
    /* Hysteresis: an up and a down segment of the same impact setting that
     * disagree by more than 1 % of the curve's range at the same value. */
    fputs("<h2>Hysteresis</h2>\n<p>Values at which the up and the down sweep of the same impact setting reach "
          "different x_rms (by more than 1 % of the larger curve's range): coexisting branches.</p>\n"
          "<table id=\"events\">\n<tr><th>impact</th><th>values compared</th><th>values that differ</th>"
          "<th>from</th><th>to</th><th>largest difference of x_rms</th></tr>\n", f);
    int pairs = 0;
    for (int a = 0; a < nseg; ++a) {
        if (strncmp(seg[a].name, "up,", 3)) continue;
        for (int b = 0; b < nseg; ++b) {
            if (strncmp(seg[b].name, "down,", 5) || strcmp(strchr(seg[a].name, ','), strchr(seg[b].name, ',')))
                continue;
            double lo = INFINITY, hi = -INFINITY, span = fabs(val[seg[a].e] - val[seg[a].i]);
            pl_range_include(&lo, &hi, xr + seg[a].i, seg[a].e - seg[a].i + 1);
            pl_range_include(&lo, &hi, xr + seg[b].i, seg[b].e - seg[b].i + 1);
            size_t compared = 0, differ = 0;
            double vfrom = NAN, vto = NAN, dmax = 0;
            for (size_t k = seg[a].i; k <= seg[a].e; ++k)
                for (size_t m = seg[b].i; m <= seg[b].e; ++m) {
                    if (fabs(val[k] - val[m]) > 1e-9 * (span + fabs(val[k]))) continue;
                    ++compared;
                    double d = fabs(xr[k] - xr[m]);
                    if (d > 0.01 * (hi - lo)) {
                        ++differ;
                        vfrom = isfinite(vfrom) ? fmin(vfrom, val[k]) : val[k];
                        vto = isfinite(vto) ? fmax(vto, val[k]) : val[k];
                    }
                    dmax = fmax(dmax, d);
                }
            html_in(f, "<tr><td>", strchr(seg[a].name, ',') + 2, "");
            fprintf(f, "</td><td>%zu</td><td>%zu</td>", compared, differ);
            cell_num(f, vfrom);
            cell_num(f, vto);
            cell_num(f, dmax);
            fputs("</tr>\n", f);
            ++pairs;
        }
    }
    if (!pairs) fputs("<tr><td colspan=\"6\">no up and down sweep of the same impact setting "
                      "(response --direction both compares them)</td></tr>\n", f);
    fputs("</table>\n", f);
    pl_csv_free(&t);
    return 0;
}

/* ----- map: map.csv ------------------------------------------------------------------------ */

/* The period classes of the map figure's colour bar. */
static int period_class(double p)
{
    if (!(p >= 1)) return 0;
    if (p <= 4) return (int)p;
    return p <= 8 ? 5 : 6;
}

static size_t distinct(const double *v, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; ++i) {
        size_t j = 0;
        while (j < i && v[j] != v[i]) ++j;
        k += j == i;
    }
    return k;
}

static int map_tables(FILE *f, const char *dir, char *err, size_t errlen)
{
    static const char *const need[] = {"x_value", "y_value", "period", "tle", "disengaged_fraction", "back_contact",
                                       "motion", NULL};
    pl_csv t;
    int rc = pl_read_table(dir, "map.csv", 0, &t, need, err, errlen);
    if (rc) return rc;
    const double *xv = pl_csv_col(&t, "x_value"), *yv = pl_csv_col(&t, "y_value"), *per = pl_csv_col(&t, "period"),
                 *tle = pl_csv_col(&t, "tle"), *dis = pl_csv_col(&t, "disengaged_fraction"),
                 *back = pl_csv_col(&t, "back_contact"), *mot = pl_csv_col(&t, "motion");
    char kx[128], ky[128];
    pl_provenance_arg(dir, "map.csv", "--x ", "value", kx, sizeof kx);
    pl_provenance_arg(dir, "map.csv", "--y ", "value", ky, sizeof ky);
    double xlo = INFINITY, xhi = -INFINITY, ylo = INFINITY, yhi = -INFINITY, tlo = INFINITY, thi = -INFINITY;
    pl_range_include(&xlo, &xhi, xv, t.nrows);
    pl_range_include(&ylo, &yhi, yv, t.nrows);
    pl_range_include(&tlo, &thi, tle, t.nrows);
    size_t ndis = 0, nback = 0, classes[7] = {0};
    for (size_t i = 0; i < t.nrows; ++i) {
        ndis += dis[i] > 0;
        nback += back[i] != 0;
        classes[period_class(per[i])]++;
    }
    fputs("<h2>Summary</h2>\n<table id=\"summary\">\n<tr><th>quantity</th><th>value</th></tr>\n", f);
    html_in(f, "<tr><th>x axis</th><td>", kx, "");
    fprintf(f, ": %zu values from %.6g to %.6g</td></tr>\n<tr><th>y axis</th><td>", distinct(xv, t.nrows), xlo, xhi);
    pl_html(f, ky);
    fprintf(f, ": %zu values from %.6g to %.6g</td></tr>\n", distinct(yv, t.nrows), ylo, yhi);
    fprintf(f, "<tr><th>grid points</th><td>%zu</td></tr>\n", t.nrows);
    fprintf(f, "<tr><th>points with disengagement</th><td>%zu</td></tr>\n", ndis);
    fprintf(f, "<tr><th>points with back-side contact</th><td>%zu</td></tr>\n", nback);
    if (isfinite(tlo)) fprintf(f, "<tr><th>top Lyapunov exponent</th><td>%.3g … %.3g</td></tr>\n", tlo, thi);
    fputs("</table>\n<h2>Classes</h2>\n<table id=\"events\">\n<tr><th>class</th><th>points</th><th>share</th></tr>\n",
          f);
    static const char *const names[7] = {"period 0 (none up to output.max_period)", "period 1", "period 2",
                                         "period 3", "period 4", "period 5-8", "period 9-64"};
    for (int c = 0; c < 7; ++c)
        if (classes[c])
            fprintf(f, "<tr><td>%s</td><td>%zu</td><td>%.1f %%</td></tr>\n", names[c], classes[c],
                    100.0 * (double)classes[c] / (double)t.nrows);
    for (size_t j = 0; j < t.ncols; ++j) {
        if (strcmp(t.names[j], "motion")) continue;
        for (size_t c = 0; c < t.nlabels[j]; ++c) {
            size_t n = 0;
            for (size_t i = 0; i < t.nrows; ++i) n += mot[i] == (double)c;
            html_in(f, "<tr><td>motion: ", t.labels[j][c], "");
            fprintf(f, "</td><td>%zu</td><td>%.1f %%</td></tr>\n", n, 100.0 * (double)n / (double)t.nrows);
        }
    }
    fputs("</table>\n", f);
    pl_csv_free(&t);
    return 0;
}

/* ----- basins: basins.csv, attractors.csv ---------------------------------------------- */

static int basins_tables(FILE *f, const char *dir, char *err, size_t errlen)
{
    static const char *const need_c[] = {"x0", "v0", "attractor", "period", NULL};
    static const char *const need_a[] = {"attractor", "period", "x", "v", NULL};
    pl_csv c, a;
    int rc = pl_read_table(dir, "basins.csv", 0, &c, need_c, err, errlen);
    if (rc) return rc;
    if ((rc = pl_read_table(dir, "attractors.csv", 0, &a, need_a, err, errlen))) return pl_csv_free(&c), rc;
    const double *x0 = pl_csv_col(&c, "x0"), *v0 = pl_csv_col(&c, "v0"), *cat = pl_csv_col(&c, "attractor"),
                 *aid = pl_csv_col(&a, "attractor"), *aper = pl_csv_col(&a, "period"), *ax = pl_csv_col(&a, "x"),
                 *av = pl_csv_col(&a, "v");
    double xlo = INFINITY, xhi = -INFINITY, vlo = INFINITY, vhi = -INFINITY;
    pl_range_include(&xlo, &xhi, x0, c.nrows);
    pl_range_include(&vlo, &vhi, v0, c.nrows);
    size_t nattr = distinct(aid, a.nrows);
    fputs("<h2>Summary</h2>\n<table id=\"summary\">\n<tr><th>quantity</th><th>value</th></tr>\n", f);
    fprintf(f, "<tr><th>initial x0</th><td>%zu values from %.6g to %.6g</td></tr>\n", distinct(x0, c.nrows), xlo,
            xhi);
    fprintf(f, "<tr><th>initial v0</th><td>%zu values from %.6g to %.6g</td></tr>\n", distinct(v0, c.nrows), vlo,
            vhi);
    fprintf(f, "<tr><th>cells</th><td>%zu</td></tr>\n<tr><th>attractors</th><td>%zu</td></tr>\n</table>\n", c.nrows,
            nattr);
    fputs("<h2>Attractors</h2>\n<table id=\"events\">\n<tr><th>attractor</th><th>period (mesh periods; 0: none)</th>"
          "<th>cells</th><th>basin share</th><th>section points listed</th><th>first section point (x, v)</th></tr>\n",
          f);
    for (size_t i = 0; i < a.nrows; ++i) {
        if (i && aid[i] == aid[i - 1]) continue;
        size_t pts = 0, cells = 0;
        for (size_t k = i; k < a.nrows && aid[k] == aid[i]; ++k) ++pts;
        for (size_t k = 0; k < c.nrows; ++k) cells += cat[k] == aid[i];
        fprintf(f, "<tr><td>%.0f</td><td>%.0f</td><td>%zu</td><td>%.1f %%</td><td>%zu</td><td>(%.6g, %.6g)</td></tr>\n",
                aid[i], aper[i], cells, c.nrows ? 100.0 * (double)cells / (double)c.nrows : 0.0, pts, ax[i], av[i]);
    }
    fputs("</table>\n", f);
    pl_csv_free(&c);
    pl_csv_free(&a);
    return 0;
}

/* The run's configuration at path and the defaults (the caller frees both). */
static int load_configs(const char *path, sd_config **c, sd_config **d, char *err, size_t errlen)
{
    size_t ns;
    const sd_config_key *schema = sd_schema(&ns);
    *c = sd_config_alloc(schema, ns);
    *d = sd_config_alloc(schema, ns);
    if (*c && *d && !sd_config_load_file(*c, path, err, errlen)) return 0;
    if (!err[0]) snprintf(err, errlen, "out of memory");
    sd_config_free(*c);
    sd_config_free(*d);
    return SD_PLOT_ERR_INPUT;
}

/* Key k's value in c as a configuration file writes it (given: empty for
 * an optional key not given) and in effect (v): such a key shows its
 * schema default, so that giving that same value does not count as a change. */
static void key_value(const sd_config *c, const sd_config_key *k, char *given, char *v, size_t n)
{
    char name[2 * SD_CONFIG_NAME_MAX + 2];
    snprintf(name, sizeof name, "%s.%s", k->section, k->key);
    sd_config_value(c, name, given, n);
    snprintf(v, n, "%s", !given[0] && k->def && k->def[0] ? k->def : given);
}

/* "section.key = value" for every key of path that differs from its default. */
int pl_report_changed_keys(FILE *f, const char *path, char *err, size_t errlen)
{
    sd_config *c, *d;
    int rc = load_configs(path, &c, &d, err, errlen);
    if (rc) return rc;
    size_t ns, shown = 0;
    const sd_config_key *schema = sd_schema(&ns);
    for (size_t i = 0; i < ns; ++i) {
        char given[4200], v[4200], dv[4200];
        key_value(d, &schema[i], given, dv, sizeof dv);
        key_value(c, &schema[i], given, v, sizeof v);
        if (!strcmp(v, dv)) continue;
        html_in(f, shown++ ? ", <code>" : "<code>", schema[i].section, ".");
        html_in(f, "", schema[i].key, " = ");
        html_in(f, "", v, "</code>");
    }
    sd_config_free(c);
    sd_config_free(d);
    return 0;
}

static int parameter_table(FILE *f, const char *dir, char *err, size_t errlen)
{
    char p[4096];
    sd_config *c, *d;
    int rc = load_configs(pl_path(p, sizeof p, dir, "config.ini"), &c, &d, err, errlen);
    if (rc) return rc;
    size_t ns;
    const sd_config_key *schema = sd_schema(&ns);
    fputs("<h2>Parameters</h2>\n<p>The effective configuration of the run (config.ini); values that differ from "
          "the defaults are marked <span class=\"changed\">like this</span>.</p>\n<table id=\"parameters\">\n"
          "<tr><th>section</th><th>key</th><th>value</th><th>unit</th><th>default</th><th>meaning</th></tr>\n", f);
    for (size_t i = 0; i < ns; ++i) {
        char given[4200], v[4200], dv[4200];
        key_value(d, &schema[i], given, dv, sizeof dv);
        key_value(c, &schema[i], given, v, sizeof v);
        int changed = strcmp(v, dv) != 0;
        /* Shown as written: an optional key left out is "not given" (its
         * value may come from another key, e.g. model.omega from
         * operating.speed). */
        if (!given[0] && v[0]) snprintf(v, sizeof v, "(not given)");
        const char *cells[6] = {schema[i].section, schema[i].key, v, schema[i].unit, dv, schema[i].doc};
        fprintf(f, "<tr%s>", changed ? " class=\"changed\"" : "");
        for (int k = 0; k < 6; ++k) {
            html_in(f, "<td>", cells[k], "</td>");
        }
        fputs("</tr>\n", f);
    }
    fputs("</table>\n", f);
    sd_config_free(c);
    sd_config_free(d);
    return 0;
}

/* ----- figures ------------------------------------------------------------------------------- */

static const char *const captions[SD_PLOT_KIND_COUNT] = {
    [SD_PLOT_PHASE] = "Phase portrait (x, v) coloured by meshing state: sky blue double-pair contact, magenta "
                      "single-pair contact, grey disengaged; dashed lines at x = ±D; black dots boundary impacts, "
                      "open triangles the start of switching-impact intervals.",
    [SD_PLOT_POINCARE] = "Poincaré section Γn: the state once per mesh period over the recorded window.",
    [SD_PLOT_FORCE] = "Dynamic mesh force F against τ over the last mesh periods; shaded: switching-impact intervals.",
    [SD_PLOT_BIFURCATION] = "Bifurcation diagram: Poincaré x against the swept value; red with meshing impact, blue "
                            "without; dots sweep up, crosses sweep down. Beneath: top Lyapunov exponent when computed.",
    [SD_PLOT_SPECTRUM] = "One-sided amplitude spectra of x and F against the order of the mesh frequency.",
    [SD_PLOT_STIFFNESS] = "Mesh cycle of the configured pair: mesh stiffness, load sharing of the two tooth pairs "
                          "and the friction factors; shaded: double-pair zone.",
    [SD_PLOT_MAP] = "Period of every grid point (mesh periods; 0: none up to output.max_period).",
    [SD_PLOT_MAP_TLE] = "Top Lyapunov exponent of every grid point: blue < 0 (periodic), red > 0 (chaotic).",
    [SD_PLOT_BASINS] = "Basins of attraction: every initial state (x0, v0) coloured by the attractor it reaches; "
                       "the attractors' section points marked, the legend gives period and basin share.",
    [SD_PLOT_RESPONSE] = "Response curves against the parameter: x_rms, DTE, F_peak and the dynamic factor; red "
                         "impact on, blue off; up solid with dots, down dashed with crosses.",
    [SD_PLOT_LOADSHARING] = "Load sharing of the tooth pairs over one mesh cycle.",
    [SD_PLOT_CONTINUATION] = "Periodic orbits followed by continuation: section x against the key, stable solid, "
                             "unstable dashed, one colour per period; F fold, PD period doubling, NS Neimark-Sacker, "
                             "G grazing, E event change.",
    [SD_PLOT_CONTINUATION2] = "Bifurcation curves in two keys: fold solid, period doubling dashed, grazing dotted; "
                              "codimension-two points marked (C cusp, FF fold-flip, R1/R2 resonances, FG/PG "
                              "fold-/flip-grazing, DG degenerate and 2G double grazing, E event change)."};

int pl_report_embed_png(FILE *f, const char *id, const unsigned char *png, size_t len, const char *caption, char *err,
                        size_t errlen)
{
    char *b64 = sd_base64_encode(png, len);
    if (!b64) {
        snprintf(err, errlen, "out of memory");
        return SD_PLOT_ERR_OUTPUT;
    }
    html_in(f, "<figure id=\"fig-", id, "\"><img alt=\"");
    html_in(f, "", id, "\" src=\"data:image/png;base64,");
    fprintf(f, "%s\">\n", b64);
    html_in(f, "<figcaption>", caption, "</figcaption></figure>\n");
    free(b64);
    return 0;
}

/* The figures of a result directory, drawn now from its files. */
static int plot_figures(FILE *f, const char *dir, const int *kinds, char *err, size_t errlen)
{
    int rc = 0;
    for (const int *k = kinds; *k >= 0 && !rc; ++k) {
        if (!sd_plot_available(dir, *k)) continue;
        sd_plot_request r = sd_plot_request_default();
        r.kind = *k;
        r.dir = dir;
        unsigned char *png = NULL;
        size_t len = 0;
        if (!(rc = sd_plot_png(&r, &png, &len, err, errlen)))
            rc = pl_report_embed_png(f, sd_plot_kind_name(*k), png, len, captions[*k], err, errlen);
        free(png);
    }
    return rc;
}

/* ----- result kinds --------------------------------------------------------------------------- */

/* One kind of result directory: the file that identifies it, its tables and
 * its figures. */
typedef struct {
    const char *name;
    const char *marker;
    int (*tables)(FILE *f, const char *dir, char *err, size_t errlen);
    int figures[6]; /* plot kinds, -1 terminated */
    const sd_report_kind *app; /* an application's kind (its tables and figures), or NULL */
} report_kind;

static const report_kind kinds[] = {
    {"simulate", "summary.json", simulate_report_tables,
     {SD_PLOT_PHASE, SD_PLOT_POINCARE, SD_PLOT_FORCE, SD_PLOT_SPECTRUM, SD_PLOT_STIFFNESS, -1}, NULL},
    {"sweep", "sweep.csv", sweep_tables, {SD_PLOT_BIFURCATION, SD_PLOT_STIFFNESS, -1}, NULL},
    {"response", "response.csv", response_tables, {SD_PLOT_RESPONSE, SD_PLOT_STIFFNESS, -1}, NULL},
    {"map", "map.csv", map_tables, {SD_PLOT_MAP, SD_PLOT_MAP_TLE, SD_PLOT_STIFFNESS, -1}, NULL},
    {"basins", "basins.csv", basins_tables, {SD_PLOT_BASINS, SD_PLOT_STIFFNESS, -1}, NULL},
};
#define NKINDS (sizeof kinds / sizeof kinds[0])

int sd_report_write(const char *dir, char *err, size_t errlen) { return sd_report_write_with(dir, NULL, 0, err, errlen); }

int sd_report_write_with(const char *dir, const sd_report_kind *extra, size_t nextra, char *err, size_t errlen)
{
    err[0] = '\0';
    report_kind app = {NULL, NULL, NULL, {-1}, NULL};
    const report_kind *k = NULL;
    for (size_t i = 0; i < NKINDS && !k; ++i)
        if (pl_file_exists(dir, kinds[i].marker)) k = &kinds[i];
    for (size_t i = 0; i < nextra && !k; ++i)
        if (pl_file_exists(dir, extra[i].marker)) {
            app = (report_kind){extra[i].name, extra[i].marker, extra[i].tables, {-1}, &extra[i]};
            k = &app;
        }
    char p[4096];
    if (!k) {
        /* "expected M from K, ... or M from K)" over every kind known here */
        int at = snprintf(err, errlen, "%s: no spurdyn results found (expected ", dir);
        for (size_t i = 0; i < NKINDS + nextra; ++i) {
            const char *m = i < NKINDS ? kinds[i].marker : extra[i - NKINDS].marker;
            const char *n = i < NKINDS ? kinds[i].name : extra[i - NKINDS].name;
            const char *sep = i == 0 ? "" : i + 1 == NKINDS + nextra ? " or " : ", ";
            if (at >= 0 && (size_t)at < errlen) at += snprintf(err + at, errlen - (size_t)at, "%s%s from %s", sep, m, n);
        }
        if (at >= 0 && (size_t)at < errlen) snprintf(err + at, errlen - (size_t)at, ")");
        return SD_PLOT_ERR_INPUT;
    }
    if (!k->app && !pl_file_exists(dir, "config.ini"))
        return pl_fail(NULL, err, errlen, "%s: cannot read", pl_path(p, sizeof p, dir, "config.ini"));
    sd_outfile *out = sd_outfile_open(dir, "report.html", err, errlen);
    if (!out) return SD_PLOT_ERR_OUTPUT;
    FILE *f = sd_outfile_stream(out);
    html_in(f, "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>spurdyn report: ",
            dir, "");
    fputs("</title>\n<style>\n"
          "body{font-family:'DejaVu Sans',Verdana,sans-serif;max-width:1100px;margin:1.5em auto;padding:0 1em;"
          "color:#1a1a1a;line-height:1.4}\n"
          "h1{font-size:1.6em;margin-bottom:.2em}h2{font-size:1.25em;border-bottom:1px solid #ccc;margin-top:1.6em}\n"
          "table{border-collapse:collapse;font-size:.92em;margin:.5em 0}\n"
          "th,td{border:1px solid #ccc;padding:3px 8px;text-align:left;vertical-align:top}\n"
          "th{background:#f2f4f7}tr.changed td,span.changed{background:#fff3c4;font-weight:bold}\n"
          "tr.yes td{background:#e3f5e1}tr.partly td{background:#fdf6d8}caption{text-align:left;color:#555}\n"
          "figure{margin:1em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}\n"
          "figcaption{font-size:.9em;color:#444;margin-top:.3em}.meta{color:#555}\n"
          "</style>\n</head>\n<body>\n<h1>spurdyn report</h1>\n<p class=\"meta\">", f);
    fprintf(f, "spurdyn %s, %s results in <code>", SPURDYN_VERSION, k->name);
    html_in(f, "", dir, "</code>. The model's variables are dimensionless (README.md, &ldquo;Output files&rdquo;; "
                        "docs/MODEL.md).</p>\n");
    int rc = k->tables(f, dir, err, errlen);
    if (!rc) {
        fputs("<h2>Figures</h2>\n", f);
        rc = k->app ? k->app->figures(f, dir, err, errlen) : plot_figures(f, dir, k->figures, err, errlen);
    }
    if (!rc && !k->app) rc = parameter_table(f, dir, err, errlen);
    if (rc) {
        sd_outfile_abort(out);
        return rc;
    }
    fputs("</body>\n</html>\n", f);
    if (sd_outfile_commit(out, err, errlen)) return SD_PLOT_ERR_OUTPUT;
    return 0;
}
