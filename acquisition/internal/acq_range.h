/* acq_range.h - a channel's range widened by a block of samples, at memory speed.
 *
 * [*lo, *hi] grows to hold x[0..n-1] as the plain loop
 *     lo = x_i < lo ? x_i : lo,   hi = x_i > hi ? x_i : hi
 * over four running pairs (samples i % 4; the last n % 4 in the first pair; the pairs
 * then merged in order) leaves it, bit for bit: NaN samples are left out (a comparison
 * with NaN is false), and of equal extremes the first in that order is kept, which
 * matters only for a zero: -0 and +0 compare equal. The fast forms (SSE2 on any x86-64,
 * AVX2 where the CPU has it, chosen at run time) take the extremes 8 or 16 at a time in
 * any order; an extreme that is not zero has one bit pattern, and a zero extreme that
 * is new to the range is looked up in the plain loop's order (the first zero of the
 * first pair that has one).
 */
#ifndef ACQ_RANGE_H
#define ACQ_RANGE_H

#include <stddef.h>

enum { ACQ_RANGE_PLAIN, ACQ_RANGE_SSE2, ACQ_RANGE_AVX2 };

/* Widen [*lo, *hi] to hold x[0..n-1] (start from INFINITY, -INFINITY). */
void acq_range_widen(const double *x, size_t n, double *lo, double *hi);
/* The same in a given form, for the tests; -1 (nothing done) if this build or CPU has
 * not got it, else 0. */
int acq_range_widen_form(int form, const double *x, size_t n, double *lo, double *hi);

#endif
