/* schema.c — every configuration key spurdyn accepts, with its default,
 * allowed range, unit and meaning. The defaults are the paper's Table 1 gear
 * pair at the operating point of its Fig. 8d; docs/MODEL.md gives the reason
 * for each value the paper does not state. */
#include "spurdyn/schema.h"

#include <string.h>

#define POS (SD_CFG_MIN_OPEN)
#define NONNEG (SD_CFG_MIN)
#define OPT (SD_CFG_OPTIONAL)

static const sd_config_key schema[] = {
    /* [pair]: what both gears share */
    {"pair", "module", SD_CFG_DOUBLE, "5", .min = 0, .flags = POS, .unit = "mm", .doc = "normal module m (Table 1)"},
    {"pair", "pressure_angle", SD_CFG_DOUBLE, "20", .min = 0, .max = 45, .flags = POS | SD_CFG_MAX_OPEN, .unit = "deg", .doc = "pressure angle alpha_0 (Table 1)"},
    {"pair", "addendum", SD_CFG_DOUBLE, "1", .min = 0, .flags = POS, .doc = "tooth height (addendum) coefficient h_a* (Table 1)"},
    {"pair", "clearance", SD_CFG_DOUBLE, "0.25", .min = 0, .flags = NONNEG, .doc = "root clearance coefficient c* (standard basic rack; not in Table 1)"},

    /* [pinion] and [gear] */
#define GEAR_KEYS(SEC, Z, B, E, NU, I)                                                                  \
    {SEC, "teeth", SD_CFG_INT, Z, .min = 1, .max = 10000, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "number of teeth z (Table 1)"},   \
    {SEC, "profile_shift", SD_CFG_DOUBLE, "0", .min = -1, .max = 1, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "profile shift coefficient x"}, \
    {SEC, "face_width", SD_CFG_DOUBLE, B, .min = 0, .flags = POS, .unit = "mm", .doc = "face width b (Table 1)"}, \
    {SEC, "youngs_modulus", SD_CFG_DOUBLE, E, .min = 0, .flags = POS, .unit = "GPa", .doc = "elastic modulus E (Table 1)"}, \
    {SEC, "poisson", SD_CFG_DOUBLE, NU, .min = 0, .max = 0.5, .flags = POS | SD_CFG_MAX_OPEN, .doc = "Poisson's ratio (Table 1)"}, \
    {SEC, "inertia", SD_CFG_DOUBLE, I, .min = 0, .flags = POS | OPT, .unit = "kg mm^2", .doc = "mass moment of inertia I (not given: the default, Table 1 as printed, for the Table 1 pair; else computed from the blank, MODEL.md 5.4)"}, \
    {SEC, "roughness", SD_CFG_DOUBLE, "1.6", .min = 0, .flags = NONNEG, .unit = "um", .doc = "surface roughness S (Table 1)"}, \
    {SEC, "bore_radius", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "bore radius: blank inertia, and the fillet-foundation term (0: solid blank; root radius / 3 in the foundation)"}, \
    {SEC, "density", SD_CFG_DOUBLE, "7850", .min = 0, .flags = POS, .unit = "kg/m^3", .doc = "blank density for a computed inertia (steel)"}, \
    {SEC, "rim_radius", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "inner radius of the rim of a webbed blank: the blank inertia, and replaces the bore in the fillet-foundation term (0: solid blank)"}, \
    {SEC, "web_width", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "axial width of the web between bore and rim (with rim_radius > 0)"}
    GEAR_KEYS("pinion", "21", "50", "163", "0.277", "0.21"),
    GEAR_KEYS("gear", "26", "45", "211", "0.33", "0.26"),
#undef GEAR_KEYS

    /* [scales]: physical scales the dimensionless model hides */
    {"scales", "length", SD_CFG_DOUBLE, "7.40", .min = 0, .flags = POS | OPT, .unit = "um", .doc = "feature size D_c (not given: operating.backlash / 2, else 7.40 calibrated on [eta_T] <-> Fbar_B = 0.0597 at T_g = 20 N m, MODEL.md)"},
    {"scales", "output_torque", SD_CFG_DOUBLE, "20", .min = 0, .flags = POS, .unit = "N m", .doc = "output torque T_g for the eta_T axis (paper section 6)"},

    /* [operating]: the operating point in physical units; each given key
     * sets its [model] counterpart by the scaling of MODEL.md 5.6 */
    {"operating", "torque", SD_CFG_DOUBLE, "", .flags = OPT, .unit = "N m", .doc = "pinion torque T_p; sets model.load = T_p / (R_bp k_mean D_c)"},
    {"operating", "speed", SD_CFG_DOUBLE, "", .min = 0, .flags = POS | OPT, .unit = "rpm", .doc = "pinion speed n; sets model.omega = 2 pi z_p n / (60 omega_n) and the EHL speed"},
    {"operating", "backlash", SD_CFG_DOUBLE, "", .min = 0, .flags = POS | OPT, .unit = "um", .doc = "total backlash along the line of action; sets model.backlash = (backlash / 2) / D_c"},
    {"operating", "ste", SD_CFG_DOUBLE, "", .flags = OPT, .unit = "um", .doc = "amplitude of the transmission-error excitation; sets model.ste = ste / D_c"},
    {"operating", "damping_ratio", SD_CFG_DOUBLE, "", .min = 0, .flags = SD_CFG_MIN | OPT, .doc = "mesh damping ratio xi, c_m = 2 xi sqrt(k_mean m_e); sets model.damping = 2 xi"},

    /* [model]: the dimensionless equation (36) */
    {"model", "omega", SD_CFG_DOUBLE, "1.2", .min = 0, .flags = POS | OPT, .doc = "dimensionless meshing frequency omega = omega_h / omega_n (not given: from operating.speed, else 1.2)"},
    {"model", "load", SD_CFG_DOUBLE, "0.14", .flags = OPT, .doc = "dimensionless load coefficient Fbar (not given: from operating.torque, else 0.14)"},
    {"model", "damping", SD_CFG_DOUBLE, "0.2", .min = 0, .flags = NONNEG | OPT, .doc = "damping zeta = c_m / (m_e omega_n); the term is zeta x' (not given: from operating.damping_ratio, else 0.2)"},
    {"model", "ste", SD_CFG_DOUBLE, "0.14", .flags = OPT, .doc = "STE excitation amplitude epsilon (force eps omega^2 sin(omega tau + phase); not given: from operating.ste, else 0.14); ste.model = harmonic only"},
    {"model", "backlash", SD_CFG_DOUBLE, "1", .min = 0, .flags = POS | OPT, .doc = "dimensionless half backlash D (not given: from operating.backlash, else 1)"},
    {"model", "phase", SD_CFG_DOUBLE, "0", .unit = "rad", .doc = "excitation phase phi (pi/2 gives the cos form of the paper's section 4 text); ste.model = harmonic only"},
    {"model", "mesh_phase", SD_CFG_DOUBLE, "0", .min = 0, .max = 1, .flags = SD_CFG_MIN | SD_CFG_MAX_OPEN, .doc = "mesh phase at tau = 0 (0: a pair enters at point A; with fault.gear, the faulty tooth's pair)"},

    /* [stiffness] */
    {"stiffness", "model", SD_CFG_ENUM, "potential-energy", .choices = "potential-energy|rectangular|fourier|table", .doc = "time-varying mesh stiffness model"},
    {"stiffness", "ratio", SD_CFG_DOUBLE, "1.6", .min = 1, .flags = SD_CFG_MIN, .doc = "rectangular: double-pair / single-pair stiffness"},
    {"stiffness", "mean", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "N/m", .doc = "rectangular, fourier: the mean mesh stiffness k_mean that sets the physical scales (omega_n, force, kappa), e.g. a measured or published k_m; 0: the potential-energy mean of this geometry"},
    {"stiffness", "harmonics", SD_CFG_STRING, "0.2, 0.1, 0.05", .doc = "fourier: amplitudes k_j of k = 1 - sum k_j cos(2 pi j s + phi_j), comma separated"},
    {"stiffness", "harmonic_phases", SD_CFG_STRING, "", .unit = "rad", .doc = "fourier: phases phi_j (empty: all 0)"},
    {"stiffness", "table", SD_CFG_STRING, "", .flags = SD_CFG_PATH, .doc = "table: CSV file of phase s in [0, 1] and k in N/m"},
    {"stiffness", "fillet_foundation", SD_CFG_BOOL, "true", .doc = "potential-energy: include the Sainsot fillet-foundation term"},
    {"stiffness", "tooth", SD_CFG_ENUM, "whole", .choices = "whole|base-circle", .doc = "potential-energy: tooth beam clamped at the root circle (whole), or at the base circle (older variant)"},
    {"stiffness", "normalisation", SD_CFG_ENUM, "mean", .choices = "mean|single-pair|maximum", .doc = "potential-energy: the stiffness k_ref that makes k dimensionless and sets omega_n and the force scale (the paper's undefined k_av): the cycle mean, the mean over the single-pair zone, or the maximum (MODEL.md 12.3)"},
    {"stiffness", "table_tol", SD_CFG_DOUBLE, "1e-12", .min = 0, .max = 1e-4, .flags = POS | SD_CFG_MAX, .doc = "potential-energy: tolerance of the tabulated curve relative to max k (a resolution check: results must not depend on it)"},

    /* [fault]: one faulty tooth (the stiffness part; MODEL.md 3.5) */
    {"fault", "crack_depth", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "root crack depth q from the loaded root fillet (0: no crack)"},
    {"fault", "crack_angle", SD_CFG_DOUBLE, "45", .min = 0, .max = 90, .flags = SD_CFG_MIN_OPEN | SD_CFG_MAX, .unit = "deg", .doc = "angle between the crack and the tooth centre line"},
    {"fault", "crack_profile", SD_CFG_ENUM, "uniform", .choices = "uniform|linear", .doc = "crack across the face width: uniform depth, or depth falling linearly to 0 over fault.crack_width"},
    {"fault", "crack_width", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "linear crack: extent across the face from the deep end (0: the face width)"},
    {"fault", "pit_length", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "pit length along the drive-flank profile (0: no pit)"},
    {"fault", "pit_width", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "pit width across the face, from one face end (0: no pit)"},
    {"fault", "pit_depth", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "pit depth into the tooth (0: only contact width lost)"},
    {"fault", "pit_radius", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "radius of the pit centre on the profile (0: working pitch radius)"},

    /* [fault]: one faulty tooth; the mesh stiffness is then periodic over a
     * revolution of that gear, and so are the Poincare section and the
     * detected period (MODEL.md, faulty tooth) */
    {"fault", "gear", SD_CFG_ENUM, "none", .choices = "none|pinion|gear", .doc = "gear with one faulty tooth (its pair enters at mesh phase 0); periods then count its revolutions (potential-energy stiffness only)"},

    /* [modification]: tip relief, seen by the loaded tooth-contact analysis (MODEL.md §3.5) */
    {"modification", "tip_relief", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "um", .doc = "tip relief amount C_a at the tip (0: unmodified; > 0 needs ste.model = loaded)"},
    {"modification", "relief_length", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .unit = "mm", .doc = "relief length L_a along the line of action from the tip contact (> 0 and <= the path of contact when tip_relief > 0)"},
    {"modification", "shape", SD_CFG_ENUM, "linear", .choices = "linear|parabolic", .doc = "relief over its length: C_a u or C_a u^2 (u = 0 at its start, 1 at the tip)"},
    {"modification", "gear", SD_CFG_ENUM, "both", .choices = "pinion|gear|both", .doc = "which gear's tips are relieved"},

    /* [ste]: the transmission-error excitation of Eq 36 (MODEL.md §5.5) */
    {"ste", "model", SD_CFG_ENUM, "harmonic", .choices = "harmonic|loaded|table", .doc = "harmonic: model.ste sin (paper); loaded: the loaded STE of the contact analysis at model.load; table: ste.table"},
    {"ste", "table", SD_CFG_STRING, "", .flags = SD_CFG_PATH, .doc = "table: CSV file of phase s in [0, 1] and STE e in um over the period ste.table_period"},
    {"ste", "table_period", SD_CFG_ENUM, "mesh", .choices = "mesh|pinion|gear", .doc = "table: the period its phase s in [0, 1] spans: one mesh cycle, or one revolution of the pinion or the gear (with fault.gear: that gear's)"},
    {"ste", "harmonics", SD_CFG_INT, "8", .min = 1, .max = 512, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "table: harmonics of the least-squares Fourier fit of the table (of the mesh frequency, at most 64; of the rotation frequency over a revolution)"},

    /* [friction] */
    {"friction", "model", SD_CFG_ENUM, "constant", .choices = "none|constant|ehl", .doc = "tooth friction coefficient model"},
    {"friction", "mu", SD_CFG_DOUBLE, "0.05", .min = 0, .max = 1, .flags = SD_CFG_MIN | SD_CFG_MAX_OPEN, .doc = "constant: friction coefficient"},
    {"friction", "viscosity", SD_CFG_DOUBLE, "0.05", .min = 0, .flags = POS, .unit = "Pa s", .doc = "ehl: lubricant dynamic viscosity at inlet temperature"},
    {"friction", "pinion_speed", SD_CFG_DOUBLE, "1000", .min = 0, .flags = POS | OPT, .unit = "rpm", .doc = "ehl: pinion speed at which mu(s) is evaluated (not given: operating.speed, else 1000)"},
    {"friction", "back_sign", SD_CFG_ENUM, "dissipative", .choices = "dissipative|paper", .doc = "back-flank friction direction: dissipative, or the paper's Eq 8 read literally"},

    /* [impact] */
    {"impact", "enabled", SD_CFG_BOOL, "true", .doc = "meshing impact (false: the paper's comparison model without impact)"},
    {"impact", "restitution", SD_CFG_DOUBLE, "0.85", .min = 0, .max = 1, .flags = SD_CFG_MIN_OPEN | SD_CFG_MAX, .doc = "restitution coefficient e_r (not in the paper; calibrated on Fig. 8, MODEL.md)"},
    {"impact", "hertz", SD_CFG_ENUM, "consistent", .choices = "consistent|paper", .doc = "Hertz coefficient: from E* and the contact radii, or the paper's k_mean used as one"},
    {"impact", "sphere_radii", SD_CFG_ENUM, "meshing", .choices = "meshing|curvature", .doc = "equivalent sphere radii: meshing radii R_ij (paper) or involute curvature radii"},
    {"impact", "hertz_ratio", SD_CFG_DOUBLE, "0", .min = 0, .flags = NONNEG, .doc = "kappa = K sqrt(D_c) / k_mean directly (0: derived from the keys above)"},
    {"impact", "time_constant", SD_CFG_ENUM, "beta", .choices = "beta|paper", .doc = "compression-time constant: 1.609 from B(2/5,1/2), or the paper's 1.88"},
    {"impact", "profile", SD_CFG_ENUM, "peak", .choices = "peak|paper", .doc = "compression profile: peaks at t_s, or the paper's Eq 23 frequency"},
    {"impact", "switching_start", SD_CFG_ENUM, "any", .choices = "any|approach", .doc = "when a switching impact may start: at any |x'| (the paper's v0 = |x'|, also while the teeth move apart), or only while they approach (MODEL.md 7.3)"},
    {"impact", "stick_velocity", SD_CFG_DOUBLE, "1e-6", .min = 0, .flags = NONNEG, .doc = "|x'| below which a boundary impact meshes in instead of rebounding"},
    {"impact", "boundary", SD_CFG_ENUM, "instantaneous", .choices = "instantaneous|compliant", .doc = "boundary impacts: velocity reset (Eqs 30-33), or Hertz contact of finite duration with damping matching e_r (MODEL.md 7.8)"},
    {"impact", "dissipation", SD_CFG_ENUM, "matched", .choices = "matched|lankarani-nikravesh|flores", .doc = "damping law of compliant boundary impacts: exact Hunt-Crossley match of e_r, or the closed forms of Lankarani-Nikravesh / Flores et al."},

    /* [solver] */
    {"solver", "method", SD_CFG_ENUM, "auto", .choices = "dopri5|rk4|rk4-paper|dop853|auto", .doc = "integration method (auto: the faster at the tolerance as measured, dop853 below tol 1e-3, which is every allowed solver.tol, dopri5 from 1e-3 up; MODEL.md 9.2b)"},
    {"solver", "tol", SD_CFG_DOUBLE, "1e-10", .min = 0, .max = 1e-4, .flags = POS | SD_CFG_MAX, .doc = "dopri5, dop853: relative and absolute tolerance (looser cannot place events on x = +-D)"},
    {"solver", "exact_linear", SD_CFG_BOOL, "false", .doc = "closed-form propagation (matrix exponential) where the field is linear: free flight, and in mesh with rectangular/constant stiffness and no or constant friction outside impact intervals; dopri5/dop853/rk4"},
    {"solver", "steps_per_period", SD_CFG_INT, "256", .min = 4, .max = 10000000, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "rk4, rk4-paper: steps per mesh period"},
    {"solver", "transient", SD_CFG_INT, "500", .min = 0, .max = 100000000, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "periods discarded (mesh periods; revolutions with fault.gear or ste.table_period = pinion|gear)"},
    {"solver", "periods", SD_CFG_INT, "200", .min = 1, .max = 100000000, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "periods recorded (mesh periods; revolutions with fault.gear or ste.table_period = pinion|gear)"},
    {"solver", "max_events_per_period", SD_CFG_INT, "1000", .min = 10, .max = 100000000, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "event-storm cap: more events in one mesh period is an error"},

    /* [initial] */
    {"initial", "x", SD_CFG_DOUBLE, "0", .doc = "initial relative displacement x(0) (0: at rest mid-backlash)"},
    {"initial", "v", SD_CFG_DOUBLE, "0", .doc = "initial relative velocity x'(0)"},

    /* [output] */
    {"output", "samples_per_period", SD_CFG_INT, "100", .min = 0, .max = 100000, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "time-series samples per mesh period (0: no timeseries.csv)"},
    {"output", "spectrum_periods", SD_CFG_INT, "64", .min = 0, .max = 100000, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "spectrum.csv over the last this many recorded periods (mesh periods, or revolutions with fault.gear; 0: none)"},
    {"output", "period_tol", SD_CFG_DOUBLE, "1e-6", .min = 0, .flags = POS, .doc = "Poincare points closer than tol (1 + |x| + |v|) count as equal"},
    {"output", "max_period", SD_CFG_INT, "64", .min = 1, .max = 64, .flags = SD_CFG_MIN | SD_CFG_MAX, .doc = "largest period searched (mesh periods; revolutions with fault.gear or ste.table_period = pinion|gear)"},
};

const sd_config_key *sd_schema(size_t *n)
{
    *n = sizeof schema / sizeof schema[0];
    return schema;
}

const char *sd_schema_unit(const char *name)
{
    const sd_config_key *k = sd_schema_find(name);
    return k && k->unit && *k->unit ? k->unit : "dimensionless";
}

const sd_config_key *sd_schema_find(const char *name)
{
    const char *dot = name ? strchr(name, '.') : NULL;
    if (!dot) return NULL;
    size_t sl = (size_t)(dot - name);
    for (size_t i = 0; i < sizeof schema / sizeof schema[0]; ++i)
        if (strlen(schema[i].section) == sl && !strncmp(schema[i].section, name, sl) && !strcmp(schema[i].key, dot + 1))
            return &schema[i];
    return NULL;
}
