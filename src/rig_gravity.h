/* rig_gravity.h - the rig file's `gravity` key into rig.gravity (m/s^2, sensor x-y
 * frame); src/ only. */
#ifndef RIG_GRAVITY_H
#define RIG_GRAVITY_H

#include "rig.h"
#include "yaml_doc.h"

/* AMB_OK, or AMB_EINPUT with file, line and column in d. */
int rig_gravity_load(const yaml_doc_node *root, rig *r, amb_diag *d);

#endif
