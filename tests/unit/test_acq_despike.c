/* test_acq_despike.c - the glitch despiker (acquisition/acq_despike.h).
 *
 * Clean data, bit for bit: hundreds of seeded signals as the rigs record them (1X, 2X,
 * 3X at 24 to 500 samples per revolution, offsets of hundreds of um, Gaussian noise or
 * none, float32 storage, 10 nm quantisation), sharp resonances swept fast, steps of any
 * height (a run's start) and kinks: not one sample flagged, every sample out equal to
 * the one in. Spikes put in at known places (100 um, 1 mm and 30 noise sigmas): every
 * one found at its sample, replaced within the prediction's error of the clean value,
 * nothing else changed. The result does not depend on the block size; segments restart
 * at a break; allocation failures are reported, never a crash or a leak. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "acq_despike.h"
#include "test_rng.h"

#define NCH 2
#define N 12000

/* Everything one despiker run handed out, and what it found. */
typedef struct result {
    double y[NCH][N];
    size_t n;
    long long nspike;
    acq_despike_event ev[64];
    size_t nev;
} result;

/* Feed x (NCH x n) in blocks of blk (breaks before the samples in cut[], ncut of them). */
static void run(double (*x)[N], size_t n, size_t blk, const size_t *cut, size_t ncut,
                result *res)
{
    acq_despike *d = NULL;
    assert_int_equal(acq_despike_create(NULL, NCH, 1000.0, &d), AMB_OK);
    res->n = 0;
    acq_despike_out o;
    size_t i = 0, k = 0;
    while (i < n) {
        size_t m = n - i < blk ? n - i : blk;
        if (k < ncut && i + m > cut[k])
            m = cut[k] - i;
        if (m == 0) {
            assert_int_equal(acq_despike_break(d, &o), AMB_OK);
            k++;
        } else {
            const double *xc[NCH] = { x[0] + i, x[1] + i };
            assert_int_equal(acq_despike_feed(d, xc, m, (long long)i, (double)i / 1000.0,
                                              &o), AMB_OK);
            i += m;
        }
        if (o.n) {
            assert_int_equal(o.first, (long long)res->n);
            for (size_t c = 0; c < NCH; c++)
                memcpy(res->y[c] + res->n, o.x[c], o.n * sizeof(double));
            res->n += o.n;
        }
    }
    assert_int_equal(acq_despike_break(d, &o), AMB_OK);
    for (size_t c = 0; c < NCH && o.n; c++)
        memcpy(res->y[c] + res->n, o.x[c], o.n * sizeof(double));
    res->n += o.n;
    assert_int_equal(res->n, n);
    acq_despike_stats st;
    acq_despike_stats_get(d, &st);
    res->nspike = st.nspike;
    size_t ne;
    const acq_despike_event *ev = acq_despike_events(d, &ne);
    res->nev = ne < 64 ? ne : 64;
    if (ne)
        memcpy(res->ev, ev, res->nev * sizeof *ev);
    assert_int_equal(acq_despike_count(d, 0) + acq_despike_count(d, 1), st.nspike);
    acq_despike_free(d);
}

/* The residual r's response to a sine of w rad per sample (acq_despike.h). */
static double hresp(double w)
{
    return 1.0 - 4.0 / 3.0 * cos(w) + 1.0 / 3.0 * cos(2.0 * w);
}

/* A rig-like displacement record, seeded: kind 0 steady orders, 1 a sharp resonance
 * swept fast, 2 a step of random height, 3 a run's start (flat, then the response: a
 * step and a kink). sigma (m) is the noise it got; rs (m) an upper bound of the rms of
 * the residual r that noise and orders give, computed from hresp, the noise gain
 * sqrt(1 + 2 (2/3)^2 + 2 (1/6)^2) = 1.394 and the largest amplitude of each order. */
static void make(double (*x)[N], uint64_t seed, int kind, double *sigma, double *rs)
{
    rng r = { seed * 0x9E3779B97F4A7C15ull + 1 };
    static const double spr[] = { 24, 37.3, 50, 125, 500 };
    double P = spr[(int)(urand(&r) * 5)];            /* samples per revolution */
    double A = 10e-6 + 490e-6 * urand(&r), sd = urand(&r) < 0.3 ? 0 : 0.3e-6 + 2e-6 * urand(&r);
    int store = (int)(urand(&r) * 3);                 /* 0 double, 1 float32, 2 10 nm steps */
    size_t at = 100 + (size_t)(urand(&r) * (N - 200));
    double H = (urand(&r) < 0.5 ? -1 : 1) * pow(10, -6.5 + 3.5 * urand(&r));
    double frac = urand(&r) < 0.5 ? urand(&r) : 1.0;  /* a step partly within a sample */
    for (int c = 0; c < NCH; c++) {
        double off = 300e-6 * (2 * urand(&r) - 1), ph = 2 * M_PI * urand(&r), th = 0;
        for (size_t i = 0; i < N; i++) {
            double u = (double)i / N, w = 2 * M_PI / P, amp = A;
            if (kind == 1) {                          /* resonance at mid-record, zeta 0.003 */
                double q = 0.6 + 0.8 * u, z = 0.003;
                w *= q;
                amp = A * 0.02 / sqrt((1 - q * q) * (1 - q * q) + 4 * z * z * q * q);
                ph = atan2(2 * z * q, 1 - q * q);
            }
            th += w;
            double v = off + amp * cos(th - ph) + 0.2 * amp * cos(2 * th + 1) +
                       0.05 * amp * cos(3 * th + 2);
            if (kind == 2 && i >= at)
                v += i == at ? frac * H : H;
            if (kind == 3 && i < at)
                v = off;
            v += sd * grand(&r);
            if (store == 1)
                v = (float)v;
            else if (store == 2)
                v = 1e-8 * round(v / 1e-8);
            x[c][i] = v;
        }
    }
    *sigma = store == 2 && sd < 1e-8 ? 1e-8 : sd;
    double amax = kind == 1 ? A * 0.02 / (2 * 0.003) : A, wmax = 2 * M_PI / P * (kind == 1 ? 1.4 : 1);
    double h1 = amax * hresp(wmax), h2 = 0.2 * amax * hresp(2 * wmax),
           h3 = 0.05 * amax * hresp(3 * wmax);
    *rs = sqrt(1.394 * 1.394 * *sigma * *sigma + 0.5 * (h1 * h1 + h2 * h2 + h3 * h3));
}

