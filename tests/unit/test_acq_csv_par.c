/* test_acq_csv_par.c - the CSV reader on two threads (acq_csv_par.h) gives what it gives
 * on one: the same open status and message, the same blocks (first sample, sequence,
 * t0, every value bit for bit) and the same final status, line, column and message.
 *
 * The logs are seeded synthetic CSVs of 1.5 to 5 MB (several blocks, many cuts of the
 * buffer between the reader's and the worker's part): the three dialects (',' '.',
 * ';' ',' and tab '.'), CRLF line ends, a pandas index column, no fs_hz (the rate from
 * the time column), no time column, a last line without '\n', and rows that are not
 * plain put at seeded rows, at block edges and (by a sweep of positions) at the cuts:
 * bad numbers, quoted fields, blanks, long numbers, empty lines, '#' lines, a missing
 * field and a time step off. Read from memory and through a pipe (unknown size: the
 * block grows). The expected values are the one-thread reader's, itself tested against
 * strtod in test_acq_csv.c and test_acq_csv_fast.c; the two-thread reader must also
 * have parsed rows on its worker (acq_csv_rows_threaded) where the log is plain. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "acq_csv.h"
#include "acq_csv_par.h"
#include "test_sanitized.h"

enum fault { F_NONE, F_BADNUM, F_QUOTED, F_BLANK, F_LONGNUM, F_EMPTY, F_COMMENT, F_FEW,
             F_STEP, F_NFAULT };

typedef struct spec {
    char sep, dec;
    int crlf, index, fs_meta, time_col, no_last_nl;
    size_t nchan;             /* data channels besides the time */
    size_t nrow;
    enum fault fault;
    size_t at[8];             /* rows of the faults (0-based data rows) */
    size_t nat;
    size_t cut_min;           /* bytes worth a cut (0: the reader's own) */
} spec;

typedef struct text {
    char *s;
    size_t n, cap;
} text;

static void put(text *t, const char *fmt, ...)
{
    va_list ap;
    for (;;) {
        va_start(ap, fmt);
        int k = vsnprintf(t->s + t->n, t->cap - t->n, fmt, ap);
        va_end(ap);
        assert_true(k >= 0);
        if ((size_t)k < t->cap - t->n) {
            t->n += (size_t)k;
            return;
        }
        t->cap = 2 * t->cap + (size_t)k + 64;
        t->s = realloc(t->s, t->cap);
        assert_non_null(t->s);
    }
}

static uint64_t rnd(uint64_t *x)
{
    *x ^= *x << 13;
    *x ^= *x >> 7;
    *x ^= *x << 17;
    return *x;
}

static int is_fault_row(const spec *sp, size_t i)
{
    for (size_t k = 0; k < sp->nat; k++)
        if (sp->at[k] == i)
            return 1;
    return 0;
}

static void ch(text *t, char c)
{
    if (t->n + 1 >= t->cap) {
        t->cap = 2 * t->cap + 4096;
        t->s = realloc(t->s, t->cap);
        assert_non_null(t->s);
    }
    t->s[t->n++] = c;
}

/* v's decimal digits, at least w of them (leading zeros). */
static void digits(text *t, unsigned long long v, int w)
{
    char b[24];
    int n = 0;
    do {
        b[n++] = (char)('0' + v % 10);
        v /= 10;
    } while (v || n < w);
    while (n > 0)
        ch(t, b[--n]);
}

/* A number with its decimal separator: an integer part below 100, 0 to 5 decimals (12
 * for a long number, which the worker's row parser takes its slower way), some
 * negative. */
static void num(text *t, const spec *sp, uint64_t *x, int long_num)
{
    uint64_t r = rnd(x);
    int nd = long_num ? 12 : (int)(r % 6);
    if ((r >> 8) & 1)
        ch(t, '-');
    digits(t, (r >> 9) % 100, 1);
    if (nd) {
        ch(t, sp->dec);
        static const unsigned long long p10[13] = { 1, 10, 100, 1000, 10000, 100000,
            1000000, 10000000, 100000000, 1000000000, 10000000000, 100000000000,
            1000000000000 };
        digits(t, (r >> 16) % p10[nd], nd);
    }
}

