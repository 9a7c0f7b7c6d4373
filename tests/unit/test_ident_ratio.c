/* test_ident_ratio.c - with the smoothed key angle, the whole-response model explains
 * step-key run-ups to the noise: the residual of Method 2 at most 1.1 times the
 * model-free noise estimate (issue 11), on two replicas of the coverage set
 * (ident_coverage_set.h). With the ideal key the ratio is 1.00-1.02 on the same set
 * (measured), so what this checks is the angle the signal chain takes from a step key. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "ident_fit.h"
#include "ident_coverage_set.h"

static void test_ratio(void **state)
{
    (void)state;
    for (int k = 0; k < 2; k++) {
        simset set = replica(k);
        simdata sd;
        ident_resp *r = NULL;
        problem(&set, &sd, &r);
        ident_fit_result fr;
        assert_true(ident_fit_solve(NULL, &sd.pb, r, &fr) >= 0);
        print_message("replica %d: residual %.4g m, noise %.4g m, ratio %.3f\n", k, fr.sigma,
                      fr.noise, fr.sigma / fr.noise);
        assert_true(fr.sigma <= 1.1 * fr.noise);
        ident_fit_result_release(&fr);
        ident_resp_free(r);
        simdata_release(&sd);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_ratio) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
