/* fe_modes.c - natural frequencies, damping, whirl and shapes (fe_modes.h). */
#include "fe_modes.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "amb_base.h"
#include "eig_plane.h"
#include "eig_sym.h"
#include "fe_dense.h"
#include "fe_reduce.h"

double fe_modes_whirl(size_t nnode, const double complex *q)
{
    double f = 0.0, b = 0.0;
    for (size_t k = 0; k < nnode; k++) {
        double complex X = q[4 * k], Y = q[4 * k + 1];
        double complex F = (X + I * Y) / 2, B = (X - I * Y) / 2;
        f += creal(F * conj(F));
        b += creal(B * conj(B));
    }
    return f + b > 0.0 ? (f - b) / (f + b) : 0.0;
}

/* Scale q so that its largest translation is 1 (real, positive). */
static void normalise(size_t ndof, double complex *q)
{
    size_t best = 0;
    double big = -1.0;
    for (size_t r = 0; r < ndof; r++)
        if ((r % 4) < 2 && cabs(q[r]) > big) {
            big = cabs(q[r]);
            best = r;
        }
    if (big <= 0.0)
        return;
    double complex s = 1.0 / q[best];
    for (size_t r = 0; r < ndof; r++)
        q[r] *= s;
}

/* Hermitian whirl form <a, W b> = sum conj(Fa) Fb - conj(Ba) Bb. */
static double complex whirl_form(size_t nnode, const double complex *a, const double complex *b)
{
    double complex s = 0;
    for (size_t k = 0; k < nnode; k++) {
        double complex Fa = (a[4 * k] + I * a[4 * k + 1]) / 2;
        double complex Ba = (a[4 * k] - I * a[4 * k + 1]) / 2;
        double complex Fb = (b[4 * k] + I * b[4 * k + 1]) / 2;
        double complex Bb = (b[4 * k] - I * b[4 * k + 1]) / 2;
        s += conj(Fa) * Fb - conj(Ba) * Bb;
    }
    return s;
}

/* Recombine a degenerate pair (q1, q2) into the two members of extremal whirl, the
 * forward one first. */
static void circularise(size_t ndof, double complex *q1, double complex *q2)
{
    size_t nn = ndof / 4;
    double complex h11 = whirl_form(nn, q1, q1), h12 = whirl_form(nn, q1, q2);
    double complex h22 = whirl_form(nn, q2, q2);
    /* The pair's Gram matrix, to make the recombination orthonormal. */
    double complex g11 = 0, g12 = 0, g22 = 0;
    for (size_t r = 0; r < ndof; r++) {
        g11 += conj(q1[r]) * q1[r];
        g12 += conj(q1[r]) * q2[r];
        g22 += conj(q2[r]) * q2[r];
    }
    /* Generalised 2x2 Hermitian problem H c = mu Gm c: solve by the characteristic
     * polynomial det(H - mu Gm) = 0. */
    double complex a = g11 * g22 - g12 * conj(g12);
    double complex b = -(h11 * g22 + h22 * g11 - h12 * conj(g12) - conj(h12) * g12);
    double complex c = h11 * h22 - h12 * conj(h12);
    double complex disc = csqrt(b * b - 4 * a * c);
    double complex mu[2] = { (-b + disc) / (2 * a), (-b - disc) / (2 * a) };
    if (creal(mu[1]) > creal(mu[0])) {
        double complex t = mu[0];
        mu[0] = mu[1];
        mu[1] = t;
    }
    double complex cv[2][2];
    for (int k = 0; k < 2; k++) {
        /* (H - mu G) c = 0: c = (-(h12 - mu g12), h11 - mu g11) or from the second row */
        double complex r11 = h11 - mu[k] * g11, r12 = h12 - mu[k] * g12;
        double complex r22 = h22 - mu[k] * g22;
        if (cabs(r11) + cabs(r12) >= cabs(r12) + cabs(r22)) {
            cv[k][0] = -r12;
            cv[k][1] = r11;
        } else {
            cv[k][0] = r22;
            cv[k][1] = -conj(r12);
        }
        if (cabs(cv[k][0]) + cabs(cv[k][1]) == 0.0) {
            cv[k][0] = k == 0;
            cv[k][1] = k == 1;
        }
    }
    for (size_t r = 0; r < ndof; r++) {
        double complex a1 = cv[0][0] * q1[r] + cv[0][1] * q2[r];
        double complex a2 = cv[1][0] * q1[r] + cv[1][1] * q2[r];
        q1[r] = a1;
        q2[r] = a2;
    }
}

