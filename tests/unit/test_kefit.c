/* test_kefit.c - ke = kp ki - ks by least squares (thesis eq. 5.1): exact synthetic pairs,
 * the coverage of the 95% intervals over seeded noisy trials, two runs, and the data that
 * cannot separate ki from ks. */
#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include "amb_base.h"
#include "kefit.h"

#define KI 97.95    /* N/A, thesis eq. 2.11 */
#define KS 0.306e6  /* N/m */

static uint64_t rng_next(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

static double rng_normal(uint64_t *s)   /* Box-Muller */
{
    double u1 = ((rng_next(s) >> 11) + 0.5) / 9007199254740992.0;
    double u2 = ((rng_next(s) >> 11) + 0.5) / 9007199254740992.0;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * M_PI * u2);
}

static void test_exact(void **state)
{
    (void)state;
    const double kp[3] = { 12400, 15900, 18400 };   /* the thesis's runs, A/m */
    kefit_run r[3];
    for (int j = 0; j < 3; j++)
        r[j] = (kefit_run){ kp[j], kp[j] * KI - KS, 0, 0 };
    kefit_result res;
    double resid[3], lev[3];
    assert_int_equal(kefit_solve(NULL, r, 3, &res, resid, lev), AMB_OK);
    assert_true(fabs(res.ki / KI - 1) < 1e-12);   /* exact data: rounding only */
    assert_true(fabs(res.ks / KS - 1) < 1e-10);
    for (int j = 0; j < 3; j++)
        assert_true(fabs(resid[j]) < 1e-9 * KS);
    assert_int_equal(res.ci_source, KEFIT_CI_SCATTER);
    assert_int_equal(res.dof, 1);
    assert_true(fabs(res.quantile - 12.7062047) < 1e-6);
    assert_true(res.separable);
    assert_int_equal(res.nkp, 3);
    /* leverages sum to the number of parameters (trace of the hat matrix) */
    assert_true(fabs(lev[0] + lev[1] + lev[2] - 2.0) < 1e-12);
    /* cond = (1 + c)/(1 - c), c = sum kp / sqrt(n sum kp^2), computed by hand: 162.0 */
    double c = 46700.0 / sqrt(3.0 * (12400.0 * 12400 + 15900.0 * 15900 + 18400.0 * 18400));
    assert_true(fabs(res.cond - (1 + c) / (1 - c)) < 1e-9 * res.cond);
    /* no design values given: none reported (kefit knows no rig) */
    assert_true(isnan(res.ki_design) && isnan(res.ks_design));
    kefit_params pd = { .ki_design = 100, .ks_design = 0.2e6 };   /* a rig's, passed on */
    assert_int_equal(kefit_solve(&pd, r, 3, &res, NULL, NULL), AMB_OK);
    assert_true(res.ki_design == 100 && res.ks_design == 0.2e6);
    double se, ke = kefit_predict(&res, 13500, &se);
    assert_true(fabs(ke - (13500 * KI - KS)) < 1e-9 * KS);
}

static void test_two_runs(void **state)
{
    (void)state;
    /* ki = (ke2 - ke1)/(kp2 - kp1), ks = kp1 ki - ke1: by hand */
    kefit_run r[2] = { { 15900, 7.2e5, 0, 0 }, { 18400, 9.19e5, 0, 0 } };
    kefit_result res;
    assert_int_equal(kefit_solve(NULL, r, 2, &res, NULL, NULL), AMB_OK);
    assert_true(fabs(res.ki - 1.99e5 / 2500) < 1e-9);
    assert_true(fabs(res.ks - (15900 * 79.6 - 7.2e5)) < 1e-6);
    assert_int_equal(res.ci_source, KEFIT_CI_NONE);     /* no scatter, no ke_sd */
    assert_true(isnan(res.ci_ki[0]) && isnan(res.sigma));
    /* with the runs' own uncertainty: propagated, normal quantile.
     * Var ki = (u1^2 + u2^2) / (kp2 - kp1)^2 for two runs (by hand). */
    r[0].ke_sd = 2000;
    r[1].ke_sd = 3000;
    assert_int_equal(kefit_solve(NULL, r, 2, &res, NULL, NULL), AMB_OK);
    assert_int_equal(res.ci_source, KEFIT_CI_PROPAGATED);
    assert_true(fabs(res.se_ki - sqrt(2000.0 * 2000 + 3000.0 * 3000) / 2500) < 1e-9);
    /* ks = (kp1 ke2 - kp2 ke1)/(kp2 - kp1): Var = (kp1^2 u2^2 + kp2^2 u1^2)/dkp^2 */
    double vks = (15900.0 * 15900 * 9e6 + 18400.0 * 18400 * 4e6) / (2500.0 * 2500);
    assert_true(fabs(res.se_ks - sqrt(vks)) < 1e-6 * sqrt(vks));
    assert_true(fabs(res.quantile - 1.95996398) < 1e-7);
}

