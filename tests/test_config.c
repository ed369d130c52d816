/* test_config.c — the configuration layer (spurdyn/config.h): every error
 * kind with its exact one-line message, line numbers, origins, --set
 * overrides, write/load round trips, path resolution, and a bounded random
 * byte loop that must never crash.
 *
 * Fixture-file tests run from the repository root (ctest's working
 * directory); the inline-text tests then chdir into a private temporary
 * directory and write "cfg.ini" there, so messages read exactly like a
 * user's ("cfg.ini:3: ..."). */
#define _POSIX_C_SOURCE 200809L

#include "check.h"
#include "spurdyn/config.h"
#include "spurdyn/output.h"
#include "spurdyn/schema.h"

#include <float.h>
#include <locale.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static const sd_config_key schema[] = {
    { "model", "omega", SD_CFG_DOUBLE, "100", .min = 0, .flags = SD_CFG_MIN_OPEN,
      .unit = "rad/s", .doc = "Pinion speed" },
    { "model", "load", SD_CFG_DOUBLE, "500", .min = 0, .flags = SD_CFG_MIN,
      .unit = "N", .doc = "Transmitted load" },
    { "model", "zeta", SD_CFG_DOUBLE, "0.05", .min = 0, .max = 1,
      .flags = SD_CFG_MIN | SD_CFG_MAX_OPEN, .doc = "Damping ratio" },
    { "model", "offset", SD_CFG_DOUBLE, "0", .unit = "m" },
    { "solver", "steps", SD_CFG_INT, "1000", .min = 1, .max = 1000000,
      .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "Steps per mesh cycle" },
    { "solver", "method", SD_CFG_ENUM, "rk45", .choices = "rk45|newmark|euler",
      .doc = "Integrator" },
    { "solver", "adaptive", SD_CFG_BOOL, "yes", .doc = "Adaptive step" },
    { "solver", "shift", SD_CFG_INT, "0", .doc = "Phase shift" },
    { "output", "table", SD_CFG_STRING, "", .flags = SD_CFG_PATH, .doc = "Stiffness table" },
    { "output", "label", SD_CFG_STRING, "run", .doc = "Run label" },
};
#define NKEYS (sizeof schema / sizeof schema[0])

static char err[1024];

#define CHECK_STR(got, want, what) do { const char *g_ = (got), *w_ = (want); \
    int ok_ = g_ && strcmp(g_, w_) == 0; CHECK(ok_, what); \
    if (!ok_) fprintf(stderr, "    got:  %s\n    want: %s\n", g_ ? g_ : "(null)", w_); } while (0)

/* Loads text (len bytes, may hold NULs) from ./cfg.ini into c. */
static int load_bytes(sd_config *c, const char *text, size_t len)
{
    /* Unlink first: ext4 flushes a file truncated and rewritten in place,
     * which made the fuzz loop take seconds of wall time. */
    remove("cfg.ini");
    FILE *f = fopen("cfg.ini", "wb");
    if (!f) {
        perror("cfg.ini");
        exit(1);
    }
    fwrite(text, 1, len, f);
    fclose(f);
    return sd_config_load_file(c, "cfg.ini", err, sizeof err);
}

static int load_text(sd_config *c, const char *text) { return load_bytes(c, text, strlen(text)); }

/* A fresh config, text loaded, expecting failure with code and message. */
static void expect_load_error(const char *text, int code, const char *msg, const char *what)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    int rc = load_text(c, text);
    CHECK(rc == code, what);
    if (rc != code)
        fprintf(stderr, "    code %d, want %d\n", rc, code);
    CHECK_STR(err, msg, what);
    sd_config_free(c);
}

static void expect_set_error(const char *assignment, int code, const char *msg, const char *what)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    int rc = sd_config_set(c, assignment, err, sizeof err);
    CHECK(rc == code, what);
    if (rc != code)
        fprintf(stderr, "    code %d, want %d\n", rc, code);
    CHECK_STR(err, msg, what);
    /* A rejected --set leaves the default in place. */
    char o[64];
    CHECK_STR(sd_config_origin(c, "model.omega", o, sizeof o), "default", what);
    sd_config_free(c);
}

static char *origin(const sd_config *c, const char *name)
{
    static char buf[256]; /* test-only scratch */
    return (char *)sd_config_origin(c, name, buf, sizeof buf);
}

/* ------------------------------------------------------------ fixtures */

static void test_defaults(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(c != NULL, "alloc");
    CHECK(sd_config_get_double(c, "model.omega") == 100.0, "default omega");
    CHECK(sd_config_get_double(c, "model.zeta") == 0.05, "default zeta");
    CHECK(sd_config_get_int(c, "solver.steps") == 1000, "default steps");
    CHECK(sd_config_get_enum(c, "solver.method") == 0, "default method");
    CHECK(sd_config_get_bool(c, "solver.adaptive") == 1, "default adaptive");
    CHECK_STR(sd_config_get_string(c, "output.table"), "", "empty path stays empty");
    CHECK_STR(sd_config_get_string(c, "output.label"), "run", "default label");
    CHECK_STR(origin(c, "model.omega"), "default", "default origin");
    sd_config_free(c);
}

static void test_good_file(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    int rc = sd_config_load_file(c, "tests/data/config/good.ini", err, sizeof err);
    CHECK(rc == 0, "good.ini loads");
    CHECK_STR(err, "", "no message on success");
    CHECK(sd_config_get_double(c, "model.omega") == 250.5, "omega with inline ; comment");
    CHECK(sd_config_get_double(c, "model.load") == 1000.0, "key: value syntax");
    CHECK(sd_config_get_double(c, "model.zeta") == 0.1, "indented key with # comment");
    CHECK(sd_config_get_int(c, "solver.steps") == 42, "steps");
    CHECK(sd_config_get_enum(c, "solver.method") == 1, "method newmark");
    CHECK(sd_config_get_bool(c, "solver.adaptive") == 0, "adaptive off");
    CHECK_STR(origin(c, "model.omega"), "tests/data/config/good.ini:5", "origin omega");
    CHECK_STR(origin(c, "model.load"), "tests/data/config/good.ini:6", "origin load");
    CHECK_STR(origin(c, "model.zeta"), "tests/data/config/good.ini:7", "origin zeta");
    CHECK_STR(origin(c, "solver.adaptive"), "tests/data/config/good.ini:12", "origin adaptive");
    CHECK_STR(origin(c, "model.offset"), "default", "untouched key keeps default origin");
    sd_config_free(c);
}

