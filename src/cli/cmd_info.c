/* cmd_info.c — `spurdyn info`: geometry, mesh stiffness statistics and the
 * physical scales of the configured pair (spurdyn/info.h), as text or JSON. */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "spurdyn/info.h"
#include "spurdyn/pair.h"
#include "spurdyn/version.h"

static const char *help =
    "usage: spurdyn info [-c FILE] [--set section.key=value ...] [--json] [-q]\n"
    "Prints the geometry (radii, contact ratio, line-of-action points), the mesh\n"
    "stiffness (mean, extremes per zone), the physical scales (m_e, omega_n, D_c,\n"
    "Hertz ratio kappa) and the torque-ratio quantities of the paper's section 6,\n"
    "then the operating point in both worlds: each effective dimensionless value\n"
    "(model.omega, model.load, model.ste, model.damping, model.backlash,\n"
    "scales.length) with its physical value and where it came from (given,\n"
    "default, or derived from its [operating] key), the inertias (given, Table 1,\n"
    "or computed from the blank) and the pinion speeds of the resonances\n"
    "omega = 1, 1/2 and 2. --json: the same, the effective values in \"effective\".\n";

/* Where an inertia came from; a computed one names its blank. */
static const char *inertia_source(const sd_operating_point *op, const sd_geometry *g, int i, char *buf, size_t n)
{
    if (op->inertia_from[i] == SD_FROM_GIVEN) return "given";
    if (op->inertia_from[i] != SD_FROM_DERIVED) return "default (Table 1 as printed)";
    const sd_blank *b = &op->blank[i];
    int m = snprintf(buf, n, "blank: pitch-radius disc r_p = %.6g mm, b = %.6g mm, density %.6g kg/m^3, bore %.6g mm",
                     g->r_pitch[i] * 1e3, g->design.gear[i].face_width * 1e3, b->density, b->bore * 1e3);
    if (b->rim > 0.0 && m > 0 && (size_t)m < n)
        snprintf(buf + m, n - (size_t)m, ", web %.6g mm wide inside a rim at %.6g mm", b->web * 1e3, b->rim * 1e3);
    return buf;
}

static void print_operating_text(const sd_pair *p)
{
    const sd_operating_point *op = sd_pair_get_operating(p);
    const sd_scales *sc = sd_pair_get_scales(p);
    char buf[256];
    sd_info_effective_row r[SD_INFO_EFFECTIVE_ROWS];
    size_t n = sd_info_effective(op, r);
    printf("operating point (effective value, physical value, source)\n");
    for (size_t i = 0; i < n; ++i)
        printf("  %-44s %14.6g %14.6g %-4s %s\n", r[i].text, r[i].dimless, r[i].phys, r[i].unit,
               sd_info_source_text(r[i].from, r[i].key, r[i].derived));
    printf("  %-44s %14.6g %s\n", "mesh frequency", sd_scales_mesh_frequency_hz(sc, op->omega), "Hz");
    printf("  %-44s %14.6g %s\n", "mean mesh force", sd_scales_mean_force(sc, op->load), "N");
    printf("  %-44s %14.6g %s (%s)\n", "EHL friction speed", op->ehl_speed_rpm, "rpm",
           op->ehl_speed_from == SD_FROM_DERIVED ? "operating.speed"
           : op->ehl_speed_from == SD_FROM_GIVEN ? "friction.pinion_speed" : "default");
    for (int i = 0; i < 2; ++i)
        printf("  %-44s %14.6g kg m^2 (%s)\n", i ? "inertia, gear" : "inertia, pinion", op->inertia[i],
               inertia_source(op, sd_pair_get_geometry(p), i, buf, sizeof buf));
    static const double res[3] = {1.0, 0.5, 2.0};
    for (int i = 0; i < 3; ++i) {
        char t[64];
        snprintf(t, sizeof t, "pinion speed at omega = %g", res[i]);
        printf("  %-44s %14.6g rpm\n", t, sd_scales_rpm_at_omega(sc, res[i]));
    }
}

int cmd_info(int argc, char **argv)
{
    cli_options o;
    int rc = cli_start(argc, argv, "info", "json", help, &o);
    if (rc != CLI_GO_ON) return rc;
    sd_config *c = cli_load_config(&o);
    if (!c) return EXIT_USAGE;
    char err[1024];
    sd_pair *p = sd_pair_from_config(c, err, sizeof err);
    if (!p) {
        cli_message(err);
        sd_config_free(c);
        return EXIT_USAGE;
    }
    rc = EXIT_OK;
    if (cli_input_accepted(&o, c)) goto done; /* --check: valid, nothing run or written (cli.h) */
    if (o.json) {
        if (sd_info_write_json(c, p, stdout)) {
            cli_error("info: out of memory");
            rc = EXIT_FAILURE_IO;
        }
    } else {
        sd_info_row rows[SD_INFO_MAX_ROWS];
        size_t n = sd_info_rows(c, p, rows);
        printf("spurdyn %s — gear pair summary\n", SPURDYN_VERSION);
        for (size_t i = 0; i < n; ++i)
            printf("  %-44s %14.6g %s\n", rows[i].text, rows[i].value, rows[i].unit);
        print_operating_text(p);
    }
done:
    sd_pair_free(p);
    sd_config_free(c);
    return rc;
}
