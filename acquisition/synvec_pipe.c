/* synvec_pipe.c - calibration, keyphasor, angle and extractor composed over blocks. */
#include "synvec_pipe.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "acq_calib.h"
#include "acq_key.h"

struct synvec_pipe {
    size_t nchan;                 /* tracked channels */
    int *idx;                     /* their indices in the source's blocks */
    acq_poly *cal;                /* their calibrations (ncoef 0: none) */
    acq_quantity *qty;            /* what they are after calibration */
    char (*name)[ACQ_NAME_MAX];
    size_t src_nchan;
    double fs;
    int key_idx, speed_idx;       /* -1 if not used */
    char keyname[ACQ_NAME_MAX];
    double key_threshold;
    acq_key *key;
    acq_angle *ang;
    synvec_extract *ex;
    acq_despike *ds;              /* NULL: no despiking */
    size_t norder;
    double *scratch;              /* nchan * scap, calibrated copies */
    const double **xc;            /* nchan: where each channel's samples are this block */
    size_t scap;
    double *edges;
    size_t ecap;
    acq_angle_knot *knots;
    size_t kcap;
    int started;
    long long next;
    synvec_pipe_stats st;
};

static int find(const acq_info *info, const char *name)
{
    for (size_t i = 0; i < info->nchan; i++)
        if (strcmp(info->chan[i].name, name) == 0)
            return (int)i;
    return -1;
}

synvec_pipe *synvec_pipe_free(synvec_pipe *p)
{
    if (!p)
        return NULL;
    amb_free(p->idx);
    amb_free(p->cal);
    amb_free(p->qty);
    amb_free(p->name);
    amb_free(p->xc);
    acq_key_free(p->key);
    acq_angle_free(p->ang);
    synvec_extract_free(p->ex);
    acq_despike_free(p->ds);
    amb_free(p->scratch);
    amb_free(p->edges);
    amb_free(p->knots);
    amb_free(p);
    return NULL;
}

/* Channel c of the pipe is log channel `name`: its index, calibration and quantity. */
static int track(synvec_pipe *p, size_t c, const char *name, const acq_map *map,
                 const acq_info *info, amb_diag *diag)
{
    int i = find(info, name);
    if (i < 0)
        return amb_diag_set(diag, 0, 0, "the log has no channel '%s'; expected one of its "
                            "column names", name);
    p->idx[c] = i;
    snprintf(p->name[c], sizeof p->name[c], "%s", name);
    memset(&p->cal[c], 0, sizeof p->cal[c]);
    p->qty[c] = info->chan[i].quantity;
    for (size_t s = 0; s < map->nstation; s++) {
        const acq_station *st = &map->station[s];
        const acq_poly *cal = strcmp(st->xchan, name) == 0 ? &st->xcal
                            : strcmp(st->ychan, name) == 0 ? &st->ycal : NULL;
        if (!cal)
            continue;
        int xi, yi;
        acq_map one = *map;
        one.nstation = 1;
        one.station = (acq_station *)st;
        int rc = acq_calib_resolve(&one, info, &xi, &yi, diag);
        if (rc == AMB_OK)
            rc = acq_calib_check(cal, 0.0, -1.0, diag);   /* the probe's range is unknown */
        if (rc != AMB_OK)
            return rc;
        p->cal[c] = *cal;
        p->qty[c] = ACQ_Q_LENGTH;
        break;
    }
    return AMB_OK;
}

