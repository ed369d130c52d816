/* test_fault.c — a faulty tooth: the mesh stiffness over a revolution
 * (spurdyn/revolution.h) and the model, section, period and spectrum over
 * N mesh cycles (sd_mesh_cycle.cycles).
 *
 * 1. Revolution assembly on the Table 1 pair, with a synthetic faulty pair
 *    whose compliance is scaled by (1 + sigma) — a test device only, not a
 *    user feature:
 *    - no faulty function, and sigma = 0: every cycle equals the healthy PE
 *      table bit for bit (sd_stiffness_eval), k_mean unchanged;
 *    - sigma = 0.5: cycles 2 .. N-1 exactly healthy; cycles 0 and 1 equal
 *      the sum of the directly integrated pair stiffnesses (sd_stiffness_pair)
 *      with the faulty one divided by 1.5; the revolution mean is
 *      1 - sigma / ((1 + sigma) N) exactly, because one pair's stiffness
 *      integrated over its whole contact [0, eps) is the mesh cycle's mean.
 * 2. A linear, always-in-contact model x'' + zeta x' + k(tau)(x - D) =
 *    Fbar + eps omega^2 sin(omega tau) with k = (1 + a cos 2 pi s)(1 - delta b(s)),
 *    b a von Mises bump of the revolution: its periodic steady state is
 *    computed independently by Hill's method (harmonic balance of the
 *    linear periodic ODE over the revolution, solved as a dense complex
 *    system). The simulated spectrum over whole revolutions matches it at
 *    the mesh harmonics and at the sidebands 1 +- k/N; the healthy model
 *    (delta = 0) has no sidebands to numerical noise.
 * 3. The section once per revolution: the faulty steady state has period 1
 *    (revolution) and the section point is Hill's x(0); the same motion
 *    sampled once per mesh period has period N. The healthy one has period
 *    1 (mesh).
 * 6. The configured crack's spectrum: a 6 mm root crack on the pinion
 *    puts sidebands at the rotation frequency (>= 1e-3 of the mesh
 *    harmonic) that the uncracked configuration lacks (<= 1e-9).
 * 5. The configured crack (fault.crack_depth with fault.gear): the
 *    revolution's cycle 0 equals the cracked pair of sd_stiffness_pair_faulty
 *    plus the healthy older pair, summed here (1e-10); crack depth 0 gives
 *    the healthy table bit for bit; a crack without fault.gear is an error
 *    naming fault.crack_depth.
 * 4. The CLI's pair with fault.gear = pinion and no severity: with impacts,
 *    its once-per-revolution section equals every 21st section point of the
 *    healthy pair, which runs the N = 1 event machinery.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "spurdyn/config.h"
#include "spurdyn/gear.h"
#include "spurdyn/pair.h"
#include "spurdyn/revolution.h"
#include "spurdyn/schema.h"
#include "spurdyn/simulate.h"
#include "spurdyn/stiffness.h"

/* ----- 1. the revolution assembly ----------------------------------------- */

typedef struct {
    sd_revolution_pe_ctx pe;
    double sigma; /* compliance scale - 1 */
} scaled_pair;

static double scaled_pair_fn(double eta, void *ctx)
{
    const scaled_pair *c = ctx;
    sd_revolution_pe_ctx pe = c->pe;
    return sd_revolution_pe_pair(eta, &pe) / (1.0 + c->sigma);
}

static double direct_pair(const sd_geometry *g, double eta)
{
    sd_pair_stiffness p;
    if (sd_stiffness_pair(g, NULL, eta, &p)) return NAN;
    return p.k_total;
}

static sd_config *default_config(void)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    return sd_config_alloc(schema, n);
}

