/* ident_sweep.c - run-up 1X vectors by integrating the swept modes (ident_sweep.h). */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "amb_base.h"
#include "closed_loop.h"
#include "ident_sweep.h"

#define NSPD 3          /* speeds of the eigen-decompositions, evenly over the run */
#define MAXMODE 32      /* swept modes kept at most */
#define NSUB 4          /* Simpson steps on either half of a vector's span, per revolution
                           (even: the leak's e^{-2 i v} then has 4 steps per period) */
#define NSMAX (2 * NSUB * 8) /* nodes of a span of 8 revolutions, less one */

/* The run's speed range. AMB_EINPUT if a speed is not > 0. */
static int range_of(const double *w, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        if (!(w[i] > 0) || !isfinite(w[i]))
            return AMB_EINPUT;
        *lo = fmin(*lo, w[i]);
        *hi = fmax(*hi, w[i]);
    }
    return n ? AMB_OK : AMB_EINPUT;
}

static int loop_create(const ident_resp *r, const amb_axis *ax, closed_loop **cl)
{
    closed_loop_opts o = { .kind = CLOSED_LOOP_CONTROLLER, .ax = ax };
    int rc = closed_loop_create(ident_resp_dense(r), ident_resp_desc(r), &o, cl, NULL);
    return rc == AMB_EINPUT ? AMB_ESINGULAR : rc;
}

int ident_sweep_ratio(const ident_resp *r, const amb_axis *ax, const double *w,
                      const double *acc, size_t n, double *ratio)
{
    double lo, hi, amax = 0;
    *ratio = 0;
    int rc = range_of(w, n, &lo, &hi);
    if (rc != AMB_OK)
        return rc;
    for (size_t i = 0; acc && i < n; i++)
        amax = fmax(amax, fabs(acc[i]));
    closed_loop *cl = NULL;
    if ((rc = loop_create(r, ax, &cl)) != AMB_OK)
        return rc;
    closed_loop_set_speed(cl, 0.5 * (lo + hi));
    double complex *lam = amb_alloc(cl->nx, sizeof *lam);
    rc = AMB_ENOMEM;
    if (lam && (rc = closed_loop_eig(cl, lam, NULL)) == AMB_OK)
        for (size_t k = 0; k < cl->nx; k++)
            if (cimag(lam[k]) >= lo && cimag(lam[k]) <= hi && creal(lam[k]) < 0)
                *ratio = fmax(*ratio, amax / (creal(lam[k]) * creal(lam[k])));
    amb_free(lam);
    closed_loop_free(cl);
    return rc;
}

/* The swept modes of a run: eigenvalues and residues (C v_k)(l_k b_p) at the NSPD speeds,
 * both interpolated quadratically in w (the gyroscopic drift; the residues do not depend
 * on how v_k and l_k are scaled). */
typedef struct swept {
    size_t nm, npo;
    double spd[NSPD];
    double complex lam[MAXMODE][NSPD];
    double complex *rho;    /* nm x NSPD x npo: rho[(m NSPD + a) npo + p nout + c] */
} swept;

/* Lagrange weights of the NSPD speeds at w */
static void lweights(const swept *s, double w, double *l)
{
    for (int a = 0; a < NSPD; a++) {
        l[a] = 1;
        for (int b = 0; b < NSPD; b++)
            if (b != a)
                l[a] *= (w - s->spd[b]) / (s->spd[a] - s->spd[b]);
    }
}

/* lambda of mode k at speed w */
static double complex lam_at(const swept *s, size_t k, double w)
{
    double l[NSPD];
    lweights(s, w, l);
    double complex v = 0;
    for (int a = 0; a < NSPD; a++)
        v += l[a] * s->lam[k][a];
    return v;
}

/* Residues at one speed of the modes pick[] (eigenvalue index; vectors V, destroyed):
 * C v_k (nout) times (V^-1 b_p)_k for every plane's input b_p = [0; M^-1 F_p; 0]. */