/* Coverage: n runs with Gaussian ke noise; the fraction of 95% intervals holding the true
 * value must be 95% within 2 points: the binomial sd over 1000 trials is 0.69 points, so
 * a correct interval fails this about once in 300 seeds and a 92% one almost always. */
static void coverage(int n, double sd, int use_sd, uint64_t seed)
{
    const int trials = 1000;
    int in_ki = 0, in_ks = 0;
    uint64_t s = seed;
    for (int t = 0; t < trials; t++) {
        kefit_run r[8];
        for (int j = 0; j < n; j++) {
            double kp = 12000 + 7000.0 * j / (n - 1);
            r[j] = (kefit_run){ kp, kp * KI - KS + sd * rng_normal(&s), use_sd ? sd : 0, 0 };
        }
        kefit_result res;
        int rc = kefit_solve(NULL, r, (size_t)n, &res, NULL, NULL);
        assert_true(rc == AMB_OK || rc == AMB_WCOND);
        in_ki += res.ci_ki[0] <= KI && KI <= res.ci_ki[1];
        in_ks += res.ci_ks[0] <= KS && KS <= res.ci_ks[1];
    }
    double fki = (double)in_ki / trials, fks = (double)in_ks / trials;
    print_message("n=%d sd=%g N/m %s: coverage ki %.3f ks %.3f\n", n, sd,
                  use_sd ? "propagated" : "scatter", fki, fks);
    assert_true(fabs(fki - 0.95) <= 0.02);
    assert_true(fabs(fks - 0.95) <= 0.02);
}

static void test_coverage(void **state)
{
    (void)state;
    coverage(3, 5000, 0, 0x1234567ULL);     /* Student t with 1 dof */
    coverage(5, 5000, 0, 0xabcdefULL);      /* 3 dof */
    coverage(2, 5000, 1, 0x5eed5eedULL);    /* two runs, propagated */
}

/* The fixed point (kefit.h): each run's ke moves with the ki it was identified at,
 * ke_j(ki) = kp_j KI - KS + S_j (ki - KI) + noise, S_j as Method 1 measures them on the
 * thesis rig (about -1.2e4 N/m per N/A, dS/dkp about -0.2: ident_match_gn.c); ki is
 * iterated to ki = fitted ki as Method 1 does (Newton on the linear map: exact in two
 * steps), and the intervals formed with dke_dki = S_j must hold the truth 95% of the time
 * within 2 points. Formed without (as if ke_j were fixed), ks's interval is about 1.5
 * times too narrow and holds the truth 81-88% of the time (checked below 90%: the
 * correction is what makes it hold). */
