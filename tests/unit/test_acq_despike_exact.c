/* test_acq_despike_exact.c - the despiker's fast scan (acquisition/acq_despike.c,
 * acq_despike_screen.c) and the fast ranges (acq_range.c) against the plain algorithms
 * they replaced, bit for bit.
 *
 * The reference below is the despiker as it was before its scan was vectorised (issue
 * 17), written over whole segments instead of a stream: chunks of ACQ_DESPIKE_CHUNK
 * samples on the segment's grid, each channel's residuals summed in order, the mean
 * test, the robust scale with a full sort for the median, the isolation test, the
 * replacement in place. The stage, fed in blocks of random sizes with breaks between
 * segments, must hand out the very same samples (memcmp), find the same glitches at the
 * same times with the same sizes, and count the same chunks screened and examined, on
 * seeded signals as the rigs record them and as they do not (noise and orders at 24 to
 * 500 samples per revolution, 10 nm steps, float32 storage, a sharp resonance swept,
 * steps and kinks, NaN, zeros, constants, subnormal and huge values) with spikes of 3
 * to 100 noise sigmas anywhere, at chunk edges and at segment starts. With
 * AMBKIT_DESPIKE_LOGS set (tests/cli/despike_exact.sh: logs of the three sample rigs
 * from `ambkit simulate`), the same on the length channels of each log, fed as the
 * reader gives its blocks. The chunk screen's forms are also compared with the ordered
 * sum on chunks whose largest residual is tuned to the threshold to the last bit. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "acq_despike.h"
#include "acq_despike_screen.h"
#include "acq_range.h"
#include "acq_source.h"
#include "test_rng.h"
#include "test_sanitized.h"

#define CH 8          /* channels at most (3 in the seeded signals) */
#define LMAX 24000    /* samples per channel at most (seeded signals) */
#define EVMAX ACQ_DESPIKE_LIST

/* What a despiker run gives: the samples out, the glitches, the counts. */
typedef struct outcome {
    double *y[CH];
    long long nspike, nexam, nchunk, count[CH];
    acq_despike_event ev[EVMAX];
    size_t nev;
} outcome;

/* ---- the reference: the plain algorithm over whole segments ---- */

static double ref_res(const double *x)
{
    return x[0] - (4.0 * (x[-1] + x[1]) - (x[-2] + x[2])) * (1.0 / 6.0);
}

static int ref_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* s of the m residuals r of x[0..m-1]: the header's formula, the median by a sort. */
static double ref_scale(const double *x, const double *r, size_t m, double thr)
{
    static double sorted[ACQ_DESPIKE_CHUNK];
    double xmax = 0, q = INFINITY;
    for (size_t j = 0; j < m; j++)
        xmax = fabs(x[j]) > xmax ? fabs(x[j]) : xmax;
    for (size_t j = 0; j < m; j++)
        if (r[j] > 1e-12 * xmax && r[j] < q)
            q = r[j];
    memcpy(sorted, r, m * sizeof *r);
    qsort(sorted, m, sizeof *sorted, ref_cmp);
    double s = 1.4826 * sorted[m / 2], sum = 0;
    size_t nb = 0;
    for (size_t j = 0; j < m; j++)
        if (r[j] <= thr * s) {
            sum += r[j];
            nb++;
        }
    if (nb > 0 && 1.2533 * sum / (double)nb > s)
        s = 1.2533 * sum / (double)nb;
    if (isfinite(q) && q > s)
        s = q;
    return fmax(s, 1e-6 * xmax);
}

/* 1 and the prediction if x[0] is an isolated glitch against s (x[-8..8] exist). */
static int ref_isolated(const double *x, double s, double thr, double *pred)
{
    double r0 = ref_res(x), w[17];
    if (!(fabs(r0) > thr * s))
        return 0;
    for (int k = 0; k < 17; k++)
        w[k] = k == 8 ? x[0] - r0 : x[k - 8];
    double loc = 0;
    for (int k = 3; k <= 6; k++)
        loc = fmax(loc, fmax(fabs(ref_res(w + 8 - k)), fabs(ref_res(w + 8 + k))));
    double l2 = fmax(5.0 * s, 3 * loc), l1 = fmin(l2, 0.1 * fabs(r0));
    *pred = w[8];
    return fabs(ref_res(w + 7)) <= l1 && fabs(ref_res(w + 9)) <= l1 &&
           fabs(ref_res(w + 6)) <= l2 && fabs(ref_res(w + 10)) <= l2;
}

