/* simulate.c - run-up / constant-speed time simulation of the closed loop (simulate.h). */
#include "simulate.h"

#include <complex.h>
#include <math.h>
#include <string.h>

#include <lapacke.h>

#include "amb_base.h"
#include "closed_loop.h"
#include "expm.h"
#include "fe_dense.h"
#include "fe_reduce.h"
#include "ctrl_tustin.h"
#include "rng.h"
#include "sim_gravity.h"
#include "zdense.h"

/* Discretisation at one speed of the grid. */
typedef struct grid_pt {
    long idx;               /* grid index, -1: empty */
    double w;               /* rad/s */
    double *Phi;            /* nx x nx */
    double complex *Psi;    /* nx */
} grid_pt;

struct simulate {
    simulate_opts o;
    simulate_info info;
    rotor_unbalance *unb;
    amb_axis *ax;
    fe_dense *d;
    closed_loop *cl;
    size_t nx, nq, nsta, naxis;
    double T;               /* s, sample period */
    long ngrid;             /* grid intervals between w0 and w1 (0: one speed) */
    double dgrid;           /* rad/s per interval */
    double *R;              /* 2 nsta rows of nx: station x, y */
    double complex *bu;     /* nx, input of F_u */
    grid_pt g[2];
    double *x, *xn, *tmp;
    long long k;            /* next sample */
    rng noise;              /* sensor noise generator */
    /* nonlinear */
    amb_nl *nl;             /* naxis */
    double *bf;             /* naxis x nx force inputs */
    double *k1, *k2, *k3, *k4, *xs;
    sim_key key;            /* keyphasor channel */
    /* digital controller */
    int digital;
    size_t np;              /* plant states: rotor 2 nq, then amplifier states */
    size_t dq;              /* computation delay, samples */
    double *Ap0;            /* np x np plant at zero speed (bearing ks included) */
    double *Bp;             /* np x naxis: input of each axis's current command */
    double complex *bup;    /* np, rotating-force input of the plant */
    amb_ctrl_ss *dc;        /* per axis: the PID discretised by Tustin's rule */
    long *ic, *iq;          /* per axis: first controller state, first queue state */
    sim_record rec;         /* the logged channels' static values, offsets, glitches */
    sim_gravity *grav;      /* the weight (NULL: none) */
    double *sag, *icur;     /* 2 nsta m, naxis A: static values under the weight */
};

/* ---------------------------------------------------------------- speed profile */

void simulate_speed(const simulate_opts *o, double t, double *omega, double *theta)
{
    double tr = o->ramp_time > 0 ? o->ramp_time : o->duration;
    double a = tr > 0 ? (o->w1 - o->w0) / tr : 0.0;
    if (t <= tr) {
        *omega = o->w0 + a * t;
        *theta = o->theta0 + o->w0 * t + 0.5 * a * t * t;
    } else {
        *omega = o->w1;
        *theta = o->theta0 + o->w0 * tr + 0.5 * a * tr * tr + o->w1 * (t - tr);
    }
}

/* Omega' at time t. */
static double speed_rate(const simulate_opts *o, double t)
{
    double tr = o->ramp_time > 0 ? o->ramp_time : o->duration;
    return tr > 0 && t < tr ? (o->w1 - o->w0) / tr : 0.0;
}

/* ---------------------------------------------------------------- discretisation */

/* The digital closed loop at speed w: the plant (rotor with ks, amplifiers) discretised
 * exactly with the currents held over each sample (zero-order hold), the PID discretised
 * by Tustin's rule (digital_setup), and the current computed from sample k applied from
 * sample k + dq on (a queue of dq states per axis). */
