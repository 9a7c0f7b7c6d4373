/* test_spectrum_full.c - the full spectrum of z = x + i y and zero padding (spectrum.h).
 * References computed here from the signals' definitions, independently of spectrum.c:
 * a circle z = R e^{i w t} is one line of radius R at +f; x = A cos(w t), y = 0 is
 * (A/2) e^{i w t} + (A/2) e^{-i w t}; an ellipse x = Re{X e^{i w t}}, y = Re{Y e^{i w t}}
 * is F e^{i w t} + B e^{-i w t} with |F| = |X + iY|/2, |B| = |X - iY|/2 (expanding
 * Re{X e^{i w t}} = (X e^{i w t} + conj X e^{-i w t})/2). The padded scalloping loss is
 * the window's DTFT at the bin offset, evaluated here. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "spectrum.h"

/* x = Re{X e^{i 2 pi f t}}, y = Re{Y e^{i 2 pi f t}} */
static void ellipse(size_t n, double fs, double f, double complex X, double complex Y,
                    double *x, double *y)
{
    for (size_t i = 0; i < n; i++) {
        double complex e = cexp(I * 2 * M_PI * f * (double)i / fs);
        x[i] = creal(X * e);
        y[i] = creal(Y * e);
    }
}

/* One frame of nfft samples, a line on bin 32: check forward and backward amplitudes. */
static void one_frame(double complex X, double complex Y, double fwd, double bwd, double tol)
{
    const size_t N = 1024;
    const double fs = 1024, f = 32;   /* df = 1 Hz: f on a bin */
    double *x = malloc(N * sizeof *x), *y = malloc(N * sizeof *y);
    ellipse(N, fs, f, X, Y, x, y);
    spectrum_params p = { N, 0, SPECTRUM_HANN, 1, 1, 0 };
    spectrum_map m;
    assert_int_equal(spectrum_compute_xy(&p, fs, x, y, NULL, N, 0, &m), AMB_OK);
    assert_int_equal(m.nframe, 1);
    assert_int_equal(m.nbin, N);
    assert_true(fabs(m.f0 + fs / 2) < 1e-12);
    double a = spectrum_full_amp_at(m.amp, m.nbin, m.df, f);
    double b = spectrum_full_amp_at(m.amp, m.nbin, m.df, -f);
    assert_true(fabs(a - fwd) <= tol);
    assert_true(fabs(b - bwd) <= tol);
    /* the bins by hand: +f is bin N/2 + 32, -f bin N/2 - 32 */
    assert_true(fabs(m.amp[N / 2 + 32] - fwd) <= tol);
    assert_true(fabs(m.amp[N / 2 - 32] - bwd) <= tol);
    spectrum_map_release(&m);
    free(x);
    free(y);
}

/* Forward circle of radius R: R at +1X, 0 at -1X; backward circle the mirror; an x-only
 * line of amplitude A: A/2 at both. */
static void test_circles_and_line(void **state)
{
    (void)state;
    const double R = 3e-5;
    one_frame(R, -I * R, R, 0, 1e-12 * R);      /* x = R cos, y = R sin: forward */
    one_frame(R, I * R, 0, R, 1e-12 * R);       /* y = -R sin: backward */
    one_frame(2 * R, 0, R, R, 1e-12 * R);       /* x only, A = 2R */
    one_frame(0, 2 * R, R, R, 1e-12 * R);       /* y only */
}

/* An ellipse of general X, Y (a few fixed draws): |X + iY|/2 forward, |X - iY|/2
 * backward, to 1e-12 of the amplitude. */
static void test_ellipse(void **state)
{
    (void)state;
    const double complex XY[][2] = {
        { 1.0 + 0.3 * I, -0.2 - 0.9 * I }, { 0.4 - 1.1 * I, 0.7 + 0.1 * I },
        { -0.8 + 0.2 * I, -0.5 + 0.6 * I }, { 1e-5 * (2 + I), 1e-5 * (0.3 - 1.7 * I) },
    };
    for (size_t c = 0; c < sizeof XY / sizeof XY[0]; c++) {
        double complex X = XY[c][0], Y = XY[c][1];
        double s = cabs(X) + cabs(Y);
        one_frame(X, Y, cabs(X + I * Y) / 2, cabs(X - I * Y) / 2, 1e-12 * s);
    }
}

/* The Hann window's response at d bins, |W(d)| / W(0), in closed form: the periodic Hann
 * window is 1/2 - (e^{i 2 pi n/N} + e^{-i 2 pi n/N})/4, so W(d) = S(d)/2 - S(d - 1)/4 -
 * S(d + 1)/4 with the geometric sum S(u) = sum_n e^{-i 2 pi u n/N} =
 * (1 - e^{-i 2 pi u}) / (1 - e^{-i 2 pi u/N}) (S(0) = N), and W(0) = N/2. */
