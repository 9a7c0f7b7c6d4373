/* acq_csv_par.c - the CSV reader's worker thread (acq_csv_par.h): one job at a time,
 * the plain rows of a piece of the reader's buffer into a scratch block. */
#include "acq_csv_par.h"

#include <pthread.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "acq_csv.h"
#include "acq_csv_fast.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

struct acq_csv_par {
    pthread_t th;
    pthread_mutex_t mu;
    pthread_cond_t go, done;   /* a job is there; the job has ended */
    int sync;                  /* 1: mu, go and done initialised */
    int started;               /* 1: the thread runs */
    int have_job, busy, quit;  /* under mu */
    acq_csv_par_job job;
    unsigned *end;             /* ecap entries (amb_alloc'd): each row's end */
    size_t ecap;
    size_t first;              /* the last job's first row in its dst */
    size_t nrow;               /* rows of the last job */
    int stopped;
};

int acq_csv_par_threads(void)
{
    const char *e = getenv("AMBKIT_THREADS");
    if (e && strcmp(e, "1") == 0)
        return 1;
    long np = sysconf(_SC_NPROCESSORS_ONLN);
    return np > 1 ? 2 : 1;
}

/* Lines ('\n') in [p, e). */
static size_t count_lines(const char *p, const char *e)
{
    size_t n = 0;
#ifdef __SSE2__
    const __m128i nl = _mm_set1_epi8('\n');
    while (e - p >= 16 * 255) {   /* per byte lane at most 255 counts, then summed */
        __m128i acc = _mm_setzero_si128();
        for (int k = 0; k < 255; k++, p += 16)
            acc = _mm_sub_epi8(acc, _mm_cmpeq_epi8(
                                        _mm_loadu_si128((const __m128i *)(const void *)p), nl));
        __m128i sum = _mm_sad_epu8(acc, _mm_setzero_si128());
        n += (size_t)_mm_cvtsi128_si64(sum) + (size_t)_mm_extract_epi16(sum, 4);
    }
#endif
    for (; p < e; p++)
        n += *p == '\n';
    return n;
}

/* The job's rows: plain ones, in order, after the reader's part, until one is not or
 * the block is full. */
static void run_job(acq_csv_par *p)
{
    const acq_csv_par_job *j = &p->job;
    const size_t before = count_lines(j->pre, j->s), tc = j->tcol >= 0 ? (size_t)j->tcol : 0;
    const size_t most = before < j->max_rows ? j->max_rows - before : 0;
    const char *q = j->s, *next;
    size_t i = 0;
    double prev = 0;
    p->first = j->n0 + before;
    while (i < most && q < j->lim) {
        double *dst = j->dst + p->first + i;
        if (!acq_csv_fast_row(j->row, q, j->lim, dst, j->stride, &next)
            || next - q > (ptrdiff_t)ACQ_CSV_LINE_BYTES)   /* too long: the reader says so */
            break;
        if (j->tcol >= 0) {
            double t = dst[tc * j->stride];
            if (i > 0 && !acq_csv_par_step_ok(t, prev, j->dt_lo, j->dt_hi))
                break;
            prev = t;
        }
        p->end[i++] = (unsigned)(next - j->s);
        q = next;
    }
    p->nrow = i;
    /* stopped early: a whole line is left before lim that was not taken */
    p->stopped = i < most && q < j->lim && memchr(q, '\n', (size_t)(j->lim - q)) != NULL;
}

static void *worker(void *arg)
{
    acq_csv_par *p = arg;
    pthread_mutex_lock(&p->mu);
    for (;;) {
        while (!p->have_job && !p->quit)
            pthread_cond_wait(&p->go, &p->mu);
        if (p->quit)
            break;
        p->have_job = 0;
        pthread_mutex_unlock(&p->mu);
        run_job(p);
        pthread_mutex_lock(&p->mu);
        __atomic_store_n(&p->busy, 0, __ATOMIC_RELEASE);   /* the rows are out */
        pthread_cond_signal(&p->done);
    }
    pthread_mutex_unlock(&p->mu);
    return NULL;
}

int acq_csv_par_create(acq_csv_par **out)
{
    *out = NULL;
    acq_csv_par *p = amb_calloc(1, sizeof *p);
    if (!p)
        return AMB_ENOMEM;
    *out = p;
    return AMB_OK;
}

acq_csv_par *acq_csv_par_free(acq_csv_par *p)
{
    if (!p)
        return NULL;
    if (p->started) {
        pthread_mutex_lock(&p->mu);
        p->quit = 1;
        pthread_cond_signal(&p->go);
        pthread_mutex_unlock(&p->mu);
        pthread_join(p->th, NULL);
    }
    if (p->sync) {
        pthread_cond_destroy(&p->done);
        pthread_cond_destroy(&p->go);
        pthread_mutex_destroy(&p->mu);
    }
    amb_free(p->end);
    amb_free(p);
    return NULL;
}

/* The mutex, the conditions and the thread, once. AMB_OK or AMB_EIO. */
static int start_thread(acq_csv_par *p)
{
    if (!p->sync) {
        if (pthread_mutex_init(&p->mu, NULL) != 0)
            return AMB_EIO;
        if (pthread_cond_init(&p->go, NULL) != 0) {
            pthread_mutex_destroy(&p->mu);
            return AMB_EIO;
        }
        if (pthread_cond_init(&p->done, NULL) != 0) {
            pthread_cond_destroy(&p->go);
            pthread_mutex_destroy(&p->mu);
            return AMB_EIO;
        }
        p->sync = 1;
    }
    if (!p->started) {
        if (pthread_create(&p->th, NULL, worker, p) != 0)
            return AMB_EIO;
        p->started = 1;
    }
    return AMB_OK;
}

/* Room for the job's row ends: the rows its text can hold at most (a row takes 2
 * bytes a field at least), no more than the block takes. */
static int reserve(acq_csv_par *p, const acq_csv_par_job *j)
{
    size_t nf = j->row->nfield ? j->row->nfield : 1;
    size_t rows = (size_t)(j->lim - j->s) / (2 * nf) + 1;
    if (rows > j->max_rows)
        rows = j->max_rows;
    if (rows > p->ecap) {
        unsigned *e = amb_alloc(rows, sizeof *e);
        if (!e)
            return AMB_ENOMEM;
        amb_free(p->end);
        p->end = e;
        p->ecap = rows;
    }
    return AMB_OK;
}

int acq_csv_par_start(acq_csv_par *p, const acq_csv_par_job *job)
{
    int rc = reserve(p, job);
    if (rc != AMB_OK)
        return rc;
    if ((rc = start_thread(p)) != AMB_OK)
        return rc;
    pthread_mutex_lock(&p->mu);
    p->job = *job;
    p->have_job = 1;
    __atomic_store_n(&p->busy, 1, __ATOMIC_RELAXED);
    pthread_cond_signal(&p->go);
    pthread_mutex_unlock(&p->mu);
    return AMB_OK;
}

void acq_csv_par_wait(acq_csv_par *p, acq_csv_par_rows *out)
{
    /* sleep at once: a spin of 2000 pauses (10-50 us) first made `info` on a 256 MB CSV
     * 0.26 or 0.31 s wall at random (0.34 or 0.48 s CPU): it held a core that the key
     * fit's thread, the third, needed */
    pthread_mutex_lock(&p->mu);
    while (__atomic_load_n(&p->busy, __ATOMIC_ACQUIRE))
        pthread_cond_wait(&p->done, &p->mu);
    pthread_mutex_unlock(&p->mu);
    out->first = p->first;
    out->nrow = p->nrow;
    out->end = p->end;
    out->stopped = p->stopped;
}
