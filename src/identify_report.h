/* identify_report.h - tables and JSON of `ambkit identify` (src/ only): the ke fit of one
 * axis, shared by the --pairs mode and the methods that find ke per run from logs. */
#ifndef IDENTIFY_REPORT_H
#define IDENTIFY_REPORT_H

#include <jansson.h>
#include <stdio.h>

#include "ident_fit.h"
#include "ident_match.h"
#include "kefit.h"

/* Table of one axis: runs (kp, ke, +- ke_sd, residual, leverage), ki and ks with standard
 * errors and intervals, the design values of eq. 2.10 beside them, and what the data
 * cannot tell. label: "axis r" etc.; names: n run names or NULL. */
void identify_report_kefit(FILE *f, const char *label, const kefit_run *runs, size_t n,
                           const char *const *names, const kefit_result *res,
                           const double *resid, const double *lev);
/* The same as a JSON object (new reference). */
json_t *identify_report_kefit_json(const kefit_run *runs, size_t n,
                                   const char *const *names, const kefit_result *res,
                                   const double *resid, const double *lev);
/* Method 2's section of the table: iterations, estimates and intervals, residual
 * against the noise, per-run residuals, unbalance (plane_names: nplane names or NULL),
 * the misfit warning. axes: bit 0 r, bit 1 s. */
void identify_report_fit(FILE *f, const ident_fit_result *m, const ident_problem *pb,
                         const char *const *plane_names, int axes);
/* Method 2's estimates and intervals (the wider of the Birge-scaled and the block
 * jackknife one, and which) for the axes in the mask (bit 0 r, bit 1 s). */
void identify_report_fit_ci(FILE *f, const ident_fit_result *m, const double ki_design[2],
                            const double ks_design[2], int axes);
/* One axis of Method 2 as JSON (new reference); and the interval facts into o. */
json_t *identify_report_fit_axis_json(const ident_fit_result *m, int axis);
void identify_report_fit_ci_json(json_t *o, const ident_fit_result *m);
/* Method 1's ke per run (table; JSON of one run): where an axis is not separable, ke
 * holds only at the assumed ki, and no +- is printed; how ke moves with ki instead. */
void identify_report_match_runs(FILE *f, const ident_match_result *m, size_t nrun);
json_t *identify_report_match_run_json(const ident_match_run *mr);
/* NaN-safe JSON number: null for NaN or infinity. */
json_t *identify_json_num(double v);
/* A value per control axis, by name: {"r": r, "s": s} (NaN-safe). */
json_t *identify_json_rs(double r, double s);
/* Why Method 2's iteration stopped (IDENT_FIT_*), as a word for the JSON:
 * step_tolerance, gradient_tolerance, cost_tolerance, max_iterations. */
const char *identify_report_stop_word(int stop);

#endif
