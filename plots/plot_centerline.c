/* plot_centerline.c - mean shaft positions in their clearance circles along a run. */
#include "plot_centerline.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_axes.h"
#include "plot_draw.h"
#include "plot_legend.h"
#include "plot_ticks.h"
#include "plot_units.h"

static const plot_rgb CLEAR = { 80, 80, 80 };
static const plot_rgb AXIS0 = { 190, 190, 190 };
static const plot_rgb SPEED = { 60, 60, 60 };

static int check(const plot_centerline_data *d)
{
    if (!d || !d->st || d->nstation == 0 || d->nstation > PLOT_CENTERLINE_MAX || !d->speed)
        return AMB_EINPUT;
    size_t good = 0;
    for (size_t s = 0; s < d->nstation; s++) {
        if ((d->n && (!d->st[s].x || !d->st[s].y)) || !(d->st[s].clearance >= 0))
            return AMB_EINPUT;
        for (size_t i = 0; i < d->n; i++)
            good += isfinite(d->st[s].x[i]) && isfinite(d->st[s].y[i]);
    }
    return good ? AMB_OK : AMB_EINPUT;
}

/* The half-range of every panel: 1.08 times the largest clearance or position, rounded
 * up to a multiple of a nice step. */
static double half_range(const plot_centerline_data *d)
{
    double R = 0;
    for (size_t s = 0; s < d->nstation; s++) {
        R = fmax(R, d->st[s].clearance);
        for (size_t i = 0; i < d->n; i++)
            if (isfinite(d->st[s].x[i]) && isfinite(d->st[s].y[i]))
                R = fmax(R, hypot(d->st[s].x[i], d->st[s].y[i]));
    }
    R = R > 0 ? R * 1.08 : 1e-6;
    double scale;
    plot_units_length(R, &scale);
    double step = plot_ticks_step(2 * R * scale, 4);
    return ceil(R * scale / step - 1e-9) * step / scale;
}

/* Speed labels at nice speeds along the path: a dot at each, the label beside it; one
 * label with the speed range where the path stays within a marker (a shaft held still). */
