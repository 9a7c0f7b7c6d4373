/* acq_keycens.c - plain and interval-censored polynomial fits of key edges. */
#include "acq_keycens.h"

#include "acq_keycens_sys.h"
#include "acq_polysum.h"

#include <math.h>
#include <string.h>

#define LAMBDA 1e-4       /* weight of the distance from the mid-points inside intervals */
#define MAXIT 30           /* Newton steps at most */
#define NBIN 64            /* bins of the place within a sample (the gap's resolution) */
#define HF 1.02            /* the centre's intervals: h HF (a strictly feasible start) */
#define NREP 8             /* edges a warm start may leave outside, repaired */
#define FREP 2.0           /* by less than this times their half-width */
#define MAXREP 4           /* steps of the repair at most (an empty set: many) */
#define WREP 1.02           /* the widened intervals: the edge this close to their end */
#define TOLT 1e-4          /* samples: the centre's mark time is found to this */


/* Each of the small solves below is written once for any nc and instantiated for nc =
 * 1..4 (INLINE and a switch on nc): the compiler then unrolls the loops of each, with the
 * same operations in the same order (the same numbers), a third of the instructions. */
#define INLINE static inline __attribute__((always_inline))
#define BY_NC(nc, call)                                                                 \
    switch (nc) {                                                                       \
    case 4: call(4); break;                                                             \
    case 3: call(3); break;                                                             \
    case 2: call(2); break;                                                             \
    default: call(1); break;                                                            \
    }

/* The Cholesky factor L (nc x nc) of A_rs = S[r + s]. 0, or -1 if A is singular. */
INLINE int cholesky_n(const double S[7], int nc, double L[4][4])
{
    for (int r = 0; r < nc; r++)
        for (int s = 0; s <= r; s++) {
            double v = S[r + s];
            for (int j = 0; j < s; j++)
                v -= L[r][j] * L[s][j];
            if (r == s) {
                if (!(v > 1e-12 * S[2 * r]))
                    return -1;
                L[r][r] = sqrt(v);
            } else {
                L[r][s] = v / L[s][s];
            }
        }
    return 0;
}

static int cholesky(const double S[7], int nc, double L[4][4])
{
    int rc = -1;
#define CHOL(n) rc = cholesky_n(S, n, L)
    BY_NC(nc, CHOL)
#undef CHOL
    return rc;
}

/* The normal equations A c = b, A_rs = S[r + s] (r, s <= deg), by Cholesky; *h00 =
 * [A^-1]_00. 0, or -1 if singular. */
INLINE int solve_normal_n(const double S[7], const double b[4], int nc, double c[4],
                          double *h00)
{
    double L[4][4] = { { 0 } };
    if (cholesky_n(S, nc, L) != 0)                 /* A = L L' */
        return -1;
    double z[4], e[4] = { 1, 0, 0, 0 };
    for (int pass = 0; pass < 2; pass++) {         /* solve for b, then for e0 */
        const double *rhs = pass ? e : b;
        for (int r = 0; r < nc; r++) {
            double v = rhs[r];
            for (int j = 0; j < r; j++)
                v -= L[r][j] * z[j];
            z[r] = v / L[r][r];
        }
        for (int r = nc - 1; r >= 0; r--) {
            double v = z[r];
            for (int j = r + 1; j < nc; j++)
                v -= L[j][r] * z[j];
            z[r] = v / L[r][r];
        }
        if (pass)
            *h00 = z[0];
        else
            for (int j = 0; j < 4; j++)
                c[j] = j < nc ? z[j] : 0.0;
    }
    return 0;
}

static int solve_normal(const double S[7], const double b[4], int deg, double c[4],
                        double *h00)
{
    int rc = -1;
#define SOLVE(n) rc = solve_normal_n(S, b, n, c, h00)
    BY_NC(deg + 1, SOLVE)
#undef SOLVE
    return rc;
}

int acq_keycens_polyfit(const double *u, const double *y, const double *w, size_t m,
                        int deg, double c[4], double *h00)
{
    double S[7] = { 0 }, b[4] = { 0 };
    acq_polysum(u, y, w, m, deg + 1, S, b);     /* the moments sum w u^j, sum w y u^j */
    return solve_normal(S, b, deg, c, h00);
}

