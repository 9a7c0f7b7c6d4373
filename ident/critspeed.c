/* critspeed.c - critical speeds, half-power amplification factors and separation
 * margins from 1X vectors against speed (method in critspeed.h). */
#include "critspeed.h"
#include "critspeed_smooth.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Work arrays of one monotonic segment, sorted by speed. */
typedef struct seg {
    size_t m;
    double *w, *a, *ph, *t, *as;   /* speed, |X|, unwrapped arg X, time, smoothed |X| */
} seg;

typedef struct peaks {
    critspeed_peak *p;
    size_t n, cap;
} peaks;

static int peaks_push(peaks *pk, const critspeed_peak *p)
{
    if (pk->n == pk->cap) {
        size_t cap = pk->cap ? 2 * pk->cap : 8;
        critspeed_peak *q = amb_realloc(pk->p, cap, sizeof *q);
        if (!q)
            return AMB_ENOMEM;
        pk->p = q;
        pk->cap = cap;
    }
    pk->p[pk->n++] = *p;
    return AMB_OK;
}

/* Median of v[0..n-1] (n >= 1; v is reordered): the sorted order's middle value(s) by
 * selection (Hoare's, median-of-three pivots), the same value as a full sort gives. */
static double median(double *v, size_t n)
{
    size_t k = n / 2, lo = 0, hi = n - 1;
    while (lo < hi) {                     /* v[k] into place: v[<k] <= v[k] <= v[>k] */
        size_t mid = lo + (hi - lo) / 2;
        double a = v[lo], b = v[mid], c = v[hi];
        double piv = a < b ? (b < c ? b : a < c ? c : a) : (a < c ? a : b < c ? c : b);
        size_t i = lo, j = hi;
        while (i <= j) {
            while (v[i] < piv)
                i++;
            while (v[j] > piv)
                j--;
            if (i <= j) {
                double t = v[i];
                v[i] = v[j];
                v[j] = t;
                i++;
                if (j == 0)
                    break;
                j--;
            }
        }
        if (k <= j)
            hi = j;
        else if (k >= i)
            lo = i;
        else
            break;
    }
    if (n % 2)
        return v[k];
    double below = v[0];                  /* the largest of v[0..k-1] */
    for (size_t i = 1; i < k; i++)
        below = v[i] > below ? v[i] : below;
    return 0.5 * (below + v[k]);
}

/* Linear interpolation of y at speed v within the sorted segment. */
static double interp(const seg *s, const double *y, double v)
{
    if (v <= s->w[0])
        return y[0];
    for (size_t k = 1; k < s->m; k++)
        if (v <= s->w[k]) {
            double dw = s->w[k] - s->w[k - 1];
            return dw > 0 ? y[k - 1] + (y[k] - y[k - 1]) * (v - s->w[k - 1]) / dw : y[k];
        }
    return y[s->m - 1];
}

/* Where the smoothed amplitude falls to level, walking from peak index j in direction
 * step (-1, +1); NaN if the run ends or climbs above top first. */
static double half_power(const seg *s, size_t j, int step, double level, double top)
{
    for (long k = (long)j + step; k >= 0 && k < (long)s->m; k += step) {
        double ak = s->as[k];
        if (ak > top)
            return NAN;
        if (ak < level) {
            long k0 = k - step;            /* the point before, above the level */
            double a0 = s->as[k0], w0 = s->w[k0];
            return w0 + (level - a0) / (ak - a0) * (s->w[k] - w0);
        }
    }
    return NAN;
}

