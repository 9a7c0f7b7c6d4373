/* ident_match_par.c - Method 1's runs on worker threads (ident_match_par.h). */
#include "ident_match_par.h"
#include "workers.h"

#include <string.h>

size_t ident_match_par_count(size_t want, size_t nrun)
{
    return workers_count(want, nrun);
}

int ident_match_par_create(mctx *c, size_t nworker)
{
    c->worker = amb_calloc(nworker, sizeof *c->worker);
    if (!c->worker)
        return AMB_ENOMEM;
    c->nworker = nworker;
    c->worker[0] = c;
    size_t nax = 2 * c->pb->desc->namb;
    for (size_t t = 1; t < nworker; t++) {
        mctx *w = amb_alloc(1, sizeof *w);
        if (!w)
            return AMB_ENOMEM;
        *w = *c;                              /* shared: problem, result, Jacobians */
        w->worker = NULL;
        w->nworker = 0;
        w->Qg = w->cv = NULL;
        w->wd = NULL;
        w->gcap = 0;
        w->grid = NULL;
        w->sweep = NULL;
        w->nfev = 0;
        w->ax = NULL;
        w->Qrun = NULL;
        c->worker[t] = w;
        w->ax = amb_alloc(nax, sizeof *w->ax);
        w->Qrun = amb_alloc(UNB_MAXPTS * c->nplane * c->nout, sizeof *w->Qrun);
        if (!w->ax || !w->Qrun)
            return AMB_ENOMEM;
    }
    return AMB_OK;
}

void ident_match_par_free(mctx *c)
{
    for (size_t t = 1; c->worker && t < c->nworker; t++) {
        mctx *w = c->worker[t];
        if (!w)
            continue;
        c->nfev += w->nfev;
        amb_free(w->ax);
        amb_free(w->Qrun);
        amb_free(w->Qg);
        amb_free(w->cv);
        amb_free(w->wd);
        ident_resp_grid_free(w->grid);
        ident_sweep_cache_free(w->sweep);
        amb_free(w);
    }
    c->worker = amb_free(c->worker);
    c->nworker = 0;
}

mctx *ident_match_par_ctx(mctx *c, size_t j)
{
    return c->nworker > 1 ? c->worker[j % c->nworker] : c;
}

typedef struct runs_job {
    mctx *c;
    ident_match_par_fn fn;
    void *arg;
    int *rc;
} runs_job;

static void run_one(void *ctx, size_t t, size_t j)
{
    runs_job *b = ctx;
    b->rc[j] = b->fn(b->c->worker[t], j, b->arg);
}

void ident_match_par_runs(mctx *c, ident_match_par_fn fn, void *arg, int *rc)
{
    size_t nw = c->nworker > 1 ? c->nworker : 1;
    if (nw == 1) {
        for (size_t j = 0; j < c->pb->nrun; j++)
            rc[j] = fn(c, j, arg);
        return;
    }
    runs_job b = { c, fn, arg, rc };
    workers_run(nw, c->pb->nrun, run_one, &b);
}
