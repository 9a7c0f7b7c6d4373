/* unbalance_resp.c - 1X unbalance response with the PID bearings, tables with Woodbury
 * updates for per-axis parameter changes, and the response peak (unbalance_resp.h). */
#include "unbalance_resp.h"

#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "amb_base.h"
#include "fe_dense.h"
#include "fe_reduce.h"
#include "unbalance_dot.h"
#include "unbalance_par.h"
#include "unbalance_sparse.h"

struct unbalance_resp {
    const fe_model *m;
    const rotor_desc *desc;
    const fe_damping *dmp;
    size_t n;               /* DOFs */
    size_t nsta;            /* sensor stations */
    size_t naxis;           /* J = 2 namb */
    size_t nl;              /* unbalance nodes of tables */
    size_t *sta_node;       /* nsta */
    size_t *unb_node;       /* nl */
    size_t *brg_node;       /* naxis */
    size_t *sen_node;       /* naxis */
    double (*u)[2];         /* naxis axis directions */
    amb_axis *ax0;          /* naxis, the description's */
    double beta;            /* r-axis angle of the first bearing, rad */
    int solver;             /* 1 dense full, 2 sparse UMFPACK, 3 modal */
    int sparse;             /* solver == 2 */
    size_t nthread;         /* sparse path: workers of an evaluation (unbalance_par.h) */
    size_t rd;              /* damping columns of the sparse path (0 otherwise) */
    /* dense and modal paths: a second-order model in nc coordinates */
    fe_dense *fd;
    size_t nc;
    double *sta_rows;       /* 2 nsta x nc: x, y of each station */
    double *sen_rows;       /* naxis x nc */
    double *brg_rows;       /* naxis x nc (also the bearing force inputs) */
    double *unb_rows;       /* 2 nl x nc: x, y of each table unbalance node */
    unbalance_sparse *sp;   /* sparse path: pattern, values, ordering (KLU or UMFPACK) */
};

struct unbalance_resp_work {
    const unbalance_resp *p;
    size_t ncolmax;
    double complex *Y;      /* n x ncolmax solutions */
    double complex *Z;      /* dense: n x n */
    lapack_int *ipiv;
    unbalance_sparse_work *sw;             /* sparse */
    double complex *RY, *VY;               /* readouts of the last solve */
    double complex *F;                     /* n */
};

struct unbalance_resp_table {
    const unbalance_resp *p;
    size_t nw, ncol, nv;
    double *omega;          /* nw */
    amb_axis *axb;          /* naxis, the base parameters of the table */
    double complex *RY;     /* nw x (2 nsta x ncol) */
    double complex *VY;     /* nw x (nv x ncol) */
};

/* ---------------------------------------------------------------- plan */

