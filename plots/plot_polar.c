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

/* What the drawing steps share. */
typedef struct polar_ctx {
    const plot_polar_data *d;
    const plot_style *st;
    double *xs[MAX_SERIES], *ys[MAX_SERIES];   /* the tips, m */
    double amax, s0, s1;     /* m; rad/s of the measured series */
    double scale, ring, rmax;/* display units per m; ring step and outer ring, display */
    const char *unit;
    int nring;
    plot_axes a;
    double cx, cy, k, rout; /* centre px, px per m, outer ring px */
    plot_xy data[MAX_SERIES];
} polar_ctx;

static int tips(polar_ctx *c)
{
    const plot_polar_data *d = c->d;
    c->s0 = INFINITY;
    c->s1 = -INFINITY;
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_polar_series *s = &d->s[i];
        c->xs[i] = amb_alloc(s->n ? s->n : 1, sizeof *c->xs[i]);
        c->ys[i] = amb_alloc(s->n ? s->n : 1, sizeof *c->ys[i]);
        if (!c->xs[i] || !c->ys[i])
            return AMB_ENOMEM;
        for (size_t k = 0; k < s->n; k++) {
            double a = ang(d, s->phase[k]);
            c->xs[i][k] = s->amp[k] * cos(a);
            c->ys[i][k] = s->amp[k] * sin(a);
            if (isfinite(s->amp[k]) && isfinite(a))
                c->amax = fmax(c->amax, fabs(s->amp[k]));
            if (isfinite(s->speed[k]) && !s->model) {
                c->s0 = fmin(c->s0, s->speed[k]);
                c->s1 = fmax(c->s1, s->speed[k]);
            }
        }
        c->data[i] = (plot_xy){ c->xs[i], c->ys[i], s->n };
    }
    if (!(c->amax > 0))
        c->amax = 1e-6;
    c->unit = plot_units_length(c->amax, &c->scale);
    c->ring = plot_ticks_step(c->amax * c->scale, 4);
    c->rmax = ceil(c->amax * c->scale / c->ring - 1e-9) * c->ring;
    c->nring = (int)lround(c->rmax / c->ring);
    return AMB_OK;
}

/* Title, the square axes, spokes, rings and angle labels. */
static int grid(plot_fig *f, polar_ctx *c, const plot_opts *o)
{
    const plot_polar_data *d = c->d;
    const plot_style *st = c->st;
    canvas *cv = plot_fig_canvas(f);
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
    int rc;
    if ((rc = plot_fig_title(f, title, &below)) != AMB_OK ||
        (rc = plot_fig_subtitle(f, d->note, below - 0.5 * st->pad, &below)) != AMB_OK)
        return rc;
    canvas_box cell = { st->pad, below, plot_fig_width(f) - 2 * st->pad,
                        plot_fig_height(f) - below - st->pad };
    /* room around the outer ring for the angle labels */
    canvas_box lb;
    if ((rc = canvas_text_measure(cv, "330\u00b0", st->font_tick, &lb)) != AMB_OK)
        return rc;
    double side = fmin(cell.w, cell.h), margin = lb.w + 2 * st->pad;
    double rpx = side / 2 - margin - st->pad;
    if (rpx < 20)
        return AMB_EINPUT;
    double R = c->rmax / c->scale * (side / 2) / rpx;   /* SI half-range of the square */
    plot_axes_init(&c->a, &cell, plot_fig_new_panel(f));
    c->a.equal = 1;
    plot_axis_set(&c->a.x, -R, R, 1, "", "", PLOT_AX_HIDDEN | PLOT_AX_NOFRAME);
    plot_axis_set(&c->a.y, -R, R, 1, "", "", PLOT_AX_HIDDEN);
    if ((rc = plot_axes_layout(&c->a, f)) != AMB_OK || (rc = plot_axes_draw(&c->a, f)) != AMB_OK)
        return rc;
    c->cx = plot_axes_px(&c->a, 0);
    c->cy = plot_axes_py(&c->a, 0);
    c->k = c->a.area.w / (2 * R);
    c->rout = c->rmax / c->scale * c->k;
    canvas_clip(cv, NULL);
    for (int deg = 0; deg < 360; deg += 30) {
        double t = deg / PLOT_DEG_PER_RAD;
        canvas_line(cv, c->cx, c->cy, c->cx + c->rout * cos(t), c->cy - c->rout * sin(t), RING,
                    st->line_thin);
    }
    for (int r = 1; r <= c->nring; r++)
        canvas_circle(cv, c->cx, c->cy, r * c->ring / c->scale * c->k,
                      r == c->nring ? RING_OUT : RING, r == c->nring ? st->frame : st->line_thin);
    for (int deg = 0; deg < 360; deg += 30) {
        double t = deg / PLOT_DEG_PER_RAD, rr = c->rout + st->pad;
        char lab[16];
        snprintf(lab, sizeof lab, "%d\u00b0", deg);
        int ha = fabs(cos(t)) < 0.3 ? CANVAS_CENTER : cos(t) > 0 ? CANVAS_LEFT : CANVAS_RIGHT;
        int va = fabs(sin(t)) < 0.3 ? CANVAS_MIDDLE : sin(t) > 0 ? CANVAS_BOTTOM : CANVAS_TOP;
        if ((rc = plot_fig_text(f, lab, c->cx + rr * cos(t), c->cy - rr * sin(t), st->font_tick,
                                ha, va, 0, INK, PLOT_BOX_TICK, c->a.panel, NULL)) != AMB_OK)
            return rc;
    }
    return AMB_OK;
}

