/* pair.c — assembling a gear pair from configuration keys: units converted
 * to SI, cross-key validity checked with messages that name the key, and
 * the model's cycle functions wired to the stiffness and friction tables. */
#include "spurdyn/pair.h"

#include "spurdyn/revolution.h"
#include "spurdyn/blank.h"

#include "../util/err.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define DEG (M_PI / 180.0)

struct sd_pair {
    sd_geometry geom;
    sd_stiffness *stiff;
    sd_revolution *rev;          /* fault.gear != none: the stiffness over its revolution */
    sd_pe_options pe;            /* the PE options of the pair compliances (revolution, contact analyses) */
    sd_revolution_pe_ctx pe_ctx;
    sd_tooth_fault fault;        /* fault.crack_*, fault.pit_* on the tooth of fault.gear */
    sd_revolution_pe_ctx fault_ctx;
    sd_mesh_friction *fric;
    sd_scales scales;
    sd_gear_model *model;
    sd_tip_relief relief;
    sd_ste_model ste_model;
    sd_tca_cycle *tca;       /* ste.model = loaded: the loaded contact at model.load */
    double inv_k_mean;       /* 1 / the unmodified k_mean that scales the model */
    sd_ste_fit *ste;         /* ste.model = table */
    int ste_cycles;          /* mesh cycles the table spans: 1, or a gear's teeth (ste.table_period) */
    double inv_length;       /* 1 / D_c */
    sd_operating_point op;
};

const char *const sd_operating_keys[5][2] = {{"operating.speed", "model.omega"},
                                             {"operating.torque", "model.load"},
                                             {"operating.damping_ratio", "model.damping"},
                                             {"operating.ste", "model.ste"},
                                             {"operating.backlash", "model.backlash"}};

static const char *const pair_keys[] = {"pair.module", "pair.pressure_angle", "pair.addendum", "pair.clearance"};
static const char *const gear_keys[] = {"teeth", "profile_shift", "face_width", "youngs_modulus", "poisson",
                                        "bore_radius", "density", "rim_radius", "web_width"};

static const char *key_of(char *buf, size_t n, const char *sec, const char *name)
{
    snprintf(buf, n, "%s.%s", sec, name);
    return buf;
}

int sd_config_is_paper_pair(const sd_config *c)
{
    for (size_t i = 0; i < sizeof pair_keys / sizeof *pair_keys; ++i)
        if (!sd_config_at_default(c, pair_keys[i])) return 0;
    char key[64];
    for (int g = 0; g < 2; ++g)
        for (size_t i = 0; i < sizeof gear_keys / sizeof *gear_keys; ++i)
            if (!sd_config_at_default(c, key_of(key, sizeof key, g ? "gear" : "pinion", gear_keys[i])))
                return 0;
    return 1;
}

const char *sd_config_preset_warning(const sd_config *c, char *buf, size_t n)
{
    if (n) buf[0] = '\0';
    if (sd_config_is_paper_pair(c)) return buf;
    int dc = !sd_config_given(c, "scales.length") && !sd_config_given(c, "operating.backlash");
    int er = !sd_config_given(c, "impact.restitution");
    if (!dc && !er) return buf;
    snprintf(buf, n,
             "warning: not the paper's gear pair, but %s%s%s keep%s the paper-calibrated default%s "
             "(give %s for this pair; MODEL.md 8, 12.2)",
             dc ? "scales.length (D_c = 6.31 um)" : "", dc && er ? " and " : "",
             er ? "impact.restitution (e_r = 0.85)" : "", dc && er ? "" : "s", dc && er ? "s" : "",
             dc && er ? "operating.backlash or scales.length, and impact.restitution"
                      : dc ? "operating.backlash or scales.length" : "impact.restitution");
    return buf;
}

static double stiffness_fn(double s, void *ctx) { return sd_stiffness_eval(((sd_pair *)ctx)->stiff, s); }
static double revolution_fn(double s, void *ctx) { return sd_revolution_eval(((sd_pair *)ctx)->rev, s); }
static double loaded_stiffness_fn(double s, void *ctx)
{
    const sd_pair *p = ctx;
    return sd_tca_cycle_stiffness(p->tca, s) * p->inv_k_mean;
}
static double loaded_curvature_fn(double s, void *ctx)
{
    const sd_pair *p = ctx;
    double d2;
    sd_tca_cycle_kinematic(p->tca, s, &d2);
    return d2 * p->inv_length;
}
static double table_curvature_fn(double s, void *ctx)
{
    const sd_pair *p = ctx;
    double d2;
    if (p->ste_cycles == 1) {
        sd_ste_fit_eval(p->ste, s, NULL, &d2);
        return d2 * p->inv_length;
    }
    /* over a revolution: s_r = s / z, so d2e/ds2 = (d2e/ds_r2) / z^2 */
    double z = (double)p->ste_cycles;
    sd_ste_fit_eval(p->ste, s / z, NULL, &d2);
    return d2 * p->inv_length / (z * z);
}
static double friction_drive_fn(double s, void *ctx)
{
    return sd_mesh_friction_factor(((sd_pair *)ctx)->fric, SD_FLANK_DRIVE, s);
}
static double friction_back_fn(double s, void *ctx)
{
    return sd_mesh_friction_factor(((sd_pair *)ctx)->fric, SD_FLANK_BACK, s);
}

