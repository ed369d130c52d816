/* map.c — two-parameter maps of the gear pair (spurdyn/map.h): the checks
 * against the configuration, and the run as an adapter over the family
 * engine's map (spurdyn/family.h) through the gear family
 * (spurdyn/gear_family.h), its points converted to the gear's.
 */
#include "spurdyn/map.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/gear_family.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/sweep.h"

/* ----- checks -------------------------------------------------------------- */

sd_map_options sd_map_options_default(void)
{
    return (sd_map_options){.impact = -1};
}

#define ARG_FAIL(...) do { snprintf(err, errlen, __VA_ARGS__); return SD_MAP_ERR_ARG; } while (0)

static int check_axis(const sd_map_axis *a, const char *opt, char *err, size_t errlen)
{
    if (!a->key || !a->key[0]) ARG_FAIL("%s: missing (allowed: KEY:A:B:N with a real-valued section.key)", opt);
    const sd_config_key *k = sd_schema_find(a->key);
    if (!k)
        ARG_FAIL("%s %s: unknown key (allowed: a real-valued section.key, see 'spurdyn config --dump')", opt, a->key);
    if (k->type != SD_CFG_DOUBLE)
        ARG_FAIL("%s %s: not a real-valued key (allowed: keys of type real, e.g. model.omega, model.load)", opt,
                 a->key);
    if (!isfinite(a->from) || !isfinite(a->to)) ARG_FAIL("%s %s: A or B not finite (allowed: real)", opt, a->key);
    if (a->points < 1 || a->points > 100000)
        ARG_FAIL("%s %s: N = %ld (allowed: integer in [1, 100000])", opt, a->key, a->points);
    if (a->points == 1 && a->from != a->to)
        ARG_FAIL("%s %s: N = 1 with A != B (allowed: A == B for N = 1, or N >= 2)", opt, a->key);
    if (a->points >= 2 && a->from == a->to)
        ARG_FAIL("%s %s: A == B with N = %ld (allowed: A != B for N >= 2)", opt, a->key, a->points);
    return 0;
}

int sd_map_check(const sd_config *c, const sd_map_options *o, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (check_axis(&o->x, "--x", err, errlen) || check_axis(&o->y, "--y", err, errlen)) return SD_MAP_ERR_ARG;
    if (!strcmp(o->x.key, o->y.key)) ARG_FAIL("--y %s: the same key as --x (allowed: two different keys)", o->y.key);
    if ((double)o->x.points * (double)o->y.points > 1e8)
        ARG_FAIL("--x/--y: %ld x %ld points (allowed: at most 100000000 in all)", o->x.points, o->y.points);
    if (o->impact < -1 || o->impact > 1) ARG_FAIL("--impact: invalid (allowed: on|off)");
    if (o->threads < 0) ARG_FAIL("--threads %d: negative (allowed: integer >= 1, 0 for all cores)", o->threads);
    if (o->tle && sd_config_get_enum(c, "impact.boundary") == SD_BOUNDARY_COMPLIANT) ARG_FAIL("--tle: impact.boundary = compliant has no tangent dynamics (allowed: --tle with impact.boundary = instantaneous)");

    char why[1024];
    sd_config *d = sd_config_copy(c);
    if (!d) ARG_FAIL("out of memory");
    if (o->impact >= 0 &&
        sd_config_set(d, o->impact ? "impact.enabled=true" : "impact.enabled=false", why, sizeof why)) {
        sd_config_free(d);
        ARG_FAIL("%s", why);
    }
    const sd_map_axis *axis[2] = {&o->x, &o->y};
    int rc = 0;
    for (int corner = 0; corner < 4 && !rc; ++corner) {
        double at[2] = {corner & 1 ? o->x.to : o->x.from, corner & 2 ? o->y.to : o->y.from};
        for (int j = 0; j < 2 && !rc; ++j) {
            char a[160];
            snprintf(a, sizeof a, "%s=%.17g", axis[j]->key, at[j]);
            if (sd_config_set(d, a, why, sizeof why)) {
                /* "--set model.omega=0: out of range ..." -> "--x model.omega 0: model.omega=0: ..." */
                char vb[40];
                snprintf(err, errlen, "%s %s %s: %s", j ? "--y" : "--x", axis[j]->key,
                         sd_sweep_format(at[j], vb, sizeof vb), strncmp(why, "--set ", 6) ? why : why + 6);
                rc = SD_MAP_ERR_ARG;
            }
        }
        sd_pair *p = rc ? NULL : sd_pair_from_config(d, why, sizeof why);
        if (!rc && !p) {
            char xb[40], yb[40];
            snprintf(err, errlen, "--x/--y %s = %s, %s = %s: %s", o->x.key, sd_sweep_format(at[0], xb, sizeof xb),
                     o->y.key, sd_sweep_format(at[1], yb, sizeof yb), why);
            rc = SD_MAP_ERR_ARG;
        }
        sd_pair_free(p);
    }
    sd_config_free(d);
    return rc;
}

/* ----- the map over the family engine ------------------------------------------ */

