/* acq_despike.h - isolated glitch samples found and replaced, streaming, per channel.
 *
 * A real rig's A/D records single-sample spikes (EMI, a probe cable): one sample off by
 * far more than the noise, its neighbours on the smooth signal. The synchronous
 * extraction averages and does not reject, so one 1 mm spike in a 20-revolution vector
 * moves its 1X by about 14 times the noise's effect (docs/simulate.md). This stage finds
 * such samples and replaces each by what its neighbours predict:
 *
 *   r_i = x_i - p_i,   p_i = (4 (x_{i-1} + x_{i+1}) - (x_{i-2} + x_{i+2})) / 6
 *
 * (p_i: the cubic through the four neighbours, evaluated at i; exact for any cubic, so
 * DC, offsets, gravity and ramps give r = 0, and a sine of w rad per sample gives
 * r = (1 - 4/3 cos w + 1/3 cos 2w) x ~ w^4/12 x: 7.7e-4 of a 1X at 24 samples per
 * revolution). The residuals are screened in chunks of ACQ_DESPIKE_CHUNK samples (on
 * the segment's own sample grid, so the result does not depend on the block size): a
 * chunk whose largest |r| is below ACQ_DESPIKE_SCREEN times its mean |r| cannot hold a
 * spike and is passed untouched. In the other chunks the scale is robust,
 *
 *   s = max(1.4826 median|r|, 1.2533 mean of the |r| below the threshold,
 *           the smallest |r| above 1e-12 max|x| (quantised data: a sixth of the
 *           step, so that the rounding to the steps never counts), 1e-6 max|x|),
 *
 * and a sample is a glitch if |r_i| > threshold * s (default 12) and it is isolated: with
 * x_i replaced by p_i, the residuals of its neighbours i +- 1 are within
 * min(L, |r_i| / 10) and those of i +- 2 within L, L = max(5 s, 3 times the largest |r|
 * at i +- 3..6, out of the glitch's reach: what the signal itself leaves there, a
 * resonance's peak or harmonics at few samples per revolution). A step (a run's
 * start, a rub) leaves |r_i|/3 next to the sample, a kink (a slope that changes there:
 * a touchdown) |r_i|/6, a sine about as much as at the sample: they are left alone.
 * Whatever is not a glitch is not touched: samples come out bit for bit as they went in.
 *
 * Why 12 and not less: near the threshold a step or a kink can be told from a spike by
 * its neighbours only with the help of the noise (a partial step leaves a quarter of
 * r_i next to it, a kink a sixth); at 9 a random partial step of the unit test's
 * 3000 was taken for a glitch, at 12 none (nor a kink).
 *
 * What it cannot catch: a spike smaller than the threshold (12 s is about 17 noise
 * sigmas of the samples: on a 20-revolution vector of 125 samples per revolution its
 * effect is below the noise's own), a glitch wider than one sample,
 * two glitches within eight samples of each other, the first and last eight samples of a
 * segment and the end of a segment shorter than 32 samples, and a spike below a tenth of
 * what the signal leaves in r around it (measured: every spike of 50 times the rms of
 * r is caught, tests/unit/test_acq_despike.c).
 *
 * The decision on a sample needs the rest of its chunk and eight samples more: samples
 * come out up to ACQ_DESPIKE_CHUNK + 8 samples later than they went in. Call
 * acq_despike_break at the end of the data and before a block that does not continue
 * the previous one: it hands out what is left of the segment.
 *
 *   acq_despike *d; acq_despike_create(&par, nchan, fs, &d);
 *   per block: acq_despike_feed(d, xc, n, first, t0, &out);  ... use out ...
 *   at a gap or the end: acq_despike_break(d, &out);          ... use out ...
 *   d = acq_despike_free(d);
 */
#ifndef ACQ_DESPIKE_H
#define ACQ_DESPIKE_H

#include <stddef.h>

#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ACQ_DESPIKE_CHUNK 512     /* samples per screening chunk */
#define ACQ_DESPIKE_SCREEN 5.0    /* max|r| / mean|r| above which a chunk is examined */
#define ACQ_DESPIKE_LIST 1000     /* glitches listed with their times (all are counted) */
#define ACQ_DESPIKE_SIGMA 12.0    /* default threshold, robust sigmas of the residual */

typedef struct acq_despike_params {
    double threshold;   /* robust sigmas of the residual r; 0: 12 (ACQ_DESPIKE_SIGMA) */
} acq_despike_params;

typedef struct acq_despike_event {
    double t;           /* s, time of the sample (the clock of the first feed) */
    size_t chan;        /* channel index, 0..nchan-1 */
    double size;        /* the sample minus its prediction, in the channel's unit (SI) */
} acq_despike_event;

typedef struct acq_despike_stats {
    long long nspike;   /* samples replaced, all channels */
    long long nexam;    /* chunks whose screening called for the robust test */
    long long nchunk;   /* chunks screened, all channels */
} acq_despike_stats;

/* The samples handed out by a call: channel c's n samples at x[c], the first being
 * sample `first` of the log at time t0 (s). The pointers are valid until the next call. */
typedef struct acq_despike_out {
    const double *const *x;
    size_t n;
    long long first;
    double t0;
} acq_despike_out;

typedef struct acq_despike acq_despike;   /* opaque */

/* nchan channels at fs_hz. AMB_OK, AMB_ENOMEM, AMB_EINPUT (nchan 0, fs not > 0, a
 * threshold not finite or below 3). */
int acq_despike_create(const acq_despike_params *p, size_t nchan, double fs_hz,
                       acq_despike **out);
acq_despike *acq_despike_free(acq_despike *d);   /* NULL allowed */

/* n samples of each channel, xc[c][0..n-1], the first being sample `first` at t0 (s).
 * A block that does not continue the previous one starts a new segment (call
 * acq_despike_break first, or the old segment's last samples are lost). The samples
 * decided so far come out in *out. AMB_OK, AMB_ENOMEM. */
int acq_despike_feed(acq_despike *d, const double *const *xc, size_t n, long long first,
                     double t0, acq_despike_out *out);
/* End of a segment: its remaining samples are decided and come out in *out. AMB_OK. */
int acq_despike_break(acq_despike *d, acq_despike_out *out);

void acq_despike_stats_get(const acq_despike *d, acq_despike_stats *st);
/* Glitches replaced in channel c (0 if c is out of range). */
long long acq_despike_count(const acq_despike *d, size_t c);
/* The first ACQ_DESPIKE_LIST glitches in the order found, *n of them. */
const acq_despike_event *acq_despike_events(const acq_despike *d, size_t *n);

#ifdef __cplusplus
}
#endif
#endif
