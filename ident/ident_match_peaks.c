/* ident_match_peaks.c - Method 1, step (1): the measured peaks of every run, their
 * uncertainty and noise bias by seeded noise replicas (ident_match.h). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ident_match_ctx.h"
#include "rng.h"

#define NBOOT 20            /* noise replicas for u(Nc) and the bias */

/* Noise of one complex series per real component, from second differences (as
 * ident_fit.h). */
static double series_noise(const double complex *x, size_t n)
{
    double s = 0;
    size_t m = 0;
    for (size_t i = 1; i + 1 < n; i++) {
        double complex e = x[i - 1] - 2.0 * x[i] + x[i + 1];
        s += creal(e) * creal(e) + cimag(e) * cimag(e);
        m++;
    }
    return m ? sqrt(s / (12.0 * m)) : 0;
}

/* FNV-1a over the bytes of a series: a seed that follows the data */
uint64_t ident_match_peaks_seed(const double complex *x, size_t n)
{
    const unsigned char *b = (const unsigned char *)x;
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < n * sizeof *x; i++) {
        h ^= b[i];
        h *= 0x100000001b3ULL;
    }
    return h;
}

/* u(Nc) of a measured peak by noise replicas: the series plus fresh noise of its own
 * level, through the same peak finder; the spread of the replica's Nc about the
 * measured one estimates the standard uncertainty (for an estimator that is locally
 * linear in the noise, adding noise of variance s^2 to data that already carry s^2
 * spreads the result by the estimator's own sd). Seeded: reproducible. */
static int boot_u(const critspeed_params *cp, const ident_run *run, const double complex *x,
                  double complex *xb, const ident_peak *pk, uint64_t seed, double *u,
                  double *bias)
{
    size_t i0 = pk->i0, i1 = pk->i1;
    double sig = series_noise(x + i0, i1 - i0);
    double ss = 0, sm = 0;
    int m = 0;
    rng st;
    rng_seed(&st, seed);
    for (int b = 0; b < NBOOT; b++) {
        for (size_t i = i0; i < i1; i++) {
            double re = rng_gauss(&st);     /* real part first: a defined order */
            xb[i] = x[i] + sig * CMPLX(re, rng_gauss(&st));
        }
        critspeed_peak *p2 = NULL;
        size_t n2 = 0;
        int rc = critspeed_find(cp, run->speed + i0, run->t + i0, xb + i0, 1, i1 - i0, &p2,
                                &n2, NULL);
        if (rc != AMB_OK) {
            amb_free(p2);
            return rc;
        }
        double best = NAN;
        for (size_t q = 0; q < n2; q++)
            if (p2[q].dir == pk->m.dir &&
                (isnan(best) || fabs(p2[q].speed - pk->m.speed) < fabs(best - pk->m.speed)))
                best = p2[q].speed;
        amb_free(p2);
        if (!isnan(best) && fabs(best - pk->m.speed) < 0.1 * pk->m.speed) {
            ss += (best - pk->m.speed) * (best - pk->m.speed);
            sm += best - pk->m.speed;
            m++;
        }
    }
    if (m >= NBOOT / 2) {
        *bias = sm / m;
        *u = sqrt(fmax(ss / m - *bias * *bias, 0) * m / (m - 1.0));
    } else {
        *bias = 0;
        *u = NAN;
    }
    return AMB_OK;
}

