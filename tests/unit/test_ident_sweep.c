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

#include "bath_fixture.h"
#include "ident_sweep.h"

#define NV 400

typedef struct runup {
    double w[NV], t[NV], a[NV];
} runup;

/* 200 -> 600 rad/s in 20 s, one vector per revolution at its middle time */
static void make_runup(runup *u)
{
    double a = 20, w0 = 200, th = M_PI;   /* the middle of revolution 0 */
    for (size_t i = 0; i < NV; i++) {
        double t = (-w0 + sqrt(w0 * w0 + 2 * a * th)) / a;
        u->t[i] = t;
        u->w[i] = w0 + a * t;
        u->a[i] = a;
        th += 2 * M_PI * 2.5;             /* every 2.5 revolutions (a sparser run) */
    }
}

static void test_agrees_with_series(void **state)
{
    (void)state;
    bath_fixture f;
    bath_fixture_init(&f, BATH_OUTBOARD);
    size_t st[2] = { 3, 11 }, pl[3] = { 1, 7, 13 };
    ident_resp_params rp = { .wlo = 150, .whi = 800 };
    ident_resp *r = NULL;
    assert_int_equal(ident_resp_create(&f.d, &rp, st, 2, pl, 3, &r, NULL), AMB_OK);
    amb_axis ax[4];
    amb_model_axes(&f.d, ax);
    static runup u;
    make_runup(&u);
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

int main(void)
{
    const struct CMUnitTest tests[] = { cmocka_unit_test(test_agrees_with_series) };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
