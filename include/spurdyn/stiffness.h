/* spurdyn/stiffness.h — time-varying mesh stiffness (TVMS) of a spur pair.
 *
 * Two layers:
 *  1. Physics (no allocation kept): the single-pair stiffness of one tooth
 *     pair by the potential-energy method (Hertz + bending + shear + axial
 *     compression of each tooth from its root circle, or from its base
 *     circle in the older variant, + Sainsot fillet foundation), the same
 *     for a pair whose tooth carries a root crack or a pit (sd_tooth_fault),
 *     the mesh stiffness at a mesh phase computed directly, and the
 *     ISO 6336-1 method-B estimate used as an independent check.
 *  2. sd_stiffness: an opaque, immutable object that holds one stiffness
 *     model tabulated over the mesh cycle. Built once (sd_stiffness_alloc),
 *     then evaluated allocation-free, lock-free and thread-safe in the hot
 *     path: nothing is integrated at evaluation time.
 *
 * Mesh phase s in [0, 1) (any real s is reduced modulo 1): s = 0 when a new
 * pair enters at point A; s in [0, eps-1) is the double-pair zone (pairs at
 * eta_A + s and eta_A + 1 + s), s in [eps-1, 1) the single-pair zone (one
 * pair at eta_A + s). eta in base pitches on the drive flank (geometry.h).
 *
 * Evaluation returns the DIMENSIONLESS stiffness k(s)/k_mean, whose cycle
 * mean is 1 for every model; sd_stiffness_mean gives the physical k_mean
 * [N/m] that scales it. (With a PE normalisation other than the mean,
 * "k_mean" is that reference stiffness throughout, and the cycle mean of
 * the dimensionless curve is k_mean_true / k_ref.) Formulas, references and defaults: docs/MODEL.md
 * (stiffness section). SI units throughout.
 */
#ifndef SPURDYN_STIFFNESS_H
#define SPURDYN_STIFFNESS_H

#include <stddef.h>

#include "spurdyn/geometry.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---------------------------------------------------------------------
 * Potential-energy single-pair stiffness
 * --------------------------------------------------------------------- */

/* Where each tooth's cantilever is clamped. */
typedef enum {
    /* From the root circle: the involute plus, when the root circle lies
     * below the base circle, the segment between them (a beam tapering
     * linearly from the root-circle chord to the base-circle chord; after
     * Wan et al. 2014, Ma et al. 2015). When the root circle lies above the
     * base circle, the involute integral starts at the root circle. */
    SD_TOOTH_WHOLE = 0,
    /* From the base circle (Yang-Lin / Tian): the segment is left out. */
    SD_TOOTH_BASE_CIRCLE = 1
} sd_tooth_model;

/* Options of the potential-energy model. A zero-initialised struct selects
 * every default (documented per field). */
typedef struct {
    /* Bore (hub inner) radius r_int of each gear [m], used by the Sainsot
     * fillet-foundation fit through h = r_root / r_int. <= 0 selects the
     * default r_int = r_root / 3 (h = 3, near the geometric middle
     * sqrt(1.4 * 7) of Sainsot's fitted range 1.4 <= h <= 7; the paper
     * gives no bore). k_mean depends strongly on it: see docs/MODEL.md. */
    double bore_radius[2];
    /* Tip-radius coefficient rho_f* of the generating rack (rho = rho_f* m),
     * which fixes the root-circle tooth angle theta_f. <= 0 selects
     * c* / (1 - sin alpha_0), the radius that fills the clearance exactly
     * (0.38 for c* = 0.25, alpha_0 = 20 deg: the ISO 53 rack value). */
    double rack_tip_radius_coef[2];
    /* Nonzero drops the fillet-foundation term (1/k_f = 0): the tooth is
     * then clamped rigidly (Yang-Lin/Tian). */
    int no_fillet_foundation;
    /* Clamping section of the tooth beam; default SD_TOOTH_WHOLE. */
    sd_tooth_model tooth;
    /* Inner radius of the rim [m] of a webbed or spoked blank. > 0 makes it
     * Sainsot's r_int in place of the bore (the body Sainsot's fit models
     * is the annulus between r_int and the root circle); <= 0: solid blank,
     * r_int is the bore. */
    double rim_radius[2];
} sd_pe_options;

