/* plot_waterfall.c - streamed waterfall: a peak-hold grid of one cell per map pixel, and
 * a bounded set of cascade lines. */
#include "plot_waterfall.h"

#include <float.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "plot_colorbar.h"
#include "plot_draw.h"
#include "plot_order_label.h"
#include "plot_units.h"

static const plot_rgb NODATA = { 235, 235, 235 };
static const plot_rgb WHITE = { 255, 255, 255 };
static const plot_rgb INK = { 34, 34, 34 };

/* The cascade in oblique 3-D: the back (last) spectrum is shifted right by this fraction
 * of the frequency span; the frequency axis reads for the front (first) one. A two-sided
 * (full spectrum) cascade is drawn straight, so that -nX mirrors +nX about 0 Hz. */
#define OBLIQUE_1 0.25
#define OBLIQUE(s) ((s)->fmin < 0 ? 0.0 : OBLIQUE_1)

struct plot_waterfall {
    plot_waterfall_spec sp;
    char channel[64];
    char unit[24];
    char title[256];
    char kind[64];
    plot_fig *f;
    plot_axes ax;            /* the map or the cascade */
    canvas_box cbar;         /* room for the colour bar (map) */
    int ncol, nrow;          /* map grid: area pixels */
    float *grid;             /* ncol * nrow, column-major, top row first; < 0: empty */
    double *colsum;          /* ncol, sum of speeds (rad/s) that fell in each column */
    unsigned *coln;          /* ncol, spectra per column */
    size_t nline;            /* cascade slots */
    int lw;                  /* cascade: pixel columns of the frequency axis */
    float *line;             /* nline * lw, channel units; < 0: empty */
    double *line_x;          /* nline, speed (rad/s) or time (s) of the spectrum kept */
    double *line_dist;       /* nline, its distance from the slot's own position; < 0 none */
    double *line_speed;      /* nline, rad/s */
    double amp_seen;         /* largest amplitude folded in, channel units */
    double headroom;         /* cascade: rad/s or s above the last line for its peaks */
    size_t nadd, ndrop;
};

void plot_waterfall_spec_init(plot_waterfall_spec *s)
{
    memset(s, 0, sizeof *s);
    s->fmax = 1000;
    s->db = 1;
}

plot_waterfall *plot_waterfall_free(plot_waterfall *w)
{
    if (w) {
        plot_fig_free(w->f);
        amb_free(w->grid);
        amb_free(w->colsum);
        amb_free(w->coln);
        amb_free(w->line);
        amb_free(w->line_x);
        amb_free(w->line_dist);
        amb_free(w->line_speed);
        amb_free(w);
    }
    return NULL;
}

/* Display value of the x axis for a spectrum at time t and speed (rad/s). */
static double xval(const plot_waterfall *w, double t, double speed)
{
    return w->sp.xaxis == PLOT_WF_TIME ? t : speed;
}

/* Cascade: the sides (1 right, 2 left) that order lines leave the frame through below
 * its top, from the axes' ranges: a line runs from the bottom to the top of the frame
 * (through the headroom) at f = n speed / 2 pi, shifted right with its height when
 * oblique; on a time axis the speed at the top is the highest (speed_max). */
static int side_exits(const plot_waterfall *w)
{
    const plot_waterfall_spec *s = &w->sp;
    double lo = s->xmin, hi = s->xmax, top = hi + w->headroom;
    int speed_x = s->xaxis == PLOT_WF_SPEED;
    double stop = speed_x ? top : s->speed_max, sbot = speed_x ? lo : 0;
    double shift = OBLIQUE(s) * (s->fmax - s->fmin), fhi = s->fmax + shift;
    if (!(stop > 0) || !(hi > lo))
        return 0;
    int sides = 0;
    for (size_t k = 0; k < s->norder * (s->fmin < 0 ? 2 : 1); k++) {
        double n = s->order[k % s->norder] * (k >= s->norder ? -1 : 1);
        double fb = n * sbot * PLOT_HZ_PER_RAD_S;
        double ft = n * stop * PLOT_HZ_PER_RAD_S + shift * (top - lo) / (hi - lo);
        if (fb > fhi || fb < s->fmin)
            continue;   /* not on the picture at the bottom: not drawn or enters later */
        if (ft > fhi)
            sides |= 1;
        if (ft < s->fmin)
            sides |= 2;
    }
    return sides;
}