int unbalance_resp_create(const fe_model *m, const fe_damping *dmp,
                          const unbalance_resp_opts *o, unbalance_resp **out, amb_diag *diag)
{
    const rotor_desc *d = m->desc;
    int rc = AMB_ENOMEM;
    *out = NULL;
    if (d->nsensor == 0)
        return amb_diag_set(diag, 0, 0, "the rotor has no sensor station; expected at least "
                            "one to give the response at");
    if (d->namb > 8)
        return amb_diag_set(diag, 0, 0, "%zu bearings; expected at most 8", d->namb);
    unbalance_resp *r = amb_calloc(1, sizeof *r);
    if (!r)
        return AMB_ENOMEM;
    r->m = m;
    r->desc = d;
    r->n = m->ndof;
    r->nsta = d->nsensor;
    r->naxis = 2 * d->namb;
    r->beta = d->namb ? d->amb[0].axis_angle : M_PI / 4;
    r->nl = o && o->nnodes ? o->nnodes : d->ndisk;
    r->sta_node = amb_alloc(r->nsta, sizeof *r->sta_node);
    r->unb_node = amb_alloc(r->nl + 1, sizeof *r->unb_node);
    r->brg_node = amb_alloc(r->naxis + 1, sizeof *r->brg_node);
    r->sen_node = amb_alloc(r->naxis + 1, sizeof *r->sen_node);
    r->u = amb_alloc(r->naxis + 1, sizeof *r->u);
    r->ax0 = amb_alloc(r->naxis + 1, sizeof *r->ax0);
    if (!r->sta_node || !r->unb_node || !r->brg_node || !r->sen_node || !r->u || !r->ax0)
        goto done;
    for (size_t s = 0; s < r->nsta; s++)
        r->sta_node[s] = d->sensor[s].node;
    for (size_t k = 0; k < r->nl; k++) {
        r->unb_node[k] = o && o->nnodes ? o->nodes[k] : d->disk[k].node;
        if (r->unb_node[k] >= m->nnode) {
            rc = amb_diag_set(diag, 0, 0, "unbalance node %zu; expected 1..%zu",
                              r->unb_node[k] + 1, m->nnode);
            goto done;
        }
    }
    amb_model_axes(d, r->ax0);
    for (size_t j = 0; j < r->naxis; j++) {
        const rotor_amb *b = &d->amb[j / 2];
        r->brg_node[j] = b->node;
        r->sen_node[j] = b->sensor_node;
        amb_model_axis_dir(b->axis_angle, (int)(j % 2), r->u[j]);
    }
    int solver = o ? o->solver : 0;
    if (solver < 0 || solver > 3) {
        rc = amb_diag_set(diag, 0, 0, "solver %d; expected 0 (automatic), 1, 2 or 3", solver);
        goto done;
    }
    if (solver == 0)
        solver = r->n <= UNBALANCE_RESP_DENSE_MAX ? 1 : 3;
    r->solver = solver;
    r->sparse = solver == 2;
    r->nthread = o ? o->nthread : 0;
    r->dmp = dmp;
    if (!r->sparse) {
        if (solver == 1) {
            rc = fe_dense_full(m, dmp, &r->fd);
        } else {
            size_t nm = o && o->nmode ? o->nmode : 40;
            if (nm >= r->n)
                nm = r->n - 1;
            rc = fe_reduce_create(m, dmp, nm, 0.0, &r->fd);
        }
        if (rc != AMB_OK)
            goto done;
        rc = AMB_ENOMEM;
        size_t nc = r->nc = r->fd->n;
        r->sta_rows = amb_alloc(2 * r->nsta * nc, sizeof *r->sta_rows);
        r->sen_rows = amb_alloc(r->naxis * nc + 1, sizeof *r->sen_rows);
        r->brg_rows = amb_alloc(r->naxis * nc + 1, sizeof *r->brg_rows);
        r->unb_rows = amb_alloc(2 * r->nl * nc + 1, sizeof *r->unb_rows);
        if (!r->sta_rows || !r->sen_rows || !r->brg_rows || !r->unb_rows)
            goto done;
        static const double ux[2] = { 1, 0 }, uy[2] = { 0, 1 };
        for (size_t q = 0; q < r->nsta; q++) {
            fe_dense_node_dir(r->fd, r->sta_node[q], ux, r->sta_rows + (2 * q) * nc);
            fe_dense_node_dir(r->fd, r->sta_node[q], uy, r->sta_rows + (2 * q + 1) * nc);
        }
        for (size_t q = 0; q < r->nl; q++) {
            fe_dense_node_dir(r->fd, r->unb_node[q], ux, r->unb_rows + (2 * q) * nc);
            fe_dense_node_dir(r->fd, r->unb_node[q], uy, r->unb_rows + (2 * q + 1) * nc);
        }
        for (size_t j = 0; j < r->naxis; j++) {
            fe_dense_node_dir(r->fd, r->sen_node[j], r->u[j], r->sen_rows + j * nc);
            fe_dense_node_dir(r->fd, r->brg_node[j], r->u[j], r->brg_rows + j * nc);
        }
    } else {
        size_t nd = o && o->ndamp ? o->ndamp : 16;
        r->rd = dmp ? (dmp->nmode < nd ? dmp->nmode : nd) : 0;
        rc = unbalance_sparse_create(m, r->naxis, r->brg_node, r->sen_node,
                                     (const double (*)[2])r->u, r->ax0,
                                     o ? o->sparse_umfpack : 0, &r->sp);
        if (rc != AMB_OK)
            goto done;
    }
    rc = AMB_OK;
done:
    if (rc != AMB_OK)
        r = unbalance_resp_free(r);
    *out = r;
    return rc;
}

unbalance_resp *unbalance_resp_free(unbalance_resp *r)
{
    if (r) {
        amb_free(r->sta_node);
        amb_free(r->unb_node);
        amb_free(r->brg_node);
        amb_free(r->sen_node);
        amb_free(r->u);
        amb_free(r->ax0);
        fe_dense_free(r->fd);
        amb_free(r->sta_rows);
        amb_free(r->sen_rows);
        amb_free(r->brg_rows);
        amb_free(r->unb_rows);
        unbalance_sparse_free(r->sp);
        amb_free(r);
    }
    return NULL;
}

size_t unbalance_resp_nstation(const unbalance_resp *p)
{
    return p->nsta;
}

int unbalance_resp_is_sparse(const unbalance_resp *p)
{
    return p->sparse;
}

int unbalance_resp_solver(const unbalance_resp *p)
{
    return p->solver;
}

