/* synvec_extract.c - per-revolution angle-domain resampling, FFT and coherent averaging.
 *
 * Resampling kernel (Smith's band-limited interpolation, scaled to the output rate):
 *   y(tau) = sum_i x_i h((tau - t_i) r) r / fs,   h(u) = sinc(u) kaiser(u / KW, beta)
 * with r = min(fs, npts / T) the output rate (points per second) and |u| <= KW. The
 * Kaiser window (beta = 9, KW = 6) puts the transition band of the cutoff-0.5 sinc
 * between about 0.29 and 0.71 cycles per output point: orders up to npts/4 lie in the
 * passband, and the orders that would alias onto them lie in the stopband.
 * The passband response H(nu) = 2 int_0^KW h(u) cos(2 pi nu u) du is tabulated at
 * creation and divided out of each order (nu = n / (T r)).
 */
#include "synvec_extract.h"

#include <fftw3.h>
#include <pthread.h>
#include <limits.h>
#include <math.h>
#include <string.h>

#define KW 6              /* kernel half-width, output points */
#define KRES 512          /* polyphase table: phases per unit of the kernel argument */
#define KRESM 8192        /* master table points per unit (building the polyphase table) */
#define KBETA 9.0         /* Kaiser beta: about -90 dB stopband */
#define NRESP 512         /* H(nu) table points on [0, 0.5] */
#define NU_MAX 0.3        /* highest usable order frequency, cycles per output point */
#define SCALE_Q 1.005     /* kernel scales are powers of this */
#define CHUNK 65536       /* samples per channel appended at a time, at most */
#define TWO_PI (2.0 * M_PI)

/* FFTW's planner is one state of the process, not safe to call from two threads at
 * once (its execute is): plans are made and destroyed under this lock, so that runs can
 * be extracted on worker threads (src/identify_read_par.c). */
static pthread_mutex_t fftw_planner = PTHREAD_MUTEX_INITIALIZER;

struct synvec_extract {
    synvec_params p;
    size_t nchan;
    double fs;
    double *kt, *kd;      /* kernel h(j/KRESM) and its forward difference, j <= KW*KRESM */
    double *hresp;        /* H(nu) at nu = 0.5 j / NRESP */
    double hw_max;        /* s, widest kernel half-width */
    /* samples: buf[c * cap + i] is sample base + i of channel c, i < len */
    double *buf;
    size_t cap, len;
    long long base;
    int started;
    double T0;
    long long F0, next;
    /* knots not yet used as the opening of a revolution */
    acq_angle_knot *kq;
    size_t kqhead, kqlen, kqcap;
    int have_knot;
    double last_knot;     /* s, time of the latest knot queued: later ones come after it */
    /* one revolution */
    double *y;            /* nchan * npts, resampled */
    fftw_complex *F;      /* nchan * (npts/2 + 1) */
    fftw_plan plan;
    double *w;            /* kernel weights */
    size_t wcap;
    /* polyphase table of the kernel at the current (quantised) scale sq: row q (of P)
     * holds the weights of the taps k = 0..ntap-1 of an output point whose position is
     * q/P past a sample, tb the difference to row q+1 (for linear interpolation) */
    double *ta, *tb;
    size_t tcap, tP, tK, tntap;
    long tlev;
    double tsq;
    /* coherent average in progress */
    double complex *acc;  /* nchan * norder */
    double complex *tmp;  /* nchan * norder */
    size_t nacc;
    double acc_t0;
    long long acc_rev0;
    synvec_stats st;
};

/* Modified Bessel function I0 by its power series (converges for all x; x <= 9 here). */
static double bessel_i0(double x)
{
    double sum = 1.0, term = 1.0, q = 0.25 * x * x;
    for (int k = 1; k < 60; k++) {
        term *= q / ((double)k * (double)k);
        sum += term;
        if (term < 1e-17 * sum)
            break;
    }
    return sum;
}

/* h(u); i0b = bessel_i0(KBETA), the window's norm (made once per table) */
static double kernel_exact(double u, double i0b)
{
    if (u >= KW)
        return 0.0;
    double s = u == 0.0 ? 1.0 : sin(M_PI * u) / (M_PI * u), x = u / KW;
    return s * bessel_i0(KBETA * sqrt(1.0 - x * x)) / i0b;
}

