/* rig.h - the whole rig description, as read from YAML (docs/rig.md), split into the
 * plain structs each stage takes. Parsed by rig_load.c; src/ only. */
#ifndef RIG_H
#define RIG_H

#include "acq_chmap.h"
#include "acq_map.h"
#include "amb_base.h"
#include "bal_plane.h"
#include "rotor_desc.h"

typedef struct rig {
    char name[128];
    rotor_desc rotor;      /* shaft, disks, AMBs with PID, sensors, damping */
    acq_map map;           /* log channels of sensors, key, speed; calibration */
    acq_chmap chmap;       /* the roles' log channels (channels:, rig_channels.c) */
    size_t nplane;
    bal_plane *plane;      /* balancing planes */
    double fs_hz;          /* controller / logging sample rate, Hz (0: not given) */
    double gravity[2];     /* m/s^2, gravity in the sensor x-y frame (0, 0: vertical) */
} rig;

/* Read a rig description. On bad input returns AMB_EINPUT with diag naming file, line,
 * column, what is wrong and what was expected. *out is freed with rig_free. */
int rig_load(const char *path, rig **out, amb_diag *diag);
/* The same for a description in memory (tests, fuzzing); name is used in diag. */
int rig_load_string(const char *name, const char *text, size_t len, rig **out,
                    amb_diag *diag);
rig *rig_free(rig *r);     /* NULL allowed; returns NULL */

#endif