int acq_keycens_solve(const double S[7], const double b[4], int deg, double c[4],
                      double *h00)
{
    return solve_normal(S, b, deg, c, h00);
}

int acq_keycens_chol(const double S[7], int deg, double L[4][4])
{
    memset(L, 0, 16 * sizeof L[0][0]);
    return cholesky(S, deg + 1, L);
}

double acq_keycens_leverage_chol(const double L[4][4], int deg, double x)
{
    const int nc = deg + 1;
    double z[4], p = 1.0, lev = 0.0;
    for (int r = 0; r < nc; r++, p *= x) {         /* x' A^-1 x = |L^-1 x|^2 */
        double v = p;
        for (int j = 0; j < r; j++)
            v -= L[r][j] * z[j];
        z[r] = v / L[r][r];
        lev += z[r] * z[r];
    }
    return lev;
}

double acq_keycens_leverage(const double S[7], int deg, double x)
{
    double L[4][4];
    if (acq_keycens_chol(S, deg, L) != 0)
        return NAN;
    return acq_keycens_leverage_chol(L, deg, x);
}

static double pval(const double c[4], double u)
{
    return c[0] + u * (c[1] + u * (c[2] + u * c[3]));
}

static double pder(const double c[4], double u)
{
    return c[1] + u * (2.0 * c[2] + u * 3.0 * c[3]);
}

/* The loss at c (sum over the edges), and each edge's time offset delta_i, its slope
 * d_i; INFINITY if the curve does not rise at an edge. */
static double loss(const double *u, const double *y, size_t m, double h, const double c[4],
                   double *delta, double *d)
{
    const int bad = acq_keycens_sys_delta(u, y, m, c, delta, d, ACQ_KEYCENS_SYS_AUTO);
    if (bad)
        return INFINITY;
    double s = 0;                                   /* in the order of the edges */
    for (size_t i = 0; i < m; i++) {
        double a = fabs(delta[i]), o = a > h ? a - h : 0.0;
        s += o * o + LAMBDA * delta[i] * delta[i];
    }
    return s;
}

/* The centre's Newton system at c (acq_keycens_sys.h): the moments S, the right-hand
 * side rhs of the step's normal equations, the least slack. 0, or -1 if an edge is not
 * strictly inside. */
static int newton_system(const double *u, const double *y, const double *hd, size_t m,
                         const double c[4], double S[7], double rhs[4], double *slack)
{
    return acq_keycens_sys(u, y, hd, m, c, S, rhs, slack, ACQ_KEYCENS_SYS_AUTO);
}

/* 1 if the Newton step dc from c (decrement lam, [H''^-1]_00 = h00) leaves the mark's
 * time, the root of p near u = 0, within tol (u units) of the centre's, so that no
 * further evaluation is needed: the barrier is self-concordant, so after a full step the
 * decrement is at most q = (lam / (1 - lam))^2 and the distance to the centre in the
 * Hessian's norm at most q / (1 - q); c0 moves by at most that times sqrt(h00), the root
 * by that over the slope c1 (a factor 2 for the Hessian's change over the step and the
 * root's place next to u = 0). And the step must keep every edge strictly inside: its
 * largest change of a residual, sum |dc_j| umax^j (umax the largest |u_i|), below the
 * least slack. */
static int step_is_last(const double c[4], const double dc[4], double lam, double h00,
                        double umax, double slack, double tol)
{
    if (!(lam < 0.25) || !(c[1] > 0))
        return 0;
    double q = lam / (1.0 - lam);
    q *= q;
    double de = fabs(dc[0]) + umax * (fabs(dc[1]) + umax * (fabs(dc[2]) + umax * fabs(dc[3])));
    return 2.0 * q / (1.0 - q) * sqrt(fabs(h00)) < tol * c[1] && de < 0.5 * slack;
}

/* The Newton step dc at the point whose system is S, rhs: its decrement squared lam2
 * (dc' H'' dc = dc' rhs) and h00 = [H''^-1]_00. 0, or -1 if H'' is singular. */