/* One segment of nch channels, samples [f, f + L) of the log, y[c] + f, in place. */
static void ref_segment(double *const *y, size_t nch, long long f, size_t L, double thr,
                        double fs, outcome *o)
{
    static double r[ACQ_DESPIKE_CHUNK];
    const long long Ls = (long long)L;
    for (long long a = 0; a < Ls; a += ACQ_DESPIKE_CHUNK)
        for (size_t c = 0; c < nch; c++) {
            double *x = y[c] + f;
            long long b = a + ACQ_DESPIKE_CHUNK < Ls ? a + ACQ_DESPIKE_CHUNK : Ls;
            long long lo = a > 2 ? a : 2, hi = b < Ls - 2 ? b : Ls - 2;
            if (hi - lo < 32)
                continue;
            size_t m = (size_t)(hi - lo);
            double sum = 0, mx = 0;
            for (size_t j = 0; j < m; j++) {
                r[j] = fabs(ref_res(x + lo + (long long)j));
                sum += r[j];
                mx = r[j] > mx ? r[j] : mx;
            }
            o->nchunk++;
            if (!(mx > ACQ_DESPIKE_SCREEN * sum / (double)m))
                continue;
            o->nexam++;
            double s = ref_scale(x + lo, r, m, thr), p;
            long long i0 = lo > 8 ? lo : 8, i1 = hi < Ls - 8 ? hi : Ls - 8;
            for (long long i = i0; i < i1; i++) {
                if (!(r[i - lo] > thr * s) || !ref_isolated(x + i, s, thr, &p))
                    continue;
                double size = ref_res(x + i);
                x[i] = p;
                o->nspike++;
                o->count[c]++;
                if (o->nev < EVMAX)
                    o->ev[o->nev++] = (acq_despike_event){ (double)(f + i) / fs, c, size };
            }
        }
}

/* ---- the stage, fed in blocks ---- */

/* Feed x (nch x n) in blocks from blk() (breaks before the samples in cut[]). */
static void stage_run(double *const *x, size_t nch, size_t n, const size_t *cut,
                      size_t ncut, double thr, double fs, uint64_t seed, outcome *o)
{
    rng r = { seed | 1 };
    acq_despike_params par = { thr };
    acq_despike *d = NULL;
    assert_int_equal(acq_despike_create(&par, nch, fs, &d), AMB_OK);
    acq_despike_out out;
    size_t i = 0, k = 0, got = 0;
    while (i < n || k < ncut) {
        static const size_t sizes[] = { 1, 7, 100, 511, 512, 513, 1000, 4096, 20000 };
        size_t m = sizes[(int)(urand(&r) * 9)];
        m = n - i < m ? n - i : m;
        if (k < ncut && i + m > cut[k])
            m = cut[k] - i;
        if (m == 0) {
            assert_int_equal(acq_despike_break(d, &out), AMB_OK);
            k++;
        } else {
            const double *xc[CH];
            for (size_t c = 0; c < nch; c++)
                xc[c] = x[c] + i;
            assert_int_equal(acq_despike_feed(d, xc, m, (long long)i, (double)i / fs, &out),
                             AMB_OK);
            i += m;
        }
        if (out.n) {
            assert_int_equal(out.first, (long long)got);
            for (size_t c = 0; c < nch; c++)
                memcpy(o->y[c] + got, out.x[c], out.n * sizeof(double));
            got += out.n;
        }
    }
    assert_int_equal(acq_despike_break(d, &out), AMB_OK);
    for (size_t c = 0; c < nch && out.n; c++)
        memcpy(o->y[c] + got, out.x[c], out.n * sizeof(double));
    got += out.n;
    assert_int_equal(got, n);
    acq_despike_stats st;
    acq_despike_stats_get(d, &st);
    o->nspike = st.nspike;
    o->nexam = st.nexam;
    o->nchunk = st.nchunk;
    for (size_t c = 0; c < nch; c++)
        o->count[c] = acq_despike_count(d, c);
    const acq_despike_event *ev = acq_despike_events(d, &o->nev);
    if (o->nev)
        memcpy(o->ev, ev, o->nev * sizeof *ev);
    acq_despike_free(d);
}

