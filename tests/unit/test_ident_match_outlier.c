/* test_ident_match_outlier.c - Method 1's contradicted peak (ident_match_outlier.c): the
 * case measured on the heavy rotor (kp 11200 A/m, step key, 2 um noise: the s component
 * at station A has a second maximum 10 rad/s above the resonance, which pulled the run's
 * ke_s 12 % up), made here as the solve leaves it, and the cases that must be left alone.
 * Every expected number is computed from the rule ke_q = ke (nc/model)^2, median, 6 s_q
 * and 3 % of ke, in the comments. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "ident_match_ctx.h"

static ident_peak pk(size_t run, int axis, double nc, double u, double model)
{
    ident_peak p;
    memset(&p, 0, sizeof p);
    p.run = run;
    p.axis = axis;
    p.nc = nc;
    p.u = u;
    p.model = model;
    p.used = 1;
    return p;
}

static void test_heavy_false_peak(void **state)
{
    (void)state;
    /* the run's solution as the compromise left it: ke_s 1.118 MN/m, the model's s mode
     * at 94.6 rad/s; measured s peaks 89.16 (A), 99.35 (A, false), 89.44 (B); r peaks */
    ident_peak p[5] = { pk(0, 0, 86.13, 0.066, 86.10), pk(0, 1, 89.16, 0.045, 94.6),
                        pk(0, 1, 99.35, 0.051, 94.6), pk(0, 0, 86.12, 0.100, 86.15),
                        pk(0, 1, 89.44, 0.091, 94.7) };
    ident_match_result res;
    memset(&res, 0, sizeof res);
    res.peak = p;
    res.npeak = 5;
    const double ke[2] = { 845764, 1118342 };
    /* s: ke_q = 0.993, 1.233, 0.998 MN/m: median 0.998; the false one is 0.235 MN/m
     * (21 % of ke) off, the others 0.5 % (inside 3 %) */
    assert_int_equal(ident_match_outliers(&res, 0, ke), 1);
    assert_true(p[2].flags & IDENT_PEAK_OUTLIER);
    assert_false(p[2].used);
    for (int q = 0; q < 5; q++)
        if (q != 2)
            assert_true(p[q].used && !(p[q].flags & IDENT_PEAK_OUTLIER));
    /* another run's peaks are not looked at */
    assert_int_equal(ident_match_outliers(&res, 1, ke), 0);
}

static void test_left_alone(void **state)
{
    (void)state;
    ident_match_result res;
    memset(&res, 0, sizeof res);
    const double ke[2] = { 1e6, 1e6 };
    /* two peaks on an axis that disagree: which one is wrong cannot be told */
    ident_peak two[2] = { pk(0, 0, 90, 0.05, 95), pk(0, 0, 100, 0.05, 95) };
    res.peak = two;
    res.npeak = 2;
    assert_int_equal(ident_match_outliers(&res, 0, ke), 0);
    /* three that agree within 2.5 % of ke (peak speeds 1.2 % apart) with a large u:
     * below both 6 s_q (s_q = 2 ke_q u / nc = 0.045 ke) and 3 % of ke */
    ident_peak three[3] = { pk(0, 1, 100, 2.2, 100), pk(0, 1, 101.2, 2.2, 100),
                            pk(0, 1, 98.8, 2.2, 100) };
    res.peak = three;
    res.npeak = 3;
    assert_int_equal(ident_match_outliers(&res, 0, ke), 0);
    /* the same 1.2 % with a small u: 2.4 % of ke off the median, still inside 3 % */
    for (int q = 0; q < 3; q++)
        three[q].u = 0.01;
    assert_int_equal(ident_match_outliers(&res, 0, ke), 0);
    /* 2 % apart (ke_q 4 % off) with a small u: outside both, marked */
    three[1].nc = 102;
    assert_int_equal(ident_match_outliers(&res, 0, ke), 1);
    assert_true(three[1].flags & IDENT_PEAK_OUTLIER);
    /* a peak already out of use, or without a model peak, does not count */
    ident_peak nm[3] = { pk(0, 0, 90, 0.05, 90), pk(0, 0, 90.1, 0.05, NAN),
                         pk(0, 0, 120, 0.05, 90) };
    nm[1].used = 1;
    res.peak = nm;
    assert_int_equal(ident_match_outliers(&res, 0, ke), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heavy_false_peak),
        cmocka_unit_test(test_left_alone),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
