/* test_acq_polysum.c - the register-held power sums against the plain entry-by-entry
 * accumulation of the normal equations, bit for bit (the reference below is the loop
 * the key fit used before: A[r][s] += w u^(r+s), b[r] += w u^r y). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <string.h>

#include "acq_polysum.h"

static uint64_t rng = 0x2545f4914f6cdd1dULL;
static double unif(void)   /* xorshift64*, fixed seed: [-1, 1) */
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return (double)((rng * 2685821657736338717ULL) >> 11) / 4503599627370496.0 - 1.0;
}

static void plain(const double *u, const double *y, const double *w, size_t m, int nc,
                  double A[4][4], double b[4])
{
    memset(A, 0, 16 * sizeof A[0][0]);
    memset(b, 0, 4 * sizeof b[0]);
    for (size_t i = 0; i < m; i++) {
        double pw[7] = { w ? w[i] : 1.0 };
        for (int j = 1; j < 2 * nc - 1; j++)
            pw[j] = pw[j - 1] * u[i];
        for (int r = 0; r < nc; r++) {
            b[r] += pw[r] * y[i];
            for (int s = 0; s < nc; s++)
                A[r][s] += pw[r + s];
        }
    }
}

static void test_same_bits(void **state)
{
    (void)state;
    enum { M = 400 };
    double u[M], y[M], w[M];
    for (int trial = 0; trial < 2000; trial++) {
        size_t m = (size_t)(trial % M) + (trial % 7 == 0 ? 0 : 1);   /* m = 0 too */
        double scale = trial % 3 == 0 ? 150.0 : trial % 3 == 1 ? 3.0 : 1e-3;
        for (size_t i = 0; i < m; i++) {
            u[i] = scale * unif();
            y[i] = (double)(long)(scale * unif()) + 0.1 * unif();
            w[i] = 0.5 + 0.5 * unif();
        }
        for (int nc = 1; nc <= 4; nc++)
            for (int wt = 0; wt < 2; wt++) {
                double A[4][4], b[4], S[7], bs[4];
                plain(u, y, wt ? w : NULL, m, nc, A, b);
                acq_polysum(u, y, wt ? w : NULL, m, nc, S, bs);
                for (int r = 0; r < nc; r++) {
                    assert_memory_equal(&bs[r], &b[r], sizeof b[r]);
                    for (int s = 0; s < nc; s++)
                        assert_memory_equal(&S[r + s], &A[r][s], sizeof S[0]);
                }
                for (int j = 2 * nc - 1; j < 7; j++)
                    assert_true(S[j] == 0.0);
            }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_same_bits) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