static void test_revolution(void)
{
    char err[512];
    sd_config *c = default_config();
    sd_pair *pair = sd_pair_from_config(c, err, sizeof err);
    CHECK(pair != NULL, err);
    if (!pair) return;
    const sd_geometry *g = sd_pair_get_geometry(pair);
    const sd_stiffness *k = sd_pair_get_stiffness(pair);
    int N = g->design.gear[SD_PINION].teeth;
    double eps = g->contact_ratio;
    scaled_pair sp = {{g, NULL, NULL}, 0.0};
    sd_revolution_spec rs = {.cycles = N, .eta_A = g->eta_A[SD_FLANK_DRIVE], .contact_ratio = eps,
                             .healthy = sd_revolution_pe_pair, .healthy_ctx = &sp.pe};
    sd_revolution *none = sd_revolution_alloc(&rs, err, sizeof err);
    rs.faulty = scaled_pair_fn;
    rs.faulty_ctx = &sp;
    sd_revolution *zero = sd_revolution_alloc(&rs, err, sizeof err);
    sp.sigma = 0.5;
    sd_revolution *half = sd_revolution_alloc(&rs, err, sizeof err);
    CHECK(none && zero && half, err);
    if (!(none && zero && half)) goto done;

    CHECK(sd_revolution_healthy_mean(none) == sd_stiffness_mean(k), "k_mean of the revolution is the healthy PE mean exactly");
    CHECK(sd_revolution_healthy_mean(half) == sd_stiffness_mean(k), "a fault does not move k_mean");
    long mismatches_none = 0, mismatches_zero = 0, healthy_cycles_off = 0;
    double worst_fault = 0.0;
    for (int cyc = 0; cyc < N; ++cyc) {
        for (int j = 0; j < 97; ++j) {
            double u = (j + 0.31) / 97.0, s = cyc + u;
            double kh = sd_stiffness_eval(k, s);
            if (sd_revolution_eval(none, s) != kh) ++mismatches_none;
            if (sd_revolution_eval(zero, s) != kh) ++mismatches_zero;
            double kf = sd_revolution_eval(half, s);
            if (cyc >= 2) {
                if (kf != kh) ++healthy_cycles_off;
                continue;
            }
            /* Cycle 0: the faulty pair entered at its start (eta_A + u);
             * cycle 1: it is the older pair (eta_A + 1 + u) of the double zone. */
            double eta = g->eta_A[SD_FLANK_DRIVE] + u;
            double k_new = direct_pair(g, eta), k_old = u < eps - 1.0 ? direct_pair(g, eta + 1.0) : 0.0;
            double expect = cyc == 0 ? k_new / 1.5 + k_old : k_new + k_old / 1.5;
            double rel = fabs(kf * sd_stiffness_mean(k) - expect) / expect;
            if (rel > worst_fault) worst_fault = rel;
        }
    }
    CHECK(mismatches_none == 0, "no faulty function: every cycle is the healthy table bit for bit");
    CHECK(mismatches_zero == 0, "faulty pair of zero severity: every cycle is the healthy table bit for bit");
    CHECK(healthy_cycles_off == 0, "cycles 2 .. N-1 of a faulty revolution are the healthy table bit for bit");
    CHECK_CLOSE(worst_fault, 0.0, 1e-10, "cycles 0, 1: sum of directly integrated pairs, faulty one / 1.5");
    CHECK_CLOSE(sd_revolution_mean(none), 1.0, 1e-14, "healthy revolution mean 1");
    CHECK_CLOSE(sd_revolution_mean(half), 1.0 - 0.5 / (1.5 * N), 1e-11,
                "revolution mean 1 - sigma / ((1 + sigma) N): one pair over its contact carries k_mean");
    double lo, hi, hlo, hhi;
    sd_revolution_range(half, &lo, &hi);
    sd_stiffness_range(k, &hlo, &hhi, NULL, NULL);
    CHECK(lo < hlo - 0.1 && fabs(hi - hhi) < 1e-9, "the fault lowers the minimum only");
    /* Pair 0 re-enters after N cycles: s and s + N agree exactly. */
    CHECK_CLOSE(sd_revolution_eval(half, 0.4), sd_revolution_eval(half, 0.4 + N), 1e-12, "periodic over the revolution");
    CHECK_CLOSE(sd_revolution_eval(half, 1.2), sd_revolution_eval(half, 1.2 - N), 1e-12, "periodic over the revolution");
    CHECK(sd_revolution_eval(half, 0.8) < 0.9 * sd_revolution_eval(half, 0.8 + 5.0), "the dip is in cycle 0, not 5");
done:
    sd_revolution_free(none);
    sd_revolution_free(zero);
    sd_revolution_free(half);
    sd_pair_free(pair);
    sd_config_free(c);
}

/* ----- 2./3. linear model with a dip once per revolution --------------------- */

enum { NCYC = 8 };
static const double OMEGA = 0.7, ZETA = 0.1, LOAD = 1.0, STE = 0.05, BACKLASH = 1.0, A_MESH = 0.2;
static const double KAPPA = 6.5, S_DIP = 3.3; /* bump concentration and centre [mesh cycles] */

typedef struct {
    double delta; /* depth of the dip */
} dip_ctx;

static double dip_k(double s, void *ctx)
{
    const dip_ctx *d = ctx;
    double bump = exp(KAPPA * (cos(2.0 * M_PI * (s - S_DIP) / NCYC) - 1.0));
    return (1.0 + A_MESH * cos(2.0 * M_PI * s)) * (1.0 - d->delta * bump);
}

/* Hill's method: y = x - D solves y'' + zeta y' + k(tau) y = Fbar + eps omega^2 sin(omega tau),
 * k and the forcing periodic over P = NCYC 2 pi / omega. With y = sum Y_n e^{i n W tau},
 * W = omega / NCYC: (-(n W)^2 + i zeta n W) Y_n + sum_m K_{n-m} Y_m = F_n for |n| <= H. */
enum { HILL_H = 10 * NCYC, HILL_DIM = 2 * HILL_H + 1, KSAMP = 4096 };

