/* acq_keyworker.c - a key-mode angle fed through a bounded queue to a worker thread. */
#include "acq_keyworker.h"

#include <math.h>
#include <pthread.h>
#include <string.h>

#define QCAP 4096          /* commands queued at most (64 kB) */
#define BATCH 256          /* commands the worker takes at a time */

enum { OP_EDGE, OP_BREAK, OP_ADVANCE, OP_FINISH, OP_STOP };

typedef struct kw_cmd {
    double t;              /* s: the edge's time, or the time seen so far */
    int op;
} kw_cmd;

struct acq_keyworker {
    acq_angle *ang;
    acq_keyworker_periods per;
    int have_knot;
    double last_knot;      /* s */
    int wrc;               /* the first error met, the worker's own copy */
    int rc;                /* the same, published under mu after each batch */
    int quit;              /* being freed: apply nothing more */
    int threaded;          /* the worker runs */
    pthread_t th;
    pthread_mutex_t mu;
    pthread_cond_t nonempty, nonfull, idle;
    kw_cmd q[QCAP];        /* the ring */
    size_t qhead, qlen;
    int busy;              /* the worker holds a batch */
};

/* The angle's knots: count the revolutions and their periods. */
static void take_knots(acq_keyworker *w)
{
    acq_angle_knot kn[64];
    size_t n;
    while ((n = acq_angle_pop(w->ang, kn, 64)) > 0)
        for (size_t i = 0; i < n; i++) {
            if (!kn[i].start && w->have_knot) {
                double T = kn[i].t - w->last_knot;
                w->per.nperiods++;
                w->per.period_min = T < w->per.period_min ? T : w->per.period_min;
                w->per.period_max = T > w->per.period_max ? T : w->per.period_max;
            }
            w->last_knot = kn[i].t;
            w->have_knot = 1;
        }
}

/* One command to the angle, unless an error came before. */
static void apply(acq_keyworker *w, const kw_cmd *c)
{
    if (w->wrc != AMB_OK)
        return;
    int rc = AMB_OK;
    switch (c->op) {
    case OP_EDGE: rc = acq_angle_push_edges(w->ang, &c->t, 1, NULL); break;
    case OP_BREAK: rc = acq_angle_break(w->ang); break;
    case OP_ADVANCE: rc = acq_angle_advance(w->ang, c->t); break;
    case OP_FINISH: rc = acq_angle_finish(w->ang); break;
    default: break;
    }
    w->wrc = rc;
    if (rc == AMB_OK)
        take_knots(w);
}

static void *worker(void *arg)
{
    acq_keyworker *w = arg;
    kw_cmd b[BATCH];
    int stop = 0;
    pthread_mutex_lock(&w->mu);
    while (!stop) {
        while (w->qlen == 0)
            pthread_cond_wait(&w->nonempty, &w->mu);
        size_t n = w->qlen < BATCH ? w->qlen : BATCH;
        for (size_t i = 0; i < n; i++)
            b[i] = w->q[(w->qhead + i) % QCAP];
        w->qhead = (w->qhead + n) % QCAP;
        w->qlen -= n;
        const int quit = w->quit;
        w->busy = 1;
        pthread_cond_signal(&w->nonfull);
        pthread_mutex_unlock(&w->mu);
        for (size_t i = 0; i < n && !stop; i++) {
            stop = b[i].op == OP_STOP;
            if (!quit)
                apply(w, &b[i]);
        }
        pthread_mutex_lock(&w->mu);
        w->rc = w->wrc;
        w->busy = 0;
        if (w->qlen == 0)
            pthread_cond_signal(&w->idle);
    }
    pthread_mutex_unlock(&w->mu);
    return NULL;
}

