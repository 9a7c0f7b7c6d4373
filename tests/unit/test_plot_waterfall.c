/* test_plot_waterfall.c - the streamed waterfall: a 1X ridge lands on the pixel row of
 * f = speed / 2 pi in every column (read back from the PNG through the viridis table),
 * at constant speed on a time axis too; memory does not grow with the number of
 * spectra; dropped spectra are counted; the cascade keeps a bounded set of lines and
 * labels its order lines above its frame; layout is tidy for awkward data; bad input and
 * allocation failures. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "plot_test_util.h"
#include "plot_palette.h"
#include "plot_order_label.h"
#include "plot_waterfall.h"

#define NB 2501          /* 0 .. 250 Hz in 0.1 Hz bins: finer than a pixel row */
#define DF 0.1

/* A spectrum with a floor and one sharp 1X peak at the bin nearest speed / 2 pi. */
static void spectrum_1x(double speed, double amp1, double *a)
{
    for (int k = 0; k < NB; k++)
        a[k] = 1e-8;
    long k1 = lround(speed / (2 * M_PI) / DF);
    if (k1 >= 0 && k1 < NB)
        a[k1] = amp1;
}

/* The viridis index of a colour, or -1 if it is not one (order lines, labels, their
 * anti-aliased edges). */
static int lut_index(const plot_rgb *lut, plot_rgb c)
{
    int best = -1, bd = 3 * 6 * 6 + 1;
    for (int i = 0; i < 256; i++) {
        int d = (lut[i].r - c.r) * (lut[i].r - c.r) + (lut[i].g - c.g) * (lut[i].g - c.g) +
                (lut[i].b - c.b) * (lut[i].b - c.b);
        if (d < bd) {
            bd = d;
            best = i;
        }
    }
    return best;
}

/* For every pixel column of the map, the row of the brightest colour must lie within
 * tol px of the row of frequency f(column). Returns the columns checked. */
static int check_ridge(plot_waterfall *w, const char *png, double (*f_of_x)(double), double tol)
{
    const plot_axes *a = plot_waterfall_axes(w);
    plot_rgb lut[256];
    pt_image im;
    assert_int_equal(canvas_colormap_viridis(lut), AMB_OK);
    assert_int_equal(pt_read(png, &im), AMB_OK);
    int checked = 0, worst_x = -1;
    double worst = 0;
    int x0 = (int)ceil(a->area.x + 2), x1 = (int)floor(a->area.x + a->area.w - 2);
    int y0 = (int)ceil(a->area.y + 2), y1 = (int)floor(a->area.y + a->area.h - 2);
    for (int x = x0; x < x1; x++) {
        int by = -1, bi = -1;
        for (int y = y0; y < y1; y++) {
            plot_rgb c = pt_px(&im, x, y);
            int i = lut_index(lut, c);
            if (i > bi) {
                bi = i;
                by = y;
            }
        }
        double want = plot_axes_py(a, f_of_x(plot_axes_x_of(a, x + 0.5)));
        if (want < y0 + 3 || want > y1 - 3 || bi < 200)
            continue;   /* ridge off the map, or hidden under a label */
        double err = fabs(by + 0.5 - want);
        if (err > worst) {
            worst = err;
            worst_x = x;
        }
        checked++;
    }
    printf("  ridge: %d columns, worst %.2f px (column %d)\n", checked, worst, worst_x);
    assert_true(worst <= tol);
    pt_release(&im);
    return checked;
}

static double f_1x_speed(double speed) { return speed / (2 * M_PI); }
static double f_const(double t) { (void)t; return 300 / (2 * M_PI); }

