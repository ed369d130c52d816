/* pe.c — potential-energy single-pair stiffness (Hertz, the tooth beams of
 * tooth.c from the root or the base circle, Sainsot fillet foundation), the
 * same with a cracked or pitted tooth, and the direct mesh stiffness over
 * the mesh cycle. Derivation and sources: docs/MODEL.md, sections 3.1, 3.5. */
#include "spurdyn/stiffness.h"
#include "spurdyn/status.h"

#include "tooth.h"

#include "../util/phase.h"

#include <gsl/gsl_integration.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static const double SD_PI = 3.14159265358979323846;

/* 64 points: the integrands are analytic on the closed interval, the nearest
 * complex singularity (the tooth's pointed tip) far enough that the rule is
 * exact to rounding; a fixed rule also keeps k(eta) smooth for tabulation. */
enum { GL_POINTS = 64 };
/* Slices across the face width where a linear crack varies: its depth is
 * linear, the slice compliance smooth in it, so 16 points are plenty. */
enum { WIDTH_POINTS = 16 };

/* Sainsot et al. (2004) polynomial coefficients (A, B, C, D, E, F) of L*, M*,
 * P*, Q*: X = A/theta^2 + B h^2 + C h/theta + D/theta + E h + F. */
static const double SAINSOT[4][6] = {
    {-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045},
    {60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086},
    {-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236},
    {-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904},
};

double sd_stiffness_hertz(double E1, double nu1, double E2, double nu2, double L)
{
    return SD_PI * L / (2.0 * ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2));
}

/* Half tooth angle at the base circle; the shift term widens the tooth by
 * 2 x m tan(alpha_0) at the reference circle. */
static double half_angle_base(const sd_gear_design *d)
{
    double a0 = d->pressure_angle;
    return (SD_PI / 2.0 + 2.0 * d->profile_shift * tan(a0)) / d->teeth + (tan(a0) - a0);
}

/* Sainsot fillet-foundation compliance times E L. */
static double fillet_compliance(double a1, double rb, double rf, double theta_f, double h)
{
    double X[4];
    for (int j = 0; j < 4; ++j) {
        const double *c = SAINSOT[j];
        X[j] = c[0] / (theta_f * theta_f) + c[1] * h * h + c[2] * h / theta_f + c[3] / theta_f + c[4] * h + c[5];
    }
    /* u_f: from the root circle to where the force line crosses the tooth
     * centre line, which lies at r_b / cos(alpha_1) from the gear centre. */
    double uf = rb / cos(a1) - rf;
    double Sf = 2.0 * rf * theta_f;
    double q = uf / Sf, ta = tan(a1), ca = cos(a1);
    return ca * ca * (X[0] * q * q + X[1] * q + X[2] * (1.0 + X[3] * ta * ta));
}

/* Angle between the tooth centre line and the end of the rack-generated
 * fillet on the root circle: the rack tip-round centre sits at
 * x_c = pi m/4 + ((h_a* + c*) m - rho) tan(alpha_0) + rho / cos(alpha_0)
 * from the tooth centre along the rolling line, and rolls onto the root
 * circle at gear angle x_c / r. */
static double root_angle(const sd_gear_design *d, double rho_coef)
{
    double m = d->module, a0 = d->pressure_angle, rho = rho_coef * m;
    double xc = SD_PI * m / 4.0 + ((d->addendum_coef + d->clearance_coef) * m - rho) * tan(a0) + rho / cos(a0);
    return xc / (0.5 * m * d->teeth);
}

static double rack_coef(const sd_pe_options *opt, const sd_gear_design *d, int i)
{
    return opt->rack_tip_radius_coef[i] > 0.0 ? opt->rack_tip_radius_coef[i]
                                              : d->clearance_coef / (1.0 - sin(d->pressure_angle));
}

