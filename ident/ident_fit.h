/* ident_fit.h - Method 2 (beyond the thesis): ki and ks per control axis from every 1X
 * vector of every run at once.
 *
 * Model: run j, speed w_i, output c (x or y at a sensor station):
 *     X_jic = sum_p Q_jicp(theta) U_gp,       theta = (ki_r, ks_r, ki_s, ks_s)
 * Q the response to a unit unbalance in plane p (ident_resp.h: FE rotor, the run's own
 * PID on every bearing axis, the sweep: the series of ident_resp.h or, on a sharp peak swept fast, the run-up
 * itself, ident_sweep.h, chosen per run at the start values), U_gp
 * the unbalance (kg m, complex) of plane p in the rotor build g of the run (runs of one
 * build share it). ki, ks of an axis are the same on every bearing.
 *
 * Least squares over amplitude and phase (real and imaginary parts, m), all runs, all
 * outputs, all speeds. U enters real-linearly (Q U + Qc conj(U): Qc the leak of a run-up
 * run's real signal through the data's de-leak, ident_sweep_model_deleaked; 0 on other
 * runs) and is eliminated by variable projection (Golub & Pereyra 1973): for fixed
 * theta, Re U and Im U = A^+ d per build over real coefficients (QR by twice-iterated
 * modified Gram-Schmidt in the real inner product), and the residual r(theta) = (I - A A^+) d is minimised over theta alone
 * by Levenberg-Marquardt (Marquardt's diagonal scaling, Nielsen's damping update) with a
 * forward-difference Jacobian in relative parameters theta_k / theta0_k.
 * Stopping: relative step |dp| <= xtol (|p| + xtol), or scaled gradient
 * max |J^T r| / (|J_k| |r|) <= gtol, or relative cost decrease <= ftol on an accepted
 * step; else max_iter (reported).
 * Covariance of theta: s^2 (J^T J)^-1 at the solution (the projected Jacobian gives the
 * marginal covariance of the nonlinear parameters), s^2 = |r|^2 / (N - 4 - 2 P G),
 * N real residuals, P planes, G builds; and jackknives over blocks of revolutions and
 * over runs; the intervals are the widest (ident_ci.h).
 * Noise level of the data, independent of any model: differences of consecutive
 * revolutions' vectors, of an order chosen from the data (ident_noise.h).
 */
#ifndef IDENT_FIT_H
#define IDENT_FIT_H

#include <complex.h>
#include <stddef.h>

#include "amb_base.h"
#include "ident_resp.h"
#include "ident_run.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct ident_fit_params {
    double ki0[2], ks0[2];  /* N/A, N/m, start per axis r, s; 0: the description's (first
                               bearing) */
    double xtol, gtol, ftol;/* 0: 1e-8, 1e-8, 1e-12 */
    int max_iter;           /* 0: 50 */
    int no_sweep;           /* 1: steady-state model (ignore the acceleration) */
    double level;           /* confidence level; 0: 0.95 */
} ident_fit_params;

enum { IDENT_FIT_XTOL = 1, IDENT_FIT_GTOL = 2, IDENT_FIT_FTOL = 3, IDENT_FIT_MAXITER = 4 };

typedef struct ident_fit_result {
    double ki[2], ks[2];          /* N/A, N/m per axis r, s */
    double se_ki[2], se_ks[2];    /* standard errors */
    double ci_ki[2][2], ci_ks[2][2]; /* [axis][lower, upper] at level */
    double level, quantile;
    double cov[16];               /* 4 x 4 covariance of (ki_r, ks_r, ki_s, ks_s), SI */
    double sigma;                 /* m, residual standard deviation per real component */
    double noise;                 /* m, noise level of the data (see above) */
    int noise_order;              /* the order of the differences it comes from */
    size_t nres;                  /* real residuals N */
    long dof;                     /* N - 4 - 2 P G */
    int iter, nfev, stop;         /* iterations, model evaluations, IDENT_FIT_* */
    double cost0, cost;           /* m^2, |r|^2 / 2 at the start and at the solution */
    size_t nrun, ngroup, nplane;
    double *run_rms;              /* nrun, m, RMS residual per real component of each run */
    double *run_amp;              /* nrun, m, RMS of the measured vectors of each run */
    double complex *unb;          /* ngroup x nplane, kg m, U[g * nplane + p] */
    int *group;                   /* nrun: build index of each run (0..ngroup-1) */
    int *run_treat;               /* nrun: how each run's sweep is modelled, IDENT_SWEEP_*
                                     of ident_sweep.h (steady, series, run-up) */
    /* intervals that hold when the model is not perfect (ident_ci.h): se_ki, se_ks and
     * ci_ki, ci_ks above are per parameter the widest of these three */
    double birge;                 /* sigma / noise (above 1: a model error is left) */
    double se_ki_white[2], se_ks_white[2]; /* s^2 (J^T J)^-1: Birge-scaled, t on dof */
    double se_ki_block[2], se_ks_block[2]; /* block jackknife over revolutions, t on
                                              nblock - 1 dof; NaN if not formed */
    double se_ki_runs[2], se_ks_runs[2];   /* jackknife over runs, t on nrun - 1 dof;
                                              NaN if not formed */
    double quantile_white, quantile_block, quantile_runs;
    size_t nblock;                /* blocks of consecutive revolutions */
    double cov_block[16], cov_runs[16]; /* as cov, from the two jackknives */
    int from_ki[2], from_ks[2];   /* IDENT_CI_WHITE / _BLOCK / _RUNS behind ci_ki, ci_ks */
    /* the unbalance's intervals (ident_ci_unbalance), per U[g * nplane + p]; NaN when
     * not formed (more than 14 planes x builds); the amplitude's first, then the angle's */
    double *unb_se_amp;           /* kg m, standard error of |U| (the widest's) */
    double *unb_se_ang;           /* rad, standard error of arg U */
    double *unb_ci_amp;           /* kg m, [2 k]: lower, [2 k + 1]: upper at level */
    double *unb_ci_ang;           /* rad, [2 k]: lower, [2 k + 1]: upper (may pass +-pi) */
    int *unb_from;                /* [2 k]: IDENT_CI_* of the amplitude's, [2 k + 1]: angle's */
} ident_fit_result;

void ident_fit_result_release(ident_fit_result *r);

/* Fit. resp: built for the problem's stations and planes. p may be NULL.
 * AMB_OK; AMB_WCOND: stopped at max_iter or the Jacobian is rank deficient (the result
 * holds the last point, errors NaN where unknown); AMB_EINPUT (no run, too few data);
 * AMB_ENOMEM; AMB_ESINGULAR (the model is singular at a trial point that could not be
 * avoided). */
int ident_fit_solve(const ident_fit_params *p, const ident_problem *pb,
                    const ident_resp *resp, ident_fit_result *res);

/* The whole-response residual at given ki, ks (per axis r, s), with the unbalance
 * estimated by least squares: fills res->sigma, noise, run_rms, run_amp, unb, group,
 * cost (no errors, no iteration). Used to judge another method's ki/ks. */
int ident_fit_eval(const ident_fit_params *p, const ident_problem *pb,
                   const ident_resp *resp, const double ki[2], const double ks[2],
                   ident_fit_result *res);

#ifdef __cplusplus
}
#endif
#endif
