/* dist_mpi.c — distributed sweeps, maps and basins over MPI ranks
 * (dist.h): the start broadcast, rank 0's dispatcher thread handing out
 * work items and appending every rank's checkpoint records, the workers'
 * claims and forwarded records, and the final exit status.
 *
 * Threading: MPI is initialised with MPI_THREAD_SERIALIZED. On rank 0 only
 * the dispatcher thread calls MPI while it runs (the main thread calls MPI
 * before starting it and after joining it); on the workers every MPI call
 * is made under d->lock, because claims come from the pool's threads and
 * records from the analysis' hook.
 */
#include "dist.h"

#include <errno.h>
#include <mpi.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cli.h"

enum { TAG_CLAIM = 1, TAG_INDEX, TAG_RECORD, TAG_FAIL, TAG_DONE };

struct cli_dist {
    MPI_Comm comm;
    int rank, size;
    int waiting;             /* rank 0: the workers wait for the start broadcast */
    int started;             /* the start broadcast happened */
    int released;            /* workers: rank 0 ended before the start; final holds its status */
    int final;
    pthread_mutex_t lock;
    /* rank 0: the item sequence and the file checkpoint */
    size_t n, next;
    unsigned char *done;
    int failed, io_failed;
    char io_err[512];
    sd_checkpoint *file;     /* the real checkpoint (rank 0) */
    size_t stored;           /* records appended in this run, all ranks */
    size_t *per_rank;        /* ... and by each rank */
    int any_stopped;         /* the first worker's stop: its signal, or 1 */
    int workers_done;
    pthread_t thread;
    int thread_running;
    pthread_cond_t cond;     /* signalled on each stored record and when the dispatcher ends */
    sd_work_source source;
    /* the start message, as the workers received it */
    long long *start;        /* workers: rank 0's checkpoint records, packed */
    size_t start_words;
    int dispatched;          /* rank 0: the dispatcher thread was started */
    int ended;               /* cli_dist_end was called */
};

static void *dispatcher(void *arg);

/* ----- set-up and the end ------------------------------------------------ */

cli_dist *cli_dist_init(int *argc, char ***argv)
{
    if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK")) return NULL; /* no launcher */
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided) != MPI_SUCCESS) {
        fprintf(stderr, "spurdyn: MPI_Init_thread failed\n");
        exit(EXIT_FAILURE_IO);
    }
    cli_dist *d = calloc(1, sizeof *d);
    if (!d || provided < MPI_THREAD_SERIALIZED || pthread_mutex_init(&d->lock, NULL) ||
        pthread_cond_init(&d->cond, NULL)) {
        fprintf(stderr, "spurdyn: %s\n",
                d ? "the MPI library does not provide MPI_THREAD_SERIALIZED (needed for the dispatcher thread)"
                  : "out of memory");
        MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE_IO);
    }
    MPI_Comm_dup(MPI_COMM_WORLD, &d->comm);
    MPI_Comm_rank(d->comm, &d->rank);
    MPI_Comm_size(d->comm, &d->size);
    if (!(d->per_rank = calloc((size_t)d->size, sizeof *d->per_rank))) MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE_IO);
    /* One voice: every rank parses the same command line and would print
     * the same messages (a failed freopen has nothing to report to). */
    if (d->rank > 0 && freopen("/dev/null", "w", stdout)) (void)!freopen("/dev/null", "w", stderr);
    return d;
}

int cli_dist_active(const cli_dist *d) { return d && d->size > 1; }
int cli_dist_worker(const cli_dist *d) { return d && d->size > 1 && d->rank > 0; }

int cli_dist_threads(const cli_dist *d, int threads)
{
    return threads == 0 && cli_dist_active(d) ? 1 : threads;
}