static int discretise_digital(simulate *s, double w, grid_pt *g)
{
    size_t np = s->np, nq = s->nq, nx = s->nx, J = s->naxis, na = np + J;
    int rc = AMB_ENOMEM;
    double *Ap = amb_alloc(np * np, sizeof *Ap), *Au = amb_calloc(na * na, sizeof *Au);
    double *E = amb_alloc(na * na, sizeof *E);
    double complex *Z = amb_alloc(np * np, sizeof *Z), *psi = amb_alloc(np, sizeof *psi);
    if (!Ap || !Au || !E || !Z || !psi)
        goto done;
    memcpy(Ap, s->Ap0, np * np * sizeof *Ap);
    for (size_t c = 0; c < nq; c++)
        for (size_t r = 0; r < nq; r++)
            Ap[(nq + c) * np + nq + r] -= w * s->cl->MiG[c * nq + r];
    for (size_t c = 0; c < np; c++)
        for (size_t r = 0; r < np; r++)
            Au[c * na + r] = Ap[c * np + r] * s->T;
    for (size_t j = 0; j < J; j++)
        for (size_t r = 0; r < np; r++)
            Au[(np + j) * na + r] = s->Bp[j * np + r] * s->T;
    rc = expm_real(na, Au, E);           /* [[Phi, Gamma], [0, I]] */
    if (rc != AMB_OK)
        goto done;
    double complex ew = cexp(I * w * s->T);
    for (size_t r = 0; r < np; r++) {
        double complex v = ew * s->bup[r];
        for (size_t c = 0; c < np; c++)
            v -= E[c * na + r] * s->bup[c];
        psi[r] = v;
    }
    for (size_t k = 0; k < np * np; k++)
        Z[k] = -Ap[k];
    for (size_t r = 0; r < np; r++)
        Z[r * np + r] += I * w;
    if ((rc = zdense_solve(np, 1, Z, psi)) != AMB_OK)
        goto done;
    double *A = g->Phi;
    memset(A, 0, nx * nx * sizeof *A);
    for (size_t c = 0; c < np; c++)
        for (size_t r = 0; r < np; r++)
            A[c * nx + r] = E[c * na + r];
    for (size_t j = 0; j < J; j++) {
        const amb_ctrl_ss *dc = &s->dc[j];
        const double *sr = s->cl->sens + j * nq;
        size_t q0 = (size_t)s->iq[j], qd = q0 + s->dq - 1, c0 = (size_t)s->ic[j];
        int nc = dc->n;
        for (size_t r = 0; r < np; r++)
            A[qd * nx + r] = E[(np + j) * na + r];             /* Gamma: oldest current */
        /* xc+ = Ad xc + Bd y,  i = Cd xc + Dd y (into the queue's first state) */
        for (size_t c = 0; c < nq; c++) {
            for (int k = 0; k < nc; k++)
                A[c * nx + c0 + (size_t)k] = dc->B[k] * sr[c];
            A[c * nx + q0] = dc->D * sr[c];
        }
        for (int k = 0; k < nc; k++) {
            for (int q = 0; q < nc; q++)
                A[(c0 + (size_t)q) * nx + c0 + (size_t)k] = dc->A[q * nc + k];
            A[(c0 + (size_t)k) * nx + q0] = dc->C[k];
        }
        for (size_t m = 1; m < s->dq; m++)
            A[(q0 + m - 1) * nx + q0 + m] = 1.0;
    }
    for (size_t r = 0; r < nx; r++)
        g->Psi[r] = r < np ? psi[r] : 0;
    g->w = w;
    rc = AMB_OK;
done:
    amb_free(Ap);
    amb_free(Au);
    amb_free(E);
    amb_free(Z);
    amb_free(psi);
    return rc;
}

/* Phi = e^{A T}, Psi = (i w I - A)^-1 (e^{i w T} I - Phi) b_u at speed w. */
static int discretise(simulate *s, double w, grid_pt *g)
{
    if (s->digital)
        return discretise_digital(s, w, g);
    size_t nx = s->nx;
    int rc = AMB_ENOMEM;
    double *AT = amb_alloc(nx * nx, sizeof *AT);
    double complex *Z = amb_alloc(nx * nx, sizeof *Z);
    if (!AT || !Z)
        goto done;
    closed_loop_set_speed(s->cl, w);
    for (size_t k = 0; k < nx * nx; k++)
        AT[k] = s->cl->A[k] * s->T;
    rc = expm_real(nx, AT, g->Phi);
    if (rc != AMB_OK)
        goto done;
    double complex ew = cexp(I * w * s->T);
    for (size_t r = 0; r < nx; r++) {
        double complex v = ew * s->bu[r];
        for (size_t c = 0; c < nx; c++)
            v -= g->Phi[c * nx + r] * s->bu[c];
        g->Psi[r] = v;
    }
    for (size_t k = 0; k < nx * nx; k++)
        Z[k] = -s->cl->A[k];
    for (size_t r = 0; r < nx; r++)
        Z[r * nx + r] += I * w;
    rc = zdense_solve(nx, 1, Z, g->Psi);
    g->w = w;
done:
    amb_free(AT);
    amb_free(Z);
    return rc;
}

/* Make slots 0 and 1 hold grid points j and j + 1 (j + 1 only if the grid has it). */
static int bracket(simulate *s, long j)
{
    if (s->g[0].idx != j) {
        if (s->g[1].idx == j) {
            grid_pt t = s->g[0];
            s->g[0] = s->g[1];
            s->g[1] = t;
        } else {
            int rc = discretise(s, s->o.w0 + (double)j * s->dgrid, &s->g[0]);
            if (rc != AMB_OK)
                return rc;
            s->g[0].idx = j;
        }
    }
    if (j < s->ngrid && s->g[1].idx != j + 1) {
        int rc = discretise(s, s->o.w0 + (double)(j + 1) * s->dgrid, &s->g[1]);
        if (rc != AMB_OK)
            return rc;
        s->g[1].idx = j + 1;
    }
    return AMB_OK;
}

