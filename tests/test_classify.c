/* test_classify.c — motion classification (spurdyn/classify.h) against
 * independent expectations:
 *   quasi-periodic  the undamped linear oscillator x'' + w0^2 x = F cos t
 *                   with w0 = sqrt(2): its stroboscopic points lie exactly
 *                   on the ellipse (x - F/(w0^2-1))^2 + (v/w0)^2 = const
 *                   (checked to 2e-6) and its exponents are exactly 0;
 *                   also synthetic golden-mean rotations on a circle and a
 *                   non-convex curve r = 1 + 0.6 cos 3θ (a torus map);
 *   chaotic         Ueda's x'' + 0.05 x' + x^3 = 7.5 cos t, published TLE
 *                   about 0.1 (Ueda 1980; accepted in [0.07, 0.14]);
 *   periodic        the damped linear oscillator (period 1, its section
 *                   point equal to the closed-form steady state);
 *   unresolved      a finite 100-point set (rational rotation 7/100, not
 *                   periodic within max_period 64), a pseudo-random cloud
 *                   in the unit square, a negative TLE without a period,
 *                   a NaN TLE;
 * the band rule at its edges, the option checks, and the strided period
 * detection equal to sd_detect_period for dim 2. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "spurdyn/classify.h"
#include "spurdyn/lyapunov.h"
#include "spurdyn/simulate.h"
#include "spurdyn/strobe.h"

typedef struct {
    double c, k, b, F;   /* x'' + c x' + k x + b x^3 = F cos t */
} osc;

static int rhs(double t, const double *y, double *f, void *p)
{
    const osc *o = p;
    f[0] = y[1];
    f[1] = -o->c * y[1] - o->k * y[0] - o->b * y[0] * y[0] * y[0] + o->F * cos(t);
    return 0;
}

static int jac(double t, const double *y, double *J, void *p)
{
    const osc *o = p;
    (void)t;
    J[0] = 0.0, J[1] = 1.0, J[2] = -o->k - 3.0 * o->b * y[0] * y[0], J[3] = -o->c;
    return 0;
}

#define NPTS 600

/* Strobe + TLE (from the last section point) + classification. */
static sd_classify_result run(osc *o, const double *y0, long transient, double *pts, sd_lyap_result *lr)
{
    sd_system sys = {2, rhs, 0, NULL, NULL, NULL, NULL, o};
    sd_tangent_system tan = {.jacobian = jac};
    sd_solver_options so = sd_solver_options_default();
    long n = 0;
    double T = 2.0 * M_PI;
    CHECK(sd_strobe(&sys, &so, 0.0, y0, T, transient, NPTS, pts, &n) == SD_OK && n == NPTS, "strobe");
    sd_lyap_options lo = sd_lyap_options_default();
    lo.transient_periods = 0;
    lo.periods = 800;
    CHECK(sd_lyapunov_variational(&sys, &tan, 0.0, pts + 2 * (NPTS - 1), T, &lo, lr) == SD_OK, "TLE");
    int period = sd_detect_period(pts, n, 64, 1e-6);
    sd_classify_options co = sd_classify_options_default();
    sd_classify_result c;
    CHECK(sd_classify(period, lr->exponent[0], lr->top_error, pts, (size_t)n, 2, &co, &c) == 0, "classify");
    return c;
}

static void test_linear_quasiperiodic(void)
{
    osc o = {0.0, 2.0, 0.0, 1.0};
    double y0[2] = {0.0, 0.0}, pts[2 * NPTS], xp = o.F / (o.k - 1.0), w0 = sqrt(o.k);
    sd_lyap_result lr;
    sd_classify_result c = run(&o, y0, 0, pts, &lr);
    double r0 = (y0[0] - xp) * (y0[0] - xp) + y0[1] * y0[1] / o.k, worst = 0.0;
    for (int i = 0; i < NPTS; ++i) {
        double dx = pts[2 * i] - xp, dv = pts[2 * i + 1] / w0;
        worst = fmax(worst, fabs(dx * dx + dv * dv - r0));
    }
    CHECK_CLOSE(worst, 0.0, 2e-6, "section points on the exact ellipse (r0 = 1; dopri5 drift over 600 periods)");
    CHECK_CLOSE(lr.exponent[0], 0.0, 2e-3, "TLE of a conservative linear system = 0");
    CHECK(c.motion == SD_MOTION_QUASIPERIODIC, "linear oscillator at w0 = sqrt 2: quasi-periodic");
    printf("linear w0 = sqrt2: TLE %.3g +- %.3g, band %.3g, gap ratio %.3f, crossings %zu -> %s\n",
           lr.exponent[0], lr.top_error, c.band, c.curve.gap_ratio, c.curve.crossings, sd_motion_name(c.motion));
}

