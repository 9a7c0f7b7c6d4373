/* test_ident_match_suggest.c - Method 1 joint's next run (ident_match_suggest.h) on
 * synthetic runs whose peak Jacobians are given: the predicted standard errors against an
 * independent calculation (the runs' rows stacked into one Jacobian in theta and its
 * normal matrix inverted by Gauss-Jordan, where the code sums T^T L T and uses Cholesky),
 * the search's choice against that calculation at every grid point, independence of the
 * order of the runs, and bad input. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "amb_base.h"
#include "ident_match_suggest.h"

enum { NRUN = 3, NROW = 6 };
static const double KI[2] = { 100, 105 }, KS[2] = { 2e5, 1.8e5 };   /* N/A, N/m */

typedef struct synth {
    ident_run run[NRUN];
    ident_problem pb;
    ident_match_run mr[NRUN];
    ident_match_result res;
    double J[NRUN][NROW][4];   /* each run's weighted Jacobian in (ke_r, ke_s, ki_r, ki_s) */
} synth;

/* kp of run j (A/m) and its Jacobian: peak-speed sensitivities of the size a rigid mode
 * gives (d Nc / d ke ~ Nc / (2 ke) ~ 3e-5 rad/s per N/m, d Nc / d ki ~ 0.1 rad/s per N/A)
 * over u(Nc) ~ 0.05 rad/s, different for every row and run */
static void synth_init(synth *s, const int *perm)
{
    memset(s, 0, sizeof *s);
    static const double kp[NRUN][2] = { { 10000, 10400 }, { 11000, 11300 }, { 12000, 12500 } };
    for (int jj = 0; jj < NRUN; jj++) {
        int j = perm[jj];
        s->run[jj].pid[0].kp = kp[j][0];
        s->run[jj].pid[1].kp = kp[j][1];
        for (int m = 0; m < NROW; m++) {
            int a = m % 2;
            s->J[jj][m][a] = (3e-5 + 1e-6 * (m + 3 * j)) / 0.05;
            s->J[jj][m][1 - a] = 0.2e-5 * (1 + m - j) / 0.05;
            s->J[jj][m][2 + a] = (0.1 + 0.02 * m - 0.01 * j) / 0.05;
            s->J[jj][m][3 - a] = 0.01 * (m - 2) / 0.05;
        }
        ident_match_run *r = &s->mr[jj];
        for (int p = 0; p < 4; p++)
            for (int q = 0; q < 4; q++)
                for (int m = 0; m < NROW; m++)
                    r->jtj[p][q] += s->J[jj][m][p] * s->J[jj][m][q];
        for (int a = 0; a < 2; a++) {
            r->x0[a] = kp[j][a] * KI[a] - KS[a];
            r->x0[2 + a] = KI[a];
        }
        r->jok = 1;
    }
    s->pb.nrun = NRUN;
    s->pb.run = s->run;
    s->res.nrun = NRUN;
    s->res.run = s->mr;
    s->res.joint.ok = 1;
    for (int a = 0; a < 2; a++) {
        s->res.joint.ki[a] = KI[a];
        s->res.joint.ks[a] = KS[a];
    }
}

/* rows J T(kp) of a run (J's columns of axis a, ke_a and ki_a, scaled by d[a]) appended
 * to A */
static size_t stack_rows(double A[][4], size_t n, const double J[NROW][4], const double kp[2],
                         const double d[2])
{
    for (int m = 0; m < NROW; m++, n++)
        for (int a = 0; a < 2; a++) {
            /* x = (kp_r ki_r - ks_r, kp_s ki_s - ks_s, ki_r, ki_s) */
            A[n][a] = d[a] * (J[m][a] * kp[a] + J[m][2 + a]);
            A[n][2 + a] = -d[a] * J[m][a];
        }
    return n;
}