static int residues(closed_loop *cl, const ident_resp *r, double complex *V, const size_t *pick,
                    size_t nm, int a, swept *s)
{
    size_t nx = cl->nx, nq = cl->nq, np = ident_resp_nplane(r), no = ident_resp_nout(r);
    const double complex *frc = ident_resp_forces(r);
    const double *orow = ident_resp_out_rows(r);
    double complex *B = amb_calloc(nx * np, sizeof *B), *cv = amb_alloc(nm * no + 1, sizeof *cv);
    lapack_int *piv = amb_alloc(nx, sizeof *piv);
    int rc = AMB_ENOMEM;
    if (!B || !cv || !piv)
        goto done;
    for (size_t p = 0; p < np; p++)
        for (size_t i = 0; i < nq; i++) {
            double complex v = 0;
            for (size_t j = 0; j < nq; j++)
                v += cl->Mi[j * nq + i] * frc[p * nq + j];
            B[p * nx + nq + i] = v;
        }
    for (size_t m = 0; m < nm; m++)
        for (size_t c = 0; c < no; c++) {
            double complex v = 0;
            for (size_t i = 0; i < nq; i++)
                v += orow[c * nq + i] * V[pick[m] * nx + i];
            cv[m * no + c] = v;
        }
    rc = AMB_ESINGULAR;
    if (LAPACKE_zgesv(LAPACK_COL_MAJOR, (lapack_int)nx, (lapack_int)np,
                      (lapack_complex_double *)V, (lapack_int)nx, piv,
                      (lapack_complex_double *)B, (lapack_int)nx) != 0)
        goto done;
    for (size_t m = 0; m < nm; m++)
        for (size_t p = 0; p < np; p++)
            for (size_t c = 0; c < no; c++)
                s->rho[(m * NSPD + (size_t)a) * s->npo + p * no + c] =
                    cv[m * no + c] * B[p * nx + pick[m]];
    rc = AMB_OK;
done:
    amb_free(B);
    amb_free(cv);
    amb_free(piv);
    return rc;
}

static int swept_modes(const ident_resp *r, const amb_axis *ax, double lo, double hi, swept *s)
{
    closed_loop *cl = NULL;
    int rc = loop_create(r, ax, &cl);
    if (rc != AMB_OK)
        return rc;
    size_t nx = cl->nx;
    s->npo = ident_resp_nout(r) * ident_resp_nplane(r);
    double complex *lam = amb_alloc(NSPD * nx, sizeof *lam);
    double complex *V = amb_alloc(NSPD * nx * nx, sizeof *V);
    s->rho = amb_alloc(MAXMODE * NSPD * s->npo, sizeof *s->rho);
    size_t pick[NSPD][MAXMODE];
    rc = AMB_ENOMEM;
    if (!lam || !V || !s->rho)
        goto done;
    for (int a = 0; a < NSPD; a++) {
        s->spd[a] = lo + (hi - lo) * a / (NSPD - 1.0);
        closed_loop_set_speed(cl, s->spd[a]);
        if ((rc = closed_loop_eig(cl, lam + (size_t)a * nx, V + (size_t)a * nx * nx)) != AMB_OK)
            goto done;
    }
    /* the modes to integrate, chosen at the middle speed, each followed to the other
     * speeds by the nearest eigenvalue */
    s->nm = 0;
    const int mid = NSPD / 2;
    const double complex *lm = lam + (size_t)mid * nx;
    for (size_t k = 0; k < nx && s->nm < MAXMODE; k++) {
        if (!(cimag(lm[k]) >= 0.5 * lo && cimag(lm[k]) <= 1.5 * hi && creal(lm[k]) < 0))
            continue;
        size_t m = s->nm++;
        for (int a = 0; a < NSPD; a++) {
            const double complex *la = lam + (size_t)a * nx;
            size_t best = k;
            for (size_t j = 0; j < nx; j++)
                if (cabs(la[j] - lm[k]) < cabs(la[best] - lm[k]))
                    best = j;
            pick[a][m] = best;
            s->lam[m][a] = la[best];
        }
    }
    for (int a = 0; a < NSPD && rc == AMB_OK; a++)
        rc = residues(cl, r, V + (size_t)a * nx * nx, pick[a], s->nm, a, s);
done:
    amb_free(lam);
    amb_free(V);
    closed_loop_free(cl);
    return rc;
}