/* The stage against the reference on x (nch x n, segments split at cut[]); returns the
 * glitches found. */
static long long compare(double *const *x, size_t nch, size_t n, const size_t *cut,
                         size_t ncut, double thr, double fs, uint64_t seed, const char *what)
{
    static outcome A, B;
    memset(&A, 0, sizeof A);
    memset(&B, 0, sizeof B);
    for (size_t c = 0; c < nch; c++) {
        A.y[c] = malloc(n * sizeof(double));
        B.y[c] = malloc(n * sizeof(double));
        assert_non_null(A.y[c]);
        assert_non_null(B.y[c]);
        memcpy(A.y[c], x[c], n * sizeof(double));
    }
    for (size_t k = 0, f = 0; k <= ncut; k++) {
        size_t e = k < ncut ? cut[k] : n;
        ref_segment(A.y, nch, (long long)f, e - f, thr, fs, &A);
        f = e;
    }
    stage_run(x, nch, n, cut, ncut, thr, fs, seed, &B);
    for (size_t c = 0; c < nch; c++)
        for (size_t i = 0; i < n; i++)
            if (memcmp(&A.y[c][i], &B.y[c][i], sizeof(double)) != 0)
                fail_msg("%s: channel %zu sample %zu: %.17g, the plain algorithm %.17g", what,
                         c, i, B.y[c][i], A.y[c][i]);
    if (A.nspike != B.nspike || A.nexam != B.nexam || A.nchunk != B.nchunk)
        fail_msg("%s: %lld glitches, %lld of %lld chunks examined; the plain algorithm "
                 "%lld, %lld of %lld", what, B.nspike, B.nexam, B.nchunk, A.nspike, A.nexam,
                 A.nchunk);
    for (size_t c = 0; c < nch; c++)
        assert_int_equal(A.count[c], B.count[c]);
    assert_int_equal(A.nev, B.nev);
    for (size_t e = 0; e < A.nev; e++) {
        assert_memory_equal(&A.ev[e].t, &B.ev[e].t, sizeof(double));
        assert_memory_equal(&A.ev[e].size, &B.ev[e].size, sizeof(double));
        assert_int_equal(A.ev[e].chan, B.ev[e].chan);
    }
    for (size_t c = 0; c < nch; c++) {
        free(A.y[c]);
        free(B.y[c]);
    }
    return A.nspike;
}

/* ---- seeded signals ---- */

static double sig[3][LMAX];

/* A seeded record of kind 0..6 into sig (nch x n), spikes put in: 0 noise and orders,
 * 1 in 10 nm steps, 2 float32, 3 a resonance swept, 4 a step and a kink, 5 NaN, inf,
 * -0 and a dead stretch, 6 scaled to subnormal or huge values. */
