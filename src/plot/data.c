/* data.c — reads spurdyn's CSV result files for the figures and the
 * report (pl_csv in plot_internal.h): '#' comment lines skipped, a header
 * row, numeric cells as doubles, text cells as per-column codes, and an
 * optional cap that keeps only the last rows (a ring buffer, so memory is
 * bounded however long the run was). */
#define _POSIX_C_SOURCE 200809L /* getline */

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_internal.h"

const char *pl_path(char *buf, size_t n, const char *dir, const char *name)
{
    size_t l = strlen(dir);
    snprintf(buf, n, "%s%s%s", dir, (l && dir[l - 1] == '/') ? "" : "/", name);
    return buf;
}

int pl_fail(pl_csv *t, char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    if (t) pl_csv_free(t);
    return SD_PLOT_ERR_INPUT;
}

void pl_csv_free(pl_csv *t)
{
    for (size_t j = 0; j < t->ncols; ++j) {
        free(t->names ? t->names[j] : NULL);
        free(t->cols ? t->cols[j] : NULL);
        if (t->labels && t->labels[j]) {
            for (size_t k = 0; k < t->nlabels[j]; ++k) free(t->labels[j][k]);
            free(t->labels[j]);
        }
    }
    free(t->names);
    free(t->cols);
    free(t->labels);
    free(t->nlabels);
    memset(t, 0, sizeof *t);
}

/* Reads one line of any length into *buf without its LF or CRLF; returns
 * its length, -1 at EOF or -2 when out of memory. */
static long read_line(FILE *f, char **buf, size_t *cap)
{
    errno = 0;
    ssize_t n = getline(buf, cap, f);
    if (n < 0) return errno == ENOMEM ? -2 : -1;
    if (n && (*buf)[n - 1] == '\n') --n;
    if (n && (*buf)[n - 1] == '\r') --n;
    (*buf)[n] = '\0';
    return (long)n;
}

static double cell_value(pl_csv *t, size_t j, const char *s, int *nomem)
{
    if (!*s) return NAN;
    char *end;
    errno = 0;
    double v = strtod(s, &end);
    if (end != s && *end == '\0') return v;
    for (size_t k = 0; k < t->nlabels[j]; ++k)
        if (!strcmp(t->labels[j][k], s)) return (double)k;
    char **nl = realloc(t->labels[j], (t->nlabels[j] + 1) * sizeof *nl);
    if (nl) t->labels[j] = nl;
    if (!nl || !(nl[t->nlabels[j]] = strdup(s))) {
        *nomem = 1;
        return NAN;
    }
    return (double)t->nlabels[j]++;
}

