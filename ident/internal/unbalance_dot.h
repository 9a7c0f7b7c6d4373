/* unbalance_dot.h - the sparse path's damping readouts psi^T y (unbalance_resp.c): nrow
 * real rows against one complex vector, four rows a pass over y. */
#ifndef UNBALANCE_DOT_H
#define UNBALANCE_DOT_H

#include <complex.h>
#include <stddef.h>

/* out[k] = sum_r a[k n + r] y[r], k < nrow (a: nrow rows of n, row-major). */
void unbalance_dot_rows(const double *a, size_t nrow, size_t n, const double complex *y,
                        double complex *out);

#endif
