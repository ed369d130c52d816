/* simulate_output.c — one simulation written to a directory in the format
 * of `spurdyn simulate` (spurdyn/simulate_output.h): streamed time series,
 * Poincaré points and events, then the spectrum, summary.json and the
 * effective config.ini, all atomic and with provenance. */
#include "spurdyn/simulate_output.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "spurdyn/output.h"
#include "spurdyn/pair_output.h"
#include "spurdyn/version.h"

#include "../util/fmt_g.h"

typedef struct {
    FILE *ts, *pc, *ev, *im;
    double omega, mesh_phase;
    double t_scale, length_um, force_N; /* 1/omega_n [s], D_c [um], k_mean D_c [N] */
    /* Means over the samples, the last one (the window's end) left out as
     * in response.c: whole mesh periods. */
    int pending;
    double px, pF;
    long n;
    double mx, m2x, mF;
    long nimpacts;
    size_t nspec;
    double step;
    double *ax, *aF;
    const sd_simout_options *o;
} sinks;

/* "v0,v1,...," of n values with prec digits (%.Ng) at p; returns the end. */
static char *put_values(char *p, const double *v, size_t n, int prec)
{
    for (size_t i = 0; i < n; ++i) {
        p += sd_fmt_g(p, v[i], prec);
        *p++ = ',';
    }
    return p;
}

/* The line ending at p (its last ',' becomes the newline) to f. */
static void put_line(FILE *f, char *line, char *p)
{
    p[-1] = '\n';
    fwrite(line, 1, (size_t)(p - line), f);
}

static int sample(void *ctx, double tau, const double *y, double F, int state, int in_impact)
{
    sinks *s = ctx;
    char line[8 * SD_FMT_G_MAX + 64], *p = line;
    double a[4] = {tau, y[0], y[1], F}, b[3] = {tau * s->t_scale, y[0] * s->length_um, F * s->force_N};
    p = put_values(p, a, 4, 12);
    p += snprintf(p, 48, "%s,%d,", sd_mesh_state_name(state), in_impact);
    put_line(s->ts, line, put_values(p, b, 3, 12));
    if (s->pending) {
        s->n++;
        double dx = s->px - s->mx;
        s->mx += dx / (double)s->n;
        s->m2x += dx * (s->px - s->mx);
        s->mF += (s->pF - s->mF) / (double)s->n;
    }
    s->pending = 1;
    s->px = y[0];
    s->pF = F;
    return 0;
}

static int poincare(void *ctx, long n, double tau, const double *y)
{
    sinks *s = ctx;
    char line[4 * SD_FMT_G_MAX + 24], *p = line;
    double v[3] = {tau, y[0], y[1]};
    p += snprintf(p, 24, "%ld,", n);
    put_line(s->pc, line, put_values(p, v, 3, 15));
    return 0;
}

static int event(void *ctx, double tau, int kind, const double *yb, const double *ya, double impact_force)
{
    sinks *s = ctx;
    if (kind == SD_EV_SEGMENT) return 0;
    char line[8 * SD_FMT_G_MAX + 64], *p = line;
    double v[5] = {yb[0], yb[1], ya[0], ya[1], impact_force};
    p = put_values(p, &tau, 1, 15);
    p += snprintf(p, 48, "%s,", sd_gear_event_name(kind));
    put_line(s->ev, line, put_values(p, v, 5, 15));
    /* The impact map: the section x = +D crossed from the gap (every
     * drive-side boundary impact), as mesh phase and arrival velocity. */
    if (kind == SD_EV_DRIVE_MESH_IN || kind == SD_EV_DRIVE_SEPARATION) {
        double ph = s->omega * tau / (2.0 * M_PI) + s->mesh_phase;
        fprintf(s->im, "%ld,%.15g,%.15g,%.15g,%s\n", s->nimpacts++, tau, ph - floor(ph), yb[1],
                sd_gear_event_name(kind));
    }
    return 0;
}

static int spectrum(void *ctx, size_t nbins, double order_step, const double *amp_x, const double *amp_F)
{
    sinks *s = ctx;
    s->ax = malloc(nbins * sizeof(double));
    s->aF = malloc(nbins * sizeof(double));
    if (!s->ax || !s->aF) return 1;
    memcpy(s->ax, amp_x, nbins * sizeof(double));
    memcpy(s->aF, amp_F, nbins * sizeof(double));
    s->nspec = nbins;
    s->step = order_step;
    return 0;
}

static void progress(void *ctx, double f)
{
    sinks *s = ctx;
    if (s->o && s->o->on_progress) s->o->on_progress(s->o->ctx, f);
}