/* sd_config_copy: same values and origins (FILE:LINE, --set, default),
 * independent of the original afterwards; and sd_config_load_text (the
 * configuration an MPI worker receives) reads what sd_config_text wrote. */
static void test_copy_and_text(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(sd_config_load_file(c, "tests/data/config/good.ini", err, sizeof err) == 0, "good.ini loads");
    CHECK(sd_config_set(c, "output.label=copied", err, sizeof err) == 0, "--set a string");
    sd_config *d = sd_config_copy(c);
    CHECK(d != NULL, "copy made");
    if (!d) {
        sd_config_free(c);
        return;
    }
    CHECK(sd_config_get_double(d, "model.omega") == 250.5 && sd_config_get_int(d, "solver.steps") == 42 &&
              sd_config_get_enum(d, "solver.method") == 1 && !sd_config_get_bool(d, "solver.adaptive"),
          "copy: the same values");
    CHECK_STR(origin(d, "model.omega"), "tests/data/config/good.ini:5", "copy keeps a FILE:LINE origin");
    CHECK_STR(origin(d, "model.offset"), "default", "copy keeps a default origin");
    CHECK(strstr(origin(d, "output.label"), "--set") != NULL, "copy keeps a --set origin");
    CHECK_STR(sd_config_get_string(d, "output.label"), "copied", "copy: the string value");
    CHECK(sd_config_set(d, "model.omega=3", err, sizeof err) == 0 && sd_config_get_double(c, "model.omega") == 250.5,
          "setting the copy leaves the original alone");
    sd_config_free(c); /* the copy owns its strings and file names */
    CHECK_STR(sd_config_get_string(d, "output.label"), "copied", "the copy outlives the original");
    char *text = sd_config_text(d, 0);
    sd_config *e = sd_config_alloc(schema, NKEYS);
    CHECK(text && sd_config_load_text(e, "<text>", text, err, sizeof err) == 0, "load_text reads sd_config_text");
    char *again = e ? sd_config_text(e, 0) : NULL;
    CHECK(text && again && !strcmp(text, again), "load_text(config_text(c)) has the same text");
    CHECK(sd_config_load_text(e, "<bad>", "[model]\nomega = x\n", err, sizeof err) != 0 && strstr(err, "<bad>:2"),
          "load_text errors name the text and the line");
    free(text);
    free(again);
    sd_config_free(e);
    sd_config_free(d);
}

static void test_unknown_section_fixture(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    int rc = sd_config_load_file(c, "tests/data/config/unknown_section.ini", err, sizeof err);
    CHECK(rc == SD_CFG_ERR_UNKNOWN_SECTION, "unknown section code");
    CHECK_STR(err, "tests/data/config/unknown_section.ini:3: [modle]: unknown section, "
                   "did you mean [model]? (allowed: model, solver, output)", "unknown section");
    /* The file failed as a whole: omega = 1 on line 2 was not applied. */
    CHECK(sd_config_get_double(c, "model.omega") == 100.0, "failed load changes nothing");
    sd_config_free(c);
}

static void test_missing_file(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    int rc = sd_config_load_file(c, "tests/data/config/nope.ini", err, sizeof err);
    CHECK(rc == SD_CFG_ERR_READ, "missing file code");
    CHECK_STR(err, "tests/data/config/nope.ini: cannot read: No such file or directory", "missing file");
    rc = sd_config_load_file(c, "tests/data/config", err, sizeof err);
    CHECK(rc == SD_CFG_ERR_READ, "directory code");
    CHECK_STR(err, "tests/data/config: cannot read: Is a directory", "directory");
    sd_config_free(c);
}

static void test_paths_from_file(void)
{
    char cwd[4096], want[8192];
    CHECK(getcwd(cwd, sizeof cwd) != NULL, "getcwd");
    sd_config *c = sd_config_alloc(schema, NKEYS);
    int rc = sd_config_load_file(c, "tests/data/config/sub/paths.ini", err, sizeof err);
    CHECK(rc == 0, "paths.ini loads");
    snprintf(want, sizeof want, "%s/tests/data/config/sub/stiff.csv", cwd);
    CHECK_STR(sd_config_get_string(c, "output.table"), want, "path relative to the file's dir");
    CHECK_STR(sd_config_get_string(c, "output.label"), "sub run", "plain string not resolved");
    CHECK(sd_config_set(c, "output.table=data/k.csv", err, sizeof err) == 0, "--set path");
    snprintf(want, sizeof want, "%s/data/k.csv", cwd);
    CHECK_STR(sd_config_get_string(c, "output.table"), want, "--set path relative to cwd");
    CHECK(sd_config_set(c, "output.table=/abs/k.csv", err, sizeof err) == 0, "--set abs path");
    CHECK_STR(sd_config_get_string(c, "output.table"), "/abs/k.csv", "absolute path unchanged");
    CHECK(sd_config_set(c, "output.table=", err, sizeof err) == 0, "--set empty path");
    CHECK_STR(sd_config_get_string(c, "output.table"), "", "empty path stays empty");
    sd_config_free(c);
}

/* ------------------------------------------------ inline file contents */

static void test_empty_and_comments(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(load_text(c, "") == 0, "empty file is fine");
    CHECK(load_text(c, "\n\n; only comments\n# here\n   \n") == 0, "comment-only file");
    CHECK(load_text(c, "[model]\n[solver]\n") == 0, "empty sections");
    CHECK_STR(origin(c, "model.omega"), "default", "still defaults");
    sd_config_free(c);
}

