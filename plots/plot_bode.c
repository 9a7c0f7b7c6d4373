/* plot_bode.c - amplitude and phase panels on a shared speed axis. */
#include "plot_bode.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_axes.h"
#include "plot_draw.h"
#include "plot_legend.h"
#include "plot_units.h"

#define MAX_SERIES 16

static const plot_rgb CRIT = { 80, 80, 80 };

void plot_bode_phase_deg(const double *phase, size_t n, int lag, int wrap, double *out)
{
    double prev = NAN, off = 0;
    for (size_t i = 0; i < n; i++) {
        double p = (lag ? -phase[i] : phase[i]) * PLOT_DEG_PER_RAD;
        if (!isfinite(p)) {
            out[i] = NAN;
            continue;
        }
        if (wrap) {
            p = fmod(p, 360);
            if (p > 180) p -= 360;
            if (p <= -180) p += 360;
            out[i] = p;
            continue;
        }
        if (isfinite(prev)) {
            /* the 360 deg turn that keeps this sample nearest the last */
            double q = p + off;
            off += -360 * round((q - prev) / 360);
        } else {
            /* start in (-180, 180] */
            off = -360 * round(p / 360);
        }
        out[i] = p + off;
        prev = out[i];
    }
}

static void colours(const plot_bode_data *d, plot_rgb *col)
{
    const char *lab[MAX_SERIES];
    int model[MAX_SERIES];
    for (size_t i = 0; i < d->nseries; i++) {
        lab[i] = d->s[i].label;
        model[i] = d->s[i].model;
    }
    plot_palette_assign(lab, model, d->nseries, col);
}

static int check(const plot_bode_data *d)
{
    if (!d || d->nseries == 0 || d->nseries > MAX_SERIES || !d->s)
        return AMB_EINPUT;
    size_t good = 0;
    for (size_t i = 0; i < d->nseries; i++) {
        if (d->s[i].n && (!d->s[i].speed || !d->s[i].amp))
            return AMB_EINPUT;
        for (size_t k = 0; k < d->s[i].n; k++)
            good += isfinite(d->s[i].speed[k]) && isfinite(d->s[i].amp[k]);
    }
    if (d->ncrit && !d->crit)
        return AMB_EINPUT;
    return good ? AMB_OK : AMB_EINPUT;
}

