/* test_acq_amb.c - the .amb format: round trip through the writer and reader, every
 * single-bit flip and every truncation of a small file (all intact blocks before the
 * damage are read, the damaged one is named), and hostile headers with valid CRCs.
 * Independent reference values: the samples put in (float32 rounding: relative 2^-24). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <zlib.h>

#include "acq_amb.h"
#include "acq_test.h"
#include "acq_writer.h"

#define F32 (1.0 / 16777216.0)   /* float32 relative rounding bound, 2^-24 */

static void assert_close(double got, double want, double rel)
{
    if (!(fabs(got - want) <= rel * fabs(want) + 1e-300)) {
        print_error("got %.17g, want %.17g (rel %g)\n", got, want, rel);
        fail();
    }
}

static unsigned char *slurp(const char *path, size_t *n)
{
    unsigned char *p = slurp_file(path, n);
    assert_non_null(p);
    return p;
}

static int open_mem(const unsigned char *p, size_t n, acq_source **s, amb_diag *d)
{
    acq_input *in = NULL;
    int rc = acq_input_open_mem(p, n, &in);
    if (rc != AMB_OK)
        return rc;
    return acq_amb_reader_open_input(in, "mem.amb", s, d);
}

static acq_channel chans[4];
static acq_meta_item meta[2] = { { "kp_r", "18400" }, { "note", "run 3, 200-600 rad/s" } };

static acq_writer_spec make_spec(void)
{
    acq_channel_set(&chans[0], "t", "s");
    acq_channel_set(&chans[1], "xA", "mm");
    acq_channel_set(&chans[2], "speed", "rpm");
    acq_channel_set(&chans[3], "key", "V");
    acq_writer_spec sp = { 0 };
    sp.nchan = 4;
    sp.chan = chans;
    sp.time_chan = 0;
    sp.fs_hz = 5000;
    sp.nmeta = 2;
    sp.meta = meta;
    return sp;
}

static double value(int c, long long i)
{
    switch (c) {
    case 0: return 0.25 + (double)i / 5000.0;
    case 1: return 1e-5 * sin(0.01 * (double)i);             /* m */
    case 2: return 100.0 + 0.001 * (double)i;                 /* rad/s */
    default: return (i % 50) < 3 ? 5.0 : 0.0;                 /* V */
    }
}

/* Write `nblocks` blocks of `per` samples, syncing after each (one file block each). */
static void write_file(const char *path, int nblocks, size_t per)
{
    acq_writer_spec sp = make_spec();
    acq_writer *w = NULL;
    amb_diag d;
    assert_int_equal(acq_writer_open(path, &sp, 1, &w, &d), AMB_OK);
    acq_block b;
    acq_block_init(&b);
    assert_int_equal(acq_block_reserve(&b, 4, per), AMB_OK);
    for (int k = 0; k < nblocks; k++) {
        b.nsamp = per;
        b.first = (long long)k * (long long)per;
        b.t0 = value(0, b.first);
        for (int c = 0; c < 4; c++)
            for (size_t i = 0; i < per; i++)
                b.x[(size_t)c * b.stride + i] = value(c, b.first + (long long)i);
        assert_int_equal(acq_writer_write(w, &b, &d), AMB_OK);
        assert_int_equal(acq_writer_sync(w, &d), AMB_OK);
    }
    acq_block_release(&b);
    assert_int_equal(acq_writer_close(w, &d), AMB_OK);
}

static void check_values(const acq_block *b)
{
    for (size_t i = 0; i < b->nsamp; i++) {
        long long n = b->first + (long long)i;
        assert_close(b->x[i], value(0, n), 1e-15);
        assert_close(b->x[b->stride + i], value(1, n), 2 * F32);   /* m -> mm -> float -> m */
        assert_close(b->x[2 * b->stride + i], value(2, n), 2 * F32);
        assert_close(b->x[3 * b->stride + i], value(3, n), 0);
    }
}

