/* acq_csv.c - the CSV rig-log reader: metadata, header, rows of numbers, in blocks.
 *
 * The input goes through one buffer of BUF_BYTES (+ a sentinel and ACQ_CSV_PAD bytes the
 * row scanner and the number parser may read past the data); a line takes at most
 * LINE_BYTES of it.
 * Rows are parsed in place (no copies, no strtod on the fast path) straight into the
 * block, channel-major, already multiplied by each channel's factor to SI: plain rows
 * by acq_csv_fast_row (separators and line end found 64 bytes at a time), the others,
 * and every row with an error, line by line by acq_csv_row_parse.
 */
#include "acq_csv.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "acq_csv_fast.h"
#include "acq_csv_head.h"
#include "acq_csv_par.h"
#include "acq_csv_row.h"
#include "acq_meta.h"
#include "acq_num.h"
#include "acq_writer.h"

#define BUF_BYTES ACQ_CSV_BUF_BYTES
#define LINE_BYTES ACQ_CSV_LINE_BYTES

typedef struct csv {
    acq_info info;
    acq_channel *chan;         /* ncol */
    acq_meta_list meta;
    char name[256];            /* file name for messages */
    acq_input *in;
    char *buf;                 /* bufcap bytes; bytes [pos, len) not yet parsed */
    size_t pos, len, bufcap;   /* bufcap: BUF_BYTES, or less for a smaller input */
    int eof;                   /* the input has no more bytes beyond len */
    long line;                 /* number of the last line taken */
    char sep;
    char dec;                  /* decimal separator: '.', or ',' when sep is ';' */
    size_t ncol;               /* channels: fields less the skipped ones */
    size_t nfield;             /* fields per row; 0: ncol (none skipped) */
    unsigned char *skip;       /* nfield flags (amb_alloc'd), nonzero: a field that is not
                                  a channel (a leading pandas index); NULL: none */
    double *to_si;             /* ncol */
    long *hcol;                /* ncol: column of each header cell */
    int tcol;                  /* time column, -1 if none */
    int index_col;             /* 1: column 1 is an index (pandas), not delivered */
    char assumed[96];          /* what the reader assumed (acq_info.assumed) */
    double prev_t;             /* s, time of the last row delivered or parsed */
    int have_prev;
    double dt_lo, dt_hi;       /* s, allowed time step (0, 0: not known yet) */
    long long nrow;            /* rows parsed so far */
    size_t blk;                /* rows per block */
    long long seq;             /* blocks delivered */
    acq_block first;           /* the block read by open, handed out first */
    int have_first;
    long *first_lines;         /* line of each row of the first block (open only) */
    size_t first_cap;          /* entries of first_lines */
    size_t rows_hint;          /* rows of the last block: the next one's first capacity */
    int err_rc;                /* deferred error, returned once the good rows are out */
    amb_diag err;
    int threads;               /* 2: rows parsed on a worker too (acq_csv_par.h), 1: not */
    size_t cut_min;            /* bytes left in the buffer worth a cut, at least */
    acq_csv_par *par;          /* the worker, made at its first job; NULL: none yet */
    long long data_at;         /* byte offset of the first data row's line */
    long long par_taken;       /* rows the worker parsed that were taken */
} csv;

static int is_blank(char ch, char sep)
{
    return ch == ' ' || (ch == '\t' && sep != '\t');
}

/* Take the next line: [*ls, *le) without its '\n' and a trailing '\r'. AMB_OK, AMB_EOF
 * (no more lines), AMB_EIO, or AMB_EINPUT (line too long; d filled). */
