/* test_ident_resp.c - the identification's fast response model against the model
 * engineer's exact one (unbalance_resp.h: the full FE model, dense LAPACK), the Woodbury
 * table against the direct solves, the grid interpolation, and the de-leaking of
 * per-revolution vectors against a closed form. */
#include <complex.h>
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <stdlib.h>

#include "bath_fixture.h"
#include "fe_assemble.h"
#include "fe_damping.h"
#include "ident_resp.h"
#include "ident_run.h"
#include "unbalance_resp.h"

static const size_t st[2] = { 3, 11 }, pl[3] = { 1, 7, 13 };

/* the thesis rig with its outboard sensors and the axes below */
static void axes(bath_fixture *f, amb_axis ax[4])
{
    bath_fixture_init(f, BATH_OUTBOARD);
    amb_model_axes(&f->d, ax);
    for (int j = 0; j < 4; j++) {   /* different on every axis, as identification tries */
        ax[j].ki = 94 + j;
        ax[j].ks = 2.8e5 + 1.5e4 * j;
        ax[j].pid.kp = 12400 + 1100 * j;
    }
}

/* With all but the highest free-free mode kept (59 of 60: fe_reduce keeps fewer than all)
 * ident_resp equals unbalance_resp's full model but for that mode's static share,
 * measured 1.4e-8; with the default basis (modes to 5e4 rad/s, 28) it differs by the
 * truncation, measured 4.8e-4 of the largest output. */
static void test_vs_unbalance_resp(void **state)
{
    (void)state;
    bath_fixture f;
    amb_axis ax[4];
    axes(&f, ax);
    fe_model *m = NULL;
    fe_damping *dm = NULL;
    assert_int_equal(fe_model_create(&f.d, &m, NULL), AMB_OK);
    assert_int_equal(fe_damping_create(m, &f.d.damping, 0, &dm, NULL), AMB_OK);
    unbalance_resp *p = NULL;
    unbalance_resp_work *w = NULL;
    assert_int_equal(unbalance_resp_create(m, dm, NULL, &p, NULL), AMB_OK);
    assert_int_equal(unbalance_resp_work_create(p, &w), AMB_OK);
    ident_resp_params full = { .nmode = 59 }, def = { 0 };
    ident_resp *rf = NULL, *rd = NULL;
    assert_int_equal(ident_resp_create(&f.d, &full, st, 2, pl, 3, &rf, NULL), AMB_OK);
    assert_int_equal(ident_resp_create(&f.d, &def, st, 2, pl, 3, &rd, NULL), AMB_OK);
    assert_int_equal(ident_resp_ncoord(rd), 28);
    const double speeds[4] = { 250, 420, 600, 900 };
    double ef = 0, ed = 0;
    for (int q = 0; q < 4; q++)
        for (int pp = 0; pp < 3; pp++) {
            rotor_unbalance u = { pl[pp], 1.0, 1.0, 0.0 };   /* W = 1 kg m at 0 */
            double complex X[4], Rf[12], Rd[12];
            assert_int_equal(unbalance_resp_eval(p, w, ax, &u, 1, &speeds[q], 1, X), AMB_OK);
            assert_int_equal(ident_resp_eval(rf, ax, speeds[q], Rf), AMB_OK);
            assert_int_equal(ident_resp_eval(rd, ax, speeds[q], Rd), AMB_OK);
            double w2 = speeds[q] * speeds[q], n = 0;
            for (int c = 0; c < 4; c++)
                n = fmax(n, cabs(X[c]));
            for (int c = 0; c < 4; c++) {
                ef = fmax(ef, cabs(w2 * Rf[pp * 4 + c] - X[c]) / n);
                ed = fmax(ed, cabs(w2 * Rd[pp * 4 + c] - X[c]) / n);
            }
        }
    print_message("ident_resp vs unbalance_resp: all modes %.2e, 28 modes %.2e\n", ef, ed);
    assert_true(ef < 1e-7);
    assert_true(ed < 2e-3);
    ident_resp_free(rf);
    ident_resp_free(rd);
    unbalance_resp_work_free(w);
    unbalance_resp_free(p);
    fe_damping_free(dm);
    fe_model_free(m);
}

