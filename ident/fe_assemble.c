/* fe_assemble.c - global M, G, K of shaft elements and rigid disks (fe_assemble.h). */
#include "fe_assemble.h"

#include <string.h>

#include "fe_element.h"

/* Check every node index in the description. */
static int check_nodes(const rotor_desc *d, amb_diag *diag)
{
    size_t nn = d->nelem + 1;
    if (d->nelem == 0 || !d->elem)
        return amb_diag_set(diag, 0, 0, "rotor has no shaft elements; expected at least one");
    for (size_t k = 0; k < d->ndisk; k++)
        if (d->disk[k].node >= nn)
            return amb_diag_set(diag, 0, 0, "disk '%s' on node %zu; expected a node 1..%zu",
                                d->disk[k].name, d->disk[k].node + 1, nn);
    for (size_t k = 0; k < d->namb; k++)
        if (d->amb[k].node >= nn || d->amb[k].sensor_node >= nn)
            return amb_diag_set(diag, 0, 0, "bearing '%s' on node %zu, sensor node %zu; "
                                "expected nodes 1..%zu", d->amb[k].name, d->amb[k].node + 1,
                                d->amb[k].sensor_node + 1, nn);
    for (size_t k = 0; k < d->nsensor; k++)
        if (d->sensor[k].node >= nn)
            return amb_diag_set(diag, 0, 0, "sensor '%s' on node %zu; expected a node 1..%zu",
                                d->sensor[k].name, d->sensor[k].node + 1, nn);
    return AMB_OK;
}

/* The shared pattern: element e couples nodes e and e + 1 in a full 8 x 8 block (zeros
 * stored too), disks sit in the diagonal 4 x 4 blocks, so column c of node n holds the
 * rows of nodes n - 1 .. n + 1 (those that exist), sorted. */
static void chain_pattern(size_t nn, fe_idx *p, fe_idx *i)
{
    size_t k = 0;
    for (size_t c = 0; c < 4 * nn; c++) {
        size_t n = c / 4, lo = n ? n - 1 : 0, hi = n + 1 < nn ? n + 1 : n;
        p[c] = (fe_idx)k;
        for (size_t r = 4 * lo; r < 4 * hi + 4; r++)
            i[k++] = (fe_idx)r;
    }
    p[4 * nn] = (fe_idx)k;
}

/* Position of (r, c) in the chain pattern (r within the column's rows). */
static size_t chain_at(const fe_idx *p, size_t r, size_t c)
{
    size_t n = c / 4, lo = n ? n - 1 : 0;
    return (size_t)p[c] + (r - 4 * lo);
}

/* Add element block a (8 x 8, column-major) into x at element e's columns. */
static void add_block8(const fe_idx *p, size_t e, const double *a, double *x)
{
    for (size_t c = 0; c < 8; c++) {
        double *col = x + chain_at(p, 4 * e, 4 * e + c);   /* rows 4e .. 4e + 7 */
        for (size_t r = 0; r < 8; r++)
            col[r] += a[c * 8 + r];
    }
}

/* M, G, K in one pass over the elements, then the disks, added into entries that start as
 * -0 (so that the first addition is exact, sign of zero included): per entry the sums a
 * triplet list summed in its order gives.  An element equal to the one before it (a
 * refined shaft is made of runs of equal elements) reuses its matrices, which are the
 * same to the bit.  Returns the 1-based number of a bad element, or 0. */
