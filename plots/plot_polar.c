/* plot_polar.c - 1X vector tips on a polar grid, speeds along the curve. */
#include "plot_polar.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_axes.h"
#include "plot_draw.h"
#include "plot_legend.h"
#include "plot_units.h"

#define MAX_SERIES 16

static const plot_rgb RING = { 200, 200, 200 };
static const plot_rgb RING_OUT = { 90, 90, 90 };
static const plot_rgb INK = { 34, 34, 34 };
static const plot_rgb SPEED = { 60, 60, 60 };

static int check(const plot_polar_data *d)
{
    if (!d || !d->s || d->nseries == 0 || d->nseries > MAX_SERIES || !(d->label_step >= 0))
        return AMB_EINPUT;
    size_t good = 0;
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_polar_series *s = &d->s[i];
        if (s->n && (!s->speed || !s->amp || !s->phase))
            return AMB_EINPUT;
        for (size_t k = 0; k < s->n; k++)
            good += isfinite(s->amp[k]) && isfinite(s->phase[k]);
    }
    return good ? AMB_OK : AMB_EINPUT;
}

static double ang(const plot_polar_data *d, double phase) { return d->lag ? -phase : phase; }

int plot_polar_draw(plot_fig *f, const plot_polar_data *d, const plot_opts *o)
{
    int rc = check(d);
    if (rc != AMB_OK)
        return rc;
    const plot_style *st = plot_fig_style(f);
    canvas *cv = plot_fig_canvas(f);
    double *xs[MAX_SERIES] = { 0 }, *ys[MAX_SERIES] = { 0 };
    double amax = 0, s0 = INFINITY, s1 = -INFINITY;
    rc = AMB_ENOMEM;
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_polar_series *s = &d->s[i];
        xs[i] = amb_alloc(s->n ? s->n : 1, sizeof *xs[i]);
        ys[i] = amb_alloc(s->n ? s->n : 1, sizeof *ys[i]);
        if (!xs[i] || !ys[i])
            goto done;
        for (size_t k = 0; k < s->n; k++) {
            double a = ang(d, s->phase[k]);
            xs[i][k] = s->amp[k] * cos(a);
            ys[i][k] = s->amp[k] * sin(a);
            if (isfinite(s->amp[k]) && isfinite(a))
                amax = fmax(amax, fabs(s->amp[k]));
            if (isfinite(s->speed[k]) && !s->model) {
                s0 = fmin(s0, s->speed[k]);
                s1 = fmax(s1, s->speed[k]);
            }
        }
    }
    if (!(amax > 0))
        amax = 1e-6;
    double scale;
    const char *unit = plot_units_length(amax, &scale);
    double ring = plot_ticks_step(amax * scale, 4);
    double rmax = ceil(amax * scale / ring - 1e-9) * ring;   /* display units */
    char title[256];
    if (o && o->title)
        snprintf(title, sizeof title, "%s", o->title);
    else if (d->nseries == 1 && d->s[0].label)
        snprintf(title, sizeof title, "1X polar plot of %s (phase %s, counter-clockwise from 0\u00b0)",
                 d->s[0].label, d->lag ? "lag" : "lead");
    else
        snprintf(title, sizeof title, "1X polar plot (phase %s, counter-clockwise from 0\u00b0)",
                 d->lag ? "lag" : "lead");
    double below;
    if ((rc = plot_fig_title(f, title, &below)) != AMB_OK)
        goto done;
    canvas_box cell = { st->pad, below, plot_fig_width(f) - 2 * st->pad,
                        plot_fig_height(f) - below - st->pad };
    /* room around the outer ring for the angle labels */
    canvas_box lb;
    if ((rc = canvas_text_measure(cv, "330\u00b0", st->font_tick, &lb)) != AMB_OK)
        goto done;
    double side = fmin(cell.w, cell.h), margin = lb.w + 2 * st->pad;
    double rpx = side / 2 - margin - st->pad;
    if (rpx < 20) {
        rc = AMB_EINPUT;
        goto done;
    }
    double R = rmax / scale * (side / 2) / rpx;   /* SI half-range of the square */
    plot_axes a;
    plot_axes_init(&a, &cell, plot_fig_new_panel(f));
    a.equal = 1;
    plot_axis_set(&a.x, -R, R, 1, "", "", PLOT_AX_HIDDEN | PLOT_AX_NOFRAME);
    plot_axis_set(&a.y, -R, R, 1, "", "", PLOT_AX_HIDDEN);
    if ((rc = plot_axes_layout(&a, f)) != AMB_OK || (rc = plot_axes_draw(&a, f)) != AMB_OK)
        goto done;
    double cx = plot_axes_px(&a, 0), cy = plot_axes_py(&a, 0);
    double k = a.area.w / (2 * R);   /* px per m */
    double rout = rmax / scale * k;
    canvas_clip(cv, NULL);
    /* spokes and rings */
    for (int deg = 0; deg < 360; deg += 30) {
        double t = deg / PLOT_DEG_PER_RAD;
        canvas_line(cv, cx, cy, cx + rout * cos(t), cy - rout * sin(t), RING, st->line_thin);
    }
    int nring = (int)lround(rmax / ring);
    for (int r = 1; r <= nring; r++)
        canvas_circle(cv, cx, cy, r * ring / scale * k, r == nring ? RING_OUT : RING,
                      r == nring ? st->frame : st->line_thin);
    for (int deg = 0; deg < 360; deg += 30) {
        double t = deg / PLOT_DEG_PER_RAD, rr = rout + st->pad;
        char lab[16];
        snprintf(lab, sizeof lab, "%d\u00b0", deg);
        int ha = fabs(cos(t)) < 0.3 ? CANVAS_CENTER : cos(t) > 0 ? CANVAS_LEFT : CANVAS_RIGHT;
        int va = fabs(sin(t)) < 0.3 ? CANVAS_MIDDLE : sin(t) > 0 ? CANVAS_BOTTOM : CANVAS_TOP;
        if ((rc = plot_fig_text(f, lab, cx + rr * cos(t), cy - rr * sin(t), st->font_tick, ha, va, 0,
                                INK, PLOT_BOX_TICK, a.panel, NULL)) != AMB_OK)
            goto done;
    }
    /* data */
    plot_legend_entry e[MAX_SERIES];
    plot_xy data[MAX_SERIES];
    char lab[MAX_SERIES][80];
    plot_rgb col[MAX_SERIES];
    {
        const char *labs[MAX_SERIES];
        int model[MAX_SERIES];
        for (size_t i = 0; i < d->nseries; i++) {
            labs[i] = d->s[i].label;
            model[i] = d->s[i].model;
        }
        plot_palette_assign(labs, model, d->nseries, col);
    }
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_polar_series *s = &d->s[i];
        /* a model: dashed, darker and thinner, so it shows on top of a measurement it
         * matches */
        const plot_rgb black = { 0, 0, 0 };
        plot_line ln = { s->model ? plot_palette_mix(col[i], black, 0.45) : col[i],
                         s->model ? fmax(1, 0.7 * st->line) : st->line,
                         s->model ? 10 * st->scale + 3 : 0, s->model ? 6 * st->scale + 3 : 0 };
        if ((rc = plot_draw_series(f, &a, xs[i], ys[i], s->n, &ln)) != AMB_OK)
            goto done;
        data[i] = (plot_xy){ xs[i], ys[i], s->n };
        snprintf(lab[i], sizeof lab[i], "%s%s", s->label ? s->label : "", s->model ? " model" : "");
        e[i] = (plot_legend_entry){ lab[i], PLOT_SW_LINE, ln, PLOT_MK_NONE };
    }
    /* ring labels along the spoke where they hide the least data */
    {
        static const double cand_deg[] = { 75, 105, 255, 285, 15, 165, 195, 345 };
        int best = 0;
        size_t bestc = (size_t)-1;
        for (int c = 0; c < 8; c++) {
            size_t cov = 0;
            double t = cand_deg[c] / PLOT_DEG_PER_RAD;
            for (int r = 1; r <= nring; r++) {
                double rr = r * ring / scale * k;
                canvas_box b = { cx + rr * cos(t) - 2 * st->font_tick, cy - rr * sin(t) - st->font_tick,
                                 4 * st->font_tick, 2 * st->font_tick };
                cov += plot_xy_covered(&a, data, d->nseries, &b);
            }
            if (cov < bestc) {
                bestc = cov;
                best = c;
            }
        }
        double t = cand_deg[best] / PLOT_DEG_PER_RAD;
        for (int r = 1; r <= nring; r++) {
            char rl[48];
            double rr = r * ring / scale * k;
            snprintf(rl, sizeof rl, "%g %s", r * ring, unit);
            plot_anchor an = { cx + rr * cos(t), cy - rr * sin(t), CANVAS_CENTER, CANVAS_MIDDLE };
            if ((rc = plot_fig_tag(f, rl, st->font_small, SPEED, a.panel, &an, 1, &a.area, NULL)) != AMB_OK)
                goto done;
        }
    }
    /* speeds along the first measured series */
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_polar_series *s = &d->s[i];
        if (s->model || s->n < 2 || !(s1 > s0))
            continue;
        double step = d->label_step > 0 ? d->label_step * PLOT_RPM_PER_RAD_S
                                        : plot_ticks_step((s1 - s0) * PLOT_RPM_PER_RAD_S, 8);
        double r0 = s0 * PLOT_RPM_PER_RAD_S, r1 = s1 * PLOT_RPM_PER_RAD_S;
        for (double v = ceil(r0 / step - 1e-9) * step; v <= r1 + 1e-9 * step; v += step) {
            double sv = v / PLOT_RPM_PER_RAD_S;
            for (size_t j = 0; j + 1 < s->n; j++) {
                double a0 = s->speed[j], a1 = s->speed[j + 1];
                if (!((a0 <= sv && sv <= a1) || (a1 <= sv && sv <= a0)) || a0 == a1)
                    continue;
                double t = (sv - a0) / (a1 - a0);
                double x = xs[i][j] + t * (xs[i][j + 1] - xs[i][j]), y = ys[i][j] + t * (ys[i][j + 1] - ys[i][j]);
                double px = plot_axes_px(&a, x), py = plot_axes_py(&a, y);
                if (!isfinite(px) || !isfinite(py))
                    break;
                plot_draw_marker_px(cv, px, py, PLOT_MK_DOT, st->marker * 0.7, SPEED, st->line);
                char sl[32];
                snprintf(sl, sizeof sl, "%.0f rpm", v);
                double ux = px - cx, uy = py - cy, ul = hypot(ux, uy), g = st->pad + st->marker;
                if (ul < 1) { ux = 1; uy = 0; ul = 1; }
                ux /= ul;
                uy /= ul;
                plot_anchor an[] = {
                    { px + ux * g, py + uy * g, ux >= 0 ? CANVAS_LEFT : CANVAS_RIGHT, uy >= 0 ? CANVAS_TOP : CANVAS_BOTTOM },
                    { px - ux * g, py - uy * g, ux >= 0 ? CANVAS_RIGHT : CANVAS_LEFT, uy >= 0 ? CANVAS_BOTTOM : CANVAS_TOP },
                    { px + g, py, CANVAS_LEFT, CANVAS_MIDDLE }, { px - g, py, CANVAS_RIGHT, CANVAS_MIDDLE },
                    { px, py - g, CANVAS_CENTER, CANVAS_BOTTOM }, { px, py + g, CANVAS_CENTER, CANVAS_TOP },
                    { px + g, py - g, CANVAS_LEFT, CANVAS_BOTTOM }, { px - g, py - g, CANVAS_RIGHT, CANVAS_BOTTOM },
                    { px + g, py + g, CANVAS_LEFT, CANVAS_TOP }, { px - g, py + g, CANVAS_RIGHT, CANVAS_TOP },
                };
                if ((rc = plot_note_clear(f, &a, sl, st->font_small, SPEED, an, 10, data, d->nseries,
                                          NULL)) != AMB_OK)
                    goto done;
                break;
            }
        }
        break;
    }
    if (d->nseries > 1 && (rc = plot_legend_draw(f, &a, e, d->nseries, data, d->nseries, NULL)) != AMB_OK)
        goto done;
    rc = AMB_OK;
