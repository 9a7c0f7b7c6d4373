/* acquire_live.c - the live status line of `ambkit acquire` (acquire_live.h). */
#include "acquire_live.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "synvec_pipe.h"

#define MAX_SHOWN 8               /* stations shown on the line */

struct acquire_live {
    FILE *err;
    int quiet, tty;
    const acq_tcp_stats *tcp;
    const acq_comedi_stats *cst;
    const rig *r;
    double fs;
    int speed_idx;                /* the rig's speed channel in the blocks, -1: none */
    double speed;                 /* rad/s, NaN: not known yet */
    synvec_pipe *pipe;
    synvec_list list;
    int list_ok;
    size_t nst;                   /* stations with a 1X figure */
    double amp[MAX_SHOWN];        /* m, semi-major axis of the last 1X orbit; NaN: none */
    long long nrev;
    char note[200];
    double last_line;             /* wall s of the last line (not a tty) */
    int drawn;                    /* a line is on the terminal */
};

acquire_live *acquire_live_create(const acq_info *info, const rig *r, FILE *err, int quiet,
                                  int tty, const acq_tcp_stats *tcp,
                                  const acq_comedi_stats *cst)
{
    acquire_live *l = calloc(1, sizeof *l);
    if (!l)
        return NULL;
    l->err = err;
    l->quiet = quiet;
    l->tty = tty;
    l->tcp = tcp;
    l->cst = cst;
    l->r = r;
    l->fs = info->fs_hz;
    l->speed = NAN;
    l->last_line = -1e300;
    l->speed_idx = r && r->map.speedchan[0] ? acq_info_channel(info, r->map.speedchan) : -1;
    for (size_t i = 0; i < MAX_SHOWN; i++)
        l->amp[i] = NAN;
    if (!r || r->map.nstation == 0) {
        snprintf(l->note, sizeof l->note, "no 1X: %s", r ? "the rig has no sensor stations"
                                                         : "no rig");
        return l;
    }
    synvec_pipe_params p;
    memset(&p, 0, sizeof p);
    p.sv.npts = 32;               /* 1X only: 8 points per order are plenty */
    p.sv.norder = 1;
    p.sv.nrev = 1;
    p.key_window = 8;             /* a short key fit: the status line lags little */
    amb_diag d;
    amb_diag_init(&d, NULL);
    int rc = synvec_pipe_create(&p, &r->map, info, &l->pipe, &d);
    if (rc == AMB_OK)
        rc = synvec_pipe_list_init(l->pipe, &l->list);
    if (rc != AMB_OK) {
        snprintf(l->note, sizeof l->note, "no 1X: %.180s",
                 d.what[0] ? d.what : amb_status_str(rc));
        l->pipe = synvec_pipe_free(l->pipe);
        return l;
    }
    l->list_ok = 1;
    l->nst = r->map.nstation < MAX_SHOWN ? r->map.nstation : MAX_SHOWN;
    return l;
}

acquire_live *acquire_live_free(acquire_live *l)
{
    if (l) {
        synvec_pipe_free(l->pipe);
        if (l->list_ok)
            synvec_list_release(&l->list);
        free(l);
    }
    return NULL;
}

/* Semi-major axis of the orbit x = Re{Xx e^{i th}}, y = Re{Xy e^{i th}}: the sum of the
 * forward and backward circle radii. */
static double orbit_major(double complex xx, double complex xy)
{
    double complex f = 0.5 * (xx + I * xy), b = 0.5 * (conj(xx) + I * conj(xy));
    return cabs(f) + cabs(b);
}

void acquire_live_block(void *ctx, const acq_block *b)
{
    acquire_live *l = ctx;
    if (l->speed_idx >= 0 && b->nsamp > 0) {
        const double *x = b->x + (size_t)l->speed_idx * b->stride;
        double s = 0;
        for (size_t i = 0; i < b->nsamp; i++)
            s += x[i];
        l->speed = s / (double)b->nsamp;
    }
    if (!l->pipe)
        return;
    amb_diag d;
    amb_diag_init(&d, NULL);
    if (synvec_pipe_feed(l->pipe, b, &l->list, &d) != AMB_OK) {
        snprintf(l->note, sizeof l->note, "1X stopped: %.180s", d.what);
        l->pipe = synvec_pipe_free(l->pipe);
        for (size_t i = 0; i < MAX_SHOWN; i++)
            l->amp[i] = NAN;
        return;
    }
    if (l->list.n == 0)
        return;
    const synvec_rev *rv = &l->list.rev[l->list.n - 1];
    for (size_t s = 0; s < l->nst; s++)
        l->amp[s] = orbit_major(synvec_get(rv, 2 * s, 1), synvec_get(rv, 2 * s + 1, 1));
    if (l->speed_idx < 0)
        l->speed = rv->speed;
    l->nrev += (long long)l->list.n;
    l->list.n = 0;                /* keep the storage, not the history: bounded memory */
}

static double fill_pct(const acquire_live *l)
{
    if (l->tcp && l->tcp->rx_size > 0 && l->tcp->rx_queued >= 0)
        return 100.0 * (double)l->tcp->rx_queued / (double)l->tcp->rx_size;
    if (l->cst && l->cst->buf_size > 0 && l->cst->buf_used >= 0)
        return 100.0 * (double)l->cst->buf_used / (double)l->cst->buf_size;
    return NAN;
}

void acquire_live_status(void *ctx, const acq_record_stats *st)
{
    acquire_live *l = ctx;
    if (l->quiet)
        return;
    if (!l->tty && st->wall_s - l->last_line < 1.0)
        return;
    l->last_line = st->wall_s;
    char line[512];
    size_t n = 0;
#define ADD(...) \
    do { \
        if (n < sizeof line) \
            n += (size_t)snprintf(line + n, sizeof line - n, __VA_ARGS__); \
    } while (0)
    ADD("acquire %7.1f s", st->wall_s);
    if (isfinite(l->speed))
        ADD("  %6.0f rpm", l->speed * 60.0 / (2 * M_PI));
    else
        ADD("  ---- rpm");
    if (l->nst > 0) {
        ADD("  1X");
        for (size_t s = 0; s < l->nst; s++) {
            if (isfinite(l->amp[s]))
                ADD(" %s %.3g um", l->r->map.station[s].name, l->amp[s] * 1e6);
            else
                ADD(" %s -- um", l->r->map.station[s].name);
        }
    }
    ADD("  %lld samples  %lld gap%s", st->nsamp, st->ngaps, st->ngaps == 1 ? "" : "s");
    double f = fill_pct(l);
    if (isfinite(f))
        ADD("  buf %.0f%%", f);
    if (l->tcp && !l->tcp->connected && l->tcp->nconnects > 0 && l->tcp->end == 0)
        ADD("  (sender gone: reconnecting)");
#undef ADD
    if (l->tty) {
        fprintf(l->err, "\r%s\033[K", line);
        l->drawn = 1;
    } else {
        fprintf(l->err, "%s\n", line);
    }
    fflush(l->err);
}

void acquire_live_end(acquire_live *l)
{
    if (l && l->tty && l->drawn && !l->quiet) {
        fputc('\n', l->err);
        fflush(l->err);
        l->drawn = 0;
    }
}

const char *acquire_live_note(const acquire_live *l)
{
    return l->note;
}

long long acquire_live_revs(const acquire_live *l)
{
    return l->nrev;
}

double acquire_live_speed(const acquire_live *l)
{
    return l->speed;
}