static double xs[NCH][N], xg[NCH][N];
static result R, R2;

/* No flag and the very same samples on clean data: 4 kinds x 150 seeds. */
static void test_clean_untouched(void **state)
{
    (void)state;
    long long total = 0;
    for (int kind = 0; kind < 4; kind++)
        for (uint64_t seed = 1; seed <= 150; seed++) {
            double sd, rs;
            make(xs, seed + 1000 * (uint64_t)kind, kind, &sd, &rs);
            run(xs, N, 4096, NULL, 0, &R);
            if (R.nspike)
                print_error("kind %d seed %llu: %lld flagged (first at %.4f s, %.3g m)\n",
                            kind, (unsigned long long)seed, R.nspike, R.ev[0].t,
                            R.ev[0].size);
            total += R.nspike;
            for (int c = 0; c < NCH; c++)
                assert_memory_equal(R.y[c], xs[c], N * sizeof(double));
        }
    assert_int_equal(total, 0);
}

/* Spikes at known samples, 100 um, 1 mm and 50 times the rms of r (or of the scale's
 * floor, 1e-6 of the largest |x|): all found there, nothing else touched. */
static void test_spikes_found(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 150; seed++) {
        double sd, rs;
        make(xs, seed, (int)(seed % 2), &sd, &rs);   /* steady orders and resonances */
        rng r = { seed + 77 };
        memcpy(xg, xs, sizeof xg);
        double xmax = 0;                          /* the scale's floor (acq_despike.h) */
        for (int c = 0; c < NCH; c++)
            for (size_t i = 0; i < N; i++)
                xmax = fmax(xmax, fabs(xs[c][i]));
        size_t pos[NCH][8], np[NCH] = { 0 };
        for (int c = 0; c < NCH; c++)
            for (int k = 0; k < 8; k++) {
                size_t at = 10 + (size_t)k * (N / 8) + (size_t)(urand(&r) * (N / 8 - 20));
                static const double S[] = { 100e-6, 1e-3, 0 };
                double s = S[k % 3] ? S[k % 3] : 50 * fmax(rs, 1e-6 * xmax);
                xg[c][at] += urand(&r) < 0.5 ? -s : s;
                pos[c][np[c]++] = at;
            }
        run(xg, N, 1000, NULL, 0, &R);
        if (R.nspike != 16)
            for (int c = 0; c < NCH; c++)
                for (size_t k = 0; k < np[c]; k++)
                    if (R.y[c][pos[c][k]] == xg[c][pos[c][k]])
                        print_error("seed %llu: missed chan %d sample %zu, %.3g m (noise %.3g "
                                    "m)\n", (unsigned long long)seed, c, pos[c][k],
                                    xg[c][pos[c][k]] - xs[c][pos[c][k]], sd);
        assert_int_equal(R.nspike, 16);
        for (int c = 0; c < NCH; c++) {
            size_t k = 0;
            for (size_t i = 0; i < N; i++) {
                if (k < np[c] && i == pos[c][k]) {
                    /* the prediction's noise is 0.97 sigma, its model error what the
                     * orders leave in r (below rs) */
                    assert_true(fabs(R.y[c][i] - xs[c][i]) < 6 * rs + 1e-6 * xmax);
                    k++;
                } else if (R.y[c][i] != xs[c][i]) {
                    fail_msg("seed %llu chan %d sample %zu touched", (unsigned long long)seed,
                             c, i);
                }
            }
        }
        for (size_t e = 0; e < R.nev; e++) {   /* listed at their times and channels */
            size_t c = R.ev[e].chan, i = (size_t)llround(R.ev[e].t * 1000.0), k = 0;
            while (k < np[c] && pos[c][k] != i)
                k++;
            assert_true(k < np[c]);
            assert_true(fabs(fabs(R.ev[e].size) - fabs(xg[c][i] - xs[c][i])) <
                        6 * rs + 1e-6 * xmax);
        }
    }
}

