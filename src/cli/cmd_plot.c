/* cmd_plot.c — `spurdyn plot KIND DIR [DIR2]`: one figure (PNG, SVG or
 * PDF) of a result directory's CSV files, or of the configured pair's mesh
 * cycle (`plot stiffness`), drawn by the library (spurdyn/plot.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include "cli.h"
#include "spurdyn/pair_output.h"
#include "spurdyn/plot.h"

static const char *help =
    "usage: spurdyn plot KIND DIR [DIR2] [--format png|svg|pdf] [-o FILE] [--periods N]\n"
    "       spurdyn plot stiffness|loadsharing [DIR] [-c FILE] [--set section.key=value ...] [-o FILE]\n"
    "       spurdyn plot paper DIR [--format png|svg|pdf]\n"
    "Draws one figure from the CSV files of a result directory DIR (written by\n"
    "simulate, sweep, map, basins or response). KIND is one of:\n"
    "  phase        phase portrait (x, v) from timeseries.csv and events.csv, coloured\n"
    "               by meshing state (sky blue: double pair, magenta: single pair, grey:\n"
    "               disengaged), x = +-D dashed, impacts marked; DIR2 (e.g. the same\n"
    "               case with --set impact.enabled=false) is drawn dashed\n"
    "  poincare     Poincare section points from poincare.csv\n"
    "  force        mesh force F against tau (last 5 mesh periods by default),\n"
    "               switching-impact intervals shaded\n"
    "  bifurcation  Poincare x against the swept value (bifurcation.csv; red: impact,\n"
    "               blue: no impact; dots: up, crosses: down) and the TLE beneath\n"
    "               when sweep.csv has it (sweep --tle); a model.load sweep gets a\n"
    "               top axis of the torque ratio eta_T with [eta_T] marked\n"
    "  spectrum     amplitude spectra of x and F from spectrum.csv (log scale)\n"
    "  stiffness    mesh stiffness, load sharing and friction factor over one mesh\n"
    "               cycle: DIR/stiffness.csv and scales.csv, or computed for -c/--set\n"
    "               (no DIR needed);\n"
    "               with fault.gear the stiffness over a revolution of the faulty gear,\n"
    "               healthy against faulty\n"
    "  loadsharing  load shares L1 (entering pair), L2 (leaving pair) of the drive and\n"
    "               back flanks over one mesh cycle (like stiffness: DIR or -c/--set)\n"
    "  map          map.csv: period class of every point as a heat map (1, 2, 3, 4,\n"
    "               5-8, 9-64, none/chaos) with a colour bar\n"
    "  map_tle      map.csv of 'map --tle': the TLE as a heat map (blue < 0 < red)\n"
    "  basins       basins.csv, attractors.csv: initial states coloured by attractor,\n"
    "               a legend with period and basin share, the section points marked\n"
    "  response     response.csv: x_rms, DTE, F_peak and dynamic factor against the\n"
    "               parameter (red impact on, blue off; up solid, down dashed)\n"
    "  continuation branch.csv, bifurcations.csv of 'continue': the branches, stable\n"
    "               solid, unstable dashed, bifurcations labelled; DIR2: a sweep beneath\n"
    "  continuation2 curves.csv, codim2.csv of 'continue2': fold (solid), period-\n"
    "               doubling (dashed) and grazing (dotted) curves in the plane of the\n"
    "               two keys, codim-2 points labelled; DIR2: a 'map' of the same two\n"
    "               keys beneath (its period; its TLE beside it when it has one)\n"
    "  paper        the figure set of a 'spurdyn paper' directory into DIR/figures/\n"
    "               (what 'spurdyn paper --plot' draws)\n"
    "  --format F   png (default; 2 pixels per point), svg or pdf; also taken from\n"
    "               the -o file's extension\n"
    "  -o FILE      output file (default DIR/KIND.FORMAT; stiffness without DIR:\n"
    "               ./stiffness.FORMAT)\n"
    "  --periods N  phase, force: only the last N mesh periods (phase default: all)\n"
    "  --units U    dimensionless (default) or physical: x in um, velocity in m/s,\n"
    "               time in ms, forces in N, spectra over Hz; swept model keys as\n"
    "               their physical counterparts (model.omega as pinion speed in rpm,\n"
    "               model.load as pinion torque in N m, ...), a response over\n"
    "               model.omega or operating.speed against rpm; the scales are the\n"
    "               run's own (DIR/scales.csv). stiffness (N/um) and loadsharing are\n"
    "               the same in both. The eta_T top axis of a model.load sweep is\n"
    "               drawn in dimensionless units only (physical: the torque axis)\n"
    "Exit status: 0 ok, 2 bad input (unknown kind or option, missing or malformed\n"
    "input file), 1 the figure could not be written.\n";

static const char *ext_of(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    return dot && (!slash || dot > slash) ? dot + 1 : NULL;
}

/* --format, else the -o file's extension where it names a format, else
 * PNG; -1 after one line. */