static void make(uint64_t seed, int kind, size_t nch, size_t n, const size_t *cut,
                 size_t ncut)
{
    rng r = { seed * 0x9E3779B97F4A7C15ull + 7 };
    static const double spr[] = { 24, 37.3, 50, 125, 500 };
    double P = spr[(int)(urand(&r) * 5)], A = 10e-6 + 490e-6 * urand(&r);
    double sd = urand(&r) < 0.2 ? 0 : 0.3e-6 + 2e-6 * urand(&r);
    for (size_t c = 0; c < nch; c++) {
        double off = 300e-6 * (2 * urand(&r) - 1), th = 2 * M_PI * urand(&r);
        size_t at = (size_t)(urand(&r) * (double)n);
        double H = (urand(&r) < 0.5 ? -1 : 1) * pow(10, -6.5 + 3.5 * urand(&r));
        for (size_t i = 0; i < n; i++) {
            double u = (double)i / (double)n, w = 2 * M_PI / P, amp = A;
            if (kind == 3) {                          /* a resonance swept, zeta 0.003 */
                double q = 0.6 + 0.8 * u;
                w *= q;
                amp = A * 0.02 / sqrt((1 - q * q) * (1 - q * q) + 3.6e-5 * q * q);
            }
            th += w;
            double v = off + amp * cos(th) + 0.2 * amp * cos(2 * th + 1) +
                       0.05 * amp * cos(3 * th + 2) + sd * grand(&r);
            if (kind == 4)                            /* a step, then a kink */
                v += (i >= at ? H : 0) + (i > n - at ? 1e-3 * H * (double)(i + at - n) : 0);
            if (kind == 1)
                v = 1e-8 * round(v / 1e-8);
            else if (kind == 2)
                v = (float)v;
            sig[c][i] = v;
        }
        if (kind == 5) {                              /* what a broken record holds */
            for (size_t i = 0; i < n; i++) {
                double u = urand(&r);
                if (u < 0.001)
                    sig[c][i] = NAN;
                else if (u < 0.002)
                    sig[c][i] = u < 0.0015 ? INFINITY : -0.0;
            }
            size_t z0 = (size_t)(urand(&r) * (double)n), z1 = z0 + 2000 < n ? z0 + 2000 : n;
            double fill = urand(&r) < 0.5 ? 0.0 : off;    /* a dead stretch */
            for (size_t i = z0; i < z1; i++)
                sig[c][i] = fill;
        }
        double g = 1;
        if (kind == 6) {                              /* extreme magnitudes */
            static const double G[] = { 1e-310, 1e-300, 1e295, 1e306 };
            g = G[(int)(urand(&r) * 4)];
            for (size_t i = 0; i < n; i++)
                sig[c][i] *= g;
        }
        /* spikes: anywhere, at a segment's chunk edges and starts, 3 to 100 sigmas */
        size_t nsp = (size_t)(urand(&r) * 30);
        for (size_t k = 0; k < nsp; k++) {
            size_t s0 = ncut && urand(&r) < 0.5 ? cut[(size_t)(urand(&r) * (double)ncut)] : 0;
            size_t i = s0 + (size_t)(urand(&r) * 12);
            double u = urand(&r);
            if (u < 0.4)
                i = (size_t)(urand(&r) * (double)n);
            else if (u < 0.8)
                i = s0 + ACQ_DESPIKE_CHUNK * (1 + (size_t)(urand(&r) * (double)(n / ACQ_DESPIKE_CHUNK))) +
                    (size_t)(urand(&r) * 19) - 9;
            if (i < n)
                sig[c][i] += (urand(&r) < 0.5 ? -1 : 1) * fmax(sd, 1e-8) * g * (3 + 97 * urand(&r));
        }
    }
}

static void test_seeded(void **state)
{
    (void)state;
    const int seeds = AMB_TEST_SANITIZED ? 25 : 200;
    long long found = 0;
    for (int kind = 0; kind < 7; kind++)
        for (int s = 1; s <= seeds; s++) {
            uint64_t seed = (uint64_t)(kind * 1000 + s);
            rng r = { seed * 31 + 5 };
            size_t nch = 1 + (size_t)(urand(&r) * 3), n = 40 + (size_t)(urand(&r) * (LMAX - 40));
            size_t cut[4], ncut = (size_t)(urand(&r) * 4);
            for (size_t k = 0; k < ncut; k++)    /* increasing, some segments short */
                cut[k] = (k ? cut[k - 1] : 0) + 1 + (size_t)(urand(&r) * (double)(n / 4));
            while (ncut && cut[ncut - 1] >= n)
                ncut--;
            double thr = urand(&r) < 0.5 ? ACQ_DESPIKE_SIGMA : 3 + 17 * urand(&r);
            make(seed, kind, nch, n, cut, ncut);
            double *x[CH] = { sig[0], sig[1], sig[2] };   /* the rest unused */
            char what[64];
            snprintf(what, sizeof what, "kind %d seed %d", kind, s);
            found += compare(x, nch, n, cut, ncut, thr, 5000.0, seed, what);
        }
    assert_true(found > 0);    /* the spikes were there to be found */
}

