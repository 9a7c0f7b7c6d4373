/* ident_resp.c - fast synchronous unbalance response for identification (ident_resp.h). */
#include <math.h>
#include <string.h>

#include "closed_loop.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "fe_dense.h"
#include "fe_reduce.h"
#include "ident_resp.h"
#include "zdense.h"

struct ident_resp {
    const rotor_desc *desc;
    fe_dense *fd;
    size_t n;             /* coordinates */
    size_t nout, nplane, naxis;
    double *out_row;      /* nout x n: row c at out_row + c n */
    double complex *frc;  /* nplane x n: generalised force of a unit force unbalance */
    double *sens, *brg;   /* naxis x n */
    double grid_step;
    /* table of the bearing-free rotor at speeds k h, k = kt0..kt0+nt-1 (Woodbury) */
    long kt0;
    size_t nt, tsz;       /* speeds; complex numbers per speed */
    double complex *tab;  /* nt x tsz: SB, BB (naxis^2 each), SF, BF (naxis np each),
                             OF (nout np), OB (nout naxis) */
};

static int table_entry(const ident_resp *r, double w, double complex *A, double complex *Y,
                       double complex *T);

/* The grid step for a table over [wlo, whi]: 2 rad/s, or a quarter of the smallest decay
 * rate |Re lambda| of the closed-loop modes (the description's bearings, at the middle
 * speed) whose frequency lies in the range, if smaller. The 6-point interpolation of R
 * converges as (h / sigma)^6 near a pole at distance sigma from the real axis: on a
 * peak with amplification factor 25 (sigma 1.7 1/s at 85 rad/s) a 2 rad/s grid leaves
 * 2% of the response, h = sigma / 4 about 1e-5 (docs/identify.md). */
static int auto_step(ident_resp *r, double wlo, double whi)
{
    closed_loop *cl = NULL;
    closed_loop_opts o = { .kind = CLOSED_LOOP_CONTROLLER };
    int rc = closed_loop_create(r->fd, r->desc, &o, &cl, NULL);
    if (rc != AMB_OK)
        return rc == AMB_ENOMEM ? rc : AMB_OK;   /* no controller model: keep 2 rad/s */
    closed_loop_set_speed(cl, 0.5 * (wlo + whi));
    double complex *lam = amb_alloc(cl->nx, sizeof *lam);
    rc = AMB_ENOMEM;
    if (lam && (rc = closed_loop_eig(cl, lam, NULL)) == AMB_OK) {
        double smin = INFINITY;
        for (size_t k = 0; k < cl->nx; k++)
            if (cimag(lam[k]) >= wlo && cimag(lam[k]) <= whi && creal(lam[k]) < 0)
                smin = fmin(smin, -creal(lam[k]));
        if (smin < 4 * r->grid_step)
            r->grid_step = fmax(smin / 4, 0.02);
        /* a table of at most 20000 speeds */
        r->grid_step = fmax(r->grid_step, (whi - wlo) / 20000);
    }
    rc = rc == AMB_ESINGULAR ? AMB_OK : rc;
    amb_free(lam);
    closed_loop_free(cl);
    return rc;
}

ident_resp *ident_resp_free(ident_resp *r)
{
    if (!r)
        return NULL;
    fe_dense_free(r->fd);
    amb_free(r->out_row);
    amb_free(r->frc);
    amb_free(r->sens);
    amb_free(r->brg);
    amb_free(r->tab);
    amb_free(r);
    return NULL;
}

size_t ident_resp_nout(const ident_resp *r) { return r->nout; }
size_t ident_resp_nplane(const ident_resp *r) { return r->nplane; }
size_t ident_resp_ncoord(const ident_resp *r) { return r->n; }
double ident_resp_grid_step(const ident_resp *r) { return r->grid_step; }
const fe_dense *ident_resp_dense(const ident_resp *r) { return r->fd; }
const rotor_desc *ident_resp_desc(const ident_resp *r) { return r->desc; }
const double *ident_resp_out_rows(const ident_resp *r) { return r->out_row; }
const double complex *ident_resp_forces(const ident_resp *r) { return r->frc; }