static void test_ridge_speed(void **state)
{
    (void)state;
    static double a[NB];
    plot_waterfall_spec s;
    plot_waterfall_spec_init(&s);
    s.channel = "xA";
    s.xmin = 200;
    s.xmax = 600;
    s.fmax = 250;
    s.norder = 1;
    s.order[0] = 3;           /* an order line away from the ridge we measure */
    plot_waterfall *w = NULL;
    assert_int_equal(plot_waterfall_create(&s, NULL, &w), AMB_OK);
    size_t bytes0 = plot_waterfall_bytes(w);
    for (int j = 0; j < 3000; j++) {
        double sp = 200 + 400.0 * j / 2999;
        spectrum_1x(sp, 1e-5 * (1 + sp / 600), a);
        assert_int_equal(plot_waterfall_add(w, j * 0.01, sp, a, NB, DF), AMB_OK);
    }
    /* memory: the same after 3000 spectra as before any; about one float a map pixel */
    assert_int_equal(plot_waterfall_bytes(w), bytes0);
    assert_true(bytes0 < 5u * 1024 * 1024);
    char png[600], csv[700];
    pt_path(png, sizeof png, "wf_ridge.png");
    snprintf(csv, sizeof csv, "%s.csv", png);
    assert_int_equal(plot_waterfall_finish(w, png, csv), AMB_OK);
    const plot_axes *ax = plot_waterfall_axes(w);
    /* one pixel row is 250 Hz / area height; the peak bin is within 0.05 Hz of f */
    int n = check_ridge(w, png, f_1x_speed, 1.5);
    assert_true(n > 0.8 * ax->area.w);
    assert_int_equal(pt_layout_violations(plot_waterfall_fig(w)), 0);
    size_t added, dropped;
    plot_waterfall_counts(w, &added, &dropped);
    assert_int_equal(added, 3000);
    assert_int_equal(dropped, 0);
    /* the CSV: comment, header, one row per pixel column */
    long rows = pt_lines(csv);
    assert_true(rows >= 2 + (long)(0.95 * ax->area.w) && rows <= 2 + (long)ax->area.w + 1);
    plot_waterfall_free(w);
}

/* The speed axis spans the log (200 to 600 rad/s) while the spectra's frames are centred
 * half a frame inside it (205 to 595 rad/s, 120 spectra): no column at either end of the
 * map is left "no data" grey, and the frequency rows there hold the colour map. */
static void test_edges_filled(void **state)
{
    (void)state;
    static double a[NB];
    plot_waterfall_spec s;
    plot_waterfall_spec_init(&s);
    s.channel = "xB";
    s.xmin = 200;
    s.xmax = 600;
    s.fmax = 250;
    plot_waterfall *w = NULL;
    assert_int_equal(plot_waterfall_create(&s, NULL, &w), AMB_OK);
    for (int j = 0; j < 120; j++) {
        double sp = 205 + 390.0 * j / 119;
        spectrum_1x(sp, 1e-5, a);
        assert_int_equal(plot_waterfall_add(w, j * 0.1, sp, a, NB, DF), AMB_OK);
    }
    char png[600];
    pt_path(png, sizeof png, "wf_edges.png");
    assert_int_equal(plot_waterfall_finish(w, png, NULL), AMB_OK);
    const plot_axes *ax = plot_waterfall_axes(w);
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    const plot_rgb grey = { 235, 235, 235 };
    int xs[2] = { (int)ceil(ax->area.x + 1), (int)floor(ax->area.x + ax->area.w - 2) };
    for (int k = 0; k < 2; k++) {
        int greys = 0;
        for (int y = (int)ax->area.y + 3; y < (int)(ax->area.y + ax->area.h) - 3; y++)
            greys += pt_cdist(pt_px(&im, xs[k], y), grey) <= 6;
        if (greys)
            printf("  column %d: %d no-data pixels\n", xs[k], greys);
        assert_int_equal(greys, 0);
    }
    pt_release(&im);
    plot_waterfall_free(w);
}

/* The map is turned into colours a band of columns at a time (16 by default) instead of
 * through one RGB copy of the whole map: the PNG is the same, pixel for pixel, for bands
 * of 1, 7 (not dividing the width), the default and the whole map at once (the old
 * way). The spectra leave gaps between columns and at the ends (60 spectra on a speed
 * axis wider than them, and a stretch without spectra that stays "no data"), so the
 * gap filling runs across band boundaries. */
static void test_map_band(void **state)
{
    (void)state;
    static double a[NB];
    const size_t bands[] = { 0, 1, 7, 100000 };
    pt_image ref = { 0, 0, NULL };
    for (size_t b = 0; b < sizeof bands / sizeof bands[0]; b++) {
        plot_waterfall_spec s;
        plot_waterfall_spec_init(&s);
        s.xmin = 200;
        s.xmax = 600;
        s.fmax = 250;
        s.map_band = bands[b];
        plot_waterfall *w = NULL;
        plot_opts o = pt_opts(700, 500, 0);
        assert_int_equal(plot_waterfall_create(&s, &o, &w), AMB_OK);
        for (int j = 0; j < 60; j++) {
            double sp = 210 + 380.0 * j / 59;
            if (sp > 380 && sp < 440)
                continue;   /* a gap wider than the gap filling bridges */
            spectrum_1x(sp, 1e-5 * (1 + j % 7), a);
            assert_int_equal(plot_waterfall_add(w, j * 0.1, sp, a, NB, DF), AMB_OK);
        }
        char name[64], png[600];
        snprintf(name, sizeof name, "wf_band_%zu.png", bands[b]);
        assert_int_equal(plot_waterfall_finish(w, pt_path(png, sizeof png, name), NULL), AMB_OK);
        pt_image im;
        assert_int_equal(pt_read(png, &im), AMB_OK);
        if (b == 0) {
            ref = im;
        } else {
            assert_int_equal(im.w, ref.w);
            assert_int_equal(im.h, ref.h);
            size_t diff = 0;
            for (size_t i = 0; i < (size_t)im.w * im.h * 3; i++)
                diff += im.rgb[i] != ref.rgb[i];
            if (diff)
                printf("  band %zu: %zu bytes differ from band 16\n", bands[b], diff);
            assert_int_equal(diff, 0);
            pt_release(&im);
        }
        plot_waterfall_free(w);
    }
    /* and the picture holds both the map and "no data" */
    const plot_rgb grey = { 235, 235, 235 };
    assert_true(pt_count_colour(&ref, grey, 2, NULL, 1) > 1000);
    pt_release(&ref);
}

