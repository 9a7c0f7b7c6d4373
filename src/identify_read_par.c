/* identify_read_par.c - `identify`'s runs read on worker threads (identify_read_par.h). */
#include "identify_read_par.h"
#include "workers.h"

#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef struct job {
    const identify_opts *o;     /* a copy without the progress line (one writer: main) */
    const rig *r;
    identify_log *lg;
    amb_diag *diag;             /* per run */
    int *rc;                    /* per run */
} job;

static void read_one(void *ctx, size_t t, size_t j)
{
    (void)t;
    job *b = ctx;
    b->rc[j] = identify_log_read(b->o, j, b->r, &b->lg[j], &b->diag[j]);
}

/* 1 if a run is a MATLAB file: matio (and HDF5 under it, for v7.3 files) keeps state of
 * its own and is not known to be thread-safe, so such runs are read one at a time */
static int any_mat(const identify_opts *o)
{
    for (size_t j = 0; j < o->nrun; j++) {
        const char *dot = strrchr(o->run_paths[j], '.');
        if (dot && strcasecmp(dot, ".mat") == 0)
            return 1;
    }
    return 0;
}

int identify_read_par(const identify_opts *o, const rig *r, identify_log *lg, size_t nworker,
                      amb_diag *diag)
{
    size_t n = o->nrun, nw = nworker < 1 ? 1 : nworker > 8 ? 8 : nworker;
    if (any_mat(o))
        nw = 1;
    if (nw == 1 || n < 2) {                       /* one by one: stop at the first error */
        for (size_t j = 0; j < n; j++) {
            int rc = identify_log_read(o, j, r, &lg[j], diag);
            if (rc != AMB_OK)
                return rc;
        }
        return AMB_OK;
    }
    int *rc = calloc(n, sizeof *rc);
    amb_diag *dg = calloc(n, sizeof *dg);
    if (!rc || !dg) {
        free(rc);
        free(dg);
        return AMB_ENOMEM;
    }
    identify_opts quiet = *o;
    quiet.progress = NULL;
    cli_progress_note(o->progress, "identify: reading %zu runs on %zu threads", n, nw);
    job b = { &quiet, r, lg, dg, rc };
    workers_run(nw, n, read_one, &b);
    int status = AMB_OK;
    for (size_t j = 0; j < n && status == AMB_OK; j++)
        if (rc[j] != AMB_OK) {
            status = rc[j];
            *diag = dg[j];
        }
    if (status == AMB_OK)
        cli_progress_note(o->progress, "identify: %zu runs read; fitting ki and ks", n);
    free(rc);
    free(dg);
    return status;
}
