/* test_plot_polar.c - polar picture: a vector of constant amplitude turning through all
 * phases draws a circle whose radius, measured on the PNG, stands to the outer amplitude
 * ring as the amplitude to the ring's value (75 um on a ring of 80 um: rings step by the
 * nice 20 um, 75/4 = 18.75 -> 20); a vector at phase 0 lies to the right of the centre,
 * at 90 deg above it (lead, counter-clockwise) and below it with lag = 1; speed labels
 * along the curve never overlap and never touch the outer ring (its radius measured on
 * the PNG; also with the curve just inside it, 99 um on a 100 um ring); on a run-up that
 * starts near the centre (as a real one does: small 1X at low speed) every labelled speed
 * gets its label and none sits on the centre; layout, CSV, bad input, allocation
 * failures. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>

#include "plot_test_util.h"
#include "plot_polar.h"

#define N 360

static double sp[N], amp[N], ph[N];

static void circle(double a)
{
    for (int i = 0; i < N; i++) {
        sp[i] = 200 + i;
        amp[i] = a;
        ph[i] = 2 * M_PI * i / N;
    }
}

/* Radius (px) of the pixels of colour c around (cx, cy): median. */
static double ring_radius(const pt_image *im, plot_rgb c, int tol, double cx, double cy, double rmin)
{
    static double d[400000];
    size_t n = 0;
    for (int y = 0; y < im->h; y++)
        for (int x = 0; x < im->w; x++)
            if (pt_cdist(pt_px(im, x, y), c) <= tol && n < 400000) {
                double r = hypot(x + 0.5 - cx, y + 0.5 - cy);
                if (r >= rmin)
                    d[n++] = r;
            }
    if (n == 0)
        return 0;
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && d[j - 1] > d[j]; j--) {
            double t = d[j]; d[j] = d[j - 1]; d[j - 1] = t;
        }
    return d[n / 2];
}

static void test_radius_and_sense(void **state)
{
    (void)state;
    circle(75e-6);
    plot_polar_series s = { "xA", N, sp, amp, ph, 0 };
    plot_polar_data d = { 1, &s, 0, 0, NULL };
    plot_fig *f = NULL;
    char png[600];
    assert_true(plot_fig_create(NULL, &f) >= 0);
    assert_int_equal(plot_polar_draw(f, &d, NULL), AMB_OK);
    assert_int_equal(plot_fig_write_png(f, pt_path(png, sizeof png, "polar_circle.png")), AMB_OK);
    assert_int_equal(pt_layout_violations(f), 0);
    const plot_box *a = pt_box(f, PLOT_BOX_AREA, 0);
    double cx = a->b.x + a->b.w / 2, cy = a->b.y + a->b.h / 2;
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    const plot_rgb outer = { 90, 90, 90 };
    double rd = ring_radius(&im, plot_palette_series(0), 12, cx, cy, 5);
    double ro = ring_radius(&im, outer, 6, cx, cy, rd + 5);
    printf("  data circle %.2f px, outer ring %.2f px: ratio %.4f, expected %.4f\n", rd, ro,
           rd / ro, 75.0 / 80.0);
    assert_true(ro > 100);
    assert_true(fabs(rd - ro * 75.0 / 80.0) <= 1.0);
    /* a ring label for 80 um */
    int found = 0;
    size_t nb;
    const plot_box *b = plot_fig_boxes(f, &nb);
    for (size_t i = 0; i < nb; i++)
        found |= b[i].kind == PLOT_BOX_NOTE && strcmp(b[i].text, "80 \u00b5m") == 0;
    assert_true(found);
    pt_release(&im);
    plot_fig_free(f);

    /* a short arc near phase 90 deg: above the centre with lead, below with lag */
    for (int lag = 0; lag < 2; lag++) {
        for (int i = 0; i < N; i++) {
            amp[i] = 50e-6;
            ph[i] = M_PI / 2 + 0.6 * (i - N / 2) / N;   /* +-17 deg around 90 */
        }
        plot_polar_data e = { 1, &s, lag, 0, NULL };
        assert_true(plot_fig_create(NULL, &f) >= 0);
        assert_int_equal(plot_polar_draw(f, &e, NULL), AMB_OK);
        assert_int_equal(plot_fig_write_png(f, pt_path(png, sizeof png, "polar_90.png")), AMB_OK);
        a = pt_box(f, PLOT_BOX_AREA, 0);
        cx = a->b.x + a->b.w / 2;
        cy = a->b.y + a->b.h / 2;
        assert_int_equal(pt_read(png, &im), AMB_OK);
        canvas_box upper = { a->b.x, a->b.y, a->b.w, a->b.h / 2 - 5 };
        size_t up = pt_count_colour(&im, plot_palette_series(0), 12, &upper, 1);
        size_t all = pt_count_colour(&im, plot_palette_series(0), 12, &a->b, 1);
        assert_true(all > 50);
        if (lag == 0)
            assert_true(up > 0.95 * all);
        else
            assert_true(up < 0.05 * all);
        pt_release(&im);
        plot_fig_free(f);
    }
}