/* Cascade: room outside the frame for the labels of order lines that leave through a
 * side: a column at the right; at the left the tick labels' column, widened if a label
 * is wider than the tick labels. Lays the axes out again if the room changed. */
static int side_room(plot_waterfall *w)
{
    int sides = side_exits(w), rc = AMB_OK;
    if (!sides)
        return AMB_OK;
    const plot_style *st = plot_fig_style(w->f);
    double lw = plot_order_label_width(w->f, w->sp.order, w->sp.norder, w->sp.fmin < 0);
    double grow_l = 0, grow_r = sides & 1 ? lw + 0.5 * st->frame + 0.5 * st->pad : 0;
    if (sides & 2) {
        double wy = 0;   /* the widest tick label */
        for (size_t i = 0; i < w->ax.y.t.n; i++) {
            canvas_box m;
            if ((rc = canvas_text_measure(plot_fig_canvas(w->f), w->ax.y.t.label[i],
                                          st->font_tick, &m)) != AMB_OK)
                return rc;
            wy = fmax(wy, m.w);
        }
        grow_l = fmax(0, lw - wy);
    }
    if (grow_l + grow_r <= 0)
        return AMB_OK;
    w->ax.outer.x += grow_l;
    w->ax.outer.w -= grow_l + grow_r;
    return plot_axes_layout(&w->ax, w->f);
}

