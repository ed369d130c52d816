/* geometry.c — involute spur-pair geometry (sd_geometry_init) and the
 * kinematic helpers on the line of action: friction arms, meshing radii and
 * sliding velocity. Formulas and sign conventions: docs/MODEL.md (stiffness
 * section) and include/spurdyn/geometry.h. */
#include "spurdyn/geometry.h"

#include "../util/err.h"

#include <math.h>

static const double SD_PI = 3.14159265358979323846;

static double involute(double a) { return tan(a) - a; }

/* Solves inv(a) = target on (0, pi/2). inv is convex and increasing there,
 * so Newton from above converges monotonically; start from a point that is
 * surely above the root. */
static int inverse_involute(double target, double guess, double *out)
{
    double a = guess;
    /* climb until we are above the root so the monotone argument holds */
    while (involute(a) < target && a < 1.5) a = 0.5 * (a + 1.5707963267948966);
    for (int it = 0; it < 100; ++it) {
        double t = tan(a), step = (t - a - target) / (t * t);
        a -= step;
        if (!(a > 0.0 && a < 1.5707963267948966)) return 1;
        if (fabs(step) <= 1e-15 * a) {
            *out = a;
            return 0;
        }
    }
    return 1;
}

static int positive_finite(double v) { return isfinite(v) && v > 0.0; }

static int check_gear(const sd_gear_design *d, const char *who, char *err, size_t errlen)
{
    if (d->teeth < 1) return sd_err(err, errlen, "%s: teeth = %d < 1", who, d->teeth);
    if (!positive_finite(d->module)) return sd_err(err, errlen, "%s: module must be positive and finite", who);
    if (!positive_finite(d->face_width))
        return sd_err(err, errlen, "%s: face width must be positive and finite", who);
    if (!positive_finite(d->youngs_modulus))
        return sd_err(err, errlen, "%s: Young's modulus must be positive and finite", who);
    if (!(isfinite(d->poisson) && d->poisson > 0.0 && d->poisson < 0.5))
        return sd_err(err, errlen, "%s: Poisson's ratio %g outside (0, 0.5)", who, d->poisson);
    if (!(isfinite(d->pressure_angle) && d->pressure_angle > 0.0 && d->pressure_angle < SD_PI / 4))
        return sd_err(err, errlen, "%s: pressure angle %g rad outside (0, pi/4)", who, d->pressure_angle);
    if (!positive_finite(d->addendum_coef))
        return sd_err(err, errlen, "%s: addendum coefficient must be positive and finite", who);
    if (!(isfinite(d->clearance_coef) && d->clearance_coef >= 0.0))
        return sd_err(err, errlen, "%s: clearance coefficient must be >= 0 and finite", who);
    if (!isfinite(d->profile_shift)) return sd_err(err, errlen, "%s: profile shift must be finite", who);
    if (!positive_finite(d->inertia)) return sd_err(err, errlen, "%s: inertia must be positive and finite", who);
    if (!(isfinite(d->roughness) && d->roughness >= 0.0))
        return sd_err(err, errlen, "%s: roughness must be >= 0 and finite", who);
    double sa = sin(d->pressure_angle);
    double zmin = 2.0 * (d->addendum_coef - d->profile_shift) / (sa * sa);
    if ((double)d->teeth < zmin)
        return sd_err(err, errlen, "%s: undercut: z=%d < %.4g (2(h_a*-x)/sin^2(alpha_0))", who, d->teeth, zmin);
    return 0;
}

