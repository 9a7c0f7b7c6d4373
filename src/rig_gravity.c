/* rig_gravity.c - the rig file's `gravity` key (docs/rig.md): where the rotor's weight
 * pulls in the sensor x-y frame. Absent: a horizontal rotor, gravity along -y (x
 * horizontal, y up, docs/conventions.md); `none`: a vertical rotor (no radial weight);
 * an angle: the direction of gravity from +x toward +y (-90 deg is straight down). */
#include "rig_gravity.h"

#include <math.h>

#include "sim_gravity.h"

int rig_gravity_load(const yaml_doc_node *root, rig *r, amb_diag *d)
{
    yaml_doc_node v;
    double dir = -M_PI / 2;
    r->gravity[0] = 0;
    r->gravity[1] = -SIM_GRAVITY_G0;
    if (!yaml_doc_map_find(root, "gravity", &v))
        return AMB_OK;
    if (yaml_doc_is_word(&v, "none")) {
        r->gravity[1] = 0;
        return AMB_OK;
    }
    int rc = yaml_doc_expect(&v, YAML_DOC_SCALAR, "'none' (a vertical rotor) or the "
                             "direction of gravity in the x-y frame, e.g. -90 deg", d);
    if (rc == AMB_OK)
        rc = yaml_doc_quantity(&v, "rad", 0, &dir, d);
    if (rc != AMB_OK)
        return rc;
    if (!(fabs(dir) <= 4 * M_PI))
        return yaml_doc_fail(&v, d, "gravity direction %g deg; expected an angle within "
                             "+-720 deg, e.g. -90 deg (down)", dir * 180 / M_PI);
    r->gravity[0] = SIM_GRAVITY_G0 * cos(dir);
    r->gravity[1] = SIM_GRAVITY_G0 * sin(dir);
    if (fabs(r->gravity[0]) < 1e-12)
        r->gravity[0] = 0;
    if (fabs(r->gravity[1]) < 1e-12)
        r->gravity[1] = 0;
    return AMB_OK;
}
