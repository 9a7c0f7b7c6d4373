/* critspeed_smooth.c - the peak finder's local quadratic smoothing, fitted window by
 * window or by running sums (critspeed_smooth.h). */
#include "critspeed_smooth.h"

#include <math.h>
#include <string.h>

/* determinant of the symmetric-layout 3x3 matrix A */
static double det3(const double A[3][3])
{
    return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
           A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
           A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

/* [S0 S1 S2; S1 S2 S3; S2 S3 S4] c = T by Cramer's rule (3x3, well scaled); only c[0]
 * when all is 0. 0 if singular. */
static int solve_normal(const double S[5], const double T[3], double c[3], int all)
{
    double A[3][3] = { { S[0], S[1], S[2] }, { S[1], S[2], S[3] }, { S[2], S[3], S[4] } };
    double det = det3(A);
    double scale = fabs(S[0] * S[2] * S[4]) + 1e-300;
    if (!(fabs(det) > 1e-12 * scale))
        return 0;
    for (int j = 0; j < (all ? 3 : 1); j++) {
        double B[3][3];
        memcpy(B, A, sizeof B);
        for (int i = 0; i < 3; i++)
            B[i][j] = T[i];
        c[j] = det3(B) / det;
    }
    return 1;
}

int critspeed_smooth_quad(const double *d, const double *y, size_t n, double c[3])
{
    double S[5] = { 0 }, T[3] = { 0 };
    for (size_t k = 0; k < n; k++) {
        double p = 1;
        for (int e = 0; e < 5; e++, p *= d[k])
            S[e] += p;
        T[0] += y[k];
        T[1] += y[k] * d[k];
        T[2] += y[k] * d[k] * d[k];
    }
    return solve_normal(S, T, c, 1);
}

/* The window [lo, hi] of point j widened to 5 points (nearest first) and fitted directly:
 * the smoothed value; *nk its points. */
static double fit_window(const double *w, const double *a, size_t m, double hw, size_t j,
                         size_t lo, size_t hi, double *tmp, size_t *nk)
{
    while (hi - lo + 1 < 5) {          /* at least 5 points */
        if (lo > 0 && (hi + 1 >= m || w[j] - w[lo - 1] <= w[hi + 1] - w[j]))
            lo--;
        else if (hi + 1 < m)
            hi++;
        else
            break;
    }
    size_t n = hi - lo + 1;
    double *d = tmp, *y = tmp + n, c[3];
    for (size_t k = 0; k < n; k++) {
        d[k] = (w[lo + k] - w[j]) / hw;
        y[k] = a[lo + k];
    }
    *nk = n;
    return critspeed_smooth_quad(d, y, n, c) ? c[0] : a[j];
}

void critspeed_smooth_direct(const double *w, const double *a, size_t m, double hw,
                             double *tmp, double *as, double *npts)
{
    double cnt = 0;
    for (size_t j = 0; j < m; j++) {
        size_t lo = j, hi = j, nk;
        while (lo > 0 && w[j] - w[lo - 1] <= hw)
            lo--;
        while (hi + 1 < m && w[hi + 1] - w[j] <= hw)
            hi++;
        as[j] = fit_window(w, a, m, hw, j, lo, hi, tmp, &nk);
        cnt += (double)nk;
    }
    if (npts)
        *npts = cnt;
}

/* running sums of v^e and y v^e over the points [lo, hi], v = (w - c) / hw */
typedef struct run_sums {
    double c, S[5], T[3];
    size_t lo, hi;      /* hi < lo: empty */
} run_sums;

static void sums_add(run_sums *r, double w, double y, double hw, double sign)
{
    double v = (w - r->c) / hw, v2 = v * v;
    r->S[0] += sign;
    r->S[1] += sign * v;
    r->S[2] += sign * v2;
    r->S[3] += sign * v2 * v;
    r->S[4] += sign * v2 * v2;
    r->T[0] += sign * y;
    r->T[1] += sign * y * v;
    r->T[2] += sign * y * v2;
}

/* the sums about anchor w[j] over [lo, hi], afresh */
static void sums_reset(run_sums *r, const double *w, const double *a, double hw, size_t j,
                       size_t lo, size_t hi)
{
    memset(r, 0, sizeof *r);
    r->c = w[j];
    r->lo = lo;
    r->hi = hi;
    for (size_t k = lo; k <= hi; k++)
        sums_add(r, w[k], a[k], hw, 1.0);
}

/* the fit at d = v - dl (dl = (w_j - c) / hw) from the sums; 0 if near-singular */
static int sums_fit(const run_sums *r, double dl, double *c0)
{
    const double *S = r->S, *T = r->T, d2 = dl * dl;
    double Sd[5] = { S[0], S[1] - dl * S[0], S[2] - 2 * dl * S[1] + d2 * S[0],
                     S[3] - 3 * dl * S[2] + 3 * d2 * S[1] - d2 * dl * S[0],
                     S[4] - 4 * dl * S[3] + 6 * d2 * S[2] - 4 * d2 * dl * S[1] +
                         d2 * d2 * S[0] };
    double Td[3] = { T[0], T[1] - dl * T[0], T[2] - 2 * dl * T[1] + d2 * T[0] };
    double c[3];
    if (!solve_normal(Sd, Td, c, 0))
        return 0;
    *c0 = c[0];
    return 1;
}

void critspeed_smooth(const double *w, const double *a, size_t m, double hw, double *tmp,
                      double *as, double *npts)
{
    double cnt = 0;
    run_sums r = { .lo = 1, .hi = 0 };
    size_t lo = 0, hi = 0;
    for (size_t j = 0; j < m; j++) {
        while (w[j] - w[lo] > hw)     /* the first point within hw below (lo <= j) */
            lo++;
        if (hi < j)
            hi = j;
        while (hi + 1 < m && w[hi + 1] - w[j] <= hw)
            hi++;
        size_t nk = hi - lo + 1;
        double v;
        if (nk < 5) {
            as[j] = fit_window(w, a, m, hw, j, lo, hi, tmp, &nk);
            cnt += (double)nk;
            continue;
        }
        if (r.hi < r.lo || lo > r.hi || !(w[j] - r.c <= hw)) {
            sums_reset(&r, w, a, hw, j, lo, hi);
        } else {
            while (r.hi < hi) {
                r.hi++;
                sums_add(&r, w[r.hi], a[r.hi], hw, 1.0);
            }
            while (r.lo < lo) {
                sums_add(&r, w[r.lo], a[r.lo], hw, -1.0);
                r.lo++;
            }
        }
        if (sums_fit(&r, (w[j] - r.c) / hw, &v))
            as[j] = v;
        else
            as[j] = fit_window(w, a, m, hw, j, lo, hi, tmp, &nk);
        cnt += (double)nk;
    }
    if (npts)
        *npts = cnt;
}
