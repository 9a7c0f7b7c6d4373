/* test_ident_coverage.c - an interval is a claim: the 95% intervals of ki and ks of both
 * identification methods must hold the truth about 95% of the time.
 *
 * 20 replicas of a three-run set on the thesis rig (ident_simlib.h: the project's
 * simulator, then the signal chain), as a rig records it: a step keyphasor (the 0/5 V
 * pulse sampled at 5 kHz, its edge known to one sample), 1.5 um of sensor noise, r and s
 * bearings different from each other and from the rig file's design values. The
 * replicas differ in the noise (seed), in the unbalance (every mass turned by its own
 * angle) and in the key's phase against the samples (start angle), so each is a new
 * draw of everything the method does not know. Truth: the simulator's input.
 *
 * Required: for each method, axis and parameter, at least 17 of the 20 intervals hold
 * the truth (a true 95% interval misses 3 or more of 20 with probability 0.075; 17 is
 * the acceptance). Under the sanitizers a reduced set (2 replicas) runs the same
 * code; the count is then only printed with a weak check (at least one of 2).
 * Printed too: the whole-response residual over the noise per replica, and how often
 * Method 2's white (Birge-scaled) interval alone would have held the truth.
 *
 * The same for Method 2's unbalance: per plane, its amplitude's and its angle's 95%
 * intervals hold the simulator's mass (m e, at alpha) in at least 17 of the 20.
 *
 * Also: Method 1 gives the same result, to the last bit, whatever the order of the
 * runs (the replicas' seeds follow the data, the ke fit sums in a canonical order). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "ident_fit.h"
#include "ident_match.h"
#include "ident_coverage_set.h"

#include "test_sanitized.h"

#define NREP (AMB_TEST_SANITIZED ? 2 : 20)

typedef struct tally {
    int hit[2][2][2];     /* [method][axis][ki, ks] */
    int white[2][2];      /* Method 2's white (Birge-scaled) interval alone: [axis][ki, ks] */
    int unb[3][2];        /* Method 2's unbalance intervals: [plane][amplitude, angle] */
    int joint[2][2];      /* Method 1 joint's intervals: [axis][ki, ks] */
    double ratio_max;     /* largest whole-response residual / noise */
    int n;
} tally;

/* does estimate +- q se hold v */
static int inside_se(double est, double q, double se, double v)
{
    return fabs(v - est) <= q * se;
}

static int inside(const double ci[2], double v)
{
    return ci[0] <= v && v <= ci[1];
}

/* Method 2's unbalance intervals against the simulator's masses (one plane per mass, in
 * the same order: ident_coverage_set.h), amplitude and angle */
static void tally_unbalance(tally *t, const simset *set, const ident_fit_result *fr, int k)
{
    assert_int_equal(fr->nplane, set->nunb);
    for (size_t p = 0; p < set->nunb; p++) {
        const rotor_unbalance *u = &set->unb[p];
        double amp = u->m * u->e, est = cabs(fr->unb[p]), ang = carg(fr->unb[p]);
        const double *ca = fr->unb_ci_amp + 2 * p, *cg = fr->unb_ci_ang + 2 * p;
        double off = remainder(u->alpha - ang, 2 * M_PI);   /* the angle's miss, rad */
        t->unb[p][0] += inside(ca, amp);
        t->unb[p][1] += fabs(off) <= 0.5 * (cg[1] - cg[0]);
        print_message("rep %2d plane %zu: |U| %.5g [%.5g, %.5g] true %.5g kg m; angle %+.3f "
                      "+- %.3f deg off\n", k, p + 1, est, ca[0], ca[1], amp, off * 180 / M_PI,
                      0.5 * (cg[1] - cg[0]) * 180 / M_PI);
    }
}