static void test_ridge_time_constant_speed(void **state)
{
    (void)state;
    static double a[NB];
    plot_waterfall_spec s;
    plot_waterfall_spec_init(&s);
    s.channel = "yB";
    s.xaxis = PLOT_WF_TIME;
    s.xmin = 0;
    s.xmax = 60;
    s.fmax = 100;
    s.db = 0;                 /* linear */
    s.order[0] = 2;
    s.order[1] = 0.5;
    s.norder = 2;
    plot_waterfall *w = NULL;
    plot_opts o;
    plot_opts_init(&o);
    o.width = 800;
    o.height = 600;
    assert_int_equal(plot_waterfall_create(&s, &o, &w), AMB_OK);
    for (int j = 0; j <= 1200; j++) {
        spectrum_1x(300, 3e-5, a);
        assert_int_equal(plot_waterfall_add(w, j * 0.05, 300, a, NB, DF), AMB_OK);
    }
    /* outside the axis, or without a time: dropped and counted */
    assert_int_equal(plot_waterfall_add(w, 61, 300, a, NB, DF), AMB_OK);
    assert_int_equal(plot_waterfall_add(w, NAN, 300, a, NB, DF), AMB_OK);
    assert_int_equal(plot_waterfall_add(w, 1, 300, a, NB, 0), AMB_EINPUT);
    char png[600];
    assert_int_equal(plot_waterfall_finish(w, pt_path(png, sizeof png, "wf_time.png"), NULL), AMB_OK);
    check_ridge(w, png, f_const, 1.5);
    size_t added, dropped;
    plot_waterfall_counts(w, &added, &dropped);
    assert_int_equal(added, 1201);
    assert_int_equal(dropped, 2);
    assert_int_equal(pt_layout_violations(plot_waterfall_fig(w)), 0);
    plot_waterfall_free(w);
}

/* The order lines: white dashes on the row of n speed / 2 pi. */
static void test_order_lines(void **state)
{
    (void)state;
    static double a[NB];
    plot_waterfall_spec s;
    plot_waterfall_spec_init(&s);
    s.xmin = 200;
    s.xmax = 600;
    s.fmax = 250;
    s.norder = 1;
    s.order[0] = 1;
    plot_waterfall *w = NULL;
    assert_int_equal(plot_waterfall_create(&s, NULL, &w), AMB_OK);
    for (int j = 0; j < 2000; j++) {
        for (int k = 0; k < NB; k++)
            a[k] = 1e-8;   /* a flat floor: the map is one dark colour */
        plot_waterfall_add(w, j, 200 + 400.0 * j / 1999, a, NB, DF);
    }
    char png[600];
    assert_int_equal(plot_waterfall_finish(w, pt_path(png, sizeof png, "wf_order.png"), NULL), AMB_OK);
    const plot_axes *ax = plot_waterfall_axes(w);
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    int on = 0, off = 0;
    for (int x = (int)ax->area.x + 3; x < ax->area.x + ax->area.w * 0.8; x++) {
        double want = plot_axes_py(ax, f_1x_speed(plot_axes_x_of(ax, x + 0.5)));
        for (int y = (int)ax->area.y + 3; y < ax->area.y + ax->area.h - 3; y++) {
            plot_rgb c = pt_px(&im, x, y);
            if (c.r > 200 && c.g > 200 && c.b > 200) {
                if (fabs(y + 0.5 - want) <= 2.0) on++; else off++;
            }
        }
    }
    pt_release(&im);
    printf("  order line: %d white pixels on the 1X row, %d off it\n", on, off);
    assert_true(on > 0.2 * ax->area.w);   /* dashes: about half the length, less the anti-aliased edges */
    assert_int_equal(off, 0);
    plot_waterfall_free(w);
}

