/* acq_keyfit_chi.h - the key fit's window test (acq_keyfit.h, the chi-square test on a
 * window's residuals) decided from the least-squares fit's moments where it can be.
 *
 * The test compares s^2 = sum_i r_i^2 / dof, r_i = (y_i - p(u_i)) P / d_i the residual of
 * edge i in time at its own speed (d_i = p'(u_i), or c1 where that is not > 0), with a
 * threshold. The sum of the squared residuals in revolutions follows from the moments of
 * the fit without a pass over the edges, sum (y - p)^2 = yy - 2 c'b + c'Sc, and p' is a
 * quadratic whose least and largest values over the window's span bound the d_i: so s^2
 * lies in a range found in a few dozen operations. Where the whole range lies on one side
 * of the threshold (with a margin for the rounding of the moments' sums, bounded from
 * the same moments) the test is decided; else the caller sums the residuals edge by edge
 * as before. The decision is the same as the edge-by-edge sum's in both cases. */
#ifndef ACQ_KEYFIT_CHI_H
#define ACQ_KEYFIT_CHI_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bounds on s^2 (s^2, in *lo and *hi) for the fit c (degree deg, 1..3) of m edges whose
 * moments are S (sum u^j, j <= 2 deg), b (sum y u^r, r <= deg), yy (sum y^2), with u in
 * [ulo, uhi] (periods of P s) and dof = m - deg - 1 > 0. 0, or -1 if there is no bound
 * (p' not > 0 over the span, or numbers that are not finite). */
int acq_keyfit_chi_bounds(const double S[7], const double b[4], double yy, size_t m, int deg,
                          const double c[4], double ulo, double uhi, double P, double *lo,
                          double *hi);

#ifdef __cplusplus
}
#endif
#endif
