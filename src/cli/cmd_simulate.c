/* cmd_simulate.c — `spurdyn simulate`: options, then one run written by
 * sd_simulate_to_dir (spurdyn/simulate_output.h), the HDF5 copy and, with
 * --plot, the figures. */
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"
#include "spurdyn/h5out.h"
#include "spurdyn/output.h"
#include "spurdyn/pair.h"
#include "spurdyn/plot.h"
#include "spurdyn/simulate_output.h"
#include "spurdyn/version.h"

static const char *help =
    "usage: spurdyn simulate [-c FILE] [--set section.key=value ...] [-o DIR] [--plot] [-q]\n"
    "Integrates the model through solver.transient periods, records\n"
    "solver.periods more and writes to DIR (default out/). A period is a mesh\n"
    "period, or with fault.gear one revolution of the faulty gear (every file\n"
    "with a period or section index says which in a '# period:' line):\n"
    "  timeseries.csv  tau, x, v, F, state, impact (output.samples_per_period per mesh period)\n"
    "  poincare.csv    n, tau, x, v once per period (section Gamma_n)\n"
    "  events.csv      tau, kind, x/v before and after, F_impact (the Hertz peak force of a\n"
    "                  boundary impact, units of k_mean D_c, + drive / - back; 0 otherwise)\n"
    "  impactmap.csv   n, tau, phase, v at every drive-side boundary impact (the section x = +D)\n"
    "  spectrum.csv    amplitude spectra of x and F (order = multiple of the mesh frequency)\n"
    "  summary.json    period, extremes, time fractions, event counts, ...\n"
    "  config.ini      the full effective configuration\n"
    "  scales.csv      the pair's scales, stiffness.csv its mesh cycle\n"
    "                  (revolution.csv with fault.gear): what plot reads\n"
    "  timeseries.h5   HDF5 copy of the time series, Poincare points and events\n"
    "                  (with the version and configuration as attributes)\n"
    "  --plot          also phase.png, poincare.png, force.png, spectrum.png and\n"
    "                  stiffness.png (see 'spurdyn plot --help')\n"
    "Exit status: 0 ok, 2 bad input, 3 numerical fault (partial results kept,\n"
    "summary.json says \"complete\": false), 1 output error.\n";

static const char *likely_cause(int status)
{
    switch (status) {
    case SD_ERR_EVENT_STORM: return "chattering at a boundary; raise impact.stick_velocity or solver.max_events_per_period";
    case SD_ERR_NONFINITE:
    case SD_ERR_DIVERGED: return "divergence; an unstable step (solver.steps_per_period) or too little damping";
    case SD_ERR_STEP_UNDERFLOW: return "a stiff or discontinuous force the event rules do not resolve";
    default: return "see docs/MODEL.md";
    }
}

int cmd_simulate(int argc, char **argv)
{
    cli_options o;
    int want_plot = cli_take_flag(&argc, argv, "--plot");
    int rc = cli_start(argc, argv, "simulate", "o", help, &o);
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
    const char *dir = NULL;
    if ((rc = cli_ready(&o, "simulate", c, NULL, &dir)) != CLI_GO_ON) goto done;
    rc = EXIT_OK;
    cli_progress bar;
    cli_progress_init(&bar, "simulate", o.quiet);
    sd_simout_options so = {.command = "simulate", .on_progress = cli_progress_update, .ctx = &bar};
    sd_sim_summary sum;
    int out = sd_simulate_to_dir(c, p, dir, &so, &sum, err, sizeof err);
    cli_progress_done(&bar);
    if (out == SD_SIMOUT_ERR_IO) {
        cli_error("simulate: %s", err);
        rc = EXIT_FAILURE_IO;
        goto done;
    }
    if (out == SD_SIMOUT_ERR_NUMERICAL) {
        cli_error("simulate: %s; likely cause: %s", err, likely_cause(sum.status));
        rc = EXIT_NUMERICAL;
    }
    /* The HDF5 copy of the samples and the figures (spurdyn/h5out.h, plot.h). */
    char *cfg = sd_config_text(c, 0);
    int werr = sd_sim_options_from_config(c, sd_pair_get_model(p)).samples_per_period > 0 &&
               sd_h5_write_timeseries(dir, cfg ? cfg : "", err, sizeof err);
    free(cfg);
    if (!werr && want_plot && sd_plot_all(dir, SD_PLOT_PNG, NULL, 0, err, sizeof err)) werr = 1;
    if (cli_files_done(&o, "simulate", werr, err, 0, &rc))
        printf("spurdyn %s simulate: %s (period %d%s, x in [%.6g, %.6g], F_max %.6g, disengaged %.1f%%, "
               "%lu switching impacts, %lu boundary impacts) -> %s/\n",
               SPURDYN_VERSION, sum.status == SD_OK ? "complete" : "INCOMPLETE", sum.period,
               sum.cycles > 1 ? " revolutions" : "", sum.x_min, sum.x_max,
               sum.F_max, 100.0 * sum.time_fraction[SD_STATE_DISENGAGED], sum.impacts,
               sum.events[SD_EV_DRIVE_MESH_IN] + sum.events[SD_EV_DRIVE_SEPARATION] +
                   sum.events[SD_EV_BACK_CONTACT_IN] + sum.events[SD_EV_BACK_SEPARATION],
               dir);
done:
    sd_pair_free(p);
    sd_config_free(c);
    return rc;
}
