/* config.c — the schema-driven configuration of spurdyn/config.h: typed
 * values with origins, INI loading through libinih, --set overrides,
 * messages and writing back.
 *
 * How the file is fed to libinih. Debian's libinih is built with 200-byte
 * lines, no line numbers in the handler, no callback on section headers and
 * Python-style continuation lines, so ini_parse_stream gets our own reader
 * (one call per physical line, which is also how inih counts lines; the
 * handler runs before the next reader call, so ctx->lineno is always the
 * line of the key being handled). The reader
 *   - reads the whole line into its own SD_CONFIG_LINE_MAX buffer and
 *     rejects over-long lines and control bytes;
 *   - strips leading whitespace (so inih never sees a continuation line)
 *     and inline comments (';' or '#' after whitespace) and trailing
 *     whitespace, so inih's own comment rules never fire and '#' works
 *     inline as well as ';';
 *   - checks [section] headers itself, because that is the only place the
 *     header's line number is known;
 *   - notices when inih did not call the handler for a key line, which is
 *     how inih reports a malformed line, and reports it with its text.
 * A key line that does not fit inih's buffer is handed over truncated; the
 * handler then recovers the value from our copy of the line at the same
 * offset (inih parses in place, so value - buffer start is that offset).
 *
 * Values are parsed with the C locale selected per thread (uselocale), so
 * "1.5" means 1.5 whatever setlocale() the program did.
 */
#define _POSIX_C_SOURCE 200809L

#include "spurdyn/config.h"

#include <ini.h>

#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---------------------------------------------------------------- types */

enum origin { ORIGIN_DEFAULT, ORIGIN_FILE, ORIGIN_SET };

typedef union {
    double d;
    long i;
    int b;
    int e;
} scalar;

typedef struct {
    scalar v;
    char *s;           /* STRING: owned */
    enum origin origin;
    size_t file;       /* ORIGIN_FILE: index into sd_config.files */
    long line;
    char *set_text;    /* ORIGIN_SET: the value as typed, for messages */
} slot;

struct sd_config {
    const sd_config_key *schema;
    size_t n;
    slot *slots;
    /* "section.key" -> schema index + 1 (0: empty), open addressing by
     * name_hash: the getters' look-up without a scan of the schema. */
    uint32_t *index;
    size_t index_mask;
    char **files;      /* every file loaded, so origins can name them */
    size_t nfiles;
    locale_t c_locale;
};

/* Where an assignment comes from; decides message prefixes and how
 * relative paths are resolved. */
typedef struct {
    enum origin kind;
    const char *file;   /* FILE: path as given */
    long line;
    const char *assign; /* SET: the whole assignment as typed */
} source;

/* A bounded message under construction in the caller's buffer. Overflow
 * truncates silently: messages are for humans and errlen is their choice. */
typedef struct {
    char *p;
    size_t cap, len;
} sbuf;

/* ------------------------------------------------------------- messages */

static sbuf sb_make(char *p, size_t cap)
{
    sbuf b = { p, p ? cap : 0, 0 };
    if (b.cap)
        b.p[0] = '\0';
    return b;
}

static void sb_vprintf(sbuf *b, const char *fmt, va_list ap)
{
    if (b->len + 1 >= b->cap)
        return;
    int k = vsnprintf(b->p + b->len, b->cap - b->len, fmt, ap);
    if (k > 0)
        b->len = (size_t)k >= b->cap - b->len ? b->cap - 1 : b->len + (size_t)k;
}

#if defined(__GNUC__)
__attribute__((format(printf, 2, 3)))
#endif
static void sb_printf(sbuf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(b, fmt, ap);
    va_end(ap);
}

/* User text inside messages: clipped and made single-line even if it came
 * from argv; quoted unless bare. */
static void sb_clip(sbuf *b, const char *text, size_t len, int bare)
{
    enum { CLIP = 64 };
    char tmp[CLIP + 4];
    size_t k = 0;
    for (; k < len && k < CLIP; ++k) {
        unsigned char ch = (unsigned char)text[k];
        tmp[k] = (ch < 0x20 || ch == 0x7f) ? '?' : (char)ch;
    }
    tmp[k] = '\0';
    sb_printf(b, bare ? "%s%s" : "'%s%s'", tmp, len > CLIP ? "..." : "");
}

static void sb_echo(sbuf *b, const char *text, size_t len) { sb_clip(b, text, len, 0); }

static void sb_echo_str(sbuf *b, const char *text) { sb_echo(b, text, strlen(text)); }

/* Appends the reason and returns rc, so a check fails in one statement. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static int sb_fail(sbuf *b, int rc, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(b, fmt, ap);
    va_end(ap);
    return rc;
}

/* Drops what was appended after mark (a prefix kept only for a failure). */
static void sb_truncate(sbuf *b, size_t mark)
{
    b->len = mark;
    if (b->cap)
        b->p[mark] = '\0';
}

/* Shortest of %.15g..%.17g that reads back as x: exact round trips
 * without printing 0.1 as 0.10000000000000001. */
static void fmt_double(locale_t loc, double x, char *buf, size_t n)
{
    locale_t old = uselocale(loc);
    for (int prec = 15; prec <= 17; ++prec) {
        snprintf(buf, n, "%.*g", prec, x);
        if (strtod(buf, NULL) == x)
            break;
    }
    uselocale(old);
}

/* ------------------------------------------------------------ utilities */

static int is_blank(int ch) { return ch == ' ' || ch == '\t'; }

static const char *lskip(const char *s)
{
    while (is_blank((unsigned char)*s))
        ++s;
    return s;
}

static size_t rtrim_len(const char *s, size_t len)
{
    while (len > 0 && is_blank((unsigned char)s[len - 1]))
        --len;
    return len;
}

static char *dup_range(const char *s, size_t len)
{
    char *p = malloc(len + 1);
    if (p) {
        memcpy(p, s, len);
        p[len] = '\0';
    }
    return p;
}

static char *dup_str(const char *s) { return dup_range(s, strlen(s)); }

/* Optimal string alignment distance (edit distance with transpositions),
 * capped: only used to suggest a near miss, so long names just opt out. */
static size_t edit_distance(const char *a, const char *b)
{
    enum { M = 64 };
    size_t la = strlen(a), lb = strlen(b);
    if (la >= M || lb >= M)
        return SIZE_MAX;
    unsigned char d[M + 1][M + 1];
    for (size_t i = 0; i <= la; ++i)
        d[i][0] = (unsigned char)i;
    for (size_t j = 0; j <= lb; ++j)
        d[0][j] = (unsigned char)j;
    for (size_t i = 1; i <= la; ++i) {
        for (size_t j = 1; j <= lb; ++j) {
            unsigned cost = a[i - 1] != b[j - 1];
            unsigned v = d[i - 1][j] + 1u;
            if (d[i][j - 1] + 1u < v)
                v = d[i][j - 1] + 1u;
            if (d[i - 1][j - 1] + cost < v)
                v = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]
                && d[i - 2][j - 2] + 1u < v)
                v = d[i - 2][j - 2] + 1u;
            d[i][j] = (unsigned char)v;
        }
    }
    return d[la][lb];
}