static double complex geo(size_t N, double u)
{
    if (fabs(u) < 1e-12)
        return (double)N;
    return (1 - cexp(-I * 2 * M_PI * u)) / (1 - cexp(-I * 2 * M_PI * u / (double)N));
}

static double hann_gain(size_t N, double d)
{
    return cabs(geo(N, d) / 2 - geo(N, d - 1) / 4 - geo(N, d + 1) / 4) / ((double)N / 2);
}

/* Zero padding: a sinusoid half a frame bin off reads A hann_gain(0.5) without padding
 * (-1.42 dB); with pad 4 the worst place is half a padded bin off, an eighth of a frame
 * bin, and it reads A hann_gain(0.125) (-0.09 dB); df is fs / (4 nfft). Real and full spectra alike (the full one of a
 * forward circle, which has no mirror line: to 1e-9). */
static void test_padding(void **state)
{
    (void)state;
    const size_t N = 512;
    const double fs = 512, A = 2.0;
    double *x = malloc(N * sizeof *x), *y = malloc(N * sizeof *y);
    for (unsigned pad = 1; pad <= 4; pad *= 4) {
        const double f = 40 + 0.5 / pad;   /* the worst place: half a padded bin off */
        ellipse(N, fs, f, A, -I * A, x, y);
        spectrum_params p = { N, 0, SPECTRUM_HANN, 0, pad, 0 };
        spectrum_map m;
        assert_int_equal(spectrum_compute(&p, fs, x, NULL, N, 0, &m), AMB_OK);
        assert_int_equal(m.nbin, pad * N / 2 + 1);
        assert_true(fabs(m.df - fs / (pad * N)) < 1e-12);
        double want = A * hann_gain(N, 0.5 / pad);
        /* the real line also carries its mirror at -f, 81 bins away (Hann leakage there
         * ~ 1/d^3 of A): 1e-5 A */
        assert_true(fabs(spectrum_amp_at(m.amp, m.nbin, m.df, f) - want) < 1e-5 * A);
        spectrum_map_release(&m);
        assert_int_equal(spectrum_compute_xy(&p, fs, x, y, NULL, N, 0, &m), AMB_OK);
        assert_true(fabs(spectrum_full_amp_at(m.amp, m.nbin, m.df, f) - want) < 1e-9 * A);
        assert_true(spectrum_full_amp_at(m.amp, m.nbin, m.df, -f) < 1e-3 * A);
        spectrum_map_release(&m);
    }
    assert_true(20 * log10(hann_gain(N, 0.125)) > -0.1);
    free(x);
    free(y);
}

/* A full spectrum needs y; bad padding is refused; range of spectrum_full_amp_at. */
static void test_params(void **state)
{
    (void)state;
    spectrum *s = NULL;
    spectrum_params p = { 256, 0.5, SPECTRUM_HANN, 1, 3, 0 };
    assert_int_equal(spectrum_create(&p, 1000, &s), AMB_EINPUT);
    p.pad = 32;
    assert_int_equal(spectrum_create(&p, 1000, &s), AMB_EINPUT);
    p.pad = 2;
    assert_int_equal(spectrum_create(&p, 1000, &s), AMB_OK);
    assert_int_equal(spectrum_nbin(s), 512);
    double x[4] = { 0 };
    assert_int_equal(spectrum_feed(s, x, NULL, 4, 0, 0), AMB_EINPUT);
    s = spectrum_free(s);
    double a[8] = { 1, 2, 3, 4, 5, 6, 7, 8 };   /* bins -4..3 at df 1 */
    assert_true(spectrum_full_amp_at(a, 8, 1.0, -4) == 2);
    assert_true(spectrum_full_amp_at(a, 8, 1.0, 0.2) == 6);
    assert_true(isnan(spectrum_full_amp_at(a, 8, 1.0, 3.5)));
    assert_true(isnan(spectrum_full_amp_at(a, 8, 1.0, -4.5)));
}

static void test_fault_injection(void **state)
{
    (void)state;
    const size_t n = 3000;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    ellipse(n, 1000, 50, 1, 0.5 * I, x, y);
    spectrum_params p = { 256, 0.5, SPECTRUM_HANN, 1, 2, 0 };
    int ok = 0;
    for (long f = 0; f < 40 && !ok; f++) {
        spectrum_map m;
        amb_alloc_fail_after(f);
        int rc = spectrum_compute_xy(&p, 1000, x, y, NULL, n, 0, &m);
        amb_alloc_fail_after(-1);
        assert_true(rc == AMB_OK || rc == AMB_ENOMEM);
        ok = rc == AMB_OK;
        spectrum_map_release(&m);
    }
    assert_true(ok);
    free(x);
    free(y);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_circles_and_line),
        cmocka_unit_test(test_ellipse),
        cmocka_unit_test(test_padding),
        cmocka_unit_test(test_params),
        cmocka_unit_test(test_fault_injection),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