int plot_waterfall_create(const plot_waterfall_spec *s, const plot_opts *o,
                          plot_waterfall **out)
{
    *out = NULL;
    if (!s || !(s->fmax > 0) || !isfinite(s->fmax) || !isfinite(s->xmin) || !isfinite(s->xmax) ||
        s->db_range < 0 || s->db_ref < 0 || s->amp_max < 0 || s->amp_scale < 0 ||
        s->norder > PLOT_WF_MAX_ORDERS || s->cascade_lines > 1000 || !(s->fmin < s->fmax) ||
        !isfinite(s->fmin) || !isfinite(s->f0))
        return AMB_EINPUT;
    plot_waterfall *w = amb_calloc(1, sizeof *w);
    if (!w)
        return AMB_ENOMEM;
    w->sp = *s;
    snprintf(w->channel, sizeof w->channel, "%s", s->channel ? s->channel : "");
    snprintf(w->unit, sizeof w->unit, "%s", s->amp_unit ? s->amp_unit : "\u00b5m");
    w->sp.channel = w->channel;
    w->sp.amp_unit = w->unit;
    snprintf(w->kind, sizeof w->kind, "%s", s->title_kind ? s->title_kind :
             s->style == PLOT_WF_CASCADE ? "Cascade" : "Waterfall");
    w->sp.title_kind = w->kind;
    if (w->sp.db_ref == 0) w->sp.db_ref = 1e-6;
    if (w->sp.db_range == 0) w->sp.db_range = 60;
    if (w->sp.amp_scale == 0) w->sp.amp_scale = 1e6;
    if (w->sp.norder == 0) {
        w->sp.norder = 2;
        w->sp.order[0] = 1;
        w->sp.order[1] = 2;
    }
    if (w->sp.cascade_lines == 0) w->sp.cascade_lines = 40;
    if (w->sp.cascade_lines < 2) w->sp.cascade_lines = 2;
    double lo = fmin(s->xmin, s->xmax), hi = fmax(s->xmin, s->xmax);
    plot_ticks_widen(&lo, &hi);    /* a constant speed still gets an axis */
    w->sp.xmin = lo;
    w->sp.xmax = hi;

    int wc = plot_fig_create(o, &w->f), rc;
    if (wc < 0) {
        plot_waterfall_free(w);
        return wc;
    }
    const plot_style *st = plot_fig_style(w->f);
    if (o && o->title)
        snprintf(w->title, sizeof w->title, "%s", o->title);
    else
        snprintf(w->title, sizeof w->title, "%s of %s%s", w->kind,
                 w->channel[0] ? w->channel : "the channel",
                 s->xaxis == PLOT_WF_TIME ? " against time" : " against speed");
    double top = 1.5 * st->pad + plot_fig_title_height(w->f, w->title);
    if (s->style != PLOT_WF_MAP) {
        /* cascade: a row above the frame for the order labels, clear of the spectra */
        canvas_box m;
        if ((rc = canvas_text_measure(plot_fig_canvas(w->f), "\u22122X", st->font_tick, &m)) != AMB_OK)
            goto fail;
        top += m.h + 1.5 * st->pad;
    }
    canvas_box outer = { st->pad, top, plot_fig_width(w->f) - 2 * st->pad,
                         plot_fig_height(w->f) - top - st->pad };
    int speed_x = s->xaxis == PLOT_WF_SPEED;
    double xs = speed_x ? PLOT_RPM_PER_RAD_S : 1;
    const char *xt = speed_x ? "Speed" : "Time", *xu = speed_x ? "rpm" : "s";
    plot_axes_init(&w->ax, &outer, plot_fig_new_panel(w->f));
    w->ax.grid = o ? o->grid : 0;
    if (s->style == PLOT_WF_MAP) {
        double cw = plot_colorbar_width(w->f, "\u2212000.0");
        w->ax.outer.w -= cw;
        w->cbar = (canvas_box){ w->ax.outer.x + w->ax.outer.w, 0, cw, 0 };
        plot_axis_set(&w->ax.x, lo, hi, xs, xt, xu, PLOT_AX_FIXED);
        plot_axis_set(&w->ax.y, s->fmin, s->fmax, 1, "Frequency", "Hz", PLOT_AX_FIXED);
    } else {
        /* headroom above the last line for its peaks: four line spacings */
        double sp = (hi - lo) / (w->sp.cascade_lines - 1);
        plot_axis_set(&w->ax.x, s->fmin, s->fmax + OBLIQUE(s) * (s->fmax - s->fmin), 1,
                      s->fmin < 0 ? "Frequency (\u2212 backward whirl, + forward)" :
                      "Frequency of the front spectrum", "Hz", PLOT_AX_FIXED);
        w->headroom = 4 * sp;
        plot_axis_set(&w->ax.y, lo, hi + w->headroom, xs, xt, xu, PLOT_AX_FIXED);
    }
    if ((rc = plot_axes_layout(&w->ax, w->f)) != AMB_OK ||
        (s->style != PLOT_WF_MAP && (rc = side_room(w)) != AMB_OK))
        goto fail;
    rc = AMB_ENOMEM;
    if (s->style == PLOT_WF_MAP) {
        w->ncol = (int)lround(w->ax.area.w);
        w->nrow = (int)lround(w->ax.area.h);
        w->grid = amb_alloc((size_t)w->ncol * (size_t)w->nrow, sizeof *w->grid);
        w->colsum = amb_calloc((size_t)w->ncol, sizeof *w->colsum);
        w->coln = amb_calloc((size_t)w->ncol, sizeof *w->coln);
        if (!w->grid || !w->colsum || !w->coln)
            goto fail;
        for (size_t i = 0; i < (size_t)w->ncol * (size_t)w->nrow; i++)
            w->grid[i] = -1;
    } else {
        /* no more lines than the height holds at a few pixels apart */
        size_t fit = (size_t)fmax(5, floor(w->ax.area.h / fmax(4, 6 * st->scale)));
        w->nline = w->sp.cascade_lines < fit ? w->sp.cascade_lines : fit;
        w->lw = (int)lround(w->ax.area.w / (1 + OBLIQUE(s)));
        w->line = amb_alloc(w->nline * (size_t)w->lw, sizeof *w->line);
        w->line_x = amb_calloc(w->nline, sizeof *w->line_x);
        w->line_dist = amb_alloc(w->nline, sizeof *w->line_dist);
        w->line_speed = amb_calloc(w->nline, sizeof *w->line_speed);
        if (!w->line || !w->line_x || !w->line_dist || !w->line_speed)
            goto fail;
        for (size_t i = 0; i < w->nline; i++)
            w->line_dist[i] = -1;
    }
    *out = w;
    return wc;
fail:
    plot_waterfall_free(w);
    return rc;
}