static void test_round_trip(void **state)
{
    (void)state;
    const char *path = tmp_path("rt.amb");
    write_file(path, 3, 1000);
    acq_source *s = NULL;
    amb_diag d;
    assert_int_equal(acq_source_open(path, &s, &d), AMB_OK);
    const acq_info *in = acq_source_info(s);
    assert_string_equal(in->format, "amb");
    assert_int_equal(in->nchan, 4);
    assert_int_equal(in->time_chan, 0);
    assert_int_equal(in->chan[0].quantity, ACQ_Q_TIME);
    assert_string_equal(in->chan[2].unit, "rpm");
    assert_true(in->fs_hz == 5000.0);
    assert_int_equal(in->nsamp_hint, 3000);
    assert_string_equal(acq_info_meta(in, "note"), "run 3, 200-600 rad/s");
    acq_block b;
    acq_block_init(&b);
    long long total = 0;
    int rc, nb = 0;
    while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) {
        assert_int_equal(b.first, total);
        assert_int_equal(b.seq, nb);
        assert_int_equal(b.gap_before, 0);
        check_values(&b);
        total += (long long)b.nsamp;
        nb++;
    }
    assert_int_equal(rc, AMB_EOF);
    assert_int_equal(total, 3000);
    assert_int_equal(nb, 3);
    acq_block_release(&b);
    acq_source_close(s);

    /* the layout of docs/logs.md, byte by byte where it is fixed */
    size_t n;
    unsigned char *p = slurp(path, &n);
    assert_memory_equal(p, "\x89" "AMB\r\n\x1a\n", 8);
    assert_int_equal(p[8], 1);
    size_t hl = (size_t)p[12] | (size_t)p[13] << 8;
    assert_memory_equal(p + hl, "ABLK", 4);
    assert_int_equal(n, hl + 3 * (32 + 1000 * 3 * 4 + 4) + 36);
    assert_memory_equal(p + n - 36, "AEND", 4);
    free(p);
}

/* Block k (0-based) of write_file(.., 4, 200) spans bytes [hl + k*L, hl + (k+1)*L). */
#define NB 4
#define PER 200

static void test_every_bit_flip(void **state)
{
    (void)state;
    const char *path = tmp_path("flip.amb");
    write_file(path, NB, PER);
    size_t n;
    unsigned char *p = slurp(path, &n);
    size_t hl = (size_t)p[12] | (size_t)p[13] << 8, L = 32 + PER * 3 * 4 + 4;
    assert_int_equal(n, hl + NB * L + 36);
    acq_block b;
    acq_block_init(&b);
    for (size_t pos = 0; pos < n; pos++) {
        int bit = (int)(pos * 7 % 8);
        p[pos] ^= (unsigned char)(1 << bit);
        acq_source *s = NULL;
        amb_diag d;
        int rc = open_mem(p, n, &s, &d);
        if (pos < hl) {
            assert_int_equal(rc, AMB_EINPUT);   /* magic, version, length or CRC */
            assert_int_equal(d.block, -1);
        } else {
            assert_int_equal(rc, AMB_OK);
            long long got = 0;
            while ((rc = acq_source_next(s, &b, &d)) == AMB_OK) {
                check_values(&b);
                got += (long long)b.nsamp;
            }
            long k = (long)((pos - hl) / L);   /* the damaged block (NB: the end marker) */
            if (rc != AMB_EINPUT || d.block != k || got != (long long)k * PER) {
                print_error("flip at byte %zu: rc %d, block %ld, %lld samples; want block %ld\n",
                            pos, rc, d.block, got, k);
                fail();
            }
            assert_string_equal(d.file, "mem.amb");
            acq_source_close(s);
        }
        p[pos] ^= (unsigned char)(1 << bit);
    }
    acq_block_release(&b);
    free(p);
}

