/* pool.c — the one thread pool of the analyses (spurdyn/map.h:
 * sd_map_parallel): dynamically scheduled items from an atomic index
 * counter or a work source (the MPI ranks' shared sequence), results by
 * index, the first failing index kept deterministic, progress gathered on
 * the caller's thread.
 */
#include <pthread.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>

#include "spurdyn/pool.h"
#include "spurdyn/grid.h"

/* ----- the pool ------------------------------------------------------------ */

struct sd_map_pool {
    size_t n;
    sd_map_item_fn fn;
    void *ctx;
    const sd_work_source *src; /* NULL: indices from `next` */
    atomic_size_t next;      /* next index to hand out */
    atomic_size_t limit;     /* smallest failed index so far (n: none) */
    int threaded;
    pthread_mutex_t lock;    /* guards everything below when threaded */
    pthread_cond_t cond;
    size_t done;             /* items finished or skipped */
    int running;             /* workers still in their loop */
    double *partial;         /* per worker: fraction of its current item */
    int nworkers;
    size_t fail_index;       /* smallest failed index and its status, message */
    int fail_status;
    char fail_msg[512];
};

typedef struct {
    sd_map_pool *pool;
    int worker;
} worker_arg;

void sd_map_partial(sd_map_pool *p, int worker, double fraction)
{
    if (worker < 0 || worker >= p->nworkers) return;
    if (!p->threaded) {
        p->partial[worker] = fraction;
        return;
    }
    pthread_mutex_lock(&p->lock);
    p->partial[worker] = fraction;
    pthread_cond_signal(&p->cond);
    pthread_mutex_unlock(&p->lock);
}

static void lower_limit(sd_map_pool *p, size_t i)
{
    size_t cur = atomic_load(&p->limit);
    while (i < cur && !atomic_compare_exchange_weak(&p->limit, &cur, i)) {
    }
}

/* The next index to run (n: none left). A source is called under the
 * pool's lock so that it never runs concurrently (spurdyn/map.h). */
static size_t take_index(sd_map_pool *p)
{
    if (!p->src) return atomic_fetch_add(&p->next, 1);
    size_t i = p->n;
    if (p->threaded) pthread_mutex_lock(&p->lock);
    if (!p->src->claim(p->src->ctx, &i) || i >= p->n) i = p->n;
    if (p->threaded) pthread_mutex_unlock(&p->lock);
    return i;
}

static void tell_failure(sd_map_pool *p, size_t i)
{
    if (!p->src || !p->src->failed) return;
    if (p->threaded) pthread_mutex_lock(&p->lock);
    p->src->failed(p->src->ctx, i);
    if (p->threaded) pthread_mutex_unlock(&p->lock);
}

static void item_done(sd_map_pool *p, int worker, size_t i, int status, const char *msg)
{
    if (p->threaded) pthread_mutex_lock(&p->lock);
    p->done++;
    p->partial[worker] = 0.0;
    if (status && i < p->fail_index) {
        p->fail_index = i;
        p->fail_status = status;
        snprintf(p->fail_msg, sizeof p->fail_msg, "%s", msg);
    }
    if (p->threaded) {
        pthread_cond_signal(&p->cond);
        pthread_mutex_unlock(&p->lock);
    }
}

/* Takes indices until none is left; returns after the caller's progress
 * (single-threaded use) if report is set. */
static void work(sd_map_pool *p, int worker, void (*report)(sd_map_pool *, void *), void *rctx)
{
    char msg[512];
    for (;;) {
        size_t i = take_index(p);
        if (i >= p->n) break;
        int st = 0;
        msg[0] = '\0';
        /* Skip items past a known failure: they would be dropped anyway.
         * The limit only ever falls to a failed index, which is never below
         * the first failing one, so every index before that still runs. */
        if (i < atomic_load(&p->limit)) {
            st = p->fn(p->ctx, p, i, worker, msg, sizeof msg);
            if (st) {
                lower_limit(p, i);
                tell_failure(p, i);
            }
        }
        item_done(p, worker, i, st, msg);
        if (report) report(p, rctx);
    }
}

