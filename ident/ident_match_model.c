/* ident_match_model.c - Method 1: the model's peaks of one run at trial ke (the axes,
 * the run's model grid, its unbalance profiled out, the peak finder on the model's
 * vectors; ident_match_ctx.h). */
#include <math.h>
#include <string.h>

#include "ident_match_ctx.h"
#include "ident_sweep.h"
#include "zdense.h"

#define DENSE 3             /* model points per measured vector set */

static void set_axes(mctx *c, size_t j, const double ki[2], const double ke[2])
{
    const ident_run *run = &c->pb->run[j];
    double ks[2];
    for (int a = 0; a < 2; a++)
        ks[a] = run->pid[a].kp * ki[a] - ke[a];     /* thesis eq. 5.1 */
    ident_run_axes(c->pb->desc, run, ki, ks, c->ax);
}

/* Unbalance of run j from its own vectors with the current axes (complex LS; the run's
 * grid must be made). */
int ident_match_model_unbalance(mctx *c, size_t j, double complex *U)
{
    const ident_run *run = &c->pb->run[j];
    size_t np = c->nplane, no = c->nout, n = run->n;
    /* every dec-th vector set: the unbalance has 2 np real unknowns, a few hundred
     * speeds determine it to well inside what moves a peak */
    size_t dec = (n + UNB_MAXPTS - 1) / UNB_MAXPTS, nd = 0;
    for (size_t i = 0; i < n; i += dec) {
        c->wsub[nd] = run->speed[i];
        c->asub[nd] = c->acc[j] ? c->acc[j][i] : 0;
        nd++;
    }
    double pos[UNB_MAXPTS] = { 0 };
    for (size_t id = 0; id < nd; id++)
        pos[id] = (double)(id * dec);
    ident_sweep_cache_eval(c->sweep, c->grid, pos, c->wsub, c->acc[j] ? c->asub : NULL, nd,
                           NULL, np * no, c->Qrun);
    /* least squares by QR (zdense.h): min || Q U - x || over the decimated vector sets */
    size_t m = nd * no;
    double complex *A = amb_alloc(m * (np + 1), sizeof *A), *x = A ? A + m * np : NULL;
    if (!A)
        return AMB_ENOMEM;
    for (size_t id = 0; id < nd; id++)
        for (size_t o = 0; o < no; o++) {
            x[id * no + o] = run->X[id * dec * no + o];
            for (size_t p = 0; p < np; p++)
                A[p * m + id * no + o] = c->Qrun[(id * np + p) * no + o];
        }
    int rc = zdense_lstsq(m, np, 1, A, x);
    if (rc == AMB_OK)
        memcpy(U, x, np * sizeof *U);
    amb_free(A);
    return rc;
}

/* The model's peak for measured peak pk (axes set, grid made, unbalance U): the model's
 * vectors over the peak's window through the same peak finder, at the run's speeds and
 * DENSE - 1 more between each pair (speed, time and acceleration interpolated): the
 * finder's choice of points then moves in steps DENSE times finer as ke changes, so the
 * matched peak is a near-continuous function of ke, while the estimator (its smoothing
 * in rad/s, its 0.9 region) stays the one applied to the measurement. NaN if it finds
 * none there. */