static int next_line(csv *c, const char **ls, const char **le, amb_diag *d)
{
    for (;;) {
        char *p = c->buf + c->pos;
        size_t avail = c->len - c->pos;
        char *nl = avail ? memchr(p, '\n', avail < LINE_BYTES ? avail : LINE_BYTES) : NULL;
        if (nl || (c->eof && avail && avail < LINE_BYTES)) {
            char *e = nl ? nl : p + avail;
            c->pos = nl ? (size_t)(nl + 1 - c->buf) : c->len;
            if (e > p && e[-1] == '\r')
                e--;
            *ls = p;
            *le = e;
            c->line++;
            return AMB_OK;
        }
        if (avail >= LINE_BYTES)
            return acq_diag_put(d, c->name, c->line + 1, 0, -1,
                                "line longer than %u bytes; expected one row per line",
                                LINE_BYTES);
        if (c->eof)
            return AMB_EOF;
        if (c->pos > 0) {
            memmove(c->buf, p, avail);
            c->len = avail;
            c->pos = 0;
        }
        if (c->len == c->bufcap && c->bufcap < BUF_BYTES) {   /* the input grew */
            char *nb = amb_realloc(c->buf, BUF_BYTES + 1 + ACQ_CSV_PAD, 1);
            if (!nb)
                return AMB_ENOMEM;
            c->buf = nb;
            c->bufcap = BUF_BYTES;
        }
        size_t got;
        if (acq_input_read(c->in, c->buf + c->len, c->bufcap - c->len, &got) != AMB_OK) {
            acq_diag_put(d, c->name, c->line + 1, 0, -1, "read error: %s", strerror(errno));
            return AMB_EIO;
        }
        if (got == 0)
            c->eof = 1;
        c->len += got;
        /* a sentinel: the last line ends in a non-number byte; then the row parser's pad */
        memset(c->buf + c->len, '\n', 1 + ACQ_CSV_PAD);
    }
}

static size_t count_fields(const char *ls, const char *le, char sep)
{
    return acq_csv_row_nfields(ls, le, sep);
}

/* Check the time t (s) of the row on line `line` against the previous one. */
static int check_time(csv *c, const acq_csv_row *row, double t, const char *ls, const char *le,
                      long line, amb_diag *d)
{
    if (!(fabs(t) <= ACQ_TIME_MAX))
        return acq_diag_put(d, c->name, line, ls ? acq_csv_row_col(row, ls, le, (size_t)c->tcol) : 0,
                            -1, "time %g s; expected |t| <= 1e12 s", t);
    if (c->have_prev) {
        double dt = t - c->prev_t;
        int back = !(dt > 0), off = c->dt_hi > 0 && (dt < c->dt_lo || dt > c->dt_hi);
        long col = (back || off) && ls ? acq_csv_row_col(row, ls, le, (size_t)c->tcol) : 0;
        if (back)
            return acq_diag_put(d, c->name, line, col, -1,
                                "time %.9g s %s the previous sample's %.9g s; expected "
                                "increasing time", t, dt == 0 ? "repeats" : "is before", c->prev_t);
        if (off)
            return acq_diag_put(d, c->name, line, col, -1,
                                "time step %.9g s from %.9g s; expected 1/fs = %.9g s "
                                "(within 50%%): samples missing or the time column is not uniform",
                                dt, c->prev_t, 2.0 * c->dt_lo);
    }
    c->prev_t = t;
    c->have_prev = 1;
    return AMB_OK;
}

/* The time of row n of b, parsed by the fast path, passes check_time (which then takes
 * it as the latest)? 0: check_time on the same row will say why not. */
static inline __attribute__((always_inline)) int time_ok(csv *c, const double *x,
                                                         size_t stride, size_t n)
{
    if (c->tcol < 0)
        return 1;
    double t = x[(size_t)c->tcol * stride + n];
    if (!c->have_prev || !acq_csv_par_step_ok(t, c->prev_t, c->dt_lo, c->dt_hi))
        return 0;
    c->prev_t = t;
    return 1;
}

/* Fill b with up to c->blk rows. AMB_OK (b->nsamp >= 1), AMB_EOF (no rows left), or an
 * error. An error after some rows is kept for the next call and the rows are returned. */
/* Double the block's room per channel (keeping its n rows), up to c->blk; the first
 * block of a log starts small so that short logs cost little memory. */
static int grow_block(csv *c, acq_block *b, size_t n)
{
    size_t ns = 2 * b->stride < c->blk ? 2 * b->stride : c->blk;
    double *x = amb_alloc(c->ncol * ns, sizeof *x);
    if (!x)
        return AMB_ENOMEM;
    for (size_t k = 0; k < c->ncol; k++)
        memcpy(x + k * ns, b->x + k * b->stride, n * sizeof *x);
    if (c->first_lines) {
        long *fl = amb_realloc(c->first_lines, ns, sizeof *fl);
        if (!fl) {
            amb_free(x);
            return AMB_ENOMEM;
        }
        c->first_lines = fl;
        c->first_cap = ns;
    }
    amb_free(b->x);
    b->x = x;
    b->cap = c->ncol * ns;
    b->stride = ns;
    return AMB_OK;
}

/* Rows the input can still hold at most (a row of nfield fields takes at least 2 bytes
 * a field), or (size_t)-1 when its size is not known (a pipe). */
