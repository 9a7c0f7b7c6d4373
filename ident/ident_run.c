/* ident_run.c - model parameters of a run (ident_run.h). */
#include <math.h>
#include <stdlib.h>

#include "amb_base.h"
#include "ident_run.h"

void ident_run_axes(const rotor_desc *d, const ident_run *run, const double ki[2],
                    const double ks[2], amb_axis *ax)
{
    amb_model_axes(d, ax);
    for (size_t b = 0; b < d->namb; b++)
        for (int a = 0; a < 2; a++) {
            amb_axis *x = &ax[2 * b + a];
            x->ki = ki[a];
            x->ks = ks[a];
            x->pid = run->pid[a];
        }
}

/* dX/dtheta at set i from sets a..b (b - a >= 2): the slope at th[i] of a least-squares
 * cubic in theta - th[i] where there are 6 sets or more (the line of fewer is biased by
 * the curvature of a sharp peak: its third derivative times the window squared), else
 * of a line. */
static void slope_at(const double *th, const double complex *X, size_t a, size_t b, size_t i,
                     size_t nout, double complex *slope)
{
    int deg = b - a >= 5 ? 3 : 1, np = deg + 1;
    double G[16] = { 0 }, sc = 0;
    for (size_t k = a; k <= b; k++)
        sc = fmax(sc, fabs(th[k] - th[i]));
    for (size_t k = a; k <= b; k++) {
        double v = (th[k] - th[i]) / sc, p[4] = { 1, v, v * v, v * v * v };
        for (int r = 0; r < np; r++)
            for (int c = 0; c < np; c++)
                G[r * np + c] += p[r] * p[c];
    }
    /* row 1 of G^-1 by Gauss-Jordan on [G | e_1] (G symmetric positive definite) */
    double e[4] = { 0, 1, 0, 0 };
    for (int c = 0; c < np; c++) {
        double d = G[c * np + c];
        for (int k = 0; k < np; k++)
            G[c * np + k] /= d;
        e[c] /= d;
        for (int r2 = 0; r2 < np; r2++)
            if (r2 != c) {
                double f = G[r2 * np + c];
                for (int k = 0; k < np; k++)
                    G[r2 * np + k] -= f * G[c * np + k];
                e[r2] -= f * e[c];
            }
    }
    for (size_t cc = 0; cc < nout; cc++)
        slope[cc] = 0;
    for (size_t k = a; k <= b; k++) {
        double v = (th[k] - th[i]) / sc, p[4] = { 1, v, v * v, v * v * v }, wk = 0;
        for (int r = 0; r < np; r++)
            wk += e[r] * p[r];
        for (size_t cc = 0; cc < nout; cc++)
            slope[cc] += wk / sc * X[k * nout + cc];
    }
}

int ident_run_deleak(const double *speed, const double *t, double complex *X, size_t n,
                     size_t nout, size_t half)
{
    int rc = AMB_ENOMEM;
    if (n < 3)
        return AMB_OK;
    double *th = amb_alloc(n, sizeof *th), *dt = amb_alloc(n, sizeof *dt);
    double complex *slope = amb_alloc(n * nout, sizeof *slope);
    if (!th || !dt || !slope)
        goto done;
    th[0] = 0;
    for (size_t i = 1; i < n; i++) {
        th[i] = th[i - 1] + 0.5 * (speed[i] + speed[i - 1]) * (t[i] - t[i - 1]);
        dt[i - 1] = th[i] - th[i - 1];
    }
    /* median step (rad), by a partial sort of a copy */
    double med;
    {
        size_t m = n - 1;
        for (size_t a = 0; a < m; a++)          /* insertion sort: n is a few thousand */
            for (size_t b = a; b > 0 && dt[b - 1] > dt[b]; b--) {
                double x = dt[b];
                dt[b] = dt[b - 1];
                dt[b - 1] = x;
            }
        med = dt[m / 2];
    }
    for (size_t i = 0; i < n; i++) {
        size_t a = i, b = i;
        while (a > 0 && i - a < half && th[a] - th[a - 1] < 1.5 * med)
            a--;
        while (b + 1 < n && b - i < half && th[b + 1] - th[b] < 1.5 * med)
            b++;
        for (size_t c = 0; c < nout; c++)
            slope[i * nout + c] = 0;
        if (b - a < 2)
            continue;
        slope_at(th, X, a, b, i, nout, slope + i * nout);
    }
    for (size_t i = 0; i < n * nout; i++)
        X[i] -= 0.5 * I * conj(slope[i]);
    rc = AMB_OK;
done:
    amb_free(th);
    amb_free(dt);
    amb_free(slope);
    return rc;
}