/* A cascade of xA from xmin to xmax rad/s up to 250 Hz with `lines` lines. */
static void cascade_spec(plot_waterfall_spec *s, double xmin, double xmax, size_t lines)
{
    plot_waterfall_spec_init(s);
    s->channel = "xA";
    s->style = PLOT_WF_CASCADE;
    s->xmin = xmin;
    s->xmax = xmax;
    s->fmax = 250;
    s->cascade_lines = lines;
}

static void test_cascade(void **state)
{
    (void)state;
    static double a[NB];
    plot_waterfall_spec s;
    cascade_spec(&s, 200, 600, 30);
    plot_waterfall *w = NULL;
    assert_int_equal(plot_waterfall_create(&s, NULL, &w), AMB_OK);
    size_t bytes0 = plot_waterfall_bytes(w);
    for (int j = 0; j < 2000; j++) {
        double sp = 200 + 400.0 * j / 1999;
        spectrum_1x(sp, 1e-5, a);
        plot_waterfall_add(w, j * 0.01, sp, a, NB, DF);
    }
    assert_int_equal(plot_waterfall_bytes(w), bytes0);
    char png[600], csv[700];
    pt_path(png, sizeof png, "wf_cascade.png");
    snprintf(csv, sizeof csv, "%s.csv", png);
    assert_int_equal(plot_waterfall_finish(w, png, csv), AMB_OK);
    assert_int_equal(pt_lines(csv), 2 + 30);     /* one row per line kept */
    assert_int_equal(pt_layout_violations(plot_waterfall_fig(w)), 0);
    plot_waterfall_free(w);
}

/* Hidden lines in the oblique cascade: five spectra at 100, 125, ..., 200 rad/s (linear
 * scale); the front one (100 rad/s) has a broad peak at 50 Hz as high as the headroom
 * (four line spacings), the others are flat zero, so each sits on its baseline. The
 * second line's baseline row, py(125), lies inside the front peak's filled outline at
 * the peak's column: not a pixel of the line colour there (the later, nearer spectrum
 * hides it); at a column right of the front spectrum's end, where no nearer spectrum
 * reaches, the second line is drawn. The order line 1X is left out (norder 1, order 9:
 * off the picture) so only spectra are measured. */
static void test_cascade_hidden(void **state)
{
    (void)state;
    static double a[NB];
    plot_waterfall_spec s;
    cascade_spec(&s, 100, 200, 5);
    s.db = 0;
    s.norder = 1;
    s.order[0] = 9;
    plot_waterfall *w = NULL;
    assert_int_equal(plot_waterfall_create(&s, NULL, &w), AMB_OK);
    for (int j = 0; j < 5; j++) {
        for (int k = 0; k < NB; k++) {
            double f = k * DF;
            a[k] = j == 0 && fabs(f - 50) < 10 ? 1e-5 * (1 - fabs(f - 50) / 10) : 0;
        }
        assert_int_equal(plot_waterfall_add(w, j, 100 + 25 * j, a, NB, DF), AMB_OK);
    }
    char png[600];
    pt_path(png, sizeof png, "wf_cascade_hidden.png");
    assert_int_equal(plot_waterfall_finish(w, png, NULL), AMB_OK);
    assert_int_equal(pt_layout_violations(plot_waterfall_fig(w)), 0);
    const plot_axes *ax = plot_waterfall_axes(w);
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    plot_rgb col = plot_palette_series(0);
    int row = (int)floor(plot_axes_py(ax, 125));
    int xpk = (int)floor(plot_axes_px(ax, 50));
    int hidden = 0, shown = 0;
    for (int y = row - 2; y <= row + 2; y++) {   /* thin, anti-aliased: a loose colour */
        for (int x = xpk - 3; x <= xpk + 3; x++)
            hidden += pt_cdist(pt_px(&im, x, y), col) <= 110;
        /* the front spectrum spans 1/1.25 of the area; the second, shifted right by
         * 0.25 x 0.25 of it, a little further: 0.82 of the area is only the second's */
        int xr = (int)(ax->area.x + 0.82 * ax->area.w);
        for (int x = xr - 3; x <= xr + 3; x++)
            shown += pt_cdist(pt_px(&im, x, y), col) <= 110;
    }
    printf("  row %d: %d line pixels behind the front peak (column %d), %d in the open\n", row,
           hidden, xpk, shown);
    assert_int_equal(hidden, 0);
    assert_true(shown >= 5);
    /* and the front peak itself is drawn there, above the second line's row */
    int peak = 0;
    for (int y = (int)ax->area.y; y < row - 2; y++)
        peak += pt_cdist(pt_px(&im, xpk, y), col) <= 110;
    assert_true(peak >= 1);
    pt_release(&im);
    plot_waterfall_free(w);
}