static void test_coverage(void **state)
{
    (void)state;
    tally t;
    memset(&t, 0, sizeof t);
    static const char *const ax[2] = { "r", "s" };
    for (int k = 0; k < NREP; k++) {
        simset set = replica(k);
        simdata sd;
        ident_resp *r = NULL;
        problem(&set, &sd, &r);
        amb_diag d;
        ident_match_result mr;
        assert_true(ident_match_solve(NULL, &sd.pb, r, &mr, &d) >= 0);
        ident_fit_params fp;
        memset(&fp, 0, sizeof fp);
        for (int a = 0; a < 2; a++) {      /* start where Method 1 ended, as identify does */
            fp.ki0[a] = mr.fit[a].separable && mr.fit[a].ki > 0 ? mr.fit[a].ki : 0;
            fp.ks0[a] = mr.fit[a].separable && mr.fit[a].ks > 0 ? mr.fit[a].ks : 0;
        }
        ident_fit_result fr;
        assert_true(ident_fit_solve(&fp, &sd.pb, r, &fr) >= 0);
        for (int a = 0; a < 2; a++) {
            /* an axis Method 1 cannot separate has no interval: a miss */
            t.hit[0][a][0] += inside(mr.fit[a].ci_ki, set.ki[a]);
            t.hit[0][a][1] += inside(mr.fit[a].ci_ks, set.ks[a]);
            t.hit[1][a][0] += inside(fr.ci_ki[a], set.ki[a]);
            t.hit[1][a][1] += inside(fr.ci_ks[a], set.ks[a]);
            t.joint[a][0] += mr.joint.ok && inside(mr.joint.ci_ki[a], set.ki[a]);
            t.joint[a][1] += mr.joint.ok && inside(mr.joint.ci_ks[a], set.ks[a]);
            print_message("rep %2d %s: M1 joint ki %7.3f [%7.3f, %7.3f] ks %.5g [%.5g, %.5g]\n",
                          k, ax[a], mr.joint.ki[a], mr.joint.ci_ki[a][0], mr.joint.ci_ki[a][1],
                          mr.joint.ks[a], mr.joint.ci_ks[a][0], mr.joint.ci_ks[a][1]);
            t.white[a][0] += inside_se(fr.ki[a], fr.quantile_white, fr.se_ki_white[a], set.ki[a]);
            t.white[a][1] += inside_se(fr.ks[a], fr.quantile_white, fr.se_ks_white[a], set.ks[a]);
            print_message("rep %2d %s: M1 ki %7.3f [%7.3f, %7.3f] ks %.5g [%.5g, %.5g] | "
                          "M2 ki %7.3f [%7.3f, %7.3f] ks %.5g [%.5g, %.5g]\n", k, ax[a],
                          mr.fit[a].ki, mr.fit[a].ci_ki[0], mr.fit[a].ci_ki[1], mr.fit[a].ks,
                          mr.fit[a].ci_ks[0], mr.fit[a].ci_ks[1], fr.ki[a], fr.ci_ki[a][0],
                          fr.ci_ki[a][1], fr.ks[a], fr.ci_ks[a][0], fr.ci_ks[a][1]);
        }
        tally_unbalance(&t, &set, &fr, k);
        print_message("rep %2d: whole-response residual / noise %.3f\n", k, fr.sigma / fr.noise);
        t.ratio_max = fmax(t.ratio_max, fr.sigma / fr.noise);
        t.n++;
        ident_fit_result_release(&fr);
        ident_match_result_release(&mr);
        ident_resp_free(r);
        simdata_release(&sd);
    }
    static const char *const meth[2] = { "Method 1", "Method 2" };
    int need = AMB_TEST_SANITIZED ? 1 : 17;
    for (int m = 0; m < 2; m++)
        for (int a = 0; a < 2; a++)
            print_message("coverage %s axis %s: ki %d/%d, ks %d/%d\n", meth[m], ax[a],
                          t.hit[m][a][0], t.n, t.hit[m][a][1], t.n);
    for (int a = 0; a < 2; a++)
        print_message("Method 2 axis %s, the white interval alone: ki %d/%d, ks %d/%d\n", ax[a],
                      t.white[a][0], t.n, t.white[a][1], t.n);
    print_message("largest residual / noise %.3f\n", t.ratio_max);
    /* Method 1 joint (docs/identify.md; measured 19-20 of 20) */
    for (int a = 0; a < 2; a++) {
        print_message("coverage Method 1 joint axis %s: ki %d/%d, ks %d/%d\n", ax[a],
                      t.joint[a][0], t.n, t.joint[a][1], t.n);
        assert_true(t.joint[a][0] >= need && t.joint[a][1] >= need);
    }
    for (int p = 0; p < 3; p++) {
        print_message("coverage Method 2 unbalance plane %d: amplitude %d/%d, angle %d/%d\n",
                      p + 1, t.unb[p][0], t.n, t.unb[p][1], t.n);
        assert_true(t.unb[p][0] >= need);
        assert_true(t.unb[p][1] >= need);
    }
    for (int m = 0; m < 2; m++)
        for (int a = 0; a < 2; a++)
            for (int p = 0; p < 2; p++)
                assert_true(t.hit[m][a][p] >= need);
}

/* Method 1 on the runs of one replica in three orders (a rotation and a swap): the same ki, ks and intervals
 * to the last bit (the sums are done in one canonical order; the noise replicas are
 * seeded by the data) */
static void test_order(void **state)
{
    (void)state;
    simset set = replica(3);
    simdata sd;
    ident_resp *r = NULL;
    problem(&set, &sd, &r);
    static const int perm[3][3] = { { 0, 1, 2 }, { 2, 0, 1 }, { 1, 0, 2 } };
    ident_run orig[3];
    memcpy(orig, sd.run, sizeof orig);
    double ref[2][6];
    for (int q = 0; q < (AMB_TEST_SANITIZED ? 2 : 3); q++) {
        for (int j = 0; j < 3; j++)
            sd.run[j] = orig[perm[q][j]];
        amb_diag d;
        ident_match_result mr;
        assert_true(ident_match_solve(NULL, &sd.pb, r, &mr, &d) >= 0);
        for (int a = 0; a < 2; a++) {
            double v[6] = { mr.fit[a].ki, mr.fit[a].ks, mr.fit[a].ci_ki[0], mr.fit[a].ci_ki[1],
                            mr.fit[a].ci_ks[0], mr.fit[a].ci_ks[1] };
            print_message("order %d%d%d axis %c: ki %.12g ks %.12g\n", perm[q][0], perm[q][1],
                          perm[q][2], a ? 's' : 'r', v[0], v[1]);
            if (q == 0)
                memcpy(ref[a], v, sizeof v);
            else
                for (int i = 0; i < 6; i++)
                    assert_true(v[i] == ref[a][i]);
        }
        ident_match_result_release(&mr);
    }
    memcpy(sd.run, orig, sizeof orig);
    ident_resp_free(r);
    simdata_release(&sd);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_order),
        cmocka_unit_test(test_coverage),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
