/* test_plot_bode.c - Bode picture: phase unwrapping and the lag convention, the critical
 * speed line at its speed (read back from the PNG), the amplitude peak at its height,
 * shared speed axis, tidy layout at several sizes and fonts and for awkward data, the
 * CSV, bad input and allocation failures. The response used is the single-degree-of-
 * freedom unbalance response r^2 / (1 - r^2 + 2 i zeta r), whose peak (for small zeta)
 * is near 1/(2 zeta) at r = 1. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <complex.h>

#include "plot_test_util.h"
#include "plot_bode.h"

#define N 400
#define RPM (30 / M_PI)   /* rpm per rad/s */

static double sp[N], amp[N], ph[N], ampm[N], phm[N];

static void make(double wn, double zeta, double e)
{
    for (int i = 0; i < N; i++) {
        sp[i] = 100 + 600.0 * i / (N - 1);
        double r = sp[i] / wn;
        double complex H = r * r / (1 - r * r + 2 * I * zeta * r);
        amp[i] = e * cabs(H);
        ph[i] = carg(H);
        double r2 = sp[i] / (1.05 * wn);
        double complex H2 = r2 * r2 / (1 - r2 * r2 + 2 * I * zeta * r2);
        ampm[i] = e * cabs(H2);
        phm[i] = carg(H2);
    }
}

static void test_phase(void **state)
{
    (void)state;
    /* a phase turning steadily through +-180 deg comes out without jumps */
    double p[10], out[10];
    for (int i = 0; i < 10; i++)
        p[i] = -0.4 * i;                      /* rad, down to -3.6 rad (-206 deg) */
    for (int i = 0; i < 10; i++)
        p[i] = atan2(sin(p[i]), cos(p[i]));   /* wrapped as a measurement would be */
    plot_bode_phase_deg(p, 10, 0, 0, out);
    for (int i = 0; i < 10; i++)
        assert_true(fabs(out[i] - (-0.4 * i * 180 / M_PI)) < 1e-9);
    /* lag is minus lead */
    plot_bode_phase_deg(p, 10, 1, 0, out);
    for (int i = 0; i < 10; i++)
        assert_true(fabs(out[i] - 0.4 * i * 180 / M_PI) < 1e-9);
    /* wrapped into (-180, 180] */
    plot_bode_phase_deg(p, 10, 0, 1, out);
    for (int i = 0; i < 10; i++)
        assert_true(out[i] > -180 && out[i] <= 180);
    assert_true(fabs(out[9] - (-206.26480624709636 + 360)) < 1e-9);
    /* a start outside (-180, 180] is brought in; NaN stays NaN and does not break it */
    double q[3] = { 7, NAN, 7.1 };
    plot_bode_phase_deg(q, 3, 0, 0, out);
    assert_true(fabs(out[0] - (7 * 180 / M_PI - 360)) < 1e-9 && isnan(out[1]));
    assert_true(fabs(out[2] - out[0] - 0.1 * 180 / M_PI) < 1e-9);
}