int synvec_pipe_create(const synvec_pipe_params *par, const acq_map *map,
                       const acq_info *info, synvec_pipe **out, amb_diag *diag)
{
    *out = NULL;
    if (!(info->fs_hz > 0))
        return amb_diag_set(diag, 0, 0, "the log's sample rate is unknown; expected a "
                            "fs_hz metadata line or a time column");
    size_t nchan = par->nchan ? par->nchan : 2 * map->nstation;
    if (nchan == 0)
        return amb_diag_set(diag, 0, 0, "no channels to analyse: the rig has no sensor "
                            "stations and none were named");
    int rc = AMB_ENOMEM;
    synvec_pipe *p = amb_calloc(1, sizeof *p);
    if (!p)
        return AMB_ENOMEM;
    p->nchan = nchan;
    p->src_nchan = info->nchan;
    p->fs = info->fs_hz;
    p->key_idx = p->speed_idx = -1;
    p->st.key_min = p->st.key_max = NAN;
    p->idx = amb_alloc(nchan, sizeof *p->idx);
    p->cal = amb_alloc(nchan, sizeof *p->cal);
    p->qty = amb_alloc(nchan, sizeof *p->qty);
    p->name = amb_calloc(nchan, sizeof *p->name);
    p->xc = amb_calloc(nchan, sizeof *p->xc);
    if (!p->idx || !p->cal || !p->qty || !p->name || !p->xc)
        goto fail;
    for (size_t c = 0; c < nchan; c++) {
        const char *nm = par->nchan ? par->chan[c]
                       : (c % 2 == 0 ? map->station[c / 2].xchan : map->station[c / 2].ychan);
        if ((rc = track(p, c, nm, map, info, diag)) != AMB_OK)
            goto fail;
    }

    synvec_params sv = par->sv;
    if (sv.max_period == 0)
        sv.max_period = 1.0;
    acq_angle_params ap = { ACQ_ANGLE_KEY, info->fs_hz, 2.0 * M_PI / sv.max_period, 0.0,
                            0.0, par->key_window };
    if (map->keychan[0] && !par->no_key) {
        p->key_idx = find(info, map->keychan);
        if (p->key_idx < 0) {
            rc = amb_diag_set(diag, 0, 0, "the log has no keyphasor channel '%s' (named by "
                              "the rig); expected one of its column names", map->keychan);
            goto fail;
        }
        double max_speed = par->max_speed > 0 ? par->max_speed : 2.0 * M_PI * info->fs_hz / 8;
        acq_key_params kp = { map->key_threshold, map->key_hysteresis, 0.0 };
        ap.max_speed = max_speed;      /* faster edges are extra pulses (acq_keyfit.h) */
        snprintf(p->keyname, sizeof p->keyname, "%s", map->keychan);
        p->key_threshold = map->key_threshold;
        if ((rc = acq_key_create(&kp, info->fs_hz, &p->key)) != AMB_OK) {
            if (rc == AMB_EINPUT)
                amb_diag_set(diag, 0, 0, "keyphasor threshold %g V / hysteresis %g V is "
                             "not usable; expected finite numbers, hysteresis >= 0",
                             map->key_threshold, map->key_hysteresis);
            goto fail;
        }
    } else if (map->speedchan[0]) {
        p->speed_idx = find(info, map->speedchan);
        if (p->speed_idx < 0) {
            rc = amb_diag_set(diag, 0, 0, "the log has no speed channel '%s' (named by the "
                              "rig); expected one of its column names", map->speedchan);
            goto fail;
        }
        acq_quantity q = info->chan[p->speed_idx].quantity;
        if (q != ACQ_Q_SPEED && q != ACQ_Q_NONE) {
            rc = amb_diag_set(diag, 0, 0, "speed channel '%s' [%s] is not a speed; expected "
                              "rad/s, rpm or Hz", map->speedchan, info->chan[p->speed_idx].unit);
            goto fail;
        }
        ap.mode = ACQ_ANGLE_SPEED;
    } else {
        rc = amb_diag_set(diag, 0, 0, "the rig names neither a keyphasor nor a speed "
                          "channel%s; expected at least one to know the rotor angle",
                          par->no_key ? " (the key was switched off)" : "");
        goto fail;
    }
    if ((rc = acq_angle_create(&ap, &p->ang)) != AMB_OK)
        goto fail;
    sv.lag_s = acq_angle_lag_s(p->ang, sv.max_period);
    if ((rc = synvec_extract_create(&sv, nchan, info->fs_hz, &p->ex)) != AMB_OK) {
        if (rc == AMB_EINPUT)
            amb_diag_set(diag, 0, 0, "points per revolution %zu / orders %zu are not "
                         "usable; expected a power of two >= 8 points and at most points/4 "
                         "orders", sv.npts, sv.norder);
        goto fail;
    }
    if (!par->no_despike) {
        acq_despike_params dp = { par->despike_sigma };
        if ((rc = acq_despike_create(&dp, nchan, info->fs_hz, &p->ds)) != AMB_OK) {
            if (rc == AMB_EINPUT)
                amb_diag_set(diag, 0, 0, "glitch threshold %g sigma is not usable; "
                             "expected a number >= 3", par->despike_sigma);
            goto fail;
        }
    }
    p->st.despike = p->ds != NULL;
    p->norder = sv.norder ? sv.norder : 4;
    *out = p;
    return AMB_OK;
fail:
    synvec_pipe_free(p);
    return rc;
}

