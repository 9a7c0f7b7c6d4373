/* ident_match.c - Method 1: critical-speed matching (ident_match.h, thesis section 5.1). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "ident_match_ctx.h"
#include "ident_match_par.h"
#include "ident_sweep.h"
#include "zdense.h"


void ident_match_result_release(ident_match_result *r)
{
    amb_free(r->peak);
    amb_free(r->run);
    amb_free(r->unb);
    for (int a = 0; a < 2; a++) {
        amb_free(r->pairs[a]);
        amb_free(r->pair_run[a]);
        amb_free(r->resid[a]);
        amb_free(r->lev[a]);
    }
    memset(r, 0, sizeof *r);
}
/* the peak finder's parameters of every run: smoothing 2% of the run's mean speed unless
 * given (what critspeed.h documents as its default; its code takes 2 speed steps, which on
 * per-revolution vectors leaves the 0.9 region of a broad peak cut by noise) */
static int ctx_cp(mctx *c)
{
    c->cp = amb_alloc(c->pb->nrun, sizeof *c->cp);
    if (!c->cp)
        return AMB_ENOMEM;
    for (size_t j = 0; j < c->pb->nrun; j++) {
        const ident_run *run = &c->pb->run[j];
        double lo = INFINITY, hi = -INFINITY;
        for (size_t i = 0; i < run->n; i++) {
            lo = fmin(lo, run->speed[i]);
            hi = fmax(hi, run->speed[i]);
        }
        c->cp[j] = c->p->crit;
        if (!(c->cp[j].smooth > 0))
            c->cp[j].smooth = 0.02 * 0.5 * (lo + hi);
        /* The same finder runs on the model's response, so its bias on a broad peak
         * cancels; a wide vertex band keeps its noise low (Method 1 is noise-limited). */
        if (!(c->cp[j].top > 0))
            c->cp[j].top = 0.9;
    }
    return AMB_OK;
}



/* The runs sorted by (kp_r, kp_s, a hash of their vectors): the order in which the ke
 * fit sums them, so that the result does not depend on the order of the arguments. */
static int canonical_order(mctx *c)
{
    size_t n = c->pb->nrun;
    c->ord = amb_alloc(n, sizeof *c->ord);
    uint64_t *key = amb_alloc(n, sizeof *key);
    if (!c->ord || !key) {
        amb_free(key);
        return AMB_ENOMEM;
    }
    for (size_t j = 0; j < n; j++) {
        const ident_run *run = &c->pb->run[j];
        c->ord[j] = j;
        key[j] = ident_match_peaks_seed(run->X, run->n * c->nout);
    }
    for (size_t i = 1; i < n; i++)          /* insertion sort: a handful of runs */
        for (size_t k = i; k > 0; k--) {
            const ident_run *a = &c->pb->run[c->ord[k - 1]], *b = &c->pb->run[c->ord[k]];
            int gt = a->pid[0].kp != b->pid[0].kp ? a->pid[0].kp > b->pid[0].kp
                   : a->pid[1].kp != b->pid[1].kp ? a->pid[1].kp > b->pid[1].kp
                   : key[c->ord[k - 1]] > key[c->ord[k]];
            if (!gt)
                break;
            size_t t = c->ord[k];
            c->ord[k] = c->ord[k - 1];
            c->ord[k - 1] = t;
        }
    amb_free(key);
    return AMB_OK;
}









/* An axis the runs cannot separate keeps the assumed (design) ki, and each run's ke
 * holds only for it: ke_given_ki marks it, and dke_dki says how far ke moves per N/A of
 * ki (one more solve of the run at ki + 2%, the other axis as it was; the run's model
 * peaks and unbalance restored). */
static int assumed_ki(mctx *c, const double ki[2])
{
    ident_match_result *res = c->res;
    const double rel = 0.02;
    for (int a = 0; a < 2; a++) {
        if (res->fit[a].separable || res->npairs[a] == 0)
            continue;
        for (size_t j = 0; j < c->pb->nrun; j++) {
            ident_match_run *mr = &res->run[j];
            if (!mr->solved[a])
                continue;
            ident_match_run tmp = *mr;
            double complex U[8];
            memcpy(U, res->unb + j * c->nplane, c->nplane * sizeof *U);
            double kit[2] = { ki[0], ki[1] };
            kit[a] *= 1 + rel;
            ident_peak *saved = amb_alloc(res->npeak, sizeof *saved);
            if (!saved)
                return AMB_ENOMEM;
            memcpy(saved, res->peak, res->npeak * sizeof *saved);
            int rc = ident_match_gn_solve(ident_match_par_ctx(c, j), j, kit, tmp.ke, U, &tmp);
            memcpy(res->peak, saved, res->npeak * sizeof *saved);   /* flags, model peaks */
            amb_free(saved);
            c->jn[j] = 0;
            if (rc == AMB_ENOMEM)
                return rc;                /* else: a failed solve leaves dke_dki NaN */
            mr->ke_given_ki[a] = 1;
            mr->ki_assumed[a] = ki[a];
            mr->dke_dki[a] = rc == AMB_OK && tmp.solved[a]
                           ? (tmp.ke[a] - mr->ke[a]) / (rel * ki[a]) : NAN;
        }
    }
    return AMB_OK;
}