static void test_line_numbers(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    /* BOM, CRLF, blank and comment lines, no final newline. */
    int rc = load_text(c, "\xEF\xBB\xBF; head\r\n\r\n[model]\r\n# x\r\n\r\nomega=3\r\n"
                          "[solver]\r\nsteps = 7 ; seven\r\nmethod = euler");
    CHECK(rc == 0, "BOM + CRLF file loads");
    if (rc)
        fprintf(stderr, "    %s\n", err);
    CHECK_STR(origin(c, "model.omega"), "cfg.ini:6", "line of omega");
    CHECK_STR(origin(c, "solver.steps"), "cfg.ini:8", "line of steps");
    CHECK_STR(origin(c, "solver.method"), "cfg.ini:9", "line of last line without newline");
    CHECK(sd_config_get_enum(c, "solver.method") == 2, "euler");
    sd_config_free(c);
}

static void test_no_continuation(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    /* Python configparser would fold "  load = 3" into omega's value. */
    int rc = load_text(c, "[model]\nomega = 2\n  load = 3\n");
    CHECK(rc == 0, "indented line is a key");
    CHECK(sd_config_get_double(c, "model.omega") == 2.0, "omega not continued");
    CHECK(sd_config_get_double(c, "model.load") == 3.0, "indented load");
    CHECK_STR(origin(c, "model.load"), "cfg.ini:3", "indented load line");
    sd_config_free(c);
    expect_load_error("[output]\nlabel = a\n    b\n", SD_CFG_ERR_SYNTAX,
                      "cfg.ini:3: malformed line 'b' (allowed: key = value, [section], "
                      "; comment or # comment)", "continuation text is rejected");
}

static void test_syntax_errors(void)
{
    expect_load_error("[model]\nomega 5\n", SD_CFG_ERR_SYNTAX,
                      "cfg.ini:2: malformed line 'omega 5' (allowed: key = value, [section], "
                      "; comment or # comment)", "malformed line");
    expect_load_error("[model]\n\nomega = 1\nload\n", SD_CFG_ERR_SYNTAX,
                      "cfg.ini:4: malformed line 'load' (allowed: key = value, [section], "
                      "; comment or # comment)", "malformed last line");
    expect_load_error("[model]\n = 5\n", SD_CFG_ERR_SYNTAX,
                      "cfg.ini:2: malformed line '= 5': missing key name (allowed: key = value)",
                      "missing key name");
    expect_load_error("\n[model\nomega = 1\n", SD_CFG_ERR_SYNTAX,
                      "cfg.ini:2: malformed section header '[model': missing ']' "
                      "(allowed: [section])", "header without ]");
    expect_load_error("[model] x\n", SD_CFG_ERR_SYNTAX,
                      "cfg.ini:1: malformed section header '[model] x': text after ']' "
                      "(allowed: [section])", "header with trailing text");
    expect_load_error("; top\nomega = 5\n[model]\n", SD_CFG_ERR_NO_SECTION,
                      "cfg.ini:2: omega: key outside any section, it belongs in [model] "
                      "(allowed: a [section] header first)", "key outside any section");
}

static void test_unknown_names(void)
{
    expect_load_error("[model]\nomega = 1\n\n[solver]\nsteps = 3\n\nomega = 2\n",
                      SD_CFG_ERR_UNKNOWN_KEY,
                      "cfg.ini:7: solver.omega: unknown key, it belongs in [model] "
                      "(allowed: steps, method, adaptive, shift)", "key in the wrong section");
    expect_load_error("[model]\n\n\n\n\n\nomgea = 2\n", SD_CFG_ERR_UNKNOWN_KEY,
                      "cfg.ini:7: model.omgea: unknown key, did you mean 'omega'? "
                      "(allowed: omega, load, zeta, offset)", "unknown key with suggestion");
    expect_load_error("[model]\nspeed = 2\n", SD_CFG_ERR_UNKNOWN_KEY,
                      "cfg.ini:2: model.speed: unknown key (allowed: omega, load, zeta, offset)",
                      "unknown key without suggestion");
    expect_load_error("[model]\n[Solver]\n", SD_CFG_ERR_UNKNOWN_SECTION,
                      "cfg.ini:2: [Solver]: unknown section, did you mean [solver]? "
                      "(allowed: model, solver, output)", "empty unknown section still reported");
    expect_load_error("[]\n", SD_CFG_ERR_UNKNOWN_SECTION,
                      "cfg.ini:1: []: unknown section (allowed: model, solver, output)",
                      "empty section name");
}

static void test_duplicate(void)
{
    expect_load_error("[model]\nomega = 1\n[solver]\nsteps = 2\n[model]\nomega = 3\n",
                      SD_CFG_ERR_DUPLICATE,
                      "cfg.ini:6: model.omega: duplicate key, first set at line 2",
                      "duplicate key across repeated section");
    /* A second file may override the first: that is not a duplicate. */
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(load_text(c, "[model]\nomega = 1\nload = 9\n") == 0, "first file");
    FILE *f = fopen("second.ini", "w");
    fputs("[model]\n\nomega = 2\n", f);
    fclose(f);
    CHECK(sd_config_load_file(c, "second.ini", err, sizeof err) == 0, "second file");
    CHECK(sd_config_get_double(c, "model.omega") == 2.0, "second file wins");
    CHECK_STR(origin(c, "model.omega"), "second.ini:3", "origin from second file");
    CHECK_STR(origin(c, "model.load"), "cfg.ini:3", "origin from first file kept");
    sd_config_free(c);
}