int ident_resp_create(const rotor_desc *d, const ident_resp_params *p,
                      const size_t *station_node, size_t nstation, const size_t *plane_node,
                      size_t nplane, ident_resp **out, amb_diag *diag)
{
    fe_model *m = NULL;
    fe_damping *dmp = NULL;
    ident_resp *r = NULL;
    double *row = NULL;
    int rc = AMB_ENOMEM;
    *out = NULL;
    size_t nmode = p && p->nmode ? p->nmode : 16;
    if ((rc = fe_model_create(d, &m, diag)) != AMB_OK)
        goto done;
    if ((rc = fe_damping_create(m, &d->damping, 0, &dmp, diag)) != AMB_OK)
        goto done;
    if (nmode >= m->ndof)
        nmode = m->ndof - 1;
    rc = AMB_ENOMEM;
    if (!(r = amb_calloc(1, sizeof *r)))
        goto done;
    r->desc = d;
    /* default: the free-free modes up to 5e4 rad/s, as simulate.h keeps them (28 on the
     * thesis rig, its sec. 3.1 count) */
    double wmax = p && p->wmax > 0 ? p->wmax : (p && p->nmode ? 0.0 : 5e4);
    if (wmax > 0)
        nmode = m->ndof - 1;
    if ((rc = fe_reduce_create(m, dmp, nmode, wmax, &r->fd)) != AMB_OK)
        goto done;
    rc = AMB_ENOMEM;
    size_t n = r->n = r->fd->n;
    r->nout = 2 * nstation;
    r->nplane = nplane;
    r->naxis = 2 * d->namb;
    r->grid_step = p && p->grid_step > 0 ? p->grid_step : 2.0;
    if (!(p && p->grid_step > 0) && p && p->whi > p->wlo && p->wlo > 0 &&
        (rc = auto_step(r, p->wlo, p->whi)) != AMB_OK)
        goto done;
    rc = AMB_ENOMEM;
    r->out_row = amb_alloc(r->nout * n, sizeof *r->out_row);
    r->frc = amb_alloc(nplane * n, sizeof *r->frc);
    r->sens = amb_alloc(r->naxis * n, sizeof *r->sens);
    r->brg = amb_alloc(r->naxis * n, sizeof *r->brg);
    row = amb_alloc(n, sizeof *row);
    if (!r->out_row || !r->frc || !r->sens || !r->brg || !row)
        goto done;
    static const double ux[2] = { 1, 0 }, uy[2] = { 0, 1 };
    for (size_t k = 0; k < nstation; k++) {
        fe_dense_node_dir(r->fd, station_node[k], ux, r->out_row + (2 * k) * n);
        fe_dense_node_dir(r->fd, station_node[k], uy, r->out_row + (2 * k + 1) * n);
    }
    for (size_t q = 0; q < nplane; q++) {
        fe_dense_node_dir(r->fd, plane_node[q], ux, row);
        for (size_t i = 0; i < n; i++)
            r->frc[q * n + i] = row[i];
        fe_dense_node_dir(r->fd, plane_node[q], uy, row);
        for (size_t i = 0; i < n; i++)
            r->frc[q * n + i] -= I * row[i];           /* F = e_x - i e_y */
    }
    for (size_t b = 0; b < d->namb; b++)
        for (int a = 0; a < 2; a++) {
            double u[2];
            amb_model_axis_dir(d->amb[b].axis_angle, a, u);
            size_t j = 2 * b + (size_t)a;
            fe_dense_node_dir(r->fd, d->amb[b].sensor_node, u, r->sens + j * n);
            fe_dense_node_dir(r->fd, d->amb[b].node, u, r->brg + j * n);
        }
    if (p && p->whi > p->wlo && p->wlo > 0 && r->naxis <= 8 && nplane <= 8) {
        double h = r->grid_step;
        r->kt0 = (long)floor(p->wlo / h) - 4;
        if (r->kt0 < 1)
            r->kt0 = 1;
        long kt1 = (long)ceil(p->whi / h) + 4;
        r->nt = (size_t)(kt1 - r->kt0 + 1);
        size_t na = r->naxis, no = r->nout;
        r->tsz = 2 * na * na + 2 * na * nplane + no * (nplane + na);
        double complex *A = amb_alloc(n * n, sizeof *A);
        double complex *Y = amb_alloc(n * (nplane + na), sizeof *Y);
        r->tab = amb_alloc(r->nt * r->tsz, sizeof *r->tab);
        if (!A || !Y || !r->tab) {
            amb_free(A);
            amb_free(Y);
            goto done;
        }
        for (size_t t = 0; t < r->nt && rc == AMB_ENOMEM; t++)
            if (table_entry(r, (double)(r->kt0 + (long)t) * h, A, Y, r->tab + t * r->tsz) !=
                AMB_OK)
                rc = AMB_ESINGULAR;
        amb_free(A);
        amb_free(Y);
        if (rc == AMB_ESINGULAR)
            goto done;
    }
    *out = r;
    r = NULL;
    rc = AMB_OK;
done:
    amb_free(row);
    ident_resp_free(r);
    fe_damping_free(dmp);
    fe_model_free(m);
    return rc;
}