static int hill_solve(double delta, double complex *Y)
{
    dip_ctx d = {delta};
    static double complex K[2 * HILL_DIM];
    /* K_n by the trapezoidal rule over the period: exact to rounding for a
     * smooth periodic k once KSAMP exceeds the harmonics it holds. */
    for (int n = -2 * HILL_H; n <= 2 * HILL_H; ++n) {
        double complex sum = 0.0;
        for (int j = 0; j < KSAMP; ++j) {
            double th = 2.0 * M_PI * j / KSAMP; /* W tau */
            sum += dip_k(NCYC * th / (2.0 * M_PI), &d) * cexp(-I * n * th);
        }
        if (n + 2 * HILL_H < 2 * HILL_DIM) K[n + 2 * HILL_H] = sum / KSAMP;
    }
    double complex *A = malloc(sizeof(double complex) * HILL_DIM * (HILL_DIM + 1));
    if (!A) return 1;
    double W = OMEGA / NCYC;
    for (int r = 0; r < HILL_DIM; ++r) {
        int n = r - HILL_H;
        for (int cidx = 0; cidx < HILL_DIM; ++cidx) {
            int m = cidx - HILL_H;
            A[r * (HILL_DIM + 1) + cidx] = K[n - m + 2 * HILL_H];
        }
        A[r * (HILL_DIM + 1) + r] += -(n * W) * (n * W) + I * ZETA * n * W;
        double complex f = 0.0;
        if (n == 0) f = LOAD;
        if (n == NCYC) f = STE * OMEGA * OMEGA / (2.0 * I);
        if (n == -NCYC) f = -STE * OMEGA * OMEGA / (2.0 * I);
        A[r * (HILL_DIM + 1) + HILL_DIM] = f;
    }
    /* Gaussian elimination with partial pivoting on the augmented matrix. */
    for (int col = 0; col < HILL_DIM; ++col) {
        int piv = col;
        for (int r = col + 1; r < HILL_DIM; ++r)
            if (cabs(A[r * (HILL_DIM + 1) + col]) > cabs(A[piv * (HILL_DIM + 1) + col])) piv = r;
        if (piv != col)
            for (int j = 0; j <= HILL_DIM; ++j) {
                double complex t = A[col * (HILL_DIM + 1) + j];
                A[col * (HILL_DIM + 1) + j] = A[piv * (HILL_DIM + 1) + j];
                A[piv * (HILL_DIM + 1) + j] = t;
            }
        for (int r = col + 1; r < HILL_DIM; ++r) {
            double complex f = A[r * (HILL_DIM + 1) + col] / A[col * (HILL_DIM + 1) + col];
            for (int j = col; j <= HILL_DIM; ++j) A[r * (HILL_DIM + 1) + j] -= f * A[col * (HILL_DIM + 1) + j];
        }
    }
    for (int r = HILL_DIM - 1; r >= 0; --r) {
        double complex sum = A[r * (HILL_DIM + 1) + HILL_DIM];
        for (int j = r + 1; j < HILL_DIM; ++j) sum -= A[r * (HILL_DIM + 1) + j] * Y[j];
        Y[r] = sum / A[r * (HILL_DIM + 1) + r];
    }
    free(A);
    return 0;
}

enum { SAMPLES = 64, SPEC_REVS = 4 };

typedef struct {
    double *amp_x;
    size_t nbins;
    double step;
    double sec[2 * 64];
    long nsec;
    double mesh_pts[2 * 512]; /* samples once per mesh period */
    long nmesh;
    long nsample;
} run_sink;

static int on_spectrum(void *ctx, size_t nbins, double step, const double *ax, const double *aF)
{
    run_sink *r = ctx;
    (void)aF;
    r->amp_x = malloc(nbins * sizeof(double));
    if (!r->amp_x) return 1;
    memcpy(r->amp_x, ax, nbins * sizeof(double));
    r->nbins = nbins;
    r->step = step;
    return 0;
}

static int on_poincare(void *ctx, long n, double tau, const double *y)
{
    run_sink *r = ctx;
    (void)n;
    (void)tau;
    if (r->nsec < 64) {
        r->sec[2 * r->nsec] = y[0];
        r->sec[2 * r->nsec + 1] = y[1];
        r->nsec++;
    }
    return 0;
}

static int on_sample(void *ctx, double tau, const double *y, double F, int state, int in_impact)
{
    run_sink *r = ctx;
    (void)tau;
    (void)F;
    (void)state;
    (void)in_impact;
    if (r->nsample++ % SAMPLES == 0 && r->nmesh < 512) {
        r->mesh_pts[2 * r->nmesh] = y[0];
        r->mesh_pts[2 * r->nmesh + 1] = y[1];
        r->nmesh++;
    }
    return 0;
}

/* Runs the linear model with N cycles per period (1 or NCYC). */
static int run_linear(double delta, int cycles, long transient, long record, long spec, run_sink *out,
                      sd_sim_summary *sum)
{
    dip_ctx d = {delta};
    sd_gear_params p;
    memset(&p, 0, sizeof p);
    p.omega = OMEGA;
    p.load = LOAD;
    p.damping = ZETA;
    p.ste = STE;
    p.backlash = BACKLASH;
    p.impact = 0;
    p.restitution = 1.0;
    p.hertz_ratio = 0.2;
    sd_mesh_cycle cyc = {.contact_ratio = 1.6, .stiffness = dip_k, .ctx = &d, .cycles = cycles};
    char err[256];
    sd_gear_model *m = sd_gear_model_alloc(&p, &cyc, err, sizeof err);
    CHECK(m != NULL, err);
    if (!m) return 1;
    CHECK(sd_gear_model_cycles(m) == cycles, "cycles per period kept");
    CHECK_REL(sd_gear_model_period(m), cycles * 2.0 * M_PI / OMEGA, 1e-15, "model period N 2 pi / omega");
    sd_sim_options o = sd_sim_options_default();
    o.solver.rtol = o.solver.atol = 1e-12;
    o.transient_periods = transient;
    o.record_periods = record;
    o.samples_per_period = SAMPLES;
    o.spectrum_periods = spec;
    o.max_period = 16;
    o.period_tol = 1e-7;
    o.x0 = BACKLASH + LOAD;
    memset(out, 0, sizeof *out);
    sd_sim_sink sink = {.on_sample = on_sample, .on_poincare = on_poincare, .on_spectrum = on_spectrum, .ctx = out};
    int rc = sd_simulate(m, &o, &sink, sum);
    CHECK(rc == SD_OK, "linear run completes");
    sd_gear_model_free(m);
    return rc != SD_OK;
}

