/* ident_fit.c - Method 2: all 1X vectors at once, variable projection + Levenberg-
 * Marquardt (ident_fit.h). */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "ident_ci.h"
#include "ident_fit.h"
#include "ident_noise.h"
#include "ident_sweep.h"
#include "stat_t.h"

#define NPAR 4

typedef struct ctx {
    const ident_problem *pb;
    const ident_resp *resp;
    size_t nout, nplane, ngroup;
    int *group;               /* nrun */
    double **acc;             /* nrun accelerations (NULL entries: steady) */
    int *treat;               /* nrun: IDENT_SWEEP_* (ident_sweep.h), fixed at the start */
    double complex **Q;       /* nrun, n_j * nplane * nout: the model Q U + Qc conj(U) */
    double complex **Qc;      /* nrun, as Q (ident_sweep_model_deleaked); NULL entries:
                                 zero (runs not modelled as run-ups) */
    size_t nrow;              /* complex rows over all runs */
    double complex *A;        /* column work: rows of the largest group x 2 nplane */
    double complex *d;        /* rows of the largest group */
    size_t gmax;              /* rows of the largest group */
    amb_axis *ax;             /* 2 namb */
    double theta0[NPAR];      /* scales */
    int nfev;
} ctx;

void ident_fit_result_release(ident_fit_result *r)
{
    amb_free(r->run_rms);
    amb_free(r->run_amp);
    amb_free(r->unb);
    amb_free(r->group);
    amb_free(r->run_treat);
    amb_free(r->unb_se_amp);
    amb_free(r->unb_se_ang);
    amb_free(r->unb_ci_amp);
    amb_free(r->unb_ci_ang);
    amb_free(r->unb_from);
    r->unb_se_amp = r->unb_se_ang = r->unb_ci_amp = r->unb_ci_ang = NULL;
    r->unb_from = NULL;
    r->run_treat = NULL;
    r->run_rms = r->run_amp = NULL;
    r->unb = NULL;
    r->group = NULL;
}

static void ctx_release(ctx *c)
{
    if (c->acc)
        for (size_t j = 0; j < c->pb->nrun; j++)
            amb_free(c->acc[j]);
    if (c->Q)
        for (size_t j = 0; j < c->pb->nrun; j++)
            amb_free(c->Q[j]);
    if (c->Qc)
        for (size_t j = 0; j < c->pb->nrun; j++)
            amb_free(c->Qc[j]);
    amb_free(c->acc);
    amb_free(c->Q);
    amb_free(c->Qc);
    amb_free(c->group);
    amb_free(c->treat);
    amb_free(c->A);
    amb_free(c->d);
    amb_free(c->ax);
}

/* The sweep treatment of every run, at the start values (ident_sweep.h) */
static int ctx_treat(ctx *c)
{
    double ki[2] = { c->theta0[0], c->theta0[2] }, ks[2] = { c->theta0[1], c->theta0[3] };
    for (size_t j = 0; j < c->pb->nrun; j++) {
        ident_run_axes(c->pb->desc, &c->pb->run[j], ki, ks, c->ax);
        int rc = ident_sweep_choose(c->resp, c->ax, &c->pb->run[j], c->acc[j], &c->treat[j]);
        if (rc != AMB_OK)
            return rc;
    }
    return AMB_OK;
}

