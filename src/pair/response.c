/* response.c — response curves of the gear pair (spurdyn/response.h): the
 * family engine's sweep (spurdyn/family.h) over the gear family with the
 * pair rebuilt per value (its physical columns follow the value); the
 * amplitude statistics are the gear family's columns.
 */
#include "spurdyn/response.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "spurdyn/gear_family.h"

sd_response_options sd_response_options_default(void)
{
    return (sd_response_options){.directions = SD_SWEEP_UP};
}

/* The response's options are a sweep's: the sweep's checks apply. */
int sd_response_check(const sd_config *c, const sd_response_options *o, char *err, size_t errlen)
{
    sd_sweep_options s = sd_sweep_options_default();
    s.param = o->param;
    s.from = o->from;
    s.to = o->to;
    s.points = o->points;
    s.directions = o->directions;
    s.impact = o->impact;
    s.threads = o->threads;
    return sd_sweep_check(c, &s, err, errlen) ? SD_RESPONSE_ERR_ARG : SD_RESPONSE_OK;
}

/* ----- the response over the family engine ------------------------------------ */

void sd_response_result_free(sd_response_result *r)
{
    if (!r) return;
    free(r->rows);
    free(r);
}

static void response_row(const sd_family_row *w, const double *end, sd_response_row *r)
{
    const double *e = w->r.extra;
    *r = (sd_response_row){.value = w->value,
                           .direction = w->direction,
                           .impact = e[SD_GEAR_COL_IMPACT] != 0.0,
                           .period = w->r.period,
                           .x_mean = e[SD_GEAR_COL_X_MEAN],
                           .x_rms = e[SD_GEAR_COL_X_RMS_WINDOW],
                           .x_peak = e[SD_GEAR_COL_X_PEAK],
                           .F_rms = e[SD_GEAR_COL_F_RMS],
                           .F_peak = e[SD_GEAR_COL_F_PEAK],
                           .F_mean = e[SD_GEAR_COL_F_MEAN],
                           .F_impact_peak = e[SD_GEAR_COL_F_IMPACT_PEAK],
                           .dte_rms = e[SD_GEAR_COL_DTE_RMS],
                           .force_scale = e[SD_GEAR_COL_FORCE_SCALE],
                           .speed_rpm = e[SD_GEAR_COL_SPEED_RPM],
                           .mesh_frequency_hz = e[SD_GEAR_COL_MESH_HZ],
                           .x_end = end[0],
                           .v_end = end[1]};
    r->dynamic_factor = r->F_mean > 0.0 ? r->F_peak / r->F_mean : NAN;
    r->dte_rms_m = r->dte_rms * e[SD_GEAR_COL_LENGTH];
}

int sd_response_run(const sd_config *c, const sd_response_options *o, sd_response_result **out, char *err,
                    size_t errlen)
{
    *out = NULL;
    int rc = sd_response_check(c, o, err, errlen);
    if (rc) return rc;
    int settings[2], ns = 0;
    if (o->impact == 0) settings[ns++] = -1;
    if (o->impact & SD_SWEEP_IMPACT_ON) settings[ns++] = 1;
    if (o->impact & SD_SWEEP_IMPACT_OFF) settings[ns++] = 0;
    sd_gear_family *gf[2];
    const sd_family *variants[1];
    const char *labels[2];
    sd_family_sweep_result *fr = NULL;
    rc = sd_gear_variants(c, &o->param, 1, settings, ns, gf, err, errlen);
    for (int i = 0; !rc && i < ns; ++i) {
        /* the physical columns follow the value: the pair of each value */
        sd_gear_family_rebuild_always(gf[i]);
        labels[i] = sd_gear_impact_label(settings[i]);
    }
    if (!rc && ns > 1) variants[0] = sd_gear_family_simulated(gf[1]);
    if (!rc) {
        sd_family_sweep_options fo = sd_family_sweep_options_default();
        double base = o->from, y0[2] = {sd_config_get_double(c, "initial.x"), sd_config_get_double(c, "initial.v")};
        fo.param = (sd_family_axis){0, o->from, o->to, o->points};
        fo.directions = o->directions;
        fo.base = &base;
        fo.y0 = y0;
        fo.run = sd_gear_run_options(c);
        fo.threads = o->threads;
        fo.on_progress = o->on_progress;
        fo.ctx = o->ctx;
        fo.variants = variants;
        fo.nvariants = (size_t)ns - 1;
        fo.labels = labels;
        rc = sd_family_sweep_run(sd_gear_family_simulated(gf[0]), &fo, &fr, err, errlen);
    }
    if (fr) {
        sd_response_result *r = calloc(1, sizeof *r);
        if (r) r->rows = malloc((fr->nrows ? fr->nrows : 1) * sizeof *r->rows);
        if (!r || !r->rows) {
            sd_response_result_free(r);
            rc = SD_RESPONSE_ERR_NOMEM;
            snprintf(err, errlen, "out of memory");
        } else {
            for (size_t j = 0; j < fr->nrows; ++j) response_row(&fr->rows[j], fr->end + 2 * j, &r->rows[j]);
            r->nrows = fr->nrows;
            r->segments = fr->segments;
            r->values_total = fr->values_total;
            r->status = fr->status;
            snprintf(r->fault, sizeof r->fault, "%s", fr->fault);
            *out = r;
        }
    }
    sd_family_sweep_result_free(fr);
    for (int i = 0; i < ns; ++i) sd_gear_family_free(gf[i]);
    return rc;
}