static void test_sidebands_and_period(void)
{
    static double complex Yf[HILL_DIM], Yh[HILL_DIM];
    CHECK(hill_solve(0.3, Yf) == 0 && hill_solve(0.0, Yh) == 0, "Hill systems solved");
    /* Revolutions to forget the start: decay exp(-zeta tau / 2), 1e-14 after
     * ~650 tau, a revolution is 8 * 2 pi / 0.7 = 71.8 tau. */
    const long transient = 12;
    run_sink f, h, h1;
    sd_sim_summary sf, sh, sh1;
    if (run_linear(0.3, NCYC, transient, 6, SPEC_REVS, &f, &sf) ||
        run_linear(0.0, NCYC, transient, 6, SPEC_REVS, &h, &sh) ||
        run_linear(0.0, 1, transient * NCYC, 6 * NCYC, SPEC_REVS * NCYC, &h1, &sh1))
        return;
    CHECK(sf.time_fraction[SD_STATE_DISENGAGED] == 0.0 && sh.time_fraction[SD_STATE_DISENGAGED] == 0.0,
          "always in contact (the model is linear)");
    CHECK(f.nbins && h.nbins && h1.nbins, "spectra written");
    if (!(f.nbins && h.nbins && h1.nbins)) goto done;
    CHECK_CLOSE(f.step, 1.0 / (SPEC_REVS * NCYC), 1e-15, "bins are multiples of the rotation frequency (1/N mesh orders)");
    CHECK_CLOSE(h1.step, f.step, 1e-15, "healthy N = 1 run over the same window: same bins");

    /* Bin b is order b / (SPEC_REVS NCYC), i.e. Hill harmonic n = b / SPEC_REVS. */
    double mesh_f = f.amp_x[SPEC_REVS * NCYC], mesh_h = h.amp_x[SPEC_REVS * NCYC];
    CHECK_REL(mesh_f, 2.0 * cabs(Yf[HILL_H + NCYC]), 1e-7, "faulty: mesh harmonic = Hill");
    CHECK_REL(mesh_h, 2.0 * cabs(Yh[HILL_H + NCYC]), 1e-7, "healthy: mesh harmonic = Hill");
    CHECK_REL(f.amp_x[0], fabs(creal(Yf[HILL_H]) + BACKLASH), 1e-9, "faulty: mean = Hill");
    int sidebands[] = {NCYC - 2, NCYC - 1, NCYC + 1, NCYC + 2, 2 * NCYC - 1, 2 * NCYC + 1, 1};
    double worst_h = 0.0, worst_h1 = 0.0;
    for (size_t i = 0; i < sizeof sidebands / sizeof sidebands[0]; ++i) {
        int n = sidebands[i];
        size_t b = (size_t)(SPEC_REVS * n);
        char what[128];
        snprintf(what, sizeof what, "faulty sideband at order %d/%d = Hill", n, NCYC);
        double expect = 2.0 * cabs(Yf[HILL_H + n]);
        CHECK_CLOSE(f.amp_x[b], expect, 1e-7 * mesh_f, what);
        /* Stated floor, from first-order reasoning independent of Hill: the
         * dip's k-th rotation harmonic has relative amplitude
         * 2 delta e^-kappa I_k(kappa) ~ 0.09 (k = 1, 2); times the mesh
         * modulation a / 2 = 0.1 and the mean deflection ~ Fbar = 1 it forces
         * order 1 +- k/N with ~ 0.009, amplified 1 / |1 - nu^2 + i zeta nu|
         * >= 1.6 at nu = omega (1 +- k/N) in [0.52, 0.88]: >= 0.014, i.e.
         * >= 3 % of the mesh harmonic (0.46) before the terms from the mesh
         * vibration are added. 2 % is the floor asserted (measured: 9-21 %). */
        if (n >= NCYC - 2 && n <= NCYC + 2) {
            snprintf(what, sizeof what, "faulty sideband %d/%d >= 2%% of the mesh harmonic", n, NCYC);
            CHECK(f.amp_x[b] >= 0.02 * mesh_f, what);
        }
        printf("order %2d/%d: faulty %.6e (Hill %.6e, %.2f%% of mesh), healthy %.1e\n", n, NCYC, f.amp_x[b], expect,
               100.0 * f.amp_x[b] / mesh_f, h1.amp_x[b]);
        if (h.amp_x[b] / mesh_h > worst_h) worst_h = h.amp_x[b] / mesh_h;
        if (h1.amp_x[b] / mesh_h > worst_h1) worst_h1 = h1.amp_x[b] / mesh_h;
    }
    /* Healthy: the motion repeats every mesh period, so a record of whole
     * revolutions has nothing between the mesh harmonics but the solver's
     * error (tolerance 1e-12). */
    CHECK_CLOSE(worst_h, 0.0, 1e-9, "healthy (N = 8 description): no sidebands");
    CHECK_CLOSE(worst_h1, 0.0, 1e-9, "healthy (N = 1 model): no sidebands");

    /* Section once per revolution. */
    CHECK(sf.cycles == NCYC && sf.period == 1, "faulty steady state: period 1 revolution");
    CHECK(sh1.cycles == 1 && sh1.period == 1, "healthy steady state: period 1 mesh period");
    CHECK(sh.period == 1, "healthy motion described over 8 cycles: period 1 revolution");
    double complex x0 = BACKLASH, v0 = 0.0;
    for (int n = -HILL_H; n <= HILL_H; ++n) {
        x0 += Yf[HILL_H + n];
        v0 += I * n * (OMEGA / NCYC) * Yf[HILL_H + n];
    }
    CHECK(f.nsec >= 2, "section points recorded");
    CHECK_CLOSE(f.sec[2 * (f.nsec - 1)], creal(x0), 1e-8, "section point x = Hill's x(0)");
    CHECK_CLOSE(f.sec[2 * (f.nsec - 1) + 1], creal(v0), 1e-8, "section point v = Hill's v(0)");
    /* The same motion sampled once per mesh period repeats only after N. */
    int pm = sd_detect_period(f.mesh_pts, f.nmesh, 16, 1e-7);
    CHECK(pm == NCYC, "faulty motion sampled every mesh period: period N mesh periods");
    CHECK(sd_detect_period(h.mesh_pts, h.nmesh, 16, 1e-7) == 1, "healthy sampled every mesh period: period 1");
done:
    free(f.amp_x);
    free(h.amp_x);
    free(h1.amp_x);
}