static int ctx_init(ctx *c, const ident_fit_params *p, const ident_problem *pb,
                    const ident_resp *resp)
{
    memset(c, 0, sizeof *c);
    c->pb = pb;
    c->resp = resp;
    c->nout = ident_resp_nout(resp);
    c->nplane = ident_resp_nplane(resp);
    size_t nr = pb->nrun;
    c->group = amb_calloc(nr, sizeof *c->group);
    c->treat = amb_calloc(nr, sizeof *c->treat);
    c->acc = amb_calloc(nr, sizeof *c->acc);
    c->Q = amb_calloc(nr, sizeof *c->Q);
    c->Qc = amb_calloc(nr, sizeof *c->Qc);
    c->ax = amb_alloc(2 * pb->desc->namb, sizeof *c->ax);
    if (!c->group || !c->treat || !c->acc || !c->Q || !c->Qc || !c->ax)
        return AMB_ENOMEM;
    /* builds: distinct unbalance_group values, in order of appearance */
    int ids[256];
    size_t ng = 0;
    for (size_t j = 0; j < nr; j++) {
        size_t g = 0;
        while (g < ng && ids[g] != pb->run[j].unbalance_group)
            g++;
        if (g == ng) {
            if (ng == 256)
                return AMB_EINPUT;
            ids[ng++] = pb->run[j].unbalance_group;
        }
        c->group[j] = (int)g;
    }
    c->ngroup = ng;
    for (size_t g = 0; g < ng; g++) {
        size_t rows = 0;
        for (size_t j = 0; j < nr; j++)
            if (c->group[j] == (int)g)
                rows += pb->run[j].n * c->nout;
        if (rows > c->gmax)
            c->gmax = rows;
    }
    for (size_t j = 0; j < nr; j++) {
        const ident_run *r = &pb->run[j];
        c->nrow += r->n * c->nout;
        c->Q[j] = amb_alloc(r->n * c->nplane * c->nout, sizeof *c->Q[j]);
        if (!c->Q[j])
            return AMB_ENOMEM;
        if (!(p && p->no_sweep)) {
            if (!(c->acc[j] = amb_alloc(r->n, sizeof *c->acc[j])))
                return AMB_ENOMEM;
            ident_resp_accel(r->speed, r->t, r->n, 10, c->acc[j]);
        }
    }
    c->A = amb_alloc(c->gmax * 2 * c->nplane, sizeof *c->A);
    c->d = amb_alloc(c->gmax, sizeof *c->d);
    if (!c->A || !c->d)
        return AMB_ENOMEM;
    const rotor_amb *b = &pb->desc->amb[0];
    for (int a = 0; a < 2; a++) {
        c->theta0[2 * a] = p && p->ki0[a] > 0 ? p->ki0[a] : b->ki[a];
        c->theta0[2 * a + 1] = p && p->ks0[a] > 0 ? p->ks0[a] : b->ks[a];
        if (!(c->theta0[2 * a] > 0) || !(c->theta0[2 * a + 1] > 0))
            return AMB_EINPUT;
    }
    int rc = ctx_treat(c);
    for (size_t j = 0; j < nr && rc == AMB_OK; j++)
        if (c->treat[j] == IDENT_SWEEP_RUNUP &&
            !(c->Qc[j] = amb_alloc(pb->run[j].n * c->nplane * c->nout, sizeof *c->Qc[j])))
            rc = AMB_ENOMEM;
    return rc;
}

/* Real inner product Re sum conj(a) b of two complex columns */
static double rdot(const double complex *a, const double complex *b, size_t n)
{
    double s = 0;
    for (size_t k = 0; k < n; k++)
        s += creal(a[k]) * creal(b[k]) + cimag(a[k]) * cimag(b[k]);
    return s;
}

/* The least squares of the group's rows over REAL coefficients of the ncol columns of
 * c->A (the model is real-linear in U: Q U + Qc conj(U)): QR by modified Gram-Schmidt,
 * twice; d left as the residual, x the coefficients. AMB_ESINGULAR if a column is 0. */