/* x_{k+1} = Phi x_k + Re{c Psi} at mean speed wm, c = (wm^2 - i w') e^{i theta_k}. */
static int step_exact(simulate *s, double wm, double wdot, double theta)
{
    size_t nx = s->nx;
    double u = s->ngrid ? (wm - s->o.w0) / s->dgrid : 0.0;
    long j = (long)floor(u);
    if (j < 0)
        j = 0;
    if (j > s->ngrid - 1)
        j = s->ngrid > 0 ? s->ngrid - 1 : 0;
    double f = s->ngrid ? u - (double)j : 0.0;
    if (f < 0)
        f = 0;
    if (f > 1)
        f = 1;
    int rc = bracket(s, j);
    if (rc != AMB_OK)
        return rc;
    double complex c = (wm * wm - I * wdot) * cexp(I * theta);
    const grid_pt *a = &s->g[0], *b = &s->g[1];
    int two = s->ngrid > 0 && f > 0.0;
    for (size_t r = 0; r < nx; r++) {
        double complex ps = a->Psi[r];
        if (two)
            ps += f * (b->Psi[r] - a->Psi[r]);
        s->xn[r] = creal(c * ps);
    }
    for (size_t col = 0; col < nx; col++) {
        double xc = s->x[col];
        if (xc == 0.0)
            continue;
        const double *pa = a->Phi + col * nx;
        if (!two) {
            for (size_t r = 0; r < nx; r++)
                s->xn[r] += pa[r] * xc;
        } else {
            const double *pb = b->Phi + col * nx;
            double ca = (1.0 - f) * xc, cb = f * xc;
            for (size_t r = 0; r < nx; r++)
                s->xn[r] += ca * pa[r] + cb * pb[r];
        }
    }
    double *t = s->x;
    s->x = s->xn;
    s->xn = t;
    return AMB_OK;
}

/* ---------------------------------------------------------------- nonlinear */

/* xd = A(w) x + Re{(w^2 - i w') e^{i theta} b_u} + sum_j bf_j (f_nl - f_lin). */
static void deriv(const simulate *s, double t, const double *x, double *xd)
{
    const closed_loop *cl = s->cl;
    size_t nx = s->nx, nq = s->nq;
    double w, th;
    simulate_speed(&s->o, t, &w, &th);
    double complex c = (w * w - I * speed_rate(&s->o, t)) * cexp(I * th);
    for (size_t r = 0; r < nx; r++)
        xd[r] = creal(c * s->bu[r]);
    for (size_t col = 0; col < nx; col++) {
        double xc = x[col];
        if (xc == 0.0)
            continue;
        const double *a = cl->A0 + col * nx;
        for (size_t r = 0; r < nx; r++)
            xd[r] += a[r] * xc;
    }
    for (size_t col = 0; col < nq; col++) {
        double vc = w * x[nq + col];
        const double *g = cl->MiG + col * nq;
        for (size_t r = 0; r < nq; r++)
            xd[nq + r] -= g[r] * vc;
    }
    for (size_t r = 0; s->grav && r < nx; r++)
        xd[r] += s->grav->bg[r];            /* the weight */
    for (size_t j = 0; j < s->naxis; j++) {
        double d, i;
        sim_gravity_axis_state(cl, j, x, NULL, &d, &i);
        double df = amb_model_nl_force(&s->nl[j], d, i, NULL, NULL) -
                    (s->ax[j].ki * i + s->ax[j].ks * d);
        const double *bf = s->bf + j * nx;
        for (size_t r = nq; r < 2 * nq; r++)
            xd[r] += df * bf[r];
    }
}

static void step_rk4(simulate *s, double t0)
{
    size_t nx = s->nx, n = s->info.nsub;
    double h = s->T / (double)n;
    double *x = s->x;
    for (size_t q = 0; q < n; q++) {
        double t = t0 + (double)q * h;
        deriv(s, t, x, s->k1);
        for (size_t r = 0; r < nx; r++)
            s->xs[r] = x[r] + 0.5 * h * s->k1[r];
        deriv(s, t + 0.5 * h, s->xs, s->k2);
        for (size_t r = 0; r < nx; r++)
            s->xs[r] = x[r] + 0.5 * h * s->k2[r];
        deriv(s, t + 0.5 * h, s->xs, s->k3);
        for (size_t r = 0; r < nx; r++)
            s->xs[r] = x[r] + h * s->k3[r];
        deriv(s, t + h, s->xs, s->k4);
        for (size_t r = 0; r < nx; r++)
            x[r] += h / 6.0 * (s->k1[r] + 2.0 * s->k2[r] + 2.0 * s->k3[r] + s->k4[r]);
    }
}

/* ---------------------------------------------------------------- create */