static int newton_step(const double S[7], const double rhs[4], int deg, double dc[4],
                       double *lam2, double *h00)
{
    if (solve_normal(S, rhs, deg, dc, h00) != 0)
        return -1;
    double l = 0;
    for (int j = 0; j < 4; j++)
        l += dc[j] * rhs[j];
    *lam2 = fmax(l, 0.0);
    return 0;
}

/* The analytic centre of {|e_i| < hd_i}: the minimum of the barrier
 * -sum_i log(hd_i - e_i) + log(hd_i + e_i), from the strictly feasible c, by Newton;
 * until the mark's time is known to tol (u units, step_is_last: the last step is taken
 * without evaluating the system after it), or lambda^2 < 1e-10. The full step is tried
 * first and kept if it leaves every edge strictly inside and its own decrement is
 * smaller (from a warm start the barrier is nearly quadratic: 1.6 evaluations a centre
 * fewer than with the damping); else the step is damped as for a self-concordant
 * barrier (1 / (1 + lambda) while lambda >= 1/4) and halved while an edge would leave
 * its interval. The stopping bound holds at any point, so the path only changes where
 * within tol the centre is found. 0, or -1 if c is not strictly feasible. */
static int centre(const double *u, const double *y, const double *hd, size_t m, int deg,
                  double tol, double c[4])
{
    double S[7], rhs[4], slack, dc[4], lam2, h00;
    const double umax = m ? fmax(fabs(u[0]), fabs(u[m - 1])) : 0.0;
    if (newton_system(u, y, hd, m, c, S, rhs, &slack) != 0)
        return -1;
    if (newton_step(S, rhs, deg, dc, &lam2, &h00) != 0)
        return 0;
    for (int it = 0; it < MAXIT; it++) {
        if (step_is_last(c, dc, sqrt(lam2), h00, umax, slack, tol)) {
            for (int j = 0; j < 4; j++)
                c[j] += dc[j];
            return 0;
        }
        double cn[4], Sn[7], rn[4], sn, dn[4], ln, hn;
        for (int j = 0; j < 4; j++)
            cn[j] = c[j] + dc[j];
        int ok = newton_system(u, y, hd, m, cn, Sn, rn, &sn) == 0 &&
                 newton_step(Sn, rn, deg, dn, &ln, &hn) == 0 && ln < lam2;
        double step = lam2 >= 0.0625 ? 1.0 / (1.0 + sqrt(lam2)) : 0.5;
        for (int ls = 0; ls < 40 && !ok; ls++, step *= 0.5) {
            for (int j = 0; j < 4; j++)
                cn[j] = c[j] + step * dc[j];
            ok = newton_system(u, y, hd, m, cn, Sn, rn, &sn) == 0;
            if (ok && newton_step(Sn, rn, deg, dn, &ln, &hn) != 0) {
                memcpy(c, cn, sizeof cn);
                return 0;
            }
        }
        if (!ok)
            return 0;
        const double lprev = lam2;
        memcpy(c, cn, sizeof cn);
        memcpy(S, Sn, sizeof Sn);
        memcpy(rhs, rn, sizeof rn);
        memcpy(dc, dn, sizeof dn);
        slack = sn, lam2 = ln, h00 = hn;
        if (lprev < 1e-10)
            break;
    }
    return 0;
}

/* 1 if every edge is strictly inside hd at c (|y_i - p(u_i)| < hd_i). */
static int inside(const double *u, const double *y, const double *hd, size_t m,
                  const double c[4])
{
    return acq_keycens_sys_inside(u, y, hd, m, c, ACQ_KEYCENS_SYS_AUTO);
}

/* A warm start c that leaves a few edges (at most NREP) outside their intervals hd, by
 * less than FREP times their half-width (the newest edges of a window whose cubic the
 * last one extrapolates: 7 % of the windows of a long run-up), moved inside: Newton on
 * the barrier of the intervals with those edges' widened to 1.5 |e_i| (c strictly
 * inside them), the full step halved until it stays inside, the widened ones narrowed
 * again after each step, until every edge is inside its own interval. A cheap start
 * for the centring (2 or 3 evaluations of its system) instead of the flat-bottomed
 * loss's minimum (about 12 passes over the edges). hr: m doubles. 0 with c strictly
 * inside hd, or -1 (c unchanged). */
