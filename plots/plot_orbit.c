/* plot_orbit.c - raw and 1X orbits per station, equal scales, clearance, key, whirl. */
#include "plot_orbit.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_draw.h"
#include "plot_legend.h"
#include "plot_ticks.h"
#include "plot_units.h"

static const plot_rgb RAW = { 150, 150, 150 };
static const plot_rgb KEY = { 0, 0, 0 };
static const plot_rgb WHITE = { 255, 255, 255 };
static const plot_rgb CLEAR = { 90, 90, 90 };
static const plot_rgb AXIS0 = { 190, 190, 190 };

int plot_orbit_turning(const double *x, const double *y, size_t n)
{
    double a = 0, scale = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j = (i + 1) % n;
        a += x[i] * y[j] - x[j] * y[i];   /* shoelace: twice the signed area */
        scale = fmax(scale, fmax(fabs(x[i]), fabs(y[i])));
    }
    if (!(fabs(a) > 1e-12 * scale * scale))
        return 0;
    return a > 0 ? 1 : -1;
}

static double max_abs(const double *v, size_t n)
{
    double m = 0;
    for (size_t i = 0; i < n; i++)
        if (isfinite(v[i]))
            m = fmax(m, fabs(v[i]));
    return m;
}

/* Half-width of the square every panel shows: all orbits and clearances fit. */
static double orbit_range(const plot_orbit_data *d)
{
    double r = 0;
    for (size_t k = 0; k < d->nstation; k++) {
        const plot_orbit_station *s = &d->st[k];
        r = fmax(r, fmax(max_abs(s->x, s->n), max_abs(s->y, s->n)));
        if (s->x1 && s->y1)
            r = fmax(r, fmax(max_abs(s->x1, s->n1), max_abs(s->y1, s->n1)));
        if (s->has_key)
            r = fmax(r, fmax(fabs(s->key_x), fabs(s->key_y)));
        if (s->clearance > 0)
            r = fmax(r, s->clearance);
    }
    return r > 0 ? 1.08 * r : 1e-6;
}

/* An arrow on the orbit a third of the way round, pointing along the samples; its head
 * is at most a fifth of the orbit's perimeter so a small orbit still gets one. */
static int precession_arrow(plot_fig *f, const plot_axes *a, const double *x, const double *y,
                            size_t n, plot_rgb col)
{
    const plot_style *st = plot_fig_style(f);
    if (n < 3)
        return AMB_OK;
    double per = 0;
    for (size_t i = 0; i < n; i++) {
        size_t j = (i + 1) % n;
        per += hypot(plot_axes_px(a, x[j]) - plot_axes_px(a, x[i]),
                     plot_axes_py(a, y[j]) - plot_axes_py(a, y[i]));
    }
    double head = fmin(3.4 * st->marker, per / 5);
    if (!(head >= 4))   /* the orbit is a dot at this scale */
        return AMB_OK;
    size_t i0 = n / 3, k = i0;
    double arc = 0, x0 = plot_axes_px(a, x[i0]), y0 = plot_axes_py(a, y[i0]), x1 = x0, y1 = y0;
    for (size_t step = 1; step < n && arc < head; step++) {
        k = (i0 + step) % n;
        double nx = plot_axes_px(a, x[k]), ny = plot_axes_py(a, y[k]);
        arc += hypot(nx - x1, ny - y1);
        x1 = nx;
        y1 = ny;
    }
    plot_axes_clip(a, f);
    int rc = plot_draw_arrow_px(plot_fig_canvas(f), x0, y0, x1, y1, col, st->line_bold, head);
    plot_axes_clip(NULL, f);
    return rc;
}

/* The first panel's legend, kept until every panel is drawn. */
typedef struct orbit_leg {
    plot_legend_entry e[4];
    size_t ne;
    plot_axes a;
    plot_xy data[2];
    double clearance;
    canvas_box empty;        /* a cell without a panel (w 0: none) */
} orbit_leg;

/* The legend where it covers no part of the clearance circle: a corner of the data area
 * clear of it (the one hiding the least orbit), else beside the panel (under its axis
 * title, above its title, right of it, in an empty cell, left of it) where the figure has room, else
 * the corner that
 * hides the least data. */
