/* checkpoint.c — the append-only checkpoint file of resumable sweeps and
 * maps (spurdyn/checkpoint.h): a header with the run's identity written
 * atomically, then one CRC-protected text record per finished value with
 * doubles as IEEE-754 bit patterns; a torn tail is detected and cut off.
 */
#include "spurdyn/checkpoint.h"

#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "spurdyn/output.h"

typedef struct {
    size_t io, ni, dof, nd;   /* offsets and counts in the pools */
} record;

struct sd_checkpoint {
    int fd;
    char *path;
    double sync_interval;
    double last_sync;
    int dirty;
    record *rec;
    size_t nrec, caprec;
    long *ints;
    size_t nints, capints;
    double *reals;
    size_t nreals, capreals;
    size_t discarded;
    char *line;               /* formatting buffer of append */
    size_t linecap;
    int keep;                 /* appended records are also held (sd_checkpoint_keep_appended) */
    sd_checkpoint_send_fn send; /* forwarding checkpoint: where appends go (no file) */
    void *send_ctx;
    pthread_mutex_t lock;     /* serialises append */
};

enum { TAG_SWEEP = 1, TAG_MAP = 2, TAG_BASINS = 3 };

/* ----- small pieces ---------------------------------------------------------- */

static uint32_t crc32_update(uint32_t crc, const char *p, size_t n)
{
    crc = ~crc;
    for (size_t i = 0; i < n; ++i) {
        crc ^= (unsigned char)p[i];
        for (int b = 0; b < 8; ++b) crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
    }
    return ~crc;
}

static char *join_path(const char *dir, const char *name)
{
    size_t l = strlen(dir), n = l + strlen(name) + 2;
    char *p = malloc(n);
    if (p) snprintf(p, n, "%s%s%s", dir, l && dir[l - 1] == '/' ? "" : "/", name);
    return p;
}

static int sync_dir(const char *dir)
{
    int fd = open(dir, O_RDONLY);
    if (fd < 0) return -1;
    int rc = fsync(fd);
    close(fd);
    return rc;
}