static int speed_labels(plot_fig *f, const plot_axes *a, const plot_centerline_data *d, size_t s,
                        const plot_xy *data)
{
    const plot_style *st = plot_fig_style(f);
    double s0 = INFINITY, s1 = -INFINITY;
    for (size_t i = 0; i < d->n; i++)
        if (isfinite(d->speed[i])) {
            s0 = fmin(s0, d->speed[i]);
            s1 = fmax(s1, d->speed[i]);
        }
    if (!(s1 > s0))
        return AMB_OK;
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (size_t j = 0; j < d->n; j++) {             /* the path's extent on the picture */
        double px = plot_axes_px(a, d->st[s].x[j]), py = plot_axes_py(a, d->st[s].y[j]);
        if (isfinite(px) && isfinite(py)) {
            x0 = fmin(x0, px), x1 = fmax(x1, px), y0 = fmin(y0, py), y1 = fmax(y1, py);
        }
    }
    if (x1 - x0 < st->marker && y1 - y0 < st->marker) {   /* it stands still: one label */
        double px = 0.5 * (x0 + x1), py = 0.5 * (y0 + y1), g = st->pad + st->marker;
        char sl[64];
        snprintf(sl, sizeof sl, "%.0f to %.0f rpm", s0 * PLOT_RPM_PER_RAD_S,
                 s1 * PLOT_RPM_PER_RAD_S);
        plot_anchor an[] = {
            { px + g, py, CANVAS_LEFT, CANVAS_MIDDLE }, { px - g, py, CANVAS_RIGHT, CANVAS_MIDDLE },
            { px, py - g, CANVAS_CENTER, CANVAS_BOTTOM }, { px, py + g, CANVAS_CENTER, CANVAS_TOP },
        };
        return plot_note_clear(f, a, sl, st->font_small, SPEED, an, 4, data, 1, NULL);
    }
    double step = plot_ticks_step((s1 - s0) * PLOT_RPM_PER_RAD_S, 5);
    for (double v = ceil(s0 * PLOT_RPM_PER_RAD_S / step - 1e-9) * step;
         v <= s1 * PLOT_RPM_PER_RAD_S + 1e-9 * step; v += step) {
        double sv = v / PLOT_RPM_PER_RAD_S;
        for (size_t j = 0; j + 1 < d->n; j++) {
            double a0 = d->speed[j], a1 = d->speed[j + 1];
            if (!((a0 <= sv && sv <= a1) || (a1 <= sv && sv <= a0)) || a0 == a1)
                continue;
            double t = (sv - a0) / (a1 - a0);
            double x = d->st[s].x[j] + t * (d->st[s].x[j + 1] - d->st[s].x[j]);
            double y = d->st[s].y[j] + t * (d->st[s].y[j + 1] - d->st[s].y[j]);
            double px = plot_axes_px(a, x), py = plot_axes_py(a, y), g = st->pad + st->marker;
            if (!isfinite(px) || !isfinite(py))
                break;
            plot_draw_marker_px(plot_fig_canvas(f), px, py, PLOT_MK_DOT, st->marker * 0.7, SPEED,
                                st->line);
            char sl[32];
            snprintf(sl, sizeof sl, "%.0f rpm", v);
            plot_anchor an[] = {
                { px + g, py, CANVAS_LEFT, CANVAS_MIDDLE }, { px - g, py, CANVAS_RIGHT, CANVAS_MIDDLE },
                { px, py - g, CANVAS_CENTER, CANVAS_BOTTOM }, { px, py + g, CANVAS_CENTER, CANVAS_TOP },
                { px + g, py - g, CANVAS_LEFT, CANVAS_BOTTOM }, { px - g, py - g, CANVAS_RIGHT, CANVAS_BOTTOM },
                { px + g, py + g, CANVAS_LEFT, CANVAS_TOP }, { px - g, py + g, CANVAS_RIGHT, CANVAS_TOP },
            };
            int rc = plot_note_clear(f, a, sl, st->font_small, SPEED, an, 8, data, 1, NULL);
            if (rc != AMB_OK)
                return rc;
            break;
        }
    }
    return AMB_OK;
}

static int panel(plot_fig *f, const plot_centerline_data *d, size_t s, const canvas_box *cell,
                 double R, const plot_opts *o)
{
    const plot_style *st = plot_fig_style(f);
    const plot_centerline_station *q = &d->st[s];
    double scale;
    const char *unit = plot_units_length(R, &scale);
    plot_axes a;
    plot_axes_init(&a, cell, plot_fig_new_panel(f));
    a.equal = 1;
    a.grid = o ? o->grid : 0;
    plot_axis_set(&a.x, -R, R, scale, "x", unit, PLOT_AX_FIXED);
    plot_axis_set(&a.y, -R, R, scale, "y", unit, PLOT_AX_FIXED);
    snprintf(a.title, sizeof a.title, "%s", q->name ? q->name : "");
    int rc;
    if ((rc = plot_axes_layout(&a, f)) != AMB_OK || (rc = plot_axes_draw(&a, f)) != AMB_OK)
        return rc;
    canvas *cv = plot_fig_canvas(f);
    double cx = plot_axes_px(&a, 0), cy = plot_axes_py(&a, 0);
    plot_axes_clip(&a, f);
    canvas_line(cv, a.area.x, cy, a.area.x + a.area.w, cy, AXIS0, st->line_thin);
    canvas_line(cv, cx, a.area.y, cx, a.area.y + a.area.h, AXIS0, st->line_thin);
    if (q->clearance > 0) {
        enum { NC = 361 };
        double px[NC], py[NC], r = q->clearance / (2 * R) * a.area.w;
        for (int i = 0; i < NC; i++) {
            px[i] = cx + r * cos(2 * M_PI * i / (NC - 1));
            py[i] = cy - r * sin(2 * M_PI * i / (NC - 1));
        }
        plot_line lc = { CLEAR, st->line, 10 * st->scale + 4, 6 * st->scale + 3 };
        if ((rc = plot_draw_polyline_px(cv, px, py, NC, &lc)) != AMB_OK) {
            plot_axes_clip(NULL, f);
            return rc;
        }
    }
    plot_axes_clip(NULL, f);
    plot_line ln = { plot_palette_series(0), st->line, 0, 0 };
    if ((rc = plot_draw_series(f, &a, q->x, q->y, d->n, &ln)) != AMB_OK ||
        (rc = plot_draw_markers(f, &a, q->x, q->y, d->n, PLOT_MK_DOT, st->marker * 0.35,
                                ln.col)) != AMB_OK)
        return rc;
    plot_xy data = { q->x, q->y, d->n };
    if ((rc = speed_labels(f, &a, d, s, &data)) != AMB_OK)
        return rc;
    if (q->clearance > 0) {
        char lab[64];
        plot_units_format_length(q->clearance, lab, sizeof lab);
        double r = q->clearance / (2 * R) * a.area.w, dd = r / sqrt(2), g = st->pad * 0.5;
        plot_anchor an[] = {
            { cx + dd + g, cy - dd - g, CANVAS_LEFT, CANVAS_BOTTOM },
            { cx - dd - g, cy - dd - g, CANVAS_RIGHT, CANVAS_BOTTOM },
            { cx + dd + g, cy + dd + g, CANVAS_LEFT, CANVAS_TOP },
            { cx - dd - g, cy + dd + g, CANVAS_RIGHT, CANVAS_TOP },
        };
        if ((rc = plot_fig_note(f, lab, st->font_small, CLEAR, a.panel, an, 4, &a.area, NULL, 0,
                                NULL, NULL)) != AMB_OK)
            return rc;
    }
    plot_axes_frame(&a, f);
    return AMB_OK;
}

