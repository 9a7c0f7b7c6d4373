/* acq_csv_row.c - one CSV data row into numbers (see acq_csv_row.h). */
#include "acq_csv_row.h"

#include "acq_csv_fast.h"
#include "acq_num.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

static int is_blank(char ch, char sep)
{
    return ch == ' ' || (ch == '\t' && sep != '\t');
}

static int is_digit(char ch)
{
    return (unsigned char)(ch - '0') < 10;
}

/* Field k's first byte (blanks passed) in [ls, le). */
static const char *field_start(const char *ls, const char *le, char sep, size_t k)
{
    const char *p = ls;
    while (k > 0 && p < le) {
        if (*p == sep)
            k--;
        p++;
    }
    while (p < le && is_blank(*p, sep))
        p++;
    return p;
}

long acq_csv_row_col(const acq_csv_row *r, const char *ls, const char *le, size_t k)
{
    size_t f = k;
    if (r->skip)   /* channel k is the k-th field not skipped */
        for (f = 0; f < r->nfield; f++)
            if (!r->skip[f] && k-- == 0)
                break;
    return (long)(field_start(ls, le, r->sep, f) - ls) + 1;
}

int acq_csv_row_small_si(const double *to_si, size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (!(to_si[k] < 1e300))
            return 0;
    return 1;
}

size_t acq_csv_row_nfields(const char *ls, const char *le, char sep)
{
    size_t n = 1;
    for (const char *p = ls; p < le; p++)
        n += *p == sep;
    return n;
}

/* Describe a field that is not a number (first bytes, printable). */
static void show_field(const char *p, const char *le, char sep, char *out, size_t n)
{
    size_t k = 0;
    while (p < le && *p != sep && k + 1 < n && k < 24) {
        unsigned char ch = (unsigned char)*p++;
        out[k++] = (ch >= 0x20 && ch < 0x7f) ? (char)ch : '?';
    }
    out[k] = '\0';
}

static const char *chan_name(const acq_csv_row *r, size_t ch)
{
    return ch < r->nchan ? r->chan[ch].name : "";
}

/* The field at p (field f, channel ch) is not a number: say why. */
static int bad_number(const acq_csv_row *r, long line, const char *ls, const char *le,
                      const char *p, int rc, size_t f, size_t ch, amb_diag *d)
{
    long at = (long)(p - ls) + 1;
    const char *nm = chan_name(r, ch);
    if (p == le || *p == r->sep)
        return acq_diag_put(d, r->name, line, at, -1,
                            "empty field in column %zu ('%s'); expected a number", f + 1, nm);
    if (rc == ACQ_NUM_NONFINITE)
        return acq_diag_put(d, r->name, line, at, -1,
                            "NaN or Inf in column %zu ('%s'); expected a finite number", f + 1, nm);
    if (rc == ACQ_NUM_RANGE)
        return acq_diag_put(d, r->name, line, at, -1,
                            "number out of range in column %zu ('%s'); expected a finite number",
                            f + 1, nm);
    char txt[32];
    show_field(p, le, r->sep, txt, sizeof txt);
    return acq_diag_put(d, r->name, line, at, -1,
                        "'%s' in column %zu ('%s') is not a number; expected a number with "
                        "'%c' as decimal point", txt, f + 1, nm, r->dec);
}

/* What follows the number of field f at p is neither a separator nor the line's end. */
static int bad_after(const acq_csv_row *r, long line, const char *ls, const char *le,
                     const char *p, size_t f, amb_diag *d)
{
    long at = (long)(p - ls) + 1;
    int last = f + 1 == r->nfield;
    if (p == le)
        return acq_diag_put(d, r->name, line, at, -1,
                            "%zu fields; expected %zu (one per column of the header)", f + 1,
                            r->nfield);
    if (*p == r->sep)   /* only after the last field */
        return acq_diag_put(d, r->name, line, at, -1,
                            "%zu fields; expected %zu (one per column of the header)",
                            acq_csv_row_nfields(ls, le, r->sep), r->nfield);
    if (r->dec == '.' && *p == ',' && p + 1 < le && is_digit(p[1]))
        return acq_diag_put(d, r->name, line, at, -1,
                            "decimal comma in column %zu; expected '.' as decimal point", f + 1);
    if (r->dec == ',' && *p == '.' && p + 1 < le && is_digit(p[1]))
        return acq_diag_put(d, r->name, line, at, -1,
                            "decimal point in column %zu; expected ',' as decimal separator "
                            "(this file's fields are separated by '%c')", f + 1, r->sep);
    char txt[32];
    show_field(p, le, r->sep, txt, sizeof txt);
    if (last)
        return acq_diag_put(d, r->name, line, at, -1,
                            "'%s' after the last number; expected the end of the line", txt);
    return acq_diag_put(d, r->name, line, at, -1,
                        "'%s' after the number in column %zu; expected '%c' and the next field",
                        txt, f + 1, r->sep == '\t' ? 't' : r->sep);
}

