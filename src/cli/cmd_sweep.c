/* cmd_sweep.c — `spurdyn sweep`: a bifurcation sweep of one configuration
 * key (spurdyn/sweep.h) written to DIR/sweep.csv (one row per value,
 * direction and impact setting), DIR/bifurcation.csv (every recorded
 * Poincaré point) and DIR/config.ini, atomically and with provenance. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "dist.h"
#include "spurdyn/classify.h"
#include "spurdyn/h5out.h"
#include "spurdyn/output.h"
#include "spurdyn/pair.h"
#include "spurdyn/pair_output.h"
#include "spurdyn/plot.h"
#include "spurdyn/schema.h"
#include "spurdyn/sweep.h"
#include "spurdyn/version.h"

#include "../util/fmt_g.h"

static const char *help =
    "usage: spurdyn sweep --param KEY --from A --to B --points N [--direction up|down|both]\n"
    "                     [--impact on|off|both] [--tle] [--points-only] [--threads N]\n"
    "                     [--chunks K [--overlap W]]\n"
    "                     [-c FILE]\n"
    "                     [--set section.key=value ...] [-o DIR] [--plot] [--resume] [-q]\n"
    "Steps the real-valued configuration key KEY over N values from A to B\n"
    "(linear, A != B, N >= 2) with state continuation: every value runs\n"
    "solver.transient + solver.periods mesh periods starting from the final\n"
    "state of the previous value (the first from initial.x, initial.v).\n"
    "  --direction  up: A to B, down: B to A, both: two independent sweeps (default up)\n"
    "  --impact     on/off overrides impact.enabled, both runs each (default: as configured)\n"
    "  --tle        top Lyapunov exponent per value (solver.periods periods from the final state)\n"
    "  --points-only  no uniform samples: x_min, x_max, x_rms, F_max (and in um, N)\n"
    "               empty, the rest bit-identical; less work (bench/RESULTS.md 2b)\n"
    "  --threads N  worker threads (default: number of cores; 1 per rank under mpirun);\n"
    "               the (direction, impact) segments run in parallel, so at most 4\n"
    "               threads (or MPI ranks, docs/CLUSTER.md) are used unless --chunks;\n"
    "               the output does not depend on N\n"
    "  --chunks K   cut each segment into K chunks of consecutive values that run in\n"
    "               parallel (K x segments units of work); a chunk after the first starts\n"
    "               from initial.x/v and runs --overlap W values before its first one\n"
    "               (default 5) to settle; where attractors coexist a chunk may follow\n"
    "               another branch than the unchunked sweep (docs/MODEL.md). The output\n"
    "               depends on K and W (both in the provenance), not on N\n"
    "Writes to DIR (default out/):\n"
    "  sweep.csv         value,direction,impact,period,tle,x_min,x_max,x_rms,F_max,\n"
    "                    disengaged_fraction,back_contact,tle_error,motion (tle and its\n"
    "                    standard error empty without --tle, the x and F columns with\n"
    "                    --points-only; period 0: none up to output.max_period;\n"
    "                    back_contact 1: x reached -D; motion:\n"
    "                    periodic, quasi-periodic, chaotic or unresolved, from the period,\n"
    "                    the TLE against 3 standard errors and the Poincare set, docs/MODEL.md)\n"
    "  bifurcation.csv   value,direction,impact,x,v for every recorded Poincare point\n"
    "  config.ini        the full effective configuration\n"
    "  scales.csv        the pair's scales, stiffness.csv its mesh cycle\n"
    "                    (revolution.csv with fault.gear): what plot reads\n"
    "  sweep.h5          HDF5 copy of both tables (/rows, /bifurcation) with units, the\n"
    "                    version and the configuration as attributes\n"
    "  --plot            also bifurcation.png (with the TLE beneath after --tle) and\n"
    "                    stiffness.png (see 'spurdyn plot --help')\n"
    "  --resume          continue an interrupted run: the values in DIR/.checkpoint\n"
    "                    are taken instead of recomputed (continuation restarts from\n"
    "                    the last finished value's final state), so the files are\n"
    "                    identical to an uninterrupted run. Every run appends each\n"
    "                    finished value to DIR/.checkpoint (synced at most every\n"
    "                    second) and removes it once the files are written; a\n"
    "                    checkpoint of a different configuration or arguments\n"
    "                    (--threads aside) is refused (exit 2); no checkpoint: a\n"
    "                    fresh start. Without --resume an old checkpoint is replaced.\n"
    "Ctrl-C/SIGTERM: the values in progress finish, no final file is written, the\n"
    "checkpoint is kept, exit 130 (SIGINT) or 143 (SIGTERM); a second signal ends\n"
    "the process at once (kill -9 too leaves a resumable checkpoint).\n"
    "Exit status: 0 ok, 2 bad input, 3 numerical fault at a value (the rows\n"
    "before it are kept, the CSVs end with '# INCOMPLETE: ...'), 1 output error,\n"
    "130/143 interrupted.\n";

/* The sweep's side of the run skeleton (cli.h: cli_job_ops). */
typedef struct {
    const sd_config *c;
    sd_sweep_options *o;
    sd_sweep_result *done;
    sd_sweep_result *r;
    int rc;
    char err[1024];
} sweep_job;

