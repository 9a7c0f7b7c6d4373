/* acq_keyfit.c - angle marks from key edges by a local cubic fit; key faults. */
#include "acq_keyfit.h"

#include "acq_keycens.h"
#include "acq_keycens_sys.h"
#include "acq_keyfit_chi.h"
#include "acq_polysum.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI (2.0 * M_PI)
#define HMAX 150           /* revolutions each side of a mark, at most */
#define HMIN 3
#define LOOK 6.0           /* s, farthest edge from a mark in a window of HMAX */
#define DW 0.3             /* largest relative period change across a window */
#define BUFN (2 * HMAX + 24) /* edges kept: the window of the oldest pending mark + newer */
#define TRIM 64            /* edges no mark needs any more, moved out of the buffer at once */
#define NKEPT(f) ((f)->n - (f)->first)   /* the edges still needed */
#define NPRED 8            /* edges in the prediction of the next one */
#define TOLF 0.10          /* tolerance, fraction of a period */
#define TOLS 6.0           /* tolerance, samples */
#define DOUBLE_F 0.05      /* an extra edge this close (fraction of a period) is a double */
#define MAXMISS 3          /* most consecutive missed pulses repaired */
#define GRID_TOL 1e-6      /* samples: an edge this near the first's offset is on its grid */
#define STRIDE 8           /* a full window's fit gives this many marks: its own, the next */
#define HSTRIDE 60         /* revolutions each side at least, for a window to be reused */
#define CHI_MARGIN 1e-6    /* relative: the moments decide the window test this clear of it */
#define HUP 3              /* the window search starts this far above the last mark's width */

struct acq_keyfit {
    acq_keyfit_params p;
    long long hmax;        /* revolutions each side of a mark (p.window, <= HMAX) */
    double look;           /* s, LOOK scaled to hmax, plus half a sample */
    double t[BUFN + TRIM]; /* real edges of the current run, oldest first (the first
                              `first` of them no longer needed: moved out TRIM at a time) */
    long long k[BUFN + TRIM]; /* their revolution numbers */
    size_t n, first;
    long long knext;       /* next mark to emit */
    long long kbase;       /* revolution number of the next run's first edge */
    int run_started;       /* a mark of this run was emitted */
    double w1[NPRED];      /* the next edge's time from the last NPRED (predict) */
    int have_pred;         /* pred: the time the newest edge was checked against */
    double pred;
    acq_keyfit_mark *q;    /* ready marks */
    size_t qhead, qlen, qcap;
    acq_key_fault fault[ACQ_KEYFIT_MAX_FAULTS];
    size_t nfault;
    acq_keyfit_stats st;
    double ss;             /* s^2, sum of the scaled residuals */
    double ssh;            /* s^2, sum of the marks' squared shift ranges */
    int ws_ok, ws_deg;     /* the last censored fit of this run (a warm start): */
    double ws_c[4];        /*   its polynomial, about */
    long long ws_k;        /*   revolution ws_k at */
    double ws_tc, ws_P;    /*   s, time ws_tc, u in periods of ws_P s */
    long long hdw;         /* the width the last mark's period test passed at (0: none failed) */
    int sv_ok;             /* the last mark's fit, of a full symmetric window (STRIDE): */
    long long sv_k;        /*   its revolution */
    double sv_tc, sv_P;    /*   s, its time and period (u = (t - sv_tc) / sv_P) */
    double sv_c[4];        /*   revolutions, the fit (censored for a sampled step key) */
    double sv_cls[4];      /*   revolutions, its least-squares fit */
    double sv_L[4][4];     /*   the Cholesky factor of its moments (leverages) */
    int sv_Lok;            /*   0: they are singular */
    double sv_shift;       /*   s, the shift its marks' time is left open by */
    double wu[BUFN], wy[BUFN]; /* the last fit_window's u and y (periods, revolutions), */
    size_t w_lo, w_hi;     /*   of buffer edges w_lo..w_hi (w_hi < w_lo: none) */
    long long w_kc;        /*   about revolution w_kc at */
    double w_tc, w_P;      /*   s, time w_tc, in periods of w_P s */
    double grid;           /* samples, the first edge's offset from the sample grid */
    long long offgrid;     /* edges not at that offset (a key with sub-sample edges) */
};

static int polyfit(const double *u, const double *y, size_t m, int deg, double c[4],
                   double *h00)
{
    return acq_keycens_polyfit(u, y, NULL, m, deg, c, h00);
}

static double pval(const double c[4], double u)
{
    return c[0] + u * (c[1] + u * (c[2] + u * c[3]));
}

static double pder(const double c[4], double u)
{
    return c[1] + u * (2.0 * c[2] + u * 3.0 * c[3]);
}

