/* test_spectrum.c - STFT amplitudes, timing, streaming equivalence, windows.
 * References: sinusoids of known amplitude; the window's scalloping loss at half a bin
 * computed here from its definition (DTFT of the window), independently of spectrum.c. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "spectrum.h"

static double *sine(size_t n, double fs, double f, double A, double dc, double ph)
{
    double *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++)
        x[i] = dc + A * cos(2 * M_PI * f * (double)i / fs + ph);
    return x;
}

/* |sum w(n) e^{-i 2 pi d n / N}| / sum w(n): the response of the window at d bins. */
static double window_gain(const double *a, size_t N, double d)
{
    double re = 0, im = 0, s = 0;
    for (size_t n = 0; n < N; n++) {
        double x = 2 * M_PI * (double)n / (double)N, w = 0;
        for (int k = 0; k < 5; k++)
            w += (k % 2 ? -a[k] : a[k]) * cos(k * x);
        re += w * cos(2 * M_PI * d * (double)n / (double)N);
        im -= w * sin(2 * M_PI * d * (double)n / (double)N);
        s += w;
    }
    return hypot(re, im) / s;
}

/* A sinusoid on a bin reads its amplitude (to rounding, 1e-9); the DC bin reads the
 * offset. Half a bin off, a sinusoid reads A times the window's gain at d = 0.5. */
static void test_amplitude(void **state)
{
    (void)state;
    const double fs = 1024.0, A = 3e-5, dc = 1e-5;
    const size_t N = 1024;
    const double hann[5] = { 0.5, 0.5, 0, 0, 0 };
    const double flat[5] = { 0.21557895, 0.41663158, 0.277263158, 0.083578947, 0.006947368 };
    struct { spectrum_window w; const double *a; } cases[2] = {
        { SPECTRUM_HANN, hann }, { SPECTRUM_FLATTOP, flat } };
    for (int c = 0; c < 2; c++) {
        for (int half = 0; half < 2; half++) {
            double f = 100.0 + 0.5 * half;               /* df = 1 Hz */
            double *x = sine(N, fs, f, A, dc, 0.4);
            spectrum_params p = { N, 0.0, cases[c].w, 0, 1, 0 };
            spectrum_map m;
            assert_int_equal(spectrum_compute(&p, fs, x, NULL, N, 0.0, &m), AMB_OK);
            assert_int_equal(m.nframe, 1);
            assert_int_equal(m.nbin, N / 2 + 1);
            assert_true(fabs(m.df - 1.0) < 1e-15);
            double want = A * (half ? window_gain(cases[c].a, N, 0.5) : 1.0);
            double got = spectrum_amp_at(m.amp, m.nbin, m.df, f);
            /* on a bin exact; half a bin off, the image at -f and the DC leak in through
             * side lobes 100-200 bins away (measured 3e-8 Hann, 3e-6 flat top) */
            assert_true(fabs(got / want - 1) < (half ? 1e-5 : 1e-9));
            if (!half)
                assert_true(fabs(m.amp[0] / dc - 1) < 1e-9);
            spectrum_map_release(&m);
            free(x);
        }
    }
    /* Hann loses 1.42 dB at half a bin, the flat top < 0.02 dB (their design values) */
    assert_true(fabs(20 * log10(window_gain(hann, N, 0.5)) + 1.42) < 0.01);
    assert_true(fabs(20 * log10(window_gain(flat, N, 0.5))) < 0.02);
}

/* Frames: hop = nfft (1 - overlap); frame f covers samples f hop .. f hop + nfft - 1 and
 * is timed at its centre; the frame speed is the mean of the speeds given. */
static void test_frames_and_speed(void **state)
{
    (void)state;
    const double fs = 2000.0, t0 = 3.0;
    const size_t n = 10000;
    double *x = sine(n, fs, 50.0, 1.0, 0.0, 0.0), *w = malloc(n * sizeof *w);
    for (size_t i = 0; i < n; i++)
        w[i] = 100.0 + 0.01 * (double)i;                 /* rad/s, linear */
    spectrum_params p = { 256, 0.5, SPECTRUM_HANN, 0, 1, 0 };
    spectrum_map m;
    assert_int_equal(spectrum_compute(&p, fs, x, w, n, t0, &m), AMB_OK);
    assert_int_equal(m.nframe, 1 + (n - 256) / 128);
    for (size_t f = 0; f < m.nframe; f++) {
        double tc = t0 + ((double)(f * 128) + 127.5) / fs;
        assert_true(fabs(m.t[f] - tc) < 1e-12);
        assert_true(fabs(m.speed[f] - (100.0 + 0.01 * ((double)(f * 128) + 127.5))) < 1e-9);
    }
    spectrum_map_release(&m);
    assert_int_equal(spectrum_compute(&p, fs, x, NULL, 100, t0, &m), AMB_OK);
    assert_int_equal(m.nframe, 0);                        /* shorter than a frame */
    spectrum_map_release(&m);
    assert_int_equal(spectrum_compute(&p, fs, x, NULL, n, t0, &m), AMB_OK);
    assert_true(isnan(m.speed[0]));
    spectrum_map_release(&m);
    free(x);
    free(w);
}

