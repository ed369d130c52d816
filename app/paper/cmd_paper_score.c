/* cmd_paper_score.c — `spurdyn paper --score`: every documented variant of
 * the paper's unstated choices (paper.h, paper_variants.c) run
 * through the whole paper job at a reduced resolution, under each
 * perturbation a robust match must survive, scored on both halves of the
 * held-out protocol; then, per split, the options chosen on that split
 * alone combined and scored on the other. Writes DIR/score.md (the tables
 * of docs/REPRODUCTION.md, "Variants") and DIR/score.tsv. Every finished
 * run is a record of DIR/.checkpoint (spurdyn/checkpoint.h), found again
 * by the hash of its assignments, so `--resume` redoes only what is
 * missing — also after variants were added. The checkpoint stays after the
 * report is written: it is the store of the finished runs. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../src/cli/cli.h"
#include "paper_job.h"
#include "spurdyn/checkpoint.h"
#include "spurdyn/output.h"
#include "spurdyn/version.h"

#define MAX_CLAIMS 96
#define MAX_VARIANTS 64
#define MAX_PERT 8
#define NSPLIT 2

/* The scoring resolution, applied before --set (which can change it). */
static const char *const score_resolution[] = {"solver.periods=100", NULL};

typedef struct {
    char name[64];
    char group[32];
    const char *sets[SD_PAPER_MAX_SETS + 1];
    int from_rest;
    unsigned char match[MAX_PERT][MAX_CLAIMS];
    int have[MAX_PERT];
} score_variant;

typedef struct {
    char id[MAX_CLAIMS][sizeof(((sd_paper_claim *)0)->id)];
    char paper[MAX_CLAIMS][sizeof(((sd_paper_claim *)0)->paper)];
    size_t n;
} claim_list;

static uint64_t fnv_text(uint64_t h, const char *s)
{
    for (; *s; ++s) h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return (h ^ '\n') * 1099511628211ull;
}

static uint64_t run_hash(const score_variant *v, const sd_paper_perturbation *q)
{
    uint64_t h = 1469598103934665603ull;
    for (size_t i = 0; v->sets[i]; ++i) h = fnv_text(h, v->sets[i]);
    h = fnv_text(h, "|");
    for (size_t i = 0; q->sets[i]; ++i) h = fnv_text(h, q->sets[i]);
    if (v->from_rest) h = fnv_text(h, "|sweep-from-rest");
    return h;
}

/* A finished run from the checkpoint: 1 with v->match[p] filled. */
static int find_record(const sd_checkpoint *ck, uint64_t h, size_t nclaims, unsigned char *match)
{
    for (size_t i = 0; ck && i < sd_checkpoint_nrecords(ck); ++i) {
        const long *ints;
        const double *reals;
        size_t ni, nd;
        sd_checkpoint_record(ck, i, &ints, &ni, &reals, &nd);
        if (ni != 3 + nclaims || (uint64_t)ints[0] != (h >> 32) || (uint64_t)ints[1] != (h & 0xffffffffu) ||
            (size_t)ints[2] != nclaims)
            continue;
        for (size_t k = 0; k < nclaims; ++k) match[k] = (unsigned char)ints[3 + k];
        return 1;
    }
    return 0;
}

static int run_one(const cli_options *o, long points, int threads, score_variant *v, size_t p,
                   const sd_paper_perturbation *q, claim_list *cl, sd_checkpoint *ck, const char *label)
{
    uint64_t h = run_hash(v, q);
    if (find_record(ck, h, cl->n, v->match[p])) {
        v->have[p] = 1;
        return EXIT_OK;
    }
    cli_paper_spec sp = {.o = o, .extra = {score_resolution, v->sets, q->sets}, .points = points,
                         .threads = threads, .dir = NULL, .label = label, .sweep_from_rest = v->from_rest};
    cli_paper_outcome out;
    int rc = cli_paper_run(&sp, &out);
    if (rc == EXIT_USAGE || rc == EXIT_FAILURE_IO) {
        cli_paper_outcome_free(&out);
        return rc;
    }
    size_t n = out.nfig8 + out.n;
    if (n != cl->n) {
        cli_error("paper --score: %zu claims (expected %zu)", n, cl->n);
        cli_paper_outcome_free(&out);
        return EXIT_FAILURE_IO;
    }
    long ints[3 + MAX_CLAIMS];
    ints[0] = (long)(h >> 32);
    ints[1] = (long)(h & 0xffffffffu);
    ints[2] = (long)n;
    for (size_t k = 0; k < n; ++k) {
        const sd_paper_claim *c = k < out.nfig8 ? &out.fig8[k] : &out.claims[k - out.nfig8];
        v->match[p][k] = (unsigned char)c->match;
        ints[3 + k] = (long)c->match;
    }
    v->have[p] = 1;
    cli_paper_outcome_free(&out);
    char err[512];
    if (sd_checkpoint_append(ck, ints, 3 + n, NULL, 0, err, sizeof err)) {
        cli_error("paper --score: %s", err);
        return EXIT_FAILURE_IO;
    }
    /* A numerical fault leaves its claims "not run" (never a match); the
     * scoring goes on. */
    return EXIT_OK;
}

