/* test_unbalance_resp.c - 1X unbalance response: an analytic rigid rotor on PID bearings,
 * dense against sparse (KLU and UMFPACK + low-rank damping), tables with per-axis overrides
 * against direct solves, and the response peak. */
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
#include "fe_assemble.h"
#include "fe_damping.h"
#include "rigid_fixture.h"
#include "unbalance_resp.h"

/* The rigid rotor of rigid_fixture.h: its closed-form 1X response there. */

static void test_rigid_analytic(void **state)
{
    (void)state;
    rigid r;
    rigid_init(&r, 1.2, 1500, 800);
    fe_model *m = NULL;
    unbalance_resp *p = NULL;
    unbalance_resp_work *w = NULL;
    assert_int_equal(fe_model_create(&r.d, &m, NULL), AMB_OK);
    assert_int_equal(unbalance_resp_create(m, NULL, NULL, &p, NULL), AMB_OK);
    assert_int_equal(unbalance_resp_work_create(p, &w), AMB_OK);
    rotor_unbalance u = { 1, 2e-3, 0.03, 0.7 };
    amb_axis ax[4];
    amb_model_axes(&r.d, ax);
    double om[4] = { 50, 200, 263, 500 };
    double complex X[16];
    assert_int_equal(unbalance_resp_eval(p, w, NULL, &u, 1, om, 4, X), AMB_OK);
    for (int k = 0; k < 4; k++) {
        double complex H = amb_model_dynstiff(&ax[0], I * om[k]);
        double complex ex = 2e-3 * 0.03 * cexp(0.7 * I) * om[k] * om[k] /
                            (2 * H - 5.0 * om[k] * om[k]);
        for (int s = 0; s < 2; s++) {
            assert_true(cabs(X[k * 4 + 2 * s] - ex) <= 1e-4 * cabs(ex));
            assert_true(cabs(X[k * 4 + 2 * s + 1] + I * ex) <= 1e-4 * cabs(ex));
        }
    }
    /* well below the critical speed the rotor moves with the force: x peaks when the
     * mass passes +x, i.e. arg X = alpha (lead) to within the damping lag */
    assert_true(fabs(carg(X[0]) - 0.7) < 0.1);
    unbalance_resp_work_free(w);
    unbalance_resp_free(p);
    fe_model_free(m);
}

/* Peak of m e W^2 / |k - M W^2 + i C W| at W = wn / sqrt(1 - 2 zeta^2), wn^2 = k/M,
 * zeta = C / (2 sqrt(k M)): PD bearings (no integral; derivative filter at 1e8 rad/s,
 * an error of W/fb ~ 1e-5 relative in the damping), k = 2 (kp ki - ks), C = 2 ki kd. */
static void test_peak_analytic(void **state)
{
    (void)state;
    rigid r;
    rigid_init(&r, 1.0, 1e8, 0);
    fe_model *m = NULL;
    unbalance_resp *p = NULL;
    unbalance_resp_work *w = NULL;
    assert_int_equal(fe_model_create(&r.d, &m, NULL), AMB_OK);
    assert_int_equal(unbalance_resp_create(m, NULL, NULL, &p, NULL), AMB_OK);
    assert_int_equal(unbalance_resp_work_create(p, &w), AMB_OK);
    rotor_unbalance u = { 1, 2e-3, 0.03, 0 };
    double k = 2 * (4000 * 100 - 2e5), C = 2 * 100 * 1.0, M = 5.0;
    double zeta = C / (2 * sqrt(k * M)), wpk = sqrt(k / M) / sqrt(1 - 2 * zeta * zeta);
    unbalance_resp_peak_spec s = { 0, UNB_DIR_R, 100, 800, 0, UNB_PEAK_FIRST };
    double got = 0;
    assert_int_equal(unbalance_resp_peak(p, w, NULL, NULL, &u, 1, &s, &got, NULL), AMB_OK);
    assert_float_equal(got, wpk, 2e-5 * wpk);
    /* a bracket without an interior peak says so */
    s.wlo = 400;
    assert_int_equal(unbalance_resp_peak(p, w, NULL, NULL, &u, 1, &s, &got, NULL), AMB_WCOND);
    assert_float_equal(got, 400, 1e-12);
    unbalance_resp_work_free(w);
    unbalance_resp_free(p);
    fe_model_free(m);
}

