/* fe_damping.c - modal damping of the flexural free-free modes (fe_damping.h). */
#include "fe_damping.h"

#include <math.h>
#include <string.h>

#include "eig_plane.h"
#include "eig_sym.h"

int fe_damping_create(const fe_model *m, const rotor_damping *d, size_t nmax,
                      fe_damping **out, amb_diag *diag)
{
    int rc = AMB_ENOMEM;
    fe_damping *r = NULL;
    double *K = NULL, *M = NULL, *lam = NULL, *vec = NULL;
    size_t n = m->ndof;
    *out = NULL;
    if (d->eta_v != 0.0 || d->eta_h != 0.0)
        return amb_diag_set(diag, 0, 0, "internal damping eta_v/eta_h is not modelled; "
                            "expected damping given as a modal ratio");
    if (!(d->modal_ratio >= 0.0) || !(d->modal_ratio < 1.0))
        return amb_diag_set(diag, 0, 0, "modal damping ratio %g; expected 0 <= ratio < 1",
                            d->modal_ratio);
    r = amb_calloc(1, sizeof *r);
    if (!r)
        goto done;
    r->ndof = n;
    r->zeta = d->modal_ratio;
    if (d->modal_ratio == 0.0 || n <= 4) {
        rc = AMB_OK;
        goto done;
    }
    size_t nw;
    if (n <= FE_DAMPING_DENSE_MAX) {
        nw = n;
        K = amb_alloc(n * n, sizeof *K);
        M = amb_alloc(n * n, sizeof *M);
        lam = amb_alloc(nw, sizeof *lam);
        vec = amb_alloc(n * nw, sizeof *vec);
        if (!K || !M || !lam || !vec)
            goto done;
        fe_model_dense(m, 'K', K);
        fe_model_dense(m, 'M', M);
        rc = eig_sym_dense(n, K, M, nw, lam, vec);
    } else {
        nw = (nmax ? nmax : 40) + 4;
        if (nw > n - 1)
            nw = n - 1;
        lam = amb_alloc(nw, sizeof *lam);
        vec = amb_alloc(n * nw, sizeof *vec);
        if (!lam || !vec)
            goto done;
        rc = eig_plane_solve(m, m->kx, -1.0, nw, lam, vec, NULL);
    }
    if (rc != AMB_OK)
        goto done;
    /* The four lowest are the rigid modes of a free shaft (translation and tilt in each
     * bending plane): undamped. */
    rc = AMB_ENOMEM;
    r->nmode = nw - 4;
    r->psi = amb_alloc(n * r->nmode, sizeof *r->psi);
    r->w = amb_alloc(r->nmode, sizeof *r->w);
    r->c = amb_alloc(r->nmode, sizeof *r->c);
    if (!r->psi || !r->w || !r->c)
        goto done;
    for (size_t k = 0; k < r->nmode; k++) {
        r->w[k] = sqrt(fabs(lam[k + 4]));
        r->c[k] = 2.0 * d->modal_ratio * r->w[k];
        fe_model_mult(m, 'M', vec + (k + 4) * n, r->psi + k * n);
    }
    rc = AMB_OK;
done:
    amb_free(K);
    amb_free(M);
    amb_free(lam);
    amb_free(vec);
    if (rc != AMB_OK)
        r = fe_damping_free(r);
    *out = r;
    return rc;
}

fe_damping *fe_damping_free(fe_damping *d)
{
    if (d) {
        amb_free(d->psi);
        amb_free(d->w);
        amb_free(d->c);
        amb_free(d);
    }
    return NULL;
}

void fe_damping_add_dense(const fe_damping *d, double *C)
{
    size_t n = d->ndof;
    for (size_t k = 0; k < d->nmode; k++) {
        const double *p = d->psi + k * n;
        for (size_t c = 0; c < n; c++) {
            double f = d->c[k] * p[c];
            if (f != 0.0)
                for (size_t r = 0; r < n; r++)
                    C[c * n + r] += f * p[r];
        }
    }
}
