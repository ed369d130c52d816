/* h5out.c — DIR/sweep.h5, timeseries.h5, map.h5 and basins.h5 (spurdyn/h5out.h): column
 * datasets with units, string attributes with the version and the full
 * configuration, written through a temporary file renamed into place. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <hdf5.h>

#include "spurdyn/basins.h"
#include "spurdyn/branch_output.h"
#include "spurdyn/classify.h"
#include "spurdyn/curve_output.h"
#include "spurdyn/family_output.h"
#include "spurdyn/gear.h"
#include "spurdyn/h5out.h"
#include "spurdyn/map.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/version.h"

#define CHUNK_ROWS 16384
/* a family's sweep rows: 11 fixed columns, its extras and its end state */
#define TABLE_MAX_COLS (13 + SD_FAMILY_MAX_EXTRA + SD_FAMILY_MAX_DIM)

/* ----- files, attributes ------------------------------------------------------- */

typedef struct {
    char path[4096], tmp[4200];
    hid_t file;
    H5E_auto2_t old_func;
    void *old_data;
    int failed;
} h5file;

static int h5_open(h5file *h, const char *dir, const char *name, char *err, size_t errlen)
{
    memset(h, 0, sizeof *h);
    size_t l = strlen(dir);
    snprintf(h->path, sizeof h->path, "%s%s%s", dir, l && dir[l - 1] == '/' ? "" : "/", name);
    snprintf(h->tmp, sizeof h->tmp, "%s%s.%s.tmp%ld", dir, l && dir[l - 1] == '/' ? "" : "/", name, (long)getpid());
    H5Eget_auto2(H5E_DEFAULT, &h->old_func, &h->old_data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    h->file = H5Fcreate(h->tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (h->file < 0) {
        snprintf(err, errlen, "%s: cannot create the HDF5 file", h->path);
        H5Eset_auto2(H5E_DEFAULT, h->old_func, h->old_data);
        return 1;
    }
    return 0;
}

/* Closes, syncs and renames into place (or removes the temporary file when
 * anything failed). */
static int h5_close(h5file *h, int ok, char *err, size_t errlen)
{
    int rc = 0;
    if (h->file >= 0 && H5Fclose(h->file) < 0) ok = 0;
    h->file = -1;
    if (ok && !h->failed) {
        int fd = open(h->tmp, O_RDONLY);
        if (fd < 0 || fsync(fd) != 0) ok = 0;
        if (fd >= 0) close(fd);
        if (ok && rename(h->tmp, h->path) != 0) ok = 0;
    } else {
        ok = 0;
    }
    if (!ok) {
        if (err && errlen && !err[0]) snprintf(err, errlen, "%s: cannot write the HDF5 file: %s", h->path, strerror(errno ? errno : EIO));
        remove(h->tmp);
        rc = 1;
    }
    H5Eset_auto2(H5E_DEFAULT, h->old_func, h->old_data);
    return rc;
}

static void attr_string(h5file *h, hid_t obj, const char *name, const char *value)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    const char *v = value ? value : "";
    if (a < 0 || H5Awrite(a, t, &v) < 0) h->failed = 1;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
}

static void attr_double(h5file *h, hid_t obj, const char *name, double value, const char *unit)
{
    if (h->failed) return;
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = sp < 0 ? -1 : H5Acreate2(obj, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0 || H5Awrite(a, H5T_NATIVE_DOUBLE, &value) < 0) h->failed = 1;
    if (a >= 0) H5Aclose(a);
    if (sp >= 0) H5Sclose(sp);
    char un[96];
    snprintf(un, sizeof un, "%s_unit", name);
    attr_string(h, obj, un, unit);
}

/* The physical scales of the run's base configuration as root attributes,
 * so every dimensionless dataset converts (x D_c, F k_mean D_c, tau /
 * omega_n). Rows of a sweep over a key that changes a scale carry their
 * own physical columns. */
static void scales_attrs(h5file *h, const char *config, const sd_pair *have)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *c = sd_config_alloc(schema, n);
    char err[512];
    sd_pair *own = !have && c && !sd_config_load_text(c, "config", config, err, sizeof err)
                       ? sd_pair_from_config(c, err, sizeof err)
                       : NULL;
    const sd_pair *p = have ? have : own;
    if (p) {
        const sd_scales *sc = sd_pair_get_scales(p);
        const sd_operating_point *op = sd_pair_get_operating(p);
        attr_double(h, h->file, "scale_length", sc->length, "m");
        attr_double(h, h->file, "scale_force", sc->force, "N");
        attr_double(h, h->file, "scale_time", 1.0 / sc->omega_n, "s");
        attr_double(h, h->file, "omega_n", sc->omega_n, "rad/s");
        attr_double(h, h->file, "k_mean", sc->k_mean, "N/m");
        attr_double(h, h->file, "m_e", sc->m_e, "kg");
        attr_double(h, h->file, "speed", op->speed_rpm, "rpm");
        attr_double(h, h->file, "mesh_frequency", sd_scales_mesh_frequency_hz(sc, op->omega), "Hz");
    }
    sd_pair_free(own);
    sd_config_free(c);
}

/* The attributes every spurdyn file carries (spurdyn/h5out.h). */
static void base_attrs(h5file *h, const char *command, const char *config, int complete, const char *status)
{
    attr_string(h, h->file, "spurdyn_version", SPURDYN_VERSION);
    attr_string(h, h->file, "command", command);
    attr_string(h, h->file, "config", config);
    attr_string(h, h->file, "complete", complete ? "true" : "false");
    attr_string(h, h->file, "status", status);
}

static void root_attrs(h5file *h, const char *command, const char *config, int complete, const char *status)
{
    scales_attrs(h, config, NULL);
    base_attrs(h, command, config, complete, status);
}

/* The unit of the periods of the run a configuration text describes
 * (sd_config_period_unit): mesh periods, or revolutions of the faulty gear
 * with fault.gear. A text that does not load keeps the default's unit. */
static const char *period_units(const char *config_text, char *buf, size_t n)
{
    snprintf(buf, n, "mesh periods");
    if (!config_text) return buf;
    size_t ns;
    const sd_config_key *schema = sd_schema(&ns);
    sd_config *c = sd_config_alloc(schema, ns);
    char e[256];
    if (c && sd_config_load_text(c, "config", config_text, e, sizeof e) == 0) sd_config_period_unit(c, buf, n);
    sd_config_free(c);
    return buf;
}

/* ----- column tables ----------------------------------------------------------------- */

enum { COL_F64 = 0, COL_I64, COL_I8, COL_U64 };

typedef struct {
    const char *name, *units, *description;
    int kind;
    hid_t enum_type;   /* >= 0: COL_I8 stored with this enum type */
} colspec;

typedef struct {
    hid_t group;
    size_t ncols;
    const colspec *spec;
    hid_t ds[TABLE_MAX_COLS];
    void *buf[TABLE_MAX_COLS];
    size_t nbuf, written;
    int extendable;
} table;

static size_t kind_size(int kind) { return kind == COL_I8 ? 1 : 8; }

static hid_t mem_type(const colspec *c)
{
    if (c->enum_type >= 0) return c->enum_type;
    switch (c->kind) {
    case COL_I64: return H5T_NATIVE_LLONG;
    case COL_U64: return H5T_NATIVE_ULLONG;
    case COL_I8: return H5T_NATIVE_SCHAR;
    default: return H5T_NATIVE_DOUBLE;
    }
}

static hid_t file_type(const colspec *c)
{
    if (c->enum_type >= 0) return c->enum_type;
    switch (c->kind) {
    case COL_I64: return H5T_STD_I64LE;
    case COL_U64: return H5T_STD_U64LE;
    case COL_I8: return H5T_STD_I8LE;
    default: return H5T_IEEE_F64LE;
    }
}

/* A group of column datasets; fixed size n (extendable 0) or extendable
 * and chunked (rows appended with table_row). */