static void row(text *t, const spec *sp, size_t i, uint64_t *x)
{
    const char *nl = sp->crlf ? "\r\n" : "\n";
    int f = is_fault_row(sp, i) ? (int)sp->fault : F_NONE;
    if (f == F_EMPTY || f == F_COMMENT)
        put(t, f == F_EMPTY ? "%s" : "# a note%s", nl);
    if (sp->index) {
        digits(t, i, 1);
        ch(t, sp->sep);
    }
    if (sp->time_col) {   /* 1e-4 s units, 5 kHz; a step off: two samples later on */
        unsigned long long u = 2 * (i + (sp->fault == F_STEP && i >= sp->at[0] ? 2 : 0));
        digits(t, u / 10000, 1);
        ch(t, sp->dec);
        digits(t, u % 10000, 4);
        ch(t, sp->sep);
    }
    for (size_t k = 0; k < sp->nchan; k++) {
        if (f != F_NONE && f != F_LONGNUM && k <= 1)
            (void)rnd(x);   /* the same numbers after a fault as without it */
        if (k == 1 && f == F_BADNUM)
            put(t, "1%c2x", sp->dec);
        else if (k == 0 && f == F_QUOTED)
            put(t, "\"0%c5\"", sp->dec);
        else if (k == 0 && f == F_BLANK)
            put(t, " 0%c25", sp->dec);
        else
            num(t, sp, x, f == F_LONGNUM && k == sp->nchan - 1);
        if (k + 1 < sp->nchan && !(f == F_FEW && k + 2 == sp->nchan))
            ch(t, sp->sep);
        else if (k + 1 < sp->nchan)
            k++;   /* the last field missing */
    }
    if (!(sp->no_last_nl && i + 1 == sp->nrow))
        put(t, "%s", nl);
}

static text make_log(const spec *sp, uint64_t seed)
{
    text t = { NULL, 0, 0 };
    uint64_t x = seed | 1;
    if (sp->fs_meta)
        put(&t, "# fs_hz: 5000\n# note: synthetic, test_acq_csv_par.c\n");
    if (sp->index)
        put(&t, "%c", sp->sep);
    if (sp->time_col)
        put(&t, "t[s]%c", sp->sep);
    for (size_t k = 0; k < sp->nchan; k++)
        put(&t, "x%zu[mm]%c", k, k + 1 < sp->nchan ? sp->sep : '\n');
    for (size_t i = 0; i < sp->nrow; i++)
        row(&t, sp, i, &x);
    return t;
}

/* What a reader gave: every block's numbers and every status, in one record. */
typedef struct result {
    int open_rc, end_rc;
    amb_diag open_d, end_d;
    double *v;                /* values of all blocks, channel-major per block */
    size_t nv, cap;
    long long meta[4096][4];  /* per block: nsamp, first, seq, t0's bits */
    size_t nblk;
    long long threaded;
} result;

static void keep_block(result *r, const acq_block *b)
{
    assert_true(r->nblk < 4096);
    long long t0;
    memcpy(&t0, &b->t0, sizeof t0);
    long long *m = r->meta[r->nblk++];
    m[0] = (long long)b->nsamp;
    m[1] = b->first;
    m[2] = b->seq;
    m[3] = t0 ^ (long long)b->gap_before;
    size_t need = r->nv + b->nchan * b->nsamp;
    if (need > r->cap) {
        r->cap = 2 * need;
        r->v = realloc(r->v, r->cap * sizeof *r->v);
        assert_non_null(r->v);
    }
    for (size_t k = 0; k < b->nchan; k++) {
        memcpy(r->v + r->nv, b->x + k * b->stride, b->nsamp * sizeof *r->v);
        r->nv += b->nsamp;
    }
}

static void read_source(result *r, int rc, acq_source *s, const amb_diag *d)
{
    r->open_rc = rc;
    r->open_d = *d;
    if (rc != AMB_OK)
        return;
    acq_block b;
    acq_block_init(&b);
    amb_diag dd;
    while ((rc = acq_source_next(s, &b, &dd)) == AMB_OK)
        keep_block(r, &b);
    r->end_rc = rc;
    r->end_d = dd;
    r->threaded = acq_csv_rows_threaded(s);
    acq_block_release(&b);
    acq_source_close(s);
}

static void read_mem(result *r, const text *t, int threads, size_t cut_min)
{
    acq_input *in = NULL;
    acq_source *s = NULL;
    amb_diag d;
    amb_diag_init(&d, "mem.csv");
    int rc = acq_input_open_mem(t->s, t->n, &in);
    if (rc == AMB_OK)
        rc = acq_csv_open_input_threads(in, "mem.csv", threads, cut_min, &s, &d);
    read_source(r, rc, s, &d);
}