done:
    for (size_t i = 0; i < MAX_SERIES; i++) {
        amb_free(xs[i]);
        amb_free(ys[i]);
    }
    return rc;
}

static int draw_fn(plot_fig *f, const void *d, const plot_opts *o)
{
    return plot_polar_draw(f, d, o);
}

static int csv_rows(FILE *f, const void *data)
{
    const plot_polar_data *d = data;
    fprintf(f, "series,kind,speed[rpm],amplitude[um],phase_%s[deg],x[um],y[um]\n",
            d->lag ? "lag" : "lead");
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_polar_series *s = &d->s[i];
        for (size_t k = 0; k < s->n; k++) {
            double a = ang(d, s->phase[k]);
            fprintf(f, "%s,%s,%.9g,%.9g,%.9g,%.9g,%.9g\n", s->label ? s->label : "",
                    s->model ? "model" : "measured", s->speed[k] * PLOT_RPM_PER_RAD_S,
                    s->amp[k] * 1e6, a * PLOT_DEG_PER_RAD, s->amp[k] * cos(a) * 1e6,
                    s->amp[k] * sin(a) * 1e6);
        }
    }
    return AMB_OK;
}

int plot_polar_csv(const plot_polar_data *d, const char *path)
{
    int rc = check(d);
    return rc != AMB_OK ? rc : plot_csv_write(path, csv_rows, d);
}

int plot_polar_write(const plot_polar_data *d, const plot_opts *o, const char *png,
                     const char *csv)
{
    return plot_fig_write(o, draw_fn, csv_rows, d, png, csv);
}
