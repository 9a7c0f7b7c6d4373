/* acq_despike.c - isolated glitch samples: cubic-prediction residuals screened per chunk,
 * a robust scale where needed, replacement by the prediction (acq_despike.h). */
#include "acq_despike.h"

#include "acq_despike_screen.h"

#include <math.h>
#include <string.h>

#define LOOK 8             /* samples a decision looks at either side */
#define MIN_CHUNK 32       /* residuals a chunk needs for a scale; shorter ones pass */
#define NEIGH_SIGMA 5.0    /* neighbours of a glitch: within this many s ... */
#define NEIGH_FRAC 0.1     /* ... and this fraction of the glitch's residual */
#define MAD_SIGMA 1.4826   /* sigma / median|z| of a Gaussian */
#define MEAN_SIGMA 1.2533  /* sigma / mean|z| of a Gaussian */
#define REL_FLOOR 1e-6     /* s >= this times max|x|: float32 storage resolves 6e-8 */
#define ROUND_REL 1e-12    /* |r| below this times max|x| is the rounding of doubles */

struct acq_despike {
    double thr;             /* robust sigmas */
    size_t nchan;
    double fs;              /* Hz */
    /* buf[c * cap + i] is sample base + i of channel c, i < len; [0, dec) decided,
     * [0, outp) handed out; the segment began at sample seg0 */
    double *buf;
    size_t cap, len, dec, outp;
    long long base, seg0, next;
    int started, newseg;
    double T0;              /* s, time of sample F0 (the first feed) */
    long long F0;
    double *r, *sc;         /* ACQ_DESPIKE_CHUNK residuals and their sorted copy */
    const double **xo;      /* nchan output pointers */
    long long *count;       /* nchan glitches per channel */
    acq_despike_event *ev;  /* up to ACQ_DESPIKE_LIST */
    size_t nev, evcap;
    acq_despike_stats st;
};

int acq_despike_create(const acq_despike_params *p, size_t nchan, double fs_hz,
                       acq_despike **out)
{
    *out = NULL;
    double thr = p && p->threshold != 0 ? p->threshold : ACQ_DESPIKE_SIGMA;
    if (nchan == 0 || !(fs_hz > 0) || !isfinite(fs_hz) || !(thr >= 3) || !isfinite(thr))
        return AMB_EINPUT;
    acq_despike *d = amb_calloc(1, sizeof *d);
    if (!d)
        return AMB_ENOMEM;
    d->thr = thr;
    d->nchan = nchan;
    d->fs = fs_hz;
    d->r = amb_alloc(ACQ_DESPIKE_CHUNK, sizeof *d->r);
    d->sc = amb_alloc(ACQ_DESPIKE_CHUNK, sizeof *d->sc);
    d->xo = amb_calloc(nchan, sizeof *d->xo);
    d->count = amb_calloc(nchan, sizeof *d->count);
    if (!d->r || !d->sc || !d->xo || !d->count) {
        acq_despike_free(d);
        return AMB_ENOMEM;
    }
    *out = d;
    return AMB_OK;
}

acq_despike *acq_despike_free(acq_despike *d)
{
    if (!d)
        return NULL;
    amb_free(d->buf);
    amb_free(d->r);
    amb_free(d->sc);
    amb_free(d->xo);
    amb_free(d->count);
    amb_free(d->ev);
    amb_free(d);
    return NULL;
}

/* x_i minus the cubic through x_{i-2}, x_{i-1}, x_{i+1}, x_{i+2} at i (the header). */
static inline double resid(const double *x)
{
    return x[0] - (4.0 * (x[-1] + x[1]) - (x[-2] + x[2])) * (1.0 / 6.0);
}

/* The value a sort of a[0..n-1] would put at a[k] (k < n; a is reordered): Wirth's
 * selection, the k-th element as the pivot (the |r| of an examined chunk: finite). */
static double kth(double *a, size_t n, size_t k)
{
    long l = 0, r = (long)n - 1, kk = (long)k;
    while (l < r) {
        double p = a[kk];
        long i = l, j = r;
        do {                                 /* a[l..i) <= p <= a(j..r] */
            while (a[i] < p)
                i++;
            while (p < a[j])
                j--;
            if (i <= j) {
                double t = a[i];
                a[i++] = a[j];
                a[j--] = t;
            }
        } while (i <= j);
        if (j < kk)
            l = i;
        if (kk < i)
            r = j;
    }
    return a[kk];
}

/* max|x| of x[0..m-1] and q, the smallest |r| above the rounding of x's digits (INFINITY
 * if none): quantised data have r a multiple of step/6. */
static void extent(const double *x, const double *r, size_t m, double *xmax, double *q)
{
    double xm = 0, qm = INFINITY;
    for (size_t j = 0; j < m; j++) {
        double ax = fabs(x[j]);
        if (ax > xm)
            xm = ax;
    }
    for (size_t j = 0; j < m; j++)
        if (r[j] > ROUND_REL * xm && r[j] < qm)
            qm = r[j];
    *xmax = xm;
    *q = qm;
}

