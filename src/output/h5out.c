/* h5out.c — DIR/sweep.h5, timeseries.h5, map.h5 and basins.h5 (spurdyn/h5out.h): column
 * datasets with units, string attributes with the version and the full
 * configuration, written through a temporary file renamed into place. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdint.h>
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

/* The separator between dir and a file name in it ("" when dir ends in '/'). */
static const char *sep(const char *dir)
{
    size_t l = strlen(dir);
    return l && dir[l - 1] == '/' ? "" : "/";
}

static int h5_open(h5file *h, const char *dir, const char *name, char *err, size_t errlen)
{
    memset(h, 0, sizeof *h);
    err[0] = '\0';
    snprintf(h->path, sizeof h->path, "%s%s%s", dir, sep(dir), name);
    snprintf(h->tmp, sizeof h->tmp, "%s%s.%s.tmp%ld", dir, sep(dir), name, (long)getpid());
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

static void attr_scalar(h5file *h, hid_t obj, const char *name, hid_t file_t, hid_t mem_t, const void *value)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = sp < 0 ? -1 : H5Acreate2(obj, name, file_t, sp, H5P_DEFAULT, H5P_DEFAULT);
    if (a < 0 || H5Awrite(a, mem_t, value) < 0) h->failed = 1;
    if (a >= 0) H5Aclose(a);
    if (sp >= 0) H5Sclose(sp);
}

static void attr_long(h5file *h, const char *name, long long value)
{
    attr_scalar(h, h->file, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &value);
}

static void attr_double(h5file *h, hid_t obj, const char *name, double value, const char *unit)
{
    if (h->failed) return;
    attr_scalar(h, obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
    char un[96];
    snprintf(un, sizeof un, "%s_unit", name);
    attr_string(h, obj, un, unit);
}

/* The configuration a text describes (NULL: the defaults), or NULL when
 * it does not load or memory runs out. */
static sd_config *load_config(const char *text)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *c = sd_config_alloc(schema, n);
    char err[512];
    if (c && sd_config_load_text(c, "config", text ? text : "", err, sizeof err)) {
        sd_config_free(c);
        return NULL;
    }
    return c;
}

/* The physical scales of the run's base configuration as root attributes,
 * so every dimensionless dataset converts (x D_c, F k_mean D_c, tau /
 * omega_n). Rows of a sweep over a key that changes a scale carry their
 * own physical columns. */