/* phi1(z) = (e^z - 1) / z and phi2(z) = (e^z - 1 - z) / z^2, by series for small |z| */
static void phis(double complex z, double complex ez, double complex *p1, double complex *p2)
{
    if (cabs(z) < 1e-3) {
        *p1 = 1 + z / 2 + z * z / 6;
        *p2 = 0.5 + z / 6 + z * z / 24;
    } else {
        *p1 = (ez - 1) / z;
        *p2 = (ez - 1 - z) / (z * z);
    }
}

/* y' = mu(t) y + u(t) for swept mode k from t[0] to t[n-1]: dy[i] = y(t_i) - y_steady(t_i),
 * y_steady = -u / mu. */
static void integrate(const swept *s, size_t k, const double *w, const double *t,
                      const double *acc, size_t n, double complex *dy)
{
    double a0 = acc ? acc[0] : 0;
    double complex mu = lam_at(s, k, w[0]) - I * w[0], u = w[0] * w[0] - I * a0;
    double complex y = -u / mu;
    dy[0] = 0;
    for (size_t i = 0; i + 1 < n; i++) {
        double dt = t[i + 1] - t[i], ai = acc ? acc[i] : 0, aj = acc ? acc[i + 1] : 0;
        double amax = fmax(fabs(ai), fabs(aj));
        double hmax = fmin(0.01, amax > 0 ? sqrt(1e-4 / amax) : 0.01);
        size_t m = (size_t)ceil(dt / hmax);
        if (m < 1)
            m = 1;
        double h = dt / (double)m;
        for (size_t q = 0; q < m; q++) {
            double f0 = (double)q / (double)m, f1 = (double)(q + 1) / (double)m, fm = 0.5 * (f0 + f1);
            double wa = w[i] + f0 * (w[i + 1] - w[i]), wb = w[i] + f1 * (w[i + 1] - w[i]);
            double wm = w[i] + fm * (w[i + 1] - w[i]);
            double aa = ai + f0 * (aj - ai), ab = ai + f1 * (aj - ai);
            double complex ua = wa * wa - I * aa, ub = wb * wb - I * ab;
            double complex z = (lam_at(s, k, wm) - I * wm) * h, ez = cexp(z), p1, p2;
            phis(z, ez, &p1, &p2);
            y = ez * y + h * (p1 * ua + p2 * (ub - ua));
        }
        mu = lam_at(s, k, w[i + 1]) - I * w[i + 1];
        dy[i + 1] = y + (w[i + 1] * w[i + 1] - I * aj) / mu;
    }
}

/* Revolutions per vector span: the most frequent of w_i (t_i+1 - t_i) / 2 pi rounded
 * (1..8) */
static size_t span_revs(const double *w, const double *t, size_t n)
{
    size_t cnt[9] = { 0 }, nrev = 1;
    for (size_t i = 0; i + 1 < n; i++) {
        long k = lround(w[i] * (t[i + 1] - t[i]) / (2 * M_PI));
        if (k >= 1 && k <= 8)
            cnt[k]++;
    }
    for (size_t k = 1; k <= 8; k++)
        if (cnt[k] > cnt[nrev])
            nrev = k;
    return nrev;
}

/* The spans of the vectors, each sampled at 2 ns + 1 nodes (ns = NSUB nrev, nrev =
 * span_revs): span i's nodes are tt[2 ns i + q], q = 0..2 ns, its start (q = 0, shared
 * with the end of span i - 1), its middle t_i (q = ns) and its end, ns equal steps on
 * either side of the middle; speeds ww and accelerations aa at them (2 ns n + 1 nodes).
 * A span is nrev revolutions, its ends t_i -+ pi nrev / w_i, shared ends averaged. */
static void spans(const double *w, const double *t, const double *acc, size_t n, size_t nrev,
                  double *tt, double *ww, double *aa)
{
    const size_t ns = NSUB * nrev;
    double hprev = 0, lo = 0;
    for (size_t i = 0; i <= n; i++) {
        /* span i's start (i < n), then span i - 1's nodes from its start to that */
        double nlo = 0;
        if (i < n) {
            double half = M_PI * (double)nrev / w[i];
            nlo = t[i] - half;
            if (i > 0)
                nlo = fmax(0.5 * (nlo + hprev), 0.5 * (t[i - 1] + t[i]) - 0.5 * half);
            nlo = fmin(fmax(nlo, i > 0 ? t[i - 1] : nlo), t[i]);
            hprev = t[i] + half;
        } else
            nlo = hprev;
        if (i > 0) {
            size_t j = i - 1, base = 2 * ns * j;
            double a = acc ? acc[j] : 0;
            for (size_t q = 0; q <= 2 * ns; q++) {
                double f = q <= ns ? (double)q / (double)ns : (double)(q - ns) / (double)ns;
                double tq = q <= ns ? lo + f * (t[j] - lo) : t[j] + f * (nlo - t[j]);
                tt[base + q] = tq;
                ww[base + q] = w[j] + a * (tq - t[j]);
                aa[base + q] = a;
            }
        }
        lo = nlo;
    }
}

