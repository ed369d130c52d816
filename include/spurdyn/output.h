/* spurdyn/output.h — output files that are never left half-written: each is
 * written under a temporary name in its directory and renamed into place
 * only after every byte reached the disk without error. Also the
 * provenance header (version and full effective configuration) that every
 * output file carries. */
#ifndef SPURDYN_OUTPUT_H
#define SPURDYN_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

#include "spurdyn/config.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sd_outfile sd_outfile;

/* Opens DIR/NAME for writing through a temporary file. NULL with a
 * message in err (naming the path) on failure. */
sd_outfile *sd_outfile_open(const char *dir, const char *name, char *err, size_t errlen);
FILE *sd_outfile_stream(sd_outfile *f);
/* Flushes, checks every write, syncs and renames into place; frees f.
 * Returns 0, or SD_ERR_IO with a message in err (the temporary is removed). */
int sd_outfile_commit(sd_outfile *f, char *err, size_t errlen);
/* Discards the temporary file; frees f. */
void sd_outfile_abort(sd_outfile *f);

/* The effective configuration as INI text (malloc'd; caller frees). */
char *sd_config_text(const sd_config *c, int with_comments);

/* Writes "# spurdyn VERSION COMMAND" and the configuration, every line
 * prefixed with "# ", to out. */
void sd_write_provenance(FILE *out, const char *command, const char *config_text);

/* Writes s as a JSON string literal (quotes included). */
void sd_json_string(FILE *out, const char *s);
/* Writes v as a JSON number with that many significant digits, or null
 * when it is not finite (JSON has no NaN or infinity). */
void sd_json_number(FILE *out, double v, int digits);

/* A monotonic clock in seconds: wall times of runs, sync intervals. */
double sd_monotonic_seconds(void);

/* Creates directory dir (and parents) if missing; error if a path
 * component exists and is not a directory (SD_ERR_IO, err names it). */
int sd_make_dir(const char *dir, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