/* measured peaks of every run into res */
int ident_match_peaks_measure(mctx *c, amb_diag *diag)
{
    const ident_problem *pb = c->pb;
    ident_match_result *res = c->res;
    double beta = pb->desc->amb[0].axis_angle;
    const double min_dphase = c->p->min_dphase > 0 ? c->p->min_dphase : 60.0 * M_PI / 180;
    const double edge = c->p->edge > 0 ? c->p->edge : 0.03;
    size_t cap = 0;
    int rc = AMB_OK;
    double complex *comp = NULL, *xb = NULL;
    for (size_t j = 0; j < pb->nrun; j++) {
        const ident_run *run = &pb->run[j];
        size_t no = c->nout;
        amb_free(comp);
        amb_free(xb);
        comp = amb_alloc(run->n, sizeof *comp);
        xb = amb_alloc(run->n, sizeof *xb);
        if (!comp || !xb) {
            rc = AMB_ENOMEM;
            goto done;
        }
        double wmin = INFINITY, wmax = -INFINITY;
        for (size_t i = 0; i < run->n; i++) {
            wmin = fmin(wmin, run->speed[i]);
            wmax = fmax(wmax, run->speed[i]);
        }
        const critspeed_params cp = c->cp[j];
        size_t first = res->npeak;
        for (size_t k = 0; k < pb->nstation; k++)
            for (int a = 0; a < 2; a++) {
                for (size_t i = 0; i < run->n; i++)
                    comp[i] = axis_comp(run->X + i * no + 2 * k, beta, a);
                critspeed_peak *pk = NULL;
                size_t npk = 0;
                if ((rc = critspeed_find(&cp, run->speed, run->t, comp, 1, run->n,
                                         &pk, &npk, diag)) != AMB_OK) {
                    amb_free(pk);
                    goto done;
                }
                for (size_t q = 0; q < npk; q++) {
                    if (res->npeak == cap) {
                        size_t nc = cap ? 2 * cap : 16;
                        ident_peak *np = amb_realloc(res->peak, nc, sizeof *np);
                        if (!np) {
                            amb_free(pk);
                            rc = AMB_ENOMEM;
                            goto done;
                        }
                        res->peak = np;
                        cap = nc;
                    }
                    ident_peak *ip = &res->peak[res->npeak++];
                    memset(ip, 0, sizeof *ip);
                    ip->run = j;
                    ip->station = k;
                    ip->axis = a;
                    ip->m = pk[q];
                    ip->model = NAN;
                    /* the peak's window: contiguous in time around it, +-35% in speed */
                    size_t ic = 0;
                    for (size_t i = 1; i < run->n; i++)
                        if (fabs(run->t[i] - pk[q].t) < fabs(run->t[ic] - pk[q].t))
                            ic = i;
                    size_t i0 = ic, i1 = ic + 1;
                    while (i0 > 0 && fabs(run->speed[i0 - 1] - pk[q].speed) < WINDOW * pk[q].speed)
                        i0--;
                    while (i1 < run->n && fabs(run->speed[i1] - pk[q].speed) < WINDOW * pk[q].speed)
                        i1++;
                    ip->i0 = i0;
                    ip->i1 = i1;
                    /* measured again on the window, as the replicas and the model are */
                    critspeed_peak *pw = NULL;
                    size_t nw = 0;
                    if ((rc = critspeed_find(&cp, run->speed + i0, run->t + i0, comp + i0, 1,
                                             i1 - i0, &pw, &nw, NULL)) != AMB_OK) {
                        amb_free(pw);
                        amb_free(pk);
                        goto done;
                    }
                    for (size_t r2 = 0; r2 < nw; r2++)
                        if (pw[r2].dir == pk[q].dir &&
                            fabs(pw[r2].speed - pk[q].speed) < fabs(ip->m.speed - pk[q].speed) + 1e-12)
                            ip->m = pw[r2];
                    amb_free(pw);
                    /* the model's part: the top of the peak (raw amplitude above 0.8 of
                     * it, up to 3 sets below in a row), then 2 smoothing widths and 1% */
                    {
                        size_t c0 = ic, c1 = ic;
                        for (int miss = 0; c0 > i0 && miss <= 3; c0--)
                            miss = cabs(comp[c0 - 1]) >= 0.8 * ip->m.amp ? 0 : miss + 1;
                        for (int miss = 0; c1 + 1 < i1 && miss <= 3; c1++)
                            miss = cabs(comp[c1 + 1]) >= 0.8 * ip->m.amp ? 0 : miss + 1;
                        double lo = run->speed[c0], hi = run->speed[c1];
                        double mlo = fmin(lo, hi) - 2 * cp.smooth - 0.01 * ip->m.speed;
                        double mhi = fmax(lo, hi) + 2 * cp.smooth + 0.01 * ip->m.speed;
                        ip->mi0 = ic;
                        ip->mi1 = ic + 1;
                        while (ip->mi0 > i0 && run->speed[ip->mi0 - 1] >= mlo &&
                               run->speed[ip->mi0 - 1] <= mhi)
                            ip->mi0--;
                        while (ip->mi1 < i1 && run->speed[ip->mi1] >= mlo &&
                               run->speed[ip->mi1] <= mhi)
                            ip->mi1++;
                    }
                    /* the replicas' seed from the peak itself (its window's length and
                     * the vertex's place in it, station, axis), not from where the run
                     * stands in the argument list, nor from the data's last bits: the
                     * same run gives the same u(Nc) and bias in any order and in any
                     * file format (a log rounded to 9 digits keeps its seeds) */
                    uint64_t seed = ((uint64_t)(i1 - i0) * 0x9E3779B97F4A7C15u) ^
                                    ((uint64_t)(ic - i0) * 0xC2B2AE3D27D4EB4Fu) ^
                                    (k * 101 + (uint64_t)a * 7);
                    if ((rc = boot_u(&cp, run, comp, xb, ip, seed, &ip->u, &ip->bias)) !=
                        AMB_OK) {
                        amb_free(pk);
                        goto done;
                    }
                    if (!(ip->u > 0))
                        ip->u = 0.01 * pk[q].speed;   /* unstable under noise: weak */
                    ip->nc = ip->m.speed - ip->bias;
                    if (pk[q].speed < wmin + edge * (wmax - wmin) ||
                        pk[q].speed > wmax - edge * (wmax - wmin))
                        ip->flags |= IDENT_PEAK_EDGE;
                    if (!isnan(pk[q].dphase) && fabs(pk[q].dphase) < min_dphase)
                        ip->flags |= IDENT_PEAK_PHASE;
                }
                amb_free(pk);
            }
        /* an r and an s peak of one station at the same speed within their uncertainty */
        for (size_t q = first; q < res->npeak; q++)
            for (size_t q2 = first; q2 < res->npeak; q2++) {
                ident_peak *a = &res->peak[q], *b = &res->peak[q2];
                if (a->axis == b->axis || a->station != b->station)
                    continue;
                if (fabs(a->nc - b->nc) < 2 * sqrt(a->u * a->u + b->u * b->u))
                    a->flags |= IDENT_PEAK_RS_CLOSE;
            }
        ident_match_ringing(res, first);
    }
done:
    amb_free(comp);
    amb_free(xb);
    return rc;
}

