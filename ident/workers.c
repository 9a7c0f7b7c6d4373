/* workers.c - the number of worker threads (workers.h). */
#include "workers.h"

#include <pthread.h>
#include <stdlib.h>
#include <unistd.h>

size_t workers_count(size_t want, size_t njobs)
{
    if (!want) {
        long np = sysconf(_SC_NPROCESSORS_ONLN);
        want = np > 0 ? (size_t)np : 1;
    }
    if (want > njobs)
        want = njobs;
    if (want > 8)
        want = 8;
    return want ? want : 1;
}

size_t workers_parse(const char *text)
{
    if (!text)
        return 0;
    char *end;
    unsigned long v = strtoul(text, &end, 10);
    return end != text && *end == 0 && v > 0 ? (size_t)v : 0;
}

typedef struct job {
    workers_fn fn;
    void *ctx;
    size_t t, nworker, njobs;
} job;

static void *work(void *p)
{
    const job *b = p;
    for (size_t j = b->t; j < b->njobs; j += b->nworker)
        b->fn(b->ctx, b->t, j);
    return NULL;
}

void workers_run(size_t nworker, size_t njobs, workers_fn fn, void *ctx)
{
    size_t nw = nworker < 1 ? 1 : nworker > 8 ? 8 : nworker;
    job b[8];
    pthread_t th[8];
    int started[8] = { 0 };
    for (size_t t = 0; t < nw; t++)
        b[t] = (job){ fn, ctx, t, nw, njobs };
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