static int repair(const double *u, const double *y, const double *hd, size_t m, int deg,
                  double c[4], double *hr)
{
    size_t out[NREP];
    int nv = 0;
    double over0 = 0;                               /* the largest excess, of hd */
    for (size_t i = 0; i < m; i++) {
        const double e = fabs(y[i] - pval(c, u[i]));
        hr[i] = hd[i];
        if (!(e < hd[i])) {
            if (nv == NREP || !(e < FREP * hd[i]))
                return -1;
            out[nv++] = i;
            over0 = fmax(over0, e / hd[i] - 1.0);
            hr[i] = WREP * e;
        }
    }
    double x[4];
    memcpy(x, c, sizeof x);
    for (int it = 0; it < MAXREP; it++) {
        double S[7], rhs[4], slack, dc[4], lam2, h00, xn[4];
        if (newton_system(u, y, hr, m, x, S, rhs, &slack) != 0 ||
            newton_step(S, rhs, deg, dc, &lam2, &h00) != 0)
            return -1;
        double step = 1.0;
        int ok = 0;
        for (int ls = 0; ls < 40 && !ok; ls++, step *= 0.5) {
            for (int j = 0; j < 4; j++)
                xn[j] = x[j] + step * dc[j];
            ok = inside(u, y, hr, m, xn);
        }
        if (!ok)
            return -1;
        memcpy(x, xn, sizeof x);
        int left = 0;                               /* the widened ones narrowed again */
        double over = 0;
        for (int v = 0; v < nv; v++) {
            const size_t i = out[v];
            const double e = fabs(y[i] - pval(x, u[i]));
            left += !(e < hd[i]);
            over = fmax(over, e / hd[i] - 1.0);
            hr[i] = e < hd[i] ? hd[i] : WREP * e;
        }
        if (!left) {
            memcpy(c, x, sizeof x);
            return 0;
        }
        if (!(over < 0.9 * over0))                  /* no progress: the set may be empty */
            return -1;
        over0 = over;
    }
    return -1;
}

/* The flat-bottomed loss's minimum by Newton on the pieces: with the edges outside their
 * intervals as the active set, the loss is the quadratic sum_i w_i (delta_i - s_i)^2
 * (inside: w = lambda, s = 0; outside: w = 1 + lambda, s = h sign(delta_i) /
 * (1 + lambda)), delta_i linear in c through the slope d_i: a weighted fit of
 * y_i - s_i d_i with weights w_i / d_i^2. Repeated until the active set stays; the best
 * iterate is kept in c. 0, or -1 if c does not rise at every edge. */
static int flat_bottom(const double *u, const double *y, size_t m, int deg, double h,
                       double c[4], double *delta, double *d, double *wt)
{
    double best[4], cur[4];
    memcpy(cur, c, sizeof cur);
    double fbest = loss(u, y, m, h, cur, delta, d);
    if (!isfinite(fbest))
        return -1;
    memcpy(best, cur, sizeof best);
    size_t nout_prev = (size_t)-1;
    double sig_prev = NAN;
    for (int it = 0; it < MAXIT; it++) {
        size_t nout = 0;
        double sig = 0;                             /* a signature of the active set */
        for (size_t i = 0; i < m; i++) {
            double a = fabs(delta[i]), w = LAMBDA, s = 0;
            if (a > h) {
                w = 1.0 + LAMBDA;
                s = h * (delta[i] > 0 ? 1.0 : -1.0) / (1.0 + LAMBDA);
                nout++;
                sig += (double)(i + 1) * (delta[i] > 0 ? 1.0 : -0.5);
            }
            wt[i] = w / (d[i] * d[i]);
            delta[i] = y[i] - s * d[i];             /* the target, in revolutions */
        }
        if (nout == nout_prev && sig == sig_prev)
            break;
        nout_prev = nout;
        sig_prev = sig;
        double h00;
        if (acq_keycens_polyfit(u, delta, wt, m, deg, cur, &h00) != 0)
            break;
        double fc = loss(u, y, m, h, cur, delta, d);
        if (!isfinite(fc))
            break;
        if (fc < fbest) {
            fbest = fc;
            memcpy(best, cur, sizeof best);
        }
    }
    memcpy(c, best, sizeof best);                   /* its loss was finite */
    return 0;
}