/* Resample a spectrum (bin k at f0 + k df) onto n cells covering [fmin, fmax] (cell 0 at
 * fmin): the peak of the bins inside each cell, or the value interpolated at the cell
 * centre where bins are sparser than cells. out[i] = max(out[i], that) for i = 0..n-1,
 * with stride. */
typedef struct fold_axis {
    double f0, df, fmin, fmax;   /* Hz */
} fold_axis;

static void fold(const double *amp, size_t nbin, const fold_axis *fa, float *out,
                 long n, long stride, int reverse, double *seen)
{
    const double df = fa->df, fmin = fa->fmin, span = fa->fmax - fa->fmin;
    for (size_t k = 0; k < nbin; k++) {
        double f = fa->f0 + k * df;
        if (f < fmin || f > fa->fmax || !isfinite(amp[k]))
            continue;
        long c = (long)floor((f - fmin) / span * n);
        if (c >= n) c = n - 1;
        long i = reverse ? n - 1 - c : c;
        if (amp[k] > out[i * stride]) out[i * stride] = (float)amp[k];
        if (amp[k] > *seen) *seen = amp[k];
    }
    if (df * 1.0 <= span / n)   /* every cell holds a bin */
        return;
    for (long c = 0; c < n; c++) {
        double fc = fmin + (c + 0.5) / n * span, kk = (fc - fa->f0) / df;
        if (kk < 0)
            continue;
        size_t k0 = (size_t)floor(kk);
        if (k0 + 1 >= nbin)
            break;
        double t = kk - k0, v = (1 - t) * amp[k0] + t * amp[k0 + 1];
        long i = reverse ? n - 1 - c : c;
        if (isfinite(v) && v > out[i * stride]) out[i * stride] = (float)v;
    }
}

int plot_waterfall_add(plot_waterfall *w, double t, double speed, const double *amp,
                       size_t nbin, double df)
{
    if (!(df > 0) || !isfinite(df))
        return AMB_EINPUT;
    double x = xval(w, t, speed);
    if (!isfinite(x) || x < w->sp.xmin || x > w->sp.xmax || nbin == 0) {
        w->ndrop++;
        return AMB_OK;
    }
    w->nadd++;
    if (w->sp.style == PLOT_WF_MAP) {
        /* column of the x value on the axis shown */
        double xs = w->ax.x.scale;
        long c = (long)floor((x * xs - w->ax.x.lo) / (w->ax.x.hi - w->ax.x.lo) * w->ncol);
        if (c < 0) c = 0;
        if (c >= w->ncol) c = w->ncol - 1;
        fold_axis fa = { w->sp.f0, df, w->sp.fmin, w->sp.fmax };
        fold(amp, nbin, &fa, w->grid + (size_t)c * w->nrow, w->nrow, 1, 1, &w->amp_seen);
        if (isfinite(speed)) {
            w->colsum[c] += speed;
            w->coln[c]++;
        }
        return AMB_OK;
    }
    /* cascade: keep the spectrum nearest each slot's position */
    double span = w->sp.xmax - w->sp.xmin, pos = (x - w->sp.xmin) / span * (w->nline - 1);
    size_t j = (size_t)lround(pos);
    if (j >= w->nline) j = w->nline - 1;
    double d = fabs(pos - (double)j);
    double seen = w->amp_seen;
    float *row = w->line + j * (size_t)w->lw;
    if (w->line_dist[j] >= 0 && d >= w->line_dist[j]) {
        /* not kept, but the scale still knows its peak */
        for (size_t k = 0; k < nbin; k++) {
            double fk = w->sp.f0 + k * df;
            if (fk >= w->sp.fmin && fk <= w->sp.fmax && isfinite(amp[k]) && amp[k] > seen)
                seen = amp[k];
        }
        w->amp_seen = seen;
        return AMB_OK;
    }
    for (int i = 0; i < w->lw; i++)
        row[i] = -1;
    fold_axis fa = { w->sp.f0, df, w->sp.fmin, w->sp.fmax };
    fold(amp, nbin, &fa, row, w->lw, 1, 0, &w->amp_seen);
    w->line_dist[j] = d;
    w->line_x[j] = x;
    w->line_speed[j] = speed;
    return AMB_OK;
}

