/* test_simulate.c - the time simulator against the frequency response, the 1X phase
 * convention, the keyphasor, noise, run-ups and the nonlinear force law; expm. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cmocka.h>

#include "amb_base.h"
#include "bath_fixture.h"
#include "expm.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "fe_modes.h"
#include "simulate.h"
#include "unbalance_resp.h"

/* exp of a rotation generator and of a Jordan block, and a stiff diagonal (squarings). */
static void test_expm(void **state)
{
    (void)state;
    double A[4] = { 0, 3, -3, 0 }, E[4];   /* column-major [[0,-3],[3,0]] */
    assert_int_equal(expm_real(2, A, E), AMB_OK);
    assert_float_equal(E[0], cos(3.0), 1e-14);
    assert_float_equal(E[1], sin(3.0), 1e-14);
    assert_float_equal(E[2], -sin(3.0), 1e-14);
    assert_float_equal(E[3], cos(3.0), 1e-14);
    double J[4] = { -0.5, 0, 1, -0.5 };       /* [[a,1],[0,a]] */
    assert_int_equal(expm_real(2, J, E), AMB_OK);
    assert_float_equal(E[0], exp(-0.5), 1e-15);
    assert_float_equal(E[2], exp(-0.5), 1e-15);
    assert_float_equal(E[1], 0.0, 1e-15);
    double D[9] = { -40, 0, 0, 0, 1e-3, 0, 0, 0, 2.5 };
    double F[9];
    assert_int_equal(expm_real(3, D, F), AMB_OK);
    assert_float_equal(F[0], exp(-40.0), 1e-14 * exp(-40.0) + 1e-30);
    assert_float_equal(F[4], exp(1e-3), 1e-15);
    assert_float_equal(F[8], exp(2.5), 1e-13 * exp(2.5));
}

typedef struct run {
    size_t n;
    double *t, *y, *w, *key;   /* y: 4 channels x n (xA yA xB yB) */
} run;

static run simulate_all(const fe_model *m, const fe_damping *dm, const simulate_opts *o)
{
    simulate *s = NULL;
    assert_int_equal(simulate_create(m, dm, o, &s, NULL), AMB_OK);
    const simulate_info *in = simulate_get_info(s);
    assert_int_equal(in->nchan, 7);
    run r;
    r.n = (size_t)in->nsamp;
    r.t = malloc(r.n * sizeof *r.t);
    r.y = malloc(4 * r.n * sizeof *r.y);
    r.w = malloc(r.n * sizeof *r.w);
    r.key = malloc(r.n * sizeof *r.key);
    acq_block b;
    acq_block_init(&b);
    size_t got = 0;
    int rc;
    while ((rc = simulate_next(s, 3000, &b)) == AMB_OK) {
        assert_int_equal(b.first, (long long)got);
        for (size_t k = 0; k < b.nsamp; k++) {
            r.t[got + k] = b.x[k];
            for (int c = 0; c < 4; c++)
                r.y[c * r.n + got + k] = b.x[(1 + c) * b.stride + k];
            r.w[got + k] = b.x[5 * b.stride + k];
            r.key[got + k] = b.x[6 * b.stride + k];
        }
        got += b.nsamp;
    }
    assert_int_equal(rc, AMB_EOF);
    assert_int_equal(got, r.n);
    acq_block_release(&b);
    simulate_free(s);
    return r;
}

static void run_free(run *r)
{
    free(r->t);
    free(r->y);
    free(r->w);
    free(r->key);
}

/* Rising edges of the key at 2.5 V by linear interpolation between samples (as a
 * keyphasor detector does); returns the count. */
static size_t key_edges(const run *r, double fs, double *edge, size_t cap)
{
    size_t n = 0;
    for (size_t k = 1; k < r->n && n < cap; k++)
        if (r->key[k - 1] < 2.5 && r->key[k] >= 2.5)
            edge[n++] = ((double)(k - 1) + (2.5 - r->key[k - 1]) / (r->key[k] - r->key[k - 1])) / fs;
    return n;
}

/* 1X of channel c by a DFT over the whole revolutions between the first and the last
 * key edge, the angle interpolated linearly between edges: X = (2/N) sum y e^{-i theta}. */
