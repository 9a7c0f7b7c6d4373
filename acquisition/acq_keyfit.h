/* acq_keyfit.h - angle marks from keyphasor edges by a smoothing fit, with the key's
 * faults found against the smooth model (docs/signals.md, "Key edges and angle").
 *
 * An edge time is only known to within the key's timing scatter (a sampled step key:
 * one sample, T/sqrt(12) rms). The rotor's angle is smooth, so the edges are fitted as a
 * smooth function of the revolution count, as order-tracking tools do with tachometer
 * pulses: for the mark of revolution k, a least-squares polynomial
 *
 *     k_i - k = c0 + c1 u_i + c2 u_i^2 + c3 u_i^3,   u_i = (t_i - t_k) / P,
 *
 * over the real edges i of the run with |k_i - k| <= h and |t_i - t_k| <= LOOK (6 s),
 * t_k the edge's own time (or an estimate if it was missed) and P the local period. h
 * is 150 revolutions, narrowed (to no fewer than 3) while the period changes by more
 * than 30 % across the window (the window sized from the speed change), or while the
 * fit's residuals are larger than the key's scatter explains (a chi-square test at
 * about 3 sigma: a kink in the speed curve, such as the end of a ramp); at each width
 * the windows on either side of the mark are tried too, so a mark next to a kink is
 * fitted from the smooth side. A cubic in TIME is exact for a constant acceleration
 * (theta is a parabola in t) and for a linear change of it, whatever the window. The
 * mark's time is the root of the polynomial (Newton from u = 0) and its speed
 * omega = 2 pi p'(u)/P. With N edges in the window the mark's time error is about
 * 1.5 sigma / sqrt(N) (sigma the edge scatter) instead of sigma itself: for a step key
 * sampled at 5 kHz on a 10 rad/s^2 ramp, 0.046 sample rms (test_acq_angle.c). Fewer
 * edges: degree 2 (3 to 5 edges), the secant (2 edges).
 *
 * Where the window is the full, steady one (symmetric, HSTRIDE = 60 revolutions each side
 * or more, all of it in the buffer), its fit gives the next STRIDE - 1 = 7 marks too: the
 * root of p(u) = j next to edge k + j, whose residual and leverage in that fit go into the
 * scatter estimate (docs/signals.md: the marks move by 0.003 sample rms, their error
 * against an ideal key does not change).
 *
 * The marks are continuous in the edges: the window is chosen on the fitted period (not
 * the difference of two edges, whole samples for a sampled key, which can sit exactly on
 * the DW threshold) and the look-ahead limit lies half a sample off the sample grid, so
 * no choice sits on its threshold and a change of the input at the rounding level moves
 * the marks at the rounding level (test_acq_angle.c: 3e-10 sample on a 1e-12 change).
 *
 * The residuals the chi-square test sums are converted from revolutions to time at each
 * edge's own speed (the fit's slope there). A key whose edges all lie on one sample grid
 * (a sampled step) has its quantisation T/sqrt(12) as the scatter's floor.
 *
 * A key whose edges all lie on one sample grid (a sampled 0/5 V step) has each edge known
 * to one sample interval: the window's least-squares cubic is then replaced by the
 * interval-censored fit of acq_keycens.h (the centre of the cubics that keep every edge
 * within half a sample of its time), started from the last mark's; the gap the edges'
 * places within their samples leave gives what the sampling leaves of the mark's error
 * (stats angle_sd_s, nloose: the whole sample at an exactly commensurate speed).
 *
 * The key's timing scatter is the rms of each edge's residual from its own least-squares
 * fit, divided by sqrt(1 - leverage) (so it estimates sigma, not the smaller residual).
 *
 * Faults. Each new edge is checked against the prediction of a quadratic through the
 * last (up to 8) edges of the run, with a tolerance of max(10 % of a period, 6 samples):
 *   - too early (or within 2 pi / max_speed of the last edge): an EXTRA edge. Of the new
 *     edge and the newest accepted one, the one nearer the prediction stays; the other is
 *     dropped and counted a DOUBLE trigger if within 5 % of a period of the kept one, else
 *     a SPURIOUS pulse. The revolution is not lost.
 *   - n = 2..4 periods later within the tolerance: n - 1 MISSED pulses; their marks are
 *     re-inserted from the fit (the revolution numbers skip, the fit spans the gap).
 *   - anything else: a JUMP (no consistent key): the run ends there and a new one starts.
 * A run also ends (not a fault) when the rotor is slower than min_speed or on a break.
 *
 * Marks are emitted once the window is complete (150 later edges or LOOK seconds of
 * them) or the run has ended: the look-ahead is bounded (acq_keyfit_lag_s), and so is
 * memory (about 320 edges).
 */
