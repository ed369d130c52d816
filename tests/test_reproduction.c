/* test_reproduction.c — regenerates the spurdyn column of
 * docs/REPRODUCTION.md (the claims of the paper's sections 5 and 6) and
 * fails if the document differs from what the code produces.
 *
 * It runs the sweeps of Figs. 9, 11 and 13 at the documented resolution
 * (POINTS values, solver.periods = PERIODS) and the cases of Figs. 8a/b,
 * 10, 12 and 13, applies the detection rules of app/paper/paper.h and
 * compares each claim with the row of the same id in the document's table
 * between <!-- spurdyn-column:begin --> and <!-- spurdyn-column:end -->:
 * the match column exactly, the spurdyn column as text with its numbers
 * within the claim's tolerance (period names such as P2 compare exactly).
 * Mismatches with the paper are expected and printed; a difference
 * between the document and the code is a failure. It also checks that
 * examples/paper/ *.ini and examples/fig8a..e.ini hold the settings built
 * into `spurdyn paper`.
 *
 * The orbit column (whether an orbit of the claimed kind exists at the
 * paper's value) comes from the recorded continuation and basins runs; the
 * test checks that every row has one of its categories and recomputes it
 * where that costs seconds: A4 and C-10gh (a stable period-2 orbit at
 * ω = 0.938 and 0.95 beside the stable period-1 orbit the case from rest
 * reaches: "stable, coexisting"), A1 and R9-A1A2 (no period doubling and no
 * orbit of period > 1 on the branches of a continuation over [0.5, 0.88]
 * from a sweep's attractors: "none found on the followed branches"). */
#include "check.h"
#include "spurdyn/pair.h"
#include "spurdyn/output.h"
#include "../app/paper/paper.h"
#include "spurdyn/schema.h"
#include "spurdyn/simulate.h"
#include "spurdyn/sweep.h"
#include "spurdyn/continue_run.h"
#include "spurdyn/gear_family.h"
#include "spurdyn/orbit.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define POINTS 200
#define PERIODS "solver.periods=200"
#define DOC "docs/REPRODUCTION.md"

static sd_config *paper_config(const char *const *sets, int short_run)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *c = sd_config_alloc(schema, n);
    char err[512];
    if (!c || sd_paper_apply(c, sets, err, sizeof err) || (short_run && sd_config_set(c, PERIODS, err, sizeof err))) {
        fprintf(stderr, "config: %s\n", err);
        sd_config_free(c);
        return NULL;
    }
    return c;
}

/* The example file holds the same configuration as the built-in case. */
static void check_example(const char *path, const char *const *sets)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *a = sd_config_alloc(schema, n), *b = paper_config(sets, 0);
    char err[512];
    int rc = a && b ? sd_config_load_file(a, path, err, sizeof err) : -1;
    if (rc) fprintf(stderr, "%s: %s\n", path, rc > 0 ? err : "no config");
    char *ta = rc ? NULL : sd_config_text(a, 0), *tb = rc ? NULL : sd_config_text(b, 0);
    char what[256];
    snprintf(what, sizeof what, "%s agrees with the settings built into spurdyn paper", path);
    CHECK(ta && tb && !strcmp(ta, tb), what);
    free(ta);
    free(tb);
    sd_config_free(a);
    sd_config_free(b);
}

/* ----- comparison of a spurdyn cell ---------------------------------------- */

/* Splits s into its skeleton (numbers replaced by '#') and its numbers. A
 * number right after a letter (P2, 8a's 8 is not after a letter) belongs to
 * the skeleton. */
static size_t split(const char *s, char *skel, size_t slen, double *num, size_t nmax)
{
    size_t k = 0, n = 0;
    for (const char *p = s; *p;) {
        int after_letter = p > s && isalpha((unsigned char)p[-1]);
        int starts = isdigit((unsigned char)*p) || ((*p == '-' || *p == '.') && isdigit((unsigned char)p[1]));
        if (starts && !after_letter) {
            char *end;
            double v = strtod(p, &end);
            if (end > p) {
                if (n < nmax) num[n] = v;
                ++n;
                if (k + 1 < slen) skel[k++] = '#';
                p = end;
                continue;
            }
        }
        if (k + 1 < slen) skel[k++] = *p;
        ++p;
    }
    skel[k] = '\0';
    return n;
}

