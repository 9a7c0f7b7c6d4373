/* acq_csv_par.h - the CSV reader's second thread: plain rows parsed on a worker.
 *
 * The reader (acq_csv.c) cuts the text in its buffer at a row end: it parses the part
 * before the cut itself, the worker the part after it into a scratch block of its own,
 * at the same time; then the reader takes the worker's rows after its own (a copy), in
 * order, so blocks, values, line numbers and messages are those of one thread. The
 * worker takes plain rows only (acq_csv_fast_row) and checks their time steps among
 * themselves; it stops at the first row it cannot take, which the reader then parses
 * its own way (and names its error with line and column). The first row's time step,
 * from the reader's last row, is the reader's to check.
 */
#ifndef ACQ_CSV_PAR_H
#define ACQ_CSV_PAR_H

#include <math.h>
#include <stddef.h>

#include "acq_csv_row.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct acq_csv_par acq_csv_par;   /* opaque: the worker, its thread, its scratch */

#define ACQ_CSV_PAR_MIN (128u << 10)   /* bytes of text worth cutting for the worker */
#define ACQ_CSV_PAR_SHARE 0.45         /* the reader's share of a cut text (it reads too) */

/* One job: the rows from s whose line ends before lim (lim[0 .. ACQ_CSV_PAD] readable,
 * no '\n' there but data), at most max_rows of them. */
typedef struct acq_csv_par_job {
    const acq_csv_row *row;    /* the reader's row description (read-only meanwhile) */
    const char *s, *lim;       /* the text; both borrowed until acq_csv_par_wait */
    size_t max_rows;           /* rows wanted at most (>= 1) */
    int tcol;                  /* time column, -1: none */
    double dt_lo, dt_hi;       /* s, allowed time step; dt_hi 0: any increase */
} acq_csv_par_job;

/* What the worker parsed: row i (i < nrow) of channel k at x[k * stride + i], its line
 * ending (past its '\n') at s + end[i]. stopped: 1 if it stopped before lim at a row it
 * could not take (not plain, or a time step off), 0 if it reached the last whole row
 * before lim or max_rows. Valid until the next job or acq_csv_par_free. */
typedef struct acq_csv_par_rows {
    const double *x;           /* SI units, channel-major */
    size_t stride;             /* rows per channel in x */
    size_t nrow;
    const unsigned *end;       /* bytes from s */
    int stopped;
} acq_csv_par_rows;

/* Threads the CSV reader parses on: 2 where more than one processor is online, 1 if
 * there is one or the environment's AMBKIT_THREADS is 1 (docs/performance.md). */
int acq_csv_par_threads(void);

/* A worker, its thread not started yet (the first job starts it). AMB_OK, AMB_ENOMEM. */
int acq_csv_par_create(acq_csv_par **out);
/* Ends the thread (waiting for a job it runs) and frees all; NULL allowed; returns NULL. */
acq_csv_par *acq_csv_par_free(acq_csv_par *p);

/* Hand the worker a job (it must be idle). AMB_OK: it runs, acq_csv_par_wait must
 * follow; AMB_ENOMEM (scratch) or AMB_EIO (no thread): nothing runs, the reader parses
 * alone. */
int acq_csv_par_start(acq_csv_par *p, const acq_csv_par_job *job);
/* Wait for the job to end; its rows into *out. */
void acq_csv_par_wait(acq_csv_par *p, acq_csv_par_rows *out);

/* A row's time t (s) after the previous row's prev (s) is as the reader expects:
 * |t| <= ACQ_TIME_MAX and a step within [dt_lo, dt_hi] (dt_hi 0: any increase). */
static inline int acq_csv_par_step_ok(double t, double prev, double dt_lo, double dt_hi)
{
    double dt = t - prev;
    return fabs(t) <= ACQ_TIME_MAX && (dt_hi > 0 ? dt >= dt_lo && dt <= dt_hi : dt > 0);
}

#ifdef __cplusplus
}
#endif
#endif