static size_t rows_left(const csv *c)
{
    long long size = acq_input_size(c->in);
    if (size < 0)
        return (size_t)-1;
    long long bytes = size - acq_input_offset(c->in) + (long long)(c->len - c->pos);
    size_t nf = c->nfield ? c->nfield : c->ncol;
    return bytes < 0 ? 1 : (size_t)(bytes / (long long)(2 * nf)) + 1;
}

/* The line at c->pos, which is no plain row (or its time step is off), as row n of b,
 * line by line with messages: AMB_OK (*taken 1, or 0 for an empty line), AMB_EOF (no
 * lines left) or an error (d filled). */
static int slow_row(csv *c, acq_block *b, size_t n, const acq_csv_row *row, int *taken,
                    amb_diag *d)
{
    const char *ls, *le;
    int rc = next_line(c, &ls, &le, d);
    *taken = 0;
    if (rc != AMB_OK)
        return rc;
    if (ls == le)
        return AMB_OK;   /* an empty line (a trailing one, mostly) holds no sample */
    if (*ls == '#')
        return acq_diag_put(d, c->name, c->line, 1, -1,
                            "'#' line after the header; expected metadata lines only "
                            "before the header row");
    rc = acq_csv_row_parse(row, c->line, ls, le, b->x + n, b->stride, d);
    if (rc != AMB_OK)
        return rc;
    if (c->tcol >= 0) {
        rc = check_time(c, row, b->x[(size_t)c->tcol * b->stride + n], ls, le, c->line, d);
        if (rc != AMB_OK)
            return rc;
    }
    *taken = 1;
    return AMB_OK;
}

/* The line at c->pos as row *n of b: AMB_OK (the row taken, *n counts it, or an empty
 * line passed over), AMB_EOF (no lines left) or an error (d filled). */
static inline __attribute__((always_inline)) int one_row(csv *c, acq_block *b, size_t *n,
                                                         const acq_csv_row *row, amb_diag *d)
{
    const char *next;
    int rc;
    if (*n == b->stride && (rc = grow_block(c, b, *n)) != AMB_OK)
        return rc;
    if (c->pos < c->len
        && acq_csv_fast_row(row, c->buf + c->pos, c->buf + c->len, b->x + *n, b->stride, &next)
        && (size_t)(next - (c->buf + c->pos)) <= LINE_BYTES
        && time_ok(c, b->x, b->stride, *n)) {   /* a plain row, its time step as expected */
        c->pos = (size_t)(next - c->buf);
        c->line++;
    } else {   /* any other row: line by line, with messages */
        int taken;
        if ((rc = slow_row(c, b, *n, row, &taken, d)) != AMB_OK || !taken)
            return rc;
    }
    if (c->first_lines)
        c->first_lines[*n] = c->line;
    (*n)++;
    return AMB_OK;
}

/* With a second thread: where to cut the buffer's text, if it is worth it. The part
 * from c->pos to *mid (a row start) is the reader's, the rest the worker's, both about
 * as large, together about what the block still needs (rows at the average row length
 * so far) or the buffer's data. 0: parse on, one row. */
static int par_cut(const csv *c, size_t n, size_t *mid)
{
    if (c->threads < 2 || c->skip || c->len - c->pos < c->cut_min)
        return 0;
    size_t avail = c->len - c->pos;
    long long rows = c->nrow + (long long)n;
    long long at = acq_input_offset(c->in) - (long long)avail - c->data_at;
    if (rows >= 1000 && at > 0) {   /* the bytes the block's rows still take, and 3 % */
        double need = (double)(c->blk - n) * ((double)at / (double)rows) * 1.03 + 4096;
        if (need < (double)avail)
            avail = (size_t)need;
    }
    if (avail < c->cut_min)
        return 0;
    const char *cut = c->buf + c->pos + (size_t)((double)avail * ACQ_CSV_PAR_SHARE);
    const char *nl = memchr(cut, '\n', (size_t)(c->buf + c->pos + avail - cut));
    if (!nl)
        return 0;
    *mid = (size_t)(nl + 1 - c->buf);
    return 1;
}

/* The worker's rows after the reader's *n (its first row's time step checked now; they
 * move down if the reader's part had lines that are no rows). A row the worker stopped
 * at, or a time step off at the cut, sends the rest of the log through one thread. */