static int same_cell(const char *doc, const char *code, double tol)
{
    if (!strcmp(doc, code)) return 1;
    char sa[256], sb[256];
    double na[16], nb[16];
    size_t ka = split(doc, sa, sizeof sa, na, 16), kb = split(code, sb, sizeof sb, nb, 16);
    if (ka != kb || ka > 16 || strcmp(sa, sb)) return 0;
    for (size_t i = 0; i < ka; ++i)
        if (!(fabs(na[i] - nb[i]) <= tol + 1e-9 * fabs(nb[i]))) return 0;
    return 1;
}

static void trim(char *s)
{
    size_t n = strlen(s);
    while (n && isspace((unsigned char)s[n - 1])) s[--n] = '\0';
    size_t i = 0;
    while (s[i] && isspace((unsigned char)s[i])) ++i;
    memmove(s, s + i, n - i + 1);
}

typedef struct {
    char id[32], spurdyn[256], match[32], orbit[512];
    int used;
} doc_row;

/* Rows "| id | claim | paper | spurdyn | match | ... |" between the markers. */
static size_t read_doc(doc_row *rows, size_t max)
{
    FILE *f = fopen(DOC, "r");
    CHECK(f != NULL, DOC " is readable");
    if (!f) return 0;
    char line[4096];
    int in = 0;
    size_t n = 0;
    while (fgets(line, sizeof line, f)) {
        if (strstr(line, "<!-- spurdyn-column:begin -->")) {
            in = 1;
            continue;
        }
        if (strstr(line, "<!-- spurdyn-column:end -->")) break;
        if (!in || line[0] != '|' || strstr(line, "|---") || n >= max) continue;
        char *cells[8] = {0};
        int nc = 0;
        for (char *p = line + 1; *p && nc < 8;) {
            char *bar = strchr(p, '|');
            if (!bar) break;
            *bar = '\0';
            cells[nc++] = p;
            p = bar + 1;
        }
        if (nc < 5) continue;
        for (int i = 0; i < nc; ++i) trim(cells[i]);
        if (!strcmp(cells[0], "id")) continue;
        char what[128];
        snprintf(what, sizeof what, DOC ": row %.31s has 7 columns (with the orbit column)", cells[0]);
        CHECK(nc == 7, what);
        /* Cells may be wrapped in backticks in the document. */
        snprintf(rows[n].id, sizeof rows[n].id, "%.*s", (int)sizeof rows[n].id - 1, cells[0]);
        snprintf(rows[n].spurdyn, sizeof rows[n].spurdyn, "%s", cells[3]);
        snprintf(rows[n].match, sizeof rows[n].match, "%s", cells[4]);
        snprintf(rows[n].orbit, sizeof rows[n].orbit, "%s", nc > 5 ? cells[5] : "");
        rows[n].used = 0;
        ++n;
    }
    fclose(f);
    CHECK(in, DOC " has the spurdyn-column markers");
    return n;
}

/* ----- the orbit column ------------------------------------------------------ */

static const char *const orbit_kinds[] = {"stable, reached", "stable, coexisting", "unstable",
                                          "none found on the followed branches", "not examined", "—"};

static int starts_with(const char *s, const char *prefix) { return !strncmp(s, prefix, strlen(prefix)); }

/* Fig. 9's configuration with one more setting (NULL: none). */
static sd_config *fig9_config(const char *const *fig9, const char *extra)
{
    sd_config *c = paper_config(fig9, 1);
    char err[512];
    if (c && extra && sd_config_set(c, extra, err, sizeof err)) {
        fprintf(stderr, "config: %s\n", err);
        sd_config_free(c);
        return NULL;
    }
    return c;
}