static int is_pow2(size_t n)
{
    return n && !(n & (n - 1));
}

int synvec_extract_create(const synvec_params *p, size_t nchan, double fs_hz,
                          synvec_extract **out)
{
    *out = NULL;
    synvec_params q = *p;
    if (q.npts == 0)
        q.npts = 64;
    if (q.norder == 0)
        q.norder = 4;
    if (q.nrev == 0)
        q.nrev = 1;
    if (q.max_period == 0)
        q.max_period = 1.0;
    if (nchan == 0 || !(fs_hz > 0) || !isfinite(fs_hz) || !is_pow2(q.npts) || q.npts < 8 ||
        q.norder * 4 > q.npts || !(q.max_period > 0) || !isfinite(q.max_period) ||
        q.max_period * fs_hz > 1e9 || !(q.lag_s >= 0) || q.lag_s * fs_hz > 1e9)
        return AMB_EINPUT;

    int rc = AMB_ENOMEM;
    synvec_extract *e = amb_calloc(1, sizeof *e);
    if (!e)
        return AMB_ENOMEM;
    e->p = q;
    e->nchan = nchan;
    e->fs = fs_hz;
    e->hw_max = SCALE_Q * KW * fmax(1.0 / fs_hz, q.max_period / (double)q.npts) + 3.0 / fs_hz;
    /* samples a revolution may still need: two periods (knots lag one revolution and a
     * run's first knot waits for its third edge) plus kernel support both sides */
    size_t keep = (size_t)ceil((2.0 * q.max_period + q.lag_s + 2.0 * e->hw_max) * fs_hz) + 16;
    e->cap = 2 * keep + CHUNK;
    const size_t nk = (size_t)KW * KRESM + 2, nb = q.npts / 2 + 1;
    e->kt = amb_alloc(nk, sizeof *e->kt);
    e->kd = amb_alloc(nk, sizeof *e->kd);
    e->hresp = amb_alloc(NRESP + 1, sizeof *e->hresp);
    e->buf = amb_alloc(nchan * e->cap, sizeof *e->buf);
    e->y = amb_alloc(nchan * q.npts, sizeof *e->y);
    e->F = amb_alloc(nchan * nb, sizeof *e->F);
    e->acc = amb_alloc(nchan * q.norder, sizeof *e->acc);
    e->tmp = amb_alloc(nchan * q.norder, sizeof *e->tmp);
    e->wcap = 1024;
    e->w = amb_alloc(e->wcap, sizeof *e->w);
    e->tlev = LONG_MIN;
    if (!e->kt || !e->kd || !e->hresp || !e->buf || !e->y || !e->F || !e->acc || !e->tmp ||
        !e->w)
        goto fail;
    if (nchan > (size_t)-1 / e->cap)
        goto fail;
    const double i0b = bessel_i0(KBETA);
    for (size_t j = 0; j < nk; j++)
        e->kt[j] = kernel_exact((double)j / KRESM, i0b);
    for (size_t j = 0; j + 1 < nk; j++)
        e->kd[j] = e->kt[j + 1] - e->kt[j];
    e->kd[nk - 1] = 0.0;
    /* H(nu) by the trapezoid rule on every 16th point of the table (h is smooth and 0
     * at KW: spectrally accurate); cos(2 pi nu u) by a rotation recurrence */
    for (size_t m = 0; m <= NRESP; m++) {
        const size_t sub = KRESM / 512;
        double nu = 0.5 * (double)m / NRESP, s = 0.5 * e->kt[0];
        double complex z = 1.0, rot = cexp(I * TWO_PI * nu * (double)sub / KRESM);
        for (size_t j = sub; j <= (size_t)KW * KRESM; j += sub) {
            z *= rot;
            if ((j / sub) % 256 == 0)
                z /= cabs(z);
            s += e->kt[j] * creal(z);
        }
        e->hresp[m] = 2.0 * s * (double)sub / KRESM;
    }
    /* plan once, before the arrays are used (docs/develop.md, Style) */
    int n = (int)q.npts;
    pthread_mutex_lock(&fftw_planner);
    e->plan = fftw_plan_many_dft_r2c(1, &n, (int)nchan, e->y, NULL, 1, n, e->F, NULL, 1,
                                     (int)nb, FFTW_ESTIMATE);
    pthread_mutex_unlock(&fftw_planner);
    if (!e->plan)
        goto fail;
    *out = e;
    return AMB_OK;
fail:
    synvec_extract_free(e);
    return rc;
}

