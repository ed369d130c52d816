/* test_embed.c — spurdyn/embed.h, the layer the Python module calls: the
 * configuration errors, the tables of a simulation against the same run
 * through sd_simulate directly, the sweep's grid check and partial result,
 * the Lyapunov sum against the damping, and the result container itself
 * (growth, lookups). Run under ASan it also checks that every path frees
 * what it allocated. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "embed_result.h"
#include "spurdyn/embed.h"
#include "spurdyn/pair.h"
#include "spurdyn/simulate.h"

typedef struct {
    double pts[2 * 64];
    long n;
} points;

static int keep_point(void *ctx, long n, double tau, const double *y)
{
    (void)n;
    (void)tau;
    points *p = ctx;
    if (p->n < 64) {
        p->pts[2 * p->n] = y[0];
        p->pts[2 * p->n + 1] = y[1];
    }
    p->n++;
    return 0;
}

static const char *quick[] = {"solver.transient=40", "solver.periods=20", "model.omega=1.1"};

static void test_config_errors(void)
{
    char err[512];
    const char *bad[] = {"solver.periods=20", "model.omega=-1"};
    sd_config *c = sd_embed_config(NULL, bad, 2, err, sizeof err);
    CHECK(!c, "a bad value gives no configuration");
    CHECK(!strcmp(err, "--set model.omega=-1: out of range '-1' (allowed: real > 0, or empty: not given)"), err);
    c = sd_embed_config("/nonexistent/x.ini", NULL, 0, err, sizeof err);
    CHECK(!c && strstr(err, "/nonexistent/x.ini: cannot read"), err);
    c = sd_embed_config("", quick, 3, err, sizeof err);
    CHECK(c && !err[0], "\"\" is no INI file; the sets apply");
    CHECK(c && sd_config_get_double(c, "model.omega") == 1.1, "model.omega set");
    sd_config_free(c);
}

static void test_simulate_tables(void)
{
    char err[512];
    sd_config *c = sd_embed_config(NULL, quick, 3, err, sizeof err);
    sd_embed_result *r = NULL;
    CHECK(sd_embed_simulate(c, &r, err, sizeof err) == SD_EMBED_OK && r, err);
    if (!r) return;
    size_t pc = sd_embed_table_find(r, "poincare"), ts = sd_embed_table_find(r, "timeseries"),
           ev = sd_embed_table_find(r, "events");
    CHECK(pc != SD_EMBED_NONE && ts != SD_EMBED_NONE && ev != SD_EMBED_NONE, "poincare, timeseries, events");
    CHECK(sd_embed_table_find(r, "nothing") == SD_EMBED_NONE, "no table 'nothing'");
    CHECK(sd_embed_table_rows(r, pc) == 21, "periods + 1 Poincare points");
    CHECK(sd_embed_table_rows(r, ts) == 20 * 100 + 1, "100 samples per period and the end");
    CHECK(strstr(sd_embed_json(r), "\"complete\": true") != NULL, "summary.json text");
    /* The same run through the library's own API gives the same points. */
    sd_pair *p = sd_pair_from_config(c, err, sizeof err);
    sd_sim_options so = sd_sim_options_from_config(c, sd_pair_get_model(p));
    points pts = {.n = 0};
    sd_sim_sink sink = {.on_poincare = keep_point, .ctx = &pts};
    sd_sim_summary sum;
    CHECK(sd_simulate(sd_pair_get_model(p), &so, &sink, &sum) == SD_OK, "direct run");
    const double *x = sd_embed_column(r, pc, sd_embed_column_find(r, pc, "x"));
    const double *v = sd_embed_column(r, pc, sd_embed_column_find(r, pc, "v"));
    CHECK(pts.n == 21, "direct run: 21 points");
    for (long i = 0; i < pts.n && i < 21; ++i) {
        CHECK(x[i] == pts.pts[2 * i], "x equal to the direct run");
        CHECK(v[i] == pts.pts[2 * i + 1], "v equal to the direct run");
    }
    /* Categorical columns: levels in the order of the C enums. */
    size_t kind = sd_embed_column_find(r, ev, "kind");
    const char *lev = sd_embed_column_levels(r, ev, kind);
    CHECK(lev && !strncmp(lev, "none|drive_mesh_in|", 19), lev ? lev : "no levels");
    CHECK(sd_embed_column_levels(r, ev, sd_embed_column_find(r, ev, "tau")) == NULL, "tau is numeric");
    const double *state = sd_embed_column(r, ts, sd_embed_column_find(r, ts, "state"));
    int in_range = 1;
    for (size_t i = 0; i < sd_embed_table_rows(r, ts); ++i) in_range &= state[i] >= 0 && state[i] < SD_STATE_COUNT;
    CHECK(in_range, "state indices within the levels");
    sd_pair_free(p);
    sd_embed_result_free(r);
    sd_config_free(c);
}

