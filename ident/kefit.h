/* kefit.h - current gain ki and negative stiffness ks of one AMB axis from the effective
 * stiffnesses of runs at different proportional gains (thesis section 5.1, eq. 5.1):
 *
 *     ke_j = kp_j ki - ks        j = 1..n runs, kp_j in A/m, ke_j in N/m.
 *
 * Ordinary least squares on the centred data (m = mean kp, Sxx = sum (kp_j - m)^2):
 *     ki = sum (kp_j - m)(ke_j - mean ke) / Sxx,      ks = ki m - mean ke,
 * residual r_j = ke_j - (kp_j ki - ks), s^2 = sum r_j^2 / (n - 2), and
 *     Var ki = s^2 / Sxx,   Var ks = s^2 (1/n + m^2/Sxx),   Cov = s^2 m / Sxx.
 * Interval: estimate +- t_{(1+level)/2, n-2} se (Student t, n - 2 dof).
 * With two runs there is no residual degree of freedom: the scatter says nothing about
 * the uncertainty. If every run's own ke uncertainty u_j is known it is propagated
 * through the (linear) estimator instead, Var ki = sum c_j^2 u_j^2 with c_j the weights
 * of ke_j above, and the interval uses the normal quantile (u_j treated as known, as a
 * fit over hundreds of points gives them). Without u_j no interval is given.
 * The propagated errors are also reported beside the scatter ones when n > 2, with
 * chi2 = sum (r_j/u_j)^2 (about n - 2 if the u_j are right), and the interval is then
 * the wider of the two (t se_scatter, z se_propagated): three or four runs can scatter
 * little about the line by chance, their own uncertainty cannot (ci_widened says so).
 *
 * Separability. The columns (kp, -1) of the design are nearly parallel when the kp differ
 * little: in equilibrated form the normal matrix is [[1, -c], [-c, 1]] with
 * c = sum kp / sqrt(n sum kp^2), so cond = (1 + c)/(1 - c) ~ 4 m^2 n / Sxx. What matters
 * for the answer is the relative standard error of ki, u_ke / (ki sqrt Sxx): the data
 * separate ki from ks when at least two kp differ and that error (with u_ke the scatter
 * s or, where larger, the runs' ke uncertainty propagated, se_ki_prop sqrt Sxx: a few
 * runs can scatter little by chance; without scatter the rms of the u_j; else the
 * assumed rel_ke_assumed * ke) is below max_rel_se_ki.
 * Otherwise only ke per run is known; suggest_kp gives three runs kp_c - d, kp_c, kp_c + d
 * inside the stable range [kp_lo, kp_hi] (the ends carry the information about the slope;
 * the middle one gives a residual degree of freedom) and the error of ki they would give.
 * The design is computed from the same estimator: each new run is given the relative ke
 * uncertainty the present runs show (u_ke / |mean ke|, u_ke as in the test above), so
 * u_j = rel (kp_j ki - ks) with ki, ks the fit's where it has positive ones, else the
 * design values; then Var ki = sum a_j^2 u_j^2 = (u_lo^2 + u_hi^2) / (4 d^2). d is the
 * smallest half-spread (on a grid of 400 steps) whose relative se of ki is at most
 * target_rel_se_ki, kp_c the mean kp of the runs moved inside [kp_lo + d, kp_hi - d];
 * where even the whole range misses the target, d spans it. The smallest spread keeps the
 * new runs' peaks near the ones already measured (inside the run-up), where the model was
 * shown to match.
 * Fixed point. Where each ke_j was identified at an assumed ki and moves with it,
 * ke_j(ki) = ke_j + S_j (ki - ki_0) (S_j = dke_dki), the caller iterates ki = fitted ki to
 * its fixed point; ki and ks above are then that point, but their errors are not those
 * of fixed ke_j: with a_j = (kp_j - m)/Sxx and b_j = m a_j - 1/n the weights of ki and ks
 * in ke_j, A = sum a_j S_j, B = sum b_j S_j, a noise d_j in ke_j moves the fixed point by
 *     d ki = sum a_j d_j / (1 - A),     d ks = sum b_j d_j + B d ki,
 * so every standard error (scatter and propagated), the correlation and the relative
 * error of ki in the separability test are formed with the weights a_j / (1 - A) and
 * b_j + B a_j / (1 - A) instead (1 - A at least 0.05: a fixed point the line's slope
 * follows that closely is not determined by the data). With every S_j = 0 nothing
 * changes.
 * Leverage h_j = 1/n + (kp_j - m)^2 / Sxx: a run with h_j near 1 fixes the line by itself
 * and its residual checks nothing.
 */
