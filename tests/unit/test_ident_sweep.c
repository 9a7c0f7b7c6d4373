/* test_ident_sweep.c - the run-up model of ident_sweep.h against the quasi-steady series
 * of ident_resp.h where the series holds (the thesis rig, AF 2-3, 20 rad/s^2: a/sigma^2
 * ~ 0.01, its error there ~1e-4 of the response, test_ident_resp.c and docs/identify.md):
 * two independent treatments of the sweep must agree; and the treatment chosen for that
 * run is the series. Fault injection over every allocation of ident_sweep_run. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bath_fixture.h"
#include "ident_sweep.h"

#define NV 400

typedef struct runup {
    double w[NV], t[NV], a[NV];
} runup;

/* 200 rad/s up at a rad/s^2, a vector every `revs` revolutions at the middle of its one */
static void make_runup_every(runup *u, double a, double revs)
{
    double w0 = 200, th = M_PI;           /* the middle of revolution 0 */
    for (size_t i = 0; i < NV; i++) {
        double t = (-w0 + sqrt(w0 * w0 + 2 * a * th)) / a;
        u->t[i] = t;
        u->w[i] = w0 + a * t;
        u->a[i] = a;
        th += 2 * M_PI * revs;
    }
}

/* every 2.5 revolutions (a sparser run) */
static void make_runup(runup *u, double a) { make_runup_every(u, a, 2.5); }

/* The thesis rig's model (stations A, B; the three disks as planes) with a table over
 * 150..whi rad/s, and its design bearings */
static ident_resp *thesis_model(bath_fixture *f, double whi, amb_axis *ax)
{
    bath_fixture_init(f, BATH_OUTBOARD);
    size_t st[2] = { 3, 11 }, pl[3] = { 1, 7, 13 };
    ident_resp_params rp = { .wlo = 150, .whi = whi };
    ident_resp *r = NULL;
    assert_int_equal(ident_resp_create(&f->d, &rp, st, 2, pl, 3, &r, NULL), AMB_OK);
    amb_model_axes(&f->d, ax);
    return r;
}

static void test_agrees_with_series(void **state)
{
    (void)state;
    bath_fixture f;
    amb_axis ax[4];
    ident_resp *r = thesis_model(&f, 800, ax);
    static runup u;
    make_runup(&u, 20);                   /* 200 -> 590 rad/s in 19.5 s */
    size_t no = 4 * 3;
    double complex *xs = malloc(NV * no * sizeof *xs), *xr = malloc(NV * no * sizeof *xr);
    assert_non_null(xs);
    assert_non_null(xr);
    assert_int_equal(ident_resp_run(r, ax, u.w, u.a, NV, xs), AMB_OK);
    assert_int_equal(ident_sweep_run(r, ax, u.w, u.t, u.a, NV, xr), AMB_OK);
    double num = 0, den = 0, big = 0;
    for (size_t i = 20; i < NV; i++)      /* past the start (both start on the steady state,
                                             at different points of the sweep's lag) */
        for (size_t k = 0; k < no; k++) {
            num += pow(cabs(xr[i * no + k] - xs[i * no + k]), 2);
            den += pow(cabs(xs[i * no + k]), 2);
            big = fmax(big, cabs(xs[i * no + k]));
        }
    double rel = sqrt(num / den);
    print_message("run-up vs series on the thesis rig: rms difference %.3g of the rms response\n",
                  rel);
    /* the series' own error here is ~1e-4 (its neglected third order); measured
     * agreement 2.6e-5: both treat the same sweep */
    assert_true(rel < 2e-4);
    ident_run run = { .n = NV, .speed = u.w, .t = u.t };
    int treat = -1;
    assert_int_equal(ident_sweep_choose(r, ax, &run, u.a, &treat), AMB_OK);
    assert_int_equal(treat, IDENT_SWEEP_SERIES);
    assert_int_equal(ident_sweep_choose(r, ax, &run, NULL, &treat), AMB_OK);
    assert_int_equal(treat, IDENT_SWEEP_STEADY);
    /* bad input */
    assert_int_equal(ident_sweep_run(r, ax, u.w, u.t, u.a, 1, xr), AMB_EINPUT);
    double t2[2] = { 1, 1 }, w2[2] = { 300, 301 };
    assert_int_equal(ident_sweep_run(r, ax, w2, t2, NULL, 2, xr), AMB_EINPUT);
    /* every allocation may fail: ENOMEM, then success */
    int ok = 0;
    for (long n = 0; n < 200 && !ok; n++) {
        amb_alloc_fail_after(n);
        int rc = ident_sweep_run(r, ax, u.w, u.t, u.a, NV, xr);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK)
            ok = 1;
        else
            assert_int_equal(rc, AMB_ENOMEM);
    }
    assert_true(ok);
    free(xs);
    free(xr);
    ident_resp_free(r);
}