/* Across the face width, a root crack is */
typedef enum {
    SD_CRACK_UNIFORM = 0, /* of depth crack_depth everywhere */
    SD_CRACK_LINEAR = 1   /* crack_depth at one face end, falling linearly to
                           * 0 at crack_width from it (Chen & Shao 2011) */
} sd_crack_profile;

/* A fault on ONE tooth of one gear, all lengths in m, angles in rad. A
 * zero-initialised struct is a healthy tooth, and every function given it
 * returns bitwise the healthy result. Faults sit on the drive (loaded)
 * flank side of the tooth: the crack at its root fillet, the pit on its
 * drive flank. Model and sources: docs/MODEL.md section 3.5. */
typedef struct {
    int gear;               /* SD_PINION or SD_GEAR: which gear's tooth */
    /* Root crack (Tian 2004, Chaari et al. 2009, Ma et al. 2014): a straight
     * crack from the loaded flank's end of the clamping section (the root
     * circle; the base circle for SD_TOOTH_BASE_CIRCLE) into the tooth at
     * crack_angle to its centre line. Beyond the crack tip's distance
     * h_q = h_0 - q sin(angle) from the centre line, material of the loaded
     * side does not carry load: every section above the crack has its
     * loaded-side half thickness cut to min(h_x, h_q). The crack tip must
     * stay on the loaded side (h_q > 0). */
    double crack_depth;     /* q >= 0 [m]; 0: no crack */
    double crack_angle;     /* nu in (0, pi/2] [rad] */
    sd_crack_profile crack_profile;
    double crack_width;     /* SD_CRACK_LINEAR: extent across the face [m],
                             * (0, face width]; <= 0 selects the face width */
    /* Pit or spall on the drive flank: a rectangular hollow of pit_length
     * along the profile (involute arc length), pit_width across the face
     * (from one face end) and pit_depth into the tooth, centred on the
     * profile at radius pit_radius. Where the contact line crosses it the
     * contact width, hence the Hertz stiffness, loses pit_width and the
     * pitted slices carry no load; elsewhere the pitted slices have their
     * sections under the pit thinned by pit_depth. pit_length = 0, or
     * pit_width = 0, is no pit. */
    double pit_length;      /* >= 0 [m] */
    double pit_width;       /* >= 0, < face width [m] */
    double pit_depth;       /* >= 0 [m]; 0 removes contact width only */
    double pit_radius;      /* centre of the pit on the profile [m];
                             * <= 0 selects the working pitch radius */
} sd_tooth_fault;

/* Component breakdown of one tooth pair at one contact position. All
 * stiffnesses in N/m along the line of action; index [SD_PINION], [SD_GEAR].
 * k_fillet is INFINITY when the fillet term is switched off. */
typedef struct {
    double eta;            /* contact position (drive flank, base pitches) */
    double alpha1[2];      /* force angle alpha_1 of each tooth [rad] */
    double k_hertz;        /* Hertzian contact stiffness of the pair */
    double k_bending[2];
    double k_shear[2];
    double k_axial[2];
    double k_fillet[2];
    /* Part of k_bending / k_shear / k_axial contributed by the segment
     * between root and base circle alone (INFINITY when there is none:
     * SD_TOOTH_BASE_CIRCLE, or a root circle above the base circle). */
    double k_root_bending[2], k_root_shear[2], k_root_axial[2];
    /* Inputs of the Sainsot term actually used: h = r_root / r_int and the
     * root-circle fillet angle theta_f [rad] (0 when the term is off). */
    double fillet_h[2], fillet_theta[2];
    /* Tooth beam stiffness of each gear [N/m]: bending, shear and axial in
     * series for a healthy tooth. A fault varying across the face width
     * (linear crack, pit) makes the tooth a set of slices in parallel: then
     * k_tooth is that parallel sum and k_bending, k_shear, k_axial are the
     * parallel sums of each energy alone (informative; their series sum
     * is not k_tooth). */
    double k_tooth[2];
    double contact_width;  /* loaded contact width [m]: L, or L - pit_width */
    double k_total;        /* 1/k = 1/k_h + sum_i (1/k_tooth + 1/k_f) */
} sd_pair_stiffness;