void sd_pair_free(sd_pair *p)
{
    if (!p) return;
    sd_gear_model_free(p->model);
    sd_tca_cycle_free(p->tca);
    sd_ste_fit_free(p->ste);
    sd_mesh_friction_free(p->fric);
    sd_revolution_free(p->rev);
    sd_stiffness_free(p->stiff);
    free(p);
}

static void gear_design(const sd_config *c, const char *sec, sd_gear_design *d)
{
    char key[64];
#define GET(name) sd_config_get_double(c, key_of(key, sizeof key, sec, name))
    d->teeth = (int)sd_config_get_int(c, key_of(key, sizeof key, sec, "teeth"));
    d->module = sd_config_get_double(c, "pair.module") * 1e-3;
    d->pressure_angle = sd_config_get_double(c, "pair.pressure_angle") * DEG;
    d->addendum_coef = sd_config_get_double(c, "pair.addendum");
    d->clearance_coef = sd_config_get_double(c, "pair.clearance");
    d->profile_shift = GET("profile_shift");
    d->face_width = GET("face_width") * 1e-3;
    d->youngs_modulus = GET("youngs_modulus") * 1e9;
    d->poisson = GET("poisson");
    /* Not given: a placeholder until the blank's inertia is known. */
    d->inertia = sd_config_given(c, key_of(key, sizeof key, sec, "inertia")) || sd_config_is_paper_pair(c)
                     ? GET("inertia") * 1e-6 : 1.0;
    d->roughness = GET("roughness") * 1e-6;
#undef GET
}

/* The key a geometry failure is reported against: the first geometry key
 * the user changed that bears on the failure, else the most likely one. */
static const char *geometry_key(const sd_config *c, const char *why)
{
    int undercut = strstr(why, "undercut") != NULL, gear = strncmp(why, "gear", 4) == 0;
    const char *undercut_keys[] = {gear ? "gear.teeth" : "pinion.teeth", "pair.addendum", "pair.pressure_angle",
                                   gear ? "gear.profile_shift" : "pinion.profile_shift"};
    const char *other_keys[] = {"pair.addendum", "pinion.teeth", "gear.teeth", "pair.pressure_angle",
                                "pinion.profile_shift", "gear.profile_shift", "pair.module", "pair.clearance"};
    const char **keys = undercut ? undercut_keys : other_keys;
    size_t n = undercut ? 4 : 8;
    char buf[256];
    for (size_t i = 0; i < n; ++i)
        if (strcmp(sd_config_origin(c, keys[i], buf, sizeof buf), "default") != 0) return keys[i];
    return keys[0];
}

static const char *geometry_allowed(const char *why)
{
    if (strstr(why, "undercut")) return "z >= 2 (h_a* - x) / sin^2(alpha_0), no undercut";
    if (strstr(why, "contact ratio")) return "1 < contact ratio < 2";
    return "a valid involute pair";
}

/* Comma-separated list of doubles; returns the count or -1. */
static int parse_list(const char *text, double *out, int max)
{
    int n = 0;
    const char *p = text;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == ',') ++p;
        if (!*p) break;
        char *end;
        double v = strtod(p, &end);
        if (end == p || !isfinite(v) || n == max) return -1;
        out[n++] = v;
        p = end;
        while (*p == ' ' || *p == '\t') ++p;
        if (*p && *p != ',') return -1;
    }
    return n;
}

static size_t at_most(size_t n, size_t cap) { return n < cap ? n : cap; }

#define FAIL_KEY(key, ...) do { sd_config_error(c, key, err, errlen, __VA_ARGS__); sd_pair_free(p); return NULL; } while (0)

sd_pe_options sd_pe_options_from_config(const sd_config *c)
{
    sd_pe_options pe = {0};
    pe.no_fillet_foundation = !sd_config_get_bool(c, "stiffness.fillet_foundation");
    pe.bore_radius[SD_PINION] = sd_config_get_double(c, "pinion.bore_radius") * 1e-3;
    pe.bore_radius[SD_GEAR] = sd_config_get_double(c, "gear.bore_radius") * 1e-3;
    pe.rim_radius[SD_PINION] = sd_config_get_double(c, "pinion.rim_radius") * 1e-3;
    pe.rim_radius[SD_GEAR] = sd_config_get_double(c, "gear.rim_radius") * 1e-3;
    pe.tooth = (sd_tooth_model)sd_config_get_enum(c, "stiffness.tooth");
    return pe;
}

/* [modification] and [ste]: the tip relief, and the transmission error the
 * model is excited by. Returns p, or NULL with p freed and err naming the key. */
