/* test_checkpoint.c — the checkpoint of resumable sweeps and maps
 * (spurdyn/checkpoint.h) and the resume hooks of sd_sweep_run and
 * sd_map_run: records read back bit for bit (NaN signs, infinities,
 * subnormals); a torn tail and a damaged record are discarded and cut off,
 * new records follow the valid ones; another identity or kind is refused
 * with the differing line named; a run stopped by should_stop after some
 * values (and one stopped by on_value) resumed from its checkpoint gives a
 * result bit-identical to the uninterrupted run, for 1 and 2 threads and
 * with a different thread count on resume. */
#include <math.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "spurdyn/checkpoint.h"
#include "spurdyn/schema.h"

static sd_config *config(const char *const *sets)
{
    size_t n;
    const sd_config_key *s = sd_schema(&n);
    sd_config *c = sd_config_alloc(s, n);
    char err[512];
    for (; sets && *sets; ++sets)
        if (sd_config_set(c, *sets, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            abort();
        }
    return c;
}

static int same_bits(const double *a, const double *b, size_t n) { return memcmp(a, b, n * sizeof *a) == 0; }

static long file_size(const char *path)
{
    struct stat st;
    return stat(path, &st) ? -1 : (long)st.st_size;
}

/* ----- records -------------------------------------------------------------- */

static void test_records(const char *dir)
{
    char err[512], path[600];
    snprintf(path, sizeof path, "%s/%s", dir, SD_CHECKPOINT_NAME);
    const double special[] = {NAN, -NAN, INFINITY, -INFINITY, 0.0, -0.0, 5e-324, 1.0 / 3.0, -1.7976931348623157e308};
    const long ints[] = {1, -2, 300000, 0};
    sd_checkpoint *ck;
    int rc = sd_checkpoint_open(dir, "test", "identity line 1\nline 2\n", 1, 0.0, &ck, err, sizeof err);
    CHECK(rc == SD_CKPT_OK, "resume without a file: a new checkpoint");
    if (rc) return;
    CHECK(sd_checkpoint_nrecords(ck) == 0, "a new checkpoint has no records");
    for (int k = 0; k < 2; ++k) CHECK(!sd_checkpoint_append(ck, ints, 4, special, 9, err, sizeof err), "append");
    CHECK(sd_checkpoint_nrecords(ck) == 0, "appended records go to the file only, by default");
    sd_checkpoint_keep_appended(ck);
    CHECK(!sd_checkpoint_append(ck, ints, 4, special, 9, err, sizeof err), "append");
    CHECK(sd_checkpoint_nrecords(ck) == 1, "after keep_appended an appended record is held too");
    {
        const long *iv;
        const double *dv;
        size_t ni, nd;
        sd_checkpoint_record(ck, 0, &iv, &ni, &dv, &nd);
        CHECK(ni == 4 && nd == 9 && iv[2] == 300000 && !memcmp(dv, special, sizeof special),
              "the held record is the appended one, bit for bit");
    }
    CHECK(!sd_checkpoint_close(ck, err, sizeof err), "close");

    rc = sd_checkpoint_open(dir, "test", "identity line 1\nline 2\n", 1, 0.0, &ck, err, sizeof err);
    CHECK(rc == SD_CKPT_OK && sd_checkpoint_nrecords(ck) == 3, "three records read back");
    if (rc) return;
    CHECK(sd_checkpoint_discarded(ck) == 0, "nothing discarded from a whole file");
    for (size_t i = 0; i < sd_checkpoint_nrecords(ck); ++i) {
        const long *iv;
        const double *dv;
        size_t ni, nd;
        sd_checkpoint_record(ck, i, &iv, &ni, &dv, &nd);
        CHECK(ni == 4 && nd == 9 && !memcmp(iv, ints, sizeof ints) && same_bits(dv, special, 9),
              "records bit-identical (NaN signs, infinities, -0, subnormals)");
    }
    sd_checkpoint_close(ck, err, sizeof err);

    /* torn tail: cut the last record in the middle */
    long size = file_size(path);
    CHECK(truncate(path, size - 40) == 0, "truncate");
    rc = sd_checkpoint_open(dir, "test", "identity line 1\nline 2\n", 1, 0.0, &ck, err, sizeof err);
    CHECK(rc == SD_CKPT_OK && sd_checkpoint_nrecords(ck) == 2, "torn last record discarded");
    if (rc) return;
    CHECK(sd_checkpoint_discarded(ck) > 0, "the discarded bytes are counted");
    CHECK(!sd_checkpoint_append(ck, ints, 2, special + 2, 1, err, sizeof err), "append after a torn tail");
    sd_checkpoint_close(ck, err, sizeof err);
    rc = sd_checkpoint_open(dir, "test", "identity line 1\nline 2\n", 1, 0.0, &ck, err, sizeof err);
    CHECK(rc == SD_CKPT_OK && sd_checkpoint_nrecords(ck) == 3 && sd_checkpoint_discarded(ck) == 0,
          "the torn tail was cut off before appending");
    if (rc) return;
    sd_checkpoint_close(ck, err, sizeof err);

    /* damaged record: one changed digit in the second record ends the valid part */
    FILE *f = fopen(path, "r+");
    char line[4096];
    long pos = 0;
    int nrec = 0;
    while (f && fgets(line, sizeof line, f)) {
        if (line[0] == 'R' && ++nrec == 2) {
            char *hex = strchr(line + 12, ' ');
            long at = pos + (long)(hex - line) + 3;
            fseek(f, at, SEEK_SET);
            int ch = fgetc(f);
            fseek(f, at, SEEK_SET);
            fputc(ch == '0' ? '1' : '0', f);
            break;
        }
        pos += (long)strlen(line);
    }
    if (f) fclose(f);
    rc = sd_checkpoint_open(dir, "test", "identity line 1\nline 2\n", 1, 0.0, &ck, err, sizeof err);
    CHECK(rc == SD_CKPT_OK && sd_checkpoint_nrecords(ck) == 1, "a damaged record and all after it discarded");
    if (!rc) sd_checkpoint_close(ck, err, sizeof err);

    /* another identity, another kind */
    rc = sd_checkpoint_open(dir, "test", "identity line 1\nline 3\n", 1, 0.0, &ck, err, sizeof err);
    CHECK(rc == SD_CKPT_MISMATCH && ck == NULL, "another identity is refused");
    CHECK(strstr(err, "'line 2' there, 'line 3' now") != NULL, "the message names the differing line");
    if (!strstr(err, "line 3")) fprintf(stderr, "  message: %s\n", err);
    CHECK(strchr(err, '\n') == NULL, "one line");
    rc = sd_checkpoint_open(dir, "other", "identity line 1\nline 2\n", 1, 0.0, &ck, err, sizeof err);
    CHECK(rc == SD_CKPT_MISMATCH, "another kind is refused");
    CHECK(file_size(path) > 0, "a refused checkpoint stays");

    /* without resume: replaced */
    rc = sd_checkpoint_open(dir, "test", "identity line 1\nline 3\n", 0, -1.0, &ck, err, sizeof err);
    CHECK(rc == SD_CKPT_OK && sd_checkpoint_nrecords(ck) == 0, "without resume an old checkpoint is replaced");
    if (!rc) sd_checkpoint_close(ck, err, sizeof err);
    CHECK(!sd_checkpoint_remove(dir, err, sizeof err) && file_size(path) < 0, "remove");
    CHECK(!sd_checkpoint_remove(dir, err, sizeof err), "removing a missing checkpoint is fine");
}

/* ----- sweeps ---------------------------------------------------------------- */

typedef struct {
    sd_checkpoint *ck;
    atomic_int values;       /* computed so far */
    int stop_after;          /* should_stop once this many are done (0: never) */
    int fail_after;          /* on_value returns nonzero at this count (0: never) */
} hooks;

static int stop_now(void *ctx)
{
    hooks *h = ctx;
    return h->stop_after && atomic_load(&h->values) >= h->stop_after;
}

static int sweep_value(void *ctx, size_t segment, size_t k, const sd_sweep_row *row, const double *pts)
{
    hooks *h = ctx;
    char err[512];
    if (sd_checkpoint_put_sweep_row(h->ck, segment, k, row, pts, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    int n = atomic_fetch_add(&h->values, 1) + 1;
    return h->fail_after && n == h->fail_after;
}

static int same_sweep(const sd_sweep_result *a, const sd_sweep_result *b)
{
    if (a->nrows != b->nrows || a->npoincare != b->npoincare || a->status != b->status || strcmp(a->fault, b->fault))
        return 0;
    for (size_t i = 0; i < a->nrows; ++i) {
        const sd_sweep_row *p = &a->rows[i], *q = &b->rows[i];
        const double dp[] = {p->value, p->tle, p->x_min, p->x_max, p->x_rms, p->F_max, p->disengaged_fraction,
                             p->x_end, p->v_end, p->tle_error};
        const double dq[] = {q->value, q->tle, q->x_min, q->x_max, q->x_rms, q->F_max, q->disengaged_fraction,
                             q->x_end, q->v_end, q->tle_error};
        if (!same_bits(dp, dq, 10) || p->direction != q->direction || p->impact != q->impact ||
            p->period != q->period || p->back_contact != q->back_contact || p->poincare_first != q->poincare_first ||
            p->poincare_count != q->poincare_count || p->motion != q->motion)
            return 0;
    }
    return same_bits(a->poincare, b->poincare, 2 * a->npoincare);
}

/* Runs o once stopped (by should_stop after `stop` values, or by on_value
 * failing at `fail`), then resumed with `threads2`; compares with ref. */
static void sweep_interrupted(const char *dir, const sd_config *c, sd_sweep_options o, const sd_sweep_result *ref,
                              int stop, int fail, int threads2, const char *what)
{
    char err[512];
    hooks h = {.stop_after = stop, .fail_after = fail};
    atomic_init(&h.values, 0);
    CHECK(!sd_checkpoint_open(dir, "sweep", "id", 0, -1.0, &h.ck, err, sizeof err), "open");
    o.on_value = sweep_value;
    o.should_stop = stop_now;
    o.hook_ctx = &h;
    sd_sweep_result *r = NULL;
    int rc = sd_sweep_run(c, &o, &r, err, sizeof err);
    CHECK(rc == SD_SWEEP_STOPPED && r == NULL, what);
    int done = atomic_load(&h.values);
    CHECK(done >= (stop ? stop : fail) && (size_t)done < ref->nrows, "stopped part-way");
    sd_checkpoint_close(h.ck, err, sizeof err);

    CHECK(!sd_checkpoint_open(dir, "sweep", "id", 1, -1.0, &h.ck, err, sizeof err), "reopen");
    CHECK(sd_checkpoint_nrecords(h.ck) == (size_t)done, "every finished value is in the checkpoint");
    sd_sweep_result *prev = NULL;
    CHECK(!sd_checkpoint_sweep_rows(h.ck, &prev, err, sizeof err) && prev && prev->nrows == (size_t)done,
          "the checkpoint's rows");
    h.stop_after = h.fail_after = 0;
    atomic_store(&h.values, 0);
    o.resume = prev;
    o.threads = threads2;
    rc = sd_sweep_run(c, &o, &r, err, sizeof err);
    CHECK(rc == SD_SWEEP_OK && r && same_sweep(r, ref), what);
    CHECK(atomic_load(&h.values) + done == (int)ref->nrows, "only the missing values were computed");
    sd_sweep_result_free(r);
    sd_sweep_result_free(prev);
    sd_checkpoint_close(h.ck, err, sizeof err);
}

static void test_sweep(const char *dir)
{
    const char *sets[] = {"solver.transient=20", "solver.periods=20", NULL};
    sd_config *c = config(sets);
    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = 1.0;
    o.to = 1.6;
    o.points = 8;
    o.directions = SD_SWEEP_UP | SD_SWEEP_DOWN;
    o.impact = SD_SWEEP_IMPACT_ON | SD_SWEEP_IMPACT_OFF;
    o.tle = 1;
    o.threads = 2;
    char err[512];
    sd_sweep_result *ref = NULL;
    CHECK(sd_sweep_run(c, &o, &ref, err, sizeof err) == SD_SWEEP_OK, "reference sweep");
    if (!ref) return;
    sweep_interrupted(dir, c, o, ref, 5, 0, 1, "sweep stopped after 5 values, resumed with 1 thread: identical");
    o.threads = 1;
    sweep_interrupted(dir, c, o, ref, 13, 0, 3, "sweep stopped after 13 values (1 thread), resumed with 3: identical");
    sweep_interrupted(dir, c, o, ref, 0, 9, 2, "sweep stopped by on_value, resumed: identical");

    /* a resume that is not of this sweep */
    sd_sweep_options bad = o;
    bad.resume = ref;
    bad.from = 1.1;
    sd_sweep_result *r = NULL;
    int rc = sd_sweep_run(c, &bad, &r, err, sizeof err);
    CHECK(rc == SD_SWEEP_ERR_ARG && !r && strstr(err, "resume"), "rows of another sweep are refused");
    /* a complete resume computes nothing */
    hooks h = {0};
    atomic_init(&h.values, 0);
    o.resume = ref;
    o.on_value = sweep_value;
    o.hook_ctx = &h;
    rc = sd_sweep_run(c, &o, &r, err, sizeof err);
    CHECK(rc == SD_SWEEP_OK && r && same_sweep(r, ref) && atomic_load(&h.values) == 0,
          "a complete resume computes nothing");
    sd_sweep_result_free(r);
    sd_sweep_result_free(ref);
    sd_config_free(c);
}

/* ----- maps ------------------------------------------------------------------- */

static int map_point(void *ctx, size_t index, const sd_map_point *p)
{
    hooks *h = ctx;
    char err[512];
    if (sd_checkpoint_put_map_point(h->ck, index, p, err, sizeof err)) return 1;
    int n = atomic_fetch_add(&h->values, 1) + 1;
    return h->fail_after && n == h->fail_after;
}

static int same_map(const sd_map_result *a, const sd_map_result *b)
{
    if (a->npoints != b->npoints || a->status != b->status || strcmp(a->fault, b->fault)) return 0;
    for (size_t i = 0; i < a->npoints; ++i) {
        const sd_map_point *p = &a->points[i], *q = &b->points[i];
        const double dp[] = {p->x_value, p->y_value, p->tle, p->x_min, p->x_max, p->disengaged_fraction,
                             p->tle_error};
        const double dq[] = {q->x_value, q->y_value, q->tle, q->x_min, q->x_max, q->disengaged_fraction,
                             q->tle_error};
        if (!same_bits(dp, dq, 7) || p->period != q->period || p->back_contact != q->back_contact ||
            p->impact != q->impact || p->motion != q->motion)
            return 0;
    }
    return 1;
}

static void test_map(const char *dir)
{
    const char *sets[] = {"solver.transient=20", "solver.periods=20", NULL};
    sd_config *c = config(sets);
    sd_map_options o = sd_map_options_default();
    o.x = (sd_map_axis){"model.omega", 1.0, 1.6, 5};
    o.y = (sd_map_axis){"model.load", 0.1, 0.3, 4};
    o.tle = 1;
    o.threads = 3;
    char err[512];
    sd_map_result *ref = NULL;
    CHECK(sd_map_run(c, &o, &ref, err, sizeof err) == SD_MAP_OK, "reference map");
    if (!ref) return;
    for (int pass = 0; pass < 2; ++pass) {
        hooks h = {.stop_after = pass ? 0 : 7, .fail_after = pass ? 11 : 0};
        atomic_init(&h.values, 0);
        CHECK(!sd_checkpoint_open(dir, "map", "id", 0, -1.0, &h.ck, err, sizeof err), "open");
        sd_map_options oi = o;
        oi.on_point = map_point;
        oi.should_stop = stop_now;
        oi.hook_ctx = &h;
        sd_map_result *r = NULL;
        int rc = sd_map_run(c, &oi, &r, err, sizeof err);
        CHECK(rc == SD_MAP_STOPPED && !r, pass ? "map stopped by on_point" : "map stopped by should_stop");
        int done = atomic_load(&h.values);
        sd_checkpoint_close(h.ck, err, sizeof err);
        CHECK(!sd_checkpoint_open(dir, "map", "id", 1, -1.0, &h.ck, err, sizeof err), "reopen");
        unsigned char *dn = NULL;
        sd_map_point *pts = NULL;
        size_t ndone = 0;
        CHECK(!sd_checkpoint_map_points(h.ck, ref->total, &dn, &pts, &ndone, err, sizeof err) &&
                  ndone == (size_t)done && done < (int)ref->total,
              "the checkpoint's points");
        h.stop_after = h.fail_after = 0;
        atomic_store(&h.values, 0);
        oi.resume_done = dn;
        oi.resume_points = pts;
        oi.threads = pass ? 1 : 2;
        rc = sd_map_run(c, &oi, &r, err, sizeof err);
        CHECK(rc == SD_MAP_OK && r && same_map(r, ref), "map resumed from its checkpoint: identical");
        CHECK(atomic_load(&h.values) + done == (int)ref->total, "only the missing points were computed");
        sd_map_result_free(r);
        free(dn);
        free(pts);
        sd_checkpoint_close(h.ck, err, sizeof err);
    }
    sd_map_result_free(ref);
    sd_config_free(c);
}

int main(void)
{
    char dir[] = "/tmp/spurdyn-test-checkpoint.XXXXXX";
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_records(dir);
    test_sweep(dir);
    test_map(dir);
    char err[512];
    sd_checkpoint_remove(dir, err, sizeof err);
    rmdir(dir);
    return check_report("test_checkpoint");
}
