/* dist_none.c — the distributed-run interface (dist.h) of a build without
 * MPI: nothing is ever distributed, so cli_dist_init returns NULL and the
 * rest only keeps the serial behaviour. */
#include "dist.h"

#include <stdio.h>

cli_dist *cli_dist_init(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    return NULL;
}

int cli_dist_finish(cli_dist *d, int status)
{
    (void)d;
    return status;
}

int cli_dist_active(const cli_dist *d) { return d != NULL; }
int cli_dist_worker(const cli_dist *d) { return d != NULL; }

char *cli_dist_receive_config(cli_dist *d)
{
    (void)d;
    return NULL;
}

int cli_dist_start(cli_dist *d, const char *config_text, sd_checkpoint **ck, int share_records)
{
    (void)d;
    (void)share_records;
    (void)config_text;
    (void)ck;
    return 0;
}

const sd_work_source *cli_dist_source(cli_dist *d, size_t n, const unsigned char *done)
{
    (void)d;
    (void)n;
    (void)done;
    return NULL;
}

size_t cli_dist_stored(cli_dist *d)
{
    (void)d;
    return 0;
}

int cli_dist_end(cli_dist *d, int stopped, sd_checkpoint **ck, size_t *stored, void (*progress)(void *), void *ctx,
                 char *err, size_t errlen)
{
    (void)d;
    (void)ck;
    (void)progress;
    (void)ctx;
    *stored = 0;
    if (err && errlen) err[0] = '\0';
    return stopped != 0;
}

int cli_dist_threads(const cli_dist *d, int threads)
{
    (void)d;
    return threads;
}

void cli_dist_describe(const cli_dist *d, const char *unit, char *buf, size_t n)
{
    (void)d;
    (void)unit;
    if (n) buf[0] = '\0';
}

int cli_dist_stop_signal(const cli_dist *d)
{
    (void)d;
    return 0;
}
