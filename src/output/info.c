/* info.c — the pair's summary quantities for `spurdyn info` and the Python
 * module's spurdyn.info() (spurdyn/info.h). */
#include "spurdyn/info.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/output.h"
#include "spurdyn/revolution.h"
#include "spurdyn/ste.h"
#include "spurdyn/tca.h"
#include "spurdyn/version.h"

/* Extremes of the physical stiffness in the double and single zones:
 * sampled, because a table or harmonic stiffness has no closed form. */
static void zone_extremes(const sd_stiffness *k, double eps, double out[4])
{
    double kav = sd_stiffness_mean(k);
    out[0] = out[2] = INFINITY;
    out[1] = out[3] = -INFINITY;
    for (int i = 0; i < 4000; ++i) {
        double s = (i + 0.5) / 4000.0, v = kav * sd_stiffness_eval(k, s);
        int z = s < eps - 1.0 ? 0 : 2;
        if (v < out[z]) out[z] = v;
        if (v > out[z + 1]) out[z + 1] = v;
    }
}

size_t sd_info_rows(const sd_config *c, const sd_pair *p, sd_info_row *rows)
{
    (void)c; /* every value comes from the built pair (its effective operating point) */
    const sd_geometry *g = sd_pair_get_geometry(p);
    const sd_stiffness *k = sd_pair_get_stiffness(p);
    const sd_scales *sc = sd_pair_get_scales(p);
    double kmin, kmax, kmin_p, kmax_p, z[4];
    sd_stiffness_range(k, &kmin, &kmax, &kmin_p, &kmax_p);
    zone_extremes(k, g->contact_ratio, z);
    sd_iso6336_stiffness iso;
    int iso_ok = sd_stiffness_iso6336(g, &iso) == 0;
    const sd_operating_point *op = sd_pair_get_operating(p);
    double load = op->load; /* the effective value: model.load, or from operating.torque */
    /* A faulty tooth (fault.gear): the period of the stiffness in mesh
     * cycles and its minimum over the revolution. */
    const sd_revolution *rev = sd_pair_get_revolution(p);
    double rev_min = kmin;
    if (rev) sd_revolution_range(rev, &rev_min, NULL);
    /* The loaded contact at model.load: the model's own analysis under
     * ste.model = loaded, else one of the unmodified PE mesh (NaN where
     * there is none: another stiffness model, or no positive load). */
    double eps_loaded = NAN, ste_loaded_pp = NAN, ste_pp = NAN, ste_residual = NAN;
    const sd_tca_cycle *tca = sd_pair_get_tca(p);
    sd_tca_cycle *own = NULL;
    double W = sd_scales_mean_force(sc, load);
    char err[300];
    if (!tca && sd_stiffness_get_model(k) == SD_STIFFNESS_PE && W > 0.0) tca = own = sd_pair_tca_alloc(p, W, err, sizeof err);
    if (tca) {
        double lo, hi;
        sd_tca_cycle_ste_range(tca, &lo, &hi);
        eps_loaded = sd_tca_cycle_contact_ratio(tca);
        ste_loaded_pp = (hi - lo) * 1e6;
    }
    switch (sd_pair_get_ste_model(p)) {
    case SD_STE_HARMONIC: ste_pp = 2.0 * fabs(op->ste) * sc->length * 1e6; break;
    case SD_STE_LOADED: ste_pp = ste_loaded_pp; break;
    case SD_STE_TABLE: {
        double lo, hi;
        sd_ste_fit_range(sd_pair_get_ste_table(p), &lo, &hi);
        ste_pp = (hi - lo) * 1e6;
        ste_residual = sd_ste_fit_residual(sd_pair_get_ste_table(p)) * 1e6;
        break;
    }
    }
    sd_tca_cycle_free(own);
    const sd_info_row all[] = {
        {"contact_ratio", "", "contact ratio", g->contact_ratio},
        {"base_pitch", "m", "base pitch", g->base_pitch},
        {"centre_distance", "m", "centre distance", g->centre_distance},
        {"r_pitch_pinion", "m", "pitch radius, pinion", g->r_pitch[0]},
        {"r_pitch_gear", "m", "pitch radius, gear", g->r_pitch[1]},
        {"r_base_pinion", "m", "base radius, pinion", g->r_base[0]},
        {"r_base_gear", "m", "base radius, gear", g->r_base[1]},
        {"r_tip_pinion", "m", "tip radius, pinion", g->r_tip[0]},
        {"r_tip_gear", "m", "tip radius, gear", g->r_tip[1]},
        {"r_root_pinion", "m", "root radius, pinion", g->r_root[0]},
        {"r_root_gear", "m", "root radius, gear", g->r_root[1]},
        {"loa_N1N2", "m", "line of action N1N2", g->loa_length},
        {"pos_A", "m", "N1A (mesh-in)", g->pos_A},
        {"pos_B", "m", "N1B (double -> single)", g->pos_B},
        {"pos_P", "m", "N1P (pitch point)", g->pos_P},
        {"pos_C", "m", "N1C (single -> double)", g->pos_C},
        {"pos_Mo", "m", "N1Mo (mesh-out)", g->pos_Mo},
        {"eta_A_drive", "", "eta_A, drive flank", g->eta_A[0]},
        {"eta_D_drive", "", "eta_D, drive flank", g->eta_D[0]},
        {"eta_A_back", "", "eta_A, back flank", g->eta_A[1]},
        {"eta_D_back", "", "eta_D, back flank", g->eta_D[1]},
        {"k_mean", "N/m", "mean mesh stiffness k_av", sd_stiffness_mean(k)},
        {"k_min", "N/m", "minimum mesh stiffness", kmin_p},
        {"k_max", "N/m", "maximum mesh stiffness", kmax_p},
        {"k_double_min", "N/m", "double-pair zone minimum", z[0]},
        {"k_double_max", "N/m", "double-pair zone maximum", z[1]},
        {"k_single_min", "N/m", "single-pair zone minimum", z[2]},
        {"k_single_max", "N/m", "single-pair zone maximum", z[3]},
        {"k_iso6336", "N/m", "ISO 6336-1 method B estimate (E* scaled)", iso_ok ? iso.k_mean : NAN},
        {"m_e", "kg", "equivalent mass m_e", sc->m_e},
        {"omega_n", "rad/s", "natural frequency omega_n", sc->omega_n},
        {"D_c", "m", "feature size D_c", sc->length},
        {"hertz_coefficient", "N/m^1.5", "Hertz coefficient K", sc->hertz},
        {"hertz_ratio", "", "kappa = K sqrt(D_c) / k_mean", sc->kappa},
        {"mean_force", "N", "mean mesh force at model.load", sd_scales_mean_force(sc, load)},
        {"eta_T", "", "torque ratio eta_T at model.load", sd_scales_eta_T(sc, g, load)},
        {"eta_T_critical", "", "[eta_T] = z_p / z_g", sc->eta_T_critical},
        {"F_B", "", "load at [eta_T] (F_B)", sd_scales_load_at_eta_T(sc, g, sc->eta_T_critical)},
        {"load_at_eta_T_0", "", "load at eta_T = 0", sd_scales_load_at_eta_T(sc, g, 0.0)},
        {"mesh_cycles_per_period", "", "mesh cycles per model period (fault.gear, ste.table_period)", (double)sd_gear_model_cycles(sd_pair_get_model(p))},
        {"k_min_revolution", "N/m", "minimum mesh stiffness over a revolution", rev_min * sd_stiffness_mean(k)},
        {"loaded_contact_ratio", "", "loaded contact ratio at model.load", eps_loaded},
        {"ste_loaded_pp", "um", "loaded STE peak-to-peak at model.load", ste_loaded_pp},
        {"ste_pp", "um", "excitation STE peak-to-peak (ste.model)", ste_pp},
        {"ste_fit_residual", "um", "table STE: rms residual of its Fourier fit", ste_residual},
    };
    size_t n = sizeof all / sizeof all[0];
    _Static_assert(sizeof all / sizeof all[0] <= SD_INFO_MAX_ROWS, "raise SD_INFO_MAX_ROWS");
    for (size_t i = 0; i < n; ++i) rows[i] = all[i];
    return n;
}

