/* gear_family.c — the configured gear pair as an sd_family over chosen
 * configuration keys (spurdyn/gear_family.h): model-parameter keys give a
 * new model over the base pair's tables, any other key a rebuilt pair. */
#include "spurdyn/gear_family.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/friction.h"
#include "spurdyn/lyapunov.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/simulate.h"
#include "spurdyn/ste.h"

#define MAX_KEYS SD_FAMILY_MAX_PARAMS

/* Where a model-parameter key lives in sd_gear_params: its offset, or
 * FAST_NONE for a key that needs the pair rebuilt. */
typedef size_t fast_key;
#define FAST_NONE ((size_t)-1)

struct sd_gear_family {
    sd_family fam;
    sd_family simulated;    /* fam with the gear's own runs and columns */
    sd_config *base;
    sd_pair *pair;
    char names[MAX_KEYS][96];
    const char *name_ptr[MAX_KEYS];
    fast_key fast[MAX_KEYS];
    int all_fast;
};

typedef struct {
    sd_pair *pair;          /* rebuilt pair (slow keys), else NULL */
    sd_gear_model *model;   /* derived model (fast keys only), else NULL */
    sd_gear_sim *sim;
    sd_gear_sim *end;       /* the last run's final discrete state, where its exponent continues */
    double tau_end;         /* and its time */
    const sd_gear_model *m; /* the model of this instance */
    sd_sim_options so;      /* the simulation options of its configuration */
} gear_storage;

/* ehl: friction.model = ehl (its friction depends on the load); harmonic:
 * ste.model = harmonic (else model.ste and model.phase are unused and the
 * loaded contact analysis depends on the load). */
static fast_key classify(const char *name, int ehl, int harmonic)
{
    enum { ANY, HARMONIC, HARMONIC_NO_EHL };
    static const struct {
        const char *name;
        fast_key k;
        int needs;
    } table[] = {{"model.omega", offsetof(sd_gear_params, omega), ANY},
                 {"model.load", offsetof(sd_gear_params, load), HARMONIC_NO_EHL},
                 {"model.damping", offsetof(sd_gear_params, damping), ANY},
                 {"model.ste", offsetof(sd_gear_params, ste), HARMONIC},
                 {"model.phase", offsetof(sd_gear_params, ste_phase), HARMONIC},
                 {"model.mesh_phase", offsetof(sd_gear_params, mesh_phase), ANY},
                 {"model.backlash", offsetof(sd_gear_params, backlash), ANY},
                 {"impact.restitution", offsetof(sd_gear_params, restitution), ANY},
                 {"impact.stick_velocity", offsetof(sd_gear_params, stick_velocity), ANY}};
    for (size_t i = 0; i < sizeof table / sizeof table[0]; ++i)
        if (!strcmp(name, table[i].name)) {
            if (table[i].needs != ANY && !harmonic) return FAST_NONE;
            if (table[i].needs == HARMONIC_NO_EHL && ehl) return FAST_NONE;
            return table[i].k;
        }
    return FAST_NONE;
}

static void set_fast(sd_gear_params *p, fast_key k, double v)
{
    if (k != FAST_NONE) memcpy((char *)p + k, &v, sizeof v);
}

static void release(void *ctx, void *storage)
{
    (void)ctx;
    gear_storage *s = storage;
    sd_gear_sim_free(s->sim);
    sd_gear_sim_free(s->end);
    sd_gear_model_free(s->model);
    sd_pair_free(s->pair);
    memset(s, 0, sizeof *s);
}

/* The model at param and the simulation options of its configuration:
 * model-parameter keys change the base model's parameters (the base
 * configuration's options then hold: they read no model key), any other
 * key rebuilds the pair from a copy of the configuration with the values
 * set exactly. */
static const sd_gear_model *model_at(const sd_gear_family *g, const double *param, sd_gear_model **own_model,
                                     sd_pair **own_pair, sd_sim_options *so, char *err, size_t errlen)
{
    *own_model = NULL;
    *own_pair = NULL;
    if (g->all_fast) {
        sd_gear_params p = *sd_gear_model_params(sd_pair_get_model(g->pair));
        for (size_t i = 0; i < g->fam.nparams; ++i) set_fast(&p, g->fast[i], param[i]);
        *own_model = sd_gear_model_with_params(sd_pair_get_model(g->pair), &p, err, errlen);
        if (*own_model && so) *so = sd_sim_options_from_config(g->base, *own_model);
        return *own_model;
    }
    sd_config *c = sd_config_copy(g->base);
    if (!c) return snprintf(err, errlen, "out of memory"), NULL;
    for (size_t i = 0; i < g->fam.nparams; ++i) {
        char a[160];
        snprintf(a, sizeof a, "%s=%.17g", g->names[i], param[i]);
        if (sd_config_set(c, a, err, errlen)) {
            sd_config_free(c);
            return NULL;
        }
    }
    *own_pair = sd_pair_from_config(c, err, errlen);
    if (*own_pair && so) *so = sd_sim_options_from_config(c, sd_pair_get_model(*own_pair));
    sd_config_free(c);
    return *own_pair ? sd_pair_get_model(*own_pair) : NULL;
}