/* Single-pair stiffness of a pair in contact at eta (drive flank). opt may be
 * NULL (defaults). Returns 0, or SD_ERR_INPUT if eta is not strictly between the
 * two base-circle tangent points (0 < eta p_b < N1N2) or an option is
 * invalid; out is then left untouched. Integrals: 64-point Gauss-Legendre
 * (gsl_integration_glfixed), exact to rounding for these analytic
 * integrands and smooth in eta, which the Chebyshev tabulation relies on. */
int sd_stiffness_pair(const sd_geometry *g, const sd_pe_options *opt, double eta, sd_pair_stiffness *out);

/* The same for the pair whose tooth on gear fault->gear carries the fault,
 * in contact at eta (drive flank, base pitches), the other tooth healthy.
 * fault NULL, or with crack_depth = 0 and no pit, gives bitwise the result
 * of sd_stiffness_pair. Returns 0; SD_ERR_INPUT (out untouched) for what
 * sd_stiffness_pair rejects or an invalid fault (sd_tooth_fault_check).
 * Thread-safe and allocation-free apart from the quadrature table; built
 * for tabulation (a revolution model samples it once per tooth pair), not
 * for the hot path. */
int sd_stiffness_pair_faulty(const sd_geometry *g, const sd_pe_options *opt, const sd_tooth_fault *fault, double eta,
                             sd_pair_stiffness *out);

/* Field of *fault that is invalid for geometry g and options opt, as its
 * name ("crack_depth", "crack_angle", "crack_width", "pit_length",
 * "pit_width", "pit_depth", "pit_radius", "gear"), with a one-line reason
 * and the allowed range in why; NULL when the fault is valid (why then
 * untouched). Limits: crack tip on the loaded side of the centre line
 * (q sin(nu) < h_0); pit inside the active flank between root (or base)
 * circle and tip circle, pit_width < face width, pit_depth less than the
 * half thickness under the pit. */
const char *sd_tooth_fault_check(const sd_geometry *g, const sd_pe_options *opt, const sd_tooth_fault *fault,
                                 char *why, size_t whylen);

/* The roll positions eta [base pitches, drive flank] at which the contact
 * point on the faulty tooth reaches the edges of its pit, where the pair
 * stiffness jumps (the contact width is L - pit_width in between): into
 * eta[0], eta[1] ascending; returns 2, or 0 without a pit. A table of the
 * faulty pair needs breakpoints there. */
int sd_tooth_fault_jumps(const sd_geometry *g, const sd_tooth_fault *fault, double *eta);

/* Hertzian contact stiffness of two materials over contact width L [N/m]:
 * pi L / (2 [(1 - nu1^2)/E1 + (1 - nu2^2)/E2]). */
double sd_stiffness_hertz(double E1, double nu1, double E2, double nu2, double L);

/* Potential-energy mesh stiffness [N/m] at mesh phase s, computed directly
 * (integrates on every call; for tests and tabulation, not the hot path).
 * Returns NAN if a pair position is invalid. */
double sd_stiffness_mesh_direct(const sd_geometry *g, const sd_pe_options *opt, double s);

/* ISO 6336-1 method B estimate of the mean mesh stiffness. */
typedef struct {
    double q_prime;         /* minimum flexibility of a tooth pair [mm um / N] */
    double c_th;            /* theoretical single stiffness 1/q' [N / (mm um)] */
    double C_M, C_R, C_B;   /* correction, blank and basic-rack factors */
    double c_prime;         /* single stiffness c' = c_th C_M C_R C_B cos(beta) */
    double c_gamma_alpha;   /* mesh stiffness per width c'(0.75 eps + 0.25) [N/(mm um)] */
    double k_mean_steel;    /* c_gamma_alpha b [N/m], as ISO states it (steel pair) */
    double estar_ratio;     /* E* of the actual pair over E* of steel/steel */
    double k_mean;          /* k_mean_steel * estar_ratio [N/m] */
} sd_iso6336_stiffness;

/* Fills *out for geometry g (spur: beta = 0, z_n = z; solid blanks).
 * Returns 0, SD_ERR_INPUT if q' <= 0. */
int sd_stiffness_iso6336(const sd_geometry *g, sd_iso6336_stiffness *out);

/* ---------------------------------------------------------------------
 * Tabulated stiffness models
 * --------------------------------------------------------------------- */