static int table_open(h5file *h, table *t, const char *group, const colspec *spec, size_t ncols, size_t n,
                      int extendable)
{
    memset(t, 0, sizeof *t);
    t->spec = spec;
    t->ncols = ncols;
    t->extendable = extendable;
    if (ncols > TABLE_MAX_COLS) return t->ncols = 0, h->failed = 1, 1;
    /* no modification times in the file: the same results give the same bytes */
    hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    H5Pset_obj_track_times(gcpl, 0);
    t->group = H5Gcreate2(h->file, group, H5P_DEFAULT, gcpl, H5P_DEFAULT);
    H5Pclose(gcpl);
    if (t->group < 0) return h->failed = 1, 1;
    /* one pair of property lists for all the columns (creating them costs
     * about as much as the dataset) */
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_obj_track_times(dcpl, 0);
    if (extendable) {
        hsize_t chunk[1] = {CHUNK_ROWS};
        H5Pset_chunk(dcpl, 1, chunk);
        H5Pset_shuffle(dcpl);
        H5Pset_deflate(dcpl, 4);
    }
    /* Rows are written once, in order, a whole chunk at a time: a chunk
     * cache of one chunk keeps the memory of a long time series at that
     * of a short one (the default 1 MB per dataset would fill up). */
    hid_t dapl = H5Pcreate(H5P_DATASET_ACCESS);
    if (extendable) H5Pset_chunk_cache(dapl, H5D_CHUNK_CACHE_NSLOTS_DEFAULT, CHUNK_ROWS * 8, 1.0);
    for (size_t j = 0; j < ncols; ++j) {
        hsize_t dims[1] = {extendable ? 0 : n}, maxd[1] = {extendable ? H5S_UNLIMITED : n};
        hid_t sp = H5Screate_simple(1, dims, maxd);
        t->ds[j] = H5Dcreate2(t->group, spec[j].name, file_type(&spec[j]), sp, H5P_DEFAULT, dcpl, dapl);
        H5Sclose(sp);
        int bad = t->ds[j] < 0;
        if (!bad) {
            attr_string(h, t->ds[j], "units", spec[j].units);
            attr_string(h, t->ds[j], "unit", spec[j].units && *spec[j].units ? spec[j].units : "dimensionless");
            attr_string(h, t->ds[j], "description", spec[j].description);
            bad = extendable && !(t->buf[j] = malloc(CHUNK_ROWS * kind_size(spec[j].kind)));
        }
        if (bad) {
            H5Pclose(dapl);
            H5Pclose(dcpl);
            return h->failed = 1, 1;
        }
    }
    H5Pclose(dapl);
    H5Pclose(dcpl);
    return 0;
}

/* Writes data[0 .. n) of column j at rows [at, at + n). */
static void write_col(h5file *h, table *t, size_t j, const void *data, size_t at, size_t n)
{
    if (!n) return;
    hid_t fs = H5Dget_space(t->ds[j]);
    hsize_t start[1] = {at}, count[1] = {n};
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
    hid_t ms = H5Screate_simple(1, count, NULL);
    if (H5Dwrite(t->ds[j], mem_type(&t->spec[j]), ms, fs, H5P_DEFAULT, data) < 0) h->failed = 1;
    H5Sclose(ms);
    H5Sclose(fs);
}

static void table_flush(h5file *h, table *t)
{
    if (!t->nbuf || h->failed) return;
    for (size_t j = 0; j < t->ncols; ++j) {
        hsize_t size[1] = {t->written + t->nbuf};
        if (H5Dset_extent(t->ds[j], size) < 0) {
            h->failed = 1;
            return;
        }
        write_col(h, t, j, t->buf[j], t->written, t->nbuf);
    }
    t->written += t->nbuf;
    t->nbuf = 0;
}

/* One row: v[j] for COL_F64 columns, iv[j] for integer columns. */
static void table_row(h5file *h, table *t, const double *v, const long long *iv)
{
    for (size_t j = 0; j < t->ncols; ++j) {
        switch (t->spec[j].kind) {
        case COL_F64: ((double *)t->buf[j])[t->nbuf] = v[j]; break;
        case COL_I8: ((signed char *)t->buf[j])[t->nbuf] = (signed char)iv[j]; break;
        case COL_U64: ((unsigned long long *)t->buf[j])[t->nbuf] = (unsigned long long)iv[j]; break;
        default: ((long long *)t->buf[j])[t->nbuf] = iv[j]; break;
        }
    }
    if (++t->nbuf == CHUNK_ROWS) table_flush(h, t);
}

static void table_close(h5file *h, table *t)
{
    if (t->extendable) table_flush(h, t);
    for (size_t j = 0; j < t->ncols; ++j) {
        if (t->ds[j] > 0) H5Dclose(t->ds[j]);
        free(t->buf[j]);
    }
    if (t->group > 0) H5Gclose(t->group);
    memset(t, 0, sizeof *t);
}

static hid_t enum_type(const char *(*name)(int), int first, int count)
{
    hid_t t = H5Tenum_create(H5T_NATIVE_SCHAR);
    for (int k = first; k < first + count; ++k) {
        signed char v = (signed char)k;
        H5Tenum_insert(t, name(k), &v);
    }
    return t;
}

static const char *direction_label(int d) { return d == SD_SWEEP_DOWN ? "down" : "up"; }
static const char *motion_label(int m) { return sd_motion_name((sd_motion)m); }
#define MOTION_DOC                                                                                                \
    "motion class (spurdyn/classify.h; enum: unresolved = 0, periodic = 1, quasi-periodic = 2, chaotic = 3)"

/* The physical scales of every row (spurdyn/pair.h sd_pair_row_scales):
 * rows of a sweep (sw, key k1) or of a map (mp, keys k1, k2). malloc'd;
 * NULL when memory runs out. */
static double (*row_scales(const char *config_text, const char *k1, const char *k2, size_t n, const sd_sweep_row *sw,
                           const sd_map_point *mp, const sd_pair *pair))[4]
{
    double (*out)[4] = malloc((n ? n : 1) * sizeof *out);
    size_t ns;
    const sd_config_key *schema = sd_schema(&ns);
    sd_config *c = sd_config_alloc(schema, ns);
    char err[512];
    int bad = !c || sd_config_load_text(c, "config", config_text ? config_text : "", err, sizeof err);
    const char *keys[2] = {k1, k2};
    sd_row_scales rs;
    if (!bad) sd_row_scales_init(&rs, c, keys, mp ? 2 : 1);
    rs.pair = pair;
    for (size_t i = 0; out && i < n; ++i) {
        double v[2] = {sw ? sw[i].value : mp[i].x_value, mp ? mp[i].y_value : 0.0};
        if (bad) for (int k = 0; k < 4; ++k) out[i][k] = NAN;
        else sd_row_scales_at(&rs, v, out[i]);
    }
    sd_config_free(c);
    return out;
}

/* ----- sweep.h5 ------------------------------------------------------------------------- */

