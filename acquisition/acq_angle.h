/* acq_angle.h - the rotor angle theta(t) between angle marks, streaming.
 *
 * theta(t) is 0 at each keyphasor rising edge plus 2 pi k (docs/signals.md) and grows with
 * rotation. The module turns key edge times (acq_key.h) - or, without a key, the samples
 * of a speed channel - into KNOTS: points (t, theta, omega) one revolution apart with the
 * speed omega = dtheta/dt there. Between two knots of one run the angle is the cubic
 * Hermite interpolant of theta(t) through both knots with slopes omega:
 *
 *   theta(t) = h00(u) tha + h10(u) D wa + h01(u) thb + h11(u) D wb,  u = (t - ta)/D,
 *   D = tb - ta,  h00 = 2u^3 - 3u^2 + 1, h10 = u^3 - 2u^2 + u,
 *   h01 = -2u^3 + 3u^2,  h11 = u^3 - u^2,
 *
 * and t(theta) is its inverse (Newton).
 *
 * Key mode: the knots are the marks of acq_keyfit.h: edge times smoothed by a local
 * cubic fit of the revolution count against time over up to 301 edges (exact for a
 * constant or linearly changing acceleration, so a run-up does not bias the phase), the
 * speed its slope there; a missed pulse's mark re-inserted from the fit, a spurious pulse
 * or a double trigger dropped, each listed as a fault with its time (acq_angle_faults).
 * Knots lag the edges by up to 150 revolutions or 6 s (acq_angle_lag_s); the last ones
 * of a run wait for the edge that breaks the run, or for acq_angle_advance() to say that
 * none came in time.
 *
 * Speed mode (no key): theta is the trapezoidal integral of the speed channel from the
 * first sample of a run (theta = 0 there), and a knot is placed wherever theta passes a
 * multiple of 2 pi (solved inside the sample interval with omega linear in it). The
 * zero is then ARBITRARY: phases are consistent within one run only.
 *
 * A run ends (and the next knot starts a new one, flag `start`) when the rotor is slower
 * than min_speed, when an edge fits no smooth speed (a key fault of kind JUMP), or on
 * acq_angle_break() (lost samples).
 */
#ifndef ACQ_ANGLE_H
#define ACQ_ANGLE_H

#include <stddef.h>

#include "acq_keyfit.h"
#include "amb_base.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct acq_angle_knot {
    double t;          /* s */
    double theta;      /* rad: 2 pi k for the k-th key edge of the log; in speed mode a
                          multiple of 2 pi counted from the start of the run */
    double omega;      /* rad/s, dtheta/dt at t (> 0) */
    int start;         /* 1: first knot of a run (no revolution ends here) */
} acq_angle_knot;

typedef enum { ACQ_ANGLE_KEY = 0, ACQ_ANGLE_SPEED = 1 } acq_angle_mode;

typedef struct acq_angle_params {
    acq_angle_mode mode;
    double fs_hz;      /* Hz, speed mode: sample rate of the speed channel */
    double min_speed;  /* rad/s, slower revolutions (key) or speeds (speed mode) break the
                          run; 0: 1 rad/s */
    double max_jump;   /* unused (kept for source compatibility): key faults are judged
                          against the smooth fit (acq_keyfit.h) */
    double max_speed;  /* rad/s, key mode: edges closer than one revolution at this speed
                          are extra (a double trigger); 0: off */
    double key_window; /* key mode: revolutions each side of a knot in the fit, 3..150
                          (shorter: less look-ahead, more angle noise); 0: 150 */
} acq_angle_params;

typedef struct acq_angle_stats {
    long long nedge;   /* key edges (key mode) or 2 pi crossings (speed mode) seen */
    long long nknot;   /* knots emitted */
    long long nbreak;  /* runs broken (slow, period jump, acq_angle_break) */
    long long nfault[4];  /* key faults by acq_key_fault_kind (key mode) */
    long long nresid;  /* key edges in the scatter estimate */
    double scatter_s;  /* s rms, key edge timing scatter about the smooth fit (NaN: none) */
    double angle_sd_s; /* s rms over the knots, the time error a sampled step key's
                          quantisation may leave in them (acq_keyfit.h); 0 otherwise */
    long long nloose;  /* knots whose key edges all sit at nearly one place in their
                          samples (a commensurate speed): known to about a sample only */
} acq_angle_stats;

typedef struct acq_angle acq_angle;   /* opaque */

/* AMB_OK, AMB_ENOMEM, AMB_EINPUT (fs_hz <= 0 in speed mode, bad numbers). */
int acq_angle_create(const acq_angle_params *p, acq_angle **out);
acq_angle *acq_angle_free(acq_angle *a);   /* NULL allowed; returns NULL */

/* Key mode: n edge times (s), increasing (also across calls). AMB_OK, AMB_ENOMEM,
 * AMB_EINPUT if a time is not after the previous one (diag names it). */
int acq_angle_push_edges(acq_angle *a, const double *t, size_t n, amb_diag *diag);
/* Speed mode: n samples w (rad/s) of the speed channel, the first being sample `first`
 * of the log at time t0 (times as in acq_key: T0 + (i - F0)/fs). AMB_OK, AMB_ENOMEM. */
int acq_angle_push_speed(acq_angle *a, const double *w, size_t n, long long first,
                         double t0, amb_diag *diag);
/* End the current run here (samples were lost): its last knot is emitted. AMB_OK or
 * AMB_ENOMEM. */
int acq_angle_break(acq_angle *a);
/* Key mode: the input has been seen up to time t (s) with no further edge. If the last
 * edge is more than 2 pi / min_speed before t the run ends there (its last knot is
 * emitted now rather than when the next edge comes), which bounds how long a consumer
 * must keep samples. AMB_OK or AMB_ENOMEM. */
int acq_angle_advance(acq_angle *a, double t);
/* No more input: as acq_angle_break. */
int acq_angle_finish(acq_angle *a);

/* Move up to cap ready knots, in time order, into out; returns how many. */
size_t acq_angle_pop(acq_angle *a, acq_angle_knot *out, size_t cap);
/* Key mode: the faults listed so far (acq_keyfit.h), *n of them; NULL/0 in speed mode. */
const acq_key_fault *acq_angle_faults(const acq_angle *a, size_t *n);
/* How long after a revolution's end its closing knot may come at the latest, beyond
 * one revolution, for revolutions up to max_period s (key mode; 0 in speed mode). */
double acq_angle_lag_s(const acq_angle *a, double max_period);
/* 1 if the angle zero is arbitrary (speed mode). */
int acq_angle_zero_arbitrary(const acq_angle *a);
void acq_angle_stats_get(const acq_angle *a, acq_angle_stats *st);

/* Between consecutive knots a, b of one run (b->start == 0): the angle at time t
 * (Hermite cubic above; t may lie slightly outside [a->t, b->t]), rad. */
double acq_angle_theta(const acq_angle_knot *a, const acq_angle_knot *b, double t);
/* Its inverse: the time at angle theta (Newton on the cubic), s. */
double acq_angle_time(const acq_angle_knot *a, const acq_angle_knot *b, double theta);
/* dtheta/dt at time t, rad/s. */
double acq_angle_speed(const acq_angle_knot *a, const acq_angle_knot *b, double t);

#ifdef __cplusplus
}
#endif
#endif
