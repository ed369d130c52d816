/* blank.c — inertia of a gear blank (spurdyn/blank.h). The pitch-radius
 * disc is the usual engineering estimate; MODEL.md 5.4 states its error
 * against the toothed section. */
#include "spurdyn/blank.h"

#include "../util/err.h"

#include <math.h>

int sd_blank_inertia(const sd_geometry *g, int i, const sd_blank *b, double *inertia, char *why, size_t n)
{
    double rp = g->r_pitch[i], rf = g->r_root[i], width = g->design.gear[i].face_width;
    if (!(b->density > 0.0) || !(b->bore >= 0.0) || !(b->rim >= 0.0) || !(b->web >= 0.0))
        return sd_err(why, n, "blank density must be positive and radii, width non-negative");
    if (b->bore >= rf)
        return sd_err(why, n, "bore radius %.6g mm not inside the root circle (%.6g mm)", b->bore * 1e3, rf * 1e3);
    double r1 = b->bore, web = 0.0;
    if (b->rim > 0.0) {
        if (b->rim <= b->bore || b->rim >= rf)
            return sd_err(why, n, "rim radius %.6g mm not between the bore (%.6g mm) and the root circle (%.6g mm)",
                          b->rim * 1e3, b->bore * 1e3, rf * 1e3);
        if (!(b->web > 0.0) || b->web > width)
            return sd_err(why, n, "web width %.6g mm not in (0, face width %.6g mm]", b->web * 1e3, width * 1e3);
        r1 = b->rim;
        web = b->web;
    }
    double r0 = b->bore;
    *inertia = b->density * M_PI / 2.0 *
               (width * (pow(rp, 4) - pow(r1, 4)) + web * (pow(r1, 4) - pow(r0, 4)));
    return 0;
}
