/* critspeed_smooth.h - the peak finder's local quadratic smoothing (critspeed.c): at every
 * point j of a segment sorted by speed, the least-squares quadratic in d = (w - w_j) / hw
 * through the points within hw of w_j (at least 5, taken nearest first), evaluated at
 * d = 0 (a Savitzky-Golay filter for uneven speed steps).
 *
 * critspeed_smooth_direct fits every window on its own, O(n x points per window): the
 * definition. critspeed_smooth gives the same values in O(n): the windows' bounds move by
 * two pointers, and the sums of d^e (e = 0..4) and y d^e (e = 0..2) are running sums of
 * v = (w - c) / hw about an anchor speed c, shifted to w_j by the binomial expansion; the
 * anchor moves to w_j (and the sums are taken afresh) whenever w_j - c exceeds hw, so
 * |v| <= 2 and |d - v| <= 1 and the shift loses at most about two digits. Windows of
 * fewer than 5 points within hw, and windows whose normal equations the running sums
 * find near-singular, are fitted directly. The two agree within 1e-12 of the segment's
 * largest |y|, measured 1e-14 (tests/unit/test_critspeed_smooth.c: the identification
 * bench's kind of data, uneven and duplicate speeds, gaps, high speeds). */
#ifndef CRITSPEED_SMOOTH_H
#define CRITSPEED_SMOOTH_H

#include <stddef.h>

/* y = c0 + c1 d + c2 d^2 by least squares through (d_k, y_k), k < n; 0 if the normal
 * equations are singular (then c is not set). */
int critspeed_smooth_quad(const double *d, const double *y, size_t n, double c[3]);

/* The smoothed a of the sorted speeds w[0..m-1] (m >= 1) into as; *npts (may be NULL):
 * the sum over j of the points in j's window. tmp: 2 x (largest window) doubles, at most
 * 2 m (direct) / 2 x 5 (fast). */
void critspeed_smooth_direct(const double *w, const double *a, size_t m, double hw,
                             double *tmp, double *as, double *npts);
void critspeed_smooth(const double *w, const double *a, size_t m, double hw, double *tmp,
                      double *as, double *npts);

#endif
