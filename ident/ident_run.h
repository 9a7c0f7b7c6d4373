/* ident_run.h - what the identification methods take: run-ups as 1X vectors at the
 * sensor stations, each with its controller settings, and where the rotor is measured
 * and unbalanced. Plain borrowed data; src/ fills it from logs (synvec_pipe.h) and the
 * rig description.
 *
 * Vectors follow synvec.h: x(t) ~ Re{X e^{i theta}}, |X| zero-to-peak in m, arg X a
 * phase lead, theta from the keyphasor. The model's unbalance response uses the same
 * convention (a mass at angle alpha from the zero mark is W = m e^{i alpha}, docs/conventions.md),
 * so measured and modelled vectors compare directly.
 */
#ifndef IDENT_RUN_H
#define IDENT_RUN_H

#include <complex.h>
#include <stddef.h>

#include "amb_model.h"
#include "rotor_desc.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ident_run {
    const char *name;           /* for reports (file name); borrowed */
    rotor_pid pid[2];           /* controller of axes r, s (the same on every bearing) */
    size_t n;                   /* vector sets, in time order */
    const double *speed;        /* n, rad/s */
    const double *t;            /* n, s */
    const double complex *X;    /* n x 2 nstation: X[i * 2 nstation + 2 k + d], station k,
                                   d = 0 x, 1 y; m, lead */
    int unbalance_group;        /* runs of one rotor build share the unbalance (0 for all) */
} ident_run;

typedef struct ident_problem {
    const rotor_desc *desc;     /* rotor, bearings (nodes, axis angle, ki/ks start values,
                                   amplifier, delay), damping; borrowed */
    size_t nstation;
    const size_t *station_node; /* nstation 0-based FE nodes of the sensor stations */
    const char *const *station_name; /* nstation names ("A", "B") */
    size_t nplane;
    const size_t *plane_node;   /* nplane 0-based nodes of the balancing planes, where the
                                   unbalance is estimated */
    size_t nrun;
    const ident_run *run;       /* nrun */
} ident_problem;

/* Bearing axis parameters for the model from per-axis (r, s) ki, ks shared by every
 * bearing and the run's PID: ax[2 b + a] (amb_model.h), the amplifier and delay of the
 * description kept. ki, ks: 2 entries (r, s). */
void ident_run_axes(const rotor_desc *d, const ident_run *run, const double ki[2],
                    const double ks[2], amb_axis *ax);

/* Undo the leakage of a run-up into its per-revolution 1X vectors. Over a revolution
 * from theta = 2 pi k to 2 pi (k + 1) (the extractor's span, synvec_extract.h) the
 * complex amplitude of x = Re{X(theta) e^{i theta}} changes, X(theta) ~ X0 + X1 v,
 * v = theta - theta_mid, and the 1X coefficient (1/pi) int x e^{-i theta} dtheta is
 * X0 + (1/2 pi) conj(X1) int v e^{-2 i theta} dtheta = X0 + (i/2) conj(X1): the negative-
 * frequency half of the real signal leaks in. X1 = dX/dtheta = (dX/dw) a / w, 1e-3 of X
 * on the thesis rig at 40 rad/s^2, so a model that does not see it is biased by as much.
 * Averaging nrev revolutions leaves the same term. X1 is estimated from the vectors
 * themselves by a least-squares line in theta over +-half sets (theta from the speeds and
 * times), and X0 = X - (i/2) conj(X1) replaces X (in place; n sets x nout channels,
 * X[i * nout + c]). Sets further apart than 1.5 times the median step (a gap) are not
 * used across. */
int ident_run_deleak(const double *speed, const double *t, double complex *X, size_t n,
                     size_t nout, size_t half);
/* AMB_OK, AMB_ENOMEM (X unchanged). The half window `identify` uses (ident_sweep.h's
 * model applies the same): */
#define IDENT_RUN_DELEAK_HALF 5

#ifdef __cplusplus
}
#endif
#endif
