/* cmd_continue2.c — `spurdyn continue2`: the fold, period-doubling and
 * grazing curves of the configured gear pair in two configuration keys.
 * The starting bifurcations come from a one-parameter continuation in the
 * first key at the second key's --from2 value (as `spurdyn continue`);
 * every fold, period doubling and grazing found there is followed in both
 * keys by sd_orbit_continue2 (spurdyn/orbit.h). Writes the one-parameter
 * stage (branch.csv, bifurcations.csv, branch.h5) and the curves
 * (curves.csv, codim2.csv, curves.h5; spurdyn/curve_output.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "spurdyn/branch_output.h"
#include "spurdyn/curve_output.h"
#include "spurdyn/gear_family.h"
#include "spurdyn/output.h"
#include "spurdyn/version.h"

static const char *help =
    "usage: spurdyn continue2 --param KEY --param2 KEY2 --from A --to B --from2 C --to2 D\n"
    "                         [--period N] [--start X,V | --start-sweep] [--sweep-points P]\n"
    "                         [--pd-depth K] [--ds S] [--max-points M] [--tol T] [-c FILE]\n"
    "                         [--set section.key=value ...] [-o DIR] [--plot] [-q]\n"
    "Two-parameter continuation: the curves in (KEY, KEY2) on which a fold (a Floquet\n"
    "multiplier at +1), a period doubling (-1) or a grazing (the orbit tangent to\n"
    "x = +-D) persists, inside the box [A, B] x [C, D]. The starting points: a\n"
    "one-parameter continuation in KEY from A toward B at KEY2 = C (the options of\n"
    "'spurdyn continue': --period, --start, --start-sweep, --sweep-points, --pd-depth);\n"
    "every fold, period doubling and grazing it locates is followed in both keys, in\n"
    "both directions, by pseudo-arclength on the extended system (docs/MODEL.md\n"
    "9.10) until the curve leaves the box (its last point on the box edge), closes,\n"
    "or ends at a codimension-two point. Located on the curves: cusps, fold-flip\n"
    "points, 1:1 and 1:2 resonances, fold-grazing and flip-grazing points, degenerate\n"
    "and double grazing, event changes.\n"
    "  --period N     period of the starting orbit in mesh periods (default 1)\n"
    "  --start X,V    Newton starts at (x, v) at (A, C) (default: the final state of a\n"
    "                 simulation at (A, C) over solver.transient mesh periods)\n"
    "  --start-sweep  start from every attractor of an up sweep of KEY over [A, B] at\n"
    "                 KEY2 = C (--sweep-points values, default 41)\n"
    "  --pd-depth K   period-doubling branch switches of the one-parameter stage\n"
    "                 (default 1: the doubled orbit's bifurcations are followed too)\n"
    "  --ds S         initial arclength step of both stages (default 0.01; max 5 S)\n"
    "  --max-points M points per branch and per curve direction (default 1000)\n"
    "  --tol T        integration tolerance (default 1e-11)\n"
    "Writes to DIR (default out/): curves.csv (curve,type,value,value2,period,x,v,\n"
    "mu_re,mu_im,...), codim2.csv, curves.h5, the one-parameter stage's branch.csv,\n"
    "bifurcations.csv and branch.h5, and config.ini; --plot adds the figures\n"
    "('spurdyn plot continuation2 DIR MAPDIR' draws the curves over a 'spurdyn map').\n"
    "Exit status: 0 ok, 2 bad input or no orbit at the start, 3 a branch or a curve\n"
    "ended on a numerical failure (what was found is kept; the CSVs end with\n"
    "'# INCOMPLETE: ...'), 1 output error.\n";

/* The curves' share of the bar: after the one-parameter stage's 20 %. */
static void progress(void *ctx, double f) { cli_progress_update(ctx, 0.2 + 0.8 * f); }

/* Stage one's share of the bar: the first 20 %. */
static void progress1(void *ctx, double f) { cli_progress_update(ctx, 0.2 * f); }

/* The driver's messages name `continue`; this is continue2. */
static void driver_error(const char *err)
{
    cli_error("continue2: %s", strncmp(err, "continue: ", 10) ? err : err + 10);
}