int cli_dist_finish(cli_dist *d, int status)
{
    if (!d) return status;
    if (d->size > 1) {
        if (d->rank == 0 && d->started && !d->ended) {
            /* Rank 0 gave up between the start and the end of the run: the
             * workers are told there is nothing left to do. */
            pthread_mutex_lock(&d->lock);
            d->failed = 1;
            pthread_mutex_unlock(&d->lock);
            if (d->dispatched) pthread_join(d->thread, NULL);
            else dispatcher(d);
            if (d->file) sd_checkpoint_close(d->file, NULL, 0);
        }
        if (d->rank > 0 && d->started && !d->ended) {
            int s = 1;
            MPI_Send(&s, 1, MPI_INT, 0, TAG_DONE, d->comm);
        }
        if (d->rank == 0 && (d->started || d->waiting)) {
            /* The final status; to workers still waiting for the start it
             * is the release, which must be nonzero (no start follows). */
            long long msg[3] = {status, 0, 0};
            if (!d->started && !status) msg[0] = EXIT_FAILURE_IO;
            MPI_Bcast(msg, 3, MPI_LONG_LONG, 0, d->comm);
        } else if (d->rank > 0 && d->started) {
            long long msg[3];
            MPI_Bcast(msg, 3, MPI_LONG_LONG, 0, d->comm);
            status = (int)msg[0];
        } else if (d->rank > 0 && d->released) {
            status = d->final;
        }
    }
    MPI_Comm_free(&d->comm);
    MPI_Finalize();
    free(d->done);
    free(d->start);
    free(d->per_rank);
    pthread_cond_destroy(&d->cond);
    pthread_mutex_destroy(&d->lock);
    free(d);
    return status;
}

/* ----- the start broadcast ------------------------------------------------ */

/* Records as words: per record ni, nd, the ints, the doubles' bits. */
static long long *pack_records(const sd_checkpoint *ck, size_t *nwords)
{
    size_t n = sd_checkpoint_nrecords(ck), w = 0, ni, nd;
    const long *iv;
    const double *dv;
    for (size_t i = 0; i < n; ++i) {
        sd_checkpoint_record(ck, i, &iv, &ni, &dv, &nd);
        w += 2 + ni + nd;
    }
    long long *buf = malloc((w ? w : 1) * sizeof *buf);
    if (!buf) return NULL;
    size_t k = 0;
    for (size_t i = 0; i < n; ++i) {
        sd_checkpoint_record(ck, i, &iv, &ni, &dv, &nd);
        buf[k++] = (long long)ni;
        buf[k++] = (long long)nd;
        for (size_t j = 0; j < ni; ++j) buf[k++] = iv[j];
        for (size_t j = 0; j < nd; ++j) memcpy(&buf[k++], &dv[j], sizeof dv[j]);
    }
    *nwords = w;
    return buf;
}

/* Adds the packed records to ck; 0 or -1 (malformed or out of memory). */
static int unpack_records(sd_checkpoint *ck, const long long *buf, size_t nwords)
{
    for (size_t k = 0; k < nwords;) {
        if (nwords - k < 2) return -1;
        size_t ni = (size_t)buf[k], nd = (size_t)buf[k + 1];
        k += 2;
        if (nwords - k < ni || nwords - k - ni < nd) return -1;
        long *iv = malloc((ni + 1) * sizeof *iv);
        double *dv = malloc((nd + 1) * sizeof *dv);
        int rc = iv && dv ? 0 : -1;
        for (size_t j = 0; j < ni && !rc; ++j) iv[j] = (long)buf[k + j];
        for (size_t j = 0; j < nd && !rc; ++j) memcpy(&dv[j], &buf[k + ni + j], sizeof dv[j]);
        if (!rc && sd_checkpoint_add_loaded(ck, iv, ni, dv, nd)) rc = -1;
        free(iv);
        free(dv);
        if (rc) return -1;
        k += ni + nd;
    }
    return 0;
}

char *cli_dist_receive_config(cli_dist *d)
{
    if (!cli_dist_active(d)) return NULL;
    if (d->rank == 0) {
        d->waiting = 1;
        return NULL;
    }
    long long hdr[3];
    MPI_Bcast(hdr, 3, MPI_LONG_LONG, 0, d->comm);
    if (hdr[0]) {
        d->released = 1;
        d->final = (int)hdr[0];
        return NULL;
    }
    d->started = 1;
    char *text = malloc((size_t)hdr[1] + 1);
    d->start = malloc(((size_t)hdr[2] ? (size_t)hdr[2] : 1) * sizeof *d->start);
    if (!text || !d->start) MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE_IO);
    MPI_Bcast(text, (int)hdr[1], MPI_CHAR, 0, d->comm);
    text[hdr[1]] = '\0';
    MPI_Bcast(d->start, (int)hdr[2], MPI_LONG_LONG, 0, d->comm);
    d->start_words = (size_t)hdr[2];
    return text;
}

