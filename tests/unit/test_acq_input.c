/* test_acq_input.c - the bytes under the readers (acquisition/acq_input.c): peek, skip and
 * read mixed at random give the same bytes from memory, a file, a mapped file
 * (AMBKIT_MMAP=1) and a pipe; a mapped file cut shorter while it is read is given up
 * before the bytes that are gone are touched (no SIGBUS: the reads find the new end),
 * one that grows is read past the mapping's end; pread; allocation failures.
 * Reference: the byte pattern written (byte i is pattern(i)). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>

#include "acq_input.h"
#include "acq_test.h"

#define LEN ((size_t)3 << 20)   /* 3 MiB: several peeks of up to 300 kB each */

static unsigned char pattern(size_t i)
{
    return (unsigned char)((i * 2654435761u) >> 13);
}

static unsigned char *pattern_bytes(size_t n)
{
    unsigned char *p = malloc(n);
    assert_non_null(p);
    for (size_t i = 0; i < n; i++)
        p[i] = pattern(i);
    return p;
}

static void check_bytes(const unsigned char *p, size_t n, size_t off)
{
    for (size_t i = 0; i < n; i++)
        if (p[i] != pattern(off + i)) {
            print_error("byte %zu: %u, want %u\n", off + i, p[i], pattern(off + i));
            fail();
        }
}

static uint64_t rng = 88172645463325252ull;
static size_t rnd(size_t n)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (size_t)(rng % n);
}

/* Walk the whole input with peeks (skipping some of what they give), reads and (if
 * with_pread: its size is len) preads;
 * every byte must be the pattern's, the offset must count them, the end must be seen. */
static void walk(acq_input *in, size_t len, int with_pread)
{
    unsigned char *tmp = malloc(300000);
    assert_non_null(tmp);
    size_t off = 0;
    for (int step = 0; off < len; step++) {
        size_t n = 1 + rnd(step % 7 == 0 ? 300000 : 5000), got;
        const unsigned char *p;
        switch (rnd(3)) {
        case 0:
            assert_int_equal(acq_input_peek(in, n, &p, &got), AMB_OK);
            assert_int_equal(got, n < len - off ? n : len - off);
            check_bytes(p, got, off);
            size_t k = rnd(got + 1);
            acq_input_skip(in, k);
            off += k;
            break;
        case 1:
            assert_int_equal(acq_input_read(in, tmp, n, &got), AMB_OK);
            assert_int_equal(got, n < len - off ? n : len - off);
            check_bytes(tmp, got, off);
            off += got;
            break;
        default:
            if (with_pread) {
                size_t at = rnd(len);
                size_t m = n < len - at ? n : len - at;
                assert_int_equal(acq_input_pread(in, tmp, m, (long long)at), AMB_OK);
                check_bytes(tmp, m, at);
                assert_int_equal(acq_input_pread(in, tmp, len - at + 1, (long long)at), AMB_EOF);
            }
        }
        assert_int_equal(acq_input_offset(in), (long long)off);
    }
    const unsigned char *p;
    size_t got;
    assert_int_equal(acq_input_peek(in, 10, &p, &got), AMB_OK);
    assert_int_equal(got, 0);
    assert_int_equal(acq_input_read(in, tmp, 10, &got), AMB_OK);
    assert_int_equal(got, 0);
    free(tmp);
}

static void test_memory(void **state)
{
    (void)state;
    unsigned char *p = pattern_bytes(LEN);
    acq_input *in = NULL;
    assert_int_equal(acq_input_open_mem(p, LEN, &in), AMB_OK);
    const unsigned char *q;
    size_t got;
    assert_int_equal(acq_input_peek(in, 100, &q, &got), AMB_OK);
    assert_ptr_equal(q, p);   /* memory: no copy */
    walk(in, LEN, 1);
    acq_input_close(in);
    free(p);
}

static void test_file(void **state)
{
    (void)state;
    const char *path = tmp_path("bytes");
    unsigned char *p = pattern_bytes(LEN);
    write_text(path, (const char *)p, LEN);
    for (int mapped = 0; mapped <= 1; mapped++) {
        setenv("AMBKIT_MMAP", mapped ? "1" : "0", 1);
        acq_input *in = NULL;
        amb_diag d;
        assert_int_equal(acq_input_open_file(path, &in, &d), AMB_OK);
        assert_int_equal(acq_input_size(in), (long long)LEN);
        assert_int_equal(acq_input_map(in), mapped);
        assert_int_equal(acq_input_mapped(in), mapped);
        walk(in, LEN, 1);
        assert_int_equal(acq_input_mapped(in), mapped);
        acq_input_close(in);
    }
    unsetenv("AMBKIT_MMAP");
    free(p);
}

