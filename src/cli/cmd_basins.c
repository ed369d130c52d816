/* cmd_basins.c — `spurdyn basins`: basins of attraction over a grid of
 * initial states (spurdyn/basins.h) written to DIR/basins.csv (one row per
 * initial state), DIR/attractors.csv (the section points of each
 * attractor), DIR/config.ini and DIR/basins.h5, atomically and with
 * provenance; --plot adds basins.png. */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "dist.h"
#include "spurdyn/basins.h"
#include "spurdyn/h5out.h"
#include "spurdyn/output.h"
#include "spurdyn/pair_output.h"
#include "spurdyn/plot.h"
#include "spurdyn/sweep.h"
#include "spurdyn/version.h"

static const char *help =
    "usage: spurdyn basins --x0 A:B:N --v0 A:B:M [--threads N] [-c FILE]\n"
    "                      [--set section.key=value ...] [-o DIR] [--plot] [--resume] [-q]\n"
    "Basins of attraction at the configured parameters: every initial state\n"
    "(x0, v0) of the N x M grid is simulated for solver.transient + solver.periods\n"
    "mesh periods and its attractor identified by its Poincare set:\n"
    "  periodic (period p <= output.max_period): the p section points; two cells\n"
    "    share an attractor when their periods agree and their points coincide\n"
    "    within output.period_tol (1 + |x| + |v|);\n"
    "  non-periodic: same sign of the top Lyapunov exponent and overlapping\n"
    "    bounding boxes of the section points.\n"
    "Attractors are numbered 1, 2, ... by first appearance in row-major order\n"
    "(v0 outer), whatever the thread count.\n"
    "  --threads N  worker threads (default: number of cores); the output does not depend on N\n"
    "Writes to DIR (default out/):\n"
    "  basins.csv      x0,v0,attractor,period (row-major, v0 outer)\n"
    "  attractors.csv  attractor,period,x,v: the p section points of each periodic\n"
    "                  attractor (starting at the smallest x, in orbit order), the first\n"
    "                  64 of a non-periodic one (period 0)\n"
    "  config.ini      the full effective configuration\n"
    "  scales.csv      the pair's scales, stiffness.csv its mesh cycle\n"
    "                  (revolution.csv with fault.gear): what plot reads\n"
    "  basins.h5       HDF5 copy (/cells, /attractors, /points) with units, the\n"
    "                  version and the configuration as attributes\n"
    "  --plot          also basins.png (cells coloured by attractor) and stiffness.png\n"
    "  --resume        continue an interrupted run from DIR/.checkpoint (every finished\n"
    "                  cell; removed once the files are written), as for spurdyn map\n"
    "Under mpirun -np N the cells are shared out over the ranks (docs/CLUSTER.md).\n"
    "Ctrl-C/SIGTERM: the cells in progress finish, no final file is written, the\n"
    "checkpoint is kept, exit 130 (SIGINT) or 143 (SIGTERM).\n"
    "Exit status: 0 ok, 2 bad input, 3 numerical fault at a cell (the rows before it\n"
    "are kept, the CSVs end with '# INCOMPLETE: ...'), 1 output error, 130/143 interrupted.\n";

/* The basins' side of the run skeleton (cli.h: cli_job_ops). */
typedef struct {
    const sd_config *c;
    sd_basins_options *o;
    unsigned char *done;
    sd_basins_cell_state *cells;
    double *pts;
    sd_basins_result *r;
    int rc;
    char err[1024];
} basins_job;

static void basins_job_discard(void *ctx)
{
    basins_job *b = ctx;
    sd_basins_result_free(b->r);
    free(b->done);
    free(b->cells);
    free(b->pts);
    *b = (basins_job){.c = b->c, .o = b->o};
    b->o->resume_done = NULL;
    b->o->resume_cells = NULL;
}

