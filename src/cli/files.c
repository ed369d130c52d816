/* files.c — what the commands that write a result directory share at its
 * end (cli.h): the result tables with their provenance and config.ini,
 * the pair's tables and figures, the line of a faulty result, and the one
 * order of precedence of the closing status. */
#include <stdio.h>

#include "cli.h"
#include "spurdyn/output.h"
#include "spurdyn/pair.h"
#include "spurdyn/pair_output.h"
#include "spurdyn/plot.h"
#include "spurdyn/status.h"
#include "spurdyn/version.h"

int cli_write_files(const char *dir, const char *cmd, const char *args, const sd_config *c, const char *cfg,
                    const cli_table *t, size_t n, const char *fault, char *err, size_t errlen)
{
    for (size_t k = 0; k <= n; ++k) {
        sd_outfile *f = sd_outfile_open(dir, k < n ? t[k].name : "config.ini", err, errlen);
        if (!f) return 1;
        FILE *s = sd_outfile_stream(f);
        if (k < n) {
            char what[1024];
            snprintf(what, sizeof what, "%s: %s", t[k].what, args);
            sd_write_provenance(s, what, cfg);
            if (t[k].period_unit) sd_write_period_unit(s, t[k].period_unit);
            if (t[k].head) fputs(t[k].head, s);
            t[k].rows(s, t[k].ctx);
            if (fault) fprintf(s, "# INCOMPLETE: %s\n", fault);
        } else {
            fprintf(s, "# spurdyn %s %s: the full effective configuration (%s)\n", SPURDYN_VERSION, cmd, args);
            sd_config_write(c, s, 1);
        }
        if (sd_outfile_commit(f, err, errlen)) return 1;
    }
    return 0;
}

int cli_write_pair_and_plots(const char *dir, const sd_config *c, const char *cmd, int plot, char *err, size_t errlen)
{
    if (sd_pair_output_write(dir, c, NULL, cmd, err, errlen)) return 1;
    return plot && sd_plot_all(dir, SD_PLOT_PNG, NULL, 0, err, errlen);
}

int cli_fault(const char *cmd, int status, const char *fault)
{
    int bad = status == SD_ERR_BADARG;
    cli_error("%s: %s at %s", cmd, bad ? "invalid configuration" : "numerical fault", fault);
    return bad ? EXIT_USAGE : EXIT_NUMERICAL;
}

int cli_files_done(const cli_options *o, const char *cmd, int werr, const char *err, int frc, int *rc)
{
    if (werr) {
        cli_error("%s: %s", cmd, err);
        if (*rc == EXIT_OK) *rc = EXIT_FAILURE_IO;
        return 0;
    }
    if (frc && *rc == EXIT_OK) {
        *rc = frc;
        return 0;
    }
    return !o->quiet;
}
