/* basins.c — basins of attraction of the gear pair (spurdyn/basins.h):
 * the checks against the configuration, and the run as an adapter over the
 * family engine's basins (spurdyn/family.h) on the configured pair as a
 * family without parameters, non-periodic attractors matched by the sign
 * of their TLE; results, resumed cells and hooks converted to the gear's.
 */
#include "spurdyn/basins.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/gear_family.h"
#include "spurdyn/pair.h"

_Static_assert(SD_FAMILY_FREE_POINTS == SD_BASINS_CHAOTIC_POINTS, "the non-periodic point count of spurdyn/basins.h");

sd_basins_options sd_basins_options_default(void)
{
    return (sd_basins_options){0};
}

#define ARG_FAIL(...) do { snprintf(err, errlen, __VA_ARGS__); return SD_BASINS_ERR_ARG; } while (0)

static int check_range(double a, double b, long n, const char *opt, char *err, size_t errlen)
{
    if (!isfinite(a) || !isfinite(b)) ARG_FAIL("%s: A or B not finite (allowed: A:B:N with real A, B)", opt);
    if (n < 1 || n > 100000) ARG_FAIL("%s: N = %ld (allowed: integer in [1, 100000])", opt, n);
    if (n == 1 && a != b) ARG_FAIL("%s: N = 1 with A != B (allowed: A == B for N = 1, or N >= 2)", opt);
    if (n >= 2 && a == b) ARG_FAIL("%s: A == B with N = %ld (allowed: A != B for N >= 2)", opt, n);
    return 0;
}

int sd_basins_check(const sd_config *c, const sd_basins_options *o, char *err, size_t errlen)
{
    if (err && errlen) err[0] = '\0';
    if (check_range(o->x0_from, o->x0_to, o->x0_points, "--x0", err, errlen) ||
        check_range(o->v0_from, o->v0_to, o->v0_points, "--v0", err, errlen))
        return SD_BASINS_ERR_ARG;
    if ((double)o->x0_points * (double)o->v0_points > 1e8)
        ARG_FAIL("--x0/--v0: %ld x %ld cells (allowed: at most 100000000 in all)", o->x0_points, o->v0_points);
    if (o->threads < 0) ARG_FAIL("--threads %d: negative (allowed: integer >= 1, 0 for all cores)", o->threads);
    char why[1024];
    sd_pair *p = sd_pair_from_config(c, why, sizeof why);
    if (!p) ARG_FAIL("%s", why);
    int compliant = sd_gear_model_params(sd_pair_get_model(p))->boundary == SD_BOUNDARY_COMPLIANT;
    sd_pair_free(p);
    /* A non-periodic attractor is classified by its TLE. */
    if (compliant)
        ARG_FAIL("impact.boundary = compliant: basins classifies attractors by their Lyapunov exponent, which has no "
                 "tangent dynamics for compliant impacts (allowed: impact.boundary = instantaneous)");
    return 0;
}

/* ----- the basins over the family engine ---------------------------------------- */

static int hook_cell(void *ctx, size_t i, const sd_family_cell_state *q)
{
    const sd_basins_options *o = ctx;
    sd_basins_cell_state st = {q->period, q->tle, {q->box[0], q->box[1], q->box[2], q->box[3]}, q->npts, q->pts};
    return o->on_cell(o->hook_ctx, i, &st);
}

static int hook_stop(void *ctx)
{
    const sd_basins_options *o = ctx;
    return o->should_stop(o->hook_ctx);
}

void sd_basins_result_free(sd_basins_result *r)
{
    if (!r) return;
    free(r->cells);
    free(r->attractors);
    free(r->points);
    free(r);
}