static void test_number_errors(void)
{
    expect_load_error("[model]\n\n\n\n\n\n\n\n\n\n\nomega = abc\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:12: model.omega: not a number 'abc' (allowed: real > 0)",
                      "not a number");
    expect_load_error("[model]\nomega = 1.2x\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: model.omega: not a number '1.2x': unexpected 'x' after '1.2' "
                      "(allowed: real > 0)", "trailing garbage");
    expect_load_error("[model]\nomega = 1,5\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: model.omega: not a number '1,5': unexpected ',5' after '1' "
                      "(allowed: real > 0)", "decimal comma");
    expect_load_error("[model]\nomega = 5 rad/s\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: model.omega: not a number '5 rad/s': unexpected ' rad/s' "
                      "after '5' (allowed: real > 0)", "unit in the value");
    expect_load_error("[model]\nomega = nan\n", SD_CFG_ERR_NONFINITE,
                      "cfg.ini:2: model.omega: not a finite number 'nan' (allowed: real > 0)", "nan");
    expect_load_error("[model]\noffset = -Infinity\n", SD_CFG_ERR_NONFINITE,
                      "cfg.ini:2: model.offset: not a finite number '-Infinity' "
                      "(allowed: any finite real)", "-inf");
    expect_load_error("[model]\nomega = 1e999\n", SD_CFG_ERR_NONFINITE,
                      "cfg.ini:2: model.omega: number overflows a double '1e999' "
                      "(allowed: real > 0)", "overflow");
    expect_load_error("[model]\nomega =\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: model.omega: missing value (allowed: real > 0)", "missing value");
    expect_load_error("[model]\nomega = ; nothing\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: model.omega: missing value (allowed: real > 0)",
                      "value that is only a comment");
}

static void test_int_errors(void)
{
    expect_load_error("[solver]\nsteps = 2.5\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: solver.steps: not an integer '2.5' "
                      "(allowed: integer in [1, 1000000])", "fractional int");
    expect_load_error("[solver]\nsteps = 1e3\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: solver.steps: not an integer '1e3' "
                      "(allowed: integer in [1, 1000000])", "exponent int");
    expect_load_error("[solver]\nshift = 99999999999999999999999\n", SD_CFG_ERR_RANGE,
                      "cfg.ini:2: solver.shift: out of range '99999999999999999999999' "
                      "(allowed: any integer)", "int overflow");
    expect_load_error("[solver]\nsteps = 0\n", SD_CFG_ERR_RANGE,
                      "cfg.ini:2: solver.steps: out of range '0' (allowed: integer in [1, 1000000])",
                      "int below range");
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(load_text(c, "[solver]\nsteps = +1000000\nshift = -7\n") == 0, "int bounds inclusive");
    CHECK(sd_config_get_int(c, "solver.steps") == 1000000, "steps max");
    CHECK(sd_config_get_int(c, "solver.shift") == -7, "negative int");
    sd_config_free(c);
}

static void test_range(void)
{
    expect_load_error("[model]\nomega = 0\n", SD_CFG_ERR_RANGE,
                      "cfg.ini:2: model.omega: out of range '0' (allowed: real > 0)", "open min");
    expect_load_error("[model]\nload = -1e-300\n", SD_CFG_ERR_RANGE,
                      "cfg.ini:2: model.load: out of range '-1e-300' (allowed: real >= 0)",
                      "closed min");
    expect_load_error("[model]\nzeta = 1\n", SD_CFG_ERR_RANGE,
                      "cfg.ini:2: model.zeta: out of range '1' (allowed: real in [0, 1))", "open max");
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(load_text(c, "[model]\nload = 0\nzeta = 0.99999999999999989\nomega = 4.9e-324\n") == 0,
          "boundary values inside");
    CHECK(sd_config_get_double(c, "model.zeta") == nextafter(1.0, 0.0), "largest zeta < 1");
    CHECK(sd_config_get_double(c, "model.omega") == 4.9e-324, "denormal accepted");
    sd_config_free(c);
}

static void test_bool_enum(void)
{
    static const char *const words[] = { "true", "false", "on", "off", "yes", "no", "1", "0" };
    sd_config *c = sd_config_alloc(schema, NKEYS);
    for (int i = 0; i < 8; ++i) {
        char text[64];
        snprintf(text, sizeof text, "[solver]\nadaptive = %s\n", words[i]);
        CHECK(load_text(c, text) == 0, "bool word");
        CHECK(sd_config_get_bool(c, "solver.adaptive") == (i % 2 == 0), "bool value");
    }
    sd_config_free(c);
    expect_load_error("[solver]\nadaptive = True\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: solver.adaptive: not a boolean 'True' "
                      "(allowed: true|false|on|off|yes|no|1|0)", "bool is case-sensitive");
    expect_load_error("[solver]\nmethod = RK45\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: solver.method: unknown choice 'RK45', did you mean 'rk45'? "
                      "(allowed: rk45|newmark|euler)", "enum case-sensitive, suggested");
    expect_load_error("[solver]\nmethod = verlet\n", SD_CFG_ERR_TYPE,
                      "cfg.ini:2: solver.method: unknown choice 'verlet' "
                      "(allowed: rk45|newmark|euler)", "enum unknown");
}

static void test_strings(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(load_text(c, "[output]\nlabel = a;b#c = d:e  ; comment\n") == 0, "string with ;# inside");
    CHECK_STR(sd_config_get_string(c, "output.label"), "a;b#c = d:e", "string value kept");
    CHECK(load_text(c, "[output]\nlabel =\n") == 0, "empty string");
    CHECK_STR(sd_config_get_string(c, "output.label"), "", "empty string value");
    sd_config_free(c);
}

static void test_binary(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    int rc = load_bytes(c, "[model]\nomega = 1\nlo\0ad = 2\n", 26);
    CHECK(rc == SD_CFG_ERR_BINARY, "NUL code");
    CHECK_STR(err, "cfg.ini:3: NUL byte at column 3: not a text file", "NUL byte");
    rc = load_bytes(c, "\x7f" "ELF\x02\x01", 6);
    CHECK(rc == SD_CFG_ERR_BINARY, "ELF code");
    CHECK_STR(err, "cfg.ini:1: control byte 0x7f at column 1: not a text file", "ELF header");
    rc = load_text(c, "[model]\romega = 1\r");
    CHECK(rc == SD_CFG_ERR_BINARY, "CR-only code");
    CHECK_STR(err, "cfg.ini:1: carriage return inside the line at column 8: not a text file "
                   "with LF or CRLF line ends", "old Mac line ends");
    CHECK_STR(origin(c, "model.omega"), "default", "nothing applied");
    sd_config_free(c);
}