static int orbit_legend(plot_fig *f, const orbit_leg *lg)
{
    const plot_axes *a = &lg->a;
    const plot_legend_entry *e = lg->e;
    const plot_xy *data = lg->data;
    size_t ne = lg->ne;
    double clearance = lg->clearance;
    const plot_style *st = plot_fig_style(f);
    double w, h, in = st->pad;
    int rc = plot_legend_measure(f, e, ne, &w, &h);
    if (rc != AMB_OK || ne == 0)
        return rc;
    enum { NC = 361 };
    double cxs[NC], cys[NC];
    for (int i = 0; i < NC; i++) {
        cxs[i] = clearance * cos(2 * M_PI * i / (NC - 1));
        cys[i] = clearance * sin(2 * M_PI * i / (NC - 1));
    }
    plot_xy all[3] = { data[0], data[1], { cxs, cys, clearance > 0 ? NC : 0 } };
    const canvas_box *A = &a->area;
    canvas_box fig = { 0, 0, plot_fig_width(f), plot_fig_height(f) };
    /* the panel's extent: the bottom of its axis title, the top of its title */
    double bottom = A->y + A->h, top = A->y, left = A->x;
    size_t nb;
    const plot_box *b = plot_fig_boxes(f, &nb);
    for (size_t i = 0; i < nb; i++)
        if (b[i].panel == a->panel) {
            bottom = fmax(bottom, b[i].b.y + b[i].b.h);
            top = fmin(top, b[i].b.y);
            left = fmin(left, b[i].b.x);
        }
    canvas_box cand[9] = {
        { A->x + A->w - in - w, A->y + in, w, h }, { A->x + in, A->y + in, w, h },
        { A->x + A->w - in - w, A->y + A->h - in - h, w, h }, { A->x + in, A->y + A->h - in - h, w, h },
        { A->x, bottom + in, w, h }, { A->x, top - in - h, w, h }, { A->x + A->w + 2 * in, A->y, w, h },
        { lg->empty.x + 2 * in, lg->empty.y + 2 * in, lg->empty.w > 0 ? w : 1e9, h },
        { left - in - w, A->y, w, h },
    };
    int best = -1;
    size_t bestc = (size_t)-1;
    for (int k = 0; k < 9; k++) {
        cand[k].x = round(cand[k].x);
        cand[k].y = round(cand[k].y);
        if (!plot_box_inside(&cand[k], &fig, 0) || plot_fig_box_collides(f, &cand[k]))
            continue;
        if (k < 4 && plot_xy_covered(a, &all[2], 1, &cand[k]) > 0)
            continue;
        size_t c = k < 4 ? plot_xy_covered(a, all, 2, &cand[k]) : 0;
        if (k >= 4 && best >= 0)
            break;   /* a clear corner is better than outside */
        if (c < bestc) {
            bestc = c;
            best = k;
        }
    }
    if (best < 0)
        return plot_legend_draw(f, a, e, ne, all, 3, NULL);
    return plot_legend_draw_at(f, cand[best].x, cand[best].y, e, ne, a->panel, NULL);
}

