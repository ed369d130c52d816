/* friction_coef.c — friction-coefficient models (none, constant, and the
 * Xu-Kahraman EHL regression) evaluated at one tooth contact. */
#include "spurdyn/friction.h"

#include "../util/err.h"

#include <math.h>
#include <stdlib.h>

/* Xu, Kahraman, Anderson, Maddock (2007), J. Mech. Des. 129:58-68; units:
 * P_h GPa, nu0 mPa s, V_e m/s, R m, S um. */
static const double B1 = -8.916465, B2 = 1.03303, B3 = 1.036077, B4 = -0.354068,
                    B5 = 2.812084, B6 = -0.100601, B7 = 0.752755, B8 = -0.390958,
                    B9 = 0.620305;

struct sd_friction {
    sd_friction_spec spec;
};

static const double SD_PI = 3.14159265358979323846;

sd_friction_spec sd_friction_spec_none(void)
{
    return (sd_friction_spec){.model = SD_FRICTION_NONE};
}

double sd_friction_composite_roughness(const sd_geometry *g)
{
    return 0.5 * (g->design.gear[SD_PINION].roughness + g->design.gear[SD_GEAR].roughness);
}

sd_friction_spec sd_friction_spec_ehl(const sd_geometry *g, double load, double pinion_speed,
                                      double viscosity)
{
    sd_friction_spec s = sd_friction_spec_none();
    s.model = SD_FRICTION_EHL;
    s.ehl.load = load;
    s.ehl.pinion_speed = pinion_speed;
    s.ehl.viscosity = viscosity;
    s.ehl.roughness = sd_friction_composite_roughness(g);
    return s;
}

sd_friction *sd_friction_alloc(const sd_friction_spec *spec, char *err, size_t errlen)
{
    if (!spec) return sd_err_null(err, errlen, "friction: no spec");
    switch (spec->model) {
    case SD_FRICTION_NONE:
        break;
    case SD_FRICTION_CONSTANT:
        if (!(isfinite(spec->mu) && spec->mu >= 0.0))
            return sd_err_null(err, errlen, "friction: constant mu must be finite and >= 0");
        break;
    case SD_FRICTION_EHL:
        if (!(isfinite(spec->ehl.load) && spec->ehl.load >= 0.0))
            return sd_err_null(err, errlen, "friction: EHL load must be finite and >= 0 N");
        if (!(isfinite(spec->ehl.pinion_speed) && spec->ehl.pinion_speed > 0.0))
            return sd_err_null(err, errlen, "friction: EHL pinion speed must be finite and > 0 rad/s");
        if (!(isfinite(spec->ehl.viscosity) && spec->ehl.viscosity > 0.0))
            return sd_err_null(err, errlen, "friction: EHL viscosity must be finite and > 0 Pa s");
        if (!(isfinite(spec->ehl.roughness) && spec->ehl.roughness >= 0.0))
            return sd_err_null(err, errlen, "friction: EHL roughness must be finite and >= 0 m");
        break;
    default:
        return sd_err_null(err, errlen, "friction: unknown model");
    }
    if (spec->paper_back_sign != 0 && spec->paper_back_sign != 1)
        return sd_err_null(err, errlen, "friction: paper_back_sign must be 0 or 1");
    sd_friction *f = malloc(sizeof *f);
    if (!f) return sd_err_null(err, errlen, "friction: out of memory");
    f->spec = *spec;
    return f;
}

void sd_friction_free(sd_friction *f) { free(f); }

sd_friction_model sd_friction_get_model(const sd_friction *f) { return f->spec.model; }

int sd_friction_paper_back_sign(const sd_friction *f) { return f->spec.paper_back_sign; }

int sd_friction_ehl_eval(const sd_friction *f, const sd_geometry *g, int flank, double eta,
                         double L, sd_ehl_state *out)
{
    if (flank != SD_FLANK_DRIVE && flank != SD_FLANK_BACK) {
        if (out) *out = (sd_ehl_state){.mu = NAN};
        return SD_ERR_INPUT;
    }
    const sd_ehl_conditions *c = &f->spec.ehl;
    const sd_gear_design *gp = &g->design.gear[SD_PINION], *gg = &g->design.gear[SD_GEAR];
    double rho_p = sd_geometry_arm(g, flank, SD_PINION, eta);
    double rho_g = sd_geometry_arm(g, flank, SD_GEAR, eta);
    double wp = c->pinion_speed, wg = wp * gp->teeth / (double)gg->teeth;
    double up = wp * rho_p, ug = wg * rho_g;

    sd_ehl_state st = {0};
    int ok = rho_p > 0.0 && rho_g > 0.0;
    if (ok) st.radius = rho_p * rho_g / (rho_p + rho_g);
    if (f->spec.model != SD_FRICTION_EHL) {
        st.mu = f->spec.model == SD_FRICTION_CONSTANT ? f->spec.mu : 0.0;
        if (out) *out = st;
        return 0;
    }
    st.nu0 = c->viscosity * 1e3;
    st.s_um = c->roughness * 1e6;
    st.ve = 0.5 * (up + ug);
    if (ok) {
        /* u_p - u_g = (w_p + w_g) p_b (eta - eta_P) on the drive flank (and
         * the negative on the back flank) — the same algebra as
         * sd_sliding_sign, so SR is exactly 0 at eta_P instead of a
         * rounding residue of the difference of two arms. */
        double deta = flank == SD_FLANK_DRIVE ? eta - g->eta_P[flank] : g->eta_P[flank] - eta;
        st.sr = (wp + wg) * g->base_pitch * deta / st.ve;
        /* Plane-strain E' = 2 / sum (1 - nu_i^2)/E_i; Hertz line contact
         * p_max = sqrt(w E' / (2 pi R)) with w the load per unit length. */
        double estar2 = 2.0 / ((1.0 - gp->poisson * gp->poisson) / gp->youngs_modulus +
                               (1.0 - gg->poisson * gg->poisson) / gg->youngs_modulus);
        double w = (L > 0.0 ? L : 0.0) * c->load / g->face_width;
        st.ph = sqrt(w * estar2 / (2.0 * SD_PI * st.radius)) * 1e-9;
        double asr = fabs(st.sr), x = asr * st.ph * log10(st.nu0);
        st.f = B1 + B4 * x + B5 * exp(-x) + B9 * exp(st.s_um);
        /* pow(0, b) with b > 0 is 0, so the pitch point and zero load give
         * mu = 0 without a special case; V_e and R are > 0 here. */
        st.mu = exp(st.f) * pow(st.ph, B2) * pow(asr, B3) * pow(st.ve, B6) * pow(st.nu0, B7) *
                pow(st.radius, B8);
    } else {
        st.mu = NAN;
    }
    if (out) *out = st;
    return ok ? SD_OK : SD_ERR_INPUT;
}

double sd_friction_mu(const sd_friction *f, const sd_geometry *g, int flank, double eta, double L)
{
    if (flank != SD_FLANK_DRIVE && flank != SD_FLANK_BACK) return NAN;
    if (f->spec.model == SD_FRICTION_CONSTANT) return f->spec.mu;
    if (f->spec.model != SD_FRICTION_EHL) return 0.0;
    sd_ehl_state st;
    sd_friction_ehl_eval(f, g, flank, eta, L, &st);
    return st.mu;
}