/* Robust: a match in every perturbation. */
static int robust(const score_variant *v, size_t npert, size_t k)
{
    for (size_t p = 0; p < npert; ++p)
        if (v->match[p][k] != SD_MATCH_YES) return 0;
    return 1;
}

static int score_of(const score_variant *v, size_t npert, const claim_list *cl, int split, int need_robust)
{
    int s = 0;
    for (size_t k = 0; k < cl->n; ++k) {
        if (split >= 0 && (int)sd_paper_claim_split(cl->id[k]) != split) continue;
        s += need_robust ? robust(v, npert, k) : v->match[0][k] == SD_MATCH_YES;
    }
    return s;
}

static int split_size(const claim_list *cl, int split)
{
    int s = 0;
    for (size_t k = 0; k < cl->n; ++k) s += (int)sd_paper_claim_split(cl->id[k]) == split;
    return s;
}

static void sets_text(const score_variant *v, char *buf, size_t n)
{
    size_t k = 0;
    buf[0] = '\0';
    for (size_t i = 0; v->sets[i] && k < n; ++i) k += (size_t)snprintf(buf + k, n - k, "%s`%s`", i ? ", " : "", v->sets[i]);
    if (!v->sets[0]) snprintf(buf, n, v->from_rest ? "" : "—");
    if (v->from_rest) snprintf(buf + strlen(buf), n - strlen(buf), "%ssweep values from rest", v->sets[0] ? ", " : "");
}

static const char *const split_name[NSPLIT] = {"ω side (Fig. 8, 9, 10)", "load side (Fig. 11, 12, 13, §6)"};
static const char *const split_short[NSPLIT] = {"omega", "load"};

/* The combination chosen on split s: per group, the variant with the most
 * robust matches on s (the base option where none beats it; the first in
 * table order on a tie). Returns the number of variants combined. */
static size_t choose(const score_variant *vs, size_t nv, size_t npert, const claim_list *cl, int s, size_t *pick,
                     score_variant *combo)
{
    size_t npick = 0, nsets = 0;
    int base = score_of(&vs[0], npert, cl, s, 1);
    memset(combo, 0, sizeof *combo);
    snprintf(combo->name, sizeof combo->name, "chosen-on-%s", split_short[s]);
    snprintf(combo->group, sizeof combo->group, "chosen");
    for (size_t i = 1; i < nv; ++i) {
        int first = 1;
        for (size_t j = 1; j < i; ++j) first &= strcmp(vs[j].group, vs[i].group) != 0;
        if (!first) continue;
        size_t best = 0;
        int bs = base;
        for (size_t j = i; j < nv; ++j) {
            if (strcmp(vs[j].group, vs[i].group)) continue;
            int sc = score_of(&vs[j], npert, cl, s, 1);
            if (sc > bs) {
                bs = sc;
                best = j;
            }
        }
        if (!best) continue;
        pick[npick++] = best;
        combo->from_rest |= vs[best].from_rest;
        for (size_t k = 0; vs[best].sets[k] && nsets < SD_PAPER_MAX_SETS; ++k) combo->sets[nsets++] = vs[best].sets[k];
    }
    combo->sets[nsets] = NULL;
    return npick;
}