/* 400 spectra at speeds 200 to 600 rad/s (t = 0 to 19.95 s), bins f0 + q DF (q < nb),
 * with peaks on the order lines -2X .. 2X over a floor. */
static void add_order_peaks(plot_waterfall *w, double f0, size_t nb, double *a)
{
    for (int j = 0; j < 400; j++) {
        double sp = 200 + 400.0 * j / 399;
        for (size_t q = 0; q < nb; q++) {
            double f = f0 + q * DF, v = 1e-7;
            for (int n = -2; n <= 2; n++) {
                double fo = n * sp / (2 * M_PI);
                if (n != 0 && fabs(f - fo) < 2)
                    v += 20e-6 * (1 - fabs(f - fo) / 2) / abs(n);
            }
            a[q] = v;
        }
        assert_int_equal(plot_waterfall_add(w, j * 0.05, sp, a, nb, DF), AMB_OK);
    }
}

/* The spec of the label tests' cascades: configuration cfg = 8 two + 4 tax + 2 k + font;
 * one- or two-sided (two) up to fmax Hz, on a speed (200 to 600 rad/s) or a time axis
 * (tax, 0 to 20 s, speed_max 600 rad/s), linear. */
static void label_spec(int cfg, double fmax, plot_waterfall_spec *s)
{
    int two = cfg >> 3 & 1, tax = cfg >> 2 & 1;
    cascade_spec(s, 200, 600, 30);
    s->db = 0;
    s->fmax = fmax;
    s->fmin = two ? -fmax : 0;
    s->f0 = two ? -250 : 0;
    s->xaxis = tax ? PLOT_WF_TIME : PLOT_WF_SPEED;
    if (tax) {
        s->xmin = 0;
        s->xmax = 20;
        s->speed_max = 600;
    }
}

/* That cascade at size k (1200 x 900 or 640 x 480) with DejaVu or Hershey (font), the
 * order peaks of add_order_peaks added, drawn to STEM_two_tax_k_font.png (its name in
 * name). */
static plot_waterfall *label_cascade(int cfg, double fmax, const char *stem, char *name, size_t len)
{
    static double a[2 * NB];
    const int sz[][2] = { { 1200, 900 }, { 640, 480 } };
    int two = cfg >> 3 & 1, tax = cfg >> 2 & 1, k = cfg >> 1 & 1, font = cfg & 1;
    plot_waterfall_spec s;
    label_spec(cfg, fmax, &s);
    plot_opts o = pt_opts(sz[k][0], sz[k][1], font);
    plot_waterfall *w = NULL;
    assert_int_equal(plot_waterfall_create(&s, &o, &w), AMB_OK);
    add_order_peaks(w, two ? -250 : 0, two ? 2 * NB - 1 : NB, a);
    char png[600];
    snprintf(name, len, "%s_%d_%d_%d_%d.png", stem, two, tax, k, font);
    assert_int_equal(plot_waterfall_finish(w, pt_path(png, sizeof png, name), NULL), AMB_OK);
    return w;
}

/* The cascade's order labels sit above its frame, clear of the spectra (they sat on the
 * top spectra before): a one-sided oblique cascade (1X, 2X) and a two-sided straight one
 * (full spectra, 1X, 2X, -1X, -2X) with strong peaks on their order lines, on speed and
 * time axes, at two sizes and with both fonts. Each label's box ends above the data area
 * (the labels are tags on a white ground, so their position is what is checked); on the
 * two-sided speed axis each
 * label is over its line, whose top is at f = n speed / 2 pi for the speed at the top of
 * the axis (a straight line; the axis is in rpm: hi / scale rad/s). */