/* The table (bearing-free rotor solved once, Woodbury per parameter set) equals the
 * direct solves; the 6-point interpolation of the grid agrees with direct evaluations
 * at off-grid speeds to 1e-8 (h = 2 rad/s, modal half-bandwidths >= 40 rad/s). */
static void test_table_and_grid(void **state)
{
    (void)state;
    bath_fixture f;
    amb_axis ax[4];
    axes(&f, ax);
    ident_resp_params p0 = { 0 }, p1 = { .wlo = 200, .whi = 700 };
    ident_resp *r0 = NULL, *r1 = NULL;
    assert_int_equal(ident_resp_create(&f.d, &p0, st, 2, pl, 3, &r0, NULL), AMB_OK);
    assert_int_equal(ident_resp_create(&f.d, &p1, st, 2, pl, 3, &r1, NULL), AMB_OK);
    enum { N = 400 };
    double w[N];
    double complex *o0 = malloc(N * 12 * sizeof *o0), *o1 = malloc(N * 12 * sizeof *o1);
    for (int i = 0; i < N; i++)
        w[i] = 250 + 400.0 * i / N + 0.37;
    assert_int_equal(ident_resp_run(r0, ax, w, NULL, N, o0), AMB_OK);
    assert_int_equal(ident_resp_run(r1, ax, w, NULL, N, o1), AMB_OK);
    double et = 0, eg = 0;
    for (int i = 0; i < N; i++) {
        double complex R[12];
        assert_int_equal(ident_resp_eval(r0, ax, w[i], R), AMB_OK);
        for (int j = 0; j < 12; j++) {
            et = fmax(et, cabs(o1[i * 12 + j] - o0[i * 12 + j]) / cabs(o0[i * 12 + j]));
            eg = fmax(eg, cabs(o0[i * 12 + j] - w[i] * w[i] * R[j]) / cabs(o0[i * 12 + j]));
        }
    }
    print_message("table vs direct %.2e, grid vs direct %.2e\n", et, eg);
    assert_true(et < 1e-10);
    assert_true(eg < 1e-8);
    free(o0);
    free(o1);
    ident_resp_free(r0);
    ident_resp_free(r1);
}

/* The run-up series (ident_resp.h: grid_eval with the acceleration): against the same
 * expression made here from the direct solves (ident_resp_eval) and their derivatives by
 * central differences (4th-order stencils, 1 rad/s steps), at +40 and -25 rad/s^2. The
 * series must differ from the steady response by far more than the tolerance (else
 * the test would prove nothing). Measured 7e-7 of the largest output, the same with the
 * derivatives in 0.25 to 2 rad/s steps (so it is the grid's, not the differences'), and
 * the same with the series evaluated term by term as before issue 17 folded its
 * weights. */
