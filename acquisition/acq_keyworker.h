/* acq_keyworker.h - a key-mode angle (acq_angle.h) fed edge by edge, on a thread of its
 * own beside the reader if asked, with the revolutions' count and period range taken from
 * its knots (docs/performance.md, "Key fit in info").
 *
 * The caller hands over what it would give the angle (edges, breaks, the time seen so
 * far); with a thread they go through a bounded queue (QCAP commands: memory stays flat
 * whatever the log's length; the caller waits while it is full) and the worker applies
 * them in the same order, so the knots, the statistics and the faults are the same to
 * the bit as without one (the work is the same sequence of calls; only where it runs
 * differs). An error of the angle (AMB_ENOMEM, AMB_EINPUT) is returned by the next call
 * after the worker met it, at the latest by acq_keyworker_finish; the commands after it
 * are ignored, as the caller would have stopped there.
 */
#ifndef ACQ_KEYWORKER_H
#define ACQ_KEYWORKER_H

#include <stddef.h>

#include "acq_angle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct acq_keyworker acq_keyworker;   /* opaque */

typedef struct acq_keyworker_periods {
    long long nperiods;     /* revolutions between consecutive knots of a run */
    double period_min;      /* s, over them (INFINITY: none) */
    double period_max;      /* s (0: none) */
} acq_keyworker_periods;

/* The angle of p (key mode), on a worker thread if threaded (if none can be started, the
 * calls run in the caller's: the same results). AMB_OK, AMB_EINPUT (as
 * acq_angle_create), AMB_ENOMEM. */
int acq_keyworker_create(const acq_angle_params *p, int threaded, acq_keyworker **out);
/* Stops and joins the worker if it runs (nothing more is applied). NULL allowed. */
acq_keyworker *acq_keyworker_free(acq_keyworker *w);
/* n edge times (s), as acq_angle_push_edges. */
int acq_keyworker_edges(acq_keyworker *w, const double *t, size_t n);
/* As acq_angle_break. */
int acq_keyworker_break(acq_keyworker *w);
/* As acq_angle_advance. */
int acq_keyworker_advance(acq_keyworker *w, double t);
/* As acq_angle_finish; waits for the worker to apply everything. Then the angle and the
 * periods may be read. */
int acq_keyworker_finish(acq_keyworker *w);
/* After acq_keyworker_finish: the angle (its statistics and faults), the periods. */
const acq_angle *acq_keyworker_angle(const acq_keyworker *w);
void acq_keyworker_periods_get(const acq_keyworker *w, acq_keyworker_periods *out);

#ifdef __cplusplus
}
#endif
#endif
