/* cmd_map.c — `spurdyn map`: a two-parameter map (spurdyn/map.h) written
 * to DIR/map.csv (one row per grid point, row-major with y outer),
 * DIR/config.ini and DIR/map.h5, atomically and with provenance (--plot:
 * map.png, map_tle.png). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "dist.h"
#include "spurdyn/classify.h"
#include "spurdyn/h5out.h"
#include "spurdyn/map.h"
#include "spurdyn/output.h"
#include "spurdyn/pair.h"
#include "spurdyn/pair_output.h"
#include "spurdyn/plot.h"
#include "spurdyn/schema.h"
#include "spurdyn/sweep.h"
#include "spurdyn/version.h"

static const char *help =
    "usage: spurdyn map --x KEY:A:B:N --y KEY:A:B:M [--tle] [--points-only] [--impact on|off]\n"
    "                   [--threads N]\n"
    "                   [-c FILE] [--set section.key=value ...] [-o DIR] [--plot] [--resume] [-q]\n"
    "A grid of N x M values of two real-valued configuration keys (e.g.\n"
    "--x model.omega:0.5:2:31 --y model.load:0.05:0.5:10; N = 1 needs A = B).\n"
    "Every point is an independent simulation of solver.transient +\n"
    "solver.periods mesh periods from initial.x, initial.v (no continuation:\n"
    "where attractors coexist a point shows the one reached from that state).\n"
    "  --tle        top Lyapunov exponent per point (solver.periods periods from the final state)\n"
    "  --points-only  no uniform samples: x_min, x_max (and in um) empty, the rest bit-identical\n"
    "  --impact     on/off overrides impact.enabled (default: as configured)\n"
    "  --threads N  worker threads (default: number of cores; 1 per rank under mpirun);\n"
    "               points are handed out dynamically, the output does not depend on N\n"
    "Under mpirun -np N the points are shared out over the ranks (docs/CLUSTER.md).\n"
    "Writes to DIR (default out/):\n"
    "  map.csv      x_value,y_value,period,tle,x_min,x_max,disengaged_fraction,back_contact,\n"
    "               tle_error,motion, row-major, y outer (tle and its standard error empty\n"
    "               without --tle, x_min, x_max with --points-only; period 0: none up to\n"
    "               output.max_period; back_contact 1:\n"
    "               x reached -D; motion: periodic, quasi-periodic, chaotic or unresolved)\n"
    "  config.ini   the full effective configuration\n"
    "  scales.csv   the pair's scales, stiffness.csv its mesh cycle\n"
    "               (revolution.csv with fault.gear): what plot reads\n"
    "  map.h5       HDF5 copy of map.csv (/rows) with units, the version and the\n"
    "               configuration as attributes\n"
    "  --plot       also map.png (period classes), map_tle.png (after --tle) and\n"
    "               stiffness.png (see 'spurdyn plot --help')\n"
    "  --resume     continue an interrupted run: the points in DIR/.checkpoint are\n"
    "               taken instead of recomputed, so map.csv is identical to an\n"
    "               uninterrupted run. Every run appends each finished point to\n"
    "               DIR/.checkpoint (synced at most every second) and removes it\n"
    "               once the files are written; a checkpoint of a different\n"
    "               configuration or arguments (--threads aside) is refused (exit 2);\n"
    "               no checkpoint: a fresh start. Without --resume an old one is replaced.\n"
    "Ctrl-C/SIGTERM: the points in progress finish, no final file is written, the\n"
    "checkpoint is kept, exit 130 (SIGINT) or 143 (SIGTERM); a second signal ends\n"
    "the process at once (kill -9 too leaves a resumable checkpoint).\n"
    "Exit status: 0 ok, 2 bad input, 3 numerical fault at a point (the rows before\n"
    "it in row-major order are kept, map.csv ends with '# INCOMPLETE: ...'), 1 output error,\n"
    "130/143 interrupted.\n";

/* "KEY:A:B:N" into the axis (key copied to keybuf). */
static int parse_axis(const char *text, sd_map_axis *ax, char *keybuf, size_t n)
{
    const char *c = strchr(text, ':');
    if (!c || c == text || (size_t)(c - text) >= n) return 0;
    memcpy(keybuf, text, (size_t)(c - text));
    keybuf[c - text] = '\0';
    ax->key = keybuf;
    return cli_parse_range(c + 1, &ax->from, &ax->to, &ax->points);
}

/* The map's side of the run skeleton (cli.h: cli_job_ops). */
typedef struct {
    const sd_config *c;
    sd_map_options *o;
    unsigned char *done;
    sd_map_point *done_pts;
    sd_map_result *r;
    int rc;
    char err[1024];
} map_job;