/* ----- the gear's own runs (sd_gear_family_simulated) ------------------------ */

typedef struct {
    sd_family_trace *t;
    long room;
    /* The previous sample, added once the next one arrives: the last
     * sample of the window (at its end) is left out. */
    int pending;
    double px, pF;
    long n;
    double mx, m2x, mF, m2F;  /* Welford: means and sums of squared deviations of x and F */
} run_sink;

static void add_sample(run_sink *s, double x, double F)
{
    s->n++;
    double dx = x - s->mx;
    s->mx += dx / (double)s->n;
    s->m2x += dx * (x - s->mx);
    double dF = F - s->mF;
    s->mF += dF / (double)s->n;
    s->m2F += dF * (F - s->mF);
}

static int take_sample(void *ctx, double tau, const double *y, double force, int state, int in_impact)
{
    (void)tau, (void)state, (void)in_impact;
    run_sink *s = ctx;
    if (s->pending) add_sample(s, s->px, s->pF);
    s->pending = 1;
    s->px = y[0];
    s->pF = force;
    return 0;
}

static int take_point(void *ctx, long n, double tau, const double *y)
{
    (void)n, (void)tau;
    run_sink *k = ctx;
    if (k->t->npoincare >= k->room) return 1;
    memcpy(k->t->poincare + 2 * k->t->npoincare++, y, 2 * sizeof *y);
    return 0;
}

static void run_progress(void *ctx, double f)
{
    run_sink *k = ctx;
    if (k->t->progress) k->t->progress(k->t->progress_ctx, f);
}

/* sd_simulate from y0 over run.transient + run.periods model periods with
 * the configuration's solver; the Poincaré points are the periods + 1
 * section points of the recorded window. dense_checks 0 asks for no
 * uniform samples (x extremes over the events only, x_rms 0); otherwise
 * output.samples_per_period (64 if 0). */
static int gear_run(void *ctx, void *storage, const sd_family_instance *in, const double *y0,
                    const sd_family_run_options *o, sd_family_trace *t, char *err, size_t errlen)
{
    (void)in;
    const sd_gear_family *g = ctx;
    gear_storage *s = storage;
    sd_sim_options so = s->so;
    so.x0 = y0[0];
    so.v0 = y0[1];
    so.transient_periods = o->transient;
    so.record_periods = o->periods;
    so.spectrum_periods = 0;
    if (o->dense_checks == 0) so.samples_per_period = 0;
    else if (so.samples_per_period <= 0) so.samples_per_period = 64;
    run_sink k = {.t = t, .room = o->periods + 1};
    sd_sim_sink sink = {.on_sample = take_sample, .on_poincare = take_point, .on_progress = run_progress, .ctx = &k};
    so.end_state = s->end; /* the exponent continues the run in its own discrete state */
    sd_sim_summary sum;
    int rc = sd_simulate(s->m, &so, &sink, &sum);
    memcpy(t->y_end, sum.y_end, sizeof sum.y_end);
    t->t_end = s->tau_end = sum.tau_end;
    if (rc != SD_OK) {
        snprintf(err, errlen, "%s at tau = %.10g (x = %.10g, v = %.10g)", sd_status_string(rc), sum.tau_end,
                 sum.y_end[0], sum.y_end[1]);
        return rc;
    }
    t->coord_min = sum.x_min;
    t->coord_max = sum.x_max;
    t->guard_min = NAN;
    t->period_tol = so.period_tol; /* output.period_tol may be the swept key */
    double *e = t->extra;
    e[SD_GEAR_COL_X_RMS] = sum.x_rms;
    e[SD_GEAR_COL_F_MAX] = sum.F_max;
    e[SD_GEAR_COL_DISENGAGED] = sum.time_fraction[SD_STATE_DISENGAGED];
    e[SD_GEAR_COL_BACK_CONTACT] = sum.reaches_back != 0;
    e[SD_GEAR_COL_IMPACT] = sd_gear_model_params(s->m)->impact != 0;
    e[SD_GEAR_COL_IMPACTS] = (double)sum.impacts;
    unsigned long ev = 0;
    for (int i = SD_EV_NONE + 1; i < SD_EV_KIND_COUNT; ++i) ev += sum.events[i];
    e[SD_GEAR_COL_EVENTS] = (double)ev;
    double n = k.n > 0 ? (double)k.n : NAN;
    e[SD_GEAR_COL_X_MEAN] = k.mx;
    e[SD_GEAR_COL_DTE_RMS] = sqrt(k.m2x / n);
    e[SD_GEAR_COL_X_RMS_WINDOW] = sqrt(k.mx * k.mx + k.m2x / n);
    e[SD_GEAR_COL_X_PEAK] = fmax(fabs(sum.x_min), fabs(sum.x_max));
    /* The impulses of instantaneous boundary impacts carry part of the mean
     * force (all of it while rattling): without them the mean reads ~0. */
    e[SD_GEAR_COL_F_MEAN] = k.mF + sum.F_impulse / ((double)so.record_periods * sd_gear_model_mesh_period(s->m));
    e[SD_GEAR_COL_F_RMS] = sqrt(k.mF * k.mF + k.m2F / n);
    e[SD_GEAR_COL_F_PEAK] = fmax(fabs(sum.F_min), fabs(sum.F_max));
    e[SD_GEAR_COL_F_IMPACT_PEAK] = sum.F_impact_max;
    const sd_pair *pair = s->pair ? s->pair : g->pair;
    const sd_scales *sc = sd_pair_get_scales(pair);
    const sd_operating_point *op = sd_pair_get_operating(pair);
    e[SD_GEAR_COL_LENGTH] = sc->length;
    e[SD_GEAR_COL_FORCE_SCALE] = sc->force;
    e[SD_GEAR_COL_SPEED_RPM] = op->speed_rpm;
    e[SD_GEAR_COL_MESH_HZ] = sd_scales_mesh_frequency_hz(sc, op->omega);
    return SD_OK;
}