#ifndef ACQ_KEYFIT_H
#define ACQ_KEYFIT_H

#include <stddef.h>

#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    ACQ_KEY_SPURIOUS = 0,   /* an extra pulse inside a revolution: dropped */
    ACQ_KEY_DOUBLE = 1,     /* a second trigger at an edge: dropped */
    ACQ_KEY_MISSED = 2,     /* a missing pulse: its mark re-inserted from the fit */
    ACQ_KEY_JUMP = 3        /* an edge no smooth speed explains: the run ended there */
} acq_key_fault_kind;

typedef struct acq_key_fault {
    double t;               /* s, time of the dropped edge / the re-inserted mark / the jump */
    acq_key_fault_kind kind;
} acq_key_fault;

#define ACQ_KEYFIT_MAX_FAULTS 1000   /* faults listed (all are counted) */

typedef struct acq_keyfit_params {
    double fs_hz;           /* Hz, key sample rate (tolerance of 6 samples); 0: none */
    double min_speed;       /* rad/s, slower revolutions end a run (> 0) */
    double max_speed;       /* rad/s, edges closer than 2 pi / max_speed are extra; 0: off */
    double window;          /* revolutions each side of a mark, 3..150 (the look-ahead:
                               LOOK scales with it); 0: 150 */
} acq_keyfit_params;

typedef struct acq_keyfit_stats {
    long long nedge;        /* edges pushed */
    long long nknot;        /* marks emitted */
    long long nbreak;       /* runs ended (slow, break, jump, a run's bad first edge) */
    long long nfault[4];    /* by acq_key_fault_kind */
    long long nresid;       /* edges in the scatter estimate */
    double scatter_s;       /* s rms, edge timing scatter about the fit (NaN: none) */
    double angle_sd_s;      /* s rms over the marks, the time error a sampled step key's
                               quantisation leaves in them: the range of shifts the
                               censored fit leaves open / sqrt 12 (acq_keycens.h); 0
                               for a key with sub-sample edges */
    long long nloose;       /* marks with more than half a sample of that range left (a
                               speed at a whole number of samples per revolution) */
} acq_keyfit_stats;

typedef struct acq_keyfit_mark {
    double t;               /* s */
    long long k;            /* revolution number: theta = 2 pi k */
    double omega;           /* rad/s */
    int start;              /* 1: first mark of a run */
} acq_keyfit_mark;

typedef struct acq_keyfit acq_keyfit;   /* opaque */

/* AMB_OK, AMB_EINPUT (min_speed <= 0, bad numbers), AMB_ENOMEM. */
int acq_keyfit_create(const acq_keyfit_params *p, acq_keyfit **out);
acq_keyfit *acq_keyfit_free(acq_keyfit *f);   /* NULL allowed; returns NULL */
/* One edge (s), after the previous one. AMB_OK, AMB_ENOMEM. */
int acq_keyfit_push(acq_keyfit *f, double t);
/* Seen up to time t with no further edge: ends the run if the last edge is more than
 * 2 pi / min_speed ago. AMB_OK, AMB_ENOMEM. */
int acq_keyfit_advance(acq_keyfit *f, double t);
/* End the current run now (lost samples, end of data). AMB_OK, AMB_ENOMEM. */
int acq_keyfit_end_run(acq_keyfit *f);
/* No more edges: as acq_keyfit_end_run, not counted as a break. */
int acq_keyfit_finish(acq_keyfit *f);
/* Move up to cap ready marks into out, in time order; returns how many. */
size_t acq_keyfit_pop(acq_keyfit *f, acq_keyfit_mark *out, size_t cap);
void acq_keyfit_stats_get(const acq_keyfit *f, acq_keyfit_stats *st);
/* The faults listed so far (the first ACQ_KEYFIT_MAX_FAULTS), in time order. */
const acq_key_fault *acq_keyfit_faults(const acq_keyfit *f, size_t *n);
/* Longest delay (s) between an edge and the mark that needs it, beyond the one
 * revolution the mark itself spans, for revolutions up to max_period s. */
double acq_keyfit_lag_s(const acq_keyfit *f, double max_period);

#ifdef __cplusplus
}
#endif
#endif
