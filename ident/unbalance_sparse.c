/* unbalance_sparse.c - the exact sparse path of the unbalance response: KLU with
 * refactorisation on a fixed pattern, or UMFPACK (see unbalance_sparse.h). */
#include "unbalance_sparse.h"

#include <cholmod.h>
#include <klu.h>
#include <math.h>
#include <string.h>
#include <umfpack.h>

#include "amb_base.h"

struct unbalance_sparse {
    size_t n, nnz, naxis;
    SuiteSparse_long *p, *i;   /* union pattern (CSC, sorted rows) */
    double *mx, *kx, *gx;      /* nnz: M, K, G on the pattern */
    long *pos;                 /* naxis x 8: [row a][col b] sensor block then bearing block */
    double (*u)[2];            /* naxis axis directions */
    int umf;                   /* 1: UMFPACK, 0: KLU */
    klu_l_symbolic *klu;       /* KLU ordering */
    void *umf_symbolic;
    double control[UMFPACK_CONTROL];
};

struct unbalance_sparse_work {
    const unbalance_sparse *s;
    double *z;                 /* KLU: 2 nnz (re, im pairs); UMFPACK: nnz real parts */
    double *zz;                /* UMFPACK: nnz imaginary parts */
    double *bx, *bz, *xx, *xz; /* UMFPACK: n each */
    klu_l_common common;
    klu_l_numeric *num;        /* the last factorisation (its pivots are reused) */
    double rgrowth0;           /* reciprocal pivot growth of the last full factorisation */
};