/* The "physical" object: the run's forces, DTE and speed in N, um, Hz,
 * rpm (MODEL.md 5.6). Means need the samples; without them they are null. */
static void write_physical(FILE *f, const sd_sim_summary *s, const sd_pair *p, const sinks *k)
{
    const sd_scales *sc = sd_pair_get_scales(p);
    const sd_operating_point *op = sd_pair_get_operating(p);
    /* The mean counts the impulses of instantaneous impacts (sd_sim_summary
     * F_mean), so the factor is defined while the pair rattles too. */
    double Fmean = s->F_mean * sc->force;
    double Fmax = s->F_max * sc->force;
    int n = k && k->n;
    double dte = n ? sqrt(k->m2x / (double)k->n) * sc->length * 1e6 : NAN;
    double df = s->F_mean > 0.0 ? fmax(fabs(s->F_min), fabs(s->F_max)) / s->F_mean : NAN;
    const struct {
        const char *name;
        double v;
    } nums[] = {{"F_mean_N", Fmean},
                {"F_max_N", Fmax},
                {"F_min_N", s->F_min * sc->force},
                {"F_static_N", sd_scales_mean_force(sc, op->load)},
                {"dynamic_factor", df},
                {"dte_rms_um", dte},
                {"x_mean_um", n ? k->mx * sc->length * 1e6 : NAN},
                {"x_min_um", s->x_min * sc->length * 1e6},
                {"x_max_um", s->x_max * sc->length * 1e6},
                {"mesh_frequency_hz", sd_scales_mesh_frequency_hz(sc, op->omega)},
                {"speed_rpm", op->speed_rpm},
                {"torque_Nm", op->torque},
                {"t_end_s", s->tau_end / sc->omega_n},
                {"D_c_um", sc->length * 1e6},
                {"force_scale_N", sc->force}};
    fprintf(f, "  \"physical\": {");
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; ++i) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", nums[i].name);
        sd_json_number(f, nums[i].v, 12);
    }
    /* F_max counts the Hertz peaks of boundary impacts (MODEL.md 7.2). */
    fprintf(f, "},\n");
}

static void write_summary(FILE *f, const sd_sim_summary *s, const sd_pair *p, const sd_config *c, const char *cfg,
                          double wall, const sinks *k)
{
    const sd_scales *sc = sd_pair_get_scales(p);
    const sd_geometry *g = sd_pair_get_geometry(p);
    fprintf(f, "{\n  \"version\": \"%s\",\n  \"complete\": %s,\n", SPURDYN_VERSION, s->status == SD_OK ? "true" : "false");
    fprintf(f, "  \"status\": ");
    sd_json_string(f, sd_status_string(s->status));
    fprintf(f, ",\n  \"tau_end\": %.15g,\n  \"period\": %d,\n", s->tau_end, s->period);
    char unit[128];
    fprintf(f, "  \"period_unit\": ");
    sd_json_string(f, sd_config_period_unit(c, unit, sizeof unit));
    fprintf(f, ",\n  \"mesh_periods_per_period\": %d,\n", s->cycles);
    const struct {
        const char *name;
        double v;
    } nums[] = {{"x_min", s->x_min}, {"x_max", s->x_max}, {"x_rms", s->x_rms}, {"v_min", s->v_min},
                {"v_max", s->v_max}, {"F_min", s->F_min}, {"F_max", s->F_max}, {"F_mean", s->F_mean},
                {"F_impact_max", s->F_impact_max},
                {"dynamic_factor", s->F_mean > 0.0 ? fmax(fabs(s->F_min), fabs(s->F_max)) / s->F_mean : NAN},
                {"min_gap_drive", s->min_gap_drive}};
    for (size_t i = 0; i < sizeof nums / sizeof nums[0]; ++i) {
        fprintf(f, "  \"%s\": ", nums[i].name);
        sd_json_number(f, nums[i].v, 12);
        fprintf(f, ",\n");
    }
    /* Which force the extremes are: a boundary impact's peak or the mesh force. */
    fprintf(f, "  \"F_max_source\": \"%s\",\n  \"F_min_source\": \"%s\",\n  \"impact_peaks\": %lu,\n",
            s->F_max_impact ? "boundary_impact" : "mesh", s->F_min_impact ? "boundary_impact" : "mesh", s->impact_peaks);
    fprintf(f, "  \"reaches_back\": %s,\n  \"disengages\": %s,\n", s->reaches_back ? "true" : "false",
            s->disengages ? "true" : "false");
    fprintf(f, "  \"time_fraction\": {");
    for (int i = 0; i < SD_STATE_COUNT; ++i)
        fprintf(f, "%s\"%s\": %.12g", i ? ", " : "", sd_mesh_state_name(i), s->time_fraction[i]);
    fprintf(f, "},\n  \"events\": {");
    static const int listed[] = {SD_EV_DRIVE_MESH_IN, SD_EV_DRIVE_SEPARATION, SD_EV_BACK_CONTACT_IN,
                                 SD_EV_BACK_SEPARATION, SD_EV_DRIVE_CONTACT_LOSS, SD_EV_BACK_CONTACT_LOSS,
                                 SD_EV_SWITCH_DOUBLE_TO_SINGLE, SD_EV_SWITCH_SINGLE_TO_DOUBLE, SD_EV_SWITCH_FREE};
    for (size_t i = 0; i < sizeof listed / sizeof listed[0]; ++i)
        fprintf(f, "\"%s\": %lu, ", sd_gear_event_name(listed[i]), s->events[listed[i]]);
    /* Mesh-in at A is the single -> double switch of the loaded pair (and
     * mesh-out the double -> single one): the same instants. */
    fprintf(f, "\"mesh_in\": %lu, \"mesh_out\": %lu, \"switching_impacts\": %lu, \"switching_impacts_shortened\": %lu},\n",
            s->events[SD_EV_SWITCH_SINGLE_TO_DOUBLE], s->events[SD_EV_SWITCH_DOUBLE_TO_SINGLE], s->impacts,
            s->impacts_truncated);
    (void)c;
    double load = sd_pair_get_operating(p)->load;
    write_physical(f, s, p, k);
    fprintf(f, "  \"scales\": {\"k_mean\": %.10g, \"m_e\": %.10g, \"omega_n\": %.10g, \"D_c\": %.10g, \"hertz_ratio\": %.10g, "
               "\"eta_T\": %.10g, \"eta_T_critical\": %.10g},\n",
            sc->k_mean, sc->m_e, sc->omega_n, sc->length, sc->kappa, sd_scales_eta_T(sc, g, load), sc->eta_T_critical);
    fprintf(f, "  \"solver\": {\"steps\": %lu, \"rejected\": %lu, \"rhs_evals\": %lu, \"events\": %lu, \"wall_seconds\": %.4g},\n",
            s->stats.steps, s->stats.rejected, s->stats.rhs_evals, s->stats.events, wall);
    fprintf(f, "  \"config\": ");
    sd_json_string(f, cfg);
    fprintf(f, "\n}\n");
}

