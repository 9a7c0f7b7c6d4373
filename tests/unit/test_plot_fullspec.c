/* test_plot_fullspec.c - one full spectrum: a forward line of 50 um at +40 Hz and a
 * backward one of 10 um at -40 Hz (the spectrum is made here: two bins on a floor)
 * land on the decoded PNG where the axes put them: the frequency axis runs linearly over
 * the data area from -fmax to fmax, the amplitude axis from 0 at the bottom to 1.15 times
 * the largest amplitude; the order lines 1X and -1X are labelled; layout is tidy at
 * several sizes and with both fonts; bad input. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "plot_test_util.h"
#include "plot_fullspec.h"
#include "plot_palette.h"
#include "plot_units.h"

#define NB 1024           /* bins -512 .. 511 Hz */

static double amp[NB];

static plot_fullspec_data make(void)
{
    for (int j = 0; j < NB; j++)
        amp[j] = 1e-9;
    amp[512 + 40] = 50e-6;
    amp[512 - 40] = 10e-6;
    plot_fullspec_data d = { "A", NB, amp, -512, 1, 100, 40 / PLOT_HZ_PER_RAD_S, 3.0, 2, { 1, 2 } };
    return d;
}

/* The column and the top row of the series colour's highest pixel in columns [x0, x1). */
static void peak(const pt_image *im, const canvas_box *a, int x0, int x1, double *px, double *py)
{
    plot_rgb c = plot_palette_series(0);
    double best = 1e9, bx = -1;
    for (int x = x0; x < x1; x++)
        for (int y = (int)a->y + 1; y < (int)(a->y + a->h) - 1; y++)
            if (pt_cdist(pt_px(im, x, y), c) <= 40) {
                if (y < best) {
                    best = y;
                    bx = x + 0.5;
                }
                break;
            }
    *px = bx;
    *py = best;
}

static void draw_and_check(int w, int h, int hershey)
{
    plot_fullspec_data d = make();
    plot_opts o;
    plot_opts_init(&o);
    o.width = w;
    o.height = h;
    if (hershey)
        o.font = "";
    char png[600];
    snprintf(png, sizeof png, "%s/fullspec-%dx%d-%d.png", pt_dir(), w, h, hershey);
    plot_fig *f = NULL;
    assert_true(plot_fig_create(&o, &f) >= 0);
    assert_int_equal(plot_fullspec_draw(f, &d, &o), AMB_OK);
    assert_int_equal(plot_fig_write_png(f, png), AMB_OK);
    assert_int_equal(pt_layout_violations(f), 0);
    const canvas_box a = pt_box(f, PLOT_BOX_AREA, 0)->b;
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    double xf = a.x + (40.0 + 100) / 200 * a.w, xb = a.x + (-40.0 + 100) / 200 * a.w;
    double y0 = a.y + a.h, yf = y0 - 50.0 / (1.15 * 50) * a.h, yb = y0 - 10.0 / (1.15 * 50) * a.h;
    double px, py;
    peak(&im, &a, (int)(a.x + a.w / 2 + 2), (int)(a.x + a.w), &px, &py);   /* forward half */
    printf("  %dx%d: forward peak at (%.1f, %.1f) px, expected (%.1f, %.1f)\n", w, h, px, py, xf, yf);
    assert_true(fabs(px - xf) <= 1.5 && fabs(py - yf) <= 2.5);
    peak(&im, &a, (int)a.x + 1, (int)(a.x + a.w / 2 - 2), &px, &py);       /* backward half */
    printf("  %dx%d: backward peak at (%.1f, %.1f) px, expected (%.1f, %.1f)\n", w, h, px, py, xb, yb);
    assert_true(fabs(px - xb) <= 1.5 && fabs(py - yb) <= 2.5);
    /* the labels of the order lines: 1X right of 0 Hz, −1X left of it */
    int n1 = 0, nm1 = 0;
    size_t nb;
    const plot_box *b = plot_fig_boxes(f, &nb);
    for (size_t i = 0; i < nb; i++) {
        if (b[i].kind != PLOT_BOX_NOTE)
            continue;
        double cx = b[i].b.x + b[i].b.w / 2;
        if (!strcmp(b[i].text, "1X") && fabs(cx - xf) < a.w * 0.05)
            n1++;
        if ((!strcmp(b[i].text, "\u22121X") || !strcmp(b[i].text, "-1X")) && fabs(cx - xb) < a.w * 0.05)
            nm1++;
    }
    assert_int_equal(n1, 1);
    assert_int_equal(nm1, 1);
    pt_release(&im);
    plot_fig_free(f);
}

static void test_peaks(void **state)
{
    (void)state;
    draw_and_check(1200, 900, 0);
    draw_and_check(640, 400, 0);
    draw_and_check(1600, 600, 1);
}

static void test_csv_and_bad(void **state)
{
    (void)state;
    plot_fullspec_data d = make();
    char png[600], csv[600];
    pt_path(png, sizeof png, "fullspec.png");
    pt_path(csv, sizeof csv, "fullspec.csv");
    assert_int_equal(plot_fullspec_write(&d, NULL, png, csv), AMB_OK);
    assert_int_equal(pt_lines(csv), 2 + 201);   /* comment, header, -100..100 Hz */
    d.df = 0;
    assert_int_equal(plot_fullspec_write(&d, NULL, png, NULL), AMB_EINPUT);
    d = make();
    d.fmax = 0;
    assert_int_equal(plot_fullspec_write(&d, NULL, png, NULL), AMB_EINPUT);
    d = make();
    d.speed = NAN;   /* no order lines, still a picture */
    assert_int_equal(plot_fullspec_write(&d, NULL, png, NULL), AMB_OK);
    d = make();
    int ok = 0;
    for (long k = 0; k < 200 && !ok; k++) {
        amb_alloc_fail_after(k);
        int rc = plot_fullspec_write(&d, NULL, png, NULL);
        amb_alloc_fail_after(-1);
        assert_true(rc == AMB_OK || rc == AMB_ENOMEM);
        ok = rc == AMB_OK;
    }
    assert_true(ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_peaks),
        cmocka_unit_test(test_csv_and_bad),
    };
    return cmocka_run_group_tests(tests, NULL, pt_dir_done);
}
