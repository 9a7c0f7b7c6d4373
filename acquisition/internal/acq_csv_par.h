/* acq_csv_par.h - the CSV reader's second thread: plain rows parsed on a worker.
 *
 * The reader (acq_csv.c) cuts the text in its buffer at a row end: it parses the part
 * before the cut itself, the worker the part after it, at the same time, straight into
 * the same block. The worker counts the lines of the reader's part first and puts its
 * rows after that many: where each of those lines is a row (a plain log), its rows are
 * in place when the reader is done; else (empty lines) the reader moves them down. So
 * blocks, values, line numbers and messages are those of one thread. The worker takes
 * plain rows only (acq_csv_fast_row) and checks their time steps among themselves; it
 * stops at the first row it cannot take, which the reader then parses its own way (and
 * names its error with line and column). The first row's time step, from the reader's
 * last row, is the reader's to check.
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
#define ACQ_CSV_PAR_SHARE 0.40         /* the reader's share of a cut text (it reads too) */

/* One job: the rows from s whose line ends before lim (lim[0 .. ACQ_CSV_PAD] readable,
 * no '\n' there but data), into dst from row first = n0 + the lines in [pre, s) on, as
 * many as fit below row n0 + max_rows. The reader writes rows n0 .. first - 1 only. */
typedef struct acq_csv_par_job {
    const acq_csv_row *row;    /* the reader's row description (read-only meanwhile) */
    const char *pre, *s, *lim; /* the text; borrowed until acq_csv_par_wait */
    double *dst;               /* the block: channel k row i at dst[k * stride + i] */
    size_t stride;             /* rows per channel in dst, >= n0 + max_rows */
    size_t n0;                 /* the block's rows before the reader's part */
    size_t max_rows;           /* rows after n0 the block still takes (>= 1) */
    int tcol;                  /* time column, -1: none */
    double dt_lo, dt_hi;       /* s, allowed time step; dt_hi 0: any increase */
} acq_csv_par_job;

/* What the worker parsed: its row i (i < nrow) in dst's row first + i, its line ending
 * (past its '\n') at s + end[i]. stopped: 1 if it stopped before lim at a row it could
 * not take (not plain, or a time step off), 0 if it reached the last whole row before
 * lim or the block's end. Valid until the next job or acq_csv_par_free. */
typedef struct acq_csv_par_rows {
    size_t first;              /* dst's row of the worker's first row */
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
 * follow; AMB_ENOMEM (its row ends) or AMB_EIO (no thread): nothing runs, the reader
 * parses alone. */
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