/* A (n x n) = dynamic matrix at w (without the bearings if ax is NULL); B (n x nplane) =
 * unit-force unbalance loads. */
static void assemble(const ident_resp *r, const amb_axis *ax, double w, double complex *A,
                     double complex *B)
{
    const fe_dense *fd = r->fd;
    size_t n = r->n;
    for (size_t c = 0; c < n; c++)
        for (size_t i = 0; i < n; i++) {
            size_t k = c * n + i;
            A[k] = fd->K[k] - w * w * fd->M[k] + I * w * (fd->C[k] + w * fd->G[k]);
        }
    memcpy(B, r->frc, r->nplane * n * sizeof *B);
    if (!ax)
        return;
    for (size_t j = 0; j < r->naxis; j++) {
        double complex kg = ax[j].ki * amb_model_ctrl(&ax[j], I * w);
        const double *s = r->sens + j * n, *b = r->brg + j * n;
        for (size_t c = 0; c < n; c++)
            for (size_t i = 0; i < n; i++)
                A[c * n + i] += b[i] * s[c] * kg - b[i] * ax[j].ks * b[c];
    }
}

/* a b without the C99 Annex G infinity checks (__muldc3): the operands are finite. */
static inline double complex cmul(double complex a, double complex b)
{
    double ar = creal(a), ai = cimag(a), br = creal(b), bi = cimag(b);
    return CMPLX(ar * br - ai * bi, ar * bi + ai * br);
}

static int solve_at(const ident_resp *r, const amb_axis *ax, double w, double complex *A,
                    double complex *B, double complex *R)
{
    size_t n = r->n;
    assemble(r, ax, w, A, B);
    if (zdense_solve(n, r->nplane, A, B) != AMB_OK)
        return AMB_ESINGULAR;
    for (size_t p = 0; p < r->nplane; p++)
        for (size_t c = 0; c < r->nout; c++) {
            const double *row = r->out_row + c * n;
            double complex s = 0;
            for (size_t i = 0; i < n; i++)
                s += row[i] * B[p * n + i];
            R[p * r->nout + c] = s;
        }
    return AMB_OK;
}

static double complex dotc(const double *row, const double complex *y, size_t n)
{
    double re = 0, im = 0;
    for (size_t i = 0; i < n; i++) {
        re += row[i] * creal(y[i]);
        im += row[i] * cimag(y[i]);
    }
    return CMPLX(re, im);
}

/* Bearing-free solutions at w: Y = Z0^-1 [F B] (n x (nplane + naxis)) projected on the
 * sensor rows S, bearing rows B and output rows O, into one table entry T. */