static double complex onex(const run *r, int c, const double *edge, size_t ne, double fs)
{
    double complex s = 0;
    size_t cnt = 0, e = 0;
    for (size_t k = 0; k < r->n; k++) {
        double t = (double)k / fs;
        if (t < edge[0] || t >= edge[ne - 1])
            continue;
        while (e + 2 < ne && t >= edge[e + 1])
            e++;
        double th = 2 * M_PI * ((double)e + (t - edge[e]) / (edge[e + 1] - edge[e]));
        s += r->y[(size_t)c * r->n + k] * cexp(-I * th);
        cnt++;
    }
    return 2.0 * s / (double)cnt;
}

typedef struct model {
    bath_fixture f;
    fe_model *m;
    fe_damping *dm;
} model;

static void model_init(model *md)
{
    bath_fixture_init(&md->f, BATH_OUTBOARD);
    assert_int_equal(fe_model_create(&md->f.d, &md->m, NULL), AMB_OK);
    assert_int_equal(fe_damping_create(md->m, &md->f.d.damping, 0, &md->dm, NULL), AMB_OK);
}

static void model_release(model *md)
{
    fe_damping_free(md->dm);
    fe_model_free(md->m);
}

/* At constant speed the simulated 1X at both stations, x and y, equals the frequency
 * response of unbalance_resp (full FE model with the full PID dynamic stiffness) within
 * 1 % and 1 deg (the requirement); measured: < 0.03 % and 0.03 deg, the modal truncation at
 * 5e4 rad/s and the DFT's leakage.  Speeds: the three balancing speeds of the samples and
 * one on the first critical speed.  The key edges are where theta = 2 pi k. */
static void test_vs_frequency_response(void **state)
{
    (void)state;
    model md;
    model_init(&md);
    rotor_unbalance u[2] = { { 1, 7e-3, 0.035, 0.0 }, { 13, 5e-3, 0.035, 1.0 } };
    double speeds[4] = { 2000 * M_PI / 30, 2400 * M_PI / 30, 3500 * M_PI / 30, 420 };
    unbalance_resp *p = NULL;
    unbalance_resp_work *w = NULL;
    assert_int_equal(unbalance_resp_create(md.m, md.dm, NULL, &p, NULL), AMB_OK);
    assert_int_equal(unbalance_resp_work_create(p, &w), AMB_OK);
    for (int q = 0; q < 4; q++) {
        simulate_opts o = { 0 };
        o.key_model = SIM_KEY_IDEAL;   /* on purpose: the exact edge times of the ideal key */
        o.fs_hz = 5000;
        o.duration = 1.5;
        o.w0 = o.w1 = speeds[q];
        o.theta0 = -1.0;
        o.unb = u;
        o.nunb = 2;
        run r = simulate_all(md.m, md.dm, &o);
        double edge[400];
        size_t ne = key_edges(&r, 5000, edge, 400);
        assert_true(ne > 40);
        double k0 = floor(o.theta0 / (2 * M_PI)) + 1;   /* the first edge after t = 0 */
        for (size_t e = 0; e < ne; e++) {
            double exact = (2 * M_PI * ((double)e + k0) - o.theta0) / speeds[q];
            assert_float_equal(edge[e], exact, 1e-9);
        }
        double complex X[4];
        assert_int_equal(unbalance_resp_eval(p, w, NULL, u, 2, &speeds[q], 1, X), AMB_OK);
        for (int c = 0; c < 4; c++) {
            double complex S = onex(&r, c, edge, ne, 5000);
            double ratio = cabs(S) / cabs(X[c]), dphi = carg(S / X[c]) * 180 / M_PI;
            if (c == 0)
                printf("# %6.1f rad/s: |sim|/|resp| %.5f, phase %+.4f deg\n", speeds[q], ratio,
                       dphi);
            assert_float_equal(ratio, 1.0, 0.01);
            assert_float_equal(dphi, 0.0, 1.0);
            /* tighter, what the model actually achieves */
            assert_float_equal(ratio, 1.0, 1e-3);
            assert_float_equal(dphi, 0.0, 0.1);
        }
        run_free(&r);
    }
    unbalance_resp_work_free(w);
    unbalance_resp_free(p);
    model_release(&md);
}

/* DESIGN.md: a mass at alpha gives the force m e Omega^2 (cos(theta+alpha), ...) and
 * arg X is a phase lead, so moving the mass from 0 to 90 deg turns every 1X vector by
 * +90 deg with the same amplitude (a linear rotor). */
