/* fe_reduce.c - modal reduction on the lowest free-free modes (fe_reduce.h). */
#include "fe_reduce.h"

#include <math.h>
#include <string.h>

#include "amb_base.h"
#include "eig_plane.h"
#include "eig_sym.h"

int fe_reduce_create(const fe_model *m, const fe_damping *dmp, size_t nmode, double wmax,
                     fe_dense **out)
{
    size_t n = m->ndof;
    int rc = AMB_ENOMEM;
    fe_dense *d = NULL;
    double *K = NULL, *M = NULL, *lam = NULL, *vec = NULL, *tmp = NULL, *P = NULL;
    *out = NULL;
    if (nmode == 0 || nmode >= n)
        return AMB_EINPUT;
    size_t nw = n <= FE_DAMPING_DENSE_MAX ? n : nmode;
    lam = amb_alloc(nw, sizeof *lam);
    vec = amb_alloc(n * nw, sizeof *vec);
    tmp = amb_alloc(n, sizeof *tmp);
    if (!lam || !vec || !tmp)
        goto done;
    if (n <= FE_DAMPING_DENSE_MAX) {
        K = amb_alloc(n * n, sizeof *K);
        M = amb_alloc(n * n, sizeof *M);
        if (!K || !M)
            goto done;
        fe_model_dense(m, 'K', K);
        fe_model_dense(m, 'M', M);
        rc = eig_sym_dense(n, K, M, nw, lam, vec);
    } else {
        rc = eig_plane_solve(m, m->kx, -1.0, nw, lam, vec, NULL);
    }
    if (rc != AMB_OK)
        goto done;
    size_t r = nmode;
    if (wmax > 0.0) {
        r = 0;
        while (r < nmode && r < nw && (r < 4 || sqrt(fabs(lam[r])) <= wmax))
            r++;
    }
    rc = AMB_ENOMEM;
    d = amb_calloc(1, sizeof *d);
    if (!d)
        goto done;
    d->n = r;
    d->ndof = n;
    d->nnode = m->nnode;
    d->M = amb_calloc(r * r, sizeof *d->M);
    d->C = amb_calloc(r * r, sizeof *d->C);
    d->G = amb_calloc(r * r, sizeof *d->G);
    d->K = amb_calloc(r * r, sizeof *d->K);
    d->T = amb_alloc(n * r, sizeof *d->T);
    d->w = amb_alloc(r, sizeof *d->w);
    if (!d->M || !d->C || !d->G || !d->K || !d->T || !d->w)
        goto done;
    memcpy(d->T, vec, n * r * sizeof *d->T);
    for (size_t k = 0; k < r; k++) {
        d->M[k * r + k] = 1.0;
        d->K[k * r + k] = k < 4 ? 0.0 : lam[k];   /* rigid modes: exactly 0 */
        d->w[k] = k < 4 ? 0.0 : sqrt(fabs(lam[k]));
    }
    /* G_r = Phi^T G Phi. */
    for (size_t c = 0; c < r; c++) {
        fe_model_mult(m, 'G', d->T + c * n, tmp);
        for (size_t q = 0; q < r; q++) {
            double s = 0.0;
            for (size_t k = 0; k < n; k++)
                s += d->T[q * n + k] * tmp[k];
            d->G[c * r + q] = s;
        }
    }
    /* C_r = (Phi^T psi) diag(c) (psi^T Phi). */
    if (dmp && dmp->nmode) {
        P = amb_alloc(r * dmp->nmode, sizeof *P);
        if (!P)
            goto done;
        for (size_t j = 0; j < dmp->nmode; j++)
            for (size_t q = 0; q < r; q++) {
                double s = 0.0;
                for (size_t k = 0; k < n; k++)
                    s += d->T[q * n + k] * dmp->psi[j * n + k];
                P[j * r + q] = s;
            }
        for (size_t j = 0; j < dmp->nmode; j++)
            for (size_t c = 0; c < r; c++)
                for (size_t q = 0; q < r; q++)
                    d->C[c * r + q] += dmp->c[j] * P[j * r + q] * P[j * r + c];
    }
    rc = AMB_OK;
done:
    amb_free(K);
    amb_free(M);
    amb_free(lam);
    amb_free(vec);
    amb_free(tmp);
    amb_free(P);
    if (rc != AMB_OK)
        d = fe_dense_free(d);
    *out = d;
    return rc;
}
