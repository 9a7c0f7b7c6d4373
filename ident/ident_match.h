/* ident_match.h - Method 1, the thesis's critical-speed matching (section 5.1) done
 * exactly, for every run and both control axes.
 *
 * (1) Measure. For each run, station k and axis a (r, s of docs/conventions.md:
 *     X_r = cos(beta) X_x + sin(beta) X_y,  X_s = -sin(beta) X_x + cos(beta) X_y),
 *     every peak of |X_a| against speed (critspeed.h: run-up and run-down segments, all
 *     peaks, not only the first; smoothing 2% of the run's mean speed). Each peak is
 *     then measured again on the stretch of the run within +-35% of it, the window the
 *     replicas and the model use too. Each peak's standard uncertainty u(Nc) comes from the
 *     least-squares parabola through the amplitudes above 0.9 of the peak (the same
 *     points as critspeed's vertex): Nc = w0 - b/(2c), by the delta method on the
 *     covariance s^2 (V^T V)^-1 of (b, c).
 *     Flags: EDGE (a half-power point outside the run, or Nc within 3% of an end: the
 *     vertex comes from one side only; not used), PHASE (|phase change between the
 *     half-power points| < 60 deg: a single lightly damped mode turns 90 deg there, so
 *     less than two thirds of that is more likely a beat of two modes or an
 *     interference than one resonance; used, warned), RS_CLOSE (the r and s peaks of
 *     a station lie within 2 sqrt(u_r^2 + u_s^2) of each other: where the peaks are does
 *     not tell the two axes apart, only the model's cross-coupling does; used, the
 *     solve's condition says how much that costs), OUTLIER (set by the solve: with three
 *     or more peaks on an axis, one whose own ke is far from their median, not used;
 *     ident_match_outlier.c).
 * (2) Invert per run. Unknowns ke_r, ke_s. The bearing of axis a is ki_a (the current
 *     estimate) and ks_a = kp_a ki_a - ke_a, with the run's whole PID (kp, kint, kd, fb)
 *     in the model (ident_resp.h), so the dynamic stiffness and the damping ki kd count.
 *     The model's peak of the same station and axis is the local maximum of the swept
 *     response (the run's acceleration) nearest the measured one on a 1 rad/s scan of
 *     +-25%,
 *     located with the same estimator (parabola through the points above 0.9 of the
 *     peak, on a 0.25 rad/s grid). Gauss-Newton on the peak-speed residuals weighted by
 *     1/u(Nc), with a 2-column forward-difference Jacobian (formed afresh in every
 *     pass and refreshed when a step fails), a step halved at most twice until the
 *     residual falls, stopped when the step is below 0.05 u(ke). At the solution, the
 *     run's sensitivity d ke / d ki (ident_match_gn.c, ident_match_run.sens).
 *     The unbalance of the run is estimated from its own vectors by complex least squares
 *     over the balancing planes (the model's response columns; at most 400 vector sets
 *     of the run, evenly spread) at every trial ke, so
 *     the model's peaks are a function of ke alone (the unbalance profiled out: the
 *     consistent point of "estimate the unbalance, match, repeat", without the
 *     alternation's slow drift).
 *     u(ke) = sqrt(diag (J^T W J)^-1), times the Birge ratio sqrt(chi2 / (peaks - 2))
 *     when the run has more peaks than unknowns and they disagree more than u(Nc) says.
 * (3) Across runs, ke = kp ki - ks per axis by kefit.h. Since the damping ki kd and the
 *     dynamic terms depend on ki, (2) and (3) alternate until ki is at the fixed point
 *     ki = fitted ki: Newton steps with the derivative of the fitted ki from the runs'
 *     sensitivities (ident_match_fixed.c), stopped when the step is below 0.1 of ki's
 *     standard error and no run's ke moved by more than 0.5 of its u(ke) in the pass;
 *     at most max_outer passes. The intervals are the fixed point's (kefit.h, the runs'
 *     dke_dki).
 */
#ifndef IDENT_MATCH_H
#define IDENT_MATCH_H

#include <complex.h>
#include <stddef.h>

#include "critspeed.h"
#include "ident_resp.h"
#include "ident_run.h"
#include "kefit.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    IDENT_PEAK_EDGE = 1u << 0,      /* at the edge of the run's speed range: not used */
    IDENT_PEAK_PHASE = 1u << 1,     /* phase change < 60 deg across the peak */
    IDENT_PEAK_RS_CLOSE = 1u << 2,  /* an r and an s peak cannot be told apart */
    IDENT_PEAK_NOMODEL = 1u << 3,   /* the model has no peak near it: not used */
    IDENT_PEAK_OUTLIER = 1u << 4,   /* the run's other peaks of the axis contradict it
                                       (ident_match_outlier.c): not used */
    IDENT_PEAK_RINGING = 1u << 5    /* the ringing after a stronger peak of the same
                                       component (ident_match_ringing.c): not used */
};

typedef struct ident_peak {
    size_t run, station;
    int axis;               /* ROTOR_AXIS_R / ROTOR_AXIS_S */
    critspeed_peak m;       /* measured (speed Nc, amplitude, half-power, AF, phase) */
    double nc;              /* rad/s, m.speed less the peak finder's noise bias */
    double bias;            /* rad/s, that bias (mean replica shift), subtracted */
    double u;               /* rad/s, standard uncertainty of nc */
    double model;           /* rad/s, the model's peak at the run's matched ke (NaN) */
    unsigned flags;         /* IDENT_PEAK_* */
    int used;               /* 1: in the run's solve */
    size_t i0, i1;          /* the run's vector sets [i0, i1) within +-35% of Nc: where
                               the peak is measured and replicated */
    size_t mi0, mi1;        /* the part of it the model needs: the peak's top (amplitude
                               above 0.8 of it) and twice the smoothing each side */
} ident_peak;

