/* spectrum.c - streaming short-time Fourier transform with amplitude scaling. */
#include "spectrum.h"

#include <fftw3.h>
#include <math.h>
#include <string.h>

static const struct { const char *name; spectrum_window w; } windows[] = {
    { "rect", SPECTRUM_RECT }, { "hann", SPECTRUM_HANN }, { "hamming", SPECTRUM_HAMMING },
    { "blackman-harris", SPECTRUM_BLACKMAN_HARRIS }, { "flattop", SPECTRUM_FLATTOP },
};

/* Cosine-sum windows w(n) = sum_k (-1)^k a_k cos(2 pi k n / N), periodic (DFT-even).
 * Blackman-Harris 4-term (Harris 1978, -92 dB); flat top as in MATLAB's flattopwin. */
static const double coef[][5] = {
    [SPECTRUM_RECT] = { 1, 0, 0, 0, 0 },
    [SPECTRUM_HANN] = { 0.5, 0.5, 0, 0, 0 },
    [SPECTRUM_HAMMING] = { 0.54, 0.46, 0, 0, 0 },
    [SPECTRUM_BLACKMAN_HARRIS] = { 0.35875, 0.48829, 0.14128, 0.01168, 0 },
    [SPECTRUM_FLATTOP] = { 0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368 },
};

int spectrum_window_parse(const char *name, spectrum_window *w)
{
    for (size_t i = 0; i < sizeof windows / sizeof windows[0]; i++)
        if (strcmp(windows[i].name, name) == 0) {
            *w = windows[i].w;
            return AMB_OK;
        }
    return AMB_EINPUT;
}

const char *spectrum_window_name(spectrum_window w)
{
    for (size_t i = 0; i < sizeof windows / sizeof windows[0]; i++)
        if (windows[i].w == w)
            return windows[i].name;
    return NULL;
}

struct spectrum {
    size_t nfft, hop, nbin;
    size_t nft;           /* transform length, pad nfft */
    size_t jlo;           /* full: the first bin returned, from -nft/2 (0: all) */
    int full;             /* z = x + i y, two-sided */
    double fs;
    int nterm;            /* the window's cosine terms: main lobe +-nterm frame bins */
    double *win, sumw;
    double mean_x, mean_y;/* of the last frame, channel units */
    double *buf, *sbuf;   /* queued samples and speeds, from head to len */
    double *ybuf;         /* full: queued y samples */
    size_t head, len, cap;
    int started;
    double T0;
    long long F0, next;
    long long base;       /* log index of buf[0] */
    double *in;           /* real: nft */
    fftw_complex *cin;    /* full: nft */
    fftw_complex *out;    /* real: nft/2 + 1; full: nft (the FFT's; nbin of them returned) */
    fftw_plan plan;
};

static int is_pow2(size_t n)
{
    return n && !(n & (n - 1));
}

spectrum *spectrum_free(spectrum *s)
{
    if (!s)
        return NULL;
    if (s->plan)
        fftw_destroy_plan(s->plan);
    amb_free(s->win);
    amb_free(s->buf);
    amb_free(s->sbuf);
    amb_free(s->ybuf);
    amb_free(s->cin);
    amb_free(s->in);
    amb_free(s->out);
    amb_free(s);
    return NULL;
}

int spectrum_create(const spectrum_params *p, double fs_hz, spectrum **out)
{
    *out = NULL;
    size_t nfft = p->nfft ? p->nfft : 4096, pad = p->pad ? p->pad : 1;
    if (!is_pow2(nfft) || nfft < 16 || nfft > ((size_t)1 << 26) || !is_pow2(pad) || pad > 16 ||
        (p->full != 0 && p->full != 1) || !(p->overlap >= 0) || !(p->fmax_hz >= 0) ||
        !(p->overlap <= 0.95) || !(fs_hz > 0) || !isfinite(fs_hz) ||
        !spectrum_window_name(p->window))
        return AMB_EINPUT;
    spectrum *s = amb_calloc(1, sizeof *s);
    if (!s)
        return AMB_ENOMEM;
    s->nfft = nfft;
    s->nft = nfft * pad;
    s->full = p->full;
    s->nbin = s->full ? s->nft : s->nft / 2 + 1;
    if (p->fmax_hz > 0) {
        /* the bins up to fmax and one beyond it (a value interpolated at fmax needs it) */
        double km = ceil(p->fmax_hz / (fs_hz / (double)s->nft)) + 1;
        if (s->full && 2 * km + 1 < (double)s->nft) {
            s->nbin = 2 * (size_t)km + 1;
            s->jlo = s->nft / 2 - (size_t)km;
        } else if (!s->full && km + 1 < (double)s->nbin) {
            s->nbin = (size_t)km + 1;
        }
    }
    s->hop = (size_t)llround((double)nfft * (1.0 - p->overlap));
    if (s->hop < 1)
        s->hop = 1;
    s->fs = fs_hz;
    s->win = amb_alloc(nfft, sizeof *s->win);
    if (s->full)
        s->cin = amb_calloc(s->nft, sizeof *s->cin);
    else
        s->in = amb_calloc(s->nft, sizeof *s->in);   /* beyond nfft: the zero padding */
    s->out = amb_alloc(s->full ? s->nft : s->nft / 2 + 1, sizeof *s->out);   /* all bins */
    if (!s->win || !(s->in || s->cin) || !s->out) {
        spectrum_free(s);
        return AMB_ENOMEM;
    }
    const double *a = coef[p->window];
    for (int k = 0; k < 5; k++)
        if (a[k] != 0)
            s->nterm = k + 1;
    s->sumw = 0;
    for (size_t n = 0; n < nfft; n++) {
        double v = 0, x = 2.0 * M_PI * (double)n / (double)nfft;
        for (int k = 0; k < 5; k++)
            v += (k % 2 ? -a[k] : a[k]) * cos(k * x);
        s->win[n] = v;
        s->sumw += v;
    }
    s->plan = s->full ? fftw_plan_dft_1d((int)s->nft, s->cin, s->out, FFTW_FORWARD, FFTW_ESTIMATE)
                      : fftw_plan_dft_r2c_1d((int)s->nft, s->in, s->out, FFTW_ESTIMATE);
    if (!s->plan) {
        spectrum_free(s);
        return AMB_ENOMEM;
    }
    *out = s;
    return AMB_OK;
}