static int series(plot_fig *f, polar_ctx *c, plot_legend_entry *e, char (*lab)[80])
{
    const plot_polar_data *d = c->d;
    const plot_style *st = c->st;
    plot_rgb col[MAX_SERIES];
    const char *labs[MAX_SERIES];
    int model[MAX_SERIES];
    for (size_t i = 0; i < d->nseries; i++) {
        labs[i] = d->s[i].label;
        model[i] = d->s[i].model;
    }
    plot_palette_assign(labs, model, d->nseries, col);
    for (size_t i = 0; i < d->nseries; i++) {
        const plot_polar_series *s = &d->s[i];
        /* a model: dashed, darker and thinner, so it shows on top of a measurement it
         * matches */
        const plot_rgb black = { 0, 0, 0 };
        plot_line ln = { s->model ? plot_palette_mix(col[i], black, 0.45) : col[i],
                         s->model ? fmax(1, 0.7 * st->line) : st->line,
                         s->model ? 10 * st->scale + 3 : 0, s->model ? 6 * st->scale + 3 : 0 };
        int rc = plot_draw_series(f, &c->a, c->xs[i], c->ys[i], s->n, &ln);
        if (rc != AMB_OK)
            return rc;
        snprintf(lab[i], sizeof lab[i], "%s%s", s->label ? s->label : "", s->model ? " model" : "");
        e[i] = (plot_legend_entry){ lab[i], PLOT_SW_LINE, ln, PLOT_MK_NONE };
    }
    return AMB_OK;
}

