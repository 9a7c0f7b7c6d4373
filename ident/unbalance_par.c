/* unbalance_par.c - the speeds of an exact sparse evaluation in fixed chunks on worker
 * threads (unbalance_par.h). */
#include "unbalance_par.h"

#include <pthread.h>

#include "amb_base.h"

typedef struct par_job {
    const unbalance_resp *p;
    unbalance_resp_work *w;
    const amb_axis *ax;
    const rotor_unbalance *u;
    size_t nu, nw, nr, t, nworker;
    const double *omega;
    double complex *X;
    int rc;
} par_job;

static void *par_run(void *arg)
{
    par_job *j = arg;
    for (size_t c = j->t; c * UNBALANCE_PAR_CHUNK < j->nw && j->rc == AMB_OK; c += j->nworker) {
        size_t k1 = (c + 1) * UNBALANCE_PAR_CHUNK;
        if (k1 > j->nw)
            k1 = j->nw;
        unbalance_resp_work_restart(j->w);
        for (size_t k = c * UNBALANCE_PAR_CHUNK; k < k1 && j->rc == AMB_OK; k++)
            j->rc = unbalance_resp_eval_one(j->p, j->w, j->ax, j->u, j->nu, j->omega[k],
                                            j->X + k * j->nr);
    }
    return NULL;
}

int unbalance_par_eval(const unbalance_resp *p, unbalance_resp_work *w, const amb_axis *ax,
                       const rotor_unbalance *u, size_t nu, const double *omega, size_t nw,
                       double complex *X, size_t nthread)
{
    size_t nchunk = (nw + UNBALANCE_PAR_CHUNK - 1) / UNBALANCE_PAR_CHUNK;
    size_t nworker = nthread < nchunk ? nthread : nchunk;
    if (nworker > UNBALANCE_PAR_MAX)
        nworker = UNBALANCE_PAR_MAX;
    if (nworker < 1)
        nworker = 1;
    par_job job[UNBALANCE_PAR_MAX];
    pthread_t th[UNBALANCE_PAR_MAX];
    int started[UNBALANCE_PAR_MAX] = { 0 };
    int rc = AMB_OK;
    for (size_t t = 0; t < nworker; t++) {
        job[t] = (par_job){ p, w, ax, u, nu, nw, 2 * unbalance_resp_nstation(p), t, nworker,
                            omega, X, AMB_OK };
        if (t > 0 && rc == AMB_OK)
            rc = unbalance_resp_work_create(p, &job[t].w);
        else if (t > 0)
            job[t].w = NULL;
    }
    if (rc == AMB_OK) {
        /* a worker whose thread cannot start runs on this thread afterwards: the same
         * chunks with the same work, so the same result */
        for (size_t t = 1; t < nworker; t++)
            started[t] = pthread_create(&th[t], NULL, par_run, &job[t]) == 0;
        par_run(&job[0]);
        for (size_t t = 1; t < nworker; t++) {
            if (started[t])
                pthread_join(th[t], NULL);
            else
                par_run(&job[t]);
        }
        for (size_t t = 0; t < nworker && rc == AMB_OK; t++)
            rc = job[t].rc;
    }
    for (size_t t = 1; t < nworker; t++)
        unbalance_resp_work_free(job[t].w);
    return rc;
}
