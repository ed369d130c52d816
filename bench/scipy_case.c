/* scipy_case.c — spurdyn's side of bench/scipy_compare.py, integration only
 * (as the SciPy peer's timing is its integration loop only): the library
 * called directly on the peer's model, no output files. CPU time of the
 * process clock, the median of 5 timings of repeated runs (each >= 20 ms).
 *
 * Usage: scipy_case METHOD TOL EXACT PERIODS RECORD [SET ...]
 *   METHOD dopri5|dop853|auto, EXACT 0|1 (solver.exact_linear), SET: further
 *   section.key=value settings. Prints "cpu_seconds rhs_evals" and the last
 *   RECORD section points (x v per line). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/solver.h"

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int run(const sd_gear_model *m, const sd_solver_options *o, int periods, int record, double *pts,
               unsigned long *evals)
{
    double T = sd_gear_model_mesh_period(m);
    sd_gear_sim *g = sd_gear_sim_alloc(m, 0);
    sd_solver *s = g ? sd_solver_alloc(sd_gear_sim_system(g), o) : NULL;
    if (!s) {
        sd_gear_sim_free(g);
        return SD_ERR_NOMEM;
    }
    sd_solver_set_linear(s, sd_gear_sim_linear);
    double y0[2] = {0.0, 0.0};
    sd_gear_sim_start(g, 0.0, y0);
    sd_solver_reset(s, 0.0, y0);
    int rc = SD_OK;
    for (int p = 1; p <= periods && rc == SD_OK; ++p) {
        rc = sd_solver_advance(s, p * T, NULL);
        if (p > periods - record) memcpy(pts + 2 * (p - (periods - record) - 1), sd_solver_state(s), 2 * sizeof(double));
    }
    *evals = sd_solver_get_stats(s).rhs_evals;
    sd_solver_free(s);
    sd_gear_sim_free(g);
    return rc;
}

int main(int argc, char **argv)
{
    if (argc < 6) {
        fprintf(stderr, "usage: scipy_case METHOD TOL EXACT PERIODS RECORD [SET ...]\n");
        return 2;
    }
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *cfg = sd_config_alloc(schema, n);
    char err[512];
    for (int i = 6; i < argc; ++i)
        if (sd_config_set(cfg, argv[i], err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
    sd_pair *p = sd_pair_from_config(cfg, err, sizeof err);
    if (!p) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    sd_solver_options o = sd_solver_options_default();
    o.method = !strcmp(argv[1], "dop853") ? SD_METHOD_DOP853 : !strcmp(argv[1], "auto") ? SD_METHOD_AUTO : SD_METHOD_DOPRI5;
    o.rtol = o.atol = atof(argv[2]);
    o.exact_linear = atoi(argv[3]);
    int periods = atoi(argv[4]), record = atoi(argv[5]);
    if (periods < 1 || record < 1 || record > periods) return 2;
    double *pts = calloc(2 * (size_t)record, sizeof(double)), t[5];
    unsigned long ev = 0;
    int rc = SD_OK;
    for (int r = 0; r < 5; ++r) {
        double t0 = cpu_now();
        int reps = 0;
        do {
            rc = run(sd_pair_get_model(p), &o, periods, record, pts, &ev);
            ++reps;
        } while (rc == SD_OK && cpu_now() - t0 < 0.02);
        t[r] = (cpu_now() - t0) / reps;
    }
    if (rc != SD_OK) {
        fprintf(stderr, "scipy_case: %s\n", sd_status_string(rc));
        return 1;
    }
    qsort(t, 5, sizeof t[0], cmp);
    printf("%.6e %lu\n", t[2], ev);
    for (int i = 0; i < record; ++i) printf("%.17g %.17g\n", pts[2 * i], pts[2 * i + 1]);
    free(pts);
    sd_pair_free(p);
    sd_config_free(cfg);
    return 0;
}