int sd_h5_write_sweep(const char *dir, const sd_sweep_result *r, const char *param, const char *param_unit,
                      const char *args, const char *config_text, char *err, size_t errlen)
{
    h5file h;
    err[0] = '\0';
    if (h5_open(&h, dir, "sweep.h5", err, errlen)) return 1;
    if (!param_unit) param_unit = sd_schema_unit(param);
    const char *vu = param_unit && *param_unit ? param_unit : "dimensionless";
    char pu[128];
    period_units(config_text, pu, sizeof pu);
    scales_attrs(&h, config_text, r->pair);
    base_attrs(&h, "sweep", config_text, r->status == 0, r->status == 0 ? "ok" : r->fault);
    attr_string(&h, h.file, "param", param);
    attr_string(&h, h.file, "param_unit", vu);
    attr_string(&h, h.file, "sweep_args", args);
    attr_string(&h, h.file, "fault", r->fault);
    hid_t dir_t = H5Tenum_create(H5T_NATIVE_SCHAR);
    for (int d = SD_SWEEP_UP; d <= SD_SWEEP_DOWN; ++d) {
        signed char v = (signed char)d;
        H5Tenum_insert(dir_t, direction_label(d), &v);
    }
    hid_t mot_t = enum_type(motion_label, SD_MOTION_UNRESOLVED, 4);
    const colspec rows[] = {
        {"value", vu, "value of the swept key", COL_F64, -1},
        {"direction", "", "sweep direction (enum: up = 1, down = 2)", COL_I8, dir_t},
        {"impact", "", "impact.enabled of the run (1: meshing impact on)", COL_I8, -1},
        {"period", pu, "detected period; 0: none up to output.max_period", COL_I64, -1},
        {"tle", "1/tau", "top Lyapunov exponent per unit dimensionless time; NaN when not requested", COL_F64, -1},
        {"x_min", "dimensionless (units of D_c)", "minimum of x over the recorded window", COL_F64, -1},
        {"x_max", "dimensionless (units of D_c)", "maximum of x over the recorded window", COL_F64, -1},
        {"x_rms", "dimensionless (units of D_c)", "RMS of x over the recorded window", COL_F64, -1},
        {"F_max", "dimensionless", "largest dynamic mesh force (boundary-impact peaks included)", COL_F64, -1},
        {"disengaged_fraction", "1", "time fraction in the disengaged state", COL_F64, -1},
        {"back_contact", "", "1: x reached -D (back-side contact)", COL_I8, -1},
        {"x_end", "dimensionless (units of D_c)", "final x (the next value's start)", COL_F64, -1},
        {"v_end", "dimensionless", "final v = dx/dtau", COL_F64, -1},
        {"poincare_first", "", "index of the row's first point in /bifurcation", COL_U64, -1},
        {"poincare_count", "", "number of the row's points in /bifurcation", COL_U64, -1},
        {"tle_error", "1/tau", "standard error of the TLE (8 block means); NaN when not requested", COL_F64, -1},
        {"motion", "", MOTION_DOC, COL_I8, mot_t},
        {"speed_rpm", "rpm", "pinion speed at the row's model.omega", COL_F64, -1},
        {"mesh_frequency_hz", "Hz", "mesh frequency at the row's model.omega", COL_F64, -1},
        {"x_min_um", "um", "x_min times the row's D_c", COL_F64, -1},
        {"x_max_um", "um", "x_max times the row's D_c", COL_F64, -1},
        {"x_rms_um", "um", "x_rms times the row's D_c", COL_F64, -1},
        {"F_max_N", "N", "F_max times the row's k_mean D_c", COL_F64, -1},
        {"length_um", "um", "the row's D_c", COL_F64, -1},
    };
    const size_t nr = sizeof rows / sizeof rows[0];
    double (*ph)[4] = row_scales(config_text, param, NULL, r->nrows, r->rows, NULL, r->pair);
    if (!ph && r->nrows) h.failed = 1;
    table t;
    if (!table_open(&h, &t, "/rows", rows, nr, r->nrows, 0) && r->nrows) {
        double *d = malloc(r->nrows * sizeof *d);
        long long *q = malloc(r->nrows * sizeof *q);
        signed char *c = malloc(r->nrows);
        unsigned long long *u = malloc(r->nrows * sizeof *u);
        if (!d || !q || !c || !u) {
            h.failed = 1;
        } else {
            for (size_t j = 0; j < nr && !h.failed; ++j) {
                for (size_t i = 0; i < r->nrows; ++i) {
                    const sd_sweep_row *w = &r->rows[i];
                    const double *s = ph[i];
                    const double dv[] = {w->value, 0, 0, 0, w->tle, w->x_min, w->x_max, w->x_rms, w->F_max,
                                         w->disengaged_fraction, 0, w->x_end, w->v_end, 0, 0, w->tle_error, 0,
                                         s[2], s[3], w->x_min * s[1] * 1e6, w->x_max * s[1] * 1e6,
                                         w->x_rms * s[1] * 1e6, w->F_max * s[0], s[1] * 1e6};
                    const long long iv[] = {0, w->direction, w->impact, w->period, 0, 0, 0, 0, 0, 0,
                                            w->back_contact, 0, 0, (long long)w->poincare_first,
                                            (long long)w->poincare_count, 0, w->motion, 0, 0, 0, 0, 0, 0, 0};
                    d[i] = dv[j];
                    q[i] = iv[j];
                    c[i] = (signed char)iv[j];
                    u[i] = (unsigned long long)iv[j];
                }
                const void *src = rows[j].kind == COL_F64 ? (const void *)d
                                : rows[j].kind == COL_I8  ? (const void *)c
                                : rows[j].kind == COL_U64 ? (const void *)u : (const void *)q;
                write_col(&h, &t, j, src, 0, r->nrows);
            }
        }
        free(d);
        free(q);
        free(c);
        free(u);
    }
    table_close(&h, &t);
    free(ph);
    const colspec pts[] = {
        {"value", vu, "value of the swept key", COL_F64, -1},
        {"direction", "", "sweep direction (enum: up = 1, down = 2)", COL_I8, dir_t},
        {"impact", "", "impact.enabled of the run (1: meshing impact on)", COL_I8, -1},
        {"row", "", "index of the point's row in /rows", COL_U64, -1},
        {"x", "dimensionless (units of D_c)", "x at the Poincare section Gamma_n", COL_F64, -1},
        {"v", "dimensionless", "v = dx/dtau at the Poincare section", COL_F64, -1},
    };
    if (!h.failed && !table_open(&h, &t, "/bifurcation", pts, 6, r->npoincare, 0) && r->npoincare) {
        size_t n = r->npoincare;
        double *dv = malloc(n * sizeof *dv), *xv = malloc(n * sizeof *xv), *vv = malloc(n * sizeof *vv);
        signed char *dd = malloc(n), *ii = malloc(n);
        unsigned long long *rr = malloc(n * sizeof *rr);
        if (!dv || !xv || !vv || !dd || !ii || !rr) {
            h.failed = 1;
        } else {
            size_t k = 0;
            for (size_t i = 0; i < r->nrows; ++i) {
                const sd_sweep_row *w = &r->rows[i];
                for (size_t j = 0; j < w->poincare_count && k < n; ++j, ++k) {
                    dv[k] = w->value;
                    dd[k] = (signed char)w->direction;
                    ii[k] = (signed char)w->impact;
                    rr[k] = i;
                    xv[k] = r->poincare[2 * (w->poincare_first + j)];
                    vv[k] = r->poincare[2 * (w->poincare_first + j) + 1];
                }
            }
            for (; k < n; ++k) dv[k] = xv[k] = vv[k] = NAN, dd[k] = ii[k] = 0, rr[k] = 0;
            const void *src[6] = {dv, dd, ii, rr, xv, vv};
            for (size_t j = 0; j < 6; ++j) write_col(&h, &t, j, src[j], 0, n);
        }
        free(dv);
        free(xv);
        free(vv);
        free(dd);
        free(ii);
        free(rr);
    }
    table_close(&h, &t);
    H5Tclose(dir_t);
    H5Tclose(mot_t);
    return h5_close(&h, !h.failed, err, errlen);
}

/* ----- timeseries.h5 ------------------------------------------------------------------------- */

/* Reads one line (any length) into *buf; -1 at EOF. */
static long get_line(FILE *f, char **buf, size_t *cap)
{
    size_t n = 0;
    int c;
    while ((c = fgetc(f)) != EOF && c != '\n') {
        if (n + 2 > *cap) {
            size_t nc = *cap ? 2 * *cap : 512;
            char *nb = realloc(*buf, nc);
            if (!nb) return -1;
            *buf = nb;
            *cap = nc;
        }
        (*buf)[n++] = (char)c;
    }
    if (c == EOF && n == 0) return -1;
    if (!*buf && !(*buf = malloc(*cap = 512))) return -1;
    if (n && (*buf)[n - 1] == '\r') --n;
    (*buf)[n] = '\0';
    return (long)n;
}

typedef struct {
    const char *file, *header;
    const colspec *spec;
    size_t ncols;
    int label_col;            /* column holding a name (state/kind), -1: none */
    const char *(*label)(int);
    int nlabels;
} csv_layout;

/* Streams DIR/FILE into the group; returns 0, 2 (malformed or missing) or 1. */
static int convert(h5file *h, const char *dir, const char *group, const csv_layout *L, int required, char *status,
                   size_t statuslen, char *err, size_t errlen)
{
    char path[4200];
    size_t l = strlen(dir);
    snprintf(path, sizeof path, "%s%s%s", dir, l && dir[l - 1] == '/' ? "" : "/", L->file);
    FILE *f = fopen(path, "r");
    if (!f) {
        if (!required) return 0;
        snprintf(err, errlen, "%s: cannot read: %s", path, strerror(errno));
        return 2;
    }
    table t;
    if (table_open(h, &t, group, L->spec, L->ncols, 0, 1)) {
        fclose(f);
        return 1;
    }
    char *line = NULL;
    size_t cap = 0;
    long lineno = 0;
    int rc = 0, seen_header = 0;
    double v[16];
    long long iv[16];
    while (get_line(f, &line, &cap) >= 0) {
        ++lineno;
        if (line[0] == '#') {
            if (!strncmp(line, "# INCOMPLETE: ", 14) && status && !status[0]) snprintf(status, statuslen, "%s", line + 14);
            continue;
        }
        if (!line[0]) continue;
        if (!seen_header) {
            if (strcmp(line, L->header)) {
                snprintf(err, errlen, "%s:%ld: header is not '%s'", path, lineno, L->header);
                rc = 2;
                break;
            }
            seen_header = 1;
            continue;
        }
        char *p = line;
        size_t j = 0;
        for (; j < L->ncols; ++j) {
            char *q = strchr(p, ',');
            if (q) *q = '\0';
            else if (j + 1 < L->ncols) break;
            if ((int)j == L->label_col) {
                int code = -1;
                for (int k = 0; k < L->nlabels; ++k)
                    if (!strcmp(L->label(k), p)) code = k;
                if (code < 0) break;
                iv[j] = code;
            } else {
                char *end;
                double x = strtod(p, &end);
                if (end == p || *end) break;
                v[j] = x;
                iv[j] = (long long)x;
            }
            if (!q) {
                ++j;
                break;
            }
            p = q + 1;
        }
        if (j != L->ncols) {
            snprintf(err, errlen, "%s:%ld: malformed row (expected %s)", path, lineno, L->header);
            rc = 2;
            break;
        }
        table_row(h, &t, v, iv);
        if (h->failed) break;
    }
    if (!rc && !seen_header) {
        snprintf(err, errlen, "%s: no header row", path);
        rc = 2;
    }
    free(line);
    fclose(f);
    table_close(h, &t);
    if (!rc && h->failed) rc = 1;
    return rc;
}

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t n = 0, cap = 8192;
    char *b = malloc(cap);
    size_t k;
    while (b && (k = fread(b + n, 1, cap - n - 1, f)) > 0) {
        n += k;
        if (cap - n < 2) {
            char *nb = realloc(b, cap *= 2);
            if (!nb) {
                free(b);
                b = NULL;
            }
            b = nb;
        }
    }
    fclose(f);
    if (b) b[n] = '\0';
    return b;
}