/* ----- records ------------------------------------------------------------ */

/* Rank 0: one record of rank `from` into the file checkpoint (any thread). */
static int store_from(cli_dist *d, int from, const long *ints, size_t ni, const double *reals, size_t nd)
{
    char err[512];
    int rc = sd_checkpoint_append(d->file, ints, ni, reals, nd, err, sizeof err);
    pthread_mutex_lock(&d->lock);
    if (!rc) {
        d->stored++;
        d->per_rank[from]++;
    } else if (!d->io_failed) {
        d->io_failed = 1;
        snprintf(d->io_err, sizeof d->io_err, "%s", err);
    }
    pthread_cond_signal(&d->cond);
    pthread_mutex_unlock(&d->lock);
    return rc;
}

/* Rank 0's own records (the forwarding checkpoint's send). */
static int store(void *ctx, const long *ints, size_t ni, const double *reals, size_t nd)
{
    return store_from(ctx, 0, ints, ni, reals, nd);
}

/* Workers: one record to rank 0. */
static int send_record(void *ctx, const long *ints, size_t ni, const double *reals, size_t nd)
{
    cli_dist *d = ctx;
    size_t w = 2 + ni + nd;
    long long *buf = malloc(w * sizeof *buf);
    if (!buf) return -1;
    buf[0] = (long long)ni;
    buf[1] = (long long)nd;
    for (size_t j = 0; j < ni; ++j) buf[2 + j] = ints[j];
    for (size_t j = 0; j < nd; ++j) memcpy(&buf[2 + ni + j], &reals[j], sizeof reals[j]);
    pthread_mutex_lock(&d->lock);
    int rc = MPI_Send(buf, (int)w, MPI_LONG_LONG, 0, TAG_RECORD, d->comm) == MPI_SUCCESS ? 0 : -1;
    pthread_mutex_unlock(&d->lock);
    free(buf);
    return rc;
}

int cli_dist_start(cli_dist *d, const char *config_text, sd_checkpoint **ck, int share_records)
{
    if (!cli_dist_active(d)) return 0;
    sd_checkpoint *fw = NULL;
    if (d->rank == 0) {
        size_t nwords = 0;
        long long *words = pack_records(*ck, &nwords);
        if (!words || sd_checkpoint_forward(store, d, &fw) || unpack_records(fw, words, nwords)) {
            free(words);
            sd_checkpoint_close(fw, NULL, 0);
            cli_error("out of memory");
            return EXIT_FAILURE_IO;
        }
        if (!share_records) nwords = 0;
        long long hdr[3] = {0, (long long)strlen(config_text), (long long)nwords};
        MPI_Bcast(hdr, 3, MPI_LONG_LONG, 0, d->comm);
        MPI_Bcast((void *)config_text, (int)hdr[1], MPI_CHAR, 0, d->comm);
        MPI_Bcast(words, (int)nwords, MPI_LONG_LONG, 0, d->comm);
        free(words);
        d->started = 1;
        d->file = *ck;
        sd_checkpoint_keep_appended(d->file); /* the assembly reads every record back (job.c) */
    } else {
        if (sd_checkpoint_forward(send_record, d, &fw) || unpack_records(fw, d->start, d->start_words)) {
            sd_checkpoint_close(fw, NULL, 0);
            fprintf(stderr, "out of memory\n");
            return EXIT_FAILURE_IO;
        }
        free(d->start);
        d->start = NULL;
    }
    *ck = fw;
    return 0;
}

size_t cli_dist_stored(cli_dist *d)
{
    if (!cli_dist_active(d)) return 0;
    pthread_mutex_lock(&d->lock);
    size_t s = d->stored;
    pthread_mutex_unlock(&d->lock);
    return s;
}

/* ----- handing out items -------------------------------------------------- */

/* Rank 0, under d->lock: the next item, or n. */
static size_t next_item(cli_dist *d)
{
    if (d->failed || d->io_failed || d->any_stopped || cli_stop_signal()) return d->n;
    while (d->next < d->n && d->done && d->done[d->next]) d->next++;
    return d->next < d->n ? d->next++ : d->n;
}