/* Cascade: the rightward shift (px) of the spectrum at x (speed or time). */
static double oblique(const plot_waterfall *w, double x)
{
    return OBLIQUE(&w->sp) * w->lw * (x - w->sp.xmin) / (w->sp.xmax - w->sp.xmin);
}

/* Display value of an amplitude: dB re db_ref, or linear in the display unit. */
static double shown(const plot_waterfall *w, double a)
{
    if (w->sp.db)
        return 20 * log10(fmax(a, 1e-300) / w->sp.db_ref);
    return a * w->sp.amp_scale;
}

/* The colour (or height) scale: [lo, hi] in display values. */
static void scale_range(const plot_waterfall *w, double *lo, double *hi)
{
    if (w->sp.db) {
        double top = w->amp_seen > 0 ? shown(w, w->amp_seen) : 0;
        *hi = ceil(top / 5 - 1e-9) * 5;
        *lo = *hi - w->sp.db_range;
    } else {
        double top = w->sp.amp_max > 0 ? w->sp.amp_max : w->amp_seen;
        *lo = 0;
        *hi = top > 0 ? top * w->sp.amp_scale : 1;
    }
}

/* Order lines and their labels. */
static int orders(plot_waterfall *w)
{
    plot_fig *f = w->f;
    const plot_style *st = plot_fig_style(f);
    const plot_axes *a = &w->ax;
    int map = w->sp.style == PLOT_WF_MAP, rc = AMB_OK;
    /* thin and broken, so the ridge it marks shows through the gaps */
    plot_line ln = { map ? WHITE : plot_palette_series(1), st->line_thin, 6 * st->scale + 2,
                     6 * st->scale + 3 };
    /* a two-sided axis (full spectra) has -nX beside +nX */
    size_t nline = w->sp.fmin < 0 ? 2 * w->sp.norder : w->sp.norder;
    for (size_t k = 0; k < nline; k++) {
        double n = w->sp.order[k % w->sp.norder] * (k >= w->sp.norder ? -1 : 1);
        double px[2048], py[2048];
        size_t np = 0;
        if (w->sp.xaxis == PLOT_WF_SPEED) {
            /* f = n speed / 2 pi, a straight line through the origin */
            double s0 = w->sp.xmin, s1 = w->sp.xmax;
            double xs[2] = { s0, s1 }, fs[2] = { n * s0 * PLOT_HZ_PER_RAD_S, n * s1 * PLOT_HZ_PER_RAD_S };
            for (int i = 0; i < 2; i++) {
                px[np] = map ? plot_axes_px(a, xs[i]) : plot_axes_px(a, fs[i]) + oblique(w, xs[i]);
                py[np] = map ? plot_axes_py(a, fs[i]) : plot_axes_py(a, xs[i]);
                np++;
            }
        } else if (map) {
            for (int c = 0; c < w->ncol && np < 2048; c++) {
                if (!w->coln[c]) continue;
                double sp = w->colsum[c] / w->coln[c];
                px[np] = a->area.x + c + 0.5;
                py[np] = plot_axes_py(a, n * sp * PLOT_HZ_PER_RAD_S);
                np++;
            }
        } else {
            for (size_t j = 0; j < w->nline && np < 2048; j++) {
                if (w->line_dist[j] < 0 || !isfinite(w->line_speed[j])) continue;
                px[np] = plot_axes_px(a, n * w->line_speed[j] * PLOT_HZ_PER_RAD_S) +
                         oblique(w, w->line_x[j]);
                py[np] = plot_axes_py(a, w->line_x[j]);
                np++;
            }
        }
        if (np < 2)
            continue;
        if (!map && py[np - 1] < py[np - 2] && np < 2048) {
            /* cascade: on through the headroom to the top of the frame, where the label
             * goes above it */
            double t = (a->area.y - py[np - 2]) / (py[np - 1] - py[np - 2]);
            px[np] = px[np - 2] + t * (px[np - 1] - px[np - 2]);
            py[np] = a->area.y;
            np++;
        }
        plot_axes_clip(a, f);
        rc = plot_draw_polyline_px(plot_fig_canvas(f), px, py, np, &ln);
        plot_axes_clip(NULL, f);
        if (rc != AMB_OK)
            return rc;
        /* the label where the line leaves the area: a cascade's outside the frame */
        double lx, ly;
        plot_side side = plot_order_label_exit(&a->area, px, py, np, &lx, &ly);
        char lab[32];
        plot_order_label_text(n, lab, sizeof lab);
        if ((rc = plot_order_label_place(f, a, lab, side, lx, ly, !map, NULL)) != AMB_OK)
            return rc;
    }
    return AMB_OK;
}

