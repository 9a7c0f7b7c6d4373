/* fuzz_mat.c - libFuzzer target: the .mat reader (acquisition/acq_mat.c over matio) on
 * any bytes, through a temporary file (matio reads files only). Must never crash or
 * leak; whatever it delivers must hold: finite values, blocks within their limits,
 * sample numbers in order. Compressed variables are read whole: the limit is set to
 * 16 MiB here so that scripts/fuzz.sh's -malloc_limit_mb=64 holds for ambkit's part
 * (matio's own allocations from a file's declared sizes are matio's: on its first run,
 * 73 inputs in, a changed byte inside a compressed element made Mat_VarReadNextInfo
 * calloc 1.8 GB; ambkit cannot bound that without parsing MAT v5 itself). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "acq_mat.h"
#include "fuzz_source.h"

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
    if (acq_mat_open(path, &s, &d) == AMB_OK)
        fuzz_source_check(s);
    unlink(path);
    return 0;
}
