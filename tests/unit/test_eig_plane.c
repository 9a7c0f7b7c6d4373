/* test_eig_plane.c - the one-plane eigen-solver (ident/eig_plane.c) on the three sample
 * rigs against LAPACK's dense dsygvd and the whole-model ARPACK + CHOLMOD path on the same
 * matrices, its eigenvectors' residuals and M-orthonormality, the fallback when the
 * planes are coupled or differ, and allocation failures. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bath_fixture.h"
#include "eig_plane.h"
#include "eig_sym.h"
#include "fe_assemble.h"
#include "rig.h"
#include "rotor_refine.h"

enum { NW = 24 };   /* the four rigid modes and ten flexural pairs */

static const char *path_in(const char *name)
{
    const char *dir = getenv("AMBKIT_SAMPLES");
    static char buf[1024];
    snprintf(buf, sizeof buf, "%s/%s", dir ? dir : "samples", name);
    return buf;
}

/* A sample rig refined k times and its model. */
static fe_model *sample_model(const char *name, size_t k, rig **rg, rotor_desc **d)
{
    amb_diag dg;
    int rc = rig_load(path_in(name), rg, &dg);
    if (rc != AMB_OK)
        print_error("%s:%ld:%ld: %s\n", dg.file, dg.line, dg.col, dg.what);
    assert_int_equal(rc, AMB_OK);
    assert_int_equal(rotor_refine_create(&(*rg)->rotor, k, d), AMB_OK);
    fe_model *m = NULL;
    assert_int_equal(fe_model_create(*d, &m, NULL), AMB_OK);
    return m;
}

static double rel(double a, double b)
{
    return fabs(a - b) / fabs(b);
}

/* y = |A| |x| for A = m's K or M values (the scale of A x's rounding). */
static void abs_mult(const fe_model *m, const double *ax, const double *x, double *y)
{
    memset(y, 0, m->ndof * sizeof *y);
    for (size_t c = 0; c < m->ndof; c++)
        for (fe_idx k = m->p[c]; k < m->p[c + 1]; k++)
            y[m->i[k]] += fabs(ax[k] * x[c]);
}

/* The eigenvectors' backward error |K x - lambda M x| / (|K||x| + |lambda||M||x|) and
 * |x^T M y - delta|: the flexural ones below 1e-9 (measured: 2e-11 on the thesis rig;
 * ARPACK's 1e-13 is a tolerance on the shift-inverted operator), all M-orthonormal within
 * 1e-9. */
static void check_vectors(const fe_model *m, const double *lam, const double *vec)
{
    size_t n = m->ndof;
    double *kx = malloc(n * sizeof *kx), *mx = malloc(n * sizeof *mx);
    double *ka = malloc(n * sizeof *ka), *ma = malloc(n * sizeof *ma);
    for (size_t a = 0; a < NW; a++) {
        const double *x = vec + a * n;
        fe_model_mult(m, 'K', x, kx);
        fe_model_mult(m, 'M', x, mx);
        abs_mult(m, m->kx, x, ka);
        abs_mult(m, m->mx, x, ma);
        double r = 0, s = 0;
        for (size_t q = 0; q < n; q++) {
            r += pow(kx[q] - lam[a] * mx[q], 2);
            s += pow(ka[q] + fabs(lam[a]) * ma[q], 2);
        }
        if (a >= 4)   /* the rigid modes' lambda ~ 0 is rounding of the shifted problem */
            assert_true(sqrt(r) <= 1e-9 * sqrt(s));
        for (size_t b = 0; b < NW; b++) {
            double g = 0;
            for (size_t q = 0; q < n; q++)
                g += vec[b * n + q] * mx[q];
            assert_true(fabs(g - (a == b)) <= 1e-9);
        }
    }
    free(kx);
    free(mx);
    free(ka);
    free(ma);
}

/* Each sample rig refined to about 200 and 2000 DOF: the one-plane path is taken, its
 * eigenvalues are, at 200 DOF, LAPACK's dense ones within 1e-9 relative (measured: 4e-10
 * at most) and the whole-model ARPACK + CHOLMOD path's within 5e-9: that path is itself
 * 2.3e-9 from dense on the thesis rig at 228 DOF (Lanczos on the double eigenvalues of
 * the two planes; one plane has only simple ones), 8e-10 at most at 2000 DOF; every
 * eigenvalue
 * comes twice, the vectors are eigenvectors and M-orthonormal. */
static void test_samples(void **state)
{
    (void)state;
    static const char *names[3] = { "bath-rig.yaml", "heavy-rig.yaml", "overhung-rig.yaml" };
    for (int s = 0; s < 6; s++) {
        rig *rg = NULL;
        rotor_desc *d = NULL;
        fe_model *m = sample_model(names[s / 2], 1, &rg, &d);
        size_t k = (s % 2 ? 2000 : 200) / m->ndof + 1;
        fe_model_free(m);
        rotor_refine_free(d);
        rig_free(rg);
        m = sample_model(names[s / 2], k, &rg, &d);
        size_t n = m->ndof;
        double *ld = NULL, ls[NW], lp[NW];
        double *vec = malloc(n * NW * sizeof *vec);
        if (s % 2 == 0) {
            double *K = malloc(n * n * sizeof *K), *M = malloc(n * n * sizeof *M);
            ld = malloc(n * sizeof *ld);
            fe_model_dense(m, 'K', K);
            fe_model_dense(m, 'M', M);
            assert_int_equal(eig_sym_dense(n, K, M, n, ld, NULL), AMB_OK);
            free(K);
            free(M);
        }
        assert_int_equal(eig_sym_sparse(n, m->p, m->i, m->kx, m->mx, -1.0, NW, ls, NULL, NULL,
                                        NULL), AMB_OK);
        int plane = 0;
        assert_int_equal(eig_plane_solve(m, m->kx, -1.0, NW, lp, vec, &plane), AMB_OK);
        assert_int_equal(plane, 1);
        for (int q = 4; q < NW; q++) {
            assert_true(!ld || rel(lp[q], ld[q]) <= 1e-9);
            assert_true(rel(lp[q], ls[q]) <= 5e-9);
        }
        for (int q = 0; q < NW; q += 2)
            assert_true(lp[q] == lp[q + 1]);
        check_vectors(m, lp, vec);
        free(ld);
        free(vec);
        fe_model_free(m);
        rotor_refine_free(d);
        rig_free(rg);
    }
}