static void test_phase_convention(void **state)
{
    (void)state;
    model md;
    model_init(&md);
    double complex X[2][4];
    for (int q = 0; q < 2; q++) {
        rotor_unbalance u = { 7, 7e-3, 0.035, q ? M_PI / 2 : 0.0 };
        simulate_opts o = { 0 };
        o.key_model = SIM_KEY_IDEAL;   /* on purpose: the exact edge times of the ideal key */
        o.fs_hz = 5000;
        o.duration = 1.0;
        o.w0 = o.w1 = 2400 * M_PI / 30;
        o.unb = &u;
        o.nunb = 1;
        run r = simulate_all(md.m, md.dm, &o);
        double edge[200];
        size_t ne = key_edges(&r, 5000, edge, 200);
        for (int c = 0; c < 4; c++)
            X[q][c] = onex(&r, c, edge, ne, 5000);
        run_free(&r);
    }
    for (int c = 0; c < 4; c++) {
        assert_float_equal(carg(X[1][c] / X[0][c]) * 180 / M_PI, 90.0, 0.01);
        assert_float_equal(cabs(X[1][c]) / cabs(X[0][c]), 1.0, 1e-4);
    }
    /* and y lags x by 90 deg: forward whirl, with the rotation */
    assert_float_equal(carg(X[0][1] / X[0][0]) * 180 / M_PI, -90.0, 0.5);
    model_release(&md);
}

/* Noise: the rms of the difference from a noise-free run is the noise given (10000
 * samples: 1.4 % standard error, tolerance 5 %), the same seed repeats the run exactly
 * and another seed does not. */
static void test_noise(void **state)
{
    (void)state;
    model md;
    model_init(&md);
    rotor_unbalance u = { 1, 7e-3, 0.035, 0 };
    simulate_opts o = { 0 };
    o.key_model = SIM_KEY_IDEAL;   /* on purpose: the exact edge times of the ideal key */
    o.fs_hz = 5000;
    o.duration = 2.0;
    o.w0 = o.w1 = 300;
    o.unb = &u;
    o.nunb = 1;
    run clean = simulate_all(md.m, md.dm, &o);
    o.noise = 1.5e-6;
    o.seed = 7;
    run a = simulate_all(md.m, md.dm, &o), b = simulate_all(md.m, md.dm, &o);
    o.seed = 8;
    run c = simulate_all(md.m, md.dm, &o);
    double ss = 0, dmax = 0, dcs = 0;
    for (size_t k = 0; k < 4 * a.n; k++) {
        double d = a.y[k] - clean.y[k];
        ss += d * d;
        dmax = fmax(dmax, fabs(a.y[k] - b.y[k]));
        dcs += fabs(a.y[k] - c.y[k]);
    }
    assert_float_equal(sqrt(ss / (4.0 * (double)a.n)), 1.5e-6, 0.05 * 1.5e-6);
    assert_true(dmax == 0.0);
    assert_true(dcs > 0.0);
    run_free(&clean);
    run_free(&a);
    run_free(&b);
    run_free(&c);
    model_release(&md);
}

/* A run-up 200 -> 600 rad/s: the speed channel follows the ramp, the key edges come at
 * theta(t) = 2 pi k of the quadratic angle, and halving the discretisation's speed step
 * changes the displacements by less than 1e-6 of their peak. */
static void test_runup(void **state)
{
    (void)state;
    model md;
    model_init(&md);
    rotor_unbalance u[2] = { { 1, 7e-3, 0.035, 0.0 }, { 13, 7e-3, 0.035, 2.0 } };
    simulate_opts o = { 0 };
    o.key_model = SIM_KEY_IDEAL;   /* on purpose: the exact edge times of the ideal key */
    o.fs_hz = 5000;
    o.duration = 2.0;
    o.w0 = 200;
    o.w1 = 600;
    o.unb = u;
    o.nunb = 2;
    run a = simulate_all(md.m, md.dm, &o);
    o.speed_step = 0.5;
    run b = simulate_all(md.m, md.dm, &o);
    double peak = 0, dmax = 0;
    for (size_t k = 0; k < 4 * a.n; k++) {
        peak = fmax(peak, fabs(a.y[k]));
        dmax = fmax(dmax, fabs(a.y[k] - b.y[k]));
    }
    assert_true(dmax < 1e-6 * peak);
    double acc = 400 / 2.0;
    for (size_t k = 0; k < a.n; k += 997)
        assert_float_equal(a.w[k], 200 + acc * a.t[k], 1e-9);
    double edge[300];
    size_t ne = key_edges(&a, 5000, edge, 300);
    assert_true(ne > 100);
    for (size_t e = 0; e < ne; e++) {
        /* 200 t + acc t^2 / 2 = 2 pi (e + 1) */
        double th = 2 * M_PI * (double)(e + 1);
        double t = (-200 + sqrt(200.0 * 200.0 + 2 * acc * th)) / acc;
        if (fabs(edge[e] - t) > 2e-9)
            printf("edge %zu: %.12f %.12f %.3e\n", e, edge[e], t, edge[e] - t);
        assert_float_equal(edge[e], t, 2e-9);
    }
    run_free(&a);
    run_free(&b);
    model_release(&md);
}

