/* kefit.c - ke = kp ki - ks per axis by least squares (kefit.h, thesis eq. 5.1). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "amb_base.h"
#include "kefit.h"
#include "stat_t.h"

static int known(double u)
{
    return isfinite(u) && u > 0.0;
}

static void set_nan2(double v[2])
{
    v[0] = v[1] = NAN;
}

/* every result field unknown (NaN), the design values and the level set */
static void result_reset(const kefit_params *p, kefit_result *res)
{
    memset(res, 0, sizeof *res);
    res->ki = res->ks = res->se_ki = res->se_ks = res->corr = NAN;
    set_nan2(res->ci_ki);
    set_nan2(res->ci_ks);
    res->quantile = res->sigma = res->se_ki_prop = res->se_ks_prop = res->chi2 = NAN;
    res->cond = res->rel_se_ki = res->suggest_rel_se_ki = NAN;
    res->ci_source = KEFIT_CI_NONE;
    res->fp_gain = 1.0;
    res->ki_design = p->ki_design > 0.0 ? p->ki_design : NAN;
    res->ks_design = p->ks_design > 0.0 ? p->ks_design : NAN;
    res->suggest_target = p->target_rel_se_ki > 0.0 ? p->target_rel_se_ki : 0.005;
    res->level = p->level > 0.0 && p->level < 1.0 ? p->level : 0.95;
}

/* the centred sums (no cancellation however close the kp), the number of distinct kp,
 * the condition of the equilibrated normal matrix and the leverages */
typedef struct line_sums {
    double m, my, sxx, sxy, skp2;   /* A/m, N/m, (A/m)^2, A/m N/m, (A/m)^2 */
    int all_sd;                     /* every run has its ke uncertainty */
    double fa, fb;                  /* the fixed point's weights (kefit.h): ki's
                                       a_j fa, ks's b_j + fb a_j (1, N/m per N/A) */
} line_sums;

/* the fixed point's factors fa = 1/(1 - A), fb = B/(1 - A) (kefit.h); 1, 0 without S_j */
static void fixed_point(const kefit_run *runs, size_t n, line_sums *L)
{
    double A = 0.0, B = 0.0;
    L->fa = 1.0;
    L->fb = 0.0;
    if (L->sxx > 0.0)
        for (size_t j = 0; j < n; j++) {
            double S = isfinite(runs[j].dke_dki) ? runs[j].dke_dki : 0.0;
            double a = (runs[j].kp - L->m) / L->sxx, b = L->m * a - 1.0 / n;
            A += a * S;
            B += b * S;
        }
    double den = fmax(1.0 - A, 0.05);
    L->fa = 1.0 / den;
    L->fb = B / den;
}

static void line_sums_get(const kefit_run *runs, size_t n, kefit_result *res, double *lev,
                          line_sums *L)
{
    memset(L, 0, sizeof *L);
    for (size_t j = 0; j < n; j++) {
        L->m += runs[j].kp;
        L->my += runs[j].ke;
        L->skp2 += runs[j].kp * runs[j].kp;
    }
    L->m /= (double)n;
    L->my /= (double)n;
    for (size_t j = 0; j < n; j++) {
        double dx = runs[j].kp - L->m;
        L->sxx += dx * dx;
        L->sxy += dx * (runs[j].ke - L->my);
    }
    res->nkp = 0;
    for (size_t j = 0; j < n; j++) {
        int seen = 0;
        for (size_t k = 0; k < j; k++)
            if (fabs(runs[k].kp - runs[j].kp) <= 1e-9 * runs[j].kp)
                seen = 1;
        res->nkp += !seen;
    }
    L->all_sd = 1;
    for (size_t j = 0; j < n; j++)
        L->all_sd &= known(runs[j].ke_sd);
    /* equilibrated normal matrix [[1, -c], [-c, 1]], c = sum kp / sqrt(n sum kp^2) */
    double c = n * L->m / sqrt((double)n * L->skp2);
    res->cond = c < 1.0 ? (1.0 + c) / (1.0 - c) : INFINITY;
    for (size_t j = 0; j < n; j++) {
        double h = res->nkp >= 2 ? 1.0 / n + (runs[j].kp - L->m) * (runs[j].kp - L->m) / L->sxx
                                 : 1.0;
        if (lev)
            lev[j] = h;
        if (h > res->leverage_max)
            res->leverage_max = h;
    }
    fixed_point(runs, n, L);
    res->fp_gain = L->fa;
}