static int table_entry(const ident_resp *r, double w, double complex *A, double complex *Y,
                       double complex *T)
{
    size_t n = r->n, np = r->nplane, na = r->naxis, no = r->nout;
    assemble(r, NULL, w, A, Y);
    for (size_t j = 0; j < na; j++)
        for (size_t i = 0; i < n; i++)
            Y[(np + j) * n + i] = r->brg[j * n + i];
    if (zdense_solve(n, np + na, A, Y) != AMB_OK)
        return AMB_ESINGULAR;
    double complex *SB = T, *BB = SB + na * na, *SF = BB + na * na, *BF = SF + na * np;
    double complex *OF = BF + na * np, *OB = OF + no * np;
    for (size_t j = 0; j < na; j++) {
        for (size_t k = 0; k < na; k++) {
            SB[k * na + j] = dotc(r->sens + j * n, Y + (np + k) * n, n);
            BB[k * na + j] = dotc(r->brg + j * n, Y + (np + k) * n, n);
        }
        for (size_t p = 0; p < np; p++) {
            SF[p * na + j] = dotc(r->sens + j * n, Y + p * n, n);
            BF[p * na + j] = dotc(r->brg + j * n, Y + p * n, n);
        }
    }
    for (size_t c = 0; c < no; c++) {
        for (size_t p = 0; p < np; p++)
            OF[p * no + c] = dotc(r->out_row + c * n, Y + p * n, n);
        for (size_t k = 0; k < na; k++)
            OB[k * no + c] = dotc(r->out_row + c * n, Y + (np + k) * n, n);
    }
    return AMB_OK;
}

/* R at table speed index t with bearings ax, by the Woodbury identity:
 * Z = Z0 + sum_j b_j v_j^T, v_j = h_j s_j - ks_j b_j, h_j = ki_j g_j(iw):
 * Z^-1 F = Y_F - Y_B (I + V^T Y_B)^-1 V^T Y_F, outputs O Z^-1 F. */
static int table_apply(const ident_resp *r, size_t t, const amb_axis *ax, double complex *R)
{
    size_t np = r->nplane, na = r->naxis, no = r->nout;
    const double complex *T = r->tab + t * r->tsz;
    const double complex *SB = T, *BB = SB + na * na, *SF = BB + na * na, *BF = SF + na * np;
    const double complex *OF = BF + na * np, *OB = OF + no * np;
    double w = (double)(r->kt0 + (long)t) * r->grid_step;
    double complex Mx[64], Z[64], h[8];
    for (size_t j = 0; j < na; j++)
        h[j] = ax[j].ki * amb_model_ctrl(&ax[j], I * w);
    for (size_t j = 0; j < na; j++) {
        for (size_t k = 0; k < na; k++)
            Mx[k * na + j] = (j == k) + h[j] * SB[k * na + j] - ax[j].ks * BB[k * na + j];
        for (size_t p = 0; p < np; p++)
            Z[p * na + j] = h[j] * SF[p * na + j] - ax[j].ks * BF[p * na + j];
    }
    if (zdense_solve(na, np, Mx, Z) != AMB_OK)
        return AMB_ESINGULAR;
    for (size_t p = 0; p < np; p++)
        for (size_t c = 0; c < no; c++) {
            double complex s = OF[p * no + c];
            for (size_t k = 0; k < na; k++)
                s -= cmul(OB[k * no + c], Z[p * na + k]);
            R[p * no + c] = s;
        }
    return AMB_OK;
}

int ident_resp_eval(const ident_resp *r, const amb_axis *ax, double w, double complex *R)
{
    size_t n = r->n;
    double complex *A = amb_alloc(n * n, sizeof *A), *B = amb_alloc(n * r->nplane, sizeof *B);
    int rc = AMB_ENOMEM;
    if (A && B)
        rc = solve_at(r, ax, w, A, B, R);
    amb_free(A);
    amb_free(B);
    return rc;
}

struct ident_resp_grid {
    double g0, h;
    size_t ng, npo;
    double complex *G;    /* ng x npo */
};

ident_resp_grid *ident_resp_grid_free(ident_resp_grid *g)
{
    if (g) {
        amb_free(g->G);
        amb_free(g);
    }
    return NULL;
}