static int parse_seq(const acq_csv_row *r, long line, const char *ls, const char *le,
                      double *dst, size_t stride, amb_diag *d)
{
    const char *p = ls;
    const char sep = r->sep, dec = r->dec;
    size_t ch = 0;
    for (size_t f = 0; f < r->nfield; f++) {
        if (r->skip && r->skip[f]) {   /* not a channel: up to the next separator */
            while (p < le && *p != sep)
                p++;
        } else {
            while (p < le && is_blank(*p, sep))
                p++;
            double v;
            const char *q, *fstart = p;
            int rc = acq_num_parse_padded(p, dec, &v, &q);   /* le + ACQ_NUM_PAD readable */
            if (rc != ACQ_NUM_OK)
                return bad_number(r, line, ls, le, p, rc, f, ch, d);
            p = q;
            while (p < le && is_blank(*p, sep))
                p++;
            double s = r->to_si[ch];
            v *= s;
            if (s > 1 && !(v - v == 0))   /* 1e308 Hz overflows in rad/s */
                return acq_diag_put(d, r->name, line, (long)(fstart - ls) + 1, -1,
                                    "number out of range in column %zu ('%s'); expected a "
                                    "finite number", f + 1, chan_name(r, ch));
            dst[ch * stride] = v;
            ch++;
        }
        if (f + 1 < r->nfield) {
            if (p < le && *p == sep) {
                p++;
                continue;
            }
            return bad_after(r, line, ls, le, p, f, d);
        }
    }
    if (p != le)
        return bad_after(r, line, ls, le, p, r->nfield - 1, d);
    return AMB_OK;
}

#ifdef __SSE2__
/* The byte offsets of the row's separators into at[] (16 bytes at a time: reads up to 15
 * bytes past le, within the pad). Returns their number, or max + 1 if there are more. */
static size_t find_seps(const char *ls, const char *le, char sep, unsigned *at, size_t max)
{
    const __m128i vs = _mm_set1_epi8(sep);
    size_t n = 0;
    for (const char *p = ls; p < le; p += 16) {
        __m128i c = _mm_loadu_si128((const __m128i *)(const void *)p);
        unsigned mask = (unsigned)_mm_movemask_epi8(_mm_cmpeq_epi8(c, vs));
        if (le - p < 16)
            mask &= (1u << (le - p)) - 1;
        while (mask) {
            if (n == max)
                return max + 1;
            at[n++] = (unsigned)(p - ls) + (unsigned)__builtin_ctz(mask);
            mask &= mask - 1;
        }
    }
    return n;
}

/* The rows as loggers write them (no blanks, no skipped fields, every field a number
 * that ends at its separator): the separators first, then each field on its own
 * (acq_csv_fast.h). 0 if the row is not such a row. */
static int parse_plain(const acq_csv_row *r, const char *ls, const char *le, double *dst,
                       size_t stride)
{
    unsigned at_[ACQ_CHAN_MAX + 2], *at = at_ + 1;   /* at[-1] + 1: field 0's start */
    size_t nf = r->nfield;
    at[-1] = (unsigned)-1;
    if (nf > ACQ_CHAN_MAX + 1 || r->skip || (size_t)(le - ls) > 0xffffffffu
        || find_seps(ls, le, r->sep, at, nf - 1) != nf - 1)
        return 0;
    at[nf - 1] = (unsigned)(le - ls);
    acq_csv_row plain = *r;
    plain.small_si = acq_csv_row_small_si(r->to_si, r->nchan);
    return acq_csv_fast_fields(&plain, ls, at, dst, stride);
}
#endif

int acq_csv_row_parse(const acq_csv_row *r, long line, const char *ls, const char *le,
                      double *dst, size_t stride, amb_diag *d)
{
#ifdef __SSE2__
    if (parse_plain(r, ls, le, dst, stride))
        return AMB_OK;
#endif
    return parse_seq(r, line, ls, le, dst, stride, d);
}