int synvec_pipe_list_init(const synvec_pipe *p, synvec_list *l)
{
    int rc = synvec_list_init(l, p->nchan, p->norder);
    if (rc != AMB_OK)
        return rc;
    for (size_t c = 0; c < p->nchan; c++)
        synvec_list_set_name(l, c, p->name[c]);
    l->zero_arbitrary = acq_angle_zero_arbitrary(p->ang);
    return AMB_OK;
}

/* Move the ready knots of the angle into p->knots; their count in *nk. */
static int take_knots(synvec_pipe *p, size_t *nk)
{
    *nk = 0;
    for (;;) {
        if (*nk == p->kcap) {
            size_t cap = p->kcap ? 2 * p->kcap : 64;
            acq_angle_knot *k = amb_realloc(p->knots, cap, sizeof *k);
            if (!k)
                return AMB_ENOMEM;
            p->knots = k;
            p->kcap = cap;
        }
        size_t got = acq_angle_pop(p->ang, p->knots + *nk, p->kcap - *nk);
        *nk += got;
        if (got == 0)
            return AMB_OK;
    }
}

/* The end of a segment: what the despiker still holds goes to the extractor, with the
 * nk knots given. Nothing to do without despiking. */
static int flush_despiked(synvec_pipe *p, const acq_angle_knot *k, size_t nk,
                          synvec_list *out, amb_diag *diag)
{
    if (!p->ds)
        return AMB_OK;
    acq_despike_out o;
    int rc = acq_despike_break(p->ds, &o);
    if (rc == AMB_OK)
        rc = synvec_extract_feedv(p->ex, o.x, o.n, o.first, o.t0, k, nk, out, diag);
    return rc;
}

int synvec_pipe_feed(synvec_pipe *p, const acq_block *b, synvec_list *out, amb_diag *diag)
{
    int rc;
    if (b->nchan != p->src_nchan)
        return amb_diag_set(diag, 0, 0, "block has %zu channels; expected %zu", b->nchan,
                            p->src_nchan);
    const size_t n = b->nsamp;
    if (n == 0)
        return AMB_OK;
    if (p->started && (b->first != p->next || b->gap_before)) {
        p->st.ngap++;
        if ((rc = flush_despiked(p, NULL, 0, out, diag)) != AMB_OK)
            return rc;
        if ((rc = acq_angle_break(p->ang)) != AMB_OK)
            return rc;
    }
    p->started = 1;
    p->next = b->first + (long long)n;
    p->st.nsamp += (long long)n;
    if (n > p->scap) {
        double *s = amb_realloc(p->scratch, p->nchan * n, sizeof *s);
        if (!s)
            return AMB_ENOMEM;
        p->scratch = s;
        p->scap = n;
    }
    for (size_t c = 0; c < p->nchan; c++) {         /* calibrated copies where needed */
        const double *src = b->x + (size_t)p->idx[c] * b->stride;
        if (p->cal[c].ncoef == 0) {
            p->xc[c] = src;
            continue;
        }
        double *dst = p->scratch + c * n;
        memcpy(dst, src, n * sizeof *dst);
        acq_calib_apply(&p->cal[c], dst, n);
        p->xc[c] = dst;
    }
    if (p->key) {
        const double *k = b->x + (size_t)p->key_idx * b->stride;
        for (size_t i = 0; i < n; i++) {
            if (isnan(k[i]))
                continue;
            if (isnan(p->st.key_min) || k[i] < p->st.key_min)
                p->st.key_min = k[i];
            if (isnan(p->st.key_max) || k[i] > p->st.key_max)
                p->st.key_max = k[i];
        }
        if (!p->edges) {
            p->ecap = 256;
            if (!(p->edges = amb_alloc(p->ecap, sizeof *p->edges)))
                return AMB_ENOMEM;
        }
        size_t ne = 0;
        rc = acq_key_feed(p->key, k, n, b->first, b->t0, p->edges, p->ecap, &ne, diag);
        for (;;) {
            if (rc != AMB_OK)
                return rc;
            if ((rc = acq_angle_push_edges(p->ang, p->edges, ne, diag)) != AMB_OK)
                return rc;
            if (ne < p->ecap)
                break;
            rc = acq_key_feed(p->key, NULL, 0, b->first + (long long)n, 0.0, p->edges,
                              p->ecap, &ne, diag);
        }
        double tend = b->t0 + (double)(n - 1) / p->fs;
        if ((rc = acq_angle_advance(p->ang, tend)) != AMB_OK)
            return rc;
    } else {
        rc = acq_angle_push_speed(p->ang, b->x + (size_t)p->speed_idx * b->stride, n,
                                  b->first, b->t0, diag);
        if (rc != AMB_OK)
            return rc;
    }
    size_t nk;
    if ((rc = take_knots(p, &nk)) != AMB_OK)
        return rc;
    if (!p->ds)
        return synvec_extract_feedv(p->ex, p->xc, n, b->first, b->t0, p->knots, nk, out,
                                    diag);
    acq_despike_out o;
    if ((rc = acq_despike_feed(p->ds, p->xc, n, b->first, b->t0, &o)) != AMB_OK)
        return rc;
    return synvec_extract_feedv(p->ex, o.x, o.n, o.first, o.t0, p->knots, nk, out, diag);
}