/* ----- 4. the CLI pair with impacts -------------------------------------------- */

static int collect(void *ctx, long n, double tau, const double *y)
{
    run_sink *r = ctx;
    (void)tau;
    if (r->nmesh < 512) {
        r->mesh_pts[2 * r->nmesh] = y[0];
        r->mesh_pts[2 * r->nmesh + 1] = y[1];
        r->nmesh++;
    }
    (void)n;
    return 0;
}

static void test_pair_with_impacts(void)
{
    char err[512];
    sd_config *c = default_config();
    sd_pair *healthy = sd_pair_from_config(c, err, sizeof err);
    CHECK(sd_config_set(c, "fault.gear=pinion", err, sizeof err) == 0, err);
    sd_pair *faulty = sd_pair_from_config(c, err, sizeof err);
    CHECK(healthy && faulty, err);
    if (!(healthy && faulty)) goto done;
    const sd_gear_model *mh = sd_pair_get_model(healthy), *mf = sd_pair_get_model(faulty);
    int z = sd_pair_get_geometry(faulty)->design.gear[SD_PINION].teeth;
    CHECK(sd_gear_model_cycles(mf) == z && sd_gear_model_cycles(mh) == 1, "fault.gear = pinion: N = z_pinion");
    CHECK(sd_pair_get_revolution(faulty) != NULL && sd_pair_get_revolution(healthy) == NULL, "revolution only with a fault");
    sd_sim_options o = sd_sim_options_from_config(c, mf);
    o.samples_per_period = 0;
    o.spectrum_periods = 0;
    o.transient_periods = 6;
    o.record_periods = 3;
    run_sink rf, rh;
    memset(&rf, 0, sizeof rf);
    memset(&rh, 0, sizeof rh);
    sd_sim_sink sf = {.on_poincare = collect, .ctx = &rf}, shs = {.on_poincare = collect, .ctx = &rh};
    sd_sim_summary a, b;
    sd_simulate(mf, &o, &sf, &a);
    o.transient_periods *= z;
    o.record_periods *= z;
    sd_simulate(mh, &o, &shs, &b);
    CHECK(a.status == SD_OK && b.status == SD_OK, "both runs complete");
    CHECK(a.impacts > 0 && a.impacts == b.impacts, "same switching impacts in the window");
    CHECK(rf.nmesh == 4 && rh.nmesh == 3 * z + 1, "section once per revolution vs once per mesh period");
    double worst = 0.0;
    for (long i = 0; i < rf.nmesh && i * z < rh.nmesh; ++i)
        for (int k = 0; k < 2; ++k) worst = fmax(worst, fabs(rf.mesh_pts[2 * i + k] - rh.mesh_pts[2 * i * z + k]));
    /* The two runs integrate the same trajectory with breakpoints at c + b
     * instead of b: they differ by the solver's tolerance only. */
    CHECK_CLOSE(worst, 0.0, 1e-7, "zero-severity fault: section = every z-th healthy section point");
    CHECK(a.period == 1 && a.cycles == z, "period 1 revolution");
done:
    sd_pair_free(healthy);
    sd_pair_free(faulty);
    sd_config_free(c);
}

/* ----- 5. a faulty tooth with impacts: sidebands --------------------------------- */

static double revolution_k(double s, void *ctx) { return sd_revolution_eval(ctx, s); }

/* The Table 1 pair at its default (impacting) operating point, friction
 * off, with the pinion tooth's pair compliance scaled by 1 + sigma. */
/* 40 + 8 revolutions of m with the configuration's options, the spectrum
 * over the 8 recorded ones into out. */
