/* plot_campbell.c - natural frequencies against speed, whirl, order lines, criticals. */
#include "plot_campbell.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_axes.h"
#include "plot_draw.h"
#include "plot_legend.h"
#include "plot_units.h"

#define MAX_MODES 64

static const plot_rgb ORDER = { 0, 0, 0 };
static const plot_rgb UNKNOWN = { 120, 120, 120 };
static const plot_rgb CRIT = { 0, 0, 0 };

static int check(const plot_campbell_data *d)
{
    if (!d || d->nmode > MAX_MODES || (d->nmode && !d->mode) || (d->ncrit && !d->crit) ||
        d->norder > PLOT_CAMPBELL_MAX_ORDERS || !(d->fmax >= 0))
        return AMB_EINPUT;
    size_t good = 0;
    for (size_t i = 0; i < d->nmode; i++) {
        if (d->mode[i].n && (!d->mode[i].speed || !d->mode[i].freq))
            return AMB_EINPUT;
        for (size_t k = 0; k < d->mode[i].n; k++)
            good += isfinite(d->mode[i].speed[k]) && isfinite(d->mode[i].freq[k]);
    }
    return good ? AMB_OK : AMB_EINPUT;
}

static plot_line whirl_line(const plot_style *st, int whirl)
{
    plot_line l = { plot_palette_series(0), st->line, 0, 0 };
    if (whirl < 0) {
        l.col = plot_palette_series(1);
        l.dash = 12 * st->scale + 3;
        l.gap = 7 * st->scale + 2;
    } else if (whirl == 0) {
        l.col = UNKNOWN;
        l.dash = 3 * st->scale + 1;
        l.gap = 5 * st->scale + 2;
    }
    return l;
}