/* Ring labels along the spoke where they hide the least data. */
static int ring_labels(plot_fig *f, const polar_ctx *c)
{
    static const double cand_deg[] = { 75, 105, 255, 285, 15, 165, 195, 345 };
    const plot_style *st = c->st;
    int best = 0;
    size_t bestc = (size_t)-1;
    for (int q = 0; q < 8; q++) {
        size_t cov = 0;
        double t = cand_deg[q] / PLOT_DEG_PER_RAD;
        for (int r = 1; r <= c->nring; r++) {
            double rr = r * c->ring / c->scale * c->k;
            canvas_box b = { c->cx + rr * cos(t) - 2 * st->font_tick,
                             c->cy - rr * sin(t) - st->font_tick, 4 * st->font_tick,
                             2 * st->font_tick };
            cov += plot_xy_covered(&c->a, c->data, c->d->nseries, &b);
        }
        if (cov < bestc) {
            bestc = cov;
            best = q;
        }
    }
    double t = cand_deg[best] / PLOT_DEG_PER_RAD;
    for (int r = 1; r <= c->nring; r++) {
        char rl[48];
        double rr = r * c->ring / c->scale * c->k;
        snprintf(rl, sizeof rl, "%g %s", r * c->ring, c->unit);
        plot_anchor an = { c->cx + rr * cos(t), c->cy - rr * sin(t), CANVAS_CENTER, CANVAS_MIDDLE };
        int rc = plot_fig_tag(f, rl, st->font_small, SPEED, c->a.panel, &an, 1, &c->a.area, NULL);
        if (rc != AMB_OK)
            return rc;
    }
    return AMB_OK;
}

#define MAX_DOTS 64

/* The labelled speeds of series s: their dots' positions px and values rpm; how many. */
static size_t speed_dots(const polar_ctx *c, size_t i, double *dx, double *dy, double *rpm)
{
    const plot_polar_series *s = &c->d->s[i];
    double step = c->d->label_step > 0 ? c->d->label_step * PLOT_RPM_PER_RAD_S
                                       : plot_ticks_step((c->s1 - c->s0) * PLOT_RPM_PER_RAD_S, 8);
    double r0 = c->s0 * PLOT_RPM_PER_RAD_S, r1 = c->s1 * PLOT_RPM_PER_RAD_S;
    size_t n = 0;
    for (double v = ceil(r0 / step - 1e-9) * step; v <= r1 + 1e-9 * step && n < MAX_DOTS; v += step) {
        double sv = v / PLOT_RPM_PER_RAD_S;
        for (size_t j = 0; j + 1 < s->n; j++) {
            double a0 = s->speed[j], a1 = s->speed[j + 1];
            if (!((a0 <= sv && sv <= a1) || (a1 <= sv && sv <= a0)) || a0 == a1)
                continue;
            double t = (sv - a0) / (a1 - a0);
            double x = c->xs[i][j] + t * (c->xs[i][j + 1] - c->xs[i][j]);
            double y = c->ys[i][j] + t * (c->ys[i][j + 1] - c->ys[i][j]);
            dx[n] = plot_axes_px(&c->a, x);
            dy[n] = plot_axes_py(&c->a, y);
            rpm[n] = v;
            if (isfinite(dx[n]) && isfinite(dy[n]))
                n++;
            break;
        }
    }
    return n;
}

/* How box b stands to the ring of radius r (px) about the centre: 1 if the ring's line
 * (with an air of m px each side) passes through it, else 0. */
static int crosses_ring(const polar_ctx *c, const canvas_box *b, double r, double m)
{
    double nx = fmax(b->x, fmin(c->cx, b->x + b->w)), ny = fmax(b->y, fmin(c->cy, b->y + b->h));
    double fx = fmax(fabs(b->x - c->cx), fabs(b->x + b->w - c->cx));
    double fy = fmax(fabs(b->y - c->cy), fabs(b->y + b->h - c->cy));
    return hypot(nx - c->cx, ny - c->cy) < r + m && hypot(fx, fy) > r - m;
}

/* The inner rings box b crosses. */
static int inner_rings_crossed(const polar_ctx *c, const canvas_box *b, double m)
{
    int n = 0;
    for (int r = 1; r < c->nring; r++)
        n += crosses_ring(c, b, r * c->ring / c->scale * c->k, m);
    return n;
}

/* Distance (px) from box b to the point (x, y); 0 inside. */
static double box_dist(const canvas_box *b, double x, double y)
{
    return hypot(x - fmax(b->x, fmin(x, b->x + b->w)), y - fmax(b->y, fmin(y, b->y + b->h)));
}

/* 1 if box b is nearer another of the nd dots than its own (px, py): a reader would take
 * it for the other's label. */