/* The force law of eq. 2.8 linearises to ki, ks: with a small unbalance (amplitudes
 * ~1e-7 m, (x/s0)^2 ~ 1e-8) the nonlinear Runge-Kutta run gives the linear run's 1X
 * within 0.2 % and 0.2 deg. */
static void test_nonlinear_small(void **state)
{
    (void)state;
    model md;
    model_init(&md);
    rotor_unbalance u = { 1, 0.05e-3, 0.035, 0.3 };
    double complex X[2][4];
    for (int q = 0; q < 2; q++) {
        simulate_opts o = { 0 };
        o.key_model = SIM_KEY_IDEAL;   /* on purpose: the exact edge times of the ideal key */
        o.fs_hz = 5000;
        o.duration = 1.0;
        o.w0 = o.w1 = 400;
        o.unb = &u;
        o.nunb = 1;
        o.nonlinear = q;
        run r = simulate_all(md.m, md.dm, &o);
        double edge[100];
        size_t ne = key_edges(&r, 5000, edge, 100);
        for (int c = 0; c < 4; c++)
            X[q][c] = onex(&r, c, edge, ne, 5000);
        run_free(&r);
    }
    for (int c = 0; c < 4; c++) {
        assert_float_equal(cabs(X[1][c]) / cabs(X[0][c]), 1.0, 2e-3);
        assert_float_equal(carg(X[1][c] / X[0][c]) * 180 / M_PI, 0.0, 0.2);
    }
    model_release(&md);
}

/* The digital controller (PID by Tustin's rule at 5 kHz, zero-order hold, one sample of
 * computation delay) against the continuous model with a delay of 1.5 samples: a rigid
 * 5 kg rotor on PID bearings (collocated; kd 3 A s/m, stable with the delay), 1X within
 * 0.3 % and 0.2 deg (Tustin's frequency warping, (w T)^2/12, amplified near the 283 rad/s
 * resonance; measured < 0.03 %, 0.06 deg), while the undelayed model is 64 % and 18 deg
 * off there. */
static void test_digital_rigid(void **state)
{
    (void)state;
    rotor_element el[2];
    for (int e = 0; e < 2; e++)
        el[e] = (rotor_element){ 0.05, 0.2, 0, 200e9, 200e9 / 2.6, 1e-3, 0 };
    rotor_disk dk = { "disk", 1, 5.0, 0.02, 0.03 };
    rotor_amb amb[2];
    rotor_sensor sen[2];
    memset(amb, 0, sizeof amb);
    memset(sen, 0, sizeof sen);
    for (int b = 0; b < 2; b++) {
        amb[b].node = amb[b].sensor_node = (size_t)(2 * b);
        amb[b].axis_angle = M_PI / 4;
        for (int a = 0; a < 2; a++) {
            amb[b].ki[a] = 100;
            amb[b].ks[a] = 2e5;
            amb[b].pid[a] = (rotor_pid){ 4000, 800, 3.0, 1500 };
        }
        sen[b].node = (size_t)(2 * b);
    }
    rotor_desc d = { 2, el, 1, &dk, 2, amb, 2, sen, { 0, 0, 0 } };
    fe_model *m = NULL;
    assert_int_equal(fe_model_create(&d, &m, NULL), AMB_OK);
    unbalance_resp *p = NULL;
    unbalance_resp_work *w = NULL;
    assert_int_equal(unbalance_resp_create(m, NULL, NULL, &p, NULL), AMB_OK);
    assert_int_equal(unbalance_resp_work_create(p, &w), AMB_OK);
    amb_axis ax[4];
    amb_model_axes(&d, ax);
    for (int j = 0; j < 4; j++)
        ax[j].delay = 1.5 / 5000;
    rotor_unbalance u = { 1, 2e-3, 0.03, 0.7 };
    double speeds[3] = { 150, 283, 400 };
    for (int q = 0; q < 3; q++) {
        simulate_opts o = { 0 };
        o.key_model = SIM_KEY_IDEAL;   /* on purpose: the exact edge times of the ideal key */
        o.fs_hz = 5000;
        o.duration = 1.0;
        o.w0 = o.w1 = speeds[q];
        o.unb = &u;
        o.nunb = 1;
        o.digital = 1;
        simulate *s = NULL;
        assert_int_equal(simulate_create(m, NULL, &o, &s, NULL), AMB_OK);
        assert_true(simulate_get_info(s)->max_real < 0);
        simulate_free(s);
        run r = simulate_all(m, NULL, &o);
        double edge[200];
        size_t ne = key_edges(&r, 5000, edge, 200);
        double complex X[4], X0[4];
        assert_int_equal(unbalance_resp_eval(p, w, ax, &u, 1, &speeds[q], 1, X), AMB_OK);
        assert_int_equal(unbalance_resp_eval(p, w, NULL, &u, 1, &speeds[q], 1, X0), AMB_OK);
        for (int c = 0; c < 4; c++) {
            double complex S = onex(&r, c, edge, ne, 5000);
            assert_float_equal(cabs(S) / cabs(X[c]), 1.0, 3e-3);
            assert_float_equal(carg(S / X[c]) * 180 / M_PI, 0.0, 0.2);
        }
        if (q == 1)   /* on the resonance the delay matters */
            assert_true(fabs(cabs(X[0]) / cabs(X0[0]) - 1) > 0.3);
        run_free(&r);
    }
    unbalance_resp_work_free(w);
    unbalance_resp_free(p);
    fe_model_free(m);
}

