/* sweep.c — bifurcation sweeps of the gear pair (spurdyn/sweep.h): the
 * checks against the configuration, and the run as an adapter over the
 * family engine's sweep (spurdyn/family.h) — one gear family per impact
 * setting (spurdyn/gear_family.h: the pair built once, model keys set in
 * place), its rows converted to the gear's; plus the value grid and
 * formatting every analysis shares.
 */
#include "spurdyn/sweep.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/gear_family.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/simulate.h"

sd_sweep_options sd_sweep_options_default(void) { return (sd_sweep_options){.directions = SD_SWEEP_UP}; }

/* ----- configuration copies ---------------------------------------------- */

static int set_value(sd_config *c, const char *param, double v, char *err, size_t errlen)
{
    char a[160];
    snprintf(a, sizeof a, "%s=%.17g", param, v);
    return sd_config_set(c, a, err, errlen);
}

/* ----- checks ------------------------------------------------------------- */

static int impact_settings(int impact, int *set)
{
    int n = 0;
    if (impact == 0) set[n++] = -1;
    if (impact & SD_SWEEP_IMPACT_ON) set[n++] = 1;
    if (impact & SD_SWEEP_IMPACT_OFF) set[n++] = 0;
    return n;
}

#define ARG_FAIL(...) do { snprintf(err, errlen, __VA_ARGS__); return SD_SWEEP_ERR_ARG; } while (0)

/* The checks that build nothing: the key, the option values, the ends
 * within the key's bounds. */
static int check_options(const sd_config *c, const sd_sweep_options *o, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (!o->param || !o->param[0])
        ARG_FAIL("--param: missing (allowed: a real-valued section.key, e.g. model.omega)");
    const sd_config_key *k = sd_schema_find(o->param);
    if (!k)
        ARG_FAIL("--param %s: unknown key (allowed: a real-valued section.key, see 'spurdyn config --dump')", o->param);
    if (k->type != SD_CFG_DOUBLE)
        ARG_FAIL("--param %s: not a real-valued key (allowed: keys of type real, e.g. model.omega, model.load)",
                 o->param);
    if (!strcmp(k->section, "initial"))
        ARG_FAIL("--param %s: the start state is set by continuation (allowed: any real-valued key outside [initial])",
                 o->param);
    if (!isfinite(o->from)) ARG_FAIL("--from: not a finite number (allowed: real)");
    if (!isfinite(o->to)) ARG_FAIL("--to: not a finite number (allowed: real)");
    if (o->from == o->to) ARG_FAIL("--from/--to: both %.17g (allowed: from != to)", o->from);
    if (o->points < 2) ARG_FAIL("--points %ld: too few (allowed: integer >= 2)", o->points);
    if (o->points > 100000000) ARG_FAIL("--points %ld: too many (allowed: integer in [2, 100000000])", o->points);
    if (o->directions < 1 || o->directions > 3) ARG_FAIL("--direction: invalid (allowed: up|down|both)");
    if (o->impact < 0 || o->impact > 3) ARG_FAIL("--impact: invalid (allowed: on|off|both)");
    if (o->threads < 0) ARG_FAIL("--threads %d: negative (allowed: integer >= 1, 0 for all cores)", o->threads);
    if (o->chunks < 0 || o->chunks > o->points)
        ARG_FAIL("--chunks %ld: invalid (allowed: integer in [1, --points = %ld], 0 or 1 for none)", o->chunks, o->points);
    if (o->overlap < 0 || o->overlap >= o->points)
        ARG_FAIL("--overlap %ld: invalid (allowed: integer in [0, --points - 1 = %ld])", o->overlap, o->points - 1);
    if (o->tle && sd_config_get_enum(c, "impact.boundary") == SD_BOUNDARY_COMPLIANT) ARG_FAIL("--tle: impact.boundary = compliant has no tangent dynamics (allowed: --tle with impact.boundary = instantaneous)");
    return 0;
}

/* The pair buildable at both ends for each impact setting. given: NULL, or
 * the pair of each setting built from c (the sweep's families), from which
 * a model key's end values are derived without building (for any other
 * key each end is built, as without it). */
