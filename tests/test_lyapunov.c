/* test_lyapunov.c — Lyapunov exponents against independent expectations:
 * the Lorenz system's published spectrum and its exact sum; the exact
 * exponent-sum invariant of an impact oscillator with restitution, which
 * only the saltation-corrected estimate satisfies; and agreement of the
 * variational and two-trajectory estimates on the gear model, with and
 * without switching-impact intervals. */
#include "check.h"
#include "spurdyn/lyapunov.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"

#include <math.h>
#include <stdio.h>

/* ---- Lorenz: sigma 10, rho 28, beta 8/3 -------------------------------- */
static int lorenz(double t, const double *y, double *f, void *p)
{
    (void)t;
    (void)p;
    f[0] = 10.0 * (y[1] - y[0]);
    f[1] = y[0] * (28.0 - y[2]) - y[1];
    f[2] = y[0] * y[1] - 8.0 / 3.0 * y[2];
    return 0;
}
static int lorenz_jac(double t, const double *y, double *J, void *p)
{
    (void)t;
    (void)p;
    double j[9] = {-10, 10, 0, 28 - y[2], -1, -y[0], y[1], y[0], -8.0 / 3.0};
    for (int i = 0; i < 9; ++i) J[i] = j[i];
    return 0;
}

/* ---- impact oscillator: x'' + c x' + x = A cos(w t), x <= b, v+ = -e v- -- */
typedef struct {
    double c, A, w, b, e;
    unsigned long impacts;
} osc;
static int osc_rhs(double t, const double *y, double *f, void *p)
{
    const osc *o = p;
    f[0] = y[1];
    f[1] = -o->c * y[1] - y[0] + o->A * cos(o->w * t);
    return 0;
}
static int osc_jac(double t, const double *y, double *J, void *p)
{
    (void)t;
    (void)y;
    const osc *o = p;
    J[0] = 0;
    J[1] = 1;
    J[2] = -1;
    J[3] = -o->c;
    return 0;
}
static void osc_guard(double t, const double *y, double *g, int *dir, void *p)
{
    (void)t;
    g[0] = y[0] - ((const osc *)p)->b;
    dir[0] = +1;
}
static int osc_event(double t, double *y, int which, void *p)
{
    (void)t;
    (void)which;
    osc *o = p;
    y[0] = o->b;
    y[1] = -o->e * y[1];
    o->impacts++;
    return 1;
}
static void osc_reset_jac(double *R, void *p)
{
    R[0] = 1;
    R[1] = R[2] = 0;
    R[3] = -((const osc *)p)->e;
}

static sd_pair *gear_case(const char *const *sets, int n)
{
    size_t ns;
    const sd_config_key *schema = sd_schema(&ns);
    sd_config *c = sd_config_alloc(schema, ns);
    char err[512];
    for (int i = 0; i < n; ++i) CHECK(sd_config_set(c, sets[i], err, sizeof err) == 0, err);
    sd_pair *p = sd_pair_from_config(c, err, sizeof err);
    CHECK(p != NULL, err);
    sd_config_free(c);
    return p;
}

