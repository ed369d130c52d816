/* rk4_case.c — spurdyn's side of bench/rk4_compare.py's computation-only
 * comparison: the same 21-value sweep as `spurdyn sweep` (the library's
 * sd_sweep_run, one thread, direction up, impact off) without the CLI's
 * process start, checks and output files, as the peer's own timing covers
 * its sweep loop only (bench/peers/rk4_rect.c).
 *
 * Usage: rk4_case FROM TO POINTS [SET ...] [--points-only]
 *   SET: section.key=value settings; --points-only as the sweep's
 *   (sd_sweep_options.points_only: no uniform samples). Prints one line "value x v" per
 *   Poincaré point in row order (as bifurcation.csv) and, on stderr, the
 *   CPU seconds of sd_sweep_run. callgrind counts the sweep alone with
 *   --toggle-collect=sd_sweep_run. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "spurdyn/schema.h"
#include "spurdyn/sweep.h"

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: rk4_case FROM TO POINTS [SET ...] [--points-only]\n");
        return 2;
    }
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *cfg = sd_config_alloc(schema, n);
    char err[512];
    int points_only = 0;
    for (int i = 4; i < argc; ++i)
        if (!strcmp(argv[i], "--points-only")) {
            points_only = 1;
        } else if (sd_config_set(cfg, argv[i], err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
    sd_sweep_options o = sd_sweep_options_default();
    o.param = "model.omega";
    o.from = atof(argv[1]);
    o.to = atof(argv[2]);
    o.points = atol(argv[3]);
    o.directions = SD_SWEEP_UP;
    o.impact = SD_SWEEP_IMPACT_OFF;
    o.threads = 1;
    o.points_only = points_only;
    sd_sweep_result *r = NULL;
    double c0 = cpu_now();
    int rc = sd_sweep_run(cfg, &o, &r, err, sizeof err);
    double c1 = cpu_now();
    if (rc != SD_SWEEP_OK) {
        fprintf(stderr, "sweep failed (%d): %s\n", rc, r ? r->fault : err);
        sd_sweep_result_free(r);
        sd_config_free(cfg);
        return 1;
    }
    fprintf(stderr, "%.6f\n", c1 - c0);
    for (size_t i = 0; i < r->nrows; ++i) {
        const sd_sweep_row *w = &r->rows[i];
        for (size_t k = 0; k < w->poincare_count; ++k) {
            const double *p = r->poincare + 2 * (w->poincare_first + k);
            printf("%.17g %.17g %.17g\n", w->value, p[0], p[1]);
        }
    }
    sd_sweep_result_free(r);
    sd_config_free(cfg);
    return 0;
}