static sd_pair *transmission_error(sd_pair *p, const sd_config *c, const sd_stiffness_spec *ks, double load,
                                   char *err, size_t errlen)
{
    char why[300];
    p->relief.amount = sd_config_get_double(c, "modification.tip_relief") * 1e-6;
    p->relief.length = sd_config_get_double(c, "modification.relief_length") * 1e-3;
    p->relief.shape = (sd_relief_shape)sd_config_get_enum(c, "modification.shape");
    p->relief.gear = (sd_relief_gear)sd_config_get_enum(c, "modification.gear");
    p->ste_model = (sd_ste_model)sd_config_get_enum(c, "ste.model");
    /* The missing contact analysis first: without it no relief length helps. */
    if (p->relief.amount > 0.0 && p->ste_model != SD_STE_LOADED)
        FAIL_KEY("modification.tip_relief", "a tip relief needs ste.model = loaded, the contact analysis that carries it "
                "into the model (allowed: 0, or ste.model = loaded)");
    if (sd_tip_relief_check(&p->geom, &p->relief, why, sizeof why)) FAIL_KEY("modification.relief_length", "%s", why);
    p->ste_cycles = 1;
    long harmonics = sd_config_get_int(c, "ste.harmonics");
    int period = (int)sd_config_get_enum(c, "ste.table_period"); /* 0 mesh, 1 pinion, 2 gear */
    if (p->ste_model == SD_STE_TABLE && period) {
        static const char *const names[3] = {"", "pinion", "gear"};
        int fg = (int)sd_config_get_enum(c, "fault.gear");
        /* the model repeats after one revolution of one gear only */
        if (fg && fg != period)
            FAIL_KEY("ste.table_period", "a table over a revolution of the %s with the faulty tooth on the %s: the "
                    "model's period is a revolution of the faulty gear (allowed: mesh or %s)",
                    names[period], names[fg], names[fg]);
        p->ste_cycles = p->geom.design.gear[period == 1 ? SD_PINION : SD_GEAR].teeth;
        if (p->ste_cycles > SD_MESH_MAX_CYCLES)
            FAIL_KEY("ste.table_period", "the %s has %d teeth (allowed: at most %d for a table over its revolution)",
                    names[period], p->ste_cycles, SD_MESH_MAX_CYCLES);
    } else if (p->ste_model != SD_STE_HARMONIC && harmonics > SD_STE_MAX_HARMONICS) {
        FAIL_KEY("ste.harmonics", "%ld harmonics of the mesh frequency (allowed: 1 to %d; up to %d for a table over "
                "a revolution, ste.table_period = pinion or gear)", harmonics, SD_STE_MAX_HARMONICS,
                SD_STE_MAX_FIT_HARMONICS);
    }
    p->inv_length = 1.0 / p->scales.length;
    p->inv_k_mean = 1.0 / sd_stiffness_mean(p->stiff);
    /* A relief acts through the loaded contact only; under the other
     * excitations it would be ignored without a word. */
    if (p->ste_model == SD_STE_LOADED) {
        if (ks->model != SD_STIFFNESS_PE)
            FAIL_KEY("ste.model", "loaded needs stiffness.model = potential-energy: the contact analysis shares the load "
                    "by the pair compliances (allowed: harmonic or table with other stiffness models)");
        double W = sd_scales_mean_force(&p->scales, load);
        if (!(W > 0.0)) FAIL_KEY("model.load", "ste.model = loaded needs a positive load (allowed: > 0)");
        p->tca = sd_tca_cycle_alloc(&p->geom, &p->pe, &p->relief, W, (size_t)harmonics, 0.0, why, sizeof why);
        if (!p->tca) FAIL_KEY("ste.model", "%s", why);
    } else if (p->ste_model == SD_STE_TABLE) {
        const char *path = sd_config_get_string(c, "ste.table");
        if (!path[0]) FAIL_KEY("ste.model", "table needs a file in ste.table (allowed: path of a CSV file)");
        p->ste = sd_ste_fit_read(path, (size_t)harmonics, why, sizeof why);
        if (!p->ste) FAIL_KEY("ste.table", "%s", why);
    }
    return p;
}