static int project(ctx *c, size_t rows, size_t ncol, double *x)
{
    double R[256] = { 0 }, z[16];
    double complex *A = c->A;
    for (size_t p = 0; p < ncol; p++) {
        double complex *a = A + p * c->gmax;
        for (int pass = 0; pass < 2; pass++)
            for (size_t q = 0; q < p; q++) {
                const double complex *b = A + q * c->gmax;
                double sc = rdot(b, a, rows);
                for (size_t k = 0; k < rows; k++)
                    a[k] -= sc * b[k];
                R[q * ncol + p] += sc;
            }
        double nn = sqrt(rdot(a, a, rows));
        if (!(nn > 0))
            return AMB_ESINGULAR;
        for (size_t k = 0; k < rows; k++)
            a[k] /= nn;
        R[p * ncol + p] = nn;
    }
    for (size_t p = 0; p < ncol; p++) {   /* z = Q^T d, residual d - Q z */
        const double complex *b = A + p * c->gmax;
        z[p] = rdot(b, c->d, rows);
        for (size_t k = 0; k < rows; k++)
            c->d[k] -= z[p] * b[k];
    }
    for (size_t p = ncol; p-- > 0;) {     /* R x = z */
        double sc = z[p];
        for (size_t q = p + 1; q < ncol; q++)
            sc -= R[p * ncol + q] * x[q];
        x[p] = sc / R[p * ncol + p];
    }
    return AMB_OK;
}

/* Residual at scaled parameters x (theta = x .* theta0): r (2 nrow reals, run order,
 * rows i, c; re, im), U (ngroup x nplane) if not NULL. U enters real-linearly
 * (Q U + Qc conj(U)): per plane the columns of Re U, Q + Qc, and of Im U, i (Q - Qc). */
static int residual(ctx *c, const double *x, double *r, double complex *U)
{
    const ident_problem *pb = c->pb;
    double ki[2] = { x[0] * c->theta0[0], x[2] * c->theta0[2] };
    double ks[2] = { x[1] * c->theta0[1], x[3] * c->theta0[3] };
    int rc;
    if (!(ki[0] > 0 && ki[1] > 0))
        return AMB_ESINGULAR;
    for (size_t j = 0; j < pb->nrun; j++) {
        const ident_run *run = &pb->run[j];
        ident_run_axes(pb->desc, run, ki, ks, c->ax);
        rc = c->Qc[j] ? ident_sweep_model_deleaked(c->resp, c->ax, run, c->acc[j], c->treat[j],
                                                   c->Q[j], c->Qc[j])
                      : ident_sweep_model(c->resp, c->ax, run, c->acc[j], c->treat[j], c->Q[j]);
        if (rc != AMB_OK)
            return rc;
    }
    c->nfev++;
    size_t np = c->nplane, no = c->nout;
    for (size_t g = 0; g < c->ngroup; g++) {
        size_t rows = 0;
        for (size_t j = 0; j < pb->nrun; j++) {
            if (c->group[j] != (int)g)
                continue;
            const ident_run *run = &pb->run[j];
            for (size_t i = 0; i < run->n; i++)
                for (size_t o = 0; o < no; o++, rows++) {
                    c->d[rows] = run->X[i * no + o];
                    for (size_t p = 0; p < np; p++) {
                        size_t k = (i * np + p) * no + o;
                        double complex q = c->Q[j][k], qc = c->Qc[j] ? c->Qc[j][k] : 0;
                        c->A[2 * p * c->gmax + rows] = q + qc;
                        c->A[(2 * p + 1) * c->gmax + rows] = I * (q - qc);
                    }
                }
        }
        double xu[16];
        if ((rc = project(c, rows, 2 * np, xu)) != AMB_OK)
            return rc;
        if (U)
            for (size_t p = 0; p < np; p++)
                U[g * np + p] = xu[2 * p] + I * xu[2 * p + 1];
        /* scatter back in run order */
        size_t k = 0, off = 0;
        for (size_t j = 0; j < pb->nrun; j++) {
            size_t nj = pb->run[j].n * no;
            if (c->group[j] == (int)g)
                for (size_t m = 0; m < nj; m++, k++) {
                    r[2 * (off + m)] = creal(c->d[k]);
                    r[2 * (off + m) + 1] = cimag(c->d[k]);
                }
            off += nj;
        }
    }
    return AMB_OK;
}

static double sumsq(const double *v, size_t n)
{
    double s = 0;
    for (size_t i = 0; i < n; i++)
        s += v[i] * v[i];
    return s;
}

