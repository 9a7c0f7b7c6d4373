/* plot_fullspec.c - one two-sided full spectrum with its +-nX order lines. */
#include "plot_fullspec.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_axes.h"
#include "plot_csv.h"
#include "plot_draw.h"
#include "plot_order_label.h"
#include "plot_palette.h"
#include "plot_units.h"

static const plot_rgb INK = { 34, 34, 34 };
static const plot_rgb GREY = { 120, 120, 120 };

static int check(const plot_fullspec_data *d)
{
    if (!d || !d->amp || d->nbin == 0 || !(d->df > 0) || !(d->fmax > 0) || !isfinite(d->f0) ||
        d->norder > PLOT_FULLSPEC_MAX_ORDERS)
        return AMB_EINPUT;
    return AMB_OK;
}

/* The order lines +-nX, dashed, labelled at the top of the area. */
static int order_lines(plot_fig *f, const plot_axes *a, const plot_fullspec_data *d)
{
    const plot_style *st = plot_fig_style(f);
    plot_line ln = { plot_palette_series(1), st->line_thin, 6 * st->scale + 2, 6 * st->scale + 3 };
    for (size_t k = 0; isfinite(d->speed) && k < d->norder; k++)
        for (int sgn = 1; sgn >= -1; sgn -= 2) {
            double fo = sgn * d->order[k] * d->speed * PLOT_HZ_PER_RAD_S;
            if (fabs(fo) > d->fmax)
                continue;
            double x[2] = { fo, fo }, y[2] = { a->y.lo / a->y.scale, a->y.hi / a->y.scale };
            int rc = plot_draw_series(f, a, x, y, 2, &ln);
            if (rc != AMB_OK)
                return rc;
            char lab[24];
            plot_order_label_text(sgn * d->order[k], lab, sizeof lab);
            double px = plot_axes_px(a, fo), g = st->pad;
            plot_anchor an[] = {
                { px + g, a->area.y + g, CANVAS_LEFT, CANVAS_TOP },
                { px - g, a->area.y + g, CANVAS_RIGHT, CANVAS_TOP },
                { px + g, a->area.y + 4 * g, CANVAS_LEFT, CANVAS_TOP },
                { px - g, a->area.y + 4 * g, CANVAS_RIGHT, CANVAS_TOP },
            };
            if ((rc = plot_fig_tag(f, lab, st->font_tick, INK, a->panel, an, 4, &a->area,
                                   NULL)) != AMB_OK)
                return rc;
        }
    return AMB_OK;
}

