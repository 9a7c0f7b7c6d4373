/* fuzz_mat.c - libFuzzer target: the .mat reader (acquisition/acq_mat.c over matio) on
 * any bytes, through a temporary file (matio reads files only). Must never crash or
 * leak; whatever it delivers must hold: finite values, blocks within their limits,
 * sample numbers in order. Compressed variables are read whole: the limit is set to
 * 16 MiB here so that scripts/fuzz.sh's -malloc_limit_mb=64 holds for ambkit's part
 * (matio's own allocations from a file's declared sizes are matio's). */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "acq_mat.h"

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    setenv("AMBKIT_MAT_MAX_MIB", "16", 1);
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char path[] = "/tmp/fuzz_mat_XXXXXX";
    int fd = mkstemp(path);
    if (fd < 0)
        return 0;
    if (write(fd, data, size) != (ssize_t)size) {
        close(fd);
        unlink(path);
        return 0;
    }
    close(fd);
    acq_source *s = NULL;
    amb_diag d;
    if (acq_mat_open(path, &s, &d) == AMB_OK) {
        const acq_info *info = acq_source_info(s);
        if (!(info->fs_hz > 0) || !isfinite(info->fs_hz) || info->nchan < 1
            || info->nchan > ACQ_CHAN_MAX)
            abort();
        acq_block b;
        acq_block_init(&b);
        long long next = 0;
        while (acq_source_next(s, &b, &d) == AMB_OK) {
            if (b.nchan != info->nchan || b.nsamp < 1 || b.nsamp > acq_block_samples(b.nchan)
                || b.first != next)
                abort();
            for (size_t c = 0; c < b.nchan; c++)
                for (size_t i = 0; i < b.nsamp; i++)
                    if (!isfinite(b.x[c * b.stride + i]))
                        abort();
            next += (long long)b.nsamp;
        }
        acq_block_release(&b);
        acq_source_close(s);
    }
    unlink(path);
    return 0;
}