static int nearer_other(const canvas_box *b, double px, double py, const double *dx,
                        const double *dy, size_t nd)
{
    double own = box_dist(b, px, py);
    for (size_t k = 0; k < nd; k++)
        if ((dx[k] != px || dy[k] != py) && box_dist(b, dx[k], dy[k]) < own)
            return 1;
    return 0;
}

/* A speed label's candidates around its dot (px, py): eight directions at three
 * distances, the direction away from the centre first, none whose box (w x h) covers the
 * centre of the plot or another dot or touches the outer ring; those across no inner ring
 * first (plot_note_clear takes the first of those covering the least data), and before
 * all of them those nearer their own dot than any other (*nclear of them). Returns how
 * many went into an. */
static size_t label_places(const polar_ctx *c, double px, double py, double w, double h,
                           const double *dx, const double *dy, size_t nd, plot_anchor *an,
                           size_t *nclear)
{
    const plot_style *st = c->st;
    double ux = px - c->cx, uy = py - c->cy, ul = hypot(ux, uy);
    if (ul < 1) {
        ux = 1;
        uy = 0;
        ul = 1;
    }
    double base = atan2(uy / ul, ux / ul), g0 = st->pad + st->marker;
    static const double turn[8] = { 0, 0.785398, -0.785398, 1.570796, -1.570796, 2.356194,
                                    -2.356194, 3.141593 };
    static const double dist[3] = { 1, 2, 3.5 };
    double rdot = st->marker * 0.7 + st->line, rcen = 2.5 * st->pad;
    int nin[24];
    size_t n = 0;
    for (int q = 0; q < 3; q++)
        for (int t = 0; t < 8; t++) {
            double a = base + turn[t], ex = cos(a), ey = sin(a), g = g0 * dist[q];
            /* the box's near edge at g from the dot, along (ex, ey) */
            double bx = px + ex * g + (ex >= 0 ? 0 : -w), by = py + ey * g + (ey >= 0 ? 0 : -h);
            if (fabs(ex) < 0.38)
                bx = px + ex * g - w / 2;
            if (fabs(ey) < 0.38)
                by = py + ey * g - h / 2;
            canvas_box b = { bx, by, w, h };
            canvas_box cen = { c->cx - rcen, c->cy - rcen, 2 * rcen, 2 * rcen };
            int bad = plot_box_overlap(&b, &cen, 0);
            for (size_t k = 0; k < nd && !bad; k++) {
                canvas_box m = { dx[k] - rdot, dy[k] - rdot, 2 * rdot, 2 * rdot };
                bad = plot_box_overlap(&b, &m, 0);
            }
            /* the air plot_note_clear keeps around a note, and half the ring's line */
            double air = 0.3 * st->font_small + 0.5 * st->frame;
            if (!bad && !crosses_ring(c, &b, c->rout, air)) {
                an[n] = (plot_anchor){ bx, by, CANVAS_LEFT, CANVAS_TOP };
                /* sort key: ambiguous ones last, then by inner rings crossed */
                nin[n++] = 100 * nearer_other(&b, px, py, dx, dy, nd) +
                           inner_rings_crossed(c, &b, 0.5 * st->line_thin);
            }
        }
    *nclear = 0;
    for (size_t i = 0; i < n; i++)
        *nclear += nin[i] < 100;
    /* stable: clear of the other dots first, then those across fewer inner rings */
    for (size_t i = 1; i < n; i++)
        for (size_t j = i; j > 0 && nin[j - 1] > nin[j]; j--) {
            plot_anchor t = an[j];
            int u = nin[j];
            an[j] = an[j - 1];
            nin[j] = nin[j - 1];
            an[j - 1] = t;
            nin[j - 1] = u;
        }
    return n;
}

/* A thin line from label box b to its dot (x, y), where the label had to go nearer
 * another dot than its own; it stops short of the box and at the dot's edge. */