/* the propagated standard errors (every run's ke_sd known) */
static void propagated(const kefit_run *runs, size_t n, const line_sums *L, kefit_result *res)
{
    /* ki = sum a_j ke_j, ks = sum b_j ke_j: a_j = (kp_j - m)/Sxx, b_j = m a_j - 1/n, at
     * the fixed point a_j fa and b_j + fb a_j (kefit.h) */
    double vki = 0.0, vks = 0.0, cv = 0.0;
    for (size_t j = 0; j < n; j++) {
        double a0 = (runs[j].kp - L->m) / L->sxx;
        double a = L->fa * a0, b = L->m * a0 - 1.0 / n + L->fb * a0;
        double u2 = runs[j].ke_sd * runs[j].ke_sd;
        vki += a * a * u2;
        vks += b * b * u2;
        cv += a * b * u2;
    }
    res->se_ki_prop = sqrt(vki);
    res->se_ks_prop = sqrt(vks);
    if (res->dof <= 0) {
        res->se_ki = res->se_ki_prop;
        res->se_ks = res->se_ks_prop;
        res->corr = cv / sqrt(vki * vks);
        res->ci_source = KEFIT_CI_PROPAGATED;
        res->quantile = stat_t_quantile(0.5 + 0.5 * res->level, INFINITY);
    }
}

/* the interval from the chosen standard errors (the wider of scatter and propagated) */
static void intervals(const line_sums *L, kefit_result *res)
{
    double hki = res->quantile * res->se_ki, hks = res->quantile * res->se_ks;
    if (res->ci_source == KEFIT_CI_SCATTER && L->all_sd) {
        /* a few runs can scatter little by chance; the runs' own uncertainty
         * cannot: the wider of the two intervals */
        double z = stat_t_quantile(0.5 + 0.5 * res->level, INFINITY);
        if (z * res->se_ki_prop > hki || z * res->se_ks_prop > hks)
            res->ci_widened = 1;
        hki = fmax(hki, z * res->se_ki_prop);
        hks = fmax(hks, z * res->se_ks_prop);
    }
    res->ci_ki[0] = res->ki - hki;
    res->ci_ki[1] = res->ki + hki;
    res->ci_ks[0] = res->ks - hks;
    res->ci_ks[1] = res->ks + hks;
}

/* the ke line (two distinct kp at least): ki, ks, residuals, standard errors, intervals */
static void fit_line(const kefit_run *runs, size_t n, const line_sums *L, kefit_result *res,
                     double *resid)
{
    res->ki = L->sxy / L->sxx;                 /* N/A */
    res->ks = res->ki * L->m - L->my;          /* N/m */
    double rss = 0.0, chi2 = 0.0;
    for (size_t j = 0; j < n; j++) {
        double r = runs[j].ke - (runs[j].kp * res->ki - res->ks);
        if (resid)
            resid[j] = r;
        rss += r * r;
        if (L->all_sd)
            chi2 += (r / runs[j].ke_sd) * (r / runs[j].ke_sd);
    }
    if (L->all_sd) {
        res->chi2 = chi2;
        propagated(runs, n, L, res);
    }
    if (res->dof > 0) {
        /* sums of the weights' squares and products (kefit.h, fixed point): sum a_j^2 =
         * 1/Sxx, sum a_j b_j = m/Sxx, sum b_j^2 = 1/n + m^2/Sxx, times fa and with fb */
        double m = L->m, sxx = L->sxx, fa = L->fa, fb = L->fb;
        double saa = fa * fa / sxx, sab = fa * (m + fb) / sxx;
        double sbb = 1.0 / n + (m * m + 2.0 * m * fb + fb * fb) / sxx;
        res->sigma = sqrt(rss / res->dof);
        res->se_ki = res->sigma * sqrt(saa);
        res->se_ks = res->sigma * sqrt(sbb);
        res->corr = sab / sqrt(saa * sbb);
        res->ci_source = KEFIT_CI_SCATTER;
        res->quantile = stat_t_quantile(0.5 + 0.5 * res->level, res->dof);
    }
    if (res->ci_source != KEFIT_CI_NONE)
        intervals(L, res);
}

