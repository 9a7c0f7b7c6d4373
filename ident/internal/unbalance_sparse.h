/* unbalance_sparse.h - the exact sparse path of the unbalance response (unbalance_resp.h,
 * solver 2): Z(Omega) = K - Omega^2 M + i Omega^2 G + the bearings, on the union pattern
 * of the FE matrices and the bearing-sensor couplings, factorised at each speed.
 *
 * KLU (the default): the pattern is ordered once in the plan (BTF and the natural order
 * of the chain, whose fill stays in its band); the first speed of a chunk
 * (unbalance_par.h) is factorised with partial pivoting, the next ones are refactorised
 * with the same pivots (klu_zl_refactor: no search, no allocation), and factorised anew
 * whenever the
 * reciprocal pivot growth of the refactorisation falls below a tenth of the last full
 * factorisation's or a pivot is zero. UMFPACK (umf = 1) is the former path, one numeric
 * factorisation per speed, kept as the benchmark's baseline and the tests' cross-check.
 * Internal to unbalance_resp.c.
 */
#ifndef UNBALANCE_SPARSE_H
#define UNBALANCE_SPARSE_H

#include <complex.h>
#include <stddef.h>

#include "amb_model.h"
#include "fe_assemble.h"

typedef struct unbalance_sparse unbalance_sparse;            /* pattern, values, ordering */
typedef struct unbalance_sparse_work unbalance_sparse_work;  /* one per thread */

/* The plan for model m with naxis bearing axes: bearing node, sensor node and direction
 * u (unit vector in x, y) of each axis; ax0 gives the values the ordering is made on. */
int unbalance_sparse_create(const fe_model *m, size_t naxis, const size_t *brg_node,
                            const size_t *sen_node, const double (*u)[2], const amb_axis *ax0,
                            int umf, unbalance_sparse **out);
unbalance_sparse *unbalance_sparse_free(unbalance_sparse *s);

int unbalance_sparse_work_create(const unbalance_sparse *s, unbalance_sparse_work **out);
unbalance_sparse_work *unbalance_sparse_work_free(unbalance_sparse_work *w);
/* The next solve factorises anew (KLU; nothing for UMFPACK, which always does). */
void unbalance_sparse_work_restart(unbalance_sparse_work *w);

/* Solve Z(om; ax) Y = B in place: Y holds ncol columns of n on entry (B) and on return.
 * AMB_OK, AMB_ESINGULAR, AMB_ENOMEM. */
int unbalance_sparse_solve(const unbalance_sparse *s, unbalance_sparse_work *w, double om,
                           const amb_axis *ax, double complex *Y, size_t ncol);

#endif
