/* ident_sweep.h - the 1X vectors of a run-up through sharp resonances: the run-up itself,
 * not its quasi-steady expansion.
 *
 * ident_resp.h's run-up correction is a series in a / sigma^2 (a the angular
 * acceleration, sigma the decay rate of a mode near the speed): fine on the thesis rig
 * (AF 2-3, a / sigma^2 ~ 0.01 at 20 rad/s^2) but divergent on a sharp peak (AF 25,
 * sigma 1.7 1/s: a / sigma^2 = 1.2 at 3.3 rad/s^2, where the second-order series is
 * worse than none). Here the modes that can be swept through are integrated in time.
 *
 * The closed loop x' = A(w) x + b (w^2 - i a) W e^{i theta} (closed_loop.h, complex
 * forcing: its real part is the rotor's) is written in modes of A: the response of mode
 * k (eigenvalue lambda_k, right vector v_k, left l_k, l_k v_k = 1) in the frame turning
 * with theta, y_k = l_k x e^{-i theta} / (l_k b), obeys the scalar equation
 *     y_k' = (lambda_k(w) - i w) y_k + (w^2 - i a),
 * whose steady solution at frozen w is -(w^2 - i a) / (lambda_k - i w): the mode's part of
 * the steady response R(w) (ident_resp.h). So
 *     X(t) = (w^2 - i a) R(w) W + sum_k (C v_k)(l_k b W) [y_k(t) - y_k,steady(t)]
 * over the modes with Im lambda_k in [wlo / 2, 1.5 whi] of the run: exact for the frozen
 * modes, R exact (the frequency-domain model with its exact delay); the modes outside
 * keep their steady response (their sweep terms are ~a / (w dw) ~ 1e-4 of them). y_k
 * starts on its steady state at the first vector (as `simulate` starts) and is stepped
 * with the exponential integrator (exact for constant lambda_k - i w over a step, forcing
 * linear), steps of at most 10 ms and sqrt(1e-4 / a) s, the speed linear between the
 * vectors' (t, w). lambda_k(w) and the residues (C v_k)(l_k b) are the quadratics
 * through their values at the lowest, middle and highest speed of the run (the
 * gyroscopic drift: residues frozen at one end instead leave 10 times the residual on
 * the heavy sample rotor). The cost per run: three eigen-decompositions of the closed
 * loop and a few thousand scalar steps per mode.
 *
 * The 1X of a vector is the mean over its span's angle (composite Simpson, 4 steps on
 * either half: at AF 30 and 20 rad/s^2 the speed moves by a peak width per revolution,
 * and Simpson on the span's ends and middle alone left ks 3.5 % off, docs/identify.md;
 * the span nrev revolutions centred on t_i, nrev from the vectors' spacing).
 */
#ifndef IDENT_SWEEP_H
#define IDENT_SWEEP_H

#include <complex.h>
#include <stddef.h>

#include "amb_model.h"
#include "ident_resp.h"
#include "ident_run.h"