/* The plant and the state layout of the digital loop. */
static int digital_setup(simulate *s, amb_diag *diag)
{
    const closed_loop *cl = s->cl;
    size_t nq = cl->nq, J = s->naxis;
    double dmax = 0;
    size_t namp = 0;
    for (size_t j = 0; j < J; j++) {
        const amb_axis *a = &s->ax[j];
        if (!(a->pid.kp >= 0 && a->pid.kint >= 0 && a->pid.kd >= 0 && a->pid.fb >= 0 &&
              a->amp_bw >= 0 && a->delay >= 0) || (a->pid.kd > 0 && !(a->pid.fb > 0)))
            return amb_diag_set(diag, 0, 0, "bearing axis %zu: gains must be >= 0, with "
                                "fb > 0 when kd > 0", j + 1);
        if (a->delay > dmax)
            dmax = a->delay;
        namp += a->amp_bw > 0;
    }
    s->dq = (size_t)floor(dmax * s->o.fs_hz + 0.5);
    if (s->dq < 1)
        s->dq = 1;
    s->nq = nq;
    s->np = 2 * nq + namp;
    size_t np = s->np, n = np;
    s->dc = amb_alloc(J + 1, sizeof *s->dc);
    s->ic = amb_alloc(J + 1, sizeof *s->ic);
    s->iq = amb_alloc(J + 1, sizeof *s->iq);
    s->Ap0 = amb_calloc(np * np, sizeof *s->Ap0);
    s->Bp = amb_calloc(np * J + 1, sizeof *s->Bp);
    s->bup = amb_alloc(np, sizeof *s->bup);
    double *mib = amb_alloc(nq, sizeof *mib);
    if (!s->dc || !s->ic || !s->iq || !s->Ap0 || !s->Bp || !s->bup || !mib) {
        amb_free(mib);
        return AMB_ENOMEM;
    }
    size_t nx0 = cl->nx;      /* 2 nq: the free rotor */
    for (size_t c = 0; c < nx0; c++)
        for (size_t r = 0; r < nx0; r++)
            s->Ap0[c * np + r] = cl->A0[c * nx0 + r];
    size_t amp = 2 * nq;
    for (size_t j = 0; j < J; j++) {
        const amb_axis *a = &s->ax[j];
        const double *b = cl->brg + j * nq;
        for (size_t r = 0; r < nq; r++) {
            double v = 0;
            for (size_t k = 0; k < nq; k++)
                v += cl->Mi[k * nq + r] * b[k];
            mib[r] = v;
        }
        /* f = ks d + ki i: the negative stiffness is the plant's */
        for (size_t c = 0; c < nq; c++)
            for (size_t r = 0; r < nq; r++)
                s->Ap0[c * np + nq + r] += a->ks * mib[r] * b[c];
        if (a->amp_bw > 0) {
            s->Ap0[amp * np + amp] = -a->amp_bw;
            for (size_t r = 0; r < nq; r++)
                s->Ap0[amp * np + nq + r] = a->ki * mib[r];
            s->Bp[j * np + amp] = a->amp_bw;
            amp++;
        } else {
            for (size_t r = 0; r < nq; r++)
                s->Bp[j * np + nq + r] = a->ki * mib[r];
        }
        /* the PID alone (the amplifier is in the plant, the delay is the queue) */
        amb_axis pid = *a;
        pid.amp_bw = 0;
        pid.delay = 0;
        amb_ctrl_ss c;
        if (amb_model_ctrl_ss(&pid, &c) != AMB_OK) {
            amb_free(mib);
            return amb_diag_set(diag, 0, 0, "bearing axis %zu: bad controller", j + 1);
        }
        ctrl_tustin(&c, s->T, &s->dc[j]);
        s->ic[j] = (long)n;
        n += (size_t)c.n;
    }
    for (size_t j = 0; j < J; j++) {
        s->iq[j] = (long)n;
        n += s->dq;
    }
    s->nx = n;
    amb_free(mib);
    return AMB_OK;
}

/* Largest log|mu| / T over the eigenvalues mu of the n x n matrix A (1/s). */
static int eig_growth(size_t n, const double *A, double T, double *g)
{
    int rc = AMB_ENOMEM;
    double *a = amb_alloc(n * n, sizeof *a), *wr = amb_alloc(n, sizeof *wr);
    double *wi = amb_alloc(n, sizeof *wi), dummy = 0;
    if (a && wr && wi) {
        memcpy(a, A, n * n * sizeof *a);
        lapack_int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', (lapack_int)n, a,
                                        (lapack_int)n, wr, wi, &dummy, 1, &dummy, 1);
        rc = info == 0 ? AMB_OK : AMB_ESINGULAR;
        for (size_t k = 0; rc == AMB_OK && k < n; k++) {
            double m = hypot(wr[k], wi[k]);
            double v = m > 0 ? log(m) / T : -INFINITY;
            if (v > *g)
                *g = v;
        }
    }
    amb_free(a);
    amb_free(wr);
    amb_free(wi);
    return rc;
}

