/* eig_sym.c - lowest eigenpairs of K x = lambda M x: LAPACK (dense) or ARPACK shift-invert
 * with a CHOLMOD factorisation (sparse).  See eig_sym.h. */
#include "eig_sym.h"

#include <math.h>
#include <string.h>

#include <arpack/arpack.h>
#include <cholmod.h>
#include <lapacke.h>

#include "amb_base.h"

int eig_sym_dense(size_t n, const double *K, const double *M, size_t nwant,
                  double *lambda, double *vec)
{
    if (nwant > n)
        return AMB_EINPUT;
    int rc = AMB_ENOMEM;
    double *a = amb_alloc(n * n, sizeof *a), *b = amb_alloc(n * n, sizeof *b);
    double *w = amb_alloc(n, sizeof *w);
    if (!a || !b || !w)
        goto done;
    memcpy(a, K, n * n * sizeof *a);
    memcpy(b, M, n * n * sizeof *b);
    lapack_int info = LAPACKE_dsygvd(LAPACK_COL_MAJOR, 1, vec ? 'V' : 'N', 'U',
                                     (lapack_int)n, a, (lapack_int)n, b, (lapack_int)n, w);
    if (info != 0) {
        rc = info < 0 ? AMB_EINTERNAL : AMB_ESINGULAR;
        goto done;
    }
    memcpy(lambda, w, nwant * sizeof *lambda);
    if (vec)
        memcpy(vec, a, n * nwant * sizeof *vec);
    rc = AMB_OK;
done:
    amb_free(a);
    amb_free(b);
    amb_free(w);
    return rc;
}

/* y = M x on the shared pattern, M symmetric (pattern and values): row r of M is its
 * column r, so each y[r] is one dot product over a column (gathers, no scattered
 * read-modify-writes that wait on each other). */
static void spmv(size_t n, const fe_idx *p, const fe_idx *i, const double *ax,
                 const double *x, double *y)
{
    for (size_t c = 0; c < n; c++) {
        double s0 = 0, s1 = 0;
        fe_idx k = p[c];
        for (; k + 1 < p[c + 1]; k += 2) {
            s0 += ax[k] * x[i[k]];
            s1 += ax[k + 1] * x[i[k + 1]];
        }
        if (k < p[c + 1])
            s0 += ax[k] * x[i[k]];
        y[c] = s0 + s1;
    }
}

/* The ARPACK driver: dsaupd/dseupd in mode 3 (generalised shift-invert, B = M) with the
 * operator's solve and mass product.  See eig_sym.h. */
static int arpack_iterate(size_t n, const eig_sym_op *op, a_int nev, a_int ncv, double tol,
                          double *resid, double *v, double *workd, double *workl,
                          a_int lworkl, double *tmp, a_int *iparam, a_int *ipntr, int *nops)
{
    a_int ido = 0, info = 1;
    int ops = 0;
    for (;;) {
        dsaupd_c(&ido, "G", (a_int)n, "LM", nev, tol, resid, ncv, v, (a_int)n, iparam,
                 ipntr, workd, workl, lworkl, &info);
        if (ido == -1 || ido == 1) {
            /* y = (K - sigma M)^-1 M x; for ido == 1, M x is already at ipntr[2]. */
            double *x = workd + ipntr[0] - 1, *y = workd + ipntr[1] - 1;
            if (ido == -1)
                op->mass(op->ctx, x, tmp);
            else
                memcpy(tmp, workd + ipntr[2] - 1, n * sizeof *tmp);
            int rc = op->solve(op->ctx, tmp, y);
            if (rc != AMB_OK)
                return rc;
            ops++;
        } else if (ido == 2) {
            op->mass(op->ctx, workd + ipntr[0] - 1, workd + ipntr[1] - 1);
        } else {
            break;
        }
    }
    *nops = ops;
    return info == 0 ? AMB_OK : AMB_ESINGULAR;
}

/* Ascending order of d[0..nwant) with the vectors z (n each), in place. */
static void sort_pairs(size_t n, size_t nwant, double *d, double *z)
{
    for (size_t a = 0; a < nwant; a++) {
        size_t best = a;
        for (size_t b = a + 1; b < nwant; b++)
            if (d[b] < d[best])
                best = b;
        if (best != a) {
            double t = d[a];
            d[a] = d[best];
            d[best] = t;
            for (size_t k = 0; z && k < n; k++) {
                t = z[a * n + k];
                z[a * n + k] = z[best * n + k];
                z[best * n + k] = t;
            }
        }
    }
}

