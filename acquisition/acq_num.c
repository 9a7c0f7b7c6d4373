/* acq_num.c - eight digits at a time, Clinger's fast path, Eisel-Lemire, a strtod fallback
 * (acq_num.h). */
#include "acq_num.h"
#include "acq_num_el.h"
#include "acq_num_fast.h"

#include <errno.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* 10^0 .. 10^22 are exact in binary64. */
static const double p10[23] = {
    1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

#define TWO53 9007199254740992ULL
#define NUM_TEXT_MAX 1024   /* longest token handed to strtod */

static int is_digit(char c)
{
    return (unsigned char)(c - '0') < 10;
}

static int lower(char c)
{
    return (c >= 'A' && c <= 'Z') ? c + 32 : c;
}

/* "nan", "inf", "infinity" at p (after the sign)? Returns its length or 0. */
static size_t nonfinite_word(const char *p, const char *e)
{
    static const char *const words[] = { "infinity", "inf", "nan" };
    for (int w = 0; w < 3; w++) {
        size_t n = strlen(words[w]), i = 0;
        if ((size_t)(e - p) < n)
            continue;
        while (i < n && lower(p[i]) == words[w][i])
            i++;
        if (i == n)
            return n;
    }
    return 0;
}

static int slow_path(const char *p, const char *q, char dec, double *v)
{
    char buf[NUM_TEXT_MAX + 1];
    size_t n = (size_t)(q - p);
    if (n > NUM_TEXT_MAX)
        return ACQ_NUM_SYNTAX;
    memcpy(buf, p, n);
    buf[n] = '\0';
    if (dec != '.') {   /* strtod (C locale) wants '.' */
        char *c = memchr(buf, dec, n);
        if (c)
            *c = '.';
    }
    errno = 0;
    char *end;
    double x = strtod(buf, &end);
    if (end != buf + n)
        return ACQ_NUM_SYNTAX;
    if (errno == ERANGE && (x > 1.0 || x < -1.0))
        return ACQ_NUM_RANGE;
    *v = x;
    return ACQ_NUM_OK;
}

int acq_num_parse_dec(const char *p, char dec, double *v, const char **end)
{
    const char *s = p;
    int neg = 0;
    if (*s == '+' || *s == '-')
        neg = *s++ == '-';
    uint64_t m = 0;   /* exact while there are at most 19 significant digits */
    long nsig = 0;    /* digits from the first nonzero one on */
    const char *d0 = s;
    while (is_digit(*s)) {
        nsig += m != 0 || *s != '0';
        m = m * 10 + (uint64_t)(*s++ - '0');
    }
    long nint = (long)(s - d0), nfrac = 0;
    if (*s == dec) {
        const char *f0 = ++s;
        while (is_digit(*s)) {
            nsig += m != 0 || *s != '0';
            m = m * 10 + (uint64_t)(*s++ - '0');
        }
        nfrac = (long)(s - f0);
    }
    if (nint + nfrac == 0) {
        if (s == d0 && nonfinite_word(s, s + 9))   /* stops at the terminator */
            return ACQ_NUM_NONFINITE;
        return ACQ_NUM_SYNTAX;
    }
    long exp10 = -nfrac;
    if (*s == 'e' || *s == 'E') {
        const char *t = s + 1;
        int eneg = 0;
        if (*t == '+' || *t == '-')
            eneg = *t++ == '-';
        if (!is_digit(*t))
            return ACQ_NUM_SYNTAX;   /* "1e" or "1e+": not a number */
        long x = 0;
        while (is_digit(*t)) {
            if (x < 100000)
                x = x * 10 + (*t - '0');
            t++;
        }
        exp10 += eneg ? -x : x;
        s = t;
    }
    *end = s;
    if (nsig <= 19) {
        if (m <= TWO53 && exp10 >= -22 && exp10 <= 22) {
            double x = (double)m;   /* exact; then one correctly rounded operation */
            x = exp10 < 0 ? x / p10[-exp10] : x * p10[exp10];
            *v = neg ? -x : x;
            return ACQ_NUM_OK;
        }
        if (m == 0) {
            *v = neg ? -0.0 : 0.0;
            return ACQ_NUM_OK;
        }
        if (acq_num_el(m, exp10, neg, v))   /* Eisel-Lemire; undecided: strtod */
            return ACQ_NUM_OK;
    }
    return slow_path(p, s, dec, v);
}

int acq_num_parse_term(const char *p, double *v, const char **end)
{
    return acq_num_parse_dec(p, '.', v, end);
}

/* The bounded form: the text goes through a terminated copy (numbers are short). */
int acq_num_parse(const char *p, const char *e, double *v, const char **end)
{
    char buf[NUM_TEXT_MAX + 2];
    size_t n = (size_t)(e - p);
    if (n > NUM_TEXT_MAX + 1)
        n = NUM_TEXT_MAX + 1;
    memcpy(buf, p, n);
    buf[n] = '\0';
    const char *q;
    int rc = acq_num_parse_term(buf, v, &q);
    if (rc == ACQ_NUM_OK) {
        if ((size_t)(q - buf) > NUM_TEXT_MAX)
            return ACQ_NUM_SYNTAX;   /* a number longer than any log holds */
        *end = p + (q - buf);
    }
    return rc;
}

#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
/* Digits from s into *m (its value so far), eight at a time (the pad makes the loads
 * safe): the count in *nd, the first byte after them returned. *nsig counts the digits
 * once *m is nonzero (it stops counting sensibly past 19, which the caller refuses). */
static const char *digits8(const char *s, uint64_t *m, long *nd, long *nsig)
{
    static const uint64_t u10[9] = { 1, 10, 100, 1000, 10000, 100000, 1000000, 10000000,
                                     100000000 };
    while (*m == 0 && *s == '0') {   /* leading zeros are no significant digits */
        s++;
        ++*nd;
    }
    for (;;) {
        uint64_t x;
        unsigned k = acq_num_lead_digits(acq_num_load8(s), &x);
        uint64_t val = k == 8 ? acq_num_digits_value(x, 7) * 10 + (x >> 56)
                              : acq_num_digits_value(x, k);
        *m = *m * u10[k] + val;
        *nd += k;
        *nsig += k;
        s += k;
        if (k < 8 || *nsig > 19)
            return s;
    }
}

/* Numbers of up to 19 significant digits with an exponent or more than 7 fraction
 * digits (what %.17g and repr() print): digits eight at a time, then Clinger's fast path
 * or Eisel-Lemire. ACQ_NUM_SYNTAX for anything else (acq_num_parse_dec decides it). */
static int parse_long(const char *p, char dec, double *v, const char **end)
{
    const char *s = p;
    int neg = *s == '-';
    s += neg | (*s == '+');
    uint64_t m = 0;
    long nint = 0, nfrac = 0, nsig = 0;
    s = digits8(s, &m, &nint, &nsig);
    if (*s == dec && nsig <= 19)
        s = digits8(s + 1, &m, &nfrac, &nsig);
    if (nint + nfrac == 0 || nsig > 19)
        return ACQ_NUM_SYNTAX;
    long exp10 = -nfrac;
    if ((*s | 0x20) == 'e') {
        const char *t = s + 1;
        int eneg = *t == '-';
        t += eneg | (*t == '+');
        if (!is_digit(*t))
            return ACQ_NUM_SYNTAX;
        long x = 0;
        for (; is_digit(*t); t++)
            if (x < 100000)
                x = x * 10 + (*t - '0');
        exp10 += eneg ? -x : x;
        s = t;
    }
    if (m == 0)
        *v = neg ? -0.0 : 0.0;
    else if (m <= TWO53 && exp10 >= -22 && exp10 <= 22) {
        double x = (double)m;   /* exact; then one correctly rounded operation */
        x = exp10 < 0 ? x / p10[-exp10] : x * p10[exp10];
        *v = neg ? -x : x;
    } else if (!acq_num_el(m, exp10, neg, v))
        return ACQ_NUM_SYNTAX;
    *end = s;
    return ACQ_NUM_OK;
}
#endif

int acq_num_parse_padded(const char *p, char dec, double *v, const char **end)
{
    int rc = acq_num_fast(p, dec, v, end);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    if (rc != ACQ_NUM_OK)
        rc = parse_long(p, dec, v, end);
#endif
    return rc == ACQ_NUM_OK ? rc : acq_num_parse_dec(p, dec, v, end);
}