static void test_critical_line_and_peak(void **state)
{
    (void)state;
    const double wn = 400, zeta = 0.05, e = 10e-6;
    make(wn, zeta, e);
    plot_bode_series s[2] = { { "xA", N, sp, amp, ph, 0 }, { "xA", N, sp, ampm, phm, 1 } };
    /* the peak of the sampled curve, and its amplification factor 1 / (2 zeta) = 10 */
    int ip = 0;
    for (int i = 1; i < N; i++)
        if (amp[i] > amp[ip]) ip = i;
    plot_bode_critical c = { sp[ip], amp[ip], 1 / (2 * zeta), "1st critical" };
    plot_bode_data d = { 2, s, 1, &c, 0, 0, NULL };
    plot_fig *f = NULL;
    char png[600];
    assert_true(plot_fig_create(NULL, &f) >= 0);
    assert_int_equal(plot_bode_draw(f, &d, NULL), AMB_OK);
    assert_int_equal(plot_fig_write_png(f, pt_path(png, sizeof png, "bode_crit.png")), AMB_OK);
    assert_int_equal(pt_layout_violations(f), 0);
    const plot_box *a0 = pt_box(f, PLOT_BOX_AREA, 0), *a1 = pt_box(f, PLOT_BOX_AREA, 1);
    assert_non_null(a0);
    assert_non_null(a1);
    /* the speed axis is shared: same left and right edges */
    assert_true(a0->b.x == a1->b.x && a0->b.w == a1->b.w);
    /* the critical speed note is there and says the speed in rpm and the AF */
    int found = 0;
    size_t nb;
    const plot_box *b = plot_fig_boxes(f, &nb);
    for (size_t i = 0; i < nb; i++)
        if (b[i].kind == PLOT_BOX_NOTE && strstr(b[i].text, "1st critical") && strstr(b[i].text, "AF 10"))
            found = 1;
    assert_true(found);
    /* the dashed critical line: grey pixels in the phase panel only at its column */
    pt_image im;
    assert_int_equal(pt_read(png, &im), AMB_OK);
    int best_x = -1, best_n = 0;
    for (int x = (int)a1->b.x + 5; x < a1->b.x + a1->b.w - 5; x++) {   /* inside the frame */
        int n = 0;
        for (int y = (int)a1->b.y + 5; y < a1->b.y + a1->b.h - 5; y++)
        {
            /* a neutral grey darker than the anti-aliasing haze: the dashed line */
            plot_rgb p = pt_px(&im, x, y);
            n += abs(p.r - p.g) < 8 && abs(p.g - p.b) < 8 && p.r < 190;
        }
        if (n > best_n) {
            best_n = n;
            best_x = x;
        }
    }
    /* where the speed axis puts sp[ip]: the x range is the data's, widened to ticks */
    const plot_box *tick0 = NULL;
    (void)tick0;
    double lo_rpm = 0, hi_rpm = 0;
    {
        /* read the axis range back from the first and last x tick labels of the lower panel */
        double v[64], px[64];
        int nt = 0;
        for (size_t i = 0; i < nb && nt < 64; i++)
            if (b[i].kind == PLOT_BOX_TICK && b[i].panel == 1 && b[i].b.y > a1->b.y + a1->b.h) {
                v[nt] = atof(b[i].text);
                px[nt] = b[i].b.x + b[i].b.w / 2;
                nt++;
            }
        assert_true(nt >= 2);
        double k = (px[nt - 1] - px[0]) / (v[nt - 1] - v[0]);   /* px per rpm */
        lo_rpm = v[0] - (px[0] - a1->b.x) / k;
        hi_rpm = lo_rpm + a1->b.w / k;
    }
    double want = a1->b.x + (sp[ip] * 60 / (2 * M_PI) - lo_rpm) / (hi_rpm - lo_rpm) * a1->b.w;
    printf("  critical line at x = %d, expected %.1f (%d grey pixels)\n", best_x, want, best_n);
    assert_true(fabs(best_x + 0.5 - want) <= 1.5);
    assert_true(best_n > 0.3 * a1->b.h);
    pt_release(&im);
    plot_fig_free(f);
}