int eig_sym_arpack(size_t n, const eig_sym_op *op, double sigma, size_t nwant, double *lambda,
                   double *vec, int *iters, int *nops)
{
    if (nwant == 0 || nwant >= n)
        return AMB_EINPUT;
    a_int nev = (a_int)nwant, ncv = (a_int)(2 * nwant + 1 > 20 ? 2 * nwant + 1 : 20);
    if ((size_t)ncv > n)
        ncv = (a_int)n;
    if (ncv <= nev)
        return AMB_EINPUT;
    int rc = AMB_ENOMEM;
    a_int lworkl = ncv * (ncv + 8);
    double *resid = amb_alloc(n, sizeof *resid);
    double *v = amb_alloc(n * (size_t)ncv, sizeof *v);
    double *workd = amb_alloc(3 * n, sizeof *workd);
    double *workl = amb_alloc((size_t)lworkl, sizeof *workl);
    double *d = amb_alloc((size_t)ncv, sizeof *d);
    double *tmp = amb_alloc(n, sizeof *tmp);
    a_int *select = amb_alloc((size_t)ncv, sizeof *select);
    if (!resid || !v || !workd || !workl || !d || !tmp || !select)
        goto done;
    /* A fixed start vector keeps runs reproducible. */
    for (size_t k = 0; k < n; k++)
        resid[k] = 1.0 + 0.5 * sin(0.7 * (double)k);
    a_int iparam[11] = { 0 }, ipntr[14] = { 0 };
    iparam[0] = 1;           /* exact shifts */
    iparam[2] = 1000;        /* max restarts */
    iparam[6] = 3;           /* shift-invert */
    double tol = 1e-13;
    int ops = 0;
    rc = arpack_iterate(n, op, nev, ncv, tol, resid, v, workd, workl, lworkl, tmp, iparam,
                        ipntr, &ops);
    if (rc != AMB_OK)
        goto done;
    /* Ritz vectors only if they are wanted, written straight into vec (n x nev) */
    a_int ierr = 0;
    dseupd_c(vec != NULL, "A", select, d, vec ? vec : tmp, (a_int)n, sigma, "G", (a_int)n,
             "LM", nev, tol, resid, ncv, v, (a_int)n, iparam, ipntr, workd, workl, lworkl,
             &ierr);
    if (ierr != 0 || iparam[4] < nev) {
        rc = AMB_ESINGULAR;
        goto done;
    }
    /* Ascending order (dseupd returns them ascending already; sort to be sure). */
    sort_pairs(n, nwant, d, vec);
    memcpy(lambda, d, nwant * sizeof *lambda);
    if (iters)
        *iters = (int)iparam[2];
    if (nops)
        *nops = ops;
    rc = AMB_OK;
done:
    amb_free(resid);
    amb_free(v);
    amb_free(workd);
    amb_free(workl);
    amb_free(d);
    amb_free(tmp);
    amb_free(select);
    return rc;
}

/* The CHOLMOD operator of eig_sym_sparse. */
typedef struct chol_op {
    size_t n;
    const fe_idx *p, *i;
    const double *mx;
    cholmod_common *cc;
    cholmod_factor *L;
    cholmod_dense *B, *X, *Y, *E;
} chol_op;

static int chol_solve(void *ctx, const double *b, double *y)
{
    chol_op *c = ctx;
    memcpy(c->B->x, b, c->n * sizeof *b);
    if (!cholmod_l_solve2(CHOLMOD_A, c->L, c->B, NULL, &c->X, NULL, &c->Y, &c->E, c->cc))
        return c->cc->status == CHOLMOD_OUT_OF_MEMORY ? AMB_ENOMEM : AMB_ESINGULAR;
    memcpy(y, c->X->x, c->n * sizeof *y);
    return AMB_OK;
}

static void chol_mass(void *ctx, const double *x, double *y)
{
    const chol_op *c = ctx;
    spmv(c->n, c->p, c->i, c->mx, x, y);
}

int eig_sym_sparse(size_t n, const fe_idx *p, const fe_idx *i, const double *kx,
                   const double *mx, double sigma, size_t nwant, double *lambda,
                   double *vec, int *iters, int *nops)
{
    if (nwant == 0 || nwant >= n)
        return AMB_EINPUT;
    int rc = AMB_ENOMEM;
    cholmod_common cc;
    cholmod_sparse *A = NULL;
    chol_op c = { n, p, i, mx, &cc, NULL, NULL, NULL, NULL, NULL };
    size_t nnz = (size_t)p[n];

    cholmod_l_start(&cc);
    cc.print = 0;
    /* K - sigma M, upper triangle read (stype 1). */
    A = cholmod_l_allocate_sparse(n, n, nnz, 1, 1, 1, CHOLMOD_REAL, &cc);
    c.B = cholmod_l_allocate_dense(n, 1, n, CHOLMOD_REAL, &cc);
    if (!A || !c.B)
        goto done;
    memcpy(A->p, p, (n + 1) * sizeof *p);
    memcpy(A->i, i, nnz * sizeof *i);
    double *axv = A->x;
    for (size_t k = 0; k < nnz; k++)
        axv[k] = kx[k] - sigma * mx[k];
    c.L = cholmod_l_analyze(A, &cc);
    if (!c.L)
        goto done;
    if (!cholmod_l_factorize(A, c.L, &cc) || cc.status != CHOLMOD_OK) {
        rc = cc.status == CHOLMOD_OUT_OF_MEMORY ? AMB_ENOMEM : AMB_ESINGULAR;
        goto done;
    }
    eig_sym_op op = { chol_solve, chol_mass, &c };
    rc = eig_sym_arpack(n, &op, sigma, nwant, lambda, vec, iters, nops);
done:
    cholmod_l_free_dense(&c.B, &cc);
    cholmod_l_free_dense(&c.X, &cc);
    cholmod_l_free_dense(&c.Y, &cc);
    cholmod_l_free_dense(&c.E, &cc);
    cholmod_l_free_factor(&c.L, &cc);
    cholmod_l_free_sparse(&A, &cc);
    cholmod_l_finish(&cc);
    return rc;
}
