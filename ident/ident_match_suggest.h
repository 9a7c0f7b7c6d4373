/* ident_match_suggest.h - the next run's kp from Method 1 joint's covariance: an
 * experiment-design step (ident_match.h, ident_match_joint).
 *
 * Method 1 joint fits theta = (ki_r, ki_s, ks_r, ks_s) to every used peak of every run;
 * its normal matrix is N = sum_j T_j^T L_j T_j, with L_j = J_j^T J_j the run's normal
 * matrix in its local unknowns x_j = (ke_r, ke_s, ki_r, ki_s) (J weighted by 1/u(Nc)) and
 * T_j the map x_j = T_j theta (ke_a = kp_a ki_a - ks_a). A new run at kp = (kp_r, kp_s)
 * would add T(kp)^T L' T(kp). Its L' is not measured yet: it is that of the measured run
 * nearest in kp (the distance sum_a ln(kp_a / kp_ja)^2), scaled for the new ke: for a
 * rigid mode on the same run-up (the same unbalance, damping ki kd and acceleration) a
 * peak's speed goes with sqrt(ke), its half-power width stays, its height grows with
 * sqrt(ke) and so do the revolutions across it, so u(Nc) goes with ke^(-3/4), while
 * d Nc / d ke (Nc / 2 ke) and d Nc / d ki at fixed ke (the damping's shift of the peak,
 * Nc zeta^2) go with ke^(-1/2): both columns of J / u of axis a scale by
 * (ke'_a / ke_ref_a)^(1/4). kp then changes how that information is shared between ki
 * and ks (the lever arm kp of ki in ke). What it cannot know: a peak lost near the
 * run's ends, or r and s peaks that come together (measured, tests/cli/identify_next.sh:
 * the actual standard errors 0.48-2.5 times the predicted ones). The predicted
 * covariance is (N + T^T L' T)^-1, times the same Birge factor as the joint's
 * (sqrt(chi2/dof) where above 1): the predicted standard error of each parameter is the
 * joint's times sqrt of the ratio of the diagonal entries after and before.
 *
 * The kp chosen: on a grid of ngrid x ngrid points over the feasible range
 * [kp_lo_a, kp_hi_a] of each axis (the caller's: where the closed loop is stable and the
 * run-up still passes the peaks), the point with the smallest mean of the squared shrink
 * factors (se_next / se_now)^2 of the four parameters. The optimum of such a design lies
 * at the range's ends more often than not (the ends carry the slope): the range must be
 * one the rig can run. The grid runs in a fixed order and the sums over runs in the order
 * of the runs' kp, so the result does not depend on the order of the arguments.
 */
#ifndef IDENT_MATCH_SUGGEST_H
#define IDENT_MATCH_SUGGEST_H

#include <stddef.h>

#include "ident_match.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ident_match_design {
    double kp_lo[2], kp_hi[2]; /* A/m, the feasible kp range per axis r, s (lo < hi) */
    int ngrid;                 /* grid points per axis; 0: 41 */
} ident_match_design;

typedef struct ident_match_next {
    int ok;                    /* 1: formed */
    double kp[2];              /* A/m, the suggested run's kp per axis r, s */
    double ke[2];              /* N/m, its predicted ke = kp ki - ks (the joint's ki, ks) */
    size_t ref_run;            /* the measured run (index) whose information it is given */
    double kp_lo[2], kp_hi[2]; /* A/m, the range searched */
    double se_ki[2], se_ks[2]; /* N/A, N/m, the joint's standard errors now */
    double se_ki_next[2], se_ks_next[2]; /* N/A, N/m, predicted with the run added */
} ident_match_next;

/* The next run for res's Method 1 joint (res->joint.ok, every run's jok). AMB_OK;
 * AMB_EINPUT (no joint fit, a bad range); AMB_ESINGULAR (the normal matrix is not
 * positive definite). Allocates nothing; out is reset (ok 0) on every error. */
int ident_match_suggest(const ident_match_design *p, const ident_problem *pb,
                        const ident_match_result *res, ident_match_next *out);

#ifdef __cplusplus
}
#endif
#endif
