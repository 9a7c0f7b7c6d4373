/* acq_logstat.h - one pass over a log's blocks: each channel's range, the samples, the
 * time span, gaps, and the keyphasor's edges, revolutions, speed range, timing scatter
 * and faults (through acq_key and the smoothing fit of acq_angle/acq_keyfit: a spurious,
 * missed or double pulse is a listed fault, not the end of the log). Sees blocks only,
 * never files; memory does not grow with the log. */
#ifndef ACQ_LOGSTAT_H
#define ACQ_LOGSTAT_H

#include <stddef.h>

#include "acq_angle.h"
#include "acq_key.h"
#include "acq_source.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct acq_logstat_opts {
    int key_chan;              /* channel index of the keyphasor, -1: none */
    int auto_threshold;        /* 1: threshold = middle of the key's range in the first
                                  block where it varies, hysteresis = range / 10 */
    acq_key_params key;        /* used as given when auto_threshold = 0; min_period (s):
                                  an edge closer than that to the last is an extra
                                  pulse (a fault) */
    int key_thread;            /* 1: the key's smoothing fit on a thread of its own beside
                                  the caller (acq_keyworker.h; the same results) */
} acq_logstat_opts;

typedef struct acq_logstat {
    size_t nchan;
    double *min, *max;         /* nchan, SI units (as the blocks carry them) */
    long long nsamp, nblocks, gaps;
    double t_first, t_last;    /* s, times of the first and the last sample */
    /* keyphasor (key_chan >= 0) */
    int key_started;           /* a detector was made (the key varied somewhere) */
    double key_threshold;      /* V, as used */
    double key_hysteresis;     /* V, as used */
    long long nedges;          /* rising edges */
    long long nperiods;        /* revolutions between consecutive marks of the smoothed
                                  angle (a repaired missed pulse included) */
    double t_edge_first, t_edge_last;  /* s */
    double period_min, period_max;     /* s, over nperiods periods */
    acq_angle_stats angle;     /* faults by kind, scatter_s (s rms about the fit) */
    const acq_key_fault *faults;       /* the listed faults (after acq_logstat_finish) */
    size_t nfaults;
    int key_rc;                /* AMB_OK, or AMB_EINPUT: no consistent key (after finish) */
    amb_diag key_diag;         /* where and why, when key_rc != AMB_OK */
    /* private */
    acq_key *det;
    double fs_hz;
} acq_logstat;

/* AMB_OK, AMB_EINPUT (key_chan out of range, bad key parameters), AMB_ENOMEM. */
int acq_logstat_create(const acq_info *info, const acq_logstat_opts *o, acq_logstat **out);
/* Take one block. AMB_OK or AMB_ENOMEM. */
int acq_logstat_add(acq_logstat *st, const acq_block *b);
/* End of the log: the key's last revolutions, faults and scatter. AMB_OK or AMB_ENOMEM;
 * key_rc = AMB_EINPUT (key_diag says why) if the key fired but no consistent key is
 * left (no revolution, or more than one fault in four revolutions). */
int acq_logstat_finish(acq_logstat *st);
acq_logstat *acq_logstat_free(acq_logstat *st);   /* NULL allowed; returns NULL */

#ifdef __cplusplus
}
#endif
#endif