/* Streaming in blocks of any size gives the same frames, bit for bit, as the whole
 * array at once; a gap in the sample numbers restarts the framing. */
static void test_streaming(void **state)
{
    (void)state;
    const double fs = 5000.0;
    const size_t n = 40000;
    double *x = sine(n, fs, 333.3, 2.0, 0.1, 1.0);
    spectrum_params p = { 1024, 0.75, SPECTRUM_BLACKMAN_HARRIS, 0, 1, 0 };
    spectrum_map m;
    assert_int_equal(spectrum_compute(&p, fs, x, NULL, n, 0.0, &m), AMB_OK);
    spectrum *s = NULL;
    assert_int_equal(spectrum_create(&p, fs, &s), AMB_OK);
    double *amp = malloc(spectrum_nbin(s) * sizeof *amp);
    uint64_t seed = 99;
    size_t i = 0, f = 0;
    while (i < n) {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        size_t b = 1 + (size_t)((seed >> 33) % 3000);
        if (b > n - i)
            b = n - i;
        assert_int_equal(spectrum_feed(s, x + i, NULL, b, (long long)i, (double)i / fs),
                         AMB_OK);
        i += b;
        double t, w;
        while (spectrum_next(s, amp, &t, &w) == AMB_OK) {
            assert_true(f < m.nframe);
            assert_memory_equal(amp, m.amp + f * m.nbin, m.nbin * sizeof *amp);
            assert_true(t == m.t[f]);
            f++;
        }
    }
    assert_int_equal(f, m.nframe);
    /* a gap: 500 samples missing; the next frame starts at the first sample after it */
    double t, w;
    assert_int_equal(spectrum_feed(s, x, NULL, 1000, (long long)n + 500, 8.1), AMB_OK);
    assert_int_equal(spectrum_next(s, amp, &t, &w), AMB_EOF);
    assert_int_equal(spectrum_feed(s, x + 1000, NULL, 24, (long long)n + 1500, 8.3), AMB_OK);
    assert_int_equal(spectrum_next(s, amp, &t, &w), AMB_OK);
    assert_true(fabs(t - ((double)n + 500 + 511.5) / fs) < 1e-12);
    s = spectrum_free(s);
    free(amp);
    spectrum_map_release(&m);
    free(x);
}

static void test_params(void **state)
{
    (void)state;
    spectrum_window w;
    assert_int_equal(spectrum_window_parse("hann", &w), AMB_OK);
    assert_int_equal(w, SPECTRUM_HANN);
    assert_int_equal(spectrum_window_parse("kaiser", &w), AMB_EINPUT);
    assert_string_equal(spectrum_window_name(SPECTRUM_FLATTOP), "flattop");
    assert_null(spectrum_window_name((spectrum_window)99));
    spectrum *s = NULL;
    spectrum_params p = { 1000, 0.5, SPECTRUM_HANN, 0, 1, 0 };    /* not a power of two */
    assert_int_equal(spectrum_create(&p, 1000, &s), AMB_EINPUT);
    p.nfft = 1024;
    p.overlap = 0.99;
    assert_int_equal(spectrum_create(&p, 1000, &s), AMB_EINPUT);
    p.overlap = 0.5;
    assert_int_equal(spectrum_create(&p, 0, &s), AMB_EINPUT);
    p.nfft = 0;                                           /* default 4096 */
    assert_int_equal(spectrum_create(&p, 1000, &s), AMB_OK);
    assert_int_equal(spectrum_nbin(s), 2049);
    s = spectrum_free(s);
    double a[3] = { 1, 5, 2 };
    assert_true(spectrum_amp_at(a, 3, 10.0, 12.0) == 5);
    assert_true(isnan(spectrum_amp_at(a, 3, 10.0, 25.0)));
}

static void test_fault_injection(void **state)
{
    (void)state;
    double *x = sine(5000, 1000, 10, 1, 0, 0);
    spectrum_params p = { 512, 0.5, SPECTRUM_HANN, 0, 1, 0 };
    int ok = 0;
    for (long f = 0; f < 30 && !ok; f++) {
        spectrum_map m;
        amb_alloc_fail_after(f);
        int rc = spectrum_compute(&p, 1000, x, NULL, 5000, 0, &m);
        amb_alloc_fail_after(-1);
        assert_true(rc == AMB_OK || rc == AMB_ENOMEM);
        ok = rc == AMB_OK;
        spectrum_map_release(&m);
    }
    assert_true(ok);
    free(x);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_amplitude),
        cmocka_unit_test(test_frames_and_speed),
        cmocka_unit_test(test_streaming),
        cmocka_unit_test(test_params),
        cmocka_unit_test(test_fault_injection),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
