/* ident_ci.h - intervals of Method 2 (ident_fit.h) that hold when the model is not
 * perfect.
 *
 * The least-squares covariance s^2 (J^T J)^-1 assumes residuals that are independent
 * from one real component to the next. When the model does not explain the data to the
 * noise level (s above the model-free noise estimate), what is left is a model error,
 * and a model error is structured: the same over the four channels of a revolution (a
 * key-angle error turns every vector of the set), and alike over neighbouring
 * revolutions (a response the model puts a little off near a resonance). Two intervals
 * are then formed, and the wider one reported:
 *
 *   white  s^2 (J^T J)^-1 with s the residual standard deviation: the classical
 *          covariance scaled by the Birge ratio (s / noise)^2 over the one the noise
 *          alone would give (never below it); Student t on N - p dof.
 *   block  the delete-one-block jackknife over blocks of consecutive revolutions of
 *          each run (all channels of a revolution in one block), in its linearised
 *          form: deleting block b moves theta by (J^T J)^-1 J_b^T r_b to first order,
 *          so  V = B/(B-1) (J^T J)^-1 [sum_b (J_b^T r_b)(J_b^T r_b)^T] (J^T J)^-1  (the
 *          cluster-robust sandwich; J the projected Jacobian of variable projection,
 *          whose rows already carry the unbalance re-estimated without them). It
 *          follows whatever correlation lives inside a block, and is the white
 *          covariance again for independent residuals. Student t on B - 1 dof.
 *
 * Blocks: IDENT_CI_BLOCKS per run (fewer for short runs: at least 4 revolutions
 * each). */
#ifndef IDENT_CI_H
#define IDENT_CI_H

#include <stddef.h>

#include "ident_fit.h"

#ifdef __cplusplus
extern "C" {
#endif

#define IDENT_CI_BLOCKS 12

enum { IDENT_CI_WHITE = 0, IDENT_CI_BLOCK = 1 };

/* Block covariance of p parameters (column-major, p x p, in the scaled parameters of J):
 * J (N x p, column k at J + k N) and r (N) the Jacobian and residual at the solution;
 * Hi = (J^T J)^-1 (p x p); the residual's rows are run after run, run j holding
 * nrev[j] revolutions of rev_len reals each. cov out p x p; *nblock the blocks used.
 * Returns 0, or -1 if fewer than 3 blocks can be formed (cov NaN). */
int ident_ci_block_cov(const double *J, const double *r, size_t N, int p, const double *Hi,
                       const size_t *nrev, size_t nrun, size_t rev_len, double *cov,
                       size_t *nblock);

/* Covariance and intervals of a Method 2 solution into res (cov, se_*, ci_*, birge,
 * cov_block, from_*, quantiles): H = J^T J (4 x 4, scaled parameters theta / theta0),
 * J, r at the solution (N reals, run after run, each revolution 2 nout reals), res's
 * sigma, noise, dof, level, ki, ks set. Returns 0, or -1 if J^T J is singular (errors
 * NaN). */
int ident_ci_fill(ident_fit_result *res, const double *H, const double *J, const double *r,
                  size_t N, const double *theta0, const ident_problem *pb);

#ifdef __cplusplus
}
#endif
#endif
