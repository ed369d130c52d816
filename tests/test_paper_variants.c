/* test_paper_variants.c — the pieces of `spurdyn paper --score` that are
 * not the runs themselves: the stiffness reference of
 * stiffness.normalisation (the paper's undefined k_av) against sums of the
 * curve written here, the table tolerance against its stated meaning, the
 * documented variants and perturbations as valid and effective settings,
 * the held-out split against the claim counts of docs/REPRODUCTION.md, and
 * the Fig. 8 claims on constructed summaries. */
#include "check.h"
#include "spurdyn/pair.h"
#include "../app/paper/paper.h"
#include "spurdyn/output.h"
#include "spurdyn/schema.h"
#include "spurdyn/stiffness.h"

#include <stdlib.h>
#include <string.h>

static sd_config *config_with(const char *set1, const char *set2)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *c = sd_config_alloc(schema, n);
    char err[512];
    if (set1 && sd_config_set(c, set1, err, sizeof err)) fprintf(stderr, "%s\n", err);
    if (set2 && sd_config_set(c, set2, err, sizeof err)) fprintf(stderr, "%s\n", err);
    return c;
}

static sd_pair *pair_with(const char *set1, const char *set2)
{
    sd_config *c = config_with(set1, set2);
    char err[512];
    sd_pair *p = sd_pair_from_config(c, err, sizeof err);
    if (!p) fprintf(stderr, "%s\n", err);
    sd_config_free(c);
    return p;
}

/* Midpoint sums of the physical curve k_ref * k(s) over [a, b), independent
 * of the reference the library chose; split at the jump s = eps - 1 so that
 * each part is smooth (midpoint error O(h^2)). */
static void curve_sums(const sd_pair *p, double a, double b, double *mean, double *max)
{
    const sd_stiffness *k = sd_pair_get_stiffness(p);
    double jump = sd_pair_get_geometry(p)->contact_ratio - 1.0;
    double ref = sd_stiffness_mean(k), sum = 0.0, hi = 0.0;
    double cut[3] = {a, a < jump && jump < b ? jump : a, b};
    const int n = 20000;
    for (int part = 0; part < 2; ++part) {
        double w = cut[part + 1] - cut[part];
        for (int i = 0; w > 0 && i < n; ++i) {
            double v = ref * sd_stiffness_eval(k, cut[part] + (i + 0.5) * w / n);
            sum += v * w / n;
            if (v > hi) hi = v;
        }
    }
    *mean = sum / (b - a);
    *max = hi;
}

static void test_normalisation(void)
{
    sd_pair *pm = pair_with(NULL, NULL);
    sd_pair *ps = pair_with("stiffness.normalisation=single-pair", NULL);
    sd_pair *px = pair_with("stiffness.normalisation=maximum", NULL);
    CHECK(pm && ps && px, "the three references build");
    if (!pm || !ps || !px) return;
    double eps = sd_pair_get_geometry(pm)->contact_ratio;
    double mean_m, max_m, single_s, dummy, mean_x, max_x;
    curve_sums(pm, 0.0, 1.0, &mean_m, &max_m);
    curve_sums(ps, eps - 1.0, 1.0, &single_s, &dummy);
    curve_sums(px, 0.0, 1.0, &mean_x, &max_x);
    const sd_stiffness *km = sd_pair_get_stiffness(pm), *ks = sd_pair_get_stiffness(ps), *kx = sd_pair_get_stiffness(px);
    /* The physical curve does not depend on the reference. */
    CHECK_REL(mean_x, mean_m, 1e-12, "same physical curve under another reference");
    CHECK_REL(sd_stiffness_mean(km), mean_m, 1e-8, "mean: k_ref is the cycle mean");
    CHECK_REL(sd_stiffness_mean(ks), single_s, 1e-7, "single-pair: k_ref is the mean over [eps-1, 1)");
    CHECK_REL(sd_stiffness_mean(kx), max_m, 1e-6, "maximum: k_ref is the maximum of the curve");
    double lo, hi;
    sd_stiffness_range(kx, &lo, &hi, NULL, NULL);
    CHECK_CLOSE(hi, 1.0, 1e-12, "maximum: the dimensionless curve peaks at 1");
    /* omega_n = sqrt(k_ref / m_e): the ratio follows the references. */
    CHECK_REL(sd_pair_get_scales(px)->omega_n / sd_pair_get_scales(pm)->omega_n, sqrt(max_m / mean_m), 1e-6,
              "omega_n scales with sqrt(k_ref)");
    CHECK(sd_stiffness_mean(ks) < sd_stiffness_mean(km) && sd_stiffness_mean(km) < sd_stiffness_mean(kx),
          "single-pair < mean < maximum");
    sd_pair_free(pm);
    sd_pair_free(ps);
    sd_pair_free(px);

    sd_config *c = config_with("stiffness.model=rectangular", "stiffness.normalisation=maximum");
    char err[512] = "";
    sd_pair *bad = sd_pair_from_config(c, err, sizeof err);
    CHECK(!bad && strstr(err, "stiffness.normalisation"), "a reference other than the mean needs the PE model");
    sd_pair_free(bad);
    sd_config_free(c);
}