static void sweep_job_discard(void *ctx)
{
    sweep_job *w = ctx;
    sd_sweep_result_free(w->r);
    sd_sweep_result_free(w->done);
    w->r = w->done = NULL;
    w->o->resume = NULL;
}

static int sweep_job_load(void *ctx, const sd_checkpoint *ck, size_t *resumed, const unsigned char **done)
{
    sweep_job *w = ctx;
    sweep_job_discard(w);
    int rc = sd_checkpoint_sweep_rows(ck, &w->done, w->err, sizeof w->err);
    if (rc) return cli_checkpoint_error("sweep", rc, w->err);
    w->o->resume = w->done;
    *resumed = w->done ? w->done->nrows : 0;
    *done = NULL; /* a segment is handed out even when resumed: it continues from its last value */
    return 0;
}

static int sweep_job_run(void *ctx, const sd_work_source *src, int threads, char *err, size_t errlen)
{
    sweep_job *w = ctx;
    w->o->source = src;
    if (threads) w->o->threads = threads;
    return w->rc = sd_sweep_run(w->c, w->o, &w->r, err, errlen);
}

static const cli_job_ops sweep_job_ops = {sweep_job_load, sweep_job_run, sweep_job_discard};

static const char *impact_name(int i) { return i ? "on" : "off"; }
static const char *direction_name(int d) { return d == SD_SWEEP_DOWN ? "down" : "up"; }

static void write_rows(FILE *f, const void *ctx)
{
    const sweep_job *sj = ctx;
    const sd_sweep_result *r = sj->r;
    const char *param = sj->o->param;
    fputs("value,direction,impact,period,tle,x_min,x_max,x_rms,F_max,disengaged_fraction,back_contact,tle_error,"
          "motion,speed_rpm,mesh_frequency_hz,x_min_um,x_max_um,x_rms_um,F_max_N,length_um\n", f);
    sd_row_scales rs;
    sd_row_scales_init(&rs, sj->c, &param, 1);
    rs.pair = r->pair;
    for (size_t i = 0; i < r->nrows; ++i) {
        const sd_sweep_row *w = &r->rows[i];
        char vb[40], tb[40] = "", eb[40] = "";
        if (sj->o->tle) {
            snprintf(tb, sizeof tb, "%.12g", w->tle);
            snprintf(eb, sizeof eb, "%.3g", w->tle_error);
        }
        double ph[4];
        sd_row_scales_at(&rs, &w->value, ph);
        /* x_min, x_max, x_rms, F_max (dimensionless, then in um and N):
         * empty when not computed (--points-only) */
        char xb[4][40] = {"", "", "", ""}, pb[4][40] = {"", "", "", ""};
        if (!sj->o->points_only) {
            const double v[4] = {w->x_min, w->x_max, w->x_rms, w->F_max};
            for (int j = 0; j < 4; ++j) {
                snprintf(xb[j], sizeof xb[j], "%.12g", v[j]);
                snprintf(pb[j], sizeof pb[j], "%.12g", v[j] * (j < 3 ? ph[1] * 1e6 : ph[0]));
            }
        }
        fprintf(f, "%s,%s,%s,%d,%s,%s,%s,%s,%s,%.12g,%d,%s,%s,%.12g,%.12g,%s,%s,%s,%s,%.17g\n",
                sd_sweep_format(w->value, vb, sizeof vb), direction_name(w->direction), impact_name(w->impact),
                w->period, tb, xb[0], xb[1], xb[2], xb[3], w->disengaged_fraction, w->back_contact, eb,
                sd_motion_name((sd_motion)w->motion), ph[2], ph[3], pb[0], pb[1], pb[2], pb[3], ph[1] * 1e6);
    }
}