static int plot_format(const char *format, const char *outfile)
{
    int fmt = sd_plot_format_parse(format ? format : outfile ? ext_of(outfile) : NULL);
    if (fmt >= 0 || !format) return fmt >= 0 ? fmt : SD_PLOT_PNG;
    cli_error("plot: --format '%s': invalid (allowed: png|svg|pdf)", format);
    return -1;
}

int cmd_plot(int argc, char **argv)
{
    char **rest = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *rest);
    if (!rest) return cli_error("plot: out of memory"), EXIT_FAILURE_IO;
    const char *pos[3] = {NULL, NULL, NULL}, *format = NULL, *outfile = NULL, *periods = NULL, *units = NULL;
    int npos = 0, nrest = 0;
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        const char **slot = !strcmp(a, "--format") ? &format
                          : (!strcmp(a, "-o") || !strcmp(a, "--output")) ? &outfile
                          : !strcmp(a, "--periods") ? &periods
                          : !strcmp(a, "--units") ? &units : NULL;
        if (slot) {
            if (i + 1 >= argc) {
                cli_error("plot: %s needs a value (allowed: %s)", a,
                          slot == &format ? "png|svg|pdf" : slot == &outfile ? "-o FILE"
                          : slot == &units ? "dimensionless|physical" : "real > 0");
                free(rest);
                return EXIT_USAGE;
            }
            *slot = argv[++i];
        } else if (!strcmp(a, "-c") || !strcmp(a, "--config") || !strcmp(a, "--set")) {
            rest[nrest++] = argv[i];
            if (i + 1 < argc) rest[nrest++] = argv[++i];
        } else if (a[0] == '-' && a[1] != '\0') {
            rest[nrest++] = argv[i];
        } else if (npos < 3) {
            pos[npos++] = a;
        } else {
            cli_error("plot: unexpected argument '%s' (see 'spurdyn plot --help')", a);
            free(rest);
            return EXIT_USAGE;
        }
    }
    cli_options o;
    int rc = cli_start(nrest, rest, "plot", "", help, &o);
    free(rest);
    if (rc != CLI_GO_ON) return rc;
