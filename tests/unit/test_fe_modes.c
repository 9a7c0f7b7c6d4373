/* test_fe_modes.c - free-free modes of the thesis rig (Table 2.1), the symmetric dense
 * and sparse paths, gyroscopic whirl of a rigid rotor, modal reduction, fault injection. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include "amb_base.h"
#include "bath_fixture.h"
#include "eig_sym.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "fe_modes.h"
#include "rotor_refine.h"

/* Frequency of mode number g (the first member of its group), rad/s. */
static double group_freq(const fe_modes *r, int g)
{
    for (size_t k = 0; k < r->nmode; k++)
        if (r->mode[k].group == g)
            return r->mode[k].wd;
    return -1.0;
}

/* Thesis Table 2.1: free-free modes 3-5 at 830, 2270, 4210 rad/s; bath-rig.md expects a
 * correct Timoshenko model within about 2 %, the test allows 2.5 %.  Modes 6-7 (table
 * 7970, 9730) come out several percent higher, as bath-rig.md explains (the thesis's
 * stiffness leaves out shear energy and its attachments have Id = Ip): the test pins
 * them 5-12 % above the table so a change of the element shows. */
static void test_table_2_1(void **state)
{
    (void)state;
    bath_fixture f;
    bath_fixture_init(&f, BATH_OUTBOARD);
    fe_model *m = NULL;
    assert_int_equal(fe_model_create(&f.d, &m, NULL), AMB_OK);
    fe_modes_opts o = { 0 };
    o.kind = CLOSED_LOOP_FREE;
    o.count = 7;
    o.shapes = 1;
    fe_modes *r = NULL;
    assert_int_equal(fe_modes_compute(m, NULL, &o, &r, NULL), AMB_OK);
    assert_int_equal(r->nmode, 14);            /* 7 mode numbers, each in both planes */
    assert_float_equal(group_freq(r, 1), 0.0, 0.0);
    assert_float_equal(group_freq(r, 2), 0.0, 0.0);
    static const double table[5] = { 830, 2270, 4210, 7970, 9730 };
    for (int g = 3; g <= 5; g++)
        assert_float_equal(group_freq(r, g), table[g - 3], 0.025 * table[g - 3]);
    for (int g = 6; g <= 7; g++) {
        double w = group_freq(r, g);
        assert_true(w > 1.05 * table[g - 3] && w < 1.12 * table[g - 3]);
    }
    printf("# free-free modes 3-7: %.1f %.1f %.1f %.1f %.1f rad/s\n", group_freq(r, 3),
           group_freq(r, 4), group_freq(r, 5), group_freq(r, 6), group_freq(r, 7));
    /* the rotor mass: 10.1 kg (bath-rig.md) */
    assert_float_equal(rotor_desc_mass(&f.d), 10.1, 0.05);
    fe_modes_free(r);
    fe_model_free(m);
}

/* ARPACK + CHOLMOD against LAPACK on the same matrices: relative 1e-9. */
static void test_sparse_matches_dense(void **state)
{
    (void)state;
    bath_fixture f;
    bath_fixture_init(&f, BATH_OUTBOARD);
    rotor_desc *d = NULL;
    assert_int_equal(rotor_refine_create(&f.d, 3, &d), AMB_OK);
    fe_model *m = NULL;
    assert_int_equal(fe_model_create(d, &m, NULL), AMB_OK);
    size_t n = m->ndof;
    double *K = malloc(n * n * sizeof *K), *M = malloc(n * n * sizeof *M);
    double *ld = malloc(n * sizeof *ld), ls[24];
    fe_model_dense(m, 'K', K);
    fe_model_dense(m, 'M', M);
    assert_int_equal(eig_sym_dense(n, K, M, n, ld, NULL), AMB_OK);
    int it = 0, nop = 0;
    assert_int_equal(eig_sym_sparse(n, m->p, m->i, m->kx, m->mx, -1.0, 24, ls, NULL, &it, &nop),
                     AMB_OK);
    for (int k = 4; k < 24; k++)
        assert_float_equal(ls[k], ld[k], 1e-9 * ld[k]);
    assert_true(nop > 0);
    free(K); free(M); free(ld);
    fe_model_free(m);
    rotor_refine_free(d);
}

/* A rigid body on springs: a heavy disk at the middle of a short, very stiff and
 * nearly massless shaft, springs k at both ends (z = -/+ a).  Translation: w^2 = 2k/m;
 * tilt with gyroscopic coupling: Id w^2 -+ Ip Omega w - 2 k a^2 = 0, the forward (+)
 * root rising with speed and whirling forward (+1), the backward one falling (-1). */
