/* test_stiffness.c — potential-energy pair stiffness against independently
 * written integrals (GSL cquad) and closed forms, limiting and symmetry
 * behaviour, tabulation accuracy, the rectangular / Fourier / table models
 * (including CSV error reporting) and the ISO 6336-1 cross-check. */
#define _POSIX_C_SOURCE 200809L /* mkstemp, for the temporary CSV files */
#include "check.h"

#include "spurdyn/geometry.h"
#include "spurdyn/pair.h"
#include "spurdyn/schema.h"
#include "spurdyn/stiffness.h"

#include <gsl/gsl_integration.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const double PI = 3.14159265358979323846;

static sd_pair_design table1(void)
{
    sd_pair_design d;
    memset(&d, 0, sizeof d);
    const int z[2] = {21, 26};
    const double b[2] = {50e-3, 45e-3}, E[2] = {163e9, 211e9}, nu[2] = {0.277, 0.33};
    for (int i = 0; i < 2; ++i) {
        sd_gear_design *g = &d.gear[i];
        g->teeth = z[i];
        g->module = 5e-3;
        g->pressure_angle = 20.0 * PI / 180.0;
        g->addendum_coef = 1.0;
        g->clearance_coef = 0.25;
        g->face_width = b[i];
        g->youngs_modulus = E[i];
        g->poisson = nu[i];
        g->inertia = 1e-3;
    }
    return d;
}

static sd_geometry geom(sd_pair_design d)
{
    sd_geometry g;
    char err[200];
    if (sd_geometry_init(&g, &d, err, sizeof err)) {
        fprintf(stderr, "geometry: %s\n", err);
        exit(2);
    }
    return g;
}

/* ---- independent integrands, written from the published formulas ------ */
typedef struct {
    double a1, a2, nu;
} tooth_par;

static double f_bend(double a, void *p)
{
    const tooth_par *t = p;
    double d = t->a2 - a, num = 1.0 + cos(t->a1) * (d * sin(a) - cos(a));
    return 3.0 * num * num * d * cos(a) / (2.0 * pow(sin(a) + d * cos(a), 3));
}
static double f_shear(double a, void *p)
{
    const tooth_par *t = p;
    double d = t->a2 - a;
    return 1.2 * (1.0 + t->nu) * d * cos(a) * cos(t->a1) * cos(t->a1) / (sin(a) + d * cos(a));
}
static double f_axial(double a, void *p)
{
    const tooth_par *t = p;
    double d = t->a2 - a;
    return d * cos(a) * sin(t->a1) * sin(t->a1) / (2.0 * (sin(a) + d * cos(a)));
}
static double cquad(double (*f)(double, void *), tooth_par *t)
{
    gsl_integration_cquad_workspace *w = gsl_integration_cquad_workspace_alloc(200);
    gsl_function F = {f, t};
    double r, e;
    size_t n;
    gsl_integration_cquad(&F, -t->a1, t->a2, 0.0, 1e-13, w, &r, &e, &n);
    gsl_integration_cquad_workspace_free(w);
    return r;
}

/* Hertz: Table 1 by hand.
 * (1 - 0.277^2)/163e9 = 0.923271/163e9 = 5.664239e-12,
 * (1 - 0.33^2)/211e9  = 0.8911/211e9    = 4.223223e-12, sum 9.887462e-12;
 * k_h = 0.1413717 / 1.9774924e-11 = 7.14904e9 N/m. */
static void test_hertz(void)
{
    CHECK_REL(sd_stiffness_hertz(163e9, 0.277, 211e9, 0.33, 0.045), 7.14904e9, 2e-6, "Hertz, Table 1");
    double E = 206e9, nu = 0.3, L = 0.02;
    CHECK_REL(sd_stiffness_hertz(E, nu, E, nu, L), PI * E * L / (4.0 * (1.0 - nu * nu)), 1e-15,
              "one material: pi E L / (4 (1 - nu^2))");
    sd_geometry g = geom(table1());
    sd_pair_stiffness p;
    CHECK(sd_stiffness_pair(&g, NULL, 1.0, &p) == 0, "pair at eta = 1");
    CHECK_REL(p.k_hertz, 7.14904e9, 2e-6, "pair uses L = min face width and both materials");
}

static void test_components(void)
{
    sd_geometry g = geom(table1());
    const double etas[3] = {g.eta_A[0], 1.2, g.eta_D[0]};
    /* the involute integrals alone: the tooth clamped at its base circle */
    sd_pe_options base;
    memset(&base, 0, sizeof base);
    base.tooth = SD_TOOTH_BASE_CIRCLE;
    for (int k = 0; k < 3; ++k) {
        sd_pair_stiffness p;
        CHECK(sd_stiffness_pair(&g, &base, etas[k], &p) == 0, "pair stiffness");
        double compliance = 1.0 / p.k_hertz;
        for (int i = 0; i < 2; ++i) {
            const sd_gear_design *d = &g.design.gear[i];
            /* alpha_1 from the pressure angle at the contact radius */
            double arm = sd_geometry_arm(&g, SD_FLANK_DRIVE, i, etas[k]);
            double rk = hypot(g.r_base[i], arm), ak = acos(g.r_base[i] / rk);
            double a2 = PI / (2.0 * d->teeth) + tan(d->pressure_angle) - d->pressure_angle;
            tooth_par t = {tan(ak) - a2, a2, d->poisson};
            CHECK_CLOSE(p.alpha1[i], t.a1, 1e-14, "alpha_1 = tan(alpha_k) - alpha_2");
            double EL = d->youngs_modulus * g.face_width;
            CHECK_REL(p.k_bending[i], EL / cquad(f_bend, &t), 1e-10, "bending vs cquad");
            CHECK_REL(p.k_shear[i], EL / cquad(f_shear, &t), 1e-10, "shear vs cquad");
            CHECK_REL(p.k_axial[i], EL / cquad(f_axial, &t), 1e-10, "axial vs cquad");
            CHECK(isinf(p.k_root_bending[i]) && isinf(p.k_root_shear[i]) && isinf(p.k_root_axial[i]),
                  "base-circle variant: no root segment");
            CHECK_REL(1 / p.k_tooth[i], 1 / p.k_bending[i] + 1 / p.k_shear[i] + 1 / p.k_axial[i], 1e-14,
                      "tooth = bending + shear + axial in series");
            compliance += 1 / p.k_bending[i] + 1 / p.k_shear[i] + 1 / p.k_axial[i] + 1 / p.k_fillet[i];
            /* whole tooth (default): the same involute plus the root segment */
            sd_pair_stiffness w;
            sd_stiffness_pair(&g, NULL, etas[k], &w);
            CHECK_REL(1 / w.k_bending[i], 1 / p.k_bending[i] + 1 / w.k_root_bending[i], 1e-13,
                      "whole-tooth bending = involute + root segment");
            CHECK_REL(1 / w.k_shear[i], 1 / p.k_shear[i] + 1 / w.k_root_shear[i], 1e-13, "shear likewise");
            CHECK_REL(1 / w.k_axial[i], 1 / p.k_axial[i] + 1 / w.k_root_axial[i], 1e-13, "axial likewise");
            CHECK(w.k_fillet[i] == p.k_fillet[i] && w.k_hertz == p.k_hertz, "fillet and Hertz unchanged");
        }
        CHECK_REL(p.k_total, 1.0 / compliance, 1e-14, "series sum");
    }
    /* alpha_1 is the angle between the flank normal and the normal of the
     * tooth centre line: check it on the involute itself. The pinion flank
     * at radius r lies at angle phi(r) = alpha_2 - inv(alpha_r) from the
     * centre line; its normal direction follows from a finite difference. */
    {
        const sd_gear_design *d = &g.design.gear[0];
        double a2 = PI / (2.0 * d->teeth) + tan(d->pressure_angle) - d->pressure_angle;
        sd_pair_stiffness p;
        sd_stiffness_pair(&g, NULL, 1.5, &p);
        double rk = sd_geometry_radius(&g, SD_FLANK_DRIVE, SD_PINION, 1.5), h = 1e-7;
        double pt[2][2];
        for (int j = 0; j < 2; ++j) {
            double r = rk + (j ? h : -h), ar = acos(g.r_base[0] / r), phi = a2 - (tan(ar) - ar);
            pt[j][0] = r * sin(phi); /* across the tooth */
            pt[j][1] = r * cos(phi); /* along the centre line */
        }
        double tx = pt[1][0] - pt[0][0], ty = pt[1][1] - pt[0][1];
        /* normal (ty, -tx); its angle to the across-tooth direction */
        double ang = atan2(fabs(tx), fabs(ty));
        CHECK_CLOSE(ang, p.alpha1[0], 1e-6, "alpha_1 is the flank normal's angle");
        /* and the force line, descending towards the root, crosses the centre
         * line at r_b / cos(alpha_1) */
        double x = 0.5 * (pt[0][0] + pt[1][0]), y = 0.5 * (pt[0][1] + pt[1][1]);
        CHECK_REL(y - x * tan(p.alpha1[0]), g.r_base[0] / cos(p.alpha1[0]), 1e-9, "force line intersection");
    }
    sd_pair_stiffness p;
    CHECK(sd_stiffness_pair(&g, NULL, 0.0, &p) != 0, "eta at N1 rejected");
    CHECK(sd_stiffness_pair(&g, NULL, g.loa_length / g.base_pitch, &p) != 0, "eta at N2 rejected");
    sd_pe_options bad = {.bore_radius = {g.r_root[0] * 1.1, 0.0}};
    CHECK(sd_stiffness_pair(&g, &bad, 1.0, &p) != 0, "bore above root rejected");
}

