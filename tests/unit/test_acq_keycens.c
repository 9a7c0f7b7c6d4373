/* test_acq_keycens.c - the censored fit's fast paths against their slow ones:
 *   - the Newton system (acq_keycens_sys.h) in its AVX and SSE2 forms: the same bits,
 *     and the plain loop's numbers (another order of the sums) to 1e-12 relative;
 *   - the full window's moments in four lanes (acq_polysum_lanes) in both forms: the
 *     same bits, and acq_polysum's numbers to 1e-12 relative;
 *   - the centring from a warm start (the last window's result moved to this one, as
 *     acq_keyfit.c does it: a full Newton step first, a repair of a start that leaves a
 *     few edges outside) against the cold one (the flat-bottomed loss's minimum, then
 *     the centre): the same centre, the marks within twice the 1e-4 sample the centring
 *     is stopped at (acq_keycens.h), over 300 windows of a sampled step key on a ramp. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include "acq_keycens.h"
#include "acq_keycens_sys.h"
#include "acq_polysum.h"
#include "test_sanitized.h"

static uint64_t rng = 0x9e3779b97f4a7c15ULL;
static double unif(void)   /* xorshift64*, fixed seed: [-1, 1) */
{
    rng ^= rng >> 12;
    rng ^= rng << 25;
    rng ^= rng >> 27;
    return (double)((rng * 2685821657736338717ULL) >> 11) / 4503599627370496.0 - 1.0;
}

/* A window of m edges about u = 0 (periods), y whole revolutions, the cubic c (the
 * curve the edges lie near), intervals hd wide enough that c is inside. */
static void window(size_t m, double *u, double *y, double *hd, double c[4])
{
    c[0] = 0.01 * unif(), c[1] = 1.0 + 0.05 * unif(), c[2] = 1e-4 * unif();
    c[3] = 1e-7 * unif();
    const double half = (double)(m / 2);
    for (size_t i = 0; i < m; i++) {
        y[i] = (double)i - half;
        u[i] = y[i] / c[1] + 0.003 * unif();
        const double e = y[i] - (c[0] + u[i] * (c[1] + u[i] * (c[2] + u[i] * c[3])));
        hd[i] = fabs(e) + 0.004 + 0.004 * fabs(unif());
    }
}

static void test_sys_forms(void **state)
{
    (void)state;
    enum { M = 320 };
    double u[M], y[M], hd[M], c[4];
    const int avx = acq_keycens_sys_has_avx();
    double worst = 0;
    for (int trial = 0; trial < 400; trial++) {
        const size_t m = (size_t)(trial % M) + 1;
        window(m, u, y, hd, c);
        double S[7], r[4], sl, S2[7], r2[4], sl2;
        assert_int_equal(acq_keycens_sys(u, y, hd, m, c, S, r, &sl, ACQ_KEYCENS_SYS_SSE2), 0);
        if (avx) {                                  /* the same bits */
            assert_int_equal(acq_keycens_sys(u, y, hd, m, c, S2, r2, &sl2,
                                             ACQ_KEYCENS_SYS_AVX), 0);
            assert_memory_equal(S, S2, sizeof S);
            assert_memory_equal(r, r2, sizeof r);
            assert_memory_equal(&sl, &sl2, sizeof sl);
        }
        double P[11] = { 0 }, pa[11] = { 0 }, psl = INFINITY;   /* the plain loop */
        for (size_t i = 0; i < m; i++) {
            const double e = y[i] - (c[0] + u[i] * (c[1] + u[i] * (c[2] + u[i] * c[3])));
            const double a = hd[i] - e, b = hd[i] + e, w = 1 / (a * a) + 1 / (b * b);
            const double g = 1 / a - 1 / b;
            psl = fmin(psl, fmin(a, b));
            for (int j = 0; j < 7; j++)
                P[j] += w * pow(u[i], j), pa[j] += fabs(w * pow(u[i], j));
            for (int j = 0; j < 4; j++)
                P[7 + j] += g * pow(u[i], j), pa[7 + j] += fabs(g * pow(u[i], j));
        }
        for (int j = 0; j < 11; j++) {
            const double v = j < 7 ? S[j] : r[j - 7];
            worst = fmax(worst, fabs(v - P[j]) / pa[j]);
        }
        assert_true(fabs(sl - psl) <= 1e-12 * psl);
        hd[m / 2] = 0.5 * fabs(y[m / 2] - (c[0] + u[m / 2] * (c[1] + u[m / 2] *
                                          (c[2] + u[m / 2] * c[3]))));   /* one edge out */
        assert_int_equal(acq_keycens_sys(u, y, hd, m, c, S, r, &sl, ACQ_KEYCENS_SYS_SSE2), -1);
        if (avx)
            assert_int_equal(acq_keycens_sys(u, y, hd, m, c, S, r, &sl, ACQ_KEYCENS_SYS_AVX),
                             -1);
    }
    print_message("    Newton system: AVX %s; largest difference from the plain loop %.2g of "
                  "the terms' sizes\n", avx ? "and SSE2 the same bits" : "not on this CPU",
                  worst);
    assert_true(worst < 1e-12);
}

