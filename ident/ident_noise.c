/* ident_noise.c - the model-free noise level of 1X vectors by differences of a chosen
 * order (ident_noise.h). */
#include <math.h>

#include "ident_noise.h"

#define DROP_MIN 0.10   /* a higher order must lower s^2 by more than this fraction */
#define DROP_SE 2.0     /* and by more than this many of its relative standard errors */

/* binomial coefficient C(n, m) in double (n <= 4 IDENT_NOISE_KMAX) */
static double binom(int n, int m)
{
    return exp(lgamma(n + 1.0) - lgamma(m + 1.0) - lgamma(n - m + 1.0));
}

/* the weights of D_k into w[0..k] (exact integers: C(32, 16) < 2^53) */
static void weights(int k, double *w)
{
    for (int j = 0; j <= k; j++)
        w[j] = ((k - j) % 2 ? -1.0 : 1.0) * round(binom(k, j));
}

/* sum over run j's channels and outputs of |D_k X|^2 (m^2), their count into *cnt */
static double dsum(const ident_run *run, size_t nout, int k, size_t *cnt)
{
    double w[IDENT_NOISE_KMAX + 1], s = 0;
    *cnt = 0;
    if (run->n <= (size_t)k)
        return 0;
    weights(k, w);
    for (size_t i = 0; i + (size_t)k < run->n; i++)
        for (size_t c = 0; c < nout; c++) {
            double re = 0, im = 0;
            for (int j = 0; j <= k; j++) {
                const double complex x = run->X[(i + (size_t)j) * nout + c];
                re += w[j] * creal(x);
                im += w[j] * cimag(x);
            }
            s += re * re + im * im;
            (*cnt)++;
        }
    return s;
}

double ident_noise_run(const ident_run *run, size_t nout, int k)
{
    if (k < 1 || k > IDENT_NOISE_KMAX)
        return NAN;
    size_t cnt;
    double s = dsum(run, nout, k, &cnt);
    return cnt ? sqrt(s / (2.0 * binom(2 * k, k) * (double)cnt)) : NAN;
}

/* sum over the lags l of r(l)^2, r(l) = sum_m h_m g_(m+l) / (|h| |g|), h and g the
 * weights of D_k1 and D_k2: M times the covariance of their normalised estimates of s^2
 * from M outputs of white noise (complex Gaussian: cov(|a|^2, |b|^2) = |E a conj(b)|^2) */
static double xcorr2(int k1, int k2)
{
    double h[IDENT_NOISE_KMAX + 1], g[IDENT_NOISE_KMAX + 1], s = 0;
    weights(k1, h);
    weights(k2, g);
    for (int l = -k1; l <= k2; l++) {
        double r = 0;
        for (int m = 0; m <= k1; m++)
            if (m + l >= 0 && m + l <= k2)
                r += h[m] * g[m + l];
        s += r * r;
    }
    return s / (binom(2 * k1, k1) * binom(2 * k2, k2));
}

/* pooled s^2 of order k over the runs with at least 3 sets, and the number of outputs;
 * 0 if some such run has fewer than 3k sets (at least 2k outputs: a higher order's
 * estimate from fewer is too uncertain to be chosen on) */
static int pooled(const ident_run *run, size_t nrun, size_t nout, int k, double *v,
                  size_t *m_out)
{
    double s = 0;
    size_t m = 0;
    for (size_t j = 0; j < nrun; j++) {
        if (run[j].n < 3)
            continue;
        if (run[j].n < 3 * (size_t)k)
            return 0;
        size_t cnt;
        s += dsum(&run[j], nout, k, &cnt);
        m += cnt;
    }
    if (!m)
        return 0;
    *v = s / (2.0 * binom(2 * k, k) * (double)m);
    *m_out = m;
    return 1;
}

int ident_noise_order(const ident_run *run, size_t nrun, size_t nout)
{
    double vb;
    size_t mb;
    int kb = 2;
    if (!pooled(run, nrun, nout, kb, &vb, &mb))
        return kb;
    for (int k = 4; k <= IDENT_NOISE_KMAX; k *= 2) {
        double v;
        size_t m;
        if (!pooled(run, nrun, nout, k, &v, &m))
            break;
        /* the relative standard error of v / vb - 1 for white noise */
        double se = sqrt(fmax(xcorr2(k, k) + xcorr2(kb, kb) - 2 * xcorr2(kb, k), 0) / (double)m);
        if (v < vb * (1 - fmax(DROP_SE * se, DROP_MIN))) {
            kb = k;
            vb = v;
        }
    }
    return kb;
}

double ident_noise_runs(const ident_run *run, size_t nrun, size_t nout, double *noise,
                        int *order)
{
    int k = ident_noise_order(run, nrun, nout);
    double s = 0, w = 0;
    for (size_t j = 0; j < nrun; j++) {
        double nz = ident_noise_run(&run[j], nout, k);
        if (noise)
            noise[j] = nz;
        if (isfinite(nz)) {
            double nj = (double)(run[j].n * nout);
            s += nz * nz * nj;
            w += nj;
        }
    }
    if (order)
        *order = k;
    return w > 0 ? sqrt(s / w) : NAN;
}