/* Method 1's cache (ident_match.c): on a run swept fast enough for the run-up treatment
 * (the thesis rig at 400 rad/s^2: a/sigma^2 above 0.03), at the vectors themselves it
 * gives the run-up model (steady + correction = ident_sweep_run, to rounding), between
 * them the correction interpolated; on a series run it is the series. Every allocation
 * of the update may fail. */
static void test_cache(void **state)
{
    (void)state;
    bath_fixture f;
    amb_axis ax[4];
    ident_resp *r = thesis_model(&f, 1000, ax);
    static runup u;
    make_runup(&u, 400);
    size_t npo = 12, n = 60;              /* 200 -> 885 rad/s in 1.7 s */
    ident_run run = { .n = n, .speed = u.w, .t = u.t };
    ident_problem pb = { .desc = &f.d, .nrun = 1, .run = &run };
    ident_sweep_cache *c = NULL;
    int ok = 0;
    for (long k = 0; k < 200 && !ok; k++) {
        c = ident_sweep_cache_free(c);
        amb_alloc_fail_after(k);
        int rc = ident_sweep_cache_update(&c, r, ax, &pb, 0, u.a);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK)
            ok = 1;
        else
            assert_int_equal(rc, AMB_ENOMEM);
    }
    assert_true(ok);
    int treat = -1;
    assert_int_equal(ident_sweep_choose(r, ax, &run, u.a, &treat), AMB_OK);
    assert_int_equal(treat, IDENT_SWEEP_RUNUP);
    double complex *xr = malloc(n * npo * sizeof *xr), *xc = malloc(n * npo * sizeof *xc);
    assert_non_null(xr);
    assert_non_null(xc);
    assert_int_equal(ident_sweep_run(r, ax, u.w, u.t, u.a, n, xr), AMB_OK);
    double lo = u.w[0], hi = u.w[n - 1], pos[60];
    for (size_t i = 0; i < n; i++)
        pos[i] = (double)i;
    ident_resp_grid *g = NULL;
    assert_int_equal(ident_resp_grid_create(r, ax, lo, hi, &g), AMB_OK);
    ident_sweep_cache_eval(c, g, pos, u.w, u.a, n, NULL, npo, xc);
    double big = 0, dif = 0;
    for (size_t k = 0; k < n * npo; k++) {
        big = fmax(big, cabs(xr[k]));
        dif = fmax(dif, cabs(xc[k] - xr[k]));
    }
    print_message("cache vs run-up model at the vectors: %.3g of the largest\n", dif / big);
    assert_true(dif < 1e-12 * big);
    /* a series run through the same cache: the grid's series */
    ident_sweep_cache_free(c);
    c = NULL;
    static runup v;
    make_runup(&v, 20);
    ident_run run2 = { .n = n, .speed = v.w, .t = v.t };
    pb.run = &run2;
    assert_int_equal(ident_sweep_cache_update(&c, r, ax, &pb, 0, v.a), AMB_OK);
    ident_sweep_cache_eval(c, g, pos, v.w, v.a, n, NULL, npo, xc);
    ident_resp_grid_eval(g, v.w, v.a, n, xr);
    for (size_t k = 0; k < n * npo; k++)
        assert_true(xc[k] == xr[k]);
    ident_resp_grid_free(g);
    ident_sweep_cache_free(c);
    free(xr);
    free(xc);
    ident_resp_free(r);
}