/* the ke uncertainty behind the separability test (N/m), and where it comes from */
static double ke_uncertainty(const kefit_run *runs, size_t n, const line_sums *L,
                             const kefit_result *res, double rel_ke, const char **from)
{
    double u_ke;
    if (res->dof > 0 && res->nkp >= 2 && res->sigma > 0.0) {
        u_ke = res->sigma;
        *from = "the scatter";
        /* as the interval: a few runs can scatter little about the line by chance (on 1
         * dof s falls below a fifth of sigma one time in six), their own ke uncertainty
         * cannot; the larger decides (propagated: the equal ke uncertainty that gives
         * the propagated se of ki) */
        if (res->se_ki_prop > 0.0 && res->se_ki_prop * sqrt(L->sxx) / L->fa > u_ke) {
            u_ke = res->se_ki_prop * sqrt(L->sxx) / L->fa;
            *from = "the runs' ke uncertainty";
        }
    } else if (L->all_sd) {
        u_ke = 0.0;
        for (size_t j = 0; j < n; j++)
            u_ke += runs[j].ke_sd * runs[j].ke_sd;
        u_ke = sqrt(u_ke / n);
        *from = "the runs' ke uncertainty";
    } else {
        u_ke = rel_ke * fabs(L->my);
        *from = "an assumed ke uncertainty";
    }
    return u_ke;
}

/* relative se of ki of three runs kp_c - d, kp_c, kp_c + d whose ke carry the relative
 * uncertainty rel (kefit.h): sqrt(u_lo^2 + u_hi^2) / (2 d ki) */
static double design_rel_se(double kc, double d, double ki, double ks, double rel)
{
    double ulo = rel * fabs((kc - d) * ki - ks), uhi = rel * fabs((kc + d) * ki - ks);
    return sqrt(ulo * ulo + uhi * uhi) / (2.0 * d * ki);
}

/* stable range and suggestion: the smallest spread about the runs' kp that reaches the
 * target (kefit.h); ki_guess, ks_guess NaN: unknown (the ends of the range then) */
static void suggest(const kefit_params *p, const line_sums *L, double ki_guess,
                    double ks_guess, double u_ke, kefit_result *res)
{
    double lo = p->kp_lo, hi = p->kp_hi, ke_scale = fabs(L->my);
    int guess = ki_guess > 0.0 && ks_guess > 0.0;
    if (!(lo > 0.0))
        lo = guess ? fmax(0.6 * L->m, 1.5 * ks_guess / ki_guess) : 0.6 * L->m; /* ke >= ks/2 */
    if (!(hi > lo))
        hi = fmax(1.4 * L->m, 1.5 * lo);
    res->kp_lo = lo;
    res->kp_hi = hi;
    double rel = ke_scale > 0.0 ? u_ke / ke_scale : NAN;    /* relative ke uncertainty */
    double dmax = 0.5 * (hi - lo), d = dmax, kc = 0.5 * (lo + hi);
    if (guess && rel > 0.0) {
        enum { NSTEP = 400 };
        for (int k = 1; k <= NSTEP; k++) {
            double dk = dmax * k / NSTEP;
            double ck = fmin(fmax(L->m, lo + dk), hi - dk);
            if (design_rel_se(ck, dk, ki_guess, ks_guess, rel) <= res->suggest_target) {
                d = dk;
                kc = ck;
                break;
            }
        }
    }
    res->suggest_kp[0] = kc - d;
    res->suggest_kp[1] = kc;
    res->suggest_kp[2] = kc + d;
    res->suggest_rel_se_ki = guess ? design_rel_se(kc, d, ki_guess, ks_guess, rel) : NAN;
}