static int run_revolution_spectrum(const sd_config *c, const sd_gear_model *m, run_sink *out, sd_sim_summary *sum)
{
    sd_sim_options o = sd_sim_options_from_config(c, m);
    o.transient_periods = 40;
    o.record_periods = 8;
    o.samples_per_period = 64;
    o.spectrum_periods = 8;
    o.max_period = 4;
    memset(out, 0, sizeof *out);
    sd_sim_sink sink = {.on_spectrum = on_spectrum, .ctx = out};
    return sd_simulate(m, &o, &sink, sum);
}

static int run_faulty_pair(double sigma, run_sink *out, sd_sim_summary *sum)
{
    char err[512];
    sd_config *c = default_config();
    sd_pair *pair = sd_pair_from_config(c, err, sizeof err);
    CHECK(pair != NULL, err);
    if (!pair) {
        sd_config_free(c);
        return 1;
    }
    const sd_geometry *g = sd_pair_get_geometry(pair);
    int z = g->design.gear[SD_PINION].teeth;
    scaled_pair sp = {{g, NULL, NULL}, sigma};
    sd_revolution_spec rs = {.cycles = z, .eta_A = g->eta_A[SD_FLANK_DRIVE], .contact_ratio = g->contact_ratio,
                             .healthy = sd_revolution_pe_pair, .healthy_ctx = &sp.pe,
                             .faulty = scaled_pair_fn, .faulty_ctx = &sp};
    sd_revolution *rev = sd_revolution_alloc(&rs, err, sizeof err);
    CHECK(rev != NULL, err);
    sd_mesh_cycle cyc = {.contact_ratio = g->contact_ratio, .stiffness = revolution_k, .ctx = rev, .cycles = z};
    sd_gear_model *m = rev ? sd_gear_model_alloc(sd_gear_model_params(sd_pair_get_model(pair)), &cyc, err, sizeof err) : NULL;
    CHECK(m != NULL, err);
    int rc = 1;
    if (m) {
        rc = run_revolution_spectrum(c, m, out, sum);
        CHECK(rc == SD_OK, "faulty pair with impacts: run completes");
    }
    sd_gear_model_free(m);
    sd_revolution_free(rev);
    sd_pair_free(pair);
    sd_config_free(c);
    return rc != SD_OK;
}

static void test_impacting_sidebands(void)
{
    run_sink f, h;
    sd_sim_summary sf, sh;
    if (run_faulty_pair(0.3, &f, &sf) || run_faulty_pair(0.0, &h, &sh)) return;
    CHECK(sf.impacts > 0 && sh.impacts > 0, "the motion has switching impacts");
    CHECK(f.nbins && h.nbins, "spectra");
    if (!(f.nbins && h.nbins)) goto done;
    const int z = 21, per = 8; /* bin b = order b / (8 z) */
    double mesh_f = f.amp_x[per * z], mesh_h = h.amp_x[per * z], worst_h = 0.0, least_f = INFINITY;
    for (int k = 1; k <= 3; ++k) {
        int lo = per * (z - k), hi = per * (z + k), rot = per * k;
        worst_h = fmax(worst_h, fmax(h.amp_x[lo], fmax(h.amp_x[hi], h.amp_x[rot])) / mesh_h);
        least_f = fmin(least_f, fmin(f.amp_x[lo], fmin(f.amp_x[hi], f.amp_x[rot])) / mesh_f);
    }
    printf("impacting pair: sidebands 1 +- k/21, k/21 (k = 1..3): faulty >= %.3g, healthy <= %.3g of the mesh harmonic "
           "(periods %d, %d revolutions)\n", least_f, worst_h, sf.period, sh.period);
    /* Healthy (zero severity): the motion repeats every mesh period; only
     * the solver's error (events located to 1e-10) lies between the mesh
     * harmonics. Faulty: the lost stiffness of one pair, 0.3 / 1.3 of it
     * over 1 / 21 of the revolution, is a 1.1 % modulation of the mean
     * stiffness at the rotation frequency and its harmonics; with the
     * mean deflection x - D ~ Fbar = 0.14 and the mesh vibration (~ 0.1)
     * it modulates, sidebands of order 1e-2 x 0.1 relative to the mesh
     * harmonic: the floor asserted is 1e-3 (measured: 4.8e-3). */
    CHECK_CLOSE(worst_h, 0.0, 1e-9, "zero-severity fault with impacts: no sidebands");
    CHECK(least_f > 1e-3, "faulty tooth with impacts: sidebands at the rotation frequency");
    CHECK(sh.period == 1 && sf.period == 1, "healthy and faulty: period 1 revolution");
done:
    free(f.amp_x);
    free(h.amp_x);
}

/* The configured pair (fault.gear = pinion, fault.crack_depth): its own
 * model, run from sd_sim_options_from_config with the revolution spectrum. */
static int run_configured(const char *depth, run_sink *out, sd_sim_summary *sum)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    sd_config *c = sd_config_alloc(schema, n);
    char err[512], a[64];
    snprintf(a, sizeof a, "fault.crack_depth=%s", depth);
    int rc = sd_config_set(c, "fault.gear=pinion", err, sizeof err) || sd_config_set(c, a, err, sizeof err);
    sd_pair *pair = rc ? NULL : sd_pair_from_config(c, err, sizeof err);
    CHECK(pair != NULL, err);
    rc = 1;
    if (pair) {
        const sd_gear_model *m = sd_pair_get_model(pair);
        rc = run_revolution_spectrum(c, m, out, sum);
        CHECK(rc == SD_OK, "configured cracked pair: run completes");
    }
    sd_pair_free(pair);
    sd_config_free(c);
    return rc != SD_OK;
}

