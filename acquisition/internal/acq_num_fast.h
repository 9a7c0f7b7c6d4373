/* acq_num_fast.h - the eight-digits-at-a-time number parser, inline for the CSV rows.
 *
 * acq_num_fast takes the numbers rig logs are made of: a sign, up to 7 integer and up
 * to 7 fraction digits, no exponent. Each group of digits is read as one 8-byte word and
 * summed in three multiplications (the SWAR sum of D. Lemire's fast_float,
 * parse_eight_digits_unrolled); the mantissa (< 10^14 < 2^53) and 10^k are exact
 * doubles, so the one division rounds correctly (Clinger): the result equals strtod's.
 * It reads the ACQ_NUM_PAD bytes from p whatever the number's length. Anything else it
 * leaves to acq_num_parse_dec (returns ACQ_NUM_SYNTAX, nothing stored).
 */
#ifndef ACQ_NUM_FAST_H
#define ACQ_NUM_FAST_H

#include <stdint.h>
#include <string.h>

#include "acq_num.h"

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
static inline uint64_t acq_num_load8(const char *p)
{
    uint64_t w;
    memcpy(&w, p, sizeof w);   /* byte 0 is the first character */
    return w;
}

/* The digit values of w's bytes in *x and the number of leading digit bytes (0..8). */
static inline unsigned acq_num_lead_digits(uint64_t w, uint64_t *x)
{
    uint64_t t = w ^ 0x3030303030303030ULL;   /* '0'..'9' -> 0..9 */
    uint64_t bad = (t & 0xF0F0F0F0F0F0F0F0ULL)
                 | (((t & 0x0F0F0F0F0F0F0F0FULL) + 0x0606060606060606ULL) & 0x1010101010101010ULL);
    *x = t;
    return bad ? (unsigned)__builtin_ctzll(bad) >> 3 : 8;
}

/* The number written by the first n (0..7) digit values in x: shifted to the top, the
 * bytes below are leading zeros; then pairs, quadruples, all eight. */
static inline uint64_t acq_num_digits_value(uint64_t x, unsigned n)
{
    x = (x << (56 - 8 * n)) << 8;
    x = x * 10 + (x >> 8);
    x = (((x & 0x000000FF000000FFULL) * (100 + (1000000ULL << 32)))
         + (((x >> 16) & 0x000000FF000000FFULL) * (1 + (10000ULL << 32)))) >> 32;
    return (uint32_t)x;
}

static inline int acq_num_fast(const char *p, char dec, double *v, const char **end)
{
    static const uint64_t u10[8] = { 1, 10, 100, 1000, 10000, 100000, 1000000, 10000000 };
    static const double d10[8] = { 1, 10, 100, 1000, 10000, 100000, 1000000, 10000000 };
    const char *s = p;
    int neg = *s == '-';
    s += neg | (*s == '+');
    uint64_t x;
    unsigned ni = acq_num_lead_digits(acq_num_load8(s), &x), nf = 0;
    if (ni == 8)
        return ACQ_NUM_SYNTAX;
    uint64_t m = acq_num_digits_value(x, ni);
    s += ni;
    if (*s == dec) {
        nf = acq_num_lead_digits(acq_num_load8(s + 1), &x);
        if (nf == 8)
            return ACQ_NUM_SYNTAX;
        m = m * u10[nf] + acq_num_digits_value(x, nf);
        s += 1 + nf;
    }
    if (ni + nf == 0 || (*s | 0x20) == 'e')
        return ACQ_NUM_SYNTAX;
    double r = (double)(int64_t)m / d10[nf];   /* m < 10^14: a signed conversion */
    *v = neg ? -r : r;
    *end = s;
    return ACQ_NUM_OK;
}
/* The number that is all of [p, e) (a CSV field between its separators): a sign or not,
 * then at most 8 bytes of digits with at most one dec among them, no exponent.
 * ACQ_NUM_OK, or ACQ_NUM_SYNTAX for anything else (longer numbers: the caller takes
 * acq_num_parse_padded). Reads the 9 bytes from p.
 *
 * Branch-light, in one 8-byte word: the digits become their values (xor '0') and are
 * shifted to the word's top, so the bytes below are zeros, leading zero digits; the
 * dec byte is found as the lowest zero byte of the word xor dec (exact for the lowest),
 * the digits below it move up one byte over it (a table of masks, none when there is no
 * dec); one test checks that every byte is a digit (values above 9 set the top bit when
 * 0x76 is added: a carry can only flag a good neighbour too, never hide a bad byte);
 * then the SWAR sum of eight digits in three multiplications (fast_float's
 * parse_eight_digits_unrolled) and one division of two exact doubles (< 10^8 and
 * 10^k, k <= 7), which rounds correctly (Clinger): strtod's result. */
static inline int acq_num_fast_field(const char *p, const char *e, char dec, double *v)
{
    /* by the dec's byte j (8: none): the divisor, the bytes kept, those that move up */
    static const double div[9] = { 1e7, 1e6, 1e5, 1e4, 1e3, 1e2, 1e1, 1, 1 };
    static const uint64_t keep[9] = { 0xFFFFFFFFFFFFFF00ULL, 0xFFFFFFFFFFFF0000ULL,
        0xFFFFFFFFFF000000ULL, 0xFFFFFFFF00000000ULL, 0xFFFFFF0000000000ULL,
        0xFFFF000000000000ULL, 0xFF00000000000000ULL, 0, ~0ULL };
    static const uint64_t move[9] = { 0, 0xFFULL, 0xFFFFULL, 0xFFFFFFULL, 0xFFFFFFFFULL,
        0xFFFFFFFFFFULL, 0xFFFFFFFFFFFFULL, 0xFFFFFFFFFFFFFFULL, 0 };
    const uint64_t ones = 0x0101010101010101ULL;
    int neg = *p == '-';
    const char *s = p + (neg | (*p == '+'));
    uint64_t len = (uint64_t)(e - s);   /* huge when e < s */
    if (len - 1 > 7)
        return ACQ_NUM_SYNTAX;          /* empty, or more than 8 bytes */
    uint64_t t = (acq_num_load8(s) ^ (ones * '0')) << (64 - 8 * len);
    uint64_t dm = t ^ (ones * (unsigned char)(dec ^ '0'));
    uint64_t z = (dm - ones) & ~dm & 0x8080808080808080ULL;
    unsigned j = z ? (unsigned)__builtin_ctzll(z) >> 3 : 8;
    t = (t & keep[j]) | ((t & move[j]) << 8);
    if ((((t + 0x7676767676767676ULL) | t) & 0x8080808080808080ULL) || len - (j < 8) == 0)
        return ACQ_NUM_SYNTAX;          /* a byte that is no digit, or only the dec */
    t = t * 10 + (t >> 8);
    t = (((t & 0x000000FF000000FFULL) * (100 + (1000000ULL << 32)))
         + (((t >> 16) & 0x000000FF000000FFULL) * (1 + (10000ULL << 32)))) >> 32;
    double r = (double)(int64_t)(uint32_t)t / div[j];
    *v = neg ? -r : r;
    return ACQ_NUM_OK;
}
#else
static inline int acq_num_fast_field(const char *p, const char *e, char dec, double *v)
{
    (void)p, (void)e, (void)dec, (void)v;
    return ACQ_NUM_SYNTAX;
}

static inline int acq_num_fast(const char *p, char dec, double *v, const char **end)
{
    (void)p, (void)dec, (void)v, (void)end;
    return ACQ_NUM_SYNTAX;   /* big-endian: acq_num_parse_dec does it all */
}
#endif
#endif
