/* acq_num.h - decimal text to double, fast and correctly rounded.
 *
 * Text readers parse millions of numbers a second; strtod is too slow for that. The
 * Clinger fast path covers almost every number a rig log holds: a decimal mantissa m
 * of at most 19 digits with m <= 2^53 and a decimal exponent |e| <= 22 is exact as
 * m * 10^e (or m / 10^-e), because m and 10^e are both exact doubles and one IEEE
 * multiplication or division rounds correctly (W. D. Clinger, "How to read floating
 * point numbers accurately", PLDI 1990). The other numbers of up to 19 significant digits
 * (17-digit printings, exponents out to the ends of the double range) take the
 * Eisel-Lemire step (acq_num_el.h: one 64 x 64-bit product with a 128-bit power of five,
 * rarely two), which decides all but the subnormal, overflowing and a vanishing share of
 * near-halfway cases exactly. What is left goes to strtod, which rounds correctly too, so
 * every result equals strtod's. Numbers longer than 1024 bytes are refused
 * (ACQ_NUM_SYNTAX). The CSV rows use the padded forms of acq_num_fast.h and
 * acq_num_parse_padded, which read the digits eight at a time.
 */
#ifndef ACQ_NUM_H
#define ACQ_NUM_H

#ifdef __cplusplus
extern "C" {
#endif

enum {
    ACQ_NUM_OK = 0,
    ACQ_NUM_SYNTAX = -1,   /* no number here */
    ACQ_NUM_NONFINITE = -2,/* nan, inf, infinity (any case, signed) */
    ACQ_NUM_RANGE = -3     /* overflows a double */
};

/* Parse the number at p (not past e): [+-] digits [. digits] [(e|E) [+-] digits], or
 * [+-] . digits ...; no leading blanks, no hex, no locale. On ACQ_NUM_OK stores the
 * value in *v and the first byte after the number in *end. A value that underflows
 * becomes the nearest subnormal or zero, as with strtod. */
int acq_num_parse(const char *p, const char *e, double *v, const char **end);
/* The same for text that is followed by a byte that cannot continue a number (a
 * separator, '\n', '\r', NUL, ...), so no end is needed: the CSV reader's fast path. */
int acq_num_parse_term(const char *p, double *v, const char **end);
/* The same with dec as the decimal separator ('.' or ','; '.' is then not one). */
int acq_num_parse_dec(const char *p, char dec, double *v, const char **end);

/* The same, faster: reads the ACQ_NUM_PAD bytes from p whatever the number's length
 * (so they must be readable), and takes up to 7 integer and 7 fraction digits without
 * an exponent eight bytes at a time (acq_num_fast.h), then numbers of up to 19
 * significant digits with or without an exponent eight digits at a time (Clinger or
 * Eisel-Lemire); the others go to acq_num_parse_dec. */
#define ACQ_NUM_PAD 24
int acq_num_parse_padded(const char *p, char dec, double *v, const char **end);

#ifdef __cplusplus
}
#endif
#endif