static void write_report(FILE *f, const score_variant *vs, size_t nv, const score_variant *combo,
                         const size_t pick[NSPLIT][MAX_VARIANTS], const size_t npick[NSPLIT],
                         const sd_paper_perturbation *pert, size_t npert, const claim_list *cl, long points,
                         const char *args)
{
    int n0 = split_size(cl, 0), n1 = split_size(cl, 1);
    fprintf(f, "<!-- spurdyn %s paper --score %s -->\n", SPURDYN_VERSION, args);
    fprintf(f, "Resolution: %ld values per sweep, solver.periods = 100 (recorded and TLE periods per value) unless --set "
               "changes it, the cases' 500 transient periods; options `%s`. A match is **robust** when it holds under "
               "every perturbation:",
            points, args);
    for (size_t p = 1; p < npert; ++p) fprintf(f, "%s %s", p > 1 ? ";" : "", pert[p].doc);
    fprintf(f, ". Claims: %d on the ω side, %d on the load side.\n\n", n0, n1);
    fputs("| variant | group | assignments | ω side robust | load side robust | all robust | all, unperturbed | fragile |\n"
          "|---|---|---|---|---|---|---|---|\n", f);
    for (size_t i = 0; i < nv + NSPLIT; ++i) {
        const score_variant *v = i < nv ? &vs[i] : &combo[i - nv];
        if (i >= nv && !v->have[0]) continue;
        char st[512];
        sets_text(v, st, sizeof st);
        int all = score_of(v, npert, cl, -1, 1), plain = score_of(v, npert, cl, -1, 0);
        fprintf(f, "| %s | %s | %s | %d / %d | %d / %d | %d | %d | %d |\n", v->name, v->group, st,
                score_of(v, npert, cl, 0, 1), n0, score_of(v, npert, cl, 1, 1), n1, all, plain, plain - all);
    }
    fputs("\nHeld-out protocol: the options chosen on one side only (per group the variant with the most robust "
          "matches there, base where none beats it), combined, and scored on the other side.\n\n"
          "| chosen on | combination | score there | held-out score | base's held-out score |\n|---|---|---|---|---|\n",
          f);
    for (int s = 0; s < NSPLIT; ++s) {
        const score_variant *c = &combo[s];
        char names[512];
        size_t k = 0;
        names[0] = '\0';
        for (size_t j = 0; j < npick[s] && k < sizeof names; ++j)
            k += (size_t)snprintf(names + k, sizeof names - k, "%s%s", j ? " + " : "", vs[pick[s][j]].name);
        if (!npick[s]) snprintf(names, sizeof names, "base (no option beats it)");
        const score_variant *cv = npick[s] ? c : &vs[0];
        fprintf(f, "| %s | %s | %d / %d | %d / %d | %d / %d |\n", split_name[s], names, score_of(cv, npert, cl, s, 1),
                s ? n1 : n0, score_of(cv, npert, cl, 1 - s, 1), s ? n0 : n1, score_of(&vs[0], npert, cl, 1 - s, 1),
                s ? n0 : n1);
    }
    fputs("\nPer claim: the match of base under each perturbation, and the variants (of the table above) in which "
          "it is a robust match.\n\n| id | side | paper |", f);
    for (size_t p = 0; p < npert; ++p) fprintf(f, " %s |", pert[p].name);
    fputs(" robust in |\n|---|---|---|", f);
    for (size_t p = 0; p < npert; ++p) fputs("---|", f);
    fputs("---|\n", f);
    for (size_t k = 0; k < cl->n; ++k) {
        fprintf(f, "| %s | %s | %s |", cl->id[k], split_short[sd_paper_claim_split(cl->id[k])], cl->paper[k]);
        for (size_t p = 0; p < npert; ++p) fprintf(f, " %s |", sd_paper_match_name((sd_paper_match)vs[0].match[p][k]));
        int any = 0;
        fputc(' ', f);
        for (size_t i = 0; i < nv; ++i)
            if (robust(&vs[i], npert, k)) fprintf(f, "%s%s", any++ ? ", " : "", vs[i].name);
        fputs(any ? " |\n" : "— |\n", f);
    }
}

static void write_tsv(FILE *f, const score_variant *vs, size_t nv, const score_variant *combo, size_t npert,
                      const sd_paper_perturbation *pert, const claim_list *cl)
{
    fputs("variant\tclaim\tside", f);
    for (size_t p = 0; p < npert; ++p) fprintf(f, "\t%s", pert[p].name);
    fputs("\trobust\n", f);
    for (size_t i = 0; i < nv + NSPLIT; ++i) {
        const score_variant *v = i < nv ? &vs[i] : &combo[i - nv];
        if (!v->have[0]) continue;
        for (size_t k = 0; k < cl->n; ++k) {
            fprintf(f, "%s\t%s\t%s", v->name, cl->id[k], split_short[sd_paper_claim_split(cl->id[k])]);
            for (size_t p = 0; p < npert; ++p) fprintf(f, "\t%s", sd_paper_match_name((sd_paper_match)v->match[p][k]));
            fprintf(f, "\t%s\n", robust(v, npert, k) ? "yes" : "no");
        }
    }
}