typedef struct feed {
    const char *path;
    const text *t;
} feed;

static void *writer(void *arg)
{
    const feed *f = arg;
    FILE *fp = fopen(f->path, "wb");
    if (fp) {
        fwrite(f->t->s, 1, f->t->n, fp);   /* a reader stopping early gives EPIPE: fine */
        fclose(fp);
    }
    return NULL;
}

/* The same through a named pipe: a size the reader does not know, short reads. */
static void read_pipe(result *r, const text *t, int threads)
{
    char path[64];
    snprintf(path, sizeof path, "/tmp/test_acq_csv_par.%ld.fifo", (long)getpid());
    unlink(path);
    assert_int_equal(mkfifo(path, 0600), 0);
    feed f = { path, t };
    pthread_t th;
    assert_int_equal(pthread_create(&th, NULL, writer, &f), 0);
    acq_input *in = NULL;
    amb_diag d;
    assert_int_equal(acq_input_open_file(path, &in, &d), AMB_OK);
    acq_source *s = NULL;
    int rc = acq_csv_open_input_threads(in, "pipe.csv", threads, 0, &s, &d);
    read_source(r, rc, s, &d);
    pthread_join(th, NULL);
    unlink(path);
}

static void same_diag(const amb_diag *a, const amb_diag *b)
{
    assert_int_equal(a->line, b->line);
    assert_int_equal(a->col, b->col);
    assert_int_equal(a->block, b->block);
    assert_string_equal(a->what, b->what);
}

static void same(const result *a, const result *b)
{
    assert_int_equal(a->open_rc, b->open_rc);
    same_diag(&a->open_d, &b->open_d);
    if (a->open_rc != AMB_OK)
        return;
    assert_int_equal(a->end_rc, b->end_rc);
    if (a->end_rc != AMB_EOF)
        same_diag(&a->end_d, &b->end_d);
    assert_int_equal(a->nblk, b->nblk);
    assert_memory_equal(a->meta, b->meta, a->nblk * sizeof a->meta[0]);
    assert_int_equal(a->nv, b->nv);
    assert_memory_equal(a->v, b->v, a->nv * sizeof *a->v);
}

/* One log on 1 and 2 threads; returns the rows the worker parsed. */
static long long check_log(const spec *sp, uint64_t seed, int pipe_too)
{
    text t = make_log(sp, seed);
    result *r1 = calloc(1, sizeof *r1), *r2 = calloc(1, sizeof *r2);
    assert_true(r1 && r2);
    read_mem(r1, &t, 1, 0);
    read_mem(r2, &t, 2, sp->cut_min);
    same(r1, r2);
    assert_true(r1->open_rc != AMB_OK || r1->threaded == 0);
    long long threaded = r2->threaded;
    if (pipe_too) {
        result *r3 = calloc(1, sizeof *r3);
        assert_non_null(r3);
        read_pipe(r3, &t, 2);
        r3->open_d.file[0] = r1->open_d.file[0] = '\0';   /* the names differ */
        r3->end_d.file[0] = r1->end_d.file[0] = '\0';
        same(r1, r3);
        free(r3->v);
        free(r3);
    }
    free(r1->v);
    free(r2->v);
    free(r1);
    free(r2);
    free(t.s);
    return threaded;
}

static const spec plain = { ',', '.', 0, 0, 1, 1, 0, 2, 150000, F_NONE, { 0 }, 0, 0 };

/* Plain logs of each dialect, CRLF, no time column, no fs_hz, 8 channels (the AVX2
 * lanes), a last line without '\n': the same, and the worker took rows. */
static void test_plain_dialects(void **state)
{
    (void)state;
    spec v[] = { plain, plain, plain, plain, plain, plain, plain };
    for (size_t i = 0; AMB_TEST_SANITIZED && i < sizeof v / sizeof v[0]; i++)
        v[i].nrow = 70000;   /* still two blocks */
    v[1].sep = ';', v[1].dec = ',';
    v[2].sep = '\t', v[2].crlf = 1;
    v[3].time_col = 0, v[3].nchan = 3;
    v[4].fs_meta = 0, v[4].no_last_nl = 1;
    v[5].nchan = 8, v[5].nrow = 70000;
    v[6].nrow = AMB_TEST_SANITIZED ? 40000 : 250000, v[6].crlf = 1;
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        assert_true(check_log(&v[i], 11 + i, i == 0 || i == 6) > 0);
}