/* One run's pass: its ke at ki, the unbalance profiled out (prev: its ke before). */
typedef struct pass_arg {
    const double *ki, *ks0;
    double *prev;           /* nrun x 2 */
} pass_arg;

static int pass_run(mctx *c, size_t j, void *arg)
{
    const pass_arg *pa = arg;
    ident_match_run *mr = &c->res->run[j];
    double *prev = pa->prev + 2 * j;
    prev[0] = mr->ke[0];
    prev[1] = mr->ke[1];
    if (isnan(prev[0]) || isnan(prev[1]))
        for (int a = 0; a < 2; a++)
            if (isnan(mr->ke[a]))
                mr->ke[a] = prev[a] = c->pb->run[j].pid[a].kp * pa->ki[a] - pa->ks0[a];
    int rc = ident_match_gn_solve(c, j, pa->ki, mr->ke, c->res->unb + j * c->nplane, mr);
    /* a peak the run's others contradict: solved again without it, from where the
     * others point (ident_match_outlier.c) */
    if (rc == AMB_OK && ident_match_outliers(c->res, j, mr->ke) > 0) {
        c->jn[j] = 0;
        rc = ident_match_gn_solve(c, j, pa->ki, mr->ke, c->res->unb + j * c->nplane, mr);
    }
    return rc;
}

/* the joint fit's stop: a step of ki below this many standard errors. The per-run
 * solves jitter (the peak finder's choice of points moves in steps as ke changes, a
 * peak's use can flip between passes), and that moves the joint ki by 0.2-0.7 standard
 * errors from pass to pass at the same data, in 2-cycles on the overhung rotor
 * (measured): from the third step on each step is halved, and a finer stop is never
 * met. */
#define JOINT_TOL 0.5

/* Method 1 joint (ident_match_joint.c): steps from the runs' linearisations, the runs
 * solved again at each new ki from ke = kp ki - ks, at most 8 passes; the runs, peaks
 * and unbalances of the line's fixed point are restored afterwards (they are what the
 * report shows per run). A joint fit that cannot be formed leaves joint.ok 0. */
static int joint_passes(mctx *c, const double *ks0)
{
    ident_match_result *res = c->res;
    size_t nrun = c->pb->nrun;
    ident_match_run *srun = amb_alloc(nrun, sizeof *srun);
    ident_peak *speak = amb_alloc(res->npeak + 1, sizeof *speak);
    double complex *sunb = amb_alloc(nrun * c->nplane + 1, sizeof *sunb);
    int rc = AMB_ENOMEM;
    if (!srun || !speak || !sunb)
        goto done;
    memcpy(srun, res->run, nrun * sizeof *srun);
    memcpy(speak, res->peak, res->npeak * sizeof *speak);
    memcpy(sunb, res->unb, nrun * c->nplane * sizeof *sunb);
    ident_match_joint *jr = &res->joint;
    memset(jr, 0, sizeof *jr);
    rc = AMB_OK;
    for (jr->passes = 0; jr->passes < 8; jr->passes++) {
        double prev[2] = { jr->ki[0], jr->ki[1] }, prks[2] = { jr->ks[0], jr->ks[1] };
        if (ident_match_joint_step(c, jr) != AMB_OK || !(jr->ki[0] > 0 && jr->ki[1] > 0)) {
            jr->ok = 0;
            break;
        }
        if (jr->passes >= 2)             /* halved steps: the jitter's 2-cycles damped */
            for (int a = 0; a < 2; a++) {
                double dki = 0.5 * (prev[a] - jr->ki[a]), dks = 0.5 * (prks[a] - jr->ks[a]);
                jr->ki[a] += dki;
                jr->ks[a] += dks;
                for (int k = 0; k < 2; k++) {
                    jr->ci_ki[a][k] += dki;
                    jr->ci_ks[a][k] += dks;
                }
            }
        if (jr->passes > 0 && fabs(jr->ki[0] - prev[0]) < JOINT_TOL * jr->se_ki[0] &&
            fabs(jr->ki[1] - prev[1]) < JOINT_TOL * jr->se_ki[1]) {
            jr->converged = 1;
            break;
        }
        for (size_t j = 0; j < nrun; j++)
            for (int a = 0; a < 2; a++)
                res->run[j].ke[a] = c->pb->run[j].pid[a].kp * jr->ki[a] - jr->ks[a];
        pass_arg pa = { jr->ki, ks0, c->prun };
        ident_match_par_runs(c, pass_run, &pa, c->rrun);
        for (size_t j = 0; j < nrun && rc == AMB_OK; j++)
            rc = c->rrun[j];
        if (rc == AMB_ESINGULAR) {
            rc = AMB_OK;
            jr->ok = 0;
            break;
        }
        if (rc != AMB_OK)
            break;
    }
    memcpy(res->run, srun, nrun * sizeof *srun);
    memcpy(res->peak, speak, res->npeak * sizeof *speak);
    memcpy(res->unb, sunb, nrun * c->nplane * sizeof *sunb);
done:
    amb_free(srun);
    amb_free(speak);
    amb_free(sunb);
    return rc;
}

