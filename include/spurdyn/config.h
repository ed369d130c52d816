/* spurdyn/config.h — schema-driven run configuration: INI files plus
 * command-line "--set section.key=value" overrides, with one-line error
 * messages that name the file, line and key.
 *
 * The caller describes every accepted key in a static const schema (an
 * array of sd_config_key). An sd_config holds one typed value per schema
 * key, starting at the defaults; files and --set assignments replace them
 * after the same validation. Nothing here has global state: every sd_config
 * is independent and may be used from its own thread.
 *
 *   static const sd_config_key schema[] = {
 *     { "model", "omega", SD_CFG_DOUBLE, "100", .min = 0,
 *       .flags = SD_CFG_MIN_OPEN, .unit = "rad/s", .doc = "Pinion speed" },
 *     { "solver", "method", SD_CFG_ENUM, "rk45", .choices = "rk45|newmark" },
 *     { "stiffness", "table", SD_CFG_STRING, "", .flags = SD_CFG_PATH },
 *   };
 *   sd_config *c = sd_config_alloc(schema, sizeof schema / sizeof *schema);
 *   if (sd_config_load_file(c, "run.ini", err, sizeof err)
 *       || sd_config_set(c, "model.omega=250", err, sizeof err)) {
 *       fprintf(stderr, "%s\n", err);  // e.g. "run.ini:12: model.omega: ..."
 *       ...
 *   }
 *   double w = sd_config_get_double(c, "model.omega");
 *
 * File syntax (parsed by libinih, see src/config/config.c for the exact rules):
 *   [section]            section header; every key must be under one
 *   key = value          also "key: value"; whitespace around both trimmed
 *   ; comment  # comment whole-line comments; also inline after whitespace
 *                        ("omega = 5  ; rad/s")
 * Leading whitespace is insignificant and there are no multi-line values:
 * an indented line is an ordinary line, never a continuation. Lines may hold
 * up to SD_CONFIG_LINE_MAX bytes (excluding the newline); LF or CRLF line
 * ends; one UTF-8 byte-order mark at the start is skipped; NUL and other
 * control bytes (except TAB) make the file "not a text file". Each key may
 * appear once per file; a later file or --set overrides an earlier one.
 *
 * Values:
 *   SD_CFG_DOUBLE  strtod syntax in the C locale whatever the process locale;
 *                  the whole value must be the number ("1.2x" is rejected);
 *                  nan, inf and overflow are rejected.
 *   SD_CFG_INT     decimal integer (long), optional sign; "2.5" or "1e3" are
 *                  rejected as not integers.
 *   SD_CFG_BOOL    true/false, on/off, yes/no, 1/0 (lower case).
 *   SD_CFG_ENUM    one of the '|'-separated choices, case-sensitive.
 *   SD_CFG_STRING  text; it may not start with ';' or '#', nor contain ';'
 *                  or '#' after whitespace (those would read back as a
 *                  comment), nor control characters.
 * Bounds apply to DOUBLE and INT only and are given by min/max plus flags.
 *
 * A STRING key with SD_CFG_PATH holds a file path. A relative path read from
 * a file is relative to that file's directory; from --set or a default it is
 * relative to the working directory. Either way it is stored, returned and
 * written as an absolute path (lexically joined with getcwd(), no symlink
 * or ".." resolution, the file need not exist), so a written configuration
 * means the same wherever it is later read from. "" stays "" (no file).
 *
 * Errors: every function that can fail returns 0 or an sd_config_status,
 * and, if err is not NULL and errlen > 0, writes one line (no newline,
 * truncated to errlen) to err; on success err is set to "". Formats:
 *   FILE: cannot read: <strerror>
 *   FILE:LINE: what is wrong                  (line-level problems)
 *   FILE:LINE: [section]: what is wrong       (section headers)
 *   FILE:LINE: section.key: what is wrong (allowed: ...)
 *   --set section.key=value: what is wrong (allowed: ...)
 * A failed load or set leaves the configuration unchanged.
 *
 * Programming errors — a name passed to a getter, sd_config_origin or
 * sd_config_error that is not "section.key" of the schema, or a getter of
 * the wrong type — print a message to stderr and abort().
 */
#ifndef SPURDYN_CONFIG_H
#define SPURDYN_CONFIG_H

#include <stddef.h>
#include <stdio.h>

#include "spurdyn/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Longest accepted line of a configuration file, in bytes, newline
 * excluded. */
#define SD_CONFIG_LINE_MAX 4096
/* Longest section or key name in a schema (libinih keeps 49 bytes of a
 * section name). */
#define SD_CONFIG_NAME_MAX 48

typedef enum sd_config_type {
    SD_CFG_DOUBLE = 1,
    SD_CFG_INT,
    SD_CFG_BOOL,
    SD_CFG_ENUM,
    SD_CFG_STRING
} sd_config_type;

/* sd_config_key.flags */
enum {
    SD_CFG_MIN      = 1u << 0, /* value >= min */
    SD_CFG_MIN_OPEN = 1u << 1, /* value >  min */
    SD_CFG_MAX      = 1u << 2, /* value <= max */
    SD_CFG_MAX_OPEN = 1u << 3, /* value <  max */
    SD_CFG_PATH     = 1u << 4, /* STRING holding a file path (see above) */
    SD_CFG_OPTIONAL = 1u << 5  /* DOUBLE that may be left "not given" (below) */
};

/* One schema entry. Give the first four members positionally and the rest
 * by designator (".min = 0, .flags = ..., .doc = ..."): omitted members are
 * 0/NULL = unbounded, no unit, no doc. An entry with no designator at all
 * trips gcc's -Wmissing-field-initializers (-Wextra), so give each a .doc. */
