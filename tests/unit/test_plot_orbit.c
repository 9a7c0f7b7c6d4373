/* test_plot_orbit.c - the orbit picture: a known circular 1X motion comes out with the
 * expected radius in pixels (from the drawn area and the range shown), round (equal
 * scales), the key dot where the key
 * fired, the whirl named from the sense of turning, tidy layout for 1..8 stations and
 * awkward data, the CSV behind it, bad input, and allocation failures. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "plot_test_util.h"
#include "plot_orbit.h"

#define NS 400
#define N1 128

typedef struct orbit_set {
    double x[8][NS], y[8][NS], x1[8][N1], y1[8][N1];
    plot_orbit_station st[8];
} orbit_set;

static const char *names[8] = { "A", "B", "C", "D", "E", "F", "G", "H" };

/* Station k: a circle of radius r turning with sign dir, plus a little 3X on the raw. */
static void fill(orbit_set *o, int k, double r, int dir, double clearance)
{
    for (int i = 0; i < NS; i++) {
        double th = 2 * M_PI * i / 100.0;
        o->x[k][i] = r * cos(th) + 0.05 * r * cos(3 * th);
        o->y[k][i] = dir * r * sin(th) + 0.05 * r * sin(3 * th);
    }
    for (int i = 0; i < N1; i++) {
        double th = 2 * M_PI * i / N1;
        o->x1[k][i] = r * cos(th);
        o->y1[k][i] = dir * r * sin(th);
    }
    o->st[k] = (plot_orbit_station){ names[k], NS, o->x[k], o->y[k], N1, o->x1[k], o->y1[k],
                                     1, r, 0, clearance, r };
}

static void test_turning(void **state)
{
    (void)state;
    double x[4] = { 1, 0, -1, 0 }, y[4] = { 0, 1, 0, -1 }, yb[4] = { 0, -1, 0, 1 };
    double lx[4] = { 0, 1, 2, 3 }, ly[4] = { 0, 0, 0, 0 };
    assert_int_equal(plot_orbit_turning(x, y, 4), 1);      /* +x toward +y: forward */
    assert_int_equal(plot_orbit_turning(x, yb, 4), -1);
    assert_int_equal(plot_orbit_turning(lx, ly, 4), 0);     /* a flat line has no area */
}