int sd_h5_write_timeseries(const char *dir, const char *config_text, char *err, size_t errlen)
{
    err[0] = '\0';
    char *own = NULL;
    if (!config_text) {
        char p[4200];
        size_t l = strlen(dir);
        snprintf(p, sizeof p, "%s%sconfig.ini", dir, l && dir[l - 1] == '/' ? "" : "/");
        config_text = own = read_all(p);
    }
    h5file h;
    if (h5_open(&h, dir, "timeseries.h5", err, errlen)) {
        free(own);
        return 1;
    }
    char pu[128];
    period_units(config_text, pu, sizeof pu);
    hid_t st_t = enum_type(sd_mesh_state_name, 0, SD_STATE_COUNT);
    hid_t ev_t = enum_type(sd_gear_event_name, 0, SD_EV_KIND_COUNT);
    const colspec ts[] = {
        {"tau", "dimensionless (tau = omega_n t)", "time", COL_F64, -1},
        {"x", "dimensionless (units of D_c)", "relative displacement along the line of action", COL_F64, -1},
        {"v", "dimensionless", "relative velocity dx/dtau", COL_F64, -1},
        {"F", "dimensionless", "dynamic mesh force F(x, tau) (Eq 40)", COL_F64, -1},
        {"state", "", "meshing state (enum of the five states)", COL_I8, st_t},
        {"impact", "", "1 inside a switching-impact interval", COL_I8, -1},
        {"t_s", "s", "time t = tau / omega_n", COL_F64, -1},
        {"dte_um", "um", "dynamic transmission error x D_c (relative displacement along the line of action)", COL_F64, -1},
        {"F_N", "N", "dynamic mesh force F k_mean D_c", COL_F64, -1},
    };
    const colspec pc[] = {
        {"n", pu, "section index n (tau = tau_0 + n T, T the model's period)", COL_I64, -1},
        {"tau", "dimensionless (tau = omega_n t)", "time of the section", COL_F64, -1},
        {"x", "dimensionless (units of D_c)", "x at the Poincare section Gamma_n", COL_F64, -1},
        {"v", "dimensionless", "v = dx/dtau at the Poincare section", COL_F64, -1},
    };
    const colspec ev[] = {
        {"tau", "dimensionless (tau = omega_n t)", "time of the event", COL_F64, -1},
        {"kind", "", "event kind (enum of the event names)", COL_I8, ev_t},
        {"x_before", "dimensionless (units of D_c)", "x before the event", COL_F64, -1},
        {"v_before", "dimensionless", "v before the event", COL_F64, -1},
        {"x_after", "dimensionless (units of D_c)", "x after the event", COL_F64, -1},
        {"v_after", "dimensionless", "v after the event", COL_F64, -1},
        {"F_impact", "dimensionless (units of k_mean D_c)", "boundary-impact peak force, signed as F (0: not an impact)",
         COL_F64, -1},
    };
    const csv_layout lts = {"timeseries.csv", "tau,x,v,F,state,impact,t_s,dte_um,F_N", ts, 9, 4, sd_mesh_state_name,
                            SD_STATE_COUNT};
    const csv_layout lpc = {"poincare.csv", "n,tau,x,v", pc, 4, -1, NULL, 0};
    const csv_layout lev = {"events.csv", "tau,kind,x_before,v_before,x_after,v_after,F_impact", ev, 7, 1, sd_gear_event_name,
                            SD_EV_KIND_COUNT};
    char status[512] = "";
    int rc = convert(&h, dir, "/timeseries", &lts, 1, status, sizeof status, err, errlen);
    if (!rc) rc = convert(&h, dir, "/poincare", &lpc, 0, status, sizeof status, err, errlen);
    if (!rc) rc = convert(&h, dir, "/events", &lev, 0, status, sizeof status, err, errlen);
    if (!rc) {
        root_attrs(&h, "simulate", config_text, !status[0], status[0] ? status : "ok");
        attr_string(&h, h.file, "source", "converted from the CSV files of the same directory");
    }
    H5Tclose(st_t);
    H5Tclose(ev_t);
    free(own);
    int crc = h5_close(&h, rc == 0 && !h.failed, err, errlen);
    return rc ? rc : crc;
}

/* ----- map.h5 and basins.h5 ------------------------------------------------------------------ */

static void attr_long(h5file *h, hid_t obj, const char *name, long long value)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, H5T_STD_I64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0 || H5Awrite(a, H5T_NATIVE_LLONG, &value) < 0) h->failed = 1;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
}


/* A fixed-size group of n rows whose columns are given as arrays (double
 * for COL_F64, long long for COL_I64, signed char for COL_I8, unsigned long
 * long for COL_U64). */
static void fixed_table(h5file *h, const char *group, const colspec *spec, size_t ncols, size_t n,
                        const void *const *cols)
{
    table t;
    if (h->failed) return;
    if (!table_open(h, &t, group, spec, ncols, n, 0))
        for (size_t j = 0; j < ncols && !h->failed; ++j) write_col(h, &t, j, cols[j], 0, n);
    table_close(h, &t);
}

int sd_h5_write_map(const char *dir, const sd_map_result *r, const char *x_key, const char *y_key, const char *args,
                    const char *config_text, int tle, char *err, size_t errlen)
{
    h5file h;
    err[0] = '\0';
    if (h5_open(&h, dir, "map.h5", err, errlen)) return 1;
    const char *xu = sd_schema_unit(x_key), *yu = sd_schema_unit(y_key);
    char pu[128];
    period_units(config_text, pu, sizeof pu);
    root_attrs(&h, "map", config_text, r->status == 0, r->status == 0 ? "ok" : r->fault);
    attr_string(&h, h.file, "x_key", x_key);
    attr_string(&h, h.file, "y_key", y_key);
    attr_string(&h, h.file, "x_unit", xu);
    attr_string(&h, h.file, "y_unit", yu);
    attr_string(&h, h.file, "map_args", args);
    attr_string(&h, h.file, "fault", r->fault);
    attr_long(&h, h.file, "nx", (long long)r->nx);
    attr_long(&h, h.file, "ny", (long long)r->ny);
    attr_long(&h, h.file, "total", (long long)r->total);
    hid_t mot_t = enum_type(motion_label, SD_MOTION_UNRESOLVED, 4);
    const colspec spec[] = {
        {"x_value", xu, "value of the x key (fast index)", COL_F64, -1},
        {"y_value", yu, "value of the y key (slow index)", COL_F64, -1},
        {"period", pu, "detected period; 0: none up to output.max_period", COL_I64, -1},
        {"tle", "1/tau", "top Lyapunov exponent per unit dimensionless time; NaN without --tle", COL_F64, -1},
        {"x_min", "dimensionless (units of D_c)", "minimum of x over the recorded window", COL_F64, -1},
        {"x_max", "dimensionless (units of D_c)", "maximum of x over the recorded window", COL_F64, -1},
        {"disengaged_fraction", "1", "time fraction in the disengaged state", COL_F64, -1},
        {"back_contact", "", "1: x reached -D (back-side contact)", COL_I8, -1},
        {"impact", "", "impact.enabled of the run (1: meshing impact on)", COL_I8, -1},
        {"tle_error", "1/tau", "standard error of the TLE (8 block means); NaN without --tle", COL_F64, -1},
        {"motion", "", MOTION_DOC, COL_I8, mot_t},
        {"speed_rpm", "rpm", "pinion speed at the point's model.omega", COL_F64, -1},
        {"mesh_frequency_hz", "Hz", "mesh frequency at the point's model.omega", COL_F64, -1},
        {"x_min_um", "um", "x_min times the point's D_c", COL_F64, -1},
        {"x_max_um", "um", "x_max times the point's D_c", COL_F64, -1},
    };
    size_t n = r->npoints;
    double *d = malloc(11 * (n ? n : 1) * sizeof *d);
    double (*ph)[4] = row_scales(config_text, x_key, y_key, n, NULL, r->points, NULL);
    long long *per = malloc((n ? n : 1) * sizeof *per);
    signed char *bc = malloc(3 * (n ? n : 1));
    if (!d || !per || !bc || !ph) {
        h.failed = 1;
    } else {
        for (size_t i = 0; i < n; ++i) {
            const sd_map_point *p = &r->points[i];
            d[7 * n + i] = ph[i][2];
            d[8 * n + i] = ph[i][3];
            d[9 * n + i] = p->x_min * ph[i][1] * 1e6;
            d[10 * n + i] = p->x_max * ph[i][1] * 1e6;
            d[i] = p->x_value;
            d[n + i] = p->y_value;
            d[2 * n + i] = tle ? p->tle : NAN;
            d[3 * n + i] = p->x_min;
            d[4 * n + i] = p->x_max;
            d[5 * n + i] = p->disengaged_fraction;
            per[i] = p->period;
            bc[i] = (signed char)p->back_contact;
            bc[n + i] = (signed char)p->impact;
            d[6 * n + i] = tle ? p->tle_error : NAN;
            bc[2 * n + i] = (signed char)p->motion;
        }
        const void *cols[] = {d, d + n, per, d + 2 * n, d + 3 * n, d + 4 * n, d + 5 * n, bc, bc + n, d + 6 * n,
                              bc + 2 * n, d + 7 * n, d + 8 * n, d + 9 * n, d + 10 * n};
        fixed_table(&h, "/rows", spec, sizeof spec / sizeof spec[0], n, cols);
    }
    free(d);
    free(ph);
    free(per);
    free(bc);
    H5Tclose(mot_t);
    return h5_close(&h, !h.failed, err, errlen);
}

