/* bal_problem.h - a balancing problem typed in as YAML (`ambkit balance --problem F`):
 * planes, measurement points, influence coefficients and vibration as "amplitude@degrees"
 * (or "re+imi") strings. docs/balance.md describes the file; src/ only.
 *
 *   vibration_unit: um          # optional, default um (any length unit: mm, um, m)
 *   influence_unit: um/g        # optional, default <vibration_unit>/g
 *   planes:                     # names, or mappings as in the rig description
 *     - disk1
 *     - {name: disk3, holes: 8, radius: 35 mm, hole0_angle: 30 deg, correction_max: 10 g}
 *   points: [2000rpm xA, 2000rpm yA]   # optional row names: SPEED CHANNEL gives the
 *                               # row its identity (bal_row.h)
 *   influence:                  # one row per point, one entry per plane
 *     - ["7.98@-20.5", "3.6@133.9"]
 *     - ...
 *   vibration: ["34.4@-104.5", ...]    # one per point
 *   weights: [1, 2]             # optional, one per point
 *   max_mass: {disk1: 10 g}     # optional, kg limits per plane
 */
#ifndef BAL_PROBLEM_H
#define BAL_PROBLEM_H

#include <complex.h>
#include <stddef.h>

#include "amb_base.h"
#include "bal_plane.h"
#include "bal_row.h"
#include "ic_matrix.h"

typedef struct bal_problem {
    size_t nplane, nrow;
    bal_plane *plane;        /* nplane: name, holes, radius, hole0 angle, corr_max (kg) */
    char (*point)[48];       /* nrow row names, for printing ("row1", ... when not given) */
    bal_row *row;            /* nrow: speed and channel of each row (from a point name
                                "SPEED NAME" in a file; {NaN, ""} when not known) */
    ic_matrix *beta;         /* m/kg, nrow x nplane; NULL when the file has no influence */
    double complex *v;       /* nrow, m: vibration to correct */
    double *weight;          /* nrow, or NULL (all 1) */
    double *max_mass;        /* nplane, kg; 0: no limit (max_mass, else correction_max) */
    double vib_unit;         /* m per vibration unit of the file */
    char vib_unit_name[16];  /* "um" */
} bal_problem;

/* Read path. Bad input: AMB_EINPUT with d naming file, line and column. */
int bal_problem_load(const char *path, bal_problem **out, amb_diag *d);
/* The same from text in memory (name is used in messages). */
int bal_problem_load_string(const char *name, const char *text, size_t len,
                            bal_problem **out, amb_diag *d);
bal_problem *bal_problem_free(bal_problem *p);     /* NULL allowed; returns NULL */

/* Parse "a@d" (amplitude a at d degrees: a e^{i d pi/180}, a >= 0), "x+yi", "x-yi",
 * "yi" or a plain number. 0 or -1 with err. */
int bal_problem_parse_complex(const char *s, double complex *z, char *err, size_t errlen);

#endif