static void test_layout_and_awkward(void **state)
{
    (void)state;
    static double a2[N], p2[N];
    for (int i = 0; i < N; i++) {
        sp[i] = 200 + 400.0 * i / (N - 1);
        double r = sp[i] / 400;
        double complex H = r * r / (1 - r * r + 0.1 * I * r) * cexp(0.4 * I);
        amp[i] = 20e-6 * cabs(H);
        ph[i] = carg(H);
        double r2 = sp[i] / 430;
        double complex H2 = r2 * r2 / (1 - r2 * r2 + 0.12 * I * r2) * cexp(0.4 * I);
        a2[i] = 20e-6 * cabs(H2);
        p2[i] = carg(H2);
    }
    plot_polar_series s[2] = { { "xA", N, sp, amp, ph, 0 }, { "xA", N, sp, a2, p2, 1 } };
    const int sz[][2] = { { 1200, 900 }, { 600, 600 }, { 1600, 500 }, { 400, 900 } };
    char png[600], csv[700];
    for (int k = 0; k < 4; k++)
        for (int font = 0; font < 2; font++) {
            plot_opts o;
            plot_opts_init(&o);
            o.width = sz[k][0];
            o.height = sz[k][1];
            o.font = font ? "" : NULL;
            plot_polar_data d = { 2, s, font, 0, NULL };
            plot_fig *f = NULL;
            assert_true(plot_fig_create(&o, &f) >= 0);
            assert_int_equal(plot_polar_draw(f, &d, &o), AMB_OK);
            int bad = pt_layout_violations(f);
            if (bad) printf("  %dx%d font %d: %d layout problems\n", sz[k][0], sz[k][1], font, bad);
            assert_int_equal(bad, 0);
            /* speeds are labelled along the run */
            assert_true(pt_count_boxes(f, PLOT_BOX_NOTE, -2) >= 3);
            char name[64];
            snprintf(name, sizeof name, "polar_%dx%d_%d.png", sz[k][0], sz[k][1], font);
            assert_int_equal(plot_fig_write_png(f, pt_path(png, sizeof png, name)), AMB_OK);
            plot_fig_free(f);
        }
    /* one point, a still vector (constant speed), zero amplitude, huge amplitude */
    plot_polar_series one = { "xA", 1, sp, amp, ph, 0 };
    plot_polar_data d1 = { 1, &one, 0, 0, NULL };
    pt_path(png, sizeof png, "polar_one.png");
    snprintf(csv, sizeof csv, "%s.csv", png);
    assert_true(plot_polar_write(&d1, NULL, png, csv) >= 0);
    assert_int_equal(pt_lines(csv), 2);
    for (int i = 0; i < N; i++) {
        sp[i] = 300;
        amp[i] = 0;
        a2[i] = 2.5;
    }
    plot_polar_series z[2] = { { "still", N, sp, amp, ph, 0 }, { "huge", N, sp, a2, p2, 0 } };
    for (int k = 0; k < 2; k++) {
        plot_polar_data dz = { 1, &z[k], 0, 0, NULL };
        plot_fig *f = NULL;
        assert_true(plot_fig_create(NULL, &f) >= 0);
        assert_int_equal(plot_polar_draw(f, &dz, NULL), AMB_OK);
        assert_int_equal(pt_layout_violations(f), 0);
        assert_int_equal(plot_fig_write_png(f, pt_path(png, sizeof png, k ? "polar_huge.png" : "polar_zero.png")), AMB_OK);
        plot_fig_free(f);
    }
}

/* Distance (px) from box b to the point (x, y); 0 inside. */
static double box_dist(const canvas_box *b, double x, double y)
{
    return hypot(x - fmax(b->x, fmin(x, b->x + b->w)), y - fmax(b->y, fmin(y, b->y + b->h)));
}

/* A leader from box b to the dot at (x, y) on the PNG: at a quarter, half and three
 * quarters of the way from the box's nearest point to the dot a grey line (the speed
 * labels' colour, anti-aliased: a grey pixel darker than the rings within a px). */
static int has_leader(const char *png, const canvas_box *b, double x, double y)
{
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    double nx = fmax(b->x, fmin(x, b->x + b->w)), ny = fmax(b->y, fmin(y, b->y + b->h));
    int found = 0;
    for (int s = 1; s <= 3; s++) {
        double px = nx + s / 4.0 * (x - nx), py = ny + s / 4.0 * (y - ny);
        int hit = 0;
        for (int yy = (int)floor(py) - 1; yy <= (int)floor(py) + 1; yy++)
            for (int xx = (int)floor(px) - 1; xx <= (int)floor(px) + 1; xx++) {
                plot_rgb c = pt_px(&im, xx, yy);
                hit |= c.r < 150 && abs(c.r - c.g) < 16 && abs(c.g - c.b) < 16;
            }
        found += hit;
    }
    pt_release(&im);
    return found == 3;
}