int acq_keyfit_create(const acq_keyfit_params *p, acq_keyfit **out)
{
    *out = NULL;
    if (!p || !(p->min_speed > 0) || !isfinite(p->min_speed) || !(p->max_speed >= 0) ||
        !(p->fs_hz >= 0) || !isfinite(p->fs_hz) || !(p->window >= 0))
        return AMB_EINPUT;
    acq_keyfit *f = amb_calloc(1, sizeof *f);
    if (!f)
        return AMB_ENOMEM;
    f->p = *p;
    f->hmax = p->window >= 1 ? (long long)p->window : HMAX;
    f->hmax = f->hmax < HMIN ? HMIN : f->hmax > HMAX ? HMAX : f->hmax;
    /* half a sample more: the edges of a sampled key are whole samples apart, and LOOK
     * is a whole number of samples at every integer rate, so an edge could sit exactly on
     * the limit, where the least change of the input would move it in or out */
    f->look = LOOK * (double)f->hmax / HMAX + (p->fs_hz > 0 ? 0.5 / p->fs_hz : 0.0);
    f->st.scatter_s = NAN;
    for (int i = 0; i < NPRED; i++) {               /* the next edge's weights: the fit of */
        double u[NPRED], y[NPRED], c[4], h00;       /* the unit vector's i-th, at u = 1 */
        for (int l = 0; l < NPRED; l++)
            u[l] = (double)(l - (NPRED - 1)), y[l] = l == i;
        f->w1[i] = polyfit(u, y, NPRED, 2, c, &h00) == 0 ? pval(c, 1.0) : 0.0;
    }
    *out = f;
    return AMB_OK;
}

acq_keyfit *acq_keyfit_free(acq_keyfit *f)
{
    if (f) {
        amb_free(f->q);
        amb_free(f);
    }
    return NULL;
}

double acq_keyfit_lag_s(const acq_keyfit *f, double max_period)
{
    return f->look + 2.0 * max_period;
}

static void add_fault(acq_keyfit *f, double t, acq_key_fault_kind kind)
{
    f->st.nfault[kind]++;
    if (f->nfault < ACQ_KEYFIT_MAX_FAULTS)
        f->fault[f->nfault++] = (acq_key_fault){ t, kind };
}

static int push_mark(acq_keyfit *f, double t, long long k, double omega, int start)
{
    if (f->qhead > 0 && f->qhead + f->qlen == f->qcap) {
        memmove(f->q, f->q + f->qhead, f->qlen * sizeof *f->q);
        f->qhead = 0;
    }
    if (f->qhead + f->qlen == f->qcap) {
        size_t cap = f->qcap ? 2 * f->qcap : 64;
        acq_keyfit_mark *q = amb_realloc(f->q, cap, sizeof *q);
        if (!q)
            return AMB_ENOMEM;
        f->q = q;
        f->qcap = cap;
    }
    f->q[f->qhead + f->qlen++] = (acq_keyfit_mark){ t, k, omega, start };
    f->st.nknot++;
    return AMB_OK;
}

/* Period (s per revolution) next to buffer edge i. */
static double period_at(const acq_keyfit *f, size_t i)
{
    size_t a = i + 1 < f->n ? i : i - 1;
    return (f->t[a + 1] - f->t[a]) / (double)(f->k[a + 1] - f->k[a]);
}

/* The first buffer edge from i0 on where pred(i) holds, pred false then true along the
 * buffer (the edges' k and t increase), by bisection; f->n if none. */
#define FIRST_WHERE(f, i0, pred, out)                                                    \
    do {                                                                                 \
        size_t a_ = (i0), b_ = (f)->n;                                                   \
        while (a_ < b_) {                                                                \
            size_t i = a_ + (b_ - a_) / 2;                                               \
            if (pred)                                                                    \
                b_ = i;                                                                  \
            else                                                                         \
                a_ = i + 1;                                                              \
        }                                                                                \
        (out) = a_;                                                                      \
    } while (0)

/* Index of the buffer edge nearest revolution kc (the first of two as near) and an
 * estimate of kc's time. */
static size_t near_edge(const acq_keyfit *f, long long kc, double *tc)
{
    size_t best;
    FIRST_WHERE(f, f->first, f->k[i] >= kc, best);
    if (best == f->n ||
        (best > f->first && llabs(f->k[best - 1] - kc) <= llabs(f->k[best] - kc)))
        best = best > f->first ? best - 1 : f->first;
    *tc = f->t[best] + (double)(kc - f->k[best]) * (NKEPT(f) > 1 ? period_at(f, best) : 0.0);
    return best;
}

/* The window of revolution kc over revolutions kc + ka .. kc + kb: buffer edges lo..hi
 * in that range and within LOOK s of tc (both conditions hold on one run of the buffer,
 * whose k and t increase: its ends are found by bisection). 0, or -1 if fewer than two
 * edges are in it. */
static int window(const acq_keyfit *f, long long kc, double tc, long long ka, long long kb,
                  size_t *lo, size_t *hi)
{
    size_t a, b;   /* the first edge in range, the first one after it */
    FIRST_WHERE(f, f->first, f->k[i] - kc >= ka && !(f->t[i] - tc < -f->look), a);
    FIRST_WHERE(f, a, f->k[i] - kc > kb || f->t[i] - tc > f->look, b);
    if (a >= b) {
        *lo = f->n;
        *hi = 0;
        return -1;
    }
    *lo = a;
    *hi = b - 1;
    return *lo < *hi ? 0 : -1;
}