/* ---------------------------------------------------------------- work */

int unbalance_resp_work_create(const unbalance_resp *p, unbalance_resp_work **out)
{
    unbalance_resp_work *w = amb_calloc(1, sizeof *w);
    *out = NULL;
    if (!w)
        return AMB_ENOMEM;
    size_t n = p->sparse ? p->n : p->nc;
    w->p = p;
    w->ncolmax = 2 * p->nl + p->naxis + p->rd + 1;
    size_t nv = 2 * p->naxis + p->rd;
    w->Y = amb_alloc(n * w->ncolmax, sizeof *w->Y);
    w->F = amb_alloc(n, sizeof *w->F);
    w->RY = amb_alloc(2 * p->nsta * w->ncolmax, sizeof *w->RY);
    w->VY = amb_alloc((nv + 1) * w->ncolmax, sizeof *w->VY);
    int ok = w->Y && w->F && w->RY && w->VY;
    if (!p->sparse) {
        w->Z = amb_alloc(n * n, sizeof *w->Z);
        w->ipiv = amb_alloc(n, sizeof *w->ipiv);
        ok = ok && w->Z && w->ipiv;
    } else {
        ok = ok && unbalance_sparse_work_create(p->sp, &w->sw) == AMB_OK;
    }
    if (!ok) {
        unbalance_resp_work_free(w);
        return AMB_ENOMEM;
    }
    *out = w;
    return AMB_OK;
}

unbalance_resp_work *unbalance_resp_work_free(unbalance_resp_work *w)
{
    if (w) {
        amb_free(w->Y);
        amb_free(w->F);
        amb_free(w->RY);
        amb_free(w->VY);
        amb_free(w->Z);
        amb_free(w->ipiv);
        unbalance_sparse_work_free(w->sw);
        amb_free(w);
    }
    return NULL;
}

/* ---------------------------------------------------------------- solves */

static int check_axes(const unbalance_resp *p, const amb_axis *ax)
{
    amb_ctrl_ss ss;
    for (size_t j = 0; j < p->naxis; j++)
        if (!isfinite(ax[j].ki) || !isfinite(ax[j].ks) || amb_model_ctrl_ss(&ax[j], &ss) != AMB_OK)
            return AMB_EINPUT;
    return AMB_OK;
}

/* The force of the unbalances u (nu) per unit speed^2: physical DOFs (sparse) or model
 * coordinates (dense, modal): sum m e e^{i alpha} (e_x - i e_y) at each node. */
static void unbalance_force(const unbalance_resp *p, const rotor_unbalance *u, size_t nu,
                            double complex *F)
{
    size_t n = p->sparse ? p->n : p->nc;
    for (size_t r = 0; r < n; r++)
        F[r] = 0;
    for (size_t k = 0; k < nu; k++) {
        double complex W = u[k].m * u[k].e * cexp(I * u[k].alpha);
        if (p->sparse) {
            F[4 * u[k].node] += W;
            F[4 * u[k].node + 1] += -I * W;
        } else if (!p->fd->T) {
            F[4 * u[k].node] += W;
            F[4 * u[k].node + 1] += -I * W;
        } else {
            const double *T = p->fd->T;
            size_t nd = p->fd->ndof, dx = 4 * u[k].node;
            for (size_t c = 0; c < n; c++)
                F[c] += W * (T[c * nd + dx] - I * T[c * nd + dx + 1]);
        }
    }
}

/* Dense or modal path: Z(w; ax) Y = columns in the model's coordinates. */
static int solve_dense(const unbalance_resp *p, unbalance_resp_work *w, double om,
                       const amb_axis *ax, size_t ncol)
{
    const fe_dense *d = p->fd;
    size_t n = p->nc;
    double complex *Z = w->Z;
    for (size_t k = 0; k < n * n; k++)
        Z[k] = d->K[k] - om * om * d->M[k] + I * om * (d->C[k] + om * d->G[k]);
    for (size_t j = 0; j < p->naxis; j++) {
        double complex al = ax[j].ki * amb_model_ctrl(&ax[j], I * om), be = -ax[j].ks;
        const double *bj = p->brg_rows + j * n, *sj = p->sen_rows + j * n;
        for (size_t c = 0; c < n; c++) {
            double complex v = al * sj[c] + be * bj[c];
            if (v == 0)
                continue;
            for (size_t r = 0; r < n; r++)
                Z[c * n + r] += bj[r] * v;
        }
    }
    lapack_int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)n, (lapack_int)ncol,
                                    (lapack_complex_double *)Z, (lapack_int)n, w->ipiv,
                                    (lapack_complex_double *)w->Y, (lapack_int)n);
    return info == 0 ? AMB_OK : info < 0 ? AMB_EINTERNAL : AMB_ESINGULAR;
}

