/* ident_coverage_set.h - the three-run set of the coverage tests (test_ident_coverage.c,
 * test_ident_ratio.c): run-ups of the thesis rig by the project's simulator with the step
 * key, 1.5 um noise, r and s bearings different from each other and from the rig file
 * (ident_simlib.h), and its identification problem. Replica k differs in the noise seed,
 * the unbalance (turned together by 0.9 k rad, each mass a little more) and the key's
 * phase against the samples (the start angle). */
#ifndef IDENT_COVERAGE_SET_H
#define IDENT_COVERAGE_SET_H

#include "ident_simlib.h"

/* the set of replica k: short run-ups (10 s, 250 -> 650 rad/s, through both rigid-body
 * critical speeds) at the rig's 5 kHz */
static simset replica(int k)
{
    simset s = { { 94.0, 100.0 }, { 2.95e5, 3.2e5 }, 3,
                 { { 12400, 12400 }, { 15900, 15900 }, { 18400, 18400 } },
                 { { 1, 4e-3, 0.035, 1.05 }, { 7, 3e-3, 0.035, 3.49 }, { 13, 5e-3, 0.035, 5.24 } },
                 3, 1.5e-6, 250, 650, 10, 5000, 0, 0, 5, 0, 1, 0 };
    s.seed = 1000 + 37 * (unsigned long long)k;
    for (size_t u = 0; u < s.nunb; u++)   /* turned together, and each a little */
        s.unb[u].alpha += 0.9 * k + 0.15 * sin(1.7 * k + (double)u);
    s.theta0 = 0.61 * k;
    s.step_key = 1;
    return s;
}

static void problem(const simset *set, simdata *sd, ident_resp **r)
{
    assert_int_equal(simdata_make(set, sd), 0);
    for (size_t j = 0; j < set->nrun; j++)
        ident_run_deleak(sd->run[j].speed, sd->run[j].t, (double complex *)sd->run[j].X,
                         sd->run[j].n, 4, 5);
    amb_diag d;
    ident_resp_params rp = { .wlo = 0.7 * set->w0, .whi = 1.3 * set->w1, .wmax = 5e4 };
    assert_int_equal(ident_resp_create(&sd->f.d, &rp, sd->station_node, 2, sd->plane_node, 3,
                                       r, &d), AMB_OK);
}

#endif