/* The gear's result from the family engine's. */
static sd_basins_result *gear_result(const sd_family_basins_result *fr)
{
    sd_basins_result *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    r->cells = calloc(fr->ncells ? fr->ncells : 1, sizeof *r->cells);
    r->attractors = calloc(fr->nattractors ? fr->nattractors : 1, sizeof *r->attractors);
    r->points = malloc(2 * (fr->npoints ? fr->npoints : 1) * sizeof *r->points);
    if (!r->cells || !r->attractors || !r->points) {
        sd_basins_result_free(r);
        return NULL;
    }
    for (size_t i = 0; i < fr->ncells; ++i)
        r->cells[i] = (sd_basins_cell){fr->cells[i].x0, fr->cells[i].y0, fr->cells[i].attractor, fr->cells[i].period};
    for (size_t a = 0; a < fr->nattractors; ++a) {
        const sd_family_attractor *t = &fr->attractors[a];
        sd_basins_attractor *q = &r->attractors[a];
        *q = (sd_basins_attractor){.period = t->period,
                                   .tle = t->tle,
                                   .chaotic = t->period == 0 && t->tle > 0.0,
                                   .first_cell = t->first_cell,
                                   .cells = t->cells,
                                   .point_first = t->point_first,
                                   .point_count = t->point_count};
        memcpy(q->box, fr->boxes + 4 * a, sizeof q->box);
    }
    if (fr->npoints) memcpy(r->points, fr->points, 2 * fr->npoints * sizeof *r->points);
    r->ncells = fr->ncells;
    r->nx = fr->nx;
    r->nv = fr->ny;
    r->total = fr->total;
    r->nattractors = fr->nattractors;
    r->npoints = fr->npoints;
    r->status = fr->status;
    snprintf(r->fault, sizeof r->fault, "%s", fr->fault);
    return r;
}

int sd_basins_run(const sd_config *c, const sd_basins_options *o, sd_basins_result **out, char *err,
                  size_t errlen)
{
    *out = NULL;
    int rc = sd_basins_check(c, o, err, errlen);
    if (rc) return rc;
    size_t total = (size_t)o->x0_points * (size_t)o->v0_points;
    int as_configured = -1;
    sd_gear_family *gf = NULL;
    sd_family_cell_state *resume = NULL;
    sd_family_basins_result *fr = NULL;
    rc = sd_gear_variants(c, NULL, 0, &as_configured, 1, &gf, err, errlen);
    if (!rc && o->resume_done) {
        if (!(resume = calloc(total, sizeof *resume))) rc = SD_BASINS_ERR_NOMEM, snprintf(err, errlen, "out of memory");
        for (size_t i = 0; resume && i < total; ++i)
            if (o->resume_done[i]) {
                const sd_basins_cell_state *q = &o->resume_cells[i];
                resume[i] = (sd_family_cell_state){q->period, SD_MOTION_UNRESOLVED, q->tle, q->box, q->npts, q->pts};
            }
    }
    if (!rc) {
        static const char *const names[2] = {"x0", "v0"};
        sd_family_basins_options fo = sd_family_basins_options_default();
        double none = 0.0, y0[2] = {0.0, 0.0};
        fo.x = (sd_family_axis){0, o->x0_from, o->x0_to, o->x0_points};
        fo.y = (sd_family_axis){1, o->v0_from, o->v0_to, o->v0_points};
        fo.param = &none;
        fo.y0 = y0;
        fo.run = sd_gear_run_options(c);
        fo.run.tle = 2;          /* a non-periodic attractor is classified by its TLE */
        fo.run.dense_checks = 0; /* no samples: Poincaré points and events only */
        fo.threads = o->threads;
        fo.on_progress = o->on_progress;
        fo.ctx = o->ctx;
        fo.match = SD_FAMILY_MATCH_TLE_SIGN;
        fo.axis_names = names;
        fo.resume_done = o->resume_done;
        fo.resume_cells = resume;
        fo.on_cell = o->on_cell ? hook_cell : NULL;
        fo.should_stop = o->should_stop ? hook_stop : NULL;
        fo.hook_ctx = (void *)o;
        fo.source = o->source;
        rc = sd_family_basins_run(sd_gear_family_simulated(gf), &fo, &fr, err, errlen);
    }
    if (fr && !(*out = gear_result(fr))) {
        rc = SD_BASINS_ERR_NOMEM;
        snprintf(err, errlen, "out of memory");
    }
    sd_family_basins_result_free(fr);
    free(resume);
    sd_gear_family_free(gf);
    return rc;
}
