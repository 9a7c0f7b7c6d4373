/* ident_match.c - Method 1: critical-speed matching (ident_match.h, thesis section 5.1). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ident_match_ctx.h"
#include "ident_match_par.h"
#include "ident_sweep.h"
#include "zdense.h"

#define DENSE 3             /* model points per measured vector set */
#define RELAX 0.6           /* under-relaxation of the ki fixed point */
#define FD_REL 1e-3         /* relative ke step of the forward-difference Jacobian */

void ident_match_result_release(ident_match_result *r)
{
    amb_free(r->peak);
    amb_free(r->run);
    amb_free(r->unb);
    for (int a = 0; a < 2; a++) {
        amb_free(r->pairs[a]);
        amb_free(r->pair_run[a]);
        amb_free(r->resid[a]);
        amb_free(r->lev[a]);
    }
    memset(r, 0, sizeof *r);
}
/* the peak finder's parameters of every run: smoothing 2% of the run's mean speed unless
 * given (what critspeed.h documents as its default; its code takes 2 speed steps, which on
 * per-revolution vectors leaves the 0.9 region of a broad peak cut by noise) */
static int ctx_cp(mctx *c)
{
    c->cp = amb_alloc(c->pb->nrun, sizeof *c->cp);
    if (!c->cp)
        return AMB_ENOMEM;
    for (size_t j = 0; j < c->pb->nrun; j++) {
        const ident_run *run = &c->pb->run[j];
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < run->n; i++) {
            lo = fmin(lo, run->speed[i]);
            hi = fmax(hi, run->speed[i]);
        }
        c->cp[j] = c->p->crit;
        if (!(c->cp[j].smooth > 0))
            c->cp[j].smooth = 0.02 * 0.5 * (lo + hi);
        /* The same finder runs on the model's response, so its bias on a broad peak
         * cancels; a wide vertex band keeps its noise low (Method 1 is noise-limited). */
        if (!(c->cp[j].top > 0))
            c->cp[j].top = 0.9;
    }
    return AMB_OK;
}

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
static int estimate_unbalance(mctx *c, size_t j, double complex *U)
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
static int model_peak(mctx *c, const ident_peak *pk, const double complex *U, double *out)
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
/* The runs sorted by (kp_r, kp_s, a hash of their vectors): the order in which the ke
 * fit sums them, so that the result does not depend on the order of the arguments. */
static int canonical_order(mctx *c)
{
    size_t n = c->pb->nrun;
    c->ord = amb_alloc(n, sizeof *c->ord);
    uint64_t *key = amb_alloc(n, sizeof *key);
    if (!c->ord || !key) {
        amb_free(key);
        return AMB_ENOMEM;
    }
    for (size_t j = 0; j < n; j++) {
        const ident_run *run = &c->pb->run[j];
        c->ord[j] = j;
        key[j] = ident_match_peaks_seed(run->X, run->n * c->nout);
    }
    for (size_t i = 1; i < n; i++)          /* insertion sort: a handful of runs */
        for (size_t k = i; k > 0; k--) {
            const ident_run *a = &c->pb->run[c->ord[k - 1]], *b = &c->pb->run[c->ord[k]];
            int gt = a->pid[0].kp != b->pid[0].kp ? a->pid[0].kp > b->pid[0].kp
                   : a->pid[1].kp != b->pid[1].kp ? a->pid[1].kp > b->pid[1].kp
                   : key[c->ord[k - 1]] > key[c->ord[k]];
            if (!gt)
                break;
            size_t t = c->ord[k];
            c->ord[k] = c->ord[k - 1];
            c->ord[k - 1] = t;
        }
    amb_free(key);
    return AMB_OK;
}

