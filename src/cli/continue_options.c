/* continue_options.c — what `spurdyn continue` and `spurdyn continue2`
 * share (cli.h: cli_continue_options): the range, the period, the start,
 * the doubling depth, the step, the point budget, the tolerance and the
 * start sweep, with one error line each naming the command and the
 * option; the exit status of the driver and its skipped starts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "cli.h"

int cli_continue_options(const char *cmd, const cli_continue_texts *t, int nkeys, double v[4],
                         sd_continuation_options *co, sd_continue_run_options *ro)
{
    static const char *const names[4] = {"--from", "--to", "--from2", "--to2"};
    const char *const vals[4] = {t->from, t->to, t->from2, t->to2};
    for (int k = 0; k < 2 * nkeys; ++k)
        if (!vals[k] || cli_parse_real(vals[k], &v[k]))
            CLI_USAGE("%s: %s: '%s' (allowed: a real number)", cmd, names[k], vals[k] ? vals[k] : "");
    for (int k = 0; k < 2 * nkeys; k += 2)
        if (v[k] == v[k + 1])
            CLI_USAGE("%s: %s and %s are both %g (allowed: different values)", cmd, names[k], names[k + 1], v[k]);
    co->from = v[0], co->to = v[1];
    ro->param = t->param;
    ro->from = v[0], ro->to = v[1];
    long n;
    double r;
    if (t->period && (!cli_parse_long(t->period, &n) || n < 1 || n > 64))
        return cli_error("%s: --period: '%s' (allowed: integer in [1, 64])", cmd, t->period), EXIT_USAGE;
    co->orbit.period = t->period ? (int)n : 1;
    if (t->depth && (!cli_parse_long(t->depth, &n) || n < 0 || n > 8))
        return cli_error("%s: --pd-depth: '%s' (allowed: integer in [0, 8])", cmd, t->depth), EXIT_USAGE;
    if (t->depth) co->pd_depth = (int)n;
    if (t->max_points && (!cli_parse_long(t->max_points, &n) || n < 2 || n > 1000000))
        return cli_error("%s: --max-points: '%s' (allowed: integer in [2, 1000000])", cmd, t->max_points), EXIT_USAGE;
    if (t->max_points) co->max_points = n;
    if (t->ds && (cli_parse_real(t->ds, &r) || !(r > 0 && r <= 1)))
        return cli_error("%s: --ds: '%s' (allowed: real in (0, 1])", cmd, t->ds), EXIT_USAGE;
    if (t->ds) co->ds = r, co->ds_max = 5 * r;
    double tol = 1e-11;
    if (t->tol && (cli_parse_real(t->tol, &tol) || !(tol >= 1e-14 && tol <= 1e-8)))
        return cli_error("%s: --tol: '%s' (allowed: real in [1e-14, 1e-8])", cmd, t->tol), EXIT_USAGE;
    co->orbit.solver.rtol = co->orbit.solver.atol = tol;
    long sweep_points = 41;
    if (t->sweep_points && (!cli_parse_long(t->sweep_points, &sweep_points) || sweep_points < 2 || sweep_points > 100000))
        return cli_error("%s: --sweep-points: '%s' (allowed: integer in [2, 100000])", cmd, t->sweep_points), EXIT_USAGE;
    if (t->sweep_points && !t->start_sweep) return cli_error("%s: --sweep-points needs --start-sweep", cmd), EXIT_USAGE;
    double u0[2] = {NAN, NAN};
    if (t->start) {
        char *end;
        u0[0] = strtod(t->start, &end);
        if (end == t->start || *end != ',' || (u0[1] = strtod(end + 1, &end), *end) || !isfinite(u0[0]) ||
            !isfinite(u0[1]))
            return cli_error("%s: --start: '%s' (allowed: X,V with two reals)", cmd, t->start), EXIT_USAGE;
        if (t->start_sweep) return cli_error("%s: --start and --start-sweep exclude each other", cmd), EXIT_USAGE;
    }
    ro->period = co->orbit.period;
    ro->start = t->start ? 1 : t->start_sweep ? 2 : 0;
    ro->x = u0[0], ro->v = u0[1];
    ro->sweep_points = sweep_points;
    ro->pd_depth = co->pd_depth;
    ro->ds = co->ds;
    ro->max_points = co->max_points;
    ro->tol = tol;
    return 0;
}

int cli_continue_status(int status)
{
    return status == SD_CONTINUE_RUN_ERR_ARG         ? EXIT_USAGE
           : status == SD_CONTINUE_RUN_ERR_NUMERICAL ? EXIT_NUMERICAL
                                                     : EXIT_FAILURE_IO;
}

void cli_continue_skipped(void *ctx, const char *msg)
{
    fprintf(stderr, "spurdyn: %s: %s\n", ((const cli_progress *)ctx)->label, msg);
}
