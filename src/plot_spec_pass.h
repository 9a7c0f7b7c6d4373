/* plot_spec_pass.h - one pass over a rig log for the spectrum pictures (plot waterfall,
 * plot fullspectrum): the speed and time ranges, and with a spectrum each of its frames
 * handed to a callback. A channel, or a station's x and y (a full spectrum). src/ only. */
#ifndef PLOT_SPEC_PASS_H
#define PLOT_SPEC_PASS_H

#include "acq_calib.h"
#include "rig.h"
#include "spectrum.h"

typedef struct plot_spec_pass {
    int ci;                     /* the channel (full: x) */
    int cy;                     /* full: the y channel; -1: none */
    acq_poly cal, caly;
    double fs;                  /* Hz */
    double smin, smax, t0, t1;  /* out: rad/s over the samples with a speed; s */
} plot_spec_pass;

/* One frame: time (s), mean speed (rad/s), amplitudes of nbin bins df Hz apart. */
typedef int (*plot_spec_frame_fn)(void *ctx, double t, double speed, const double *amp,
                                  size_t nbin, double df);

/* Read the log at logp (through rg's channel map). With sp == NULL only the ranges are
 * gathered; else the samples (calibrated) go into sp and each frame to fn(ctx, ...)
 * with amp (the caller's, spectrum_nbin(sp) long). AMB_OK or a reader's or fn's error. */
int plot_spec_pass_run(const char *logp, const rig *rg, plot_spec_pass *p, spectrum *sp,
                       plot_spec_frame_fn fn, void *ctx, double *amp, amb_diag *d);

#endif