static void test_long_lines(void)
{
    enum { MAX = SD_CONFIG_LINE_MAX };
    char *text = malloc(MAX + 64);
    char *want = malloc(MAX + 64);
    sd_config *c = sd_config_alloc(schema, NKEYS);

    /* Exactly MAX bytes: "label = " + value; well beyond inih's 200. */
    size_t head = strlen("label = ");
    size_t vlen = MAX - head;
    memset(want, 'v', vlen);
    want[0] = 'A';
    want[vlen - 1] = 'Z';
    want[vlen] = '\0';
    snprintf(text, MAX + 64, "[output]\nlabel = %s\n[model]\nomega = 7\n", want);
    CHECK(load_text(c, text) == 0, "line of exactly SD_CONFIG_LINE_MAX");
    CHECK_STR(sd_config_get_string(c, "output.label"), want, "long value recovered in full");
    CHECK(sd_config_get_double(c, "model.omega") == 7.0, "line after long line");
    CHECK_STR(origin(c, "model.omega"), "cfg.ini:4", "line count after long line");

    /* Long value with an inline comment past inih's buffer. */
    memset(want, 'w', 300);
    want[300] = '\0';
    snprintf(text, MAX + 64, "[output]\nlabel =   %s   ; %s\n", want, want);
    CHECK(load_text(c, text) == 0, "long line with comment");
    CHECK_STR(sd_config_get_string(c, "output.label"), want, "comment cut after long value");

    /* Value beyond inih's buffer after a run of blanks. */
    memset(text, 0, MAX + 64);
    strcpy(text, "[output]\nlabel =");
    memset(text + strlen(text), ' ', 300);
    strcat(text, "far away\t\n");
    CHECK(load_text(c, text) == 0, "blanks before value");
    CHECK_STR(sd_config_get_string(c, "output.label"), "far away", "value after 300 blanks");

    /* Line 2 of MAX + 1 bytes. */
    memset(text, ' ', 8 + MAX + 1);
    memcpy(text, "[model]\n", 8);
    text[8 + MAX + 1] = '\n';
    text[8 + MAX + 2] = '\0';
    memcpy(text + 8, "omega = 1", 9);
    CHECK(load_text(c, text) == SD_CFG_ERR_LONG_LINE, "too long code");
    CHECK_STR(err, "cfg.ini:2: line too long (more than 4096 bytes)", "line too long");

    /* A long number is still validated in full, not as inih's prefix. */
    memset(text, 0, MAX + 64);
    strcpy(text, "[model]\nomega = 1");
    memset(text + strlen(text), '0', 300);
    strcat(text, "x\n");
    CHECK(load_text(c, text) == SD_CFG_ERR_TYPE, "long bad number code");
    CHECK(strncmp(err, "cfg.ini:2: model.omega: not a number '1000", 42) == 0
              && strstr(err, "...': unexpected 'x' after '1000") != NULL,
          "long bad number message");
    sd_config_free(c);
    free(text);
    free(want);
}

static void test_set(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(load_text(c, "[model]\nomega = 1\nload = 2\n") == 0, "base file");
    CHECK(sd_config_set(c, " model.omega = 3.5 ", err, sizeof err) == 0, "--set trimmed");
    CHECK_STR(err, "", "no message on success");
    CHECK(sd_config_get_double(c, "model.omega") == 3.5, "--set overrides file");
    CHECK_STR(origin(c, "model.omega"), "--set", "origin --set");
    CHECK_STR(origin(c, "model.load"), "cfg.ini:3", "other key keeps file origin");
    CHECK(sd_config_set(c, "model.omega=4", err, sizeof err) == 0, "second --set");
    CHECK(sd_config_get_double(c, "model.omega") == 4.0, "last --set wins");
    /* A file loaded after --set takes over again. */
    CHECK(load_text(c, "[model]\n\nomega = 5\n") == 0, "file after --set");
    CHECK_STR(origin(c, "model.omega"), "cfg.ini:3", "file after --set origin");
    CHECK(sd_config_set(c, "output.label=a b", err, sizeof err) == 0, "string with space");
    CHECK_STR(sd_config_get_string(c, "output.label"), "a b", "string --set");
    sd_config_free(c);

    expect_set_error("model.omega=abc", SD_CFG_ERR_TYPE,
                     "--set model.omega=abc: not a number 'abc' (allowed: real > 0)", "--set nan text");
    expect_set_error("model.omega=-2", SD_CFG_ERR_RANGE,
                     "--set model.omega=-2: out of range '-2' (allowed: real > 0)", "--set range");
    expect_set_error("model.omega=inf", SD_CFG_ERR_NONFINITE,
                     "--set model.omega=inf: not a finite number 'inf' (allowed: real > 0)", "--set inf");
    expect_set_error("omega=5", SD_CFG_ERR_SYNTAX,
                     "--set omega=5: expected section.key=value, did you mean model.omega?",
                     "--set without section");
    expect_set_error("model.omega", SD_CFG_ERR_SYNTAX,
                     "--set model.omega: expected section.key=value", "--set without =");
    expect_set_error(".omega=1", SD_CFG_ERR_SYNTAX,
                     "--set .omega=1: expected section.key=value", "--set empty section");
    expect_set_error("modle.omega=5", SD_CFG_ERR_UNKNOWN_SECTION,
                     "--set modle.omega=5: unknown section, did you mean [model]? "
                     "(allowed: model, solver, output)", "--set unknown section");
    expect_set_error("model.omgea=5", SD_CFG_ERR_UNKNOWN_KEY,
                     "--set model.omgea=5: unknown key, did you mean 'omega'? "
                     "(allowed: omega, load, zeta, offset)", "--set unknown key");
    expect_set_error("solver.method=Euler", SD_CFG_ERR_TYPE,
                     "--set solver.method=Euler: unknown choice 'Euler', did you mean 'euler'? "
                     "(allowed: rk45|newmark|euler)", "--set enum");
    expect_set_error("output.label=x ;y", SD_CFG_ERR_TYPE,
                     "--set output.label=x ;y: unusable string 'x ;y': contains a comment "
                     "character after whitespace (allowed: text without control characters, "
                     "not starting with ';' or '#' nor having them after a space)",
                     "--set string that would not read back");
    expect_set_error("output.label=a\nb", SD_CFG_ERR_TYPE,
                     "--set output.label=a?b: unusable string 'a?b': contains a control "
                     "character (allowed: text without control characters, not starting with "
                     "';' or '#' nor having them after a space)", "--set newline is one line");
}