static int basins_job_load(void *ctx, const sd_checkpoint *ck, size_t *resumed, const unsigned char **done)
{
    basins_job *b = ctx;
    basins_job_discard(b);
    size_t total = (size_t)b->o->x0_points * (size_t)b->o->v0_points;
    int rc = sd_checkpoint_basins_cells(ck, total, &b->done, &b->cells, &b->pts, resumed, b->err, sizeof b->err);
    if (rc) return cli_checkpoint_error("basins", rc, b->err);
    b->o->resume_done = *resumed ? b->done : NULL;
    b->o->resume_cells = b->cells;
    *done = b->done;
    return 0;
}

static int basins_job_run(void *ctx, const sd_work_source *src, int threads, char *err, size_t errlen)
{
    basins_job *b = ctx;
    b->o->source = src;
    if (threads) b->o->threads = threads;
    return b->rc = sd_basins_run(b->c, b->o, &b->r, err, errlen);
}

static const cli_job_ops basins_job_ops = {basins_job_load, basins_job_run, basins_job_discard};

static void write_cells(FILE *f, const void *ctx)
{
    const sd_basins_result *r = ((const basins_job *)ctx)->r;
    fputs("x0,v0,attractor,period\n", f);
    for (size_t i = 0; i < r->ncells; ++i) {
        const sd_basins_cell *e = &r->cells[i];
        char xb[40], vb[40];
        fprintf(f, "%s,%s,%d,%d\n", sd_sweep_format(e->x0, xb, sizeof xb), sd_sweep_format(e->v0, vb, sizeof vb),
                e->attractor, e->period);
    }
}

static void write_attractors(FILE *f, const void *ctx)
{
    const sd_basins_result *r = ((const basins_job *)ctx)->r;
    fputs("attractor,period,x,v\n", f);
    for (size_t a = 0; a < r->nattractors; ++a) {
        const sd_basins_attractor *t = &r->attractors[a];
        const double *p = r->points + 2 * t->point_first;
        for (size_t j = 0; j < t->point_count; ++j)
            fprintf(f, "%zu,%d,%.15g,%.15g\n", a + 1, t->period, p[2 * j], p[2 * j + 1]);
    }
}