static int check_opts(const fe_model *m, const simulate_opts *o, amb_diag *diag)
{
    if (!(o->fs_hz > 0) || !isfinite(o->fs_hz))
        return amb_diag_set(diag, 0, 0, "sample rate %g Hz; expected > 0", o->fs_hz);
    if (!(o->duration > 0) || !isfinite(o->duration) || o->duration * o->fs_hz > 1e10)
        return amb_diag_set(diag, 0, 0, "duration %g s; expected > 0 and fewer than 1e10 "
                            "samples", o->duration);
    if (!(o->w0 > 0) || !(o->w1 > 0) || !isfinite(o->w0 + o->w1))
        return amb_diag_set(diag, 0, 0, "speeds %g and %g rad/s; expected > 0", o->w0, o->w1);
    if (!(o->ramp_time >= 0) || !(o->noise >= 0) || !(o->wmax >= 0) || !(o->speed_step >= 0))
        return amb_diag_set(diag, 0, 0, "ramp time, noise, mode limit and speed step must "
                            "be >= 0");
    if (o->key_duty < 0 || o->key_duty >= 0.5 || o->key_level < 0)
        return amb_diag_set(diag, 0, 0, "key duty %g; expected 0 < duty < 0.5", o->key_duty);
    if ((o->key_model != SIM_KEY_STEP && o->key_model != SIM_KEY_IDEAL) ||
        !(o->key_jitter >= 0) || !isfinite(o->key_jitter))
        return amb_diag_set(diag, 0, 0, "key model %d, jitter %g s; expected step or ideal, "
                            "jitter >= 0", (int)o->key_model, o->key_jitter);
    for (size_t k = 0; k < o->nunb; k++)
        if (o->unb[k].node >= m->nnode || !(o->unb[k].m >= 0) || !(o->unb[k].e >= 0) ||
            !isfinite(o->unb[k].alpha))
            return amb_diag_set(diag, 0, 0, "unbalance %zu on node %zu; expected a node 1..%zu, "
                                "mass and radius >= 0", k + 1, o->unb[k].node + 1, m->nnode);
    if (m->desc->nsensor == 0)
        return amb_diag_set(diag, 0, 0, "the rotor has no sensor station to log");
    char err[160];
    if (!isfinite(o->gravity[0]) || !isfinite(o->gravity[1]) ||
        hypot(o->gravity[0], o->gravity[1]) > 1e3)
        return amb_diag_set(diag, 0, 0, "gravity (%g, %g) m/s^2; expected at most 1e3",
                            o->gravity[0], o->gravity[1]);
    if (sim_record_check(&o->rec, 2 * m->desc->nsensor, err, sizeof err) != 0)
        return amb_diag_set(diag, 0, 0, "%s", err);
    return AMB_OK;
}

/* The recording chain, and the weight (sim_gravity.h): the linear loops log its static
 * equilibrium on top of the dynamic response (superposition); the nonlinear one carries
 * it as an input and starts on it (create_start). */
static int create_gravity(simulate *s, const fe_model *m, amb_diag *diag)
{
    const simulate_opts *o = &s->o;
    size_t nch = 2 * s->nsta;
    int rc = sim_record_init(&s->rec, &o->rec, nch, o->fs_hz, o->seed);
    if (rc != AMB_OK)
        return rc;
    s->sag = amb_calloc(nch, sizeof *s->sag);
    s->icur = amb_calloc(s->naxis, sizeof *s->icur);
    if (!s->sag || !s->icur)
        return AMB_ENOMEM;
    if (o->gravity[0] == 0 && o->gravity[1] == 0)
        return AMB_OK;
    rc = sim_gravity_create(m, s->d, o->digital ? NULL : s->cl, s->ax, o->gravity,
                            o->nonlinear ? s->nl : NULL, s->bf, &s->grav, diag);
    if (rc != AMB_OK)
        return rc;
    for (size_t c = 0; c < nch; c++) {
        for (size_t r = 0; r < s->nq; r++)
            s->sag[c] += s->R[c * s->nx + r] * s->grav->xs[r];
        s->rec.stat[c] = o->nonlinear ? 0.0 : s->sag[c];
    }
    memcpy(s->icur, s->grav->current, s->naxis * sizeof *s->icur);
    s->info.weight = s->grav->weight;
    return AMB_OK;
}

/* The options with their defaults, the bearings, the rotor model and the closed loop
 * (continuous, or the digital controller's discretisation): s->nx is known after it. */
