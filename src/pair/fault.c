/* fault.c — the fault.crack_* / fault.pit_* keys as an sd_tooth_fault: mm
 * and degrees to SI, and the geometric limits of sd_tooth_fault_check
 * reported against the key they concern. */
#include "spurdyn/pair.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int sd_fault_from_config(const sd_config *c, const sd_geometry *g, const sd_pe_options *pe, int gear,
                         sd_tooth_fault *f, char *err, size_t errlen)
{
    sd_tooth_fault r = {0};
    r.gear = gear;
    r.crack_depth = sd_config_get_double(c, "fault.crack_depth") * 1e-3;
    r.crack_angle = sd_config_get_double(c, "fault.crack_angle") * (M_PI / 180.0);
    r.crack_profile = (sd_crack_profile)sd_config_get_enum(c, "fault.crack_profile");
    r.crack_width = sd_config_get_double(c, "fault.crack_width") * 1e-3;
    r.pit_length = sd_config_get_double(c, "fault.pit_length") * 1e-3;
    r.pit_width = sd_config_get_double(c, "fault.pit_width") * 1e-3;
    r.pit_depth = sd_config_get_double(c, "fault.pit_depth") * 1e-3;
    r.pit_radius = sd_config_get_double(c, "fault.pit_radius") * 1e-3;
    char why[240];
    const char *field = sd_tooth_fault_check(g, pe, &r, why, sizeof why);
    if (field && !strcmp(field, "gear")) {
        /* the caller's argument, not a key */
        snprintf(err, errlen, "fault on %s", why);
        return SD_CFG_ERR_INVALID;
    }
    if (field) {
        char key[48];
        snprintf(key, sizeof key, "fault.%s", field);
        return sd_config_error(c, key, err, errlen, "%s", why);
    }
    *f = r;
    return 0;
}
