/* plot_waterfall.h - spectra against speed (or time), streamed: as a colour map (x speed
 * in rpm, y frequency in Hz, amplitude in dB or linear on the viridis scale, with a
 * colour bar) or as a cascade of lines (x frequency, each spectrum drawn at the height
 * of its speed). Order lines (1X, 2X, ...) are drawn and labelled on both.
 *
 * Memory is bounded by the picture, not by the log: each spectrum handed to
 * plot_waterfall_add is folded into a grid of one cell per pixel of the map (the peak of
 * everything that falls in a cell), and the cascade keeps at most cascade_lines spectra,
 * resampled to the pixel columns of its frequency axis (the one nearest each of
 * cascade_lines evenly spaced speeds). Spectra are not kept.
 *
 *   plot_waterfall *w = NULL;
 *   plot_waterfall_create(&spec, &opts, &w);
 *   while (spectrum_next(s, amp, &t, &speed) == AMB_OK)
 *       plot_waterfall_add(w, t, speed, amp, nbin, df);
 *   plot_waterfall_finish(w, "wf.png", "wf.csv");
 *   w = plot_waterfall_free(w);
 */
#ifndef PLOT_WATERFALL_H
#define PLOT_WATERFALL_H

#include <stddef.h>

#include "plot_axes.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum plot_wf_style {
    PLOT_WF_MAP = 0,         /* colour map with colour bar */
    PLOT_WF_CASCADE = 1      /* cascade of lines */
} plot_wf_style;

typedef enum plot_wf_x {
    PLOT_WF_SPEED = 0,       /* spectra placed by speed (run-ups, run-downs) */
    PLOT_WF_TIME = 1         /* placed by time (constant speed, or speed unknown) */
} plot_wf_x;

#define PLOT_WF_MAX_ORDERS 8

typedef struct plot_waterfall_spec {
    const char *channel;     /* channel name for the title ("xA"); copied */
    plot_wf_style style;
    plot_wf_x xaxis;
    double xmin, xmax;       /* rad/s (speed) or s (time): the range of the speed/time
                                axis; spectra outside it are dropped */
    double fmax;             /* Hz, top of the frequency axis (> 0) */
    double fmin;             /* Hz, bottom of the frequency axis (< fmax): 0, or -fmax for
                                full spectra (backward whirl below 0, order lines +-nX) */
    double f0;               /* Hz, frequency of bin 0 of the spectra added (0; a full
                                spectrum: spectrum_f0) */
    const char *title_kind;  /* "Waterfall"/"Cascade" by default; e.g. "Full-spectrum
                                cascade" (copied) */
    int db;                  /* 1: amplitude in dB re db_ref; 0: linear */
    double db_ref;           /* channel units at 0 dB; 0: 1e-6 (1 µm for displacement) */
    double db_range;         /* dB shown below the largest amplitude; 0: 60 */
    double amp_max;          /* channel units, top of the linear scale; 0: largest seen */
    double amp_scale;        /* display unit per channel unit; 0: 1e6 (m -> µm) */
    const char *amp_unit;    /* display unit; NULL: "µm" */
    size_t norder;           /* order lines; 0: 1X and 2X */
    double order[PLOT_WF_MAX_ORDERS];
    size_t cascade_lines;    /* lines of the cascade; 0: 40 (fewer if the picture is too
                                low to hold them 6 px apart) */
    double speed_max;        /* rad/s, the highest speed of the spectra on a time axis (a
                                cascade keeps room beside its frame for the labels of order
                                lines that leave through a side); 0: unknown (a speed axis
                                uses xmax) */
    size_t map_band;         /* map: pixel columns turned into colour at a time; 0: 16 (the
                                picture is the same for any width; tests draw it whole) */
} plot_waterfall_spec;

void plot_waterfall_spec_init(plot_waterfall_spec *s);

typedef struct plot_waterfall plot_waterfall;   /* opaque */

/* Lay out the picture (figure of o's size, axes, colour bar room) and allocate the
 * accumulators. AMB_EINPUT for a bad spec (fmax <= 0, empty x range after widening is
 * fine; non-finite values are not); AMB_ENOMEM; AMB_WCOND as plot_fig_create (the
 * waterfall is made and usable). */
int plot_waterfall_create(const plot_waterfall_spec *s, const plot_opts *o,
                          plot_waterfall **out);
plot_waterfall *plot_waterfall_free(plot_waterfall *w);   /* NULL allowed; returns NULL */

/* Fold one spectrum in: amp[0..nbin-1] in channel units, zero-to-peak, bin k at k*df Hz,
 * taken at time t (s) and mean speed (rad/s). A spectrum whose speed (or time) is not
 * finite or lies outside the axis is dropped (counted). AMB_OK; AMB_EINPUT if df <= 0. */
int plot_waterfall_add(plot_waterfall *w, double t, double speed, const double *amp,
                       size_t nbin, double df);

/* Draw the picture into its figure (once all spectra are in). */
int plot_waterfall_draw(plot_waterfall *w);
/* The numbers behind the picture, as drawn: map: one row per pixel column that holds
 * data (speed in rpm or time in s, then the amplitude at each pixel row's frequency, in
 * the display unit, linear); cascade: one row per line kept. */
int plot_waterfall_csv(const plot_waterfall *w, const char *path);
/* draw, then write png and csv (NULL: none). */
int plot_waterfall_finish(plot_waterfall *w, const char *png, const char *csv);

/* For tests and reports. */
plot_fig *plot_waterfall_fig(plot_waterfall *w);
const plot_axes *plot_waterfall_axes(const plot_waterfall *w);
/* Spectra folded in and dropped so far. */
void plot_waterfall_counts(const plot_waterfall *w, size_t *added, size_t *dropped);
/* Bytes held by the accumulators (independent of the number of spectra). */
size_t plot_waterfall_bytes(const plot_waterfall *w);

#ifdef __cplusplus
}
#endif
#endif
