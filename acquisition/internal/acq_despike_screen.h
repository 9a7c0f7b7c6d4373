/* acq_despike_screen.h - the despiker's chunk screen (acq_despike.h) at memory speed.
 *
 * A chunk of m residuals r_j = x_j - p_j (acq_despike.h: the cubic prediction from the
 * four neighbours) is examined if max|r| > ACQ_DESPIKE_SCREEN mean|r|, the mean being
 * the sum |r_0| + |r_1| + ... added in that order, divided by m. The screen computes the
 * residuals 4, 8 or 16 at a time (SSE2 on any x86-64, AVX2 or AVX-512F where the CPU has
 * it, chosen at run time) with the very operations of the scalar formula and no fused
 * multiply-add, so every |r_j| is the scalar one bit for bit; only the sum is added in
 * another order. Its rounding
 * differs from the ordered sum's by less than 2 (m - 1) 2^-53 of the sum (all terms are
 * >= 0), far inside the 1e-9 the screen keeps as a margin: a chunk whose max|r| is that
 * close to the threshold (or whose sum is not a normal, finite number: NaN, inf,
 * underflow) is decided again with the ordered sum. The decision is the ordered sum's
 * in every case; a NaN residual (a NaN sample) makes the sum NaN and passes the chunk,
 * as before.
 */
#ifndef ACQ_DESPIKE_SCREEN_H
#define ACQ_DESPIKE_SCREEN_H

#include <stddef.h>

/* The forms, for the tests: each gives the same answer where the CPU runs it. */
enum { ACQ_DESPIKE_SCREEN_PLAIN, ACQ_DESPIKE_SCREEN_SSE2, ACQ_DESPIKE_SCREEN_AVX2,
       ACQ_DESPIKE_SCREEN_AVX512 };

/* 1 if the chunk of residuals at x[0..m-1] is to be examined (x[-2] .. x[m+1] exist),
 * else 0; *mx gets max|r| (NaN residuals left out). m >= 1, at most 2^20. */
int acq_despike_screen(const double *x, size_t m, double *mx);
/* The same with a given form; -1 if this build or CPU has not got it. */
int acq_despike_screen_form(int form, const double *x, size_t m, double *mx);

#endif