/* The model of run j at the current axes on a grid covering its speeds */
static int run_grid(mctx *c, size_t j)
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
static int run_residual(mctx *c, size_t j, const double ki[2], const double ke[2],
                        double complex *U, double *e, size_t *ne, int mark)
{
    ident_match_result *res = c->res;
    set_axes(c, j, ki, ke);
    int rg = run_grid(c, j);
    if (rg != AMB_OK)
        return rg;
    /* the unbalance that fits the run best at these ke (profiled out, so the peaks are
     * a function of ke alone) */
    if ((rg = estimate_unbalance(c, j, U)) != AMB_OK)
        return rg;
    size_t m = 0;
    for (size_t q = 0; q < res->npeak; q++) {
        ident_peak *pk = &res->peak[q];
        if (pk->run != j || (pk->flags & IDENT_PEAK_EDGE))
            continue;
        if (!mark && !pk->used)
            continue;
        double w;
        int rc = model_peak(c, pk, U, &w);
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

static double norm2(const double *e, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += e[i] * e[i];
    return s;
}

/* A first step for run j before any Jacobian is known: a rigid-body mode's speed goes
 * with sqrt(ke), so each axis's ke scaled by the mean (measured / model)^2 of its used
 * peaks. Needed where the start is degenerate: at the design values ke_r = ke_s, the r
 * and s modes coincide, and a finite-difference Jacobian there mixes the two peaks (its
 * signs can be wrong). Taken if it lowers the residual: ke, e, *f updated. */
static int scale_start(mctx *c, size_t j, const double ki[2], double ke[2],
                       double complex *U, double *e, double *et, size_t ne, double *f)
{
    const ident_match_result *res = c->res;
    double sr[2] = { 0, 0 }, kt[2] = { ke[0], ke[1] };
    int cnt[2] = { 0, 0 };
    for (size_t q = 0; q < res->npeak; q++) {
        const ident_peak *pk = &res->peak[q];
        if (pk->run != j || !pk->used || !(pk->model > 0))
            continue;
        sr[pk->axis] += (pk->nc / pk->model) * (pk->nc / pk->model);
        cnt[pk->axis]++;
    }
    for (int a = 0; a < 2; a++)
        if (cnt[a])
            kt[a] *= fmin(fmax(sr[a] / cnt[a], 0.7), 1.4);
    size_t nt;
    int rc = run_residual(c, j, ki, kt, U, et, &nt, 0);
    if (rc == AMB_ESINGULAR || (rc == AMB_OK && norm2(et, nt) >= *f))
        return run_residual(c, j, ki, ke, U, e, &nt, 0);   /* back to the start */
    if (rc != AMB_OK)
        return rc;
    (void)ne;
    memcpy(e, et, nt * sizeof *e);
    *f = norm2(et, nt);
    ke[0] = kt[0];
    ke[1] = kt[1];
    return AMB_OK;
}

/* One column of the weighted Jacobian de/dke_a of run j at ke (e its residuals there),
 * by a forward difference. The matched model peak is continuous in ke only piecewise:
 * where two modes of the run lie close (r and s peaks a rad/s or two apart) the
 * finder's vertex can jump from one hump of the component to the other between ke and
 * ke + h, and a difference across that jump is a slope many times any real one (a
 * Jacobian that then makes the Gauss-Newton crawl: steps of 0.1% of ke towards a
 * minimum 4% away). A mode's speed moves at most as sqrt of a stiffness,
 * |dNc/dke| <= Nc / (2 ke); an entry above twice that, u |de/dke| > Nc / ke, is taken
 * for a jump: the column is formed backwards too and each entry is the smaller of the
 * two (a jump lies on one side). AMB_OK or run_residual's error. */
static int fd_column(mctx *c, size_t j, const double ki[2], const double ke[2], int a,
                     double complex *U, const double *e, double *et, size_t ne, double *Jc)
{
    double kt[2] = { ke[0], ke[1] }, h = FD_REL * ke[a];
    size_t nt;
    kt[a] += h;
    int rc = run_residual(c, j, ki, kt, U, et, &nt, 0);
    if (rc != AMB_OK)
        return rc;
    for (size_t m = 0; m < ne; m++)
        Jc[m] = (et[m] - e[m]) / h;
    int jump = 0;
    size_t m = 0;
    for (size_t q = 0; q < c->res->npeak && m < ne; q++) {
        const ident_peak *pk = &c->res->peak[q];
        if (pk->run != j || (pk->flags & IDENT_PEAK_EDGE) || !pk->used)
            continue;
        jump |= pk->u * fabs(Jc[m]) > pk->nc / ke[a];
        m++;
    }
    if (!jump)
        return AMB_OK;
    kt[a] = ke[a] - h;
    rc = run_residual(c, j, ki, kt, U, et, &nt, 0);
    if (rc == AMB_ESINGULAR)
        return AMB_OK;                /* a peak lost below: the forward column stays */
    if (rc != AMB_OK)
        return rc;
    for (m = 0; m < ne; m++) {
        double b = (e[m] - et[m]) / h;
        if (fabs(b) < fabs(Jc[m]))
            Jc[m] = b;
    }
    return AMB_OK;
}

/* The Gauss-Newton step d = -H^-1 g for nf (1 or 2) unknowns, the condition of H, and
 * *small = 1 when the step is below 0.05 of the standard uncertainty it would change
 * (sqrt of the diagonal of H^-1): the finder's own jitter is about that size. 0, or -1
 * if H is singular. */
static int gn_step(const double *H, const double *g, int nf, double d[2], double *cond,
                   int *small)
{
    double det = nf == 2 ? H[0] * H[3] - H[1] * H[2] : H[0];
    if (!(fabs(det) > 0) || (nf == 1 && !(H[0] > 0)))
        return -1;
    if (nf == 1) {
        d[0] = -g[0] / H[0];
        *cond = 1;
    } else {
        d[0] = -(H[3] * g[0] - H[1] * g[1]) / det;
        d[1] = -(-H[2] * g[0] + H[0] * g[1]) / det;
        double tr = H[0] + H[3], disc = sqrt(fmax(tr * tr / 4 - det, 0));
        *cond = (tr / 2 + disc) / fmax(tr / 2 - disc, 1e-300);
    }
    double sd0 = nf == 2 ? sqrt(H[3] / det) : 1 / sqrt(H[0]);
    double sd1 = nf == 2 ? sqrt(H[0] / det) : 0;
    *small = fabs(d[0]) < 0.05 * sd0 && (nf == 1 || fabs(d[1]) < 0.05 * sd1);
    return 0;
}

/* u(ke) = sqrt diag (J^T J)^-1 (J weighted by 1/u(Nc)); with more peaks than unknowns
 * that scatter more than their u(Nc) allow, scaled up by the Birge ratio
 * sqrt(chi2 / dof) (never down) */
static void run_sd(ident_match_run *mr, const double *H, int nf, const int *free_ax,
                   double chi2, size_t ne)
{
    for (int a = 0; a < 2; a++)
        mr->ke_sd[a] = NAN;
    if (nf == 1)
        mr->ke_sd[free_ax[0]] = 1 / sqrt(H[0]);
    else {
        double det = H[0] * H[3] - H[1] * H[2];
        mr->ke_sd[0] = sqrt(H[3] / det);
        mr->ke_sd[1] = sqrt(H[0] / det);
    }
    if (ne > (size_t)nf) {
        double birge = sqrt(chi2 / (double)(ne - (size_t)nf));
        if (birge > 1)
            for (int a = 0; a < 2; a++)
                mr->ke_sd[a] *= birge;
    }
}

/* Gauss-Newton for ke of run j (axes with peaks); U ends as the run's unbalance */
static int solve_run(mctx *c, size_t j, const double ki[2], double ke[2],
                     double complex *U, ident_match_run *mr)
{
    ident_match_result *res = c->res;
    size_t cnt = 0;
    for (size_t q = 0; q < res->npeak; q++)
        cnt += res->peak[q].run == j;
    double *e = amb_alloc(cnt + 1, sizeof *e), *et = amb_alloc(cnt + 1, sizeof *et);
    double *J = amb_alloc(2 * (cnt + 1), sizeof *J);
    int rc = AMB_ENOMEM;
    if (!e || !et || !J)
        goto done;
    size_t ne, nt;
    if ((rc = run_residual(c, j, ki, ke, U, e, &ne, 1)) != AMB_OK)
        goto done;
    int has[2] = { 0, 0 };
    for (size_t q = 0; q < res->npeak; q++)
        if (res->peak[q].run == j && res->peak[q].used)
            has[res->peak[q].axis] = 1;
    mr->solved[0] = has[0];
    mr->solved[1] = has[1];
    mr->nused = ne;
    int free_ax[2], nf = 0;
    for (int a = 0; a < 2; a++)
        if (has[a])
            free_ax[nf++] = a;
    if (nf == 0) {
        rc = AMB_OK;
        goto done;
    }
    double f = norm2(e, ne), H[4], g[2];
    int it, fresh = 0, last_is_current = 1;
    /* Gauss-Newton with a forward-difference Jacobian, kept from one pass to the next
     * (the peaks move almost linearly with ke) and refreshed when a step fails */
    double *Jk = c->jac + j * 2 * c->jcap;
    int have = c->jn[j] == ne && c->jnf[j] == nf;
    if (c->jn[j] == 0 && (rc = scale_start(c, j, ki, ke, U, e, et, ne, &f)) != AMB_OK)
        goto done;
    for (it = 0; it < 30; it++) {
        if (have)
            memcpy(J, Jk, (size_t)nf * ne * sizeof *J);
        if (!have) {
            fresh = 1;
            for (int k = 0; k < nf; k++)
                if ((rc = fd_column(c, j, ki, ke, free_ax[k], U, e, et, ne, J + k * ne)) !=
                    AMB_OK)
                    goto done;
            memcpy(Jk, J, (size_t)nf * ne * sizeof *J);
            c->jn[j] = ne;
            c->jnf[j] = nf;
            have = 1;
        }
        for (int a = 0; a < nf; a++)
            for (int b = 0; b < nf; b++) {
                double s = 0;
                for (size_t m = 0; m < ne; m++)
                    s += J[a * ne + m] * J[b * ne + m];
                H[a * 2 + b] = s;
            }
        for (int a = 0; a < nf; a++) {
            g[a] = 0;
            for (size_t m = 0; m < ne; m++)
                g[a] += J[a * ne + m] * e[m];
        }
        double d[2] = { 0, 0 };
        int small;
        if (gn_step(H, g, nf, d, &mr->cond, &small) != 0) {
            rc = AMB_ESINGULAR;
            goto done;
        }
        if (small)
            break;
        /* keep a step within 20% of ke; halve until the residual falls */
        double scale = 1;
        for (int k = 0; k < nf; k++)
            if (fabs(d[k]) > 0.2 * ke[free_ax[k]])
                scale = fmin(scale, 0.2 * ke[free_ax[k]] / fabs(d[k]));
        int ok = 0;
        double kt[2];
        for (int half = 0; half < 2 && !ok; half++, scale *= 0.5) {
            kt[0] = ke[0];
            kt[1] = ke[1];
            for (int k = 0; k < nf; k++)
                kt[free_ax[k]] += scale * d[k];
            int r2 = run_residual(c, j, ki, kt, U, et, &nt, 0);
            last_is_current = 0;
            if (r2 == AMB_ESINGULAR)
                continue;
            if (r2 != AMB_OK) {
                rc = r2;
                goto done;
            }
            double ft = norm2(et, nt);
            if (ft <= f) {
                ok = 1;
                f = ft;
                memcpy(e, et, ne * sizeof *e);
                last_is_current = 1;
            }
        }
        if (!ok && !fresh) {
            have = 0;                    /* a stale Jacobian: refresh and try again */
            c->jn[j] = 0;
            continue;
        }
        if (!ok)
            break;                       /* at the floor: no smaller residual */
        double rel = 0;
        for (int k = 0; k < nf; k++)
            rel = fmax(rel, fabs(kt[free_ax[k]] - ke[free_ax[k]]) / ke[free_ax[k]]);
        ke[0] = kt[0];
        ke[1] = kt[1];
        if (rel < 1e-6)
            break;
    }
    mr->iter = it;
    mr->chi2 = f;
    run_sd(mr, H, nf, free_ax, f, ne);
    /* leave the model peaks (and U) at the solution */
    rc = last_is_current ? AMB_OK : run_residual(c, j, ki, ke, U, e, &ne, 0);
done:
    amb_free(e);
    amb_free(et);
    amb_free(J);
    return rc;
}

/* An axis the runs cannot separate keeps the assumed (design) ki, and each run's ke
 * holds only for it: ke_given_ki marks it, and dke_dki says how far ke moves per N/A of
 * ki (one more solve of the run at ki + 2%, the other axis as it was; the run's model
 * peaks and unbalance restored). */
static int assumed_ki(mctx *c, const double ki[2])
{
    ident_match_result *res = c->res;
    const double rel = 0.02;
    for (int a = 0; a < 2; a++) {
        if (res->fit[a].separable || res->npairs[a] == 0)
            continue;
        for (size_t j = 0; j < c->pb->nrun; j++) {
            ident_match_run *mr = &res->run[j];
            if (!mr->solved[a])
                continue;
            ident_match_run tmp = *mr;
            double complex U[8];
            memcpy(U, res->unb + j * c->nplane, c->nplane * sizeof *U);
            double kit[2] = { ki[0], ki[1] };
            kit[a] *= 1 + rel;
            ident_peak *saved = amb_alloc(res->npeak, sizeof *saved);
            if (!saved)
                return AMB_ENOMEM;
            memcpy(saved, res->peak, res->npeak * sizeof *saved);
            int rc = solve_run(ident_match_par_ctx(c, j), j, kit, tmp.ke, U, &tmp);
            memcpy(res->peak, saved, res->npeak * sizeof *saved);   /* flags, model peaks */
            amb_free(saved);
            c->jn[j] = 0;                 /* the kept Jacobian was for another ki */
            if (rc == AMB_ENOMEM)
                return rc;                /* else: a failed solve leaves dke_dki NaN */
            mr->ke_given_ki[a] = 1;
            mr->ki_assumed[a] = ki[a];
            mr->dke_dki[a] = rc == AMB_OK && tmp.solved[a]
                           ? (tmp.ke[a] - mr->ke[a]) / (rel * ki[a]) : NAN;
        }
    }
    return AMB_OK;
}

/* One run's pass: its ke at ki, the unbalance profiled out (prev: its ke before). */
typedef struct pass_arg {
    const double *ki, *ks0;
    double *prev;           /* nrun x 2 */
} pass_arg;

static int pass_run(mctx *c, size_t j, void *arg)
{
    const pass_arg *pa = arg;
    ident_match_run *mr = &c->res->run[j];
    double *prev = pa->prev + 2 * j;
    prev[0] = mr->ke[0];
    prev[1] = mr->ke[1];
    if (isnan(prev[0]) || isnan(prev[1]))
        for (int a = 0; a < 2; a++)
            if (isnan(mr->ke[a]))
                mr->ke[a] = prev[a] = c->pb->run[j].pid[a].kp * pa->ki[a] - pa->ks0[a];
    int rc = solve_run(c, j, pa->ki, mr->ke, c->res->unb + j * c->nplane, mr);
    /* a peak the run's others contradict: solved again without it, from where the
     * others point (ident_match_outlier.c) */
    if (rc == AMB_OK && ident_match_outliers(c->res, j, mr->ke) > 0) {
        c->jn[j] = 0;
        rc = solve_run(c, j, pa->ki, mr->ke, c->res->unb + j * c->nplane, mr);
    }
    return rc;
}

/* (3) ke = kp ki - ks per axis over the runs that solved it, summed in the canonical
 * order (to the last bit independent of the argument order); the largest change of ki
 * over its standard error and relative, against the current ki. AMB_OK or kefit's
 * error. */
static int fit_axes(mctx *c, const double ki[2], double *change, double *kirel)
{
    const ident_problem *pb = c->pb;
    ident_match_result *res = c->res;
    for (int a = 0; a < 2; a++) {
        size_t n = 0;
        for (size_t jj = 0; jj < pb->nrun; jj++) {
            size_t j = c->ord[jj];
            if (res->run[j].solved[a]) {
                res->pairs[a][n] = (kefit_run){ pb->run[j].pid[a].kp, res->run[j].ke[a],
                                                res->run[j].ke_sd[a] };
                res->pair_run[a][n] = j;
                n++;
            }
        }
        res->npairs[a] = n;
        res->ki[a] = ki[a];
        res->ks[a] = NAN;
        if (n == 0) {
            memset(&res->fit[a], 0, sizeof res->fit[a]);
            res->fit[a].separable = 0;
            continue;
        }
        kefit_params fp = c->p->fit;      /* the design values: this axis of the rig */
        fp.ki_design = pb->desc->amb[0].ki[a];
        fp.ks_design = pb->desc->amb[0].ks[a];
        int fr = kefit_solve(&fp, res->pairs[a], n, &res->fit[a], res->resid[a],
                             res->lev[a]);
        if (fr < 0)
            return fr;
        if (res->fit[a].separable && res->fit[a].ki > 0) {
            double se = res->fit[a].se_ki > 0 ? res->fit[a].se_ki : 1e-4 * ki[a];
            *change = fmax(*change, fabs(res->fit[a].ki - ki[a]) / se);
            *kirel = fmax(*kirel, fabs(res->fit[a].ki - ki[a]) / ki[a]);
            res->ki[a] = res->fit[a].ki;
            res->ks[a] = res->fit[a].ks;
        }
    }
    return AMB_OK;
}

int ident_match_solve(const ident_match_params *p, const ident_problem *pb,
                      const ident_resp *resp, ident_match_result *res, amb_diag *diag)
{
    ident_match_params def;
    memset(&def, 0, sizeof def);
    if (!p)
        p = &def;
    memset(res, 0, sizeof *res);
    mctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.pb = pb;
    c.resp = resp;
    c.res = res;
    c.nout = ident_resp_nout(resp);
    c.nplane = ident_resp_nplane(resp);
    int rc = AMB_ENOMEM;
    if (!pb->nrun || c.nplane > 8 || pb->desc->namb == 0)
        return AMB_EINPUT;
    res->nrun = pb->nrun;
    res->nplane = c.nplane;
    size_t nmax = 0;
    for (size_t j = 0; j < pb->nrun; j++)
        if (pb->run[j].n > nmax)
            nmax = pb->run[j].n;
    c.ax = amb_alloc(2 * pb->desc->namb, sizeof *c.ax);
    c.acc = amb_calloc(pb->nrun, sizeof *c.acc);
    c.Qrun = amb_alloc(UNB_MAXPTS * c.nplane * c.nout, sizeof *c.Qrun);
    res->run = amb_calloc(pb->nrun, sizeof *res->run);
    res->unb = amb_calloc(pb->nrun * c.nplane, sizeof *res->unb);
    for (int a = 0; a < 2; a++) {
        res->pairs[a] = amb_alloc(pb->nrun, sizeof *res->pairs[a]);
        res->pair_run[a] = amb_alloc(pb->nrun, sizeof *res->pair_run[a]);
        res->resid[a] = amb_alloc(pb->nrun, sizeof *res->resid[a]);
        res->lev[a] = amb_alloc(pb->nrun, sizeof *res->lev[a]);
        if (!res->pairs[a] || !res->pair_run[a] || !res->resid[a] || !res->lev[a])
            goto done;
    }
    if (!c.ax || !c.acc || !c.Qrun || !res->run || !res->unb)
        goto done;
    for (size_t j = 0; j < pb->nrun; j++)
        if (!p->no_sweep) {
            if (!(c.acc[j] = amb_alloc(pb->run[j].n, sizeof *c.acc[j])))
                goto done;
            ident_resp_accel(pb->run[j].speed, pb->run[j].t, pb->run[j].n, 10, c.acc[j]);
        }
    if ((rc = ctx_cp(&c)) != AMB_OK || (rc = ident_match_peaks_measure(&c, diag)) != AMB_OK ||
        (rc = canonical_order(&c)) != AMB_OK)
        goto done;
    c.jcap = res->npeak + 1;
    c.jac = amb_alloc(pb->nrun * 2 * c.jcap, sizeof *c.jac);
    c.jn = amb_calloc(pb->nrun, sizeof *c.jn);
    c.jnf = amb_calloc(pb->nrun, sizeof *c.jnf);
    c.prun = amb_alloc(2 * pb->nrun, sizeof *c.prun);
    c.rrun = amb_alloc(pb->nrun, sizeof *c.rrun);
    rc = AMB_ENOMEM;
    if (!c.jac || !c.jn || !c.jnf || !c.prun || !c.rrun ||
        ident_match_par_create(&c, ident_match_par_count(p->threads, pb->nrun)) != AMB_OK)
        goto done;

    double ki[2], ks0[2];
    for (int a = 0; a < 2; a++) {
        ki[a] = pb->desc->amb[0].ki[a];
        ks0[a] = pb->desc->amb[0].ks[a];
    }
    for (size_t j = 0; j < pb->nrun; j++)
        for (int a = 0; a < 2; a++)
            res->run[j].ke[a] = pb->run[j].pid[a].kp * ki[a] - ks0[a];
    const int max_outer = p->max_outer > 0 ? p->max_outer : 15;
    int wcond = 0;
    for (res->outer = 1; res->outer <= max_outer; res->outer++) {
        double kechange = 0;   /* largest |change of ke| / u(ke) */
        pass_arg pa = { ki, ks0, c.prun };
        ident_match_par_runs(&c, pass_run, &pa, c.rrun);
        for (size_t j = 0; j < pb->nrun; j++)
            if ((rc = c.rrun[j]) != AMB_OK)
                goto done;
        for (size_t j = 0; j < pb->nrun; j++) {
            ident_match_run *mr = &res->run[j];
            const double *prev = c.prun + 2 * j;
            for (int a = 0; a < 2; a++)
                if (mr->solved[a])
                    kechange = fmax(kechange, fabs(mr->ke[a] - prev[a]) /
                                    fmax(mr->ke_sd[a] > 0 ? mr->ke_sd[a] : 0,
                                         1e-4 * fabs(prev[a])));
            for (int a = 0; a < 2; a++)
                if (!mr->solved[a])
                    mr->ke[a] = mr->ke_sd[a] = NAN;
        }
        /* (3) ke = kp ki - ks per axis */
        double change = 0;     /* largest |change of ki| / se(ki) */
        double kirel = 0;      /* largest relative change of ki */
        if ((rc = fit_axes(&c, ki, &change, &kirel)) != AMB_OK)
            goto done;
        /* next ki: towards the fit's, under-relaxed (the map ki -> fitted ki has a slope
         * near -0.5 on the thesis rig: a larger ki damps the modes more, the matched ke
         * move, the fitted ki drops; 0.6 of the step cancels most of that). Un-separable
         * axes keep the start ki (ks is then what ke per run implies). */
        for (int a = 0; a < 2; a++) {
            if (res->fit[a].separable && res->fit[a].ki > 0) {
                ki[a] += RELAX * (res->fit[a].ki - ki[a]);
            } else
                wcond = 1;
        }
        if ((change < 0.25 || kirel < 1e-5) && kechange < 0.25 && res->outer > 1) {
            res->converged = 1;
            break;
        }
    }
    if (res->outer > max_outer)
        res->outer = max_outer;
    if ((rc = assumed_ki(&c, ki)) != AMB_OK)
        goto done;
    for (size_t j = 0; j < pb->nrun; j++)
        for (int a = 0; a < 2; a++)
            if (!res->run[j].solved[a])
                wcond = 1;
    ident_match_par_free(&c);
    res->nfev = c.nfev;
    rc = wcond ? AMB_WCOND : AMB_OK;
done:
    ident_match_par_free(&c);
    amb_free(c.prun);
    amb_free(c.rrun);
    amb_free(c.ax);
    if (c.acc)
        for (size_t j = 0; j < pb->nrun; j++)
            amb_free(c.acc[j]);
    amb_free(c.acc);
    amb_free(c.Qrun);
    amb_free(c.Qg);
    amb_free(c.cv);
    amb_free(c.wd);
    amb_free(c.cp);
    amb_free(c.jac);
    amb_free(c.jn);
    amb_free(c.jnf);
    amb_free(c.ord);
    ident_resp_grid_free(c.grid);
    ident_sweep_cache_free(c.sweep);
    if (rc < 0)
        ident_match_result_release(res);
    return rc;
}

int ident_match_measure(const ident_match_params *p, const ident_problem *pb,
                        const ident_resp *resp, ident_match_result *res, amb_diag *diag)
{
    ident_match_params def;
    memset(&def, 0, sizeof def);
    if (!p)
        p = &def;
    memset(res, 0, sizeof *res);
    if (!pb->nrun || pb->desc->namb == 0)
        return AMB_EINPUT;
    mctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.pb = pb;
    c.resp = resp;
    c.res = res;
    c.nout = ident_resp_nout(resp);
    c.nplane = ident_resp_nplane(resp);
    res->nrun = pb->nrun;
    res->nplane = c.nplane;
    int rc = ctx_cp(&c);
    if (rc == AMB_OK)
        rc = ident_match_peaks_measure(&c, diag);
    amb_free(c.cp);
    if (rc < 0)
        ident_match_result_release(res);
    return rc;
}

int ident_match_predict(const ident_match_params *p, const ident_problem *pb,
                        const ident_resp *resp, size_t j, const double ki[2],
                        const double ks[2], const double complex *U,
                        const ident_match_result *res, double *model)
{
    ident_match_params def;
    memset(&def, 0, sizeof def);
    if (!p)
        p = &def;
    mctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.pb = pb;
    c.resp = resp;
    c.nout = ident_resp_nout(resp);
    c.nplane = ident_resp_nplane(resp);
    int rc = AMB_ENOMEM;
    double complex Uest[8];
    c.ax = amb_alloc(2 * pb->desc->namb, sizeof *c.ax);
    c.acc = amb_calloc(pb->nrun, sizeof *c.acc);
    c.Qrun = amb_alloc(UNB_MAXPTS * c.nplane * c.nout, sizeof *c.Qrun);
    if (!c.ax || !c.acc || !c.Qrun || ctx_cp(&c) != AMB_OK)
        goto done;
    if (!p->no_sweep) {
        if (!(c.acc[j] = amb_alloc(pb->run[j].n, sizeof *c.acc[j])))
            goto done;
        ident_resp_accel(pb->run[j].speed, pb->run[j].t, pb->run[j].n, 10, c.acc[j]);
    }
    ident_run_axes(pb->desc, &pb->run[j], ki, ks, c.ax);
    c.res = (ident_match_result *)res;    /* read only here */
    if ((rc = run_grid(&c, j)) != AMB_OK)
        goto done;
    if (!U) {
        if ((rc = estimate_unbalance(&c, j, Uest)) != AMB_OK)
            goto done;
        U = Uest;
    }
    for (size_t q = 0; q < res->npeak; q++) {
        const ident_peak *pk = &res->peak[q];
        if (pk->run != j)
            continue;
        if ((rc = model_peak(&c, pk, U, &model[q])) != AMB_OK)
            goto done;
    }
    rc = AMB_OK;
done:
    amb_free(c.ax);
    if (c.acc)
        for (size_t k = 0; k < pb->nrun; k++)
            amb_free(c.acc[k]);
    amb_free(c.acc);
    amb_free(c.Qrun);
    amb_free(c.Qg);
    amb_free(c.cv);
    amb_free(c.wd);
    amb_free(c.cp);
    ident_resp_grid_free(c.grid);
    ident_sweep_cache_free(c.sweep);
    return rc;
}