int plot_bode_draw(plot_fig *f, const plot_bode_data *d, const plot_opts *o)
{
    int rc = check(d);
    if (rc != AMB_OK)
        return rc;
    const plot_style *st = plot_fig_style(f);
    plot_rgb col[MAX_SERIES];
    double *ph[MAX_SERIES] = { 0 };
    colours(d, col);
    /* ranges */
    double s0 = INFINITY, s1 = -INFINITY, amax = 0, p0 = INFINITY, p1 = -INFINITY;
    int has_phase = 0;
    rc = AMB_ENOMEM;
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_bode_series *s = &d->s[i];
        for (size_t k = 0; k < s->n; k++) {
            if (!isfinite(s->speed[k]) || !isfinite(s->amp[k]))
                continue;
            s0 = fmin(s0, s->speed[k]);
            s1 = fmax(s1, s->speed[k]);
            amax = fmax(amax, fabs(s->amp[k]));
        }
        if (s->phase && s->n) {
            if (!(ph[i] = amb_alloc(s->n, sizeof *ph[i])))
                goto done;
            plot_bode_phase_deg(s->phase, s->n, d->lag, d->wrap, ph[i]);
            for (size_t k = 0; k < s->n; k++)
                if (isfinite(ph[i][k]) && isfinite(s->speed[k])) {
                    p0 = fmin(p0, ph[i][k]);
                    p1 = fmax(p1, ph[i][k]);
                    has_phase = 1;
                }
        }
    }
    for (size_t c = 0; c < d->ncrit; c++)
        if (isfinite(d->crit[c].amp))
            amax = fmax(amax, d->crit[c].amp);
    double ascale;
    const char *aunit = plot_units_length(amax, &ascale);
    char title[256];
    if (o && o->title)
        snprintf(title, sizeof title, "%s", o->title);
    else
        snprintf(title, sizeof title, "1X response against speed%s",
                 d->ncrit ? ", critical speeds marked" : "");
    double below;
    if ((rc = plot_fig_title(f, title, &below)) != AMB_OK)
        goto done;
    canvas_box all = { st->pad, below, plot_fig_width(f) - 2 * st->pad,
                       plot_fig_height(f) - below - st->pad };
    plot_axes a[2];
    size_t npan = has_phase ? 2 : 1;
    canvas_box top = all, bot = all;
    if (has_phase) {
        top.h = all.h * 0.6;
        bot.y = all.y + top.h;
        bot.h = all.h - top.h;
    }
    plot_axes_init(&a[0], &top, plot_fig_new_panel(f));
    plot_axis_set(&a[0].x, s0, s1, PLOT_RPM_PER_RAD_S, "Speed", "rpm", has_phase ? PLOT_AX_NOLABELS : 0);
    plot_axis_set(&a[0].y, 0, amax > 0 ? amax * 1.05 : 1e-6, ascale, "Amplitude 0-pk", aunit, 0);
    a[0].grid = o ? o->grid : 0;
    if (has_phase) {
        plot_axes_init(&a[1], &bot, plot_fig_new_panel(f));
        plot_axis_set(&a[1].x, s0, s1, PLOT_RPM_PER_RAD_S, "Speed", "rpm", 0);
        plot_axis_set(&a[1].y, p0 / PLOT_DEG_PER_RAD, p1 / PLOT_DEG_PER_RAD, PLOT_DEG_PER_RAD,
                      d->lag ? "Phase lag" : "Phase lead", "\u00b0", PLOT_AX_DEGREES);
        a[1].grid = a[0].grid;
    }
    for (size_t i = 0; i < npan; i++)
        if ((rc = plot_axes_layout(&a[i], f)) != AMB_OK)
            goto done;
    if (npan == 2 && (rc = plot_axes_align_x(a, 2, f)) != AMB_OK)
        goto done;
    for (size_t i = 0; i < npan; i++)
        if ((rc = plot_axes_draw(&a[i], f)) != AMB_OK)
            goto done;
    /* critical speeds: a dashed line through both panels */
    plot_line lc = { CRIT, st->line_thin, 6 * st->scale + 2, 4 * st->scale + 2 };
    for (size_t c = 0; c < d->ncrit; c++) {
        for (size_t p = 0; p < npan; p++) {
            double x = plot_axes_px(&a[p], d->crit[c].speed);
            double xs[2] = { x, x }, ys[2] = { a[p].area.y, a[p].area.y + a[p].area.h };
            plot_axes_clip(&a[p], f);
            rc = plot_draw_polyline_px(plot_fig_canvas(f), xs, ys, 2, &lc);
            plot_axes_clip(NULL, f);
            if (rc != AMB_OK)
                goto done;
        }
    }
    plot_legend_entry e[MAX_SERIES];
    plot_xy data[MAX_SERIES];
    char lab[MAX_SERIES][80];
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_bode_series *s = &d->s[i];
        /* a model: dashed, darker and thinner, so it shows on top of a measurement it
         * matches */
        const plot_rgb black = { 0, 0, 0 };
        plot_line ln = { s->model ? plot_palette_mix(col[i], black, 0.45) : col[i],
                         s->model ? fmax(1, 0.7 * st->line) : st->line,
                         s->model ? 10 * st->scale + 3 : 0, s->model ? 6 * st->scale + 3 : 0 };
        if ((rc = plot_draw_series(f, &a[0], s->speed, s->amp, s->n, &ln)) != AMB_OK)
            goto done;
        if (has_phase && ph[i]) {
            /* the phase axis is in rad (SI) with a degree scale */
            double *pr = amb_alloc(s->n, sizeof *pr);
            if (!pr) {
                rc = AMB_ENOMEM;
                goto done;
            }
            for (size_t k = 0; k < s->n; k++)
                pr[k] = ph[i][k] / PLOT_DEG_PER_RAD;
            rc = plot_draw_series(f, &a[1], s->speed, pr, s->n, &ln);
            amb_free(pr);
            if (rc != AMB_OK)
                goto done;
        }
        snprintf(lab[i], sizeof lab[i], "%s%s", s->label ? s->label : "", s->model ? " model" : "");
        e[i] = (plot_legend_entry){ lab[i], PLOT_SW_LINE, ln, PLOT_MK_NONE };
        data[i] = (plot_xy){ s->speed, s->amp, s->n };
    }
    /* peak dots and notes */
    for (size_t c = 0; c < d->ncrit; c++) {
        const plot_bode_critical *k = &d->crit[c];
        double x = plot_axes_px(&a[0], k->speed);
        double y = k->amp > 0 ? plot_axes_py(&a[0], k->amp) : a[0].area.y + st->pad;
        if (k->amp > 0) {
            plot_axes_clip(&a[0], f);
            plot_draw_marker_px(plot_fig_canvas(f), x, y, PLOT_MK_CIRCLE, st->marker * 1.3, CRIT,
                                st->line);
            plot_axes_clip(NULL, f);
        }
    }
    if ((rc = plot_legend_draw(f, &a[0], e, d->nseries, data, d->nseries, NULL)) != AMB_OK)
        goto done;
    for (size_t c = 0; c < d->ncrit; c++) {
        const plot_bode_critical *k = &d->crit[c];
        char note[128], af[32] = "";
        if (k->af > 0)
            snprintf(af, sizeof af, ", AF %.3g", k->af);
        snprintf(note, sizeof note, "%s %.0f rpm%s", k->label ? k->label : "critical",
                 k->speed * PLOT_RPM_PER_RAD_S, af);
        double x = plot_axes_px(&a[0], k->speed);
        double y = k->amp > 0 ? plot_axes_py(&a[0], k->amp) : a[0].area.y + a[0].area.h / 3;
        double g = st->pad * 1.2, yt = a[0].area.y + g;
        plot_anchor an[] = {
            { x + g, y - g, CANVAS_LEFT, CANVAS_BOTTOM }, { x - g, y - g, CANVAS_RIGHT, CANVAS_BOTTOM },
            { x + g, yt, CANVAS_LEFT, CANVAS_TOP },       { x - g, yt, CANVAS_RIGHT, CANVAS_TOP },
            { x + g, y + g, CANVAS_LEFT, CANVAS_TOP },    { x - g, y + g, CANVAS_RIGHT, CANVAS_TOP },
            { x + g, yt + 2.5 * g, CANVAS_LEFT, CANVAS_TOP }, { x - g, yt + 2.5 * g, CANVAS_RIGHT, CANVAS_TOP },
            { x + g, yt + 5 * g, CANVAS_LEFT, CANVAS_TOP }, { x - g, yt + 5 * g, CANVAS_RIGHT, CANVAS_TOP },
        };
        if ((rc = plot_note_clear(f, &a[0], note, st->font_small, CRIT, an, 10, data,
                                  d->nseries, NULL)) != AMB_OK)
            goto done;
    }
    for (size_t i = 0; i < npan; i++)
        plot_axes_frame(&a[i], f);
    rc = AMB_OK;
