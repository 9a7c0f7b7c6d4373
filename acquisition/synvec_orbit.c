/* synvec_orbit.c - forward/backward components, orbit ellipses, r-s lists, slow roll. */
#include "synvec_orbit.h"

#include <math.h>
#include <string.h>

#include "acq_calib.h"

void synvec_orbit_make(double complex X, double complex Y, synvec_orbit *o)
{
    const double complex F = 0.5 * (X + I * Y);            /* forward, e^{+i n theta} */
    const double complex B = 0.5 * (conj(X) + I * conj(Y)); /* backward, e^{-i n theta} */
    const double f = cabs(F), b = cabs(B);
    o->fwd = F;
    o->bwd = B;
    o->major = f + b;
    o->minor = fabs(f - b);
    /* |z| is largest where n theta + arg F = -n theta + arg B: direction (argF+argB)/2 */
    double inc = 0.0;
    if (f > 0 && b > 0)
        inc = 0.5 * (carg(F) + carg(B));
    else if (f > 0)
        inc = carg(F);       /* a circle: any axis is major; take where it starts */
    else if (b > 0)
        inc = carg(B);
    inc = fmod(inc, M_PI);   /* an axis, not a direction: modulo pi, into (-pi/2, pi/2] */
    if (inc > M_PI / 2)
        inc -= M_PI;
    else if (inc <= -M_PI / 2)
        inc += M_PI;
    o->incl = inc;
    const double tol = 1e-9 * o->major;
    o->dir = f - b > tol ? 1 : b - f > tol ? -1 : 0;
}

int synvec_orbit_rs_list(const synvec_list *in, size_t npair, const size_t *xi,
                         const size_t *yi, const double *axis_angle,
                         const char *const *rname, const char *const *sname,
                         synvec_list *out)
{
    for (size_t p = 0; p < npair; p++)
        if (xi[p] >= in->nchan || yi[p] >= in->nchan) {
            memset(out, 0, sizeof *out);
            return AMB_EINPUT;
        }
    int rc = synvec_list_init(out, 2 * npair, in->norder);
    if (rc != AMB_OK)
        return rc;
    out->zero_arbitrary = in->zero_arbitrary;
    for (size_t p = 0; p < npair; p++) {
        synvec_list_set_name(out, 2 * p, rname ? rname[p] : "");
        synvec_list_set_name(out, 2 * p + 1, sname ? sname[p] : "");
    }
    const size_t N = in->norder, per = 2 * npair * N;
    double complex *X = amb_alloc(per, sizeof *X);
    if (!X) {
        synvec_list_release(out);
        return AMB_ENOMEM;
    }
    for (size_t i = 0; i < in->n && rc == AMB_OK; i++) {
        const synvec_rev *r = &in->rev[i];
        for (size_t p = 0; p < npair; p++)
            for (size_t n = 0; n < N; n++)
                acq_calib_rs_vec(axis_angle[p], r->X[xi[p] * N + n], r->X[yi[p] * N + n],
                                 &X[(2 * p) * N + n], &X[(2 * p + 1) * N + n]);
        synvec_rev v = *r;
        v.nchan = 2 * npair;
        v.X = X;
        rc = synvec_list_push(out, &v);
    }
    amb_free(X);
    if (rc != AMB_OK)
        synvec_list_release(out);
    return rc;
}

int synvec_orbit_slowroll(const synvec_list *l, double speed, double rel_tol,
                          double complex *ref, amb_diag *diag)
{
    if (rel_tol <= 0)
        rel_tol = 0.05;
    const size_t per = l->nchan * l->norder;
    memset(ref, 0, per * sizeof *ref);
    size_t cnt = 0;
    double best = INFINITY, best_speed = NAN;
    for (size_t i = 0; i < l->n; i++) {
        const synvec_rev *r = &l->rev[i];
        double d = fabs(r->speed - speed);
        if (d < best) {
            best = d;
            best_speed = r->speed;
        }
        if (d > rel_tol * speed)
            continue;
        for (size_t k = 0; k < per; k++)   /* coherent mean, weighted by revolutions */
            ref[k] += (double)r->nrev * r->X[k];
        cnt += r->nrev;
    }
    if (cnt == 0)
        return amb_diag_set(diag, 0, 0, "no revolutions within %.0f%% of the slow-roll "
                            "speed %.1f rad/s (%.0f rpm); the nearest is %.1f rad/s (%.0f "
                            "rpm)", 100 * rel_tol, speed, speed * 30 / M_PI, best_speed,
                            best_speed * 30 / M_PI);
    for (size_t k = 0; k < per; k++)
        ref[k] /= (double)cnt;
    return AMB_OK;
}

void synvec_orbit_subtract(synvec_list *l, const double complex *ref)
{
    const size_t per = l->nchan * l->norder;
    for (size_t i = 0; i < l->n; i++)
        for (size_t k = 0; k < per; k++)
            l->rev[i].X[k] -= ref[k];
}

void synvec_orbit_sample(double complex X, double complex Y, double cx, double cy,
                         size_t npts, double *x, double *y)
{
    for (size_t j = 0; j < npts; j++) {
        const double complex e = cexp(I * 2 * M_PI * (double)j / (double)npts);
        x[j] = cx + creal(X * e);
        y[j] = cy + creal(Y * e);
    }
}

int synvec_orbit_raw(acq_source *src, const acq_map *map, double t0, double t1,
                     double **xy, size_t *cap, size_t *n, amb_diag *diag)
{
    const size_t ns = map->nstation;
    const double fs = acq_source_info(src)->fs_hz;
    int *xi = amb_alloc(ns, sizeof *xi), *yi = amb_alloc(ns, sizeof *yi), rc = AMB_ENOMEM;
    acq_block b;
    acq_block_init(&b);
    *n = 0;
    *cap = (size_t)fmin(SYNVEC_ORBIT_RAW_MAX, ceil((t1 - t0) * fs) + 4);
    *xy = amb_alloc(*cap * 2 * (ns ? ns : 1), sizeof **xy);
    if (!xi || !yi || !*xy)
        goto done;
    if ((rc = acq_calib_resolve(map, acq_source_info(src), xi, yi, diag)) != AMB_OK)
        goto done;
    double *raw = *xy;
    const size_t c = *cap;
    while ((rc = acq_source_next(src, &b, diag)) == AMB_OK && *n < c) {
        if (b.t0 + (double)b.nsamp / fs < t0)
            continue;
        if (b.t0 > t1)
            break;
        for (size_t i = 0; i < b.nsamp && *n < c; i++) {
            const double ts = b.t0 + (double)i / fs;
            if (ts < t0 || ts > t1)
                continue;
            for (size_t s = 0; s < ns; s++) {
                raw[2 * s * c + *n] = acq_calib_eval(&map->station[s].xcal,
                                                     b.x[(size_t)xi[s] * b.stride + i]);
                raw[(2 * s + 1) * c + *n] = acq_calib_eval(&map->station[s].ycal,
                                                           b.x[(size_t)yi[s] * b.stride + i]);
            }
            (*n)++;
        }
    }
    if (rc >= 0)
        rc = AMB_OK;
done:
    if (rc != AMB_OK) {
        *xy = amb_free(*xy);
        *n = 0;
    }
    acq_block_release(&b);
    amb_free(xi);
    amb_free(yi);
    return rc;
}
