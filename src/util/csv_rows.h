/* csv_rows.h — the reader of the two-column numeric CSV files that describe
 * a quantity over the mesh cycle (stiffness and STE tables). It owns the
 * file-level rules (text only, bounded lines, '#' comments, blank lines,
 * one optional header before the first row, "a, b" rows with an optional
 * trailing empty field) and names FILE:LINE in every message; the callers
 * check the values. */
#ifndef SPURDYN_CSV_ROWS_H
#define SPURDYN_CSV_ROWS_H

#include <stddef.h>

typedef struct {
    const char *path;    /* the file read, for messages */
    size_t n;
    double *a, *b;       /* the two columns */
    size_t *line;        /* line number of each row, for messages */
    size_t lines;        /* lines read in all */
} sd_csv_rows;

/* Reads path; cols names the columns in messages (e.g. "s, k"). Returns 0,
 * or nonzero with "FILE:LINE: ..." (or "FILE: ...") in err; rows is then
 * empty. */
int sd_csv_rows_read(const char *path, const char *cols, sd_csv_rows *rows, char *err, size_t errlen);
void sd_csv_rows_free(sd_csv_rows *rows);

/* The checks every table over one mesh cycle shares, each 0 or nonzero
 * with "FILE:LINE: ..." in err: at least two rows (v names the value in
 * 's,v'), row i's phase in [0, 1], the first phase 0 and the last 1. */
int sd_csv_rows_enough(const sd_csv_rows *r, const char *v, char *err, size_t errlen);
int sd_csv_rows_phase(const sd_csv_rows *r, size_t i, char *err, size_t errlen);
int sd_csv_rows_ends(const sd_csv_rows *r, char *err, size_t errlen);

#endif