size_t spectrum_nbin(const spectrum *s)
{
    return s->nbin;
}

double spectrum_df(const spectrum *s)
{
    return s->fs / (double)s->nft;
}

double spectrum_f0(const spectrum *s)
{
    return s->full ? -(double)(s->nbin / 2) * spectrum_df(s) : 0.0;
}

double spectrum_lobe_hz(const spectrum *s)
{
    return (double)s->nterm * s->fs / (double)s->nfft;
}

void spectrum_mean(const spectrum *s, double *mx, double *my)
{
    *mx = s->mean_x;
    if (my)
        *my = s->mean_y;
}

size_t spectrum_peak_bin(const double *amp, size_t nbin, double f0, double df, double lobe_hz,
                         double fmax)
{
    size_t kp = nbin;
    for (size_t k = 0; k < nbin; k++) {
        double f = fabs(f0 + (double)k * df);
        if (f >= lobe_hz * (1 - 1e-9) && f <= fmax && (kp == nbin || amp[k] > amp[kp]))
            kp = k;
    }
    return kp;
}

int spectrum_feed(spectrum *s, const double *x, const double *speed, size_t n,
                  long long first, double t0)
{
    return spectrum_feed_xy(s, x, NULL, speed, n, first, t0);
}

/* Room for len + n queued samples in buf, sbuf (and ybuf). */
static int reserve(spectrum *s, size_t n)
{
    if (s->len + n <= s->cap)
        return AMB_OK;
    size_t cap = s->len + n;
    double *b = amb_realloc(s->buf, cap, sizeof *b);
    if (!b)
        return AMB_ENOMEM;
    s->buf = b;
    double *sb = amb_realloc(s->sbuf, cap, sizeof *sb);
    if (!sb)
        return AMB_ENOMEM;
    s->sbuf = sb;
    if (s->full) {
        double *yb = amb_realloc(s->ybuf, cap, sizeof *yb);
        if (!yb)
            return AMB_ENOMEM;
        s->ybuf = yb;
    }
    s->cap = cap;
    return AMB_OK;
}

int spectrum_feed_xy(spectrum *s, const double *x, const double *y, const double *speed,
                     size_t n, long long first, double t0)
{
    if (s->full && !y)
        return AMB_EINPUT;
    if (n == 0)
        return AMB_OK;
    if (!s->started) {
        s->started = 1;
        s->T0 = t0;
        s->F0 = first;
        s->next = s->base = first;
    }
    if (first != s->next) {                   /* lost samples: frames restart */
        s->head = s->len = 0;
        s->base = first;
    }
    if (s->head > 0) {                        /* compact: keep memory to one frame + n */
        memmove(s->buf, s->buf + s->head, (s->len - s->head) * sizeof *s->buf);
        memmove(s->sbuf, s->sbuf + s->head, (s->len - s->head) * sizeof *s->sbuf);
        if (s->full)
            memmove(s->ybuf, s->ybuf + s->head, (s->len - s->head) * sizeof *s->ybuf);
        s->len -= s->head;
        s->base += (long long)s->head;
        s->head = 0;
    }
    int rc = reserve(s, n);
    if (rc != AMB_OK)
        return rc;
    memcpy(s->buf + s->len, x, n * sizeof *x);
    if (s->full)
        memcpy(s->ybuf + s->len, y, n * sizeof *y);
    if (speed)
        memcpy(s->sbuf + s->len, speed, n * sizeof *speed);
    else
        for (size_t i = 0; i < n; i++)
            s->sbuf[s->len + i] = NAN;
    s->len += n;
    s->next = first + (long long)n;
    return AMB_OK;
}