static void test_cascade_labels(void **state)
{
    (void)state;
    for (int cfg = 0; cfg < 16; cfg++) {
        int two = cfg >> 3 & 1, tax = cfg >> 2 & 1;
        char name[64];
        plot_waterfall *w = label_cascade(cfg, 250, "wf_cascade_labels", name, sizeof name);
        plot_fig *f = plot_waterfall_fig(w);
        assert_int_equal(pt_layout_violations(f), 0);
        const plot_axes *ax = plot_waterfall_axes(w);
        size_t nbox, nlab = 0;
        const plot_box *b = plot_fig_boxes(f, &nbox);
        for (size_t i = 0; i < nbox; i++) {
            const char *t = b[i].text;
            size_t L = t ? strlen(t) : 0;
            if (b[i].kind == PLOT_BOX_AREA || L < 2 || t[L - 1] != 'X')
                continue;
            nlab++;
            int above = b[i].b.y + b[i].b.h <= ax->area.y + 0.5;
            if (!above)
                printf("  %s: '%s' at y %.0f..%.0f (frame top %.0f)\n", name, t,
                       b[i].b.y, b[i].b.y + b[i].b.h, ax->area.y);
            assert_true(above);
            if (two && !tax) {
                double n = strtod(t[0] == '-' ? t + 1 : strncmp(t, "\u2212", 3) ? t : t + 3, NULL);
                if (t[0] == '-' || !strncmp(t, "\u2212", 3))
                    n = -n;
                double xt = plot_axes_px(ax, n * ax->y.hi / ax->y.scale / (2 * M_PI));
                double cx = b[i].b.x + b[i].b.w / 2;
                if (fabs(cx - xt) > b[i].b.w)
                    printf("  %s: '%s' centred at x %.0f, its line's top at %.0f\n", name, t, cx, xt);
                assert_true(fabs(cx - xt) <= b[i].b.w);
            }
        }
        assert_int_equal(nlab, two ? 4 : 2);
        plot_waterfall_free(w);
    }
}

/* Speed (rad/s, speed axis) or time (s) at which the order line n of the cascade reaches
 * the frequency f on the axis (the frame's side): f = n speed / 2 pi plus the oblique
 * shift, 0.25 of the span at the last spectrum (xmax), growing linearly from xmin. The
 * spectra of add_order_peaks have speed 200 + 400 j / 399 at t = 0.05 j. */
static double side_exit_x(const plot_waterfall_spec *s, double n, double f)
{
    double shift = s->fmin < 0 ? 0 : 0.25 * (s->fmax - s->fmin);
    double k = shift / (s->xmax - s->xmin), c = n / (2 * M_PI);
    if (s->xaxis == PLOT_WF_SPEED)   /* c x + k (x - xmin) = f */
        return (f + k * s->xmin) / (c + k);
    double a = 400.0 / (399 * 0.05);   /* c (200 + a t) + k t = f */
    return (f - c * 200) / (c * a + k);
}

/* Order lines that leave through a side of the cascade's frame (fmax 150 Hz for speeds
 * up to 600 rad/s: 2X reaches 191 Hz; on the two-sided axis -2X leaves through the left
 * too) are labelled outside the frame, at that side, near the height where the line
 * crosses it (computed from the line's equation, side_exit_x); 1X leaves through the top
 * and is labelled above the frame. On the PNG: the label's ink (INK) is there, beyond
 * the frame's column measured on the same row (FRAME), and inside the area near the
 * crossing there is no label ink (where such labels sat before, or were lost: the line's
 * last segment lay outside the area and no label was drawn). Speed and time axes, two
 * sizes, both fonts; layout clean. */