synvec_extract *synvec_extract_free(synvec_extract *e)
{
    if (!e)
        return NULL;
    if (e->plan) {
        pthread_mutex_lock(&fftw_planner);
        fftw_destroy_plan(e->plan);
        pthread_mutex_unlock(&fftw_planner);
    }
    amb_free(e->kt);
    amb_free(e->kd);
    amb_free(e->hresp);
    amb_free(e->buf);
    amb_free(e->y);
    amb_free(e->F);
    amb_free(e->acc);
    amb_free(e->tmp);
    amb_free(e->w);
    amb_free(e->ta);
    amb_free(e->tb);
    amb_free(e->kq);
    amb_free(e);
    return NULL;
}

void synvec_extract_stats_get(const synvec_extract *e, synvec_stats *st)
{
    *st = e->st;
}

static int knot_push(synvec_extract *e, const acq_angle_knot *k)
{
    if (e->kqhead > 0 && e->kqhead + e->kqlen == e->kqcap) {
        memmove(e->kq, e->kq + e->kqhead, e->kqlen * sizeof *e->kq);
        e->kqhead = 0;
    }
    if (e->kqhead + e->kqlen == e->kqcap) {
        size_t cap = e->kqcap ? 2 * e->kqcap : 64;
        acq_angle_knot *q = amb_realloc(e->kq, cap, sizeof *q);
        if (!q)
            return AMB_ENOMEM;
        e->kq = q;
        e->kqcap = cap;
    }
    e->kq[e->kqhead + e->kqlen++] = *k;
    e->have_knot = 1;
    e->last_knot = k->t;
    return AMB_OK;
}

static void knot_pop(synvec_extract *e)
{
    e->kqhead++;
    if (--e->kqlen == 0)
        e->kqhead = 0;
}

/* Time of buffer sample i. */
static double buf_time(const synvec_extract *e, double i)
{
    return e->T0 + ((double)(e->base - e->F0) + i) / e->fs;
}

static void average_discard(synvec_extract *e)
{
    e->st.nrev_partial += (long long)e->nacc;
    e->nacc = 0;
}

/* H(nu) by linear interpolation of the table; nu in [0, 0.5]. */
static double response(const synvec_extract *e, double nu)
{
    double v = nu / 0.5 * NRESP;
    size_t j = (size_t)v;
    if (j >= NRESP)
        return e->hresp[NRESP];
    double f = v - (double)j;
    return e->hresp[j] + f * (e->hresp[j + 1] - e->hresp[j]);
}

/* h(u) from the master table (linear interpolation), 0 outside |u| < KW. */
static double kern(const synvec_extract *e, double u)
{
    double v = fabs(u) * KRESM;
    if (!(v < (double)KW * KRESM))
        return 0.0;
    size_t iv = (size_t)v;
    return e->kt[iv] + (v - (double)iv) * e->kd[iv];
}

/* The polyphase table for kernel scale sq (output points per input sample, <= 1):
 * K = ceil(KW / sq) taps either side, P = ceil(KRES sq) phases, so that neighbouring
 * phases are 1/KRES apart in the kernel's argument (linear interpolation between them errs
 * by < 2e-6 of the peak; the master table, 1/KRESM apart, by 100x less); about
 * 2 KW KRES entries whatever the scale. Entry (q, k) is sq h((q/P + K - k) sq). */