/* A pandas index column: never plain (the worker is not asked), the same rows. */
static void test_index_column(void **state)
{
    (void)state;
    spec sp = plain;
    sp.index = 1;
    sp.nrow = 40000;
    assert_int_equal(check_log(&sp, 5, 0), 0);
}

/* Each kind of row that is not plain at seeded rows, at block edges (65536 rows a
 * block here) and at a sweep of rows that crosses the cuts between the reader's and
 * the worker's part: the same blocks, rows before an error delivered, the same error. */
static void test_faults(void **state)
{
    (void)state;
    uint64_t x = 12345;
    const size_t sweep = AMB_TEST_SANITIZED ? 1 : 4;
    for (int f = F_BADNUM; f < F_NFAULT; f++)
        for (size_t j = 0; j < sweep + 4; j++) {
            spec sp = plain;
            sp.fault = (enum fault)f;
            sp.nrow = AMB_TEST_SANITIZED ? 70000 : 140000;   /* two blocks, or three */
            sp.nat = 1;
            if (j < 4) {   /* the block's edge, the first rows */
                static const size_t edge[4] = { 65535, 65536, 1, 131071 };
                sp.at[0] = edge[j];
            } else {       /* seeded rows all over, and a few more after the first */
                sp.at[0] = (size_t)(rnd(&x) % sp.nrow);
                sp.nat = f == F_STEP || f == F_EMPTY || f == F_BLANK || f == F_LONGNUM ? 3 : 1;
                for (size_t k = 1; k < sp.nat; k++)
                    sp.at[k] = sp.at[0] + 1 + (size_t)(rnd(&x) % 30000);
            }
            if (f == F_STEP)
                sp.nat = 1;   /* a time step off ends the log at it */
            sp.dec = j % 3 == 2 ? ',' : '.';
            sp.sep = sp.dec == ',' ? ';' : ',';
            check_log(&sp, 100 + j, j == 5);
        }
}

/* The first cut, found from the text as acq_csv.c makes it: the first buffer holds
 * ACQ_CSV_BUF_BYTES from the file's start (or all of a shorter file), the reader's part is ACQ_CSV_PAR_SHARE of it
 * from the first data row, up to a row end; the worker's first row follows. A blank
 * before a number there (a row the reader takes, the worker not) stops the worker at
 * once and sends the log through one thread: no worker rows; the same row one or two
 * rows before or after the cut leaves the worker its rows. Each way the same blocks, and
 * with a bad number at those rows the same error. */
static void test_fault_at_cuts(void **state)
{
    (void)state;
    spec sp = plain;
    sp.nrow = 75000;
    text t = make_log(&sp, 7);
    const char *data = strstr(t.s, "t[s]");
    assert_non_null(data);
    data = strchr(data, '\n') + 1;
    size_t d0 = (size_t)(data - t.s);
    size_t len = t.n < ACQ_CSV_BUF_BYTES ? t.n : ACQ_CSV_BUF_BYTES;   /* the first read */
    const char *cut = t.s + d0 + (size_t)((double)(len - d0) * ACQ_CSV_PAR_SHARE);
    const char *mid = strchr(cut, '\n') + 1;
    size_t r0 = 0;
    for (const char *p = data; p < mid; p++)
        r0 += *p == '\n';
    free(t.s);
    for (int d = -2; d <= 2; d++) {
        sp.at[0] = r0 + (size_t)(ptrdiff_t)d;
        sp.nat = 1;
        sp.fault = F_BLANK;
        long long threaded = check_log(&sp, 7, 0);
        if (d == 0)
            assert_int_equal(threaded, 0);
        else
            assert_true(threaded > 0);
        sp.fault = F_BADNUM;
        check_log(&sp, 7, 0);
    }
}

/* A short log cut once (its whole text is in the buffer; a cut wherever 64 bytes are
 * left): each kind of fault at every row of it, so at the reader's rows, at the cut
 * (the worker's first row and the reader's last) and at the worker's rows. */
static void test_fault_every_row(void **state)
{
    (void)state;
    for (int f = F_BADNUM; f < F_NFAULT; f++)
        for (size_t r = 0; r < 300; r += AMB_TEST_SANITIZED ? 7 : 1) {
            spec sp = plain;
            sp.nrow = 300;
            sp.fault = (enum fault)f;
            sp.at[0] = r;
            sp.nat = 1;
            sp.cut_min = 64;
            sp.fs_meta = f % 2;
            check_log(&sp, 21, 0);
        }
    spec sp = plain;
    sp.nrow = 300;
    sp.cut_min = 64;
    assert_true(check_log(&sp, 21, 0) > 0);
}