void sd_write_summary_json(FILE *f, const sd_sim_summary *s, const sd_pair *p, const sd_config *c, const char *cfg,
                           double wall)
{
    write_summary(f, s, p, c, cfg, wall, NULL); /* without the samples: dte_rms_um, x_mean_um null */
}

int sd_simulate_to_dir(const sd_config *c, const sd_pair *p, const char *dir, const sd_simout_options *o,
                       sd_sim_summary *sum_out, char *err, size_t errlen)
{
    const char *label = o && o->command ? o->command : "simulate";
    if (sd_make_dir(dir, err, errlen)) return SD_SIMOUT_ERR_IO;
    char *cfg = sd_config_text(c, 0);
    const sd_gear_model *m = sd_pair_get_model(p);
    sd_sim_options so = sd_sim_options_from_config(c, m);
    int want_ts = so.samples_per_period > 0;
    /* the streamed files: timeseries (with samples only), poincare, events, impactmap */
    static const char *const streamed[4] = {"timeseries", "poincare", "events", "impactmap"};
    sd_outfile *fo[4] = {NULL};
    FILE *fs[4] = {NULL};
    char cmd[256], name[32];
    const sd_gear_params *gp = sd_gear_model_params(m);
    const sd_scales *sc = sd_pair_get_scales(p);
    sinks s = {.omega = gp->omega, .mesh_phase = gp->mesh_phase, .o = o, .t_scale = 1.0 / sc->omega_n,
               .length_um = sc->length * 1e6, .force_N = sc->force};
    int rc = SD_SIMOUT_OK;
    sd_sim_summary sum;
    memset(&sum, 0, sizeof sum);
    for (int k = !want_ts; k < 4; ++k) {
        snprintf(name, sizeof name, "%s.csv", streamed[k]);
        if (!(fo[k] = sd_outfile_open(dir, name, err, errlen))) {
            rc = SD_SIMOUT_ERR_IO;
            goto done;
        }
        fs[k] = sd_outfile_stream(fo[k]);
        snprintf(cmd, sizeof cmd, "%s %s", label, streamed[k]);
        sd_write_provenance(fs[k], cmd, cfg ? cfg : "");
    }
    s.ts = fs[0], s.pc = fs[1], s.ev = fs[2], s.im = fs[3];
    if (want_ts) fputs("tau,x,v,F,state,impact,t_s,dte_um,F_N\n", s.ts);
    sd_write_period_unit(s.pc, c);
    fputs("n,tau,x,v\n", s.pc);
    /* F_impact: the Hertz peak force of a boundary impact (MODEL.md §7.2),
     * dimensionless (units of k_mean D_c) and signed like F; 0 at other events. */
    fputs("# F_impact: boundary-impact peak force, dimensionless (units of k_mean D_c), + drive / - back flank, 0: no impact\n",
          s.ev);
    fputs("tau,kind,x_before,v_before,x_after,v_after,F_impact\n", s.ev);
    fputs("n,tau,phase,v,kind\n", s.im);
    sd_sim_sink sink = {.on_sample = want_ts ? sample : NULL,
                        .on_poincare = poincare,
                        .on_event = event,
                        .on_spectrum = spectrum,
                        .on_progress = progress,
                        .ctx = &s};
    double t0 = sd_monotonic_seconds();
    int status = sd_simulate(m, &so, &sink, &sum);
    double wall = sd_monotonic_seconds() - t0;
    if (status != SD_OK) {
        for (int k = 0; k < 4; ++k)
            if (fs[k]) fprintf(fs[k], "# INCOMPLETE: %s at tau = %.15g\n", sd_status_string(status), sum.tau_end);
        rc = SD_SIMOUT_ERR_NUMERICAL;
    }
    /* After the first failed commit the others are discarded, not left as
     * temporary files. */
    int werr = 0;
    for (int k = 0; k < 4; ++k) {
        if (!fo[k]) continue;
        if (werr) sd_outfile_abort(fo[k]);
        else werr = sd_outfile_commit(fo[k], err, errlen);
        fo[k] = NULL;
    }
    /* The files written at the end: each only when all before it are. */
    sd_outfile *out = !werr && s.nspec ? sd_outfile_open(dir, "spectrum.csv", err, errlen) : NULL;
    if (out) {
        FILE *f = sd_outfile_stream(out);
        snprintf(cmd, sizeof cmd, "%s spectrum", label);
        sd_write_provenance(f, cmd, cfg ? cfg : "");
        /* order: multiples of the mesh frequency; over whole revolutions
         * of a faulty gear the bins are multiples of its rotation. */
        fprintf(f, "# order: multiples of the mesh frequency, bin step %.10g (the last %ld recorded periods)\n",
                s.step, so.spectrum_periods < so.record_periods ? so.spectrum_periods : so.record_periods);
        sd_write_period_unit(f, c);
        fputs("order,amp_x,amp_F\n", f);
        for (size_t k = 0; k < s.nspec; ++k)
            fprintf(f, "%.10g,%.12g,%.12g\n", (double)k * s.step, s.ax[k], s.aF[k]);
    }
    if (!werr && s.nspec) werr = !out || sd_outfile_commit(out, err, errlen);
    if ((out = werr ? NULL : sd_outfile_open(dir, "summary.json", err, errlen)))
        write_summary(sd_outfile_stream(out), &sum, p, c, cfg ? cfg : "", wall, &s);
    werr = werr || !out || sd_outfile_commit(out, err, errlen);
    if ((out = werr ? NULL : sd_outfile_open(dir, "config.ini", err, errlen))) {
        fprintf(sd_outfile_stream(out), "# spurdyn %s %s: the full effective configuration\n", SPURDYN_VERSION,
                label);
        sd_config_write(c, sd_outfile_stream(out), 1);
    }
    werr = werr || !out || sd_outfile_commit(out, err, errlen);
    if (!werr) werr = sd_pair_output_write(dir, c, p, label, err, errlen) != 0;
    /* Files this run did not write must not stay behind from an earlier run
     * in the same directory, looking like its results. */
    if (!werr) {
        const char *stale[3] = {want_ts ? NULL : "timeseries.csv", want_ts ? NULL : "timeseries.h5",
                                s.nspec ? NULL : "spectrum.csv"};
        char path[4096];
        for (int k = 0; k < 3; ++k)
            if (stale[k] && snprintf(path, sizeof path, "%s/%s", dir, stale[k]) < (int)sizeof path) unlink(path);
    }
    if (werr) rc = SD_SIMOUT_ERR_IO;
    else if (rc == SD_SIMOUT_ERR_NUMERICAL)
        snprintf(err, errlen, "numerical fault at tau = %.10g (x = %.10g, v = %.10g): %s", sum.tau_end, sum.y_end[0],
                 sum.y_end[1], sd_status_string(status));
done:
    for (int k = 0; k < 4; ++k) sd_outfile_abort(fo[k]);
    free(s.ax);
    free(s.aF);
    free(cfg);
    if (sum_out) *sum_out = sum;
    return rc;
}