static long find_pos(const SuiteSparse_long *p, const SuiteSparse_long *i, size_t row, size_t col)
{
    SuiteSparse_long lo = p[col], hi = p[col + 1];
    while (lo < hi) {
        SuiteSparse_long mid = lo + (hi - lo) / 2;
        if ((size_t)i[mid] < row)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < p[col + 1] && (size_t)i[lo] == row ? (long)lo : -1;
}

/* Union pattern: FE pattern plus the 2x2 blocks bearing rows x sensor columns. */
static int build_pattern(unbalance_sparse *r, const fe_model *m, const size_t *brg_node,
                         const size_t *sen_node)
{
    int rc = AMB_ENOMEM;
    cholmod_common cc;
    cholmod_triplet *t = NULL;
    cholmod_sparse *a = NULL;
    cholmod_l_start(&cc);
    cc.print = 0;
    size_t nz = m->nnz + 4 * r->naxis;
    t = cholmod_l_allocate_triplet(r->n, r->n, nz, 0, CHOLMOD_PATTERN, &cc);
    if (!t)
        goto done;
    SuiteSparse_long *ti = t->i, *tj = t->j;
    size_t k = 0;
    for (size_t c = 0; c < r->n; c++)
        for (fe_idx q = m->p[c]; q < m->p[c + 1]; q++) {
            ti[k] = m->i[q];
            tj[k++] = (SuiteSparse_long)c;
        }
    for (size_t j = 0; j < r->naxis; j++)
        for (int ra = 0; ra < 2; ra++)
            for (int cb = 0; cb < 2; cb++) {
                ti[k] = (SuiteSparse_long)(4 * brg_node[j] + (size_t)ra);
                tj[k++] = (SuiteSparse_long)(4 * sen_node[j] + (size_t)cb);
            }
    t->nnz = k;
    a = cholmod_l_triplet_to_sparse(t, nz, &cc);
    if (!a)
        goto done;
    const SuiteSparse_long *ap = a->p, *ai = a->i;
    r->nnz = (size_t)ap[r->n];
    r->p = amb_alloc(r->n + 1, sizeof *r->p);
    r->i = amb_alloc(r->nnz, sizeof *r->i);
    r->mx = amb_calloc(r->nnz, sizeof *r->mx);
    r->kx = amb_calloc(r->nnz, sizeof *r->kx);
    r->gx = amb_calloc(r->nnz, sizeof *r->gx);
    r->pos = amb_alloc(8 * r->naxis + 1, sizeof *r->pos);
    if (!r->p || !r->i || !r->mx || !r->kx || !r->gx || !r->pos)
        goto done;
    memcpy(r->p, ap, (r->n + 1) * sizeof *r->p);
    memcpy(r->i, ai, r->nnz * sizeof *r->i);
    for (size_t c = 0; c < r->n; c++)
        for (fe_idx q = m->p[c]; q < m->p[c + 1]; q++) {
            long at = find_pos(r->p, r->i, (size_t)m->i[q], c);
            r->mx[at] += m->mx[q];
            r->kx[at] += m->kx[q];
            r->gx[at] += m->gx[q];
        }
    for (size_t j = 0; j < r->naxis; j++)
        for (int ra = 0; ra < 2; ra++)
            for (int cb = 0; cb < 2; cb++) {
                size_t row = 4 * brg_node[j] + (size_t)ra;
                r->pos[8 * j + 2 * (size_t)ra + (size_t)cb] =
                    find_pos(r->p, r->i, row, 4 * sen_node[j] + (size_t)cb);
                r->pos[8 * j + 4 + 2 * (size_t)ra + (size_t)cb] =
                    find_pos(r->p, r->i, row, 4 * brg_node[j] + (size_t)cb);
            }
    rc = AMB_OK;
done:
    cholmod_l_free_sparse(&a, &cc);
    cholmod_l_free_triplet(&t, &cc);
    cholmod_l_finish(&cc);
    return rc;
}

/* Z values at speed w with axes ax: K - w^2 M + i w^2 G + bearings (the damping is the
 * caller's low-rank term). zz NULL: z holds (re, im) pairs (KLU); else z the real parts. */
static void z_values(const unbalance_sparse *r, double w, const amb_axis *ax, double *z,
                     double *zz)
{
    size_t s = zz ? 1 : 2;
    double *zi = zz ? zz : z + 1;
    for (size_t k = 0; k < r->nnz; k++) {
        z[s * k] = r->kx[k] - w * w * r->mx[k];
        zi[s * k] = w * w * r->gx[k];
    }
    for (size_t j = 0; j < r->naxis; j++) {
        double complex al = ax[j].ki * amb_model_ctrl(&ax[j], I * w), be = -ax[j].ks;
        for (int a = 0; a < 2; a++)
            for (int b = 0; b < 2; b++) {
                double uu = r->u[j][a] * r->u[j][b];
                size_t ps = (size_t)r->pos[8 * j + 2 * a + b];
                size_t pb = (size_t)r->pos[8 * j + 4 + 2 * a + b];
                z[s * ps] += creal(al) * uu;
                zi[s * ps] += cimag(al) * uu;
                z[s * pb] += creal(be) * uu;
                zi[s * pb] += cimag(be) * uu;
            }
    }
}

/* The ordering: KLU the natural one (BTF only); UMFPACK on the values at 100 rad/s with
 * the description's axes. */
static int analyse(unbalance_sparse *r, const amb_axis *ax0)
{
    if (!r->umf) {
        klu_l_common c;
        klu_l_defaults(&c);
        /* the natural order of the chain: its fill stays in the band (plus the spans
         * between bearing and sensor nodes); measured 6 % faster than AMD's */
        r->klu = klu_l_analyze_given((SuiteSparse_long)r->n, r->p, r->i, NULL, NULL, &c);
        return r->klu ? AMB_OK : c.status == KLU_OUT_OF_MEMORY ? AMB_ENOMEM : AMB_ESINGULAR;
    }
    double *zx = amb_alloc(r->nnz, sizeof *zx), *zz = amb_alloc(r->nnz, sizeof *zz);
    int rc = AMB_ENOMEM;
    if (zx && zz) {
        z_values(r, 100.0, ax0, zx, zz);
        umfpack_zl_defaults(r->control);
        r->control[UMFPACK_IRSTEP] = 0;    /* partial pivoting is accurate enough here */
        /* the pattern is symmetric but for the bearing-sensor blocks: the symmetric
         * strategy keeps the band of the FE chain (AMD on A + A^T) */
        r->control[UMFPACK_STRATEGY] = UMFPACK_STRATEGY_SYMMETRIC;
        double info[UMFPACK_INFO];
        SuiteSparse_long st = umfpack_zl_symbolic((SuiteSparse_long)r->n, (SuiteSparse_long)r->n,
                                                  r->p, r->i, zx, zz, &r->umf_symbolic,
                                                  r->control, info);
        rc = st == UMFPACK_OK ? AMB_OK
           : st == UMFPACK_ERROR_out_of_memory ? AMB_ENOMEM : AMB_ESINGULAR;
    }
    amb_free(zx);
    amb_free(zz);
    return rc;
}

int unbalance_sparse_create(const fe_model *m, size_t naxis, const size_t *brg_node,
                            const size_t *sen_node, const double (*u)[2], const amb_axis *ax0,
                            int umf, unbalance_sparse **out)
{
    *out = NULL;
    unbalance_sparse *r = amb_calloc(1, sizeof *r);
    if (!r)
        return AMB_ENOMEM;
    r->n = m->ndof;
    r->naxis = naxis;
    r->umf = umf;
    r->u = amb_alloc(naxis + 1, sizeof *r->u);
    int rc = r->u ? AMB_OK : AMB_ENOMEM;
    if (rc == AMB_OK) {
        memcpy(r->u, u, naxis * sizeof *r->u);
        rc = build_pattern(r, m, brg_node, sen_node);
    }
    if (rc == AMB_OK)
        rc = analyse(r, ax0);
    if (rc != AMB_OK)
        r = unbalance_sparse_free(r);
    *out = r;
    return rc;
}

unbalance_sparse *unbalance_sparse_free(unbalance_sparse *r)
{
    if (r) {
        amb_free(r->p);
        amb_free(r->i);
        amb_free(r->mx);
        amb_free(r->kx);
        amb_free(r->gx);
        amb_free(r->pos);
        amb_free(r->u);
        if (r->klu) {
            klu_l_common c;
            klu_l_defaults(&c);
            klu_l_free_symbolic(&r->klu, &c);
        }
        if (r->umf_symbolic)
            umfpack_zl_free_symbolic(&r->umf_symbolic);
        amb_free(r);
    }
    return NULL;
}

int unbalance_sparse_work_create(const unbalance_sparse *s, unbalance_sparse_work **out)
{
    unbalance_sparse_work *w = amb_calloc(1, sizeof *w);
    *out = NULL;
    if (!w)
        return AMB_ENOMEM;
    w->s = s;
    klu_l_defaults(&w->common);
    int ok;
    if (s->umf) {
        w->z = amb_alloc(s->nnz, sizeof *w->z);
        w->zz = amb_alloc(s->nnz, sizeof *w->zz);
        w->bx = amb_alloc(s->n, sizeof *w->bx);
        w->bz = amb_alloc(s->n, sizeof *w->bz);
        w->xx = amb_alloc(s->n, sizeof *w->xx);
        w->xz = amb_alloc(s->n, sizeof *w->xz);
        ok = w->z && w->zz && w->bx && w->bz && w->xx && w->xz;
    } else {
        w->z = amb_alloc(2 * s->nnz, sizeof *w->z);
        ok = w->z != NULL;
    }
    if (!ok)
        return unbalance_sparse_work_free(w), AMB_ENOMEM;
    *out = w;
    return AMB_OK;
}

unbalance_sparse_work *unbalance_sparse_work_free(unbalance_sparse_work *w)
{
    if (w) {
        if (w->num)
            klu_zl_free_numeric(&w->num, &w->common);
        amb_free(w->z);
        amb_free(w->zz);
        amb_free(w->bx);
        amb_free(w->bz);
        amb_free(w->xx);
        amb_free(w->xz);
        amb_free(w);
    }
    return NULL;
}

void unbalance_sparse_work_restart(unbalance_sparse_work *w)
{
    if (w && w->num)
        klu_zl_free_numeric(&w->num, &w->common);
}

static int klu_status(const klu_l_common *c)
{
    return c->status == KLU_OUT_OF_MEMORY ? AMB_ENOMEM : AMB_ESINGULAR;
}

/* KLU: refactorise with the last pivots while their growth stays moderate; else anew. */
static int solve_klu(const unbalance_sparse *s, unbalance_sparse_work *w, double complex *Y,
                     size_t ncol)
{
    klu_l_common *c = &w->common;
    int fresh = 0;
    if (w->num) {
        if (!klu_zl_refactor(s->p, s->i, w->z, s->klu, w->num, c)
            || !klu_zl_rgrowth(s->p, s->i, w->z, s->klu, w->num, c)
            || !(c->rgrowth >= 0.1 * w->rgrowth0))
            klu_zl_free_numeric(&w->num, c);
    }
    if (!w->num) {
        w->num = klu_zl_factor(s->p, s->i, w->z, s->klu, c);
        if (!w->num)
            return klu_status(c);
        fresh = 1;
    }
    if (fresh) {
        if (!klu_zl_rgrowth(s->p, s->i, w->z, s->klu, w->num, c))
            return klu_status(c);
        w->rgrowth0 = c->rgrowth;
    }
    if (c->status == KLU_SINGULAR)
        return AMB_ESINGULAR;
    if (!klu_zl_solve(s->klu, w->num, (SuiteSparse_long)s->n, (SuiteSparse_long)ncol,
                      (double *)Y, c))
        return klu_status(c);
    return AMB_OK;
}

/* UMFPACK: numeric factorisation and one solve per column (the former path). */
static int solve_umf(const unbalance_sparse *s, unbalance_sparse_work *w, double complex *Y,
                     size_t ncol)
{
    size_t n = s->n;
    void *num = NULL;
    double info[UMFPACK_INFO];
    SuiteSparse_long st = umfpack_zl_numeric(s->p, s->i, w->z, w->zz, s->umf_symbolic, &num,
                                             s->control, info);
    if (st != UMFPACK_OK) {
        if (num)
            umfpack_zl_free_numeric(&num);
        return st == UMFPACK_ERROR_out_of_memory ? AMB_ENOMEM : AMB_ESINGULAR;
    }
    for (size_t c = 0; c < ncol && st == UMFPACK_OK; c++) {
        for (size_t r = 0; r < n; r++) {
            w->bx[r] = creal(Y[c * n + r]);
            w->bz[r] = cimag(Y[c * n + r]);
        }
        st = umfpack_zl_solve(UMFPACK_A, s->p, s->i, w->z, w->zz, w->xx, w->xz, w->bx,
                              w->bz, num, s->control, info);
        for (size_t r = 0; r < n; r++)
            Y[c * n + r] = w->xx[r] + I * w->xz[r];
    }
    umfpack_zl_free_numeric(&num);
    return st == UMFPACK_OK ? AMB_OK : AMB_ESINGULAR;
}

int unbalance_sparse_solve(const unbalance_sparse *s, unbalance_sparse_work *w, double om,
                           const amb_axis *ax, double complex *Y, size_t ncol)
{
    z_values(s, om, ax, w->z, s->umf ? w->zz : NULL);
    return s->umf ? solve_umf(s, w, Y, ncol) : solve_klu(s, w, Y, ncol);
}