int ident_match_model_peak(mctx *c, const ident_peak *pk, const double complex *U, double *out)
{
    const ident_run *run = &c->pb->run[pk->run];
    size_t np = c->nplane, no = c->nout, i0 = pk->mi0, m0 = pk->mi1 - pk->mi0;
    *out = NAN;
    if (m0 < 8)
        return AMB_OK;
    size_t m = (m0 - 1) * DENSE + 1;
    if (m > c->gcap) {
        amb_free(c->Qg);
        amb_free(c->cv);
        amb_free(c->wd);
        c->Qg = amb_alloc(m * np * no, sizeof *c->Qg);
        c->cv = amb_alloc(m, sizeof *c->cv);
        c->wd = amb_alloc(4 * m, sizeof *c->wd);
        c->gcap = c->Qg && c->cv && c->wd ? m : 0;
        if (!c->gcap)
            return AMB_ENOMEM;
    }
    double *wd = c->wd, *td = wd + m, *ad = td + m, *pd = ad + m;
    const double *acc = c->acc[pk->run];
    for (size_t g = 0; g < m; g++) {
        size_t i = i0 + g / DENSE, k = g % DENSE;
        double f = (double)k / DENSE;
        size_t i2 = k ? i + 1 : i;
        wd[g] = (1 - f) * run->speed[i] + f * run->speed[i2];
        td[g] = (1 - f) * run->t[i] + f * run->t[i2];
        ad[g] = acc ? (1 - f) * acc[i] + f * acc[i2] : 0;
        pd[g] = (double)i + (k ? f : 0);
    }
    size_t cols[16];                  /* x, y of the peak's station, every plane */
    for (size_t p = 0; p < np; p++)
        for (size_t d = 0; d < 2; d++)
            cols[2 * p + d] = p * no + 2 * pk->station + d;
    ident_sweep_cache_eval(c->sweep, c->grid, pd, wd, acc ? ad : NULL, m, cols, 2 * np, c->Qg);
    double beta = c->pb->desc->amb[0].axis_angle;
    for (size_t g = 0; g < m; g++) {
        double complex xy[2] = { 0, 0 };
        for (size_t p = 0; p < np; p++)
            for (int d = 0; d < 2; d++)
                xy[d] += c->Qg[g * 2 * np + 2 * p + d] * U[p];
        c->cv[g] = axis_comp(xy, beta, pk->axis);
    }
    critspeed_peak *p2 = NULL;
    size_t n2 = 0;
    critspeed_params cp = c->cp[pk->run];
    cp.min_prominence = 1e-3;         /* the peak exists: only its place is wanted */
    int rc = critspeed_find(&cp, wd, td, c->cv, 1, m, &p2, &n2, NULL);
    if (rc != AMB_OK) {
        amb_free(p2);
        return rc;
    }
    for (size_t q = 0; q < n2; q++)
        if (p2[q].dir == pk->m.dir && (isnan(*out) || fabs(p2[q].speed - pk->nc) <
                                                       fabs(*out - pk->nc)))
            *out = p2[q].speed;
    amb_free(p2);
    if (!isnan(*out) && fabs(*out - pk->nc) > 0.2 * pk->nc)
        *out = NAN;
    return AMB_OK;
}

/* The model of run j at the current axes on a grid covering its speeds */
int ident_match_model_grid(mctx *c, size_t j)
{
    const ident_run *run = &c->pb->run[j];
    double lo = INFINITY, hi = 0;
    for (size_t i = 0; i < run->n; i++) {
        lo = fmin(lo, run->speed[i]);
        hi = fmax(hi, run->speed[i]);
    }
    c->grid = ident_resp_grid_free(c->grid);
    c->nfev++;
    int rc = ident_resp_grid_create(c->resp, c->ax, lo, hi, &c->grid);
    return rc == AMB_OK ? ident_sweep_cache_update(&c->sweep, c->resp, c->ax, c->pb, j,
                                                   c->acc[j]) : rc;
}

/* weighted residuals e_k = (model_k - Nc_k)/u_k of run j's used peaks */
int ident_match_model_residual(mctx *c, size_t j, const double ki[2], const double ke[2],
                        double complex *U, double *e, size_t *ne, int mark)
{
    ident_match_result *res = c->res;
    set_axes(c, j, ki, ke);
    int rg = ident_match_model_grid(c, j);
    if (rg != AMB_OK)
        return rg;
    /* the unbalance that fits the run best at these ke (profiled out, so the peaks are
     * a function of ke alone) */
    if ((rg = ident_match_model_unbalance(c, j, U)) != AMB_OK)
        return rg;
    size_t m = 0;
    for (size_t q = 0; q < res->npeak; q++) {
        ident_peak *pk = &res->peak[q];
        if (pk->run != j || (pk->flags & IDENT_PEAK_EDGE))
            continue;
        if (!mark && !pk->used)
            continue;
        double w;
        int rc = ident_match_model_peak(c, pk, U, &w);
        if (rc != AMB_OK)
            return rc;
        if (mark) {
            /* on a fast-swept sharp peak the ringing after it makes further maxima
             * with little phase change: not resonances, and matched to the wrong
             * model peak they stop the solver (docs/identify.md) */
            pk->used = !isnan(w) && !((pk->flags & IDENT_PEAK_PHASE) &&
                                      ident_sweep_cache_runup(c->sweep, j)) &&
                       !(pk->flags & (IDENT_PEAK_OUTLIER | IDENT_PEAK_RINGING));
            if (!pk->used && !(pk->flags & IDENT_PEAK_RINGING))
                pk->flags |= IDENT_PEAK_NOMODEL;
            else
                pk->flags &= ~(unsigned)IDENT_PEAK_NOMODEL;
        }
        pk->model = w;
        if (!pk->used)
            continue;
        if (isnan(w))
            return AMB_ESINGULAR;     /* a used peak lost: the step went too far */
        e[m++] = (w - pk->nc) / pk->u;
    }
    *ne = m;
    return AMB_OK;
}
