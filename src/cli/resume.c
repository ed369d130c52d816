/* resume.c — what `sweep --resume` and `map --resume` share: SIGINT/SIGTERM
 * turned into a "stop" request the library polls between values, and the
 * checkpoint (spurdyn/checkpoint.h) opened, fed and finished around a run.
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

static volatile sig_atomic_t stop_signal;

static void on_signal(int sig) { stop_signal = sig; }

void cli_stop_signals_install(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    /* A second SIGINT/SIGTERM takes the default action (ends the process
     * at once, which the checkpoint survives like kill -9). */
    sa.sa_flags = SA_RESETHAND | SA_RESTART;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

void cli_stop_signals_restore(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_DFL;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

int cli_stop_signal(void) { return (int)stop_signal; }

const char *cli_signal_name(int sig) { return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal"; }

char *cli_run_identity(const char *command, const char *args, const char *config_text)
{
    const char *cfg = config_text ? config_text : "";
    size_t n = strlen(SPURDYN_VERSION) + strlen(command) + strlen(args) + strlen(cfg) + 32;
    char *s = malloc(n);
    if (s) snprintf(s, n, "spurdyn %s %s\n%s\n%s", SPURDYN_VERSION, command, args, cfg);
    return s;
}

int cli_checkpoint_open(const char *cmd, const char *dir, const char *args, const char *config_text, int resume,
                        sd_checkpoint **ck)
{
    char err[1024];
    char *ident = cli_run_identity(cmd, args, config_text);
    if (!ident) {
        cli_error("%s: out of memory", cmd);
        return EXIT_FAILURE_IO;
    }
    int rc = sd_checkpoint_open(dir, cmd, ident, resume, CLI_CHECKPOINT_SYNC_SECONDS, ck, err, sizeof err);
    free(ident);
    return cli_checkpoint_error(cmd, rc, err);
}

int cli_checkpoint_error(const char *cmd, int rc, const char *err)
{
    if (rc == SD_CKPT_OK) return 0;
    if (rc == SD_CKPT_MISMATCH) {
        cli_error("%s: --resume: %s (run without --resume to start afresh)", cmd, err);
        return EXIT_USAGE;
    }
    cli_error("%s: checkpoint: %s", cmd, err);
    return EXIT_FAILURE_IO;
}

int cli_checkpoint_sweep_value(void *ctx, size_t segment, size_t k, const sd_sweep_row *row, const double *poincare)
{
    cli_checkpoint_hooks *h = ctx;
    if (h->failed) return 1;
    if (sd_checkpoint_put_sweep_row(h->ck, segment, k, row, poincare, h->err, sizeof h->err)) {
        h->failed = 1;
        return 1;
    }
    h->written++;
    return 0;
}

int cli_checkpoint_map_point(void *ctx, size_t index, const sd_map_point *p)
{
    cli_checkpoint_hooks *h = ctx;
    if (h->failed) return 1;
    if (sd_checkpoint_put_map_point(h->ck, index, p, h->err, sizeof h->err)) {
        h->failed = 1;
        return 1;
    }
    h->written++;
    return 0;
}

int cli_checkpoint_basins_cell(void *ctx, size_t index, const sd_basins_cell_state *c)
{
    cli_checkpoint_hooks *h = ctx;
    if (h->failed) return 1;
    if (sd_checkpoint_put_basins_cell(h->ck, index, c, h->err, sizeof h->err)) {
        h->failed = 1;
        return 1;
    }
    h->written++;
    return 0;
}

int cli_checkpoint_should_stop(void *ctx)
{
    (void)ctx;
    return cli_stop_signal() != 0;
}

int cli_checkpoint_stopped(const char *cmd, const char *dir, cli_checkpoint_hooks *h, size_t done, size_t total,
                           const char *unit)
{
    char err[1024];
    int sig = cli_stop_signal() ? cli_stop_signal() : h->signal;
    int crc = sd_checkpoint_close(h->ck, err, sizeof err);
    h->ck = NULL;
    if (h->failed) {
        cli_error("%s: checkpoint: %s", cmd, h->err);
        return EXIT_FAILURE_IO;
    }
    if (crc) {
        cli_error("%s: checkpoint: %s", cmd, err);
        return EXIT_FAILURE_IO;
    }
    cli_error("%s: interrupted by %s with %zu of %zu %s done; %s/%s keeps them (rerun with --resume)", cmd,
              cli_signal_name(sig), done, total, unit, dir, SD_CHECKPOINT_NAME);
    return sig > 0 ? 128 + sig : EXIT_FAILURE_IO;
}

int cli_checkpoint_finish(const char *cmd, const char *dir, cli_checkpoint_hooks *h, int committed)
{
    char err[1024];
    int rc = sd_checkpoint_close(h->ck, err, sizeof err);
    h->ck = NULL;
    if (!committed) return 0; /* keep it: a rerun with --resume only writes the files */
    if (rc || sd_checkpoint_remove(dir, err, sizeof err)) {
        cli_error("%s: checkpoint: %s", cmd, err);
        return EXIT_FAILURE_IO;
    }
    return 0;
}