static void test_cascade_side_labels(void **state)
{
    (void)state;
    const plot_rgb ink = { 34, 34, 34 }, frame = { 68, 68, 68 };
    for (int cfg = 0; cfg < 16; cfg++) {
        int two = cfg >> 3 & 1;
        char name[64], png[600];
        plot_waterfall *w = label_cascade(cfg, 150, "wf_side_labels", name, sizeof name);
        pt_path(png, sizeof png, name);
        plot_waterfall_spec s;
        label_spec(cfg, 150, &s);
        plot_fig *f = plot_waterfall_fig(w);
        assert_int_equal(pt_layout_violations(f), 0);
        const plot_axes *ax = plot_waterfall_axes(w);
        const canvas_box *ar = &ax->area;
        pt_image im;
        assert_int_equal(pt_read(png, &im), AMB_OK);
        size_t nbox, ntop = 0, nside = 0;
        const plot_box *b = plot_fig_boxes(f, &nbox);
        for (size_t i = 0; i < nbox; i++) {
            const char *t = b[i].text;
            size_t L = strlen(t);
            if (b[i].kind == PLOT_BOX_AREA || L < 2 || t[L - 1] != 'X')
                continue;
            int neg = !strncmp(t, "\u2212", 3);
            double n = strtod(neg ? t + 3 : t, NULL) * (neg ? -1 : 1);
            const canvas_box *lb = &b[i].b;
            if (fabs(n) == 1) {   /* through the top: above the frame */
                assert_true(lb->y + lb->h <= ar->y + 0.5);
                ntop++;
                continue;
            }
            nside++;
            int right = n > 0;
            double edge = right ? s.fmax + (two ? 0 : 0.25 * s.fmax) : s.fmin;
            double xs = side_exit_x(&s, n, edge);
            double ey = plot_axes_py(ax, xs), cy = lb->y + lb->h / 2;
            printf("  %s: '%s' at %.0f,%.0f (%s of the frame at %.0f..%.0f), the "
                   "line crosses it at y %.0f\n", name, t, lb->x, cy,
                   right ? "right" : "left", ar->x, ar->x + ar->w, ey);
            assert_true(ey > ar->y && ey < ar->y + ar->h);
            assert_true(right ? lb->x >= ar->x + ar->w : lb->x + lb->w <= ar->x);
            assert_true(fabs(cy - ey) <= 3 * lb->h);
            /* the frame's column on the label's row, measured on the PNG (anti-aliased:
             * the first grey near FRAME from the label toward the area) */
            int row = (int)floor(cy), xf = -1;
            for (int d = 0; d < 40 && xf < 0; d++) {
                int x = right ? (int)floor(lb->x) - d : (int)ceil(lb->x + lb->w) + d;
                if (x >= 0 && x < im.w && pt_cdist(pt_px(&im, x, row), frame) <= 30)
                    xf = x;
            }
            assert_true(xf >= 0);
            size_t inked = 0, wrong = 0;
            for (int y = (int)floor(lb->y); y < (int)ceil(lb->y + lb->h); y++)
                for (int x = (int)floor(lb->x); x < (int)ceil(lb->x + lb->w); x++)
                    if (pt_cdist(pt_px(&im, x, y), ink) <= 12) {
                        inked++;
                        wrong += right ? x <= xf : x >= xf;
                    }
            assert_true(inked >= 5);
            assert_int_equal(wrong, 0);
            /* no label ink inside the area near the crossing */
            canvas_box near = { right ? ar->x + ar->w - 6 * lb->w : ar->x + 3,
                                ey - 4 * lb->h, 6 * lb->w - 3, 8 * lb->h };
            size_t in = pt_count_colour(&im, ink, 12, &near, 1);
            if (in)
                printf("  %s: %zu label pixels inside the area by the crossing\n", name, in);
            assert_int_equal(in, 0);
        }
        assert_int_equal(ntop, two ? 2 : 1);
        assert_int_equal(nside, two ? 2 : 1);
        pt_release(&im);
        plot_waterfall_free(w);
    }
}

/* The point where an order line leaves the area for the last time, on polylines whose
 * last segment lies wholly outside (the label of such a line was lost: only the last
 * segment was walked back to the frame), that leave and come back, that end inside or
 * never enter. Area 0..100 x 0..100 px. */
static void test_exit_point(void **state)
{
    (void)state;
    const canvas_box ar = { 0, 0, 100, 100 };
    double ex, ey;
    const double x1[] = { 10, 90, 150, 200 }, y1[] = { 90, 50, 20, 0 };
    assert_int_equal(plot_order_label_exit(&ar, x1, y1, 4, &ex, &ey), PLOT_SIDE_RIGHT);
    assert_true(fabs(ex - 100) < 1e-9 && fabs(ey - 45) < 1e-9);   /* (90,50) to (150,20) */
    const double x2[] = { 50, 50, -20 }, y2[] = { 100, 40, 5 };
    assert_int_equal(plot_order_label_exit(&ar, x2, y2, 3, &ex, &ey), PLOT_SIDE_LEFT);
    assert_true(fabs(ex) < 1e-9 && fabs(ey - 15) < 1e-9);
    const double x3[] = { 50, 50 }, y3[] = { 100, -50 };
    assert_int_equal(plot_order_label_exit(&ar, x3, y3, 2, &ex, &ey), PLOT_SIDE_TOP);
    assert_true(fabs(ex - 50) < 1e-9 && fabs(ey) < 1e-9);
    /* out through the right, back in, out through the top: the last exit */
    const double x4[] = { 50, 150, 60, 60 }, y4[] = { 90, 80, 50, -10 };
    assert_int_equal(plot_order_label_exit(&ar, x4, y4, 4, &ex, &ey), PLOT_SIDE_TOP);
    assert_true(fabs(ex - 60) < 1e-9 && fabs(ey) < 1e-9);
    const double x5[] = { 20, 30 }, y5[] = { 80, 70 };
    assert_int_equal(plot_order_label_exit(&ar, x5, y5, 2, &ex, &ey), PLOT_SIDE_INSIDE);
    assert_true(fabs(ex - 30) < 1e-9 && fabs(ey - 70) < 1e-9);
    const double x6[] = { 120, 200, NAN, 300 }, y6[] = { 90, 10, 50, 50 };
    assert_int_equal(plot_order_label_exit(&ar, x6, y6, 4, &ex, &ey), PLOT_SIDE_NONE);
    char lab[32];
    plot_order_label_text(-2, lab, sizeof lab);
    assert_string_equal(lab, "\u22122X");
    plot_order_label_text(1.5, lab, sizeof lab);
    assert_string_equal(lab, "1.5X");
}