/* The variants named in `list` (all when NULL), base always first. */
static int select_variants(const char *list, score_variant *vs, size_t *nv)
{
    size_t n;
    const sd_paper_variant *all = sd_paper_variants(&n);
    *nv = 0;
    for (size_t i = 0; i < n && *nv < MAX_VARIANTS; ++i) {
        int want = i == 0 || !list;
        if (!want) {
            size_t len = strlen(all[i].name);
            for (const char *p = list; p && *p;) {
                const char *e = strchr(p, ',');
                size_t l = e ? (size_t)(e - p) : strlen(p);
                if (l == len && !strncmp(p, all[i].name, l)) want = 1;
                p = e ? e + 1 : NULL;
            }
        }
        if (!want) continue;
        score_variant *v = &vs[(*nv)++];
        memset(v, 0, sizeof *v);
        snprintf(v->name, sizeof v->name, "%s", all[i].name);
        snprintf(v->group, sizeof v->group, "%s", all[i].group);
        for (size_t k = 0; k < SD_PAPER_MAX_SETS && all[i].sets[k]; ++k) v->sets[k] = all[i].sets[k];
        v->from_rest = all[i].sweep_from_rest;
    }
    for (const char *p = list; p && *p;) {
        const char *e = strchr(p, ',');
        size_t l = e ? (size_t)(e - p) : strlen(p);
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)(l < 63 ? l : 63), p);
        if (sd_paper_variant_index(name) < 0) {
            char names[1024] = "";
            size_t k = 0;
            for (size_t i = 0; i < n && k < sizeof names; ++i)
                k += (size_t)snprintf(names + k, sizeof names - k, "%s%s", i ? ", " : "", all[i].name);
            cli_error("paper: --variants: unknown variant '%s' (allowed: %s)", name, names);
            return EXIT_USAGE;
        }
        p = e ? e + 1 : NULL;
    }
    return EXIT_OK;
}