/* The end state of the case run at omega from (x0, v0) (NULL: the preset's
 * initial state), as spurdyn simulate and spurdyn basins run it. */
static int end_state(const char *const *fig9, double omega, const char *x0, const char *v0, double *y)
{
    char set[64];
    snprintf(set, sizeof set, "model.omega=%.17g", omega);
    sd_config *c = fig9_config(fig9, set);
    char err[512];
    if (c && x0 && (sd_config_set(c, x0, err, sizeof err) || sd_config_set(c, v0, err, sizeof err))) {
        sd_config_free(c);
        return -1;
    }
    sd_pair *p = c ? sd_pair_from_config(c, err, sizeof err) : NULL;
    int rc = -1;
    if (p) {
        sd_sim_options so = sd_sim_options_from_config(c, sd_pair_get_model(p));
        sd_sim_summary s;
        rc = sd_simulate(sd_pair_get_model(p), &so, NULL, &s);
        y[0] = s.y_end[0], y[1] = s.y_end[1];
    }
    sd_pair_free(p);
    sd_config_free(c);
    return rc;
}

/* A genuine period-`period` orbit at omega by shooting from u0: stable (1),
 * unstable (0), or not found (-1). A period-2 solution that is a period-1
 * orbit counts as not found. */
static int shoot(const sd_family *f, double omega, int period, const double *u0, sd_orbit *orb)
{
    sd_orbit_options oo = sd_orbit_options_default();
    oo.period = period;
    double p[1] = {omega}, Pu[SD_ORBIT_MAX_DIM];
    char err[512];
    if (sd_orbit_shoot(f, p, 0, u0, &oo, orb, err, sizeof err)) {
        fprintf(stderr, "shooting P%d at omega = %g: %s\n", period, omega, err);
        return -1;
    }
    oo.period = 1;
    if (period > 1 && (sd_orbit_map(f, p, orb->u, &oo, Pu, NULL, NULL, err, sizeof err) ||
                       fabs(Pu[0] - orb->u[0]) + fabs(Pu[1] - orb->u[1]) < 1e-3))
        return -1;
    printf("P%d at omega = %g: u = (%.9g, %.9g), |mu|max = %.6g, %s\n", period, omega, orb->u[0], orb->u[1],
           orb->mu_max_abs, orb->stable ? "stable" : "unstable");
    return orb->stable;
}

/* The category of the period-2 orbit at omega_case (0.95, Fig. 10g/h, from
 * §8's basin cell of its P2 attractor) and at omega (followed there from
 * omega_case along its branch), beside the period-1 orbit of the case from
 * rest. Returns the category at omega; *at_case that at omega_case. */
static const char *p2_category(const char *const *fig9, const sd_family *f, double omega_case, double omega,
                               const char **at_case)
{
    double y[2];
    sd_orbit o1, o2, oc;
    *at_case = "not examined";
    if (end_state(fig9, omega_case, NULL, NULL, y) || shoot(f, omega_case, 1, y, &o1) != 1) return "not examined";
    if (end_state(fig9, omega_case, "initial.x=-0.545", "initial.v=-0.818", y)) return "not examined";
    int s2 = shoot(f, omega_case, 2, y, &o2);
    *at_case = s2 < 0 ? "none found on the followed branches" : s2 ? "stable, coexisting" : "unstable";
    if (s2 < 0) return "not examined";
    /* Follow the period-2 branch to omega, then shoot there exactly. */
    sd_continuation_options co = sd_continuation_options_default();
    co.param = 0;
    co.from = omega_case, co.to = omega - 0.005;
    co.ds = 0.002, co.ds_max = 0.01;
    co.orbit.period = 2;
    co.max_points = 200;
    double base[1] = {omega_case};
    sd_continuation_result *r = NULL;
    char err[1024];
    int rc = sd_orbit_continue(f, base, o2.u, &co, &r, err, sizeof err);
    CHECK(rc == SD_FAMILY_OK && r && r->npoints > 1, "the period-2 branch of Fig. 9's case is followed from 0.95");
    const sd_orbit *near = NULL;
    for (size_t i = 0; r && i < r->npoints; ++i)
        if (r->points[i].branch == 0 && (!near || fabs(r->points[i].orbit.p - omega) < fabs(near->p - omega)))
            near = &r->points[i].orbit;
    int folds = 0;
    for (size_t i = 0; r && i < r->nbifs; ++i)
        folds += r->bifs[i].type == SD_BIF_FOLD || r->bifs[i].type == SD_BIF_PERIOD_DOUBLING;
    CHECK(folds == 0, "no fold or doubling on the period-2 branch between 0.95 and 0.933 (documented: 0.888, 1.0296)");
    const char *cat = "not examined";
    if (near && fabs(near->p - omega) < 0.01) {
        s2 = shoot(f, omega, 2, near->u, &oc);
        if (end_state(fig9, omega, NULL, NULL, y) || shoot(f, omega, 1, y, &o1) != 1) cat = "not examined";
        else cat = s2 < 0 ? "none found on the followed branches" : s2 ? "stable, coexisting" : "unstable";
    }
    sd_continuation_result_free(r);
    return cat;
}

