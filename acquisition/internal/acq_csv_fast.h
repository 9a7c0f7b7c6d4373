/* acq_csv_fast.h - the CSV reader's fast path: a plain row found and parsed in one pass.
 *
 * A plain row is what loggers write: nfield numbers separated by sep, no blanks, no
 * skipped field, each number one acq_num_fast_field takes (or acq_num_parse_padded,
 * ending at its separator), then '\n' (or "\r\n"). acq_csv_fast_row finds the row's
 * separators and its end 64 bytes at a time (SSE2 compares and movemasks, AVX2 where the
 * CPU has it) and parses its fields each on its own, so their parses do not wait on each
 * other. Anything else (another row, a line the buffer does not hold whole) it leaves to
 * the sequential parser (acq_csv_row_parse), which also names line, column and reason of
 * every error. Both give the same numbers, strtod's.
 */
#ifndef ACQ_CSV_FAST_H
#define ACQ_CSV_FAST_H

#include <stddef.h>

#include "acq_csv_row.h"
#include "acq_num.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Bytes after a buffer's data the fast path may read (>= ACQ_NUM_PAD); they must not
 * hold a row's end other than '\n'. */
#define ACQ_CSV_PAD 64

/* The row at ls, whose line must end before lim (the buffer's data end, followed by
 * ACQ_CSV_PAD readable bytes): 1 if it is plain and parsed into dst[k * stride], with
 * *next set past its '\n'; 0 if it is not plain or not whole before lim (nothing
 * stored that counts; the sequential path takes it). */
int acq_csv_fast_row(const acq_csv_row *r, const char *ls, const char *lim, double *dst,
                     size_t stride, const char **next);

/* The fields of a row [ls, ls + at[nfield-1]) whose field f ends at ls + at[f] (the
 * separators, then the row's end) and starts at ls + at[f-1] + 1 (at[-1] must be
 * (unsigned)-1), each a number ending there: 1 and into dst[k * stride], or 0 (a field
 * that is not such a number). Four fields at a time where the CPU has AVX2. */
int acq_csv_fast_fields(const acq_csv_row *r, const char *ls, const unsigned *at,
                        double *dst, size_t stride);

#ifdef __cplusplus
}
#endif
#endif