static int leader(canvas *cv, const plot_style *st, const canvas_box *b, double x, double y)
{
    double nx = fmax(b->x, fmin(x, b->x + b->w)), ny = fmax(b->y, fmin(y, b->y + b->h));
    double ux = x - nx, uy = y - ny, l = hypot(ux, uy), r = st->marker * 0.7, gap = 0.2 * st->pad;
    if (!(l > r + gap + 1))
        return AMB_OK;
    ux /= l;
    uy /= l;
    return canvas_line(cv, nx + ux * gap, ny + uy * gap, x - ux * r, y - uy * r, SPEED,
                       st->line_thin);
}

/* Speeds along the first measured series: dots, then labels placed clear of the centre,
 * the other dots and labels, each nearer its dot than any other, or joined to it by a
 * leader where no such place is free. */
static int speed_labels(plot_fig *f, const polar_ctx *c)
{
    const plot_style *st = c->st;
    canvas *cv = plot_fig_canvas(f);
    for (size_t i = 0; i < c->d->nseries; i++) {
        const plot_polar_series *s = &c->d->s[i];
        if (s->model || s->n < 2 || !(c->s1 > c->s0))
            continue;
        double dx[MAX_DOTS], dy[MAX_DOTS], rpm[MAX_DOTS];
        size_t nd = speed_dots(c, i, dx, dy, rpm);
        for (size_t q = 0; q < nd; q++)
            plot_draw_marker_px(cv, dx[q], dy[q], PLOT_MK_DOT, st->marker * 0.7, SPEED, st->line);
        for (size_t q = 0; q < nd; q++) {
            char sl[32];
            canvas_box m;
            snprintf(sl, sizeof sl, "%.0f rpm", rpm[q]);
            int rc = canvas_text_measure(cv, sl, st->font_small, &m);
            if (rc != AMB_OK)
                return rc;
            plot_anchor an[24];
            size_t nclear, na = label_places(c, dx[q], dy[q], m.w, m.h, dx, dy, nd, an, &nclear);
            int used = -1;
            /* nearer its own dot than any other if there is room */
            if ((rc = plot_note_clear(f, &c->a, sl, st->font_small, SPEED, an, nclear, c->data,
                                      c->d->nseries, &used)) != AMB_OK)
                return rc;
            if (used >= 0 || nclear == na)
                continue;
            /* else anywhere, with a leader from the label to its dot */
            if ((rc = plot_note_clear(f, &c->a, sl, st->font_small, SPEED, an + nclear,
                                      na - nclear, c->data, c->d->nseries, &used)) != AMB_OK)
                return rc;
            if (used >= 0) {
                const plot_anchor *p = &an[nclear + (size_t)used];
                canvas_box b = { p->x, p->y, m.w, m.h };
                if ((rc = leader(cv, st, &b, dx[q], dy[q])) != AMB_OK)
                    return rc;
            }
        }
        break;
    }
    return AMB_OK;
}

int plot_polar_draw(plot_fig *f, const plot_polar_data *d, const plot_opts *o)
{
    int rc = check(d);
    if (rc != AMB_OK)
        return rc;
    polar_ctx c;
    memset(&c, 0, sizeof c);
    c.d = d;
    c.st = plot_fig_style(f);
    plot_legend_entry e[MAX_SERIES];
    char lab[MAX_SERIES][80];
    if ((rc = tips(&c)) == AMB_OK && (rc = grid(f, &c, o)) == AMB_OK &&
        (rc = series(f, &c, e, lab)) == AMB_OK && (rc = ring_labels(f, &c)) == AMB_OK &&
        (rc = speed_labels(f, &c)) == AMB_OK && d->nseries > 1)
        rc = plot_legend_draw(f, &c.a, e, d->nseries, c.data, d->nseries, NULL);
    for (size_t i = 0; i < MAX_SERIES; i++) {
        amb_free(c.xs[i]);
        amb_free(c.ys[i]);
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
