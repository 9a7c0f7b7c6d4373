/* sig_speed.c - rotor speed per sample from a speed channel or the keyphasor
 * (sig_speed.h). */
#include "sig_speed.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "acq_key.h"

#define NEV 4096   /* key edges per feed */

struct sig_speed {
    int source;            /* SIG_SPEED_* */
    int ci;                /* the speed or key channel */
    double fs;             /* Hz */
    acq_key *key;
    double prev, last;     /* s, the last two key edges (NaN: none yet) */
    double ev[NEV];        /* s, edges of one feed */
    double *w;             /* rad/s, per sample of the last block */
    size_t cap;
};

int sig_speed_create(const acq_map *map, const acq_info *in, sig_speed **out)
{
    sig_speed *s = calloc(1, sizeof *s);
    *out = NULL;
    if (!s)
        return AMB_ENOMEM;
    s->fs = in->fs_hz;
    s->prev = s->last = NAN;
    s->ci = map->speedchan[0] ? acq_info_channel(in, map->speedchan) : -1;
    if (s->ci >= 0) {
        s->source = SIG_SPEED_CHANNEL;
    } else if (map->keychan[0] && (s->ci = acq_info_channel(in, map->keychan)) >= 0) {
        acq_key_params kp = { map->key_threshold, map->key_hysteresis, 8.0 / in->fs_hz };
        int rc = acq_key_create(&kp, in->fs_hz, &s->key);
        if (rc != AMB_OK) {
            free(s);
            return rc;
        }
        s->source = SIG_SPEED_KEY;
    }
    *out = s;
    return AMB_OK;
}

sig_speed *sig_speed_free(sig_speed *s)
{
    if (s) {
        acq_key_free(s->key);
        free(s->w);
        free(s);
    }
    return NULL;
}

int sig_speed_source(const sig_speed *s)
{
    return s->source;
}

/* w[i] = 2 pi / (last - prev) at each sample, the edges fed NEV at a time. */
static int from_key(sig_speed *s, const double *x, size_t n, long long first, double t0,
                    double *w, amb_diag *d)
{
    int rc = AMB_OK;
    for (size_t done = 0; done < n && rc == AMB_OK;) {
        size_t ne = 0, j = 0, chunk = n - done < NEV ? n - done : NEV;
        rc = acq_key_feed(s->key, x + done, chunk, first + (long long)done,
                          t0 + (double)done / s->fs, s->ev, NEV, &ne, d);
        for (size_t i = 0; i < chunk && rc == AMB_OK; i++) {
            double t = t0 + (double)(done + i) / s->fs;
            while (j < ne && s->ev[j] <= t) {
                s->prev = s->last;
                s->last = s->ev[j++];
            }
            w[done + i] = isnan(s->prev) ? NAN : 2.0 * M_PI / (s->last - s->prev);
        }
        for (; j < ne; j++) {
            s->prev = s->last;
            s->last = s->ev[j];
        }
        done += chunk;
    }
    return rc;
}

int sig_speed_block(sig_speed *s, const acq_block *b, const double **w, amb_diag *d)
{
    *w = NULL;
    if (s->source == SIG_SPEED_CHANNEL)
        *w = b->x + (size_t)s->ci * b->stride;
    if (s->source != SIG_SPEED_KEY)
        return AMB_OK;
    if (b->nsamp > s->cap) {
        double *nw = realloc(s->w, b->nsamp * sizeof *nw);
        if (!nw)
            return AMB_ENOMEM;
        s->w = nw;
        s->cap = b->nsamp;
    }
    int rc = from_key(s, b->x + (size_t)s->ci * b->stride, b->nsamp, b->first, b->t0, s->w, d);
    *w = rc == AMB_OK ? s->w : NULL;
    return rc;
}

acq_quantity sig_speed_channel_cal(const acq_map *map, const char *name, acq_quantity q,
                                   acq_poly *cal)
{
    memset(cal, 0, sizeof *cal);
    for (size_t k = 0; k < map->nstation; k++) {
        const acq_station *st = &map->station[k];
        const acq_poly *p = !strcmp(st->xchan, name) ? &st->xcal
                          : !strcmp(st->ychan, name) ? &st->ycal : NULL;
        if (p) {
            *cal = *p;
            if (p->ncoef)
                q = ACQ_Q_LENGTH;
        }
    }
    return q;
}
