/* output.c — atomic output files, provenance headers, JSON strings and
 * output directories. */
#include "spurdyn/output.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "spurdyn/version.h"

struct sd_outfile {
    FILE *fp;
    char *tmp, *final;
};

static void outfile_release(sd_outfile *f)
{
    if (!f) return;
    free(f->tmp);
    free(f->final);
    free(f);
}

sd_outfile *sd_outfile_open(const char *dir, const char *name, char *err, size_t errlen)
{
    sd_outfile *f = calloc(1, sizeof *f);
    size_t n = strlen(dir) + strlen(name) + 32;
    if (!f || !(f->tmp = malloc(n)) || !(f->final = malloc(n))) {
        outfile_release(f);
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    snprintf(f->final, n, "%s/%s", dir, name);
    snprintf(f->tmp, n, "%s/.%s.XXXXXX", dir, name);
    int fd = mkstemp(f->tmp);
    if (fd >= 0) {
        /* mkstemp makes the file 0600; results are ordinary files. */
        mode_t mask = umask(0);
        umask(mask);
        fchmod(fd, 0666 & ~mask);
    }
    if (fd < 0 || !(f->fp = fdopen(fd, "w"))) {
        snprintf(err, errlen, "%s: cannot write: %s", f->final, strerror(errno));
        if (fd >= 0) {
            close(fd);
            unlink(f->tmp);
        }
        outfile_release(f);
        return NULL;
    }
    return f;
}

FILE *sd_outfile_stream(sd_outfile *f) { return f->fp; }

int sd_outfile_commit(sd_outfile *f, char *err, size_t errlen)
{
    int bad = ferror(f->fp) || fflush(f->fp) != 0 || fsync(fileno(f->fp)) != 0;
    int saved = errno;
    if (fclose(f->fp) != 0 && !bad) {
        bad = 1;
        saved = errno;
    }
    if (!bad && rename(f->tmp, f->final) != 0) {
        bad = 1;
        saved = errno;
    }
    if (bad) {
        snprintf(err, errlen, "%s: write failed: %s", f->final, strerror(saved ? saved : EIO));
        unlink(f->tmp);
    }
    outfile_release(f);
    return bad ? SD_ERR_IO : SD_OK;
}

void sd_outfile_abort(sd_outfile *f)
{
    if (!f) return;
    fclose(f->fp);
    unlink(f->tmp);
    outfile_release(f);
}

char *sd_config_text(const sd_config *c, int with_comments)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *m = open_memstream(&buf, &len);
    if (!m) return NULL;
    sd_config_write(c, m, with_comments);
    fclose(m);
    return buf;
}

void sd_write_provenance(FILE *out, const char *command, const char *config_text)
{
    fprintf(out, "# spurdyn %s %s\n# effective configuration:\n", SPURDYN_VERSION, command);
    const char *p = config_text ? config_text : "";
    while (*p) {
        const char *nl = strchr(p, '\n');
        size_t n = nl ? (size_t)(nl - p) : strlen(p);
        fprintf(out, "#   %.*s\n", (int)n, p);
        p += n + (nl ? 1 : 0);
    }
}

void sd_json_string(FILE *out, const char *s)
{
    fputc('"', out);
    for (; *s; ++s) {
        unsigned char ch = (unsigned char)*s;
        if (ch == '"' || ch == '\\') fprintf(out, "\\%c", ch);
        else if (ch == '\n') fputs("\\n", out);
        else if (ch == '\t') fputs("\\t", out);
        else if (ch < 0x20) fprintf(out, "\\u%04x", ch);
        else fputc(ch, out);
    }
    fputc('"', out);
}

void sd_json_number(FILE *out, double v, int digits)
{
    if (isfinite(v)) fprintf(out, "%.*g", digits, v);
    else fputs("null", out);
}

double sd_monotonic_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int sd_make_dir(const char *dir, char *err, size_t errlen)
{
    char path[4096];
    if (snprintf(path, sizeof path, "%s", dir) >= (int)sizeof path) {
        snprintf(err, errlen, "%s: path too long", dir);
        return SD_ERR_IO;
    }
    for (char *p = path + 1;; ++p) {
        int end = *p == '\0';
        if (*p == '/' || end) {
            char save = *p;
            *p = '\0';
            struct stat st;
            if (stat(path, &st) == 0) {
                if (!S_ISDIR(st.st_mode)) {
                    snprintf(err, errlen, "%s: exists and is not a directory", path);
                    return SD_ERR_IO;
                }
            } else if (mkdir(path, 0777) != 0 && errno != EEXIST) {
                snprintf(err, errlen, "%s: cannot create directory: %s", path, strerror(errno));
                return SD_ERR_IO;
            }
            *p = save;
        }
        if (end) break;
    }
    /* Create and remove a file: access(W_OK) says yes to root even where
     * nothing can be created (/proc, a read-only mount). */
    char probe[4096];
    if (snprintf(probe, sizeof probe, "%s/.spurdyn-probe.XXXXXX", dir) >= (int)sizeof probe) {
        snprintf(err, errlen, "%s: path too long", dir);
        return SD_ERR_IO;
    }
    int fd = mkstemp(probe);
    if (fd < 0) {
        snprintf(err, errlen, "%s: directory not writable: %s", dir, strerror(errno));
        return SD_ERR_IO;
    }
    close(fd);
    unlink(probe);
    return 0;
}