/* per-run statistics and the noise level into res */
static int fill_stats(ctx *c, const double *r, ident_fit_result *res)
{
    const ident_problem *pb = c->pb;
    res->nrun = pb->nrun;
    res->ngroup = c->ngroup;
    res->nplane = c->nplane;
    res->run_rms = amb_alloc(pb->nrun, sizeof *res->run_rms);
    res->run_amp = amb_alloc(pb->nrun, sizeof *res->run_amp);
    res->group = amb_alloc(pb->nrun, sizeof *res->group);
    res->run_treat = amb_alloc(pb->nrun, sizeof *res->run_treat);
    if (!res->run_rms || !res->run_amp || !res->group || !res->run_treat)
        return AMB_ENOMEM;
    size_t off = 0;
    for (size_t j = 0; j < pb->nrun; j++) {
        const ident_run *run = &pb->run[j];
        size_t nj = run->n * c->nout;
        res->run_rms[j] = sqrt(sumsq(r + 2 * off, 2 * nj) / (2.0 * nj));
        double a = 0;
        for (size_t m = 0; m < nj; m++)
            a += creal(run->X[m]) * creal(run->X[m]) + cimag(run->X[m]) * cimag(run->X[m]);
        res->run_amp[j] = sqrt(a / (2.0 * nj));
        res->group[j] = c->group[j];
        res->run_treat[j] = c->treat[j];
        off += nj;
    }
    res->noise = ident_noise_runs(pb->run, pb->nrun, c->nout, NULL, &res->noise_order);
    return AMB_OK;
}

int ident_fit_eval(const ident_fit_params *p, const ident_problem *pb,
                   const ident_resp *resp, const double ki[2], const double ks[2],
                   ident_fit_result *res)
{
    ctx c;
    double *r = NULL;
    memset(res, 0, sizeof *res);
    if (!pb->nrun)
        return AMB_EINPUT;
    int rc = ctx_init(&c, p, pb, resp);
    if (rc != AMB_OK)
        goto done;
    rc = AMB_ENOMEM;
    r = amb_alloc(2 * c.nrow, sizeof *r);
    res->unb = amb_alloc(c.ngroup * c.nplane, sizeof *res->unb);
    if (!r || !res->unb)
        goto done;
    double x[NPAR] = { ki[0] / c.theta0[0], ks[0] / c.theta0[1], ki[1] / c.theta0[2],
                       ks[1] / c.theta0[3] };
    if ((rc = residual(&c, x, r, res->unb)) != AMB_OK)
        goto done;
    for (int a = 0; a < 2; a++) {
        res->ki[a] = ki[a];
        res->ks[a] = ks[a];
        res->se_ki[a] = res->se_ks[a] = NAN;
    }
    res->nres = 2 * c.nrow;
    res->dof = (long)res->nres - 2 * (long)(c.nplane * c.ngroup);
    res->cost = 0.5 * sumsq(r, res->nres);
    res->sigma = sqrt(2 * res->cost / (double)res->dof);
    rc = fill_stats(&c, r, res);
done:
    amb_free(r);
    ctx_release(&c);
    if (rc != AMB_OK)
        ident_fit_result_release(res);
    return rc;
}

/* Solve the 4 x 4 system (H + lambda diag H) dx = -g; returns 0 on success. */
static int damped_step(const double *H, const double *g, double lambda, double *dx)
{
    double A[NPAR * NPAR], b[NPAR];
    lapack_int piv[NPAR];
    memcpy(A, H, sizeof A);
    for (int k = 0; k < NPAR; k++) {
        A[k * NPAR + k] += lambda * H[k * NPAR + k];
        b[k] = -g[k];
    }
    if (LAPACKE_dgesv(LAPACK_COL_MAJOR, NPAR, 1, A, NPAR, piv, b, NPAR) != 0)
        return -1;
    memcpy(dx, b, sizeof b);
    return 0;
}