static void margins(const critspeed_params *p, critspeed_peak *q)
{
    q->sm = q->sm_req = NAN;
    q->sm_ok = -1;
    if (!(p->op_hi > 0))
        return;
    const double lo = p->op_lo, hi = p->op_hi, N = q->speed;
    int below = N < lo, above = N > hi;
    if (below)
        q->sm = (lo - N) / lo;
    else if (above)
        q->sm = (N - hi) / hi;
    else
        q->sm = -fmin(lo > 0 ? (N - lo) / lo : INFINITY, (hi - N) / hi);
    /* API 684 / API 617: none below AF 2.5, else 17 (1 - 1/(AF - 1.5)) % capped at 16%
     * (below the range) or 10 + 17 (1 - 1/(AF - 1.5)) % capped at 26% (above). */
    if (isnan(q->af)) {
        if (q->sm >= (below ? 0.16 : 0.26))
            q->sm_ok = 1;
        return;
    }
    if (q->af < 2.5) {
        q->sm_req = 0.0;
        q->sm_ok = 1;
        return;
    }
    double f = 0.17 * (1.0 - 1.0 / (q->af - 1.5));
    q->sm_req = below ? fmin(0.16, f) : above ? fmin(0.26, 0.10 + f)
                      : fmin(0.16, f);   /* inside the range: never met */
    q->sm_ok = q->sm >= q->sm_req;
}

/* Peaks of one segment, sorted by speed, going in direction dir. */
static int segment_peaks(const critspeed_params *p, seg *s, int dir, double *tmp, peaks *out)
{
    const size_t m = s->m;
    if (m < 5)
        return AMB_OK;
    /* smoothing half-width: given, else 2 median speed steps */
    for (size_t k = 1; k < m; k++)
        tmp[k - 1] = s->w[k] - s->w[k - 1];
    double step = median(tmp, m - 1);
    if (!(step > 0))
        step = (s->w[m - 1] - s->w[0]) / (double)(m - 1);
    double hw = p->smooth > 0 ? p->smooth : 2.0 * step;
    /* local quadratic fit at each point (a Savitzky-Golay filter for uneven steps; in
     * O(m) by running sums, critspeed_smooth.h) */
    double *d = tmp, *y = tmp + m, cnt = 0;
    critspeed_smooth(s->w, s->a, m, hw, tmp, s->as, &cnt);
    /* noise: MAD of the residual, corrected for the fit's leverage (~3 / points) */
    for (size_t j = 0; j < m; j++)
        tmp[j] = fabs(s->a[j] - s->as[j]);
    double mpts = cnt / (double)m, lev = fmin(0.8, 3.0 / mpts);
    double sigma = 1.4826 * median(tmp, m) / sqrt(1.0 - lev);
    const double minprom = p->min_prominence > 0 ? p->min_prominence : 0.1;
    const double band = p->top > 0 ? p->top : 0.98;

    for (size_t j = 1; j + 1 < m; j++) {
        const double aj = s->as[j];
        if (!(aj > s->as[j - 1] && aj >= s->as[j + 1]))
            continue;
        double lmin = aj, rmin = aj;
        for (size_t k = j; k-- > 0 && s->as[k] <= aj;)
            lmin = fmin(lmin, s->as[k]);
        for (size_t k = j + 1; k < m && s->as[k] <= aj; k++)
            rmin = fmin(rmin, s->as[k]);
        double prom = aj - fmax(lmin, rmin);
        if (prom < minprom * aj || prom < 4.0 * sigma)
            continue;
        /* sub-step peak: LS parabola through the raw points above top x the peak, at
         * least 5 (see critspeed.h; tests/cli/critical-model.sh measures the bias) */
        size_t lo = j, hi = j;
        while (lo > 0 && s->as[lo - 1] >= band * aj)
            lo--;
        while (hi + 1 < m && s->as[hi + 1] >= band * aj)
            hi++;
        while (hi - lo + 1 < 5 && (lo > 0 || hi + 1 < m)) {
            if (lo > 0)
                lo--;
            if (hi - lo + 1 < 5 && hi + 1 < m)
                hi++;
        }
        size_t nk = hi - lo + 1;
        const double sc = s->w[hi] - s->w[lo] > 0 ? s->w[hi] - s->w[lo] : 1.0;
        for (size_t k = 0; k < nk; k++) {
            d[k] = (s->w[lo + k] - s->w[j]) / sc;
            y[k] = s->a[lo + k];
        }
        double c[3], Nc = s->w[j], amp = aj;
        if (critspeed_smooth_quad(d, y, nk, c) && c[2] < 0) {
            double dv = -c[1] / (2 * c[2]);
            if (s->w[j] + dv * sc >= s->w[lo] && s->w[j] + dv * sc <= s->w[hi]) {
                Nc = s->w[j] + dv * sc;
                amp = c[0] - c[1] * c[1] / (4 * c[2]);
            }
        }
        critspeed_peak q;
        memset(&q, 0, sizeof q);
        q.dir = dir;
        q.speed = Nc;
        q.amp = amp;
        q.t = interp(s, s->t, Nc);
        q.phase = interp(s, s->ph, Nc);
        q.phase = atan2(sin(q.phase), cos(q.phase));
        const double level = amp / sqrt(2.0), top = fmax(amp, aj);
        q.n1 = half_power(s, j, -1, level, top);
        q.n2 = half_power(s, j, +1, level, top);
        q.af = q.dphase = NAN;
        if (!isnan(q.n1) && !isnan(q.n2) && q.n2 > q.n1) {
            q.af = Nc / (q.n2 - q.n1);
            q.dphase = interp(s, s->ph, q.n2) - interp(s, s->ph, q.n1);
        }
        margins(p, &q);
        int rc = peaks_push(out, &q);
        if (rc != AMB_OK)
            return rc;
    }
    return AMB_OK;
}