static void test_limits(void)
{
    sd_geometry g = geom(table1());
    double prev_p = INFINITY, prev_g = 0.0;
    int mono = 1;
    for (double eta = g.eta_A[0]; eta <= g.eta_D[0]; eta += 0.05) {
        sd_pair_stiffness p;
        sd_stiffness_pair(&g, NULL, eta, &p);
        /* contact climbs the pinion tooth and descends the gear tooth */
        if (!(p.k_bending[0] < prev_p && p.k_bending[1] > prev_g)) mono = 0;
        prev_p = p.k_bending[0];
        prev_g = p.k_bending[1];
    }
    CHECK(mono, "bending stiffness falls as contact moves to each tip");
    sd_pair_stiffness p;
    sd_pe_options nf = {.no_fillet_foundation = 1};
    sd_stiffness_pair(&g, &nf, 1.2, &p);
    CHECK(isinf(p.k_fillet[0]) && isinf(p.k_fillet[1]), "fillet term off");
    sd_pair_stiffness q;
    sd_stiffness_pair(&g, NULL, 1.2, &q);
    CHECK(p.k_total > q.k_total, "fillet foundation adds compliance");
    /* Sainsot's body is clamped at the bore: a thinner rim (bigger bore,
     * smaller h) is stiffer. */
    sd_pe_options big = {.bore_radius = {g.r_root[0] / 1.5, g.r_root[1] / 1.5}};
    sd_stiffness_pair(&g, &big, 1.2, &p);
    CHECK(p.k_fillet[0] > q.k_fillet[0], "bigger bore, stiffer foundation");

    /* Identical gears: the pair at eta and the pair at N1N2/p_b - eta are
     * mirror images, so k(s) = k(eps - s) about the single-zone centre. */
    sd_pair_design d = table1();
    d.gear[0] = d.gear[1];
    sd_geometry gi = geom(d);
    double worst = 0.0;
    for (int i = 0; i < 200; ++i) {
        double s = (i + 0.31) / 200.0, m = gi.contact_ratio - s;
        m -= floor(m);
        double a = sd_stiffness_mesh_direct(&gi, NULL, s), b = sd_stiffness_mesh_direct(&gi, NULL, m);
        worst = fmax(worst, fabs(a / b - 1.0));
    }
    CHECK_CLOSE(worst, 0.0, 1e-12, "identical gears: mesh curve symmetric about eps/2");
}

static void test_pe_table(void)
{
    sd_geometry g = geom(table1());
    sd_stiffness_spec spec;
    memset(&spec, 0, sizeof spec);
    char err[256];
    sd_stiffness *k = sd_stiffness_alloc(&spec, &g, err, sizeof err);
    CHECK(k != NULL, err);
    if (!k) return;
    double km = sd_stiffness_mean(k), worst = 0.0, worst_d = 0.0;
    const double e1 = g.contact_ratio - 1.0;
    for (int i = 0; i < 3000; ++i) {
        double s = (i + 0.5) / 3000.0;
        if (i % 100 == 0) s = e1 + (i / 100 - 15) * 1e-9; /* crowd the break */
        double direct = sd_stiffness_mesh_direct(&g, NULL, s);
        worst = fmax(worst, fabs(sd_stiffness_eval(k, s) * km / direct - 1.0));
        if (fabs(s - e1) > 1e-4 && s > 1e-4 && s < 1 - 1e-4) {
            double d, h = 1e-5;
            sd_stiffness_eval_deriv(k, s, &d);
            double fd = (sd_stiffness_mesh_direct(&g, NULL, s + h) - sd_stiffness_mesh_direct(&g, NULL, s - h)) /
                        (2 * h) / km;
            worst_d = fmax(worst_d, fabs(d - fd));
        }
    }
    CHECK_CLOSE(worst, 0.0, 1e-8, "tabulation vs direct PE (relative)");
    CHECK_CLOSE(worst_d, 0.0, 1e-5, "derivative vs central difference");
    CHECK_REL(sd_stiffness_eval(k, 0.3), sd_stiffness_eval(k, 5.3), 1e-15, "periodic");
    CHECK_REL(sd_stiffness_eval(k, -0.7), sd_stiffness_eval(k, 0.3), 1e-12, "periodic, negative s");
    /* right limit at the double-to-single switch */
    CHECK_REL(sd_stiffness_eval(k, e1) * km, sd_stiffness_mesh_direct(&g, NULL, e1), 1e-8, "value at break");
    CHECK(sd_stiffness_eval(k, e1 - 1e-12) > 1.3 * sd_stiffness_eval(k, e1), "jump down at eps - 1");
    /* mean of the dimensionless curve: 400-point midpoint per zone */
    double mean = 0.0;
    const int n = 4000;
    for (int i = 0; i < n; ++i) mean += sd_stiffness_eval(k, e1 * (i + 0.5) / n) * e1 / n;
    for (int i = 0; i < n; ++i) mean += sd_stiffness_eval(k, e1 + (1 - e1) * (i + 0.5) / n) * (1 - e1) / n;
    CHECK_CLOSE(mean, 1.0, 1e-7, "dimensionless PE mean is 1");
    double b[4];
    CHECK(sd_stiffness_breaks(k, b, 4) == 2, "two breaks");
    CHECK(b[0] == 0.0 && fabs(b[1] - e1) < 1e-15, "breaks at 0 and eps - 1");
    double mn, mx, mnp, mxp;
    sd_stiffness_range(k, &mn, &mx, &mnp, &mxp);
    CHECK(km > 1e8 && km < 1e9, "k_mean of Table 1 is of order 1e8..1e9 N/m");
    CHECK(mn < 1.0 && mx > 1.0 && mnp < km && mxp > km, "range brackets the mean");
    CHECK_REL(mnp, mn * km, 1e-15, "physical min");
    printf("Table 1 PE: k_mean = %.6e N/m, k_min = %.6e, k_max = %.6e (k/k_mean %.4f..%.4f)\n", km, mnp, mxp, mn,
           mx);

    /* per-eval cost, printed only */
    double acc = 0.0;
    clock_t t0 = clock();
    for (long i = 0; i < 10000000L; ++i) acc += sd_stiffness_eval(k, (double)i * 1.37e-7);
    double dt = (double)(clock() - t0) / CLOCKS_PER_SEC;
    printf("PE eval: %.1f ns per call (checksum %.6g)\n", dt * 1e9 / 1e7, acc);
    t0 = clock();
    for (long i = 0; i < 10000000L; ++i) {
        double d;
        acc += sd_stiffness_eval_deriv(k, (double)i * 1.37e-7, &d) + d;
    }
    dt = (double)(clock() - t0) / CLOCKS_PER_SEC;
    printf("PE eval_deriv: %.1f ns per call (checksum %.6g)\n", dt * 1e9 / 1e7, acc);
    sd_stiffness_free(k);

    spec.tol = 1e-14;
    k = sd_stiffness_alloc(&spec, &g, err, sizeof err);
    CHECK(k && fabs(sd_stiffness_mean(k) / km - 1.0) < 1e-11, "mean stable under a tighter tolerance");
    sd_stiffness_free(k);
    CHECK(sd_stiffness_alloc(&spec, NULL, err, sizeof err) == NULL, "PE needs the geometry");
}

