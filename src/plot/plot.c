/* plot.c — the figure kinds of spurdyn/plot.h: their names, which a result
 * directory can draw, and the drawing of one kind to a file or a PNG in
 * memory. The top of the plot layer: it calls the figure files (figures.c,
 * maps.c, continuation_fig.c, continuation2_fig.c), none of which calls back. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_internal.h"

/* One figure kind: its name, the files a result directory needs for it,
 * its default size in points and its drawing. */
typedef struct {
    const char *name;
    const char *files[2]; /* both needed (NULL: none) */
    double w, h;
    int (*draw)(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen);
} kind_info;

static const kind_info kinds[SD_PLOT_KIND_COUNT] = {
    [SD_PLOT_PHASE] = {"phase", {"timeseries.csv", NULL}, 640, 440, pl_plot_phase},
    [SD_PLOT_POINCARE] = {"poincare", {"poincare.csv", NULL}, 640, 440, pl_plot_poincare},
    [SD_PLOT_FORCE] = {"force", {"timeseries.csv", NULL}, 640, 440, pl_plot_force},
    [SD_PLOT_BIFURCATION] = {"bifurcation", {"bifurcation.csv", "sweep.csv"}, 640, 520, pl_plot_bifurcation},
    [SD_PLOT_SPECTRUM] = {"spectrum", {"spectrum.csv", NULL}, 640, 560, pl_plot_spectrum},
    [SD_PLOT_STIFFNESS] = {"stiffness", {NULL, NULL}, 640, 560, pl_plot_stiffness},
    [SD_PLOT_MAP] = {"map", {"map.csv", NULL}, 760, 500, pl_plot_map},
    [SD_PLOT_MAP_TLE] = {"map_tle", {"map.csv", NULL}, 760, 500, pl_plot_map_tle},
    [SD_PLOT_BASINS] = {"basins", {"basins.csv", "attractors.csv"}, 760, 500, pl_plot_basins},
    [SD_PLOT_RESPONSE] = {"response", {"response.csv", NULL}, 640, 840, pl_plot_response},
    [SD_PLOT_LOADSHARING] = {"loadsharing", {NULL, NULL}, 640, 440, pl_plot_loadsharing},
    [SD_PLOT_CONTINUATION] = {"continuation", {"branch.csv", NULL}, 640, 440, pl_plot_continuation},
    [SD_PLOT_CONTINUATION2] = {"continuation2", {"curves.csv", NULL}, 640, 440, pl_plot_continuation2},
};
static const char *const format_names[3] = {"png", "svg", "pdf"};

const char *sd_plot_kind_name(int kind) { return kind >= 0 && kind < SD_PLOT_KIND_COUNT ? kinds[kind].name : NULL; }

int sd_plot_kind_parse(const char *name)
{
    for (int k = 0; k < SD_PLOT_KIND_COUNT; ++k)
        if (name && !strcmp(name, kinds[k].name)) return k;
    return -1;
}

const char *sd_plot_format_name(sd_plot_format f) { return (unsigned)f < 3 ? format_names[f] : "png"; }

int sd_plot_format_parse(const char *name)
{
    for (int k = 0; k < 3; ++k)
        if (name && !strcmp(name, format_names[k])) return k;
    return -1;
}

sd_plot_request sd_plot_request_default(void)
{
    return (sd_plot_request){.kind = SD_PLOT_PHASE, .dir = NULL, .dir2 = NULL,
                             .format = SD_PLOT_PNG, .periods = 0.0, .width = 0.0, .height = 0.0,
                             .title = NULL, .poincare = 0, .no_tle = 0, .no_legend = 0};
}

int sd_plot_available(const char *dir, int kind)
{
    if (kind < 0 || kind >= SD_PLOT_KIND_COUNT) return 0;
    /* a gear directory without stiffness.csv gets the error naming what to re-run */
    if (kind == SD_PLOT_STIFFNESS || kind == SD_PLOT_LOADSHARING)
        return pl_file_exists(dir, "stiffness.csv") || pl_file_exists(dir, "config.ini");
    const char *const *need = kinds[kind].files;
    return pl_file_exists(dir, need[0]) && (!need[1] || pl_file_exists(dir, need[1]))
           && (kind != SD_PLOT_MAP_TLE || pl_map_has_tle(dir));
}