/* H = J^T J and (g not NULL) g = J^T r */
static void normal(const double *J, const double *r, size_t N, double *H, double *g)
{
    for (int a = 0; a < NPAR; a++) {
        if (g) {
            g[a] = 0;
            for (size_t m = 0; m < N; m++)
                g[a] += J[a * N + m] * r[m];
        }
        for (int b = 0; b <= a; b++) {
            double s = 0;
            for (size_t m = 0; m < N; m++)
                s += J[a * N + m] * J[b * N + m];
            H[a * NPAR + b] = H[b * NPAR + a] = s;
        }
    }
}

/* The model A(theta) U at the last residual's theta (c->Q), in r's layout, into out */
static void predict(const ctx *c, const double complex *U, double *out)
{
    size_t np = c->nplane, no = c->nout, off = 0;
    for (size_t j = 0; j < c->pb->nrun; j++) {
        const double complex *Q = c->Q[j], *Qc = c->Qc[j], *u = U + (size_t)c->group[j] * np;
        for (size_t i = 0; i < c->pb->run[j].n; i++)
            for (size_t o = 0; o < no; o++, off++) {
                double complex s = 0;
                for (size_t p = 0; p < np; p++) {
                    size_t k = (i * np + p) * no + o;
                    s += Q[k] * u[p] + (Qc ? Qc[k] * conj(u[p]) : 0);
                }
                out[2 * off] = creal(s);
                out[2 * off + 1] = cimag(s);
            }
    }
}

/* Forward-difference Jacobian of the projected residual at x (r = residual there; rt
 * work of N): J column k at J + k N. With U (the solution's unbalance) and m0 = A U at
 * x, also JU, the unprojected residual's d - A(theta) U derivative with U held. */
static int jacobian(ctx *c, const double *x, const double *r, double *rt, double *J,
                    size_t N, const double complex *U, const double *m0, double *JU)
{
    for (int k = 0; k < NPAR; k++) {
        double xt[NPAR];
        memcpy(xt, x, sizeof xt);
        double h = 1e-6 * fmax(fabs(x[k]), 1.0);
        xt[k] += h;
        int rc = residual(c, xt, rt, NULL);
        if (rc != AMB_OK)
            return rc;
        for (size_t m = 0; m < N; m++)
            J[k * N + m] = (rt[m] - r[m]) / h;
        if (JU) {
            double *col = JU + (size_t)k * N;
            predict(c, U, col);
            for (size_t m = 0; m < N; m++)
                col[m] = -(col[m] - m0[m]) / h;
        }
    }
    return AMB_OK;
}

/* The unbalance columns of the full Jacobian (d - A U in Re U, Im U of every build and
 * plane) after JU's 4, from c->Q at the solution: Jf N x (4 + 2 P G) */
static void unb_columns(const ctx *c, double *Jf, size_t N)
{
    size_t np = c->nplane, no = c->nout, nu = c->ngroup * np;
    memset(Jf + NPAR * N, 0, 2 * nu * N * sizeof *Jf);
    size_t off = 0;
    for (size_t j = 0; j < c->pb->nrun; j++) {
        const double complex *Q = c->Q[j], *Qc = c->Qc[j];
        for (size_t i = 0; i < c->pb->run[j].n; i++)
            for (size_t o = 0; o < no; o++, off++)
                for (size_t p = 0; p < np; p++) {
                    size_t e = (i * np + p) * no + o;
                    double complex q = Q[e], qc = Qc ? Qc[e] : 0;
                    double complex a = q + qc, b = I * (q - qc);   /* d/d Re U, d/d Im U */
                    size_t k = (size_t)c->group[j] * np + p;
                    double *re = Jf + (NPAR + 2 * k) * N, *im = re + N;
                    re[2 * off] = -creal(a);
                    re[2 * off + 1] = -cimag(a);
                    im[2 * off] = -creal(b);
                    im[2 * off + 1] = -cimag(b);
                }
    }
}

