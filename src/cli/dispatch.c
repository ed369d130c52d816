/* dispatch.c — the spurdyn command: one table of subcommands drives the
 * dispatch, the usage text and the "allowed" list of error messages.
 * Apart from main.c so that fuzz/fuzz_cli.c can call cli_run. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "dist.h"
#include "spurdyn/version.h"

/* run_dist: the commands that can be distributed over MPI ranks (dist.h);
 * under mpirun the others run on rank 0 only. */
static const struct {
    const char *name;
    int (*run)(int argc, char **argv);
    const char *summary;
    int (*run_dist)(int argc, char **argv, cli_dist *d);
} commands[] = {
    {"info", cmd_info, "geometry, stiffness and physical scales of the configured pair", NULL},
    {"simulate", cmd_simulate, "one steady-state simulation; writes CSV/JSON results to -o DIR", NULL},
    {"sweep", NULL, "bifurcation sweep of one key with continuation; writes CSVs to -o DIR", cmd_sweep},
    {"map", NULL, "2-D parameter map (period, TLE, extremes) of two keys; writes map.csv", cmd_map},
    {"basins", NULL, "basins of attraction over initial states (x0, v0); writes CSVs", cmd_basins},
    {"response", cmd_response, "frequency/parameter response (RMS, peaks, DTE) up and down; writes CSV", NULL},
    {"continue", cmd_continue, "periodic orbits followed in one key: stability and bifurcations; writes CSVs", NULL},
    {"continue2", cmd_continue2, "fold, period-doubling and grazing curves in two keys; writes curves.csv", NULL},
    {"paper", cmd_paper, "the data of the paper's Figs. 4, 6, 8-13 and the reproduction claims", NULL},
    {"plot", cmd_plot, "a figure (PNG/SVG/PDF) of a result directory: phase, poincare, force, ...", NULL},
    {"report", cmd_report, "DIR/report.html: figures, parameter and summary tables of a result directory", NULL},
    {"config", cmd_config, "--dump: the complete default configuration with comments", NULL},
};
#define NCOMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *out)
{
    fputs("usage: spurdyn COMMAND [options]\n"
          "\n"
          "Nonlinear dynamics of a spur gear pair with backlash, multi-state meshing and\n"
          "meshing impact (Gou & Li's model; see docs/MODEL.md).\n"
          "\n"
          "commands:\n",
          out);
    for (size_t i = 0; i < NCOMMANDS; ++i) fprintf(out, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fputs("\n"
          "common options: -c FILE (INI configuration), --set section.key=value\n"
          "                (repeatable), -q (quiet), --check (validate the options and\n"
          "                the configuration, then exit 0 without running or writing\n"
          "                anything), --help\n"
          "spurdyn --version prints the version; spurdyn COMMAND --help the command's options.\n",
          out);
}

static void command_list(char *buf, size_t n)
{
    size_t k = 0;
    buf[0] = '\0';
    for (size_t i = 0; i < NCOMMANDS && k < n; ++i)
        k += (size_t)snprintf(buf + k, n - k, "%s%s", i ? ", " : "", commands[i].name);
}

int cli_run(int argc, char **argv, cli_dist *d)
{
    char list[256];
    command_list(list, sizeof list);
    if (argc < 2) CLI_USAGE("no command (allowed: %s; usage: spurdyn COMMAND [options], spurdyn --help)", list);
    const char *cmd = argv[1];
    if (!strcmp(cmd, "--version") || !strcmp(cmd, "-V")) {
        printf("spurdyn %s\n", SPURDYN_VERSION);
        return EXIT_OK;
    }
    if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
        usage(stdout);
        return EXIT_OK;
    }
    for (size_t i = 0; i < NCOMMANDS; ++i) {
        if (strcmp(cmd, commands[i].name)) continue;
        if (commands[i].run_dist) return commands[i].run_dist(argc - 2, argv + 2, d);
        return cli_dist_worker(d) ? EXIT_OK : commands[i].run(argc - 2, argv + 2);
    }
    CLI_USAGE("unknown command '%s' (allowed: %s)", cmd, list);
}