static int claim_local(void *ctx, size_t *i)
{
    cli_dist *d = ctx;
    pthread_mutex_lock(&d->lock);
    *i = next_item(d);
    pthread_mutex_unlock(&d->lock);
    return *i < d->n;
}

static void failed_local(void *ctx, size_t i)
{
    cli_dist *d = ctx;
    (void)i;
    pthread_mutex_lock(&d->lock);
    d->failed = 1;
    pthread_mutex_unlock(&d->lock);
}

static int claim_remote(void *ctx, size_t *i)
{
    cli_dist *d = ctx;
    long long idx = -1;
    pthread_mutex_lock(&d->lock);
    MPI_Send(NULL, 0, MPI_BYTE, 0, TAG_CLAIM, d->comm);
    MPI_Recv(&idx, 1, MPI_LONG_LONG, 0, TAG_INDEX, d->comm, MPI_STATUS_IGNORE);
    pthread_mutex_unlock(&d->lock);
    if (idx < 0) return 0;
    *i = (size_t)idx;
    return 1;
}

static void failed_remote(void *ctx, size_t i)
{
    cli_dist *d = ctx;
    long long idx = (long long)i;
    pthread_mutex_lock(&d->lock);
    MPI_Send(&idx, 1, MPI_LONG_LONG, 0, TAG_FAIL, d->comm);
    pthread_mutex_unlock(&d->lock);
}

/* Rank 0's communication thread: answers claims, stores records, until
 * every worker has said it is done. Polls with short sleeps rather than
 * blocking in MPI_Recv, which spins in most MPI libraries and would take
 * a core from rank 0's own computation. */
static void *dispatcher(void *arg)
{
    cli_dist *d = arg;
    long long *buf = NULL;
    size_t cap = 0;
    int workers = d->size - 1, done = 0;
    while (done < workers) {
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, d->comm, &flag, &st);
        if (!flag) {
            struct timespec ts = {0, 200000};
            nanosleep(&ts, NULL);
            continue;
        }
        int count = 0;
        MPI_Get_count(&st, st.MPI_TAG == TAG_CLAIM ? MPI_BYTE : st.MPI_TAG == TAG_DONE ? MPI_INT : MPI_LONG_LONG,
                      &count);
        size_t need = (size_t)(count > 0 ? count : 1);
        if (need > cap) {
            long long *p = realloc(buf, need * sizeof *p);
            if (!p) MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE_IO);
            buf = p;
            cap = need;
        }
        if (st.MPI_TAG == TAG_CLAIM) {
            MPI_Recv(NULL, 0, MPI_BYTE, st.MPI_SOURCE, TAG_CLAIM, d->comm, MPI_STATUS_IGNORE);
            pthread_mutex_lock(&d->lock);
            size_t i = next_item(d);
            pthread_mutex_unlock(&d->lock);
            long long idx = i < d->n ? (long long)i : -1;
            MPI_Send(&idx, 1, MPI_LONG_LONG, st.MPI_SOURCE, TAG_INDEX, d->comm);
        } else if (st.MPI_TAG == TAG_DONE) {
            int stopped = 0;
            MPI_Recv(&stopped, 1, MPI_INT, st.MPI_SOURCE, TAG_DONE, d->comm, MPI_STATUS_IGNORE);
            /* A worker stopped by a signal: the job is being taken down
             * (or that rank was told to stop), so nothing new starts
             * anywhere; the checkpoint keeps what finished. */
            pthread_mutex_lock(&d->lock);
            if (stopped && !d->any_stopped) d->any_stopped = stopped;
            pthread_mutex_unlock(&d->lock);
            ++done;
        } else if (st.MPI_TAG == TAG_FAIL) {
            MPI_Recv(buf, count, MPI_LONG_LONG, st.MPI_SOURCE, TAG_FAIL, d->comm, MPI_STATUS_IGNORE);
            failed_local(d, (size_t)buf[0]);
        } else {
            MPI_Recv(buf, count, MPI_LONG_LONG, st.MPI_SOURCE, st.MPI_TAG, d->comm, MPI_STATUS_IGNORE);
            size_t ni = (size_t)buf[0], nd = count >= 2 ? (size_t)buf[1] : 0;
            if (st.MPI_TAG != TAG_RECORD || count < 2 || (size_t)count != 2 + ni + nd) {
                fprintf(stderr, "spurdyn: malformed message from rank %d\n", st.MPI_SOURCE);
                MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE_IO);
            }
            long *iv = malloc((ni + 1) * sizeof *iv);
            double *dv = malloc((nd + 1) * sizeof *dv);
            if (!iv || !dv) MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE_IO);
            for (size_t j = 0; j < ni; ++j) iv[j] = (long)buf[2 + j];
            for (size_t j = 0; j < nd; ++j) memcpy(&dv[j], &buf[2 + ni + j], sizeof dv[j]);
            store_from(d, st.MPI_SOURCE, iv, ni, dv, nd);
            free(iv);
            free(dv);
        }
    }
    free(buf);
    pthread_mutex_lock(&d->lock);
    d->thread_running = 0;
    pthread_cond_signal(&d->cond);
    pthread_mutex_unlock(&d->lock);
    return NULL;
}