static int create_model(simulate *s, const fe_model *m, const fe_damping *dmp,
                        const simulate_opts *opts, amb_diag *diag)
{
    const rotor_desc *desc = m->desc;
    s->o = *opts;
    simulate_opts *o = &s->o;
    if (o->key_level == 0)
        o->key_level = 5.0;
    if (o->key_threshold == 0)
        o->key_threshold = 0.5 * o->key_level;
    if (o->key_duty == 0)
        o->key_duty = 0.25;
    if (o->speed_step == 0)
        o->speed_step = 2.0;
    if (o->wmax == 0)
        o->wmax = o->nonlinear ? 1e4 : 5e4;
    s->T = 1.0 / o->fs_hz;
    s->nsta = desc->nsensor;
    s->naxis = 2 * desc->namb;
    s->g[0].idx = s->g[1].idx = -1;
    s->unb = amb_alloc(o->nunb + 1, sizeof *s->unb);
    s->ax = amb_alloc(s->naxis + 1, sizeof *s->ax);
    if (!s->unb || !s->ax)
        return AMB_ENOMEM;
    if (o->nunb > 0)            /* opts->unb may be NULL without unbalance */
        memcpy(s->unb, opts->unb, o->nunb * sizeof *s->unb);
    o->unb = s->unb;
    if (opts->ax)
        memcpy(s->ax, opts->ax, s->naxis * sizeof *s->ax);
    else
        amb_model_axes(desc, s->ax);
    o->ax = s->ax;

    /* the rotor model */
    int rc;
    if (o->full_model || m->ndof < 2)
        rc = fe_dense_full(m, dmp, &s->d);
    else
        rc = fe_reduce_create(m, dmp, m->ndof - 1, o->wmax, &s->d);
    if (rc != AMB_OK)
        return rc;
    s->digital = o->digital;
    if (o->digital && o->nonlinear)
        return amb_diag_set(diag, 0, 0, "the digital controller is simulated with the "
                            "linearised bearings only; expected one of digital, nonlinear");
    closed_loop_opts co = { o->digital ? CLOSED_LOOP_FREE : CLOSED_LOOP_CONTROLLER, 0, s->ax };
    rc = closed_loop_create(s->d, desc, &co, &s->cl, diag);
    if (rc != AMB_OK)
        return rc;
    if (o->digital)
        return digital_setup(s, diag);
    s->nx = s->cl->nx;
    return AMB_OK;
}

/* The state vectors, the sensor rows and the unbalance's input vector b_u. */
static int create_inputs(simulate *s, const fe_model *m)
{
    const rotor_desc *desc = m->desc;
    const simulate_opts *o = &s->o;
    size_t nx = s->nx, nq = s->nq = s->cl->nq;
    s->R = amb_calloc(2 * s->nsta * nx, sizeof *s->R);
    s->bu = amb_alloc(nx, sizeof *s->bu);
    s->x = amb_calloc(nx, sizeof *s->x);
    s->xn = amb_calloc(nx, sizeof *s->xn);
    s->tmp = amb_calloc(nx, sizeof *s->tmp);
    double complex *F = amb_calloc(m->ndof, sizeof *F);
    for (int q = 0; q < 2; q++) {
        s->g[q].Phi = amb_alloc(nx * nx, sizeof *s->g[q].Phi);
        s->g[q].Psi = amb_alloc(nx, sizeof *s->g[q].Psi);
    }
    if (!s->R || !s->bu || !s->x || !s->xn || !s->tmp || !F || !s->g[0].Phi ||
        !s->g[0].Psi || !s->g[1].Phi || !s->g[1].Psi) {
        amb_free(F);
        return AMB_ENOMEM;
    }
    for (size_t q = 0; q < s->nsta; q++)
        for (int c = 0; c < 2; c++)
            fe_dense_dof(s->d, 4 * desc->sensor[q].node + (size_t)c, s->R + (2 * q + (size_t)c) * nx);
    for (size_t k = 0; k < o->nunb; k++) {
        double complex W = o->unb[k].m * o->unb[k].e * cexp(I * o->unb[k].alpha);
        F[4 * o->unb[k].node] += W;
        F[4 * o->unb[k].node + 1] += -I * W;
    }
    if (o->digital) {
        closed_loop_force_input_c(s->cl, F, s->bup);   /* the rotor part (2 nq) */
        for (size_t r = 2 * nq; r < s->np; r++)
            s->bup[r] = 0;
    } else {
        closed_loop_force_input_c(s->cl, F, s->bu);
    }
    amb_free(F);
    return AMB_OK;
}

/* Stability at the first and last speed (s->info.max_real) and the spectral radius rho
 * (1/s) for Runge-Kutta's substeps. */
static int create_stability(simulate *s, double *rho)
{
    const simulate_opts *o = &s->o;
    size_t nx = s->nx;
    double mr = -INFINITY;
    *rho = 0;
    int rc = AMB_OK;
    for (int q = 0; o->digital && q < (o->w1 != o->w0 ? 2 : 1); q++) {
        /* the discrete closed loop: growth rate log|mu| / T of its eigenvalues mu */
        rc = discretise(s, q ? o->w1 : o->w0, &s->g[0]);
        if (rc == AMB_OK)
            rc = eig_growth(nx, s->g[0].Phi, s->T, &mr);
        if (rc != AMB_OK)
            return rc;
        s->g[0].idx = -1;
    }
    double complex *lam = o->digital ? NULL : amb_alloc(nx, sizeof *lam);
    if (!o->digital && !lam)
        return AMB_ENOMEM;
    for (int q = 0; !o->digital && q < (o->w1 != o->w0 ? 2 : 1); q++) {
        closed_loop_set_speed(s->cl, q ? o->w1 : o->w0);
        rc = closed_loop_eig(s->cl, lam, NULL);
        if (rc != AMB_OK)
            break;
        for (size_t k = 0; k < nx; k++) {
            if (cabs(lam[k]) > *rho)
                *rho = cabs(lam[k]);
            if (creal(lam[k]) > mr)
                mr = creal(lam[k]);
        }
    }
    amb_free(lam);
    closed_loop_set_speed(s->cl, o->w0);
    s->info.max_real = mr;
    return rc;
}