/* ---- the chunk screen on the threshold ---- */

/* The ordered test, as the scalar screen made it. */
static int ordered(const double *x, size_t m)
{
    double sum = 0, mx = 0;
    for (size_t j = 0; j < m; j++) {
        double v = fabs(ref_res(x + j));
        sum += v;
        mx = v > mx ? v : mx;
    }
    return mx > ACQ_DESPIKE_SCREEN * sum / (double)m;
}

/* Every form against the ordered test on x[0..m-1]. */
static void forms_agree(const double *x, size_t m)
{
    int want = ordered(x, m);
    for (int f = ACQ_DESPIKE_SCREEN_PLAIN; f <= ACQ_DESPIKE_SCREEN_AVX512; f++) {
        double mx;
        int got = acq_despike_screen_form(f, x, m, &mx);
        if (got >= 0 && got != want)
            fail_msg("screen form %d: %d, the ordered sum %d (m %zu)", f, got, want, m);
    }
    double mx;
    assert_int_equal(acq_despike_screen(x, m, &mx), want);
}

/* A spike at one sample, its height bisected to where max|r| = 5 mean|r| to the last
 * bit: the forms agree on both sides; and on random chunks of every length. */
static void test_screen_threshold(void **state)
{
    (void)state;
    static double buf[ACQ_DESPIKE_CHUNK + 8];
    int sides[2] = { 0, 0 };
    for (uint64_t seed = 1; seed <= 300; seed++) {
        rng r = { seed * 977 };
        size_t m = 32 + (size_t)(urand(&r) * (ACQ_DESPIKE_CHUNK - 32));
        for (size_t i = 0; i < m + 4; i++)
            buf[i] = grand(&r) * (seed % 3 ? 1.0 : 1e-6) + (seed % 5 ? 0 : 1e-8 * (double)i);
        double *x = buf + 2;
        size_t at = (size_t)(urand(&r) * (double)m);
        double base = x[at], lo = 0, hi = 1e3;
        forms_agree(x, m);
        for (int it = 0; it < 200 && lo < hi; it++) {
            double h = 0.5 * (lo + hi);
            if (h == lo || h == hi)
                break;
            x[at] = base + h * (seed % 3 ? 1.0 : 1e-6);
            int e = ordered(x, m);
            forms_agree(x, m);
            sides[e]++;
            if (e)
                hi = h;
            else
                lo = h;
        }
        x[at] = base + hi * (seed % 3 ? 1.0 : 1e-6);
        forms_agree(x, m);
        x[at] = base + lo * (seed % 3 ? 1.0 : 1e-6);
        forms_agree(x, m);
    }
    assert_true(sides[0] > 1000 && sides[1] > 1000);
}

/* ---- the ranges ---- */

