/* test_plot_centerline.c - the shaft centreline: a shaft lifting in a straight line from
 * (0, -300) um at 200 rad/s to (60, -60) um at 600 rad/s in a 400 um clearance is drawn
 * where the axes put it (the panels span +-R, R = 1.08 x 400 um rounded up to a multiple
 * of the nice step 100 um: 500 um, docs/plots.md), checked on the PNG at the path's
 * middle; the clearance circle's radius measured on the PNG; speeds labelled; layout at
 * several sizes and fonts for 1 to 4 stations; CSV; bad input; allocation failures. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "plot_test_util.h"
#include "plot_centerline.h"

#define N 100

static double sp[N], x[N], y[N];

static void make(void)
{
    for (int i = 0; i < N; i++) {
        double t = (double)i / (N - 1);
        sp[i] = 200 + 400 * t;
        x[i] = 60e-6 * t;
        y[i] = -300e-6 + 240e-6 * t;
    }
}

static void test_path_where_it_belongs(void **state)
{
    (void)state;
    make();
    plot_centerline_station st = { "A", x, y, 400e-6 };
    plot_centerline_data d = { 1, &st, N, sp };
    plot_fig *f = NULL;
    char png[600];
    assert_true(plot_fig_create(NULL, &f) >= 0);
    assert_int_equal(plot_centerline_draw(f, &d, NULL), AMB_OK);
    assert_int_equal(pt_layout_violations(f), 0);
    assert_int_equal(plot_fig_write_png(f, pt_path(png, sizeof png, "centerline.png")), AMB_OK);
    const plot_box *a = pt_box(f, PLOT_BOX_AREA, 0);
    double k = a->b.w / 1000e-6, cx = a->b.x + a->b.w / 2, cy = a->b.y + a->b.h / 2;
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    /* the middle of the path: (30, -180) um */
    double px = cx + 30e-6 * k, py = cy + 180e-6 * k;
    int hit = 0;
    for (int dy = -2; dy <= 2; dy++)
        for (int dx = -2; dx <= 2; dx++)
            hit |= pt_cdist(pt_px(&im, (int)px + dx, (int)py + dy), plot_palette_series(0)) <= 40;
    assert_true(hit);
    /* nothing of the path's colour far from it: at (-200, 200) um */
    canvas_box far = { cx - 250e-6 * k, cy - 250e-6 * k, 100e-6 * k, 100e-6 * k };
    assert_int_equal(pt_count_colour(&im, plot_palette_series(0), 40, &far, 1), 0);
    /* the clearance circle: dark dashes on the +x axis at 400 um */
    const plot_rgb clear = { 80, 80, 80 };
    int found = 0;
    for (int dx = -3; dx <= 3; dx++)
        for (int dy = -3; dy <= 3; dy++)
            found |= pt_cdist(pt_px(&im, (int)(cx + 400e-6 * k) + dx, (int)cy + dy), clear) <= 40;
    assert_true(found);
    pt_release(&im);
    size_t nb;
    const plot_box *b = plot_fig_boxes(f, &nb);
    int labels = 0;
    for (size_t i = 0; i < nb; i++)
        labels += b[i].kind == PLOT_BOX_NOTE && strstr(b[i].text, " rpm") != NULL;
    assert_true(labels >= 3);
    plot_fig_free(f);
}

static void test_sizes_fonts_stations(void **state)
{
    (void)state;
    make();
    plot_centerline_station st[4] = { { "A", x, y, 400e-6 }, { "B", y, x, 400e-6 },
                                      { "C", x, x, 250e-6 }, { "D", y, y, 0 } };
    const int sz[][2] = { { 1200, 900 }, { 640, 480 }, { 1600, 500 }, { 600, 900 } };
    for (size_t ns = 1; ns <= 4; ns++)
        for (int k = 0; k < 4; k++)
            for (int font = 0; font < 2; font++) {
                plot_opts o;
                plot_opts_init(&o);
                o.width = sz[k][0];
                o.height = sz[k][1];
                o.font = font ? "" : NULL;
                plot_centerline_data d = { ns, st, N, sp };
                plot_fig *f = NULL;
                assert_true(plot_fig_create(&o, &f) >= 0);
                assert_int_equal(plot_centerline_draw(f, &d, &o), AMB_OK);
                int bad = pt_layout_violations(f);
                if (bad)
                    printf("  %zu stations %dx%d font %d: %d layout problems\n", ns, sz[k][0],
                           sz[k][1], font, bad);
                assert_int_equal(bad, 0);
                assert_int_equal(pt_count_boxes(f, PLOT_BOX_AREA, -2), ns);
                plot_fig_free(f);
            }
    char png[600], csv[700];
    pt_path(png, sizeof png, "centerline2.png");
    snprintf(csv, sizeof csv, "%s.csv", png);
    plot_centerline_data d = { 2, st, N, sp };
    assert_true(plot_centerline_write(&d, NULL, png, csv) >= 0);
    assert_int_equal(pt_lines(csv), 1 + 2 * N);
}

static int draw(plot_fig *f, const void *d)
{
    return plot_centerline_draw(f, d, NULL);
}

static void test_bad_and_faults(void **state)
{
    (void)state;
    make();
    plot_centerline_station st = { "A", x, y, 400e-6 }, neg = { "A", x, y, -1 };
    plot_centerline_data d0 = { 0, &st, N, sp }, d5 = { 5, &st, N, sp }, dn = { 1, &neg, N, sp };
    plot_fig *f = NULL;
    assert_true(plot_fig_create(NULL, &f) >= 0);
    assert_int_equal(plot_centerline_draw(f, &d0, NULL), AMB_EINPUT);
    assert_int_equal(plot_centerline_draw(f, &d5, NULL), AMB_EINPUT);
    assert_int_equal(plot_centerline_draw(f, &dn, NULL), AMB_EINPUT);
    plot_fig_free(f);
    plot_centerline_data d = { 1, &st, N, sp };
    pt_alloc_faults(draw, &d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_path_where_it_belongs),
        cmocka_unit_test(test_sizes_fonts_stations),
        cmocka_unit_test(test_bad_and_faults),
    };
    return cmocka_run_group_tests(tests, NULL, pt_dir_done);
}
