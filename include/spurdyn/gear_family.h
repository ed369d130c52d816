/* spurdyn/gear_family.h — the gear pair of a configuration as a
 * parametrised family (spurdyn/family.h), so that the generic analyses
 * (sweeps, maps, basins, periodic orbits and their continuation,
 * spurdyn/orbit.h) run on it with any real-valued configuration keys as
 * the parameters.
 *
 * Built from a base configuration and the list of keys that vary. The pair
 * (geometry, stiffness and friction tables) is built once. A parameter
 * vector whose keys only enter the dimensionless model's parameters
 * (model.omega, model.damping, model.mesh_phase, model.backlash,
 * impact.restitution, impact.stick_velocity; model.ste and model.phase
 * under ste.model = harmonic; model.load unless friction.model = ehl or
 * ste.model = loaded, which depend on the load) gives a
 * model over the same tabulated cycle (sd_gear_model_with_params): no
 * rebuild and no text round trip. Any other key rebuilds the pair from a
 * copy of the configuration with the value set exactly (%.17g), the same
 * pair `spurdyn simulate --set KEY=VALUE` builds.
 *
 * The family's state is (x, v) at tau = 0 of the forcing (mesh) period
 * 2 pi / omega; make() starts the discrete state from it as a simulation
 * does (sd_gear_sim_start: contact side from x, no impact interval), and
 * provides the tangent system, so TLE and monodromy matrices are
 * available. */
#ifndef SPURDYN_GEAR_FAMILY_H
#define SPURDYN_GEAR_FAMILY_H

#include <stddef.h>

#include "spurdyn/config.h"
#include "spurdyn/family.h"
#include "spurdyn/gear.h"
#include "spurdyn/pair.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sd_gear_family sd_gear_family;

/* keys: nkeys configuration keys of type real (each at most once; none:
 * the configured pair as a family without parameters, e.g. for basins). NULL
 * with one line in err (naming the key) when a key is unknown, not real,
 * or the base pair cannot be built. */
sd_gear_family *sd_gear_family_alloc(const sd_config *base, const char *const *keys, size_t nkeys, char *err,
                                     size_t errlen);
void sd_gear_family_free(sd_gear_family *g);
/* Hands the base configuration's pair over to the caller (sd_pair_free)
 * once the family's runs are over: g must not run again. */
sd_pair *sd_gear_family_take_pair(sd_gear_family *g);
/* The base configuration's pair (valid while g lives and keeps it). */
const sd_pair *sd_gear_family_pair(const sd_gear_family *g);

/* The model of c's pair p with the real-valued key set to v, when the key
 * only changes the model's parameters (model.omega, model.damping, ...:
 * the keys a family varies without rebuilding its pair): allocated
 * (sd_gear_model_free), or NULL with the reason in err. *fast = 0 and NULL
 * (err untouched) for any other key. */
sd_gear_model *sd_gear_model_at_key(const sd_config *c, const sd_pair *p, const char *key, double v, int *fast,
                                    char *err, size_t errlen);

/* The family (valid while g lives; read-only, usable from any thread). */
const sd_family *sd_gear_family_get(const sd_gear_family *g);
/* The same family with the gear's own runs (sd_family.run: sd_simulate
 * from the configuration's solver and output settings — exact linear
 * segments, the event-storm window, uniform samples; run.dense_checks 0
 * asks for none), its TLE (sd_gear_top_exponent over run.periods) and
 * the columns below in every row's extra[]: what the gear's sweep, map,
 * basins and response run on, so that they give what `spurdyn simulate`
 * gives at each value. sd_gear_family_get keeps the engine's generic runs
 * (periodic orbits and their continuation integrate the system
 * themselves). */
enum {
    SD_GEAR_COL_X_RMS,        /* rms of x over the uniform samples of the window */
    SD_GEAR_COL_F_MAX,        /* largest dynamic mesh force, boundary-impact peaks included */
    SD_GEAR_COL_DISENGAGED,   /* time fraction disengaged */
    SD_GEAR_COL_BACK_CONTACT, /* 1: the back flank reached (sd_sim_summary.reaches_back) */
    SD_GEAR_COL_IMPACT,       /* impact.enabled of the model: 0 or 1 */
    SD_GEAR_COL_IMPACTS,      /* meshing impacts in the window */
    SD_GEAR_COL_EVENTS,       /* events of any kind in the window */
    /* amplitude statistics over the uniform samples without the last (at the
     * window's end): Welford means and deviations (spurdyn/response.h) */
    SD_GEAR_COL_X_MEAN,
    SD_GEAR_COL_DTE_RMS,      /* rms deviation of x from its mean */
    SD_GEAR_COL_X_RMS_WINDOW, /* sqrt(mean^2 + variance) */
    SD_GEAR_COL_X_PEAK,       /* max |x| at samples and events */
    SD_GEAR_COL_F_MEAN,       /* mean force, boundary-impact impulses included */
    SD_GEAR_COL_F_RMS,
    SD_GEAR_COL_F_PEAK,       /* max |F|, boundary-impact peaks included */
    SD_GEAR_COL_F_IMPACT_PEAK,
    /* the pair's scales and operating point at this value (the base pair's
     * unless the pair is rebuilt per value: sd_gear_family_rebuild_always) */
    SD_GEAR_COL_LENGTH,       /* D_c [m] */
    SD_GEAR_COL_FORCE_SCALE,  /* k_mean D_c [N] */
    SD_GEAR_COL_SPEED_RPM,
    SD_GEAR_COL_MESH_HZ,
    SD_GEAR_NCOLS
};
const sd_family *sd_gear_family_simulated(const sd_gear_family *g);
/* From now on every parameter vector rebuilds the pair from the
 * configuration (as any non-model key does), so that the physical columns
 * follow the value (the response's speed and force scale). */
void sd_gear_family_rebuild_always(sd_gear_family *g);

/* ----- what the gear's sweep, map, basins and response share as adapters
 * over the family engine ----- */

/* The run options of a configuration as sd_simulate reads them:
 * solver.transient, solver.periods, output.max_period (at most
 * SD_MAX_PERIOD), output.period_tol; the default classifier, no TLE. */
sd_family_run_options sd_gear_run_options(const sd_config *c);

/* gf[i]: the gear family over keys of c with impact.enabled set by
 * settings[i] (-1: as configured), i < ns. 0, or SD_ERR_NOMEM /
 * SD_ERR_INPUT with err; gf[] then holds what was built (free it). */
int sd_gear_variants(const sd_config *c, const char *const *keys, size_t nkeys, const int *settings, int ns,
                     sd_gear_family **gf, char *err, size_t errlen);

/* "impact as configured", "impact on", "impact off" for -1, 1, 0. */
const char *sd_gear_impact_label(int setting);

#ifdef __cplusplus
}
#endif
#endif