static void test_config_error(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(load_text(c, "[model]\n\n\nomega = 10\nload = 20\n") == 0, "file");
    CHECK(sd_config_set(c, "model.load=30", err, sizeof err) == 0, "set");
    int rc = sd_config_error(c, "model.omega", err, sizeof err, "must exceed %s (%g)", "model.load", 30.0);
    CHECK(rc == SD_CFG_ERR_INVALID, "sd_config_error code");
    CHECK_STR(err, "cfg.ini:4: model.omega: must exceed model.load (30)", "error from file origin");
    sd_config_error(c, "model.load", err, sizeof err, "too large");
    CHECK_STR(err, "--set model.load=30: too large", "error from --set origin");
    sd_config_error(c, "solver.steps", err, sizeof err, "too few");
    CHECK_STR(err, "solver.steps (default): too few", "error from default");
    char buf[128];
    CHECK_STR(sd_config_allowed(c, "model.zeta", buf, sizeof buf), "real in [0, 1)", "allowed text");
    CHECK_STR(sd_config_allowed(c, "solver.method", buf, sizeof buf), "rk45|newmark|euler", "allowed enum");
    /* Small buffers truncate but stay terminated. */
    char tiny[8];
    sd_config_error(c, "model.omega", tiny, sizeof tiny, "x");
    CHECK_STR(tiny, "cfg.ini", "truncated message");
    sd_config_free(c);
}

/* Write c, load into a fresh config, compare every value bit for bit. */
static void round_trip(const sd_config *c, int with_comments, const char *what)
{
    remove("rt.ini");
    FILE *f = fopen("rt.ini", "w");
    CHECK(sd_config_write(c, f, with_comments) == 0, what);
    fclose(f);
    sd_config *d = sd_config_alloc(schema, NKEYS);
    int rc = sd_config_load_file(d, "rt.ini", err, sizeof err);
    CHECK(rc == 0, what);
    if (rc)
        fprintf(stderr, "    %s\n", err);
    for (size_t i = 0; i < NKEYS; ++i) {
        char name[128];
        snprintf(name, sizeof name, "%s.%s", schema[i].section, schema[i].key);
        int same = 0;
        switch (schema[i].type) {
        case SD_CFG_DOUBLE: {
            double a = sd_config_get_double(c, name), b = sd_config_get_double(d, name);
            same = memcmp(&a, &b, sizeof a) == 0;
            break;
        }
        case SD_CFG_INT: same = sd_config_get_int(c, name) == sd_config_get_int(d, name); break;
        case SD_CFG_BOOL: same = sd_config_get_bool(c, name) == sd_config_get_bool(d, name); break;
        case SD_CFG_ENUM: same = sd_config_get_enum(c, name) == sd_config_get_enum(d, name); break;
        case SD_CFG_STRING:
            same = strcmp(sd_config_get_string(c, name), sd_config_get_string(d, name)) == 0;
            break;
        }
        CHECK(same, name);
    }
    sd_config_free(d);
}

static void test_round_trip(void)
{
    sd_config *c = sd_config_alloc(schema, NKEYS);
    round_trip(c, 1, "defaults round trip");
    static const char *const sets[] = {
        "model.omega=0.1", "model.load=1.7976931348623157e308", "model.zeta=0.3333333333333333",
        "model.offset=-0.0", "solver.steps=999999", "solver.method=euler",
        "solver.adaptive=off", "solver.shift=-9223372036854775807", "output.table=k/../t.csv",
        "output.label=x;y #z",
    };
    /* "x;y #z" would not read back, so it must be refused... */
    for (size_t i = 0; i < sizeof sets / sizeof *sets - 1; ++i) {
        int rc = sd_config_set(c, sets[i], err, sizeof err);
        CHECK(rc == 0, sets[i]);
        if (rc)
            fprintf(stderr, "    %s\n", err);
    }
    CHECK(sd_config_set(c, sets[sizeof sets / sizeof *sets - 1], err, sizeof err) == SD_CFG_ERR_TYPE,
          "unreadable string refused");
    CHECK(sd_config_set(c, "output.label=x;y#z", err, sizeof err) == 0, "but ; and # inside are fine");
    round_trip(c, 1, "--set values round trip with comments");
    round_trip(c, 0, "--set values round trip without comments");
    double r = 1.0;
    for (int i = 0; i < 200; ++i) {
        r = r * 1.6180339887498949 + 1e-7; /* assorted mantissas */
        if (r > 1e6)
            r /= 1e6;
        char a[64];
        snprintf(a, sizeof a, "model.offset=%.17g", r * (i % 2 ? -1 : 1) * pow(10.0, i % 40 - 20));
        sd_config_set(c, a, err, sizeof err);
        round_trip(c, 0, "assorted doubles round trip");
    }

    /* The written form itself. */
    sd_config_free(c);
    c = sd_config_alloc(schema, NKEYS);
    sd_config_set(c, "model.zeta=0.1", err, sizeof err);
    FILE *f = fopen("w.ini", "w+");
    sd_config_write(c, f, 1);
    rewind(f);
    char text[4096];
    size_t n = fread(text, 1, sizeof text - 1, f);
    text[n] = '\0';
    fclose(f);
    CHECK(strncmp(text, "[model]\n# Pinion speed [rad/s] (allowed: real > 0) default: 100\n"
                        "omega = 100\n", 64) == 0, "commented form");
    CHECK(strstr(text, "# Damping ratio (allowed: real in [0, 1)) default: 0.05\nzeta = 0.1\n") != NULL,
          "shortest round-trip double");
    CHECK(strstr(text, "\n\n[solver]\n") != NULL, "blank line between sections");
    CHECK(strstr(text, "# Stiffness table (allowed: file path without control characters, not "
                       "starting with ';' or '#' nor having them after a space) default: (empty)\n"
                       "table =\n") != NULL, "empty string written");
    sd_config_free(c);
}