/* (3) ke = kp ki - ks per axis over the runs that solved it, summed in the canonical
 * order (to the last bit independent of the argument order); the largest change of ki
 * over its standard error and relative, against the current ki. AMB_OK or kefit's
 * error. */
static int fit_axes(mctx *c, const double ki[2], double *change, double *kirel)
{
    const ident_problem *pb = c->pb;
    ident_match_result *res = c->res;
    for (int a = 0; a < 2; a++) {
        size_t n = 0;
        for (size_t jj = 0; jj < pb->nrun; jj++) {
            size_t j = c->ord[jj];
            if (res->run[j].solved[a]) {
                res->pairs[a][n] = (kefit_run){ pb->run[j].pid[a].kp, res->run[j].ke[a],
                                                res->run[j].ke_sd[a],
                                                res->run[j].sens[a][a] };
                res->pair_run[a][n] = j;
                n++;
            }
        }
        res->npairs[a] = n;
        res->ki[a] = ki[a];
        res->ks[a] = NAN;
        if (n == 0) {
            memset(&res->fit[a], 0, sizeof res->fit[a]);
            res->fit[a].separable = 0;
            continue;
        }
        kefit_params fp = c->p->fit;      /* the design values: this axis of the rig */
        fp.ki_design = pb->desc->amb[0].ki[a];
        fp.ks_design = pb->desc->amb[0].ks[a];
        int fr = kefit_solve(&fp, res->pairs[a], n, &res->fit[a], res->resid[a],
                             res->lev[a]);
        if (fr < 0)
            return fr;
        if (res->fit[a].separable && res->fit[a].ki > 0) {
            double se = res->fit[a].se_ki > 0 ? res->fit[a].se_ki : 1e-4 * ki[a];
            *change = fmax(*change, fabs(res->fit[a].ki - ki[a]) / se);
            *kirel = fmax(*kirel, fabs(res->fit[a].ki - ki[a]) / ki[a]);
            res->ki[a] = res->fit[a].ki;
            res->ks[a] = res->fit[a].ks;
        }
    }
    return AMB_OK;
}