/* The intervals in revolutions, hd_i = HF h p'(u_i) (p = c), and the edges' places in
 * their samples against the straight line ls (ls[2], ls[3] 0: p' constant, a product
 * an edge) marked in bin; q: m doubles of scratch. Two passes: the arithmetic, which
 * the compiler runs two edges a vector instruction, then the bins (a store an edge);
 * the same numbers as one loop. 0, or -1 if p does not rise at an edge. */
static int places(const double *u, const double *y, size_t m, double h, const double c[4],
                  const double ls[4], double *hd, double *q, unsigned char bin[NBIN])
{
    const double hh = HF * h, c0 = ls[0], c1 = ls[1];
    int bad = 0;
    if (ls[2] == 0 && ls[3] == 0) {
        const double k1 = 1.0 / (2.0 * h * ls[1]);
        bad = acq_keycens_sys_places(u, y, m, hh, c, c0, c1, k1, hd, q,   /* pval(ls, u) */
                                     ACQ_KEYCENS_SYS_AUTO);   /* = c0 + u c1 exactly */
    } else {
        for (size_t i = 0; i < m; i++) {
            hd[i] = hh * pder(c, u[i]);
            bad |= !(hd[i] > 0);
            q[i] = ((y[i] - pval(ls, u[i])) / pder(ls, u[i]) + h) / (2.0 * h);
        }
    }
    if (bad)
        return -1;
    int filled = 0;                                 /* all bins full: no gap, done */
    for (size_t i = 0; i < m && filled < NBIN; i++) {
        double v = q[i];
        if (fabs(v) < 1e15) {                       /* on the circle: 0 and 1 meet */
            double t = (double)(long long)v;        /* floor(v), inline */
            v -= t - (v < t);
        }
        int b = (int)(v * NBIN);
        b = b < 0 ? 0 : b >= NBIN ? NBIN - 1 : b;
        filled += !bin[b];
        bin[b] = 1;
    }
    return 0;
}

int acq_keycens_fit(const double *u, const double *y, size_t m, int deg, double h,
                    const double *start, const double *line, double c[4], double *shift,
                    double *work)
{
    double *delta = work, *d = work + m, *hd = work + 2 * m, *wt = work + 3 * m, cc[4];
    if (!(h > 0))
        return -1;
    const double tol = TOLT * 2.0 * h;
    double ls[4] = { 0 }, h00;                      /* the straight line: places below */
    if (line)
        ls[0] = line[0], ls[1] = line[1];
    else if (acq_keycens_polyfit(u, y, NULL, m, 1, ls, &h00) != 0)
        ls[1] = 0;
    if (!(ls[1] > 0))
        memcpy(ls, c, sizeof ls);
    unsigned char bin[NBIN] = { 0 };                /* the edges' places in their samples */
    if (places(u, y, m, h, c, ls, hd, delta, bin) != 0)
        return -1;
    memcpy(cc, start ? start : c, sizeof cc);
    int done = start && centre(u, y, hd, m, deg, tol, cc) == 0;
    if (!done && start && repair(u, y, hd, m, deg, cc, d) == 0)
        done = centre(u, y, hd, m, deg, tol, cc) == 0;
    if (!done) {
        memcpy(cc, start ? start : c, sizeof cc);
        if (flat_bottom(u, y, m, deg, h, cc, delta, d, wt) != 0) {
            memcpy(cc, c, sizeof cc);                 /* a start that did not rise */
            if (!start || flat_bottom(u, y, m, deg, h, cc, delta, d, wt) != 0)
                return -1;
        }
        double cf[4];                               /* exact edges: the centre */
        memcpy(cf, cc, sizeof cf);
        if (inside(u, y, hd, m, cf) && centre(u, y, hd, m, deg, tol, cf) == 0)
            memcpy(cc, cf, sizeof cc);
    }
    memcpy(c, cc, sizeof cc);
    int run = 0, best = 0;
    for (int b = 0; b < 2 * NBIN; b++) {            /* the longest run of empty bins */
        run = bin[b % NBIN] ? 0 : run + 1;
        best = run > best ? run : best;
    }
    *shift = 2.0 * h * fmin(1.0, (double)(best + 1) / NBIN);
    return 0;
}