typedef enum {
    SD_STIFFNESS_PE = 0,          /* potential-energy curve of the geometry */
    SD_STIFFNESS_RECTANGULAR = 1, /* two-level square wave, ratio double/single */
    SD_STIFFNESS_FOURIER = 2,     /* 1 - sum k_j cos(2 pi j s + phi_j) */
    SD_STIFFNESS_TABLE = 3        /* user CSV: phase s, k [N/m] */
} sd_stiffness_model;

#define SD_STIFFNESS_MAX_HARMONICS 8

typedef enum {
    SD_STIFFNESS_NORM_MEAN = 0,
    SD_STIFFNESS_NORM_SINGLE_PAIR = 1,
    SD_STIFFNESS_NORM_MAXIMUM = 2
} sd_stiffness_norm;

/* Model selection. Zero-initialise, then set what the model needs. */
typedef struct {
    sd_stiffness_model model;
    /* PE (and the physical scale of RECTANGULAR / FOURIER): */
    sd_pe_options pe;
    double tol;             /* tabulation tolerance relative to max k; <= 0: 1e-12 */
    /* PE: the reference stiffness k_ref that sd_stiffness_mean returns and
     * that the dimensionless curve is divided by (the paper's undefined
     * "k_av"): the cycle mean (default), the mean over the single-pair
     * zone, or the maximum. The other models keep the mean. */
    sd_stiffness_norm norm;
    /* RECTANGULAR: k_double / k_single >= 1. */
    double ratio;
    /* RECTANGULAR, FOURIER: the mean mesh stiffness k_mean [N/m] that sets
     * the physical scale (a measured or published k_m); 0: the PE model's
     * mean for the geometry. */
    double mean;
    /* FOURIER: n harmonics (1..8), amplitudes k_j and phases phi_j [rad];
     * sum |k_j| must be < 1 so that k stays positive. */
    size_t nharmonics;
    double amplitude[SD_STIFFNESS_MAX_HARMONICS];
    double phase[SD_STIFFNESS_MAX_HARMONICS];
    /* TABLE: path of the CSV file. Two columns "s, k" (comma separated),
     * '#' starts a comment line, one optional header line before the data.
     * Rows sorted by s with s_first = 0 and s_last = 1, k > 0, k(0) = k(1)
     * within 1e-9 relative; two rows with the same s mark a jump (the value
     * from the second row applies from s on). Linear interpolation. */
    const char *table_path;
} sd_stiffness_spec;

typedef struct sd_stiffness sd_stiffness;

/* Builds the model. g is needed by PE, RECTANGULAR (eps, and the physical
 * scale) and FOURIER (physical scale); TABLE ignores it (may be NULL).
 * Returns NULL with a one-line reason in err (FILE:LINE for table errors). */
sd_stiffness *sd_stiffness_alloc(const sd_stiffness_spec *spec, const sd_geometry *g, char *err, size_t errlen);
void sd_stiffness_free(sd_stiffness *k);

sd_stiffness_model sd_stiffness_get_model(const sd_stiffness *k);

/* Dimensionless k(s)/k_mean; cycle mean 1. Right limit at a jump. */
double sd_stiffness_eval(const sd_stiffness *k, double s);
/* Same, and its derivative d/ds in *dkds (0 on flat pieces; one-sided at
 * jumps and kinks). */
double sd_stiffness_eval_deriv(const sd_stiffness *k, double s, double *dkds);

/* Physical mean stiffness k_mean [N/m]. PE: cycle mean of the PE curve
 * (or the reference of sd_stiffness_spec.norm);
 * TABLE: mean of the tabulated curve; RECTANGULAR / FOURIER: the PE mean
 * of the same geometry, since those shapes carry no physical scale and the
 * design data still fixes it. */
double sd_stiffness_mean(const sd_stiffness *k);

/* Extremes over the cycle: dimensionless (k/k_mean) and physical [N/m].
 * Any pointer may be NULL. */
void sd_stiffness_range(const sd_stiffness *k, double *min, double *max, double *min_phys, double *max_phys);

/* Phases in [0, 1) where k jumps, ascending. Writes up to max of them to
 * out (out may be NULL when max is 0) and returns the total count.
 * PE / RECTANGULAR: {0, eps-1}; FOURIER: none; TABLE: the repeated s. */
size_t sd_stiffness_breaks(const sd_stiffness *k, double *out, size_t max);

#ifdef __cplusplus
}
#endif
#endif
