/* ident_match_gn.c - Method 1, step (2): Gauss-Newton for one run's ke at given ki
 * (ident_match.h, ident_match_ctx.h). */
#include <math.h>
#include <string.h>

#include "ident_match_ctx.h"

#define FD_REL 1e-3         /* relative ke step of the forward-difference Jacobian */
#define KI_REL 5e-3         /* relative ki step of the sensitivity d ke / d ki */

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
    int rc = ident_match_model_residual(c, j, ki, kt, U, et, &nt, 0);
    if (rc == AMB_ESINGULAR || (rc == AMB_OK && norm2(et, nt) >= *f))
        return ident_match_model_residual(c, j, ki, ke, U, e, &nt, 0);   /* back to the start */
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
 * two (a jump lies on one side). AMB_OK or ident_match_model_residual's error. */
static int fd_column(mctx *c, size_t j, const double ki[2], const double ke[2], int a,
                     double complex *U, const double *e, double *et, size_t ne, double *Jc)
{
    double kt[2] = { ke[0], ke[1] }, h = FD_REL * ke[a];
    size_t nt;
    kt[a] += h;
    int rc = ident_match_model_residual(c, j, ki, kt, U, et, &nt, 0);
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
    rc = ident_match_model_residual(c, j, ki, kt, U, et, &nt, 0);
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

/* The run's normal equations in its local unknowns x = (ke_r, ke_s, ki_r, ki_s) at its
 * solution (ident_match_run.jtj, jte; the columns of an axis without peaks zero): what
 * the joint fit (ident_match_joint.c) assembles. */
static void local_normal(const double *e, size_t ne, const double *J, int nf,
                         const int *free_ax, const double *jk, const double ki[2],
                         const double ke[2], ident_match_run *mr)
{
    mr->x0[0] = ke[0];
    mr->x0[1] = ke[1];
    mr->x0[2] = ki[0];
    mr->x0[3] = ki[1];
    const double *col[4] = { NULL, NULL, jk, jk + ne };
    for (int k = 0; k < nf; k++)
        col[free_ax[k]] = J + k * ne;
    for (int a = 0; a < 4; a++) {
        mr->jte[a] = 0;
        for (size_t m = 0; col[a] && m < ne; m++)
            mr->jte[a] += col[a][m] * e[m];
        for (int b = 0; b < 4; b++) {
            double s = 0;
            for (size_t m = 0; col[a] && col[b] && m < ne; m++)
                s += col[a][m] * col[b][m];
            mr->jtj[a][b] = s;
        }
    }
    mr->jok = 1;
}

/* The sensitivity of run j's solution to the ki it is solved at (the damping ki kd and
 * the dynamic terms of the PID move the model's peaks at a fixed ke): by the implicit
 * function theorem on the stationarity J^T e = 0, d ke / d ki_b = -H^-1 J^T (de/dki_b),
 * de/dki_b by a forward difference of KI_REL ki_b at the solution's ke (ks = kp ki - ke
 * moving with it). mr->sens[a][b] for the free axes a; the run's model peaks and U are
 * left at the solution (e there, ne entries). AMB_OK, or the model's error (then sens
 * stays NaN: AMB_ESINGULAR is no failure of the run). */
static int ki_sens(mctx *c, size_t j, const double ki[2], const double ke[2],
                   double complex *U, const double *e, size_t ne, const double *J,
                   const double *H, int nf, const int *free_ax, double *et, double *mod,
                   double *jk, ident_match_run *mr)
{
    ident_match_result *res = c->res;
    double complex U0[8];
    memcpy(U0, U, c->nplane * sizeof *U);
    size_t nm = 0;
    for (size_t q = 0; q < res->npeak; q++)
        if (res->peak[q].run == j)
            mod[nm++] = res->peak[q].model;
    int rc = AMB_OK;
    for (int b = 0; b < 2 && rc == AMB_OK; b++) {
        double kit[2] = { ki[0], ki[1] }, h = KI_REL * ki[b];
        kit[b] += h;
        size_t nt;
        rc = ident_match_model_residual(c, j, kit, ke, U, et, &nt, 0);
        if (rc != AMB_OK || nt != ne)
            break;
        double g[2] = { 0, 0 };
        for (size_t m = 0; m < ne; m++)
            jk[b * ne + m] = (et[m] - e[m]) / h;
        for (int k = 0; k < nf; k++)
            for (size_t m = 0; m < ne; m++)
                g[k] += J[k * ne + m] * jk[b * ne + m];
        if (nf == 1)
            mr->sens[free_ax[0]][b] = -g[0] / H[0];
        else {
            double det = H[0] * H[3] - H[1] * H[2];
            mr->sens[0][b] = -(H[3] * g[0] - H[1] * g[1]) / det;
            mr->sens[1][b] = -(-H[2] * g[0] + H[0] * g[1]) / det;
        }
    }
    if (rc == AMB_OK)
        local_normal(e, ne, J, nf, free_ax, jk, ki, ke, mr);
    memcpy(U, U0, c->nplane * sizeof *U);
    nm = 0;
    for (size_t q = 0; q < res->npeak; q++)
        if (res->peak[q].run == j)
            res->peak[q].model = mod[nm++];
    return rc == AMB_ESINGULAR ? AMB_OK : rc;
}

/* Gauss-Newton for ke of run j (axes with peaks); U ends as the run's unbalance. The
 * Jacobian is formed afresh at the start of every call (a Jacobian kept from an earlier
 * pass, at another ki and ke, makes the iteration stop where the stale J^T e vanishes:
 * a fraction of u(ke) off, and different from pass to pass) and refreshed when a step
 * fails. */
int ident_match_gn_solve(mctx *c, size_t j, const double ki[2], double ke[2],
                         double complex *U, ident_match_run *mr)
{
    ident_match_result *res = c->res;
    size_t cnt = 0;
    for (size_t q = 0; q < res->npeak; q++)
        cnt += res->peak[q].run == j;
    double *e = amb_alloc(5 * (cnt + 1), sizeof *e), *et = e ? e + cnt + 1 : NULL;
    double *mod = e ? et + cnt + 1 : NULL, *jk = e ? mod + cnt + 1 : NULL;
    double *J = amb_alloc(2 * (cnt + 1), sizeof *J);
    int rc = AMB_ENOMEM;
    for (int a = 0; a < 2; a++)
        mr->sens[a][0] = mr->sens[a][1] = NAN;
    mr->jok = 0;
    if (!e || !J)
        goto done;
    size_t ne, nt;
    if ((rc = ident_match_model_residual(c, j, ki, ke, U, e, &ne, 1)) != AMB_OK)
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
    int it, have = 0, last_is_current = 1;
    if (!c->jn[j] && (rc = scale_start(c, j, ki, ke, U, e, et, ne, &f)) != AMB_OK)
        goto done;
    c->jn[j] = 1;
    for (it = 0; it < 30; it++) {
        if (!have) {
            for (int k = 0; k < nf; k++)
                if ((rc = fd_column(c, j, ki, ke, free_ax[k], U, e, et, ne, J + k * ne)) !=
                    AMB_OK)
                    goto done;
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
            int r2 = ident_match_model_residual(c, j, ki, kt, U, et, &nt, 0);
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
    if (!last_is_current &&
        (rc = ident_match_model_residual(c, j, ki, ke, U, e, &ne, 0)) != AMB_OK)
        goto done;
    rc = ki_sens(c, j, ki, ke, U, e, ne, J, H, nf, free_ax, et, mod, jk, mr);
done:
    amb_free(e);
    amb_free(J);
    return rc;
}
