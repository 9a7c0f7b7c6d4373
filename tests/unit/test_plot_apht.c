/* test_plot_apht.c - the APHT trend: a 1X amplitude rising linearly from 10 to 50 um
 * over 10 s at a constant phase lead of 45 deg (and a second channel at -120 deg) is
 * drawn where the axes say: the curve's pixel row in the column of t = 5 s, measured on
 * the PNG and read through the tick labels' own positions, is 30 um, and the phase rows
 * are 45 and -120 deg; against speed the x axis is in rpm; layout at several sizes and
 * fonts; CSV; bad input; allocation failures. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "plot_test_util.h"
#include "plot_apht.h"
#include "plot_units.h"

#define N 200

static double t[N], a1[N], p1[N], a2[N], p2[N];

static void make(void)
{
    for (int i = 0; i < N; i++) {
        t[i] = 10.0 * i / (N - 1);
        a1[i] = (10 + 4 * t[i]) * 1e-6;
        p1[i] = 45 / PLOT_DEG_PER_RAD;
        a2[i] = 20e-6;
        p2[i] = -120 / PLOT_DEG_PER_RAD;
    }
}

/* The value at pixel row y of panel `panel`'s y axis, from two of its numeric tick labels
 * (their centres are at their values). */
static double y_value(const plot_fig *f, int panel, double y)
{
    size_t nb;
    const plot_box *b = plot_fig_boxes(f, &nb);
    double v[32], c[32];
    int k = 0;
    const plot_box *area = pt_box(f, PLOT_BOX_AREA, (size_t)panel);
    for (size_t i = 0; i < nb && k < 32; i++) {
        if (b[i].kind != PLOT_BOX_TICK || b[i].panel != panel || b[i].b.x + b[i].b.w > area->b.x + 1)
            continue;   /* y tick labels only: left of the area */
        char s[64];
        snprintf(s, sizeof s, "%s", b[i].text);
        /* typographic minus (U+2212) to '-' */
        char *m = strstr(s, "\u2212");
        if (m) {
            *m = '-';
            memmove(m + 1, m + 3, strlen(m + 3) + 1);
        }
        char *e;
        double x = strtod(s, &e);
        if (e == s)
            continue;
        v[k] = x;
        c[k] = b[i].b.y + b[i].b.h / 2;
        k++;
    }
    assert_true(k >= 4);
    /* two inner labels: the outermost may be nudged to stay inside the figure */
    v[0] = v[1];
    c[0] = c[1];
    v[1] = v[k - 2];
    c[1] = c[k - 2];
    return v[0] + (y - c[0]) / (c[1] - c[0]) * (v[1] - v[0]);
}

/* Mean pixel row of colour col in column x between rows y0 and y1. */
static double row_of(const pt_image *im, int x, double y0, double y1, plot_rgb col)
{
    double s = 0, n = 0;
    for (int y = (int)y0; y < (int)y1; y++)
        if (pt_cdist(pt_px(im, x, y), col) <= 30) {
            s += y + 0.5;
            n++;
        }
    return n > 0 ? s / n : NAN;
}

static void test_values_where_the_axes_say(void **state)
{
    (void)state;
    make();
    plot_apht_series s[2] = { { "xA", N, a1, p1 }, { "yA", N, a2, p2 } };
    plot_apht_data d = { 2, s, N, t, 0, 1, 0 };
    plot_fig *f = NULL;
    char png[600];
    assert_true(plot_fig_create(NULL, &f) >= 0);
    assert_int_equal(plot_apht_draw(f, &d, NULL), AMB_OK);
    assert_int_equal(pt_layout_violations(f), 0);
    assert_int_equal(plot_fig_write_png(f, pt_path(png, sizeof png, "apht.png")), AMB_OK);
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    const plot_box *top = pt_box(f, PLOT_BOX_AREA, 0), *bot = pt_box(f, PLOT_BOX_AREA, 1);
    /* t = 5 s: the x axis spans the data (0 to 10 s), the column at the middle */
    int x = (int)floor(top->b.x + top->b.w / 2);
    double ya = row_of(&im, x, top->b.y, top->b.y + top->b.h, plot_palette_series(0));
    double amp = y_value(f, 0, ya);
    double yp1 = row_of(&im, x, bot->b.y, bot->b.y + bot->b.h, plot_palette_series(0));
    double yp2 = row_of(&im, x, bot->b.y, bot->b.y + bot->b.h, plot_palette_series(1));
    double ph1 = y_value(f, 1, yp1), ph2 = y_value(f, 1, yp2);
    printf("  at t = 5 s: amplitude %.2f um (30), phases %.1f (45) and %.1f (-120) deg\n", amp,
           ph1, ph2);
    assert_true(fabs(amp - 30) < 0.6);
    assert_true(fabs(ph1 - 45) < 2.5);
    assert_true(fabs(ph2 + 120) < 2.5);
    pt_release(&im);
    /* the axis says time */
    size_t nb;
    const plot_box *b = plot_fig_boxes(f, &nb);
    int time_title = 0;
    for (size_t i = 0; i < nb; i++)
        time_title |= b[i].kind == PLOT_BOX_AXIS_TITLE && strstr(b[i].text, "Time [s]") != NULL;
    assert_true(time_title);
    plot_fig_free(f);
}