/* ----------------------------------------------------------- the schema */

static int section_seen_before(const sd_config_key *schema, size_t i)
{
    /* A section's keys are mostly adjacent: the previous key answers at
     * once, and writing a configuration asks for every key (a full scan
     * each time made half of the fuzzer's time, bench/FUZZ.md). */
    if (i > 0 && strcmp(schema[i - 1].section, schema[i].section) == 0)
        return 1;
    for (size_t j = 0; j + 1 < i; ++j)
        if (strcmp(schema[j].section, schema[i].section) == 0)
            return 1;
    return 0;
}

static long find_key(const sd_config_key *schema, size_t n, const char *section,
                     const char *key)
{
    for (size_t i = 0; i < n; ++i)
        if (strcmp(schema[i].section, section) == 0 && strcmp(schema[i].key, key) == 0)
            return (long)i;
    return -1;
}

static int section_known(const sd_config_key *schema, size_t n, const char *section)
{
    for (size_t i = 0; i < n; ++i)
        if (strcmp(schema[i].section, section) == 0)
            return 1;
    return 0;
}

/* Entry i's name in the list of the sections (section NULL: each once) or
 * of one section's keys; NULL if it is not in that list. */
static const char *listed_name(const sd_config_key *schema, size_t i, const char *section)
{
    if (!section)
        return section_seen_before(schema, i) ? NULL : schema[i].section;
    return strcmp(schema[i].section, section) == 0 ? schema[i].key : NULL;
}

/* ", it belongs in [S]": right key, wrong section is a common slip worth naming. */
static void sb_belongs(sbuf *b, const sd_config_key *schema, size_t n, const char *key)
{
    for (size_t i = 0; i < n; ++i) {
        if (strcmp(schema[i].key, key) == 0) {
            sb_printf(b, ", it belongs in [%s]", schema[i].section);
            return;
        }
    }
}

/* "unknown section, did you mean [model]? (allowed: model, solver)" for a
 * section (section NULL), "unknown key, did you mean 'omega'? (allowed:
 * omega, load)" for a key of section. */
static void msg_unknown_in(sbuf *b, const sd_config_key *schema, size_t n, const char *section,
                           const char *want)
{
    /* The nearest name, if within 2 edits and fewer edits than its own length
     * (so "x" is never "close" to "y"). */
    const char *best = NULL;
    size_t dist = SIZE_MAX;
    for (size_t i = 0; i < n; ++i) {
        const char *cand = listed_name(schema, i, section);
        size_t d = cand ? edit_distance(want, cand) : SIZE_MAX;
        if (d <= 2 && d < strlen(cand) && d < dist) {
            best = cand;
            dist = d;
        }
    }
    sb_printf(b, section ? "unknown key" : "unknown section");
    if (best)
        sb_printf(b, section ? ", did you mean '%s'?" : ", did you mean [%s]?", best);
    else if (section)
        sb_belongs(b, schema, n, want);
    sb_printf(b, " (allowed: ");
    const char *sep = "";
    for (size_t i = 0; i < n; ++i) {
        const char *name = listed_name(schema, i, section);
        if (name) {
            sb_printf(b, "%s%s", sep, name);
            sep = ", ";
        }
    }
    sb_printf(b, ")");
}

/* section.key is not in the schema: the message for the unknown section,
 * or else the unknown key, and its status. */
static int msg_unknown(sbuf *b, const sd_config_key *schema, size_t n, const char *section, const char *key)
{
    if (!section_known(schema, n, section)) {
        msg_unknown_in(b, schema, n, NULL, section);
        return SD_CFG_ERR_UNKNOWN_SECTION;
    }
    msg_unknown_in(b, schema, n, section, key);
    return SD_CFG_ERR_UNKNOWN_KEY;
}