/* The [operating] / [model] key an effective value came from. */
const char *sd_info_source_text(int from, const char *given, const char *derived)
{
    return from == SD_FROM_DERIVED ? derived : from == SD_FROM_GIVEN ? given : "default";
}

size_t sd_info_effective(const sd_operating_point *op, sd_info_effective_row *r)
{
    const sd_info_effective_row rows[] = {
        {"model.omega", "speed_rpm", "rpm", "mesh frequency ratio omega / pinion speed", op->omega, op->speed_rpm,
         op->omega_from, "operating.speed"},
        {"model.load", "torque_Nm", "N m", "load Fbar / pinion torque", op->load, op->torque, op->load_from,
         "operating.torque"},
        {"model.ste", "ste_um", "um", "STE amplitude eps / in um", op->ste, op->ste_um, op->ste_from, "operating.ste"},
        {"model.damping", "damping_ratio", "", "damping zeta / damping ratio xi", op->damping, op->damping_ratio,
         op->damping_from, "operating.damping_ratio"},
        {"model.backlash", "backlash_um", "um", "half backlash D / total backlash", op->backlash, op->backlash_um,
         op->backlash_from, "operating.backlash"},
        {"scales.length", "D_c_um", "um", "feature size D_c", op->length_um, op->length_um, op->length_from,
         "operating.backlash / 2"},
    };
    memcpy(r, rows, sizeof rows);
    return sizeof rows / sizeof rows[0];
}

