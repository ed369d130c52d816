/* cmd_response.c — `spurdyn response`: a frequency (or any-parameter)
 * response curve with continuation (spurdyn/response.h) written to
 * DIR/response.csv and DIR/config.ini, atomically and with provenance;
 * --plot adds response.png. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "spurdyn/output.h"
#include "spurdyn/response.h"
#include "spurdyn/schema.h"
#include "spurdyn/version.h"

static const char *help =
    "usage: spurdyn response --param KEY --from A --to B --points N [--direction up|down|both]\n"
    "                        [--impact on|off|both] [--threads N] [-c FILE]\n"
    "                        [--set section.key=value ...] [-o DIR] [--plot] [-q]\n"
    "Response curve: the real-valued key KEY (e.g. model.omega for a frequency\n"
    "response) stepped over N values from A to B with state continuation, as\n"
    "'spurdyn sweep' (every value runs solver.transient + solver.periods mesh\n"
    "periods from the previous value's final state); up and down sweeps follow\n"
    "their own branches, so jumps and hysteresis show as differences.\n"
    "  --direction  up: A to B, down: B to A, both (default up)\n"
    "  --impact     on/off overrides impact.enabled, both runs each (default: as configured)\n"
    "  --threads N  worker threads (default: number of cores); at most one per\n"
    "               (direction, impact) segment; the output does not depend on N\n"
    "Writes to DIR (default out/):\n"
    "  response.csv  value,direction,impact,x_rms,x_peak,F_rms,F_peak,F_mean,\n"
    "                dynamic_factor,dte_rms,dte_rms_m,F_impact_peak\n"
    "                x_rms, F_rms: RMS of x and of the dynamic force F; x_peak, F_peak:\n"
    "                largest |x|, |F| (F_peak counts boundary-impact peaks); F_mean\n"
    "                counts the impulses of instantaneous impacts; dynamic_factor =\n"
    "                F_peak / F_mean (empty if F_mean <= 0); dte_rms: RMS of x - mean(x)\n"
    "                (units of D_c), dte_rms_m the same in metres (x scales.length);\n"
    "                F_impact_peak: largest |F| of a boundary impact (0: none; F_peak\n"
    "                comes from an impact where the two are equal); forces in units of\n"
    "                k_mean D_c (dimensionless)\n"
    "                then speed_rpm,mesh_frequency_hz,dte_rms_um,F_rms_N,F_peak_N,F_mean_N:\n"
    "                the pinion speed, mesh frequency, DTE and forces in physical units\n"
    "                (KEY's own unit: see the '# param:' line)\n"
    "  config.ini    the full effective configuration\n"
    "  scales.csv    the pair's scales, stiffness.csv its mesh cycle\n"
    "                (revolution.csv with fault.gear): what plot reads\n"
    "  --plot        also response.png (x_rms, DTE, F_peak and dynamic factor against\n"
    "                KEY; red impact on, blue off; up solid, down dashed) and stiffness.png\n"
    "Exit status: 0 ok, 2 bad input, 3 numerical fault at a value (the rows before\n"
    "it are kept, response.csv ends with '# INCOMPLETE: ...'), 1 output error.\n";

static void write_rows(FILE *f, const void *ctx)
{
    const sd_response_result *r = ctx;
    fputs("value,direction,impact,x_rms,x_peak,F_rms,F_peak,F_mean,dynamic_factor,dte_rms,dte_rms_m,F_impact_peak,"
          "speed_rpm,mesh_frequency_hz,dte_rms_um,F_rms_N,F_peak_N,F_mean_N\n", f);
    for (size_t i = 0; i < r->nrows; ++i) {
        const sd_response_row *w = &r->rows[i];
        char vb[40];
        fprintf(f, "%s,%s,%s", sd_sweep_format(w->value, vb, sizeof vb), w->direction == SD_SWEEP_DOWN ? "down" : "up",
                w->impact ? "on" : "off");
        const double v[] = {w->x_rms, w->x_peak, w->F_rms, w->F_peak, w->F_mean, w->dynamic_factor, w->dte_rms,
                            w->dte_rms_m, w->F_impact_peak, w->speed_rpm, w->mesh_frequency_hz, w->dte_rms_m * 1e6,
                            w->F_rms * w->force_scale, w->F_peak * w->force_scale, w->F_mean * w->force_scale};
        for (size_t k = 0; k < sizeof v / sizeof v[0]; ++k) /* non-finite (dynamic_factor, F_mean <= 0): empty */
            if (isfinite(v[k])) fprintf(f, ",%.12g", v[k]);
            else fputc(',', f);
        fputc('\n', f);
    }
}

int cmd_response(int argc, char **argv)
{
    int plot = cli_take_flag(&argc, argv, "--plot");
    sd_response_options ro = sd_response_options_default();
    cli_param_range_text rt = {0};
    const cli_value_option opts[] = {CLI_PARAM_RANGE_OPTIONS(rt), {NULL, NULL, NULL}};
    if (cli_take_values(&argc, argv, "response", opts)) return EXIT_USAGE;
    cli_options o;
    int rc = cli_start(argc, argv, "response", "o", help, &o);
    if (rc != CLI_GO_ON) return rc;
    cli_param_range pr;
    if (cli_parse_param_range("response", &rt, &pr)) return EXIT_USAGE;
    CLI_SET_PARAM_RANGE(ro, pr);

    sd_config *c = cli_load_config(&o);
    if (!c) return EXIT_USAGE;
    char err[1024], *cfg = NULL;
    const char *dir = NULL;
    sd_response_result *r = NULL;
    const char *bad = sd_response_check(c, &ro, err, sizeof err) ? err : NULL;
    if ((rc = cli_ready(&o, "response", c, bad, &dir)) != CLI_GO_ON) goto done;
    char args[512];
    cli_param_range_args(&rt, &pr, args, sizeof args);
    cfg = sd_config_text(c, 0);

    cli_progress bar;
    cli_progress_init(&bar, "response", o.quiet);
    ro.on_progress = cli_progress_update;
    ro.ctx = &bar;
    int src = sd_response_run(c, &ro, &r, err, sizeof err);
    cli_progress_done(&bar);
    rc = cli_exit_status(src);
    if (!r) {
        cli_error("response: %s", err);
        goto done;
    }
    int fault = src == SD_RESPONSE_ERR_FAULT;
    rc = fault ? cli_fault("response", r->status, r->fault) : EXIT_OK;
    char head[300];
    snprintf(head, sizeof head, "# param: %s [%s]\n", ro.param, sd_schema_unit(ro.param));
    const cli_table table = {"response.csv", "response", NULL, head, write_rows, r};
    int werr = cli_write_files(dir, "response", args, c, cfg, &table, 1, fault ? r->fault : NULL, err, sizeof err);
    if (!werr) werr = cli_write_pair_and_plots(dir, c, "response", plot, err, sizeof err);
    if (cli_files_done(&o, "response", werr, err, 0, &rc))
        printf("spurdyn %s response: %s (%zu of %zu values, %zu segment%s) -> %s/\n", SPURDYN_VERSION,
               src == SD_RESPONSE_OK ? "complete" : "INCOMPLETE", r->nrows, r->values_total, r->segments,
               r->segments == 1 ? "" : "s", dir);
done:
    sd_response_result_free(r);
    free(cfg);
    sd_config_free(c);
    return rc;
}
