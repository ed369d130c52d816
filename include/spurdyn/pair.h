/* spurdyn/pair.h — one fully built gear pair from a configuration: the
 * geometry, mesh stiffness, friction, physical scales and the dimensionless
 * model, plus the simulation options the configuration asks for. This is
 * where configuration keys meet the library's objects; errors name the key
 * (FILE:LINE: section.key: ...). */
#ifndef SPURDYN_PAIR_H
#define SPURDYN_PAIR_H

#include <stddef.h>
#include <stdio.h>

#include "spurdyn/blank.h"
#include "spurdyn/config.h"
#include "spurdyn/friction.h"
#include "spurdyn/gear.h"
#include "spurdyn/geometry.h"
#include "spurdyn/revolution.h"
#include "spurdyn/scales.h"
#include "spurdyn/simulate.h"
#include "spurdyn/ste.h"
#include "spurdyn/stiffness.h"
#include "spurdyn/tca.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sd_pair sd_pair;

/* Where an effective value came from. */
typedef enum {
    SD_FROM_DEFAULT = 0,  /* the schema default (the paper's case) */
    SD_FROM_GIVEN = 1,    /* the key itself, from a file or --set */
    SD_FROM_DERIVED = 2   /* another key: its [operating] counterpart, the blank, half the backlash */
} sd_value_source;

/* The operating point in both worlds (MODEL.md 5.6): every effective
 * dimensionless value, the physical value it stands for, and its source. */
typedef struct {
    double omega, load, damping, ste, backlash;                    /* effective [model] values */
    double speed_rpm, torque, damping_ratio, ste_um, backlash_um;  /* the same, physical (backlash: total) */
    double length_um;                                              /* D_c */
    int omega_from, load_from, damping_from, ste_from, backlash_from, length_from;
    double inertia[2];                                             /* kg m^2 */
    int inertia_from[2];                                           /* DERIVED: from the blank */
    sd_blank blank[2];                                             /* the blank of a DERIVED inertia */
    double ehl_speed_rpm;                                          /* friction.model = ehl */
    int ehl_speed_from;                                            /* DERIVED: operating.speed */
} sd_operating_point;

/* The [operating] keys and the [model] key each determines. */
extern const char *const sd_operating_keys[5][2];

/* Builds everything. NULL with a one-line message in err on failure (an
 * invalid combination of keys, e.g. a contact ratio outside (1, 2)). */
sd_pair *sd_pair_from_config(const sd_config *c, char *err, size_t errlen);
void sd_pair_free(sd_pair *p);

const sd_geometry *sd_pair_get_geometry(const sd_pair *p);
const sd_stiffness *sd_pair_get_stiffness(const sd_pair *p);
/* The stiffness over a revolution of the faulty gear (fault.gear), or NULL
 * without a fault. The model then uses it instead of sd_pair_get_stiffness
 * (which stays the healthy mesh cycle, with the same k_mean). */
const sd_revolution *sd_pair_get_revolution(const sd_pair *p);
const sd_mesh_friction *sd_pair_get_friction(const sd_pair *p);
const sd_scales *sd_pair_get_scales(const sd_pair *p);
const sd_gear_model *sd_pair_get_model(const sd_pair *p);
/* The transmission-error excitation (ste.model), its loaded contact
 * analysis at model.load (NULL unless ste.model = loaded; the model's
 * stiffness is then its secant stiffness) and its fitted table (NULL
 * unless ste.model = table). */
sd_ste_model sd_pair_get_ste_model(const sd_pair *p);
const sd_tca_cycle *sd_pair_get_tca(const sd_pair *p);
const sd_ste_fit *sd_pair_get_ste_table(const sd_pair *p);
/* A loaded contact analysis of this pair (its PE options and tip relief)
 * at the normal force W [N]; free with sd_tca_cycle_free. */
sd_tca_cycle *sd_pair_tca_alloc(const sd_pair *p, double W, char *err, size_t errlen);
/* The same analysis at one mesh phase (load shares, gaps; sd_tca_at). */
int sd_pair_tca_at(const sd_pair *p, double W, double s, sd_tca_point *out);

/* The unit of every "period" of this configuration's runs and outputs
 * (solver.transient, solver.periods, the Poincare section's spacing, the
 * detected period): "mesh periods", or with fault.gear "revolutions of the
 * pinion (1 revolution = z mesh periods)". Written into buf, returned. */
const char *sd_config_period_unit(const sd_config *c, char *buf, size_t n);
/* The "# period: UNIT" comment line that every CSV with a period column
 * (or a section index) carries after its provenance header. */
void sd_write_period_unit(FILE *out, const sd_config *c);

const sd_operating_point *sd_pair_get_operating(const sd_pair *p);

/* The physical scales of one row of a sweep or map: c with keys[i] set to
 * values[i] (n of them, n <= 2). out: force scale k_mean D_c [N], D_c [m],
 * pinion speed [rpm], mesh frequency [Hz]. 0, or nonzero (all NaN) when
 * the pair does not build. */
int sd_pair_row_scales(const sd_config *c, const char *const *keys, const double *values, int n, double out[4]);

/* The same for many rows: keys that leave k_mean, m_e and D_c alone (the
 * load, damping, STE, speed, impact, solver keys ...) reuse one pair of c
 * (a pair costs a stiffness computation); others build the row's pair,
 * reusing the previous row's when the values repeat. c and keys must
 * outlive r; no allocation, nothing to free. */
typedef struct {
    const sd_config *c;
    const char *keys[2];
    int n, fast, have_base, have_last;
    double base[4], rpm_per_omega, hz_per_rpm;
    double last_values[2], last[4];
    const sd_pair *pair; /* c's pair when the caller has it (set after init), else NULL: built when needed */
} sd_row_scales;
void sd_row_scales_init(sd_row_scales *r, const sd_config *c, const char *const *keys, int n);
int sd_row_scales_at(sd_row_scales *r, const double *values, double out[4]);

/* 1 while every key of the gear pair (pair.*, and per gear teeth, profile
 * shift, face width, material, bore, density, rim, web) has its default
 * value: the paper's Table 1 pair, whose printed inertias then apply. */
int sd_config_is_paper_pair(const sd_config *c);
/* For another pair: one line naming the paper-calibrated keys that still
 * have their defaults (scales.length when neither it nor
 * operating.backlash is given, impact.restitution); "" when none. */
const char *sd_config_preset_warning(const sd_config *c, char *buf, size_t n);

/* Simulation options from [solver], [initial] and [output]. */
sd_sim_options sd_sim_options_from_config(const sd_config *c, const sd_gear_model *m);

/* Potential-energy options from the keys (stiffness.fillet_foundation,
 * stiffness.tooth, pinion/gear.bore_radius and .rim_radius), in SI. The
 * radii are checked by sd_pair_from_config. */
sd_pe_options sd_pe_options_from_config(const sd_config *c);

/* The fault.crack_* and fault.pit_* keys as a fault on a tooth of gear
 * (SD_PINION or SD_GEAR; which gear is the caller's key), in SI, checked
 * against geometry g and options pe by sd_tooth_fault_check. Returns 0, or
 * nonzero with "FILE:LINE: key: reason (allowed: ...)" in err naming the
 * offending key. */
int sd_fault_from_config(const sd_config *c, const sd_geometry *g, const sd_pe_options *pe, int gear,
                         sd_tooth_fault *f, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