int cli_paper_score(const cli_options *o, long points, int threads, const char *variants, int resume)
{
    score_variant *vsp = calloc(MAX_VARIANTS + NSPLIT, sizeof *vsp);
    if (!vsp) {
        cli_error("paper --score: out of memory");
        return EXIT_FAILURE_IO;
    }
    score_variant *combo = vsp + MAX_VARIANTS;
    size_t nv;
    int rc = select_variants(variants, vsp, &nv);
    size_t npert;
    const sd_paper_perturbation *pert = sd_paper_perturbations(&npert);
    claim_list *cl = calloc(1, sizeof *cl);
    sd_checkpoint *ck = NULL;
    sd_config *c = NULL;
    char *cfg = NULL;
    const char *dir = o->outdir ? o->outdir : "out/paper-score";
    char err[1024], args[4096];
    size_t al = (size_t)snprintf(args, sizeof args, "--points %ld", points);
    if (o->config_file && al < sizeof args) al += (size_t)snprintf(args + al, sizeof args - al, " -c %s", o->config_file);
    for (size_t i = 0; i < o->nsets && al < sizeof args; ++i)
        al += (size_t)snprintf(args + al, sizeof args - al, " --set %s", o->sets[i]);
    if (rc) goto done;
    if (!cl || npert > MAX_PERT) {
        cli_error("paper --score: out of memory");
        rc = EXIT_FAILURE_IO;
        goto done;
    }
    {
        /* The claim list is fixed (ids and the paper's values do not depend
         * on the runs): known before the first run, so that a resumed first
         * run is found too. */
        sd_paper_data none;
        memset(&none, 0, sizeof none);
        sd_paper_claim tmp[MAX_CLAIMS];
        size_t n8 = sd_paper_fig8_claims(&none, tmp, MAX_CLAIMS);
        size_t n = n8 + sd_paper_claims(&none, NULL, 0);
        if (n > MAX_CLAIMS) {
            cli_error("paper --score: %zu claims (at most %d)", n, MAX_CLAIMS);
            rc = EXIT_FAILURE_IO;
            goto done;
        }
        sd_paper_claims(&none, tmp + n8, MAX_CLAIMS - n8);
        for (size_t k = 0; k < n; ++k) {
            memcpy(cl->id[k], tmp[k].id, sizeof cl->id[k]);
            memcpy(cl->paper[k], tmp[k].paper, sizeof cl->paper[k]);
        }
        cl->n = n;
    }
    /* Every variant's configuration is checked before anything runs. */
    for (size_t i = 0; i < nv; ++i)
        for (size_t p = 0; p < npert; ++p) {
            cli_options co = *o;
            co.check = 1;
            cli_paper_spec sp = {.o = &co, .extra = {score_resolution, vsp[i].sets, pert[p].sets}, .points = points,
                                 .threads = 1, .label = "paper --score"};
            cli_paper_outcome out;
            int crc = cli_paper_run(&sp, &out);
            cli_paper_outcome_free(&out);
            if (crc) {
                rc = crc;
                goto done;
            }
        }
    if (o->check) goto done;
    if (!(c = cli_load_config(o))) {
        rc = EXIT_USAGE;
        goto done;
    }
    if (sd_make_dir(dir, err, sizeof err)) {
        cli_error("paper: -o %s: %s", dir, err);
        rc = EXIT_USAGE;
        goto done;
    }
    /* The identity is what every run shares (version, resolution, -c with
     * the file's effect, --set) — not the full configuration, so that a key
     * added with a default that changes nothing keeps the finished runs.
     * Each record names its own variant and perturbation by hash. After a
     * change of the model code, run without --resume. */
    cfg = o->config_file ? sd_config_text(c, 0) : NULL;
    if ((rc = cli_checkpoint_open("paper-score", dir, args, cfg, resume, &ck)) != 0) goto done;
    /* A chosen combination may equal a variant run earlier in this call:
     * its records must be found too. */
    sd_checkpoint_keep_appended(ck);

    size_t total = (nv + NSPLIT) * npert, done_runs = 0;
    for (size_t i = 0; i < nv; ++i)
        for (size_t p = 0; p < npert; ++p) {
            char label[128];
            snprintf(label, sizeof label, "score %zu/%zu %s/%s", ++done_runs, total, vsp[i].name, pert[p].name);
            if ((rc = run_one(o, points, threads, &vsp[i], p, &pert[p], cl, ck, label)) != 0) goto done;
        }
    size_t pick[NSPLIT][MAX_VARIANTS], npick[NSPLIT];
    for (int s = 0; s < NSPLIT; ++s) {
        npick[s] = choose(vsp, nv, npert, cl, s, pick[s], &combo[s]);
        if (!npick[s]) continue;
        for (size_t p = 0; p < npert; ++p) {
            char label[128];
            snprintf(label, sizeof label, "score %zu/%zu %s/%s", ++done_runs, total, combo[s].name, pert[p].name);
            if ((rc = run_one(o, points, threads, &combo[s], p, &pert[p], cl, ck, label)) != 0) goto done;
        }
    }
    static const char *const names[2] = {"score.md", "score.tsv"};
    for (int k = 0; k < 2; ++k) {
        sd_outfile *f = sd_outfile_open(dir, names[k], err, sizeof err);
        if (!f) {
            cli_error("paper --score: %s", err);
            rc = EXIT_FAILURE_IO;
            goto done;
        }
        if (k == 0) write_report(sd_outfile_stream(f), vsp, nv, combo, (const size_t(*)[MAX_VARIANTS])pick, npick,
                                 pert, npert, cl, points, args);
        else write_tsv(sd_outfile_stream(f), vsp, nv, combo, npert, pert, cl);
        if (sd_outfile_commit(f, err, sizeof err)) {
            cli_error("paper --score: %s", err);
            rc = EXIT_FAILURE_IO;
            goto done;
        }
    }
    if (!o->quiet)
        printf("spurdyn %s paper --score: %zu variants x %zu perturbations; base: %d robust matches of %zu -> %s/score.md\n",
               SPURDYN_VERSION, nv, npert, score_of(&vsp[0], npert, cl, -1, 1), cl->n, dir);
done:
    if (ck && sd_checkpoint_close(ck, err, sizeof err) && !rc) {
        cli_error("paper --score: %s", err);
        rc = EXIT_FAILURE_IO;
    }
    free(cfg);
    sd_config_free(c);
    free(cl);
    free(vsp);
    return rc;
}