/* A real crack (6 mm at 45 degrees on the pinion, sd_stiffness_pair_faulty):
 * its pair loses ~9 % of its stiffness at the pitch point (MODEL.md §3.5), over
 * about 1.6 of the 21 mesh cycles, so the rotation-frequency sidebands are
 * an order below those of the synthetic 0.3 fault above (floor 1e-3; measured
 * 1.4e-3);
 * the same pair without a crack has none (1e-9). */
static void test_cracked_sidebands(void)
{
    run_sink f, h;
    sd_sim_summary sf, sh;
    if (run_configured("6", &f, &sf) || run_configured("0", &h, &sh)) return;
    CHECK(f.nbins && h.nbins, "spectra");
    if (f.nbins && h.nbins) {
        const int z = 21, per = 8;
        double mesh_f = f.amp_x[per * z], mesh_h = h.amp_x[per * z], worst_h = 0.0, least_f = INFINITY;
        for (int k = 1; k <= 3; ++k) {
            int lo = per * (z - k), hi = per * (z + k), rot = per * k;
            worst_h = fmax(worst_h, fmax(h.amp_x[lo], fmax(h.amp_x[hi], h.amp_x[rot])) / mesh_h);
            least_f = fmin(least_f, fmin(f.amp_x[lo], fmin(f.amp_x[hi], f.amp_x[rot])) / mesh_f);
        }
        printf("cracked pinion (6 mm): sidebands 1 +- k/21, k/21 (k = 1..3) >= %.3g of the mesh harmonic; "
               "uncracked <= %.3g\n", least_f, worst_h);
        CHECK_CLOSE(worst_h, 0.0, 1e-9, "fault.gear without a crack: no sidebands");
        CHECK(least_f > 1e-3, "a 6 mm root crack: sidebands at the rotation frequency");
    }
    free(f.amp_x);
    free(h.amp_x);
}

static void test_configured_crack(void)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    char err[512];
    for (int depth_mm = 0; depth_mm <= 5; depth_mm += 5) {
        sd_config *c = sd_config_alloc(schema, n);
        char a[64];
        snprintf(a, sizeof a, "fault.crack_depth=%d", depth_mm);
        CHECK(!sd_config_set(c, "fault.gear=pinion", err, sizeof err) && !sd_config_set(c, a, err, sizeof err), err);
        sd_pair *p = sd_pair_from_config(c, err, sizeof err);
        CHECK(p != NULL, err);
        if (p) {
            const sd_revolution *rev = sd_pair_get_revolution(p);
            const sd_geometry *g = sd_pair_get_geometry(p);
            const sd_stiffness *k = sd_pair_get_stiffness(p);
            double kmean = sd_stiffness_mean(k), eps = g->contact_ratio, worst = 0.0;
            int healthy_off = 0;
            sd_pe_options pe = sd_pe_options_from_config(c);
            sd_tooth_fault f;
            CHECK(!sd_fault_from_config(c, g, &pe, SD_PINION, &f, err, sizeof err), err);
            for (int j = 0; j < 61; ++j) {
                double u = (j + 0.37) / 61.0, eta = g->eta_A[SD_FLANK_DRIVE] + u;
                sd_pair_stiffness cracked, old;
                sd_stiffness_pair_faulty(g, &pe, &f, eta, &cracked);
                sd_stiffness_pair(g, &pe, eta + 1.0, &old);
                double expect = cracked.k_total + (u < eps - 1.0 ? old.k_total : 0.0);
                worst = fmax(worst, fabs(sd_revolution_eval(rev, u) * kmean - expect) / expect);
                if (depth_mm == 0 && sd_revolution_eval(rev, u) != sd_stiffness_eval(k, u)) ++healthy_off;
            }
            CHECK_CLOSE(worst, 0.0, 1e-10, "cycle 0 = cracked pair + healthy older pair (sd_stiffness_pair_faulty)");
            if (depth_mm == 0) CHECK(healthy_off == 0, "crack depth 0: the healthy table bit for bit");
            else {
                double lo, hlo;
                sd_revolution_range(rev, &lo, NULL);
                sd_stiffness_range(k, &hlo, NULL, NULL, NULL);
                CHECK(lo < hlo, "a 5 mm crack lowers the stiffness minimum over the revolution");
            }
        }
        sd_pair_free(p);
        sd_config_free(c);
    }
    sd_config *c = sd_config_alloc(schema, n);
    CHECK(!sd_config_set(c, "fault.crack_depth=2", err, sizeof err), err);
    sd_pair *p = sd_pair_from_config(c, err, sizeof err);
    CHECK(!p && strstr(err, "fault.crack_depth") && strstr(err, "fault.gear"), "a crack without fault.gear names the key");
    sd_pair_free(p);
    sd_config_free(c);
}

/* k_total of the pair at eta, with the fault f (NULL: healthy). */
static double pair_k(const sd_geometry *g, const sd_pe_options *pe, const sd_tooth_fault *f, double eta)
{
    sd_pair_stiffness pr;
    return sd_stiffness_pair_faulty(g, pe, f, eta, &pr) ? NAN : pr.k_total;
}