/* A window's least-squares fit about its mark. */
typedef struct wfit {
    double c[4];           /* revolutions, k - kc against u = (t - tc) / Pc */
    double S[7];           /* its moments sum u^j (acq_polysum): A_rs = S[r + s] */
    double b[4];           /*   and sum y u^j */
    double h00;            /* [A^-1]_00: the leverage of an edge at u = 0 */
    double yy;             /*   and sum y^2 */
    double s2;             /* s^2, the residual variance in time (try_window: where the
                              moments decided the test, the bound on its side); NaN: too
                              few edges */
    size_t lo, hi;         /* the buffer edges fitted */
    int deg;
} wfit;

/* Fit buffer edges lo..hi (hi > lo) with u = (t - tc)/Pc, y = k - kc: the degree from
 * their number (the residual variance: window_s2, or the moments' bounds). 0, or -1. */
static int fit_window(acq_keyfit *f, long long kc, double tc, double Pc, size_t lo,
                      size_t hi, wfit *w)
{
    double *u = f->wu, *y = f->wy, *c = w->c, yy = 0;
    const size_t m = hi - lo + 1;
    const double iP = 1.0 / Pc;
    f->w_lo = lo, f->w_hi = hi, f->w_kc = kc, f->w_tc = tc, f->w_P = Pc;
    acq_keycens_sys_scale(f->t + lo, m, tc, iP, u, ACQ_KEYCENS_SYS_AUTO);
    for (size_t i = 0; i < m; i++) {
        y[i] = (double)(f->k[lo + i] - kc);
        yy += y[i] * y[i];                          /* whole numbers: exact */
    }
    w->lo = lo, w->hi = hi, w->yy = yy, w->s2 = NAN;
    w->deg = m >= 6 ? 3 : m >= 3 ? 2 : 1;
    if (w->deg == 3)                                /* four lanes, AVX where it runs */
        acq_polysum_lanes(u, y, m, w->S, w->b, -1);
    else
        acq_polysum(u, y, NULL, m, w->deg + 1, w->S, w->b);
    if (acq_keycens_solve(w->S, w->b, w->deg, c, &w->h00) != 0 || !(c[1] > 0))
        return -1;
    return 0;
}

/* u and y of buffer edges lo..hi about (kc, tc, Pc) as fit_window forms them: its
 * arrays if its last fit was of these, else formed in the room u, y given. */
static void window_uy(const acq_keyfit *f, long long kc, double tc, double Pc, size_t lo,
                      size_t hi, double *u, double *y, const double **uo, const double **yo)
{
    if (f->w_lo == lo && f->w_hi == hi && f->w_kc == kc && f->w_tc == tc && f->w_P == Pc) {
        *uo = f->wu, *yo = f->wy;
        return;
    }
    const double iP = 1.0 / Pc;
    for (size_t i = 0; i + lo <= hi; i++) {
        u[i] = (f->t[lo + i] - tc) * iP;
        y[i] = (double)(f->k[lo + i] - kc);
    }
    *uo = u, *yo = y;
}

/* The residual variance of w's fit (s^2), edge by edge: the residual in revolutions to
 * time at the edge's own speed. At the mark's, the residuals far out in a window across
 * a large speed change came out up to DW too large, and the chi-square test then
 * rejected windows the key's scatter explains (the first marks of a run-up left on a
 * few edges, 0.2-0.4 sample off). Two lanes (even and odd edges), as in acq_keycens.c:
 * the same sum on every machine, two edges a vector instruction. */
static double window_s2(const acq_keyfit *f, long long kc, double tc, double Pc,
                        const wfit *w)
{
    double ub[BUFN], yb[BUFN];
    const double *c = w->c, *u, *y;
    const size_t m = w->hi - w->lo + 1;
    window_uy(f, kc, tc, Pc, w->lo, w->hi, ub, yb, &u, &y);
    double ss[2] = { 0, 0 };
    size_t i = 0;
    for (; i + 2 <= m; i += 2)
        for (int l = 0; l < 2; l++) {
            const double d = pder(c, u[i + l]);
            const double r = (y[i + l] - pval(c, u[i + l])) * Pc / (d > 0 ? d : c[1]);
            ss[l] += r * r;
        }
    for (; i < m; i++) {                            /* an odd edge at the end: lane 0 */
        const double d = pder(c, u[i]), r = (y[i] - pval(c, u[i])) * Pc / (d > 0 ? d : c[1]);
        ss[0] += r * r;
    }
    return (ss[0] + ss[1]) / (double)((int)m - w->deg - 1);
}

/* 1 if every edge so far lies on one sample grid: a sampled step (acq_keycens.h) */
static int gridded(const acq_keyfit *f)
{
    return f->p.fs_hz > 0 && f->offgrid == 0 && f->st.nedge >= 5;
}