/* The same output and list whatever the block size. */
static void test_block_size(void **state)
{
    (void)state;
    double sd, rs;
    make(xs, 5, 0, &sd, &rs);
    memcpy(xg, xs, sizeof xg);
    xg[0][3000] += 1e-3;
    xg[1][511] -= 1e-4;                          /* at a chunk's end */
    xg[1][512] += 0;
    xg[0][7000] -= 1e-4;
    run(xg, N, N, NULL, 0, &R);
    static const size_t blk[] = { 1, 3, 511, 777, 4096 };
    for (size_t b = 0; b < 5; b++) {
        run(xg, N, blk[b], NULL, 0, &R2);
        assert_int_equal(R2.nspike, R.nspike);
        for (int c = 0; c < NCH; c++)
            assert_memory_equal(R2.y[c], R.y[c], N * sizeof(double));
        assert_int_equal(R2.nev, R.nev);
        for (size_t e = 0; e < R.nev; e++)
            assert_true(R2.ev[e].t == R.ev[e].t && R2.ev[e].chan == R.ev[e].chan);
    }
    assert_int_equal(R.nspike, 3);
}

/* A break starts a segment: nothing is looked at across it, every sample comes out, and
 * a spike among a segment's first eight samples is not caught (acq_despike.h). */
static void test_breaks(void **state)
{
    (void)state;
    double sd, rs;
    make(xs, 9, 0, &sd, &rs);
    memcpy(xg, xs, sizeof xg);
    xg[0][6002] += 1e-3;                          /* third sample after the break */
    xg[0][6100] += 1e-3;
    xg[1][5990] += 1e-3;
    size_t cut[] = { 6000 };
    run(xg, N, 700, cut, 1, &R);
    assert_int_equal(R.nspike, 2);
    assert_true(R.y[0][6002] == xg[0][6002]);
    assert_true(fabs(R.y[0][6100] - xs[0][6100]) < 6 * sd + 1e-6);
    /* a short segment (fewer residuals than a chunk needs) passes untouched */
    size_t cut2[] = { 6000, 6020 };
    xg[0][6010] += 1e-3;
    run(xg, N, 700, cut2, 2, &R);
    assert_true(R.y[0][6010] == xg[0][6010]);
}

/* NaN samples pass through; the chunk that holds one is not examined. */
static void test_nan(void **state)
{
    (void)state;
    double sd, rs;
    make(xs, 11, 0, &sd, &rs);
    memcpy(xg, xs, sizeof xg);
    xg[0][100] = NAN;
    xg[0][2000] += 1e-3;
    run(xg, N, 4096, NULL, 0, &R);
    assert_true(isnan(R.y[0][100]));
    assert_int_equal(R.nspike, 1);
}

static void test_bad_params(void **state)
{
    (void)state;
    acq_despike *d = (acq_despike *)1;
    assert_int_equal(acq_despike_create(NULL, 0, 1000.0, &d), AMB_EINPUT);
    assert_null(d);
    assert_int_equal(acq_despike_create(NULL, 1, 0.0, &d), AMB_EINPUT);
    acq_despike_params p = { 2.0 };
    assert_int_equal(acq_despike_create(&p, 1, 1000.0, &d), AMB_EINPUT);
    p.threshold = NAN;
    assert_int_equal(acq_despike_create(&p, 1, 1000.0, &d), AMB_EINPUT);
    assert_null(acq_despike_free(NULL));
}

/* Fail allocation k = 0, 1, ... until a whole run succeeds. */
static void test_alloc_failures(void **state)
{
    (void)state;
    double sd, rs;
    make(xs, 3, 0, &sd, &rs);
    memcpy(xg, xs, sizeof xg);
    for (int k = 0; k < 200; k++)
        xg[k % 2][100 + 59 * k] += 1e-3;          /* 200 listed glitches: the list grows */
    int done = 0;
    for (long fail = 0; fail < 100 && !done; fail++) {
        amb_alloc_fail_after(fail);
        acq_despike *d = NULL;
        int rc = acq_despike_create(NULL, NCH, 1000.0, &d);
        acq_despike_out o;
        for (size_t i = 0; rc == AMB_OK && i < N; i += 3000) {
            const double *xc[NCH] = { xg[0] + i, xg[1] + i };
            rc = acq_despike_feed(d, xc, 3000, (long long)i, 0.0, &o);
        }
        if (rc == AMB_OK)
            rc = acq_despike_break(d, &o);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK) {
            acq_despike_stats st;
            acq_despike_stats_get(d, &st);
            assert_int_equal(st.nspike, 200);
            done = 1;
        } else {
            assert_int_equal(rc, AMB_ENOMEM);
        }
        acq_despike_free(d);
    }
    assert_true(done);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_clean_untouched), cmocka_unit_test(test_spikes_found),
        cmocka_unit_test(test_block_size),      cmocka_unit_test(test_breaks),
        cmocka_unit_test(test_nan),             cmocka_unit_test(test_bad_params),
        cmocka_unit_test(test_alloc_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