int sd_h5_write_basins(const char *dir, const sd_basins_result *r, const char *args, const char *config_text,
                       char *err, size_t errlen)
{
    h5file h;
    err[0] = '\0';
    if (h5_open(&h, dir, "basins.h5", err, errlen)) return 1;
    char pu[128];
    period_units(config_text, pu, sizeof pu);
    root_attrs(&h, "basins", config_text, r->status == 0, r->status == 0 ? "ok" : r->fault);
    attr_string(&h, h.file, "basins_args", args);
    attr_string(&h, h.file, "fault", r->fault);
    attr_long(&h, h.file, "nx", (long long)r->nx);
    attr_long(&h, h.file, "nv", (long long)r->nv);
    attr_long(&h, h.file, "total", (long long)r->total);
    attr_long(&h, h.file, "attractors", (long long)r->nattractors);
    size_t n = r->ncells, na = r->nattractors, np = 0;
    for (size_t a = 0; a < na; ++a) np += r->attractors[a].point_count;
    const colspec cells[] = {
        {"x0", "dimensionless (units of D_c)", "initial displacement (fast index)", COL_F64, -1},
        {"v0", "dimensionless", "initial velocity dx/dtau (slow index)", COL_F64, -1},
        {"attractor", "", "1-based number of the attractor reached (row of /attractors + 1)", COL_I64, -1},
        {"period", pu, "detected period; 0: none up to output.max_period", COL_I64, -1},
    };
    const colspec atts[] = {
        {"attractor", "", "1-based attractor number (by first appearance, row-major)", COL_I64, -1},
        {"period", pu, "period; 0: non-periodic", COL_I64, -1},
        {"tle", "1/tau", "top Lyapunov exponent of the representative (non-periodic); NaN for periodic", COL_F64, -1},
        {"chaotic", "", "1: non-periodic with TLE > 0", COL_I8, -1},
        {"cells", "", "size of the basin (cells that reach it)", COL_U64, -1},
        {"first_cell", "", "row-major index of the representative cell in /cells", COL_U64, -1},
        {"point_first", "", "index of its first section point in /points", COL_U64, -1},
        {"point_count", "", "number of its section points in /points", COL_U64, -1},
        {"x_min", "dimensionless (units of D_c)", "bounding box of the representative's section points", COL_F64, -1},
        {"x_max", "dimensionless (units of D_c)", "bounding box of the representative's section points", COL_F64, -1},
        {"v_min", "dimensionless", "bounding box of the representative's section points", COL_F64, -1},
        {"v_max", "dimensionless", "bounding box of the representative's section points", COL_F64, -1},
    };
    const colspec pts[] = {
        {"attractor", "", "1-based attractor number", COL_I64, -1},
        {"period", pu, "period of the attractor; 0: non-periodic", COL_I64, -1},
        {"x", "dimensionless (units of D_c)", "x at the Poincare section", COL_F64, -1},
        {"v", "dimensionless", "v = dx/dtau at the Poincare section", COL_F64, -1},
    };
    size_t m = n > na ? n : na;
    m = m > np ? m : np;
    if (!m) m = 1;
    double *d = malloc(6 * m * sizeof *d);
    long long *q = malloc(2 * m * sizeof *q);
    unsigned long long *u = malloc(4 * m * sizeof *u);
    signed char *c = malloc(m);
    if (!d || !q || !u || !c) {
        h.failed = 1;
    } else {
        for (size_t i = 0; i < n; ++i) {
            d[i] = r->cells[i].x0;
            d[m + i] = r->cells[i].v0;
            q[i] = r->cells[i].attractor;
            q[m + i] = r->cells[i].period;
        }
        const void *cc[] = {d, d + m, q, q + m};
        fixed_table(&h, "/cells", cells, 4, n, cc);
        for (size_t a = 0; a < na; ++a) {
            const sd_basins_attractor *t = &r->attractors[a];
            q[a] = (long long)(a + 1);
            q[m + a] = t->period;
            d[a] = t->tle;
            for (int k = 0; k < 4; ++k) d[(1 + k) * m + a] = t->box[k];
            c[a] = (signed char)t->chaotic;
            u[a] = t->cells;
            u[m + a] = t->first_cell;
            u[2 * m + a] = t->point_first;
            u[3 * m + a] = t->point_count;
        }
        const void *ac[] = {q, q + m, d, c, u, u + m, u + 2 * m, u + 3 * m, d + m, d + 2 * m, d + 3 * m, d + 4 * m};
        fixed_table(&h, "/attractors", atts, 12, na, ac);
        size_t k = 0;
        for (size_t a = 0; a < na; ++a) {
            const sd_basins_attractor *t = &r->attractors[a];
            for (size_t j = 0; j < t->point_count && k < np; ++j, ++k) {
                q[k] = (long long)(a + 1);
                q[m + k] = t->period;
                d[k] = r->points[2 * (t->point_first + j)];
                d[m + k] = r->points[2 * (t->point_first + j) + 1];
            }
        }
        const void *pc[] = {q, q + m, d, d + m};
        fixed_table(&h, "/points", pts, 4, np, pc);
    }
    free(d);
    free(q);
    free(u);
    free(c);
    return h5_close(&h, !h.failed, err, errlen);
}

/* ----- branch.h5 (spurdyn/branch_output.h) ------------------------------------------------------ */