static int near(double complex a, double complex b, double atol)
{
    return cabs(a - b) <= 1e-6 * cabs(a) + atol;
}

/* Sort modes [0, n) (with their shapes) by wd, real ones last by |lambda|. */
static void sort_modes(fe_mode *m, double complex *shape, size_t ndof, size_t n)
{
    for (size_t a = 1; a < n; a++)
        for (size_t b = a; b > 0; b--) {
            const fe_mode *x = &m[b - 1], *y = &m[b];
            int swap = x->real != y->real ? x->real > y->real
                     : x->real ? x->wn > y->wn : x->wd > y->wd;
            if (!swap)
                break;
            fe_mode t = m[b - 1];
            m[b - 1] = m[b];
            m[b] = t;
            if (shape)
                for (size_t r = 0; r < ndof; r++) {
                    double complex s = shape[(b - 1) * ndof + r];
                    shape[(b - 1) * ndof + r] = shape[b * ndof + r];
                    shape[b * ndof + r] = s;
                }
        }
}

/* Number the oscillatory modes, a degenerate neighbour pair sharing a number; keep the
 * first count numbers (0: all) and every real mode.  Returns the kept count. */
static size_t number_modes(fe_mode *m, double complex *shape, size_t ndof, size_t n,
                           size_t count, double atol, int circ)
{
    int g = 0;
    size_t k = 0;
    while (k < n && !m[k].real) {
        m[k].group = ++g;
        if (k + 1 < n && !m[k + 1].real && near(m[k].lambda, m[k + 1].lambda, atol)) {
            m[k + 1].group = g;
            if (circ && shape)
                circularise(ndof, shape + k * ndof, shape + (k + 1) * ndof);
            k += 2;
        } else {
            k++;
        }
    }
    size_t nosc = k, keep = 0;
    for (size_t a = 0; a < n; a++) {
        if (!m[a].real && count && (size_t)m[a].group > count)
            continue;
        if (a != keep) {
            m[keep] = m[a];
            if (shape)
                memmove(shape + keep * ndof, shape + a * ndof, ndof * sizeof *shape);
        }
        keep++;
    }
    (void)nosc;
    return keep;
}

static void finish_mode(fe_mode *md, double complex lam)
{
    md->lambda = lam;
    md->wd = cimag(lam);
    md->wn = cabs(lam);
    md->zeta = md->wn > 0.0 ? -creal(lam) / md->wn : 0.0;
}

int fe_modes_collect(const closed_loop *cl, const double complex *lam,
                     const double complex *vec, size_t count, fe_modes *r)
{
    size_t nx = cl->nx, nq = cl->nq, nd = cl->d->ndof, n = 0;
    double scale = 0.0;
    for (size_t k = 0; k < nx; k++)
        if (cabs(lam[k]) > scale)
            scale = cabs(lam[k]);
    r->mode = amb_calloc(nx, sizeof *r->mode);
    r->ndof = nd;
    r->shape = vec ? amb_alloc(nd * nx, sizeof *r->shape) : NULL;
    double complex *eta = amb_alloc(nq, sizeof *eta);
    if (!r->mode || (vec && !r->shape) || !eta) {
        amb_free(eta);
        return AMB_ENOMEM;
    }
    for (size_t k = 0; k < nx; k++) {
        /* A double real eigenvalue (the r and s axes of an isotropic bearing: integrator
         * and filter poles) comes out as a pair with a tiny imaginary part, from rounding
         * or, spinning, from the gyroscopic coupling: with |Im| <= 1e-3 |lambda| (a
         * damping ratio above 0.9999995) both members are non-oscillatory. */
        int real = fabs(cimag(lam[k])) <= 1e-3 * cabs(lam[k]);
        /* rigid-body modes of a free rotor: a defective zero that rounding smears to
         * ~sqrt(eps) of the largest eigenvalue; they are zero, non-oscillatory */
        int zero = cabs(lam[k]) <= 1e-8 * scale;
        real |= zero;
        if (!real && cimag(lam[k]) < 0.0)
            continue;
        fe_mode *md = &r->mode[n];
        finish_mode(md, zero ? 0.0 : real ? creal(lam[k]) : lam[k]);
        md->real = real;
        if (vec) {
            for (size_t q = 0; q < nq; q++)
                eta[q] = vec[k * nx + q];
            fe_dense_to_physical(cl->d, eta, r->shape + n * nd);
        }
        n++;
    }
    amb_free(eta);
    sort_modes(r->mode, r->shape, nd, n);
    n = number_modes(r->mode, r->shape, nd, n, count, 1e-9 * scale, 1);
    for (size_t k = 0; k < n; k++)
        if (r->shape) {
            normalise(nd, r->shape + k * nd);
            r->mode[k].whirl = fe_modes_whirl(nd / 4, r->shape + k * nd);
        }
    r->nmode = n;
    return AMB_OK;
}