int main(void)
{
    /* 1. Lorenz: lambda = (0.9056, 0, -14.5723) (Sprott's tables); the sum is
     *    exactly -(sigma + 1 + beta) = -13.6667. */
    {
        sd_system sys = {3, lorenz, 0, NULL, NULL, NULL, NULL, NULL};
        sd_tangent_system tan = {.jacobian = lorenz_jac};
        sd_lyap_options o = sd_lyap_options_default();
        o.nexp = 3;
        o.transient_periods = 50;
        o.periods = 5000;
        o.solver.rtol = o.solver.atol = 1e-9;
        double y0[3] = {1.0, 1.0, 20.0};
        sd_lyap_result r;
        CHECK(sd_lyapunov_variational(&sys, &tan, 0.0, y0, 0.5, &o, &r) == SD_OK, "Lorenz runs");
        printf("Lorenz: %.4f %.4f %.4f (sum %.6f, top error %.3g)\n", r.exponent[0], r.exponent[1], r.exponent[2],
               r.exponent_sum, r.top_error);
        CHECK_CLOSE(r.exponent[0], 0.9056, 0.03, "Lorenz top exponent");
        CHECK_CLOSE(r.exponent[1], 0.0, 0.02, "Lorenz zero exponent");
        CHECK_CLOSE(r.exponent[2], -14.5723, 0.05, "Lorenz third exponent");
        CHECK_CLOSE(r.exponent_sum, -(10.0 + 1.0 + 8.0 / 3.0), 1e-6, "Lorenz sum = -(sigma + 1 + beta)");
    }
    /* 2. Impact oscillator: the tangent map's determinant is exp(int tr J)
     *    times prod det S, det S = e^2 per impact, so the exponents sum to
     *    -c + 2 nu ln e exactly (nu = impacts per unit time). Without the
     *    saltation term the reset alone has |det R| = e: sum -c + nu ln e. */
    for (int salt = 1; salt >= 0; --salt) {
        osc o = {0.1, 0.8, 1.3, 0.3, 0.7, 0};
        sd_system sys = {2, osc_rhs, 1, osc_guard, NULL, osc_event, NULL, &o};
        sd_tangent_system tan = {.jacobian = osc_jac, .reset_jacobian = osc_reset_jac};
        sd_lyap_options lo = sd_lyap_options_default();
        lo.nexp = 2;
        lo.transient_periods = 0;
        lo.periods = 400;
        lo.saltation = salt;
        lo.solver.rtol = lo.solver.atol = 1e-11;
        double y0[2] = {0.0, 0.0};
        sd_lyap_result r;
        CHECK(sd_lyapunov_variational(&sys, &tan, 0.0, y0, 2.0 * M_PI / 1.3, &lo, &r) == SD_OK, "impact oscillator runs");
        double nu = (double)o.impacts / r.time; /* no transient: all impacts are in the window */
        double exact = -0.1 + 2.0 * nu * log(0.7);
        printf("impact oscillator (saltation %d): %.6f %.6f sum %.8f, invariant %.8f, %lu impacts\n", salt,
               r.exponent[0], r.exponent[1], r.exponent_sum, exact, o.impacts);
        CHECK(o.impacts > 100, "many impacts");
        if (salt) {
            CHECK_CLOSE(r.exponent_sum, exact, 1e-6, "saltation: exponent sum = -c + 2 nu ln e");
        } else {
            CHECK_CLOSE(r.exponent_sum, -0.1 + nu * log(0.7), 1e-6, "no saltation: sum = -c + nu ln e");
            CHECK(fabs(r.exponent_sum - exact) > 0.01, "the no-saltation estimate is measurably wrong");
        }
    }
    /* 3. Gear model: variational and two-trajectory estimates agree on a
     *    chaotic case (Fig. 8c without impact) and both are negative on the
     *    period-1 Fig. 8d case. */
    {
        const char *chaotic[] = {"model.omega=1.2", "model.load=0.09", "model.damping=0.15", "model.ste=0.2",
                                 "impact.enabled=false"};
        const char *periodic[] = {"impact.hertz=paper"};
        for (int k = 0; k < 2; ++k) {
            sd_pair *p = k ? gear_case(periodic, 1) : gear_case(chaotic, 5);
            if (!p) continue;
            sd_lyap_options lo = sd_lyap_options_default();
            lo.transient_periods = 300;
            lo.periods = 3000;
            double y0[2] = {0.0, 0.0};
            sd_lyap_result rv, rt;
            CHECK(sd_gear_lyapunov(sd_pair_get_model(p), y0, &lo, &rv) == SD_OK, "gear variational");
            CHECK(sd_gear_lyapunov_two_trajectory(sd_pair_get_model(p), y0, &lo, &rt) == SD_OK, "gear two-trajectory");
            printf("gear %s: variational %.5f +- %.5f, two-trajectory %.5f +- %.5f\n", k ? "periodic" : "chaotic",
                   rv.exponent[0], rv.top_error, rt.exponent[0], rt.top_error);
            if (k) {
                CHECK(rv.exponent[0] < -0.01 && rt.exponent[0] < -0.01, "period-1 motion: TLE < 0");
            } else {
                CHECK(rv.exponent[0] > 0.01, "chaotic motion: TLE > 0");
                CHECK_CLOSE(rt.exponent[0], rv.exponent[0], 0.15 * fabs(rv.exponent[0]) + 3 * (rv.top_error + rt.top_error),
                            "variational and two-trajectory agree");
            }
            sd_pair_free(p);
        }
    }
    /* 4. Impacting gear cases, where switching-impact intervals make the
     *    tangent dynamics depend on the interval's parameters (docs/MODEL.md
     *    §9.6): Fig. 8c with impacts (chaotic, a few intervals) and Fig. 8d
     *    (period 1, an interval in every period). The exact variational
     *    estimate and the two-trajectory one (interval parameters pulled
     *    back with the state) agree within their combined errors; the old
     *    treatment (parameters fixed, S = I at the interval's events) is
     *    printed beside them. */
    {
        const char *c8[] = {"model.omega=1.2", "model.load=0.09", "model.damping=0.15", "model.ste=0.2",
                            "impact.hertz=paper"};
        const char *d8[] = {"model.omega=1.2", "model.load=0.14", "model.damping=0.2", "model.ste=0.14",
                            "impact.hertz=paper"};
        for (int k = 0; k < 2; ++k) {
            sd_pair *p = k ? gear_case(d8, 5) : gear_case(c8, 5);
            if (!p) continue;
            const sd_gear_model *m = sd_pair_get_model(p);
            sd_lyap_options lo = sd_lyap_options_default();
            lo.transient_periods = 300;
            lo.periods = k ? 3000 : 6000;
            double y0[2] = {0.0, 0.0};
            sd_lyap_result rv, rt, ro;
            CHECK(sd_gear_lyapunov(m, y0, &lo, &rv) == SD_OK, "gear variational (impacts)");
            CHECK(sd_gear_lyapunov_two_trajectory(m, y0, &lo, &rt) == SD_OK, "gear two-trajectory (impacts)");
            /* The old treatment, through the generic entry point. */
            sd_gear_sim *g = sd_gear_sim_alloc(m, 0);
            sd_gear_sim_start(g, 0.0, y0);
            sd_tangent_system old = sd_gear_sim_tangent();
            old.nparam = 0;
            old.param_jacobian = NULL;
            old.event_jacobian = NULL;
            sd_lyap_options oo = lo;
            oo.solver.max_events = 1000;
            oo.solver.event_window = sd_gear_model_mesh_period(m);
            CHECK(sd_lyapunov_variational(sd_gear_sim_system(g), &old, 0.0, y0, sd_gear_model_mesh_period(m), &oo,
                                          &ro) == SD_OK,
                  "gear variational, old treatment");
            unsigned long impacts;
            sd_gear_sim_counts(g, NULL, &impacts, NULL);
            sd_gear_sim_free(g);
            printf("gear %s with impacts (%lu intervals in %ld periods): variational %.5f +- %.5f, two-trajectory "
                   "%.5f +- %.5f, old variational %.5f\n",
                   k ? "Fig. 8d" : "Fig. 8c", impacts, lo.transient_periods + lo.periods, rv.exponent[0], rv.top_error,
                   rt.exponent[0], rt.top_error, ro.exponent[0]);
            CHECK(impacts > 10, "the run holds switching-impact intervals");
            CHECK_CLOSE(rt.exponent[0], rv.exponent[0], 3.0 * (rv.top_error + rt.top_error),
                        "impacting case: variational and two-trajectory agree within their errors");
            if (k) CHECK(rv.exponent[0] < -0.01, "Fig. 8d is period 1: TLE < 0");
            else CHECK(rv.exponent[0] > 0.01, "Fig. 8c with impacts is chaotic: TLE > 0");
            sd_pair_free(p);
        }
    }
    return check_report("test_lyapunov");
}