static int gear_tle(void *ctx, void *storage, const sd_family_instance *in, const double *y_end,
                    const sd_family_run_options *o, double *tle, double *tle_error, char *err, size_t errlen)
{
    (void)ctx, (void)in;
    const gear_storage *s = storage;
    int rc = sd_gear_top_exponent(s->m, s->end, s->tau_end, y_end, o->periods, &s->so.solver, tle, tle_error);
    if (rc != SD_OK) snprintf(err, errlen, "TLE: %s", rc == SD_ERR_BADARG ? "no exponent" : sd_status_string(rc));
    return rc;
}

static const char *const gear_columns[SD_GEAR_NCOLS] = {
    "x_rms",  "F_max", "disengaged_fraction", "back_contact", "impact", "impacts", "events", "x_mean", "dte_rms",
    "x_rms_window", "x_peak", "F_mean", "F_rms", "F_peak", "F_impact_peak", "length_m", "force_scale_N",
    "speed_rpm", "mesh_frequency_hz"};

static int make(void *ctx, const double *param, const double *y0, void *storage, sd_family_instance *in, char *err,
                size_t errlen)
{
    const sd_gear_family *g = ctx;
    gear_storage *s = storage;
    const sd_gear_model *m = s->m = model_at(g, param, &s->model, &s->pair, &s->so, err, errlen);
    if (!m) return 1;
    if (!(s->sim = sd_gear_sim_alloc(m, 0)) || !(s->end = sd_gear_sim_alloc(m, 0))) {
        release(NULL, s);
        return snprintf(err, errlen, "out of memory"), 1;
    }
    /* The section (tau = 0) on a switching point fires its event as a run
     * reaching it does: the map is the one of the simulation's Poincaré
     * points. */
    sd_gear_sim_start_arriving(s->sim, 0.0, y0);
    in->sys = *sd_gear_sim_system(s->sim);
    in->tan = sd_gear_sim_tangent();
    in->period = sd_gear_model_mesh_period(m);
    return 0;
}