int kefit_solve(const kefit_params *p, const kefit_run *runs, size_t n,
                kefit_result *res, double *resid, double *lev)
{
    kefit_params def = { 0 };
    if (!p)
        p = &def;
    if (!res)
        return AMB_EINPUT;
    result_reset(p, res);
    if (n == 0 || !runs)
        return AMB_EINPUT;
    for (size_t j = 0; j < n; j++)
        if (!(isfinite(runs[j].kp) && runs[j].kp > 0.0 && isfinite(runs[j].ke)))
            return AMB_EINPUT;
    const double max_rel = p->max_rel_se_ki > 0.0 ? p->max_rel_se_ki : 0.05;
    const double rel_ke = p->rel_ke_assumed > 0.0 ? p->rel_ke_assumed : 0.005;
    res->n = n;
    res->dof = (int)n - 2;
    line_sums L;
    line_sums_get(runs, n, res, lev, &L);
    double ki_guess = res->ki_design, ks_guess = res->ks_design;
    if (res->nkp >= 2) {
        fit_line(runs, n, &L, res, resid);
        if (res->ki > 0.0 && res->ks > 0.0) {
            ki_guess = res->ki;
            ks_guess = res->ks;
        }
    } else if (resid) {
        for (size_t j = 0; j < n; j++)
            resid[j] = NAN;
    }
    const char *u_from;
    double u_ke = ke_uncertainty(runs, n, &L, res, rel_ke, &u_from);
    if (res->nkp >= 2)
        res->rel_se_ki = L.fa * u_ke / ((ki_guess > 0.0 ? ki_guess : fabs(res->ki)) *
                                        sqrt(L.sxx));
    /* the suggestion's line: the fit's where it separates, else the design values (a line
     * through runs too close says nothing about ki), else the fit's if positive */
    if (!(res->rel_se_ki <= max_rel) && res->ki_design > 0.0 && res->ks_design > 0.0) {
        ki_guess = res->ki_design;
        ks_guess = res->ks_design;
    }
    suggest(p, &L, ki_guess, ks_guess, u_ke, res);

    if (res->nkp < 2) {
        res->separable = 0;
        snprintf(res->why, sizeof res->why,
                 n == 1 ? "one run: only ke = kp ki - ks of that run is known"
                        : "all runs have the same kp: only ke = kp ki - ks at that kp is known");
        return AMB_WCOND;
    }
    if (!(res->rel_se_ki <= max_rel)) {
        res->separable = 0;
        snprintf(res->why, sizeof res->why,
                 "the kp values are too close: with %s ki would be uncertain by %.1f%% "
                 "(limit %.1f%%; condition %.3g)", u_from, 100.0 * res->rel_se_ki,
                 100.0 * max_rel, res->cond);
        return AMB_WCOND;
    }
    res->separable = 1;
    return AMB_OK;
}

double kefit_predict(const kefit_result *r, double kp, double *se)
{
    double ke = kp * r->ki - r->ks;   /* N/m, thesis eq. 5.1 */
    if (se) {
        double a = r->se_ki, b = r->se_ks, c = isfinite(r->corr) ? r->corr : 0.0;
        *se = sqrt(kp * kp * a * a + b * b - 2.0 * kp * c * a * b);
    }
    return ke;
}
