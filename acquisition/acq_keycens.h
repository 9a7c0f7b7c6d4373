/* acq_keycens.h - polynomial fits of key edges, plain and interval-censored
 * (docs/signals.md, "Key edges and angle").
 *
 * A key sampled as a 0/5 V step is only known to lie in one sample interval: the
 * detector puts the edge half-way between the last low and the first high sample, and
 * the true edge lies within half a sample of that. Least squares on those mid-points
 * averages the quantisation errors, which only works where the edges' positions within
 * their sample intervals vary from edge to edge. Near a whole (or simple fractional)
 * number of samples per revolution they drift slowly or not at all, and the local
 * average of the error is then a bias that wanders over hundreds of revolutions.
 *
 * The censored fit uses what the samples say: edge i's true time lies in
 * [u_i - h, u_i + h]. With p the polynomial of revolution count against time and
 * delta_i = (y_i - p(u_i)) / p'(u_i) the model's time of revolution y_i minus u_i, it
 * first minimises the convex, piecewise quadratic
 *
 *     sum_i  max(|delta_i| - h, 0)^2 + lambda delta_i^2,     lambda = 1e-4,
 *
 * whose minimiser is (up to lambda) the point of the feasible set (every edge inside its
 * interval) nearest the least-squares fit: exact edges pin the curve where their
 * positions vary, and where they do not (an exactly commensurate speed) it stays at the
 * least-squares fit. A jittered key (edges outside their intervals) gives a
 * flat-bottomed, symmetric loss: still unbiased. Solved by Newton on the pieces (active
 * set: the edges outside their intervals), a few iterations. Where that point leaves
 * the edges inside their intervals it is moved to the feasible set's centre (below).
 *
 * The information left: where the edges' places within their samples (the time of each
 * edge on the least-squares straight line through the window, against its sample
 * interval: q_i in [0, 1), a point on a circle) leave a gap G, the curve can move by up
 * to G samples without any edge leaving its interval (found from 64 bins). The straight
 * line, not the censored cubic, which bends to pass the few edges that pin it (an edge
 * exactly on a sample, read a sample late) and so spreads the places of the others. Over a window whose speed sweeps through many sample phases G
 * is a few 1/64; at an exactly commensurate speed (a whole number of samples per
 * revolution, constant) every edge sits at the same place, G = 1: the samples cannot
 * tell where in the sample the edges are, and the mark is only known to a sample.
 */
#ifndef ACQ_KEYCENS_H
#define ACQ_KEYCENS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Weighted least squares y ~ sum_j c_j u^j, j <= deg (<= 3), by the normal equations (u
 * scaled to a few tens at most); w NULL: all weights 1. *h00: [(X'WX)^-1]_00 (the
 * leverage of a point at u = 0 for unit weights). 0, or -1 if singular. */
int acq_keycens_polyfit(const double *u, const double *y, const double *w, size_t m,
                        int deg, double c[4], double *h00);

/* The same fit from the moments of acq_polysum (S[7], b[4], unit weights as there): the
 * same numbers as acq_keycens_polyfit of those points. 0, or -1 if singular. */
int acq_keycens_solve(const double S[7], const double b[4], int deg, double c[4],
                      double *h00);

/* The leverage x' A^-1 x of a point at u = x in the fit of moments S (A_rs = S[r + s]),
 * degree deg: the share of that point's own value in the fit's value there. NaN if A is
 * singular. */
double acq_keycens_leverage(const double S[7], int deg, double x);
/* The same in two steps, for many x of one fit: the Cholesky factor of A (0, or -1 if A
 * is singular), then the leverage at x from it (the same numbers). */
int acq_keycens_chol(const double S[7], int deg, double L[4][4]);
double acq_keycens_leverage_chol(const double L[4][4], int deg, double x);

/* The censored fit above of the m edges (u_i, y_i), intervals u_i +- h (h > 0), degree
 * deg; c holds the least-squares fit on entry and the censored one on return. Where the
 * edges are consistent with exact ones (the loss's minimum leaves none of them more
 * than 2 % of h outside its interval), the result is the analytic centre of the
 * feasible set with the intervals widened by 2 % (the minimum of the log barrier
 * -sum log(H - delta_i) + log(H + delta_i), H = 1.02 h): a point in the middle of all
 * the curves the samples allow, not one on its edge, found until the mark's time (the
 * root next to u = 0) is known to 1e-4 sample (a bound from the barrier's
 * self-concordance on the last Newton step). start: NULL, or a guess in the same
 * coordinates (the last mark's result moved to this one: fewer iterations, the same
 * result). line: NULL, or the least-squares straight line of these edges (c0, c1; the
 * caller may have it from its own fit's moments). *shift: G 2 h (u units), the gap above: the time the curve may move by
 * without an edge leaving its interval. work: 4 m doubles. 0, or -1 if the fit failed (c unchanged). */
int acq_keycens_fit(const double *u, const double *y, size_t m, int deg, double h,
                    const double *start, const double *line, double c[4], double *shift,
                    double *work);

#ifdef __cplusplus
}
#endif
#endif
