/* cli.h — shared pieces of the spurdyn command line: common options
 * (-c FILE, --set, -q, --check, --help), configuration loading, the progress
 * bar and the exit codes. */
#ifndef SPURDYN_CLI_H
#define SPURDYN_CLI_H

#include <stddef.h>

#include "spurdyn/config.h"

enum { EXIT_OK = 0, EXIT_FAILURE_IO = 1, EXIT_USAGE = 2, EXIT_NUMERICAL = 3 };

/* The exit status of a library status (spurdyn/status.h): 0 for SD_OK,
 * EXIT_USAGE for bad input, EXIT_NUMERICAL for a failed run (SD_ERR_FAULT),
 * EXIT_FAILURE_IO for files, memory and the rest (message.c). */
int cli_exit_status(int status);

typedef struct cli_dist cli_dist; /* dist.h */

typedef struct {
    cli_dist *dist;         /* set by a distributed command; NULL: serial */
    const char *config_file;
    const char *outdir;
    /* check: --check, validate the options and the configuration as the run
     * would, then return 0 before anything is run, read from a result
     * directory or written (fuzz/fuzz_cli.c holds every command to it) */
    int quiet, json, help, dump, check;
    const char *sets[256];
    size_t nsets;
} cli_options;

/* Parses argv (after the subcommand) into o. `extra` lists, separated by
 * spaces, the options the subcommand accepts besides the common ones
 * ("o" for -o DIR, "json", "dump"). Returns 0 or EXIT_USAGE after printing
 * one line. */
int cli_parse(int argc, char **argv, const char *cmd, const char *extra, cli_options *o);

/* cli_parse, then --help: CLI_GO_ON to go on; else the command's exit
 * status (EXIT_OK after the help text on stdout, EXIT_USAGE after one
 * line). */
enum { CLI_GO_ON = -1 };
int cli_start(int argc, char **argv, const char *cmd, const char *extra, const char *help, cli_options *o);

/* The effective configuration: defaults, then the file, then each --set.
 * NULL after printing the one-line error. On the workers of a distributed
 * run (o->dist, dist.h) it is rank 0's effective configuration instead;
 * NULL when rank 0 ended before the run started. */
sd_config *cli_load_config(const cli_options *o);

/* "spurdyn: " and the formatted message on stderr, as one line (control
 * bytes, e.g. of an echoed argument, written as \xNN). */
void cli_error(const char *fmt, ...);
/* cli_error, then return EXIT_USAGE from the calling function. */
#define CLI_USAGE(...) do { cli_error(__VA_ARGS__); return EXIT_USAGE; } while (0)
/* Called once a command's input has passed its checks. 1 with --check
 * (valid: the command runs and writes nothing more). Otherwise 0, after the
 * one-line warning of a pair other than the paper's that keeps its
 * calibrated values (sd_config_preset_warning) on stderr — here, so that
 * bad input stays one line; not with -q, nor on MPI workers. */
int cli_input_accepted(const cli_options *o, const sd_config *c);
/* After the command's own check of c (bad: its message, printed as
 * "cmd: bad"; NULL: passed): cli_input_accepted, then the output directory
 * *dir (-o DIR, default out/) made, except on MPI workers. CLI_GO_ON to
 * run, else the exit status (EXIT_OK for --check, EXIT_USAGE after one
 * line); c stays the caller's. */
int cli_ready(const cli_options *o, const char *cmd, const sd_config *c, const char *bad, const char **dir);
/* A library's message (a configuration error names its own file and line)
 * on stderr, as one line in the same way. */
void cli_message(const char *msg);

/* The dispatch of `spurdyn COMMAND ...` (dispatch.c): argv[0] is the
 * program, argv[1] the command; d as from cli_dist_init (NULL: serial).
 * The exit status. */
int cli_run(int argc, char **argv, cli_dist *d);


/* TTY-aware progress bar on stderr (silent when quiet or not a terminal). */
typedef struct {
    int enabled;
    double start;
    int last_percent;
    const char *label;
} cli_progress;
void cli_progress_init(cli_progress *p, const char *label, int quiet);
void cli_progress_update(void *progress, double fraction); /* progress: a cli_progress (an on_progress) */
void cli_progress_done(cli_progress *p);
/* The bar of a sweep, map or basins run; in a distributed run (dist.h)
 * rank 0 shows the items stored by all ranks (resumed ones included) out
 * of total, not its own pool's fraction. */