int ident_match_solve(const ident_match_params *p, const ident_problem *pb,
                      const ident_resp *resp, ident_match_result *res, amb_diag *diag)
{
    ident_match_params def;
    memset(&def, 0, sizeof def);
    if (!p)
        p = &def;
    memset(res, 0, sizeof *res);
    mctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.pb = pb;
    c.resp = resp;
    c.res = res;
    c.nout = ident_resp_nout(resp);
    c.nplane = ident_resp_nplane(resp);
    int rc = AMB_ENOMEM;
    if (!pb->nrun || c.nplane > 8 || pb->desc->namb == 0)
        return AMB_EINPUT;
    res->nrun = pb->nrun;
    res->nplane = c.nplane;
    size_t nmax = 0;
    for (size_t j = 0; j < pb->nrun; j++)
        if (pb->run[j].n > nmax)
            nmax = pb->run[j].n;
    c.ax = amb_alloc(2 * pb->desc->namb, sizeof *c.ax);
    c.acc = amb_calloc(pb->nrun, sizeof *c.acc);
    c.Qrun = amb_alloc(UNB_MAXPTS * c.nplane * c.nout, sizeof *c.Qrun);
    res->run = amb_calloc(pb->nrun, sizeof *res->run);
    res->unb = amb_calloc(pb->nrun * c.nplane, sizeof *res->unb);
    for (int a = 0; a < 2; a++) {
        res->pairs[a] = amb_alloc(pb->nrun, sizeof *res->pairs[a]);
        res->pair_run[a] = amb_alloc(pb->nrun, sizeof *res->pair_run[a]);
        res->resid[a] = amb_alloc(pb->nrun, sizeof *res->resid[a]);
        res->lev[a] = amb_alloc(pb->nrun, sizeof *res->lev[a]);
        if (!res->pairs[a] || !res->pair_run[a] || !res->resid[a] || !res->lev[a])
            goto done;
    }
    if (!c.ax || !c.acc || !c.Qrun || !res->run || !res->unb)
        goto done;
    for (size_t j = 0; j < pb->nrun; j++)
        if (!p->no_sweep) {
            if (!(c.acc[j] = amb_alloc(pb->run[j].n, sizeof *c.acc[j])))
                goto done;
            ident_resp_accel(pb->run[j].speed, pb->run[j].t, pb->run[j].n, 10, c.acc[j]);
        }
    if ((rc = ctx_cp(&c)) != AMB_OK || (rc = ident_match_peaks_measure(&c, diag)) != AMB_OK ||
        (rc = canonical_order(&c)) != AMB_OK)
        goto done;
    c.jn = amb_calloc(pb->nrun, sizeof *c.jn);
    c.prun = amb_alloc(2 * pb->nrun, sizeof *c.prun);
    c.rrun = amb_alloc(pb->nrun, sizeof *c.rrun);
    rc = AMB_ENOMEM;
    if (!c.jn || !c.prun || !c.rrun ||
        ident_match_par_create(&c, ident_match_par_count(p->threads, pb->nrun)) != AMB_OK)
        goto done;

    double ki[2], ks0[2];
    for (int a = 0; a < 2; a++) {
        ki[a] = pb->desc->amb[0].ki[a];
        ks0[a] = pb->desc->amb[0].ks[a];
    }
    for (size_t j = 0; j < pb->nrun; j++)
        for (int a = 0; a < 2; a++)
            res->run[j].ke[a] = pb->run[j].pid[a].kp * ki[a] - ks0[a];
    const int max_outer = p->max_outer > 0 ? p->max_outer : 15;
    int wcond = 0;
    for (res->outer = 1; res->outer <= max_outer; res->outer++) {
        double kechange = 0;   /* largest |change of ke| / u(ke) */
        pass_arg pa = { ki, ks0, c.prun };
        ident_match_par_runs(&c, pass_run, &pa, c.rrun);
        for (size_t j = 0; j < pb->nrun; j++)
            if ((rc = c.rrun[j]) != AMB_OK)
                goto done;
        for (size_t j = 0; j < pb->nrun; j++) {
            ident_match_run *mr = &res->run[j];
            const double *prev = c.prun + 2 * j;
            for (int a = 0; a < 2; a++)
                if (mr->solved[a])
                    kechange = fmax(kechange, fabs(mr->ke[a] - prev[a]) /
                                    fmax(mr->ke_sd[a] > 0 ? mr->ke_sd[a] : 0,
                                         1e-4 * fabs(prev[a])));
            for (int a = 0; a < 2; a++)
                if (!mr->solved[a])
                    mr->ke[a] = mr->ke_sd[a] = NAN;
        }
        /* (3) ke = kp ki - ks per axis */
        double change = 0;     /* largest |change of ki| / se(ki) */
        double kirel = 0;      /* largest relative change of ki */
        if ((rc = fit_axes(&c, ki, &change, &kirel)) != AMB_OK)
            goto done;
        /* next ki: a Newton step on the fixed point ki = F(ki) (ident_match_fixed.c).
         * Un-separable axes keep the start ki (ks is then what ke per run implies). */
        for (int a = 0; a < 2; a++)
            if (!(res->fit[a].separable && res->fit[a].ki > 0))
                wcond = 1;
        double step[2];
        ident_match_fixed_step(&c, ki, step);
        double stepse = 0;     /* largest |step of ki| / se(ki) */
        for (int a = 0; a < 2; a++)
            if (step[a] != 0)
                stepse = fmax(stepse, fabs(step[a]) / fmax(fmax(res->fit[a].se_ki,
                                                                res->fit[a].se_ki_prop),
                                                           1e-5 * ki[a]));
        if (stepse < 0.1 && kechange < 0.5 && res->outer > 1) {
            res->converged = 1;
            break;
        }
    }
    if (res->outer > max_outer)
        res->outer = max_outer;
    if ((rc = joint_passes(&c, ks0)) != AMB_OK || (rc = assumed_ki(&c, ki)) != AMB_OK)
        goto done;
    for (size_t j = 0; j < pb->nrun; j++)
        for (int a = 0; a < 2; a++)
            if (!res->run[j].solved[a])
                wcond = 1;
    ident_match_par_free(&c);
    res->nfev = c.nfev;
    rc = wcond ? AMB_WCOND : AMB_OK;
done:
    ident_match_par_free(&c);
    amb_free(c.prun);
    amb_free(c.rrun);
    amb_free(c.ax);
    if (c.acc)
        for (size_t j = 0; j < pb->nrun; j++)
            amb_free(c.acc[j]);
    amb_free(c.acc);
    amb_free(c.Qrun);
    amb_free(c.Qg);
    amb_free(c.cv);
    amb_free(c.wd);
    amb_free(c.cp);
    amb_free(c.jn);
    amb_free(c.ord);
    ident_resp_grid_free(c.grid);
    ident_sweep_cache_free(c.sweep);
    if (rc < 0)
        ident_match_result_release(res);
    return rc;
}

