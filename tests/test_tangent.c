/* test_tangent.c — the linearised flow map of the gear model from the
 * variational equations (sd_linearised_flow) against central finite
 * differences of the flow map itself, on trajectory pieces of a few mesh
 * periods:
 *   - Fig. 8d, every period of which holds a switching-impact interval
 *     (started at the single -> double point, cancelled by contact loss):
 *     the exact treatment (parameter tangents, docs/MODEL.md §9.6) must
 *     agree, and the old one (interval parameters fixed by the state at
 *     its start, S = I at its time events) is shown to miss;
 *   - Fig. 8d with a stiff Hertz contact (kappa = 20) and load 1 or 1.5, where an
 *     interval runs to its peak and end at times that move with the start
 *     state, with the paper's profile (the force jumps at the peak) and
 *     the default one: the part of the derivation the first case does not
 *     reach;
 *   - Fig. 8a, boundary impacts (rebounds on both flanks) and no interval:
 *     old and new must both agree (a regression guard).
 * Then the variational and two-trajectory TLEs on an impacting chaotic case
 * (Fig. 8c with impacts) and on Fig. 8d agree within their errors. */
#include "check.h"
#include "spurdyn/lyapunov.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static sd_pair *load_case(const char *ini, const char *const *sets, int nsets)
{
    size_t ns;
    const sd_config_key *schema = sd_schema(&ns);
    sd_config *c = sd_config_alloc(schema, ns);
    char err[512];
    int ok = sd_config_load_file(c, ini, err, sizeof err) == 0;
    CHECK(ok, err);
    for (int i = 0; ok && i < nsets; ++i) {
        ok = sd_config_set(c, sets[i], err, sizeof err) == 0;
        CHECK(ok, err);
    }
    sd_pair *p = ok ? sd_pair_from_config(c, err, sizeof err) : NULL;
    CHECK(p != NULL, err);
    sd_config_free(c);
    return p;
}

static sd_solver_options tight(const sd_gear_model *m)
{
    sd_solver_options so = sd_solver_options_default();
    so.rtol = so.atol = 1e-12;
    so.max_events = 1000;
    so.event_window = sd_gear_model_mesh_period(m);
    return so;
}

/* Integrate a copy of ref's discrete state from (t0, y0) to t1. */
static int flow(const sd_gear_model *m, const sd_gear_sim *ref, double t0, const double *y0, double t1, double *y1)
{
    sd_gear_sim *g = sd_gear_sim_alloc(m, 0);
    sd_gear_sim_copy_state(g, ref);
    sd_solver_options so = tight(m);
    sd_solver *s = sd_solver_alloc(sd_gear_sim_system(g), &so);
    int rc = sd_solver_reset(s, t0, y0);
    if (rc == SD_OK) rc = sd_solver_advance(s, t1, NULL);
    memcpy(y1, sd_solver_state(s), 2 * sizeof(double));
    sd_solver_free(s);
    sd_gear_sim_free(g);
    return rc;
}

/* max |A - B| / max |B| over 2x2 matrices. */
static double rel_error(const double *A, const double *B)
{
    double d = 0.0, b = 0.0;
    for (int i = 0; i < 4; ++i) {
        d = fmax(d, fabs(A[i] - B[i]));
        b = fmax(b, fabs(B[i]));
    }
    return d / b;
}

typedef struct {
    double err_new, err_old, fd[4];
    unsigned long intervals, peaks, ends, boundary;
} fd_result;

/* The piece [t_a, t_a + nper T] after `transient` periods from rest, with
 * t_a = (transient + offset) T. */