/* ISO 6336-1 method B, Table 1 by hand:
 * q' = 0.04723 + 0.15551/21 + 0.25791/26 = 0.04723 + 0.0074052 + 0.0099196 = 0.0645548,
 * c_th = 15.4908, C_B = (1 + 0.5 (1.2 - 1.25)) = 0.975, c' = 15.4908 * 0.8 * 0.975 = 12.0828,
 * c_ga = 12.0828 (0.75 * 1.595011 + 0.25) = 17.4748 N/(mm um), times b = 45 mm: 7.8637e8 N/m.
 * E* pair = 1/9.887462e-12 = 1.011382e11, steel 206e9/(2 * 0.91) = 1.131868e11, ratio 0.893550,
 * so k_ISO = 7.0266e8 N/m. */
static void test_iso(void)
{
    sd_geometry g = geom(table1());
    sd_iso6336_stiffness iso;
    CHECK(sd_stiffness_iso6336(&g, &iso) == 0, "ISO estimate");
    CHECK_REL(iso.q_prime, 0.0645548, 1e-6, "q'");
    CHECK_REL(iso.C_B, 0.975, 1e-14, "C_B for the 1.25 m dedendum rack");
    CHECK_REL(iso.c_gamma_alpha, 17.4748, 1e-5, "c_gamma_alpha");
    CHECK_REL(iso.k_mean_steel, 7.8637e8, 1e-4, "ISO k_mean (steel)");
    CHECK_REL(iso.estar_ratio, 0.893550, 1e-5, "E* ratio");
    CHECK_REL(iso.k_mean, 7.0266e8, 1e-4, "ISO k_mean scaled to the actual materials");
    sd_stiffness_spec spec;
    memset(&spec, 0, sizeof spec);
    sd_stiffness *k = sd_stiffness_alloc(&spec, &g, NULL, 0);
    double km = sd_stiffness_mean(k);
    /* ±30%: the two are different idealisations. ISO 6336 is an empirical
     * fit for steel pairs (E = 206 GPa, so scaled here by the E* ratio) that
     * includes C_M = 0.8 for measured-vs-theoretical stiffness; the PE
     * model is an elastic beam on a Sainsot foundation whose stiffness moves
     * by tens of percent with the assumed bore (h = r_f / r_int). */
    printf("ISO 6336 estimate: %.4e N/m (steel %.4e), PE/ISO = %.3f\n", iso.k_mean, iso.k_mean_steel, km / iso.k_mean);
    CHECK_REL(km, iso.k_mean, 0.30, "PE k_mean within 30% of ISO 6336-1 method B");
    sd_stiffness_free(k);
}

/* The physical scale of the rectangular and Fourier models (the PE mean
 * over the cycle) against the mesh stiffness integrated zone by zone, 64
 * Gauss-Legendre nodes on each of its two smooth zones: another partition
 * and rule than the library's one pair over its engagement (20 nodes).
 * Observed <= 6e-16 relative; the tolerance 2e-15 is a few times the
 * rounding of the sums. Table 1, the base-circle beam, profile shift 0.4, 40 / 90
 * teeth. */
static void test_pe_mean_rule(void)
{
    for (int v = 0; v < 4; ++v) {
        sd_pair_design d = table1();
        sd_stiffness_spec spec;
        memset(&spec, 0, sizeof spec);
        spec.model = SD_STIFFNESS_RECTANGULAR;
        spec.ratio = 1.5;
        if (v == 1) spec.pe.tooth = SD_TOOTH_BASE_CIRCLE;
        if (v == 2) d.gear[0].profile_shift = 0.4;
        if (v == 3) {
            d.gear[0].teeth = 40;
            d.gear[1].teeth = 90;
        }
        sd_geometry g = geom(d);
        char err[256];
        sd_stiffness *k = sd_stiffness_alloc(&spec, &g, err, sizeof err);
        CHECK(k != NULL, err);
        if (!k) continue;
        gsl_integration_glfixed_table *t = gsl_integration_glfixed_table_alloc(64);
        double zones[3] = {0.0, g.contact_ratio - 1.0, 1.0}, ref = 0.0;
        for (int z = 0; z < 2; ++z)
            for (size_t i = 0; i < t->n; ++i) {
                double s, w;
                gsl_integration_glfixed_point(zones[z], zones[z + 1], i, &s, &w, t);
                ref += w * sd_stiffness_mesh_direct(&g, &spec.pe, s);
            }
        gsl_integration_glfixed_table_free(t);
        printf("PE mean, variant %d: %.17g N/m, zones x 64 nodes %.17g (rel %.2g)\n", v, sd_stiffness_mean(k), ref,
               (sd_stiffness_mean(k) - ref) / ref);
        CHECK_REL(sd_stiffness_mean(k), ref, 2e-15, "rectangular's PE mean = the mesh stiffness's mean over the cycle");
        sd_stiffness_free(k);
    }
    /* A pair without PE stiffness (bore above the root circle): the mean's
     * error names the cause. */
    sd_geometry g = geom(table1());
    sd_stiffness_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.model = SD_STIFFNESS_RECTANGULAR;
    spec.ratio = 1.5;
    spec.pe.bore_radius[0] = g.r_root[0] * 1.1;
    char err[256] = "";
    sd_stiffness *k = sd_stiffness_alloc(&spec, &g, err, sizeof err);
    CHECK(!k && strstr(err, "bore radius"), "rectangular with an undefined PE mean: the bore-radius error");
    sd_stiffness_free(k);
}