/* Zero speed, undamped, free or on springs: K phi = w^2 M phi.  A free rotor with the
 * modal damping of fe_damping.h keeps these shapes exactly (C is diagonal in them): its
 * flexural mode i gets lambda = -zeta w_i + i w_i sqrt(1 - zeta^2). */
static int modes_symmetric(const fe_model *m, const fe_damping *dmp, const fe_modes_opts *o,
                           fe_modes *r)
{
    size_t n = m->ndof, nw;
    int rc = AMB_ENOMEM, dense = n <= FE_DAMPING_DENSE_MAX;
    double *kx = NULL, *K = NULL, *M = NULL, *lam = NULL, *vec = NULL;
    const rotor_desc *d = m->desc;
    if (dense)
        nw = n;
    else
        nw = 2 * (o->count ? o->count : 10) + 2;
    if (nw >= n && !dense)
        nw = n - 1;
    lam = amb_alloc(nw, sizeof *lam);
    vec = o->shapes ? amb_alloc(n * nw, sizeof *vec) : NULL;
    if (!lam || (o->shapes && !vec))
        goto done;
    if (dense) {
        K = amb_alloc(n * n, sizeof *K);
        M = amb_alloc(n * n, sizeof *M);
        if (!K || !M)
            goto done;
        fe_model_dense(m, 'K', K);
        fe_model_dense(m, 'M', M);
        if (o->kind == CLOSED_LOOP_STIFFNESS)
            for (size_t b = 0; b < d->namb; b++)
                for (size_t a = 0; a < 2; a++) {
                    size_t q = 4 * d->amb[b].node + a;
                    K[q * n + q] += o->stiffness;   /* k on r and s = k on x and y */
                }
        rc = eig_sym_dense(n, K, M, nw, lam, vec);
        snprintf(r->method, sizeof r->method, "dense symmetric (LAPACK dsygvd), %zu DOF", n);
    } else {
        kx = amb_alloc(m->nnz, sizeof *kx);
        if (!kx)
            goto done;
        memcpy(kx, m->kx, m->nnz * sizeof *kx);
        if (o->kind == CLOSED_LOOP_STIFFNESS)
            for (size_t b = 0; b < d->namb; b++)
                for (size_t a = 0; a < 2; a++) {
                    size_t q = 4 * d->amb[b].node + a;
                    kx[fe_model_find(m, q, q)] += o->stiffness;
                }
        int plane = 0;
        rc = eig_plane_solve(m, kx, -1.0, nw, lam, vec, &plane);
        snprintf(r->method, sizeof r->method, plane
                 ? "ARPACK shift-invert on one bending plane, banded Cholesky, %zu DOF"
                 : "ARPACK shift-invert, CHOLMOD factorisation, %zu DOF", n);
    }
    if (rc != AMB_OK)
        goto done;
    rc = AMB_ENOMEM;
    r->mode = amb_calloc(nw, sizeof *r->mode);
    r->ndof = n;
    r->shape = vec ? amb_alloc(n * nw, sizeof *r->shape) : NULL;
    if (!r->mode || (vec && !r->shape))
        goto done;
    for (size_t k = 0; k < nw; k++) {
        double w = lam[k] > 0.0 ? sqrt(lam[k]) : 0.0;
        if (o->kind == CLOSED_LOOP_FREE && k < 4)
            w = 0.0;                         /* the four rigid modes of a free shaft */
        double z = dmp && k >= 4 && k - 4 < dmp->nmode ? dmp->zeta : 0.0;
        finish_mode(&r->mode[k], w * (-z + I * sqrt(1.0 - z * z)));
        if (vec) {
            for (size_t q = 0; q < n; q++)
                r->shape[k * n + q] = vec[k * n + q];
            normalise(n, r->shape + k * n);
        }
    }
    double wtop = sqrt(fabs(lam[nw - 1]));
    r->nmode = number_modes(r->mode, r->shape, n, nw, o->count, 1e-9 * wtop + 1e-9, 0);
    r->ncoord = n;
    rc = AMB_OK;
done:
    amb_free(kx);
    amb_free(K);
    amb_free(M);
    amb_free(lam);
    amb_free(vec);
    return rc;
}

