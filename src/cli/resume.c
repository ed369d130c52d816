/* resume.c — what `sweep --resume` and `map --resume` share: SIGINT/SIGTERM
 * turned into a "stop" request the library polls between values, and the
 * checkpoint (spurdyn/checkpoint.h) opened and fed during a run (job.c
 * closes it).
 *
 * The signal flag below is the program's only mutable global: a signal
 * handler can reach nothing else. It is written only by the handler and
 * read through cli_stop_signal().
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "spurdyn/version.h"

/* Checkpoint records are fsync'ed at most this often (spurdyn/checkpoint.h). */
#define CHECKPOINT_SYNC_SECONDS 1.0

static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) { stop_signal = sig; }

static void set_handlers(void (*handler)(int), int flags)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = flags;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

/* A second SIGINT/SIGTERM takes the default action (ends the process at
 * once, which the checkpoint survives like kill -9). */
void cli_stop_signals_install(void) { set_handlers(on_signal, SA_RESETHAND | SA_RESTART); }

void cli_stop_signals_restore(void) { set_handlers(SIG_DFL, 0); }

int cli_stop_signal(void) { return (int)stop_signal; }

int cli_checkpoint_open(const char *cmd, const char *dir, const char *args, const char *config_text, int resume,
                        sd_checkpoint **ck)
{
    /* The run's identity: "spurdyn VERSION COMMAND\nARGS\nCONFIG". */
    char err[1024];
    const char *cfg = config_text ? config_text : "";
    size_t n = strlen(SPURDYN_VERSION) + strlen(cmd) + strlen(args) + strlen(cfg) + 32;
    char *ident = malloc(n);
    if (!ident) {
        cli_error("%s: out of memory", cmd);
        return EXIT_FAILURE_IO;
    }
    snprintf(ident, n, "spurdyn %s %s\n%s\n%s", SPURDYN_VERSION, cmd, args, cfg);
    int rc = sd_checkpoint_open(dir, cmd, ident, resume, CHECKPOINT_SYNC_SECONDS, ck, err, sizeof err);
    free(ident);
    return cli_checkpoint_error(cmd, rc, err);
}

int cli_checkpoint_error(const char *cmd, int rc, const char *err)
{
    if (rc == SD_CKPT_OK) return 0;
    if (rc == SD_CKPT_MISMATCH) CLI_USAGE("%s: --resume: %s (run without --resume to start afresh)", cmd, err);
    cli_error("%s: checkpoint: %s", cmd, err);
    return EXIT_FAILURE_IO;
}

/* A record's put (rc: its status) counted, or the hooks failed for good. */
static int put_done(cli_checkpoint_hooks *h, int rc)
{
    if (rc) h->failed = 1;
    else h->written++;
    return rc != 0;
}

int cli_checkpoint_sweep_value(void *ctx, size_t segment, size_t k, const sd_sweep_row *row, const double *poincare)
{
    cli_checkpoint_hooks *h = ctx;
    return h->failed ||
           put_done(h, sd_checkpoint_put_sweep_row(h->ck, segment, k, row, poincare, h->err, sizeof h->err));
}

int cli_checkpoint_map_point(void *ctx, size_t index, const sd_map_point *p)
{
    cli_checkpoint_hooks *h = ctx;
    return h->failed || put_done(h, sd_checkpoint_put_map_point(h->ck, index, p, h->err, sizeof h->err));
}

int cli_checkpoint_basins_cell(void *ctx, size_t index, const sd_basins_cell_state *c)
{
    cli_checkpoint_hooks *h = ctx;
    return h->failed || put_done(h, sd_checkpoint_put_basins_cell(h->ck, index, c, h->err, sizeof h->err));
}

int cli_checkpoint_should_stop(void *ctx)
{
    (void)ctx;
    return cli_stop_signal() != 0;
}
