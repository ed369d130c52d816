/* common.c — option parsing, configuration loading and the progress bar
 * shared by all subcommands. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "dist.h"
#include "spurdyn/output.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"

/* Is opt one of the space-separated names in extra? */
static int accepts(const char *extra, const char *opt)
{
    size_t n = strlen(opt);
    for (const char *p = extra; (p = strstr(p, opt)) != NULL; p += n)
        if ((p == extra || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return 1;
    return 0;
}

int cli_parse(int argc, char **argv, const char *cmd, const char *extra, cli_options *o)
{
    memset(o, 0, sizeof *o);
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        if (!strcmp(a, "-c") || !strcmp(a, "--config")) {
            if (i + 1 >= argc) return cli_error("%s: %s needs a file (allowed: -c FILE)", cmd, a), EXIT_USAGE;
            o->config_file = argv[++i];
        } else if (!strcmp(a, "--set") || !strncmp(a, "--set=", 6)) {
            if (!a[5] && i + 1 >= argc) return cli_error("%s: --set needs section.key=value", cmd), EXIT_USAGE;
            if (o->nsets == sizeof o->sets / sizeof o->sets[0]) return cli_error("%s: too many --set options (allowed: 256)", cmd), EXIT_USAGE;
            o->sets[o->nsets++] = a[5] ? a + 6 : argv[++i];
        } else if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) {
            o->quiet = 1;
        } else if (!strcmp(a, "-h") || !strcmp(a, "--help")) {
            o->help = 1;
        } else if (!strcmp(a, "--check")) {
            o->check = 1;
        } else if (accepts(extra, "o") && (!strcmp(a, "-o") || !strcmp(a, "--output"))) {
            if (i + 1 >= argc) return cli_error("%s: %s needs a directory (allowed: -o DIR)", cmd, a), EXIT_USAGE;
            o->outdir = argv[++i];
        } else if (accepts(extra, "json") && !strcmp(a, "--json")) {
            o->json = 1;
        } else if (accepts(extra, "dump") && !strcmp(a, "--dump")) {
            o->dump = 1;
        } else {
            CLI_USAGE("%s: unknown option '%s' (see 'spurdyn %s --help')", cmd, a, cmd);
        }
    }
    return 0;
}

int cli_start(int argc, char **argv, const char *cmd, const char *extra, const char *help, cli_options *o)
{
    if (cli_parse(argc, argv, cmd, extra, o)) return EXIT_USAGE;
    if (!o->help) return CLI_GO_ON;
    fputs(help, stdout);
    return EXIT_OK;
}

sd_config *cli_load_config(const cli_options *o)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *c = sd_config_alloc(schema, n);
    char err[1024];
    if (!c) {
        cli_error("internal error: invalid configuration schema");
        return NULL;
    }
    char *text = cli_dist_receive_config(o->dist); /* rank 0's, on the workers of a distributed run */
    int bad;
    if (cli_dist_worker(o->dist)) {
        bad = !text || sd_config_load_text(c, "<configuration of rank 0>", text, err, sizeof err);
        if (text && bad) cli_message(err);
        free(text);
    } else {
        bad = o->config_file && sd_config_load_file(c, o->config_file, err, sizeof err);
        for (size_t i = 0; i < o->nsets && !bad; ++i) bad = sd_config_set(c, o->sets[i], err, sizeof err) != 0;
        if (bad) cli_message(err);
    }
    if (!bad) return c;
    sd_config_free(c);
    return NULL;
}

int cli_input_accepted(const cli_options *o, const sd_config *c)
{
    if (o->check) return 1;
    char warn[512];
    if (!o->quiet && !cli_dist_worker(o->dist) && *sd_config_preset_warning(c, warn, sizeof warn)) cli_error("%s", warn);
    return 0;
}

int cli_ready(const cli_options *o, const char *cmd, const sd_config *c, const char *bad, const char **dir)
{
    char err[1024];
    if (bad) CLI_USAGE("%s: %s", cmd, bad);
    if (cli_input_accepted(o, c)) return EXIT_OK; /* --check: valid, nothing run or written (cli.h) */
    *dir = o->outdir ? o->outdir : "out";
    if (!cli_dist_worker(o->dist) && sd_make_dir(*dir, err, sizeof err)) CLI_USAGE("%s: -o %s: %s", cmd, *dir, err);
    return CLI_GO_ON;
}

void cli_progress_init(cli_progress *p, const char *label, int quiet)
{
    p->enabled = !quiet && isatty(STDERR_FILENO);
    p->start = sd_monotonic_seconds();
    p->last_percent = -1;
    p->label = label;
}

void cli_progress_update(void *progress, double fraction)
{
    cli_progress *p = progress;
    if (!p->enabled) return;
    int pct = (int)(fraction * 100.0);
    if (pct == p->last_percent) return;
    p->last_percent = pct;
    double el = sd_monotonic_seconds() - p->start;
    double eta = fraction > 0.0 ? el * (1.0 - fraction) / fraction : 0.0;
    char bar[31];
    int filled = (int)(fraction * 30.0);
    for (int i = 0; i < 30; ++i) bar[i] = i < filled ? '#' : '.';
    bar[30] = '\0';
    fprintf(stderr, "\r%s [%s] %3d%%  ETA %5.0fs", p->label, bar, pct, eta);
    fflush(stderr);
}

void cli_progress_done(cli_progress *p)
{
    if (!p->enabled) return;
    fprintf(stderr, "\r%*s\r", 70, "");
    fflush(stderr);
}

void cli_run_progress_tick(void *ctx)
{
    cli_run_progress *rp = ctx;
    size_t done = rp->resumed + cli_dist_stored(rp->d);
    cli_progress_update(&rp->bar, rp->total ? (double)done / (double)rp->total : 1.0);
}

void cli_run_progress_update(void *ctx, double fraction)
{
    cli_run_progress *rp = ctx;
    if (cli_dist_active(rp->d)) cli_run_progress_tick(ctx);
    else cli_progress_update(&rp->bar, fraction);
}