/* "none found" for a period-2 orbit below `to` on the branches of a
 * continuation from a 21-value sweep's attractors over [from, to] with one
 * level of doubling (as `spurdyn paper --continuation`, restricted). */
static const char *no_p2_below(const char *const *fig9, double from, double to)
{
    sd_config *c = fig9_config(fig9, NULL);
    sd_continue_run_options o = sd_continue_run_options_default();
    o.param = "model.omega";
    o.from = from, o.to = to;
    o.start = 2;
    o.sweep_points = 21;
    o.pd_depth = 1;
    sd_continuation_result *r = NULL;
    char err[1024];
    int rc = c ? sd_continue_run(c, &o, &r, NULL, 0, err, sizeof err) : -1;
    if (rc) fprintf(stderr, "continue: %s\n", c ? err : "config");
    sd_config_free(c);
    if (rc || !r) return "not examined";
    double lo = INFINITY, hi = -INFINITY;
    int higher = 0, doublings = 0;
    for (size_t i = 0; i < r->npoints; ++i) {
        lo = fmin(lo, r->points[i].orbit.p), hi = fmax(hi, r->points[i].orbit.p);
        higher += r->points[i].orbit.period > 1;
    }
    for (size_t i = 0; i < r->nbifs; ++i) doublings += r->bifs[i].type == SD_BIF_PERIOD_DOUBLING;
    printf("continuation over [%g, %g]: %zu points on %d branches covering [%g, %g], %d of period > 1, %d doublings\n",
           from, to, r->npoints, r->nbranches, lo, hi, higher, doublings);
    /* The branches must cover the range, or "none" would mean "not looked". */
    const char *cat = lo <= from + 0.02 && hi >= to - 0.02 ? (higher || doublings ? "found" : "none found on the followed branches")
                                                           : "not examined";
    sd_continuation_result_free(r);
    return cat;
}