/* The thesis rig: dense LAPACK, sparse KLU (refactorised from speed to speed with the
 * first speed's pivots) and sparse UMFPACK (a full factorisation per speed), the last two
 * with the modal damping as a low-rank Woodbury term, solve the same equations: 1e-9
 * relative, on a sweep of 250 speeds through both critical speeds (the refactorised
 * pivots meet every kind of value), and on 5 speeds in a fresh work. */
static void test_dense_vs_sparse(void **state)
{
    (void)state;
    bath_fixture f;
    fe_model *m = NULL;
    fe_damping *dm = NULL;
    assert_int_equal(bath_fixture_model(&f, BATH_OUTBOARD, &m, &dm), AMB_OK);
    unbalance_resp *pl[3] = { NULL, NULL, NULL };
    unbalance_resp_work *wk[3] = { NULL, NULL, NULL };
    for (int k = 0; k < 3; k++) {   /* dense, KLU, UMFPACK */
        unbalance_resp_opts o = { NULL, 0, k ? 2 : 1, 0, (size_t)-1, k == 2, 0 };
        assert_int_equal(unbalance_resp_create(m, dm, &o, &pl[k], NULL), AMB_OK);
        assert_int_equal(unbalance_resp_is_sparse(pl[k]), k > 0);
        assert_int_equal(unbalance_resp_work_create(pl[k], &wk[k]), AMB_OK);
    }
    rotor_unbalance u[2] = { { 1, 7e-3, 0.035, 0.0 }, { 13, 5e-3, 0.035, 2.0 } };
    enum { NW = 250 };
    double om[NW];
    for (int q = 0; q < NW; q++)
        om[q] = 4.0 * (q + 1);
    static double complex X[3][4 * NW];
    for (int k = 0; k < 3; k++)
        assert_int_equal(unbalance_resp_eval(pl[k], wk[k], NULL, u, 2, om, NW, X[k]), AMB_OK);
    double worst[3] = { 0, 0, 0 };
    for (int q = 0; q < 4 * NW; q++)
        for (int k = 1; k < 3; k++)
            worst[k] = fmax(worst[k], cabs(X[k][q] - X[0][q]) / cabs(X[0][q]));
    printf("# sparse vs dense, 250 speeds: KLU %.1e, UMFPACK %.1e relative\n", worst[1],
           worst[2]);
    assert_true(worst[1] <= 1e-9 && worst[2] <= 1e-9);
    /* a fresh work factorises at its first speed: the same numbers */
    double om5[5] = { 150, 300, 450, 800, 1000 };
    double complex Xd[20], Xs[20];
    unbalance_resp_work_free(wk[1]);
    assert_int_equal(unbalance_resp_work_create(pl[1], &wk[1]), AMB_OK);
    assert_int_equal(unbalance_resp_eval(pl[0], wk[0], NULL, u, 2, om5, 5, Xd), AMB_OK);
    assert_int_equal(unbalance_resp_eval(pl[1], wk[1], NULL, u, 2, om5, 5, Xs), AMB_OK);
    for (int k = 0; k < 20; k++)
        assert_true(cabs(Xd[k] - Xs[k]) <= 1e-9 * cabs(Xd[k]));
    for (int k = 0; k < 3; k++) {
        unbalance_resp_work_free(wk[k]);
        unbalance_resp_free(pl[k]);
    }
    fe_damping_free(dm);
    fe_model_free(m);
}

/* The modal path (40 free-free modes of 60 DOF) against the full model: the modes above
 * ~5e4 rad/s hardly respond below 1000 rad/s.  Measured: 1.3e-4 of the largest station
 * response at each speed (the truncated modes' static flexibility); tolerance 3e-4. */
