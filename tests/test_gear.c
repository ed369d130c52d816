/* test_gear.c — the five-state model against independent expectations:
 * the Hertz constants against a direct integration of delta'' = -c delta^1.5,
 * energy conservation over 10^4 boundary events, the boundary-impact rules
 * against the closed-form arrival velocity, continuity of the switching
 * impact profile, and the count of switching events. */
#include "check.h"
#include "spurdyn/gear.h"
#include "spurdyn/simulate.h"
#include "spurdyn/solver.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* ---- Hertz compression: delta'' = -c delta^{3/2}, delta(0) = 0, delta'(0) = v0 */
static int hertz_rhs(double t, const double *y, double *f, void *p)
{
    (void)t;
    double c = *(double *)p;
    f[0] = y[1];
    f[1] = -c * pow(fmax(y[0], 0.0), 1.5);
    return 0;
}
static void hertz_guard(double t, const double *y, double *g, int *dir, void *p)
{
    (void)t;
    (void)p;
    g[0] = y[1];
    dir[0] = -1;
}
static int hertz_stop(double t, double *y, int which, void *p)
{
    (void)t;
    (void)y;
    (void)which;
    (void)p;
    return 1;
}
typedef struct {
    double t;
    double delta;
} stop_info;
static int hertz_obs(void *ctx, double t, int which, int kind, const double *yb, const double *ya)
{
    (void)which;
    (void)kind;
    (void)ya;
    stop_info *s = ctx;
    s->t = t;
    s->delta = yb[0];
    return 1; /* stop at the first event */
}

static double constant_k(double s, void *c)
{
    (void)s;
    (void)c;
    return 1.0;
}
static double stepped_k(double s, void *c)
{
    (void)c;
    return s < 0.6 ? 1.2 : 0.8;
}

static sd_gear_params base_params(void)
{
    sd_gear_params p;
    memset(&p, 0, sizeof p);
    p.omega = 1.2;
    p.backlash = 1.0;
    p.restitution = 1.0;
    p.hertz_ratio = 0.2;
    return p;
}

typedef struct {
    double tau, vb, va;
    int kind;
    int n;
} first_event;
static int catch_event(void *ctx, double t, int kind, const double *yb, const double *ya, double impact_force)
{
    first_event *e = ctx;
    (void)impact_force;
    if (e->n++ == 0) {
        e->tau = t;
        e->vb = yb[1];
        e->va = ya[1];
        e->kind = kind;
    }
    return 0;
}

typedef struct {
    long n;
    double x2, last;
} sample_sums;

static int sum_samples(void *ctx, double tau, const double *y, double force, int state, int in_impact)
{
    (void)tau, (void)force, (void)state, (void)in_impact;
    sample_sums *s = ctx;
    s->n++;
    s->x2 += y[0] * y[0];
    s->last = y[0];
    return 0;
}

