/* plot_test_util.h - shared checks for the tests of plots/: where pictures go, decoding
 * them, and the layout rules every picture must keep (no text box overlaps another, none
 * leaves the figure, titles stay out of data areas). Included by tests/unit/test_plot_*.c
 * after cmocka.h. */
#ifndef PLOT_TEST_UTIL_H
#define PLOT_TEST_UTIL_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "amb_base.h"
#include "canvas.h"
#include "plot_fig.h"

#if defined(__GNUC__)
#define PT_UNUSED __attribute__((unused))
#else
#define PT_UNUSED
#endif

/* A directory for the pictures: $AMBKIT_PLOT_KEEP if set (kept, to look at them), else
 * a fresh temporary one removed by pt_dir_done. */
static char pt_dir_buf[512];
static int pt_keep;

static PT_UNUSED const char *pt_dir(void)
{
    if (pt_dir_buf[0])
        return pt_dir_buf;
    const char *k = getenv("AMBKIT_PLOT_KEEP");
    if (k && k[0]) {
        snprintf(pt_dir_buf, sizeof pt_dir_buf, "%s", k);
        pt_keep = 1;
        return pt_dir_buf;
    }
    const char *t = getenv("TMPDIR");
    snprintf(pt_dir_buf, sizeof pt_dir_buf, "%s/ambkit-plot-XXXXXX", t && t[0] ? t : "/tmp");
    if (!mkdtemp(pt_dir_buf))
        pt_dir_buf[0] = 0;
    return pt_dir_buf;
}

static PT_UNUSED const char *pt_path(char *buf, size_t len, const char *name)
{
    snprintf(buf, len, "%s/%s", pt_dir(), name);
    return buf;
}

/* Remove what the tests wrote (unless kept). */
static PT_UNUSED int pt_dir_done(void **state)
{
    (void)state;
    if (!pt_dir_buf[0] || pt_keep)
        return 0;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", pt_dir_buf);
    if (system(cmd) != 0)
        return -1;
    pt_dir_buf[0] = 0;
    return 0;
}

/* The layout rules. Returns the number of violations and prints each. */
static PT_UNUSED int pt_layout_violations(const plot_fig *f)
{
    size_t n;
    const plot_box *b = plot_fig_boxes(f, &n);
    double W = plot_fig_width(f), H = plot_fig_height(f);
    canvas_box all = { 0, 0, W, H };
    int bad = 0;
    for (size_t i = 0; i < n; i++) {
        if (!plot_box_inside(&b[i].b, &all, 0.5)) {
            printf("  box '%s' (kind %d) at %.0f,%.0f %.0fx%.0f leaves the %gx%g figure\n",
                   b[i].text, b[i].kind, b[i].b.x, b[i].b.y, b[i].b.w, b[i].b.h, W, H);
            bad++;
        }
        if (b[i].kind == PLOT_BOX_AREA)
            continue;
        for (size_t j = i + 1; j < n; j++) {
            if (b[j].kind == PLOT_BOX_AREA) {
                /* titles and axis titles stay out of data areas */
                if ((b[i].kind == PLOT_BOX_TITLE || b[i].kind == PLOT_BOX_AXIS_TITLE) &&
                    plot_box_overlap(&b[i].b, &b[j].b, 1.0)) {
                    printf("  '%s' (kind %d) enters data area %zu\n", b[i].text, b[i].kind, j);
                    bad++;
                }
                continue;
            }
            if (plot_box_overlap(&b[i].b, &b[j].b, 0.5)) {
                printf("  '%s' (kind %d) overlaps '%s' (kind %d)\n", b[i].text, b[i].kind,
                       b[j].text, b[j].kind);
                bad++;
            }
        }
        /* earlier areas too */
        if (b[i].kind == PLOT_BOX_TITLE || b[i].kind == PLOT_BOX_AXIS_TITLE)
            for (size_t j = 0; j < i; j++)
                if (b[j].kind == PLOT_BOX_AREA && plot_box_overlap(&b[i].b, &b[j].b, 1.0)) {
                    printf("  '%s' (kind %d) enters data area %zu\n", b[i].text, b[i].kind, j);
                    bad++;
                }
    }
    return bad;
}

/* Picture options of a size (px), with DejaVu Sans or (hershey) OpenCV's Hershey font. */
static PT_UNUSED plot_opts pt_opts(int width, int height, int hershey)
{
    plot_opts o;
    plot_opts_init(&o);
    o.width = width;
    o.height = height;
    o.font = hershey ? "" : NULL;
    return o;
}

