/* identify_joint.h - the report and JSON of Method 1 joint (ident_match.h,
 * ident_match_joint) for `ambkit identify` (src/ only). */
#ifndef IDENTIFY_JOINT_H
#define IDENTIFY_JOINT_H

#include <jansson.h>
#include <stdio.h>

#include "ident_match.h"

/* The table: ki, ks per axis with standard errors and 95 % intervals, chi2, passes
 * (axes: bit 0 r, bit 1 s); a line saying why where it could not be formed. */
void identify_joint_print(FILE *f, const ident_match_joint *jr, unsigned axes);
/* The JSON object (new reference; null where not formed). */
json_t *identify_joint_json(const ident_match_joint *jr);

#endif
