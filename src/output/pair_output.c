/* pair_output.c — scales.csv, stiffness.csv and revolution.csv of a result
 * directory (spurdyn/pair_output.h): the configured pair's scales and mesh
 * cycle, so that the figures read them instead of building the pair. */
#include "spurdyn/pair_output.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "spurdyn/friction.h"
#include "spurdyn/output.h"
#include "spurdyn/revolution.h"
#include "spurdyn/scales.h"
#include "spurdyn/stiffness.h"
#include "spurdyn/tca.h"

#include "../util/fmt_g.h"

/* the samples of the mesh cycle and of a revolution (per mesh cycle) */
enum { CYCLE_POINTS = 1201, REV_PER_CYCLE = 240 };

/* A CSV row of n values with 17 digits, empty fields where not finite,
 * after a leading field lead (NULL: none). */
static void row(FILE *f, const char *lead, const double *v, size_t n)
{
    if (lead) fputs(lead, f);
    char text[SD_FMT_G_MAX];
    for (size_t i = 0; i < n; ++i) {
        if (i || lead) fputc(',', f);
        if (isfinite(v[i])) fwrite(text, 1, sd_fmt_g(text, v[i], 17), f);
    }
    fputc('\n', f);
}

static void write_scales(FILE *f, const sd_config *c, const sd_pair *p)
{
    const sd_scales *sc = sd_pair_get_scales(p);
    const sd_operating_point *op = sd_pair_get_operating(p);
    const sd_geometry *g = sd_pair_get_geometry(p);
    const sd_tca_cycle *tca = sd_pair_get_tca(p);
    const sd_revolution *rev = sd_pair_get_revolution(p);
    /* eta_T = T_p / T_g needs the output torque T_g the paper's section 6
     * fixes for its pair (MODEL.md 8); eta_T is affine in the load */
    int eta = sd_config_is_paper_pair(c) || sd_config_given(c, "scales.output_torque");
    double e0 = eta ? sd_scales_eta_T(sc, g, 0.0) : NAN, e1 = eta ? sd_scales_eta_T(sc, g, 1.0) : NAN;
    fputs("# the scales of the configured pair (MODEL.md 5): x = x_phys / length_m, F = F_phys / force_N, "
          "tau = omega_n_rad_s t; backlash and omega dimensionless; eta_T = eta_T_at_zero_load + eta_T_per_load * "
          "load (empty: no eta_T axis for this pair)\n",
          f);
    fputs("length_m,force_N,omega_n_rad_s,backlash,omega,speed_rpm_per_omega,mesh_frequency_hz,torque_Nm_per_load,"
          "eta_T_at_zero_load,eta_T_per_load,eta_T_critical,contact_ratio,k_mean_N_per_m,tca_load_N,"
          "revolution_cycles,revolution_k_mean_N_per_m\n",
          f);
    /* revolution_cycles is an integer (0 without a faulty gear): %.17g prints it as %d */
    const double v[] = {sc->length, sc->force, sc->omega_n, op->backlash, op->omega,
                        sd_scales_rpm_at_omega(sc, 1.0), sd_scales_mesh_frequency_hz(sc, op->omega),
                        sd_scales_torque_at_load(sc, 1.0), e0, e1 - e0, eta ? sc->eta_T_critical : NAN,
                        g->contact_ratio, sd_stiffness_mean(sd_pair_get_stiffness(p)),
                        tca ? sd_tca_cycle_load(tca) : NAN, rev ? sd_revolution_cycles(rev) : 0,
                        rev ? sd_revolution_healthy_mean(rev) : NAN};
    row(f, NULL, v, sizeof v / sizeof v[0]);
}

