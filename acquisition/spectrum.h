/* spectrum.h - short-time Fourier transform for waterfalls, streaming, bounded memory.
 *
 * Frames of nfft samples, hop = nfft (1 - overlap), each multiplied by a window w and
 * transformed with one FFTW r2c plan made at creation. The amplitude of bin k is scaled
 * so that a sinusoid of amplitude A (zero-to-peak, channel units) at the bin frequency
 * reads A:  amp_k = 2 |F_k| / sum(w)  (DC and Nyquist bins: |F_k| / sum(w)). Between bins
 * the window's scalloping loss applies (Hann: up to -1.42 dB; flat-top: < 0.01 dB).
 *
 *   spectrum *s; spectrum_create(&p, fs, &s);
 *   per block: spectrum_feed(s, x, speed_or_NULL, n, first, t0);
 *              while (spectrum_next(s, amp, &t, &w) == AMB_OK) ...one frame...
 *   s = spectrum_free(s);
 *
 * Memory: the frame plus the samples of the last feed not yet framed. For in-memory
 * arrays (plots), spectrum_compute does the loop and returns the whole map.
 *
 * Zero padding (pad > 1): each windowed frame is transformed at pad * nfft points, so the
 * bins are pad times finer (df = fs / (pad nfft)) and the peak bin of a sinusoid lies
 * within 1/(2 pad) of a frame bin of its frequency: the Hann scalloping loss falls from
 * 1.42 dB to 0.36 dB (pad 2) and 0.09 dB (pad 4). The amplitude scaling is unchanged.
 *
 * Full spectrum (full = 1): the frames are of the complex signal z = x + i y of a sensor
 * station (spectrum_feed_xy), transformed two-sided: bin j (0 <= j < nbin = pad nfft) is
 * at frequency (j - nbin/2) df, negative to the left. ambkit's rotation is from +x toward
 * +y (docs/conventions.md), so positive frequencies are forward whirl (with the rotor),
 * negative ones backward. The amplitude of a bin is |Z_j| / sum(w): the radius of the
 * circle z = R e^{i 2 pi f t} reads R at +f and 0 at -f; a line x = A cos(2 pi f t),
 * y = 0 is two counter-rotating circles of radius A/2 and reads A/2 at +f and at -f.
 * With the synchronous vectors X, Y of x and y (x = Re{X e^{i n theta}}, synvec.h),
 * z = F e^{i n theta} + B e^{-i n theta} with F = (X + iY)/2, B = (conj X + i conj Y)/2:
 * the forward line reads |X + iY|/2, the backward line |X - iY|/2.
 */
#ifndef SPECTRUM_H
#define SPECTRUM_H

#include <stddef.h>

#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    SPECTRUM_RECT = 0,
    SPECTRUM_HANN,
    SPECTRUM_HAMMING,
    SPECTRUM_BLACKMAN_HARRIS,   /* 4-term, -92 dB side lobes */
    SPECTRUM_FLATTOP            /* amplitude-accurate between bins */
} spectrum_window;

/* "rect", "hann", "hamming", "blackman-harris", "flattop" <-> enum. parse: AMB_OK or
 * AMB_EINPUT. name: NULL for an unknown value. */
int spectrum_window_parse(const char *name, spectrum_window *w);
const char *spectrum_window_name(spectrum_window w);

typedef struct spectrum_params {
    size_t nfft;               /* samples per frame, a power of two >= 16; 0: 4096 */
    double overlap;            /* fraction of a frame shared with the next, [0, 0.95] */
    spectrum_window window;
    int full;                  /* 1: full spectrum of x + i y (two-sided); 0: x only */
    unsigned pad;              /* zero padding factor, a power of two 1..16; 0: 1 */
    double fmax_hz;            /* > 0: only the bins up to fmax_hz (and one beyond it) are
                                  computed and returned (one-sided: 0 .. kmax; full: -kmax
                                  .. kmax, kmax = ceil(fmax_hz / df) + 1), the same values as
                                  with all bins; 0: all bins */
} spectrum_params;

typedef struct spectrum spectrum;   /* opaque */