int ident_match_measure(const ident_match_params *p, const ident_problem *pb,
                        const ident_resp *resp, ident_match_result *res, amb_diag *diag)
{
    ident_match_params def;
    memset(&def, 0, sizeof def);
    if (!p)
        p = &def;
    memset(res, 0, sizeof *res);
    if (!pb->nrun || pb->desc->namb == 0)
        return AMB_EINPUT;
    mctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.pb = pb;
    c.resp = resp;
    c.res = res;
    c.nout = ident_resp_nout(resp);
    c.nplane = ident_resp_nplane(resp);
    res->nrun = pb->nrun;
    res->nplane = c.nplane;
    int rc = ctx_cp(&c);
    if (rc == AMB_OK)
        rc = ident_match_peaks_measure(&c, diag);
    amb_free(c.cp);
    if (rc < 0)
        ident_match_result_release(res);
    return rc;
}

int ident_match_predict(const ident_match_params *p, const ident_problem *pb,
                        const ident_resp *resp, size_t j, const double ki[2],
                        const double ks[2], const double complex *U,
                        const ident_match_result *res, double *model)
{
    ident_match_params def;
    memset(&def, 0, sizeof def);
    if (!p)
        p = &def;
    mctx c;
    memset(&c, 0, sizeof c);
    c.p = p;
    c.pb = pb;
    c.resp = resp;
    c.nout = ident_resp_nout(resp);
    c.nplane = ident_resp_nplane(resp);
    int rc = AMB_ENOMEM;
    double complex Uest[8];
    c.ax = amb_alloc(2 * pb->desc->namb, sizeof *c.ax);
    c.acc = amb_calloc(pb->nrun, sizeof *c.acc);
    c.Qrun = amb_alloc(UNB_MAXPTS * c.nplane * c.nout, sizeof *c.Qrun);
    if (!c.ax || !c.acc || !c.Qrun || ctx_cp(&c) != AMB_OK)
        goto done;
    if (!p->no_sweep) {
        if (!(c.acc[j] = amb_alloc(pb->run[j].n, sizeof *c.acc[j])))
            goto done;
        ident_resp_accel(pb->run[j].speed, pb->run[j].t, pb->run[j].n, 10, c.acc[j]);
    }
    ident_run_axes(pb->desc, &pb->run[j], ki, ks, c.ax);
    c.res = (ident_match_result *)res;    /* read only here */
    if ((rc = ident_match_model_grid(&c, j)) != AMB_OK)
        goto done;
    if (!U) {
        if ((rc = ident_match_model_unbalance(&c, j, Uest)) != AMB_OK)
            goto done;
        U = Uest;
    }
    for (size_t q = 0; q < res->npeak; q++) {
        const ident_peak *pk = &res->peak[q];
        if (pk->run != j)
            continue;
        if ((rc = ident_match_model_peak(&c, pk, U, &model[q])) != AMB_OK)
            goto done;
    }
    rc = AMB_OK;
done:
    amb_free(c.ax);
    if (c.acc)
        for (size_t k = 0; k < pb->nrun; k++)
            amb_free(c.acc[k]);
    amb_free(c.acc);
    amb_free(c.Qrun);
    amb_free(c.Qg);
    amb_free(c.cv);
    amb_free(c.wd);
    amb_free(c.cp);
    ident_resp_grid_free(c.grid);
    ident_sweep_cache_free(c.sweep);
    return rc;
}