/* Every row's orbit cell has a category; the computed ones agree. */
static void check_orbit_column(const doc_row *rows, size_t nr, const char *const *fig9)
{
    for (size_t k = 0; k < nr; ++k) {
        int ok = 0;
        for (size_t j = 0; j < sizeof orbit_kinds / sizeof orbit_kinds[0]; ++j) ok |= starts_with(rows[k].orbit, orbit_kinds[j]);
        char what[700];
        snprintf(what, sizeof what, DOC ": claim %.31s: orbit column '%.511s' starts with a category", rows[k].id, rows[k].orbit);
        CHECK(ok, what);
    }
    const char *keys[1] = {"model.omega"};
    sd_config *c = fig9_config(fig9, NULL);
    char err[512];
    sd_gear_family *gf = c ? sd_gear_family_alloc(c, keys, 1, err, sizeof err) : NULL;
    sd_config_free(c);
    CHECK(gf != NULL, "the Fig. 9 gear family builds");
    if (!gf) return;
    const char *at95, *at938 = p2_category(fig9, sd_gear_family_get(gf), 0.95, 0.938, &at95);
    sd_gear_family_free(gf);
    const char *below = no_p2_below(fig9, 0.5, 0.88);
    struct {
        const char *id, *cat;
    } computed[] = {{"A4", at938}, {"C-10gh", at95}, {"A1", below}, {"R9-A1A2", below}};
    for (size_t i = 0; i < sizeof computed / sizeof computed[0]; ++i) {
        const doc_row *r = NULL;
        for (size_t k = 0; k < nr; ++k)
            if (!strcmp(rows[k].id, computed[i].id)) r = &rows[k];
        char what[700];
        snprintf(what, sizeof what, DOC ": claim %s: orbit column '%.511s', the computation gives '%.60s'", computed[i].id,
                 r ? r->orbit : "(no row)", computed[i].cat);
        CHECK(r && starts_with(r->orbit, computed[i].cat) && strcmp(computed[i].cat, "not examined"), what);
    }
}

