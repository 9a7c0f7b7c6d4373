/* plot_order_label.c - where an order line leaves a data area, and its label there. */
#include "plot_order_label.h"

#include <math.h>
#include <stdio.h>

static const plot_rgb INK = { 34, 34, 34 };

/* Liang-Barsky: the part t0..t1 of the segment p + t d (t in [0, 1]) inside the box;
 * 0 if none. */
static int clip(const canvas_box *b, double x0, double y0, double dx, double dy, double *t0,
                double *t1)
{
    double p[4] = { -dx, dx, -dy, dy };
    double q[4] = { x0 - b->x, b->x + b->w - x0, y0 - b->y, b->y + b->h - y0 };
    *t0 = 0;
    *t1 = 1;
    for (int i = 0; i < 4; i++) {
        if (p[i] == 0) {
            if (q[i] < 0)
                return 0;
            continue;
        }
        double r = q[i] / p[i];
        if (p[i] < 0)
            *t0 = fmax(*t0, r);
        else
            *t1 = fmin(*t1, r);
    }
    return *t0 <= *t1;
}

plot_side plot_order_label_exit(const canvas_box *area, const double *px, const double *py,
                                size_t n, double *ex, double *ey)
{
    int seen = 0;
    *ex = *ey = NAN;
    for (size_t i = 0; i + 1 < n; i++) {
        double x0 = px[i], y0 = py[i], dx = px[i + 1] - x0, dy = py[i + 1] - y0, t0, t1;
        if (!isfinite(x0) || !isfinite(y0) || !isfinite(dx) || !isfinite(dy) ||
            !clip(area, x0, y0, dx, dy, &t0, &t1))
            continue;
        *ex = x0 + t1 * dx;
        *ey = y0 + t1 * dy;
        seen = 1;
    }
    if (!seen)
        return PLOT_SIDE_NONE;
    const double tol = 0.5;
    if (fabs(*ey - area->y) <= tol)
        return PLOT_SIDE_TOP;
    if (fabs(*ex - (area->x + area->w)) <= tol)
        return PLOT_SIDE_RIGHT;
    if (fabs(*ex - area->x) <= tol)
        return PLOT_SIDE_LEFT;
    if (fabs(*ey - (area->y + area->h)) <= tol)
        return PLOT_SIDE_BOTTOM;
    return PLOT_SIDE_INSIDE;
}

void plot_order_label_text(double n, char *s, size_t len)
{
    snprintf(s, len, "%s%gX", n < 0 ? "\u2212" : "", fabs(n));
}

double plot_order_label_width(plot_fig *f, const double *order, size_t norder, int two_sided)
{
    const plot_style *st = plot_fig_style(f);
    double w = 0;
    for (size_t k = 0; k < norder; k++)
        for (int sgn = 1; sgn >= (two_sided ? -1 : 1); sgn -= 2) {
            char lab[32];
            canvas_box m;
            plot_order_label_text(sgn * order[k], lab, sizeof lab);
            if (canvas_text_measure(plot_fig_canvas(f), lab, st->font_tick, &m) == AMB_OK)
                w = fmax(w, m.w);
        }
    return w + 0.7 * st->pad;   /* the tag's margin, 0.35 pad each side */
}

/* Beside the frame at height ey, x the label's inner edge (halign LEFT: right of the
 * frame; RIGHT: left of it), moved up and down by half label heights until clear. */
static int beside(plot_fig *f, const plot_axes *a, const char *lab, double x, int halign,
                  double ey, int *used)
{
    const plot_style *st = plot_fig_style(f);
    canvas_box m;
    int rc = canvas_text_measure(plot_fig_canvas(f), lab, st->font_tick, &m);
    if (rc != AMB_OK)
        return rc;
    enum { NSTEP = 13 };
    plot_anchor an[NSTEP];
    for (int k = 0; k < NSTEP; k++) {
        int off = (k + 1) / 2 * (k % 2 ? -1 : 1);   /* 0, -1, 1, -2, 2, ... */
        an[k] = (plot_anchor){ x, ey + off * 0.5 * (m.h + 0.7 * st->pad), halign, CANVAS_MIDDLE };
    }
    return plot_fig_tag(f, lab, st->font_tick, INK, a->panel, an, NSTEP, NULL, used);
}

/* Inside the area next to (ex, ey): left of it and below first (the place order labels
 * have always had on a colour map), mirrored where the line leaves through the left. */
static int inside(plot_fig *f, const plot_axes *a, const char *lab, plot_side s, double ex,
                  double ey, int *used)
{
    const plot_style *st = plot_fig_style(f);
    double g = st->pad * 1.5;
    int m = s == PLOT_SIDE_LEFT;
    int r = m ? CANVAS_LEFT : CANVAS_RIGHT, l = m ? CANVAS_RIGHT : CANVAS_LEFT;
    double dx = m ? -1 : 1;
    plot_anchor an[] = {
        { ex - dx * g, ey + g, r, CANVAS_TOP },
        { ex - dx * g, ey - g, r, CANVAS_BOTTOM },
        { ex + dx * g, ey + g, l, CANVAS_TOP },
        { ex - dx * 3 * g, ey + 3 * g, r, CANVAS_TOP },
        { ex - dx * g, ey + 4 * g, r, CANVAS_TOP },
    };
    return plot_fig_tag(f, lab, st->font_tick, INK, a->panel, an, 5, &a->area, used);
}

int plot_order_label_place(plot_fig *f, const plot_axes *a, const char *lab, plot_side s,
                           double ex, double ey, int outside, plot_label_at *at)
{
    const plot_style *st = plot_fig_style(f);
    const canvas_box *ar = &a->area;
    int used = -1, rc = AMB_OK;
    if (at)
        *at = PLOT_LABEL_NOWHERE;
    if (s == PLOT_SIDE_NONE || !isfinite(ex) || !isfinite(ey))
        return AMB_OK;
    if (outside && s == PLOT_SIDE_TOP) {
        /* above the frame, over the line's end (beside it if taken) */
        double gy = ar->y - 0.5 * st->pad, gx = 0.5 * st->pad;
        plot_anchor top[] = { { ex, gy, CANVAS_CENTER, CANVAS_BOTTOM },
                              { ex - gx, gy, CANVAS_RIGHT, CANVAS_BOTTOM },
                              { ex + gx, gy, CANVAS_LEFT, CANVAS_BOTTOM } };
        rc = plot_fig_tag(f, lab, st->font_tick, INK, a->panel, top, 3, NULL, &used);
    } else if (outside && s == PLOT_SIDE_RIGHT) {
        rc = beside(f, a, lab, ar->x + ar->w + 0.5 * st->frame + 0.5 * st->pad, CANVAS_LEFT,
                    ey, &used);
    } else if (outside && s == PLOT_SIDE_LEFT) {
        /* where the tick labels are: the frame's tick marks stay clear */
        rc = beside(f, a, lab, ar->x - st->tick_len - 0.5 * st->pad, CANVAS_RIGHT, ey, &used);
    }
    if (rc != AMB_OK)
        return rc;
    if (used >= 0) {
        if (at)
            *at = PLOT_LABEL_OUTSIDE;
        return AMB_OK;
    }
    if ((rc = inside(f, a, lab, s, ex, ey, &used)) != AMB_OK)
        return rc;
    if (at && used >= 0)
        *at = PLOT_LABEL_INSIDE;
    return AMB_OK;
}