int plot_fullspec_draw(plot_fig *f, const plot_fullspec_data *d, const plot_opts *o)
{
    int rc = check(d);
    if (rc != AMB_OK)
        return rc;
    const plot_style *st = plot_fig_style(f);
    double amax = 0;
    for (size_t j = 0; j < d->nbin; j++) {
        double fj = d->f0 + (double)j * d->df;
        if (fabs(fj) <= d->fmax && isfinite(d->amp[j]))
            amax = fmax(amax, d->amp[j]);
    }
    char title[256];
    if (o && o->title)
        snprintf(title, sizeof title, "%s", o->title);
    else if (isfinite(d->speed))
        snprintf(title, sizeof title, "Full spectrum of station %s (x + iy) at %.0f rpm, t = %.2f s",
                 d->station ? d->station : "", d->speed * PLOT_RPM_PER_RAD_S, d->t);
    else
        snprintf(title, sizeof title, "Full spectrum of station %s (x + iy), t = %.2f s",
                 d->station ? d->station : "", d->t);
    double below, ascale;
    if ((rc = plot_fig_title(f, title, &below)) != AMB_OK)
        return rc;
    const char *aunit = plot_units_length(amax, &ascale);
    canvas_box box = { st->pad, below, plot_fig_width(f) - 2 * st->pad,
                       plot_fig_height(f) - below - st->pad };
    plot_axes a;
    plot_axes_init(&a, &box, plot_fig_new_panel(f));
    a.grid = o ? o->grid : 0;
    plot_axis_set(&a.x, -d->fmax, d->fmax, 1,
                  "Frequency (\u2212 backward whirl, + forward)", "Hz", PLOT_AX_FIXED);
    plot_axis_set(&a.y, 0, amax > 0 ? amax * 1.15 : 1e-6, ascale, "Whirl radius 0-pk", aunit,
                  PLOT_AX_FIXED);
    if ((rc = plot_axes_layout(&a, f)) != AMB_OK || (rc = plot_axes_draw(&a, f)) != AMB_OK)
        return rc;
    /* 0 Hz: the boundary between backward and forward */
    plot_line zl = { GREY, st->line_thin, 0, 0 };
    double zx[2] = { 0, 0 }, zy[2] = { a.y.lo / a.y.scale, a.y.hi / a.y.scale };
    if ((rc = plot_draw_series(f, &a, zx, zy, 2, &zl)) != AMB_OK ||
        (rc = order_lines(f, &a, d)) != AMB_OK)
        return rc;
    double *x = amb_alloc(d->nbin, sizeof *x);
    if (!x)
        return AMB_ENOMEM;
    for (size_t j = 0; j < d->nbin; j++)
        x[j] = d->f0 + (double)j * d->df;
    plot_line ln = { plot_palette_series(0), st->line, 0, 0 };
    rc = plot_draw_series(f, &a, x, d->amp, d->nbin, &ln);
    amb_free(x);
    if (rc != AMB_OK)
        return rc;
    /* which side is which, in the upper corners */
    double g = st->pad;
    plot_anchor l[] = { { a.area.x + g, a.area.y + 6 * g, CANVAS_LEFT, CANVAS_TOP },
                        { a.area.x + g, a.area.y + 10 * g, CANVAS_LEFT, CANVAS_TOP } };
    plot_anchor r[] = { { a.area.x + a.area.w - g, a.area.y + 6 * g, CANVAS_RIGHT, CANVAS_TOP },
                        { a.area.x + a.area.w - g, a.area.y + 10 * g, CANVAS_RIGHT, CANVAS_TOP } };
    if ((rc = plot_fig_tag(f, "\u2190 backward", st->font_tick, GREY, a.panel, l, 2, &a.area,
                           NULL)) != AMB_OK ||
        (rc = plot_fig_tag(f, "forward \u2192", st->font_tick, GREY, a.panel, r, 2, &a.area,
                           NULL)) != AMB_OK)
        return rc;
    return plot_axes_frame(&a, f);
}

static int draw_fn(plot_fig *f, const void *d, const plot_opts *o)
{
    return plot_fullspec_draw(f, d, o);
}

static int csv_rows(FILE *f, const void *data)
{
    const plot_fullspec_data *d = data;
    fprintf(f, "# full spectrum of station %s: negative frequencies backward whirl, positive "
            "forward; amplitude = the whirl circle's radius, 0-pk\n", d->station ? d->station : "");
    fprintf(f, "frequency[Hz],amplitude[um]\n");
    for (size_t j = 0; j < d->nbin; j++) {
        double fj = d->f0 + (double)j * d->df;
        if (fabs(fj) <= d->fmax)
            fprintf(f, "%.9g,%.9g\n", fj, d->amp[j] * 1e6);
    }
    return AMB_OK;
}

int plot_fullspec_csv(const plot_fullspec_data *d, const char *path)
{
    int rc = check(d);
    return rc != AMB_OK ? rc : plot_csv_write(path, csv_rows, d);
}

int plot_fullspec_write(const plot_fullspec_data *d, const plot_opts *o, const char *png,
                        const char *csv)
{
    int rc = check(d);
    return rc != AMB_OK ? rc : plot_fig_write(o, draw_fn, csv_rows, d, png, csv);
}
