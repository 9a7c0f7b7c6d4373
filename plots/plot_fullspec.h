/* plot_fullspec.h - one full spectrum (spectrum.h, full = 1): the amplitudes of the
 * whirl circles of z = x + i y of a sensor station against signed frequency, backward
 * whirl (negative frequencies) to the left, forward to the right, with the order lines
 * +nX and -nX of the frame's speed dashed and labelled (1X, -1X, ...).
 *
 * The cascade of full spectra against speed is the waterfall's cascade with a two-sided
 * frequency axis (plot_waterfall.h, fmin = -fmax).
 */
#ifndef PLOT_FULLSPEC_H
#define PLOT_FULLSPEC_H

#include <stddef.h>

#include "plot_fig.h"

#ifdef __cplusplus
extern "C" {
#endif

#define PLOT_FULLSPEC_MAX_ORDERS 8

typedef struct plot_fullspec_data {
    const char *station;     /* "A" (for the title) */
    size_t nbin;
    const double *amp;       /* m, zero-to-peak circle radius, nbin (borrowed) */
    double f0, df;           /* Hz: bin j is at f0 + j df */
    double fmax;             /* Hz, the axis runs from -fmax to fmax (> 0) */
    double speed;            /* rad/s of the frame (NaN: unknown, no order lines) */
    double t;                /* s, the frame's centre */
    size_t norder;           /* order lines at +-order speed / 2 pi */
    double order[PLOT_FULLSPEC_MAX_ORDERS];
} plot_fullspec_data;

/* AMB_EINPUT (no bins, df or fmax not > 0, too many orders), AMB_ENOMEM. */
int plot_fullspec_draw(plot_fig *f, const plot_fullspec_data *d, const plot_opts *o);
/* frequency[Hz],amplitude[um] rows for |f| <= fmax (negative: backward). */
int plot_fullspec_csv(const plot_fullspec_data *d, const char *path);
int plot_fullspec_write(const plot_fullspec_data *d, const plot_opts *o, const char *png,
                        const char *csv);

#ifdef __cplusplus
}
#endif
#endif