/* At the solution x: residual, unbalance, projected Jacobian (into J, H = J^T J) and
 * the unbalance's intervals; rt work of N. 0 on success. */
static int at_solution(ctx *c, const double *x, double *r, double *rt, double *J, size_t N,
                       double *H, ident_fit_result *res)
{
    size_t nu = c->ngroup * c->nplane;
    double *Jf = amb_alloc(N * (NPAR + 2 * nu), sizeof *Jf);
    res->unb_se_amp = amb_alloc(nu, sizeof *res->unb_se_amp);
    res->unb_se_ang = amb_alloc(nu, sizeof *res->unb_se_ang);
    res->unb_ci_amp = amb_alloc(2 * nu, sizeof *res->unb_ci_amp);
    res->unb_ci_ang = amb_alloc(2 * nu, sizeof *res->unb_ci_ang);
    res->unb_from = amb_alloc(2 * nu, sizeof *res->unb_from);
    int rc = AMB_ENOMEM;
    if (!Jf || !res->unb_se_amp || !res->unb_se_ang || !res->unb_ci_amp || !res->unb_ci_ang ||
        !res->unb_from)
        goto done;
    if ((rc = residual(c, x, r, res->unb)) != AMB_OK)
        goto done;
    predict(c, res->unb, rt);
    memcpy(Jf + NPAR * N, rt, N * sizeof *Jf);          /* m0, kept past the Jacobian */
    if ((rc = jacobian(c, x, r, rt, J, N, res->unb, Jf + NPAR * N, Jf)) != AMB_OK)
        goto done;
    if ((rc = residual(c, x, r, res->unb)) != AMB_OK)   /* c->Q back at the solution */
        goto done;
    unb_columns(c, Jf, N);
    normal(J, r, N, H, NULL);
    res->nres = N;
    res->dof = (long)N - NPAR - 2 * (long)nu;
    res->cost = 0.5 * sumsq(r, N);
    res->sigma = sqrt(2 * res->cost / (double)res->dof);
    if ((rc = fill_stats(c, r, res)) != AMB_OK)
        goto done;
    for (int a = 0; a < 2; a++) {
        res->ki[a] = x[2 * a] * c->theta0[2 * a];
        res->ks[a] = x[2 * a + 1] * c->theta0[2 * a + 1];
    }
    /* covariance and intervals of ki, ks, then of the unbalance (ident_ci.h) */
    rc = ident_ci_fill(res, H, J, r, N, c->theta0, c->pb) != 0 ? AMB_WCOND : AMB_OK;
    ident_ci_unbalance(res, Jf, r, N, c->pb);
done:
    amb_free(Jf);
    return rc;
}