int plot_campbell_draw(plot_fig *f, const plot_campbell_data *d, const plot_opts *o)
{
    int rc = check(d);
    if (rc != AMB_OK)
        return rc;
    const plot_style *st = plot_fig_style(f);
    double s1 = 0, fm = 0;
    for (size_t i = 0; i < d->nmode; i++)
        for (size_t k = 0; k < d->mode[i].n; k++) {
            if (!isfinite(d->mode[i].speed[k]) || !isfinite(d->mode[i].freq[k]))
                continue;
            s1 = fmax(s1, d->mode[i].speed[k]);
            fm = fmax(fm, d->mode[i].freq[k]);
        }
    for (size_t c = 0; c < d->ncrit; c++)
        if (isfinite(d->crit[c].freq))
            fm = fmax(fm, d->crit[c].freq);
    double fmax = d->fmax > 0 ? d->fmax : 1.08 * fm;
    if (!(s1 > 0))
        s1 = 1;
    if (!(fmax > 0))
        fmax = 1;
    char title[256];
    if (o && o->title)
        snprintf(title, sizeof title, "%s", o->title);
    else
        snprintf(title, sizeof title, "Campbell diagram: natural frequencies against speed");
    double below;
    if ((rc = plot_fig_title(f, title, &below)) != AMB_OK)
        return rc;
    canvas_box cell = { st->pad, below, plot_fig_width(f) - 2 * st->pad,
                        plot_fig_height(f) - below - st->pad };
    plot_axes a;
    plot_axes_init(&a, &cell, plot_fig_new_panel(f));
    a.grid = o ? o->grid : 0;
    plot_axis_set(&a.x, 0, s1, PLOT_RPM_PER_RAD_S, "Speed", "rpm", 0);
    plot_axis_set(&a.y, 0, fmax, PLOT_HZ_PER_RAD_S, "Natural frequency", "Hz",
                  d->fmax > 0 ? PLOT_AX_FIXED : 0);
    if ((rc = plot_axes_layout(&a, f)) != AMB_OK || (rc = plot_axes_draw(&a, f)) != AMB_OK)
        return rc;
    /* order lines: frequency = n speed, from 0 to the end of the speed axis */
    double smax = a.x.hi / a.x.scale;
    size_t norder = d->norder ? d->norder : 1;
    double ord1[1] = { 1 };
    const double *ord = d->norder ? d->order : ord1;
    plot_line lo = { ORDER, st->line_thin, 0, 0 };
    plot_xy data[MAX_MODES + PLOT_CAMPBELL_MAX_ORDERS];
    double ox[PLOT_CAMPBELL_MAX_ORDERS][2], oy[PLOT_CAMPBELL_MAX_ORDERS][2];
    size_t nd = 0;
    for (size_t k = 0; k < norder; k++) {
        ox[k][0] = 0;
        oy[k][0] = 0;
        ox[k][1] = smax;
        oy[k][1] = ord[k] * smax;
        if ((rc = plot_draw_series(f, &a, ox[k], oy[k], 2, &lo)) != AMB_OK)
            return rc;
        data[nd++] = (plot_xy){ ox[k], oy[k], 2 };
    }
    int has[3] = { 0, 0, 0 };
    for (size_t i = 0; i < d->nmode; i++) {
        const plot_campbell_mode *m = &d->mode[i];
        int w = m->whirl > 0 ? 1 : m->whirl < 0 ? -1 : 0;
        plot_line ln = whirl_line(st, w);
        has[w + 1] = 1;
        if ((rc = plot_draw_series(f, &a, m->speed, m->freq, m->n, &ln)) != AMB_OK)
            return rc;
        data[nd++] = (plot_xy){ m->speed, m->freq, m->n };
    }
    /* critical speeds: circles */
    for (size_t c = 0; c < d->ncrit; c++) {
        double x = d->crit[c].speed, y = d->crit[c].freq;
        if ((rc = plot_draw_markers(f, &a, &x, &y, 1, PLOT_MK_CIRCLE, st->marker * 1.6, CRIT)) != AMB_OK)
            return rc;
    }
    /* legend, then labels */
    plot_legend_entry e[5];
    size_t ne = 0;
    if (has[2]) e[ne++] = (plot_legend_entry){ "forward whirl", PLOT_SW_LINE, whirl_line(st, 1), PLOT_MK_NONE };
    if (has[0]) e[ne++] = (plot_legend_entry){ "backward whirl", PLOT_SW_LINE, whirl_line(st, -1), PLOT_MK_NONE };
    if (has[1]) e[ne++] = (plot_legend_entry){ "whirl not known", PLOT_SW_LINE, whirl_line(st, 0), PLOT_MK_NONE };
    e[ne++] = (plot_legend_entry){ norder > 1 ? "order lines" : "1X", PLOT_SW_LINE, lo, PLOT_MK_NONE };
    if (d->ncrit) {
        plot_line lc = { CRIT, st->line, 0, 0 };
        e[ne++] = (plot_legend_entry){ "critical speed", PLOT_SW_MARKER, lc, PLOT_MK_CIRCLE };
    }
    if ((rc = plot_legend_draw(f, &a, e, ne, data, nd, NULL)) != AMB_OK)
        return rc;
    double g = st->pad;
    for (size_t k = 0; k < norder; k++) {
        /* where the order line leaves the area */
        double x1 = smax, y1 = ord[k] * smax;
        double ytop = a.y.hi / a.y.scale;
        if (y1 > ytop) {
            x1 = ytop / ord[k];
            y1 = ytop;
        }
        double px = plot_axes_px(&a, x1), py = plot_axes_py(&a, y1);
        char lab[16];
        snprintf(lab, sizeof lab, "%gX", ord[k]);
        plot_anchor an[] = { { px - g, py + g, CANVAS_RIGHT, CANVAS_TOP }, { px - 2 * g, py + 3 * g, CANVAS_RIGHT, CANVAS_TOP },
                             { px + g, py + g, CANVAS_LEFT, CANVAS_TOP }, { px - g, py - g, CANVAS_RIGHT, CANVAS_BOTTOM } };
        if ((rc = plot_note_clear(f, &a, lab, st->font_tick, ORDER, an, 4, data, nd, NULL)) != AMB_OK)
            return rc;
    }
    for (size_t c = 0; c < d->ncrit; c++) {
        char lab[64];
        if (d->crit[c].label)
            snprintf(lab, sizeof lab, "%s", d->crit[c].label);
        else
            snprintf(lab, sizeof lab, "%.0f rpm", d->crit[c].speed * PLOT_RPM_PER_RAD_S);
        double px = plot_axes_px(&a, d->crit[c].speed), py = plot_axes_py(&a, d->crit[c].freq);
        double r = st->marker * 1.6 + g * 0.6;
        plot_anchor an[] = {
            { px + r, py + r * 0.3, CANVAS_LEFT, CANVAS_TOP }, { px - r, py - r * 0.3, CANVAS_RIGHT, CANVAS_BOTTOM },
            { px + r, py - r * 0.3, CANVAS_LEFT, CANVAS_BOTTOM }, { px - r, py + r * 0.3, CANVAS_RIGHT, CANVAS_TOP },
            { px, py - r, CANVAS_CENTER, CANVAS_BOTTOM }, { px, py + r, CANVAS_CENTER, CANVAS_TOP },
        };
        if ((rc = plot_note_clear(f, &a, lab, st->font_small, CRIT, an, 6, data, nd, NULL)) != AMB_OK)
            return rc;
    }
    for (size_t i = 0; i < d->nmode; i++) {
        const plot_campbell_mode *m = &d->mode[i];
        if (!m->label || m->n == 0)
            continue;
        /* the last finite point inside the area */
        for (size_t k = m->n; k-- > 0;) {
            double px = plot_axes_px(&a, m->speed[k]), py = plot_axes_py(&a, m->freq[k]);
            if (!isfinite(px) || !isfinite(py) || px > a.area.x + a.area.w || py < a.area.y ||
                py > a.area.y + a.area.h)
                continue;
            plot_anchor an[] = { { px - g, py - g * 0.5, CANVAS_RIGHT, CANVAS_BOTTOM },
                                 { px - g, py + g * 0.5, CANVAS_RIGHT, CANVAS_TOP },
                                 { px - 6 * g, py - g * 0.5, CANVAS_RIGHT, CANVAS_BOTTOM } };
            if ((rc = plot_note_clear(f, &a, m->label, st->font_small, whirl_line(st, m->whirl).col,
                                      an, 3, data, nd, NULL)) != AMB_OK)
                return rc;
            break;
        }
    }
    return plot_axes_frame(&a, f);
}