static int table_build(synvec_extract *e, long lev, double sq)
{
    const size_t K = (size_t)ceil(KW / sq), ntap = 2 * K + 2;
    size_t P = (size_t)ceil(KRES * sq);
    if (P < 1)
        P = 1;
    const size_t n = P * ntap;
    if (n > e->tcap) {
        double *a = amb_realloc(e->ta, n, sizeof *a);
        if (!a)
            return AMB_ENOMEM;
        e->ta = a;
        double *b = amb_realloc(e->tb, n, sizeof *b);
        if (!b)
            return AMB_ENOMEM;
        e->tb = b;
        e->tcap = n;
    }
    for (size_t q = 0; q <= P; q++)          /* row P only for the differences */
        for (size_t k = 0; k < ntap; k++) {
            double h = kern(e, ((double)q / (double)P + (double)K - (double)k) * sq) * sq;
            if (q < P)
                e->ta[q * ntap + k] = h;
            if (q > 0)
                e->tb[(q - 1) * ntap + k] = h - e->ta[(q - 1) * ntap + k];
        }
    e->tP = P;
    e->tK = K;
    e->tntap = ntap;
    e->tlev = lev;
    e->tsq = sq;
    return AMB_OK;
}

/* Resample the revolution a -> b into e->y, transform, and leave its vectors in e->tmp.
 * The caller has checked that the buffer covers it. */
static int revolution(synvec_extract *e, const acq_angle_knot *a, const acq_angle_knot *b)
{
    const size_t M = e->p.npts, nch = e->nchan, cap = e->cap;
    const double T = b->t - a->t, L = b->theta - a->theta;
    /* kernel scale: output points per input sample, min(1, npts / (T fs)), quantised to
     * steps of 0.5% so the table is rebuilt only when the speed has moved that much (the
     * cutoff need not follow the speed closely: the transition band is 0.29-0.71) */
    double step = fmin(1.0, (double)M / (T * e->fs));
    long lev = lround(log(step) / log(SCALE_Q));
    if (lev > 0)
        lev = 0;
    if (lev != e->tlev) {
        int rc = table_build(e, lev, fmin(1.0, pow(SCALE_Q, (double)lev)));
        if (rc != AMB_OK)
            return rc;
    }
    const double r = e->tsq * e->fs;                  /* output rate of the kernel, 1/s */
    const size_t P = e->tP, K = e->tK, ntap = e->tntap;
    const double origin = (double)(e->base - e->F0);
    if (ntap > e->wcap) {
        double *w = amb_realloc(e->w, ntap, sizeof *w);
        if (!w)
            return AMB_ENOMEM;
        e->w = w;
        e->wcap = ntap;
    }
    /* the angle map of acq_angle.h as a cubic in u = (t - ta)/D, relative to theta_a:
     * theta - theta_a = c1 u + c2 u^2 + c3 u^3 (Hermite form expanded) */
    const double D = T, c1 = D * a->omega, c2 = 3 * L - 2 * D * a->omega - D * b->omega,
                 c3 = -2 * L + D * a->omega + D * b->omega;
    double *w = e->w, u = 0.0;
    for (size_t j = 0; j < M; j++) {
        /* u at theta_j: Newton from the last point plus one step */
        const double phj = L * (double)j / (double)M;
        for (int it = 0; it < 8; it++) {
            double f = ((c3 * u + c2) * u + c1) * u - phj, d = (3 * c3 * u + 2 * c2) * u + c1;
            double du = f / d;
            u -= du;
            if (fabs(du) < 1e-14)
                break;
        }
        const double tau = a->t + u * D;
        if (j + 1 < M)
            u += (L / (double)M) / ((3 * c3 * u + 2 * c2) * u + c1);
        const double pos = (tau - e->T0) * e->fs - origin;  /* fractional buffer index */
        const double fl = floor(pos), qf = (pos - fl) * (double)P;
        size_t q = (size_t)qf;
        double f = qf - (double)q;
        if (q >= P)
            q = P - 1, f = 1.0;
        /* taps lo .. lo + ntap - 1, clipped to the buffer (the clipped ones are ~0) */
        long lo = (long)fl - (long)K, k0 = lo < 0 ? -lo : 0;
        long k1 = (long)ntap;
        if (lo + k1 > (long)e->len)
            k1 = (long)e->len - lo;
        const double *ta = e->ta + q * ntap, *tb = e->tb + q * ntap;
        for (long k = k0; k < k1; k++)
            w[k] = ta[k] + f * tb[k];
        const size_t nt = k1 > k0 ? (size_t)(k1 - k0) : 0;
        const double *wk = w + k0;
        for (size_t c = 0; c < nch; c++) {
            const double *x = e->buf + c * cap + lo + k0;
            double s0 = 0, s1 = 0, s2 = 0, s3 = 0;    /* four chains: no FP reassociation */
            size_t k = 0;
            for (; k + 4 <= nt; k += 4) {
                s0 += wk[k] * x[k];
                s1 += wk[k + 1] * x[k + 1];
                s2 += wk[k + 2] * x[k + 2];
                s3 += wk[k + 3] * x[k + 3];
            }
            for (; k < nt; k++)
                s0 += wk[k] * x[k];
            e->y[c * M + j] = (s0 + s1) + (s2 + s3);
        }
    }
    fftw_execute(e->plan);
    const size_t nb = M / 2 + 1, N = e->p.norder;
    for (size_t n = 1; n <= N; n++) {
        double nu = (double)n / (T * r);              /* order n, cycles per output point */
        int high = nu > NU_MAX;
        double g = high ? NAN : 2.0 / ((double)M * response(e, nu));  /* X = 2 F / M / H */
        if (high)
            e->st.nhigh++;
        for (size_t c = 0; c < nch; c++) {
            const fftw_complex *f = &e->F[c * nb + n];
            e->tmp[c * N + n - 1] = high ? NAN : g * *f;   /* fftw_complex is C99 complex here */
        }
    }
    return AMB_OK;
}