int acq_keyworker_create(const acq_angle_params *p, int threaded, acq_keyworker **out)
{
    *out = NULL;
    acq_keyworker *w = amb_calloc(1, sizeof *w);
    if (!w)
        return AMB_ENOMEM;
    w->per.period_min = INFINITY;
    int rc = acq_angle_create(p, &w->ang);
    if (rc != AMB_OK) {
        amb_free(w);
        return rc;
    }
    if (threaded && pthread_mutex_init(&w->mu, NULL) == 0) {
        if (pthread_cond_init(&w->nonempty, NULL) == 0) {
            if (pthread_cond_init(&w->nonfull, NULL) == 0) {
                if (pthread_cond_init(&w->idle, NULL) == 0) {
                    if (pthread_create(&w->th, NULL, worker, w) == 0) {
                        w->threaded = 1;
                        *out = w;
                        return AMB_OK;
                    }
                    pthread_cond_destroy(&w->idle);
                }
                pthread_cond_destroy(&w->nonfull);
            }
            pthread_cond_destroy(&w->nonempty);
        }
        pthread_mutex_destroy(&w->mu);
    }
    *out = w;                                       /* no thread: the caller's */
    return AMB_OK;
}

/* Queue n commands op, at times t (NULL: 0), waiting while the queue is full, or apply
 * them here without a worker. The first error met so far. */
static int send(acq_keyworker *w, int op, const double *t, size_t n)
{
    if (!w->threaded) {
        for (size_t i = 0; i < n && w->wrc == AMB_OK; i++)
            apply(w, &(kw_cmd){ t ? t[i] : 0.0, op });
        return w->rc = w->wrc;
    }
    pthread_mutex_lock(&w->mu);
    for (size_t i = 0; i < n && w->rc == AMB_OK; i++) {
        while (w->qlen == QCAP)
            pthread_cond_wait(&w->nonfull, &w->mu);
        w->q[(w->qhead + w->qlen) % QCAP] = (kw_cmd){ t ? t[i] : 0.0, op };
        w->qlen++;
        pthread_cond_signal(&w->nonempty);
    }
    int rc = w->rc;
    pthread_mutex_unlock(&w->mu);
    return rc;
}

/* Wait until the worker has applied everything queued; its first error. */
static int drain(acq_keyworker *w)
{
    if (!w->threaded)
        return w->rc;
    pthread_mutex_lock(&w->mu);
    while (w->qlen > 0 || w->busy)
        pthread_cond_wait(&w->idle, &w->mu);
    int rc = w->rc;
    pthread_mutex_unlock(&w->mu);
    return rc;
}

acq_keyworker *acq_keyworker_free(acq_keyworker *w)
{
    if (!w)
        return NULL;
    if (w->threaded) {
        pthread_mutex_lock(&w->mu);
        w->quit = 1;                                /* apply nothing more */
        while (w->qlen == QCAP)
            pthread_cond_wait(&w->nonfull, &w->mu);
        w->q[(w->qhead + w->qlen) % QCAP] = (kw_cmd){ 0.0, OP_STOP };
        w->qlen++;
        pthread_cond_signal(&w->nonempty);
        pthread_mutex_unlock(&w->mu);
        pthread_join(w->th, NULL);
        pthread_cond_destroy(&w->idle);
        pthread_cond_destroy(&w->nonfull);
        pthread_cond_destroy(&w->nonempty);
        pthread_mutex_destroy(&w->mu);
    }
    acq_angle_free(w->ang);
    return amb_free(w);
}

int acq_keyworker_edges(acq_keyworker *w, const double *t, size_t n)
{
    return send(w, OP_EDGE, t, n);
}

int acq_keyworker_break(acq_keyworker *w)
{
    return send(w, OP_BREAK, NULL, 1);
}

int acq_keyworker_advance(acq_keyworker *w, double t)
{
    return send(w, OP_ADVANCE, &t, 1);
}

int acq_keyworker_finish(acq_keyworker *w)
{
    int rc = send(w, OP_FINISH, NULL, 1);
    return rc == AMB_OK ? drain(w) : rc;
}

const acq_angle *acq_keyworker_angle(const acq_keyworker *w)
{
    return w->ang;
}

void acq_keyworker_periods_get(const acq_keyworker *w, acq_keyworker_periods *out)
{
    *out = w->per;
}
