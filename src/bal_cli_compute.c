/* bal_cli_compute.c - the balancing computation of `ambkit balance`: ranking, the
 * least-squares or minimax correction, holes, the predicted residual (bal_cli.h). */
#include "bal_cli.h"

#include <complex.h>
#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ic_minmax.h"

void bal_cli_result_release(bal_cli_result *res)
{
    ic_rank_free(res->rank);
    free(res->c);
    free(res->placed);
    free(res->split);
    free(res->r);
    free(res->rh);
    free(res->pct);
    free(res->pcth);
}

int bal_cli_compute(const amb_env *env, const bal_problem *p, const bal_cli_args *a,
                   const size_t *order, const double *masses, size_t nmass, bal_cli_result *res)
{
    size_t np = p->nplane, nr = p->nrow;
    amb_diag d;
    amb_diag_init(&d, a->source);
    int rc = ic_rank_planes(p->beta, p->weight, order, a->threshold, a->keep_all, &res->rank, &d);
    if (rc != AMB_OK)
        return amb_env_fail(env, rc, &d);
    res->c = bal_cli_xcalloc(np, sizeof *res->c);
    res->placed = bal_cli_xcalloc(np, sizeof *res->placed);
    res->split = bal_cli_xcalloc(np, sizeof *res->split);
    res->r = bal_cli_xcalloc(nr, sizeof *res->r);
    res->rh = bal_cli_xcalloc(nr, sizeof *res->rh);
    res->pct = bal_cli_xcalloc(nr, sizeof *res->pct);
    res->pcth = bal_cli_xcalloc(nr, sizeof *res->pcth);

    ic_matrix *sub = NULL;
    double complex *cs = bal_cli_xcalloc(np, sizeof *cs);
    double *lim = bal_cli_xcalloc(np, sizeof *lim);
    if ((rc = ic_matrix_select(p->beta, res->rank->keep, &sub)) != AMB_OK) {
        free(cs);
        free(lim);
        return amb_env_fail(env, rc, NULL);
    }
    for (size_t j = 0, k = 0; j < np; j++)
        if (res->rank->keep[j])
            lim[k++] = p->max_mass[j];
    ic_solve_opts o = { .weight = p->weight, .max_mass = lim };
    rc = a->minmax ? ic_minmax_solve(sub, p->v, &o, cs, &res->info)
                   : ic_solve_ls(sub, p->v, &o, cs, &res->info);
    ic_matrix_free(sub);
    free(lim);
    if (rc < 0) {
        free(cs);
        if (rc == AMB_ESINGULAR) {
            amb_diag_set(&d, 0, 0, "the kept planes' influence columns are not independent; "
                         "expected independent planes: drop --keep-all, raise --threshold, "
                         "or give --max-mass for every plane");
            amb_env_fail(env, AMB_EINPUT, &d);
            return EXIT_INPUT;
        }
        return amb_env_fail(env, rc, NULL);
    }
    res->solve_rc = rc;
    for (size_t j = 0, k = 0; j < np; j++)
        res->c[j] = res->rank->keep[j] ? cs[k++] : 0;
    free(cs);

    for (size_t j = 0; j < np; j++) {
        ic_holes_split(&p->plane[j], res->c[j], masses, nmass, &res->split[j]);
        res->placed[j] = res->split[j].placed;
    }
    ic_predict_rows(p->beta, p->v, res->c, res->r, res->pct, &res->sum);
    ic_predict_rows(p->beta, p->v, res->placed, res->rh, res->pcth, &res->sumh);
    return EXIT_DONE;
}