#define KINDS "phase, poincare, force, bifurcation, spectrum, stiffness, map, map_tle, basins, response, loadsharing, continuation, continuation2, paper"
    if (!pos[0]) CLI_USAGE("plot: KIND is required (allowed: " KINDS ")");
    if (!strcmp(pos[0], "paper")) {
        /* the figure set of a `spurdyn paper` directory */
        if (!pos[1] || pos[2] || outfile || periods || o.config_file || o.nsets)
            CLI_USAGE("plot: paper takes exactly one directory (written by 'spurdyn paper') and --format");
        int pf = plot_format(format, NULL);
        if (pf < 0) return EXIT_USAGE;
        if (o.check) return EXIT_OK; /* --check: valid, nothing read or written (cli.h) */
        return cmd_plot_paper(pos[1], pf, o.quiet);
    }
    int kind = sd_plot_kind_parse(pos[0]);
    if (kind < 0) CLI_USAGE("plot: unknown kind '%s' (allowed: " KINDS ")", pos[0]);
    sd_plot_request r = sd_plot_request_default();
    r.kind = kind;
    if (units && strcmp(units, "dimensionless") && strcmp(units, "physical"))
        CLI_USAGE("plot: --units '%s': invalid (allowed: dimensionless|physical)", units);
    r.physical = units && !strcmp(units, "physical");

    r.dir = pos[1];
    r.dir2 = pos[2];
    if (r.dir2 && kind != SD_PLOT_PHASE && kind != SD_PLOT_CONTINUATION && kind != SD_PLOT_CONTINUATION2)
        CLI_USAGE("plot: a second directory '%s' is only for phase (the dashed comparison run), continuation (a sweep "
                  "beneath) and continuation2 (a map beneath)", r.dir2);
    if (!r.dir && kind != SD_PLOT_STIFFNESS && kind != SD_PLOT_LOADSHARING)
        CLI_USAGE("plot: %s needs a result directory DIR (see 'spurdyn plot --help')", pos[0]);
    if ((o.config_file || o.nsets) && kind != SD_PLOT_STIFFNESS && kind != SD_PLOT_LOADSHARING)
        CLI_USAGE("plot: -c and --set are only for stiffness and loadsharing (the other kinds read DIR's files)");
    int fmt = plot_format(format, outfile);
    if (fmt < 0) return EXIT_USAGE;
    r.format = (sd_plot_format)fmt;
    errno = 0;
    if (periods && (cli_parse_real(periods, &r.periods) || errno || r.periods <= 0.0))
        CLI_USAGE("plot: --periods '%s': invalid (allowed: real > 0)", periods);
    sd_config *c = NULL;
    if ((kind == SD_PLOT_STIFFNESS || kind == SD_PLOT_LOADSHARING) && (o.config_file || o.nsets || !r.dir)) {
        if (!(c = cli_load_config(&o))) return EXIT_USAGE;
    }
    if (o.check) { /* --check: valid, nothing read or written (cli.h) */
        sd_config_free(c);
        return EXIT_OK;
    }
    char path[4096];
    if (outfile) {
        snprintf(path, sizeof path, "%s", outfile);
    } else {
        const char *d = r.dir ? r.dir : ".";
        size_t l = strlen(d);
        snprintf(path, sizeof path, "%s%s%s.%s", d, l && d[l - 1] == '/' ? "" : "/", pos[0],
                 sd_plot_format_name(r.format));
    }
    char err[1024];
    rc = 0;
    /* A configuration of its own: the CLI writes the pair's tables
     * (spurdyn/pair_output.h) into a temporary directory for the figure,
     * which reads result files only. */
    char tmp[] = "/tmp/spurdyn-plot.XXXXXX";
    int have_tmp = 0;
    if (c) {
        if (!mkdtemp(tmp)) {
            snprintf(err, sizeof err, "%s: cannot create a temporary directory: %s", tmp, strerror(errno));
            rc = SD_ERR_IO;
        } else {
            have_tmp = 1;
            rc = sd_pair_output_write(tmp, c, NULL, "plot", err, sizeof err);
            r.dir = tmp;
        }
    }
    if (!rc) rc = sd_plot_file(&r, path, err, sizeof err);
    if (have_tmp) {
        static const char *const names[3] = {"scales.csv", "stiffness.csv", "revolution.csv"};
        char p[sizeof tmp + 32];
        for (int k = 0; k < 3; ++k) {
            snprintf(p, sizeof p, "%s/%s", tmp, names[k]);
            remove(p);
        }
        rmdir(tmp);
    }
    sd_config_free(c);
    if (rc) {
        cli_error("plot: %s", err);
        return cli_exit_status(rc);
    }
    if (!o.quiet) printf("%s\n", path);
    return EXIT_OK;
}
