/* acq_polysum.h - the sums of a least-squares polynomial fit's normal equations, fast.
 *
 * For points (u_i, y_i) with weights w_i (1 when w is NULL) and nc = 1..4 coefficients:
 *
 *     S[j] = sum_i w_i u_i^j   (j = 0 .. 2 nc - 2),   b[r] = sum_i w_i u_i^r y_i   (r < nc),
 *
 * so that the normal matrix is A[r][s] = S[r + s]. The powers are formed as w, w u,
 * (w u) u, ... and every sum is taken in the order of i, so the results are the same to
 * the bit as the plain loop that accumulates A[r][s] += w u^(r+s) entry by entry (which
 * sums the same numbers in the same order): only faster, the sums held in registers
 * and the degree fixed in each loop (test_acq_polysum.c compares the two). The key
 * fit (acq_keyfit.c) forms its normal equations with it. */
#ifndef ACQ_POLYSUM_H
#define ACQ_POLYSUM_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* S[0 .. 2 nc - 2] and b[0 .. nc - 1] as above (the other entries of S[7] and b[4] set
 * to 0); nc outside 1..4 is taken as 4 at most and 1 at least. */
void acq_polysum(const double *u, const double *y, const double *w, size_t m, int nc,
                 double S[7], double b[4]);

/* The cubic's sums (nc = 4) with unit weights, summed in four fixed lanes (point i in
 * lane i mod 4, the lanes added as (0 + 1) + (2 + 3); u^4.. formed as u^3 u, u^3 u^2,
 * u^3 u^3): not the bits of acq_polysum, but the same bits in both of its forms, AVX
 * (four points a vector instruction; avx > 0, or < 0 where the CPU has it) and SSE2
 * (avx 0). The key fit's full windows (acq_keyfit.c), a third of the instructions. */
void acq_polysum_lanes(const double *u, const double *y, size_t m, double S[7], double b[4],
                       int avx);

#ifdef __cplusplus
}
#endif
#endif