/* The map's column whose data column c shows: itself, or where it is empty the nearest
 * filled one when the gap is small (a fast run-up gives fewer spectra than pixels, and
 * the axis reaches the log's ends, half a frame beyond the outer spectra's centres); -1
 * ("no data" grey) when it is not. *last: the last filled column before c (-1 none). */
static long map_source(const plot_waterfall *w, long c, long *last)
{
    size_t nr = (size_t)w->nrow;
    long maxgap = (long)fmax(3, 0.05 * w->ncol), src = -1;
    if (w->grid[(size_t)c * nr] >= 0 || w->coln[c]) {
        *last = c;
        return c;
    }
    long r = c + 1;
    while (r < w->ncol && !(w->grid[(size_t)r * nr] >= 0 || w->coln[r])) r++;
    int hasr = r < w->ncol, hasl = *last >= 0;
    if (hasl && hasr && r - *last <= maxgap)
        src = (c - *last <= r - c) ? *last : r;
    /* at the ends: the first and last spectra's frames reach the log's ends, half a
     * frame beyond their centres */
    else if (hasl && !hasr && c - *last <= maxgap)
        src = *last;
    else if (!hasl && hasr && r - c <= maxgap)
        src = r;
    return src;
}

/* The colour map: the grid turned into colours a band of columns at a time (the
 * picture is the same for any band width; a whole-map RGB copy would be the largest
 * allocation of the command after the canvas and the grid). */
static int draw_map(plot_waterfall *w)
{
    plot_rgb lut[256];
    int rc = canvas_colormap_viridis(lut);
    if (rc != AMB_OK)
        return rc;
    double lo, hi;
    scale_range(w, &lo, &hi);
    size_t nr = (size_t)w->nrow;
    long band = w->sp.map_band > 0 ? (long)w->sp.map_band : 16;
    if (band > w->ncol)
        band = w->ncol;
    unsigned char *rgb = amb_alloc((size_t)band * nr, 3);
    if (!rgb)
        return AMB_ENOMEM;
    canvas_clip(plot_fig_canvas(w->f), NULL);
    long last = -1;
    for (long c0 = 0; c0 < w->ncol && rc == AMB_OK; c0 += band) {
        long bw = w->ncol - c0 < band ? w->ncol - c0 : band;
        for (long c = c0; c < c0 + bw; c++) {
            long src = map_source(w, c, &last);
            for (size_t i = 0; i < nr; i++) {
                unsigned char *p = rgb + (i * (size_t)bw + (size_t)(c - c0)) * 3;
                float v = src >= 0 ? w->grid[(size_t)src * nr + i] : -1;
                plot_rgb col = v >= 0 ? lut[plot_colorbar_index(shown(w, v), lo, hi)] : NODATA;
                p[0] = col.r;
                p[1] = col.g;
                p[2] = col.b;
            }
        }
        rc = canvas_blit_rgb(plot_fig_canvas(w->f), (int)lround(w->ax.area.x) + (int)c0,
                             (int)lround(w->ax.area.y), (int)bw, w->nrow, rgb);
    }
    amb_free(rgb);
    if (rc != AMB_OK)
        return rc;
    if ((rc = orders(w)) != AMB_OK || (rc = plot_axes_frame(&w->ax, w->f)) != AMB_OK)
        return rc;
    canvas_box cb = { w->cbar.x, w->ax.area.y, w->cbar.w, w->ax.area.h };
    char title[64];
    if (w->sp.db)
        snprintf(title, sizeof title, "Amplitude 0-pk, dB re %g %s",
                 w->sp.db_ref * w->sp.amp_scale, w->unit);
    else
        snprintf(title, sizeof title, "Amplitude 0-pk");
    return plot_colorbar_draw(w->f, &cb, lo, hi, title, w->sp.db ? "" : w->unit, NULL);
}