static void test_gyroscopic_rigid(void **state)
{
    (void)state;
    rotor_element el[2];
    for (int e = 0; e < 2; e++)
        el[e] = (rotor_element){ 0.05, 0.08, 0, 200e9, 200e9 / 2.6, 1e-3, 0 };
    rotor_disk dk = { "disk", 1, 5.0, 0.02, 0.03 };
    rotor_amb amb[2];
    memset(amb, 0, sizeof amb);
    amb[0].node = amb[0].sensor_node = 0;
    amb[1].node = amb[1].sensor_node = 2;
    amb[0].axis_angle = amb[1].axis_angle = M_PI / 4;
    rotor_desc d = { 2, el, 1, &dk, 2, amb, 0, NULL, { 0, 0, 0 } };
    fe_model *m = NULL;
    assert_int_equal(fe_model_create(&d, &m, NULL), AMB_OK);
    double k = 1e5, a = 0.05, Omega = 400;
    fe_modes_opts o = { 0 };
    o.kind = CLOSED_LOOP_STIFFNESS;
    o.stiffness = k;
    o.speed = Omega;
    o.count = 3;
    o.shapes = 1;
    fe_modes *r = NULL;
    assert_int_equal(fe_modes_compute(m, NULL, &o, &r, NULL), AMB_OK);
    double wt = sqrt(2 * k / 5.0), kt = 2 * k * a * a, Id = 0.02, Ip = 0.03;
    double disc = sqrt(Ip * Ip * Omega * Omega + 4 * Id * kt);
    double wf = (Ip * Omega + disc) / (2 * Id), wb = (-Ip * Omega + disc) / (2 * Id);
    int seen_f = 0, seen_b = 0, seen_t = 0;
    for (size_t i = 0; i < r->nmode; i++) {
        const fe_mode *md = &r->mode[i];
        if (fabs(md->wd - wf) < 1e-4 * wf) {
            assert_true(md->whirl > 0.99);
            seen_f++;
        } else if (fabs(md->wd - wb) < 1e-4 * wb) {
            assert_true(md->whirl < -0.99);
            seen_b++;
        } else if (fabs(md->wd - wt) < 1e-4 * wt) {
            seen_t++;
        }
    }
    assert_int_equal(seen_f, 1);
    assert_int_equal(seen_b, 1);
    assert_int_equal(seen_t, 2);
    fe_modes_free(r);
    fe_model_free(m);
}

/* The closed loop on a modal reduction (40 of 60 coordinates) gives the first five
 * modes of the full model within 0.2 % in frequency and 2 % in real part: modes above
 * 4e4 rad/s hardly load the bearings below 5e3 rad/s. */
static void test_reduction(void **state)
{
    (void)state;
    bath_fixture f;
    fe_model *m = NULL;
    fe_damping *dm = NULL;
    assert_int_equal(bath_fixture_model(&f, BATH_OUTBOARD, &m, &dm), AMB_OK);
    fe_modes_opts o = { 0 };
    o.kind = CLOSED_LOOP_CONTROLLER;
    o.count = 5;
    fe_modes *full = NULL, *red = NULL;
    assert_int_equal(fe_modes_compute(m, dm, &o, &full, NULL), AMB_OK);
    o.nreduce = 40;
    assert_int_equal(fe_modes_compute(m, dm, &o, &red, NULL), AMB_OK);
    for (int g = 1; g <= 5; g++) {
        const fe_mode *a = NULL, *b = NULL;
        for (size_t k = 0; k < full->nmode; k++)
            if (full->mode[k].group == g && !a)
                a = &full->mode[k];
        for (size_t k = 0; k < red->nmode; k++)
            if (red->mode[k].group == g && !b)
                b = &red->mode[k];
        assert_non_null(a);
        assert_non_null(b);
        assert_float_equal(b->wd, a->wd, 2e-3 * a->wd);
        assert_float_equal(creal(b->lambda), creal(a->lambda), 0.02 * fabs(creal(a->lambda)));
    }
    fe_modes_free(full);
    fe_modes_free(red);
    fe_damping_free(dm);
    fe_model_free(m);
}

/* Every allocation failing in turn unwinds cleanly (ASan checks for leaks). */
static void test_fault_injection(void **state)
{
    (void)state;
    bath_fixture f;
    bath_fixture_init(&f, BATH_OUTBOARD);
    fe_modes_opts o = { 0 };
    o.kind = CLOSED_LOOP_CONTROLLER;
    o.count = 3;
    o.shapes = 1;
    int ok = 0;
    for (long k = 0; k < 400 && !ok; k++) {
        fe_model *m = NULL;
        fe_damping *dm = NULL;
        fe_modes *r = NULL;
        amb_alloc_fail_after(k);
        int rc = fe_model_create(&f.d, &m, NULL);
        if (rc == AMB_OK)
            rc = fe_damping_create(m, &f.d.damping, 0, &dm, NULL);
        if (rc == AMB_OK)
            rc = fe_modes_compute(m, dm, &o, &r, NULL);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK)
            ok = 1;
        else
            assert_int_equal(rc, AMB_ENOMEM);
        fe_modes_free(r);
        fe_damping_free(dm);
        fe_model_free(m);
    }
    assert_true(ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table_2_1),
        cmocka_unit_test(test_sparse_matches_dense),
        cmocka_unit_test(test_gyroscopic_rigid),
        cmocka_unit_test(test_reduction),
        cmocka_unit_test(test_fault_injection),
    };
    model_test_blas_single();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
