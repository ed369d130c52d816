/* cmd_continue.c — `spurdyn continue`: periodic orbits of the configured
 * gear pair followed in one configuration key by pseudo-arclength
 * continuation, with Floquet multipliers and every bifurcation located
 * (spurdyn/orbit.h over spurdyn/gear_family.h); writes branch.csv,
 * bifurcations.csv and branch.h5 (spurdyn/branch_output.h). */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "spurdyn/branch_output.h"
#include "spurdyn/gear_family.h"
#include "spurdyn/output.h"
#include "spurdyn/version.h"

static const char *help =
    "usage: spurdyn continue --param KEY --from A --to B [--period N] [--start X,V | --start-sweep]\n"
    "                        [--pd-depth K] [--ds S] [--max-points M] [--tol T] [--sweep-points P] [-c FILE]\n"
    "                        [--set section.key=value ...] [-o DIR] [--plot] [-q]\n"
    "Follows a period-N orbit of the stroboscopic map (state at phase 0 of every\n"
    "mesh period) in the real-valued key KEY from A toward B by pseudo-arclength\n"
    "continuation: stable and unstable orbits, through folds. Floquet multipliers\n"
    "come from the monodromy matrix (tangent equations with the saltation matrix\n"
    "of every event). Located on the branch, to 1e-10 in the arclength: folds\n"
    "(mu = +1), period doublings (mu = -1; the doubled branch is followed, K levels),\n"
    "Neimark-Sacker points (a complex pair on the unit circle), grazing (the orbit\n"
    "touches x = +-D) and any other change of the event sequence along the orbit.\n"
    "  --period N     period of the orbit in mesh periods (default 1); with\n"
    "                 --start-sweep: only the sweep's period-N attractors start\n"
    "                 branches (the doubled branches born on them are followed)\n"
    "  --start X,V    Newton starts at (x, v) at p = A (default: the final state of a\n"
    "                 simulation at A from initial.x, initial.v over solver.transient\n"
    "                 mesh periods)\n"
    "  --start-sweep  start from every attractor a brute-force sweep meets: an up\n"
    "                 sweep of KEY over [A, B] in --sweep-points values (default 41;\n"
    "                 solver.transient + at most 64 recorded mesh periods each);\n"
    "                 each run of values with the same period 1 .. 16 (a new run\n"
    "                 also where the section point jumps by more than 2 %) starts a\n"
    "                 continuation toward B and one toward A, unless its orbit (shot\n"
    "                 with its least period) lies within 2 % of a branch already\n"
    "                 followed; all branches stay in [A, B]. Without --period, a\n"
    "                 period-q start's branches get M / q points and double only up\n"
    "                 to the larger of the sweep's largest period and 2^K\n"
    "  --pd-depth K   period-doubling branch switches followed (default 3: P1 -> P8)\n"
    "  --ds S         initial arclength step (default 0.01; max 5 S, min 1e-7)\n"
    "  --max-points M points per branch (default 2000)\n"
    "  --tol T        integration tolerance (default 1e-11; solver.tol is not used:\n"
    "                 shooting needs the map to about 1e-10)\n"
    "Writes to DIR (default out/): branch.csv, bifurcations.csv, branch.h5,\n"
    "config.ini; --plot adds continuation.png (the branches: stable solid,\n"
    "unstable dashed, bifurcations marked and labelled).\n"
    "Exit status: 0 ok, 2 bad input or no orbit at the start, 3 a branch ended on a\n"
    "numerical failure (its points are kept; the CSVs end with '# INCOMPLETE: ...'),\n"
    "1 output error.\n";

int cmd_continue(int argc, char **argv)
{
    int plot = cli_take_flag(&argc, argv, "--plot");
    cli_continue_texts t = {.start_sweep = cli_take_flag(&argc, argv, "--start-sweep")};
    const cli_value_option opts[] = {CLI_CONTINUE_OPTIONS(t), {NULL, NULL, NULL}};
    if (cli_take_values(&argc, argv, "continue", opts)) return EXIT_USAGE;
    cli_options o;
    int rc = cli_start(argc, argv, "continue", "o", help, &o);
    if (rc != CLI_GO_ON) return rc;
    if (!t.param) return cli_error("continue: --param KEY is required (see 'spurdyn continue --help')"), EXIT_USAGE;
    sd_continuation_options co = sd_continuation_options_default();
    co.pd_depth = 3;
    sd_continue_run_options ro = sd_continue_run_options_default();
    double v[4];
    if (cli_continue_options("continue", &t, 1, v, &co, &ro)) return EXIT_USAGE;
    ro.period_filter = t.start_sweep && t.period != NULL;

    sd_config *c = cli_load_config(&o);
    if (!c) return EXIT_USAGE;
    char err[1024], *cfg = NULL;
    const char *dir = NULL;
    sd_continuation_result *r = NULL;
    sd_gear_family *gf = NULL;
    rc = EXIT_USAGE;
    if (sd_continue_run_check(c, &ro, err, sizeof err)) { /* its messages name the command */
        cli_error("%s", err);
        goto done;
    }
    if (!(gf = sd_gear_family_alloc(c, &t.param, 1, err, sizeof err))) {
        cli_error("continue: --param %s", err);
        goto done;
    }
    sd_gear_family_free(gf);
    if ((rc = cli_ready(&o, "continue", c, NULL, &dir)) != CLI_GO_ON) goto done;
    cli_progress bar;
    cli_progress_init(&bar, "continue", o.quiet);
    ro.on_progress = cli_progress_update;
    ro.on_skip = o.quiet ? NULL : cli_continue_skipped;
    ro.ctx = &bar;
    char args[700];
    int crc = sd_continue_run(c, &ro, &r, args, sizeof args, err, sizeof err);
    cli_progress_done(&bar);
    if (crc) {
        cli_error("%s", err);
        rc = cli_continue_status(crc);
        goto done;
    }
    rc = r->status ? EXIT_NUMERICAL : EXIT_OK;
    if (r->status) cli_error("continue: %s", r->fault);
    cfg = sd_config_text(c, 0);
    int werr = sd_continuation_write(dir, r, t.param, args, cfg, err, sizeof err);
    if (!werr) werr = cli_write_files(dir, "continue", args, c, cfg, NULL, 0, NULL, err, sizeof err);
    if (!werr) werr = cli_write_pair_and_plots(dir, c, "continue", plot, err, sizeof err);
    if (cli_files_done(&o, "continue", werr, err, 0, &rc)) {
        size_t counts[SD_BIF_TYPE_COUNT] = {0};
        for (size_t i = 0; i < r->nbifs; ++i) counts[r->bifs[i].type]++;
        printf("spurdyn %s continue: %s (%d branch%s, %zu points; %zu fold, %zu period-doubling, %zu neimark-sacker, "
               "%zu grazing, %zu event-change) -> %s/\n",
               SPURDYN_VERSION, r->status ? "INCOMPLETE" : "complete", r->nbranches, r->nbranches == 1 ? "" : "es",
               r->npoints, counts[SD_BIF_FOLD], counts[SD_BIF_PERIOD_DOUBLING], counts[SD_BIF_NEIMARK_SACKER],
               counts[SD_BIF_GRAZING], counts[SD_BIF_EVENT_CHANGE], dir);
    }
done:
    free(cfg);
    sd_continuation_result_free(r);
    sd_config_free(c);
    return rc;
}
