/* cmd_report.c — `spurdyn report DIR`: writes DIR/report.html, a
 * self-contained page with the figures (embedded PNG) and tables of any
 * result directory (sd_report_write_with in spurdyn/plot.h). */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "spurdyn/plot.h"

static const char *help =
    "usage: spurdyn report DIR [-q]\n"
    "Writes DIR/report.html for a result directory of simulate, sweep, response,\n"
    "map, basins or paper; the page needs no other file (figures are embedded PNG\n"
    "data URIs). By what DIR holds:\n"
    "  simulate  (summary.json)  summary and event counts; phase portrait, Poincare\n"
    "                            section, force, spectrum, mesh cycle\n"
    "  sweep     (sweep.csv)     classification by segment and value range, counts;\n"
    "                            bifurcation diagram, mesh cycle\n"
    "  response  (response.csv)  peaks of each curve and where, up/down hysteresis;\n"
    "                            response curves, mesh cycle\n"
    "  map       (map.csv)       grid, period and motion classes; period and TLE maps\n"
    "  basins    (basins.csv)    attractors with period and basin share; basins figure\n"
    "  paper     (claims.md)     tally and table of the reproduction claims, the\n"
    "                            settings of every case, all figures of DIR/figures/\n"
    "                            (drawn first when DIR has none)\n"
    "and the parameter table of DIR/config.ini with the values that differ from the\n"
    "defaults marked (the paper: per case).\n"
    "Exit status: 0 ok, 2 bad input (DIR holds no results), 1 output error.\n";

int cmd_report(int argc, char **argv)
{
    const char *dir = NULL;
    char *rest[64];
    int nrest = 0;
    for (int i = 0; i < argc; ++i) {
        if (argv[i][0] == '-' && argv[i][1] != '\0') {
            if (nrest == 64) return cli_error("report: too many options"), EXIT_USAGE;
            rest[nrest++] = argv[i];
        } else if (!dir) {
            dir = argv[i];
        } else {
            CLI_USAGE("report: unexpected argument '%s' (one DIR; see 'spurdyn report --help')", argv[i]);
        }
    }
    cli_options o;
    int rc = cli_start(nrest, rest, "report", "", help, &o);
    if (rc != CLI_GO_ON) return rc;
    if (o.config_file || o.nsets) CLI_USAGE("report: -c and --set do not apply (the report reads DIR/config.ini)");
    if (!dir)
        CLI_USAGE("report: DIR is required (a directory written by simulate, sweep, response, map, basins or paper)");
    if (o.check) return EXIT_OK; /* --check: valid, nothing read or written (cli.h) */
    char err[1024];
    rc = sd_report_write_with(dir, cli_paper_report_kind(), 1, err, sizeof err);
    if (rc) {
        cli_error("report: %s", err);
        return cli_exit_status(rc);
    }
    if (!o.quiet) {
        size_t l = strlen(dir);
        printf("%s%sreport.html\n", dir, l && dir[l - 1] == '/' ? "" : "/");
    }
    return EXIT_OK;
}