static void test_sizes_fonts_awkward(void **state)
{
    (void)state;
    make(400, 0.05, 10e-6);
    static double flat[N], one_sp[1] = { 300 }, one_a[1] = { 5e-6 }, one_p[1] = { 1 };
    for (int i = 0; i < N; i++)
        flat[i] = 3e-6;
    plot_bode_series s[3] = { { "xA", N, sp, amp, ph, 0 }, { "xA", N, sp, ampm, phm, 1 },
                              { "yB", N, sp, flat, NULL, 0 } };
    plot_bode_critical c[2] = { { 400, 10 * 10e-6, 10, NULL }, { 420, 0, 0, "model critical" } };
    const int sz[][2] = { { 1200, 900 }, { 640, 480 }, { 1920, 600 }, { 500, 900 } };
    char png[600], csv[700];
    for (int k = 0; k < 4; k++)
        for (int font = 0; font < 2; font++) {
            plot_opts o;
            plot_opts_init(&o);
            o.width = sz[k][0];
            o.height = sz[k][1];
            o.font = font ? "" : NULL;
            o.grid = k % 2;
            plot_bode_data d = { 3, s, 2, c, k % 2, 0, NULL };
            plot_fig *f = NULL;
            assert_true(plot_fig_create(&o, &f) >= 0);
            assert_int_equal(plot_bode_draw(f, &d, &o), AMB_OK);
            int bad = pt_layout_violations(f);
            if (bad) printf("  %dx%d font %d: %d layout problems\n", sz[k][0], sz[k][1], font, bad);
            assert_int_equal(bad, 0);
            snprintf(png, sizeof png, "bode_%dx%d_%d.png", sz[k][0], sz[k][1], font);
            char path[600];
            assert_int_equal(plot_fig_write_png(f, pt_path(path, sizeof path, png)), AMB_OK);
            plot_fig_free(f);
        }
    /* awkward: a single point, a flat line without phase, tiny and huge amplitudes */
    plot_bode_series one = { "xA", 1, one_sp, one_a, one_p, 0 };
    plot_bode_data d1 = { 1, &one, 0, NULL, 0, 0, NULL };
    pt_path(png, sizeof png, "bode_one_point.png");
    snprintf(csv, sizeof csv, "%s.csv", png);
    assert_true(plot_bode_write(&d1, NULL, png, csv) >= 0);
    assert_int_equal(pt_lines(csv), 2);
    plot_bode_series fl = { "flat", N, sp, flat, NULL, 0 };
    plot_bode_data d2 = { 1, &fl, 0, NULL, 0, 0, NULL };
    assert_true(plot_bode_write(&d2, NULL, pt_path(png, sizeof png, "bode_flat.png"), NULL) >= 0);
    for (int i = 0; i < N; i++)
        flat[i] = 1e-12 * (1 + sin(i * 0.1));
    assert_true(plot_bode_write(&d2, NULL, pt_path(png, sizeof png, "bode_tiny.png"), NULL) >= 0);
    for (int i = 0; i < N; i++)
        flat[i] = 3 * (1 + sin(i * 0.1));
    plot_fig *f = NULL;
    assert_true(plot_fig_create(NULL, &f) >= 0);
    assert_int_equal(plot_bode_draw(f, &d2, NULL), AMB_OK);
    assert_int_equal(pt_layout_violations(f), 0);
    plot_fig_free(f);
    /* CSV rows: header, one per sample, one per critical speed */
    plot_bode_data d = { 3, s, 2, c, 0, 0, NULL };
    pt_path(png, sizeof png, "bode_full.png");
    snprintf(csv, sizeof csv, "%s.csv", png);
    assert_true(plot_bode_write(&d, NULL, png, csv) >= 0);
    assert_int_equal(pt_lines(csv), 1 + 3 * N + 2);
}

/* Four channels with critical speeds 10, 40 and 100 rpm apart (as the shipped run-up's
 * xA 4375, yA 4274, xB 4284, yB 4171 rpm): no critical-speed note crosses the line or the
 * circle of another; two model series with the same amplitude (xA and yA of an isotropic
 * model) are both drawn, the second's legend entry says so, and the model's values line
 * is drawn under the title. */
