/* acq_num_el.h - w * 10^q to the nearest double by the Eisel-Lemire method.
 *
 * For a decimal mantissa w of at most 19 digits (w < 10^19 < 2^64) and an exponent q,
 * w * 10^q = w * 5^q * 2^q: w (shifted to a full 64 bits) is multiplied by the top 64
 * (rarely 128) bits of 5^q scaled into [2^127, 2^128) (acq_num_pow5.h, generated at
 * build time by acquisition/gen/acq_num_pow5_gen.c), and the product's top 54 bits give
 * the correctly rounded mantissa unless the product is too close to a halfway point to
 * tell from the bits kept; then, and for results that are subnormal or overflow, it
 * declines and the caller takes its exact path (strtod). M. Eisel's idea as analysed by
 * D. Lemire, "Number parsing at a gigabyte per second", Software: Practice and
 * Experience 51 (2021) 1700-1727, in the form of his fast_float library. The results
 * equal strtod's bit for bit (tests/unit/test_acq_num.c, millions of numbers). */
#ifndef ACQ_NUM_EL_H
#define ACQ_NUM_EL_H

#include <stdint.h>

/* 1 and *v = (-1)^neg w 10^q correctly rounded (w != 0), or 0: not decided here. */
int acq_num_el(uint64_t w, long q, int neg, double *v);

#endif
