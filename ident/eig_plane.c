/* eig_plane.c - zero-speed eigenpairs of a rotor from one bending plane: banded Cholesky
 * and the ARPACK driver (eig_plane.h). */
#include "eig_plane.h"

#include <string.h>

#include <lapacke.h>

#include "amb_base.h"
#include "eig_sym.h"

enum { KD = 3, LDAB = KD + 1 };   /* half-bandwidth of a plane's chain, band rows */

/* The plane of full DOF d (0: x-z, 1: y-z), its index in the plane's numbering and the
 * sign of the plane coordinate (x, phi_y) and (y, -phi_x). */
static int dof_plane(size_t d, size_t *k, double *sgn)
{
    size_t node = d / 4, a = d % 4;
    *k = 2 * node + (a >= 2);
    *sgn = a == 2 ? -1.0 : 1.0;
    return a == 1 || a == 2;
}

/* The upper bands (LAPACK 'U' storage, LDAB x n2) of K and M in each plane; 0 if the
 * structure of eig_plane.h does not hold. */
static int plane_bands(const fe_model *m, const double *kx, double *kb[2], double *mb[2])
{
    size_t n2 = m->ndof / 2;
    for (int pl = 0; pl < 2; pl++) {
        memset(kb[pl], 0, LDAB * n2 * sizeof *kb[pl]);
        memset(mb[pl], 0, LDAB * n2 * sizeof *mb[pl]);
    }
    for (size_t c = 0; c < m->ndof; c++) {
        size_t pc, pr;
        double sc, sr;
        int plc = dof_plane(c, &pc, &sc);
        for (fe_idx q = m->p[c]; q < m->p[c + 1]; q++) {
            int plr = dof_plane((size_t)m->i[q], &pr, &sr);
            if (plr != plc) {
                if (kx[q] != 0.0 || m->mx[q] != 0.0)
                    return 0;
                continue;
            }
            if (pr > pc)
                continue;   /* the lower triangle: only the upper one is read */
            if (pc - pr > KD)
                return 0;
            size_t at = KD + pr - pc + pc * LDAB;
            kb[plc][at] = sr * sc * kx[q];
            mb[plc][at] = sr * sc * m->mx[q];
        }
    }
    for (size_t k = 0; k < LDAB * n2; k++)
        if (kb[0][k] != kb[1][k] || mb[0][k] != mb[1][k])
            return 0;
    return 1;
}

/* The one-plane operator: the Cholesky factor of K - sigma M and M, both banded. */
typedef struct plane_op {
    size_t n;
    const double *lb, *mb;
} plane_op;

static int plane_solve(void *ctx, const double *b, double *y)
{
    const plane_op *o = ctx;
    memcpy(y, b, o->n * sizeof *y);
    lapack_int info = LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'U', (lapack_int)o->n, KD, 1, o->lb,
                                     LDAB, y, (lapack_int)o->n);
    return info == 0 ? AMB_OK : AMB_EINTERNAL;
}

/* y = M x, M symmetric in upper band storage: row r is a gather over r - KD .. r + KD. */
static void plane_mass(void *ctx, const double *x, double *y)
{
    const plane_op *o = ctx;
    size_t n = o->n;
    const double *a = o->mb;
    for (size_t r = 0; r < n; r++) {
        double s = a[KD + r * LDAB] * x[r];
        size_t lo = r >= KD ? r - KD : 0, hi = r + KD < n ? r + KD : n - 1;
        for (size_t c = lo; c < r; c++)
            s += a[KD + c - r + r * LDAB] * x[c];      /* A(c, r), c < r */
        for (size_t c = r + 1; c <= hi; c++)
            s += a[KD + r - c + c * LDAB] * x[c];      /* A(r, c), r < c */
        y[r] = s;
    }
}

int eig_plane_applies(const fe_model *m, const double *kx)
{
    size_t n2 = m->ndof / 2;
    double *kb[2], *mb[2];
    kb[0] = amb_alloc(4 * LDAB * n2, sizeof *kb[0]);
    if (!kb[0])
        return 0;
    kb[1] = kb[0] + LDAB * n2;
    mb[0] = kb[1] + LDAB * n2;
    mb[1] = mb[0] + LDAB * n2;
    int ok = plane_bands(m, kx, kb, mb);
    amb_free(kb[0]);
    return ok;
}

/* Both members of each plane pair in the full DOFs: x-z (x, phi_y), y-z (y, -phi_x). */
static void spread(size_t ndof, size_t npair, size_t nwant, const double *v, double *vec)
{
    size_t n2 = ndof / 2;
    memset(vec, 0, ndof * nwant * sizeof *vec);
    for (size_t j = 0; j < npair; j++)
        for (int pl = 0; pl < 2 && 2 * j + (size_t)pl < nwant; pl++) {
            double *out = vec + (2 * j + (size_t)pl) * ndof;
            const double *in = v + j * n2;
            for (size_t node = 0; node < ndof / 4; node++) {
                out[4 * node + (pl ? 1 : 0)] = in[2 * node];
                out[4 * node + (pl ? 2 : 3)] = pl ? -in[2 * node + 1] : in[2 * node + 1];
            }
        }
}

int eig_plane_solve(const fe_model *m, const double *kx, double sigma, size_t nwant,
                    double *lambda, double *vec, int *plane)
{
    size_t n = m->ndof, n2 = n / 2, npair = (nwant + 1) / 2;
    if (plane)
        *plane = 0;
    if (nwant == 0 || nwant >= n)
        return AMB_EINPUT;
    int rc = AMB_ENOMEM;
    double *kb[2], *mb[2], *lam = NULL, *v = NULL;
    kb[0] = amb_alloc(4 * LDAB * n2, sizeof *kb[0]);
    if (!kb[0])
        return AMB_ENOMEM;
    kb[1] = kb[0] + LDAB * n2;
    mb[0] = kb[1] + LDAB * n2;
    mb[1] = mb[0] + LDAB * n2;
    /* one plane's ARPACK needs 2 npair + 1 <= n2 Lanczos vectors; a smaller model goes
     * the whole way */
    if (2 * npair + 1 > n2 || !plane_bands(m, kx, kb, mb)) {
        amb_free(kb[0]);
        return eig_sym_sparse(n, m->p, m->i, kx, m->mx, sigma, nwant, lambda, vec, NULL, NULL);
    }
    lam = amb_alloc(npair, sizeof *lam);
    v = vec ? amb_alloc(n2 * npair, sizeof *v) : NULL;
    if (!lam || (vec && !v))
        goto done;
    /* K - sigma M into kb[0] (kb[1], the y-z copy, is no longer needed) */
    for (size_t k = 0; k < LDAB * n2; k++)
        kb[0][k] -= sigma * mb[0][k];
    lapack_int info = LAPACKE_dpbtrf(LAPACK_COL_MAJOR, 'U', (lapack_int)n2, KD, kb[0], LDAB);
    if (info != 0) {
        rc = info < 0 ? AMB_EINTERNAL : AMB_ESINGULAR;
        goto done;
    }
    plane_op po = { n2, kb[0], mb[0] };
    eig_sym_op op = { plane_solve, plane_mass, &po };
    rc = eig_sym_arpack(n2, &op, sigma, npair, lam, v, NULL, NULL);
    if (rc != AMB_OK)
        goto done;
    for (size_t k = 0; k < nwant; k++)
        lambda[k] = lam[k / 2];
    if (vec)
        spread(n, npair, nwant, v, vec);
    if (plane)
        *plane = 1;
done:
    amb_free(kb[0]);
    amb_free(lam);
    amb_free(v);
    return rc;
}