static void test_radius_in_pixels(void **state)
{
    (void)state;
    static orbit_set o;
    const double r = 150e-6, clearance = 400e-6;
    fill(&o, 0, r, 1, clearance);
    plot_orbit_data d = { 380, 1, o.st };
    plot_fig *f = NULL;
    char path[600];
    assert_true(plot_fig_create(NULL, &f) >= 0);
    assert_int_equal(plot_orbit_draw(f, &d, NULL), AMB_OK);
    assert_int_equal(plot_fig_write_png(f, pt_path(path, sizeof path, "orbit_circle.png")), AMB_OK);
    const plot_box *area = pt_box(f, PLOT_BOX_AREA, 0);
    assert_non_null(area);
    assert_true(fabs(area->b.w - area->b.h) < 1);       /* square: equal scales */
    /* the half-range shown: 1.08 x 400 um = 432 um, rounded up to a multiple of the nice
     * step for a quarter of the full range (864/4 = 216 -> 500 um): 500 um */
    double k = area->b.w / (2 * 500e-6);                 /* px per m */
    double cx = area->b.x + area->b.w / 2, cy = area->b.y + area->b.h / 2;
    pt_image im;
    assert_int_equal(pt_read(path, &im), AMB_OK);
    assert_int_equal(im.w, PLOT_DEFAULT_W);
    assert_int_equal(im.h, PLOT_DEFAULT_H);
    /* pixels of the bold 1X line (its exact colour, the core of the stroke) */
    const plot_rgb c1 = plot_palette_series(0);
    static double dist[200000];
    size_t n = 0;
    double qx[4] = { 0 }, qn[4] = { 0 };
    for (int y = (int)area->b.y; y < area->b.y + area->b.h; y++)
        for (int x = (int)area->b.x; x < area->b.x + area->b.w; x++)
            if (pt_cdist(pt_px(&im, x, y), c1) <= 12 && n < 200000) {
                double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
                dist[n++] = hypot(dx, dy);
                /* round: the radius along x and along y */
                if (fabs(dy) < 3) { qx[0] += fabs(dx); qn[0]++; }
                if (fabs(dx) < 3) { qx[1] += fabs(dy); qn[1]++; }
            }
    assert_true(n > 500);
    /* median distance from the centre: the radius, within 1 px */
    for (size_t i = 1; i < n; i++)     /* insertion sort is fine for this size */
        for (size_t j = i; j > 0 && dist[j - 1] > dist[j]; j--) {
            double t = dist[j]; dist[j] = dist[j - 1]; dist[j - 1] = t;
        }
    double med = dist[n / 2], want = r * k;
    printf("  1X radius: %.2f px drawn, %.2f px expected\n", med, want);
    assert_true(fabs(med - want) <= 1.0);
    /* the stroke is narrow: 80 % of its pixels within the line width of the radius */
    double lw = plot_fig_style(f)->line_bold;
    assert_true(fabs(dist[n / 10] - want) <= lw && fabs(dist[n * 9 / 10] - want) <= lw);
    assert_true(qn[0] > 0 && qn[1] > 0);
    assert_true(fabs(qx[0] / qn[0] - qx[1] / qn[1]) <= 1.0);
    /* the key dot at (r, 0): black */
    plot_rgb kp = pt_px(&im, (int)(cx + r * k), (int)cy);
    assert_true(kp.r < 40 && kp.g < 40 && kp.b < 40);
    /* nothing of the 1X colour outside the panel's area */
    assert_int_equal(pt_count_colour(&im, c1, 12, &area->b, 0) <= 60, 1);   /* legend swatch only */
    pt_release(&im);
    assert_int_equal(pt_layout_violations(f), 0);
    /* the title says the speed in both units, the panel the amplitude and the whirl */
    const plot_box *t = pt_box(f, PLOT_BOX_TITLE, 0);
    assert_non_null(t);
    assert_non_null(strstr(t->text, "380.0 rad/s (3629 rpm)"));
    const plot_box *pt = pt_box(f, PLOT_BOX_TITLE, 1);
    assert_non_null(pt);
    assert_non_null(strstr(pt->text, "150 \u00b5m"));
    assert_non_null(strstr(pt->text, "forward"));
    plot_fig_free(f);
}

static void draw_check(const plot_orbit_data *d, const plot_opts *o, const char *name)
{
    char png[600], csv[700];
    pt_path(png, sizeof png, name);
    snprintf(csv, sizeof csv, "%s.csv", png);
    plot_fig *f = NULL;
    assert_true(plot_fig_create(o, &f) >= 0);
    assert_int_equal(plot_orbit_draw(f, d, o), AMB_OK);
    assert_int_equal(plot_fig_write_png(f, png), AMB_OK);
    assert_int_equal(plot_orbit_csv(d, csv), AMB_OK);
    int bad = pt_layout_violations(f);
    if (bad)
        printf("  %s: %d layout problems\n", name, bad);
    assert_int_equal(bad, 0);
    assert_int_equal(pt_count_boxes(f, PLOT_BOX_AREA, -2), d->nstation);
    plot_fig_free(f);
    /* the CSV: header lines, then one row per sample and key */
    long rows = 0;
    for (size_t k = 0; k < d->nstation; k++)
        rows += (long)d->st[k].n + (d->st[k].x1 ? (long)d->st[k].n1 : 0) + d->st[k].has_key;
    assert_int_equal(pt_lines(csv), 1 + (long)d->nstation + 1 + rows);
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    assert_int_equal(im.w, o ? o->width : PLOT_DEFAULT_W);
    pt_release(&im);
}

