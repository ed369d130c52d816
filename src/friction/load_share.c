/* load_share.c — position functions of one contact on a flank: the
 * load-sharing ratio (Eq 4), the equivalent friction moment (Eq 35), the
 * sliding direction (Eqs 8-9) and which pairs are in contact at a phase. */
#include "spurdyn/friction.h"

#include "../util/phase.h"

#include <math.h>

static int bad_flank(int flank) { return flank != SD_FLANK_DRIVE && flank != SD_FLANK_BACK; }

double sd_load_share(const sd_geometry *g, int flank, double eta)
{
    if (bad_flank(flank)) return NAN;
    double ea = g->eta_A[flank], ed = g->eta_D[flank];
    double dz = ed - ea - 1.0; /* double-zone length eps - 1, > 0 for 1 < eps < 2 */
    if (eta < ea || eta > ed) return 0.0;
    if (eta < ed - 1.0) return (1.0 + (eta - ea) / dz) / 3.0;
    if (eta < ea + 1.0) return 1.0;
    return (1.0 + (ed - eta) / dz) / 3.0;
}

double sd_friction_moment(const sd_geometry *g, int flank, double eta)
{
    if (bad_flank(flank)) return NAN;
    double rbp = g->r_base[SD_PINION], rbg = g->r_base[SD_GEAR];
    double ip = g->design.gear[SD_PINION].inertia, ig = g->design.gear[SD_GEAR].inertia;
    double sp = sd_geometry_arm(g, flank, SD_PINION, eta);
    double sg = sd_geometry_arm(g, flank, SD_GEAR, eta);
    return (rbp * ig * sp + rbg * ip * sg) / (ig * rbp * rbp + ip * rbg * rbg);
}

int sd_sliding_sign(const sd_geometry *g, int flank, double eta)
{
    if (bad_flank(flank)) return 0;
    /* The pinion arm grows along eta on the drive flank and shrinks on the
     * back flank (eta is measured from N1 resp. M2). */
    double d = flank == SD_FLANK_DRIVE ? eta - g->eta_P[flank] : g->eta_P[flank] - eta;
    return (d > 0.0) - (d < 0.0);
}

int sd_mesh_pairs(const sd_geometry *g, int flank, double s, double eta[2])
{
    if (bad_flank(flank)) {
        if (eta) eta[0] = eta[1] = NAN;
        return 0;
    }
    double r = sd_phase(s);
    double ea = g->eta_A[flank];
    int two = r < g->eta_D[flank] - ea - 1.0;
    if (eta) {
        eta[0] = ea + r;
        eta[1] = two ? ea + 1.0 + r : NAN;
    }
    return two ? 2 : 1;
}

double sd_mesh_pitch_phase(const sd_geometry *g, int flank)
{
    if (bad_flank(flank)) return NAN;
    return sd_phase(g->eta_P[flank] - g->eta_A[flank]);
}
