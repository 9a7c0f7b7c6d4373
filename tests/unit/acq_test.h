/* acq_test.h - helpers shared by the reader/writer unit tests (static, header only). */
#ifndef ACQ_TEST_H
#define ACQ_TEST_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#if defined(__GNUC__)
#define ACQ_TEST_UNUSED __attribute__((unused))
#else
#define ACQ_TEST_UNUSED
#endif

#include "acq_csv.h"
#include "acq_input.h"
#include "acq_source.h"

/* A fresh temporary directory for one test program; removed by tmpdir_remove. */
ACQ_TEST_UNUSED static char tmp_dir[256];
ACQ_TEST_UNUSED static const char *tmpdir_make(void)
{
    const char *base = getenv("TMPDIR");
    snprintf(tmp_dir, sizeof tmp_dir, "%s/ambkit-test-XXXXXX", base ? base : "/tmp");
    return mkdtemp(tmp_dir);
}
ACQ_TEST_UNUSED static void tmpdir_remove(void)
{
    char cmd[300];
    if (tmp_dir[0]) {
        snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp_dir);
        if (system(cmd) != 0)
            fprintf(stderr, "could not remove %s\n", tmp_dir);
    }
}
/* cmocka group setup and teardown: the temporary directory. */
ACQ_TEST_UNUSED static int acq_test_setup(void **state)
{
    (void)state;
    return tmpdir_make() ? 0 : -1;
}
ACQ_TEST_UNUSED static int acq_test_teardown(void **state)
{
    (void)state;
    tmpdir_remove();
    return 0;
}
ACQ_TEST_UNUSED static const char *tmp_path(const char *name)
{
    static char p[4][512];
    static int k;
    k = (k + 1) % 4;
    snprintf(p[k], sizeof p[k], "%s/%s", tmp_dir, name);
    return p[k];
}
ACQ_TEST_UNUSED static void write_text(const char *path, const char *text, size_t n)
{
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(text, 1, n, f) != n || fclose(f) != 0) {
        fprintf(stderr, "cannot write %s\n", path);
        exit(1);
    }
}

/* The whole file at path in a new buffer (malloc'd, caller frees; one byte more, a NUL),
 * its length in *n; NULL if it cannot be read. */
ACQ_TEST_UNUSED static unsigned char *slurp_file(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    unsigned char *p = NULL;
    long len;
    if (f && fseek(f, 0, SEEK_END) == 0 && (len = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0
        && (p = malloc((size_t)len + 1)) && fread(p, 1, (size_t)len, f) == (size_t)len) {
        p[len] = 0;
        *n = (size_t)len;
    } else {
        free(p);
        p = NULL;
    }
    if (f)
        fclose(f);
    return p;
}

/* Open CSV text held in memory (borrowed: must outlive the source). */
ACQ_TEST_UNUSED static int csv_from_text(const char *text, acq_source **s, amb_diag *d)
{
    acq_input *in = NULL;
    int rc = acq_input_open_mem(text, strlen(text), &in);
    if (rc != AMB_OK)
        return rc;
    return acq_csv_open_input(in, "mem.csv", s, d);
}

/* Read every block of s; keeps channel c's samples in *vals (malloc'd, caller frees)
 * and returns the final status (AMB_EOF when all went well). *n: samples. */
ACQ_TEST_UNUSED static int read_all(acq_source *s, int c, double **vals, long long *n, amb_diag *d,
                    long long *nblocks)
{
    acq_block b;
    acq_block_init(&b);
    size_t cap = 0;
    *n = 0;
    if (vals)
        *vals = NULL;
    if (nblocks)
        *nblocks = 0;
    int rc;
    while ((rc = acq_source_next(s, &b, d)) == AMB_OK) {
        if (nblocks)
            (*nblocks)++;
        if (vals && c >= 0) {
            if ((size_t)*n + b.nsamp > cap) {
                cap = 2 * ((size_t)*n + b.nsamp);
                *vals = realloc(*vals, cap * sizeof **vals);
            }
            memcpy(*vals + *n, b.x + (size_t)c * b.stride, b.nsamp * sizeof(double));
        }
        *n += (long long)b.nsamp;
    }
    acq_block_release(&b);
    return rc;
}

#endif