static void map_job_discard(void *ctx)
{
    map_job *m = ctx;
    sd_map_result_free(m->r);
    free(m->done);
    free(m->done_pts);
    *m = (map_job){.c = m->c, .o = m->o};
    m->o->resume_done = NULL;
    m->o->resume_points = NULL;
}

static int map_job_load(void *ctx, const sd_checkpoint *ck, size_t *resumed, const unsigned char **done)
{
    map_job *m = ctx;
    map_job_discard(m);
    size_t total = (size_t)m->o->x.points * (size_t)m->o->y.points;
    int rc = sd_checkpoint_map_points(ck, total, &m->done, &m->done_pts, resumed, m->err, sizeof m->err);
    if (rc) return cli_checkpoint_error("map", rc, m->err);
    m->o->resume_done = *resumed ? m->done : NULL;
    m->o->resume_points = m->done_pts;
    *done = m->done;
    return 0;
}

static int map_job_run(void *ctx, const sd_work_source *src, int threads, char *err, size_t errlen)
{
    map_job *m = ctx;
    m->o->source = src;
    if (threads) m->o->threads = threads;
    return m->rc = sd_map_run(m->c, m->o, &m->r, err, errlen);
}

static const cli_job_ops map_job_ops = {map_job_load, map_job_run, map_job_discard};

static void write_rows(FILE *f, const void *ctx)
{
    const map_job *m = ctx;
    const sd_map_result *r = m->r;
    fputs("x_value,y_value,period,tle,x_min,x_max,disengaged_fraction,back_contact,tle_error,motion,"
          "speed_rpm,mesh_frequency_hz,x_min_um,x_max_um\n", f);
    const char *keys[2] = {m->o->x.key, m->o->y.key};
    sd_row_scales rs;
    sd_row_scales_init(&rs, m->c, keys, 2);
    for (size_t i = 0; i < r->npoints; ++i) {
        const sd_map_point *p = &r->points[i];
        char xb[40], yb[40], tb[40] = "", eb[40] = "";
        if (m->o->tle) {
            snprintf(tb, sizeof tb, "%.12g", p->tle);
            snprintf(eb, sizeof eb, "%.3g", p->tle_error);
        }
        double v[2] = {p->x_value, p->y_value}, ph[4];
        sd_row_scales_at(&rs, v, ph);
        /* x_min, x_max (dimensionless, then in um): empty when not computed */
        char nb[2][40] = {"", ""}, ub[2][40] = {"", ""};
        if (!m->o->points_only)
            for (int j = 0; j < 2; ++j) {
                double x = j ? p->x_max : p->x_min;
                snprintf(nb[j], sizeof nb[j], "%.12g", x);
                snprintf(ub[j], sizeof ub[j], "%.12g", x * ph[1] * 1e6);
            }
        fprintf(f, "%s,%s,%d,%s,%s,%s,%.12g,%d,%s,%s,%.12g,%.12g,%s,%s\n", sd_sweep_format(p->x_value, xb, sizeof xb),
                sd_sweep_format(p->y_value, yb, sizeof yb), p->period, tb, nb[0], nb[1], p->disengaged_fraction,
                p->back_contact, eb, sd_motion_name((sd_motion)p->motion), ph[2], ph[3], ub[0], ub[1]);
    }
}