int plot_centerline_draw(plot_fig *f, const plot_centerline_data *d, const plot_opts *o)
{
    int rc = check(d);
    if (rc != AMB_OK)
        return rc;
    const plot_style *st = plot_fig_style(f);
    double below;
    const char *title = o && o->title ? o->title
                        : "Shaft centreline: mean position in the clearance against speed";
    if ((rc = plot_fig_title(f, title, &below)) != AMB_OK)
        return rc;
    canvas_box all = { st->pad, below, plot_fig_width(f) - 2 * st->pad,
                       plot_fig_height(f) - below - st->pad };
    int ncol = (int)d->nstation, nrow = 1;
    if (d->nstation > 2 && all.h > all.w * 0.6) {
        ncol = 2;
        nrow = 2;
    }
    canvas_box cells[PLOT_CENTERLINE_MAX];
    plot_fig_cells(&all, nrow, ncol, st->pad, cells);
    double R = half_range(d);
    for (size_t s = 0; s < d->nstation; s++)
        if ((rc = panel(f, d, s, &cells[s], R, o)) != AMB_OK)
            return rc;
    return AMB_OK;
}

static int draw_fn(plot_fig *f, const void *d, const plot_opts *o)
{
    return plot_centerline_draw(f, d, o);
}

static int csv_rows(FILE *f, const void *data)
{
    const plot_centerline_data *d = data;
    fprintf(f, "station,speed[rpm],x[um],y[um]\n");
    for (size_t s = 0; s < d->nstation; s++)
        for (size_t i = 0; i < d->n; i++)
            fprintf(f, "%s,%.9g,%.9g,%.9g\n", d->st[s].name ? d->st[s].name : "",
                    d->speed[i] * PLOT_RPM_PER_RAD_S, d->st[s].x[i] * 1e6, d->st[s].y[i] * 1e6);
    return AMB_OK;
}

int plot_centerline_csv(const plot_centerline_data *d, const char *path)
{
    int rc = check(d);
    return rc != AMB_OK ? rc : plot_csv_write(path, csv_rows, d);
}

int plot_centerline_write(const plot_centerline_data *d, const plot_opts *o, const char *png,
                          const char *csv)
{
    int rc = check(d);
    return rc != AMB_OK ? rc : plot_fig_write(o, draw_fn, csv_rows, d, png, csv);
}