static int write_all(int fd, const char *p, size_t n)
{
    while (n) {
        ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* Room for need elements of size bytes in the array *at points to
 * (capacity *cap, a first allocation of at least first); -1 when memory
 * runs out. The pointer is read and written with memcpy: at is a T **. */
static int grow(void *at, size_t *cap, size_t need, size_t size, size_t first)
{
    if (need <= *cap) return 0;
    size_t c = *cap ? *cap : first;
    while (c < need) c *= 2;
    void *old, *q;
    memcpy(&old, at, sizeof old);
    if (!(q = realloc(old, c * size))) return -1;
    memcpy(at, &q, sizeof q);
    *cap = c;
    return 0;
}

static int nomem(char *err, size_t errlen)
{
    snprintf(err, errlen, "out of memory");
    return SD_CKPT_ERR_NOMEM;
}

/* A growable string. */
typedef struct {
    char *s;
    size_t n, cap;
    int nomem;
} strbuf;

static void sb_add(strbuf *b, const char *p, size_t n)
{
    if (b->nomem || (b->nomem = grow(&b->s, &b->cap, b->n + n + 1, 1, 256) != 0)) return;
    memcpy(b->s + b->n, p, n);
    b->n += n;
    b->s[b->n] = '\0';
}

static void sb_str(strbuf *b, const char *s) { sb_add(b, s, strlen(s)); }

/* The header text: magic line, identity lines, CRC line. */
static char *header_text(const char *kind, const char *identity, size_t *len)
{
    strbuf b = {0};
    sb_str(&b, "spurdyn-checkpoint 1 ");
    sb_str(&b, kind);
    sb_str(&b, "\n");
    const char *p = identity;
    for (;;) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        sb_str(&b, "| ");
        sb_add(&b, p, n);
        sb_str(&b, "\n");
        if (!nl) break;
        p = nl + 1;
    }
    char crc[32];
    snprintf(crc, sizeof crc, "= %08" PRIx32 "\n", b.nomem ? 0u : crc32_update(0, b.s, b.n));
    sb_str(&b, crc);
    if (b.nomem) {
        free(b.s);
        return NULL;
    }
    *len = b.n;
    return b.s;
}

static int push_record(sd_checkpoint *ck, const long *iv, size_t ni, const double *dv, size_t nd)
{
    if (grow(&ck->rec, &ck->caprec, ck->nrec + 1, sizeof *ck->rec, 64) ||
        grow(&ck->ints, &ck->capints, ck->nints + ni, sizeof *ck->ints, 256) ||
        grow(&ck->reals, &ck->capreals, ck->nreals + nd, sizeof *ck->reals, 1024))
        return -1;
    ck->rec[ck->nrec++] = (record){.io = ck->nints, .ni = ni, .dof = ck->nreals, .nd = nd};
    if (ni) memcpy(ck->ints + ck->nints, iv, ni * sizeof *iv);
    if (nd) memcpy(ck->reals + ck->nreals, dv, nd * sizeof *dv);
    ck->nints += ni;
    ck->nreals += nd;
    return 0;
}

/* Parses one record line (with its newline, len bytes) into the pools.
 * 0: taken; 1: torn or damaged; -1: out of memory. */
static int parse_record(sd_checkpoint *ck, const char *line, size_t len, long **iv, size_t *icap, double **dv,
                        size_t *dcap)
{
    if (len < 2 || line[len - 1] != '\n' || memchr(line, '\0', len)) return 1;
    const char *hash = NULL;
    for (size_t i = len - 1; i-- > 0;)
        if (line[i] == '#' && i > 0 && line[i - 1] == ' ') {
            hash = line + i;
            break;
        }
    if (!hash || line + len - 1 - (hash + 1) != 8) return 1;
    char *end;
    unsigned long crc = strtoul(hash + 1, &end, 16);
    if (end != line + len - 1) return 1;
    size_t body = (size_t)(hash - 1 - line);
    if ((uint32_t)crc != crc32_update(0, line, body)) return 1;
    if (body < 2 || line[0] != 'R' || line[1] != ' ') return 1;
    const char *p = line + 1, *stop = line + body;
    errno = 0;
    unsigned long long ni = strtoull(p, &end, 10);
    if (end == p || *end != ' ') return 1;
    p = end;
    unsigned long long nd = strtoull(p, &end, 10);
    if (end == p || errno || ni > (1u << 20) || nd > (1ull << 32)) return 1;
    p = end;
    if (grow(iv, icap, (size_t)ni, sizeof **iv, (size_t)ni) ||
        grow(dv, dcap, (size_t)nd, sizeof **dv, (size_t)nd))
        return -1;
    for (size_t i = 0; i < ni; ++i) {
        if (p >= stop || *p != ' ') return 1;
        ++p;
        errno = 0;
        long v = strtol(p, &end, 10);
        if (end == p || end > stop || errno) return 1;
        (*iv)[i] = v;
        p = end;
    }
    for (size_t i = 0; i < nd; ++i) {
        if (p + 17 > stop || *p != ' ') return 1;
        ++p;
        uint64_t bits = 0;
        for (int k = 0; k < 16; ++k) {
            char ch = p[k];
            int d = ch >= '0' && ch <= '9' ? ch - '0' : ch >= 'a' && ch <= 'f' ? ch - 'a' + 10 : -1;
            if (d < 0) return 1;
            bits = bits << 4 | (uint64_t)d;
        }
        memcpy(&(*dv)[i], &bits, sizeof bits);
        p += 16;
    }
    if (p != stop) return 1;
    return push_record(ck, *iv, (size_t)ni, *dv, (size_t)nd) ? -1 : 0;
}

/* Line n of text into buf, from about 20 characters before column col
 * (where two identities first differ) and at most 60 characters long,
 * with "..." where it is cut. */
static void nth_line(const char *text, size_t n, size_t col, char *buf, size_t len)
{
    const char *p = text;
    for (; n > 0 && p; --n) {
        p = strchr(p, '\n');
        if (p) ++p;
    }
    if (!p) p = "";
    size_t l = strcspn(p, "\n"), from = col > 20 ? col - 20 : 0;
    if (from > l) from = l;
    size_t show = l - from > 60 ? 57 : l - from;
    snprintf(buf, len, "%s%.*s%s", from ? "..." : "", (int)show, p + from, from + show < l ? "..." : "");
}

/* Compares the stored header (text of hlen bytes) with the expected kind
 * and identity; 0 if equal, else SD_CKPT_MISMATCH with err. */
static int check_header(const char *path, const char *stored, size_t hlen, const char *kind, const char *identity,
                        char *err, size_t errlen)
{
    size_t elen;
    char *expect = header_text(kind, identity, &elen);
    if (!expect) return nomem(err, errlen);
    int same = elen == hlen && !memcmp(expect, stored, hlen);
    free(expect);
    if (same) return 0;
    /* Where do they differ? The stored identity back from its "| " lines. */
    char want[64];
    snprintf(want, sizeof want, "spurdyn-checkpoint 1 %s\n", kind);
    if (strncmp(stored, "spurdyn-checkpoint 1 ", 21)) {
        snprintf(err, errlen, "%s: not a spurdyn checkpoint (or its header is damaged)", path);
        return SD_CKPT_MISMATCH;
    }
    if (strncmp(stored, want, strlen(want))) {
        size_t l = strcspn(stored + 21, "\n");
        snprintf(err, errlen, "%s: a checkpoint of '%.*s', not of '%s'", path, (int)(l > 20 ? 20 : l), stored + 21,
                 kind);
        return SD_CKPT_MISMATCH;
    }
    strbuf b = {0};
    const char *p = stored + strlen(want);
    while (!strncmp(p, "| ", 2)) {
        const char *nl = strchr(p, '\n');
        if (b.n || p != stored + strlen(want)) sb_str(&b, "\n");
        sb_add(&b, p + 2, (size_t)(nl - p - 2));
        p = nl + 1;
    }
    const char *old = b.s ? b.s : "";
    size_t line = 0, col = 0;
    const char *a = old, *c = identity;
    for (; *a && *a == *c; ++a, ++c, ++col)
        if (*a == '\n') {
            ++line;
            col = (size_t)-1;
        }
    char l1[80], l2[80];
    nth_line(old, line, col, l1, sizeof l1);
    nth_line(identity, line, col, l2, sizeof l2);
    if (!*a && !*c)
        snprintf(err, errlen, "%s: damaged header", path);
    else
        snprintf(err, errlen, "%s: written by a different run ('%s' there, '%s' now)", path, l1, l2);
    free(b.s);
    return SD_CKPT_MISMATCH;
}

/* ----- opening, closing --------------------------------------------------- */

static void ck_free(sd_checkpoint *ck)
{
    if (!ck) return;
    if (ck->fd >= 0) close(ck->fd);
    pthread_mutex_destroy(&ck->lock);
    free(ck->path);
    free(ck->rec);
    free(ck->ints);
    free(ck->reals);
    free(ck->line);
    free(ck);
}

/* A new checkpoint: the header through a temporary file renamed into place. */
static int create_new(sd_checkpoint *ck, const char *dir, const char *kind, const char *identity, char *err,
                      size_t errlen)
{
    size_t hlen;
    char *h = header_text(kind, identity, &hlen);
    char *tmp = join_path(dir, ".checkpoint.tmp");
    if (!h || !tmp) {
        free(h);
        free(tmp);
        return nomem(err, errlen);
    }
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    int bad = fd < 0 || write_all(fd, h, hlen) || fsync(fd);
    int saved = errno;
    if (fd >= 0 && close(fd) && !bad) {
        bad = 1;
        saved = errno;
    }
    if (!bad && rename(tmp, ck->path)) {
        bad = 1;
        saved = errno;
    }
    free(h);
    if (bad) {
        unlink(tmp);
        free(tmp);
        snprintf(err, errlen, "%s: cannot write: %s", ck->path, strerror(saved));
        return SD_CKPT_ERR_IO;
    }
    free(tmp);
    sync_dir(dir);
    ck->fd = open(ck->path, O_WRONLY | O_APPEND);
    if (ck->fd < 0) {
        snprintf(err, errlen, "%s: cannot write: %s", ck->path, strerror(errno));
        return SD_CKPT_ERR_IO;
    }
    return 0;
}

/* Resuming: reads the header and the records of an existing file. 0, 1 (no
 * file: create a new one) or an error code. */
static int load_existing(sd_checkpoint *ck, const char *kind, const char *identity, char *err, size_t errlen)
{
    FILE *f = fopen(ck->path, "rb");
    if (!f) {
        if (errno == ENOENT) return 1;
        snprintf(err, errlen, "%s: cannot read: %s", ck->path, strerror(errno));
        return SD_CKPT_ERR_IO;
    }
    strbuf hdr = {0};
    char *line = NULL;
    size_t cap = 0;
    ssize_t n;
    int rc = 0, have_header = 0;
    /* the header: up to and including the "= CRC" line */
    while ((n = getline(&line, &cap, f)) > 0) {
        sb_add(&hdr, line, (size_t)n);
        if (line[0] == '=' && line[n - 1] == '\n') {
            have_header = 1;
            break;
        }
        if (hdr.n == (size_t)n && strncmp(line, "spurdyn-checkpoint ", 19)) break;
    }
    if (hdr.nomem) rc = nomem(err, errlen);
    else if (!have_header) {
        rc = SD_CKPT_MISMATCH;
        snprintf(err, errlen, "%s: not a spurdyn checkpoint (or its header is damaged)", ck->path);
    } else {
        rc = check_header(ck->path, hdr.s, hdr.n, kind, identity, err, errlen);
    }
    off_t valid = (off_t)hdr.n, size = valid;
    long *iv = NULL;
    double *dv = NULL;
    size_t icap = 0, dcap = 0;
    while (!rc && (n = getline(&line, &cap, f)) > 0) {
        size += n;
        int pr = parse_record(ck, line, (size_t)n, &iv, &icap, &dv, &dcap);
        if (pr > 0) break;
        if (pr < 0) rc = nomem(err, errlen);
        else valid = size;
    }
    if (!rc && ferror(f)) {
        rc = SD_CKPT_ERR_IO;
        snprintf(err, errlen, "%s: cannot read: %s", ck->path, strerror(errno));
    }
    free(iv);
    free(dv);
    free(line);
    free(hdr.s);
    fclose(f);
    if (rc) return rc;
    ck->fd = open(ck->path, O_WRONLY | O_APPEND);
    struct stat st;
    if (ck->fd < 0 || fstat(ck->fd, &st)) {
        snprintf(err, errlen, "%s: cannot write: %s", ck->path, strerror(errno));
        return SD_CKPT_ERR_IO;
    }
    if (st.st_size > valid) {
        ck->discarded = (size_t)(st.st_size - valid);
        if (ftruncate(ck->fd, valid) || fsync(ck->fd)) {
            snprintf(err, errlen, "%s: cannot cut off the torn tail: %s", ck->path, strerror(errno));
            return SD_CKPT_ERR_IO;
        }
    }
    return 0;
}

/* An empty checkpoint without a file, or NULL when memory runs out. */
static sd_checkpoint *ck_new(void)
{
    sd_checkpoint *ck = calloc(1, sizeof *ck);
    if (ck && pthread_mutex_init(&ck->lock, NULL)) {
        free(ck);
        return NULL;
    }
    if (ck) ck->fd = -1;
    return ck;
}

int sd_checkpoint_open(const char *dir, const char *kind, const char *identity, int resume, double sync_interval,
                       sd_checkpoint **out, char *err, size_t errlen)
{
    *out = NULL;
    if (err && errlen) err[0] = '\0';
    sd_checkpoint *ck = ck_new();
    if (!ck || !(ck->path = join_path(dir, SD_CHECKPOINT_NAME))) {
        ck_free(ck);
        return nomem(err, errlen);
    }
    ck->sync_interval = sync_interval;
    ck->last_sync = sd_monotonic_seconds();
    int rc = resume ? load_existing(ck, kind, identity, err, errlen) : 1;
    if (rc == 1) rc = create_new(ck, dir, kind, identity, err, errlen);
    if (rc) {
        ck_free(ck);
        return rc;
    }
    *out = ck;
    return SD_CKPT_OK;
}

size_t sd_checkpoint_nrecords(const sd_checkpoint *ck) { return ck->nrec; }
void sd_checkpoint_keep_appended(sd_checkpoint *ck) { ck->keep = 1; }
size_t sd_checkpoint_discarded(const sd_checkpoint *ck) { return ck->discarded; }

void sd_checkpoint_record(const sd_checkpoint *ck, size_t i, const long **ints, size_t *ni, const double **reals,
                          size_t *nd)
{
    const record *r = &ck->rec[i];
    *ints = ck->ints + r->io;
    *ni = r->ni;
    *reals = ck->reals + r->dof;
    *nd = r->nd;
}

int sd_checkpoint_forward(sd_checkpoint_send_fn send, void *ctx, sd_checkpoint **out)
{
    sd_checkpoint *ck = *out = ck_new();
    if (!ck) return SD_CKPT_ERR_NOMEM;
    ck->send = send;
    ck->send_ctx = ctx;
    return SD_CKPT_OK;
}

int sd_checkpoint_add_loaded(sd_checkpoint *ck, const long *ints, size_t ni, const double *reals, size_t nd)
{
    return push_record(ck, ints, ni, reals, nd) ? SD_CKPT_ERR_NOMEM : SD_CKPT_OK;
}

static int append_locked(sd_checkpoint *ck, const long *ints, size_t ni, const double *reals, size_t nd, char *err,
                         size_t errlen);

int sd_checkpoint_append(sd_checkpoint *ck, const long *ints, size_t ni, const double *reals, size_t nd, char *err,
                         size_t errlen)
{
    if (ck->send) {
        if (!ck->send(ck->send_ctx, ints, ni, reals, nd)) return SD_CKPT_OK;
        snprintf(err, errlen, "cannot send a record to the process keeping the checkpoint");
        return SD_CKPT_ERR_IO;
    }
    pthread_mutex_lock(&ck->lock);
    int rc = append_locked(ck, ints, ni, reals, nd, err, errlen);
    pthread_mutex_unlock(&ck->lock);
    return rc;
}

static int append_locked(sd_checkpoint *ck, const long *ints, size_t ni, const double *reals, size_t nd, char *err,
                         size_t errlen)
{
    size_t need = 64 + 22 * ni + 17 * nd;
    if (grow(&ck->line, &ck->linecap, need, 1, need)) return nomem(err, errlen);
    char *p = ck->line;
    p += sprintf(p, "R %zu %zu", ni, nd);
    for (size_t i = 0; i < ni; ++i) p += sprintf(p, " %ld", ints[i]);
    for (size_t i = 0; i < nd; ++i) {
        uint64_t bits;
        memcpy(&bits, &reals[i], sizeof bits);
        p += sprintf(p, " %016" PRIx64, bits);
    }
    uint32_t crc = crc32_update(0, ck->line, (size_t)(p - ck->line));
    p += sprintf(p, " #%08" PRIx32 "\n", crc);
    if (write_all(ck->fd, ck->line, (size_t)(p - ck->line))) {
        snprintf(err, errlen, "%s: write failed: %s", ck->path, strerror(errno));
        return SD_CKPT_ERR_IO;
    }
    ck->dirty = 1;
    if (ck->keep && push_record(ck, ints, ni, reals, nd)) return nomem(err, errlen);
    if (ck->sync_interval >= 0) {
        double t = ck->sync_interval > 0 ? sd_monotonic_seconds() : 0.0;
        if (ck->sync_interval == 0 || t - ck->last_sync >= ck->sync_interval) {
            if (fdatasync(ck->fd)) {
                snprintf(err, errlen, "%s: sync failed: %s", ck->path, strerror(errno));
                return SD_CKPT_ERR_IO;
            }
            ck->dirty = 0;
            ck->last_sync = ck->sync_interval > 0 ? t : 0.0;
        }
    }
    return 0;
}

int sd_checkpoint_close(sd_checkpoint *ck, char *err, size_t errlen)
{
    if (!ck) return 0;
    int rc = 0;
    if (ck->fd < 0) { /* forwarding: no file */
        ck_free(ck);
        return 0;
    }
    if (ck->dirty && fsync(ck->fd)) {
        snprintf(err, errlen, "%s: sync failed: %s", ck->path, strerror(errno));
        rc = SD_CKPT_ERR_IO;
    }
    if (close(ck->fd) && !rc) {
        snprintf(err, errlen, "%s: close failed: %s", ck->path, strerror(errno));
        rc = SD_CKPT_ERR_IO;
    }
    ck->fd = -1;
    ck_free(ck);
    return rc;
}

int sd_checkpoint_remove(const char *dir, char *err, size_t errlen)
{
    char *path = join_path(dir, SD_CHECKPOINT_NAME);
    if (!path) return nomem(err, errlen);
    int rc = 0;
    if (unlink(path) && errno != ENOENT) {
        snprintf(err, errlen, "%s: cannot remove: %s", path, strerror(errno));
        rc = SD_CKPT_ERR_IO;
    } else {
        sync_dir(dir);
    }
    free(path);
    return rc;
}

/* ----- sweeps ------------------------------------------------------------------ */

/* Appends a record whose reals are head[0 .. nh) then pts[0 .. 2 npts). */
static int append_with_points(sd_checkpoint *ck, const long *iv, size_t ni, const double *head, size_t nh,
                              const double *pts, size_t npts, char *err, size_t errlen)
{
    size_t nd = nh + 2 * npts;
    double *dv = malloc(nd * sizeof *dv);
    if (!dv) return nomem(err, errlen);
    memcpy(dv, head, nh * sizeof *dv);
    if (npts) memcpy(dv + nh, pts, 2 * npts * sizeof *dv);
    int rc = sd_checkpoint_append(ck, iv, ni, dv, nd, err, errlen);
    free(dv);
    return rc;
}

enum { SW_NI = 9, SW_ND = 10 };

int sd_checkpoint_put_sweep_row(sd_checkpoint *ck, size_t segment, size_t k, const sd_sweep_row *row,
                                const double *pts, char *err, size_t errlen)
{
    const long iv[SW_NI] = {TAG_SWEEP,   (long)segment,     (long)k,           row->direction,
                            row->impact, row->period,       row->back_contact, (long)row->poincare_count,
                            row->motion};
    const double head[SW_ND] = {row->value, row->tle,   row->x_min, row->x_max, row->x_rms,
                                row->F_max, row->disengaged_fraction, row->x_end, row->v_end, row->tle_error};
    return append_with_points(ck, iv, SW_NI, head, SW_ND, pts, row->poincare_count, err, errlen);
}

typedef struct {
    long segment, k;
    size_t rec;
} sweep_key;

static int cmp_sweep_key(const void *a, const void *b)
{
    const sweep_key *x = a, *y = b;
    if (x->segment != y->segment) return x->segment < y->segment ? -1 : 1;
    if (x->k != y->k) return x->k < y->k ? -1 : 1;
    return x->rec < y->rec ? -1 : x->rec > y->rec;
}

static int wrong_kind(const sd_checkpoint *ck, size_t i, char *err, size_t errlen)
{
    snprintf(err, errlen, "%s: record %zu is not a record of this kind of run", ck->path, i + 1);
    return SD_CKPT_MISMATCH;
}

int sd_checkpoint_sweep_rows(const sd_checkpoint *ck, sd_sweep_result **out, char *err, size_t errlen)
{
    *out = NULL;
    if (!ck->nrec) return 0;
    sweep_key *keys = malloc(ck->nrec * sizeof *keys);
    sd_sweep_result *r = calloc(1, sizeof *r);
    size_t npts = 0;
    int rc = SD_CKPT_ERR_NOMEM;
    if (!keys || !r) goto fail;
    for (size_t i = 0; i < ck->nrec; ++i) {
        const long *iv;
        const double *dv;
        size_t ni, nd;
        sd_checkpoint_record(ck, i, &iv, &ni, &dv, &nd);
        if (ni != SW_NI || iv[0] != TAG_SWEEP || iv[1] < 0 || iv[2] < 0 || iv[7] < 0 ||
            nd != SW_ND + 2 * (size_t)iv[7]) {
            rc = wrong_kind(ck, i, err, errlen);
            goto fail;
        }
        keys[i] = (sweep_key){iv[1], iv[2], i};
        npts += (size_t)iv[7];
    }
    qsort(keys, ck->nrec, sizeof *keys, cmp_sweep_key);
    r->rows = malloc(ck->nrec * sizeof *r->rows);
    r->poincare = malloc(2 * (npts ? npts : 1) * sizeof *r->poincare);
    if (!r->rows || !r->poincare) goto fail;
    long seg = -1, next = 0;
    for (size_t j = 0; j < ck->nrec; ++j) {
        if (keys[j].segment != seg) {
            seg = keys[j].segment;
            next = 0;
            r->segments++;
        }
        if (keys[j].k != next) continue; /* a duplicate or past a gap */
        ++next;
        const long *iv;
        const double *dv;
        size_t ni, nd;
        sd_checkpoint_record(ck, keys[j].rec, &iv, &ni, &dv, &nd);
        sd_sweep_row *w = &r->rows[r->nrows++];
        /* the fields in the order of sd_checkpoint_put_sweep_row's iv and head */
        *w = (sd_sweep_row){.direction = (int)iv[3], .impact = (int)iv[4], .period = (int)iv[5],
                            .back_contact = (int)iv[6], .poincare_count = (size_t)iv[7], .motion = (int)iv[8],
                            .value = dv[0], .tle = dv[1], .x_min = dv[2], .x_max = dv[3], .x_rms = dv[4],
                            .F_max = dv[5], .disengaged_fraction = dv[6], .x_end = dv[7], .v_end = dv[8],
                            .tle_error = dv[9], .poincare_first = r->npoincare};
        if (w->poincare_count)
            memcpy(r->poincare + 2 * r->npoincare, dv + SW_ND, 2 * w->poincare_count * sizeof *dv);
        r->npoincare += w->poincare_count;
    }
    free(keys);
    r->status = 0;
    *out = r;
    return 0;
fail:
    free(keys);
    sd_sweep_result_free(r);
    return rc == SD_CKPT_ERR_NOMEM ? nomem(err, errlen) : rc;
}

/* ----- maps -------------------------------------------------------------------- */

enum { MP_NI = 6, MP_ND = 7 };

int sd_checkpoint_put_map_point(sd_checkpoint *ck, size_t index, const sd_map_point *p, char *err, size_t errlen)
{
    const long iv[MP_NI] = {TAG_MAP, (long)index, p->period, p->back_contact, p->impact, p->motion};
    const double dv[MP_ND] = {p->x_value, p->y_value, p->tle, p->x_min, p->x_max, p->disengaged_fraction,
                              p->tle_error};
    return sd_checkpoint_append(ck, iv, MP_NI, dv, MP_ND, err, errlen);
}

int sd_checkpoint_map_points(const sd_checkpoint *ck, size_t total, unsigned char **done, sd_map_point **points,
                             size_t *ndone, char *err, size_t errlen)
{
    *done = calloc(total ? total : 1, 1);
    *points = calloc(total ? total : 1, sizeof **points);
    *ndone = 0;
    int rc = !*done || !*points ? nomem(err, errlen) : 0;
    for (size_t i = 0; i < ck->nrec && !rc; ++i) {
        const long *iv;
        const double *dv;
        size_t ni, nd;
        sd_checkpoint_record(ck, i, &iv, &ni, &dv, &nd);
        if (ni != MP_NI || nd != MP_ND || iv[0] != TAG_MAP || iv[1] < 0 || (size_t)iv[1] >= total) {
            rc = wrong_kind(ck, i, err, errlen);
            break;
        }
        size_t k = (size_t)iv[1];
        if ((*done)[k]) continue;
        (*done)[k] = 1;
        (*points)[k] = (sd_map_point){.period = (int)iv[2], .back_contact = (int)iv[3], .impact = (int)iv[4],
                                      .motion = (int)iv[5], .x_value = dv[0], .y_value = dv[1], .tle = dv[2],
                                      .x_min = dv[3], .x_max = dv[4], .disengaged_fraction = dv[5],
                                      .tle_error = dv[6]};
        ++*ndone;
    }
    if (rc) {
        free(*done);
        free(*points);
        *done = NULL;
        *points = NULL;
    }
    return rc;
}

/* ----- basins -------------------------------------------------------------------- */

enum { BC_NI = 4, BC_ND = 5 }; /* + 2 npts doubles */

int sd_checkpoint_put_basins_cell(sd_checkpoint *ck, size_t index, const sd_basins_cell_state *c, char *err,
                                  size_t errlen)
{
    const long iv[BC_NI] = {TAG_BASINS, (long)index, c->period, (long)c->npts};
    const double head[BC_ND] = {c->tle, c->box[0], c->box[1], c->box[2], c->box[3]};
    return append_with_points(ck, iv, BC_NI, head, BC_ND, c->pts, c->npts, err, errlen);
}

int sd_checkpoint_basins_cells(const sd_checkpoint *ck, size_t total, unsigned char **done,
                               sd_basins_cell_state **cells, double **pts, size_t *ndone, char *err, size_t errlen)
{
    size_t npts = 0;
    for (size_t i = 0; i < ck->nrec; ++i) {
        const long *iv;
        const double *dv;
        size_t ni, nd;
        sd_checkpoint_record(ck, i, &iv, &ni, &dv, &nd);
        if (ni != BC_NI || iv[0] != TAG_BASINS || iv[1] < 0 || (size_t)iv[1] >= total || iv[3] < 0 ||
            nd != BC_ND + 2 * (size_t)iv[3])
            return wrong_kind(ck, i, err, errlen);
        npts += (size_t)iv[3];
    }
    *done = calloc(total ? total : 1, 1);
    *cells = calloc(total ? total : 1, sizeof **cells);
    *pts = malloc(2 * (npts ? npts : 1) * sizeof **pts);
    *ndone = 0;
    if (!*done || !*cells || !*pts) {
        free(*done);
        free(*cells);
        free(*pts);
        *done = NULL;
        *cells = NULL;
        *pts = NULL;
        return nomem(err, errlen);
    }
    size_t used = 0;
    for (size_t i = 0; i < ck->nrec; ++i) {
        const long *iv;
        const double *dv;
        size_t ni, nd;
        sd_checkpoint_record(ck, i, &iv, &ni, &dv, &nd);
        size_t k = (size_t)iv[1], n = (size_t)iv[3];
        if ((*done)[k]) continue;
        (*done)[k] = 1;
        sd_basins_cell_state *c = &(*cells)[k];
        c->period = (int)iv[2];
        c->tle = dv[0];
        memcpy(c->box, dv + 1, sizeof c->box);
        c->npts = n;
        c->pts = *pts + 2 * used;
        if (n) memcpy(*pts + 2 * used, dv + BC_ND, 2 * n * sizeof **pts);
        used += n;
        ++*ndone;
    }
    return 0;
}
