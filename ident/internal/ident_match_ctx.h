/* ident_match_ctx.h - internal to Method 1 (ident_match.c, ident_match_peaks.c): the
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
    double *jac;             /* nrun x 2 jcap: each run's last Jacobian */
    size_t jcap;             /* peaks of the run with the most */
    size_t *jn;              /* nrun: rows of the kept Jacobian (0: none) */
    int *jnf;                /* nrun: its columns */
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

/* FNV-1a over the bytes of a series: a seed (or a sort key) that follows the data. */
uint64_t ident_match_peaks_seed(const double complex *x, size_t n);

#endif