static void test_series(void **state)
{
    (void)state;
    bath_fixture f;
    amb_axis ax[4];
    axes(&f, ax);
    ident_resp_params p0 = { 0 };
    ident_resp *r0 = NULL;
    assert_int_equal(ident_resp_create(&f.d, &p0, st, 2, pl, 3, &r0, NULL), AMB_OK);
    enum { N = 120 };
    double w[N], acc[N];
    double complex *o = malloc(N * 12 * sizeof *o), *os = malloc(N * 12 * sizeof *os);
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < N; i++) {
            w[i] = 260 + 380.0 * i / N + 0.37;
            acc[i] = pass ? -25.0 : 40.0;
        }
        assert_int_equal(ident_resp_run(r0, ax, w, acc, N, o), AMB_OK);
        assert_int_equal(ident_resp_run(r0, ax, w, NULL, N, os), AMB_OK);
        double e = 0, dmax = 0, xmax = 0;
        for (int i = 0; i < N; i++) {
            const double h = 1.0, a = acc[i], wi = w[i];
            double complex R[7][12];
            for (int k = -3; k <= 3; k++)
                assert_int_equal(ident_resp_eval(r0, ax, wi + k * h, R[k + 3]), AMB_OK);
            for (int j = 0; j < 12; j++) {
#define Rk(k) R[(k) + 3][j]
                double complex d1 = (-Rk(2) + 8.0 * Rk(1) - 8.0 * Rk(-1) + Rk(-2)) / (12 * h);
                double complex d2 = (-Rk(2) + 16.0 * Rk(1) - 30.0 * Rk(0) + 16.0 * Rk(-1) -
                                     Rk(-2)) / (12 * h * h);
                double complex d3 = (-Rk(3) + 8.0 * Rk(2) - 13.0 * Rk(1) + 13.0 * Rk(-1) -
                                     8.0 * Rk(-2) + Rk(-3)) / (8 * h * h * h);
                double complex d4 = (-Rk(3) + 12.0 * Rk(2) - 39.0 * Rk(1) + 56.0 * Rk(0) -
                                     39.0 * Rk(-1) + 12.0 * Rk(-2) - Rk(-3)) / (6 * h * h * h * h);
                double complex x = (wi * wi - I * a) * Rk(0) - 2.0 * I * a * wi * d1 -
                                   0.5 * I * a * wi * wi * d2 +
                                   a * a * (-1.5 * d2 - wi * d3 - 0.125 * wi * wi * d4);
#undef Rk
                e = fmax(e, cabs(o[i * 12 + j] - x));
                dmax = fmax(dmax, cabs(o[i * 12 + j] - os[i * 12 + j]));
                xmax = fmax(xmax, cabs(x));
            }
        }
        print_message("series at %+.0f rad/s^2: %.2e of the largest output (the sweep terms "
                      "%.2e)\n", acc[0], e / xmax, dmax / xmax);
        assert_true(e < 2e-6 * xmax);
        assert_true(dmax > 1e-4 * xmax);
    }
    free(o);
    free(os);
    ident_resp_free(r0);
}

/* De-leaking: the 1X coefficient over a revolution of x = Re{X(theta) e^{i theta}} with
 * X linear in theta is X(mid) + (i/2) conj(dX/dtheta) (closed form, ident_run.h); made
 * here by numerical integration, then ident_run_deleak must return X(mid). */
static void test_deleak(void **state)
{
    (void)state;
    enum { N = 60 };
    double speed[N], t[N];
    double complex X[N * 2], X0[N * 2];
    const double complex a = 3e-6 + 1e-6 * I, b = 2e-8 - 5e-8 * I;  /* X = a + b theta */
    for (int k = 0; k < N; k++) {
        double th0 = 2 * M_PI * k, mid = th0 + M_PI;
        speed[k] = 300;
        t[k] = mid / 300;
        for (int c = 0; c < 2; c++) {
            double complex s = 0;
            const int M = 4096;
            for (int q = 0; q < M; q++) {   /* (1/pi) int x e^{-i theta} dtheta, midpoint */
                double th = th0 + 2 * M_PI * (q + 0.5) / M;
                double complex Xt = (c ? 2.0 : 1.0) * (a + b * th);
                s += creal(Xt * cexp(I * th)) * cexp(-I * th);
            }
            X[2 * k + c] = s * 2.0 / M;
            X0[2 * k + c] = (c ? 2.0 : 1.0) * (a + b * mid);
        }
    }
    /* the leak is there before */
    assert_true(cabs(X[60] - X0[60]) > 0.3 * cabs(b));
    ident_run_deleak(speed, t, X, N, 2, 5);
    for (int k = 0; k < N * 2; k++)
        assert_true(cabs(X[k] - X0[k]) < 1e-6 * cabs(X0[k]));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_vs_unbalance_resp),
        cmocka_unit_test(test_table_and_grid),
        cmocka_unit_test(test_series),
        cmocka_unit_test(test_deleak),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