/* Columns of the right-hand side, in order: the force columns (u given: one column, the
 * unbalances' force per unit speed^2; u NULL: unit x and y forces at each table node),
 * the bearing force directions (with_amb), the damping vectors psi (sparse path).
 * Solves Z(w; ax) Y = columns and reads out RY (2 nsta x ncol) and VY (nv x ncol, rows
 * [s_j; b_j] if with_amb, then psi^T).  *ncol_out, *nf_out: columns, force columns. */
static int solve(const unbalance_resp *p, unbalance_resp_work *w, double om, const amb_axis *ax,
                 const rotor_unbalance *u, size_t nu, int with_amb, size_t *ncol_out)
{
    size_t n = p->sparse ? p->n : p->nc, nf = u ? 1 : 2 * p->nl, na = with_amb ? p->naxis : 0;
    size_t ncol = nf + na + p->rd;
    double complex *Y = w->Y;
    memset(Y, 0, n * ncol * sizeof *Y);
    if (u)
        unbalance_force(p, u, nu, Y);
    for (size_t k = 0; k < p->nl && !u; k++)
        for (int c = 0; c < 2; c++) {
            if (p->sparse)
                Y[(2 * k + (size_t)c) * n + 4 * p->unb_node[k] + (size_t)c] = 1.0;
            else
                for (size_t r = 0; r < n; r++)
                    Y[(2 * k + (size_t)c) * n + r] = p->unb_rows[(2 * k + (size_t)c) * n + r];
        }
    for (size_t j = 0; j < na; j++) {
        if (p->sparse) {
            Y[(nf + j) * n + 4 * p->brg_node[j]] = p->u[j][0];
            Y[(nf + j) * n + 4 * p->brg_node[j] + 1] = p->u[j][1];
        } else {
            for (size_t r = 0; r < n; r++)
                Y[(nf + j) * n + r] = p->brg_rows[j * n + r];
        }
    }
    for (size_t k = 0; k < p->rd; k++)
        for (size_t r = 0; r < n; r++)
            Y[(nf + na + k) * n + r] = p->dmp->psi[k * n + r];
    int rc = p->sparse ? unbalance_sparse_solve(p->sp, w->sw, om, ax, Y, ncol)
                       : solve_dense(p, w, om, ax, ncol);
    if (rc != AMB_OK)
        return rc;
    /* readouts */
    size_t nr = 2 * p->nsta, nv = 2 * na + p->rd;
    for (size_t c = 0; c < ncol; c++) {
        const double complex *y = Y + c * n;
        if (p->sparse) {
            for (size_t s = 0; s < p->nsta; s++) {
                w->RY[c * nr + 2 * s] = y[4 * p->sta_node[s]];
                w->RY[c * nr + 2 * s + 1] = y[4 * p->sta_node[s] + 1];
            }
            for (size_t j = 0; j < na; j++) {
                size_t ds = 4 * p->sen_node[j], db = 4 * p->brg_node[j];
                w->VY[c * nv + j] = p->u[j][0] * y[ds] + p->u[j][1] * y[ds + 1];
                w->VY[c * nv + na + j] = p->u[j][0] * y[db] + p->u[j][1] * y[db + 1];
            }
            if (p->rd)
                unbalance_dot_rows(p->dmp->psi, p->rd, n, y, w->VY + c * nv + 2 * na);
        } else {
            for (size_t q = 0; q < nr; q++) {
                const double *row = p->sta_rows + q * n;
                double complex s = 0;
                for (size_t r = 0; r < n; r++)
                    s += row[r] * y[r];
                w->RY[c * nr + q] = s;
            }
            for (size_t j = 0; j < na; j++) {
                const double *sr = p->sen_rows + j * n, *br = p->brg_rows + j * n;
                double complex s1 = 0, s2 = 0;
                for (size_t r = 0; r < n; r++) {
                    s1 += sr[r] * y[r];
                    s2 += br[r] * y[r];
                }
                w->VY[c * nv + j] = s1;
                w->VY[c * nv + na + j] = s2;
            }
        }
    }
    *ncol_out = ncol;
    return AMB_OK;
}

/* X (2 nsta) from readouts: Woodbury update for the low-rank terms (bearing parameter
 * changes ax - axb when with_amb, damping psi diag(i w c) psi^T on the sparse path):
 *     X = R Y_F f - R Y_U (I + D V Y_U)^-1 D V Y_F f,
 * f (nf) the coefficients of the force columns. */