/* The last censored fit p(u) about (ws_k, ws_tc, ws_P) in this mark's coordinates:
 * p(a + b v) - (kc - ws_k), a = (tc - ws_tc) / ws_P, b = Pc / ws_P. */
static void warm_start(const acq_keyfit *f, long long kc, double tc, double Pc, double s[4])
{
    const double *c = f->ws_c, a = (tc - f->ws_tc) / f->ws_P, b = Pc / f->ws_P;
    s[0] = c[0] + a * (c[1] + a * (c[2] + a * c[3])) - (double)(kc - f->ws_k);
    s[1] = b * (c[1] + a * (2.0 * c[2] + 3.0 * a * c[3]));
    s[2] = b * b * (c[2] + 3.0 * a * c[3]);
    s[3] = b * b * b * c[3];
}

/* A gridded key's window (fw, its least-squares fit in c): the interval-censored fit
 * instead (each edge within half a sample of its time), and the range of time shifts
 * (s) the samples leave open in *shift. */
static void censor(acq_keyfit *f, long long kc, double tc, double Pc, const wfit *fw,
                   double c[4], double *shift)
{
    double ub[BUFN], yb[BUFN], work[4 * BUFN], sh, s[4], line[4];
    const double *u, *y;
    const size_t m = fw->hi - fw->lo + 1;
    const int deg = fw->deg;
    if ((int)m < deg + 2)
        return;
    window_uy(f, kc, tc, Pc, fw->lo, fw->hi, ub, yb, &u, &y);
    const int warm = f->ws_ok && f->ws_deg == deg, haveline =
        acq_keycens_solve(fw->S, fw->b, 1, line, &sh) == 0;   /* the same moments */
    if (warm)
        warm_start(f, kc, tc, Pc, s);
    if (acq_keycens_fit(u, y, m, deg, 0.5 / (f->p.fs_hz * Pc), warm ? s : NULL,
                        haveline ? line : NULL, c, &sh, work) == 0) {
        *shift = sh * Pc;
        memcpy(f->ws_c, c, sizeof f->ws_c);
        f->ws_ok = 1, f->ws_deg = deg, f->ws_k = kc, f->ws_tc = tc, f->ws_P = Pc;
    }
}