/* AMB_OK, AMB_ENOMEM, AMB_EINPUT (bad nfft, overlap, window or fs). */
int spectrum_create(const spectrum_params *p, double fs_hz, spectrum **out);
spectrum *spectrum_free(spectrum *s);   /* NULL allowed */
/* Bins per frame (pad nfft/2 + 1; full: pad nfft; fewer with fmax_hz), their spacing (Hz)
 * and the frequency of bin 0 (Hz: 0; full: -(nbin/2) df). */
size_t spectrum_nbin(const spectrum *s);
double spectrum_df(const spectrum *s);
double spectrum_f0(const spectrum *s);

/* Half-width of the window's main lobe, Hz: K fs / nfft for a window of K cosine terms
 * (rect 1, hann and hamming 2, blackman-harris 4, flattop 5 frame bins), the first null.
 * A DC offset spreads over the bins within it of 0 Hz (pad times as many when padded). */
double spectrum_lobe_hz(const spectrum *s);
/* The mean of the last frame spectrum_next returned (channel units; y: full spectrum's
 * y, 0 otherwise; my may be NULL): the DC value, unwindowed. */
void spectrum_mean(const spectrum *s, double *mx, double *my);
/* The strongest bin of a frame (bin k at f0 + k df, Hz) outside DC's main lobe
 * (|f| >= lobe_hz) and within |f| <= fmax; nbin if there is none. */
size_t spectrum_peak_bin(const double *amp, size_t nbin, double f0, double df, double lobe_hz,
                         double fmax);

/* Queue n samples x (channel units) and optionally the rotor speed at each (rad/s, NULL:
 * unknown); the first is sample `first` of the log at t0 (times as in acq_key.h).
 * A block that does not continue the previous one restarts framing. AMB_OK, AMB_ENOMEM. */
int spectrum_feed(spectrum *s, const double *x, const double *speed, size_t n,
                  long long first, double t0);
/* The same with the y samples of the station (full spectrum; y is required there and
 * ignored otherwise: AMB_EINPUT for a full spectrum without y). */
int spectrum_feed_xy(spectrum *s, const double *x, const double *y, const double *speed,
                     size_t n, long long first, double t0);
/* Next complete frame: amp[spectrum_nbin] (caller's array) in channel units, t the time
 * of the frame's centre (s), speed the mean speed over the frame (rad/s, NaN if none
 * given). AMB_OK, or AMB_EOF when no full frame is queued. */
int spectrum_next(spectrum *s, double *amp, double *t, double *speed);

/* A whole spectrogram in memory. */
typedef struct spectrum_map {
    size_t nframe, nbin;
    double df;                 /* Hz, bin k is at f0 + k df */
    double f0;                 /* Hz, 0 (full spectrum: -(nbin/2) df) */
    double *t;                 /* nframe, s, frame centres */
    double *speed;             /* nframe, rad/s (NaN if unknown) */
    double *amp;               /* nframe * nbin, row per frame, channel units */
} spectrum_map;

/* The spectrogram of n samples x at fs (speed may be NULL). out is owned by the caller
 * (spectrum_map_release). AMB_OK, AMB_ENOMEM, AMB_EINPUT. */
int spectrum_compute(const spectrum_params *p, double fs_hz, const double *x,
                     const double *speed, size_t n, double t0, spectrum_map *out);
/* The full spectrum of z = x + i y (p->full is taken as 1). */
int spectrum_compute_xy(const spectrum_params *p, double fs_hz, const double *x,
                        const double *y, const double *speed, size_t n, double t0,
                        spectrum_map *out);
void spectrum_map_release(spectrum_map *m);   /* NULL allowed; zeroes m */

/* Amplitude of an order line in a frame: the largest bin within one bin of f (Hz);
 * NaN if f is outside [0, fs/2]. */
double spectrum_amp_at(const double *amp, size_t nbin, double df, double f);
/* The same in a full spectrum (bin j at (j - nbin/2) df): f < 0 is backward whirl. */
double spectrum_full_amp_at(const double *amp, size_t nbin, double df, double f);

#ifdef __cplusplus
}
#endif
#endif
