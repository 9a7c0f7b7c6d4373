/* sim_gravity.c - the weight's load and the closed loop's static equilibrium
 * (sim_gravity.h). */
#include "sim_gravity.h"

#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "amb_base.h"

int sim_gravity_load(const fe_model *m, const double g[2], double *f)
{
    double *u = amb_calloc(m->ndof, sizeof *u);
    if (!u)
        return AMB_ENOMEM;
    for (size_t n = 0; n < m->nnode; n++) {
        u[4 * n] = g[0];
        u[4 * n + 1] = g[1];
    }
    fe_model_mult(m, 'M', u, f);
    amb_free(u);
    return AMB_OK;
}

void sim_gravity_axis_state(const closed_loop *cl, size_t j, const double *x, double *y,
                            double *d, double *i)
{
    size_t nq = cl->nq;
    const double *sr = cl->sens + j * nq, *br = cl->brg + j * nq;
    double yy = 0, dd = 0;
    for (size_t q = 0; q < nq; q++) {
        yy += sr[q] * x[q];
        dd += br[q] * x[q];
    }
    const amb_ctrl_ss *ss = &cl->ctrl[j];
    double ii = ss->D * yy;
    for (int q = 0; q < ss->n; q++)
        ii += ss->C[q] * x[cl->cofs[j] + (size_t)q];
    if (y)
        *y = yy;
    if (d)
        *d = dd;
    if (i)
        *i = ii;
}

/* rhs = -(bg + sum_j bf_j df_j(x)); df_j = f_nl(d, i) - (ki i + ks d). */
static void nl_rhs(const closed_loop *cl, const double *bg, const amb_nl *nl,
                   const double *bf, const double *x, double *rhs)
{
    size_t nx = cl->nx;
    for (size_t r = 0; r < nx; r++)
        rhs[r] = -bg[r];
    for (size_t j = 0; nl && j < cl->naxis; j++) {
        double d, i;
        sim_gravity_axis_state(cl, j, x, NULL, &d, &i);
        double df = amb_model_nl_force(&nl[j], d, i, NULL, NULL) -
                    (cl->ax[j].ki * i + cl->ax[j].ks * d);
        for (size_t r = 0; r < nx; r++)
            rhs[r] -= df * bf[j * nx + r];
    }
}

int sim_gravity_static(const closed_loop *cl, const double *bg, const amb_nl *nl,
                       const double *bf, double *xs)
{
    size_t nx = cl->nx;
    int rc = AMB_ENOMEM;
    double *a = amb_alloc(nx * nx, sizeof *a), *rhs = amb_alloc(nx, sizeof *rhs);
    lapack_int *piv = amb_alloc(nx, sizeof *piv);
    if (!a || !rhs || !piv)
        goto done;
    memcpy(a, cl->A0, nx * nx * sizeof *a);
    rc = AMB_ESINGULAR;
    if (LAPACKE_dgetrf(LAPACK_COL_MAJOR, (lapack_int)nx, (lapack_int)nx, a, (lapack_int)nx,
                       piv) != 0)
        goto done;
    memset(xs, 0, nx * sizeof *xs);
    /* linear: one solve; nonlinear: the fixed point, from the linear equilibrium */
    for (int it = 0; it < (nl ? 200 : 1); it++) {
        nl_rhs(cl, bg, it ? nl : NULL, bf, xs, rhs);
        if (LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', (lapack_int)nx, 1, a, (lapack_int)nx, piv,
                           rhs, (lapack_int)nx) != 0)
            goto done;
        double dmax = 0, xmax = 0;
        for (size_t r = 0; r < nx; r++) {
            double v = fabs(rhs[r] - xs[r]);
            dmax = v > dmax ? v : dmax;
            xmax = fabs(rhs[r]) > xmax ? fabs(rhs[r]) : xmax;
            xs[r] = rhs[r];
        }
        if (!isfinite(xmax))
            goto done;
        if (!nl || (it > 0 && dmax <= 1e-12 * xmax)) {
            rc = AMB_OK;
            goto done;
        }
    }
done:
    amb_free(a);
    amb_free(rhs);
    amb_free(piv);
    return rc;
}

sim_gravity *sim_gravity_free(sim_gravity *g)
{
    if (g) {
        amb_free(g->bg);
        amb_free(g->xs);
        amb_free(g->current);
        amb_free(g);
    }
    return NULL;
}

int sim_gravity_create(const fe_model *m, const fe_dense *d, const closed_loop *cl,
                       const amb_axis *ax, const double g[2], const amb_nl *nl,
                       const double *bf, sim_gravity **out, amb_diag *diag)
{
    *out = NULL;
    closed_loop *own = NULL;
    int rc;
    if (!cl) {
        closed_loop_opts co = { CLOSED_LOOP_CONTROLLER, 0, ax };
        if ((rc = closed_loop_create(d, m->desc, &co, &own, diag)) != AMB_OK)
            return rc;
        cl = own;
    }
    size_t nx = cl->nx;
    sim_gravity *s = amb_calloc(1, sizeof *s);
    double *f = amb_alloc(m->ndof, sizeof *f);
    rc = AMB_ENOMEM;
    if (!s || !f || !(s->bg = amb_alloc(nx, sizeof *s->bg)) ||
        !(s->xs = amb_alloc(nx, sizeof *s->xs)) ||
        !(s->current = amb_calloc(cl->naxis + 1, sizeof *s->current)) ||
        sim_gravity_load(m, g, f) != AMB_OK)
        goto done;
    s->nx = nx;
    double fx = 0, fy = 0;
    for (size_t n = 0; n < m->nnode; n++) {
        fx += f[4 * n];
        fy += f[4 * n + 1];
    }
    s->weight = hypot(fx, fy);
    closed_loop_force_input(cl, f, s->bg);
    rc = sim_gravity_static(cl, s->bg, nl, bf, s->xs);
    if (rc == AMB_ESINGULAR) {
        rc = amb_diag_set(diag, 0, 0, "no static equilibrium under the rotor's weight of "
                          "%.4g N (%s); expected bearings that carry it, or gravity off for a "
                          "vertical rotor", s->weight, nl ? "the force law's iteration "
                          "diverged" : "singular closed loop");
        goto done;
    }
    for (size_t j = 0; rc == AMB_OK && j < cl->naxis; j++)
        sim_gravity_axis_state(cl, j, s->xs, NULL, NULL, &s->current[j]);
done:
    closed_loop_free(own);
    amb_free(f);
    if (rc != AMB_OK)
        s = sim_gravity_free(s);
    *out = s;
    return rc;
}