sd_pair *sd_pair_from_config(const sd_config *c, char *err, size_t errlen)
{
    sd_pair *p = calloc(1, sizeof *p);
    char why[300];
    if (!p) return sd_err_null(err, errlen, "out of memory");
    sd_pair_design d;
    gear_design(c, "pinion", &d.gear[SD_PINION]);
    gear_design(c, "gear", &d.gear[SD_GEAR]);
    if (sd_geometry_init(&p->geom, &d, why, sizeof why) != 0)
        FAIL_KEY(geometry_key(c, why), "%s (allowed: %s)", why, geometry_allowed(why));
    static const char *bore_keys[2][2] = {{"pinion.bore_radius", "gear.bore_radius"},
                                          {"pinion.rim_radius", "gear.rim_radius"}};
    for (int k = 0; k < 2; ++k)
        for (int i = 0; i < 2; ++i) {
            double bore = sd_config_get_double(c, bore_keys[k][i]) * 1e-3;
            if (bore >= p->geom.r_root[i])
                FAIL_KEY(bore_keys[k][i], "%s radius %.6g mm not inside the root circle (allowed: 0 (default) or < %.6g mm)",
                         k ? "rim" : "bore", bore * 1e3, p->geom.r_root[i] * 1e3);
        }

    static const char *const gears[2] = {"pinion", "gear"};
    for (int i = 0; i < 2; ++i) {
        char key[64];
        key_of(key, sizeof key, gears[i], "inertia");
        if (sd_config_given(c, key)) {
            p->op.inertia_from[i] = SD_FROM_GIVEN;
        } else if (sd_config_is_paper_pair(c)) {
            p->op.inertia_from[i] = SD_FROM_DEFAULT;
        } else {
            sd_blank b;
            b.density = sd_config_get_double(c, key_of(key, sizeof key, gears[i], "density"));
            b.bore = sd_config_get_double(c, key_of(key, sizeof key, gears[i], "bore_radius")) * 1e-3;
            b.rim = sd_config_get_double(c, key_of(key, sizeof key, gears[i], "rim_radius")) * 1e-3;
            b.web = sd_config_get_double(c, key_of(key, sizeof key, gears[i], "web_width")) * 1e-3;
            double I;
            if (sd_blank_inertia(&p->geom, i, &b, &I, why, sizeof why))
                FAIL_KEY(key_of(key, sizeof key, gears[i], strstr(why, "web") ? "web_width" : strstr(why, "rim") ? "rim_radius" : "bore_radius"),
                         "%s (allowed: bore < rim < root radius, 0 < web_width <= face_width)", why);
            p->geom.design.gear[i].inertia = I;
            p->op.blank[i] = b;
            p->op.inertia_from[i] = SD_FROM_DERIVED;
        }
        p->op.inertia[i] = p->geom.design.gear[i].inertia;
    }

    sd_stiffness_spec ks = {0};
    ks.model = (sd_stiffness_model)sd_config_get_enum(c, "stiffness.model");
    ks.pe = sd_pe_options_from_config(c);
    ks.ratio = sd_config_get_double(c, "stiffness.ratio");
    ks.mean = sd_config_get_double(c, "stiffness.mean");
    if (ks.mean != 0.0 && ks.model != SD_STIFFNESS_RECTANGULAR && ks.model != SD_STIFFNESS_FOURIER)
        FAIL_KEY("stiffness.mean", "%g N/m given, but potential-energy and table stiffness define their own mean "
                 "(allowed: 0, or stiffness.model = rectangular or fourier)", ks.mean);
    ks.tol = sd_config_get_double(c, "stiffness.table_tol");
    ks.norm = (sd_stiffness_norm)sd_config_get_enum(c, "stiffness.normalisation");
    if (ks.norm != SD_STIFFNESS_NORM_MEAN && ks.model != SD_STIFFNESS_PE)
        FAIL_KEY("stiffness.normalisation", "a reference other than the mean needs stiffness.model = potential-energy "
                 "(the other models are defined with mean 1; allowed: mean)");
    if (ks.model == SD_STIFFNESS_FOURIER) {
        int n = parse_list(sd_config_get_string(c, "stiffness.harmonics"), ks.amplitude, SD_STIFFNESS_MAX_HARMONICS);
        if (n < 1) FAIL_KEY("stiffness.harmonics", "not a list of 1 to %d numbers (allowed: e.g. 0.2, 0.1, 0.05)", SD_STIFFNESS_MAX_HARMONICS);
        int np = parse_list(sd_config_get_string(c, "stiffness.harmonic_phases"), ks.phase, SD_STIFFNESS_MAX_HARMONICS);
        if (np < 0 || (np > 0 && np != n))
            FAIL_KEY("stiffness.harmonic_phases", "needs one phase per harmonic (%d) or none (allowed: list of %d numbers)", n, n);
        ks.nharmonics = (size_t)n;
    }
    if (ks.model == SD_STIFFNESS_TABLE) {
        ks.table_path = sd_config_get_string(c, "stiffness.table");
        if (!ks.table_path[0]) FAIL_KEY("stiffness.model", "table needs a file in stiffness.table (allowed: path of a CSV file)");
    }
    p->stiff = sd_stiffness_alloc(&ks, &p->geom, why, sizeof why);
    if (!p->stiff) {
        const char *key = ks.model == SD_STIFFNESS_TABLE ? "stiffness.table"
                        : ks.model == SD_STIFFNESS_FOURIER ? "stiffness.harmonics"
                        : ks.model == SD_STIFFNESS_RECTANGULAR ? "stiffness.ratio" : "stiffness.model";
        FAIL_KEY(key, "%s", why);
    }

    p->pe = ks.pe;
    /* A faulty tooth: the stiffness over a revolution of its gear, from the
     * healthy PE pair and the faulty pair (MODEL.md, faulty tooth). Its
     * k_mean is the healthy one, so the scales below do not move. */
    int fault_gear = (int)sd_config_get_enum(c, "fault.gear"); /* 0 none, 1 pinion, 2 gear */
    static const char *const fault_keys[] = {"fault.crack_depth", "fault.pit_length", "fault.pit_width",
                                             "fault.pit_depth"};
    for (size_t i = 0; !fault_gear && i < sizeof fault_keys / sizeof fault_keys[0]; ++i)
        if (sd_config_get_double(c, fault_keys[i]) != 0.0)
            FAIL_KEY(fault_keys[i], "a crack or pit needs the faulty gear (allowed: with fault.gear = pinion or gear)");
    if (fault_gear) {
        if (ks.model != SD_STIFFNESS_PE)
            FAIL_KEY("fault.gear", "a faulty tooth needs stiffness.model = potential-energy (allowed: none with any other stiffness model)");
        if (sd_config_get_enum(c, "ste.model") == SD_STE_LOADED)
            FAIL_KEY("fault.gear", "a faulty tooth with the loaded contact analysis is not modelled: the revolution "
                     "sums pair stiffnesses, which the contact analysis does not (allowed: ste.model = harmonic or table)");
        p->pe_ctx = (sd_revolution_pe_ctx){&p->geom, &p->pe, NULL};
        if (sd_fault_from_config(c, &p->geom, &p->pe, fault_gear == 1 ? SD_PINION : SD_GEAR, &p->fault, why,
                                 sizeof why)) {
            snprintf(err, errlen, "%s", why);
            sd_pair_free(p);
            return NULL;
        }
        p->fault_ctx = (sd_revolution_pe_ctx){&p->geom, &p->pe, &p->fault};
        double jumps[2];
        sd_revolution_spec rs = {.cycles = p->geom.design.gear[fault_gear == 1 ? SD_PINION : SD_GEAR].teeth,
                                 .eta_A = p->geom.eta_A[SD_FLANK_DRIVE],
                                 .contact_ratio = p->geom.contact_ratio,
                                 .healthy = sd_revolution_pe_pair,
                                 .healthy_ctx = &p->pe_ctx,
                                 .faulty = sd_revolution_pe_pair,
                                 .faulty_ctx = &p->fault_ctx,
                                 .faulty_jumps = jumps,
                                 .nfaulty_jumps = sd_tooth_fault_jumps(&p->geom, &p->fault, jumps)};
        if (rs.cycles > SD_MESH_MAX_CYCLES)
            FAIL_KEY("fault.gear", "the faulty gear has %d teeth (allowed: at most %d)", rs.cycles, SD_MESH_MAX_CYCLES);
        p->rev = sd_revolution_alloc(&rs, why, sizeof why);
        if (!p->rev) FAIL_KEY("fault.gear", "%s", why);
    }

    /* D_c: given, else half the backlash (D = 1), else the paper's. */
    double length_um = sd_config_get_double(c, "scales.length");
    p->op.length_from = SD_FROM_DEFAULT;
    if (sd_config_given(c, "scales.length")) {
        p->op.length_from = SD_FROM_GIVEN;
    } else if (sd_config_given(c, "operating.backlash")) {
        length_um = sd_config_get_double(c, "operating.backlash") / 2.0;
        p->op.length_from = SD_FROM_DERIVED;
    }
    p->op.length_um = length_um;
    sd_scales_init(&p->scales, &p->geom, sd_stiffness_mean(p->stiff), length_um * 1e-6,
                   sd_config_get_double(c, "scales.output_torque"),
                   (sd_hertz_source)sd_config_get_enum(c, "impact.hertz"),
                   (sd_sphere_radii)sd_config_get_enum(c, "impact.sphere_radii"));
    double kappa_set = sd_config_get_double(c, "impact.hertz_ratio");
    if (kappa_set > 0.0) p->scales.kappa = kappa_set;

    /* Each [operating] key determines its [model] counterpart; both given
     * would leave one silently ignored. */
    double *eff[5] = {&p->op.omega, &p->op.load, &p->op.damping, &p->op.ste, &p->op.backlash};
    int *from[5] = {&p->op.omega_from, &p->op.load_from, &p->op.damping_from, &p->op.ste_from, &p->op.backlash_from};
    const sd_scales *sc = &p->scales;
    for (int i = 0; i < 5; ++i) {
        const char *phys = sd_operating_keys[i][0], *dimless = sd_operating_keys[i][1];
        if (sd_config_given(c, phys) && sd_config_given(c, dimless)) {
            char where[512];
            sd_config_origin(c, dimless, where, sizeof where);
            FAIL_KEY(phys, "given together with %s (%s), which it determines (allowed: one of the two)", dimless, where);
        }
        if (sd_config_given(c, phys)) {
            double v = sd_config_get_double(c, phys);
            *eff[i] = i == 0 ? sd_scales_omega_at_rpm(sc, v)
                    : i == 1 ? sd_scales_load_at_torque(sc, v)
                    : i == 2 ? sd_scales_damping_at_ratio(v)
                    : i == 3 ? sd_scales_ste_at_length(sc, v * 1e-6)
                             : sd_scales_backlash_at_length(sc, v * 1e-6);
            *from[i] = SD_FROM_DERIVED;
        } else {
            *eff[i] = sd_config_get_double(c, dimless);
            *from[i] = sd_config_given(c, dimless) ? SD_FROM_GIVEN : SD_FROM_DEFAULT;
        }
    }
    p->op.speed_rpm = sd_scales_rpm_at_omega(sc, p->op.omega);
    p->op.torque = sd_scales_torque_at_load(sc, p->op.load);
    p->op.damping_ratio = sd_scales_ratio_at_damping(p->op.damping);
    p->op.ste_um = sd_scales_length_at_ste(sc, p->op.ste) * 1e6;
    p->op.backlash_um = sd_scales_length_at_backlash(sc, p->op.backlash) * 1e6;

    /* The EHL speed is the operating speed; a second, different one would
     * evaluate the friction at a speed the model does not run at. */
    p->op.ehl_speed_rpm = sd_config_get_double(c, "friction.pinion_speed");
    p->op.ehl_speed_from = sd_config_given(c, "friction.pinion_speed") ? SD_FROM_GIVEN : SD_FROM_DEFAULT;
    if (sd_config_given(c, "operating.speed")) {
        double n = sd_config_get_double(c, "operating.speed");
        if (p->op.ehl_speed_from == SD_FROM_GIVEN && fabs(p->op.ehl_speed_rpm - n) > 1e-12 * n) {
            char where[512];
            sd_config_origin(c, "operating.speed", where, sizeof where);
            FAIL_KEY("friction.pinion_speed", "%.10g rpm disagrees with operating.speed = %.10g rpm (%s) (allowed: leave it out, or equal)",
                     p->op.ehl_speed_rpm, n, where);
        }
        p->op.ehl_speed_rpm = n;
        p->op.ehl_speed_from = SD_FROM_DERIVED;
    }

    double load = p->op.load;
    if (!transmission_error(p, c, &ks, load, err, errlen)) return NULL;
    sd_friction_spec fs = sd_friction_spec_none();
    fs.model = (sd_friction_model)sd_config_get_enum(c, "friction.model");
    fs.mu = sd_config_get_double(c, "friction.mu");
    fs.paper_back_sign = sd_config_get_enum(c, "friction.back_sign") == 1;
    if (fs.model == SD_FRICTION_EHL) {
        double W = sd_scales_mean_force(&p->scales, load);
        if (!(W > 0.0))
            FAIL_KEY(p->op.load_from == SD_FROM_DERIVED ? "operating.torque" : "model.load",
                     "friction.model = ehl needs a positive load (allowed: > 0)");
        sd_friction_spec e = sd_friction_spec_ehl(&p->geom, W, p->op.ehl_speed_rpm * M_PI / 30.0,
                                                  sd_config_get_double(c, "friction.viscosity"));
        e.paper_back_sign = fs.paper_back_sign;
        fs = e;
    }
    p->fric = sd_mesh_friction_alloc(&p->geom, &fs, why, sizeof why);
    if (!p->fric) FAIL_KEY(fs.model == SD_FRICTION_CONSTANT ? "friction.mu" : "friction.model", "%s", why);

    sd_gear_params gp = {0};
    gp.omega = p->op.omega;
    gp.load = load;
    gp.damping = p->op.damping;
    /* Only the harmonic model has a separate kinematic error: the loaded
     * STE is carried by the loaded stiffness, the table by its callback. */
    gp.ste = p->ste_model == SD_STE_HARMONIC ? p->op.ste : 0.0;
    gp.ste_phase = sd_config_get_double(c, "model.phase");
    gp.mesh_phase = sd_config_get_double(c, "model.mesh_phase");
    gp.backlash = p->op.backlash;
    gp.impact = sd_config_get_bool(c, "impact.enabled");
    gp.restitution = sd_config_get_double(c, "impact.restitution");
    gp.hertz_ratio = p->scales.kappa;
    gp.hertz_constant = (sd_hertz_constant)sd_config_get_enum(c, "impact.time_constant");
    gp.profile = (sd_impact_profile)sd_config_get_enum(c, "impact.profile");
    gp.switching_start = (sd_switching_start)sd_config_get_enum(c, "impact.switching_start");
    gp.stick_velocity = sd_config_get_double(c, "impact.stick_velocity");
    gp.boundary = (sd_boundary_model)sd_config_get_enum(c, "impact.boundary");
    gp.dissipation = (sd_dissipation_law)sd_config_get_enum(c, "impact.dissipation");
    /* A contact of finite duration needs its entry and exit located; the
     * rk4-paper step-end reclassification cannot resolve it. */
    /* The closed form replaces the located steps; the paper's fixed steps
     * have none to replace (it was silently ignored there). */
    if (sd_config_get_bool(c, "solver.exact_linear") && sd_config_get_enum(c, "solver.method") == SD_METHOD_RK4_PAPER)
        FAIL_KEY("solver.exact_linear", "the closed form replaces event-located steps, which rk4-paper does not take "
                                        "(allowed: false with rk4-paper, or true with auto, dop853, dopri5 or rk4)");
    if (gp.boundary == SD_BOUNDARY_COMPLIANT && sd_config_get_enum(c, "solver.method") == SD_METHOD_RK4_PAPER)
        FAIL_KEY("impact.boundary", "compliant boundary impacts need an event-locating solver.method (allowed: "
                                    "instantaneous with rk4-paper, or compliant with auto, dop853, dopri5 or rk4)");

    /* Each source writes at most its cap and returns its full count.
     * friction none: h = 1 exactly, the model's own unit factor (no table
     * look-ups), and the friction reversals (pitch crossings) are no
     * breakpoints: nothing changes there, and a breakpoint costs a step. */
    int unit = fs.model == SD_FRICTION_NONE;
    double breaks[2 * 3 + 8 + 32];
    size_t nb = 0;
    for (int flank = 0; flank < 2 && !unit; ++flank)
        nb += at_most(sd_mesh_friction_breaks(p->fric, flank, breaks + nb, 3), 3);
    size_t nk = sd_stiffness_breaks(p->stiff, breaks + nb, 8);
    if (nk > 8) FAIL_KEY("stiffness.table", "more than 8 jumps in the stiffness table (allowed: at most 8)");
    nb += nk;
    if (p->tca) nb += at_most(sd_tca_cycle_breaks(p->tca, breaks + nb, 32), 32);
    sd_mesh_cycle cyc = {p->geom.contact_ratio, p->tca ? loaded_stiffness_fn : stiffness_fn,
                         unit ? NULL : friction_drive_fn, unit ? NULL : friction_back_fn, p, breaks, nb, 1,
                         p->ste ? table_curvature_fn : p->tca ? loaded_curvature_fn : NULL};
    if (p->rev) {
        cyc.stiffness = revolution_fn;
        cyc.cycles = sd_revolution_cycles(p->rev);
    } else if (p->ste_cycles > 1) {
        cyc.cycles = p->ste_cycles; /* the table's revolution; k(s) repeats within it */
    }
    p->model = sd_gear_model_alloc(&gp, &cyc, why, sizeof why);
    if (!p->model) {
        const char *key = strstr(why, "friction") ? "friction.mu" : strstr(why, "stiffness") ? "stiffness.model" : "model.omega";
        FAIL_KEY(key, "%s", why);
    }
    return p;
}

