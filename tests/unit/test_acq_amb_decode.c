/* test_acq_amb_decode.c - the .amb block decode (acquisition/acq_amb.c: four channels of
 * two frames a step where the CPU has SSE2, the rest one by one) and the reader on a
 * mapped file (AMBKIT_MMAP=1).
 * References: each value is (double)f * to_si of its channel's unit, computed here one
 * by one from the float32 written into the block (the decode must give these bits); a
 * NaN or Inf put at a known channel and frame must be named; the mapped reader must
 * give what the same bytes give from memory, and report a file cut while it is read
 * as the read path does, with the same block number. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>

#include "acq_amb.h"
#include "acq_test.h"
#include "acq_writer.h"

static const char *const units[] = { "mm", "um", "V", "rpm", "A", "mil", "", "mV", "rad/s" };
#define NUNITS (sizeof units / sizeof units[0])

static uint64_t rng = 0x9e3779b97f4a7c15ull;
static uint32_t rnd32(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (uint32_t)(rng >> 16);
}

/* A random finite float32 of any exponent (subnormals and -0 too). */
static float rnd_float(void)
{
    for (;;) {
        uint32_t u = rnd32();
        if ((u & 0x7f800000u) != 0x7f800000u) {
            float f;
            memcpy(&f, &u, sizeof f);
            return f;
        }
    }
}

/* A header of nstored channels (and a time channel first if with_time). */
static acq_amb_header *header(size_t nstored, int with_time)
{
    acq_channel ch[20];
    size_t nch = nstored + (with_time != 0);
    for (size_t c = 0; c < nch; c++) {
        char name[24];
        snprintf(name, sizeof name, "c%zu", c);
        assert_int_equal(acq_channel_set(&ch[c], name, with_time && c == 0 ? "s"
                                         : units[(c * 5) % NUNITS]), AMB_OK);
    }
    acq_writer_spec sp = { 0 };
    sp.nchan = nch;
    sp.chan = ch;
    sp.time_chan = with_time ? 0 : -1;
    sp.fs_hz = 2500;
    unsigned char *buf = NULL;
    size_t len;
    acq_amb_header *h = NULL;
    assert_int_equal(acq_amb_header_encode(&sp, 64, &buf, &len, NULL), AMB_OK);
    assert_int_equal(acq_amb_header_decode(buf, len, &h, NULL), AMB_OK);
    amb_free(buf);
    return h;
}

/* Seal a block of n frames of f[] (n x nstored floats) and decode it as block `index`
 * into b; the decode's status. */
static int decode(const acq_amb_header *h, const float *f, size_t n, long index, acq_block *b,
                  amb_diag *d)
{
    size_t len = acq_amb_block_len(h->nstored, n);
    unsigned char *p = malloc(len);
    assert_non_null(p);
    for (size_t i = 0; i < n * h->nstored; i++)
        acq_amb_put_f32(p + ACQ_AMB_FRAMES_OFFSET + 4 * i, f[i]);
    acq_amb_block_seal(p, 0, 100, n, 0.5, h->nstored);
    acq_amb_head hd;
    assert_int_equal(acq_amb_head_decode(h, p, index, &hd, NULL), AMB_OK);
    acq_block_init(b);
    int rc = acq_amb_block_decode(h, &hd, p, index, b, d);
    free(p);
    return rc;
}

/* Every channel count 1..13, with and without a time channel, 1..9 frames: the decode
 * gives (double)f * to_si for every value, to the bit, and the time channel. */
static void test_values_to_the_bit(void **state)
{
    (void)state;
    float f[13 * 64];
    for (size_t ns = 1; ns <= 13; ns++)
        for (int wt = 0; wt <= 1; wt++)
            for (size_t n = 1; n <= 9; n++) {
                acq_amb_header *h = header(ns, wt);
                for (size_t i = 0; i < n * ns; i++)
                    f[i] = rnd_float();
                acq_block b;
                amb_diag d;
                assert_int_equal(decode(h, f, n, 0, &b, &d), AMB_OK);
                assert_int_equal(b.nsamp, n);
                assert_int_equal(b.first, 100);
                for (size_t k = 0; k < ns; k++) {
                    size_t c = k + (wt != 0);
                    double s = h->chan[c].to_si;
                    for (size_t i = 0; i < n; i++) {
                        double want = (double)f[i * ns + k] * s, got = b.x[c * b.stride + i];
                        if (memcmp(&want, &got, sizeof want) != 0) {
                            print_error("%zu channels, %zu frames: channel %zu frame %zu: "
                                        "%.17g, want %.17g\n", ns, n, c, i, got, want);
                            fail();
                        }
                    }
                }
                if (wt)
                    for (size_t i = 0; i < n; i++)
                        assert_true(b.x[i] == 0.5 + (double)i * (1.0 / 2500));
                acq_block_release(&b);
                acq_amb_header_free(h);
            }
}