static int valid_name(const char *s)
{
    size_t len = 0;
    for (; s[len]; ++len) {
        unsigned char ch = (unsigned char)s[len];
        if (!((ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z')
              || (ch >= '0' && ch <= '9') || ch == '_' || ch == '-'))
            return 0;
    }
    return len >= 1 && len <= SD_CONFIG_NAME_MAX;
}

/* The text after "allowed: " for key k. */
static void allowed_text(sbuf *b, locale_t loc, const sd_config_key *k)
{
    static const char *const bool_words = "true|false|on|off|yes|no|1|0";
    switch (k->type) {
    case SD_CFG_DOUBLE:
    case SD_CFG_INT: {
        const char *what = k->type == SD_CFG_DOUBLE ? "real" : "integer";
        int lo = (k->flags & (SD_CFG_MIN | SD_CFG_MIN_OPEN)) != 0;
        int hi = (k->flags & (SD_CFG_MAX | SD_CFG_MAX_OPEN)) != 0;
        char a[40], z[40];
        fmt_double(loc, k->min, a, sizeof a);
        fmt_double(loc, k->max, z, sizeof z);
        if (lo && hi)
            sb_printf(b, "%s in %c%s, %s%c", what, (k->flags & SD_CFG_MIN_OPEN) ? '(' : '[',
                      a, z, (k->flags & SD_CFG_MAX_OPEN) ? ')' : ']');
        else if (lo)
            sb_printf(b, "%s %s %s", what, (k->flags & SD_CFG_MIN_OPEN) ? ">" : ">=", a);
        else if (hi)
            sb_printf(b, "%s %s %s", what, (k->flags & SD_CFG_MAX_OPEN) ? "<" : "<=", z);
        else
            sb_printf(b, k->type == SD_CFG_DOUBLE ? "any finite real" : "any integer");
        if (k->flags & SD_CFG_OPTIONAL)
            sb_printf(b, ", or empty: not given");
        break;
    }
    case SD_CFG_BOOL:
        sb_printf(b, "%s", bool_words);
        break;
    case SD_CFG_ENUM:
        sb_printf(b, "%s", k->choices ? k->choices : "");
        break;
    case SD_CFG_STRING:
        sb_printf(b, "%s without control characters, not starting with ';' or '#'"
                     " nor having them after a space",
                  (k->flags & SD_CFG_PATH) ? "file path" : "text");
        break;
    }
}

static void sb_allowed(sbuf *b, locale_t loc, const sd_config_key *k)
{
    sb_printf(b, " (allowed: ");
    allowed_text(b, loc, k);
    sb_printf(b, ")");
}

/* ------------------------------------------------------ value parsing */

static int in_range(const sd_config_key *k, double x)
{
    unsigned f = k->flags;
    if ((f & SD_CFG_MIN) && !(x >= k->min))
        return 0;
    if ((f & SD_CFG_MIN_OPEN) && !(x > k->min))
        return 0;
    if ((f & SD_CFG_MAX) && !(x <= k->max))
        return 0;
    if ((f & SD_CFG_MAX_OPEN) && !(x < k->max))
        return 0;
    return 1;
}

/* Length of the choice starting at p (choices are '|'-separated). */
static size_t choice_len(const char *p)
{
    const char *bar = strchr(p, '|');
    return bar ? (size_t)(bar - p) : strlen(p);
}

/* Index of text among the choices, or -1; then *near is the closest choice
 * (pointer into the list, length choice_len) or NULL. */
static int choice_index(const char *choices, const char *text, const char **near)
{
    size_t best = SIZE_MAX;
    *near = NULL;
    int idx = 0;
    for (const char *p = choices;; p += choice_len(p) + 1, ++idx) {
        size_t len = choice_len(p);
        char one[128];
        if (len < sizeof one) {
            memcpy(one, p, len);
            one[len] = '\0';
            if (strcmp(one, text) == 0)
                return idx;
            size_t d = edit_distance(text, one);
            if (d <= 2 && d < len && d < best) {
                best = d;
                *near = p;
            }
        }
        if (!p[len])
            return -1;
    }
}

/* Why a STRING value could not be written back and read the same, or NULL. */
static const char *string_problem(const char *text)
{
    if (*text == ';' || *text == '#')
        return "starts with a comment character";
    for (const char *p = text; *p; ++p) {
        unsigned char ch = (unsigned char)*p;
        if ((ch < 0x20 && ch != '\t') || ch == 0x7f)
            return "contains a control character";
        if ((ch == ';' || ch == '#') && p > text && is_blank((unsigned char)p[-1]))
            return "contains a comment character after whitespace";
    }
    if (text[0] && (is_blank((unsigned char)text[0])
                    || is_blank((unsigned char)text[strlen(text) - 1])))
        return "has leading or trailing whitespace";
    return NULL;
}

/* Absolute path for p as seen from dir ("" = working directory); lexical. */
static char *resolve_path(const char *dir, const char *p)
{
    if (!*p || *p == '/')
        return dup_str(p);
    char *cwd = NULL;
    if (*dir != '/') {
        errno = 0;
        cwd = getcwd(NULL, 0); /* glibc allocates it */
        if (!cwd && errno == ENOMEM)
            return NULL; /* any other failure (no cwd): keep the path relative */
    }
    const char *base = cwd ? cwd : "";
    size_t need = strlen(base) + strlen(dir) + strlen(p) + 3;
    char *out = malloc(need);
    if (out)
        snprintf(out, need, "%s%s%s%s%s", base, *base ? "/" : "", dir, *dir ? "/" : "", p);
    free(cwd);
    return out;
}

/* "what 'text' (allowed: ...)": text is no value of key k. */
static int bad_value(sbuf *b, locale_t loc, const sd_config_key *k, int rc, const char *what,
                     const char *text)
{
    sb_printf(b, "%s ", what);
    sb_echo_str(b, text);
    sb_allowed(b, loc, k);
    return rc;
}

/* Parses text as a value of key k into *out (and, for STRING, a new string
 * in *str). On error appends "what is wrong (allowed: ...)" to b. */
static int parse_value(locale_t loc, const sd_config_key *k, const char *text,
                       const char *dir, scalar *out, char **str, sbuf *b)
{
    *str = NULL;
    if (!*text && (k->flags & SD_CFG_OPTIONAL)) {
        out->d = NAN; /* "not given": no finite value is NaN */
        return 0;
    }
    if (!*text && k->type != SD_CFG_STRING) {
        sb_printf(b, "missing value");
        sb_allowed(b, loc, k);
        return SD_CFG_ERR_TYPE;
    }
    switch (k->type) {
    case SD_CFG_DOUBLE: {
        char *end;
        locale_t old = uselocale(loc);
        errno = 0;
        double x = strtod(text, &end);
        int e = errno;
        uselocale(old);
        if (end == text || is_blank((unsigned char)*text))
            return bad_value(b, loc, k, SD_CFG_ERR_TYPE, "not a number", text);
        if (*end) {
            sb_printf(b, "not a number ");
            sb_echo_str(b, text);
            sb_printf(b, ": unexpected ");
            sb_echo_str(b, end);
            sb_printf(b, " after ");
            sb_echo(b, text, (size_t)(end - text));
            sb_allowed(b, loc, k);
            return SD_CFG_ERR_TYPE;
        }
        if (!isfinite(x))
            return bad_value(b, loc, k, SD_CFG_ERR_NONFINITE,
                             e == ERANGE ? "number overflows a double" : "not a finite number", text);
        if (!in_range(k, x))
            return bad_value(b, loc, k, SD_CFG_ERR_RANGE, "out of range", text);
        out->d = x;
        return 0;
    }
    case SD_CFG_INT: {
        char *end;
        errno = 0;
        long v = strtol(text, &end, 10);
        if (end == text || *end || is_blank((unsigned char)*text))
            return bad_value(b, loc, k, SD_CFG_ERR_TYPE, "not an integer", text);
        if (errno == ERANGE || !in_range(k, (double)v))
            return bad_value(b, loc, k, SD_CFG_ERR_RANGE, "out of range", text);
        out->i = v;
        return 0;
    }
    case SD_CFG_BOOL: {
        static const char *const yes[] = { "true", "on", "yes", "1" };
        static const char *const no[] = { "false", "off", "no", "0" };
        for (size_t i = 0; i < 4; ++i) {
            if (strcmp(text, yes[i]) == 0 || strcmp(text, no[i]) == 0) {
                out->b = strcmp(text, yes[i]) == 0;
                return 0;
            }
        }
        return bad_value(b, loc, k, SD_CFG_ERR_TYPE, "not a boolean", text);
    }
    case SD_CFG_ENUM: {
        const char *near;
        int idx = choice_index(k->choices, text, &near);
        if (idx >= 0) {
            out->e = idx;
            return 0;
        }
        sb_printf(b, "unknown choice ");
        sb_echo_str(b, text);
        if (near)
            sb_printf(b, ", did you mean '%.*s'?", (int)choice_len(near), near);
        sb_allowed(b, loc, k);
        return SD_CFG_ERR_TYPE;
    }
    case SD_CFG_STRING: {
        const char *why = string_problem(text);
        if (why) {
            sb_printf(b, "unusable string ");
            sb_echo_str(b, text);
            sb_printf(b, ": %s", why);
            sb_allowed(b, loc, k);
            return SD_CFG_ERR_TYPE;
        }
        *str = (k->flags & SD_CFG_PATH) ? resolve_path(dir, text) : dup_str(text);
        return *str ? 0 : sb_fail(b, SD_CFG_ERR_NOMEM, "out of memory");
    }
    }
    return sb_fail(b, SD_CFG_ERR_SCHEMA, "bad type in schema");
}

/* ------------------------------------------------------- schema check */

static int check_entry(const sd_config_key *schema, size_t i, locale_t loc, sbuf *b)
{
    const int bad = SD_CFG_ERR_SCHEMA;
    const sd_config_key *k = &schema[i];
    sb_printf(b, "schema[%zu] ", i);
    if (!k->section || !k->key)
        return sb_fail(b, bad, "missing section or key name");
    if (!valid_name(k->section) || !valid_name(k->key)) {
        sb_printf(b, "bad name ");
        sb_echo_str(b, k->section);
        sb_printf(b, ".");
        sb_echo_str(b, k->key);
        return sb_fail(b, bad, " (allowed: 1..%d of A-Z a-z 0-9 _ -)", SD_CONFIG_NAME_MAX);
    }
    sb_printf(b, "%s.%s: ", k->section, k->key);
    if (find_key(schema, i, k->section, k->key) >= 0)
        return sb_fail(b, bad, "duplicate entry");
    if (k->type < SD_CFG_DOUBLE || k->type > SD_CFG_STRING)
        return sb_fail(b, bad, "bad type %d", (int)k->type);
    unsigned f = k->flags;
    unsigned lo = f & (SD_CFG_MIN | SD_CFG_MIN_OPEN), hi = f & (SD_CFG_MAX | SD_CFG_MAX_OPEN);
    if (f & ~(unsigned)(SD_CFG_MIN | SD_CFG_MIN_OPEN | SD_CFG_MAX | SD_CFG_MAX_OPEN | SD_CFG_PATH | SD_CFG_OPTIONAL))
        return sb_fail(b, bad, "unknown flags");
    if ((lo || hi) && k->type != SD_CFG_DOUBLE && k->type != SD_CFG_INT)
        return sb_fail(b, bad, "bounds on a non-numeric key");
    if (lo == (SD_CFG_MIN | SD_CFG_MIN_OPEN) || hi == (SD_CFG_MAX | SD_CFG_MAX_OPEN))
        return sb_fail(b, bad, "both open and closed bound");
    if ((lo && !isfinite(k->min)) || (hi && !isfinite(k->max)))
        return sb_fail(b, bad, "non-finite bound");
    if (lo && hi && !(k->min < k->max || (k->min == k->max && (f & SD_CFG_MIN) && (f & SD_CFG_MAX))))
        return sb_fail(b, bad, "empty range");
    if ((f & SD_CFG_OPTIONAL) && k->type != SD_CFG_DOUBLE)
        return sb_fail(b, bad, "SD_CFG_OPTIONAL on a non-real key");
    if ((f & SD_CFG_PATH) && k->type != SD_CFG_STRING)
        return sb_fail(b, bad, "SD_CFG_PATH on a non-string key");
    if (k->type == SD_CFG_ENUM) {
        const char *c = k->choices;
        if (!c || !*c)
            return sb_fail(b, bad, "enum without choices");
        for (const char *p = c;; p += choice_len(p) + 1) {
            size_t len = choice_len(p);
            if (len == 0 || len >= 128)
                return sb_fail(b, bad, "empty or overlong choice in '%s'", c);
            for (size_t j = 0; j < len; ++j) {
                unsigned char ch = (unsigned char)p[j];
                if (ch <= 0x20 || ch == 0x7f || ch == ';' || ch == '#')
                    return sb_fail(b, bad, "bad character in choices '%s'", c);
            }
            /* Duplicate choices would make get_enum ambiguous. */
            for (const char *q = c; q < p; q += choice_len(q) + 1)
                if (choice_len(q) == len && memcmp(q, p, len) == 0)
                    return sb_fail(b, bad, "duplicate choice '%.*s'", (int)len, p);
            if (!p[len])
                break;
        }
    }
    /* Both end up inside one '#' comment line of sd_config_write. */
    const char *texts[2] = { k->doc, k->unit };
    for (size_t t = 0; t < 2; ++t)
        for (const char *p = texts[t]; p && *p; ++p)
            if ((unsigned char)*p < 0x20 || *p == 0x7f)
                return sb_fail(b, bad, "control character in %s", t ? "unit" : "doc");
    if (!k->def)
        return sb_fail(b, bad, "missing default");
    scalar v;
    char *s = NULL;
    char tmp[256];
    sbuf why = sb_make(tmp, sizeof tmp);
    int rc = parse_value(loc, k, k->def, "", &v, &s, &why);
    free(s);
    if (rc) {
        sb_printf(b, "default ");
        sb_echo_str(b, k->def);
        sb_printf(b, ": %s", tmp);
        return rc == SD_CFG_ERR_NOMEM ? rc : bad;
    }
    return 0;
}

static int schema_check(const sd_config_key *schema, size_t n, locale_t loc, sbuf *b)
{
    if (!schema && n) {
        sb_printf(b, "schema is NULL");
        return SD_CFG_ERR_SCHEMA;
    }
    for (size_t i = 0; i < n; ++i) {
        size_t mark = b->len;
        int rc = check_entry(schema, i, loc, b);
        if (rc)
            return rc;
        sb_truncate(b, mark); /* drop the "schema[i] ..." prefix of a good entry */
    }
    return 0;
}

int sd_config_schema_check(const sd_config_key *schema, size_t n, char *err, size_t errlen)
{
    sbuf b = sb_make(err, errlen);
    locale_t loc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    if (!loc) {
        sb_printf(&b, "out of memory");
        return SD_CFG_ERR_NOMEM;
    }
    int rc = schema_check(schema, n, loc, &b);
    freelocale(loc);
    return rc;
}

/* ------------------------------------------------------- alloc / free */

static void slot_clear(slot *s)
{
    free(s->s);
    free(s->set_text);
    s->s = NULL;
    s->set_text = NULL;
}

/* FNV-1a over the bytes of s up to NUL, continuing from h (FNV_BASIS to
 * start). */
static const uint32_t FNV_BASIS = 2166136261u;
static uint32_t hash_more(uint32_t h, const char *s)
{
    for (; *s; ++s) h = (h ^ (unsigned char)*s) * 16777619u;
    return h;
}

static uint32_t name_hash(const char *section, const char *key)
{
    return hash_more(hash_more(hash_more(FNV_BASIS, section), "."), key);
}

/* The index of c's schema (at least twice its size, so probes stay short). */
static int build_index(sd_config *c)
{
    size_t cap = 16;
    while (cap < 2 * c->n) cap *= 2;
    c->index = calloc(cap, sizeof *c->index);
    if (!c->index) return 1;
    c->index_mask = cap - 1;
    for (size_t i = 0; i < c->n; ++i) {
        size_t j = name_hash(c->schema[i].section, c->schema[i].key) & c->index_mask;
        while (c->index[j]) j = (j + 1) & c->index_mask;
        c->index[j] = (uint32_t)i + 1;
    }
    return 0;
}

sd_config *sd_config_alloc(const sd_config_key *schema, size_t n)
{
    sd_config *c = calloc(1, sizeof *c);
    if (!c)
        return NULL;
    c->schema = schema;
    c->n = n;
    c->c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    c->slots = calloc(n ? n : 1, sizeof *c->slots);
    if (!c->c_locale || !c->slots) {
        sd_config_free(c);
        return NULL;
    }
    sbuf none = sb_make(NULL, 0);
    /* The index reads the names: only of a schema that passed its check. */
    if (schema_check(schema, n, c->c_locale, &none) || build_index(c)) {
        sd_config_free(c);
        return NULL;
    }
    for (size_t i = 0; i < n; ++i) {
        slot *s = &c->slots[i];
        s->origin = ORIGIN_DEFAULT;
        if (parse_value(c->c_locale, &schema[i], schema[i].def, "", &s->v, &s->s, &none)) {
            sd_config_free(c);
            return NULL;
        }
        if (schema[i].flags & SD_CFG_OPTIONAL)
            s->v.d = NAN; /* an optional key starts not given; its default is the fallback */
    }
    return c;
}

static char *dup_or_null(const char *s, int *nomem)
{
    char *d = s ? dup_str(s) : NULL;
    *nomem |= s && !d;
    return d;
}

sd_config *sd_config_copy(const sd_config *c)
{
    sd_config *d = calloc(1, sizeof *d);
    if (!d) return NULL;
    d->schema = c->schema;
    d->n = c->n;
    d->c_locale = newlocale(LC_ALL_MASK, "C", (locale_t)0);
    d->slots = calloc(c->n ? c->n : 1, sizeof *d->slots);
    d->files = c->nfiles ? calloc(c->nfiles, sizeof *d->files) : NULL;
    int nomem = !d->c_locale || !d->slots || (c->nfiles && !d->files) || build_index(d);
    for (size_t i = 0; i < c->n && !nomem; ++i) {
        d->slots[i] = c->slots[i];
        d->slots[i].s = dup_or_null(c->slots[i].s, &nomem);
        d->slots[i].set_text = dup_or_null(c->slots[i].set_text, &nomem);
    }
    for (size_t i = 0; i < c->nfiles && !nomem; ++i) {
        d->files[i] = dup_or_null(c->files[i], &nomem);
        d->nfiles = i + 1;
    }
    if (nomem) {
        sd_config_free(d);
        return NULL;
    }
    return d;
}

void sd_config_free(sd_config *c)
{
    if (!c)
        return;
    if (c->slots)
        for (size_t i = 0; i < c->n; ++i)
            slot_clear(&c->slots[i]);
    free(c->slots);
    free(c->index);
    for (size_t i = 0; i < c->nfiles; ++i)
        free(c->files[i]);
    free(c->files);
    if (c->c_locale)
        freelocale(c->c_locale);
    free(c);
}

/* ------------------------------------------------------------- loading */

enum line_class { CLS_NONE, CLS_BLANK, CLS_SECTION, CLS_PAIR };

typedef struct {
    int present;
    long line;
    scalar v;
    char *s;
} pending;

typedef struct {
    sd_config *cfg;
    FILE *fp;
    const char *path;
    char *dir;
    pending *pend;          /* one per schema key: this file's values */
    char line[SD_CONFIG_LINE_MAX + 1];
    long lineno;
    enum line_class cls;    /* of the line last handed to inih */
    const char *text;       /* that line, stripped (points into line) */
    size_t text_len;
    const char *inih_buf;   /* where inih has its copy of it */
    size_t handed;          /* bytes of text in inih's copy */
    long handled;           /* last line the handler was called for */
    int status;
    int read_errno;
    sbuf msg;
} load_ctx;

/* "FILE:LINE: " */
static void prefix_line(load_ctx *x)
{
    sb_printf(&x->msg, "%s:%ld: ", x->path, x->lineno);
}

static int fail_line(load_ctx *x, int status)
{
    x->status = status;
    return status;
}

/* "FILE:LINE: why" and the load fails with status. */
#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static int fail_at(load_ctx *x, int status, const char *fmt, ...)
{
    prefix_line(x);
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(&x->msg, fmt, ap);
    va_end(ap);
    return fail_line(x, status);
}

/* Reads one physical line into x->line. 1: got one, 0: end of file,
 * -1: error recorded. */
static int read_line(load_ctx *x)
{
    size_t len = 0;
    int ch = EOF, any = 0;
    long lineno = x->lineno + 1;
    while ((ch = getc(x->fp)) != EOF) {
        any = 1;
        if (ch == '\n')
            break;
        if (len == SD_CONFIG_LINE_MAX) {
            x->lineno = lineno;
            return fail_at(x, SD_CFG_ERR_LONG_LINE, "line too long (more than %d bytes)",
                           SD_CONFIG_LINE_MAX), -1;
        }
        if (ch == 0 || (ch < 0x20 && ch != '\t' && ch != '\r') || ch == 0x7f) {
            x->lineno = lineno;
            if (ch == 0)
                return fail_at(x, SD_CFG_ERR_BINARY, "NUL byte at column %zu: not a text file", len + 1), -1;
            return fail_at(x, SD_CFG_ERR_BINARY, "control byte 0x%02x at column %zu: not a text file",
                           (unsigned)ch, len + 1), -1;
        }
        x->line[len++] = (char)ch;
    }
    if (ferror(x->fp)) {
        x->read_errno = errno ? errno : EIO;
        sb_printf(&x->msg, "%s: cannot read: %s", x->path, strerror(x->read_errno));
        return fail_line(x, SD_CFG_ERR_READ), -1;
    }
    if (!any)
        return 0;
    x->lineno = lineno;
    if (len > 0 && x->line[len - 1] == '\r')
        --len; /* CRLF */
    x->line[len] = '\0';
    char *cr = memchr(x->line, '\r', len);
    if (cr)
        return fail_at(x, SD_CFG_ERR_BINARY, "carriage return inside the line at column %zu: not a text file"
                       " with LF or CRLF line ends", (size_t)(cr - x->line) + 1), -1;
    if (lineno == 1 && len >= 3 && memcmp(x->line, "\xEF\xBB\xBF", 3) == 0) {
        len -= 3;
        memmove(x->line, x->line + 3, len + 1);
        /* inih would silently skip a second BOM: refuse it instead. */
        if (len >= 3 && memcmp(x->line, "\xEF\xBB\xBF", 3) == 0)
            return fail_at(x, SD_CFG_ERR_BINARY, "repeated byte-order mark: not a text file"), -1;
    }
    return 1;
}

/* Line x->lineno was a key line and inih did not call the handler. */
static int report_malformed(load_ctx *x)
{
    prefix_line(x);
    sb_printf(&x->msg, "malformed line ");
    sb_echo(&x->msg, x->text, x->text_len);
    sb_printf(&x->msg, " (allowed: key = value, [section], ; comment or # comment)");
    return fail_line(x, SD_CFG_ERR_SYNTAX);
}

/* Checks a "[...]" line (already stripped of comments). 0 if good. */
static int check_header(load_ctx *x, const char *s, size_t len)
{
    const char *close = memchr(s, ']', len);
    if (!close || (size_t)(close - s) + 1 != len) {
        prefix_line(x);
        sb_printf(&x->msg, "malformed section header ");
        sb_echo(&x->msg, s, len);
        sb_printf(&x->msg, "%s (allowed: [section])", close ? ": text after ']'" : ": missing ']'");
        return fail_line(x, SD_CFG_ERR_SYNTAX);
    }
    char name[SD_CONFIG_NAME_MAX + 1];
    size_t nlen = (size_t)(close - s) - 1;
    const sd_config *c = x->cfg;
    if (nlen <= SD_CONFIG_NAME_MAX) {
        memcpy(name, s + 1, nlen);
        name[nlen] = '\0';
        if (section_known(c->schema, c->n, name))
            return 0;
    }
    /* The header is the "key" of this message: "FILE:LINE: [modle]: ...". */
    prefix_line(x);
    sb_printf(&x->msg, "[%.*s%s]: ", (int)(nlen > 64 ? 64 : nlen), s + 1, nlen > 64 ? "..." : "");
    msg_unknown_in(&x->msg, c->schema, c->n, NULL, nlen <= SD_CONFIG_NAME_MAX ? name : "");
    return fail_line(x, SD_CFG_ERR_UNKNOWN_SECTION);
}

static char *ini_reader_cb(char *str, int num, void *stream)
{
    load_ctx *x = stream;
    if (x->status)
        return NULL;
    if (x->cls == CLS_PAIR && x->handled != x->lineno) {
        report_malformed(x);
        return NULL;
    }
    if (num < 8)
        return NULL;
    int r = read_line(x);
    if (r <= 0)
        return NULL;

    /* Strip what inih would treat differently from us (see file top). */
    const char *s = lskip(x->line);
    size_t len = strlen(s);
    if (*s == ';' || *s == '#')
        len = 0;
    for (size_t i = 1; i < len; ++i) {
        if ((s[i] == ';' || s[i] == '#') && is_blank((unsigned char)s[i - 1])) {
            len = i;
            break;
        }
    }
    len = rtrim_len(s, len);
    /* Terminated here, so a value recovered for a truncated line ends where
     * inih's would have. */
    x->line[(size_t)(s - x->line) + len] = '\0';
    x->text = s;
    x->text_len = len;

    x->cls = len == 0 ? CLS_BLANK : *s == '[' ? CLS_SECTION : CLS_PAIR;
    if (x->cls == CLS_SECTION && check_header(x, s, len))
        return NULL;
    /* Known section names are short, so only a key line may not fit. */
    size_t room = (size_t)num - 2;
    x->handed = len < room ? len : room;
    memcpy(str, s, x->handed);
    str[x->handed] = '\n';
    str[x->handed + 1] = '\0';
    x->inih_buf = str;
    return str;
}

/* "FILE:LINE: section.key: " */
static void prefix_key(sbuf *b, const source *src, const char *section, const char *key)
{
    if (src->kind == ORIGIN_SET)
        sb_printf(b, "--set %s: ", src->assign);
    else if (src->kind == ORIGIN_FILE)
        sb_printf(b, "%s:%ld: %s.%s: ", src->file, src->line, section, key);
    else
        sb_printf(b, "%s.%s (default): ", section, key);
}

/* One "key = value" line of the file into x->pend; 0 or the status it failed with. */
static int handle_pair(load_ctx *x, const char *section, const char *name, const char *value)
{
    sd_config *c = x->cfg;
    if (x->cls != CLS_PAIR)
        return report_malformed(x); /* cannot happen with the reader above; refuse rather than guess */
    if (x->handed < x->text_len) {
        /* Truncated for inih: take the value from our full line. */
        ptrdiff_t off = value - x->inih_buf;
        if (off < 0 || (size_t)off > x->handed)
            return report_malformed(x);
        value = lskip(x->text + off);
    }
    if (!*name) {
        prefix_line(x);
        sb_printf(&x->msg, "malformed line ");
        sb_echo(&x->msg, x->text, x->text_len);
        sb_printf(&x->msg, ": missing key name (allowed: key = value)");
        return fail_line(x, SD_CFG_ERR_SYNTAX);
    }
    if (!*section) {
        prefix_line(x);
        sb_printf(&x->msg, "%s: key outside any section", name);
        sb_belongs(&x->msg, c->schema, c->n, name);
        sb_printf(&x->msg, " (allowed: a [section] header first)");
        return fail_line(x, SD_CFG_ERR_NO_SECTION);
    }
    long ki = find_key(c->schema, c->n, section, name);
    if (ki < 0) {
        prefix_line(x);
        if (section_known(c->schema, c->n, section))
            sb_printf(&x->msg, "%s.%s: ", section, name);
        else
            sb_printf(&x->msg, "[%s]: ", section);
        return fail_line(x, msg_unknown(&x->msg, c->schema, c->n, section, name));
    }
    pending *p = &x->pend[ki];
    if (p->present)
        return fail_at(x, SD_CFG_ERR_DUPLICATE, "%s.%s: duplicate key, first set at line %ld", section, name,
                       p->line);
    source src = { ORIGIN_FILE, x->path, x->lineno, NULL };
    size_t mark = x->msg.len;
    prefix_key(&x->msg, &src, section, name);
    int rc = parse_value(c->c_locale, &c->schema[ki], value, x->dir, &p->v, &p->s, &x->msg);
    if (rc)
        return fail_line(x, rc);
    sb_truncate(&x->msg, mark);
    p->present = 1;
    p->line = x->lineno;
    return 0;
}

/* Always 1: a failure stops the reader, and inih with it, not the handler. */
static int ini_handler_cb(void *user, const char *section, const char *name, const char *value)
{
    load_ctx *x = user;
    x->handled = x->lineno;
    if (!x->status)
        handle_pair(x, section, name, value);
    return 1;
}

/* Directory part of path, "" if it has none. */
static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        return dup_str("");
    if (slash == path)
        return dup_str("/");
    return dup_range(path, (size_t)(slash - path));
}