static int panel(plot_fig *f, const plot_orbit_station *s, const canvas_box *cell, double R,
                 double scale, const char *unit, const plot_opts *o, orbit_leg *legend)
{
    const plot_style *st = plot_fig_style(f);
    plot_axes a;
    int rc;
    char title[160], t1[64] = "", tw[32] = "";
    plot_rgb c1 = plot_palette_series(0);
    plot_axes_init(&a, cell, plot_fig_new_panel(f));
    a.equal = 1;
    a.grid = o ? o->grid : 0;
    plot_axis_set(&a.x, -R, R, scale, "x", unit, PLOT_AX_FIXED);
    plot_axis_set(&a.y, -R, R, scale, "y", unit, PLOT_AX_FIXED);
    char v[32];
    if (s->amp1x >= 0)
        snprintf(t1, sizeof t1, ", 1X %s 0-pk", plot_units_format_length(s->amp1x, v, sizeof v));
    int turn = s->x1 && s->y1 && s->n1 >= 3 ? plot_orbit_turning(s->x1, s->y1, s->n1)
             : s->n >= 3 ? plot_orbit_turning(s->x, s->y, s->n) : 0;
    if (turn)
        snprintf(tw, sizeof tw, ", %s", turn > 0 ? "forward" : "backward");
    snprintf(title, sizeof title, "%s%s%s", s->name ? s->name : "", t1, tw);
    snprintf(a.title, sizeof a.title, "%s", title);
    if ((rc = plot_axes_layout(&a, f)) != AMB_OK || (rc = plot_axes_draw(&a, f)) != AMB_OK)
        return rc;
    canvas *cv = plot_fig_canvas(f);
    /* the bearing centre lines */
    plot_axes_clip(&a, f);
    double cx = plot_axes_px(&a, 0), cy = plot_axes_py(&a, 0);
    canvas_line(cv, a.area.x, cy, a.area.x + a.area.w, cy, AXIS0, st->line_thin);
    canvas_line(cv, cx, a.area.y, cx, a.area.y + a.area.h, AXIS0, st->line_thin);
    plot_line lclear = { CLEAR, st->line, 10 * st->scale + 4, 6 * st->scale + 3 };
    if (s->clearance > 0) {
        double r = s->clearance * scale / (a.x.hi - a.x.lo) * a.area.w;
        size_t nc = 361;
        double px[361], py[361];
        for (size_t i = 0; i < nc; i++) {
            px[i] = cx + r * cos(2 * M_PI * i / (nc - 1));
            py[i] = cy - r * sin(2 * M_PI * i / (nc - 1));
        }
        if ((rc = plot_draw_polyline_px(cv, px, py, nc, &lclear)) != AMB_OK)
            return rc;
    }
    plot_axes_clip(NULL, f);
    plot_line lraw = { RAW, st->line_thin, 0, 0 }, l1 = { c1, st->line_bold, 0, 0 };
    if (s->x1 && s->y1 && s->n1 >= 2) {
        /* closed: the 1X orbit repeats every revolution */
        double *x = amb_alloc(s->n1 + 1, sizeof *x), *y = amb_alloc(s->n1 + 1, sizeof *y);
        if (!x || !y) {
            amb_free(x);
            amb_free(y);
            return AMB_ENOMEM;
        }
        memcpy(x, s->x1, s->n1 * sizeof *x);
        memcpy(y, s->y1, s->n1 * sizeof *y);
        x[s->n1] = x[0];
        y[s->n1] = y[0];
        rc = plot_draw_series(f, &a, x, y, s->n1 + 1, &l1);
        amb_free(x);
        amb_free(y);
        if (rc != AMB_OK || (rc = precession_arrow(f, &a, s->x1, s->y1, s->n1, c1)) != AMB_OK)
            return rc;
    } else if (s->n >= 3 && (rc = precession_arrow(f, &a, s->x, s->y, s->n, RAW)) != AMB_OK) {
        return rc;
    }
    /* raw on top of the bold 1X so both stay visible */
    if (s->n >= 2 && (rc = plot_draw_series(f, &a, s->x, s->y, s->n, &lraw)) != AMB_OK)
        return rc;
    double kx = 0, ky = 0, kr = st->marker * 1.1;
    if (s->has_key) {
        kx = plot_axes_px(&a, s->key_x);
        ky = plot_axes_py(&a, s->key_y);
        plot_axes_clip(&a, f);
        canvas_circle(cv, kx, ky, kr + 2 * st->scale + 1, WHITE, 0);
        canvas_circle(cv, kx, ky, kr, KEY, 0);
        plot_axes_clip(NULL, f);
    }
    /* legend first (corner with least data), then the notes around it */
    plot_legend_entry e[4];
    size_t ne = 0;
    if (s->n >= 2)
        e[ne++] = (plot_legend_entry){ "raw", PLOT_SW_LINE, lraw, PLOT_MK_NONE };
    if (s->x1 && s->n1 >= 2)
        e[ne++] = (plot_legend_entry){ "1X", PLOT_SW_LINE, l1, PLOT_MK_NONE };
    if (s->has_key) {
        plot_line lk = { KEY, 0, 0, 0 };
        e[ne++] = (plot_legend_entry){ "key", PLOT_SW_MARKER, lk, PLOT_MK_DOT };
    }
    if (s->clearance > 0)
        e[ne++] = (plot_legend_entry){ "clearance", PLOT_SW_LINE, lclear, PLOT_MK_NONE };
    if (legend) {   /* drawn when every panel's text is down (orbit_legend) */
        memcpy(legend->e, e, ne * sizeof *e);
        legend->ne = ne;
        legend->a = a;
        legend->data[0] = (plot_xy){ s->x, s->y, s->n };
        legend->data[1] = (plot_xy){ s->x1, s->y1, s->x1 && s->y1 ? s->n1 : 0 };
        legend->clearance = s->clearance;
    }
    if (s->clearance > 0) {
        char lab[64];
        double r = s->clearance * scale / (a.x.hi - a.x.lo) * a.area.w, g = st->pad;
        plot_units_format_length(s->clearance, lab, sizeof lab);
        double d = r / sqrt(2);
        plot_anchor an[] = {
            { cx + d + g * 0.5, cy - d - g * 0.5, CANVAS_LEFT, CANVAS_BOTTOM },
            { cx - d - g * 0.5, cy - d - g * 0.5, CANVAS_RIGHT, CANVAS_BOTTOM },
            { cx + d + g * 0.5, cy + d + g * 0.5, CANVAS_LEFT, CANVAS_TOP },
            { cx - d - g * 0.5, cy + d + g * 0.5, CANVAS_RIGHT, CANVAS_TOP },
            { cx, cy - r - g * 0.5, CANVAS_CENTER, CANVAS_BOTTOM },
            { cx, cy + r + g * 0.5, CANVAS_CENTER, CANVAS_TOP },
        };
        if ((rc = plot_fig_note(f, lab, st->font_small, CLEAR, a.panel, an, 6, &a.area, NULL, 0,
                                NULL, NULL)) != AMB_OK)
            return rc;
    }
    if (s->has_key) {
        double g = kr + st->pad;
        plot_anchor an[] = {
            { kx + g, ky, CANVAS_LEFT, CANVAS_MIDDLE }, { kx - g, ky, CANVAS_RIGHT, CANVAS_MIDDLE },
            { kx, ky - g, CANVAS_CENTER, CANVAS_BOTTOM }, { kx, ky + g, CANVAS_CENTER, CANVAS_TOP },
        };
        if ((rc = plot_fig_note(f, "key", st->font_small, KEY, a.panel, an, 4, &a.area, NULL, 0,
                                NULL, NULL)) != AMB_OK)
            return rc;
    }
    return plot_axes_frame(&a, f);
}