/* The cantilever of gear i for force angle a1 (docs/MODEL.md 3.1). */
static void beam_of(const sd_geometry *g, const sd_pe_options *opt, int i, double a1, sd_tooth_beam *b)
{
    const sd_gear_design *d = &g->design.gear[i];
    double rb = g->r_base[i], rf = g->r_root[i], a2 = half_angle_base(d);
    /* the base-circle beam: clamped at the base chord, no segment */
    *b = (sd_tooth_beam){.a1 = a1, .a2 = a2, .rb = rb, .nu = d->poisson, .alpha_hi = a2,
                         .h_base = rb * sin(a2)};
    b->h_root = b->h_base;
    if (opt->tooth == SD_TOOTH_BASE_CIRCLE) return;
    if (rf >= rb) {
        /* the involute point at radius r has a2 - alpha = sqrt(r^2/r_b^2 - 1) */
        b->alpha_hi = a2 - sqrt(rf * rf / (rb * rb) - 1.0);
        return;
    }
    double tf = root_angle(d, rack_coef(opt, d, i));
    double len = rb * cos(a2) - rf * cos(tf);
    if (len > 0.0) {
        b->seg_len = len;
        b->h_root = rf * sin(tf);
    }
}

/* Half thickness of the clamping section, where a root crack starts. */
static double clamp_half(const sd_tooth_beam *b)
{
    return b->seg_len > 0.0 ? b->h_root : b->rb * sd_tooth_half_thickness(b->a2, b->alpha_hi);
}

static int pit_active(const sd_tooth_fault *f)
{
    return f && f->pit_length > 0.0 && f->pit_width > 0.0;
}

/* Pit span as involute arc lengths from the base circle [m]. */
static void pit_span(const sd_geometry *g, const sd_tooth_fault *f, double *lo, double *hi)
{
    int i = f->gear;
    double rb = g->r_base[i], rc = f->pit_radius > 0.0 ? f->pit_radius : g->r_work[i];
    double sc = (rc * rc - rb * rb) / (2.0 * rb);
    *lo = sc - 0.5 * f->pit_length;
    *hi = sc + 0.5 * f->pit_length;
}

int sd_tooth_fault_jumps(const sd_geometry *g, const sd_tooth_fault *f, double *eta)
{
    if (!pit_active(f)) return 0;
    /* Inverse of sk = arm^2 / (2 r_b) (sd_stiffness_pair_faulty) with the
     * drive-flank arm eta p_b (pinion) or L_loa - eta p_b (gear). */
    double lo, hi, rb = g->r_base[f->gear], pb = g->base_pitch;
    pit_span(g, f, &lo, &hi);
    double a[2] = {sqrt(2.0 * rb * fmax(lo, 0.0)), sqrt(2.0 * rb * fmax(hi, 0.0))};
    for (int j = 0; j < 2; ++j) eta[j] = f->gear == SD_PINION ? a[j] / pb : (g->loa_length - a[j]) / pb;
    if (eta[0] > eta[1]) {
        double t = eta[0];
        eta[0] = eta[1];
        eta[1] = t;
    }
    return 2;
}

static int fault_active(const sd_tooth_fault *f)
{
    return f && (f->crack_depth > 0.0 || pit_active(f));
}

/* The message into why, and the field it concerns as the result. */
#define BAD(field, ...) return snprintf(why, whylen, __VA_ARGS__), field