int ident_resp_grid_create(const ident_resp *r, const amb_axis *ax, double lo, double hi,
                           ident_resp_grid **out)
{
    *out = NULL;
    if (!(lo > 0) || !(hi >= lo) || !isfinite(hi))
        return AMB_EINPUT;
    double h = r->grid_step;
    /* grid nodes k h, k = k0..k0+ng-1 (multiples of h, so that the table's serve), one
     * extra point each side for the cubic */
    long k0 = (long)floor(lo / h) - 3;
    if (k0 < 1)
        k0 = 1;
    long k1 = (long)ceil(hi / h) + 3;
    size_t ng = (size_t)(k1 - k0 + 1);
    if (ng < 6)
        ng = 6;
    double g0 = (double)k0 * h;
    size_t m = r->n, npo = r->nplane * r->nout;
    ident_resp_grid *g = amb_calloc(1, sizeof *g);
    double complex *A = amb_alloc(m * m, sizeof *A), *B = amb_alloc(m * r->nplane, sizeof *B);
    int rc = AMB_ENOMEM;
    if (!g || !A || !B || !(g->G = amb_alloc(ng * npo, sizeof *g->G)))
        goto done;
    g->g0 = g0;
    g->h = h;
    g->ng = ng;
    g->npo = npo;
    for (size_t k = 0; k < ng; k++) {
        long kk = k0 + (long)k;
        if (r->tab && kk >= r->kt0 && kk < r->kt0 + (long)r->nt)
            rc = table_apply(r, (size_t)(kk - r->kt0), ax, g->G + k * npo);
        else
            rc = solve_at(r, ax, g0 + k * h, A, B, g->G + k * npo);
        if (rc != AMB_OK)
            goto done;
    }
    *out = g;
    g = NULL;
    rc = AMB_OK;
done:
    ident_resp_grid_free(g);
    amb_free(A);
    amb_free(B);
    return rc;
}

/* Coefficients of the Lagrange basis polynomials on the nodes 0..5:
 * L_a(x) = sum_k C[a][k] x^k. */
static void lagrange6(double C[6][6])
{
    for (int a = 0; a < 6; a++) {
        double p[7] = { 1, 0, 0, 0, 0, 0, 0 }, den = 1;
        int deg = 0;
        for (int b = 0; b < 6; b++) {
            if (b == a)
                continue;
            den *= a - b;
            for (int k = deg + 1; k > 0; k--)        /* p *= (x - b) */
                p[k] = p[k - 1] - b * p[k];
            p[0] = -b * p[0];
            deg++;
        }
        for (int k = 0; k < 6; k++)
            C[a][k] = p[k] / den;
    }
}

void ident_resp_grid_eval(const ident_resp_grid *gr, const double *w, const double *acc,
                          size_t n, double complex *out)
{
    ident_resp_grid_eval_cols(gr, w, acc, n, NULL, gr->npo, out);
}

static void grid_eval(const ident_resp_grid *gr, const double *w, const double *acc, size_t n,
                      const size_t *cols, size_t ncols, int series, double complex *out);

void ident_resp_grid_eval_cols(const ident_resp_grid *gr, const double *w, const double *acc,
                               size_t n, const size_t *cols, size_t ncols,
                               double complex *out)
{
    grid_eval(gr, w, acc, n, cols, ncols, 1, out);
}

void ident_resp_grid_eval_steady(const ident_resp_grid *gr, const double *w,
                                 const double *acc, size_t n, double complex *out)
{
    grid_eval(gr, w, acc, n, NULL, gr->npo, 0, out);
}

void ident_resp_grid_eval_steady_cols(const ident_resp_grid *gr, const double *w,
                                      const double *acc, size_t n, const size_t *cols,
                                      size_t ncols, double complex *out)
{
    grid_eval(gr, w, acc, n, cols, ncols, 0, out);
}

typedef double v2d __attribute__((vector_size(16)));   /* GCC and Clang vectors */

