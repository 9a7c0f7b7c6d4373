/* acq_angle.c - knots of the rotor angle from key edges or a speed channel. */
#include "acq_angle.h"

#include <math.h>
#include <string.h>

#include "acq_keyfit.h"

#define TWO_PI (2.0 * M_PI)

struct acq_angle {
    acq_angle_params p;
    acq_angle_knot *q;          /* ready knots */
    size_t qhead, qlen, qcap;
    acq_angle_stats st;
    /* key mode */
    acq_keyfit *kf;             /* edges -> smoothed marks, faults */
    int have_last;
    double last;                /* s, last edge pushed */
    /* speed mode */
    int started;
    double T0;
    long long F0, next;
    int in_run;
    double pt, pw;              /* time and speed of the previous sample of the run */
    double theta, mark;         /* rad: angle since the run began, next multiple of 2 pi */
};

int acq_angle_create(const acq_angle_params *p, acq_angle **out)
{
    *out = NULL;
    if (!p || (p->mode != ACQ_ANGLE_KEY && p->mode != ACQ_ANGLE_SPEED) ||
        !(p->min_speed >= 0) || !isfinite(p->max_jump) ||
        (p->mode == ACQ_ANGLE_SPEED && (!(p->fs_hz > 0) || !isfinite(p->fs_hz))))
        return AMB_EINPUT;
    acq_angle *a = amb_calloc(1, sizeof *a);
    if (!a)
        return AMB_ENOMEM;
    a->p = *p;
    if (a->p.min_speed == 0)
        a->p.min_speed = 1.0;
    if (a->p.max_jump == 0)
        a->p.max_jump = 0.25;
    if (p->mode == ACQ_ANGLE_KEY) {
        acq_keyfit_params kp = { p->fs_hz > 0 && isfinite(p->fs_hz) ? p->fs_hz : 0.0,
                                 a->p.min_speed, p->max_speed > 0 ? p->max_speed : 0.0,
                                 p->key_window > 0 ? p->key_window : 0.0 };
        int rc = acq_keyfit_create(&kp, &a->kf);
        if (rc != AMB_OK) {
            acq_angle_free(a);
            return rc;
        }
    }
    *out = a;
    return AMB_OK;
}

acq_angle *acq_angle_free(acq_angle *a)
{
    if (a) {
        acq_keyfit_free(a->kf);
        amb_free(a->q);
        amb_free(a);
    }
    return NULL;
}

static int push_knot(acq_angle *a, double t, double theta, double omega, int start)
{
    if (a->qhead > 0 && a->qhead + a->qlen == a->qcap) {
        memmove(a->q, a->q + a->qhead, a->qlen * sizeof *a->q);
        a->qhead = 0;
    }
    if (a->qhead + a->qlen == a->qcap) {
        size_t cap = a->qcap ? 2 * a->qcap : 32;
        acq_angle_knot *q = amb_realloc(a->q, cap, sizeof *q);
        if (!q)
            return AMB_ENOMEM;
        a->q = q;
        a->qcap = cap;
    }
    a->q[a->qhead + a->qlen++] = (acq_angle_knot){ t, theta, omega, start };
    a->st.nknot++;
    return AMB_OK;
}

/* Move the marks the key fit has ready into the knot queue. */
static int drain(acq_angle *a)
{
    acq_keyfit_mark m[64];
    size_t n;
    while ((n = acq_keyfit_pop(a->kf, m, 64)) > 0)
        for (size_t i = 0; i < n; i++) {
            int rc = push_knot(a, m[i].t, TWO_PI * (double)m[i].k, m[i].omega, m[i].start);
            if (rc != AMB_OK)
                return rc;
        }
    return AMB_OK;
}

int acq_angle_push_edges(acq_angle *a, const double *t, size_t n, amb_diag *diag)
{
    if (a->p.mode != ACQ_ANGLE_KEY)
        return amb_diag_set(diag, 0, 0, "key edges given to a speed-mode angle");
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(t[i]) || (a->have_last && !(t[i] > a->last)))
            return amb_diag_set(diag, 0, 0, "keyphasor edge at t = %.9g s is not after "
                                "the previous one (t = %.9g s); expected increasing times",
                                t[i], a->last);
        a->have_last = 1;
        a->last = t[i];
        int rc = acq_keyfit_push(a->kf, t[i]);
        if (rc == AMB_OK)
            rc = drain(a);
        if (rc != AMB_OK)
            return rc;
    }
    return AMB_OK;
}

/* Speed mode: one more sample (time tt, speed w) of the current run. */
static int speed_sample(acq_angle *a, double tt, double w)
{
    if (!isfinite(w) || w < a->p.min_speed) {
        if (a->in_run)
            a->st.nbreak++;
        a->in_run = 0;
        return AMB_OK;
    }
    if (!a->in_run) {
        a->in_run = 1;
        a->theta = 0.0;
        a->mark = TWO_PI;
        a->pt = tt;
        a->pw = w;
        a->st.nedge++;
        return push_knot(a, tt, 0.0, w, 1);
    }
    const double dt = tt - a->pt, w0 = a->pw, w1 = w;
    const double dth = 0.5 * (w0 + w1) * dt;          /* trapezoid */
    while (a->theta + dth >= a->mark) {
        /* theta_prev + w0 tau + (w1 - w0) tau^2 / (2 dt) = mark, omega linear in dt */
        double qa = (w1 - w0) / (2.0 * dt), c = a->theta - a->mark;  /* c <= 0 */
        double disc = w0 * w0 - 4.0 * qa * c;
        double tau = disc > 0 ? -2.0 * c / (w0 + sqrt(disc)) : dt;
        if (tau > dt)
            tau = dt;
        a->st.nedge++;
        int rc = push_knot(a, a->pt + tau, a->mark, w0 + (w1 - w0) * tau / dt, 0);
        if (rc != AMB_OK)
            return rc;
        a->mark += TWO_PI;
    }
    a->theta += dth;
    a->pt = tt;
    a->pw = w;
    return AMB_OK;
}