#ifdef __cplusplus
extern "C" {
#endif

/* The sharpness of a run: max over the speeds of |acc| / sigma_k^2 for the closed-loop
 * modes (bearings ax, at the run's middle speed) whose frequency lies in [min w, max w]
 * (0 if none). Above IDENT_SWEEP_RATIO the quasi-steady series is not to be trusted
 * (its neglected third-order term, (a / sigma^2)^3, above 1e-4 of the peak).
 * AMB_OK, AMB_ENOMEM, AMB_ESINGULAR, AMB_EINPUT (n = 0). */
#define IDENT_SWEEP_RATIO 0.03
int ident_sweep_ratio(const ident_resp *r, const amb_axis *ax, const double *w,
                      const double *acc, size_t n, double *ratio);

/* As ident_resp_run, by the run-up itself (above): n vectors at times t (s, increasing),
 * speeds w (rad/s), accelerations acc (rad/s^2); out[(i * nplane + p) * nout + c].
 * AMB_OK, AMB_ENOMEM, AMB_ESINGULAR, AMB_EINPUT (n < 2, a speed not > 0, times not
 * increasing). */
int ident_sweep_run(const ident_resp *r, const amb_axis *ax, const double *w, const double *t,
                    const double *acc, size_t n, double complex *out);

/* Treatments of a run's sweep. */
enum { IDENT_SWEEP_STEADY = 0,   /* no acceleration: steady response */
       IDENT_SWEEP_SERIES = 1,   /* ident_resp.h's second-order series in a */
       IDENT_SWEEP_RUNUP = 2 };  /* the run-up itself (above) */

/* The treatment for a run at bearings ax (acc NULL: STEADY): SERIES where its
 * ident_sweep_ratio is at most IDENT_SWEEP_RATIO, else RUNUP. */
int ident_sweep_choose(const ident_resp *r, const amb_axis *ax, const ident_run *run,
                       const double *acc, int *treat);
/* The run's 1X vectors per unit unbalance (out as ident_resp_run) with that treatment. */
int ident_sweep_model(const ident_resp *r, const amb_axis *ax, const ident_run *run,
                      const double *acc, int treat, double complex *out);
/* The model of the run's de-leaked 1X vectors (the data's, ident_run_deleak with
 * IDENT_RUN_DELEAK_HALF): Q U + Qc conj(U) per unbalance U, Q into out and Qc into outc
 * (both as ident_resp_run's out). A RUNUP run's vector of one revolution is the mean of
 * the envelope over its angle plus the leak of the real signal's conjugate half,
 * (1 / Theta) int conj(X) e^{-2 i v} d theta (v the angle from the span's middle), which
 * is linear in conj(U); both go through the same de-leak as the data, so its error on a
 * sharp peak swept fast (its local cubic cannot follow a peak passed in 2 revolutions)
 * is in the model too. Other treatments: out as ident_sweep_model, outc zero.
 * AMB_OK, AMB_ENOMEM, AMB_ESINGULAR, AMB_EINPUT (as ident_sweep_run). */
int ident_sweep_model_deleaked(const ident_resp *r, const amb_axis *ax, const ident_run *run,
                               const double *acc, int treat, double complex *out,
                               double complex *outc);
/* For Method 1 (ident_match.h), which evaluates a run's model at its vectors and between
 * them: per run the treatment (chosen at the first update for that run) and, for a
 * RUNUP run, the correction delta = run-up model - (w^2 - i a) R at its vectors, linear
 * between them (it varies on the envelope's time scale, slow over a revolution). */
typedef struct ident_sweep_cache ident_sweep_cache;   /* opaque */
/* After the run's grid g is made at axes ax: *c created on the first call (pb's runs).
 * AMB_OK, AMB_ENOMEM, AMB_ESINGULAR. */
int ident_sweep_cache_update(ident_sweep_cache **c, const ident_resp *r, const amb_axis *ax,
                             const ident_problem *pb, size_t j, const double *acc);
/* As ident_resp_grid_eval_cols (cols NULL: the first ncols) for the run of the last
 * update, at m points pos (fractional vector index i + f), speeds w, accelerations acc
 * (NULL: steady); c NULL or a SERIES/STEADY run: the grid's series. */
void ident_sweep_cache_eval(const ident_sweep_cache *c, const ident_resp_grid *g,
                            const double *pos, const double *w, const double *acc, size_t m,
                            const size_t *cols, size_t ncols, double complex *out);
ident_sweep_cache *ident_sweep_cache_free(ident_sweep_cache *c);   /* NULL allowed */
/* 1 if run j has been updated and is modelled as a run-up (c NULL: 0) */
int ident_sweep_cache_runup(const ident_sweep_cache *c, size_t j);

/* "steady", "series", "run-up" */
const char *ident_sweep_name(int treat);

#ifdef __cplusplus
}
#endif
#endif