static int average_add(synvec_extract *e, const acq_angle_knot *a, const acq_angle_knot *b,
                       synvec_list *out)
{
    const size_t per = e->nchan * e->p.norder;
    if (e->nacc == 0) {
        memset(e->acc, 0, per * sizeof *e->acc);
        e->acc_t0 = a->t;
        e->acc_rev0 = llround(a->theta / TWO_PI);
    }
    for (size_t i = 0; i < per; i++)
        e->acc[i] += e->tmp[i];
    if (++e->nacc < e->p.nrev)
        return AMB_OK;
    const double nr = (double)e->nacc;
    for (size_t i = 0; i < per; i++)
        e->tmp[i] = e->acc[i] / nr;
    synvec_rev v = {
        .t = 0.5 * (e->acc_t0 + b->t), .speed = TWO_PI * nr / (b->t - e->acc_t0),
        .t_start = e->acc_t0, .t_end = b->t, .nrev = e->nacc, .rev0 = e->acc_rev0,
        .nchan = e->nchan, .norder = e->p.norder, .X = e->tmp,
    };
    int rc = synvec_list_push(out, &v);
    if (rc == AMB_OK)
        e->st.nrev_used += (long long)e->nacc;
    e->nacc = 0;
    return rc;
}

/* Every revolution the queue and the buffer allow. final: revolutions not covered by
 * the samples will never be, drop them. */
static int process(synvec_extract *e, int final, synvec_list *out)
{
    while (e->kqlen >= 2) {
        const acq_angle_knot a = e->kq[e->kqhead], b = e->kq[e->kqhead + 1];
        if (b.start) {                                /* a run ended at a */
            average_discard(e);
            knot_pop(e);
            continue;
        }
        const double T = b.t - a.t;
        if (e->len == 0 && !final)
            break;
        if (!(T > 0) || T > e->p.max_period || e->len == 0) {
            e->st.nrev_dropped++;
            average_discard(e);
            knot_pop(e);
            continue;
        }
        /* kernel support: KW output spacings (scale quantised by <= 0.25%) plus 2 samples */
        const double r = fmin(e->fs, (double)e->p.npts / T), hw = SCALE_Q * KW / r + 3.0 / e->fs;
        if (a.t - hw < buf_time(e, 0)) {              /* its start is gone */
            e->st.nrev_dropped++;
            average_discard(e);
            knot_pop(e);
            continue;
        }
        if (b.t + hw > buf_time(e, (double)e->len - 1)) {
            if (!final)
                break;                                /* wait for samples */
            e->st.nrev_dropped++;
            average_discard(e);
            knot_pop(e);
            continue;
        }
        int rc = revolution(e, &a, &b);
        if (rc == AMB_OK)
            rc = average_add(e, &a, &b, out);
        if (rc != AMB_OK)
            return rc;
        knot_pop(e);
    }
    return AMB_OK;
}

/* Drop buffered samples no revolution can need any more. Knots arrive in time order, so
 * the oldest sample still needed is the kernel support before the queue's first knot,
 * or, with an empty queue, before the latest knot seen (a later one can only be later);
 * before any knot, two periods back from the newest sample (a run's first knot waits
 * for its third edge). Called when the buffer is full, so the memmove is rare. */