int cmd_map(int argc, char **argv, cli_dist *d)
{
    int resume = cli_take_flag(&argc, argv, "--resume");
    int plot = cli_take_flag(&argc, argv, "--plot");
    sd_map_options mo = sd_map_options_default();
    mo.tle = cli_take_flag(&argc, argv, "--tle");
    mo.points_only = cli_take_flag(&argc, argv, "--points-only");
    const char *xs = NULL, *ys = NULL, *impact = NULL, *threads = NULL;
    const cli_value_option opts[] = {{"--x", "KEY:A:B:N", &xs},
                                     {"--y", "KEY:A:B:N", &ys},
                                     {"--impact", "on|off", &impact},
                                     {"--threads", "integer in [1, 1024]", &threads},
                                     {NULL, NULL, NULL}};
    if (cli_take_values(&argc, argv, "map", opts)) return EXIT_USAGE;
    cli_options o;
    int rc = cli_start(argc, argv, "map", "o", help, &o);
    if (rc != CLI_GO_ON) return rc;
    o.dist = d;
    char xkey[128], ykey[128];
    if (!xs) CLI_USAGE("map: --x is required (allowed: KEY:A:B:N, e.g. model.omega:0.5:2:31)");
    if (!ys) CLI_USAGE("map: --y is required (allowed: KEY:A:B:N, e.g. model.load:0.05:0.5:10)");
    if (!parse_axis(xs, &mo.x, xkey, sizeof xkey))
        CLI_USAGE("map: --x '%s': invalid (allowed: KEY:A:B:N with real A, B and integer N >= 1)", xs);
    if (!parse_axis(ys, &mo.y, ykey, sizeof ykey))
        CLI_USAGE("map: --y '%s': invalid (allowed: KEY:A:B:N with real A, B and integer N >= 1)", ys);
    if (!impact) mo.impact = -1;
    else if (!strcmp(impact, "on")) mo.impact = 1;
    else if (!strcmp(impact, "off")) mo.impact = 0;
    else CLI_USAGE("map: --impact '%s': invalid (allowed: on|off)", impact);
    int nt = 0;
    if (cli_parse_threads("map", threads, &nt)) return EXIT_USAGE;
    mo.threads = cli_dist_threads(d, nt);

    sd_config *c = cli_load_config(&o);
    if (!c) return EXIT_USAGE;
    char err[1024], *cfg = NULL;
    const char *dir = NULL;
    map_job mj = {.c = c, .o = &mo};
    const char *bad = sd_map_check(c, &mo, err, sizeof err) ? err : NULL;
    if ((rc = cli_ready(&o, "map", c, bad, &dir)) != CLI_GO_ON) goto done;
    /* Everything that shapes the output, but not --threads. */
    char args[600], b[4][40];
    snprintf(args, sizeof args, "--x %s:%s:%s:%ld --y %s:%s:%s:%ld --impact %s%s%s", mo.x.key,
             sd_sweep_format(mo.x.from, b[0], sizeof b[0]), sd_sweep_format(mo.x.to, b[1], sizeof b[1]), mo.x.points,
             mo.y.key, sd_sweep_format(mo.y.from, b[2], sizeof b[2]), sd_sweep_format(mo.y.to, b[3], sizeof b[3]),
             mo.y.points, impact ? impact : "as-configured", mo.tle ? " --tle" : "",
             mo.points_only ? " --points-only" : "");
    cfg = sd_config_text(c, 0);

    /* Checkpoint, --resume and MPI: the shared skeleton (job.c). */
    cli_job job = {.cmd = "map", .unit = "points", .dir = dir, .args = args, .cfg = cfg, .resume = resume,
                   .quiet = o.quiet, .items = (size_t)mo.x.points * (size_t)mo.y.points, .dist = d};
    job.total = job.items;
    mo.on_point = cli_checkpoint_map_point;
    CLI_JOB_HOOKS(mo, job);
    if ((rc = cli_job_run(&job, &map_job_ops, &mj)) != CLI_GO_ON) goto done;
    const sd_map_result *r = mj.r;
    int fault = mj.rc == SD_MAP_ERR_FAULT;
    rc = fault ? cli_fault("map", r->status, r->fault) : EXIT_OK;
    char head[300];
    snprintf(head, sizeof head, "# x: %s [%s]\n# y: %s [%s]\n", mo.x.key, sd_schema_unit(mo.x.key), mo.y.key,
             sd_schema_unit(mo.y.key));
    const cli_table table = {"map.csv", "map", c, head, write_rows, &mj};
    int werr = cli_write_files(dir, "map", args, c, cfg, &table, 1, fault ? r->fault : NULL, err, sizeof err);
    if (!werr && sd_h5_write_map(dir, r, mo.x.key, mo.y.key, args, cfg, mo.tle, err, sizeof err)) werr = 1;
    /* the tables plot reads before the checkpoint goes (as the sweep) */
    if (!werr && sd_pair_output_write(dir, c, NULL, "map", err, sizeof err)) werr = 1;
    int frc = cli_job_finish(&job, !werr);
    if (!werr && plot && sd_plot_all(dir, SD_PLOT_PNG, NULL, 0, err, sizeof err)) werr = 1;
    if (cli_files_done(&o, "map", werr, err, frc, &rc)) {
        char tail[400];
        cli_job_describe(&job, tail, sizeof tail);
        printf("spurdyn %s map: %s (%zu of %zu points, %zu x %zu)%s\n", SPURDYN_VERSION,
               mj.rc == SD_MAP_OK ? "complete" : "INCOMPLETE", r->npoints, r->total, r->nx, r->ny, tail);
    }
done:
    map_job_discard(&mj);
    free(cfg);
    sd_config_free(c);
    return rc;
}