const sd_geometry *sd_pair_get_geometry(const sd_pair *p) { return &p->geom; }
const sd_stiffness *sd_pair_get_stiffness(const sd_pair *p) { return p->stiff; }
const sd_revolution *sd_pair_get_revolution(const sd_pair *p) { return p->rev; }
const sd_mesh_friction *sd_pair_get_friction(const sd_pair *p) { return p->fric; }
const sd_scales *sd_pair_get_scales(const sd_pair *p) { return &p->scales; }
const sd_gear_model *sd_pair_get_model(const sd_pair *p) { return p->model; }
const sd_tca_cycle *sd_pair_get_tca(const sd_pair *p) { return p->tca; }
const sd_ste_fit *sd_pair_get_ste_table(const sd_pair *p) { return p->ste; }
sd_ste_model sd_pair_get_ste_model(const sd_pair *p) { return p->ste_model; }

int sd_pair_tca_at(const sd_pair *p, double W, double s, sd_tca_point *out)
{
    return sd_tca_at(&p->geom, &p->pe, &p->relief, W, s, out);
}

sd_tca_cycle *sd_pair_tca_alloc(const sd_pair *p, double W, char *err, size_t errlen)
{
    return sd_tca_cycle_alloc(&p->geom, &p->pe, &p->relief, W, 0, 0.0, err, errlen);
}