static int draw_cascade(plot_waterfall *w)
{
    plot_fig *f = w->f;
    const plot_style *st = plot_fig_style(f);
    canvas *cv = plot_fig_canvas(f);
    const plot_axes *a = &w->ax;
    double lo, hi;
    scale_range(w, &lo, &hi);
    /* the top of the scale reaches the headroom left above the last line */
    double hmax = a->area.h / (a->y.hi - a->y.lo) * w->headroom * a->y.scale;
    int n = w->lw, rc = AMB_OK;
    double *px = amb_alloc((size_t)n + 2, sizeof *px), *py = amb_alloc((size_t)n + 2, sizeof *py);
    if (!px || !py) {
        rc = AMB_ENOMEM;
        goto done;
    }
    plot_line ln = { plot_palette_series(0), st->line_thin, 0, 0 };
    plot_axes_clip(a, f);
    for (size_t jj = w->nline; jj-- > 0;) {   /* back (top) to front (bottom) */
        if (w->line_dist[jj] < 0)
            continue;
        const float *row = w->line + jj * (size_t)n;
        double base = plot_axes_py(a, w->line_x[jj]), dx = oblique(w, w->line_x[jj]);
        int m = 0;
        for (int i = 0; i < n; i++) {
            double v = row[i] >= 0 ? (shown(w, row[i]) - lo) / (hi - lo) : 0;
            px[m] = a->area.x + i + 0.5 + dx;
            py[m] = base - fmax(0, v) * hmax;
            m++;
        }
        px[m] = px[m - 1]; py[m] = base; m++;
        px[m] = px[0]; py[m] = base; m++;
        if ((rc = canvas_fill_polygon(cv, px, py, (size_t)m, WHITE)) != AMB_OK ||
            (rc = canvas_polyline(cv, px, py, (size_t)m - 2, 0, ln.col, ln.width)) != AMB_OK)
            break;
    }
    plot_axes_clip(NULL, f);
    if (rc != AMB_OK)
        goto done;
    if ((rc = orders(w)) != AMB_OK || (rc = plot_axes_frame(a, f)) != AMB_OK)
        goto done;
    /* the amplitude scale: a bar of a nice amplitude at the right edge */
    {
        double step = plot_ticks_step((hi - lo) / 2, 1);
        double len = step / (hi - lo) * hmax;
        char lab[64];
        if (w->sp.db)
            snprintf(lab, sizeof lab, "%g dB re %g %s", step, w->sp.db_ref * w->sp.amp_scale,
                     w->unit);
        else if (!strcmp(w->unit, "\u00b5m") && w->sp.amp_scale == 1e6)
            plot_units_format_length(step / w->sp.amp_scale, lab, sizeof lab);
        else
            snprintf(lab, sizeof lab, "%g %s", step, w->unit);
        double x = a->area.x + a->area.w - 2 * st->pad, y1 = a->area.y + a->area.h - 2 * st->pad;
        canvas_box m;
        canvas_text_measure(cv, lab, st->font_tick, &m);
        canvas_box bar = { x - m.w - 3 * st->pad, y1 - fmax(len, m.h) - st->pad,
                           m.w + 3 * st->pad + st->pad, fmax(len, m.h) + 2 * st->pad };
        if (len <= a->area.h / 2 && !plot_fig_box_collides(f, &bar)) {
            canvas_rect(cv, &bar, WHITE, 0);
            canvas_line(cv, x, y1, x, y1 - len, INK, st->line);
            canvas_line(cv, x - st->pad, y1, x + 0.3 * st->pad, y1, INK, st->line_thin);
            canvas_line(cv, x - st->pad, y1 - len, x + 0.3 * st->pad, y1 - len, INK, st->line_thin);
            rc = plot_fig_text(f, lab, x - 1.5 * st->pad, y1 - len / 2, st->font_tick,
                               CANVAS_RIGHT, CANVAS_MIDDLE, 0, INK, PLOT_BOX_NOTE, a->panel, NULL);
        }
    }
done:
    amb_free(px);
    amb_free(py);
    return rc;
}

