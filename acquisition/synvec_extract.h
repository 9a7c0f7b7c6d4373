/* synvec_extract.h - streaming synchronous-vector extractor (computed order tracking).
 *
 * For each revolution, from one angle knot to the next (acq_angle.h), every channel is
 * resampled to npts points equally spaced in ANGLE, theta_j = theta_k + 2 pi j / npts,
 * at the times t_j = t(theta_j) of the Hermite angle map. The resampler is a band-limited
 * (Kaiser-windowed sinc) interpolator whose cutoff follows the speed: its kernel is
 * scaled to the local output rate r = min(fs, npts / T) (T the revolution period), with
 * passband flat to 1e-4 below 0.25 r and stopband (-90 dB) above 0.75 r, so orders up to
 * npts/4 pass and the orders that would alias onto them (npts - n and up) are removed
 * before the angle-domain sampling: this is the anti-alias filter. The kernel's known
 * passband response is divided out of each order. The kernel is used through a
 * polyphase table built for its scale, quantised to steps of 0.5% (the transition band
 * is wide, so the cutoff need not follow the speed more closely), and rebuilt only
 * when the speed has moved that much: per input sample and channel the cost is about
 * 12 multiply-adds.
 *
 * Each resampled revolution is transformed with one FFTW r2c plan made at creation
 * (FFTW_ESTIMATE: reproducible), giving X_n = 2 F_n / npts for n = 1..norder, i.e.
 * x ~ Re{X_n e^{i n theta}} (synvec.h). nrev consecutive revolutions of one run are
 * averaged coherently (mean of the complex vectors; thesis Appendix E used 20) and
 * appended to the caller's synvec_list with their time span and mean speed.
 *
 * Samples are kept only as long as a revolution may still need them: memory is
 * O(nchan * fs * (max_period + lag_s)) whatever the length of the log. Knots may arrive
 * later than the samples they cover (acq_angle lags up to lag_s); they are queued.
 *
 *   synvec_extract *e; synvec_extract_create(&p, nchan, fs, &e);
 *   per block: synvec_extract_feed(e, x, stride, n, first, t0, knots, nk, &list, &d);
 *   at the end: synvec_extract_finish(e, knots, nk, &list, &d);
 *   e = synvec_extract_free(e);
 *
 * Sample times are t = T0 + (i - F0)/fs with T0, F0 the t0 and first of the first call,
 * as in acq_key.h, so edge times from acq_key line up with the samples.
 */
#ifndef SYNVEC_EXTRACT_H
#define SYNVEC_EXTRACT_H

#include <stddef.h>

#include "acq_angle.h"
#include "amb_base.h"
#include "synvec.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct synvec_params {
    size_t npts;       /* points per revolution in the angle domain: a power of two,
                          >= 8 and >= 4 * norder; 0: 64 */
    size_t norder;     /* orders 1..norder kept; 0: 4 */
    size_t nrev;       /* revolutions coherently averaged per vector set; 0: 1 */
    double max_period; /* s, longest revolution measured (slower ones are dropped and
                          bound the memory); 0: 1 s (60 rpm) */
    double lag_s;      /* s, how much later than one revolution after its end a
                          revolution's closing knot may arrive (acq_angle_lag_s); 0: none */
} synvec_params;

typedef struct synvec_stats {
    long long nrev_used;     /* revolutions that went into vector sets */
    long long nrev_dropped;  /* longer than max_period or not covered by samples */
    long long nrev_partial;  /* left in an incomplete average (end of a run or log) */
    long long nhigh;         /* orders set to NaN: above 0.3 fs (fs too low for them) */
} synvec_stats;

typedef struct synvec_extract synvec_extract;   /* opaque */

/* nchan channels at fs_hz. AMB_OK, AMB_ENOMEM, AMB_EINPUT (bad parameters; the message
 * is in amb_status_str terms: check p against the rules above). */
int synvec_extract_create(const synvec_params *p, size_t nchan, double fs_hz,
                          synvec_extract **out);
synvec_extract *synvec_extract_free(synvec_extract *e);   /* NULL allowed */

/* Feed n samples of each channel, x[c * stride + i] (SI units, already calibrated), the
 * first being sample `first` of the log at time t0, plus nk new knots (in time order,
 * continuing the previous ones). Completed vector sets are appended to out (its nchan
 * and norder must match: AMB_EINPUT). A block that does not continue the previous one
 * (first != previous first + n: samples lost) ends the run and starts afresh; pass the
 * knots from an acq_angle that was told acq_angle_break. AMB_OK, AMB_ENOMEM, AMB_EINPUT.
 * n = 0 is allowed (knots only). */
int synvec_extract_feed(synvec_extract *e, const double *x, size_t stride, size_t n,
                        long long first, double t0, const acq_angle_knot *knots,
                        size_t nk, synvec_list *out, amb_diag *diag);
/* The same with channel c's n samples at xc[c] (any layout; xc unused if n = 0). */
int synvec_extract_feedv(synvec_extract *e, const double *const *xc, size_t n,
                         long long first, double t0, const acq_angle_knot *knots,
                         size_t nk, synvec_list *out, amb_diag *diag);
/* End of data: last knots, then every revolution the buffered samples still cover. */
int synvec_extract_finish(synvec_extract *e, const acq_angle_knot *knots, size_t nk,
                          synvec_list *out, amb_diag *diag);
void synvec_extract_stats_get(const synvec_extract *e, synvec_stats *st);

#ifdef __cplusplus
}
#endif
#endif