static void par_take(csv *c, acq_block *b, size_t *n, const acq_csv_par_rows *w, size_t mid)
{
    size_t k = w->nrow;
    if (k == 0 || !time_ok(c, b->x, b->stride, w->first)) {
        c->threads = 1;
        return;
    }
    if (c->tcol >= 0)
        c->prev_t = b->x[(size_t)c->tcol * b->stride + w->first + k - 1];
    for (size_t ch = 0; w->first != *n && ch < c->ncol; ch++)
        memmove(b->x + ch * b->stride + *n, b->x + ch * b->stride + w->first,
                k * sizeof *b->x);
    for (size_t i = 0; c->first_lines && i < k; i++)
        c->first_lines[*n + i] = c->line + 1 + (long)i;
    c->line += (long)k;
    c->par_taken += (long long)k;
    c->pos = mid + w->end[k - 1];
    *n += k;
    if (w->stopped)
        c->threads = 1;
}

/* Rows from c->pos on two threads: the worker's from mid while this one parses those
 * before mid (one_row), then the worker's taken after them. The block has all its room
 * first (the worker writes into it). */
static int par_rows(csv *c, acq_block *b, size_t *n, const acq_csv_row *row, size_t mid,
                    amb_diag *d)
{
    int rc;
    while (b->stride < c->blk)
        if ((rc = grow_block(c, b, *n)) != AMB_OK)
            return rc;
    const acq_csv_par_job job = { row, c->buf + c->pos, c->buf + mid, c->buf + c->len, b->x,
                                  b->stride, *n, c->blk - *n, c->tcol, c->dt_lo, c->dt_hi };
    if ((!c->par && acq_csv_par_create(&c->par) != AMB_OK)
        || acq_csv_par_start(c->par, &job) != AMB_OK) {
        c->threads = 1;   /* no memory or no thread for it: one thread, the same rows */
        return AMB_OK;
    }
    rc = AMB_OK;
    while (rc == AMB_OK && *n < c->blk && c->pos < mid)
        rc = one_row(c, b, n, row, d);   /* a '\n' before mid: no refill meanwhile */
    acq_csv_par_rows w;
    acq_csv_par_wait(c->par, &w);
    if (rc == AMB_OK && c->pos == mid && *n < c->blk)
        par_take(c, b, n, &w, mid);
    return rc;
}

static int fill_block(csv *c, acq_block *b, amb_diag *d)
{
    size_t start = c->rows_hint < 256 ? 256 : c->rows_hint, most = rows_left(c);
    if (b->cap >= c->ncol * c->blk)
        start = c->blk;   /* the room is there anyway */
    else if (most != (size_t)-1)
        start = most;     /* a file: room for all its rows (no growing, no copies) */
    int rc = acq_block_reserve(b, c->ncol, start < c->blk ? start : c->blk);
    if (rc != AMB_OK)
        return rc;
    if (c->first_lines && c->first_cap < b->stride) {
        long *fl = amb_realloc(c->first_lines, b->stride, sizeof *fl);
        if (!fl)
            return AMB_ENOMEM;
        c->first_lines = fl;
        c->first_cap = b->stride;
    }
    b->first = c->nrow;
    b->seq = c->seq;
    b->gap_before = 0;
    const acq_csv_row row = { c->name, c->sep, c->dec ? c->dec : '.',
                              c->nfield ? c->nfield : c->ncol, c->skip, c->ncol, c->to_si,
                              c->chan, acq_csv_row_small_si(c->to_si, c->ncol) };
    size_t n = 0;
    while (n < c->blk) {
        size_t mid;
        rc = par_cut(c, n, &mid) ? par_rows(c, b, &n, &row, mid, d) : one_row(c, b, &n, &row, d);
        if (rc == AMB_EOF)
            break;
        if (rc != AMB_OK)
            goto fail;
    }
    c->rows_hint = n;
    b->nsamp = n;
    c->nrow += (long long)n;
    if (n == 0)
        return AMB_EOF;
    b->t0 = c->tcol >= 0 ? b->x[(size_t)c->tcol * b->stride]
                         : (c->info.fs_hz > 0 ? (double)b->first / c->info.fs_hz : 0.0);
    c->seq++;
    return AMB_OK;
fail:
    if (n == 0)
        return rc;
    c->err_rc = rc;
    if (d)
        c->err = *d;
    b->nsamp = n;
    c->nrow += (long long)n;
    b->t0 = c->tcol >= 0 ? b->x[(size_t)c->tcol * b->stride]
                         : (c->info.fs_hz > 0 ? (double)b->first / c->info.fs_hz : 0.0);
    c->seq++;
    return AMB_OK;
}

