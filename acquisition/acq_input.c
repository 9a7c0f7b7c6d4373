/* acq_input.c - files, pipes and memory behind one read call, and a look at the next
 * bytes without a copy where the input allows it (memory, a mapped file). */
#include "acq_input.h"

#include <errno.h>
#include <fcntl.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

/* A mapped file is made resident a window at a time (bytes; a multiple of any page
 * size): the window ahead of the reader is prefaulted in one call, the one after it
 * is asked for from the disk, and the windows behind are released, so the mapping
 * adds at most about three windows to the resident memory (docs/performance.md). */
#define WINDOW ((size_t)8 << 20)

struct acq_input {
    int fd;                    /* -1 for memory */
    int own_fd;
    const unsigned char *mem;  /* borrowed */
    long long size;            /* -1: not known (pipe, terminal) */
    long long pos;             /* bytes consumed so far (the offset of the next byte) */
    long long src;             /* offset of the next byte not yet in buf */
    unsigned char *buf;        /* peeked bytes of a file or pipe are buf[bstart, bend) */
    size_t cap, bstart, bend;
    const unsigned char *map;  /* the file mapped read-only, or NULL */
    size_t map_len;            /* bytes mapped (the file's size when mapped) */
    size_t ready;              /* bytes of the mapping prefaulted so far */
    size_t dropped;            /* bytes of the mapping released behind the reader */
};

int acq_input_open_file(const char *path, acq_input **out, amb_diag *diag)
{
    *out = NULL;
    acq_input *in = amb_calloc(1, sizeof *in);
    if (!in)
        return AMB_ENOMEM;
    in->size = -1;
    if (strcmp(path, "-") == 0) {
        in->fd = 0;
    } else {
        in->fd = open(path, O_RDONLY | O_CLOEXEC);
        if (in->fd < 0) {
            int e = errno;
            amb_diag_set(diag, 0, 0, "cannot open: %s", strerror(e));
            amb_free(in);
            errno = e;
            return AMB_EIO;
        }
        in->own_fd = 1;
    }
    struct stat st;
    if (fstat(in->fd, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            amb_diag_set(diag, 0, 0, "is a directory; expected a log file");
            acq_input_close(in);
            return AMB_EIO;
        }
        if (S_ISREG(st.st_mode))
            in->size = (long long)st.st_size;
    }
    *out = in;
    return AMB_OK;
}

int acq_input_open_mem(const void *data, size_t len, acq_input **out)
{
    acq_input *in = amb_calloc(1, sizeof *in);
    *out = NULL;
    if (!in)
        return AMB_ENOMEM;
    in->fd = -1;
    in->mem = data;
    in->size = (long long)len;
    *out = in;
    return AMB_OK;
}

static void unmap(acq_input *in)
{
    if (in->map)
        munmap((void *)(uintptr_t)in->map, in->map_len);
    in->map = NULL;
    in->map_len = 0;
}

acq_input *acq_input_close(acq_input *in)
{
    if (!in)
        return NULL;
    unmap(in);
    if (in->own_fd)
        close(in->fd);
    amb_free(in->buf);
    return amb_free(in);
}

int acq_input_map(acq_input *in)
{
    const char *e = getenv("AMBKIT_MMAP");
    if (!e || strcmp(e, "1") != 0)
        return 0;
    if (in->map || !in->own_fd || in->size <= 0 || (unsigned long long)in->size > SIZE_MAX / 2)
        return in->map != NULL;
    void *m = mmap(NULL, (size_t)in->size, PROT_READ, MAP_PRIVATE, in->fd, 0);
    if (m == MAP_FAILED)
        return 0;
    in->map = m;
    in->map_len = (size_t)in->size;
    madvise(m, in->map_len, MADV_SEQUENTIAL);
    in->ready = in->dropped = 0;
    return 1;
}

int acq_input_mapped(const acq_input *in)
{
    return in->map != NULL;
}

/* Before bytes of the mapping are touched: if the file is now shorter than the mapping
 * (cut while it is read), give the mapping up, so the bytes that are gone are never
 * touched (a SIGBUS); the reads go to the file from here and find its new end. Then
 * keep the windows around end (the end of the bytes about to be used) resident. */
static int map_ok(acq_input *in, size_t end)
{
    struct stat st;
    if (fstat(in->fd, &st) != 0 || st.st_size < (off_t)in->map_len) {
        unmap(in);
        return 0;
    }
    if (end > in->ready) {
        unsigned char *base = (unsigned char *)(uintptr_t)in->map;
        size_t from = in->ready & ~(WINDOW - 1), to = (end + WINDOW) & ~(WINDOW - 1);
        if (to > in->map_len)
            to = in->map_len;
#ifdef MADV_POPULATE_READ
        madvise(base + from, to - from, MADV_POPULATE_READ);   /* failure: faults instead */
#endif
        if (to < in->map_len)
            madvise(base + to, in->map_len - to < WINDOW ? in->map_len - to : WINDOW,
                    MADV_WILLNEED);
        in->ready = to;
        size_t behind = in->src > (long long)(2 * WINDOW)
                        ? ((size_t)in->src - WINDOW) & ~(WINDOW - 1) : 0;
        if (behind > in->dropped) {
            madvise(base + in->dropped, behind - in->dropped, MADV_DONTNEED);
            in->dropped = behind;
        }
    }
    return 1;
}