/* "name": v in a JSON object, after ", " unless it is the first member */
static void json_field(FILE *out, int first, const char *name, double v)
{
    fprintf(out, "%s\"%s\": ", first ? "" : ", ", name);
    sd_json_number(out, v, 12);
}

static void operating_json(FILE *out, const sd_config *c, const sd_operating_point *op, const sd_scales *sc)
{
    sd_info_effective_row r[SD_INFO_EFFECTIVE_ROWS];
    size_t n = sd_info_effective(op, r);
    fprintf(out, "  \"effective\": {");
    for (size_t i = 0; i < n; ++i) json_field(out, !i, r[i].key, r[i].dimless);
    fprintf(out, "},\n  \"effective_from\": {");
    for (size_t i = 0; i < n; ++i) fprintf(out, "%s\"%s\": \"%s\"", i ? ", " : "", r[i].key,
                                          sd_info_source_text(r[i].from, "given", r[i].derived));
    fprintf(out, "},\n  \"operating\": {");
    for (size_t i = 0; i < n; ++i) json_field(out, !i, r[i].phys_key, r[i].phys);
    static const char *const given[] = {"operating.torque", "operating.speed", "operating.backlash", "operating.ste",
                                        "operating.damping_ratio"};
    json_field(out, 0, "mesh_frequency_hz", sd_scales_mesh_frequency_hz(sc, op->omega));
    json_field(out, 0, "mean_force_N", sd_scales_mean_force(sc, op->load));
    json_field(out, 0, "ehl_speed_rpm", op->ehl_speed_rpm);
    fprintf(out, ", \"given\": [");
    int first = 1;
    for (size_t i = 0; i < sizeof given / sizeof *given; ++i)
        if (sd_config_given(c, given[i])) fprintf(out, "%s\"%s\"", first ? "" : ", ", given[i]), first = 0;
    fprintf(out, "]},\n  \"inertia\": {");
    for (int i = 0; i < 2; ++i) {
        const char *who = i ? "gear" : "pinion";
        int from = op->inertia_from[i];
        fprintf(out, "%s\"%s_kg_m2\": ", i ? ", " : "", who);
        sd_json_number(out, op->inertia[i], 12);
        fprintf(out, ", \"%s_from\": \"%s\"", who, sd_info_source_text(from, "given", "blank"));
        if (from == SD_FROM_DERIVED)
            fprintf(out, ", \"%s_blank\": {\"density_kg_m3\": %.10g, \"bore_mm\": %.10g, \"rim_mm\": %.10g, \"web_mm\": %.10g}",
                   who, op->blank[i].density, op->blank[i].bore * 1e3, op->blank[i].rim * 1e3, op->blank[i].web * 1e3);
    }
    fprintf(out, "},\n");
    fprintf(out, "  \"resonance_speeds_rpm\": {");
    json_field(out, 1, "omega_1", sd_scales_rpm_at_omega(sc, 1.0));
    json_field(out, 0, "omega_0.5", sd_scales_rpm_at_omega(sc, 0.5));
    json_field(out, 0, "omega_2", sd_scales_rpm_at_omega(sc, 2.0));
    fprintf(out, "},\n");
}

int sd_info_write_json(const sd_config *c, const sd_pair *p, FILE *out)
{
    char *cfg = sd_config_text(c, 0);
    if (!cfg) return SD_ERR_NOMEM;
    sd_info_row rows[SD_INFO_MAX_ROWS];
    size_t n = sd_info_rows(c, p, rows);
    fprintf(out, "{\n  \"version\": \"%s\",\n", SPURDYN_VERSION);
    for (size_t i = 0; i < n; ++i) {
        fprintf(out, "  \"%s\": ", rows[i].key);
        sd_json_number(out, rows[i].value, 12);
        fputs(",\n", out);
    }
    operating_json(out, c, sd_pair_get_operating(p), sd_pair_get_scales(p));
    fputs("  \"config\": ", out);
    sd_json_string(out, cfg);
    fputs("\n}\n", out);
    free(cfg);
    return 0;
}