static void test_table_tol(void)
{
    sd_pair *a = pair_with(NULL, NULL), *b = pair_with("stiffness.table_tol=1e-7", NULL);
    CHECK(a && b, "both tolerances build");
    if (!a || !b) return;
    const sd_stiffness *ka = sd_pair_get_stiffness(a), *kb = sd_pair_get_stiffness(b);
    double d = 0.0, hi;
    sd_stiffness_range(ka, NULL, &hi, NULL, NULL);
    for (int i = 0; i < 5000; ++i) {
        double s = (i + 0.37) / 5000.0;
        d = fmax(d, fabs(sd_stiffness_eval(ka, s) - sd_stiffness_eval(kb, s)));
    }
    /* The tolerance is relative to max k; the difference of two fits is at
     * most the sum of their errors (and the means differ by as much). */
    CHECK(d <= 3e-7 * hi, "a table at 1e-7 stays within its tolerance of the 1e-12 table");
    CHECK(d > 1e-13, "the coarser table is a different curve (the perturbation acts)");
    sd_pair_free(a);
    sd_pair_free(b);
}

static void test_variants(void)
{
    size_t nv, np;
    const sd_paper_variant *v = sd_paper_variants(&nv);
    const sd_paper_perturbation *q = sd_paper_perturbations(&np);
    CHECK(nv >= 10 && !strcmp(v[0].name, "base") && !v[0].sets[0], "base first, without assignments");
    CHECK(np == 4 && !strcmp(q[0].name, "base") && !q[0].sets[0], "four perturbations, base first");
    /* On top of the cases' preset: impact.hertz = paper. */
    sd_config *ref = config_with("impact.hertz=paper", NULL);
    char *ref_text = sd_config_text(ref, 0);
    for (size_t i = 0; i < nv + np; ++i) {
        const char *const *sets = i < nv ? v[i].sets : q[i - nv].sets;
        const char *name = i < nv ? v[i].name : q[i - nv].name;
        if (!sets[0]) {
            CHECK(i == 0 || i == nv || (i < nv && v[i].sweep_from_rest), "only base and the sweep protocol set no key");
            continue;
        }
        sd_config *c = config_with("impact.hertz=paper", NULL);
        char err[512];
        CHECK(sd_paper_apply(c, sets, err, sizeof err) == 0, name);
        char *t = sd_config_text(c, 0);
        if (!(t && ref_text && strcmp(t, ref_text))) fprintf(stderr, "%s: no change\n", name);
        CHECK(t && ref_text && strcmp(t, ref_text), "a variant changes the configuration");
        free(t);
        sd_config_free(c);
        for (size_t j = 0; j < i && i < nv; ++j) CHECK(strcmp(v[j].name, v[i].name), "variant names are unique");
    }
    CHECK(sd_paper_variant_index("er-0.6") > 0 && sd_paper_variant_index("nope") == -1, "variant lookup");
    free(ref_text);
    sd_config_free(ref);
}