typedef struct sd_config_key {
    const char *section;    /* [A-Za-z0-9_-], 1..SD_CONFIG_NAME_MAX bytes */
    const char *key;        /* same rule */
    sd_config_type type;
    const char *def;        /* default, as text in file syntax ("" allowed
                               for STRING) */
    double min, max;        /* bounds, used only with the flags below */
    unsigned flags;         /* SD_CFG_MIN | SD_CFG_MAX_OPEN | SD_CFG_PATH ... */
    const char *choices;    /* ENUM only: "rk45|newmark|euler" */
    const char *unit;       /* "rad/s", or NULL/"" if dimensionless */
    const char *doc;        /* one line, or NULL */
} sd_config_key;

/* Return codes: SD_CFG_OK or one of the SD_CFG_ERR_* of spurdyn/status.h,
 * all bad input (a CLI exits 2 on any of them). */
enum { SD_CFG_OK = SD_OK };
typedef sd_status sd_config_status;

typedef struct sd_config sd_config;

/* Checks a schema: names, types, flags, bounds, choices, no duplicate
 * section.key, and every default valid for its own key. Returns 0 or
 * SD_CFG_ERR_SCHEMA with e.g. "schema[3] model.omega: default '0': out of
 * range '0' (allowed: real > 0)". Use it in the schema's own test. */
int sd_config_schema_check(const sd_config_key *schema, size_t n,
                           char *err, size_t errlen);

/* A configuration with every key at its default. The schema must outlive
 * the configuration (normally it is static const). Returns NULL if the
 * schema fails sd_config_schema_check or memory runs out. */
sd_config *sd_config_alloc(const sd_config_key *schema, size_t n);
void sd_config_free(sd_config *c);
/* An independent copy of c: every value with its origin (default, FILE:LINE
 * or --set), so messages about the copy name the same places. NULL when
 * memory runs out. */
sd_config *sd_config_copy(const sd_config *c);

/* Reads an INI file and applies its values (see the syntax above). Stops at
 * the first error, leaving c unchanged. An empty file is fine. */
int sd_config_load_file(sd_config *c, const char *path, char *err, size_t errlen);
/* The same for INI text held in memory; name stands for the file in
 * messages and relative paths in it are relative to the working
 * directory. */
int sd_config_load_text(sd_config *c, const char *name, const char *text, char *err, size_t errlen);

/* Applies one "section.key=value" assignment (whitespace around the key and
 * the value is trimmed; the value may be empty for STRING keys). */
int sd_config_set(sd_config *c, const char *assignment, char *err, size_t errlen);

/* Typed getters by "section.key". get_bool returns 0 or 1; get_enum the
 * 0-based index of the choice in the schema's list; get_string a string
 * owned by c, valid until that key is next changed or c is freed. */
double sd_config_get_double(const sd_config *c, const char *name);
long sd_config_get_int(const sd_config *c, const char *name);
int sd_config_get_bool(const sd_config *c, const char *name);
int sd_config_get_enum(const sd_config *c, const char *name);
const char *sd_config_get_string(const sd_config *c, const char *name);

/* An SD_CFG_OPTIONAL key starts "not given"; an empty value ("key =" in a
 * file, --set section.key=) makes it not given again, and sd_config_write
 * writes it so. While not given, get_double returns the schema default
 * (its fallback) or NaN when the default is "". Derived settings use this:
 * a value that another key determines is not written back as if typed.
 * sd_config_given: 1 if the key holds a value from a file or --set (for
 * an optional key: a non-empty one). */
int sd_config_given(const sd_config *c, const char *name);
/* 1 if the value of "section.key" equals its schema default (a not-given
 * optional key counts as at its default), whatever its origin: a written
 * configuration read back compares the same. */
int sd_config_at_default(const sd_config *c, const char *name);

/* Where the current value of "section.key" came from, written to buf and
 * returned: "default", "FILE:LINE" (the path as passed to load_file), or
 * "--set". */
const char *sd_config_origin(const sd_config *c, const char *name, char *buf, size_t n);

/* The value of "section.key" as sd_config_write writes it (an optional key
 * not given: empty), written to buf and returned. */
const char *sd_config_value(const sd_config *c, const char *name, char *buf, size_t n);

/* Formats a message about "section.key" (for validation done elsewhere,
 * e.g. across fields) with the prefix its origin calls for:
 *   FILE:LINE: section.key: <fmt...>
 *   --set section.key=<value as typed>: <fmt...>
 *   section.key (default): <fmt...>
 * Always returns SD_CFG_ERR_INVALID so callers can "return sd_config_error(...)". */
int sd_config_error(const sd_config *c, const char *name, char *err, size_t errlen,
                    const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* The "allowed: ..." text of a key without the "allowed: " (e.g. "real > 0",
 * "integer in [1, 1000000]", "rk45|newmark"), written to buf and returned. */
const char *sd_config_allowed(const sd_config *c, const char *name, char *buf, size_t n);

/* Writes a complete INI file holding every key, sections in order of first
 * appearance in the schema, values in a form that reads back bit-identical
 * (doubles as the shortest of %.15g/%.16g/%.17g that round-trips). With
 * with_comments, each key is preceded by
 *   # doc [unit] (allowed: ...) default: ...
 * Returns 0 or SD_CFG_ERR_WRITE if out reports an error. */
int sd_config_write(const sd_config *c, FILE *out, int with_comments);

#ifdef __cplusplus
}
#endif
#endif