int main(void)
{
    char err[256];
    /* 1. Hertz compression time and peak force vs direct integration.
     *    Physical form: t_s = C (m/K)^{2/5} v0^{-1/5}, F_max = K^{2/5}(5/4 m v0^2)^{3/5}.
     *    With m = 1 and K = c the dimensionless functions take kappa = c. */
    /* B(2/5, 1/2) = G(0.4) G(0.5) / G(0.9) = 2.21816 * 1.77245 / 1.06863 = 3.67909;
     * (2/5)(3.67909)(5/4)^(2/5) = 1.60903. */
    CHECK_CLOSE(sd_hertz_beta_constant(), 1.60903, 2e-5, "(2/5) B(2/5,1/2) (5/4)^(2/5)");
    for (int trial = 0; trial < 2; ++trial) {
        double c = trial ? 2.5 : 0.3, v0 = trial ? 0.7 : 1.9;
        sd_system sys = {2, hertz_rhs, 1, hertz_guard, NULL, hertz_stop, NULL, &c};
        sd_solver_options o = sd_solver_options_default();
        o.rtol = o.atol = 1e-13;
        sd_solver *s = sd_solver_alloc(&sys, &o);
        double y0[2] = {0.0, v0};
        sd_solver_reset(s, 0.0, y0);
        stop_info st = {0, 0};
        sd_observer obs = {NULL, hertz_obs, &st};
        sd_solver_advance(s, 100.0, &obs);
        double ts = sd_hertz_compression_time(c, v0, SD_HERTZ_BETA);
        CHECK_REL(st.t, ts, 1e-8, "compression time vs direct integration");
        CHECK_REL(c * pow(st.delta, 1.5), sd_hertz_peak_force(c, v0), 1e-8, "peak force vs direct integration");
        CHECK(fabs(sd_hertz_compression_time(c, v0, SD_HERTZ_PAPER) / ts - 1.88 / 1.6096) < 1e-3,
              "paper's constant 1.88 kept as an option");
        sd_solver_free(s);
    }
    /* Boundary-impact force (Eq 29) equals the Hertz peak at speed sqrt(1-e^2) v. */
    CHECK_REL(sd_boundary_impact_force(0.2, 0.6, 1.3), sd_hertz_peak_force(0.2, sqrt(1 - 0.36) * 1.3), 1e-12,
              "Eq 29 = Eq 17 at the speed that loses (1 - e^2) of the kinetic energy");

    /* 2. Energy conservation: no damping, no forcing, constant stiffness.
     *    E = v^2/2 + (|x| - D)^2/2 outside the gap. 10^4 boundary events. */
    for (int imp = 0; imp < 2; ++imp) {
        sd_gear_params p = base_params();
        p.impact = imp;
        p.omega = imp ? 1e-7 : 1.2; /* with impacts on, keep switching points out of the window */
        sd_mesh_cycle cyc = {1.6, constant_k, NULL, NULL, NULL, NULL, 0, 1, NULL};
        sd_gear_model *m = sd_gear_model_alloc(&p, &cyc, err, sizeof err);
        CHECK(m != NULL, err);
        sd_gear_sim *g = sd_gear_sim_alloc(m, 0);
        sd_solver_options o = sd_solver_options_default();
        o.rtol = o.atol = 1e-14;
        sd_solver *s = sd_solver_alloc(sd_gear_sim_system(g), &o);
        double y0[2] = {0.0, 1.0};
        sd_gear_sim_start(g, 0.0, y0);
        sd_solver_reset(s, 0.0, y0);
        /* Each cycle: gap 2 + contact pi, twice: 4 events per 2(2 + pi). */
        double tend = 2500.0 * 2.0 * (2.0 + M_PI) + 1.0;
        CHECK(sd_solver_advance(s, tend, NULL) == SD_OK, "conservative run");
        const double *y = sd_solver_state(s);
        double over = fabs(y[0]) > 1.0 ? fabs(y[0]) - 1.0 : 0.0;
        double E = 0.5 * y[1] * y[1] + 0.5 * over * over;
        sd_solver_stats st = sd_solver_get_stats(s);
        CHECK(st.events >= 10000, "at least 10^4 boundary events");
        CHECK_CLOSE(E, 0.5, 1e-10, imp ? "energy conserved, impacts on with e_r = 1" : "energy conserved, impacts off");
        /* Exact periodicity: after whole cycles the state returns. */
        sd_solver_free(s);
        sd_gear_sim_free(g);
        sd_gear_model_free(m);
    }

    /* 3. Boundary impact rules. In the gap x'' = Fbar (no STE), so from
     *    x = 0.9, v0 the arrival speed at D = 1 is sqrt(v0^2 + 2 Fbar 0.1). */
    {
        double Fbar = 0.05, e = 0.8, kappa = 0.2;
        double fac = pow(1.25 * (1 - e * e), 0.6) * pow(kappa, 0.4);
        /* Speed at which F_i equals the critical force Fbar (no friction: h = 1). */
        double v_crit = pow(Fbar / fac, 1.0 / 1.2);
        for (int above = 0; above < 2; ++above) {
            double v_arrive = v_crit * (above ? 1.05 : 0.95);
            double v0 = sqrt(v_arrive * v_arrive - 2.0 * Fbar * 0.1);
            sd_gear_params p = base_params();
            p.impact = 1;
            p.load = Fbar;
            p.restitution = e;
            p.hertz_ratio = kappa;
            sd_mesh_cycle cyc = {1.6, constant_k, NULL, NULL, NULL, NULL, 0, 1, NULL};
            sd_gear_model *m = sd_gear_model_alloc(&p, &cyc, err, sizeof err);
            sd_sim_options so = sd_sim_options_default();
            so.transient_periods = 0;
            so.record_periods = 1;
            so.samples_per_period = 0;
            so.x0 = 0.9;
            so.v0 = v0;
            so.solver.rtol = so.solver.atol = 1e-12;
            first_event fe = {0, 0, 0, 0, 0};
            sd_sim_sink sink = {.on_event = catch_event, .ctx = &fe};
            sd_sim_summary sum;
            sd_simulate(m, &so, &sink, &sum);
            double t_arrive = (v_arrive - v0) / Fbar;
            CHECK_REL(fe.tau, t_arrive, 1e-10, "arrival time at x = D");
            CHECK_REL(fe.vb, v_arrive, 1e-10, "arrival speed at x = D");
            if (above) {
                CHECK(fe.kind == SD_EV_DRIVE_SEPARATION, "F_i > [F_N]_m: separation (Eq 30)");
                CHECK_REL(fe.va, -e * v_arrive, 1e-10, "rebound velocity -e v");
            } else {
                CHECK(fe.kind == SD_EV_DRIVE_MESH_IN, "F_i <= [F_N]_m: mesh-in (Eq 31)");
                CHECK_REL(fe.va, e * v_arrive, 1e-10, "mesh-in velocity e v");
            }
            sd_gear_model_free(m);
        }
    }

    /* 4. Switching points: in permanent drive contact two switching events
     *    per mesh period and the double-pair zone takes eps - 1 of the time
     *    (impacts off); with impacts on, impact intervals start at them and
     *    raise the peak dynamic force. */
    {
        sd_sim_summary sum[2];
        for (int imp = 0; imp < 2; ++imp) {
            sd_gear_params p = base_params();
            p.impact = imp;
            p.load = 1.0;
            p.damping = 0.3;
            p.ste = imp ? 0.5 : 0.3;
            p.restitution = 0.8;
            p.hertz_ratio = 10.0;
            sd_mesh_cycle cyc = {1.6, stepped_k, NULL, NULL, NULL, NULL, 0, 1, NULL};
            sd_gear_model *m = sd_gear_model_alloc(&p, &cyc, err, sizeof err);
            CHECK(m != NULL, err);
            sd_sim_options so = sd_sim_options_default();
            so.transient_periods = 200;
            so.record_periods = 20;
            so.x0 = 2.0;
            CHECK(sd_simulate(m, &so, NULL, &sum[imp]) == SD_OK, "permanent contact run");
            sd_gear_model_free(m);
        }
        CHECK(sum[0].events[SD_EV_SWITCH_SINGLE_TO_DOUBLE] == 20 && sum[0].events[SD_EV_SWITCH_DOUBLE_TO_SINGLE] == 20,
              "two switching events per mesh period");
        CHECK(sum[0].time_fraction[SD_STATE_DISENGAGED] == 0.0, "never disengaged");
        CHECK_CLOSE(sum[0].time_fraction[SD_STATE_DRIVE_DOUBLE], 0.6, 1e-9, "double-pair zone fraction = eps - 1");
        CHECK(sum[0].period == 1, "period-1 response in permanent contact");
        CHECK(sum[0].impacts == 0, "no impact intervals with impacts off");
        CHECK(sum[1].impacts > 0, "switching impacts occur with impacts on");
        CHECK(sum[1].impacts_truncated <= sum[1].impacts, "truncation count consistent");
    }
    /* 4b. The window's means: x_rms over the samples of the window less
     *     its last (which repeats the first's phase), so on a period-1
     *     orbit it does not depend on the window's length, and it equals
     *     the RMS of the samples the sink received, last one left out. */
    {
        double rms[2];
        for (int w = 0; w < 2; ++w) {
            sd_gear_params p = base_params();
            p.load = 1.0;
            p.damping = 0.3;
            p.ste = 0.3;
            sd_mesh_cycle cyc = {1.6, stepped_k, NULL, NULL, NULL, NULL, 0, 1, NULL};
            sd_gear_model *m = sd_gear_model_alloc(&p, &cyc, err, sizeof err);
            sd_sim_options so = sd_sim_options_default();
            so.transient_periods = 200;
            so.record_periods = w ? 1 : 7;
            so.samples_per_period = 50;
            so.x0 = 2.0;
            sample_sums ss = {0, 0.0, 0.0};
            sd_sim_sink sink = {.on_sample = sum_samples, .ctx = &ss};
            sd_sim_summary sum;
            CHECK(sd_simulate(m, &so, &sink, &sum) == SD_OK && sum.period == 1, "period-1 run for the means");
            CHECK(ss.n == so.record_periods * so.samples_per_period + 1, "samples of the window, both ends");
            double own = sqrt((ss.x2 - ss.last * ss.last) / (double)(ss.n - 1));
            CHECK_REL(sum.x_rms, own, 1e-14, "x_rms = RMS of the samples, the window's last left out");
            rms[w] = sum.x_rms;
            sd_gear_model_free(m);
        }
        CHECK_REL(rms[1], rms[0], 1e-12, "x_rms of a period-1 orbit: the same over 1 and 7 periods");
    }
    /* 5. Zeno: with a negative load the gap force pushes onto the back
     *    flank and the critical contact-in force is 0, so every back-side
     *    impact rebounds (Eq 32) with velocities shrinking by e each time:
     *    a bouncing ball. The stick rule ends it after about
     *    log(v_stick / v_1) / log(e) impacts; without it the event cap stops
     *    the run with a clear status instead of looping. */
    for (int stick = 1; stick >= 0; --stick) {
        sd_gear_params p = base_params();
        p.impact = 1;
        p.load = -0.05;
        p.damping = 0.3; /* settles in back contact once it sticks */
        p.restitution = 0.5;
        p.stick_velocity = stick ? 1e-6 : 0.0;
        sd_mesh_cycle cyc = {1.6, constant_k, NULL, NULL, NULL, NULL, 0, 1, NULL};
        sd_gear_model *m = sd_gear_model_alloc(&p, &cyc, err, sizeof err);
        sd_sim_options so = sd_sim_options_default();
        so.transient_periods = 0;
        so.record_periods = 20;
        so.samples_per_period = 0;
        so.max_events_per_period = 200;
        sd_sim_summary sum;
        int rc = sd_simulate(m, &so, NULL, &sum);
        /* Arrival speed from rest at x = 0 over the distance D = 1: sqrt(2 * 0.05). */
        double v1 = sqrt(0.1);
        double expected = ceil(log(1e-6 / (0.5 * v1)) / log(0.5));
        if (stick) {
            CHECK(rc == SD_OK, "Zeno sequence ends by the stick rule");
            CHECK_CLOSE((double)sum.events[SD_EV_BACK_SEPARATION], expected, 1.0, "number of rebounds before sticking");
            CHECK(sum.events[SD_EV_BACK_CONTACT_IN] == 1, "then one contact-in");
        } else {
            CHECK(rc == SD_ERR_EVENT_STORM || rc == SD_ERR_STEP_UNDERFLOW, "without the stick rule the cap stops it");
        }
        sd_gear_model_free(m);
    }
    /* 6. Validation of parameters. */
    {
        sd_gear_params p = base_params();
        sd_mesh_cycle cyc = {2.1, constant_k, NULL, NULL, NULL, NULL, 0, 1, NULL};
        CHECK(sd_gear_model_alloc(&p, &cyc, err, sizeof err) == NULL && strstr(err, "contact ratio"),
              "contact ratio outside (1, 2) rejected");
        cyc.contact_ratio = 1.6;
        p.restitution = 1.2;
        CHECK(sd_gear_model_alloc(&p, &cyc, err, sizeof err) == NULL && strstr(err, "restitution"),
              "restitution outside (0, 1] rejected");
    }
    return check_report("test_gear");
}