static void scales_attrs(h5file *h, const char *config, const sd_pair *have)
{
    sd_config *c = have ? NULL : load_config(config);
    char err[512];
    sd_pair *own = c ? sd_pair_from_config(c, err, sizeof err) : NULL;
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

/* Root string attributes from name, value pairs. */
static void attr_strings(h5file *h, const char *const *kv, size_t n)
{
    for (size_t k = 0; k + 1 < n; k += 2) attr_string(h, h->file, kv[k], kv[k + 1]);
}

/* The attributes every spurdyn file carries (spurdyn/h5out.h); status is
 * "ok" when complete, else fault. */
static void base_attrs(h5file *h, const char *command, const char *config, int complete, const char *fault)
{
    const char *kv[] = {"spurdyn_version", SPURDYN_VERSION, "command", command, "config", config,
                        "complete", complete ? "true" : "false", "status", complete ? "ok" : fault};
    attr_strings(h, kv, sizeof kv / sizeof kv[0]);
}

static void root_attrs(h5file *h, const char *command, const char *config, int complete, const char *fault)
{
    scales_attrs(h, config, NULL);
    base_attrs(h, command, config, complete, fault);
}

/* The unit of the periods of the run a configuration text describes
 * (sd_config_period_unit): mesh periods, or revolutions of the faulty gear
 * with fault.gear. A text that does not load keeps the default's unit. */
static const char *period_units(const char *config_text, char *buf, size_t n)
{
    snprintf(buf, n, "mesh periods");
    if (!config_text) return buf;
    sd_config *c = load_config(config_text);
    if (c) sd_config_period_unit(c, buf, n);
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

/* The memory (file 0) or file (file 1) type of a column: its enum, or
 * by kind (COL_F64, COL_I64, COL_I8, COL_U64). */
static hid_t col_type(const colspec *c, int file)
{
    if (c->enum_type >= 0) return c->enum_type;
    const hid_t mem[] = {H5T_NATIVE_DOUBLE, H5T_NATIVE_LLONG, H5T_NATIVE_SCHAR, H5T_NATIVE_ULLONG};
    const hid_t disk[] = {H5T_IEEE_F64LE, H5T_STD_I64LE, H5T_STD_I8LE, H5T_STD_U64LE};
    return file ? disk[c->kind] : mem[c->kind];
}

/* Row i of a column buffer of the given kind: v for COL_F64, iv otherwise. */
static void put_cell(void *col, int kind, size_t i, double v, long long iv)
{
    switch (kind) {
    case COL_F64: ((double *)col)[i] = v; break;
    case COL_I8: ((signed char *)col)[i] = (signed char)iv; break;
    case COL_U64: ((unsigned long long *)col)[i] = (unsigned long long)iv; break;
    default: ((long long *)col)[i] = iv; break;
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
    int bad = 0;
    for (size_t j = 0; j < ncols && !bad; ++j) {
        hsize_t dims[1] = {extendable ? 0 : n}, maxd[1] = {extendable ? H5S_UNLIMITED : n};
        hid_t sp = H5Screate_simple(1, dims, maxd);
        t->ds[j] = H5Dcreate2(t->group, spec[j].name, col_type(&spec[j], 1), sp, H5P_DEFAULT, dcpl, dapl);
        H5Sclose(sp);
        if ((bad = t->ds[j] < 0)) break;
        attr_string(h, t->ds[j], "units", spec[j].units);
        attr_string(h, t->ds[j], "unit", spec[j].units && *spec[j].units ? spec[j].units : "dimensionless");
        attr_string(h, t->ds[j], "description", spec[j].description);
        bad = extendable && !(t->buf[j] = malloc(CHUNK_ROWS * (spec[j].kind == COL_I8 ? 1 : 8)));
    }
    H5Pclose(dapl);
    H5Pclose(dcpl);
    return bad ? (h->failed = 1) : 0;
}

/* Writes data[0 .. n) of column j at rows [at, at + n). */
static void write_col(h5file *h, table *t, size_t j, const void *data, size_t at, size_t n)
{
    if (!n) return;
    hid_t fs = H5Dget_space(t->ds[j]);
    hsize_t start[1] = {at}, count[1] = {n};
    H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, count, NULL);
    hid_t ms = H5Screate_simple(1, count, NULL);
    if (H5Dwrite(t->ds[j], col_type(&t->spec[j], 0), ms, fs, H5P_DEFAULT, data) < 0) h->failed = 1;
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
    for (size_t j = 0; j < t->ncols; ++j) put_cell(t->buf[j], t->spec[j].kind, t->nbuf, v[j], iv[j]);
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

/* Fills row i of a fixed table: d[j] for COL_F64 columns, iv[j] for integer
 * ones; both arrive zeroed. */
typedef void row_fill(const void *ctx, size_t i, double *d, long long *iv);

/* A fixed-size group of n rows filled row by row through fill. */
static void fixed_table(h5file *h, const char *group, const colspec *spec, size_t nc, size_t n, row_fill *fill,
                        const void *ctx)
{
    if (h->failed) return;
    size_t m = n ? n : 1;
    unsigned char *buf = malloc(nc * m * 8);
    table t;
    if (!buf) {
        h->failed = 1;
    } else if (!table_open(h, &t, group, spec, nc, n, 0)) {
        double d[TABLE_MAX_COLS];
        long long iv[TABLE_MAX_COLS];
        for (size_t i = 0; i < n; ++i) {
            memset(d, 0, sizeof d);
            memset(iv, 0, sizeof iv);
            fill(ctx, i, d, iv);
            for (size_t j = 0; j < nc; ++j) put_cell(buf + j * m * 8, spec[j].kind, i, d[j], iv[j]);
        }
        for (size_t j = 0; j < nc && !h->failed; ++j) write_col(h, &t, j, buf + j * m * 8, 0, n);
    }
    if (buf) table_close(h, &t);
    free(buf);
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

/* the gear's sweeps and a family's share the codes up = 1, down = 2 */
_Static_assert((int)SD_SWEEP_DOWN == (int)SD_FAMILY_DOWN && (int)SD_SWEEP_UP == (int)SD_FAMILY_UP, "one enum");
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
    sd_config *c = load_config(config_text);
    int bad = !c;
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

/* Point k of a points table: its owner (row, attractor) and its index in
 * the result's points; owner SIZE_MAX where the owners' counts fall short. */
typedef struct {
    size_t owner, at;
} point_ref;

/* ----- sweep.h5 ------------------------------------------------------------------------- */

typedef struct {
    const sd_sweep_result *r;
    double (*scales)[4];
    point_ref *pt;
} sweep_ctx;

static void fill_sweep_row(const void *ctx, size_t i, double *d, long long *iv)
{
    const sweep_ctx *x = ctx;
    const sd_sweep_row *w = &x->r->rows[i];
    const double *s = x->scales[i];
    const double dv[] = {w->value, 0, 0, 0, w->tle, w->x_min, w->x_max, w->x_rms, w->F_max,
                         w->disengaged_fraction, 0, w->x_end, w->v_end, 0, 0, w->tle_error, 0,
                         s[2], s[3], w->x_min * s[1] * 1e6, w->x_max * s[1] * 1e6,
                         w->x_rms * s[1] * 1e6, w->F_max * s[0], s[1] * 1e6};
    const long long q[] = {0, w->direction, w->impact, w->period, 0, 0, 0, 0, 0, 0,
                           w->back_contact, 0, 0, (long long)w->poincare_first,
                           (long long)w->poincare_count, 0, w->motion, 0, 0, 0, 0, 0, 0, 0};
    memcpy(d, dv, sizeof dv);
    memcpy(iv, q, sizeof q);
}

static void fill_sweep_point(const void *ctx, size_t k, double *d, long long *iv)
{
    const sweep_ctx *x = ctx;
    point_ref p = x->pt[k];
    if (p.owner == SIZE_MAX) {
        d[0] = d[4] = d[5] = NAN;
        return;
    }
    const sd_sweep_row *w = &x->r->rows[p.owner];
    d[0] = w->value, iv[1] = w->direction, iv[2] = w->impact, iv[3] = (long long)p.owner;
    d[4] = x->r->poincare[2 * p.at], d[5] = x->r->poincare[2 * p.at + 1];
}

int sd_h5_write_sweep(const char *dir, const sd_sweep_result *r, const char *param, const char *param_unit,
                      const char *args, const char *config_text, char *err, size_t errlen)
{
    h5file h;
    if (h5_open(&h, dir, "sweep.h5", err, errlen)) return 1;
    if (!param_unit) param_unit = sd_schema_unit(param);
    const char *vu = param_unit && *param_unit ? param_unit : "dimensionless";
    char pu[128];
    period_units(config_text, pu, sizeof pu);
    scales_attrs(&h, config_text, r->pair);
    base_attrs(&h, "sweep", config_text, r->status == 0, r->fault);
    const char *kv[] = {"param", param, "param_unit", vu, "sweep_args", args, "fault", r->fault};
    attr_strings(&h, kv, sizeof kv / sizeof kv[0]);
    hid_t dir_t = enum_type(direction_label, SD_SWEEP_UP, SD_SWEEP_DOWN - SD_SWEEP_UP + 1);
    hid_t mot_t = enum_type(motion_label, SD_MOTION_UNRESOLVED, 4);
    const colspec rows[] = {
        {"value", vu, "value of the swept key", COL_F64, -1},
        {"direction", "", "sweep direction (enum: up = 1, down = 2)", COL_I8, dir_t},
        {"impact", "", "impact.enabled of the run (1: meshing impact on)", COL_I8, -1},
        {"period", pu, "detected period; 0: none up to output.max_period", COL_I64, -1},
        {"tle", "1/tau", "top Lyapunov exponent per unit dimensionless time; NaN when not requested", COL_F64, -1},
        {"x_min", "dimensionless (units of D_c)", "minimum of x over the recorded window; NaN with --points-only", COL_F64, -1},
        {"x_max", "dimensionless (units of D_c)", "maximum of x over the recorded window; NaN with --points-only", COL_F64, -1},
        {"x_rms", "dimensionless (units of D_c)", "RMS of x over the recorded window; NaN with --points-only", COL_F64, -1},
        {"F_max", "dimensionless", "largest dynamic mesh force (boundary-impact peaks included); NaN with --points-only", COL_F64, -1},
        {"disengaged_fraction", "1", "time fraction in the disengaged state", COL_F64, -1},
        {"back_contact", "", "1: the back flank reached (time in back contact, or x = -D at an event)", COL_I8, -1},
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
    colspec pts[6] = {
        [3] = {"row", "", "index of the point's row in /rows", COL_U64, -1},
        {"x", "dimensionless (units of D_c)", "x at the Poincare section Gamma_n", COL_F64, -1},
        {"v", "dimensionless", "v = dx/dtau at the Poincare section", COL_F64, -1},
    };
    memcpy(pts, rows, 3 * sizeof *pts); /* value, direction, impact */
    size_t n = r->npoincare, k = 0;
    sweep_ctx x = {r, row_scales(config_text, param, NULL, r->nrows, r->rows, NULL, r->pair),
                   malloc((n ? n : 1) * sizeof(point_ref))};
    if (!x.scales || !x.pt) h.failed = 1;
    fixed_table(&h, "/rows", rows, sizeof rows / sizeof rows[0], r->nrows, fill_sweep_row, &x);
    for (size_t i = 0; x.pt && i < r->nrows; ++i)
        for (size_t j = 0; j < r->rows[i].poincare_count && k < n; ++j, ++k)
            x.pt[k] = (point_ref){i, r->rows[i].poincare_first + j};
    for (; x.pt && k < n; ++k) x.pt[k] = (point_ref){SIZE_MAX, 0};
    fixed_table(&h, "/bifurcation", pts, 6, n, fill_sweep_point, &x);
    free(x.scales);
    free(x.pt);
    H5Tclose(dir_t);
    H5Tclose(mot_t);
    return h5_close(&h, !h.failed, err, errlen);
}
/* ----- timeseries.h5 ------------------------------------------------------------------------- */

typedef struct {
    const char *file, *header;
    const colspec *spec;
    size_t ncols;
    int label_col;            /* column holding a name (state/kind), -1: none */
    const char *(*label)(int);
    int nlabels;
} csv_layout;

/* A data row of L into v (numbers) and iv (integer parts, label codes);
 * nonzero when a column is missing or malformed (extra fields are ignored). */
static int parse_row(const csv_layout *L, char *p, double *v, long long *iv)
{
    for (size_t j = 0; j < L->ncols; ++j) {
        char *q = strchr(p, ',');
        if (q) *q = '\0';
        else if (j + 1 < L->ncols) return 1;
        if ((int)j == L->label_col) {
            int code = -1;
            for (int k = 0; k < L->nlabels; ++k)
                if (!strcmp(L->label(k), p)) code = k;
            if (code < 0) return 1;
            iv[j] = code;
        } else {
            char *end;
            v[j] = strtod(p, &end);
            if (end == p || *end) return 1;
            iv[j] = (long long)v[j];
        }
        if (!q) return 0;
        p = q + 1;
    }
    return 0;
}

/* Streams DIR/FILE into the group; returns 0, 2 (malformed or missing) or 1. */
static int convert(h5file *h, const char *dir, const char *group, const csv_layout *L, int required, char *status,
                   size_t statuslen, char *err, size_t errlen)
{
    char path[4200];
    snprintf(path, sizeof path, "%s%s%s", dir, sep(dir), L->file);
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
    ssize_t len;
    while ((len = getline(&line, &cap, f)) >= 0) {
        ++lineno;
        if (len && line[len - 1] == '\n') line[--len] = '\0';
        if (len && line[len - 1] == '\r') line[--len] = '\0';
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
        if (parse_row(L, line, v, iv)) {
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
    char *b = NULL;
    size_t n;
    FILE *m = open_memstream(&b, &n);
    for (int c; m && (c = getc(f)) != EOF;) putc(c, m);
    if (!m || fclose(m)) {
        free(b);
        b = NULL;
    }
    fclose(f);
    return b;
}

int sd_h5_write_timeseries(const char *dir, const char *config_text, char *err, size_t errlen)
{
    char *own = NULL;
    if (!config_text) {
        char p[4200];
        snprintf(p, sizeof p, "%s%sconfig.ini", dir, sep(dir));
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
        root_attrs(&h, "simulate", config_text, !status[0], status);
        attr_string(&h, h.file, "source", "converted from the CSV files of the same directory");
    }
    H5Tclose(st_t);
    H5Tclose(ev_t);
    free(own);
    int crc = h5_close(&h, rc == 0 && !h.failed, err, errlen);
    return rc ? rc : crc;
}


/* ----- map.h5 and basins.h5 ------------------------------------------------------------------ */

/* The root attributes of a map.h5 after the ones every file carries. */
static void map_attrs(h5file *h, const char *x_key, const char *y_key, const char *xu, const char *yu,
                      const char *args, const char *fault, size_t nx, size_t ny, size_t total)
{
    const char *kv[] = {"x_key", x_key, "y_key", y_key, "x_unit", xu, "y_unit", yu,
                        "map_args", args, "fault", fault};
    attr_strings(h, kv, sizeof kv / sizeof kv[0]);
    attr_long(h, "nx", (long long)nx);
    attr_long(h, "ny", (long long)ny);
    attr_long(h, "total", (long long)total);
}

typedef struct {
    const sd_map_point *p;
    double (*scales)[4];
    int tle;
} map_ctx;

static void fill_map_row(const void *ctx, size_t i, double *d, long long *iv)
{
    const map_ctx *x = ctx;
    const sd_map_point *p = &x->p[i];
    const double *s = x->scales[i];
    const double dv[] = {p->x_value, p->y_value, 0, x->tle ? p->tle : NAN, p->x_min, p->x_max,
                         p->disengaged_fraction, 0, 0, x->tle ? p->tle_error : NAN, 0,
                         s[2], s[3], p->x_min * s[1] * 1e6, p->x_max * s[1] * 1e6};
    memcpy(d, dv, sizeof dv);
    iv[2] = p->period, iv[7] = p->back_contact, iv[8] = p->impact, iv[10] = p->motion;
}

int sd_h5_write_map(const char *dir, const sd_map_result *r, const char *x_key, const char *y_key, const char *args,
                    const char *config_text, int tle, char *err, size_t errlen)
{
    h5file h;
    if (h5_open(&h, dir, "map.h5", err, errlen)) return 1;
    const char *xu = sd_schema_unit(x_key), *yu = sd_schema_unit(y_key);
    char pu[128];
    period_units(config_text, pu, sizeof pu);
    root_attrs(&h, "map", config_text, r->status == 0, r->fault);
    map_attrs(&h, x_key, y_key, xu, yu, args, r->fault, r->nx, r->ny, r->total);
    hid_t mot_t = enum_type(motion_label, SD_MOTION_UNRESOLVED, 4);
    const colspec spec[] = {
        {"x_value", xu, "value of the x key (fast index)", COL_F64, -1},
        {"y_value", yu, "value of the y key (slow index)", COL_F64, -1},
        {"period", pu, "detected period; 0: none up to output.max_period", COL_I64, -1},
        {"tle", "1/tau", "top Lyapunov exponent per unit dimensionless time; NaN without --tle", COL_F64, -1},
        {"x_min", "dimensionless (units of D_c)", "minimum of x over the recorded window; NaN with --points-only", COL_F64, -1},
        {"x_max", "dimensionless (units of D_c)", "maximum of x over the recorded window; NaN with --points-only", COL_F64, -1},
        {"disengaged_fraction", "1", "time fraction in the disengaged state", COL_F64, -1},
        {"back_contact", "", "1: the back flank reached (time in back contact, or x = -D at an event)", COL_I8, -1},
        {"impact", "", "impact.enabled of the run (1: meshing impact on)", COL_I8, -1},
        {"tle_error", "1/tau", "standard error of the TLE (8 block means); NaN without --tle", COL_F64, -1},
        {"motion", "", MOTION_DOC, COL_I8, mot_t},
        {"speed_rpm", "rpm", "pinion speed at the point's model.omega", COL_F64, -1},
        {"mesh_frequency_hz", "Hz", "mesh frequency at the point's model.omega", COL_F64, -1},
        {"x_min_um", "um", "x_min times the point's D_c", COL_F64, -1},
        {"x_max_um", "um", "x_max times the point's D_c", COL_F64, -1},
    };
    map_ctx x = {r->points, row_scales(config_text, x_key, y_key, r->npoints, NULL, r->points, NULL), tle};
    if (!x.scales) h.failed = 1;
    fixed_table(&h, "/rows", spec, sizeof spec / sizeof spec[0], r->npoints, fill_map_row, &x);
    free(x.scales);
    H5Tclose(mot_t);
    return h5_close(&h, !h.failed, err, errlen);
}

typedef struct {
    const sd_basins_result *r;
    point_ref *pt;
} basins_ctx;

static void fill_cell(const void *ctx, size_t i, double *d, long long *iv)
{
    const sd_basins_cell *c = &((const basins_ctx *)ctx)->r->cells[i];
    d[0] = c->x0, d[1] = c->v0, iv[2] = c->attractor, iv[3] = c->period;
}

static void fill_attractor(const void *ctx, size_t a, double *d, long long *iv)
{
    const sd_basins_attractor *t = &((const basins_ctx *)ctx)->r->attractors[a];
    iv[0] = (long long)(a + 1), iv[1] = t->period, d[2] = t->tle, iv[3] = t->chaotic;
    iv[4] = (long long)t->cells, iv[5] = (long long)t->first_cell;
    iv[6] = (long long)t->point_first, iv[7] = (long long)t->point_count;
    for (int k = 0; k < 4; ++k) d[8 + k] = t->box[k];
}

static void fill_attractor_point(const void *ctx, size_t k, double *d, long long *iv)
{
    const basins_ctx *x = ctx;
    point_ref p = x->pt[k];
    iv[0] = (long long)(p.owner + 1), iv[1] = x->r->attractors[p.owner].period;
    d[2] = x->r->points[2 * p.at], d[3] = x->r->points[2 * p.at + 1];
}

int sd_h5_write_basins(const char *dir, const sd_basins_result *r, const char *args, const char *config_text,
                       char *err, size_t errlen)
{
    h5file h;
    if (h5_open(&h, dir, "basins.h5", err, errlen)) return 1;
    char pu[128];
    period_units(config_text, pu, sizeof pu);
    root_attrs(&h, "basins", config_text, r->status == 0, r->fault);
    const char *kv[] = {"basins_args", args, "fault", r->fault};
    attr_strings(&h, kv, 4);
    attr_long(&h, "nx", (long long)r->nx);
    attr_long(&h, "nv", (long long)r->nv);
    attr_long(&h, "total", (long long)r->total);
    attr_long(&h, "attractors", (long long)r->nattractors);
    size_t na = r->nattractors, np = 0;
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
    basins_ctx x = {r, malloc((np ? np : 1) * sizeof(point_ref))};
    if (!x.pt) h.failed = 1;
    for (size_t a = 0, k = 0; x.pt && a < na; ++a)
        for (size_t j = 0; j < r->attractors[a].point_count; ++j, ++k)
            x.pt[k] = (point_ref){a, r->attractors[a].point_first + j};
    fixed_table(&h, "/cells", cells, 4, r->ncells, fill_cell, &x);
    fixed_table(&h, "/attractors", atts, 12, na, fill_attractor, &x);
    fixed_table(&h, "/points", pts, 4, np, fill_attractor_point, &x);
    free(x.pt);
    return h5_close(&h, !h.failed, err, errlen);
}

/* ----- branch.h5 and curves.h5 (spurdyn/branch_output.h, spurdyn/curve_output.h) ---------------- */

/* The multiplier columns mu1_re, mu1_im, .. of a dim-dimensional orbit. */
static size_t mu_specs(colspec *spec, char (*names)[16], size_t dim)
{
    size_t nc = 0;
    for (size_t i = 0; i < dim && i < SD_ORBIT_MAX_DIM; ++i) {
        snprintf(names[2 * i], sizeof names[0], "mu%zu_re", i + 1);
        snprintf(names[2 * i + 1], sizeof names[0], "mu%zu_im", i + 1);
        spec[nc++] = (colspec){names[2 * i], "1", "Floquet multiplier (by modulus), real part", COL_F64, -1};
        spec[nc++] = (colspec){names[2 * i + 1], "1", "Floquet multiplier (by modulus), imaginary part", COL_F64, -1};
    }
    return nc;
}

static void mu_values(const sd_orbit *o, size_t dim, double *d)
{
    for (size_t j = 0; j < dim; ++j) d[2 * j] = o->mu_re[j], d[2 * j + 1] = o->mu_im[j];
}

/* The second coordinate of an orbit's section point (NaN in one dimension). */
static double second_coord(const sd_orbit *o) { return o->dim > 1 ? o->u[1] : NAN; }

typedef struct {
    const void *r;   /* sd_continuation_result or sd_curve_result */
    size_t dim;
} orbit_ctx;

static void fill_branch_point(const void *ctx, size_t i, double *d, long long *iv)
{
    const orbit_ctx *x = ctx;
    const sd_continuation_result *r = x->r;
    const sd_orbit *o = &r->points[i].orbit;
    iv[0] = r->points[i].branch, iv[2] = o->period, iv[5] = o->stable, iv[9] = (long long)o->nevents;
    d[1] = o->p, d[3] = o->u[0], d[4] = second_coord(o), d[6] = o->mu_max_abs, d[7] = o->coord_min;
    d[8] = o->coord_max, d[10] = isfinite(o->approach) ? o->approach : NAN, d[11] = o->residual;
    mu_values(o, x->dim, d + 12);
}

static void fill_bifurcation(const void *ctx, size_t i, double *d, long long *iv)
{
    const sd_bifurcation *b = &((const sd_continuation_result *)((const orbit_ctx *)ctx)->r)->bifs[i];
    iv[0] = b->type, iv[2] = b->orbit.period, iv[7] = b->branch, iv[9] = b->child;
    d[1] = b->orbit.p, d[3] = b->orbit.u[0], d[4] = b->orbit.u[1];
    d[5] = b->mu_re, d[6] = b->mu_im, d[8] = b->bracket;
}

int sd_h5_write_branch(const char *dir, const sd_continuation_result *r, const char *key, const char *args,
                       const char *config_text, char *err, size_t errlen)
{
    h5file h;
    if (h5_open(&h, dir, "branch.h5", err, errlen)) return 1;
    const char *ku = sd_schema_unit(key);
    root_attrs(&h, "continue", config_text ? config_text : "", r->status == 0, r->fault);
    const char *kv[] = {"param", key, "param_unit", ku, "continue_args", args ? args : "", "fault", r->fault};
    attr_strings(&h, kv, sizeof kv / sizeof kv[0]);
    /* /branch: the multipliers as mu_re_i, mu_im_i for every state dimension. */
    size_t dim = r->npoints ? r->points[0].orbit.dim : 2;
    colspec spec[12 + 2 * SD_ORBIT_MAX_DIM] = {
        {"branch", "", "branch index (0: the starting branch)", COL_I64, -1},
        {"value", ku, "value of the continued key", COL_F64, -1},
        {"period", "forcing periods", "period n of the orbit (of the map P^n)", COL_I64, -1},
        {"x", "dimensionless", "section point, first coordinate (phase 0)", COL_F64, -1},
        {"v", "dimensionless", "section point, second coordinate", COL_F64, -1},
        {"stable", "", "1: every Floquet multiplier inside the unit circle", COL_I8, -1},
        {"mu_max_abs", "1", "largest multiplier modulus", COL_F64, -1},
        {"x_min", "dimensionless", "minimum of x along the orbit", COL_F64, -1},
        {"x_max", "dimensionless", "maximum of x along the orbit", COL_F64, -1},
        {"events", "per orbit", "events along the orbit", COL_I64, -1},
        {"approach", "guard units", "grazing test: closest approach of an unfired guard", COL_F64, -1},
        {"residual", "dimensionless", "|P^n(u) - u| at the solution", COL_F64, -1},
    };
    char names[2 * SD_ORBIT_MAX_DIM][16];
    size_t nc = 12 + mu_specs(spec + 12, names, dim);
    orbit_ctx x = {r, dim};
    fixed_table(&h, "/branch", spec, nc, r->npoints, fill_branch_point, &x);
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
    fixed_table(&h, "/bifurcations", bs, sizeof bs / sizeof bs[0], r->nbifs, fill_bifurcation, &x);
    H5Tclose(type_t);
    return h5_close(&h, !h.failed, err, errlen);
}

static void fill_curve_point(const void *ctx, size_t i, double *d, long long *iv)
{
    const orbit_ctx *x = ctx;
    const sd_curve_point *q = &((const sd_curve_result *)x->r)->points[i];
    const sd_orbit *o = &q->orbit;
    const double dv[] = {0, 0, q->p, q->p2, 0, o->u[0], second_coord(o), q->mu_re, q->mu_im, o->mu_max_abs, 0,
                         q->test, 0, q->t_graze, 0, o->coord_min, o->coord_max, o->residual};
    memcpy(d, dv, sizeof dv);
    iv[0] = q->curve, iv[1] = q->type, iv[4] = o->period, iv[10] = o->stable, iv[12] = q->guard;
    iv[14] = (long long)o->nevents;
    mu_values(o, x->dim, d + 18);
}

static void fill_codim2(const void *ctx, size_t i, double *d, long long *iv)
{
    const sd_codim2_point *s = &((const sd_curve_result *)((const orbit_ctx *)ctx)->r)->special[i];
    iv[0] = s->type, iv[1] = s->at.curve, iv[4] = s->at.orbit.period;
    d[2] = s->at.p, d[3] = s->at.p2, d[5] = s->at.orbit.u[0], d[6] = second_coord(&s->at.orbit);
    d[7] = s->bracket;
}

int sd_h5_write_curves(const char *dir, const sd_curve_result *r, const char *key, const char *key2, const char *args,
                       const char *config_text, char *err, size_t errlen)
{
    h5file h;
    if (h5_open(&h, dir, "curves.h5", err, errlen)) return 1;
    const char *ku = sd_schema_unit(key), *ku2 = sd_schema_unit(key2);
    root_attrs(&h, "continue2", config_text ? config_text : "", r->status == 0, r->fault);
    const char *kv[] = {"param", key, "param_unit", ku, "param2", key2, "param2_unit", ku2,
                        "continue2_args", args ? args : "", "fault", r->fault};
    attr_strings(&h, kv, sizeof kv / sizeof kv[0]);
    size_t dim = r->npoints ? r->points[0].orbit.dim : 2;
    hid_t type_t = enum_type(sd_bifurcation_name, 0, SD_BIF_TYPE_COUNT);
    colspec spec[18 + 2 * SD_ORBIT_MAX_DIM] = {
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
    char names[2 * SD_ORBIT_MAX_DIM][16];
    size_t nc = 18 + mu_specs(spec + 18, names, dim);
    orbit_ctx x = {r, dim};
    fixed_table(&h, "/curves", spec, nc, r->npoints, fill_curve_point, &x);
    H5Tclose(type_t);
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
    fixed_table(&h, "/codim2", cs, sizeof cs / sizeof cs[0], r->nspecial, fill_codim2, &x);
    H5Tclose(c2_t);
    return h5_close(&h, !h.failed, err, errlen);
}

/* ----- a user's family (spurdyn/family_output.h) ---------------------------------- */

static const char *unit_of(const char *const *units, size_t i)
{
    return units && units[i] && units[i][0] ? units[i] : "dimensionless";
}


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

/* The shared stats of q (family_stat_specs' columns) into d, iv. */
static void family_stat_values(const sd_family_steady_result *q, size_t nextra, double *d, long long *iv)
{
    const double dv[] = {0, q->tle, q->tle_error, 0, q->coord_min, q->coord_max, q->guard_min};
    memcpy(d, dv, sizeof dv);
    iv[0] = q->period, iv[3] = q->motion;
    for (size_t j = 0; j < nextra; ++j) d[7 + j] = q->extra[j];
}

typedef struct {
    const sd_family_sweep_result *r;
    size_t nextra, dim, *row_of; /* row_of: the row of each Poincaré point */
} family_sweep_ctx;

static void fill_family_row(const void *ctx, size_t i, double *d, long long *iv)
{
    const family_sweep_ctx *x = ctx;
    const sd_family_row *w = &x->r->rows[i];
    d[0] = w->value, iv[1] = w->direction, iv[3] = (long long)w->family;
    family_stat_values(&w->r, x->nextra, d + 4, iv + 4);
    size_t k = 4 + 7 + x->nextra;
    for (size_t j = 0; j < x->dim; ++j, ++k) d[k] = x->r->end[i * x->dim + j];
    iv[k] = (long long)w->poincare_first, iv[k + 1] = (long long)w->poincare_count;
}

static void fill_family_point(const void *ctx, size_t p, double *d, long long *iv)
{
    const family_sweep_ctx *x = ctx;
    size_t i = x->row_of[p];
    const sd_family_row *w = &x->r->rows[i];
    d[0] = w->value, iv[1] = w->direction, iv[3] = (long long)w->family, iv[4] = (long long)i;
    for (size_t j = 0; j < x->dim; ++j) d[5 + j] = x->r->poincare[p * x->dim + j];
}

int sd_h5_write_family_sweep(const sd_family *f, const sd_family_sweep_options *o, const sd_family_output_options *w,
                             const sd_family_sweep_result *r, const char *args, const char *identity, char *err,
                             size_t errlen)
{
    h5file h;
    if (h5_open(&h, w->dir, "sweep.h5", err, errlen)) return 1;
    char pn[64], tle_unit[96], names[2 + SD_FAMILY_MAX_EXTRA + SD_FAMILY_MAX_DIM][80];
    const char *vu = unit_of(w->param_units, o->param.index);
    base_attrs(&h, w->command ? w->command : "family", identity, r->status == 0, r->fault);
    const char *kv[] = {"param", sd_family_output_param_name(f, o->param.index, pn, sizeof pn), "param_unit", vu,
                        "sweep_args", args, "fault", r->fault};
    attr_strings(&h, kv, sizeof kv / sizeof kv[0]);
    hid_t dir_t = enum_type(direction_label, SD_FAMILY_UP, 2);
    hid_t mot_t = enum_type(motion_label, SD_MOTION_UNRESOLVED, 4);
    colspec spec[TABLE_MAX_COLS];
    size_t nc = 0, dim = f->dim;
    spec[nc++] = (colspec){"value", vu, "value of the swept parameter", COL_F64, -1};
    spec[nc++] = (colspec){"direction", "", "sweep direction (enum: up = 1, down = 2)", COL_I8, dir_t};
    spec[nc++] = (colspec){"impact", "", "always 0: a user system has no impact switch (the CSV's none)", COL_I8, -1};
    spec[nc++] = (colspec){"variant", "", "0: the family, i: variant i", COL_U64, -1};
    nc += family_stat_specs(f, &o->run, w, mot_t, spec + nc, names, tle_unit, sizeof tle_unit);
    /* /bifurcation: the rows of bifurcation.csv, in its order */
    colspec pts[5 + SD_FAMILY_MAX_DIM];
    char pnames[SD_FAMILY_MAX_DIM][64];
    memcpy(pts, spec, 4 * sizeof *pts);
    pts[4] = (colspec){"row", "", "index of the point's row in /rows", COL_U64, -1};
    for (size_t j = 0; j < dim; ++j) {
        const char *su = unit_of(w->state_units, j);
        char *end_name = names[2 + f->nextra + j];
        sd_family_output_state_name(f, w, j, pnames[j], sizeof pnames[j]);
        snprintf(end_name, sizeof names[0], "%s_end", pnames[j]);
        spec[nc++] = (colspec){end_name, su, "final state (the next value's start)", COL_F64, -1};
        pts[5 + j] = (colspec){pnames[j], su, "Poincaré point (state at a whole period)", COL_F64, -1};
    }
    spec[nc++] = (colspec){"poincare_first", "", "index of the row's first point in /bifurcation", COL_U64, -1};
    spec[nc++] = (colspec){"poincare_count", "", "number of the row's points in /bifurcation", COL_U64, -1};
    family_sweep_ctx x = {r, f->nextra, dim, malloc((r->npoincare ? r->npoincare : 1) * sizeof(size_t))};
    if (!x.row_of) h.failed = 1;
    fixed_table(&h, "/rows", spec, nc, r->nrows, fill_family_row, &x);
    size_t np = 0;
    for (size_t i = 0; x.row_of && i < r->nrows; ++i)
        for (size_t p = 0; p < r->rows[i].poincare_count && r->rows[i].poincare_first + p < r->npoincare; ++p)
            x.row_of[np++] = i;
    if (!h.failed) fixed_table(&h, "/bifurcation", pts, 5 + dim, np, fill_family_point, &x);
    free(x.row_of);
    H5Tclose(dir_t);
    H5Tclose(mot_t);
    return h5_close(&h, !h.failed, err, errlen);
}

typedef struct {
    const sd_family_map_result *r;
    size_t nextra;
} family_map_ctx;

static void fill_family_map_row(const void *ctx, size_t i, double *d, long long *iv)
{
    const family_map_ctx *x = ctx;
    const sd_family_map_point *p = &x->r->points[i];
    d[0] = p->x_value, d[1] = p->y_value;
    family_stat_values(&p->r, x->nextra, d + 2, iv + 2);
}

int sd_h5_write_family_map(const sd_family *f, const sd_family_map_options *o, const sd_family_output_options *w,
                           const sd_family_map_result *r, const char *args, const char *identity, char *err,
                           size_t errlen)
{
    h5file h;
    if (h5_open(&h, w->dir, "map.h5", err, errlen)) return 1;
    char xn[64], yn[64], tle_unit[96], names[2 + SD_FAMILY_MAX_EXTRA][80];
    const char *xu = unit_of(w->param_units, o->x.index), *yu = unit_of(w->param_units, o->y.index);
    int complete = r->status == 0 && r->npoints == r->total;
    base_attrs(&h, w->command ? w->command : "family", identity, complete, r->fault);
    map_attrs(&h, sd_family_output_param_name(f, o->x.index, xn, sizeof xn),
              sd_family_output_param_name(f, o->y.index, yn, sizeof yn), xu, yu, args, r->fault, r->nx, r->ny,
              r->total);
    hid_t mot_t = enum_type(motion_label, SD_MOTION_UNRESOLVED, 4);
    colspec spec[TABLE_MAX_COLS];
    size_t nc = 0;
    spec[nc++] = (colspec){"x_value", xu, "value of the x parameter (fast index)", COL_F64, -1};
    spec[nc++] = (colspec){"y_value", yu, "value of the y parameter (slow index)", COL_F64, -1};
    nc += family_stat_specs(f, &o->run, w, mot_t, spec + nc, names, tle_unit, sizeof tle_unit);
    family_map_ctx x = {r, f->nextra};
    fixed_table(&h, "/rows", spec, nc, r->npoints, fill_family_map_row, &x);
    H5Tclose(mot_t);
    return h5_close(&h, !h.failed, err, errlen);
}
