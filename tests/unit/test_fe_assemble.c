/* test_fe_assemble.c - the direct assembly of M, G, K on the chain pattern against the
 * triplet assembly it replaced (every 8 x 8 element block and 4 x 4 disk block as CHOLMOD
 * triplets, summed by cholmod_l_triplet_to_sparse): the same pattern and the same bits,
 * on the thesis rig, the rig refined 7 times (refined elements, disks between) and a
 * rotor of one element; and M, K symmetric, G skew-symmetric, exactly. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <cholmod.h>

#include "amb_base.h"
#include "bath_fixture.h"
#include "fe_assemble.h"
#include "fe_element.h"
#include "rotor_refine.h"

/* The former assembly of matrix `which` (0 M, 1 G, 2 K) into a CHOLMOD sparse matrix. */
static cholmod_sparse *by_triplets(const rotor_desc *d, int which, cholmod_common *cc)
{
    size_t n = 4 * (d->nelem + 1), nz = 64 * d->nelem + 16 * d->ndisk, k = 0;
    cholmod_triplet *t = cholmod_l_allocate_triplet(n, n, nz, 0, CHOLMOD_REAL, cc);
    assert_non_null(t);
    SuiteSparse_long *ti = t->i, *tj = t->j;
    double *tx = t->x;
    for (size_t e = 0; e < d->nelem; e++) {
        fe_element_mats em;
        assert_int_equal(fe_element_matrices(&d->elem[e], &em), AMB_OK);
        const double *a = which == 0 ? em.m : which == 1 ? em.g : em.k;
        for (int c = 0; c < 8; c++)
            for (int r = 0; r < 8; r++, k++) {
                ti[k] = (SuiteSparse_long)(4 * e + (size_t)r);
                tj[k] = (SuiteSparse_long)(4 * e + (size_t)c);
                tx[k] = a[c * 8 + r];
            }
    }
    for (size_t q = 0; q < d->ndisk; q++) {
        double m[16], g[16];
        fe_element_disk(&d->disk[q], m, g);
        for (int c = 0; c < 4; c++)
            for (int r = 0; r < 4; r++, k++) {
                ti[k] = (SuiteSparse_long)(4 * d->disk[q].node + (size_t)r);
                tj[k] = (SuiteSparse_long)(4 * d->disk[q].node + (size_t)c);
                tx[k] = which == 0 ? m[c * 4 + r] : which == 1 ? g[c * 4 + r] : 0.0;
            }
    }
    t->nnz = k;
    cholmod_sparse *a = cholmod_l_triplet_to_sparse(t, nz, cc);
    cholmod_l_free_triplet(&t, cc);
    assert_non_null(a);
    return a;
}

static void check_same(const rotor_desc *d)
{
    fe_model *m = NULL;
    assert_int_equal(fe_model_create(d, &m, NULL), AMB_OK);
    cholmod_common cc;
    cholmod_l_start(&cc);
    cc.print = 0;
    for (int which = 0; which < 3; which++) {
        cholmod_sparse *a = by_triplets(d, which, &cc);
        const SuiteSparse_long *ap = a->p;
        size_t n = m->ndof, nnz = (size_t)ap[n];
        assert_int_equal(nnz, m->nnz);
        assert_memory_equal(a->p, m->p, (n + 1) * sizeof *m->p);
        assert_memory_equal(a->i, m->i, nnz * sizeof *m->i);
        const double *x = which == 0 ? m->mx : which == 1 ? m->gx : m->kx;
        assert_memory_equal(a->x, x, nnz * sizeof *x);   /* bit for bit, zeros' signs too */
        /* M and K are symmetric to the bit (eig_sym's M x reads rows as columns), G skew */
        for (size_t c = 0; c < n; c++)
            for (fe_idx q = m->p[c]; q < m->p[c + 1]; q++) {
                double t = x[fe_model_find(m, (size_t)m->i[q], c)];
                double u = x[fe_model_find(m, c, (size_t)m->i[q])];
                assert_true(which == 1 ? t == -u : t == u);
            }
        cholmod_l_free_sparse(&a, &cc);
    }
    cholmod_l_finish(&cc);
    fe_model_free(m);
}

static void test_same_as_triplets(void **state)
{
    (void)state;
    bath_fixture f;
    bath_fixture_init(&f, BATH_OUTBOARD);
    check_same(&f.d);
    rotor_desc *r = NULL;
    assert_int_equal(rotor_refine_create(&f.d, 7, &r), AMB_OK);
    check_same(r);
    rotor_refine_free(r);
    rotor_desc one = f.d;   /* one element, a disk on each end */
    one.nelem = 1;
    rotor_disk dk[2] = { f.d.disk[0], f.d.disk[0] };
    dk[1].node = 1;
    dk[0].node = 0;
    one.disk = dk;
    one.ndisk = 2;
    one.namb = 0;
    one.nsensor = 0;
    check_same(&one);
}

/* Every allocation of the assembly may fail: AMB_ENOMEM, nothing leaked (ASan). */
static void test_alloc_failures(void **state)
{
    (void)state;
    bath_fixture f;
    bath_fixture_init(&f, BATH_OUTBOARD);
    int ok = 0;
    for (long k = 0; k < 100 && !ok; k++) {
        fe_model *m = NULL;
        amb_alloc_fail_after(k);
        int rc = fe_model_create(&f.d, &m, NULL);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK)
            ok = 1;
        else
            assert_int_equal(rc, AMB_ENOMEM);
        fe_model_free(m);
    }
    assert_true(ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_as_triplets),
        cmocka_unit_test(test_alloc_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