/* The thesis rig with its PID (kd fb = 2e4 A/m of high-frequency gain) does not survive
 * a 5 kHz digital controller: the digital simulation grows (flexural mode 4 at 2450 rad/s
 * loses 40 deg of phase to 1.5 samples), and so does the continuous model with a delay of
 * 1.5 samples (fe_modes, Pade): two independent computations. */
static void test_digital_bath_unstable(void **state)
{
    (void)state;
    model md;
    model_init(&md);
    rotor_unbalance u = { 1, 7e-3, 0.035, 0 };
    simulate_opts o = { 0 };
    o.key_model = SIM_KEY_IDEAL;   /* on purpose: the exact edge times of the ideal key */
    o.fs_hz = 5000;
    o.duration = 0.1;
    o.w0 = o.w1 = 300;
    o.unb = &u;
    o.nunb = 1;
    o.digital = 1;
    simulate *s = NULL;
    assert_int_equal(simulate_create(md.m, md.dm, &o, &s, NULL), AMB_OK);
    double gd = simulate_get_info(s)->max_real;
    simulate_free(s);
    o.digital = 0;
    assert_int_equal(simulate_create(md.m, md.dm, &o, &s, NULL), AMB_OK);
    assert_true(simulate_get_info(s)->max_real < 0);
    simulate_free(s);
    amb_axis ax[4];
    amb_model_axes(&md.f.d, ax);
    for (int j = 0; j < 4; j++)
        ax[j].delay = 1.5 / 5000;
    fe_modes_opts mo = { 0 };
    mo.kind = CLOSED_LOOP_CONTROLLER;
    mo.speed = 300;
    mo.ax = ax;
    mo.count = 0;
    fe_modes *r = NULL;
    assert_int_equal(fe_modes_compute(md.m, md.dm, &mo, &r, NULL), AMB_OK);
    double gc = -INFINITY;
    int unstable4 = 0;
    for (size_t k = 0; k < r->nmode; k++) {
        gc = fmax(gc, creal(r->mode[k].lambda));
        /* mode 4 (2450 rad/s at rest), split forward/backward by the speed */
        unstable4 |= r->mode[k].wd > 2000 && r->mode[k].wd < 3000 && creal(r->mode[k].lambda) > 0;
    }
    printf("# 5 kHz digital PID on the thesis rig: growth %.1f 1/s; continuous with 1.5 "
           "samples delay: %.1f 1/s\n", gd, gc);
    assert_true(gd > 10);
    assert_true(unstable4);
    assert_float_equal(gd, gc, 0.3 * gc);
    fe_modes_free(r);
    model_release(&md);
}