static void *worker_main(void *arg)
{
    worker_arg *w = arg;
    work(w->pool, w->worker, NULL, NULL);
    pthread_mutex_lock(&w->pool->lock);
    w->pool->running--;
    pthread_cond_signal(&w->pool->cond);
    pthread_mutex_unlock(&w->pool->lock);
    return NULL;
}

static double pool_fraction(const sd_map_pool *p)
{
    double d = (double)p->done;
    for (int w = 0; w < p->nworkers; ++w) d += p->partial[w];
    return p->n ? d / (double)p->n : 1.0;
}

typedef struct {
    void (*fn)(void *, double);
    void *ctx;
    double last;
} progress_state;

static void report_single(sd_map_pool *p, void *ctx)
{
    progress_state *ps = ctx;
    double f = pool_fraction(p);
    if (ps->fn && f - ps->last >= 0.005) {
        ps->last = f;
        ps->fn(ps->ctx, f);
    }
}

size_t sd_map_parallel(size_t n, int threads, sd_map_item_fn fn, void *ctx, void (*on_progress)(void *, double),
                       void *pctx, int *status, char *err, size_t errlen)
{
    return sd_map_parallel_from(NULL, n, threads, fn, ctx, on_progress, pctx, status, err, errlen);
}

size_t sd_map_parallel_from(const sd_work_source *src, size_t n, int threads, sd_map_item_fn fn, void *ctx,
                            void (*on_progress)(void *, double), void *pctx, int *status, char *err, size_t errlen)
{
    sd_map_pool p = {.n = n, .fn = fn, .ctx = ctx, .src = src, .fail_index = n};
    atomic_init(&p.next, 0);
    atomic_init(&p.limit, n);
    int nw = sd_sweep_threads(threads);
    if ((size_t)nw > n) nw = n ? (int)n : 1;
    double partial1 = 0.0;
    p.partial = nw > 1 ? calloc((size_t)nw, sizeof *p.partial) : NULL;
    if (!p.partial) {
        nw = 1;
        p.partial = &partial1;
    }
    p.nworkers = nw;
    progress_state ps = {on_progress, pctx, -1.0};

    if (nw > 1 && !pthread_mutex_init(&p.lock, NULL)) {
        if (!pthread_cond_init(&p.cond, NULL)) {
            pthread_t *tid = malloc((size_t)nw * sizeof *tid);
            worker_arg *wa = malloc((size_t)nw * sizeof *wa);
            int started = 0;
            if (tid && wa) {
                p.threaded = 1;
                pthread_mutex_lock(&p.lock);
                for (int t = 0; t < nw; ++t) {
                    wa[t] = (worker_arg){&p, t};
                    if (pthread_create(&tid[t], NULL, worker_main, &wa[t])) break;
                    ++started;
                    ++p.running;
                }
                while (p.running > 0) {
                    double f = pool_fraction(&p);
                    if (on_progress && f - ps.last >= 0.005) {
                        ps.last = f;
                        pthread_mutex_unlock(&p.lock);
                        on_progress(pctx, f);
                        pthread_mutex_lock(&p.lock);
                        continue;
                    }
                    pthread_cond_wait(&p.cond, &p.lock);
                }
                pthread_mutex_unlock(&p.lock);
                for (int t = 0; t < started; ++t) pthread_join(tid[t], NULL);
                p.threaded = 0;
            }
            free(tid);
            free(wa);
            pthread_cond_destroy(&p.cond);
        }
        pthread_mutex_destroy(&p.lock);
    }
    /* Single-threaded, or whatever no thread took. */
    work(&p, 0, report_single, &ps);
    if (on_progress) on_progress(pctx, 1.0);
    if (p.partial != &partial1) free(p.partial);
    if (status) *status = p.fail_index < n ? p.fail_status : 0;
    if (err && errlen) snprintf(err, errlen, "%s", p.fail_index < n ? p.fail_msg : "");
    return p.fail_index;
}