/* A NaN or an Inf at each channel and frame of 7 channels x 5 frames (what the SSE2 path
 * takes in a group of four, in the group that overlaps it, and in the odd last frame) is
 * found and named by channel and sample. */
static void test_nan_inf_named(void **state)
{
    (void)state;
    const size_t ns = 7, n = 5;
    acq_amb_header *h = header(ns, 1);
    float f[7 * 5];
    for (int inf = 0; inf <= 1; inf++)
        for (size_t k = 0; k < ns; k++)
            for (size_t i = 0; i < n; i++) {
                for (size_t j = 0; j < ns * n; j++)
                    f[j] = (float)j - 3.5f;
                f[i * ns + k] = inf ? (k % 2 ? -INFINITY : INFINITY) : NAN;
                acq_block b;
                amb_diag d;
                assert_int_equal(decode(h, f, n, 4, &b, &d), AMB_EINPUT);
                char want[64];
                snprintf(want, sizeof want, "channel 'c%zu', sample %zu;", k + 1, 100 + i);
                if (!strstr(d.what, want)) {
                    print_error("'%s' does not name %s\n", d.what, want);
                    fail();
                }
                assert_int_equal(d.block, 4);
                acq_block_release(&b);
            }
    acq_amb_header_free(h);
}

/* n blocks of 200 frames of 9 channels (time first): values from the sample index. */
static void write_log(const char *path, int nblocks, int sync_each)
{
    acq_channel ch[9];
    for (int c = 0; c < 9; c++) {
        char name[16];
        snprintf(name, sizeof name, "v%d", c);
        acq_channel_set(&ch[c], c == 0 ? "t" : name, c == 0 ? "s" : units[c % NUNITS]);
    }
    acq_writer_spec sp = { 0 };
    sp.nchan = 9;
    sp.chan = ch;
    sp.time_chan = 0;
    sp.fs_hz = 5000;
    acq_writer *w = NULL;
    amb_diag d;
    assert_int_equal(acq_writer_open(path, &sp, 1, &w, &d), AMB_OK);
    acq_block b;
    acq_block_init(&b);
    assert_int_equal(acq_block_reserve(&b, 9, 200), AMB_OK);
    for (int k = 0; k < nblocks; k++) {
        b.nsamp = 200;
        b.first = 200LL * k;
        b.t0 = (double)b.first / 5000;
        for (size_t i = 0; i < 200; i++) {
            b.x[i] = (double)(b.first + (long long)i) / 5000;
            for (int c = 1; c < 9; c++)
                b.x[(size_t)c * b.stride + i] = sin(0.001 * (double)(b.first + (long long)i) * c) * ch[c].to_si;
        }
        assert_int_equal(acq_writer_write(w, &b, &d), AMB_OK);
        if (sync_each)
            assert_int_equal(acq_writer_sync(w, &d), AMB_OK);
    }
    acq_block_release(&b);
    assert_int_equal(acq_writer_close(w, &d), AMB_OK);
}

/* 1 if the process maps path now (/proc/self/maps names the file of each mapping). */
static int mapped_now(const char *path)
{
    FILE *f = fopen("/proc/self/maps", "r");
    assert_non_null(f);
    char line[1024];
    int found = 0;
    while (fgets(line, sizeof line, f))
        if (strstr(line, path))
            found = 1;
    fclose(f);
    return found;
}

/* Read all of s into one array of every channel's values (the bits compared below). */
static double *all_values(acq_source *s, size_t *n, int *rc, amb_diag *d)
{
    acq_block b;
    acq_block_init(&b);
    double *v = NULL;
    *n = 0;
    while ((*rc = acq_source_next(s, &b, d)) == AMB_OK) {
        v = realloc(v, (*n + b.nchan * b.nsamp) * sizeof *v);
        assert_non_null(v);
        for (size_t c = 0; c < b.nchan; c++, *n += b.nsamp)
            memcpy(v + *n, b.x + c * b.stride, b.nsamp * sizeof *v);
    }
    acq_block_release(&b);
    return v;
}