static void test_rectangular_fourier(void)
{
    sd_geometry g = geom(table1());
    sd_stiffness_spec spec;
    memset(&spec, 0, sizeof spec);
    char err[256];
    spec.model = SD_STIFFNESS_RECTANGULAR;
    spec.ratio = 1.5;
    sd_stiffness *k = sd_stiffness_alloc(&spec, &g, err, sizeof err);
    CHECK(k != NULL, err);
    /* eps = 1.595011: k_s = 1/(0.595011 * 1.5 + 0.404989) = 1/1.297506 = 0.770709 */
    CHECK_REL(sd_stiffness_eval(k, 0.8), 0.770709, 1e-6, "k_single");
    CHECK_REL(sd_stiffness_eval(k, 0.1), 1.5 * 0.770709, 1e-6, "k_double");
    double e1 = g.contact_ratio - 1.0, d;
    CHECK_REL(sd_stiffness_eval(k, e1), 0.770709, 1e-6, "right limit at eps - 1");
    CHECK_REL(e1 * sd_stiffness_eval(k, 0.2) + (1 - e1) * sd_stiffness_eval(k, 0.7), 1.0, 1e-15, "mean 1");
    sd_stiffness_eval_deriv(k, 0.3, &d);
    CHECK(d == 0.0, "flat");
    sd_stiffness_spec pe;
    memset(&pe, 0, sizeof pe);
    sd_stiffness *kp = sd_stiffness_alloc(&pe, &g, NULL, 0);
    /* Two quadratures of the same PE stiffness: the table's Chebyshev fit
     * (tol 1e-12) and rectangular's Gauss-Legendre mean (observed 1e-16). */
    CHECK_REL(sd_stiffness_mean(k), sd_stiffness_mean(kp), 1e-12, "physical scale is the PE mean");
    /* A given mean (stiffness.mean) sets the physical scale alone: the
     * dimensionless curve is the same, bit for bit. */
    sd_stiffness_spec given = spec;
    given.mean = 5e8;
    sd_stiffness *kg = sd_stiffness_alloc(&given, &g, err, sizeof err);
    CHECK(kg && sd_stiffness_mean(kg) == 5e8, "stiffness.mean: k_mean as given");
    int same_curve = kg != NULL;
    for (int i = 0; kg && i <= 100; ++i) same_curve &= sd_stiffness_eval(kg, i / 100.0) == sd_stiffness_eval(k, i / 100.0);
    CHECK(same_curve, "stiffness.mean: the dimensionless rectangular curve unchanged");
    sd_stiffness_free(kg);
    given.mean = -1.0;
    kg = sd_stiffness_alloc(&given, &g, err, sizeof err);
    CHECK(!kg && strstr(err, "must be positive"), "stiffness.mean < 0: an error");
    sd_stiffness_free(kg);
    double mn, mx, b[2];
    sd_stiffness_range(k, &mn, &mx, NULL, NULL);
    CHECK(mn == sd_stiffness_eval(k, 0.8) && mx == sd_stiffness_eval(k, 0.1), "range");
    CHECK(sd_stiffness_breaks(k, b, 2) == 2 && b[0] == 0.0 && b[1] == e1, "breaks");
    sd_stiffness_free(k);
    spec.ratio = 0.9;
    CHECK(sd_stiffness_alloc(&spec, &g, err, sizeof err) == NULL && strstr(err, "ratio"), "ratio < 1 rejected");

    /* Kahraman-Singh: k_j = 0.2, 0.1, 0.05, zero phases */
    memset(&spec, 0, sizeof spec);
    spec.model = SD_STIFFNESS_FOURIER;
    spec.nharmonics = 3;
    spec.amplitude[0] = 0.2;
    spec.amplitude[1] = 0.1;
    spec.amplitude[2] = 0.05;
    k = sd_stiffness_alloc(&spec, &g, err, sizeof err);
    CHECK(k != NULL, err);
    CHECK_CLOSE(sd_stiffness_eval(k, 0.0), 0.65, 1e-15, "k(0) = 1 - 0.35");
    CHECK_CLOSE(sd_stiffness_eval(k, 0.5), 1.15, 1e-14, "k(1/2) = 1 + 0.2 - 0.1 + 0.05");
    CHECK_CLOSE(sd_stiffness_eval(k, 0.25), 1.1, 1e-14, "k(1/4) = 1 + 0.1");
    double mean = 0.0;
    for (int i = 0; i < 64; ++i) mean += sd_stiffness_eval(k, i / 64.0) / 64.0;
    CHECK_CLOSE(mean, 1.0, 1e-14, "mean 1 (exact for equispaced samples)");
    double s = 0.137, h = 1e-6, fd = (sd_stiffness_eval(k, s + h) - sd_stiffness_eval(k, s - h)) / (2 * h);
    sd_stiffness_eval_deriv(k, s, &d);
    CHECK_CLOSE(d, fd, 1e-7, "Fourier derivative");
    CHECK(sd_stiffness_breaks(k, NULL, 0) == 0, "no breaks");
    sd_stiffness_range(k, &mn, &mx, NULL, NULL);
    CHECK_CLOSE(mn, 0.65, 1e-8, "Fourier min");
    CHECK(mx >= 1.15, "Fourier max");
    CHECK_REL(sd_stiffness_mean(k), sd_stiffness_mean(kp), 1e-12, "Fourier physical scale is the PE mean");
    sd_stiffness_free(k);
    /* phases: one harmonic with phi = pi/2 gives 1 + 0.2 sin(2 pi s) */
    spec.nharmonics = 1;
    spec.phase[0] = PI / 2;
    k = sd_stiffness_alloc(&spec, &g, err, sizeof err);
    CHECK_CLOSE(sd_stiffness_eval(k, 0.25), 1.2, 1e-14, "phase");
    sd_stiffness_free(k);
    spec.nharmonics = 9;
    CHECK(sd_stiffness_alloc(&spec, &g, err, sizeof err) == NULL, "9 harmonics rejected");
    spec.nharmonics = 2;
    spec.amplitude[0] = 0.7;
    spec.amplitude[1] = -0.3;
    CHECK(sd_stiffness_alloc(&spec, &g, err, sizeof err) == NULL && strstr(err, "sum"), "sum |k_j| >= 1 rejected");
    sd_stiffness_free(kp);
}

/* ---- table ----------------------------------------------------------- */
static char *write_tmp(const char *text)
{
    static const char tmpl[] = "/tmp/spurdyn_stiffness_XXXXXX";
    char *path = malloc(sizeof tmpl);
    memcpy(path, tmpl, sizeof tmpl);
    int fd = mkstemp(path);
    if (fd < 0) {
        perror("mkstemp");
        exit(2);
    }
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    return path;
}

static void expect_table_error(const char *text, const char *what, int line)
{
    char *path = write_tmp(text);
    sd_stiffness_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.model = SD_STIFFNESS_TABLE;
    spec.table_path = path;
    char err[300] = "", want[400];
    sd_stiffness *k = sd_stiffness_alloc(&spec, NULL, err, sizeof err);
    CHECK(k == NULL, what);
    if (line > 0)
        snprintf(want, sizeof want, "%s:%d:", path, line);
    else
        snprintf(want, sizeof want, "%s:", path);
    if (!strstr(err, want)) fprintf(stderr, "  message \"%s\" lacks \"%s\"\n", err, want);
    CHECK(strstr(err, want) != NULL, "error names FILE:LINE");
    sd_stiffness_free(k);
    unlink(path);
    free(path);
}

static void test_table(void)
{
    /* k: 2e8 up to s = 0.5 (linear rise from 1e8 at 0 to 3e8 at 0.5), jump
     * to 1e8 at 0.5, flat to 1. Mean by hand: 0.5 * (1e8 + 3e8)/2 + 0.5 * 1e8
     * = 1e8 + 0.5e8 = 1.5e8 N/m. */
    const char *good = "# stiffness of some pair\n"
                       "phase, k_N_per_m\n"
                       "0, 1e8\n"
                       "  0.25 , 2e8\n"
                       "\n"
                       "# the jump\n"
                       "0.5, 3e8\n"
                       "0.5, 1e8\n"
                       "1, 1e8\n";
    char *path = write_tmp(good);
    sd_stiffness_spec spec;
    memset(&spec, 0, sizeof spec);
    spec.model = SD_STIFFNESS_TABLE;
    spec.table_path = path;
    char err[300];
    sd_stiffness *k = sd_stiffness_alloc(&spec, NULL, err, sizeof err);
    CHECK(k != NULL, err);
    if (k) {
        CHECK_REL(sd_stiffness_mean(k), 1.5e8, 1e-15, "table mean");
        CHECK_REL(sd_stiffness_eval(k, 0.125) * 1.5e8, 1.5e8, 1e-14, "interpolated");
        CHECK_REL(sd_stiffness_eval(k, 0.5) * 1.5e8, 1e8, 1e-14, "right limit at the jump");
        CHECK_REL(sd_stiffness_eval(k, 0.5 - 1e-12) * 1.5e8, 3e8, 1e-10, "left of the jump");
        CHECK_REL(sd_stiffness_eval(k, 1.0) * 1.5e8, 1e8, 1e-14, "s = 1 wraps to 0");
        double d;
        sd_stiffness_eval_deriv(k, 0.3, &d);
        CHECK_REL(d * 1.5e8, 4e8, 1e-12, "slope");
        double b[3];
        CHECK(sd_stiffness_breaks(k, b, 3) == 1 && b[0] == 0.5, "one break at the jump");
        double mn, mx, mnp, mxp;
        sd_stiffness_range(k, &mn, &mx, &mnp, &mxp);
        CHECK_REL(mnp, 1e8, 1e-15, "table min");
        CHECK_REL(mxp, 3e8, 1e-15, "table max");
        CHECK(sd_stiffness_get_model(k) == SD_STIFFNESS_TABLE, "model");
    }
    sd_stiffness_free(k);
    unlink(path);
    free(path);

    expect_table_error("0, 1\n0.6, 2\n0.4, 2\n1, 1\n", "unsorted", 3);
    expect_table_error("# c\n0.1, 1\n1, 1\n", "first s not 0", 2);
    expect_table_error("0, 1\n0.5, 2\n0.9, 1\n", "last s not 1", 3);
    expect_table_error("0, 1\n0.5, 2\n1, 1.001\n", "k(0) != k(1)", 3);
    expect_table_error("0, 1\n0.5, abc\n1, 1\n", "bad number", 2);
    expect_table_error("0, 1\n0.5, -2\n1, 1\n", "negative k", 2);
    expect_table_error("0, 1\n0.5, 2\n0.5, 3\n0.5, 4\n1, 1\n", "three rows at one s", 4);
    expect_table_error("0, 1\n0.5, 2\n1.5, 1\n", "s > 1", 3);
    expect_table_error("0, 1\n0.5, 2, 3\n1, 1\n", "three columns", 2);
    expect_table_error("0, 1\nheader, late\n1, 1\n", "header after data", 2);
    expect_table_error("0, 1\n0.5, 2\n1, 1\n1, 1\n", "jump at s = 1", 4);
    expect_table_error("# nothing\n", "empty", 0);
    spec.table_path = "/nonexistent/spurdyn.csv";
    CHECK(sd_stiffness_alloc(&spec, NULL, err, sizeof err) == NULL && strstr(err, "/nonexistent/spurdyn.csv"),
          "missing file named");
    /* k(0) = k(1) within 1e-9 relative is accepted */
    path = write_tmp("0, 1e8\n1, 1.00000000005e8\n");
    spec.table_path = path;
    k = sd_stiffness_alloc(&spec, NULL, err, sizeof err);
    CHECK(k != NULL, "closure within 1e-9 accepted");
    sd_stiffness_free(k);
    unlink(path);
    free(path);
}