int ident_fit_solve(const ident_fit_params *p, const ident_problem *pb,
                    const ident_resp *resp, ident_fit_result *res)
{
    ctx c;
    double *r = NULL, *rt = NULL, *J = NULL;
    memset(res, 0, sizeof *res);
    if (!pb->nrun)
        return AMB_EINPUT;
    int rc = ctx_init(&c, p, pb, resp);
    if (rc != AMB_OK)
        goto done;
    const double xtol = p && p->xtol > 0 ? p->xtol : 1e-8;
    const double gtol = p && p->gtol > 0 ? p->gtol : 1e-8;
    const double ftol = p && p->ftol > 0 ? p->ftol : 1e-12;
    const int max_iter = p && p->max_iter > 0 ? p->max_iter : 50;
    size_t N = 2 * c.nrow;
    res->level = p && p->level > 0 && p->level < 1 ? p->level : 0.95;
    if (N <= NPAR + 2 * c.nplane * c.ngroup) {
        rc = AMB_EINPUT;
        goto done;
    }
    rc = AMB_ENOMEM;
    r = amb_alloc(N, sizeof *r);
    rt = amb_alloc(N, sizeof *rt);
    J = amb_alloc(N * NPAR, sizeof *J);
    res->unb = amb_alloc(c.ngroup * c.nplane, sizeof *res->unb);
    if (!r || !rt || !J || !res->unb)
        goto done;
    double x[NPAR] = { 1, 1, 1, 1 }, xt[NPAR], H[NPAR * NPAR], g[NPAR], dx[NPAR];
    if ((rc = residual(&c, x, r, NULL)) != AMB_OK)
        goto done;
    double cost = 0.5 * sumsq(r, N);
    res->cost0 = cost;
    double lambda = 1e-3, nu = 2.0;
    int stop = IDENT_FIT_MAXITER, it;
    for (it = 0; it < max_iter; it++) {
        if ((rc = jacobian(&c, x, r, rt, J, N, NULL, NULL, NULL)) != AMB_OK)
            goto done;
        double gmax = 0, rn = sqrt(2 * cost);
        normal(J, r, N, H, g);
        for (int a = 0; a < NPAR; a++) {
            double jn = sqrt(H[a * NPAR + a]);
            if (jn > 0 && rn > 0)
                gmax = fmax(gmax, fabs(g[a]) / (jn * rn));
        }
        if (gmax <= gtol) {
            stop = IDENT_FIT_GTOL;
            break;
        }
        int accepted = 0, done_step = 0;
        for (int tries = 0; tries < 30 && !accepted; tries++) {
            if (damped_step(H, g, lambda, dx) != 0) {
                lambda *= nu;
                nu *= 2;
                continue;
            }
            for (int k = 0; k < NPAR; k++)
                xt[k] = x[k] + dx[k];
            int rr = residual(&c, xt, rt, NULL);
            double ct = rr == AMB_OK ? 0.5 * sumsq(rt, N) : INFINITY;
            if (rr != AMB_OK && rr != AMB_ESINGULAR) {
                rc = rr;
                goto done;
            }
            /* gain ratio: actual / predicted decrease (Nielsen 1999) */
            double pred = 0;
            for (int a = 0; a < NPAR; a++) {
                double hd = 0;
                for (int b = 0; b < NPAR; b++)
                    hd += H[a * NPAR + b] * dx[b];
                pred -= g[a] * dx[a] + 0.5 * hd * dx[a];
            }
            double rho = pred > 0 ? (cost - ct) / pred : -1;
            if (ct < cost && rho > 0) {
                double dxn = 0, xn = 0;
                for (int k = 0; k < NPAR; k++) {
                    dxn += dx[k] * dx[k];
                    xn += x[k] * x[k];
                }
                double rel = (cost - ct) / cost;
                memcpy(x, xt, sizeof x);
                memcpy(r, rt, N * sizeof *r);
                cost = ct;
                double f = 2 * rho - 1;
                lambda *= fmax(1.0 / 3.0, 1 - f * f * f);
                nu = 2;
                accepted = 1;
                if (sqrt(dxn) <= xtol * (sqrt(xn) + xtol)) {
                    stop = IDENT_FIT_XTOL;
                    done_step = 1;
                } else if (rel <= ftol) {
                    stop = IDENT_FIT_FTOL;
                    done_step = 1;
                }
            } else {
                lambda *= nu;
                nu *= 2;
            }
        }
        if (!accepted) {
            stop = IDENT_FIT_XTOL;   /* no decrease possible: at the floor of rounding */
            it++;
            break;
        }
        if (done_step) {
            it++;
            break;
        }
    }
    res->iter = it;
    res->stop = stop;
    int wcond = stop == IDENT_FIT_MAXITER;
    if ((rc = at_solution(&c, x, r, rt, J, N, H, res)) < 0)
        goto done;
    if (rc == AMB_WCOND)
        wcond = 1;
    res->nfev = c.nfev;
    rc = wcond ? AMB_WCOND : AMB_OK;
done:
    amb_free(r);
    amb_free(rt);
    amb_free(J);
    ctx_release(&c);
    if (rc < 0)
        ident_fit_result_release(res);
    return rc;
}