static int check(const plot_orbit_data *d)
{
    if (!d || d->nstation == 0 || d->nstation > PLOT_ORBIT_MAX || !d->st)
        return AMB_EINPUT;
    for (size_t k = 0; k < d->nstation; k++) {
        const plot_orbit_station *s = &d->st[k];
        int raw = s->n > 0 && s->x && s->y, one = s->n1 > 0 && s->x1 && s->y1;
        if (!raw && !one)
            return AMB_EINPUT;
        if (!isfinite(s->clearance) || s->clearance < 0)
            return AMB_EINPUT;
    }
    return AMB_OK;
}

static const plot_rgb INK_LEG = { 34, 34, 34 };

/* Rows and columns that give the largest square panels for n stations in all. */
static void grid(size_t n, const canvas_box *all, int *ncol, int *nrow)
{
    *ncol = 1;
    *nrow = (int)n;
    double best = 0;
    for (int c = 1; c <= (int)n; c++) {
        int r = ((int)n + c - 1) / c;
        double side = fmin(all->w / c, all->h / r);
        if (side > best * 1.0001) {
            best = side;
            *ncol = c;
            *nrow = r;
        }
    }
}

int plot_orbit_draw(plot_fig *f, const plot_orbit_data *d, const plot_opts *o)
{
    int rc = check(d);
    if (rc != AMB_OK)
        return rc;
    const plot_style *st = plot_fig_style(f);
    char title[256];
    if (o && o->title)
        snprintf(title, sizeof title, "%s", o->title);
    else
        snprintf(title, sizeof title, "Orbits at %.1f rad/s (%.0f rpm)", d->speed,
                 d->speed * PLOT_RPM_PER_RAD_S);
    double R = orbit_range(d), scale;
    const char *unit = plot_units_length(R, &scale);
    /* the half-range a nice number, so that +-R and 0 can carry ticks on small panels */
    double step = plot_ticks_step(2 * R * scale, 4);
    R = ceil(R * scale / step - 1e-9) * step / scale;
    double th = plot_fig_title_height(f, title), H = plot_fig_height(f), pad = st->pad;
    canvas_box all = { pad, 1.5 * pad + th, plot_fig_width(f) - 2 * pad, H - 2.5 * pad - th };
    int ncol, nrow;
    grid(d->nstation, &all, &ncol, &nrow);
    /* panels that fill the grid and the height leave the legend no room: a column at the
     * right for it (its widest form: all four entries), so that it covers no clearance
     * circle; where the square panels leave height below them it goes there instead */
    canvas_box strip = { 0, 0, 0, 0 };
    double side = fmin(all.w / ncol, all.h / nrow);
    if (d->nstation == (size_t)(nrow * ncol) && all.h - nrow * side < 8 * st->font_tick) {
        plot_line ln = { INK_LEG, st->line, 0, 0 };
        plot_legend_entry e[4] = { { "raw", PLOT_SW_LINE, ln, PLOT_MK_NONE },
                                   { "1X", PLOT_SW_LINE, ln, PLOT_MK_NONE },
                                   { "key", PLOT_SW_MARKER, ln, PLOT_MK_DOT },
                                   { "clearance", PLOT_SW_LINE, ln, PLOT_MK_NONE } };
        double lw, lh;
        if ((rc = plot_legend_measure(f, e, 4, &lw, &lh)) != AMB_OK)
            return rc;
        all.w -= lw + 3 * pad;
        strip = (canvas_box){ all.x + all.w + pad, all.y, lw + 2 * pad, all.h };
        grid(d->nstation, &all, &ncol, &nrow);
    }
    canvas_box cells[PLOT_ORBIT_MAX * PLOT_ORBIT_MAX];
    plot_fig_cells(&all, nrow, ncol, pad, cells);
    /* square panels in wide cells leave height unused: a trial layout finds how much,
     * and the title and panels are then centred together */
    plot_axes trial;
    plot_axes_init(&trial, &cells[0], -1);
    trial.equal = 1;
    plot_axis_set(&trial.x, -R, R, scale, "x", unit, PLOT_AX_FIXED);
    plot_axis_set(&trial.y, -R, R, scale, "y", unit, PLOT_AX_FIXED);
    snprintf(trial.title, sizeof trial.title, "A");
    double spare = 0;
    if (plot_axes_layout(&trial, f) == AMB_OK)
        spare = trial.spare_h;
    double shift = spare * nrow / 2;
    for (int i = 0; i < nrow * ncol; i++) {
        cells[i].h -= spare;
        cells[i].y += shift - (i / ncol) * spare;
    }
    if ((rc = plot_fig_title_at(f, title, 1.5 * pad + shift, NULL)) != AMB_OK)
        return rc;
    orbit_leg lg;
    memset(&lg, 0, sizeof lg);
    for (size_t k = 0; k < d->nstation; k++)
        if ((rc = panel(f, &d->st[k], &cells[k], R, scale, unit, o, k == 0 ? &lg : NULL)) != AMB_OK)
            return rc;
    if (d->nstation < (size_t)(nrow * ncol))
        lg.empty = cells[d->nstation];
    else if (strip.w > 0)
        lg.empty = (canvas_box){ strip.x - pad, cells[0].y, strip.w, strip.h };
    return orbit_legend(f, &lg);
}