/* ---- the root segment against direct quadrature of the beam energies ---
 * Written from the geometry, not from pe.c's parameterisation: the contact
 * point on the involute, the force split into F_b (across the centre line)
 * and F_a (along it, compressive), and sections Y along the centre line
 * between the root chord (Y_f = r_f cos theta_f, half thickness
 * r_f sin theta_f) and the base chord (Y_b = r_b cos alpha_2, r_b sin
 * alpha_2), half thickness linear in between. With M(Y) = F_b (y_c - Y) -
 * F_a x_c: U_b = ∫ M² / (2 E I), I = (2h)³ L / 12; U_s = ∫ 1.2 F_b² /
 * (2 G A), A = 2 h L, G = E / (2 (1 + nu)); U_a = ∫ F_a² / (2 E A); and
 * k = F² / (2 U). theta_f from the generating rack (rack tip round of
 * radius rho = c* m / (1 - sin alpha_0) centred at x_c = pi m/4 + ((h_a* +
 * c*) m - rho) tan alpha_0 + rho / cos alpha_0, rolled onto the root
 * circle: theta_f = x_c / r). */
typedef struct {
    double xc, yc, Fb, Fa, Yf, Yb, hf, hb, E, nu, L;
    int which; /* 0 bending, 1 shear, 2 axial */
} seg_par;

static double seg_energy(double Y, void *p)
{
    const seg_par *q = p;
    double h = q->hf + (q->hb - q->hf) * (Y - q->Yf) / (q->Yb - q->Yf), A = 2 * h * q->L;
    if (q->which == 0) {
        double M = q->Fb * (q->yc - Y) - q->Fa * q->xc, I = pow(2 * h, 3) * q->L / 12;
        return M * M / (2 * q->E * I);
    }
    if (q->which == 1) return 1.2 * q->Fb * q->Fb / (2 * q->E / (2 * (1 + q->nu)) * A);
    return q->Fa * q->Fa / (2 * q->E * A);
}

static void test_root_segment(void)
{
    sd_geometry g = geom(table1());
    int checked = 0;
    for (int i = 0; i < 2; ++i) {
        const sd_gear_design *d = &g.design.gear[i];
        double m = d->module, a0 = d->pressure_angle, r = 0.5 * m * d->teeth;
        double rho = 0.25 / (1 - sin(a0)) * m;
        double tf = (PI * m / 4 + (1.25 * m - rho) * tan(a0) + rho / cos(a0)) / r;
        double a2 = PI / (2.0 * d->teeth) + tan(a0) - a0;
        for (double eta = g.eta_A[0]; eta <= g.eta_D[0]; eta += 0.3) {
            sd_pair_stiffness p;
            sd_stiffness_pair(&g, NULL, eta, &p);
            double arm = sd_geometry_arm(&g, SD_FLANK_DRIVE, i, eta), rk = hypot(g.r_base[i], arm);
            double ak = acos(g.r_base[i] / rk), a1 = tan(ak) - a2, phi = a2 - (tan(ak) - ak);
            seg_par q = {rk * sin(phi), rk * cos(phi), cos(a1), sin(a1), g.r_root[i] * cos(tf),
                         g.r_base[i] * cos(a2), g.r_root[i] * sin(tf), g.r_base[i] * sin(a2),
                         d->youngs_modulus, d->poisson, g.face_width, 0};
            double k3[3];
            for (q.which = 0; q.which < 3; ++q.which) {
                gsl_integration_cquad_workspace *w = gsl_integration_cquad_workspace_alloc(200);
                gsl_function F = {seg_energy, &q};
                double U, e;
                size_t n;
                gsl_integration_cquad(&F, q.Yf, q.Yb, 0.0, 1e-13, w, &U, &e, &n);
                gsl_integration_cquad_workspace_free(w);
                k3[q.which] = 1.0 / (2.0 * U);
            }
            CHECK_REL(p.k_root_bending[i], k3[0], 1e-10, "root segment bending vs quadrature of M^2/(2EI)");
            CHECK_REL(p.k_root_shear[i], k3[1], 1e-10, "root segment shear vs quadrature");
            CHECK_REL(p.k_root_axial[i], k3[2], 1e-10, "root segment axial vs quadrature");
            ++checked;
        }
    }
    CHECK(checked >= 8, "segment checked along the path of contact");
    /* Closed form of the bending energy for one case, as a second,
     * quadrature-free reference: with h = h_b + s y (y below the base chord,
     * s = (h_f - h_b)/l) and m = m0 + c1 y, 1/k_b = 3/(2 E L) ∫ m²/h³ dy =
     * 3/(2 E L s) [-A²/(2h²) - 2AB/h + B² ln h] from h_b to h_f, B = c1/s,
     * A = m0 - B h_b, m0 = r_b (1 - cos a1 cos a2). */
    {
        const sd_gear_design *d = &g.design.gear[0];
        double m = d->module, a0 = d->pressure_angle, r = 0.5 * m * d->teeth, rho = 0.25 / (1 - sin(a0)) * m;
        double tf = (PI * m / 4 + (1.25 * m - rho) * tan(a0) + rho / cos(a0)) / r;
        double a2 = PI / (2.0 * d->teeth) + tan(a0) - a0, rb = g.r_base[0], rf = g.r_root[0];
        sd_pair_stiffness p;
        sd_stiffness_pair(&g, NULL, 1.2, &p);
        double a1 = p.alpha1[0], c1 = cos(a1), hb = rb * sin(a2), hf = rf * sin(tf);
        double l = rb * cos(a2) - rf * cos(tf), sl = (hf - hb) / l, B = c1 / sl, A = rb * (1 - c1 * cos(a2)) - B * hb;
#define PRIM(h) (-A * A / (2 * (h) * (h)) - 2 * A * B / (h) + B * B * log(h))
        double inv = 3.0 / (2.0 * d->youngs_modulus * g.face_width * sl) * (PRIM(hf) - PRIM(hb));
#undef PRIM
        CHECK_REL(p.k_root_bending[0], 1.0 / inv, 1e-9, "root segment bending: closed form (log) of the taper");
        printf("Table 1 pinion at eta 1.2: root segment l = %.4f mm, h_b = %.4f mm, h_f = %.4f mm, k_root_bending = "
               "%.5e N/m (involute + segment %.5e)\n",
               l * 1e3, hb * 1e3, hf * 1e3, p.k_root_bending[0], p.k_bending[0]);
    }
    /* Root circle above the base circle (z = 50 at x = 0: r_f 71.25 mm >
     * r_b 70.48 mm for m = 3 mm): no segment, the involute integral runs
     * from the contact to the root circle, where a2 - alpha_f =
     * sqrt(r_f²/r_b² - 1). */
    sd_pair_design dd = table1();
    for (int i = 0; i < 2; ++i) {
        dd.gear[i].teeth = 50;
        dd.gear[i].module = 3e-3;
        dd.gear[i].face_width = 20e-3;
    }
    sd_geometry g50 = geom(dd);
    CHECK(g50.r_root[0] > g50.r_base[0], "z = 50: root circle above the base circle");
    sd_pair_stiffness p;
    sd_stiffness_pair(&g50, NULL, 0.5 * (g50.eta_A[0] + g50.eta_D[0]), &p);
    const sd_gear_design *d = &g50.design.gear[0];
    double a2 = PI / 100.0 + tan(d->pressure_angle) - d->pressure_angle;
    tooth_par t = {p.alpha1[0], a2, d->poisson};
    double af = a2 - sqrt(pow(g50.r_root[0] / g50.r_base[0], 2) - 1.0);
    gsl_integration_cquad_workspace *w = gsl_integration_cquad_workspace_alloc(200);
    gsl_function F = {f_bend, &t};
    double Ib, e;
    size_t n;
    gsl_integration_cquad(&F, -t.a1, af, 0.0, 1e-13, w, &Ib, &e, &n);
    gsl_integration_cquad_workspace_free(w);
    CHECK_REL(p.k_bending[0], d->youngs_modulus * g50.face_width / Ib, 1e-10,
              "root above base: involute integral clamped at the root circle");
    CHECK(isinf(p.k_root_bending[0]), "and no segment");
}