/* diag of (A^T A)^-1 by Gauss-Jordan with partial pivoting */
static void diag_inv(double A[][4], size_t n, double out[4])
{
    double M[4][8] = { { 0 } };
    for (int p = 0; p < 4; p++) {
        for (int q = 0; q < 4; q++)
            for (size_t i = 0; i < n; i++)
                M[p][q] += A[i][p] * A[i][q];
        M[p][4 + p] = 1;
    }
    for (int c = 0; c < 4; c++) {
        int piv = c;
        for (int r = c + 1; r < 4; r++)
            if (fabs(M[r][c]) > fabs(M[piv][c]))
                piv = r;
        for (int k = 0; k < 8; k++) {
            double t = M[c][k];
            M[c][k] = M[piv][k];
            M[piv][k] = t;
        }
        double f = M[c][c];
        for (int k = 0; k < 8; k++)
            M[c][k] /= f;
        for (int r = 0; r < 4; r++)
            if (r != c) {
                double g = M[r][c];
                for (int k = 0; k < 8; k++)
                    M[r][k] -= g * M[c][k];
            }
    }
    for (int p = 0; p < 4; p++)
        out[p] = M[p][4 + p];
}

/* the independent prediction at kp: the covariance diagonal before (d0) and after (d1) */
static void independent(const synth *s, const double kp[2], double d0[4], double d1[4],
                        size_t *ref)
{
    static double A[(NRUN + 1) * NROW][4];
    size_t n = 0;
    const double one[2] = { 1, 1 };
    for (int j = 0; j < NRUN; j++) {
        double kj[2] = { s->run[j].pid[0].kp, s->run[j].pid[1].kp };
        n = stack_rows(A, n, s->J[j], kj, one);
    }
    diag_inv(A, n, d0);
    double best = INFINITY;
    for (int j = 0; j < NRUN; j++) {
        double dist = 0;
        for (int a = 0; a < 2; a++)
            dist += pow(log(kp[a] / s->run[j].pid[a].kp), 2);
        if (dist < best) {
            best = dist;
            *ref = (size_t)j;
        }
    }
    double d[2];
    for (int a = 0; a < 2; a++)     /* the axis's rows scaled by (ke / ke_ref)^(1/4) */
        d[a] = pow((kp[a] * KI[a] - KS[a]) / s->mr[*ref].x0[a], 0.25);
    n = stack_rows(A, n, s->J[*ref], kp, d);
    diag_inv(A, n, d1);
}

/* the joint's standard errors: those of its normal matrix (chi2 below dof) */
static void set_se(synth *s)
{
    double d0[4], d1[4], kp[2] = { 11000, 11000 };
    size_t ref;
    independent(s, kp, d0, d1, &ref);
    for (int a = 0; a < 2; a++) {
        s->res.joint.se_ki[a] = sqrt(d0[a]);
        s->res.joint.se_ks[a] = sqrt(d0[2 + a]);
    }
}

/* the runs in their order, the joint's standard errors set */
static void synth_ready(synth *s)
{
    static const int id[NRUN] = { 0, 1, 2 };
    synth_init(s, id);
    set_se(s);
}

/* a narrow range above the runs and one below: the prediction as computed independently
 * (1e-9 relative), the reference run the nearest */
static void test_prediction(void **state)
{
    (void)state;
    synth s;
    synth_ready(&s);
    const double at[2][2] = { { 16000, 15000 }, { 8000, 7900 } };
    for (int k = 0; k < 2; k++) {
        ident_match_design p = { { at[k][0], at[k][1] }, { at[k][0] + 1, at[k][1] + 1 }, 2 };
        ident_match_next nx;
        assert_int_equal(ident_match_suggest(&p, &s.pb, &s.res, &nx), AMB_OK);
        assert_true(nx.ok);
        double d0[4], d1[4];
        size_t ref = 99;
        independent(&s, nx.kp, d0, d1, &ref);
        assert_int_equal(nx.ref_run, ref);
        assert_int_equal(ref, k ? 0 : 2);
        for (int a = 0; a < 2; a++) {
            print_message("kp_%c %.0f: se ki %.4g -> %.4g, ks %.4g -> %.4g\n", "rs"[a],
                          nx.kp[a], nx.se_ki[a], nx.se_ki_next[a], nx.se_ks[a],
                          nx.se_ks_next[a]);
            assert_true(fabs(nx.se_ki_next[a] / sqrt(d1[a]) - 1) < 1e-9);
            assert_true(fabs(nx.se_ks_next[a] / sqrt(d1[2 + a]) - 1) < 1e-9);
            assert_true(nx.se_ki_next[a] < nx.se_ki[a] && nx.se_ks_next[a] < nx.se_ks[a]);
            assert_true(fabs(nx.ke[a] - (nx.kp[a] * KI[a] - KS[a])) < 1e-6);
        }
    }
}

