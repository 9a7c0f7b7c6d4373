/* ic_matrix.h - influence coefficients: the matrix beta of a balancing problem.
 *
 * Rows are measurement points: speeds x sensors, row = speed * nsensor + sensor, with the
 * x and y sensors of a station as separate rows. Columns are balancing planes. Entry
 * (i, j) is the synchronous vibration at row i per unit mass at plane j (thesis eq. E.6):
 * SI inside, m/kg, complex in the docs/conventions.md convention (x ~ Re{X e^{i theta}}; a mass m at
 * angle alpha is W = m e^{i alpha}). The balancing stage needs nothing but these arrays.
 */
#ifndef IC_MATRIX_H
#define IC_MATRIX_H

#include <complex.h>
#include <stddef.h>

#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ic_matrix {
    size_t nrow;          /* measurement rows (speeds x sensors) */
    size_t nplane;        /* balancing planes (columns) */
    double complex *a;    /* m/kg, column-major, nrow*nplane: a[j*nrow + i] */
} ic_matrix;

/* A zeroed nrow x nplane matrix (either may be 0). AMB_OK or AMB_ENOMEM. */
int ic_matrix_create(size_t nrow, size_t nplane, ic_matrix **out);
ic_matrix *ic_matrix_free(ic_matrix *m);            /* NULL allowed; returns NULL */

/* Influence coefficients from a reference run and one trial run per plane (thesis eqs.
 * E.9-E.11): beta_j = (vtrial_j - vref) / wtrial_j.
 *   vref    nrow, m: vibration of the reference (original) run
 *   vtrial  nrow*nplane column-major, m: column j is the run with trial mass j alone
 *   wtrial  nplane, kg: trial masses, W = m e^{i alpha}
 * A zero trial mass is AMB_EINPUT (diag names the plane, 1-based, in `what`). */
int ic_matrix_from_runs(size_t nrow, size_t nplane, const double complex *vref,
                        const double complex *vtrial, const double complex *wtrial,
                        ic_matrix **out, amb_diag *diag);

/* A copy with row i multiplied by w[i] (w NULL: a plain copy). */
int ic_matrix_weighted(const ic_matrix *m, const double *w, ic_matrix **out);

/* The columns j with keep[j] != 0, in order. */
int ic_matrix_select(const ic_matrix *m, const int *keep, ic_matrix **out);

/* 2-norm condition number sigma_max / sigma_min over min(nrow, nplane) singular values
 * (LAPACK zgesvd). INFINITY when sigma_min is 0 or the matrix has more planes than rows;
 * 0 for an empty matrix. AMB_OK, AMB_ENOMEM or AMB_ESINGULAR (SVD did not converge). */
int ic_matrix_cond(const ic_matrix *m, double *cond);

/* Euclidean norm of column j, m/kg (scaled to avoid overflow). */
double ic_matrix_col_norm(const ic_matrix *m, size_t j);

#ifdef __cplusplus
}
#endif
#endif