done:
    for (size_t i = 0; i < MAX_SERIES; i++)
        amb_free(ph[i]);
    return rc;
}

static int draw_fn(plot_fig *f, const void *d, const plot_opts *o)
{
    return plot_bode_draw(f, d, o);
}

static int csv_rows(FILE *f, const void *data)
{
    const plot_bode_data *d = data;
    fprintf(f, "series,kind,speed[rpm],amplitude[um],phase_%s[deg]\n", d->lag ? "lag" : "lead");
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_bode_series *s = &d->s[i];
        double *ph = s->phase ? amb_alloc(s->n ? s->n : 1, sizeof *ph) : NULL;
        if (s->phase && !ph)
            return AMB_ENOMEM;
        if (ph)
            plot_bode_phase_deg(s->phase, s->n, d->lag, d->wrap, ph);
        for (size_t k = 0; k < s->n; k++)
            fprintf(f, "%s,%s,%.9g,%.9g,%.9g\n", s->label ? s->label : "", s->model ? "model" : "measured",
                    s->speed[k] * PLOT_RPM_PER_RAD_S, s->amp[k] * 1e6, ph ? ph[k] : NAN);
        amb_free(ph);
    }
    for (size_t c = 0; c < d->ncrit; c++)
        fprintf(f, "# critical,%s,%.9g rpm,%.9g um,AF %.6g\n", d->crit[c].label ? d->crit[c].label : "",
                d->crit[c].speed * PLOT_RPM_PER_RAD_S, d->crit[c].amp * 1e6, d->crit[c].af);
    return AMB_OK;
}

int plot_bode_csv(const plot_bode_data *d, const char *path)
{
    int rc = check(d);
    return rc != AMB_OK ? rc : plot_csv_write(path, csv_rows, d);
}

int plot_bode_write(const plot_bode_data *d, const plot_opts *o, const char *png,
                    const char *csv)
{
    return plot_fig_write(o, draw_fn, csv_rows, d, png, csv);
}