/* over a wide range the chosen kp has the smallest mean squared shrink factor of every
 * grid point, each computed independently */
static void test_choice(void **state)
{
    (void)state;
    synth s;
    synth_ready(&s);
    enum { NG = 11 };
    ident_match_design p = { { 6000, 6000 }, { 20000, 18000 }, NG };
    ident_match_next nx;
    assert_int_equal(ident_match_suggest(&p, &s.pb, &s.res, &nx), AMB_OK);
    double d0[4], d1[4], chosen = NAN, best = INFINITY;
    size_t ref;
    for (int i = 0; i < NG; i++)
        for (int k = 0; k < NG; k++) {
            double kp[2] = { 6000 + 14000.0 * i / (NG - 1), 6000 + 12000.0 * k / (NG - 1) };
            independent(&s, kp, d0, d1, &ref);
            double score = 0;
            for (int q = 0; q < 4; q++)
                score += 0.25 * d1[q] / d0[q];
            best = fmin(best, score);
            if (fabs(kp[0] - nx.kp[0]) < 1e-6 && fabs(kp[1] - nx.kp[1]) < 1e-6)
                chosen = score;
        }
    print_message("chosen kp %.0f, %.0f A/m: score %.6g, best %.6g\n", nx.kp[0], nx.kp[1],
                  chosen, best);
    assert_true(isfinite(chosen));
    assert_true(chosen <= best * (1 + 1e-9));
}

/* the runs in another order: the same suggestion to the bit, the reference the same run */
static void test_order(void **state)
{
    (void)state;
    static const int rev[NRUN] = { 2, 0, 1 };
    synth a, b;
    synth_ready(&a);
    synth_init(&b, rev);
    b.res.joint = a.res.joint;
    ident_match_design p = { { 6000, 6000 }, { 20000, 18000 }, 0 };
    ident_match_next na, nb;
    assert_int_equal(ident_match_suggest(&p, &a.pb, &a.res, &na), AMB_OK);
    assert_int_equal(ident_match_suggest(&p, &b.pb, &b.res, &nb), AMB_OK);
    assert_memory_equal(na.kp, nb.kp, sizeof na.kp);
    assert_memory_equal(na.se_ki_next, nb.se_ki_next, sizeof na.se_ki_next);
    assert_memory_equal(na.se_ks_next, nb.se_ks_next, sizeof na.se_ks_next);
    assert_true(a.run[na.ref_run].pid[0].kp == b.run[nb.ref_run].pid[0].kp);
}

/* no joint fit, an empty range, a run without normal equations: errors, ok 0 */
static void test_bad_input(void **state)
{
    (void)state;
    synth s;
    synth_ready(&s);
    ident_match_design p = { { 6000, 6000 }, { 20000, 18000 }, 0 };
    ident_match_next nx;
    s.res.joint.ok = 0;
    assert_int_equal(ident_match_suggest(&p, &s.pb, &s.res, &nx), AMB_EINPUT);
    assert_false(nx.ok);
    s.res.joint.ok = 1;
    ident_match_design empty = { { 9000, 6000 }, { 9000, 18000 }, 0 };
    assert_int_equal(ident_match_suggest(&empty, &s.pb, &s.res, &nx), AMB_EINPUT);
    ident_match_design nan = { { NAN, 6000 }, { 9000, 18000 }, 0 };
    assert_int_equal(ident_match_suggest(&nan, &s.pb, &s.res, &nx), AMB_EINPUT);
    assert_int_equal(ident_match_suggest(NULL, &s.pb, &s.res, &nx), AMB_EINPUT);
    s.mr[1].jok = 0;
    assert_int_equal(ident_match_suggest(&p, &s.pb, &s.res, &nx), AMB_ESINGULAR);
    assert_false(nx.ok);
    s.mr[1].jok = 1;
    memset(s.mr[1].jtj, 0, sizeof s.mr[1].jtj);     /* no information on the ki of a run */
    memset(s.mr[0].jtj, 0, sizeof s.mr[0].jtj);
    memset(s.mr[2].jtj, 0, sizeof s.mr[2].jtj);
    assert_int_equal(ident_match_suggest(&p, &s.pb, &s.res, &nx), AMB_ESINGULAR);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_prediction),
        cmocka_unit_test(test_choice),
        cmocka_unit_test(test_order),
        cmocka_unit_test(test_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