/* ---- ISO 6336-1 method B by hand, five (seven) standard steel pairs ----
 * Written here from the standard, not through sd_stiffness_iso6336:
 * q' = 0.04723 + 0.15551/z1 + 0.25791/z2 (x = 0), c' = (1/q') C_M C_R C_B
 * with C_M = 0.8, C_R = 1, C_B = 1 + 0.5 (1.2 - 1.25) = 0.975 (h_fP = 1.25
 * m, alpha 20 deg), c_gamma = c' (0.75 eps + 0.25) [N/(mm um)], k = c_gamma
 * b [N/um]; eps from the radii: [sqrt(ra1² - rb1²) + sqrt(ra2² - rb2²) - a
 * sin 20°] / (pi m cos 20°). Steel E = 206 GPa, nu = 0.3: no scaling. */
static void test_iso_pairs(void)
{
    static const int pairs[7][2] = {{18, 36}, {20, 40}, {21, 26}, {25, 25}, {30, 60}, {20, 100}, {40, 80}};
    const double m = 3e-3, b = 20e-3, a0 = 20.0 * PI / 180.0;
    for (int j = 0; j < 7; ++j) {
        sd_pair_design d = table1();
        for (int i = 0; i < 2; ++i) {
            d.gear[i].teeth = pairs[j][i];
            d.gear[i].module = m;
            d.gear[i].face_width = b;
            d.gear[i].youngs_modulus = 206e9;
            d.gear[i].poisson = 0.3;
        }
        sd_geometry g = geom(d);
        double z1 = pairs[j][0], z2 = pairs[j][1];
        double q = 0.04723 + 0.15551 / z1 + 0.25791 / z2, cp = 1.0 / q * 0.8 * 1.0 * 0.975;
        double rb1 = 0.5 * m * z1 * cos(a0), rb2 = 0.5 * m * z2 * cos(a0), ra1 = 0.5 * m * z1 + m,
               ra2 = 0.5 * m * z2 + m;
        double eps = (sqrt(ra1 * ra1 - rb1 * rb1) + sqrt(ra2 * ra2 - rb2 * rb2) - 0.5 * m * (z1 + z2) * sin(a0)) /
                     (PI * m * cos(a0));
        double k_iso = cp * (0.75 * eps + 0.25) * (b * 1e3) * 1e6;
        sd_stiffness_spec spec;
        memset(&spec, 0, sizeof spec);
        sd_stiffness *k = sd_stiffness_alloc(&spec, &g, NULL, 0);
        double km = sd_stiffness_mean(k);
        sd_stiffness_free(k);
        printf("ISO pair %2d/%3d: eps %.4f, k_ISO %.4e N/m, PE %.4e N/m, PE/ISO %.3f\n", pairs[j][0], pairs[j][1], eps,
               k_iso, km, km / k_iso);
        CHECK_REL(km, k_iso, 0.15, "PE k_mean within 15% of ISO 6336-1 method B");
    }
}

/* ---- Sainsot's fillet foundation as a number ----------------------------
 * Table 1 gear (z 26, m 5 mm, alpha 20 deg, E 211 GPa, L 45 mm), eta 1.2,
 * default bore h = r_f / r_int = 3. Sainsot, Velex & Duverger (2004), Table
 * of the coefficients of X = A/theta² + B h² + C h/theta + D/theta + E h + F:
 *   L*: -5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045
 *   M*: 60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086
 *   P*: -50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236
 *   Q*: -6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904
 * By hand: theta_f = 0.1158773 (rack rho* = 0.380, inside Sainsot's range
 * 0.01..0.12), alpha_1 = 0.2926334, L* = 6.898869, M* = 1.391813,
 * P* = 3.883763, Q* = 0.3829431, u_f = r_b / cos(alpha_1) - r_f =
 * 5.041975 mm, S_f = 2 r_f theta_f = 13.615587 mm, bracket = cos² alpha_1
 * [L* (u/S)² + M* (u/S) + P* (1 + Q* tan² alpha_1)] = 5.024148, so
 * k_f = E L / 5.024148 = 1.889873e9 N/m. */
static void test_sainsot(void)
{
    sd_geometry g = geom(table1());
    sd_pair_stiffness p;
    CHECK(sd_stiffness_pair(&g, NULL, 1.2, &p) == 0, "pair at eta 1.2");
    CHECK_REL(p.fillet_theta[1], 0.1158773, 1e-6, "theta_f of the gear");
    CHECK_REL(p.fillet_h[1], 3.0, 1e-15, "h = 3 by default");
    CHECK_REL(p.alpha1[1], 0.2926334, 1e-6, "alpha_1 of the gear");
    CHECK_REL(p.k_fillet[1], 1.889873e9, 1e-6, "Sainsot fillet foundation, Table 1 gear at eta 1.2");
    /* rim radius replaces the bore in h */
    sd_pe_options rim = {.bore_radius = {0.01, 0.01}, .rim_radius = {0.0, g.r_root[1] / 2.0}};
    sd_stiffness_pair(&g, &rim, 1.2, &p);
    CHECK_REL(p.fillet_h[1], 2.0, 1e-15, "rim radius sets h");
    CHECK_REL(p.fillet_h[0], g.r_root[0] / 0.01, 1e-15, "bore where no rim is given");
}

/* ---- faults ------------------------------------------------------------ */
static double tooth_k(const sd_geometry *g, const sd_tooth_fault *f, double eta)
{
    sd_pair_stiffness p;
    if (sd_stiffness_pair_faulty(g, NULL, f, eta, &p)) return NAN;
    return p.k_tooth[f->gear];
}

typedef struct {
    const sd_geometry *g;
    sd_tooth_fault f;
    double eta;
} crack_par;

static double k_of_depth(double q, void *p)
{
    crack_par *c = p;
    sd_tooth_fault f = c->f;
    f.crack_profile = SD_CRACK_UNIFORM;
    f.crack_depth = q;
    return tooth_k(c->g, &f, c->eta);
}

