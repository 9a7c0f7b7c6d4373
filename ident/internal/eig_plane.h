/* eig_plane.h - the lowest eigenpairs of a rotor's K x = lambda M x at zero speed from one
 * bending plane.
 *
 * Without gyroscopic coupling the rotor's two bending planes are uncoupled: M and K of
 * fe_assemble.h couple no DOF of the x-z plane (x, phi_y) with one of the y-z plane
 * (y, phi_x), and for an axisymmetric rotor (shaft elements and disks, an isotropic
 * stiffness on the bearings) the two planes' matrices are equal, the y-z plane's in the
 * coordinates (y, -phi_x).  Every eigenvalue is then a double one whose eigenspace is
 * spanned by one plane's eigenvector placed in either plane.  So one plane's problem is
 * solved, half the size and a quarter of the Lanczos work of the whole: its matrices are
 * banded (2 DOFs a node, half-bandwidth 3), K - sigma M is factorised by LAPACK's banded
 * Cholesky (dpbtrf, O(n)) and the eigenpairs found by the ARPACK driver of eig_sym.h.
 *
 * eig_plane_solve checks the structure on the values given (cross-plane entries exactly
 * zero, the planes equal to the bit, a chain of 4-DOF nodes) and falls back to
 * eig_sym_sparse (the whole model, CHOLMOD) when it does not hold.  The pairs come out
 * as (x-z plane member, y-z plane member) of each eigenvalue, ascending; with an odd
 * nwant the last pair's y-z member is left out.  Eigenvectors M-orthonormal as in
 * eig_sym.h.
 */
#ifndef EIG_PLANE_H
#define EIG_PLANE_H

#include <stddef.h>

#include "fe_assemble.h"

/* Lowest nwant (< ndof) pairs of (kx, m->mx) on m's pattern (kx: K's values, possibly
 * with bearing springs added).  sigma: shift (< 0 for a free rotor).  *plane (NULL
 * allowed): 1 if the one-plane path was taken, 0 if the whole model was solved.  AMB_OK,
 * AMB_ENOMEM, AMB_ESINGULAR, AMB_EINPUT as eig_sym_sparse. */
int eig_plane_solve(const fe_model *m, const double *kx, double sigma, size_t nwant,
                    double *lambda, double *vec, int *plane);

/* 1 if (kx, m->mx) has the structure of the one-plane path (the check above). */
int eig_plane_applies(const fe_model *m, const double *kx);

#endif