static void test_stations_and_sizes(void **state)
{
    (void)state;
    static orbit_set o;
    for (int k = 0; k < 8; k++)
        fill(&o, k, (40 + 25 * k) * 1e-6, k % 2 ? -1 : 1, 400e-6);
    plot_opts op;
    plot_opts_init(&op);
    const int sz[][2] = { { 1200, 900 }, { 640, 480 }, { 400, 800 } };
    const size_t counts[] = { 1, 2, 3, 8 };
    for (size_t s = 0; s < 3; s++)
        for (size_t c = 0; c < 4; c++) {
            op.width = sz[s][0];
            op.height = sz[s][1];
            op.grid = (int)(c % 2);
            plot_orbit_data d = { 250.0 + c, counts[c], o.st };
            char name[64];
            snprintf(name, sizeof name, "orbit_%zu_%dx%d.png", counts[c], sz[s][0], sz[s][1]);
            draw_check(&d, &op, name);
        }
    op.width = 1200;
    op.height = 900;
    op.font = "";   /* Hershey */
    plot_orbit_data d = { 380, 2, o.st };
    draw_check(&d, &op, "orbit_hershey.png");
}

/* The legend never covers a clearance circle: orbits of 120 um in a 400 um clearance
 * (as the shipped run-up at its critical speed), one to four stations, several sizes and
 * both fonts, among them the grids the panels fill (three stations in one row of a
 * 1600 x 600 picture, four in 2 x 2, where the legend gets a column of its own); each
 * circle's radius in px comes from its data area (it spans +-R with R = the axis range:
 * the circle's px radius is clearance / R * half the area's width), and no legend box
 * may hold a point of any of them. */
static void test_legend_clear_of_clearance(void **state)
{
    (void)state;
    static orbit_set o;
    const int sz[][2] = { { 1200, 900 }, { 900, 900 }, { 1600, 600 }, { 640, 480 } };
    for (int ns = 1; ns <= 4; ns++)
        for (int k = 0; k < 4; k++)
            for (int font = 0; font < 2; font++) {
                for (int i = 0; i < ns; i++)
                    fill(&o, i, 120e-6, 1, 400e-6);
                plot_orbit_data d = { 463, (size_t)ns, o.st };
                plot_opts op;
                plot_opts_init(&op);
                op.width = sz[k][0];
                op.height = sz[k][1];
                op.font = font ? "" : NULL;
                plot_fig *f = NULL;
                assert_true(plot_fig_create(&op, &f) >= 0);
                assert_int_equal(plot_orbit_draw(f, &d, &op), AMB_OK);
                assert_int_equal(pt_layout_violations(f), 0);
                size_t nb;
                const plot_box *b = plot_fig_boxes(f, &nb);
                int legends = 0;
                for (size_t i = 0; i < nb; i++) {
                    if (b[i].kind != PLOT_BOX_LEGEND)
                        continue;
                    legends++;
                    int hit = 0;
                    for (int pn = 0; pn < ns && !hit; pn++) {
                        const plot_box *a = pt_box(f, PLOT_BOX_AREA, (size_t)pn);
                        /* the axes show +-R, R = 1.08 x 400 um rounded up to a multiple
                         * of a nice step (docs/plots.md): 500 um here */
                        double cx = a->b.x + a->b.w / 2, cy = a->b.y + a->b.h / 2;
                        double r = 400e-6 / 500e-6 * a->b.w / 2;
                        for (int q = 0; q < 720 && !hit; q++) {
                            double px = cx + r * cos(M_PI * q / 360), py = cy + r * sin(M_PI * q / 360);
                            hit = px > b[i].b.x && px < b[i].b.x + b[i].b.w && py > b[i].b.y &&
                                  py < b[i].b.y + b[i].b.h;
                        }
                    }
                    if (hit)
                        printf("  %d stations %dx%d font %d: the legend covers the clearance circle\n",
                               ns, sz[k][0], sz[k][1], font);
                    assert_false(hit);
                }
                assert_int_equal(legends, 1);
                plot_fig_free(f);
            }
}