static void write_points(FILE *f, const void *ctx)
{
    const sd_sweep_result *r = ((const sweep_job *)ctx)->r;
    fputs("value,direction,impact,x,v\n", f);
    for (size_t i = 0; i < r->nrows; ++i) {
        const sd_sweep_row *w = &r->rows[i];
        char vb[40];
        sd_sweep_format(w->value, vb, sizeof vb);
        const double *p = r->poincare + 2 * w->poincare_first;
        char lead[96], x[SD_FMT_G_MAX], v[SD_FMT_G_MAX];
        snprintf(lead, sizeof lead, "%s,%s,%s,", vb, direction_name(w->direction), impact_name(w->impact));
        for (size_t j = 0; j < w->poincare_count; ++j) {
            sd_fmt_g(x, p[2 * j], 15);
            sd_fmt_g(v, p[2 * j + 1], 15);
            fprintf(f, "%s%s,%s\n", lead, x, v);
        }
    }
}

int cmd_sweep(int argc, char **argv, cli_dist *d)
{
    int want_plot = cli_take_flag(&argc, argv, "--plot");
    int resume = cli_take_flag(&argc, argv, "--resume");
    /* Sweep options first; the rest goes to the common parser. */
    sd_sweep_options so = sd_sweep_options_default();
    so.tle = cli_take_flag(&argc, argv, "--tle");
    so.points_only = cli_take_flag(&argc, argv, "--points-only");
    cli_param_range_text rt = {0};
    const char *chunks = NULL, *overlap = NULL;
    const cli_value_option opts[] = {CLI_PARAM_RANGE_OPTIONS(rt),
                                     {"--chunks", "integer >= 1", &chunks},
                                     {"--overlap", "integer >= 0", &overlap},
                                     {NULL, NULL, NULL}};
    if (cli_take_values(&argc, argv, "sweep", opts)) return EXIT_USAGE;
    cli_options o;
    int rc = cli_start(argc, argv, "sweep", "o", help, &o);
    if (rc != CLI_GO_ON) return rc;
    o.dist = d;
    cli_param_range pr;
    if (cli_parse_param_range("sweep", &rt, &pr)) return EXIT_USAGE;
    CLI_SET_PARAM_RANGE(so, pr);
    so.threads = cli_dist_threads(d, pr.threads);
    so.chunks = 1;
    so.overlap = 5;
    if (chunks && (!cli_parse_long(chunks, &so.chunks) || so.chunks < 1))
        CLI_USAGE("sweep: --chunks '%s': invalid (allowed: integer >= 1)", chunks);
    if (overlap && (!cli_parse_long(overlap, &so.overlap) || so.overlap < 0))
        CLI_USAGE("sweep: --overlap '%s': invalid (allowed: integer >= 0)", overlap);
    if (overlap && so.chunks == 1)
        CLI_USAGE("sweep: --overlap %s without --chunks (allowed: --overlap with --chunks K > 1)", overlap);
    if (so.chunks == 1) so.overlap = 0;

    sd_config *c = cli_load_config(&o);
    if (!c) return EXIT_USAGE;
    char err[1024], *cfg = NULL;
    const char *dir = NULL;
    sweep_job sj = {.c = c, .o = &so};
    const char *bad = sd_sweep_check(c, &so, err, sizeof err) ? err : NULL;
    if ((rc = cli_ready(&o, "sweep", c, bad, &dir)) != CLI_GO_ON) goto done;

    /* The sweep arguments for the provenance header: everything that
     * shapes the output, but not --threads (the output does not depend on
     * it, and must stay byte-identical across thread counts). */
    char args[512];
    cli_param_range_args(&rt, &pr, args, sizeof args - 100); /* room for the flags below */
    if (so.tle) strcat(args, " --tle");
    if (so.points_only) strcat(args, " --points-only");
    if (so.chunks > 1) /* part of the result's identity (spurdyn/sweep.h) */
        snprintf(args + strlen(args), 80, " --chunks %ld --overlap %ld", so.chunks, so.overlap);
    cfg = sd_config_text(c, 0);

    /* Checkpoint, --resume and MPI: the shared skeleton (job.c). In a
     * distributed run the segments are the items handed out. */
    size_t nseg = (size_t)((so.directions & 1) + (so.directions >> 1)) *
                  (size_t)(so.impact ? (so.impact & 1) + (so.impact >> 1) : 1);
    size_t nunits = nseg * (size_t)so.chunks;
    cli_job job = {.cmd = "sweep", .unit = "values", .dir = dir, .args = args, .cfg = cfg, .resume = resume,
                   .quiet = o.quiet, .share_records = 1, .items = nunits, .total = nseg * (size_t)so.points,
                   .dist = d};
    so.on_value = cli_checkpoint_sweep_value;
    CLI_JOB_HOOKS(so, job);
    if ((rc = cli_job_run(&job, &sweep_job_ops, &sj)) != CLI_GO_ON) goto done;
    const sd_sweep_result *r = sj.r;
    int fault = sj.rc == SD_SWEEP_ERR_FAULT;
    rc = fault ? cli_fault("sweep", r->status, r->fault) : EXIT_OK;

    char head[300];
    snprintf(head, sizeof head, "# param: %s [%s]\n", so.param, sd_schema_unit(so.param));
    const cli_table tables[2] = {{"sweep.csv", "sweep rows", c, head, write_rows, &sj},
                                 {"bifurcation.csv", "sweep bifurcation", NULL, head, write_points, &sj}};
    int werr = cli_write_files(dir, "sweep", args, c, cfg, tables, 2, fault ? r->fault : NULL, err, sizeof err);
    /* HDF5 copy of the tables and the figures (spurdyn/h5out.h, plot.h) */
    if (!werr && sd_pair_output_write(dir, c, r->pair, "sweep", err, sizeof err)) werr = 1;
    if (!werr && sd_h5_write_sweep(dir, r, so.param, NULL, args, cfg, err, sizeof err)) werr = 1;
    if (!werr && want_plot && sd_plot_all(dir, SD_PLOT_PNG, NULL, 0, err, sizeof err)) werr = 1;
    int frc = cli_job_finish(&job, !werr);
    if (cli_files_done(&o, "sweep", werr, err, frc, &rc)) {
        char tail[400];
        cli_job_describe(&job, tail, sizeof tail);
        printf("spurdyn %s sweep: %s (%zu of %zu values, %zu segment%s, %zu Poincare points)%s\n",
               SPURDYN_VERSION, sj.rc == SD_SWEEP_OK ? "complete" : "INCOMPLETE", r->nrows, r->values_total,
               r->segments, r->segments == 1 ? "" : "s", r->npoincare, tail);
    }
done:
    sweep_job_discard(&sj);
    free(cfg);
    sd_config_free(c);
    return rc;
}