static int csv_next(void *impl, acq_block *b, amb_diag *dd)
{
    csv *c = impl;
    amb_diag local, *d = dd ? dd : &local;
    if (c->have_first) {
        acq_block t = *b;
        *b = c->first;
        c->first = t;
        c->have_first = 0;
        return AMB_OK;
    }
    if (c->err_rc) {
        if (d)
            *d = c->err;
        return c->err_rc;
    }
    int rc = fill_block(c, b, d);
    if (rc < 0) {
        c->err_rc = rc;
        if (d)
            c->err = *d;
    }
    return rc;
}

static void csv_close(void *impl)
{
    csv *c = impl;
    if (!c)
        return;
    acq_csv_par_free(c->par);
    acq_input_close(c->in);
    acq_meta_release(&c->meta);
    acq_block_release(&c->first);
    amb_free(c->first_lines);
    amb_free(c->chan);
    amb_free(c->to_si);
    amb_free(c->hcol);
    amb_free(c->skip);
    amb_free(c->buf);
    amb_free(c);
}

static const acq_backend csv_backend = { "csv", csv_next, csv_close };

/* "# key: value" (ls points at '#'). Lines without ':' are comments. */
static int parse_meta(csv *c, const char *ls, const char *le, amb_diag *d)
{
    const char *k = ls + 1;
    while (k < le && (*k == ' ' || *k == '\t'))
        k++;
    const char *colon = memchr(k, ':', (size_t)(le - k));
    if (!colon)
        return AMB_OK;
    const char *ke = colon;
    while (ke > k && (ke[-1] == ' ' || ke[-1] == '\t'))
        ke--;
    const char *v = colon + 1, *ve = le;
    while (v < ve && (*v == ' ' || *v == '\t'))
        v++;
    while (ve > v && (ve[-1] == ' ' || ve[-1] == '\t'))
        ve--;
    char why[160];
    int rc = acq_meta_add(&c->meta, k, (size_t)(ke - k), v, (size_t)(ve - v), why, sizeof why);
    if (rc == AMB_EINPUT)
        return acq_diag_put(d, c->name, c->line, (long)(k - ls) + 1, -1, "%s", why);
    if (rc != AMB_OK)
        return rc;
    if ((size_t)(ke - k) == 5 && memcmp(k, "fs_hz", 5) == 0) {
        double fs;
        const char *q;
        if (acq_num_parse(v, ve, &fs, &q) != ACQ_NUM_OK || q != ve || !(fs >= ACQ_FS_MIN)
            || !(fs <= ACQ_FS_MAX))
            return acq_diag_put(d, c->name, c->line, (long)(v - ls) + 1, -1,
                                "fs_hz '%.*s'; expected a sample rate in Hz, 1e-6 to 1e9",
                                (int)((ve - v) > 40 ? 40 : (ve - v)), v);
        c->info.fs_hz = fs;
    }
    return AMB_OK;
}

/* One header cell [s, e) (blanks and quotes off) into column i. */
static int header_cell(csv *c, size_t i, const char *ls, const char *s, const char *e,
                       amb_diag *d)
{
    long col = (long)(s - ls) + 1;
    const char *ne, *us, *ue;
    char open = acq_csv_head_unit(s, e, &ne, &us, &ue);
    while (ne > s && (ne[-1] == ' ' || ne[-1] == '\t'))
        ne--;
    char nm[ACQ_NAME_MAX], un[ACQ_UNIT_MAX];
    if (acq_csv_head_is_index(i, s, ne, us, ue)) {
        c->index_col = 1;
        snprintf(nm, sizeof nm, "%s", "index");
    } else {
        if (ne == s)
            return acq_diag_put(d, c->name, c->line, col, -1,
                                "column %zu has no name; expected name[unit]", i + 1);
        if ((size_t)(ne - s) >= ACQ_NAME_MAX)
            return acq_diag_put(d, c->name, c->line, col, -1,
                                "column name of %zu bytes; expected at most %d",
                                (size_t)(ne - s), ACQ_NAME_MAX - 1);
        for (const char *q = s; q < ne; q++)
            if (*q == '[' || *q == '(')
                return acq_diag_put(d, c->name, c->line, (long)(q - ls) + 1, -1,
                                    "unit of column %zu is not closed; expected name[unit] "
                                    "or name (unit) and nothing after the bracket", i + 1);
        for (const char *q = s; q < ne; q++)
            if ((unsigned char)*q < 0x20 || *q == 0x7f || *q == '"' || *q == ']')
                return acq_diag_put(d, c->name, c->line, (long)(q - ls) + 1, -1,
                                    "control character, quote or bracket in column name %zu; "
                                    "expected name[unit], name (unit), name/unit or name in "
                                    "unit", i + 1);
        memcpy(nm, s, (size_t)(ne - s));
        nm[ne - s] = '\0';
    }
    while (us < ue && *us == ' ')
        us++;
    while (ue > us && ue[-1] == ' ')
        ue--;
    size_t ul = (size_t)(ue - us);
    if (ul < ACQ_UNIT_MAX) {
        memcpy(un, us, ul);
        un[ul] = '\0';
    }
    if (ul >= ACQ_UNIT_MAX || acq_channel_set(&c->chan[i], nm, un) != AMB_OK)
        return acq_diag_put(d, c->name, c->line, (long)(us - ls) + 1, -1,
                            "unknown unit '%c%.*s%c' of column '%s'; expected %s",
                            open ? open : '\'', (int)(ul > 16 ? 16 : ul), us,
                            open == '[' ? ']' : open ? ')' : '\'', nm,
                            acq_channel_known_units());
    c->hcol[i] = col;
    for (size_t j = 0; j < i; j++)
        if (strcmp(c->chan[j].name, nm) == 0)
            return acq_diag_put(d, c->name, c->line, col, -1,
                                "column name '%s' given twice (columns %zu and %zu); "
                                "expected distinct names", nm, j + 1, i + 1);
    if (c->tcol < 0 && c->chan[i].quantity == ACQ_Q_TIME)
        c->tcol = (int)i;
    c->to_si[i] = c->chan[i].to_si;
    return AMB_OK;
}

