/* rig_channels.h - the rig's channel map (docs/rig.md "channels"): each role (a sensor
 * station's x and y, the keyphasor, the speed) to the log's channel name, exact or a
 * pattern, with a unit for unitless data; logs opened through it; a suggested map for a
 * log the rig's names do not fit. src/ only. */
#ifndef RIG_CHANNELS_H
#define RIG_CHANNELS_H

#include <stdio.h>

#include "acq_source.h"
#include "rig.h"
#include "yaml_doc.h"

/* Build r->chmap from the roles r already has (sensors, keyphasor, speed) and the
 * optional `channels:` mapping of root. AMB_EINPUT at the offending node. */
int rig_channels_load(const yaml_doc_node *root, rig *r, amb_diag *d);

/* Open the log at path with the rig's channel map applied (acq_chmap_open). With
 * unplaced non-NULL, a log in which some role finds no channel is opened as it is and
 * *unplaced says how many (0: mapped as usual). */
int rig_open_log(const rig *r, const char *path, acq_source **out, int *unplaced,
                 amb_diag *d);

/* Print which roles the log does not have and a `channels:` block to paste into the rig
 * that places every role it can (by name, then by unit). */
void rig_channels_suggest(const rig *r, const acq_info *in, FILE *f);

#endif