static void test_ueda_chaotic(void)
{
    osc o = {0.05, 0.0, 1.0, 7.5};
    double y0[2] = {3.0, 4.0}, pts[2 * NPTS];
    sd_lyap_result lr;
    sd_classify_result c = run(&o, y0, 200, pts, &lr);
    CHECK(lr.exponent[0] > 0.07 && lr.exponent[0] < 0.14, "Ueda TLE about 0.1 (published)");
    CHECK(c.motion == SD_MOTION_CHAOTIC, "Ueda: chaotic");
    printf("Ueda: TLE %.4f +- %.4f, band %.3g -> %s\n", lr.exponent[0], lr.top_error, c.band,
           sd_motion_name(c.motion));
    /* Its section is not a closed curve either. */
    sd_classify_options co = sd_classify_options_default();
    sd_curve_stats st;
    CHECK(sd_curve_test(pts, NPTS, 2, &co, &st) == 0 && !st.pass, "Ueda section: no closed curve");
    printf("Ueda curve test: gap ratio %.2f, crossings %zu (%s)\n", st.gap_ratio, st.crossings, st.reason);
}

static void test_damped_periodic(void)
{
    osc o = {0.2, 2.0, 0.0, 1.0};
    double y0[2] = {1.0, 0.0}, pts[2 * NPTS];
    sd_lyap_result lr;
    sd_classify_result c = run(&o, y0, 300, pts, &lr);
    /* x_p = (k - 1) F / ((k - 1)^2 + c^2) cos t + c F / (...) sin t: at t = 0 mod 2 pi. */
    double den = (o.k - 1.0) * (o.k - 1.0) + o.c * o.c;
    CHECK_CLOSE(pts[2 * (NPTS - 1)], (o.k - 1.0) * o.F / den, 1e-8, "section x = closed-form steady state");
    CHECK_CLOSE(pts[2 * NPTS - 1], o.c * o.F / den, 1e-8, "section v = closed-form steady state");
    CHECK_CLOSE(lr.exponent[0], -o.c / 2.0, 5e-5, "TLE = -c/2 (underdamped linear; O(1/T) bias)");
    CHECK(c.motion == SD_MOTION_PERIODIC && c.period == 1, "damped linear: periodic-1");
    char buf[32];
    CHECK(strcmp(sd_motion_label(&c, buf, sizeof buf), "periodic-1") == 0, "label periodic-1");
}

/* n points of the rotation by rho on the curve r(θ) = 1 + a cos 3θ. */
static void rotation(double *pts, size_t n, double rho, double a)
{
    for (size_t i = 0; i < n; ++i) {
        double th = 2.0 * M_PI * fmod(rho * (double)i, 1.0), r = 1.0 + a * cos(3.0 * th);
        pts[2 * i] = 2.0 + r * cos(th);
        pts[2 * i + 1] = -1.0 + 0.5 * r * sin(th);
    }
}