const char *sd_config_period_unit(const sd_config *c, char *buf, size_t n)
{
    /* the revolving gear: the faulty one, else that of a table over a revolution */
    int fg = (int)sd_config_get_enum(c, "fault.gear");
    if (!fg && sd_config_get_enum(c, "ste.model") == SD_STE_TABLE) fg = (int)sd_config_get_enum(c, "ste.table_period");
    if (!fg) {
        snprintf(buf, n, "mesh periods");
    } else {
        const char *gear = fg == 1 ? "pinion" : "gear";
        char key[32];
        snprintf(buf, n, "revolutions of the %s (1 revolution = %ld mesh periods)", gear,
                 sd_config_get_int(c, key_of(key, sizeof key, gear, "teeth")));
    }
    return buf;
}

void sd_write_period_unit(FILE *out, const sd_config *c)
{
    char buf[128];
    fprintf(out, "# period: %s\n", sd_config_period_unit(c, buf, sizeof buf));
}

const sd_operating_point *sd_pair_get_operating(const sd_pair *p) { return &p->op; }

/* Keys that change none of k_mean, m_e, D_c (the speed changes only
 * with model.omega and operating.speed, handled by sd_row_scales_at). */
static int scale_free(const char *key)
{
    static const char *const prefixes[] = {"model.", "impact.", "solver.", "output.", "initial.", "friction.",
                                           "operating.torque", "operating.ste", "operating.damping_ratio",
                                           "operating.speed", "scales.output_torque"};
    for (size_t i = 0; i < sizeof prefixes / sizeof *prefixes; ++i)
        if (!strncmp(key, prefixes[i], strlen(prefixes[i]))) return 1;
    return 0;
}