typedef struct { double w; size_t i; } keyed;

static int cmp_keyed(const void *a, const void *b)
{
    const keyed *x = a, *y = b;
    if (x->w != y->w)
        return (x->w > y->w) - (x->w < y->w);
    return (x->i > y->i) - (x->i < y->i);   /* stable */
}

/* 1 if ks[0..m-1] is in cmp_keyed's order already (a model's speeds usually are). */
static int keyed_sorted(const keyed *ks, size_t m)
{
    for (size_t j = 1; j < m; j++)
        if (cmp_keyed(&ks[j - 1], &ks[j]) > 0)
            return 0;
    return 1;
}

static int cmp_peak_t(const void *a, const void *b)
{
    double x = ((const critspeed_peak *)a)->t, y = ((const critspeed_peak *)b)->t;
    return (x > y) - (x < y);
}

int critspeed_find(const critspeed_params *p, const double *speed, const double *t,
                   const double complex *X, size_t xstride, size_t n,
                   critspeed_peak **out, size_t *npeak, amb_diag *diag)
{
    *out = NULL;
    *npeak = 0;
    if (!(p->smooth >= 0) || !(p->min_prominence >= 0) || !(p->min_prominence < 1) ||
        !(p->min_span >= 0) || !(p->top >= 0 && p->top < 1) ||
        (p->op_hi > 0 && !(p->op_lo >= 0 && p->op_lo <= p->op_hi)))
        return amb_diag_set(diag, 0, 0, "critical-speed parameters out of range (smoothing "
                            ">= 0, prominence and top band in [0, 1), operating range "
                            "lo <= hi)");
    int rc = AMB_ENOMEM;
    peaks pk = { NULL, 0, 0 };
    size_t *idx = amb_alloc(n, sizeof *idx);
    keyed *ks = amb_alloc(n, sizeof *ks);
    double *work = amb_alloc(7 * n + 16, sizeof *work);
    if (!idx || !ks || !work)
        goto done;
    size_t nv = 0;                         /* usable entries, in the given (time) order */
    for (size_t i = 0; i < n; i++) {
        double complex x = X[i * xstride];
        if (!isfinite(speed[i]) || !isfinite(t[i])) {
            rc = amb_diag_set(diag, 0, 0, "vector set %zu has a speed or time that is not a "
                              "finite number", i);
            goto done;
        }
        if (isfinite(creal(x)) && isfinite(cimag(x)))
            idx[nv++] = i;
    }
    seg s = { 0, work, work + n, work + 2 * n, work + 3 * n, work + 4 * n };
    double *tmp = work + 5 * n;            /* 2n + 16 */
    /* monotonic segments: turning points with a hysteresis of 2% of the speed */
    size_t i0 = 0;
    while (i0 + 1 < nv) {
        int dir = 0;
        size_t imin = i0, imax = i0, ext = i0, start = i0, end = nv - 1, k;
        for (k = i0 + 1; k < nv; k++) {
            double v = speed[idx[k]];
            double hy = 0.02 * fmax(fabs(speed[idx[dir ? ext : k]]), 1.0);
            if (dir == 0) {
                if (v < speed[idx[imin]])
                    imin = k;
                if (v > speed[idx[imax]])
                    imax = k;
                if (v - speed[idx[imin]] > hy)
                    dir = 1, start = imin, ext = k;
                else if (speed[idx[imax]] - v > hy)
                    dir = -1, start = imax, ext = k;
            } else if (dir * (v - speed[idx[ext]]) > 0) {
                ext = k;
            } else if (dir * (speed[idx[ext]] - v) > hy) {
                end = ext;
                break;
            }
        }
        if (dir == 0)
            break;
        if (k == nv)
            end = nv - 1;
        size_t m = end - start + 1;
        double wlo = INFINITY, whi = -INFINITY, wsum = 0;
        for (size_t j = 0; j < m; j++) {
            ks[j].w = speed[idx[start + j]];
            ks[j].i = idx[start + j];
            wlo = fmin(wlo, ks[j].w);
            whi = fmax(whi, ks[j].w);
            wsum += ks[j].w;
        }
        double span_min = p->min_span > 0 ? p->min_span : 0.05 * wsum / (double)m;
        if (whi - wlo >= span_min && m >= 5) {
            if (!keyed_sorted(ks, m))
                qsort(ks, m, sizeof *ks, cmp_keyed);
            s.m = m;
            for (size_t j = 0; j < m; j++) {
                double complex x = X[ks[j].i * xstride];
                s.w[j] = ks[j].w;
                s.t[j] = t[ks[j].i];
                s.a[j] = cabs(x);
                double ph = carg(x);
                if (j > 0)                 /* unwrap along speed */
                    ph += 2 * M_PI * round((s.ph[j - 1] - ph) / (2 * M_PI));
                s.ph[j] = ph;
            }
            if ((rc = segment_peaks(p, &s, dir, tmp, &pk)) != AMB_OK)
                goto done;
        }
        if (end <= i0)
            break;
        i0 = end;
    }
    if (pk.n > 1)
        qsort(pk.p, pk.n, sizeof *pk.p, cmp_peak_t);
    if (!pk.p && !(pk.p = amb_alloc(1, sizeof *pk.p)))
        goto done;
    *out = pk.p;
    *npeak = pk.n;
    pk.p = NULL;
    rc = AMB_OK;
done:
    amb_free(pk.p);
    amb_free(idx);
    amb_free(ks);
    amb_free(work);
    return rc;
}

int critspeed_find_list(const critspeed_params *p, const synvec_list *l, size_t c,
                        size_t order, critspeed_peak **peaks_out, size_t *npeak,
                        amb_diag *diag)
{
    *peaks_out = NULL;
    *npeak = 0;
    if (c >= l->nchan || order < 1 || order > l->norder)
        return amb_diag_set(diag, 0, 0, "channel %zu order %zu is not in the vector list "
                            "(%zu channels, orders 1..%zu)", c, order, l->nchan, l->norder);
    int rc = AMB_ENOMEM;
    double *w = amb_alloc(l->n, sizeof *w), *t = amb_alloc(l->n, sizeof *t);
    double complex *X = amb_alloc(l->n, sizeof *X);
    if (w && t && X) {
        for (size_t i = 0; i < l->n; i++) {
            w[i] = l->rev[i].speed;
            t[i] = l->rev[i].t;
            X[i] = synvec_get(&l->rev[i], c, order);
        }
        rc = critspeed_find(p, w, t, X, 1, l->n, peaks_out, npeak, diag);
    }
    amb_free(w);
    amb_free(t);
    amb_free(X);
    return rc;
}