sd_gear_family *sd_gear_family_alloc(const sd_config *base, const char *const *keys, size_t nkeys, char *err,
                                     size_t errlen)
{
    if (nkeys > MAX_KEYS) {
        snprintf(err, errlen, "gear family: %zu keys (allowed: 0 .. %d)", nkeys, MAX_KEYS);
        return NULL;
    }
    sd_gear_family *g = calloc(1, sizeof *g);
    if (!g || !(g->base = sd_config_copy(base))) {
        snprintf(err, errlen, "out of memory");
        goto fail;
    }
    int ehl = sd_config_get_enum(base, "friction.model") == SD_FRICTION_EHL;
    int harmonic = sd_config_get_enum(base, "ste.model") == SD_STE_HARMONIC;
    g->all_fast = 1;
    for (size_t i = 0; i < nkeys; ++i) {
        const sd_config_key *k = sd_schema_find(keys[i]);
        if (!k || k->type != SD_CFG_DOUBLE) {
            snprintf(err, errlen, "%s: %s (allowed: a real-valued configuration key, e.g. model.omega)", keys[i],
                     k ? "not a real-valued key" : "unknown key");
            goto fail;
        }
        for (size_t j = 0; j < i; ++j)
            if (!strcmp(keys[j], keys[i])) {
                snprintf(err, errlen, "%s: given twice (allowed: each key once)", keys[i]);
                goto fail;
            }
        /* A [model] key whose [operating] counterpart the base gives (or the
         * reverse) would be one of two values for one quantity. */
        for (int j = 0; j < 5; ++j)
            for (int w = 0; w < 2; ++w)
                if (!strcmp(keys[i], sd_operating_keys[j][w]) && sd_config_given(base, sd_operating_keys[j][1 - w])) {
                    snprintf(err, errlen, "%s: the configuration gives %s, which determines the same quantity "
                             "(allowed: vary %s, or leave it out)", keys[i], sd_operating_keys[j][1 - w],
                             sd_operating_keys[j][1 - w]);
                    goto fail;
                }
        snprintf(g->names[i], sizeof g->names[i], "%s", keys[i]);
        g->name_ptr[i] = g->names[i];
        g->fast[i] = classify(keys[i], ehl, harmonic);
        g->all_fast &= g->fast[i] != FAST_NONE;
    }
    if (!(g->pair = sd_pair_from_config(base, err, errlen))) goto fail;
    g->fam = (sd_family){.dim = 2,
                         .nparams = nkeys,
                         .storage_size = sizeof(gear_storage),
                         .make = make,
                         .release = release,
                         .ctx = g,
                         .param_names = g->name_ptr};
    g->simulated = g->fam;
    g->simulated.run = gear_run;
    g->simulated.tle = gear_tle;
    g->simulated.nextra = SD_GEAR_NCOLS;
    g->simulated.extra_names = gear_columns;
    return g;
fail:
    sd_gear_family_free(g);
    return NULL;
}

void sd_gear_family_free(sd_gear_family *g)
{
    if (!g) return;
    sd_pair_free(g->pair);
    sd_config_free(g->base);
    free(g);
}

sd_gear_model *sd_gear_model_at_key(const sd_config *c, const sd_pair *p, const char *key, double v, int *fast,
                                    char *err, size_t errlen)
{
    fast_key k = classify(key, sd_config_get_enum(c, "friction.model") == SD_FRICTION_EHL,
                          sd_config_get_enum(c, "ste.model") == SD_STE_HARMONIC);
    if (!(*fast = k != FAST_NONE)) return NULL;
    sd_gear_params gp = *sd_gear_model_params(sd_pair_get_model(p));
    set_fast(&gp, k, v);
    return sd_gear_model_with_params(sd_pair_get_model(p), &gp, err, errlen);
}

sd_pair *sd_gear_family_take_pair(sd_gear_family *g)
{
    sd_pair *p = g->pair;
    g->pair = NULL;
    return p;
}

const sd_pair *sd_gear_family_pair(const sd_gear_family *g) { return g->pair; }
const sd_family *sd_gear_family_get(const sd_gear_family *g) { return &g->fam; }
const sd_family *sd_gear_family_simulated(const sd_gear_family *g) { return &g->simulated; }
void sd_gear_family_rebuild_always(sd_gear_family *g) { g->all_fast = 0; }

/* ----- what the gear's analyses share ------------------------------------------ */

sd_family_run_options sd_gear_run_options(const sd_config *c)
{
    sd_family_run_options ro = sd_family_run_options_default();
    ro.transient = sd_config_get_int(c, "solver.transient");
    ro.periods = sd_config_get_int(c, "solver.periods");
    long maxp = sd_config_get_int(c, "output.max_period");
    ro.max_period = (int)(maxp > SD_MAX_PERIOD ? SD_MAX_PERIOD : maxp);
    ro.period_tol = sd_config_get_double(c, "output.period_tol");
    return ro;
}

int sd_gear_variants(const sd_config *c, const char *const *keys, size_t nkeys, const int *settings, int ns,
                     sd_gear_family **gf, char *err, size_t errlen)
{
    for (int i = 0; i < ns; ++i) gf[i] = NULL;
    for (int i = 0; i < ns; ++i) {
        sd_config *d = sd_config_copy(c);
        if (!d) return snprintf(err, errlen, "out of memory"), SD_ERR_NOMEM;
        int bad = settings[i] >= 0 &&
                  sd_config_set(d, settings[i] ? "impact.enabled=true" : "impact.enabled=false", err, errlen);
        if (!bad) bad = !(gf[i] = sd_gear_family_alloc(d, keys, nkeys, err, errlen));
        sd_config_free(d);
        if (bad) return SD_ERR_INPUT;
    }
    return 0;
}

const char *sd_gear_impact_label(int setting)
{
    return setting < 0 ? "impact as configured" : setting ? "impact on" : "impact off";
}