int synvec_pipe_finish(synvec_pipe *p, synvec_list *out, amb_diag *diag)
{
    int rc = acq_angle_finish(p->ang);
    size_t nk = 0;
    if (rc == AMB_OK)
        rc = take_knots(p, &nk);
    if (rc == AMB_OK && p->ds && (rc = flush_despiked(p, p->knots, nk, out, diag)) == AMB_OK)
        nk = 0;                                        /* the knots went with the samples */
    if (rc == AMB_OK)
        rc = synvec_extract_finish(p->ex, p->knots, nk, out, diag);
    if (rc != AMB_OK)
        return rc;
    synvec_pipe_stats st;
    synvec_pipe_stats_get(p, &st);
    if (p->key && st.angle.nedge == 0)
        return amb_diag_set(diag, 0, 0, "the keyphasor channel '%s' never rose through its "
                            "threshold %g V (its signal stayed between %g and %g V); "
                            "expected one pulse per revolution: check the key channel and "
                            "threshold", p->keyname, p->key_threshold, st.key_min, st.key_max);
    long long nf = 0;
    for (int k = 0; k < 4; k++)
        nf += st.angle.nfault[k];
    size_t nl;
    const acq_key_fault *fl = synvec_pipe_faults(p, &nl);
    if (p->key && nf > 0 && (st.angle.nknot == 0 || 4 * nf > st.angle.nknot))
        return amb_diag_set(diag, 0, 0, "no consistent keyphasor in '%s': %lld key faults "
                            "(extra, missed or out-of-line pulses, the first at t = %.6f s) "
                            "against %lld revolutions (more than one in four); expected one clean pulse per "
                            "revolution: check the key channel, threshold and hysteresis",
                            p->keyname, nf, nl ? fl[0].t : NAN, st.angle.nknot);
    if (out->n == 0)
        return amb_diag_set(diag, 0, 0, "no complete synchronous vector: %lld angle marks, "
                            "%lld revolutions dropped (slower than the longest period or cut "
                            "by gaps), %lld in an incomplete average; expected at least the "
                            "number of revolutions averaged per vector",
                            st.angle.nedge, st.sv.nrev_dropped, st.sv.nrev_partial);
    return AMB_OK;
}

void synvec_pipe_stats_get(const synvec_pipe *p, synvec_pipe_stats *st)
{
    *st = p->st;
    acq_angle_stats_get(p->ang, &st->angle);
    synvec_extract_stats_get(p->ex, &st->sv);
    if (p->ds)
        acq_despike_stats_get(p->ds, &st->spikes);
}

const acq_despike_event *synvec_pipe_spikes(const synvec_pipe *p, size_t *n)
{
    *n = 0;
    return p->ds ? acq_despike_events(p->ds, n) : NULL;
}

long long synvec_pipe_spike_count(const synvec_pipe *p, size_t c)
{
    return p->ds ? acq_despike_count(p->ds, c) : 0;
}

const acq_key_fault *synvec_pipe_faults(const synvec_pipe *p, size_t *n)
{
    return acq_angle_faults(p->ang, n);
}

acq_quantity synvec_pipe_quantity(const synvec_pipe *p, size_t c)
{
    return c < p->nchan ? p->qty[c] : ACQ_Q_NONE;
}
