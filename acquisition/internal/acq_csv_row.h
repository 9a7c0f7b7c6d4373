/* acq_csv_row.h - one data row of a CSV rig log into numbers (the reader's inner loop).
 *
 * A row is nfield fields separated by sep; each field is a number with dec as its
 * decimal separator ('.', or ',' in European files whose fields are separated by ';'),
 * blanks around it allowed. A field flagged in skip (a leading pandas index column, say)
 * is passed over up to the next separator and not stored; the others are the channels,
 * stored in order, each multiplied by its factor to SI.
 *
 * A plain row (no blanks, no skipped fields, every field a number that ends at its
 * separator) is parsed in two passes: the separators 16 bytes at a time,
 * then each field on its own; any other row, and every row with an error, the sequential
 * way that names line, column and reason. Both give the same numbers (strtod's).
 */
#ifndef ACQ_CSV_ROW_H
#define ACQ_CSV_ROW_H

#include <stddef.h>

#include "acq_source.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct acq_csv_row {
    const char *name;           /* file name for messages */
    char sep;                   /* field separator: ',' ';' '\t' ' ' */
    char dec;                   /* decimal separator: '.' or ',' (not equal to sep) */
    size_t nfield;              /* fields per row, skipped ones included */
    const unsigned char *skip;  /* nfield flags, nonzero: not a channel; NULL: none */
    size_t nchan;               /* stored fields: nfield less the skipped ones */
    const double *to_si;        /* nchan factors to SI (1 for SI units) */
    const acq_channel *chan;    /* nchan channels (their names go into messages) */
    int small_si;               /* 1: every to_si below 1e300, so a number of at most 8
                                   bytes stays finite in SI (acq_csv_row_small_si) */
} acq_csv_row;

/* 1 if each of the n factors to_si[k] is below 1e300, else 0. */
int acq_csv_row_small_si(const double *to_si, size_t n);

/* Parse the row [ls, le) on line `line` into dst[k * stride], k = 0 .. nchan-1. le[0]
 * must not be part of a number ('\n' or NUL): the fast parser stops on it; it reads up
 * to ACQ_NUM_PAD bytes past le (acq_num.h), which must be readable.
 * AMB_OK, or AMB_EINPUT with d (if not NULL) filled with line, column and the reason. */
int acq_csv_row_parse(const acq_csv_row *r, long line, const char *ls, const char *le,
                      double *dst, size_t stride, amb_diag *d);

/* Fields of the row [ls, le): separators + 1. */
size_t acq_csv_row_nfields(const char *ls, const char *le, char sep);

/* 1-based byte column of channel k's field in the row (for messages). */
long acq_csv_row_col(const acq_csv_row *r, const char *ls, const char *le, size_t k);

#ifdef __cplusplus
}
#endif
#endif