int spectrum_next(spectrum *s, double *amp, double *t, double *speed)
{
    if (s->len - s->head < s->nfft)
        return AMB_EOF;
    const double *x = s->buf + s->head, *w = s->sbuf + s->head;
    double ws = 0, mx = 0, my = 0;
    size_t nw = 0;
    for (size_t i = 0; i < s->nfft; i++) {
        mx += x[i];
        if (s->full) {
            my += s->ybuf[s->head + i];
            s->cin[i][0] = x[i] * s->win[i];
            s->cin[i][1] = s->ybuf[s->head + i] * s->win[i];
        } else {
            s->in[i] = x[i] * s->win[i];
        }
        if (!isnan(w[i])) {
            ws += w[i];
            nw++;
        }
    }
    s->mean_x = mx / (double)s->nfft;
    s->mean_y = s->full ? my / (double)s->nfft : 0;
    fftw_execute(s->plan);
    const double g = 2.0 / s->sumw;           /* a sinusoid of amplitude A reads A */
    if (s->full) {
        /* a circle of radius R reads R: no factor 2; bin j is at frequency
         * (jlo + j - nft/2) df, FFT bin (jlo + j + nft/2) mod nft */
        for (size_t j = 0; j < s->nbin; j++) {
            size_t k = (s->jlo + j + s->nft / 2) % s->nft;
            amp[j] = hypot(s->out[k][0], s->out[k][1]) / s->sumw;
        }
    } else {
        for (size_t k = 0; k < s->nbin; k++) {
            double m = hypot(s->out[k][0], s->out[k][1]);
            amp[k] = (k == 0 || k == s->nft / 2) ? m / s->sumw : m * g;
        }
    }
    *t = s->T0 + ((double)(s->base + (long long)s->head - s->F0) +
                  0.5 * (double)(s->nfft - 1)) / s->fs;
    *speed = nw ? ws / (double)nw : NAN;
    s->head += s->hop;                        /* hop <= nfft <= len - head */
    return AMB_OK;
}

void spectrum_map_release(spectrum_map *m)
{
    if (!m)
        return;
    amb_free(m->t);
    amb_free(m->speed);
    amb_free(m->amp);
    memset(m, 0, sizeof *m);
}

int spectrum_compute(const spectrum_params *p, double fs_hz, const double *x,
                     const double *speed, size_t n, double t0, spectrum_map *out)
{
    spectrum_params q = *p;
    q.full = 0;
    return spectrum_compute_xy(&q, fs_hz, x, NULL, speed, n, t0, out);
}

int spectrum_compute_xy(const spectrum_params *p, double fs_hz, const double *x,
                        const double *y, const double *speed, size_t n, double t0,
                        spectrum_map *out)
{
    memset(out, 0, sizeof *out);
    spectrum *s = NULL;
    spectrum_params q = *p;
    q.full = y != NULL;
    int rc = spectrum_create(&q, fs_hz, &s);
    if (rc != AMB_OK)
        return rc;
    size_t nf = n >= s->nfft ? 1 + (n - s->nfft) / s->hop : 0;
    out->nbin = s->nbin;
    out->df = spectrum_df(s);
    out->f0 = spectrum_f0(s);
    rc = AMB_ENOMEM;
    out->t = amb_alloc(nf, sizeof *out->t);
    out->speed = amb_alloc(nf, sizeof *out->speed);
    out->amp = amb_alloc(nf * s->nbin, sizeof *out->amp);
    if (!out->t || !out->speed || !out->amp)
        goto done;
    /* feed in frame-sized pieces: memory stays at two frames whatever n is */
    size_t i = 0, f = 0;
    while (f < nf) {
        size_t m = n - i < s->nfft ? n - i : s->nfft;
        if (m > 0 && (rc = spectrum_feed_xy(s, x + i, y ? y + i : NULL, speed ? speed + i : NULL,
                                            m, (long long)i, t0 + (double)i / fs_hz)) != AMB_OK)
            goto done;
        i += m;
        while (f < nf && spectrum_next(s, out->amp + f * s->nbin, &out->t[f],
                                       &out->speed[f]) == AMB_OK)
            f++;
        if (m == 0)
            break;
    }
    out->nframe = f;
    rc = AMB_OK;
done:
    spectrum_free(s);
    if (rc != AMB_OK)
        spectrum_map_release(out);
    return rc;
}

double spectrum_amp_at(const double *amp, size_t nbin, double df, double f)
{
    if (!(f >= 0) || !(df > 0) || f > df * (double)(nbin - 1) * (1 + 1e-12))
        return NAN;
    double k = f / df, best = 0;
    long lo = (long)ceil(k - 1.0), hi = (long)floor(k + 1.0);
    if (lo < 0)
        lo = 0;
    if (hi > (long)nbin - 1)
        hi = (long)nbin - 1;
    for (long j = lo; j <= hi; j++)
        if (amp[j] > best)
            best = amp[j];
    return best;
}

double spectrum_full_amp_at(const double *amp, size_t nbin, double df, double f)
{
    double h = (double)(nbin / 2) * df;
    if (!(df > 0) || !(f >= -h) || f > h - df * (1 - 1e-12))
        return NAN;
    /* the bins from -h: the one-sided search on the shifted axis */
    return spectrum_amp_at(amp, nbin, df, f + h);
}