static void test_locale(void)
{
    /* Only meaningful where a decimal-comma locale is installed. */
    const char *names[] = { "de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "C.UTF-8" };
    const char *got = NULL;
    for (size_t i = 0; i < 4 && !got; ++i)
        got = setlocale(LC_NUMERIC, names[i]);
    sd_config *c = sd_config_alloc(schema, NKEYS);
    CHECK(sd_config_set(c, "model.omega=1.5", err, sizeof err) == 0, "1.5 under any locale");
    CHECK(sd_config_get_double(c, "model.omega") == 1.5, "C-locale strtod");
    round_trip(c, 1, "round trip under locale");
    sd_config_free(c);
    setlocale(LC_NUMERIC, "C");
}

static void test_schema_check(void)
{
    static const sd_config_key bad_default[] = {
        { "model", "omega", SD_CFG_DOUBLE, "0", .min = 0, .flags = SD_CFG_MIN_OPEN },
    };
    static const sd_config_key dup[] = {
        { "a", "x", SD_CFG_INT, "1", .doc = "" }, { "a", "x", SD_CFG_INT, "2", .doc = "" },
    };
    static const sd_config_key noenum[] = { { "a", "m", SD_CFG_ENUM, "p", .doc = "" } };
    static const sd_config_key badname[] = { { "a b", "m", SD_CFG_INT, "1", .doc = "" } };
    static const sd_config_key pathint[] = { { "a", "m", SD_CFG_INT, "1", .flags = SD_CFG_PATH } };
    CHECK(sd_config_schema_check(schema, NKEYS, err, sizeof err) == 0, "test schema is valid");
    CHECK(sd_config_schema_check(bad_default, 1, err, sizeof err) == SD_CFG_ERR_SCHEMA, "bad default");
    CHECK_STR(err, "schema[0] model.omega: default '0': out of range '0' (allowed: real > 0)",
              "bad default message");
    CHECK(sd_config_alloc(bad_default, 1) == NULL, "alloc refuses bad schema");
    CHECK(sd_config_schema_check(dup, 2, err, sizeof err) == SD_CFG_ERR_SCHEMA, "dup");
    CHECK_STR(err, "schema[1] a.x: duplicate entry", "dup message");
    CHECK(sd_config_schema_check(noenum, 1, err, sizeof err) == SD_CFG_ERR_SCHEMA, "enum");
    CHECK_STR(err, "schema[0] a.m: enum without choices", "enum message");
    CHECK(sd_config_schema_check(badname, 1, err, sizeof err) == SD_CFG_ERR_SCHEMA, "name");
    CHECK_STR(err, "schema[0] bad name 'a b'.'m' (allowed: 1..48 of A-Z a-z 0-9 _ -)", "name message");
    CHECK(sd_config_schema_check(pathint, 1, err, sizeof err) == SD_CFG_ERR_SCHEMA, "path int");
    /* A missing name is refused before the key index reads the names. */
    static const sd_config_key nokey[] = { { "model", NULL, SD_CFG_DOUBLE, "1", .doc = "" } };
    CHECK(sd_config_alloc(nokey, 1) == NULL, "alloc refuses a schema entry without a key name");
    CHECK(sd_config_alloc(NULL, 1) == NULL, "alloc refuses a NULL schema of one entry");
    sd_config *c = sd_config_alloc(NULL, 0);
    CHECK(c != NULL, "empty schema");
    CHECK(load_text(c, "[x]\n") == SD_CFG_ERR_UNKNOWN_SECTION, "empty schema knows no section");
    CHECK_STR(err, "cfg.ini:1: [x]: unknown section (allowed: )", "empty schema message");
    sd_config_free(c);
}

/* Deterministic random files; only requirement: no crash, and any failure
 * is a known code with a non-empty single-line message. */
static void test_fuzz(void)
{
    static const char alphabet[] = "[]=:;# \t\n\r.0123456789eE+-xmodelomegasolverstepsmethod"
                                   "rk45adaptiveyesoutputlabeltable/\\\"'\xEF\xBB\xBF";
    uint64_t state = 0x9E3779B97F4A7C15u;
    char *buf = malloc(SD_CONFIG_LINE_MAX * 2 + 16);
    sd_config *c = sd_config_alloc(schema, NKEYS);
    int bad = 0, ok = 0;
    for (int iter = 0; iter < 3000; ++iter) {
        size_t len;
        int mode = iter % 3;
        state = state * 6364136223846793005u + 1442695040888963407u;
        len = (size_t)(state >> 33) % (mode == 2 ? SD_CONFIG_LINE_MAX * 2 : 400);
        for (size_t i = 0; i < len; ++i) {
            state = state * 6364136223846793005u + 1442695040888963407u;
            unsigned r = (unsigned)(state >> 40);
            if (mode == 0)
                buf[i] = (char)(r & 0xff);                         /* raw bytes */
            else if (mode == 1)
                buf[i] = alphabet[r % (sizeof alphabet - 1)];      /* INI-ish */
            else
                buf[i] = (r % 50 == 0) ? '\n' : alphabet[r % (sizeof alphabet - 1)];
        }
        int rc = load_bytes(c, buf, len);
        if (rc == 0)
            ++ok;
        else if (rc < SD_CFG_ERR_READ || rc > SD_CFG_ERR_SCHEMA || !err[0] || strchr(err, '\n')
                 || strncmp(err, "cfg.ini", 7) != 0)
            ++bad;
        else if (strlen(err) >= 16 && strcmp(err + strlen(err) - 16, ": malformed line") == 0)
            ++bad; /* the fallback for inih errors the reader missed */
        round_trip(c, iter & 1, "fuzz state round trips");
    }
    CHECK(bad == 0, "fuzz: every failure is a known code with a one-line message");
    CHECK(ok > 0, "fuzz: some random files are valid");
    sd_config_free(c);
    free(buf);
}

/* SD_CFG_OPTIONAL: starts not given (getter: the fallback default, or NaN
 * without one), an empty value makes it not given again, the writer writes
 * it empty and that reads back not given; given-ness vs at-default. */
static void test_optional(void)
{
    static const sd_config_key os[] = {
        { "op", "speed", SD_CFG_DOUBLE, "", .min = 0, .flags = SD_CFG_MIN_OPEN | SD_CFG_OPTIONAL, .unit = "rpm", .doc = "speed" },
        { "op", "omega", SD_CFG_DOUBLE, "1.2", .min = 0, .flags = SD_CFG_MIN_OPEN | SD_CFG_OPTIONAL, .doc = "ratio" },
        { "op", "phase", SD_CFG_DOUBLE, "0", .doc = "plain" },
    };
    sd_config *c = sd_config_alloc(os, 3);
    CHECK(c != NULL, "optional schema accepted");
    if (!c) return;
    CHECK(isnan(sd_config_get_double(c, "op.speed")), "not given, no fallback: NaN");
    CHECK(sd_config_get_double(c, "op.omega") == 1.2, "not given: the fallback default");
    CHECK(!sd_config_given(c, "op.speed") && !sd_config_given(c, "op.omega") && !sd_config_given(c, "op.phase"),
          "nothing given at the start");
    CHECK(sd_config_at_default(c, "op.omega") && sd_config_at_default(c, "op.phase"), "at default at the start");
    CHECK(load_text(c, "[op]\nspeed = 3000\nomega =\nphase = 0\n") == 0, "empty optional value loads");
    CHECK(sd_config_given(c, "op.speed") && sd_config_get_double(c, "op.speed") == 3000.0, "speed given");
    CHECK(!sd_config_given(c, "op.omega"), "omega = (empty): not given");
    CHECK(sd_config_given(c, "op.phase") && sd_config_at_default(c, "op.phase"), "phase given, at its default value");
    CHECK(sd_config_set(c, "op.speed=", err, sizeof err) == 0 && !sd_config_given(c, "op.speed"), "--set key= unsets");
    CHECK(sd_config_set(c, "op.omega=2", err, sizeof err) == 0 && sd_config_given(c, "op.omega") &&
              !sd_config_at_default(c, "op.omega"),
          "--set omega=2: given, not at default");
    char *text = sd_config_text(c, 0);
    CHECK(text && strstr(text, "speed =\n") && strstr(text, "omega = 2\n"), "written: not given is empty");
    sd_config *d = sd_config_alloc(os, 3);
    CHECK(d && text && sd_config_load_text(d, "w", text, err, sizeof err) == 0 && !sd_config_given(d, "op.speed") &&
              sd_config_get_double(d, "op.omega") == 2.0,
          "the written text reads back: speed not given, omega 2");
    free(text);
    sd_config_free(d);
    char al[128];
    CHECK_STR(sd_config_allowed(c, "op.speed", al, sizeof al), "real > 0, or empty: not given", "allowed text");
    sd_config_free(c);
    static const sd_config_key bad[] = {{ "op", "n", SD_CFG_INT, "", .flags = SD_CFG_OPTIONAL, .doc = "x" }};
    CHECK(sd_config_schema_check(bad, 1, err, sizeof err) == SD_CFG_ERR_SCHEMA && strstr(err, "SD_CFG_OPTIONAL"),
          "OPTIONAL on a non-real key is a schema error");
    static const sd_config_key empty[] = {{ "op", "x", SD_CFG_DOUBLE, "", .doc = "x" }};
    CHECK(sd_config_schema_check(empty, 1, err, sizeof err) == SD_CFG_ERR_SCHEMA, "empty default without OPTIONAL");
}

/* The getters' index (a hash of "section.key"): on spurdyn's whole schema
 * each name reaches its own slot. Every key is set in turn to its default
 * text (in a copy's index too), and only that key then reads as given; a
 * name mapped to another slot, or not found, fails (or aborts). Optional
 * keys whose default is empty stay "not given" when set to it: skipped. */
static void test_index_whole_schema(void)
{
    size_t n;
    const sd_config_key *k = sd_schema(&n);
    size_t set = 0, wrong = 0;
    char name[128], assign[512];
    for (size_t i = 0; i < n; ++i) {
        sd_config *c = sd_config_alloc(k, n);
        snprintf(assign, sizeof assign, "%s.%s=%s", k[i].section, k[i].key, k[i].def);
        snprintf(name, sizeof name, "%s.%s", k[i].section, k[i].key);
        if (!c || sd_config_set(c, assign, err, sizeof err) != 0 || !sd_config_given(c, name)) {
            sd_config_free(c);
            continue;
        }
        sd_config *d = sd_config_copy(c);
        ++set;
        for (size_t j = 0; j < n; ++j) {
            snprintf(name, sizeof name, "%s.%s", k[j].section, k[j].key);
            wrong += sd_config_given(c, name) != (i == j) || !d || sd_config_given(d, name) != (i == j);
        }
        sd_config_free(d);
        sd_config_free(c);
    }
    printf("index: %zu of %zu keys set in turn\n", set, n);
    CHECK(set > n / 2, "most keys can be set to their default text");
    CHECK(wrong == 0, "every name reaches its own slot (alloc and copy)");
}

int main(void)
{
    test_defaults();
    test_good_file();
    test_copy_and_text();
    test_index_whole_schema();
    test_unknown_section_fixture();
    test_missing_file();
    test_paths_from_file();

    char tmpl[] = "/tmp/spurdyn_test_config_XXXXXX";
    char *dir = mkdtemp(tmpl);
    if (!dir || chdir(dir) != 0) {
        perror("temporary directory");
        return 1;
    }
    test_empty_and_comments();
    test_line_numbers();
    test_no_continuation();
    test_syntax_errors();
    test_unknown_names();
    test_duplicate();
    test_number_errors();
    test_int_errors();
    test_range();
    test_bool_enum();
    test_strings();
    test_binary();
    test_long_lines();
    test_set();
    test_config_error();
    test_round_trip();
    test_locale();
    test_schema_check();
    test_optional();
    test_fuzz();

    static const char *const files[] = { "cfg.ini", "second.ini", "rt.ini", "w.ini" };
    for (size_t i = 0; i < sizeof files / sizeof *files; ++i)
        remove(files[i]);
    if (chdir("/") != 0 || rmdir(dir) != 0)
        perror(dir);
    return check_report("test_config");
}