/* The 1X of span i of the nodes' responses X (npo per node): the mean over its angle,
 * composite Simpson on either half (d theta = w dt); and, leak not NULL, the leak of the
 * real signal's conjugate half per unit unbalance, (1 / Theta) int conj(X) e^{-2 i v}
 * d theta, v the angle from the span's middle, Theta the span's angle (ident_run.h). */
static void span_mean(const double *tt, const double *ww, const double complex *X, size_t i,
                      size_t ns, size_t npo, double complex *out, double complex *leak)
{
    size_t base = 2 * ns * i;
    double wt[NSMAX + 1] = { 0 }, sum = 0;
    for (int h = 0; h < 2; h++) {
        size_t q0 = (size_t)h * ns;
        double step = (tt[base + q0 + ns] - tt[base + q0]) / (double)ns;
        for (size_t q = 0; q <= ns; q++) {
            double c = q == 0 || q == ns ? 1 : q % 2 ? 4 : 2;
            wt[q0 + q] += c * step / 3 * ww[base + q0 + q];
        }
    }
    for (size_t q = 0; q <= 2 * ns; q++)
        sum += wt[q];
    for (size_t j = 0; j < npo; j++) {
        double complex v = 0;
        for (size_t q = 0; q <= 2 * ns; q++)
            v += wt[q] * X[(base + q) * npo + j];
        out[i * npo + j] = v / sum;
    }
    if (!leak)
        return;
    /* the angle from the span's middle at the nodes (w linear in t: trapezoids exact) */
    double complex e[NSMAX + 1];
    double th = 0, v[NSMAX + 1];
    v[0] = 0;
    for (size_t q = 1; q <= 2 * ns; q++) {
        th += 0.5 * (ww[base + q - 1] + ww[base + q]) * (tt[base + q] - tt[base + q - 1]);
        v[q] = th;
    }
    for (size_t q = 0; q <= 2 * ns; q++)
        e[q] = wt[q] * cexp(-2 * I * (v[q] - 0.5 * th));
    for (size_t j = 0; j < npo; j++) {
        double complex l = 0;
        for (size_t q = 0; q <= 2 * ns; q++)
            l += e[q] * conj(X[(base + q) * npo + j]);
        leak[i * npo + j] = l / sum;
    }
}

static int sweep_run(const ident_resp *r, const amb_axis *ax, const double *w, const double *t,
                     const double *acc, size_t n, double complex *out, double complex *leak)
{
    double lo, hi;
    if (n < 2)
        return AMB_EINPUT;
    int rc = range_of(w, n, &lo, &hi);
    if (rc != AMB_OK)
        return rc;
    for (size_t i = 0; i + 1 < n; i++)
        if (!(t[i + 1] > t[i]))
            return AMB_EINPUT;
    size_t no = ident_resp_nout(r), np = ident_resp_nplane(r), npo = no * np;
    size_t nrev = n >= 2 ? span_revs(w, t, n) : 1, ns = NSUB * nrev, m = 2 * ns * n + 1;
    swept s;
    memset(&s, 0, sizeof s);
    double *tt = amb_alloc(3 * m, sizeof *tt), *ww = tt + m, *aa = tt + 2 * m;
    double complex *dy = amb_alloc(m, sizeof *dy), *Xn = amb_alloc(m * npo, sizeof *Xn);
    ident_resp_grid *g = NULL;
    rc = AMB_ENOMEM;
    if (!tt || !dy || !Xn)
        goto done;
    spans(w, t, acc, n, nrev, tt, ww, aa);
    for (size_t k = 0; k < m; k++) {
        lo = fmin(lo, ww[k]);
        hi = fmax(hi, ww[k]);
    }
    if (!(lo > 0)) {
        rc = AMB_EINPUT;
        goto done;
    }
    if ((rc = ident_resp_grid_create(r, ax, lo, hi, &g)) != AMB_OK)
        goto done;
    ident_resp_grid_eval_steady(g, ww, aa, m, Xn);
    if ((rc = swept_modes(r, ax, lo, hi, &s)) != AMB_OK)
        goto done;
    for (size_t k = 0; k < s.nm; k++) {
        integrate(&s, k, ww, tt, aa, m, dy);
        for (size_t i = 0; i < m; i++) {
            double l[NSPD];
            lweights(&s, ww[i], l);
            double complex *o = Xn + i * npo;
            for (int a = 0; a < NSPD; a++) {
                const double complex *rho = s.rho + (k * NSPD + (size_t)a) * npo;
                double complex f = l[a] * dy[i];
                for (size_t j = 0; j < npo; j++)
                    o[j] += rho[j] * f;
            }
        }
    }
    for (size_t i = 0; i < n; i++)
        span_mean(tt, ww, Xn, i, ns, npo, out, leak);
    rc = AMB_OK;
done:
    ident_resp_grid_free(g);
    amb_free(tt);
    amb_free(dy);
    amb_free(Xn);
    amb_free(s.rho);
    return rc;
}