/* Awkward data: one spectrum, a constant speed on a speed axis, all zero, huge, dB and
 * linear, both styles, small and large pictures, Hershey. */
static void test_awkward(void **state)
{
    (void)state;
    static double a[NB];
    const int sizes[][2] = { { 400, 300 }, { 2000, 800 } };
    for (int style = 0; style < 2; style++)
        for (int sz = 0; sz < 2; sz++)
            for (int kind = 0; kind < 4; kind++) {
                plot_waterfall_spec s;
                plot_waterfall_spec_init(&s);
                s.style = style;
                s.db = kind % 2;
                s.xmin = 300;
                s.xmax = kind == 1 ? 300 : 310;   /* constant speed: an empty range */
                s.fmax = 500;
                plot_opts o;
                plot_opts_init(&o);
                o.width = sizes[sz][0];
                o.height = sizes[sz][1];
                o.font = kind == 3 ? "" : NULL;
                plot_waterfall *w = NULL;
                assert_true(plot_waterfall_create(&s, &o, &w) >= 0);
                int n = kind == 0 ? 1 : 50;
                for (int j = 0; j < n; j++) {
                    spectrum_1x(300 + (kind == 1 ? 0 : j * 0.2), kind == 2 ? 1.0 : 0, a);
                    if (kind == 2)
                        a[3] = 2.0;   /* huge */
                    plot_waterfall_add(w, j, 300 + (kind == 1 ? 0 : j * 0.2), a, NB, DF);
                }
                char name[64], png[600];
                snprintf(name, sizeof name, "wf_awkward_%d_%d_%d.png", style, sz, kind);
                assert_int_equal(plot_waterfall_finish(w, pt_path(png, sizeof png, name), NULL), AMB_OK);
                int bad = pt_layout_violations(plot_waterfall_fig(w));
                if (bad)
                    printf("  %s: %d layout problems\n", name, bad);
                assert_int_equal(bad, 0);
                pt_image im;
                assert_int_equal(pt_read(png, &im), AMB_OK);
                assert_int_equal(im.w, sizes[sz][0]);
                assert_int_equal(im.h, sizes[sz][1]);
                pt_release(&im);
                plot_waterfall_free(w);
            }
}

static void test_bad_and_faults(void **state)
{
    (void)state;
    plot_waterfall_spec s;
    plot_waterfall *w = NULL;
    plot_waterfall_spec_init(&s);
    s.fmax = 0;
    assert_int_equal(plot_waterfall_create(&s, NULL, &w), AMB_EINPUT);
    s.fmax = 100;
    s.xmax = INFINITY;
    assert_int_equal(plot_waterfall_create(&s, NULL, &w), AMB_EINPUT);
    assert_null(w);
    assert_null(plot_waterfall_free(NULL));
    s.xmin = 100;
    s.xmax = 200;
    static double a[NB];
    plot_opts o;
    plot_opts_init(&o);
    o.width = 300;
    o.height = 200;
    char png[600];
    pt_path(png, sizeof png, "wf_faults.png");
    for (int style = 0; style < 2; style++) {
        s.style = style;
        int rc = AMB_ENOMEM;
        for (long k = 0; k < 5000 && rc == AMB_ENOMEM; k++) {
            amb_alloc_fail_after(k);
            rc = plot_waterfall_create(&s, &o, &w);
            if (rc >= 0) {
                spectrum_1x(150, 1e-5, a);
                rc = plot_waterfall_add(w, 0, 150, a, NB, DF);
                if (rc >= 0)
                    rc = plot_waterfall_finish(w, png, NULL);
                w = plot_waterfall_free(w);
            }
            amb_alloc_fail_after(-1);
            assert_true(rc == AMB_ENOMEM || rc >= 0);
        }
        assert_true(rc >= 0);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ridge_speed),
        cmocka_unit_test(test_edges_filled),
        cmocka_unit_test(test_map_band),
        cmocka_unit_test(test_ridge_time_constant_speed),
        cmocka_unit_test(test_order_lines),
        cmocka_unit_test(test_cascade),
        cmocka_unit_test(test_cascade_hidden),
        cmocka_unit_test(test_cascade_labels),
        cmocka_unit_test(test_cascade_side_labels),
        cmocka_unit_test(test_exit_point),
        cmocka_unit_test(test_awkward),
        cmocka_unit_test(test_bad_and_faults),
    };
    return cmocka_run_group_tests(tests, NULL, pt_dir_done);
}