static void test_faults(void)
{
    sd_geometry g = geom(table1());
    sd_tooth_fault none;
    memset(&none, 0, sizeof none);
    for (int gi = 0; gi < 2; ++gi) {
        for (double eta = g.eta_A[0]; eta <= g.eta_D[0]; eta += 0.1) {
            sd_pair_stiffness h, f;
            sd_stiffness_pair(&g, NULL, eta, &h);
            sd_tooth_fault z = none;
            z.gear = gi;
            z.crack_angle = PI / 4;      /* set, but depth 0 */
            z.pit_length = 2e-3;         /* pit of zero width */
            z.pit_depth = 0.5e-3;
            CHECK(sd_stiffness_pair_faulty(&g, NULL, &z, eta, &f) == 0, "zero fault accepted");
            CHECK(f.k_total == h.k_total && f.k_tooth[gi] == h.k_tooth[gi], "crack depth 0, pit size 0: bitwise healthy");
            CHECK(sd_stiffness_pair_faulty(&g, NULL, NULL, eta, &f) == 0 && f.k_total == h.k_total, "NULL fault");
        }
    }
    /* monotone in crack depth, both tooth models, both gears, along the path */
    sd_pe_options base = {.tooth = SD_TOOTH_BASE_CIRCLE};
    for (int gi = 0; gi < 2; ++gi) {
        for (int model = 0; model < 2; ++model) {
            const sd_pe_options *o = model ? &base : NULL;
            sd_tooth_fault f = none;
            f.gear = gi;
            f.crack_angle = 45.0 * PI / 180.0;
            char why[200];
            f.crack_depth = 1.0;
            CHECK(sd_tooth_fault_check(&g, o, &f, why, sizeof why) != NULL &&
                      strcmp(sd_tooth_fault_check(&g, o, &f, why, sizeof why), "crack_depth") == 0,
                  "too deep a crack names crack_depth");
            /* largest admissible depth, by bisection on the check */
            double lo = 0.0, hi = 0.02;
            for (int it = 0; it < 60; ++it) {
                f.crack_depth = 0.5 * (lo + hi);
                if (sd_tooth_fault_check(&g, o, &f, why, sizeof why)) hi = f.crack_depth; else lo = f.crack_depth;
            }
            double qmax = lo;
            int mono = 1;
            for (double eta = g.eta_A[0] + 0.05; eta < g.eta_D[0]; eta += 0.25) {
                double prev = INFINITY;
                for (int k = 0; k <= 20; ++k) {
                    f.crack_depth = 0.95 * qmax * k / 20.0;
                    sd_pair_stiffness p;
                    if (sd_stiffness_pair_faulty(&g, o, &f, eta, &p)) { mono = 0; break; }
                    if (k > 0 && !(p.k_total < prev)) mono = 0;
                    prev = p.k_total;
                }
            }
            CHECK(mono, "pair stiffness falls strictly with crack depth");
        }
    }
    /* a crack varying linearly across the face: slices in parallel, so
     * k_tooth = [w_c (1/q0) ∫_0^q0 k_uniform(q) dq + (L - w_c) k_healthy] / L
     * (independent adaptive quadrature over the depth) */
    {
        crack_par c = {&g, none, 1.3};
        c.f.gear = SD_PINION;
        c.f.crack_angle = PI / 3;
        double q0 = 3e-3, wc = 0.6 * g.face_width;
        gsl_integration_cquad_workspace *w = gsl_integration_cquad_workspace_alloc(200);
        gsl_function F = {k_of_depth, &c};
        double I, e;
        size_t n;
        gsl_integration_cquad(&F, 0.0, q0, 0.0, 1e-10, w, &I, &e, &n);
        gsl_integration_cquad_workspace_free(w);
        double kh = k_of_depth(0.0, &c);
        double expect = (wc * I / q0 + (g.face_width - wc) * kh) / g.face_width;
        sd_tooth_fault f = c.f;
        f.crack_depth = q0;
        f.crack_profile = SD_CRACK_LINEAR;
        f.crack_width = wc;
        CHECK_REL(tooth_k(&g, &f, 1.3), expect, 1e-5, "linear crack = average of uniform slices");
        CHECK(tooth_k(&g, &f, 1.3) < kh && tooth_k(&g, &f, 1.3) > k_of_depth(q0, &c), "between healthy and uniform");
    }
    /* pit at the pinion's pitch circle: inside it the contact width and so
     * the Hertz stiffness lose pit_width exactly; a contact nearer the tip
     * bends the thinned sections under the pit, so the tooth is softer
     * than healthy there; a contact nearer the root than the pit is not
     * affected by it at all (the pit is not between load and clamp). */
    {
        sd_tooth_fault f = none;
        f.gear = SD_PINION;
        f.pit_length = 2e-3;
        f.pit_width = 15e-3;
        f.pit_depth = 0.5e-3;
        sd_pair_stiffness p, h;
        double etaP = g.eta_P[0];
        CHECK(sd_stiffness_pair_faulty(&g, NULL, &f, etaP, &p) == 0, "pit at the pitch point");
        sd_stiffness_pair(&g, NULL, etaP, &h);
        CHECK_REL(p.k_hertz, h.k_hertz * (g.face_width - 15e-3) / g.face_width, 1e-14, "Hertz over L - pit width");
        CHECK_REL(p.contact_width, g.face_width - 15e-3, 1e-15, "contact width");
        CHECK(p.k_total < h.k_total, "pitted pair softer in the pit");
        double etaT = g.eta_D[0] - 0.05;
        sd_stiffness_pair_faulty(&g, NULL, &f, etaT, &p);
        sd_stiffness_pair(&g, NULL, etaT, &h);
        CHECK(p.k_hertz == h.k_hertz && p.k_tooth[0] < h.k_tooth[0], "contact above the pit: thinned sections");
        double etaR = g.eta_A[0] + 0.05;
        sd_stiffness_pair_faulty(&g, NULL, &f, etaR, &p);
        sd_stiffness_pair(&g, NULL, etaR, &h);
        CHECK_REL(p.k_total, h.k_total, 1e-13, "contact below the pit: healthy");
        f.pit_depth = 0.0; /* a pit of no depth only removes contact width */
        sd_stiffness_pair_faulty(&g, NULL, &f, etaT, &p);
        sd_stiffness_pair(&g, NULL, etaT, &h);
        CHECK_REL(p.k_total, h.k_total, 1e-13, "zero-depth pit away from the contact: healthy");
        char why[200];
        f.pit_width = g.face_width;
        CHECK(sd_tooth_fault_check(&g, NULL, &f, why, sizeof why) &&
                  !strcmp(sd_tooth_fault_check(&g, NULL, &f, why, sizeof why), "pit_width"),
              "pit as wide as the face rejected");
        f.pit_width = 10e-3;
        f.pit_radius = g.r_tip[0] - 0.2e-3;
        CHECK(sd_tooth_fault_check(&g, NULL, &f, why, sizeof why) &&
                  !strcmp(sd_tooth_fault_check(&g, NULL, &f, why, sizeof why), "pit_radius"),
              "pit beyond the tip rejected");
        f.pit_radius = 0.0;
        f.pit_depth = 10e-3;
        CHECK(sd_tooth_fault_check(&g, NULL, &f, why, sizeof why) &&
                  !strcmp(sd_tooth_fault_check(&g, NULL, &f, why, sizeof why), "pit_depth"),
              "pit deeper than the tooth rejected");
        printf("pit message: %s\n", why);
    }
}

/* ---- the keys: stiffness.tooth, rim radius, fault.* in SI ------------- */
static void test_fault_keys(void)
{
    size_t n;
    const sd_config_key *keys = sd_schema(&n);
    sd_config *c = sd_config_alloc(keys, n);
    char err[400] = "";
    sd_pe_options pe = sd_pe_options_from_config(c);
    CHECK(pe.tooth == SD_TOOTH_WHOLE && !pe.no_fillet_foundation && pe.rim_radius[0] == 0.0, "defaults");
    CHECK(sd_config_set(c, "stiffness.tooth=base-circle", err, sizeof err) == 0, err);
    CHECK(sd_config_set(c, "gear.rim_radius=40", err, sizeof err) == 0, err);
    pe = sd_pe_options_from_config(c);
    CHECK(pe.tooth == SD_TOOTH_BASE_CIRCLE && pe.rim_radius[1] == 40e-3, "tooth and rim keys in SI");
    sd_geometry g = geom(table1());
    const char *conf = "[fault]\ncrack_depth = 2\ncrack_angle = 30\ncrack_profile = linear\ncrack_width = 20\n"
                       "pit_length = 1.5\npit_width = 4\npit_depth = 0.2\npit_radius = 52\n";
    CHECK(sd_config_load_text(c, "f.ini", conf, err, sizeof err) == 0, err);
    sd_tooth_fault f;
    CHECK(sd_fault_from_config(c, &g, &pe, SD_PINION, &f, err, sizeof err) == 0, err);
    CHECK(f.gear == SD_PINION && f.crack_profile == SD_CRACK_LINEAR, "fault gear and profile");
    const double got[7] = {f.crack_depth, f.crack_angle, f.crack_width, f.pit_length, f.pit_width, f.pit_depth,
                           f.pit_radius};
    const double want[7] = {2e-3, PI / 6, 20e-3, 1.5e-3, 4e-3, 0.2e-3, 52e-3};
    for (int k = 0; k < 7; ++k) CHECK_REL(got[k], want[k], 1e-15, "fault key in SI (m, rad)");
    CHECK(sd_config_load_text(c, "g.ini", "[fault]\ncrack_depth = 20\n", err, sizeof err) == 0, err);
    CHECK(sd_fault_from_config(c, &g, &pe, SD_PINION, &f, err, sizeof err) != 0 &&
              strstr(err, "g.ini:2: fault.crack_depth:") && strstr(err, "allowed"),
          "too deep a crack: FILE:LINE: fault.crack_depth: ... (allowed: ...)");
    printf("message: %s\n", err);
    sd_config_free(c);
}

