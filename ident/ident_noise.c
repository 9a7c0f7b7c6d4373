/* ident_noise.c - the model-free noise level of 1X vectors by differences of a chosen
 * order (ident_noise.h). */
#include <math.h>

#include "ident_noise.h"

#define DROP_MIN 0.10   /* a higher order must lower s^2 by more than this fraction */
#define DROP_SE 2.0     /* and by more than this many of its relative standard errors */
#define MARGIN 8        /* vector sets beyond 2k a run needs for order k */

/* binomial coefficient C(n, m) in double (n <= 4 IDENT_NOISE_KMAX) */
static double binom(int n, int m)
{
    return exp(lgamma(n + 1.0) - lgamma(m + 1.0) - lgamma(n - m + 1.0));
}

/* sum over run j's channels and outputs of |D_k X|^2 (m^2), their count into *cnt */
static double dsum(const ident_run *run, size_t nout, int k, size_t *cnt)
{
    double w[IDENT_NOISE_KMAX + 1], s = 0;
    *cnt = 0;
    if (run->n <= (size_t)k)
        return 0;
    for (int j = 0; j <= k; j++)   /* the weights of D_k, exact integers (C(32, 16) < 2^53) */
        w[j] = ((k - j) % 2 ? -1.0 : 1.0) * round(binom(k, j));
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

/* pooled s^2 of order k over the runs with at least 3 sets, and its relative standard
 * error; 0 if some such run is shorter than 2k + MARGIN */
static int pooled(const ident_run *run, size_t nrun, size_t nout, int k, double *v,
                  double *rse)
{
    double s = 0;
    size_t m = 0;
    for (size_t j = 0; j < nrun; j++) {
        if (run[j].n < 3)
            continue;
        if (run[j].n < 2 * (size_t)k + MARGIN)
            return 0;
        size_t cnt;
        s += dsum(&run[j], nout, k, &cnt);
        m += cnt;
    }
    if (!m)
        return 0;
    double c = binom(2 * k, k);
    *v = s / (2.0 * c * (double)m);
    *rse = sqrt(binom(4 * k, 2 * k) / (c * c) / (double)m);
    return 1;
}

int ident_noise_order(const ident_run *run, size_t nrun, size_t nout)
{
    double vb, rb;
    int kb = 2;
    if (!pooled(run, nrun, nout, kb, &vb, &rb))
        return kb;
    for (int k = 4; k <= IDENT_NOISE_KMAX; k *= 2) {
        double v, r;
        if (!pooled(run, nrun, nout, k, &v, &r))
            break;
        if (v < vb * (1 - fmax(DROP_SE * r, DROP_MIN))) {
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
