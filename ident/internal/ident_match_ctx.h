/* ident_match_ctx.h - internal to Method 1 (ident_match*.c): the
 * solver's working context and the step-(1) peak measurement (ident_match.h). Not a
 * public interface. */
#ifndef IDENT_MATCH_CTX_H
#define IDENT_MATCH_CTX_H

#include <complex.h>
#include <stdint.h>

#include "ident_match.h"
#include "ident_sweep.h"

#define WINDOW 0.35         /* +- fraction of Nc: a peak's stretch of the run */
#define UNB_MAXPTS 400      /* vector sets per run used for its unbalance estimate */
static inline double complex axis_comp(const double complex *xy, double beta, int a)
{
    double u[2];
    amb_model_axis_dir(beta, a, u);
    return u[0] * xy[0] + u[1] * xy[1];
}
typedef struct mctx {
    const ident_match_params *p;
    const ident_problem *pb;
    const ident_resp *resp;
    ident_match_result *res;
    size_t nout, nplane;
    amb_axis *ax;
    double **acc;            /* per run */
    double complex *Qg;      /* model responses in a peak's window */
    double complex *cv;      /* the axis component there */
    double *wd;              /* 3 x gcap: the model's speeds, times, accelerations */
    size_t *jn;              /* nrun: 1 once the run was solved (0: its next solve
                                starts with the sqrt(ke) scaling, ident_match_gn.c) */
    size_t gcap;
    critspeed_params *cp;    /* per run: the peak finder's parameters */
    double complex *Qrun;    /* UNB_MAXPTS * nplane * nout */
    double wsub[UNB_MAXPTS], asub[UNB_MAXPTS];   /* decimated speeds, accelerations */
    ident_resp_grid *grid;   /* the model of the current run at the current axes */
    ident_sweep_cache *sweep;/* its run-up correction where a sharp peak is swept fast */
    size_t *ord;             /* nrun: the runs in canonical order (canonical_order) */
    int nfev;
    double *prun;            /* nrun x 2: each run's ke before the pass */
    int *rrun;               /* nrun: each run's status in the pass */
    struct mctx **worker;    /* nworker contexts of the runs' workers (ident_match_par.h) */
    size_t nworker;
} mctx;

/* (1) the measured peaks of every run into c->res (c->cp set). AMB_OK, AMB_ENOMEM. */
int ident_match_peaks_measure(mctx *c, amb_diag *diag);

/* Mark (IDENT_PEAK_OUTLIER, not used) the used peaks of run j that its other peaks of
 * the same axis contradict at the run's solution ke (ident_match_outlier.c; the model
 * peaks set). Returns how many. */
int ident_match_outliers(ident_match_result *res, size_t j, const double ke[2]);

/* Flag (IDENT_PEAK_RINGING) the peaks res->peak[first..] that are the ringing after a
 * stronger peak of the same run, station and axis (ident_match_ringing.c). Returns how
 * many. */
int ident_match_ringing(ident_match_result *res, size_t first);

/* The model of run j (ident_match_model.c). Set the axes of run j at ki, ke first
 * (ident_match_model_residual does) and make its grid (ident_match_model_grid):
 * AMB_OK or the model's error. */
int ident_match_model_grid(mctx *c, size_t j);
/* Unbalance of run j (nplane) from its own vectors with the current axes and grid
 * (complex least squares). AMB_OK, AMB_ENOMEM, AMB_ESINGULAR. */
int ident_match_model_unbalance(mctx *c, size_t j, double complex *U);
/* The model's peak (rad/s, NaN if none near) for measured peak pk with unbalance U. */
int ident_match_model_peak(mctx *c, const ident_peak *pk, const double complex *U,
                           double *out);
/* Weighted residuals e[m] = (model - nc)/u of run j's used peaks at ki, ke (per axis),
 * *ne of them, the unbalance U re-estimated; mark: also set the peaks' used flags.
 * AMB_ESINGULAR: a used peak has no model peak. */
int ident_match_model_residual(mctx *c, size_t j, const double ki[2], const double ke[2],
                               double complex *U, double *e, size_t *ne, int mark);

/* Gauss-Newton for ke of run j at ki (the axes with usable peaks; from ke, which it
 * updates); U ends as the run's unbalance, mr gets ke_sd, chi2, iterations, condition
 * (ident_match_gn.c). */
int ident_match_gn_solve(mctx *c, size_t j, const double ki[2], double ke[2],
                         double complex *U, ident_match_run *mr);

/* The next ki of the outer fixed point (ident_match_fixed.c): from the pass's fit
 * (c->res->fit, pairs) and the runs' sensitivities, ki += step (per axis, 0 where the
 * axis is not separable), each run's ke moved to where the next pass will find it.
 * Returns 1 for a Newton step, 0 for the under-relaxed fallback. */
int ident_match_fixed_step(mctx *c, double ki[2], double step[2]);

/* One step of the joint fit (ident_match_joint.c) from the runs' linearisations (every
 * run's jok set): jr's values, errors and intervals. AMB_OK; AMB_ESINGULAR if the runs'
 * peaks do not determine the four unknowns. */
int ident_match_joint_step(const mctx *c, ident_match_joint *jr);

/* FNV-1a over the bytes of a series: a seed (or a sort key) that follows the data. */
uint64_t ident_match_peaks_seed(const double complex *x, size_t n);

#endif