/* Count the recorded boxes of a kind (panel < -1: any panel). */
static PT_UNUSED size_t pt_count_boxes(const plot_fig *f, plot_box_kind kind, int panel)
{
    size_t n, c = 0;
    const plot_box *b = plot_fig_boxes(f, &n);
    for (size_t i = 0; i < n; i++)
        if (b[i].kind == kind && (panel < -1 || b[i].panel == panel))
            c++;
    return c;
}

/* The k-th recorded box of a kind, or NULL. */
static PT_UNUSED const plot_box *pt_box(const plot_fig *f, plot_box_kind kind, size_t k)
{
    size_t n;
    const plot_box *b = plot_fig_boxes(f, &n);
    for (size_t i = 0; i < n; i++)
        if (b[i].kind == kind && k-- == 0)
            return &b[i];
    return NULL;
}

/* Decoded PNG. */
typedef struct pt_image {
    int w, h;
    unsigned char *rgb;
} pt_image;

static PT_UNUSED int pt_read(const char *path, pt_image *im)
{
    return canvas_png_read(path, &im->w, &im->h, &im->rgb);
}

static PT_UNUSED void pt_release(pt_image *im)
{
    amb_free(im->rgb);
    im->rgb = NULL;
}

static PT_UNUSED plot_rgb pt_px(const pt_image *im, int x, int y)
{
    const unsigned char *p = im->rgb + ((size_t)y * im->w + x) * 3;
    plot_rgb c = { p[0], p[1], p[2] };
    return c;
}

/* Colour distance (max over channels). */
static PT_UNUSED int pt_cdist(plot_rgb a, plot_rgb b)
{
    int d = abs(a.r - b.r), e = abs(a.g - b.g), g = abs(a.b - b.b);
    return d > e ? (d > g ? d : g) : (e > g ? e : g);
}

/* Pixels within tol of colour c inside (inside = 1) or outside (0) box r. */
static PT_UNUSED size_t pt_count_colour(const pt_image *im, plot_rgb c, int tol,
                                        const canvas_box *r, int inside)
{
    size_t n = 0;
    for (int y = 0; y < im->h; y++)
        for (int x = 0; x < im->w; x++) {
            int in = r ? (x + 0.5 >= r->x && x + 0.5 <= r->x + r->w && y + 0.5 >= r->y &&
                          y + 0.5 <= r->y + r->h) : 1;
            if (in == inside && pt_cdist(pt_px(im, x, y), c) <= tol)
                n++;
        }
    return n;
}

/* Lines in a text file. */
static PT_UNUSED long pt_lines(const char *path)
{
    FILE *f = fopen(path, "r");
    long n = 0;
    int c;
    if (!f)
        return -1;
    while ((c = fgetc(f)) != EOF)
        n += c == '\n';
    fclose(f);
    return n;
}


/* Fail allocation k = 0, 1, ... until CALL (an expression giving a status) succeeds;
 * every failure must be AMB_ENOMEM (ASan proves nothing leaks on the way out). */
#define PT_FAULT_LOOP(CALL)                                                  \
    do {                                                                     \
        int pt_rc_ = AMB_ENOMEM;                                             \
        for (long pt_k_ = 0; pt_k_ < 5000 && pt_rc_ == AMB_ENOMEM; pt_k_++) { \
            amb_alloc_fail_after(pt_k_);                                     \
            pt_rc_ = (CALL);                                                 \
            amb_alloc_fail_after(-1);                                        \
            assert_true(pt_rc_ == AMB_ENOMEM || pt_rc_ >= 0);                \
        }                                                                    \
        assert_true(pt_rc_ >= 0);                                            \
    } while (0)

/* PT_FAULT_LOOP for a draw function on a fresh figure each time, made outside the
 * fault window: fail allocation k = 0, 1, ... of the draw until it succeeds; every
 * failure must be AMB_ENOMEM (and free cleanly, which ASan checks). */
typedef int (*pt_draw_fn)(plot_fig *f, const void *data);

static PT_UNUSED void pt_alloc_faults(pt_draw_fn draw, const void *data)
{
    for (int k = 0;; k++) {
        assert_true(k < 500);
        plot_fig *f = NULL;
        assert_true(plot_fig_create(NULL, &f) >= 0);
        amb_alloc_fail_after(k);
        int rc = draw(f, data);
        amb_alloc_fail_after(-1);
        plot_fig_free(f);
        if (rc == AMB_OK)
            break;
        assert_int_equal(rc, AMB_ENOMEM);
    }
}

#endif