int cmd_continue2(int argc, char **argv)
{
    int plot = cli_take_flag(&argc, argv, "--plot");
    cli_continue_texts t = {.start_sweep = cli_take_flag(&argc, argv, "--start-sweep")};
    const char *param2 = NULL;
    const cli_value_option opts[] = {CLI_CONTINUE_OPTIONS(t),
                                     {"--param2", "a real-valued section.key", &param2},
                                     {"--from2", "real", &t.from2},
                                     {"--to2", "real", &t.to2},
                                     {NULL, NULL, NULL}};
    if (cli_take_values(&argc, argv, "continue2", opts)) return EXIT_USAGE;
    cli_options o;
    int rc = cli_start(argc, argv, "continue2", "o", help, &o);
    if (rc != CLI_GO_ON) return rc;
    const char *param = t.param;
    if (!param || !param2)
        return cli_error("continue2: --param KEY and --param2 KEY2 are required (see 'spurdyn continue2 --help')"),
               EXIT_USAGE;
    if (!strcmp(param, param2)) return cli_error("continue2: --param and --param2 are both %s (allowed: two different keys)", param), EXIT_USAGE;
    sd_continuation_options co = sd_continuation_options_default();
    co.pd_depth = 1;
    co.max_points = 1000;
    sd_continue_run_options ro = sd_continue_run_options_default();
    double v[4], u0[2] = {NAN, NAN};
    if (cli_continue_options("continue2", &t, 2, v, &co, &ro)) return EXIT_USAGE;
    const double a = v[0], b = v[1], a2 = v[2], b2 = v[3];
    ro.param2 = param2, ro.value2 = a2;

    sd_config *c = cli_load_config(&o);
    if (!c) return EXIT_USAGE;
    char err[1024];
    if (sd_continue_run_check(c, &ro, err, sizeof err)) {
        driver_error(err);
        sd_config_free(c);
        return EXIT_USAGE;
    }
    const char *keys[2] = {param, param2};
    sd_gear_family *gf = sd_gear_family_alloc(c, keys, 2, err, sizeof err);
    if (!gf) {
        cli_error("continue2: %s", err);
        sd_config_free(c);
        return EXIT_USAGE;
    }
    const char *dir = NULL;
    if ((rc = cli_ready(&o, "continue2", c, NULL, &dir)) != CLI_GO_ON) goto done_config;
    const sd_family *fam = sd_gear_family_get(gf);
    double base[2] = {a, a2};
    /* Stage 1: the branches in KEY at KEY2 = C, by `spurdyn continue`'s
     * driver (the same starts, deduplication and directions). */
    cli_progress bar;
    cli_progress_init(&bar, "continue2", o.quiet);
    ro.on_progress = progress1;
    ro.on_skip = o.quiet ? NULL : cli_continue_skipped;
    ro.ctx = &bar;
    char args1[700], args[900];
    sd_continuation_result *r1 = NULL;
    int drc = sd_continue_run(c, &ro, &r1, args1, sizeof args1, err, sizeof err);
    if (drc) {
        cli_progress_done(&bar);
        driver_error(err);
        rc = cli_continue_status(drc);
        goto done_config;
    }
    /* The driver's arguments name the start state at full precision (the
     * end of the start simulation when no --start was given). */
    const char *sa = strstr(args1, "--start ");
    if (sa && sscanf(sa, "--start %lf,%lf", &u0[0], &u0[1]) != 2) u0[0] = u0[1] = NAN;
    if (t.start_sweep)
        snprintf(args, sizeof args, "--param %s --param2 %s --from %.17g --to %.17g --from2 %.17g --to2 %.17g --start-sweep "
                 "--sweep-points %ld --pd-depth %d --ds %g --max-points %ld --tol %g", param, param2, a, b, a2, b2,
                 ro.sweep_points, co.pd_depth, co.ds, co.max_points, ro.tol);
    else
        snprintf(args, sizeof args, "--param %s --param2 %s --from %.17g --to %.17g --from2 %.17g --to2 %.17g --period %d "
                 "--start %.17g,%.17g --pd-depth %d --ds %g --max-points %ld --tol %g", param, param2, a, b, a2, b2, ro.period,
                 u0[0], u0[1], co.pd_depth, co.ds, co.max_points, ro.tol);
    rc = EXIT_OK;
    /* Stage 2: the curves through its folds, doublings and grazings. */
    sd_curve_result *r2 = NULL;
    size_t usable = 0; /* the starts: folds, doublings and grazings of stage 1 */
    sd_curve_options cv = sd_curve_options_default();
    cv.param = 0, cv.param2 = 1;
    cv.lo = fmin(a, b), cv.hi = fmax(a, b), cv.lo2 = fmin(a2, b2), cv.hi2 = fmax(a2, b2);
    cv.ds = co.ds, cv.ds_max = co.ds_max;
    cv.max_points = co.max_points;
    cv.orbit = co.orbit;
    cv.on_progress = progress, cv.ctx = &bar;
    for (size_t i = 0; i < r1->nbifs; ++i)
        usable += r1->bifs[i].type == SD_BIF_FOLD || r1->bifs[i].type == SD_BIF_PERIOD_DOUBLING ||
                  r1->bifs[i].type == SD_BIF_GRAZING;
    if (!usable && !o.quiet)
        fprintf(stderr, "spurdyn: continue2: no fold, period doubling or grazing on the branches at %s = %g: no "
                        "curve to follow (try --start or --start-sweep)\n", param2, a2);
    int crc = sd_orbit_continue2(fam, base, r1->bifs, r1->nbifs, &cv, &r2, err, sizeof err);
    cli_progress_done(&bar);
    if (crc) {
        if (crc == SD_FAMILY_ERR_NOMEM) snprintf(err, sizeof err, "out of memory");
        cli_error("continue2: %s", err);
        rc = crc == SD_FAMILY_ERR_ARG ? EXIT_USAGE : EXIT_FAILURE_IO;
        goto done;
    }
    if (r1->status || r2->status) rc = EXIT_NUMERICAL;
    if (rc == EXIT_NUMERICAL) cli_error("continue2: %s", r2->status ? r2->fault : r1->fault);
    char *cfg = sd_config_text(c, 0);
    int werr = sd_continuation_write(dir, r1, param, args, cfg, err, sizeof err);
    if (!werr) werr = sd_curves_write(dir, r2, param, param2, args, cfg, err, sizeof err);
    if (!werr) werr = cli_write_files(dir, "continue2", args, c, cfg, NULL, 0, NULL, err, sizeof err);
    free(cfg);
    if (!werr) werr = cli_write_pair_and_plots(dir, c, "continue2", plot, err, sizeof err);
    if (cli_files_done(&o, "continue2", werr, err, 0, &rc)) {
        size_t counts[SD_BIF_TYPE_COUNT] = {0}, nc2[SD_CODIM2_TYPE_COUNT] = {0};
        for (size_t i = 0; i < r2->npoints; ++i) counts[r2->points[i].type]++;
        printf("spurdyn %s continue2: %s (%zu starting bifurcations, %d curve%s, %zu points: %zu fold, %zu "
               "period-doubling, %zu grazing; %zu codim-2 points",
               SPURDYN_VERSION, rc == EXIT_NUMERICAL ? "INCOMPLETE" : "complete", usable, r2->ncurves,
               r2->ncurves == 1 ? "" : "s", r2->npoints, counts[SD_BIF_FOLD], counts[SD_BIF_PERIOD_DOUBLING],
               counts[SD_BIF_GRAZING], r2->nspecial);
        for (size_t i = 0; i < r2->nspecial; ++i) nc2[r2->special[i].type]++;
        for (int k = 0; k < SD_CODIM2_TYPE_COUNT; ++k)
            if (nc2[k]) printf(", %zu %s", nc2[k], sd_codim2_name(k));
        printf(") -> %s/\n", dir);
    }
done:
    sd_continuation_result_free(r1);
    sd_curve_result_free(r2);
done_config:
    sd_gear_family_free(gf);
    sd_config_free(c);
    return rc;
}