static int draw_fn(plot_fig *f, const void *d, const plot_opts *o)
{
    return plot_orbit_draw(f, d, o);
}

static int csv_rows(FILE *f, const void *data)
{
    const plot_orbit_data *d = data;
    fprintf(f, "# orbits at %.6g rad/s (%.6g rpm)\n", d->speed, d->speed * PLOT_RPM_PER_RAD_S);
    for (size_t k = 0; k < d->nstation; k++) {
        const plot_orbit_station *s = &d->st[k];
        fprintf(f, "# station %s: 1X amplitude %.6g um 0-pk, clearance %.6g um\n",
                s->name ? s->name : "", s->amp1x >= 0 ? s->amp1x * 1e6 : NAN, s->clearance * 1e6);
    }
    fprintf(f, "station,series,sample,x[um],y[um]\n");
    for (size_t k = 0; k < d->nstation; k++) {
        const plot_orbit_station *s = &d->st[k];
        const char *nm = s->name ? s->name : "";
        for (size_t i = 0; s->x && s->y && i < s->n; i++)
            fprintf(f, "%s,raw,%zu,%.9g,%.9g\n", nm, i, s->x[i] * 1e6, s->y[i] * 1e6);
        for (size_t i = 0; s->x1 && s->y1 && i < s->n1; i++)
            fprintf(f, "%s,1X,%zu,%.9g,%.9g\n", nm, i, s->x1[i] * 1e6, s->y1[i] * 1e6);
        if (s->has_key)
            fprintf(f, "%s,key,0,%.9g,%.9g\n", nm, s->key_x * 1e6, s->key_y * 1e6);
    }
    return AMB_OK;
}

int plot_orbit_csv(const plot_orbit_data *d, const char *path)
{
    int rc = check(d);
    return rc != AMB_OK ? rc : plot_csv_write(path, csv_rows, d);
}

int plot_orbit_write(const plot_orbit_data *d, const plot_opts *o, const char *png,
                     const char *csv)
{
    return plot_fig_write(o, draw_fn, csv_rows, d, png, csv);
}
