/* fe_assemble.h - the global FE matrices of a rotor: mass M, gyroscopic G, stiffness K.
 *
 *   fe_model *m = NULL;
 *   rc = fe_model_create(desc, &m);      shaft elements + rigid disks, sparse
 *   ... m->p, m->i, m->kx ...            one CSC pattern shared by M, G and K
 *   m = fe_model_free(m);
 *
 * The equation of the free rotor spinning at Omega (rad/s) is
 *     M q'' + (C + Omega G) q' + K q = f,
 * q the 4*nnode DOFs of rotor_desc.h (node i: x, y, phi_x, phi_y at 4i..4i+3).
 * Damping C is not part of the model (fe_damping.h).  The elements are added straight
 * into the chain's block-tridiagonal pattern (explicit zeros kept; the sums a triplet
 * list gives, to the bit), so that the three matrices share one pattern: a combination
 * such as K - w^2 M + i w^2 G is a loop over the value arrays.
 *
 * The model borrows desc: it must outlive the model (the AMB, sensor and damping data are
 * read from it by the later stages).
 */
#ifndef FE_ASSEMBLE_H
#define FE_ASSEMBLE_H

#include <stddef.h>

#include "amb_base.h"
#include "rotor_desc.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef long fe_idx;            /* = SuiteSparse_long on LP64 */

typedef struct fe_model {
    const rotor_desc *desc;     /* borrowed */
    size_t nnode;               /* nelem + 1 */
    size_t ndof;                /* 4 nnode */
    size_t nnz;                 /* entries of the shared pattern */
    fe_idx *p;                  /* ndof + 1 column pointers */
    fe_idx *i;                  /* nnz row indices, sorted within each column */
    double *mx;                 /* nnz, M values, kg (kg m, kg m^2) */
    double *gx;                 /* nnz, G values, kg m^2 per (rad/s) */
    double *kx;                 /* nnz, K values, N/m (N, N m) */
} fe_model;

/* Assemble.  AMB_OK; AMB_EINPUT (bad element or a disk/AMB/sensor node out of range:
 * the diag, if given, says which); AMB_ENOMEM. */
int fe_model_create(const rotor_desc *desc, fe_model **out, amb_diag *diag);
fe_model *fe_model_free(fe_model *m);    /* NULL allowed; returns NULL */

/* Dense n x n column-major copy of one of the matrices: which = 'M', 'G' or 'K'. */
void fe_model_dense(const fe_model *m, char which, double *out);

/* y = A x for A = 'M', 'G' or 'K' (y overwritten). */
void fe_model_mult(const fe_model *m, char which, const double *x, double *y);

/* Position of entry (row, col) in the pattern, or -1 if it is not stored. */
long fe_model_find(const fe_model *m, size_t row, size_t col);

#ifdef __cplusplus
}
#endif
#endif