static void trim(synvec_extract *e)
{
    if (e->len == 0)
        return;
    double keep;
    if (e->kqlen > 0)
        keep = e->kq[e->kqhead].t;
    else if (e->have_knot)
        keep = e->last_knot;
    else
        keep = buf_time(e, (double)e->len - 1) - 2.0 * e->p.max_period - e->p.lag_s;
    keep -= e->hw_max + 2.0 / e->fs;
    double d = floor((keep - buf_time(e, 0)) * e->fs);
    if (!(d > 0))
        return;
    size_t drop = d >= (double)e->len ? e->len : (size_t)d;
    for (size_t c = 0; c < e->nchan; c++)
        memmove(e->buf + c * e->cap, e->buf + c * e->cap + drop,
                (e->len - drop) * sizeof *e->buf);
    e->len -= drop;
    e->base += (long long)drop;
}

int synvec_extract_feed(synvec_extract *e, const double *x, size_t stride, size_t n,
                        long long first, double t0, const acq_angle_knot *knots,
                        size_t nk, synvec_list *out, amb_diag *diag)
{
    enum { NPTR = 64 };
    const double *ptr[NPTR] = { 0 }, **xc = ptr;
    if (e->nchan > NPTR && !(xc = amb_alloc(e->nchan, sizeof *xc)))
        return AMB_ENOMEM;
    for (size_t c = 0; c < e->nchan; c++)
        xc[c] = x ? x + c * stride : NULL;
    int rc = synvec_extract_feedv(e, xc, n, first, t0, knots, nk, out, diag);
    if (xc != ptr)
        amb_free(xc);
    return rc;
}

int synvec_extract_feedv(synvec_extract *e, const double *const *xc, size_t n,
                         long long first, double t0, const acq_angle_knot *knots,
                         size_t nk, synvec_list *out, amb_diag *diag)
{
    if (out->nchan != e->nchan || out->norder != e->p.norder)
        return amb_diag_set(diag, 0, 0, "synchronous-vector list has %zu channels x %zu "
                            "orders; expected %zu x %zu", out->nchan, out->norder,
                            e->nchan, e->p.norder);
    int rc;
    for (size_t k = 0; k < nk; k++)
        if ((rc = knot_push(e, &knots[k])) != AMB_OK)
            return rc;
    if (n > 0) {
        if (!e->started) {
            e->started = 1;
            e->T0 = t0;
            e->F0 = first;
            e->base = e->next = first;
        }
        if (first != e->next) {                       /* lost samples: start afresh */
            e->len = 0;
            e->base = first;
            average_discard(e);
        }
    }
    size_t i = 0;
    do {
        if (n > 0 && e->len == e->cap) {
            trim(e);
            if (e->len == e->cap) {                   /* nothing can use them: make room */
                size_t drop = e->cap / 4;
                for (size_t c = 0; c < e->nchan; c++)
                    memmove(e->buf + c * e->cap, e->buf + c * e->cap + drop,
                            (e->len - drop) * sizeof *e->buf);
                e->len -= drop;
                e->base += (long long)drop;
            }
        }
        size_t m = n - i;
        if (m > e->cap - e->len)
            m = e->cap - e->len;
        if (m > CHUNK)
            m = CHUNK;
        for (size_t c = 0; c < e->nchan && m > 0; c++)
            memcpy(e->buf + c * e->cap + e->len, xc[c] + i, m * sizeof *e->buf);
        e->len += m;
        i += m;
        if ((rc = process(e, 0, out)) != AMB_OK)
            return rc;
    } while (i < n);
    if (n > 0)
        e->next = first + (long long)n;
    return AMB_OK;
}

int synvec_extract_finish(synvec_extract *e, const acq_angle_knot *knots, size_t nk,
                          synvec_list *out, amb_diag *diag)
{
    int rc = synvec_extract_feed(e, NULL, 0, 0, e->next, 0.0, knots, nk, out, diag);
    if (rc == AMB_OK)
        rc = process(e, 1, out);
    if (rc == AMB_OK)
        average_discard(e);
    return rc;
}
