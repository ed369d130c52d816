/* dist.h — distributed runs of `spurdyn sweep | map | basins` over MPI
 * ranks (`mpirun -np N spurdyn map ...`): one result identical to the
 * serial run, dynamic load balancing, one checkpoint file.
 *
 * How a run goes (dist_mpi.c; dist_none.c when built without MPI):
 *   - Every rank parses the same command line. Only rank 0 reads the
 *     configuration file and opens DIR/.checkpoint; it then broadcasts the
 *     effective configuration text and the checkpoint's records, so the
 *     workers (ranks > 0) need no access to the input files.
 *   - Work items (map points, basin cells, sweep segments) are handed out
 *     one at a time, in increasing index order, by a communication thread
 *     of rank 0 (and to rank 0's own workers): a chaotic point with TLE
 *     costs far more than a periodic one, so a static split would leave
 *     ranks idle. Claims go through sd_work_source (spurdyn/map.h).
 *   - Each finished item is a checkpoint record (spurdyn/checkpoint.h):
 *     workers send theirs to rank 0 through a forwarding checkpoint, and
 *     rank 0 appends every record, its own included, to DIR/.checkpoint
 *     as it arrives. An interrupted job (a lost rank aborts the whole MPI
 *     job) therefore resumes with --resume, on any number of ranks or
 *     serially, without redoing a finished item.
 *   - When every rank is done, rank 0 assembles the result by resuming
 *     from its checkpoint — the serial code path, with nothing left to
 *     compute (only a failing item is recomputed, to report it as the
 *     serial run would) — so the output files are byte-identical to a
 *     serial run's.
 * Ranks > 0 print nothing (their stdout and stderr go to /dev/null); the
 * exit status of every rank is rank 0's.
 *
 * Outside an MPI launcher (no OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK
 * in the environment), or with one rank, cli_dist_init returns NULL and
 * every function below is a no-op that keeps the serial behaviour.
 */
#ifndef SPURDYN_CLI_DIST_H
#define SPURDYN_CLI_DIST_H

#include <stddef.h>

#include "spurdyn/checkpoint.h"
#include "spurdyn/map.h"

typedef struct cli_dist cli_dist;

/* In main, first: initialises MPI under a launcher; NULL when not
 * distributed. */
cli_dist *cli_dist_init(int *argc, char ***argv);
/* In main, last: the exit status of the process (rank 0's on every rank);
 * finalises MPI and frees d. */
int cli_dist_finish(cli_dist *d, int status);

int cli_dist_active(const cli_dist *d); /* more than one rank */
int cli_dist_worker(const cli_dist *d); /* a rank > 0 of an active run */

/* Workers: the effective configuration text broadcast by rank 0 (malloc'd;
 * NULL when rank 0 ended before starting the run — the command then
 * returns, and cli_dist_finish gives rank 0's status). Rank 0: notes that
 * the workers now wait for the start. */
char *cli_dist_receive_config(cli_dist *d);

/* Rank 0, after opening its checkpoint *ck: broadcasts config_text (and,
 * with share_records, the checkpoint's records) and replaces *ck by a
 * forwarding checkpoint holding the same records, whose appends go to the
 * file checkpoint (kept inside d). Workers: makes *ck a forwarding
 * checkpoint (with rank 0's records when shared) that sends its appends to
 * rank 0. Sweeps share the records: a worker continues a resumed segment
 * from its last value. Maps and basins do not: rank 0 simply never hands
 * out a finished item, and a resumed 2000 x 2000 map would otherwise send
 * hundreds of MB to every rank. 0, or an exit status after one line. */
int cli_dist_start(cli_dist *d, const char *config_text, sd_checkpoint **ck, int share_records);

/* Starts handing out the n items (done: the items already finished, not
 * handed out again; only read on rank 0, may be NULL) and returns the
 * source for the analysis' options. */
const sd_work_source *cli_dist_source(cli_dist *d, size_t n, const unsigned char *done);

/* Records appended through the checkpoint by all ranks in this run (for
 * the progress bar on rank 0). */
size_t cli_dist_stored(cli_dist *d);

/* After this rank's part of the run (stopped: it was stopped by a signal
 * or its hooks): workers tell rank 0 and return. Rank 0 waits for every
 * rank, calling progress(ctx) now and then, restores the file checkpoint
 * into *ck and returns 1 if any rank stopped or a record could not be
 * written (then err holds the checkpoint's error, or is empty), else 0;
 * *stored gets the number of records appended in this run. */
int cli_dist_end(cli_dist *d, int stopped, sd_checkpoint **ck, size_t *stored, void (*progress)(void *), void *ctx,
                 char *err, size_t errlen);

/* Rank 0 after cli_dist_end: the signal that stopped a worker (0: none,
 * or the worker was stopped otherwise), for the exit status. */
int cli_dist_stop_signal(const cli_dist *d);

/* Rank 0 after cli_dist_end: " on N MPI ranks (UNIT computed per rank: a b
 * ...)" for the final message; "" when not distributed. */
void cli_dist_describe(const cli_dist *d, const char *unit, char *buf, size_t n);

/* Threads per rank: the --threads value, or 1 when distributed and
 * --threads was not given (0 keeps the serial default: every core). */
int cli_dist_threads(const cli_dist *d, int threads);

#endif