/* 1 if no |r| of the chunk (at most mx) can pass thr * s, whatever scale() gives, from
 * bounds it cannot go below: s >= q, s >= 1e-6 max|x| and s >= 1.4826 median|r| (the
 * median is >= t when at most m/2 of the |r| are below t); products rounded as there. */
static int calm(const acq_despike *d, double mx, size_t m, double xmax, double q)
{
    const double *r = d->r;
    double lb = REL_FLOOR * xmax;
    if (isfinite(q) && q > lb)
        lb = q;
    if (d->thr * lb >= mx)
        return 1;
    double t = mx / (d->thr * MAD_SIGMA);
    for (int k = 0; k < 4 && !(d->thr * (MAD_SIGMA * t) >= mx); k++)
        t = nextafter(t, INFINITY);
    if (!(d->thr * (MAD_SIGMA * t) >= mx))
        return 0;
    size_t below = 0;
    for (size_t j = 0; j < m; j++)
        below += r[j] < t;
    return below <= m / 2;
}

/* The robust scale of the m residuals |r| of x[0..m-1] (the header's formula). */
static double scale(acq_despike *d, const double *r, size_t m, double xmax, double q)
{
    memcpy(d->sc, r, m * sizeof *d->sc);             /* rare: examined chunks only */
    double s = MAD_SIGMA * kth(d->sc, m, m / 2), sum = 0;
    size_t nb = 0;
    for (size_t j = 0; j < m; j++)
        if (r[j] <= d->thr * s) {
            sum += r[j];
            nb++;
        }
    if (nb > 0 && MEAN_SIGMA * sum / (double)nb > s)
        s = MEAN_SIGMA * sum / (double)nb;
    if (isfinite(q) && q > s)
        s = q;
    return fmax(s, REL_FLOOR * xmax);
}

/* Is x[0] a glitch against scale s? Then its prediction is in *pred and its residual in
 * *res. x[-LOOK..LOOK] exist. */
static int glitch(const double *x, double s, double thr, double *pred, double *res)
{
    double r0 = resid(x);
    if (!(fabs(r0) > thr * s))
        return 0;
    double w[2 * LOOK + 1];
    memcpy(w, x - LOOK, sizeof w);
    w[LOOK] = x[0] - r0;
    /* what the signal leaves in r here, outside the glitch's reach (i +- 3..6): a
     * resonance's peak or harmonics at few samples per revolution */
    double loc = 0;
    for (int k = 3; k <= 6; k++)
        loc = fmax(loc, fmax(fabs(resid(w + LOOK - k)), fabs(resid(w + LOOK + k))));
    double lim2 = fmax(NEIGH_SIGMA * s, 3 * loc), lim1 = fmin(lim2, NEIGH_FRAC * fabs(r0));
    /* next to it: a step leaves |r0|/3, a kink (a slope that changes at x_i) |r0|/6 */
    if (!(fabs(resid(w + LOOK - 1)) <= lim1 && fabs(resid(w + LOOK + 1)) <= lim1 &&
          fabs(resid(w + LOOK - 2)) <= lim2 && fabs(resid(w + LOOK + 2)) <= lim2))
        return 0;
    *pred = w[LOOK];
    *res = r0;
    return 1;
}

static int record(acq_despike *d, size_t c, long long idx, double size)
{
    d->count[c]++;
    d->st.nspike++;
    if (d->nev >= ACQ_DESPIKE_LIST)
        return AMB_OK;
    if (d->nev == d->evcap) {
        size_t cap = d->evcap ? 2 * d->evcap : 16;
        acq_despike_event *e = amb_realloc(d->ev, cap, sizeof *e);
        if (!e)
            return AMB_ENOMEM;
        d->ev = e;
        d->evcap = cap;
    }
    d->ev[d->nev++] = (acq_despike_event){ d->T0 + (double)(idx - d->F0) / d->fs, c, size };
    return AMB_OK;
}

/* Decide buffer samples [a, b) of channel c; the segment ends at len if final, and the
 * buffer holds at least LOOK samples past b otherwise. */
