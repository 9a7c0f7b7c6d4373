/* acq_amb_reader.c - .amb logs from a file, a pipe or memory, block by block.
 * Reads every intact block; stops at the first damaged, truncated or out-of-order one
 * and says which, and how much came before it. */
#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "acq_amb.h"

typedef struct ambr {
    acq_amb_header *h;
    acq_input *in;
    char name[256];
    long index;               /* position of the next block in the file */
    long long next_first;     /* sample index the next block should start at */
    double last_t;            /* s, time of the last sample delivered */
    long long nread;          /* samples delivered */
    int done;
    int err_rc;
    amb_diag err;
} ambr;

/* Finish a diagnostic from the codec (or made here): file name, what came before. */
static int stop(ambr *r, amb_diag *d, int rc)
{
    if (d) {
        snprintf(d->file, sizeof d->file, "%s", r->name);
        size_t n = strlen(d->what);
        if (r->index > 0)
            snprintf(d->what + n, sizeof d->what - n,
                     "; the %ld block%s before it (%lld samples) were read", r->index,
                     r->index == 1 ? "" : "s", r->nread);
        else
            snprintf(d->what + n, sizeof d->what - n, "; no block before it");
        r->err = *d;
    }
    r->err_rc = rc;
    return rc;
}

/* Look at the next n bytes (*p, valid until the next call on the input); AMB_OK, or
 * AMB_EINPUT "cut short" (*got < n), or AMB_EIO, AMB_ENOMEM. */
static int peek(ambr *r, size_t n, const unsigned char **p, size_t *got, amb_diag *d)
{
    int rc = acq_input_peek(r->in, n, p, got);
    if (rc == AMB_EIO)
        acq_diag_put(d, NULL, 0, 0, r->index, "read error: %s", strerror(errno));
    if (rc != AMB_OK)
        return rc;
    return *got == n ? AMB_OK : AMB_EINPUT;
}

/* The end marker hd at p (the block's bytes): its CRC, its counts, nothing after it. */
static int end_marker(ambr *r, const acq_amb_head *hd, const unsigned char *p, amb_diag *d)
{
    int rc = acq_amb_end_check(p, r->index, d);
    if (rc != AMB_OK)
        return stop(r, d, rc);
    if (hd->seq != (uint32_t)r->index || hd->first != r->nread) {
        acq_diag_put(d, NULL, 0, 0, r->index,
                     "end marker counts %u blocks and %lld samples; %ld blocks and %lld "
                     "samples came before it", (unsigned)hd->seq, hd->first, r->index, r->nread);
        return stop(r, d, AMB_EINPUT);
    }
    acq_input_skip(r->in, hd->len);
    size_t got;
    rc = peek(r, 1, &p, &got, d);
    if (rc == AMB_EIO || rc == AMB_ENOMEM)
        return rc == AMB_EIO ? stop(r, d, rc) : rc;
    if (got != 0) {
        r->index++;
        acq_diag_put(d, NULL, 0, 0, r->index, "data after the end marker");
        return stop(r, d, AMB_EINPUT);
    }
    r->done = 1;
    return AMB_EOF;
}

/* The decoded block hd against the blocks before it. */
static int in_order(ambr *r, const acq_amb_head *hd, acq_block *b, amb_diag *d)
{
    if (hd->seq != (uint32_t)r->index) {
        acq_diag_put(d, NULL, 0, 0, r->index,
                     "sequence number %u; expected %ld (a block missing or repeated)",
                     (unsigned)hd->seq, r->index);
        return stop(r, d, AMB_EINPUT);
    }
    if (hd->first < r->next_first || (r->index > 0 && !(hd->t0 > r->last_t))) {
        acq_diag_put(d, NULL, 0, 0, r->index,
                     "block starts at sample %lld, %.9g s; expected after sample %lld, %.9g s",
                     hd->first, hd->t0, r->next_first - 1, r->last_t);
        return stop(r, d, AMB_EINPUT);
    }
    b->gap_before = r->index > 0 && hd->first > r->next_first;
    b->seq = r->index;
    r->next_first = hd->first + (long long)hd->nsamp;
    r->last_t = hd->t0 + (double)(hd->nsamp - 1) / r->h->info.fs_hz;
    r->nread += (long long)hd->nsamp;
    r->index++;
    return AMB_OK;
}

/* Each block is decoded where the input holds it: in the file's mapping, in memory, or
 * (a pipe, a file being written) in the input's buffer; the block of doubles is the
 * one copy. */