static void fixed_coverage(int n, double sd, int use_sd, uint64_t seed)
{
    const int trials = 1000;
    int in_ki = 0, in_ks = 0, in_ks_naive = 0;
    uint64_t s = seed;
    for (int t = 0; t < trials; t++) {
        kefit_run r[8];
        double ke0[8], S[8];
        for (int j = 0; j < n; j++) {
            double kp = 12000 + 7000.0 * j / (n - 1);
            S[j] = -1.2e4 - 0.2 * (kp - 15500);
            ke0[j] = kp * KI - KS + sd * rng_normal(&s);
            r[j] = (kefit_run){ kp, ke0[j], use_sd ? sd : 0, S[j] };
        }
        kefit_result res;
        double ki = 1.05 * KI, F0 = 0, ki0 = 0;
        for (int it = 0; it < 3; it++) {        /* secant on G(ki) = F(ki) - ki */
            for (int j = 0; j < n; j++)
                r[j].ke = ke0[j] + S[j] * (ki - KI);
            assert_true(kefit_solve(NULL, r, (size_t)n, &res, NULL, NULL) >= 0);
            double G = res.ki - ki, kn = it ? ki - G * (ki - ki0) / (G - F0) : res.ki;
            ki0 = ki;
            F0 = G;
            ki = kn;
        }
        in_ki += res.ci_ki[0] <= KI && KI <= res.ci_ki[1];
        in_ks += res.ci_ks[0] <= KS && KS <= res.ci_ks[1];
        for (int j = 0; j < n; j++)
            r[j].dke_dki = 0;
        assert_true(kefit_solve(NULL, r, (size_t)n, &res, NULL, NULL) >= 0);
        in_ks_naive += res.ci_ks[0] <= KS && KS <= res.ci_ks[1];
    }
    double fki = (double)in_ki / trials, fks = (double)in_ks / trials;
    double fnaive = (double)in_ks_naive / trials;
    print_message("fixed point n=%d %s: coverage ki %.3f ks %.3f (ks without the "
                  "correction %.3f)\n", n, use_sd ? "propagated" : "scatter", fki, fks, fnaive);
    assert_true(fabs(fki - 0.95) <= 0.02);
    assert_true(fabs(fks - 0.95) <= 0.02);
    assert_true(fnaive < 0.90);
}

static void test_fixed_point(void **state)
{
    (void)state;
    fixed_coverage(6, 5000, 0, 0x7777ULL);      /* scatter, 4 dof */
    fixed_coverage(2, 5000, 1, 0x8888ULL);      /* two runs, propagated */
}