int pl_draw_kind(pl_fig *f, const sd_plot_request *r, char *err, size_t errlen)
{
    if (r->kind < 0 || r->kind >= SD_PLOT_KIND_COUNT)
        return pl_fail(NULL, err, errlen, "unknown plot kind %d", r->kind);
    return kinds[r->kind].draw(f, r, err, errlen);
}

static int draw(const sd_plot_request *r, const char *path, unsigned char **png, size_t *len, char *err,
                size_t errlen)
{
    char dummy[8];
    if (!err || !errlen) err = dummy, errlen = sizeof dummy;
    err[0] = '\0';
    if (r->kind < 0 || r->kind >= SD_PLOT_KIND_COUNT)
        return pl_fail(NULL, err, errlen, "unknown plot kind %d", r->kind);
    if (!r->dir) return pl_fail(NULL, err, errlen, "%s: no result directory", kinds[r->kind].name);
    /* continuation2 over a map: two panels side by side */
    int wide = r->kind == SD_PLOT_CONTINUATION2 && r->dir2;
    double w = r->width > 0.0 ? r->width : wide ? 1400.0 : kinds[r->kind].w;
    double h = r->height > 0.0 ? r->height : wide ? 540.0 : kinds[r->kind].h;
    /* PNG is drawn in memory and written at the end; SVG and PDF surfaces
     * write their file as they go, which is removed again if an input
     * turns out to be missing or malformed. */
    int vector = path && r->format != SD_PLOT_PNG;
    pl_fig *target = pl_fig_new(vector ? r->format : SD_PLOT_PNG, w, h, vector ? path : NULL, err, errlen);
    if (!target) return SD_PLOT_ERR_OUTPUT;
    int rc = pl_draw_kind(target, r, err, errlen);
    if (rc) {
        pl_fig_free(target);
        if (vector) remove(path);
        return rc;
    }
    if (path && r->format == SD_PLOT_PNG) {
        /* the PNG surface was drawn in memory: write it now */
        unsigned char *b = NULL;
        size_t n = 0;
        rc = pl_fig_finish(target, &b, &n, err, errlen);
        if (rc) return rc;
        FILE *out = fopen(path, "wb");
        int ok = out && fwrite(b, 1, n, out) == n;
        if (out && fclose(out)) ok = 0;
        free(b);
        if (!ok) {
            snprintf(err, errlen, "%s: cannot write the figure", path);
            remove(path);
            return SD_PLOT_ERR_OUTPUT;
        }
        return 0;
    }
    return pl_fig_finish(target, png, len, err, errlen);
}

int sd_plot_file(const sd_plot_request *r, const char *path, char *err, size_t errlen)
{
    return draw(r, path, NULL, NULL, err, errlen);
}

int sd_plot_png(const sd_plot_request *r, unsigned char **png, size_t *len, char *err, size_t errlen)
{
    *png = NULL;
    *len = 0;
    return draw(r, NULL, png, len, err, errlen);
}

int sd_plot_all(const char *dir, sd_plot_format fmt, char *names, size_t namelen, char *err, size_t errlen)
{
    if (names && namelen) names[0] = '\0';
    if (err && errlen) err[0] = '\0';
    int first_rc = 0;
    for (int k = 0; k < SD_PLOT_KIND_COUNT; ++k) {
        /* the load sharing is a panel of stiffness.png already */
        if (k == SD_PLOT_LOADSHARING || !sd_plot_available(dir, k)) continue;
        sd_plot_request r = sd_plot_request_default();
        r.kind = k;
        r.dir = dir;
        r.format = fmt;
        char file[64], path[4096], e[1024];
        snprintf(file, sizeof file, "%s.%s", kinds[k].name, sd_plot_format_name(fmt));
        int rc = sd_plot_file(&r, pl_path(path, sizeof path, dir, file), e, sizeof e);
        if (rc) {
            if (!first_rc) {
                first_rc = rc;
                snprintf(err, errlen, "%s", e);
            }
            continue;
        }
        if (names && namelen) {
            size_t l = strlen(names);
            snprintf(names + l, namelen - l, "%s%s", l ? ", " : "", file);
        }
    }
    return first_rc;
}