typedef struct ident_match_run {
    double ke[2], ke_sd[2]; /* N/m, per axis r, s; NaN if the axis had no usable peak */
    int solved[2];          /* 1: ke of that axis determined by the run's peaks */
    int iter;               /* Gauss-Newton iterations in the last outer pass */
    double cond;            /* condition number of the weighted Jacobian */
    double chi2;            /* sum ((model - measured)/u)^2 at the solution */
    size_t nused;           /* peaks used */
    int ke_given_ki[2];     /* 1: the axis is not separable: ke holds only at the assumed
                               ki_assumed (the rig's), and ke_sd (noise alone) is no
                               interval for it */
    double ki_assumed[2];   /* N/A, that ki */
    double dke_dki[2];      /* N/m per N/A: how the matched ke moves with the assumed ki
                               (where ke_given_ki; else 0) */
    double sens[2][2];      /* N/m per N/A: d ke_a / d ki_b of the run's solution at the
                               ki it was solved at (ident_match_gn.c); NaN where axis a
                               was not solved */
    double jtj[4][4], jte[4]; /* the run's normal equations at its solution in the local
                               unknowns (ke_r, ke_s, ki_r, ki_s) (N/m, N/A), J weighted
                               by 1/u(Nc): J^T J and J^T e (ident_match_gn.c) */
    double x0[4];           /* N/m, N/A: the point (ke_r, ke_s, ki_r, ki_s) they hold at */
    int jok;                /* 1: jtj, jte, x0 set */
} ident_match_run;

/* Method 1 joint (ident_match_joint.c): ki and ks of both axes fitted to every run's
 * peaks at once, ke_j = kp_j ki - ks inside the model, so the ki of the damping ki kd is
 * the ki of the slope. */
typedef struct ident_match_joint {
    int ok;                 /* 1: estimated */
    double ki[2], ks[2];    /* N/A, N/m per axis r, s */
    double se_ki[2], se_ks[2]; /* N/A, N/m, standard errors (Birge-scaled where chi2 > dof) */
    double ci_ki[2][2], ci_ks[2][2]; /* N/A, N/m, 95 % intervals (lower, upper) */
    double chi2;            /* sum ((model - measured)/u)^2 over every used peak */
    int dof;                /* used peaks - 4 */
    double quantile;        /* the interval's Student t quantile (dof) */
    int passes;             /* per-run solves of all runs it took */
    int converged;          /* 1: the last step was below 0.5 standard error */
} ident_match_joint;

typedef struct ident_match_params {
    critspeed_params crit;  /* peak detection (critspeed.h); zeros: its defaults */
    double min_dphase;      /* rad, PHASE flag below this; 0: 60 deg */
    double edge;            /* fraction of the speed range, EDGE flag; 0: 0.03 */
    int max_outer;          /* 0: 15 */
    int no_sweep;           /* 1: steady-state model */
    kefit_params fit;       /* the ke fit */
    size_t threads;         /* workers for the runs; 0: the online processors (the result
                               is the same to the bit for any number) */
} ident_match_params;

typedef struct ident_match_result {
    size_t npeak;
    ident_peak *peak;       /* npeak, by run, then time */
    size_t nrun, nplane;
    ident_match_run *run;   /* nrun */
    double complex *unb;    /* nrun x nplane, kg m, each run's own unbalance estimate */
    kefit_result fit[2];    /* per axis r, s */
    kefit_run *pairs[2];    /* nrun each: (kp, ke, u(ke)) of the runs that solved the axis */
    size_t npairs[2];
    size_t *pair_run[2];    /* run index of each pair */
    double *resid[2], *lev[2]; /* npairs each */
    double ki[2], ks[2];    /* N/A, N/m: the final per-axis values (fit, or the start
                               values if an axis could not be separated) */
    int outer;              /* outer iterations */
    int converged;          /* 1: ki settled */
    int nfev;               /* response evaluations (cost) */
    ident_match_joint joint; /* Method 1 joint (ok 0 if it could not be formed) */
} ident_match_result;

void ident_match_result_release(ident_match_result *r);

/* Step (1) alone: the measured peaks of every run into res (res->peak, npeak, nrun).
 * AMB_OK, AMB_ENOMEM, AMB_EINPUT. Release res with ident_match_result_release. */
int ident_match_measure(const ident_match_params *p, const ident_problem *pb,
                        const ident_resp *resp, ident_match_result *res, amb_diag *diag);

/* Run the method. AMB_OK; AMB_WCOND (an axis not separable, or a run without usable
 * peaks: the result says which); AMB_EINPUT, AMB_ENOMEM, AMB_ESINGULAR. */
int ident_match_solve(const ident_match_params *p, const ident_problem *pb,
                      const ident_resp *resp, ident_match_result *res, amb_diag *diag);

/* The model's peak speeds for the measured peaks of run j with bearing values ki, ks
 * (per axis) and unbalance U (nplane; NULL: estimated from the run): model[q] (rad/s)
 * for each peak q of res with run == j (NaN where the model has none near it); the
 * other entries are left alone. */
int ident_match_predict(const ident_match_params *p, const ident_problem *pb,
                        const ident_resp *resp, size_t j, const double ki[2],
                        const double ks[2], const double complex *U,
                        const ident_match_result *res, double *model);

#ifdef __cplusplus
}
#endif
#endif