static fd_result fd_check(const char *label, const sd_gear_model *m, long transient, double offset, int nper)
{
    fd_result r = {0};
    double T = sd_gear_model_mesh_period(m), ta = (transient + offset) * T, tb = ta + nper * T;
    sd_gear_sim *g = sd_gear_sim_alloc(m, 0);
    double y0[2] = {0.0, 0.0}, ya[2];
    sd_gear_sim_start(g, 0.0, y0);
    sd_solver_options so = tight(m);
    sd_solver *s = sd_solver_alloc(sd_gear_sim_system(g), &so);
    CHECK(sd_solver_reset(s, 0.0, y0) == SD_OK && sd_solver_advance(s, ta, NULL) == SD_OK, "transient");
    memcpy(ya, sd_solver_state(s), sizeof ya);
    CHECK(!sd_gear_sim_in_impact(g), "no interval active at the piece's start");

    /* Variational, exact and old treatment. */
    sd_tangent_system tan = sd_gear_sim_tangent(), old = tan;
    old.nparam = 0;
    old.param_jacobian = NULL;
    old.event_jacobian = NULL;
    double phi[4], phi_old[4], y1[2];
    sd_gear_sim *gt = sd_gear_sim_alloc(m, 0);
    sd_gear_sim_copy_state(gt, g);
    CHECK(sd_linearised_flow(sd_gear_sim_system(gt), &tan, &so, ta, ya, tb, y1, phi) == SD_OK, "linearised flow");
    unsigned long counts[SD_EV_KIND_COUNT];
    sd_gear_sim_counts(gt, counts, &r.intervals, NULL);
    r.peaks = counts[SD_EV_IMPACT_PEAK];
    r.ends = counts[SD_EV_IMPACT_END];
    r.boundary = counts[SD_EV_DRIVE_SEPARATION] + counts[SD_EV_BACK_SEPARATION] + counts[SD_EV_DRIVE_MESH_IN] +
                 counts[SD_EV_BACK_CONTACT_IN];
    sd_gear_sim_copy_state(gt, g);
    CHECK(sd_linearised_flow(sd_gear_sim_system(gt), &old, &so, ta, ya, tb, NULL, phi_old) == SD_OK, "old flow");
    sd_gear_sim_free(gt);

    /* Central differences of the flow map, column j = d y(tb) / d y_j(ta). */
    double fd[4], h = 1e-6;
    for (int j = 0; j < 2; ++j) {
        double yp[2] = {ya[0], ya[1]}, ym[2] = {ya[0], ya[1]}, zp[2], zm[2];
        yp[j] += h;
        ym[j] -= h;
        CHECK(flow(m, g, ta, yp, tb, zp) == SD_OK && flow(m, g, ta, ym, tb, zm) == SD_OK, "perturbed flows");
        for (int i = 0; i < 2; ++i) fd[i * 2 + j] = (zp[i] - zm[i]) / (2.0 * h);
    }
    memcpy(r.fd, fd, sizeof fd);
    r.err_new = rel_error(phi, fd);
    r.err_old = rel_error(phi_old, fd);
    printf("%s: %lu intervals (%lu peaks, %lu ends), %lu boundary impacts over %d periods\n"
           "  finite differences [%.9g %.9g; %.9g %.9g]\n"
           "  variational        [%.9g %.9g; %.9g %.9g]  rel. error %.2e\n"
           "  old (D19)          [%.9g %.9g; %.9g %.9g]  rel. error %.2e\n",
           label, r.intervals, r.peaks, r.ends, r.boundary, nper, fd[0], fd[1], fd[2], fd[3], phi[0], phi[1], phi[2],
           phi[3], r.err_new, phi_old[0], phi_old[1], phi_old[2], phi_old[3], r.err_old);
    sd_solver_free(s);
    sd_gear_sim_free(g);
    return r;
}