static size_t fill_values(const rotor_desc *d, const fe_idx *p, size_t nnz, double *mx,
                          double *gx, double *kx)
{
    for (size_t k = 0; k < nnz; k++)
        mx[k] = gx[k] = kx[k] = -0.0;
    fe_element_mats em;
    for (size_t e = 0; e < d->nelem; e++) {
        if ((e == 0 || memcmp(&d->elem[e], &d->elem[e - 1], sizeof d->elem[e]) != 0) &&
            fe_element_matrices(&d->elem[e], &em) != AMB_OK)
            return e + 1;
        add_block8(p, e, em.m, mx);
        add_block8(p, e, em.g, gx);
        add_block8(p, e, em.k, kx);
    }
    for (size_t k = 0; k < d->ndisk; k++) {
        double m[16], g[16];
        fe_element_disk(&d->disk[k], m, g);
        size_t q = 4 * d->disk[k].node;
        for (size_t c = 0; c < 4; c++) {
            size_t at = chain_at(p, q, q + c);
            for (size_t r = 0; r < 4; r++) {
                mx[at + r] += m[c * 4 + r];
                gx[at + r] += g[c * 4 + r];
                kx[at + r] += 0.0;
            }
        }
    }
    return 0;
}

int fe_model_create(const rotor_desc *desc, fe_model **out, amb_diag *diag)
{
    int rc = check_nodes(desc, diag);
    *out = NULL;
    if (rc != AMB_OK)
        return rc;
    rc = AMB_ENOMEM;
    fe_model *m = amb_calloc(1, sizeof *m);
    if (!m)
        goto done;
    m->desc = desc;
    m->nnode = desc->nelem + 1;
    m->ndof = 4 * m->nnode;

    size_t nn = m->nnode;
    m->nnz = 16 * (3 * nn - 2);   /* 4 x 4 blocks: nn diagonal, 2 (nn - 1) beside it */
    m->p = amb_alloc(m->ndof + 1, sizeof *m->p);
    m->i = amb_alloc(m->nnz, sizeof *m->i);
    m->mx = amb_alloc(m->nnz, sizeof *m->mx);
    m->gx = amb_alloc(m->nnz, sizeof *m->gx);
    m->kx = amb_alloc(m->nnz, sizeof *m->kx);
    if (!m->p || !m->i || !m->mx || !m->gx || !m->kx)
        goto done;
    chain_pattern(nn, m->p, m->i);
    size_t bad = fill_values(desc, m->p, m->nnz, m->mx, m->gx, m->kx);
    if (bad) {
        rc = amb_diag_set(diag, 0, 0, "shaft element %zu has a non-positive length, "
                          "diameter, modulus or density; expected positive numbers "
                          "(inner diameter below the outer)", bad);
        goto done;
    }
    rc = AMB_OK;
done:
    if (rc != AMB_OK)
        m = fe_model_free(m);
    *out = m;
    return rc;
}

fe_model *fe_model_free(fe_model *m)
{
    if (m) {
        amb_free(m->p);
        amb_free(m->i);
        amb_free(m->mx);
        amb_free(m->gx);
        amb_free(m->kx);
        amb_free(m);
    }
    return NULL;
}

static const double *values(const fe_model *m, char which)
{
    return which == 'M' ? m->mx : which == 'G' ? m->gx : m->kx;
}

void fe_model_dense(const fe_model *m, char which, double *out)
{
    const double *x = values(m, which);
    size_t n = m->ndof;
    memset(out, 0, n * n * sizeof *out);
    for (size_t c = 0; c < n; c++)
        for (fe_idx k = m->p[c]; k < m->p[c + 1]; k++)
            out[c * n + (size_t)m->i[k]] += x[k];
}

void fe_model_mult(const fe_model *m, char which, const double *x, double *y)
{
    const double *a = values(m, which);
    memset(y, 0, m->ndof * sizeof *y);
    for (size_t c = 0; c < m->ndof; c++)
        for (fe_idx k = m->p[c]; k < m->p[c + 1]; k++)
            y[m->i[k]] += a[k] * x[c];
}

long fe_model_find(const fe_model *m, size_t row, size_t col)
{
    if (col >= m->ndof)
        return -1;
    fe_idx lo = m->p[col], hi = m->p[col + 1];
    while (lo < hi) {
        fe_idx mid = lo + (hi - lo) / 2;
        if ((size_t)m->i[mid] < row)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < m->p[col + 1] && (size_t)m->i[lo] == row ? (long)lo : -1;
}