/* Up to n bytes from the source at in->src into dst (fewer only at its end). */
static int src_read(acq_input *in, unsigned char *dst, size_t n, size_t *got)
{
    *got = 0;
    if (in->mem) {
        long long left = in->size - in->src;
        size_t k = (long long)n < left ? n : (size_t)(left > 0 ? left : 0);
        if (k)
            memcpy(dst, in->mem + in->src, k);
        in->src += (long long)k;
        *got = k;
        return AMB_OK;
    }
    if (in->fd < 0)
        return AMB_EIO;
    if (in->map && (size_t)in->src < in->map_len) {
        size_t left = in->map_len - (size_t)in->src, k = n < left ? n : left;
        if (map_ok(in, (size_t)in->src + k)) {
            memcpy(dst, in->map + in->src, k);
            in->src += (long long)k;
            *got = k;
        }
    }
    while (*got < n) {   /* a file read through its mapping is read at src */
        ssize_t r = in->own_fd && in->size >= 0
                    ? pread(in->fd, dst + *got, n - *got, (off_t)in->src)
                    : read(in->fd, dst + *got, n - *got);
        if (r < 0) {
            if (errno == EINTR)
                continue;
            return AMB_EIO;
        }
        if (r == 0)
            break;
        *got += (size_t)r;
        in->src += (long long)r;
    }
    return AMB_OK;
}

int acq_input_read(acq_input *in, void *buf, size_t n, size_t *got)
{
    *got = 0;
    size_t have = in->bend - in->bstart, k = have < n ? have : n;
    if (k) {   /* bytes peeked before come first */
        memcpy(buf, in->buf + in->bstart, k);
        in->bstart += k;
    }
    size_t more = 0;
    int rc = k < n ? src_read(in, (unsigned char *)buf + k, n - k, &more) : AMB_OK;
    *got = k + more;
    in->pos += (long long)*got;
    return rc;
}

int acq_input_peek(acq_input *in, size_t n, const unsigned char **p, size_t *got)
{
    *p = NULL;
    *got = 0;
    if (in->bstart == in->bend) {   /* nothing held back: straight from memory or the map */
        if (in->mem) {
            long long left = in->size - in->src;
            *got = (long long)n < left ? n : (size_t)(left > 0 ? left : 0);
            *p = in->mem + in->src;
            return AMB_OK;
        }
        if (in->map && (size_t)in->src <= in->map_len && n <= in->map_len - (size_t)in->src
            && map_ok(in, (size_t)in->src + n)) {
            *p = in->map + in->src;
            *got = n;
            return AMB_OK;
        }
    }
    size_t have = in->bend - in->bstart;
    if (have < n) {
        if (in->bstart > 0) {   /* what is held back moves to the front */
            memmove(in->buf, in->buf + in->bstart, have);
            in->bstart = 0;
            in->bend = have;
        }
        if (n > in->cap) {
            unsigned char *nb = amb_realloc(in->buf, n, 1);
            if (!nb)
                return AMB_ENOMEM;
            in->buf = nb;
            in->cap = n;
        }
        while (in->bend < n) {
            size_t k;
            int rc = src_read(in, in->buf + in->bend, n - in->bend, &k);
            if (rc != AMB_OK)
                return rc;
            if (k == 0)
                break;
            in->bend += k;
        }
        have = in->bend - in->bstart;
    }
    *p = in->buf + in->bstart;
    *got = have < n ? have : n;
    return AMB_OK;
}

void acq_input_skip(acq_input *in, size_t n)
{
    in->pos += (long long)n;
    size_t have = in->bend - in->bstart, k = n < have ? n : have;
    in->bstart += k;
    if (in->bstart == in->bend)
        in->bstart = in->bend = 0;
    in->src += (long long)(n - k);   /* bytes handed out straight from memory or the map */
}

long long acq_input_offset(const acq_input *in)
{
    return in->pos;
}

long long acq_input_size(const acq_input *in)
{
    return in->size;
}

int acq_input_pread(acq_input *in, void *buf, size_t n, long long off)
{
    if (in->size < 0 || off < 0)
        return AMB_EIO;
    if (off > in->size || (long long)n > in->size - off)
        return AMB_EOF;
    if (in->mem) {
        memcpy(buf, in->mem + off, n);
        return AMB_OK;
    }
    if (in->map && (size_t)off + n <= in->map_len && map_ok(in, 0)) {
        memcpy(buf, in->map + off, n);
        return AMB_OK;
    }
    size_t got = 0;
    while (got < n) {
        ssize_t r = pread(in->fd, (unsigned char *)buf + got, n - got, (off_t)(off + (long long)got));
        if (r < 0) {
            if (errno == EINTR)
                continue;
            return AMB_EIO;
        }
        if (r == 0)
            return AMB_EOF;
        got += (size_t)r;
    }
    return AMB_OK;
}