static int chunk(acq_despike *d, size_t c, size_t a, size_t b)
{
    double *x = d->buf + c * d->cap;
    const long long sb = d->seg0 - d->base;           /* segment start, buffer index */
    long long lo = (long long)a > sb + 2 ? (long long)a : sb + 2;
    long long hi = (long long)b < (long long)d->len - 2 ? (long long)b : (long long)d->len - 2;
    if (hi - lo < MIN_CHUNK)
        return AMB_OK;
    const size_t m = (size_t)(hi - lo);
    const double *xl = x + lo;
    double *r = d->r, mx, xmax, q;
    d->st.nchunk++;
    if (!acq_despike_screen(xl, m, &mx))
        return AMB_OK;                                /* also a chunk with a NaN */
    d->st.nexam++;
    for (size_t j = 0; j < m; j++)
        r[j] = fabs(resid(xl + j));
    extent(xl, r, m, &xmax, &q);
    if (calm(d, mx, m, xmax, q))
        return AMB_OK;
    double s = scale(d, r, m, xmax, q);
    long long i0 = lo > sb + LOOK ? lo : sb + LOOK,
              i1 = hi < (long long)d->len - LOOK ? hi : (long long)d->len - LOOK;
    for (long long i = i0; i < i1; i++) {
        double p, res;
        if (!(r[i - lo] > d->thr * s) || !glitch(x + i, s, d->thr, &p, &res))
            continue;
        x[i] = p;
        int rc = record(d, c, d->base + i, res);
        if (rc != AMB_OK)
            return rc;
    }
    return AMB_OK;
}

/* Decide every whole chunk the buffer allows (all that is left if final). */
static int decide(acq_despike *d, int final)
{
    while (d->dec < d->len) {
        size_t b = d->dec + ACQ_DESPIKE_CHUNK;
        if (b + LOOK > d->len) {
            if (!final)
                break;
            if (b > d->len)
                b = d->len;
        }
        for (size_t c = 0; c < d->nchan; c++) {
            int rc = chunk(d, c, d->dec, b);
            if (rc != AMB_OK)
                return rc;
        }
        d->dec = b;
    }
    return AMB_OK;
}

static void hand_out(acq_despike *d, acq_despike_out *out)
{
    for (size_t c = 0; c < d->nchan; c++)
        d->xo[c] = d->buf ? d->buf + c * d->cap + d->outp : NULL;
    out->x = d->xo;
    out->n = d->dec - d->outp;
    out->first = d->base + (long long)d->outp;
    out->t0 = d->T0 + (double)(out->first - d->F0) / d->fs;
    d->outp = d->dec;
}

/* Room for n more samples: drop what was handed out (but the LOOK samples the next
 * decisions look back at), then grow. */
static int make_room(acq_despike *d, size_t n)
{
    size_t drop = d->outp > LOOK ? d->outp - LOOK : 0;
    if (drop > 0) {
        for (size_t c = 0; c < d->nchan; c++)
            memmove(d->buf + c * d->cap, d->buf + c * d->cap + drop,
                    (d->len - drop) * sizeof *d->buf);
        d->len -= drop;
        d->dec -= drop;
        d->outp -= drop;
        d->base += (long long)drop;
    }
    if (d->len + n <= d->cap)
        return AMB_OK;
    size_t cap = d->len + n + ACQ_DESPIKE_CHUNK + 8;
    if (cap < 2 * d->cap)
        cap = 2 * d->cap;
    if (d->nchan > (size_t)-1 / cap)
        return AMB_ENOMEM;
    double *nb = amb_alloc(d->nchan * cap, sizeof *nb);
    if (!nb)
        return AMB_ENOMEM;
    for (size_t c = 0; c < d->nchan && d->buf; c++)
        memcpy(nb + c * cap, d->buf + c * d->cap, d->len * sizeof *nb);
    amb_free(d->buf);
    d->buf = nb;
    d->cap = cap;
    return AMB_OK;
}

int acq_despike_feed(acq_despike *d, const double *const *xc, size_t n, long long first,
                     double t0, acq_despike_out *out)
{
    if (n > 0) {
        if (!d->started) {
            d->started = 1;
            d->T0 = t0;
            d->F0 = first;
            d->newseg = 1;
        }
        if (d->newseg || first != d->next) {          /* a new segment */
            d->len = d->dec = d->outp = 0;
            d->base = d->seg0 = first;
            d->newseg = 0;
        }
        int rc = make_room(d, n);
        if (rc != AMB_OK) {
            out->n = 0;
            return rc;
        }
        for (size_t c = 0; c < d->nchan; c++)
            memcpy(d->buf + c * d->cap + d->len, xc[c], n * sizeof *d->buf);
        d->len += n;
        d->next = first + (long long)n;
        if ((rc = decide(d, 0)) != AMB_OK) {
            out->n = 0;
            return rc;
        }
    }
    hand_out(d, out);
    return AMB_OK;
}

int acq_despike_break(acq_despike *d, acq_despike_out *out)
{
    int rc = decide(d, 1);
    hand_out(d, out);
    d->newseg = 1;
    return rc;
}

void acq_despike_stats_get(const acq_despike *d, acq_despike_stats *st)
{
    *st = d->st;
}

long long acq_despike_count(const acq_despike *d, size_t c)
{
    return c < d->nchan ? d->count[c] : 0;
}

const acq_despike_event *acq_despike_events(const acq_despike *d, size_t *n)
{
    *n = d->nev;
    return d->ev;
}