int fe_modes_compute(const fe_model *m, const fe_damping *dmp, const fe_modes_opts *o,
                     fe_modes **out, amb_diag *diag)
{
    int rc = AMB_ENOMEM;
    fe_dense *d = NULL;
    closed_loop *cl = NULL;
    double complex *lam = NULL, *vec = NULL;
    fe_modes *r = amb_calloc(1, sizeof *r);
    *out = NULL;
    if (!r)
        return AMB_ENOMEM;
    int damped = dmp && dmp->nmode > 0;
    if (o->speed == 0.0 && o->kind != CLOSED_LOOP_CONTROLLER &&
        (!damped || o->kind == CLOSED_LOOP_FREE)) {
        rc = modes_symmetric(m, damped ? dmp : NULL, o, r);
        goto done;
    }
    if (m->ndof <= FE_MODES_DENSE_MAX && (o->nreduce == 0 || o->nreduce >= m->ndof)) {
        rc = fe_dense_full(m, dmp, &d);
    } else {
        size_t nr = o->nreduce ? o->nreduce : 2 * (o->count ? o->count : 10) + 8;
        if (nr < 40)
            nr = 40;
        if (nr >= m->ndof)
            nr = m->ndof - 1;
        rc = fe_reduce_create(m, dmp, nr, 0.0, &d);
    }
    if (rc != AMB_OK)
        goto done;
    closed_loop_opts co = { o->kind, o->stiffness, o->ax };
    rc = closed_loop_create(d, m->desc, &co, &cl, diag);
    if (rc != AMB_OK)
        goto done;
    closed_loop_set_speed(cl, o->speed);
    rc = AMB_ENOMEM;
    lam = amb_alloc(cl->nx, sizeof *lam);
    vec = amb_alloc(cl->nx * cl->nx, sizeof *vec);
    if (!lam || !vec)
        goto done;
    rc = closed_loop_eig(cl, lam, vec);
    if (rc != AMB_OK)
        goto done;
    rc = fe_modes_collect(cl, lam, vec, o->count, r);
    if (rc != AMB_OK)
        goto done;
    if (!o->shapes) {
        r->shape = amb_free(r->shape);
    }
    r->ncoord = d->n;
    if (d->T)
        snprintf(r->method, sizeof r->method, "modal reduction to %zu modes of %zu DOF, "
                 "state space (LAPACK dgeev)", d->n, m->ndof);
    else
        snprintf(r->method, sizeof r->method, "state space (LAPACK dgeev), %zu DOF, "
                 "%zu states", m->ndof, cl->nx);
done:
    amb_free(lam);
    amb_free(vec);
    closed_loop_free(cl);
    fe_dense_free(d);
    if (rc != AMB_OK)
        r = fe_modes_free(r);
    *out = r;
    return rc;
}

fe_modes *fe_modes_free(fe_modes *r)
{
    if (r) {
        amb_free(r->mode);
        amb_free(r->shape);
        amb_free(r);
    }
    return NULL;
}
