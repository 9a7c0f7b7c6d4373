/* test_ident_fit.c - Method 2 (ident_fit.h) and Method 1 (ident_match.h) on run-ups made
 * by the identification's own model (ident_resp.h, which test_ident_resp.c checks against
 * the exact FE response): noise-free data must come back exactly; the fit's errors must
 * follow the noise; every allocation failure must unwind (fault injection, ASan). The
 * acceptance on the project's time simulator is test_ident_sets.c. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "ident_fit.h"
#include "ident_match.h"
#include "ident_modelrun.h"

#define KI modelrun_ki
#define KS modelrun_ks
typedef modelrun data;

/* nrun run-ups 250 -> 650 rad/s at 40 rad/s^2, n vectors each, from the model itself */
static void make(data *d, size_t nrun, size_t n, double noise, uint64_t seed)
{
    modelrun_make(d, nrun, n, noise, seed);
}

static void test_fit_exact(void **state)
{
    (void)state;
    data *d = malloc(sizeof *d);
    make(d, 3, 800, 0, 1);
    ident_fit_result res;
    assert_int_equal(ident_fit_solve(NULL, &d->pb, d->r, &res), AMB_OK);
    for (int a = 0; a < 2; a++) {
        assert_true(fabs(res.ki[a] / KI[a] - 1) < 1e-7);   /* the model made the data */
        assert_true(fabs(res.ks[a] / KS[a] - 1) < 1e-6);
    }
    assert_true(cabs(res.unb[0] - 1.0e-5) < 1e-6 * 1e-5);
    assert_true(res.iter < 20 && res.stop != IDENT_FIT_MAXITER);
    ident_fit_result_release(&res);
    ident_resp_free(d->r);
    free(d);
}

/* With white noise of known sigma the residual estimates sigma, the noise estimate from
 * second differences agrees (the model's change over one step is 1e-4 of the noise),
 * and the errors of ki, ks stay within 4 standard errors. */
static void test_fit_noise(void **state)
{
    (void)state;
    data *d = malloc(sizeof *d);
    const double sig = 5e-8;
    make(d, 3, 800, sig, 99);
    ident_fit_result res;
    assert_int_equal(ident_fit_solve(NULL, &d->pb, d->r, &res), AMB_OK);
    assert_true(fabs(res.sigma / sig - 1) < 0.03);   /* 19k residuals: 0.5% sampling sd */
    assert_true(fabs(res.noise / sig - 1) < 0.05);
    for (int a = 0; a < 2; a++) {
        assert_true(fabs(res.ki[a] - KI[a]) < 4 * res.se_ki[a]);
        assert_true(fabs(res.ks[a] - KS[a]) < 4 * res.se_ks[a]);
    }
    ident_fit_result_release(&res);
    ident_resp_free(d->r);
    free(d);
}

static void test_match_exact(void **state)
{
    (void)state;
    data *d = malloc(sizeof *d);
    make(d, 3, 800, 0, 1);
    ident_match_result res;
    amb_diag dg;
    assert_int_equal(ident_match_solve(NULL, &d->pb, d->r, &res, &dg), AMB_OK);
    for (int a = 0; a < 2; a++) {
        /* the peak finder's discrete points leave ~1e-4 of ke (the model peak is found
         * on 3x denser points than the measured one) */
        assert_true(fabs(res.ki[a] / KI[a] - 1) < 2e-3);
        assert_true(fabs(res.ks[a] / KS[a] - 1) < 2e-2);
    }
    ident_match_result_release(&res);
    ident_resp_free(d->r);
    free(d);
}

/* every allocation failure unwinds: k = 0, 1, ... until the call succeeds */
static void test_faults(void **state)
{
    (void)state;
    data *d = malloc(sizeof *d);
    make(d, 2, 300, 1e-8, 5);
    int rc = AMB_ENOMEM;
    long k;
    for (k = 0; rc == AMB_ENOMEM && k < 100000; k++) {
        ident_fit_result res;
        amb_alloc_fail_after(k);
        rc = ident_fit_solve(NULL, &d->pb, d->r, &res);
        amb_alloc_fail_after(-1);
        if (rc >= 0)
            ident_fit_result_release(&res);
    }
    assert_true(rc >= 0);
    print_message("ident_fit_solve: %ld allocation failures unwound\n", k - 1);
    /* Method 1 makes ~2300 allocations (the peak finder's, per model evaluation, the
     * same few sites over and over): every one of the first 60, then every 271st */
    rc = AMB_ENOMEM;
    long tried = 0;
    for (k = 0; rc == AMB_ENOMEM && k < 100000; k += k < 60 ? 1 : 271) {
        ident_match_result res;
        amb_diag dg;
        amb_alloc_fail_after(k);
        rc = ident_match_solve(NULL, &d->pb, d->r, &res, &dg);
        amb_alloc_fail_after(-1);
        tried++;
        if (rc >= 0)
            ident_match_result_release(&res);
    }
    assert_true(rc >= 0);
    print_message("ident_match_solve: %ld allocation failures unwound (of about %ld)\n",
                  tried - 1, k);
    rc = AMB_ENOMEM;
    for (k = 0; rc == AMB_ENOMEM && k < 100000; k++) {
        ident_resp *r = NULL;
        ident_resp_params p = { .wlo = 200, .whi = 300 };
        amb_alloc_fail_after(k);
        rc = ident_resp_create(&d->f.d, &p, modelrun_st, 2, modelrun_pl, 3, &r, NULL);
        amb_alloc_fail_after(-1);
        ident_resp_free(r);
    }
    assert_int_equal(rc, AMB_OK);
    ident_resp_free(d->r);
    free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fit_exact),
        cmocka_unit_test(test_fit_noise),
        cmocka_unit_test(test_match_exact),
        cmocka_unit_test(test_faults),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