typedef struct {
    cli_progress bar;
    cli_dist *d;
    size_t resumed, total;
} cli_run_progress;
void cli_run_progress_update(void *run_progress, double fraction); /* the analyses' on_progress */
void cli_run_progress_tick(void *run_progress);                    /* cli_dist_end's progress */

int cmd_info(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_config(int argc, char **argv);
int cmd_sweep(int argc, char **argv, cli_dist *d);
int cmd_map(int argc, char **argv, cli_dist *d);
int cmd_basins(int argc, char **argv, cli_dist *d);
int cmd_response(int argc, char **argv);
int cmd_continue(int argc, char **argv);
int cmd_continue2(int argc, char **argv);
/* ----- command options (options.c) ----- */
/* "A:B:N" (real A, B; integer N) and a whole-string integer. */
int cli_parse_range(const char *text, double *a, double *b, long *n);
int cli_parse_long(const char *s, long *v);
/* A whole-string finite real. Returns 0 on success. */
int cli_parse_real(const char *s, double *v);

/* ----- the options continue and continue2 share (continue_options.c) ----- */
#include "spurdyn/continue_run.h"
#include "spurdyn/orbit.h"
typedef struct {
    const char *param, *from, *to, *from2, *to2; /* option texts, NULL: not given (from2, to2: continue2) */
    const char *period, *start, *depth, *ds, *max_points, *tol, *sweep_points;
    int start_sweep;                             /* --start-sweep */
} cli_continue_texts;
/* The cli_value_option rows of the options both take (all but --param2,
 * --from2 and --to2). */
#define CLI_CONTINUE_OPTIONS(t)                                                                                    \
    {"--param", "a real-valued section.key", &(t).param}, {"--from", "real", &(t).from}, {"--to", "real", &(t).to},  \
        {"--period", "integer in [1, 64]", &(t).period}, {"--start", "X,V (two reals)", &(t).start},                \
        {"--pd-depth", "integer in [0, 8]", &(t).depth}, {"--ds", "real in (0, 1]", &(t).ds},                      \
        {"--max-points", "integer in [2, 1000000]", &(t).max_points},                                              \
        {"--tol", "real in [1e-14, 1e-8]", &(t).tol}, {"--sweep-points", "integer in [2, 100000]", &(t).sweep_points}
/* Parses them for nkeys keys (2: from2, to2 too; v gets from, to[, from2,
 * to2]) into co (its defaults kept where an option is not given; --period
 * 1 when not given, --tol into the orbit's solver tolerances, --ds also
 * sets ds_max = 5 ds) and ro (param, from, to, period, start, x, v,
 * sweep_points, pd_depth, ds, max_points, tol). Returns 0, or EXIT_USAGE
 * after one line naming cmd and the option. */
int cli_continue_options(const char *cmd, const cli_continue_texts *t, int nkeys, double v[4],
                         sd_continuation_options *co, sd_continue_run_options *ro);
/* The exit status of a failed sd_continue_run (SD_CONTINUE_RUN_ERR_*). */
int cli_continue_status(int status);
/* The on_skip of both: "spurdyn: LABEL: message", ctx a cli_progress. */
void cli_continue_skipped(void *ctx, const char *msg);
/* An option "--name VALUE" of one command: *value gets VALUE (the last one
 * given wins); allowed is said when the value is missing. */
typedef struct {
    const char *name, *allowed;
    const char **value;
} cli_value_option;
/* Takes the options of opts (ended by a NULL name) out of argv, in place;
 * the rest keeps its order for cli_parse. 0 or EXIT_USAGE after one line. */
int cli_take_values(int *argc, char **argv, const char *cmd, const cli_value_option *opts);
/* --threads: NULL (not given) gives 0; else an integer in [1, 1024]. 0 or
 * EXIT_USAGE after one line. */
int cli_parse_threads(const char *cmd, const char *text, int *threads);
/* The one-parameter range of sweep and response, as typed and as read. */
typedef struct {
    const char *param, *from, *to, *points, *direction, *impact, *threads;
} cli_param_range_text;
typedef struct {
    const char *param;
    double from, to;
    long points;
    int directions, impact, threads; /* SD_SWEEP_UP/DOWN bits; SD_SWEEP_IMPACT_* bits or 0; 0: all cores */
} cli_param_range;
#define CLI_PARAM_RANGE_OPTIONS(t)                                                                                 \
    {"--param", "a real-valued section.key", &(t).param}, {"--from", "real", &(t).from}, {"--to", "real", &(t).to},  \
        {"--points", "integer >= 2", &(t).points}, {"--direction", "up|down|both", &(t).direction},                 \
        {"--impact", "on|off|both", &(t).impact}, {"--threads", "integer in [1, 1024]", &(t).threads}
/* The range into an analysis' options o, whose fields have its names
 * (sweep, response). */
#define CLI_SET_PARAM_RANGE(o, r)                                                                                  \
    ((o).param = (r).param, (o).from = (r).from, (o).to = (r).to, (o).points = (r).points,                          \
     (o).directions = (r).directions, (o).impact = (r).impact, (o).threads = (r).threads)
/* Checks the text (required options, numbers, choices). 0 or EXIT_USAGE
 * after one line. */
int cli_parse_param_range(const char *cmd, const cli_param_range_text *t, cli_param_range *r);
/* "--param K --from A --to B --points N --direction D --impact I" for the
 * provenance and the checkpoint identity (not --threads). */
void cli_param_range_args(const cli_param_range_text *t, const cli_param_range *r, char *buf, size_t n);
int cmd_plot(int argc, char **argv);
int cmd_report(int argc, char **argv);
/* Removes every argv[i] equal to flag (e.g. "--plot"); 1 if there was one (options.c). */
int cli_take_flag(int *argc, char **argv, const char *flag);
/* The paper's reproduction (app/paper/cmd_paper.c), the one application
 * the CLI offers: `spurdyn paper`, `spurdyn plot paper DIR` (the checked
 * directory and format; returns the exit status) and the paper's kind of
 * result directory for `spurdyn report` (spurdyn/plot.h sd_report_kind). */
int cmd_paper(int argc, char **argv);
int cmd_plot_paper(const char *dir, int format, int quiet);
const struct sd_report_kind *cli_paper_report_kind(void);

/* ----- the result files and the closing status (files.c) ----- */
#include <stdio.h>
/* One result table of a command: DIR/name. */
typedef struct {
    const char *name, *what;      /* file name; the provenance's command, "WHAT: ARGS" */
    const sd_config *period_unit; /* the '# period:' line (spurdyn/pair.h) first, or NULL */
    const char *head;             /* more '#' lines before the column header, or NULL */
    void (*rows)(FILE *f, const void *ctx);
    const void *ctx;
} cli_table;
/* Writes each table atomically with its provenance (cfg: the configuration
 * text), ended by "# INCOMPLETE: fault" unless fault is NULL, then
 * DIR/config.ini, the full effective configuration of cmd ARGS. 0, or 1
 * with err. */
int cli_write_files(const char *dir, const char *cmd, const char *args, const sd_config *c, const char *cfg,
                    const cli_table *t, size_t n, const char *fault, char *err, size_t errlen);
/* DIR's pair tables (spurdyn/pair_output.h), then with plot every figure
 * (PNG); 0, or 1 with err. */
int cli_write_pair_and_plots(const char *dir, const sd_config *c, const char *cmd, int plot, char *err,
                             size_t errlen);
/* A result with a fault (status: its library status, fault: where): one
 * line, "invalid configuration" for SD_ERR_BADARG (exit 2), else
 * "numerical fault" (3); the exit status. */
int cli_fault(const char *cmd, int status, const char *fault);
/* After the files: a write error's one line "cmd: err" (werr; exit 1
 * unless *rc already holds a failure), or the checkpoint's status frc
 * (0: none) into *rc when it holds none. 1 when the summary line is due:
 * neither of those, and not -q. */
int cli_files_done(const cli_options *o, const char *cmd, int werr, const char *err, int frc, int *rc);

/* ----- --resume of sweep and map (resume.c) ----- */
#include "spurdyn/checkpoint.h"
/* SIGINT/SIGTERM set a flag (the second one ends the process at once). */
void cli_stop_signals_install(void);
void cli_stop_signals_restore(void);
int cli_stop_signal(void);            /* the signal received, 0: none */
/* Opens DIR/.checkpoint for cmd; 0, or the exit status after printing one
 * line (2: --resume with a checkpoint of another run). */
int cli_checkpoint_open(const char *cmd, const char *dir, const char *args, const char *config_text, int resume,
                        sd_checkpoint **ck);
/* A checkpoint status (SD_CKPT_*) as the exit status, after one line for a
 * failure: 2 for a checkpoint of another run, else 1. */
int cli_checkpoint_error(const char *cmd, int rc, const char *err);
typedef struct {
    sd_checkpoint *ck;
    size_t written;                   /* records appended by this run */
    int failed;
    char err[512];
    int signal;                       /* a signal another MPI rank got (0: none; dist.h) */
} cli_checkpoint_hooks;
/* hook_ctx: a cli_checkpoint_hooks */
int cli_checkpoint_sweep_value(void *ctx, size_t segment, size_t k, const sd_sweep_row *row, const double *poincare);
int cli_checkpoint_map_point(void *ctx, size_t index, const sd_map_point *p);
int cli_checkpoint_basins_cell(void *ctx, size_t index, const sd_basins_cell_state *c);
int cli_checkpoint_should_stop(void *ctx);

/* ----- the run skeleton of sweep, map and basins (job.c) ----- */
/* What a command supplies: load() puts the checkpoint's records into its
 * analysis options as the resumed items (*resumed: in progress units;
 * *done: a mask of the finished items for the distributed hand-out, or
 * NULL) and returns 0 or an exit status after one line; run() runs the
 * analysis with items from src (NULL: all here) and threads (0: as the
 * command set them) and returns its status: SD_OK or SD_ERR_FAULT with a
 * result, SD_STOPPED, or another without a result (the reason in err,
 * errlen bytes); discard() frees what run and load made. */
typedef struct {
    int (*load)(void *ctx, const sd_checkpoint *ck, size_t *resumed, const unsigned char **done);
    int (*run)(void *ctx, const sd_work_source *src, int threads, char *err, size_t errlen);
    void (*discard)(void *ctx);
} cli_job_ops;
typedef struct {
    const char *cmd, *unit;       /* "map", "points" */
    const char *dir, *args, *cfg; /* output directory; identity of the run (resume.c) */
    int resume, quiet, share_records;
    size_t items, total;          /* items handed out; progress units (both the same but for sweeps) */
    cli_dist *dist;
    /* filled by cli_job_run */
    cli_checkpoint_hooks hooks;   /* the analysis' hook_ctx (cli_checkpoint_*) */
    cli_run_progress progress;    /* the analysis' on_progress ctx (cli_run_progress_update) */
    size_t resumed;
} cli_job;
/* The checkpoint hooks and the progress bar of j into an analysis' options
 * o (sweep, map and basins name the fields alike). */
#define CLI_JOB_HOOKS(o, j)                                                                                        \
    ((o).should_stop = cli_checkpoint_should_stop, (o).hook_ctx = &(j).hooks,                                      \
     (o).on_progress = cli_run_progress_update, (o).ctx = &(j).progress)
/* CLI_GO_ON: the result is ready, write the files and call cli_job_finish;
 * otherwise the exit status: EXIT_OK on a worker rank whose part is done
 * (its process's status is rank 0's, cli_dist_finish), or an interrupted
 * run or an analysis without a result, reported in one line. */
int cli_job_run(cli_job *j, const cli_job_ops *ops, void *ctx);
/* After the files (committed: all written): removes the checkpoint. 0 or
 * the exit status after one line. */
int cli_job_finish(cli_job *j, int committed);
/* "[ on N MPI ranks (...)] -> DIR/[ (K UNIT from the checkpoint)]" for the
 * final message. */
void cli_job_describe(const cli_job *j, char *buf, size_t n);

#endif