int ident_sweep_run(const ident_resp *r, const amb_axis *ax, const double *w, const double *t,
                    const double *acc, size_t n, double complex *out)
{
    return sweep_run(r, ax, w, t, acc, n, out, NULL);
}

int ident_sweep_choose(const ident_resp *r, const amb_axis *ax, const ident_run *run,
                       const double *acc, int *treat)
{
    double ratio = 0;
    *treat = IDENT_SWEEP_STEADY;
    if (!acc)
        return AMB_OK;
    int rc = ident_sweep_ratio(r, ax, run->speed, acc, run->n, &ratio);
    if (rc == AMB_OK)
        *treat = ratio > IDENT_SWEEP_RATIO ? IDENT_SWEEP_RUNUP : IDENT_SWEEP_SERIES;

    return rc;
}

int ident_sweep_model(const ident_resp *r, const amb_axis *ax, const ident_run *run,
                      const double *acc, int treat, double complex *out)
{
    if (treat == IDENT_SWEEP_RUNUP)
        return ident_sweep_run(r, ax, run->speed, run->t, acc, run->n, out);
    return ident_resp_run(r, ax, run->speed, treat == IDENT_SWEEP_STEADY ? NULL : acc, run->n,
                          out);
}

int ident_sweep_model_deleaked(const ident_resp *r, const amb_axis *ax, const ident_run *run,
                               const double *acc, int treat, double complex *out,
                               double complex *outc)
{
    size_t npo = ident_resp_nout(r) * ident_resp_nplane(r), m = run->n * npo;
    if (treat != IDENT_SWEEP_RUNUP) {
        memset(outc, 0, m * sizeof *outc);
        return ident_sweep_model(r, ax, run, acc, treat, out);
    }
    int rc = sweep_run(r, ax, run->speed, run->t, acc, run->n, out, outc);
    if (rc != AMB_OK)
        return rc;
    /* the raw 1X of a unit unbalance (U = 1) and of U = i: mean + leak and
     * i (mean - leak); both de-leaked as the data are (real-linear), then split back into
     * the parts linear in U and in conj(U) */
    for (size_t k = 0; k < m; k++) {
        double complex a = out[k] + outc[k], b = I * (out[k] - outc[k]);
        out[k] = a;
        outc[k] = b;
    }
    if ((rc = ident_run_deleak(run->speed, run->t, out, run->n, npo, IDENT_RUN_DELEAK_HALF)) !=
            AMB_OK ||
        (rc = ident_run_deleak(run->speed, run->t, outc, run->n, npo, IDENT_RUN_DELEAK_HALF)) !=
            AMB_OK)
        return rc;
    for (size_t k = 0; k < m; k++) {
        double complex a = out[k], b = outc[k];
        out[k] = 0.5 * (a - I * b);
        outc[k] = 0.5 * (a + I * b);
    }
    return AMB_OK;
}

