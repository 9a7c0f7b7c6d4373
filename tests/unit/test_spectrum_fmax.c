/* test_spectrum_fmax.c - spectra computed only up to the frequency a picture shows
 * (spectrum_params.fmax_hz, what `plot waterfall` and `plot fullspectrum` use since the
 * picture's FFT became 4 times longer with --pad 4): the bins returned are those of the
 * spectrum with all bins, bit for bit (one-sided and full, pad 1 and 4, several windows),
 * their count and first frequency as documented, and the picture drawn from them (colour
 * map and cascade, one-sided and full) is the picture drawn from all bins, pixel for pixel,
 * on a recording-like signal: a run-up 1X with a 2X, a sensor offset and noise. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "plot_test_util.h"
#include "plot_waterfall.h"
#include "spectrum.h"

#define FS 5000.0
#define NS 40000          /* 8 s */

static double xs[NS], ys[NS], ws[NS];

/* A run-up 150 -> 550 rad/s: 1X (40 um forward-ish ellipse), 2X (3 um), offsets (18, -27
 * um) and noise (0.5 um rms, a fixed sequence). */
static void signal(void)
{
    unsigned long long r = 12345;
    double th = 0;
    for (int i = 0; i < NS; i++) {
        double t = i / FS, w = 150 + 50 * t;
        th += w / FS;
        double nx = 0, ny = 0;
        for (int k = 0; k < 12; k++) {   /* sum of uniforms: near-Gaussian */
            r = r * 6364136223846793005ULL + 1442695040888963407ULL;
            nx += (double)(r >> 11) / 9007199254740992.0 - 0.5;
            r = r * 6364136223846793005ULL + 1442695040888963407ULL;
            ny += (double)(r >> 11) / 9007199254740992.0 - 0.5;
        }
        xs[i] = 18e-6 + 40e-6 * cos(th) + 3e-6 * cos(2 * th + 1) + 0.5e-6 * nx;
        ys[i] = -27e-6 + 30e-6 * sin(th + 0.2) + 3e-6 * sin(2 * th) + 0.5e-6 * ny;
        ws[i] = w;
    }
}

static void test_bins_identical(void **state)
{
    (void)state;
    signal();
    const spectrum_window win[] = { SPECTRUM_HANN, SPECTRUM_FLATTOP, SPECTRUM_RECT };
    for (int full = 0; full < 2; full++)
        for (unsigned pad = 1; pad <= 4; pad *= 4)
            for (int iw = 0; iw < 3; iw++) {
                spectrum_params pa = { 1024, 0.75, win[iw], full, pad, 0 }, pb = pa;
                pb.fmax_hz = 437.5;
                spectrum_map a, b;
                assert_int_equal(spectrum_compute_xy(&pa, FS, xs, full ? ys : NULL, ws, NS, 0, &a), AMB_OK);
                assert_int_equal(spectrum_compute_xy(&pb, FS, xs, full ? ys : NULL, ws, NS, 0, &b), AMB_OK);
                /* kmax = ceil(437.5 / df) + 1, df = 5000 / (1024 pad) */
                size_t km = (size_t)ceil(437.5 / (FS / (1024.0 * pad))) + 1;
                assert_int_equal(b.nbin, full ? 2 * km + 1 : km + 1);
                assert_int_equal(b.nframe, a.nframe);
                assert_true(b.df == a.df);
                assert_true(b.f0 == (full ? -(double)km * a.df : 0.0));
                size_t off = full ? a.nbin / 2 - km : 0;   /* b's bin 0 in a */
                size_t diff = 0;
                for (size_t f = 0; f < a.nframe; f++)
                    diff += memcmp(a.amp + f * a.nbin + off, b.amp + f * b.nbin,
                                   b.nbin * sizeof *b.amp) != 0;
                assert_int_equal(diff, 0);
                spectrum_map_release(&a);
                spectrum_map_release(&b);
            }
}

/* The picture of map m (style, full) into png. */
static void draw(const spectrum_map *m, int full, plot_wf_style style, const char *png)
{
    plot_waterfall_spec s;
    plot_waterfall_spec_init(&s);
    s.channel = full ? "A" : "xA";
    s.style = style;
    s.xmin = 150;
    s.xmax = 550;
    s.fmax = 437.5;
    s.fmin = full ? -437.5 : 0;
    s.f0 = m->f0;
    plot_waterfall *w = NULL;
    assert_int_equal(plot_waterfall_create(&s, NULL, &w), AMB_OK);
    for (size_t f = 0; f < m->nframe; f++)
        assert_int_equal(plot_waterfall_add(w, m->t[f], m->speed[f], m->amp + f * m->nbin, m->nbin,
                                            m->df), AMB_OK);
    assert_int_equal(plot_waterfall_finish(w, png, NULL), AMB_OK);
    plot_waterfall_free(w);
}

static void test_picture_unchanged(void **state)
{
    (void)state;
    signal();
    for (int full = 0; full < 2; full++)
        for (int style = 0; style < 2; style++) {
            spectrum_params pa = { 1024, 0.75, SPECTRUM_HANN, full, 4, 0 }, pb = pa;
            pb.fmax_hz = 437.5;
            spectrum_map a, b;
            assert_int_equal(spectrum_compute_xy(&pa, FS, xs, full ? ys : NULL, ws, NS, 0, &a), AMB_OK);
            assert_int_equal(spectrum_compute_xy(&pb, FS, xs, full ? ys : NULL, ws, NS, 0, &b), AMB_OK);
            char pn[2][600], name[64];
            for (int k = 0; k < 2; k++) {
                snprintf(name, sizeof name, "fmax_%d_%d_%s.png", full, style, k ? "fmax" : "all");
                draw(k ? &b : &a, full, (plot_wf_style)style, pt_path(pn[k], sizeof pn[k], name));
            }
            pt_image ia, ib;
            assert_int_equal(pt_read(pn[0], &ia), AMB_OK);
            assert_int_equal(pt_read(pn[1], &ib), AMB_OK);
            assert_int_equal(ia.w, ib.w);
            assert_int_equal(ia.h, ib.h);
            size_t differ = 0;
            for (size_t i = 0; i < (size_t)ia.w * (size_t)ia.h * 3; i++)
                differ += ia.rgb[i] != ib.rgb[i];
            if (differ)
                printf("  full %d style %d: %zu bytes differ\n", full, style, differ);
            assert_int_equal(differ, 0);
            pt_release(&ia);
            pt_release(&ib);
            spectrum_map_release(&a);
            spectrum_map_release(&b);
        }
}

static void test_bad(void **state)
{
    (void)state;
    spectrum_params p = { 1024, 0.5, SPECTRUM_HANN, 0, 1, -1 };
    spectrum *s = NULL;
    assert_int_equal(spectrum_create(&p, FS, &s), AMB_EINPUT);
    p.fmax_hz = NAN;
    assert_int_equal(spectrum_create(&p, FS, &s), AMB_EINPUT);
    p.fmax_hz = 1e9;   /* beyond Nyquist: all bins */
    assert_int_equal(spectrum_create(&p, FS, &s), AMB_OK);
    assert_int_equal(spectrum_nbin(s), 513);
    s = spectrum_free(s);
    p.full = 1;
    assert_int_equal(spectrum_create(&p, FS, &s), AMB_OK);
    assert_int_equal(spectrum_nbin(s), 1024);
    assert_true(spectrum_f0(s) == -512 * FS / 1024);
    spectrum_free(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_bins_identical),
        cmocka_unit_test(test_picture_unchanged),
        cmocka_unit_test(test_bad),
    };
    return cmocka_run_group_tests(tests, NULL, pt_dir_done);
}