int cmd_basins(int argc, char **argv, cli_dist *d)
{
    int plot = cli_take_flag(&argc, argv, "--plot");
    int resume = cli_take_flag(&argc, argv, "--resume");
    sd_basins_options bo = sd_basins_options_default();
    const char *xs = NULL, *vs = NULL, *threads = NULL;
    const cli_value_option opts[] = {{"--x0", "A:B:N", &xs},
                                     {"--v0", "A:B:N", &vs},
                                     {"--threads", "integer in [1, 1024]", &threads},
                                     {NULL, NULL, NULL}};
    if (cli_take_values(&argc, argv, "basins", opts)) return EXIT_USAGE;
    cli_options o;
    int rc = cli_start(argc, argv, "basins", "o", help, &o);
    if (rc != CLI_GO_ON) return rc;
    o.dist = d;
    if (!xs) CLI_USAGE("basins: --x0 is required (allowed: A:B:N, e.g. -1.5:1.5:31)");
    if (!vs) CLI_USAGE("basins: --v0 is required (allowed: A:B:N, e.g. -1:1:21)");
    if (!cli_parse_range(xs, &bo.x0_from, &bo.x0_to, &bo.x0_points))
        CLI_USAGE("basins: --x0 '%s': invalid (allowed: A:B:N with real A, B and integer N >= 1)", xs);
    if (!cli_parse_range(vs, &bo.v0_from, &bo.v0_to, &bo.v0_points))
        CLI_USAGE("basins: --v0 '%s': invalid (allowed: A:B:N with real A, B and integer N >= 1)", vs);
    int nt = 0;
    if (cli_parse_threads("basins", threads, &nt)) return EXIT_USAGE;
    bo.threads = cli_dist_threads(d, nt);

    sd_config *c = cli_load_config(&o);
    if (!c) return EXIT_USAGE;
    char err[1024], *cfg = NULL;
    const char *dir = NULL;
    basins_job bj = {.c = c, .o = &bo};
    const char *bad = sd_basins_check(c, &bo, err, sizeof err) ? err : NULL;
    if ((rc = cli_ready(&o, "basins", c, bad, &dir)) != CLI_GO_ON) goto done;
    char args[300], b[4][40];
    snprintf(args, sizeof args, "--x0 %s:%s:%ld --v0 %s:%s:%ld", sd_sweep_format(bo.x0_from, b[0], sizeof b[0]),
             sd_sweep_format(bo.x0_to, b[1], sizeof b[1]), bo.x0_points, sd_sweep_format(bo.v0_from, b[2], sizeof b[2]),
             sd_sweep_format(bo.v0_to, b[3], sizeof b[3]), bo.v0_points);
    cfg = sd_config_text(c, 0);

    /* Checkpoint, --resume and MPI: the shared skeleton (job.c). */
    cli_job job = {.cmd = "basins", .unit = "cells", .dir = dir, .args = args, .cfg = cfg, .resume = resume,
                   .quiet = o.quiet, .items = (size_t)bo.x0_points * (size_t)bo.v0_points, .dist = d};
    job.total = job.items;
    bo.on_cell = cli_checkpoint_basins_cell;
    CLI_JOB_HOOKS(bo, job);
    if ((rc = cli_job_run(&job, &basins_job_ops, &bj)) != CLI_GO_ON) goto done;
    const sd_basins_result *r = bj.r;
    int fault = bj.rc == SD_BASINS_ERR_FAULT;
    rc = fault ? cli_fault("basins", r->status, r->fault) : EXIT_OK;
    const cli_table tables[2] = {{"basins.csv", "basins cells", c, NULL, write_cells, &bj},
                                 {"attractors.csv", "basins attractors", c, NULL, write_attractors, &bj}};
    int werr = cli_write_files(dir, "basins", args, c, cfg, tables, 2, fault ? r->fault : NULL, err, sizeof err);
    if (!werr && sd_h5_write_basins(dir, r, args, cfg, err, sizeof err)) werr = 1;
    /* the tables plot reads before the checkpoint goes (as the sweep) */
    if (!werr && sd_pair_output_write(dir, c, NULL, "basins", err, sizeof err)) werr = 1;
    int frc = cli_job_finish(&job, !werr);
    if (!werr && plot && sd_plot_all(dir, SD_PLOT_PNG, NULL, 0, err, sizeof err)) werr = 1;
    if (cli_files_done(&o, "basins", werr, err, frc, &rc)) {
        char tail[400];
        cli_job_describe(&job, tail, sizeof tail);
        printf("spurdyn %s basins: %s (%zu of %zu cells, %zu attractor%s)%s\n", SPURDYN_VERSION,
               bj.rc == SD_BASINS_OK ? "complete" : "INCOMPLETE", r->ncells, r->total, r->nattractors,
               r->nattractors == 1 ? "" : "s", tail);
        for (size_t a = 0; a < r->nattractors; ++a) {
            const sd_basins_attractor *t = &r->attractors[a];
            printf("  attractor %zu: ", a + 1);
            if (t->period > 0) printf("period %d", t->period);
            else printf("non-periodic, TLE %.4g (%s)", t->tle, t->chaotic ? "chaotic" : "not chaotic");
            printf(", %zu cell%s (%.1f%%), first from x0 = %.6g, v0 = %.6g\n", t->cells, t->cells == 1 ? "" : "s",
                   r->ncells ? 100.0 * (double)t->cells / (double)r->ncells : 0.0, r->cells[t->first_cell].x0,
                   r->cells[t->first_cell].v0);
        }
    }
done:
    basins_job_discard(&bj);
    free(cfg);
    sd_config_free(c);
    return rc;
}