static void test_polysum_lanes(void **state)
{
    (void)state;
    enum { M = 320 };
    double u[M], y[M], hd[M], c[4], worst = 0;
    for (int trial = 0; trial < 400; trial++) {
        const size_t m = (size_t)(trial % M) + 1;
        window(m, u, y, hd, c);
        double S[7], b[4], S2[7], b2[4], S3[7], b3[4];
        acq_polysum_lanes(u, y, m, S, b, 0);
        if (acq_keycens_sys_has_avx()) {
            acq_polysum_lanes(u, y, m, S2, b2, 1);
            assert_memory_equal(S, S2, sizeof S);
            assert_memory_equal(b, b2, sizeof b);
        }
        acq_polysum(u, y, NULL, m, 4, S3, b3);
        for (int j = 0; j < 7; j++) {
            double sz = 0;
            for (size_t i = 0; i < m; i++)
                sz += pow(fabs(u[i]), j);
            worst = fmax(worst, fabs(S[j] - S3[j]) / sz);
        }
        for (int j = 0; j < 4; j++) {
            double sz = 0;
            for (size_t i = 0; i < m; i++)
                sz += fabs(y[i]) * pow(fabs(u[i]), j);
            worst = fmax(worst, fabs(b[j] - b3[j]) / (sz > 0 ? sz : 1));
        }
    }
    print_message("    moments in four lanes: largest difference from acq_polysum %.2g of "
                  "the terms' sizes\n", worst);
    assert_true(worst < 1e-12);
}

/* ---- warm against cold ----
 * A 10 rad/s^2 ramp from 200 rad/s (to about 600 rad/s over the 300 windows), its key
 * sampled at 5 kHz: each edge half a sample before the first high sample, known to
 * +-T/2 (the speed sweeps through commensurate ones, where the edges pin the curve). */
static double ramp_edge(double k)
{
    const double w0 = 200.0, acc = 10.0, th = 2 * M_PI * k + 0.37;
    return 2 * th / (w0 + sqrt(w0 * w0 + 2 * acc * th));
}

/* The root of p next to u = 0 (periods). */
static double root(const double c[4])
{
    double v = 0;
    for (int it = 0; it < 50; it++) {
        const double d = c[1] + v * (2 * c[2] + v * 3 * c[3]);
        const double dx = (c[0] + v * (c[1] + v * (c[2] + v * c[3]))) / d;
        v -= dx;
        if (!(fabs(dx) > 1e-15))
            break;
    }
    return v;
}

static void test_warm_cold(void **state)
{
    (void)state;
    enum { H = 150, M = 2 * H + 1 };
    const double fs = 5000;
    const int nwin = AMB_TEST_SANITIZED ? 60 : 300, step = 8;
    double u[M], y[M], work[4 * M], worst = 0, prev[4] = { 0 }, ptc = 0, pP = 0;
    int nprev = 0, have = 0;
    for (int wi = 0; wi < nwin; wi++) {
        const long long kc = H + 1 + (long long)wi * step;
        const double tc = (ceil(ramp_edge((double)kc) * fs) - 0.5) / fs;
        const double Pc = ramp_edge((double)kc + 1) - ramp_edge((double)kc);
        for (int i = 0; i < M; i++) {
            const long long k = kc - H + i;
            u[i] = ((ceil(ramp_edge((double)k) * fs) - 0.5) / fs - tc) / Pc;
            y[i] = (double)(k - kc);
        }
        double ls[4], h00, cold[4], warm[4], sh, sw, s[4];
        assert_int_equal(acq_keycens_polyfit(u, y, NULL, M, 3, ls, &h00), 0);
        const double h = 0.5 / (fs * Pc);
        memcpy(cold, ls, sizeof cold);
        assert_int_equal(acq_keycens_fit(u, y, M, 3, h, NULL, NULL, cold, &sh, work), 0);
        memcpy(warm, ls, sizeof warm);
        const double *start = NULL;
        if (have) {                                 /* the last window's, moved here */
            const double a = (tc - ptc) / pP, b = Pc / pP, *c = prev;
            s[0] = c[0] + a * (c[1] + a * (c[2] + a * c[3])) - (double)step;
            s[1] = b * (c[1] + a * (2.0 * c[2] + 3.0 * a * c[3]));
            s[2] = b * b * (c[2] + 3.0 * a * c[3]);
            s[3] = b * b * b * c[3];
            start = s;
        }
        assert_int_equal(acq_keycens_fit(u, y, M, 3, h, start, NULL, warm, &sw, work), 0);
        const double d = fabs(root(warm) - root(cold)) * Pc * fs;   /* samples */
        worst = fmax(worst, d);
        memcpy(prev, warm, sizeof prev);
        ptc = tc, pP = Pc, have = 1, nprev++;
    }
    print_message("    centring from the last window (%d windows, a stride of %d): the "
                  "marks within %.2g sample of the cold fit's\n", nprev, step, worst);
    assert_true(worst <= 2e-4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_sys_forms),
        cmocka_unit_test(test_polysum_lanes),
        cmocka_unit_test(test_warm_cold),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