/* A complete log read through its mapping gives the bits the same bytes give from
 * memory; without AMBKIT_MMAP=1, and for a file without its end marker (one being
 * written), the file is not mapped. */
static void test_mapped_reader(void **state)
{
    (void)state;
    const char *path = tmp_path("m.amb");
    write_log(path, 30, 0);
    size_t len;
    unsigned char *bytes = slurp_file(path, &len);
    assert_non_null(bytes);
    acq_input *in = NULL;
    acq_source *s = NULL;
    amb_diag d;
    assert_int_equal(acq_input_open_mem(bytes, len, &in), AMB_OK);
    assert_int_equal(acq_amb_reader_open_input(in, "mem.amb", &s, &d), AMB_OK);
    size_t nm, nf;
    int rc;
    double *vm = all_values(s, &nm, &rc, &d);
    assert_int_equal(rc, AMB_EOF);
    assert_int_equal(nm, 30 * 200 * 9);
    acq_source_close(s);
    for (int mm = 0; mm <= 1; mm++) {
        setenv("AMBKIT_MMAP", mm ? "1" : "0", 1);
        assert_int_equal(acq_source_open(path, &s, &d), AMB_OK);
        assert_int_equal(mapped_now(path), mm);
        double *vf = all_values(s, &nf, &rc, &d);
        assert_int_equal(rc, AMB_EOF);
        assert_int_equal(nf, nm);
        assert_memory_equal(vf, vm, nm * sizeof *vm);
        acq_source_close(s);
        assert_int_equal(mapped_now(path), 0);
        free(vf);
    }
    /* a file being written: no end marker, so read, not mapped */
    const char *part = tmp_path("p.amb.part");
    write_text(part, (const char *)bytes, len - ACQ_AMB_END_LEN);
    setenv("AMBKIT_MMAP", "1", 1);
    assert_int_equal(acq_input_open_file(part, &in, &d), AMB_OK);
    assert_int_equal(acq_amb_reader_open_input(in, part, &s, &d), AMB_OK);
    assert_int_equal(mapped_now(part), 0);
    free(all_values(s, &nf, &rc, &d));
    assert_int_equal(rc, AMB_EINPUT);
    assert_non_null(strstr(d.what, "without the end marker"));
    assert_int_equal(nf, nm);
    acq_source_close(s);
    unsetenv("AMBKIT_MMAP");
    free(vm);
    free(bytes);
}

/* A mapped log cut short after some blocks were read (here in the middle of block 7):
 * no SIGBUS; the blocks before are delivered and block 7 is reported truncated, as
 * without the mapping. */
static void test_cut_while_read(void **state)
{
    (void)state;
    const char *path = tmp_path("cut.amb");
    char what[2][512];
    for (int mm = 0; mm <= 1; mm++) {
        write_log(path, 12, 1);
        setenv("AMBKIT_MMAP", mm ? "1" : "0", 1);
        acq_source *s = NULL;
        amb_diag d;
        assert_int_equal(acq_source_open(path, &s, &d), AMB_OK);
        assert_int_equal(mapped_now(path), mm);
        acq_block b;
        acq_block_init(&b);
        for (int k = 0; k < 3; k++)
            assert_int_equal(acq_source_next(s, &b, &d), AMB_OK);
        size_t blen = acq_amb_block_len(8, 200);
        size_t flen;
        unsigned char *pre = slurp_file(path, &flen);
        assert_non_null(pre);
        size_t hlen = (size_t)pre[12] | (size_t)pre[13] << 8 | (size_t)pre[14] << 16;
        free(pre);
        assert_int_equal(truncate(path, (off_t)(hlen + 7 * blen + blen / 2)), 0);
        int rc;
        long long n = 3;
        while ((rc = acq_source_next(s, &b, &d)) == AMB_OK)
            n++;
        assert_int_equal(rc, AMB_EINPUT);
        assert_int_equal(n, 7);
        assert_int_equal(d.block, 7);
        assert_non_null(strstr(d.what, "truncated"));
        snprintf(what[mm], sizeof what[mm], "%s", d.what);
        acq_block_release(&b);
        acq_source_close(s);
    }
    assert_string_equal(what[0], what[1]);
    unsetenv("AMBKIT_MMAP");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_values_to_the_bit),
        cmocka_unit_test(test_nan_inf_named),
        cmocka_unit_test(test_mapped_reader),
        cmocka_unit_test(test_cut_while_read),
    };
    return cmocka_run_group_tests(tests, acq_test_setup, acq_test_teardown);
}