int acq_angle_push_speed(acq_angle *a, const double *w, size_t n, long long first,
                         double t0, amb_diag *diag)
{
    if (a->p.mode != ACQ_ANGLE_SPEED)
        return amb_diag_set(diag, 0, 0, "speed samples given to a key-mode angle");
    if (n == 0)
        return AMB_OK;
    if (!a->started) {
        a->started = 1;
        a->T0 = t0;
        a->F0 = first;
        a->next = first;
    }
    if (first != a->next && a->in_run) {   /* samples lost: the integral is broken */
        a->in_run = 0;
        a->st.nbreak++;
    }
    for (size_t i = 0; i < n; i++) {
        double tt = a->T0 + (double)(first + (long long)i - a->F0) / a->p.fs_hz;
        int rc = speed_sample(a, tt, w[i]);
        if (rc != AMB_OK)
            return rc;
    }
    a->next = first + (long long)n;
    return AMB_OK;
}

/* Key mode: end the run in the fit and take its last marks. */
static int key_end(acq_angle *a)
{
    int rc = acq_keyfit_end_run(a->kf);
    return rc == AMB_OK ? drain(a) : rc;
}

int acq_angle_break(acq_angle *a)
{
    if (a->p.mode == ACQ_ANGLE_KEY)
        return key_end(a);
    if (a->in_run)
        a->st.nbreak++;
    a->in_run = 0;
    return AMB_OK;
}

int acq_angle_advance(acq_angle *a, double t)
{
    if (a->p.mode != ACQ_ANGLE_KEY)
        return AMB_OK;
    int rc = acq_keyfit_advance(a->kf, t);
    return rc == AMB_OK ? drain(a) : rc;
}

int acq_angle_finish(acq_angle *a)
{
    if (a->p.mode == ACQ_ANGLE_KEY) {
        int rc = acq_keyfit_finish(a->kf);
        return rc == AMB_OK ? drain(a) : rc;
    }
    a->in_run = 0;
    return AMB_OK;
}

size_t acq_angle_pop(acq_angle *a, acq_angle_knot *out, size_t cap)
{
    size_t n = a->qlen < cap ? a->qlen : cap;
    if (n == 0)
        return 0;
    memcpy(out, a->q + a->qhead, n * sizeof *out);
    a->qhead += n;
    a->qlen -= n;
    if (a->qlen == 0)
        a->qhead = 0;
    return n;
}

int acq_angle_zero_arbitrary(const acq_angle *a)
{
    return a->p.mode == ACQ_ANGLE_SPEED;
}

void acq_angle_stats_get(const acq_angle *a, acq_angle_stats *st)
{
    *st = a->st;
    st->scatter_s = NAN;
    if (a->kf) {
        acq_keyfit_stats ks;
        acq_keyfit_stats_get(a->kf, &ks);
        st->nedge = ks.nedge;
        st->nknot = ks.nknot;
        st->nbreak = ks.nbreak;
        memcpy(st->nfault, ks.nfault, sizeof st->nfault);
        st->nresid = ks.nresid;
        st->scatter_s = ks.scatter_s;
        st->angle_sd_s = ks.angle_sd_s;
        st->nloose = ks.nloose;
    }
}

const acq_key_fault *acq_angle_faults(const acq_angle *a, size_t *n)
{
    *n = 0;
    return a->kf ? acq_keyfit_faults(a->kf, n) : NULL;
}

double acq_angle_lag_s(const acq_angle *a, double max_period)
{
    return a->p.mode == ACQ_ANGLE_KEY ? acq_keyfit_lag_s(a->kf, max_period) : 0.0;
}

/* theta(t) between knots: cubic Hermite in t, s = (t - ta)/D, D = tb - ta. */
double acq_angle_theta(const acq_angle_knot *a, const acq_angle_knot *b, double t)
{
    const double D = b->t - a->t, u = (t - a->t) / D, u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * a->theta + (u3 - 2 * u2 + u) * D * a->omega +
           (-2 * u3 + 3 * u2) * b->theta + (u3 - u2) * D * b->omega;
}

/* dtheta/du of the cubic at u. */
static double dthdu(const acq_angle_knot *a, const acq_angle_knot *b, double u)
{
    const double D = b->t - a->t, u2 = u * u;
    return (6 * u2 - 6 * u) * a->theta + (3 * u2 - 4 * u + 1) * D * a->omega +
           (-6 * u2 + 6 * u) * b->theta + (3 * u2 - 2 * u) * D * b->omega;
}

double acq_angle_speed(const acq_angle_knot *a, const acq_angle_knot *b, double t)
{
    return dthdu(a, b, (t - a->t) / (b->t - a->t)) / (b->t - a->t);
}

double acq_angle_time(const acq_angle_knot *a, const acq_angle_knot *b, double theta)
{
    const double D = b->t - a->t;
    double u = (theta - a->theta) / (b->theta - a->theta);   /* constant-speed guess */
    for (int it = 0; it < 30; it++) {
        double f = acq_angle_theta(a, b, a->t + u * D) - theta, d = dthdu(a, b, u);
        if (!(d > 0))
            break;
        double du = f / d;
        u -= du;
        if (fabs(du) < 1e-14)
            break;
    }
    return a->t + u * D;
}