const char *sd_tooth_fault_check(const sd_geometry *g, const sd_pe_options *opt, const sd_tooth_fault *f, char *why,
                                 size_t whylen)
{
    static const sd_pe_options defaults;
    if (!f) return NULL;
    if (!opt) opt = &defaults;
    if (f->gear != SD_PINION && f->gear != SD_GEAR)
        BAD("gear", "gear index %d (allowed: 0 pinion, 1 gear)", f->gear);
    const int i = f->gear;
    const double L = g->face_width;
    if (!(f->crack_depth >= 0.0) || !isfinite(f->crack_depth))
        BAD("crack_depth", "crack depth %g m (allowed: >= 0)", f->crack_depth);
    sd_tooth_beam b;
    beam_of(g, opt, i, 0.0, &b);
    if (f->crack_depth > 0.0) {
        if (!(f->crack_angle > 0.0 && f->crack_angle <= 0.5 * SD_PI))
            BAD("crack_angle", "crack angle %g rad (allowed: (0, pi/2])", f->crack_angle);
        double h0 = clamp_half(&b), qmax = h0 / sin(f->crack_angle);
        if (!(f->crack_depth < qmax))
            BAD("crack_depth",
                "crack depth %.6g mm reaches the tooth centre line (allowed: < %.6g mm at this crack angle)",
                f->crack_depth * 1e3, qmax * 1e3);
        if (f->crack_profile != SD_CRACK_UNIFORM && f->crack_profile != SD_CRACK_LINEAR)
            BAD("crack_width", "crack profile %d (allowed: uniform, linear)", (int)f->crack_profile);
        if (f->crack_profile == SD_CRACK_LINEAR && !(f->crack_width <= L))
            BAD("crack_width", "crack width %.6g mm (allowed: <= face width %.6g mm; 0: the face width)",
                f->crack_width * 1e3, L * 1e3);
    }
    const char *names[3] = {"pit_length", "pit_width", "pit_depth"};
    const double vals[3] = {f->pit_length, f->pit_width, f->pit_depth};
    for (int k = 0; k < 3; ++k)
        if (!(vals[k] >= 0.0) || !isfinite(vals[k])) BAD(names[k], "%g m (allowed: >= 0)", vals[k]);
    if (!pit_active(f)) return NULL;
    if (!(f->pit_width < L))
        BAD("pit_width", "pit width %.6g mm (allowed: < face width %.6g mm)", f->pit_width * 1e3, L * 1e3);
    double rb = g->r_base[i], ra = g->r_tip[i], lo, hi;
    double alo = b.alpha_hi; /* start of the involute flank */
    double s0 = 0.5 * rb * (b.a2 - alo) * (b.a2 - alo), s1 = (ra * ra - rb * rb) / (2.0 * rb);
    if (!(isfinite(f->pit_radius))) BAD("pit_radius", "pit radius %g m (allowed: finite)", f->pit_radius);
    pit_span(g, f, &lo, &hi);
    if (!(lo >= s0 && hi <= s1))
        BAD(f->pit_radius > 0.0 ? "pit_radius" : "pit_length",
            "pit of length %.6g mm at radius %.6g mm leaves the flank (allowed: inside the involute from "
            "radius %.6g to %.6g mm)",
            f->pit_length * 1e3, (f->pit_radius > 0.0 ? f->pit_radius : g->r_work[i]) * 1e3,
            hypot(rb, rb * (b.a2 - alo)) * 1e3, ra * 1e3);
    double hmin = rb * fmin(sd_tooth_half_thickness(b.a2, b.a2 - sqrt(2.0 * lo / rb)),
                            sd_tooth_half_thickness(b.a2, b.a2 - sqrt(2.0 * hi / rb)));
    if (!(f->pit_depth < hmin))
        BAD("pit_depth", "pit depth %.6g mm (allowed: < %.6g mm, the half thickness under the pit)",
            f->pit_depth * 1e3, hmin * 1e3);
    return NULL;
}
#undef BAD

/* num / x, INFINITY for a zero compliance (no segment, alpha_1 = 0). */
static double over(double num, double x)
{
    return x > 0.0 ? num / x : INFINITY;
}

/* Sums of width / compliance over a tooth's slices, in the order of
 * sd_pair_stiffness: tooth, bending, shear, axial, root bending, shear, axial. */
enum { NSUMS = 7 };

static void add_slice(double acc[NSUMS], const sd_tooth_beam *b, const sd_tooth_cut *cut,
                      const gsl_integration_glfixed_table *t, double width)
{
    double inv[3], seg[3];
    sd_tooth_energy(b, cut, t, inv, seg);
    acc[0] += width / (inv[0] + inv[1] + inv[2]);
    for (int m = 0; m < 3; ++m) {
        acc[1 + m] += over(width, inv[m]);
        acc[4 + m] += over(width, seg[m]);
    }
}