int plot_waterfall_draw(plot_waterfall *w)
{
    int rc = plot_fig_title(w->f, w->title, NULL);
    if (rc != AMB_OK || (rc = plot_axes_draw(&w->ax, w->f)) != AMB_OK)
        return rc;
    return w->sp.style == PLOT_WF_MAP ? draw_map(w) : draw_cascade(w);
}

static int csv_rows(FILE *f, const void *data)
{
    const plot_waterfall *w = data;
    int speed_x = w->sp.xaxis == PLOT_WF_SPEED;
    const char *ua = w->sp.amp_scale == 1e6 ? "um" : w->sp.amp_scale == 1e3 ? "mm" : "";
    fprintf(f, "# %s of %s: amplitude 0-pk [%s], peak over each cell, as drawn\n",
            w->sp.style == PLOT_WF_MAP ? "waterfall" : "cascade", w->channel, ua);
    if (w->sp.style == PLOT_WF_MAP) {
        fprintf(f, "%s", speed_x ? "speed[rpm]" : "time[s]");
        for (int i = w->nrow - 1; i >= 0; i--)
            fprintf(f, ",%.6gHz", w->sp.fmin + (w->nrow - 1 - i + 0.5) / w->nrow *
                    (w->sp.fmax - w->sp.fmin));
        fputc('\n', f);
        for (int c = 0; c < w->ncol; c++) {
            const float *g = w->grid + (size_t)c * w->nrow;
            if (!(g[0] >= 0) && !w->coln[c])
                continue;
            fprintf(f, "%.6g", plot_axes_x_of(&w->ax, w->ax.area.x + c + 0.5) * w->ax.x.scale);
            for (int i = w->nrow - 1; i >= 0; i--)
                fprintf(f, ",%.6g", g[i] >= 0 ? g[i] * w->sp.amp_scale : NAN);
            fputc('\n', f);
        }
    } else {
        fprintf(f, "%s", speed_x ? "speed[rpm]" : "time[s]");
        for (int i = 0; i < w->lw; i++)
            fprintf(f, ",%.6gHz", w->sp.fmin + (i + 0.5) / w->lw * (w->sp.fmax - w->sp.fmin));
        fputc('\n', f);
        for (size_t j = 0; j < w->nline; j++) {
            if (w->line_dist[j] < 0)
                continue;
            fprintf(f, "%.6g", w->line_x[j] * (speed_x ? PLOT_RPM_PER_RAD_S : 1));
            for (int i = 0; i < w->lw; i++) {
                float v = w->line[j * (size_t)w->lw + i];
                fprintf(f, ",%.6g", v >= 0 ? v * w->sp.amp_scale : NAN);
            }
            fputc('\n', f);
        }
    }
    return AMB_OK;
}

int plot_waterfall_csv(const plot_waterfall *w, const char *path)
{
    return plot_csv_write(path, csv_rows, w);
}

int plot_waterfall_finish(plot_waterfall *w, const char *png, const char *csv)
{
    int rc = plot_waterfall_draw(w);
    if (rc == AMB_OK && png)
        rc = plot_fig_write_png(w->f, png);
    if (rc == AMB_OK && csv)
        rc = plot_waterfall_csv(w, csv);
    return rc;
}

plot_fig *plot_waterfall_fig(plot_waterfall *w) { return w->f; }
const plot_axes *plot_waterfall_axes(const plot_waterfall *w) { return &w->ax; }

void plot_waterfall_counts(const plot_waterfall *w, size_t *added, size_t *dropped)
{
    *added = w->nadd;
    *dropped = w->ndrop;
}

size_t plot_waterfall_bytes(const plot_waterfall *w)
{
    size_t nc = (size_t)w->ncol, nr = (size_t)w->nrow;
    return nc * nr * sizeof(float) + nc * (sizeof(double) + sizeof(unsigned)) +
           w->nline * (size_t)w->lw * sizeof(float) + w->nline * 3 * sizeof(double);
}