/* The model of the de-leaked vectors (ident_sweep_model_deleaked) on a run-up with broad
 * peaks (the thesis rig at 400 rad/s^2, a run-up run): there the envelope is close to
 * linear over a span, so the de-leak removes the leak of the real signal to first order
 * and the part in conj(U) must nearly vanish, while the leak the de-leak takes out of
 * the mean-only model (computed here independently: the mean-only vectors minus their
 * de-leaked copy) is not small (one vector per revolution, as identify's). A leak of the wrong sign or phase would leave twice that
 * in conj(U). On a series run the part in conj(U) is zero and the rest is
 * ident_sweep_model. Every allocation may fail. */
static void test_deleaked(void **state)
{
    (void)state;
    bath_fixture f;
    amb_axis ax[4];
    ident_resp *r = thesis_model(&f, 1000, ax);
    static runup u;
    make_runup_every(&u, 400, 1);        /* one revolution per vector, as identify's */
    size_t npo = 12, n = 150;            /* 200 -> 680 rad/s in 1.2 s */
    ident_run run = { .n = n, .speed = u.w, .t = u.t };
    double complex *q = malloc(n * npo * sizeof *q), *qc = malloc(n * npo * sizeof *qc);
    double complex *xr = malloc(n * npo * sizeof *xr), *xd = malloc(n * npo * sizeof *xd);
    assert_true(q && qc && xr && xd);
    int ok = 0;
    for (long k = 0; k < 200 && !ok; k++) {
        amb_alloc_fail_after(k);
        int rc = ident_sweep_model_deleaked(r, ax, &run, u.a, IDENT_SWEEP_RUNUP, q, qc);
        amb_alloc_fail_after(-1);
        if (rc == AMB_OK)
            ok = 1;
        else
            assert_int_equal(rc, AMB_ENOMEM);
    }
    assert_true(ok);
    assert_int_equal(ident_sweep_run(r, ax, u.w, u.t, u.a, n, xr), AMB_OK);
    memcpy(xd, xr, n * npo * sizeof *xd);
    assert_int_equal(ident_run_deleak(u.w, u.t, xd, n, npo, IDENT_RUN_DELEAK_HALF), AMB_OK);
    double big = 0, lk = 0, cj = 0, dq = 0;
    for (size_t k = 0; k < n * npo; k++) {
        big = fmax(big, cabs(xr[k]));
        lk = fmax(lk, cabs(xr[k] - xd[k]));
        cj = fmax(cj, cabs(qc[k]));
        dq = fmax(dq, cabs(q[k] - xr[k]));
    }
    print_message("leak taken out %.3g, left in conj(U) %.3g, change of the part in U %.3g "
                  "(of the largest vector)\n", lk / big, cj / big, dq / big);
    /* measured: leak 1.0e-2, left in conj(U) 1.0e-3 (a third of it the Simpson steps'
     * on e^{-2 i v}: 6.6e-4 with twice as many; the rest the de-leak's neglected
     * curvature), part in U moved 3.2e-4. A missing leak leaves 1.0e-2 in conj(U), one
     * of the wrong sign 2.1e-2. */
    assert_true(lk > 1e-3 * big);
    assert_true(cj < 0.25 * lk);
    assert_true(dq < 0.1 * lk);
    /* a series run */
    static runup v;
    make_runup(&v, 20);
    ident_run run2 = { .n = n, .speed = v.w, .t = v.t };
    assert_int_equal(ident_sweep_model_deleaked(r, ax, &run2, v.a, IDENT_SWEEP_SERIES, q, qc),
                     AMB_OK);
    assert_int_equal(ident_sweep_model(r, ax, &run2, v.a, IDENT_SWEEP_SERIES, xr), AMB_OK);
    for (size_t k = 0; k < n * npo; k++) {
        assert_true(qc[k] == 0);
        assert_true(q[k] == xr[k]);
    }
    free(q);
    free(qc);
    free(xr);
    free(xd);
    ident_resp_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_agrees_with_series),
                                        cmocka_unit_test(test_cache),
                                        cmocka_unit_test(test_deleaked) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