static int apply(const unbalance_resp *p, const double complex *RY, const double complex *VY,
                 size_t nf, int with_amb, double om, const amb_axis *ax, const amb_axis *axb,
                 const double complex *f, double complex *X)
{
    size_t na = with_amb ? p->naxis : 0, r = na + p->rd, nv = 2 * na + p->rd;
    size_t nr = 2 * p->nsta;
    for (size_t i = 0; i < nr; i++) {
        double complex s = 0;
        for (size_t k = 0; k < nf; k++)
            s += RY[k * nr + i] * f[k];
        X[i] = s;
    }
    if (r == 0)
        return AMB_OK;
    /* D (r x nv) as its non-zeros: row j (< na): dal_j at col j, dbe_j at col na + j;
     * row na + k: i w c_k at col 2 na + k. */
    double complex dal[2 * 8], dbe[2 * 8];
    double complex cap_stack[64], rhs_stack[8];
    double complex *cap = r <= 8 ? cap_stack : amb_alloc(r * r, sizeof *cap);
    double complex *rhs = r <= 8 ? rhs_stack : amb_alloc(r, sizeof *rhs);
    lapack_int ipiv_stack[8], *ipiv = r <= 8 ? ipiv_stack : amb_alloc(r, sizeof *ipiv);
    int rc = AMB_ENOMEM;
    if (!cap || !rhs || !ipiv)
        goto done;
    for (size_t j = 0; j < na; j++) {
        dal[j] = ax[j].ki * amb_model_ctrl(&ax[j], I * om) -
                 axb[j].ki * amb_model_ctrl(&axb[j], I * om);
        dbe[j] = -(ax[j].ks - axb[j].ks);
    }
    /* vf = V Y_F f */
    for (size_t a = 0; a < r; a++) {
        /* row a of D V Y_F f and of D V Y_U */
        for (size_t cidx = 0; cidx <= r; cidx++) {
            /* cidx < r: column nf + cidx of VY (Y_U); cidx == r: the forcing */
            double complex v;
            if (a < na) {
                if (cidx < r)
                    v = dal[a] * VY[(nf + cidx) * nv + a] + dbe[a] * VY[(nf + cidx) * nv + na + a];
                else {
                    double complex s1 = 0, s2 = 0;
                    for (size_t k = 0; k < nf; k++) {
                        s1 += VY[k * nv + a] * f[k];
                        s2 += VY[k * nv + na + a] * f[k];
                    }
                    v = dal[a] * s1 + dbe[a] * s2;
                }
            } else {
                size_t kk = a - na;
                double complex dc = I * om * p->dmp->c[kk];
                if (cidx < r)
                    v = dc * VY[(nf + cidx) * nv + 2 * na + kk];
                else {
                    double complex s1 = 0;
                    for (size_t k = 0; k < nf; k++)
                        s1 += VY[k * nv + 2 * na + kk] * f[k];
                    v = dc * s1;
                }
            }
            if (cidx < r)
                cap[cidx * r + a] = v + (cidx == a ? 1.0 : 0.0);
            else
                rhs[a] = v;
        }
    }
    lapack_int info = LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)r, 1,
                                    (lapack_complex_double *)cap, (lapack_int)r, ipiv,
                                    (lapack_complex_double *)rhs, (lapack_int)r);
    if (info != 0) {
        rc = AMB_ESINGULAR;
        goto done;
    }
    for (size_t i = 0; i < nr; i++) {
        double complex s = 0;
        for (size_t a = 0; a < r; a++)
            s += RY[(nf + a) * nr + i] * rhs[a];
        X[i] -= s;
    }
    rc = AMB_OK;
done:
    if (cap != cap_stack)
        amb_free(cap);
    if (rhs != rhs_stack)
        amb_free(rhs);
    if (ipiv != ipiv_stack)
        amb_free(ipiv);
    return rc;
}

static int check_unbalance(const unbalance_resp *p, const rotor_unbalance *u, size_t nu)
{
    for (size_t k = 0; k < nu; k++)
        if (u[k].node >= p->m->nnode || !isfinite(u[k].m * u[k].e * u[k].alpha))
            return AMB_EINPUT;
    return AMB_OK;
}

/* The response at one speed, exact (axes in Z, no bearing update). */
static int eval_one(const unbalance_resp *p, unbalance_resp_work *w, const amb_axis *ax,
                    const rotor_unbalance *u, size_t nu, double om, double complex *X)
{
    size_t nr = 2 * p->nsta;
    if (!(om > 0.0)) {
        for (size_t i = 0; i < nr; i++)
            X[i] = 0;
        return AMB_OK;
    }
    size_t ncol;
    int rc = solve(p, w, om, ax, u, nu, 0, &ncol);
    if (rc != AMB_OK)
        return rc;
    double complex w2 = om * om;
    return apply(p, w->RY, w->VY, 1, 0, om, ax, ax, &w2, X);
}

