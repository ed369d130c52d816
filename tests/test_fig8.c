/* test_fig8.c — the five typical cases of the paper's Fig. 8 (§5.1), run
 * from examples/fig8a.ini … fig8e.ini with and without meshing impact.
 *
 * For every qualitative claim of §5.1 the table below holds the paper's
 * value and the value spurdyn gives. Where they agree the paper is the
 * independent expectation; where they disagree the row is marked and
 * docs/MODEL.md §"Fig. 8" explains why — the test asserts spurdyn's own
 * value there, so that any change of behaviour is seen, and prints the
 * whole table (match or not) rather than hiding a mismatch. */
#include "check.h"
#include "../app/paper/paper.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/simulate.h"

#include <stdio.h>
#include <string.h>

static void cases_text(unsigned m, char *buf, size_t n)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int i = 0; i < 8; ++i)
        if (m & (1u << i)) k += (size_t)snprintf(buf + k, n - k, "%s%d", k ? "," : "", i + 1);
}

static int run_case(const char *path, int impact, sd_sim_summary *s)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *c = sd_config_alloc(schema, n);
    char err[512];
    if (sd_config_load_file(c, path, err, sizeof err) ||
        sd_config_set(c, impact ? "impact.enabled=true" : "impact.enabled=false", err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        sd_config_free(c);
        return -1;
    }
    sd_pair *p = sd_pair_from_config(c, err, sizeof err);
    if (!p) {
        fprintf(stderr, "%s\n", err);
        sd_config_free(c);
        return -1;
    }
    sd_sim_options o = sd_sim_options_from_config(c, sd_pair_get_model(p));
    int rc = sd_simulate(sd_pair_get_model(p), &o, NULL, s);
    sd_pair_free(p);
    sd_config_free(c);
    return rc;
}

#define B(k) (1u << ((k) - 1))

typedef struct {
    char fig;
    const char *claim;
    unsigned paper_cases;   /* with impact, from the §5.1 text */
    int paper_back;         /* x reaches -D */
    int paper_period_imp, paper_period_free; /* -1: the paper does not say */
    unsigned spurdyn_cases; /* what spurdyn gives (with impact) */
    int spurdyn_back;
    int spurdyn_period_imp, spurdyn_period_free;
} fig8_row;

int main(void)
{
    /* Paper (§5.1):
     *  a: "all cases except 4 and 8"; x reaches -D (back-side separation 7).
     *  b: "all cases except 6 and 7"; back-side contact 4 after impact 8.
     *  c: cases 1, 2, 5, 6 (its text also describes disengagement 3, which
     *     case 2 presupposes); does not reach -D; period 2 with impact,
     *     period 1 without.
     *  d: 1, 2, 3, 5; no separation 6; period 1 with and without impact.
     *  e: only drive-side meshing 1 (with switching 5); period 1 both. */
    const fig8_row rows[] = {
        /* a without impact: still in its transient after the 500 periods of
         * the example (no period detected); from 2000 periods on it is the
         * period-6 orbit it had before the inline sine (docs/MODEL.md
         * §9.2b). The paper claims no period for a or b. */
        {'a', "Fig 8a", B(1) | B(2) | B(3) | B(5) | B(6) | B(7), 1, -1, -1,
         B(3) | B(6) | B(7), 1, 1, 0},
        /* b without impact: period 12 (as dopri5), the chaotic band's
         * attractor reached after rounding-level changes of the excitation
         * (docs/MODEL.md §9.2b). */
        {'b', "Fig 8b", B(1) | B(2) | B(3) | B(4) | B(5) | B(8), 1, -1, -1,
         B(1) | B(2) | B(3) | B(4) | B(5) | B(8), 1, 0, 12},
        {'c', "Fig 8c", B(1) | B(2) | B(3) | B(5) | B(6), 0, 2, 1,
         B(1) | B(2) | B(3) | B(5), 0, 0, 0},
        {'d', "Fig 8d", B(1) | B(2) | B(3) | B(5), 0, 1, 1,
         B(1) | B(2) | B(3) | B(5), 0, 1, 1},
        {'e', "Fig 8e", B(1) | B(5), 0, 1, 1,
         B(1), 0, 1, 1},
    };
    int matches = 0, claims = 0;
    printf("| case | claim | paper | spurdyn | match |\n|---|---|---|---|---|\n");
    for (size_t i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
        const fig8_row *r = &rows[i];
        char path[64];
        snprintf(path, sizeof path, "examples/fig8%c.ini", r->fig);
        sd_sim_summary on, off;
        CHECK(run_case(path, 1, &on) == SD_OK, "Fig. 8 case runs with impact");
        CHECK(run_case(path, 0, &off) == SD_OK, "Fig. 8 case runs without impact");
        unsigned got = sd_paper_motion_cases(&on, 1);
        char a[32], b[32];
        cases_text(r->paper_cases, a, sizeof a);
        cases_text(got, b, sizeof b);
        printf("| %s | motion cases (Fig. 5) with impact | %s | %s | %s |\n", r->claim, a, b,
               got == r->paper_cases ? "yes" : "no");
        printf("| %s | x reaches -D | %s | %s | %s |\n", r->claim, r->paper_back ? "yes" : "no",
               on.reaches_back ? "yes" : "no", on.reaches_back == r->paper_back ? "yes" : "no");
        claims += 2;
        matches += (got == r->paper_cases) + (on.reaches_back == r->paper_back);
        CHECK(got == r->spurdyn_cases, "motion cases as recorded (paper's where they match)");
        CHECK(on.reaches_back == r->spurdyn_back, "reaching -D as recorded");
        if (r->paper_period_imp >= 0) {
            printf("| %s | period with / without impact | %d / %d | %d / %d | %s |\n", r->claim, r->paper_period_imp,
                   r->paper_period_free, on.period, off.period,
                   on.period == r->paper_period_imp && off.period == r->paper_period_free ? "yes" : "no");
            claims += 2;
            matches += (on.period == r->paper_period_imp) + (off.period == r->paper_period_free);
        }
        CHECK(on.period == r->spurdyn_period_imp, "period with impact as recorded");
        CHECK(off.period == r->spurdyn_period_free, "period without impact as recorded");
    }
    printf("Fig. 8 claims reproduced: %d of %d\n", matches, claims);
    /* The claims that hold today; a change either way must be looked at. */
    CHECK(matches == 11, "number of Fig. 8 claims spurdyn reproduces (see docs/MODEL.md)");
    return check_report("test_fig8");
}