/* A row's force and length scales, speed [rpm] and mesh frequency [Hz]. */
static void row_scales_of(const sd_pair *p, double out[4])
{
    out[0] = p->scales.force;
    out[1] = p->scales.length;
    out[2] = p->op.speed_rpm;
    out[3] = sd_scales_mesh_frequency_hz(&p->scales, p->op.omega);
}

void sd_row_scales_init(sd_row_scales *r, const sd_config *c, const char *const *keys, int n)
{
    memset(r, 0, sizeof *r);
    r->c = c;
    r->n = n < 2 ? n : 2;
    r->fast = 1;
    for (int i = 0; i < r->n; ++i) {
        r->keys[i] = keys[i];
        if (!scale_free(keys[i])) r->fast = 0;
    }
}

int sd_row_scales_at(sd_row_scales *r, const double *values, double out[4])
{
    if (r->fast) {
        if (!r->have_base) {
            r->have_base = 1;
            char err[512];
            sd_pair *own = r->pair ? NULL : sd_pair_from_config(r->c, err, sizeof err);
            const sd_pair *p = r->pair ? r->pair : own;
            for (int i = 0; i < 4; ++i) r->base[i] = NAN;
            r->rpm_per_omega = r->hz_per_rpm = NAN;
            if (p) {
                row_scales_of(p, r->base);
                r->rpm_per_omega = sd_scales_rpm_at_omega(&p->scales, 1.0);
                r->hz_per_rpm = p->scales.teeth_pinion / 60.0;
            }
            sd_pair_free(own);
        }
        memcpy(out, r->base, sizeof r->base);
        for (int i = 0; i < r->n; ++i) {
            if (!strcmp(r->keys[i], "model.omega")) out[2] = values[i] * r->rpm_per_omega;
            else if (!strcmp(r->keys[i], "operating.speed")) out[2] = values[i];
            else continue;
            out[3] = out[2] * r->hz_per_rpm;
        }
        return isfinite(out[0]) ? 0 : 1;
    }
    if (r->have_last && r->last_values[0] == values[0] && (r->n < 2 || r->last_values[1] == values[1])) {
        memcpy(out, r->last, sizeof r->last);
        return isfinite(out[0]) ? 0 : 1;
    }
    int rc = sd_pair_row_scales(r->c, r->keys, values, r->n, out);
    r->have_last = 1;
    for (int i = 0; i < r->n; ++i) r->last_values[i] = values[i];
    memcpy(r->last, out, sizeof r->last);
    return rc;
}