static void test_awkward(void **state)
{
    (void)state;
    static orbit_set o;
    plot_opts op;
    plot_opts_init(&op);
    /* one revolution, raw only, no key, no clearance */
    fill(&o, 0, 30e-6, 1, 0);
    o.st[0].n = 100;
    o.st[0].n1 = 0;
    o.st[0].x1 = o.st[0].y1 = NULL;
    o.st[0].has_key = 0;
    o.st[0].amp1x = -1;
    plot_orbit_data d = { 0, 1, o.st };
    draw_check(&d, &op, "orbit_one_rev.png");
    /* a huge amplitude (1.5 m: shown in m) and a tiny one (2 nm) side by side */
    fill(&o, 0, 1.5, 1, 0);
    fill(&o, 1, 2e-9, -1, 0);
    d.nstation = 2;
    draw_check(&d, &op, "orbit_huge_tiny.png");
    /* a flat line: the shaft moves along x only; and a still shaft (a single point) */
    fill(&o, 0, 20e-6, 1, 400e-6);
    fill(&o, 1, 0, 1, 0);
    for (int i = 0; i < NS; i++)
        o.y[0][i] = 0;
    for (int i = 0; i < N1; i++)
        o.y1[0][i] = 0;
    draw_check(&d, &op, "orbit_flat_still.png");
}

static void test_bad_input(void **state)
{
    (void)state;
    static orbit_set o;
    fill(&o, 0, 30e-6, 1, 400e-6);
    plot_fig *f = NULL;
    assert_true(plot_fig_create(NULL, &f) >= 0);
    plot_orbit_data d = { 380, 0, o.st };
    assert_int_equal(plot_orbit_draw(f, &d, NULL), AMB_EINPUT);
    d.nstation = PLOT_ORBIT_MAX + 1;
    assert_int_equal(plot_orbit_draw(f, &d, NULL), AMB_EINPUT);
    d.nstation = 1;
    o.st[0].n = 0;
    o.st[0].n1 = 0;
    assert_int_equal(plot_orbit_draw(f, &d, NULL), AMB_EINPUT);
    fill(&o, 0, 30e-6, 1, -1);
    assert_int_equal(plot_orbit_draw(f, &d, NULL), AMB_EINPUT);
    plot_fig_free(f);
    fill(&o, 0, 30e-6, 1, 400e-6);
    assert_int_equal(plot_orbit_write(&d, NULL, "/nonexistent-dir/o.png", NULL), AMB_EIO);
}

static void test_alloc_failures(void **state)
{
    (void)state;
    static orbit_set o;
    fill(&o, 0, 30e-6, 1, 400e-6);
    fill(&o, 1, 60e-6, -1, 400e-6);
    plot_orbit_data d = { 380, 2, o.st };
    plot_opts op;
    plot_opts_init(&op);
    op.width = 400;
    op.height = 300;
    char png[600];
    pt_path(png, sizeof png, "orbit_faults.png");
    int rc = AMB_ENOMEM;
    long k;
    for (k = 0; k < 2000 && rc == AMB_ENOMEM; k++) {
        amb_alloc_fail_after(k);
        rc = plot_orbit_write(&d, &op, png, NULL);
        amb_alloc_fail_after(-1);
        assert_true(rc == AMB_ENOMEM || rc >= 0);
    }
    assert_true(rc >= 0);
    assert_true(k > 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_turning),
        cmocka_unit_test(test_radius_in_pixels),
        cmocka_unit_test(test_stations_and_sizes),
        cmocka_unit_test(test_legend_clear_of_clearance),
        cmocka_unit_test(test_awkward),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_alloc_failures),
    };
    return cmocka_run_group_tests(tests, NULL, pt_dir_done);
}