static int draw_fn(plot_fig *f, const void *d, const plot_opts *o)
{
    return plot_campbell_draw(f, d, o);
}

static int csv_rows(FILE *f, const void *data)
{
    const plot_campbell_data *d = data;
    fprintf(f, "mode,whirl,speed[rpm],frequency[Hz]\n");
    for (size_t i = 0; i < d->nmode; i++) {
        const plot_campbell_mode *m = &d->mode[i];
        const char *w = m->whirl > 0 ? "forward" : m->whirl < 0 ? "backward" : "unknown";
        for (size_t k = 0; k < m->n; k++)
            fprintf(f, "%s,%s,%.9g,%.9g\n", m->label ? m->label : "", w,
                    m->speed[k] * PLOT_RPM_PER_RAD_S, m->freq[k] * PLOT_HZ_PER_RAD_S);
    }
    for (size_t c = 0; c < d->ncrit; c++)
        fprintf(f, "# critical,%s,%.9g rpm,%.9g Hz\n", d->crit[c].label ? d->crit[c].label : "",
                d->crit[c].speed * PLOT_RPM_PER_RAD_S, d->crit[c].freq * PLOT_HZ_PER_RAD_S);
    return AMB_OK;
}

int plot_campbell_csv(const plot_campbell_data *d, const char *path)
{
    int rc = check(d);
    return rc != AMB_OK ? rc : plot_csv_write(path, csv_rows, d);
}

int plot_campbell_write(const plot_campbell_data *d, const plot_opts *o, const char *png,
                        const char *csv)
{
    return plot_fig_write(o, draw_fn, csv_rows, d, png, csv);
}