static int parse_header(csv *c, const char *ls, const char *le, amb_diag *d)
{
    c->sep = acq_csv_head_sep(ls, le);
    size_t ncol = count_fields(ls, le, c->sep);
    if (ncol > ACQ_CHAN_MAX)
        return acq_diag_put(d, c->name, c->line, 1, -1,
                            "%zu columns; expected at most %d", ncol, ACQ_CHAN_MAX);
    {
        double v;
        const char *q, *p = ls;
        while (p < le && is_blank(*p, c->sep))
            p++;
        if (acq_num_parse(p, le, &v, &q) == ACQ_NUM_OK)
            return acq_diag_put(d, c->name, c->line, (long)(p - ls) + 1, -1,
                                "a number where the header row should be; expected column "
                                "names like t[s],xA[mm] (and '# fs_hz: ...' above them)");
    }
    c->chan = amb_calloc(ncol, sizeof *c->chan);
    c->to_si = amb_calloc(ncol, sizeof *c->to_si);
    c->hcol = amb_calloc(ncol, sizeof *c->hcol);
    if (!c->chan || !c->to_si || !c->hcol)
        return AMB_ENOMEM;
    c->ncol = ncol;
    c->tcol = -1;
    const char *p = ls;
    for (size_t i = 0; i < ncol; i++) {
        const char *fe = p;
        int depth = 0;
        while (fe < le && (*fe != c->sep || depth)) {
            depth += *fe == '[' || *fe == '(';
            depth -= (*fe == ']' || *fe == ')') && depth > 0;
            fe++;
        }
        const char *s = p, *e = fe;
        while (s < e && (*s == ' ' || *s == '\t'))
            s++;
        while (e > s && (e[-1] == ' ' || e[-1] == '\t'))
            e--;
        if (e - s >= 2 && *s == '"' && e[-1] == '"') {
            s++;
            e--;
        }
        int rc = header_cell(c, i, ls, s, e, d);
        if (rc != AMB_OK)
            return rc;
        p = fe < le ? fe + 1 : fe;
    }
    if (c->index_col) {   /* a pandas index: field 1 is passed over, not a channel */
        if (ncol < 2)
            return acq_diag_put(d, c->name, c->line, 1, -1, "only an index column; expected "
                                "columns of data after it");
        if (!(c->skip = amb_calloc(ncol, 1)))
            return AMB_ENOMEM;
        c->skip[0] = 1;
        c->nfield = ncol;
        c->ncol = ncol - 1;
        memmove(c->chan, c->chan + 1, c->ncol * sizeof *c->chan);
        memmove(c->to_si, c->to_si + 1, c->ncol * sizeof *c->to_si);
        memmove(c->hcol, c->hcol + 1, c->ncol * sizeof *c->hcol);
        if (c->tcol >= 0)
            c->tcol--;
    }
    if (c->tcol < 0)   /* an unlabelled "t" or "time" column is the time in s */
        for (size_t i = 0; i < c->ncol; i++)
            if (c->chan[i].quantity == ACQ_Q_NONE && (strcasecmp(c->chan[i].name, "t") == 0
                                                      || strcasecmp(c->chan[i].name, "time") == 0)) {
                c->chan[i].quantity = ACQ_Q_TIME;
                c->tcol = (int)i;
                break;
            }
    return AMB_OK;
}