/* Where the curve amp, phase (over sp[], rising) passes speed v (rad/s), in px: k px per
 * metre from the centre (cx, cy), phase counter-clockwise from the right; interpolated
 * between the points in x and y. */
static void dot_px(const double *a, const double *p, double v, double k, double cx, double cy,
                   double *x, double *y)
{
    int j = 0;
    while (j + 2 < N && sp[j + 1] < v)
        j++;
    double t = (v - sp[j]) / (sp[j + 1] - sp[j]);
    double x0 = a[j] * cos(p[j]), x1 = a[j + 1] * cos(p[j + 1]);
    double y0 = a[j] * sin(p[j]), y1 = a[j + 1] * sin(p[j + 1]);
    *x = cx + k * (x0 + t * (x1 - x0));
    *y = cy - k * (y0 + t * (y1 - y0));
}

/* A run-up 200 to 600 rad/s (1910 to 5730 rpm) through a resonance at 450 rad/s (as the
 * shipped sample's xA and xB): the labels 2000, 2500, ... 5500 rpm (8) are all drawn, each
 * beside its dot (nearer it than any other dot, the dots placed from the data and the
 * outer ring measured on the PNG), none within 2.5 pad of the centre, at several sizes. */
static void test_speed_labels_clear(void **state)
{
    (void)state;
    for (int i = 0; i < N; i++) {
        sp[i] = 200 + 400.0 * i / (N - 1);
        double r = sp[i] / 450;
        double complex H = r * r / (1 - r * r + 0.45 * I * r) * cexp(-1.2 * I);
        amp[i] = 45e-6 * cabs(H);
        ph[i] = carg(H);
    }
    /* as generated, and scaled to a largest amplitude of 99 um under the 100 um outer
     * ring (as the shipped run-up's xB, whose 4000 and 4500 rpm labels sat on the ring) */
    double amax = 0, a99[N];
    int bad = 0;      /* labels on the outer ring */
    int nearer = 0;   /* labels nearer another dot than their own, without a leader */
    int leaders = 0;  /* those with one */
    for (int i = 0; i < N; i++)
        amax = fmax(amax, amp[i]);
    for (int i = 0; i < N; i++)
        a99[i] = amp[i] * 99e-6 / amax;
    plot_polar_series s = { "xB", N, sp, amp, ph, 0 };
    const int sz[][2] = { { 1200, 900 }, { 800, 600 }, { 1600, 1200 } };
    for (int k = 0; k < 6; k++)
        for (int rot = 0; rot < 8; rot++) {
            double turn = rot * M_PI / 4, ph2[N];
            for (int i = 0; i < N; i++)
                ph2[i] = ph[i] + turn;
            plot_polar_series sr = s;
            sr.phase = ph2;
            sr.amp = k < 3 ? amp : a99;
            plot_polar_data d = { 1, &sr, 0, 0, NULL };
            plot_opts o;
            plot_opts_init(&o);
            o.width = sz[k % 3][0];
            o.height = sz[k % 3][1];
            plot_fig *f = NULL;
            assert_true(plot_fig_create(&o, &f) >= 0);
            assert_int_equal(plot_polar_draw(f, &d, &o), AMB_OK);
            assert_int_equal(pt_layout_violations(f), 0);
            const plot_box *a = pt_box(f, PLOT_BOX_AREA, 0);
            const plot_style *st = plot_fig_style(f);
            double cx = a->b.x + a->b.w / 2, cy = a->b.y + a->b.h / 2, rc = 2.5 * st->pad;
            /* the outer ring as drawn: its radius measured on the PNG */
            char png[600], name[64];
            snprintf(name, sizeof name, "polar_runup_%d_%d.png", k, rot);
            assert_int_equal(plot_fig_write_png(f, pt_path(png, sizeof png, name)), AMB_OK);
            pt_image im;
            assert_int_equal(pt_read(png, &im), AMB_OK);
            const plot_rgb outer = { 90, 90, 90 };
            double ro = ring_radius(&im, outer, 6, cx, cy, 0.3 * a->b.w / 2);
            pt_release(&im);
            assert_true(ro > 100);
            size_t nb, nlab = 0;
            const plot_box *b = plot_fig_boxes(f, &nb);
            /* the dots of 2000, 2500, ... 5500 rpm where the curve passes those speeds,
             * in px from the data and the outer ring (its value from its label, its
             * radius from the PNG) */
            double rmax = 0, dotx[8], doty[8];
            for (size_t i = 0; i < nb; i++)
                if (b[i].kind == PLOT_BOX_NOTE && strstr(b[i].text, "\u00b5m"))
                    rmax = fmax(rmax, strtod(b[i].text, NULL) * 1e-6);
            assert_true(rmax > 0);
            for (int q = 0; q < 8; q++)
                dot_px(sr.amp, ph2, (2000 + 500 * q) * M_PI / 30, ro / rmax, cx, cy, &dotx[q],
                       &doty[q]);
            for (size_t i = 0; i < nb; i++) {
                if (b[i].kind != PLOT_BOX_NOTE || !strstr(b[i].text, "rpm"))
                    continue;
                nlab++;
                /* nearer its own dot than any other (2000 rpm sat nearer 1000's) */
                int own = (int)lround((strtod(b[i].text, NULL) - 2000) / 500);
                assert_true(own >= 0 && own < 8);
                for (int q = 0; q < 8; q++) {
                    double dq = box_dist(&b[i].b, dotx[q], doty[q]);
                    double dn = box_dist(&b[i].b, dotx[own], doty[own]);
                    if (q != own && dq < dn - 0.5) {
                        int led = has_leader(png, &b[i].b, dotx[own], doty[own]);
                        printf("  %dx%d turn %d: '%s' %.0f px from its dot, %.0f from %d rpm's; "
                               "%s\n", sz[k % 3][0], sz[k % 3][1], rot, b[i].text, dn, dq,
                               2000 + 500 * q, led ? "a leader to its dot" : "no leader");
                        nearer += !led;
                        leaders += led;
                        break;
                    }
                }
                double nx = fmax(b[i].b.x, fmin(cx, b[i].b.x + b[i].b.w));
                double ny = fmax(b[i].b.y, fmin(cy, b[i].b.y + b[i].b.h));
                if (hypot(nx - cx, ny - cy) < rc)
                    printf("  %dx%d turn %d: '%s' on the centre\n", sz[k % 3][0], sz[k % 3][1], rot,
                           b[i].text);
                assert_true(hypot(nx - cx, ny - cy) >= rc - 1);
                /* clear of the outer ring: the box's nearest and farthest points from the
                 * centre both inside it, or both outside it, by half its line and a px */
                double fx = fmax(fabs(b[i].b.x - cx), fabs(b[i].b.x + b[i].b.w - cx));
                double fy = fmax(fabs(b[i].b.y - cy), fabs(b[i].b.y + b[i].b.h - cy));
                double dn = hypot(nx - cx, ny - cy), df = hypot(fx, fy), hw = st->frame / 2 + 1;
                int cross = dn < ro + hw && df > ro - hw;
                if (cross)
                    printf("  %dx%d turn %d: '%s' (%.0f to %.0f px from the centre) on the outer "
                           "ring (%.1f px)\n", sz[k % 3][0], sz[k % 3][1], rot, b[i].text, dn, df, ro);
                bad += cross;
            }
            if (nlab != 8)
                printf("  %dx%d turn %d: %zu speed labels of 8\n", sz[k % 3][0], sz[k % 3][1], rot,
                       nlab);
            assert_int_equal(nlab, 8);
            plot_fig_free(f);
        }
    assert_int_equal(bad, 0);
    printf("  of 384 labels %d nearer another dot than their own with a leader to it, %d "
           "without\n", leaders, nearer);
    assert_int_equal(nearer, 0);
    assert_true(leaders <= 4);   /* 44 of 384 were nearer another dot before */
}

static void test_bad_and_faults(void **state)
{
    (void)state;
    plot_fig *f = NULL;
    assert_true(plot_fig_create(NULL, &f) >= 0);
    plot_polar_data d = { 0, NULL, 0, 0, NULL };
    assert_int_equal(plot_polar_draw(f, &d, NULL), AMB_EINPUT);
    circle(1e-5);
    plot_polar_series s = { "xA", N, sp, amp, NULL, 0 };
    d.nseries = 1;
    d.s = &s;
    assert_int_equal(plot_polar_draw(f, &d, NULL), AMB_EINPUT);
    plot_fig_free(f);
    s.phase = ph;
    plot_opts o;
    plot_opts_init(&o);
    o.width = 400;
    o.height = 300;
    char png[600];
    pt_path(png, sizeof png, "polar_faults.png");
    PT_FAULT_LOOP(plot_polar_write(&d, &o, png, NULL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_radius_and_sense),
        cmocka_unit_test(test_layout_and_awkward),
        cmocka_unit_test(test_speed_labels_clear),
        cmocka_unit_test(test_bad_and_faults),
    };
    return cmocka_run_group_tests(tests, NULL, pt_dir_done);
}