static int check_ends(const sd_config *c, const sd_sweep_options *o, const sd_pair *const *given, char *err,
                      size_t errlen)
{
    char why[1024];
    sd_config *d = sd_config_copy(c);
    if (!d) ARG_FAIL("out of memory");
    int settings[2], ns = impact_settings(o->impact, settings);
    int rc = 0;
    /* A key of the model's parameters needs the pair built at one end only
     * (the family, too, derives the other values' models from one pair). */
    sd_pair *first[2] = {NULL, NULL};
    for (int e = 0; e < 2 && !rc; ++e) {
        double v = e ? o->to : o->from;
        const char *opt = e ? "--to" : "--from";
        if (set_value(d, o->param, v, why, sizeof why)) {
            /* "--set model.omega=0: out of range ..." -> "--from 0: model.omega=0: ..." */
            snprintf(err, errlen, "%s %.17g: %s", opt, v, strncmp(why, "--set ", 6) ? why : why + 6);
            rc = SD_SWEEP_ERR_ARG;
            break;
        }
        for (int s = 0; s < ns && !rc; ++s) {
            if (settings[s] >= 0 && sd_config_set(d, settings[s] ? "impact.enabled=true" : "impact.enabled=false",
                                                  why, sizeof why)) {
                snprintf(err, errlen, "%s", why);
                rc = SD_SWEEP_ERR_ARG;
                break;
            }
            int fast = 0;
            const sd_pair *from = given ? given[s] : first[s];
            sd_gear_model *m = from ? sd_gear_model_at_key(d, from, o->param, v, &fast, why, sizeof why) : NULL;
            sd_pair *p = fast ? NULL : sd_pair_from_config(d, why, sizeof why);
            if (fast ? !m : !p) {
                snprintf(err, errlen, "%s %.17g: %s", opt, v, why);
                rc = SD_SWEEP_ERR_ARG;
            }
            sd_gear_model_free(m);
            if (!e) first[s] = p;
            else sd_pair_free(p);
        }
    }
    sd_pair_free(first[0]);
    sd_pair_free(first[1]);
    sd_config_free(d);
    return rc;
}

int sd_sweep_check(const sd_config *c, const sd_sweep_options *o, char *err, size_t errlen)
{
    int rc = check_options(c, o, err, errlen);
    return rc ? rc : check_ends(c, o, NULL, err, errlen);
}

/* ----- the sweep over the family engine -------------------------------------- */

void sd_sweep_result_free(sd_sweep_result *r)
{
    if (!r) return;
    free(r->rows);
    free(r->poincare);
    sd_pair_free(r->pair);
    free(r);
}

static void gear_row(const sd_family_row *w, const double *end, int points_only, sd_sweep_row *r)
{
    const double *e = w->r.extra;
    double sampled = points_only ? NAN : 1.0; /* the columns the uniform samples give */
    *r = (sd_sweep_row){.value = w->value,
                        .direction = w->direction,
                        .impact = e[SD_GEAR_COL_IMPACT] != 0.0,
                        .period = w->r.period,
                        .tle = w->r.tle,
                        .tle_error = w->r.tle_error,
                        .motion = (int)w->r.motion,
                        .x_min = sampled * w->r.coord_min,
                        .x_max = sampled * w->r.coord_max,
                        .x_rms = sampled * e[SD_GEAR_COL_X_RMS],
                        .F_max = sampled * e[SD_GEAR_COL_F_MAX],
                        .disengaged_fraction = e[SD_GEAR_COL_DISENGAGED],
                        .back_contact = e[SD_GEAR_COL_BACK_CONTACT] != 0.0,
                        .x_end = end[0],
                        .v_end = end[1],
                        .poincare_first = w->poincare_first,
                        .poincare_count = w->poincare_count};
}

static void family_row(const sd_sweep_row *r, size_t fam, sd_family_row *w)
{
    memset(w, 0, sizeof *w);
    w->value = r->value;
    w->direction = r->direction;
    w->family = fam;
    w->r.period = r->period;
    w->r.tle = r->tle;
    w->r.tle_error = r->tle_error;
    w->r.motion = (sd_motion)r->motion;
    w->r.coord_min = r->x_min;
    w->r.coord_max = r->x_max;
    w->r.guard_min = NAN;
    w->r.npoincare = (long)r->poincare_count;
    w->r.extra[SD_GEAR_COL_X_RMS] = r->x_rms;
    w->r.extra[SD_GEAR_COL_F_MAX] = r->F_max;
    w->r.extra[SD_GEAR_COL_DISENGAGED] = r->disengaged_fraction;
    w->r.extra[SD_GEAR_COL_BACK_CONTACT] = r->back_contact;
    w->r.extra[SD_GEAR_COL_IMPACT] = r->impact;
    w->poincare_first = r->poincare_first;
    w->poincare_count = r->poincare_count;
}

static int hook_value(void *ctx, size_t unit, size_t k, const sd_family_row *w, const double *poincare,
                      const double *end)
{
    const sd_sweep_options *o = ctx;
    sd_sweep_row r;
    gear_row(w, end, o->points_only, &r);
    return o->on_value(o->hook_ctx, unit, k, &r, poincare);
}

static int hook_stop(void *ctx)
{
    const sd_sweep_options *o = ctx;
    return o->should_stop(o->hook_ctx);
}

