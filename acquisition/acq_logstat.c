/* acq_logstat.c - ranges, time span, gaps and keyphasor periods in one pass. */
#include "acq_logstat.h"

#include "acq_keyworker.h"
#include "acq_range.h"

#include <math.h>
#include <string.h>

#define EV_CAP 1024

typedef struct logstat_priv {
    acq_logstat pub;
    acq_logstat_opts o;
    acq_keyworker *kw;     /* the key's angle, on a thread of its own if o.key_thread */
    double ev[EV_CAP];
} logstat_priv;

static int make_detector(logstat_priv *p, const acq_key_params *kp);

int acq_logstat_create(const acq_info *info, const acq_logstat_opts *o, acq_logstat **out)
{
    *out = NULL;
    if (o->key_chan >= (int)info->nchan || !(info->fs_hz > 0))
        return AMB_EINPUT;
    logstat_priv *p = amb_calloc(1, sizeof *p);
    if (!p)
        return AMB_ENOMEM;
    acq_logstat *st = &p->pub;
    p->o = *o;
    st->nchan = info->nchan;
    st->fs_hz = info->fs_hz;
    st->min = amb_alloc(info->nchan, sizeof *st->min);
    st->max = amb_alloc(info->nchan, sizeof *st->max);
    if (!st->min || !st->max) {
        acq_logstat_free(st);
        return AMB_ENOMEM;
    }
    for (size_t c = 0; c < info->nchan; c++) {
        st->min[c] = INFINITY;
        st->max[c] = -INFINITY;
    }
    st->period_min = INFINITY;
    st->period_max = 0;
    amb_diag_init(&st->key_diag, NULL);
    if (o->key_chan >= 0 && !o->auto_threshold) {
        int rc = make_detector(p, &o->key);
        if (rc != AMB_OK) {
            acq_logstat_free(st);
            return rc;
        }
    }
    *out = st;
    return AMB_OK;
}

acq_logstat *acq_logstat_free(acq_logstat *st)
{
    if (st) {
        amb_free(st->min);
        amb_free(st->max);
        acq_key_free(st->det);
        acq_keyworker_free(((logstat_priv *)st)->kw);
    }
    return amb_free(st);
}

/* Edges from the detector: count them, give them to the angle. */
static int take_edges(acq_logstat *st, const double *ev, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (st->nedges == 0)
            st->t_edge_first = ev[i];
        st->t_edge_last = ev[i];
        st->nedges++;
    }
    return acq_keyworker_edges(((logstat_priv *)st)->kw, ev, n);
}

static int make_detector(logstat_priv *p, const acq_key_params *kp)
{
    acq_logstat *st = &p->pub;
    acq_key_params k = *kp;
    k.min_period = 0;                       /* extra pulses are the angle's faults */
    int rc = acq_key_create(&k, st->fs_hz, &st->det);
    if (rc != AMB_OK)
        return rc;
    acq_angle_params ap = { ACQ_ANGLE_KEY, st->fs_hz, 0.0, 0.0,
                            kp->min_period > 0 ? 2.0 * M_PI / kp->min_period : 0.0, 0.0 };
    if ((rc = acq_keyworker_create(&ap, p->o.key_thread, &p->kw)) != AMB_OK)
        return rc;
    st->key_started = 1;
    st->key_threshold = kp->threshold;
    st->key_hysteresis = kp->hysteresis;
    return AMB_OK;
}

static int follow_key(logstat_priv *p, const acq_block *b)
{
    acq_logstat *st = &p->pub;
    const double *x = b->x + (size_t)p->o.key_chan * b->stride;
    if (!st->det) {   /* automatic threshold: wait for a block where the key varies */
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < b->nsamp; i++) {
            lo = x[i] < lo ? x[i] : lo;
            hi = x[i] > hi ? x[i] : hi;
        }
        if (!(hi > lo))
            return AMB_OK;
        acq_key_params kp = p->o.key;
        kp.threshold = 0.5 * (lo + hi);
        kp.hysteresis = 0.1 * (hi - lo);
        int rc = make_detector(p, &kp);
        if (rc != AMB_OK)
            return rc;
    }
    if (b->gap_before) {    /* no revolution across lost samples */
        int rc = acq_keyworker_break(p->kw);
        if (rc != AMB_OK)
            return rc;
    }
    size_t nev = 0, n = b->nsamp;
    do {
        int rc = acq_key_feed(st->det, x, n, b->first, b->t0, p->ev, EV_CAP, &nev, NULL);
        if (rc != AMB_OK || (rc = take_edges(st, p->ev, nev)) != AMB_OK)
            return rc;
        n = 0;   /* then only the edges that did not fit */
    } while (nev == EV_CAP);
    return acq_keyworker_advance(p->kw, b->t0 + (double)(b->nsamp - 1) / st->fs_hz);
}

int acq_logstat_finish(acq_logstat *st)
{
    acq_keyworker *kw = ((logstat_priv *)st)->kw;
    if (!kw)
        return AMB_OK;
    int rc = acq_keyworker_finish(kw);
    if (rc != AMB_OK)
        return rc;
    acq_keyworker_periods per;
    acq_keyworker_periods_get(kw, &per);
    st->nperiods = per.nperiods;
    st->period_min = per.period_min;
    st->period_max = per.period_max;
    acq_angle_stats_get(acq_keyworker_angle(kw), &st->angle);
    st->faults = acq_angle_faults(acq_keyworker_angle(kw), &st->nfaults);
    long long nf = 0;
    for (int k = 0; k < 4; k++)
        nf += st->angle.nfault[k];
    if (st->nedges >= 3 && (st->nperiods == 0 || 4 * nf > st->nperiods)) {
        st->key_rc = AMB_EINPUT;
        amb_diag_set(&st->key_diag, 0, 0, "no consistent keyphasor: %lld edges, %lld key "
                     "faults (extra, missed or out-of-line pulses%s%.6f s) against %lld "
                     "revolutions (more than one in four); expected one clean pulse per revolution: check the key "
                     "channel, threshold (%g V) and hysteresis (%g V)", st->nedges, nf,
                     st->nfaults ? ", the first at t = " : "", st->nfaults ? st->faults[0].t
                     : 0.0, st->nperiods, st->key_threshold, st->key_hysteresis);
    }
    return AMB_OK;
}

int acq_logstat_add(acq_logstat *st, const acq_block *b)
{
    logstat_priv *p = (logstat_priv *)st;
    if (b->nsamp == 0)
        return AMB_OK;
    for (size_t c = 0; c < st->nchan && c < b->nchan; c++)
        acq_range_widen(b->x + c * b->stride, b->nsamp, &st->min[c], &st->max[c]);
    if (st->nblocks == 0)
        st->t_first = b->t0;
    st->t_last = b->t0 + (double)(b->nsamp - 1) / st->fs_hz;
    st->nsamp += (long long)b->nsamp;
    st->nblocks++;
    st->gaps += b->gap_before;
    if (p->o.key_chan >= 0)
        return follow_key(p, b);
    return AMB_OK;
}