#ifndef KEFIT_H
#define KEFIT_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct kefit_run {
    double kp;          /* A/m, proportional gain of the run's controller on this axis */
    double ke;          /* N/m, effective stiffness identified from the run */
    double ke_sd;       /* N/m, standard uncertainty of ke from the run alone;
                           0 or NaN: not known */
    double dke_dki;     /* N/m per N/A (= A/m): how the run's ke moves with the ki it was
                           identified at (Method 1: the damping ki kd of the model); 0 or
                           NaN: it does not (see "Fixed point" above) */
} kefit_run;

typedef struct kefit_params {
    double level;           /* confidence level of the intervals; 0: 0.95 */
    double kp_lo, kp_hi;    /* A/m, stable range for suggestions; 0: 0.6 and 1.4 x the
                               mean kp, the low end at least 1.5 ks/ki (ke >= ks/2) */
    double max_rel_se_ki;   /* relative standard error of ki still called separated;
                               0: 0.05 */
    double rel_ke_assumed;  /* relative ke uncertainty assumed when neither scatter nor
                               ke_sd is known; 0: 0.005 */
    double ki_design;       /* N/A, the axis's ki as the rig describes its bearing (the
                               start and, where the data do not separate, the guess the
                               suggestion is made with); 0: not known */
    double ks_design;       /* N/m, the same for ks; 0: not known */
    double target_rel_se_ki; /* relative standard error of ki the suggested runs aim at;
                               0: 0.01 (ki then within 2% about 95% of the time) */
} kefit_params;

enum {
    KEFIT_CI_SCATTER = 0,    /* from the residual scatter, Student t with n - 2 dof */
    KEFIT_CI_PROPAGATED = 1, /* two runs: from the runs' ke_sd, normal quantile */
    KEFIT_CI_NONE = 2        /* no interval can be estimated */
};

typedef struct kefit_result {
    size_t n;               /* runs */
    size_t nkp;             /* distinct kp values (relative difference > 1e-9) */
    int separable;          /* 1: the data separate ki from ks (see above) */
    char why[200];          /* if not separable: the reason, in words */
    double ki, ks;          /* N/A, N/m; NaN if nkp < 2 */
    double se_ki, se_ks;    /* N/A, N/m, standard errors behind the interval; NaN if none */
    double corr;            /* correlation of the ki and ks estimates */
    double ci_ki[2], ci_ks[2]; /* lower, upper at level; NaN if ci_source is NONE */
    int ci_widened;         /* 1: the propagated interval was the wider one (see above) */
    int ci_source;          /* KEFIT_CI_* */
    double level;           /* confidence level used */
    int dof;                /* n - 2 (may be <= 0) */
    double quantile;        /* t (or normal) quantile used; NaN if none */
    double sigma;           /* N/m, residual standard deviation s; NaN if dof <= 0 */
    double se_ki_prop, se_ks_prop; /* propagated from ke_sd; NaN unless every ke_sd known */
    double chi2;            /* sum (r_j/ke_sd_j)^2; NaN unless every ke_sd known */
    double cond;            /* condition number of the equilibrated normal matrix */
    double rel_se_ki;       /* relative standard error of ki (as in the test above) */
    double leverage_max;    /* largest h_j */
    double kp_lo, kp_hi;    /* A/m, stable range used for the suggestion */
    double suggest_kp[3];   /* A/m, suggested kp values (lo, middle, hi) */
    double suggest_rel_se_ki; /* relative se of ki those three runs would give */
    double suggest_target;  /* the target_rel_se_ki used */
    double ki_design, ks_design; /* N/A, N/m, the params' design values; NaN if not known */
    double fp_gain;         /* 1 / (1 - A) of the fixed point (see above); 1 if no S_j */
} kefit_result;

/* Fit one axis. runs: n >= 1 entries with finite kp > 0 and finite ke. resid (NULL or n
 * entries) gets r_j = ke_j - (kp_j ki - ks), N/m (NaN if ki is not estimable); lev (NULL
 * or n) the leverage h_j. p may be NULL (defaults).
 * AMB_OK: separable; AMB_WCOND: res says why not (ke per run is still what the data
 * hold); AMB_EINPUT: n = 0 or a bad value. Allocates nothing. */
int kefit_solve(const kefit_params *p, const kefit_run *runs, size_t n,
                kefit_result *res, double *resid, double *lev);

/* ke = kp ki - ks at kp, N/m (thesis eq. 5.1), and its standard error from the fit's
 * covariance (the scatter one if there is one, else the propagated one). */
double kefit_predict(const kefit_result *r, double kp, double *se);

#ifdef __cplusplus
}
#endif
#endif
