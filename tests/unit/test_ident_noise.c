/* test_ident_noise.c - the model-free noise level of 1X vectors (ident_noise.h) on
 * synthetic vector sequences whose noise is known: complex Gaussian noise of sigma per
 * real component drawn here, and the reference is the rms of the drawn noise itself
 * (not the estimator's formula).
 * - noise on a slowly changing response: the second difference is kept (order 2) and
 *   reads the drawn noise within 3 %;
 * - noise on a response that turns fast from one revolution to the next (a ringing mode
 *   beating with the key, as after a sharp peak swept fast: 200 times the noise at the
 *   start, decaying by e in 12 revolutions, its phase advance per revolution growing by
 *   0.04 rad each revolution; 72 revolutions per run as on the heavy rotor at
 *   20 rad/s^2): the second difference reads more than twice the noise (4.1), the chosen
 *   order (8 or more; 16) within 10 % of it (1.04; 0.99-1.07 over seeds 12-16);
 * - runs too short for any difference give NaN, and too short for a high order keep 2.
 * The same on the simulator's run-ups of the three rigs: tests/cli/identify_sharp.sh,
 * identify_rigs.sh, identify_samples.sh (tests/cli/noise_ref.bash). */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "ident_noise.h"
#include "rng.h"

#define NOUT 4
#define NMAX 400
#define NRUN 3

typedef struct seqs {
    double complex X[NRUN][NMAX * NOUT];
    ident_run run[NRUN];
    double drawn;   /* m, rms of the drawn noise per real component */
} seqs;

/* nrun sequences of n sets: response amp * f(i, c) (fast: the ringing, else a slow
 * drift) plus noise sigma */
static void make(seqs *s, size_t n, int fast, double amp, double sigma, uint64_t seed)
{
    rng g;
    rng_seed(&g, seed);
    double ss = 0;
    for (int j = 0; j < NRUN; j++) {
        for (size_t i = 0; i < n; i++)
            for (size_t c = 0; c < NOUT; c++) {
                double x = (double)i, ph = fast ? 0.02 * x * x : 0.01 * x;
                double a = fast ? exp(-x / 12.0) : 1.0 + 0.002 * x;
                double complex v = amp * a * cexp(I * (ph + 1.3 * (double)c + 0.7 * j));
                double re = sigma * rng_gauss(&g), im = sigma * rng_gauss(&g);
                ss += re * re + im * im;
                s->X[j][i * NOUT + c] = v + re + I * im;
            }
        s->run[j] = (ident_run){ .name = "synthetic", .n = n, .X = s->X[j] };
    }
    s->drawn = sqrt(ss / (2.0 * NRUN * (double)n * NOUT));
}

static void test_slow(void **state)
{
    (void)state;
    static seqs s;
    make(&s, 300, 0, 2e-5, 1e-7, 7);
    int k = 0;
    double nz = ident_noise_runs(s.run, NRUN, NOUT, NULL, &k);
    print_message("slow: order %d, estimate / drawn noise %.4f\n", k, nz / s.drawn);
    assert_int_equal(k, 2);
    assert_true(fabs(nz / s.drawn - 1) < 0.03);
}

static void test_fast(void **state)
{
    (void)state;
    static seqs s;
    make(&s, 72, 1, 2e-5, 1e-7, 11);
    double noise[NRUN], two = 0;
    int k = 0;
    double nz = ident_noise_runs(s.run, NRUN, NOUT, noise, &k);
    for (int j = 0; j < NRUN; j++) {
        double v = ident_noise_run(&s.run[j], NOUT, 2);
        two += v * v / NRUN;
    }
    two = sqrt(two);
    print_message("fast: second difference / drawn %.3f; order %d, estimate / drawn %.4f "
                  "(runs %.3f %.3f %.3f)\n", two / s.drawn, k, nz / s.drawn,
                  noise[0] / s.drawn, noise[1] / s.drawn, noise[2] / s.drawn);
    assert_true(two > 2 * s.drawn);
    assert_true(k >= 8);
    assert_true(fabs(nz / s.drawn - 1) < 0.10);
}

static void test_short(void **state)
{
    (void)state;
    static seqs s;
    make(&s, 2, 1, 4e-6, 1e-7, 3);
    assert_true(isnan(ident_noise_run(&s.run[0], NOUT, 2)));
    assert_int_equal(ident_noise_order(s.run, NRUN, NOUT), 2);
    assert_true(isnan(ident_noise_runs(s.run, NRUN, NOUT, NULL, NULL)));
    make(&s, 20, 1, 4e-6, 1e-7, 3);   /* 20 sets: orders up to 4 (3k sets each) */
    assert_true(ident_noise_order(s.run, NRUN, NOUT) <= 4);
    assert_true(isnan(ident_noise_run(&s.run[0], NOUT, 0)));
    assert_true(isnan(ident_noise_run(&s.run[0], NOUT, IDENT_NOISE_KMAX + 1)));
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_slow),
                                        cmocka_unit_test(test_fast),
                                        cmocka_unit_test(test_short) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