/* The faulty tooth as slices across the face in parallel (Chen & Shao
 * 2011): each slice carries its own crack depth and pit; slices under a pit
 * that the contact line crosses carry no load. */
static void faulty_tooth(const sd_geometry *g, const sd_tooth_fault *f, const sd_tooth_beam *b, int in_pit,
                         const gsl_integration_glfixed_table *t, double acc[NSUMS])
{
    const double L = g->face_width, nu = f->crack_angle, h0 = clamp_half(b);
    const int linear = f->crack_depth > 0.0 && f->crack_profile == SD_CRACK_LINEAR;
    const double wc = linear ? (f->crack_width > 0.0 ? f->crack_width : L) : L;
    const int pit = pit_active(f);
    double lo = 0.0, hi = 0.0;
    if (pit) pit_span(g, f, &lo, &hi);
    double wb[4] = {0.0, L, L, L};
    int n = 2;
    if (pit) wb[n++] = f->pit_width;
    if (linear && wc < L) wb[n++] = wc;
    qsort(wb, (size_t)n, sizeof *wb, sd_cmp_double);
    gsl_integration_glfixed_table *tw = linear ? gsl_integration_glfixed_table_alloc(WIDTH_POINTS) : NULL;
    for (int j = 0; j + 1 < n; ++j) {
        double u = wb[j], v = wb[j + 1], mid = 0.5 * (u + v);
        if (!(v > u)) continue;
        int pitted = pit && mid < f->pit_width;
        if (pitted && in_pit) continue;
        sd_tooth_cut cut = {INFINITY, pitted ? lo : 0.0, pitted ? hi : 0.0, pitted ? f->pit_depth : 0.0};
        if (linear && mid < wc && tw) {
            for (size_t k = 0; k < tw->n; ++k) {
                double w, wq;
                gsl_integration_glfixed_point(u, v, k, &w, &wq, tw);
                double q = f->crack_depth * (1.0 - w / wc);
                cut.hq = q > 0.0 ? h0 - q * sin(nu) : INFINITY;
                add_slice(acc, b, &cut, t, wq);
            }
        } else {
            double q = linear ? 0.0 : f->crack_depth;
            cut.hq = q > 0.0 ? h0 - q * sin(nu) : INFINITY;
            add_slice(acc, b, &cut, t, v - u);
        }
    }
    if (tw) gsl_integration_glfixed_table_free(tw);
}