/* The nonlinear bearings: force laws, input vectors, Runge-Kutta substeps and states. */
static int create_nonlinear(simulate *s, const fe_model *m, double rho, amb_diag *diag)
{
    const rotor_desc *desc = m->desc;
    const simulate_opts *o = &s->o;
    size_t nx = s->nx;
    double wtop = o->w0 > o->w1 ? o->w0 : o->w1;
    s->info.nsub = (size_t)ceil(s->T * (rho + wtop) / 1.5);
    if (s->info.nsub < 1)
        s->info.nsub = 1;
    s->nl = amb_alloc(s->naxis + 1, sizeof *s->nl);
    s->bf = amb_calloc(s->naxis * nx + 1, sizeof *s->bf);
    s->k1 = amb_alloc(nx, sizeof *s->k1);
    s->k2 = amb_alloc(nx, sizeof *s->k2);
    s->k3 = amb_alloc(nx, sizeof *s->k3);
    s->k4 = amb_alloc(nx, sizeof *s->k4);
    s->xs = amb_alloc(nx, sizeof *s->xs);
    if (!s->nl || !s->bf || !s->k1 || !s->k2 || !s->k3 || !s->k4 || !s->xs)
        return AMB_ENOMEM;
    double *fphys = amb_calloc(m->ndof, sizeof *fphys);
    if (!fphys)
        return AMB_ENOMEM;
    int rc = AMB_OK;
    for (size_t j = 0; j < s->naxis && rc == AMB_OK; j++) {
        const rotor_amb *b = &desc->amb[j / 2];
        if (amb_model_nl(b, &s->ax[j], &s->nl[j]) != AMB_OK) {
            rc = amb_diag_set(diag, 0, 0, "bearing %s: the force law needs ki, ks and the "
                              "air gap s0 > 0", b->name);
            break;
        }
        double u[2];
        amb_model_axis_dir(b->axis_angle, (int)(j % 2), u);
        memset(fphys, 0, m->ndof * sizeof *fphys);
        fphys[4 * b->node] = u[0];
        fphys[4 * b->node + 1] = u[1];
        closed_loop_force_input(s->cl, fphys, s->bf + j * nx);
    }
    amb_free(fphys);
    return rc;
}

/* Start on the synchronous steady state: x = Re{(w^2 - i w') e^{i theta0} X},
 * (i w I - A) X = b_u; digital: (e^{i w T} I - A_d) X = Psi_d. */
static int create_start(simulate *s)
{
    const simulate_opts *o = &s->o;
    size_t nx = s->nx;
    double complex *Z = amb_alloc(nx * nx, sizeof *Z), *F = amb_alloc(nx, sizeof *F);
    int rc = AMB_ENOMEM;
    if (!Z || !F)
        goto done;
    if (o->digital) {
        rc = discretise(s, o->w0, &s->g[0]);
        if (rc != AMB_OK)
            goto done;
        s->g[0].idx = 0;            /* grid point 0 is w0 */
        double complex ew = cexp(I * o->w0 * s->T);
        for (size_t k = 0; k < nx * nx; k++)
            Z[k] = -s->g[0].Phi[k];
        for (size_t r = 0; r < nx; r++) {
            Z[r * nx + r] += ew;
            F[r] = s->g[0].Psi[r];
        }
    } else {
        for (size_t k = 0; k < nx * nx; k++)
            Z[k] = -s->cl->A[k];
        for (size_t r = 0; r < nx; r++) {
            Z[r * nx + r] += I * o->w0;
            F[r] = s->bu[r];
        }
    }
    if ((rc = zdense_solve(nx, 1, Z, F)) != AMB_OK)
        goto done;
    double complex c0 = (o->w0 * o->w0 - I * speed_rate(o, 0.0)) * cexp(I * o->theta0);
    for (size_t r = 0; r < nx; r++)
        s->x[r] = creal(c0 * F[r]) + (o->nonlinear && s->grav ? s->grav->xs[r] : 0.0);
done:
    amb_free(Z);
    amb_free(F);
    return rc;
}

