/* acq_keyfit_chi.c - bounds on a key window's residual variance from its moments. */
#include "acq_keyfit_chi.h"

#include <float.h>
#include <math.h>

/* The least and largest of p'(u) = c1 + 2 c2 u + 3 c3 u^2 over [a, b]: at the ends and,
 * if it lies inside, at the vertex. */
static void slope_range(const double c[4], double a, double b, double *dmin, double *dmax)
{
    const double da = c[1] + a * (2.0 * c[2] + a * 3.0 * c[3]);
    const double db = c[1] + b * (2.0 * c[2] + b * 3.0 * c[3]);
    *dmin = fmin(da, db);
    *dmax = fmax(da, db);
    if (c[3] != 0) {
        const double v = -c[2] / (3.0 * c[3]);
        if (v > a && v < b) {
            const double dv = c[1] + v * (2.0 * c[2] + v * 3.0 * c[3]);
            *dmin = fmin(*dmin, dv);
            *dmax = fmax(*dmax, dv);
        }
    }
}

int acq_keyfit_chi_bounds(const double S[7], const double b[4], double yy, size_t m, int deg,
                          const double c[4], double ulo, double uhi, double P, double *lo,
                          double *hi)
{
    const int nc = deg + 1, dof = (int)m - nc;
    if (deg < 1 || deg > 3 || dof < 1)
        return -1;
    /* sum (y - p)^2 = yy - 2 c'b + c'Sc, and what the rounding of the sums S, b (each a
     * sum of m terms in order: at most (m - 1) eps times the sum of the terms' sizes)
     * and of this formula can move it: |u|^k for odd k bounded by (u^(k-1) + u^(k+1)) / 2,
     * sum |y| |u|^r by sqrt(yy S_2r) */
    double cb = 0, cbabs = 0, csc = 0, cscabs = 0;
    for (int r = 0; r < nc; r++) {
        cb += c[r] * b[r];
        cbabs += fabs(c[r]) * sqrt(yy * S[2 * r]);
        for (int s = 0; s < nc; s++) {
            const int k = r + s;
            const double sabs = k % 2 ? 0.5 * (S[k - 1] + S[k + 1]) : S[k];
            csc += c[r] * c[s] * S[k];
            cscabs += fabs(c[r] * c[s]) * sabs;
        }
    }
    const double rr = yy - 2.0 * cb + csc;
    const double err = 4.0 * ((double)m + 16.0) * DBL_EPSILON * (yy + 2.0 * cbabs + cscabs);
    double dmin, dmax;
    slope_range(c, ulo, uhi, &dmin, &dmax);
    /* the residuals use c1 where p' is not > 0: no bound then */
    if (!(dmin > 0) || !isfinite(rr) || !isfinite(err) || !isfinite(dmax))
        return -1;
    const double k = P * P / (double)dof;
    *lo = fmax(rr - err, 0.0) * k / (dmax * dmax) * (1.0 - 1e-12);
    *hi = (rr + err) * k / (dmin * dmin) * (1.0 + 1e-12);
    return 0;
}