int unbalance_resp_eval_one(const unbalance_resp *p, unbalance_resp_work *w,
                            const amb_axis *ax, const rotor_unbalance *u, size_t nu,
                            double om, double complex *X)
{
    return eval_one(p, w, ax, u, nu, om, X);
}

void unbalance_resp_work_restart(unbalance_resp_work *w)
{
    unbalance_sparse_work_restart(w->sw);
}

int unbalance_resp_eval(const unbalance_resp *p, unbalance_resp_work *w, const amb_axis *ax,
                        const rotor_unbalance *u, size_t nu, const double *omega, size_t nw,
                        double complex *X)
{
    if (!ax)
        ax = p->ax0;
    if (check_axes(p, ax) != AMB_OK || check_unbalance(p, u, nu) != AMB_OK)
        return AMB_EINPUT;
    if (p->sparse)
        return unbalance_par_eval(p, w, ax, u, nu, omega, nw, X, p->nthread);
    for (size_t k = 0; k < nw; k++) {
        int rc = eval_one(p, w, ax, u, nu, omega[k], X + k * 2 * p->nsta);
        if (rc != AMB_OK)
            return rc;
    }
    return AMB_OK;
}

/* ---------------------------------------------------------------- tables */

int unbalance_resp_table_create(const unbalance_resp *p, unbalance_resp_work *w,
                                const double *omega, size_t nw, unbalance_resp_table **out)
{
    *out = NULL;
    for (size_t k = 0; k < nw; k++)
        if (!(omega[k] > 0.0) || !isfinite(omega[k]))
            return AMB_EINPUT;
    unbalance_resp_table *t = amb_calloc(1, sizeof *t);
    if (!t)
        return AMB_ENOMEM;
    t->p = p;
    t->nw = nw;
    t->ncol = 2 * p->nl + p->naxis + p->rd;
    t->nv = 2 * p->naxis + p->rd;
    size_t nr = 2 * p->nsta;
    t->omega = amb_alloc(nw + 1, sizeof *t->omega);
    t->axb = amb_alloc(p->naxis + 1, sizeof *t->axb);
    t->RY = amb_alloc(nw * nr * t->ncol + 1, sizeof *t->RY);
    t->VY = amb_alloc(nw * t->nv * t->ncol + 1, sizeof *t->VY);
    if (!t->omega || !t->axb || !t->RY || !t->VY) {
        unbalance_resp_table_free(t);
        return AMB_ENOMEM;
    }
    memcpy(t->omega, omega, nw * sizeof *omega);
    memcpy(t->axb, p->ax0, p->naxis * sizeof *t->axb);
    for (size_t k = 0; k < nw; k++) {
        size_t ncol;
        int rc = solve(p, w, omega[k], t->axb, NULL, 0, 1, &ncol);
        if (rc != AMB_OK) {
            unbalance_resp_table_free(t);
            return rc;
        }
        memcpy(t->RY + k * nr * ncol, w->RY, nr * ncol * sizeof *t->RY);
        memcpy(t->VY + k * t->nv * ncol, w->VY, t->nv * ncol * sizeof *t->VY);
    }
    *out = t;
    return AMB_OK;
}

unbalance_resp_table *unbalance_resp_table_free(unbalance_resp_table *t)
{
    if (t) {
        amb_free(t->omega);
        amb_free(t->axb);
        amb_free(t->RY);
        amb_free(t->VY);
        amb_free(t);
    }
    return NULL;
}

int unbalance_resp_table_eval(const unbalance_resp_table *t, const amb_axis *ax,
                              const rotor_unbalance *u, size_t nu, double complex *X)
{
    const unbalance_resp *p = t->p;
    if (!ax)
        ax = p->ax0;
    if (check_axes(p, ax) != AMB_OK)
        return AMB_EINPUT;
    size_t nf = 2 * p->nl, nr = 2 * p->nsta;
    double complex fst[64], *f = nf <= 64 ? fst : amb_alloc(nf, sizeof *f);
    if (!f)
        return AMB_ENOMEM;
    int rc = AMB_OK;
    for (size_t k = 0; k < nu && rc == AMB_OK; k++) {
        size_t q = 0;
        while (q < p->nl && p->unb_node[q] != u[k].node)
            q++;
        if (q == p->nl)
            rc = AMB_EINPUT;
    }
    for (size_t w = 0; w < t->nw && rc == AMB_OK; w++) {
        double om = t->omega[w];
        for (size_t c = 0; c < nf; c++)
            f[c] = 0;
        for (size_t k = 0; k < nu; k++) {
            size_t q = 0;
            while (p->unb_node[q] != u[k].node)
                q++;
            double complex W = om * om * u[k].m * u[k].e * cexp(I * u[k].alpha);
            f[2 * q] += W;
            f[2 * q + 1] += -I * W;
        }
        rc = apply(p, t->RY + w * nr * t->ncol, t->VY + w * t->nv * t->ncol, nf, 1, om, ax,
                   t->axb, f, X + w * nr);
    }
    if (f != fst)
        amb_free(f);
    return rc;
}

