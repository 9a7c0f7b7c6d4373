/* test_unbalance_par.c - the exact sparse unbalance response with its speeds on worker
 * threads (ident/unbalance_par.c): the same to the bit for 1, 2, 3 and 8 workers, and
 * the same equations as dense LAPACK and as UMFPACK (one full factorisation per speed),
 * on the three sample rigs; allocation failures. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bath_fixture.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "rig.h"
#include "rotor_refine.h"
#include "unbalance_resp.h"

#include "test_sanitized.h"

#if AMB_TEST_SANITIZED
enum { NW = 100 };   /* 4 chunks: 10x slower under ASan + UBSan, the same checks */
#else
enum { NW = 250 };
#endif

static const char *path_in(const char *name)
{
    const char *dir = getenv("AMBKIT_SAMPLES");
    static char buf[1024];
    snprintf(buf, sizeof buf, "%s/%s", dir ? dir : "samples", name);
    return buf;
}

/* The response of plan options o at speeds om (NW) for unbalance u. */
static void response(const fe_model *m, const fe_damping *dm, int solver, int umf,
                     size_t nthread, const rotor_unbalance *u, size_t nu, const double *om,
                     double complex *X)
{
    unbalance_resp_opts o = { NULL, 0, solver, 0, (size_t)-1, umf, nthread };
    unbalance_resp *p = NULL;
    unbalance_resp_work *w = NULL;
    assert_int_equal(unbalance_resp_create(m, dm, &o, &p, NULL), AMB_OK);
    assert_int_equal(unbalance_resp_work_create(p, &w), AMB_OK);
    assert_int_equal(unbalance_resp_eval(p, w, NULL, u, nu, om, NW, X), AMB_OK);
    unbalance_resp_work_free(w);
    unbalance_resp_free(p);
}

/* Each sample rig (as shipped, 60-100 DOF: every flexural mode damped, as the dense
 * path does, costs a solve each on the sparse path) with unbalance on its
 * first and last disk, 250 speeds from 4 to 1000 rad/s through its critical speeds (100,
 * to 400 rad/s, under the sanitizers):
 * KLU on 2, 3 and 8 workers gives one worker's numbers to the bit (the chunks of 32
 * speeds do not depend on the workers) and agrees with dense LAPACK and with UMFPACK
 * within 1e-9 relative, the test of unbalance_resp.h's sparse path. */
static void test_samples(void **state)
{
    (void)state;
    static const char *names[3] = { "bath-rig.yaml", "heavy-rig.yaml", "overhung-rig.yaml" };
    double om[NW];
    for (int q = 0; q < NW; q++)
        om[q] = 4.0 * (q + 1);
    for (int s = 0; s < 3; s++) {
        rig *rg = NULL;
        amb_diag dg;
        assert_int_equal(rig_load(path_in(names[s]), &rg, &dg), AMB_OK);
        rotor_desc *d = NULL;
        assert_int_equal(rotor_refine_create(&rg->rotor, 1, &d), AMB_OK);
        fe_model *m = NULL;
        fe_damping *dm = NULL;
        assert_int_equal(fe_model_create(d, &m, NULL), AMB_OK);
        assert_int_equal(fe_damping_create(m, &d->damping, 0, &dm, NULL), AMB_OK);
        assert_true(d->ndisk >= 1 && d->nsensor >= 1);
        rotor_unbalance u[2] = { { d->disk[0].node, 7e-3, 0.035, 0.0 },
                                 { d->disk[d->ndisk - 1].node, 5e-3, 0.035, 2.0 } };
        size_t nr = 2 * d->nsensor, nx = NW * nr;
        double complex *X1 = malloc(nx * sizeof *X1), *Xt = malloc(nx * sizeof *Xt);
        double complex *Xd = malloc(nx * sizeof *Xd), *Xu = malloc(nx * sizeof *Xu);
        response(m, dm, 2, 0, 1, u, 2, om, X1);
        static const size_t nth[3] = { 2, 3, 8 };
        for (int t = 0; t < 3; t++) {
            response(m, dm, 2, 0, nth[t], u, 2, om, Xt);
            assert_memory_equal(X1, Xt, nx * sizeof *X1);
        }
        response(m, dm, 1, 0, 0, u, 2, om, Xd);
        response(m, dm, 2, 1, 0, u, 2, om, Xu);
        double big = 0, ed = 0, eu = 0;
        for (size_t q = 0; q < nx; q++)
            big = fmax(big, cabs(Xd[q]));
        for (size_t q = 0; q < nx; q++) {
            /* relative to the station's value, or to the largest where it is a node of
             * the response (1e-6 of it) */
            double ref = fmax(cabs(Xd[q]), 1e-6 * big);
            ed = fmax(ed, cabs(X1[q] - Xd[q]) / ref);
            eu = fmax(eu, cabs(X1[q] - Xu[q]) / ref);
        }
        print_message("%s, %zu DOF: KLU - dense %.1e, KLU - UMFPACK %.1e\n", names[s], m->ndof,
                      ed, eu);
        assert_true(ed <= 1e-9);
        assert_true(eu <= 1e-9);
        free(X1); free(Xt); free(Xd); free(Xu);
        fe_damping_free(dm);
        fe_model_free(m);
        rotor_refine_free(d);
        rig_free(rg);
    }
}

/* Every allocation failing in turn (the workers' works included) unwinds with
 * AMB_ENOMEM; the first success gives the numbers of an undisturbed run. */
static void test_fault_injection(void **state)
{
    (void)state;
    bath_fixture f;
    fe_model *m = NULL;
    fe_damping *dm = NULL;
    assert_int_equal(bath_fixture_model(&f, BATH_OUTBOARD, &m, &dm), AMB_OK);
    rotor_unbalance u = { 1, 7e-3, 0.035, 0.0 };
    enum { NF = 40 };   /* two chunks, two workers */
    double om[NW];
    for (int q = 0; q < NW; q++)
        om[q] = 4.0 * (q + 1);
    static double complex X0[4 * NW], X[4 * NF];
    response(m, dm, 2, 0, 1, &u, 1, om, X0);
    unbalance_resp_opts o = { NULL, 0, 2, 0, (size_t)-1, 0, 2 };
    int ok = 0;
    for (long k = 0; k < 1000 && !ok; k++) {
        unbalance_resp *p = NULL;
        unbalance_resp_work *w = NULL;
        amb_alloc_fail_after(k);
        int rc = unbalance_resp_create(m, dm, &o, &p, NULL);
        if (rc == AMB_OK)
            rc = unbalance_resp_work_create(p, &w);
        if (rc == AMB_OK)
            rc = unbalance_resp_eval(p, w, NULL, &u, 1, om, NF, X);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK) {
            ok = 1;
            assert_memory_equal(X, X0, sizeof X);
        } else {
            assert_int_equal(rc, AMB_ENOMEM);
        }
        unbalance_resp_work_free(w);
        unbalance_resp_free(p);
    }
    assert_true(ok);
    fe_damping_free(dm);
    fe_model_free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_samples),
        cmocka_unit_test(test_fault_injection),
    };
    model_test_blas_single();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