static void test_split(void)
{
    sd_paper_data d;
    memset(&d, 0, sizeof d);
    sd_paper_claim cl[96], f8[16];
    size_t n = sd_paper_claims(&d, cl, 96), n8 = sd_paper_fig8_claims(&d, f8, 16);
    /* docs/REPRODUCTION.md: 58 claims of sections 5.2-6 (19 of Fig. 9, 8
     * cases of Fig. 10 on the omega side) and 16 of Fig. 8. */
    CHECK(n == 58 && n8 == 16, "58 + 16 claims");
    int omega = 0;
    for (size_t i = 0; i < n; ++i) omega += sd_paper_claim_split(cl[i].id) == SD_PAPER_SPLIT_OMEGA;
    for (size_t i = 0; i < n8; ++i) {
        CHECK(sd_paper_claim_split(f8[i].id) == SD_PAPER_SPLIT_OMEGA, "Fig. 8 is on the omega side");
        CHECK(f8[i].match == SD_MATCH_NOT_RUN, "no data: not run");
    }
    CHECK(omega == 27, "27 claims of Fig. 9 and 10 on the omega side, 31 on the load side");
}

static void test_fig8_claims(void)
{
    size_t nc;
    sd_paper_cases(&nc);
    sd_sim_summary (*s)[2] = calloc(nc, sizeof *s);
    unsigned char *have = calloc(nc, 1), *have_free = calloc(nc, 1);
    long e = sd_paper_case_index("fig8e");
    /* Fig. 8e as the paper describes it: drive-side meshing with switching
     * impacts only, period 1 with and without impact. */
    s[e][0].time_fraction[SD_STATE_DRIVE_SINGLE] = 0.6;
    s[e][0].time_fraction[SD_STATE_DRIVE_DOUBLE] = 0.4;
    s[e][0].impacts = 3;
    s[e][0].period = 1;
    s[e][1].period = 2;
    have[e] = have_free[e] = 1;
    sd_paper_data d = {.cases = (const sd_sim_summary(*)[2])s, .have = have, .have_free = have_free};
    sd_paper_claim f8[16];
    size_t n = sd_paper_fig8_claims(&d, f8, 16);
    int seen = 0;
    for (size_t i = 0; i < n; ++i) {
        if (!strcmp(f8[i].id, "F8e-CASES")) {
            CHECK(f8[i].match == SD_MATCH_YES && !strcmp(f8[i].spurdyn, "1,5"), "8e: cases 1 and 5");
            ++seen;
        } else if (!strcmp(f8[i].id, "F8e-BACK")) {
            CHECK(f8[i].match == SD_MATCH_YES, "8e: x does not reach -D");
            ++seen;
        } else if (!strcmp(f8[i].id, "F8e-PIMP")) {
            CHECK(f8[i].match == SD_MATCH_YES, "8e: P1 with impact");
            ++seen;
        } else if (!strcmp(f8[i].id, "F8e-PFREE")) {
            CHECK(f8[i].match == SD_MATCH_NO && !strcmp(f8[i].spurdyn, "P2"), "8e: P2 without impact is a miss");
            ++seen;
        } else if (!strncmp(f8[i].id, "F8a", 3)) {
            CHECK(f8[i].match == SD_MATCH_NOT_RUN, "8a did not run");
        }
    }
    CHECK(seen == 4, "the four claims of 8e");
    /* A back-side contact-in adds case 8 (and not case 4). */
    s[e][0].events[SD_EV_BACK_CONTACT_IN] = 1;
    CHECK(sd_paper_motion_cases(&s[e][0], 1) == (1u | 16u | 128u), "cases 1, 5 and 8");
    CHECK(sd_paper_motion_cases(&s[e][0], 0) == (1u | 128u), "without impact, case 5 needs a switching event");
    free(s);
    free(have);
    free(have_free);
}

int main(void)
{
    test_normalisation();
    test_table_tol();
    test_variants();
    test_split();
    test_fig8_claims();
    return check_report("test_paper_variants");
}