int sd_sweep_run(const sd_config *c, const sd_sweep_options *o, sd_sweep_result **out, char *err, size_t errlen)
{
    *out = NULL;
    int rc = check_options(c, o, err, errlen);
    if (rc) return rc;
    int settings[2], ns = impact_settings(o->impact, settings);
    sd_gear_family *gf[2];
    const sd_family *variants[1];
    const char *labels[2];
    sd_family_sweep_result *resume = NULL;
    sd_family_sweep_result *fr = NULL;
    /* The families' pairs serve the check of the ends (a model key's ends
     * need no pair of their own); when they cannot be built, the check's
     * message about the ends comes first, as from sd_sweep_check. */
    rc = sd_gear_variants(c, &o->param, 1, settings, ns, gf, err, errlen);
    if (rc) {
        int rc_ends = check_ends(c, o, NULL, err, errlen);
        if (rc_ends) rc = rc_ends;
    } else {
        const sd_pair *pairs[2] = {sd_gear_family_pair(gf[0]), ns > 1 ? sd_gear_family_pair(gf[1]) : NULL};
        rc = check_ends(c, o, pairs, err, errlen);
    }
    for (int i = 0; !rc && i < ns; ++i) labels[i] = sd_gear_impact_label(settings[i]);
    if (!rc && ns > 1) variants[0] = sd_gear_family_simulated(gf[1]);
    if (!rc && o->resume) {
        const sd_sweep_result *res = o->resume;
        resume = calloc(1, sizeof *resume);
        if (resume) resume->rows = calloc(res->nrows ? res->nrows : 1, sizeof *resume->rows);
        if (resume) resume->end = malloc(2 * (res->nrows ? res->nrows : 1) * sizeof *resume->end);
        if (!resume || !resume->rows || !resume->end) {
            rc = SD_SWEEP_ERR_NOMEM;
            snprintf(err, errlen, "out of memory");
        }
        for (size_t j = 0; !rc && j < res->nrows; ++j) {
            const sd_sweep_row *w = &res->rows[j];
            size_t fam = SIZE_MAX; /* a row of an impact setting this sweep does not run: not resumed */
            for (int i = 0; i < ns; ++i)
                if (settings[i] < 0 || w->impact == settings[i]) fam = (size_t)i;
            family_row(w, fam, &resume->rows[j]);
            resume->end[2 * j] = w->x_end;
            resume->end[2 * j + 1] = w->v_end;
        }
        if (!rc) {
            resume->dim = 2;
            resume->nrows = res->nrows;
            resume->poincare = res->poincare; /* only read */
            resume->npoincare = res->npoincare;
        }
    }
    if (!rc) {
        sd_family_sweep_options fo = sd_family_sweep_options_default();
        double base = o->from, y0[2] = {sd_config_get_double(c, "initial.x"), sd_config_get_double(c, "initial.v")};
        fo.param = (sd_family_axis){0, o->from, o->to, o->points};
        fo.directions = o->directions;
        fo.base = &base;
        fo.y0 = y0;
        fo.run = sd_gear_run_options(c);
        fo.run.tle = o->tle ? 1 : 0;
        if (o->points_only) fo.run.dense_checks = 0; /* sd_gear_family: no uniform samples */
        fo.threads = o->threads;
        fo.on_progress = o->on_progress;
        fo.ctx = o->ctx;
        fo.variants = variants;
        fo.nvariants = (size_t)ns - 1;
        fo.labels = labels;
        fo.chunks = o->chunks;
        fo.overlap = o->overlap;
        fo.resume = resume;
        fo.on_value = o->on_value ? hook_value : NULL;
        fo.should_stop = o->should_stop ? hook_stop : NULL;
        fo.hook_ctx = (void *)o;
        fo.source = o->source;
        rc = sd_family_sweep_run(sd_gear_family_simulated(gf[0]), &fo, &fr, err, errlen);
    }
    if (fr) {
        sd_sweep_result *r = calloc(1, sizeof *r);
        if (r) r->rows = malloc((fr->nrows ? fr->nrows : 1) * sizeof *r->rows);
        if (!r || !r->rows) {
            sd_sweep_result_free(r);
            rc = SD_SWEEP_ERR_NOMEM;
            snprintf(err, errlen, "out of memory");
        } else {
            for (size_t j = 0; j < fr->nrows; ++j) gear_row(&fr->rows[j], fr->end + 2 * j, o->points_only, &r->rows[j]);
            r->nrows = fr->nrows;
            r->poincare = fr->poincare; /* dim 2: (x, v) interleaved, the layout of sd_sweep_result */
            fr->poincare = NULL;
            r->npoincare = fr->npoincare;
            r->segments = fr->segments;
            r->values_total = fr->values_total;
            r->status = fr->status;
            snprintf(r->fault, sizeof r->fault, "%s", fr->fault);
            r->pair = sd_gear_family_take_pair(gf[0]);
            *out = r;
        }
    }
    sd_family_sweep_result_free(fr);
    if (resume) resume->poincare = NULL;
    sd_family_sweep_result_free(resume);
    for (int i = 0; i < ns; ++i) sd_gear_family_free(gf[i]);
    return rc;
}
