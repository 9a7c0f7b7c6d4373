/* test_ident_match_par.c - Method 1 with its runs on 1, 2 and 3 worker threads gives the
 * same result to the bit (ident_match_par.h), and every allocation failure with two
 * workers unwinds (fault injection; the sanitizer build proves nothing leaks). The data:
 * three noisy run-ups made by the identification's own model (ident_modelrun.h), not
 * the time simulator, because the test is about the threads, not the method. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdlib.h>
#include <string.h>

#include "ident_match.h"
#include "ident_modelrun.h"
#include "test_sanitized.h"

enum { NRUN = 3, NV = 600 };
#define KI modelrun_ki
typedef modelrun data;

/* three run-ups, 600 vector sets each, 0.05 um noise per component */
static void make(data *d)
{
    modelrun_make(d, NRUN, NV, 5e-8, 17);
}

static void same(const ident_match_result *a, const ident_match_result *b)
{
    assert_memory_equal(a->ki, b->ki, sizeof a->ki);
    assert_memory_equal(a->ks, b->ks, sizeof a->ks);
    assert_int_equal(a->npeak, b->npeak);
    assert_int_equal(a->outer, b->outer);
    assert_int_equal(a->nfev, b->nfev);
    for (size_t q = 0; q < a->npeak; q++) {
        assert_memory_equal(&a->peak[q].model, &b->peak[q].model, sizeof a->peak[q].model);
        assert_int_equal(a->peak[q].used, b->peak[q].used);
    }
    for (size_t j = 0; j < a->nrun; j++) {
        assert_memory_equal(a->run[j].ke, b->run[j].ke, sizeof a->run[j].ke);
        assert_memory_equal(a->run[j].ke_sd, b->run[j].ke_sd, sizeof a->run[j].ke_sd);
    }
    assert_memory_equal(a->unb, b->unb, a->nrun * a->nplane * sizeof *a->unb);
    for (int x = 0; x < 2; x++) {
        assert_memory_equal(&a->fit[x].ki, &b->fit[x].ki, sizeof a->fit[x].ki);
        assert_memory_equal(&a->fit[x].se_ki, &b->fit[x].se_ki, sizeof a->fit[x].se_ki);
    }
}

static void test_threads_same(void **state)
{
    (void)state;
    data *d = malloc(sizeof *d);
    make(d);
    ident_match_params p;
    memset(&p, 0, sizeof p);
    ident_match_result r1, r2, r3;
    amb_diag dg;
    p.threads = 1;
    int rc1 = ident_match_solve(&p, &d->pb, d->r, &r1, &dg);
    assert_true(rc1 >= 0);
    assert_true(fabs(r1.ki[0] / KI[0] - 1) < 0.02);   /* it did identify */
    p.threads = 2;
    assert_int_equal(ident_match_solve(&p, &d->pb, d->r, &r2, &dg), rc1);
    same(&r1, &r2);
    p.threads = 3;
    assert_int_equal(ident_match_solve(&p, &d->pb, d->r, &r3, &dg), rc1);
    same(&r1, &r3);
    ident_match_result_release(&r1);
    ident_match_result_release(&r2);
    ident_match_result_release(&r3);
    ident_resp_free(d->r);
    free(d);
}

/* Two workers, allocation failures at 6 points (3 under the sanitizers) spread over the solve (test_ident_fit.c
 * fails every allocation in turn with the default workers): AMB_ENOMEM and nothing left
 * over (the sanitizer build), or success. */
static void test_threads_alloc_failures(void **state)
{
    (void)state;
    data *d = malloc(sizeof *d);
    make(d);
    ident_match_params p;
    memset(&p, 0, sizeof p);
    p.threads = 2;
    ident_match_result r;
    amb_diag dg;
    amb_alloc_fail_after(-1);
    assert_true(ident_match_solve(&p, &d->pb, d->r, &r, &dg) >= 0);
    ident_match_result_release(&r);
#if AMB_TEST_SANITIZED
    const long npoint = 3;
#else
    const long npoint = 6;
#endif
    long total = amb_alloc_fail_after(-1), step = total / npoint + 1;
    for (long k = 0; k < total; k += step) {
        amb_alloc_fail_after(k);
        int rc = ident_match_solve(&p, &d->pb, d->r, &r, &dg);
        amb_alloc_fail_after(-1);
        assert_true(rc == AMB_ENOMEM || rc >= 0);
        if (rc >= 0)
            ident_match_result_release(&r);
    }
    ident_resp_free(d->r);
    free(d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_threads_same),
        cmocka_unit_test(test_threads_alloc_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