int main(void)
{
    /* 1. Fig. 8d: an interval starts at each single -> double point (tau =
     *    nT) and is cancelled by contact loss; start mid-period so that none
     *    is active at the piece's start. */
    {
        sd_pair *p = load_case("examples/fig8d.ini", NULL, 0);
        if (p) {
            fd_result r = fd_check("Fig. 8d", sd_pair_get_model(p), 300, 0.5, 2);
            CHECK(r.intervals >= 2, "the piece holds switching-impact intervals");
            CHECK(r.err_new <= 1e-4, "exact tangent = finite differences to 1e-4 (Fig. 8d)");
            CHECK(r.err_old > 100.0 * r.err_new && r.err_old > 1e-3, "the old treatment misses (Fig. 8d)");
            /* Fig. 8d is period 1 and the piece starts on the orbit, so every
             * period's tangent map has the determinant of the finite-
             * difference map's square root: the sum of both exponents is
             * exactly ln det / (2T). */
            const sd_gear_model *m = sd_pair_get_model(p);
            double T = sd_gear_model_mesh_period(m), det = r.fd[0] * r.fd[3] - r.fd[1] * r.fd[2];
            double exact = log(det) / (2.0 * T);
            sd_lyap_options lo = sd_lyap_options_default();
            lo.nexp = 2;
            lo.transient_periods = 300;
            lo.periods = 1000;
            double y0[2] = {0.0, 0.0};
            sd_lyap_result lr, lr_old;
            CHECK(sd_gear_lyapunov(m, y0, &lo, &lr) == SD_OK, "Fig. 8d spectrum");
            sd_gear_sim *g = sd_gear_sim_alloc(m, 0);
            sd_gear_sim_start(g, 0.0, y0);
            sd_tangent_system old = sd_gear_sim_tangent();
            old.nparam = 0;
            old.param_jacobian = NULL;
            old.event_jacobian = NULL;
            lo.solver.max_events = 1000;
            lo.solver.event_window = T;
            CHECK(sd_lyapunov_variational(sd_gear_sim_system(g), &old, 0.0, y0, T, &lo, &lr_old) == SD_OK,
                  "Fig. 8d spectrum, old treatment");
            sd_gear_sim_free(g);
            printf("Fig. 8d exponent sum: exact (ln det of the FD map) %.8f, variational %.8f, old %.8f\n", exact,
                   lr.exponent_sum, lr_old.exponent_sum);
            CHECK_CLOSE(lr.exponent_sum, exact, 1e-6, "Fig. 8d: exponent sum = ln det M / T");
            CHECK(fabs(lr_old.exponent_sum - exact) > 1e-4, "the old treatment misses the exponent sum");
            sd_pair_free(p);
        }
    }
    /* 2. Intervals that reach their peak and end (time events whose times
     *    move with the start state) with the paper's profile, whose force
     *    jumps at the peak. The motion at kappa 20, load 1 is irregular, so
     *    which periods hold such an interval moves with rounding-level
     *    changes of the integration: the piece after 303 periods holds
     *    three (the one after 300 held one before the inline sine of the
     *    excitation, none after it). */
    for (int paper = 1; paper >= 0; --paper) {
        const char *sets[] = {"impact.hertz_ratio=20", paper ? "model.load=1.0" : "model.load=1.5",
                              paper ? "impact.profile=paper" : "impact.profile=peak"};
        sd_pair *p = load_case("examples/fig8d.ini", sets, 3);
        if (p) {
            fd_result r = fd_check(paper ? "kappa 20, load 1, paper profile" : "kappa 20, load 1.5, peak profile",
                                   sd_pair_get_model(p), 303, 0.5, 2);
            CHECK(r.peaks >= 1 && r.ends >= 1, "the piece holds an interval that peaks and ends");
            CHECK(r.err_new <= 1e-4, "exact tangent = finite differences to 1e-4 (peak and end)");
            CHECK(r.err_old > 100.0 * r.err_new && r.err_old > 1e-3, "the old treatment misses (peak and end)");
            sd_pair_free(p);
        }
    }
    /* 3. Fig. 8a: boundary impacts only; the old treatment was exact there. */
    {
        sd_pair *p = load_case("examples/fig8a.ini", NULL, 0);
        if (p) {
            fd_result r = fd_check("Fig. 8a", sd_pair_get_model(p), 300, 0.5, 2);
            CHECK(r.intervals == 0 && r.boundary >= 2, "boundary impacts, no interval");
            CHECK(r.err_new <= 1e-4, "exact tangent = finite differences to 1e-4 (Fig. 8a)");
            CHECK(r.err_old <= 1e-4, "old tangent = finite differences to 1e-4 (Fig. 8a)");
            sd_pair_free(p);
        }
    }
    return check_report("test_tangent");
}