static void test_range_forms(void **state)
{
    (void)state;
    static double x[300];
    static const double starts[] = { INFINITY, 0.0, -0.0, 1.0, -1.0 };
    rng r = { 12345 };
    for (int t = 0; t < 20000; t++) {
        size_t n = (size_t)(urand(&r) * (t < 10000 ? 40 : 300));
        double pz = urand(&r), pn = urand(&r) * 0.3;
        for (size_t i = 0; i < n; i++) {
            double u = urand(&r);
            x[i] = u < pz * 0.5 ? (urand(&r) < 0.5 ? 0.0 : -0.0)
                 : u < pz * 0.5 + pn ? NAN
                 : u < pz * 0.5 + pn + 0.02 ? (urand(&r) < 0.5 ? INFINITY : -INFINITY)
                 : (urand(&r) < pz ? 1 : -1) * urand(&r) * 10;
        }
        double lo0 = starts[(int)(urand(&r) * 5)], hi0 = -starts[(int)(urand(&r) * 5)];
        double plo = lo0, phi = hi0;
        acq_range_widen_form(ACQ_RANGE_PLAIN, x, n, &plo, &phi);
        for (int f = ACQ_RANGE_SSE2; f <= ACQ_RANGE_AVX2 + 1; f++) {
            double lo = lo0, hi = hi0;
            int rc = f <= ACQ_RANGE_AVX2 ? acq_range_widen_form(f, x, n, &lo, &hi)
                                          : (acq_range_widen(x, n, &lo, &hi), 0);
            if (rc < 0)
                continue;
            if (memcmp(&lo, &plo, sizeof lo) || memcmp(&hi, &phi, sizeof hi))
                fail_msg("range form %d, n %zu: [%g, %g], the plain loop [%g, %g]", f, n, lo,
                         hi, plo, phi);
        }
    }
}

/* ---- simulated logs (tests/cli/despike_exact.sh) ---- */

/* Samples in the log at path (a first pass over it). */
static size_t count_samples(const char *path)
{
    acq_source *s;
    amb_diag d;
    acq_block b;
    size_t n = 0;
    if (acq_source_open(path, &s, &d) != AMB_OK)
        fail_msg("%s: %s", path, d.what);
    acq_block_init(&b);
    while (acq_source_next(s, &b, &d) == AMB_OK)
        n += b.nsamp;
    acq_block_release(&b);
    acq_source_close(s);
    return n;
}

/* The length channels of one log, read whole, split where the reader has a gap. */
static void one_log(const char *path)
{
    const size_t total = count_samples(path);
    acq_source *s;
    amb_diag d;
    assert_int_equal(acq_source_open(path, &s, &d), AMB_OK);
    const acq_info *in = acq_source_info(s);
    int idx[CH];
    size_t nch = 0, n = 0, cut[64], ncut = 0;
    double *x[CH] = { NULL };
    for (size_t c = 0; c < in->nchan && nch < CH; c++)
        if (in->chan[c].quantity == ACQ_Q_LENGTH) {
            assert_non_null(x[nch] = malloc((total ? total : 1) * sizeof(double)));
            idx[nch++] = (int)c;
        }
    assert_true(nch > 0);
    acq_block b;
    acq_block_init(&b);
    for (; acq_source_next(s, &b, &d) == AMB_OK && n + b.nsamp <= total; n += b.nsamp) {
        if (n && (b.gap_before || b.first != (long long)n) && ncut < 64)
            cut[ncut++] = n;    /* a segment ends: the stage is given a break there */
        for (size_t c = 0; c < nch; c++)
            memcpy(x[c] + n, b.x + (size_t)idx[c] * b.stride, b.nsamp * sizeof(double));
    }
    assert_int_equal(n, total);
    long long g = compare(x, nch, n, cut, ncut, ACQ_DESPIKE_SIGMA, in->fs_hz, 99, path);
    print_message("%s: %zu samples x %zu channels, %lld glitches, the same\n", path, n, nch, g);
    for (size_t c = 0; c < nch; c++)
        free(x[c]);
    acq_block_release(&b);
    acq_source_close(s);
}

static void test_logs(void **state)
{
    (void)state;
    const char *env = getenv("AMBKIT_DESPIKE_LOGS");
    if (!env || !*env)
        skip();               /* tests/cli/despike_exact.sh sets it */
    char list[4096];
    snprintf(list, sizeof list, "%s", env);
    for (char *p = list, *e; *p; p = e) {    /* paths separated by blanks */
        e = p + strcspn(p, " ");
        if (*e)
            *e++ = 0;
        if (*p)
            one_log(p);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seeded),
        cmocka_unit_test(test_screen_threshold),
        cmocka_unit_test(test_range_forms),
        cmocka_unit_test(test_logs),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