/* ---------------------------------------------------------------- peak */

double complex unbalance_resp_component(const double complex xy[2], int dir, double beta)
{
    switch (dir) {
    case UNB_DIR_X: return xy[0];
    case UNB_DIR_Y: return xy[1];
    case UNB_DIR_R: return cos(beta) * xy[0] + sin(beta) * xy[1];
    default:        return -sin(beta) * xy[0] + cos(beta) * xy[1];
    }
}

typedef struct peak_ctx {
    const unbalance_resp *p;
    unbalance_resp_work *w;
    const amb_axis *ax;
    const rotor_unbalance *u;
    size_t nu;
    const unbalance_resp_peak_spec *s;
    double complex *X;      /* 2 nsta */
    int rc;
} peak_ctx;

static double neg_amp2(peak_ctx *c, double om)
{
    int rc = eval_one(c->p, c->w, c->ax, c->u, c->nu, om, c->X);
    if (rc != AMB_OK) {
        c->rc = rc;
        return 0.0;
    }
    double complex v = unbalance_resp_component(c->X + 2 * c->s->station, c->s->dir, c->p->beta);
    return -creal(v * conj(v));
}

/* Brent's minimisation without derivatives on [a, b] (Brent 1973, ch. 5; the fmin of
 * Forsythe, Malcolm & Moler 1977), relative tolerance tol. */
static double brent_min(peak_ctx *c, double a, double b, double tol)
{
    const double cg = 0.3819660112501051;
    double x = a + cg * (b - a), w = x, v = x, fx = neg_amp2(c, x), fw = fx, fv = fx;
    double d = 0.0, e = 0.0;
    for (int it = 0; it < 200 && c->rc == AMB_OK; it++) {
        double xm = 0.5 * (a + b), tol1 = tol * fabs(x) + 1e-300, tol2 = 2.0 * tol1;
        if (fabs(x - xm) <= tol2 - 0.5 * (b - a))
            break;
        int golden = 1;
        if (fabs(e) > tol1) {
            double r = (x - w) * (fx - fv), q = (x - v) * (fx - fw), pp = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if (q > 0.0)
                pp = -pp;
            q = fabs(q);
            double etemp = e;
            e = d;
            if (!(fabs(pp) >= fabs(0.5 * q * etemp) || pp <= q * (a - x) || pp >= q * (b - x))) {
                d = pp / q;
                double u = x + d;
                if (u - a < tol2 || b - u < tol2)
                    d = xm >= x ? tol1 : -tol1;
                golden = 0;
            }
        }
        if (golden) {
            e = (x >= xm ? a : b) - x;
            d = cg * e;
        }
        double u = fabs(d) >= tol1 ? x + d : x + (d >= 0 ? tol1 : -tol1);
        double fu = neg_amp2(c, u);
        if (fu <= fx) {
            if (u >= x) a = x; else b = x;
            v = w; fv = fw; w = x; fw = fx; x = u; fx = fu;
        } else {
            if (u < x) a = u; else b = u;
            if (fu <= fw || w == x) {
                v = w; fv = fw; w = u; fw = fu;
            } else if (fu <= fv || v == x || v == w) {
                v = u; fv = fu;
            }
        }
    }
    return x;
}