/* The thesis rig refined 12 times (168 elements, 676 DOF) and its model. */
static fe_model *bath_model(rotor_desc **d)
{
    bath_fixture f;
    bath_fixture_init(&f, BATH_OUTBOARD);
    assert_int_equal(rotor_refine_create(&f.d, 12, d), AMB_OK);
    fe_model *m = NULL;
    assert_int_equal(fe_model_create(*d, &m, NULL), AMB_OK);
    return m;
}

/* Coupled planes (a spring between x and y at one node) or unequal ones (a spring on x
 * only): the check refuses the one-plane path and the whole model is solved, the same
 * eigenvalues as eig_sym_sparse gives for those matrices. */
static void test_fallback(void **state)
{
    (void)state;
    rotor_desc *d = NULL;
    fe_model *m = bath_model(&d);
    double *kx = malloc(m->nnz * sizeof *kx);
    assert_true(eig_plane_applies(m, m->kx));
    for (int c = 0; c < 2; c++) {
        memcpy(kx, m->kx, m->nnz * sizeof *kx);
        size_t q = 4 * 40;   /* x of node 41 */
        if (c == 0) {
            kx[fe_model_find(m, q, q + 1)] += 1e5;   /* x-y coupling, symmetric */
            kx[fe_model_find(m, q + 1, q)] += 1e5;
            kx[fe_model_find(m, q, q)] += 2e5;
            kx[fe_model_find(m, q + 1, q + 1)] += 2e5;
        } else {
            kx[fe_model_find(m, q, q)] += 1e6;      /* x only */
        }
        assert_false(eig_plane_applies(m, kx));
        double lp[NW], ls[NW];
        int plane = 1;
        assert_int_equal(eig_plane_solve(m, kx, -1.0, NW, lp, NULL, &plane), AMB_OK);
        assert_int_equal(plane, 0);
        assert_int_equal(eig_sym_sparse(m->ndof, m->p, m->i, kx, m->mx, -1.0, NW, ls, NULL,
                                        NULL, NULL), AMB_OK);
        for (int k = 0; k < NW; k++)
            assert_true(lp[k] == ls[k]);
    }
    /* an isotropic spring on both axes keeps the planes equal */
    memcpy(kx, m->kx, m->nnz * sizeof *kx);
    kx[fe_model_find(m, 40, 40)] += 1e6;
    kx[fe_model_find(m, 41, 41)] += 1e6;
    assert_true(eig_plane_applies(m, kx));
    free(kx);
    fe_model_free(m);
    rotor_refine_free(d);
}

/* An odd count: the last pair's y-z member is left out; vectors of the plane pairs sit in
 * their planes (x-z: x and phi_y only). */
static void test_odd_count(void **state)
{
    (void)state;
    rotor_desc *d = NULL;
    fe_model *m = bath_model(&d);
    size_t n = m->ndof;
    double lam[7], *vec = malloc(n * 7 * sizeof *vec), l8[8];
    assert_int_equal(eig_plane_solve(m, m->kx, -1.0, 7, lam, vec, NULL), AMB_OK);
    assert_int_equal(eig_plane_solve(m, m->kx, -1.0, 8, l8, NULL, NULL), AMB_OK);
    for (int k = 0; k < 7; k++)
        assert_true(lam[k] == l8[k]);
    for (int k = 0; k < 7; k++)
        for (size_t q = 0; q < n; q++) {
            int xz = q % 4 == 0 || q % 4 == 3;
            if (xz != (k % 2 == 0))
                assert_true(vec[k * n + q] == 0.0);
        }
    free(vec);
    fe_model_free(m);
    rotor_refine_free(d);
}

/* Every allocation failing in turn unwinds with AMB_ENOMEM (ASan checks for leaks). */
static void test_fault_injection(void **state)
{
    (void)state;
    rotor_desc *d = NULL;
    fe_model *m = bath_model(&d);
    size_t n = m->ndof;
    double lam[NW], *vec = malloc(n * NW * sizeof *vec);
    int ok = 0;
    for (long k = 0; k < 100 && !ok; k++) {
        amb_alloc_fail_after(k);
        int plane = 0;
        int rc = eig_plane_solve(m, m->kx, -1.0, NW, lam, vec, &plane);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK)
            ok = plane;
        else
            assert_int_equal(rc, AMB_ENOMEM);
    }
    assert_true(ok);
    free(vec);
    fe_model_free(m);
    rotor_refine_free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_samples),
        cmocka_unit_test(test_fallback),
        cmocka_unit_test(test_odd_count),
        cmocka_unit_test(test_fault_injection),
    };
    model_test_blas_single();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