static void test_every_truncation(void **state)
{
    (void)state;
    const char *path = tmp_path("trunc.amb");
    write_file(path, NB, PER);
    size_t n;
    unsigned char *p = slurp(path, &n);
    size_t hl = (size_t)p[12] | (size_t)p[13] << 8, L = 32 + PER * 3 * 4 + 4;
    acq_block b;
    acq_block_init(&b);
    for (size_t len = 0; len < n; len++) {
        acq_source *s = NULL;
        amb_diag d;
        int rc = open_mem(p, len, &s, &d);
        if (len < hl) {
            assert_int_equal(rc, AMB_EINPUT);
            continue;
        }
        assert_int_equal(rc, AMB_OK);
        long long got = 0;
        while ((rc = acq_source_next(s, &b, &d)) == AMB_OK)
            got += (long long)b.nsamp;
        long k = (long)((len - hl) / L);   /* blocks wholly inside the first len bytes */
        if (rc != AMB_EINPUT || d.block != k || got != (long long)k * PER
            || !strstr(d.what, "truncated")) {
            print_error("length %zu: rc %d, block %ld, %lld samples, '%s'\n", len, rc, d.block,
                        got, d.what);
            fail();
        }
        acq_source_close(s);
    }
    /* the whole file, and the same file with one byte too many */
    unsigned char *q = malloc(n + 1);
    memcpy(q, p, n);
    q[n] = 0;
    acq_source *s = NULL;
    amb_diag d;
    long long got;
    assert_int_equal(open_mem(q, n, &s, &d), AMB_OK);
    assert_int_equal(read_all(s, -1, NULL, &got, &d, NULL), AMB_EOF);
    assert_int_equal(got, NB * PER);
    acq_source_close(s);
    assert_int_equal(open_mem(q, n + 1, &s, &d), AMB_OK);
    assert_int_equal(read_all(s, -1, NULL, &got, &d, NULL), AMB_EINPUT);
    assert_non_null(strstr(d.what, "after the end marker"));
    acq_source_close(s);
    free(q);
    acq_block_release(&b);
    free(p);
}

/* A hostile header with a correct CRC: every limit is checked before allocating. */
static void put32(unsigned char *p, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        p[i] = (unsigned char)(v >> (8 * i));
}

static int decode_patched(const unsigned char *orig, size_t hl, size_t off, uint32_t v,
                          amb_diag *d)
{
    unsigned char *h = malloc(hl);
    memcpy(h, orig, hl);
    put32(h + off, v);
    put32(h + hl - 4, (uint32_t)crc32(0, h, (uInt)(hl - 4)));
    acq_amb_header *hd = NULL;
    int rc = acq_amb_header_decode(h, hl, &hd, d);
    acq_amb_header_free(hd);
    free(h);
    return rc;
}

static void test_hostile_header(void **state)
{
    (void)state;
    const char *path = tmp_path("h.amb");
    write_file(path, 1, 10);
    size_t n;
    unsigned char *p = slurp(path, &n);
    size_t hl = (size_t)p[12] | (size_t)p[13] << 8;
    amb_diag d;
    static const struct { size_t off; uint32_t v; const char *words; } cases[] = {
        { 16, 0xffffffffu, "channels; expected 1 to 1024" },
        { 16, 1024, "do not fit" },
        { 16, 0, "channels; expected" },
        { 20, 7, "time channel 7" },
        { 32, 0xffffffffu, "samples per block" },
        { 32, 0, "samples per block" },
        { 36, 0x7fffffffu, "metadata items" },
        { 36, 3, "metadata item 3 cut short" },
        { 40, 1, "flags" },
        { 28, 0x7ff00000u, "sample rate" },   /* fs = +Inf */
        { 48, 0x000000ffu, "channel 1 name" },
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        int rc = decode_patched(p, hl, cases[k].off, cases[k].v, &d);
        if (rc != AMB_EINPUT || !strstr(d.what, cases[k].words)) {
            print_error("case %zu: rc %d '%s'\n", k, rc, d.what);
            fail();
        }
    }
    /* a header length beyond the limit and beyond the file */
    put32(p + 12, 0x7fffffffu);
    acq_source *s = NULL;
    assert_int_equal(open_mem(p, n, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "header length"));
    put32(p + 12, (uint32_t)(n + 100));
    assert_int_equal(open_mem(p, n, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "truncated"));
    put32(p + 12, (uint32_t)hl);
    p[8] = 2;
    assert_int_equal(open_mem(p, n, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "version 2"));
    assert_int_equal(open_mem(p, 0, &s, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "empty file"));
    assert_int_equal(open_mem((const unsigned char *)"hello, world, this is text\n", 27, &s, &d),
                     AMB_EINPUT);
    assert_non_null(strstr(d.what, "not an .amb log"));
    free(p);
}