static void test_sizes_fonts_speed(void **state)
{
    (void)state;
    make();
    static double w[N];
    for (int i = 0; i < N; i++)
        w[i] = 200 + 2 * i;
    plot_apht_series s[2] = { { "xA", N, a1, p1 }, { "yA", N, a2, p2 } };
    const int sz[][2] = { { 1200, 900 }, { 640, 480 }, { 1600, 500 }, { 500, 900 } };
    for (int k = 0; k < 4; k++)
        for (int font = 0; font < 2; font++) {
            plot_opts o;
            plot_opts_init(&o);
            o.width = sz[k][0];
            o.height = sz[k][1];
            o.font = font ? "" : NULL;
            plot_apht_data d = { 2, s, N, w, 1, 2, font };
            plot_fig *f = NULL;
            assert_true(plot_fig_create(&o, &f) >= 0);
            assert_int_equal(plot_apht_draw(f, &d, &o), AMB_OK);
            int bad = pt_layout_violations(f);
            if (bad)
                printf("  %dx%d font %d: %d layout problems\n", sz[k][0], sz[k][1], font, bad);
            assert_int_equal(bad, 0);
            size_t nb;
            const plot_box *b = plot_fig_boxes(f, &nb);
            int rpm = 0;
            for (size_t i = 0; i < nb; i++)
                rpm |= b[i].kind == PLOT_BOX_AXIS_TITLE && strstr(b[i].text, "rpm") != NULL;
            assert_true(rpm);
            plot_fig_free(f);
        }
    /* CSV: a header and one row per point and series, the phase as drawn */
    char png[600], csv[700];
    pt_path(png, sizeof png, "apht_w.png");
    snprintf(csv, sizeof csv, "%s.csv", png);
    plot_apht_data d = { 2, s, N, w, 1, 1, 0 };
    assert_true(plot_apht_write(&d, NULL, png, csv) >= 0);
    assert_int_equal(pt_lines(csv), 1 + 2 * N);
}

static int draw(plot_fig *f, const void *d)
{
    return plot_apht_draw(f, d, NULL);
}

static void test_bad_and_faults(void **state)
{
    (void)state;
    make();
    plot_apht_series s = { "xA", N, a1, p1 };
    plot_apht_data d0 = { 0, &s, N, t, 0, 1, 0 }, d1 = { 1, &s, N, t, 0, 0, 0 },
                   d2 = { 1, &s, N - 1, t, 0, 1, 0 };
    plot_fig *f = NULL;
    assert_true(plot_fig_create(NULL, &f) >= 0);
    assert_int_equal(plot_apht_draw(f, &d0, NULL), AMB_EINPUT);
    assert_int_equal(plot_apht_draw(f, &d1, NULL), AMB_EINPUT);
    assert_int_equal(plot_apht_draw(f, &d2, NULL), AMB_EINPUT);
    plot_fig_free(f);
    plot_apht_data d = { 1, &s, N, t, 0, 1, 0 };
    pt_alloc_faults(draw, &d);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values_where_the_axes_say),
        cmocka_unit_test(test_sizes_fonts_speed),
        cmocka_unit_test(test_bad_and_faults),
    };
    return cmocka_run_group_tests(tests, NULL, pt_dir_done);
}