static void gear_point(const sd_family_map_point *q, int points_only, sd_map_point *r)
{
    const double *e = q->r.extra;
    double sampled = points_only ? NAN : 1.0; /* the columns the uniform samples give */
    *r = (sd_map_point){.x_value = q->x_value,
                        .y_value = q->y_value,
                        .period = q->r.period,
                        .tle = q->r.tle,
                        .tle_error = q->r.tle_error,
                        .motion = (int)q->r.motion,
                        .x_min = sampled * q->r.coord_min,
                        .x_max = sampled * q->r.coord_max,
                        .disengaged_fraction = e[SD_GEAR_COL_DISENGAGED],
                        .back_contact = e[SD_GEAR_COL_BACK_CONTACT] != 0.0,
                        .impact = e[SD_GEAR_COL_IMPACT] != 0.0};
}

static void family_point(const sd_map_point *r, sd_family_map_point *q)
{
    *q = (sd_family_map_point){.x_value = r->x_value, .y_value = r->y_value};
    q->r.period = r->period;
    q->r.tle = r->tle;
    q->r.tle_error = r->tle_error;
    q->r.motion = (sd_motion)r->motion;
    q->r.coord_min = r->x_min;
    q->r.coord_max = r->x_max;
    q->r.guard_min = NAN;
    q->r.extra[SD_GEAR_COL_DISENGAGED] = r->disengaged_fraction;
    q->r.extra[SD_GEAR_COL_BACK_CONTACT] = r->back_contact;
    q->r.extra[SD_GEAR_COL_IMPACT] = r->impact;
}

static int hook_point(void *ctx, size_t i, const sd_family_map_point *q)
{
    const sd_map_options *o = ctx;
    sd_map_point r;
    gear_point(q, o->points_only, &r);
    return o->on_point(o->hook_ctx, i, &r);
}

static int hook_stop(void *ctx)
{
    const sd_map_options *o = ctx;
    return o->should_stop(o->hook_ctx);
}

void sd_map_result_free(sd_map_result *r)
{
    if (!r) return;
    free(r->points);
    free(r);
}

int sd_map_run(const sd_config *c, const sd_map_options *o, sd_map_result **out, char *err, size_t errlen)
{
    *out = NULL;
    int rc = sd_map_check(c, o, err, errlen);
    if (rc) return rc;
    size_t total = (size_t)o->x.points * (size_t)o->y.points;
    const char *keys[2] = {o->x.key, o->y.key};
    sd_gear_family *gf = NULL;
    sd_family_map_point *resume = NULL;
    sd_family_map_result *fr = NULL;
    rc = sd_gear_variants(c, keys, 2, &o->impact, 1, &gf, err, errlen);
    if (!rc && o->resume_done) {
        if (!(resume = calloc(total, sizeof *resume))) rc = SD_MAP_ERR_NOMEM, snprintf(err, errlen, "out of memory");
        for (size_t i = 0; resume && i < total; ++i)
            if (o->resume_done[i]) family_point(&o->resume_points[i], &resume[i]);
    }
    if (!rc) {
        sd_family_map_options fo = sd_family_map_options_default();
        double base[2] = {o->x.from, o->y.from};
        double y0[2] = {sd_config_get_double(c, "initial.x"), sd_config_get_double(c, "initial.v")};
        fo.x = (sd_family_axis){0, o->x.from, o->x.to, o->x.points};
        fo.y = (sd_family_axis){1, o->y.from, o->y.to, o->y.points};
        fo.base = base;
        fo.y0 = y0;
        fo.run = sd_gear_run_options(c);
        fo.run.tle = o->tle ? 1 : 0;
        if (o->points_only) fo.run.dense_checks = 0; /* sd_gear_family: no uniform samples */
        fo.threads = o->threads;
        fo.on_progress = o->on_progress;
        fo.ctx = o->ctx;
        fo.label = sd_gear_impact_label(o->impact);
        fo.resume_done = o->resume_done;
        fo.resume_points = resume;
        fo.on_point = o->on_point ? hook_point : NULL;
        fo.should_stop = o->should_stop ? hook_stop : NULL;
        fo.hook_ctx = (void *)o;
        fo.source = o->source;
        rc = sd_family_map_run(sd_gear_family_simulated(gf), &fo, &fr, err, errlen);
    }
    if (fr) {
        sd_map_result *r = calloc(1, sizeof *r);
        if (r) r->points = calloc(fr->npoints ? fr->npoints : 1, sizeof *r->points);
        if (!r || !r->points) {
            sd_map_result_free(r);
            rc = SD_MAP_ERR_NOMEM;
            snprintf(err, errlen, "out of memory");
        } else {
            for (size_t i = 0; i < fr->npoints; ++i) gear_point(&fr->points[i], o->points_only, &r->points[i]);
            r->npoints = fr->npoints;
            r->nx = fr->nx;
            r->ny = fr->ny;
            r->total = fr->total;
            r->status = fr->status;
            snprintf(r->fault, sizeof r->fault, "%s", fr->fault);
            *out = r;
        }
    }
    sd_family_map_result_free(fr);
    free(resume);
    sd_gear_family_free(gf);
    return rc;
}
