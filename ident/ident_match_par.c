/* ident_match_par.c - Method 1's runs on worker threads (ident_match_par.h). */
#include "ident_match_par.h"
#include "workers.h"

#include <pthread.h>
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

typedef struct job {
    mctx *c;
    size_t t;
    ident_match_par_fn fn;
    void *arg;
    int *rc;
} job;

static void *work(void *p)
{
    job *b = p;
    for (size_t j = b->t; j < b->c->pb->nrun; j += b->c->nworker)
        b->rc[j] = b->fn(b->c->worker[b->t], j, b->arg);
    return NULL;
}

void ident_match_par_runs(mctx *c, ident_match_par_fn fn, void *arg, int *rc)
{
    size_t nw = c->nworker > 1 ? c->nworker : 1;
    if (nw == 1) {
        for (size_t j = 0; j < c->pb->nrun; j++)
            rc[j] = fn(c, j, arg);
        return;
    }
    job b[8];
    pthread_t th[8];
    int started[8] = { 0 };
    for (size_t t = 0; t < nw; t++)
        b[t] = (job){ c, t, fn, arg, rc };
    for (size_t t = 1; t < nw; t++)
        started[t] = pthread_create(&th[t], NULL, work, &b[t]) == 0;
    work(&b[0]);
    for (size_t t = 1; t < nw; t++) {
        if (started[t])
            pthread_join(th[t], NULL);
        else
            work(&b[t]);                      /* no thread: this one does its share */
    }
}