int unbalance_resp_peak(const unbalance_resp *p, unbalance_resp_work *w,
                        const unbalance_resp_table *t, const amb_axis *ax,
                        const rotor_unbalance *u, size_t nu,
                        const unbalance_resp_peak_spec *s, double *wpk, double complex *Xpk)
{
    if (!ax)
        ax = p->ax0;
    if (!(s->wlo > 0.0) || !(s->whi > s->wlo) || s->station >= p->nsta || s->dir < 0 ||
        s->dir > 3 || check_axes(p, ax) != AMB_OK || check_unbalance(p, u, nu) != AMB_OK ||
        (t && t->p != p))
        return AMB_EINPUT;
    size_t ng = s->ngrid ? s->ngrid : 64, nr = 2 * p->nsta;
    if (ng < 3)
        ng = 3;
    size_t k0 = 0;
    if (t) {
        /* the table's speeds inside the bracket, with one neighbour on each side */
        size_t a = 0, b = t->nw;
        while (a < t->nw && t->omega[a] < s->wlo)
            a++;
        while (b > 0 && t->omega[b - 1] > s->whi)
            b--;
        if (a > 0)
            a--;
        if (b < t->nw)
            b++;
        if (b < a + 3)
            t = NULL;
        else {
            k0 = a;
            ng = b - a;
        }
    }
    double complex Xst[16], *X = nr <= 16 ? Xst : amb_alloc(nr, sizeof *X);
    double *f = amb_alloc(ng, sizeof *f), *g = amb_alloc(ng, sizeof *g);
    double complex *XT = t ? amb_alloc(t->nw * nr, sizeof *XT) : NULL;
    int rc = AMB_ENOMEM;
    if (!X || !f || !g || (t && !XT))
        goto done;
    peak_ctx c = { p, w, ax, u, nu, s, X, AMB_OK };
    if (t) {
        for (size_t k = 1; k < t->nw; k++)
            if (!(t->omega[k] > t->omega[k - 1])) {
                rc = AMB_EINPUT;
                goto done;
            }
        rc = unbalance_resp_table_eval(t, ax, u, nu, XT);
        if (rc != AMB_OK)
            goto done;
        for (size_t k = 0; k < ng; k++) {
            double complex v = unbalance_resp_component(XT + (k0 + k) * nr + 2 * s->station,
                                                        s->dir, p->beta);
            g[k] = t->omega[k0 + k];
            f[k] = -creal(v * conj(v));
        }
    } else {
        /* the scan is geometric: critical speeds spread over decades in a wide bracket */
        double q = pow(s->whi / s->wlo, 1.0 / (double)(ng - 1));
        for (size_t k = 0; k < ng; k++) {
            g[k] = k + 1 == ng ? s->whi : s->wlo * pow(q, (double)k);
            f[k] = neg_amp2(&c, g[k]);
            if (c.rc != AMB_OK) {
                rc = c.rc;
                goto done;
            }
        }
    }
    size_t best = 0;
    int found = 0;
    for (size_t k = 1; k + 1 < ng; k++) {
        if (g[k] < s->wlo || g[k] > s->whi)
            continue;
        if (f[k] <= f[k - 1] && f[k] <= f[k + 1]) {
            if (!found || (s->which == UNB_PEAK_LARGEST && f[k] < f[best]))
                best = k;
            found = 1;
            if (s->which == UNB_PEAK_FIRST)
                break;
        }
    }
    if (!found) {
        /* no interior maximum: report the larger end of the bracket */
        double fa = neg_amp2(&c, s->wlo), fb = neg_amp2(&c, s->whi);
        *wpk = fa <= fb ? s->wlo : s->whi;
        neg_amp2(&c, *wpk);
        rc = c.rc == AMB_OK ? AMB_WCOND : c.rc;
        goto out;
    }
    double lo = g[best - 1] < s->wlo ? s->wlo : g[best - 1];
    double hi = g[best + 1] > s->whi ? s->whi : g[best + 1];
    double x = brent_min(&c, lo, hi, 1e-10);
    /* Brent stops where |X|^2 is flat to its rounding noise eps (~1e-13 relative: the
     * solve), some sqrt(eps) from the peak; the vertex of the parabola through x -+ h
     * balances bias h^2 f'''/f'' and noise eps f/(f'' h) at h ~ eps^(1/3) zeta x: with
     * h = 1e-5 x the peak is found to ~1e-9 relative for damping ratios of 2-30 %. */
    if (c.rc == AMB_OK) {
        double h = 1e-5 * x, fm = neg_amp2(&c, x - h), f0 = neg_amp2(&c, x);
        double fp = neg_amp2(&c, x + h), den = fp - 2.0 * f0 + fm;
        if (den > 0.0) {
            double dx = -h * (fp - fm) / (2.0 * den);
            if (fabs(dx) < h && x + dx > lo && x + dx < hi)
                x += dx;
        }
    }
    if (c.rc != AMB_OK) {
        rc = c.rc;
        goto done;
    }
    *wpk = x;
    neg_amp2(&c, x);
    rc = c.rc;
out:
    if (Xpk && (rc == AMB_OK || rc == AMB_WCOND))
        memcpy(Xpk, X, nr * sizeof *Xpk);
done:
    if (X != Xst)
        amb_free(X);
    amb_free(f);
    amb_free(g);
    amb_free(XT);
    return rc;
}