/* A pipe (a child writes the pattern in pieces): the same bytes, no size, no mapping. */
static void test_pipe(void **state)
{
    (void)state;
    int fd[2];
    assert_int_equal(pipe(fd), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fd[0]);
        unsigned char *p = pattern_bytes(LEN);
        for (size_t off = 0; off < LEN;) {
            size_t n = 1 + rnd(70000);
            ssize_t w = write(fd[1], p + off, n < LEN - off ? n : LEN - off);
            if (w <= 0)
                _exit(1);
            off += (size_t)w;
        }
        _exit(0);
    }
    close(fd[1]);
    int saved = dup(0);
    assert_true(saved >= 0);
    assert_int_equal(dup2(fd[0], 0), 0);
    close(fd[0]);
    setenv("AMBKIT_MMAP", "1", 1);
    acq_input *in = NULL;
    amb_diag d;
    assert_int_equal(acq_input_open_file("-", &in, &d), AMB_OK);
    assert_int_equal(acq_input_size(in), -1);
    assert_int_equal(acq_input_map(in), 0);
    walk(in, LEN, 0);
    acq_input_close(in);
    unsetenv("AMBKIT_MMAP");
    assert_int_equal(dup2(saved, 0), 0);
    close(saved);
    int st;
    assert_int_equal(waitpid(pid, &st, 0), pid);
    assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
}

/* Cut the mapped file shorter while it is read, between peeks: the next peek must not
 * touch the bytes that are gone (they would raise SIGBUS), but give what is left. Also
 * a cut before the position already reached, and before a pread. */
static void test_cut_while_mapped(void **state)
{
    (void)state;
    const char *path = tmp_path("cut");
    unsigned char *p = pattern_bytes(LEN);
    size_t cuts[] = { LEN / 2 + 12345, 100000, 0 };
    for (size_t c = 0; c < sizeof cuts / sizeof cuts[0]; c++) {
        write_text(path, (const char *)p, LEN);
        setenv("AMBKIT_MMAP", "1", 1);
        acq_input *in = NULL;
        amb_diag d;
        assert_int_equal(acq_input_open_file(path, &in, &d), AMB_OK);
        assert_int_equal(acq_input_map(in), 1);
        const unsigned char *q;
        size_t got;
        assert_int_equal(acq_input_peek(in, 200000, &q, &got), AMB_OK);
        assert_int_equal(got, 200000);
        check_bytes(q, got, 0);
        acq_input_skip(in, got);
        assert_int_equal(truncate(path, (off_t)cuts[c]), 0);
        unsigned char tmp[64];
        assert_int_equal(acq_input_pread(in, tmp, sizeof tmp, (long long)LEN - 64), AMB_EOF);
        size_t want = cuts[c] > 200000 ? cuts[c] - 200000 : 0;
        assert_int_equal(acq_input_peek(in, LEN, &q, &got), AMB_OK);
        assert_int_equal(acq_input_mapped(in), 0);
        assert_int_equal(got, want);
        check_bytes(q, got, 200000);
        acq_input_skip(in, got);
        assert_int_equal(acq_input_peek(in, 1, &q, &got), AMB_OK);
        assert_int_equal(got, 0);
        acq_input_close(in);
    }
    unsetenv("AMBKIT_MMAP");
    free(p);
}

/* A file that grows after it was mapped: the bytes past the mapping are read. */
static void test_grows_while_mapped(void **state)
{
    (void)state;
    const char *path = tmp_path("grow");
    unsigned char *p = pattern_bytes(LEN);
    write_text(path, (const char *)p, LEN / 2);
    setenv("AMBKIT_MMAP", "1", 1);
    acq_input *in = NULL;
    amb_diag d;
    assert_int_equal(acq_input_open_file(path, &in, &d), AMB_OK);
    assert_int_equal(acq_input_map(in), 1);
    FILE *f = fopen(path, "ab");
    assert_non_null(f);
    assert_int_equal(fwrite(p + LEN / 2, 1, LEN - LEN / 2, f), LEN - LEN / 2);
    assert_int_equal(fclose(f), 0);
    walk(in, LEN, 0);
    acq_input_close(in);
    unsetenv("AMBKIT_MMAP");
    free(p);
}

/* The buffer of an unmapped file: a failed allocation is AMB_ENOMEM, nothing lost. */
static void test_alloc_failure(void **state)
{
    (void)state;
    const char *path = tmp_path("af");
    unsigned char *p = pattern_bytes(4096);
    write_text(path, (const char *)p, 4096);
    acq_input *in = NULL;
    amb_diag d;
    amb_alloc_fail_after(0);
    assert_int_equal(acq_input_open_file(path, &in, &d), AMB_ENOMEM);
    amb_alloc_fail_after(-1);
    assert_int_equal(acq_input_open_file(path, &in, &d), AMB_OK);
    const unsigned char *q;
    size_t got;
    assert_int_equal(acq_input_peek(in, 100, &q, &got), AMB_OK);
    acq_input_skip(in, 10);
    amb_alloc_fail_after(0);
    assert_int_equal(acq_input_peek(in, 1000, &q, &got), AMB_ENOMEM);
    amb_alloc_fail_after(-1);
    assert_int_equal(acq_input_peek(in, 1000, &q, &got), AMB_OK);
    assert_int_equal(got, 1000);
    check_bytes(q, got, 10);
    acq_input_close(in);
    free(p);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_memory),
        cmocka_unit_test(test_file),
        cmocka_unit_test(test_pipe),
        cmocka_unit_test(test_cut_while_mapped),
        cmocka_unit_test(test_grows_while_mapped),
        cmocka_unit_test(test_alloc_failure),
    };
    return cmocka_run_group_tests(tests, acq_test_setup, acq_test_teardown);
}
