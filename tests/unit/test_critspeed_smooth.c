/* test_critspeed_smooth.c - the peak finder's O(n) smoothing (running sums) against its
 * definition, the window-by-window least-squares fit (critspeed_smooth.h), on the kinds
 * of segment critspeed.c meets: a 25 s run-up's per-revolution speeds with a resonance
 * and noise (the identification bench's data), the model's 3x denser copy of it, uneven
 * and duplicate speeds, gaps wider than the window (the direct path), high speeds with
 * tiny steps (the shift's conditioning). The tolerance, 1e-12 of the largest |y| in the
 * segment, is the claim of critspeed_smooth.h; a quadratic is reproduced exactly by
 * either (an independent check of the fit itself). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>

#include "critspeed_smooth.h"

#define TOL 1e-12

static uint64_t lcg = 0x2545F4914F6CDD1Dull;
static double urand(void)          /* uniform in [0, 1) */
{
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(lcg >> 11) * 0x1.0p-53;
}

/* |X| of a resonance at 420 rad/s, damping 0.04, unbalance 20 um, plus noise */
static double resonance(double w, double noise)
{
    const double wn = 420.0, z = 0.04;
    double re = wn * wn - w * w, im = 2 * z * wn * w;
    return 20e-6 * w * w / sqrt(re * re + im * im) + noise * (urand() - 0.5);
}

/* fast and direct on (w, a): the largest difference / max |a|; the point counts agree */
static double compare(const double *w, const double *a, size_t m, double hw)
{
    double *t1 = malloc(2 * m * sizeof *t1), *t2 = malloc(2 * m * sizeof *t2);
    double *s1 = malloc(m * sizeof *s1), *s2 = malloc(m * sizeof *s2), n1 = -1, n2 = -2;
    assert_non_null(t1);
    assert_non_null(t2);
    assert_non_null(s1);
    assert_non_null(s2);
    critspeed_smooth_direct(w, a, m, hw, t1, s1, &n1);
    critspeed_smooth(w, a, m, hw, t2, s2, &n2);
    assert_true(n1 == n2);
    double amax = 0, e = 0;
    for (size_t j = 0; j < m; j++) {
        amax = fmax(amax, fabs(a[j]));
        assert_true(isfinite(s2[j]));
        e = fmax(e, fabs(s1[j] - s2[j]));
    }
    free(t1);
    free(t2);
    free(s1);
    free(s2);
    return amax > 0 ? e / amax : e;
}

/* a run-up 200 -> 600 rad/s over 25 s, one point per revolution (about 1600), the
 * speed jittering by 0.1% as the key's periods do; hw = 2% of the mean speed (Method 1's
 * default); dense: 3 points per revolution (Method 1's model) */
static void runup(int dense)
{
    size_t m = 0, cap = 8000;
    double *w = malloc(cap * sizeof *w), *a = malloc(cap * sizeof *a);
    assert_non_null(w);
    assert_non_null(a);
    for (double t = 0, v = 200; v < 600 && m + 3 < cap; m++) {
        w[m] = v * (1 + 1e-3 * (urand() - 0.5));
        v = 200 + 16 * t;
        t += 2 * M_PI / v / (dense ? 3 : 1);
    }
    for (size_t j = 1; j < m; j++)          /* sorted, as critspeed.c hands them over */
        for (size_t k = j; k > 0 && w[k - 1] > w[k]; k--) {
            double x = w[k];
            w[k] = w[k - 1];
            w[k - 1] = x;
        }
    for (size_t j = 0; j < m; j++)
        a[j] = resonance(w[j], dense ? 0 : 0.1e-6);
    double e = compare(w, a, m, 8.0);
    print_message("run-up%s: %zu points, largest difference %.2g of max |a|\n",
                  dense ? " (model, 3x dense)" : "", m, e);
    assert_true(e <= TOL);
    e = compare(w, a, m, 0.5);              /* two speed steps: the finder's own default */
    assert_true(e <= TOL);
    free(w);
    free(a);
}

static void test_runup(void **st)
{
    (void)st;
    runup(0);
}

static void test_runup_dense(void **st)
{
    (void)st;
    runup(1);
}

/* uneven steps, runs of equal speeds, gaps wider than 2 hw (windows of 1-4 points, the
 * direct path), a segment shorter than 5 points */
static void test_uneven(void **st)
{
    (void)st;
    enum { M = 3000 };
    double w[M], a[M];
    double v = 50;
    for (size_t j = 0; j < M; j++) {
        double u = urand();
        v += u < 0.1 ? 0 : u < 0.97 ? 0.3 * urand() : 10 + 20 * urand();
        w[j] = v;
        a[j] = 1e-5 * (1 + sin(0.01 * v)) + 1e-7 * (urand() - 0.5);
    }
    double e = compare(w, a, M, 2.0);
    print_message("uneven: largest difference %.2g of max |a|\n", e);
    assert_true(e <= TOL);
    for (size_t m = 1; m <= 6; m++)
        assert_true(compare(w, a, m, 2.0) <= TOL);
}

/* high speeds, tiny steps: 3e4 rad/s in 1e-3 steps, hw 0.05 */
static void test_high_speed(void **st)
{
    (void)st;
    enum { M = 4000 };
    double w[M], a[M];
    for (size_t j = 0; j < M; j++) {
        w[j] = 3e4 + 1e-3 * (double)j + 1e-4 * urand();
        a[j] = 2e-6 + 1e-8 * (urand() - 0.5);
    }
    double e = compare(w, a, M, 0.05);
    print_message("high speed: largest difference %.2g of max |a|\n", e);
    assert_true(e <= TOL);
}

/* a quadratic in w is its own least-squares quadratic: both give it back */
static void test_quadratic(void **st)
{
    (void)st;
    enum { M = 1500 };
    double w[M], a[M], t[2 * M], s[M];
    for (size_t j = 0; j < M; j++) {
        w[j] = 100 + 0.4 * (double)j + 0.2 * urand();
        double x = w[j] - 400;
        a[j] = 3e-5 - 1e-10 * x * x + 2e-9 * x;
    }
    critspeed_smooth(w, a, M, 6.0, t, s, NULL);
    for (size_t j = 0; j < M; j++)
        assert_true(fabs(s[j] - a[j]) <= 1e-12 * 3e-5);
    critspeed_smooth_direct(w, a, M, 6.0, t, s, NULL);
    for (size_t j = 0; j < M; j++)
        assert_true(fabs(s[j] - a[j]) <= 1e-12 * 3e-5);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_runup),
        cmocka_unit_test(test_runup_dense),
        cmocka_unit_test(test_uneven),
        cmocka_unit_test(test_high_speed),
        cmocka_unit_test(test_quadratic),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