/* The mesh stiffness in cycle 0 (the faulty pair f the new one) or 1 (f
 * the older one) at in-cycle phase u, from the directly integrated pairs. */
static double mesh_k(const sd_geometry *g, const sd_pe_options *pe, const sd_tooth_fault *f, int cyc, double u)
{
    double eta = g->eta_A[SD_FLANK_DRIVE] + u;
    return pair_k(g, pe, cyc == 0 ? f : NULL, eta) +
           (u < g->contact_ratio - 1.0 ? pair_k(g, pe, cyc == 1 ? f : NULL, eta + 1.0) : 0.0);
}

/* A configured pit (fault.pit_*) on either gear: the pair stiffness jumps
 * where the contact enters and leaves it (the contact width loses
 * pit_width), so the revolution table breaks there
 * (sd_tooth_fault_jumps). Its cycles 0 (the pitted pair new) and 1 (the
 * pitted pair the older one) against the directly integrated pairs, at 97
 * phases and 1e-7 either side of every jump; the jumps themselves as the
 * direct pairs give them, and lower inside the pit. */
static void test_configured_pit(void)
{
    size_t n;
    const sd_config_key *schema = sd_schema(&n);
    char err[512];
    for (int gear = 0; gear < 2; ++gear) {
        sd_config *c = sd_config_alloc(schema, n);
        const char *sets[] = {gear ? "fault.gear=gear" : "fault.gear=pinion", "fault.pit_length=2",
                              "fault.pit_width=10", "fault.pit_depth=0.5"};
        for (int i = 0; i < 4; ++i) CHECK(!sd_config_set(c, sets[i], err, sizeof err), err);
        sd_pair *p = sd_pair_from_config(c, err, sizeof err);
        CHECK(p != NULL, err);
        if (!p) {
            sd_config_free(c);
            continue;
        }
        const sd_revolution *rev = sd_pair_get_revolution(p);
        const sd_geometry *g = sd_pair_get_geometry(p);
        double kmean = sd_stiffness_mean(sd_pair_get_stiffness(p)), eps = g->contact_ratio, eA = g->eta_A[SD_FLANK_DRIVE];
        sd_pe_options pe = sd_pe_options_from_config(c);
        sd_tooth_fault f;
        CHECK(!sd_fault_from_config(c, g, &pe, gear ? SD_GEAR : SD_PINION, &f, err, sizeof err), err);
        double jumps[2];
        CHECK(sd_tooth_fault_jumps(g, &f, jumps) == 2 && jumps[0] < jumps[1], "a pit has two edges");
        double worst = 0.0, jump_err = 0.0;
        int in_edge = 0, lower = 1;
        for (int cyc = 0; cyc < 2; ++cyc) {
            double us[97 + 8];
            int nu = 0;
            for (int j = 0; j < 97; ++j) us[nu++] = (j + 0.41) / 97.0;
            for (int e = 0; e < 2; ++e) {
                double u = jumps[e] - eA - (double)cyc; /* the pitted pair's edge in this cycle */
                if (u - 1e-7 > 0.0 && u + 1e-7 < (cyc ? eps - 1.0 : 1.0)) {
                    us[nu++] = u - 1e-7;
                    us[nu++] = u + 1e-7;
                    ++in_edge;
                    double step = sd_revolution_eval(rev, cyc + u + 1e-7) - sd_revolution_eval(rev, cyc + u - 1e-7);
                    double direct = (mesh_k(g, &pe, &f, cyc, u + 1e-7) - mesh_k(g, &pe, &f, cyc, u - 1e-7)) / kmean;
                    jump_err = fmax(jump_err, fabs(step - direct) / fabs(direct));
                    /* inside the pit: between the edges */
                    double eta_in = e == 0 ? jumps[0] + 1e-7 : jumps[1] - 1e-7;
                    if (!(pair_k(g, &pe, &f, eta_in) < pair_k(g, &pe, NULL, eta_in))) lower = 0;
                }
            }
            for (int j = 0; j < nu; ++j) {
                double expect = mesh_k(g, &pe, &f, cyc, us[j]);
                worst = fmax(worst, fabs(sd_revolution_eval(rev, cyc + us[j]) * kmean - expect) / expect);
            }
        }
        printf("pit on the %s: %d edges in cycles 0-1, table vs direct pairs %.2g, jumps %.2g\n",
               gear ? "gear" : "pinion", in_edge, worst, jump_err);
        CHECK(in_edge >= 2, "the pit's edges fall inside cycles 0 and 1");
        CHECK_CLOSE(worst, 0.0, 1e-8, "cycles 0, 1 = the pitted pair + its healthy partner, both sides of each edge");
        CHECK_CLOSE(jump_err, 0.0, 1e-9, "the table's jumps at the pit's edges = the direct pairs'");
        CHECK(lower, "inside the pit the pair is less stiff than the healthy one");
        sd_pair_free(p);
        sd_config_free(c);
    }
}

int main(void)
{
    test_configured_pit();
    test_configured_crack();
    test_revolution();
    test_sidebands_and_period();
    test_pair_with_impacts();
    test_impacting_sidebands();
    test_cracked_sidebands();
    return check_report("test_fault");
}
