/* ident_match_fixed.c - Method 1, the outer fixed point (ident_match.h, step 3): the
 * next ki by a Newton step on G(ki) = F(ki) - ki.
 *
 * A pass solves every run's ke at the current ki (the damping ki kd and the PID's
 * dynamic terms in the model depend on it), the ke line then gives F(ki), the fitted
 * ki. Plain iteration ki <- F(ki) oscillates (dF/dki -0.1 to -0.5 on the thesis rig: a
 * larger ki damps the modes more, the matched ke move and the fitted slope drops), and
 * under-relaxed it crawls: 15 passes were not enough on three 25 s run-ups, and the
 * per-run solve's jitter then decides when it stops. Each run's solve gives its
 * sensitivity S_j,ab = d ke_a / d ki_b (ident_match_gn.c), so the derivative of F is
 * known: D_ab = sum_j a_j,a S_j,ab with a_j,a = (kp_j - m)/Sxx the weight of ke_j in the
 * fitted slope of axis a. The step solves (I - D) d = F(ki) - ki over the separable axes
 * (the others keep their ki); F is nearly linear in ki, so one or two steps reach the
 * fixed point. Where a sensitivity is missing, or I - D is near singular, the axis
 * falls back to the under-relaxed step d = RELAX (F - ki). The next pass starts each
 * run at ke + S d, where its solution will be. */
#include <math.h>

#include "ident_match_ctx.h"

#define RELAX 0.6           /* the fallback: under-relaxation of the plain iteration */
#define MAX_STEP 0.1        /* largest step, relative to ki */

/* D of axis a against ki_b (NaN if a run lacks its sensitivity) */
static double slope(const ident_match_result *res, int a, int b)
{
    size_t n = res->npairs[a];
    double m = 0, sxx = 0, d = 0;
    for (size_t k = 0; k < n; k++)
        m += res->pairs[a][k].kp;
    m /= (double)n;
    for (size_t k = 0; k < n; k++)
        sxx += (res->pairs[a][k].kp - m) * (res->pairs[a][k].kp - m);
    for (size_t k = 0; k < n; k++)
        d += (res->pairs[a][k].kp - m) / sxx * res->run[res->pair_run[a][k]].sens[a][b];
    return d;
}

int ident_match_fixed_step(mctx *c, double ki[2], double step[2])
{
    ident_match_result *res = c->res;
    int sep[2], newton = 1;
    double r[2] = { 0, 0 }, D[2][2] = { { 0, 0 }, { 0, 0 } };
    for (int a = 0; a < 2; a++) {
        sep[a] = res->fit[a].separable && res->fit[a].ki > 0;
        step[a] = 0;
        if (sep[a])
            r[a] = res->fit[a].ki - ki[a];
    }
    for (int a = 0; a < 2; a++)
        for (int b = 0; b < 2; b++)
            if (sep[a] && sep[b]) {
                D[a][b] = slope(res, a, b);
                newton &= isfinite(D[a][b]);
            }
    double M[2][2] = { { 1 - D[0][0], -D[0][1] }, { -D[1][0], 1 - D[1][1] } };
    if (!sep[0])
        M[0][0] = 1, M[0][1] = M[1][0] = 0;
    if (!sep[1])
        M[1][1] = 1, M[0][1] = M[1][0] = 0;
    double det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    /* a slope of F near 1 (or above): the fixed point is not a contraction's, and the
     * Newton step would be a large extrapolation */
    if (!(det > 0.2) || !(M[0][0] > 0.2) || !(M[1][1] > 0.2))
        newton = 0;
    for (int a = 0; a < 2; a++) {
        if (!sep[a])
            continue;
        step[a] = newton ? (M[1 - a][1 - a] * r[a] - M[a][1 - a] * r[1 - a]) / det
                         : RELAX * r[a];
        step[a] = fmax(fmin(step[a], MAX_STEP * ki[a]), -MAX_STEP * ki[a]);
    }
    for (size_t j = 0; j < c->pb->nrun; j++)
        for (int a = 0; a < 2; a++) {
            ident_match_run *mr = &res->run[j];
            double dke = 0;
            for (int b = 0; b < 2; b++)
                if (step[b] != 0 && isfinite(mr->sens[a][b]))
                    dke += mr->sens[a][b] * step[b];
            if (isfinite(mr->ke[a]))
                mr->ke[a] += dke;
        }
    for (int a = 0; a < 2; a++)
        ki[a] += step[a];
    return newton;
}
