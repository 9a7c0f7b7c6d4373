/* eig_sym.h - the lowest eigenpairs of K x = lambda M x, M symmetric positive definite,
 * K symmetric (positive semi-definite: free-free rotors have lambda = 0 rigid modes).
 *
 * Dense: LAPACK dsygvd, all pairs, then the lowest nwant are kept.
 * Sparse: ARPACK dsaupd/dseupd in shift-invert mode 3, OP = (K - sigma M)^-1 M, the
 * factorisation of K - sigma M by CHOLMOD (supernodal Cholesky, fill-reducing order), so
 * time and memory grow linearly with the size of a banded FE model.  sigma < 0 keeps
 * K - sigma M positive definite when K is singular.
 *
 * Eigenvectors are M-orthonormal (x_i^T M x_j = delta_ij); eigenvalues ascending.
 */
#ifndef EIG_SYM_H
#define EIG_SYM_H

#include <stddef.h>

#include "fe_assemble.h"

#ifdef __cplusplus
extern "C" {
#endif

/* K, M: n x n column-major (not changed).  lambda: nwant; vec: n x nwant or NULL.
 * AMB_OK, AMB_ENOMEM, AMB_ESINGULAR (M not positive definite / no convergence),
 * AMB_EINPUT (nwant > n). */
int eig_sym_dense(size_t n, const double *K, const double *M, size_t nwant,
                  double *lambda, double *vec);

/* Sparse CSC with one pattern (p, i) for both matrices and values kx, mx (fe_model).
 * sigma: shift (e.g. -1 rad^2/s^2 for a free rotor); nwant < n.  Statistics out:
 * *iters the Arnoldi restarts, *nops the operator applications (may be NULL). */
int eig_sym_sparse(size_t n, const fe_idx *p, const fe_idx *i, const double *kx,
                   const double *mx, double sigma, size_t nwant, double *lambda,
                   double *vec, int *iters, int *nops);

/* The shift-invert operator of a solver: solve y = (K - sigma M)^-1 b (b, y: n; AMB_OK,
 * AMB_ENOMEM or AMB_ESINGULAR) and y = M x. */
typedef struct eig_sym_op {
    int (*solve)(void *ctx, const double *b, double *y);
    void (*mass)(void *ctx, const double *x, double *y);
    void *ctx;
} eig_sym_op;

/* The ARPACK driver under eig_sym_sparse (and eig_plane.h): nwant < n lowest pairs with
 * any factorisation of K - sigma M, ncv = max(2 nwant + 1, 20) Lanczos vectors, tolerance
 * 1e-13, a fixed start vector.  Outputs as eig_sym_sparse. */
int eig_sym_arpack(size_t n, const eig_sym_op *op, double sigma, size_t nwant, double *lambda,
                   double *vec, int *iters, int *nops);

#ifdef __cplusplus
}
#endif
#endif
