/* csv_rows.c — two-column numeric CSV reader shared by the mesh-cycle
 * tables (see csv_rows.h for the rules). */
#include "csv_rows.h"

#include "err.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Parses "a, b" with optional spaces; returns 0 on success. */
static int parse_row(const char *line, double *a, double *b)
{
    char *end;
    errno = 0;
    *a = strtod(line, &end);
    if (end == line || errno) return 1;
    while (isspace((unsigned char)*end)) ++end;
    if (*end != ',') return 1;
    const char *q = end + 1;
    *b = strtod(q, &end);
    if (end == q || errno) return 1;
    while (isspace((unsigned char)*end)) ++end;
    /* allow one trailing empty field ("0.5, 1e8,") from spreadsheets; the
     * caller has cut the line's trailing space */
    if (*end == ',') ++end;
    return *end != '\0';
}

/* Reads one line into buf (without its end: LF or CRLF). Returns LINE_OK,
 * LINE_TOO_LONG, LINE_NOT_TEXT (a NUL or other control byte: the reader
 * stops at the first one, so /dev/zero or a binary file ends at once), or
 * 0 at end of file. */
enum { LINE_OK = 1, LINE_TOO_LONG = 2, LINE_NOT_TEXT = 3 };
static int read_text_line(FILE *f, char *buf, size_t size)
{
    size_t n = 0;
    int ch = getc(f);
    if (ch == EOF) return 0;
    for (; ch != EOF && ch != '\n'; ch = getc(f)) {
        if (ch == '\r') {
            int next = getc(f);
            if (next == '\n' || next == EOF) break;
            return LINE_NOT_TEXT;
        }
        if ((ch < 0x20 && ch != '\t') || ch == 0x7f) return LINE_NOT_TEXT;
        if (n + 2 >= size) return LINE_TOO_LONG;
        buf[n++] = (char)ch;
    }
    buf[n] = '\0';
    return LINE_OK;
}

static int grow(sd_csv_rows *r, size_t *cap)
{
    if (r->n < *cap) return 0;
    size_t nc = *cap ? 2 * *cap : 64;
    double *a = realloc(r->a, nc * sizeof *a);
    if (!a) return 1;
    r->a = a;
    double *b = realloc(r->b, nc * sizeof *b);
    if (!b) return 1;
    r->b = b;
    size_t *l = realloc(r->line, nc * sizeof *l);
    if (!l) return 1;
    r->line = l;
    *cap = nc;
    return 0;
}

void sd_csv_rows_free(sd_csv_rows *rows)
{
    if (!rows) return;
    free(rows->a);
    free(rows->b);
    free(rows->line);
    memset(rows, 0, sizeof *rows);
}

/* The rows of the open file f; nonzero with the message in err. */
static int read_rows(FILE *f, const char *path, const char *cols, sd_csv_rows *rows, char *err, size_t errlen)
{
    char line[1024];
    size_t lineno = 0, cap = 0;
    int header_seen = 0, status;
    while ((status = read_text_line(f, line, sizeof line)) > 0) {
        ++lineno;
        if (status == LINE_TOO_LONG)
            return sd_err(err, errlen, "%s:%zu: line too long (allowed: %zu bytes)", path, lineno, sizeof line - 2);
        if (status == LINE_NOT_TEXT)
            return sd_err(err, errlen, "%s:%zu: not a text file (allowed: a CSV of numbers)", path, lineno);
        size_t len = strlen(line);
        while (len && isspace((unsigned char)line[len - 1])) line[--len] = '\0';
        char *p = line;
        while (isspace((unsigned char)*p)) ++p;
        if (*p == '\0' || *p == '#') continue;
        double a, b;
        if (parse_row(p, &a, &b)) {
            if (rows->n == 0 && !header_seen && !isdigit((unsigned char)*p) && *p != '.' && *p != '-' && *p != '+') {
                header_seen = 1; /* a header is only allowed before the first row */
                continue;
            }
            return sd_err(err, errlen, "%s:%zu: expected two numbers '%s', got \"%.40s\"", path, lineno, cols, p);
        }
        if (grow(rows, &cap)) return sd_err(err, errlen, "%s: out of memory", path);
        rows->a[rows->n] = a;
        rows->b[rows->n] = b;
        rows->line[rows->n] = lineno;
        rows->n++;
    }
    if (ferror(f)) return sd_err(err, errlen, "%s: read error", path);
    rows->lines = lineno;
    return 0;
}

int sd_csv_rows_read(const char *path, const char *cols, sd_csv_rows *rows, char *err, size_t errlen)
{
    memset(rows, 0, sizeof *rows);
    rows->path = path;
    FILE *f = fopen(path, "r");
    if (!f) return sd_err(err, errlen, "%s: cannot open: %s", path, strerror(errno));
    int rc = read_rows(f, path, cols, rows, err, errlen);
    fclose(f);
    if (rc) sd_csv_rows_free(rows);
    return rc;
}

int sd_csv_rows_enough(const sd_csv_rows *r, const char *v, char *err, size_t errlen)
{
    if (r->n >= 2) return 0;
    /* An empty file has no line to point at: name the file alone. */
    if (r->lines)
        return sd_err(err, errlen, "%s:%zu: need at least two data rows, found %zu (allowed: rows 's,%s' with s from 0 to 1)",
                      r->path, r->lines, r->n, v);
    return sd_err(err, errlen, "%s: empty file: need at least two data rows (allowed: rows 's,%s' with s from 0 to 1)",
                  r->path, v);
}

int sd_csv_rows_phase(const sd_csv_rows *r, size_t i, char *err, size_t errlen)
{
    double s = r->a[i];
    if (isfinite(s) && s >= 0.0 && s <= 1.0) return 0;
    return sd_err(err, errlen, "%s:%zu: phase s = %g outside [0, 1]", r->path, r->line[i], s);
}

int sd_csv_rows_ends(const sd_csv_rows *r, char *err, size_t errlen)
{
    if (r->a[0] != 0.0) return sd_err(err, errlen, "%s:%zu: first phase is %g, must be 0", r->path, r->line[0], r->a[0]);
    if (r->a[r->n - 1] != 1.0)
        return sd_err(err, errlen, "%s:%zu: last phase is %g, must be 1", r->path, r->line[r->n - 1], r->a[r->n - 1]);
    return 0;
}
