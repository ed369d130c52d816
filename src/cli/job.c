/* job.c — the skeleton that `spurdyn sweep`, `map` and `basins` share
 * around their analysis (cli.h: cli_job): open (or resume) the checkpoint,
 * start a distributed run (dist.h), run, collect the other ranks' items
 * and assemble the result from the checkpoint, or report an interrupted
 * run; afterwards remove the checkpoint once the final files are
 * committed. The commands keep only what differs: their options, how they
 * load the checkpoint's records into their analysis, and their files. */
#include <signal.h>
#include <stdio.h>

#include "cli.h"
#include "dist.h"
#include "spurdyn/status.h"

/* Ends a run that leaves no result on this rank: the signals restored,
 * the checkpoint closed. rc. */
static int job_close(cli_job *j, int rc)
{
    char err[1024];
    cli_stop_signals_restore();
    sd_checkpoint_close(j->hooks.ck, err, sizeof err);
    j->hooks.ck = NULL;
    return rc;
}

/* After a stopped run: closes the checkpoint, prints one line, returns the
 * exit status (128 + signal, or 1 when the checkpoint could not be written). */
static int job_stopped(cli_job *j)
{
    char err[1024];
    cli_checkpoint_hooks *h = &j->hooks;
    int sig = cli_stop_signal() ? cli_stop_signal() : h->signal;
    cli_stop_signals_restore();
    int crc = sd_checkpoint_close(h->ck, err, sizeof err);
    h->ck = NULL;
    if (h->failed || crc) {
        cli_error("%s: checkpoint: %s", j->cmd, h->failed ? h->err : err);
        return EXIT_FAILURE_IO;
    }
    cli_error("%s: interrupted by %s with %zu of %zu %s done; %s/%s keeps them (rerun with --resume)", j->cmd,
              sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal", j->resumed + h->written, j->total,
              j->unit, j->dir, SD_CHECKPOINT_NAME);
    return sig > 0 ? 128 + sig : EXIT_FAILURE_IO;
}

int cli_job_run(cli_job *j, const cli_job_ops *ops, void *ctx)
{
    cli_dist *d = j->dist;
    sd_checkpoint *ck = NULL;
    char err[1024];
    int rc = cli_dist_worker(d) ? 0 : cli_checkpoint_open(j->cmd, j->dir, j->args, j->cfg, j->resume, &ck);
    if (!rc && (rc = cli_dist_start(d, j->cfg, &ck, j->share_records)) != 0) sd_checkpoint_close(ck, err, sizeof err);
    if (rc) return rc;
    j->hooks = (cli_checkpoint_hooks){.ck = ck};
    const unsigned char *done = NULL;
    if ((rc = ops->load(ctx, ck, &j->resumed, &done)) != 0) return job_close(j, rc);
    const sd_work_source *src = cli_dist_source(d, j->items, done);

    cli_stop_signals_install();
    j->progress = (cli_run_progress){.d = d, .resumed = j->resumed, .total = j->total};
    cli_progress_init(&j->progress.bar, j->cmd, j->quiet);
    char rerr[1024] = "";
    int rrc = ops->run(ctx, src, 0, rerr, sizeof rerr);
    int stopped = rrc == SD_STOPPED;
    size_t stored = 0;
    char derr[512];
    int dstop = cli_dist_end(d, stopped || cli_stop_signal(), &j->hooks.ck, &stored, cli_run_progress_tick,
                             &j->progress, derr, sizeof derr);
    if (cli_dist_active(d) && !cli_dist_worker(d)) {
        /* Every rank is done: the checkpoint now holds every item, and the
         * result is taken from it exactly as a serial --resume would take
         * it (dist.h); only a failing item is computed again. */
        j->hooks.written = stored;
        j->hooks.signal = cli_dist_stop_signal(d);
        if (derr[0]) {
            j->hooks.failed = 1;
            snprintf(j->hooks.err, sizeof j->hooks.err, "%s", derr);
        }
        ops->discard(ctx);
        stopped = 1;
        size_t all = 0;
        if (!dstop) {
            if ((rc = ops->load(ctx, j->hooks.ck, &all, &done)) != 0) {
                cli_progress_done(&j->progress.bar);
                return job_close(j, rc);
            }
            rrc = ops->run(ctx, NULL, 1, rerr, sizeof rerr);
            stopped = rrc == SD_STOPPED;
        }
    }
    cli_progress_done(&j->progress.bar);
    if (cli_dist_worker(d)) return job_close(j, EXIT_OK);
    /* Ctrl-C, kill or a checkpoint write error: no final files; the
     * checkpoint keeps every finished item. */
    if (stopped || dstop || cli_stop_signal()) return job_stopped(j);
    if (rrc != SD_OK && rrc != SD_ERR_FAULT) {
        /* no result at all (bad options found late, out of memory): the
         * checkpoint stays for a --resume */
        cli_error("%s: %s", j->cmd, rerr);
        cli_job_finish(j, 0);
        return cli_exit_status(rrc);
    }
    return CLI_GO_ON;
}

int cli_job_finish(cli_job *j, int committed)
{
    /* The checkpoint goes only after the final files are committed (a
     * rerun with --resume then only writes the files); a signal while they
     * were written is ignored (they are finished). */
    char err[1024];
    int rc = sd_checkpoint_close(j->hooks.ck, err, sizeof err);
    j->hooks.ck = NULL;
    cli_stop_signals_restore();
    if (committed && (rc || sd_checkpoint_remove(j->dir, err, sizeof err))) {
        cli_error("%s: checkpoint: %s", j->cmd, err);
        return EXIT_FAILURE_IO;
    }
    return 0;
}

void cli_job_describe(const cli_job *j, char *buf, size_t n)
{
    char from_ck[80] = "", ranks[256];
    if (j->resumed) snprintf(from_ck, sizeof from_ck, " (%zu %s from the checkpoint)", j->resumed, j->unit);
    cli_dist_describe(j->dist, j->unit, ranks, sizeof ranks);
    snprintf(buf, n, "%s -> %s/%s", ranks, j->dir, from_ck);
}