int sd_pair_row_scales(const sd_config *c, const char *const *keys, const double *values, int n, double out[4])
{
    for (int i = 0; i < 4; ++i) out[i] = NAN;
    sd_config *d = sd_config_copy(c);
    char err[1024], a[200];
    int rc = d ? 0 : 1;
    for (int i = 0; i < n && !rc; ++i) {
        snprintf(a, sizeof a, "%s=%.17g", keys[i], values[i]);
        rc = sd_config_set(d, a, err, sizeof err);
    }
    sd_pair *p = rc ? NULL : sd_pair_from_config(d, err, sizeof err);
    if (p) row_scales_of(p, out);
    sd_pair_free(p);
    sd_config_free(d);
    return p ? 0 : 1;
}

sd_sim_options sd_sim_options_from_config(const sd_config *c, const sd_gear_model *m)
{
    sd_sim_options o = sd_sim_options_default();
    o.solver.rtol = o.solver.atol = sd_config_get_double(c, "solver.tol");
    /* auto is resolved here, so that every analysis (and its record) sees
     * the method that runs. */
    o.solver.method = sd_method_resolve((sd_method)sd_config_get_enum(c, "solver.method"), o.solver.rtol);
    o.solver.exact_linear = sd_config_get_bool(c, "solver.exact_linear");
    o.solver.h_fixed = sd_method_is_adaptive(o.solver.method)
                           ? 0.0
                           : sd_gear_model_mesh_period(m) / (double)sd_config_get_int(c, "solver.steps_per_period");
    /* Run lengths count the model's periods (revolutions of the faulty gear
     * with fault.gear); the fixed step stays a fraction of a mesh period. */
    o.transient_periods = sd_config_get_int(c, "solver.transient");
    o.record_periods = sd_config_get_int(c, "solver.periods");
    o.max_events_per_period = sd_config_get_int(c, "solver.max_events_per_period");
    o.x0 = sd_config_get_double(c, "initial.x");
    o.v0 = sd_config_get_double(c, "initial.v");
    o.samples_per_period = (int)sd_config_get_int(c, "output.samples_per_period");
    o.spectrum_periods = sd_config_get_int(c, "output.spectrum_periods");
    o.period_tol = sd_config_get_double(c, "output.period_tol");
    o.max_period = (int)sd_config_get_int(c, "output.max_period");
    return o;
}
