/* fuzz_amb.c - libFuzzer target: the .amb reader on any bytes, from memory and from a
 * file (a memfd: read into the input's buffer, and mapped).
 * Must never crash, leak or allocate much (scripts/fuzz.sh sets -malloc_limit_mb).
 * What it delivers must hold: finite values, blocks within the header's limits, sample
 * numbers increasing. A header that decodes must encode back to one that decodes to
 * the same channels, rate and metadata. The file readings must give what memory gives,
 * to the bit. Each input is read twice: as it is, and with every CRC made right (a
 * hostile file can compute CRCs, and random bytes rarely get past them), so that the
 * checks behind the CRCs are fuzzed too. */
#define _GNU_SOURCE   /* memfd_create */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <sys/mman.h>
#include <unistd.h>
#include <stdlib.h>
#include <string.h>

#include <zlib.h>

#include "acq_amb.h"

static uint32_t get32(const uint8_t *p)
{
    return (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 | (uint32_t)p[3] << 24;
}

static void put_crc(uint8_t *p, size_t n)
{
    uint32_t c = (uint32_t)crc32(0, p, (uInt)n);
    for (int i = 0; i < 4; i++)
        p[n + (size_t)i] = (uint8_t)(c >> (8 * i));
}

/* Walk the file as the layout says and fix every CRC found on the way. */
static void fix_crcs(uint8_t *p, size_t size)
{
    if (size < 24)
        return;
    size_t hl = get32(p + 12);
    if (hl < 8 || hl > size)
        return;
    put_crc(p, hl - 4);
    size_t nstored = (size_t)get32(p + 16) - ((int32_t)get32(p + 20) >= 0);
    if (nstored > ACQ_CHAN_MAX)
        return;
    for (size_t off = hl; off + 36 <= size;) {
        size_t len = memcmp(p + off, "AEND", 4) == 0 ? 36
                     : 36 + 4 * (size_t)get32(p + off + 16) * nstored;
        if (len > size - off)
            return;
        put_crc(p + off, len - 4);
        off += len;
    }
}

static void check_header_round_trip(const acq_info *in)
{
    acq_writer_spec sp = { 0 };
    sp.nchan = in->nchan;
    sp.chan = in->chan;
    sp.time_chan = in->time_chan;
    sp.fs_hz = in->fs_hz;
    sp.nmeta = in->nmeta;
    sp.meta = in->meta;
    unsigned char *buf = NULL;
    size_t len;
    acq_amb_header *h = NULL;
    if (acq_amb_header_encode(&sp, 1, &buf, &len, NULL) != AMB_OK
        || acq_amb_header_decode(buf, len, &h, NULL) != AMB_OK)
        abort();
    if (h->info.nchan != in->nchan || h->info.time_chan != in->time_chan
        || h->info.fs_hz != in->fs_hz || h->info.nmeta != in->nmeta)
        abort();
    for (size_t c = 0; c < in->nchan; c++)
        if (strcmp(h->chan[c].name, in->chan[c].name) || strcmp(h->chan[c].unit, in->chan[c].unit))
            abort();
    for (size_t i = 0; i < in->nmeta; i++)
        if (strcmp(h->info.meta[i].key, in->meta[i].key)
            || strcmp(h->info.meta[i].value, in->meta[i].value))
            abort();
    acq_amb_header_free(h);
    amb_free(buf);
}

/* FNV-1a over what a reading gave: every block's numbers and values, the end status,
 * the message and its block. The three ways of reading the same bytes must agree. */
static uint64_t mix(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++)
        h = (h ^ b[i]) * 1099511628211ull;
    return h;
}

/* Read the input; abort on anything a reader must never deliver. Returns the digest. */
static uint64_t read_input(acq_input *in)
{
    acq_source *s = NULL;
    amb_diag d;
    uint64_t dig = 14695981039346656037ull;
    int rc = acq_amb_reader_open_input(in, "fuzz.amb", &s, &d);
    if (rc != AMB_OK) {
        dig = mix(dig, &rc, sizeof rc);
        return rc == AMB_ENOMEM ? 0 : mix(dig, d.what, strlen(d.what));
    }
    const acq_info *info = acq_source_info(s);
    check_header_round_trip(info);
    dig = mix(dig, &info->nsamp_hint, sizeof info->nsamp_hint);
    acq_block b;
    acq_block_init(&b);
    long long next = 0;
    while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) {
        if (b.nchan != info->nchan || b.nsamp < 1 || b.nsamp > ACQ_BLOCK_SAMPLES
            || b.nsamp * b.nchan > ACQ_BLOCK_VALUES + ACQ_BLOCK_SAMPLES || b.first < next)
            abort();
        for (size_t c = 0; c < b.nchan; c++) {
            for (size_t i = 0; i < b.nsamp; i++)
                if (!isfinite(b.x[c * b.stride + i]))
                    abort();
            dig = mix(dig, b.x + c * b.stride, b.nsamp * sizeof *b.x);
        }
        dig = mix(dig, &b.first, sizeof b.first);
        dig = mix(dig, &b.gap_before, sizeof b.gap_before);
        next = b.first + (long long)b.nsamp;
    }
    dig = mix(dig, &rc, sizeof rc);
    if (rc != AMB_EOF) {
        dig = mix(dig, d.what, strlen(d.what));
        dig = mix(dig, &d.block, sizeof d.block);
    }
    acq_block_release(&b);
    acq_source_close(s);
    return dig;
}

/* The same bytes from memory, then as a file (memfd) read with read(2) into the
 * input's buffer, then mapped (AMBKIT_MMAP=1: mapped when the end marker is intact);
 * the file readings must give what memory gave. */
static void read_once(const uint8_t *data, size_t size)
{
    acq_input *in = NULL;
    if (acq_input_open_mem(data, size, &in) != AMB_OK)
        return;
    uint64_t want = read_input(in);
    int fd = memfd_create("fuzz.amb", MFD_CLOEXEC);
    if (fd < 0)
        abort();
    for (size_t off = 0; off < size;) {
        ssize_t w = write(fd, data + off, size - off);
        if (w <= 0)
            abort();
        off += (size_t)w;
    }
    char path[64];
    snprintf(path, sizeof path, "/proc/self/fd/%d", fd);
    for (int map = 0; map <= 1; map++) {
        setenv("AMBKIT_MMAP", map ? "1" : "0", 1);
        amb_diag d;
        if (acq_input_open_file(path, &in, &d) != AMB_OK)
            abort();
        uint64_t got = read_input(in);
        if (want && got && got != want)
            abort();
    }
    close(fd);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    read_once(data, size);
    uint8_t *fixed = malloc(size ? size : 1);
    if (!fixed)
        return 0;
    memcpy(fixed, data, size);
    fix_crcs(fixed, size);
    read_once(fixed, size);
    free(fixed);
    return 0;
}
