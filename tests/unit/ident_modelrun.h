/* ident_modelrun.h - run-ups of the thesis rig (bath_fixture.h, outboard sensors at nodes
 * 3 and 11, planes at the disks 1, 7, 13) made by the identification's own model
 * (ident_resp.h, which test_ident_resp.c checks against the exact FE response), for the
 * tests that are about a method's algebra or its threads, not about the signal chain
 * (those use ident_simlib.h, the time simulator). Runs 250 -> 650 rad/s at 40 rad/s^2
 * over 10 s, kp 12400, 15900, 18400 A/m, known ki, ks per axis and unbalance, Gaussian
 * noise per component (rng.h, real part first). Included by test_ident_fit.c and
 * test_ident_match_par.c. */
#ifndef IDENT_MODELRUN_H
#define IDENT_MODELRUN_H

#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "bath_fixture.h"
#include "ident_resp.h"
#include "ident_run.h"
#include "rng.h"

enum { MODELRUN_MAXRUN = 3, MODELRUN_MAXN = 1500 };
static const size_t modelrun_st[2] = { 3, 11 }, modelrun_pl[3] = { 1, 7, 13 };
static const double modelrun_ki[2] = { 95.0, 99.0 }, modelrun_ks[2] = { 2.9e5, 3.2e5 };

typedef struct modelrun {
    bath_fixture f;
    ident_run run[MODELRUN_MAXRUN];
    double w[MODELRUN_MAXRUN][MODELRUN_MAXN], t[MODELRUN_MAXRUN][MODELRUN_MAXN];
    double complex X[MODELRUN_MAXRUN][MODELRUN_MAXN * 4];
    ident_problem pb;
    ident_resp *r;              /* the model the runs were made with (ident_resp_free) */
} modelrun;

/* nrun (<= 3) run-ups of n (<= 1500) vector sets each, noise m rms per component. */
static void modelrun_make(modelrun *d, size_t nrun, size_t n, double noise, uint64_t seed)
{
    memset(d, 0, sizeof *d);
    bath_fixture_init(&d->f, BATH_OUTBOARD);
    ident_resp_params p = { .wlo = 175, .whi = 845 };
    assert_int_equal(ident_resp_create(&d->f.d, &p, modelrun_st, 2, modelrun_pl, 3, &d->r,
                                       NULL), AMB_OK);
    const double kp[MODELRUN_MAXRUN] = { 12400, 15900, 18400 };
    const double complex U[3] = { 1.0e-5, 7e-6 * cexp(1.2 * I), 8.7e-6 * cexp(2.4 * I) };
    double complex *Q = malloc(n * 12 * sizeof *Q);
    double *acc = malloc(n * sizeof *acc);
    assert_non_null(Q);
    assert_non_null(acc);
    rng g;
    rng_seed(&g, seed);
    for (size_t j = 0; j < nrun; j++) {
        for (size_t i = 0; i < n; i++) {
            d->t[j][i] = 10.0 * (double)i / (double)n;
            d->w[j][i] = 250 + 40 * d->t[j][i];
            acc[i] = 40;
        }
        ident_run *r = &d->run[j];
        r->name = "model";
        for (int a = 0; a < 2; a++) {
            r->pid[a] = d->f.amb[0].pid[a];
            r->pid[a].kp = kp[j];
        }
        r->n = n;
        r->speed = d->w[j];
        r->t = d->t[j];
        r->X = d->X[j];
        amb_axis ax[4];
        ident_run_axes(&d->f.d, r, modelrun_ki, modelrun_ks, ax);
        assert_int_equal(ident_resp_run(d->r, ax, d->w[j], acc, n, Q), AMB_OK);
        for (size_t i = 0; i < n; i++)
            for (int c = 0; c < 4; c++) {
                double complex s = 0;
                for (int q = 0; q < 3; q++)
                    s += Q[(i * 3 + q) * 4 + c] * U[q];
                double re = rng_gauss(&g);
                d->X[j][i * 4 + c] = s + noise * CMPLX(re, rng_gauss(&g));
            }
    }
    free(Q);
    free(acc);
    d->pb = (ident_problem){ &d->f.d, 2, modelrun_st, NULL, 3, modelrun_pl, nrun, d->run };
}

#endif
