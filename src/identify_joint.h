/* identify_joint.h - the report and JSON of Method 1 joint (ident_match.h,
 * ident_match_joint) for `ambkit identify` (src/ only). */
#ifndef IDENTIFY_JOINT_H
#define IDENTIFY_JOINT_H

#include <jansson.h>
#include <stdio.h>

#include "ident_match.h"
#include "ident_match_suggest.h"

/* The table: ki, ks per axis with standard errors and 95 % intervals, chi2, passes
 * (axes: bit 0 r, bit 1 s); a line saying why where it could not be formed. */
void identify_joint_print(FILE *f, const ident_match_joint *jr, unsigned axes);
/* The JSON object (new reference; null where not formed). */
json_t *identify_joint_json(const ident_match_joint *jr);

/* The next run from the joint's covariance (ident_match_suggest.h): its kp, the range
 * searched (from_model: the model's usable range, else --kp-range), the run whose
 * information it was given (run_names: the runs' names), the standard errors now and
 * predicted. Nothing where nx->ok is 0. */
void identify_joint_print_next(FILE *f, const ident_match_next *nx, int from_model,
                               const char *ref_name, unsigned axes);
/* Its JSON object (new reference; null where not formed). */
json_t *identify_joint_next_json(const ident_match_next *nx, int from_model);

#endif