int sd_geometry_init(sd_geometry *g, const sd_pair_design *d, char *err, size_t errlen)
{
    static const char *const who[2] = {"pinion", "gear"};
    if (!g || !d) return sd_err(err, errlen, "null geometry or design");
    for (int i = 0; i < 2; ++i)
        if (check_gear(&d->gear[i], who[i], err, errlen)) return SD_ERR_INPUT;
    const sd_gear_design *p = &d->gear[SD_PINION], *w = &d->gear[SD_GEAR];
    /* One base pitch must serve both gears, or they cannot mesh. */
    if (fabs(p->module - w->module) > 1e-12 * p->module)
        return sd_err(err, errlen, "pinion and gear modules differ (%g vs %g m)", p->module, w->module);
    if (fabs(p->pressure_angle - w->pressure_angle) > 1e-12)
        return sd_err(err, errlen, "pinion and gear pressure angles differ");

    sd_geometry out = {0};
    out.design = *d;
    const double m = p->module, a0 = p->pressure_angle;
    for (int i = 0; i < 2; ++i) {
        const sd_gear_design *e = &d->gear[i];
        out.r_pitch[i] = 0.5 * m * e->teeth;
        out.r_base[i] = out.r_pitch[i] * cos(a0);
        out.r_tip[i] = out.r_pitch[i] + (e->addendum_coef + e->profile_shift) * m;
        out.r_root[i] = out.r_pitch[i] - (e->addendum_coef + e->clearance_coef - e->profile_shift) * m;
        if (!(out.r_tip[i] > out.r_base[i]))
            return sd_err(err, errlen, "%s: tip radius %g m not above base radius %g m", who[i], out.r_tip[i],
                          out.r_base[i]);
        if (!(out.r_root[i] > 0.0)) return sd_err(err, errlen, "%s: root radius %g m <= 0", who[i], out.r_root[i]);
    }

    double xs = p->profile_shift + w->profile_shift;
    double aw = a0;
    if (xs != 0.0) {
        double target = involute(a0) + 2.0 * tan(a0) * xs / (double)(p->teeth + w->teeth);
        if (!(target > 0.0) || inverse_involute(target, a0 + 0.3, &aw))
            return sd_err(err, errlen, "no working pressure angle for profile shift sum %g", xs);
    }
    out.working_angle = aw;
    out.centre_distance = (out.r_base[0] + out.r_base[1]) / cos(aw);
    for (int i = 0; i < 2; ++i) out.r_work[i] = out.r_base[i] / cos(aw);
    out.base_pitch = SD_PI * m * cos(a0);
    out.face_width = fmin(p->face_width, w->face_width);
    out.loa_length = out.centre_distance * sin(aw);

    const double pb = out.base_pitch, n12 = out.loa_length;
    double tip_p = sqrt(out.r_tip[0] * out.r_tip[0] - out.r_base[0] * out.r_base[0]);
    double tip_g = sqrt(out.r_tip[1] * out.r_tip[1] - out.r_base[1] * out.r_base[1]);
    out.contact_ratio = (tip_p + tip_g - n12) / pb;
    /* Dimensions so large (or small) that the arithmetic overflows give no
     * contact ratio at all: say that rather than print "nan". */
    if (!isfinite(out.contact_ratio))
        return sd_err(err, errlen, "the dimensions overflow double precision (module %g m, teeth %d and %d): "
                      "no finite contact ratio", m, p->teeth, w->teeth);
    if (!(out.contact_ratio > 1.0 && out.contact_ratio < 2.0))
        return sd_err(err, errlen, "contact ratio %.4f outside (1, 2): the five-state model needs 1 < eps < 2",
                      out.contact_ratio);
    /* A contact cannot lie behind a base-circle tangent point (interference). */
    if (!(n12 - tip_g > 0.0) || !(n12 - tip_p > 0.0))
        return sd_err(err, errlen, "tip circle reaches past the other gear's tangent point (interference)");

    out.pos_A = n12 - tip_g;
    out.pos_Mo = tip_p;
    out.pos_B = out.pos_Mo - pb;
    out.pos_C = out.pos_A + pb;
    out.pos_P = out.r_base[0] * tan(aw);
    out.eta_A[SD_FLANK_DRIVE] = out.pos_A / pb;
    out.eta_D[SD_FLANK_DRIVE] = out.pos_Mo / pb;
    out.eta_P[SD_FLANK_DRIVE] = out.pos_P / pb;
    out.eta_A[SD_FLANK_BACK] = (n12 - tip_p) / pb;
    out.eta_D[SD_FLANK_BACK] = tip_g / pb;
    out.eta_P[SD_FLANK_BACK] = out.r_base[1] * tan(aw) / pb;
    *g = out;
    if (err && errlen) err[0] = '\0';
    return 0;
}

double sd_geometry_arm(const sd_geometry *g, int flank, int i, double eta)
{
    double own = eta * g->base_pitch;             /* arm of the gear eta is measured from */
    double other = g->loa_length - own;
    if (flank == SD_FLANK_BACK) return i == SD_GEAR ? own : other;
    return i == SD_PINION ? own : other;
}

double sd_geometry_radius(const sd_geometry *g, int flank, int i, double eta)
{
    return hypot(g->r_base[i], sd_geometry_arm(g, flank, i, eta));
}

double sd_geometry_sliding_velocity(const sd_geometry *g, int flank, double eta, double omega_p)
{
    double omega_g = omega_p * (double)g->design.gear[SD_PINION].teeth / (double)g->design.gear[SD_GEAR].teeth;
    return sd_geometry_arm(g, flank, SD_PINION, eta) * omega_p - sd_geometry_arm(g, flank, SD_GEAR, eta) * omega_g;
}