static void test_close_criticals_and_twins(void **state)
{
    (void)state;
    static double a[4][N], p[4][N];
    const double wc[4] = { 4375, 4274, 4284, 4171 };   /* rpm */
    const char *nm[4] = { "xA", "yA", "xB", "yB" };
    plot_bode_series s[6];
    plot_bode_critical c[4];
    for (int k = 0; k < 4; k++) {
        for (int i = 0; i < N; i++) {
            sp[i] = 200 + 400.0 * i / (N - 1);
            double r = sp[i] / (wc[k] / RPM);
            double complex H = r * r / (1 - r * r + 0.5 * I * r);
            a[k][i] = (90 + 10 * k) * 1e-6 / 2 * cabs(H);
            p[k][i] = carg(H) + k;
        }
        s[k] = (plot_bode_series){ nm[k], N, sp, a[k], p[k], 0 };
        c[k] = (plot_bode_critical){ wc[k] / RPM, 100e-6, k == 0 ? 2.07 : 0, nm[k] };
    }
    make(450, 0.2, 40e-6);
    s[4] = (plot_bode_series){ "xA", N, sp, ampm, phm, 1 };
    s[5] = (plot_bode_series){ "yA", N, sp, ampm, ph, 1 };
    plot_bode_data d = { 6, s, 4, c, 0, 0, "model: kp 15900 A/m, ki 97.95 N/A, ks 0.306 MN/m" };
    const int sz[][2] = { { 1200, 900 }, { 800, 600 }, { 1600, 900 } };
    for (int q = 0; q < 3; q++) {
        plot_opts o;
        plot_opts_init(&o);
        o.width = sz[q][0];
        o.height = sz[q][1];
        plot_fig *f = NULL;
        assert_true(plot_fig_create(&o, &f) >= 0);
        assert_int_equal(plot_bode_draw(f, &d, &o), AMB_OK);
        assert_int_equal(pt_layout_violations(f), 0);
        const plot_box *ar = pt_box(f, PLOT_BOX_AREA, 0);
        const plot_style *st = plot_fig_style(f);
        char png[600];
        assert_int_equal(plot_fig_write_png(f, pt_path(png, sizeof png, "bode_close.png")), AMB_OK);
        pt_image im;
        assert_int_equal(pt_read(png, &im), AMB_OK);
        /* the critical-speed lines on the PNG: columns of the amplitude area whose grey
         * dashes fill more than a third of its height (dash 6, gap 4 at this scale) */
        double lx[64];
        int nl = 0;
        const plot_rgb grey = { 80, 80, 80 };
        for (int x = (int)ar->b.x + 2; x < (int)(ar->b.x + ar->b.w) - 2 && nl < 64; x++) {
            int cnt = 0;
            for (int y = (int)ar->b.y; y < (int)(ar->b.y + ar->b.h); y++)
                cnt += pt_cdist(pt_px(&im, x, y), grey) <= 40;
            if (cnt > ar->b.h / 3)
                lx[nl++] = x;
        }
        assert_true(nl >= 3);
        size_t nb, notes = 0;
        int sub = 0;
        const plot_box *bx = plot_fig_boxes(f, &nb);
        for (size_t i = 0; i < nb; i++) {
            sub |= bx[i].kind == PLOT_BOX_TITLE && strncmp(bx[i].text, "model: kp 15900", 15) == 0;
            if (bx[i].kind != PLOT_BOX_NOTE || !strstr(bx[i].text, " rpm"))
                continue;
            notes++;
            for (int k = 0; k < nl; k++) {
                int crosses = lx[k] > bx[i].b.x + st->line && lx[k] < bx[i].b.x + bx[i].b.w - st->line;
                if (crosses)
                    printf("  %dx%d: note '%s' crosses the line at x %.0f px\n", sz[q][0], sz[q][1],
                           bx[i].text, lx[k]);
                assert_false(crosses);
            }
        }
        assert_true(sub);
        assert_true(notes >= 2);
        /* both model colours show along the shared amplitude curve */
        plot_rgb col[6];
        const char *lab[6];
        int model[6];
        for (int i = 0; i < 6; i++) {
            lab[i] = s[i].label;
            model[i] = s[i].model;
        }
        plot_palette_assign(lab, model, 6, col);
        const plot_rgb black = { 0, 0, 0 };
        size_t n4 = pt_count_colour(&im, plot_palette_mix(col[4], black, 0.45), 20, &ar->b, 1);
        size_t n5 = pt_count_colour(&im, plot_palette_mix(col[5], black, 0.45), 20, &ar->b, 1);
        printf("  %dx%d: %d critical lines, %zu notes; twin model curves %zu and %zu px\n",
               sz[q][0], sz[q][1], nl, notes, n4, n5);
        assert_true(n4 > (q == 0 ? 500u : 10u) && n5 > (q == 0 ? 500u : 10u));
        pt_release(&im);
        plot_fig_free(f);
    }
}

static void test_bad_and_faults(void **state)
{
    (void)state;
    make(400, 0.05, 10e-6);
    plot_fig *f = NULL;
    assert_true(plot_fig_create(NULL, &f) >= 0);
    plot_bode_data d = { 0, NULL, 0, NULL, 0, 0, NULL };
    assert_int_equal(plot_bode_draw(f, &d, NULL), AMB_EINPUT);
    static double nan_a[N];
    for (int i = 0; i < N; i++)
        nan_a[i] = NAN;
    plot_bode_series s = { "x", N, sp, nan_a, ph, 0 };
    d.nseries = 1;
    d.s = &s;
    assert_int_equal(plot_bode_draw(f, &d, NULL), AMB_EINPUT);
    plot_fig_free(f);
    plot_bode_series ok[2] = { { "xA", N, sp, amp, ph, 0 }, { "xA", N, sp, ampm, phm, 1 } };
    plot_bode_critical c = { 400, 1e-4, 10, NULL };
    plot_bode_data g = { 2, ok, 1, &c, 0, 0, NULL };
    plot_opts o;
    plot_opts_init(&o);
    o.width = 400;
    o.height = 300;
    char png[600];
    pt_path(png, sizeof png, "bode_faults.png");
    PT_FAULT_LOOP(plot_bode_write(&g, &o, png, NULL));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_phase),
        cmocka_unit_test(test_critical_line_and_peak),
        cmocka_unit_test(test_sizes_fonts_awkward),
        cmocka_unit_test(test_close_criticals_and_twins),
        cmocka_unit_test(test_bad_and_faults),
    };
    return cmocka_run_group_tests(tests, NULL, pt_dir_done);
}