/* The worker alone: the rows it takes equal acq_csv_fast_row's, after as many rows as
 * the reader's part has lines, each row's end, and where it stops (a row not plain or
 * a time step off: stopped; the text's end or the block's: not). */
static void test_worker(void **state)
{
    (void)state;
    static const char txt[] = "9,9\n\n0.5,1\n0.25,2\n-1,3\n0.125,4\n"
                              "1,x\n0,0\n"
                              "\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n"
                              "\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n\n"
                              "\n\n\n\n\n\n\n\n\n\n\n";
    static const double one[2] = { 1, 1 };
    const acq_csv_row row = { "w.csv", ',', '.', 2, NULL, 2, one, NULL, 1 };
    acq_csv_par *p = NULL;
    assert_int_equal(acq_csv_par_create(&p), AMB_OK);
    const char *s = txt + 5, *end4 = strstr(txt, "1,x");   /* two lines before s */
    double x[2 * 16];
    acq_csv_par_job job = { &row, txt, s, end4, x, 16, 3, 13, 1, 0.5, 1.5 };
    acq_csv_par_rows w;
    assert_int_equal(acq_csv_par_start(p, &job), AMB_OK);
    acq_csv_par_wait(p, &w);
    assert_int_equal(w.first, 5);
    assert_int_equal(w.nrow, 4);
    assert_int_equal(w.stopped, 0);
    assert_true(x[5] == 0.5 && x[8] == 0.125 && x[16 + 7] == 3);
    assert_int_equal(w.end[0], 6);
    assert_int_equal(w.end[3], (unsigned)(end4 - s));
    job.lim = strstr(txt, "0,0\n") + 4;
    assert_int_equal(acq_csv_par_start(p, &job), AMB_OK);
    acq_csv_par_wait(p, &w);
    assert_int_equal(w.nrow, 4);
    assert_int_equal(w.stopped, 1);   /* "1,x" is no plain row */
    job.max_rows = 4;                 /* room for two after the reader's two lines */
    assert_int_equal(acq_csv_par_start(p, &job), AMB_OK);
    acq_csv_par_wait(p, &w);
    assert_int_equal(w.nrow, 2);
    assert_int_equal(w.stopped, 0);
    job.max_rows = 13;
    job.dt_lo = 0.2, job.dt_hi = 0.3;   /* steps of 1 s are off: the second row stops */
    assert_int_equal(acq_csv_par_start(p, &job), AMB_OK);
    acq_csv_par_wait(p, &w);
    assert_int_equal(w.nrow, 1);
    assert_int_equal(w.stopped, 1);
    acq_csv_par_free(p);
}

/* Every allocation may fail, the worker's scratch too: AMB_ENOMEM, or the same rows (a
 * worker without scratch leaves the rows to the reader's thread). */
static void test_alloc_failures(void **state)
{
    (void)state;
    spec sp = plain;
    sp.nrow = 20000;
    text t = make_log(&sp, 3);
    result *want = calloc(1, sizeof *want);
    assert_non_null(want);
    read_mem(want, &t, 1, 0);
    int ok = 0;
    for (long k = 0; k < 100 && !ok; k++) {
        result *r = calloc(1, sizeof *r);
        assert_non_null(r);
        amb_alloc_fail_after(k);
        read_mem(r, &t, 2, 0);
        amb_alloc_fail_after(-1);
        if (r->open_rc == AMB_ENOMEM || r->end_rc == AMB_ENOMEM)
            ;
        else {
            same(want, r);
            ok = r->threaded > 0;
        }
        free(r->v);
        free(r);
    }
    assert_true(ok);
    free(want->v);
    free(want);
    free(t.s);
}

int main(void)
{
    signal(SIGPIPE, SIG_IGN);   /* the pipe's writer when the reader stops at an error */
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_worker),
        cmocka_unit_test(test_plain_dialects),
        cmocka_unit_test(test_index_column),
        cmocka_unit_test(test_faults),
        cmocka_unit_test(test_fault_at_cuts),
        cmocka_unit_test(test_fault_every_row),
        cmocka_unit_test(test_alloc_failures),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