/* Gaps in the sample numbers start a new block and are reported as gap_before. */
static void test_gap(void **state)
{
    (void)state;
    const char *path = tmp_path("gap.amb");
    acq_writer_spec sp = make_spec();
    sp.time_chan = -1;
    acq_channel_set(&chans[0], "x0", "V");
    acq_writer *w = NULL;
    amb_diag d;
    assert_int_equal(acq_writer_open(path, &sp, 0, &w, &d), AMB_OK);
    acq_block b;
    acq_block_init(&b);
    assert_int_equal(acq_block_reserve(&b, 4, 10), AMB_OK);
    b.nsamp = 10;
    for (size_t i = 0; i < 40; i++)
        b.x[i] = (double)i;
    b.first = 0;
    b.t0 = 0;
    assert_int_equal(acq_writer_write(w, &b, &d), AMB_OK);
    b.first = 10;
    b.t0 = 10 / 5000.0;
    assert_int_equal(acq_writer_write(w, &b, &d), AMB_OK);
    b.first = 25;   /* 5 samples lost */
    b.t0 = 25 / 5000.0;
    assert_int_equal(acq_writer_write(w, &b, &d), AMB_OK);
    b.first = 30;   /* overlaps: refused */
    assert_int_equal(acq_writer_write(w, &b, &d), AMB_EINPUT);
    assert_non_null(strstr(d.what, "before the end"));
    assert_int_equal(acq_writer_close(w, &d), AMB_EINPUT);   /* the first error stays */
    assert_int_equal(access(path, F_OK), -1);                  /* and nothing is left */
    assert_int_equal(access(tmp_path("gap.amb.part"), F_OK), -1);

    assert_int_equal(acq_writer_open(path, &sp, 0, &w, &d), AMB_OK);
    b.first = 0;
    b.t0 = 0;
    assert_int_equal(acq_writer_write(w, &b, &d), AMB_OK);
    b.first = 25;
    b.t0 = 25 / 5000.0;
    assert_int_equal(acq_writer_write(w, &b, &d), AMB_OK);
    assert_int_equal(acq_writer_close(w, &d), AMB_OK);
    acq_source *s = NULL;
    assert_int_equal(acq_source_open(path, &s, &d), AMB_OK);
    assert_int_equal(acq_source_next(s, &b, &d), AMB_OK);
    assert_int_equal(b.first, 0);
    assert_int_equal(b.gap_before, 0);
    assert_int_equal(acq_source_next(s, &b, &d), AMB_OK);
    assert_int_equal(b.first, 25);
    assert_int_equal(b.gap_before, 1);
    assert_close(b.t0, 0.005, 1e-15);
    assert_close(b.x[b.stride + 3], 13.0, 0);
    assert_int_equal(acq_source_next(s, &b, &d), AMB_EOF);
    acq_source_close(s);
    acq_block_release(&b);
}

static void test_alloc_failures(void **state)
{
    (void)state;
    const char *path = tmp_path("af.amb");
    write_file(path, 2, 100);
    size_t n;
    unsigned char *p = slurp(path, &n);
    int ok = 0;
    for (long k = 0; k < 100 && !ok; k++) {
        acq_source *s = NULL;
        amb_diag d;
        amb_alloc_fail_after(k);
        int rc = open_mem(p, n, &s, &d);
        if (rc == AMB_OK) {
            long long got;
            rc = read_all(s, -1, NULL, &got, &d, NULL);
            acq_source_close(s);
            ok = rc == AMB_EOF;
        }
        assert_true(ok || rc == AMB_ENOMEM);
    }
    amb_alloc_fail_after(-1);
    assert_true(ok);
    free(p);
}

static int setup(void **state)
{
    (void)state;
    return tmpdir_make() ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    tmpdir_remove();
    return 0;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_every_bit_flip),
        cmocka_unit_test(test_every_truncation),
        cmocka_unit_test(test_hostile_header),
        cmocka_unit_test(test_gap),
        cmocka_unit_test(test_alloc_failures),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