int sd_h5_write_branch(const char *dir, const sd_continuation_result *r, const char *key, const char *args,
                       const char *config_text, char *err, size_t errlen)
{
    h5file h;
    err[0] = '\0';
    if (h5_open(&h, dir, "branch.h5", err, errlen)) return 1;
    const char *ku = sd_schema_unit(key);
    root_attrs(&h, "continue", config_text ? config_text : "", r->status == 0, r->status == 0 ? "ok" : r->fault);
    attr_string(&h, h.file, "param", key);
    attr_string(&h, h.file, "param_unit", ku);
    attr_string(&h, h.file, "continue_args", args ? args : "");
    attr_string(&h, h.file, "fault", r->fault);
    /* /branch: the multipliers as mu_re_i, mu_im_i for every state dimension. */
    size_t n = r->npoints, dim = n ? r->points[0].orbit.dim : 2;
    enum { NREAL = 8 };
    colspec spec[NREAL + 4 + 2 * SD_ORBIT_MAX_DIM];
    char names[2 * SD_ORBIT_MAX_DIM][16];
    size_t nc = 0;
    spec[nc++] = (colspec){"branch", "", "branch index (0: the starting branch)", COL_I64, -1};
    spec[nc++] = (colspec){"value", ku, "value of the continued key", COL_F64, -1};
    spec[nc++] = (colspec){"period", "forcing periods", "period n of the orbit (of the map P^n)", COL_I64, -1};
    spec[nc++] = (colspec){"x", "dimensionless", "section point, first coordinate (phase 0)", COL_F64, -1};
    spec[nc++] = (colspec){"v", "dimensionless", "section point, second coordinate", COL_F64, -1};
    spec[nc++] = (colspec){"stable", "", "1: every Floquet multiplier inside the unit circle", COL_I8, -1};
    spec[nc++] = (colspec){"mu_max_abs", "1", "largest multiplier modulus", COL_F64, -1};
    spec[nc++] = (colspec){"x_min", "dimensionless", "minimum of x along the orbit", COL_F64, -1};
    spec[nc++] = (colspec){"x_max", "dimensionless", "maximum of x along the orbit", COL_F64, -1};
    spec[nc++] = (colspec){"events", "per orbit", "events along the orbit", COL_I64, -1};
    spec[nc++] = (colspec){"approach", "guard units", "grazing test: closest approach of an unfired guard", COL_F64, -1};
    spec[nc++] = (colspec){"residual", "dimensionless", "|P^n(u) - u| at the solution", COL_F64, -1};
    for (size_t i = 0; i < dim && i < SD_ORBIT_MAX_DIM; ++i) {
        snprintf(names[2 * i], sizeof names[0], "mu%zu_re", i + 1);
        snprintf(names[2 * i + 1], sizeof names[0], "mu%zu_im", i + 1);
        spec[nc++] = (colspec){names[2 * i], "1", "Floquet multiplier (by modulus), real part", COL_F64, -1};
        spec[nc++] = (colspec){names[2 * i + 1], "1", "Floquet multiplier (by modulus), imaginary part", COL_F64, -1};
    }
    size_t m = n ? n : 1, nd = 8 + 2 * dim;
    double *d = malloc(nd * m * sizeof *d);
    long long *iv = malloc(3 * m * sizeof *iv);
    signed char *st = malloc(m);
    if (!d || !iv || !st) {
        h.failed = 1;
    } else {
        for (size_t i = 0; i < n; ++i) {
            const sd_orbit *o = &r->points[i].orbit;
            iv[i] = r->points[i].branch, iv[m + i] = o->period, iv[2 * m + i] = (long long)o->nevents;
            d[i] = o->p, d[m + i] = o->u[0], d[2 * m + i] = o->dim > 1 ? o->u[1] : NAN;
            d[3 * m + i] = o->mu_max_abs, d[4 * m + i] = o->coord_min, d[5 * m + i] = o->coord_max;
            d[6 * m + i] = isfinite(o->approach) ? o->approach : NAN, d[7 * m + i] = o->residual;
            for (size_t j = 0; j < dim; ++j) d[(8 + 2 * j) * m + i] = o->mu_re[j], d[(9 + 2 * j) * m + i] = o->mu_im[j];
            st[i] = (signed char)o->stable;
        }
        const void *cols[12 + 2 * SD_ORBIT_MAX_DIM] = {iv, d, iv + m, d + m, d + 2 * m, st, d + 3 * m, d + 4 * m,
                                                       d + 5 * m, iv + 2 * m, d + 6 * m, d + 7 * m};
        for (size_t j = 0; j < 2 * dim; ++j) cols[12 + j] = d + (8 + j) * m;
        fixed_table(&h, "/branch", spec, nc, n, cols);
    }
    free(d);
    free(iv);
    free(st);
    /* /bifurcations */
    hid_t type_t = enum_type(sd_bifurcation_name, 0, SD_BIF_TYPE_COUNT);
    const colspec bs[] = {
        {"type", "", "fold, period-doubling, neimark-sacker, grazing or event-change", COL_I8, type_t},
        {"value", ku, "value of the continued key at the bifurcation", COL_F64, -1},
        {"period", "forcing periods", "period of the orbit it was found on", COL_I64, -1},
        {"x", "dimensionless", "section point, first coordinate", COL_F64, -1},
        {"v", "dimensionless", "section point, second coordinate", COL_F64, -1},
        {"mu_re", "1", "critical multiplier, real part (NaN: none)", COL_F64, -1},
        {"mu_im", "1", "critical multiplier, imaginary part (NaN: none)", COL_F64, -1},
        {"branch", "", "branch it was found on", COL_I64, -1},
        {"bracket", ku, "width of the final bracket", COL_F64, -1},
        {"child", "", "branch started here (-1: none)", COL_I64, -1},
    };
    size_t nb = r->nbifs, mb = nb ? nb : 1;
    double *bd = malloc(6 * mb * sizeof *bd);
    long long *bi = malloc(3 * mb * sizeof *bi);
    signed char *bt = malloc(mb);
    if (!bd || !bi || !bt) {
        h.failed = 1;
    } else {
        for (size_t i = 0; i < nb; ++i) {
            const sd_bifurcation *b = &r->bifs[i];
            bt[i] = (signed char)b->type;
            bd[i] = b->orbit.p, bd[mb + i] = b->orbit.u[0], bd[2 * mb + i] = b->orbit.u[1];
            bd[3 * mb + i] = b->mu_re, bd[4 * mb + i] = b->mu_im, bd[5 * mb + i] = b->bracket;
            bi[i] = b->orbit.period, bi[mb + i] = b->branch, bi[2 * mb + i] = b->child;
        }
        const void *cols[] = {bt, bd, bi, bd + mb, bd + 2 * mb, bd + 3 * mb, bd + 4 * mb, bi + mb, bd + 5 * mb,
                              bi + 2 * mb};
        fixed_table(&h, "/bifurcations", bs, sizeof bs / sizeof bs[0], nb, cols);
    }
    free(bd);
    free(bi);
    free(bt);
    H5Tclose(type_t);
    return h5_close(&h, !h.failed, err, errlen);
}

/* ----- two-parameter curves (spurdyn/curve_output.h) ------------------------------- */