static void test_synthetic(void)
{
    static double pts[2 * 2000];
    sd_classify_options co = sd_classify_options_default();
    sd_classify_result c;
    double golden = (sqrt(5.0) - 1.0) / 2.0;
    rotation(pts, 500, golden, 0.0);
    CHECK(sd_classify(0, 1e-4, 1e-4, pts, 500, 2, &co, &c) == 0 && c.motion == SD_MOTION_QUASIPERIODIC,
          "golden rotation on an ellipse: quasi-periodic");
    CHECK(c.curve.gap_ratio < 2.7, "three-gap theorem: longest gap < 2.62 mean (golden mean)");
    rotation(pts, 2000, golden, 0.6);
    CHECK(sd_classify(0, 0.0, 1e-4, pts, 2000, 2, &co, &c) == 0 && c.motion == SD_MOTION_QUASIPERIODIC,
          "golden rotation on the non-convex r = 1 + 0.6 cos 3θ: quasi-periodic");
    printf("non-convex curve: gap ratio %.3f, crossings %zu\n", c.curve.gap_ratio, c.curve.crossings);
    /* A finite set: rotation 7/100 (period 100 > max_period). */
    rotation(pts, 500, 0.07, 0.0);
    CHECK(sd_classify(0, 0.0, 1e-4, pts, 500, 2, &co, &c) == 0 && c.motion == SD_MOTION_UNRESOLVED,
          "period-100 finite set with TLE 0: unresolved");
    CHECK(c.curve.duplicates == 500, "all 500 points coincide with another");
    /* A cloud: a deterministic LCG in the unit square. */
    unsigned long s = 12345;
    for (int i = 0; i < 1000; ++i) {
        s = s * 6364136223846793005UL + 1442695040888963407UL;
        pts[i] = (double)(s >> 11) / 9007199254740992.0;
    }
    CHECK(sd_classify(0, 0.0, 1e-4, pts, 500, 2, &co, &c) == 0 && c.motion == SD_MOTION_UNRESOLVED,
          "random cloud with TLE 0: unresolved");
    printf("cloud: gap ratio %.2f, crossings %zu (%s)\n", c.curve.gap_ratio, c.curve.crossings, c.curve.reason);
    /* Too few points. */
    rotation(pts, 500, golden, 0.0);
    CHECK(sd_classify(0, 0.0, 1e-4, pts, 40, 2, &co, &c) == 0 && c.motion == SD_MOTION_UNRESOLVED,
          "40 points < min_points 64: unresolved");
    /* The band rule: band = max(3 err, 2e-3). */
    CHECK(sd_classify(0, 0.05, 0.01, pts, 500, 2, &co, &c) == 0 && c.motion == SD_MOTION_CHAOTIC,
          "TLE 0.05 > 3 x 0.01: chaotic");
    CHECK_CLOSE(c.band, 0.03, 1e-15, "band = 3 err");
    CHECK(sd_classify(0, 0.05, 0.02, pts, 500, 2, &co, &c) == 0 && c.motion == SD_MOTION_QUASIPERIODIC,
          "TLE 0.05 < 3 x 0.02: zero within the band, curve -> quasi-periodic");
    CHECK(sd_classify(0, 1.9e-3, 0.0, pts, 500, 2, &co, &c) == 0 && c.motion == SD_MOTION_QUASIPERIODIC,
          "TLE below the floor 2e-3: zero");
    CHECK(sd_classify(0, 2.1e-3, 0.0, pts, 500, 2, &co, &c) == 0 && c.motion == SD_MOTION_CHAOTIC,
          "TLE above the floor with zero error: chaotic");
    CHECK(sd_classify(0, -0.05, 0.001, pts, 500, 2, &co, &c) == 0 && c.motion == SD_MOTION_UNRESOLVED,
          "negative TLE without a period: unresolved");
    CHECK(sd_classify(0, NAN, NAN, pts, 500, 2, &co, &c) == 0 && c.motion == SD_MOTION_UNRESOLVED,
          "no TLE: unresolved");
    CHECK(sd_classify(3, NAN, NAN, NULL, 0, 2, &co, &c) == 0 && c.motion == SD_MOTION_PERIODIC && c.period == 3,
          "a detected period wins, TLE not needed");
}

static void test_options_and_period(void)
{
    char err[256];
    sd_classify_options o = sd_classify_options_default();
    CHECK(sd_classify_check(&o, 2, err, sizeof err) == 0 && err[0] == '\0', "defaults valid");
    o.plane[1] = 0;
    CHECK(sd_classify_check(&o, 2, err, sizeof err) == SD_ERR_BADARG && strstr(err, "plane"), "plane 0, 0");
    o = sd_classify_options_default();
    o.k_sigma = NAN;
    CHECK(sd_classify_check(&o, 2, err, sizeof err) == SD_ERR_BADARG && strstr(err, "k_sigma"), "k_sigma NaN");
    o = sd_classify_options_default();
    o.gap_factor = 0.5;
    CHECK(sd_classify_check(&o, 2, err, sizeof err) == SD_ERR_BADARG && strstr(err, "gap_factor"), "gap < 1");
    sd_classify_result c;
    CHECK(sd_classify(0, 0, 0, NULL, 0, 2, &o, &c) == SD_ERR_BADARG, "classify refuses bad options");
    /* Strided period detection. */
    double p2[2 * 300], p3[3 * 300];
    for (int i = 0; i < 300; ++i) {
        int ph = i % 3;
        p2[2 * i] = ph == 0 ? 1.0 : ph == 1 ? -0.5 : 0.25;
        p2[2 * i + 1] = ph * 0.1 + (i < 100 ? 1e-3 * (100 - i) : 0.0);
        p3[3 * i] = p2[2 * i], p3[3 * i + 1] = p2[2 * i + 1], p3[3 * i + 2] = (i % 2) * 1.0;
    }
    CHECK(sd_detect_period_strided(p2, 300, 2, 64, 1e-6) == sd_detect_period(p2, 300, 64, 1e-6) &&
              sd_detect_period(p2, 300, 64, 1e-6) == 3,
          "dim 2: strided = sd_detect_period = 3");
    CHECK(sd_detect_period_strided(p3, 300, 3, 64, 1e-6) == 6, "dim 3 with a period-2 third coordinate: 6");
}

int main(void)
{
    test_options_and_period();
    test_synthetic();
    test_damped_periodic();
    test_linear_quasiperiodic();
    test_ueda_chaotic();
    return check_report("test_classify");
}