static void test_modal_vs_full(void **state)
{
    (void)state;
    bath_fixture f;
    fe_model *m = NULL;
    fe_damping *dm = NULL;
    assert_int_equal(bath_fixture_model(&f, BATH_OUTBOARD, &m, &dm), AMB_OK);
    unbalance_resp *pd = NULL, *pm = NULL;
    unbalance_resp_work *wd = NULL, *wm = NULL;
    unbalance_resp_opts o = { NULL, 0, 1, 0, 0, 0, 0 };
    assert_int_equal(unbalance_resp_create(m, dm, &o, &pd, NULL), AMB_OK);
    o.solver = 3;
    assert_int_equal(unbalance_resp_create(m, dm, &o, &pm, NULL), AMB_OK);
    assert_int_equal(unbalance_resp_solver(pm), 3);
    assert_int_equal(unbalance_resp_work_create(pd, &wd), AMB_OK);
    assert_int_equal(unbalance_resp_work_create(pm, &wm), AMB_OK);
    rotor_unbalance u[2] = { { 1, 7e-3, 0.035, 0.0 }, { 13, 5e-3, 0.035, 2.0 } };
    double om[6] = { 150, 300, 420, 600, 830, 1000 };
    double complex Xd[24], Xm[24];
    assert_int_equal(unbalance_resp_eval(pd, wd, NULL, u, 2, om, 6, Xd), AMB_OK);
    assert_int_equal(unbalance_resp_eval(pm, wm, NULL, u, 2, om, 6, Xm), AMB_OK);
    double worst = 0;
    for (int k = 0; k < 6; k++) {
        double big = 0;
        for (int c = 0; c < 4; c++)
            big = fmax(big, cabs(Xd[4 * k + c]));
        for (int c = 0; c < 4; c++)
            worst = fmax(worst, cabs(Xd[4 * k + c] - Xm[4 * k + c]) / big);
    }
    printf("# modal (40 modes) vs full: %.2e of the largest response\n", worst);
    assert_true(worst < 3e-4);
    unbalance_resp_work_free(wd);
    unbalance_resp_work_free(wm);
    unbalance_resp_free(pd);
    unbalance_resp_free(pm);
    fe_damping_free(dm);
    fe_model_free(m);
}

/* A table made with the design values, evaluated with other ki, ks and kp per axis,
 * equals the direct solve with those values (Woodbury is exact): 1e-9 relative, on the
 * dense, the sparse and the modal path; and the peak from a table scan equals the direct one. */