int simulate_create(const fe_model *m, const fe_damping *dmp, const simulate_opts *opts,
                    simulate **out, amb_diag *diag)
{
    *out = NULL;
    int rc = check_opts(m, opts, diag);
    if (rc != AMB_OK)
        return rc;
    simulate *s = amb_calloc(1, sizeof *s);
    if (!s)
        return AMB_ENOMEM;
    double rho = 0;
    if ((rc = create_model(s, m, dmp, opts, diag)) != AMB_OK ||
        (rc = create_inputs(s, m)) != AMB_OK || (rc = create_stability(s, &rho)) != AMB_OK)
        goto done;
    const simulate_opts *o = &s->o;
    s->info.nsub = 1;
    if (o->nonlinear && (rc = create_nonlinear(s, m, rho, diag)) != AMB_OK)
        goto done;

    /* the speed grid of the discretisation */
    double span = fabs(o->w1 - o->w0);
    s->ngrid = span > 0 ? (long)ceil(span / o->speed_step) : 0;
    s->dgrid = s->ngrid ? (o->w1 - o->w0) / (double)s->ngrid : 0.0;
    double wtop = o->w0 > o->w1 ? o->w0 : o->w1;
    sim_key_init(&s->key, o->key_model, o->key_level, o->key_threshold, o->key_duty,
                 o->key_jitter, o->seed ^ 0x6B65796A69747472ull, o->fs_hz, wtop);
    if ((rc = create_gravity(s, m, diag)) != AMB_OK || (rc = create_start(s)) != AMB_OK)
        goto done;
    rng_seed(&s->noise, o->seed);
    s->info.nchan = 2 * s->nsta + 3;
    s->info.nsamp = (long long)floor(o->duration * o->fs_hz + 0.5);
    s->info.nmode = s->nq;
    s->info.nstate = s->nx;
    s->info.wmode_max = s->d->w ? s->d->w[s->nq - 1] : 0.0;
    s->info.sag = s->sag;
    s->info.offset = s->rec.offset;
    s->info.gain = s->rec.gain;
    s->info.current = s->icur;
done:
    if (rc != AMB_OK)
        s = simulate_free(s);
    *out = s;
    return rc;
}

simulate *simulate_free(simulate *s)
{
    if (s) {
        amb_free(s->unb);
        amb_free(s->ax);
        closed_loop_free(s->cl);
        fe_dense_free(s->d);
        amb_free(s->R);
        amb_free(s->bu);
        amb_free(s->x);
        amb_free(s->xn);
        amb_free(s->tmp);
        for (int q = 0; q < 2; q++) {
            amb_free(s->g[q].Phi);
            amb_free(s->g[q].Psi);
        }
        amb_free(s->nl);
        amb_free(s->bf);
        amb_free(s->k1);
        amb_free(s->k2);
        amb_free(s->k3);
        amb_free(s->k4);
        amb_free(s->xs);
        amb_free(s->Ap0);
        amb_free(s->Bp);
        amb_free(s->bup);
        amb_free(s->dc);
        amb_free(s->ic);
        amb_free(s->iq);
        sim_record_release(&s->rec);
        sim_gravity_free(s->grav);
        amb_free(s->sag);
        amb_free(s->icur);
        amb_free(s);
    }
    return NULL;
}

const simulate_info *simulate_get_info(const simulate *s)
{
    return &s->info;
}

int simulate_next(simulate *s, size_t nmax, acq_block *b)
{
    long long left = s->info.nsamp - s->k;
    size_t n = left <= 0 ? 0 : (size_t)left < nmax ? (size_t)left : nmax;
    size_t nch = s->info.nchan, nx = s->nx;
    int rc = acq_block_reserve(b, nch, n ? n : 1);
    if (rc != AMB_OK)
        return rc;
    b->first = s->k;
    b->t0 = (double)s->k * s->T;
    b->seq = s->k;
    b->gap_before = 0;
    b->nsamp = 0;
    if (n == 0)
        return AMB_EOF;
    size_t st = b->stride;
    for (size_t q = 0; q < n; q++) {
        double t = (double)s->k * s->T, w, th, w1, th1;
        simulate_speed(&s->o, t, &w, &th);
        b->x[q] = t;
        for (size_t c = 0; c < 2 * s->nsta; c++) {
            const double *row = s->R + c * nx;
            double y = 0;
            for (size_t r = 0; r < s->nq; r++)
                y += row[r] * s->x[r];
            double e = s->o.noise > 0 ? s->o.noise * rng_gauss(&s->noise) : 0.0;
            b->x[(1 + c) * st + q] = sim_record_value(&s->rec, c, s->k, y, e);
        }
        b->x[(nch - 2) * st + q] = w;
        b->x[(nch - 1) * st + q] = sim_key_volts(&s->key, th, w, speed_rate(&s->o, t));
        /* advance to the next sample */
        simulate_speed(&s->o, t + s->T, &w1, &th1);
        if (s->o.nonlinear) {
            step_rk4(s, t);
        } else {
            double wm = (th1 - th) / s->T;
            double wd = (w1 - w) / s->T;
            rc = step_exact(s, wm, wd, th);
            if (rc != AMB_OK)
                return rc;
        }
        s->k++;
    }
    b->nsamp = n;
    return AMB_OK;
}
