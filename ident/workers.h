/* workers.h - how many worker threads a stage uses for njobs independent jobs (the runs
 * of an identification): the number asked for, else one per online processor; at most
 * njobs and 8, at least 1. AMBKIT_THREADS, read by src/ (docs/performance.md), is the
 * number asked for. */
#ifndef WORKERS_H
#define WORKERS_H

#include <stddef.h>

/* want: the number asked for, 0 for one per processor. */
size_t workers_count(size_t want, size_t njobs);

/* The number asked for in text (AMBKIT_THREADS' value): a positive decimal integer,
 * else (NULL, empty, 0, anything else) 0, one per processor. */
size_t workers_parse(const char *text);

/* fn(ctx, t, j) for every job j < njobs, worker t = j mod nworker taking jobs t,
 * t + nworker, ... in that order, the workers (at most 8) on threads of their own; the
 * caller's thread is worker 0 and does the share of a thread that cannot be started. */
typedef void (*workers_fn)(void *ctx, size_t t, size_t j);
void workers_run(size_t nworker, size_t njobs, workers_fn fn, void *ctx);

#endif