static void test_bad_input_and_faults(void **state)
{
    (void)state;
    model md;
    model_init(&md);
    rotor_unbalance u = { 99, 7e-3, 0.035, 0 };
    simulate_opts o = { 0 };
    o.key_model = SIM_KEY_IDEAL;   /* on purpose: the exact edge times of the ideal key */
    o.fs_hz = 5000;
    o.duration = 0.05;
    o.w0 = o.w1 = 300;
    o.unb = &u;
    o.nunb = 1;
    simulate *s = NULL;
    amb_diag d;
    amb_diag_init(&d, "test");
    assert_int_equal(simulate_create(md.m, md.dm, &o, &s, &d), AMB_EINPUT);
    assert_null(s);
    u.node = 1;
    o.fs_hz = 0;
    assert_int_equal(simulate_create(md.m, md.dm, &o, &s, &d), AMB_EINPUT);
    o.fs_hz = 5000;
    o.gravity[1] = -9.80665;         /* the weight and the recording chain too */
    o.rec.offset_rms = 1e-5;
    o.rec.glitch_size = 1e-5;
    o.rec.glitch_rate = 10;
    for (int nl = 0; nl < 3; nl++) {
        o.nonlinear = nl == 1;
        o.digital = nl == 2;
        int ok = 0;
        for (long k = 0; k < 600 && !ok; k++) {
            acq_block b;
            acq_block_init(&b);
            amb_alloc_fail_after(k);
            int rc = simulate_create(md.m, md.dm, &o, &s, NULL);
            while (rc == AMB_OK)
                rc = simulate_next(s, 64, &b);
            amb_alloc_fail_after(-1);
            if (rc == AMB_EOF)
                ok = 1;
            else
                assert_int_equal(rc, AMB_ENOMEM);
            acq_block_release(&b);
            s = simulate_free(s);
        }
        assert_true(ok);
    }
    model_release(&md);
}

/* The step key (sim_key.h) on a 200 -> 600 rad/s ramp in 2 s at 5 kHz: only 0 or 5 V,
 * high for the notch's share of the time, and the interpolated edges (half-way between
 * the two samples around the step) off the exact 2 pi k times by at most T/2 with an rms
 * of T/sqrt(12), the quantisation of a uniform error; with 50 us of jitter the rms is
 * sqrt(T^2/12 + 50 us^2); the same seed gives the same key. */
static double step_key_rms(double jitter, uint64_t seed, double *maxerr)
{
    const double fs = 5000, acc = 200, w0 = 200;
    sim_key k;
    sim_key_init(&k, SIM_KEY_STEP, 5.0, 2.5, 30.0 / 360, jitter, seed, fs, 600);
    double prev = 0, ss = 0, high = 0;
    size_t ne = 0, n = 10000;
    *maxerr = 0;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i / fs, th = w0 * t + acc * t * t / 2 - 1.0;
        double v = sim_key_volts(&k, th, w0 + acc * t, acc);
        assert_true(v == 0.0 || v == 5.0);
        high += v > 0;
        if (i > 0 && prev < 2.5 && v >= 2.5) {
            double te = ((double)i - 0.5) / fs;                  /* the detector's time */
            double m = round((w0 * te + acc * te * te / 2 - 1.0) / (2 * M_PI));
            double tx = (-w0 + sqrt(w0 * w0 + 2 * acc * (2 * M_PI * m + 1.0))) / acc;
            ss += (te - tx) * (te - tx);
            *maxerr = fmax(*maxerr, fabs(te - tx));
            ne++;
        }
        prev = v;
    }
    assert_true(ne > 120);
    assert_float_equal(high / (double)n, 30.0 / 360, 0.01);
    return sqrt(ss / (double)ne);
}

static void test_step_key(void **state)
{
    (void)state;
    const double T = 1.0 / 5000;
    double mx, rms = step_key_rms(0, 1, &mx);
    assert_true(mx <= 0.5 * T * (1 + 1e-9));
    assert_float_equal(rms / (T / sqrt(12.0)), 1.0, 0.15);
    double rj = step_key_rms(50e-6, 7, &mx), rj2 = step_key_rms(50e-6, 7, &mx);
    assert_true(rj == rj2);
    assert_float_equal(rj / sqrt(T * T / 12 + 50e-6 * 50e-6), 1.0, 0.15);
    assert_true(step_key_rms(50e-6, 8, &mx) != rj);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_expm),
        cmocka_unit_test(test_vs_frequency_response),
        cmocka_unit_test(test_phase_convention),
        cmocka_unit_test(test_noise),
        cmocka_unit_test(test_runup),
        cmocka_unit_test(test_step_key),
        cmocka_unit_test(test_nonlinear_small),
        cmocka_unit_test(test_digital_rigid),
        cmocka_unit_test(test_digital_bath_unstable),
        cmocka_unit_test(test_bad_input_and_faults),
    };
    model_test_blas_single();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
