/* acq_csv.h - the CSV rig-log reader (format: docs/logs.md, docs/conventions.md "Rig log, CSV").
 *
 * Leading "# key: value" metadata lines, one header row of names with optional [unit],
 * then one row of numbers per sample; the separator (comma, tab or semicolon) is the one
 * the header row uses. The sample rate comes from "# fs_hz:" or, failing that, from
 * the time column. The first block is read when the log is opened (to find the sample
 * rate), so errors in the first rows are reported by open. A bad row later ends the
 * stream: the good rows before it are delivered first, then the error (line, column).
 */
#ifndef ACQ_CSV_H
#define ACQ_CSV_H

#include <stddef.h>

#include "acq_input.h"
#include "acq_source.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ACQ_CSV_BUF_BYTES (1u << 20)    /* the reader's buffer */
#define ACQ_CSV_LINE_BYTES (1u << 20)   /* a line with its '\n' takes at most this */

/* Open path ("-": standard input). Error codes as acq_source_open. */
int acq_csv_open(const char *path, acq_source **out, amb_diag *diag);
/* Read CSV from in (taken over, closed on failure too); name is used in messages. */
int acq_csv_open_input(acq_input *in, const char *name, acq_source **out, amb_diag *diag);
/* The same on threads (1: one; 2: rows parsed on a worker too, acq_csv_par.h; 0: as
 * acq_csv_par_threads says), the buffer cut for the worker where at least cut_min bytes
 * are left in it (0: ACQ_CSV_PAR_MIN; less, for tests: many cuts in a short text).
 * Blocks, values and messages are the same on any number. */
int acq_csv_open_input_threads(acq_input *in, const char *name, int threads, size_t cut_min,
                               acq_source **out, amb_diag *diag);
/* Rows of s the worker thread parsed so far (for tests: the threaded path ran), or -1
 * if s is no CSV source. */
long long acq_csv_rows_threaded(const acq_source *s);

#ifdef __cplusplus
}
#endif
#endif
