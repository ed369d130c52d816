/* cmd_basins.c — `spurdyn basins`: basins of attraction over a grid of
 * initial states (spurdyn/basins.h) written to DIR/basins.csv (one row per
 * initial state), DIR/attractors.csv (the section points of each
 * attractor), DIR/config.ini and DIR/basins.h5, atomically and with
 * provenance; --plot adds basins.png. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "dist.h"
#include "spurdyn/basins.h"
#include "spurdyn/h5out.h"
#include "spurdyn/output.h"
#include "spurdyn/plot.h"
#include "spurdyn/solver.h"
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
    "  basins.h5       HDF5 copy (/cells, /attractors, /points) with units, the\n"
    "                  version and the configuration as attributes\n"
    "  --plot          also basins.png (cells coloured by attractor) and stiffness.png\n"
    "  --resume        continue an interrupted run from DIR/.checkpoint (every finished\n"
    "                  cell; removed once the files are written), as for spurdyn map\n"
    "Under mpirun -np N the cells are shared out over the ranks (docs/CLUSTER.md).\n"
    "Exit status: 0 ok, 2 bad input, 3 numerical fault at a cell (the rows before it\n"
    "are kept, the CSVs end with '# INCOMPLETE: ...'), 1 output error.\n";

int cmd_basins(int argc, char **argv, cli_dist *d)
{
    int plot = cli_take_flag(&argc, argv, "--plot");
    int resume = cli_take_flag(&argc, argv, "--resume");
    char **rest = malloc((size_t)(argc > 0 ? argc : 1) * sizeof *rest);
    if (!rest) return cli_error("basins: out of memory"), EXIT_FAILURE_IO;
    int nrest = 0;
    sd_basins_options bo = sd_basins_options_default();
    const char *xs = NULL, *vs = NULL, *threads = NULL;
    for (int i = 0; i < argc; ++i) {
        const char *a = argv[i];
        const char **slot = !strcmp(a, "--x0") ? &xs : !strcmp(a, "--v0") ? &vs : !strcmp(a, "--threads") ? &threads : NULL;
        if (slot) {
            if (i + 1 >= argc) {
                cli_error("basins: %s needs a value (allowed: %s)", a, slot == &threads ? "integer in [1, 1024]" : "A:B:N");
                free(rest);
                return EXIT_USAGE;
            }
            *slot = argv[++i];
        } else {
            rest[nrest++] = argv[i];
        }
    }
    cli_options o;
    int prc = cli_parse(nrest, rest, "basins", "o", &o);
    free(rest);
    if (prc) return EXIT_USAGE;
    o.dist = d;
    if (o.help) {
        fputs(help, stdout);
        return EXIT_OK;
    }
#define USAGE(...) do { cli_error(__VA_ARGS__); return EXIT_USAGE; } while (0)
    if (!xs) USAGE("basins: --x0 is required (allowed: A:B:N, e.g. -1.5:1.5:31)");
    if (!vs) USAGE("basins: --v0 is required (allowed: A:B:N, e.g. -1:1:21)");
    if (!cli_parse_range(xs, &bo.x0_from, &bo.x0_to, &bo.x0_points))
        USAGE("basins: --x0 '%s': invalid (allowed: A:B:N with real A, B and integer N >= 1)", xs);
    if (!cli_parse_range(vs, &bo.v0_from, &bo.v0_to, &bo.v0_points))
        USAGE("basins: --v0 '%s': invalid (allowed: A:B:N with real A, B and integer N >= 1)", vs);
    long nt = 0;
    if (threads && (!cli_parse_long(threads, &nt) || nt < 1 || nt > 1024))
        USAGE("basins: --threads '%s': invalid (allowed: integer in [1, 1024])", threads);
    bo.threads = cli_dist_threads(d, (int)nt);

    sd_config *c = cli_load_config(&o);
    if (!c) return EXIT_USAGE;
    char err[1024];
    if (sd_basins_check(c, &bo, err, sizeof err)) {
        cli_error("basins: %s", err);
        sd_config_free(c);
        return EXIT_USAGE;
    }
    const char *dir = o.outdir ? o.outdir : "out";
    if (!cli_dist_worker(d) && sd_make_dir(dir, err, sizeof err)) {
        cli_error("basins: -o %s: %s", dir, err);
        sd_config_free(c);
        return EXIT_USAGE;
    }
    char args[300], b[4][40];
    snprintf(args, sizeof args, "--x0 %s:%s:%ld --v0 %s:%s:%ld", sd_sweep_format(bo.x0_from, b[0], sizeof b[0]),
             sd_sweep_format(bo.x0_to, b[1], sizeof b[1]), bo.x0_points, sd_sweep_format(bo.v0_from, b[2], sizeof b[2]),
             sd_sweep_format(bo.v0_to, b[3], sizeof b[3]), bo.v0_points);
    char *cfg = sd_config_text(c, 0);

    /* The checkpoint DIR/.checkpoint: every finished cell, for --resume
     * (spurdyn/checkpoint.h); distributed runs go through it (dist.h). */
    size_t total = (size_t)bo.x0_points * (size_t)bo.v0_points;
    sd_checkpoint *ck = NULL;
    int ckrc = cli_dist_worker(d) ? 0 : cli_checkpoint_open("basins", dir, args, cfg, resume, &ck);
    if (!ckrc && (ckrc = cli_dist_start(d, cfg, &ck, 0)) != 0) sd_checkpoint_close(ck, err, sizeof err);
    if (ckrc) {
        free(cfg);
        sd_config_free(c);
        return ckrc;
    }
    unsigned char *done = NULL;
    sd_basins_cell_state *done_cells = NULL;
    double *done_pts = NULL;
    size_t resumed = 0;
    int lrc = sd_checkpoint_basins_cells(ck, total, &done, &done_cells, &done_pts, &resumed, err, sizeof err);
    if (lrc) {
        cli_error(lrc == SD_CKPT_MISMATCH ? "basins: --resume: %s (run without --resume to start afresh)"
                                          : "basins: %s",
                  err);
        sd_checkpoint_close(ck, err, sizeof err);
        free(cfg);
        sd_config_free(c);
        return lrc == SD_CKPT_MISMATCH ? EXIT_USAGE : EXIT_FAILURE_IO;
    }
    cli_checkpoint_hooks hk = {.ck = ck};
    bo.resume_done = resumed ? done : NULL;
    bo.resume_cells = done_cells;
    bo.on_cell = cli_checkpoint_basins_cell;
    bo.should_stop = cli_checkpoint_should_stop;
    bo.hook_ctx = &hk;
    bo.source = cli_dist_source(d, total, done);

    cli_stop_signals_install();
    cli_run_progress rp = {.d = d, .resumed = resumed, .total = total};
    cli_progress_init(&rp.bar, "basins", o.quiet);
    bo.on_progress = cli_run_progress_update;
    bo.ctx = &rp;
    sd_basins_result *r = NULL;
    int brc = sd_basins_run(c, &bo, &r, err, sizeof err);
    size_t stored = 0;
    char derr[512];
    int dstop = cli_dist_end(d, brc == SD_BASINS_STOPPED || cli_stop_signal(), &hk.ck, &stored,
                             cli_run_progress_tick, &rp, derr, sizeof derr);
    if (cli_dist_active(d) && !cli_dist_worker(d)) {
        /* Every rank is done: the result comes from the checkpoint, which
         * now holds every cell, exactly as a serial --resume would
         * (dist.h); only a failing cell is simulated again. */
        hk.written = stored;
        if (derr[0]) {
            hk.failed = 1;
            snprintf(hk.err, sizeof hk.err, "%s", derr);
        }
        sd_basins_result_free(r);
        r = NULL;
        free(done);
        free(done_cells);
        free(done_pts);
        done = NULL;
        done_cells = NULL;
        done_pts = NULL;
        size_t all = 0;
        brc = SD_BASINS_STOPPED;
        if (!dstop && !sd_checkpoint_basins_cells(hk.ck, total, &done, &done_cells, &done_pts, &all, err,
                                                  sizeof err)) {
            bo.resume_done = done;
            bo.resume_cells = done_cells;
            bo.source = NULL;
            bo.threads = 1;
            brc = sd_basins_run(c, &bo, &r, err, sizeof err);
        }
    }
    cli_progress_done(&rp.bar);
    free(done);
    free(done_cells);
    free(done_pts);
    if (cli_dist_worker(d)) {
        sd_checkpoint_close(hk.ck, err, sizeof err);
        cli_stop_signals_restore();
        sd_basins_result_free(r);
        free(cfg);
        sd_config_free(c);
        return EXIT_OK; /* the status is rank 0's (cli_dist_finish) */
    }
    if (brc == SD_BASINS_STOPPED || cli_stop_signal() || dstop) {
        /* Ctrl-C, kill or a checkpoint write error: no final files; the
         * checkpoint keeps every finished cell. */
        cli_stop_signals_restore();
        int ret = cli_checkpoint_stopped("basins", dir, &hk, resumed + hk.written, total, "cells");
        sd_basins_result_free(r);
        free(cfg);
        sd_config_free(c);
        return ret;
    }
    if (!r) {
        cli_stop_signals_restore();
        cli_error("basins: %s", err);
        cli_checkpoint_finish("basins", dir, &hk, 0);
        free(cfg);
        sd_config_free(c);
        return brc == SD_BASINS_ERR_ARG ? EXIT_USAGE : EXIT_FAILURE_IO;
    }
    int rc = EXIT_OK;
    if (brc == SD_BASINS_ERR_FAULT) {
        cli_error("basins: numerical fault at %s", r->fault);
        rc = EXIT_NUMERICAL;
    }
    static const char *names[3] = {"basins.csv", "attractors.csv", "config.ini"};
    int werr = 0;
    for (int k = 0; k < 3 && !werr; ++k) {
        sd_outfile *f = sd_outfile_open(dir, names[k], err, sizeof err);
        if (!f) {
            werr = 1;
            break;
        }
        FILE *s = sd_outfile_stream(f);
        if (k < 2) {
            char cmd[400];
            snprintf(cmd, sizeof cmd, "basins %s: %s", k == 0 ? "cells" : "attractors", args);
            sd_write_provenance(s, cmd, cfg);
            if (k == 0) {
                fputs("x0,v0,attractor,period\n", s);
                for (size_t i = 0; i < r->ncells; ++i) {
                    const sd_basins_cell *e = &r->cells[i];
                    char xb[40], vb[40];
                    fprintf(s, "%s,%s,%d,%d\n", sd_sweep_format(e->x0, xb, sizeof xb),
                            sd_sweep_format(e->v0, vb, sizeof vb), e->attractor, e->period);
                }
            } else {
                fputs("attractor,period,x,v\n", s);
                for (size_t a = 0; a < r->nattractors; ++a) {
                    const sd_basins_attractor *t = &r->attractors[a];
                    const double *p = r->points + 2 * t->point_first;
                    for (size_t j = 0; j < t->point_count; ++j)
                        fprintf(s, "%zu,%d,%.15g,%.15g\n", a + 1, t->period, p[2 * j], p[2 * j + 1]);
                }
            }
            if (brc == SD_BASINS_ERR_FAULT) fprintf(s, "# INCOMPLETE: %s\n", r->fault);
        } else {
            fprintf(s, "# spurdyn %s basins: the full effective configuration (%s)\n", SPURDYN_VERSION, args);
            sd_config_write(c, s, 1);
        }
        werr = sd_outfile_commit(f, err, sizeof err);
    }
    if (!werr && sd_h5_write_basins(dir, r, args, cfg, err, sizeof err)) werr = 1;
    /* The checkpoint goes only after the final files are committed. */
    int frc = cli_checkpoint_finish("basins", dir, &hk, !werr);
    cli_stop_signals_restore();
    if (!werr && plot && sd_plot_all(dir, SD_PLOT_PNG, NULL, 0, err, sizeof err)) werr = 1;
    if (werr) {
        cli_error("basins: %s", err);
        if (rc == EXIT_OK) rc = EXIT_FAILURE_IO;
    } else if (frc && rc == EXIT_OK) {
        rc = frc;
    } else if (!o.quiet) {
        char from_ck[64] = "", ranks[256];
        if (resumed) snprintf(from_ck, sizeof from_ck, " (%zu cells from the checkpoint)", resumed);
        cli_dist_describe(d, "cells", ranks, sizeof ranks);
        printf("spurdyn %s basins: %s (%zu of %zu cells, %zu attractor%s)%s -> %s/%s\n", SPURDYN_VERSION,
               brc == SD_BASINS_OK ? "complete" : "INCOMPLETE", r->ncells, r->total, r->nattractors,
               r->nattractors == 1 ? "" : "s", ranks, dir, from_ck);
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
    sd_basins_result_free(r);
    free(cfg);
    sd_config_free(c);
    return rc;
}