static void test_not_separable(void **state)
{
    (void)state;
    kefit_result res;
    kefit_run one = { 15900, 15900 * KI - KS, 0, 0 };
    /* the rig's design values; a 1% target (the default, 0.5%, checked below) */
    const kefit_params design = { .ki_design = KI, .ks_design = KS, .target_rel_se_ki = 0.01 };
    assert_int_equal(kefit_solve(&design, &one, 1, &res, NULL, NULL), AMB_WCOND);
    assert_false(res.separable);
    assert_true(isnan(res.ki));
    assert_true(res.suggest_kp[0] < res.suggest_kp[1] && res.suggest_kp[1] < res.suggest_kp[2]);
    /* the suggestion keeps ke = kp ki - ks above ks/2 (design values) */
    assert_true(res.suggest_kp[0] * KI - KS >= 0.5 * KS - 1e-6);
    /* and reaches the target, 1%: with the assumed 0.5% ke uncertainty the runs
     * kp_c -+ d give sqrt(u_lo^2 + u_hi^2) / (2 d ki), here computed from the values */
    {
        double d = res.suggest_kp[2] - res.suggest_kp[1], kc = res.suggest_kp[1];
        double ulo = 0.005 * ((kc - d) * KI - KS), uhi = 0.005 * ((kc + d) * KI - KS);
        double want = sqrt(ulo * ulo + uhi * uhi) / (2 * d * KI);
        assert_true(fabs(res.suggest_rel_se_ki / want - 1) < 1e-12);
        assert_true(res.suggest_rel_se_ki <= 0.01 && res.suggest_rel_se_ki > 0.0099);
        assert_true(kc == 15900);     /* centred on the run: the range allows it */
    }
    /* without design values and without a line, no ki to scale the error with */
    assert_int_equal(kefit_solve(NULL, &one, 1, &res, NULL, NULL), AMB_WCOND);
    assert_true(isnan(res.suggest_rel_se_ki));
    assert_true(res.suggest_target == 0.005);         /* the default target */

    kefit_run same[2] = { { 15900, 15900 * KI - KS, 0, 0 },
                          { 15900, 15900 * KI - KS + 10, 0, 0 } };
    assert_int_equal(kefit_solve(NULL, same, 2, &res, NULL, NULL), AMB_WCOND);
    assert_int_equal(res.nkp, 1);

    /* 1% apart with 0.5% assumed ke uncertainty: ki uncertain by far more than 5% */
    kefit_run close[2] = { { 15900, 15900 * KI - KS, 0, 0 }, { 16059, 16059 * KI - KS, 0, 0 } };
    assert_int_equal(kefit_solve(&design, close, 2, &res, NULL, NULL), AMB_WCOND);
    assert_int_equal(res.nkp, 2);
    assert_true(res.rel_se_ki > 0.05);
    assert_true(res.cond > 1e4);
    assert_true(res.suggest_rel_se_ki < res.rel_se_ki / 10);
    /* with a stable range given, the suggestion stays inside it; where the target cannot
     * be reached inside it (a 0.1% target with 0.5% per run), it spans it */
    kefit_params p = { .kp_lo = 9000, .kp_hi = 20000, .ki_design = KI, .ks_design = KS,
                       .target_rel_se_ki = 0.01 };
    kefit_solve(&p, close, 2, &res, NULL, NULL);
    assert_true(res.suggest_kp[0] >= 9000 && res.suggest_kp[2] <= 20000);
    assert_true(res.suggest_rel_se_ki <= 0.01);
    p.target_rel_se_ki = 0.001;
    kefit_solve(&p, close, 2, &res, NULL, NULL);
    assert_true(res.suggest_kp[0] == 9000 && res.suggest_kp[2] == 20000);
    assert_true(res.suggest_rel_se_ki > 0.001);
    /* a run near the top of the range: the centre moves down, the spread is kept */
    p.target_rel_se_ki = 0.01;
    p.kp_hi = 16500;
    kefit_solve(&p, close, 2, &res, NULL, NULL);
    assert_true(res.suggest_kp[2] <= 16500 + 1e-9 && res.suggest_rel_se_ki <= 0.01);

    /* three runs that lie on the line by chance (residuals +10, -20, +10 N/m) but carry
     * 5000 N/m of ke uncertainty each, kp 10500/11000/11500 A/m: the scatter alone gives
     * ki to 24.5 / (ki sqrt 5e5) = 0.035%, the runs' own uncertainty carried through the
     * estimator u / sqrt(Sxx) = 5000 / 707.1 = 7.07 N/A (7.2%, computed here): not
     * separable; with 200 N/m each (0.29%) it is */
    kefit_run chance[3];
    const double off[3] = { 10, -20, 10 };
    for (int j = 0; j < 3; j++) {
        double kp = 10500 + 500 * j;
        chance[j] = (kefit_run){ kp, kp * KI - KS + off[j], 5000, 0 };
    }
    assert_int_equal(kefit_solve(NULL, chance, 3, &res, NULL, NULL), AMB_WCOND);
    assert_false(res.separable);
    assert_true(fabs(res.rel_se_ki - 5000 / sqrt(2 * 500.0 * 500.0) / res.ki) < 1e-9);
    for (int j = 0; j < 3; j++)
        chance[j].ke_sd = 200;
    assert_int_equal(kefit_solve(NULL, chance, 3, &res, NULL, NULL), AMB_OK);
    assert_true(res.separable);

    kefit_run bad = { -1, 1e5, 0, 0 };
    assert_int_equal(kefit_solve(NULL, &bad, 1, &res, NULL, NULL), AMB_EINPUT);
    assert_int_equal(kefit_solve(NULL, NULL, 0, &res, NULL, NULL), AMB_EINPUT);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_exact),
        cmocka_unit_test(test_two_runs),
        cmocka_unit_test(test_coverage),
        cmocka_unit_test(test_fixed_point),
        cmocka_unit_test(test_not_separable),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
