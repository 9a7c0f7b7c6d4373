/* test_ident_match_ringing.c - Method 1's ringing peak (ident_match_ringing.c): the case
 * measured on the heavy rotor (run-up 40-140 rad/s in 30 s, kp_r 14813, kp_s 14435 A/m,
 * step key, 2 um noise, as tests/cli/identify_suggest.sh makes it: the s component at
 * both stations has a second maximum 4.5 rad/s above the resonance with an apparent AF
 * of 81 and 94, which stopped the run's solve at chi2 2514), and the cases that must be
 * left alone. The peaks' numbers are those ambkit identify printed for that run; the
 * expected marks follow from the rule (weaker, later, within 3 of the stronger peak's
 * half-power widths, AF above twice its AF), worked out in the comments. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "ident_match_ctx.h"

/* a measured peak of a 40-140 rad/s run-up in 30 s (time from the speed); half-power
 * points symmetric about Nc from its AF, or NaN (hp = 0) */
static ident_peak pk(size_t station, int axis, double speed, double amp_um, double af,
                     int hp)
{
    ident_peak p;
    memset(&p, 0, sizeof p);
    p.station = station;
    p.axis = axis;
    p.m.speed = speed;
    p.m.t = (speed - 40) * 30 / 100;
    p.m.dir = 1;
    p.m.amp = amp_um * 1e-6;
    p.m.af = af;
    p.m.n1 = hp ? speed - 0.5 * speed / af : NAN;
    p.m.n2 = hp ? speed + 0.5 * speed / af : NAN;
    p.nc = speed;
    p.used = 1;
    return p;
}

static void test_heavy_ringing(void **state)
{
    (void)state;
    /* A r, A s, A s (ringing), B r, B s, B s (ringing). A s: width 94.24/24.05 = 3.92
     * rad/s, the second maximum 4.50 rad/s (1.15 widths) on, AF 81.4 = 3.4 x 24.05;
     * B s: width 4.15, 4.53 rad/s (1.09 widths) on, AF 94.0 = 4.1 x 22.8. The r peaks
     * come before the s ones, stronger than the ringing and within 3 of their widths:
     * another axis, not looked at. */
    ident_peak p[6] = { pk(0, 0, 92.29, 22.188, 20.88, 1), pk(0, 1, 94.24, 25.471, 24.05, 1),
                        pk(0, 1, 98.74, 10.268, 81.38, 1), pk(1, 0, 92.49, 19.111, 19.82, 1),
                        pk(1, 1, 94.66, 23.583, 22.80, 0), pk(1, 1, 99.19, 8.658, 93.97, 1) };
    ident_match_result res;
    memset(&res, 0, sizeof res);
    res.peak = p;
    res.npeak = 6;
    assert_int_equal(ident_match_ringing(&res, 0), 2);
    for (int q = 0; q < 6; q++)
        assert_int_equal(!!(p[q].flags & IDENT_PEAK_RINGING), q == 2 || q == 5);
    /* only from `first` on (the peaks of the run just measured) */
    for (int q = 0; q < 6; q++)
        p[q].flags = 0;
    assert_int_equal(ident_match_ringing(&res, 3), 1);
    assert_true(p[5].flags & IDENT_PEAK_RINGING);
    assert_false(p[2].flags & IDENT_PEAK_RINGING);
}

/* how many of the pair (stronger peak a first) ident_match_ringing marks */
static int marks(ident_peak a, ident_peak b)
{
    ident_peak p[2] = { a, b };
    ident_match_result res;
    memset(&res, 0, sizeof res);
    res.peak = p;
    res.npeak = 2;
    return ident_match_ringing(&res, 0);
}

static void test_left_alone(void **state)
{
    (void)state;
    const ident_peak top = pk(0, 1, 94.24, 25.5, 24, 1);   /* width 94.24/24 = 3.93 rad/s */
    /* a second mode: weaker, 4.5 rad/s on, but AF 30 = 1.25 x 24: kept */
    assert_int_equal(marks(top, pk(0, 1, 98.74, 10.3, 30, 1)), 0);
    /* AF 81 but 13 rad/s on (3.3 widths): kept */
    assert_int_equal(marks(top, pk(0, 1, 107.2, 10.3, 81, 1)), 0);
    /* before the stronger peak (earlier in the run-up): kept */
    assert_int_equal(marks(top, pk(0, 1, 90.0, 10.3, 81, 1)), 0);
    /* the stronger one of the two is never marked; nor a peak without an AF */
    assert_int_equal(marks(top, pk(0, 1, 98.74, 30, 81, 1)), 0);
    assert_int_equal(marks(top, pk(0, 1, 98.74, 10.3, NAN, 0)), 0);
    /* another station or another run: not compared */
    assert_int_equal(marks(top, pk(1, 1, 98.74, 10.3, 81, 1)), 0);
    ident_peak run2 = pk(0, 1, 98.74, 10.3, 81, 1);
    run2.run = 1;
    assert_int_equal(marks(top, run2), 0);
    /* the control: the same pair in one run, station and axis is marked */
    assert_int_equal(marks(top, pk(0, 1, 98.74, 10.3, 81, 1)), 1);
}

static void test_rundown(void **state)
{
    (void)state;
    /* a run-down (140-40 rad/s): the ringing follows the peak in time, below it */
    ident_peak p[2] = { pk(0, 1, 94.24, 25.5, 24, 1), pk(0, 1, 89.74, 10.3, 81, 1) };
    for (int q = 0; q < 2; q++) {
        p[q].m.dir = -1;
        p[q].m.t = (140 - p[q].m.speed) * 30 / 100;
    }
    ident_match_result res;
    memset(&res, 0, sizeof res);
    res.peak = p;
    res.npeak = 2;
    assert_int_equal(ident_match_ringing(&res, 0), 1);
    assert_true(p[1].flags & IDENT_PEAK_RINGING);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_heavy_ringing),
        cmocka_unit_test(test_left_alone),
        cmocka_unit_test(test_rundown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