static void test_table_overrides(void **state)
{
    (void)state;
    bath_fixture f;
    fe_model *m = NULL;
    fe_damping *dm = NULL;
    assert_int_equal(bath_fixture_model(&f, BATH_OUTBOARD, &m, &dm), AMB_OK);
    amb_axis ax[4];
    amb_model_axes(&f.d, ax);
    ax[0].ki = 92; ax[1].ki = 101; ax[2].ki = 95; ax[3].ki = 99;
    ax[0].ks = 0.29e6; ax[1].ks = 0.33e6; ax[2].ks = 0.31e6; ax[3].ks = 0.28e6;
    ax[0].pid.kp = 12400; ax[1].pid.kp = 15900; ax[2].pid.kp = 18400; ax[3].pid.kp = 13500;
    rotor_unbalance u[2] = { { 1, 7e-3, 0.035, 0.3 }, { 7, 4e-3, 0.035, 4.0 } };
    double om[60];
    for (int k = 0; k < 60; k++)
        om[k] = 150 + 10.0 * k;
    for (int solver = 1; solver <= 3; solver++) {
        unbalance_resp_opts o = { NULL, 0, solver, 0, (size_t)-1, 0, 0 };
        unbalance_resp *p = NULL;
        unbalance_resp_work *w = NULL;
        unbalance_resp_table *t = NULL;
        assert_int_equal(unbalance_resp_create(m, dm, &o, &p, NULL), AMB_OK);
        assert_int_equal(unbalance_resp_work_create(p, &w), AMB_OK);
        assert_int_equal(unbalance_resp_table_create(p, w, om, 60, &t), AMB_OK);
        double complex *Xt = malloc(60 * 4 * sizeof *Xt), *Xd = malloc(60 * 4 * sizeof *Xd);
        assert_int_equal(unbalance_resp_table_eval(t, ax, u, 2, Xt), AMB_OK);
        assert_int_equal(unbalance_resp_eval(p, w, ax, u, 2, om, 60, Xd), AMB_OK);
        for (int k = 0; k < 240; k++)
            assert_true(cabs(Xt[k] - Xd[k]) <= 1e-9 * cabs(Xd[k]));
        /* an unbalance on a node without a table column is refused */
        rotor_unbalance bad = { 5, 1e-3, 0.03, 0 };
        assert_int_equal(unbalance_resp_table_eval(t, ax, &bad, 1, Xt), AMB_EINPUT);
        unbalance_resp_peak_spec s = { 0, UNB_DIR_R, 200, 700, 0, UNB_PEAK_FIRST };
        double w1 = 0, w2 = 0;
        assert_int_equal(unbalance_resp_peak(p, w, NULL, ax, u, 2, &s, &w1, NULL), AMB_OK);
        assert_int_equal(unbalance_resp_peak(p, w, t, ax, u, 2, &s, &w2, NULL), AMB_OK);
        assert_float_equal(w1, w2, 1e-7 * w1);
        /* the peak moves smoothly with ki: a central difference over +-1e-4 relative is
         * steady to 1 % when the step is halved (dense path: the sparse one is the same
         * function, above) */
        double d[2] = { 1, 1 };
        for (int h = 0; h < 2 && solver == 1; h++) {
            double step = (h ? 0.5e-4 : 1e-4) * ax[0].ki, wp, wm, ki0 = ax[0].ki;
            ax[0].ki = ki0 + step;
            assert_int_equal(unbalance_resp_peak(p, w, t, ax, u, 2, &s, &wp, NULL), AMB_OK);
            ax[0].ki = ki0 - step;
            assert_int_equal(unbalance_resp_peak(p, w, t, ax, u, 2, &s, &wm, NULL), AMB_OK);
            ax[0].ki = ki0;
            d[h] = (wp - wm) / (2 * step);
        }
        assert_true(d[0] > 0);     /* more current gain, stiffer bearing, higher peak */
        assert_float_equal(d[0], d[1], 0.01 * fabs(d[0]));
        free(Xt);
        free(Xd);
        unbalance_resp_table_free(t);
        unbalance_resp_work_free(w);
        unbalance_resp_free(p);
    }
    fe_damping_free(dm);
    fe_model_free(m);
}

static void test_fault_injection(void **state)
{
    (void)state;
    bath_fixture f;
    bath_fixture_init(&f, BATH_OUTBOARD);
    rotor_unbalance u = { 1, 7e-3, 0.035, 0 };
    double om[3] = { 200, 400, 600 };
    double complex X[12];
    for (int solver = 1; solver <= 3; solver++) {
        int ok = 0;
        for (long k = 0; k < 500 && !ok; k++) {
            fe_model *m = NULL;
            unbalance_resp *p = NULL;
            unbalance_resp_work *w = NULL;
            unbalance_resp_table *t = NULL;
            unbalance_resp_opts o = { NULL, 0, solver, 0, 0, 0, 0 };
            amb_alloc_fail_after(k);
            int rc = fe_model_create(&f.d, &m, NULL);
            if (rc == AMB_OK)
                rc = unbalance_resp_create(m, NULL, &o, &p, NULL);
            if (rc == AMB_OK)
                rc = unbalance_resp_work_create(p, &w);
            if (rc == AMB_OK)
                rc = unbalance_resp_table_create(p, w, om, 3, &t);
            if (rc == AMB_OK)
                rc = unbalance_resp_table_eval(t, NULL, &u, 1, X);
            amb_alloc_fail_after(-1);
            if (rc == AMB_OK)
                ok = 1;
            else
                assert_int_equal(rc, AMB_ENOMEM);
            unbalance_resp_table_free(t);
            unbalance_resp_work_free(w);
            unbalance_resp_free(p);
            fe_model_free(m);
        }
        assert_true(ok);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rigid_analytic),
        cmocka_unit_test(test_peak_analytic),
        cmocka_unit_test(test_dense_vs_sparse),
        cmocka_unit_test(test_modal_vs_full),
        cmocka_unit_test(test_table_overrides),
        cmocka_unit_test(test_fault_injection),
    };
    model_test_blas_single();
    return cmocka_run_group_tests(tests, NULL, NULL);
}