int sd_h5_write_curves(const char *dir, const sd_curve_result *r, const char *key, const char *key2, const char *args,
                       const char *config_text, char *err, size_t errlen)
{
    h5file h;
    err[0] = '\0';
    if (h5_open(&h, dir, "curves.h5", err, errlen)) return 1;
    const char *ku = sd_schema_unit(key), *ku2 = sd_schema_unit(key2);
    root_attrs(&h, "continue2", config_text ? config_text : "", r->status == 0, r->status == 0 ? "ok" : r->fault);
    attr_string(&h, h.file, "param", key);
    attr_string(&h, h.file, "param_unit", ku);
    attr_string(&h, h.file, "param2", key2);
    attr_string(&h, h.file, "param2_unit", ku2);
    attr_string(&h, h.file, "continue2_args", args ? args : "");
    attr_string(&h, h.file, "fault", r->fault);
    size_t n = r->npoints, dim = n ? r->points[0].orbit.dim : 2;
    enum { NF = 12, NI = 4 };
    hid_t type_t = enum_type(sd_bifurcation_name, 0, SD_BIF_TYPE_COUNT);
    colspec spec[NF + NI + 2 + 2 * SD_ORBIT_MAX_DIM] = {
        {"curve", "", "curve index", COL_I64, -1},
        {"type", "", "fold, period-doubling or grazing", COL_I8, type_t},
        {"value", ku, "value of the first key", COL_F64, -1},
        {"value2", ku2, "value of the second key", COL_F64, -1},
        {"period", "forcing periods", "period n of the orbit (of the map P^n)", COL_I64, -1},
        {"x", "dimensionless", "section point, first coordinate (phase 0)", COL_F64, -1},
        {"v", "dimensionless", "section point, second coordinate", COL_F64, -1},
        {"mu_re", "1", "critical multiplier, real part (NaN for grazing)", COL_F64, -1},
        {"mu_im", "1", "critical multiplier, imaginary part (NaN for grazing)", COL_F64, -1},
        {"mu_max_abs", "1", "largest multiplier modulus", COL_F64, -1},
        {"stable", "", "1: every Floquet multiplier inside the unit circle", COL_I8, -1},
        {"test", "1", "the curve's test function at the point (~0)", COL_F64, -1},
        {"guard", "", "grazing: the touched guard (-1 otherwise)", COL_I64, -1},
        {"t_graze", "system time unit", "grazing: time of the tangency after phase 0 (NaN otherwise)", COL_F64, -1},
        {"events", "per orbit", "events along the orbit", COL_I64, -1},
        {"x_min", "dimensionless", "minimum of x along the orbit", COL_F64, -1},
        {"x_max", "dimensionless", "maximum of x along the orbit", COL_F64, -1},
        {"residual", "dimensionless", "|P^n(u) - u| at the point", COL_F64, -1},
    };
    size_t nc = 18;
    char names[2 * SD_ORBIT_MAX_DIM][16];
    for (size_t i = 0; i < dim && i < SD_ORBIT_MAX_DIM; ++i) {
        snprintf(names[2 * i], sizeof names[0], "mu%zu_re", i + 1);
        snprintf(names[2 * i + 1], sizeof names[0], "mu%zu_im", i + 1);
        spec[nc++] = (colspec){names[2 * i], "1", "Floquet multiplier (by modulus), real part", COL_F64, -1};
        spec[nc++] = (colspec){names[2 * i + 1], "1", "Floquet multiplier (by modulus), imaginary part", COL_F64, -1};
    }
    size_t m = n ? n : 1, nd = 13 + 2 * dim;
    double *d = malloc(nd * m * sizeof *d);
    long long *iv = malloc(4 * m * sizeof *iv);
    signed char *c8 = malloc(2 * m);
    if (!d || !iv || !c8) {
        h.failed = 1;
    } else {
        for (size_t i = 0; i < n; ++i) {
            const sd_curve_point *q = &r->points[i];
            const sd_orbit *o = &q->orbit;
            iv[i] = q->curve, iv[m + i] = o->period, iv[2 * m + i] = q->guard, iv[3 * m + i] = (long long)o->nevents;
            c8[i] = (signed char)q->type, c8[m + i] = (signed char)o->stable;
            double row[13] = {q->p, q->p2, o->u[0], o->dim > 1 ? o->u[1] : NAN, q->mu_re, q->mu_im, o->mu_max_abs,
                              q->test, q->t_graze, o->coord_min, o->coord_max, o->residual, 0.0};
            for (size_t j = 0; j < 12; ++j) d[j * m + i] = row[j];
            for (size_t j = 0; j < dim; ++j) d[(13 + 2 * j) * m + i] = o->mu_re[j], d[(14 + 2 * j) * m + i] = o->mu_im[j];
        }
        const void *cols[18 + 2 * SD_ORBIT_MAX_DIM] = {iv,          c8,         d,          d + m,          iv + m,
                                                       d + 2 * m,   d + 3 * m,  d + 4 * m,  d + 5 * m,      d + 6 * m,
                                                       c8 + m,      d + 7 * m,  iv + 2 * m, d + 8 * m,      iv + 3 * m,
                                                       d + 9 * m,   d + 10 * m, d + 11 * m};
        for (size_t j = 0; j < 2 * dim; ++j) cols[18 + j] = d + (13 + j) * m;
        fixed_table(&h, "/curves", spec, nc, n, cols);
    }
    free(d);
    free(iv);
    free(c8);
    H5Tclose(type_t);
    /* /codim2 */
    hid_t c2_t = enum_type(sd_codim2_name, 0, SD_CODIM2_TYPE_COUNT);
    const colspec cs[] = {
        {"type", "", "cusp, fold-flip, resonance-1:1, resonance-1:2, fold-grazing, flip-grazing, degenerate-grazing, "
                     "double-grazing or event-change", COL_I8, c2_t},
        {"curve", "", "curve it was found on", COL_I64, -1},
        {"value", ku, "value of the first key", COL_F64, -1},
        {"value2", ku2, "value of the second key", COL_F64, -1},
        {"period", "forcing periods", "period of the orbit", COL_I64, -1},
        {"x", "dimensionless", "section point, first coordinate", COL_F64, -1},
        {"v", "dimensionless", "section point, second coordinate", COL_F64, -1},
        {"bracket", "arclength", "width of the final bracket in arclength", COL_F64, -1},
    };
    size_t ns = r->nspecial, ms = ns ? ns : 1;
    double *sd = malloc(5 * ms * sizeof *sd);
    long long *si = malloc(2 * ms * sizeof *si);
    signed char *st = malloc(ms);
    if (!sd || !si || !st) {
        h.failed = 1;
    } else {
        for (size_t i = 0; i < ns; ++i) {
            const sd_codim2_point *s = &r->special[i];
            st[i] = (signed char)s->type;
            si[i] = s->at.curve, si[ms + i] = s->at.orbit.period;
            sd[i] = s->at.p, sd[ms + i] = s->at.p2, sd[2 * ms + i] = s->at.orbit.u[0];
            sd[3 * ms + i] = s->at.orbit.dim > 1 ? s->at.orbit.u[1] : NAN, sd[4 * ms + i] = s->bracket;
        }
        const void *cols[] = {st, si, sd, sd + ms, si + ms, sd + 2 * ms, sd + 3 * ms, sd + 4 * ms};
        fixed_table(&h, "/codim2", cs, sizeof cs / sizeof cs[0], ns, cols);
    }
    free(sd);
    free(si);
    free(st);
    H5Tclose(c2_t);
    return h5_close(&h, !h.failed, err, errlen);
}

/* ----- a user's family (spurdyn/family_output.h) ---------------------------------- */

static const char *unit_of(const char *const *units, size_t i)
{
    return units && units[i] && units[i][0] ? units[i] : "dimensionless";
}

static const char *family_direction_label(int d) { return d == SD_FAMILY_DOWN ? "down" : "up"; }

/* The columns a family's sweep rows and map points share with the CSV
 * files: period .. extras. names: room for their generated names. */
static size_t family_stat_specs(const sd_family *f, const sd_family_run_options *run,
                                const sd_family_output_options *w, hid_t mot_t, colspec *spec, char (*names)[80],
                                char *tle_unit, size_t tle_n)
{
    char c[64];
    size_t nc = 0;
    const char *tu = w->time_unit && w->time_unit[0] ? w->time_unit : NULL;
    snprintf(tle_unit, tle_n, "1/%s", tu ? tu : "t (dimensionless)");
    sd_family_output_state_name(f, w, (size_t)run->coord, c, sizeof c);
    const char *cu = unit_of(w->state_units, (size_t)run->coord);
    spec[nc++] = (colspec){"period", "forcing periods", "detected period; 0: none up to max_period", COL_I64, -1};
    spec[nc++] = (colspec){"tle", tle_unit, "top Lyapunov exponent per unit time of the system; NaN when not requested",
                           COL_F64, -1};
    spec[nc++] = (colspec){"tle_error", tle_unit, "standard error of the TLE; NaN when not requested", COL_F64, -1};
    spec[nc++] = (colspec){"motion", "", MOTION_DOC, COL_I8, mot_t};
    snprintf(names[0], sizeof names[0], "%s_min", c);
    snprintf(names[1], sizeof names[1], "%s_max", c);
    spec[nc++] = (colspec){names[0], cu, "minimum of the recorded coordinate over the recorded window", COL_F64, -1};
    spec[nc++] = (colspec){names[1], cu, "maximum of the recorded coordinate over the recorded window", COL_F64, -1};
    spec[nc++] = (colspec){"guard_min", "guard units", "min |g| of the run's guard over the window; NaN without one",
                           COL_F64, -1};
    for (size_t j = 0; j < f->nextra; ++j) {
        if (f->extra_names && f->extra_names[j]) snprintf(names[2 + j], sizeof names[0], "%s", f->extra_names[j]);
        else snprintf(names[2 + j], sizeof names[0], "extra%zu", j);
        spec[nc++] = (colspec){names[2 + j], unit_of(w->extra_units, j), "the model's own column (summary callback)",
                               COL_F64, -1};
    }
    return nc;
}

/* Column j of the shared stats of q as a double (kind F64) or integer. */
static void family_stat_values(const sd_family_steady_result *q, size_t nextra, double *d, long long *iv)
{
    const double dv[] = {0, q->tle, q->tle_error, 0, q->coord_min, q->coord_max, q->guard_min};
    for (size_t j = 0; j < 7; ++j) d[j] = dv[j], iv[j] = 0;
    iv[0] = q->period, iv[3] = q->motion;
    for (size_t j = 0; j < nextra; ++j) d[7 + j] = q->extra[j], iv[7 + j] = 0;
}

/* A fixed table of n rows filled row by row through fill(ctx, i, d, iv). */
static void rowwise_table(h5file *h, const char *group, const colspec *spec, size_t nc, size_t n,
                          void (*fill)(const void *ctx, size_t i, double *d, long long *iv), const void *ctx)
{
    size_t m = n ? n : 1;
    double *d = malloc(nc * m * sizeof *d), row_d[TABLE_MAX_COLS];
    long long *q = malloc(nc * m * sizeof *q), row_i[TABLE_MAX_COLS];
    signed char *c = malloc(nc * m);
    unsigned long long *u = malloc(nc * m * sizeof *u);
    if (!d || !q || !c || !u) {
        h->failed = 1;
    } else {
        for (size_t i = 0; i < n; ++i) {
            fill(ctx, i, row_d, row_i);
            for (size_t j = 0; j < nc; ++j) {
                d[j * m + i] = row_d[j], q[j * m + i] = row_i[j];
                c[j * m + i] = (signed char)row_i[j], u[j * m + i] = (unsigned long long)row_i[j];
            }
        }
        const void *cols[TABLE_MAX_COLS];
        for (size_t j = 0; j < nc; ++j)
            cols[j] = spec[j].kind == COL_F64 ? (const void *)(d + j * m)
                    : spec[j].kind == COL_I8  ? (const void *)(c + j * m)
                    : spec[j].kind == COL_U64 ? (const void *)(u + j * m) : (const void *)(q + j * m);
        fixed_table(h, group, spec, nc, n, cols);
    }
    free(d);
    free(q);
    free(c);
    free(u);
}