/* The first block is in: find the sample rate and check the time steps. */
static int settle_rate(csv *c, long header_line, amb_diag *d)
{
    acq_block *b = &c->first;
    if (c->info.fs_hz <= 0) {
        if (c->tcol < 0)
            return acq_diag_put(d, c->name, header_line, 0, -1,
                                "sample rate missing: no '# fs_hz: ...' metadata line and no "
                                "time column; expected one of them");
        if (b->nsamp < 2)
            return acq_diag_put(d, c->name, header_line, 0, -1,
                                "sample rate missing: no '# fs_hz: ...' line and only one "
                                "sample, so the time column gives no rate; expected fs_hz");
        const double *t = b->x + (size_t)c->tcol * b->stride;
        double fs = (double)(b->nsamp - 1) / (t[b->nsamp - 1] - t[0]);
        if (!(fs >= ACQ_FS_MIN) || !(fs <= ACQ_FS_MAX))
            return acq_diag_put(d, c->name, c->first_lines[1], 0, -1,
                                "sample rate from the time column is %.6g Hz; expected 1e-6 "
                                "to 1e9 Hz", fs);
        c->info.fs_hz = fs;
    }
    if (c->tcol >= 0) {
        c->dt_lo = 0.5 / c->info.fs_hz;
        c->dt_hi = 1.5 / c->info.fs_hz;
        const double *t = b->x + (size_t)c->tcol * b->stride;
        for (size_t i = 1; i < b->nsamp; i++) {
            double dt = t[i] - t[i - 1];
            if (dt < c->dt_lo || dt > c->dt_hi) {
                acq_diag_put(d, c->name, c->first_lines[i], 0, -1,
                             "time step %.9g s from %.9g s; expected 1/fs = %.9g s (within "
                             "50%%): samples missing or the time column is not uniform",
                             dt, t[i - 1], 1.0 / c->info.fs_hz);
                if (d)
                    c->err = *d;
                c->err_rc = AMB_EINPUT;
                c->nrow -= (long long)(b->nsamp - i);
                b->nsamp = i;
                c->prev_t = t[i - 1];
                break;
            }
        }
    }
    b->t0 = c->tcol >= 0 ? b->x[(size_t)c->tcol * b->stride] : 0.0;
    return AMB_OK;
}

/* The decimal separator, from the first data row in the buffer: ',' if the fields are
 * separated by ';' or tabs and the row has a comma (European spreadsheets write
 * "0,0123;1,5"), else '.'. And what the reader assumed, for people (acq_info.assumed). */
static void detect_dec(csv *c)
{
    c->dec = '.';
    const char *p = c->buf + c->pos, *end = c->buf + c->len;
    while (p < end) {
        const char *nl = memchr(p, '\n', (size_t)(end - p));
        const char *le = nl ? nl : end;
        if (le > p && !(le - p == 1 && *p == '\r')) {
            if (c->sep != ',' && memchr(p, ',', (size_t)(le - p)))
                c->dec = ',';
            break;
        }
        if (!nl)
            break;
        p = nl + 1;
    }
    size_t k = 0;
    if (c->sep != ',' || c->dec != '.')
        k += (size_t)snprintf(c->assumed + k, sizeof c->assumed - k, "'%s' separated%s",
                              c->sep == '\t' ? "tab" : c->sep == ';' ? ";" : ",",
                              c->dec == ',' ? ", decimal comma" : ", decimal point");
    if (c->index_col)
        snprintf(c->assumed + k, sizeof c->assumed - k, "%scolumn 1 an index (not read)",
                 k ? "; " : "");
    if (c->assumed[0])
        c->info.assumed = c->assumed;
}

int acq_csv_open_input(acq_input *in, const char *name, acq_source **out, amb_diag *diag)
{
    return acq_csv_open_input_threads(in, name, 0, 0, out, diag);
}