/* ---- the cracked section, written out independently ---------------------
 * Tian's section model: above the crack the loaded-side half thickness is
 * min(h, h_q), h_q = h_f - q sin(nu) for a crack from the root chord, so
 * the total section is T = h + min(h, h_q) instead of 2h; bending uses
 * I = T³ L / 12, shear and axial A = T L. Over the involute (parameter
 * alpha, h = r_b D, D = sin a + (a2 - a) cos a) and the linearly tapered
 * root segment (y below the base chord). Adaptive quadrature copes with the
 * kink where min() switches. */
typedef struct {
    double a1, a2, nu, rb, hq; /* hq in units of r_b for the involute, m for the segment */
    double hb, hf, l, m0;
    int which;
} crack_q;

static double crack_inv(double a, void *p)
{
    const crack_q *c = p;
    double d = c->a2 - a, D = sin(a) + d * cos(a), T = D + fmin(D, c->hq / c->rb), w = d * cos(a);
    if (c->which == 0) {
        double lever = 1.0 + cos(c->a1) * (d * sin(a) - cos(a));
        return 12.0 * lever * lever * w / (T * T * T);
    }
    if (c->which == 1) return 2.4 * (1 + c->nu) * cos(c->a1) * cos(c->a1) * w / T;
    return sin(c->a1) * sin(c->a1) * w / T;
}

static double crack_seg(double y, void *p)
{
    const crack_q *c = p;
    double h = c->hb + (c->hf - c->hb) * y / c->l, T = h + fmin(h, c->hq), m = c->m0 + cos(c->a1) * y;
    if (c->which == 0) return 12.0 * m * m / (T * T * T);
    if (c->which == 1) return 2.4 * (1 + c->nu) * cos(c->a1) * cos(c->a1) / T;
    return sin(c->a1) * sin(c->a1) / T;
}

static double adapt(double (*f)(double, void *), void *p, double lo, double hi)
{
    gsl_integration_workspace *w = gsl_integration_workspace_alloc(1000);
    gsl_function F = {f, p};
    double r, e;
    gsl_integration_qags(&F, lo, hi, 0.0, 1e-12, 1000, w, &r, &e);
    gsl_integration_workspace_free(w);
    return r;
}

static void test_crack_section(void)
{
    sd_geometry g = geom(table1());
    const sd_gear_design *d = &g.design.gear[0];
    double m = d->module, a0 = d->pressure_angle, rho = 0.25 / (1 - sin(a0)) * m;
    double tf = (PI * m / 4 + (1.25 * m - rho) * tan(a0) + rho / cos(a0)) / (0.5 * m * d->teeth);
    double a2 = PI / (2.0 * d->teeth) + tan(a0) - a0, rb = g.r_base[0], rf = g.r_root[0];
    const double depths[3] = {1e-3, 3e-3, 5e-3}, etas[2] = {0.6, 1.7};
    for (int k = 0; k < 3; ++k)
        for (int j = 0; j < 2; ++j) {
            sd_tooth_fault f;
            memset(&f, 0, sizeof f);
            f.crack_depth = depths[k];
            f.crack_angle = PI / 4;
            sd_pair_stiffness p;
            CHECK(sd_stiffness_pair_faulty(&g, NULL, &f, etas[j], &p) == 0, "cracked pinion pair");
            crack_q c = {p.alpha1[0], a2, d->poisson, rb, 0.0, rb * sin(a2), rf * sin(tf),
                         rb * cos(a2) - rf * cos(tf), rb * (1 - cos(p.alpha1[0]) * cos(a2)), 0};
            c.hq = c.hf - f.crack_depth * sin(f.crack_angle);
            double EL = d->youngs_modulus * g.face_width, kk[3];
            for (c.which = 0; c.which < 3; ++c.which)
                kk[c.which] = EL / (adapt(crack_inv, &c, -c.a1, a2) + adapt(crack_seg, &c, 0.0, c.l));
            CHECK_REL(p.k_bending[0], kk[0], 1e-9, "cracked bending vs quadrature of Tian's section");
            CHECK_REL(p.k_shear[0], kk[1], 1e-9, "cracked shear vs quadrature");
            CHECK_REL(p.k_axial[0], kk[2], 1e-9, "cracked axial vs quadrature");
            CHECK_REL(1 / p.k_tooth[0], 1 / kk[0] + 1 / kk[1] + 1 / kk[2], 1e-9, "uniform crack: one slice in series");
        }
}

/* ---- the pitted section, written out independently ----------------------
 * Contact above the pit (near the pinion tip): the pitted slices (width
 * w_p) have the loaded-side half thickness of every involute section whose
 * profile point lies in the pit (arc length s = r_b (a2 - a)² / 2 from the
 * base circle within s_c ± l/2, s_c = (r_c² - r_b²)/(2 r_b)) reduced by the
 * pit depth; the other slices are healthy; slices in parallel. */
typedef struct {
    double a1, a2, nu, rb, lo, hi, dp;
    int which;
} pit_q;

static double pit_inv(double a, void *p)
{
    const pit_q *c = p;
    double d = c->a2 - a, D = sin(a) + d * cos(a), s = 0.5 * c->rb * d * d;
    double T = D + D - (s > c->lo && s < c->hi ? c->dp / c->rb : 0.0), w = d * cos(a);
    double lever = 1.0 + cos(c->a1) * (d * sin(a) - cos(a));
    return 12.0 * lever * lever * w / (T * T * T) + 2.4 * (1 + c->nu) * cos(c->a1) * cos(c->a1) * w / T +
           sin(c->a1) * sin(c->a1) * w / T;
}

static void test_pit_section(void)
{
    sd_geometry g = geom(table1());
    const sd_gear_design *d = &g.design.gear[0];
    double a2 = PI / (2.0 * d->teeth) + tan(d->pressure_angle) - d->pressure_angle, rb = g.r_base[0];
    sd_pe_options base = {.tooth = SD_TOOTH_BASE_CIRCLE}; /* involute only: the pit is on it */
    sd_tooth_fault f;
    memset(&f, 0, sizeof f);
    f.pit_length = 3e-3;
    f.pit_width = 12e-3;
    f.pit_depth = 0.4e-3;
    double eta = g.eta_D[0] - 0.02;
    sd_pair_stiffness p, h;
    CHECK(sd_stiffness_pair_faulty(&g, &base, &f, eta, &p) == 0 && sd_stiffness_pair(&g, &base, eta, &h) == 0,
          "pitted pair above the pit");
    double rc = g.r_work[0], sc = (rc * rc - rb * rb) / (2 * rb);
    pit_q c = {p.alpha1[0], a2, d->poisson, rb, sc - 1.5e-3, sc + 1.5e-3, 0.4e-3, 0};
    double E = d->youngs_modulus, L = g.face_width;
    double inv_pitted = adapt(pit_inv, &c, -c.a1, a2);
    double expect = E * (f.pit_width / inv_pitted) + h.k_tooth[0] * (L - f.pit_width) / L;
    CHECK_REL(p.k_tooth[0], expect, 1e-9, "pitted tooth: pitted and healthy slices in parallel (quadrature)");
    CHECK(p.k_tooth[0] < h.k_tooth[0] && p.k_hertz == h.k_hertz, "softer, full contact width");
}

int main(void)
{
    test_hertz();
    test_components();
    test_limits();
    test_pe_table();
    test_iso();
    test_rectangular_fourier();
    test_pe_mean_rule();
    test_table();
    test_root_segment();
    test_iso_pairs();
    test_sainsot();
    test_faults();
    test_fault_keys();
    test_crack_section();
    test_pit_section();
    return check_report("test_stiffness");
}