static int load_stream(sd_config *c, const char *path, FILE *given, char *err, size_t errlen);

int sd_config_load_file(sd_config *c, const char *path, char *err, size_t errlen)
{
    return load_stream(c, path, NULL, err, errlen);
}

int sd_config_load_text(sd_config *c, const char *name, const char *text, char *err, size_t errlen)
{
    /* fmemopen needs a non-empty buffer; an empty text is an empty file. */
    if (!text[0]) return 0;
    FILE *fp = fmemopen((void *)text, strlen(text), "rb");
    if (!fp) {
        snprintf(err, errlen, "%s: cannot read: %s", name, strerror(errno));
        return SD_CFG_ERR_READ;
    }
    return load_stream(c, name, fp, err, errlen);
}

/* path names the file in messages; given (closed here) is the stream to
 * read, NULL: open path. */
static int load_stream(sd_config *c, const char *path, FILE *given, char *err, size_t errlen)
{
    sbuf msg = sb_make(err, errlen);
    load_ctx *x = calloc(1, sizeof *x);
    pending *pend = calloc(c->n ? c->n : 1, sizeof *pend);
    char *dir = dir_of(path);
    char *path_copy = dup_str(path);
    char **files = realloc(c->files, (c->nfiles + 1) * sizeof *files);
    if (files)
        c->files = files;
    int status = 0;
    if (!x || !pend || !dir || !path_copy || !files) {
        if (given) fclose(given);
        status = sb_fail(&msg, SD_CFG_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    x->cfg = c;
    x->path = path;
    x->dir = dir;
    x->pend = pend;
    x->msg = msg;
    x->fp = given ? given : fopen(path, "rb");
    if (!x->fp) {
        sb_printf(&x->msg, "%s: cannot read: %s", path, strerror(errno));
        status = SD_CFG_ERR_READ;
    } else {
        int ret = ini_parse_stream(ini_reader_cb, x, ini_handler_cb, x);
        if (!x->status && x->cls == CLS_PAIR && x->handled != x->lineno)
            report_malformed(x); /* last line of the file */
        if (!x->status && ret != 0) {
            /* inih saw an error we did not: report it rather than drop it. */
            if (ret > 0) {
                x->lineno = ret;
                fail_at(x, SD_CFG_ERR_SYNTAX, "malformed line");
            } else {
                sb_printf(&x->msg, "%s: out of memory", path);
                fail_line(x, SD_CFG_ERR_NOMEM);
            }
        }
        fclose(x->fp);
        status = x->status;
    }

    if (status == 0) {
        size_t fi = c->nfiles;
        c->files[c->nfiles++] = path_copy;
        path_copy = NULL;
        for (size_t i = 0; i < c->n; ++i) {
            if (!pend[i].present)
                continue;
            slot *s = &c->slots[i];
            slot_clear(s);
            s->v = pend[i].v;
            s->s = pend[i].s;
            pend[i].s = NULL;
            s->origin = ORIGIN_FILE;
            s->file = fi;
            s->line = pend[i].line;
        }
    }
done:
    for (size_t i = 0; pend && i < c->n; ++i)
        free(pend[i].s);
    free(pend);
    free(path_copy);
    free(dir);
    free(x);
    return status;
}

/* ----------------------------------------------------------------- --set */

int sd_config_set(sd_config *c, const char *assignment, char *err, size_t errlen)
{
    sbuf b = sb_make(err, errlen);
    char shown[256]; /* the assignment echoed in the prefix */
    sbuf e = sb_make(shown, sizeof shown);
    sb_clip(&e, assignment, strlen(assignment), 1);
    const char *eq = strchr(assignment, '=');
    const char *dot = eq ? memchr(assignment, '.', (size_t)(eq - assignment)) : NULL;
    if (!eq || !dot) {
        sb_printf(&b, "--set %s: expected section.key=value", shown);
        if (eq) {
            /* "omega=5": name the section if the key is unique. */
            const char *k0 = lskip(assignment);
            size_t klen = rtrim_len(k0, (size_t)(eq - k0));
            for (size_t i = 0; i < c->n; ++i) {
                if (strlen(c->schema[i].key) == klen && memcmp(c->schema[i].key, k0, klen) == 0) {
                    sb_printf(&b, ", did you mean %s.%s?", c->schema[i].section, c->schema[i].key);
                    break;
                }
            }
        }
        return SD_CFG_ERR_SYNTAX;
    }
    const char *s0 = lskip(assignment);
    size_t slen = rtrim_len(s0, (size_t)(dot - s0));
    const char *k0 = lskip(dot + 1);
    size_t klen = rtrim_len(k0, (size_t)(eq - k0));
    const char *v0 = lskip(eq + 1);
    size_t vlen = rtrim_len(v0, strlen(v0));
    char *section = dup_range(s0, slen), *key = dup_range(k0, klen), *value = dup_range(v0, vlen);
    int rc = 0;
    if (!section || !key || !value) {
        rc = sb_fail(&b, SD_CFG_ERR_NOMEM, "--set %s: out of memory", shown);
        goto done;
    }
    if (!*section || !*key) {
        rc = sb_fail(&b, SD_CFG_ERR_SYNTAX, "--set %s: expected section.key=value", shown);
        goto done;
    }
    long ki = find_key(c->schema, c->n, section, key);
    if (ki < 0) {
        sb_printf(&b, "--set %s: ", shown);
        rc = msg_unknown(&b, c->schema, c->n, section, key);
        goto done;
    }
    source src = { ORIGIN_SET, NULL, 0, shown };
    prefix_key(&b, &src, section, key);
    scalar v;
    char *str = NULL;
    rc = parse_value(c->c_locale, &c->schema[ki], value, "", &v, &str, &b);
    if (rc)
        goto done;
    slot *s = &c->slots[ki];
    slot_clear(s);
    s->v = v;
    s->s = str;
    s->origin = ORIGIN_SET;
    s->set_text = value;
    value = NULL;
    b = sb_make(err, errlen);
done:
    free(section);
    free(key);
    free(value);
    return rc;
}

/* ------------------------------------------------------------- getters */

static size_t lookup(const sd_config *c, const char *name, int type, const char *who)
{
    const char *dot = name ? strchr(name, '.') : NULL;
    if (dot) {
        size_t slen = (size_t)(dot - name);
        for (size_t j = hash_more(FNV_BASIS, name) & c->index_mask; c->index[j]; j = (j + 1) & c->index_mask) {
            size_t i = c->index[j] - 1;
            const sd_config_key *k = &c->schema[i];
            if (strncmp(k->section, name, slen) == 0 && k->section[slen] == '\0' && strcmp(k->key, dot + 1) == 0) {
                if (type && (int)k->type != type) {
                    fprintf(stderr, "spurdyn: %s(\"%s\"): key has another type\n", who, name);
                    abort();
                }
                return i;
            }
        }
    }
    fprintf(stderr, "spurdyn: %s(\"%s\"): no such key in the schema\n", who, name ? name : "(null)");
    abort();
}

double sd_config_get_double(const sd_config *c, const char *name)
{
    size_t i = lookup(c, name, SD_CFG_DOUBLE, __func__);
    double v = c->slots[i].v.d;
    if (isnan(v) && *c->schema[i].def) {
        locale_t old = uselocale(c->c_locale);
        v = strtod(c->schema[i].def, NULL);
        uselocale(old);
    }
    return v;
}

int sd_config_at_default(const sd_config *c, const char *name)
{
    size_t i = lookup(c, name, 0, __func__);
    const sd_config_key *k = &c->schema[i];
    const slot *s = &c->slots[i];
    if ((k->flags & SD_CFG_OPTIONAL) && isnan(s->v.d))
        return 1;
    scalar v;
    char *str = NULL;
    sbuf none = sb_make(NULL, 0);
    if (parse_value(c->c_locale, k, k->def, "", &v, &str, &none))
        return 0;
    int same;
    switch (k->type) {
    case SD_CFG_DOUBLE: same = v.d == s->v.d; break;
    case SD_CFG_INT: same = v.i == s->v.i; break;
    case SD_CFG_BOOL: same = v.b == s->v.b; break;
    case SD_CFG_ENUM: same = v.e == s->v.e; break;
    default: same = str && s->s && strcmp(str, s->s) == 0; break;
    }
    free(str);
    return same;
}

int sd_config_given(const sd_config *c, const char *name)
{
    size_t i = lookup(c, name, 0, __func__);
    const slot *s = &c->slots[i];
    if (c->schema[i].flags & SD_CFG_OPTIONAL)
        return !isnan(s->v.d);
    return s->origin != ORIGIN_DEFAULT;
}

long sd_config_get_int(const sd_config *c, const char *name)
{
    return c->slots[lookup(c, name, SD_CFG_INT, __func__)].v.i;
}

int sd_config_get_bool(const sd_config *c, const char *name)
{
    return c->slots[lookup(c, name, SD_CFG_BOOL, __func__)].v.b;
}

int sd_config_get_enum(const sd_config *c, const char *name)
{
    return c->slots[lookup(c, name, SD_CFG_ENUM, __func__)].v.e;
}

const char *sd_config_get_string(const sd_config *c, const char *name)
{
    return c->slots[lookup(c, name, SD_CFG_STRING, __func__)].s;
}

const char *sd_config_origin(const sd_config *c, const char *name, char *buf, size_t n)
{
    const slot *s = &c->slots[lookup(c, name, 0, __func__)];
    sbuf b = sb_make(buf, n);
    if (s->origin == ORIGIN_FILE)
        sb_printf(&b, "%s:%ld", c->files[s->file], s->line);
    else
        sb_printf(&b, "%s", s->origin == ORIGIN_SET ? "--set" : "default");
    return buf;
}

const char *sd_config_allowed(const sd_config *c, const char *name, char *buf, size_t n)
{
    sbuf b = sb_make(buf, n);
    allowed_text(&b, c->c_locale, &c->schema[lookup(c, name, 0, __func__)]);
    return buf;
}

int sd_config_error(const sd_config *c, const char *name, char *err, size_t errlen,
                    const char *fmt, ...)
{
    size_t i = lookup(c, name, 0, __func__);
    const sd_config_key *k = &c->schema[i];
    const slot *s = &c->slots[i];
    sbuf b = sb_make(err, errlen);
    if (s->origin == ORIGIN_SET)
        sb_printf(&b, "--set %s.%s=%s: ", k->section, k->key, s->set_text);
    else
        prefix_key(&b, &(source){ s->origin, s->origin == ORIGIN_FILE ? c->files[s->file] : NULL, s->line, "" },
                   k->section, k->key);
    va_list ap;
    va_start(ap, fmt);
    sb_vprintf(&b, fmt, ap);
    va_end(ap);
    return SD_CFG_ERR_INVALID;
}

/* --------------------------------------------------------------- write */

static void value_text(const sd_config *c, size_t i, char *buf, size_t n, const char **out)
{
    const sd_config_key *k = &c->schema[i];
    const slot *s = &c->slots[i];
    *out = buf;
    switch (k->type) {
    case SD_CFG_DOUBLE:
        if (isnan(s->v.d))
            snprintf(buf, n, "%s", ""); /* not given: reads back as not given */
        else
            fmt_double(c->c_locale, s->v.d, buf, n);
        break;
    case SD_CFG_INT:
        snprintf(buf, n, "%ld", s->v.i);
        break;
    case SD_CFG_BOOL:
        snprintf(buf, n, "%s", s->v.b ? "true" : "false");
        break;
    case SD_CFG_ENUM: {
        const char *p = k->choices;
        for (int j = 0; j < s->v.e; ++j)
            p = strchr(p, '|') + 1;
        snprintf(buf, n, "%.*s", (int)choice_len(p), p);
        break;
    }
    case SD_CFG_STRING:
        *out = s->s;
        break;
    }
}

const char *sd_config_value(const sd_config *c, const char *name, char *buf, size_t n)
{
    char tmp[64];
    const char *v;
    value_text(c, lookup(c, name, 0, __func__), tmp, sizeof tmp, &v);
    snprintf(buf, n, "%s", v);
    return buf;
}

int sd_config_write(const sd_config *c, FILE *out, int with_comments)
{
    int first = 1;
    for (size_t i = 0; i < c->n; ++i) {
        if (section_seen_before(c->schema, i))
            continue;
        const char *sec = c->schema[i].section;
        fprintf(out, "%s[%s]\n", first ? "" : "\n", sec);
        first = 0;
        for (size_t j = i; j < c->n; ++j) {
            const sd_config_key *k = &c->schema[j];
            if (strcmp(k->section, sec) != 0)
                continue;
            if (with_comments) {
                char allowed[512];
                sbuf b = sb_make(allowed, sizeof allowed);
                allowed_text(&b, c->c_locale, k);
                fprintf(out, "#");
                if (k->doc && *k->doc)
                    fprintf(out, " %s", k->doc);
                if (k->unit && *k->unit)
                    fprintf(out, " [%s]", k->unit);
                fprintf(out, " (allowed: %s) default: %s\n", allowed,
                        *k->def ? k->def : "(empty)");
            }
            char buf[64];
            const char *v;
            value_text(c, j, buf, sizeof buf, &v);
            fprintf(out, "%s =%s%s\n", k->key, *v ? " " : "", v);
        }
    }
    fflush(out);
    return ferror(out) ? SD_CFG_ERR_WRITE : 0;
}
