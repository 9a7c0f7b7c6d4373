/* ident_ci.c - block jackknife covariance of Method 2 (ident_ci.h). */
#include <cblas.h>
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "ident_ci.h"
#include "stat_t.h"

#define PMAX 8
#define NPAR 4

int ident_ci_block_cov(const double *J, const double *r, size_t N, int p, const double *Hi,
                       const size_t *nrev, size_t nrun, size_t rev_len, double *cov,
                       size_t *nblock)
{
    double S[PMAX * PMAX] = { 0 };
    size_t nb = 0, off = 0;
    for (int k = 0; k < p * p; k++)
        cov[k] = NAN;
    *nblock = 0;
    if (p > PMAX)
        return -1;
    for (size_t j = 0; j < nrun; j++) {
        size_t n = nrev[j];
        size_t bj = n / 4 < IDENT_CI_BLOCKS ? n / 4 : IDENT_CI_BLOCKS;
        if (bj == 0)
            bj = 1;
        for (size_t b = 0; b < bj; b++) {
            /* revolutions [b n / bj, (b + 1) n / bj) of run j */
            size_t m0 = off + (b * n / bj) * rev_len, m1 = off + ((b + 1) * n / bj) * rev_len;
            double g[PMAX];
            for (int k = 0; k < p; k++) {
                double s = 0;
                for (size_t m = m0; m < m1 && m < N; m++)
                    s += J[(size_t)k * N + m] * r[m];
                g[k] = s;
            }
            for (int a = 0; a < p; a++)
                for (int c = 0; c < p; c++)
                    S[a * p + c] += g[a] * g[c];
            nb++;
        }
        off += n * rev_len;
    }
    if (nb < 3)
        return -1;
    /* V = nb/(nb-1) Hi S Hi */
    double T[PMAX * PMAX];
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, p, p, p, 1.0, Hi, p, S, p, 0.0, T,
                p);
    cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, p, p, p,
                (double)nb / (double)(nb - 1), T, p, Hi, p, 0.0, cov, p);
    *nblock = nb;
    return 0;
}

/* (J^T J)^-1 of the 4 scaled parameters by Cholesky, full matrix; 0 or -1 */
static int inverse4(const double *H, double *Hi)
{
    memcpy(Hi, H, NPAR * NPAR * sizeof *Hi);
    if (LAPACKE_dpotrf(LAPACK_COL_MAJOR, 'L', NPAR, Hi, NPAR) != 0 ||
        LAPACKE_dpotri(LAPACK_COL_MAJOR, 'L', NPAR, Hi, NPAR) != 0)
        return -1;
    for (int a = 0; a < NPAR; a++)
        for (int b = a + 1; b < NPAR; b++)
            Hi[b * NPAR + a] = Hi[a * NPAR + b];   /* lower (col-major) to full */
    return 0;
}

/* estimate +- the wider half-width of the two; which one in *from */
static void pick(double est, double se_w, double q_w, double se_b, double q_b, double *se,
                 double ci[2], int *from)
{
    double hw = q_w * se_w, hb = q_b * se_b;
    *from = isfinite(hb) && hb > hw ? IDENT_CI_BLOCK : IDENT_CI_WHITE;
    double h = *from == IDENT_CI_BLOCK ? hb : hw;
    *se = *from == IDENT_CI_BLOCK ? se_b : se_w;
    ci[0] = est - h;
    ci[1] = est + h;
}

int ident_ci_fill(ident_fit_result *res, const double *H, const double *J, const double *r,
                  size_t N, const double *theta0, const ident_problem *pb)
{
    double Hi[NPAR * NPAR], Cb[NPAR * NPAR];
    size_t nrev[256], nrun = pb->nrun < 256 ? pb->nrun : 256;
    res->birge = res->sigma / res->noise;
    res->quantile_white = stat_t_quantile(0.5 + 0.5 * res->level, (double)res->dof);
    res->quantile = res->quantile_white;
    int bad = inverse4(H, Hi) != 0;
    for (size_t j = 0; j < nrun; j++)
        nrev[j] = pb->run[j].n;
    size_t tot = 0;           /* reals per revolution: 2 nout, the same in every run */
    for (size_t j = 0; j < nrun; j++)
        tot += nrev[j];
    size_t rev_len = tot ? N / tot : 0;
    int blk = !bad && nrun == pb->nrun && rev_len > 0 &&
              ident_ci_block_cov(J, r, N, NPAR, Hi, nrev, nrun, rev_len, Cb,
                                 &res->nblock) == 0;
    res->quantile_block = blk ? stat_t_quantile(0.5 + 0.5 * res->level,
                                                (double)res->nblock - 1) : NAN;
    /* scale (J^T J)^-1 to SI: white = sigma^2 Hi, never below the noise's */
    double s2 = fmax(res->sigma, res->noise);
    s2 = isfinite(s2) ? s2 * s2 : res->sigma * res->sigma;
    for (int a = 0; a < NPAR; a++)
        for (int b = 0; b < NPAR; b++) {
            double sc = theta0[a] * theta0[b];
            res->cov[b * NPAR + a] = bad ? NAN : s2 * Hi[b * NPAR + a] * sc;
            res->cov_block[b * NPAR + a] = blk ? Cb[b * NPAR + a] * sc : NAN;
        }
    for (int a = 0; a < 2; a++) {
        int i = 2 * a, k = 2 * a + 1;
        res->se_ki_white[a] = sqrt(res->cov[i * NPAR + i]);
        res->se_ks_white[a] = sqrt(res->cov[k * NPAR + k]);
        res->se_ki_block[a] = sqrt(res->cov_block[i * NPAR + i]);
        res->se_ks_block[a] = sqrt(res->cov_block[k * NPAR + k]);
        pick(res->ki[a], res->se_ki_white[a], res->quantile_white, res->se_ki_block[a],
             res->quantile_block, &res->se_ki[a], res->ci_ki[a], &res->from_ki[a]);
        pick(res->ks[a], res->se_ks_white[a], res->quantile_white, res->se_ks_block[a],
             res->quantile_block, &res->se_ks[a], res->ci_ks[a], &res->from_ks[a]);
    }
    return bad ? -1 : 0;
}