static int cmp_dbl(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* The reference edge scatter (s) the windows are tested against: the estimate so far;
 * before there is one, the smaller of a sampled key's quantisation and the median
 * absolute fourth difference of the buffered edges (/0.6745/sqrt(70): noise alone gives
 * sigma, a smooth speed little, a kink only a few of them), so that exact edges are not
 * smoothed across a kink. A key whose every edge lies on one sample grid (a 0/5 V step
 * as the A/D samples it: each edge half a sample before the first high sample) is never
 * known better than its quantisation T/sqrt(12): that is then the floor. Below it, the
 * early estimate (a few edges of narrow windows; the fourth differences of whole
 * samples, often 0 while the period is near a whole number of samples) would reject
 * every wide window and leave the first marks of a run on a handful of edges, a few
 * tenths of a sample off (measured on a 40 rad/s^2 run-up at 5 kHz: 0.26 sample). */
static double scatter_ref(const acq_keyfit *f)
{
    double q = f->p.fs_hz > 0 ? 1.0 / (f->p.fs_hz * sqrt(12.0)) : INFINITY;
    if (f->st.nresid >= 10)
        return gridded(f) ? fmax(f->st.scatter_s, q) : f->st.scatter_s;
    if (gridded(f))
        return q;
    double d4[BUFN];
    size_t m = 0;
    for (size_t i = f->first; i + 4 < f->n; i++)
        if (f->k[i + 4] - f->k[i] == 4)
            d4[m++] = fabs(f->t[i + 4] - 4 * f->t[i + 3] + 6 * f->t[i + 2] -
                           4 * f->t[i + 1] + f->t[i]);
    double r = q;
    if (m >= 3) {
        qsort(d4, m, sizeof *d4, cmp_dbl);
        r = fmin(q, d4[m / 2] / 0.6745 / sqrt(70.0));
    }
    return isfinite(r) && r > 0 ? r : 1e-12;
}

/* Try the window kc + ka .. kc + kb: fit it; 1 if its residuals are no larger than the
 * key's scatter sref explains (chi-square at about 3 sigma) and (dw set) the fitted period
 * changes by at most DW Pc between its end edges, with the fit and its
 * residual variance in w (exact set: summed edge by edge; else decided from the fit's
 * moments where their bounds lie clear of the threshold, acq_keyfit_chi.h). 0 if it fails the chi-square test, -2 the period's, -1 if it
 * cannot be fitted. The period
 * is the fit's, not a difference of two edges: those of a sampled key are whole samples,
 * and a test of whole samples against DW Pc can sit exactly on its threshold, where the
 * least change of the input would flip the window. */
static int try_window(acq_keyfit *f, long long kc, double tc, double Pc, long long ka,
                      long long kb, double sref, int dw, int exact, wfit *w)
{
    size_t lo, hi;
    if (window(f, kc, tc, ka, kb, &lo, &hi) != 0 || fit_window(f, kc, tc, Pc, lo, hi, w) != 0)
        return -1;
    if (dw) {
        double dl = pder(w->c, (f->t[lo] - tc) / Pc), dh = pder(w->c, (f->t[hi] - tc) / Pc);
        if (!(dl > 0 && dh > 0) || fabs(Pc / dh - Pc / dl) > DW * Pc)
            return -2;
    }
    const size_t m = hi - lo + 1;
    if ((int)m - w->deg - 1 < 3)
        return 1;                                   /* too few edges to test */
    double dof = (double)m - w->deg - 1, blo, bhi, iP = 1.0 / Pc;
    const double thr = sref * sref * (1.0 + 3.0 * sqrt(2.0 / dof)) + 1e-26;
    if (!exact && acq_keyfit_chi_bounds(w->S, w->b, w->yy, m, w->deg, w->c,
                                        (f->t[lo] - tc) * iP, (f->t[hi] - tc) * iP, Pc,
                                        &blo, &bhi) == 0) {
        if (bhi <= thr * (1.0 - CHI_MARGIN))        /* decided by the moments */
            return w->s2 = bhi, 1;
        if (blo > thr * (1.0 + CHI_MARGIN))
            return w->s2 = blo, 0;
    }
    w->s2 = window_s2(f, kc, tc, Pc, w);
    return w->s2 <= thr;
}

/* The root of p near x0 (periods) by Newton, in *x: 1, or 0 if there is none within a
 * period of x0 where p rises. */
static int mark_root(const double c[4], double x0, double *x)
{
    double v = x0;
    for (int it = 0; it < 30; it++) {
        double d = pder(c, v), dx = d > 0 ? pval(c, v) / d : 0;
        v -= dx;
        if (!(fabs(dx) > 1e-13))
            break;
    }
    *x = v;
    return pder(c, v) > 0 && fabs(v - x0) < 1.0;
}

/* The edge's residual from its least-squares fit cls (s, in *r) and its leverage lev: a
 * term of the scatter estimate (acq_keyfit_stats.scatter_s). */
static void add_resid(acq_keyfit *f, double r, double lev)
{
    f->ss += r * r / (1.0 - lev);
    f->st.nresid++;
    f->st.scatter_s = sqrt(f->ss / (double)f->st.nresid);
}

/* Queue the mark of revolution kc at tk (s), speed w (rad/s), whose time the key's
 * sampling leaves open by shift (s). */
static int finish_mark(acq_keyfit *f, double tk, long long kc, double w, double shift)
{
    f->ssh += shift * shift;
    f->st.nloose += shift * f->p.fs_hz > 0.5;
    f->st.angle_sd_s = sqrt(f->ssh / 12.0 / (double)(f->st.nknot + 1));
    int start = !f->run_started;
    f->run_started = 1;
    return push_mark(f, tk, kc, w, start);
}

/* The mark of revolution kc from the last mark's fit (a full window symmetric about it,
 * STRIDE - 1 revolutions or fewer back): the root of p(u) = kc - sv_k next to kc's edge
 * (or estimate) at tc; real: the edge is in the buffer at ic (its residual and leverage
 * in the fit go into the scatter estimate). */
static int reuse_mark(acq_keyfit *f, long long kc, double tc, size_t ic, int real, double Pc)
{
    const double j = (double)(kc - f->sv_k), x0 = (tc - f->sv_tc) / f->sv_P;
    double c[4] = { f->sv_c[0] - j, f->sv_c[1], f->sv_c[2], f->sv_c[3] }, x;
    double tk = tc, w = TWO_PI / Pc;
    if (mark_root(c, x0, &x)) {
        tk = f->sv_tc + x * f->sv_P;
        w = TWO_PI * pder(c, x) / f->sv_P;
    }
    if (real) {
        const double *cl = f->sv_cls, u = (f->t[ic] - f->sv_tc) / f->sv_P;
        double lev = f->sv_Lok ? acq_keycens_leverage_chol(f->sv_L, 3, u) : NAN;
        double d = pder(cl, u);
        if (lev < 0.95 && d > 0)
            add_resid(f, (j - pval(cl, u)) / d * f->sv_P, lev);
    }
    return finish_mark(f, tk, kc, w, f->sv_shift);
}

/* The widest symmetric window at most h0 whose period test passes: h0 if it passes
 * there (or cannot be fitted), else found by bisection down to HMIN + 1 (the period's
 * change across a window grows with its width, so the widths above one that fails fail
 * too): the width the search of search_window, one width at a time, would first reach
 * with a passing test, for about 7 fits instead of one a width (a fast run-up from the
 * widest window: up to 100 fits a mark). If it tried h0 and the test passed, its
 * result in *r0 and *w0 (else *r0 is -3). */
static long long widest_dw(acq_keyfit *f, long long kc, double tc, double Pc,
                           long long h0, double sref, int *r0, wfit *w0)
{
    wfit w;
    *r0 = -3;
    if (h0 <= HMIN + 1 || (*r0 = try_window(f, kc, tc, Pc, -h0, h0, sref, 1, 0, w0)) != -2)
        return h0;
    long long a = HMIN, b = h0;                     /* the test fails at b */
    while (b - a > 1) {
        const long long h = a + (b - a) / 2;
        if (try_window(f, kc, tc, Pc, -h, h, sref, h > HMIN, 0, &w) == -2)
            b = h;
        else
            a = h;
    }
    return a;
}

/* The window of mark kc: the widest (half-width h <= HMAX revolutions) whose period
 * changes by at most DW and whose residuals the key's scatter explains; a kink in the
 * speed curve (an acceleration step) shows as residuals: then the windows of the same
 * size on one side of the mark are tried (the kink may lie on the other), then narrower
 * ones. At HMIN the best of the three is taken. The search starts at h0: *hdw is the
 * first h whose period test passed (0 if none failed it: h0 itself). 1 with its fit in
 * *best and in *hsym its half-width if it is the symmetric one (else 0); 0 if none. */
static int search_window(acq_keyfit *f, long long kc, double tc, double Pc,
                         long long h0, wfit *best, long long *hsym, long long *hdw)
{
    const double sref = scatter_ref(f);
    int fitted = 0, dwfail = 0;
    *hsym = 0;
    *hdw = 0;
    int r0;
    wfit w0;
    const long long hs = widest_dw(f, kc, tc, Pc, h0, sref, &r0, &w0);
    dwfail = hs < h0;
    for (long long h = hs; h >= HMIN && !fitted; h--) {
        size_t lo, hi;
        if (window(f, kc, tc, -h, h, &lo, &hi) != 0)
            break;
        const long long ka[3] = { -h, -2 * h, 0 }, kb[3] = { h, 0, 2 * h };
        wfit bw, cand;
        double bs = INFINITY;
        int any = 0, bwin = -1;
        for (int w = 0; w < 3 && !fitted; w++) {
            int r;
            if (w == 0 && h == h0 && r0 != -3)      /* tried by widest_dw */
                r = r0, cand = w0;
            else
                r = try_window(f, kc, tc, Pc, ka[w], kb[w], sref, w == 0 && h > HMIN,
                               h == HMIN, &cand);
            if (r == -2) {                          /* the speed changes too much: narrower */
                dwfail = 1;
                break;
            }
            if (w == 0 && dwfail && *hdw == 0)
                *hdw = h;
            if (r < 0)
                continue;
            double score = isnan(cand.s2) ? 0 : cand.s2;
            if (r == 1 || (h == HMIN && score < bs)) {
                bw = cand, bs = score, bwin = w, any = 1;
                fitted = r == 1;
            }
        }
        if (any && (fitted || h == HMIN)) {
            *best = bw;
            *hsym = bwin == 0 ? h : 0;
            fitted = 1;
        }
    }
    return fitted;
}

/* search_window from the widest window, or (where the last mark's windows were limited
 * by the period test) from a little above the width the last mark's test passed at: the
 * period's change across a window grows with its width, so the widths above one that
 * fails the test fail it too. If the test passes at that start, it may pass wider:
 * then from the widest. The same window as from the widest, for fewer fits (a fast
 * run-up: 10 and more fits a mark before). */
static int choose_window(acq_keyfit *f, long long kc, double tc, double Pc, wfit *best,
                         long long *hsym)
{
    long long h0 = f->hdw > 0 && f->hdw + HUP < f->hmax ? f->hdw + HUP : f->hmax, hdw;
    int fitted = search_window(f, kc, tc, Pc, h0, best, hsym, &hdw);
    if (h0 < f->hmax && hdw == 0)                  /* not limited at h0: from the widest */
        fitted = search_window(f, kc, tc, Pc, f->hmax, best, hsym, &hdw);
    f->hdw = hdw;
    return fitted;
}

/* The mark of revolution kc from the edges in the buffer (n >= 2): from the last
 * mark's fit where that may be reused (STRIDE), else the window's fit (choose_window;
 * two edges when no window fits), the censored one for a sampled step key. A fit of a
 * full symmetric window of HSTRIDE revolutions each side or more is kept for the next
 * STRIDE - 1 marks. ic: the buffer edge nearest kc, tc its time or estimate (near_edge). */
static int emit_mark(acq_keyfit *f, long long kc, size_t ic, double tc)
{
    f->w_lo = 1, f->w_hi = 0;                       /* no fit_window arrays of this mark yet */
    const int real = f->k[ic] == kc;
    const double Pc = period_at(f, ic);
    if (f->sv_ok && kc > f->sv_k && kc - f->sv_k < STRIDE)
        return reuse_mark(f, kc, tc, ic, real, Pc);
    wfit fw = { .c = { 0 }, .h00 = 1, .s2 = NAN, .deg = 1 };
    long long hsym = 0;
    int fitted = choose_window(f, kc, tc, Pc, &fw, &hsym);
    if (!fitted) {                                  /* two edges in reach at most */
        size_t lo = ic > 0 ? ic - 1 : ic;
        fitted = fit_window(f, kc, tc, Pc, lo, lo + 1, &fw) == 0;
    }
    double tk = tc, w = TWO_PI / Pc, c[4], x, shift = 0;
    memcpy(c, fw.c, sizeof c);
    if (fitted && gridded(f) && fw.hi > fw.lo)
        censor(f, kc, tc, Pc, &fw, c, &shift);
    f->sv_ok = 0;
    if (fitted) {
        if (mark_root(c, 0.0, &x)) {
            tk = tc + x * Pc;
            w = TWO_PI * pder(c, x) / Pc;
        }
        if (real && (int)(fw.hi - fw.lo + 1) >= fw.deg + 3 && fw.h00 < 0.95)
            add_resid(f, -fw.c[0] / fw.c[1] * Pc, fw.h00);
        if (hsym >= HSTRIDE && fw.deg == 3 && f->k[fw.lo] == kc - hsym &&
            f->k[fw.hi] == kc + hsym) {             /* a full window: kept (STRIDE) */
            memcpy(f->sv_c, c, sizeof c);
            memcpy(f->sv_cls, fw.c, sizeof c);
            f->sv_Lok = acq_keycens_chol(fw.S, 3, f->sv_L) == 0;
            f->sv_ok = 1, f->sv_k = kc, f->sv_tc = tc, f->sv_P = Pc, f->sv_shift = shift;
        }
    }
    return finish_mark(f, tk, kc, w, shift);
}

/* Move the edges no longer needed out of the buffer: the first kept one to index 0. */
static void compact(acq_keyfit *f)
{
    if (f->first > 0) {
        memmove(f->t, f->t + f->first, (f->n - f->first) * sizeof *f->t);
        memmove(f->k, f->k + f->first, (f->n - f->first) * sizeof *f->k);
        f->n -= f->first;
        f->first = 0;
    }
}

/* Emit every mark whose window is complete; all of them if the run ends. */
static int emit_ready(acq_keyfit *f, int all)
{
    if (NKEPT(f) < 2)
        return AMB_OK;
    const long long knew = f->k[f->n - 1];
    const double tnew = f->t[f->n - 1];
    while (f->knext <= knew) {
        double tc;
        const size_t ic = near_edge(f, f->knext, &tc);
        if (!all && f->knext + f->hmax >= knew && tnew <= tc + f->look)
            break;
        int rc = emit_mark(f, f->knext, ic, tc);
        if (rc != AMB_OK)
            return rc;
        f->knext++;
    }
    size_t drop = f->first;                         /* edges no pending mark needs */
    while (drop < f->n && f->k[drop] < f->knext - f->hmax - 1)
        drop++;
    if (drop + 2 > f->n)
        drop = f->n >= 2 ? f->n - 2 : 0;
    f->first = drop > f->first ? drop : f->first;
    if (f->first >= TRIM)                           /* moved out TRIM or more at a time */
        compact(f);
    return AMB_OK;
}

/* End the run: emit its last marks; count a break if `brk`. */
static int close_run(acq_keyfit *f, int brk)
{
    int rc = AMB_OK;
    if (NKEPT(f) >= 2)
        rc = emit_ready(f, 1);
    if (f->n > 0) {
        f->kbase = f->k[f->n - 1] + 1;
        f->st.nbreak += brk;
    }
    f->n = 0;
    f->first = 0;
    f->run_started = 0;
    f->have_pred = 0;
    f->sv_ok = 0;
    return rc;
}

int acq_keyfit_end_run(acq_keyfit *f)
{
    return close_run(f, 1);
}

int acq_keyfit_finish(acq_keyfit *f)
{
    return close_run(f, 0);
}

static void start_run(acq_keyfit *f, double t)
{
    f->t[0] = t;
    f->k[0] = f->kbase;
    f->knext = f->kbase;
    f->n = 1;
    f->first = 0;
    f->run_started = 0;
    f->have_pred = 0;
    f->ws_ok = 0;
    f->sv_ok = 0;
    f->hdw = 0;
}

/* Predicted time of revolution k_newest + j (j >= 1) from the last edges: the
 * quadratic's least-squares fit through them (NPRED edges, one a revolution, and j = 1:
 * its value there as the fixed combination w1 of the edges' times). */
static double predict(const acq_keyfit *f, long long j)
{
    const size_t m = NKEPT(f) < NPRED ? NKEPT(f) : NPRED, o = f->n - m;
    const double t0 = f->t[f->n - 1];
    const long long k0 = f->k[f->n - 1];
    double u[NPRED], y[NPRED], c[4], h00;
    if (j == 1 && m == NPRED && k0 - f->k[o] == NPRED - 1) {   /* no pulse missed */
        double p = 0;
        for (size_t i = 0; i < m; i++)
            p += f->w1[i] * (f->t[o + i] - t0);
        return t0 + p;
    }
    for (size_t i = 0; i < m; i++) {
        u[i] = (double)(f->k[o + i] - k0);
        y[i] = f->t[o + i] - t0;
    }
    if (polyfit(u, y, m, m >= 3 ? 2 : 1, c, &h00) != 0)
        return t0 + (double)j * period_at(f, f->n - 1);
    return t0 + pval(c, (double)j);
}

/* An extra edge at t: keep the nearer of it and the newest edge to the prediction. */
static void extra_edge(acq_keyfit *f, double t)
{
    double tl = f->t[f->n - 1], P = NKEPT(f) >= 2 ? period_at(f, f->n - 1) : INFINITY;
    double dropped = t;
    if (f->have_pred && fabs(t - f->pred) < fabs(tl - f->pred)) {
        dropped = tl;
        f->t[f->n - 1] = t;
    }
    add_fault(f, dropped, fabs(t - tl) < DOUBLE_F * P ? ACQ_KEY_DOUBLE : ACQ_KEY_SPURIOUS);
}

int acq_keyfit_push(acq_keyfit *f, double t)
{
    f->st.nedge++;
    if (f->p.fs_hz > 0) {                           /* on the sample grid? */
        double g = t * f->p.fs_hz - floor(t * f->p.fs_hz);
        if (f->st.nedge == 1)
            f->grid = g;
        else if (fabs(remainder(g - f->grid, 1.0)) > GRID_TOL)
            f->offgrid++;
    }
    if (f->n == 0) {
        start_run(f, t);
        return AMB_OK;
    }
    const double tl = f->t[f->n - 1], d = t - tl;
    if (d * f->p.min_speed > TWO_PI) {              /* slower than min_speed */
        int rc = acq_keyfit_end_run(f);
        start_run(f, t);
        return rc;
    }
    if (f->p.max_speed > 0 && d * f->p.max_speed < TWO_PI) {
        extra_edge(f, t);
        return AMB_OK;
    }
    if (NKEPT(f) == 1) {                            /* no period known yet */
        f->t[1] = t;
        f->k[1] = f->k[0] + 1;
        f->n = 2;
        return AMB_OK;
    }
    const double p1 = predict(f, 1), P = p1 - tl;   /* one fit for the next edge */
    const double tol = fmax(TOLF * P, f->p.fs_hz > 0 ? TOLS / f->p.fs_hz : 0.0);
    long long j = (long long)floor(d / P + 0.5);
    if (j < 1 || t < p1 - fmin(tol, 0.3 * P)) {
        extra_edge(f, t);
        return AMB_OK;
    }
    double pj = j == 1 ? p1 : j <= 1 + MAXMISS ? predict(f, j) : 0.0;
    int ok = j <= 1 + MAXMISS && fabs(t - pj) <= fmin(tol * (j > 1 ? 1.5 : 1.0), 0.3 * P) &&
             (j == 1 || NKEPT(f) >= 3);
    if (!ok) {
        if (NKEPT(f) == 2) {                        /* the run's first edge was bad */
            compact(f);
            f->t[0] = f->t[1];
            f->n = 1;
            f->st.nbreak++;
            f->t[1] = t;
            f->k[1] = f->k[0] + 1;
            f->n = 2;
            f->have_pred = 0;
            return AMB_OK;
        }
        add_fault(f, t, ACQ_KEY_JUMP);
        int rc = acq_keyfit_end_run(f);
        start_run(f, t);
        return rc;
    }
    for (long long m = 1; m < j; m++)
        add_fault(f, predict(f, m), ACQ_KEY_MISSED);
    if (f->n - f->first == BUFN) {                  /* cannot happen: emit_ready trims */
        int rc = emit_ready(f, 1);
        if (rc != AMB_OK)
            return rc;
    }
    f->t[f->n] = t;
    f->k[f->n] = f->k[f->n - 1] + j;
    f->n++;
    f->pred = pj;
    f->have_pred = 1;
    return emit_ready(f, 0);
}

int acq_keyfit_advance(acq_keyfit *f, double t)
{
    if (f->n == 0 || (t - f->t[f->n - 1]) * f->p.min_speed <= TWO_PI)
        return AMB_OK;
    return acq_keyfit_end_run(f);
}

size_t acq_keyfit_pop(acq_keyfit *f, acq_keyfit_mark *out, size_t cap)
{
    size_t n = f->qlen < cap ? f->qlen : cap;
    if (n == 0)
        return 0;
    memcpy(out, f->q + f->qhead, n * sizeof *out);
    f->qhead += n;
    f->qlen -= n;
    if (f->qlen == 0)
        f->qhead = 0;
    return n;
}

void acq_keyfit_stats_get(const acq_keyfit *f, acq_keyfit_stats *st)
{
    *st = f->st;
}

const acq_key_fault *acq_keyfit_faults(const acq_keyfit *f, size_t *n)
{
    *n = f->nfault;
    return f->fault;
}