static void test_sweep(void)
{
    char err[512];
    sd_config *c = sd_embed_config(NULL, quick, 2, err, sizeof err);
    sd_embed_result *r = (sd_embed_result *)&r; /* must be reset to NULL */
    const double off[3] = {1.0, 1.05, 1.3};
    CHECK(sd_embed_sweep(c, "model.omega", off, 3, NULL, NULL, 0, 1, &r, err, sizeof err) == SD_EMBED_ERR_INPUT,
          "off-grid values are bad input");
    CHECK(!r && strstr(err, "values[1] = 1.05"), err);
    const double grid[3] = {1.0, 1.15, 1.3};
    CHECK(sd_embed_sweep(c, "model.omega", grid, 3, NULL, NULL, 4, 1, &r, err, sizeof err) == SD_EMBED_ERR_INPUT &&
              !r && strstr(err, "flags = 4"),
          "unknown flag bits are bad input naming them");
    CHECK(sd_embed_sweep(c, "model.omega", grid, 3, "both", "off", 1, 2, &r, err, sizeof err) == SD_EMBED_OK, err);
    size_t rows = r ? sd_embed_table_find(r, "rows") : SD_EMBED_NONE;
    CHECK(rows != SD_EMBED_NONE && sd_embed_table_rows(r, rows) == 6, "2 directions x 3 values");
    if (rows != SD_EMBED_NONE) {
        const double *val = sd_embed_column(r, rows, 0), *dir = sd_embed_column(r, rows, 1);
        CHECK(val[0] == 1.0 && val[2] == 1.3 && dir[0] == 0 && val[3] == 1.3 && dir[3] == 1, "up then down");
        const double *tle = sd_embed_column(r, rows, sd_embed_column_find(r, rows, "tle"));
        CHECK(tle[0] < 0.0, "a periodic state has a negative TLE");
    }
    sd_embed_result_free(r);
    sd_config_free(c);
    /* An event storm part way: the rows before it. */
    const char *storm[] = {"model.omega=2.5", "solver.transient=30", "solver.periods=30",
                           "solver.max_events_per_period=10", "model.load=0.02"};
    c = sd_embed_config(NULL, storm, 5, err, sizeof err);
    const double ste[6] = {0, 0.6, 1.2, 1.8, 2.4, 3.0};
    int rc = sd_embed_sweep(c, "model.ste", ste, 6, "up", "on", 0, 1, &r, err, sizeof err);
    CHECK(rc == SD_EMBED_ERR_NUMERICAL && r, err);
    if (r) {
        /* The rows before the storm, and the message names the next value. */
        size_t kept = sd_embed_table_rows(r, sd_embed_table_find(r, "rows"));
        char want[64];
        snprintf(want, sizeof want, "numerical fault at model.ste = %g ", kept < 6 ? ste[kept] : NAN);
        CHECK(kept >= 1 && kept < 6 && strstr(err, want), "the values before the storm are kept, the storm's value named");
    }
    sd_embed_result_free(r);
    sd_config_free(c);
}

static void test_lyapunov_sum(void)
{
    /* No friction, impact or disengagement: divergence -zeta everywhere,
     * so lambda_1 + lambda_2 = -zeta (Liouville). */
    const char *sets[] = {"solver.transient=40", "solver.periods=30", "friction.mu=0", "impact.enabled=false",
                          "model.load=0.6", "model.ste=0.1", "model.damping=0.15"};
    char err[512];
    sd_config *c = sd_embed_config(NULL, sets, 7, err, sizeof err);
    sd_embed_result *r = NULL;
    CHECK(sd_embed_lyapunov(c, NULL, 2, &r, err, sizeof err) == SD_EMBED_OK && r, err);
    const char *s = r ? strstr(sd_embed_json(r), "\"exponent_sum\": ") : NULL;
    CHECK(s != NULL, "exponent_sum in the JSON");
    if (s) CHECK_CLOSE(strtod(s + 16, NULL), -0.15, 1e-8, "exponent sum = -zeta");
    sd_embed_result_free(r);
    r = NULL;
    CHECK(sd_embed_lyapunov(c, "two-trajectory", 2, &r, err, sizeof err) == SD_EMBED_ERR_INPUT && !r, err);
    sd_config_free(c);
}

static void test_container(void)
{
    sd_embed_result *r = sd_embed_result_new();
    CHECK(r && !strcmp(sd_embed_json(r), "{}") && sd_embed_ntables(r) == 0, "an empty result");
    const char *names[] = {"i", "sq"}, *levels[] = {NULL, NULL};
    size_t t = sd_embed_add_table(r, "t", 2, names, levels);
    CHECK(t == 0 && sd_embed_column(r, t, 0) == NULL, "an empty table has no data");
    for (int i = 0; i < 1000; ++i) {
        double row[2] = {i, (double)i * i};
        sd_embed_append(r, t, row);
    }
    const double *sq = sd_embed_column(r, t, sd_embed_column_find(r, t, "sq"));
    CHECK(sd_embed_table_rows(r, t) == 1000 && sq[999] == 998001.0 && sq[256] == 65536.0, "1000 rows kept");
    CHECK(sd_embed_column_find(r, t, "cube") == SD_EMBED_NONE, "no column 'cube'");
    FILE *f = sd_embed_json_open(r);
    fputs("{\"a\": 1}", f);
    CHECK(sd_embed_json_close(r, f) == 0 && !strcmp(sd_embed_json(r), "{\"a\": 1}"), "JSON kept");
    sd_embed_result_free(r);
}

int main(void)
{
    test_config_errors();
    test_simulate_tables();
    test_sweep();
    test_lyapunov_sum();
    test_container();
    return check_report("test_embed");
}