/* series 1: the second-order run-up series; 0: (w^2 - i a) R only */
static void grid_eval(const ident_resp_grid *gr, const double *w, const double *acc, size_t n,
                      const size_t *cols, size_t ncols, int series, double complex *out)
{
    size_t ng = gr->ng, npo = gr->npo;
    double h = gr->h, C[6][6];
    lagrange6(C);
    /* D[a][d][kk]: k!/(k-d)! C[a][k] of the d-th derivative's Horner form, hd[d] = h^d:
     * made once here rather than at every point (the same products: the same bits) */
    double D[6][5][6], hd[5];
    for (int a = 0; a < 6; a++)
        for (int d = 0; d < 5; d++)
            for (int kk = 5; kk >= d; kk--) {
                double f = 1;
                for (int q = 0; q < d; q++)
                    f *= kk - q;
                D[a][d][kk] = f * C[a][kk];
            }
    const int nd = series ? 5 : 1;            /* derivatives wanted: R only when steady */
    hd[0] = 1;
    for (int d = 1; d < 5; d++)
        hd[d] = hd[d - 1] * h;
    for (size_t i = 0; i < n; i++) {
        double u = (w[i] - gr->g0) / h;
        long k = (long)floor(u) - 2;          /* nodes k..k+5 */
        if (k < 0)
            k = 0;
        if (k > (long)ng - 6)
            k = (long)ng - 6;
        double x = u - k;                     /* in [2, 3] inside the grid */
        /* W[d][a]: weight of node a in the d-th derivative (per (rad/s)^d), d = 0..4;
         * two nodes at a time (packed: the same operations, the same bits) */
        v2d W[5][6];
        for (int a = 0; a < 6; a += 2)
            for (int d = 0; d < nd; d++) {
                v2d v = { 0, 0 };             /* Horner: sum_k k!/(k-d)! C x^(k-d) */
                for (int kk = 5; kk >= d; kk--)
                    v = v * x + (v2d){ D[a][d][kk], D[a + 1][d][kk] };
                v /= hd[d];
                W[d][a] = (v2d){ v[0], v[0] };
                W[d][a + 1] = (v2d){ v[1], v[1] };
            }
        double wi = w[i], ai = acc ? acc[i] : 0.0;
        const double complex *G = gr->G + (size_t)k * npo;
        /* X = (w^2 - i a) R - 2 i a w R1 - (i a/2) w^2 R2
         *     + a^2 (-3/2 R2 - w R3 - w^2/8 R4)   (Rd: d-th derivative; 2nd order in a):
         * X = sum over nodes of K_a G_a, K_a = sum_d c_d W[d][a] with the c_d above */
        double kr[6], ki[6];
        const double a2 = ai * ai, w2 = wi * wi;
        for (int a = 0; a < 6; a++) {
            kr[a] = w2 * W[0][a][0];
            ki[a] = -ai * W[0][a][0];
            if (series) {
                kr[a] += a2 * (-1.5 * W[2][a][0] - wi * W[3][a][0] - 0.125 * w2 * W[4][a][0]);
                ki[a] += -2.0 * ai * wi * W[1][a][0] - 0.5 * ai * w2 * W[2][a][0];
            }
        }
        for (size_t jj = 0; jj < ncols; jj++) {
            size_t j = cols ? cols[jj] : jj;
            double sr = 0, si = 0;
            for (int a = 0; a < 6; a++) {
                double gr_ = creal(G[(size_t)a * npo + j]), gi = cimag(G[(size_t)a * npo + j]);
                sr += kr[a] * gr_ - ki[a] * gi;
                si += kr[a] * gi + ki[a] * gr_;
            }
            out[i * ncols + jj] = CMPLX(sr, si);
        }
    }
}

int ident_resp_run(const ident_resp *r, const amb_axis *ax, const double *w,
                   const double *acc, size_t n, double complex *out)
{
    if (n == 0)
        return AMB_EINPUT;
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (!(w[i] > 0) || !isfinite(w[i]))
            return AMB_EINPUT;
        lo = fmin(lo, w[i]);
        hi = fmax(hi, w[i]);
    }
    ident_resp_grid *g = NULL;
    int rc = ident_resp_grid_create(r, ax, lo, hi, &g);
    if (rc == AMB_OK)
        ident_resp_grid_eval(g, w, acc, n, out);
    ident_resp_grid_free(g);
    return rc;
}

void ident_resp_accel(const double *w, const double *t, size_t n, size_t half, double *acc)
{
    for (size_t i = 0; i < n; i++) {
        size_t a = i >= half ? i - half : 0, b = i + half < n ? i + half : n - 1;
        double mt = 0, mw = 0;
        for (size_t k = a; k <= b; k++) {
            mt += t[k];
            mw += w[k];
        }
        mt /= (double)(b - a + 1);
        mw /= (double)(b - a + 1);
        double sxx = 0, sxy = 0;
        for (size_t k = a; k <= b; k++) {
            sxx += (t[k] - mt) * (t[k] - mt);
            sxy += (t[k] - mt) * (w[k] - mw);
        }
        acc[i] = sxx > 0 ? sxy / sxx : 0.0;
    }
}