static void write_cycle(FILE *f, const sd_pair *p)
{
    const sd_stiffness *k = sd_pair_get_stiffness(p);
    const sd_mesh_friction *mf = sd_pair_get_friction(p);
    const sd_tca_cycle *tca = sd_pair_get_tca(p);
    double kmean = sd_stiffness_mean(k);
    fputs("# mesh cycle: s = 0 at mesh-in point A (dimensionless); k in N/um; loaded: the tip-relieved secant "
          "stiffness and the loaded contact analysis' shares at tca_load_N (scales.csv); L: load shares of the "
          "entering (1) and leaving (2) pair, empty out of contact; h: friction factors; the last row is evaluated "
          "at s = 1 - 1e-12\n",
          f);
    fputs("s,k_N_per_um,k_loaded_N_per_um,share1_loaded,share2_loaded,L1_drive,L2_drive,L1_back,L2_back,h_drive,"
          "h_back\n",
          f);
    for (int i = 0; i < CYCLE_POINTS; ++i) {
        double s = (double)i / (CYCLE_POINTS - 1), si = i == CYCLE_POINTS - 1 ? 1.0 - 1e-12 : s;
        sd_tca_point tp;
        int have = tca && sd_pair_tca_at(p, sd_tca_cycle_load(tca), si, &tp) == 0;
        sd_pair_friction d[2], b[2];
        sd_mesh_friction_pairs(mf, SD_FLANK_DRIVE, si, d);
        sd_mesh_friction_pairs(mf, SD_FLANK_BACK, si, b);
        const double v[] = {s, kmean * sd_stiffness_eval(k, si) / 1e6,
                            tca ? sd_tca_cycle_stiffness(tca, si) / 1e6 : NAN, have ? tp.share[0] : NAN,
                            have && tp.npairs == 2 ? tp.share[1] : NAN, d[0].in_contact ? d[0].L : NAN,
                            d[1].in_contact ? d[1].L : NAN, b[0].in_contact ? b[0].L : NAN,
                            b[1].in_contact ? b[1].L : NAN, sd_mesh_friction_factor(mf, SD_FLANK_DRIVE, si),
                            sd_mesh_friction_factor(mf, SD_FLANK_BACK, si)};
        row(f, NULL, v, sizeof v / sizeof v[0]);
    }
}

static void write_revolution(FILE *f, const sd_revolution *rev)
{
    int N = sd_revolution_cycles(rev);
    double kmean = sd_revolution_healthy_mean(rev);
    size_t n = (size_t)N * REV_PER_CYCLE + 1, nz = 4 * REV_PER_CYCLE + 1;
    fputs("# stiffness over a revolution of the faulty gear (s in mesh cycles, s = 0: the faulty pair enters at A) "
          "and a close-up s in [-1, 3]; k in N/um\n",
          f);
    fputs("part,s,k_faulty_N_per_um,k_healthy_N_per_um\n", f);
    for (size_t i = 0; i < n + nz; ++i) {
        int whole = i < n;
        double s = whole ? (double)N * (double)i / (double)(n - 1) : -1.0 + 4.0 * (double)(i - n) / (double)(nz - 1);
        double si = i == n - 1 ? N - 1e-12 : s; /* the revolution's last row just inside it */
        const double v[] = {s, kmean * sd_revolution_eval(rev, si) / 1e6,
                            kmean * sd_revolution_eval_healthy(rev, si) / 1e6};
        row(f, whole ? "revolution" : "closeup", v, 3);
    }
}

int sd_pair_output_write(const char *dir, const sd_config *c, const sd_pair *p, const char *command, char *err,
                         size_t errlen)
{
    sd_pair *own = NULL;
    if (!p && !(p = own = sd_pair_from_config(c, err, errlen))) return SD_ERR_INPUT;
    char *cfg = sd_config_text(c, 0);
    const sd_revolution *rev = sd_pair_get_revolution(p);
    static const char *const names[3] = {"scales.csv", "stiffness.csv", "revolution.csv"};
    int rc = 0;
    for (int k = 0; k < (rev ? 3 : 2) && !rc; ++k) {
        sd_outfile *o = sd_outfile_open(dir, names[k], err, errlen);
        if (!o) {
            rc = SD_ERR_IO;
            break;
        }
        FILE *f = sd_outfile_stream(o);
        char cmd[256];
        snprintf(cmd, sizeof cmd, "%s %.*s", command ? command : "", (int)(strchr(names[k], '.') - names[k]),
                 names[k]);
        sd_write_provenance(f, cmd, cfg ? cfg : "");
        if (k == 0) write_scales(f, c, p);
        else if (k == 1) write_cycle(f, p);
        else write_revolution(f, rev);
        rc = sd_outfile_commit(o, err, errlen) ? SD_ERR_IO : 0;
    }
    free(cfg);
    sd_pair_free(own);
    return rc;
}