const sd_work_source *cli_dist_source(cli_dist *d, size_t n, const unsigned char *done)
{
    if (!cli_dist_active(d)) return NULL;
    if (d->rank == 0) {
        d->n = n;
        d->next = 0;
        free(d->done);
        d->done = NULL;
        if (done && n) {
            d->done = malloc(n);
            if (!d->done) MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE_IO);
            memcpy(d->done, done, n);
        }
        d->source = (sd_work_source){claim_local, failed_local, d};
        d->thread_running = 1;
        d->dispatched = 1;
        if (pthread_create(&d->thread, NULL, dispatcher, d)) {
            fprintf(stderr, "spurdyn: cannot start the MPI dispatcher thread\n");
            MPI_Abort(MPI_COMM_WORLD, EXIT_FAILURE_IO);
        }
    } else {
        d->source = (sd_work_source){claim_remote, failed_remote, d};
    }
    return &d->source;
}

int cli_dist_end(cli_dist *d, int stopped, sd_checkpoint **ck, size_t *stored, void (*progress)(void *), void *ctx,
                 char *err, size_t errlen)
{
    *stored = 0;
    if (err && errlen) err[0] = '\0';
    if (!cli_dist_active(d)) return stopped != 0;
    d->ended = 1;
    if (d->rank > 0) {
        /* the signal that stopped this rank, or 1 (stopped by its hooks) */
        int s = stopped ? (cli_stop_signal() ? cli_stop_signal() : 1) : 0;
        pthread_mutex_lock(&d->lock);
        MPI_Send(&s, 1, MPI_INT, 0, TAG_DONE, d->comm);
        pthread_mutex_unlock(&d->lock);
        return s;
    }
    pthread_mutex_lock(&d->lock);
    while (d->thread_running) {
        struct timespec until;
        clock_gettime(CLOCK_REALTIME, &until);
        long ns = until.tv_nsec + 200000000L; /* 0.2 s on */
        until.tv_sec += ns / 1000000000L;
        until.tv_nsec = ns % 1000000000L;
        pthread_cond_timedwait(&d->cond, &d->lock, &until);
        if (progress && d->thread_running) {
            pthread_mutex_unlock(&d->lock);
            progress(ctx);
            pthread_mutex_lock(&d->lock);
        }
    }
    pthread_mutex_unlock(&d->lock);
    pthread_join(d->thread, NULL);
    sd_checkpoint_close(*ck, NULL, 0); /* the forwarding one */
    *ck = d->file;
    d->file = NULL;
    *stored = d->stored;
    if (d->io_failed && err && errlen) snprintf(err, errlen, "%s", d->io_err);
    return stopped || d->any_stopped || d->io_failed || cli_stop_signal();
}

int cli_dist_stop_signal(const cli_dist *d)
{
    return cli_dist_active(d) && d->rank == 0 && d->any_stopped > 1 ? d->any_stopped : 0;
}

void cli_dist_describe(const cli_dist *d, const char *unit, char *buf, size_t n)
{
    if (!n) return;
    buf[0] = '\0';
    if (!cli_dist_active(d) || d->rank) return;
    size_t k = (size_t)snprintf(buf, n, " on %d MPI ranks (%s computed per rank:", d->size, unit);
    for (int r = 0; r < d->size && k < n; ++r) k += (size_t)snprintf(buf + k, n - k, " %zu", d->per_rank[r]);
    if (k < n) snprintf(buf + k, n - k, ")");
}
