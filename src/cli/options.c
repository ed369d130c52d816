/* options.c — the command-specific options that sweep, response, map and
 * basins share (cli.h): taking "--name VALUE" options out of argv before
 * the common parser sees it, and reading the one-parameter range of a
 * sweep or response (--param --from --to --points --direction --impact),
 * --threads, the "A:B:N" ranges and the numbers, each with the same
 * one-line errors. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "spurdyn/sweep.h"

int cli_take_flag(int *argc, char **argv, const char *flag)
{
    int found = 0, n = 0;
    for (int i = 0; i < *argc; ++i) {
        if (!strcmp(argv[i], flag)) found = 1;
        else argv[n++] = argv[i];
    }
    *argc = n;
    return found;
}

int cli_take_values(int *argc, char **argv, const char *cmd, const cli_value_option *opts)
{
    int n = 0;
    for (int i = 0; i < *argc; ++i) {
        const cli_value_option *o = opts;
        while (o->name && strcmp(o->name, argv[i])) ++o;
        if (!o->name) argv[n++] = argv[i];
        else if (i + 1 >= *argc) CLI_USAGE("%s: %s needs a value (allowed: %s)", cmd, o->name, o->allowed);
        else *o->value = argv[++i];
    }
    *argc = n;
    return 0;
}

int cli_parse_real(const char *s, double *v)
{
    char *end;
    *v = strtod(s, &end);
    return end == s || *end || !isfinite(*v);
}

/* cli_parse_real, refusing an out-of-range (ERANGE) value too; 1 on success. */
static int parse_double(const char *s, double *v)
{
    errno = 0;
    return !cli_parse_real(s, v) && errno == 0;
}

int cli_parse_long(const char *s, long *v)
{
    char *end;
    errno = 0;
    *v = strtol(s, &end, 10);
    return end != s && *end == '\0' && errno == 0;
}

int cli_parse_range(const char *text, double *a, double *b, long *n)
{
    char buf[256];
    if (strlen(text) >= sizeof buf) return 0;
    snprintf(buf, sizeof buf, "%s", text);
    char *p1 = strchr(buf, ':');
    char *p2 = p1 ? strchr(p1 + 1, ':') : NULL;
    if (!p2 || strchr(p2 + 1, ':')) return 0;
    *p1 = *p2 = '\0';
    return parse_double(buf, a) && parse_double(p1 + 1, b) && cli_parse_long(p2 + 1, n);
}

int cli_parse_threads(const char *cmd, const char *text, int *threads)
{
    long nt = 0;
    if (text && (!cli_parse_long(text, &nt) || nt < 1 || nt > 1024))
        CLI_USAGE("%s: --threads '%s': invalid (allowed: integer in [1, 1024])", cmd, text);
    *threads = (int)nt;
    return 0;
}

int cli_parse_param_range(const char *cmd, const cli_param_range_text *t, cli_param_range *r)
{
    if (!t->param) CLI_USAGE("%s: --param is required (allowed: a real-valued section.key, e.g. model.omega)", cmd);
    if (!t->from) CLI_USAGE("%s: --from is required (allowed: real)", cmd);
    if (!t->to) CLI_USAGE("%s: --to is required (allowed: real)", cmd);
    if (!t->points) CLI_USAGE("%s: --points is required (allowed: integer >= 2)", cmd);
    if (!parse_double(t->from, &r->from)) CLI_USAGE("%s: --from '%s': not a number (allowed: finite real)", cmd, t->from);
    if (!parse_double(t->to, &r->to)) CLI_USAGE("%s: --to '%s': not a number (allowed: finite real)", cmd, t->to);
    if (!cli_parse_long(t->points, &r->points) || r->points < 2)
        CLI_USAGE("%s: --points '%s': invalid (allowed: integer >= 2)", cmd, t->points);
    const char *dir = t->direction ? t->direction : "up";
    if (!strcmp(dir, "up")) r->directions = SD_SWEEP_UP;
    else if (!strcmp(dir, "down")) r->directions = SD_SWEEP_DOWN;
    else if (!strcmp(dir, "both")) r->directions = SD_SWEEP_UP | SD_SWEEP_DOWN;
    else CLI_USAGE("%s: --direction '%s': invalid (allowed: up|down|both)", cmd, dir);
    if (!t->impact) r->impact = 0;
    else if (!strcmp(t->impact, "on")) r->impact = SD_SWEEP_IMPACT_ON;
    else if (!strcmp(t->impact, "off")) r->impact = SD_SWEEP_IMPACT_OFF;
    else if (!strcmp(t->impact, "both")) r->impact = SD_SWEEP_IMPACT_ON | SD_SWEEP_IMPACT_OFF;
    else CLI_USAGE("%s: --impact '%s': invalid (allowed: on|off|both)", cmd, t->impact);
    r->param = t->param;
    return cli_parse_threads(cmd, t->threads, &r->threads);
}

void cli_param_range_args(const cli_param_range_text *t, const cli_param_range *r, char *buf, size_t n)
{
    char fb[40], tb[40];
    snprintf(buf, n, "--param %s --from %s --to %s --points %ld --direction %s --impact %s", r->param,
             sd_sweep_format(r->from, fb, sizeof fb), sd_sweep_format(r->to, tb, sizeof tb), r->points,
             t->direction ? t->direction : "up", t->impact ? t->impact : "as-configured");
}