static int ambr_next(void *impl, acq_block *b, amb_diag *dd)
{
    ambr *r = impl;
    amb_diag local, *d = dd ? dd : &local;
    if (r->err_rc) {
        *d = r->err;
        return r->err_rc;
    }
    if (r->done)
        return AMB_EOF;
    size_t got;
    const unsigned char *p;
    int rc = peek(r, ACQ_AMB_BLOCK_HEAD_LEN, &p, &got, d);
    if (rc == AMB_EIO)
        return stop(r, d, rc);
    if (rc == AMB_ENOMEM)
        return rc;
    if (rc != AMB_OK) {
        if (got == 0)
            acq_diag_put(d, NULL, 0, 0, r->index,
                         "file ends without the end marker: truncated (or still being written)");
        else
            acq_diag_put(d, NULL, 0, 0, r->index,
                         "block cut short (file ends %zu bytes into its %u-byte head): truncated",
                         got, ACQ_AMB_BLOCK_HEAD_LEN);
        return stop(r, d, AMB_EINPUT);
    }
    acq_amb_head hd;
    rc = acq_amb_head_decode(r->h, p, r->index, &hd, d);
    if (rc != AMB_OK)
        return stop(r, d, rc);
    /* The block and, from a file or memory, the next block's head with it: one read a
     * block on the read path (a pipe is not asked for bytes that may not come yet). */
    size_t ahead = !hd.end && acq_input_size(r->in) >= 0 ? ACQ_AMB_BLOCK_HEAD_LEN : 0;
    rc = peek(r, hd.len + ahead, &p, &got, d);   /* hd.len: at most the header's block_max */
    if (rc == AMB_EIO)
        return stop(r, d, rc);
    if (rc == AMB_ENOMEM)
        return rc;
    if (rc == AMB_EINPUT && got >= hd.len)
        rc = AMB_OK;   /* the file ends after this block */
    if (rc != AMB_OK) {
        acq_diag_put(d, NULL, 0, 0, r->index,
                     "block cut short (%zu of its %zu bytes are there): truncated", got, hd.len);
        return stop(r, d, AMB_EINPUT);
    }
    if (hd.end)
        return end_marker(r, &hd, p, d);
    rc = acq_amb_block_decode(r->h, &hd, p, r->index, b, d);
    if (rc == AMB_EINPUT)
        return stop(r, d, rc);
    if (rc != AMB_OK)
        return rc;
    acq_input_skip(r->in, hd.len);
    return in_order(r, &hd, b, d);
}

static void ambr_close(void *impl)
{
    ambr *r = impl;
    if (!r)
        return;
    acq_input_close(r->in);
    acq_amb_header_free(r->h);
    amb_free(r);
}

static const acq_backend amb_backend = { "amb", ambr_next, ambr_close };

/* Total samples from the end marker, if the input can be read at its end and the
 * marker is intact; else -1. */
static long long samples_from_end(ambr *r)
{
    long long size = acq_input_size(r->in);
    unsigned char e[ACQ_AMB_END_LEN];
    acq_amb_head hd;
    if (size < (long long)(r->h->header_len + ACQ_AMB_END_LEN)
        || acq_input_pread(r->in, e, sizeof e, size - (long long)sizeof e) != AMB_OK
        || acq_amb_head_decode(r->h, e, 0, &hd, NULL) != AMB_OK || !hd.end
        || acq_amb_end_check(e, 0, NULL) != AMB_OK)
        return -1;
    return hd.first;
}

int acq_amb_reader_open_input(acq_input *in, const char *name, acq_source **out,
                              amb_diag *diag)
{
    *out = NULL;
    amb_diag_init(diag, name);
    ambr *r = amb_calloc(1, sizeof *r);
    if (!r) {
        acq_input_close(in);
        return AMB_ENOMEM;
    }
    r->in = in;
    snprintf(r->name, sizeof r->name, "%s", name);
    const unsigned char *p;
    size_t got, hlen;
    int rc = peek(r, ACQ_AMB_PREFIX_LEN, &p, &got, diag);
    if (rc == AMB_EINPUT)
        rc = acq_diag_put(diag, NULL, 0, 0, -1, got == 0 ? "empty file; expected an .amb log"
                          : "file too short for an .amb header (%zu bytes)", got);
    if (rc == AMB_OK)
        rc = acq_amb_prefix_decode(p, &hlen, diag);
    if (rc == AMB_OK && acq_input_size(in) >= 0 && (long long)hlen > acq_input_size(in))
        rc = acq_diag_put(diag, NULL, 0, 0, -1,
                          "header of %zu bytes but the file has %lld: truncated", hlen,
                          acq_input_size(in));
    if (rc == AMB_OK) {
        rc = peek(r, hlen, &p, &got, diag);
        if (rc == AMB_EINPUT)
            rc = acq_diag_put(diag, NULL, 0, 0, -1, "header cut short (%zu of %zu bytes): truncated",
                              got, hlen);
    }
    if (rc == AMB_OK)
        rc = acq_amb_header_decode(p, hlen, &r->h, diag);
    if (rc != AMB_OK) {
        if (diag)
            snprintf(diag->file, sizeof diag->file, "%s", name);
        ambr_close(r);
        return rc;
    }
    acq_input_skip(in, hlen);
    r->h->info.nsamp_hint = samples_from_end(r);
    /* A complete file (its end marker intact: a file being written has none) is read
     * through a mapping, without copies (acq_input.h says what a cut file does). */
    if (r->h->info.nsamp_hint >= 0)
        acq_input_map(in);
    return acq_source_wrap(&amb_backend, r, &r->h->info, out);
}

int acq_amb_reader_open(const char *path, acq_source **out, amb_diag *diag)
{
    acq_input *in = NULL;
    *out = NULL;
    amb_diag_init(diag, path);
    int rc = acq_input_open_file(path, &in, diag);
    if (rc != AMB_OK)
        return rc;
    return acq_amb_reader_open_input(in, path, out, diag);
}