int main(void)
{
    size_t ncases, nsweeps;
    const sd_paper_case *cases = sd_paper_cases(&ncases);
    const sd_paper_sweep *sweeps = sd_paper_sweeps(&nsweeps);

    /* The example files. */
    for (size_t i = 0; i < ncases; ++i) {
        char path[256];
        if (!strncmp(cases[i].name, "fig8", 4)) snprintf(path, sizeof path, "examples/%s.ini", cases[i].name);
        else snprintf(path, sizeof path, "examples/paper/%s.ini", cases[i].name);
        check_example(path, cases[i].sets);
    }
    for (size_t i = 0; i < nsweeps; ++i) {
        char path[256];
        snprintf(path, sizeof path, "examples/paper/%s.ini", sweeps[i].name);
        check_example(path, sweeps[i].sets);
    }

    /* The sweeps. */
    sd_sweep_result *res[3] = {NULL, NULL, NULL};
    sd_pair *pair11 = NULL;
    for (size_t k = 0; k < nsweeps && k < 3; ++k) {
        const sd_paper_sweep *w = &sweeps[k];
        sd_config *c = paper_config(w->sets, 1);
        CHECK(c != NULL, w->name);
        if (!c) continue;
        sd_sweep_options o = sd_sweep_options_default();
        o.param = w->param;
        o.from = w->from;
        o.to = w->to;
        o.points = POINTS;
        o.directions = SD_SWEEP_UP;
        o.impact = w->impact;
        o.tle = w->tle;
        char err[512];
        int rc = sd_sweep_check(c, &o, err, sizeof err);
        if (!rc) rc = sd_sweep_run(c, &o, &res[k], err, sizeof err);
        if (rc) fprintf(stderr, "%s: %s\n", w->name, res[k] ? res[k]->fault : err);
        CHECK(rc == SD_SWEEP_OK, "paper sweep runs to its end");
        if (!strcmp(w->name, "fig11")) pair11 = sd_pair_from_config(c, err, sizeof err);
        sd_config_free(c);
    }

    /* The cases (impact on; the claims use no impact-free case). */
    sd_sim_summary (*sums)[2] = calloc(ncases, sizeof *sums);
    unsigned char *have = calloc(ncases, 1);
    long periods = 0;
    for (size_t i = 0; sums && have && i < ncases; ++i) {
        if (!strcmp(cases[i].name, "fig8c") || !strcmp(cases[i].name, "fig8d") || !strcmp(cases[i].name, "fig8e"))
            continue; /* tests/test_fig8.c covers them */
        sd_config *c = paper_config(cases[i].sets, 1);
        char err[512];
        sd_pair *p = c ? sd_pair_from_config(c, err, sizeof err) : NULL;
        CHECK(p != NULL, cases[i].name);
        if (p) {
            sd_sim_options so = sd_sim_options_from_config(c, sd_pair_get_model(p));
            periods = so.record_periods;
            int rc = sd_simulate(sd_pair_get_model(p), &so, NULL, &sums[i][0]);
            CHECK(rc == SD_OK, cases[i].name);
            have[i] = rc == SD_OK;
        }
        sd_pair_free(p);
        sd_config_free(c);
    }

    sd_paper_data d = {.sweep = {res[0], res[1], res[2]},
                       .cases = (const sd_sim_summary(*)[2])sums,
                       .have = have,
                       .record_periods = periods,
                       .eta_T_critical = 0.0};
    CHECK(pair11 != NULL, "the Fig. 11 pair builds");
    if (pair11) {
        const sd_scales *sc = sd_pair_get_scales(pair11);
        const sd_geometry *g = sd_pair_get_geometry(pair11);
        d.eta_T_critical = sc->eta_T_critical;
        d.load_at_critical = sd_scales_load_at_eta_T(sc, g, sc->eta_T_critical);
        d.eta_T_at_lo = sd_scales_eta_T(sc, g, 0.02);
        d.eta_T_at_hi = sd_scales_eta_T(sc, g, 0.2);
    }
    size_t n = sd_paper_claims(&d, NULL, 0);
    sd_paper_claim *cl = calloc(n, sizeof *cl);
    CHECK(cl != NULL, "claims");
    if (!cl) return check_report("test_reproduction");
    sd_paper_claims(&d, cl, n);

    /* Print the table (every claim, matching the paper or not). */
    int yes = 0, partly = 0;
    printf("spurdyn column at %d points, %s:\n| id | claim | paper | spurdyn | match |\n|---|---|---|---|---|\n", POINTS,
           PERIODS);
    for (size_t i = 0; i < n; ++i) {
        printf("| %s | %s | %s | %s | %s |\n", cl[i].id, cl[i].claim, cl[i].paper, cl[i].spurdyn,
               sd_paper_match_name(cl[i].match));
        yes += cl[i].match == SD_MATCH_YES;
        partly += cl[i].match == SD_MATCH_PARTLY;
        CHECK(cl[i].match != SD_MATCH_NOT_RUN, cl[i].id);
    }
    printf("%d of %zu claims reproduced, %d partly\n", yes, n, partly);

    /* Compare with the document. */
    doc_row rows[256];
    size_t nr = read_doc(rows, sizeof rows / sizeof rows[0]);
    for (size_t i = 0; i < n; ++i) {
        doc_row *r = NULL;
        for (size_t k = 0; k < nr; ++k)
            if (!strcmp(rows[k].id, cl[i].id)) {
                CHECK(!rows[k].used, "each claim id appears once in " DOC);
                r = &rows[k];
                r->used = 1;
            }
        char what[600];
        snprintf(what, sizeof what, DOC ": claim %s has a row", cl[i].id);
        CHECK(r != NULL, what);
        if (!r) continue;
        snprintf(what, sizeof what, DOC ": claim %s: spurdyn column '%s', the code gives '%s' (tol %g)", cl[i].id,
                 r->spurdyn, cl[i].spurdyn, cl[i].tol);
        CHECK(same_cell(r->spurdyn, cl[i].spurdyn, cl[i].tol), what);
        snprintf(what, sizeof what, DOC ": claim %s: match column '%s', the code gives '%s'", cl[i].id, r->match,
                 sd_paper_match_name(cl[i].match));
        CHECK(!strcmp(r->match, sd_paper_match_name(cl[i].match)), what);
    }
    for (size_t k = 0; k < nr; ++k) {
        char what[128];
        snprintf(what, sizeof what, DOC ": row %.31s is a claim of the code", rows[k].id);
        CHECK(rows[k].used, what);
    }
    for (size_t k = 0; k < nsweeps; ++k)
        if (!strcmp(sweeps[k].name, "fig9")) check_orbit_column(rows, nr, sweeps[k].sets);

    free(cl);
    free(sums);
    free(have);
    sd_pair_free(pair11);
    for (int k = 0; k < 3; ++k) sd_sweep_result_free(res[k]);
    return check_report("test_reproduction");
}