struct ident_sweep_cache {
    size_t nrun, npo;
    int *treat;             /* nrun, -1: not chosen yet */
    size_t run;             /* the run of the last update */
    size_t n, cap;          /* its vectors; room in delta */
    double complex *delta;  /* n x npo (RUNUP), else unused */
};

ident_sweep_cache *ident_sweep_cache_free(ident_sweep_cache *c)
{
    if (c) {
        amb_free(c->treat);
        amb_free(c->delta);
        amb_free(c);
    }
    return NULL;
}

int ident_sweep_cache_update(ident_sweep_cache **cp, const ident_resp *r, const amb_axis *ax,
                             const ident_problem *pb, size_t j, const double *acc)
{
    ident_sweep_cache *c = *cp;
    if (!c) {
        if (!(c = amb_calloc(1, sizeof *c)))
            return AMB_ENOMEM;
        c->nrun = pb->nrun;
        c->npo = ident_resp_nout(r) * ident_resp_nplane(r);
        if (!(c->treat = amb_alloc(pb->nrun, sizeof *c->treat))) {
            amb_free(c);
            return AMB_ENOMEM;
        }
        for (size_t k = 0; k < pb->nrun; k++)
            c->treat[k] = -1;
        *cp = c;
    }
    const ident_run *run = &pb->run[j];
    int rc;
    c->run = j;
    if (c->treat[j] < 0 && (rc = ident_sweep_choose(r, ax, run, acc, &c->treat[j])) != AMB_OK) {
        c->treat[j] = -1;
        return rc;
    }
    if (c->treat[j] != IDENT_SWEEP_RUNUP)
        return AMB_OK;
    c->n = 0;
    if (run->n > c->cap) {
        amb_free(c->delta);
        c->cap = 0;
        if (!(c->delta = amb_alloc(run->n * c->npo, sizeof *c->delta)))
            return AMB_ENOMEM;
        c->cap = run->n;
    }
    double complex *st = amb_alloc(run->n * c->npo, sizeof *st);
    ident_resp_grid *g = NULL;
    double lo, hi;
    rc = AMB_ENOMEM;
    if (st && (rc = range_of(run->speed, run->n, &lo, &hi)) == AMB_OK &&
        (rc = ident_resp_grid_create(r, ax, lo, hi, &g)) == AMB_OK &&
        (rc = ident_sweep_run(r, ax, run->speed, run->t, acc, run->n, c->delta)) == AMB_OK) {
        ident_resp_grid_eval_steady(g, run->speed, acc, run->n, st);
        for (size_t k = 0; k < run->n * c->npo; k++)
            c->delta[k] -= st[k];
        c->n = run->n;
    }
    ident_resp_grid_free(g);
    amb_free(st);
    return rc;
}

int ident_sweep_cache_runup(const ident_sweep_cache *c, size_t j)
{
    return c && j < c->nrun && c->treat[j] == IDENT_SWEEP_RUNUP;
}

void ident_sweep_cache_eval(const ident_sweep_cache *c, const ident_resp_grid *g,
                            const double *pos, const double *w, const double *acc, size_t m,
                            const size_t *cols, size_t ncols, double complex *out)
{
    if (!c || c->treat[c->run] != IDENT_SWEEP_RUNUP || c->n == 0) {
        ident_resp_grid_eval_cols(g, w, acc, m, cols, ncols, out);
        return;
    }
    ident_resp_grid_eval_steady_cols(g, w, acc, m, cols, ncols, out);
    for (size_t k = 0; k < m; k++) {
        double p = fmin(fmax(pos[k], 0.0), (double)(c->n - 1));
        size_t i = (size_t)floor(p);
        if (i + 1 >= c->n)
            i = c->n >= 2 ? c->n - 2 : 0;
        double f = c->n >= 2 ? p - (double)i : 0.0;
        const double complex *d0 = c->delta + i * c->npo, *d1 = c->n >= 2 ? d0 + c->npo : d0;
        for (size_t jj = 0; jj < ncols; jj++) {
            size_t col = cols ? cols[jj] : jj;
            out[k * ncols + jj] += (1 - f) * d0[col] + f * d1[col];
        }
    }
}

const char *ident_sweep_name(int treat)
{
    return treat == IDENT_SWEEP_RUNUP ? "run-up" : treat == IDENT_SWEEP_SERIES ? "series"
                                                                                : "steady";
}
