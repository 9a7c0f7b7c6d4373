/* synvec.h - synchronous (1X, nX) vectors: the public type shared by acquisition,
 * identification and balancing.
 *
 * Convention (docs/signals.md): the synchronous vector X of a channel at order n is the complex
 * amplitude with
 *
 *     x(t) ~ Re{ X e^{i n theta(t)} }
 *
 * over the revolutions it covers, where theta(t) is the rotor angle: 0 at each keyphasor
 * rising edge (plus 2 pi k), growing with rotation (acq_angle.h). So |X| is the
 * zero-to-peak amplitude in the channel's unit (m for a calibrated displacement), and
 * arg X is a phase LEAD: the n-th harmonic peaks when n theta = -arg X. A report that
 * shows the lag convention shows -arg X and says so.
 *
 * One synvec_rev is one (coherently averaged) set of vectors: nchan channels x norder
 * orders, from nrev consecutive revolutions, with the mean speed and time of those
 * revolutions. A synvec_list is a growable array of them, in time order, as the
 * extractor (synvec_extract.h) appends them while a log streams past.
 *
 *   synvec_list l;  synvec_list_init(&l, nchan, norder);   ... extractor appends ...
 *   for (size_t i = 0; i < l.n; i++)
 *       use(l.rev[i].speed, synvec_get(&l.rev[i], chan, 1));      1X of channel chan
 *   synvec_list_release(&l);
 */
#ifndef SYNVEC_H
#define SYNVEC_H

#include <complex.h>
#include <stddef.h>

#include "acq_source.h"
#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

/* One set of synchronous vectors. Plain data: whoever fills it says who owns X
 * (in a synvec_list, the list does). */
typedef struct synvec_rev {
    double t;              /* s, middle of the span covered: (t_start + t_end) / 2 */
    double speed;          /* rad/s, mean speed over the span: 2 pi nrev / (t_end - t_start) */
    double t_start, t_end; /* s, angle marks (key edges) that open the first and close the
                              last revolution of the span */
    size_t nrev;           /* revolutions coherently averaged (>= 1) */
    long long rev0;        /* number of the first revolution: 0 opens at the first key
                              edge of the log (or the first angle mark without a key) */
    size_t nchan, norder;
    double complex *X;     /* nchan * norder: X[c * norder + (n - 1)] is order n of
                              channel c, channel units (m), zero-to-peak, phase lead.
                              NaN where the order was not measurable (above 0.3 fs). */
} synvec_rev;

/* Order n (1..norder) of channel c (0..nchan-1). */
static inline double complex synvec_get(const synvec_rev *r, size_t c, size_t n)
{
    return r->X[c * r->norder + (n - 1)];
}

#define SYNVEC_NAME_MAX ACQ_NAME_MAX

/* A growable array of vector sets, all with the same channels and orders.
 * rev[i].X points into the list's own storage: valid until the list is next appended
 * to (storage may move) or released. Copy the numbers, not the pointer, to keep them. */
typedef struct synvec_list {
    size_t n;              /* entries in use */
    size_t cap;            /* entries allocated */
    synvec_rev *rev;       /* n, in time order */
    size_t nchan, norder;
    char (*name)[SYNVEC_NAME_MAX]; /* nchan channel names ("xA", "rA", ...; "" unknown) */
    int zero_arbitrary;    /* 1: no keyphasor: the angle zero, and so every phase, is
                              arbitrary (consistent only within one unbroken run) */
    double complex *store; /* cap * nchan * norder */
} synvec_list;

/* Empty list for nchan channels and orders 1..norder; names all "". AMB_OK, AMB_ENOMEM,
 * AMB_EINPUT (nchan or norder 0). On failure l is left released (safe to release again). */
int synvec_list_init(synvec_list *l, size_t nchan, size_t norder);
/* Free everything; l becomes an empty list with no storage. NULL allowed. */
void synvec_list_release(synvec_list *l);
/* Append a copy of r (its X is copied; nchan and norder must match the list's:
 * AMB_EINPUT otherwise). AMB_OK, AMB_ENOMEM (the list is unchanged). */
int synvec_list_push(synvec_list *l, const synvec_rev *r);
/* Set the name of channel c (truncated to SYNVEC_NAME_MAX - 1 bytes). */
void synvec_list_set_name(synvec_list *l, size_t c, const char *name);
/* Index of the channel called name, -1 if none. */
int synvec_list_channel(const synvec_list *l, const char *name);

#ifdef __cplusplus
}
#endif
#endif