int pl_csv_read(const char *path, size_t max_rows, pl_csv *t, char *err, size_t errlen)
{
    memset(t, 0, sizeof *t);
    FILE *f = fopen(path, "r");
    if (!f) return pl_fail(NULL, err, errlen, "%s: cannot read: %s", path, strerror(errno));
    char *line = NULL;
    size_t cap = 0, rowcap = 0, ring = 0;
    long len, lineno = 0;
    int rc = 0, nomem = 0;
    while (!rc && !nomem && (len = read_line(f, &line, &cap)) >= 0) {
        ++lineno;
        if (line[0] == '#') {
            if (!strncmp(line, "# INCOMPLETE", 12)) t->incomplete = 1;
            continue;
        }
        if (len == 0) continue;
        if (!t->names) {
            size_t nc = 1;
            for (const char *c = line; *c; ++c) nc += *c == ',';
            t->ncols = nc;
            t->names = calloc(nc, sizeof *t->names);
            t->cols = calloc(nc, sizeof *t->cols);
            t->labels = calloc(nc, sizeof *t->labels);
            t->nlabels = calloc(nc, sizeof *t->nlabels);
            nomem = !t->names || !t->cols || !t->labels || !t->nlabels;
            char *p = line;
            for (size_t j = 0; j < nc && !nomem; ++j) {
                char *q = strchr(p, ',');
                if (q) *q = '\0';
                nomem = !(t->names[j] = strdup(p));
                p = q ? q + 1 : p + strlen(p);
            }
            continue;
        }
        size_t slot;
        if (max_rows && t->nrows >= max_rows) {
            slot = ring;
            ring = (ring + 1) % max_rows;
        } else {
            if (t->nrows == rowcap) {
                size_t nc = rowcap ? 2 * rowcap : 1024;
                if (max_rows && nc > max_rows) nc = max_rows;
                for (size_t j = 0; j < t->ncols && !nomem; ++j) {
                    double *nb = realloc(t->cols[j], nc * sizeof *nb);
                    if (nb) t->cols[j] = nb;
                    nomem = !nb;
                }
                if (nomem) continue;
                rowcap = nc;
            }
            slot = t->nrows++;
        }
        char *p = line;
        size_t j = 0;
        for (; j < t->ncols; ++j) {
            char *q = strchr(p, ',');
            if (q) *q = '\0';
            else if (j + 1 < t->ncols) break;
            t->cols[j][slot] = cell_value(t, j, p, &nomem);
            if (!q) {
                ++j;
                break;
            }
            p = q + 1;
        }
        if (j != t->ncols)
            rc = pl_fail(NULL, err, errlen, "%s:%ld: %zu fields (the header has %zu)", path, lineno, j, t->ncols);
    }
    if (len == -2) nomem = 1;
    free(line);
    fclose(f);
    if (!rc && nomem) rc = pl_fail(NULL, err, errlen, "%s: out of memory", path);
    if (!rc && !t->names) rc = pl_fail(NULL, err, errlen, "%s: no header row", path);
    if (!rc && ring) {
        /* oldest row first: rotate the ring left by `ring` */
        double *tmp = malloc(ring * sizeof *tmp);
        if (!tmp) rc = pl_fail(NULL, err, errlen, "%s: out of memory", path);
        for (size_t c = 0; tmp && c < t->ncols; ++c) {
            double *col = t->cols[c];
            memcpy(tmp, col, ring * sizeof *tmp);
            memmove(col, col + ring, (t->nrows - ring) * sizeof *col);
            memcpy(col + t->nrows - ring, tmp, ring * sizeof *tmp);
        }
        free(tmp);
    }
    if (rc) pl_csv_free(t);
    return rc;
}

/* Index of the named column, ncols if absent. */
static size_t col_index(const pl_csv *t, const char *name)
{
    size_t j = 0;
    while (j < t->ncols && strcmp(t->names[j], name)) ++j;
    return j;
}

void pl_csv_scale(pl_csv *t, const char *name, double k)
{
    double *c = pl_csv_col_rw(t, name);
    for (size_t i = 0; c && i < t->nrows; ++i) c[i] *= k;
}

double *pl_csv_col_rw(pl_csv *t, const char *name)
{
    size_t j = col_index(t, name);
    return j < t->ncols ? t->cols[j] : NULL;
}

const double *pl_csv_col(const pl_csv *t, const char *name) { return pl_csv_col_rw((pl_csv *)t, name); }

int pl_csv_code(const pl_csv *t, const char *name, const char *label)
{
    size_t j = col_index(t, name);
    for (size_t k = 0; j < t->ncols && k < t->nlabels[j]; ++k)
        if (!strcmp(t->labels[j][k], label)) return (int)k;
    return -1;
}

const char *pl_csv_label(const pl_csv *t, const char *name, double code)
{
    size_t j = col_index(t, name);
    int ok = j < t->ncols && isfinite(code) && code >= 0 && (size_t)code < t->nlabels[j];
    return ok ? t->labels[j][(size_t)code] : "";
}

/* Does DIR/map.csv have a filled tle column (map --tle)? */
int pl_map_has_tle(const char *dir)
{
    char p[4096], err[256];
    pl_csv t;
    if (pl_csv_read(pl_path(p, sizeof p, dir, "map.csv"), 0, &t, err, sizeof err)) return 0;
    const double *tle = pl_csv_col(&t, "tle");
    int found = 0;
    for (size_t i = 0; tle && i < t.nrows && !found; ++i) found = isfinite(tle[i]);
    pl_csv_free(&t);
    return found;
}