int sd_stiffness_pair_faulty(const sd_geometry *g, const sd_pe_options *opt, const sd_tooth_fault *fault, double eta,
                             sd_pair_stiffness *out)
{
    static const sd_pe_options defaults;
    if (!g || !out || !isfinite(eta)) return SD_ERR_INPUT;
    if (!opt) opt = &defaults;
    if (opt->tooth != SD_TOOTH_WHOLE && opt->tooth != SD_TOOTH_BASE_CIRCLE) return SD_ERR_INPUT;
    char why[200];
    if (sd_tooth_fault_check(g, opt, fault, why, sizeof why)) return SD_ERR_INPUT;
    if (!fault_active(fault)) fault = NULL;
    double arm[2] = {sd_geometry_arm(g, SD_FLANK_DRIVE, SD_PINION, eta),
                     sd_geometry_arm(g, SD_FLANK_DRIVE, SD_GEAR, eta)};
    if (!(arm[0] > 0.0 && arm[1] > 0.0)) return SD_ERR_INPUT;

    int in_pit = 0;
    if (fault && pit_active(fault)) {
        double lo, hi, rb = g->r_base[fault->gear], sk = arm[fault->gear] * arm[fault->gear] / (2.0 * rb);
        pit_span(g, fault, &lo, &hi);
        in_pit = sk > lo && sk < hi;
    }
    gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(GL_POINTS);
    if (!t) return SD_ERR_NOMEM;
    sd_pair_stiffness r;
    r.eta = eta;
    /* the pair acts over the loaded contact width */
    const double L = in_pit ? g->face_width - fault->pit_width : g->face_width;
    r.contact_width = L;
    const sd_gear_design *dp = &g->design.gear[0], *dg = &g->design.gear[1];
    r.k_hertz = sd_stiffness_hertz(dp->youngs_modulus, dp->poisson, dg->youngs_modulus, dg->poisson, L);
    double compliance = 1.0 / r.k_hertz;
    int bad = 0;
    for (int i = 0; i < 2; ++i) {
        const sd_gear_design *d = &g->design.gear[i];
        const double E = d->youngs_modulus, EL = E * L;
        /* The force is normal to the involute, i.e. along the line of action
         * tangent to the base circle: its angle to the normal of the tooth
         * centre line is tan(alpha_k) - alpha_2 with tan(alpha_k) = arm/r_b. */
        double a1 = arm[i] / g->r_base[i] - half_angle_base(d);
        r.alpha1[i] = a1;
        sd_tooth_beam b;
        beam_of(g, opt, i, a1, &b);
        /* A healthy tooth is one slice of width E L (times 1): the same
         * arithmetic as E L / compliance, bit for bit. */
        double acc[NSUMS] = {0}, scale = 1.0;
        if (fault && fault->gear == i) {
            faulty_tooth(g, fault, &b, in_pit, t, acc);
            scale = E;
        } else {
            add_slice(acc, &b, NULL, t, EL);
        }
        double *k[NSUMS] = {r.k_tooth, r.k_bending, r.k_shear, r.k_axial,
                            r.k_root_bending, r.k_root_shear, r.k_root_axial};
        for (int m = 0; m < NSUMS; ++m) k[m][i] = scale * acc[m];
        compliance += 1.0 / r.k_tooth[i];
        r.fillet_h[i] = 0.0;
        r.fillet_theta[i] = 0.0;
        if (opt->no_fillet_foundation) {
            r.k_fillet[i] = INFINITY;
        } else {
            double rf = g->r_root[i];
            double rint = opt->rim_radius[i] > 0.0 ? opt->rim_radius[i]
                        : opt->bore_radius[i] > 0.0 ? opt->bore_radius[i] : rf / 3.0;
            double rho = rack_coef(opt, d, i), tf = root_angle(d, rho);
            double cf = rint < rf && isfinite(rho) ? fillet_compliance(a1, g->r_base[i], rf, tf, rf / rint)
                                                   : NAN;
            if (!(cf > 0.0)) {
                bad = 1;
                break;
            }
            r.fillet_h[i] = rf / rint;
            r.fillet_theta[i] = tf;
            r.k_fillet[i] = EL / cf;
            compliance += cf / EL;
        }
    }
    gsl_integration_glfixed_table_free(t);
    if (bad) return SD_ERR_INPUT;
    r.k_total = 1.0 / compliance;
    *out = r;
    return 0;
}

int sd_stiffness_pair(const sd_geometry *g, const sd_pe_options *opt, double eta, sd_pair_stiffness *out)
{
    return sd_stiffness_pair_faulty(g, opt, NULL, eta, out);
}

double sd_stiffness_mesh_direct(const sd_geometry *g, const sd_pe_options *opt, double s)
{
    double ph = sd_phase(s), eta = g->eta_A[SD_FLANK_DRIVE] + ph;
    sd_pair_stiffness p;
    if (sd_stiffness_pair(g, opt, eta, &p)) return NAN;
    double k = p.k_total;
    if (ph < g->contact_ratio - 1.0) {
        /* the earlier pair, one base pitch ahead, has not left yet */
        if (sd_stiffness_pair(g, opt, eta + 1.0, &p)) return NAN;
        k += p.k_total;
    }
    return k;
}