typedef struct {
    const sd_family_sweep_result *r;
    size_t nextra, dim, *row_of; /* row_of: the row of each Poincaré point */
} family_sweep_ctx;

static void fill_sweep_row(const void *ctx, size_t i, double *d, long long *iv)
{
    const family_sweep_ctx *x = ctx;
    const sd_family_row *w = &x->r->rows[i];
    d[0] = w->value, iv[0] = 0, iv[1] = w->direction, iv[2] = 0, iv[3] = (long long)w->family;
    d[1] = d[2] = d[3] = 0;
    family_stat_values(&w->r, x->nextra, d + 4, iv + 4);
    size_t k = 4 + 7 + x->nextra;
    for (size_t j = 0; j < x->dim; ++j, ++k) d[k] = x->r->end[i * x->dim + j], iv[k] = 0;
    d[k] = d[k + 1] = 0;
    iv[k] = (long long)w->poincare_first, iv[k + 1] = (long long)w->poincare_count;
}

static void fill_bifurcation_row(const void *ctx, size_t p, double *d, long long *iv)
{
    const family_sweep_ctx *x = ctx;
    size_t i = x->row_of[p];
    const sd_family_row *w = &x->r->rows[i];
    d[0] = w->value, iv[0] = 0, iv[1] = w->direction, iv[2] = 0, iv[3] = (long long)w->family, iv[4] = (long long)i;
    for (size_t j = 0; j < x->dim; ++j) d[5 + j] = x->r->poincare[p * x->dim + j], iv[5 + j] = 0;
}

int sd_h5_write_family_sweep(const sd_family *f, const sd_family_sweep_options *o, const sd_family_output_options *w,
                             const sd_family_sweep_result *r, const char *args, const char *identity, char *err,
                             size_t errlen)
{
    h5file h;
    err[0] = '\0';
    if (h5_open(&h, w->dir, "sweep.h5", err, errlen)) return 1;
    char pn[64], tle_unit[96], names[2 + SD_FAMILY_MAX_EXTRA + SD_FAMILY_MAX_DIM][80];
    const char *vu = unit_of(w->param_units, o->param.index);
    base_attrs(&h, w->command ? w->command : "family", identity, r->status == 0, r->status == 0 ? "ok" : r->fault);
    attr_string(&h, h.file, "param", sd_family_output_param_name(f, o->param.index, pn, sizeof pn));
    attr_string(&h, h.file, "param_unit", vu);
    attr_string(&h, h.file, "sweep_args", args);
    attr_string(&h, h.file, "fault", r->fault);
    hid_t dir_t = enum_type(family_direction_label, SD_FAMILY_UP, 2);
    hid_t mot_t = enum_type(motion_label, SD_MOTION_UNRESOLVED, 4);
    colspec spec[TABLE_MAX_COLS];
    size_t nc = 0, dim = f->dim;
    spec[nc++] = (colspec){"value", vu, "value of the swept parameter", COL_F64, -1};
    spec[nc++] = (colspec){"direction", "", "sweep direction (enum: up = 1, down = 2)", COL_I8, dir_t};
    spec[nc++] = (colspec){"impact", "", "always 0: a user system has no impact switch (the CSV's none)", COL_I8, -1};
    spec[nc++] = (colspec){"variant", "", "0: the family, i: variant i", COL_U64, -1};
    nc += family_stat_specs(f, &o->run, w, mot_t, spec + nc, names, tle_unit, sizeof tle_unit);
    size_t nstat_names = 2 + f->nextra;
    for (size_t j = 0; j < dim; ++j) {
        char sb[64];
        snprintf(names[nstat_names + j], sizeof names[0], "%s_end",
                 sd_family_output_state_name(f, w, j, sb, sizeof sb));
        spec[nc++] = (colspec){names[nstat_names + j], unit_of(w->state_units, j),
                               "final state (the next value's start)", COL_F64, -1};
    }
    spec[nc++] = (colspec){"poincare_first", "", "index of the row's first point in /bifurcation", COL_U64, -1};
    spec[nc++] = (colspec){"poincare_count", "", "number of the row's points in /bifurcation", COL_U64, -1};
    family_sweep_ctx x = {r, f->nextra, dim, malloc((r->npoincare ? r->npoincare : 1) * sizeof(size_t))};
    if (!x.row_of) h.failed = 1;
    rowwise_table(&h, "/rows", spec, nc, r->nrows, fill_sweep_row, &x);
    /* /bifurcation: the rows of bifurcation.csv, in its order */
    colspec pts[5 + SD_FAMILY_MAX_DIM];
    char pnames[SD_FAMILY_MAX_DIM][64];
    memcpy(pts, spec, 4 * sizeof *pts);
    pts[4] = (colspec){"row", "", "index of the point's row in /rows", COL_U64, -1};
    for (size_t j = 0; j < dim; ++j) {
        sd_family_output_state_name(f, w, j, pnames[j], sizeof pnames[j]);
        pts[5 + j] = (colspec){pnames[j], unit_of(w->state_units, j), "Poincaré point (state at a whole period)",
                               COL_F64, -1};
    }
    size_t np = 0;
    for (size_t i = 0; x.row_of && i < r->nrows; ++i)
        for (size_t p = 0; p < r->rows[i].poincare_count && r->rows[i].poincare_first + p < r->npoincare; ++p)
            x.row_of[np++] = i;
    if (!h.failed) rowwise_table(&h, "/bifurcation", pts, 5 + dim, np, fill_bifurcation_row, &x);
    free(x.row_of);
    H5Tclose(dir_t);
    H5Tclose(mot_t);
    return h5_close(&h, !h.failed, err, errlen);
}

typedef struct {
    const sd_family_map_result *r;
    size_t nextra;
} family_map_ctx;

static void fill_map_row(const void *ctx, size_t i, double *d, long long *iv)
{
    const family_map_ctx *x = ctx;
    const sd_family_map_point *p = &x->r->points[i];
    d[0] = p->x_value, d[1] = p->y_value, iv[0] = iv[1] = 0;
    family_stat_values(&p->r, x->nextra, d + 2, iv + 2);
}

int sd_h5_write_family_map(const sd_family *f, const sd_family_map_options *o, const sd_family_output_options *w,
                           const sd_family_map_result *r, const char *args, const char *identity, char *err,
                           size_t errlen)
{
    h5file h;
    err[0] = '\0';
    if (h5_open(&h, w->dir, "map.h5", err, errlen)) return 1;
    char xn[64], yn[64], tle_unit[96], names[2 + SD_FAMILY_MAX_EXTRA][80];
    const char *xu = unit_of(w->param_units, o->x.index), *yu = unit_of(w->param_units, o->y.index);
    int complete = r->status == 0 && r->npoints == r->total;
    base_attrs(&h, w->command ? w->command : "family", identity, complete, complete ? "ok" : r->fault);
    attr_string(&h, h.file, "x_key", sd_family_output_param_name(f, o->x.index, xn, sizeof xn));
    attr_string(&h, h.file, "y_key", sd_family_output_param_name(f, o->y.index, yn, sizeof yn));
    attr_string(&h, h.file, "x_unit", xu);
    attr_string(&h, h.file, "y_unit", yu);
    attr_string(&h, h.file, "map_args", args);
    attr_string(&h, h.file, "fault", r->fault);
    attr_long(&h, h.file, "nx", (long long)r->nx);
    attr_long(&h, h.file, "ny", (long long)r->ny);
    attr_long(&h, h.file, "total", (long long)r->total);
    hid_t mot_t = enum_type(motion_label, SD_MOTION_UNRESOLVED, 4);
    colspec spec[TABLE_MAX_COLS];
    size_t nc = 0;
    spec[nc++] = (colspec){"x_value", xu, "value of the x parameter (fast index)", COL_F64, -1};
    spec[nc++] = (colspec){"y_value", yu, "value of the y parameter (slow index)", COL_F64, -1};
    nc += family_stat_specs(f, &o->run, w, mot_t, spec + nc, names, tle_unit, sizeof tle_unit);
    family_map_ctx x = {r, f->nextra};
    rowwise_table(&h, "/rows", spec, nc, r->npoints, fill_map_row, &x);
    H5Tclose(mot_t);
    return h5_close(&h, !h.failed, err, errlen);
}