int acq_csv_open_input_threads(acq_input *in, const char *name, int threads, size_t cut_min,
                               acq_source **out, amb_diag *diag)
{
    *out = NULL;
    int rc = AMB_ENOMEM;
    csv *c = amb_calloc(1, sizeof *c);
    if (!c) {
        acq_input_close(in);
        return AMB_ENOMEM;
    }
    c->in = in;
    c->threads = threads > 0 ? threads : acq_csv_par_threads();
    c->cut_min = cut_min ? cut_min : ACQ_CSV_PAR_MIN;
    snprintf(c->name, sizeof c->name, "%s", name);
    amb_diag_init(diag, name);
    acq_meta_init(&c->meta);
    acq_block_init(&c->first);
    c->tcol = -1;
    c->bufcap = BUF_BYTES;
    if (acq_input_size(in) >= 0 && acq_input_size(in) < (long long)BUF_BYTES)
        c->bufcap = (size_t)acq_input_size(in) + 1;
    c->buf = amb_alloc(c->bufcap + 1 + ACQ_CSV_PAD, 1);   /* + the sentinel, the pad */
    if (!c->buf)
        goto fail;

    /* metadata lines, then the header row */
    const char *ls, *le;
    int nlines = 0;
    for (;;) {
        rc = next_line(c, &ls, &le, diag);
        if (rc == AMB_EOF) {
            rc = acq_diag_put(diag, c->name, nlines ? c->line : 0, 0, -1, nlines
                ? "no header row; expected a row of column names like t[s],xA[mm] after "
                  "the '#' metadata lines"
                : "empty file; expected '# key: value' metadata lines, a header row of "
                  "column names and rows of numbers");
            goto fail;
        }
        if (rc != AMB_OK)
            goto fail;
        if (c->line == 1 && le - ls >= 3 && memcmp(ls, "\xef\xbb\xbf", 3) == 0)
            ls += 3;   /* UTF-8 byte order mark */
        if (ls == le)
            continue;
        nlines++;
        if (*ls != '#')
            break;
        rc = parse_meta(c, ls, le, diag);
        if (rc != AMB_OK)
            goto fail;
    }
    long header_line = c->line;
    rc = parse_header(c, ls, le, diag);
    if (rc != AMB_OK)
        goto fail;
    detect_dec(c);
    c->blk = acq_block_samples(c->ncol);
    c->data_at = acq_input_offset(c->in) - (long long)(c->len - c->pos);

    /* the first block, remembering each row's line for messages about time steps */
    c->first_cap = c->blk < 256 ? c->blk : 256;
    c->first_lines = amb_alloc(c->first_cap, sizeof *c->first_lines);
    if (!c->first_lines) {
        rc = AMB_ENOMEM;
        goto fail;
    }
    if (c->info.fs_hz > 0 && c->tcol >= 0) {
        c->dt_lo = 0.5 / c->info.fs_hz;
        c->dt_hi = 1.5 / c->info.fs_hz;
    }
    rc = fill_block(c, &c->first, diag);
    if (rc == AMB_EOF) {
        rc = acq_diag_put(diag, c->name, c->line + 1, 0, -1,
                          "no data rows after the header (line %ld); expected one row of "
                          "numbers per sample", header_line);
        goto fail;
    }
    if (rc != AMB_OK)
        goto fail;
    if (c->err_rc && c->info.fs_hz <= 0 && c->first.nsamp < 2) {
        *diag = c->err;   /* the rows it stopped at explain better than "no rate" */
        rc = c->err_rc;
        goto fail;
    }
    if (c->dt_hi == 0) {
        rc = settle_rate(c, header_line, diag);
        if (rc != AMB_OK)
            goto fail;
    }
    c->first_lines = amb_free(c->first_lines);
    c->have_first = 1;
    if (c->err_rc == 0)
        amb_diag_init(diag, name);

    c->info.nchan = c->ncol;
    c->info.chan = c->chan;
    c->info.time_chan = c->tcol;
    c->info.nsamp_hint = -1;
    c->info.nmeta = c->meta.n;
    c->info.meta = c->meta.item;
    c->info.format = "csv";
    c->info.header_line = header_line;
    c->info.header_col = c->hcol;
    return acq_source_wrap(&csv_backend, c, &c->info, out);
fail:
    csv_close(c);
    return rc;
}

long long acq_csv_rows_threaded(const acq_source *s)
{
    const csv *c = acq_source_impl(s, &csv_backend);
    return c ? c->par_taken : -1;
}

int acq_csv_open(const char *path, acq_source **out, amb_diag *diag)
{
    acq_input *in = NULL;
    *out = NULL;
    amb_diag_init(diag, path);
    int rc = acq_input_open_file(path, &in, diag);
    if (rc != AMB_OK)
        return rc;
    return acq_csv_open_input(in, strcmp(path, "-") == 0 ? "<stdin>" : path, out, diag);
}
